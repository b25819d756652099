#!/usr/bin/python3
"""The Python way of `resotherm adev --topic`, for bench/compare_ulog.sh:
pyulog reads the topic, numpy computes the octave overlapping ADEV as
bench/adev_numpy.py does (tau0 the median timestamp step).

usage: adev_pyulog.py ULOG TOPIC FIELD      prints JSON
PYTHONPATH must reach pyulog (../shared/ref/pyulog: not a Debian package).
"""
import json
import sys
import time

import numpy as np
from pyulog import ULog

from adev_numpy import oadev_octave


def main():
    path, topic, field = sys.argv[1:4]
    t0 = time.perf_counter()
    log = ULog(path, [topic])
    data = log.get_dataset(topic).data
    y = data[field].astype(np.float64)
    steps = np.diff(data["timestamp"].astype(np.float64)) * 1e-6
    tau0 = float(np.median(steps))
    if np.max(np.abs(steps - tau0)) > 0.01 * tau0:
        sys.exit("irregular timestamps")
    t1 = time.perf_counter()
    taus, devs, terms = oadev_octave(y, 1.0 / tau0)
    t2 = time.perf_counter()
    print(json.dumps({"tau_s": taus, "adev": devs, "n_terms": terms, "read_s": t1 - t0, "compute_s": t2 - t1}))


if __name__ == "__main__":
    main()

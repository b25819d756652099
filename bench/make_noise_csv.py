#!/usr/bin/python3
"""A three-axis gyro record for `resotherm noise` benchmarks: time_s and
gx_dps, gy_dps, gz_dps of white rate noise N = 1e-4 rad/s/sqrt(Hz) plus a
rate random walk K = 1e-5 rad/s^2/sqrt(Hz), in deg/s.
usage: make_noise_csv.py OUT HOURS RATE_HZ"""
import sys

import numpy as np

out, hours, rate = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
n, dt, deg = int(hours * 3600 * rate), 1.0 / rate, 180.0 / np.pi
rng = np.random.default_rng(1)
cols = [(1e-4 / np.sqrt(dt) * rng.standard_normal(n) + np.cumsum(1e-5 * np.sqrt(dt) * rng.standard_normal(n))) * deg
        for _ in range(3)]
np.savetxt(out, np.column_stack([np.arange(n) * dt] + cols), fmt=["%.6f", "%.9g", "%.9g", "%.9g"], delimiter=",",
           header="time_s,gx_dps,gy_dps,gz_dps", comments="")

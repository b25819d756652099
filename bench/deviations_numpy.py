#!/usr/bin/python3
"""The numpy way of the Hadamard, parabolic and time-error statistics of `resotherm adev`, for
bench/compare_deviations.sh (numpy.loadtxt, then): hdev, ohdev, pdev, mtie, tierms, mdev, tdev of a
rate column
(allantools style: phase by cumulative sum, one vectorised pass per tau; pdev
and mdev/tdev with cumulative sums, O(N) per tau, not allantools' O(N*m) loop; mtie with the
same doubling of range maxima/minima as resotherm, in numpy).

usage: deviations_numpy.py CSV COL STAT RATE_HZ octave|all [EVERY]   prints JSON
With `all` and EVERY > 1 only every EVERY-th tau is computed and the time
scaled by EVERY (an estimate: said in the JSON as "estimated").
"""
import json
import sys
import time

import numpy as np


def max_m(stat, n):
    return {"hdev": n // 3, "ohdev": n // 3, "pdev": n // 2, "mtie": n, "tierms": n, "mdev": n // 3,
            "tdev": n // 3}[stat]


def dev(stat, x, tau0, m):
    """x: phase (N + 1 points, unit*s); returns (value, terms)."""
    tau = m * tau0
    if stat == "ohdev" or stat == "hdev":
        s = 1 if stat == "ohdev" else m
        d = x[3 * m::s]
        n = len(d)
        d = d - 3 * x[2 * m::s][:n] + 3 * x[m::s][:n] - x[::s][:n]
        return float(np.sqrt(np.mean(d * d) / 6.0) / tau), n
    if stat == "mdev" or stat == "tdev":  # eq. (14)-(15): the inner sums from one cumulative sum of x
        c = np.concatenate(([0.0], np.cumsum(x)))
        n = len(x) - 3 * m + 1
        w = c[3 * m:3 * m + n] - 3 * c[2 * m:2 * m + n] + 3 * c[m:m + n] - c[:n]
        mdev = float(np.sqrt(np.dot(w, w) / (2.0 * m ** 2 * n)) / tau)
        return (mdev if stat == "mdev" else mdev * tau / np.sqrt(3.0)), n
    if stat == "tierms":
        d = x[m:] - x[:-m]
        return float(np.sqrt(np.mean(d * d))), len(d)
    if stat == "mtie":
        return None  # done per grid below
    if stat == "pdev":
        n = len(x) - 2 * m
        if m == 1:
            d = x[2:] - 2 * x[1:-1] + x[:-2]
            return float(np.sqrt(np.mean(d * d) / 2.0) / tau), len(d)
        dd = x[:-m] - x[m:]  # d_j = x_j - x_{j+m}
        c1 = np.concatenate(([0.0], np.cumsum(dd)))
        j = np.arange(len(dd), dtype=np.float64)
        c2 = np.concatenate(([0.0], np.cumsum(j * dd)))
        i = np.arange(n)
        a = c1[i + m] - c1[i]
        b = (c2[i + m] - c2[i]) - i * a  # sum_k k d_{i+k}
        w = (m - 1) / 2.0 * a - b
        return float(np.sqrt(72.0 * np.sum(w * w) / (n * m ** 4 * tau ** 2))), n
    raise SystemExit("unknown stat " + stat)


def mtie_grid(x, ms):
    hi, lo, level, out = x.copy(), x.copy(), 1, {}
    for m in sorted(ms):
        L = m + 1
        while 2 * level <= L:
            hi = np.maximum(hi[:-level], hi[level:])
            lo = np.minimum(lo[:-level], lo[level:])
            level *= 2
        s = L - level
        nwin = len(x) - L + 1
        out[m] = float(np.max(np.maximum(hi[:nwin], hi[s:s + nwin]) - np.minimum(lo[:nwin], lo[s:s + nwin])))
    return [out[m] for m in ms]


def main():
    path, col, stat, rate_hz, grid = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), sys.argv[5]
    every = int(sys.argv[6]) if len(sys.argv) > 6 else 1
    t0 = time.perf_counter()
    with open(path) as f:
        skip = 0
        for line in f:
            skip += 1
            if not line.startswith("#"):
                header = line.strip().split(",")
                break
    y = np.loadtxt(path, delimiter=",", skiprows=skip, usecols=[header.index(col)])
    t1 = time.perf_counter()
    tau0 = 1.0 / rate_hz
    n = len(y)
    x = np.concatenate(([0.0], np.cumsum(y))) * tau0
    limit = min(max(n // 4, 1), max_m(stat, n))
    if grid == "octave":
        ms = [1 << k for k in range(64) if (1 << k) <= limit]
    else:
        ms = list(range(1, limit + 1))[::every]
    if stat == "mtie":
        vals = mtie_grid(x, ms)
    else:
        vals = [dev(stat, x, tau0, m)[0] for m in ms]
    t2 = time.perf_counter()
    json.dump({"m": ms, "deviation": vals, "read_s": t1 - t0, "compute_s": (t2 - t1) * every,
               "estimated": every > 1, "taus_total": limit if grid == "all" else len(ms)}, sys.stdout)


main()

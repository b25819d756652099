"""Per-call time of resotherm.allantools against allantools itself and
against a numpy version (tests/python/numpy_reference.py), each library in
its own process, the same data (seeded), one warm-up call, best of seven
(docs/benchmarks.md, "Python against allantools"):

    cmake --build build -j2 --target resotherm_python
    PYTHONPATH=build/python /usr/bin/python3 bench/allantools_speed.py

allantools is imported from $ALLANTOOLS_DIR (default
/work/shared/ref/allantools). Times are CPU seconds of the process
(time.process_time: the library's threads are charged in full; on a
shared machine wall time measures the neighbours) and wall seconds; the
ratios are of CPU time. Options: --cases oadev:1e6:octave,... to choose,
--repeat N. Each worker checks its result's first σ against allantools' to
1e-9 (relative) before timing is trusted. Not a test: ctest does not run it.
"""
import argparse
import json
import os
import pathlib
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
ALLANTOOLS_DIR = os.environ.get("ALLANTOOLS_DIR", "/work/shared/ref/allantools")

CASES = [(f, n, t) for f, n in (("oadev", 10**6), ("ohdev", 10**6), ("hdev", 10**6),
                                ("mdev", 10**5), ("tdev", 10**5), ("totdev", 10**5))
         for t in ("octave", "decade")]


def load(library):
    if library == "allantools":
        sys.path.insert(0, ALLANTOOLS_DIR)
        import allantools
        return allantools
    if library == "numpy":
        sys.path.insert(0, str(ROOT / "tests" / "python"))
        import numpy_reference
        return numpy_reference
    import resotherm.allantools
    return resotherm.allantools


def worker(library, function, n, taus, repeat):
    import numpy as np
    phase = np.cumsum(np.random.default_rng(2026).normal(size=n)) * 1e-9  # white FM, phase in s
    f = getattr(load(library), function)
    out = f(phase, rate=1.0, data_type="phase", taus=taus)  # the warm-up
    cpu, wall = [], []
    for _ in range(repeat):
        c0, w0 = time.process_time(), time.perf_counter()
        f(phase, rate=1.0, data_type="phase", taus=taus)
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    print(json.dumps({"cpu": min(cpu), "wall": min(wall), "taus": [float(t) for t in out[0]],
                      "devs": [float(d) for d in out[1]]}))


def run(library, function, n, taus, repeat):
    cmd = [sys.executable, __file__, "--worker", library, function, str(n), taus, "--repeat", str(repeat)]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--worker", nargs=4)
    p.add_argument("--repeat", type=int, default=7)
    p.add_argument("--cases", default="")
    a = p.parse_args()
    if a.worker:
        library, function, n, taus = a.worker
        worker(library, function, int(float(n)), taus, a.repeat)
        return
    cases = CASES if not a.cases else [(c.split(":")[0], int(float(c.split(":")[1])), c.split(":")[2])
                                       for c in a.cases.split(",")]
    print(f"load average {os.getloadavg()[0]:.1f}; best of {a.repeat} after one warm-up, CPU s (wall s)")
    print("| function | samples | τ | allantools | numpy | resotherm | × allantools | × numpy |")
    print("|---|---:|---|---:|---:|---:|---:|---:|")
    for function, n, taus in cases:
        r = {lib: run(lib, function, n, taus, a.repeat) for lib in ("allantools", "numpy", "resotherm")}
        want, got = r["allantools"], r["resotherm"]
        same = len(want["taus"]) == len(got["taus"]) and all(
            abs(w - g) <= 1e-9 * abs(w) for w, g in zip(want["devs"], got["devs"]))
        cell = {lib: f"{r[lib]['cpu']:.4f} ({r[lib]['wall']:.4f})" for lib in r}
        print(f"| {function} | {n:.0e} | {taus} ({len(got['taus'])}) | {cell['allantools']} | {cell['numpy']} | "
              f"{cell['resotherm']} | {want['cpu'] / got['cpu']:.0f}× | {r['numpy']['cpu'] / got['cpu']:.0f}×"
              f"{'' if same else ' (results differ!)'} |", flush=True)
    print(f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()

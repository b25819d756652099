#!/bin/sh
# Side by side in one run: `resotherm adev` against pandas.read_csv + numpy
# (allantools style: cumulative sum, one vectorised pass per tau) on a
# 10-million-row CSV, octave taus; wall time and peak RSS by /usr/bin/time -v;
# the two results must agree to 1e-9 relative. Then --taus all on 10^6 rows.
# Each command runs once unmeasured (a warm-up: fresh process memory on this
# VM is slow to touch the first time after another program freed it), then
# REPEAT times (default 3), alternating with nothing else; the fastest run of
# each is reported (the machine is shared). Both sides are treated alike.
# usage: bench/compare_adev.sh [BUILD_DIR] [ROWS]     (data cached in /tmp/resotherm-bench)
set -eu
BUILD=${1:-build}
ROWS=${2:-10000000}
DIR=/tmp/resotherm-bench
mkdir -p "$DIR"
CSV=$DIR/rate_$ROWS.csv
HERE=$(dirname "$0")
[ -f "$CSV" ] || /usr/bin/python3 "$HERE/make_adev_csv.py" "$CSV" "$ROWS"
head -n 1000002 "$CSV" > "$DIR/rate_1M.csv"
cat "$CSV" > /dev/null  # the same warm page cache for both

REPEAT=${REPEAT:-3}  # runs per command; the fastest (by wall time) is kept, for both sides alike

. "$HERE/measure.sh"

echo "machine: $(lscpu | grep 'Model name' | sed 's/ \+/ /g'), $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "file: $CSV ($(du -m "$CSV" | cut -f1) MiB, $ROWS rows)"
measure resotherm_time_col "$BUILD/resotherm" adev --input "$CSV" --col rate_dph --time-col time_s --json --timings
measure numpy_time_col /usr/bin/python3 "$HERE/adev_numpy.py" "$CSV" rate_dph time_s
measure resotherm_rate_hz "$BUILD/resotherm" adev --input "$CSV" --col rate_dph --rate-hz 100 --json --timings
measure numpy_rate_hz /usr/bin/python3 "$HERE/adev_numpy.py" "$CSV" rate_dph --rate-hz=100
measure resotherm_all_1M "$BUILD/resotherm" adev --input "$DIR/rate_1M.csv" --col rate_dph --rate-hz 100 --taus all --json
measure numpy_all_1M_estimate /usr/bin/python3 "$HERE/adev_numpy.py" "$DIR/rate_1M.csv" rate_dph --rate-hz=100 --all-estimate
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"

/usr/bin/python3 - "$DIR" <<'PY'
import json, re, sys
d = sys.argv[1]
def cpu(name):
    t = open(f"{d}/{name}.time").read()
    return sum(float(re.search(rf"{k} time \(seconds\): (\S+)", t).group(1)) for k in ("User", "System"))
def inner(name):  # resotherm's own "read X s, compute Y s" line
    m = re.search(r"read (\S+) s, compute (\S+) s", open(f"{d}/{name}.time").read())
    return float(m.group(1)), float(m.group(2))
def wall(name):
    t = open(f"{d}/{name}.time").read()
    v = re.search(r"Elapsed \(wall clock\).*: (\S+)", t).group(1).split(":")
    return sum(float(x) * 60 ** i for i, x in enumerate(reversed(v)))
for tag in ("time_col", "rate_hz"):
    ours = json.load(open(f"{d}/resotherm_{tag}.json"))
    ref = json.load(open(f"{d}/numpy_{tag}.json"))
    # tau0: resotherm takes the mean step, numpy here the median: equal to ~1e-9
    assert max(abs(a / b - 1) for a, b in zip(ours["tau_s"], ref["tau_s"])) < 1e-8
    worst = max(abs(a / b - 1) for a, b in zip(ours["adev"], ref["adev"]))
    print(f"{tag}: {len(ours['adev'])} taus, worst relative difference {worst:.2e}",
          "OK" if worst < 1e-9 else "MISMATCH")
    print(f"  end to end: resotherm {wall('resotherm_' + tag):.2f} s, numpy {wall('numpy_' + tag):.2f} s "
          f"(read {ref['read_s']:.2f} s + compute {ref['compute_s']:.2f} s): "
          f"{wall('numpy_' + tag) / wall('resotherm_' + tag):.1f}x")
    print(f"  CPU time (user+sys): resotherm {cpu('resotherm_' + tag):.2f} s, numpy {cpu('numpy_' + tag):.2f} s: "
          f"{cpu('numpy_' + tag) / cpu('resotherm_' + tag):.1f}x")
    r_read, r_comp = inner('resotherm_' + tag)
    print(f"  in memory (wall): resotherm {r_comp:.3f} s, numpy {ref['compute_s']:.3f} s: "
          f"{ref['compute_s'] / r_comp:.1f}x; reading: resotherm {r_read:.2f} s, pandas {ref['read_s']:.2f} s")
est = json.load(open(f"{d}/numpy_all_1M_estimate.json"))
allr = json.load(open(f"{d}/resotherm_all_1M.json"))
print(f"--taus all, 10^6 rows: resotherm {wall('resotherm_all_1M'):.2f} s for {len(allr['tau_s'])} taus; "
      f"numpy direct sum estimated {est['all_taus_estimate_s']:.0f} s")
PY

#!/bin/sh
# resotherm adev against numpy (bench/deviations_numpy.py) for the statistics
# hdev, ohdev, pdev, mtie, tierms, and mdev, tdev (STATS="..." for a subset). Octave taus on 10^6 rows and
# --taus all on 10^5 rows (numpy there: every EVERY-th tau, time scaled up,
# default 50, said "estimated"); wall time end to end (/usr/bin/time), best
# of REPEAT (default 1) after one unmeasured warm-up; the results must agree
# (printed: worst relative difference over the taus numpy computed).
# usage: bench/compare_deviations.sh [BUILD_DIR]   (data cached in /tmp/resotherm-bench)
set -eu
BUILD=${1:-build}
DIR=/tmp/resotherm-bench
HERE=$(dirname "$0")
mkdir -p "$DIR"
[ -f "$DIR/rate_1000000.csv" ] || /usr/bin/python3 "$HERE/make_adev_csv.py" "$DIR/rate_1000000.csv" 1000000
head -n 100002 "$DIR/rate_1000000.csv" > "$DIR/rate_100k.csv"
REPEAT=${REPEAT:-1}
EVERY=${EVERY:-50}
wall() {  # out-file, command...: best wall seconds
  out=$1; shift
  "$@" > /dev/null 2>&1
  best=
  for i in $(seq "$REPEAT"); do
    /usr/bin/time -f "%e" -o "$DIR/t.txt" "$@" > "$out" 2> /dev/null
    w=$(tail -n 1 "$DIR/t.txt")
    if [ -z "$best" ] || awk "BEGIN{exit !($w < $best)}"; then best=$w; cp "$out" "$out.best"; fi
  done
  mv "$out.best" "$out"
  echo "$best"
}
echo "machine: $(lscpu | grep 'Model name' | sed 's/ \+/ /g'), $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-7s %-14s %10s %10s %8s %12s\n" stat grid resotherm_s numpy_s speedup worst_rel
for s in ${STATS:-hdev ohdev pdev mtie tierms mdev tdev}; do
  for g in octave all; do
    if [ $g = octave ]; then csv=$DIR/rate_1000000.csv; every=1; else csv=$DIR/rate_100k.csv; every=$EVERY; fi
    r=$(wall "$DIR/r_${s}_$g.json" "$BUILD/resotherm" adev --input "$csv" --col rate_dph --rate-hz 100 --stat $s --taus $g --json)
    n=$(wall "$DIR/n_${s}_$g.json" /usr/bin/python3 "$HERE/deviations_numpy.py" "$csv" rate_dph $s 100 $g $every)
    /usr/bin/python3 - "$DIR/r_${s}_$g.json" "$DIR/n_${s}_$g.json" "$s" "$g" "$r" "$n" <<'PY'
import json, sys
r, n = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
s, g, rw, nw = sys.argv[3], sys.argv[4], float(sys.argv[5]), float(sys.argv[6])
ours = dict(zip(r["m"], r["deviation"]))
worst = max(abs(ours[m] / v - 1) for m, v in zip(n["m"], n["deviation"]) if v != 0)
if n["estimated"]:  # numpy ran every EVERY-th tau: its compute time scaled up, plus its read
    nw = n["read_s"] + n["compute_s"]
tag = " (est.)" if n["estimated"] else ""
print(f"{s:<7} {g + ' ' + str(len(r['m'])):<14} {rw:10.2f} {nw:10.2f}{tag} {nw / rw:7.1f}x {worst:12.2e}")
PY
  done
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"

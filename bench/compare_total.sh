#!/bin/sh
# The total family and Theo1 end to end: `resotherm adev --stat X --json`
# against bench/total_numpy.py (numpy.loadtxt + the same statistics in
# numpy, O(N*m) per tau where resotherm is too) on bench/make_adev_csv.py
# records. Wall and CPU (user + sys) seconds by /usr/bin/time: on a shared,
# loaded machine the CPU time is the fairer measure (resotherm uses both
# cores, numpy one). The results must agree to 1e-9 relative with the same
# n_terms. For --taus all the numpy side computes every 50th tau only
# (all:50) and its time is multiplied by 50 (marked "est.").
# usage: [BIG=1] bench/compare_total.sh [BUILD_DIR]     (data cached in /tmp/resotherm-bench)
set -eu
BUILD=${1:-build}
DIR=/tmp/resotherm-bench
HERE=$(dirname "$0")
mkdir -p "$DIR"
for rows in 10000 100000 1000000; do
  [ -f "$DIR/total_$rows.csv" ] || /usr/bin/python3 "$HERE/make_adev_csv.py" "$DIR/total_$rows.csv" "$rows"
done

timed() {  # out, command...: prints "wall cpu"
  out=$1; shift
  /usr/bin/time -f "%e %U %S" -o "$DIR/time.txt" "$@" > "$out"
  awk '{printf "%.2f %.2f", $1, $2 + $3}' "$DIR/time.txt"
}

run() {  # stat taus rows [numpy grid|skip]
  csv=$DIR/total_$3.csv
  rt=$(timed "$DIR/rt.json" "$BUILD/resotherm" adev --input "$csv" --col rate_dph --rate-hz 100 --stat "$1" --taus "$2" --json)
  ntau=$(/usr/bin/python3 -c "import json; print(len(json.load(open('$DIR/rt.json'))['tau_s']))")
  if [ "${4:-$2}" = skip ]; then
    echo "$1 --taus $2 N=$3 ($ntau tau): resotherm wall/cpu $rt s; numpy not run"
    return
  fi
  np=$(timed "$DIR/np.json" /usr/bin/python3 "$HERE/total_numpy.py" "$csv" rate_dph 100 "$1" "${4:-$2}")
  /usr/bin/python3 - "$1" "$2" "$3" "$ntau" "$rt" "$np" "$DIR" <<'PY'
import json, sys
stat, taus, rows, ntau, rt, np_, d = sys.argv[1:]
a = json.load(open(d + "/rt.json")); b = json.load(open(d + "/np.json"))
at = {t: (v, n) for t, v, n in zip(a["tau_s"], a["deviation"], a["n_terms"])}
worst = 0.0
for t, v, n in zip(b["tau_s"], b["deviation"], b["n_terms"]):
    ours, terms = min(at.items(), key=lambda kv: abs(kv[0] - t))[1]
    assert terms == n, "n_terms differ"
    worst = max(worst, abs(v / ours - 1))
assert worst < 1e-9, worst
rw, rc = map(float, rt.split()); nw, nc = map(float, np_.split())
est = ""
if b["every"] > 1:  # numpy computed every K-th tau: K times its compute part (wall and CPU)
    nw += (b["every"] - 1) * b["compute_s"]; nc += (b["every"] - 1) * b["compute_cpu_s"]; est = " (est.)"
# /usr/bin/time counts in 0.01 s: below that the ratio is a lower bound
ratio = lambda n, r: f"{n / r:.1f}x" if r > 0 else f">{n / 0.01:.0f}x"
print(f"{stat} --taus {taus} N={rows} ({ntau} tau): resotherm wall/cpu {rw:.2f}/{rc:.2f} s, "
      f"numpy{est} {nw:.2f}/{nc:.2f} s, ratio wall {ratio(nw, rw)} cpu {ratio(nc, rc)}, max rel diff {worst:.1e}")
PY
}

run totdev octave 1000000
run totdev all 100000 all:50
for s in totdev mtotdev ttotdev htotdev theo1; do run $s octave 10000; done
run theo1 octave 100000 skip
run theo1 all 10000 all:50     # the lag-product sums (theo1_lag_sums.hpp) against numpy's direct ones
run theo1 all 100000 skip
for s in mtotdev htotdev; do run $s octave 100000 skip; done
for s in mtotdev htotdev; do run $s all 10000 all:50; done  # lag products (subsequence_lag_sums.hpp)
# BIG=1: octave tau on 10^6 samples for the O(N*m) ones too (minutes each; numpy not run)
if [ "${BIG:-0}" = 1 ]; then for s in mtotdev htotdev theo1; do run $s octave 1000000 skip; done; fi

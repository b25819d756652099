#!/usr/bin/env bash
# Batch throughput against `calibrate` run once per file, sequentially, on
# the same simulated lot, and the database's share of a unit's time
# (docs/benchmarks.md, "batch and the calibration database").
# Usage: tools/bench_batch.sh [path/to/resotherm] [units]
# With RESOTHERM_BENCH_PG_URL (a libpq URI of an existing database) the lot
# also goes into PostgreSQL, with --jobs 1 and 2; with RESOTHERM_BENCH_PG_DATA
# (the server's data folder, for postmaster.pid) also the server's CPU time
# (its exited backends are counted in the postmaster's children's time).
set -euo pipefail
R=$(realpath "${1:-build/resotherm}")
N=${2:-30}
W=$(mktemp -d /tmp/resotherm-bench-batch-XXXXXX)
trap 'rm -rf "$W"' EXIT
now() { date +%s.%N; }
# wall and CPU (user + system) of one command, the command's last three lines
timed() { /usr/bin/time -f "  (wall %e s, CPU %U + %S s)" -o "$W/time" "$@" | tail -3; cat "$W/time"; }
"$R" simulate --scenario paper-chamber --lot "$N" --seed 5 --out "$W/lot" 2>/dev/null
echo "lot: $N units of paper-chamber ($(wc -l < "$W/lot/U001.csv") rows each); load before: $(cut -d' ' -f1-3 /proc/loadavg)"
t0=$(now)
for f in "$W"/lot/U*.csv; do
  "$R" calibrate --input "$f" --unit-id "$(basename "$f" .csv)" --bias-order 2 --out "$W/model.json" >/dev/null
done
t1=$(now)
echo "calibrate x $N, sequential: $(echo "$t1 - $t0" | bc -l | cut -c1-6) s"
for jobs in 1 2; do
  rm -f "$W"/line.db*
  echo "batch --jobs $jobs into SQLite:"
  timed "$R" batch --input-dir "$W/lot" --db "sqlite:$W/line.db" --jobs "$jobs" --bias-order 2
done
# utime + stime + cutime + cstime of the postmaster, clock ticks
server_ticks() { awk '{print $14 + $15 + $16 + $17}' "/proc/$(head -1 "$RESOTHERM_BENCH_PG_DATA/postmaster.pid")/stat"; }
if [ -n "${RESOTHERM_BENCH_PG_URL:-}" ]; then
  for jobs in 1 2; do
    echo "batch --jobs $jobs into PostgreSQL:"
    [ -n "${RESOTHERM_BENCH_PG_DATA:-}" ] && s0=$(server_ticks)
    timed "$R" batch --input-dir "$W/lot" --db "$RESOTHERM_BENCH_PG_URL" --jobs "$jobs" --bias-order 2
    [ -n "${RESOTHERM_BENCH_PG_DATA:-}" ] &&
      echo "  (server CPU $(echo "($(server_ticks) - $s0) / $(getconf CLK_TCK)" | bc -l | cut -c1-5) s)"
  done
fi
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"

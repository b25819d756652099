#!/bin/sh
# A PX4 ULog end to end: `resotherm adev --topic` (the topic read into
# memory) against the two-step way (`resotherm convert` to CSV, then adev
# on the CSV) and against pyulog + numpy (bench/adev_pyulog.py), on
# `resotherm simulate --scenario paper-static` written as a ULog at RATE_HZ
# for DURATION_S (sensor_gyro: timestamp µs, x, y, z rad/s). Wall time and
# peak RSS by /usr/bin/time -v, best of REPEAT runs after one warm-up, as
# bench/compare_adev.sh; the results must agree to 1e-7 relative (pyulog
# keeps float32 exactly, resotherm reads a float as its shortest text, as
# `convert` writes it). Then `resotherm noise` on the three axes.
# usage: bench/compare_ulog.sh [BUILD_DIR] [RATE_HZ] [DURATION_S]
#        (PYTHONPATH is set to ../shared/ref/pyulog for pyulog)
set -eu
BUILD=${1:-build}
RATE=${2:-1000}
DURATION=${3:-3600}
HERE=$(cd "$(dirname "$0")" && pwd)
PYULOG=${PYULOG:-$HERE/../../shared/ref/pyulog}
DIR=/tmp/resotherm-bench
mkdir -p "$DIR"
ULG=$DIR/static_${RATE}hz_${DURATION}s.ulg
[ -f "$ULG" ] || "$BUILD/resotherm" simulate --scenario paper-static --rate-hz "$RATE" --duration "$DURATION" --out "$ULG"
cat "$ULG" > /dev/null  # the same warm page cache for every side
REPEAT=${REPEAT:-3}

. "$HERE/measure.sh"

# convert the topic to CSV, then adev on it: what a ULog cost before it was
# read in memory. (The CSV's timestamp is in µs, read as s: its tau_s are
# 10^6 times larger, the deviations, which do not depend on tau0, the same.)
TWO_STEP="'$BUILD/resotherm' convert --input '$ULG' --topic sensor_gyro --out '$DIR/two_step.csv' 2> /dev/null &&
  '$BUILD/resotherm' adev --input '$DIR/two_step.csv' --col x --time-col timestamp --json"

echo "machine: $(lscpu | grep 'Model name' | sed 's/ \+/ /g'), $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "file: $ULG ($(du -m "$ULG" | cut -f1) MiB, $RATE Hz for $DURATION s)"
measure resotherm_adev "$BUILD/resotherm" adev --input "$ULG" --topic sensor_gyro --col x --json
measure two_step sh -c "$TWO_STEP"
measure pyulog_numpy env PYTHONPATH="$PYULOG:$HERE" /usr/bin/python3 "$HERE/adev_pyulog.py" "$ULG" sensor_gyro x
measure resotherm_noise "$BUILD/resotherm" noise --input "$ULG" --topic sensor_gyro --col x,y,z --format json
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"

/usr/bin/python3 - "$DIR" <<'PY'
import json, re, sys
d = sys.argv[1]
def wall(name):
    v = re.search(r"Elapsed \(wall clock\).*: (\S+)", open(f"{d}/{name}.time").read()).group(1).split(":")
    return sum(float(x) * 60 ** i for i, x in enumerate(reversed(v)))
ours = json.load(open(f"{d}/resotherm_adev.json"))
two = json.load(open(f"{d}/two_step.json"))
ref = json.load(open(f"{d}/pyulog_numpy.json"))
assert ours["adev"] == two["adev"], "the topic in memory and its CSV differ"
worst = max(abs(a / b - 1) for a, b in zip(ours["adev"], ref["adev"]))
print(f"{len(ours['adev'])} taus; in memory = through CSV to the bit; against pyulog + numpy worst relative "
      f"difference {worst:.2e}", "OK" if worst < 1e-7 else "MISMATCH")
print(f"adev end to end: in memory {wall('resotherm_adev'):.2f} s, convert + adev {wall('two_step'):.2f} s "
      f"({wall('two_step') / wall('resotherm_adev'):.1f}x), pyulog + numpy {wall('pyulog_numpy'):.2f} s "
      f"(read {ref['read_s']:.2f} s + compute {ref['compute_s']:.2f} s; {wall('pyulog_numpy') / wall('resotherm_adev'):.1f}x)")
print(f"noise of x, y, z end to end: {wall('resotherm_noise'):.2f} s")
PY

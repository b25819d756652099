#!/bin/sh
# The float entry point's cost on a Cortex-M4F (docs/benchmarks.md): code
# size (arm-none-eabi-nm --size), the straight-line instructions from the
# disassembly, and instructions per sample counted by QEMU (-icount shift=0:
# one instruction per ns of virtual time, SysTick at 25 MHz = 1 tick per 40
# instructions) with tests/firmware/target/bench_main.c.
# usage: tools/cortex_m4_cost.sh [BUILD_DIR]   (needs gcc-arm-none-eabi, qemu-system-arm)
set -eu
build=${1:-build}
exe="$build/resotherm"
t=tests/firmware/target
work="$build/cortex_m4_cost"
rm -rf "$work"
mkdir -p "$work"
cpu="-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16"
# The seed paper's gyro, simulated and calibrated as in the README.
"$exe" simulate --scenario paper-chamber --seed 1 --out "$work/chamber.csv" >/dev/null
"$exe" calibrate --input "$work/chamber.csv" --out "$work/model.json" >/dev/null
"$exe" export --model "$work/model.json" --format c --prefix rtm --out "$work"
arm-none-eabi-gcc -std=c99 -pedantic -Wall -Wextra -Werror $cpu -O2 -ffp-contract=off -ffunction-sections \
  -c "$work/rtm.c" -o "$work/rtm.o"
echo "== code size (bytes, literal pool included)"
arm-none-eabi-nm --size-sort --size -t d "$work/rtm.o"
echo "== rtm_compensate_f32"
arm-none-eabi-objdump -d -j .text.rtm_compensate_f32 "$work/rtm.o" | sed -n '/<rtm_compensate_f32>:/,$p'
n=$(arm-none-eabi-objdump -d -j .text.rtm_compensate_f32 "$work/rtm.o" |
  awk -F'\t' '/^ +[0-9a-f]+:\t/ && $3 !~ /^\.word/ {n++; if ($3 ~ /^bx/) {print n; exit}}')
echo "straight-line instructions up to and including bx lr: $n"
common="$cpu -O2 -ffunction-sections -fno-tree-loop-distribute-patterns -Wall -Wextra -Werror"
arm-none-eabi-gcc -std=c99 $common -DRTM_F32=rtm_compensate_f32 -I"$work" -c "$t/bench_main.c" -o "$work/bench.o"
arm-none-eabi-gcc -std=gnu99 $common -c "$t/startup.c" -o "$work/startup.o"
arm-none-eabi-gcc $cpu -nostdlib -nostartfiles -T "$t/mps2_an386.ld" -Wl,--gc-sections \
  "$work/startup.o" "$work/bench.o" "$work/rtm.o" -lgcc -o "$work/bench.elf"
timeout 120 qemu-system-arm -M mps2-an386 -icount shift=0 -nographic -monitor none -serial none \
  -chardev file,id=sh,path="$work/bench.txt" -semihosting-config enable=on,target=native,chardev=sh \
  -kernel "$work/bench.elf"
cat "$work/bench.txt"
awk '{ n = $2; w = $4 * 40 / n; o = $6 * 40 / n;
       printf "QEMU -icount: %.2f instructions per loop iteration with the call, %.2f without: %.2f per sample\n", w, o, w - o }' \
  "$work/bench.txt"

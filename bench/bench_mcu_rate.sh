#!/bin/sh
# Instructions per simulated second of the Fig. 2 scene on the Cortex-M4F
# (issue 17): examples/mcu/main.c built with MCU_RATE_KEY / MCU_RATE_VALUE
# (one phase: pre-stress, then pr_advance over 1 s) at n = N, run under
# QEMU's mps2-an386 with -icount shift=0 (the SysTick counts instructions,
# calibrated by main.c's known loop), as tests/test_mcu.sh does. Prints the
# instructions per simulated second and the time at 168 MHz at CPI 1.0 and
# 1.5. Needs arm-none-eabi-gcc (newlib) and qemu-system-arm (make test-mcu
# installs them). Not part of make test.
# usage: sh bench/bench_mcu_rate.sh BUILD_DIR N KEY VALUE [RHO_INF] [cycles]   (KEY dt or rtol;
# RHO_INF the stepper's rho_inf, 0 (BDF2) when not given)
# With "cycles" it also runs QEMU with its instruction log and prices the
# stepping phase's executed instructions with the Cortex-M4 cycle table
# (bench/mcu_cycles.py): a CPI estimated from the mix instead of assumed.
# That run takes a minute or two per 1e8 instructions.
set -u
B=${1:-build}/mcu_rate; N=${2:-24}; KEY=${3:-rtol}; VAL=${4:-3e-3}; RHO=0; CYC=${5:-}
if [ $# -ge 5 ] && [ "$5" != cycles ]; then RHO=$5; CYC=${6:-}; fi
mkdir -p "$B"
D=examples/mcu
ARCH="-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16"
arm-none-eabi-gcc $ARCH -std=c99 -O2 -DPHOTOROD_REAL=float -DMCU_N="$N" -DMCU_RATE_KEY="\"$KEY\"" \
    -DMCU_RATE_VALUE="\"$VAL\"" -DMCU_RATE_RHO="\"$RHO\"" -ffunction-sections -fdata-sections -Wl,--gc-sections -nostartfiles \
    --specs=nano.specs --specs=nosys.specs -T $D/mps2_an386.ld -o "$B/rate.elf" $D/startup.c $D/main.c -lm || exit 1
timeout 900 qemu-system-arm -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$B/rate.elf" > "$B/qemu.txt" 2>&1
grep -q '^result=ok$' "$B/qemu.txt" || { echo "bench_mcu_rate: the run failed"; cat "$B/qemu.txt"; exit 1; }
top() { sed -n "s/^$1=//p" "$B/qemu.txt" | head -n 1; }
awk -v tk="$(top ticks_steps)" -v ci="$(top calibration_insns)" -v ct="$(top calibration_ticks)" -v st="$(top steps)" \
    -v nw="$(top newton)" -v n="$N" -v k="$KEY" -v v="$VAL" -v r="$RHO" 'BEGIN {
    i = tk * ci / ct
    printf "n = %d, %s = %s, rho_inf = %s: %d steps, %d Newton iterations (pre-stress included) in 1 s; %.4g instructions per simulated second; at 168 MHz %.2f s (CPI 1.0), %.2f s (CPI 1.5)\n", n, k, v, r, st, nw, i, i / 168e6, 1.5 * i / 168e6 }'
if [ "$CYC" = cycles ]; then
    OUT=$(timeout 3000 qemu-system-arm -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native -icount shift=0 -kernel "$B/rate.elf" \
        -d in_asm,exec,nochain -D /dev/stdout 2>/dev/null | python3 "$(dirname "$0")/mcu_cycles.py")
    echo "$OUT"
    awk -v c="$(echo "$OUT" | sed -n 's/.*CPI //p')" -v tk="$(top ticks_steps)" -v ci="$(top calibration_insns)" \
        -v ct="$(top calibration_ticks)" 'BEGIN { if (c > 0) printf "at 168 MHz with that CPI: %.2f s per simulated second\n", c * tk * ci / ct / 168e6 }'
fi

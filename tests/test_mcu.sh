#!/bin/sh
# The Cortex-M4F build (issue 16): examples/mcu/main.c, the Fig. 2 scene in
# float from a static buffer, built with arm-none-eabi-gcc (newlib, hard
# float, -Wdouble-promotion -Wvla -Werror) and run under QEMU's mps2-an386
# with -icount; checked against the host float build of the same main.c:
#   - the midpoint after 1 s (and after the full light model's and the free
#     swimmer's steps) equal to the host's within 1e-4 relative
#     (|difference| / |host midpoint|)
#   - no double-precision libm call and no soft-double helper (__aeabi_d*,
#     __*df*) anywhere in the linked image, scene parsing included
#   - the step path's painted peak stack at most 2 KiB (reduced and full light
#     model on the circle, full on a square section, the free swimmer's
#     bordered step)
# and reports code size, .data/.bss, pr_sim_size, the peak stacks and the
# instructions per step. Installs Debian's gcc-arm-none-eabi,
# libnewlib-arm-none-eabi and qemu-system-arm when they are missing and this
# is a root shell with apt-get (CI and a fresh machine); otherwise says why
# it skips.
# usage: sh tests/test_mcu.sh BUILD_DIR
set -u
B=${1:-build}/mcu
mkdir -p "$B"
have_tools() { command -v arm-none-eabi-gcc >/dev/null 2>&1 && command -v qemu-system-arm >/dev/null 2>&1 &&
               printf '#include <math.h>\nint main(void){return 0;}\n' | arm-none-eabi-gcc --specs=nosys.specs -x c - -o "$B/probe.elf" >/dev/null 2>&1; }
if ! have_tools; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "test-mcu: installing gcc-arm-none-eabi, libnewlib-arm-none-eabi and qemu-system-arm (Debian packages)"
        (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
            gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm) >/dev/null 2>&1
    fi
fi
if ! have_tools; then
    echo "test-mcu: skipped: no arm-none-eabi-gcc with newlib or no qemu-system-arm (and they could not be installed)"
    exit 0
fi

ARCH="-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16"
WARN="-std=c99 -Wall -Wextra -pedantic -Werror -Wdouble-promotion -Wvla"
D=examples/mcu
pass=0; fail=0
ok() { echo "test-mcu: ok: $1"; pass=$((pass + 1)); }
bad() { echo "test-mcu: FAILED: $1"; fail=$((fail + 1)); }

echo "arm-none-eabi-gcc $ARCH $WARN -O2 -DPHOTOROD_REAL=float ... -o $B/mcu.elf $D/startup.c $D/main.c -lm"
arm-none-eabi-gcc $ARCH $WARN -O2 -DPHOTOROD_REAL=float -ffunction-sections -fdata-sections -Wl,--gc-sections \
    -nostartfiles --specs=nano.specs --specs=nosys.specs -T $D/mps2_an386.ld -o "$B/mcu.elf" \
    $D/startup.c $D/main.c -lm || { echo "test-mcu: FAILED: the Cortex-M4F build"; exit 1; }
${CC:-cc} $WARN -O2 -DPHOTOROD_REAL=float -o "$B/mcu_host" $D/main.c -lm || { echo "test-mcu: FAILED: the host build"; exit 1; }
"$B/mcu_host" > "$B/host.txt" || bad "the host build of main.c did not finish the scene"

# -icount shift=0: the virtual clock advances 1 ns per instruction, so the
# SysTick (on that clock) counts instructions; the time bound is wall time
timeout 600 qemu-system-arm -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$B/mcu.elf" > "$B/qemu.txt" 2>&1
rc=$?
[ $rc = 0 ] && grep -q '^result=ok$' "$B/qemu.txt" && ok "the image ran under qemu-system-arm -M mps2-an386" ||
    { bad "qemu-system-arm exit $rc"; cat "$B/qemu.txt"; }

# the midpoint, phase by phase (x_exact=M*2^E lines are exact)
for p in reduced full free; do
    d=$(awk -v p=$p '
        FNR == 1 { f++ }
        /^phase=/ { ph = substr($0, 7) }
        ph == p && /^mid_[xyz]_exact=/ {
            split($0, kv, "="); split(kv[2], me, "\\*2\\^"); v = me[1] * 2 ^ me[2]
            c = substr(kv[1], 5, 1); val[f, c] = v
        }
        END {
            dn = 0; hn = 0
            for (i = 0; i < 3; i++) { c = substr("xyz", i + 1, 1); e = val[1, c] - val[2, c]; dn += e * e; hn += val[2, c] ^ 2 }
            if (hn == 0) print "nan"; else printf "%.3e\n", sqrt(dn / hn)
        }' "$B/qemu.txt" "$B/host.txt")
    echo "test-mcu: $p light model: midpoint |qemu - host| / |host| = $d"
    awk -v d="$d" 'BEGIN { exit !(d != "nan" && d + 0 <= 1e-4) }' && ok "$p midpoint within 1e-4 of the host float build" ||
        bad "$p midpoint differs from the host float build by $d (more than 1e-4)"
done

# no double arithmetic in the image: soft-double helpers and double libm calls
arm-none-eabi-nm "$B/mcu.elf" | awk '{ print $NF }' | sort -u > "$B/symbols.txt"
grep -E '^(__aeabi_(d[a-z0-9]+|cd[a-z0-9]+|f2d|u?i2d|u?l2d)|__[a-z0-9]*df[0-9]*|__ieee754_[a-z0-9_]*[^f]|__kernel_[a-z0-9_]*[^f]|(sin|cos|tan|asin|acos|atan|atan2|sinh|cosh|tanh|sqrt|cbrt|hypot|exp|exp2|expm1|log|log2|log10|log1p|pow|fabs|floor|ceil|round|trunc|fmod|ldexp|frexp|modf|scalbn|copysign|strtod|atof|_dtoa_r))$' \
    "$B/symbols.txt" > "$B/double_symbols.txt"
if [ -s "$B/double_symbols.txt" ]; then bad "double-precision symbols in the image: $(tr '\n' ' ' < "$B/double_symbols.txt")"
else ok "nm: no __aeabi_d* or other soft-double helper, no double libm call in the image"; fi

# the report
val() { sed -n "/^phase=$1\$/,/^result=/p" "$B/qemu.txt" | sed -n "s/^$2=//p" | head -n 1; }
top() { sed -n "s/^$1=//p" "$B/qemu.txt" | head -n 1; }
cal_i=$(top calibration_insns); cal_t=$(top calibration_ticks)
arm-none-eabi-size -A "$B/mcu.elf" > "$B/size.txt"
sec() { awk -v s="$1" '$1 == s { print $2 }' "$B/size.txt"; }
# the library's own share: the symbols of photorod.h (pr_..., not the example's pr_mcu_...)
arm-none-eabi-nm -S -t d "$B/mcu.elf" | awk '
    NF == 4 && $4 ~ /^pr_/ && $4 !~ /^pr_mcu_/ { if ($3 ~ /[tT]/) t += $2; else if ($3 ~ /[rR]/) r += $2; else if ($3 ~ /[dD]/) d += $2; else if ($3 ~ /[bB]/) b += $2 }
    END { printf "library (photorod.h symbols): code %d, constants %d, .data %d, .bss %d bytes\n", t, r, d, b }' > "$B/library.txt"
echo "== test-mcu report (Cortex-M4F, arm-none-eabi-gcc -O2, float, n = $(sed -n 's/^#define MCU_N \([0-9]*\).*/\1/p' $D/main.c), dt 1 ms)"
echo "image: .text $(sec .text) (code + constants, newlib's libm and string functions included), .data $(sec .data), .bss $(sec .bss) bytes (.bss holds the example's $(top buffer_bytes)-byte sim buffer)"
cat "$B/library.txt"
echo "pr_sim_size: n 16 $(top pr_sim_size_n16_reduced), n 32 $(top pr_sim_size_n32_reduced) (reduced light model); n 16 $(top pr_sim_size_n16_full), n 32 $(top pr_sim_size_n32_full) (full) bytes"
echo "instruction clock: SysTick on QEMU's -icount shift=0 clock, calibrated: $cal_i instructions = $cal_t ticks"
for p in reduced full full_square free; do
    st=$(val $p steps); tk=$(val $p ticks_steps)
    ips=$(awk -v tk="$tk" -v ci="$cal_i" -v ct="$cal_t" -v st="$st" 'BEGIN { printf "%.0f", tk * ci / ct / st }')
    est=$(awk -v i="$ips" 'BEGIN { printf "%.2f s at CPI 1.0, %.2f s at CPI 1.5", i * 1000 / 168e6, i * 1000 * 1.5 / 168e6 }')
    echo "$p: peak stack setup $(val $p stack_setup) bytes, step path $(val $p stack_step) bytes; $ips instructions per step ($st steps); per simulated second (1000 steps) at 168 MHz: $est"
done
ss=$(val reduced stack_step); sf=$(val full stack_step); sq=$(val full_square stack_step); sb=$(val free stack_step)
[ -n "$ss" ] && [ "$ss" -le 2048 ] && [ -n "$sf" ] && [ "$sf" -le 2048 ] && [ -n "$sq" ] && [ "$sq" -le 2048 ] &&
    [ -n "$sb" ] && [ "$sb" -le 2048 ] &&
    ok "step-path peak stack at most 2 KiB (reduced $ss, full $sf, full square $sq, free swimmer $sb bytes)" ||
    bad "step-path peak stack above 2 KiB (reduced ${ss:-?}, full ${sf:-?}, full square ${sq:-?}, free swimmer ${sb:-?} bytes)"
echo "test-mcu: $pass passed, $fail failed"
[ $fail = 0 ]

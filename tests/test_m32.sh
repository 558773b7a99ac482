#!/bin/sh
# The 32-bit build (issue 13: size computations must not wrap on a 32-bit
# size_t): the test runner compiled with gcc -m32, run natively or under
# qemu-i386, in double and float, on the tests that concern sizes and
# integer ranges. Installs Debian's gcc-multilib and qemu-user when they are
# missing and this is a root shell with apt-get (CI and a fresh machine);
# otherwise says why it skips.
# usage: sh tests/test_m32.sh BUILD_DIR
set -u
B=${1:-build}
mkdir -p "$B"
probe="$B/m32_probe.c"
printf 'int main(void){return 0;}\n' > "$probe"
can_build() { gcc -m32 -static -o "$B/m32_probe" "$probe" >/dev/null 2>&1; }
runner=""
find_runner() {
    if "$B/m32_probe" >/dev/null 2>&1; then runner=""; return 0; fi
    if command -v qemu-i386 >/dev/null 2>&1 && qemu-i386 "$B/m32_probe" >/dev/null 2>&1; then runner="qemu-i386"; return 0; fi
    return 1
}
if ! can_build || ! find_runner; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
        echo "test-m32: installing gcc-multilib and qemu-user (Debian packages)"
        (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq gcc-multilib qemu-user) >/dev/null 2>&1
    fi
fi
if ! can_build; then echo "test-m32: skipped: gcc -m32 cannot build (no multilib, and it could not be installed)"; exit 0; fi
if ! find_runner; then echo "test-m32: skipped: cannot run i386 binaries (no qemu-i386)"; exit 0; fi
fail=0
for prec in double float; do
    flag=""; [ "$prec" = float ] && flag="-DPHOTOROD_REAL=float"
    gcc -std=c99 -Wall -Wextra -pedantic -Werror -O2 -m32 -static $flag -o "$B/test_photorod_m32_$prec" tests/test_photorod.c -lm || exit 1
    for t in test_api_sim_size_overflow_checked test_photo_pulse_phase_of_many_periods test_api_sim_init_in_caller_memory \
             test_api_scene_set test_rod_time_is_exact test_band_random_small; do
        $runner "$B/test_photorod_m32_$prec" "$t" | tail -n 1 | grep -q '^1 passed, 0 failed$' || { echo "test-m32: $prec: $t FAILED"; fail=1; }
    done
    echo "test-m32: $prec build (32-bit size_t${runner:+, under $runner}) done"
done
exit $fail

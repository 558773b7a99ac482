#!/bin/sh
# tests/test_sweep.sh - the sweep tool gives the same CSV bytes serial, with
# OpenMP on two threads, and split into shards and concatenated (issue 7).
#   tests/test_sweep.sh SERIAL_SWEEP [OPENMP_SWEEP]
# A small 3 x 2 grid (n 12, dt 2 ms, 3 s: the whirls measure frequencies and
# forces, and the two points at -100 W/m^2 are error rows), so it takes a few
# seconds; it also checks the SVGs, the error rows, and that bad input exits
# with status 2. The serial runs set OMP_NUM_THREADS=1 in case SERIAL_SWEEP
# was itself built with OpenMP (make OPENMP=1).
set -u
serial=$1
omp=${2:-}
dir=$(mktemp -d "${TMPDIR:-/tmp}/photorod_sweep.XXXXXX") || exit 1
trap 'rm -rf "$dir"' EXIT
fail=0
args="--n 12 --dt 0.002 --t_end 3 --sweep intensity=-100:500:3 --sweep psi1=0,30"
OMP_NUM_THREADS=1
export OMP_NUM_THREADS

check() { # check NAME CONDITION...
    name=$1; shift
    if "$@"; then echo "ok   sweep: $name"; else echo "FAIL sweep: $name"; fail=1; fi
}

"$serial" $args --out "$dir/serial.csv" --plot frequency_hz,mean_Fx_N~frequency_hz \
    --svg "$dir/f.svg,$dir/fx.svg" 2>/dev/null
check "serial run writes 6 rows" test "$(wc -l < "$dir/serial.csv")" -eq 7
check "4 points ran, with periods measured" test "$(grep -c ',whirling,.*,ok$\|,coupled-flapping-whirling,.*,ok$' "$dir/serial.csv")" -eq 4
check "2 error rows (intensity -100)" test "$(grep -c '^[01],-100,[0-9]*,,.*out-of-range' "$dir/serial.csv")" -eq 2
# --orbit 1: the periodic orbit's columns (PHYSICS.md 16.6); an error row keeps the column count
"$serial" --n 8 --dt 0.002 --t_end 4 --sweep intensity=-100:200:2 --orbit 1 --out "$dir/orbit.csv" 2>/dev/null
check "--orbit 1: the header names orbit_period_s, orbit_largest_mu, orbit_status before status" \
    grep -q ',newton_iters,orbit_period_s,orbit_largest_mu,orbit_status,status$' "$dir/orbit.csv"
check "--orbit 1: every row has the header's number of fields" \
    awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' "$dir/orbit.csv"
# (in float the shooting map's rounding may stop Newton: a "failed CODE" status is then allowed)
case "$serial" in *float*) may_fail=1 ;; *) may_fail=0 ;; esac
check "--orbit 1: the whirl's orbit is stable and its period is 1 / frequency_hz to 1e-4" \
    awk -F, -v may_fail=$may_fail '$3 == "whirling" && $(NF - 1) == "ok" { d = $18 * $4 - 1; ok = (d < 1e-4 && d > -1e-4 && $19 < 1 && $19 > 0) }
             $3 == "whirling" && may_fail && $(NF - 1) ~ /^failed -[0-9]+$/ && $18 == "" { ok = 1 }
             END { exit !ok }' "$dir/orbit.csv"
"$serial" --sweep D=1.2e-2,15e-6 --t_end 0.01 --out "$dir/d.csv" 2>/dev/null
check "an inconsistent scene names its field" grep -q '^0,1.2e-2,.*inconsistent.*: D$' "$dir/d.csv"
check "both SVGs written" test -s "$dir/f.svg" -a -s "$dir/fx.svg"

for N in 2 4 7; do # 7 shards of 6 points: one is empty
    : > "$dir/cat$N.csv"
    i=0
    while [ $i -lt $N ]; do
        "$serial" $args --shard $i/$N --out "$dir/part$i.csv" 2>/dev/null
        cat "$dir/part$i.csv" >> "$dir/cat$N.csv"
        i=$((i + 1))
    done
    check "$N shards concatenated = serial" cmp -s "$dir/serial.csv" "$dir/cat$N.csv"
done

if [ -n "$omp" ]; then
    OMP_NUM_THREADS=2 "$omp" $args --out "$dir/omp.csv" 2>/dev/null
    check "OpenMP (2 threads) = serial" cmp -s "$dir/serial.csv" "$dir/omp.csv"
    OMP_NUM_THREADS=2 "$omp" $args --shard 1/2 --out "$dir/omp1.csv" 2>/dev/null
    "$serial" $args --shard 0/2 --out "$dir/ser0.csv" 2>/dev/null
    cat "$dir/ser0.csv" "$dir/omp1.csv" > "$dir/mixed.csv"
    check "serial shard + OpenMP shard = serial" cmp -s "$dir/serial.csv" "$dir/mixed.csv"
else
    echo "skip sweep: OpenMP identity (the compiler has no OpenMP)"
fi

for bad in "--sweep nokey=1:2:3" "--sweep intensity=1:2" "--sweep intensity=a,b" "--shard 2/2 --sweep n=8,12" \
           "--sweep intensity=1,2 --plot nocolumn" "--sweep intensity=1,2 --plot frequency_hz --svg a.svg,b.svg"; do
    "$serial" $bad > /dev/null 2>&1
    rc=$?
    check "bad input '$bad' exits 2" test $rc -eq 2
done
exit $fail

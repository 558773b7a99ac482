#!/bin/sh
# bench/bench_sweep.sh - OpenMP speed-up of the sweep tool: a 64-point sweep
# (the seed's Fig. 3A scene over intensity 50..500 W/m^2 x psi1 0..60 deg,
# 0.5 s each from the pre-stress, n 32, dt 1 ms) on 1 thread and on THREADS
# threads (2), REPS times (9) alternately; the best wall time of each (the
# least disturbed by other work on the host: identical runs here vary by
# 10-20%, drifting over tens of seconds, which is also why the runs are
# short), the speed-up of the bests, the median of the speed-ups of
# neighbouring pairs of runs, and a check that all runs wrote the same CSV
# bytes. For scale, the machine's own limit: the same 16 points as one
# process alone and as two copies side by side.
#   bench/bench_sweep.sh OPENMP_SWEEP [THREADS [REPS]]
set -u
sweep=$1
threads=${2:-2}
reps=${3:-9}
dir=$(mktemp -d "${TMPDIR:-/tmp}/photorod_bench_sweep.XXXXXX") || exit 1
trap 'rm -rf "$dir"' EXIT
args="--sweep intensity=50:500:16 --sweep psi1=0:60:4 --t_end 0.5"

now() { date +%s.%N; }
elapsed() { echo "$1 $2" | awk '{printf "%.2f", $2 - $1}'; }
run() { # run THREADS CSV [EXTRA]: prints the wall time in seconds
    t0=$(now)
    OMP_NUM_THREADS=$1 "$sweep" $args ${3:-} --out "$2" 2>/dev/null || { echo "sweep failed" >&2; exit 1; }
    elapsed "$t0" "$(now)"
}
stats() { # best and median of the numbers on stdin
    sort -n | awk '{v[NR] = $1} END {printf "%.2f %.2f", v[1], v[int((NR + 1) / 2)]}'
}

echo "sweep of 64 points (Fig. 3A scene, 0.5 s each), $(nproc 2>/dev/null || echo '?') cores, $reps runs each"
same=yes
: > "$dir/t1"; : > "$dir/tn"; : > "$dir/ratio"
r=0
while [ $r -lt "$reps" ]; do
    a=$(run 1 "$dir/one.csv")
    b=$(run "$threads" "$dir/many$r.csv")
    echo "$a" >> "$dir/t1"; echo "$b" >> "$dir/tn"
    echo "$a $b" | awk '{printf "%.4f\n", $1 / $2}' >> "$dir/ratio"
    cmp -s "$dir/one.csv" "$dir/many$r.csv" || same=NO
    r=$((r + 1))
done
s1=$(stats < "$dir/t1"); sn=$(stats < "$dir/tn"); sr=$(stats < "$dir/ratio")
echo "threads  best_s  median_s  points_per_s(best)"
echo "$s1 $sn $sr" | awk -v n="$threads" '{printf "1        %6.2f  %7.2f  %5.2f\n%-8d %6.2f  %7.2f  %5.2f\n", $1, $2, 64 / $1, n, $3, $4, 64 / $3;
    printf "speed-up on %d threads: %.2fx (bests), %.2fx (median of %d pairs; lowest pair %.2fx)\n", n, $1 / $3, $6, '"$reps"', $5}'
echo "same CSV bytes in every run: $same"

# the machine's limit: 16 points alone, then two copies of it at once
t0=$(now); OMP_NUM_THREADS=1 "$sweep" $args --shard 0/4 --out "$dir/a.csv" 2>/dev/null; ta=$(elapsed "$t0" "$(now)")
t0=$(now)
OMP_NUM_THREADS=1 "$sweep" $args --shard 0/4 --out "$dir/b.csv" 2>/dev/null &
OMP_NUM_THREADS=1 "$sweep" $args --shard 0/4 --out "$dir/c.csv" 2>/dev/null
wait
tb=$(elapsed "$t0" "$(now)")
echo "$ta $tb" | awk '{printf "two independent processes side by side: %.2f s against %.2f s alone: the machine gives %.2fx\n", $2, $1, 2 * $1 / $2}'
[ "$same" = yes ]

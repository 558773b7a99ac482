#!/bin/sh
# tests/test_examples.sh - the examples under hostile input and failing outputs (issue 13).
#   sh tests/test_examples.sh BUILD_DIR
# BUILD_DIR holds the example binaries whirl, flap, swim, buckle, sweep (a double or a float
# build). Every run here is refused at once or is a tiny scene (n 4, dt 0.05 s, 0.2 s), so the
# whole script takes a few seconds. It checks
#   - step counts beyond the limit (1e9 steps of dt, EX_MAX_STEPS in examples/common.h) exit 2
#     with a message naming --t_end and --dt, before any output (they used to be converted to
#     long with undefined behaviour, and the run then took one step and exited 0);
#   - a summary, a --help text, a CSV or an SVG that cannot be written (stdout on /dev/full, a
#     file that is a link to /dev/full) exits 3 with a message (stdout used to be unchecked);
#   - --out naming a regular file says it is not a directory (exit 3);
#   - values that were not computed print as none, never nan;
#   - the examples' own options with negative, zero, huge, NaN, inf or missing values, unknown
#     options and stray arguments exit 2, never crash, never exit 0;
#   - --t_transient after --t_end exits 2 (nothing would be measured).
# Prints one line per check and "N passed, N failed"; exits 1 if any check failed.
set -u
if [ $# -ne 1 ] || [ ! -d "$1" ]; then
    echo "usage: sh tests/test_examples.sh BUILD_DIR (with whirl flap swim buckle sweep in it)" >&2
    exit 2
fi
B=$1
for e in whirl flap swim buckle sweep mix orbit; do
    if [ ! -x "$B/$e" ]; then echo "test_examples: $B/$e: no such program (build the examples first)" >&2; exit 2; fi
done
dir=$(mktemp -d "${TMPDIR:-/tmp}/photorod_examples.XXXXXX") || exit 2
trap 'rm -rf "$dir"' EXIT
pass=0
fail=0
OMP_NUM_THREADS=1
export OMP_NUM_THREADS
Q="--n 4 --dt 0.05 --t_end 0.2" # a tiny scene: a run takes milliseconds

# check NAME CONDITION...: one line, counted
check() {
    name=$1; shift
    if "$@"; then echo "ok   $name"; pass=$((pass + 1)); else echo "FAIL $name"; fail=$((fail + 1)); fi
}
# every run is bounded: a step count the program does not refuse would run for days
# (timeout gives status 124, which no check accepts)
if command -v timeout > /dev/null 2>&1; then limit="timeout 20"; else limit=""; fi
# run PROGRAM ARGS...: stdout to $dir/out, stderr to $dir/err, status in $rc
run() { $limit "$@" > "$dir/out" 2> "$dir/err"; rc=$?; }
# run_full PROGRAM ARGS...: the same with stdout on /dev/full
run_full() { $limit "$@" > /dev/full 2> "$dir/err"; rc=$?; }
is() { [ "$rc" -eq "$1" ]; }           # the status was $1
quiet() { [ ! -s "$dir/out" ]; }       # nothing on stdout
says() { grep -q -- "$1" "$dir/err"; } # stderr has $1
one_line() { [ "$(wc -l < "$dir/err")" -eq 1 ]; }
refused() { is 2 && quiet && one_line; } # exit 2, one line on stderr, no summary
no_nan() { ! grep -qi '=-\{0,1\}nan' "$dir/out"; }
has() { grep -q "^$1\$" "$dir/out"; }

# ---- 1. step counts beyond the limit, and below one step ----------------------------------
for e in whirl flap swim; do
    run "$B/$e" --n 4 --t_end 0
    check "$e --t_end 0 (no step to take) exits 2 before any output" refused
    run "$B/$e" --n 4 --dt 10 --t_end 0.2
    check "$e --dt 10 --t_end 0.2 (one step would run past t_end) exits 2" eval 'refused && says "less than one step"'
done
for e in whirl flap swim; do
    run "$B/$e" --t_end 1e9 --dt 1e-10
    check "$e --t_end 1e9 --dt 1e-10 (1e19 steps) exits 2 before any output" refused
    check "$e: the message names --t_end, --dt and the limit" eval 'says "--t_end" && says "--dt" && says "limit of 1e+09 steps"'
    run "$B/$e" --t_end 1e9 --dt 1e-300
    check "$e --dt 1e-300 (t_end/dt beyond any integer, or dt 0 in float) exits 2" refused
    run "$B/$e" --n 4 --t_end 1000001 --dt 0.001
    check "$e: 1000001000 steps (just above 1e9) exits 2" refused
done
run "$B/sweep" --sweep n=4 --t_end 1e9 --dt 1e-10
check "sweep --t_end 1e9 --dt 1e-10 exits 2 before running a point" eval 'refused && says "--t_end" && says "--dt"'
run "$B/sweep" --n 4 --t_end 1e9 --sweep dt=0.05,1e-10
check "sweep with one swept dt too small for t_end exits 2" eval 'refused && says "point"'
run "$B/sweep" --n 4 --dt 1e-10 --sweep t_end=0.01,1e9
check "sweep with one swept t_end too long for dt exits 2" eval 'refused && says "point 1"'

# ---- 2. output that cannot be written ------------------------------------------------------
if [ -w /dev/full ]; then
    for e in whirl flap swim buckle; do
        run_full "$B/$e" $Q
        check "$e > /dev/full exits 3" is 3
        check "$e > /dev/full says so on stderr" says "error writing to stdout"
        run_full "$B/$e" --help
        check "$e --help > /dev/full exits 3" is 3
    done
    run_full "$B/sweep" $Q --sweep n=4
    check "sweep > /dev/full exits 3" is 3
    run_full "$B/sweep" --help
    check "sweep --help > /dev/full exits 3" is 3
    # a CSV and an SVG that cannot be written: the file is a link to /dev/full
    for f in prestress.csv prestress.svg; do
        rm -rf "$dir/o"; mkdir "$dir/o"; ln -s /dev/full "$dir/o/$f"
        run "$B/buckle" --out "$dir/o"
        check "buckle: $f on /dev/full exits 3, naming the file" eval 'is 3 && says "$f: error writing"'
    done
    for f in series.csv cycle.svg kappa0.svg; do
        rm -rf "$dir/o"; mkdir "$dir/o"; ln -s /dev/full "$dir/o/$f"
        run "$B/whirl" $Q --out "$dir/o"
        check "whirl: $f on /dev/full exits 3, naming the file" eval 'is 3 && says "$f: error writing"'
    done
    for f in series.csv series.svg; do
        rm -rf "$dir/o"; mkdir "$dir/o"; ln -s /dev/full "$dir/o/$f"
        run "$B/flap" $Q --out "$dir/o"
        check "flap: $f on /dev/full exits 3, naming the file" eval 'is 3 && says "$f: error writing"'
    done
    rm -rf "$dir/o"; mkdir "$dir/o"; ln -s /dev/full "$dir/o/force_spatial.svg"
    run "$B/swim" $Q --swimmer spatial --out "$dir/o"
    check "swim: force_spatial.svg on /dev/full exits 3, naming the file" eval 'is 3 && says "force_spatial.svg: error writing"'
    for e in whirl flap; do
        rm -rf "$dir/o"; mkdir "$dir/o"; ln -s /dev/full "$dir/o/frame_000001.vtp"
        run "$B/$e" $Q --vtk "$dir/o"
        check "$e --vtk: frame_000001.vtp on /dev/full exits 3, naming the file" eval 'is 3 && says "frame_000001.vtp: error writing"'
    done
    rm -rf "$dir/o"; mkdir "$dir/o"; ln -s /dev/full "$dir/o/series.pvd"
    run "$B/whirl" $Q --vtk "$dir/o"
    check "whirl --vtk: series.pvd on /dev/full exits 3, naming the file" eval 'is 3 && says "series.pvd: error writing"'
    ln -s /dev/full "$dir/full.csv"
    run "$B/sweep" $Q --sweep n=4 --out "$dir/full.csv"
    check "sweep --out on /dev/full exits 3, naming the file" eval 'is 3 && says "full.csv: error writing"'
else
    echo "skip output checks: no writable /dev/full on this system"
fi

# ---- 3. --out naming a regular file ------------------------------------------------------
: > "$dir/plain"
for e in whirl flap swim buckle; do
    run "$B/$e" $Q --out "$dir/plain"
    check "$e --out FILE exits 3: not a directory (not 'File exists')" eval 'is 3 && quiet && says "is not a directory" && ! says "File exists"'
done
for e in whirl flap swim; do
    run "$B/$e" $Q --vtk "$dir/plain"
    check "$e --vtk FILE exits 3 before the run: not a directory" eval 'is 3 && quiet && says "is not a directory"'
    for a in "--vtk_every -1" "--vtk_every nan" "--vtk_every 1e10" "--vtk"; do
        run "$B/$e" $Q $a
        check "$e $a exits 2" refused
    done
done
run "$B/whirl" $Q --out "$dir/plain/sub"
check "whirl --out FILE/sub exits 3: FILE is not a directory" eval 'is 3 && says "plain: exists and is not a directory"'

# ---- 4. values not computed print none -----------------------------------------------------
run "$B/whirl" $Q
check "whirl (eig off) runs" is 0
check "whirl: min_lowest_eigenvalue=none" has "min_lowest_eigenvalue=none"
check "whirl: t_min_lowest_eigenvalue=none, min_lowest_eigenvalue_noturn=none" \
    eval 'has "t_min_lowest_eigenvalue=none" && has "min_lowest_eigenvalue_noturn=none"'
check "whirl: no value prints nan" no_nan
run "$B/flap" $Q --eig_every 0
check "flap --eig_every 0: min_lowest_eigenvalue=none, no nan" eval 'is 0 && has "min_lowest_eigenvalue=none" && no_nan'
run "$B/flap" $Q --t_transient 0.1 --eig_every 2
check "flap --eig_every 2: the minimum is a number" eval 'is 0 && grep -q "^min_lowest_eigenvalue=-\{0,1\}[0-9]" "$dir/out" && no_nan'
run "$B/swim" $Q --t_transient 0.1 --swimmer spatial --eig_every 1000
check "swim: an eigenvalue only before the transient: min_lowest_eigenvalue=none" \
    eval 'is 0 && has "min_lowest_eigenvalue=none" && no_nan'
run "$B/buckle"
check "buckle: no value prints nan" eval 'is 0 && no_nan'

# ---- 5. hostile values of the examples' own options ---------------------------------------
for e in whirl flap; do
    for a in "--snapshots 0" "--snapshots -1" "--snapshots 65" "--snapshots 1e9" "--snapshots nan" \
             "--snapshots inf" "--snapshots 1.5" "--snapshots 99999999999999999999"; do
        run "$B/$e" $Q $a
        check "$e $a exits 2" refused
    done
done
run "$B/flap" $Q --planar_only 2
check "flap --planar_only 2 exits 2" refused
run "$B/flap" $Q --planar_only -1
check "flap --planar_only -1 exits 2" refused
for e in whirl flap swim; do
    for a in "--eig_every -1" "--eig_every nan" "--eig_every inf" "--eig_every 1e3" "--eig_every 4294967297" \
             "--t_transient -1" "--t_transient nan" "--t_transient inf" "--t_transient -inf" "--t_transient 1e300" \
             "--t_transient 1e-400" "--t_transient 0x" "--t_transient 5" "--t_end"; do
        run "$B/$e" $Q $a
        check "$e $a exits 2" refused
    done
    run "$B/$e" $Q --t_transient 0.2
    check "$e --t_transient = --t_end still runs" is 0
done
for e in whirl flap swim buckle sweep mix; do
    for a in "--out" "--bogus 1" "--bogus" "-x" "stray" "--" "--n" "--n -3" "--n nan" "--dt 0" "--dt -1" "--dt inf" \
             "--t_end -1" "--t_end nan" "--out --n 4" "--out ''"; do
        eval "run \"\$B/\$e\" $a"
        check "$e $a exits 2" refused
    done
done
run "$B/swim" $Q --swimmer nobody
check "swim --swimmer nobody exits 2" refused
run "$B/swim" $Q --bead_radius 1e-4 --mu 0
check "swim --bead_radius with --mu 0 (no bead drag) exits 2" refused
run "$B/sweep" $Q --sweep n=4 --t_transient 0.5
check "sweep --t_transient after --t_end exits 2" refused
run "$B/sweep" --n 4 --sweep t_end=0.1,0.3 --dt 0.05 --t_transient 0.2
check "sweep: --t_transient after one point's t_end exits 2, naming it" eval 'refused && says "point 0"'
run "$B/sweep" --n 4 --dt 0.05 --t_end 0.1 --sweep intensity=1e308:-1e308:3
check "sweep intensity=1e308:-1e308:3: the middle point is 0 and runs" eval 'is 0 && grep -q "^1,0,.*,ok$" "$dir/out"'
run "$B/sweep" --n 4 --dt 0.05 --t_end 0.1 --sweep intensity=0:1e9:2 --sweep psi1=-360,360
check "sweep at the ends of the ranges exits 0 with 4 rows" eval 'is 0 && [ "$(wc -l < "$dir/out")" -eq 5 ] && no_nan'

# ---- the runs that should work still do -----------------------------------------------------
for e in whirl flap swim buckle; do
    run "$B/$e" $Q
    check "$e on a tiny scene exits 0 with a summary" eval 'is 0 && grep -q "^n=4$" "$dir/out"'
done
rm -rf "$dir/o"
run "$B/whirl" $Q --snapshots 1 --eig_every 1 --out "$dir/o/deep/er"
check "whirl --snapshots 1 --eig_every 1 --out a/new/dir writes its files" eval 'is 0 && [ -s "$dir/o/deep/er/cycle.svg" ] && [ -s "$dir/o/deep/er/eig.svg" ]'

for e in whirl flap swim; do
    rm -rf "$dir/v"
    run "$B/$e" $Q --vtk "$dir/v" --vtk_every 3
    # 4 steps: frames at steps 0 and 3 and the last (4); swim: per swimmer
    f="$dir/v"; [ "$e" = swim ] && f="$dir/v/spatial"
    check "$e --vtk --vtk_every 3: 3 frames listed in series.pvd" \
        eval 'is 0 && [ "$(grep -c "<DataSet " "$f/series.pvd")" -eq 3 ] && [ -s "$f/frame_000002.vtp" ] && has "vtk=$dir/v"'
done

# ---- mix: its own options, a tiny run, its files ---------------------------------------------
MQ="--n 8 --dt 0.004 --t_transient 1 --periods 1 --tracers 50 --blob 10 --ftle 4 --ftle_periods 0.5"
for a in "--scene nowhere" "--tracers 1" "--tracers nan" "--blob 0" "--periods 0" "--periods -1" "--periods inf" \
         "--steps_per_period 2" "--ftle 5" "--ftle -2" "--ftle_periods 0" "--wall_z 2" "--wall_z nan" "--compare 2" \
         "--ftle_periods 5 --periods 1"; do
    run "$B/mix" $MQ $a
    check "mix $a exits 2" refused
done
rm -rf "$dir/m"
run "$B/mix" $MQ --out "$dir/m" --vtk "$dir/m/vtk"
check "mix on a tiny scene writes its files, segregation starts at 1" \
    eval 'is 0 && has "segregation_start=1" && no_nan && [ -s "$dir/m/measures.csv" ] && [ -s "$dir/m/tracers.svg" ] && [ -s "$dir/m/ftle.svg" ] && [ -s "$dir/m/vtk/series.pvd" ]'
check "mix: measures.csv has a header and a row per tracer step and the start" \
    test "$(wc -l < "$dir/m/measures.csv")" -eq "$(( $(sed -n 's/^tracer_steps=//p' "$dir/out") + 2 ))"
run "$B/mix" $MQ --wall_z 0
check "mix --wall_z 0 (the clamps on the plane) exits 3, naming the flow" eval 'is 3 && says "pr_flow_velocity"'
run "$B/mix" $MQ --wall_z -0.004 --ftle 0
check "mix --wall_z -0.004 runs" is 0
run "$B/mix" --n 4 --dt 0.05 --t_transient 0.1 --light_model off --periods 1 --ftle 0
check "mix with the light off: nothing to mix, exit 3 with a message" eval 'is 3 && says "does not move periodically"'
if [ -w /dev/full ]; then
    rm -rf "$dir/o"; mkdir "$dir/o"; ln -s /dev/full "$dir/o/measures.csv"
    run "$B/mix" $MQ --ftle 0 --out "$dir/o"
    check "mix: measures.csv on /dev/full exits 3, naming the file" eval 'is 3 && says "measures.csv: error writing"'
fi

# ---- Fig. 2 J-L in numbers: closed forms of symmetric scenes -------------------------------
# A square fiber lit along the X axis (psi1 0) turns as a rigid body about X (light, section and
# clamps are symmetric under turns by 90 degrees about X, and the steady whirl keeps the shape):
# its angular speed is uniform (min = max = mean) and its velocity purely tangential.
run "$B/whirl" --n 16 --dt 0.002 --t_end 3 --t_transient 2 --Lb 0.95 --phi 120 --intensity 500 --psi1 0 --psi2 0 \
    --section square --width 15e-6 --thickness 15e-6
val() { sed -n "s/^$1=//p" "$dir/out"; }
check "square fiber lit along X: whirling" has "motion=whirling"
check "square fiber lit along X: angular speed min and max within 1e-3 of the mean" \
    awk -v a="$(val angular_speed_mean_turns_s)" -v lo="$(val angular_speed_min_turns_s)" \
        -v hi="$(val angular_speed_max_turns_s)" 'BEGIN { exit !(a > 0 && (hi - lo) < 1e-3 * a && lo > 0.999 * a && hi < 1.001 * a) }'
check "square fiber lit along X: radial and axial speeds below 1e-4 of the tangential" \
    awk -v r="$(val radial_speed_ratio)" -v x="$(val axial_speed_ratio)" 'BEGIN { exit !(r >= 0 && r < 1e-4 && x >= 0 && x < 1e-4) }'
# With the light off nothing moves after the pre-stress: no angular speed to measure
run "$B/whirl" $Q --light_model off
check "whirl with the light off: the speed ratios are none, not nan" \
    eval 'is 0 && has "radial_speed_ratio=none" && has "axial_speed_ratio=none" && no_nan'

# ---- the free swimmer (issue 15): swim --free 1, light schedules ---------------------------
FQ="--free 1 --swimmer spatial --n 8 --dt 0.002 --t_end 2 --t_transient 1"
run "$B/swim" --free 1 --bead_radius 0 $Q
check "swim --free 1 --bead_radius 0 (no bead to carry the clamps) exits 2 naming bead_radius" \
    eval 'refused && says "bead_radius"'
run "$B/swim" --free 1 --mu 0 $Q
check "swim --free 1 --mu 0 (nothing to swim in) exits 2 naming mu" eval 'refused && says "mu"'
run "$B/swim" $Q --psi1 5:30,1:40
check "swim --psi1 5:30,1:40 (times not increasing) exits 2" refused
run "$B/swim" $Q --psi1 0:30,1:400
check "swim --psi1 0:30,1:400 (a value out of range) exits 2" refused
run "$B/swim" $FQ
check "swim --free 1: runs, a speed and an efficiency, no nan" \
    eval 'is 0 && has "free=1" && no_nan && [ -n "$(val speed_um_s)" ] && [ -n "$(val efficiency)" ]'
steady_x=$(val trail_x_end_m); steady_turn=$(val heading_change_rad)
run "$B/swim" $FQ --psi1 0:30,1:30,1.1:150
check "swim --free 1: a schedule reversing the light at 1 s reverses the swimmer along X" \
    awk -v h="$(val trail_x_half_m)" -v e="$(val trail_x_end_m)" -v s="$steady_x" \
        'BEGIN { exit !(h * (e - h) < 0 && (s - h) * (e - h) < 0) }'
run "$B/swim" $FQ --psi1 0:30,1:30,1.1:60
check "swim --free 1: a schedule tilting the light at 1 s turns the heading (more than twice the steady turn)" \
    awk -v t="$(val heading_change_rad)" -v s="$steady_turn" 'BEGIN { exit !(t > 2 * s && s >= 0) }'
rm -rf "$dir/fo"
run "$B/swim" $FQ --out "$dir/fo"
check "swim --free 1 --out: the series, the force and the trail" \
    eval 'is 0 && [ -s "$dir/fo/series_spatial.csv" ] && [ -s "$dir/fo/trail_spatial.svg" ] && [ -s "$dir/fo/force_spatial.svg" ]'

# ---- error-controlled steps in the examples (issue 17): --rtol, dt the sampling interval ----------
# the Fig. 2 whirl at n 12 over 3 s: fixed steps of tau/100 as the reference; rtol 1e-3 sampled
# every 0.1 s must match it to 10 rtol (bench/RESULTS.md measures 1.3e-3 at rtol 1e-3) in more
# steps than samples, where fixed steps of 0.1 s are far off (so the check can tell them apart)
run "$B/whirl" --n 12 --t_end 3 --dt 0.001
f_fixed=$(val frequency_hz)
run "$B/whirl" --n 12 --t_end 3 --dt 0.1
f_coarse=$(val frequency_hz)
check "whirl --dt 0.1 (fixed) is more than 5% off fixed tau/100 steps ($f_coarse against $f_fixed Hz)" \
    awk -v a="$f_fixed" -v b="$f_coarse" 'BEGIN { d = (b - a) / a; exit !(a > 0 && (d > 0.05 || d < -0.05)) }'
run "$B/whirl" --n 12 --t_end 3 --dt 0.1 --rtol 1e-3
check "whirl --rtol 1e-3 --dt 0.1 runs, whirls, and takes more steps than it samples" \
    eval 'is 0 && has "motion=whirling" && [ "$(val steps_taken)" -gt "$(val steps)" ] && no_nan'
check "whirl --rtol 1e-3 --dt 0.1: the frequency of fixed tau/100 steps to 1e-2 ($(val frequency_hz) Hz)" \
    awk -v a="$f_fixed" -v b="$(val frequency_hz)" 'BEGIN { d = (b - a) / a; exit !(a > 0 && d < 1e-2 && d > -1e-2) }'
# more steps taken than samples (swim's keys carry the swimmer's name: PREFIX)
took() { [ "$(val "$1"steps_taken)" -gt "$(val "$1"steps)" ]; }
run "$B/flap" --n 8 --t_end 1 --dt 0.1 --rtol 1e-2
check "flap --rtol 1e-2 --dt 0.1 runs in more steps than samples" eval 'is 0 && took "" && no_nan'
run "$B/swim" --n 8 --t_end 1 --dt 0.1 --rtol 1e-2
check "swim --rtol 1e-2 --dt 0.1 runs in more steps than samples" eval 'is 0 && took planar_ && took spatial_ && no_nan'
run "$B/swim" --n 8 --t_end 1 --dt 0.1 --rtol 1e-2 --free 1
check "swim --free 1 --rtol 1e-2 runs in more steps than samples" eval 'is 0 && has "free=1" && took planar_ && took spatial_ && no_nan'
for e in orbit mix; do
    run "$B/$e" --rtol 1e-3
    check "$e --rtol 1e-3 exits 2: it takes fixed steps" eval 'refused && says "fixed steps"'
done
run "$B/sweep" --n 4 --t_end 0.2 --dt 0.05 --rtol 1e-3 --orbit 1 --sweep intensity=100:200:2
check "sweep --orbit 1 --rtol 1e-3 exits 2: the orbit needs fixed steps" eval 'refused && says "fixed steps"'

# ---- the periodic orbit (build/orbit, PHYSICS.md 16.6): a small whirl, n 8, dt 2 ms ---------
OQ="--n 8 --dt 0.002 --t_run 4 --multipliers 4 --krylov 12"
for v in -1 0 nan inf 1e300 x ""; do
    run "$B/orbit" --t_run "$v"
    check "orbit --t_run '$v' exits 2" refused
done
run "$B/orbit" $OQ --multipliers 12
check "orbit --multipliers 12 --krylov 12 (not below krylov) exits 2" refused
run "$B/orbit" --n 8 --dt 0.002 --t_run 4 --intensity 0
check "orbit in the dark (nothing moves) exits 1, saying so" eval 'is 1 && says "no periodic motion"'
rm -rf "$dir/orb"
run "$B/orbit" $OQ --out "$dir/orb"
check "orbit: a small whirl converges and is orbitally stable" eval 'is 0 && has "orbit=orbitally_stable" && no_nan'
check "orbit: the trivial multiplier is 1 to 1e-2 and along the flow (float: 4e-3 off)" \
    awk -v r="$(val trivial_re)" -v a="$(val trivial_along_flow)" 'BEGIN { exit !(r > 0.99 && r < 1.01 && a > 0.95) }'
check "orbit: its frequency is the tracker's to 1e-4" \
    awk -v d="$(val orbit_vs_tracker)" 'BEGIN { exit !(d < 1e-4 && d > -1e-4) }'
check "orbit --out: orbit.csv, multipliers.csv (trivial + 4 rows) and multipliers.svg with the unit circle" \
    eval '[ -s "$dir/orb/orbit.csv" ] && [ "$(wc -l < "$dir/orb/multipliers.csv")" -eq 6 ] && grep -q "unit circle" "$dir/orb/multipliers.svg"'
if [ -w /dev/full ]; then
    run_full "$B/orbit" $OQ
    check "orbit > /dev/full exits 3" is 3
    rm -rf "$dir/o"; mkdir "$dir/o"; ln -s /dev/full "$dir/o/multipliers.svg"
    run "$B/orbit" $OQ --out "$dir/o"
    check "orbit: multipliers.svg on /dev/full exits 3, naming the file" eval 'is 3 && says "multipliers.svg: error writing"'
fi

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

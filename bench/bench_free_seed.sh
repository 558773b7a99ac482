#!/bin/sh
# bench/bench_free_seed.sh - the seed's Fig. 6 swimmers set free (issue 15): for bead radii
# a = 5, 10, 20, 50, 100 um, the planar (phi 0) and spatial (phi 120) swimmers of build/swim
# (Lb 0.95, 500 W/m^2, psi1 30, psi2 0, water; n 32, dt 1 ms, 6 s, means after 2 s) with
# --free 1, against the clamped swimmer's decoupled estimate (the seed's bead): V_dec =
# -mean F_x / (6 pi mu a) with F the clamped fiber's mean propulsive force. Prints a markdown
# table: speed |V| and its component V_x along the swim axis, in um/s and body lengths/s, the
# ratio V_x / V_dec, the body's mean rotation rate and its roll about its axis, the whirl of
# the midpoint relative to the body and to the lab, the free fiber's mean force, efficiency.
#   sh bench/bench_free_seed.sh [BUILD_DIR]
B=${1:-build}
T=${TMPDIR:-/tmp}/bench_free_seed.$$
echo "| swimmer | a [um] | speed [um/s] | V_x [um/s] | body lengths/s | V_dec [um/s] | V_x / V_dec | rotation [rad/s] | roll [rad/s] | whirl in body [rad/s] | whirl in lab [rad/s] | free mean F [nN] | efficiency |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for sw in planar spatial; do
    "$B/swim" --swimmer $sw > $T || exit 1
    Fc=$(sed -n 's/^mean_Fx_N=//p' $T)
    for a in 5 10 20 50 100; do
        "$B/swim" --free 1 --swimmer $sw --bead_radius ${a}e-6 > $T || exit 1
        awk -F= -v sw=$sw -v a=$a -v Fc="$Fc" '{ v[$1] = $2 } END {
            F = sqrt(v["mean_Fx_N"]^2 + v["mean_Fy_N"]^2 + v["mean_Fz_N"]^2);
            Vd = -Fc / (6 * 3.14159265358979 * 1e-3 * a * 1e-6) * 1e6;
            printf "| %s | %s | %.3g | %.3g | %.3g | %.3g | %.3g | %.3g | %.3g | %.3g | %.3g | %.3g | %.2g |\n", sw, a,
                v["speed_um_s"], v["velocity_x_um_s"], v["speed_body_lengths_s"], Vd, v["velocity_x_um_s"] / Vd,
                v["body_rotation_rate_rad_s"], v["body_roll_rate_rad_s"], v["whirl_rate_body_rad_s"],
                v["whirl_rate_lab_rad_s"], 1e9 * F, v["efficiency"] }' $T
    done
done
rm -f $T

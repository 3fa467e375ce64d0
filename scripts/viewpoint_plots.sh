#!/usr/bin/env bash
# Regenerates the numbers and plots of docs/viewpoint.md from the CMU clips:
#   build/apps/viewpoint_eval/viewpoint_eval at 25 Hz (optimiser w = 0.25, and w = 0.05 / 1.0),
#   then gnuplot (pngcairo) into docs/viewpoint/*.png.
# Usage: scripts/viewpoint_plots.sh [clip dir]   (default: $ACT_MOCAP_DIR or ../shared/mocap/cmu)
set -euo pipefail
cd "$(dirname "$0")/.."
clips=${1:-${ACT_MOCAP_DIR:-../shared/mocap/cmu}}
app=build/apps/viewpoint_eval/viewpoint_eval
out=build/viewpoint_eval
[ -x "$app" ] || cmake --build build -j2 --target viewpoint_eval
"$app" --clips "$clips" --out "$out" --rate 25 --weight 0.25 > /dev/null
for w in 0.05 1.0; do "$app" --clips "$clips" --out "${out}_w$w" --rate 25 --weight "$w" > /dev/null; done
mkdir -p docs/viewpoint
gnuplot <<GP
set terminal pngcairo size 1200,460 font "Sans,11"
set output "docs/viewpoint/change_cdf.png"
set multiplot layout 1,2 title "Frame-to-frame viewpoint change at 25 Hz, CMU clips (ideal tracking, actual poses)"
set logscale x; set xrange [0.01:100]; set yrange [0:1]; set grid
set xlabel "change of camera direction around the subject per frame (deg)"; set ylabel "fraction of frames <= x"
set key bottom right
do for [s in "slow fast"] {
  set title s." clips"
  plot "$out/cdf_change_".s."_nogate.dat" w l lw 2 t "PCA, no gate", \
       "$out/cdf_change_".s."_gate.dat" w l lw 2 t "PCA + gate (paper)", \
       "$out/cdf_change_".s."_optimiser.dat" w l lw 2 t "NLopt optimiser, w = 0.25", \
       "${out}_w1.0/cdf_change_".s."_optimiser.dat" w l lw 2 dt 2 t "NLopt optimiser, w = 1"
}
unset multiplot
set output "docs/viewpoint/fig11_error.png"
set multiplot layout 1,2 title "Viewpoint quality (paper Fig. 11 metric): camera line vs best-view line of the actual pose"
unset logscale x; set xrange [0:90]; set yrange [0:*]; set xtics 10
set style data histeps
set xlabel "angle error (deg)"; set ylabel "fraction of frames"; set key top right
do for [s in "slow fast"] {
  set title s." clips"
  plot "$out/hist_err_".s."_nogate.dat" u 1:2 lw 2 t "PCA, no gate", \
       "$out/hist_err_".s."_gate.dat" u 1:2 lw 2 t "PCA + gate (paper)", \
       "$out/hist_err_".s."_optimiser.dat" u 1:2 lw 2 t "optimiser, w = 0.25", \
       "${out}_w1.0/hist_err_".s."_optimiser.dat" u 1:2 lw 2 dt 2 t "optimiser, w = 1"
}
unset multiplot
set output "docs/viewpoint/epsilon.png"
set multiplot layout 2,1 title "epsilon = lambda2 / lambda3 (Eq. 6) per frame at 25 Hz; below 1.5 the gate keeps the previous viewpoint"
set logscale y; set yrange [1:50]; set xrange [*:*]; set xtics auto; set style data lines
set xlabel "t (s)"; set ylabel "epsilon"
set title "05\\\\_01 (walk)"
plot "$out/epsilon_05_01.dat" u 1:2 lw 1.5 t "epsilon", 1.5 lw 2 lc rgb "red" t "gate 1.5"
set title "05\\\\_02 (dance, expressive arms, pirouette)"
plot "$out/epsilon_05_02.dat" u 1:2 lw 1.5 t "epsilon", 1.5 lw 2 lc rgb "red" t "gate 1.5"
unset multiplot
GP
echo "wrote docs/viewpoint/{change_cdf,fig11_error,epsilon}.png; tables in $out/summary.md"

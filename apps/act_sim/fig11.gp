# Fig. 11 of the paper: the distribution of viewpoint quality (angle between the camera's
# viewing line and the best-view line of the actual pose, 15 degree bins), ACT vs Active
# Track, one panel per clip set. Written by act_sim into its output directory and run
# there as:  gnuplot -e "sets='slow fast'" fig11.gp   (reads fig11_<set>.dat, writes fig11.png)
if (!exists("sets")) sets = "all"
if (!exists("out")) out = "fig11.png"
n = words(sets)
set terminal pngcairo size (520 * n), 420 enhanced font "Sans,11"
set output out
set multiplot layout 1, n
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.85 border -1
set boxwidth 0.9
set yrange [0:1]
set ylabel "fraction of frames"
set xlabel "angle to the best view (degrees)"
set grid ytics
set key top right
do for [i = 1:n] {
  s = word(sets, i)
  f = sprintf("fig11_%s.dat", s)
  set title sprintf("%s motion: within 30 deg  ACT %.0f%%  Active Track %.0f%%", s, \
      100 * real(system(sprintf("awk 'NR==1{print $3}' %s", f))), 100 * real(system(sprintf("awk 'NR==1{print $4}' %s", f))))
  plot f using 2:xtic(1) title "ACT" lc rgb "#d62728", \
       "" using 3 title "Active Track" lc rgb "#1f77b4"
}
unset multiplot

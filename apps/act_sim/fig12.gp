# Fig. 12 of the paper: top view of both camera paths around the subject's path, with the
# viewing line (camera to subject) drawn every second. act_sim writes and runs it as:
#   gnuplot -e "act='act_frames.csv'; at='activetrack_frames.csv'; name='02_01'" fig12.gp
# Columns of the frames CSV: 2,3 drone x,y; 14,15 subject centre x,y; 1 time.
if (!exists("out")) out = "fig12.png"
if (!exists("name")) name = ""
if (!exists("every_n")) every_n = 25
set terminal pngcairo size 1100, 540 enhanced font "Sans,11"
set output out
set datafile separator ","
# One square frame for both panels, around both paths (same scale, comparable).
stats act every ::1 using 2:3 nooutput prefix "A"
stats at every ::1 using 2:3 nooutput prefix "B"
stats act every ::1 using 14:15 nooutput prefix "S"
xlo = A_min_x < B_min_x ? A_min_x : B_min_x; xlo = xlo < S_min_x ? xlo : S_min_x
xhi = A_max_x > B_max_x ? A_max_x : B_max_x; xhi = xhi > S_max_x ? xhi : S_max_x
ylo = A_min_y < B_min_y ? A_min_y : B_min_y; ylo = ylo < S_min_y ? ylo : S_min_y
yhi = A_max_y > B_max_y ? A_max_y : B_max_y; yhi = yhi > S_max_y ? yhi : S_max_y
half = 0.5 * ((xhi - xlo) > (yhi - ylo) ? (xhi - xlo) : (yhi - ylo)) + 0.5
xc = 0.5 * (xlo + xhi); yc = 0.5 * (ylo + yhi)
set xrange [xc - half : xc + half]
set yrange [yc - half : yc + half]
set multiplot layout 1, 2 title sprintf("Camera paths around the subject, top view: %s", name) noenhanced
set size ratio -1
set xlabel "x east (m)"
set ylabel "y north (m)"
set grid
set key bottom right font ",9"
do for [k = 1:2] {
  f = (k == 1) ? act : at
  set title (k == 1) ? "(a) ACT" : "(b) Active Track"
  plot f every ::1 using 14:15 with lines lw 2 lc rgb "#444444" title "subject", \
       f every every_n::1 using 2:3:($14-$2):($15-$3) with vectors nohead lc rgb "#bbbbbb" title "viewing line (1 s)", \
       f every ::1 using 2:3 with lines lw 2 lc rgb ((k == 1) ? "#d62728" : "#1f77b4") title "camera", \
       f every ::1::1 using 2:3 with points pt 7 ps 1.2 lc rgb "black" title "start"
}
unset multiplot

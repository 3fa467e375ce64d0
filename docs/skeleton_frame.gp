# One frame of a real CMU clip as act's 13-joint skeleton, 3D, in W (ENU, z up, m).
# Made by scripts/render-skeleton-frame.sh (act_mocap --frame-data, then this script):
#   gnuplot -e "amc='a.dat'; bvh='b.dat'; out='docs/skeleton_frame.png'" docs/skeleton_frame.gp
# Data files: index 0 joints (x y z name), index 1 limbs (x1 y1 z1 x2 y2 z2),
# index 2 hip path on the floor. The grey shadow is the limbs projected on z = 0.
set terminal pngcairo size 1400,760 font "Sans,11"
set output out
set termoption noenhanced
set multiplot layout 1,2 title "act 13-joint skeleton of CMU salsa 60_01 at t = 11.50 s (leading a turn) (W: ENU, z up, metres)" noenhanced
set view 68, 32, 1, 1
set view equal xyz
set xyplane at 0
set grid
set key top left
set xlabel "x east (m)"
set ylabel "y north (m)"
set zlabel "z up (m)" rotate parallel
set ticslevel 0
do for [k=1:2] {
  f = (k == 1) ? amc : bvh
  set title (k == 1) ? "60_01.amc + 60.asf: the subject's own skeleton" \
                     : "60_01_scaled.bvh: retargeted to a ~1.2 m template" noenhanced
  stats f index 0 using 1:2 nooutput
  cx = (STATS_min_x + STATS_max_x) / 2; cy = (STATS_min_y + STATS_max_y) / 2
  set xrange [cx - 0.6 : cx + 0.6]
  set yrange [cy - 0.6 : cy + 0.6]
  set zrange [0 : 1.8]
  splot f index 2 using 1:2:3 with lines lc rgb "#bbbbbb" lw 1 title "hip path, whole clip (floor)", \
        f index 1 using 1:2:(0):($4-$1):($5-$2):(0) with vectors nohead lc rgb "#d8d8d8" lw 3 notitle, \
        f index 1 using 1:2:3:($4-$1):($5-$2):($6-$3) with vectors nohead lc rgb "#1f5fa8" lw 3 title "limbs (act::kLimbs)", \
        f index 0 using 1:2:3 with points pt 7 ps 1.4 lc rgb "#d62728" title "13 joints", \
        f index 0 using 1:2:3:4 with labels noenhanced offset 1.2,0.4 font "Sans,8" notitle
}
unset multiplot

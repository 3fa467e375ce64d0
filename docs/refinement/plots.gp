# Plots of docs/refinement.md from the tables act_refine_eval writes (gnuplot, pngcairo).
# gnuplot -e "dir='build/refinement_eval'; png='docs/refinement'" docs/refinement/plots.gp
if (!exists("dir")) dir = "build/refinement_eval"
if (!exists("png")) png = "docs/refinement"
set terminal pngcairo size 1200,800 font "sans,11"
set datafile missing "NaN"
set grid

# Fig. 3: median one-step prediction error vs polynomial order, one line per window N
set output png."/fig3_median_vs_order.png"
set multiplot layout 2,3 title "One-step prediction at 30 Hz from the previous N ground-truth poses (median average limb distance)"
do for [set in "slow fast"] {
  do for [w in "200 0.001 0"] {
    set title set." clips, w = ".w." s^3"
    set xlabel "polynomial order n"
    set ylabel "median error [cm]"
    set yrange [0:*]
    plot for [i=2:6] dir."/fig3_".set."_w".w.".dat" using 1:(100*column(i)) with linespoints lw 2 \
         title "N = ".word("5 10 15 20 30", i-1)
  }
}
unset multiplot

# Same with the noisy refined history (stereo noise + voter, the planner's situation)
set output png."/fig3_noisy_median_vs_order.png"
set multiplot layout 2,3 title "One-step prediction at 30 Hz from the previous N refined noisy poses (median average limb distance to the truth)"
do for [set in "slow fast"] {
  do for [w in "200 0.01 0.001"] {
    set title set." clips, w = ".w." s^3"
    set xlabel "polynomial order n"
    set ylabel "median error [cm]"
    set yrange [0:12]
    plot for [i=7:11] dir."/fig3_".set."_w".w.".dat" using 1:(100*column(i)) with linespoints lw 2 \
         title "N = ".word("5 10 15 20 30", i-6)
  }
}
unset multiplot

# Fig. 3: error distributions (CDF) for the paper's and our configurations
set output png."/fig3_cdf.png"
set multiplot layout 1,2 title "Distribution of the one-step prediction error (ground-truth history, 30 Hz)"
do for [set in "slow fast"] {
  set title set." clips"
  set xlabel "average limb distance [cm]"
  set ylabel "fraction of frames with error <= x"
  set xrange [0:25]
  set yrange [0:1]
  set key bottom right
  plot dir."/fig3_samples_".set."_w200_N15_n5.dat" using (100*$1):2 with lines lw 2 title "N=15, n=5, w=200 (paper)", \
       dir."/fig3_samples_".set."_w0.001_N15_n5.dat" using (100*$1):2 with lines lw 2 title "N=15, n=5, w=0.001 (ours)", \
       dir."/fig3_samples_".set."_w0_N15_n5.dat" using (100*$1):2 with lines lw 2 title "N=15, n=5, w=0", \
       dir."/fig3_samples_".set."_w0.001_N5_n3.dat" using (100*$1):2 with lines lw 2 title "N=5, n=3, w=0.001", \
       dir."/fig3_samples_".set."_w0.001_N30_n6.dat" using (100*$1):2 with lines lw 2 title "N=30, n=6, w=0.001"
}
unset multiplot

# Fig. 8 analogue: reconstruction error distribution under stereo-like noise
set output png."/fig8_cdf.png"
set multiplot layout 1,2 title "Reconstruction error under stereo-like noise (mean joint distance to ground truth)"
do for [set in "slow fast"] {
  set title set." clips"
  set xlabel "mean joint distance [cm]"
  set ylabel "fraction of frames with error <= x"
  set xrange [0:40]
  set yrange [0:1]
  set key bottom right
  plot dir."/fig8_samples_".set."_raw.dat" using (100*$1):2 with lines lw 2 title "raw measurement", \
       dir."/fig8_samples_".set."_voter_paper.dat" using (100*$1):2 with lines lw 2 title "voter, paper (N=15, n=5, w=200)", \
       dir."/fig8_samples_".set."_voter_ours.dat" using (100*$1):2 with lines lw 2 title "voter, ours (w=0.001)", \
       dir."/fig8_samples_".set."_voter_paper_wholepose.dat" using (100*$1):2 with lines lw 2 dt 2 title "voter, whole pose", \
       dir."/fig8_samples_".set."_kalman.dat" using (100*$1):2 with lines lw 2 title "Kalman (CA, gated)"
}
unset multiplot

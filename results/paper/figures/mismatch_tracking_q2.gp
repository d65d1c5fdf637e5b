# koopctl plot: Joint 2: angle q2 and its reference (paper Fig. 3)
# From ../mismatch/report.json; re-run from this folder: gnuplot mismatch_tracking_q2.gp
set encoding utf8
set terminal pngcairo size 900,500 noenhanced font 'Sans,10'
set output 'mismatch_tracking_q2.png'
set datafile separator comma
set datafile columnheaders
set title 'Joint 2: angle q2 and its reference'
set xlabel 't [s]'
set ylabel 'q2 [rad]'
set grid
set key below center horizontal Left reverse spacing 1.1 width 2
set xrange [0:20]
plot '../mismatch/fosmc.csv' using 't':'q2' with lines lw 2.6 lc rgb '#0072B2' title 'fosmc', \
     '../mismatch/kfosmc.csv' using 't':'q2' with lines lw 2.2 lc rgb '#D55E00' title 'kfosmc', \
     '../mismatch/fosmc.csv' using 't':'q2_ref' with lines lw 1.5 dt 2 lc rgb 'black' title 'reference q2_ref'

# koopctl reproduce: Held-out episode: joint 1 velocity dq1, truth and 50-step model predictions
# re-run from this folder: gnuplot prediction_dq1.gp
set encoding utf8
set terminal pngcairo size 900,500 noenhanced font 'Sans,10'
set output 'prediction_dq1.png'
set datafile separator comma
set datafile columnheaders
set title 'Held-out episode: joint 1 velocity dq1, truth and 50-step model predictions'
set xlabel 't [s]'
set ylabel 'dq1 [rad/s]'
set grid
set key below center horizontal Left reverse spacing 1.1 width 2
stats '../identification/prediction.csv' using 'dq1' nooutput
pad = 0.25 * (STATS_max - STATS_min)
set yrange [STATS_min - pad : STATS_max + pad]
plot '../identification/prediction.csv' using 't':'dq1' with lines lw 3 lc rgb 'black' title 'truth (held-out data)', \
     '../identification/prediction.csv' using 't':'dq1_edmdc' with lines lw 2 lc rgb '#009E73' title 'EDMDc prediction', \
     '../identification/prediction.csv' using 't':'dq1_dmd' with lines lw 1.5 dt 2 lc rgb '#D55E00' title 'plain DMD prediction'

# koopctl plot: Joint 2: velocity dq2 (paper Fig. 5)
# From ../report.json; re-run from this folder: gnuplot velocity_dq2.gp
set encoding utf8
set terminal pngcairo size 900,500 noenhanced font 'Sans,10'
set output 'velocity_dq2.png'
set datafile separator comma
set datafile columnheaders
set title 'Joint 2: velocity dq2'
set xlabel 't [s]'
set ylabel 'dq2 [rad/s]'
set grid
set key below center horizontal Left reverse spacing 1.1 width 2
set xrange [0:20]
plot '../pid.csv' using 't':'dq2' with lines lw 2.6 lc rgb '#0072B2' title 'pid', \
     '../fosmc.csv' using 't':'dq2' with lines lw 2.2 lc rgb '#D55E00' title 'fosmc', \
     '../kfosmc.csv' using 't':'dq2' with lines lw 1.8 lc rgb '#009E73' title 'kfosmc', \
     '../kfosmc_model_space.csv' using 't':'dq2' with lines lw 1.4 lc rgb '#CC79A7' title 'kfosmc_model_space (model, not arm)', \
     '../free.csv' using 't':'dq2' with lines lw 1 lc rgb '#E69F00' title 'free'

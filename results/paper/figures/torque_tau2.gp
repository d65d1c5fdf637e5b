# koopctl plot: Joint 2: control signal tau2 (paper Fig. 6)
# From ../report.json; re-run from this folder: gnuplot torque_tau2.gp
set encoding utf8
set terminal pngcairo size 900,500 noenhanced font 'Sans,10'
set output 'torque_tau2.png'
set datafile separator comma
set datafile columnheaders
set title 'Joint 2: control signal tau2'
set xlabel 't [s]'
set ylabel 'tau2 [N·m]'
set grid
set key below center horizontal Left reverse spacing 1.1 width 2
set xrange [0:20]
set yrange [-13.518003865550028:13.101811621104819]
plot '../pid.csv' using 't':'tau2' with lines lw 2.6 lc rgb '#0072B2' title 'pid', \
     '../fosmc.csv' using 't':'tau2' with lines lw 2.2 lc rgb '#D55E00' title 'fosmc', \
     '../kfosmc.csv' using 't':'tau2' with lines lw 1.8 lc rgb '#009E73' title 'kfosmc', \
     '../kfosmc_model_space.csv' using 't':'tau2' with lines lw 1.4 lc rgb '#CC79A7' title 'kfosmc_model_space (model, not arm)'

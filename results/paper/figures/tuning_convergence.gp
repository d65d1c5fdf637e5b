# koopctl reproduce: Tuning on the paper's problem under a 50 N·m limit: best feasible cost
# re-run from this folder: gnuplot tuning_convergence.gp
set encoding utf8
set terminal pngcairo size 900,500 noenhanced font 'Sans,10'
set output 'tuning_convergence.png'
set datafile separator comma
set datafile columnheaders
set title 'Tuning on the paper''s problem under a 50 N·m limit: best feasible cost'
set xlabel 'evaluation'
set ylabel 'best feasible cost / cost of the paper''s gains'
set grid
set key below center horizontal Left reverse spacing 1.1 width 2
set logscale y
set xrange [0:*]
plot 1 with lines lw 1.5 dt 3 lc rgb 'black' title "paper gains' cost", \
     '../tuning/convergence.csv' using 'evaluation':'pid' with linespoints lw 2 ps 1.2 lc rgb '#0072B2' dt 1 pt 7 title 'pid', \
     '../tuning/convergence.csv' using 'evaluation':'fosmc' with linespoints lw 2 ps 1.2 lc rgb '#D55E00' dt 2 pt 5 title 'fosmc', \
     '../tuning/convergence.csv' using 'evaluation':'kfosmc' with linespoints lw 2 ps 1.2 lc rgb '#009E73' dt 4 pt 9 title 'kfosmc'

# koopctl plot: Joint 1: sliding surface s1 (not in the paper)
# From ../laws/report.json; re-run from this folder: gnuplot surface_s1.gp
set encoding utf8
set terminal pngcairo size 900,500 noenhanced font 'Sans,10'
set output 'surface_s1.png'
set datafile separator comma
set datafile columnheaders
set title 'Joint 1: sliding surface s1'
set xlabel 't [s]'
set ylabel 's1 (sliding surface)'
set grid
set key below center horizontal Left reverse spacing 1.1 width 2
set xrange [0:20]
plot '../laws/fosmc_corrected_law.csv' using 't':'s1' with lines lw 2.6 lc rgb '#0072B2' title 'fosmc_corrected_law', \
     '../laws/fosmc_shortcut_law.csv' using 't':'s1' with lines lw 2.2 lc rgb '#D55E00' title 'fosmc_shortcut_law', \
     '../laws/fosmc_paper_law.csv' using 't':'s1' with lines lw 1.8 lc rgb '#009E73' title 'fosmc_paper_law'

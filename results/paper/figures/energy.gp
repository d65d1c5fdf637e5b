# koopctl reproduce: Free arm: energy drift E(t) - E(0) with each Coriolis term
# re-run from this folder: gnuplot energy.gp
set encoding utf8
set terminal pngcairo size 900,500 noenhanced font 'Sans,10'
set output 'energy.png'
set datafile separator comma
set datafile columnheaders
set title 'Free arm: energy drift E(t) - E(0) with each Coriolis term'
set xlabel 't [s]'
set ylabel 'E(t) - E(0) [J]'
set grid
set key below center horizontal Left reverse spacing 1.1 width 2
plot '../energy.csv' using 't':'paper' with lines lw 2 lc rgb '#D55E00' title 'Appendix A Coriolis row (paper)', \
     '../energy.csv' using 't':'lagrange' with lines lw 2 lc rgb '#0072B2' title 'Lagrangian Coriolis term (koopctl default)'

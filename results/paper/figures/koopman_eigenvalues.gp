# koopctl reproduce: Koopman models of the arm: eigenvalues of A and the unit circle
# re-run from this folder: gnuplot koopman_eigenvalues.gp
set encoding utf8
set terminal pngcairo size 900,500 noenhanced font 'Sans,10'
set output 'koopman_eigenvalues.png'
set datafile separator comma
set datafile columnheaders
set title 'Koopman models of the arm: eigenvalues of A and the unit circle'
set xlabel 'Re λ'
set ylabel 'Im λ'
set grid
set key below center horizontal Left reverse spacing 1.1 width 2
set parametric
set trange [0:2*pi]
set multiplot layout 1,2 title 'Koopman models of the arm: eigenvalues of A and the unit circle'
set size ratio -1
set xrange [-1.1:1.1]
set yrange [-1.1:1.1]
set title 'whole plane'
plot cos(t), sin(t) with lines lw 1.5 dt 2 lc rgb 'black' title 'unit circle |λ| = 1', \
     '../identification/eigenvalues_edmdc.csv' using 're':'im' with points pt 7 ps 0.8 lc rgb '#009E73' title 'EDMDc (problems/arm_identify.json)', \
     '../identification/eigenvalues_dmd.csv' using 're':'im' with points pt 9 ps 1.6 lc rgb '#D55E00' title 'plain DMD (identity lift)'
set size noratio
set xrange [0.95:1.01]
set yrange [-0.06:0.06]
set title 'near λ = 1 (2 ms samples)'
unset key
plot cos(t), sin(t) with lines lw 1.5 dt 2 lc rgb 'black', \
     '../identification/eigenvalues_edmdc.csv' using 're':'im' with points pt 7 ps 0.8 lc rgb '#009E73' title 'EDMDc (problems/arm_identify.json)', \
     '../identification/eigenvalues_dmd.csv' using 're':'im' with points pt 9 ps 1.6 lc rgb '#D55E00' title 'plain DMD (identity lift)'
unset multiplot

# Beyond the paper: do direct simulations lock where the phase reduction
# says? Per coupling scale (1 = the literal model, 157 = 2 pi sigma^2), over
# the cells of the d/l = 2.5 map, from four initial phase differences a
# cell, every run ending locked by the lock criterion, drifting or broken
# down (doc/sweeps.md). Top: the fraction of cells whose every run locks
# where the phase model's flow from the same start ends, and the mean
# fraction of such runs. Bottom (log scale, a cell is 1/16471 of the x1 map
# and 1/703 of the others; none is drawn on the floor): cells with a run
# drifting (not locked by tmax, or through 2 pi), with runs locked on two
# attractors, with a run locked off 0 and pi, and cells where the phase
# model has two stable roots. Called by src/sweep.mk (make sweep-science, not
# make all) as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA';" sweep_agreement.gp
# reading DATA/sweep/agreement.txt: coupling, then the summary attributes
# in the order of SWEEP_ATTRS.
set encoding utf8
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size 4.6in,4.6in font 'DejaVu Sans,11' linewidth 1
} else {
  set terminal pngcairo enhanced color size 920,920 font 'DejaVu Sans,9' fontscale 1.9 linewidth 2
}
set output out
f = dir.'/sweep/agreement.txt'
floor = 1.5e-5
z(v) = v > 0 ? v : floor
set logscale x
set xrange [0.6:300]
set xtics ('1' 1, '10' 10, '2πσ^2 ≈ 157' 157)
set mxtics 10
set grid ytics lc rgb '#dddddd'
set multiplot layout 2,1 title 'Simulations against the phase reduction, d/l = 2.5' font ',10'
set lmargin 10
set ylabel 'fraction of cells'
set format x ''
set yrange [0.8:1.01]
set ytics 0.05
set key inside left bottom vertical Left reverse samplen 1.5 font ',9' opaque
plot f using 1:2 with linespoints pt 7 ps 1.2 lc rgb '#0050b4' title 'every run locks where the phase model ends', \
     f using 1:3 with linespoints pt 5 ps 1.0 lc rgb '#2ca02c' title 'runs that do (mean)'
set format x '% g'
set xlabel 'coupling scale on the interaction'
set logscale y
set yrange [floor * 0.7:200]
set ytics ('none' floor, '10^{-4}' 1e-4, '10^{-3}' 1e-3, '10^{-2}' 1e-2, '0.1' 0.1, '1' 1)
set key inside left top vertical Left reverse samplen 1.5 font ',9'
plot f using 1:(z($6)) with linespoints pt 11 ps 1.3 lc rgb '#7f7f7f' title 'a run drifting (not locked by t_{max}, or through 2π)', \
     f using 1:(z($4)) with linespoints pt 9 ps 1.2 lc rgb '#d62728' title 'runs locked on ≥ 2 attractors', \
     f using 1:(z($5)) with linespoints pt 13 ps 1.2 lc rgb '#9467bd' title 'a run locked off 0 and π', \
     f using 1:(z($7)) with linespoints pt 4 ps 1.0 dt 2 lc rgb '#ff7f0e' title 'phase model: ≥ 2 stable roots'
unset multiplot

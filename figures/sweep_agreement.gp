# Beyond the paper: do direct simulations lock where the phase reduction
# says? Per coupling scale (1 = the literal model, 157 = 2 pi sigma^2), over
# the cells of the d/l = 2.5 map, from four initial phase differences a
# cell: the fraction of cells whose every run ends within 0.1 rad of the
# phase model's end, the mean fraction of such runs, and the fractions of
# cells whose simulations show several attractors, an intermediate lock, or
# a run not locked by tmax. Called by src/sweep.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA';" sweep_agreement.gp
# reading DATA/sweep/agreement.txt: coupling, then the fractions.
set encoding utf8
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size 4.6in,3.2in font 'DejaVu Sans,11' linewidth 1
} else {
  set terminal pngcairo enhanced color size 920,640 font 'DejaVu Sans,9' fontscale 1.9 linewidth 2
}
set output out
f = dir.'/sweep/agreement.txt'
set logscale x
set xrange [0.6:300]
set yrange [-0.03:1.03]
set xtics ('1' 1, '10' 10, '2πσ^2 ≈ 157' 157)
set mxtics 10
set ytics 0.2
set xlabel 'coupling scale on the interaction'
set ylabel 'fraction of cells'
set key at graph 0.97, graph 0.74 right top vertical Left reverse samplen 1.5 spacing 1.05 font ',9' opaque
set grid ytics lc rgb '#dddddd'
set title 'Simulations against the phase reduction, d/l = 2.5' font ',10'
plot f using 1:2 with linespoints pt 7 ps 1.2 lc rgb '#0050b4' title 'all runs agree', \
     f using 1:3 with linespoints pt 5 ps 1.0 lc rgb '#2ca02c' title 'runs agreeing (mean)', \
     f using 1:4 with linespoints pt 9 ps 1.2 lc rgb '#d62728' title 'several attractors (DNS)', \
     f using 1:5 with linespoints pt 13 ps 1.2 lc rgb '#9467bd' title 'intermediate lock (DNS)', \
     f using 1:6 with linespoints pt 11 ps 1.2 lc rgb '#7f7f7f' title 'not locked by t_{max}', \
     f using 1:7 with linespoints pt 4 ps 1.0 dt 2 lc rgb '#ff7f0e' title '≥ 2 stable roots (phase)'

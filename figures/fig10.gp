# Fig. 10 (beyond the paper): random dishes (bin/culture --generate) against
# their density, one line a nematic order S: the synchronisation time (the
# first time from which R stays >= 0.9; none reached is stated), the final
# Kuramoto order R, the mean local order (R of each cell's neighbourhood of
# twice the median nearest-neighbour distance) at t_max and the largest
# frequency-locked cluster, every seed a point, the line through their means
# (smooth unique).
# Called by figures/pipeline.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; cul='DIR'; orders='S1 S2 ..'; tmax=..; ncell=..;" fig10.gp
# reading DIR/fig10.txt: density order seed R_final sync_time (NaN: never)
# local_order_mean frequency_sd order_realised largest_cluster.
set encoding utf8
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size 12in,3.3in font 'DejaVu Sans,10' linewidth 1
} else {
  set terminal pngcairo enhanced color size 2400,660 font 'DejaVu Sans,9' fontscale 1.8 linewidth 2
}
set output out
f = cul.'/fig10.txt'
array col[6] = ['#0050b4', '#2ca02c', '#ff7f0e', '#d62728', '#9467bd', '#555555']
no = words(orders)
# the runs of one order (awk: a file without NaN abscissae, which smooth unique needs)
sel(i) = sprintf("< awk -v s=%s '!/^#/ && $2 == s' %s", word(orders, i), f)
stats f using (strcol(5) eq 'NaN' ? 0 : 1) nooutput
nfinite = STATS_sum
stats f using 1 nooutput
d0 = STATS_min; d1 = STATS_max
set multiplot layout 1,4 title sprintf('random dishes of %d cells, t_{max} = %g (model coupling, self-response cycle)', ncell, tmax)
set xrange [d0 - 0.08 * (d1 - d0):d1 + 0.08 * (d1 - d0)]
set xlabel 'density [cells/mm^2]'
set xtics 250
set key top right spacing 1.1 samplen 2
set title 'synchronisation time (R ≥ 0.9 on)'
set ylabel 't_{sync} [1/ω]'
set yrange [0:tmax]
if (nfinite == 0) {
  set label 1 sprintf("no dish reached R ≥ 0.9\nby t = %g", tmax) at graph 0.5, graph 0.5 center
  plot NaN notitle
} else {
  plot for [i = 1:no] sel(i) using 1:5 with points pt 7 ps 0.6 lc rgb col[i] \
       title sprintf('S = %s', word(orders, i))
}
unset label 1
set title 'final Kuramoto order'
set ylabel 'R(t_{max})'
set autoscale y
stats f using 4 nooutput
set yrange [0:1.35 * (STATS_max > 1.0 / sqrt(ncell) ? STATS_max : 1.0 / sqrt(ncell))]
plot for [i = 1:no] sel(i) using 1:4 with points pt 7 ps 0.6 lc rgb col[i] notitle, \
     for [i = 1:no] sel(i) using 1:4 smooth unique with lines lc rgb col[i] \
     notitle, \
     (1.0 / sqrt(ncell)) with lines dt 2 lc rgb '#888888' title '1/√N (random phases)'
set title 'mean local order'
set ylabel '⟨r_{local}⟩ at t_{max}'
set yrange [0:1]
plot for [i = 1:no] sel(i) using 1:6 with points pt 7 ps 0.6 lc rgb col[i] notitle, \
     for [i = 1:no] sel(i) using 1:6 smooth unique with lines lc rgb col[i] \
     title sprintf('S = %s', word(orders, i))
set title 'largest frequency-locked cluster'
set ylabel 'cells in it / N'
set yrange [0:*]
plot for [i = 1:no] sel(i) using 1:($9 / ncell) with points pt 7 ps 0.6 lc rgb col[i] notitle, \
     for [i = 1:no] sel(i) using 1:($9 / ncell) smooth unique with lines lc rgb col[i] \
     notitle
unset multiplot

# The trade-off figure: error against wall time (log-log), one curve per
# numerical knob of bin/tradeoff, the default of each knob ringed. One panel
# per kind of error (see data/tradeoff.md), so that an axis never mixes
# measures: (a) relative errors (of Γ for the kernel, tolerance, grid and
# degree knobs, of M12 for the far-field switch), (b) the phase difference
# in rad of the DNS integrators, (c) the misclassified area fraction of the
# state-map grid. Errors of exactly zero (bitwise equal to the reference)
# cannot sit on a log axis: they are drawn as down-pointing triangles on the
# lower edge, with a key entry saying so. The references themselves are left
# out. Keys sit inside the panels.
# Called by tests/bench/bench.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA';" tradeoff.gp
# reading DATA/tradeoff_<knob>.txt: time, error, is_default, is_reference.
set encoding utf8
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size 6.4in,4.6in font 'DejaVu Sans,10.5' linewidth 1
} else {
  set terminal pngcairo enhanced color size 1280,920 font 'DejaVu Sans,9' fontscale 1.7 linewidth 2
}
set output out
P = fmt eq 'pdf' ? 0.5 : 1.0
knobs = 'kernel_closed kernel_quadrature kernel_fft far_switch rtol n cheb dns_rk4 dns_adaptive statemap'
array label[10] = ['kernel: closed form', 'kernel: quadrature', 'kernel: FFT grid (L, h)', \
                   'far-field switch (M_{12})', 'cycle + PRC tolerance', 'phase grid n', \
                   'Chebyshev degree p', 'RK4 Δt', 'rk8pd rtol', \
                   'θ grid step']
array col[10] = ['#000000', '#7f7f7f', '#8c564b', '#9467bd', '#17becf', '#1f77b4', \
                 '#2ca02c', '#d62728', '#ff7f0e', '#e377c2']
array pt[10] = [7, 5, 9, 11, 13, 7, 5, 9, 11, 13]
f(k) = dir.'/tradeoff_'.word(knobs, k).'.txt'
# the knobs of each panel: first and last index into knobs
array k0[3] = [1, 8, 10]
array k1[3] = [7, 9, 10]
array ylab[3] = ['relative error against the reference', 'error of Δφ [rad]', \
                 'misclassified area fraction']
array ttl[3] = ['(a) kernel, far field, cycle, Γ', '(b) direct simulation', '(c) state map']
array ymn[3] = [1e-16, 1e-11, 1e-3]
array ymx[3] = [1, 1e-2, 0.3]
# one panel a box: left, right, bottom, top (screen)
array L[3] = [0.085, 0.685, 0.685]
array R[3] = [0.585, 0.985, 0.985]
array B[3] = [0.09, 0.585, 0.09]
array T[3] = [0.95, 0.95, 0.455]
# an error of exactly 0: at the lower edge of the panel
zero(e, p) = e > 0 ? e : ymn[p] * 1.6

set multiplot
set logscale xy
set minussign
set format x '10^{%T}'
set format y '10^{%T}'
set tics out scale 0.6 nomirror
set grid xtics ytics lc rgb '#dddddd'
do for [p = 1:3] {
  set lmargin at screen L[p]; set rmargin at screen R[p]
  set bmargin at screen B[p]; set tmargin at screen T[p]
  set title ttl[p] offset 0,-0.6
  set ylabel ylab[p] offset (p == 1 ? 1 : -0.5),0
  set xlabel (p == 2 ? '' : 'wall time [s]') offset 0,0.4
  set yrange [ymn[p] : ymx[p]]
  set xrange [p == 1 ? 1e-7 : (p == 2 ? 1e-2 : 1e-4) : p == 1 ? 30 : (p == 2 ? 3 : 10)]
  # every key where its panel has no data: (a) right, between the FFT curve
  # and the converged knobs; (b), (c) the upper right (the errors fall to the right)
  set key default
  if (p == 1) { set key at graph 0.99, graph 0.64 right top samplen 1.5 spacing 1.0 width -3 font ',7.5' opaque box lc rgb '#bbbbbb' } \
  else { set key top right samplen 2 spacing 1.05 font ',8.5' opaque box lc rgb '#bbbbbb' }
  plot for [k = k0[p]:k1[p]] f(k) using ($4 > 0 || $2 == 0 ? NaN : $1):2 with linespoints \
         pt pt[k] ps 0.9*P lw 1.2 lc rgb col[k] title label[k], \
       for [k = k0[p]:k1[p]] f(k) using ($4 == 0 && $2 == 0 ? $1 : NaN):(zero($2, p)) \
         with points pt 11 ps 1.3*P lc rgb col[k] notitle, \
       for [k = k0[p]:k1[p]] f(k) using ($3 > 0 ? $1 : NaN):(zero($2, p)) with points \
         pt 6 ps 2.4*P lw 1.5 lc rgb col[k] notitle, \
       NaN with points pt 6 ps 2.4*P lw 1.5 lc rgb 'black' title 'default', \
       (p == 1 ? NaN : 1/0) with points pt 11 ps 1.3*P lc rgb 'black' \
         title (p == 1 ? 'error exactly 0 (= reference)' : '')
}
unset multiplot

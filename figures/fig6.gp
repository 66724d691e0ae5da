# Fig. 6 (beyond the paper): synchronisation through beat-to-beat noise.
# (a) literal model, (b) k' inside the interaction: the synchronisation
# index R against d (log axis) for scenes A, B, C (colours) at the free
# cell's beat-interval CVs (line styles), phase model (lines) and Langevin
# runs of the full model (points, ±1 standard error).
# (c) P(Δφ) of one Langevin run (histogram) against the phase model's
# stationary density.
# Called by figures/pipeline.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA'; cvs='...'; n6='DIR'; hist='R:S:CV:D'; kp='X';" fig6.gp
set encoding utf8
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size 9.6in,3.4in font 'DejaVu Sans,11' linewidth 1
} else {
  set terminal pngcairo enhanced color size 1920,680 font 'DejaVu Sans,9' fontscale 1.9 linewidth 2
}
set output out
P = fmt eq 'pdf' ? 0.5 : 1.0
array name[3] = ['A', 'B', 'C']
array col[3] = ['#0050b4', '#2ca02c', '#d62728']
ncv = words(cvs)
array dash[3] = [1, 2, 3]
array reading[2] = ['lit', 'kp']
pts = n6.'/lgv.txt'
l = 20.0

set multiplot
set tics out scale 0.6
set logscale x
set xrange [38 : 420]
set yrange [0 : 1.05]
set xtics (40, 60, 100, 200, 400) nomirror
set ytics 0.25 nomirror
set xlabel 'd [µm]'
set grid ytics lc rgb '#dddddd'
set arrow 1 from 38, 0.5 to 420, 0.5 nohead dt 3 lc rgb '#888888' back
w = 0.315
do for [r = 1:2] {
  set lmargin at screen 0.05 + (r - 1) * 0.335
  set rmargin at screen 0.05 + (r - 1) * 0.335 + w - 0.02
  set bmargin at screen 0.15; set tmargin at screen 0.86
  set ylabel (r == 1 ? 'R = |⟨e^{iΔφ}⟩|' : '') offset 1.5, 0
  set format y (r == 1 ? '%g' : '')
  set title (r == 1 ? '(a) literal model' : sprintf("(b) k' in the interaction (×%.5g)", kp + 0)) offset 0, -0.5
  if (r == 1) {
    set key at screen 0.05 + w - 0.03, 0.84 right top samplen 2.2 spacing 1.0 font ',8' box opaque
  } else {
    unset key
  }
  plot \
    for [s = 1:3] for [c = 1:ncv] sprintf('%s/phase_%s_%s_%s.txt', n6, reading[r], name[s], word(cvs, c)) \
      using 1:2 with lines lc rgb col[s] dt dash[c] lw 1.3 \
      title (c == 1 ? name[s] : '') . (s == 3 ? '' : ''), \
    for [c = 1:ncv] NaN with lines lc rgb '#444444' dt dash[c] title sprintf('CV %g %%', word(cvs, c) * 100), \
    for [s = 1:3] pts using (($1 == r && $2 == s) ? $4 : NaN):5:6 with yerrorbars \
      pt 7 ps 0.8 * P lc rgb col[s] notitle
}
unset arrow 1
# ---- (c) the density against the histogram ----
unset logscale x
set lmargin at screen 0.05 + 2 * 0.335 + 0.01
set rmargin at screen 0.985
set xrange [-pi : pi]
set xtics ('-π' -pi, '-π/2' -pi/2, '0' 0, 'π/2' pi/2, 'π' pi)
set xlabel 'Δφ [rad]'
set autoscale y
set yrange [0 : *]
set ytics auto
set format y '%g'
set ylabel 'P(Δφ) [1/rad]' offset 1.5, 0
set title sprintf('(c) P(Δφ): %s', hist) offset 0, -0.5
set key inside top center samplen 2 font ',8' nobox noopaque
plot n6.'/hist.txt' using 1:2 with boxes fs solid 0.35 lc rgb '#d62728' title 'Langevin (full model)', \
     n6.'/density.txt' using 1:2 with lines lc rgb 'black' lw 1.5 title 'phase model'
unset multiplot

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
  set bmargin at screen 0.22; set tmargin at screen 0.86
  set ylabel (r == 1 ? 'R = |⟨e^{iΔφ}⟩|' : '') offset 1.5, 0
  set format y (r == 1 ? '%g' : '')
  set title (r == 1 ? '(a) literal model' : sprintf("(b) k' in the interaction (×%.5g)", kp + 0)) offset 0, -0.5
  unset key  # (a) and (b) share one key, under them (inside, it would cover curves)
  plot \
    for [s = 1:3] for [c = 1:ncv] sprintf('%s/phase_%s_%s_%s.txt', n6, reading[r], name[s], word(cvs, c)) \
      using 1:2 with lines lc rgb col[s] dt dash[c] lw 1.3 \
      notitle, \
    for [s = 1:3] pts using (($1 == r && $2 == s) ? $4 : NaN):5:6 with yerrorbars \
      pt 7 ps 0.8 * P lc rgb col[s] notitle
}
unset arrow 1
# ---- (c) the density against the histogram ----
unset logscale x
set lmargin at screen 0.05 + 2 * 0.335 + 0.035
set rmargin at screen 0.975
set xrange [-pi : pi]
set xtics ('-π' -pi, '-π/2' -pi/2, '0' 0, 'π/2' pi/2, 'π' pi)
set xlabel 'Δφ [rad]'
set autoscale y
set yrange [0 : *]
set ytics auto
set format y '%g'
set ylabel 'P(Δφ) [1/rad]' offset 0.5, 0
# hist = 'READING:SCENE:CV:D' (fig6.conf): the run of the histogram, in words
h1 = strstrt(hist, ':'); hr = hist[1:h1 - 1]; hrest = hist[h1 + 1:]
h2 = strstrt(hrest, ':'); hs = hrest[1:h2 - 1]; hrest = hrest[h2 + 1:]
h3 = strstrt(hrest, ':'); hcv = hrest[1:h3 - 1]; hd = hrest[h3 + 1:]
set title sprintf("(c) P(Δφ) of one Langevin run\nscene %s, %s, CV %g %%, d = %s µm", hs, \
  hr eq 'kp' ? "k' reading" : 'literal model', hcv * 100, hd) offset 0, -0.5
set key inside top center samplen 2 font ',8' nobox noopaque
plot n6.'/hist.txt' using 1:2 with boxes fs solid 0.35 lc rgb '#d62728' title 'Langevin (full model)', \
     n6.'/density.txt' using 1:2 with lines lc rgb 'black' lw 1.5 title 'phase model'
# ---- the key of (a) and (b), drawn in the strip under them: two rows ----
# (a key inside would cover curves; gnuplot's own key does not lay out in rows here)
ky1 = 0.07; ky2 = 0.025; kx = 0.06; ks = 0.028   # rows, first entry, sample length
array kt[6]
do for [s = 1:3] { kt[s] = name[s] }
do for [c = 1:ncv] { kt[3 + c] = sprintf('CV %g %%', word(cvs, c) * 100) }
do for [e = 1:3 + ncv] {
  x = kx + (e - 1) * 0.09
  kc = e <= 3 ? col[e] : '#444444'
  kd = e <= 3 ? 1 : dash[e - 3]
  set arrow 100 + e from screen x, screen ky1 to screen x + ks, screen ky1 nohead lw 1.3 lc rgb kc dt kd
  set label 100 + e kt[e] at screen x + ks + 0.006, screen ky1 left font ',8'
}
set arrow 120 from screen kx, screen ky2 to screen kx + ks, screen ky2 nohead lw 1.3 lc rgb '#444444'
set label 120 'lines: phase model' at screen kx + ks + 0.006, screen ky2 left font ',8'
x = kx + 0.2
set arrow 121 from screen x, screen ky2 - 0.02 to screen x, screen ky2 + 0.02 heads size screen 0.004, 90 \
  lw 1 lc rgb '#444444'
set label 121 '' at screen x, screen ky2 point pt 7 ps 0.8 * P lc rgb '#444444'
set label 122 'points: Langevin runs of the full model, ±1 standard error' \
  at screen x + 0.012, screen ky2 left font ',8'
unset border; unset tics; unset xlabel; unset ylabel; unset title; unset grid; unset key
set lmargin at screen 0.0; set rmargin at screen 1.0; set bmargin at screen 0.0; set tmargin at screen 0.1
set xrange [0 : 1]; set yrange [0 : 1]
plot NaN notitle
unset multiplot

# Fig. 4: coupling amplitude ΔΓ against the distance d (log-log) for the
# orientations of scenes A, B, C: points = ΔΓ(d), thin lines = the exact
# far-field asymptote a/d³ (itself of slope −3; a is the dataset far_constant_S,
# not called C here: C is a scene), dashed = a slope −3 guide
# placed in the empty lower left, clear of the data and of the far-field
# lines (guides through the data would fall onto the other scenes' lines).
# Lower panel: the local slope d ln ΔΓ / d ln d with the dashed −3 it tends to.
# Called by figures/pipeline.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA';" fig4.gp
# reading DATA/decay.txt: d, dGamma_A..C, far_field_A..C, slope_A..C.
set encoding utf8
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size 4.6in,4.4in font 'DejaVu Sans,11.5' linewidth 1
} else {
  set terminal pngcairo enhanced color size 920,880 font 'DejaVu Sans,9' fontscale 1.9 linewidth 2
}
set output out
# pdfcairo draws points about twice as large as pngcairo relative to the text
P = fmt eq 'pdf' ? 0.5 : 1.0
f = dir.'/decay.txt'
array name[3] = ['A', 'B', 'C']
array desc[3] = ['A: θ_1 = θ_2 = π/2', 'B: θ_1 = θ_2 = 0', 'C: θ_1 = π/2, θ_2 = 0']
array col[3] = ['#0050b4', '#2ca02c', '#d62728']

stats f using 1 nooutput
dmax = STATS_max; dmin = STATS_min
# ΔΓ range of the data (all three scenes) for the y axis and the guide
ymin = 1e300; ymax = 0
do for [s = 1:3] {
  stats f using (column(1 + s)) nooutput
  ymin = STATS_min < ymin ? STATS_min : ymin
  ymax = STATS_max > ymax ? STATS_max : ymax
}
# the guide: from (dmin, ymin·(dmax/dmin)^3/3 ...) i.e. starting a factor 3
# below the smallest ΔΓ at dmin that a d^-3 curve ending at ymin would have
g0 = ymin * (dmax/dmin)**3 / 4.0
guide(d) = d <= dmin * 2.0 ? g0 * (d/dmin)**-3 : NaN
l = 20.0  # l_cell of the paper, for the d/l axis on top (µm)

set multiplot
set tics out scale 0.6
set minussign   # U+2212 in the tick labels (%g and %T), not a hyphen
set lmargin at screen 0.17; set rmargin at screen 0.96
set logscale x
set xrange [dmin*0.97 : dmax*1.03]
set xtics (40, 50, 60, 70, 80, 90, 100, 120) nomirror
set format x ''

# ---- ΔΓ(d) ----
set bmargin at screen 0.36; set tmargin at screen 0.90
set logscale y
set format y '10^{%T}'
set yrange [ymin/3 : ymax*3]
set ytics nomirror
# ΔΓ in rad per time unit 1/ω (Γ = dΔφ/dτ, τ = ωt); the label clear of the 10^{-n} tics
set ylabel 'ΔΓ  [rad·ω]' offset -0.5,0
set x2range [dmin*0.97/l : dmax*1.03/l]
set logscale x2
set x2tics (2, 2.5, 3, 4, 5, 6) nomirror
set x2label 'd/l_{cell}' offset 0,-0.4
set key top right samplen 2 spacing 1.15
set label 1 'slope −3' at dmin*1.45, guide(dmin*1.45)*1.5 left
plot for [s = 1:3] f using 1:(column(1 + s)) with points pt 7 ps 0.7*P lc rgb col[s] title desc[s], \
     for [s = 1:3] f using 1:(column(4 + s)) with lines lw 0.8 lc rgb col[s] notitle, \
     '+' using 1:(guide($1)) with lines dt 2 lw 1.2 lc rgb '#555555' notitle, \
     NaN with lines lw 0.8 lc rgb 'black' title 'far field a/d^3'

# ---- local slope ----
unset x2tics; unset x2label; unset logscale x2; unset label 1
set bmargin at screen 0.10; set tmargin at screen 0.33
unset logscale y
set format y '%g'
set format x '%g'
set xlabel 'd  [µm]' offset 0,0.4
set ylabel 'd ln ΔΓ / d ln d' offset 0,0
set yrange [*:*]
set ytics autofreq
unset key
plot for [s = 1:3] f using 1:(column(7 + s)) with linespoints pt 7 ps 0.45*P lw 1 lc rgb col[s], \
     -3 with lines dt 2 lw 1 lc rgb '#555555'
unset multiplot

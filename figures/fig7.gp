# Fig. 7 (beyond the paper): coupling amplitude ΔΓ against the distance d
# (log-log) for the orientations of scenes A, B, C on elastic layers bonded
# to glass (no-slip base) of thickness h (colours) and on the half-space
# (black). A layer's points (joined by a thin line) are drawn where its
# kernel resolves ΔΓ to 1e-4 (the dataset kernel_error_S); thick dashed: the
# law fitted beyond d = 4h,
# ΔΓ = e^c e^{−κ d/h} (d/h)^{−β} (bin/decay's exp_const/exp_rate/exp_power,
# over the fitted range); a short tick on top marks d = h.
# Called by figures/pipeline.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA'; hs='10 20 50 100';" fig7.gp
# reading DATA/decay_h<h>.txt (d, dGamma_A..C, kernel_error_A..C),
# DATA/decay_hinf.txt (d, dGamma_A..C) and DATA/decay_fits.gp.
set encoding utf8
W = 10.0; H = 4.0  # inches
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size W*1in, H*1in font 'DejaVu Sans,11' linewidth 1
} else {
  set terminal pngcairo enhanced color size W*200, H*200 font 'DejaVu Sans,9' fontscale 1.9 linewidth 2
}
set output out
P = fmt eq 'pdf' ? 0.45 : 0.9
nan = NaN  # (h5cols writes a fit that has too few points as nan)
load dir.'/decay_fits.gp'
array name[3] = ['A', 'B', 'C']
array desc[3] = ['A: θ_1 = θ_2 = π/2', 'B: θ_1 = θ_2 = 0', 'C: θ_1 = π/2, θ_2 = 0']
# one colour a thickness, thinnest first (up to six)
array col[6] = ['#d95f02', '#1b9e77', '#7570b3', '#e7298a', '#66a61e', '#a6761d']
nh = words(hs)
fin = dir.'/decay_hinf.txt'
stats fin using 1 nooutput
dmin = STATS_min; dmax = STATS_max
KE = 1e-4   # kernel error above which a layer's ΔΓ is not drawn
ok(e, v) = e <= KE ? v : NaN
# the fitted law of scene s on the i-th layer (its variables carry h's text)
fv(k, s, i) = value(sprintf('exp_%s_%s_%s', k, name[s], word(hs, i)))
fit(s, i, d) = d >= value(sprintf('exp_from_%s', word(hs, i))) && d <= fv('to', s, i) ? \
  exp(fv('const', s, i) - fv('rate', s, i) * d / word(hs, i) - fv('power', s, i) * log(d / word(hs, i))) : NaN

set multiplot
set tics out scale 0.6
set minussign
set logscale xy
set xrange [dmin*0.95 : dmax*1.05]
set yrange [5e-10 : 1e-2]
set format y '10^{%T}'
set xtics (30, 50, 100, 200, 300, 500) nomirror
set ytics nomirror
set samples 400
pw = 0.285
do for [s = 1:3] {
  x0 = 0.07 + (s - 1) * (pw + 0.03)
  set lmargin at screen x0; set rmargin at screen x0 + pw
  set bmargin at screen 0.14; set tmargin at screen 0.84
  set title desc[s] offset 0,-0.3
  set xlabel 'd  [µm]' offset 0,0.4
  if (s == 1) { set ylabel 'ΔΓ  [rad·ω]' offset 0.5,0; set format y '10^{%T}' } \
  else { unset ylabel; set format y '' }
  unset arrow
  do for [i = 1:nh] {
    hh = word(hs, i) + 0.0
    if (hh >= dmin) { set arrow i from first hh, graph 1 to first hh, graph 0.95 nohead lc rgb col[i] lw 2 }
  }
  if (s == 3) {
    set key at graph 0.02, graph 0.02 left bottom samplen 1.5 spacing 1.05 box opaque
  } else { unset key }
  plot fin using 1:(column(1 + s)) with linespoints pt 7 ps P lc rgb 'black' lw 1.5 title 'half-space', \
       for [i = 1:nh] sprintf('%s/decay_h%s.txt', dir, word(hs, i)) \
         using 1:(ok(column(4 + s), column(1 + s))) with linespoints pt 7 ps P lc rgb col[i] lw 0.5 \
         title sprintf('h = %s µm', word(hs, i)), \
       for [i = 1:nh] fit(s, i, x) with lines dt (6, 4) lw 3 lc rgb col[i] notitle, \
       NaN with lines dt (6, 4) lw 3 lc rgb 'gray50' title 'fit, d ≥ 4h'
}
unset multiplot

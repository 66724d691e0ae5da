# Fig. 3: state maps over θ1 ∈ [0, π/2] (x) and θ2 ∈ [0, π] (y), one panel
# per distance. Blue in-phase, red anti-phase, lighter = weaker coupling ΔΓ
# on a logarithmic scale, black intermediate (neither), purple multistable
# (stable roots that lock differently; drawn only where present).
# The RGB of each cell is computed in C (bin/h5cols --statemap-rgb, i.e.
# es_plot_state_rgb, unit-tested) and plotted here as an rgbimage; the same
# file carries the legend ramp (index 1), so map and colour bar cannot
# disagree. Called by figures/pipeline.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA'; maps='2.5 6';" fig3.gp
# reading DATA/statemap_<d/l>_rgb.txt.
set encoding utf8
W = 7.0; H = 4.3  # inches
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size W*1in, H*1in font 'DejaVu Sans,11.5' linewidth 1
} else {
  set terminal pngcairo enhanced color size W*200, H*200 font 'DejaVu Sans,9' fontscale 1.9 linewidth 2
}
set output out

n = words(maps)
letter(i) = i == 1 ? 'a' : i == 2 ? 'b' : i == 3 ? 'c' : 'd'
bot = 0.11; top = 0.92
# map width for equal units on both axes (θ2 spans twice the range of θ1)
mw = (top - bot) * H / W / 2.0
slot = 0.98 / n

set multiplot
set tics out scale 0.6
do for [i = 1:n] {
  D = word(maps, i)
  f = sprintf('%s/statemap_%s_rgb.txt', dir, D)
  x0 = 0.075 + (i - 1) * slot
  # ---- the map ----
  set lmargin at screen x0; set rmargin at screen x0 + mw
  set bmargin at screen bot; set tmargin at screen top
  set title sprintf('(%s)  d/l = %s', letter(i), D) offset 0,-0.5
  set xrange [0:pi/2]; set yrange [0:pi]
  set xtics ('0' 0, 'π/8' pi/8, 'π/4' pi/4, '3π/8' 3*pi/8, 'π/2' pi/2) nomirror
  set ytics ('0' 0, 'π/4' pi/4, 'π/2' pi/2, '3π/4' 3*pi/4, 'π' pi) nomirror
  set xlabel 'θ_1' offset 0,0.5
  set ylabel 'θ_2' offset 1.5,0
  set border 15
  unset key
  plot f index 0 using 1:2:3:4:5 with rgbimage
  # ---- its colour bar: log10 ΔΓ against state (0 in-phase, 1 anti-phase) ----
  set xrange [*:*]; set yrange [*:*]  # stats honours the ranges
  stats f index 1 using 1 nooutput
  lo = STATS_min; hi = STATS_max
  bx = x0 + mw + 0.03; bw = 0.05
  set lmargin at screen bx; set rmargin at screen bx + bw
  set bmargin at screen 0.40; set tmargin at screen 0.86
  set title 'ΔΓ' offset 0,-0.6
  set xrange [-0.5:1.5]; set yrange [lo:hi]
  set xtics ('in-phase' 0, 'anti-phase' 1) scale 0 rotate by 90 right offset 0,0.2
  unset ytics; set y2tics 1 format '10^{%.0f}' scale 0.6 nomirror
  set y2range [lo:hi]
  unset xlabel; unset ylabel
  # the black swatch for "intermediate", under the bar's labels
  set object 1 rect from screen bx, screen 0.13 to screen bx + 0.5*bw, screen 0.17 \
    fc rgb 'black' fs solid noborder
  set label 1 'intermediate' at screen bx + 0.5*bw + 0.01, screen 0.15 left
  # a purple swatch for "multistable" (es_plot_state_rgb), only where the
  # panel has such cells (h5cols writes the count line only then)
  nms = system(sprintf("sed -n 's/^# multistable cells: //p' '%s'", f))
  if (strlen(nms) > 0) {
    set object 2 rect from screen bx, screen 0.06 to screen bx + 0.5*bw, screen 0.10 \
      fc rgb '#963cc8' fs solid noborder
    set label 2 'multistable' at screen bx + 0.5*bw + 0.01, screen 0.08 left
  }
  plot f index 1 every :::0::1 using 2:1:3:4:5 with rgbimage
  unset object 1; unset label 1; unset object 2; unset label 2; unset y2tics
  set ytics; set xtics norotate offset 0,0
}
unset multiplot

# Fig. 7 maps (beyond the paper): the state map at d/l = D on a layer of
# thickness HL µm bonded to glass (no-slip base), beside the half-space's,
# over θ1 ∈ [0, π/2] (x) and θ2 ∈ [0, π] (y); colours as in Fig. 3 (blue
# in-phase, red anti-phase, lighter = weaker ΔΓ on a logarithmic scale, each
# panel its own bar; black intermediate, purple multistable). The cells whose
# state differs between the two maps are marked with a cross on both; their
# number is in the title (counted from DATA/statemap_layer_diff.txt).
# Called by figures/pipeline.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA'; D='2.5'; HL='20';" fig7_maps.gp
# reading DATA/statemap_<D>_rgb.txt, DATA/statemap_layer_rgb.txt and
# DATA/statemap_layer_diff.txt (θ1 θ2 state_half-space state_layer).
set encoding utf8
W = 7.0; H = 4.3  # inches
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size W*1in, H*1in font 'DejaVu Sans,11.5' linewidth 1
} else {
  set terminal pngcairo enhanced color size W*200, H*200 font 'DejaVu Sans,9' fontscale 1.9 linewidth 2
}
set output out

n = 2
file(i) = i == 1 ? sprintf('%s/statemap_%s_rgb.txt', dir, D) : sprintf('%s/statemap_layer_rgb.txt', dir)
title(i) = i == 1 ? sprintf('(a)  half-space, d/l = %s', D) : sprintf('(b)  %s µm layer on glass, d/l = %s', HL, D)
fdiff = dir.'/statemap_layer_diff.txt'
# (counted by grep: stats and plot warn about an empty file)
ndiff = int(system(sprintf("grep -vc '^#' '%s' || true", fdiff)))
letter(i) = i == 1 ? 'a' : i == 2 ? 'b' : i == 3 ? 'c' : 'd'
bot = 0.15; top = 0.92
# map width for equal units on both axes (θ2 spans twice the range of θ1)
mw = (top - bot) * H / W / 2.0
slot = 0.98 / n

# The states that are not on the colour bars (intermediate: black) are also
# marked by a dot a few cells wide: a single 1° cell is invisible at column
# width. Their key sits under the colour bar of each panel that has such
# cells, naming only the states it has. A further state gets a name, a
# colour (as es_plot_state_rgb draws it) and a point type here.
mark_names = 'intermediate multistable'
# 0xRRGGBB of the state's cells: black; ES_PLOT_MULTISTABLE_R,G,B (es_plot.h)
array mark_rgb[2] = [0, 150*65536 + 60*256 + 200]
array mark_pt[2] = [7, 5]
nmark = words(mark_names)
# how many cells of panel i are in marked state m: the count lines h5cols
# writes ("# cells: ... intermediate N ..."; "# multistable cells: N" only
# where there are some)
cnt(s) = strlen(s) > 0 ? s + 0 : 0
count(i, m) = cnt(system(sprintf(m == 1 ? \
  "sed -n 's/^# cells: .*intermediate \\([0-9]*\\).*/\\1/p' '%s'" : \
  "sed -n 's/^# multistable cells: \\([0-9]*\\).*/\\1/p' '%s'", file(i))))
rgb(r, g, b) = int(r)*65536 + int(g)*256 + int(b)
is_mark(r, g, b, m) = rgb(r, g, b) == mark_rgb[m] ? 1 : NaN
MPS = fmt eq 'pdf' ? 0.8 : 1.6  # pdfcairo points are about twice pngcairo's

set multiplot
do for [i = 1:n] {
  f = file(i)
  x0 = 0.075 + (i - 1) * slot
  # ---- the map (every tic option given: the colour bar's must not carry over) ----
  set lmargin at screen x0; set rmargin at screen x0 + mw
  set bmargin at screen bot; set tmargin at screen top
  set title title(i) offset 0,-0.5
  set xrange [0:pi/2]; set yrange [0:pi]
  set xtics ('0' 0, 'π/8' pi/8, 'π/4' pi/4, '3π/8' 3*pi/8, 'π/2' pi/2) \
    out scale 0.6 nomirror norotate center offset 0,0
  set ytics ('0' 0, 'π/4' pi/4, 'π/2' pi/2, '3π/4' 3*pi/4, 'π' pi) \
    out scale 0.6 nomirror norotate right offset 0,0
  unset y2tics
  set xlabel 'θ_1' offset 0,0.5
  set ylabel 'θ_2' offset 1.5,0
  set border 15
  unset key
  if (ndiff > 0) {
    plot f index 0 using 1:2:3:4:5 with rgbimage, \
         for [m = 1:nmark] f index 0 using 1:($2*is_mark($3, $4, $5, m)) \
           with points pt mark_pt[m] ps MPS lc rgb 'white', \
         for [m = 1:nmark] f index 0 using 1:($2*is_mark($3, $4, $5, m)) \
           with points pt mark_pt[m] ps 0.65*MPS lc rgb sprintf('#%06x', mark_rgb[m]), \
         fdiff using 1:2 with points pt 2 ps 0.55*MPS lc rgb 'white' lw 2.2, \
         fdiff using 1:2 with points pt 2 ps 0.55*MPS lc rgb 'black' lw 0.8
  } else {
    plot f index 0 using 1:2:3:4:5 with rgbimage, \
         for [m = 1:nmark] f index 0 using 1:($2*is_mark($3, $4, $5, m)) \
           with points pt mark_pt[m] ps MPS lc rgb 'white', \
         for [m = 1:nmark] f index 0 using 1:($2*is_mark($3, $4, $5, m)) \
           with points pt mark_pt[m] ps 0.65*MPS lc rgb sprintf('#%06x', mark_rgb[m])
  }
  # ---- its colour bar: log10 ΔΓ against state (0 in-phase, 1 anti-phase) ----
  set xrange [*:*]; set yrange [*:*]  # stats honours the ranges
  stats f index 1 using 1 nooutput
  lo = STATS_min; hi = STATS_max
  bx = x0 + mw + 0.03; bw = 0.05
  set lmargin at screen bx; set rmargin at screen bx + bw
  set bmargin at screen 0.40; set tmargin at screen 0.86
  # ΔΓ in rad per time unit 1/ω (Γ = dΔφ/dτ, τ = ωt)
  set title 'ΔΓ [rad·ω]' offset 0,-0.6
  set xrange [-0.5:1.5]; set yrange [lo:hi]
  set xtics ('in-phase' 0, 'anti-phase' 1) scale 0 rotate by 90 right offset 0,0.2
  # ΔΓ labelled at 1, 2 and 5 of every decade, minor tics at the others
  unset ytics
  set y2tics () out scale 0.6,0.35 nomirror
  # (sprintf writes a hyphen: the exponent's minus sign is written out)
  pow10(e) = e < 0 ? sprintf('10^{−%d}', -e) : sprintf('10^{%d}', e)
  do for [e = floor(lo):ceil(hi)] {
    do for [k = 1:9] {
      y = e + log10(k)
      if (y >= lo - 1e-9 && y <= hi + 1e-9) {
        if (k == 1) { set y2tics add (pow10(e) y 0) }
        if (k == 2 || k == 5) { set y2tics add (sprintf('%d·', k).pow10(e) y 0) }
        if (k != 1 && k != 2 && k != 5) { set y2tics add ('' y 1) }
      }
    }
  }
  set y2range [lo:hi]
  unset xlabel; unset ylabel
  # the key of the marked states this panel has, under its colour bar
  row = 0
  do for [m = 1:nmark] {
    if (count(i, m) > 0) {
      row = row + 1
      set label 100 + m word(mark_names, m) at screen bx, screen 0.19 - 0.05*row left \
        point pt mark_pt[m] ps MPS lc rgb sprintf('#%06x', mark_rgb[m]) offset 1.2,0
    }
  }
  plot f index 1 every :::0::1 using 2:1:3:4:5 with rgbimage
  unset label
}
set xrange [*:*]; set yrange [*:*]  # stats honours the ranges
stats file(2) index 0 using 1 nooutput
set label 1 sprintf('× : the %d cells (of %d) whose state differs', ndiff, STATS_records) \
  at screen 0.5, screen 0.02 center
set lmargin at screen 0; set rmargin at screen 1; set bmargin at screen 0; set tmargin at screen 1
unset border; unset tics; unset title; unset xlabel; unset ylabel
plot [0:1][0:1] NaN notitle
unset multiplot

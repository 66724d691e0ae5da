# Fig. 5 (beyond the paper): which energy does the dynamics minimise?
# (a) the dynamical state map at d/l = D (the state of Γ's widest-basin
# stable root, as Fig. 3), (b) the state at the minimum of the
# displacement-controlled energy H_X = <½XᵀM⁻¹X> (the paper's H), (c) at the
# minimum of the force-controlled H_F = <½FᵀMF>. Blue in-phase, red
# anti-phase, black intermediate; in (b) and (c) the cells whose energetic
# state differs from (a) are washed out white and ringed by small black
# dots. Called by figures/pipeline.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA'; D='2.5';" fig5.gp
# reading DATA/energy_map_<D>.txt ("theta1 theta2 state state_HX state_HF").
set encoding utf8
W = 8.0; H = 3.9  # inches
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size W*1in, H*1in font 'DejaVu Sans,11' linewidth 1
} else {
  set terminal pngcairo enhanced color size W*200, H*200 font 'DejaVu Sans,9' fontscale 1.9 linewidth 2
}
set output out
f = sprintf('%s/energy_map_%s.txt', dir, D)

# agreement of each energetic map with the dynamical one
stats f using ($3 == $4) nooutput
aX = STATS_mean
stats f using ($3 == $5) nooutput
aF = STATS_mean

set palette defined (0 '#0d40cc', 1 '#d91410', 2 'black')
set palette maxcolors 3
set cbrange [0:2]
unset colorbox
bot = 0.14; top = 0.86
mw = (top - bot) * H / W / 2.0
slot = 0.28
set multiplot
set tics out scale 0.6
do for [i = 1:3] {
  x0 = 0.07 + (i - 1) * slot
  set lmargin at screen x0; set rmargin at screen x0 + mw
  set bmargin at screen bot; set tmargin at screen top
  agree = i == 2 ? sprintf("\nsame as (a): %.1f %% of cells", 100 * aX) : \
          i == 3 ? sprintf("\nsame as (a): %.1f %% of cells", 100 * aF) : \
          sprintf("\nd/l = %s", D)
  name = i == 1 ? 'dynamical (Γ)' : i == 2 ? 'minimum of H_X' : 'minimum of H_F'
  set title sprintf('(%s)  %s%s', i == 1 ? 'a' : i == 2 ? 'b' : 'c', name, agree) offset 0,-0.3
  set xrange [0:pi/2]; set yrange [0:pi]
  set xtics ('0' 0, 'π/4' pi/4, 'π/2' pi/2) nomirror
  set ytics ('0' 0, 'π/4' pi/4, 'π/2' pi/2, '3π/4' 3*pi/4, 'π' pi) nomirror
  set xlabel 'θ_1' offset 0,0.5
  set ylabel (i == 1 ? 'θ_2' : '') offset 1.5,0
  set border 15
  unset key
  c = i + 2
  if (i == 1) {
    plot f using 1:2:c with image
  } else {
    plot f using 1:2:c with image, \
         f using 1:2:(255):(255):(255):(column(c) != $3 ? 150 : 0) with rgbalpha, \
         f every 3:3 using 1:(column(c) != $3 ? $2 : NaN) with points pt 7 ps 0.12 lc rgb 'black'
  }
}
# the legend of the colours
set lmargin at screen 0.07 + 2 * slot + mw + 0.015; set rmargin at screen 0.99
set bmargin at screen bot; set tmargin at screen top
unset title; unset border; unset tics; unset xlabel; unset ylabel
set xrange [0:1]; set yrange [0:1]
set object 11 rect from graph 0.05, 0.80 to graph 0.2, 0.86 fc rgb '#0d40cc' fs solid noborder
set object 12 rect from graph 0.05, 0.70 to graph 0.2, 0.76 fc rgb '#d91410' fs solid noborder
set object 13 rect from graph 0.05, 0.60 to graph 0.2, 0.66 fc rgb 'black' fs solid noborder
set label 11 'in-phase' at graph 0.25, 0.83
set label 12 'anti-phase' at graph 0.25, 0.73
set label 13 'intermediate' at graph 0.25, 0.63
set label 14 "differs from (a);\npale: its own state" at graph 0.25, 0.53 - 0.015
# the "differs" swatch drawn as the cells are, by the same three layers:
# the state's colour (in-phase left half, anti-phase right), the white wash
# and the dots, on a small grid of the maps' own cell size
cw = (1.0 / 91) * (mw / (0.99 - (0.07 + 2 * slot + mw + 0.015)))  # a map cell, in graph units
set print $swatch
do for [ix = 0:int(0.15 / cw) - 1] {
  do for [iy = 0:int(0.06 / cw) - 1] {
    print sprintf('%g %g %d', 0.05 + (ix + 0.5) * cw, 0.50 + (iy + 0.5) * cw, ix < int(0.15 / cw) / 2 ? 0 : 1)
  }
  print ''  # one grid column a block, as the maps' files: `every 3:3` thins alike
}
unset print
plot $swatch using 1:2:3 with image, \
     $swatch using 1:2:(255):(255):(255):(150) with rgbalpha, \
     $swatch every 3:3 using 1:2 with points pt 7 ps 0.12 lc rgb 'black'
unset multiplot

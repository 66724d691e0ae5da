# Fig. 9 (beyond the paper): (a) a random dish of aligned cells and (b) a
# jittered lattice of aligned cells (columns of collinear cells side by
# side, read as a cell table), each drawn at three saved times, every cell
# an ellipse along its axis (length l; width its minor axis, 10 um where
# the table gives none) coloured by its phase modulo 2π on a cyclic scale,
# and the Kuramoto order R(t) of both beside them.
# Called by figures/pipeline.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; cul='DIR'; snaps='K1 K2 K3'; tmax=..; nsave=..; S=..; rho=..;" fig9.gp
# reading DIR/fig9_{random,lattice}_cells.txt (x, y, l, minor, theta, one
# phase column a snapshot) and DIR/fig9_{random,lattice}_R.txt (t, R).
set encoding utf8
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size 10in,5.6in font 'DejaVu Sans,10' linewidth 1
} else {
  set terminal pngcairo enhanced color size 2000,1120 font 'DejaVu Sans,9' fontscale 1.8 linewidth 2
}
set output out
array dish[2] = ['random', 'lattice']
array rcol[2] = ['#0050b4', '#d62728']
width(v) = v == v ? v : 10.0
deg(a) = a * 180.0 / pi
wrap(p) = p - 2 * pi * floor(p / (2 * pi))
set palette model HSV defined (0 0 0.85 0.9, 1 1 0.85 0.9)
set cbrange [0:2*pi]
set multiplot
W = 0.215; H = 0.44
do for [r = 1:2] {
  fc = cul.'/fig9_'.dish[r].'_cells.txt'
  stats fc using 1:2 nooutput
  x0 = STATS_min_x - 15; x1 = STATS_max_x + 15; y0 = STATS_min_y - 15; y1 = STATS_max_y + 15
  ncells = STATS_records
  set xrange [x0:x1]; set yrange [y0:y1]
  set xtics 200; set ytics 200
  set xlabel (r == 2 ? 'x [µm]' : '')
  do for [s = 1:3] {
    k = word(snaps, s) + 0
    set size ratio -1
    set size W, H
    set origin 0.01 + (s - 1) * W, (2 - r) * 0.47 + 0.02
    set title (r == 1 ? sprintf('(a) %d random cells, %g/mm^2, S = %g:  t = %g', ncells, rho, S, tmax * k / (nsave - 1.0)) \
                      : sprintf('(b) %d cells on a jittered lattice:  t = %g', ncells, tmax * k / (nsave - 1.0)))
    if (s > 1) { set title sprintf('t = %g', tmax * k / (nsave - 1.0)) }
    if (s == 1) { set ylabel 'y [µm]' } else { unset ylabel }
    if (s == 3 && r == 1) {
      set colorbox user origin screen 3 * W + 0.02, screen 0.3 size screen 0.01, screen 0.4
      set cbtics ('0' 0, 'π' pi, '2π' 2*pi)
      set cblabel 'phase mod 2π' offset 0.5
    } else { unset colorbox }
    plot fc using 1:2:3:(width(column(4))):(deg(column(5))):(wrap(column(5 + s))) \
         with ellipses units xy lc palette fs solid 0.9 noborder notitle
  }
}
unset colorbox
set size noratio
set size 1 - 3 * W - 0.1, 0.86
set origin 3 * W + 0.09, 0.06
set autoscale xy
set xrange [0:tmax]; set yrange [0:1]
set xtics tmax / 4; set ytics 0.2
set title 'Kuramoto order R(t)'
set xlabel 't [1/ω]'; set ylabel 'R'
set key top left
do for [s = 1:3] {
  k = word(snaps, s) + 0
  set arrow s from tmax * k / (nsave - 1.0), graph 0 to tmax * k / (nsave - 1.0), graph 1 nohead dt 2 lc rgb '#888888'
}
plot for [r = 1:2] cul.'/fig9_'.dish[r].'_R.txt' using 1:2 with linespoints pt 7 ps 0.5 lc rgb rcol[r] title sprintf('(%s) %s', r == 1 ? 'a' : 'b', dish[r])
unset multiplot

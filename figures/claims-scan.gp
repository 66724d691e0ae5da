# The factor scan of the claims ledger: how many of the paper's claims our
# model reproduces when the interaction alone is multiplied by f (the
# self-response as written), f on a log grid; the factor 2πσ² = k/k′ marked.
# Lower panel: the verdict of a few claims one by one (filled: reproduced,
# open: differs, cross: refused by the weak-coupling premise).
# Called by paper/paper.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA'; claims_scan='FILE'" claims-scan.gp
# reading the columns of paper/hypreport.sh scan (comments name them).
set encoding utf8
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size 5.2in,4.6in font 'DejaVu Sans,10.5' linewidth 1
} else {
  set terminal pngcairo enhanced color size 1040,920 font 'DejaVu Sans,9' fontscale 1.9 linewidth 2
}
set output out
P = fmt eq 'pdf' ? 0.5 : 1.0
f = claims_scan
# the header: "# f reproduced differs refused notcheckable <claim> ..." and "# mark F LABEL"
hdr = system("awk '/^# f / {for (i = 7; i <= NF; i++) printf \"%s \", $i}' ".f)
mark = real(system("awk '/^# mark / {print $3}' ".f))
mlabel = system("awk '/^# mark / {print $4}' ".f)
nshow = words(hdr)
stats f using 1 nooutput
fmin = STATS_min; fmax = STATS_max
set multiplot layout 2,1 margins 0.32, 0.97, 0.09, 0.97 spacing 0, 0.09
set logscale x
set xrange [fmin / 1.3 : fmax * 1.3]
set format x '10^{%T}'
set ylabel 'claims'
set yrange [0 : 52]
# the key in the wide left margin (kept for the lower panel's claim names),
# under the y label: inside, every place is crossed by a curve at some f
set key at screen 0.01, screen 0.70 left top vertical Left reverse box opaque samplen 1.2 width -1 font ',8'
set grid xtics ytics lc rgb '#dddddd'
set arrow 1 from mark, graph 0 to mark, graph 1 nohead dt 2 lw 1.5 lc rgb '#555555'
set label 1 sprintf('%s = %.0f', mlabel, mark) at mark, graph 0.5 rotate by 90 offset -1, 0 center tc rgb '#555555'
plot f using 1:2 with linespoints pt 7 ps 1.2 * P lc rgb '#0050b4' title 'reproduced', \
     '' using 1:3 with linespoints pt 5 ps 1.1 * P lc rgb '#d62728' title 'differs', \
     '' using 1:4 with linespoints pt 9 ps 1.3 * P lc rgb '#888888' title 'refused (premise)'
unset key
set ylabel ''
set xlabel 'factor f on the interaction'
set yrange [0.4 : nshow + 0.6]
set ytics () 
do for [j = 1:nshow] { set ytics add (word(hdr, j) j) }
unset label 1
plot for [j = 1:nshow] f using 1:(column(5 + j) == 1 ? j : 1/0) with points pt 7 ps 1.6 * P lc rgb '#0050b4', \
     for [j = 1:nshow] f using 1:(column(5 + j) == 0 ? j : 1/0) with points pt 6 ps 1.6 * P lc rgb '#d62728', \
     for [j = 1:nshow] f using 1:(column(5 + j) == -1 ? j : 1/0) with points pt 2 ps 1.6 * P lc rgb '#888888'
unset multiplot

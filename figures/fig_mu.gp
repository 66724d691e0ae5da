# The energetic selection across the Rayleigh nonlinearity μ (make energy-mu):
# (a) fraction of the cells of the d/l = 2.5 state map whose dynamical state
# (the paper's rule on Γ's widest-basin stable root) equals the state at the
# minimum of H_X, resp. H_F (dynamic geometry solid, frozen dashed), and the
# fractions of multistable and intermediate cells; (b) the cosine between Zy
# and dX0/dψ and the gradient share Γ'_grad(Δφ*)/Γ'(Δφ*) (map median and
# scenes A, B, C). Called by figures/pipeline.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA'; cells=N;" fig_mu.gp
# reading DATA/energy_mu_{dynamic,frozen}.txt, columns: mu cosine agree_HX
# agree_HF agree_HX_single agree_HF_single multistable intermediate
# gs_median gs_A gs_B gs_C projection_coefficient.
set encoding utf8
W = 6.5; H = 6.0
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size W*1in, H*1in font 'DejaVu Sans,10.5' linewidth 1
} else {
  set terminal pngcairo enhanced color size W*200, H*200 font 'DejaVu Sans,9' fontscale 1.8 linewidth 2
}
set output out
fd = dir.'/energy_mu_dynamic.txt'
ff = dir.'/energy_mu_frozen.txt'
set logscale x
set xrange [0.04:40]
set format x '10^{%T}'
set grid xtics ytics lc rgb '#dddddd'
set multiplot layout 2,1
set lmargin 10; set rmargin 3
set tmargin 1.5; set bmargin 0.5
set title '(a)  state map at d/l = 2.5: agreement with the dynamical state' offset 0,-0.6
set format x ''
set ylabel 'fraction of cells'
set yrange [-0.03:1.03]
set key at graph 0.02, graph 0.62 left Left reverse samplen 2.5 spacing 1.05 box opaque font ',9'
plot fd using 1:4 with linespoints lw 2 pt 7 ps 0.5 lc rgb '#1a9850' title 'minimum of H_F (dynamic)', \
     ff using 1:4 with lines lw 2 dt 2 lc rgb '#1a9850' title 'minimum of H_F (frozen)', \
     fd using 1:3 with linespoints lw 2 pt 5 ps 0.5 lc rgb '#7b3294' title 'minimum of H_X (dynamic)', \
     ff using 1:3 with lines lw 2 dt 2 lc rgb '#7b3294' title 'minimum of H_X (frozen)', \
     fd using 1:($7/cells) with lines lw 1.5 lc rgb '#999999' title 'multistable cells (dynamic)', \
     fd using 1:($8/cells) with lines lw 1.5 dt 3 lc rgb 'black' title 'intermediate cells (dynamic)'
set title '(b)  projection of Z_y on dX_0/dψ and its share of the selecting slope' offset 0,-0.6
set tmargin 1.5; set bmargin 3.2
set format x '10^{%T}'
set xlabel 'Rayleigh nonlinearity μ' offset 0,0.4
set ylabel 'Γ′_{grad}(Δφ*) / Γ′(Δφ*),  cos ∠(Z_y, dX_0/dψ)'
set yrange [-1.1:1.15]
# in the empty band between the shares at 1 and the cosine near 0 (μ below the switch)
set key at graph 0.02, graph 0.87 left top Left reverse samplen 2.5 spacing 1.05 box opaque font ',9'
plot fd using 1:9 with linespoints lw 2 pt 7 ps 0.5 lc rgb '#d95f02' title 'gradient share, map median (dynamic)', \
     ff using 1:9 with lines lw 2 dt 2 lc rgb '#d95f02' title 'gradient share, map median (frozen)', \
     fd using 1:10 with lines lw 1 lc rgb '#0d40cc' title 'gradient share, scene A', \
     fd using 1:11 with lines lw 1 lc rgb '#4daf4a' title 'gradient share, scene B', \
     fd using 1:12 with lines lw 1 lc rgb '#d91410' title 'gradient share, scene C', \
     fd using 1:2 with linespoints lw 2 pt 4 ps 0.5 lc rgb 'black' title 'cos ∠(Z_y, dX_0/dψ)'
unset multiplot

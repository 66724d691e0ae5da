# Fig. 2: synchronisation of scenes A, B, C. Top row: phase difference
# Δφ = φ2 − φ1 per beat from the direct simulation (points) and the phase
# model dΔφ/dτ = Γ(Δφ) from the same Δφ0 (lines). Bottom row: Γ(Δφ) with its
# stable (filled) and unstable (open) zeros.
# Called by figures/pipeline.mk as
#   gnuplot -e "fmt='pdf|png'; out='FILE'; dir='DATA'; dA='1.0 2.9 2.0 -1.5'; tA=120000; ..." fig2.gp
# (dS: the Δφ0 list of fig2-S.conf, one run each; tS: its tmax)
# reading DATA/dns_<S>_<k>.txt (t, dphi), DATA/model_<S>_<k>.txt,
# DATA/gamma_<S>.txt (dphi, Gamma, Gamma1, Gamma2), DATA/{stable,unstable}_<S>.txt.
set encoding utf8
if (fmt eq 'pdf') {
  set terminal pdfcairo enhanced color size 7.2in,4.6in font 'DejaVu Sans,11' linewidth 1
} else {
  # 200 dpi for the same 7.2 in x 4.6 in figure
  set terminal pngcairo enhanced color size 1440,920 font 'DejaVu Sans,8.5' fontscale 1.9 linewidth 2
}
set output out
# pdfcairo draws points about twice as large as pngcairo relative to the text
P = fmt eq 'pdf' ? 0.5 : 1.0

scenes = 'A B C'
# panels (a)-(c) on top, (d)-(f) below; A, B, C are the scenes
title(s) = s eq 'A' ? '(a)  A:  θ_1 = θ_2 = π/2,  d/l = 2' : \
           s eq 'B' ? '(b)  B:  θ_1 = θ_2 = 0,  d/l = 2.5' : \
                      '(c)  C:  θ_1 = π/2, θ_2 = 0, d/l = 2'
letter(i) = i == 1 ? 'd' : i == 2 ? 'e' : 'f'
dphi0s(s) = s eq 'A' ? dA : s eq 'B' ? dB : dC
nruns(s) = words(dphi0s(s))
tmax(s) = s eq 'A' ? tA : s eq 'B' ? tB : tC
# a time axis that ends on a tick: the smallest 1-2-5 step with at most 8
# intervals up to tmax (in 10^3)
tstep(T) = (T <= 8 ? 1 : T <= 16 ? 2 : T <= 40 ? 5 : T <= 80 ? 10 : T <= 160 ? 20 : \
            T <= 400 ? 50 : 100) * (T < 1 ? 0.1 : 1)
# Δφ0 as written in the parameter file, with a real minus sign
minus(x) = x[1:1] eq '-' ? '−'.x[2:] : x
# Δφ is shown on [lo, lo + 2π): A and B lock at 0, shown on [−π, π);
# C locks at π, shown on [0, 2π) so that the anti-phase state is not cut.
lo(s) = s eq 'C' ? 0 : -pi
wrap(x, l) = x - 2*pi*floor((x - l)/(2*pi))
# one colour per initial condition
array col[6] = ['#0050b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf']

set multiplot layout 2,3 margins 0.07,0.985,0.085,0.95 spacing 0.085,0.15
set tics out nomirror scale 0.6
set minussign   # U+2212 in the tick labels, not a hyphen
set border 3

# ---- top row: Δφ(τ) ----
do for [i = 1:3] {
  S = word(scenes, i)
  L = lo(S)
  set title title(S) offset 0,-0.4
  set xlabel 'τ / 10^3' offset 0,0.4
  set ylabel (i == 1 ? 'Δφ' : '') offset 1.5,0
  set yrange [L : L + 2*pi]
  set ytics (L == 0 ? '0' : '−π' L, L == 0 ? 'π/2' : '−π/2' L + pi/2, \
             L == 0 ? 'π' : '0' L + pi, L == 0 ? '3π/2' : 'π/2' L + 3*pi/2, \
             L == 0 ? '2π' : 'π' L + 2*pi)
  T = tmax(S) / 1000.0
  dt = tstep(T)
  set xrange [0 : dt * ceil(T / dt - 1e-9)]
  set xtics dt
  # every panel: the Δφ0 of each colour (top right: empty once locked);
  # panel A also says what points and lines are, bottom right (labels: a
  # plot has one key)
  set key top right samplen 1.2 spacing 1.0 maxrows auto width 0 title 'Δφ_0' noinvert
  if (i == 1) {
    set label 11 'simulation' at graph 0.86, graph 0.17 right
    set label 12 '' at graph 0.93, graph 0.17 point pt 7 ps 0.5*P lc rgb 'black'
    set label 13 'phase model' at graph 0.86, graph 0.08 right
    set arrow 13 from graph 0.89, graph 0.08 to graph 0.97, graph 0.08 nohead lw 1.2 lc rgb 'black'
  } else { unset label 11; unset label 12; unset label 13; unset arrow 13 }
  # thin the beats to about 110 points per run (a run has thousands)
  plot for [k = 1:nruns(S)] sprintf('%s/dns_%s_%d.txt', dir, S, k) \
         every int(system(sprintf("grep -vc '^#' %s/dns_%s_%d.txt", dir, S, k))/110 + 1) \
         using ($1/1000):(wrap($2, L)) \
         with points pt 7 ps 0.42*P lc rgb col[k] notitle, \
       for [k = 1:nruns(S)] sprintf('%s/model_%s_%d.txt', dir, S, k) \
         using ($1/1000):(wrap($2, L)) with lines lw 1.2 lc rgb col[k] \
         title minus(word(dphi0s(S), k))
}
unset label 11; unset label 12; unset label 13; unset arrow 13

# ---- bottom row: Γ(Δφ) ----
# one scale 10^e for all three panels (the largest |Γ| of the three)
gmax = 0
do for [i = 1:3] {
  stats sprintf('%s/gamma_%s.txt', dir, word(scenes, i)) using 2 nooutput
  gmax = STATS_max > gmax ? STATS_max : gmax
  gmax = -STATS_min > gmax ? -STATS_min : gmax
}
e = floor(log10(gmax))
do for [i = 1:3] {
  S = word(scenes, i)
  L = lo(S)
  f = sprintf('%s/gamma_%s.txt', dir, S)
  set title sprintf('(%s)  Γ(Δφ) of scene %s', letter(i), S) offset 0,-0.4
  set xlabel 'Δφ' offset 0,0.4
  # Γ = dΔφ/dτ, τ = ωt: rad per time unit 1/ω
  set ylabel (i == 1 ? sprintf('Γ(Δφ)  [10^{%s} rad·ω]', minus(sprintf('%d', e))) : '') offset 1,0
  # the Δφ window of the panel above; a hair wider: roots at its ends land
  # a rounding error outside
  set xrange [L - pi*1e-9 : L + 2*pi*(1 + 1e-9)]
  set xtics out nomirror scale 0.6 (L == 0 ? '0' : '−π' L, \
             L == 0 ? 'π/2' : '−π/2' L + pi/2, L == 0 ? 'π' : '0' L + pi, \
             L == 0 ? '3π/2' : 'π/2' L + 3*pi/2, L == 0 ? '2π' : 'π' L + 2*pi)
  set yrange [*:*]
  set ytics autofreq
  set xzeroaxis lt 1 lc rgb '#999999' lw 0.6
  # one key (panel A) for the markers of all three
  if (i == 1) { set key top right samplen 1.2 spacing 1.1 notitle } else { unset key }
  # Γ is tabulated on [−π, π]: the copy shifted by 2π fills [π, 2π] for C;
  # a root is drawn at every copy in the window (a root at ±π at both ends)
  plot for [sh = 0:1] f using ($1 + sh*2*pi):($2/10**e) with lines lw 1.5 lc rgb 'black' \
         title (sh == 0 ? 'Γ' : ''), \
       for [sh = -1:1] sprintf('%s/stable_%s.txt', dir, S) \
         using ($1 + sh*2*pi):(0) with points pt 7 ps 1.2*P lc rgb '#0050b4' \
         title (sh == 0 ? 'stable' : ''), \
       for [sh = -1:1] sprintf('%s/unstable_%s.txt', dir, S) \
         using ($1 + sh*2*pi):(0) with points pt 6 ps 1.2*P lw 1.5 lc rgb '#d62728' \
         title (sh == 0 ? 'unstable' : '')
}
unset multiplot

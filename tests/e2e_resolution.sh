#!/usr/bin/env bash
# The resolution estimate is conservative where README says so: for bin/gamma
# on a grid of μ from 0.01 to 300 in both geometries, the measured error of
# ΔΓ against a much finer run (4 times the grid, at most 2^18 points: twice
# the largest the estimate chooses, and an integrator tolerance 100 times
# tighter) lies below the stage's dgamma_error_bound (what --accuracy asks
# for: κ resolution_error's grid part + the Chebyshev part, κ bounding
# max|Γ1|, |Γ2| over ΔΓ, es_resolution_dgamma_bound), plus the reference's
# own resolution_error times κ measured on the samples (the estimate bounds
# Γ's terms; ΔΓ is their difference). Each point also checks that the
# stage's κ is at least the sampled one and, on a grid it chose, that the
# bound is within --accuracy 1e-8 (up to the cap 2^17). The dynamic
# geometry runs with l = 400 µm from μ = 30 on (at l = 20 µm the cycle's
# x_max reaches l there, a refused premise); its Chebyshev part
# (cheb_used, estimated by degree 2p) is in resolution_error too.
# make check runs the cheap points; ES_TEST_FULL=1 the whole grid (minutes:
# μ = 100..300 need 2^15..2^17 points and a reference at 2^17..2^18):
#   ES_TEST_FULL=1 bash tests/e2e_resolution.sh
set -u
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "ok - $*"; }
nok() { echo "not ok - $*"; }
val() { sed -n "s/^$1 = //p" "$2"; }
cfg="--theta1 0.3 --theta2 2.1 --d-over-l 3"
# the largest |Γ1|, |Γ2| of a gamma output
gmax() { bin/h5cols "$1" /Gamma1 /Gamma2 | awk '{ for (i = 1; i <= NF; i++) { v = $i < 0 ? -$i : $i; if (v > m) m = v } } END { printf "%.17g\n", m }'; }
# point GEOMETRY MU [N]: the default run (or -n N) against the finer run
point() {
  local geo=$1 mu=$2 nfix=${3:-} extra=
  awk -v m="$mu" 'BEGIN { exit !(m >= 30) }' && [ "$geo" = dynamic ] && extra="--l 400"
  local what="mu = $mu ($geo${extra:+, $extra}${nfix:+, -n $nfix})"
  bin/gamma -q --mu "$mu" $cfg --geometry "$geo" $extra ${nfix:+-n $nfix} -o "$tmp/a.h5" > "$tmp/a.out" 2> "$tmp/a.err" ||
    { nok "$what: gamma failed: $(head -c 300 "$tmp/a.err")"; return; }
  local n c est dg eb
  n=$(val n_used "$tmp/a.out") c=$(val cheb_used "$tmp/a.out") est=$(val resolution_error "$tmp/a.out")
  dg=$(val dGamma "$tmp/a.out") eb=$(val dgamma_error_bound "$tmp/a.out")
  [ -n "$eb" ] || { nok "$what: gamma printed no dgamma_error_bound"; return; }
  local nr=$((4 * n)) cr=$c
  [ "$nr" -gt 262144 ] && nr=262144
  [ "$geo" = dynamic ] && cr=$((2 * c))
  if [ "$nr" -le "$n" ]; then nok "$what: n = $n leaves no finer reference within 2^18 points"; return; fi
  local rt=1e-14
  bin/gamma -q --mu "$mu" $cfg --geometry "$geo" $extra -n "$nr" --cheb "$cr" --rtol "$rt" > "$tmp/r.out" 2> /dev/null ||
    { nok "$what: the reference (n = $nr) failed"; return; }
  local ref m er
  ref=$(val dGamma "$tmp/r.out") m=$(gmax "$tmp/a.h5") er=$(val resolution_error "$tmp/r.out")
  # |ours - ref| <= |ours - true| + |ref - true|: the reference's own estimate
  # counts too (it is far below ours but at mu >= 200, where 2^18 steps of the
  # integrator leave Z's normalisation less accurate than 2^17 do)
  awk -v a="$dg" -v b="$ref" -v e="$est" -v eb="$eb" -v er="$er" -v m="$m" -v what="$what" -v n="$n" -v nr="$nr" \
      -v chosen="${nfix:-1}" -v ks="$(bin/h5cols --attr kappa "$tmp/a.h5")" 'BEGIN {
    err = (a - b) / b; if (err < 0) err = -err
    kappa = m / a; if (kappa < 1) kappa = 1
    bound = eb + er * kappa
    kok = ks >= kappa * (1 - 1e-12) # the stage bounds max|Gi| from above
    aok = chosen != 1 || eb <= 1e-8 || n >= 131072
    printf "%s - %s: n = %d, difference of dGamma %.2g to n = %d; dgamma_error_bound %.2g (resolution_error %.2g) + %.2g (reference) x kappa %.3g (stage: %.3g) = %.2g (ratio %.2g)\n",
      (err <= bound && aok && kok ? "ok" : "not ok"), what, n, err, nr, eb, e, er, kappa, ks, bound, err / bound }'
}
for mu in 0.01 0.1 1 3 10 30; do point frozen "$mu"; done
for mu in 0.01 0.1 1 3 10 30; do point dynamic "$mu"; done
# μ = 100 on a coarser grid than its default, cheap enough here (300: below)
point frozen 100 4096
if [ -n "${ES_TEST_FULL:-}" ]; then
  point frozen 300 8192
  for mu in 100 200 300; do point frozen "$mu"; point dynamic "$mu"; done
  point frozen 300 32768
  point frozen 300 65536
else
  echo "ok - mu = 300 on 8192 points and the default grids at mu = 100..300 (2^13..2^17 points, minutes) # SKIP set ES_TEST_FULL=1"
fi

#!/usr/bin/env bash
# Trust off the default path: the resolution follows mu (dGamma within
# --accuracy of a fine reference, the stable roots counted right), the
# multistable state is named, outputs record what was used (conflicting
# options exit 2 naming both values; options a stage does not use exit 2),
# edited inputs are refused (exit 1 naming the check and the file).
set -u
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "ok - $*"; }
nok() { echo "not ok - $*"; }
val() { sed -n "s/^$1 = //p" "$2"; }
cfg="--theta1 0.3 --theta2 2.1 --d-over-l 3"

# ---- accuracy of the default resolution against a fine reference --------------
# reference: n = 16384, or 2x the chosen grid where that is finer (mu = 100)
check_acc() { # mu geometry
  bin/gamma -q --mu "$1" $cfg --geometry "$2" > "$tmp/a.out" 2> "$tmp/a.err" ||
    { nok "gamma mu = $1 $2: failed: $(cat "$tmp/a.err")"; return; }
  local n; n=$(val n_used "$tmp/a.out")
  local nref=$(( 2 * n > 16384 ? 2 * n : 16384 ))
  bin/gamma -q --mu "$1" $cfg --geometry "$2" -n "$nref" > "$tmp/r.out" 2>/dev/null ||
    { nok "gamma mu = $1 $2 -n $nref failed"; return; }
  local e; e=$(awk -v a="$(val dGamma "$tmp/a.out")" -v b="$(val dGamma "$tmp/r.out")" \
    'BEGIN { d = (a - b) / b; print (d < 0 ? -d : d) }')
  local ns=$(val n_stable "$tmp/a.out") nsr=$(val n_stable "$tmp/r.out")
  if awk -v e="$e" 'BEGIN { exit !(e <= 1e-8) }' && [ "$ns" = "$nsr" ]; then
    ok "mu = $1 ($2): n = $n, dGamma within $e of n = $nref (<= 1e-8), $ns stable roots"
  else
    nok "mu = $1 ($2): n = $n, dGamma error $e (want <= 1e-8), stable roots $ns vs $nsr"
  fi
}
for mu in 0.01 1 10 30 100; do check_acc $mu frozen; done
for mu in 0.01 1 10; do check_acc $mu dynamic; done  # x_max < l: the premise holds

bin/gamma -q --mu 1 $cfg > "$tmp/d.out" && [ "$(val n_used "$tmp/d.out")" = 128 ] &&
  [ "$(val cheb_used "$tmp/d.out")" = 8 ] && ok "mu = 1 keeps the defaults n = 128, degree 8" ||
  nok "mu = 1 does not keep n = 128, degree 8"
bin/gamma --mu 1 -n 8 $cfg > /dev/null 2> "$tmp/w.err" && grep -q "warning: -n 8 is too coarse.*estimated relative error" "$tmp/w.err" &&
  ok "an explicit -n 8 is warned about, naming the estimated error" || nok "-n 8: no warning"
bin/gamma --mu 1 -n 8 --strict $cfg > /dev/null 2> "$tmp/w.err"; rc=$?
[ $rc = 2 ] && grep -q "too coarse" "$tmp/w.err" && ok "-n 8 --strict exits 2" || nok "-n 8 --strict: rc $rc"
bin/gamma -q --mu 10 $cfg --geometry frozen > "$tmp/m.out" &&
  [ "$(val state "$tmp/m.out")" = multistable ] && [ "$(val n_stable "$tmp/m.out")" = 3 ] &&
  ok "mu = 10: stable roots 0 and +-2.76 are named multistable" || nok "mu = 10 not multistable"

# ---- a multistable map -----------------------------------------------------------
if bin/statemap -q --mu 30 --d-over-l 3 --geometry frozen --n-theta1 10 --n-theta2 19 \
     -o "$tmp/map.h5" > "$tmp/map.out" 2> "$tmp/map.err"; then
  for d in state n_stable; do
    h5dump -y -w 0 -d /$d -o "$tmp/$d.raw" "$tmp/map.h5" > /dev/null
    tr -s ', \n' '\n\n\n' < "$tmp/$d.raw" | grep -v '^$' > "$tmp/$d"
  done
  mv "$tmp/state" "$tmp/st"; mv "$tmp/n_stable" "$tmp/ns"
  bad=$(paste "$tmp/st" "$tmp/ns" | awk '$1 == 3 && $2 <= 1 {b++} $1 != 3 && $2 > 1 {c++} END {print b + 0, c + 0}')
  nm=$(val multistable "$tmp/map.out")
  if [ "$nm" -gt 0 ] && [ "$(wc -l < "$tmp/st")" = 190 ] && [ "$bad" = "0 0" ]; then
    ok "mu = 30 map (10 x 19): $nm multistable cells, each state 3 with /n_stable > 1"
  else
    nok "mu = 30 map: multistable $nm, mismatches $bad"
  fi
else
  nok "mu = 30 map failed: $(cat "$tmp/map.err")"
fi

# ---- provenance: what was used is what is recorded; conflicts refused -------------
bin/limitcycle -q -o "$tmp/lc.h5" > /dev/null && bin/prc -q -i "$tmp/lc.h5" -o "$tmp/prc.h5" > /dev/null
bin/limitcycle -q --mu 2 -o "$tmp/lc2.h5" > /dev/null
bin/limitcycle -q -n 64 -o "$tmp/lc64.h5" > /dev/null
refuse() { # words... -- command (exit 2; WANT_RC=3 for a premise)
  local words=() want=${WANT_RC:-2}
  while [ "$1" != -- ]; do words+=("$1"); shift; done
  shift
  "$@" > "$tmp/p.out" 2> "$tmp/p.err"
  local rc=$? miss=""
  for w in "${words[@]}"; do grep -qF -- "$w" "$tmp/p.err" || miss="$miss '$w'"; done
  if [ $rc = "$want" ] && [ -z "$miss" ] && [ ! -s "$tmp/p.out" ]; then ok "exit $want: ${*:1:6}"
  else nok "${*:1:6}: rc $rc, missing$miss: $(head -c 300 "$tmp/p.err")"; fi
}
refuse "--mu = 3" "mu = 1" "$tmp/prc.h5" -- bin/gamma -i "$tmp/prc.h5" --mu 3
refuse "-n/--n = 64" "n = 128" -- bin/gamma -i "$tmp/prc.h5" -n 64
refuse "--rtol = 1e-10" "rtol = 9.9999999999999998e-13" -- bin/statemap -i "$tmp/prc.h5" --rtol 1e-10
refuse "--mu = 1" "mu = 2" "paper.conf" -- bin/prc -i "$tmp/lc2.h5" --params data/params/paper.conf
refuse "n = 64" "n = 128" -- bin/prc -i "$tmp/lc64.h5" --params data/params/cycle.conf
refuse "--mu = 3" "mu = 1" "$tmp/prc.h5" -- bin/noise -i "$tmp/prc.h5" --D 1e-4 --mu 3
refuse "-n/--n = 64" "n = 128" -- bin/noise -i "$tmp/prc.h5" --D 1e-4 -n 64
refuse "--mu = 3" "mu = 1" "$tmp/prc.h5" -- bin/energy -i "$tmp/prc.h5" --mu 3
# the premise looks at mu through the cycle's relaxation (Floquet exponent)
WANT_RC=3 refuse "relaxation" "Floquet exponent -0.03" -- bin/gamma --mu 0.03 --scene B
# the same refusal as a record (ES_REFUSAL_FILE): what other programs read instead of the message
rm -f "$tmp/ref.txt"
ES_REFUSAL_FILE=$tmp/ref.txt bin/gamma -q --mu 0.03 --scene B -o "$tmp/ref.h5" > /dev/null 2>&1; rc=$?
[ $rc = 3 ] && [ "$(head -1 "$tmp/ref.txt")" = "# elastosync refusal record" ] &&
  grep -qx 'program = gamma' "$tmp/ref.txt" && grep -qx 'status = 3' "$tmp/ref.txt" &&
  grep -qx 'premise = weak-coupling' "$tmp/ref.txt" && grep -q '^message = weak-coupling premise fails' "$tmp/ref.txt" &&
  grep -q '^command = bin/gamma -q --mu 0.03 --scene B' "$tmp/ref.txt" && [ ! -e "$tmp/ref.h5" ] &&
  ok "ES_REFUSAL_FILE: exit 3 and a refusal record (program, status, premise = weak-coupling, message, command), no output" ||
  nok "ES_REFUSAL_FILE: rc $rc, record: $(head -c 400 "$tmp/ref.txt" 2>/dev/null)"
rm -f "$tmp/ref2.txt"
ES_REFUSAL_FILE=$tmp/ref2.txt bin/gamma -q --mu 0 > /dev/null 2>&1; rc=$?
[ $rc = 2 ] && [ ! -e "$tmp/ref2.txt" ] && ok "bad input exits 2 and writes no refusal record" ||
  nok "bad input with ES_REFUSAL_FILE: rc $rc"
bin/gamma -q --mu 0.3 --scene B > /dev/null 2> "$tmp/w.err" && [ ! -s "$tmp/w.err" ] &&
  bin/gamma --mu 0.1 --scene B 2>&1 > /dev/null | grep -q "marginal: coupling against the cycle's relaxation" &&
  ok "gamma scene B: mu = 0.3 accepted silently, mu = 0.1 warned (relaxation), mu = 0.03 refused" ||
  nok "gamma scene B: the relaxation premise at mu = 0.3 / 0.1"
refuse "--theta1 has no effect on statemap" -- bin/statemap --theta1 1
refuse "--mu has no effect on greens" -- bin/greens --mu 2
refuse "--theta1 has no effect on decay" -- bin/decay --theta1 1
refuse "--theta1 has no effect on limitcycle" -- bin/limitcycle --theta1 1
bin/prc -q -i "$tmp/lc64.h5" -o "$tmp/prc64.h5" > /dev/null
bin/gamma -q -i "$tmp/prc64.h5" -o "$tmp/g.h5" > /dev/null &&
  [ "$(h5dump -a /parameters/n "$tmp/g.h5" | sed -n 's/^ *(0): //p')" = 64 ] &&
  ok "gamma -i records the input's n in /parameters" || nok "gamma -i: /parameters/n not the input's"

# ---- parameter files read by the stages' own parser (as make passes them) --------
printf 'd-min = 40\nd-max = 120\nn_d = 5\n' > "$tmp/f4.conf"
bin/decay -q --params data/params/paper.conf --params "$tmp/f4.conf" > /dev/null &&
  ok "a second --params file with n_d = 5 is read" || nok "n_d = 5 in a second --params"
printf 'n-d = 5\nn-d = 6\n' > "$tmp/dup.conf"
bin/decay --params "$tmp/dup.conf" > /dev/null 2> "$tmp/e"; rc=$?
[ $rc = 2 ] && grep -q "given twice" "$tmp/e" && ok "a key repeated in a file is refused" || nok "repeated key: rc $rc"
printf 'mu = 2\n' > "$tmp/mu.conf"
bin/limitcycle --params data/params/paper.conf --params "$tmp/mu.conf" > /dev/null 2> "$tmp/e"; rc=$?
[ $rc = 2 ] && grep -q "also given in" "$tmp/e" && ok "a key in two --params files is refused" || nok "key in two files: rc $rc"

# ---- edited inputs: exit 1 naming the check and the file --------------------------
tool=$BUILD/tests/test_store_checks
for e in x:x_max z:normalisation; do
  w=${e%%:*} word=${e#*:}
  "$tool" --edit "$tmp/prc.h5" "$tmp/ed_$w.h5" "$w" || { nok "cannot write the edited file ($w)"; continue; }
  bin/gamma -i "$tmp/ed_$w.h5" > "$tmp/p.out" 2> "$tmp/p.err"; rc=$?
  [ $rc = 1 ] && grep -q "$word" "$tmp/p.err" && grep -qF "ed_$w.h5" "$tmp/p.err" &&
    ok "edited input ($w) exits 1 naming the $word check and the file" ||
    nok "edited input ($w): rc $rc: $(cat "$tmp/p.err")"
done

# ---- dns --compliance chebyshev: the interpolants of M, recorded ------------------
bin/dns -i "$tmp/prc.h5" --scene B --tmax 1500 -o "$tmp/dx.h5" > "$tmp/dx.out" 2> /dev/null &&
  bin/dns -i "$tmp/prc.h5" --scene B --tmax 1500 --compliance chebyshev -o "$tmp/dc.h5" > "$tmp/dc.out" 2> /dev/null
rc=$?
e=$(sed -n 's/^compliance_error = //p' "$tmp/dc.out")
fx=$(sed -n 's/^final_dphi = //p' "$tmp/dx.out")
fc=$(sed -n 's/^final_dphi = //p' "$tmp/dc.out")
par=$(h5dump -a /parameters/compliance "$tmp/dc.h5" 2>/dev/null | sed -n 's/^ *(0): "\(.*\)"$/\1/p')
attr=$(h5dump -a /compliance_error "$tmp/dc.h5" 2>/dev/null | sed -n 's/^ *(0): //p')
[ $rc = 0 ] && awk -v e="$e" -v a="$fx" -v b="$fc" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(e > 0 && e <= 1e-12 && d <= 1e-9) }' &&
  [ "$par" = chebyshev ] && [ -n "$attr" ] && ! grep -q compliance_error "$tmp/dx.out" &&
  ok "dns --compliance chebyshev: M to $e, final dphi $fc against $fx with the kernels; recorded in /parameters and as compliance_error" ||
  nok "dns --compliance chebyshev: rc $rc, error '$e', final dphi '$fc' vs '$fx', /parameters/compliance '$par', attribute '$attr'"

# ---- where the model itself breaks down, the simulations refuse too -------------------
# (the weak-coupling premise only warns for dns and noise, which run the full
# model; poles that would cross, x_max >= l in the dynamic geometry, leave no
# model to run: exit 3 (a premise) before any work, no output)
for cmd in "bin/dns -q --l 1 --tmax 500" "bin/noise -q --l 1 --beat-cv 0.01 --method langevin --realisations 2 --tmax 400"; do
  rm -f "$tmp/xl.h5" "$tmp/xl.rec"
  ES_REFUSAL_FILE=$tmp/xl.rec $cmd -o "$tmp/xl.h5" > /dev/null 2> "$tmp/xl.err"
  rc=$?
  [ $rc = 3 ] && grep -q "reaches the cell length" "$tmp/xl.err" && [ ! -e "$tmp/xl.h5" ] &&
    grep -qx 'premise = poles-cross' "$tmp/xl.rec" &&
    ok "${cmd%% *} with x_max >= l (dynamic geometry): refused, exit 3, premise = poles-cross, no output" ||
    nok "${cmd%% *} with x_max >= l: rc $rc, $(head -c 200 "$tmp/xl.err")"
done
# a run that breaks down on the way (coupling x1e4 drives a cell's poles
# together) stops at once with exit 3 (the model broke down) and says so (it
# used to creep on for hours with the adaptive integrator)
for m in rk4 adaptive; do
  rm -f "$tmp/xr.h5" "$tmp/xr.rec"
  ES_REFUSAL_FILE=$tmp/xr.rec timeout 60 bin/dns -q --scene B --coupling-scale 1e4 --tmax 50 --method $m -o "$tmp/xr.h5" > /dev/null 2> "$tmp/xr.err"
  rc=$?
  [ $rc = 3 ] && grep -Eq "reached -l|ran away" "$tmp/xr.err" && [ ! -e "$tmp/xr.h5" ] &&
    grep -qx 'premise = breakdown' "$tmp/xr.rec" &&
    ok "dns --method $m, coupling x1e4: stops, exit 3, premise = breakdown, names it, no output" ||
    nok "dns --method $m, coupling x1e4: rc $rc, $(head -c 200 "$tmp/xr.err")"
done

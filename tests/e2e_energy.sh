#!/usr/bin/env bash
# End-to-end tests of bin/energy, the energetic maps of bin/statemap and
# bin/energymu: result lines and datasets, the frozen identity
# H(0) − H(π) = 2 m C(0) between the two energies (H_X: m = (M⁻¹)12, H_F:
# m = M12 k², so their ratio is −1/(k² det M)), the same cycle from -i and
# in memory, the states of the paper's scenes, byte-identical reruns, and
# the shared bad-input checks.
set -u
cd "$(dirname "$0")/.."
prog=bin/energy
. tests/lib_e2e.sh

need "$prog" bin/prc bin/statemap bin/energymu bin/compliance
bin/prc -q -o "$tmp/prc.h5" > /dev/null 2>&1 || nok "bin/prc failed"

# --- the three scenes -----------------------------------------------------------
for s in A B C; do
  if "$prog" -q -i "$tmp/prc.h5" --scene $s -o "$tmp/e$s.h5" > "$tmp/o$s" 2> "$tmp/err"; then ok "scene $s runs"
  else nok "scene $s runs: $(cat "$tmp/err")"; fi
done
for k in HX_in_minus_anti HF_in_minus_anti state_HX state_HF state_dynamical projection_coefficient \
         gradient_share dGamma_grad_share dGamma_perp_share descent_HX descent_HF gradient_flow; do
  check_run "result line $k" grep -q "^$k = " "$tmp/oA"
done
check_run "A: dynamical state in-phase" [ "$(val state_dynamical "$tmp/oA")" = in-phase ]
check_run "B: dynamical state in-phase" [ "$(val state_dynamical "$tmp/oB")" = in-phase ]
check_run "C: dynamical state anti-phase" [ "$(val state_dynamical "$tmp/oC")" = anti-phase ]
# H_X and H_F always select opposite states in the frozen geometry (sign of M12
# against (M⁻¹)12 = −M12/det); in the dynamic geometry at the scenes as well
for s in A B C; do
  check_run "$s: H_X and H_F select opposite states" [ "$(val state_HX "$tmp/o$s")" != "$(val state_HF "$tmp/o$s")" ]
done
h5dump -H "$tmp/eA.h5" > "$tmp/head" 2>&1
for d in dphi H_X H_F Gamma Gamma_grad Gamma_perp phase Zy Zy_grad Zy_perp; do
  check_run "dataset /$d" grep -q "DATASET \"$d\"" "$tmp/head"
done
check_run "schema attribute is energy" sh -c "h5dump -a /schema '$tmp/eA.h5' | grep -q '\"energy\"'"

# --- frozen: H_X(0) − H_X(π) over H_F(0) − H_F(π) is −1/(k² det M(0, 0)) ----------
"$prog" -q -i "$tmp/prc.h5" --scene B --geometry frozen > "$tmp/fB" 2>&1
bin/compliance -q --scene B --geometry frozen > "$tmp/cB" 2>&1
ratio=$(awk -v x="$(val HX_in_minus_anti "$tmp/fB")" -v f="$(val HF_in_minus_anti "$tmp/fB")" 'BEGIN { printf "%.17g", x / f }')
want=$(awk -v a="$(val M11 "$tmp/cB")" -v b="$(val M12 "$tmp/cB")" -v c="$(val M22 "$tmp/cB")" \
  'BEGIN { k = 2 * 3.141592653589793 * 25; printf "%.17g", -1 / (k * k * (a * c - b * b)) }')
check_run "frozen B: (H_X(0) - H_X(pi)) / (H_F(0) - H_F(pi)) = -1/(k^2 det M)" near "$ratio" "$want" 1e-12

# --- -i and the in-memory cycle agree; reruns are byte-identical --------------------
"$prog" -q --scene C > "$tmp/mC" 2>&1
check_run "without -i: same HX_in_minus_anti" [ "$(val HX_in_minus_anti "$tmp/mC")" = "$(val HX_in_minus_anti "$tmp/oC")" ]
cp "$tmp/eC.h5" "$tmp/first.h5"
"$prog" -q -i "$tmp/prc.h5" --scene C -o "$tmp/eC.h5" > /dev/null 2>&1
check_run "two runs give byte-identical files" cmp -s "$tmp/eC.h5" "$tmp/first.h5"

# --- the energetic maps of bin/statemap ------------------------------------------------
bin/statemap -q -i "$tmp/prc.h5" --d-over-l 2.5 --n-theta1 10 --n-theta2 19 -o "$tmp/sm.h5" > "$tmp/sm" 2>&1
check_run "statemap prints agree_HX and agree_HF" sh -c "grep -q '^agree_HX = ' '$tmp/sm' && grep -q '^agree_HF = ' '$tmp/sm'"
h5dump -H "$tmp/sm.h5" > "$tmp/smh" 2>&1
for d in state_HX state_HF HX_in_minus_anti HF_in_minus_anti; do
  check_run "statemap dataset /$d" grep -q "DATASET \"$d\"" "$tmp/smh"
done
bin/h5cols --grid "$tmp/sm.h5" /theta1 /theta2 /state /state_HX /state_HF > "$tmp/g.txt"
frac=$(awk '!/^#/ && NF == 5 { n++; s += ($3 == $5) } END { printf "%.17g", s / n }' "$tmp/g.txt")
check_run "agree_HF is the fraction of cells with /state == /state_HF" [ "$frac" = "$(val agree_HF "$tmp/sm")" ]

# --- bin/energymu on a small sweep --------------------------------------------------------
bin/energymu -q --mu-min 0.5 --mu-max 2 --n-mu 2 --n-theta1 4 --n-theta2 7 --d-over-l 2.5 \
  -o "$tmp/mu.h5" > "$tmp/mu" 2> "$tmp/muerr"
check_run "energymu runs" [ -s "$tmp/mu.h5" ]
check_run "energymu: two values of mu" [ "$(val mu "$tmp/mu")" = "0.5,2" ]
for d in mu agree_HX agree_HF multistable gradient_share_median projection_cosine; do
  check_run "energymu dataset /$d" sh -c "h5dump -H '$tmp/mu.h5' | grep -q 'DATASET \"$d\"'"
done

# --- bad input --------------------------------------------------------------------------
bad_input "--cheb 0" "--cheb" "$tmp/eA.h5" "$prog" -q -i "$tmp/prc.h5" --cheb 0
WANT_RC=3 bad_input "overlapping cells (a premise: exit 3)" "--d" "$tmp/eA.h5" "$prog" -q -i "$tmp/prc.h5" --theta1 0 --theta2 0 --d 15
bad_input "energymu --mu-max below --mu-min" "--mu-max" "$tmp/mu.h5" bin/energymu -q --mu-min 2 --mu-max 1
bad_input "energymu --n-mu 0" "--n-mu" "$tmp/mu.h5" bin/energymu -q --n-mu 0

#!/usr/bin/env bash
# End-to-end checks of the layer options (--thickness, --base; doc/layer.md,
# doc/substrate.md): a thick layer gives the half-space's compliances and
# dGamma to 1e-10; --thickness inf is the default, recorded nowhere; a layer
# is recorded in /parameters with its unit; bin/greens on both bases (the
# free-slip gauge K(0) = K_half(0)); --model auto's substrate choice; the
# decay stage's law on a layer; a state map on a layer the same at 1 and 2
# threads. Bad layer options are in e2e_bad_input.sh.
set -u
cd "$(dirname "$0")/.."
. tests/lib_e2e.sh

need bin/compliance bin/greens bin/gamma bin/decay bin/statemap bin/prc bin/limitcycle

# ---- h = 1e6 um against the half-space (the issue's check) -------------------------
bin/compliance --scene A --geometry frozen > "$tmp/hs.txt" 2> /dev/null
bin/compliance --scene A --geometry frozen --thickness 1e6 > "$tmp/l6.txt" 2> /dev/null
check '[ $? -eq 0 ]' "compliance --thickness 1e6 exits 0"
for k in M11 M12 M22 self_coefficient interaction_coefficient; do
  a=$(val $k "$tmp/l6.txt") b=$(val $k "$tmp/hs.txt")
  check "near '$a' '$b' 1e-10" "compliance --scene A --geometry frozen --thickness 1e6: $k = $a, half-space $b (1e-10)"
done
bin/compliance --scene A --geometry frozen --thickness inf > "$tmp/inf.txt" 2> /dev/null
check 'cmp -s "$tmp/inf.txt" "$tmp/hs.txt"' "--thickness inf prints the half-space's values, bit for bit"

bin/limitcycle -q -n 64 -o "$tmp/lc.h5" > /dev/null && bin/prc -q -i "$tmp/lc.h5" -o "$tmp/prc.h5" > /dev/null
for sc in A B C; do
  bin/gamma -q -i "$tmp/prc.h5" --scene $sc > "$tmp/g$sc.txt"
  bin/gamma -q -i "$tmp/prc.h5" --scene $sc --thickness 1e6 > "$tmp/g6$sc.txt"
  a=$(val dGamma "$tmp/g6$sc.txt") b=$(val dGamma "$tmp/g$sc.txt")
  check "near '$a' '$b' 1e-10" "gamma --scene $sc --thickness 1e6: dGamma $a, half-space $b (1e-10)"
  check '[ "$(val state "$tmp/g6$sc.txt")" = "$(val state "$tmp/g$sc.txt")" ]' "scene $sc: the same state"
done

# ---- what is recorded ------------------------------------------------------------------
bin/gamma -q -i "$tmp/prc.h5" --scene A -o "$tmp/ghs.h5" > /dev/null
bin/gamma -q -i "$tmp/prc.h5" --scene A --thickness inf -o "$tmp/ginf.h5" > /dev/null
check "h5diff '$tmp/ghs.h5' '$tmp/ginf.h5' > /dev/null" "--thickness inf: the same file contents as the default"
check "! h5dump -a /parameters/thickness '$tmp/ghs.h5' > /dev/null 2>&1" "the half-space records no thickness"
check "! h5dump -a /parameters/base '$tmp/ghs.h5' > /dev/null 2>&1" "the half-space records no base"
bin/gamma -q -i "$tmp/prc.h5" --scene A --thickness 20 --base free-slip -o "$tmp/g20.h5" > /dev/null
check "h5dump -a /parameters/thickness '$tmp/g20.h5' | grep -q '(0): 20$'" "a layer records thickness = 20"
check "h5dump -a /parameters/units '$tmp/g20.h5' | grep -q 'thickness: um'" "... in um"
check "h5dump -a /parameters/base '$tmp/g20.h5' | grep -q 'free-slip'" "... and its base"
check "! h5diff '$tmp/ghs.h5' '$tmp/g20.h5' /Gamma /Gamma > /dev/null 2>&1" "a 20 um layer changes Gamma"

# ---- bin/greens on a layer -------------------------------------------------------------
bin/greens --thickness 20 --base no-slip --at 40,0 > "$tmp/gn.txt" 2> /dev/null
check '[ $? -eq 0 ] && [ -n "$(val Kxx "$tmp/gn.txt")" ]' "greens --thickness 20 --base no-slip --at 40,0: Kxx = $(val Kxx "$tmp/gn.txt"), Kyy = $(val Kyy "$tmp/gn.txt")"
bin/greens --at 40,0 > "$tmp/gh.txt" 2> /dev/null
check "awk -v a=$(val Kxx "$tmp/gn.txt") -v b=$(val Kxx "$tmp/gh.txt") 'BEGIN {exit !(a < b)}'" "the bonded layer is stiffer at 40 um than the half-space"
# free slip: reported in the gauge K(0) = K_half(0); only differences are physical
bin/greens > "$tmp/o_h.txt" 2> /dev/null
bin/greens --thickness 20 --base free-slip > "$tmp/o_f.txt" 2> /dev/null
check "near '$(val Kxx "$tmp/o_f.txt")' '$(val Kxx "$tmp/o_h.txt")' 1e-12" "free-slip: K(0) = K_half(0) to the table's accuracy (the documented gauge)"
bin/greens -q --thickness 20 --base free-slip --at 40,0 -o "$tmp/gf.h5" > "$tmp/gf.txt"
check '[ $? -eq 0 ] && h5ls "$tmp/gf.h5/G_parallel" > /dev/null 2>&1' "greens -o on a free-slip layer writes the table"
check "! h5dump -d /K_perp '$tmp/gf.h5' | grep -qi nan && ! h5dump -d /G_perp '$tmp/gf.h5' | grep -qi nan" "no NaN in the layer's table"
check "h5dump -a /gauge '$tmp/gf.h5' | grep -q 'K(0) = K_half(0)'" "the table names its gauge"
bin/greens --help | tr '\n' ' ' > "$tmp/help.txt"
check "grep -q 'free-slip' '$tmp/help.txt' && grep -q 'only differences' '$tmp/help.txt'" "greens --help says what free-slip reports"

# ---- --model auto on a layer -----------------------------------------------------------
bin/gamma -q -i "$tmp/prc.h5" --scene A --thickness 1e6 --model auto > "$tmp/a6.txt"
check '[ "$(val model_substrate "$tmp/a6.txt")" = half-space ]' "auto on a 1e6 um layer uses the half-space (estimate $(val model_substrate_estimate "$tmp/a6.txt"))"
bin/gamma -q -i "$tmp/prc.h5" --scene A --thickness 20 --model auto > "$tmp/a20.txt"
check '[ "$(val model_substrate "$tmp/a20.txt")" = layer ]' "auto on a 20 um layer keeps the layer (estimate $(val model_substrate_estimate "$tmp/a20.txt"))"
check '! grep -q model_substrate "$tmp/gA.txt"' "the half-space prints no substrate choice"
bin/gamma -q -i "$tmp/prc.h5" --scene A --thickness 1e6 --model auto -o "$tmp/a6.h5" > /dev/null
check "h5dump -a /model_substrate '$tmp/a6.h5' | grep -q half-space" "the choice is recorded in the file"

# ---- the decay stage on a layer --------------------------------------------------------
bin/decay -q -i "$tmp/prc.h5" --thickness 10 --d-min 32 --d-max 160 --n-d 12 -o "$tmp/dec.h5" > "$tmp/dec.txt"
check '[ $? -eq 0 ]' "decay on a 10 um layer exits 0"
check '! grep -q far_constant "$tmp/dec.txt" && ! h5ls "$tmp/dec.h5/far_field_A" > /dev/null 2>&1' "no d^-3 far field on a layer"
check "awk -v r=$(val exp_rate_A "$tmp/dec.txt") -v y=$(val kernel_decay_rate "$tmp/dec.txt") 'BEGIN {exit !(r > 0.5 * y && r < 1.5 * y)}'" "the fitted rate $(val exp_rate_A "$tmp/dec.txt") is near the kernel's $(val kernel_decay_rate "$tmp/dec.txt")"
check "h5ls '$tmp/dec.h5/kernel_error_B' > /dev/null 2>&1" "the kernel's error per distance is written"

# ---- a state map on a layer: the same at any thread count ------------------------------
OMP_NUM_THREADS=1 bin/statemap -q -i "$tmp/prc.h5" --thickness 20 --n-theta1 4 --n-theta2 7 --d-over-l 2.5 -o "$tmp/m1.h5" > /dev/null
OMP_NUM_THREADS=2 bin/statemap -q -i "$tmp/prc.h5" --thickness 20 --n-theta1 4 --n-theta2 7 --d-over-l 2.5 -o "$tmp/m2.h5" > /dev/null
check 'cmp -s "$tmp/m1.h5" "$tmp/m2.h5"' "a state map on a layer is byte-identical at 1 and 2 threads"
exit 0

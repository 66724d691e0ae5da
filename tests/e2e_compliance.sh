#!/usr/bin/env bash
# End-to-end checks of bin/compliance: printed values parse, M is symmetric,
# the paper's self coefficient, the far-field path and formula, frozen vs
# dynamic geometry, byte-stable -o, and bad input (exit 2, option named, no
# output file created, an existing one left byte-identical).
set -u
cd "$(dirname "$0")/.."
BIN=bin/compliance
. tests/lib_e2e.sh
num='^-?[0-9.]+(e[-+]?[0-9]+)?$'

need "$BIN"

"$BIN" -q > "$tmp/a.txt" 2> "$tmp/a.err"
check '[ $? -eq 0 ]' "compliance with the paper's defaults exits 0"
for k in M11 M12 M21 M22 self_coefficient interaction_coefficient far_field_path; do
  v=$(val "$k" "$tmp/a.txt")
  check "[[ '$v' =~ $num ]]" "$k = $v parses as a number"
done
check '[ "$(val M12 "$tmp/a.txt")" = "$(val M21 "$tmp/a.txt")" ] && [ "$(val M11 "$tmp/a.txt")" = "$(val M22 "$tmp/a.txt")" ]' \
  "M is symmetric and M11 = M22 at X1 = X2"
check "awk -v c=$(val self_coefficient "$tmp/a.txt") 'BEGIN {exit !(c > 0.045 && c < 0.051)}'" \
  "self coefficient (M^-1)11/k is about 0.048 for the paper's parameters"
check '[ "$(val far_field_path "$tmp/a.txt")" = 0 ]' "d/l = 2 uses the direct sum"

# scene C spelled with degrees
"$BIN" -q --theta1 90deg --theta2 0 --d-over-l 2 > "$tmp/c.txt" 2>&1
check '[ $? -eq 0 ] && [[ "$(val M12 "$tmp/c.txt")" =~ $num ]]' "angles in degrees are accepted"

# far field: the automatic path and the point-dipole formula (doc/model.md §5) at d/l = 1000
"$BIN" -q --theta1 0.3 --theta2 1.1 --d-over-l 1000 > "$tmp/f.txt" 2>&1
check '[ "$(val far_field_path "$tmp/f.txt")" = 1 ]' "d/l = 1000 uses the far-field path"
check "awk -v m=$(val M12 "$tmp/f.txt") 'BEGIN {nu = 0.49; t1 = 0.3; t2 = 1.1; d = 20000; \
  br = 2*(1-nu) + 6*(1-nu)*(cos(2*t1) + cos(2*t2)) + 15*nu*cos(2*(t1+t2)) + (2-nu)*cos(2*(t1-t2)); \
  f = -400 * (1+nu) / (8 * 3.14159265358979324 * d^3) * br; e = m/f - 1; exit !(e < 1e-5 && e > -1e-5)}'" \
  "far-field M12 matches the point-dipole formula (doc/model.md §5) to (l/d)^2"
"$BIN" -q --d-over-l 10 --far-switch 20 > "$tmp/s.txt" 2>&1
check '[ "$(val far_field_path "$tmp/s.txt")" = 0 ]' "--far-switch moves the switch"
# the switch is at d = R p l (es_compliance_uses_far): with --pole-span 2, d/l = 10 is below R = 8
"$BIN" -q --d-over-l 10 --pole-span 2 > "$tmp/s2.txt" 2>&1
check '[ "$(val far_field_path "$tmp/s2.txt")" = 0 ] && "$BIN" --help | grep -q "far-switch R  *d/(p l) (p = --pole-span)"' \
  "--far-switch is d/(p l): at --pole-span 2 and d/l = 10 the direct path; --help says d/(p l)"

# frozen geometry ignores --x1/--x2, dynamic does not
"$BIN" -q --geometry frozen --x1 3 --x2 -2 > "$tmp/fr.txt" 2>&1
check 'cmp -s "$tmp/fr.txt" "$tmp/a.txt"' "frozen geometry: X1, X2 ignored (= 0)"
"$BIN" -q --geometry dynamic --x1 3 --x2 -2 > "$tmp/dy.txt" 2>&1
check '! cmp -s "$tmp/dy.txt" "$tmp/a.txt" && [ "$(val M11 "$tmp/dy.txt")" != "$(val M22 "$tmp/dy.txt")" ]' \
  "dynamic geometry: M depends on X1, X2"

# -o
"$BIN" -q -o "$tmp/m.h5" > "$tmp/m.txt" 2>&1
check '[ $? -eq 0 ] && h5ls "$tmp/m.h5/M" >/dev/null 2>&1 && h5ls "$tmp/m.h5/M_inverse" >/dev/null 2>&1' \
  "-o writes /M and /M_inverse"
check 'h5dump -a /self_coefficient "$tmp/m.h5" >/dev/null 2>&1' "-o records self_coefficient"
cp "$tmp/m.h5" "$tmp/first.h5"
"$BIN" -q -o "$tmp/m.h5" > /dev/null 2>&1
check 'cmp -s "$tmp/m.h5" "$tmp/first.h5"' "the output is byte-identical on a second run"

# bad input
# overlapping cells: a premise of the model, exit 3
WANT_RC=3 bad_option --d --d 10
WANT_RC=3 bad_option --d --theta1 0 --theta2 0 --d 25
bad_shared_options
bad_option --x1 --x1 25
bad_option --far-switch --far-switch 1
exit 0

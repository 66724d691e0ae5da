#!/usr/bin/env bash
# End-to-end checks of bin/greens: printed values parse and match the origin
# formula, the -o table is complete, accurate and byte-stable, bad input exits
# 2 naming the option and leaves output files alone.
set -u
cd "$(dirname "$0")/.."
BIN=bin/greens
. tests/lib_e2e.sh

need "$BIN"

"$BIN" --at 3,4 > "$tmp/at.txt" 2> "$tmp/at.err"
check '[ $? -eq 0 ]' "greens --at 3,4 exits 0"
for k in Kxx Kxy Kyy; do
  v=$(val "$k" "$tmp/at.txt")
  check "[[ '$v' =~ ^-?[0-9.]+(e[-+]?[0-9]+)?$ ]]" "$k = $v parses as a number"
done
check "awk -v a=$(val Kxx "$tmp/at.txt") -v b=$(val Kyy "$tmp/at.txt") -v c=$(val Kxy "$tmp/at.txt") \
  'BEGIN {exit !(a > 0 && b > 0 && c > 0)}'" "K at (3,4) is positive with Kxy > 0"

# origin: K(0) = (1+nu)(2-nu)/(2 sqrt(2 pi) E sigma) δ
"$BIN" --sigma 2 --nu 0.3 --E 1.5 > "$tmp/o.txt" 2>/dev/null
check "awk -v k=$(val Kxx "$tmp/o.txt") -v y=$(val Kyy "$tmp/o.txt") -v xy=$(val Kxy "$tmp/o.txt") \
  'BEGIN {w = 1.3 * 1.7 / (2 * sqrt(2 * 3.14159265358979324) * 1.5 * 2); e = (k - w) / w; \
  exit !(e < 1e-14 && e > -1e-14 && k == y && xy == 0)}'" "K(0) matches (1+nu)(2-nu)/(2 sqrt(2 pi) E sigma)"

# table: with the quadrature check (the one run of it: ~1 s)
"$BIN" -q --quad-check -o "$tmp/q.h5" > "$tmp/q.txt" 2> "$tmp/q.err"
check '[ $? -eq 0 ] && [ -f "$tmp/q.h5" ]' "greens --quad-check -o writes the table"
for d in r K_parallel K_perp G_parallel G_perp r_G quad_rel_error; do
  check "h5ls '$tmp/q.h5/$d' >/dev/null 2>&1" "table has /$d"
done
q=$(val quad_max_rel_error "$tmp/q.txt")
check "awk -v q=$q 'BEGIN {exit !(q < 1e-11)}'" "closed form vs quadrature over the table: $q < 1e-11"
# without it: the same table, no quadrature columns
"$BIN" -q -o "$tmp/t.h5" > "$tmp/t.txt" 2> "$tmp/t.err"
check '[ $? -eq 0 ] && [ -f "$tmp/t.h5" ]' "greens -o writes the table"
check '! grep -q "^Kxx" "$tmp/t.txt" && [ ! -s "$tmp/t.txt" ]' "-o alone prints no --at values and no quadrature error"
check "! h5ls '$tmp/t.h5/quad_rel_error' >/dev/null 2>&1" "without --quad-check: no /quad_rel_error"
check "h5diff '$tmp/t.h5' '$tmp/q.h5' /K_parallel /K_parallel && h5diff '$tmp/t.h5' '$tmp/q.h5' /G_perp /G_perp" \
  "the table is the same with and without --quad-check"
check "! h5dump -d /G_parallel '$tmp/t.h5' | grep -qi nan && ! h5dump -d /K_perp '$tmp/t.h5' | grep -qi nan" \
  "no NaN in the table"
cp "$tmp/t.h5" "$tmp/first.h5"
"$BIN" -q -o "$tmp/t.h5" > /dev/null 2>&1
check 'cmp -s "$tmp/t.h5" "$tmp/first.h5"' "the table is byte-identical on a second run"
"$BIN" -q --at 1,2 -o "$tmp/t3.h5" > "$tmp/t3.txt" 2>&1
check 'grep -q "^Kxx = " "$tmp/t3.txt" && [ -f "$tmp/t3.h5" ]' "--at and -o together"

# bad input: exit 2, message names the option, no file created, old file kept
bad_shared_options
bad_option --at --at abc
bad_option --at --at 1
bad_option --rtol --rtol 0
exit 0

#!/usr/bin/env bash
# End-to-end checks of bin/tradeoff that stay fast (the study itself takes
# ~30 s and runs under `make tradeoff`): help, and bad input failing before
# any computation with exit 2, a message naming the option, no output
# created and an existing output left byte-identical.
set -u
cd "$(dirname "$0")/.."
BIN=bin/tradeoff
. tests/lib_e2e.sh

need "$BIN"

"$BIN" --help > "$tmp/help.txt" 2>&1
check '[ $? -eq 0 ] && grep -q -- "--output" "$tmp/help.txt"' "tradeoff --help exits 0 and lists -o"

"$BIN" -o "$tmp/t.txt" > /dev/null 2> "$tmp/e1.txt"
check '[ $? -eq 2 ] && grep -q -- "-o/--output" "$tmp/e1.txt" && [ ! -e "$tmp/t.txt" ] && [ ! -e "$tmp/t.md" ]' \
  "-o without .h5: exit 2 naming -o/--output, nothing written"

"$BIN" > /dev/null 2> "$tmp/e2.txt"
check '[ $? -eq 2 ] && grep -q -- "-o/--output" "$tmp/e2.txt"' "no -o: exit 2 naming -o/--output"

echo keep > "$tmp/old.h5"
cp "$tmp/old.h5" "$tmp/ref.h5"
"$BIN" --nu 0.7 -o "$tmp/old.h5" > /dev/null 2> "$tmp/e3.txt"
check '[ $? -eq 2 ] && grep -q -- "--nu" "$tmp/e3.txt" && cmp -s "$tmp/old.h5" "$tmp/ref.h5" && [ ! -e "$tmp/old.md" ]' \
  "--nu 0.7: exit 2 naming --nu, existing output byte-identical"

"$BIN" --n-theta1 5 -o "$tmp/x.h5" > /dev/null 2> "$tmp/e4.txt"
check '[ $? -eq 2 ] && [ ! -e "$tmp/x.h5" ]' "an option the stage does not take: exit 2, no output"

"$BIN" -o "$tmp/no/such/dir/t.h5" > /dev/null 2> "$tmp/e5.txt"
check '[ $? -ne 0 ] && [ ! -e "$tmp/no" ]' "unwritable -o fails before the study"

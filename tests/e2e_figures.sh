#!/usr/bin/env bash
# End-to-end checks of the figure pipeline: bin/h5cols (columns, grid,
# attributes, errors: exit 2, message, nothing written), bin/pdfdate,
# bin/fig1 (valid PNG/PDF, byte-identical runs, bad input), and a reduced
# run of figures/pipeline.mk (tests/params-small into a scratch DATA/FIGDIR):
# the figures redrawn from the same data byte for byte, nothing to do
# afterwards, and
# touching one parameter file reruns only what depends on it.
set -u
cd "$(dirname "$0")/.."
root=$PWD
. tests/lib_e2e.sh
H=bin/h5cols
need bin/h5cols bin/pdfdate bin/fig1 bin/limitcycle bin/prc bin/gamma bin/dns bin/statemap bin/decay

# ---- h5cols ---------------------------------------------------------------------
bin/limitcycle -q -n 16 -o "$tmp/lc.h5" > "$tmp/lc.out"
bin/prc -q -i "$tmp/lc.h5" -o "$tmp/prc.h5" > /dev/null
bin/gamma -q -i "$tmp/prc.h5" --scene B -o "$tmp/g.h5" > /dev/null
bin/statemap -q -i "$tmp/prc.h5" --d-over-l 6 --n-theta1 3 --n-theta2 4 -o "$tmp/sm.h5" > /dev/null

$H "$tmp/lc.h5" /phase /x /y > "$tmp/cols.txt" 2> "$tmp/cols.err"
check '[ $? -eq 0 ] && [ "$(grep -vc "^#" "$tmp/cols.txt")" = 16 ]' "h5cols: 16 rows for three 16-point datasets"
check 'awk '\''!/^#/ && NF != 3 {bad = 1} END {exit bad}'\'' "$tmp/cols.txt"' "h5cols: three columns in every row"
check '[ "$(head -1 "$tmp/cols.txt")" = "# /phase /x /y" ]' "h5cols: a comment header names the datasets"
# %.17g: the x maximum printed by limitcycle is the first x (phase 0) to the last digit
xmax=$(sed -n 's/^x_max = //p' "$tmp/lc.out")
check '[ "$(awk '\''!/^#/ {print $2; exit}'\'' "$tmp/cols.txt")" = "$xmax" ]' \
  "h5cols: x at phase 0 equals limitcycle's x_max = $xmax digit for digit"
t0=$(sed -n 's/^T0 = //p' "$tmp/lc.out")
check '[ "$($H --attr T0 "$tmp/lc.h5")" = "$t0" ]' "h5cols --attr T0 prints $t0"
check '$H --schema limitcycle "$tmp/lc.h5" /x > /dev/null' "h5cols --schema accepts the right producer"

# errors: exit 2, the message says what is wrong, nothing on stdout
err_case() { # expected-words description command...
  local want=$1 what=$2
  shift 2
  "$@" > "$tmp/e.out" 2> "$tmp/e.err"
  local rc=$?
  check "[ $rc -eq 2 ] && grep -q -- \"$want\" \"$tmp/e.err\" && [ ! -s \"$tmp/e.out\" ]" \
    "h5cols $what: exit 2, message names '$want', no output"
}
err_case "/nope" "missing dataset" $H "$tmp/lc.h5" /x /nope
err_case "elements but" "columns of different lengths" $H "$tmp/g.h5" /stable_roots /dphi
err_case "not 1-D" "2-D dataset as a column" $H "$tmp/sm.h5" /dGamma
err_case "expected 4 x 3" "grid with swapped axes" $H --grid "$tmp/sm.h5" /theta2 /theta1 /dGamma
err_case "not an HDF5 file" "on a text file" $H "$tmp/lc.out" /x
err_case "cannot read" "on a missing file" $H "$tmp/none.h5" /x
err_case "bin/limitcycle" "with the wrong --schema" $H --schema prc "$tmp/lc.h5" /x
err_case "T9" "--attr of a missing attribute" $H --attr T9 "$tmp/lc.h5"
err_case "need FILE" "without datasets" $H "$tmp/lc.h5"
err_case "bad option" "with an unknown option" $H --frobnicate "$tmp/lc.h5" /x
err_case "not a number" "with --decades abc" $H --statemap-rgb --decades abc "$tmp/sm.h5"

$H --grid "$tmp/sm.h5" /theta1 /theta2 /state > "$tmp/grid.txt"
check '[ $? -eq 0 ] && [ "$(grep -c "^$" "$tmp/grid.txt")" = 3 ] && [ "$(grep -vc "^#\|^$" "$tmp/grid.txt")" = 12 ]' \
  "h5cols --grid: 3 rows of 4 'x y z' lines, a blank line after each"
check 'awk '\''NF == 3 && ($3 != 0 && $3 != 1 && $3 != 2) {bad = 1} END {exit bad}'\'' "$tmp/grid.txt"' \
  "h5cols --grid: the int8 /state reads as 0, 1 or 2"
$H --statemap-rgb "$tmp/sm.h5" > "$tmp/rgb.txt"
check '[ $? -eq 0 ] && awk '\''NF == 5 && ($3 > 255 || $4 > 255 || $5 > 255 || $3 < 0) {bad = 1} END {exit bad}'\'' "$tmp/rgb.txt" && grep -q "^# legend" "$tmp/rgb.txt"' \
  "h5cols --statemap-rgb: RGB in 0..255, map then legend"

# ---- pdfdate ------------------------------------------------------------------------
cp "$tmp/lc.out" "$tmp/keep.txt"
bin/pdfdate "$tmp/lc.out" > /dev/null 2> "$tmp/p.err"
check '[ $? -eq 2 ] && grep -q "not a PDF" "$tmp/p.err" && cmp -s "$tmp/lc.out" "$tmp/keep.txt"' \
  "pdfdate on a non-PDF: exit 2, file untouched"

# ---- fig1 ----------------------------------------------------------------------------
bin/fig1 -q -o "$tmp/a.png" && bin/fig1 -q -o "$tmp/a.pdf"
check '[ $? -eq 0 ] && [ "$(head -c 8 "$tmp/a.png" | od -An -tx1 | tr -d " \n")" = 89504e470d0a1a0a ]' \
  "fig1 writes a PNG (magic bytes)"
check '[ "$(head -c 5 "$tmp/a.pdf")" = "%PDF-" ] && tail -c 8 "$tmp/a.pdf" | grep -q "%%EOF"' \
  "fig1 writes a PDF (header and trailer)"
w=$(od -An -tu1 -j16 -N4 "$tmp/a.png" | awk '{print $1*16777216 + $2*65536 + $3*256 + $4}')
check '[ "$w" -ge 1200 ]' "fig1 PNG is $w px wide (>= 150 dpi for a 6 in figure)"
check 'grep -aq "/CreationDate (D:20260101000000Z)" "$tmp/a.pdf"' "fig1 PDF carries the fixed date"
# No clock in the files (checked directly rather than by waiting a second
# between two runs): the PNG has no tIME chunk, the PDF no date but the
# fixed one; then another time zone gives the same bytes.
check '! grep -aq tIME "$tmp/a.png" && [ "$(grep -aoE "D:[0-9]{14}" "$tmp/a.pdf" | sort -u)" = D:20260101000000 ]' \
  "fig1 PNG has no time chunk, the PDF no date but the fixed one"
TZ=Asia/Tokyo bin/fig1 -q -o "$tmp/b.png" && TZ=Asia/Tokyo bin/fig1 -q -o "$tmp/b.pdf"
check 'cmp -s "$tmp/a.png" "$tmp/b.png" && cmp -s "$tmp/a.pdf" "$tmp/b.pdf"' \
  "fig1 PNG and PDF are byte-identical across runs (and time zones)"
SOURCE_DATE_EPOCH=1700000000 bin/fig1 -q -o "$tmp/c.pdf"
check 'grep -aq "/CreationDate (D:20231114221320Z)" "$tmp/c.pdf"' "fig1 honours SOURCE_DATE_EPOCH"
bin/fig1 -q -o "$tmp/a.svg" 2> "$tmp/f.err"
check '[ $? -eq 2 ] && grep -q -- "-o/--output" "$tmp/f.err" && [ ! -e "$tmp/a.svg" ]' \
  "fig1 -o x.svg: exit 2, names -o, nothing written"
cp "$tmp/a.pdf" "$tmp/keep.pdf"
bin/fig1 -q --d-over-l 0.5 -o "$tmp/a.pdf" 2> "$tmp/f.err"
check '[ $? -eq 3 ] && cmp -s "$tmp/a.pdf" "$tmp/keep.pdf"' \
  "fig1 with overlapping cells: exit 3 (a premise), existing output unchanged"

# ---- reduced pipeline ----------------------------------------------------------------
# A copy of the small parameters (so that touching them leaves the tree
# alone); outputs in a scratch directory. The test's own make must not join
# an outer make's jobserver.
unset MAKEFLAGS MFLAGS MAKELEVEL
cp -r tests/params-small "$tmp/params"
run_make() { command make --no-print-directory -C "$root" PARAMS="$tmp/params" DATA="$tmp/run/data" \
               FIGDIR="$tmp/run/figs" "$@"; }
sums() { (cd "$tmp/run" && find . -type f | sort | xargs md5sum); }
# The first build is README's first block as written (tests/e2e_readme.sh
# leaves it to this test: one reduced pipeline in make check, not two), its
# `make check` line left out (this test is part of that run); its make is
# run_make with -j2, the stages side by side.
block=$(awk '/^```sh$/ { inb = 1; b = ""; next }
             inb && /^```$/ { inb = 0; if (b ~ /(^|\n)make all/ && b ~ /(^|\n)make check/) { printf "%s", b; exit } next }
             inb { b = b $0 "\n" }' README.md | grep -v '^make check\([[:space:]]\|$\)')
start=$(date +%s%N)
if [ -z "$block" ]; then echo "no README block with make all and make check" > "$tmp/m1.out"; rc=1
else
  (export root tmp; export -f run_make; make() { run_make -j2 "$@"; }; export -f make
   bash -e -c "$block") > "$tmp/m1.out" 2>&1
  rc=$?
fi
secs=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN {printf "%.1f", (b - a) / 1e9}')
check '[ $rc -eq 0 ]' "reduced pipeline: README's block '$(head -1 <<< "$block" | cut -c1-20)…' as written, make -j2, succeeds (${secs} s)"
ok "# SKIP README's first block: its 'make check' line is not run here (this test is part of make check)"
[ $rc -eq 0 ] || sed 's/^/#   /' "$tmp/m1.out" | tail -20
check '[ "$(ls "$tmp/run/figs" | sort | tr "\n" " ")" = "fig1.pdf fig1.png fig10.pdf fig10.png fig2.pdf fig2.png fig3.pdf fig3.png fig4.pdf fig4.png fig5.pdf fig5.png fig6.pdf fig6.png fig7.pdf fig7.png fig7_maps.pdf fig7_maps.png fig9.pdf fig9.png " ]' \
  "reduced pipeline: all twenty figure files"
# gnuplot's complaints (a tic option carried into the next panel, an empty
# data file, an undefined value) go to stderr, which m1.out holds
check '! grep -i "warning" "$tmp/m1.out"' "reduced pipeline: the figure scripts print no gnuplot warning"
grep -i -B1 "warning" "$tmp/m1.out" | sed 's/^/#   /' | head
check '[ "$(grep -c "^\[dns\]" "$tmp/m1.out")" = 4 ] && [ "$(grep -c "^\[statemap\]" "$tmp/m1.out")" = 3 ]' \
  "reduced pipeline: one announcement per stage run (4 dns, 3 statemap: Fig. 3's two, Fig. 7's layer)"
sums > "$tmp/s1"
# The figures again, from the same data: a copy of the run (time stamps
# kept) without its figures and text columns, made up to date. (Each stage's
# output is byte-identical on a rerun: e2e_determinism, e2e_noise and
# e2e_energy check that stage by stage.) run1 is kept for a diagnosis.
cp -a "$tmp/run" "$tmp/run1"
rm -f "$tmp/run/figs"/* && find "$tmp/run/data" -name '*.txt' -delete
run_make -j2 all > "$tmp/m2.out" 2>&1
sums > "$tmp/s2"
check '[ "$(grep -c "^\[dns\]\|^\[statemap\]" "$tmp/m2.out")" = 0 ] && [ "$(grep -c "^\[gnuplot\]" "$tmp/m2.out")" -ge 10 ]' \
  "figures again from the same data: no stage reruns, every gnuplot figure redrawn"
check 'cmp -s "$tmp/s1" "$tmp/s2" && [ "$(wc -l < "$tmp/s1")" -ge 40 ]' \
  "figures and text columns redrawn from the same data: identical checksums ($(wc -l < "$tmp/s1") files, PDF and PNG included)"
[ -s "$tmp/s1" ] && ! cmp -s "$tmp/s1" "$tmp/s2" && diff "$tmp/s1" "$tmp/s2" | sed 's/^/#   /' | head
run_make -q all
check '[ $? -eq 0 ]' "make -q all: up to date after a build"
run_make all > "$tmp/m3.out" 2>&1
check 'grep -q "Nothing to be done for .all." "$tmp/m3.out" && [ "$(wc -l < "$tmp/m3.out")" = 1 ]' \
  "a second make all does no work and says so"

# touching one parameter file reruns exactly its dependants (make -n); the
# file's old time stamp is put back afterwards (touch -r), which leaves the
# tree up to date again without rebuilding
dry() {
  touch -r "$tmp/params/$1" "$tmp/stamp"
  touch "$tmp/params/$1"; run_make -n all > "$tmp/n.out" 2>&1; cp "$tmp/n.out" "$tmp/n.$1"
  touch -r "$tmp/stamp" "$tmp/params/$1"
}
has() { grep -q -- "$1" "$tmp/n.out"; }
dry fig4.conf
check 'has "bin/decay" && has "fig4.pdf" && has "fig4.png" && ! has "bin/dns" && ! has "bin/statemap" && ! has "bin/gamma" && ! has "fig2" && ! has "fig3"' \
  "touch fig4.conf: make -n reruns decay and Fig. 4 only"
dry fig7.conf
check 'has "thickness 10" && has "thickness 100" && has "thickness 20" && has "fig7.pdf" && has "fig7_maps.png" && ! has "bin/dns" && ! has "bin/gamma" && ! has "fig4" && ! has "fig3"' \
  "touch fig7.conf: make -n reruns the layer runs and Fig. 7 only"
dry fig3-colour.conf
check 'has "statemap-rgb" && has "fig3.pdf" && ! has "bin/statemap " && ! has "bin/decay" && ! has "fig2"' \
  "touch fig3-colour.conf: new colour tables and Fig. 3, no state-map computation"
dry fig2-B.conf
check 'has "scene B" && ! has "scene A" && ! has "scene C" && has "fig2.pdf" && ! has "bin/gamma" && ! has "fig3" && ! has "fig4"' \
  "touch fig2-B.conf: reruns the scene-B simulation and Fig. 2 only"
dry fig1.conf
check '[ "$(grep -c "bin/fig1" "$tmp/n.out")" = 2 ] && [ "$(grep -c "bin/\|gnuplot" "$tmp/n.out")" = 2 ]' \
  "touch fig1.conf: reruns only the two Fig. 1 files"
dry paper.conf
check 'has "bin/limitcycle" && has "bin/statemap" && has "bin/decay" && has "fig1.pdf" && has "fig4.png"' \
  "touch paper.conf: reruns everything"

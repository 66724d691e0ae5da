#!/usr/bin/env bash
# End-to-end checks of bin/claims, the evaluator of the claims ledger:
# expressions and criteria on small stage outputs made here (seconds), bad
# ledgers (exit 2, the message names file:line or the alias, nothing written,
# an existing output left byte-identical), and finally whether paper/claims.md
# is up to date with the data under data/ (skipped, with the reason, when
# that data is not there: this test never runs the pipeline).
set -u
cd "$(dirname "$0")/.."
. tests/lib_e2e.sh
C=bin/claims
need bin/claims bin/limitcycle bin/prc bin/gamma bin/statemap bin/h5cols

# ---- small data: a 16-point cycle, one scene, a 3 x 4 state map ------------------
d=$tmp/data
mkdir -p "$d"
bin/limitcycle -q -n 16 -o "$d/lc.h5" > /dev/null
bin/prc -q -i "$d/lc.h5" -o "$d/prc.h5" > /dev/null
bin/gamma -q -i "$d/prc.h5" --scene B -o "$d/g.h5" > /dev/null
bin/statemap -q -i "$d/prc.h5" --d-over-l 2.5 --n-theta1 7 --n-theta2 13 -o "$d/sm.h5" > /dev/null
cat > "$tmp/base.conf" <<'EOF'
# aliases for the tests
file lc = limitcycle lc.h5
file g = gamma g.h5
file sm = statemap sm.h5
def three = cat(1, 2, 3)
EOF
ev() { $C --data "$d" --eval "$1" "$tmp/base.conf" 2> "$tmp/ev.err"; }
num_eq() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN {d = a - b; if (d < 0) d = -d; exit !(d <= t)}'; }

t0=$(bin/h5cols --attr T0 "$d/lc.h5")
check '[ "$(ev lc@T0)" = "$t0" ]' "root attribute lc@T0 = $t0, digit for digit as h5cols prints it"
check '[ "$(ev lc@/parameters/mu)" = 1 ]' "attribute of an object: lc@/parameters/mu = 1"
check '[ "$(ev "len(lc:/x)")" = 16 ]' "dataset lc:/x has 16 elements"
check '[ "$(ev "first(lc:/x)")" = "$(ev lc@x_max)" ]' "x at phase 0 is the cycle's x_max"
check '[ "$(ev "mean(three)")" = 2 ] && [ "$(ev "median(cat(5, 1, 4, 2))")" = 3 ]' "def, mean and median"
check '[ "$(ev "where(three, three != 2)" | tr "\n" " ")" = "1 3 " ]' "where() keeps the masked elements"
check '[ "$(ev "2 ^ 3 - -1 * 2")" = 10 ] && [ "$(ev "(1 + 2) * 3 / 4")" = 2.25 ]' "precedence of ^ * / + - and unary minus"
check '[ "$(ev "three * 2 + 1" | tr "\n" " ")" = "3 5 7 " ]' "scalars broadcast over vectors"
check '[ "$(ev "count(three >= 2)")" = 2 ] && [ "$(ev "all(three > 0)")" = 1 ]' "comparisons give 0/1 masks"
check 'num_eq "$(ev "wrap(3 * pi / 2)")" "-1.5707963267948966" 1e-15' "wrap() to (-pi, pi]"
# a pure first harmonic has all its power there; adding a third harmonic of
# amplitude 1/2 leaves 1/(1 + 1/4) = 0.8 of it
check 'num_eq "$(ev "sinefrac(sin(2 * pi * seq(64) / 64))")" 1 1e-12' "sinefrac of a sine is 1"
check 'num_eq "$(ev "sinefrac(sin(2 * pi * seq(64) / 64) + 0.5 * sin(6 * pi * seq(64) / 64))")" 0.8 1e-12' \
  "sinefrac with a third harmonic of half the amplitude is 0.8"
for k in in_phase anti_phase intermediate; do
  v=$(case $k in in_phase) echo 0;; anti_phase) echo 1;; *) echo 2;; esac)
  check '[ "$(ev "count(sm:/state == '$v')")" = "$(bin/h5cols --attr $k "$d/sm.h5")" ]' \
    "count(sm:/state == $v) equals the map's $k attribute"
done
check '[ "$(ev "mean(square(sm:/state) == transpose(square(sm:/state)))")" = 1 ]' \
  "square/transpose: the map is exchange-symmetric on its square part"
# edge(): a cell is on an edge iff a 4-neighbour differs; recomputed with awk
bin/h5cols --grid "$d/sm.h5" /theta1 /theta2 /state | awk '!/^#/ && NF == 3 {print $3}' > "$tmp/st.txt"
want=$(awk -v R=7 -v C=13 '{s[NR - 1] = $1} END {
  for (i = 0; i < R; i++) for (j = 0; j < C; j++) { e = 0; v = s[i*C + j]
    if (i > 0 && s[(i-1)*C + j] != v) e = 1; if (i < R-1 && s[(i+1)*C + j] != v) e = 1
    if (j > 0 && s[i*C + j-1] != v) e = 1; if (j < C-1 && s[i*C + j+1] != v) e = 1; n += e }
  print n }' "$tmp/st.txt")
check '[ "$(ev "sum(edge(sm:/state))")" = "$want" ]' "edge() marks the $want cells with a differing 4-neighbour"
check '[ "$(ev "sum(near(sm:/state, 0, 0))")" = "$(ev "count(sm:/state == 0)")" ]' \
  "near(m, v, 0) is the cells equal to v"
check '[ "$(ev "len(where(sm:/dGamma, sm:/state == 9))")" = 0 ] && [ -z "$(ev "max(where(three, three > 5))")" ]' \
  "an empty selection stays empty through max()"

# ---- criteria and the table ------------------------------------------------------
cat "$tmp/base.conf" - > "$tmp/crit.conf" <<'EOF'
[pass-approx]
claim = T0/2π near 1.06
paper = ≈ 1.06
criterion = approx 1.06 0.005
value = lc@T0 / (2 * pi)
format = %.4f
[fail-approx]
claim = T0/2π near 1.2
paper = ≈ 1.2
criterion = approx 1.2 0.005
value = lc@T0 / (2 * pi)
[pass-decades]
claim = inside a range
paper = 10–1000
criterion = decades 10 1000 0.5
value = cat(5, 3000)
[fail-decades]
claim = far above a range
paper = 10–1000
criterion = decades 10 1000 0.5
value = cat(100, 150000)
[empty]
claim = nothing selected
paper = < 1
criterion = lt 1
value = where(three, three > 5)
[phase]
claim = scene B locks in phase
paper = in-phase
criterion = inphase
value = g@dphi_star
[antiphase-wrapped]
claim = -3.1 is anti-phase
paper = anti-phase
criterion = antiphase
value = -3.1
[untestable]
claim = a statement without data
paper = yes
criterion = none no data answers it
[pipe|text]
claim = text with | a pipe
paper = a | b
criterion = true
value = 1
EOF
verdict() { awk -F' \\| ' -v id="$1" '$1 == "| " id {print $6}' "$tmp/crit.md"; }
$C -q --data "$d" -o "$tmp/crit.md" "$tmp/crit.conf" 2> "$tmp/crit.err"
rc=$?
# the [pipe|text] header is not a valid id: the ledger is rejected
check '[ $rc -eq 2 ] && grep -q "crit.conf:[0-9]*: claim id" "$tmp/crit.err" && [ ! -e "$tmp/crit.md" ]' \
  "an invalid claim id: exit 2, message names file:line, no table written"
sed -i 's/^\[pipe|text\]/[pipe-text]/' "$tmp/crit.conf"
$C -q --data "$d" -o "$tmp/crit.md" "$tmp/crit.conf" 2> "$tmp/crit.err"
check '[ $? -eq 0 ] && [ -s "$tmp/crit.md" ]' "a ledger with failing claims still exits 0 (differs is a finding)"
for want in pass-approx:reproduced fail-approx:**differs** pass-decades:reproduced \
            fail-decades:**differs** "empty:not checkable" phase:reproduced \
            antiphase-wrapped:reproduced "untestable:not checkable" pipe-text:reproduced; do
  id=${want%%:*} v=${want#*:}
  check '[ "$(verdict "$id")" = "$v" ]' "criterion of [$id] gives '$v'"
done
check 'grep -q "^| pipe-text | text with \\\\| a pipe |" "$tmp/crit.md"' "a '|' in a cell is escaped for Markdown"
# require: a condition every element of which must hold for "reproduced";
# kind = own: marked, and kept out of the count
cat "$tmp/base.conf" - > "$tmp/req.conf" <<'EOF2'
[req-ok]
claim = holds, its requirement too
paper = yes
criterion = gt 0
value = cat(1, 2)
require = cat(1, 1)
require-note = both runs in the paper's state
[req-fail]
claim = holds, its requirement not
paper = yes
criterion = gt 0
value = cat(1, 2, 3)
require = cat(1, 0, 1)
require-note = every run in the paper's state
[own-row]
claim = a check of our own
paper = no statement
criterion = gt 0
value = 1
kind = own
EOF2
$C -q --data "$d" -o "$tmp/req.md" --tsv "$tmp/req.tsv" "$tmp/req.conf" 2> "$tmp/req.err"
check '[ $? -eq 0 ] && grep -q "^req-ok	reproduced	" "$tmp/req.tsv"' "a met requirement leaves the verdict"
check 'grep -q "^req-fail	differs	.*	requirement not met for 1 of 3 (#2): every run in the paper.s state" "$tmp/req.tsv"' \
  "a requirement one element fails turns 'reproduced' into 'differs', naming the element"
check 'grep -q "^own-row	reproduced	1		own$" "$tmp/req.tsv" && grep -q "^| own-row | (own check) a check of our own |" "$tmp/req.md"' \
  "an own check is marked in the table and in the verdict file"
check 'grep -q "^2 claims: 1 reproduced, 1 differ, 0 not checkable. .* Not counted: 1 rows marked" "$tmp/req.md"' \
  "own checks are kept out of the headline count"
printf 'require = 1\n' >> "$tmp/req.conf"
$C -q --data "$d" -o "$tmp/req2.md" "$tmp/req.conf" 2> "$tmp/req.err"
check '[ $? -eq 2 ] && grep -q "go together" "$tmp/req.err"' "require without require-note is refused"
# --tex-text: generated texts as TeX macros, table rows joined by & and \\
printf 'why\tx_1 & 5 %%\nrows+\ta\tb_c\nrows+\td\te\n' > "$tmp/tt.txt"
$C --tex-text "$tmp/tt.txt" > "$tmp/tt.tex"
check '[ $? -eq 0 ] && grep -qxF "\\esdefval{why}{x\\_1 \\& 5 \\%}" "$tmp/tt.tex" && grep -qF "\\esdefval{rows}{a & b\\_c\\\\" "$tmp/tt.tex"' \
  "--tex-text escapes texts as the ledger's and joins table rows"
check 'grep -q "ours spans 100 to 1.5e+05: 1 of 2 values outside" "$tmp/crit.md"' "the decades reason says how far off"
check 'grep -q "9 claims: 5 reproduced, 2 differ, 2 not checkable" "$tmp/crit.md"' "the summary line counts the verdicts"
check 'grep -q "^- \*\*phase\*\* (.*crit.conf:[0-9]*): criterion .inphase.; value .g@dphi_star.; from g.h5 (gamma)" "$tmp/crit.md"' \
  "the sources list names the ledger line, the expression and the file it read"
$C -q --data "$d" -o "$tmp/crit2.md" "$tmp/crit.conf"
check 'cmp -s "$tmp/crit.md" "$tmp/crit2.md"' "two evaluations write identical tables"
$C -q --data "$d" --tex "$tmp/crit.tex" "$tmp/crit.conf"
check 'grep -q "^\\\\esdefclaim{pass-approx}{T0/2π near 1.06}{---}{≈ 1.06}{\\\\ensuremath{1.0605}}{reproduced}" "$tmp/crit.tex"' \
  "--tex writes one \\esdefclaim per claim"
check 'grep -q "^\\\\esdefval{claims-differs}{2}" "$tmp/crit.tex" && grep -q "\\\\esclaimrow{pipe-text}}" "$tmp/crit.tex"' \
  "--tex writes the verdict counts and the row list"
echo 'number tiny = 1.5e-7 ; %.2g' > "$tmp/num.conf"
$C -q --data "$d" --tex "$tmp/num.tex" "$tmp/num.conf"
check 'grep -qx "\\\\esdefval{tiny}{\\\\ensuremath{1.5\\\\times10^{-7}}}" "$tmp/num.tex"' "numbers in TeX: 1.5e-07 becomes 1.5×10^{-7}"

# ---- bad ledgers: exit 2, message, nothing written, an existing file untouched ---
echo "keep me" > "$tmp/old.md"
md5=$(md5sum < "$tmp/old.md")
bad_case() { # expected-words description ledger-text
  printf '%s\n' "$3" > "$tmp/bad.conf"
  $C -q --data "$d" -o "$tmp/old.md" "$tmp/bad.conf" > "$tmp/bad.out" 2> "$tmp/bad.err"
  local rc=$?
  check "[ $rc -eq 2 ] && grep -q -- \"$1\" \"$tmp/bad.err\" && [ \"\$(md5sum < \"$tmp/old.md\")\" = \"$md5\" ] && [ -z \"\$(ls \"$tmp\" | grep 'old.md.tmp')\" ]" \
    "$2: exit 2, message names '$1', existing output unchanged"
}
bad_case "bad.conf:1: \[x\]: no 'criterion'" "claim without a criterion" $'[x]\nclaim = c\npaper = p\nvalue = 1'
bad_case "unknown kind 'roughly'" "unknown criterion" $'[x]\nclaim = c\npaper = p\ncriterion = roughly 1\nvalue = 1'
bad_case "unknown file alias 'nope'" "unknown alias" $'[x]\nclaim = c\npaper = p\ncriterion = true\nvalue = nope@T0'
bad_case "is missing: run .make claims." "missing data file" $'file z = gamma z.h5\n[x]\nclaim = c\npaper = p\ncriterion = true\nvalue = z@dGamma'
bad_case "'.*lc.h5' was written by bin/limitcycle" "file of the wrong stage" $'file z = gamma lc.h5\n[x]\nclaim = c\npaper = p\ncriterion = true\nvalue = z@dGamma'
bad_case "has no dataset '/nope'" "missing dataset" $'file z = limitcycle lc.h5\n[x]\nclaim = c\npaper = p\ncriterion = true\nvalue = len(z:/nope)'
bad_case "unknown function 'frobnicate'" "unknown function" $'[x]\nclaim = c\npaper = p\ncriterion = true\nvalue = frobnicate(1)'
bad_case "expected ')'" "unbalanced parenthesis" $'[x]\nclaim = c\npaper = p\ncriterion = true\nvalue = (1 + 2'
bad_case "operands of '+' have 2 and 3 elements" "shape mismatch" $'[x]\nclaim = c\npaper = p\ncriterion = true\nvalue = cat(1, 2) + cat(1, 2, 3)'
bad_case "refers to itself" "recursive def" $'def a = a + 1\n[x]\nclaim = c\npaper = p\ncriterion = true\nvalue = a'
bad_case "bad.conf:4: \[x\]: 'paper' given twice" "repeated key" $'[x]\nclaim = c\npaper = p\npaper = q'
bad_case "claim \[x\] defined twice" "repeated id" $'[x]\nclaim = c\npaper = p\ncriterion = none n/a\n[x]'
bad_case "unknown key 'valeu'" "misspelt key" $'[x]\nclaim = c\npaper = p\ncriterion = true\nvaleu = 1'
bad_case "needs one of %e %f %g" "format without a conversion" $'[x]\nclaim = c\npaper = p\ncriterion = true\nvalue = 1\nformat = %d'
$C -q --data "$d" --frobnicate "$tmp/crit.conf" > /dev/null 2> "$tmp/opt.err"
check '[ $? -eq 2 ] && grep -q "bad option" "$tmp/opt.err"' "an unknown option: exit 2"

# ---- hypotheses: parameter sets, refusal records, the assembled table ---------------
# A reduced configuration: the hypothesis machinery on the small data above,
# no pipeline run (make claims does the full one).
hc=$tmp/hyp.conf
cat > "$hc" <<'HEOF'
[literal]
title = H0 literal
reason = as written
[double]
title = H1 double
reason = a test reading
set = coupling-scale = 2
set = kprime = 0.5
[scan]
key = coupling-scale
from = 1
to = 100
points = 3
mark = 10
mark-label = ten
show = pass-approx
HEOF
mkdir -p "$tmp/src"
printf 'l = 20\nkprime = 1\ngeometry = dynamic\n' > "$tmp/src/paper.conf"
printf 'dt = 0.1\ntmax = 1000\ndphi0 = 1 2\n' > "$tmp/src/fig2-A.conf"
check '[ "$(paper/hypparams.sh ids "$hc" | tr "\n" " ")" = "double scan-01 scan-02 scan-03 " ]' \
  "hypparams.sh lists the hypotheses and the scan points"
check '[ "$(paper/hypparams.sh scan "$hc" | awk "{print \$2}" | tr "\n" " ")" = "1 10 100 " ]' "the scan is a log grid"
paper/hypparams.sh params "$hc" double "$tmp/src" "$tmp/pd"
check 'grep -qx "coupling-scale = 2" "$tmp/pd/paper.conf" && grep -qx "kprime = 0.5" "$tmp/pd/paper.conf" && ! grep -qx "kprime = 1" "$tmp/pd/paper.conf" && cmp -s "$tmp/src/fig2-A.conf" "$tmp/pd/fig2-A.conf"' \
  "a hypothesis replaces paper.conf's keys and copies the rest"
touch -d '2000-01-01' "$tmp/pd/paper.conf"
paper/hypparams.sh params "$hc" double "$tmp/src" "$tmp/pd"
check '[ "$(stat -c %Y "$tmp/pd/paper.conf")" = "$(date -d 2000-01-01 +%s)" ]' "an unchanged parameter file keeps its time stamp (make reruns nothing)"
paper/hypparams.sh params "$hc" scan-03 "$tmp/src" "$tmp/ps"
check 'cmp -s "$tmp/src/fig2-A.conf" "$tmp/ps/fig2-A.conf" && grep -qx "coupling-scale = 100" "$tmp/ps/paper.conf"' \
  "a scan point sets f and keeps the simulations' tmax (cut to tmax/f, runs near an unstable root had not locked)"
# a premise refusal becomes a record, a bad option stays a failure
paper/hyprun.sh "$d/gr.h5" bin/gamma -q -i "$d/prc.h5" --scene B --coupling-scale 1000 -o "$d/gr.h5" 2> "$tmp/hr.err"
check '[ $? -eq 0 ] && head -1 "$d/gr.h5" | grep -qx "# elastosync refusal record" && grep -qx "premise = weak-coupling" "$d/gr.h5" && grep -qx "status = 3" "$d/gr.h5" && grep -q "^message = weak-coupling premise fails" "$d/gr.h5"' \
  "hyprun.sh: a premise refusal of bin/gamma (exit 3) leaves the stage's refusal record and exits 0"
# a simulation that breaks down on the way (exit 3, premise = breakdown) is recorded the same way
paper/hyprun.sh "$d/dr.h5" bin/dns -q -i "$d/prc.h5" --scene B --coupling-scale 1e4 --tmax 50 -o "$d/dr.h5" 2> /dev/null
check '[ $? -eq 0 ] && grep -qx "premise = breakdown" "$d/dr.h5" && grep -qx "program = dns" "$d/dr.h5"' \
  "hyprun.sh: a dns run that breaks down leaves a refusal record (premise = breakdown)"
# a runtime failure (exit 1: an unreadable input) still fails, whatever its message says
paper/hyprun.sh "$d/g1.h5" bin/gamma -q -i "$tmp/no-such.h5" -o "$d/g1.h5" 2> /dev/null
check '[ $? -ne 0 ] && [ ! -e "$d/g1.h5" ]' "hyprun.sh: any other failure fails (nothing written)"
paper/hyprun.sh "$d/gx.h5" bin/gamma -q --frobnicate -o "$d/gx.h5" 2> /dev/null
check '[ $? -eq 2 ] && [ ! -e "$d/gx.h5" ]' "hyprun.sh: bad input still fails (exit 2, nothing written)"
cat "$tmp/base.conf" - > "$tmp/ref.conf" <<'EOF2'
file gr = gamma gr.h5
[ref]
claim = reads the refused file
paper = x
criterion = gt 0
value = gr@dGamma
[ok]
claim = reads a good file
paper = x
criterion = gt 0
value = g@dGamma
EOF2
$C -q --data "$d" --tsv "$tmp/ref.tsv" -o "$tmp/ref.md" "$tmp/ref.conf"
check '[ $? -eq 0 ] && grep -q "^ref	refused (premise)	—	refused (premise) by bin/gamma: weak-coupling" "$tmp/ref.tsv" && grep -q "^ok	reproduced	" "$tmp/ref.tsv"' \
  "a claim reading a refusal record is 'refused (premise)'; the others are judged"
check 'grep -q "2 claims: 1 reproduced, 0 differ, 0 not checkable, 1 refused (premise)" "$tmp/ref.md"' "the summary counts refusals"
# the assembled table: hypothesis columns, hypotheses, findings, scan, why
cd_=$tmp/cdir
mkdir -p "$cd_"
$C -q --data "$d" -o "$cd_/literal.md" --tsv "$cd_/literal.tsv" "$tmp/crit.conf"
for h in double scan-01 scan-02 scan-03; do mkdir -p "$cd_/$h"; done
cp "$cd_/literal.tsv" "$cd_/scan-01/claims.tsv"
sed 's/^pass-approx\treproduced/pass-approx\tdiffers/; s/^fail-approx\tdiffers/fail-approx\treproduced/' "$cd_/literal.tsv" > "$cd_/double/claims.tsv"
cp "$cd_/double/claims.tsv" "$cd_/scan-02/claims.tsv"; cp "$cd_/double/claims.tsv" "$cd_/scan-03/claims.tsv"
printf 'note = a | finding a\nwhy = H1 is {title:double}; pass-approx holds at f = {scanf:pass-approx}; ours {ours:pass-approx@double}.\n' > "$tmp/findings.conf"
paper/hypreport.sh scan "$hc" "$tmp/crit.conf" "$cd_" > "$cd_/scan.txt"
check '[ "$(grep -v "^#" "$cd_/scan.txt" | awk "{print \$1, \$NF}" | tr "\n" " ")" = "1 1 10 0 100 0 " ]' "the scan columns give each shown claim's verdict per f"
paper/hypreport.sh md "$hc" "$tmp/crit.conf" "$cd_" > "$tmp/hyp.md"
check '[ $? -eq 0 ] && grep -q "^| id | claim | geometry | paper | ours | verdict | H1 double | reason |" "$tmp/hyp.md"' "claims.md gains one verdict column per hypothesis"
check 'grep -q "^| pass-approx | .* | reproduced | \*\*differs\*\*: 1.0605 |" "$tmp/hyp.md"' "a changed verdict shows the hypothesis' value"
check 'grep -q "^| H1 double | a test reading | .coupling-scale = 2., .kprime = 0.5. | .* | fail-approx | pass-approx |" "$tmp/hyp.md"' \
  "the hypotheses table names the changes, what each fixes and what it breaks"
check 'grep -q "^9 claims: 5 reproduced, 2 differ, 2 not checkable" "$tmp/hyp.md"' "the headline stays the literal model's count"
check 'grep -q "^H1 is H1 double; pass-approx holds at f = 1; ours 1.0605.$" "$tmp/hyp.md"' "the paragraph 'why it differs' is filled from the verdicts"
printf 'x\n<!-- ledger:begin -->\nold\n<!-- ledger:end -->\ny\n' > "$tmp/README.md"
paper/hypreport.sh readme "$tmp/hyp.md" "$tmp/README.md"
sed -n "/^<!-- ledger:begin -->$/,/^<!-- ledger:end -->$/p" "$tmp/README.md" > "$tmp/rblock"
check 'grep -q "^\*\*9 claims: 5 reproduced, 2 differ, 2 not checkable\*\*" "$tmp/rblock" &&
  grep -q "^| finding | the paper says | we find |$" "$tmp/rblock" &&
  grep -q "^- \*\*H1 double\*\* (.coupling-scale = 2., .kprime = 0.5.): [0-9]* / [0-9]* / [0-9]* / [0-9]*; runs .*; fixes .fail-approx.$" "$tmp/rblock" &&
  grep -q "^- \*\*factor scan\*\*, .*reproduced at: .pass-approx. 1" "$tmp/rblock" &&
  grep -q "(paper/claims.md)" "$tmp/rblock" && [ "$(wc -l < "$tmp/rblock")" -le 27 ] &&
  [ "$(head -1 "$tmp/README.md")" = x ] && [ "$(tail -1 "$tmp/README.md")" = y ] && ! grep -qx old "$tmp/README.md"' \
  "README's block between its ledger markers: the bold headline, the table of what differs, a line a hypothesis and the scan, the link ($(wc -l < "$tmp/rblock") lines)"
printf 'x\n' > "$tmp/README2.md"
paper/hypreport.sh readme "$tmp/hyp.md" "$tmp/README2.md" 2> "$tmp/rm.err"
check '[ $? -eq 2 ] && grep -q "markers" "$tmp/rm.err" && [ "$(cat "$tmp/README2.md")" = x ]' "a README without the markers is an error, left alone"

# ---- paper/claims.md against the data of `make all` and `make claims` -----------
ledger=paper/claims.conf
hconf=paper/hypotheses.conf
missing=$(awk '$1 == "file" {print $5}' "$ledger" paper/onset.conf | while read -r f; do [ -f "data/$f" ] || echo "data/$f"; done
  for h in $(paper/hypparams.sh ids "$hconf"); do [ -f "data/claims/$h/claims.tsv" ] || echo "data/claims/$h/claims.tsv"; done
  [ -f data/claims/scan.txt ] || echo data/claims/scan.txt)
if [ ! -f paper/claims.md ]; then
  nok "paper/claims.md is missing (run make claims)"
elif [ -n "$missing" ]; then
  echo "ok - skipped: paper/claims.md not compared with the data, $(echo "$missing" | wc -l) of its files are not there (first: $(echo "$missing" | head -1)); run make all && make claims # SKIP"
else
  lc=$tmp/lit
  mkdir -p "$lc"
  $C -q --data data -o "$lc/literal.md" --tsv "$lc/literal.tsv" "$ledger" paper/onset.conf 2> "$tmp/claims.err"
  rc=$?
  check "[ $rc -eq 0 ]" "paper/claims.conf evaluates against data/ ($(grep -c '^\[' "$ledger") claims)"
  if [ $rc -ne 0 ]; then sed 's/^/#   /' "$tmp/claims.err"; fi
  if [ $rc -eq 0 ]; then
    for h in $(paper/hypparams.sh ids "$hconf"); do mkdir -p "$lc/$h"; cp "data/claims/$h/claims.tsv" "$lc/$h/"; done
    cp data/claims/scan.txt "$lc/"
    paper/hypreport.sh md "$hconf" "$ledger" "$lc" > "$tmp/claims.md"
    if cmp -s "$tmp/claims.md" paper/claims.md; then
      ok "paper/claims.md is up to date with data/ ($(sed -n 's/^\([0-9]* claims: .*\)\. A .*/\1/p' paper/claims.md))"
    else
      nok "paper/claims.md is out of date with data/ (run make claims); first differences:"
      diff paper/claims.md "$tmp/claims.md" | head -6 | sed 's/^/#   /'
    fi
    # README's summary block is what the ledger gives
    paper/hypreport.sh readme-block "$tmp/claims.md" > "$tmp/block"
    sed -n '/^<!-- ledger:begin -->$/,/^<!-- ledger:end -->$/p' README.md | sed '1d;$d' > "$tmp/readme-block"
    if [ -s "$tmp/block" ] && cmp -s "$tmp/block" "$tmp/readme-block"; then
      ok "README's summary between its ledger markers is the ledger's ($(wc -l < "$tmp/block") lines)"
    else
      nok "README's summary between <!-- ledger:begin --> and <!-- ledger:end --> differs from the ledger's (run make claims); first differences:"
      diff "$tmp/readme-block" "$tmp/block" | head -6 | sed 's/^/#   /'
    fi
    # the documents of doc/ whose numbers are the data's (paper/docs/ through docnumbers.sh)
    $C -q --data data --numbers "$lc/numbers.tsv" "$ledger" paper/onset.conf paper/numbers.conf 2> "$tmp/num.err" ||
      sed 's/^/#   /' "$tmp/num.err"
    stale=""
    for t in paper/docs/*.md; do
      paper/docnumbers.sh "$lc/numbers.tsv" "$t" - > "$tmp/doc.md" 2> "$tmp/doc.err" &&
        cmp -s "$tmp/doc.md" "doc/${t##*/}" || stale="$stale doc/${t##*/}"
    done
    if [ -z "$stale" ]; then ok "the numbers of $(ls paper/docs/*.md | sed 's|paper/docs/|doc/|' | tr '\n' ' ')are the data's (paper/docs/ filled by make claims)"
    else nok "out of date with the data (run make claims):$stale $(head -2 "$tmp/doc.err")"; fi
  fi
fi

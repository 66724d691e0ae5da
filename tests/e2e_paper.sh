#!/usr/bin/env bash
# The report as built: paper/reproduction.pdf has no missing number and no
# dangling reference, its generated texts are the ledger's (the paragraph
# "why it differs" is paper/claims.md's, the finding counts agree) and every
# verdict its prose states was checked against the ledger when it was built
# (\esrequire). make check does not rebuild the paper (minutes): it inspects
# the products of the last `make paper` (.ci/run builds claims and paper
# before make check) and skips, saying why, when there are none or they are
# older than their sources. ES_TEST_PAPER=1 builds it from a fresh clone of
# this commit instead (`make clean`, `make -j2 paper`: the whole pipeline, the
# ledger's runs, the unit tests it quotes and two pdflatex passes), then
# checks the same and that `make clean` removes what `make paper` made:
#   ES_TEST_PAPER=1 bash tests/e2e_paper.sh
set -u
cd "$(dirname "$0")/.."
root=$PWD
. tests/lib_e2e.sh
BUILD=${BUILD:-build}

# inspect DIR BUILD: the checks on the report built in DIR (its build dir BUILD)
inspect() {
  local dir=$1 b=$2 log=$2/paper/reproduction.log
  check '[ -f "$log" ] && ! grep -E -q "undefined number|Reference .* undefined|There were undefined references" "$log"' \
    "the report's log has no undefined number or reference"
  check '! grep -q "^! " "$log"' "pdflatex reported no error"
  local para tt
  para=$(awk '/^## Why it differs/ { on = 1; next } on && /^## / { on = 0 } on && $0 != "" { print }' "$dir/paper/claims.md")
  printf 'why\t%s\n' "$para" > "$tmp/why.txt"
  tt=$("$dir/bin/claims" --tex-text "$tmp/why.txt")
  check '[ -n "$para" ] && grep -qxF -- "$tt" "$dir/paper/numbers.tex" && grep -qF "\\esval{why}" "$dir/paper/reproduction.tex"' \
    "the report's paragraph 'why it differs' is paper/claims.md's, typeset from paper/numbers.tex"
  local fd fn
  read -r fd fn < <(sed -n -E 's/^Under H0, ([0-9]+) of ([0-9]+) findings differ.*/\1 \2/p' "$dir/paper/claims.md")
  check '[ -n "$fd" ] && grep -qxF "\\esdefval{findings-differ-n}{$fd}" "$dir/paper/numbers.tex" && grep -qxF "\\esdefval{findings-n}{$fn}" "$dir/paper/numbers.tex"' \
    "the report's finding count is paper/claims.md's ($fd of $fn differ)"
  check '[ "$(grep -c "\\\\esrequire{" "$dir/paper/reproduction.tex")" -ge 10 ]' \
    "the report's verdict sentences name the claims they state (\\esrequire)"
  if command -v pdftotext > /dev/null; then
    pdftotext "$dir/paper/reproduction.pdf" "$tmp/p.txt"
    check '! grep -E -q "\[[A-Za-z0-9.-]+\?\]|run make check|Placeholder\." "$tmp/p.txt"' \
      "no missing-number placeholder in the PDF's text"
    # every figure the text names (Figure N, Fig. N) is a figure of the report
    local missing=
    for fig in $(grep -oE '(Figure|Fig\.) ?[0-9]+' "$tmp/p.txt" | grep -oE '[0-9]+$' | sort -u); do
      grep -qE "^Figure $fig:" "$tmp/p.txt" || missing+=" $fig"
    done
    check '[ -z "$missing" ]' "every figure the text refers to is in the report${missing:+ (missing:$missing)}"
    check 'grep -q "τsync ∼ 1/∆Γ\|sync ∼ 1/∆Γ" "$tmp/p.txt" && ! grep -q "˜" "$tmp/p.txt" && ! grep -q "∆Γ_A" "$tmp/p.txt"' \
      "the ledger's τ_sync ~ 1/ΔΓ and ΔΓ_A are typeset (∼, subscripts), not a tilde accent or an underscore"
  else
    ok "PDF text # SKIP no pdftotext (Debian: poppler-utils; make test-deps installs it)"
  fi
  if command -v pdfinfo > /dev/null; then
    check 'pdfinfo "$dir/paper/reproduction.pdf" | grep -q "^Title: *Elastic synchronisation"' "the PDF has a title in its metadata"
  else
    ok "PDF metadata # SKIP no pdfinfo (Debian: poppler-utils; make test-deps installs it)"
  fi
}

if [ -z "${ES_TEST_PAPER:-}" ]; then
  pdf=paper/reproduction.pdf
  if [ ! -f "$pdf" ]; then
    echo "ok - the built report # SKIP paper/reproduction.pdf is not built (make paper; .ci/run builds it before make check)"
    exit 0
  fi
  stale=
  for f in paper/reproduction.tex paper/numbers.tex paper/claims.md; do
    [ "$f" -nt "$pdf" ] && stale+=" $f"
  done
  if [ -n "$stale" ]; then
    echo "ok - the built report # SKIP paper/reproduction.pdf is older than$stale (run make paper)"
    exit 0
  fi
  inspect "$root" "$BUILD"
  exit 0
fi

unset MAKEFLAGS MFLAGS MAKELEVEL
git clone -q "$root" "$tmp/r" && cd "$tmp/r" || { nok "git clone of $root"; exit 1; }
make -s clean > /dev/null 2>&1
start=$(date +%s)
make -j2 paper > "$tmp/paper.out" 2>&1
rc=$?
secs=$(( $(date +%s) - start ))
check '[ $rc -eq 0 ] && [ -s paper/reproduction.pdf ]' "make paper after make clean succeeds (${secs} s)"
[ $rc -eq 0 ] || tail -20 "$tmp/paper.out" | sed 's/^/#   /'
check '! grep -q "^lognumbers:" "$tmp/paper.out"' "every number of the accuracy section is there (make paper ran the tests it quotes)"
check '! grep -i "warning" "$tmp/paper.out" | grep -v "is too coarse for --accuracy"' \
  "no warnings (gnuplot, pdflatex's undefined numbers)"
inspect "$tmp/r" build
make -s clean > /dev/null 2>&1
check '[ ! -e paper/reproduction.pdf ] && [ ! -e paper/numbers.tex ] && [ -z "$(git status --porcelain --ignored paper figures | grep -v "^ M")" ]' \
  "make clean removes paper/reproduction.pdf and paper/numbers.tex (nothing generated left in paper/, figures/)"

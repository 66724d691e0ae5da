#!/usr/bin/env bash
# make paper from a clean tree: a fresh clone of this commit, `make clean`,
# `make -j2 paper` (the whole pipeline, the ledger's extra runs and two
# pdflatex passes: minutes, and it installs TeX as root), then the PDF's
# metadata and text, and that `make clean` removes what `make paper` made.
# Slow, so skipped unless ES_TEST_PAPER=1:
#   ES_TEST_PAPER=1 bash tests/e2e_paper.sh
set -u
cd "$(dirname "$0")/.."
root=$PWD
if [ -z "${ES_TEST_PAPER:-}" ]; then
  echo "ok - make paper after make clean # SKIP slow (minutes): set ES_TEST_PAPER=1"
  exit 0
fi
. tests/lib_e2e.sh
unset MAKEFLAGS MFLAGS MAKELEVEL

git clone -q "$root" "$tmp/r" && cd "$tmp/r" || { nok "git clone of $root"; exit 1; }
make -s clean > /dev/null 2>&1
start=$(date +%s)
make -j2 paper > "$tmp/paper.out" 2>&1
rc=$?
secs=$(( $(date +%s) - start ))
check '[ $rc -eq 0 ] && [ -s paper/reproduction.pdf ]' "make paper after make clean succeeds (${secs} s)"
[ $rc -eq 0 ] || tail -20 "$tmp/paper.out" | sed 's/^/#   /'
check 'grep -q "^lognumbers: no test logs" "$tmp/paper.out" && [ "$(grep -c "^lognumbers:" "$tmp/paper.out")" = 1 ]' \
  "without make check: one note that the test logs are missing"
check '! grep -i "warning" "$tmp/paper.out"' "no warnings (gnuplot, pdflatex's undefined numbers)"
if command -v pdfinfo > /dev/null; then
  check 'pdfinfo paper/reproduction.pdf | grep -q "^Title: *Elastic synchronisation"' "the PDF has a title in its metadata"
else
  ok "PDF metadata # SKIP no pdfinfo (poppler-utils)"
fi
if command -v pdftotext > /dev/null; then
  pdftotext paper/reproduction.pdf "$tmp/p.txt"
  check 'grep -q "τsync ∼ 1/∆Γ\|sync ∼ 1/∆Γ" "$tmp/p.txt" && ! grep -q "˜" "$tmp/p.txt" && ! grep -q "∆Γ_A" "$tmp/p.txt"' \
    "the ledger's τ_sync ~ 1/ΔΓ and ΔΓ_A are typeset (∼, subscripts), not a tilde accent or an underscore"
else
  ok "PDF text # SKIP no pdftotext (poppler-utils)"
fi
make -s clean > /dev/null 2>&1
check '[ ! -e paper/reproduction.pdf ] && [ ! -e paper/numbers.tex ] && [ -z "$(git status --porcelain --ignored paper figures | grep -v "^ M")" ]' \
  "make clean removes paper/reproduction.pdf and paper/numbers.tex (nothing generated left in paper/, figures/)"

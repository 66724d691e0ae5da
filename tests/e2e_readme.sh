#!/usr/bin/env bash
# Every ```sh block of README.md, run as written (in the checkout, in a
# shell of its own, stopping at the first failing command), and the page's
# own promises: one page, every module of src/ in its layout table, every
# figure the pipeline draws listed, every relative link resolving.
#
# A block may be preceded by one HTML comment of directives, which the
# README must explain in its visible text:
#   <!-- readme-test: env K=V ... -->  run the block with these variables in
#       its environment (@tmp@ is this test's scratch folder): make takes
#       PARAMS, DATA, FIGDIR, DESTDIR from there, so `make all` runs on the
#       reduced parameter set and `make install` into a staged tree
#   <!-- readme-test: omit LINE -->     the line LINE is not run, and says so
#       as a skip (`make check`: this test is part of that run)
#   <!-- readme-test: needs PROGRAM --> the block is skipped, as a skip,
#       where PROGRAM is not installed (mpicc for the sweep: only `make
#       sweep` as root installs Open MPI)
#   <!-- readme-test: run-by TEST -->   another test runs this block as
#       written (the pkg-config block: tests/e2e_install.sh, which checks
#       what it prints); here only that TEST exists and reads README.md
# several separated by " ; ". In a block whose lines start with "$ ", those
# are the commands and the other lines their expected output, compared
# exactly. `sudo` is run as the command itself, as root only (a real sudo
# resets the environment: DESTDIR would be dropped and the install real);
# not root, a block with sudo is skipped.
# Beyond its exit status, every file a block names after -o must exist and
# be newer than the block's start (a failure on the left of a pipe shows).
set -u
cd "$(dirname "$0")/.."
root=$PWD
. tests/lib_e2e.sh
unset MAKEFLAGS MFLAGS MAKELEVEL
readme=${README:-README.md}

lines=$(wc -l < "$readme")
check '[ "$lines" -le 200 ]' "README is one page: $lines lines (at most 200)"

# ---- the blocks ---------------------------------------------------------------
awk -v dir="$tmp" '
  /^<!-- readme-test: .* -->$/ { meta = $0; sub(/^<!-- readme-test: /, "", meta); sub(/ -->$/, "", meta); next }
  /^```sh$/ { nb++; inb = 1; f = dir "/block." nb; printf "" > f; printf "%s\n", meta > (f ".meta"); meta = ""; next }
  /^```/ && inb { inb = 0; close(f); close(f ".meta"); next }
  inb { print > f; next }
  /[^[:space:]]/ { meta = "" }
  END { print nb + 0 > (dir "/nblocks") }' "$readme"
nblocks=$(cat "$tmp/nblocks")
check '[ "$nblocks" -ge 1 ]' "README has $nblocks sh blocks"

sudo_shim=
[ "$(id -u)" != 0 ] || sudo_shim='sudo() { "$@"; }'

for ((b = 1; b <= nblocks; b++)); do
  f=$tmp/block.$b
  first=$(grep -m1 -v '^[[:space:]]*$' "$f" | sed 's/[[:space:]]*#.*//' | cut -c1-40)
  name="README block $b ('$first')"
  envs=() omits=() needs=() runby=() skip=
  IFS=';' read -ra dirs < "$f.meta"
  for d in "${dirs[@]}"; do
    d=${d# } d=${d% }
    case $d in
      env\ *) read -ra kv <<< "${d#env }"; for x in "${kv[@]}"; do envs+=("${x//@tmp@/$tmp}"); done ;;
      omit\ *) omits+=("${d#omit }") ;;
      needs\ *) needs+=("${d#needs }") ;;
      run-by\ *) runby+=("${d#run-by }") ;;
      "") ;;
      *) nok "$name: unknown directive '$d'"; skip=1 ;;
    esac
  done
  for t in "${runby[@]}"; do
    check '[ -f "$t" ] && grep -q "README.md" "$t"' "$name is run as written by $t"
    skip=1
  done
  for p in "${needs[@]}"; do
    command -v "$p" > /dev/null 2>&1 || { ok "# SKIP $name: $p is not installed"; skip=1; }
  done
  if grep -q '^\(\$ \)\?sudo ' "$f" && [ -z "$sudo_shim" ]; then
    ok "# SKIP $name: uses sudo, run here only as root"; skip=1
  fi
  [ -z "$skip" ] || continue

  # the script: prompt lines (console form) or the block itself, omissions out
  script=$tmp/run.$b.sh expect=$tmp/expect.$b
  : > "$expect"
  { echo "set -e"; echo "$sudo_shim"; } > "$script"
  if grep -q '^\$ ' "$f"; then
    sed -n 's/^\$ //p' "$f" >> "$script"
    grep -v '^\$ ' "$f" > "$expect"
  else
    cat "$f" >> "$script"
  fi
  for o in "${omits[@]}"; do
    if grep -q "^$o\([[:space:]]*#.*\)\?$" "$script"; then
      sed -i "\\|^$o\\([[:space:]]*#.*\\)\\?\$|d" "$script"
      ok "# SKIP $name: '$o' is not run here (this test is part of make check)"
    else
      nok "$name: omitted line '$o' is not in the block"
    fi
  done

  touch "$tmp/start.$b"
  sleep 0.01
  t0=${EPOCHREALTIME/./}
  env "${envs[@]}" bash "$script" > "$tmp/out.$b" 2> "$tmp/err.$b"
  rc=$?
  secs=$(( (${EPOCHREALTIME/./} - t0) / 100000 ))
  secs="$((secs / 10)).$((secs % 10)) s"
  if [ $rc -eq 0 ]; then ok "$name runs as written ($secs${envs:+; with ${envs[*]//$tmp/<tmp>}})"
  else nok "$name runs as written: exit $rc: $(tail -5 "$tmp/err.$b")"; fi
  # a staged install went where it was sent (a make that ignored DESTDIR
  # would have installed for real)
  for e in "${envs[@]}"; do
    case $e in DESTDIR=*) check '[ -d "${e#DESTDIR=}" ]' "$name installs under the staged DESTDIR" ;; esac
  done
  if [ -s "$expect" ]; then
    check 'cmp -s "$expect" "$tmp/out.$b"' "$name prints what the README shows"
  fi
  # every -o FILE it names was written by this run
  for o in $(grep -o -- '-o [^ ]*' "$f" | cut -c4- | grep -v '^-' | sort -u); do
    o=${o//\$tmp/$tmp}
    check '[ -f "$o" ] && [ "$o" -nt "$tmp/start.$b" ]' "$name writes $o"
  done
done

# ---- every module in the layout table --------------------------------------------
for h in src/core/*.h src/io/*.h src/report/*.h; do
  m=${h##*/} m=${m%.h}
  check 'grep -q "\`$m\`" "$readme"' "module $m is in the README's layout table"
done

# ---- every figure listed, every link resolving --------------------------------
# the figure names the makefiles draw: $(FIGDIR)/NAME.png
figs=$(grep -ho '$(FIGDIR)/[A-Za-z0-9_%-]*\.png' Makefile figures/*.mk paper/*.mk src/*.mk tests/bench/*.mk \
         2> /dev/null | sed 's|.*/||; s|\.png$||' | sort -u)
# a pattern (fig%) stands for the figures named in FIGS
for g in $figs; do
  case $g in
    *%*) ;;
    *) check 'grep -q "\`$g\`" "$readme" && grep -q "\`$g\`\|$g\.png\|$g\.{pdf,png}" doc/figures.md' \
         "figure $g is listed in README and doc/figures.md" ;;
  esac
done
for g in fig1 fig2 fig3 fig4 fig5 fig6; do
  check 'grep -q "\`$g\`" "$readme"' "figure $g is listed in README"
done
for l in $(grep -o ']([A-Za-z0-9_./-]*)' "$readme" | sed 's/^](//; s/)$//' | grep -v '^[a-z]*://' | sort -u); do
  case $l in figures/*.png) continue ;; esac   # drawn by make all
  check '[ -e "$l" ]' "README link $l resolves"
done
for d in doc/*.md; do
  for l in $(grep -o ']([A-Za-z0-9_./-]*)' "$d" | sed 's/^](//; s/)$//' | grep -v '^[a-z]*://' | sort -u); do
    check '[ -e "doc/$l" ]' "$d: link $l resolves"
  done
done

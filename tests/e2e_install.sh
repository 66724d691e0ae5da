#!/usr/bin/env bash
# make install into a staged tree: every program as elastosync-NAME and no
# file with a bare stage name, the man pages and --help under the installed
# names, the pkg-config file builds examples/dgamma.c, which prints bin/gamma's
# ΔΓ for scene A; the core library links with GSL, -lm and OpenMP alone (no
# HDF5, no cairo); make uninstall leaves no file, with blanks in DESTDIR
# nothing beside it, and with a two-word DESTDIR deletes nothing outside it;
# a relative PREFIX is refused (doc/install.md).
# Two installs in all, both README blocks run as written (tests/e2e_readme.sh
# leaves them to this test): the pkg-config block's tree, made by
# `d=$(mktemp -d) && make install DESTDIR=$d`, is the one every check reads;
# the install block (make programs, make install, make uninstall) runs with a
# DESTDIR with blanks in it.
# Assumes the programs are built (make check builds them first).
set -u
cd "$(dirname "$0")/.."
. tests/lib_e2e.sh
BUILD=${BUILD:-build}
prefix=/usr/local
stage=$tmp/stage
# A make of its own: nothing from an outer make (jobserver, command-line
# variables) and the BUILD of this test run, so nothing is rebuilt elsewhere.
es_make() { env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s --no-print-directory BUILD="$BUILD" "$@"; }
# The sanitizer build (make check-asan) installs an instrumented library.
san=""
nm "$BUILD/libelastosync-core.a" 2>/dev/null | grep -q ' U __asan_' && san="-fsanitize=address,undefined"
stages=$(ls src/bin/*.c | sed 's|src/bin/\(.*\)\.c|\1|' | grep -v '^sweep$')
[ -x bin/sweep ] && stages="$stages sweep" # installed once make sweep built it
all_stages=$(ls src/bin/*.c | sed 's|src/bin/\(.*\)\.c|\1|')

# readme_block PATTERN: the first ```sh block of README.md with a line matching PATTERN
readme_block() {
  awk -v pat="$1" '/^```sh$/ { inb = 1; b = ""; hit = 0; next }
       inb && /^```$/ { inb = 0; if (hit) { printf "%s", b; exit } next }
       inb { b = b $0 "\n"; if ($0 ~ pat) hit = 1 }' README.md
}
# The README's pkg-config block, pasted: a staged install in $(mktemp -d),
# pkg-config through PKG_CONFIG_SYSROOT_DIR, the example built and run
# against it. mktemp makes its directory in this test's $tmp (TMPDIR); make
# is the isolated es_make. Its tree is the one the checks below read.
want=$(bin/gamma --scene A -q | grep '^dGamma = ')
block=$(readme_block PKG_CONFIG_SYSROOT_DIR)
stage=
if [ -z "$block" ]; then nok "README.md has no sh block with PKG_CONFIG_SYSROOT_DIR"
else
  mkdir -p "$tmp/readme"
  got=$(export TMPDIR="$tmp/readme" BUILD; export -f es_make; make() { es_make "$@"; }; export -f make
        bash -e -c "$block" 2> "$tmp/readme.err" | tail -1)
  stage=$(ls -d "$tmp/readme"/tmp.* 2>/dev/null | head -1)
  if [ -n "$want" ] && [ "$got" = "$want" ]; then ok "README's install block, as written, builds and runs the example: $got"
  else nok "README's block printed '$got' (want '$want'): $(tail -3 "$tmp/readme.err")"; fi
fi
[ -n "$stage" ] || stage=$tmp/none
root=$stage$prefix

missing=""
for s in $stages; do [ -x "$root/bin/elastosync-$s" ] || missing="$missing bin/elastosync-$s"; done
[ -f "$root/lib/libelastosync-core.a" ] || missing="$missing lib/libelastosync-core.a"
for h in src/core/*.h; do [ -f "$root/include/elastosync/${h##*/}" ] || missing="$missing ${h##*/}"; done
[ -f "$root/lib/pkgconfig/elastosync.pc" ] || missing="$missing elastosync.pc"
if [ -z "$missing" ]; then ok "programs as elastosync-NAME ($(echo $stages | wc -w)$([ -x bin/sweep ] && echo ", sweep among them")), core library, core headers and elastosync.pc installed"
else nok "not installed:$missing"; fi
if [ -z "$(ls "$root/lib" | grep -E 'libelastosync-(io|report)')" ]; then ok "only the core library is installed"
else nok "io/report libraries installed"; fi
# names bare_names FILE...: the files whose name is a stage's (or its page)
bare_names() {
  local f b s
  for f in "$@"; do
    b=${f##*/}
    for s in $all_stages; do [ "$b" = "$s" ] || [ "$b" = "$s.1" ] && echo "$f"; done
  done
}
# (the tree less the example the block built into it)
mapfile -t files < <(find "$stage" ! -type d ! -name dgamma)
bare=$(bare_names "${files[@]}")
if [ ${#files[@]} -gt 0 ] && [ -z "$bare" ]; then ok "make install DESTDIR=\$(mktemp -d): none of the ${#files[@]} installed files has a bare stage name"
else nok "installed under a bare stage name: $(echo $bare)"; fi

bad="" mentions=""
for s in $stages; do
  page=$root/share/man/man1/elastosync-$s.1
  # the page renders (groff: what man -l runs, without its start-up time),
  # names the program as installed in NAME and its usage (or SYNOPSIS, from
  # "Usage:"), and says nothing of bin/
  text=$(groff -man -Tascii -P-cbou "$page" 2>/dev/null)
  if [ ! -s "$page" ] || ! grep -A1 '^NAME' <<< "$text" | grep -qE "^ +elastosync-$s +- " ||
     ! { grep -qE "usage: +elastosync-$s( |$)" <<< "$text" ||
         grep -A1 '^SYNOPSIS' <<< "$text" | grep -qE "^ +elastosync-$s( |$)"; }; then
    bad="$bad $s"
  fi
  grep -q 'bin/' <<< "$text" && mentions="$mentions $s"
done
if [ -z "$bad" ]; then ok "a readable man page elastosync-NAME.1 for each of the $(echo $stages | wc -w) programs, NAME and usage as installed"
else nok "man pages missing, unreadable or not under the installed name:$bad"; fi
if [ -z "$mentions" ]; then ok "no man page mentions bin/"; else nok "man pages mention bin/:$mentions"; fi

# The installed programs name themselves as invoked: --help's usage and
# examples say elastosync-NAME and nothing of bin/; an error is
# "elastosync-NAME: error: ..."; a message that sends the user to another
# stage names it as installed (elastosync-prc), not as bin/prc.
badhelp=""
for s in $stages; do
  h=$("$root/bin/elastosync-$s" --help 2>&1)
  { grep -qE "^Usage: elastosync-$s( |$)" <<< "$h" && ! grep -q 'bin/' <<< "$h" &&
    ! grep -qE "^(Usage: |  or: |  )$s " <<< "$h"; } || badhelp="$badhelp $s"
done
if [ -z "$badhelp" ]; then ok "every installed program's --help names it elastosync-NAME (usage, examples) and says nothing of bin/"
else nok "--help of the installed program not under its installed name, or mentions bin/:$badhelp"; fi
"$root/bin/elastosync-gamma" --bogus > /dev/null 2> "$tmp/ig.err"; rc=$?
bin/limitcycle -q -n 64 -o "$tmp/lc.h5" > /dev/null 2>&1
"$root/bin/elastosync-gamma" -q -i "$tmp/lc.h5" > /dev/null 2> "$tmp/ig2.err"; rc2=$?
if [ $rc -eq 2 ] && grep -q "^elastosync-gamma: error: .*--bogus" "$tmp/ig.err" && [ $rc2 -eq 2 ] &&
   grep -q "^elastosync-gamma: error: .*needs the output of elastosync-prc$" "$tmp/ig2.err" &&
   bin/gamma -q -i "$tmp/lc.h5" 2>&1 | grep -q "^gamma: error: .*needs the output of bin/prc$"; then
  ok "installed, errors say elastosync-gamma and send the user to elastosync-prc (in the checkout: gamma, bin/prc)"
else nok "installed program's errors: $(cat "$tmp/ig.err" "$tmp/ig2.err")"; fi

# the example through the installed pkg-config file (the sysroot maps the
# .pc's /usr/local onto the staged tree)
pc() { PKG_CONFIG_PATH=$root/lib/pkgconfig PKG_CONFIG_SYSROOT_DIR=$stage pkg-config "$@"; }
flags=$(pc --cflags --libs elastosync)
if [[ " $flags " == *" -lelastosync-core "*" -lgsl "* ]]; then ok "pkg-config --cflags --libs elastosync: $flags"
else nok "pkg-config line lacks -lelastosync-core or -lgsl: '$flags'"; fi
if cc -std=c11 -Wall -Wextra -Werror examples/dgamma.c $flags $san -o "$tmp/dgamma" 2> "$tmp/cc.log"; then
  ok "examples/dgamma.c builds with pkg-config, C11, no warnings"
else nok "examples/dgamma.c does not build: $(head -5 "$tmp/cc.log")"; fi
got=$("$tmp/dgamma" 2>&1)
if [ -n "$want" ] && [ "$got" = "$want" ]; then ok "example prints bin/gamma --scene A's value bit for bit: $got"
else nok "example '$got', bin/gamma '$want'"; fi

# core-only link: undefined HDF5/cairo symbols would fail here, and the
# program must not load their libraries
if cc -std=c11 examples/dgamma.c -Isrc/core "$BUILD/libelastosync-core.a" $(pkg-config --libs gsl) \
     -lm -fopenmp $san -o "$tmp/dgamma-core" 2> "$tmp/cc2.log"; then
  ok "example links with libelastosync-core.a, GSL, -lm, -fopenmp only"
else nok "core-only link fails: $(head -5 "$tmp/cc2.log")"; fi
needed=$(readelf -d "$tmp/dgamma-core" "$tmp/dgamma" 2>/dev/null | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p' | sort -u)
if [ -n "$needed" ] && ! grep -qiE 'hdf5|cairo' <<< "$needed"; then
  ok "no HDF5 or cairo among the needed libraries ($(echo $needed))"
else nok "needed libraries: $(echo $needed)"; fi
got=$("$tmp/dgamma-core" 2>&1)
if [ "$got" = "$want" ]; then ok "core-only build prints the same dGamma"; else nok "core-only '$got' vs '$want'"; fi

if es_make uninstall DESTDIR="$stage" PREFIX=$prefix > "$tmp/uninstall.log" 2>&1; then ok "make uninstall"
else nok "make uninstall: $(tail -5 "$tmp/uninstall.log")"; fi
left=$(find "$stage" ! -type d ! -name dgamma)
if [ -z "$left" ]; then ok "uninstall leaves no file"; else nok "left after uninstall: $(echo $left)"; fi

# The README's install block as written (make programs; sudo make install;
# sudo make uninstall), sudo as the command itself, with DESTDIR in the
# environment: a DESTDIR with blanks, so every path must be quoted, nothing
# made beside it (no with/ and spaces/ in the checkout), the same files as
# above after its install and none after its uninstall (F2)
blank="$tmp/st with spaces"
block=$(readme_block '^sudo make install')
before=$(ls -A)
if [ -z "$block" ]; then nok "README.md has no sh block with 'sudo make install'"
else
  (export DESTDIR="$blank" BUILD blank tmp; export -f es_make; make() { es_make "$@"; }; export -f make
   sudo() { "$@" || return; [ "$2" != install ] || find "$blank" ! -type d > "$tmp/blank.files"; }; export -f sudo
   bash -e -c "$block") > "$tmp/blank.log" 2>&1
  rc=$?
  n_blank=$(wc -l < "$tmp/blank.files" 2>/dev/null || echo 0)
  left=$(find "$blank" ! -type d 2>/dev/null)
  if [ $rc -eq 0 ] && [ "$(ls -A)" = "$before" ] && [ ! -e "$tmp/st" ] && [ "$n_blank" -eq ${#files[@]} ] && [ -z "$left" ]; then
    ok "README's install block, as written, with DESTDIR='\$tmp/st with spaces': its $n_blank files there, nothing beside it, none left after its uninstall"
  else nok "README's install block with blanks in DESTDIR: exit $rc, $n_blank files, left: $(echo $left), new in the checkout: $(comm -13 <(echo "$before") <(ls -A)); $(tail -3 "$tmp/blank.log")"; fi
fi

# DESTDIR of two words: the second word is not a tree of its own (F2)
mkdir -p "$tmp/victim/p/bin" "$tmp/victim/p/share/man/man1"
: > "$tmp/victim/p/bin/elastosync-gamma"; : > "$tmp/victim/p/bin/gamma"; : > "$tmp/victim/p/share/man/man1/elastosync-gamma.1"
es_make uninstall DESTDIR="$tmp/nothere $tmp/victim" PREFIX=/p > "$tmp/un2.log" 2>&1
if [ -e "$tmp/victim/p/bin/elastosync-gamma" ] && [ -e "$tmp/victim/p/bin/gamma" ] &&
   [ -e "$tmp/victim/p/share/man/man1/elastosync-gamma.1" ]; then
  ok "make uninstall DESTDIR='\$tmp/nothere \$tmp/victim' PREFIX=/p deletes nothing under \$tmp/victim"
else nok "uninstall with a two-word DESTDIR deleted files under the second word"; fi

# a relative PREFIX (or a blank in it) is refused before anything is built or copied (F7)
for bad_prefix in relpfx "/opt/my app"; do
  es_make install PREFIX="$bad_prefix" DESTDIR="$tmp/rel" > "$tmp/rel.log" 2>&1
  rc=$?
  if [ $rc -ne 0 ] && grep -q "PREFIX=" "$tmp/rel.log" && grep -qE "absolute path|blank" "$tmp/rel.log" &&
     [ ! -e relpfx ] && [ ! -e "$tmp/rel" ]; then
    ok "make install PREFIX='$bad_prefix' refused (exit $rc): $(grep -o 'PREFIX=.*' "$tmp/rel.log" | head -1)"
  else nok "make install PREFIX='$bad_prefix': exit $rc, $(tail -2 "$tmp/rel.log")"; rm -rf relpfx; fi
done

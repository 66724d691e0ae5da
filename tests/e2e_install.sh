#!/usr/bin/env bash
# make install into a staged tree (DESTDIR): the files are there, the
# pkg-config file builds examples/dgamma.c, which prints bin/gamma's ΔΓ for
# scene A; the core library links with GSL, -lm and OpenMP alone (no HDF5,
# no cairo); make uninstall leaves no file. Assumes the programs are built
# (make check builds them first).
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
stages=$(ls src/bin/*.c | sed 's|src/bin/\(.*\)\.c|\1|' | grep -v '^sweep$')  # bin/sweep: make sweep (MPI)

if es_make -j2 install DESTDIR="$stage" PREFIX=$prefix > "$tmp/install.log" 2>&1; then ok "make install DESTDIR PREFIX=$prefix"
else nok "make install: $(tail -5 "$tmp/install.log")"; fi
root=$stage$prefix

missing=""
for s in $stages; do [ -x "$root/bin/$s" ] || missing="$missing bin/$s"; done
[ -f "$root/lib/libelastosync-core.a" ] || missing="$missing lib/libelastosync-core.a"
for h in src/core/*.h; do [ -f "$root/include/elastosync/${h##*/}" ] || missing="$missing ${h##*/}"; done
[ -f "$root/lib/pkgconfig/elastosync.pc" ] || missing="$missing elastosync.pc"
if [ -z "$missing" ]; then ok "programs, core library, core headers and elastosync.pc installed"
else nok "not installed:$missing"; fi
if [ -z "$(ls "$root/lib" | grep -E 'libelastosync-(io|report)')" ]; then ok "only the core library is installed"
else nok "io/report libraries installed"; fi

bad=""
for s in $stages; do
  page=$root/share/man/man1/$s.1
  # the page renders (groff: what man -l runs, without its start-up time)
  # and names the stage in its NAME section
  if [ ! -s "$page" ] || ! groff -man -Tascii -P-cbou "$page" 2>/dev/null | grep -A1 '^NAME' \
       | grep -qE "^ +$s +- "; then
    bad="$bad $s"
  fi
done
if [ -z "$bad" ]; then ok "a readable man page for each of the $(echo $stages | wc -w) stages"
else nok "man pages missing or unreadable:$bad"; fi

# the example through the installed pkg-config file (the sysroot maps the
# .pc's /usr/local onto the staged tree)
pc() { PKG_CONFIG_PATH=$root/lib/pkgconfig PKG_CONFIG_SYSROOT_DIR=$stage pkg-config "$@"; }
flags=$(pc --cflags --libs elastosync)
if [[ " $flags " == *" -lelastosync-core "*" -lgsl "* ]]; then ok "pkg-config --cflags --libs elastosync: $flags"
else nok "pkg-config line lacks -lelastosync-core or -lgsl: '$flags'"; fi
want=$(bin/gamma --scene A -q | grep '^dGamma = ')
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
left=$(find "$stage" ! -type d)
if [ -z "$left" ]; then ok "uninstall leaves no file"; else nok "left after uninstall: $(echo $left)"; fi

#!/usr/bin/env bash
# Determinism of every stage's HDF5 output:
#   1. a rerun gives a byte-identical file (cmp);
#   2. OMP_NUM_THREADS=1 and 2 give byte-identical files (statemap is the
#      parallel stage; the others are checked too);
#   3. a build with -O0 (build/O0, made here) agrees with bin/ (-O2) to a
#      relative difference of 1e-12 in every dataset and attribute (h5diff
#      -p). Why that bound: the code is compiled without FMA contraction or
#      fast-math, so the two builds evaluate the same IEEE operations in the
#      same order; what may differ is constant folding against run-time libm
#      (<= 1 ulp), and the adaptive integrators (rtol 1e-12) define results
#      only to their tolerance, so a 1-ulp change that moves a step sequence
#      may show up at that level. Measured: the files are byte-identical; the
#      test also reports that.
# Stage inputs are given by relative paths, since the recorded parameters
# include the -i path.
set -u
cd "$(dirname "$0")/.."
root=$PWD
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ok() { echo "ok - $*"; }
nok() { echo "not ok - $*"; }
check() { local what=$1; shift; if "$@"; then ok "$what"; else nok "$what"; fi; }
stages=(limitcycle prc greens compliance gamma dns statemap decay)
for s in "${stages[@]}"; do [ -x "bin/$s" ] || { nok "bin/$s is not built"; exit 1; }; done

# run_all BINDIR OUTDIR: every stage once, small but not trivial settings
run_all() {
  local b=$1 d=$2
  mkdir -p "$d"
  (
    cd "$d" || exit 1
    B=$b
    [ "${B#/}" = "$B" ] && B=$root/$b
    "$B/limitcycle" -q -n 64 -o limitcycle.h5 &&
      "$B/prc" -q -i limitcycle.h5 -o prc.h5 &&
      "$B/greens" -q -o greens.h5 &&
      "$B/compliance" -q --d 200 -o compliance.h5 &&
      "$B/gamma" -q -i prc.h5 --scene C -o gamma.h5 &&
      "$B/dns" -q -i prc.h5 --scene B --tmax 1000 -o dns.h5 &&
      "$B/statemap" -q -i prc.h5 --n-theta1 16 --n-theta2 31 -o statemap.h5 &&
      "$B/decay" -q -i prc.h5 --n-d 5 -o decay.h5
  ) > "$d.log" 2>&1
}

same() { cmp -s "$1/$3.h5" "$2/$3.h5"; }

# ---- 1. rerun, 2. threads ----------------------------------------------------------
OMP_NUM_THREADS=2 run_all bin "$tmp/a" || { nok "stages failed: $(tail -3 "$tmp/a.log")"; exit 1; }
OMP_NUM_THREADS=2 run_all bin "$tmp/b" || nok "stages failed on the rerun"
OMP_NUM_THREADS=1 run_all bin "$tmp/t1" || nok "stages failed with one thread"
for s in "${stages[@]}"; do
  check "$s: a rerun is byte-identical" same "$tmp/a" "$tmp/b" "$s"
  check "$s: OMP_NUM_THREADS=1 and 2 are byte-identical" same "$tmp/t1" "$tmp/a" "$s"
done
# a bigger map, where each thread gets many rows
for t in 1 2; do
  (cd "$tmp/a" && OMP_NUM_THREADS=$t "$root/bin/statemap" -q -i prc.h5 --n-theta1 46 --n-theta2 91 -o "map$t.h5" > /dev/null)
done
check "statemap 46 x 91: OMP_NUM_THREADS=1 and 2 are byte-identical" cmp -s "$tmp/a/map1.h5" "$tmp/a/map2.h5"

# ---- 3. -O0 against -O2 --------------------------------------------------------------
# A separate build directory and program directory; the parent make's flags
# (jobserver, variables) must not leak into it.
o0=build/O0
unset MAKEFLAGS MFLAGS MAKELEVEL
if make -s -j2 BUILD=$o0 BINDIR=$o0/programs OPT=-O0 $(printf "$o0/programs/%s " "${stages[@]}") \
    > "$tmp/o0-build.log" 2>&1; then
  ok "-O0 build in $o0"
else
  nok "-O0 build failed: $(grep -m3 error "$tmp/o0-build.log")"
  exit 1
fi
run_all "$o0/programs" "$tmp/o0" || nok "-O0 stages failed: $(tail -3 "$tmp/o0.log")"
identical=0
for s in "${stages[@]}"; do
  h5diff -p 1e-12 "$tmp/a/$s.h5" "$tmp/o0/$s.h5" > "$tmp/diff_$s" 2>&1
  rc=$?
  check "$s: -O0 and -O2 agree to a relative 1e-12 (h5diff exit $rc)" [ "$rc" -eq 0 ]
  [ "$rc" -ne 0 ] && head -5 "$tmp/diff_$s" | sed 's/^/#   /'
  same "$tmp/a" "$tmp/o0" "$s" && identical=$((identical + 1))
done
echo "# -O0 vs -O2: $identical of ${#stages[@]} stage outputs byte-identical"

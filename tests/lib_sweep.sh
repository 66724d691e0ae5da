# Sourced by tests/e2e_sweep.sh and tests/e2e_slurm.sh, the tests of the MPI
# program bin/sweep (not run by itself): BUILD and BIN, the skip under the
# sanitizer build, the "ok - ..." / "not ok - ..." lines and make_sweep.
BUILD=${BUILD:-build}
BIN=${BINDIR:-bin}
# The sanitizer build (make check-asan) has no MPI program: mpicc links the
# plain runtime, and MPI's own allocations are not ours to audit.
if nm "$BUILD/libelastosync-core.a" 2>/dev/null | grep -q ' U __asan_'; then
  echo "ok - # SKIP sweep under the sanitizer build (make check-asan): not built with MPI there"
  exit 0
fi
ok() { echo "ok - $*"; }
nok() { echo "not ok - $*"; }
# make_sweep: builds $BIN/sweep (make sweep, with mpicc), or stops with one
# "not ok".
make_sweep() {
  MAKEFLAGS= make -s --no-print-directory BUILD="$BUILD" BINDIR="$BIN" sweep > /dev/null 2>&1 ||
    { nok "make sweep failed"; exit 1; }
}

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
# One node: Open MPI's shared-memory transport (ob1 over vader). Left to
# itself it first probes UCX and OFI network hardware, 0.2-0.3 s at every
# start of every rank, and the tests start bin/sweep ~20 times. (The
# transport moves the tiles only: the bytes of the result are the same.)
export OMPI_MCA_pml=${OMPI_MCA_pml:-ob1} OMPI_MCA_btl=${OMPI_MCA_btl:-self,vader}
export OMPI_MCA_osc=${OMPI_MCA_osc:-^ucx} OMPI_MCA_mtl=${OMPI_MCA_mtl:-^ofi}
ok() { echo "ok - $*"; }
nok() { echo "not ok - $*"; }
# make_sweep: builds $BIN/sweep (make sweep, with mpicc), or stops with one
# "not ok".
make_sweep() {
  MAKEFLAGS= make -s --no-print-directory BUILD="$BUILD" BINDIR="$BIN" sweep > /dev/null 2>&1 ||
    { nok "make sweep failed"; exit 1; }
}

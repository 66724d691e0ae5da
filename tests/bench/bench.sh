#!/usr/bin/env bash
# make bench: times every stage program at the paper's settings (minimum of
# several runs, whole process including I/O), then runs $BUILD/bench/bench
# for the state maps, the per-cell and DNS rates and the NumPy/SciPy peer,
# which writes $DATA/bench.h5 and $DATA/bench.md. A benchmark, not a test.
# Environment: BUILD, BIN, DATA, PARAMS (set by tests/bench/bench.mk).
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build} BIN=${BIN:-bin} DATA=${DATA:-data} PARAMS=${PARAMS:-data/params}
S=$(mktemp -d)
trap 'rm -rf "$S"' EXIT
PAPER=(--params "$PARAMS/paper.conf")

# `key = value` of a parameter file, and a whole file as --key=value options
conf() { sed -n -e 's/[[:space:]]*#.*//' -e "s/^[[:space:]]*$2[[:space:]]*=[[:space:]]*//p" \
  "$PARAMS/$1.conf"; }
conf_args() { sed -e 's/[[:space:]]*#.*//' -e '/^[[:space:]]*$/d' \
  -e 's/^[[:space:]]*\([^=[:space:]]*\)[[:space:]]*=[[:space:]]*\(.*\)$/--\1=\2/' "$PARAMS/$1.conf"; }

# ---- the peers' Debian packages (Debian's own python3: pyenv shims lack them)
PY=/usr/bin/python3
[ -x "$PY" ] || PY=$(command -v python3 || echo python3)
# both peers on one core: no BLAS/OpenMP threads behind numpy's back; -B: no
# __pycache__ left in the tree for their shared module tests/bench/peer_common.py
ONE="env OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 MKL_NUM_THREADS=1"
PEER="$ONE $PY -B tests/bench/statemap_peer.py"
PEER_CHEB="$ONE $PY -B tests/bench/statemap_peer_cheb.py"
if ! "$PY" -c 'import numpy, scipy, h5py' 2>/dev/null; then
  src/deps.sh --for "make bench" python3-numpy python3-scipy python3-h5py || PEER=""
  if [ -n "$PEER" ] && ! "$PY" -c 'import numpy, scipy, h5py' 2>/dev/null; then
    echo "[bench] $PY still cannot import numpy, scipy, h5py (peers skipped)" >&2
    PEER=""
  fi
  [ -n "$PEER" ] || PEER_CHEB=""
fi

# ---- stage programs: minimum wall time over $2 runs -------------------------
: > "$S/stages.txt"
stage() {
  local name=$1 reps=$2 best="" t0 t1 dt steps=""
  shift 2
  for ((r = 0; r < reps; r++)); do
    t0=$(date +%s%N)
    "$@" > /dev/null 2> "$S/err.txt" || { echo "bench: $name failed: $*" >&2; cat "$S/err.txt" >&2; exit 1; }
    t1=$(date +%s%N)
    dt=$((t1 - t0))
    if [ -z "$best" ] || [ "$dt" -lt "$best" ]; then best=$dt; fi
  done
  case $name in dns_*) steps=$("$BIN/h5cols" --attr steps "$S/$name.h5") ;; esac
  echo "$name $(awk -v n="$best" 'BEGIN { printf "%.6f", n / 1e9 }') $steps" >> "$S/stages.txt"
  echo "[bench] $name $(awk -v n="$best" 'BEGIN { printf "%.3f s", n / 1e9 }')" >&2
}

CYCLE=($(conf_args cycle))
stage limitcycle 5 "$BIN/limitcycle" "${PAPER[@]}" "${CYCLE[@]}" -o "$S/limitcycle.h5"
stage prc 5 "$BIN/prc" "${PAPER[@]}" "${CYCLE[@]}" -i "$S/limitcycle.h5" -o "$S/prc.h5"
stage greens 3 "$BIN/greens" "${PAPER[@]}" -o "$S/greens.h5"
stage compliance 5 "$BIN/compliance" "${PAPER[@]}" --scene B -o "$S/compliance.h5"
for sc in A B C; do
  stage "gamma_$sc" 5 "$BIN/gamma" "${PAPER[@]}" -i "$S/prc.h5" --scene "$sc" -o "$S/gamma_$sc.h5"
done
for sc in A B C; do
  d0=$(conf "fig2-$sc" dphi0 | awk '{ print $1 }')
  stage "dns_$sc" 1 "$BIN/dns" "${PAPER[@]}" -i "$S/prc.h5" --scene "$sc" \
    --dt "$(conf "fig2-$sc" dt)" --tmax "$(conf "fig2-$sc" tmax)" --dphi0 "$d0" -o "$S/dns_$sc.h5"
done
# the dynamic geometry against the frozen one, whole program at the paper's
# settings (scene B, default tmax): the interpolants' share of a run
stage dns_B_frozen 3 "$BIN/dns" "${PAPER[@]}" -i "$S/prc.h5" --scene B --geometry frozen -o "$S/dns_B_frozen.h5"
stage dns_B_cheb 3 "$BIN/dns" "${PAPER[@]}" -i "$S/prc.h5" --scene B --compliance chebyshev -o "$S/dns_B_cheb.h5"
stage dns_B_exact 3 "$BIN/dns" "${PAPER[@]}" -i "$S/prc.h5" --scene B -o "$S/dns_B_exact.h5"
for dl in $(conf fig3 d-over-l); do
  stage "statemap_$dl" 3 "$BIN/statemap" "${PAPER[@]}" -i "$S/prc.h5" --d-over-l "$dl" \
    --n-theta1 "$(conf fig3 n-theta1)" --n-theta2 "$(conf fig3 n-theta2)" -o "$S/statemap_$dl.h5"
done
stage decay 3 "$BIN/decay" "${PAPER[@]}" -i "$S/prc.h5" $(conf_args fig4) -o "$S/decay.h5"

# ---- in-process measurements and the peer, side by side ----------------------
mkdir -p "$DATA"
"$BUILD/bench/bench" --params "$PARAMS/paper.conf" --prc "$S/prc.h5" --stages "$S/stages.txt" \
  --scratch "$S" --out "$DATA" ${PEER:+--peer "$PEER"} ${PEER_CHEB:+--peer-cheb "$PEER_CHEB"}
awk '$1 == "dns_B_frozen" { f = $2 } $1 == "dns_B_cheb" { c = $2 } $1 == "dns_B_exact" { e = $2 }
     END { printf "\nbin/dns, scene B at the paper'"'"'s settings (whole program, best of 3): the dynamic geometry runs at %.3f of the frozen one'"'"'s rate with `--compliance chebyshev` (goal >= 0.6), %.3f with the kernels.\n", f / c, f / e }' \
  "$S/stages.txt" >> "$DATA/bench.md"

# ---- the cost of the 1° simulation-verified map at x1 (bin/sweep --dry-run: its
# cost model and a timed sample of 64 points, CPU time) and the lock
# criterion's false-lock rate (lockcheck: runs started next to the phase
# model's unstable roots of the 10° map)
if [ -x "$BIN/sweep" ]; then
  OMP_NUM_THREADS=1 OMPI_MCA_pml=ob1 OMPI_MCA_btl=self,vader "$BIN/sweep" "${PAPER[@]}" --method dns \
    --d-over-l 2.5 --axis theta1=0:90deg:91 --axis theta2=0:180deg:181 --tmax 1e8 --stop state \
    --integration projective --compliance chebyshev --dry-run > "$S/sweep_cost.txt"
  { echo; echo "1° map at d/l = 2.5, x1 coupling, four runs a cell, cap t = 1e8 (\`bin/sweep --dry-run\`, one core, CPU time):"
    echo; sed 's/^/    /' "$S/sweep_cost.txt"; } >> "$DATA/bench.md"
else
  echo "[bench] bin/sweep not built (make sweep): its cost is not measured" >&2
fi
OMP_NUM_THREADS=2 "$BUILD/bench/lockcheck" "${PAPER[@]}" --d-over-l 2.5 --n-theta1 10 --n-theta2 19 \
  --tmax 1e8 > "$S/lockcheck.txt"
{ echo; echo "Lock criterion, runs started 1e-2, 1e-4, 1e-6 rad either side of the phase model's unstable roots (10° map, d/l = 2.5, x1, projective, cap 1e8):"
  echo; sed 's/^/    /' "$S/lockcheck.txt"; } >> "$DATA/bench.md"
cat "$DATA/bench.md"

#!/usr/bin/env bash
# make bench, the layer's part (doc/layer.md §8, doc/substrate.md): what a
# layer costs against the half-space, as callgrind instruction counts (the
# machine is shared by several engineers: counts, not wall times) and, where
# farm-bench is installed, its paired wall-time ratio (A/B run in turn, the
# median of the pair-by-pair ratios):
#   - one kernel evaluation a·K·b: the half-space closed form, the layer's
#     table (h = 20 µm, no-slip) and its exact quadrature (rtol 1e-12), each
#     the difference of two runs of tests/bench/bench_layer (N and 2N) over N;
#   - building the table (to 150 µm);
#   - the 1° state map (91 x 181, d/l = 2.5, the paper's parameters, one
#     thread) on a 20 µm layer against the half-space map, in the same run.
# Writes $DATA/bench_layer.md. Environment: BUILD, BIN, DATA, PARAMS.
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD=${BUILD:-build} BIN=${BIN:-bin} DATA=${DATA:-data} PARAMS=${PARAMS:-data/params}
S=$(mktemp -d)
trap 'rm -rf "$S"' EXIT
DRV=$BUILD/bench/bench_layer
command -v valgrind > /dev/null || { echo "[bench] valgrind is not installed: the layer's counts are skipped" >&2; exit 0; }

# instructions of one run (callgrind's total)
count() {
  OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$S/cg.out" "$@" > /dev/null 2> "$S/cg.err" ||
    { echo "bench_layer: failed: $*" >&2; cat "$S/cg.err" >&2; exit 1; }
  sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$S/cg.err" | tail -1
}
per_call() { # MODE N
  local a b
  a=$(count "$DRV" "$1" "$2")
  b=$(count "$DRV" "$1" $(($2 * 2)))
  awk -v a="$a" -v b="$b" -v n="$2" 'BEGIN { printf "%.0f", (b - a) / n }'
}
echo "[bench] layer kernel counts (callgrind)" >&2
half=$(per_call half 20000)
table=$(per_call table 20000)
exact=$(per_call exact 20)
base=$(count "$DRV" half 0)
build=$(( $(count "$DRV" build) - base ))

echo "[bench] the 1-degree maps, half-space and 20 um layer (callgrind, one thread)" >&2
conf() { sed -n -e 's/[[:space:]]*#.*//' -e "s/^[[:space:]]*$2[[:space:]]*=[[:space:]]*//p" "$PARAMS/$1.conf"; }
conf_args() { sed -e 's/[[:space:]]*#.*//' -e '/^[[:space:]]*$/d' \
  -e 's/^[[:space:]]*\([^=[:space:]]*\)[[:space:]]*=[[:space:]]*\(.*\)$/--\1=\2/' "$PARAMS/$1.conf"; }
PAPER=(--params "$PARAMS/paper.conf")
CYCLE=($(conf_args cycle))
"$BIN/limitcycle" -q "${PAPER[@]}" "${CYCLE[@]}" -o "$S/lc.h5" > /dev/null
"$BIN/prc" -q "${PAPER[@]}" "${CYCLE[@]}" -i "$S/lc.h5" -o "$S/prc.h5" > /dev/null
MAP=("$BIN/statemap" -q "${PAPER[@]}" "${CYCLE[@]}" -i "$S/prc.h5" --d-over-l 2.5
     --n-theta1 "$(conf fig3 n-theta1)" --n-theta2 "$(conf fig3 n-theta2)")
map_half=$(count "${MAP[@]}" -o "$S/m_half.h5")
map_layer=$(count "${MAP[@]}" --thickness 20 -o "$S/m_layer.h5")
ratio=$(awk -v a="$map_layer" -v b="$map_half" 'BEGIN { printf "%.2f", a / b }')
ratio_nb=$(awk -v a="$map_layer" -v b="$map_half" -v t="$build" 'BEGIN { printf "%.2f", (a - t) / b }')
wall=""
if command -v farm-bench > /dev/null; then
  echo "[bench] the two maps in turn (farm-bench --vs, one thread each)" >&2
  OMP_NUM_THREADS=1 farm-bench -n 5 --timeout 600 --vs "${MAP[*]} -o $S/w_half.h5" -- \
    "${MAP[@]}" --thickness 20 -o "$S/w_layer.h5" > "$S/fb.txt" 2>&1 || true
  wall=$(awk '/^A\/B cpu/ { print $4 }' "$S/fb.txt")
fi

mkdir -p "$DATA"
{
  echo "## The layer against the half-space (make bench, tests/bench/bench_layer.sh)"
  echo
  echo "Instruction counts (valgrind --tool=callgrind, one thread): the machine is shared, so no"
  echo "wall time is quoted from it. σ = 5 µm, ν = 0.49, no-slip layer of h = 20 µm; kernel"
  echo "points 10–110 µm from the origin."
  echo
  echo "| | instructions |"
  echo "|---|---|"
  echo "| a·K·b, half-space closed form | $half per call |"
  echo "| a·K·b, layer table | $table per call |"
  echo "| layer kernel, exact quadrature (rtol 1e-12) | $exact per call |"
  echo "| building the layer table to 150 µm | $build |"
  echo "| 1° state map, d/l = 2.5, half-space | $map_half |"
  echo "| 1° state map, d/l = 2.5, 20 µm layer (its table included) | $map_layer |"
  echo "| ratio layer / half-space map | $ratio ($ratio_nb without the table) |"
  [ -z "$wall" ] || echo "| the same, CPU time, farm-bench --vs (median of 5 paired runs) | $wall |"
  echo
} > "$DATA/bench_layer.md"
cat "$DATA/bench_layer.md"

#!/usr/bin/env bash
# The costs of bin/culture (doc/culture.md §9), written as a markdown table
# to $DATA/culture_bench.md (make culture-bench; not a test):
#  - the pair builds (near: the full dynamic pair; far: the asymptote) and
#    one network step, in instructions (callgrind: independent of the load)
#    and in CPU seconds (process CPU time: inflated on a busy machine);
#  - memory per cell (the network's own count and the peak RSS);
#  - 1e5 cells for 1e4 time units on 1 and 2 ranks (the output bytes
#    compared) and 1e6 cells on 2 ranks: wall and CPU time, peak memory;
#  - the machine's load while it ran.
# CULTURE_BENCH_BIG=0 skips the 1e6 run.
set -u
cd "$(dirname "$0")/../.."
BIN=${BIN:-bin}; DATA=${DATA:-data}
out=$DATA/culture_bench.md
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
export OMPI_MCA_pml=${OMPI_MCA_pml:-ob1} OMPI_MCA_btl=${OMPI_MCA_btl:-self,vader}
export OMPI_MCA_osc=${OMPI_MCA_osc:-^ucx} OMPI_MCA_mtl=${OMPI_MCA_mtl:-^ofi}
mpi=(mpirun --allow-run-as-root --oversubscribe -np)
val() { sed -n "s/^$1 = //p" "$2" | head -1; }
# wall, user, sys [s] and peak RSS [KB] of a command (its children included)
timed() { local f=$1; shift; /usr/bin/time -f "%e %U %S %M" -o "$f" "$@"; }
load() { cut -d' ' -f1-3 /proc/loadavg; }

# ---- instructions: a dynamic dish (near and far pairs) and a frozen one --------------
dish=(-q --generate 400 --density 700 --seed 3 --cycle self --tmax 200 --n-save 2)
OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.dyn" \
  "$BIN"/culture "${dish[@]}" > "$tmp/o.dyn" 2> /dev/null
OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.fro" \
  "$BIN"/culture "${dish[@]}" --geometry frozen > "$tmp/o.fro" 2> /dev/null
# a function's inclusive count (or its OpenMP body's, where the function was inlined)
incl() { callgrind_annotate --inclusive=yes "$1" 2> /dev/null |
  awk -v f="$2" 'index($0, "es_culture_net.c:" f " ") { gsub(",", "", $1); a += $1 }
    index($0, "es_culture_net.c:" f "._omp_fn.0 ") { gsub(",", "", $1); b += $1 }
    END { v = (a > 0) ? a : b; printf "%.0f", v }'; }
ir_near=$(incl "$tmp/cg.dyn" near_entries); ir_far=$(incl "$tmp/cg.dyn" weighted_entries)
ir_fnear=$(incl "$tmp/cg.fro" weighted_entries)
ir_rhs=$(( $(incl "$tmp/cg.fro" rhs_prepared) + $(incl "$tmp/cg.fro" prepare) ))
n_near=$(val pairs_built_near "$tmp/o.dyn"); n_far=$(val pairs_built_far "$tmp/o.dyn")
n_fro=$(val pairs_built_far "$tmp/o.fro"); ev=$(val evaluations "$tmp/o.fro"); ent=$(val far_entries "$tmp/o.fro")
per() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.3g", a / b }'; }

# ---- 1e5 cells on 1 and 2 ranks ------------------------------------------------------------
big=(-q --density 500 --seed 1 --geometry frozen --cycle self --cutoff 200 --tmax 10000 --n-save 11)
l0=$(load)
OMP_NUM_THREADS=1 timed "$tmp/t5.1" "$BIN"/culture --generate 100000 "${big[@]}" -o "$tmp/c5_1.h5" > "$tmp/o5.1"
OMP_NUM_THREADS=1 timed "$tmp/t5.2" "${mpi[@]}" 2 "$BIN"/culture-mpi --generate 100000 "${big[@]}" -o "$tmp/c5_2.h5" > "$tmp/o5.2"
same=$(cmp -s "$tmp/c5_1.h5" "$tmp/c5_2.h5" && echo identical || echo DIFFERENT)
l1=$(load)
if [ "${CULTURE_BENCH_BIG:-1}" != 0 ]; then
  OMP_NUM_THREADS=1 timed "$tmp/t6.2" "${mpi[@]}" 2 "$BIN"/culture-mpi --generate 1000000 "${big[@]}" -o "$tmp/c6_2.h5" > "$tmp/o6.2"
fi
l2=$(load)
row() { # label, time file, stdout file, cells
  read -r w u s m < "$2"
  printf '| %s | %s | %s | %.0f | %.0f | %.3g | %s | %s |\n' "$1" "$(val steps "$3")" "$(val evaluations "$3")" \
    "$w" "$(awk -v u="$u" -v s="$s" 'BEGIN { print u + s }')" "$(awk -v m="$m" -v n="$4" 'BEGIN { print m * 1024 / n }')" \
    "$(val far_entries "$3")" "$(val network_MB "$3")"
}
{
  echo "# bin/culture costs ($(date -u +%Y-%m-%d), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'))"
  echo
  echo "Instructions (callgrind, one thread; 400 cells, 700/mm², self-response cycle):"
  echo
  echo "| what | count | instructions each |"
  echo "|---|---|---|"
  echo "| near pair, dynamic (es_gamma on the self-response cycle: n = $(val n_used "$tmp/o.dyn"), Chebyshev degree $(val cheb_used "$tmp/o.dyn")) | $n_near | $(per "$ir_near" "$n_near") |"
  echo "| far pair (the asymptote, $n_far in the dynamic dish) | $n_far | $(per "$ir_far" "$n_far") |"
  echo "| pair of the frozen geometry (near: exact M; far: asymptote) | $n_fro | $(per "$ir_fnear" "$n_fro") |"
  echo "| network right-hand side, per cell and evaluation ($ent entries, $(per "$ent" 400) a cell) | $ev evaluations | $(per "$ir_rhs" "$((ev * 400))") |"
  echo "| network right-hand side, per pair term | | $(per "$ir_rhs" "$((ev * ent))") |"
  echo

  echo "Runs (frozen geometry, 500 cells/mm², cutoff 200 µm, t = 0 .. 1e4, 11 saved times, one thread a rank; load average before/after: $l0 / $l1 / $l2):"
  echo
  echo "| run | steps | evaluations | wall [s] | CPU [s] | peak RSS per cell [B] | entries | network MB |"
  echo "|---|---|---|---|---|---|---|---|"
  row "1e5 cells, 1 rank" "$tmp/t5.1" "$tmp/o5.1" 100000
  row "1e5 cells, 2 ranks" "$tmp/t5.2" "$tmp/o5.2" 100000
  [ -e "$tmp/t6.2" ] && row "1e6 cells, 2 ranks" "$tmp/t6.2" "$tmp/o6.2" 1000000
  echo
  echo "1e5 cells: output of 2 ranks against 1 rank: $same bytes."
} > "$out.tmp" && mv "$out.tmp" "$out"
cat "$out"

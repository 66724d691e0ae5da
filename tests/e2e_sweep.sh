#!/usr/bin/env bash
# bin/sweep on Open MPI: the same bytes without mpirun and on 1, 2, 3 ranks
# (and 1 or 2 threads), the phase sweep equal to bin/statemap cell for cell,
# kill-and-resume from --checkpoint giving the bytes of an uninterrupted run,
# stale and damaged checkpoint tiles recomputed, --dry-run, bad input.
# Skipped (with a message) where MPI is not installed.
set -u
cd "$(dirname "$0")/.."
. tests/lib_sweep.sh
check() { local what=$1; shift; if "$@"; then ok "$what"; else nok "$what"; fi; }
if ! command -v mpicc > /dev/null || ! command -v mpirun > /dev/null; then
  ok "# SKIP sweep: Open MPI is not installed (make sweep installs it as root)"
  exit 0
fi
make_sweep
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; rm -rf "$tmp"; }
trap cleanup EXIT
mpi() { local n=$1; shift; mpirun --allow-run-as-root --oversubscribe -np "$n" "$@"; }
grid=(--axis theta1=0:90deg:4 --axis theta2=0:180deg:7 --d-over-l 3 --tile 5)

# ---- the same bytes at any rank and thread count -----------------------------------
OMP_NUM_THREADS=2 "$BIN"/sweep -q "${grid[@]}" -o "$tmp/plain.h5" > /dev/null
for n in 1 2 3; do
  OMP_NUM_THREADS=1 mpi "$n" "$BIN"/sweep -q "${grid[@]}" -o "$tmp/r$n.h5" > /dev/null 2>&1
  check "phase sweep on $n rank(s): the same bytes as without mpirun" cmp -s "$tmp/plain.h5" "$tmp/r$n.h5"
done
raw() { h5dump -d "$2" -b LE -o "$3" "$1" > /dev/null 2>&1; }
# On a grid with equal steps in θ1 and θ2 (4 x 7: 30°) bin/statemap copies
# mirror cells, which agree with the cells computed alone to rounding; on
# 4 x 8 it computes every cell, bit for bit as the sweep does.
"$BIN"/statemap -q --n-theta1 4 --n-theta2 7 --d-over-l 3 -o "$tmp/map.h5" > /dev/null
dbl() { raw "$1" /dGamma "$2.bin" && od -An -v -t f8 "$2.bin" | awk '{ for (i = 1; i <= NF; i++) print $i }' > "$2"; }
dbl "$tmp/map.h5" "$tmp/a.txt"; dbl "$tmp/plain.h5" "$tmp/b.txt"
check "phase sweep: dGamma of bin/statemap's mirror-copied map within 1e-12 relative, cell for cell" \
  awk 'NR == FNR { a[FNR] = $1; n++; next } { d = $1 - a[FNR]; if (d < 0) d = -d; if (d > 1e-12 * $1) bad = 1; m++ }
       END { exit bad || n != 28 || m != 28 }' "$tmp/a.txt" "$tmp/b.txt"
raw "$tmp/map.h5" /state "$tmp/a.bin"; raw "$tmp/plain.h5" /state "$tmp/b.bin"
check "phase sweep: state equal to bin/statemap's" cmp -s "$tmp/a.bin" "$tmp/b.bin"
"$BIN"/sweep -q --axis theta1=0:90deg:4 --axis theta2=0:180deg:8 --d-over-l 3 -o "$tmp/p8.h5" > /dev/null
"$BIN"/statemap -q --n-theta1 4 --n-theta2 8 --d-over-l 3 -o "$tmp/map8.h5" > /dev/null
raw "$tmp/map8.h5" /dGamma "$tmp/a.bin"; raw "$tmp/p8.h5" /dGamma "$tmp/b.bin"
check "phase sweep: dGamma equal to bin/statemap's on a grid without mirror cells (bitwise)" cmp -s "$tmp/a.bin" "$tmp/b.bin"

# ---- kill and resume (direct simulations, one point a tile) --------------------------
# (tmax long enough that a tile takes a good fraction of a second: the kill
# below must come while tiles are still missing)
# (plain runs to tmax, the paper's: the projective ones stop too soon)
dns=(-q --method dns --axis theta1=0:90deg:3 --axis theta2=0:90deg:2 --d-over-l 2.5
     --coupling-scale 10 --tmax 15000 --tile 1 --stop tmax --integration plain)
OMP_NUM_THREADS=1 "$BIN"/sweep "${dns[@]}" -o "$tmp/dns_ref.h5" > /dev/null
OMP_NUM_THREADS=1 mpi 2 "$BIN"/sweep "${dns[@]}" --checkpoint "$tmp/ck" -o "$tmp/dns.h5" > /dev/null 2>&1 &
pid=$!
pids+=("$pid")
# (polled for up to a minute: under load, with other tests beside it,
# mpirun and the first simulations may take more than the 10 s once allowed)
count_tiles() { local f; ntiles=0; for f in "$tmp"/ck/tile-*; do [ -e "$f" ] && ntiles=$((ntiles + 1)); done; }
for _ in $(seq 1200); do count_tiles; [ "$ntiles" -ge 2 ] && break; sleep 0.05; done
# the ranks first (all at once, by their command line, which mpirun's shares):
# killing mpirun alone leaves them running to the end while it is waited for
pkill -9 -f "sweep.*$tmp/ck" 2>/dev/null
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
count_tiles; have=$ntiles
check "killed mid-run: some tiles kept ($have of 6), no output" [ "$have" -ge 1 -a ! -e "$tmp/dns.h5" ]
OMP_NUM_THREADS=1 mpi 3 "$BIN"/sweep "${dns[@]}" --checkpoint "$tmp/ck" -o "$tmp/dns.h5" > "$tmp/out" 2>&1
check "resumed on 3 ranks: tiles taken from the checkpoint" grep -q "tiles_from_checkpoint = [1-9]" "$tmp/out"
check "resumed: the bytes of an uninterrupted run" cmp -s "$tmp/dns_ref.h5" "$tmp/dns.h5"

# ---- stale and damaged checkpoints are recomputed, never merged -----------------------
OMP_NUM_THREADS=1 "$BIN"/sweep -q --method dns --axis theta1=0:90deg:3 --axis theta2=0:90deg:2 \
  --d-over-l 2.5 --coupling-scale 11 --tmax 1500 --tile 1 --checkpoint "$tmp/ck" \
  -o "$tmp/stale.h5" > "$tmp/out" 2>&1
check "other parameters, same checkpoint: every tile recomputed" grep -q "tiles_from_checkpoint = 0" "$tmp/out"
OMP_NUM_THREADS=1 "$BIN"/sweep -q --method dns --axis theta1=0:90deg:3 --axis theta2=0:90deg:2 \
  --d-over-l 2.5 --coupling-scale 11 --tmax 1500 --tile 1 -o "$tmp/stale_ref.h5" > /dev/null 2>&1
check "other parameters: the result of a fresh run" cmp -s "$tmp/stale.h5" "$tmp/stale_ref.h5"
f=$(ls "$tmp"/ck/tile-* | head -1)
printf '\x01' | dd of="$f" bs=1 seek=60 conv=notrunc status=none
truncate -s 50 "$(ls "$tmp"/ck/tile-* | tail -1)"
OMP_NUM_THREADS=1 "$BIN"/sweep -q --method dns --axis theta1=0:90deg:3 --axis theta2=0:90deg:2 \
  --d-over-l 2.5 --coupling-scale 11 --tmax 1500 --tile 1 --checkpoint "$tmp/ck" \
  -o "$tmp/fixed.h5" > "$tmp/out" 2>&1
check "a damaged and a truncated tile: recomputed (4 of 6 from the checkpoint)" \
  grep -q "tiles_from_checkpoint = 4" "$tmp/out"
check "damaged tiles: the result of a fresh run" cmp -s "$tmp/fixed.h5" "$tmp/stale_ref.h5"

# ---- a point where the model breaks down is marked, the sweep goes on ---------------
# (coupling x1e4 drives a cell's poles together in every run of the second point)
OMP_NUM_THREADS=1 "$BIN"/sweep -q --method dns --axis coupling-scale=1:10000:2 --d-over-l 2.5 \
  --tmax 100 -o "$tmp/bd.h5" > "$tmp/bd.out" 2>&1
rc=$?
raw "$tmp/bd.h5" /state_dns "$tmp/bd.bin"
states=$(od -An -v -t d1 "$tmp/bd.bin" | tr -s ' \n' '  ' | sed 's/^ //; s/ $//')
breakdown_ok() {
  [ "$rc" -eq 0 ] && grep -q '^fraction_breakdown_dns = 0.5$' "$tmp/bd.out" &&
    [[ $states == *" -2 -2 -2 -2" && ${states%% -2 -2 -2 -2} != *-2* ]]
}
check "dns sweep with a point where the model breaks down: exit 0, that point's four runs -2 ($states), fraction_breakdown_dns = 0.5" \
  breakdown_ok

# ---- runs that stop when answered (the dns defaults: --stop state, projective) --------
ans=(-q --method dns --axis theta1=0:90deg:3 --axis theta2=0:90deg:2 --d-over-l 2.5
     --coupling-scale 10 --tmax 1e6 --tile 1)
OMP_NUM_THREADS=1 "$BIN"/sweep "${ans[@]}" -o "$tmp/ans1.h5" > "$tmp/ans.out" 2>&1
OMP_NUM_THREADS=1 mpi 2 "$BIN"/sweep "${ans[@]}" -o "$tmp/ans2.h5" > /dev/null 2>&1
check "projective dns sweep: the same bytes on 2 ranks as without mpirun" cmp -s "$tmp/ans1.h5" "$tmp/ans2.h5"
raw "$tmp/ans1.h5" /state_dns "$tmp/ans.bin"
astates=$(od -An -v -t d1 "$tmp/ans.bin" | tr -s ' \n' '  ' | sed 's/^ //; s/ $//')
raw "$tmp/ans1.h5" /t_end "$tmp/tend.bin"
tmax_end=$(od -An -v -t f8 "$tmp/tend.bin" | awk '{ for (i = 1; i <= NF; i++) if ($i > m) m = $i } END { print m }')
answered_ok() {
  for st in $astates; do case $st in 0|1|2|-3) ;; *) return 1 ;; esac; done
  grep -q '^fraction_drifting = ' "$tmp/ans.out" && grep -q '^cost_steps = ' "$tmp/ans.out" &&
    awk -v t="$tmax_end" 'BEGIN { exit !(t > 0 && t < 1e6) }'
}
check "x10 runs stop when answered: every run locked or drifting ($astates), latest end t = $tmax_end < tmax" answered_ok
for ds in /drift_rate /phase_model_rate /t_end /cost_steps /lock_slope; do
  check "dns sweep output has $ds" sh -c "h5dump -H -d $ds '$tmp/ans1.h5' > /dev/null 2>&1"
done
"$BIN"/sweep --method dns --axis theta1=0:90deg:4 --axis theta2=0:180deg:7 --d-over-l 2.5 \
  --coupling-scale 10 --tmax 1e6 --dry-run > "$tmp/drydns" 2>&1
check "--dry-run (dns): the cost model's core-hours beside the sample's, with its error" \
  sh -c "grep -q '^core_hours = ' '$tmp/drydns' && grep -q '^core_hours_sample_error = ' '$tmp/drydns' && grep -q '^sample_points = 8' '$tmp/drydns'"

# ---- dry run and bad input ------------------------------------------------------------
"$BIN"/sweep "${grid[@]}" --dry-run > "$tmp/dry" 2>&1
check "--dry-run: points, cost per point and core-hours" \
  sh -c "grep -q 'points = 28' '$tmp/dry' && grep -q 'seconds_per_point = ' '$tmp/dry' && grep -q 'core_hours = ' '$tmp/dry'"
bad() {
  local name=$1 word=$2; shift 2
  "$BIN"/sweep -q "$@" -o "$tmp/bad.h5" > /dev/null 2> "$tmp/err"
  local rc=$?
  check "$name: exit 2 (got $rc), names $word, no output" \
    sh -c "[ $rc -eq 2 ] && grep -q -- '$word' '$tmp/err' && [ ! -e '$tmp/bad.h5' ]"
}
bad "unknown axis" "--axis" --axis foo=0:1:3
bad "no axis" "--axis"
bad "COUNT not a number" "--axis theta1" --axis theta1=0:1:x
bad "axis twice" "given twice" --axis mu=1:2:2 --axis mu=1:3:2
bad "d and d-over-l" "not both" --axis d=50:60:2 --axis d-over-l=2:3:2
bad "--dphi0-list with phase" "--dphi0-list" --axis mu=1:2:2 --dphi0-list 0.5
bad "--tile 0" "--tile" --axis mu=1:2:2 --tile 0
"$BIN"/limitcycle -q -n 64 -o "$tmp/lc64.h5" > /dev/null && "$BIN"/prc -q -i "$tmp/lc64.h5" -o "$tmp/prc64.h5" > /dev/null
bad "-i with a conflicting --mu" "mu = 1 of the input" -i "$tmp/prc64.h5" --mu 3 --axis theta1=0:1:2
bad "-i with a conflicting -n" "n = 64 of the input" -i "$tmp/prc64.h5" -n 128 --axis theta1=0:1:2

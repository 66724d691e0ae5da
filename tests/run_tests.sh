#!/usr/bin/env bash
# Runs every unit test binary (cmocka), every end-to-end script (lines
# "ok - ..." / "not ok - ...") and the layer/symbol checks; keeps the logs in
# $BUILD/test-logs and ends with one "N passed, N failed" line.
# The tests are independent (each works in its own scratch directory) and run
# TEST_JOBS at a time (default: the number of cores). The summary lines come
# in a fixed order whatever order the tests finish in: a test's line is
# printed once it and every test listed before it are done. The slowest
# tests are started first, so that a long one does not start last.
set -u
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
logs=$BUILD/test-logs
res=$logs/.results
mkdir -p "$logs"
rm -rf "$res" && mkdir -p "$res"
jobs=${TEST_JOBS:-$(nproc 2>/dev/null || echo 2)}
# Tests run side by side on the cores: an idle OpenMP thread that spins
# while it waits for work (libgomp's default) takes a core from the other
# test. Waiting passively changes no result (measured: 32 -> 28 s).
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
[ "$jobs" -ge 1 ] 2>/dev/null || jobs=1

# The fixed order of the summary: unit tests, end-to-end scripts, checks.
names=() paths=()
for t in "$BUILD"/tests/test_*; do
  [ -f "$t" ] && [ -x "$t" ] || continue
  names+=("$(basename "$t")") paths+=("$t")
done
for t in tests/e2e_*.sh tests/check_*.sh; do
  [ -f "$t" ] || continue
  names+=("$(basename "$t" .sh)") paths+=("$t")
done
count=${#names[@]}

index_of() { local i; for i in "${!names[@]}"; do [ "${names[$i]}" = "$1" ] && echo "$i"; done; }
# Tests that must not run beside each other run one after the other in one
# job: e2e_sweep and e2e_slurm both run `make sweep` in this tree (two makes
# building bin/sweep at once would race).
chain=" e2e_sweep e2e_slurm "
# Start order: the slowest first (measured), then the rest in summary order.
# A unit is one test, or the chain (started where its first member is).
slow=" e2e_sweep e2e_determinism e2e_figures e2e_zenodo e2e_bad_input e2e_greens e2e_claims e2e_install e2e_core e2e_files test_dns "
chain_idx=""
for c in $chain; do chain_idx+=" $(index_of "$c")"; done
units=()
add_unit() { # index
  if [[ " $chain_idx " == *" $1 "* ]]; then
    [ -n "${chain_started:-}" ] && return
    chain_started=1
    units+=("$(echo $chain_idx)")
  else
    units+=("$1")
  fi
}
for s in $slow; do i=$(index_of "$s"); [ -n "$i" ] && add_unit "$i"; done
for i in "${!names[@]}"; do [[ $slow == *" ${names[$i]} "* ]] || add_unit "$i"; done

# run_one INDEX: runs one test, writes its log and "passed failed seconds"
# to $res/INDEX (through a temporary name: the reader sees it whole). A
# background job of a script starts with SIGINT and SIGQUIT ignored, and a
# program keeps an ignored signal ignored: the tests get them back at their
# default (e2e_files and e2e_interrupt send them; Ctrl-C must stop a test).
dflt=(env --default-signal=INT,QUIT)
run_one() {
  local i=$1 name=${names[$1]} t=${paths[$1]} log=$logs/${names[$1]}.log
  local start rc p f
  start=$(date +%s%N)
  if [[ $t == *.sh ]]; then
    BUILD=$BUILD "${dflt[@]}" bash "$t" > "$log" 2>&1 < /dev/null
    rc=$?
    p=$(grep -c '^ok ' "$log")
    f=$(grep -c '^not ok ' "$log")
  else
    "${dflt[@]}" "$t" > "$log" 2>&1 < /dev/null
    rc=$?
    p=$(grep -Eo '^\[  PASSED  \] [0-9]+' "$log" | awk '{s+=$4} END {print s+0}')
    f=$(grep -Eo '^\[  FAILED  \] [0-9]+' "$log" | awk '{s+=$4} END {print s+0}')
  fi
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
  local secs
  secs=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN {printf "%.1f", (b - a) / 1e9}')
  echo "$p $f $secs" > "$res/$i.tmp" && mv "$res/$i.tmp" "$res/$i"
}

pass=0 fail=0 failed_names=() next=0
# print_ready: the summary lines of the finished prefix of the list
print_ready() {
  while [ "$next" -lt "$count" ] && [ -f "$res/$next" ]; do
    local name=${names[$next]} t=${paths[$next]} p f secs
    read -r p f secs < "$res/$next"
    pass=$((pass + p)); fail=$((fail + f))
    if [ "$f" -eq 0 ]; then
      printf '%-28s %4d passed  (%ss)\n' "$name" "$p" "$secs"
    else
      printf '%-28s %4d passed, %d FAILED (%ss, log: %s)\n' "$name" "$p" "$f" "$secs" "$logs/$name.log"
      failed_names+=("$name")
      if [[ $t == *.sh ]]; then
        grep -E '^not ok' "$logs/$name.log" | head -20 | sed 's/^/    /'
      else
        grep -E '^\[  FAILED  \]|^\[  ERROR   \]|error|expected' "$logs/$name.log" | head -20 | sed 's/^/    /'
      fi
    fi
    next=$((next + 1))
  done
}

# an interrupted run stops its tests too
trap 'kill $(jobs -p) 2>/dev/null; exit 130' INT TERM
start=$(date +%s%N)
running=0
for u in "${units[@]}"; do
  if [ "$running" -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
    print_ready
  fi
  ( for i in $u; do run_one "$i"; done ) &
  running=$((running + 1))
done
wait
# a test whose runner died left no result: count it as failed
for i in "${!names[@]}"; do [ -f "$res/$i" ] || echo "0 1 0" > "$res/$i"; done
print_ready
secs=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN {printf "%.1f", (b - a) / 1e9}')
echo "# $count tests, $jobs at a time, ${secs} s"

[ ${#failed_names[@]} -gt 0 ] && echo "failing: ${failed_names[*]}"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

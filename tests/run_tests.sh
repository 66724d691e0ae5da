#!/usr/bin/env bash
# Runs every unit test binary (cmocka), every end-to-end script (lines
# "ok - ..." / "not ok - ...", a skip marked "# SKIP reason" in its ok-line)
# and the layer/symbol checks; keeps the logs in $BUILD/test-logs and ends
# with the skipped checks and why, then one "N passed, N failed, N skipped"
# line. A skip is not a pass: it is counted apart. With CI=true a skip in a
# test CI is meant to run in full (CI_FULL below: the paper, the sweep, the
# batch script, the install, the ledger) counts as a failure.
# The tests are independent (each works in its own scratch directory) and run
# TEST_JOBS at a time (default: the number of cores), the slowest first. The
# summary lines come in a fixed order whatever order the tests finish in: a
# test's line is printed once it and every test listed before it are done.
# With ES_TEST_BUILD set (make check: a make command that builds the unit
# test programs), that command runs first as one of the jobs, beside the
# scripts, and the unit tests wait for it; otherwise (make check-asan) the
# unit test programs must be built.
set -u
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
logs=$BUILD/test-logs
res=$logs/.results
# Tests run side by side on the cores: an idle OpenMP thread that spins
# while it waits for work (libgomp's default) takes a core from the other
# test. Waiting passively changes no result (measured: 32 -> 28 s).
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}

# The fixed order of the summary: unit tests, end-to-end scripts, checks.
names=()
declare -A path=()
for t in tests/test_*.c; do
  [ -f "$t" ] || continue
  n=${t##*/}; n=${n%.c}
  names+=("$n"); path[$n]=$BUILD/tests/$n
done
for t in tests/e2e_*.sh tests/check_*.sh; do
  [ -f "$t" ] || continue
  n=${t##*/}; n=${n%.sh}
  names+=("$n"); path[$n]=$t
done
count=${#names[@]}
# Tests CI must run in full (a skip in them fails under CI=true).
CI_FULL=" e2e_paper e2e_sweep e2e_slurm e2e_install e2e_claims "
ci=
[ "${CI:-}" = true ] && ci=1

# Tests that must not run beside each other run one after the other:
# e2e_sweep, e2e_slurm and e2e_readme run `make sweep` in this tree (two
# makes building bin/sweep at once would race); e2e_install runs `make
# install` (both README install blocks), which writes the man pages and
# elastosync.pc in build/, and e2e_readme `make all` of the reduced set.
chain=" e2e_sweep e2e_slurm e2e_readme e2e_install "
# Start order: the slowest first (measured), then the rest in summary order.
slow=" e2e_sweep e2e_figures e2e_determinism e2e_zenodo e2e_bad_input e2e_install test_dns e2e_core e2e_claims e2e_trust e2e_greens e2e_noise "
order=()
for s in $slow; do [ -n "${path[$s]:-}" ] && order+=("$s"); done
for n in "${names[@]}"; do [[ $slow == *" $n "* ]] || order+=("$n"); done

# run_one NAME: runs one test, writes its log and "passed failed seconds" to
# $res/NAME (through a temporary name: the reader sees it whole). A
# background job of a script starts with SIGINT and SIGQUIT ignored, and a
# program keeps an ignored signal ignored: the tests get them back at their
# default (e2e_files and e2e_interrupt send them; Ctrl-C must stop a test).
dflt=(env --default-signal=INT,QUIT)
# (the runner's own bookkeeping in bash builtins: no process a test for
# the clock or for counting)
now_us() { local t=${EPOCHREALTIME/./}; echo "${t#0}"; }
since() { # START_US: seconds since, one decimal
  local d=$(( $(now_us) - $1 ))
  printf '%d.%d' $((d / 1000000)) $((d % 1000000 / 100000))
}
# count_log LOG sh|cmocka SKIPS: "passed failed skipped" of an "ok"/"not ok"
# log (an ok-line with "# SKIP" is a skip) or of cmocka's [  PASSED  ] N /
# [  FAILED  ] N / [  SKIPPED ] N lines; the skipped checks, one a line with
# their reason, go to the file SKIPS
count_log() {
  local p=0 f=0 k=0 line why desc
  : > "$3"
  while IFS= read -r line || [ -n "$line" ]; do
    if [ "$2" = sh ]; then
      case $line in
        "ok "*"# SKIP"*)
          k=$((k + 1)); why=${line#*"# SKIP"}; why=${why# }
          desc=${line#ok }; desc=${desc#- }; desc=${desc%%"# SKIP"*}; desc=${desc%" "}
          if [ -n "$desc" ] && [ -n "$why" ]; then why="$desc: $why"; elif [ -z "$why" ]; then why=$desc; fi
          echo "$why" >> "$3" ;;
        "ok "*) p=$((p + 1)) ;;
        "not ok "*) f=$((f + 1)) ;;
      esac
    else
      case $line in
        "[  PASSED  ] "[0-9]*) line=${line#"[  PASSED  ] "}; p=$((p + ${line%%[!0-9]*})) ;;
        "[  FAILED  ] "[0-9]*) line=${line#"[  FAILED  ] "}; f=$((f + ${line%%[!0-9]*})) ;;
        "[  SKIPPED ] "[0-9]*) line=${line#"[  SKIPPED ] "}; k=$((k + ${line%%[!0-9]*})) ;;
        "[  SKIPPED ] "*) echo "${line#"[  SKIPPED ] "}" >> "$3" ;;
      esac
    fi
  done < "$1"
  echo "$p $f $k"
}
run_one() {
  local name=$1 t=${path[$1]} log=$logs/$1.log start rc p f k
  start=$(now_us)
  if [[ $t == *.sh ]]; then
    BUILD=$BUILD "${dflt[@]}" bash "$t" > "$log" 2>&1 < /dev/null
    rc=$?
    read -r p f k < <(count_log "$log" sh "$res/$name.skips")
  elif [ ! -x "$t" ]; then
    echo "$t is not built" > "$log"
    : > "$res/$name.skips"
    rc=1 p=0 f=1 k=0
  else
    "${dflt[@]}" "$t" > "$log" 2>&1 < /dev/null
    rc=$?
    read -r p f k < <(count_log "$log" cmocka "$res/$name.skips")
  fi
  if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
  # under CI a skip of a test CI must run in full is a failure
  if [ -n "$ci" ] && [ "$k" -gt 0 ] && [[ $CI_FULL == *" $name "* ]]; then
    f=$((f + k))
    sed -i 's/^/(a failure under CI=true) /' "$res/$name.skips"
  fi
  echo "$p $f $k $(since "$start")" > "$res/$name.tmp" && mv "$res/$name.tmp" "$res/$name"
}

pass=0 fail=0 skip=0 failed_names=() skipped=() next=0
# print_ready [all]: the summary lines of the finished prefix of the list
# (all: every test, a missing result counted as a failure)
print_ready() {
  while [ "$next" -lt "$count" ]; do
    local name=${names[$next]} t p f k secs ks why
    t=${path[$name]}
    if [ ! -f "$res/$name" ]; then
      [ "${1:-}" = all ] || return 0
      echo "0 1 0 0" > "$res/$name" # its runner died: no result
    fi
    read -r p f k secs < "$res/$name"
    pass=$((pass + p)); fail=$((fail + f)); skip=$((skip + k))
    ks=
    [ "$k" -gt 0 ] && ks=", $k skipped"
    if [ -s "$res/$name.skips" ]; then
      while IFS= read -r why; do skipped+=("$name: $why"); done < "$res/$name.skips"
    fi
    if [ "$f" -eq 0 ]; then
      printf '%-28s %4d passed%s  (%ss)\n' "$name" "$p" "$ks" "$secs"
    else
      printf '%-28s %4d passed%s, %d FAILED (%ss, log: %s)\n' "$name" "$p" "$ks" "$f" "$secs" "$logs/$name.log"
      failed_names+=("$name")
      if [[ $t == *.sh ]]; then
        grep -E '^not ok' "$logs/$name.log" | head -20 | sed 's/^/    /'
      else
        grep -E '^\[  FAILED  \]|^\[  ERROR   \]|error|expected|not built' "$logs/$name.log" | head -20 | sed 's/^/    /'
      fi
    fi
    next=$((next + 1))
  done
}

# With ES_TEST_BUILD the scripts come first and the unit tests last, so that
# the build of their programs is done before they are reached.
build=${ES_TEST_BUILD:-}
if [ -n "$build" ]; then
  first=() last=()
  for n in "${order[@]}"; do if [[ $n == test_* ]]; then last+=("$n"); else first+=("$n"); fi; done
  order=("${first[@]}" "${last[@]}")
fi

rm -rf "$res" && mkdir -p "$res"
jobs=${TEST_JOBS:-$(nproc 2>/dev/null || echo 2)}
[ "$jobs" -ge 1 ] 2>/dev/null || jobs=1
# A unit is one test, or the chain (started where its first member is).
units=() chain_started=
for n in "${order[@]}"; do
  if [[ $chain == *" $n "* ]]; then
    [ -n "$chain_started" ] && continue
    chain_started=1
    u=""
    for c in $chain; do [ -n "${path[$c]:-}" ] && u+=" $c"; done
    units+=("$u")
  else
    units+=("$n")
  fi
done
# an interrupted run stops its tests too
trap 'kill $(jobs -p) 2>/dev/null; exit 130' INT TERM
start=$(now_us)
running=0
if [ -n "$build" ]; then # one of the jobs: the unit test programs
  ( bash -c "$build" > "$logs/test-programs.log" 2>&1 < /dev/null ||
      { echo "run_tests: building the test programs failed (see $logs/test-programs.log)" >&2
        tail -20 "$logs/test-programs.log" >&2; }
    touch "$res/.built" ) &
  running=1
fi
for u in "${units[@]}"; do
  if [ "$running" -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
    print_ready
  fi
  ( for n in $u; do
      # a unit test waits for the build of the test programs
      if [[ -n $build && $n == test_* ]]; then
        while [ ! -e "$res/.built" ]; do sleep 0.1; done
      fi
      run_one "$n"
    done ) &
  running=$((running + 1))
done
wait
print_ready all
secs=$(since "$start")
echo "# $count tests, $jobs at a time, ${secs} s"
if [ ${#skipped[@]} -gt 0 ]; then
  echo "skipped (${#skipped[@]}):"
  printf '    %s\n' "${skipped[@]}"
fi
[ ${#failed_names[@]} -gt 0 ] && echo "failing: ${failed_names[*]}"
echo "$pass passed, $fail failed, $skip skipped"
[ "$fail" -eq 0 ]

#!/bin/bash
# make timings: how long the project's own commands take, measured here and
# now, written as the table between the timings markers of doc/timings.md
# (and, if `make bench` has written $DATA/bench.md, that table between the
# bench markers). Nobody types these numbers: rerun this to refresh them.
#
# It clones the committed HEAD into a scratch folder (a clean clone, as CI
# sees it) and times there, one after the other:
#   make -j$JOBS all   from the clean clone
#   make all           again, nothing to do
#   make check         the first time (the test programs compile)
#   make check         again, everything built
#   make claims        only with TIMINGS_CLAIMS=1 (minutes)
# CPU time is user + sys of make and everything it started (bash `time`).
# The load average before and after is recorded beside the table: on a
# shared machine wall times are only as good as the load was low.
#
# Environment: DOC (default doc/timings.md), DATA (default data), JOBS
# (default: nproc), TIMINGS_CLAIMS=1. Exit 0, or 1 if a timed command fails
# (the document is then left as it was).
set -u
LC_NUMERIC=C   # (not exported: the timed commands keep the caller's locale; bash's `time` prints 1.5, not 1,5)
DOC=${DOC:-doc/timings.md}
DATA=${DATA:-data}
JOBS=${JOBS:-$(nproc)}
top=$(git rev-parse --show-toplevel) || exit 1
cd "$top" || exit 1
for m in timings bench; do
  grep -q "^<!-- $m:begin -->\$" "$DOC" && grep -q "^<!-- $m:end -->\$" "$DOC" || {
    echo "timings: $DOC lacks the <!-- $m:begin --> / <!-- $m:end --> markers" >&2; exit 1; }
done

work=$(mktemp -d "${TMPDIR:-/tmp}/es-timings.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT
rev=$(git rev-parse --short HEAD)
git clone -q "$top" "$work/clone" || exit 1
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
rows=()
TIMEFORMAT='%R %U %S'

# timed NOTE COMMAND...: run COMMAND in the clone, append a table row.
timed() {
  local note=$1 t wall cpu passed=""
  shift
  echo "[timings] $* ($note)" >&2
  { t=$( { time "$@" > "$work/out" 2>&1; } 2>&1 ); } || {
    echo "timings: '$*' failed; its last lines:" >&2; tail -20 "$work/out" >&2
    # a failing test: say which checks failed (the clone goes with the scratch folder)
    grep -h '^not ok' build/test-logs/*.log 2> /dev/null | head -20 >&2
    exit 1; }
  read -r wall u s <<< "$t"
  cpu=$(LC_ALL=C awk -v u="$u" -v s="$s" 'BEGIN { printf "%.1f", u + s }')
  passed=$(grep -Eo '^[0-9]+ passed, [0-9]+ failed' "$work/out" | tail -1)
  rows+=("| \`$*\` | $note | $cpu s | $(LC_ALL=C awk -v w="$wall" 'BEGIN { printf "%.1f", w }') s | $passed |")
}

cd "$work/clone" || exit 1
timed "from the clean clone" make -j"$JOBS" all
timed "again, nothing to do" make all
timed "the first time: the test programs compile" make check
timed "again, everything built" make check
if [ "${TIMINGS_CLAIMS:-0}" = 1 ]; then
  timed "after make all" make claims
fi
cd "$top" || exit 1
load_after=$(cut -d' ' -f1-3 /proc/loadavg)
mpi=no; command -v mpicc > /dev/null 2>&1 && mpi=yes

table="$work/table.md"
{
  echo "Measured by \`make timings\` ($(basename "$0")) on $(date -u +%Y-%m-%d), revision $rev,"
  echo "$(nproc) cores ($(uname -m)), Open MPI installed: $mpi; load average before"
  echo "$load_before, after $load_after (1, 5, 15 min). CPU time is user + sys."
  echo
  echo "| command | when | CPU time | wall time | tests |"
  echo "|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
} > "$table"

bench="$work/bench.md"
if [ -f "$DATA/bench.md" ]; then
  { echo "Copied from \`$DATA/bench.md\`, written by \`make bench\` on"
    echo "$(date -u -r "$DATA/bench.md" +%Y-%m-%d):"; echo; cat "$DATA/bench.md"; } > "$bench"
else
  echo "(\`make bench\` has not been run here: no \`$DATA/bench.md\`.)" > "$bench"
fi

# Replace the two blocks; the document is renamed into place whole.
awk -v table="$table" -v bench="$bench" '
  function put(f,  l) { while ((getline l < f) > 0) print l; close(f) }
  /^<!-- timings:begin -->$/ { print; put(table); skip = 1; next }
  /^<!-- bench:begin -->$/   { print; put(bench); skip = 1; next }
  /^<!-- (timings|bench):end -->$/ { skip = 0 }
  !skip { print }' "$DOC" > "$DOC.tmp.$$" && mv "$DOC.tmp.$$" "$DOC" || {
  rm -f "$DOC.tmp.$$"; echo "timings: cannot write $DOC" >&2; exit 1; }
echo "[timings] $DOC" >&2
cat "$table"

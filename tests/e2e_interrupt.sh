#!/usr/bin/env bash
# Interruption: bin/statemap killed with SIGKILL while it computes, and while
# it writes its output, leaves the previous output at that path intact (or,
# if the rename had already happened, the complete new output: never a mix),
# and the temporary file it leaves behind (.<out>.tmp.<pid>.XXXXXX) does not trip a
# later run: the next es_h5_create removes temporaries of dead writers, the
# run succeeds and no temporary file is left.
set -u
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; rm -rf "$tmp"; }
trap cleanup EXIT
ok() { echo "ok - $*"; }
nok() { echo "not ok - $*"; }
check() { local what=$1; shift; if "$@"; then ok "$what"; else nok "$what"; fi; }
sum() { md5sum < "$1" | cut -d' ' -f1; }
temps() { find "$tmp" -maxdepth 1 -name '.out.h5.tmp.*' | wc -l; }

[ -x bin/statemap ] && [ -x bin/prc ] || { nok "bin/statemap or bin/prc is not built"; exit 1; }
export OMP_NUM_THREADS=1
bin/prc -q -o "$tmp/prc.h5" > /dev/null || { nok "bin/prc failed"; exit 1; }
big=(-q -i "$tmp/prc.h5" --n-theta1 181 --n-theta2 361)

# previous output: a small map (differs from what the big run writes)
bin/statemap -q -i "$tmp/prc.h5" --n-theta1 5 --n-theta2 9 -o "$tmp/out.h5" > /dev/null
cp "$tmp/out.h5" "$tmp/previous.h5"
prev=$(sum "$tmp/previous.h5")

# --- 1. killed while computing ---------------------------------------------------
bin/statemap "${big[@]}" -o "$tmp/out.h5" > /dev/null 2>&1 &
pid=$!
pids+=("$pid")
# kill once its temporary file exists (es_h5_create makes it before the
# computation, ~3 s at one thread): no fixed delay to guess
for _ in $(seq 500); do ls "$tmp"/.out.h5.tmp.$pid.* > /dev/null 2>&1 && break; sleep 0.01; done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
rc=$?
check "killed while computing (exit $rc = 128 + SIGKILL)" [ "$rc" -eq 137 ]
check "killed while computing: previous output byte-identical" [ "$(sum "$tmp/out.h5")" = "$prev" ]
check "killed while computing: its temporary file is left (.out.h5.tmp.$pid.*)" \
  sh -c "ls '$tmp'/.out.h5.tmp.$pid.* > /dev/null 2>&1"

# --- 2. killed while writing ------------------------------------------------------
# SIGKILL delivered by strace on entry to a chosen system call of the write
# phase: the 10th pwrite64 (the datasets are half written; the 1st writes the
# superblock at es_h5_create) and the rename into place (everything written,
# not yet renamed). The map is smaller here: the moment is exact, not timed.
small=(-q -i "$tmp/prc.h5" --n-theta1 31 --n-theta2 61)
if command -v strace > /dev/null; then
  for at in "pwrite64:when=10" "rename"; do
    name=${at%%:*}
    # (in a subshell, so that bash's "Killed" notice goes nowhere)
    ( strace -f -o /dev/null -e trace=pwrite64,rename -e inject="$name:signal=KILL${at#$name}" \
      bin/statemap "${small[@]}" -o "$tmp/out.h5" > /dev/null 2>&1; exit $? ) 2> /dev/null
    rc=$?
    check "killed on entering $name ($at): exit $rc = 128 + SIGKILL" [ "$rc" -eq 137 ]
    check "killed on entering $name: previous output byte-identical" [ "$(sum "$tmp/out.h5")" = "$prev" ]
    check "killed on entering $name: a temporary file is left" [ "$(temps)" -ge 1 ]
  done
else
  ok "# SKIP kills inside the write phase: strace is not installed"
fi

# --- 3. a later run ---------------------------------------------------------------
bin/statemap "${big[@]}" -o "$tmp/out.h5" > /dev/null 2> "$tmp/err"
check "a later run succeeds" [ $? -eq 0 ]
check "a later run replaced the previous output" [ "$(sum "$tmp/out.h5")" != "$prev" ]
check "the later run's output is a 181 x 361 map" sh -c "h5dump -H '$tmp/out.h5' | grep -q 'SIMPLE { ( 181, 361 )'"
check "no temporary file left after the later run" [ "$(temps)" -eq 0 ]
check "the later run printed nothing on stderr" [ ! -s "$tmp/err" ]

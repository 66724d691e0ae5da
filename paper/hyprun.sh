#!/usr/bin/env bash
# hyprun.sh OUT PROGRAM ARGS...: runs one stage of a hypothesis run (the
# ES_RUN prefix of the pipeline rules, set by paper/paper.mk for the runs in
# data/claims/<hypothesis>/). A stage that refuses the configuration on a
# premise of the model exits with status 3 (doc/exit-status.md) and, with
# ES_REFUSAL_FILE set, writes its refusal record itself (program, premise,
# message, command; atomically). That record is moved to OUT, where the
# stage's HDF5 output would be, instead of failing the build: bin/claims
# shows the claims that read it as "refused (premise)". Any other status
# (bad input 2, runtime failure 1) fails as before. Nothing here reads the
# stage's messages: the status and the record decide. The stage's warnings
# are kept in OUT.log.
set -u
out=$1
shift
err=$(mktemp "${TMPDIR:-/tmp}/hyprun.XXXXXX")
rec=$out.refusal.$$
trap 'rm -f "$err" "$rec"' EXIT
ES_REFUSAL_FILE=$rec "$@" 2> "$err"
rc=$?
case $rc in
  0)
    if [ -s "$err" ]; then cp "$err" "$out.log"; else rm -f "$out.log"; fi
    exit 0 ;;
  3)
    [ -s "$rec" ] || { cat "$err" >&2; echo "hyprun.sh: $1 exited 3 without a refusal record" >&2; exit 1; }
    cp "$err" "$out.log"
    mv "$rec" "$out" || exit 1
    prog=$(sed -n 's/^program = //p' "$out") premise=$(sed -n 's/^premise = //p' "$out")
    echo "[refused] $out: $prog ($premise)" >&2
    exit 0 ;;
esac
cat "$err" >&2
exit $rc

#!/usr/bin/env bash
# hyprun.sh OUT PROGRAM ARGS...: runs one stage of a hypothesis run (the
# ES_RUN prefix of the pipeline rules, set by paper/paper.mk for the runs in
# data/claims/<hypothesis>/). A stage that refuses the configuration on a
# premise of the model (exit 2 with the weak-coupling, overlap or pole-crossing
# message) leaves a refusal record at OUT instead of failing the build:
#   # elastosync refusal record / program = ... / message = ... / command = ...
# written to a temporary file and renamed, like every output. bin/claims
# shows the claims that read it as "refused (premise)". Any other failure,
# and bad input, fails as before. The stage's warnings are kept in OUT.log.
set -u
out=$1
shift
err=$(mktemp "${TMPDIR:-/tmp}/hyprun.XXXXXX")
trap 'rm -f "$err" "$out.refusal.$$"' EXIT
"$@" 2> "$err"
rc=$?
premise='weak-coupling premise fails|cells overlap|the poles of a cell would cross|singular compliance matrix'
if [ $rc -eq 0 ]; then
  if [ -s "$err" ]; then cp "$err" "$out.log"; else rm -f "$out.log"; fi
  exit 0
fi
# a run that diverges (exit 1, state not finite) after its own warning that the
# premise fails (bin/dns only warns) is recorded the same way, saying so
diverged=
if [ $rc -eq 1 ] && grep -q "state is not finite" "$err" && grep -Eq "$premise" "$err"; then diverged=1; fi
if { [ $rc -eq 2 ] || [ -n "$diverged" ]; } && grep -Eq "$premise" "$err"; then
  prog=$(basename "$1")
  msg=$(grep -E "$premise" "$err" | head -1 | sed -e "s/^$prog: error: //" -e "s/^$prog: warning: //")
  [ -z "$diverged" ] || msg="the run diverged ($(grep "state is not finite" "$err" | head -1 | sed "s/^$prog: error: //")) where $msg"
  { echo "# elastosync refusal record"
    echo "program = $prog"
    echo "message = $msg"
    echo "command = $*"; } > "$out.refusal.$$" && mv "$out.refusal.$$" "$out" || exit 1
  echo "[refused] $out: $prog: $msg" >&2
  exit 0
fi
cat "$err" >&2
exit $rc

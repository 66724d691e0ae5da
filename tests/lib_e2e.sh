# Sourced by the end-to-end scripts (not run by itself): a scratch
# directory (kept when KEEP is set), the "ok N - ..." / "not ok N - ..."
# lines the runner counts, the two forms of a check, small value helpers and
# the one bad-input check every stage shares.
tmp=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$tmp"' EXIT
n=0
ok() { n=$((n + 1)); echo "ok $n - $*"; }
nok() { n=$((n + 1)); echo "not ok $n - $*"; }
# check EXPR WHAT: ok WHAT if the shell expression EXPR (eval'd) succeeds.
check() { if eval "$1"; then ok "$2"; else nok "$2"; fi; }
# check_run WHAT COMMAND ARGS...: ok WHAT if COMMAND ARGS succeeds.
check_run() { local what=$1; shift; if "$@"; then ok "$what"; else nok "$what"; fi; }
# need PROGRAM...: stops with one "not ok" unless every PROGRAM is built.
need() {
  local p
  for p in "$@"; do [ -x "$p" ] || { nok "$p is not built"; exit 1; }; done
}
val() { sed -n "s/^$1 = //p" "$2"; }
# |a - b| <= tol * |b|
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; exit !(a != "" && d <= t * m) }'; }
# a <= b, both given
le() { awk -v a="$1" -v b="$2" 'BEGIN { exit !(a != "" && b != "" && a + 0 <= b + 0) }'; }

# bad_input NAME WORD REFERENCE PROGRAM ARGS...: PROGRAM ARGS must exit 2
# (WANT_RC=3: a premise of the model refused, doc/exit-status.md) with a message containing WORD, print nothing on stdout, create no output
# file and no temporary file, and leave an existing output (a copy of
# REFERENCE) byte-identical.
bad_input() {
  local name=$1 word=$2 ref=$3 prog=$4 err left
  shift 4
  # (bash builtins where they serve: the stage tests run this ~80 times)
  [ ! -e "$tmp/new.h5" ] || rm -f "$tmp/new.h5"
  "$prog" "$@" -o "$tmp/new.h5" > "$tmp/bout" 2> "$tmp/berr"
  local rc=$? want=${WANT_RC:-2}
  if [ "$rc" -eq "$want" ]; then ok "$name: exit status $want"; else nok "$name: exit status $want (got $rc)"; fi
  IFS= read -r -d '' err < "$tmp/berr"
  if [[ $err == *"$word"* ]]; then ok "$name: message names $word"
  else nok "$name: message names $word (got: ${err:0:300})"; fi
  if [ ! -e "$tmp/new.h5" ]; then ok "$name: no output file"; else nok "$name: no output file"; fi
  if [ ! -s "$tmp/bout" ]; then ok "$name: nothing on stdout"; else nok "$name: nothing on stdout"; fi
  cp "$ref" "$tmp/keep.h5"
  "$prog" "$@" -o "$tmp/keep.h5" > /dev/null 2>&1
  if cmp -s "$ref" "$tmp/keep.h5"; then ok "$name: existing output left byte-identical"
  else nok "$name: existing output left byte-identical"; fi
  left=$(shopt -s nullglob; echo "$tmp"/.new.h5.tmp.* "$tmp"/.keep.h5.tmp.*)
  if [ -z "$left" ]; then ok "$name: no temporary file left"
  else nok "$name: no temporary file left"; fi
}

# bad_option OPTION ARGS...: bad_input "bad input 'ARGS'" for $BIN ARGS, whose
# message must name OPTION, against an existing output that is a small text
# file (only its bytes must survive).
bad_option() {
  local name=$1
  shift
  [ -e "$tmp/keep.ref" ] || echo "precious" > "$tmp/keep.ref"
  bad_input "bad input '$*'" "$name" "$tmp/keep.ref" "$BIN" "$@"
}

# bad_shared_options: bad_option for bad values of the options every stage
# shares (sigma, E and nu out of range, an infinite d, an angle that is no
# number) and for an unknown option.
bad_shared_options() {
  bad_option --sigma --sigma 0
  bad_option --sigma --sigma -1
  bad_option --E --E 0
  bad_option --nu --nu 0.6
  bad_option --nu --nu -1
  bad_option --nu --nu nan
  bad_option --d --d inf
  bad_option --theta1 --theta1 abc
  bad_option --foo --foo
}

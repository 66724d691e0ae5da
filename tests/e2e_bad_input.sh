#!/usr/bin/env bash
# The bad-input catalogue: every stage and the parameter file, given bad
# numbers, bad lengths, overlapping cells, out-of-range nu and mu, grids too
# big for memory, unknown or duplicated options and keys, bad input files and
# bad output paths. Each case (one "ok" line) checks:
#   - the exit status: 2 for bad input (usage), 1 for a runtime failure;
#   - exactly one line on stderr, naming the option/key/file and what was
#     expected (the words listed with the case), and no internal function
#     name (es_...:, which only the ES_DEBUG=1 trace shows);
#   - nothing on stdout, no output file, no temporary file left;
#   - an existing output at that path is left byte-identical (md5sum).
set -u
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
tmp=$(mktemp -d)
trap 'chmod -R u+w "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT
ncase=0
ok() { echo "ok - $*"; }
nok() { echo "not ok - $*"; }

for s in greens compliance limitcycle prc gamma dns statemap decay; do
  [ -x "bin/$s" ] || { nok "bin/$s is not built"; exit 1; }
done
schema_tool=$BUILD/tests/test_h5_schema
[ -x "$schema_tool" ] || { nok "$schema_tool is not built"; exit 1; }

# ---- good outputs of every stage (small grids), the files to protect --------
g=$tmp/good
mkdir -p "$g"
bin/limitcycle -q -n 64 -o "$g/limitcycle.h5" > /dev/null &&
  bin/prc -q -i "$g/limitcycle.h5" -o "$g/prc.h5" > /dev/null &&
  bin/greens -q -o "$g/greens.h5" > /dev/null &&
  bin/compliance -q -o "$g/compliance.h5" > /dev/null &&
  bin/gamma -q -i "$g/prc.h5" -o "$g/gamma.h5" > /dev/null &&
  bin/dns -q -i "$g/prc.h5" --tmax 200 -o "$g/dns.h5" > /dev/null &&
  bin/statemap -q -i "$g/prc.h5" --n-theta1 3 --n-theta2 5 -o "$g/statemap.h5" > /dev/null &&
  bin/decay -q -i "$g/prc.h5" --n-d 3 -o "$g/decay.h5" > /dev/null ||
  { nok "the good outputs could not be made"; exit 1; }

# ---- bad input files -----------------------------------------------------------
echo "T0 = 6.66" > "$tmp/text.h5"
: > "$tmp/empty.h5"
head -c 3000 "$g/prc.h5" > "$tmp/trunc.h5"
"$schema_tool" --write "$tmp/newer_prc.h5" prc 99 &&
  "$schema_tool" --write "$tmp/newer_lc.h5" limitcycle 2 ||
  { nok "files of a newer schema version could not be made"; exit 1; }
# the same content in the HDF5 format without metadata checksums (h5repack
# writes the earliest format), as an older build or another program would
h5repack "$g/limitcycle.h5" "$tmp/old_format.h5" || { nok "h5repack failed"; exit 1; }
mkdir "$tmp/adir"
echo "not a directory" > "$tmp/afile"

# ---- bad parameter files -----------------------------------------------------------
printf 'mu = 2\nbogus = 1\n' > "$tmp/unknown.conf"
printf 'd = 50\nl = 20\nd = 60\n' > "$tmp/dup.conf"
printf 'mu 2\n' > "$tmp/noeq.conf"
printf '# comment\nnu = abc\n' > "$tmp/garbage.conf"
printf 'mu = \n' > "$tmp/emptyval.conf"
printf 'help = 1\n' > "$tmp/action.conf"
printf 'params = %s\n' "$tmp/dup.conf" > "$tmp/nested.conf"
printf 'sigma = 1e999\n' > "$tmp/overflow.conf"
printf 'nu = 0.3\nmu\0 = 2\n' > "$tmp/nul.conf"
printf '\xef\xbb\xbfmu = 2\n' > "$tmp/bom.conf"

# Runtime failures: memory is limited so that an allocation fails. With the
# sanitizers (check-asan) a limit on the address space breaks ASan itself, so
# its allocator is told to fail large requests instead.
asan=0
ldd bin/statemap 2>/dev/null | grep -q libasan && asan=1
run_limited() {
  if [ "$asan" = 1 ]; then
    ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}allocator_may_return_null=1:max_allocation_size_mb=5" "$@"
  else
    # one thread: each OpenMP thread reserves a stack in the address space
    (ulimit -v 80000; OMP_NUM_THREADS=1 exec "$@")
  fi
}

# The checks below use bash builtins only (read, [[ ]], globs): a case then
# costs the two program runs, a cp and a cmp, not a dozen small processes.
shopt -s nullglob
tmpfiles() { local f=("$1"/*.tmp.* "$1"/.*.tmp.*); [ ${#f[@]} -gt 0 ]; }
slurp() { local -n into=$1; into=; IFS= read -r -d '' into < "$2"; } # whole file
# the message may name no internal function (the ES_DEBUG=1 trace does)
fn_re='es_[a-z_]*:|(^|[^/.a-z_])es_[a-z_]+([^a-z_.]|$)'

# judge RC WANT WORD...: appends to $why what is wrong with the run whose
# stderr is $tmp/err and stdout $tmp/out: the exit status, one line on
# stderr, each WORD in it, no function name, nothing on stdout.
judge() {
  local rc=$1 want=$2 err out nl; shift 2
  slurp err "$tmp/err"; slurp out "$tmp/out"
  [ "$rc" -eq "$want" ] || why+=" exit status $rc, expected $want;"
  nl=${err//[!$'\n']/}
  [ ${#nl} -eq 1 ] || why+=" ${#nl} lines on stderr, expected one;"
  local w
  for w in "$@"; do [[ $err == *"$w"* ]] || why+=" message lacks '$w';"; done
  [[ $err =~ $fn_re ]] && why+=" message shows a function name;"
  [ -n "$out" ] && why+=" stdout not empty;"
  tmpfiles "$tmp" && why+=" temporary file left;"
}
# report PROG NAME RC: the case's one line
report() {
  local err; slurp err "$tmp/err"
  ncase=$((ncase + 1))
  if [ -z "$why" ]; then ok "$1: $2: exit $3, '${err:0:150}'"
  else nok "$1: $2:$why stderr: ${err:0:300}"; fi
}
# words NAME... -- : the expected words before "--" into $words, $skip = count
split_words() {
  words=(); skip=0
  while [ "$1" != "--" ]; do words+=("$1"); shift; skip=$((skip + 1)); done
  skip=$((skip + 1))
}

# case NAME STATUS WORD... -- PROG ARGS...
# Runs PROG -o NEW ARGS (-o first, so that a missing option value is not
# filled by it) and then PROG -o KEEP ARGS on a copy of PROG's good output.
case_() {
  local name=$1 want=$2; shift 2
  local words skip; split_words "$@"; shift "$skip"
  local prog=$1; shift
  local why="" rc run=()
  [ "${LIMITED:-0}" = 1 ] && run=(run_limited)
  rm -f "$tmp/new.h5"
  "${run[@]}" "bin/$prog" -o "$tmp/new.h5" "$@" > "$tmp/out" 2> "$tmp/err"
  rc=$?
  judge "$rc" "$want" "${words[@]}"
  [ -e "$tmp/new.h5" ] && why+=" output file created;"
  cp "$g/$prog.h5" "$tmp/keep.h5"
  "${run[@]}" "bin/$prog" -o "$tmp/keep.h5" "$@" > /dev/null 2>&1
  cmp -s "$g/$prog.h5" "$tmp/keep.h5" || why+=" existing output changed;"
  tmpfiles "$tmp" && why+=" temporary file left;"
  report "$prog" "$name" "$rc"
}

# out_case NAME STATUS OUTPUT WORD... -- PROG ARGS...: a bad -o path itself.
out_case() {
  local name=$1 want=$2 out=$3; shift 3
  local words skip; split_words "$@"; shift "$skip"
  local prog=$1; shift
  local why="" rc
  "bin/$prog" -o "$out" "$@" > "$tmp/out" 2> "$tmp/err"
  rc=$?
  judge "$rc" "$want" "${words[@]}"
  [ -f "$out" ] && why+=" output file created;"
  report "$prog" "$name" "$rc"
}

p=$g/prc.h5
# ---- numbers: NaN, inf, empty, garbage, overflow -----------------------------
case_ "--sigma nan" 2 "--sigma" "finite" -- greens --sigma nan
case_ "--d inf" 2 "--d" "finite" -- compliance --d inf
case_ "--mu empty" 2 "--mu" "empty value" -- limitcycle --mu ""
case_ "--rtol 1e-12x" 2 "--rtol" "trailing garbage" -- prc --rtol 1e-12x
case_ "--E abc" 2 "--E" "not a number" -- gamma -i "$p" --E abc
case_ "--theta1 90degrees" 2 "--theta1" "deg" -- compliance --theta1 90degrees
case_ "-n 12.5" 2 "-n" "not an integer" -- limitcycle -n 12.5
case_ "--n-theta1 1e99" 2 "--n-theta1" "not an integer" -- statemap -i "$p" --n-theta1 1e99
case_ "--n-d 99999999999" 2 "--n-d" "out of range" -- decay -i "$p" --n-d 99999999999
case_ "--d 0x32 (hexadecimal)" 2 "--d" "decimal" -- compliance --d 0x32
case_ "--sigma infinity" 2 "--sigma" "finite" -- greens --sigma infinity
case_ "--coupling-scale 1e-310 (subnormal)" 2 "--coupling-scale" "subnormal" -- gamma -i "$p" --coupling-scale 1e-310
case_ "--coupling-scale 0" 2 "--coupling-scale: 0 means no coupling" -- gamma -i "$p" --coupling-scale 0
# ---- lengths, ranges ------------------------------------------------------------
case_ "--l -20" 2 "--l" "positive" -- gamma -i "$p" --l -20
case_ "--sigma 0" 2 "--sigma" "positive" -- dns -i "$p" --sigma 0
case_ "--d 0" 2 "--d" "positive" -- compliance --d 0
case_ "--x1 25 beyond l" 2 "--x1" "smaller than l" -- compliance --x1 25
case_ "--nu 0.6" 2 "--nu" "(-1, 0.5]" -- statemap -i "$p" --nu 0.6
case_ "--nu -1" 2 "--nu" "(-1, 0.5]" -- decay -i "$p" --nu -1
case_ "--mu 0" 2 "--mu" "positive" -- limitcycle --mu 0
case_ "--mu -1" 2 "--mu" "positive" -- gamma -i "$p" --mu -1
case_ "--dt 0" 2 "--dt" "positive" -- dns -i "$p" --dt 0
case_ "--dt above T0/4" 2 "--dt" "T0/4" -- dns -i "$p" --dt 3
case_ "--tmax -5" 2 "--tmax" "positive" -- dns -i "$p" --tmax -5
case_ "--d-max below --d-min" 2 "--d-max" "--d-min" -- decay -i "$p" --d-min 80 --d-max 50
case_ "--n-d 1" 2 "--n-d" "[2, 1000000]" -- decay -i "$p" --n-d 1
case_ "--d-max 50.0000000001, just above --d-min 50" 2 "--d-max" "--d-min" "resolved" -- decay -i "$p" --n-d 2 --d-min 50 --d-max 50.0000000001
case_ "--d-max 50.000001, just above --d-min 50" 2 "--d-max" "factor 1.001" -- decay -i "$p" --n-d 2 --d-min 50 --d-max 50.000001
case_ "--n-d 1000000 on [50, 51]" 2 "--n-d" "noise" -- decay -i "$p" --n-d 1000000 --d-min 50 --d-max 51
case_ "--cheb 0" 2 "--cheb" "[1, 64]" -- gamma -i "$p" --cheb 0
case_ "--rtol 1" 2 "--rtol" "[1e-15, 1e-2]" -- limitcycle --rtol 1
case_ "--at 1e110,0 (the kernel underflows)" 2 "--at" "computable range" "1e+50 sigma" -- greens --at 1e110,0
case_ "--at 0,-1e155 (r^2 overflows)" 2 "--at" "computable range" -- greens --at 0,-1e155
case_ "--d 1e155" 2 "--d" "computable range" -- compliance --d 1e155
case_ "--d-over-l 1e60" 2 "--d" "computable range" -- gamma -i "$p" --d-over-l 1e60
case_ "--d-max 1e155" 2 "--d-max" "computable range" -- decay -i "$p" --d-max 1e155
# ---- the layer (--thickness, --base) ---------------------------------------------
case_ "--thickness 0" 2 "--thickness" "inf (the half-space)" -- compliance --thickness 0
case_ "--thickness -20" 2 "--thickness" "0.05 sigma" -- gamma -i "$p" --thickness -20
case_ "--thickness nan" 2 "--thickness" "finite" -- greens --thickness nan
case_ "--thickness 0.1 (below 0.05 sigma)" 2 "--thickness" "0.05 sigma" -- compliance --thickness 0.1
case_ "--base without --thickness" 2 "--base" "finite --thickness" -- compliance --base free-slip
case_ "--base glued" 2 "--base" "no-slip nor free-slip" -- gamma -i "$p" --thickness 20 --base glued
case_ "--thickness beyond the layer kernel's range" 2 "--thickness" "range" -- compliance --thickness 20 --d 5e4
case_ "--model far-field on a layer" 2 "--model" "far-field" -- gamma -i "$p" --thickness 20 --model far-field
case_ "--thickness on limitcycle" 2 "--thickness" "no effect" -- limitcycle --thickness 20
# ---- overlapping cells ------------------------------------------------------------
case_ "overlapping cells, --d 10" 3 "--d" "overlap" -- compliance --d 10
case_ "overlapping cells, --d-over-l 0.5" 3 "overlap" "2 sigma" -- gamma -i "$p" --d-over-l 0.5
case_ "overlapping cells, scene B at --d 25" 3 "--d" "overlap" -- dns -i "$p" --scene B --d 25
case_ "overlapping at theta = 0, --d 20" 3 "overlap" -- statemap -i "$p" --d 20
# (the message says --d: the range was --d-min; es_decay names the wrong option)
case_ "overlapping cells in scene B at --d-min 25" 3 "overlap" "d = 25" -- decay -i "$p" --d-min 25 --d-max 60 --n-d 3
# ---- huge grids: refused before allocating, with the size needed -------------
case_ "10^10-cell state map" 2 "--n-theta1 x --n-theta2" "MB" -- statemap -i "$p" --n-theta1 100000 --n-theta2 100000
case_ "-n 2^30 phase points" 2 "-n/--n" "1048576" "MB" -- limitcycle -n 1073741824
case_ "10^12 DNS steps" 2 "--tmax/--dt" "1e10" -- dns -i "$p" --tmax 1e9 --dt 1e-3
LIMITED=1 case_ "9e6-cell map in 80 MB (runtime)" 1 "out of memory" "9000000" -- statemap -i "$p" --n-theta1 3000 --n-theta2 3000
LIMITED=1 case_ "10^6 distances in 80 MB (runtime)" 1 "out of memory" "1000000" -- decay -i "$p" --n-d 1000000
# ---- options ------------------------------------------------------------------------
case_ "unknown option --bogus" 2 "--bogus" "unknown option" -- statemap --bogus 1
case_ "option of another stage (-n for greens)" 2 "-n" "unknown option" -- greens -n 64
case_ "stray argument" 2 "unexpected argument 'extra'" -- compliance extra
case_ "option without its value" 2 "--mu" "needs a value" -- limitcycle --mu
case_ "--method bogus" 2 "--method" "adjoint|direct" -- prc --method bogus
case_ "--geometry liquid" 2 "--geometry" "dynamic" -- gamma -i "$p" --geometry liquid
case_ "--scene D" 2 "--scene" "A, B, C" -- dns -i "$p" --scene D
case_ "--compliance table" 2 "--compliance" "'exact' nor 'chebyshev'" -- dns -i "$p" --compliance table
case_ "--compliance chebyshev, frozen" 2 "--compliance chebyshev" "frozen" -- dns -i "$p" --compliance chebyshev --geometry frozen
case_ "--compliance for gamma (a dns option)" 2 "unknown option '--compliance'" -- gamma -i "$p" --compliance exact
case_ "--d and --d-over-l" 2 "--d" "--d-over-l" -- compliance --d 50 --d-over-l 2.5
case_ "--at 1 (no Y)" 2 "--at" "X,Y" -- greens --at 1
case_ "--quiet=maybe (a flag given a value)" 2 "--quiet" "takes no value" -- greens --quiet=maybe
case_ "--d given twice" 2 "--d" "given twice" -- compliance --d 50 --d 60
case_ "-o given twice" 2 "-o/--output" "given twice" -- greens -o "$tmp/other.h5"
case_ "--scene given twice" 2 "--scene" "given twice" -- dns -i "$p" --scene A --scene B
case_ "--d-ov (an abbreviation)" 2 "--d-ov" "not abbreviated" -- gamma -i "$p" --d-ov 2
case_ "--sig=4 (an abbreviation)" 2 "--sig" "--sigma" -- greens --sig=4
# ---- the parameter file ---------------------------------------------------------
case_ "--params missing file" 2 "--params" "$tmp/none.conf" -- limitcycle --params "$tmp/none.conf"
case_ "params: unknown key" 2 "$tmp/unknown.conf:2" "unknown key 'bogus'" -- prc --params "$tmp/unknown.conf"
case_ "params: duplicated key" 2 "$tmp/dup.conf:3" "'d' given twice" "line 1" -- compliance --params "$tmp/dup.conf"
case_ "params: line without =" 2 "$tmp/noeq.conf:1" "key = value" -- gamma -i "$p" --params "$tmp/noeq.conf"
case_ "params: garbage number" 2 "$tmp/garbage.conf:2" "--nu" "not a number" -- statemap -i "$p" --params "$tmp/garbage.conf"
case_ "params: empty value" 2 "$tmp/emptyval.conf:1" "--mu" "empty" -- limitcycle --params "$tmp/emptyval.conf"
case_ "params: an action as key" 2 "$tmp/action.conf:1" "'help'" -- decay -i "$p" --params "$tmp/action.conf"
case_ "params: nested params key" 2 "$tmp/nested.conf:1" "'params'" -- dns -i "$p" --params "$tmp/nested.conf"
case_ "params: overflowing number" 2 "$tmp/overflow.conf:1" "--sigma" "finite" -- greens --params "$tmp/overflow.conf"
case_ "params: a directory" 2 "--params" "$tmp/adir" -- prc --params "$tmp/adir"
case_ "--params twice, the first missing" 2 "--params" "$tmp/none.conf" "cannot read" -- prc --params "$tmp/none.conf" --params "$tmp/dup.conf"
case_ "--params empty" 2 "--params" "empty" -- limitcycle --params ""
case_ "params: a NUL byte" 2 "$tmp/nul.conf:2" "NUL byte" -- limitcycle --params "$tmp/nul.conf"
case_ "params: a UTF-8 byte-order mark" 2 "$tmp/bom.conf:1" "byte-order mark" -- limitcycle --params "$tmp/bom.conf"
# ---- input files ------------------------------------------------------------------
case_ "-i missing file" 2 "-i/--input" "$tmp/none.h5" -- prc -i "$tmp/none.h5"
case_ "-i text file" 2 "$tmp/text.h5" "not an HDF5 file" -- gamma -i "$tmp/text.h5"
case_ "-i empty file" 2 "$tmp/empty.h5" "not an HDF5 file" -- decay -i "$tmp/empty.h5"
case_ "-i truncated HDF5" 2 "$tmp/trunc.h5" "truncated" -- dns -i "$tmp/trunc.h5"
case_ "-i a directory" 2 "$tmp/adir" "directory" -- statemap -i "$tmp/adir"
case_ "-i a pipe (process substitution)" 2 "-i/--input" "not a regular file" -- gamma -i <(cat "$p")
case_ "-i a device" 2 "-i/--input" "/dev/zero" "not a regular file" -- prc -i /dev/zero
case_ "-i output of another stage (limitcycle for statemap)" 2 "bin/limitcycle" "bin/prc" -- statemap -i "$g/limitcycle.h5"
case_ "-i output of another stage (prc for prc)" 2 "bin/prc" "bin/limitcycle" -- prc -i "$p"
case_ "-i output of another stage (greens for gamma)" 2 "bin/greens" "bin/prc" -- gamma -i "$g/greens.h5"
case_ "-i newer schema version (prc, 99)" 2 "$tmp/newer_prc.h5" "schema version 99" "bin/prc" -- decay -i "$tmp/newer_prc.h5"
case_ "-i newer schema version (limitcycle, 2)" 2 "schema version 2" "bin/limitcycle" -- prc -i "$tmp/newer_lc.h5"
case_ "-i HDF5 without metadata checksums (h5repack)" 2 "$tmp/old_format.h5" "without checksums" "bin/limitcycle" -- prc -i "$tmp/old_format.h5"
# ---- output paths ------------------------------------------------------------------
out_case "-o in a missing directory" 2 "$tmp/missing/out.h5" "$tmp/missing/out.h5" "directory" -- limitcycle
out_case "-o under a regular file" 2 "$tmp/afile/out.h5" "$tmp/afile/out.h5" -- prc -i "$g/limitcycle.h5"
out_case "-o a directory" 2 "$tmp/adir" "$tmp/adir" "is a directory" -- greens
long=$tmp/$(printf 'x%.0s' $(seq 1 4200)).h5
out_case "-o path longer than PATH_MAX" 2 "$long" "--output" "too long" "PATH_MAX" -- compliance
if [ "$(id -u)" -ne 0 ]; then
  mkdir "$tmp/ro" && chmod 555 "$tmp/ro"
  out_case "-o in a read-only directory" 2 "$tmp/ro/out.h5" "$tmp/ro/out.h5" "read-only" -- statemap -i "$p" --n-theta1 3 --n-theta2 5
else
  # root may write anywhere on disk; /proc refuses new files even to root
  out_case "-o in a read-only directory (/proc, as root)" 2 "/proc/es_out.h5" "/proc/es_out.h5" "read-only" -- statemap -i "$p" --n-theta1 3 --n-theta2 5
fi

# ---- hostile input: other programs, and inputs that point elsewhere or never end --
# gen_case NAME STATUS PROTECT WORD... -- PROG ARGS...: PROG ARGS as given (no
# -o added), judged as above, within 20 s (a FIFO must not block); PROTECT
# (a file, or -) is left byte-identical.
gen_case() {
  local name=$1 want=$2 keep=$3; shift 3
  local words skip; split_words "$@"; shift "$skip"
  local prog=$1; shift
  local why="" rc sum=""
  [ "$keep" != - ] && sum=$(md5sum < "$keep")
  timeout 20 "bin/$prog" "$@" > "$tmp/out" 2> "$tmp/err" < /dev/null
  rc=$?
  [ $rc -eq 124 ] && why+=" still running after 20 s (killed);"
  judge "$rc" "$want" "${words[@]}"
  [ "$keep" != - ] && [ "$(md5sum < "$keep")" != "$sum" ] && why+=" $keep changed;"
  tmpfiles "$h" && why+=" temporary file left;"
  report "$prog" "$name" "$rc"
}
h=$tmp/h
mkdir "$h"
cp "$g/gamma.h5" "$h/gamma.h5"
printf 'file z = gamma gamma.h5\n[x]\nclaim = c\npaper = p\ncriterion = true\nvalue = z@dGamma\n' > "$h/L.conf"
ln -s L.conf "$h/L.link"
ln "$h/L.conf" "$h/L.hard"
printf 'file z = gamma fifo.h5\n[x]\nclaim = c\npaper = p\ncriterion = true\nvalue = z@dGamma\n' > "$h/Lfifo.conf"
mkfifo "$h/fifo" "$h/fifo.h5"
mkdir "$h/rec"
printf 'dGamma\n1e-4\n' > "$h/rec/g.csv"
printf 'g g.csv#dGamma gamma:gamma.h5@dGamma rtol=1e-6 atol=0\n' > "$h/M"
cp tests/params-small/fig1.conf "$h/p.h5" # tradeoff's -o must end in .h5
head -c 2000000 /dev/zero | tr '\0' '#' > "$h/big.conf"
for k in external:/etc/passwd elink:$g/limitcycle.h5 vds:$g/limitcycle.h5; do
  "$schema_tool" --write-hostile "$h/${k%%:*}.h5" "${k%%:*}" "${k#*:}" ||
    { nok "the HDF5 file with $k could not be made"; exit 1; }
done
# F1: an output that is an input (itself, a symbolic or a hard link) is refused by every writer
C=(-q --data "$h")
gen_case "-o the ledger itself" 2 "$h/L.conf" "-o" "$h/L.conf" "destroy the input" -- claims "${C[@]}" -o "$h/L.conf" "$h/L.conf"
gen_case "--tsv a symbolic link to the ledger" 2 "$h/L.conf" "--tsv" "destroy the input" -- claims "${C[@]}" --tsv "$h/L.link" "$h/L.conf"
gen_case "--tex a hard link to the ledger" 2 "$h/L.conf" "--tex" "destroy the input" -- claims "${C[@]}" --tex "$h/L.hard" "$h/L.conf"
gen_case "--numbers the ledger itself" 2 "$h/L.conf" "--numbers" "destroy the input" -- claims "${C[@]}" --numbers "$h/L.conf" "$h/L.conf"
gen_case "-o a data file the ledger reads" 2 "$h/gamma.h5" "-o" "gamma.h5" "destroy the input" -- claims "${C[@]}" -o "$h/gamma.h5" "$h/L.conf"
gen_case "-o the manifest" 2 "$h/M" "-o" "$h/M" "destroy the input" -- zcompare --record "$h/rec" --data "$h" -o "$h/M" "$h/M"
gen_case "-o a record file" 2 "$h/rec/g.csv" "-o" "g.csv" "destroy the input" -- zcompare --record "$h/rec" --data "$h" -o "$h/rec/g.csv" "$h/M"
gen_case "-o one of our data files" 2 "$h/gamma.h5" "-o" "gamma.h5" "destroy the input" -- zcompare --record "$h/rec" --data "$h" -o "$h/gamma.h5" "$h/M"
gen_case "-o its --params file" 2 "$h/p.h5" "-o/--output" "destroy the input" -- tradeoff -q --params "$h/p.h5" -o "$h/p.h5"
# F5: HDF5 that points into other files is not followed
gen_case "external raw-data storage (/etc/passwd)" 2 - "$h/external.h5" "external storage" -- h5cols "$h/external.h5" /x
gen_case "an external link" 2 - "$h/elink.h5" "external link" -- h5cols "$h/elink.h5" /x
gen_case "a virtual dataset" 2 - "$h/vds.h5" "virtual dataset" -- h5cols "$h/vds.h5" /x
# F8: what is read is bounded; F9: nothing blocks on a FIFO or reads a device forever
gen_case "--params /dev/zero" 2 - "--params" "/dev/zero" "not a regular file" -- gamma -q --params /dev/zero
gen_case "--params a file of 2 MB" 2 - "--params" "big.conf" "1048576" -- limitcycle -q --params "$h/big.conf"
gen_case "--params a FIFO" 2 - "--params" "$h/fifo" "not a regular file" -- prc -q --params "$h/fifo"
gen_case "a FIFO as the file" 2 - "$h/fifo" "not a regular file" -- h5cols "$h/fifo" /x
gen_case "a FIFO as the ledger" 2 - "ledger" "$h/fifo" "not a regular file" -- claims "${C[@]}" "$h/fifo"
gen_case "a FIFO as a data file of the ledger" 2 - "data file" "fifo.h5" "not a regular file" -- claims "${C[@]}" "$h/Lfifo.conf"
gen_case "a FIFO as the manifest" 2 - "manifest" "$h/fifo" "not a regular file" -- zcompare --record "$h/rec" "$h/fifo"
gen_case "/dev/zero as the manifest" 2 - "manifest" "/dev/zero" "not a regular file" -- zcompare --record "$h/rec" /dev/zero
# a record that cannot be read is a finding on stdout, exit 1 (zcompare's contract)
mv "$h/rec/g.csv" "$h/g.csv" && mkfifo "$h/rec/g.csv"
timeout 20 bin/zcompare --record "$h/rec" --data "$h" "$h/M" > "$tmp/out" 2> "$tmp/err" < /dev/null
rc=$? ncase=$((ncase + 1))
if [ $rc -eq 1 ] && grep -q "g: unreadable record: record: '$h/rec/g.csv' is not a regular file" "$tmp/out"; then
  ok "zcompare: a FIFO as a record file: exit 1, '$(head -1 "$tmp/out")'"
else nok "zcompare: a FIFO as a record file: exit $rc, $(head -c 300 "$tmp/out" "$tmp/err")"; fi
rm "$h/rec/g.csv" && mv "$h/g.csv" "$h/rec/g.csv"
# F11: a file name longer than NAME_MAX is bad input (exit 2), not a failed rename
longname=$h/$(printf 'y%.0s' $(seq 1 300)).h5
out_case "-o file name longer than NAME_MAX" 2 "$longname" "-o/--output" "NAME_MAX = 255" -- greens
gen_case "-o file name longer than NAME_MAX" 2 - "-o" "NAME_MAX = 255" -- claims "${C[@]}" -o "$longname.md" "$h/L.conf"
# F14: the option is named once, and the right one
gen_case "--tex /dev/full" 2 - "error: --tex: '/dev/full'" "not a regular file" -- claims "${C[@]}" --tex /dev/full "$h/L.conf"
if [ -x bin/sweep ] && ! nm "$BUILD/libelastosync-core.a" 2>/dev/null | grep -q ' U __asan_'; then
  export OMPI_MCA_pml=${OMPI_MCA_pml:-ob1} OMPI_MCA_btl=${OMPI_MCA_btl:-self,vader}
  export OMPI_MCA_osc=${OMPI_MCA_osc:-^ucx} OMPI_MCA_mtl=${OMPI_MCA_mtl:-^ofi}
  gen_case "--axis theta1=nan:1:2 (the prefix once)" 2 - "error: --axis theta1: 'nan'" "finite" -- sweep -q -o "$h/s.h5" --axis theta1=nan:1:2
  gen_case "--dphi0-list 1,x (the prefix once)" 2 - "error: --dphi0-list: 'x'" -- sweep -q -o "$h/s.h5" --method dns --axis theta1=0:1:2 --dphi0-list 1,x
  # F9: a FIFO planted as a checkpoint tile
  mkdir "$h/ck" && mkfifo "$h/ck/tile-000000.bin"
  gen_case "a FIFO as a checkpoint tile" 2 - "--checkpoint" "tile-000000.bin" "not a regular file" -- sweep -q -o "$h/s.h5" --axis theta1=0:1:2 --tile 1 --checkpoint "$h/ck"
  [ -e "$h/s.h5" ] && nok "sweep: an output was written on a refused sweep"
else
  echo "ok - # SKIP sweep cases: bin/sweep is not built (make sweep) or this is the sanitizer build"
fi

# ---- issue 24: derived quantities, options with no effect, sweep points ------
bin/noise -q -i "$p" --scene C --beat-cv 0.01 --n-d 3 -o "$g/noise.h5" > /dev/null &&
  bin/energymu -q --n-mu 1 --n-theta1 2 --n-theta2 2 -o "$g/energymu.h5" > /dev/null ||
  nok "the good noise and energymu outputs could not be made"
# F3: a noise that underflows once converted (D = 0 passed the check on the value given)
case_ "--beat-cv 1e-300 (D underflows to 0)" 2 "--beat-cv" "D = 0" "underflow" -- noise -i "$p" --scene C --beat-cv 1e-300
# F6: an option the run does not use is refused, not recorded
case_ "--mu (energymu sweeps mu)" 2 "--mu" "no effect" -- energymu --mu 3 --mu-min 1 --mu-max 2
case_ "--mu-max with --n-mu 1" 2 "--mu-max" "no effect" "--n-mu 1" -- energymu --n-mu 1 --mu-max 2
case_ "--tmax with the phase model" 2 "--tmax" "no effect" "--method phase" -- noise -i "$p" --beat-cv 0.01 --tmax 500
case_ "--tolerance without --model auto" 2 "--tolerance" "no effect" -- gamma -i "$p" --tolerance 1e-3
# F10: a premise that fails on the first grid is refused before the grid search
SECONDS=0
case_ "--mu 1000: refused before the grid search (poles cross: a premise, exit 3)" 3 "x_max" "cell length" -- gamma --mu 1000
[ "$SECONDS" -le 20 ] && ok "gamma --mu 1000 refused in ${SECONDS} s (at most 20)" ||
  nok "gamma --mu 1000 took ${SECONDS} s to be refused"
# F13: a bad colour-scale top is refused, not replaced by the file's maximum
for v in 0 nan -1; do
  why=""
  bin/h5cols --statemap-rgb --dgamma-max "$v" "$g/statemap.h5" > "$tmp/out" 2> "$tmp/err"
  rc=$?
  judge "$rc" 2 "--dgamma-max"
  report h5cols "--dgamma-max $v" "$rc"
done
# F12: a path longer than 1024 bytes (the old limit) works; PATH_MAX is named above
deep=$tmp
while [ ${#deep} -lt 1200 ]; do deep=$deep/$(printf 'd%.0s' $(seq 1 200)); done
mkdir -p "$deep" && bin/compliance -q -o "$deep/out.h5" > /dev/null && [ -f "$deep/out.h5" ] &&
  ok "-o a path of $((${#deep} + 7)) bytes is written" || nok "-o a path of ${#deep}+ bytes failed"
rm -rf "${deep:0:$((${#tmp} + 202))}"
# provenance: gamma records the parameters it used, not the whole key table
h5dump -A "$g/gamma.h5" > "$tmp/attrs" 2>&1 && grep -q 'ATTRIBUTE "sigma"' "$tmp/attrs" &&
  ! grep -qE 'ATTRIBUTE "(D|beat_cv|seed|realisations|tmax|n_theta1|at_x|mu_max)"' "$tmp/attrs" &&
  ok "gamma -o: /parameters holds what gamma used (sigma ...), none of D, beat_cv, seed, tmax, at_x ..." ||
  nok "gamma -o records parameters it does not use: $(grep -oE 'ATTRIBUTE "(D|beat_cv|seed|realisations|tmax|n_theta1|at_x|mu_max)"' "$tmp/attrs" | tr '\n' ' ')"
# F4, F11, F13: sweep axes and lists (bin/sweep is built by make sweep)
if [ -x bin/sweep ]; then
  # one run a case (an MPI start is the cost): an existing output at -o must survive
  bin/sweep -q --axis theta1=0:1:2 -o "$g/sweep.h5" > /dev/null || nok "the good sweep output could not be made"
  K=$tmp/sweep_keep.h5
  cp "$g/sweep.h5" "$K"
  sw_case() { local name=$1 want=$2; shift 2; gen_case "$name" "$want" "$K" "$@"; }
  sw_case "--axis d=-40:40:2 (a point the stage refuses)" 2 "--axis d" "-40" "positive" -- sweep -q -o "$K" --axis d=-40:40:2
  sw_case "--axis nu=0.4:0.6:3" 2 "--axis nu" "0.6" "--nu" -- sweep -q -o "$K" --axis nu=0.4:0.6:3
  sw_case "--axis coupling-scale=-1:0:2" 2 "--axis coupling-scale" "-1" -- sweep -q -o "$K" --axis coupling-scale=-1:0:2
  sw_case "--axis theta1=0:1:1" 2 "--axis theta1" "START = STOP" -- sweep -q -o "$K" --axis theta1=0:1:1
  sw_case "--axis mu=0:1:3" 2 "--axis mu" "the value 0" -- sweep -q -o "$K" --axis mu=0:1:3
  sw_case "--axis theta1 with --theta1" 2 "--theta1" "no effect" "--axis theta1" -- sweep -q -o "$K" --axis theta1=0:1:2 --theta1 0.5
  sw_case "--dphi0-list 1,,2" 2 "--dphi0-list" "empty" -- sweep -q -o "$K" --method dns --axis theta1=0:1:2 --dphi0-list 1,,2
else
  ok "# SKIP sweep cases: bin/sweep is not built (make sweep)"
fi

# ---- a broken stdout: the results are lost, so the exit status says so ---------
# stdout_case NAME REDIRECT PROG ARGS...: exit 1 and one line on stderr naming
# stdout (REDIRECT is full for /dev/full, closed for >&-)
stdout_case() {
  local name=$1 how=$2 prog=$3 rc why=""
  shift 3
  : > "$tmp/out"
  if [ "$how" = full ]; then "bin/$prog" "$@" > /dev/full 2> "$tmp/err"; rc=$?
  else "bin/$prog" "$@" >&- 2> "$tmp/err"; rc=$?; fi
  judge "$rc" 1 stdout
  # a closed fd 1 must not be reused for the output file, so none is made
  [ "$how" = closed ] && [ -e "$tmp/closed.h5" ] && why+=" output file created;"
  report "$prog" "$name" "$rc"
}
stdout_case "results to /dev/full" full greens -q --at 1,1
stdout_case "results to a closed stdout" closed gamma -q
stdout_case "--help to /dev/full" full compliance --help
stdout_case "--version to /dev/full" full decay --version
stdout_case "results and -o to a closed stdout" closed limitcycle -q -n 32 -o "$tmp/closed.h5"

# ---- not an error: an angle beyond 2 pi without a unit gets a warning -------
bin/compliance --theta1 90 > /dev/null 2> "$tmp/err" && grep -q "warning: --theta1 90 .*90deg" "$tmp/err" &&
  bin/compliance --theta1 90deg > /dev/null 2> "$tmp/err2" && ! grep -q warning "$tmp/err2" &&
  bin/compliance -q --theta1 90 > /dev/null 2> "$tmp/err3" && [ ! -s "$tmp/err3" ] &&
  ok "compliance: --theta1 90 runs (exit 0) with a warning suggesting 90deg; none for 90deg or -q" ||
  nok "compliance: --theta1 90: warning suggesting deg (got: $(head -c 300 "$tmp/err"))"

echo "# $ncase bad-input cases"
[ "$ncase" -ge 30 ] && ok "the catalogue has $ncase >= 30 cases" || nok "only $ncase cases"

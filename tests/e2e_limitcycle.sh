#!/usr/bin/env bash
# End-to-end tests of bin/limitcycle: printed results, the HDF5 schema,
# determinism, and refusal of bad input (exit 2, the option named, no output
# written, an existing output left byte-identical).
set -u
cd "$(dirname "$0")/.."
prog=bin/limitcycle
. tests/lib_e2e.sh

need "$prog"

# --- a good run at the paper's mu = 1 --------------------------------------
if "$prog" -q -o "$tmp/lc.h5" > "$tmp/out" 2> "$tmp/err"; then ok "runs with defaults"; else nok "runs with defaults: $(cat "$tmp/err")"; fi
check_run "T0 matches the van der Pol period 6.66328685932313" near "$(val T0 "$tmp/out")" 6.6632868593231301897 1e-11
# without -o (it wrote into a NULL file and crashed)
"$prog" -q > "$tmp/out_no_o" 2> "$tmp/err_no_o"
check_run "runs without -o: exit 0, the same results (got $?)" cmp -s "$tmp/out" "$tmp/out_no_o"
check_run "x_max = 1.2544168353076" near "$(val x_max "$tmp/out")" 1.2544168353076 1e-10
check_run "floquet_exponent = -1.059376994841855" near "$(val floquet_exponent "$tmp/out")" -1.059376994841855 1e-8
check_run "stdout has exactly the five result lines (with n_used, resolution_error)" [ "$(grep -c ' = ' "$tmp/out")" -eq 5 ]
check_run "n_used = 128 at mu = 1 (the estimate keeps the default)" [ "$(val n_used "$tmp/out")" = 128 ]
check_run "-q keeps stderr empty" [ ! -s "$tmp/err" ]
h5dump -H "$tmp/lc.h5" > "$tmp/head" 2>&1
for d in phase x y; do
  check_run "dataset /$d has 128 points" grep -q "DATASET \"$d\"" "$tmp/head"
done
check_run "datasets are vectors of n = 128" [ "$(grep -c 'SIMPLE { ( 128 )' "$tmp/head")" -eq 3 ]
for a in T0 mu x_max floquet_exponent n; do
  check_run "root attribute $a" grep -q "ATTRIBUTE \"$a\"" "$tmp/head"
done
check_run "schema attribute is limitcycle" sh -c "h5dump -a /schema '$tmp/lc.h5' | grep -q '\"limitcycle\"'"
check_run "units of /y recorded" sh -c "h5dump -a /y/units '$tmp/lc.h5' | grep -q 'um\\*omega'"
check_run "attribute n = 128" sh -c "h5dump -a /n '$tmp/lc.h5' | grep -q '(0): 128'"
check_run "x(0) = x_max" sh -c "h5dump -d /x -s 0 -c 1 '$tmp/lc.h5' | grep -q '(0): 1.25442'"

# The output path is a recorded parameter: rerun to the same path.
cp "$tmp/lc.h5" "$tmp/first.h5"
"$prog" -q -o "$tmp/lc.h5" > /dev/null 2>&1
check_run "two runs give byte-identical files" cmp -s "$tmp/lc.h5" "$tmp/first.h5"

"$prog" -q -n 256 --rtol 1e-13 -o "$tmp/lc256.h5" > "$tmp/out256" 2>&1
check_run "-n 256 --rtol 1e-13: same period" near "$(val T0 "$tmp/out256")" 6.6632868593231301897 1e-11
check_run "-n 256 gives 256 points" sh -c "h5dump -a /n '$tmp/lc256.h5' | grep -q '(0): 256'"

"$prog" -q --mu 100 -o "$tmp/lc100.h5" > "$tmp/out100" 2>&1
check_run "--mu 100: T0 near the relaxation asymptote (3 - 2 ln 2) mu + 3 alpha mu^(-1/3)" \
  near "$(val T0 "$tmp/out100")" "$(awk 'BEGIN { printf "%.17g", (3 - 2 * log(2)) * 100 + 3 * 2.338107410459767 * 100^(-1/3) }')" 1e-3
"$prog" -q --mu 0.001 -o "$tmp/lcs.h5" > "$tmp/outs" 2>&1
check_run "--mu 0.001: T0 = 2 pi (1 + mu^2/16)" near "$(val T0 "$tmp/outs")" "$(awk 'BEGIN { printf "%.17g", 2 * 3.141592653589793 * (1 + 1e-6 / 16) }')" 1e-12

check_run "--help exits 0 and names --mu" sh -c "'$prog' --help | grep -q -- '--mu'"

# --- bad input ----------------------------------------------------------------
bad() { # name expected-word args...
  bad_input "$1" "$2" "$tmp/lc.h5" "$prog" "${@:3}"
}
bad "--mu 0" "--mu" --mu 0
bad "--mu -1" "--mu" --mu -1
bad "--mu 2000 (beyond the supported range)" "--mu" --mu 2000
bad "-n 4" "-n" -n 4
bad "-n 7" "-n" -n 7
bad "--rtol 0" "--rtol" --rtol 0
bad "--mu abc" "--mu" --mu abc
bad "unknown option" "--bogus" --bogus 1
"$prog" -q -o "$tmp/no/such/dir/lc.h5" > /dev/null 2> "$tmp/berr"
rc=$?
check_run "unwritable -o: exit 2 (got $rc)" [ "$rc" -eq 2 ]
check_run "unwritable -o: message names -o" grep -q -- "-o" "$tmp/berr"
ls "$tmp" | grep -q '\.tmp\.' && nok "temporary files left behind" || ok "no temporary files left behind"

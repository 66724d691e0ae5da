#!/usr/bin/env bash
# End-to-end tests of bin/prc: reads bin/limitcycle's output, prints Omega0,
# the normalisation residual and Zy(0), writes the prc schema; refuses bad
# input files and options (exit 2, the file/option named, no output, an
# existing output left byte-identical).
set -u
cd "$(dirname "$0")/.."
prog=bin/prc
. tests/lib_e2e.sh

need "$prog" bin/limitcycle
bin/limitcycle -q -o "$tmp/lc.h5" > "$tmp/lcout" 2>&1 || nok "bin/limitcycle failed"
# without -o (it wrote into a NULL file and crashed)
"$prog" -q --method direct > /dev/null 2> "$tmp/err_no_o" && ok "runs without -o" ||
  nok "runs without -o: $(head -c 200 "$tmp/err_no_o")"
xmax=$(val x_max "$tmp/lcout")

# --- adjoint (default) --------------------------------------------------------
if "$prog" -q -i "$tmp/lc.h5" -o "$tmp/prc.h5" > "$tmp/out" 2> "$tmp/err"; then ok "runs on the limit cycle file"; else nok "runs: $(cat "$tmp/err")"; fi
om=$(val Omega0 "$tmp/out")
check_run "Omega0 = 2 pi/T0" near "$om" "$(awk 'BEGIN { printf "%.17g", 2 * 3.141592653589793 / 6.6632868593231301897 }')" 1e-11
check_run "normalization_residual <= 1e-10" le "$(val normalization_residual "$tmp/out")" 1e-10
check_run "Zy0 = -Omega0/x_max" near "$(val Zy0 "$tmp/out")" "$(awk -v o="$om" -v x="$xmax" 'BEGIN { printf "%.17g", -o / x }')" 1e-10
check_run "stdout has exactly the five result lines (with n_used, resolution_error)" [ "$(grep -c ' = ' "$tmp/out")" -eq 5 ]
h5dump -H "$tmp/prc.h5" > "$tmp/head" 2>&1
for d in phase x y Zx Zy; do check_run "dataset /$d" grep -q "DATASET \"$d\"" "$tmp/head"; done
check_run "datasets are vectors of n = 128" [ "$(grep -c 'SIMPLE { ( 128 )' "$tmp/head")" -eq 5 ]
for a in T0 mu Omega0 x_max floquet_exponent n normalization_residual method; do
  check_run "root attribute $a" grep -q "ATTRIBUTE \"$a\"" "$tmp/head"
done
check_run "schema attribute is prc" sh -c "h5dump -a /schema '$tmp/prc.h5' | grep -q '\"prc\"'"
check_run "method attribute is adjoint" sh -c "h5dump -a /method '$tmp/prc.h5' | grep -q '\"adjoint\"'"
check_run "/x of the cycle copied unchanged" sh -c "h5dump -d /x '$tmp/lc.h5' | grep '(' > '$tmp/x1'; h5dump -d /x '$tmp/prc.h5' | grep '(' > '$tmp/x2'; cmp -s '$tmp/x1' '$tmp/x2'"

cp "$tmp/prc.h5" "$tmp/first.h5"
"$prog" -q -i "$tmp/lc.h5" -o "$tmp/prc.h5" > /dev/null 2>&1
check_run "two runs give byte-identical files" cmp -s "$tmp/prc.h5" "$tmp/first.h5"

# --- without -i: computes the cycle itself -----------------------------------
"$prog" -q -o "$tmp/self.h5" > "$tmp/sout" 2>&1
check_run "without -i: same Omega0" [ "$(val Omega0 "$tmp/sout")" = "$om" ]
check_run "without -i: same Zy0" [ "$(val Zy0 "$tmp/sout")" = "$(val Zy0 "$tmp/out")" ]
"$prog" -q --mu 3 -n 64 -o "$tmp/mu3.h5" > "$tmp/mu3" 2>&1
check_run "without -i, --mu 3 -n 64: residual <= 1e-10" le "$(val normalization_residual "$tmp/mu3")" 1e-10
check_run "without -i, -n 64 gives 64 points" sh -c "h5dump -a /n '$tmp/mu3.h5' | grep -q '(0): 64'"

# --- direct method --------------------------------------------------------------
"$prog" -q -i "$tmp/lc.h5" --method direct -o "$tmp/direct.h5" > "$tmp/dout" 2>&1
check_run "--method direct: Zy0 agrees with the adjoint to 1e-7" near "$(val Zy0 "$tmp/dout")" "$(val Zy0 "$tmp/out")" 1e-7
check_run "--method direct: residual <= 1e-6 (kick error O(eps^2))" le "$(val normalization_residual "$tmp/dout")" 1e-6
check_run "--method direct recorded" sh -c "h5dump -a /method '$tmp/direct.h5' | grep -q '\"direct\"'"

# --- bad input ----------------------------------------------------------------
echo "T0 = 6.66" > "$tmp/text.h5"
head -c 1000 "$tmp/lc.h5" > "$tmp/trunc.h5"
bad() { # name expected-word args...
  bad_input "$1" "$2" "$tmp/first.h5" "$prog" "${@:3}"
}
bad "missing input file" "$tmp/none.h5" -i "$tmp/none.h5"
bad "text file as input" "not an HDF5 file" -i "$tmp/text.h5"
bad "truncated HDF5 input" "$tmp/trunc.h5" -i "$tmp/trunc.h5"
bad "prc output as input" "bin/limitcycle" -i "$tmp/prc.h5"
bad "--mu 0" "--mu" --mu 0
bad "--mu -2" "--mu" --mu -2
bad "-n 4" "-n" -n 4
bad "--method bogus" "--method" -i "$tmp/lc.h5" --method bogus
check_run "missing input: message names -i" sh -c "'$prog' -i '$tmp/none.h5' -o '$tmp/new.h5' 2>&1 | grep -q -- '-i/--input'"
ls "$tmp" | grep -q '\.tmp\.' && nok "temporary files left behind" || ok "no temporary files left behind"

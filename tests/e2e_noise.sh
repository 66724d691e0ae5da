#!/usr/bin/env bash
# End-to-end tests of bin/noise: the phase model's R, cos_mean, slip rate and
# the D <-> beat-CV conversion both ways; the sinusoid-free checks that need
# no oracle (R in [0, 1], |cos_mean| <= R, the sign of cos_mean by scene);
# the HDF5 datasets; a Langevin ensemble (same bytes at 1 and 2 threads,
# another seed differs); the free-cell calibration; bad input (exit 2, the
# option named, no output, an existing output left byte-identical).
set -u
cd "$(dirname "$0")/.."
prog=bin/noise
. tests/lib_e2e.sh

need "$prog"

# --- phase model ------------------------------------------------------------------
if "$prog" -q --scene C --beat-cv 0.005 -o "$tmp/C.h5" > "$tmp/out" 2> "$tmp/err"; then ok "phase model runs (scene C, CV 0.5 %)"
else nok "phase model runs: $(cat "$tmp/err")"; fi
for k in R cos_mean slip_rate beat_cv D D_phi D_dphi dGamma mean_Gamma cv_R_half d_R_half weak_coupling; do
  check_run "prints $k" grep -q "^$k = " "$tmp/out"
done
R=$(val R "$tmp/out"); c=$(val cos_mean "$tmp/out")
check_run "0 <= R <= 1" sh -c "awk -v r=$R 'BEGIN { exit !(r >= 0 && r <= 1) }'"
check_run "scene C is anti-phase: cos_mean = -R" near "$c" "$(awk -v r="$R" 'BEGIN { printf "%.17g", -r }')" 1e-9
check_run "beat_cv echoes --beat-cv" near "$(val beat_cv "$tmp/out")" 0.005 1e-15
# --D gives back the CV it came from, and D_dphi = 2 D_phi
D=$(val D "$tmp/out")
"$prog" -q --scene C --D "$D" > "$tmp/out2" 2>&1
check_run "--D of that CV gives the same R" near "$(val R "$tmp/out2")" "$R" 1e-13
check_run "--D of that CV reports the CV" near "$(val beat_cv "$tmp/out2")" 0.005 1e-13
check_run "D_dphi = 2 D_phi" near "$(val D_dphi "$tmp/out")" "$(awk -v x="$(val D_phi "$tmp/out")" 'BEGIN { printf "%.17g", 2 * x }')" 1e-15
"$prog" -q --scene A --beat-cv 0.001 > "$tmp/A" 2>&1
check_run "scene A is in phase: cos_mean > 0" sh -c "awk -v c=$(val cos_mean "$tmp/A") 'BEGIN { exit !(c > 0) }'"
# more noise, less synchrony
"$prog" -q --scene C --beat-cv 0.02 > "$tmp/C2" 2>&1
check_run "R falls with the noise" le "$(val R "$tmp/C2")" "$R"
# the threshold: R at cv_R_half is 0.5
cvh=$(val cv_R_half "$tmp/out")
"$prog" -q --scene C --beat-cv "$cvh" > "$tmp/C3" 2>&1
check_run "R(cv_R_half) = 0.5" near "$(val R "$tmp/C3")" 0.5 1e-9
h5dump -H "$tmp/C.h5" > "$tmp/head" 2>&1
for d in dphi P d R; do check_run "dataset /$d" grep -q "DATASET \"$d\"" "$tmp/head"; done
check_run "schema attribute is noise" sh -c "h5dump -a /schema '$tmp/C.h5' | grep -q '\"noise\"'"
# the density integrates to 1 (trapezoid on the periodic grid)
bin/h5cols "$tmp/C.h5" /dphi /P > "$tmp/P.txt"
check_run "P integrates to 1" near "$(awk '/^#/ { next } { k++ } k == 1 { a = $1 } k == 2 { h = $1 - a } { s += $2 } END { printf "%.17g", s * h }' "$tmp/P.txt")" 1 1e-12

# --- Langevin ---------------------------------------------------------------------------
lgv=(--scene C --coupling-scale 16 --beat-cv 0.02 --method langevin --tmax 400 --realisations 3)
OMP_NUM_THREADS=1 "$prog" -q "${lgv[@]}" --seed 5 -o "$tmp/l1.h5" > "$tmp/l1" 2>&1
OMP_NUM_THREADS=2 "$prog" -q "${lgv[@]}" --seed 5 -o "$tmp/l2.h5" > "$tmp/l2" 2>&1
OMP_NUM_THREADS=2 "$prog" -q "${lgv[@]}" --seed 6 > "$tmp/l3" 2>&1
for k in R R_stderr cos_mean slip_rate slips R_phase_model; do check_run "Langevin prints $k" grep -q "^$k = " "$tmp/l1"; done
check_run "Langevin: same seed, same output at 1 and 2 threads" cmp -s "$tmp/l1" "$tmp/l2"
check_run "Langevin: same seed, same HDF5 at 1 and 2 threads" sh -c "bin/h5cols '$tmp/l1.h5' /hist_dphi /hist > '$tmp/h1' && bin/h5cols '$tmp/l2.h5' /hist_dphi /hist > '$tmp/h2' && cmp -s '$tmp/h1' '$tmp/h2'"
check_run "Langevin: another seed, another R" sh -c "[ '$(val R "$tmp/l1")' != '$(val R "$tmp/l3")' ]"
h5dump -H "$tmp/l1.h5" > "$tmp/lhead" 2>&1
for d in hist_dphi hist; do check_run "Langevin dataset /$d" grep -q "DATASET \"$d\"" "$tmp/lhead"; done

# --- free cell ----------------------------------------------------------------------------
"$prog" -q --method free --beat-cv 0.01 --dt 0.01 --tmax 2000 --realisations 4 > "$tmp/f" 2>&1
check_run "free cell: isochron CV within 5 % of the prediction" near "$(val beat_cv_isochron "$tmp/f")" 0.01 0.05

# --- bad input ----------------------------------------------------------------------------
bad_input "negative D" "--D" "$tmp/C.h5" "$prog" -q --scene C --D -1e-3
bad_input "both --D and --beat-cv" "not both" "$tmp/C.h5" "$prog" -q --scene C --D 1e-3 --beat-cv 0.01
bad_input "no noise" "--beat-cv" "$tmp/C.h5" "$prog" -q --scene C
bad_input "phase model with D = 0" "--D" "$tmp/C.h5" "$prog" -q --scene C --D 0
bad_input "beat CV out of range" "--beat-cv" "$tmp/C.h5" "$prog" -q --scene C --beat-cv 2
bad_input "one realisation" "--realisations" "$tmp/C.h5" "$prog" -q --scene C --beat-cv 0.01 --method langevin --realisations 1
bad_input "unknown method" "--method" "$tmp/C.h5" "$prog" -q --scene C --beat-cv 0.01 --method euler
bad_input "negative seed" "--seed" "$tmp/C.h5" "$prog" -q --scene C --beat-cv 0.01 --seed -3

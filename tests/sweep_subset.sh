#!/usr/bin/env bash
# By hand (not in make check; test_dns's test_projective_against_plain is
# its reduced form): the projective sweep against plain runs, run by run.
# On the 10° map at d/l = 2.5 (4 runs a cell) both integrations run with the
# lock criterion (--stop locked, --lock-tol 1e-3 rad) to the same cap
# TMAX (default 1e6); then, for every run:
#   - both locked: the same state and |Δφ_projective - Δφ_plain| < lock-tol;
#   - both drifting at the cap: their Δφ and drift rates are reported (the
#     rates where they exceed 1e-8 rad ω, above the bursts' read-out floor);
#   - one locked, the other drifting at the cap ("cap-marginal" when the
#     drifting run is within lock-tol of the other's lock: it was locking).
# usage: tests/sweep_subset.sh [DIR]   (results and dir/subset.txt; default a temporary dir)
# environment: TMAX (1e6), COUPLING (1), N1, N2 (10, 19), NP (MPI ranks, 2);
# COMPARE_ONLY=1 compares the outputs already in DIR
# The plain runs cost ~15 CPU-minutes at x1 (`make sweep` first).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BINDIR:-bin}
TMAX=${TMAX:-1e6} COUPLING=${COUPLING:-1} N1=${N1:-10} N2=${N2:-19} NP=${NP:-2}
dir=${1:-$(mktemp -d)}
mkdir -p "$dir"
export OMPI_MCA_pml=${OMPI_MCA_pml:-ob1} OMPI_MCA_btl=${OMPI_MCA_btl:-self,vader}
grid=(--params data/params/paper.conf --method dns --d-over-l 2.5 --coupling-scale "$COUPLING"
      --axis "theta1=0:90deg:$N1" --axis "theta2=0:180deg:$N2" --tmax "$TMAX" --stop locked
      --lock-tol 1e-3 --compliance chebyshev --tile 1)
for integ in projective plain; do
  [ -n "${COMPARE_ONLY:-}" ] && break
  OMP_NUM_THREADS=1 /usr/bin/time -f "$integ: %U s user, %S s sys, %e s wall" \
    mpirun --allow-run-as-root --oversubscribe -np "$NP" "$BIN/sweep" -q "${grid[@]}" \
    --integration "$integ" --checkpoint "$dir/$integ.ckpt" -o "$dir/$integ.h5" > "$dir/$integ.log"
done
# one value a line, in point-major run order
col() {
  local raw="$dir/raw$(basename "$1" .h5)${2//\//_}.bin"
  h5dump -d "$2" -b LE -o "$raw" "$1" > /dev/null
  case $3 in
    i8) od -An -v -t d1 "$raw" ;;
    f8) od -An -v -t f8 "$raw" ;;
  esac | awk '{ for (i = 1; i <= NF; i++) print $i }'
  rm -f "$raw"
}
for integ in projective plain; do
  paste <(col "$dir/$integ.h5" /state_dns i8) <(col "$dir/$integ.h5" /final_dphi f8) \
        <(col "$dir/$integ.h5" /drift_rate f8) <(col "$dir/$integ.h5" /t_end f8) \
        <(col "$dir/$integ.h5" /cost_steps f8) > "$dir/$integ.txt"
done
paste "$dir/projective.txt" "$dir/plain.txt" | awk -v tol=1e-3 -v runs=4 -v n2="$N2" -v n1="$N1" '
  function wrap(x) { while (x > 3.141592653589793) x -= 6.283185307179586;
                     while (x <= -3.141592653589793) x += 6.283185307179586; return x }
  function abs(x) { return x < 0 ? -x : x }
  { n++; sa = $1; fa = $2; ra = $3; sb = $6; fb = $7; rb = $8; ca += $5; cb += $10
    d = abs(wrap(fa - fb)); p = int((NR - 1) / runs); i1 = int(p / n2); i2 = p % n2
    where = sprintf("theta1 %.0f theta2 %.0f run %d", i1 * 90 / (n1 > 1 ? n1 - 1 : 1), i2 * 180 / (n2 > 1 ? n2 - 1 : 1), (NR - 1) % runs)
    if (sa >= 0 && sb >= 0) { both++; if (sa == sb && d < tol) agree++; else { bad++; print "disagree: " where ": projective " sa " " fa ", plain " sb " " fb }
                              if (d > worst) worst = d }
    else if (sa == -3 && sb == -3) { drift++; if (d > dworst) dworst = d
                                     # rates above the bursts read-out floor (~1e-10 rad omega)
                                     if (abs(rb) > 1e-8) { fast++; e = abs(ra / rb - 1); if (e > rworst) rworst = e; if (e < 0.1) near++ } }
    else if ((sa == -3 && sb >= 0) || (sb == -3 && sa >= 0)) { if (d < tol) marginal++; else { bad++; print "differs: " where ": projective " sa " " fa " rate " ra ", plain " sb " " fb " rate " rb } }
    else { other++; print "other: " where ": " sa ", " sb } }
  END { printf "runs = %d\nboth_locked = %d\nboth_locked_agree = %d\nlocked_dphi_max_difference = %.3g\n", n, both, agree, worst
        printf "both_drifting = %d\ndrifting_dphi_max_difference = %.3g\n", drift, dworst
        printf "drifting_above_1e-8 = %d\ndrifting_rate_within_10pc = %d\ndrifting_rate_max_rel_difference = %.3g\n", fast, near, rworst
        printf "cap_marginal = %d\ndisagreeing = %d\nother = %d\nsteps_projective = %.6g\nsteps_plain = %.6g\n", marginal, bad + 0, other + 0, ca, cb
        exit bad > 0 }' | tee "$dir/subset.txt"

#!/usr/bin/env bash
# End-to-end tests of the gamma, dns, statemap and decay stages: printed
# results, HDF5 contents, and the bad inputs of the numerical-core issues.
set -u
cd "$(dirname "$0")/.."
. tests/lib_e2e.sh
no() { nok "$@"; }
value() { grep "^$2 = " "$1" | head -1 | sed "s/^$2 = //"; }

bin/limitcycle -q -o "$tmp/lc.h5" > /dev/null && bin/prc -q -i "$tmp/lc.h5" -o "$tmp/prc.h5" > /dev/null \
  && ok "limitcycle and prc produce the input" || no "limitcycle/prc"

for s in A B C; do
  bin/gamma -q -i "$tmp/prc.h5" --scene $s -o "$tmp/g$s.h5" > "$tmp/g$s.txt"
  state=$(value "$tmp/g$s.txt" state)
  want=in-phase; [ $s = C ] && want=anti-phase
  [ "$state" = "$want" ] && ok "gamma scene $s: $state" || no "gamma scene $s: got '$state', want $want"
done
h5dump -d /Gamma -H "$tmp/gA.h5" > /dev/null 2>&1 && ok "gamma writes /Gamma" || no "gamma /Gamma"
# no input file: the stage computes the cycle itself and agrees with the file path
bin/gamma -q --scene B > "$tmp/gB2.txt"
[ "$(value "$tmp/gB.txt" dGamma)" = "$(value "$tmp/gB2.txt" dGamma)" ] \
  && ok "gamma without -i gives the same dGamma" || no "gamma without -i differs"
# frozen geometry roots exactly at 0 and pi
bin/gamma -q --scene C --geometry frozen > "$tmp/gf.txt"
awk -v s="$(value "$tmp/gf.txt" stable)" 'BEGIN {d = s - 3.141592653589793; exit !(d < 1e-12 && d > -1e-12)}' \
  && ok "frozen C: stable root at pi" || no "frozen C stable root $(value "$tmp/gf.txt" stable)"

bin/dns -q -i "$tmp/prc.h5" --scene B --dphi0 2 --tmax 15000 -o "$tmp/dns.h5" > "$tmp/dns.txt"
awk -v f="$(value "$tmp/dns.txt" final_dphi)" 'BEGIN {exit !(f < 0.1 && f > -0.1)}' \
  && ok "dns scene B locks in phase" || no "dns B final $(value "$tmp/dns.txt" final_dphi)"
t=$(value "$tmp/dns.txt" T_over_T0)
awk -v t="$t" 'BEGIN {exit !(t > 0.96 && t < 0.99)}' && ok "dns T/T0 = $t" || no "dns T/T0 = $t"
bin/dns -q -i "$tmp/prc.h5" --scene B --dphi0 2 --tmax 15000 --method adaptive > "$tmp/dnsa.txt"
awk -v a="$(value "$tmp/dns.txt" final_dphi)" -v b="$(value "$tmp/dnsa.txt" final_dphi)" \
  'BEGIN {d = a - b; exit !(d < 1e-3 && d > -1e-3)}' && ok "dns rk4 and adaptive agree" || no "dns rk4 vs adaptive"

bin/statemap -q -i "$tmp/prc.h5" --d-over-l 2.5 --n-theta1 10 --n-theta2 19 -o "$tmp/sm.h5" > "$tmp/sm.txt"
total=$(( $(value "$tmp/sm.txt" in_phase) + $(value "$tmp/sm.txt" anti_phase) + $(value "$tmp/sm.txt" intermediate) ))
[ "$total" -eq 190 ] && ok "statemap counts add up to 10 x 19" || no "statemap counts $total"
h5dump -H -d /state "$tmp/sm.h5" | grep -q "H5T_STD_I8LE" && ok "statemap /state is int8" || no "statemap /state type"

bin/decay -q -i "$tmp/prc.h5" --d-min 400 --d-max 4000 --n-d 5 -o "$tmp/decay.h5" > "$tmp/decay.txt"
for s in A B C; do
  v=$(value "$tmp/decay.txt" fit_slope_$s)
  awk -v v="$v" 'BEGIN {exit !(v < -2.99 && v > -3.01)}' && ok "decay fit_slope_$s = $v" || no "decay fit_slope_$s = $v"
  # the printed local slope at d_max is the last element of /slope_S, to the bit
  e=$(value "$tmp/decay.txt" slope_at_dmax_$s)
  last=$(bin/h5cols "$tmp/decay.h5" /slope_$s | tail -1)
  a=$(bin/h5cols --attr fit_slope_$s "$tmp/decay.h5")
  [ -n "$e" ] && [ "$e" = "$last" ] && [ "$a" = "$v" ] && ok "decay slope_at_dmax_$s = /slope_$s[end], attribute fit_slope_$s = printed" \
    || no "decay slope_at_dmax_$s '$e' vs /slope_$s[end] '$last', fit_slope_$s attribute '$a' vs '$v'"
done

# bad inputs: exit 2, message naming the option, no output, existing output untouched
echo "precious" > "$tmp/keep.ref"
bad() { # expected-option, program and arguments...
  local opt=$1 prog=$2
  shift 2
  bad_input "rejects $prog $* ($opt)" "$opt" "$tmp/keep.ref" "$prog" "$@"
}
bad --n-theta1 bin/statemap -q --n-theta1 1
bad --n-theta2 bin/statemap -q --n-theta2 0
bad --d-max bin/decay -q --d-min 100 --d-max 100
bad --d-max bin/decay -q --d-min 200 --d-max 100
bad --n-d bin/decay -q --n-d 1
bad --tmax bin/dns -q --tmax 0
bad --tmax bin/dns -q --tmax -1
bad --dt bin/dns -q --dt 0
bad --dt bin/dns -q --dt 2
bad --method bin/dns -q --method euler
bad --cycle bin/gamma -q --cycle wobbly
bad -n bin/gamma -q -n 4
bad --mu bin/gamma -q --mu 0
bad --cheb bin/gamma -q --cheb 0
WANT_RC=3 bad --d bin/gamma -q --scene B --d 25 # overlap: a premise, exit 3
bad --input bin/gamma -q -i "$tmp/missing.h5"
bad bin/prc bin/gamma -q -i "$tmp/lc.h5"
bad --input bin/dns -q -i "$tmp/err.txt"

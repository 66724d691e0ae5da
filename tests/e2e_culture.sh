#!/usr/bin/env bash
# End-to-end tests of bin/culture: a random culture's outputs and result
# lines; the same bytes twice and at 1 and 3 threads; one dish written as a
# plain table, a Fiji "Fit ellipse" table (pixels, y down, degrees) and a
# CellProfiler table (pixels, negative counter-clockwise angles), each read
# back to the geometry it was made from and run end to end to the same
# result; the HDF5 table of an output read back; --method dns; malformed
# tables refused naming the row (exit 2, no output, an existing one left
# alone); kill and resume from --checkpoint; with Open MPI (make
# culture-mpi), the same bytes on 1, 2 and 3 ranks and a resume on 2 ranks.
set -u
cd "$(dirname "$0")/.."
prog=bin/culture
BIN=$prog
. tests/lib_e2e.sh
need "$prog" bin/h5cols
cols() { bin/h5cols --schema culture "$@"; }
# the last column of the cells x saved times matrix /phase, one cell a line
lastcol() {
  local d f="$tmp/col.$BASHPID" # (its own file: two run side by side in a paste)
  d=$(h5dump -H -d /phase "$1" | sed -n 's/.*DATASPACE *SIMPLE { ( \([0-9]*\), \([0-9]*\) ).*/\1 \2/p')
  set -- "$1" $d
  h5dump -d /phase -s "0,$(($3 - 1))" -c "$2,1" -y -m '%.17g' -o "$f" "$1" > /dev/null
  tr -d ' ,' < "$f" | grep -E '^-?[0-9.]+(e[-+]?[0-9]+)?$'
}

# ---- a random culture ---------------------------------------------------------------
gen=(-q --generate 400 --density 400 --order 0.6 --seed 3 --geometry frozen --coupling-scale 3
     --cycle self --tmax 1500 --n-save 16 --omega-spread 0.002)
if "$prog" "${gen[@]}" -o "$tmp/g.h5" > "$tmp/out" 2> "$tmp/err"; then ok "a random culture of 400 cells runs"
else nok "a random culture runs: $(cat "$tmp/err")"; fi
for k in R_final sync_time n_clusters largest_cluster d_far cutoff tail_bound kappa_collective; do
  check_run "prints $k" grep -q "^$k = " "$tmp/out"
done
check "le 0 $(val R_final "$tmp/out") && le $(val R_final "$tmp/out") 1" "0 <= R_final <= 1"
check "le $(val largest_cluster "$tmp/out") 400" "largest_cluster <= cells"
check "[ \$(lastcol $tmp/g.h5 | wc -l) -eq 400 ]" "dataset /phase: 400 cells"
for d in /t /R /psi /omega /frequency /local_order /cluster /cells/x /cells/theta /cells/phi0; do
  check_run "dataset $d" bin/h5cols --schema culture "$tmp/g.h5" "$d" -o "$tmp/d.txt"
done
cols "$tmp/g.h5" /R -o "$tmp/R.txt"
check "[ \$(grep -vc '^#' $tmp/R.txt) -eq 16 ]" "R(t) has the 16 saved times"
check "near $(tail -1 "$tmp/R.txt") $(val R_final "$tmp/out") 1e-15" "R at the last saved time is R_final"
"$prog" "${gen[@]}" -o "$tmp/g2.h5" > /dev/null 2>&1
check_run "the same command: the same bytes" cmp -s "$tmp/g.h5" "$tmp/g2.h5"
OMP_NUM_THREADS=1 "$prog" "${gen[@]}" -o "$tmp/g1.h5" > /dev/null 2>&1
OMP_NUM_THREADS=3 "$prog" "${gen[@]}" -o "$tmp/g3.h5" > /dev/null 2>&1
check_run "1 and 3 threads: the same bytes" cmp -s "$tmp/g1.h5" "$tmp/g3.h5"

# ---- one dish, three table formats ------------------------------------------------------
# 9 cells on a jittered grid (a hard core by construction), in um and rad
awk 'BEGIN { printf "x,y,theta,l\n"; srand(7)
  for (i = 0; i < 9; i++) { x = 70 * (i % 3) + 20 * rand(); y = 70 * int(i / 3) + 20 * rand()
    t = 3.14159265358979 * rand(); printf "%.12g,%.12g,%.12g,%.12g\n", x, y, t, 16 + 8 * rand() } }' \
  > "$tmp/plain.csv"
# Fiji: an index column, X, Y in pixels of 0.65 um (the image's y axis down,
# origin 400 px above the first row), Major/Minor, Angle in degrees [0, 180)
# counter-clockwise as displayed, and an Area column (accepted, unused)
px=0.65
awk -F, -v px=$px 'NR == 1 { print " ,Area,X,Y,Major,Minor,Angle"; next }
  { a = $3 * 180 / 3.14159265358979; while (a >= 180) a -= 180
    printf "%d,%.6g,%.12g,%.12g,%.12g,%.12g,%.12g\n", NR - 1, 100, $1 / px, 400 - $2 / px, $4 / px, $4 / (3 * px), a }' \
  "$tmp/plain.csv" > "$tmp/fiji.csv"
# CellProfiler: Orientation in (-90, 90], negative for counter-clockwise as
# displayed; ImageNumber, ObjectNumber and another AreaShape column
awk -F, -v px=$px 'NR == 1 { print "ImageNumber,ObjectNumber,AreaShape_Area,AreaShape_Center_X,AreaShape_Center_Y,AreaShape_MajorAxisLength,AreaShape_MinorAxisLength,AreaShape_Orientation"; next }
  { o = -$3 * 180 / 3.14159265358979; while (o <= -90) o += 180; while (o > 90) o -= 180
    printf "1,%d,%d,%.12g,%.12g,%.12g,%.12g,%.12g\n", NR - 1, 300, $1 / px, 400 - $2 / px, $4 / px, $4 / (3 * px), o }' \
  "$tmp/plain.csv" > "$tmp/cp.csv"
run=(-q --geometry frozen --coupling-scale 10 --cycle self --tmax 600 --seed 4)
"$prog" "${run[@]}" --cells "$tmp/plain.csv" --n-save 7 -o "$tmp/plain.h5" > "$tmp/o_plain" 2> "$tmp/err" \
  && ok "a plain table runs" || nok "a plain table runs: $(cat "$tmp/err")"
"$prog" "${run[@]}" --cells "$tmp/fiji.csv" --pixel-size $px --n-save 7 -o "$tmp/fiji.h5" > "$tmp/o_fiji" 2> "$tmp/err" \
  && ok "a Fiji Fit-ellipse table runs end to end" || nok "a Fiji table runs: $(cat "$tmp/err")"
"$prog" "${run[@]}" --cells "$tmp/cp.csv" --pixel-size $px --n-save 7 -o "$tmp/cp.h5" > "$tmp/o_cp" 2> "$tmp/err" \
  && ok "a CellProfiler table runs end to end" || nok "a CellProfiler table runs: $(cat "$tmp/err")"
# the geometry read back: x, theta and l as made; y up to the image's offset (400 px)
geom() { cols "$1" /cells/x /cells/y /cells/theta /cells/l | grep -v '^#'; }
geom "$tmp/plain.h5" > "$tmp/gp"
for f in fiji cp; do
  geom "$tmp/$f.h5" > "$tmp/gf"
  check "paste -d' ' $tmp/gp $tmp/gf | awk -v off=\$(awk -v p=$px 'BEGIN { print -400 * p }') '
       function m(a) { a = a % 3.14159265358979; return a < 0 ? a + 3.14159265358979 : a }
       { d = \$1 - \$5; e = \$2 - (\$6 - off); t = m(\$3) - m(\$7); if (t > 3.1) t -= 3.14159265358979; if (t < -3.1) t += 3.14159265358979
         if (d < 0) d = -d; if (e < 0) e = -e; if (t < 0) t = -t; q = \$4 - \$8; if (q < 0) q = -q
         if (d > 1e-9 || e > 1e-9 || t > 1e-9 || q > 1e-9) bad = 1 } END { exit bad }'" \
    "$f table: x, y (less the offset), theta mod pi and l as constructed (1e-9)"
  check "near $(val R_final "$tmp/o_$f") $(val R_final "$tmp/o_plain") 1e-9" \
    "$f table: the run's R_final equals the plain table's (translation only)"
done
# the HDF5 table of an output, read back
"$prog" "${run[@]}" --cells "$tmp/plain.h5" --n-save 7 -o "$tmp/back.h5" > "$tmp/o_back" 2>&1
check "[ '$(val R_final "$tmp/o_back")' = '$(val R_final "$tmp/o_plain")' ]" \
  "the /cells of an output as --cells: the same R_final"

# ---- the direct simulation ---------------------------------------------------------------
head -4 "$tmp/plain.csv" > "$tmp/three.csv"
if "$prog" "${run[@]}" --cells "$tmp/three.csv" --method dns --n-save 61 -o "$tmp/dns.h5" > "$tmp/o_dns" 2> "$tmp/err"
then ok "--method dns on 3 cells"; else nok "--method dns: $(cat "$tmp/err")"; fi
"$prog" "${run[@]}" --cells "$tmp/three.csv" --n-save 61 -o "$tmp/net.h5" > "$tmp/o_net" 2>&1
# phases of both methods on one definition: after 600 time units they agree
# to the phase reduction's error (O(kappa) of the drift, the cycle's wiggle)
check "paste -d' ' <(lastcol $tmp/dns.h5) <(lastcol $tmp/net.h5) |
   awk '{ d = \$1 - \$2; if (d < 0) d = -d; if (d > 0.01) bad = 1 } END { exit bad }'" \
  "network and dns phases within 0.01 rad after 600 time units (x10, three lengths)"

# the substrate comes with the pair machinery: a 20 um layer on glass (no
# power law: every pair near, the cutoff where the coupling has fallen to the
# tolerance), network against the N-cell simulation on the same layer
"$prog" "${run[@]/600/300}" --cells "$tmp/three.csv" --thickness 20 --method dns --n-save 31 -o "$tmp/ldns.h5" > /dev/null 2>&1
"$prog" "${run[@]/600/300}" --cells "$tmp/three.csv" --thickness 20 --n-save 31 -o "$tmp/lnet.h5" > "$tmp/o_lnet" 2>&1
check "[ '$(val d_far "$tmp/o_lnet")' = inf ] && [ '$(val tail_bound "$tmp/o_lnet")' = nan ]" \
  "on a layer: no far tier (d_far = inf), no tail bound (nan)"
check "paste -d' ' <(lastcol $tmp/ldns.h5) <(lastcol $tmp/lnet.h5) |
   awk '{ d = \$1 - \$2; if (d < 0) d = -d; if (d > 0.01) bad = 1 } END { exit bad || NR != 3 }'" \
  "on a 20 um layer: network and dns phases within 0.01 rad after 300 time units"

# ---- malformed tables: refused naming the row ---------------------------------------------
echo "precious" > "$tmp/keep.ref"
bad() { local name=$1 word=$2; shift 2; bad_input "$name" "$word" "$tmp/keep.ref" "$prog" "${run[@]}" "$@"; }
sed '4s/,[^,]*,/,NaN,/' "$tmp/plain.csv" > "$tmp/nan.csv"
bad "a NaN row" "row 3" --cells "$tmp/nan.csv"
{ cat "$tmp/plain.csv"; sed -n 3p "$tmp/plain.csv"; } > "$tmp/dup.csv"
bad "a duplicated cell" "row 10 duplicates row 2" --cells "$tmp/dup.csv"
awk -F, -v OFS=, 'NR == 5 { split(prev1, a, ","); $1 = a[1] + 3; $2 = a[2]; $3 = a[3] } NR == 2 { prev1 = $0 } { print }' \
  "$tmp/plain.csv" > "$tmp/overlap.csv"
bad "overlapping cells" "rows 1 and 4 overlap" --cells "$tmp/overlap.csv"
sed '1s/$/,colour/; 2,$s/$/,1/' "$tmp/plain.csv" > "$tmp/unknown.csv"
bad "an unknown column" "unknown column 'colour'" --cells "$tmp/unknown.csv"
sed '6s/^[^,]*,/abc,/' "$tmp/plain.csv" > "$tmp/text.csv"
bad "a value that is no number" "row 5" --cells "$tmp/text.csv"
sed '7s/,[^,]*$//' "$tmp/plain.csv" > "$tmp/short.csv"
bad "a row with a field missing" "row 6" --cells "$tmp/short.csv"
bad "a CellProfiler table without --pixel-size" "--pixel-size" --cells "$tmp/cp.csv"
bad "no cells given" "--generate" 
bad "--cells and --generate" "--generate" --cells "$tmp/plain.csv" --generate 10
bad "a missing table" "nothere.csv" --cells "$tmp/nothere.csv"
bad "--method dns on too many cells" "64" --generate 100 --method dns
bad "--density beyond the hard core" "--density" --generate 100 --density 5000
bad "--order out of range" "--order" --generate 100 --order 1.5
sed '1s/$/,omega/; 2,$s/$/,1/' "$tmp/plain.csv" > "$tmp/om.csv"
bad "--omega-spread and an omega column" "--omega-spread" --cells "$tmp/om.csv" --omega-spread 0.01
WANT_RC=3 bad_input "strong coupling refused (a premise: exit 3)" "weak-coupling premise fails" "$tmp/keep.ref" "$prog" -q --generate 200 --density 900 --coupling-scale 400 --geometry frozen

# ---- kill and resume ------------------------------------------------------------------------
ck=(-q --generate 1000 --density 500 --seed 8 --geometry frozen --cycle self --tmax 16000 --n-save 40
    --omega-spread 0.003 --cutoff 150)
OMP_NUM_THREADS=1 "$prog" "${ck[@]}" -o "$tmp/ck_ref.h5" > /dev/null 2>&1
OMP_NUM_THREADS=1 "$prog" "${ck[@]}" --checkpoint "$tmp/ck" -o "$tmp/ck.h5" > /dev/null 2>&1 &
pid=$!
# (killed once the checkpoint has been replaced three times: every saved time
# renames a new file into place, so its inode number changes)
seen=0 last=
for _ in $(seq 3000); do
  ino=$(stat -c %i "$tmp/ck/culture.ckpt" 2> /dev/null) || ino=
  if [ -n "$ino" ] && [ "$ino" != "$last" ]; then seen=$((seen + 1)) last=$ino; fi
  [ "$seen" -ge 4 ] && break
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.01
done
kill -9 "$pid" 2> /dev/null; wait "$pid" 2> /dev/null
check "[ -e $tmp/ck/culture.ckpt -a ! -e $tmp/ck.h5 ]" "killed mid-run: a checkpoint and no output"
cp -r "$tmp/ck" "$tmp/ck_partial"
OMP_NUM_THREADS=2 "$prog" "${ck[@]}" --checkpoint "$tmp/ck" -o "$tmp/ck.h5" > "$tmp/o_ck" 2>&1
check "le 1 $(val resumed_from_save "$tmp/o_ck")" "resumed from saved time $(val resumed_from_save "$tmp/o_ck") of 40"
check_run "resumed: the bytes of an uninterrupted run" cmp -s "$tmp/ck_ref.h5" "$tmp/ck.h5"
printf 'garbage' > "$tmp/ck/culture.ckpt"
OMP_NUM_THREADS=2 "$prog" "${ck[@]/20000/400}" --checkpoint "$tmp/ck" -o "$tmp/ck2.h5" > "$tmp/o_ck2" 2>&1
check "[ '$(val resumed_from_save "$tmp/o_ck2")' = 0 ]" "a damaged checkpoint: not used (resumed_from_save = 0)"

# ---- Open MPI ------------------------------------------------------------------------------
export OMPI_MCA_pml=${OMPI_MCA_pml:-ob1} OMPI_MCA_btl=${OMPI_MCA_btl:-self,vader}
export OMPI_MCA_osc=${OMPI_MCA_osc:-^ucx} OMPI_MCA_mtl=${OMPI_MCA_mtl:-^ofi}
if nm build/libelastosync-core.a 2> /dev/null | grep -q ' U __asan_'; then
  ok "# SKIP culture-mpi under the sanitizer build"
elif ! command -v mpicc > /dev/null || ! MAKEFLAGS= make -s --no-print-directory culture-mpi > /dev/null 2>&1; then
  ok "# SKIP culture-mpi: Open MPI is not installed"
else
  mpi() { local np=$1; shift; OMP_NUM_THREADS=1 mpirun --allow-run-as-root --oversubscribe -np "$np" "$@"; }
  big=(-q --generate 2500 --density 700 --order 0.4 --seed 2 --geometry frozen --cycle self --tmax 300
       --n-save 4 --omega-spread 0.002 --cutoff 200)
  dyn=(-q --generate 300 --density 600 --seed 6 --cycle self --tmax 100 --n-save 3)
  "$prog" "${big[@]}" -o "$tmp/m0.h5" > /dev/null 2>&1
  for np in 1 2 3; do
    mpi $np bin/culture-mpi "${big[@]}" -o "$tmp/m$np.h5" > "$tmp/o_m$np" 2>&1
    check_run "culture-mpi on $np rank(s): the bytes of bin/culture (2500 cells)" cmp -s "$tmp/m0.h5" "$tmp/m$np.h5"
  done
  "$prog" "${dyn[@]}" -o "$tmp/d0.h5" > /dev/null 2>&1
  mpi 3 bin/culture-mpi "${dyn[@]}" -o "$tmp/d3.h5" > /dev/null 2>&1
  check_run "dynamic geometry (near pairs built once a rank): 3 ranks, the bytes of bin/culture" cmp -s "$tmp/d0.h5" "$tmp/d3.h5"
  mpi 2 bin/culture-mpi "${ck[@]}" --checkpoint "$tmp/ck_partial" -o "$tmp/ck_m.h5" > "$tmp/o_ckm" 2>&1
  check "le 1 $(val resumed_from_save "$tmp/o_ckm")" \
    "the serial run's checkpoint resumed on 2 ranks (from saved time $(val resumed_from_save "$tmp/o_ckm"))"
  check_run "resumed on 2 ranks: the bytes of the uninterrupted serial run" cmp -s "$tmp/ck_ref.h5" "$tmp/ck_m.h5"
fi

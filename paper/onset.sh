#!/usr/bin/env bash
# onset.sh LO HI DMU OUT_LO OUT_HI STATEMAP ARGS...: the onset of multistability
# in μ, by bisection. STATEMAP ARGS (bin/statemap without --mu and -o) is run
# at trial values of μ; a map with a multistable cell (its root attribute
# multistable > 0) moves the upper end of the bracket down, one without moves
# the lower end up, until HI - LO <= DMU. The maps at the two ends are written
# to OUT_LO (no multistable cell) and OUT_HI (some), each renamed into place
# when complete; bin/claims reads μ and the counts from them
# (paper/onset.conf). Fails if the starting bracket does not bracket.
set -u
lo=$1 hi=$2 dmu=$3 out_lo=$4 out_hi=$5
shift 5
tmp=$(mktemp -d "${TMPDIR:-/tmp}/onset.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
run() {
  local mu=$1 name=$2 out
  out=$("${cmd[@]}" --mu "$mu" -o "$tmp/$name.h5") || { echo "onset.sh: ${cmd[*]} --mu $mu failed" >&2; exit 1; }
  sed -n 's/^multistable = //p' <<< "$out"
}
cmd=("$@")
c=$(run "$lo" lo) || exit 1
[ "$c" = 0 ] || { echo "onset.sh: the map at mu = $lo already has multistable cells" >&2; exit 1; }
c=$(run "$hi" hi) || exit 1
[ -n "$c" ] && [ "$c" != 0 ] || { echo "onset.sh: the map at mu = $hi has no multistable cell" >&2; exit 1; }
while awk -v a="$lo" -v b="$hi" -v d="$dmu" 'BEGIN { exit !(b - a > d) }'; do
  mid=$(awk -v a="$lo" -v b="$hi" 'BEGIN { printf "%.10g", (a + b) / 2 }')
  c=$(run "$mid" mid) || exit 1
  if [ "$c" = 0 ]; then lo=$mid; mv "$tmp/mid.h5" "$tmp/lo.h5"
  else hi=$mid; mv "$tmp/mid.h5" "$tmp/hi.h5"; fi
done
cp "$tmp/lo.h5" "$out_lo.tmp.$$" && mv "$out_lo.tmp.$$" "$out_lo" &&
  cp "$tmp/hi.h5" "$out_hi.tmp.$$" && mv "$out_hi.tmp.$$" "$out_hi" ||
  { rm -f "$out_lo.tmp.$$" "$out_hi.tmp.$$"; exit 1; }

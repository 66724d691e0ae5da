#!/usr/bin/env bash
# The parameter sets of the declared hypotheses (paper/hypotheses.conf).
#   hypparams.sh ids CONF              hypothesis ids but the literal one, then
#                                      the scan points scan-01 .. scan-NN
#   hypparams.sh scan CONF             "id f" for each scan point
#   hypparams.sh params CONF ID SRC OUT
#       OUT/*.conf: the files of SRC (data/params) with paper.conf's keys that
#       hypothesis ID sets replaced (a scan point sets its factor f; its direct
#       simulations keep the literal tmax: shortened to tmax/f, runs started
#       near an unstable root had not locked by their end, and the scan read
#       that as a verdict). A file is rewritten only when its content changes,
#       so make reruns only what a change touches.
set -euo pipefail
mode=$1 conf=$2
# "id key value" for every set line; the scan section's keys as "scan key value"
sets() {
  awk '{ sub(/[[:space:]]+#.*$/, ""); sub(/^#.*$/, "") }
    /^\[.*\]$/ { id = substr($0, 2, length($0) - 2); next }
    id != "" && match($0, /^[[:space:]]*[^=[:space:]]+[[:space:]]*=/) {
      k = $0; sub(/[[:space:]]*=.*/, "", k); sub(/^[[:space:]]*/, "", k)
      v = $0; sub(/^[^=]*=[[:space:]]*/, "", v)
      if (id == "scan") print "scan", k, v
      else if (k == "set") {
        sk = v; sub(/[[:space:]]*=.*/, "", sk); sv = v; sub(/^[^=]*=[[:space:]]*/, "", sv)
        print id, sk, sv
      } else if (k == "title") print id, "@title", v
    }' "$conf"
}
scanpts() {
  sets | awk '$1 == "scan" { s[$2] = $3 } END {
    n = s["points"] + 0; if (n < 2) exit
    for (i = 0; i < n; i++) printf "scan-%02d %.6g\n", i + 1,
      s["from"] * exp(log(s["to"] / s["from"]) * i / (n - 1)) }'
}
case $mode in
  ids)
    sets | awk '$1 != "scan" && $1 != "literal" && $2 == "@title" { print $1 }'
    scanpts | awk '{ print $1 }' ;;
  scan) scanpts ;;
  params)
    id=$3 src=$4 out=$5
    mkdir -p "$out"
    keys= vals=()
    if [[ $id == scan-* ]]; then
      key=$(sets | awk '$1 == "scan" && $2 == "key" { print $3 }')
      f=$(scanpts | awk -v id="$id" '$1 == id { print $2 }')
      [ -n "$f" ] || { echo "hypparams.sh: no scan point $id in $conf" >&2; exit 2; }
      keys=$key vals=("$f")
    else
      while read -r h k v; do
        [ "$h" = "$id" ] && [ "$k" != "@title" ] && { keys="$keys $k"; vals+=("$v"); }
      done < <(sets)
      sets | awk -v id="$id" '$1 == id { f = 1 } END { exit !f }' ||
        { echo "hypparams.sh: no hypothesis [$id] in $conf" >&2; exit 2; }
    fi
    update() { if cmp -s "$1" "$2"; then rm -f "$1"; else mv "$1" "$2"; fi; }
    for p in "$src"/*.conf; do
      b=$(basename "$p") t="$out/$b.new.$$"
      if [ "$b" = paper.conf ]; then
        # drop the keys the hypothesis sets ('-' and '_' are the same), append its values
        awk -v keys="$keys" 'BEGIN { n = split(keys, K, " "); for (i = 1; i <= n; i++) { k = K[i]; gsub(/_/, "-", k); drop[k] = 1 } }
          { k = $0; sub(/[[:space:]]*#.*/, "", k); sub(/[[:space:]]*=.*/, "", k); sub(/^[[:space:]]*/, "", k); gsub(/_/, "-", k)
            if (!(k in drop)) print }' "$p" > "$t"
        i=0
        echo "# hypothesis $id (paper/hypotheses.conf)" >> "$t"
        for k in $keys; do echo "$k = ${vals[$i]}" >> "$t"; i=$((i + 1)); done
      else
        cp "$p" "$t"
      fi
      update "$t" "$out/$b"
    done ;;
  *) echo "usage: hypparams.sh ids|scan|params CONF [ID SRC OUT]" >&2; exit 2 ;;
esac

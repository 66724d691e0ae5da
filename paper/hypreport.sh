#!/usr/bin/env bash
# paper/claims.md from the verdicts of the literal model and of the declared
# hypotheses (see paper/paper.mk):
#   hypreport.sh scan CONF LEDGER CDIR     the factor scan as text columns
#   hypreport.sh md CONF LEDGER CDIR       paper/claims.md on stdout
#   hypreport.sh readme CLAIMS_MD README   copies the paragraph "why it
#       differs" between README's why-it-differs markers (rewritten only if
#       it changed)
# CDIR holds literal.md and literal.tsv (bin/claims on data/), <id>/claims.tsv
# for every hypothesis and scan point, and scan.txt. CONF is
# paper/hypotheses.conf, LEDGER paper/claims.conf; notes and the paragraph
# come from paper/findings.conf (beside CONF).
set -euo pipefail
mode=$1
here=$(dirname "$0")
if [ "$mode" = readme ]; then
  md=$2 readme=$3
  t=$readme.tmp.$$
  awk -v md="$md" 'BEGIN { while ((getline l < md) > 0) { if (l ~ /^## Why it differs/) on = 1
                             else if (on && l ~ /^## /) on = 0
                             else if (on && l != "") para = para l "\n" } }
    /<!-- why-it-differs -->/ { print; printf "%s", para; skip = 1; next }
    /<!-- \/why-it-differs -->/ { skip = 0 }
    !skip { print }' "$readme" > "$t"
  if cmp -s "$t" "$readme"; then rm -f "$t"; else mv "$t" "$readme"; fi
  exit 0
fi
conf=$2 ledger=$3 cdir=$4
findings=$(dirname "$conf")/findings.conf
ids=$("$here/hypparams.sh" ids "$conf")
scan=$("$here/hypparams.sh" scan "$conf")
# every verdict file as "hyp<TAB>id<TAB>verdict<TAB>ours<TAB>reason"
all() {
  awk -F'\t' -v OFS='\t' '{ print "literal", $0 }' "$cdir/literal.tsv"
  for h in $ids; do
    [ -f "$cdir/$h/claims.tsv" ] || { echo "hypreport.sh: $cdir/$h/claims.tsv is missing" >&2; exit 2; }
    awk -F'\t' -v OFS='\t' -v h="$h" '{ print h, $0 }' "$cdir/$h/claims.tsv"
  done
}
AWK_COMMON='
function code(v) { return v == "reproduced" ? 1 : v == "differs" ? 0 : v ~ /^refused/ ? -1 : "nan" }
function load_conf(f,   l, k, v, id) {
  while ((getline l < f) > 0) {
    sub(/[[:space:]]+#.*$/, "", l); if (l ~ /^#/) continue
    if (l ~ /^\[.*\]$/) { id = substr(l, 2, length(l) - 2); if (id != "scan") H[++nh] = id; continue }
    if (id == "" || l !~ /=/) continue
    k = l; sub(/[[:space:]]*=.*/, "", k); v = l; sub(/^[^=]*=[[:space:]]*/, "", v)
    if (id == "scan") S[k] = v
    else if (k == "set") SET[id] = SET[id] (SET[id] != "" ? ", " : "") "`" v "`"
    else CF[id, k] = v
  } }'
case $mode in
scan)
  all | awk -F'\t' -v conf="$conf" -v scan="$scan" "$AWK_COMMON"'
    { V[$1, $2] = $3; if ($1 == "literal") ID[++ni] = $2 }
    END {
      load_conf(conf); ns = split(S["show"], show, " ")
      printf "# factor scan: f on the interaction (%s); claims reproduced, differ, refused (premise), not checkable\n", S["key"]
      printf "# then one column a shown claim: 1 reproduced, 0 differs, -1 refused, nan not checkable\n"
      printf "# f reproduced differs refused notcheckable"
      for (j = 1; j <= ns; j++) printf " %s", show[j]
      printf "\n# mark %s %s\n", S["mark"], S["mark-label"]
      n = split(scan, sp, "\n")
      for (i = 1; i <= n; i++) {
        split(sp[i], a, " "); h = a[1]; c[1] = c[0] = c[-1] = c["nan"] = 0
        for (k = 1; k <= ni; k++) c[code(V[h, ID[k]])]++
        printf "%s %d %d %d %d", a[2], c[1], c[0], c[-1], c["nan"]
        for (j = 1; j <= ns; j++) printf " %s", code(V[h, show[j]])
        printf "\n"
      } }' ;;
md)
  all | awk -F'\t' -v conf="$conf" -v ledger="$ledger" -v findings="$findings" -v lit="$cdir/literal.md" \
      -v scan="$scan" -v scantxt="$cdir/scan.txt" "$AWK_COMMON"'
    function short(v) { return v == "reproduced" ? "reproduced" : v == "differs" ? "**differs**" : v }
    function esc(s) { gsub(/\|/, "\\|", s); return s }
    function cell(h, id,   v) { v = V[h, id]
      if (v == V["literal", id]) return short(v)
      if (v ~ /^refused/) return "refused (premise)"
      return short(v) ": " esc(O[h, id]) }
    function scanf(id,   i, n, a, out, f, lo, hi, prev) {  # f ranges where id is reproduced
      n = split(scan, sp, "\n"); out = ""; lo = ""
      for (i = 1; i <= n + 1; i++) {
        if (i <= n) { split(sp[i], a, " "); f = a[2] }
        if (i <= n && V[a[1], id] == "reproduced") { if (lo == "") lo = f; hi = f }
        else if (lo != "") { out = out (out != "" ? ", " : "") (lo == hi ? lo : lo "–" hi); lo = "" }
      }
      return out == "" ? "none of the scanned factors" : out }
    function fill(t,   out, m, key, id, h, p) {
      out = ""
      while (match(t, /\{[a-z]+:?[^}]*\}/)) {
        m = substr(t, RSTART + 1, RLENGTH - 2); out = out substr(t, 1, RSTART - 1); t = substr(t, RSTART + RLENGTH)
        key = m; sub(/:.*/, "", key); id = m; sub(/^[^:]*:?/, "", id); h = "literal"
        if ((p = index(id, "@")) > 0) { h = substr(id, p + 1); id = substr(id, 1, p - 1) }
        if (key == "ours") out = out (V[h, id] ~ /^refused/ ? "refused (premise)" : O[h, id])
        else if (key == "verdict") out = out V[h, id]
        else if (key == "reason") out = out RZ[h, id]
        else if (key == "title") out = out CF[id, "title"]
        else if (key == "scanf") out = out scanf(id)
        else if (key == "mark") out = out sprintf("%.4g", S["mark"])
        else out = out "{" m "}"
      }
      return out t }
    { V[$1, $2] = $3; O[$1, $2] = $4; RZ[$1, $2] = $5; if ($1 == "literal") ID[++ni] = $2 }
    END {
      load_conf(conf)
      while ((getline l < ledger) > 0) {
        if (l ~ /^\[.*\]$/) cid = substr(l, 2, length(l) - 2)
        else if (l ~ /^finding[[:space:]]*=/) { f = l; sub(/^[^=]*=[[:space:]]*/, "", f); FD[cid] = f
          if (!(f in FSEEN)) { FSEEN[f] = 1; FL[++nf] = f } }
        else if (l ~ /^geometry[[:space:]]*=/) { g = l; sub(/^[^=]*=[[:space:]]*/, "", g); GEO[cid] = g }
      }
      while ((getline l < findings) > 0) {
        if (l ~ /^note[[:space:]]*=/) { sub(/^[^=]*=[[:space:]]*/, "", l); k = l; sub(/[[:space:]]*\|.*/, "", k)
          sub(/^[^|]*\|[[:space:]]*/, "", l); NOTE[k] = l }
        else if (l ~ /^why[[:space:]]*=/) { sub(/^[^=]*=[[:space:]]*/, "", l); WHY = WHY (WHY != "" ? " " : "") l }
      }
      # the literal table: header and summary as bin/claims wrote them, the hypothesis columns added
      while ((getline l < lit) > 0) {
        if (l ~ /^\| id \| claim/) {
          l = "| id | claim | geometry | paper | ours | verdict |"
          for (j = 2; j <= nh; j++) l = l " " CF[H[j], "title"] " |"
          print l " reason |"; getline l < lit
          l = "|---|---|---|---|---|---|"; for (j = 2; j <= nh; j++) l = l "---|"; print l "---|"; intable = 1; continue }
        if (intable && l ~ /^\| /) {
          id = l; sub(/^\| /, "", id); sub(/ \|.*/, "", id)
          # cut the table row before its reason: the reason is the text after the 7th unescaped bar
          row = l; cnt = 0; pos = 0
          for (c = 1; c <= length(row); c++) { ch = substr(row, c, 1)
            if (ch == "|" && substr(row, c - 1, 1) != "\\") { cnt++; if (cnt == 7) { pos = c; break } } }
          head = substr(row, 1, pos); tail = substr(row, pos + 1)
          for (j = 2; j <= nh; j++) head = head " " cell(H[j], id) " |"
          print head tail; continue }
        if (intable && l !~ /^\| /) { intable = 0; saved = l
          print ""
          print "Columns H1–H3: the same ledger under the declared hypotheses of `paper/hypotheses.conf` (rerun data in `data/claims/<hypothesis>/`); a cell shows the verdict, and the value where the verdict is not the literal one. The headline count above is the literal model (H0)."
          # ---- the hypotheses
          print "\n## Hypotheses\n"
          print "Declared before comparison (rule in `paper/hypotheses.conf`: one set of parameter changes a hypothesis, the same for every claim; no criterion changed). *Fixes*: claims that differ under H0 and are reproduced under the hypothesis; *breaks*: claims reproduced under H0 that are not under it.\n"
          print "| hypothesis | reason | changes | reproduced | differ | refused (premise) | not checkable | fixes | breaks |"
          print "|---|---|---|---|---|---|---|---|---|"
          for (j = 1; j <= nh; j++) { h = H[j]; cr = cd = cx = cn = 0; fx = br = ""
            for (k = 1; k <= ni; k++) { v = V[h, ID[k]]; lv = V["literal", ID[k]]
              if (v == "reproduced") cr++; else if (v == "differs") cd++; else if (v ~ /^refused/) cx++; else cn++
              if (lv == "differs" && v == "reproduced") fx = fx (fx != "" ? ", " : "") ID[k]
              if (lv == "reproduced" && v != "reproduced") br = br (br != "" ? ", " : "") ID[k] (v ~ /^refused/ ? " (refused)" : "") }
            printf "| %s | %s | %s | %d | %d | %d | %d | %s | %s |\n", CF[h, "title"], esc(CF[h, "reason"]),
              SET[h] != "" ? SET[h] : "none", cr, cd, cx, cn, fx != "" ? fx : "—", br != "" ? br : "—" }
          # ---- findings
          print "\n## Findings\n"
          print "Rows of the table that test one statement of the paper in several variants (geometries, simulation against phase reduction, cycle) are one finding. Counts per finding: reproduced / differ / refused (premise) / not checkable.\n"
          l = "| finding | rows | variants | H0 literal |"; s = "|---|---|---|---|"
          for (j = 2; j <= nh; j++) { l = l " " CF[H[j], "title"] " |"; s = s "---|" }
          print l " note |"; print s "---|"
          nfd = 0
          for (q = 1; q <= nf; q++) { f = FL[q]; rows = ""; nr = 0; delete GS
            for (j = 1; j <= nh; j++) cnt4[j] = ""
            for (j = 1; j <= nh; j++) { cr = cd = cx = cn = 0
              for (k = 1; k <= ni; k++) if (FD[ID[k]] == f) { v = V[H[j], ID[k]]
                if (v == "reproduced") cr++; else if (v == "differs") cd++; else if (v ~ /^refused/) cx++; else cn++ }
              cnt4[j] = cr " / " cd " / " cx " / " cn; if (j == 1 && cd) nfd++ }
            var = ""
            for (k = 1; k <= ni; k++) if (FD[ID[k]] == f) { nr++; g = GEO[ID[k]]; if (!(g in GS)) { GS[g] = 1; var = var (var != "" ? "; " : "") g } }
            l = "| " esc(f) " | " nr " | " esc(var) " |"
            for (j = 1; j <= nh; j++) l = l " " cnt4[j] " |"
            print l " " esc(fill(NOTE[f])) " |" }
          printf "\nUnder H0, %d of %d findings differ; the %d *differs* rows of the headline count belong to them.\n", nfd, nf, 0 + CNTD()
          # ---- the factor scan
          print "\n## Factor scan\n"
          printf "The interaction alone multiplied by f (`%s`, the self-response as written) on a log grid from %s to %s; each f is one more hypothesis (`data/claims/scan-NN/`; its simulations run tmax/f, as their times scale as 1/f). The marked factor is %s = %.4g. Drawn in [figures/claims-scan.png](../figures/claims-scan.png).\n\n", S["key"], S["from"], S["to"], S["mark-label"], S["mark"]
          ns = split(S["show"], show, " ")
          l = "| f | reproduced | differ | refused (premise) | not checkable |"; s = "|---|---|---|---|---|"
          for (j = 1; j <= ns; j++) { l = l " " show[j] " |"; s = s "---|" }
          print l; print s
          n = split(scan, sp, "\n")
          for (i = 1; i <= n; i++) { split(sp[i], a, " "); h = a[1]; cr = cd = cx = cn = 0
            for (k = 1; k <= ni; k++) { v = V[h, ID[k]]; if (v == "reproduced") cr++; else if (v == "differs") cd++; else if (v ~ /^refused/) cx++; else cn++ }
            l = "| " a[2] (a[2] + 0 > S["mark"] / 1.4 && a[2] + 0 < S["mark"] * 1.4 ? " (≈ " S["mark-label"] ")" : "") " | " cr " | " cd " | " cx " | " cn " |"
            for (j = 1; j <= ns; j++) l = l " " short(V[h, show[j]]) " |"
            print l }
          # ---- why it differs
          print "\n## Why it differs\n"
          print fill(WHY)
          print ""; l = saved }
        if (!intable) print l
      } }
    function CNTD(   k, c) { c = 0; for (k = 1; k <= ni; k++) if (V["literal", ID[k]] == "differs") c++; return c }' ;;
*) echo "usage: hypreport.sh scan|md|readme ..." >&2; exit 2 ;;
esac

#!/usr/bin/env bash
# paper/claims.md, the report's generated texts and README's summary from the
# verdicts of the literal model and of the declared hypotheses (see
# paper/paper.mk). Every number and verdict they state comes from the
# verdict files; the prose around them is paper/findings.conf's templates.
#   hypreport.sh scan CONF LEDGER CDIR     the factor scan as text columns
#   hypreport.sh md CONF LEDGER CDIR       paper/claims.md on stdout
#   hypreport.sh tex CONF LEDGER CDIR      the same findings, hypotheses, scan and
#       paragraph "why it differs" as NAME<TAB>TEXT lines (NAME+ a table row, its
#       cells TAB-separated) for bin/claims --tex-text (paper/numbers.tex)
#   hypreport.sh readme-block CLAIMS_MD    README's summary block from paper/claims.md
#   hypreport.sh readme CLAIMS_MD README   writes that block between README's
#       <!-- ledger:begin --> and <!-- ledger:end --> markers (rewritten only if it changed)
# CDIR holds literal.md and literal.tsv (bin/claims on data/), <id>/claims.tsv
# for every hypothesis and scan point, and scan.txt. CONF is
# paper/hypotheses.conf, LEDGER paper/claims.conf; notes and the paragraph
# come from paper/findings.conf (beside CONF). Verdict files: id, verdict,
# ours, reason, kind (paper or own: an own check is not counted).
set -euo pipefail
mode=$1
here=$(dirname "$0")
# README's block: the section "Summary" of paper/claims.md (the headline count,
# the findings that differ, one line a hypothesis, the multistability onset;
# written by the md mode below) and the link to the whole table
readme_block() {
  awk '/^## Summary$/ { on = 1; next } on && /^## / { on = 0 }
    on { L[++n] = $0 }
    END { a = 1; while (a <= n && L[a] == "") a++; b = n; while (b >= a && L[b] == "") b--
      if (a > b) { print "hypreport.sh: " FILENAME " has no section Summary" > "/dev/stderr"; exit 2 }
      # the link goes on the headline line (README stays one page)
      print L[a] " Every claim with its value, criterion, reason and source: [paper/claims.md](paper/claims.md)."
      for (i = a + 1; i <= b; i++) print L[i] }' "$1"
}
case $mode in
  readme-block) readme_block "$2"; exit 0 ;;
  readme)
    md=$2 readme=$3
    t=$readme.tmp.$$
    grep -q '^<!-- ledger:begin -->$' "$readme" && grep -q '^<!-- ledger:end -->$' "$readme" ||
      { echo "hypreport.sh: $readme has no <!-- ledger:begin --> / <!-- ledger:end --> markers" >&2; exit 2; }
    readme_block "$md" > "$t.block"
    awk -v blk="$t.block" '/^<!-- ledger:begin -->$/ { print; while ((getline l < blk) > 0) print l; skip = 1; next }
      /^<!-- ledger:end -->$/ { skip = 0 }
      !skip { print }' "$readme" > "$t"
    rm -f "$t.block"
    if cmp -s "$t" "$readme"; then rm -f "$t"; else mv "$t" "$readme"; fi
    exit 0 ;;
esac
conf=$2 ledger=$3 cdir=$4
findings=$(dirname "$conf")/findings.conf
ids=$("$here/hypparams.sh" ids "$conf")
scan=$("$here/hypparams.sh" scan "$conf")
# every verdict file as "hyp<TAB>id<TAB>verdict<TAB>ours<TAB>reason<TAB>kind"
all() {
  awk -F'\t' -v OFS='\t' '{ print "literal", $1, $2, $3, $4, ($5 == "" ? "paper" : $5) }' "$cdir/literal.tsv"
  for h in $ids; do
    [ -f "$cdir/$h/claims.tsv" ] || { echo "hypreport.sh: $cdir/$h/claims.tsv is missing" >&2; exit 2; }
    awk -F'\t' -v OFS='\t' -v h="$h" '{ print h, $1, $2, $3, $4, ($5 == "" ? "paper" : $5) }' "$cdir/$h/claims.tsv"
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
  } }
# counts of hypothesis h over the statements of the paper (own checks apart)
function count4(h,   k, v) { cr = cd = cx = cn = 0
  for (k = 1; k <= ni; k++) { if (KIND[ID[k]] == "own") continue; v = V[h, ID[k]]
    if (v == "reproduced") cr++; else if (v == "differs") cd++; else if (v ~ /^refused/) cx++; else cn++ } }'
case $mode in
scan)
  all | awk -F'\t' -v conf="$conf" -v scan="$scan" "$AWK_COMMON"'
    { V[$1, $2] = $3; if ($1 == "literal") { ID[++ni] = $2; KIND[$2] = $6 } }
    END {
      load_conf(conf); ns = split(S["show"], show, " ")
      printf "# factor scan: f on the interaction (%s); claims reproduced, differ, refused (premise), not checkable\n", S["key"]
      printf "# then one column a shown claim: 1 reproduced, 0 differs, -1 refused, nan not checkable\n"
      printf "# f reproduced differs refused notcheckable"
      for (j = 1; j <= ns; j++) printf " %s", show[j]
      printf "\n# mark %s %s\n", S["mark"], S["mark-label"]
      n = split(scan, sp, "\n")
      for (i = 1; i <= n; i++) {
        split(sp[i], a, " "); h = a[1]; count4(h)
        printf "%s %d %d %d %d", a[2], cr, cd, cx, cn
        for (j = 1; j <= ns; j++) printf " %s", code(V[h, show[j]])
        printf "\n"
      } }' ;;
md|tex)
  all | awk -F'\t' -v mode="$mode" -v conf="$conf" -v ledger="$ledger" -v findings="$findings" \
      -v lit="$cdir/literal.md" -v scan="$scan" "$AWK_COMMON"'
    function short(v) { return v == "reproduced" ? "reproduced" : v == "differs" ? (mode == "md" ? "**differs**" : "differs") : v }
    function esc(s) { if (mode == "md") gsub(/\|/, "\\|", s); return s }
    function cell(h, id,   v) { if (!((h, id) in V)) return "—"  # (a literal-only row)
      v = V[h, id]
      if (v == V["literal", id]) return short(v)
      if (v ~ /^refused/) return "refused (premise)"
      return short(v) ": " esc(O[h, id]) }
    # the scan factors (as ranges) at which claim id has a verdict matching re
    function ranges(id, re,   i, n, a, out, f, lo, hi) {
      n = split(scan, sp, "\n"); out = ""; lo = ""
      for (i = 1; i <= n + 1; i++) {
        if (i <= n) { split(sp[i], a, " "); f = a[2] }
        if (i <= n && V[a[1], id] ~ re) { if (lo == "") lo = f; hi = f }
        else if (lo != "") { out = out (out != "" ? ", " : "") (lo == hi ? lo : lo "–" hi); lo = "" }
      }
      return out == "" ? "none of the scanned factors" : out }
    # what the simulations of Fig. 2 did under hypothesis h (claim dns-run-states:
    # counts of runs in the paper state, in another, not locked)
    function runs(h,   a, n) {
      if (V[h, "dns-run-states"] ~ /^refused/) return "refused (a run broke down or the configuration was refused)"
      n = split(O[h, "dns-run-states"], a, /, */)
      if (n != 3) return "—"
      return a[1] + 0 " in the paper'"'"'s state, " a[2] + 0 " in another, " a[3] + 0 " not locked" }
    function runcells(h,   a, n) {
      if (V[h, "dns-run-states"] ~ /^refused/) return "refused (premise)"
      n = split(O[h, "dns-run-states"], a, /, */)
      return n == 3 ? a[1] + 0 " / " a[2] + 0 " / " a[3] + 0 : "—" }
    function fill(t,   out, m, key, id, h, p) {
      out = ""
      while (match(t, /\{[a-z-]+:?[^}]*\}/)) {
        m = substr(t, RSTART + 1, RLENGTH - 2); out = out substr(t, 1, RSTART - 1); t = substr(t, RSTART + RLENGTH)
        key = m; sub(/:.*/, "", key); id = m; sub(/^[^:]*:?/, "", id); h = "literal"
        if ((p = index(id, "@")) > 0) { h = substr(id, p + 1); id = substr(id, 1, p - 1) }
        if (key == "ours") out = out (V[h, id] ~ /^refused/ ? "refused (premise)" : O[h, id])
        else if (key == "verdict") out = out V[h, id]
        else if (key == "reason") out = out RZ[h, id]
        else if (key == "title") out = out CF[id, "title"]
        else if (key == "scanf") out = out ranges(id, "^reproduced$")
        else if (key == "scanrefused") out = out ranges(id, "^refused")
        else if (key == "runs") out = out runs(id == "" ? "literal" : id)
        else if (key == "mark") out = out sprintf("%.4g", S["mark"])
        else if (key == "findings") out = out nf
        else if (key == "findings-differ") out = out nfd
        else if (key == "findings-differ-list") out = out FDL
        else out = out "{" m "}"
      }
      return out t }
    { V[$1, $2] = $3; O[$1, $2] = $4; RZ[$1, $2] = $5; if ($1 == "literal") { ID[++ni] = $2; KIND[$2] = $6 } }
    END {
      load_conf(conf)
      while ((getline l < ledger) > 0) {
        if (l ~ /^\[.*\]$/) cid = substr(l, 2, length(l) - 2)
        else if (l ~ /^finding[[:space:]]*=/) { f = l; sub(/^[^=]*=[[:space:]]*/, "", f); FD[cid] = f
          if (!(f in FSEEN)) { FSEEN[f] = 1; FL[++nf] = f } }
        else if (l ~ /^geometry[[:space:]]*=/) { g = l; sub(/^[^=]*=[[:space:]]*/, "", g); GEO[cid] = g }
        else if (l ~ /^paper[[:space:]]*=/) { g = l; sub(/^[^=]*=[[:space:]]*/, "", g); PAPER[cid] = g }
      }
      while ((getline l < findings) > 0) {
        if (l ~ /^note[[:space:]]*=/) { sub(/^[^=]*=[[:space:]]*/, "", l); k = l; sub(/[[:space:]]*\|.*/, "", k)
          sub(/^[^|]*\|[[:space:]]*/, "", l); NOTE[k] = l }
        else if (l ~ /^why[[:space:]]*=/) { sub(/^[^=]*=[[:space:]]*/, "", l); WHY = WHY (WHY != "" ? " " : "") l }
      }
      # ---- the findings: per hypothesis the counts of its rows; a finding differs under
      # H0 when one of its rows does
      nfd = 0; FDL = ""; FRL = ""
      for (q = 1; q <= nf; q++) { f = FL[q]; delete GS; nr = 0; var = ""
        for (j = 1; j <= nh; j++) { count4x = ""; cr = cd = cx = cn = 0
          for (k = 1; k <= ni; k++) if (FD[ID[k]] == f) { v = V[H[j], ID[k]]
            if (v == "reproduced") cr++; else if (v == "differs") cd++; else if (v ~ /^refused/) cx++; else cn++ }
          FC[q, j] = cr " / " cd " / " cx " / " cn
          if (j == 1 && cd) { nfd++; FDL = FDL (FDL != "" ? "; " : "") f }
          if (j == 1 && !cd && cr) FRL = FRL (FRL != "" ? "; " : "") f }
        for (k = 1; k <= ni; k++) if (FD[ID[k]] == f) { nr++; g = GEO[ID[k]]; if (!(g in GS)) { GS[g] = 1; var = var (var != "" ? "; " : "") g } }
        FN[q] = nr; FV[q] = var }
      for (q = 1; q <= nf; q++) FNOTE[q] = fill(NOTE[FL[q]])
      WHYF = fill(WHY)
      if (mode == "tex") { tex_out(); exit }
      # the literal table: header and summary as bin/claims wrote them, the hypothesis columns added
      while ((getline l < lit) > 0) {
        if (l ~ /^\| id \| claim/) {
          summary(); print "## Every claim\n"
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
          print "Columns H1–H3: the same ledger under the declared hypotheses of `paper/hypotheses.conf` (rerun data in `data/claims/<hypothesis>/`); a cell shows the verdict, and the value where the verdict is not the literal one. The headline count above is the literal model (H0); rows marked *(own check)* are not in any count."
          # ---- the hypotheses
          print "\n## Hypotheses\n"
          print "Declared before comparison (rule in `paper/hypotheses.conf`: one set of parameter changes a hypothesis, the same for every claim; no criterion changed). *Fixes*: claims that differ under H0 and are reproduced under the hypothesis; *breaks*: claims reproduced under H0 that are not under it. *Runs*: what the twelve direct simulations of Fig. 2 did (locked into the state the paper reports / locked into another / not locked by their end).\n"
          print "| hypothesis | reason | changes | reproduced | differ | refused (premise) | not checkable | runs | fixes | breaks |"
          print "|---|---|---|---|---|---|---|---|---|---|"
          for (j = 1; j <= nh; j++) { h = H[j]; fx = br = ""; count4(h)
            for (k = 1; k <= ni; k++) { if (KIND[ID[k]] == "own") continue; v = V[h, ID[k]]; lv = V["literal", ID[k]]
              if (lv == "differs" && v == "reproduced") fx = fx (fx != "" ? ", " : "") ID[k]
              if (lv == "reproduced" && v != "reproduced") br = br (br != "" ? ", " : "") ID[k] (v ~ /^refused/ ? " (refused)" : "") }
            printf "| %s | %s | %s | %d | %d | %d | %d | %s | %s | %s |\n", CF[h, "title"], esc(CF[h, "reason"]),
              SET[h] != "" ? SET[h] : "none", cr, cd, cx, cn, runcells(h), fx != "" ? fx : "—", br != "" ? br : "—" }
          # ---- findings
          print "\n## Findings\n"
          print "Rows of the table that test one statement of the paper in several variants (geometries, simulation against phase reduction, cycle) are one finding. Counts per finding: reproduced / differ / refused (premise) / not checkable.\n"
          l = "| finding | rows | variants | H0 literal |"; s = "|---|---|---|---|"
          for (j = 2; j <= nh; j++) { l = l " " CF[H[j], "title"] " |"; s = s "---|" }
          print l " note |"; print s "---|"
          for (q = 1; q <= nf; q++) {
            l = "| " esc(FL[q]) " | " FN[q] " | " esc(FV[q]) " |"
            for (j = 1; j <= nh; j++) l = l " " FC[q, j] " |"
            print l " " esc(FNOTE[q]) " |" }
          printf "\nUnder H0, %d of %d findings differ: %s. The %d *differs* rows of the headline count belong to them.\n", nfd, nf, FDL, 0 + CNTD()
          # ---- the factor scan
          print "\n## Factor scan\n"
          printf "The interaction alone multiplied by f (`%s`, the self-response as written) on a log grid from %s to %s; each f is one more hypothesis (`data/claims/scan-NN/`, its simulations as long as the literal ones). The marked factor is %s = %.4g. *Runs*: what the twelve simulations of Fig. 2 did (in the paper'"'"'s state / in another / not locked). Drawn in [figures/claims-scan.png](../figures/claims-scan.png).\n\n", S["key"], S["from"], S["to"], S["mark-label"], S["mark"]
          ns = split(S["show"], show, " ")
          l = "| f | reproduced | differ | refused (premise) | not checkable | runs |"; s = "|---|---|---|---|---|---|"
          for (j = 1; j <= ns; j++) { l = l " " show[j] " |"; s = s "---|" }
          print l; print s
          n = split(scan, sp, "\n")
          for (i = 1; i <= n; i++) { split(sp[i], a, " "); h = a[1]; count4(h)
            l = "| " a[2] (a[2] + 0 > S["mark"] / 1.4 && a[2] + 0 < S["mark"] * 1.4 ? " (≈ " S["mark-label"] ")" : "") " | " cr " | " cd " | " cx " | " cn " | " runcells(h) " |"
            for (j = 1; j <= ns; j++) l = l " " short(V[h, show[j]]) " |"
            print l }
          # ---- why it differs
          print "\n## Why it differs\n"
          print WHYF
          print ""; l = saved }
        if (!intable) print l
      } }
    # what a row measures: the clause of its reason after the first "; " (the first says
    # how the criterion failed), up to the next "; " or ": "
    function what(id,   r, p) { r = RZ["literal", id]; p = index(r, "; "); if (!p) return ""
      r = substr(r, p + 2); if ((p = index(r, "; ")) > 0) r = substr(r, 1, p - 1)
      if ((p = index(r, ": ")) > 0) r = substr(r, 1, p - 1)
      return r }
    # the section "Summary" (README quotes it: paper/hypreport.sh readme): the headline
    # count, a table of the findings that differ, one line a hypothesis, the onset
    function summary(   k, id, g, q, ng, j, m, f, h, fx, ns, n, own, a) {
      count4("literal"); own = 0
      for (k = 1; k <= ni; k++) if (KIND[ID[k]] == "own") own++
      print "## Summary\n"
      printf "**%d claims: %d reproduced, %d differ, %d not checkable%s** (the model as the paper writes it; %d own checks apart). A *differs* is a finding of the reproduction, not a failure of the build.\n", \
        cr + cd + cx + cn, cr, cd, cn, cx ? ", " cx " refused (premise)" : "", own
      # the rows that differ, grouped by finding and the value the paper gives
      ng = 0
      for (k = 1; k <= ni; k++) { id = ID[k]
        if (KIND[id] == "own" || V["literal", id] != "differs") continue
        f = FD[id]  # a variant row (id = an earlier row id + "-...") without a finding: that row finding
        if (f == "") for (j = 1; j <= ng; j++) for (m = 1; m <= GN[j]; m++)
          if (index(id, GR[j, m] "-") == 1) f = GF[j]
        g = f SUBSEP PAPER[id]
        if (!(g in GI)) { GI[g] = ++ng; GF[ng] = f; GP[ng] = PAPER[id]; GN[ng] = 0 }
        q = GI[g]; GR[q, ++GN[q]] = id }
      printf "%d of %d findings differ:\n\n| finding | the paper says | we find |\n|---|---|---|\n", nfd, nf
      for (q = 1; q <= ng; q++) { c = ""
        for (j = 1; j <= GN[q]; j++) { id = GR[q, j]; w = what(id)
          if (w == "" && GN[q] > 1) w = GEO[id]
          c = c (j > 1 ? "; " : "") O["literal", id] (w != "" ? " (" w ")" : "") }
        printf "| %s | %s | %s |\n", ((q > 1 && GF[q] == GF[q - 1]) ? "" : esc(GF[q])), esc(GP[q]), esc(c) }
      print "\nThe same ledger rerun under the declared readings of `paper/hypotheses.conf` (claims reproduced / differ / refused on a premise / not checkable; the simulations of Fig. 2 locked into the paper'"'"'s state / into another / not locked):"
      for (j = 2; j <= nh; j++) { h = H[j]; fx = ""; count4(h)
        for (k = 1; k <= ni; k++) { if (KIND[ID[k]] == "own") continue
          if (V["literal", ID[k]] == "differs" && V[h, ID[k]] == "reproduced") fx = fx (fx != "" ? ", " : "") "`" ID[k] "`" }
        printf "- **%s** (%s): %d / %d / %d / %d; runs %s; fixes %s\n", CF[h, "title"], SET[h] != "" ? SET[h] : "no change",
          cr, cd, cx, cn, runcells(h), fx != "" ? fx : "none" }
      ns = split(S["show"], show, " "); n = split(scan, sp, "\n"); c = ""
      for (j = 1; j <= ns; j++) c = c (j > 1 ? "; " : "") "`" show[j] "` " ranges(show[j], "^reproduced$")
      if (n > 0) printf "- **factor scan**, the interaction alone × f (`%s`, %d factors from %s to %s, `figures/claims-scan.png`), reproduced at: %s\n", S["key"], n, S["from"], S["to"], c
      if (("literal", "multistable-onset-frozen") in O) { split(O["literal", "multistable-onset-frozen"], a, /, */)
        printf "- **beyond the paper** (own check `multistable-onset-frozen`): in the frozen geometry multistability starts between μ = %s and %s (a bisection in μ, `paper/onset.sh`)\n", a[1], a[2] }
      print "" }
    # the texts of the report, as NAME<TAB>TEXT (NAME+: a table row, cells TAB-separated)
    function tex_out(   j, q, i, n, a, h, l, ns) {
      printf "why\t%s\n", WHYF
      printf "findings-n\t%d\nfindings-differ-n\t%d\n", nf, nfd
      # column counts of the tables of the report (hypotheses, shown claims of the scan)
      printf "findings-nhyp\t%d\nscan-nshow\t%d\n", nh, split(S["show"], tmp_, " ")
      printf "findings-differ-list\t%s\nfindings-reproduced-list\t%s\n", FDL, FRL
      l = "findings-head+\tfinding\trows"
      for (j = 1; j <= nh; j++) { t = CF[H[j], "title"]; sub(/ .*/, "", t); l = l "\t" t }
      print l
      for (q = 1; q <= nf; q++) { l = "findings-rows+\t" FL[q] "\t" FN[q]
        for (j = 1; j <= nh; j++) l = l "\t" FC[q, j]
        print l }
      for (j = 1; j <= nh; j++) { h = H[j]; count4(h); st = SET[h] != "" ? SET[h] : "none"; gsub(/`/, "", st)
        printf "hyp-rows+\t%s\t%s\t%d / %d / %d / %d\t%s\n", CF[h, "title"], st, cr, cd, cx, cn, runcells(h) }
      ns = split(S["show"], show, " ")
      l = "scan-head+\tf\tclaims\truns"
      for (j = 1; j <= ns; j++) l = l "\t" show[j]
      print l
      n = split(scan, sp, "\n")
      for (i = 1; i <= n; i++) { split(sp[i], a, " "); h = a[1]; count4(h)
        l = "scan-rows+\t" a[2] "\t" cr " / " cd " / " cx " / " cn "\t" runcells(h)
        for (j = 1; j <= ns; j++) l = l "\t" abbr(V[h, show[j]])
        print l }
    }
    function abbr(v) { return v == "reproduced" ? "rep." : v == "differs" ? "diff." : v ~ /^refused/ ? "ref." : "n.c." }
    function CNTD(   k, c) { c = 0; for (k = 1; k <= ni; k++) if (KIND[ID[k]] != "own" && V["literal", ID[k]] == "differs") c++; return c }' ;;
*) echo "usage: hypreport.sh scan|md|tex|readme|readme-block ..." >&2; exit 2 ;;
esac

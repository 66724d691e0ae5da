#!/usr/bin/env bash
# End-to-end checks of the Zenodo machinery, in seconds and without network:
#  - zenodo/fetch against a local HTTP server on 127.0.0.1 (python3 -m
#    http.server on a free port, started and stopped here, bounded by
#    `timeout`) serving fake records: correct MD5s, a wrong MD5, an unsafe
#    file name, a missing checksum, an unknown record;
#  - bin/zcompare on a record made here from small stage outputs, one entry
#    per importer format (CSV, TXT, .npy, HDF5) and per verdict (identical,
#    within tolerance, scaled by a constant, wrong shape, skipped), the
#    report and the overlay columns; a missing record is "skipped", never a
#    pass; bad manifests exit 2;
#  - zenodo/deposit.sh: tarball, manifest and checksums that verify, valid
#    .zenodo.json, byte-identical bundles from two runs.
set -u
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
srv_pid=
cleanup() {
  [ -n "$srv_pid" ] && kill "$srv_pid" 2> /dev/null && wait "$srv_pid" 2> /dev/null
  [ -n "${KEEP:-}" ] || rm -rf "$tmp"
}
trap cleanup EXIT
n=0
ok() { n=$((n + 1)); echo "ok $n - $*"; }
nok() { n=$((n + 1)); echo "not ok $n - $*"; }
check() { if eval "$1"; then ok "$2"; else nok "$2"; fi; }
for b in zcompare limitcycle prc gamma statemap h5cols; do
  [ -x bin/$b ] || { echo "not ok - bin/$b missing"; exit 1; }
done
md5() { md5sum < "$1" | cut -d' ' -f1; }

# ---- zenodo/fetch against a local server -----------------------------------------
# Debian's python3 (src/deps.sh installs it); a python3 earlier on PATH may
# be a version manager's shim, which costs 0.2 s a start.
PY=/usr/bin/python3
[ -x "$PY" ] || PY=$(command -v python3 || echo python3)
if ! command -v "$PY" > /dev/null || ! command -v curl > /dev/null; then
  echo "ok - skipped: fetch tests need python3 and curl # SKIP"
else
  srv=$tmp/srv
  mkdir -p "$srv/api/records" "$srv/files"
  printf 'x,y\n1,2\n3,4\n' > "$srv/files/a.csv"
  head -c 3000 /dev/urandom > "$srv/files/b.bin"
  # port 0: the OS picks a free port, the server prints it
  timeout 60 "$PY" -u -m http.server 0 --bind 127.0.0.1 --directory "$srv" > "$tmp/http.log" 2>&1 &
  srv_pid=$!
  port=
  for _ in $(seq 50); do
    port=$(sed -n 's/.* port \([0-9][0-9]*\).*/\1/p' "$tmp/http.log" | head -1)
    [ -n "$port" ] && break
    sleep 0.1
  done
  if [ -z "$port" ]; then
    nok "local HTTP server did not start: $(head -c 300 "$tmp/http.log")"
  else
    u=http://127.0.0.1:$port
    ma=$(md5 "$srv/files/a.csv") mb=$(md5 "$srv/files/b.bin")
    entry() { printf '{"key": "%s", "size": 1, "checksum": "%s", "links": {"self": "%s"}}' "$1" "$2" "$3"; }
    printf '{"id": 101, "metadata": {"title": "fake \\"record\\""}, "files": [%s, %s]}\n' \
      "$(entry a.csv "md5:$ma" "$u/files/a.csv")" "$(entry b.bin "md5:${mb^^}" "$u/files/b.bin")" > "$srv/api/records/101"
    printf '{"files": [%s, %s]}\n' "$(entry a.csv "md5:$ma" "$u/files/a.csv")" \
      "$(entry b.bin "md5:00000000000000000000000000000000" "$u/files/b.bin")" > "$srv/api/records/102"
    printf '{"files": [%s]}\n' "$(entry ../evil.csv "md5:$ma" "$u/files/a.csv")" > "$srv/api/records/103"
    printf '{"files": [{"key": "a.csv", "links": {"self": "%s"}}]}\n' "$u/files/a.csv" > "$srv/api/records/104"
    printf '{"files": []}\n' > "$srv/api/records/105"
    F() { ZENODO_URL=$u ZENODO_TIMEOUT=10 zenodo/fetch "$@"; }

    F -o "$tmp/r101" 101 2> "$tmp/f101.err"
    check '[ $? -eq 0 ] && cmp -s "$tmp/r101/a.csv" "$srv/files/a.csv" && cmp -s "$tmp/r101/b.bin" "$srv/files/b.bin"' \
      "fetch: both files of a good record downloaded byte-identical (upper-case MD5 accepted)"
    check '(cd "$tmp/r101" && md5sum -c --quiet MD5SUMS) && grep -q "fake" "$tmp/r101/record.json"' \
      "fetch: MD5SUMS verifies and record.json keeps the metadata"
    check '[ -z "$(ls -A "$tmp/r101" | grep part)" ]' "fetch: no .part files left behind"
    F -o "$tmp/r101" 10.5281/zenodo.101 2> "$tmp/f101b.err"
    check '[ $? -eq 0 ] && grep -q "already present" "$tmp/f101b.err"' "fetch: a DOI works; verified files are not downloaded again"

    F -o "$tmp/r102" 102 2> "$tmp/f102.err"
    rc=$?
    check "[ $rc -eq 1 ] && grep -q 'refused b.bin: MD5 $mb, the record says 0000' '$tmp/f102.err'" \
      "fetch: a wrong MD5 is refused (exit 1) and the message gives both sums"
    check '[ ! -e "$tmp/r102/b.bin" ] && [ -z "$(ls -A "$tmp/r102" | grep part)" ] && cmp -s "$tmp/r102/a.csv" "$srv/files/a.csv"' \
      "fetch: the mismatched file is removed (no partial file), the good one is kept"
    check '! grep -q "b.bin" "$tmp/r102/MD5SUMS"' "fetch: MD5SUMS lists only verified files"
    # a good file corrupted locally is fetched again and verified
    echo garbage > "$tmp/r101/a.csv"
    F -o "$tmp/r101" 101 2> /dev/null
    check '[ $? -eq 0 ] && cmp -s "$tmp/r101/a.csv" "$srv/files/a.csv"' "fetch: a corrupted local copy is replaced"

    F -o "$tmp/r103" 103 2> "$tmp/f103.err"
    check '[ $? -eq 1 ] && grep -q "unsafe name" "$tmp/f103.err" && [ ! -e "$tmp/evil.csv" ]' \
      "fetch: a file name with ../ is refused and nothing is written outside the directory"
    F -o "$tmp/r104" 104 2> "$tmp/f104.err"
    check '[ $? -eq 1 ] && grep -q "no md5 checksum" "$tmp/f104.err" && [ ! -e "$tmp/r104/a.csv" ]' \
      "fetch: a file without an MD5 in the metadata is refused"
    F -o "$tmp/r105" 105 2> "$tmp/f105.err"
    check '[ $? -eq 2 ] && grep -q "lists no files" "$tmp/f105.err"' "fetch: a record without files: exit 2"
    F -o "$tmp/r404" 999 2> "$tmp/f404.err"
    check '[ $? -eq 1 ] && grep -q "cannot fetch the metadata of record 999" "$tmp/f404.err" && [ ! -e "$tmp/r404/.record.json.part" ]' \
      "fetch: an unknown record (HTTP 404): exit 1, nothing left"
    F -o "$tmp/rx" abc 2> "$tmp/fx.err"
    check '[ $? -eq 2 ] && grep -q "not a Zenodo record number" "$tmp/fx.err"' "fetch: a malformed record id: exit 2"
    kill "$srv_pid" 2> /dev/null
    wait "$srv_pid" 2> /dev/null
    srv_pid=
  fi
fi

# ---- a record made from small stage outputs -------------------------------------------
d=$tmp/data rec=$tmp/rec
mkdir -p "$d" "$rec/sub"
bin/limitcycle -q -n 16 -o "$d/limitcycle.h5" > /dev/null
bin/prc -q -i "$d/limitcycle.h5" -o "$d/prc.h5" > /dev/null
bin/gamma -q -i "$d/prc.h5" --scene B -o "$d/gamma_B.h5" > /dev/null
bin/statemap -q -i "$d/prc.h5" --d-over-l 2.5 --n-theta1 5 --n-theta2 9 -o "$d/sm.h5" > /dev/null
bin/h5cols "$d/gamma_B.h5" /dphi /Gamma | awk 'NR == 1 {print "dphi,Gamma"; next} {print $1 "," $2}' > "$rec/gamma.csv"
bin/h5cols "$d/gamma_B.h5" /dphi /Gamma | awk 'NR > 1 {printf "%s %.17g\n", $1, $2 * (1 + 1e-9)}' > "$rec/sub/gamma_noisy.txt"
cp "$d/gamma_B.h5" "$rec/copy.h5"
bin/h5cols "$d/gamma_B.h5" /Gamma | awk 'NR > 1' > "$tmp/g.txt"
bin/h5cols --grid "$d/sm.h5" /theta1 /theta2 /state | awk '!/^#/ && NF == 3 {print $3}' > "$tmp/s.txt"
"$PY" - "$tmp/g.txt" "$tmp/s.txt" "$rec" <<'EOF'
import struct, sys
def npy(path, vals, shape, fmt="<f8"):
    sh = ", ".join(map(str, shape)) + ("," if len(shape) == 1 else "")
    hdr = "{'descr': '%s', 'fortran_order': False, 'shape': (%s), }" % (fmt, sh)
    hdr += " " * ((64 - (10 + len(hdr) + 1) % 64) % 64) + "\n"
    with open(path, "wb") as f:
        f.write(b"\x93NUMPY\x01\x00" + struct.pack("<H", len(hdr)) + hdr.encode())
        f.write(struct.pack(fmt[0] + "%d%s" % (len(vals), {"f8": "d", "i4": "i"}[fmt[1:]]), *vals))
g = [float(x) for x in open(sys.argv[1])]
s = [float(x) for x in open(sys.argv[2])]
npy(sys.argv[3] + "/gamma_scaled.npy", [157.08 * x for x in g], (len(g),))
npy(sys.argv[3] + "/state.npy", [int(x) for x in s], (5, 9), "<i4")
npy(sys.argv[3] + "/state_T.npy", [s[i * 9 + j] for j in range(9) for i in range(5)], (9, 5))
EOF
cat > "$tmp/manifest" <<'EOF'
# entries of the test record; '#' after a blank starts a comment
csv        gamma.csv#Gamma          gamma:gamma_B.h5:/Gamma   rtol=0 atol=0  overlay=g x=gamma:gamma_B.h5:/dphi
txt        sub/gamma_noisy.txt#2    gamma:gamma_B.h5:/Gamma   rtol=1e-8 atol=0
txt-tight  sub/gamma_noisy.txt#2    gamma:gamma_B.h5:/Gamma   rtol=1e-12 atol=0
npy        gamma_scaled.npy         gamma:gamma_B.h5:/Gamma   rtol=1e-6 atol=0
h5         copy.h5#/Gamma           gamma:gamma_B.h5:/Gamma   rtol=0 atol=0
h5attr     copy.h5#/@dGamma         gamma:gamma_B.h5@dGamma   rtol=0 atol=0
state      state.npy                statemap:sm.h5:/state     rtol=0 atol=0  overlay=st x=statemap:sm.h5:/theta1 y=statemap:sm.h5:/theta2
shape      state_T.npy              statemap:sm.h5:/state     rtol=0 atol=0
absent     nothere.csv#1            gamma:gamma_B.h5:/Gamma   rtol=0 atol=0
EOF
mkdir -p "$tmp/ov"
Z() { bin/zcompare --record "$rec" --data "$d" "$@"; }
Z -o "$tmp/report.md" --overlay "$tmp/ov" "$tmp/manifest" > "$tmp/z.out" 2> "$tmp/z.err"
rc=$?
check "[ $rc -eq 0 ]" "zcompare runs over the manifest (exit 0: differences are findings)"
line() { grep "^$1: " "$tmp/z.out"; }
check 'line csv | grep -q "^csv: identical: max abs 0, max rel 0"' "CSV column by header name: identical"
check 'line txt | grep -q "^txt: within tolerance: max abs [0-9.e-]*, max rel 1e-09"' "TXT column by number with 1e-9 noise: within tolerance (rtol 1e-8)"
check 'line txt-tight | grep -q "^txt-tight: differs: .*(rtol 1e-12, atol 0; [0-9]* of 17 outside)$"' \
  "the same beyond rtol 1e-12: differs, and a factor of 1 + 1e-9 is not reported as a factor"
check 'line npy | grep -q "^npy: differs: max abs [0-9.e-]*, max rel 156 .*record = ours x 157.08 (residual"' \
  ".npy scaled by 157.08: differs, the constant factor 157.08 reported"
check 'line h5 | grep -q "^h5: identical"' "HDF5 record dataset: identical"
check 'line h5attr | grep -q "^h5attr: identical"' "HDF5 record attribute against our attribute: identical"
check 'line state | grep -q "^state: identical"' "2-D int32 .npy state map: identical"
check 'line shape | grep -q "^shape: differs: shape (9, 5) of the record, (5, 9) of ours"' "transposed map: differs in shape"
check 'line absent | grep -q "^absent: skipped: record file not present (nothere.csv#1)"' "a file the record lacks: skipped"
check 'grep -q "^9 entries: 4 identical, 1 within tolerance, 3 differ, 1 skipped$" "$tmp/z.out"' "summary line counts the verdicts"
check 'grep -q "^| npy | .gamma_scaled.npy. (17,) | .gamma:gamma_B.h5:/Gamma. (17,) | differs | .* | 157.08 (residual" "$tmp/report.md"' \
  "the Markdown report has the factor column"
check '[ "$(grep -vc "^#" "$tmp/ov/g.txt")" = 17 ] && [ "$(awk "!/^#/ {print \$1; exit}" "$tmp/ov/g.txt")" = "$(bin/h5cols "$d/gamma_B.h5" /dphi | sed -n 2p)" ]' \
  "overlay of a 1-D entry: 17 lines 'x record ours' on our abscissa"
check '[ -f "$tmp/ov/st.txt" ] && [ "$(grep -vc "^#" "$tmp/ov/st.txt")" = 0 ]' "overlay of an identical map: no disagreeing cells"
# a record that is not there: skipped, never a pass
bin/zcompare --record "$tmp/none" --data "$d" -o "$tmp/none.md" "$tmp/manifest" > "$tmp/none.out"
check '[ $? -eq 0 ] && grep -q "^skipped: record not present ($tmp/none)" "$tmp/none.out" && grep -q "0 identical, 0 within tolerance, 0 differ, 9 skipped" "$tmp/none.out"' \
  "no record directory: 'skipped: record not present', all entries skipped, none passed"
check 'make -s --no-print-directory compare-zenodo ZENODO= 2>&1 | grep -q "^compare-zenodo: skipped: record not present"' \
  "make compare-zenodo without ZENODO reports 'skipped: record not present'"
mkdir -p "$tmp/emptyrec"
# (not the outer make's jobserver: its warning would be a second line)
env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s --no-print-directory compare-zenodo \
  ZENODO="$tmp/emptyrec" > "$tmp/empty.out" 2>&1
check '[ $? -eq 0 ] && grep -q "^compare-zenodo: skipped: record not present" "$tmp/empty.out" && [ "$(wc -l < "$tmp/empty.out")" = 1 ]' \
  "make compare-zenodo on an empty folder: one 'skipped: record not present' line (no simulations, no gnuplot warnings)"
[ "$(wc -l < "$tmp/empty.out")" = 1 ] || sed 's/^/#   /' "$tmp/empty.out" | head
# bad input: exit 2, message, no report written
bad() { # words description manifest-text
  printf '%s\n' "$3" > "$tmp/bad.manifest"
  rm -f "$tmp/bad.md"
  Z -o "$tmp/bad.md" "$tmp/bad.manifest" > /dev/null 2> "$tmp/bad.err"
  local rc=$?
  check "[ $rc -eq 2 ] && grep -q -- \"$1\" \"$tmp/bad.err\" && [ ! -e \"$tmp/bad.md\" ]" "zcompare $2: exit 2, names '$1', no report"
}
bad "needs both rtol= and atol=" "entry without tolerances" "csv gamma.csv#Gamma gamma:gamma_B.h5:/Gamma rtol=0"
bad "was written by bin/gamma" "ours of the wrong stage" "csv gamma.csv#Gamma prc:gamma_B.h5:/Gamma rtol=0 atol=0"
bad "has no dataset '/nope'" "missing dataset of ours" "csv gamma.csv#Gamma gamma:gamma_B.h5:/nope rtol=0 atol=0"
printf 'csv gamma.csv#nocol gamma:gamma_B.h5:/Gamma rtol=0 atol=0\n' > "$tmp/m2"
Z "$tmp/m2" > "$tmp/m2.out" 2>&1
check '[ $? -eq 1 ] && grep -q "unreadable record: .*no column named .nocol." "$tmp/m2.out"' "an unreadable record entry: reported, exit 1"

# ---- zenodo/deposit.sh ----------------------------------------------------------------
dep() { (cd "$tmp" && SOURCE_DATE_EPOCH=1767225600 "$OLDPWD/zenodo/deposit.sh" "$1" v-test data/limitcycle.h5 data/prc.h5 rec/gamma.csv) 2> "$tmp/dep.err"; }
dep out1
check '[ $? -eq 0 ] && [ -s "$tmp/out1/elastosync-reproduction.tar.gz" ]' "deposit: the tarball is built"
check '[ "$(tar -tzf "$tmp/out1/elastosync-reproduction.tar.gz" | tr "\n" " ")" = "data/limitcycle.h5 data/prc.h5 rec/gamma.csv " ]' \
  "deposit: the tarball holds the files, sorted"
check '(cd "$tmp/out1" && md5sum -c --quiet MD5SUMS && sha256sum -c --quiet SHA256SUMS)' "deposit: MD5SUMS and SHA256SUMS verify"
mkdir -p "$tmp/x" && tar -xzf "$tmp/out1/elastosync-reproduction.tar.gz" -C "$tmp/x"
check 'awk -F"\t" -v d="$tmp/x" "NR > 1 {c = \"sha256sum < \" d \"/\" \$1; c | getline s; close(c); split(s, a, \" \"); if (a[1] != \$4) bad = 1; n++} END {exit bad || n != 3}" "$tmp/out1/MANIFEST.tsv"' \
  "deposit: MANIFEST.tsv has the SHA-256 of every extracted file"
check '"$PY" -c "import json,sys; m = json.load(open(sys.argv[1])); assert m[\"upload_type\"] == \"dataset\" and m[\"version\"] == \"v-test\" and m[\"creators\"]" "$tmp/out1/.zenodo.json"' \
  "deposit: .zenodo.json is valid JSON with the Zenodo fields"
dep out2
check 'cmp -s "$tmp/out1/elastosync-reproduction.tar.gz" "$tmp/out2/elastosync-reproduction.tar.gz" && cmp -s "$tmp/out1/MD5SUMS" "$tmp/out2/MD5SUMS"' \
  "deposit: two runs give byte-identical bundles"
(cd "$tmp" && "$OLDPWD/zenodo/deposit.sh" out3 v data/missing.h5) > /dev/null 2> "$tmp/dep3.err"
check '[ $? -eq 2 ] && grep -q "missing.h5. is missing" "$tmp/dep3.err" && [ ! -e "$tmp/out3" ]' "deposit: a missing input: exit 2, nothing built"

#!/usr/bin/env bash
# zenodo/deposit.sh: a deposit-ready bundle of this reproduction.
#   zenodo/deposit.sh OUTDIR VERSION FILE...
# OUTDIR receives
#   elastosync-reproduction.tar.gz  the FILEs (data, figures, ledger), byte-
#                                   reproducible: sorted names, fixed mtime
#                                   and owner, gzip without a time stamp
#   MANIFEST.tsv                    path, bytes, MD5, SHA-256 of every FILE
#   .zenodo.json                    deposit metadata (Zenodo legacy API)
#   MD5SUMS, SHA256SUMS             of the three files above (md5sum -c)
# SOURCE_DATE_EPOCH (default 2026-01-01T00:00:00Z) sets the tarball's mtimes.
set -u
die() { echo "zenodo/deposit.sh: $*" >&2; exit 2; }
[ $# -ge 3 ] || die "usage: zenodo/deposit.sh OUTDIR VERSION FILE..."
out=$1 version=$2
shift 2
for f in "$@"; do [ -f "$f" ] || die "'$f' is missing (run make all && make claims)"; done
epoch=${SOURCE_DATE_EPOCH:-1767225600}
mkdir -p "$out" || die "cannot create '$out'"
tar_name=elastosync-reproduction.tar.gz
tmp=$out/.$tar_name.tmp.$$
trap 'rm -f "$tmp" "$out"/.*.tmp.$$' EXIT
printf '%s\n' "$@" | LC_ALL=C sort > "$out/.list.tmp.$$"
LC_ALL=C tar --create --format=gnu --no-recursion --sort=name --mtime="@$epoch" --owner=0 \
  --group=0 --numeric-owner --mode='u+rw,go+r,go-w' --files-from="$out/.list.tmp.$$" |
  gzip -n -9 > "$tmp" || die "tar failed"
mv "$tmp" "$out/$tar_name"
{
  printf 'path\tbytes\tmd5\tsha256\n'
  while read -r f; do
    printf '%s\t%s\t%s\t%s\n' "$f" "$(wc -c < "$f" | tr -d ' ')" "$(md5sum < "$f" | cut -d' ' -f1)" \
      "$(sha256sum < "$f" | cut -d' ' -f1)"
  done < "$out/.list.tmp.$$"
} > "$out/MANIFEST.tsv.tmp.$$" && mv "$out/MANIFEST.tsv.tmp.$$" "$out/MANIFEST.tsv"
summary=
[ -f paper/claims.md ] && summary=$(sed -n 's/^\([0-9]* claims: [^.]*\)\. A .*/\1/p' paper/claims.md)
esc() { printf '%s' "$1" | sed -e 's/\\/\\\\/g' -e 's/"/\\"/g'; }
cat > "$out/.zenodo.json.tmp.$$" <<JSON
{
  "upload_type": "dataset",
  "title": "elastosync: a reproduction of Tomiie & Uchida (2026), Dynamical Theory of Elastic Synchronization of Cardiomyocytes (data and figures)",
  "version": "$(esc "$version")",
  "creators": [{"name": "elastosync contributors"}],
  "description": "HDF5 outputs of every stage (smoothed Green tensor, compliance, limit cycle, phase sensitivity, coupling functions, direct simulations, state maps, distance decay), the figures (Figs. 1-6), and the claims ledger that checks the paper's statements against them. $(esc "${summary:+Ledger: $summary.}") Built by make zenodo-deposit; MANIFEST.tsv lists the MD5 and SHA-256 of every file in the tarball.",
  "keywords": ["cardiomyocytes", "elastic synchronization", "phase reduction", "Rayleigh oscillator", "reproduction"],
  "related_identifiers": [
    {"identifier": "arXiv:2604.13391", "relation": "references", "scheme": "arxiv"},
    {"identifier": "10.5281/zenodo.19547028", "relation": "references", "scheme": "doi"}
  ],
  "notes": "Fill in creators and license before publishing."
}
JSON
mv "$out/.zenodo.json.tmp.$$" "$out/.zenodo.json"
(cd "$out" && md5sum "$tar_name" MANIFEST.tsv .zenodo.json > MD5SUMS &&
  sha256sum "$tar_name" MANIFEST.tsv .zenodo.json > SHA256SUMS) || die "checksums failed"
rm -f "$out/.list.tmp.$$"
echo "zenodo/deposit.sh: $out/$tar_name ($# files, $(wc -c < "$out/$tar_name" | tr -d ' ') bytes), MANIFEST.tsv, .zenodo.json, MD5SUMS, SHA256SUMS" >&2

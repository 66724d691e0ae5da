#!/usr/bin/env bash
# Programs load only what they use: the stages that draw nothing record no
# cairo (nor its 40-odd dependencies) among their shared libraries; only
# the figure and column programs do.
set -u
cd "$(dirname "$0")/.."
BIN=${BINDIR:-bin}
draws=" fig1 h5cols pdfdate "
for p in "$BIN"/*; do
  [ -x "$p" ] && [ -f "$p" ] || continue
  name=$(basename "$p")
  [[ $draws == *" $name "* ]] && continue
  if readelf -d "$p" 2>/dev/null | grep -q 'NEEDED.*libcairo'; then
    echo "not ok - $name links cairo but draws nothing"
  else
    echo "ok - $name does not link cairo ($(readelf -d "$p" | grep -c NEEDED) shared libraries)"
  fi
done

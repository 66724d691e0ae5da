#!/bin/sh
# Installs missing Debian packages, or, without root, prints the one
# apt-get line to run and fails. Without arguments: what the build needs
# (the Makefile calls it when a probe fails). With arguments:
#   src/deps.sh --for "make paper" PKG...   (other targets' own packages)
set -u
what="elastosync"
if [ "${1:-}" = "--for" ]; then
  what="$2"
  shift 2
fi
if [ $# -gt 0 ]; then
  PKGS="$*"
else
  PKGS="build-essential pkg-config libgsl-dev libhdf5-dev hdf5-tools libcairo2-dev gnuplot-nox libcmocka-dev fonts-dejavu-core strace curl python3 jq help2man groff-base"
fi
missing=""
for p in $PKGS; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
  echo "elastosync: $what needs Debian packages. Install them with:" >&2
  echo "  sudo apt-get install -y$missing" >&2
  exit 1
fi
echo "elastosync: installing Debian packages for $what:$missing" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >&2 || { echo "elastosync: apt-get update failed" >&2; exit 1; }
apt-get install -y -qq --no-install-recommends $missing >&2 || { echo "elastosync: apt-get install failed" >&2; exit 1; }

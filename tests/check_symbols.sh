#!/usr/bin/env bash
# Every symbol the libraries export carries the project prefix es_ (nm scan).
set -u
BUILD=${BUILD:-build}
for lib in "$BUILD"/libelastosync-core.a "$BUILD"/libelastosync-io.a "$BUILD"/libelastosync-report.a; do
  [ -f "$lib" ] || { echo "not ok - $lib is missing"; continue; }
  bad=$(nm -g --defined-only "$lib" | awk 'NF==3 {print $3}' | grep -v '^es_' | grep -v '^__odr_asan\.' | sort -u)
  if [ -z "$bad" ]; then
    echo "ok - every exported symbol of $lib starts with es_ ($(nm -g --defined-only "$lib" | awk 'NF==3' | wc -l) symbols)"
  else
    echo "not ok - exported symbols of $lib without the es_ prefix:"; echo "$bad" | sed 's/^/#   /'
  fi
done

#!/usr/bin/env bash
# The layering rule, by an include scan: src/core includes only core
# headers, GSL, OpenMP and the C library; src/io may add core; src/report
# may add io and core (and HDF5, cairo); src/bin may include anything.
# A header's layer is the folder it lives in.
set -u
cd "$(dirname "$0")/.."
# header name -> layer (looked up in a table: no subshell an include)
declare -A layer_of
for l in report io core; do # the first layer listed wins on a name clash
  for h in src/$l/*.h; do [ -f "$h" ] && layer_of[${h##*/}]=$l; done
done
# system headers core may use: the C library (pthread_once is in libc since
# glibc 2.34), math, GSL and OpenMP
core_system='^(gsl/.*|omp\.h|assert\.h|complex\.h|ctype\.h|errno\.h|float\.h|inttypes\.h|limits\.h|math\.h|stdarg\.h|stdbool\.h|stddef\.h|stdint\.h|stdio\.h|stdlib\.h|string\.h|time\.h|quadmath\.h|pthread\.h)$'
bad=0 n=0
for l in core io report; do
  case $l in core) allowed="core" ;; io) allowed="core io" ;; report) allowed="core io report" ;; esac
  for f in src/$l/*.[ch]; do
    while read -r inc; do
      n=$((n + 1))
      hl=${layer_of[$inc]:-system}
      if [ "$hl" = system ]; then
        if [ "$l" = core ] && ! [[ $inc =~ $core_system ]]; then
          echo "not ok - $f includes <$inc>: core may include only GSL, OpenMP and libc headers"; bad=$((bad + 1))
        fi
      elif ! [[ " $allowed " == *" $hl "* ]]; then
        echo "not ok - $f ($l) includes $inc of the $hl layer"; bad=$((bad + 1))
      fi
    done < <(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]\([^>"]*\)[>"].*/\1/p' "$f")
  done
done
[ "$bad" -eq 0 ] && echo "ok - layering: $n includes of src/core, src/io, src/report respect core < io < report"
# The command-line parameter struct lives in the CLI layer only.
if grep -n 'es_params\b' src/core/*.[ch] > /dev/null; then
  echo "not ok - src/core mentions es_params: $(grep -ln 'es_params\b' src/core/*.[ch] | tr '\n' ' ')"
else
  echo "ok - src/core does not know the command-line parameter struct"
fi
# The core names quantities ("tmax: ..."), not options: no option spelling
# in its strings (es_cli_fail turns a leading key into the option).
opt=$(grep -n '"[^"]*\(^\|[ (]\)-\(-[a-z]\|[a-z]/--\)' src/core/*.c | grep -v '^[^:]*:[0-9]*:[[:space:]]*/\?\*' | head -5)
if [ -n "$opt" ]; then
  echo "not ok - src/core names command-line options in its messages: $opt"
else
  echo "ok - src/core's messages name quantities, not command-line options"
fi

#!/bin/sh
# The --help of a program as it is installed, for help2man (src/install.mk
# links this script as elastosync-NAME and sets ES_BIN=bin/NAME): the usage
# lines name elastosync-NAME, and every program the text names as bin/PROG
# is called elastosync-PROG, as installed.
me=${0##*/}
stage=${me#elastosync-}
"$ES_BIN" "$@" 2>&1 | sed -e "s#^\([Uu]sage: \|  or: \|[[:space:]]\{1,\}\)$stage #\1$me #" \
  -e 's#\bbin/\([A-Za-z0-9_]\{1,\}\)#elastosync-\1#g'

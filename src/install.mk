# make install / uninstall (included by the top Makefile).
#   make programs && make install PREFIX=/usr/local DESTDIR=/tmp/stage
# installs every program as elastosync-NAME (bin/NAME in the checkout keeps
# its name; bin/sweep too once `make sweep` has built it), a man page for
# each under the same name (generated from its --help), the core library
# with its headers and a pkg-config file (for C programs that call the
# physics: examples/dgamma.c). uninstall removes exactly those files (give it
# the same PREFIX and DESTDIR). Only the core library is installed: io and
# report are the stages' glue, not an API. doc/install.md is the user's guide.
PREFIX     ?= /usr/local
# GNU names in lower case: BINDIR is already where the build puts programs.
bindir     ?= $(PREFIX)/bin
libdir     ?= $(PREFIX)/lib
includedir ?= $(PREFIX)/include
mandir     ?= $(PREFIX)/share/man
pkgconfigdir ?= $(libdir)/pkgconfig

# The directories go into elastosync.pc and make's word lists: each must be
# absolute (a relative PREFIX would install into the checkout and write
# "prefix=relpfx" for pkg-config) and free of blanks and quotes. DESTDIR may
# hold blanks: every recipe quotes it (but no single quote).
ES_INSTALL_DIRS := PREFIX bindir libdir includedir mandir pkgconfigdir
ifneq ($(filter install uninstall,$(MAKECMDGOALS)),)
$(foreach v,$(ES_INSTALL_DIRS),$(if $(or $(findstring ',$($(v))),$(findstring ",$($(v))),$(word 2,$($(v)))),\
  $(error $(v)='$($(v))' holds a blank or a quote, which pkg-config flags cannot carry; give another directory)))
$(foreach v,$(ES_INSTALL_DIRS),$(if $(filter /%,$($(v))),,\
  $(error $(v)=$($(v)) is not an absolute path; give one, e.g. $(v)=$(CURDIR)/$($(v)))))
$(if $(findstring ',$(DESTDIR)),$(error DESTDIR='$(DESTDIR)' holds a single quote; give another directory))
endif

# The version the programs print: ES_VERSION, from VERSION (top Makefile).
# help2man dates the pages; a fixed date keeps them reproducible (the paper's).
ES_MAN_EPOCH ?= 1767225600
ES_CORE_H := $(wildcard src/core/*.h)
# bin/sweep needs MPI (make sweep): installed when it is there or being made
ES_STAGES := $(patsubst src/bin/%.c,%,$(BIN_SRC)) \
  $(if $(or $(wildcard $(BINDIR)/sweep),$(filter sweep,$(MAKECMDGOALS))),sweep)
ES_PROGS  := $(addprefix $(BINDIR)/,$(ES_STAGES))
ES_MANS   := $(patsubst %,$(BUILD)/man/elastosync-%.1,$(ES_STAGES))
ES_PC     := $(BUILD)/elastosync.pc

.PHONY: install uninstall man es-pc-force
man: $(ES_MANS)

# NAME line: the first line of --help that is neither the usage synopsis
# (some stages print several usage lines) nor indented, without the input
# remark and cut at the first ';' outside parentheses. help2man is not asked
# for --version (the report stages have none): the version comes from here.
# It reads --help through src/manhelp.sh linked as elastosync-NAME, so the
# page names the program as installed (and no bin/).
ES_MAN_NAME := !/^[Uu]sage:/ && !/^[ \t]/ && NF { s = $$0; sub(/ \(input:[^)]*\)/, "", s); \
  for (i = 1; i <= length(s); i++) { c = substr(s, i, 1); d += (c == "(") - (c == ")"); \
    if (c == ";" && d == 0) { s = substr(s, 1, i - 1); break } } \
  sub(/\.$$/, "", s); print s; exit }
$(BUILD)/man/elastosync-%.1: $(BINDIR)/% src/manhelp.sh
	@mkdir -p '$(@D)/installed'
	ln -sf '$(abspath src/manhelp.sh)' '$(@D)/installed/elastosync-$*'
	export ES_BIN='$(abspath $<)'; \
	name=$$('$(@D)/installed/elastosync-$*' --help | awk '$(ES_MAN_NAME)'); \
	SOURCE_DATE_EPOCH=$(ES_MAN_EPOCH) TZ=UTC help2man -N --no-discard-stderr \
	  --version-string=$(ES_VERSION) -n "$$name" -o '$@.tmp' '$(@D)/installed/elastosync-$*' && \
	  mv '$@.tmp' '$@' || { rm -f '$@.tmp'; false; }

# Rewritten on every make run but replaced only when its text changes: it
# depends on PREFIX/libdir, which no file records.
ES_PC_LIBDIR := $(patsubst $(PREFIX)/%,$${prefix}/%,$(libdir))
ES_PC_INCDIR := $(patsubst $(PREFIX)/%,$${prefix}/%,$(includedir))
$(ES_PC): es-pc-force
	@mkdir -p '$(@D)'
	@printf '%s\n' 'prefix=$(PREFIX)' 'libdir=$(ES_PC_LIBDIR)' 'includedir=$(ES_PC_INCDIR)' '' \
	  'Name: elastosync' \
	  'Description: elastic coupling of contractile cells: compliance, phase reduction, coupling function' \
	  'Version: $(ES_VERSION)' \
	  '# a static library: what it calls must be in plain --libs, hence Requires' \
	  'Requires: gsl' \
	  'Cflags: -I$${includedir}/elastosync' \
	  'Libs: -L$${libdir} -lelastosync-core -fopenmp -lm' > '$@.new'
	@cmp -s '$@.new' '$@' && rm -f '$@.new' || mv '$@.new' '$@'

install: $(ES_PROGS) $(LIB_CORE) $(ES_CORE_H) $(ES_MANS) $(ES_PC)
	install -d '$(DESTDIR)$(bindir)' '$(DESTDIR)$(libdir)' '$(DESTDIR)$(pkgconfigdir)' \
	  '$(DESTDIR)$(includedir)/elastosync' '$(DESTDIR)$(mandir)/man1'
	for p in $(ES_STAGES); do \
	  install -m 755 '$(BINDIR)'/$$p '$(DESTDIR)$(bindir)'/elastosync-$$p || exit 1; done
	install -m 644 '$(LIB_CORE)' '$(DESTDIR)$(libdir)'
	install -m 644 $(ES_CORE_H) '$(DESTDIR)$(includedir)/elastosync'
	install -m 644 '$(ES_PC)' '$(DESTDIR)$(pkgconfigdir)'
	install -m 644 $(ES_MANS) '$(DESTDIR)$(mandir)/man1'

# The directories are shared with other packages; only our own include
# directory goes, and only when it is empty. sweep is removed whether or not
# it is built now.
uninstall:
	for p in $(sort $(ES_STAGES) sweep); do \
	  rm -f '$(DESTDIR)$(bindir)'/elastosync-$$p '$(DESTDIR)$(mandir)/man1'/elastosync-$$p.1; done
	rm -f '$(DESTDIR)$(libdir)/$(notdir $(LIB_CORE))' '$(DESTDIR)$(pkgconfigdir)/elastosync.pc'
	for h in $(notdir $(ES_CORE_H)); do rm -f '$(DESTDIR)$(includedir)/elastosync'/$$h; done
	[ ! -d '$(DESTDIR)$(includedir)/elastosync' ] || \
	  rmdir --ignore-fail-on-non-empty '$(DESTDIR)$(includedir)/elastosync'

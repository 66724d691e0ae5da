# make install / uninstall (included by the top Makefile).
#   make programs && make install PREFIX=/usr/local DESTDIR=/tmp/stage
# installs the programs, the core library with its headers and a pkg-config
# file (for C programs that call the physics: examples/dgamma.c), and one man
# page a stage generated from its --help. uninstall removes exactly those
# files (give it the same PREFIX and DESTDIR). Only the core library is
# installed: io and report are the stages' glue, not an API.
PREFIX     ?= /usr/local
# GNU names in lower case: BINDIR is already where the build puts programs.
bindir     ?= $(PREFIX)/bin
libdir     ?= $(PREFIX)/lib
includedir ?= $(PREFIX)/include
mandir     ?= $(PREFIX)/share/man
pkgconfigdir ?= $(libdir)/pkgconfig

# The version the programs print (one definition, in es_params.c).
# (read by make itself: the word after "ES_VERSION", quoted)
ES_VERSION := $(patsubst ES_VERSION="%",%,$(filter ES_VERSION="%",$(subst \
  ES_VERSION$(es_blank)",ES_VERSION=",$(file <src/io/es_params.c))))
# help2man dates the pages; a fixed date keeps them reproducible (the paper's).
ES_MAN_EPOCH ?= 1767225600
ES_CORE_H := $(wildcard src/core/*.h)
ES_STAGES := $(patsubst src/bin/%.c,%,$(BIN_SRC))
ES_MANS   := $(patsubst %,$(BUILD)/man/%.1,$(ES_STAGES))
ES_PC     := $(BUILD)/elastosync.pc

.PHONY: install uninstall man es-pc-force
man: $(ES_MANS)

# NAME line: the first line of --help that is neither the usage synopsis
# (some stages print several usage lines) nor indented, without the input
# remark and cut at the first ';' outside parentheses. help2man is not asked
# for --version (the report stages have none): the version comes from here.
ES_MAN_NAME := !/^usage:/ && !/^[ \t]/ && NF { s = $$0; sub(/ \(input:[^)]*\)/, "", s); \
  for (i = 1; i <= length(s); i++) { c = substr(s, i, 1); d += (c == "(") - (c == ")"); \
    if (c == ";" && d == 0) { s = substr(s, 1, i - 1); break } } \
  sub(/\.$$/, "", s); print s; exit }
$(BUILD)/man/%.1: $(BINDIR)/%
	@mkdir -p $(@D)
	name=$$($< --help 2>&1 | awk '$(ES_MAN_NAME)'); \
	SOURCE_DATE_EPOCH=$(ES_MAN_EPOCH) TZ=UTC help2man -N --no-discard-stderr \
	  --version-string=$(ES_VERSION) -n "$$name" -o $@.tmp $< && mv $@.tmp $@ \
	  || { rm -f $@.tmp; false; }

# Rewritten on every make run but replaced only when its text changes: it
# depends on PREFIX/libdir, which no file records.
ES_PC_LIBDIR := $(patsubst $(PREFIX)/%,$${prefix}/%,$(libdir))
ES_PC_INCDIR := $(patsubst $(PREFIX)/%,$${prefix}/%,$(includedir))
$(ES_PC): es-pc-force
	@mkdir -p $(@D)
	@printf '%s\n' 'prefix=$(PREFIX)' 'libdir=$(ES_PC_LIBDIR)' 'includedir=$(ES_PC_INCDIR)' '' \
	  'Name: elastosync' \
	  'Description: elastic coupling of contractile cells: compliance, phase reduction, coupling function' \
	  'Version: $(ES_VERSION)' \
	  '# a static library: what it calls must be in plain --libs, hence Requires' \
	  'Requires: gsl' \
	  'Cflags: -I$${includedir}/elastosync' \
	  'Libs: -L$${libdir} -lelastosync-core -fopenmp -lm' > $@.new
	@cmp -s $@.new $@ && rm -f $@.new || mv $@.new $@

install: $(BINS) $(LIB_CORE) $(ES_CORE_H) $(ES_MANS) $(ES_PC)
	install -d $(DESTDIR)$(bindir) $(DESTDIR)$(libdir) $(DESTDIR)$(pkgconfigdir) \
	  $(DESTDIR)$(includedir)/elastosync $(DESTDIR)$(mandir)/man1
	install -m 755 $(BINS) $(DESTDIR)$(bindir)
	install -m 644 $(LIB_CORE) $(DESTDIR)$(libdir)
	install -m 644 $(ES_CORE_H) $(DESTDIR)$(includedir)/elastosync
	install -m 644 $(ES_PC) $(DESTDIR)$(pkgconfigdir)
	install -m 644 $(ES_MANS) $(DESTDIR)$(mandir)/man1

# The directories are shared with other packages; only our own include
# directory goes, and only when it is empty.
uninstall:
	rm -f $(addprefix $(DESTDIR)$(bindir)/,$(ES_STAGES)) \
	  $(DESTDIR)$(libdir)/$(notdir $(LIB_CORE)) \
	  $(addprefix $(DESTDIR)$(includedir)/elastosync/,$(notdir $(ES_CORE_H))) \
	  $(DESTDIR)$(pkgconfigdir)/elastosync.pc \
	  $(addprefix $(DESTDIR)$(mandir)/man1/,$(addsuffix .1,$(ES_STAGES)))
	[ ! -d $(DESTDIR)$(includedir)/elastosync ] || rmdir --ignore-fail-on-non-empty $(DESTDIR)$(includedir)/elastosync

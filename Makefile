# elastosync: `make all` regenerates the paper's figures, `make check` runs
# every test. Missing Debian packages are installed by src/deps.sh.
SHELL := /bin/bash
.DELETE_ON_ERROR:
.SUFFIXES:

# ---- dependencies: probe, install when missing ----------------------------
# Plain pkg-config calls: a make run that has nothing to do costs 27 ms of
# CPU with them and 26 ms with the one-shell answer cache they replaced
# (farm-bench --vs, 20 pairs), not worth a second parser.
DEPS_PROBE := pkg-config --exists gsl hdf5 cairo cmocka && command -v gnuplot >/dev/null \
              && command -v h5dump >/dev/null && command -v cc >/dev/null \
              && command -v jq >/dev/null && command -v help2man >/dev/null \
              && command -v groff >/dev/null && echo ok
ifneq ($(shell $(DEPS_PROBE)),ok)
  ifneq ($(shell src/deps.sh >&2 && echo ok),ok)
    $(error missing Debian packages (see the message above))
  endif
endif
es_empty :=
es_blank := $(es_empty) $(es_empty)
es_pkg = $(shell pkg-config --$(1))

CC      := gcc
OPT     ?= -O2
CFLAGS  ?= $(OPT) -g
# Determinism: no FMA contraction, no -march=native.
# (override: a CFLAGS given on the command line keeps them too)
override CFLAGS += -std=c11 -Wall -Wextra -ffp-contract=off -fopenmp -D_DEFAULT_SOURCE
# The layers (the include scan tests/check_layers.sh keeps them apart):
#   src/core    the physics: includes only core headers, GSL, OpenMP and libc
#   src/io      parameters and CLI, HDF5 readers/writers, atomic files
#   src/report  claims ledger, plots, trade-off study, Zenodo import
#   src/bin     thin stage mains
LAYERS   := core io report
CPPFLAGS := $(addprefix -Isrc/,$(LAYERS)) -Ibuild $(call es_pkg,cflags gsl hdf5 cairo)
# --as-needed: a program records only the shared libraries it calls (the
# stages that draw nothing do not load cairo).
# HDF5 from its static archive where Debian ships one (libhdf5-dev does):
# the shared libhdf5 loads libcurl, GnuTLS, Kerberos and LDAP for its S3
# driver, 30 libraries loaded at every start of every stage (the tests
# start the stages ~1000 times). Same library code, same files.
ES_HDF5_LIBS := $(call es_pkg,libs hdf5)
ES_HDF5_A := $(firstword $(wildcard $(addsuffix /libhdf5.a,$(patsubst -L%,%,$(filter -L%,$(ES_HDF5_LIBS))))))
ifneq ($(ES_HDF5_A),)
  ES_HDF5_LIBS := $(ES_HDF5_A) -lsz -lz -ldl
endif
LDLIBS  := -Wl,--as-needed $(call es_pkg,libs gsl cairo) $(ES_HDF5_LIBS) -lm
# gold where binutils has it: it links a stage program in half the time of
# ld.bfd (0.14 against 0.27 s; the tests link ~55 programs). Same code.
ES_LD := $(if $(shell command -v ld.gold),-fuse-ld=gold)
override LDFLAGS += -fopenmp $(ES_LD)
BUILD   ?= build
# Where the programs go (the -O0 and sanitizer builds put theirs elsewhere).
BINDIR  ?= bin

# One static library a layer; $(LIB) is all three in link order.
es_layer_src = $(wildcard src/$(1)/*.c)
es_layer_obj = $(patsubst src/$(1)/%.c,$(BUILD)/$(1)/%.o,$(call es_layer_src,$(1)))
LIB_SRC  := $(foreach l,$(LAYERS),$(call es_layer_src,$(l)))
LIB_OBJ  := $(foreach l,$(LAYERS),$(call es_layer_obj,$(l)))
LIB_CORE := $(BUILD)/libelastosync-core.a
LIB_IO   := $(BUILD)/libelastosync-io.a
LIB_REPORT := $(BUILD)/libelastosync-report.a
LIB      := $(LIB_REPORT) $(LIB_IO) $(LIB_CORE)
# bin/sweep needs MPI: built by `make sweep` only (src/sweep.mk)
BIN_SRC  := $(filter-out src/bin/sweep.c,$(wildcard src/bin/*.c))
BINS     := $(patsubst src/bin/%.c,$(BINDIR)/%,$(BIN_SRC))
TEST_SRC := $(wildcard tests/test_*.c)
TESTS    := $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRC))

# The version (one line in VERSION, read by make itself) and the revision;
# build/revision.h rewritten (through a temporary name of its own: tests run
# makes in this tree side by side) only when one of them changes; one shell,
# bash builtins but git.
ES_VERSION := $(strip $(file <VERSION))
GIT_REV := $(shell r=$$(git describe --always --dirty 2>/dev/null) || r=unknown; \
  h="#define ES_VERSION \"$(ES_VERSION)\""$$'\n'"#define ES_GIT_REVISION \"$$r\""; f=$(BUILD)/revision.h; \
  { [ -d $(BUILD) ] || mkdir -p $(BUILD); } && \
  { [ -f $$f ] && [ "$$(< $$f)" = "$$h" ] || { echo "$$h" > $$f.new.$$$$ && mv $$f.new.$$$$ $$f; }; }; \
  echo "$$r")

.PHONY: all programs check clean distclean bench
.DEFAULT_GOAL := all

programs: $(BINS)

$(BUILD)/%.o: src/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -MMD -MP -c $< -o $@
$(BUILD)/io/es_params.o: $(BUILD)/revision.h
$(BUILD)/bin $(BUILD)/tests $(sort bin $(BINDIR)):
	mkdir -p $@
# objects of the programs are not intermediate files: keep them
.SECONDARY: $(patsubst src/bin/%.c,$(BUILD)/bin/%.o,$(BIN_SRC))

$(LIB_CORE): $(call es_layer_obj,core)
$(LIB_IO): $(call es_layer_obj,io)
$(LIB_REPORT): $(call es_layer_obj,report)
$(LIB):
	rm -f $@ && ar rcs $@ $^

$(BUILD)/bin/%.o: src/bin/%.c | $(BUILD)/bin
	$(CC) $(CPPFLAGS) $(CFLAGS) -MMD -MP -c $< -o $@
# The stage programs need the core and io layers only; the reporting
# programs (ledger, figures, trade-off, Zenodo, columns for gnuplot) also
# the report layer. (An -O0 or sanitizer build of the stages then compiles
# no reporting code.)
REPORT_PROGS := claims fig1 h5cols pdfdate tradeoff zcompare
es_prog_libs = $(if $(filter $(REPORT_PROGS),$(1)),$(LIB),$(LIB_IO) $(LIB_CORE))
.SECONDEXPANSION:
$(BINDIR)/%: $(BUILD)/bin/%.o $$(call es_prog_libs,$$*) | $(BINDIR)
	$(CC) $(LDFLAGS) $< $(call es_prog_libs,$*) $(LDLIBS) -o $@

# The tests' own code at -O1 (they test the library, which keeps its -O2;
# 24 programs compile in 6.7 s instead of 8.0). private: the libraries they
# depend on are not built with it.
$(BUILD)/tests/%: private OPT := -O1
# (the dependency file through a temporary name: the makes that tests run in
# this tree read it while another make may be compiling a test)
$(BUILD)/tests/%: tests/%.c $(LIB) tests/es_test.h | $(BUILD)/tests
	$(CC) $(CPPFLAGS) $(CFLAGS) $(LDFLAGS) -Itests -MMD -MP -MF $@.d.tmp $< $(LIB) $(LDLIBS) -lcmocka -o $@ && \
	  mv $@.d.tmp $@.d

# make check: the libraries, the programs and the two test programs the
# scripts use as tools first (a make of its own with one job a core unless
# this make was given -j: then its jobserver is shared); then the tests, side
# by side (tests/run_tests.sh, TEST_JOBS), while one more make compiles the
# other test programs (ES_TEST_BUILD: the runner holds the unit tests back
# until it is done).
ES_JOBS ?= $(shell nproc 2>/dev/null || echo 2)
ES_E2E_TOOLS := $(BUILD)/tests/test_h5_schema $(BUILD)/tests/test_store_checks
.PHONY: es-check-prereq
es-check-prereq: $(LIB) $(BINS) $(ES_E2E_TOOLS)
check:
	@$(MAKE) --no-print-directory $(if $(filter -j%,$(MAKEFLAGS)),,-j$(ES_JOBS)) es-check-prereq
	@BUILD=$(BUILD) ES_TEST_BUILD="$(MAKE) -k -s --no-print-directory BUILD=$(BUILD) $(TESTS)" \
	  tests/run_tests.sh

clean:
	rm -rf $(BUILD) bin figures/*.pdf figures/*.png paper/reproduction.pdf paper/numbers.tex
	find data -mindepth 1 -maxdepth 1 ! -name params -exec rm -rf {} +

-include $(wildcard $(foreach l,$(LAYERS) bin tests,$(BUILD)/$(l)/*.d))

# ---- the figure pipeline -----------------------------------------------------
include figures/pipeline.mk
-include tests/bench/bench.mk
-include tests/bench/culture.mk
-include paper/paper.mk
# make fuzz, make check-asan
-include tests/fuzz/fuzz.mk
# make install / uninstall, the pkg-config file, man pages, the example
-include src/install.mk
# make sweep: bin/sweep on Open MPI
-include src/sweep.mk

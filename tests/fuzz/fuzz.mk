# Included by the top Makefile.
#
#   make fuzz        libFuzzer (clang) on the parameter-file parser and on the
#                    HDF5 readers, FUZZ_SECONDS per target (default 600);
#                    corpora in $(FUZZ_BUILD)/corpus/<target>, crashing inputs
#                    in $(FUZZ_BUILD)/crashes/. A crash found here is copied to
#                    tests/fuzz/regressions/<target>/, where
#                    tests/test_fuzz_regressions.c replays it in `make check`.
#   make check-asan  the whole test suite (unit tests, end-to-end scripts)
#                    against a build with -fsanitize=address,undefined in
#                    $(ASAN_BUILD); any sanitizer report fails the run.
#
# Neither is part of `make check` or `make all`.

.PHONY: fuzz fuzz-deps fuzz-build check-asan es-test-binaries

FUZZ_SECONDS ?= 600
FUZZ_BUILD   ?= build/fuzz
FUZZ_CC      ?= clang
FUZZ_TARGETS := params h5 h5content
# UBSan findings abort (they count as crashes); leaks are reported too.
FUZZ_SAN     := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_CFLAGS  := -O1 -g -std=c11 -ffp-contract=off -fopenmp -D_DEFAULT_SOURCE $(FUZZ_SAN)
FUZZ_LIB_OBJ := $(patsubst src/%.c,$(FUZZ_BUILD)/%.o,$(LIB_SRC))

fuzz-deps:
	@tests/fuzz/deps.sh

$(FUZZ_BUILD)/%.o: src/%.c | fuzz-deps
	@mkdir -p $(@D)
	$(FUZZ_CC) $(CPPFLAGS) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@

$(FUZZ_BUILD)/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_LIB_OBJ)
	$(FUZZ_CC) $(CPPFLAGS) $(FUZZ_CFLAGS) -fsanitize=fuzzer $< $(FUZZ_LIB_OBJ) $(LDLIBS) -o $@

.SECONDARY: $(FUZZ_LIB_OBJ)
fuzz-build: $(addprefix $(FUZZ_BUILD)/fuzz_,$(FUZZ_TARGETS))
-include $(wildcard $(foreach l,$(LAYERS),$(FUZZ_BUILD)/$(l)/*.d))

# Seeds: the parameter files in tests/fuzz/seeds/params and, for the HDF5
# readers, real (small) outputs of the stages plus the stored regressions.
fuzz: fuzz-build $(BINS)
	@set -e; d=$(FUZZ_BUILD); mkdir -p $$d/seeds/h5 $$d/crashes; \
	$(BINDIR)/limitcycle -q -n 8 -o $$d/seeds/h5/limitcycle.h5 > /dev/null; \
	$(BINDIR)/prc -q -n 8 -o $$d/seeds/h5/prc.h5 > /dev/null; \
	$(BINDIR)/prc -q -n 16 --mu 3 --method direct -o $$d/seeds/h5/prc_mu3.h5 > /dev/null; \
	$(BINDIR)/compliance -q -o $$d/seeds/h5/compliance.h5 > /dev/null; \
	rc=0; for t in $(FUZZ_TARGETS); do \
	  mkdir -p $$d/corpus/$$t; \
	  seeds="tests/fuzz/regressions/$$t"; \
	  [ $$t = params ] && seeds="$$seeds tests/fuzz/seeds/params"; \
	  [ $$t = h5 ] && seeds="$$seeds $$d/seeds/h5"; \
	  [ $$t = h5content ] && seeds="$$seeds tests/fuzz/seeds/h5content"; \
	  before=$$(ls $$d/crashes | grep -c "^$$t-" || true); \
	  echo "fuzz: $$t for $(FUZZ_SECONDS) s (log: $$d/fuzz_$$t.log)"; \
	  rm -rf $$d/tmp; mkdir -p $$d/tmp; \
	  ES_FUZZ_TMP=$(CURDIR)/$$d/tmp ASAN_OPTIONS=$${ASAN_OPTIONS:-allocator_may_return_null=1} \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/lsan.supp \
	  $$d/fuzz_$$t -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
	    -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -artifact_prefix=$$d/crashes/$$t- $$d/corpus/$$t $$seeds > $$d/fuzz_$$t.log 2>&1 || true; \
	  rm -rf $$d/tmp; \
	  after=$$(ls $$d/crashes | grep -c "^$$t-" || true); \
	  echo "  $$t: $$(grep -E '^#[0-9]+' $$d/fuzz_$$t.log | tail -1)"; \
	  echo "  $$t: corpus $$(ls $$d/corpus/$$t | wc -l) inputs, $$((after - before)) new crashing inputs"; \
	  [ "$$after" -eq "$$before" ] || { rc=1; echo "fuzz: $$t FOUND CRASHES: $$d/crashes/$$t-* (log: $$d/fuzz_$$t.log)"; }; \
	done; exit $$rc

# ---- sanitizers ------------------------------------------------------------------
# ASan reports go to $(ASAN_BUILD)/reports (exit status 99); UBSan ignores
# log_path when combined with ASan, so its reports go to stderr (exit status
# 98), where the test logs keep them: both are searched after the run.
ASAN_BUILD := build/asan
ASAN_SAN   := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer

# Programs, library and unit tests of the current BUILD/BINDIR (used below).
es-test-binaries: $(LIB) $(BINS) $(TESTS)

# The end-to-end scripts call bin/<stage> relative to the tree they live in,
# so they run in a shadow tree: every top-level entry of the work tree linked
# (build/ too: the scripts build and read there), except bin/ (here: the
# sanitizer programs) and the scratch data/; build-asan is the BUILD of the
# sanitizer library and unit tests.
# tests/ is linked file by file, because check_symbols.sh is replaced there:
# ASan adds __odr_asan.<global> symbols to the library, so the es_ prefix rule
# is checked on the normal build's library (what it is about) instead.
check-asan: $(LIB)
	@set -e; a=$(ASAN_BUILD); rm -rf $$a/tree; mkdir -p $$a/tree/tests; \
	CFLAGS="-O1 -g $(ASAN_SAN)" LDFLAGS="$(ASAN_SAN)" \
	  $(MAKE) --no-print-directory BUILD=$$a/build BINDIR=$$a/tree/bin es-test-binaries; \
	for e in *; do \
	  case $$e in bin|data|tests) ;; *) ln -sfn "$(CURDIR)/$$e" $$a/tree/$$e ;; esac; \
	done; \
	for e in tests/*; do ln -sfn "$(CURDIR)/$$e" $$a/tree/$$e; done; \
	rm $$a/tree/tests/check_symbols.sh; \
	printf '#!/usr/bin/env bash\n# check-asan: the prefix rule on the normal library ($(LIB))\nBUILD=%s exec bash %s\n' \
	  "$(CURDIR)/$(BUILD)" "$(CURDIR)/tests/check_symbols.sh" > $$a/tree/tests/check_symbols.sh; \
	mkdir -p $$a/tree/data; \
	[ -d data/params ] && ln -sfn "$(CURDIR)/data/params" $$a/tree/data/params; \
	ln -sfn "$(CURDIR)/$$a/build" $$a/tree/build-asan; \
	echo "check-asan: test suite against $$a/tree/bin (ASan + UBSan)"; \
	rm -rf $$a/reports; mkdir -p $$a/reports; rc=0; \
	( cd $$a/tree && \
	  ASAN_OPTIONS=detect_leaks=1:exitcode=99:log_path=$(CURDIR)/$$a/reports/asan \
	  LSAN_OPTIONS=suppressions=$(CURDIR)/tests/fuzz/lsan.supp \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=98 \
	  BUILD=build-asan tests/run_tests.sh ) || rc=1; \
	found=$$( { grep -l -E 'ERROR: |runtime error' $$a/reports/*; \
	  grep -l -E 'runtime error:|ERROR: (Address|Leak|Undefined)Sanitizer' $$a/build/test-logs/*; } 2>/dev/null || true); \
	if [ -n "$$found" ]; then \
	  rc=1; echo "check-asan: sanitizer findings:"; \
	  for f in $$found; do echo "== $$f"; head -30 "$$f"; done; \
	else echo "check-asan: no sanitizer finding ($$(ls $$a/reports | wc -l) notes in $$a/reports:" \
	  "suppressed libhdf5 leaks, refused allocations of the out-of-memory cases)"; fi; \
	exit $$rc

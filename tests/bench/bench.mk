# Included by the top Makefile (after figures/pipeline.mk, whose DATA,
# FIGDIR, PARAMS, PAPER, ES_BIN, es_cols and es_gnuplot it reuses).
#   make tradeoff   speed against accuracy of every numerical knob:
#                   $(DATA)/tradeoff.h5, $(DATA)/tradeoff.md (the table) and
#                   $(FIGDIR)/tradeoff.{pdf,png}
#   make bench      each stage at the paper's settings, the two 1°x1° state
#                   maps, DNS steps per second and the NumPy/SciPy peers
#                   (tests/bench/statemap_peer*.py), the cost of the 1° x1
#                   simulation-verified map (bin/sweep --dry-run, when built)
#                   and the lock criterion's false-lock rate (lockcheck):
#                   $(DATA)/bench.h5 and $(DATA)/bench.md; then the layer
#                   against the half-space (callgrind counts: kernel per call,
#                   table, the 1° maps): $(DATA)/bench_layer.md
#   make timings    times make all and make check in a clean clone of HEAD and
#                   writes the table into doc/timings.md (with $(DATA)/bench.md
#                   if make bench has run); tests/bench/timings.sh
# None is a test: nothing in `make check` asserts on time.
.PHONY: tradeoff bench timings

# ---- trade-off study -------------------------------------------------------------
TRADEOFF_KNOBS := kernel_closed kernel_quadrature kernel_fft far_switch rtol n cheb \
                  dns_rk4 dns_adaptive statemap

tradeoff: $(DATA)/tradeoff.h5 $(FIGDIR)/tradeoff.pdf $(FIGDIR)/tradeoff.png

# the table $(DATA)/tradeoff.md is written beside the HDF5 file
$(DATA)/tradeoff.h5: $(ES_BIN)/tradeoff $(PARAMS)/paper.conf
	$(Q)mkdir -p $(DATA) && $(ES_BIN)/tradeoff $(PAPER) -o $@ >/dev/null

$(DATA)/tradeoff_%.txt: $(DATA)/tradeoff.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema tradeoff $< /$*/time /$*/error /$*/is_default /$*/is_reference)

$(FIGDIR)/tradeoff.pdf $(FIGDIR)/tradeoff.png: $(FIGDIR)/tradeoff.%: tests/bench/tradeoff.gp \
    $(foreach k,$(TRADEOFF_KNOBS),$(DATA)/tradeoff_$(k).txt) $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,)

# ---- benchmarks --------------------------------------------------------------------
BENCH_BIN := $(BUILD)/bench/bench
$(BUILD)/bench:
	mkdir -p $@
$(BENCH_BIN): tests/bench/bench.c $(LIB) | $(BUILD)/bench
	$(CC) $(CPPFLAGS) $(CFLAGS) $(LDFLAGS) -MMD -MP $< $(LIB) $(LDLIBS) -o $@
-include $(BUILD)/bench/bench.d
BENCH_LAYER_BIN := $(BUILD)/bench/bench_layer
$(BENCH_LAYER_BIN): tests/bench/bench_layer.c $(LIB) | $(BUILD)/bench
	$(CC) $(CPPFLAGS) $(CFLAGS) $(LDFLAGS) -MMD -MP $< $(LIB) $(LDLIBS) -o $@
-include $(BUILD)/bench/bench_layer.d
LOCKCHECK_BIN := $(BUILD)/bench/lockcheck
$(LOCKCHECK_BIN): tests/bench/lockcheck.c $(LIB) | $(BUILD)/bench
	$(CC) $(CPPFLAGS) $(CFLAGS) $(LDFLAGS) -MMD -MP $< $(LIB) $(LDLIBS) -o $@
-include $(BUILD)/bench/lockcheck.d

# Always re-measured (a benchmark, not a build product).
bench: $(BENCH_BIN) $(BENCH_LAYER_BIN) $(LOCKCHECK_BIN) programs
	$(Q)mkdir -p $(DATA) && BUILD=$(BUILD) BIN=$(ES_BIN) DATA=$(DATA) PARAMS=$(PARAMS) \
	  tests/bench/bench.sh
	$(Q)BUILD=$(BUILD) BIN=$(ES_BIN) DATA=$(DATA) PARAMS=$(PARAMS) tests/bench/bench_layer.sh

# Always re-measured; the clone is of the committed HEAD.
timings:
	$(Q)DATA=$(DATA) tests/bench/timings.sh

# Included by the top Makefile.
#   make sweep   bin/sweep, the parameter-sweep stage on Open MPI (Debian's
#                openmpi-bin and libopenmpi-dev, installed here when missing;
#                `make all` does not need them). Tests: tests/e2e_sweep.sh
#                (skipped when bin/sweep cannot be built).
.PHONY: sweep sweep-deps
MPICC ?= mpicc
SWEEP_BIN := $(BINDIR)/sweep

sweep: $(SWEEP_BIN)

sweep-deps:
	@command -v $(MPICC) > /dev/null || src/deps.sh --for "make sweep" openmpi-bin libopenmpi-dev

$(BUILD)/bin/sweep.o: src/bin/sweep.c | sweep-deps $(BUILD)/bin
	OMPI_CC=$(CC) $(MPICC) $(CPPFLAGS) $(CFLAGS) -MMD -MP -c $< -o $@
$(SWEEP_BIN): $(BUILD)/bin/sweep.o $(LIB) | $(BINDIR)
	OMPI_CC=$(CC) $(MPICC) $(LDFLAGS) $< $(LIB) $(LDLIBS) -o $@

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

# ---- make sweep-science: the simulation-verified state maps at d/l = 2.5 -----------
# Direct simulations from four initial phase differences a cell at the
# literal coupling (x1, the 1-degree map) and at x10 and x157 = 2 pi sigma^2
# (5-degree grids). Every run ends locked by the lock criterion, drifting
# (a full 2 pi, or not locked by the cap tmax = 1e8) or broken down
# (doc/sweeps.md); runs are projective bursts of the full model with M from
# the interpolants. ~0.1 core-hours in all (--dry-run predicts it).
# Checkpointed in $(DATA)/sweep/*.ckpt: an interrupted run continues.
# SWEEP_NP ranks.
SWEEP_NP  ?= 2
SWEEP_DIR := $(DATA)/sweep
# coupling:tmax:n_theta1:n_theta2
SWEEP_RUNS := 1:1e8:91:181 10:1e8:19:37 157:1e8:19:37
es_sw = $(word $(2),$(subst :, ,$(filter $(1):%,$(SWEEP_RUNS))))
.PHONY: sweep-science
sweep-science: $(foreach r,$(SWEEP_RUNS),$(SWEEP_DIR)/dns_x$(firstword $(subst :, ,$(r))).h5) \
               $(FIGDIR)/sweep_agreement.pdf $(FIGDIR)/sweep_agreement.png
$(SWEEP_DIR)/dns_x%.h5: $(SWEEP_BIN) $(PARAMS)/paper.conf
	$(Q)mkdir -p $(SWEEP_DIR) && OMP_NUM_THREADS=1 mpirun --allow-run-as-root --oversubscribe \
	  -np $(SWEEP_NP) $(SWEEP_BIN) -q $(PAPER) --method dns --d-over-l 2.5 --coupling-scale $* \
	  --axis theta1=0:90deg:$(call es_sw,$*,3) --axis theta2=0:180deg:$(call es_sw,$*,4) \
	  --tmax $(call es_sw,$*,2) --stop state --integration projective --compliance chebyshev \
	  --tile 1 --checkpoint $(SWEEP_DIR)/dns_x$*.ckpt -o $@ > $@.log
SWEEP_ATTRS := fraction_agree_all mean_agreement fraction_multistable_dns \
               fraction_intermediate_dns fraction_drifting fraction_multistable_phase \
               fraction_runs_drifting drift_rate_rel_error_median fraction_breakdown_dns \
               points_computed cost_steps
$(SWEEP_DIR)/agreement.txt: $(foreach r,$(SWEEP_RUNS),$(SWEEP_DIR)/dns_x$(firstword $(subst :, ,$(r))).h5) $(ES_BIN)/h5cols
	$(Q){ echo "# coupling $(SWEEP_ATTRS)"; for f in $(filter %.h5,$^); do \
	  c=$${f##*_x}; printf '%s' "$${c%.h5}"; \
	  for a in $(SWEEP_ATTRS); do printf ' %s' "$$($(ES_BIN)/h5cols --attr $$a $$f)"; done; echo; \
	  done; } > $@.tmp && mv $@.tmp $@
$(FIGDIR)/sweep_agreement.pdf $(FIGDIR)/sweep_agreement.png: $(FIGDIR)/sweep_agreement.%: \
    figures/sweep_agreement.gp $(SWEEP_DIR)/agreement.txt $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,)

# ---- make test-deps: the optional packages of the full test suite ------------------
# What make check uses beyond the build's own packages, so that nothing skips
# (.ci/run installs them; doc/ci.md): Open MPI (tests/e2e_sweep.sh), Slurm and
# munge (tests/e2e_slurm.sh starts a single-node Slurm), poppler-utils (the
# PDF checks of tests/e2e_paper.sh) and the TeX packages of make paper.
.PHONY: test-deps slurm-deps
slurm-deps:
	@src/deps.sh --for "the Slurm test" slurm-wlm munge openmpi-bin libopenmpi-dev
test-deps:
	@src/deps.sh --for "the full test suite" openmpi-bin libopenmpi-dev slurm-wlm munge poppler-utils
	@paper/texdeps.sh

# ---- make culture-mpi: bin/culture-mpi, the culture stage on Open MPI ranks --------
# (the same source as bin/culture, with the MPI communication table; tiles
# over ranks, the same bytes at any number of ranks: tests/e2e_culture.sh)
.PHONY: culture-mpi
CULTURE_MPI_BIN := $(BINDIR)/culture-mpi
culture-mpi: $(CULTURE_MPI_BIN)
$(BUILD)/bin/culture-mpi.o: src/bin/culture.c | sweep-deps $(BUILD)/bin
	OMPI_CC=$(CC) $(MPICC) $(CPPFLAGS) $(CFLAGS) -DES_CULTURE_MPI -MMD -MP -c $< -o $@
$(CULTURE_MPI_BIN): $(BUILD)/bin/culture-mpi.o $(LIB_IO) $(LIB_CORE) | $(BINDIR)
	OMPI_CC=$(CC) $(MPICC) $(LDFLAGS) $< $(LIB_IO) $(LIB_CORE) $(LDLIBS) -o $@

# paper/paper.mk, included by the top Makefile after figures/pipeline.mk (it
# uses that file's DATA, PARAMS, PAPER, SCENES, MAP_DS, DATA_H5, FIGS, ES_BIN).
#   make claims      the extra runs of the ledger into $(DATA)/claims/, then
#                    paper/claims.md (bin/claims on paper/claims.conf), README's block and
#                    doc/findings.md, energetics.md, noise.md (paper/docs/ filled in)
#   make paper       paper/reproduction.pdf (pdflatex; paper/texdeps.sh installs
#                    the Debian TeX packages as root); not part of `make all`
#   make compare-zenodo ZENODO=dir, make zenodo-deposit: zenodo/zenodo.mk
CLAIMS_DATA   := $(DATA)/claims
CLAIMS_LEDGER := paper/claims.conf
CLAIMS_PARAMS := paper/params
# ---- extra runs of the ledger (what the paper leaves ambiguous) ---------------------
# Coupling functions in the frozen geometry and on the self-response cycle.
$(CLAIMS_DATA)/gamma_%_frozen.h5: $(ES_BIN)/gamma $(DATA)/prc.h5 $(PARAMS)/paper.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/gamma $(PAPER_CYCLE) -i $(DATA)/prc.h5 --scene $* \
	  --geometry frozen -o $@ >/dev/null
$(CLAIMS_DATA)/gamma_%_self.h5: $(ES_BIN)/gamma $(DATA)/prc.h5 $(PARAMS)/paper.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/gamma $(PAPER_CYCLE) -i $(DATA)/prc.h5 --scene $* \
	  --cycle self -o $@ >/dev/null
# One direct simulation per scene (the first Δφ0 of fig2-<S>.conf, same dt
# and duration as Fig. 2) in the frozen geometry and with the phase model on
# the self-response cycle.
es_dns_args = --scene $(1) --dt $(call es_conf,fig2-$(1),dt) --tmax $(call es_conf,fig2-$(1),tmax) \
  --dphi0 $(firstword $(call es_dphi0,$(1)))
$(CLAIMS_DATA)/dns_%_frozen.h5: $(ES_BIN)/dns $(DATA)/prc.h5 $(PARAMS)/paper.conf \
                                $(PARAMS)/fig2-$$*.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/dns $(PAPER_CYCLE) -i $(DATA)/prc.h5 \
	  $(call es_dns_args,$*) --geometry frozen -o $@ >/dev/null
$(CLAIMS_DATA)/dns_%_self.h5: $(ES_BIN)/dns $(DATA)/prc.h5 $(PARAMS)/paper.conf \
                              $(PARAMS)/fig2-$$*.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/dns $(PAPER_CYCLE) -i $(DATA)/prc.h5 \
	  $(call es_dns_args,$*) --cycle self -o $@ >/dev/null
# State maps of Fig. 3 in the frozen geometry.
$(CLAIMS_DATA)/statemap_%_frozen.h5: $(ES_BIN)/statemap $(DATA)/prc.h5 $(PARAMS)/paper.conf \
                                     $(PARAMS)/fig3.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/statemap $(PAPER_CYCLE) -i $(DATA)/prc.h5 --d-over-l $* \
	  --n-theta1 $(call es_conf,fig3,n-theta1) --n-theta2 $(call es_conf,fig3,n-theta2) \
	  --geometry frozen -o $@ >/dev/null
# The maps of Fig. 3 with every cell computed (--every-cell: no mirror cell
# copied), for the exchange-symmetry claim: it compares cells computed apart.
$(CLAIMS_DATA)/statemap_%_every.h5: $(ES_BIN)/statemap $(DATA)/prc.h5 $(PARAMS)/paper.conf \
                                    $(PARAMS)/fig3.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/statemap $(PAPER_CYCLE) -i $(DATA)/prc.h5 --d-over-l $* \
	  --n-theta1 $(call es_conf,fig3,n-theta1) --n-theta2 $(call es_conf,fig3,n-theta2) \
	  --every-cell -o $@ >/dev/null
# Fig. 4's sweep in the frozen geometry, and a sweep far beyond it.
$(CLAIMS_DATA)/decay_frozen.h5: $(ES_BIN)/decay $(DATA)/prc.h5 $(PARAMS)/paper.conf \
                                $(PARAMS)/fig4.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/decay $(PAPER_CYCLE) -i $(DATA)/prc.h5 \
	  --params $(PARAMS)/fig4.conf --geometry frozen -o $@ >/dev/null
$(CLAIMS_DATA)/decay_far.h5: $(ES_BIN)/decay $(DATA)/prc.h5 $(PARAMS)/paper.conf \
                             $(CLAIMS_PARAMS)/decay-far.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/decay $(PAPER_CYCLE) -i $(DATA)/prc.h5 \
	  --params $(CLAIMS_PARAMS)/decay-far.conf -o $@ >/dev/null

# The noise thresholds at d/l = 2 and CV 1 % (bin/noise, phase model), for
# the literal model (lit) and with k' inside the interaction (kp).
$(CLAIMS_DATA)/noise_lit_%.h5: $(ES_BIN)/noise $(DATA)/prc.h5 $(PARAMS)/paper.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/noise $(PAPER) -q -i $(DATA)/prc.h5 --scene $* \
	  --d-over-l 2 --beat-cv 0.01 --d-min 40 --d-max 400 --n-d 9 -o $@ >/dev/null
$(CLAIMS_DATA)/noise_kp_%.h5: $(ES_BIN)/noise $(DATA)/prc.h5 $(PARAMS)/paper.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/noise $(PAPER) -q -i $(DATA)/prc.h5 --scene $* \
	  --d-over-l 2 --beat-cv 0.01 --d-min 40 --d-max 400 --n-d 9 --coupling-scale 157.08 -o $@ >/dev/null

# Elastic energies of the scenes in the frozen geometry, and at μ = 10 (beyond
# the paper: the relaxation cycle, n = 512 phases, computed in memory).
$(CLAIMS_DATA)/energy_%_frozen.h5: $(ES_BIN)/energy $(DATA)/prc.h5 $(PARAMS)/paper.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/energy $(PAPER) -i $(DATA)/prc.h5 --scene $* \
	  --geometry frozen -o $@ >/dev/null
$(CLAIMS_DATA)/energy_%_mu10.h5: $(ES_BIN)/energy $(PARAMS)/paper.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && $(ES_RUN)$(ES_BIN)/energy $(PAPER) --mu 10 -n 512 --scene $* \
	  -o $@ >/dev/null

CLAIMS_H5 := $(foreach s,$(SCENES),$(CLAIMS_DATA)/noise_lit_$(s).h5 $(CLAIMS_DATA)/noise_kp_$(s).h5) \
             $(foreach s,$(SCENES),$(foreach v,frozen self,$(CLAIMS_DATA)/gamma_$(s)_$(v).h5 \
               $(CLAIMS_DATA)/dns_$(s)_$(v).h5)) \
             $(foreach s,$(SCENES),$(foreach v,frozen mu10,$(CLAIMS_DATA)/energy_$(s)_$(v).h5)) \
             $(foreach x,$(MAP_DS),$(CLAIMS_DATA)/statemap_$(x)_frozen.h5 $(CLAIMS_DATA)/statemap_$(x)_every.h5) \
             $(CLAIMS_DATA)/decay_frozen.h5 $(CLAIMS_DATA)/decay_far.h5

# Own checks of the literal model only (paper/onset.conf; not rerun under the
# hypotheses): the onset of multistability in μ in the frozen geometry, by
# bisection on a 10° map at d/l = 2.5 (paper/onset.sh, ~15 maps).
CLAIMS_OWN_LEDGER := paper/onset.conf
CLAIMS_OWN_H5 := $(CLAIMS_DATA)/onset-frozen.lo.h5 $(CLAIMS_DATA)/onset-frozen.hi.h5
$(CLAIMS_DATA)/onset-%.lo.h5 $(CLAIMS_DATA)/onset-%.hi.h5: paper/onset.sh $(ES_BIN)/statemap $(PARAMS)/paper.conf
	$(Q)mkdir -p $(CLAIMS_DATA) && paper/onset.sh 1 10 0.001 $(CLAIMS_DATA)/onset-$*.lo.h5 \
	  $(CLAIMS_DATA)/onset-$*.hi.h5 $(ES_BIN)/statemap -q --params $(PARAMS)/paper.conf --geometry $* \
	  --d-over-l 2.5 --n-theta1 10 --n-theta2 19

# ---- declared hypotheses (paper/hypotheses.conf) -------------------------------------
# Each hypothesis, and each point of the factor scan, is the whole ledger's
# data again under changed parameters: a sub-make of this pipeline with
# DATA = $(CLAIMS_DATA)/<id>, PARAMS = $(CLAIMS_DATA)/<id>/params (written by
# paper/hypparams.sh only where their content changes, so make reruns only the
# stages a change touches) and ES_RUN = paper/hyprun.sh (a premise refusal
# becomes a refusal record). Its verdicts go to $(CLAIMS_DATA)/<id>/claims.tsv,
# rewritten only when they change.
HYP_CONF   := paper/hypotheses.conf
HYP_IDS    := $(shell paper/hypparams.sh ids $(HYP_CONF))
HYP_TSV    := $(foreach h,$(HYP_IDS),$(CLAIMS_DATA)/$(h)/claims.tsv)
HYP_SCRIPTS := paper/hypparams.sh paper/hyprun.sh
.PHONY: $(addprefix es-hyp-,$(HYP_IDS))
$(addprefix es-hyp-,$(HYP_IDS)): es-hyp-%: $(HYP_SCRIPTS) | programs
	$(Q)paper/hypparams.sh params $(HYP_CONF) $* $(PARAMS) $(CLAIMS_DATA)/$*/params
	$(Q)$(MAKE) --no-print-directory -s DATA=$(CLAIMS_DATA)/$* PARAMS=$(CLAIMS_DATA)/$*/params \
	  'ES_RUN=paper/hyprun.sh $$@ ' claims-data
$(CLAIMS_DATA)/%/claims.tsv: es-hyp-% $(ES_BIN)/claims $(CLAIMS_LEDGER)
	$(Q)$(ES_BIN)/claims -q --data $(CLAIMS_DATA)/$* --tsv $@.new $(CLAIMS_LEDGER) && \
	  { cmp -s $@.new $@ && rm -f $@.new || mv $@.new $@; }

# ---- the ledger ---------------------------------------------------------------------------
# bin/claims writes the literal model's table and verdicts; paper/hypreport.sh
# adds the hypothesis columns, the hypotheses, the findings, the factor scan
# and the paragraph "why it differs" (also quoted into README.md) from the
# verdict files, paper/hypotheses.conf and paper/findings.conf.
.PHONY: claims claims-data paper
claims-data: $(DATA_H5) $(CLAIMS_H5)
CLAIMS_LIT := $(CLAIMS_DATA)/literal.md $(CLAIMS_DATA)/literal.tsv
$(CLAIMS_DATA)/literal.md: $(ES_BIN)/claims $(CLAIMS_LEDGER) $(CLAIMS_OWN_LEDGER) $(DATA_H5) \
                           $(CLAIMS_H5) $(CLAIMS_OWN_H5)
	$(Q)$(ES_BIN)/claims --data $(DATA) -o $@ --tsv $(CLAIMS_DATA)/literal.tsv $(CLAIMS_LEDGER) \
	  $(CLAIMS_OWN_LEDGER)
$(CLAIMS_DATA)/literal.tsv: $(CLAIMS_DATA)/literal.md
$(CLAIMS_DATA)/scan.txt: paper/hypreport.sh $(HYP_CONF) $(HYP_TSV) | $(CLAIMS_DATA)/literal.md
	$(Q)paper/hypreport.sh scan $(HYP_CONF) $(CLAIMS_LEDGER) $(CLAIMS_DATA) > $@.tmp.$$$$ && \
	  mv $@.tmp.$$$$ $@ || { rm -f $@.tmp.$$$$; false; }
CLAIMS_FIG := $(FIGDIR)/claims-scan.pdf $(FIGDIR)/claims-scan.png
$(CLAIMS_FIG): $(FIGDIR)/claims-scan.%: figures/claims-scan.gp $(CLAIMS_DATA)/scan.txt $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,claims_scan='$(CLAIMS_DATA)/scan.txt')
paper/claims.md: paper/hypreport.sh $(HYP_CONF) paper/findings.conf $(CLAIMS_LIT) $(HYP_TSV) \
                 $(CLAIMS_DATA)/scan.txt
	$(Q)paper/hypreport.sh md $(HYP_CONF) $(CLAIMS_LEDGER) $(CLAIMS_DATA) > $@.tmp.$$$$ && \
	  mv $@.tmp.$$$$ $@ || { rm -f $@.tmp.$$$$; false; }
	$(Q)paper/hypreport.sh readme $@ README.md
# The documents of doc/ whose numbers are results: their templates in paper/docs/
# filled with the ledgers' numbers (paper/numbers.conf on the same data).
CLAIMS_NUMBERS := $(CLAIMS_DATA)/numbers.tsv
DOC_NUMBERED  := $(patsubst paper/docs/%,doc/%,$(wildcard paper/docs/*.md))
$(CLAIMS_NUMBERS): $(ES_BIN)/claims $(CLAIMS_LEDGER) $(CLAIMS_OWN_LEDGER) paper/numbers.conf \
                   $(DATA_H5) $(CLAIMS_H5) $(CLAIMS_OWN_H5)
	$(Q)$(ES_BIN)/claims -q --data $(DATA) --numbers $@ $(CLAIMS_LEDGER) $(CLAIMS_OWN_LEDGER) \
	  paper/numbers.conf
$(DOC_NUMBERED): doc/%.md: paper/docs/%.md paper/docnumbers.sh $(CLAIMS_NUMBERS)
	$(Q)paper/docnumbers.sh $(CLAIMS_NUMBERS) $< $@
claims: paper/claims.md $(CLAIMS_FIG) $(DOC_NUMBERED)

# ---- the report ---------------------------------------------------------------------------
# paper/numbers.tex: every number of the text, from the data (bin/claims on
# the ledger and paper/numbers.conf), the ledger's generated texts (findings,
# hypotheses, scan, the paragraph "why it differs": paper/hypreport.sh tex,
# the same as paper/claims.md), the logs of the unit tests the accuracy
# section quotes (paper/lognumbers.sh; the logs are made here where they are
# missing or older than their programs, so `make paper` after `make clean` has
# every number) and the speed/accuracy table (paper/mdtable.sh).
TEST_LOGS     := $(BUILD)/test-logs
PAPER_TESTS   := test_greens test_compliance test_limitcycle test_prc test_gamma test_dns \
                 test_statemap test_noise test_energy
PAPER_TEST_LOGS := $(foreach t,$(PAPER_TESTS),$(TEST_LOGS)/$(t).log)
TRADEOFF_MD   := paper/tradeoff-table.md
PAPER_BUILD   := $(BUILD)/paper
# Fixed dates in the PDF (pdfTeX honours SOURCE_DATE_EPOCH with FORCE_SOURCE_DATE).
PAPER_EPOCH   ?= 1767225600
# A unit test's log as make check leaves it (tests/run_tests.sh writes the
# same file); a failing test stops the report.
$(PAPER_TEST_LOGS): $(TEST_LOGS)/%.log: $(BUILD)/tests/%
	$(Q)mkdir -p $(TEST_LOGS) && OMP_WAIT_POLICY=passive $< > $@.tmp.$$$$ 2>&1 && mv $@.tmp.$$$$ $@ || \
	  { tail -20 $@.tmp.$$$$ >&2; rm -f $@.tmp.$$$$; echo "make paper: $* failed" >&2; false; }
PAPER_TEXTS := $(PAPER_BUILD)/texts.txt
$(PAPER_TEXTS): paper/hypreport.sh $(HYP_CONF) paper/findings.conf $(CLAIMS_LIT) $(HYP_TSV) \
                $(CLAIMS_DATA)/scan.txt
	$(Q)mkdir -p $(PAPER_BUILD) && paper/hypreport.sh tex $(HYP_CONF) $(CLAIMS_LEDGER) $(CLAIMS_DATA) \
	  > $@.tmp.$$$$ && mv $@.tmp.$$$$ $@ || { rm -f $@.tmp.$$$$; false; }
paper/numbers.tex: $(ES_BIN)/claims $(CLAIMS_LEDGER) $(CLAIMS_OWN_LEDGER) paper/numbers.conf \
                   paper/lognumbers.sh paper/mdtable.sh $(DATA_H5) $(CLAIMS_H5) $(CLAIMS_OWN_H5) \
                   $(PAPER_TEST_LOGS) $(PAPER_TEXTS) $(wildcard $(TRADEOFF_MD))
	$(Q){ $(ES_BIN)/claims -q --data $(DATA) --tex - $(CLAIMS_LEDGER) $(CLAIMS_OWN_LEDGER) paper/numbers.conf && \
	  $(ES_BIN)/claims --tex-text $(PAPER_TEXTS) && \
	  paper/lognumbers.sh $(TEST_LOGS) $(PAPER_TESTS) && paper/mdtable.sh $(TRADEOFF_MD) && \
	  echo '\esdefval{revision}{$(GIT_REV)}' && echo '\def\escmddir{$(PAPER_BUILD)}'; } \
	  > $@.tmp.$$$$ && mv $@.tmp.$$$$ $@ || { rm -f $@.tmp.$$$$; false; }

# The exact commands behind each figure and the ledger's extra runs.
PAPER_CMDS := $(foreach f,fig1 fig2 fig3 fig4 fig5 fig6 claims,$(PAPER_BUILD)/cmd-$(f).txt)
$(PAPER_BUILD)/cmd-claims.txt: paper/paper.mk paper/figcmds.sh $(wildcard $(PARAMS)/*.conf)
	$(Q)mkdir -p $(PAPER_BUILD) && paper/figcmds.sh "$(MAKE)" claims-data | grep '$(CLAIMS_DATA)/' > $@
$(PAPER_BUILD)/cmd-fig%.txt: figures/pipeline.mk paper/figcmds.sh $(wildcard $(PARAMS)/*.conf)
	$(Q)mkdir -p $(PAPER_BUILD) && paper/figcmds.sh "$(MAKE)" $(FIGDIR)/fig$*.pdf > $@

paper/reproduction.pdf: paper/reproduction.tex paper/numbers.tex paper/claims.md \
                        paper/texdeps.sh $(FIGS) $(FIGDIR)/fig6.pdf $(CLAIMS_FIG) $(PAPER_CMDS)
	$(Q)paper/texdeps.sh
	$(Q)mkdir -p $(PAPER_BUILD) && for pass in 1 2; do \
	  SOURCE_DATE_EPOCH=$(PAPER_EPOCH) FORCE_SOURCE_DATE=1 TZ=UTC \
	  pdflatex -interaction=nonstopmode -halt-on-error -output-directory $(PAPER_BUILD) \
	    paper/reproduction.tex > $(PAPER_BUILD)/pdflatex.out 2>&1 \
	  || { tail -40 $(PAPER_BUILD)/pdflatex.out >&2; exit 1; }; done
	$(Q)if grep -E -q 'undefined number|Reference .* undefined|There were undefined references' \
	  $(PAPER_BUILD)/reproduction.log; then \
	  grep -E 'undefined number|Reference .* undefined|There were undefined references' \
	    $(PAPER_BUILD)/reproduction.log | sort -u >&2; exit 1; fi
	$(Q)cp $(PAPER_BUILD)/reproduction.pdf $@.tmp.$$$$ && mv $@.tmp.$$$$ $@ && echo "[pdflatex] $@" >&2
paper: paper/reproduction.pdf

-include zenodo/zenodo.mk

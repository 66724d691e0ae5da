# The figure pipeline, included by the top Makefile: stage outputs in
# $(DATA)/*.h5, text columns for gnuplot in $(DATA)/*.txt, figures in
# $(FIGDIR)/fig1..4.{pdf,png}. Every output depends on the program that makes
# it, its input files and the parameter files under $(PARAMS)/ it reads, so
# editing one parameter file rebuilds exactly what depends on it.
#   make all | fig1 | fig2 | fig3 | fig4 | data      (V=1 shows the commands)
# PARAMS, DATA and FIGDIR can be overridden (tests use a reduced PARAMS and a
# scratch DATA/FIGDIR).
PARAMS ?= data/params
DATA   ?= data
FIGDIR ?= figures
V      ?=
Q      := $(if $(V),,@)
# the programs (the top Makefile's BINDIR where it sets one)
ES_BIN := $(or $(BINDIR),bin)

# ---- parameter files -----------------------------------------------------------
# paper.conf is in the stages' own `key = value` format and passed to every
# stage with --params. The other files (same format) are read here: a key's
# value with $(call es_conf,FILE,KEY), a whole file as --key=value options
# with $(call es_conf_args,FILE).
es_hash := \#
es_conf_raw = $(strip $(shell sed -n -e 's/[[:space:]]*$(es_hash).*//' \
  -e 's/^[[:space:]]*$(2)[[:space:]]*=[[:space:]]*//p' $(PARAMS)/$(1).conf 2>/dev/null))
es_conf = $(or $(call es_conf_raw,$(1),$(2)),$(error $(PARAMS)/$(1).conf: no value for '$(2)'))
es_conf_args = $(shell sed -e 's/[[:space:]]*$(es_hash).*//' -e '/^[[:space:]]*$$/d' \
  -e 's/^[[:space:]]*\([^=[:space:]]*\)[[:space:]]*=[[:space:]]*\(.*\)$$/--\1=\2/' \
  $(PARAMS)/$(1).conf)
PAPER := --params $(PARAMS)/paper.conf

SCENES := A B C
# Runs of Fig. 2 (known when the makefile is read): $(DATA)/dns_<scene>_<k>.h5,
# k = 1.. over the dphi0 list of $(PARAMS)/fig2-<scene>.conf.
es_dphi0 = $(call es_conf,fig2-$(1),dphi0)
es_runs = $(shell seq $(words $(call es_dphi0,$(1))))
DNS_IDS := $(foreach s,$(SCENES),$(foreach k,$(call es_runs,$(s)),$(s)_$(k)))
# Panels of Fig. 3: one state map per d/l of $(PARAMS)/fig3.conf.
MAP_DS := $(call es_conf,fig3,d-over-l)

# ---- stage outputs (HDF5) ----------------------------------------------------------
# The first stage of every chain creates $(DATA) (the top Makefile's `data`
# rule cannot serve as an order-only prerequisite: `data` is also a goal here).
$(DATA)/limitcycle.h5: $(ES_BIN)/limitcycle $(PARAMS)/paper.conf $(PARAMS)/cycle.conf
	$(Q)mkdir -p $(DATA) && $(ES_BIN)/limitcycle $(PAPER) $(call es_conf_args,cycle) -o $@ >/dev/null

$(DATA)/prc.h5: $(ES_BIN)/prc $(DATA)/limitcycle.h5 $(PARAMS)/paper.conf $(PARAMS)/cycle.conf
	$(Q)$(ES_BIN)/prc $(PAPER) $(call es_conf_args,cycle) -i $(DATA)/limitcycle.h5 -o $@ >/dev/null

$(DATA)/gamma_%.h5: $(ES_BIN)/gamma $(DATA)/prc.h5 $(PARAMS)/paper.conf
	$(Q)$(ES_BIN)/gamma $(PAPER) -i $(DATA)/prc.h5 --scene $* -o $@ >/dev/null

# dns_<S>_<k>.h5: scene S, k-th initial phase difference of fig2-S.conf.
es_scene = $(firstword $(subst _, ,$(1)))
es_run = $(lastword $(subst _, ,$(1)))
.SECONDEXPANSION:
$(DATA)/dns_%.h5: $(ES_BIN)/dns $(DATA)/prc.h5 $(PARAMS)/paper.conf \
                  $(PARAMS)/fig2-$$(call es_scene,$$*).conf
	$(Q)$(ES_BIN)/dns $(PAPER) -i $(DATA)/prc.h5 --scene $(call es_scene,$*) \
	  --dt $(call es_conf,fig2-$(call es_scene,$*),dt) \
	  --tmax $(call es_conf,fig2-$(call es_scene,$*),tmax) \
	  --dphi0 $(word $(call es_run,$*),$(call es_dphi0,$(call es_scene,$*))) -o $@ >/dev/null

$(DATA)/statemap_%.h5: $(ES_BIN)/statemap $(DATA)/prc.h5 $(PARAMS)/paper.conf $(PARAMS)/fig3.conf
	$(Q)$(ES_BIN)/statemap $(PAPER) -i $(DATA)/prc.h5 --d-over-l $* \
	  --n-theta1 $(call es_conf,fig3,n-theta1) --n-theta2 $(call es_conf,fig3,n-theta2) \
	  -o $@ >/dev/null

$(DATA)/decay.h5: $(ES_BIN)/decay $(DATA)/prc.h5 $(PARAMS)/paper.conf $(PARAMS)/fig4.conf
	$(Q)$(ES_BIN)/decay $(PAPER) -i $(DATA)/prc.h5 $(call es_conf_args,fig4) -o $@ >/dev/null

# ---- text columns for gnuplot ------------------------------------------------------
# Written to a temporary file and renamed by h5cols -o, like the stages'
# outputs (an interrupted make leaves nothing behind).
es_cols = $(ES_BIN)/h5cols -o $@ $(1)
$(DATA)/gamma_%.txt: $(DATA)/gamma_%.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema gamma $< /dphi /Gamma /Gamma1 /Gamma2)
$(DATA)/stable_%.txt: $(DATA)/gamma_%.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema gamma $< /stable_roots)
$(DATA)/unstable_%.txt: $(DATA)/gamma_%.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema gamma $< /unstable_roots)
$(DATA)/dns_%.txt: $(DATA)/dns_%.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema dns $< /t /dphi)
$(DATA)/model_%.txt: $(DATA)/dns_%.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema dns $< /phase_model_t /phase_model_dphi)
# The state-map colours are computed in C (es_plot_state_rgb, unit-tested)
# rather than in gnuplot: one definition serves the map and its legend.
$(DATA)/statemap_%_rgb.txt: $(DATA)/statemap_%.h5 $(ES_BIN)/h5cols $(PARAMS)/fig3-colour.conf
	$(Q)$(call es_cols,--schema statemap --statemap-rgb \
	  --decades $(call es_conf,fig3-colour,decades) $<)
$(DATA)/decay.txt: $(DATA)/decay.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema decay $< /d /dGamma_A /dGamma_B /dGamma_C \
	  /far_field_A /far_field_B /far_field_C /slope_A /slope_B /slope_C)

# ---- figures -------------------------------------------------------------------------
# gnuplot's pdfcairo stamps the current time into /CreationDate (cairo 1.16
# ignores SOURCE_DATE_EPOCH): bin/pdfdate overwrites it in place with a fixed
# date of the same length. TZ=UTC keeps the zone field the same length.
es_gnuplot = mkdir -p $(FIGDIR) && trap 'rm -f $@.tmp.$$$$' INT TERM HUP && \
  { TZ=UTC gnuplot -e "fmt='$(1)'; out='$@.tmp.$$$$'; dir='$(DATA)'; $(2)" $< \
    && $(if $(filter pdf,$(1)),$(ES_BIN)/pdfdate $@.tmp.$$$$ &&) mv $@.tmp.$$$$ $@ \
    || { rm -f $@.tmp.$$$$; false; }; } && echo "[gnuplot] $@" >&2

$(FIGDIR)/fig1.pdf $(FIGDIR)/fig1.png: $(FIGDIR)/fig1.%: $(ES_BIN)/fig1 $(PARAMS)/paper.conf \
                                      $(PARAMS)/fig1.conf
	$(Q)mkdir -p $(FIGDIR) && $(ES_BIN)/fig1 $(PAPER) $(call es_conf_args,fig1) -o $@

FIG2_IN := $(foreach s,$(SCENES),$(DATA)/gamma_$(s).txt $(DATA)/stable_$(s).txt \
             $(DATA)/unstable_$(s).txt) \
           $(foreach r,$(DNS_IDS),$(DATA)/dns_$(r).txt $(DATA)/model_$(r).txt)
FIG2_VARS := $(foreach s,$(SCENES),d$(s)='$(call es_dphi0,$(s))'; t$(s)=$(call es_conf,fig2-$(s),tmax);)
$(FIGDIR)/fig2.pdf $(FIGDIR)/fig2.png: $(FIGDIR)/fig2.%: figures/fig2.gp $(FIG2_IN) \
                                      $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,$(FIG2_VARS))

FIG3_IN := $(foreach x,$(MAP_DS),$(DATA)/statemap_$(x)_rgb.txt)
$(FIGDIR)/fig3.pdf $(FIGDIR)/fig3.png: $(FIGDIR)/fig3.%: figures/fig3.gp $(FIG3_IN) \
                                      $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,maps='$(MAP_DS)';)

$(FIGDIR)/fig4.pdf $(FIGDIR)/fig4.png: $(FIGDIR)/fig4.%: figures/fig4.gp $(DATA)/decay.txt \
                                      $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,)

# ---- goals ---------------------------------------------------------------------------
FIGS := $(foreach f,fig1 fig2 fig3 fig4,$(FIGDIR)/$(f).pdf $(FIGDIR)/$(f).png)
DATA_H5 := $(DATA)/limitcycle.h5 $(DATA)/prc.h5 $(foreach s,$(SCENES),$(DATA)/gamma_$(s).h5) \
           $(foreach r,$(DNS_IDS),$(DATA)/dns_$(r).h5) \
           $(foreach x,$(MAP_DS),$(DATA)/statemap_$(x).h5) $(DATA)/decay.h5
.PHONY: fig1 fig2 fig3 fig4 data
fig1 fig2 fig3 fig4: %: $(FIGDIR)/%.pdf $(FIGDIR)/%.png
data: $(DATA_H5)
all: programs $(FIGS)

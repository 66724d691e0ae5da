# The figure pipeline, included by the top Makefile: stage outputs in
# $(DATA)/*.h5, text columns for gnuplot in $(DATA)/*.txt, figures in
# $(FIGDIR)/fig1..fig7.{pdf,png}, fig7_maps (and fig_mu, make energy-mu). Every output depends on the program that makes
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
# stage with --params; cycle.conf, fig1.conf and fig4.conf go to their stages
# as a second --params. The lists make itself needs to know (dphi0 of
# fig2-*.conf, the panel distances and grid of fig3.conf, dt/tmax of fig2,
# decades, Fig. 6's runs) are read with $(call es_conf,FILE,KEY) from
# $(ES_CONF_MK): bin/confmk writes it from $(PARAMS)/*.conf with the stages'
# own reader (comments, a key given twice refused), and make remakes it, and
# starts again, when a file changes. One file per PARAMS directory (tests and
# the hypothesis runs use their own).
ES_CONF_FILES := $(wildcard $(PARAMS)/*.conf)
ES_CONF_MK := $(BUILD)/conf/$(subst /,_,$(abspath $(PARAMS))).mk
ifneq ($(filter-out clean distclean,$(or $(MAKECMDGOALS),all)),)
  -include $(ES_CONF_MK)
endif
# A dry run that makes everything (make -n -B, paper/figcmds.sh) would still
# remake this file for real, and bin/confmk and the libraries with it: there
# the file is kept as the last build wrote it.
es_mflags := $(firstword -$(MAKEFLAGS))
ifneq ($(and $(findstring n,$(es_mflags)),$(findstring B,$(es_mflags)),$(wildcard $(ES_CONF_MK))),)
$(ES_CONF_MK): ;
else
$(ES_CONF_MK): $(ES_CONF_FILES) | $(ES_BIN)/confmk
	$(Q)mkdir -p $(@D) && $(ES_BIN)/confmk -o $@ $(ES_CONF_FILES)
endif
# (empty until $(ES_CONF_MK) is read: make reads this file once before it
# remakes that one; es_conf_files is the list confmk read, and a file it has
# not read yet, new since, is empty too until then)
es_conf = $(if $(filter $(1),$(es_conf_files)),$(or $(es_conf_$(1)__$(subst _,-,$(2))),$(error \
  $(PARAMS)/$(1).conf: no value for '$(2)')))
# 1 2 ... N without a process (N up to 69: more runs of one scene than any
# figure draws is refused)
es_count := $(foreach a,0 1 2 3 4 5 6,$(foreach b,0 1 2 3 4 5 6 7 8 9,$(a)$(b)))
es_count := $(patsubst 0%,%,$(filter-out 00,$(es_count)))
es_seq = $(if $(filter-out 0,$(1)),$(if $(word $(1),$(es_count)),$(wordlist 1,$(1),$(es_count)),$(error \
  more than $(words $(es_count)) entries in a list of runs)))
PAPER := --params $(PARAMS)/paper.conf
# The stages that read data/prc.h5 get cycle.conf too: they check the
# input's mu, n and rtol against it and refuse a file made otherwise.
PAPER_CYCLE := $(PAPER) --params $(PARAMS)/cycle.conf
# A command prefix of every stage run (empty: run the stage). The hypothesis
# runs of paper/paper.mk set it to paper/hyprun.sh, which turns a premise
# refusal into a refusal record.
ES_RUN ?=

SCENES := A B C
# Runs of Fig. 2 (known when the makefile is read): $(DATA)/dns_<scene>_<k>.h5,
# k = 1.. over the dphi0 list of $(PARAMS)/fig2-<scene>.conf.
es_dphi0 = $(call es_conf,fig2-$(1),dphi0)
es_runs = $(call es_seq,$(words $(call es_dphi0,$(1))))
DNS_IDS := $(foreach s,$(SCENES),$(foreach k,$(call es_runs,$(s)),$(s)_$(k)))
# Panels of Fig. 3: one state map per d/l of $(PARAMS)/fig3.conf.
MAP_DS := $(call es_conf,fig3,d-over-l)

# ---- stage outputs (HDF5) ----------------------------------------------------------
# The first stage of every chain creates $(DATA) (the top Makefile's `data`
# rule cannot serve as an order-only prerequisite: `data` is also a goal here).
$(DATA)/limitcycle.h5: $(ES_BIN)/limitcycle $(PARAMS)/paper.conf $(PARAMS)/cycle.conf
	$(Q)mkdir -p $(DATA) && $(ES_RUN)$(ES_BIN)/limitcycle $(PAPER) --params $(PARAMS)/cycle.conf -o $@ >/dev/null

$(DATA)/prc.h5: $(ES_BIN)/prc $(DATA)/limitcycle.h5 $(PARAMS)/paper.conf $(PARAMS)/cycle.conf
	$(Q)$(ES_RUN)$(ES_BIN)/prc $(PAPER) --params $(PARAMS)/cycle.conf -i $(DATA)/limitcycle.h5 -o $@ >/dev/null

$(DATA)/gamma_%.h5: $(ES_BIN)/gamma $(DATA)/prc.h5 $(PARAMS)/paper.conf
	$(Q)$(ES_RUN)$(ES_BIN)/gamma $(PAPER_CYCLE) -i $(DATA)/prc.h5 --scene $* -o $@ >/dev/null

# dns_<S>_<k>.h5: scene S, k-th initial phase difference of fig2-S.conf.
es_scene = $(firstword $(subst _, ,$(1)))
es_run = $(lastword $(subst _, ,$(1)))
.SECONDEXPANSION:
$(DATA)/dns_%.h5: $(ES_BIN)/dns $(DATA)/prc.h5 $(PARAMS)/paper.conf \
                  $(PARAMS)/fig2-$$(call es_scene,$$*).conf
	$(Q)$(ES_RUN)$(ES_BIN)/dns $(PAPER_CYCLE) -i $(DATA)/prc.h5 --scene $(call es_scene,$*) \
	  --dt $(call es_conf,fig2-$(call es_scene,$*),dt) \
	  --tmax $(call es_conf,fig2-$(call es_scene,$*),tmax) \
	  --dphi0 $(word $(call es_run,$*),$(call es_dphi0,$(call es_scene,$*))) -o $@ >/dev/null

$(DATA)/statemap_%.h5: $(ES_BIN)/statemap $(DATA)/prc.h5 $(PARAMS)/paper.conf $(PARAMS)/fig3.conf
	$(Q)$(ES_RUN)$(ES_BIN)/statemap $(PAPER_CYCLE) -i $(DATA)/prc.h5 --d-over-l $* \
	  --n-theta1 $(call es_conf,fig3,n-theta1) --n-theta2 $(call es_conf,fig3,n-theta2) \
	  -o $@ >/dev/null

# Elastic energies against Δφ and the gradient split of Zy, one per scene.
$(DATA)/energy_%.h5: $(ES_BIN)/energy $(DATA)/prc.h5 $(PARAMS)/paper.conf
	$(Q)$(ES_RUN)$(ES_BIN)/energy $(PAPER) -i $(DATA)/prc.h5 --scene $* -o $@ >/dev/null

$(DATA)/decay.h5: $(ES_BIN)/decay $(DATA)/prc.h5 $(PARAMS)/paper.conf $(PARAMS)/fig4.conf
	$(Q)$(ES_RUN)$(ES_BIN)/decay $(PAPER_CYCLE) -i $(DATA)/prc.h5 --params $(PARAMS)/fig4.conf -o $@ >/dev/null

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
# Fig. 5: the dynamical and the two energetic states, cell by cell.
$(DATA)/energy_map_%.txt: $(DATA)/statemap_%.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema statemap --grid $< /theta1 /theta2 /state /state_HX /state_HF)
$(DATA)/decay.txt: $(DATA)/decay.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema decay $< /d /dGamma_A /dGamma_B /dGamma_C \
	  /far_field_A /far_field_B /far_field_C /slope_A /slope_B /slope_C)

# ---- figures -------------------------------------------------------------------------
# gnuplot's pdfcairo stamps the current time into /CreationDate (cairo 1.16
# ignores SOURCE_DATE_EPOCH): bin/pdfdate overwrites it in place with a fixed
# date of the same length. TZ=UTC keeps the zone field the same length.
# (LC_ALL=C.UTF-8: the scripts are UTF-8, `set encoding utf8`; in a C or
# other locale gnuplot's iconv fails on the degree sign and warns)
es_gnuplot = mkdir -p $(FIGDIR) && trap 'rm -f $@.tmp.$$$$' INT TERM HUP && \
  { TZ=UTC LC_ALL=C.UTF-8 gnuplot -e "fmt='$(1)'; out='$@.tmp.$$$$'; dir='$(DATA)'; $(2)" $< \
    && $(if $(filter pdf,$(1)),$(ES_BIN)/pdfdate $@.tmp.$$$$ &&) mv $@.tmp.$$$$ $@ \
    || { rm -f $@.tmp.$$$$; false; }; } && echo "[gnuplot] $@" >&2

$(FIGDIR)/fig1.pdf $(FIGDIR)/fig1.png: $(FIGDIR)/fig1.%: $(ES_BIN)/fig1 $(PARAMS)/paper.conf \
                                      $(PARAMS)/fig1.conf
	$(Q)mkdir -p $(FIGDIR) && $(ES_BIN)/fig1 $(PAPER) --params $(PARAMS)/fig1.conf -o $@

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

# Fig. 5 (beyond the paper) at the first distance of Fig. 3.
FIG5_D := $(firstword $(MAP_DS))
$(FIGDIR)/fig5.pdf $(FIGDIR)/fig5.png: $(FIGDIR)/fig5.%: figures/fig5.gp \
                                      $(DATA)/energy_map_$(FIG5_D).txt $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,D='$(FIG5_D)';)

# ---- the μ sweep of the energetic selection (not in `make all`: ~1 min) ----------------
# make energy-mu: $(DATA)/energy_mu_{frozen,dynamic}.h5 and $(FIGDIR)/fig_mu.{pdf,png}
$(DATA)/energy_mu_%.h5: $(ES_BIN)/energymu $(PARAMS)/paper.conf $(PARAMS)/energy-mu.conf
	$(Q)mkdir -p $(DATA) && $(ES_BIN)/energymu $(PAPER) --params $(PARAMS)/energy-mu.conf --geometry $* -o $@ >/dev/null
$(DATA)/energy_mu_%.txt: $(DATA)/energy_mu_%.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema energymu $< /mu /projection_cosine /agree_HX /agree_HF \
	  /agree_HX_single /agree_HF_single /multistable /intermediate /gradient_share_median \
	  /gradient_share_A /gradient_share_B /gradient_share_C /projection_coefficient)
$(FIGDIR)/fig_mu.pdf $(FIGDIR)/fig_mu.png: $(FIGDIR)/fig_mu.%: figures/fig_mu.gp \
    $(DATA)/energy_mu_frozen.txt $(DATA)/energy_mu_dynamic.txt $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,cells=$(shell echo $$(( $(call es_conf,energy-mu,n-theta1) * $(call es_conf,energy-mu,n-theta2) )));)
.PHONY: energy-mu
energy-mu: $(DATA)/energy_mu_frozen.h5 $(DATA)/energy_mu_dynamic.h5 $(FIGDIR)/fig_mu.pdf $(FIGDIR)/fig_mu.png

# ---- Fig. 7 (beyond the paper): layers of finite thickness on glass ------------------
# ΔΓ(d) of A, B, C on no-slip layers of the thicknesses of fig7.conf (inf: the
# half-space), and the state map on one layer beside the half-space's, the
# cells whose state differs marked (doc/layer.md §12).
FIG7_H := $(call es_conf,fig7,thickness)
FIG7_MAP_H := $(call es_conf,fig7,map-thickness)
FIG7_MAP_D := $(call es_conf,fig7,map-d-over-l)
$(DATA)/decay_h%.h5: $(ES_BIN)/decay $(DATA)/prc.h5 $(PARAMS)/paper.conf $(PARAMS)/fig7.conf
	$(Q)$(ES_RUN)$(ES_BIN)/decay $(PAPER_CYCLE) -i $(DATA)/prc.h5 --thickness $* \
	  --d-min $(call es_conf,fig7,d-min) --d-max $(call es_conf,fig7,d-max) \
	  --n-d $(call es_conf,fig7,n-d) -o $@ >/dev/null
# a layer: ΔΓ and the kernel's error of it; the half-space has no kernel error
$(DATA)/decay_h%.txt: $(DATA)/decay_h%.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema decay $< /d /dGamma_A /dGamma_B /dGamma_C \
	  /kernel_error_A /kernel_error_B /kernel_error_C)
$(DATA)/decay_hinf.txt: $(DATA)/decay_hinf.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema decay $< /d /dGamma_A /dGamma_B /dGamma_C)
# the fitted laws as gnuplot variables (h5cols --attr reads each)
FIG7_FIT_KEYS := exp_const_A exp_rate_A exp_power_A exp_const_B exp_rate_B exp_power_B \
                 exp_const_C exp_rate_C exp_power_C exp_from exp_to_A exp_to_B exp_to_C
FIG7_LAYERS := $(filter-out inf,$(FIG7_H))
$(DATA)/decay_fits.gp: $(foreach h,$(FIG7_LAYERS),$(DATA)/decay_h$(h).h5) $(ES_BIN)/h5cols
	$(Q){ $(foreach h,$(FIG7_LAYERS),$(foreach k,$(FIG7_FIT_KEYS),\
	  echo "$(k)_$(h) = $$($(ES_BIN)/h5cols --attr $(k) $(DATA)/decay_h$(h).h5)" &&)) true; } \
	  > $@.tmp && mv $@.tmp $@
$(DATA)/statemap_layer.h5: $(ES_BIN)/statemap $(DATA)/prc.h5 $(PARAMS)/paper.conf \
                           $(PARAMS)/fig3.conf $(PARAMS)/fig7.conf
	$(Q)$(ES_RUN)$(ES_BIN)/statemap $(PAPER_CYCLE) -i $(DATA)/prc.h5 --d-over-l $(FIG7_MAP_D) \
	  --thickness $(FIG7_MAP_H) --n-theta1 $(call es_conf,fig3,n-theta1) \
	  --n-theta2 $(call es_conf,fig3,n-theta2) -o $@ >/dev/null
$(DATA)/statemap_%_state.txt: $(DATA)/statemap_%.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema statemap --grid $< /theta1 /theta2 /state)
# the cells whose state differs between the half-space and the layer: θ1 θ2
# and the two states (the same grids, line by line)
$(DATA)/statemap_layer_diff.txt: $(DATA)/statemap_$(FIG7_MAP_D)_state.txt \
                                 $(DATA)/statemap_layer_state.txt
	$(Q)paste $^ | awk '!/^#/ && NF == 6 && $$3 != $$6 {print $$1, $$2, $$3, $$6}' > $@.tmp \
	  && mv $@.tmp $@
FIG7_IN := $(foreach h,$(FIG7_H),$(DATA)/decay_h$(h).txt) $(DATA)/decay_fits.gp
$(FIGDIR)/fig7.pdf $(FIGDIR)/fig7.png: $(FIGDIR)/fig7.%: figures/fig7.gp $(FIG7_IN) \
                                      $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,hs='$(FIG7_LAYERS)';)
FIG7M_IN := $(DATA)/statemap_$(FIG7_MAP_D)_rgb.txt $(DATA)/statemap_layer_rgb.txt \
            $(DATA)/statemap_layer_diff.txt
$(FIGDIR)/fig7_maps.pdf $(FIGDIR)/fig7_maps.png: $(FIGDIR)/fig7_maps.%: figures/fig7_maps.gp \
                                                $(FIG7M_IN) $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,D='$(FIG7_MAP_D)'; HL='$(FIG7_MAP_H)';)

# ---- goals ---------------------------------------------------------------------------
FIGS := $(foreach f,fig1 fig2 fig3 fig4 fig5 fig7 fig7_maps,$(FIGDIR)/$(f).pdf $(FIGDIR)/$(f).png)
DATA_H5 := $(DATA)/limitcycle.h5 $(DATA)/prc.h5 $(foreach s,$(SCENES),$(DATA)/gamma_$(s).h5) \
           $(foreach r,$(DNS_IDS),$(DATA)/dns_$(r).h5) \
           $(foreach x,$(MAP_DS),$(DATA)/statemap_$(x).h5) $(DATA)/decay.h5 \
           $(foreach s,$(SCENES),$(DATA)/energy_$(s).h5) \
           $(foreach h,$(FIG7_H),$(DATA)/decay_h$(h).h5) $(DATA)/statemap_layer.h5
.PHONY: fig1 fig2 fig3 fig4 fig5 fig7 fig7_maps data
fig1 fig2 fig3 fig4 fig5 fig7 fig7_maps: %: $(FIGDIR)/%.pdf $(FIGDIR)/%.png
data: $(DATA_H5)
all: programs $(FIGS)

# ---- Fig. 6 (beyond the paper): synchronisation through noise ------------------------
# Phase-model curves R(d) (bin/noise --method phase, one run per reading,
# scene and CV) and Langevin points of the full model, from
# $(PARAMS)/$(FIG6).conf; FIG6=fig6-fine draws figures/fig6-fine.* with more
# and longer Langevin runs into $(DATA)/fig6-fine/.
FIG6 ?= fig6
N6 := $(DATA)/$(FIG6)
es6 = $(call es_conf,$(FIG6),$(1))
es6_w = $(word $(2),$(subst _, ,$(1)))
es6_scale = $(if $(filter kp,$(1)),$(call es6,kp-scale),1)
es6_sweep = --d-min $(call es6,d-min) --d-max $(call es6,d-max) --n-d $(call es6,n-d)
F6_CURVES := $(foreach r,lit kp,$(foreach s,$(SCENES),$(foreach c,$(call es6,cv),$(r)_$(s)_$(c))))
F6_POINTS := $(subst :,_,$(addprefix lit:,$(call es6,lgv-lit)) $(addprefix kp:,$(call es6,lgv-kp)))
F6_HIST := $(subst :,_,$(call es6,hist))
# phase_<reading>_<scene>_<cv>.h5
$(N6)/phase_%.h5: $(ES_BIN)/noise $(DATA)/prc.h5 $(PARAMS)/paper.conf $(PARAMS)/$(FIG6).conf
	$(Q)mkdir -p $(N6) && $(ES_RUN)$(ES_BIN)/noise $(PAPER) -q -i $(DATA)/prc.h5 --scene $(call es6_w,$*,2) \
	  --beat-cv $(call es6_w,$*,3) --coupling-scale $(call es6_scale,$(call es6_w,$*,1)) \
	  $(es6_sweep) -o $@ >/dev/null
# lgv_<reading>_<scene>_<cv>_<d>.h5: the seed is fixed, so the points are reproducible
$(N6)/lgv_%.h5: $(ES_BIN)/noise $(DATA)/prc.h5 $(PARAMS)/paper.conf $(PARAMS)/$(FIG6).conf
	$(Q)mkdir -p $(N6) && $(ES_RUN)$(ES_BIN)/noise $(PAPER) -q -i $(DATA)/prc.h5 --method langevin \
	  --scene $(call es6_w,$*,2) --beat-cv $(call es6_w,$*,3) --d $(call es6_w,$*,4) \
	  --coupling-scale $(call es6_scale,$(call es6_w,$*,1)) $(es6_sweep) \
	  --tmax $(call es6,lgv-tmax-$(call es6_w,$*,1)) --realisations $(call es6,lgv-realisations) \
	  --dt $(call es6,lgv-dt) --seed 1 -o $@ >/dev/null
$(N6)/phase_%.txt: $(N6)/phase_%.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema noise $< /d /R)
# one table of the Langevin points: reading (1 lit, 2 kp), scene (1..3), cv, d, R, R_stderr
$(N6)/lgv.txt: $(foreach p,$(F6_POINTS),$(N6)/lgv_$(p).h5) $(ES_BIN)/h5cols
	$(Q)trap 'rm -f $@.tmp.$$$$' INT TERM HUP; { for p in $(F6_POINTS); do \
	  set -- $$(echo $$p | tr _ ' '); f=$(N6)/lgv_$$p.h5; \
	  echo "$$( [ $$1 = lit ] && echo 1 || echo 2) $$(echo ABC | grep -bo $$2 | cut -d: -f1 | awk '{print $$1 + 1}') $$3 $$4" \
	    "$$($(ES_BIN)/h5cols --schema noise --attr R $$f) $$($(ES_BIN)/h5cols --schema noise --attr R_stderr $$f)"; \
	  done; } > $@.tmp.$$$$ && mv $@.tmp.$$$$ $@ || { rm -f $@.tmp.$$$$; false; }
$(N6)/hist.txt: $(N6)/lgv_$(F6_HIST).h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema noise $< /hist_dphi /hist)
$(N6)/density.txt: $(N6)/lgv_$(F6_HIST).h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema noise $< /dphi /P)
F6_IN := $(foreach c,$(F6_CURVES),$(N6)/phase_$(c).txt) $(N6)/lgv.txt $(N6)/hist.txt $(N6)/density.txt
F6_VARS := cvs='$(call es6,cv)'; n6='$(N6)'; hist='$(call es6,hist)'; kp='$(call es6,kp-scale)';
$(FIGDIR)/$(FIG6).pdf $(FIGDIR)/$(FIG6).png: $(FIGDIR)/$(FIG6).%: figures/fig6.gp $(F6_IN) \
                                             $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,$(F6_VARS))
.PHONY: fig6 fig6-fine
fig6: $(FIGDIR)/fig6.pdf $(FIGDIR)/fig6.png
fig6-fine:
	$(Q)$(MAKE) --no-print-directory FIG6=fig6-fine $(FIGDIR)/fig6-fine.pdf $(FIGDIR)/fig6-fine.png
all: $(FIGDIR)/fig6.pdf $(FIGDIR)/fig6.png
F6_H5 := $(foreach c,$(F6_CURVES),$(N6)/phase_$(c).h5) $(foreach p,$(F6_POINTS),$(N6)/lgv_$(p).h5)
.SECONDARY: $(F6_H5)
data: $(F6_H5)

# ---- Figs. 9 and 10 (beyond the paper): a dish of cells (bin/culture) ---------------
# A random dish and a jittered lattice drawn at three saved times with R(t) (fig9.conf), and a
# scan of random dishes over density and nematic order (fig10.conf): one
# culture run per point and seed; bin/sweep's axes are the pair's own
# parameters (doc/culture.md §10). One thread a run: the runs go side by
# side under make -j.
CUL := $(DATA)/culture
es9 = $(call es_conf,fig9,$(1))
es10 = $(call es_conf,fig10,$(1))
es_culture = OMP_NUM_THREADS=1 $(ES_RUN)$(ES_BIN)/culture $(PAPER_CYCLE) -i $(DATA)/prc.h5 -q --cycle self
$(CUL)/fig9_random.h5: $(ES_BIN)/culture $(DATA)/prc.h5 $(PARAMS)/paper.conf $(PARAMS)/cycle.conf \
                       $(PARAMS)/fig9.conf
	$(Q)mkdir -p $(CUL) && $(es_culture) --generate $(call es9,generate) --density $(call es9,density) \
	  --order $(call es9,order) --seed $(call es9,seed) --tmax $(call es9,tmax) \
	  --n-save $(call es9,n-save) -o $@ > /dev/null
$(CUL)/lattice.csv: $(PARAMS)/fig9.conf
	$(Q)mkdir -p $(CUL) && awk -v nx=$(call es9,lattice-nx) -v ny=$(call es9,lattice-ny) \
	  -v dx=$(call es9,lattice-dx) -v dy=$(call es9,lattice-dy) -v jit=$(call es9,lattice-jitter) \
	  -v tilt=$(call es9,lattice-tilt) -v seed=$(call es9,seed) 'BEGIN { srand(seed); pi = 3.14159265358979; \
	  print "x,y,theta,l"; for (i = 0; i < nx; i++) for (j = 0; j < ny; j++) \
	  printf "%.6f,%.6f,%.9f,20\n", dx * i + jit * (2 * rand() - 1), dy * j + jit * (2 * rand() - 1), \
	    pi / 2 + tilt * pi / 180 * (2 * rand() - 1) }' > $@.tmp && mv $@.tmp $@
$(CUL)/fig9_lattice.h5: $(ES_BIN)/culture $(DATA)/prc.h5 $(PARAMS)/paper.conf $(PARAMS)/cycle.conf \
                        $(PARAMS)/fig9.conf $(CUL)/lattice.csv
	$(Q)$(es_culture) --cells $(CUL)/lattice.csv --seed $(call es9,seed) --tmax $(call es9,tmax) \
	  --n-save $(call es9,n-save) -o $@ > /dev/null
$(CUL)/fig9_%_R.txt: $(CUL)/fig9_%.h5 $(ES_BIN)/h5cols
	$(Q)$(call es_cols,--schema culture $< /t /R)
# the cells (x, y, l, minor, theta) and their phases at the snapshot times,
# a column each (h5dump takes the columns of the cells x times matrix)
$(CUL)/fig9_%_cells.txt: $(CUL)/fig9_%.h5 $(ES_BIN)/h5cols $(PARAMS)/fig9.conf
	$(Q)trap 'rm -f $@.*.$$$$' INT TERM HUP; n=$$($(ES_BIN)/h5cols --schema culture --attr cells_n $<) && \
	  $(ES_BIN)/h5cols --schema culture $< /cells/x /cells/y /cells/l /cells/minor /cells/theta \
	    -o $@.c.$$$$ && cols="" && for k in $(call es9,snapshots); do \
	    h5dump -d /phase -s "0,$$k" -c "$$n,1" -y -m '%.17g' -o $@.k$$k.$$$$ $< > /dev/null && \
	    tr -d ' ,' < $@.k$$k.$$$$ | grep -E '^-?[0-9.]+(e[-+]?[0-9]+)?$$' > $@.p$$k.$$$$ && \
	    cols="$$cols $@.p$$k.$$$$" || exit 1; done && \
	  paste -d' ' <(grep -v '^#' $@.c.$$$$) $$cols > $@.t.$$$$ && \
	  mv $@.t.$$$$ $@; s=$$?; rm -f $@.*.$$$$; exit $$s
# scan_<density>_<order>_<seed>.h5
F10_POINTS := $(foreach r,$(call es10,density),$(foreach o,$(call es10,order),$(foreach s,$(call \
  es10,seeds),$(r)_$(o)_$(s))))
$(CUL)/scan_%.h5: $(ES_BIN)/culture $(DATA)/prc.h5 $(PARAMS)/paper.conf $(PARAMS)/cycle.conf $(PARAMS)/fig10.conf
	$(Q)mkdir -p $(CUL) && set -- $(subst _, ,$*) && $(es_culture) --generate $(call es10,generate) \
	  --density $$1 --order $$2 --seed $$3 --tmax $(call es10,tmax) --n-save $(call es10,n-save) -o $@ > /dev/null
# one line a run: density order seed, then the attributes of F10_ATTRS (sync_time NaN: never)
F10_ATTRS := R_final sync_time local_order_mean frequency_sd order_realised largest_cluster
$(CUL)/fig10.txt: $(foreach p,$(F10_POINTS),$(CUL)/scan_$(p).h5) $(ES_BIN)/h5cols
	$(Q)trap 'rm -f $@.tmp.$$$$' INT TERM HUP; { echo "# density order seed $(F10_ATTRS)"; \
	  for p in $(F10_POINTS); do printf '%s' "$$(echo $$p | tr _ ' ')"; \
	  for a in $(F10_ATTRS); do v=$$($(ES_BIN)/h5cols --schema culture --attr $$a $(CUL)/scan_$$p.h5) || exit 1; \
	    case $$v in inf|-inf|nan|-nan) v=NaN;; esac; printf ' %s' "$$v"; done; echo; \
	  done; } > $@.tmp.$$$$ && mv $@.tmp.$$$$ $@ || { rm -f $@.tmp.$$$$; false; }
$(FIGDIR)/fig9.pdf $(FIGDIR)/fig9.png: $(FIGDIR)/fig9.%: figures/fig9.gp \
    $(foreach d,random lattice,$(CUL)/fig9_$(d)_R.txt $(CUL)/fig9_$(d)_cells.txt) $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,cul='$(CUL)'; snaps='$(call es9,snapshots)'; tmax=$(call es9,tmax); nsave=$(call es9,n-save); \
	  S=$(call es9,order); rho=$(call es9,density);)
$(FIGDIR)/fig10.pdf $(FIGDIR)/fig10.png: $(FIGDIR)/fig10.%: figures/fig10.gp $(CUL)/fig10.txt $(ES_BIN)/pdfdate
	$(Q)$(call es_gnuplot,$*,cul='$(CUL)'; orders='$(call es10,order)'; tmax=$(call es10,tmax); ncell=$(call es10,generate);)
.PHONY: fig9 fig10
fig9 fig10: %: $(FIGDIR)/%.pdf $(FIGDIR)/%.png
all: $(FIGDIR)/fig9.pdf $(FIGDIR)/fig9.png $(FIGDIR)/fig10.pdf $(FIGDIR)/fig10.png
CUL_H5 := $(CUL)/fig9_random.h5 $(CUL)/fig9_lattice.h5 $(foreach p,$(F10_POINTS),$(CUL)/scan_$(p).h5)
# the ledger reads Fig. 9's two dishes (paper/claims.conf), under every hypothesis
DATA_H5 += $(CUL)/fig9_random.h5 $(CUL)/fig9_lattice.h5
.SECONDARY: $(CUL_H5)
data: $(CUL_H5)

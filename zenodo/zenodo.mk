# zenodo/zenodo.mk, included by paper/paper.mk: comparison with a Zenodo
# record and a deposit of our own reproduction.
#   make compare-zenodo ZENODO=DIR [ZMANIFEST=FILE]
#       compares the record in DIR (fetched with zenodo/fetch -o DIR ID) with
#       our data per ZMANIFEST (default zenodo/manifest.example), writes
#       $(BUILD)/zenodo/compare.md and the overlay figures
#       $(BUILD)/zenodo/fig2,3,4.{pdf,png} (record points over our curves and
#       maps); without a record it reports "skipped: record not present"
#       (never a pass)
#   make zenodo-deposit
#       $(BUILD)/zenodo-deposit/: tarball of data and figures, .zenodo.json,
#       MANIFEST.tsv (MD5 and SHA-256 per file), MD5SUMS, SHA256SUMS
ZENODO    ?=
ZMANIFEST ?= zenodo/manifest.example
ZBUILD    := $(BUILD)/zenodo
ZOVERLAY  := $(DATA)/zenodo
ZFIGDIR   := $(ZBUILD)
DEPOSIT   := $(BUILD)/zenodo-deposit

.PHONY: compare-zenodo zenodo-deposit
# gnuplot of one overlay figure: $(1) = 2|3|4, $(2) = pdf|png, $(3) = extra variables
es_zplot = TZ=UTC gnuplot -e "fmt='$(2)'; out='$(ZFIGDIR)/fig$(1).$(2).tmp'; dir='$(DATA)'; \
  zen='$(ZOVERLAY)'; $(3)" zenodo/fig$(1).gp && \
  $(if $(filter pdf,$(2)),$(ES_BIN)/pdfdate $(ZFIGDIR)/fig$(1).$(2).tmp &&) \
  mv $(ZFIGDIR)/fig$(1).$(2).tmp $(ZFIGDIR)/fig$(1).$(2)
# A record is present when DIR holds at least one file the manifest names;
# otherwise (no DIR, or an empty one) nothing is computed or plotted.
es_zfiles = awk '!/^[[:space:]]*($(es_hash)|$$)/ {f = $$2; sub(/$(es_hash).*/, "", f); print f}' $(ZMANIFEST)
compare-zenodo: $(ES_BIN)/zcompare
	$(Q)found=; if [ -n "$(ZENODO)" ] && [ -d "$(ZENODO)" ]; then \
	  for f in $$($(es_zfiles) | sort -u); do [ -e "$(ZENODO)/$$f" ] && found=1; done; fi; \
	if [ -z "$$found" ]; then \
	  echo "compare-zenodo: skipped: record not present (ZENODO='$(ZENODO)' holds none of the files of $(ZMANIFEST); fetch one with zenodo/fetch -o DIR 19547028, then make compare-zenodo ZENODO=DIR)"; \
	else \
	  $(MAKE) --no-print-directory data claims-data $(foreach s,$(SCENES),$(DATA)/gamma_$(s).txt) \
	    $(DATA)/decay.txt $(foreach x,$(MAP_DS),$(DATA)/statemap_$(x)_rgb.txt) $(ES_BIN)/pdfdate && \
	  rm -rf $(ZOVERLAY) && mkdir -p $(ZBUILD) $(ZOVERLAY) $(ZFIGDIR) && \
	  $(ES_BIN)/zcompare --record "$(ZENODO)" --data $(DATA) -o $(ZBUILD)/compare.md \
	    --overlay $(ZOVERLAY) $(ZMANIFEST) && \
	  for fmt in pdf png; do \
	    $(call es_zplot,2,$$fmt,) && $(call es_zplot,3,$$fmt,maps='$(MAP_DS)';) && \
	    $(call es_zplot,4,$$fmt,) || exit 1; done && \
	  echo "compare-zenodo: $(ZBUILD)/compare.md, overlays in $(ZFIGDIR)/"; \
	fi

DEPOSIT_FILES = $(DATA_H5) $(CLAIMS_H5) $(wildcard $(PARAMS)/*.conf) $(FIGS) paper/claims.md \
                paper/claims.conf $(wildcard paper/reproduction.pdf)
zenodo-deposit: $(DATA_H5) $(CLAIMS_H5) $(FIGS) paper/claims.md zenodo/deposit.sh
	$(Q)zenodo/deposit.sh $(DEPOSIT) $(GIT_REV) $(sort $(DEPOSIT_FILES))

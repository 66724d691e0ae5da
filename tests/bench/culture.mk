# Included by the top Makefile: the measurements of the culture stage (not
# tests: nothing in `make check` runs them).
#   make culture-check   the network against the N-cell simulation, the table
#                        of doc/culture.md §7: $(DATA)/culture_check.md (~2 min)
#   make culture-bench   build and step costs, 1e5 cells on 1 and 2 ranks (bytes
#                        compared), 1e6 cells on 2 ranks: $(DATA)/culture_bench.md
#                        (needs Open MPI and valgrind; CULTURE_BENCH_BIG=0 skips 1e6)
.PHONY: culture-check culture-bench
CULTURE_CHECK := $(BUILD)/bench/culture_check
$(CULTURE_CHECK): tests/bench/culture_check.c $(LIB) | $(BUILD)/bench
	$(CC) $(CPPFLAGS) $(CFLAGS) $(LDFLAGS) $< $(LIB) $(LDLIBS) -o $@
culture-check: $(CULTURE_CHECK)
	$(Q)mkdir -p $(DATA) && $(CULTURE_CHECK) 30000 > $(DATA)/culture_check.md.tmp && \
	  mv $(DATA)/culture_check.md.tmp $(DATA)/culture_check.md && cat $(DATA)/culture_check.md
culture-bench: programs $(BINDIR)/culture-mpi
	$(Q)BIN=$(ES_BIN) DATA=$(DATA) tests/bench/culture_bench.sh

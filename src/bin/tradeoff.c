/* tradeoff: error against cost for every numerical knob (es_tradeoff),
 * written as HDF5 (-o FILE.h5) and as a Markdown table beside it
 * (FILE.md: the .h5 suffix replaced). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_cli.h"
#include "es_h5.h"
#include "es_tradeoff.h"
#include "es_atomic.h"
#include "es_stage.h"

static const char *const opts[] = {NULL};
/* the study runs the paper's scenes, in the dynamic geometry, on the
 * half-space (its references, es_quad and the 2-D quadrature, are the
 * half-space's) */
static const char *const ignores[] = {"theta1", "theta2", "d", "d-over-l", "scene", "geometry",
                                      "thickness", "base", NULL};
static const char *const examples[] = {
    "-o tradeoff.h5", "the study, with the Markdown table tradeoff.md",
    NULL};
static const es_stage stage = {
    .prog = "tradeoff",
    .purpose = "Speed against accuracy of every numerical knob",
    .description =
        "Error (against a converged reference) and wall time of each numerical\n"
        "knob (phase grid, Chebyshev degree, tolerances, far switch, time step) on\n"
        "the paper's scenes. -o FILE.h5 is required and also writes the Markdown\n"
        "table FILE.md; the table is printed on stdout.",
    .examples = examples,
    .options = opts, .ignores = ignores};

/* The table goes through a temporary file and a rename, like the HDF5. */
static es_status write_table(const char *h5path, const es_tradeoff *t, char *md, size_t n,
                             es_err *err) {
  size_t len = strlen(h5path);
  if (len < 4 || strcmp(h5path + len - 3, ".h5") || len + 8 > n)
    return es_err_set(err, ES_EINVAL, "tradeoff", "-o/--output: '%s' must end in .h5", h5path);
  snprintf(md, n, "%.*s.md", (int)(len - 3), h5path);
  es_atomic out;
  FILE *f;
  es_status s = es_atomic_begin_stream(&out, md, "-o/--output (the table)", NULL, &f, err);
  if (s != ES_OK) return s;
  es_tradeoff_markdown(f, t);
  s = es_atomic_commit(&out, err);
  es_atomic_abort(&out);
  return s;
}

/* The stage between parsing and the exit code. */
static es_status run_stage(es_stage_run *run) {
  es_params *p = &run->p;
  es_err *err = &run->err;
  es_status s = ES_OK;
  size_t len = strlen(p->output);
  if (len < 4 || strcmp(p->output + len - 3, ".h5"))
    s = es_err_set(err, ES_EINVAL, stage.prog, "-o/--output: need FILE.h5 (got '%s')", p->output);
  if (s == ES_OK) s = es_stage_run_output(run);
  es_tradeoff *t = calloc(1, sizeof *t);
  if (s == ES_OK && !t) s = es_err_set(err, ES_ENOMEM, stage.prog, "out of memory");
  if (s == ES_OK) s = es_tradeoff_run(p, !p->quiet, t, err);
  if (s == ES_OK) s = es_tradeoff_write(run->out, t, err);
  if (s == ES_OK) s = es_stage_run_commit(run);
  char md[ES_PATH_LEN + 8];
  if (s == ES_OK) s = write_table(p->output, t, md, sizeof md, err);
  if (s == ES_OK) {
    for (int a = 0; a < t->nknobs; a++) {
      const es_tradeoff_knob *K = &t->knob[a];
      char key[64];
      if (K->def < 0) continue;
      snprintf(key, sizeof key, "%s_default_error", K->name);
      es_cli_print_double(key, K->error[K->def]);
      snprintf(key, sizeof key, "%s_default_on_front", K->name);
      es_cli_print_int(key, K->on_front);
    }
    es_cli_print_text("table", md);
    es_cli_announce(p, stage.prog, "trade-off study", t->seconds);
  }
  free(t);
  return s;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

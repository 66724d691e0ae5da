/* fig1: the geometry schematic of the paper's Fig. 1 (two cells as force
 * dipoles, θ1, θ2, d), drawn with cairo. The format follows the extension of
 * -o (.pdf or .png, 200 dpi); the PDF date is SOURCE_DATE_EPOCH or a fixed
 * date, so the output is byte-stable (es_plot_fig1). */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "es_cli.h"
#include "es_plot.h"
#include "es_stage.h"

static const char *const opts[] = {NULL};
static const char *const ignores[] = {"mu", "E", "nu", "kprime", "geometry", "pole-span",
                                      "thickness", "base", NULL};
static const char *const examples[] = {
    "--theta1 30deg --theta2 120deg --d-over-l 2 -o fig1.pdf", "the schematic of make all",
    NULL};
static const es_stage stage = {
    .prog = "fig1",
    .purpose = "Fig. 1: geometry schematic of two force dipoles",
    .description =
        "Draws the two cells (--l, --sigma) at --theta1, --theta2 and distance --d\n"
        "or --d-over-l with cairo, byte-stable. -o FILE.pdf or FILE.png (the\n"
        "extension chooses the format) is required; nothing is printed on stdout.",
    .examples = examples,
    .options = opts, .ignores = ignores};

static int ends_with(const char *s, const char *tail) {
  size_t n = strlen(s), m = strlen(tail);
  return n > m && !strcmp(s + n - m, tail);
}

/* The stage between parsing and the exit code. */
static es_status run_stage(es_stage_run *run) {
  const es_params *p = &run->p;
  es_err *err = &run->err;
  int pdf = ends_with(p->output, ".pdf"), png = ends_with(p->output, ".png");
  es_status s = ES_OK;
  if (!pdf && !png)
    s = es_err_set(err, ES_EINVAL, stage.prog, "-o/--output: '%s' must end in .pdf or .png",
                   p->output);
  if (s == ES_OK) s = es_params_check_separation(p, p->theta1, p->theta2, p->d, err);
  es_plot_geometry g = {p->l, p->sigma, p->d, p->theta1, p->theta2};
  if (s == ES_OK)
    s = es_plot_fig1(&g, pdf ? p->output : NULL, png ? p->output : NULL, 200.0, err);
  if (s != ES_OK) return s;
  char what[ES_PATH_LEN + 32];
  snprintf(what, sizeof what, "geometry schematic %s", p->output);
  es_stage_run_announce(run, what);
  return ES_OK;
}

int main(int argc, char **argv) {
  /* cairo stamps the PDF in local time, whose zone field ("Z" or
   * "+09'00") changes the file's length; in UTC it is always "Z". */
  setenv("TZ", "UTC", 1);
  tzset();
  return es_stage_main(&stage, run_stage, argc, argv);
}

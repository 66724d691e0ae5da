/* limitcycle: the Rayleigh limit cycle (period, amplitude, Floquet exponent)
 * on the uniform phase grid, written as HDF5. */
#include <stdio.h>

#include "es_cli.h"
#include "es_h5.h"
#include "es_limitcycle.h"
#include "es_stage.h"
#include "es_store.h"

static const char *const opts[] = {ES_STAGE_GRID_OPTIONS, NULL};
static const char *const ignores[] = {ES_STAGE_CYCLE_IGNORES, NULL};
static const char *const examples[] = {
    "--mu 1 -n 128 -o limitcycle.h5", "the paper's cycle on 128 phase points, written to limitcycle.h5",
    "--mu 20", "a relaxation cycle: the grid grows until the estimate meets --accuracy",
    NULL};
static const es_stage stage = {
    .prog = "limitcycle",
    .purpose = "Limit cycle of the Rayleigh oscillator x'' - mu (1 - x'^2) x' + x = 0",
    .description =
        "Finds the cycle by Newton shooting on the section x' = 0 (phase 0 at the\n"
        "maximum of x) and resamples it at t_k = k T0/n. Without -n the phase grid\n"
        "starts at 128 points and doubles until the spectral-tail estimate meets\n"
        "--accuracy.\n"
        "\n"
        "Prints key = value lines on stdout: T0, x_max, floquet_exponent, n_used,\n"
        "resolution_error. With -o FILE writes an HDF5 file: /phase, /x, /y, the\n"
        "same values as attributes and /parameters (the parameters used, with units).",
    .examples = examples,
    .options = opts, .ignores = ignores};

/* The stage between parsing and the exit code: read, run, write. */
static es_status run_stage(es_stage_run *run) {
  const es_params *p = &run->p;
  /* the grid first (chosen by the estimate unless -n is given): the output
   * records the n used */
  es_status s = es_stage_run_limitcycle(run, 0);
  if (s == ES_OK) s = es_stage_run_grid_check(run, NULL);
  if (s == ES_OK) s = es_stage_run_output(run);
  if (s == ES_OK && run->out) s = es_store_write_cycle(run->out, &run->lc, &run->err);
  if (s == ES_OK && run->out)
    s = es_h5_attr_double(run->out, "/", "resolution_error", run->grid_error, &run->err);
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s == ES_OK) {
    char what[128];
    snprintf(what, sizeof what, "limit cycle at mu = %g on %d phase points", p->mu, p->n);
    es_stage_run_announce(run, what);
    es_cli_print_double("T0", run->lc.T0);
    es_cli_print_double("x_max", run->lc.x_max);
    es_cli_print_double("floquet_exponent", run->lc.floquet);
    es_cli_print_int("n_used", p->n);
    es_cli_print_double("resolution_error", run->grid_error);
  }
  return s;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

/* prc: phase sensitivity Z = (Zx, Zy) of the limit cycle, by the adjoint
 * equation or by direct kicks, written as HDF5 together with the cycle. */
#include <stdio.h>
#include <string.h>

#include "es_cli.h"
#include "es_h5.h"
#include "es_limitcycle.h"
#include "es_prc.h"
#include "es_stage.h"
#include "es_store.h"

/* Kick of the direct method: its O(eps^2) error and the O(rtol/eps)
 * integration noise balance near rtol^(1/3) = 1e-4 at rtol 1e-12. */
#define DIRECT_EPS 1e-4

static const char *const opts[] = {"input", "method", ES_STAGE_GRID_OPTIONS, NULL};
static const char *const ignores[] = {ES_STAGE_CYCLE_IGNORES, NULL};
static const char *const examples[] = {
    "-i limitcycle.h5 -o prc.h5", "Z of the cycle that limitcycle wrote",
    "--mu 1 --method direct", "Z by kicking each phase node (a check of the adjoint)",
    NULL};
static const es_stage stage = {
    .prog = "prc",
    .purpose = "Phase sensitivity Z of the Rayleigh limit cycle",
    .description =
        "Computes Z by the adjoint method, normalised Z.F = Omega0 = 2 pi/T0, on the\n"
        "cycle read with -i (an output of limitcycle, whose mu, n and rtol are used;\n"
        "a different value given here is refused) or computed from --mu and -n.\n"
        "--method direct kicks each node by +-1e-4 instead.\n"
        "\n"
        "Prints key = value lines on stdout: Omega0, normalization_residual, Zy0,\n"
        "n_used, resolution_error. With -o FILE writes an HDF5 file: the cycle\n"
        "(/phase, /x, /y), /Zx, /Zy and /parameters (the parameters used).",
    .examples = examples,
    .options = opts, .default_method = "adjoint", .methods = "adjoint|direct",
    .ignores = ignores};

/* The methods of --method, in the order of stage.methods. */
enum { METHOD_ADJOINT, METHOD_DIRECT };

/* The stage between parsing and the exit code: read, run, write. */
static es_status run_stage(es_stage_run *run) {
  es_params *p = &run->p;
  es_err *err = &run->err;
  es_limitcycle *lc = &run->lc;
  es_status s = ES_OK;
  /* The cycle before the output: from -i its mu, n and rtol are the ones
   * used (a conflicting option is refused), and the output records them. */
  s = es_stage_run_limitcycle(run, 1);
  if (s == ES_OK)
    s = p->method_index == METHOD_DIRECT ? es_prc_direct(lc, DIRECT_EPS, p->rtol, &run->z, err)
                                         : es_prc_adjoint(lc, p->rtol, &run->z, err);
  if (s == ES_OK) s = es_stage_run_grid_check(run, &run->z);
  if (s == ES_OK) s = es_stage_run_output(run);
  if (s == ES_OK && run->out) s = es_store_write_prc(run->out, lc, &run->z, p->method, err);
  if (s == ES_OK && run->out)
    s = es_h5_attr_double(run->out, "/", "resolution_error", run->grid_error, err);
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s == ES_OK) {
    char what[128];
    snprintf(what, sizeof what, "Z by the %s method on %d phase points", p->method, run->z.n);
    es_stage_run_announce(run, what);
    es_cli_print_double("Omega0", run->z.Omega0);
    es_cli_print_double("normalization_residual", run->z.residual);
    es_cli_print_double("Zy0", run->z.Zy[0]);
    es_cli_print_int("n_used", p->n);
    es_cli_print_double("resolution_error", run->grid_error);
  }
  return s;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

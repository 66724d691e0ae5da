/* energymu: the energetic and dynamical selections across the Rayleigh
 * nonlinearity μ (log grid --mu-min..--mu-max, --n-mu points) at one
 * distance: for each μ the fractions of the state map where the minimiser of
 * H_X, resp. H_F, gives the dynamical state (all cells, and without the
 * multistable ones), the multistable and intermediate cells, the projection
 * of Zy on dX̂0/dψ and the gradient share of the slope at the selected root
 * (map median and the scenes A, B, C at their own distances).
 * The phase grid grows with μ (es_energy_mu_points). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "es_cli.h"
#include "es_energy.h"
#include "es_h5.h"
#include "es_params.h"
#include "es_stage.h"

static const char *const opts[] = {"n", "rtol", ES_STAGE_GAMMA_OPTIONS, "n-theta1", "n-theta2",
                                   "mu-min", "mu-max", "n-mu", NULL};
/* mu is swept (--mu-min..--mu-max), the orientations span the map */
static const char *const ignores[] = {"mu", "theta1", "theta2", NULL};
static const char *unused(const es_params *p, const char *key) {
  return p->n_mu == 1 && !strcmp(key, "mu-max") ? "with --n-mu 1 (the one value is --mu-min)"
                                                 : NULL;
}
static const char *const examples[] = {
    "--d-over-l 2.5 --n-theta1 46 --n-theta2 91 --geometry frozen -o energy_mu_frozen.h5", "the sweep of make energy-mu, frozen geometry",
    NULL};
static const es_stage stage = {
    .prog = "energymu",
    .purpose = "Energetic against dynamical selection across the Rayleigh nonlinearity mu",
    .description =
        "For each mu of the log grid --mu-min..--mu-max (--n-mu points): the\n"
        "fractions of the state map at one distance where the minimiser of H_X,\n"
        "resp. H_F, gives the dynamical state (all cells, and without the\n"
        "multistable ones), the multistable and intermediate cells, the projection\n"
        "of Zy on dX0/dpsi and the gradient share at the selected root (map median\n"
        "and the scenes A, B, C). The phase grid grows with mu.\n"
        "\n"
        "Prints one line a mu on stderr (unless -q). With -o FILE writes an HDF5\n"
        "file: one dataset a quantity over /mu and /parameters (the parameters\n"
        "used).",
    .examples = examples,
    .options = opts, .ignores = ignores, .unused = unused};

enum { C_MU, C_N, C_C, C_COS, C_AX, C_AF, C_AXS, C_AFS, C_MULTI, C_INTER, C_IN, C_ANTI,
       C_GSMED, C_GSA, C_GSB, C_GSC, C_HXIN, C_HFIN, C_WEAK, NCOL };
static const char *const col_name[NCOL] = {
    "/mu", "/n", "/projection_coefficient", "/projection_cosine", "/agree_HX", "/agree_HF",
    "/agree_HX_single", "/agree_HF_single", "/multistable", "/intermediate", "/in_phase",
    "/anti_phase", "/gradient_share_median", "/gradient_share_A", "/gradient_share_B",
    "/gradient_share_C", "/HX_in_phase_cells", "/HF_in_phase_cells", "/weak_verdict"};
static const char *const col_unit[NCOL] = {
    "1", "1", "rad/(nN/(nN/um)) per um/rad", "1", "fraction of cells", "fraction of cells",
    "fraction of non-multistable cells", "fraction of non-multistable cells", "cells", "cells",
    "cells", "cells", "1", "1", "1", "1", "cells", "cells",
    "0 ok, 1 warning, 2 premise fails (collinear pair at the map distance)"};

/* The row of one mu in the order of col_name. */
static void row_values(double mu, const es_energy_mu_row *r, double *v) {
  const double vals[NCOL] = {
      mu, r->n, r->projection_coefficient, r->projection_cosine, r->agree_HX, r->agree_HF,
      r->agree_HX_single, r->agree_HF_single, (double)r->multistable, (double)r->intermediate,
      (double)r->in_phase, (double)r->anti_phase, r->gradient_share_median,
      r->gradient_share_scene[0], r->gradient_share_scene[1], r->gradient_share_scene[2],
      (double)r->HX_in_phase, (double)r->HF_in_phase, r->weak_verdict};
  memcpy(v, vals, sizeof vals);
}

/* The stage between parsing and the exit code. */
static es_status run_stage(es_stage_run *run) {
  es_params *p = &run->p;
  es_err *err = &run->err;
  int nmu = p->n_mu;
  double *tab = calloc((size_t)nmu * NCOL, sizeof(double));
  double *col = malloc(sizeof(double) * (size_t)nmu);
  es_status s = tab && col ? ES_OK : es_err_set(err, ES_ENOMEM, stage.prog, "out of memory");
  if (s == ES_OK) s = es_params_check_separation(p, 0.0, 0.0, p->d, err);
  if (s == ES_OK) s = es_stage_run_output(run);
  es_energy_mu_config c = {.map = {.k = es_params_stiffness(p), .geometry = p->geometry,
                                   .cheb = p->cheb, .coupling_scale = p->coupling_scale},
                           .d = p->d, .n_theta1 = p->n_theta1, .n_theta2 = p->n_theta2,
                           .n_min = p->n, .rtol = p->rtol};
  es_params_pair(&c.map.pair, p);
  for (int i = 0; s == ES_OK && i < nmu; i++) {
    double mu = nmu == 1 ? p->mu_min
                         : p->mu_min * pow(p->mu_max / p->mu_min, (double)i / (nmu - 1));
    es_energy_mu_row row;
    s = es_energy_mu_compute(&c, mu, &row, err);
    if (s == ES_OK) row_values(mu, &row, tab + (size_t)i * NCOL);
  }
  size_t dims[1] = {(size_t)nmu};
  es_h5 *h = run->out;
  for (int c = 0; s == ES_OK && h && c < NCOL; c++) {
    for (int i = 0; i < nmu; i++) col[i] = tab[(size_t)i * NCOL + c];
    s = es_h5_write_double(h, col_name[c], col, 1, dims, col_unit[c], err);
  }
  if (s == ES_OK && h)
    s = es_h5_attr_int(h, "/", "cells", (long)p->n_theta1 * p->n_theta2, err);
  if (s == ES_OK && h)
    s = es_h5_attr_text(h, "/", "geometry",
                        p->geometry == ES_GEOMETRY_FROZEN ? "frozen" : "dynamic", err);
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s == ES_OK) {
    for (int c = 0; c < NCOL; c++) {
      for (int i = 0; i < nmu; i++) col[i] = tab[(size_t)i * NCOL + c];
      es_cli_print_list(col_name[c] + 1, col, nmu);
    }
    char what[96];
    snprintf(what, sizeof what, "%d values of mu, %d x %d maps at d/l = %g", nmu, p->n_theta1,
             p->n_theta2, p->d / p->l);
    es_stage_run_announce(run, what);
  }
  free(tab);
  free(col);
  return s;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

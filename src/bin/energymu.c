/* energymu: the energetic and dynamical selections across the Rayleigh
 * nonlinearity μ (log grid --mu-min..--mu-max, --n-mu points) at one
 * distance: for each μ the fractions of the state map where the minimiser of
 * H_X, resp. H_F, gives the dynamical state (all cells, and without the
 * multistable ones), the multistable and intermediate cells, the projection
 * of Zy on dX̂0/dψ and the gradient share of the slope at the selected root
 * (map median and the scenes A, B, C at their own distances).
 * The phase grid grows with μ (the relaxation cycle sharpens):
 * n(μ) = max(-n, 128·2^⌈log2(μ/4)⌉), at most 4096. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "es_cli.h"
#include "es_energy.h"
#include "es_gamma.h"
#include "es_h5.h"
#include "es_limitcycle.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_scene.h"
#include "es_weak.h"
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

static int phase_points(double mu, int nmin) {
  int n = 128;
  if (mu > 4) n = 128 * (1 << (int)ceil(log2(mu / 4) - 1e-12));
  if (n > 4096) n = 4096;
  return n > nmin ? n : nmin;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Median of the finite values (NAN if none). */
static double median(const double *v, long n) {
  double *w = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  if (!w) return NAN;
  long k = 0;
  for (long i = 0; i < n; i++)
    if (isfinite(v[i])) w[k++] = v[i];
  double m = NAN;
  if (k) {
    qsort(w, (size_t)k, sizeof(double), cmp_double);
    m = k % 2 ? w[k / 2] : 0.5 * (w[k / 2 - 1] + w[k / 2]);
  }
  free(w);
  return m;
}

static es_status one_mu(const es_params *p, double mu, double *row, es_err *err) {
  es_limitcycle lc = {0};
  es_prc z = {0};
  es_energy_map m = {0};
  es_energy_split_workspace *sw = NULL;
  int n = phase_points(mu, p->n);
  row[C_MU] = mu;
  row[C_N] = n;
  es_status s = es_limitcycle_compute(&lc, mu, n, p->rtol, NULL, NULL, err);
  if (s == ES_OK) s = es_prc_adjoint(&lc, p->rtol, &z, err);
  if (s == ES_OK) s = es_energy_split_prc(&lc, &z, &row[C_C], &row[C_COS], NULL, NULL, err);
  es_energy_map_config cfg;
  memset(&cfg, 0, sizeof cfg);
  es_params_pair(&cfg.pair, p);
  cfg.k = es_params_stiffness(p);
  cfg.geometry = p->geometry;
  cfg.cheb = p->cheb;
  cfg.coupling_scale = p->coupling_scale;
  if (s == ES_OK) { /* the premise at the closest (collinear) pair of the map */
    es_pair g = cfg.pair;
    es_compliance_pair_set(&g, 0, 0, p->d);
    es_weak_report rep;
    es_err e;
    es_err_clear(&e);
    es_weak_check(&g, cfg.k, lc.x_max, lc.floquet, p->geometry, p->coupling_scale, &rep, &e);
    row[C_WEAK] = rep.verdict;
  }
  if (s == ES_OK) s = es_energy_map_compute(&cfg, &lc, &z, p->d, p->n_theta1, p->n_theta2, &m, err);
  if (s == ES_OK) {
    long cells = (long)m.n1 * m.n2, cnt[3] = {0, 0, 0}, multi = 0, hx0 = 0, hf0 = 0;
    for (long c = 0; c < cells; c++) {
      cnt[(int)m.state[c]]++;
      multi += m.multistable[c] != 0;
      hx0 += m.state_HX[c] == ES_STATE_IN_PHASE;
      hf0 += m.state_HF[c] == ES_STATE_IN_PHASE;
    }
    row[C_AX] = es_energy_agreement(m.state, m.state_HX, NULL, cells);
    row[C_AF] = es_energy_agreement(m.state, m.state_HF, NULL, cells);
    row[C_AXS] = es_energy_agreement(m.state, m.state_HX, m.multistable, cells);
    row[C_AFS] = es_energy_agreement(m.state, m.state_HF, m.multistable, cells);
    row[C_MULTI] = (double)multi;
    row[C_INTER] = (double)cnt[2];
    row[C_IN] = (double)cnt[0];
    row[C_ANTI] = (double)cnt[1];
    row[C_GSMED] = median(m.gradient_share, cells);
    row[C_HXIN] = (double)hx0;
    row[C_HFIN] = (double)hf0;
  }
  if (s == ES_OK) s = es_energy_split_alloc(&sw, &lc, &z, p->cheb, err);
  for (int i = 0; s == ES_OK && i < ES_SCENE_COUNT; i++) {
    const es_scene *sc = es_scene_get(i);
    es_pair g = cfg.pair;
    es_compliance_pair_set(&g, sc->theta1, sc->theta2, sc->d_over_l * p->l);
    es_energy_split sp;
    s = es_energy_split_compute(sw, &g, cfg.k, p->geometry, p->coupling_scale, NULL, &sp, err);
    if (s == ES_OK) row[C_GSA + i] = sp.gradient_share;
  }
  es_energy_split_free(sw);
  es_energy_map_free(&m);
  es_prc_free(&z);
  es_limitcycle_free(&lc);
  if (s != ES_OK) {
    char ctx[64];
    snprintf(ctx, sizeof ctx, "mu = %g", mu);
    return es_err_context(err, ctx);
  }
  return ES_OK;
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
  for (int i = 0; s == ES_OK && i < nmu; i++) {
    double mu = nmu == 1 ? p->mu_min
                         : p->mu_min * pow(p->mu_max / p->mu_min, (double)i / (nmu - 1));
    s = one_mu(p, mu, tab + (size_t)i * NCOL, err);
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

/* statemap: in-phase / anti-phase / intermediate state over (θ1, θ2) at one
 * distance, with ΔΓ and the stable root used for the classification. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "es_cli.h"
#include "es_energy.h"
#include "es_gamma.h"
#include "es_h5.h"
#include "es_prc.h"
#include "es_statemap.h"
#include "es_weak.h"
#include "es_stage.h"
#include "es_selfcycle.h"
#include "es_params.h"

static const char *const opts[] = {ES_STAGE_CYCLE_OPTIONS, ES_STAGE_GAMMA_OPTIONS, "n-theta1",
                                   "n-theta2", "model", "tolerance", "every-cell", NULL};
static const char *const ignores[] = {"theta1", "theta2", "scene", NULL};
/* only the auto model tier weighs --tolerance */
static const char *unused(const es_params *p, const char *key) {
  return !strcmp(key, "tolerance") && strcmp(p->model, "auto") ? "without --model auto" : NULL;
}
static const char *const examples[] = {
    "-i prc.h5 --d-over-l 2.5 --n-theta1 91 --n-theta2 181 -o statemap_2.5.h5", "Fig. 3(a): the state on a 1-degree grid at d = 2.5 l",
    NULL};
static const es_stage stage = {
    .prog = "statemap",
    .purpose = "State map over the orientations of a pair at one distance",
    .description =
        "The state (in-phase, anti-phase, intermediate), dGamma and dphi* over\n"
        "theta1 in [0, pi/2] x theta2 in [0, pi] at --d or --d-over-l (OpenMP; the\n"
        "same bytes at any thread count), and the states at the minima of the\n"
        "elastic energies H_X and H_F. The cycle and Z come from -i (an output of\n"
        "prc) or are computed.\n"
        "\n"
        "Prints key = value lines on stdout: in_phase, anti_phase, intermediate,\n"
        "multistable, agree_HX, agree_HF, n_used, cheb_used, resolution_error (Gamma's\n"
        "terms), dgamma_error_bound (dGamma's relative error at the scenes'\n"
        "orientations, the probes of the resolution).\n"
        "With -o FILE writes an HDF5 file: /theta1, /theta2, /state, /n_stable,\n"
        "/dGamma, /dphi_star, /state_HX, /state_HF, /HX_in_minus_anti,\n"
        "/HF_in_minus_anti (--model: /model, /model_error) and /parameters.",
    .examples = examples,
    .options = opts, .ignores = ignores, .unused = unused};

typedef struct {
  double start, last;
} progress_state;

/* Shown only on a terminal and only once the map has run for a second. */
static void progress(void *ctx, double f) {
  progress_state *ps = ctx;
  double now = es_cli_clock();
  if (now - ps->start < 1.0 || now - ps->last < 0.2) return;
  ps->last = now;
  fprintf(stderr, "\r[%s] %5.1f%%", es_cli_name("statemap"), 100 * f);
  fflush(stderr);
}

/* The energetic states beside the dynamical one (es_energy_map on the same
 * grid) and the fractions of cells where they agree with it. */
static es_status write_energy(es_h5 *h, const es_statemap *m, const es_energy_map *em,
                              double agree[2], es_err *err) {
  size_t dd[2] = {(size_t)m->n1, (size_t)m->n2};
  es_status s = es_h5_write_int8(h, "/state_HX", em->state_HX, 2, dd,
                                 "minimiser of H_X: 0 in-phase, 1 anti-phase, 2 intermediate", err);
  if (s == ES_OK)
    s = es_h5_write_int8(h, "/state_HF", em->state_HF, 2, dd,
                         "minimiser of H_F: 0 in-phase, 1 anti-phase, 2 intermediate", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/HX_in_minus_anti", em->HX_in_minus_anti, 2, dd, "fJ", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/HF_in_minus_anti", em->HF_in_minus_anti, 2, dd, "fJ", err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "agree_HX", agree[0], err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "agree_HF", agree[1], err);
  return s;
}

static es_status write_output(es_h5 *h, const es_statemap *m, es_err *err) {
  size_t d1[1] = {(size_t)m->n1}, d2[1] = {(size_t)m->n2};
  size_t dd[2] = {(size_t)m->n1, (size_t)m->n2};
  es_status s = es_h5_write_double(h, "/theta1", m->theta1, 1, d1, "rad", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/theta2", m->theta2, 1, d2, "rad", err);
  if (s == ES_OK)
    s = es_h5_write_int8(h, "/state", m->state, 2, dd,
                         "0 in-phase, 1 anti-phase, 2 intermediate, 3 multistable", err);
  if (s == ES_OK)
    s = es_h5_write_int8(h, "/n_stable", m->n_stable, 2, dd, "stable roots of Gamma", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/dGamma", m->dGamma, 2, dd, "rad/(1/omega)", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/dphi_star", m->dphi_star, 2, dd, "rad", err);
  if (s == ES_OK && m->model)
    s = es_h5_write_int8(h, "/model", m->model, 2, dd,
                         "tier used: 0 dynamic, 1 frozen, 2 far-field", err);
  if (s == ES_OK && m->model_error)
    s = es_h5_write_double(h, "/model_error", m->model_error, 2, dd, "relative to dGamma", err);
  const char *names[] = {"in_phase", "anti_phase", "intermediate", "multistable"};
  for (int i = 0; s == ES_OK && i < ES_STATE_COUNT; i++) s = es_h5_attr_int(h, "/", names[i], m->counts[i], err);
  return s;
}

/* The stage between parsing and the exit code: read, run, write. */
static es_status run_stage(es_stage_run *run) {
  const es_params *p = &run->p;
  es_err *err = &run->err;
  es_statemap m = {0};
  es_energy_map em = {0};
  double agree[2] = {NAN, NAN};
  progress_state ps = {run->t0, run->t0};
  int show = !p->quiet && isatty(STDERR_FILENO);
  es_status s = es_params_check_separation(p, 0.0, 0.0, p->d, err);
  es_pair probe[3]; /* the scenes' orientations at the map's distance */
  for (int i = 0; i < 3; i++) {
    es_params_pair(&probe[i], p);
    es_compliance_pair_set(&probe[i], i == 1 ? 0.0 : M_PI / 2, i == 0 ? M_PI / 2 : 0.0, p->d);
  }
  if (s == ES_OK) s = es_stage_run_prepare(run, probe, 3);
  /* premises over a coarse set of orientations of the map */
  for (int a = 0; s == ES_OK && a < 3; a++)
    for (int b = 0; s == ES_OK && b < 5; b++) {
      es_pair g;
      es_params q = *p;
      q.quiet = p->quiet || a + b > 0; /* one warning is enough */
      es_params_pair(&g, p);
      es_compliance_pair_set(&g, a * M_PI / 4, b * M_PI / 4, p->d);
      s = es_stage_weak_check(&q, &g, &run->lc, stage.prog, 1, err);
    }
  es_statemap_config cfg;
  if (s == ES_OK) s = es_stage_statemap_config(p, &cfg, err);
  cfg.no_symmetry = p->every_cell; /* (the map-symmetry claim compares cells computed apart) */
  if (s == ES_OK)
    s = es_statemap_compute(&cfg, &run->lc, &run->z, p->d, p->n_theta1, p->n_theta2,
                            show ? progress : NULL, &ps, &m, err);
  if (show && ps.last > run->t0) fprintf(stderr, "\r\033[K");
  if (s == ES_OK) { /* the energetic states on the same grid */
    es_energy_map_config ec = {cfg.pair, cfg.coupling.k, cfg.coupling.geometry, cfg.coupling.cheb,
                               cfg.coupling.coupling_scale};
    s = es_energy_map_compute(&ec, &run->lc, NULL, p->d, p->n_theta1, p->n_theta2, &em, err);
    long cells = (long)m.n1 * m.n2;
    if (s == ES_OK) agree[0] = es_energy_agreement(m.state, em.state_HX, NULL, cells);
    if (s == ES_OK) agree[1] = es_energy_agreement(m.state, em.state_HF, NULL, cells);
  }
  if (s == ES_OK && run->out) s = write_output(run->out, &m, err);
  if (s == ES_OK && run->out) /* 1: every cell computed, 0: mirror cells copied */
    s = es_h5_attr_int(run->out, "/", "every_cell", p->every_cell, err);
  if (s == ES_OK && run->out) s = write_energy(run->out, &m, &em, agree, err);
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s == ES_OK) {
    es_cli_print_int("in_phase", m.counts[0]);
    es_cli_print_int("anti_phase", m.counts[1]);
    es_cli_print_int("intermediate", m.counts[2]);
    es_cli_print_int("multistable", m.counts[3]);
    es_stage_run_print_resolution(run);
    es_cli_print_double("agree_HX", agree[0]);
    es_cli_print_double("agree_HF", agree[1]);
    char what[128];
    snprintf(what, sizeof what, "state map %d x %d at d/l = %g", m.n1, m.n2, p->d / p->l);
    es_stage_run_announce(run, what);
  }
  es_statemap_free(&m);
  es_energy_map_free(&em);
  return s;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

/* dns: direct simulation of the coupled cells with the per-beat phase
 * difference, beside the phase-model prediction from Γ. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "es_cli.h"
#include "es_dns.h"
#include "es_gamma.h"
#include "es_h5.h"
#include "es_prc.h"
#include "es_weak.h"
#include "es_stage.h"
#include "es_selfcycle.h"
#include "es_params.h"

static const char *const opts[] = {"input", "scene", "dphi0", "tmax", "dt", "rtol", "method",
                                   "coupling-scale", "n", "cheb", "far-switch", "cycle",
                                   "accuracy", "strict", NULL};
static const es_stage stage = {
    "dns",
    "Direct simulation of two coupled cells with phase read-out and the phase model "
    "(input: bin/prc output; without -i the cycle is computed)",
    opts, "rk4", "rk4|adaptive", NULL};

/* The methods of --method, in the order of stage.methods. */
enum { METHOD_RK4, METHOD_ADAPTIVE };

static es_status write_output(es_h5 *h, const es_dns_result *r, const double *pt,
                              const double *pd, size_t np, const es_dns_summary *m,
                              es_err *err) {
  size_t nb[1] = {r->nbeats}, npm[1] = {np};
  es_status s = es_h5_write_double(h, "/t", r->t, 1, nb, "1/omega", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/dphi", r->dphi, 1, nb, "rad", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/phase_model_t", pt, 1, npm, "1/omega", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/phase_model_dphi", pd, 1, npm, "rad", err);
  const struct { const char *name; double value; } attr[] = {
      {"T_over_T0", m->T_over_T0},
      {"final_dphi", m->final_dphi},
      {"sync_time", m->sync_time},
      {"phase_model_sync_time", m->phase_model_sync_time},
      {"T_over_T0_phase_model", m->T_over_T0_phase_model},
      {"steps", m->steps},
      {"T_over_T0_self_exact", m->T_over_T0_self_exact}};
  for (size_t i = 0; s == ES_OK && i < sizeof attr / sizeof attr[0]; i++)
    s = es_h5_attr_double(h, "/", attr[i].name, attr[i].value, err);
  return s;
}

/* The stage between parsing and the exit code: read, run, write. */
static es_status run_stage(es_stage_run *run) {
  const es_params *p = &run->p;
  es_err *err = &run->err;
  es_gamma_workspace *ws = NULL;
  es_dns_result r = {0};
  double *pt = NULL, *pd = NULL;
  size_t np = 0;
  es_pair g;
  es_params_pair(&g, p);
  double k = es_params_stiffness(p);
  es_status s = es_params_check_separation(p, p->theta1, p->theta2, p->d, err);
  /* the cycle first: its parameters are the ones the output records */
  if (s == ES_OK) s = es_stage_run_cycle(run);
  if (s == ES_OK) s = es_stage_run_cheb(run, &g, 1);
  if (s == ES_OK) s = es_stage_run_output(run);
  if (s == ES_OK) s = es_stage_run_resolution(run);
  const es_limitcycle *lc = &run->lc;
  if (s == ES_OK && !(p->dt <= lc->T0 / 4))
    s = es_err_set(err, ES_EINVAL, stage.prog, "--dt: %g exceeds T0/4 = %g", p->dt, lc->T0 / 4);
  /* per-beat records and phase-model samples: 32 bytes a period */
  double mb = 32 * (p->tmax / lc->T0 + 2) / 1e6;
  if (s == ES_OK && mb > 1024)
    s = es_err_set(err, ES_EINVAL, stage.prog,
                   "--tmax: %g (%.3g periods) would need %.3g MB for the per-beat records "
                   "(limit 1024 MB)", p->tmax, p->tmax / lc->T0, mb);
  /* the simulation is exact at any coupling; only its phase model is not */
  if (s == ES_OK) s = es_stage_weak_check(p, &g, lc->x_max, stage.prog, 0, err);
  if (s == ES_OK) s = es_gamma_workspace_alloc(&ws, lc, &run->z, p->cheb, err);
  if (s == ES_OK) s = es_gamma_compute(ws, &g, k, p->geometry, p->coupling_scale, err);
  if (s == ES_OK) {
    es_dns_config c = {.sys = {.pair = &g, .mu = lc->mu, .k = k, .scale = p->coupling_scale,
                       .geometry = p->geometry},
                       .method = p->method_index == METHOD_ADAPTIVE ? ES_DNS_ADAPTIVE : ES_DNS_RK4,
                       .dt = p->dt, .rtol = p->rtol > 1e-13 ? p->rtol : 1e-13, .tmax = p->tmax,
                       .dphi0 = p->dphi0};
    s = es_dns_run(&c, lc, &r, err);
  }
  const es_gamma_result *gr = ws ? es_gamma_workspace_result(ws) : NULL;
  if (s == ES_OK) s = es_dns_phase_model(gr, p->dphi0, p->tmax, run->T0_bare, &pt, &pd, &np, err);
  double om_exact = 0;
  if (s == ES_OK)
    s = es_selfcycle_exact_frequency(&g, k, p->geometry, lc->mu, lc->n, p->rtol, &om_exact, err);
  es_dns_summary m;
  if (s == ES_OK) es_dns_summarize(&r, gr, pt, pd, np, run->T0_bare, om_exact, &m);
  if (s == ES_OK && run->out) s = write_output(run->out, &r, pt, pd, np, &m, err);
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s == ES_OK) {
    es_cli_print_double("T_over_T0", m.T_over_T0);
    es_cli_print_double("final_dphi", m.final_dphi);
    es_cli_print_double("sync_time", m.sync_time);
    es_cli_print_double("phase_model_sync_time", m.phase_model_sync_time);
    es_cli_print_double("phase_model_final_dphi", m.phase_model_final_dphi);
    es_cli_print_double("T_over_T0_phase_model", m.T_over_T0_phase_model);
    es_cli_print_double("T_over_T0_self_exact", m.T_over_T0_self_exact);
    es_cli_print_int("beats", (long)r.nbeats);
    es_stage_run_print_resolution(run);
    char what[128];
    snprintf(what, sizeof what, "direct simulation, %zu steps, %zu beats", r.steps, r.nbeats);
    es_stage_run_announce(run, what);
  }
  free(pt);
  free(pd);
  es_dns_result_free(&r);
  es_gamma_workspace_free(ws);
  return s;
}

int main(int argc, char **argv) {
  es_stage_run run;
  int rc = es_stage_run_begin(&run, &stage, argc, argv);
  return rc >= 0 ? rc : es_stage_run_end(&run, run_stage(&run));
}

/* dns: direct simulation of the coupled cells with the per-beat phase
 * difference, beside the phase-model prediction from Γ. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "es_cli.h"
#include "es_dns.h"
#include "es_gamma.h"
#include "es_h5.h"
#include "es_prc.h"
#include "es_weak.h"
#include "es_stage.h"
#include "es_selfcycle.h"
#include "es_params.h"

static const char *const opts[] = {ES_STAGE_CYCLE_OPTIONS, ES_STAGE_GAMMA_OPTIONS, "scene",
                                   "dphi0", "tmax", "dt", "method", "compliance", "stop",
                                   "lock-tol", "lock-window", "integration", NULL};
static const char *const examples[] = {
    "-i prc.h5 --scene C --dphi0 1.5708 --tmax 40000 -o dns_C.h5", "scene C from dphi = pi/2, beside the phase model",
    NULL};
static const char *const option_help[] = {
    "tmax", "duration of the direct simulation",
    "dt", "RK4 time step (the adaptive method's first step)",
    NULL};
static const es_stage stage = {
    .prog = "dns",
    .purpose = "Direct simulation of two coupled cells beside the phase model",
    .description =
        "Integrates the coupled oscillators (RK4, or --method adaptive: rk8pd; M\n"
        "from the kernels, or --compliance chebyshev: interpolants) and reads the\n"
        "phase difference once a beat, from interpolated maxima of x; beside it\n"
        "the phase model dDphi/dt = Gamma(Dphi). The cycle and Z come from -i (an\n"
        "output of prc) or are computed. Refused where the dynamic geometry is\n"
        "undefined; a run in which a cell's poles meet stops with exit status 1.\n"
        "\n"
        "Prints key = value lines on stdout: T_over_T0, final_dphi, sync_time,\n"
        "phase_model_sync_time, phase_model_final_dphi, T_over_T0_phase_model,\n"
        "T_over_T0_self_exact, beats, n_used, cheb_used, resolution_error (the\n"
        "phase model's Gamma terms), dgamma_error_bound (its dGamma). With -o\n"
        "FILE writes an HDF5 file: /t, /dphi (per beat), /phase_model_t,\n"
        "/phase_model_dphi, the values as attributes and /parameters.",
    .examples = examples, .option_help = option_help,
    .options = opts, .default_method = "rk4", .methods = "rk4|adaptive"};

/* The methods of --method, in the order of stage.methods. */
enum { METHOD_RK4, METHOD_ADAPTIVE };

static es_status write_output(es_h5 *h, const es_dns_result *r, const double *pt,
                              const double *pd, size_t np, es_err *err) {
  size_t nb[1] = {r->nbeats}, npm[1] = {np};
  es_status s = es_h5_write_double(h, "/t", r->t, 1, nb, "1/omega", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/dphi", r->dphi, 1, nb, "rad", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/phase_model_t", pt, 1, npm, "1/omega", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/phase_model_dphi", pd, 1, npm, "rad", err);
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
  int crit = 0; /* the lock criterion was asked */
  es_status s = es_params_check_separation(p, p->theta1, p->theta2, p->d, err);
  /* M: the kernels (the paper's) or the interpolants (dynamic geometry only) */
  int cheb = !strcmp(p->compliance, "chebyshev");
  if (s == ES_OK && !cheb && strcmp(p->compliance, "exact"))
    s = es_err_set(err, ES_EINVAL, stage.prog, "--compliance: '%s' is neither 'exact' nor 'chebyshev'",
                   p->compliance);
  if (s == ES_OK && cheb && p->geometry == ES_GEOMETRY_FROZEN)
    s = es_err_set(err, ES_EINVAL, stage.prog,
                   "--compliance chebyshev: the frozen geometry inverts M once; it needs no interpolant");
  if (s == ES_OK) s = es_stage_run_prepare(run, &g, 1);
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
  if (s == ES_OK) s = es_stage_weak_check(p, &g, lc, stage.prog, 0, err);
  if (s == ES_OK) s = es_gamma_workspace_alloc(&ws, lc, &run->z, p->cheb, err);
  if (s == ES_OK) s = es_gamma_compute(ws, &g, k, p->geometry, p->coupling_scale, err);
  if (s == ES_OK) {
    es_dns_config c = es_stage_dns_config(
        p, &g, lc, p->method_index == METHOD_ADAPTIVE ? ES_DNS_ADAPTIVE : ES_DNS_RK4, p->dphi0);
    crit = c.lock.tol > 0;
    s = es_dns_run(&c, lc, &r, err);
  }
  const es_gamma_result *gr = ws ? es_gamma_workspace_result(ws) : NULL;
  if (s == ES_OK) s = es_dns_phase_model(gr, p->dphi0, p->tmax, run->T0_bare, &pt, &pd, &np, err);
  double om_exact = 0;
  if (s == ES_OK)
    s = es_selfcycle_exact_frequency(&g, k, p->geometry, lc->mu, lc->n, p->rtol, &om_exact, err);
  es_dns_summary m = {0};
  if (s == ES_OK) es_dns_summarize(&r, gr, pt, pd, np, run->T0_bare, om_exact, &m);
  double gam_end = gr && s == ES_OK ? es_gamma_eval(gr, 0, r.final_dphi, NULL) : NAN;
  /* the summary, and what the interpolants cost in accuracy */
  const es_stage_value attrs[] = {
      ES_STAGE_D("T_over_T0", m.T_over_T0), ES_STAGE_D("final_dphi", m.final_dphi),
      ES_STAGE_D("sync_time", m.sync_time),
      ES_STAGE_D("phase_model_sync_time", m.phase_model_sync_time),
      ES_STAGE_D("T_over_T0_phase_model", m.T_over_T0_phase_model),
      ES_STAGE_D("steps", m.steps), ES_STAGE_D("T_over_T0_self_exact", m.T_over_T0_self_exact),
      ES_STAGE_D_IF(cheb, "compliance_error", r.cheb_error),
      ES_STAGE_I_IF(cheb, "compliance_patches", r.cheb_patches),
      ES_STAGE_I_IF(cheb, "compliance_fallbacks", r.cheb_fallbacks),
      /* the criterion's verdict (1 locked, 2 drifting), the drift at the end, its cost */
      ES_STAGE_D_IF(crit, "lock_verdict", r.verdict), ES_STAGE_D_IF(crit, "drift_rate", r.rate),
      ES_STAGE_D_IF(crit, "drift_rate_error", r.rate_err),
      ES_STAGE_D_IF(crit, "phase_model_rate", gam_end), ES_STAGE_D_IF(crit, "lock_slope", r.slope),
      ES_STAGE_D_IF(crit, "lock_window", r.window), ES_STAGE_D_IF(crit, "t_end", r.t_end),
      ES_STAGE_D_IF(crit, "steps_extra", r.extra_steps), ES_STAGE_D_IF(crit, "bursts", r.bursts)};
  const es_stage_value lines[] = {
      ES_STAGE_D("T_over_T0", m.T_over_T0), ES_STAGE_D("final_dphi", m.final_dphi),
      ES_STAGE_D("sync_time", m.sync_time),
      ES_STAGE_D("phase_model_sync_time", m.phase_model_sync_time),
      ES_STAGE_D("phase_model_final_dphi", m.phase_model_final_dphi),
      ES_STAGE_D("T_over_T0_phase_model", m.T_over_T0_phase_model),
      ES_STAGE_D("T_over_T0_self_exact", m.T_over_T0_self_exact),
      ES_STAGE_I("beats", r.nbeats),
      ES_STAGE_D_IF(cheb, "compliance_error", r.cheb_error),
      ES_STAGE_I_IF(cheb, "compliance_patches", r.cheb_patches),
      ES_STAGE_I_IF(cheb, "compliance_fallbacks", r.cheb_fallbacks),
      ES_STAGE_D_IF(crit, "lock_verdict", r.verdict), ES_STAGE_D_IF(crit, "drift_rate", r.rate),
      ES_STAGE_D_IF(crit, "drift_rate_error", r.rate_err),
      ES_STAGE_D_IF(crit, "phase_model_rate", gam_end), ES_STAGE_D_IF(crit, "lock_slope", r.slope),
      ES_STAGE_D_IF(crit, "lock_window", r.window), ES_STAGE_D_IF(crit, "t_end", r.t_end),
      ES_STAGE_D_IF(crit, "steps_extra", r.extra_steps), ES_STAGE_D_IF(crit, "bursts", r.bursts)};
  if (s == ES_OK && run->out) s = write_output(run->out, &r, pt, pd, np, err);
  if (s == ES_OK && run->out) s = es_stage_write_values(run->out, ES_STAGE_VALUES(attrs), err);
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s == ES_OK) {
    es_stage_print_values(ES_STAGE_VALUES(lines));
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

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

/* gamma: the phase-coupling function Γ(Δφ) of one configuration, its roots,
 * their stability, ΔΓ, the paper's state and the self-shifted frequency Ω. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "es_cli.h"
#include "es_compliance.h"
#include "es_gamma.h"
#include "es_greens.h"
#include "es_h5.h"
#include "es_model.h"
#include "es_weak.h"
#include "es_prc.h"
#include "es_stage.h"
#include "es_selfcycle.h"
#include "es_params.h"

static const char *const opts[] = {ES_STAGE_CYCLE_OPTIONS, ES_STAGE_GAMMA_OPTIONS, "scene",
                                   "method", "model", "tolerance", NULL};
/* a model tier computes by its own method; only auto weighs --tolerance */
static const char *unused(const es_params *p, const char *key) {
  if (!strcmp(key, "method") && p->model[0]) return "with --model (the tier chooses the method)";
  if (!strcmp(key, "tolerance") && strcmp(p->model, "auto")) return "without --model auto";
  return NULL;
}
static const char *const examples[] = {
    "-i prc.h5 --scene A -o gamma_A.h5", "Gamma of the paper's scene A on the cycle prc wrote",
    "--scene A --geometry frozen", "the same with the poles at rest, the cycle computed",
    NULL};
static const es_stage stage = {
    .prog = "gamma",
    .purpose = "Phase-coupling function Gamma of two cells, its roots and their stability",
    .description =
        "Gamma1, Gamma2 and Gamma = Gamma2 - Gamma1 of one configuration, all roots\n"
        "(each once) with their stability, dGamma, the state by the paper's rule\n"
        "and the self-shifted frequency Omega. The cycle and Z come from -i (an\n"
        "output of prc; its mu, n, rtol are used) or are computed on the grid the\n"
        "estimate chooses for --accuracy.\n"
        "\n"
        "Prints key = value lines on stdout: dGamma, n_stable, stable, unstable,\n"
        "state, dphi_star, Omega, Omega0, Omega_self_exact (with --model:\n"
        "model_used, model_error_estimate; on a layer with --model auto also\n"
        "model_substrate, half-space or layer, and model_substrate_estimate, the\n"
        "estimated effect of the half-space on Gamma relative to dGamma), n_used,\n"
        "cheb_used, resolution_error (estimated relative error of Gamma's terms),\n"
        "dgamma_error_bound (of dGamma: what --accuracy asks for; kappa =\n"
        "max|Gamma_i|/dGamma times the grid's part).\n"
        "With -o FILE writes an HDF5 file: /dphi, /Gamma, /Gamma1, /Gamma2,\n"
        "/stable_roots, /unstable_roots, the values above as attributes and\n"
        "/parameters (the parameters used, with units).",
    .examples = examples,
    .options = opts, .default_method = "chebyshev", .methods = "chebyshev|nodal",
    .unused = unused};

/* The curves and roots (the values go by es_stage_write_values). */
static es_status write_curves(const es_gamma_result *r, es_h5 *h, es_err *err) {
  int n = 2 * (r->nmodes - 1) + 1; /* plot grid: n+1 points on [-π, π] */
  size_t dims[1] = {(size_t)n};
  double *buf = malloc(sizeof(double) * 4 * (size_t)n);
  if (!buf) return es_err_set(err, ES_ENOMEM, "gamma", "out of memory");
  for (int i = 0; i < n; i++) {
    double x = -M_PI + 2 * M_PI * i / (n - 1);
    buf[i] = x;
    buf[n + i] = es_gamma_eval(r, 1, x, NULL);
    buf[2 * n + i] = es_gamma_eval(r, 2, x, NULL);
    buf[3 * n + i] = es_gamma_eval(r, 0, x, NULL);
  }
  es_status s = es_h5_write_double(h, "/dphi", buf, 1, dims, "rad", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/Gamma1", buf + n, 1, dims, "rad/(1/omega)", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/Gamma2", buf + 2 * n, 1, dims, "rad/(1/omega)", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/Gamma", buf + 3 * n, 1, dims, "rad/(1/omega)", err);
  free(buf);
  size_t ns[1] = {(size_t)r->nstable}, nu[1] = {(size_t)r->nunstable};
  double none = NAN;
  if (s == ES_OK)
    s = es_h5_write_double(h, "/stable_roots", r->nstable ? r->stable : &none, 1,
                           r->nstable ? ns : (size_t[]){1}, "rad", err);
  if (s == ES_OK)
    s = es_h5_write_double(h, "/unstable_roots", r->nunstable ? r->unstable : &none, 1,
                           r->nunstable ? nu : (size_t[]){1}, "rad", err);
  return s;
}

/* The methods of --method, in the order of stage.methods. */
enum { METHOD_CHEBYSHEV, METHOD_NODAL };

/* The stage between parsing and the exit code: read, run, write. */
static es_status run_stage(es_stage_run *run) {
  const es_params *p = &run->p;
  es_err *err = &run->err;
  es_gamma_workspace *ws = NULL;
  es_model_workspace *mw = NULL;
  es_model_choice ch = {.used = ES_MODEL_DYNAMIC};
  double om_exact = 0;
  es_status s = es_params_check_separation(p, p->theta1, p->theta2, p->d, err);
  es_pair g;
  es_params_pair(&g, p);
  if (s == ES_OK) s = es_stage_run_prepare(run, &g, 1);
  const es_limitcycle *lc = &run->lc;
  double k = es_params_stiffness(p);
  if (s == ES_OK) s = es_stage_weak_check(p, &g, lc, stage.prog, 1, err);
  if (s == ES_OK) s = es_gamma_workspace_alloc(&ws, lc, &run->z, p->cheb, err);
  if (s == ES_OK && p->model[0]) { /* a model tier: its own workspace and result */
    es_model tier;
    s = es_model_parse(p->model, &tier, err);
    if (s == ES_OK) s = es_model_workspace_alloc(&mw, lc, &run->z, p->cheb, err);
    if (s == ES_OK) s = es_model_compute(mw, &g, k, tier, p->tolerance, p->coupling_scale, &ch, err);
  } else if (s == ES_OK) {
    if (p->method_index == METHOD_NODAL)
      s = es_gamma_compute_nodal(ws, &g, k, p->geometry, p->coupling_scale, err);
    else
      s = es_gamma_compute(ws, &g, k, p->geometry, p->coupling_scale, err);
  }
  if (s == ES_OK)
    s = es_selfcycle_exact_frequency(&g, k, p->geometry, lc->mu, lc->n, p->rtol, &om_exact, err);
  const es_gamma_result *r = mw ? es_model_result(mw) : ws ? es_gamma_workspace_result(ws) : NULL;
  /* auto on a layer: which substrate it used, and its estimate of the difference */
  int layer_auto = mw && !strcmp(p->model, "auto") && g.medium.type != &es_greens_halfspace;
  es_h5 *h = run->out;
  if (s == ES_OK && h) s = write_curves(r, h, err);
  if (s == ES_OK && h) {
    const char *geometry = p->geometry == ES_GEOMETRY_FROZEN ? "frozen" : "dynamic";
    const es_stage_value attrs[] = {
        ES_STAGE_D("theta1", p->theta1), ES_STAGE_D("theta2", p->theta2), ES_STAGE_D("d", p->d),
        ES_STAGE_D("dGamma", r->dGamma), ES_STAGE_D("Gamma_max", r->Gamma_max),
        ES_STAGE_D("Gamma_min", r->Gamma_min), ES_STAGE_D("Omega", r->Omega),
        ES_STAGE_D("dphi_star", r->dphi_star), ES_STAGE_D("Omega_self_exact", om_exact),
        ES_STAGE_T("state", es_gamma_state_name(r->state)), ES_STAGE_I("n_stable", r->nstable),
        ES_STAGE_T("geometry", geometry),
        ES_STAGE_T_IF(mw, "model_used", es_model_name(ch.used)),
        ES_STAGE_D_IF(mw, "model_error", ch.error_estimate),
        ES_STAGE_T_IF(layer_auto, "model_substrate", ch.halfspace ? "half-space" : "layer"),
        ES_STAGE_D_IF(layer_auto, "model_substrate_estimate", ch.substrate_estimate)};
    s = es_stage_write_values(h, ES_STAGE_VALUES(attrs), err);
  }
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s == ES_OK) {
    const es_stage_value lines[] = {
        ES_STAGE_D("dGamma", r->dGamma), ES_STAGE_I("n_stable", r->nstable),
        ES_STAGE_L("stable", r->stable, r->nstable),
        ES_STAGE_L("unstable", r->unstable, r->nunstable),
        ES_STAGE_T("state", es_gamma_state_name(r->state)), ES_STAGE_D("dphi_star", r->dphi_star),
        ES_STAGE_D("Omega", r->Omega), ES_STAGE_D("Omega0", run->z.Omega0),
        ES_STAGE_D("Omega_self_exact", om_exact),
        ES_STAGE_T_IF(mw, "model_used", es_model_name(ch.used)),
        ES_STAGE_D_IF(mw, "model_error_estimate", ch.error_estimate),
        ES_STAGE_T_IF(layer_auto, "model_substrate", ch.halfspace ? "half-space" : "layer"),
        ES_STAGE_D_IF(layer_auto, "model_substrate_estimate", ch.substrate_estimate)};
    es_stage_print_values(ES_STAGE_VALUES(lines));
    es_stage_run_print_resolution(run);
    es_stage_run_announce(run, "coupling function");
  }
  es_gamma_workspace_free(ws);
  es_model_workspace_free(mw);
  return s;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

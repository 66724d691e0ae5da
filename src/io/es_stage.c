/* es_stage: what the stage programs share between parsing and writing:
 * the cycle and Z a stage computes with, and the premise check. */
#include "es_stage.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "es_cli.h"
#include "es_store.h"

es_status es_stage_prepare_cycle(const es_params *p, es_limitcycle *lc, es_prc *z, es_err *err) {
  const char *fn = "es_stage_prepare_cycle";
  memset(lc, 0, sizeof *lc);
  memset(z, 0, sizeof *z);
  if (p->input[0]) /* the file's μ and n win over the command line (they define the cycle) */
    return es_store_read_prc(p->input, p->rtol, lc, z, err) == ES_OK ? ES_OK
                                                                      : es_err_chain(err, fn);
  es_status s = es_limitcycle_compute(lc, p->mu, p->n, p->rtol, NULL, NULL, err);
  if (s == ES_OK) s = es_prc_adjoint(lc, p->rtol, z, err);
  if (s != ES_OK) {
    es_limitcycle_free(lc);
    return es_err_chain(err, fn);
  }
  return ES_OK;
}

es_status es_stage_self_cycle(const es_params *p, es_selfcycle *c, es_limitcycle *lc,
                              es_prc *z, es_err *err) {
  if (strcmp(p->cycle, "self")) return ES_OK;
  es_pair g;
  es_params_pair(&g, p);
  es_selfcycle_init(c, &g, es_params_stiffness(p), p->geometry);
  double mu = lc->mu, rtol = lc->rtol;
  int n = lc->n;
  es_prc_free(z);
  es_limitcycle_free(lc);
  return es_selfcycle_compute(c, mu, n, rtol, lc, z, err);
}

es_status es_stage_prepare_gamma(const es_params *p, es_selfcycle *c, es_limitcycle *lc,
                                 es_prc *z, double *T0_bare, es_err *err) {
  es_status s = es_stage_prepare_cycle(p, lc, z, err);
  if (s == ES_OK && T0_bare) *T0_bare = lc->T0;
  return s == ES_OK ? es_stage_self_cycle(p, c, lc, z, err) : s;
}

es_dns_system es_stage_dns_system(const es_params *p, const es_pair *g, const es_limitcycle *lc) {
  es_dns_system sys = {.pair = g, .mu = lc->mu, .k = es_params_stiffness(p),
                       .scale = p->coupling_scale, .geometry = p->geometry};
  return sys;
}

es_dns_config es_stage_dns_config(const es_params *p, const es_pair *g, const es_limitcycle *lc,
                                  es_dns_method method, double dphi0) {
  es_dns_config c = {.sys = es_stage_dns_system(p, g, lc), .method = method, .dt = p->dt,
                     /* the adaptive integrator's floor: below 1e-13 it only creeps */
                     .rtol = p->rtol > 1e-13 ? p->rtol : 1e-13, .tmax = p->tmax,
                     .dphi0 = dphi0,
                     .compliance = !strcmp(p->compliance, "chebyshev") ? ES_DNS_M_CHEBYSHEV
                                                                       : ES_DNS_M_EXACT};
  es_stage_dns_criterion(p, &c);
  return c;
}

es_status es_stage_statemap_config(const es_params *p, es_statemap_config *c, es_err *err) {
  memset(c, 0, sizeof *c);
  es_params_pair(&c->pair, p);
  c->coupling = es_params_gamma_config(p);
  c->use_model = p->model[0] != '\0';
  c->tolerance = p->tolerance;
  c->model = ES_MODEL_DYNAMIC;
  if (c->use_model && es_model_parse(p->model, &c->model, err) != ES_OK)
    return es_err_chain(err, "es_stage_statemap_config"); /* "model: ...": the option when printed */
  return ES_OK;
}

es_status es_stage_weak_check_report(const es_params *p, const es_pair *g,
                                     const es_limitcycle *lc, const char *prog, int refuse,
                                     es_weak_report *rep, es_err *err) {
  es_err e;
  es_err_clear(&e);
  es_status s = es_weak_check(g, es_params_stiffness(p), lc->x_max, lc->floquet, p->geometry,
                              p->coupling_scale, rep, &e);
  if (s != ES_OK && (refuse || rep->undefined)) { /* (a simulation cannot run there either) */
    *err = e;
    return s;
  }
  if (rep->verdict != ES_WEAK_OK && !p->quiet)
    fprintf(stderr, "%s: %s%s\n", es_cli_name(prog), rep->verdict == ES_WEAK_FAIL ? "warning: " : "",
            rep->message);
  return ES_OK;
}

es_status es_stage_weak_check(const es_params *p, const es_pair *g, const es_limitcycle *lc,
                              const char *prog, int refuse, es_err *err) {
  es_weak_report rep;
  return es_stage_weak_check_report(p, g, lc, prog, refuse, &rep, err);
}

const char *es_stage_weak_verdict(const es_weak_report *rep) {
  return rep->verdict == ES_WEAK_OK ? "ok" : rep->verdict == ES_WEAK_WARN ? "marginal" : "fails";
}

es_status es_stage_write_values(es_h5 *h, const es_stage_value *v, size_t n, es_err *err) {
  es_status s = ES_OK;
  for (size_t i = 0; s == ES_OK && i < n; i++) {
    if (v[i].off || v[i].kind == ES_STAGE_LIST) continue;
    switch (v[i].kind) {
      case ES_STAGE_INT: s = es_h5_attr_int(h, "/", v[i].name, (long)v[i].value, err); break;
      case ES_STAGE_TEXT: s = es_h5_attr_text(h, "/", v[i].name, v[i].text, err); break;
      default: s = es_h5_attr_double(h, "/", v[i].name, v[i].value, err); break;
    }
  }
  return s;
}

void es_stage_print_values(const es_stage_value *v, size_t n) {
  for (size_t i = 0; i < n; i++) {
    if (v[i].off) continue;
    switch (v[i].kind) {
      case ES_STAGE_DOUBLE: es_cli_print_double(v[i].name, v[i].value); break;
      case ES_STAGE_TEXT: es_cli_print_text(v[i].name, v[i].text); break;
      case ES_STAGE_LIST: es_cli_print_list(v[i].name, v[i].list, v[i].count); break;
      default: es_cli_print_int(v[i].name, (long)v[i].value); break;
    }
  }
}

int es_stage_run_begin(es_stage_run *r, const es_stage *st, int argc, char **argv) {
  memset(r, 0, sizeof *r);
  r->stage = st;
  r->dgamma_bound = r->kappa = NAN;
  int rc = es_cli_start(&r->p, st, argc, argv);
  es_err_clear(&r->err);
  r->t0 = es_cli_clock();
  return rc;
}

es_status es_stage_run_output(es_stage_run *r) {
  if (!r->p.output[0]) return ES_OK;
  return es_h5_create(&r->out, r->p.output, r->stage->prog, &r->p, &r->err);
}

/* A grid or degree the estimate finds too coarse: a warning, an error
 * under --strict. quantity: what est is ("relative error": of Γ's terms). */
static es_status too_coarse_for(es_stage_run *r, const char *what, const char *quantity,
                                double est) {
  const es_params *p = &r->p;
  if (p->strict)
    return es_err_set(&r->err, ES_EINVAL, r->stage->prog,
                      "%s is too coarse for --accuracy %g: estimated %s %.2g (--strict)", what,
                      p->accuracy, quantity, est);
  if (!p->quiet)
    fprintf(stderr, "%s: warning: %s is too coarse for --accuracy %g: estimated %s %.2g\n",
            es_cli_name(r->stage->prog), what, p->accuracy, quantity, est);
  return ES_OK;
}

static es_status too_coarse(es_stage_run *r, const char *what, double est) {
  return too_coarse_for(r, what, "relative error", est);
}

/* A value of the input that a parameter file or the command line contradicts. */
static es_status conflict(es_stage_run *r, const char *key, double mine, double file) {
  int lv = es_params_given(&r->p, key);
  /* --accuracy given but not -n (as data/params/cycle.conf does): the grid
   * is the one the estimate chooses, never below the default, so a coarser
   * input was not made with these parameters */
  if (lv <= 0 && !strcmp(key, "n") && file < mine && es_params_given(&r->p, "accuracy") > 0)
    return es_err_set(&r->err, ES_EINVAL, r->stage->prog,
                      "the input '%s' has n = %.17g phase points, fewer than the grid n = %.17g "
                      "the estimate starts from (--accuracy given, -n not); recompute the input or give -n",
                      r->p.input, file, mine);
  if (lv <= 0 || mine == file) return ES_OK;
  return es_err_set(&r->err, ES_EINVAL, r->stage->prog,
                    "%s%s = %.17g (from %s) conflicts with %s = %.17g of the input '%s', whose "
                    "cycle is used; drop the option or recompute the input",
                    strcmp(key, "n") ? "--" : "-n/--", key, mine,
                    lv == 2 ? "the command line" : r->p.params_file, key, file, r->p.input);
}

/* The cycle read with -i defines mu, n and rtol: a different value given on
 * the command line or in a parameter file is refused (conflict), otherwise
 * the input's values become the ones used and recorded. */
static es_status adopt_input_cycle(es_stage_run *r) {
  es_params *p = &r->p;
  es_status s = conflict(r, "mu", p->mu, r->lc.mu);
  if (s == ES_OK) s = conflict(r, "n", p->n, r->lc.n);
  if (s == ES_OK) s = conflict(r, "rtol", p->rtol, r->lc.rtol);
  if (s != ES_OK) return s;
  p->mu = r->lc.mu;
  p->n = r->lc.n;
  p->rtol = r->lc.rtol;
  es_params_mark(p, "mu", 1);
  es_params_mark(p, "n", 1);
  es_params_mark(p, "rtol", 1);
  return ES_OK;
}

/* Progress of a search that has run for a while: a few seconds of silence
 * are fine, minutes are not. */
#define ES_STAGE_QUIET_SECONDS 2.0
static void search_progress(void *ctx, int n, double est, int next_n) {
  const es_stage_run *r = ctx;
  if (r->p.quiet || es_cli_clock() - r->t0 < ES_STAGE_QUIET_SECONDS) return;
  fprintf(stderr, "%s: resolution: n = %d phase points estimated at %.2g > --accuracy %g after "
          "%.0f s; computing n = %d (-n fixes the grid, a larger --accuracy ends sooner)\n",
          es_cli_name(r->stage->prog), n, est, r->p.accuracy, es_cli_clock() - r->t0, next_n);
}

/* The premise on the search's first grid (es_stage_run.premise): where the
 * model is undefined (the poles of the dynamic geometry would cross) no
 * finer grid helps, and a large mu makes each finer grid costly. */
static es_status search_check(void *ctx, const es_limitcycle *lc, es_err *err) {
  const es_stage_run *r = ctx;
  if (!r->premise) return ES_OK;
  es_weak_report rep;
  es_err e;
  es_err_clear(&e);
  if (es_weak_check(r->premise, es_params_stiffness(&r->p), lc->x_max, lc->floquet,
                    r->p.geometry, r->p.coupling_scale, &rep, &e) != ES_OK && rep.undefined) {
    *err = e;
    return err->status;
  }
  return ES_OK;
}

es_status es_stage_run_limitcycle(es_stage_run *r, int with_z) {
  const char *fn = "es_stage_run_limitcycle";
  es_params *p = &r->p;
  es_err *err = &r->err;
  es_status s;
  memset(&r->lc, 0, sizeof r->lc);
  if (p->input[0]) {
    s = es_store_read_cycle(&r->lc, p->input, p->rtol, err);
    if (s == ES_OK) s = adopt_input_cycle(r);
  } else if (es_params_given(p, "n") > 0) {
    s = es_limitcycle_compute(&r->lc, p->mu, p->n, p->rtol, NULL, NULL, err);
  } else {
    es_prc z;
    es_resolution_hooks h = {search_check, search_progress, r};
    s = es_resolution_choose_cycle_hooked(p->mu, p->n, p->rtol, p->accuracy, with_z, &h, &r->lc,
                                          &z, &r->grid_error, err);
    if (s == ES_OK) p->n = r->lc.n;
    if (s == ES_OK && with_z) es_prc_free(&z);
  }
  if (s != ES_OK) {
    es_limitcycle_free(&r->lc);
    return es_err_chain(err, fn);
  }
  return ES_OK;
}

es_status es_stage_run_grid_check(es_stage_run *r, const es_prc *z) {
  es_params *p = &r->p;
  es_status s = es_resolution_cycle_error(&r->lc, z, &r->grid_error, &r->err);
  if (s != ES_OK || !(r->grid_error > p->accuracy)) return s;
  char what[ES_PATH_LEN + 96];
  if (p->input[0]) snprintf(what, sizeof what, "the input '%s' (n = %d)", p->input, p->n);
  else if (es_params_given(p, "n") > 0) snprintf(what, sizeof what, "-n %d", p->n);
  else snprintf(what, sizeof what, "the largest grid n = %d", p->n);
  return too_coarse(r, what, r->grid_error);
}

es_status es_stage_run_cycle(es_stage_run *r) {
  const char *fn = "es_stage_run_cycle";
  es_params *p = &r->p;
  es_err *err = &r->err;
  es_status s;
  memset(&r->lc, 0, sizeof r->lc);
  memset(&r->z, 0, sizeof r->z);
  char what[ES_PATH_LEN + 96];
  if (p->input[0]) {
    s = es_store_read_prc(p->input, p->rtol, &r->lc, &r->z, err);
    if (s == ES_OK) s = adopt_input_cycle(r);
    snprintf(what, sizeof what, "the input '%s' (n = %d)", p->input, p->n);
  } else if (es_params_given(p, "n") > 0) {
    s = es_stage_prepare_cycle(p, &r->lc, &r->z, err);
    snprintf(what, sizeof what, "-n %d", p->n);
  } else {
    es_resolution_hooks h = {search_check, search_progress, r};
    double acc = r->grid_target > 0 ? r->grid_target : p->accuracy;
    s = es_resolution_choose_cycle_hooked(p->mu, p->n, p->rtol, acc, 1, &h, &r->lc, &r->z,
                                          &r->grid_error, err);
    if (s == ES_OK) p->n = r->lc.n;
    snprintf(what, sizeof what, "the largest grid n = %d", p->n);
  }
  if (s == ES_OK) s = es_resolution_cycle_error(&r->lc, &r->z, &r->grid_error, err);
  if (s == ES_OK && r->grid_error > p->accuracy) s = too_coarse(r, what, r->grid_error);
  if (s == ES_OK) r->T0_bare = r->lc.T0;
  if (s == ES_OK) s = es_stage_self_cycle(p, &r->self, &r->lc, &r->z, err);
  if (s != ES_OK) {
    es_prc_free(&r->z);
    es_limitcycle_free(&r->lc);
    return es_err_chain(err, fn);
  }
  return ES_OK;
}

/* Relative difference of two results: ΔΓ and the stable roots (1 when the
 * number of stable roots differs: unresolved). */
static double result_difference(const es_gamma_result *a, const es_gamma_result *b) {
  if (a->nstable != b->nstable) return 1.0;
  double d = fabs(a->dGamma - b->dGamma) / fmax(fabs(b->dGamma), DBL_MIN);
  for (int i = 0; i < a->nstable; i++)
    d = fmax(d, fabs(es_phase_wrap(a->stable[i] - b->stable[i])) / M_PI);
  return d;
}

es_status es_stage_run_cheb(es_stage_run *r, const es_pair *g, int npairs) {
  const char *fn = "es_stage_run_cheb";
  es_params *p = &r->p;
  r->cheb_error = 0;
  if (p->geometry == ES_GEOMETRY_FROZEN) return ES_OK;
  int given = es_params_given(p, "cheb") > 0;
  double k = es_params_stiffness(p);
  for (;;) {
    int hi = p->cheb * 2 > 64 ? 64 : p->cheb * 2;
    double worst = 0;
    es_status s = ES_OK;
    for (int c = 0; s == ES_OK && c < npairs && hi > p->cheb; c++) {
      es_gamma_workspace *a = NULL, *b = NULL;
      s = es_gamma_workspace_alloc(&a, &r->lc, &r->z, p->cheb, &r->err);
      if (s == ES_OK) s = es_gamma_workspace_alloc(&b, &r->lc, &r->z, hi, &r->err);
      if (s == ES_OK) s = es_gamma_compute(a, &g[c], k, p->geometry, p->coupling_scale, &r->err);
      if (s == ES_OK) s = es_gamma_compute(b, &g[c], k, p->geometry, p->coupling_scale, &r->err);
      if (s == ES_OK)
        worst = fmax(worst, result_difference(es_gamma_workspace_result(a),
                                              es_gamma_workspace_result(b)));
      es_gamma_workspace_free(a);
      es_gamma_workspace_free(b);
    }
    if (s != ES_OK) return es_err_chain(&r->err, fn);
    /* |e(p)| <= |d| + |e(2p)| <= |d| + |e(p)|/2 where doubling the degree at
     * least halves the error (spectral convergence): 2|d| bounds e(p). The
     * difference d alone was measured at 0.96 of the error (mu = 10,
     * dynamic, degree 8: tests/e2e_resolution.sh) */
    worst *= 2;
    r->cheb_error = worst;
    if (worst <= p->accuracy || hi <= p->cheb) break;
    if (given) {
      char what[64];
      snprintf(what, sizeof what, "--cheb %d", p->cheb);
      return too_coarse(r, what, worst);
    }
    if (!p->quiet && es_cli_clock() - r->t0 >= ES_STAGE_QUIET_SECONDS)
      fprintf(stderr, "%s: resolution: Chebyshev degree %d estimated at %.2g > --accuracy %g "
              "after %.0f s; computing degree %d (--cheb fixes it)\n", es_cli_name(r->stage->prog), p->cheb,
              worst, p->accuracy, es_cli_clock() - r->t0, hi);
    p->cheb = hi;
  }
  return ES_OK;
}

/* κ and the bound of ΔΓ's relative error over the pairs g[] on the grid and
 * degree chosen (one Γ per pair: microseconds frozen, a Chebyshev fit of M
 * dynamic, a small part of what es_stage_run_cheb computes) */
static es_status dgamma_bound(es_stage_run *r, const es_pair *g, int npairs) {
  const es_params *p = &r->p;
  double k = es_params_stiffness(p), kappa = 1;
  es_status s = ES_OK;
  for (int c = 0; s == ES_OK && c < npairs; c++) {
    es_gamma_workspace *ws = NULL;
    s = es_gamma_workspace_alloc(&ws, &r->lc, &r->z, p->cheb, &r->err);
    if (s == ES_OK) s = es_gamma_compute(ws, &g[c], k, p->geometry, p->coupling_scale, &r->err);
    if (s == ES_OK) {
      const es_gamma_result *res = es_gamma_workspace_result(ws);
      double kc;
      es_resolution_dgamma_bound(1.0, res->g1re, res->g1im, res->g2re, res->g2im, res->nmodes,
                                 res->dGamma, &kc);
      kappa = fmax(kappa, kc);
    }
    es_gamma_workspace_free(ws);
  }
  if (s != ES_OK) return s;
  r->kappa = kappa;
  r->dgamma_bound = kappa * r->grid_error + r->cheb_error;
  return ES_OK;
}

es_status es_stage_run_dgamma(es_stage_run *r, const es_pair *g, int npairs) {
  const char *fn = "es_stage_run_dgamma";
  es_params *p = &r->p;
  if (npairs <= 0) return ES_OK;
  es_status s = dgamma_bound(r, g, npairs);
  /* the grid the stage chose may be refined; an explicit one is the user's */
  int chosen = !p->input[0] && es_params_given(p, "n") <= 0;
  for (int round = 0; s == ES_OK && chosen && round < 2 && r->dgamma_bound > p->accuracy &&
                      isfinite(r->kappa) && r->lc.n < ES_RESOLUTION_MAX_N;
       round++) {
    double room = p->accuracy - r->cheb_error; /* what the grid may spend */
    double target = (room > 0.5 * p->accuracy ? room : 0.5 * p->accuracy) / r->kappa;
    if (!(target < r->grid_error)) break; /* (the degree, not the grid, is short) */
    r->grid_target = target;
    es_prc_free(&r->z);
    es_limitcycle_free(&r->lc);
    s = es_stage_run_cycle(r);
    if (s == ES_OK) s = es_stage_run_cheb(r, g, npairs);
    if (s == ES_OK) s = dgamma_bound(r, g, npairs);
  }
  /* (a grid already warned about for Γ's terms is not warned about twice) */
  if (s == ES_OK && r->dgamma_bound > p->accuracy && !(r->grid_error > p->accuracy)) {
    char what[ES_PATH_LEN + 96], q[64];
    if (p->input[0]) snprintf(what, sizeof what, "the input '%s' (n = %d)", p->input, p->n);
    else if (!chosen) snprintf(what, sizeof what, "-n %d", p->n);
    else snprintf(what, sizeof what, "the grid n = %d", p->n);
    snprintf(q, sizeof q, "error of dGamma (kappa %.3g)", r->kappa);
    s = too_coarse_for(r, what, q, r->dgamma_bound);
  }
  return s == ES_OK ? ES_OK : es_err_chain(&r->err, fn);
}

es_status es_stage_run_resolution(es_stage_run *r) {
  const es_params *p = &r->p;
  double e = r->grid_error + r->cheb_error;
  /* a note only where the estimate moved a value off its default */
  int grew_n = es_params_given(p, "n") <= 0 && p->n != ES_DEFAULT_N;
  int grew_c = es_params_given(p, "cheb") <= 0 && p->cheb != ES_DEFAULT_CHEB &&
               p->geometry != ES_GEOMETRY_FROZEN;
  if (!p->quiet && (grew_n || grew_c)) {
    fprintf(stderr, "%s: resolution: n = %d phase points, Chebyshev degree %d, estimated "
            "relative error %.2g", es_cli_name(r->stage->prog), p->n, p->cheb, e);
    if (!isnan(r->dgamma_bound))
      fprintf(stderr, ", of dGamma %.2g (kappa %.3g)", r->dgamma_bound, r->kappa);
    fprintf(stderr, " (--accuracy %g)\n", p->accuracy);
  }
  es_status s = ES_OK;
  if (r->out) s = es_h5_attr_int(r->out, "/", "n_used", p->n, &r->err);
  if (s == ES_OK && r->out) s = es_h5_attr_int(r->out, "/", "cheb_used", p->cheb, &r->err);
  if (s == ES_OK && r->out) s = es_h5_attr_double(r->out, "/", "resolution_error", e, &r->err);
  if (s == ES_OK && r->out && !isnan(r->dgamma_bound))
    s = es_h5_attr_double(r->out, "/", "dgamma_error_bound", r->dgamma_bound, &r->err);
  if (s == ES_OK && r->out && !isnan(r->kappa))
    s = es_h5_attr_double(r->out, "/", "kappa", r->kappa, &r->err);
  return s;
}

es_status es_stage_run_prepare(es_stage_run *r, const es_pair *probe, int nprobe) {
  if (nprobe > 0) r->premise = probe; /* checked on the search's first grid */
  es_status s = es_stage_run_cycle(r);
  if (s == ES_OK) s = es_stage_run_cheb(r, probe, nprobe);
  if (s == ES_OK) s = es_stage_run_dgamma(r, probe, nprobe);
  if (s == ES_OK) s = es_stage_run_output(r);
  if (s == ES_OK) s = es_stage_run_resolution(r);
  return s;
}

es_status es_stage_run_commit(es_stage_run *r) {
  if (!r->out) return ES_OK;
  es_status s = es_h5_commit(r->out, &r->err);
  r->out = NULL;
  return s;
}

void es_stage_run_announce(const es_stage_run *r, const char *what) {
  es_cli_announce(&r->p, r->stage->prog, what, es_cli_clock() - r->t0);
}

int es_stage_run_end(es_stage_run *r, es_status s) {
  es_h5_discard(r->out);
  r->out = NULL;
  es_prc_free(&r->z);
  es_limitcycle_free(&r->lc);
  return s == ES_OK ? 0 : es_cli_fail(r->stage->prog, &r->err);
}

int es_stage_main(const es_stage *st, es_status (*body)(es_stage_run *), int argc, char **argv) {
  es_stage_run run;
  int rc = es_stage_run_begin(&run, st, argc, argv);
  return rc >= 0 ? rc : es_stage_run_end(&run, body(&run));
}

void es_stage_run_print_resolution(const es_stage_run *r) {
  es_cli_print_int("n_used", r->p.n);
  es_cli_print_int("cheb_used", r->p.cheb);
  es_cli_print_double("resolution_error", r->grid_error + r->cheb_error);
  if (!isnan(r->dgamma_bound)) es_cli_print_double("dgamma_error_bound", r->dgamma_bound);
}

void es_stage_dns_criterion(const es_params *p, es_dns_config *c) {
  int projective = !strcmp(p->integration, "projective");
  es_lock_stop stop = !strcmp(p->stop, "locked") ? ES_LOCK_STOP_LOCKED
                      : !strcmp(p->stop, "state") ? ES_LOCK_STOP_STATE : ES_LOCK_STOP_TMAX;
  c->integration = projective ? ES_DNS_PROJECTIVE : ES_DNS_PLAIN;
  if (stop == ES_LOCK_STOP_TMAX && !projective) {
    c->lock = (es_lock_config){0};
    c->readout = ES_DNS_READOUT_HERMITE;
    return;
  }
  c->lock = (es_lock_config){.tol = p->lock_tol, .efolds = p->lock_window, .stop = stop};
  c->readout = ES_DNS_READOUT_NEWTON;
}

#include "es_dns.h"

#include "es_mcheb.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  const es_dns_config *c;
  double Minv_frozen[4];
  const es_mcheb *fit;  /* the interpolants of M, or NULL: the kernels */
  size_t fallbacks;     /* evaluations outside the interpolants' box */
  es_status status;
  es_err *err;
} rhs_ctx;

void es_dns_force(const es_dns_system *c, const double q[4], const double Mi[4], double dq[4]) {
  double X1 = q[0], X2 = q[2];
  double F1 = (Mi[0] * X1 + c->scale * Mi[1] * X2) / c->k;
  double F2 = (Mi[3] * X2 + c->scale * Mi[2] * X1) / c->k;
  dq[0] = q[1];
  dq[1] = c->mu * (1 - q[1] * q[1]) * q[1] - q[0] - F1;
  dq[2] = q[3];
  dq[3] = c->mu * (1 - q[3] * q[3]) * q[3] - q[2] - F2;
}

es_status es_dns_check_extensions(const es_dns_system *c, double X1, double X2, es_err *err) {
  double l = c->pair->l;
  if (l + X1 > 1e-3 * l && l + X2 > 1e-3 * l) return ES_OK;
  if (isfinite(X1) && isfinite(X2) && X1 > -2 * l && X2 > -2 * l)
    return es_err_premise(err, ES_PREMISE_BREAKDOWN, "es_dns_check_extensions",
                          "the extensions X = (%.4g, %.4g) um reached -l = %.4g um: the poles of a "
                      "cell cross and the dynamic geometry breaks down (the oscillation or the "
                      "coupling, coupling-scale = %g, is too large for cells of this length; the "
                      "frozen geometry has no such limit)", X1, X2, -l, c->scale);
  return es_err_premise(err, ES_PREMISE_BREAKDOWN, "es_dns_check_extensions",
                        "the simulation ran away (X = (%.4g, %.4g) um): the time step is too large "
                    "for the substrate's stiffness here, or the pair is unstable (coupling-scale "
                    "= %g)", X1, X2, c->scale);
}

/* M⁻¹ at the extensions of n states qs[p] (n <= 2): the frozen matrix, or
 * the dynamic M(X1, X2) of all of them in one batch of kernel evaluations. */
static int minv(rhs_ctx *x, int n, const double *const qs[], double Mi[][4]) {
  const es_dns_system *c = &x->c->sys;
  if (c->geometry == ES_GEOMETRY_FROZEN) {
    for (int p = 0; p < n; p++) memcpy(Mi[p], x->Minv_frozen, sizeof Mi[p]);
    return 0;
  }
  double X1[2], X2[2], M[2][4];
  for (int p = 0; p < n; p++) {
    X1[p] = qs[p][0];
    X2[p] = qs[p][2];
    if (es_dns_check_extensions(c, X1[p], X2[p], x->err) != ES_OK) {
      x->status = ES_EPREMISE;
      return 1;
    }
  }
  if (x->fit) { /* the interpolants inside their box, the kernels outside */
    for (int p = 0; p < n; p++)
      if (es_mcheb_matrix(x->fit, X1[p], X2[p], M[p])) {
        es_compliance_matrix(c->pair, X1[p], X2[p], M[p]);
        x->fallbacks++;
      }
  } else {
    es_compliance_matrix_batch(c->pair, n, X1, X2, M);
  }
  for (int p = 0; p < n; p++)
    if (es_compliance_inverse(M[p], Mi[p], x->err) != ES_OK) {
      /* M singular on the way: the run broke down */
      x->status = es_err_as_premise(x->err, ES_PREMISE_BREAKDOWN);
      return 1;
    }
  return 0;
}

static int rhs(double t, const double q[], double dq[], void *vctx) {
  (void)t;
  rhs_ctx *x = vctx;
  double Mi[1][4];
  const double *qs[1] = {q};
  if (minv(x, 1, qs, Mi)) return GSL_EBADFUNC;
  es_dns_force(&x->c->sys, q, Mi[0], dq);
  return GSL_SUCCESS;
}

/* One classical RK4 step q -> qn with k1 = f(q) given, and dqn = f(qn).
 * The stages' extensions X = (q[0], q[2]) move with the velocities, which
 * the previous stage already holds (f(q)[0] = q[1]): stages 2 and 3 need
 * only q and k1, stage 4 and the next step's first only k2 and k3. So M is
 * needed in two rounds of two points (twelve kernel evaluations each, in one
 * batch) rather than four rounds of one. The values and the operations on
 * them are those of the plain stage-by-stage loop. */
static int rk4_step(rhs_ctx *x, const double q[4], const double k1[4], double h, double qn[4],
                    double dqn[4]) {
  const es_dns_system *c = &x->c->sys;
  double t2[4], t3[4], t4[4], k2[4], k3[4], k4[4], Mi[2][4];
  for (int i = 0; i < 4; i++) t2[i] = q[i] + 0.5 * h * k1[i];
  t3[0] = q[0] + 0.5 * h * t2[1]; /* k2[0] = t2[1] */
  t3[2] = q[2] + 0.5 * h * t2[3];
  const double *r1[2] = {t2, t3};
  if (minv(x, 2, r1, Mi)) return 1;
  es_dns_force(c, t2, Mi[0], k2);
  t3[1] = q[1] + 0.5 * h * k2[1];
  t3[3] = q[3] + 0.5 * h * k2[3];
  es_dns_force(c, t3, Mi[1], k3);
  for (int i = 0; i < 4; i++) t4[i] = q[i] + h * k3[i];
  qn[0] = q[0] + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + t4[1]); /* k4[0] = t4[1] */
  qn[2] = q[2] + h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + t4[3]);
  const double *r2[2] = {t4, qn};
  if (minv(x, 2, r2, Mi)) return 1;
  es_dns_force(c, t4, Mi[0], k4);
  qn[1] = q[1] + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
  qn[3] = q[3] + h / 6 * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3]);
  es_dns_force(c, qn, Mi[1], dqn);
  return 0;
}

static es_status push(es_dns_result *r, double t, double dphi, es_err *err) {
  if (r->nbeats == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 1024;
    double *nt = realloc(r->t, sizeof(double) * cap);
    if (!nt) return es_err_set(err, ES_ENOMEM, "es_dns_push", "out of memory");
    r->t = nt;
    double *nd = realloc(r->dphi, sizeof(double) * cap);
    if (!nd) return es_err_set(err, ES_ENOMEM, "es_dns_push", "out of memory");
    r->dphi = nd;
    r->cap = cap;
  }
  r->t[r->nbeats] = t;
  r->dphi[r->nbeats++] = dphi;
  return ES_OK;
}

double es_dns_hermite_root(double y0, double s0, double y1, double s1, double h) {
  double a = 0, b = 1, fa = y0;
  for (int it = 0; it < 60; it++) {
    double m = 0.5 * (a + b), m2 = m * m, m3 = m2 * m;
    double v = (2 * m3 - 3 * m2 + 1) * y0 + (m3 - 2 * m2 + m) * h * s0 +
               (-2 * m3 + 3 * m2) * y1 + (m3 - m2) * h * s1;
    if ((v > 0) == (fa > 0)) {
      a = m;
      fa = v;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

/* Beat bookkeeping: maxima of x_i are downward zero crossings of y_i. */
typedef struct {
  double last1;      /* last maximum of cell 1 (NAN before the first) */
  double pending2;   /* first maximum of cell 2 after last1 (NAN if none) */
} beats;

static es_status on_crossing(beats *b, int cell, double tc, es_dns_result *r, es_err *err) {
  if (cell == 1) {
    if (!isnan(b->last1) && !isnan(b->pending2)) {
      double T = tc - b->last1;
      /* cell 2 peaks (t2 - t1)/T of a cycle after cell 1, so it lags */
      double dphi = es_phase_wrap(-2 * M_PI * (b->pending2 - b->last1) / T);
      es_status s = push(r, b->last1, dphi, err);
      if (s != ES_OK) return s;
    }
    b->last1 = tc;
    b->pending2 = NAN;
  } else if (!isnan(b->last1) && isnan(b->pending2)) {
    b->pending2 = tc;
  }
  return ES_OK;
}

/* Refines a crossing of y_i inside an adaptive step by Newton iteration on
 * single rk8pd steps from the step's start (eighth order, like the run). */
static double refine_crossing(gsl_odeiv2_step *st, const gsl_odeiv2_system *sys,
                              const double q0[4], double t0, double tau, int idx) {
  double q[4], e[4], dq[4];
  for (int it = 0; it < 8; it++) {
    memcpy(q, q0, sizeof q);
    gsl_odeiv2_step_reset(st);
    if (gsl_odeiv2_step_apply(st, t0, tau, q, e, NULL, NULL, sys) != GSL_SUCCESS) break;
    if (sys->function(t0 + tau, q, dq, sys->params) != GSL_SUCCESS) break;
    if (dq[idx] == 0) break;
    double step = q[idx] / dq[idx];
    tau -= step;
    if (fabs(step) < 1e-14 * (1 + fabs(t0))) break;
  }
  return t0 + tau;
}

/* The run itself, with the right-hand side's context x (see es_dns_run). */
static es_status integrate(const es_dns_config *c, const es_limitcycle *lc, rhs_ctx *x,
                           es_dns_result *r, es_err *err) {
  const char *fn = "es_dns_run";
  double q[4], q1[2], q2[2];
  es_status s = es_limitcycle_state(lc, 0.0, q1, err);
  if (s == ES_OK) s = es_limitcycle_state(lc, c->dphi0, q2, err);
  if (s != ES_OK) return es_err_chain(err, fn);
  q[0] = q1[0]; q[1] = q1[1]; q[2] = q2[0]; q[3] = q2[1];
  gsl_odeiv2_system sys = {rhs, NULL, 4, x};
  beats b = {NAN, NAN};
  double dq[4], t = 0;
  if (rhs(0, q, dq, x) != GSL_SUCCESS) return es_err_chain(err, fn);

  if (c->method == ES_DNS_RK4) {
    double h = c->dt, k1[4], qn[4], dqn[4];
    size_t nsteps = (size_t)ceil(c->tmax / h - 1e-9);
    memcpy(k1, dq, sizeof k1);
    for (size_t step = 0; step < nsteps && s == ES_OK; step++) {
      if (rk4_step(x, q, k1, h, qn, dqn)) break;
      /* the two cells' crossings inside one step are handled in time order */
      double tc[2] = {NAN, NAN};
      for (int cell = 0; cell < 2; cell++) {
        int iy = 2 * cell + 1;
        if (q[iy] > 0 && qn[iy] <= 0) tc[cell] = t + es_dns_hermite_root(q[iy], k1[iy], qn[iy], dqn[iy], h) * h;
      }
      int first = (!isnan(tc[1]) && (isnan(tc[0]) || tc[1] < tc[0])) ? 1 : 0;
      for (int o = 0; o < 2 && s == ES_OK; o++) {
        int cell = o == 0 ? first : 1 - first;
        if (!isnan(tc[cell])) s = on_crossing(&b, cell + 1, tc[cell], r, err);
      }
      memcpy(q, qn, sizeof q);
      memcpy(k1, dqn, sizeof k1);
      t = (double)(step + 1) * h; /* no drift from repeated addition */
      r->steps++;
      for (int i = 0; i < 4; i++)
        if (!isfinite(q[i])) {
          s = es_err_premise(err, ES_PREMISE_BREAKDOWN, fn,
                             "state is not finite at t = %g: dt = %g is too large for the "
                         "substrate's stiffness here, or the pair is unstable (coupling-scale = "
                         "%g)", t, c->dt, c->sys.scale);
          break;
        }
    }
  } else {
    gsl_odeiv2_step *st = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 4);
    gsl_odeiv2_step *st2 = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 4);
    gsl_odeiv2_control *ctl = gsl_odeiv2_control_y_new(c->rtol * 1e-2, c->rtol);
    gsl_odeiv2_evolve *ev = gsl_odeiv2_evolve_alloc(4);
    if (!st || !st2 || !ctl || !ev) s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
    double h = 0.01;
    while (s == ES_OK && t < c->tmax) {
      double q0[4], t0 = t;
      memcpy(q0, q, sizeof q0);
      int gs = gsl_odeiv2_evolve_apply(ev, ctl, st, &sys, &t, c->tmax, &h, q);
      if (gs != GSL_SUCCESS) {
        s = x->status != ES_OK ? x->status : es_err_gsl(err, gs, fn, "adaptive step");
        break;
      }
      r->steps++;
      double tc[2] = {NAN, NAN};
      for (int cell = 0; cell < 2; cell++) {
        int iy = 2 * cell + 1;
        if (q0[iy] > 0 && q[iy] <= 0)
          tc[cell] = refine_crossing(st2, &sys, q0, t0, 0.5 * (t - t0), iy);
      }
      int first = (!isnan(tc[1]) && (isnan(tc[0]) || tc[1] < tc[0])) ? 1 : 0;
      for (int o = 0; o < 2 && s == ES_OK; o++) {
        int cell = o == 0 ? first : 1 - first;
        if (!isnan(tc[cell])) s = on_crossing(&b, cell + 1, tc[cell], r, err);
      }
    }
    if (ev) gsl_odeiv2_evolve_free(ev);
    if (ctl) gsl_odeiv2_control_free(ctl);
    if (st) gsl_odeiv2_step_free(st);
    if (st2) gsl_odeiv2_step_free(st2);
  }
  if (s == ES_OK && x->status != ES_OK) s = x->status;
  if (s != ES_OK) {
    es_dns_result_free(r);
    return es_err_chain(err, fn);
  }
  if (r->nbeats < 4) {
    es_dns_result_free(r);
    return es_err_set(err, ES_EINVAL, fn,
                      "tmax: %g gives fewer than 4 beats; run longer (T0 = %g)", c->tmax,
                      lc->T0);
  }
  size_t half = r->nbeats / 2;
  r->period = (r->t[r->nbeats - 1] - r->t[half]) / (double)(r->nbeats - 1 - half);
  r->final_dphi = r->dphi[r->nbeats - 1];
  r->sync_time = es_dns_sync_time(r->t, r->dphi, r->nbeats, 0.1);
  return ES_OK;
}

es_status es_dns_run(const es_dns_config *c, const es_limitcycle *lc, es_dns_result *r,
                     es_err *err) {
  const char *fn = "es_dns_run";
  memset(r, 0, sizeof *r);
  if (!(c->tmax > 0)) return es_err_set(err, ES_EINVAL, fn, "tmax: %g must be positive", c->tmax);
  if (c->method == ES_DNS_RK4 && !(c->dt > 0 && c->dt <= lc->T0 / 4))
    return es_err_set(err, ES_EINVAL, fn, "dt: %g must lie in (0, T0/4 = %g]", c->dt,
                      lc->T0 / 4);
  rhs_ctx x = {.c = c, .status = ES_OK, .err = err};
  if (c->sys.geometry == ES_GEOMETRY_FROZEN) {
    double M[4];
    es_compliance_matrix(c->sys.pair, 0, 0, M);
    if (es_compliance_inverse(M, x.Minv_frozen, err) != ES_OK) return es_err_chain(err, fn);
  }
  es_mcheb fit = {0};
  if (c->sys.geometry != ES_GEOMETRY_FROZEN && c->compliance == ES_DNS_M_CHEBYSHEV) {
    if (es_mcheb_fit(&fit, c->sys.pair, ES_DNS_CHEB_MARGIN * lc->x_max, ES_DNS_CHEB_TOL, err) !=
        ES_OK)
      return es_err_chain(err, fn);
    x.fit = &fit;
    r->cheb_degree[0] = fit.ps;
    r->cheb_degree[1] = fit.pc;
    r->cheb_error = fit.error;
  }
  es_status s = integrate(c, lc, &x, r, err);
  r->cheb_fallbacks = x.fallbacks;
  es_mcheb_free(&fit);
  return s;
}

void es_dns_result_free(es_dns_result *r) {
  free(r->t);
  free(r->dphi);
  r->t = r->dphi = NULL;
  r->nbeats = r->cap = 0;
}

double es_dns_sync_time(const double *t, const double *dphi, size_t n, double tol) {
  if (n == 0) return INFINITY;
  double fin = dphi[n - 1];
  size_t tail = n / 10 > 0 ? n / 10 : 1;
  for (size_t i = n - tail; i < n; i++)
    if (fabs(es_phase_wrap(dphi[i] - fin)) >= tol) return INFINITY;
  size_t i = n;
  while (i > 0 && fabs(es_phase_wrap(dphi[i - 1] - fin)) < tol) i--;
  return i == 0 ? t[0] : t[i];
}

es_status es_dns_phase_model(const es_gamma_result *g, double dphi0, double tmax, double every,
                             double **tout, double **dout, size_t *nout, es_err *err) {
  const char *fn = "es_dns_phase_model";
  if (!(tmax > 0) || !(every > 0)) return es_err_set(err, ES_EINVAL, fn, "bad time range");
  size_t n = (size_t)floor(tmax / every) + 1;
  double *t = malloc(sizeof(double) * n), *d = malloc(sizeof(double) * n);
  if (!t || !d) {
    free(t);
    free(d);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for %zu samples", n);
  }
  /* Γ varies on the scale 1/ΔΓ >> 1: RK4 with a step of `every` (~T0) is
   * far below the DNS error; substeps keep it so for strong coupling. */
  int sub = 4;
  double h = every / sub, x = dphi0;
  t[0] = 0;
  d[0] = es_phase_wrap(x);
  for (size_t i = 1; i < n; i++) {
    for (int k = 0; k < sub; k++) {
      double k1 = es_gamma_eval(g, 0, x, NULL);
      double k2 = es_gamma_eval(g, 0, x + 0.5 * h * k1, NULL);
      double k3 = es_gamma_eval(g, 0, x + 0.5 * h * k2, NULL);
      double k4 = es_gamma_eval(g, 0, x + h * k3, NULL);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    t[i] = (double)i * every;
    d[i] = es_phase_wrap(x);
  }
  *tout = t;
  *dout = d;
  *nout = n;
  return ES_OK;
}

void es_dns_summarize(const es_dns_result *r, const es_gamma_result *g, const double *pt,
                      const double *pd, size_t n, double T0, double Omega_exact,
                      es_dns_summary *s) {
  double star = isnan(g->dphi_star) ? 0 : g->dphi_star;
  double Om0 = 2 * M_PI / T0; /* the bare cycle's, whichever cycle Γ is built on */
  s->T_over_T0 = r->period / T0;
  s->final_dphi = r->final_dphi;
  s->sync_time = r->sync_time;
  s->phase_model_sync_time = es_dns_sync_time(pt, pd, n, 0.1);
  s->phase_model_final_dphi = pd[n - 1];
  s->T_over_T0_phase_model = Om0 / (g->Omega + es_gamma_eval(g, 1, star, NULL));
  s->T_over_T0_self_exact = Om0 / (Omega_exact + es_gamma_eval(g, 1, star, NULL));
  s->steps = (double)r->steps;
}

/* es_limitcycle: Newton shooting for the Rayleigh limit cycle on the section
 * y = 0 (maximum of x), with exact landing on the section by Hénon's trick,
 * and the flow workspace shared with es_prc. */
#include "es_limitcycle.h"
#include "es_phase.h"

#include <float.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Components of the integrated vector z: the state, the running integral of
 * tr J = μ(1 - 3y²) (Floquet exponent and the Poincaré-map slope), and
 * optionally the transition matrix Φ, row-major. */
enum { IX = 0, IY = 1, ITR = 2, IPHI = 3, DIM_BASE = 3, DIM_VAR = 7 };

/* Above this μ the relaxation cycle is stiff enough that an implicit stepper
 * is cheaper than rk8pd at equal accuracy (measured, see choose_stepper). */
#define STIFF_MU 100.0
/* Step cap per integration call: generous (μ = 1000 needs ~1e5 steps per
 * period) but finite, so that a bad force cannot hang a stage. */
#define MAX_STEPS 20000000UL

typedef struct {
  double mu;
  es_force_fn f, df;
  void *ctx;
  int dim;
} model;

struct es_limitcycle_flow {
  model m;
  gsl_odeiv2_system sys, hsys;
  gsl_odeiv2_driver *d;  /* time as independent variable */
  gsl_odeiv2_driver *hd; /* y as independent variable (Hénon), non-stiff */
  double h;              /* last step size, a start for the next call */
  double hmax;           /* cap on the first step of a fresh start */
};

static const gsl_odeiv2_step_type *choose_stepper(double mu) {
  /* Measured at rtol 1e-12 against rtol 1e-14 runs (period, x_max):
   * rk8pd is the most accurate of rk8pd/bsimp/msbdf/rk4imp for all μ <= 100
   * (relative period error <= 2e-14) and within 2x of bsimp's cost there.
   * Beyond, its step is bounded by stability (|μ(1 - 3y²)| h < ~5), so its
   * cost grows with μ: at μ = 1000 it is ~65x that of the Bulirsch–Stoer
   * implicit stepper, which reaches a period error of 2e-12 (4e-14 with the
   * tighter tolerance of flow_new). msbdf (order <= 5) lost 3 digits at this
   * tolerance, rk4imp was slower than both. */
  return mu > STIFF_MU ? gsl_odeiv2_step_bsimp : gsl_odeiv2_step_rk8pd;
}

static double force_value(const model *m, double x) { return m->f ? m->f(x, m->ctx) : 0.0; }

static int rhs(double t, const double z[], double dz[], void *par) {
  (void)t;
  const model *m = par;
  double x = z[IX], y = z[IY];
  double a22 = m->mu * (1.0 - 3.0 * y * y);
  dz[IX] = y;
  dz[IY] = m->mu * (1.0 - y * y) * y - x - force_value(m, x);
  dz[ITR] = a22;
  if (m->dim == DIM_VAR) {
    double a21 = -1.0 - (m->df ? m->df(x, m->ctx) : 0.0);
    dz[IPHI + 0] = z[IPHI + 2];
    dz[IPHI + 1] = z[IPHI + 3];
    dz[IPHI + 2] = a21 * z[IPHI + 0] + a22 * z[IPHI + 2];
    dz[IPHI + 3] = a21 * z[IPHI + 1] + a22 * z[IPHI + 3];
  }
  for (int i = 0; i < m->dim; i++)
    if (!isfinite(dz[i])) return GSL_EBADFUNC;
  return GSL_SUCCESS;
}

/* Jacobian for the implicit steppers. It only drives their Newton iteration,
 * not the accuracy, so f'' (in the Φ rows) is left out and f' is replaced by
 * a difference quotient when no derivative was given. */
static int jac(double t, const double z[], double *dfdz, double dfdt[], void *par) {
  (void)t;
  const model *m = par;
  int n = m->dim;
  double x = z[IX], y = z[IY];
  double dfx = 0.0;
  if (m->df) {
    dfx = m->df(x, m->ctx);
  } else if (m->f) {
    double hx = 1e-6 * (1.0 + fabs(x));
    dfx = (m->f(x + hx, m->ctx) - m->f(x - hx, m->ctx)) / (2.0 * hx);
  }
  double a21 = -1.0 - dfx, a22 = m->mu * (1.0 - 3.0 * y * y), d22 = -6.0 * m->mu * y;
  memset(dfdz, 0, sizeof(double) * (size_t)(n * n));
#define J(i, j) dfdz[(i) * n + (j)]
  J(IX, IY) = 1.0;
  J(IY, IX) = a21;
  J(IY, IY) = a22;
  J(ITR, IY) = d22;
  if (n == DIM_VAR) {
    J(IPHI + 0, IPHI + 2) = 1.0;
    J(IPHI + 1, IPHI + 3) = 1.0;
    J(IPHI + 2, IPHI + 0) = a21;
    J(IPHI + 2, IPHI + 2) = a22;
    J(IPHI + 2, IY) = d22 * z[IPHI + 2];
    J(IPHI + 3, IPHI + 1) = a21;
    J(IPHI + 3, IPHI + 3) = a22;
    J(IPHI + 3, IY) = d22 * z[IPHI + 3];
  }
#undef J
  for (int i = 0; i < n; i++) dfdt[i] = 0.0;
  for (int i = 0; i < n * n; i++)
    if (!isfinite(dfdz[i])) return GSL_EBADFUNC;
  return GSL_SUCCESS;
}

/* Hénon: with y as the independent variable, dw/dy = F(z)/F_y for the other
 * components and dt/dy = 1/F_y (stored in slot IY), so an integration to
 * y = 0 lands on the section exactly. Valid while F_y != 0. */
static int rhs_henon(double yv, const double w[], double dw[], void *par) {
  const model *m = par;
  double z[DIM_VAR], dz[DIM_VAR];
  memcpy(z, w, sizeof(double) * (size_t)m->dim);
  z[IY] = yv;
  int s = rhs(0.0, z, dz, par);
  if (s != GSL_SUCCESS) return s;
  if (dz[IY] == 0.0) return GSL_EBADFUNC;
  double inv = 1.0 / dz[IY];
  for (int i = 0; i < m->dim; i++) dw[i] = dz[i] * inv;
  dw[IY] = inv;
  return GSL_SUCCESS;
}

static void flow_free(es_limitcycle_flow *w) {
  if (!w) return;
  if (w->d) gsl_odeiv2_driver_free(w->d);
  if (w->hd) gsl_odeiv2_driver_free(w->hd);
  free(w);
}

void es_limitcycle_flow_free(es_limitcycle_flow *w) { flow_free(w); }

static es_status flow_new(es_limitcycle_flow **out, double mu, es_force_fn f, es_force_fn df,
                          void *ctx, double rtol, double xscale, int dim, es_err *err) {
  const char *fn = "es_limitcycle_flow_alloc";
  *out = NULL;
  es_limitcycle_flow *w = calloc(1, sizeof *w);
  if (!w) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  w->m = (model){.mu = mu, .f = f, .df = df, .ctx = ctx, .dim = dim};
  w->sys = (gsl_odeiv2_system){rhs, jac, (size_t)dim, &w->m};
  w->hsys = (gsl_odeiv2_system){rhs_henon, NULL, (size_t)dim, &w->m};
  /* Absolute floor in units of each component's size: x scales like x_max
   * (~0.385 μ for large μ), y stays O(1). */
  double scale[DIM_VAR];
  for (int i = 0; i < dim; i++) scale[i] = 1.0;
  scale[IX] = xscale > 1.0 ? xscale : 1.0;
  /* First step guess, small enough for the fast phases of the relaxation
   * cycle (time scale 1/μ); the controller grows it where it can. */
  w->hmax = 1e-2 / (1.0 + mu);
  w->h = w->hmax;
  /* bsimp's local error estimate is optimistic on the relaxation cycle: at
   * μ = 1000 and rtol 1e-12 its period was off by 2e-12 and the adjoint
   * normalisation by 4e-6 (relative). A tolerance 100 times tighter (but not
   * below 1e-14, where it stops improving) restores rk8pd-like accuracy for
   * a factor ~3 in time. */
  const gsl_odeiv2_step_type *T = choose_stepper(mu);
  double tol = rtol;
  if (T == gsl_odeiv2_step_bsimp) tol = fmin(rtol, fmax(0.01 * rtol, 1e-14));
  w->d = gsl_odeiv2_driver_alloc_scaled_new(&w->sys, T, w->h, tol, tol, 1.0, 0.0, scale);
  w->hd = gsl_odeiv2_driver_alloc_scaled_new(&w->hsys, gsl_odeiv2_step_rk8pd, -1e-3, rtol, rtol,
                                             1.0, 0.0, scale);
  if (!w->d || !w->hd) {
    flow_free(w);
    return es_err_set(err, ES_ENOMEM, fn, "cannot allocate the GSL integrators");
  }
  gsl_odeiv2_driver_set_nmax(w->d, MAX_STEPS);
  gsl_odeiv2_driver_set_nmax(w->hd, MAX_STEPS);
  *out = w;
  return ES_OK;
}

es_status es_limitcycle_flow_alloc(es_limitcycle_flow **out, const es_limitcycle *lc,
                                   int variational, es_err *err) {
  const char *fn = "es_limitcycle_flow_alloc";
  *out = NULL;
  if (!(lc->mu > 0) || !(lc->rtol > 0))
    return es_err_set(err, ES_EINVAL, fn, "cycle not initialised (mu %g, rtol %g)", lc->mu,
                      lc->rtol);
  if (variational && lc->force && !lc->dforce)
    return es_err_set(err, ES_EINVAL, fn,
                      "the variational equation needs f'(x): give dforce to "
                      "es_limitcycle_compute_ext");
  return flow_new(out, lc->mu, lc->force, lc->dforce, lc->ctx, lc->rtol, fabs(lc->x_max),
                  variational ? DIM_VAR : DIM_BASE, err);
}

/* Fresh start of the time integrator from an externally set state: the
 * multistep/extrapolation history must go; the step guess is kept. */
static void restart(es_limitcycle_flow *w, double dir, double span) {
  double h = fmin(w->h, w->hmax * 100.0);
  if (span > 0 && h > span) h = span;
  gsl_odeiv2_driver_reset_hstart(w->d, dir < 0 ? -h : h);
}

static void remember_step(es_limitcycle_flow *w) {
  double h = fabs(w->d->h);
  if (h > 0 && isfinite(h)) w->h = h;
}

/* z (w->m.dim components) advanced by dt. */
static es_status advance_z(es_limitcycle_flow *w, double z[], double dt, es_err *err) {
  if (dt == 0.0) return ES_OK;
  restart(w, dt, fabs(dt));
  double t = 0.0;
  int s = gsl_odeiv2_driver_apply(w->d, &t, dt, z);
  remember_step(w);
  if (s != GSL_SUCCESS) return es_err_gsl(err, s, "es_limitcycle_flow_advance", "integration");
  return ES_OK;
}

/* z advanced to the next downward crossing of y = 0; *elapsed the time. */
static es_status section_z(es_limitcycle_flow *w, double z[], double tmax, double *elapsed,
                           es_err *err) {
  const char *fn = "es_limitcycle_flow_to_section";
  int dim = w->m.dim;
  double zp[DIM_VAR], dz[DIM_VAR];
  restart(w, 1.0, tmax);
  gsl_odeiv2_driver *d = w->d;
  double t = 0.0, h = d->h;
  unsigned long steps = 0;
  for (;;) {
    if (t >= tmax)
      return es_err_set(err, ES_EFAIL, fn, "no return to the section y = 0 within t = %g", tmax);
    if (++steps > MAX_STEPS)
      return es_err_set(err, ES_EFAIL, fn, "more than %lu steps before the section", MAX_STEPS);
    memcpy(zp, z, sizeof(double) * (size_t)dim);
    double tp = t;
    int s = gsl_odeiv2_evolve_apply(d->e, d->c, d->s, &w->sys, &t, tmax, &h, z);
    if (s != GSL_SUCCESS) return es_err_gsl(err, s, fn, "integration");
    if (h > 0 && isfinite(h)) w->h = h;
    if (!(zp[IY] > 0.0 && z[IY] <= 0.0)) continue;
    /* Crossing within [tp, t]. Hénon needs F_y < 0 from the start point to the
     * section; if the step began before y's maximum, bisect in time for a
     * later point that still has y > 0. */
    double span = t - tp;
    for (int it = 0; it < 200; it++) {
      rhs(0.0, zp, dz, &w->m);
      if (dz[IY] < 0.0) break;
      span *= 0.5;
      double zt[DIM_VAR], tt = tp;
      memcpy(zt, zp, sizeof(double) * (size_t)dim);
      gsl_odeiv2_driver_reset_hstart(d, span);
      s = gsl_odeiv2_driver_apply(d, &tt, tp + span, zt);
      if (s != GSL_SUCCESS) return es_err_gsl(err, s, fn, "integration near the section");
      if (zt[IY] > 0.0) {
        memcpy(zp, zt, sizeof(double) * (size_t)dim);
        tp = tt;
      }
    }
    rhs(0.0, zp, dz, &w->m);
    if (!(dz[IY] < 0.0))
      return es_err_set(err, ES_EFAIL, fn, "y' >= 0 at the section (x + f(x) <= 0 there?)");
    double yv = zp[IY];
    zp[IY] = tp;
    gsl_odeiv2_driver_reset_hstart(w->hd, -yv);
    s = gsl_odeiv2_driver_apply(w->hd, &yv, 0.0, zp);
    if (s != GSL_SUCCESS) return es_err_gsl(err, s, fn, "Hénon step onto the section");
    *elapsed = zp[IY];
    memcpy(z, zp, sizeof(double) * (size_t)dim);
    z[IY] = 0.0;
    return ES_OK;
  }
}

static void load_z(const es_limitcycle_flow *w, double z[], const double q[2],
                   const double Phi[4]) {
  z[IX] = q[0];
  z[IY] = q[1];
  z[ITR] = 0.0;
  if (w->m.dim == DIM_VAR) {
    static const double id[4] = {1, 0, 0, 1};
    memcpy(z + IPHI, Phi ? Phi : id, 4 * sizeof(double));
  }
}

static void store_z(const es_limitcycle_flow *w, const double z[], double q[2], double Phi[4]) {
  q[0] = z[IX];
  q[1] = z[IY];
  if (w->m.dim == DIM_VAR && Phi) memcpy(Phi, z + IPHI, 4 * sizeof(double));
}

es_status es_limitcycle_flow_advance(es_limitcycle_flow *w, double q[2], double Phi[4],
                                     double dt, es_err *err) {
  double z[DIM_VAR];
  load_z(w, z, q, Phi);
  es_status s = advance_z(w, z, dt, err);
  if (s != ES_OK) return s;
  store_z(w, z, q, Phi);
  return ES_OK;
}

es_status es_limitcycle_flow_to_section(es_limitcycle_flow *w, double q[2], double Phi[4],
                                        double tmax, double *elapsed, es_err *err) {
  double z[DIM_VAR];
  load_z(w, z, q, Phi);
  es_status s = section_z(w, z, tmax, elapsed, err);
  if (s != ES_OK) return s;
  store_z(w, z, q, Phi);
  return ES_OK;
}

void es_limitcycle_field(const es_limitcycle *lc, const double q[2], double F[2]) {
  F[0] = q[1];
  F[1] = lc->mu * (1.0 - q[1] * q[1]) * q[1] - q[0] - (lc->force ? lc->force(q[0], lc->ctx) : 0.0);
}

es_status es_limitcycle_alloc(es_limitcycle *lc, double mu, int n, double rtol, es_err *err) {
  const char *fn = "es_limitcycle_alloc";
  memset(lc, 0, sizeof *lc);
  if (!(mu > 0) || !isfinite(mu)) return es_err_set(err, ES_EINVAL, fn, "mu: %g must be positive", mu);
  if (n < 8) return es_err_set(err, ES_EINVAL, fn, "n: %d phase points, need at least 8", n);
  if (!(rtol > 0) || !(rtol < 1))
    return es_err_set(err, ES_EINVAL, fn, "rtol: %g must lie in (0, 1)", rtol);
  lc->mu = mu;
  lc->n = n;
  lc->rtol = rtol;
  es_status s = es_phase_grid_alloc(n, &lc->phase, &lc->x, &lc->y, fn, err);
  if (s != ES_OK) es_limitcycle_free(lc);
  return s;
}

void es_limitcycle_free(es_limitcycle *lc) {
  if (!lc) return;
  es_phase_grid_free(&lc->phase, &lc->x, &lc->y);
  memset(lc, 0, sizeof *lc);
}

/* One first return from (x0, 0): the return point x1, the time T and the
 * integral of tr J. */
static es_status first_return(es_limitcycle_flow *w, double x0, double tmax, double *x1,
                              double *T, double *trace, es_err *err) {
  double z[DIM_BASE] = {x0, 0.0, 0.0};
  es_status s = section_z(w, z, tmax, T, err);
  if (s != ES_OK) return s;
  *x1 = z[IX];
  *trace = z[ITR];
  return ES_OK;
}

es_status es_limitcycle_compute_ext(es_limitcycle *lc, double mu, int n, double rtol,
                                    es_force_fn force, es_force_fn dforce, void *ctx,
                                    es_err *err) {
  const char *fn = "es_limitcycle_compute";
  es_status s = es_limitcycle_alloc(lc, mu, n, rtol, err);
  if (s != ES_OK) return es_err_chain(err, fn);
  lc->force = force;
  lc->dforce = dforce;
  lc->ctx = ctx;
  /* Amplitude guess: 2/√3 for small μ (averaging), 2μ/(3√3) for the
   * relaxation cycle (the fold of the slow manifold x = μ(y - y³)). */
  double xg = fmax(2.0 / sqrt(3.0), 2.0 * mu / (3.0 * sqrt(3.0)));
  es_limitcycle_flow *w = NULL;
  s = flow_new(&w, mu, force, dforce, ctx, rtol, xg, DIM_BASE, err);
  if (s != ES_OK) goto fail;
  /* Generous bound on one return time: T ≈ 2π for small μ, 1.61 μ for
   * large μ. */
  double tmax = 20.0 * (2.0 * M_PI + 2.0 * mu);
  model *m = &w->m;
  double x0 = xg, x1, T, tr;
  /* One plain return first: it lands close to the cycle (contraction
   * exp(λT) per return) and makes the Newton start robust with a force. */
  s = first_return(w, x0, tmax, &x1, &T, &tr, err);
  if (s != ES_OK) goto fail;
  x0 = x1;
  double dx_prev = INFINITY;
  for (int it = 0;; it++) {
    s = first_return(w, x0, tmax, &x1, &T, &tr, err);
    if (s != ES_OK) goto fail;
    /* Slope of the Poincaré map of a planar flow on the section y = 0:
     * P'(x0) = exp(∫ tr J dt) F_y(q0)/F_y(q1). */
    double fy0 = -x0 - force_value(m, x0), fy1 = -x1 - force_value(m, x1);
    double slope = exp(tr) * fy0 / fy1;
    double g = x1 - x0;
    if (!(slope < 1.0) || !isfinite(slope)) {
      s = es_err_set(err, ES_EFAIL, fn, "Poincare map slope %g: the cycle is not attracting", slope);
      goto fail;
    }
    double dx = -g / (slope - 1.0);
    if (fabs(dx) > 0.5 * fabs(x0)) dx = copysign(0.5 * fabs(x0), dx);
    /* Stop at the rounding floor, or when the steps stop shrinking (then the
     * integrator's noise, not Newton, limits x0). */
    int done = fabs(dx) <= 4.0 * DBL_EPSILON * fabs(x0) || (it >= 2 && fabs(dx) >= 0.5 * dx_prev);
    x0 += dx;
    dx_prev = fabs(dx);
    if (done) break;
    if (it >= 60) {
      s = es_err_set(err, ES_EFAIL, fn, "Newton shooting did not converge (mu = %g)", mu);
      goto fail;
    }
  }
  s = first_return(w, x0, tmax, &x1, &T, &tr, err);
  if (s != ES_OK) goto fail;
  lc->T0 = T;
  lc->x_max = x0;
  lc->floquet = tr / T;
  /* Resample: march through the grid times t_k = k T0/n with one integration
   * (no restarts, so the nodes are one consistent trajectory). */
  {
    double z[DIM_BASE] = {x0, 0.0, 0.0}, t = 0.0;
    lc->x[0] = x0;
    lc->y[0] = 0.0;
    restart(w, 1.0, T / n);
    for (int k = 1; k <= n; k++) {
      int gs = gsl_odeiv2_driver_apply(w->d, &t, T * k / n, z);
      if (gs != GSL_SUCCESS) {
        s = es_err_gsl(err, gs, fn, "resampling the cycle");
        goto fail;
      }
      if (k < n) {
        lc->x[k] = z[IX];
        lc->y[k] = z[IY];
      }
    }
    lc->closure = hypot(z[IX] - x0, z[IY]);
  }
  flow_free(w);
  return ES_OK;
fail:
  flow_free(w);
  es_limitcycle_free(lc);
  return es_err_chain(err, fn);
}

es_status es_limitcycle_compute(es_limitcycle *lc, double mu, int n, double rtol,
                                es_force_fn force, void *ctx, es_err *err) {
  return es_limitcycle_compute_ext(lc, mu, n, rtol, force, NULL, ctx, err);
}

es_status es_limitcycle_state(const es_limitcycle *lc, double phi, double q[2], es_err *err) {
  const char *fn = "es_limitcycle_state";
  if (!lc->x || lc->n < 1 || !(lc->T0 > 0))
    return es_err_set(err, ES_EINVAL, fn, "the cycle is not computed");
  if (!isfinite(phi)) return es_err_set(err, ES_EINVAL, fn, "phase %g is not finite", phi);
  double u = fmod(phi, 2.0 * M_PI);
  if (u < 0) u += 2.0 * M_PI;
  u *= lc->n / (2.0 * M_PI);
  int k = (int)floor(u);
  if (k >= lc->n) k = lc->n - 1;
  if (k < 0) k = 0;
  q[0] = lc->x[k];
  q[1] = lc->y[k];
  double dt = (u - k) * lc->T0 / lc->n;
  if (dt == 0.0) return ES_OK;
  es_limitcycle_flow *w = NULL;
  es_status s = es_limitcycle_flow_alloc(&w, lc, 0, err);
  if (s == ES_OK) s = es_limitcycle_flow_advance(w, q, NULL, dt, err);
  flow_free(w);
  return s == ES_OK ? ES_OK : es_err_chain(err, fn);
}

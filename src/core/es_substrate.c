/* es_substrate: what every substrate type shares (see the header and
 * doc/substrate.md). */
#include "es_substrate.h"

#include <math.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>

void es_substrate_init(es_substrate *s, const es_substrate_type *t, double sigma, double nu,
                       double E) {
  memset(s, 0, sizeof *s);
  s->type = t;
  s->sigma = sigma;
  s->nu = nu;
  s->E = E;
  s->h = INFINITY;
  s->base = 0;
}

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

int es_substrate_equal(const es_substrate *a, const es_substrate *b) {
  return a->type == b->type && same(a->sigma, b->sigma) && same(a->nu, b->nu) &&
         same(a->E, b->E) && same(a->h, b->h) && a->base == b->base && a->state == b->state;
}

es_status es_substrate_check(const es_substrate *s, es_err *err) {
  if (!s->type) return es_err_set(err, ES_EINVAL, "es_substrate_check", "no substrate type");
  return s->type->check(s, err);
}

double _Complex es_substrate_response_elastic(const es_substrate *s, double omega) {
  (void)s;
  (void)omega;
  return 1.0;
}

/* ---- K from the Fourier compliances ---------------------------------------------
 * With t̂ = F e^{-q²σ²/2} (a Gaussian pole of force F) the displacement is
 * u(r) = ∫ d²q/(2π)² e^{iq·r} [g_L q̂q̂ + g_T (1 - q̂q̂)] e^{-q²σ²/2} F. The
 * angle integral of q̂q̂ e^{iq·r} gives (J0 δ - J2 R)/2 with R the
 * reflection [[cos2β, sin2β], [sin2β, -cos2β]] of r̂'s angle β, hence along
 * r̂ (R = 1) and across (R = -1)
 *   Kpar/perp = (1/2π) ∫ q e^{-q²σ²/2} [(g_L+g_T)/2 J0(qr) ∓ (g_L-g_T)/2 J2(qr)] dq. */
typedef struct {
  const es_substrate *s;
  double r;
  int sign; /* -1: along r̂, +1: across */
} hankel_ctx;

static double hankel_f(double q, void *vp) {
  const hankel_ctx *c = vp;
  if (q == 0) return 0.0; /* q g(q) is integrable: the end point carries no weight */
  double gL, gT, x = q * c->r;
  es_substrate_fourier(c->s, q, &gL, &gT);
  double e = exp(-0.5 * q * q * c->s->sigma * c->s->sigma);
  double j2 = x == 0 ? 0.0 : gsl_sf_bessel_Jn(2, x);
  return q * e * (0.5 * (gL + gT) * gsl_sf_bessel_J0(x) + c->sign * 0.5 * (gL - gT) * j2) /
         (2.0 * M_PI);
}

es_status es_substrate_hankel(const es_substrate *s, double r, double rtol, double *kpar,
                              double *kperp, double *abserr, es_err *err) {
  const char *fn = "es_substrate_hankel";
  if (!(r >= 0) || !isfinite(r)) return es_err_set(err, ES_EINVAL, fn, "r = %g um: need r >= 0", r);
  if (!(rtol >= 1e-13 && rtol <= 1e-3))
    return es_err_set(err, ES_EINVAL, fn, "rtol: %g must lie in [1e-13, 1e-3]", rtol);
  /* e^{-q²σ²/2} < 1e-20 beyond qmax; the absolute tolerance is relative to
   * the scale of K, the integral of |integrand| at r = 0 */
  double qmax = sqrt(2.0 * 20.0 * log(10.0)) / s->sigma;
  size_t limit = 2000;
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(limit);
  if (!w) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  hankel_ctx c = {s, 0.0, -1};
  gsl_function F = {hankel_f, &c};
  double scale, e0, v[2], e[2] = {0, 0};
  int st = gsl_integration_qag(&F, 0.0, qmax, 0.0, 1e-10, limit, GSL_INTEG_GAUSS61, w, &scale, &e0);
  c.r = r;
  for (int k = 0; k < 2 && st == GSL_SUCCESS; k++) {
    c.sign = k == 0 ? -1 : 1;
    st = gsl_integration_qag(&F, 0.0, qmax, rtol * fabs(scale), rtol, limit, GSL_INTEG_GAUSS61, w,
                             &v[k], &e[k]);
  }
  gsl_integration_workspace_free(w);
  if (st != GSL_SUCCESS) return es_err_gsl(err, st, fn, "Hankel transform of the Fourier compliances");
  *kpar = v[0];
  *kperp = v[1];
  if (abserr) *abserr = fmax(e[0], e[1]);
  return ES_OK;
}

es_status es_substrate_tabulate(const es_substrate *s, int n, double rmax, double rtol,
                                double *r, double *kpar, double *kperp, double *gpar,
                                double *gperp, double *quad_rel, es_err *err) {
  const char *fn = "es_substrate_tabulate";
  if (n < 2 || !(rmax > 0)) return es_err_set(err, ES_EINVAL, fn, "bad table size");
  for (int k = 0; k < n; k++) {
    double t = (double)k / (n - 1), Q[3], G[3];
    r[k] = rmax * t * t;
    es_substrate_radial(s, r[k], &kpar[k], &kperp[k]);
    if (k > 0) {
      es_substrate_point(s, r[k], 0.0, G);
      gpar[k] = G[0];
      gperp[k] = G[2];
    }
    if (!quad_rel) continue; /* the check is optional: it costs 10^4 kernel calls a point */
    if (es_substrate_reference(s, r[k], 0.0, rtol, Q, err) != ES_OK) return es_err_chain(err, fn);
    quad_rel[k] = fmax(fabs(Q[0] - kpar[k]) / kpar[k], fabs(Q[2] - kperp[k]) / kperp[k]);
  }
  return ES_OK;
}

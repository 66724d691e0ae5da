/* es_selfcycle: one cell with its own substrate response. The reaction of
 * the substrate to the cell's own dipole is the restoring force
 * f(X) = X/(M11(X) k) on the oscillator; the limit cycle with f is the
 * "self" cycle of the phase reduction. */
#include "es_selfcycle.h"

#include <math.h>
#include <string.h>

/* f(x) = x/(M11(x) k): the self-response force, with M11(X) = 2[K(0) - Kpar(l + X)]. */
static double self_force(double x, void *vctx) {
  const es_selfcycle *c = vctx;
  double M11 = c->geometry == ES_GEOMETRY_FROZEN ? c->M0 : es_compliance_self(&c->g, x);
  return x / (M11 * c->k);
}

static double self_force_derivative(double x, void *vctx) {
  const es_selfcycle *c = vctx;
  if (c->geometry == ES_GEOMETRY_FROZEN) return 1 / (c->M0 * c->k);
  double M11 = es_compliance_self(&c->g, x);
  /* d/dx of the pole separation p(l + x) is p */
  double dM11 = -2 * c->g.span *
                es_substrate_radial_slope(&c->g.medium, 2.0 * es_compliance_half_span(&c->g, x));
  return (1 - x * dM11 / M11) / (M11 * c->k);
}

double es_selfcycle_force(const es_selfcycle *c, double x, double *deriv) {
  if (deriv) *deriv = self_force_derivative(x, (void *)c);
  return self_force(x, (void *)c);
}

void es_selfcycle_init(es_selfcycle *c, const es_pair *g, double k, es_geometry geometry) {
  c->g = *g;
  c->k = k;
  c->geometry = geometry;
  c->M0 = es_compliance_self(g, 0.0);
}

es_status es_selfcycle_exact_frequency(const es_pair *g, double k, es_geometry geometry, double mu, int n,
                              double rtol, double *Omega, es_err *err) {
  es_selfcycle c;
  es_selfcycle_init(&c, g, k, geometry);
  es_limitcycle lc;
  memset(&lc, 0, sizeof lc);
  es_status s = es_limitcycle_compute(&lc, mu, n, rtol, self_force, &c, err);
  if (s == ES_OK) *Omega = 2 * M_PI / lc.T0;
  es_limitcycle_free(&lc);
  return s == ES_OK ? ES_OK : es_err_chain(err, "es_selfcycle_exact_frequency");
}

es_status es_selfcycle_compute(es_selfcycle *c, double mu, int n, double rtol, es_limitcycle *lc,
                              es_prc *z, es_err *err) {
  es_status s = es_limitcycle_compute_ext(lc, mu, n, rtol, self_force, self_force_derivative, c,
                                          err);
  if (s == ES_OK) s = es_prc_adjoint(lc, rtol, z, err);
  return s == ES_OK ? ES_OK : es_err_chain(err, "es_selfcycle_compute");
}


/* es_weak: premises of the phase reduction (see the header). */
#include "es_weak.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NGRID 9

es_status es_weak_check(const es_pair *g, double k, double x_max, es_geometry geometry,
                        double scale, es_weak_report *rep, es_err *err) {
  const char *fn = "es_weak_check";
  memset(rep, 0, sizeof *rep);
  if (!(k > 0) || !isfinite(k) || !(x_max >= 0) || !isfinite(x_max) || !(scale >= 0))
    return es_err_set(err, ES_EINVAL, fn, "bad arguments (k = %g, x_max = %g, scale = %g)", k,
                      x_max, scale);
  rep->stretch = x_max / g->l;
  int dynamic = geometry != ES_GEOMETRY_FROZEN;
  if (dynamic && !(x_max < g->l)) {
    rep->verdict = ES_WEAK_FAIL;
    rep->excess = rep->stretch;
    snprintf(rep->message, sizeof rep->message,
             "dynamic geometry: the cycle's extension x_max = %.3g um reaches the cell length "
             "l = %.3g um (%.3gx): the poles of a cell would cross (l + X <= 0); use "
             "--geometry frozen or a smaller --mu",
             x_max, g->l, rep->stretch);
    return es_err_set(err, ES_EINVAL, fn, "%s", rep->message);
  }
  int ng = dynamic ? NGRID : 1;
  double ks = 0, ki = 0;
  for (int a = 0; a < ng; a++)
    for (int b = 0; b < ng; b++) {
      double X1 = dynamic ? -x_max + 2 * x_max * a / (ng - 1) : 0;
      double X2 = dynamic ? -x_max + 2 * x_max * b / (ng - 1) : 0;
      double M[4], Mi[4];
      es_compliance_matrix(g, X1, X2, M);
      es_err e;
      if (es_compliance_inverse(M, Mi, &e) != ES_OK || !(Mi[0] > 0) || !(Mi[3] > 0)) {
        rep->verdict = ES_WEAK_FAIL;
        rep->excess = INFINITY;
        snprintf(rep->message, sizeof rep->message,
                 "compliance matrix singular or not positive definite at X = (%.3g, %.3g) um "
                 "(cells too close, or sigma = %.3g um too large for l = %.3g um?)",
                 X1, X2, g->medium.sigma, g->l);
        return es_err_set(err, ES_EINVAL, fn, "%s", rep->message);
      }
      ks = fmax(ks, fmax(Mi[0], Mi[3]) / k);
      ki = fmax(ki, scale * fmax(fabs(Mi[1]), fabs(Mi[2])) / k);
    }
  rep->kappa_self = ks;
  rep->kappa_inter = ki;
  double xs = ks / ES_WEAK_SELF_FAIL, xi = ki / ES_WEAK_INTER_FAIL;
  int self_worse = xs >= xi;
  const char *which = self_worse ? "self-response (M^-1)_11/k" : "interaction s|(M^-1)_12|/k";
  double val = self_worse ? ks : ki, lim = self_worse ? ES_WEAK_SELF_FAIL : ES_WEAK_INTER_FAIL;
  rep->excess = fmax(xs, xi);
  if (rep->excess >= 1) {
    rep->verdict = ES_WEAK_FAIL;
    snprintf(rep->message, sizeof rep->message,
             "weak-coupling premise fails: %s = %.3g is %.3gx the limit %g (sigma = %.3g um, "
             "coupling scale %g); the first-order phase model is invalid here",
             which, val, rep->excess, lim, g->medium.sigma, scale);
    return es_err_set(err, ES_EINVAL, fn, "%s", rep->message);
  }
  if (ks > ES_WEAK_SELF_WARN || ki > ES_WEAK_INTER_WARN) {
    int sw = ks / ES_WEAK_SELF_WARN >= ki / ES_WEAK_INTER_WARN;
    rep->verdict = ES_WEAK_WARN;
    snprintf(rep->message, sizeof rep->message,
             "warning: weak coupling is marginal: %s = %.3g exceeds %g (%.3gx): phase-model "
             "locking rates may err by ~%.0f%%",
             sw ? "self-response (M^-1)_11/k" : "interaction s|(M^-1)_12|/k", sw ? ks : ki,
             sw ? ES_WEAK_SELF_WARN : ES_WEAK_INTER_WARN,
             sw ? ks / ES_WEAK_SELF_WARN : ki / ES_WEAK_INTER_WARN,
             100 * (0.55 * ks + 4 * ki));
  }
  return ES_OK;
}

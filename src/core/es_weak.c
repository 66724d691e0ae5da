/* es_weak: premises of the phase reduction (see the header). */
#include "es_weak.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NGRID 9

es_status es_weak_check(const es_pair *g, double k, double x_max, double floquet,
                        es_geometry geometry, double scale, es_weak_report *rep, es_err *err) {
  const char *fn = "es_weak_check";
  memset(rep, 0, sizeof *rep);
  if (!(k > 0) || !isfinite(k) || !(x_max >= 0) || !isfinite(x_max) || !(scale >= 0) ||
      !(floquet < 0) || !isfinite(floquet))
    return es_err_set(err, ES_EINVAL, fn,
                      "bad arguments (k = %g, x_max = %g, Floquet exponent %g, scale = %g)", k,
                      x_max, floquet, scale);
  rep->stretch = x_max / g->l;
  int dynamic = geometry != ES_GEOMETRY_FROZEN;
  if (dynamic && !(x_max < g->l)) {
    rep->verdict = ES_WEAK_FAIL;
    rep->undefined = 1;
    rep->excess = rep->stretch;
    snprintf(rep->message, sizeof rep->message,
             "dynamic geometry: the cycle's extension x_max = %.3g um reaches the cell length "
             "l = %.3g um (%.3gx): the poles of a cell would cross (l + X <= 0); use "
             "the frozen geometry or a smaller mu",
             x_max, g->l, rep->stretch);
    return es_err_premise(err, ES_PREMISE_POLES_CROSS, fn, "%s", rep->message);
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
        rep->undefined = 1;
        rep->excess = INFINITY;
        snprintf(rep->message, sizeof rep->message,
                 "compliance matrix singular or not positive definite at X = (%.3g, %.3g) um "
                 "(cells too close, or sigma = %.3g um too large for l = %.3g um?)",
                 X1, X2, g->medium.sigma, g->l);
        return es_err_premise(err, ES_PREMISE_SINGULAR_M, fn, "%s", rep->message);
      }
      ks = fmax(ks, fmax(Mi[0], Mi[3]) / k);
      ki = fmax(ki, scale * fmax(fabs(Mi[1]), fabs(Mi[2])) / k);
    }
  rep->kappa_self = ks;
  rep->kappa_inter = ki;
  double rho = ki * ks / (floquet * floquet);
  rep->relax = rho;
  /* the three coefficients, their limits and names: the worst one speaks */
  const double val[3] = {ks, ki, rho};
  const double fail[3] = {ES_WEAK_SELF_FAIL, ES_WEAK_INTER_FAIL, ES_WEAK_RELAX_FAIL};
  const double warn[3] = {ES_WEAK_SELF_WARN, ES_WEAK_INTER_WARN, ES_WEAK_RELAX_WARN};
  static const char *const name[3] = {"self-response (M^-1)_11/k", "interaction s|(M^-1)_12|/k",
                                      "coupling against the cycle's relaxation "
                                      "kappa_inter kappa_self/lambda^2"};
  int wf = 0, ww = 0;
  for (int i = 1; i < 3; i++) {
    if (val[i] / fail[i] > val[wf] / fail[wf]) wf = i;
    if (val[i] / warn[i] > val[ww] / warn[ww]) ww = i;
  }
  /* λ in the message where the relaxation is what fails (small μ) */
  char lam[96] = "";
  if (wf == 2 || ww == 2)
    snprintf(lam, sizeof lam, ", Floquet exponent %.3g: a weakly attracting cycle (small mu)",
             floquet);
  rep->excess = val[wf] / fail[wf];
  if (rep->excess >= 1) {
    rep->verdict = ES_WEAK_FAIL;
    snprintf(rep->message, sizeof rep->message,
             "weak-coupling premise fails: %s = %.3g is %.3gx the limit %g (sigma = %.3g um, "
             "coupling scale %g%s); the first-order phase model is invalid here",
             name[wf], val[wf], rep->excess, fail[wf], g->medium.sigma, scale,
             wf == 2 ? lam : "");
    return es_err_premise(err, ES_PREMISE_WEAK_COUPLING, fn, "%s", rep->message);
  }
  if (val[ww] > warn[ww]) {
    rep->verdict = ES_WEAK_WARN;
    if (ww == 2)
      snprintf(rep->message, sizeof rep->message,
               "warning: weak coupling is marginal: %s = %.3g exceeds %g (%.3gx%s): "
               "phase-model locking rates may err by several per cent or more",
               name[2], rho, warn[2], rho / warn[2], lam);
    else
      snprintf(rep->message, sizeof rep->message,
               "warning: weak coupling is marginal: %s = %.3g exceeds %g (%.3gx): phase-model "
               "locking rates may err by ~%.0f%%",
               name[ww], val[ww], warn[ww], val[ww] / warn[ww], 100 * (0.55 * ks + 4 * ki));
  }
  return ES_OK;
}

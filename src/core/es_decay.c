#include "es_decay.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "es_compliance.h"
#include "es_gamma.h"
#include "es_scene.h"

void es_decay_scene_angles(int s, double *theta1, double *theta2) {
  const es_scene *sc = es_scene_get(s);
  *theta1 = sc->theta1;
  *theta2 = sc->theta2;
}

void es_decay_free(es_decay *o) {
  free(o->d);
  for (int s = 0; s < ES_DECAY_SCENES; s++) {
    free(o->dGamma[s]);
    free(o->far_field[s]);
    free(o->slope[s]);
    free(o->kernel_error[s]);
  }
  memset(o, 0, sizeof *o);
}

/* d^n (n >= 1; d³ as d·d·d). */
static double power_of(double d, int n) {
  double v = d;
  for (int i = 1; i < n; i++) v *= d;
  return v;
}

/* m_far(X1, X2) d^n with the point-dipole M12 (exactly ∝ d^-n, the
 * substrate's far_power) and the full self-compliances; M12² in the
 * determinant is of order d^-2n and drops out. */
static es_status far_coefficient(void *ctx, double X1, double X2, double *m, es_err *err) {
  const es_pair *g = ctx;
  double M11 = es_compliance_self(g, X1), M22 = es_compliance_self(g, X2);
  if (!(M11 > 0 && M22 > 0))
    return es_err_set(err, ES_EFAIL, "es_decay_far_coefficient", "self-compliance not positive");
  double dn = power_of(g->d, es_substrate_far_power(&g->medium));
  *m = -es_compliance_cross_asymptotic(g, X1, X2) * dn / (M11 * M22);
  return ES_OK;
}

static es_status far_constant(es_gamma_workspace *ws, const es_pair *pair,
                              const es_gamma_config *cp, double theta1, double theta2,
                              double *C, es_err *err) {
  if (es_substrate_far_power(&pair->medium) == 0) { /* no law to scale by */
    *C = NAN;
    return ES_OK;
  }
  es_pair g = *pair;
  es_compliance_pair_set(&g, theta1, theta2, 1e3 * pair->l);
  es_status s = es_gamma_compute_custom(ws, &g, far_coefficient, &g, cp->k, cp->geometry,
                                        cp->coupling_scale, err);
  if (s != ES_OK) return es_err_chain(err, "es_decay_far_constant");
  *C = es_gamma_workspace_result(ws)->dGamma;
  return ES_OK;
}

es_status es_decay_far_constant(const es_pair *pair, const es_gamma_config *cp,
                                const es_limitcycle *lc, const es_prc *z, double theta1,
                                double theta2, double *C, es_err *err) {
  es_gamma_workspace *ws = NULL;
  es_status s = es_gamma_workspace_alloc(&ws, lc, z, cp->cheb, err);
  if (s == ES_OK) s = far_constant(ws, pair, cp, theta1, theta2, C, err);
  es_gamma_workspace_free(ws);
  return s;
}

/* Least squares of y = c - rate x - power ln x over the points i with
 * use[i] (x = d/h): the 3x3 normal equations by Cramer's rule (the columns
 * 1, x, ln x are far from parallel over d/h in [2, 30]). */
static void exp_fit(int n, const double *x, const double *y, const int *use, double *c0,
                    double *rate, double *power, int *count) {
  double A[3][3] = {{0}}, b[3] = {0};
  int m = 0;
  for (int i = 0; i < n; i++) {
    if (!use[i]) continue;
    double f[3] = {1.0, -x[i], -log(x[i])};
    for (int r = 0; r < 3; r++) {
      for (int c = 0; c < 3; c++) A[r][c] += f[r] * f[c];
      b[r] += f[r] * y[i];
    }
    m++;
  }
  *count = m;
  *c0 = *rate = *power = NAN;
  if (m < 4) return;
  double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
               A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  if (!(fabs(det) > 0)) return;
  double d1 = A[0][0] * (b[1] * A[2][2] - A[1][2] * b[2]) - b[0] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
              A[0][2] * (A[1][0] * b[2] - b[1] * A[2][0]);
  double d2 = A[0][0] * (A[1][1] * b[2] - b[1] * A[2][1]) - A[0][1] * (A[1][0] * b[2] - b[1] * A[2][0]) +
              b[0] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  double d0 = b[0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
              A[0][1] * (b[1] * A[2][2] - A[1][2] * b[2]) +
              A[0][2] * (b[1] * A[2][1] - A[1][1] * b[2]);
  *c0 = d0 / det;
  *rate = d1 / det;
  *power = d2 / det;
}

es_status es_decay_compute(const es_pair *pair, const es_gamma_config *cp,
                           const es_limitcycle *lc, const es_prc *z, double d_min,
                           double d_max, int nd, es_decay *o, es_err *err) {
  const char *fn = "es_decay_compute";
  memset(o, 0, sizeof *o);
  if (!(d_min > 0) || !(d_max > d_min) || nd < 2)
    return es_err_set(err, ES_EINVAL, fn, "distances d_min = %g um, d_max = %g um, %d points: need 0 < d_min < d_max and at least 2 points", d_min, d_max, nd);
  es_status s = ES_OK;
  for (int sc = 0; sc < ES_DECAY_SCENES && s == ES_OK; sc++) {
    double t1, t2;
    es_decay_scene_angles(sc, &t1, &t2);
    s = es_compliance_check_separation(pair, t1, t2, d_min, err);
  }
  if (s != ES_OK) return es_err_chain(err, fn); /* the distance checked is d_min */
  o->nd = nd;
  o->far_power = es_substrate_far_power(&pair->medium);
  o->d = malloc(sizeof(double) * (size_t)nd);
  int ok = o->d != NULL;
  for (int sc = 0; sc < ES_DECAY_SCENES; sc++) {
    ok = ok && (o->dGamma[sc] = malloc(sizeof(double) * (size_t)nd));
    ok = ok && (o->far_field[sc] = malloc(sizeof(double) * (size_t)nd));
    ok = ok && (o->slope[sc] = malloc(sizeof(double) * (size_t)nd));
  }
  int layer = o->far_power == 0 && isfinite(pair->medium.h) && pair->medium.h > 0;
  for (int sc = 0; sc < ES_DECAY_SCENES && layer; sc++)
    ok = ok && (o->kernel_error[sc] = malloc(sizeof(double) * (size_t)nd));
  if (!ok) {
    es_decay_free(o);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for %d distances (%.3g MB)", nd,
                      nd * 10 * 8 / 1e6);
  }
  double lmin = log(d_min), lmax = log(d_max);
  for (int i = 0; i < nd; i++) o->d[i] = exp(lmin + (lmax - lmin) * i / (nd - 1));
  o->d[0] = d_min;
  o->d[nd - 1] = d_max;
  es_gamma_workspace *ws = NULL;
  s = es_gamma_workspace_alloc(&ws, lc, z, cp->cheb, err);
  double k = cp->k;
  es_pair g = *pair;
  for (int sc = 0; sc < ES_DECAY_SCENES && s == ES_OK; sc++) {
    double t1, t2;
    es_decay_scene_angles(sc, &t1, &t2);
    s = far_constant(ws, pair, cp, t1, t2, &o->far_constant[sc], err);
    for (int i = 0; i < nd && s == ES_OK; i++) {
      es_compliance_pair_set(&g, t1, t2, o->d[i]);
      s = es_gamma_compute(ws, &g, k, cp->geometry, cp->coupling_scale, err);
      if (s != ES_OK) break;
      o->dGamma[sc][i] = es_gamma_workspace_result(ws)->dGamma;
      o->far_field[sc][i] = o->far_power ? o->far_constant[sc] / power_of(o->d[i], o->far_power)
                                         : NAN;
      if (layer)
        o->kernel_error[sc][i] = es_compliance_cross_rounding(&g, 0.0, 0.0) /
                                 fabs(es_compliance_cross(&g, 0.0, 0.0));
    }
    if (s != ES_OK) break;
    /* local slopes: centred differences in ln d (one-sided at the ends) */
    for (int i = 0; i < nd; i++) {
      int a = i > 0 ? i - 1 : i, b = i < nd - 1 ? i + 1 : i;
      o->slope[sc][i] = (log(o->dGamma[sc][b]) - log(o->dGamma[sc][a])) /
                        (log(o->d[b]) - log(o->d[a]));
    }
    /* least-squares slope over the upper third of the range */
    int i0 = nd - (nd + 2) / 3;
    if (i0 > nd - 2) i0 = nd - 2;
    double sx = 0, sy = 0, sxx = 0, sxy = 0, cnt = 0;
    for (int i = i0; i < nd; i++) {
      double x = log(o->d[i]), y = log(o->dGamma[sc][i]);
      sx += x; sy += y; sxx += x * x; sxy += x * y; cnt++;
    }
    o->fit_slope[sc] = (cnt * sxy - sx * sy) / (cnt * sxx - sx * sx);
    if (!layer) continue;
    /* the law beyond d = 2h, over the distances the kernel resolves */
    double h = pair->medium.h, *x = malloc(sizeof(double) * 2 * (size_t)nd);
    int *use = malloc(sizeof(int) * (size_t)nd);
    if (!x || !use) {
      free(x);
      free(use);
      s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
      break;
    }
    o->exp_from = ES_DECAY_FIT_FROM * h;
    o->exp_to[sc] = NAN;
    for (int i = 0; i < nd; i++) {
      x[i] = o->d[i] / h;
      x[nd + i] = log(o->dGamma[sc][i]);
      use[i] = o->d[i] >= ES_DECAY_FIT_FROM * h && o->dGamma[sc][i] > 0 &&
               o->kernel_error[sc][i] <= ES_DECAY_FIT_ERROR;
      if (use[i]) o->exp_to[sc] = o->d[i];
    }
    exp_fit(nd, x, x + nd, use, &o->exp_const[sc], &o->exp_rate[sc], &o->exp_power[sc],
            &o->exp_points[sc]);
    free(x);
    free(use);
  }
  es_gamma_workspace_free(ws);
  if (s != ES_OK) {
    es_decay_free(o);
    return es_err_chain(err, fn);
  }
  return ES_OK;
}

/* es_compliance: compliance matrix of two Gaussian force dipoles (doc/model.md §4-§6).
 * M_ij = Σ_{s,t} s t e_i·K(r_i^s - r_j^t)·e_j with r_i^± = r_ic ± a_i e_i,
 * a_i = p (l + X_i)/2, r_2c - r_1c = D = (d, 0). */
#include "es_compliance.h"

#include <float.h>
#include <math.h>
#include <string.h>

void es_compliance_pair_set(es_pair *g, double theta1, double theta2, double d) {
  g->theta1 = theta1;
  g->theta2 = theta2;
  g->d = d;
  g->e1[0] = cos(theta1);
  g->e1[1] = sin(theta1);
  g->e2[0] = cos(theta2);
  g->e2[1] = sin(theta2);
}

void es_compliance_pair_init(es_pair *g, const es_substrate *medium, double l, double far_switch,
                             double theta1, double theta2, double d) {
  g->medium = *medium;
  g->l = l;
  g->far_switch = far_switch;
  g->span = 1.0;
  es_compliance_pair_set(g, theta1, theta2, d);
}

double es_compliance_half_span(const es_pair *g, double X) {
  /* (0.5 p)(l + X): with p = 1 bit for bit the paper's (l + X)/2 */
  return 0.5 * g->span * (g->l + X);
}

double es_compliance_stiffness(double sigma, double kprime) {
  return 2.0 * M_PI * sigma * sigma * kprime;
}

static double point_segment(const double q[2], const double a[2], const double b[2]) {
  double ux = b[0] - a[0], uy = b[1] - a[1];
  double len2 = ux * ux + uy * uy;
  double t = len2 > 0 ? ((q[0] - a[0]) * ux + (q[1] - a[1]) * uy) / len2 : 0;
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  return hypot(q[0] - a[0] - t * ux, q[1] - a[1] - t * uy);
}

static double segment_distance(const double a0[2], const double a1[2], const double b0[2],
                               const double b1[2]) {
  /* proper crossing: endpoints on opposite sides for both segments */
  double d1 = (a1[0] - a0[0]) * (b0[1] - a0[1]) - (a1[1] - a0[1]) * (b0[0] - a0[0]);
  double d2 = (a1[0] - a0[0]) * (b1[1] - a0[1]) - (a1[1] - a0[1]) * (b1[0] - a0[0]);
  double d3 = (b1[0] - b0[0]) * (a0[1] - b0[1]) - (b1[1] - b0[1]) * (a0[0] - b0[0]);
  double d4 = (b1[0] - b0[0]) * (a1[1] - b0[1]) - (b1[1] - b0[1]) * (a1[0] - b0[0]);
  if (d1 * d2 < 0 && d3 * d4 < 0) return 0.0;
  double m = point_segment(a0, b0, b1);
  double t;
  if ((t = point_segment(a1, b0, b1)) < m) m = t;
  if ((t = point_segment(b0, a0, a1)) < m) m = t;
  if ((t = point_segment(b1, a0, a1)) < m) m = t;
  return m;
}

es_status es_compliance_check_separation(const es_pair *g, double theta1, double theta2,
                                         double d, es_err *err) {
  double h = es_compliance_half_span(g, 0.0);
  double a0[2] = {-h * cos(theta1), -h * sin(theta1)}, a1[2] = {h * cos(theta1), h * sin(theta1)};
  double b0[2] = {d - h * cos(theta2), -h * sin(theta2)}, b1[2] = {d + h * cos(theta2), h * sin(theta2)};
  double gap = segment_distance(a0, a1, b0, b1);
  if (!(gap > 2 * g->medium.sigma))
    return es_err_premise(err, ES_PREMISE_OVERLAP, "es_compliance_check_separation",
                          "cells overlap at d = %g um (theta1 = %g, theta2 = %g): their closest "
                          "approach %g um is not larger than 2 sigma = %g um",
                          d, theta1, theta2, gap, 2 * g->medium.sigma);
  return ES_OK;
}

double es_compliance_self(const es_pair *g, double X) {
  double kpar, kperp;
  es_substrate_radial(&g->medium, 2.0 * es_compliance_half_span(g, X), &kpar, &kperp);
  return 2.0 * (es_substrate_origin(&g->medium) - kpar);
}

/* r1^s - r2^t = -D + s a1 e1 - t a2 e2 for the pair k of the four-term sum;
 * the terms are added in a fixed order (++, --, then the two mixed ones) so
 * that pairs of similar size meet first. */
static const int S[4] = {1, -1, 1, -1}, T[4] = {1, -1, -1, 1};

static inline void pole_pair(const es_pair *g, double a1, double a2, int k, double *x,
                             double *y) {
  *x = -g->d + S[k] * a1 * g->e1[0] - T[k] * a2 * g->e2[0];
  *y = S[k] * a1 * g->e1[1] - T[k] * a2 * g->e2[1];
}

void es_compliance_cross_points(const es_pair *g, double X1, double X2, double x[4], double y[4],
                                double w[4]) {
  double a1 = es_compliance_half_span(g, X1), a2 = es_compliance_half_span(g, X2);
  for (int k = 0; k < 4; k++) {
    pole_pair(g, a1, a2, k, &x[k], &y[k]);
    w[k] = S[k] * T[k];
  }
}

/* Σ_k s t v[k stride] in the order of the pairs. */
static inline double four_term_sum(const double *v, int stride) {
  double sum = 0.0;
  for (int k = 0; k < 4; k++) sum += S[k] * T[k] * v[k * stride];
  return sum;
}

double es_compliance_cross_direct(const es_pair *g, double X1, double X2) {
  double a1 = es_compliance_half_span(g, X1), a2 = es_compliance_half_span(g, X2), v[4];
  for (int k = 0; k < 4; k++) {
    double x, y;
    pole_pair(g, a1, a2, k, &x, &y);
    v[k] = es_substrate_project(&g->medium, x, y, g->e1, g->e2);
  }
  return four_term_sum(v, 1);
}

double es_compliance_direct_rounding(const es_pair *g, double X1, double X2) {
  /* each term a·K·b = Kperp (a·b) + (Kpar - Kperp)(a·r̂)(b·r̂) is itself a
   * sum of two parts that may cancel: their magnitudes set its rounding */
  double a1 = es_compliance_half_span(g, X1), a2 = es_compliance_half_span(g, X2), sum = 0.0;
  double ab = g->e1[0] * g->e2[0] + g->e1[1] * g->e2[1];
  for (int k = 0; k < 4; k++) {
    double x, y, kpar, kperp, r;
    pole_pair(g, a1, a2, k, &x, &y);
    r = hypot(x, y);
    es_substrate_radial(&g->medium, r, &kpar, &kperp);
    double ar = r > 0 ? (g->e1[0] * x + g->e1[1] * y) / r : 0.0;
    double br = r > 0 ? (g->e2[0] * x + g->e2[1] * y) / r : 0.0;
    sum += fabs(kperp * ab) + fabs((kpar - kperp) * ar * br);
  }
  /* and a tabulated kernel's error in each of the four terms (0: a closed form) */
  return 16 * DBL_EPSILON * sum + 4 * es_substrate_kernel_error(&g->medium);
}

double es_compliance_cross_rounding(const es_pair *g, double X1, double X2) {
  if (es_compliance_uses_far(g) && !g->medium.type->far_is_sum)
    return 64 * DBL_EPSILON * fabs(es_compliance_cross_far(g, X1, X2));
  return es_compliance_direct_rounding(g, X1, X2);
}

void es_compliance_cross_grid(const es_pair *g, int n1, const double *X1, int n2,
                              const double *X2, double *M12) {
  if (es_compliance_uses_far(g)) {
    for (int i = 0; i < n1; i++)
      for (int j = 0; j < n2; j++) M12[i * n2 + j] = es_compliance_cross_far(g, X1[i], X2[j]);
    return;
  }
  /* the four pole pairs of every (X1, X2) as arrays, one batch kernel call
   * for all four pair types (fewer partly filled lane blocks): the same sums
   * as es_compliance_cross_direct */
  enum { CHUNK = 128 };
  double x[4 * CHUNK], y[4 * CHUNK], v[4 * CHUNK];
  int nn = n1 * n2;
  for (int c0 = 0; c0 < nn; c0 += CHUNK) {
    int nc = nn - c0 < CHUNK ? nn - c0 : CHUNK;
    for (int c = 0; c < nc; c++) {
      int i = (c0 + c) / n2, j = (c0 + c) % n2;
      double a1 = es_compliance_half_span(g, X1[i]), a2 = es_compliance_half_span(g, X2[j]);
      for (int k = 0; k < 4; k++) pole_pair(g, a1, a2, k, &x[k * nc + c], &y[k * nc + c]);
    }
    es_substrate_project_n(&g->medium, 4 * nc, x, y, g->e1, g->e2, v);
    for (int c = 0; c < nc; c++) M12[c0 + c] = four_term_sum(v + c, nc);
  }
}

double es_compliance_cross_far(const es_pair *g, double X1, double X2) {
  /* Σ s t e1·K(-D + s a1 e1 - t a2 e2)·e2 = -Σ s t e1·K(-D + s a1 e1 + t a2 e2)·e2
   * (t -> -t), which the type's mixed difference integrates as ∫∫ ∂u∂v. */
  double a1 = es_compliance_half_span(g, X1), a2 = es_compliance_half_span(g, X2);
  return -es_substrate_mixed_difference(&g->medium, -g->d, 0.0, g->e1, a1, g->e2, a2);
}

double es_compliance_cross_asymptotic(const es_pair *g, double X1, double X2) {
  return es_substrate_dipole(&g->medium, g->d, g->theta1, g->theta2,
                             2.0 * es_compliance_half_span(g, X1),
                             2.0 * es_compliance_half_span(g, X2));
}

int es_compliance_uses_far(const es_pair *g) {
  /* in units of the resting pole separation p l (= l at the paper's p = 1):
   * the far path's quadrature needs d >~ 2 (a1 + a2), whatever the span */
  return fabs(g->d) >= g->far_switch * (g->span * g->l);
}

int es_compliance_same_cells(const es_pair *a, const es_pair *b) {
  return es_substrate_equal(&a->medium, &b->medium) && memcmp(&a->l, &b->l, sizeof a->l) == 0 &&
         memcmp(&a->span, &b->span, sizeof a->span) == 0;
}

double es_compliance_cross(const es_pair *g, double X1, double X2) {
  return es_compliance_uses_far(g) ? es_compliance_cross_far(g, X1, X2)
                                   : es_compliance_cross_direct(g, X1, X2);
}

void es_compliance_matrix(const es_pair *g, double X1, double X2, double M[4]) {
  double c = es_compliance_cross(g, X1, X2);
  M[0] = es_compliance_self(g, X1);
  M[1] = c;
  M[2] = c; /* reciprocity: M is symmetric */
  M[3] = es_compliance_self(g, X2);
}

/* es_compliance_matrix at up to CB points with the kernel values of all of
 * them (two self and, below the far switch, four cross terms a point) from
 * one call of the type's batch: the expressions of es_compliance_self and
 * es_compliance_cross_direct. */
#define CB 4
static void matrix_chunk(const es_pair *g, int n, const double *X1, const double *X2,
                         double (*M)[4]) {
  const es_substrate *m = &g->medium;
  int far = es_compliance_uses_far(g);
  double r[2 * CB], kpar[2 * CB], kperp[2 * CB], x[4 * CB], y[4 * CB], v[4 * CB];
  for (int p = 0; p < n; p++) {
    double a1 = es_compliance_half_span(g, X1[p]), a2 = es_compliance_half_span(g, X2[p]);
    r[2 * p] = 2.0 * a1;
    r[2 * p + 1] = 2.0 * a2;
    for (int k = 0; k < 4 && !far; k++) pole_pair(g, a1, a2, k, &x[4 * p + k], &y[4 * p + k]);
  }
  es_substrate_batch(m, 2 * n, r, kpar, kperp, far ? 0 : 4 * n, x, y, g->e1, g->e2, v);
  double K0 = es_substrate_origin(m);
  for (int p = 0; p < n; p++) {
    M[p][0] = 2.0 * (K0 - kpar[2 * p]);
    M[p][3] = 2.0 * (K0 - kpar[2 * p + 1]);
    M[p][1] = M[p][2] = far ? es_compliance_cross_far(g, X1[p], X2[p]) : four_term_sum(v + 4 * p, 1);
  }
}

void es_compliance_matrix_batch(const es_pair *g, int n, const double *X1, const double *X2,
                                double (*M)[4]) {
  for (int p = 0; p < n; p += CB) matrix_chunk(g, n - p < CB ? n - p : CB, X1 + p, X2 + p, M + p);
}

es_status es_compliance_inverse(const double M[4], double Minv[4], es_err *err) {
  const char *fn = "es_compliance_inverse";
  double det = M[0] * M[3] - M[1] * M[2];
  double scale = fabs(M[0] * M[3]) + fabs(M[1] * M[2]);
  for (int i = 0; i < 4; i++)
    if (!isfinite(M[i]))
      return es_err_premise(err, ES_PREMISE_SINGULAR_M, fn,
                            "singular compliance matrix: M = [%g %g; %g %g] is not finite",
                            M[0], M[1], M[2], M[3]);
  /* below this |det| is at the rounding level of its two products */
  if (!(fabs(det) > 64.0 * DBL_EPSILON * scale) || !isfinite(det))
    return es_err_premise(err, ES_PREMISE_SINGULAR_M, fn,
                          "singular compliance matrix: M = [%g %g; %g %g], det = %g "
                          "(cells too close?)",
                          M[0], M[1], M[2], M[3], det);
  Minv[0] = M[3] / det;
  Minv[1] = -M[1] / det;
  Minv[2] = -M[2] / det;
  Minv[3] = M[0] / det;
  return ES_OK;
}

es_status es_compliance_force_matrix(const double M[4], double k, double X1, double X2,
                                     double self[2], double inter[2], es_err *err) {
  double Mi[4];
  if (!(k > 0) || !isfinite(k))
    return es_err_set(err, ES_EINVAL, "es_compliance_force", "stiffness k = %g is not positive", k);
  if (es_compliance_inverse(M, Mi, err) != ES_OK) return es_err_chain(err, "es_compliance_force");
  self[0] = Mi[0] * X1 / k;
  inter[0] = Mi[1] * X2 / k;
  self[1] = Mi[3] * X2 / k;
  inter[1] = Mi[2] * X1 / k;
  return ES_OK;
}

es_status es_compliance_force(const es_pair *g, double k, double X1, double X2, double self[2],
                              double inter[2], es_err *err) {
  double M[4];
  es_compliance_matrix(g, X1, X2, M);
  return es_compliance_force_matrix(M, k, X1, X2, self, inter, err);
}

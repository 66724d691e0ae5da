/* es_mcheb: Chebyshev interpolants of the compliance matrix (see the header). */
#include "es_mcheb.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PMAX 64

/* Σ_i c_i T_i(x), i <= p (Clenshaw). */
static double series1(const double *c, int p, double x) {
  double b1 = 0, b2 = 0;
  for (int i = p; i >= 1; i--) {
    double b = c[i] + 2 * x * b1 - b2;
    b2 = b1;
    b1 = b;
  }
  return c[0] + x * b1 - b2;
}

/* Σ_ij c_ij T_i(x) T_j(y), i, j <= p. */
static double series2(const double *c, int p, double x, double y) {
  double t[PMAX + 1], s[PMAX + 1];
  t[0] = 1;
  if (p > 0) t[1] = y;
  for (int j = 2; j <= p; j++) t[j] = 2 * y * t[j - 1] - t[j - 2];
  for (int i = 0; i <= p; i++) {
    const double *row = c + (size_t)i * (p + 1);
    double v = 0;
    for (int j = 0; j <= p; j++) v += row[j] * t[j];
    s[i] = v;
  }
  return series1(s, p, x);
}

/* Coefficients of the degree-p interpolant at the p+1 Chebyshev points of
 * the first kind, x_k = cos(π(k + ½)/(p+1)), from the values v[k]. */
static void coefficients1(const double *v, int p, double *c) {
  int n = p + 1;
  for (int j = 0; j <= p; j++) {
    double s = 0;
    for (int k = 0; k < n; k++) s += v[k] * cos(M_PI * j * (k + 0.5) / n);
    c[j] = (j == 0 ? 1.0 : 2.0) * s / n;
  }
}

/* The self-compliance at degree p; its error on the check points
 * cos(πm/(2(p+1))), m = 0..2(p+1) (between and at the nodes, ends included),
 * relative to the largest modulus there. */
static double fit_self(const es_pair *g, double R, int p, double *c) {
  int n = p + 1;
  double v[PMAX + 1] = {0};
  for (int k = 0; k < n; k++) v[k] = es_compliance_self(g, R * cos(M_PI * (k + 0.5) / n));
  coefficients1(v, p, c);
  double big = 0, worst = 0;
  for (int m = 0; m <= 2 * n; m++) {
    double x = cos(M_PI * m / (2.0 * n)), e = es_compliance_self(g, R * x);
    big = fmax(big, fabs(e));
    worst = fmax(worst, fabs(series1(c, p, x) - e));
  }
  return big > 0 ? worst / big : worst;
}

/* M12 at degree p in each variable (buf: (p+1)² values), checked like
 * fit_self on the tensor grid of the check points. */
static double fit_cross(const es_pair *g, double R, int p, double *c, double *buf) {
  int n = p + 1;
  double xs[PMAX + 1] = {0};
  for (int k = 0; k < n; k++) xs[k] = R * cos(M_PI * (k + 0.5) / n);
  es_compliance_cross_grid(g, n, xs, n, xs, buf); /* buf[k n + l] = M12(xs[k], xs[l]) */
  /* the 2-D transform as two 1-D ones: along l for each k, then along k */
  double row[PMAX + 1], col[PMAX + 1], out[PMAX + 1];
  for (int k = 0; k < n; k++) {
    coefficients1(buf + (size_t)k * n, p, row);
    memcpy(buf + (size_t)k * n, row, sizeof(double) * (size_t)n);
  }
  for (int j = 0; j < n; j++) {
    for (int k = 0; k < n; k++) col[k] = buf[(size_t)k * n + j];
    coefficients1(col, p, out);
    for (int i = 0; i < n; i++) c[(size_t)i * n + j] = out[i];
  }
  int nc = 2 * n + 1;
  double cx[2 * PMAX + 3], ck[2 * PMAX + 3]; /* check points on [-1, 1] and in µm */
  double *ce = malloc(sizeof(double) * (size_t)nc * (size_t)nc);
  if (!ce) return INFINITY;
  for (int m = 0; m < nc; m++) {
    cx[m] = cos(M_PI * m / (2.0 * n));
    ck[m] = R * cx[m];
  }
  es_compliance_cross_grid(g, nc, ck, nc, ck, ce);
  double big = 0, worst = 0;
  for (int a = 0; a < nc; a++)
    for (int b = 0; b < nc; b++) {
      double e = ce[(size_t)a * nc + b];
      big = fmax(big, fabs(e));
      worst = fmax(worst, fabs(series2(c, p, cx[a], cx[b]) - e));
    }
  free(ce);
  return big > 0 ? worst / big : worst;
}

es_status es_mcheb_fit(es_mcheb *f, const es_pair *g, double R, double tol, es_err *err) {
  const char *fn = "es_mcheb_fit";
  memset(f, 0, sizeof *f);
  if (!(R > 0) || !isfinite(R))
    return es_err_set(err, ES_EINVAL, fn, "half-width R = %g um of the box must be positive", R);
  if (!(tol >= 1e-15 && tol < 1))
    return es_err_set(err, ES_EINVAL, fn, "tolerance %g must lie in [1e-15, 1)", tol);
  f->R = R;
  f->cs = malloc(sizeof(double) * (PMAX + 1));
  f->cc = malloc(sizeof(double) * (PMAX + 1) * (PMAX + 1));
  double *buf = malloc(sizeof(double) * (PMAX + 1) * (PMAX + 1));
  if (!f->cs || !f->cc || !buf) {
    free(buf);
    es_mcheb_free(f);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  /* the accuracy the exact M12 has: asking more of the interpolant fits noise */
  double noise = 0, big = 0;
  static const double corner[5][2] = {{-1, -1}, {-1, 1}, {1, -1}, {1, 1}, {0, 0}};
  for (int k = 0; k < 5; k++) {
    double X1 = R * corner[k][0], X2 = R * corner[k][1];
    noise = fmax(noise, es_compliance_cross_rounding(g, X1, X2));
    big = fmax(big, fabs(es_compliance_cross(g, X1, X2)));
  }
  f->floor = big > 0 ? noise / big : 0;
  double es = INFINITY, ec = INFINITY, tc = fmax(tol, f->floor);
  for (f->ps = 4; f->ps <= PMAX && !((es = fit_self(g, R, f->ps, f->cs)) <= tol); f->ps *= 2) {}
  for (f->pc = 4; f->pc <= PMAX && !((ec = fit_cross(g, R, f->pc, f->cc, buf)) <= tc); f->pc *= 2) {}
  free(buf);
  if (!(es <= tol) || !(ec <= tc)) {
    int self = !(es <= tol);
    es_mcheb_free(f);
    return es_err_set(err, ES_EFAIL, fn,
                      "the Chebyshev interpolant of %s reaches only %.2g (tolerance %g) at "
                      "degree %d on |X| <= %g um",
                      self ? "M11" : "M12", self ? es : ec, self ? tol : tc, PMAX, R);
  }
  f->error = fmax(es, ec);
  return ES_OK;
}

int es_mcheb_matrix(const es_mcheb *f, double X1, double X2, double M[4]) {
  if (!(fabs(X1) <= f->R) || !(fabs(X2) <= f->R)) return 1;
  double x1 = X1 / f->R, x2 = X2 / f->R;
  M[0] = series1(f->cs, f->ps, x1);
  M[3] = series1(f->cs, f->ps, x2);
  M[1] = M[2] = series2(f->cc, f->pc, x1, x2);
  return 0;
}

void es_mcheb_free(es_mcheb *f) {
  free(f->cs);
  free(f->cc);
  memset(f, 0, sizeof *f);
}

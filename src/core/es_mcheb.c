/* es_mcheb: piecewise Chebyshev interpolants of the compliance matrix (see
 * the header). */
#include "es_mcheb.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define KMIN 4
#define KS_MAX 4096
#define KC_MAX 64
#define NP 4 /* nodes per piece and axis: cubics */

/* Monomial coefficients m (p = Σ m_i t^i, t = (u + 1)/2 in [0, 1]) of the
 * cubic through the values v[k st] at the Chebyshev points
 * u_k = cos(π(k + ½)/4): the Chebyshev coefficients
 * c_j = (2 - δ_j0)/4 Σ_k v_k T_j(u_k), then monomials in u, then in t. */
static void monomials(const double *v, int st, double m[NP]) {
  /* T_j(u_k) = cos(π j (k + ½)/4) */
  static const double T[NP][NP] = {
      {1, 1, 1, 1},
      {0.92387953251128674, 0.38268343236508978, -0.38268343236508973, -0.92387953251128674},
      {0.70710678118654757, -0.70710678118654746, -0.70710678118654768, 0.70710678118654735},
      {0.38268343236508978, -0.92387953251128674, 0.92387953251128685, -0.38268343236508962}};
  double c[NP];
  for (int j = 0; j < NP; j++) {
    double s = 0;
    for (int k = 0; k < NP; k++) s += v[k * st] * T[j][k];
    c[j] = (j == 0 ? 1.0 : 2.0) * s / NP;
  }
  /* in u: T0 = 1, T1 = u, T2 = 2u² - 1, T3 = 4u³ - 3u */
  double p0 = c[0] - c[2], p1 = c[1] - 3 * c[3], p2 = 2 * c[2], p3 = 4 * c[3];
  /* in t = (u + 1)/2 in [0, 1]: u = 2t - 1 */
  m[0] = p0 - p1 + p2 - p3;
  m[1] = 2 * p1 - 4 * p2 + 6 * p3;
  m[2] = 4 * p2 - 12 * p3;
  m[3] = 8 * p3;
}

/* as es_mcheb_matrix_inline evaluates them */
static double cubic(const double *m, double u) { return es_mcheb_cubic(m, u, u * u); }

static double bicubic(const double *c, double u, double v) {
  return es_mcheb_bicubic(c, u, u * u, v, v * v);
}

/* The piece of [-R, R] (K pieces, scale = K/(2R)) holding X, and X's local
 * coordinate t in [0, 1] there (as ES_MCHEB_LOCATE). */
static int piece(double X, double R, double scale, int K, double *t) {
  double s = (X + R) * scale;
  int a = (int)s;
  if (a >= K) a = K - 1; /* X = R */
  *t = s - a;
  return a;
}

/* The axis coordinates [µm] of K pieces of [-R, R]: the nodes,
 * nodes[NP a + k] = c_a + w u_k, and the check points, the extrema of T4 in
 * each piece (ends, ±cos(π/4), centre), checks[4a + m] = c_a + w cos(π(4 - m)/4),
 * m = 0..3, and checks[4K] = R. */
static void axis_points(double R, int K, double *nodes, double *checks) {
  double w = R / K;
  for (int a = 0; a < K; a++) {
    double c = -R + w * (2 * a + 1);
    for (int k = 0; k < NP; k++) nodes[NP * a + k] = c + w * cos(M_PI * (k + 0.5) / NP);
    for (int m = 0; m < 4; m++) checks[4 * a + m] = c + w * cos(M_PI * (4 - m) / 4.0);
  }
  checks[4 * K] = R;
}

/* M11 and 1/M11 on Ks = K intervals; the larger of their measured relative
 * errors. ax: 8K + 1 doubles. */
static double fit_self(es_mcheb *f, const es_pair *g, int K, double *ax) {
  double R = f->R, *nodes = ax, *checks = ax + NP * K, scale = K / (2 * R);
  axis_points(R, K, nodes, checks);
  for (int a = 0; a < K; a++) {
    double v[NP], r[NP];
    for (int k = 0; k < NP; k++) {
      v[k] = es_compliance_self(g, nodes[NP * a + k]);
      r[k] = 1 / v[k];
    }
    monomials(v, 1, f->cs + NP * a);
    monomials(r, 1, f->rs + NP * a);
  }
  double big[2] = {0, 0}, worst[2] = {0, 0};
  for (int i = 0; i <= 4 * K; i++) {
    double ex = es_compliance_self(g, checks[i]), u;
    int a = piece(checks[i], R, scale, K, &u);
    big[0] = fmax(big[0], fabs(ex));
    worst[0] = fmax(worst[0], fabs(cubic(f->cs + NP * a, u) - ex));
    big[1] = fmax(big[1], fabs(1 / ex));
    worst[1] = fmax(worst[1], fabs(cubic(f->rs + NP * a, u) - 1 / ex));
  }
  return fmax(worst[0] / big[0], worst[1] / big[1]);
}

/* h = 1/(1 - M12²/(M11 M22)) from M12 and the two self-compliances. */
static double hfun(double m12, double s1, double s2) { return 1 / (1 - m12 * m12 / (s1 * s2)); }

/* The bicubic monomials of patch (a, b) from the values buf[i nn + j] at
 * the tensor nodes into c. */
static void patch(const double *buf, int nn, int a, int b, double *c) {
  double rows[NP][NP];
  for (int k = 0; k < NP; k++) /* along X2 for each X1 node k, then along X1 */
    monomials(buf + (size_t)(NP * a + k) * nn + NP * b, 1, rows[k]);
  for (int j = 0; j < NP; j++) {
    double m[NP];
    monomials(&rows[0][j], NP, m);
    for (int i = 0; i < NP; i++) c[ES_MCHEB_AT(i, j)] = m[i];
  }
}

/* M12, h and q = -M12 h on Kc = K patches a side; the largest of their
 * measured relative errors. buf: 3 (4K + 1)² doubles, ax 16K + 2. */
static double fit_cross(es_mcheb *f, const es_pair *g, int K, double *buf, double *ax) {
  double R = f->R, *nodes = ax, *checks = ax + NP * K, *self = ax + 8 * K + 1;
  int nn = NP * K, nc = 4 * K + 1;
  double scale = K / (2 * R), *hb = buf + (size_t)nc * nc, *qb = hb + (size_t)nc * nc;
  f->Kc = K;
  axis_points(R, K, nodes, checks);
  es_compliance_cross_grid(g, nn, nodes, nn, nodes, buf); /* buf[i nn + j] = M12(node i, node j) */
  for (int i = 0; i < nn; i++) self[i] = es_compliance_self(g, nodes[i]);
  for (int i = 0; i < nn; i++)
    for (int j = 0; j < nn; j++) {
      size_t o = (size_t)i * nn + j;
      hb[o] = hfun(buf[o], self[i], self[j]);
      qb[o] = -buf[o] * hb[o];
    }
  for (int a = 0; a < K; a++)
    for (int b = 0; b < K; b++) {
      patch(buf, nn, a, b, f->cc + 16 * ((size_t)a * K + b));
      patch(hb, nn, a, b, f->ch + 16 * ((size_t)a * K + b));
      patch(qb, nn, a, b, f->cq + 16 * ((size_t)a * K + b));
    }
  es_compliance_cross_grid(g, nc, checks, nc, checks, buf);
  for (int i = 0; i < nc; i++) self[i] = es_compliance_self(g, checks[i]);
  double big[3] = {0, 0, 0}, worst[3] = {0, 0, 0};
  for (int i = 0; i < nc; i++) {
    double u, v;
    int a = piece(checks[i], R, scale, K, &u);
    for (int j = 0; j < nc; j++) {
      int b = piece(checks[j], R, scale, K, &v);
      size_t o = 16 * ((size_t)a * K + b);
      double ex = buf[(size_t)i * nc + j], eh = hfun(ex, self[i], self[j]);
      big[0] = fmax(big[0], fabs(ex));
      worst[0] = fmax(worst[0], fabs(bicubic(f->cc + o, u, v) - ex));
      big[1] = fmax(big[1], fabs(eh));
      worst[1] = fmax(worst[1], fabs(bicubic(f->ch + o, u, v) - eh));
      big[2] = fmax(big[2], fabs(ex * eh));
      worst[2] = fmax(worst[2], fabs(bicubic(f->cq + o, u, v) + ex * eh));
    }
  }
  /* M12 and q against the floor, h against tol: the error in units of tol */
  double e = worst[1] / big[1];
  for (int k = 0; k < 3; k += 2)
    e = fmax(e, (big[k] > 0 ? worst[k] / big[k] : worst[k]) * f->tol / fmax(f->tol, f->floor));
  return e;
}

/* The largest error of M⁻¹ from the pieces (es_mcheb_inverse) against the
 * kernels' on the 2-D check grid, relative to each entry's largest modulus
 * there (buf, ax as fit_cross's). */
static double inverse_error(const es_mcheb *f, const es_pair *g, double *buf, double *ax) {
  int K = f->Kc, nc = 4 * K + 1;
  double *checks = ax + NP * K, *self = ax + 8 * K + 1;
  axis_points(f->R, K, ax, checks);
  es_compliance_cross_grid(g, nc, checks, nc, checks, buf);
  for (int i = 0; i < nc; i++) self[i] = es_compliance_self(g, checks[i]);
  double big[2] = {0, 0}, worst[2] = {0, 0};
  for (int i = 0; i < nc; i++)
    for (int j = 0; j < nc; j++) {
      double m = buf[(size_t)i * nc + j], det = self[i] * self[j] - m * m, Mi[4];
      double ex[2] = {self[j] / det, -m / det}; /* (M⁻¹)11, (M⁻¹)12 */
      es_mcheb_inverse_inline(f, checks[i], checks[j], Mi);
      for (int k = 0; k < 2; k++) {
        big[k] = fmax(big[k], fabs(ex[k]));
        worst[k] = fmax(worst[k], fabs(Mi[k] - ex[k]));
      }
    }
  double e12 = big[1] > 0 ? worst[1] / big[1] : worst[1];
  return fmax(worst[0] / big[0], e12 * f->tol / fmax(f->tol, f->floor));
}

/* The smallest power of two K in [KMIN, kmax] whose fit meets tol: the
 * error falls as K^-4 (cubics), so from K = KMIN the jump goes to the K
 * that law predicts, then doubles while the measurement says no. *e the
 * error at the K returned (> tol if even kmax fails). */
#define CHOOSE_K(fit_expr, kmax, e)                                           \
  do {                                                                        \
    int K_ = KMIN;                                                            \
    double e_ = (K = K_, fit_expr);                                           \
    double want_ = KMIN * pow(e_ / tol, 0.25);                                \
    while (K_ < (kmax) && K_ < want_ && !(e_ <= tol)) K_ *= 2;                \
    if (K_ != KMIN) e_ = (K = K_, fit_expr);                                  \
    while (!(e_ <= tol) && K_ < (kmax)) e_ = (K = K_ *= 2, fit_expr);         \
    e = e_;                                                                   \
  } while (0)


/* ---- the global representation: where the pieces cannot reach tol (a
 * kernel that varies on a scale much smaller than the box: narrow poles,
 * a wide pole span), one Chebyshev series of degree 2^k <= 64 on the whole
 * box for M11 (1-D) and M12 (2-D tensor), as before the pieces ---------- */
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

/* M11 at degree p; its error on the check points cos(πm/(2(p+1))),
 * m = 0..2(p+1), relative to the largest modulus there. */
static double global_self(const es_pair *g, double R, int p, double *c) {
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

/* M12 at degree p in each variable (buf: (2p+3)² values), checked like
 * global_self on the tensor grid of the check points. */
static double global_cross(const es_pair *g, double R, int p, double *c, double *buf) {
  int n = p + 1;
  double xs[PMAX + 1] = {0};
  for (int k = 0; k < n; k++) xs[k] = R * cos(M_PI * (k + 0.5) / n);
  es_compliance_cross_grid(g, n, xs, n, xs, buf); /* buf[k n + l] = M12(xs[k], xs[l]) */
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
  double cx[2 * PMAX + 3], ck[2 * PMAX + 3];
  for (int m = 0; m < nc; m++) {
    cx[m] = cos(M_PI * m / (2.0 * n));
    ck[m] = R * cx[m];
  }
  es_compliance_cross_grid(g, nc, ck, nc, ck, buf);
  double big = 0, worst = 0;
  for (int a = 0; a < nc; a++)
    for (int b = 0; b < nc; b++) {
      double e = buf[(size_t)a * nc + b];
      big = fmax(big, fabs(e));
      worst = fmax(worst, fabs(series2(c, p, cx[a], cx[b]) - e));
    }
  return big > 0 ? worst / big : worst;
}

/* The global series on f (its R, tol and floor set): 0 and f->global = 1,
 * or 1 when degree 64 does not reach the tolerances (errors into e[2]). */
static int fit_global(es_mcheb *f, const es_pair *g, double *buf, double e[2]) {
  double tc = fmax(f->tol, f->floor);
  f->gcs = malloc(sizeof(double) * (PMAX + 1));
  f->gcc = malloc(sizeof(double) * (PMAX + 1) * (PMAX + 1));
  if (!f->gcs || !f->gcc) return 1;
  e[0] = e[1] = INFINITY;
  for (f->gps = 4; f->gps <= PMAX && !((e[0] = global_self(g, f->R, f->gps, f->gcs)) <= f->tol); f->gps *= 2) {}
  for (f->gpc = 4; f->gpc <= PMAX && !((e[1] = global_cross(g, f->R, f->gpc, f->gcc, buf)) <= tc); f->gpc *= 2) {}
  if (!(e[0] <= f->tol) || !(e[1] <= tc)) return 1;
  e[1] *= f->tol / tc;
  f->global = 1;
  return 0;
}

int es_mcheb_global_matrix(const es_mcheb *f, double X1, double X2, double M[4]) {
  if (!(fabs(X1) <= f->R) || !(fabs(X2) <= f->R)) return 1;
  double x1 = X1 / f->R, x2 = X2 / f->R;
  M[0] = series1(f->gcs, f->gps, x1);
  M[3] = series1(f->gcs, f->gps, x2);
  M[1] = M[2] = series2(f->gcc, f->gpc, x1, x2);
  return 0;
}

int es_mcheb_global_inverse(const es_mcheb *f, double X1, double X2, double Mi[4]) {
  double M[4];
  if (es_mcheb_global_matrix(f, X1, X2, M)) return 1;
  double det = M[0] * M[3] - M[1] * M[2];
  Mi[0] = M[3] / det;
  Mi[1] = Mi[2] = -M[1] / det;
  Mi[3] = M[0] / det;
  return 0;
}

es_status es_mcheb_fit(es_mcheb *f, const es_pair *g, double R, double tol, es_err *err) {
  const char *fn = "es_mcheb_fit";
  memset(f, 0, sizeof *f);
  if (!(R > 0) || !isfinite(R))
    return es_err_set(err, ES_EINVAL, fn, "half-width R = %g um of the box must be positive", R);
  if (!(tol >= 1e-15 && tol < 1))
    return es_err_set(err, ES_EINVAL, fn, "tolerance %g must lie in [1e-15, 1)", tol);
  f->R = R;
  f->tol = tol;
  f->box_inside = R < (1 - 1e-3) * g->l;
  /* the accuracy the exact M12 has: asking more of the interpolant fits noise */
  double noise = 0, big = 0;
  static const double corner[5][2] = {{-1, -1}, {-1, 1}, {1, -1}, {1, 1}, {0, 0}};
  for (int k = 0; k < 5; k++) {
    double X1 = R * corner[k][0], X2 = R * corner[k][1];
    noise = fmax(noise, es_compliance_cross_rounding(g, X1, X2));
    big = fmax(big, fabs(es_compliance_cross(g, X1, X2)));
  }
  f->floor = big > 0 ? noise / big : 0;
  size_t nb = 3 * (size_t)(4 * KC_MAX + 1) * (4 * KC_MAX + 1);
  f->cs = malloc(sizeof(double) * NP * KS_MAX);
  f->rs = malloc(sizeof(double) * NP * KS_MAX);
  f->cc = aligned_alloc(16, sizeof(double) * 16 * KC_MAX * KC_MAX); /* vectors of two */
  f->ch = aligned_alloc(16, sizeof(double) * 16 * KC_MAX * KC_MAX);
  f->cq = aligned_alloc(16, sizeof(double) * 16 * KC_MAX * KC_MAX);
  double *buf = malloc(sizeof(double) * nb), *ax = malloc(sizeof(double) * (16 * KS_MAX + 2));
  if (!f->cs || !f->rs || !f->cc || !f->ch || !f->cq || !buf || !ax) {
    free(buf);
    free(ax);
    es_mcheb_free(f);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  /* 1/M11 enters M⁻¹12 = q/(M11 M22) twice: the 1-D pieces (cheap) are
   * fitted to tol/64, so that M⁻¹'s error is that of q and h */
  int K;
  double es, ec, ei = INFINITY;
  double tol_given = tol;
  tol = tol_given / 64;
  CHOOSE_K(fit_self(f, g, K, ax), KS_MAX, es);
  tol = tol_given;
  f->Ks = K;
  f->scale_s = K / (2 * R);
  {
    double tol_all = tol;
    CHOOSE_K(fit_cross(f, g, K, buf, ax), KC_MAX, ec);
    f->scale_c = f->Kc / (2 * R);
    while ((ei = inverse_error(f, g, buf, ax)) > tol_all && ec <= tol_all && f->Kc < KC_MAX) {
      ec = fit_cross(f, g, 2 * f->Kc, buf, ax);
      f->scale_c = f->Kc / (2 * R);
    }
  }
  if (!(es <= tol) || !(ec <= tol) || !(ei <= tol)) { /* the pieces cannot: the global series */
    double e[2];
    if (!fit_global(f, g, buf, e)) {
      free(buf);
      free(ax);
      f->error = fmax(e[0], e[1]);
      return ES_OK;
    }
  }
  free(buf);
  free(ax);
  if (!(es <= tol) || !(ec <= tol) || !(ei <= tol)) {
    const char *what = !(es <= tol) ? "M11 or 1/M11" : !(ec <= tol) ? "M12, h or q" : "the inverse";
    double e = !(es <= tol) ? es : !(ec <= tol) ? ec : ei;
    es_mcheb_free(f);
    return es_err_set(err, ES_EFAIL, fn,
                      "the piecewise interpolant of %s reaches only %.2g (tolerance %g) with "
                      "the finest pieces on |X| <= %g um", what, e, tol, R);
  }
  f->error = fmax(fmax(es, ec), ei);
  return ES_OK;
}

int es_mcheb_matrix(const es_mcheb *f, double X1, double X2, double M[4]) {
  return es_mcheb_matrix_inline(f, X1, X2, M);
}

int es_mcheb_inverse(const es_mcheb *f, double X1, double X2, double Mi[4]) {
  return es_mcheb_inverse_inline(f, X1, X2, Mi);
}

void es_mcheb_free(es_mcheb *f) {
  free(f->cs);
  free(f->rs);
  free(f->cc);
  free(f->ch);
  free(f->cq);
  free(f->gcs);
  free(f->gcc);
  memset(f, 0, sizeof *f);
}

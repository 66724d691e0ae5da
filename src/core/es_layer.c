/* es_layer: elastic layer on a rigid base (doc/layer.md). */
#include "es_layer.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>

#include "es_greens.h"

/* ---- the medium ------------------------------------------------------------ */

es_status es_layer_check(const es_layer_medium *m, es_err *err) {
  static const char fn[] = "es_layer_check";
  if (!m) return es_err_set(err, ES_EINVAL, fn, "no layer medium given");
  if (!(m->sigma > 0.0) || !isfinite(m->sigma))
    return es_err_set(err, ES_EINVAL, fn, "pole width sigma = %g um must be positive and finite",
                      m->sigma);
  if (!(m->nu > -1.0 && m->nu <= 0.5))
    return es_err_set(err, ES_EINVAL, fn, "Poisson ratio nu = %g must lie in (-1, 0.5]", m->nu);
  if (!(m->E > 0.0) || !isfinite(m->E))
    return es_err_set(err, ES_EINVAL, fn, "Young's modulus E = %g kPa must be positive and finite",
                      m->E);
  if (!(m->h > 0.0))
    return es_err_set(err, ES_EINVAL, fn,
                      "layer thickness h = %g um must be positive (inf: the half-space)", m->h);
  if (m->base != ES_LAYER_NO_SLIP && m->base != ES_LAYER_FREE_SLIP)
    return es_err_set(err, ES_EINVAL, fn, "layer base %d is neither no-slip nor free-slip",
                      (int)m->base);
  return ES_OK;
}

const char *es_layer_base_name(es_layer_base b) {
  switch (b) {
    case ES_LAYER_NO_SLIP: return "no-slip";
    case ES_LAYER_FREE_SLIP: return "free-slip";
  }
  return NULL;
}

es_status es_layer_base_parse(const char *s, es_layer_base *b, es_err *err) {
  if (s && strcmp(s, "no-slip") == 0) *b = ES_LAYER_NO_SLIP;
  else if (s && strcmp(s, "free-slip") == 0) *b = ES_LAYER_FREE_SLIP;
  else
    return es_err_set(err, ES_EINVAL, "es_layer_base_parse",
                      "layer base '%s' is neither no-slip nor free-slip", s ? s : "(null)");
  return ES_OK;
}

/* The half-space of the layer's material: its kernels through the table. */
static es_substrate half_medium(const es_layer_medium *m) {
  es_substrate e;
  es_substrate_init(&e, &es_greens_halfspace, m->sigma, m->nu, m->E);
  return e;
}

static double shear_modulus(const es_layer_medium *m) { return m->E / (2.0 * (1.0 + m->nu)); }

/* ---- Fourier compliances --------------------------------------------------
 * Dimensionless excess f = μ q (g − g_half) at H = qh, with p = e^{-2H}
 * (doc/layer.md §3): each a multiple of p, so no cancellation at large H. */
static void excess_f(double nu, es_layer_base base, double H, double *fL, double *fT) {
  double p = exp(-2.0 * H);
  if (base == ES_LAYER_NO_SLIP) {
    double k = 3.0 - 4.0 * nu, H2 = H * H;
    *fT = -2.0 * p / (1.0 + p);
    *fL = (1.0 - nu) * p * (-2.0 * k * p + 4.0 * H - 4.0 * H2 - 1.0 - k * k) /
          (k * (1.0 + p * p) + (4.0 * H2 + 1.0 + k * k) * p);
  } else {
    *fT = 2.0 * p / -expm1(-2.0 * H);
    *fL = (1.0 - nu) * 2.0 * p * (1.0 + p - 2.0 * H) / (-expm1(-4.0 * H) + 4.0 * H * p);
  }
}

void es_layer_fourier_excess(const es_layer_medium *m, double q, double *dgL, double *dgT) {
  if (isinf(m->h)) {
    *dgL = *dgT = 0.0;
    return;
  }
  double fL, fT, c = 1.0 / (shear_modulus(m) * q);
  excess_f(m->nu, m->base, q * m->h, &fL, &fT);
  *dgL = c * fL;
  *dgT = c * fT;
}

void es_layer_fourier(const es_layer_medium *m, double q, double *gL, double *gT) {
  double nu = m->nu, c = 1.0 / (shear_modulus(m) * q), H = q * m->h;
  if (H >= 1.0) { /* half-space plus the small excess */
    double fL = 0.0, fT = 0.0;
    if (!isinf(m->h)) excess_f(nu, m->base, H, &fL, &fT);
    *gL = c * ((1.0 - nu) + fL);
    *gT = c * (1.0 + fT);
    return;
  }
  /* thin: the closed forms (the excess would cancel the half-space) */
  if (m->base == ES_LAYER_NO_SLIP) {
    double k = 3.0 - 4.0 * nu;
    *gT = c * tanh(H);
    *gL = c * (1.0 - nu) * (k * sinh(2.0 * H) + 2.0 * H) /
          (k * cosh(2.0 * H) + 2.0 * H * H + 0.5 * (1.0 + k * k));
  } else {
    *gT = c / tanh(H);
    *gL = c * (1.0 - nu) * (1.0 + cosh(2.0 * H)) / (sinh(2.0 * H) + 2.0 * H);
  }
}

/* ---- the Hankel quadrature of the excess ----------------------------------- */

#define NGL 20
static double gl_x[NGL], gl_w[NGL];
static int gl_ok;
static pthread_once_t gl_once = PTHREAD_ONCE_INIT;

static void gl_init(void) {
  gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(NGL);
  gl_ok = t != NULL;
  for (int i = 0; gl_ok && i < NGL; i++)
    if (gsl_integration_glfixed_point(-1.0, 1.0, (size_t)i, &gl_x[i], &gl_w[i], t) != GSL_SUCCESS)
      gl_ok = 0;
  if (t) gsl_integration_glfixed_table_free(t);
}

/* J0(x) (or J0(x) − 1 when minus1) and J2(x) for x >= 0: the power series
 * below 1/2 (no cancellation in J0 − 1 nor in J2 = 2J1/x − J0), GSL above. */
static void bessel_j0_j2(double x, int minus1, double *c0, double *j2) {
  if (x < 0.5) {
    double t = 0.25 * x * x, a = -t, s0 = 0.0, b = 0.5 * t, s2 = 0.0;
    for (int k = 1; k < 10; k++) { /* t <= 1/16: 10 terms reach 1e-25 */
      s0 += a;
      s2 += b;
      a *= -t / ((double)(k + 1) * (k + 1));
      b *= -t / ((double)k * (k + 2));
    }
    *c0 = minus1 ? s0 : 1.0 + s0;
    *j2 = s2;
    return;
  }
  double J0 = gsl_sf_bessel_J0(x), J1 = gsl_sf_bessel_J1(x);
  *c0 = minus1 ? J0 - 1.0 : J0;
  *j2 = 2.0 * J1 / x - J0;
}

/* The excess transforms at r with npan equal panels on [0, Q]:
 *   S = (1/2π) ∫ q w(q) (Δg_L + Δg_T)/2 c0(qr) dq,
 *   D = (1/2π) ∫ q w(q) (Δg_L − Δg_T)/2 J2(qr) dq,
 * w = e^{-q²σ²/2} (smooth) or 1, c0 = J0, or J0 − 1 on a free-slip base
 * (the gauge); K∥ = K_half,∥ + S − D, K⊥ = K_half,⊥ + S + D. *l1 is the sum
 * of the magnitudes of the terms. Panel sums first, then the panels. */
static void transform(const es_layer_medium *m, double r, int smooth, double Q, long npan,
                      double out[2], double *l1) {
  double w = Q / (double)npan, mu = shear_modulus(m), s2 = m->sigma * m->sigma;
  int minus1 = m->base == ES_LAYER_FREE_SLIP;
  double S = 0.0, D = 0.0, L = 0.0;
  for (long p = 0; p < npan; p++) {
    double ps = 0.0, pd = 0.0;
    for (int i = 0; i < NGL; i++) {
      double q = w * ((double)p + 0.5 * (1.0 + gl_x[i]));
      double wt = 0.5 * w * gl_w[i] / (2.0 * M_PI * mu);
      if (smooth) wt *= exp(-0.5 * q * q * s2);
      double fL, fT, c0, j2;
      excess_f(m->nu, m->base, q * m->h, &fL, &fT);
      bessel_j0_j2(q * r, minus1, &c0, &j2);
      double a = wt * 0.5 * (fL + fT) * c0, b = wt * 0.5 * (fL - fT) * j2;
      ps += a;
      pd += b;
      L += fabs(a) + fabs(b);
    }
    S += ps;
    D += pd;
  }
  out[0] = S;
  out[1] = D;
  *l1 = L;
}

#define ES_LAYER_MAX_PANELS (1L << 22)

/* S, D (above) to an absolute error estimate *est <= atol + rtol (s0 + l1):
 * the panels are halved until two successive results agree; the estimate is
 * their difference (conservative: the quadrature converges geometrically)
 * plus a rounding allowance of 4 ε l1 (ES_EFAIL when the tolerance lies
 * below it). The integrand is cut where it is below e^{-45}
 * of its scale: at qσ = 9.5 (Gaussian) and at qh = 30 (the excess decays like
 * (qh)² e^{-2qh}). Panels start no wider than 2/σ, 1/h and 4/r, the scales of
 * the Gaussian, of the poles of the excess (distance ~ 0.7/h from the real
 * axis) and of the Bessel oscillation. */
static es_status excess_quad(const es_layer_medium *m, double r, int smooth, double s0,
                             double rtol, double atol, double out[2], double *est, es_err *err) {
  static const char fn[] = "es_layer_excess_quad";
  pthread_once(&gl_once, gl_init);
  if (!gl_ok) return es_err_set(err, ES_EFAIL, fn, "GSL could not build the Gauss-Legendre table");
  double Q = 30.0 / m->h, w0 = 1.0 / m->h;
  if (smooth) {
    Q = fmin(Q, 9.5 / m->sigma);
    w0 = fmin(w0, 2.0 / m->sigma);
  }
  if (r > 0.0) w0 = fmin(w0, 4.0 / r);
  double n0 = ceil(Q / w0);
  long n = n0 < 1.0 ? 1 : (long)n0;
  if (n0 > (double)ES_LAYER_MAX_PANELS) n = ES_LAYER_MAX_PANELS;
  double a[2], b[2], la, lb;
  transform(m, r, smooth, Q, n, a, &la);
  for (;;) {
    if (2 * n > ES_LAYER_MAX_PANELS)
      return es_err_set(err, ES_EFAIL, fn,
                        "the layer kernel at r = %g um (h = %g um, sigma = %g um) did not converge "
                        "with %ld quadrature panels",
                        r, m->h, m->sigma, n);
    n *= 2;
    transform(m, r, smooth, Q, n, b, &lb);
    double d = fmax(fabs(b[0] - a[0]), fabs(b[1] - a[1])), floor = 4.0 * DBL_EPSILON * lb;
    double tol = atol + rtol * (s0 + lb);
    if (d + floor <= tol) {
      out[0] = b[0];
      out[1] = b[1];
      *est = d + floor;
      return ES_OK;
    }
    if (d <= floor)
      return es_err_set(err, ES_EFAIL, fn,
                        "the layer kernel at r = %g um (h = %g um, sigma = %g um) cannot reach "
                        "%.3g um/nN: its rounding error is %.3g um/nN",
                        r, m->h, m->sigma, tol, floor);
    a[0] = b[0];
    a[1] = b[1];
  }
}

static es_status check_args(const es_layer_medium *m, double r, double rtol, const char *fn,
                            es_err *err) {
  if (es_layer_check(m, err) != ES_OK) return es_err_chain(err, fn);
  if (!(r >= 0.0) || !isfinite(r))
    return es_err_set(err, ES_EINVAL, fn, "distance r = %g um must be finite and >= 0", r);
  if (!(rtol >= 1e-14 && rtol <= 1e-2))
    return es_err_set(err, ES_EINVAL, fn, "relative tolerance %g lies outside [1e-14, 1e-2]",
                      rtol);
  return ES_OK;
}

/* K (smooth) or G at r with the excess to atol + rtol·scale. */
static es_status kernel_at(const es_layer_medium *m, double r, int smooth, double rtol,
                           double atol, double *kpar, double *kperp, double *errest, es_err *err) {
  es_substrate e = half_medium(m);
  double hp, hq, s0;
  if (smooth) {
    es_substrate_radial(&e, r, &hp, &hq);
    s0 = es_substrate_origin(&e);
  } else {
    double G[3];
    es_substrate_point(&e, r, 0.0, G);
    hp = G[0];
    hq = G[2];
    s0 = fabs(hp) + fabs(hq);
  }
  /* the half-space closed form is good to a few ulps (doc/model.md §3) */
  double est = 4.0 * DBL_EPSILON * fmax(fabs(hp), fabs(hq)), sd[2] = {0.0, 0.0}, qe = 0.0;
  if (!isinf(m->h)) {
    es_status s = excess_quad(m, r, smooth, s0, rtol, atol, sd, &qe, err);
    if (s != ES_OK) return s;
  }
  *kpar = hp + sd[0] - sd[1];
  *kperp = hq + sd[0] + sd[1];
  if (errest) *errest = est + 2.0 * qe;
  return ES_OK;
}

es_status es_layer_kernel_exact(const es_layer_medium *m, double r, double rtol, double *kpar,
                                double *kperp, double *errest, es_err *err) {
  static const char fn[] = "es_layer_kernel_exact";
  if (check_args(m, r, rtol, fn, err) != ES_OK) return es_err_status(err);
  if (kernel_at(m, r, 1, rtol / 4.0, 0.0, kpar, kperp, errest, err) != ES_OK)
    return es_err_chain(err, fn);
  return ES_OK;
}

es_status es_layer_point_exact(const es_layer_medium *m, double r, double rtol, double *gpar,
                               double *gperp, double *errest, es_err *err) {
  static const char fn[] = "es_layer_point_exact";
  if (check_args(m, r, rtol, fn, err) != ES_OK) return es_err_status(err);
  if (!(r > 0.0))
    return es_err_set(err, ES_EINVAL, fn, "the point kernel is singular at r = 0: give r > 0 um");
  if (kernel_at(m, r, 0, rtol / 4.0, 0.0, gpar, gperp, errest, err) != ES_OK)
    return es_err_chain(err, fn);
  return ES_OK;
}

es_status es_layer_offset(const es_layer_medium *m, double rtol, double *c, double *errest,
                          es_err *err) {
  static const char fn[] = "es_layer_offset";
  if (check_args(m, 0.0, rtol, fn, err) != ES_OK) return es_err_status(err);
  if (m->base != ES_LAYER_NO_SLIP)
    return es_err_set(err, ES_EINVAL, fn,
                      "the offset of K is undefined on a free-slip base (a net force has no finite "
                      "response; K is reported with K(0) = K_half(0))");
  double kp, kq, e;
  if (kernel_at(m, 0.0, 1, rtol / 4.0, 0.0, &kp, &kq, &e, err) != ES_OK)
    return es_err_chain(err, fn);
  es_substrate h = half_medium(m);
  *c = kp - es_substrate_origin(&h);
  if (errest) *errest = e;
  return ES_OK;
}

/* ---- the Chebyshev table -----------------------------------------------------
 * Dyadic panels in u = r²: panel 0 is [0, σ²], panel k >= 1 is
 * [σ² 2^(k-1), σ² 2^k]. Each is fitted on its own (bisected where degree 64
 * is not enough) against a fixed absolute tolerance tol·s, s = |K(0)|, so a
 * panel's coefficients depend on the medium and k alone: panels built on
 * demand, in any order or thread, give the same bits. A panel is published
 * with a release store once complete and never changed; readers load it
 * with acquire. */

#define ES_LAYER_DEG0 16
#define ES_LAYER_NODE_RTOL 4e-15 /* just above the 4 ε rounding allowance */
#define ES_LAYER_DEGMAX 64
#define ES_LAYER_KMAX 400 /* dyadic panels: u up to σ² 2^399 (beyond the range anyway) */
#define ES_LAYER_SUBMAX 64 /* sub-panels of one dyadic panel */
/* the range: a node's quadrature starts with Q/w0 <= ES_LAYER_RANGE_PANELS panels */
#define ES_LAYER_RANGE_PANELS 4096.0

typedef struct {
  int npan;       /* sub-panels */
  double ub[ES_LAYER_SUBMAX + 1]; /* their ends in u [µm²] */
  int deg[ES_LAYER_SUBMAX], off[ES_LAYER_SUBMAX];
  double *coef;   /* (K∥, K⊥) pairs of Chebyshev coefficients [µm/nN] */
  int ncoef;      /* doubles in coef */
  double error;   /* measured, relative to the table's scale */
  int failed;     /* could not be built: its values are NaN */
} dyadic;

struct es_layer_table {
  es_layer_medium m;
  int halfspace;  /* h = inf: es_greens directly */
  double tol;     /* requested, relative to scale */
  double scale;   /* |K(0)| [µm/nN] */
  double k0;      /* K(0) [µm/nN] */
  double inv_s2;  /* 1/σ² [1/µm²] */
  double range;   /* largest r served [µm] (es_layer_range) */
  double range2;  /* its square [µm²] */
  pthread_mutex_t lock; /* held while a panel is built */
  es_err failure; /* the first panel that could not be built (status ES_OK: none) */
  dyadic *pan[ES_LAYER_KMAX];
};

static double decay_f(double k, double y) { return k * cos(2.0 * y) - 2.0 * y * y + 0.5 * (1.0 + k * k); }

double es_layer_decay_rate(double nu) {
  double k = 3.0 - 4.0 * nu, a = 0.0, b = 0.5 * M_PI;
  if (decay_f(k, b) > 0) return b; /* no root below π/2: the SH pole decides */
  /* f(0) > 0: the first sign change on a grid, then bisection */
  for (int i = 1; i <= 1000; i++) {
    double y = 0.5 * M_PI * i / 1000.0;
    if (decay_f(k, y) <= 0) {
      b = y;
      break;
    }
    a = y;
  }
  for (int it = 0; it < 200 && b - a > 4 * DBL_EPSILON * b; it++) {
    double c = 0.5 * (a + b);
    if (decay_f(k, c) > 0) a = c;
    else b = c;
  }
  return 0.5 * (a + b);
}

double es_layer_range(const es_layer_medium *m) {
  /* a node's quadrature starts with panels no wider than 4/r on [0, Q] */
  double Q = 30.0 / m->h;
  if (9.5 / m->sigma < Q) Q = 9.5 / m->sigma;
  return 4.0 * ES_LAYER_RANGE_PANELS / Q;
}

/* Clenshaw for the two interleaved series c[2j], c[2j+1], j = 0..n, at t. */
static void clenshaw2(const double *c, int n, double t, double *p0, double *p1) {
  double b0 = 0.0, b1 = 0.0, d0 = 0.0, d1 = 0.0, t2 = 2.0 * t;
  for (int j = n; j >= 1; j--) {
    double nb0 = t2 * b0 - d0 + c[2 * j], nb1 = t2 * b1 - d1 + c[2 * j + 1];
    d0 = b0;
    d1 = b1;
    b0 = nb0;
    b1 = nb1;
  }
  *p0 = t * b0 - d0 + c[0];
  *p1 = t * b1 - d1 + c[1];
}

/* The derivative series of the interleaved pair: c' of degree n - 1. */
static void cheb_deriv2(const double *c, int n, double *d) {
  if (n == 0) {
    d[0] = d[1] = 0.0;
    return;
  }
  double a0 = 0.0, a1 = 0.0, b0 = 0.0, b1 = 0.0; /* c'_{j+1}, c'_{j+2} */
  for (int j = n; j >= 1; j--) {
    double n0 = b0 + 2.0 * j * c[2 * j], n1 = b1 + 2.0 * j * c[2 * j + 1];
    b0 = a0;
    b1 = a1;
    a0 = n0;
    a1 = n1;
    d[2 * (j - 1)] = n0;
    d[2 * (j - 1) + 1] = n1;
  }
  d[0] *= 0.5;
  d[1] *= 0.5;
}

/* Chebyshev coefficients of degree n from the values f[2k], f[2k+1] at the
 * Lobatto nodes t_k = cos(πk/n), k = 0..n. */
static void lobatto_coef(const double *f, int n, double *c) {
  for (int j = 0; j <= n; j++) {
    double s0 = 0.0, s1 = 0.0;
    for (int k = 0; k <= n; k++) {
      double w = (k == 0 || k == n) ? 0.5 : 1.0, ck = w * cos(M_PI * (double)j * k / n);
      s0 += ck * f[2 * k];
      s1 += ck * f[2 * k + 1];
    }
    double s = (j == 0 || j == n) ? 1.0 / n : 2.0 / n;
    c[2 * j] = s * s0;
    c[2 * j + 1] = s * s1;
  }
}

/* Exact K∥, K⊥ at the n points u[i] into f[2i], f[2i+1], in parallel. */
static es_status eval_nodes(const es_layer_table *t, int n, const double *u, double *f,
                            double atol, es_err *err) {
  es_status shared = ES_OK;
#pragma omp parallel
  {
    es_err e;
    es_err_clear(&e);
    es_status s = ES_OK;
#pragma omp for schedule(dynamic)
    for (int i = 0; i < n; i++) {
      if (s != ES_OK) continue;
      s = kernel_at(&t->m, sqrt(u[i]), 1, ES_LAYER_NODE_RTOL, atol, &f[2 * i], &f[2 * i + 1], NULL, &e);
    }
    es_err_keep_first(s, &e, &shared, err);
  }
  return shared;
}

static void dyadic_free(dyadic *d) {
  if (!d) return;
  free(d->coef);
  free(d);
}

void es_layer_table_free(es_layer_table *t) {
  if (!t) return;
  for (int k = 0; k < ES_LAYER_KMAX; k++) dyadic_free(t->pan[k]);
  pthread_mutex_destroy(&t->lock);
  free(t);
}

/* Fits one sub-panel [a, b] (in u) of d; on success appends it. *fitted = 0
 * when degree 64 is not enough (the caller bisects). */
static es_status fit_panel(const es_layer_table *t, dyadic *d, double a, double b, double atol,
                           int *fitted, es_err *err) {
  static const char fn[] = "es_layer_table_build";
  double u[ES_LAYER_DEGMAX + 1], f[2 * (ES_LAYER_DEGMAX + 1)], g[2 * ES_LAYER_DEGMAX];
  double c[2 * (ES_LAYER_DEGMAX + 1)], mid = 0.5 * (a + b), hw = 0.5 * (b - a);
  int n = ES_LAYER_DEG0;
  for (int k = 0; k <= n; k++) u[k] = mid + hw * cos(M_PI * k / n);
  if (eval_nodes(t, n + 1, u, f, atol, err) != ES_OK) return es_err_chain(err, fn);
  *fitted = 0;
  for (;;) {
    lobatto_coef(f, n, c);
    for (int k = 0; k < n; k++) u[k] = mid + hw * cos(M_PI * (2 * k + 1) / (2.0 * n));
    if (eval_nodes(t, n, u, g, atol, err) != ES_OK) return es_err_chain(err, fn);
    double worst = 0.0;
    for (int k = 0; k < n; k++) {
      double p0, p1;
      clenshaw2(c, n, cos(M_PI * (2 * k + 1) / (2.0 * n)), &p0, &p1);
      worst = fmax(worst, fmax(fabs(p0 - g[2 * k]), fabs(p1 - g[2 * k + 1])));
    }
    if (worst <= t->tol * t->scale) {
      int np = d->npan;
      double *nc = realloc(d->coef, sizeof *nc * (size_t)(d->ncoef + 2 * (n + 1)));
      if (!nc) return es_err_set(err, ES_ENOMEM, fn, "out of memory for the layer kernel table");
      d->coef = nc;
      memcpy(d->coef + d->ncoef, c, sizeof *c * (size_t)(2 * (n + 1)));
      d->ub[np] = a;
      d->ub[np + 1] = b;
      d->deg[np] = n;
      d->off[np] = d->ncoef;
      d->ncoef += 2 * (n + 1);
      d->npan = np + 1;
      d->error = fmax(d->error, worst / t->scale);
      *fitted = 1;
      return ES_OK;
    }
    if (2 * n > ES_LAYER_DEGMAX) return ES_OK;
    /* the check points are the new nodes of degree 2n */
    for (int k = n; k >= 0; k--) {
      f[4 * k] = f[2 * k];
      f[4 * k + 1] = f[2 * k + 1];
    }
    for (int k = 0; k < n; k++) {
      f[4 * k + 2] = g[2 * k];
      f[4 * k + 3] = g[2 * k + 1];
    }
    n *= 2;
  }
}

/* The ends of dyadic panel k in u (exact: σ² times powers of two). */
static void dyadic_ends(const es_layer_table *t, int k, double *a, double *b) {
  double s2 = t->m.sigma * t->m.sigma;
  *a = k == 0 ? 0.0 : ldexp(s2, k - 1);
  *b = ldexp(s2, k);
}

/* Builds dyadic panel k (bisected where needed, lowest sub-panel first). */
static es_status dyadic_build(const es_layer_table *t, int k, dyadic **out, es_err *err) {
  static const char fn[] = "es_layer_table_build";
  *out = NULL;
  dyadic *d = calloc(1, sizeof *d);
  if (!d) return es_err_set(err, ES_ENOMEM, fn, "out of memory for the layer kernel table");
  double atol = t->tol * t->scale / 4.0, stk[2 * ES_LAYER_SUBMAX + 4];
  int ns = 0;
  dyadic_ends(t, k, &stk[0], &stk[1]);
  ns = 1;
  while (ns > 0) {
    ns--;
    double a = stk[2 * ns], b = stk[2 * ns + 1];
    int fitted = 0;
    if (d->npan + ns + 2 > ES_LAYER_SUBMAX) {
      dyadic_free(d);
      return es_err_set(err, ES_EFAIL, fn,
                        "the layer kernel table (h = %g um, sigma = %g um) needs more than %d "
                        "panels on r in [%g, %g] um",
                        t->m.h, t->m.sigma, ES_LAYER_SUBMAX, sqrt(a), sqrt(b));
    }
    if (fit_panel(t, d, a, b, atol, &fitted, err) != ES_OK) {
      dyadic_free(d);
      return es_err_status(err);
    }
    if (!fitted) { /* bisect: the upper half below, the lower on top */
      double c = 0.5 * (a + b);
      stk[2 * ns] = c;
      stk[2 * ns + 1] = b;
      stk[2 * ns + 2] = a;
      stk[2 * ns + 3] = c;
      ns += 2;
    }
  }
  *out = d;
  return ES_OK;
}

/* Dyadic panel k, built now if it is not yet (under the lock); NULL if it
 * cannot be (the first such failure is kept in t->failure). */
static const dyadic *panel_get(es_layer_table *t, int k, es_err *err) {
  dyadic *d = __atomic_load_n(&t->pan[k], __ATOMIC_ACQUIRE);
  if (d) {
    if (d->failed && err) *err = t->failure;
    return d->failed ? NULL : d;
  }
  pthread_mutex_lock(&t->lock);
  d = __atomic_load_n(&t->pan[k], __ATOMIC_ACQUIRE);
  if (!d) {
    es_err e;
    es_err_clear(&e);
    if (dyadic_build(t, k, &d, &e) != ES_OK) {
      d = calloc(1, sizeof *d); /* a failed panel: NaN from now on */
      if (t->failure.status == ES_OK) t->failure = e;
      if (d) d->failed = 1;
    }
    if (d) __atomic_store_n(&t->pan[k], d, __ATOMIC_RELEASE);
  }
  pthread_mutex_unlock(&t->lock);
  if (!d || d->failed) {
    if (err) *err = t->failure;
    return NULL;
  }
  return d;
}

/* The dyadic panel of u: 0 below σ², else the exponent e of u/σ² = m 2^e,
 * m in [1/2, 1). ES_LAYER_KMAX when out of range (or NaN). */
static inline int dyadic_index(const es_layer_table *t, double u) {
  double x = u * t->inv_s2;
  if (x < 1.0) return 0;
  if (!(x < 1e300)) return ES_LAYER_KMAX;
  uint64_t bits;
  memcpy(&bits, &x, sizeof bits);
  int e = (int)((bits >> 52) & 0x7ff) - 1022;
  return e < ES_LAYER_KMAX ? e : ES_LAYER_KMAX;
}

es_status es_layer_table_extend(es_layer_table *t, double rmax, es_err *err) {
  static const char fn[] = "es_layer_table_extend";
  if (!(rmax >= 0.0) || !isfinite(rmax))
    return es_err_set(err, ES_EINVAL, fn, "table range rmax = %g um must be finite and >= 0", rmax);
  if (t->halfspace) return ES_OK;
  if (rmax > t->range)
    return es_err_set(err, ES_EINVAL, fn,
                      "distance %g um is beyond the layer kernel's range %g um (h = %g um, sigma "
                      "= %g um)", rmax, t->range, t->m.h, t->m.sigma);
  int kmax = dyadic_index(t, rmax * rmax);
  for (int k = 0; k <= kmax; k++)
    if (!panel_get(t, k, err)) return es_err_chain(err, fn);
  return ES_OK;
}

es_status es_layer_table_build(es_layer_table **tp, const es_layer_medium *m, double rmax,
                               double tol, es_err *err) {
  static const char fn[] = "es_layer_table_build";
  *tp = NULL;
  if (es_layer_check(m, err) != ES_OK) return es_err_chain(err, fn);
  if (!(rmax > 0.0) || !isfinite(rmax))
    return es_err_set(err, ES_EINVAL, fn, "table range rmax = %g um must be positive and finite",
                      rmax);
  if (!(tol >= 1e-14 && tol <= 1e-3))
    return es_err_set(err, ES_EINVAL, fn, "table tolerance %g lies outside [1e-14, 1e-3]", tol);
  es_layer_table *t = calloc(1, sizeof *t);
  if (!t) return es_err_set(err, ES_ENOMEM, fn, "out of memory for the layer kernel table");
  if (pthread_mutex_init(&t->lock, NULL) != 0) {
    free(t);
    return es_err_set(err, ES_ENOMEM, fn, "cannot create the layer kernel table's lock");
  }
  es_err_clear(&t->failure);
  t->m = *m;
  t->tol = tol;
  t->inv_s2 = 1.0 / (m->sigma * m->sigma);
  es_substrate e = half_medium(m);
  if (isinf(m->h)) {
    t->halfspace = 1;
    t->k0 = es_substrate_origin(&e);
    t->scale = t->k0;
    t->range = t->range2 = INFINITY;
    *tp = t;
    return ES_OK;
  }
  t->range = es_layer_range(m);
  t->range2 = t->range * t->range;
  /* the scale |K(0)| (to 1e-6 of the terms: 6 digits suffice for a
   * tolerance); it fixes the absolute tolerance of every panel */
  double k[2];
  if (kernel_at(m, 0.0, 1, 1e-6, 0.0, &k[0], &k[1], NULL, err) != ES_OK) {
    es_layer_table_free(t);
    return es_err_chain(err, fn);
  }
  t->scale = fmax(fabs(k[0]), fabs(k[1]));
  const dyadic *d0 = panel_get(t, 0, err);
  if (!d0 || es_layer_table_extend(t, fmin(rmax, t->range), err) != ES_OK) {
    es_layer_table_free(t);
    return es_err_chain(err, fn);
  }
  double p0, p1;
  clenshaw2(d0->coef + d0->off[0], d0->deg[0], -1.0, &p0, &p1);
  t->k0 = p1;
  *tp = t;
  return ES_OK;
}

static void table_counts(const es_layer_table *t, int *npan, int *ncoef, double *error) {
  *npan = *ncoef = 0;
  *error = 0.0;
  for (int k = 0; k < ES_LAYER_KMAX; k++) {
    const dyadic *d = __atomic_load_n(&t->pan[k], __ATOMIC_ACQUIRE);
    if (!d) continue;
    *npan += d->npan;
    *ncoef += d->ncoef;
    *error = fmax(*error, d->error);
  }
}

double es_layer_table_error(const es_layer_table *t) {
  int a, b;
  double e;
  table_counts(t, &a, &b, &e);
  return e;
}
int es_layer_table_panels(const es_layer_table *t) {
  int a, b;
  double e;
  table_counts(t, &a, &b, &e);
  return a;
}
int es_layer_table_coefficients(const es_layer_table *t) {
  int a, b;
  double e;
  table_counts(t, &a, &b, &e);
  return b;
}
double es_layer_table_scale(const es_layer_table *t) { return t->scale; }
double es_layer_table_tolerance(const es_layer_table *t) { return t->tol; }
double es_layer_table_range(const es_layer_table *t) { return t->range; }
const es_layer_medium *es_layer_table_medium(const es_layer_table *t) { return &t->m; }
double es_layer_table_origin(const es_layer_table *t) { return t->k0; }

/* The sub-panel of u in d (a short linear search: most have one). */
static inline int sub_panel(const dyadic *d, double u) {
  int p = 0;
  while (p + 1 < d->npan && u >= d->ub[p + 1]) p++;
  return p;
}

/* K∥, K⊥ at u = r²; with f (may be NULL) also their first and second
 * derivatives in u into f[0..3] = {K∥', K⊥', K∥'', K⊥''}. */
static void table_u(const es_layer_table *t, double u, double *kpar, double *kperp, double *f) {
  if (t->halfspace) {
    es_substrate e = half_medium(&t->m);
    es_substrate_radial(&e, sqrt(u), kpar, kperp);
    if (f) f[0] = f[1] = f[2] = f[3] = NAN; /* (not used: es_greens has its own) */
    return;
  }
  int k = dyadic_index(t, u);
  const dyadic *d = NULL;
  if (k < ES_LAYER_KMAX && !(u > t->range2)) { /* built and complete: one load */
    d = __atomic_load_n(&t->pan[k], __ATOMIC_ACQUIRE);
    if (!d || d->failed) d = panel_get((es_layer_table *)t, k, NULL);
  }
  if (!d) {
    *kpar = *kperp = NAN;
    if (f) f[0] = f[1] = f[2] = f[3] = NAN;
    return;
  }
  int p = sub_panel(d, u);
  double a = d->ub[p], b = d->ub[p + 1], tt = (2.0 * u - a - b) / (b - a);
  const double *c = d->coef + d->off[p];
  clenshaw2(c, d->deg[p], tt, kpar, kperp);
  if (!f) return;
  double c1[2 * ES_LAYER_DEGMAX + 2], c2[2 * ES_LAYER_DEGMAX + 2], s = 2.0 / (b - a);
  int n = d->deg[p];
  cheb_deriv2(c, n, c1);
  cheb_deriv2(c1, n - 1, c2);
  clenshaw2(c1, n - 1, tt, &f[0], &f[1]);
  clenshaw2(c2, n - 2, tt, &f[2], &f[3]);
  f[0] *= s;
  f[1] *= s;
  f[2] *= s * s;
  f[3] *= s * s;
}

void es_layer_table_radial(const es_layer_table *t, double r, double *kpar, double *kperp) {
  table_u(t, r * r, kpar, kperp, NULL);
}

void es_layer_table_derivs(const es_layer_table *t, double r, double k[2], double d1[2],
                           double d2[2]) {
  double f[4];
  table_u(t, r * r, &k[0], &k[1], f);
  d1[0] = f[0];
  d1[1] = f[1];
  d2[0] = f[2];
  d2[1] = f[3];
}

void es_layer_table_kernel(const es_layer_table *t, double x, double y, double K[3]) {
  double u = x * x + y * y, kp, kq;
  table_u(t, u, &kp, &kq, NULL);
  double ani = u > 0.0 ? (kp - kq) / u : 0.0;
  K[0] = kq + ani * x * x;
  K[1] = ani * x * y;
  K[2] = kq + ani * y * y;
}

double es_layer_table_project(const es_layer_table *t, double x, double y, const double a[2],
                              const double b[2]) {
  double u = x * x + y * y, kp, kq;
  table_u(t, u, &kp, &kq, NULL);
  double ab = a[0] * b[0] + a[1] * b[1];
  if (!(u > 0.0)) return kq * ab;
  double ar = a[0] * x + a[1] * y, br = b[0] * x + b[1] * y;
  return kq * ab + (kp - kq) * (ar * br / u);
}

void es_layer_table_project_n(const es_layer_table *t, int n, const double *x, const double *y,
                              const double a[2], const double b[2], double *v) {
  for (int i = 0; i < n; i++) v[i] = es_layer_table_project(t, x[i], y[i], a, b);
}

/* ---- Merkel et al. 2007 ------------------------------------------------------ */

void es_layer_merkel_point(double E, double h, double r, double *gpar, double *gperp) {
  const double nu = 0.5;
  double s = r / h;
  double a1 = (1.0 + nu) * (2.0 - nu) / (2.0 * M_PI * E * r) *
              (0.12 * exp(-0.43 * s) + 0.88 * exp(-0.83 * s));
  double a2 = -(1.0 + nu) * nu / (2.0 * M_PI * E * r) *
              (1.0 + 1.22 * s + 1.31 * pow(s, 2.23)) * exp(-1.25 * s);
  /* G = A1 δ − A2 R(β), R = [[cos2β, sin2β], [sin2β, −cos2β]]: along r̂
   * (β = 0) A1 − A2, across A1 + A2 */
  *gpar = a1 - a2;
  *gperp = a1 + a2;
}

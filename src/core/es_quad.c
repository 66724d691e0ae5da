/* es_quad: quadruple-precision references that validate the double paths.
 * The four-term compliance sum in __float128 (113-bit mantissa, eps 1.9e-34)
 * with ĩ0 and j = ĩ1/X from their integral representations (trapezoid,
 * X < 60) or the asymptotic series (X >= 60): even at d/l = 1e7 the
 * cancellation of (d/l)² = 1e14 leaves ~20 correct digits. Only libgcc's
 * soft-float arithmetic is used; exp, sin and sqrt are written out here.
 * Slow (microseconds per term): for tests and the trade-off study only. */
#include "es_quad.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>

typedef __float128 qd;
static const qd QPI = 3.14159265358979323846264338327950288Q;
static const qd QLN2 = 0.693147180559945309417232121458176568Q;

static qd q_abs(qd x) { return x < 0 ? -x : x; }

static qd q_exp(qd x) {
  long n = lrint((double)(x / QLN2));
  qd r = x - (qd)n * QLN2, term = 1, sum = 1;
  for (int k = 1; k < 60; k++) {
    term *= r / k;
    sum += term;
    if (q_abs(term) < 1e-40Q * sum) break;
  }
  qd b = n >= 0 ? 2 : 0.5Q, p = 1;
  for (unsigned long e = (unsigned long)labs(n); e; e >>= 1, b *= b)
    if (e & 1) p *= b;
  return sum * p;
}

static qd q_sqrt(qd x) {
  if (x == 0) return 0;
  qd y = sqrt((double)x);
  for (int i = 0; i < 3; i++) y = 0.5Q * (y + x / y);
  return y;
}

static qd q_sin(qd x) { /* |x| <= π/2 */
  qd term = x, sum = x;
  for (int k = 1; k < 40; k++) {
    term *= -x * x / ((2 * k) * (2 * k + 1));
    sum += term;
    if (q_abs(term) < 1e-40Q * q_abs(sum)) break;
  }
  return sum;
}

#define QN 65 /* trapezoid nodes on [0, π]: aliasing I_128(60)/I_0(60) ~ 3e-49 */
static qd qc[QN], qs[QN], qw[QN];
static pthread_once_t q_once = PTHREAD_ONCE_INIT;
static void q_init(void) { /* once, via pthread_once */
  for (int m = 0; m < QN; m++) {
    qd h = q_sin(QPI * m / (2 * (QN - 1)));
    qc[m] = 2 * h * h;          /* 1 - cos t */
    qs[m] = qc[m] * (2 - qc[m]); /* sin² t */
    qw[m] = (m == 0 || m == QN - 1 ? 0.5Q : 1.0Q) / (QN - 1);
  }
}

static void q_bessel(qd X, qd *i0, qd *j) {
  if (X < 60) {
    qd s0 = 0, s3 = 0;
    for (int m = 0; m < QN; m++) {
      qd e = qw[m] * q_exp(-X * qc[m]);
      s0 += e;
      s3 += e * qs[m];
    }
    *i0 = s0;
    *j = s3;
    return;
  }
  /* F(a,b) ~ Γ(b)/Γ(a) z^{a-b} Σ (b-a)_k (1-a)_k / (k! z^k); ĩ0 = F(1/2,1),
   * j = F(3/2,3)/2; each series is stopped below 1e-37 or at its smallest
   * term; the exponentially small rest is ~e^{-z} < 1e-52 for z >= 120 */
  qd z = 2 * X, sq = q_sqrt(z), spi = q_sqrt(QPI), S[2];
  const qd ba[2] = {0.5Q, 1.5Q}, oa[2] = {0.5Q, -0.5Q};
  for (int q = 0; q < 2; q++) {
    qd t = 1, s = 1;
    for (int k = 0; k < 400; k++) {
      qd tn = t * (ba[q] + k) * (oa[q] + k) / ((k + 1) * z);
      if (q_abs(tn) > q_abs(t) && k > 0) break;
      t = tn;
      s += t;
      if (q_abs(t) < 1e-37Q * q_abs(s)) break;
    }
    S[q] = s;
  }
  *i0 = S[0] / (spi * sq);
  *j = 0.5Q * 4 / spi * S[1] / (z * sq);
}

/* Σ_{s,t} s t e1·K(-d + s a1 e1 - t a2 e2)·e2 of the half-space (σ, ν, E) in
 * quadruple precision, the pole positions formed from the qd a1, a2, d. */
static qd quad_sum(const es_substrate *m, qd a1, qd a2, qd d, const double e1[2],
                   const double e2[2], qd *l1) {
  pthread_once(&q_once, q_init);
  qd sig = m->sigma, nu = m->nu, E = m->E;
  qd C = (1 + nu) / (q_sqrt(2 * QPI) * E * sig);
  qd e1x = e1[0], e1y = e1[1], e2x = e2[0], e2y = e2[1];
  qd c12 = e1x * e2x + e1y * e2y, sum = 0, mag = 0;
  for (int s = -1; s <= 1; s += 2)
    for (int t = -1; t <= 1; t += 2) {
      qd x = -d + s * a1 * e1x - t * a2 * e2x, y = s * a1 * e1y - t * a2 * e2y;
      qd X = (x * x + y * y) / (4 * sig * sig), i0, j;
      q_bessel(X, &i0, &j);
      qd p = e1x * x + e1y * y, q = e2x * x + e2y * y;
      qd P = ((1 - nu / 2) * i0 - nu / 2 * X * j) * c12 + nu * j / (4 * sig * sig) * p * q;
      sum += s * t * C * P;
      mag += q_abs(C * P);
    }
  if (l1) *l1 = mag;
  return sum;
}

double es_quad_cross(const es_pair *g, double X1, double X2) {
  qd a1 = (qd)g->span * ((qd)g->l + X1) / 2, a2 = (qd)g->span * ((qd)g->l + X2) / 2, d = g->d;
  return (double)quad_sum(&g->medium, a1, a2, d, g->e1, g->e2, NULL);
}

es_status es_quad_reference_cross(const es_substrate *m, double d, const double a[2], double ha,
                                  const double b[2], double hb, double *value, double *abserr,
                                  es_err *err) {
  (void)err;
  qd l1;
  double v = (double)quad_sum(m, ha, hb, d, a, b, &l1);
  *value = v;
  /* the rounding to double, and the series' 1e-30 of the terms (the file's
   * header: ~20 digits survive a cancellation of 1e14) */
  *abserr = 0.5 * DBL_EPSILON * fabs(v) + 1e-30 * (double)l1;
  return ES_OK;
}

void es_quad_bessel_i0_j(double X, double *i0, double *j) {
  pthread_once(&q_once, q_init);
  qd a, b;
  q_bessel(X, &a, &b);
  *i0 = (double)a;
  *j = (double)b;
}

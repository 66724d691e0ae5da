/* es_greens: the half-space substrate type. The surface Green tensor G, its
 * Gaussian smoothing K = G*S in closed form (scalar and batched: one formula
 * each, shared by both paths), the second directional derivatives of K (for
 * the far-field compliance path), the Fourier compliances, the point-dipole
 * far field and an independent quadrature of G*S; at the end, the table.
 *
 * Closed form (doc/model.md §3): with X = r²/(4σ²), C = (1+ν)/(√(2π) E σ),
 *   K = C [ A(X) δ + ν j(X)/(4σ²) r r ],  A = (1-ν/2) ĩ0 - (ν/2) ĩ1,
 * where ĩn = e^{-X} In(X) and j = ĩ1/X (entire, j(0) = 1/2). Radially:
 *   Kperp = C A,  Kpar = C [(1-ν/2) ĩ0 + (ν/2) ĩ1]. */
#include "es_greens.h"
#include "es_quad.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

static double prefactor(const es_substrate *m) {
  return (1.0 + m->nu) / (sqrt(2.0 * M_PI) * m->E * m->sigma);
}

/* Fast ĩ0, j for the hot path (the compliance sums call them ~1e9 times):
 * X < 64: Taylor polynomials of degree FT_K-1 about the midpoints of
 * intervals of width 1/2 (|s| = |X - mid| <= 1/4). The coefficients
 * ĩ0^(n)(mid)/n! and j^(n)(mid)/n! come from the positive integrals
 *   ĩ0^(n) = (-1)^n (1/π) ∫_0^π (1-cos t)^n e^{-X(1-cos t)} dt,
 *   j^(n)  = (-1)^n (1/π) ∫_0^π sin²t (1-cos t)^n e^{-X(1-cos t)} dt
 * by the trapezoid rule with FT_M nodes (aliasing ~ I_256(64)/I_0(64), nil),
 * built once. |ĩ0^(n)| <= C(2n,n)/2^n, so the first neglected term is
 * < 0.5^15/(√(15π) 15!) = 4e-18, and Horner in s sums rapidly decreasing
 * terms (1-2 ulps). X >= 64: the asymptotic series
 *   ĩν ~ (2πX)^{-1/2} Σ_k γ_k(ν) X^{-k},  γ_k = γ_{k-1} ((2k-1)² - 4ν²)/(8k),
 * 13 terms: the first neglected term is < 1e-18 at X = 64 and the
 * exponentially small remainder ~e^{-128}. Agreement with GSL: a few ulps
 * (test_greens). NaN propagates (the comparison sends it to the series). */
#define FT_N 128
#define FT_K 15
#define FT_M 129
#define FT_XMAX 64.0
#define AS_K 13
static double ft_c0[FT_N][FT_K], ft_c1[FT_N][FT_K], as_g0[AS_K], as_g1[AS_K];
static pthread_once_t ft_once = PTHREAD_ONCE_INIT;

static void ft_init(void) {
  /* long double (64-bit mantissa): the naive sums of ~30 significant
   * positive terms would otherwise cost ~5 ulps in double */
  long double c[FT_M], s2[FT_M], w[FT_M], pi = 3.141592653589793238462643383279503L;
  for (int m = 0; m < FT_M; m++) {
    long double t = pi * m / (FT_M - 1), h = sinl(0.5L * t);
    c[m] = 2.0L * h * h;
    s2[m] = sinl(t) * sinl(t);
    w[m] = (m == 0 || m == FT_M - 1 ? 0.5L : 1.0L) / (FT_M - 1);
  }
  for (int iv = 0; iv < FT_N; iv++) {
    long double mid = 0.5L * iv + 0.25L, S0[FT_K] = {0}, S1[FT_K] = {0};
    for (int m = 0; m < FT_M; m++) {
      long double e = w[m] * expl(-mid * c[m]);
      for (int n = 0; n < FT_K; n++, e *= c[m]) {
        S0[n] += e;
        S1[n] += e * s2[m];
      }
    }
    long double fact = 1.0L;
    for (int n = 0; n < FT_K; n++) {
      if (n > 0) fact *= n;
      long double sg = n % 2 ? -1.0L : 1.0L;
      ft_c0[iv][n] = (double)(sg * S0[n] / fact);
      ft_c1[iv][n] = (double)(sg * S1[n] / fact);
    }
  }
  as_g0[0] = as_g1[0] = 1.0;
  for (int k = 1; k < AS_K; k++) {
    double o = (2.0 * k - 1.0) * (2.0 * k - 1.0);
    as_g0[k] = as_g0[k - 1] * o / (8.0 * k);
    as_g1[k] = as_g1[k - 1] * (o - 4.0) / (8.0 * k);
  }
}

static inline void bessel_i0_j(double X, double *i0, double *j) {
  pthread_once(&ft_once, ft_init);
  if (X < FT_XMAX) {
    int iv = (int)(2.0 * X);
    double s = X - (0.5 * iv + 0.25);
    const double *c0 = ft_c0[iv], *c1 = ft_c1[iv];
    double a = c0[FT_K - 1], b = c1[FT_K - 1];
    for (int k = FT_K - 2; k >= 0; k--) {
      a = a * s + c0[k];
      b = b * s + c1[k];
    }
    *i0 = a;
    *j = b;
    return;
  }
  double u = 1.0 / X, s0 = as_g0[AS_K - 1], s1 = as_g1[AS_K - 1];
  for (int k = AS_K - 2; k >= 0; k--) {
    s0 = s0 * u + as_g0[k];
    s1 = s1 * u + as_g1[k];
  }
  double q = 1.0 / sqrt(2.0 * M_PI * X);
  *i0 = s0 * q;
  *j = s1 * q * u;
}

void es_greens_bessel_i0_j(double X, double *i0, double *j) { bessel_i0_j(X, i0, j); }

/* ---- batched ĩ0, j ---------------------------------------------------------
 * The compliance sums need many independent pairs at once (a state-map cell
 * ~10^3, one right-hand side of the dynamic DNS six). One by one, each
 * Horner chain waits on its own multiply-add latency, pair after pair; here
 * the chains of BESSEL_LANES values advance together, ĩ0 and j of one value
 * side by side in a two-lane vector, so the latencies overlap. Per value the
 * operations and their order are those of bessel_i0_j (a = a s + c_k, k
 * descending; the same s, the same asymptotic series): the results are bit
 * for bit the same. ft_cj holds ft_c0/ft_c1 interleaved, so one 16-byte load
 * fetches both coefficients. Arguments below FT_XMAX and beyond it (or NaN)
 * are gathered into separate lists so that each block takes one branch. */
#define BESSEL_LANES 8
#define BESSEL_CHUNK 512 /* values gathered at a time */
#if defined(__GNUC__)
#define ES_ALIGN16 __attribute__((aligned(16)))
#else
#define ES_ALIGN16
#endif
static double ft_cj[FT_N][FT_K][2] ES_ALIGN16; /* 16-byte rows: aligned vector loads */
static pthread_once_t ft_cj_once = PTHREAD_ONCE_INIT;

static void ft_cj_init(void) {
  pthread_once(&ft_once, ft_init);
  for (int iv = 0; iv < FT_N; iv++)
    for (int k = 0; k < FT_K; k++) {
      ft_cj[iv][k][0] = ft_c0[iv][k];
      ft_cj[iv][k][1] = ft_c1[iv][k];
    }
}

/* GCC's generic vectors: two doubles, SSE2 on x86-64 (no -march needed);
 * element-wise IEEE operations, so each lane rounds as the scalar code. */
typedef double es_v2d __attribute__((vector_size(16)));

static inline es_v2d es_v2d_load(const double *q) {
  es_v2d v;
  memcpy(&v, q, sizeof v);
  return v;
}

/* sqrt of both lanes; IEEE sqrt is correctly rounded, so sqrtpd gives the
 * bits of libm's sqrt */
static inline es_v2d es_v2d_sqrt(es_v2d v) {
#if defined(__GNUC__) && defined(__SSE2__) && !defined(__clang__)
  return __builtin_ia32_sqrtpd(v);
#else
  return (es_v2d){sqrt(v[0]), sqrt(v[1])};
#endif
}

/* The table branch on W <= BESSEL_LANES lanes; W is a constant where this
 * is inlined, so the unrolled loops keep the lanes in registers. */
static inline __attribute__((always_inline)) void bessel_table_lanes(const int W, int nb,
                                                                     const double *X, double *i0,
                                                                     double *j) {
  /* lane l carries the pair (ĩ0, j) of point l: a = a s + c with s = (s_l, s_l) */
  const double(*p[BESSEL_LANES])[2];
  es_v2d sv[BESSEL_LANES], a[BESSEL_LANES];
#pragma GCC unroll 8
  for (int l = 0; l < W; l++) {
    double x = l < nb ? X[l] : 0.0;
    int iv = (int)(2.0 * x);
    double s = x - (0.5 * iv + 0.25);
    sv[l] = (es_v2d){s, s};
    p[l] = ft_cj[iv]; /* {ĩ0, j} interleaved: one load for both chains */
    a[l] = es_v2d_load(p[l][FT_K - 1]);
  }
  for (int k = FT_K - 2; k >= 0; k--) {
#pragma GCC unroll 8
    for (int l = 0; l < W; l++) a[l] = a[l] * sv[l] + es_v2d_load(p[l][k]);
  }
  for (int l = 0; l < nb; l++) {
    i0[l] = a[l][0];
    j[l] = a[l][1];
  }
}

/* nb <= BESSEL_LANES values on 4, 6 or 8 lanes, the fewest that serve (a
 * DNS step asks for 6 values a point: 2 self, 4 cross). */
static void bessel_block_table(int nb, const double *X, double *i0, double *j) {
  if (nb <= 4) bessel_table_lanes(4, nb, X, i0, j);
  else if (nb <= 6) bessel_table_lanes(6, nb, X, i0, j);
  else bessel_table_lanes(BESSEL_LANES, nb, X, i0, j);
}

static void bessel_block_asymptotic(int nb, const double *X, double *i0, double *j) {
  double x[8];
  for (int l = 0; l < 8; l++) x[l] = l < nb ? X[l] : 64.0;
  es_v2d one = {1.0, 1.0};
  es_v2d x0 = {x[0], x[1]}, x1 = {x[2], x[3]}, x2 = {x[4], x[5]}, x3 = {x[6], x[7]};
  es_v2d u0 = one / x0, u1 = one / x1, u2 = one / x2, u3 = one / x3;
  es_v2d g0 = {as_g0[AS_K - 1], as_g0[AS_K - 1]}, g1 = {as_g1[AS_K - 1], as_g1[AS_K - 1]};
  es_v2d a0 = g0, a1 = g0, a2 = g0, a3 = g0, b0 = g1, b1 = g1, b2 = g1, b3 = g1;
  for (int k = AS_K - 2; k >= 0; k--) {
    g0 = (es_v2d){as_g0[k], as_g0[k]};
    g1 = (es_v2d){as_g1[k], as_g1[k]};
    a0 = a0 * u0 + g0;
    a1 = a1 * u1 + g0;
    a2 = a2 * u2 + g0;
    a3 = a3 * u3 + g0;
    b0 = b0 * u0 + g1;
    b1 = b1 * u1 + g1;
    b2 = b2 * u2 + g1;
    b3 = b3 * u3 + g1;
  }
  /* q = 1/sqrt(2πX): the square root lane by lane (libm's sqrt, exact) */
  es_v2d tp = {2.0 * M_PI, 2.0 * M_PI};
  es_v2d q0 = one / es_v2d_sqrt(tp * x0), q1 = one / es_v2d_sqrt(tp * x1),
         q2 = one / es_v2d_sqrt(tp * x2), q3 = one / es_v2d_sqrt(tp * x3);
  a0 = a0 * q0, a1 = a1 * q1, a2 = a2 * q2, a3 = a3 * q3;
  b0 = b0 * q0 * u0, b1 = b1 * q1 * u1, b2 = b2 * q2 * u2, b3 = b3 * q3 * u3;
  double ra[8] = {a0[0], a0[1], a1[0], a1[1], a2[0], a2[1], a3[0], a3[1]};
  double rb[8] = {b0[0], b0[1], b1[0], b1[1], b2[0], b2[1], b3[0], b3[1]};
  for (int l = 0; l < nb; l++) {
    i0[l] = ra[l];
    j[l] = rb[l];
  }
}

/* ĩ0, j of np <= BESSEL_CHUNK values X[0..np-1] by blocks of BESSEL_LANES
 * lanes (bit for bit bessel_i0_j of each). */
static inline void bessel_pairs(int np, const double *X, double *i0, double *jj) {
  pthread_once(&ft_cj_once, ft_cj_init);
  int nt = 0;
  for (int p = 0; p < np; p++) nt += X[p] < FT_XMAX;
  if (nt == np || nt == 0) { /* one branch for all: no gathering */
    void (*blk)(int, const double *, double *, double *) =
        nt ? bessel_block_table : bessel_block_asymptotic;
    for (int q = 0; q < np; q += BESSEL_LANES)
      blk(np - q < BESSEL_LANES ? np - q : BESSEL_LANES, X + q, i0 + q, jj + q);
    return;
  }
  /* table points first, then the asymptotic ones */
  double Xs[BESSEL_CHUNK], ti0[BESSEL_CHUNK], tj[BESSEL_CHUNK];
  int is[BESSEL_CHUNK], t = 0, na = nt;
  for (int p = 0; p < np; p++)
    if (X[p] < FT_XMAX) is[t] = p, Xs[t++] = X[p];
    else is[na] = p, Xs[na++] = X[p];
  for (int q = 0; q < nt; q += BESSEL_LANES)
    bessel_block_table(nt - q < BESSEL_LANES ? nt - q : BESSEL_LANES, Xs + q, ti0 + q, tj + q);
  for (int q = nt; q < np; q += BESSEL_LANES)
    bessel_block_asymptotic(np - q < BESSEL_LANES ? np - q : BESSEL_LANES, Xs + q, ti0 + q,
                            tj + q);
  for (int q = 0; q < np; q++) i0[is[q]] = ti0[q], jj[is[q]] = tj[q];
}

void es_greens_bessel_i0_j_batch(int n, const double *X, double *i0, double *j) {
  for (int q = 0; q < n; q += BESSEL_CHUNK) {
    int m = n - q < BESSEL_CHUNK ? n - q : BESSEL_CHUNK;
    bessel_pairs(m, X + q, i0 + q, j + q);
  }
}

/* ---- the closed form ---------------------------------------------------------
 * One expression per quantity, shared by the scalar and the batched paths
 * (HS_PROJECT also by the two-lane vectors: GCC's vector operations round
 * each lane as the scalar code). */

/* Kpar, Kperp from ĩ0(X), j(X). */
static inline void radial_from(double C, double nu, double X, double i0, double j, double *kpar,
                               double *kperp) {
  double i1 = X * j;
  *kperp = C * ((1.0 - 0.5 * nu) * i0 - 0.5 * nu * i1);
  *kpar = C * ((1.0 - 0.5 * nu) * i0 + 0.5 * nu * i1);
}

/* a·K·b / C = Kperp (a·b) + (Kpar - Kperp)(a·r̂)(b·r̂) over C, with
 * (Kpar - Kperp)/r² = C ν j/(4σ²): no square root, no 0/0 at r = 0.
 * H = 1 - ν/2, HN = ν/2, AB = a·b, AR = a·r, BR = b·r, S4 = 4σ². */
#define HS_PROJECT(H, HN, NU, S4, I0, X, J, AB, AR, BR) \
  (((H) * (I0) - (HN) * (X) * (J)) * (AB) + (NU) * (J) / (S4) * (AR) * (BR))

static double hs_origin(const es_substrate *m) {
  return (1.0 + m->nu) * (2.0 - m->nu) / (2.0 * sqrt(2.0 * M_PI) * m->E * m->sigma);
}

static void hs_point(const es_substrate *m, double x, double y, double G[3]) {
  double r2 = x * x + y * y, r = sqrt(r2);
  double c = (1.0 + m->nu) / (2.0 * M_PI * m->E);
  double iso = c * 2.0 * (1.0 - m->nu) / r, ani = c * 2.0 * m->nu / (r2 * r);
  G[0] = iso + ani * x * x;
  G[1] = ani * x * y;
  G[2] = iso + ani * y * y;
}

static void hs_radial(const es_substrate *m, double r, double *kpar, double *kperp) {
  double X = r * r / (4.0 * m->sigma * m->sigma), i0, j;
  bessel_i0_j(X, &i0, &j);
  radial_from(prefactor(m), m->nu, X, i0, j, kpar, kperp);
}

static void hs_kernel(const es_substrate *m, double x, double y, double K[3]) {
  double s4 = 4.0 * m->sigma * m->sigma;
  double X = (x * x + y * y) / s4, i0, j;
  bessel_i0_j(X, &i0, &j);
  double C = prefactor(m), nu = m->nu;
  double iso = C * ((1.0 - 0.5 * nu) * i0 - 0.5 * nu * X * j);
  double ani = C * nu * j / s4; /* ν ĩ1/r² */
  K[0] = iso + ani * x * x;
  K[1] = ani * x * y;
  K[2] = iso + ani * y * y;
}

static double hs_project(const es_substrate *m, double x, double y, const double a[2],
                         const double b[2]) {
  double s4 = 4.0 * m->sigma * m->sigma;
  double X = (x * x + y * y) / s4, i0, j;
  bessel_i0_j(X, &i0, &j);
  double nu = m->nu;
  double ab = a[0] * b[0] + a[1] * b[1];
  double ar = a[0] * x + a[1] * y, br = b[0] * x + b[1] * y;
  return prefactor(m) * HS_PROJECT(1.0 - 0.5 * nu, 0.5 * nu, nu, s4, i0, X, j, ab, ar, br);
}

/* The batch form of hs_radial (nr distances) and hs_project (np points):
 * one list of Bessel arguments, radial ones first; per value the operations
 * and their order are those of the scalar functions (so the same bits), the
 * projections two points a step in the vector lanes. */
static void hs_batch(const es_substrate *m, int nr, const double *r, double *kpar, double *kperp,
                     int np, const double *x, const double *y, const double a[2],
                     const double b[2], double *v) {
  double s4 = 4.0 * m->sigma * m->sigma, nu = m->nu, C = prefactor(m);
  double ab = np > 0 ? a[0] * b[0] + a[1] * b[1] : 0.0;
  es_v2d S4 = {s4, s4}, A0 = {0, 0}, A1 = {0, 0}, B0 = {0, 0}, B1 = {0, 0};
  if (np > 0) {
    A0 = (es_v2d){a[0], a[0]}, A1 = (es_v2d){a[1], a[1]};
    B0 = (es_v2d){b[0], b[0]}, B1 = (es_v2d){b[1], b[1]};
  }
  es_v2d H = {1.0 - 0.5 * nu, 1.0 - 0.5 * nu}, Hn = {0.5 * nu, 0.5 * nu}, NU = {nu, nu};
  es_v2d AB = {ab, ab}, CC = {C, C};
  int n = nr + np;
  for (int c0 = 0; c0 < n; c0 += BESSEL_CHUNK) {
    int nc = n - c0 < BESSEL_CHUNK ? n - c0 : BESSEL_CHUNK;
    /* this chunk: radial values r0..r1-1, then projections q0..q1-1 */
    int r0 = c0 < nr ? c0 : nr, r1 = c0 + nc < nr ? c0 + nc : nr;
    int q0 = c0 > nr ? c0 - nr : 0, q1 = c0 + nc - nr > 0 ? c0 + nc - nr : 0;
    int k0 = r1 - r0, nq = q1 - q0, p;
    double X[BESSEL_CHUNK], i0[BESSEL_CHUNK], jj[BESSEL_CHUNK], *XQ = X + k0;
    for (int i = 0; i < k0; i++) X[i] = r[r0 + i] * r[r0 + i] / (4.0 * m->sigma * m->sigma);
    const double *xq = nq ? x + q0 : x, *yq = nq ? y + q0 : y;
    for (p = 0; p + 1 < nq; p += 2) { /* two points a step: divpd */
      es_v2d xx = {xq[p], xq[p + 1]}, yy = {yq[p], yq[p + 1]};
      es_v2d rr = (xx * xx + yy * yy) / S4;
      XQ[p] = rr[0];
      XQ[p + 1] = rr[1];
    }
    for (; p < nq; p++) XQ[p] = (xq[p] * xq[p] + yq[p] * yq[p]) / s4;
    bessel_pairs(nc, X, i0, jj);
    for (int i = 0; i < k0; i++) radial_from(C, nu, X[i], i0[i], jj[i], &kpar[r0 + i], &kperp[r0 + i]);
    const double *I0 = i0 + k0, *JJ = jj + k0;
    double *vq = nq ? v + q0 : v;
    for (p = 0; p + 1 < nq; p += 2) {
      es_v2d xx = {xq[p], xq[p + 1]}, yy = {yq[p], yq[p + 1]};
      es_v2d II = {I0[p], I0[p + 1]}, J = {JJ[p], JJ[p + 1]}, XX = {XQ[p], XQ[p + 1]};
      es_v2d ar = A0 * xx + A1 * yy, br = B0 * xx + B1 * yy;
      es_v2d vv = CC * HS_PROJECT(H, Hn, NU, S4, II, XX, J, AB, ar, br);
      vq[p] = vv[0];
      vq[p + 1] = vv[1];
    }
    for (; p < nq; p++) {
      double ar = a[0] * xq[p] + a[1] * yq[p], br = b[0] * xq[p] + b[1] * yq[p];
      vq[p] = C * HS_PROJECT(1.0 - 0.5 * nu, 0.5 * nu, nu, s4, I0[p], XQ[p], JJ[p], ab, ar, br);
    }
  }
}

/* g_L = (1-ν)/(μ q), g_T = 1/(μ q), μ = E/(2(1+ν)): the Boussinesq-Cerruti
 * surface compliance in Fourier space. */
static void hs_fourier(const es_substrate *m, double q, double *gL, double *gT) {
  double t = 2.0 * (1.0 + m->nu) / (m->E * q);
  *gT = t;
  *gL = (1.0 - m->nu) * t;
}

/* ---- derivatives of the scaled Bessel functions ------------------------
 * All six are positive integrals over t in [0, π] of e^{-X(1-cos t)} times
 * (1-cos t)^n or sin²t (1-cos t)^n, i.e. confluent hypergeometric
 * F(a,b) = e^{-2X} M(a, b, 2X) (dF(a,b)/dX = -2 (b-a)/b F(a,b+1)):
 *   f0 = ĩ0 = F(1/2,1)          f3 = j = ĩ1/X = F(3/2,3)/2
 *   f1 = -ĩ0' = ĩ0 - ĩ1 = F(1/2,2)   f4 = -j' = F(3/2,4)/2
 *   f2 = ĩ0'' = (3/2) F(1/2,3)   f5 = j'' = (5/8) F(3/2,5)
 * Computing them this way avoids the cancellation of ĩ0 - ĩ1 (≈ ĩ0/2X) that
 * recurrences from ĩ0, ĩ1 suffer for large X.
 * X < XSPLIT: trapezoid rule with NTRAP nodes on [0, π]; the integrands are
 * even 2π-periodic and analytic, the error is the aliased Fourier mode
 * ~ X² I_M(X)/I_0(X) with M = 2(NTRAP-1) = 64: below 1e-24 for X <= 25.
 * X >= XSPLIT: the asymptotic series of M(a,b,z), z = 2X,
 *   F(a,b) ~ Γ(b)/Γ(a) z^{a-b} Σ_k (b-a)_k (1-a)_k / (k! z^k),
 * truncated when the terms fall below 1e-17 of the sum; the neglected
 * exponentially small part is ~ e^{-z} z^{b-2a} < 1e-18 at z = 50. */
#define NTRAP 33
#define XSPLIT 25.0
#define NGL 12 /* Gauss-Legendre nodes per dimension of the far-field path */

#define AS_TERMS 80 /* at most, in the asymptotic series */
static double trap_c[NTRAP], trap_s[NTRAP], trap_w[NTRAP];
/* (a, b) pairs of the six functions, Γ(b)/Γ(a) times the factor in front
 * of F, and the ratios (b-a+k)(1-a+k)/(k+1) of consecutive series terms
 * (tabulated: the same values the loop would compute, without its
 * division) */
static const double AS_A[6] = {0.5, 0.5, 0.5, 1.5, 1.5, 1.5};
static const double AS_B[6] = {1.0, 2.0, 3.0, 3.0, 4.0, 5.0};
static const double AS_P[6] = {1.0, 1.0, 1.5 * 2.0, 0.5 * 4.0, 0.5 * 12.0, 0.625 * 48.0};
static double as_ratio[6][AS_TERMS];
static double gl_x[NGL], gl_w[NGL];
static int tables_ok;
static pthread_once_t tables_once = PTHREAD_ONCE_INIT;

static void tables_init(void) {
  for (int m = 0; m < NTRAP; m++) {
    double t = M_PI * m / (NTRAP - 1), h = sin(0.5 * t);
    trap_c[m] = 2.0 * h * h; /* 1 - cos t without cancellation */
    trap_s[m] = sin(t) * sin(t);
    trap_w[m] = (m == 0 || m == NTRAP - 1 ? 0.5 : 1.0) / (NTRAP - 1);
  }
  for (int q = 0; q < 6; q++) {
    double ba = AS_B[q] - AS_A[q], oa = 1.0 - AS_A[q];
    for (int k = 0; k < AS_TERMS; k++) as_ratio[q][k] = (ba + k) * (oa + k) / (k + 1.0);
  }
  gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(NGL);
  tables_ok = t != NULL;
  for (int i = 0; t && i < NGL; i++)
    if (gsl_integration_glfixed_point(-1.0, 1.0, (size_t)i, &gl_x[i], &gl_w[i], t) != GSL_SUCCESS)
      tables_ok = 0;
  if (t) gsl_integration_glfixed_table_free(t);
}

void es_greens_bessel_derivs(double X, double f[6]) {
  pthread_once(&tables_once, tables_init);
  if (X < XSPLIT) {
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, s5 = 0;
    for (int m = 0; m < NTRAP; m++) {
      double c = trap_c[m], e = trap_w[m] * exp(-X * c), es = e * trap_s[m];
      s0 += e;
      s1 += e * c;
      s2 += e * c * c;
      s3 += es;
      s4 += es * c;
      s5 += es * c * c;
    }
    f[0] = s0; f[1] = s1; f[2] = s2; f[3] = s3; f[4] = s4; f[5] = s5;
    return;
  }
  double z = 2.0 * X, iz = 1.0 / z, sqpi = sqrt(M_PI);
  double zh = sqrt(z);
  for (int q = 0; q < 6; q++) {
    const double *ratio = as_ratio[q];
    double term = 1.0, sum = 1.0;
    for (int k = 0; k < AS_TERMS; k++) {
      term *= ratio[k] * iz;
      sum += term;
      if (fabs(term) < 1e-17 * fabs(sum)) break;
    }
    /* z^{a-b} with a - b in {-1/2, -3/2, -5/2, -3/2, -5/2, -7/2} */
    double zp = 1.0 / zh;
    for (double e = AS_A[q] - AS_B[q]; e < -0.75; e += 1.0) zp *= iz;
    f[q] = AS_P[q] / sqpi * zp * sum;
  }
}

/* (a·∇)(b·∇)(a·K(r)·b). With p = a·r, q = b·r, c = a·b, s = 1/(2σ²),
 * ∂X = s r, J = j/(4σ²):
 *   ∂a∂b A = A'' s² p q + A' s c,
 *   ∂a∂b (J p q) = J'' s² p² q² + J' s (p² + q² + 3 c p q) + J (1 + c²),
 * and the result is C [c ∂a∂b A + ν ∂a∂b (J p q)]. */
static inline double kernel_dd(double C, double nu, double sigma, double x, double y,
                               const double a[2], const double b[2]) {
  double s = 1.0 / (2.0 * sigma * sigma), X = 0.5 * s * (x * x + y * y), f[6];
  es_greens_bessel_derivs(X, f);
  double p = a[0] * x + a[1] * y, q = b[0] * x + b[1] * y, c = a[0] * b[0] + a[1] * b[1];
  double h = 1.0 - 0.5 * nu;
  double i1p = f[1] - f[3];               /* ĩ1' = (ĩ0 - ĩ1) - ĩ1/X */
  double i1pp = X * f[5] - 2.0 * f[4];    /* ĩ1'' = X j'' + 2 j' */
  double Ap = -h * f[1] - 0.5 * nu * i1p; /* A' */
  double App = h * f[2] - 0.5 * nu * i1pp;
  double J = 0.5 * s * f[3], Jp = -0.5 * s * f[4], Jpp = 0.5 * s * f[5];
  double dA = App * s * s * p * q + Ap * s * c;
  double dT = Jpp * s * s * p * p * q * q + Jp * s * (p * p + q * q + 3.0 * c * p * q) +
              J * (1.0 + c * c);
  return C * (c * dA + nu * dT);
}

static double hs_kernel_dd(const es_substrate *m, double x, double y, const double a[2],
                           const double b[2]) {
  return kernel_dd(prefactor(m), m->nu, m->sigma, x, y, a, b);
}

/* Σ s t a·K(d + s ha a + t hb b)·b as ∫∫ (a·∇)(b·∇)(a·K·b) du dv over
 * [-ha, ha] x [-hb, hb] by fixed 12x12-point Gauss-Legendre (smooth on the
 * square for |d| >~ 5 (ha + hb)); NaN if GSL could not build the table. */
static double hs_mixed_difference(const es_substrate *m, double dx, double dy, const double a[2],
                                  double ha, const double b[2], double hb) {
  pthread_once(&tables_once, tables_init);
  if (!tables_ok) return NAN;
  double C = prefactor(m), sum = 0.0;
  for (int i = 0; i < NGL; i++) {
    double u = ha * gl_x[i], row = 0.0;
    for (int k = 0; k < NGL; k++) {
      double v = hb * gl_x[k];
      double x = dx + u * a[0] + v * b[0], y = dy + u * a[1] + v * b[1];
      row += gl_w[k] * kernel_dd(C, m->nu, m->sigma, x, y, a, b);
    }
    sum += gl_w[i] * row;
  }
  return ha * hb * sum;
}


/* dKpar/dr from the cancellation-free Bessel derivatives:
 * Kpar = C[(1 - ν/2) ĩ0(X) + (ν/2) X j(X)], X = r²/(4σ²), j = ĩ1/X. */
static double hs_radial_slope(const es_substrate *m, double r) {
  double s = m->sigma, nu = m->nu, X = r * r / (4 * s * s), f[6];
  es_greens_bessel_derivs(X, f);
  double C = (1 + nu) / (sqrt(2 * M_PI) * m->E * s);
  double dX = -(1 - nu / 2) * f[1] + (nu / 2) * (f[3] - X * f[4]);
  return C * dX * r / (2 * s * s);
}

/* Point dipoles of lengths L1, L2, doc/model.md (5.1): exactly ∝ d⁻³. */
static double hs_dipole(const es_substrate *m, double d, double t1, double t2, double L1,
                        double L2) {
  double nu = m->nu, E = m->E;
  double br = 2.0 * (1.0 - nu) + 6.0 * (1.0 - nu) * (cos(2.0 * t1) + cos(2.0 * t2)) +
              15.0 * nu * cos(2.0 * (t1 + t2)) + (2.0 - nu) * cos(2.0 * (t1 - t2));
  return -(L1) * (L2) * (1.0 + nu) / (8.0 * M_PI * E * d * d * d) * br;
}

/* The next multipole and smoothing terms are of relative order
 * (L² + 4σ²)/d² times the largest angular factor over the actual one (the
 * leading factor may vanish while the next does not). The coefficient 5
 * covers the measured ratios (at most ~0.7 after normalising by the angular
 * factor). */
static double hs_dipole_error(const es_substrate *m, double d, double t1, double t2, double L0,
                              double L) {
  double nu = m->nu, s = m->sigma;
  double bmax = 2 * fabs(1 - nu) + 12 * fabs(1 - nu) + 15 * fabs(nu) + fabs(2 - nu);
  double lead = fabs(hs_dipole(m, d, t1, t2, L0, L0)) * 8 * M_PI * m->E * d * d * d /
                (L0 * L0 * (1 + nu));
  if (!(lead > 0)) return INFINITY;
  return 5 * (L * L + 4 * s * s) / (d * d) * (bmax / lead);
}

/* The half-space's M12 of point dipoles is exactly ∝ d⁻³. */
static int hs_far_power(const es_substrate *m) {
  (void)m;
  return 3;
}

/* The closed form carries only rounding (counted by the compliance sums). */
static double hs_kernel_error(const es_substrate *m) {
  (void)m;
  return 0.0;
}

/* ---- independent quadrature ------------------------------------------
 * Polar coordinates around the singular point: ρ = r - r', so
 *   K = ∫_0^∞ dρ ∫_0^{2π} dφ ρ G(ρ, φ) S(r - ρ(cos φ, sin φ)),
 * ρ G = (1+ν)/(2πE) [(2-ν) δ + ν Q(2φ)], Q = [[cos 2φ, sin 2φ], [sin 2φ, -cos 2φ]]:
 * the 1/ρ of G cancels against the Jacobian. With φ = φr + ψ,
 *   S = e^{-(r-ρ)²/2σ²} e^{-κ(1 - cos ψ)} / (2πσ²),  κ = rρ/σ²,
 * the inner integrals W_n(ρ) = ∫ e^{-κ(1-cos ψ)} {1, cos 2φ, sin 2φ} dψ are done
 * by QAG over ψ in [0, π] (pairing ±ψ), split at 12/√κ where the integrand
 * has decayed by e^{-72}; the outer one by QAG over ρ split at r and r ± 12σ,
 * up to r + 40σ where the Gaussian factor underflows. */
typedef struct {
  double r, phir, sigma, rho, kappa;
  int comp; /* 0: W0, 1: Wc, 2: Ws */
  double epsabs, epsrel;
  gsl_integration_workspace *win, *wout;
  int status;
} quad_ctx;

static double inner_f(double psi, void *vp) {
  quad_ctx *c = vp;
  double e = exp(-c->kappa * 2.0 * sin(0.5 * psi) * sin(0.5 * psi));
  if (c->comp == 0) return 2.0 * e;
  double p1 = 2.0 * (c->phir + psi), p2 = 2.0 * (c->phir - psi);
  return c->comp == 1 ? e * (cos(p1) + cos(p2)) : e * (sin(p1) + sin(p2));
}

static int qag(gsl_function *F, double a, double b, double epsabs, double epsrel,
               gsl_integration_workspace *w, double *res) {
  double err;
  *res = 0.0;
  if (!(b > a)) return GSL_SUCCESS;
  return gsl_integration_qag(F, a, b, epsabs, epsrel, w->limit, GSL_INTEG_GAUSS61, w, res, &err);
}

static double outer_f(double rho, void *vp) {
  quad_ctx *c = vp;
  double g = exp(-(c->r - rho) * (c->r - rho) / (2.0 * c->sigma * c->sigma));
  if (g == 0.0) return 0.0;
  c->rho = rho;
  c->kappa = c->r * rho / (c->sigma * c->sigma);
  gsl_function F = {inner_f, c};
  double brk = c->kappa > 0 ? 12.0 / sqrt(c->kappa) : M_PI;
  if (brk > M_PI) brk = M_PI;
  double w1, w2 = 0.0;
  /* absolute floor: a fraction of W0 = 2π ĩ0(κ) >= 2π/√(1 + 2πκ) (the
   * cos/sin components can vanish, e.g. on an axis) */
  double ea = c->epsrel * 2.0 * M_PI / sqrt(1.0 + 2.0 * M_PI * c->kappa);
  int s = qag(&F, 0.0, brk, ea, c->epsrel, c->win, &w1);
  if (s == GSL_SUCCESS && brk < M_PI) s = qag(&F, brk, M_PI, ea, c->epsrel, c->win, &w2);
  if (s != GSL_SUCCESS && c->status == GSL_SUCCESS) c->status = s;
  return g * (w1 + w2);
}

static es_status hs_check(const es_substrate *m, es_err *err) {
  const char *fn = "es_greens_check";
  if (!(m->sigma > 0) || !isfinite(m->sigma))
    return es_err_set(err, ES_EINVAL, fn, "sigma = %g um must be positive and finite", m->sigma);
  if (!(m->E > 0) || !isfinite(m->E))
    return es_err_set(err, ES_EINVAL, fn, "E = %g kPa must be positive and finite", m->E);
  if (!(m->nu > -1 && m->nu <= 0.5))
    return es_err_set(err, ES_EINVAL, fn, "nu = %g must lie in (-1, 0.5]", m->nu);
  return ES_OK;
}

/* K by adaptive 2-D quadrature of G*S (GSL QAG in polar coordinates around
 * the singularity; split finite ranges up to r + 40σ, where the Gaussian
 * underflows); rtol in [1e-14, 1e-2]. */
static es_status hs_quadrature(const es_substrate *m, double x, double y, double rtol, double K[3],
                               es_err *err) {
  const char *fn = "es_greens_quadrature";
  if (hs_check(m, err) != ES_OK) return es_err_chain(err, fn);
  if (!isfinite(x) || !isfinite(y))
    return es_err_set(err, ES_EINVAL, fn, "point (%g, %g) um is not finite", x, y);
  if (!(rtol >= 1e-14 && rtol <= 1e-2))
    return es_err_set(err, ES_EINVAL, fn, "rtol: %g must lie in [1e-14, 1e-2]", rtol);
  quad_ctx c = {0};
  c.r = hypot(x, y);
  c.phir = atan2(y, x);
  c.sigma = m->sigma;
  /* inner tighter than outer so that its noise stays below; GSL's error
   * estimate never drops below 50 ε ∫|f| (1.1e-14 relative), hence 3e-14 */
  c.epsrel = 0.25 * rtol;
  if (c.epsrel < 3e-14) c.epsrel = 3e-14;
  c.win = gsl_integration_workspace_alloc(200);
  c.wout = gsl_integration_workspace_alloc(200);
  if (!c.win || !c.wout) {
    if (c.win) gsl_integration_workspace_free(c.win);
    if (c.wout) gsl_integration_workspace_free(c.wout);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  double W[3] = {0, 0, 0}, sg = m->sigma, r = c.r;
  /* pieces: the core [max(0, r-12σ), r], [r, r+12σ] first (W0 with a pure
   * relative tolerance), then the tails; all others get an absolute floor
   * relative to the W0 core because Wc, Ws can vanish. */
  double lo = r - 12.0 * sg > 0 ? r - 12.0 * sg : 0.0;
  double piece[4][2] = {{lo, r}, {r, r + 12.0 * sg}, {0.0, lo}, {r + 12.0 * sg, r + 40.0 * sg}};
  int status = GSL_SUCCESS, where = 0;
  double floor_abs = 0.0;
  for (int comp = 0; comp < 3 && status == GSL_SUCCESS; comp++) {
    c.comp = comp;
    gsl_function F = {outer_f, &c};
    for (int k = 0; k < 4 && status == GSL_SUCCESS; k++) {
      double part;
      double ea = comp == 0 && k < 2 ? 0.0 : floor_abs;
      status = qag(&F, piece[k][0], piece[k][1], ea, rtol, c.wout, &part);
      if (status == GSL_SUCCESS && c.status != GSL_SUCCESS) status = c.status, where = 1;
      W[comp] += part;
      if (comp == 0 && k == 1) floor_abs = rtol * 1e-2 * W[0];
    }
  }
  gsl_integration_workspace_free(c.win);
  gsl_integration_workspace_free(c.wout);
  if (status != GSL_SUCCESS)
    return es_err_gsl(err, status, fn, where ? "inner (angle) integral of G*S" : "outer (radius) integral of G*S");
  double pre = (1.0 + m->nu) / (2.0 * M_PI * m->E) / (2.0 * M_PI * sg * sg);
  double iso = pre * (2.0 - m->nu) * W[0];
  K[0] = iso + pre * m->nu * W[1];
  K[1] = pre * m->nu * W[2];
  K[2] = iso - pre * m->nu * W[1];
  return ES_OK;
}

const es_substrate_type es_greens_halfspace = {
    .name = "half-space",
    .check = hs_check,
    .origin = hs_origin,
    .radial = hs_radial,
    .radial_slope = hs_radial_slope,
    .kernel = hs_kernel,
    .project = hs_project,
    .batch = hs_batch,
    .point = hs_point,
    .fourier = hs_fourier,
    .kernel_dd = hs_kernel_dd,
    .mixed_difference = hs_mixed_difference,
    .far_is_sum = 0,
    .dipole = hs_dipole,
    .dipole_error = hs_dipole_error,
    .far_power = hs_far_power,
    .kernel_error = hs_kernel_error,
    .reference = hs_quadrature,
    .reference_cross = es_quad_reference_cross,
    .response = es_substrate_response_elastic,
};

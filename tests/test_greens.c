/* Tests of es_greens, the half-space substrate type: its table is complete,
 * its Fourier compliances give the closed form through the Hankel integral
 * of doc/substrate.md, closed-form K = G*S against an independent adaptive
 * quadrature, the origin value, the far field K -> G with its σ²/r²
 * correction, extreme arguments, isotropy, the fast ĩ0, ĩ1/X against GSL,
 * and the Bessel derivatives and second directional derivatives used by the
 * far-field compliance path. */
#include <complex.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_bessel.h>

#include "es_test.h"
#include "es_greens.h"

static const es_substrate paper = {.type = &es_greens_halfspace, .sigma = 5.0, .nu = 0.49, .E = 1.0,
                                   .h = INFINITY};

static double tensor_norm(const double K[3]) {
  return fmax(fabs(K[0]), fabs(K[2])) + fabs(K[1]);
}

/* Closed form vs quadrature: 24 points from r = 0 to 50σ on the axes, the
 * diagonal and generic directions, for two media. The quadrature runs at
 * rtol = 1e-13 (the inner angle integral at 3e-14, GSL's floor is 50 ε =
 * 1.1e-14); its error estimates are conservative, so an agreement bound of
 * 1e-12 leaves a factor 10 for the closed form's few-ulp Bessel error. */
static void test_quadrature(void **state) {
  (void)state;
  const es_substrate media[2] = {{.type = &es_greens_halfspace, .sigma = 5.0, .nu = 0.49, .E = 1.0},
                                 {.type = &es_greens_halfspace, .sigma = 0.7, .nu = -0.3, .E = 3.0}};
  double worst = 0.0;
  int npts = 0;
  for (int mi = 0; mi < 2; mi++) {
    const es_substrate *m = &media[mi];
    for (int k = 0; k < 12; k++) {
      double r = k == 0 ? 0.0 : 50.0 * m->sigma * pow((double)k / 11.0, 1.5);
      double ang = 0.0;
      switch (k % 4) {
        case 0: ang = 0.0; break;            /* x axis */
        case 1: ang = M_PI / 2; break;       /* y axis */
        case 2: ang = M_PI / 4; break;       /* diagonal */
        default: ang = 0.3 + 0.77 * k; break; /* generic */
      }
      double x = r * cos(ang), y = r * sin(ang), K[3], Q[3];
      es_substrate_kernel(m, x, y, K);
      ES_ASSERT_OK(es_substrate_reference(m, x, y, 1e-13, Q, NULL));
      double s = tensor_norm(K);
      for (int c = 0; c < 3; c++) {
        double e = fabs(Q[c] - K[c]) / s;
        if (e > worst) worst = e;
        ES_ASSERT_ABS(Q[c] / s, K[c] / s, 1e-12);
      }
      npts++;
    }
  }
  ES_LOG("closed form vs quadrature: %d points, max |dK|/|K| = %.3g", npts, worst);
}

static void test_origin(void **state) {
  (void)state;
  const es_substrate media[3] = {{.type = &es_greens_halfspace, .sigma = 5.0, .nu = 0.49, .E = 1.0},
                                 {.type = &es_greens_halfspace, .sigma = 1e-3, .nu = 0.0, .E = 7.0},
                                 {.type = &es_greens_halfspace, .sigma = 1e3, .nu = -0.9, .E = 0.01}};
  for (int i = 0; i < 3; i++) {
    const es_substrate *m = &media[i];
    double want = (1 + m->nu) * (2 - m->nu) / (2 * sqrt(2 * M_PI) * m->E * m->sigma);
    double K[3], kpar, kperp;
    es_substrate_kernel(m, 0.0, 0.0, K);
    es_substrate_radial(m, 0.0, &kpar, &kperp);
    /* a handful of roundings in the prefactor: 4 ulps */
    ES_ASSERT_REL(es_substrate_origin(m), want, 4 * ES_EPS);
    ES_ASSERT_REL(K[0], want, 4 * ES_EPS);
    ES_ASSERT_REL(K[2], want, 4 * ES_EPS);
    ES_ASSERT_ABS(K[1], 0.0, 0.0);
    ES_ASSERT_REL(kpar, want, 4 * ES_EPS);
    ES_ASSERT_REL(kperp, want, 4 * ES_EPS);
    /* tiny r: continuous, no 0/0 (series branch of ĩ1/X) */
    double a[2] = {1, 0}, b[2] = {0, 1};
    double t = 1e-9 * m->sigma;
    ES_ASSERT_REL(es_substrate_project(m, t, t, a, a), want, 1e-15);
    ES_ASSERT_ABS(es_substrate_project(m, t, t, a, b) / want, 0.0, 1e-15);
  }
}

/* Far field. ĩ0 ~ g(1 + 1/8X), ĩ1 ~ g(1 - 3/8X) give
 *   Kperp/Gperp - 1 = (1+ν)/(2(1-ν)) σ²/r² + O(σ⁴/r⁴),
 *   Kpar/Gpar  - 1 = (1-2ν)/2      σ²/r² + O(σ⁴/r⁴).
 * The scaled deviation must approach these coefficients with an error that
 * itself falls like σ²/r² (factor ~100 per decade of r). */
static void test_far_field(void **state) {
  (void)state;
  const es_substrate media[2] = {{.type = &es_greens_halfspace, .sigma = 5.0, .nu = 0.49, .E = 1.0},
                                 {.type = &es_greens_halfspace, .sigma = 2.0, .nu = 0.2, .E = 1.5}};
  for (int i = 0; i < 2; i++) {
    const es_substrate *m = &media[i];
    double nu = m->nu;
    double cperp = (1 + nu) / (2 * (1 - nu)), cpar = (1 - 2 * nu) / 2;
    double prev_e = 0;
    for (int k = 0; k < 3; k++) {
      double r = m->sigma * 30.0 * pow(10.0, k), G[3], kpar, kperp;
      es_substrate_point(m, r, 0.0, G);
      es_substrate_radial(m, r, &kpar, &kperp);
      double s2 = m->sigma * m->sigma / (r * r);
      double dperp = (kperp / G[2] - 1) / s2, dpar = (kpar / G[0] - 1) / s2;
      ES_LOG("nu=%g r/sigma=%g: (Kperp/Gperp-1) r^2/s^2 = %.10f (-> %.10f), "
             "(Kpar/Gpar-1) r^2/s^2 = %.10f (-> %.10f)",
             nu, r / m->sigma, dperp, cperp, dpar, cpar);
      /* the next order is O(σ²/r²) relative to the coefficient scale 1;
       * the last point (r = 3000σ) is limited by rounding: ε/s2 ~ 2e-9 */
      double e = fabs(dperp - cperp) + fabs(dpar - cpar);
      ES_ASSERT_ABS(e, 0.0, 5.0 * s2 + 1e-8);
      if (k == 1) ES_ASSERT_REL(prev_e / e, 100.0, 0.1); /* the O(σ⁴/r⁴) scaling */
      prev_e = e;
    }
  }
}

/* σ from 1e-3 to 1e3, r up to 1e7: finite, positive, K <= K(0), and K ≈ G
 * once r >> σ (relative σ²/r² deviation). */
static void test_extreme(void **state) {
  (void)state;
  for (double sigma = 1e-3; sigma <= 1e3 * 1.0001; sigma *= 10.0) {
    es_substrate m = {.type = &es_greens_halfspace, .sigma = sigma, .nu = 0.49, .E = 1.0};
    double k0 = es_substrate_origin(&m);
    for (double r = 0.0; r <= 1e7 * 1.0001; r = r == 0 ? 1e-6 : r * 10.0) {
      double kpar, kperp, K[3];
      es_substrate_radial(&m, r, &kpar, &kperp);
      es_substrate_kernel(&m, r * 0.6, r * 0.8, K);
      assert_true(isfinite(kpar) && isfinite(kperp) && kpar > 0 && kperp > 0);
      assert_true(kpar <= k0 * (1 + 4 * ES_EPS) && kperp <= k0 * (1 + 4 * ES_EPS));
      for (int c = 0; c < 3; c++) assert_true(isfinite(K[c]));
      double f[6];
      es_greens_bessel_derivs(r * r / (4 * sigma * sigma), f);
      for (int c = 0; c < 6; c++) assert_true(isfinite(f[c]) && f[c] >= 0);
      if (r > 1e3 * sigma) {
        double G[3];
        es_substrate_point(&m, r, 0.0, G);
        double s2 = sigma * sigma / (r * r);
        ES_ASSERT_REL(kperp, G[2], 2 * s2 + 1e-15);
        ES_ASSERT_REL(kpar, G[0], 2 * s2 + 1e-15);
      }
    }
  }
}

/* Rotating the point by α rotates the tensor: K(R p) = R K(p) Rᵀ; the
 * projection agrees with the tensor. */
static void test_isotropy(void **state) {
  (void)state;
  const es_substrate *m = &paper;
  double p[2] = {7.3, 2.9}, K[3];
  es_substrate_kernel(m, p[0], p[1], K);
  for (int k = 1; k < 12; k++) {
    double al = 0.53 * k, c = cos(al), s = sin(al), Kr[3];
    es_substrate_kernel(m, c * p[0] - s * p[1], s * p[0] + c * p[1], Kr);
    /* R K Rᵀ */
    double xx = c * c * K[0] - 2 * c * s * K[1] + s * s * K[2];
    double xy = c * s * (K[0] - K[2]) + (c * c - s * s) * K[1];
    double yy = s * s * K[0] + 2 * c * s * K[1] + c * c * K[2];
    double n = tensor_norm(K);
    /* rotated point differs by rounding: a few ulps of the norm */
    ES_ASSERT_ABS(Kr[0] / n, xx / n, 16 * ES_EPS);
    ES_ASSERT_ABS(Kr[1] / n, xy / n, 16 * ES_EPS);
    ES_ASSERT_ABS(Kr[2] / n, yy / n, 16 * ES_EPS);
    double a[2] = {cos(0.2 * k), sin(0.2 * k)}, b[2] = {cos(1 - 0.3 * k), sin(1 - 0.3 * k)};
    double want = a[0] * (Kr[0] * b[0] + Kr[1] * b[1]) + a[1] * (Kr[1] * b[0] + Kr[2] * b[1]);
    ES_ASSERT_ABS(es_substrate_project(m, c * p[0] - s * p[1], s * p[0] + c * p[1], a, b) / n,
                  want / n, 8 * ES_EPS);
  }
  /* the radial split */
  double kpar, kperp, r = hypot(p[0], p[1]);
  es_substrate_radial(m, r, &kpar, &kperp);
  double rh[2] = {p[0] / r, p[1] / r}, t[2] = {-rh[1], rh[0]};
  ES_ASSERT_REL(es_substrate_project(m, p[0], p[1], rh, rh), kpar, 8 * ES_EPS);
  ES_ASSERT_REL(es_substrate_project(m, p[0], p[1], t, t), kperp, 8 * ES_EPS);
  ES_ASSERT_ABS(es_substrate_project(m, p[0], p[1], rh, t) / kpar, 0.0, 8 * ES_EPS);
}

/* The six Bessel functions: f0 and X f3 against GSL's ĩ0, ĩ1 (no
 * cancellation, a few ulps); f1 = ĩ0 - ĩ1 against GSL where the difference
 * is benign (X <= 1, loss < 1 digit); both branches meet at X = 25; the
 * derivative chain f0' = -f1, f1' = -f2, f3' = -f4, f4' = -f5 by Richardson-
 * extrapolated central differences. */
static void test_bessel_derivs(void **state) {
  (void)state;
  const double Xs[] = {0.0, 1e-8, 1e-3, 0.1, 0.7, 1.0, 3.0, 8.0, 15.0, 24.5,
                       25.5, 40.0, 100.0, 1e3, 1e5, 1e9, 1e15};
  double worst = 0;
  for (size_t i = 0; i < sizeof Xs / sizeof Xs[0]; i++) {
    double X = Xs[i], f[6];
    es_greens_bessel_derivs(X, f);
    double i0 = gsl_sf_bessel_I0_scaled(X), i1 = gsl_sf_bessel_I1_scaled(X);
    /* GSL 2.7 returns ĩ1 = X/2 (no e^{-X}) below X = 2√(2ε): off by X */
    if (X < 5e-8) i1 = 0.5 * X * exp(-X);
    ES_ASSERT_REL(f[0], i0, 8 * ES_EPS);
    if (X > 0) ES_ASSERT_REL(X * f[3], i1, 8 * ES_EPS);
    if (X <= 1) ES_ASSERT_REL(f[1], i0 - i1, 16 * ES_EPS);
    worst = fmax(worst, es_test_relerr(f[0], i0));
    if (X < 1e-2 || X > 1e6) continue;
    for (int q = 0; q < 5; q++) {
      if (q == 2) continue; /* f2 -> f3 is not a derivative pair */
      double h = 1e-3 * fmax(X, 0.1), fp[6], fm[6], fp2[6], fm2[6];
      es_greens_bessel_derivs(X + h, fp);
      es_greens_bessel_derivs(X - h, fm);
      es_greens_bessel_derivs(X + h / 2, fp2);
      es_greens_bessel_derivs(X - h / 2, fm2);
      double d1 = (fp[q] - fm[q]) / (2 * h), d2 = (fp2[q] - fm2[q]) / h;
      double d = (4 * d2 - d1) / 3; /* O(h⁴) */
      /* truncation ~ (h/X)⁴ ~ 1e-12, rounding ~ ε/(h/X) ~ 1e-13 */
      ES_ASSERT_REL(-d, f[q + 1], 1e-9);
    }
  }
  /* branch meeting point */
  double a[6], b[6];
  es_greens_bessel_derivs(25.0 * (1 - 4 * ES_EPS), a);
  es_greens_bessel_derivs(25.0, b);
  for (int q = 0; q < 6; q++) ES_ASSERT_REL(a[q], b[q], 1e-14);
  ES_LOG("bessel derivs: max rel |f0 - gsl I0_scaled| = %.3g; at X = 25 the trapezoid and "
         "asymptotic branches agree to %.3g (f2), %.3g (f5)",
         worst, es_test_relerr(a[2], b[2]), es_test_relerr(a[5], b[5]));
}

/* (a·∇)(b·∇)(a·K·b) closed form vs mixed central differences of
 * es_substrate_project, Richardson-extrapolated. */
static void test_kernel_dd(void **state) {
  (void)state;
  const es_substrate media[3] = {{.type = &es_greens_halfspace, .sigma = 5.0, .nu = 0.49, .E = 1.0},
                                 {.type = &es_greens_halfspace, .sigma = 1.0, .nu = 0.1, .E = 2.0},
                                 {.type = &es_greens_halfspace, .sigma = 30.0, .nu = -0.5, .E = 1.0}};
  double worst = 0;
  for (int mi = 0; mi < 3; mi++) {
    const es_substrate *m = &media[mi];
    for (int k = 0; k < 10; k++) {
      double r = m->sigma * (0.05 + 4.0 * k), ang = 0.4 + 1.3 * k;
      double x = r * cos(ang), y = r * sin(ang);
      double a[2] = {cos(0.7 * k), sin(0.7 * k)}, b[2] = {cos(2.1 - 0.4 * k), sin(2.1 - 0.4 * k)};
      double h = 1e-2 * fmin(m->sigma, r + m->sigma), d[2];
      for (int lev = 0; lev < 2; lev++, h /= 2) {
        double v = 0;
        for (int s = -1; s <= 1; s += 2)
          for (int t = -1; t <= 1; t += 2)
            v += s * t * es_substrate_project(m, x + h * (s * a[0] + t * b[0]),
                                                  y + h * (s * a[1] + t * b[1]), a, b);
        d[lev] = v / (4 * h * h);
      }
      double fd = (4 * d[1] - d[0]) / 3;
      double dd = es_substrate_kernel_dd(m, x, y, a, b);
      /* scale of the second derivatives: K(0)/σ² */
      double sc = es_substrate_origin(m) / (m->sigma * m->sigma);
      double e = fabs(fd - dd) / sc;
      if (e > worst) worst = e;
      /* truncation (h/σ)⁴ ~ 1e-8, rounding ε/(h/σ)² ~ 1e-11 */
      ES_ASSERT_ABS(fd / sc, dd / sc, 1e-7);
    }
  }
  ES_LOG("second directional derivatives vs finite differences: max error %.3g of K(0)/sigma^2",
         worst);
}

/* Mixed second difference by Gauss-Legendre against the plain four-term sum
 * where the latter is still accurate (|d| ~ 4 (ha + hb): loses ~2 digits). */
static void test_mixed_difference(void **state) {
  (void)state;
  const es_substrate *m = &paper;
  double a[2] = {cos(0.3), sin(0.3)}, b[2] = {cos(1.9), sin(1.9)};
  double ha = 10, hb = 11;
  for (int k = 0; k < 4; k++) {
    double dx = -84.0 - 10 * k, dy = 5.0 * k, direct = 0, mag = 0;
    for (int s = -1; s <= 1; s += 2)
      for (int t = -1; t <= 1; t += 2) {
        double v = es_substrate_project(m, dx + s * ha * a[0] + t * hb * b[0],
                                            dy + s * ha * a[1] + t * hb * b[1], a, b);
        direct += s * t * v;
        mag += fabs(v);
      }
    double gl = es_substrate_mixed_difference(m, dx, dy, a, ha, b, hb);
    /* the four-term sum is good to its rounding: ~1 ulp per term plus three
     * additions, bounded by 8ε Σ|terms| */
    ES_ASSERT_ABS(gl / mag, direct / mag, 8 * ES_EPS);
    ES_LOG("mixed difference at |d| = %.0f: GL vs four-term sum %.3g relative (sum's "
           "rounding bound %.3g)",
           hypot(dx, dy), es_test_relerr(gl, direct), 8 * ES_EPS * mag / fabs(direct));
  }
}

/* The hot-path ĩ0, j (Taylor tables + asymptotic series) against GSL's
 * ĩ0, ĩ1 (GSL itself is good to ~3 ulps here, so 6ε) and against the
 * independent integral forms of es_greens_bessel_derivs (8ε), on 20000
 * random X in [0, 64) and a log sweep to 1e15; continuous across the table
 * intervals and the switch to the series at X = 64; NaN and ∞ handled. */
/* The batched pair is the one-by-one pair bit for bit (same operations in
 * the same order per value), for every batch length 1..30 (chunks of the
 * vector width and their remainders), both branches (table X < 64 and
 * series), the table-interval edges, 0, NaN and ∞ mixed in one batch. */
static void test_bessel_batch_bitwise(void **state) {
  (void)state;
  uint64_t st = 11;
  double X[30], b0[30], bj[30];
  long checked = 0;
  for (int trial = 0; trial < 400; trial++) {
    int n = 1 + trial % 30;
    for (int q = 0; q < n; q++) {
      st = st * 6364136223846793005ull + 1442695040888963407ull;
      double u = (double)(st >> 11) / 9007199254740992.0;
      int kind = (int)(st >> 3) % 8;
      X[q] = kind < 4   ? 80.0 * u                          /* both branches */
             : kind == 4 ? 0.5 * (int)(128 * u)              /* interval edges */
             : kind == 5 ? nextafter(64.0, kind == 5 && u < 0.5 ? 0.0 : 100.0)
             : kind == 6 ? 64.0 * pow(10.0, 10 * u)          /* deep series */
                         : (u < 0.25 ? 0.0 : u < 0.5 ? NAN : u < 0.75 ? INFINITY : 1e-300);
    }
    es_greens_bessel_i0_j_batch(n, X, b0, bj);
    for (int q = 0; q < n; q++) {
      double i0, j;
      es_greens_bessel_i0_j(X[q], &i0, &j);
      if (isnan(i0)) {
        assert_true(isnan(b0[q]) && isnan(bj[q]));
      } else {
        assert_memory_equal(&b0[q], &i0, sizeof i0);
        assert_memory_equal(&bj[q], &j, sizeof j);
      }
      checked++;
    }
  }
  ES_LOG("batched i0, j: %ld values bit for bit equal to one-by-one", checked);
}

static void test_fast_bessel(void **state) {
  (void)state;
  uint64_t st = 7;
  double wg = 0, wd = 0;
  for (int i = 0; i < 24000; i++) {
    double X;
    if (i < 20000) {
      st = st * 6364136223846793005ull + 1442695040888963407ull;
      X = 64.0 * (double)(st >> 11) / 9007199254740992.0;
    } else {
      X = 64.0 * pow(10.0, (i - 20000) * 14.0 / 4000);
    }
    double i0, j, f[6];
    es_greens_bessel_i0_j(X, &i0, &j);
    double g0 = gsl_sf_bessel_I0_scaled(X);
    double g1 = X < 1e-3 ? 0.5 * exp(-X) * (1 + X * X / 8 + X * X * X * X / 192)
                         : gsl_sf_bessel_I1_scaled(X) / X;
    ES_ASSERT_REL(i0, g0, 6 * ES_EPS);
    ES_ASSERT_REL(j, g1, 6 * ES_EPS);
    wg = fmax(wg, fmax(es_test_relerr(i0, g0), es_test_relerr(j, g1)));
    if (i % 10 == 0) {
      es_greens_bessel_derivs(X, f);
      ES_ASSERT_REL(i0, f[0], 8 * ES_EPS);
      ES_ASSERT_REL(j, f[3], 8 * ES_EPS);
      wd = fmax(wd, fmax(es_test_relerr(i0, f[0]), es_test_relerr(j, f[3])));
    }
  }
  for (int k = 1; k <= 128; k++) {
    double X = 0.5 * k, a0, a1, b0, b1;
    es_greens_bessel_i0_j(nextafter(X, 0.0), &a0, &a1);
    es_greens_bessel_i0_j(X, &b0, &b1);
    ES_ASSERT_REL(a0, b0, 4 * ES_EPS);
    ES_ASSERT_REL(a1, b1, 4 * ES_EPS);
  }
  double i0, j;
  es_greens_bessel_i0_j(NAN, &i0, &j);
  assert_true(isnan(i0) && isnan(j));
  es_greens_bessel_i0_j(INFINITY, &i0, &j);
  assert_true(i0 == 0 && j == 0);
  es_greens_bessel_i0_j(0.0, &i0, &j);
  ES_ASSERT_REL(i0, 1.0, ES_EPS);
  ES_ASSERT_REL(j, 0.5, ES_EPS);
  ES_LOG("fast i0, i1/X: max rel. difference %.3g to GSL, %.3g to the integral forms", wg, wd);
}

/* The radial table of bin/greens -o: r_k = rmax (k/(n-1))², K and G from
 * their closed forms, and the check bin/greens --quad-check runs on its 241
 * radii, here on 31 of them over the same 0 .. 100σ at bin/greens' default
 * rtol 1e-12: closed form and quadrature agree to 1e-11 (the e2e bound;
 * measured ~3e-15). Without quad_rel the same table, no quadrature. */
static void test_tabulate(void **state) {
  (void)state;
  const es_substrate *m = &paper;
  enum { N = 31 };
  double r[N], kpar[N], kperp[N], gpar[N], gperp[N], q[N];
  double r2[N], kpar2[N], kperp2[N], gpar2[N], gperp2[N];
  double rmax = 100.0 * m->sigma;
  ES_ASSERT_OK(es_substrate_tabulate(m, N, rmax, 1e-12, r, kpar, kperp, gpar, gperp, q, NULL));
  ES_ASSERT_OK(es_substrate_tabulate(m, N, rmax, 1e-12, r2, kpar2, kperp2, gpar2, gperp2, NULL, NULL));
  double worst = 0.0;
  for (int k = 0; k < N; k++) {
    double t = (double)k / (N - 1), K[3];
    ES_ASSERT_REL(r[k], rmax * t * t, 0);
    es_substrate_kernel(m, r[k], 0.0, K);
    /* the radial form sums the same terms in another order: a few ulps */
    ES_ASSERT_REL(kpar[k], K[0], 4 * ES_EPS);
    ES_ASSERT_REL(kperp[k], K[2], 4 * ES_EPS);
    assert_true(q[k] >= 0 && q[k] < 1e-11);
    if (q[k] > worst) worst = q[k];
    assert_true(r2[k] == r[k] && kpar2[k] == kpar[k] && kperp2[k] == kperp[k]);
    if (k > 0) assert_true(gpar2[k] == gpar[k] && gperp2[k] == gperp[k]);
  }
  ES_LOG("table of %d radii to 100 sigma: max |closed - quadrature| = %.3g", N, worst);
  es_err err;
  assert_int_equal(es_substrate_tabulate(m, 1, rmax, 1e-12, r, kpar, kperp, gpar, gperp, q, &err),
                   ES_EINVAL);
}

/* 2·10⁶ points along a line (X = r²/4σ² from 5.7 to 17.7, the Taylor
 * tables; test_speed_equiv covers the other branch): the scalar kernel and
 * the batched one (es_substrate_project_n, what the state maps use)
 * give the same sum bit for bit. The time per scalar call is
 * logged for the report (paper/lognumbers.sh); make bench measures speed. */
static void test_kernel_line_batch(void **state) {
  (void)state;
  const es_substrate *m = &paper;
  double a[2] = {1, 0}, b[2] = {0.6, 0.8}, s = 0, sb = 0;
  enum { N = 2000000, CHUNK = 1000 };
  double t0 = es_test_now();
  for (int i = 0; i < N; i++) s += es_substrate_project(m, 20.0 + 1e-5 * i, 13.0, a, b);
  double t1 = es_test_now();
  ES_LOG("es_substrate_project: %.1f ns per call (checksum %.17g)", (t1 - t0) / N * 1e9, s);
  static double x[CHUNK], y[CHUNK], v[CHUNK];
  for (int c = 0; c < N; c += CHUNK) {
    for (int k = 0; k < CHUNK; k++) x[k] = 20.0 + 1e-5 * (c + k), y[k] = 13.0;
    es_substrate_project_n(m, CHUNK, x, y, a, b, v);
    for (int k = 0; k < CHUNK; k++) sb += v[k];
  }
  assert_true(isfinite(s) && s != 0);
  assert_true(sb == s);
}

/* Every entry of the table is filled; the elastic response is 1; the check
 * names the parameter; es_substrate_equal sees every parameter. */
static void test_type_table(void **state) {
  (void)state;
  const es_substrate_type *t = &es_greens_halfspace;
  assert_string_equal(t->name, "half-space");
  void (*const fn[])(void) = {
      (void (*)(void))t->check,       (void (*)(void))t->origin,    (void (*)(void))t->radial,
      (void (*)(void))t->batch,       (void (*)(void))t->radial_slope,
      (void (*)(void))t->kernel,      (void (*)(void))t->project,
      (void (*)(void))t->point,       (void (*)(void))t->fourier,   (void (*)(void))t->kernel_dd,
      (void (*)(void))t->mixed_difference, (void (*)(void))t->dipole,
      (void (*)(void))t->dipole_error, (void (*)(void))t->far_power,
      (void (*)(void))t->kernel_error, (void (*)(void))t->reference,
      (void (*)(void))t->reference_cross, (void (*)(void))t->response};
  for (size_t i = 0; i < sizeof fn / sizeof fn[0]; i++) assert_non_null(fn[i]);
  for (double w = 0; w < 100; w = 3 * w + 0.1) {
    double complex r = es_substrate_response(&paper, w);
    assert_true(creal(r) == 1.0 && cimag(r) == 0.0);
  }
  es_err err;
  ES_ASSERT_OK(es_substrate_check(&paper, &err));
  es_substrate bad = paper;
  bad.nu = 0.6;
  assert_int_equal(es_substrate_check(&bad, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "nu = 0.6"));
  bad = paper;
  bad.sigma = 0;
  assert_int_equal(es_substrate_check(&bad, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "sigma"));
  bad = paper;
  bad.E = -1;
  assert_int_equal(es_substrate_check(&bad, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "E = -1"));
  bad.type = NULL;
  assert_int_equal(es_substrate_check(&bad, &err), ES_EINVAL);
  es_substrate a;
  es_substrate_init(&a, &es_greens_halfspace, 5.0, 0.49, 1.0);
  assert_true(es_substrate_equal(&a, &paper));
  assert_int_equal(es_substrate_far_power(&a), 3);
  assert_true(es_substrate_kernel_error(&a) == 0.0 && !t->far_is_sum);
  for (int k = 0; k < 6; k++) {
    es_substrate b = a;
    if (k == 0) b.sigma = nextafter(b.sigma, 1e9);
    if (k == 1) b.nu = nextafter(b.nu, 1e9);
    if (k == 2) b.E = nextafter(b.E, 1e9);
    if (k == 3) b.state = &a;
    if (k == 4) b.h = 1e300;
    if (k == 5) b.base = 1;
    assert_false(es_substrate_equal(&a, &b));
  }
}

/* The Fourier convention of doc/substrate.md: K's radial parts from g_L,
 * g_T by the Hankel integrals equal the closed form. The quadrature (GSL
 * QAG, rtol 1e-12 of K(0)) resolves the J0, J2 oscillations up to where the
 * Gaussian is 1e-20; the bound 1e-10 relative to K(r) (r <= 40σ, where K
 * has fallen to ~K(0)/20) leaves a factor of ~10 over the quadrature's
 * own error estimate there. g_L, g_T themselves: the Boussinesq-Cerruti
 * values 2(1+ν)(1-ν)/(E q), 2(1+ν)/(E q). */
static void test_fourier(void **state) {
  (void)state;
  const es_substrate media[3] = {{.type = &es_greens_halfspace, .sigma = 5.0, .nu = 0.49, .E = 1.0},
                                 {.type = &es_greens_halfspace, .sigma = 0.7, .nu = -0.3, .E = 3.0},
                                 {.type = &es_greens_halfspace, .sigma = 30.0, .nu = 0.0, .E = 0.2}};
  double worst = 0;
  int n = 0;
  for (int mi = 0; mi < 3; mi++) {
    const es_substrate *m = &media[mi];
    for (double q = 1e-3; q < 1e3; q *= 7.3) {
      double gL, gT;
      es_substrate_fourier(m, q, &gL, &gT);
      ES_ASSERT_REL(gT, 2 * (1 + m->nu) / (m->E * q), 2 * ES_EPS);
      ES_ASSERT_REL(gL, (1 - m->nu) * 2 * (1 + m->nu) / (m->E * q), 4 * ES_EPS);
    }
    for (int k = 0; k <= 12; k++) {
      double r = m->sigma * (k < 4 ? 0.25 * k : 40.0 * (k - 3) / 9), kp, kt, qp, qt, ae;
      es_substrate_radial(m, r, &kp, &kt);
      ES_ASSERT_OK(es_substrate_hankel(m, r, 1e-12, &qp, &qt, &ae, NULL));
      double e = fmax(fabs(qp - kp) / fabs(kp), fabs(qt - kt) / fabs(kt));
      assert_true(e <= 1e-10);
      assert_true(ae <= 1e-11 * es_substrate_origin(m));
      worst = fmax(worst, e);
      n++;
    }
  }
  es_err err;
  double a, b;
  assert_int_equal(es_substrate_hankel(&paper, -1, 1e-10, &a, &b, NULL, &err), ES_EINVAL);
  assert_int_equal(es_substrate_hankel(&paper, 1, 1e-15, &a, &b, NULL, &err), ES_EINVAL);
  ES_LOG("%d radii, 3 media: Hankel integral of g_L, g_T vs closed-form K, max rel diff %.2g", n,
         worst);
}

/* The batch gives the bits of radial and project: radial values alone for
 * block lengths 1..20 (4- and 8-lane blocks; both branches of the Bessel
 * tables and the gathered mixture), and mixed batches whose 512-value
 * chunks split the radial or the projected part. */
static void test_radial_batch_bits(void **state) {
  (void)state;
  enum { N = 700 };
  static double r[N], kp[N], kt[N], x[N], y[N], v[N];
  double a[2] = {cos(0.4), sin(0.4)}, b[2] = {cos(2.1), sin(2.1)};
  for (int i = 0; i < N; i++) {
    r[i] = 130.0 * ((i * 37) % N) / (N - 1);
    x[i] = r[i] * cos(0.71 * i);
    y[i] = r[i] * sin(0.71 * i);
  }
  for (int len = 1; len <= 20; len++)
    for (int i0 = 0; i0 + len <= 211; i0 += len) {
      es_substrate_radial_n(&paper, len, r + i0, kp + i0, kt + i0);
      for (int i = i0; i < i0 + len; i++) {
        double p, q;
        es_substrate_radial(&paper, r[i], &p, &q);
        assert_true(p == kp[i] && q == kt[i]);
      }
    }
  int split[3][2] = {{300, 400}, {600, 100}, {2, 5}};
  for (int c = 0; c < 3; c++) {
    int nr = split[c][0], np = split[c][1];
    es_substrate_batch(&paper, nr, r, kp, kt, np, x + nr, y + nr, a, b, v);
    for (int i = 0; i < nr; i++) {
      double p, q;
      es_substrate_radial(&paper, r[i], &p, &q);
      assert_true(p == kp[i] && q == kt[i]);
    }
    for (int i = 0; i < np; i++)
      assert_true(v[i] == es_substrate_project(&paper, x[nr + i], y[nr + i], a, b));
  }
}

ES_TEST_MAIN(es_test_setup_init, NULL, test_type_table, test_fourier, test_radial_batch_bits, test_quadrature, test_origin, test_far_field, test_extreme,
             test_isotropy, test_bessel_derivs, test_kernel_dd, test_mixed_difference,
             test_fast_bessel, test_bessel_batch_bitwise, test_kernel_line_batch, test_tabulate)

/* Tests of es_compliance: reciprocity, in-plane isotropy of the self part,
 * the far-field formula and its (l/d)² approach, the far path against an
 * independent quadruple-precision four-term sum (d/l from 5 to 1e7), the
 * continuity of the automatic switch, the inverse and the force split, the
 * paper's self-response coefficient and the pole-span factor. (Speed:
 * make bench.) */
#include <gsl/gsl_errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "es_test.h"
#include "es_compliance.h"
#include "es_greens.h"
#include "es_quad.h"
#include "es_params.h"

/* fixed-seed LCG (Knuth's MMIX constants): reproducible geometries */
static uint64_t lcg_state = 12345u;
static double lcg_uniform(void) {
  lcg_state = lcg_state * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(lcg_state >> 11) * (1.0 / 9007199254740992.0);
}

static es_pair paper_pair(double theta1, double theta2, double d_over_l) {
  es_params p;
  es_params_default(&p);
  es_pair g;
  es_params_pair(&g, &p);
  es_compliance_pair_set(&g, theta1, theta2, d_over_l * p.l);
  return g;
}

/* ---- tests ------------------------------------------------------------ */

/* The quad reference itself: its ĩ0, ĩ1 agree with the double closed form
 * (GSL) to a few ulps of double on both branches. */
static void test_quad_reference_sane(void **state) {
  (void)state;
  const double Xs[] = {0.0, 0.3, 5.0, 39.0, 59.0, 61.0, 400.0, 1e9};
  for (size_t i = 0; i < sizeof Xs / sizeof Xs[0]; i++) {
    double i0, j;
    double f[6];
    es_quad_bessel_i0_j(Xs[i], &i0, &j);
    es_greens_bessel_derivs(Xs[i], f);
    ES_ASSERT_REL((double)i0, f[0], 8 * ES_EPS);
    ES_ASSERT_REL((double)j, f[3], 8 * ES_EPS);
  }
  /* and the quad sum reproduces the double four-term sum (d/l = 2) to the
   * latter's rounding, 8ε Σ|terms| (~1 ulp per term, three additions) */
  es_pair g = paper_pair(0.4, 2.0, 2.0);
  double mag = 0;
  for (int s = -1; s <= 1; s += 2)
    for (int t = -1; t <= 1; t += 2)
      mag += fabs(es_substrate_project(&g.medium, -g.d + s * 10.25 * g.e1[0] - t * 9.5 * g.e2[0],
                                           s * 10.25 * g.e1[1] - t * 9.5 * g.e2[1], g.e1, g.e2));
  ES_ASSERT_ABS(es_compliance_cross_direct(&g, 0.5, -1.0) / mag, es_quad_cross(&g, 0.5, -1.0) / mag,
                8 * ES_EPS);
}

/* M12 = M21 (direct sums: to their rounding level 16ε Σ|terms|, which is
 * not 1e-14 of M12 when M12 is small for the angles or d/l is large; far
 * path: 1e-14 relative): the M21 sum Σ s t e2·K(r2^s - r1^t)·e1 written out from the
 * definition (other points, other order) and, for the far path, the pair with
 * the cells exchanged (θ1 <-> θ2, d -> -d, X1 <-> X2). */
static void test_reciprocity(void **state) {
  (void)state;
  double worst = 0, worst_far = 0, worst_abs = 0;
  for (int n = 0; n < 200; n++) {
    double t1 = 2 * M_PI * lcg_uniform(), t2 = 2 * M_PI * lcg_uniform();
    double dl = 2 + 6 * lcg_uniform(), X1 = 10 * (lcg_uniform() - 0.5), X2 = 10 * (lcg_uniform() - 0.5);
    es_pair g = paper_pair(t1, t2, dl);
    double a1 = 0.5 * (g.l + X1), a2 = 0.5 * (g.l + X2), m21 = 0, mag = 0;
    for (int s = -1; s <= 1; s += 2)
      for (int t = -1; t <= 1; t += 2) {
        double x = g.d + s * a2 * g.e2[0] - t * a1 * g.e1[0];
        double y = s * a2 * g.e2[1] - t * a1 * g.e1[1];
        double v = es_substrate_project(&g.medium, x, y, g.e2, g.e1);
        m21 += s * t * v;
        mag += fabs(v);
      }
    double m12 = es_compliance_cross_direct(&g, X1, X2);
    /* both four-term sums carry the rounding of their terms (~1 ulp each
     * plus three additions: 8ε Σ|terms| each), which relative to M12 grows
     * like (d/l)²: bound the difference by 16ε Σ|terms| */
    worst = fmax(worst, es_test_relerr(m21, m12));
    worst_abs = fmax(worst_abs, fabs(m12 - m21) / mag);
    ES_ASSERT_ABS(m12 / mag, m21 / mag, 16 * ES_EPS);
    es_pair h = g;
    es_compliance_pair_set(&g, t1, t2, g.d * 5.0 / 2.0); /* far-path regime */
    es_compliance_pair_set(&h, t2, t1, -g.d);
    double f12 = es_compliance_cross_far(&g, X1, X2), f21 = es_compliance_cross_far(&h, X2, X1);
    worst_far = fmax(worst_far, es_test_relerr(f21, f12));
    ES_ASSERT_REL(f21, f12, 1e-14);
    double M[4];
    es_compliance_matrix(&g, X1, X2, M);
    ES_ASSERT_ABS(M[1], M[2], 0.0);
  }
  ES_LOG("reciprocity, 200 geometries: max |M12 - M21|/|M12| = %.3g (direct, d/l in [2, 8]; "
         "%.2f eps of the sum of |terms|), %.3g (far path, d/l in [5, 20])",
         worst, worst_abs / ES_EPS, worst_far);
}

/* M_ii from the definition Σ s t e·K(r^s - r^t)·e at many orientations equals
 * es_compliance_self (which uses the radial Kpar only): in-plane isotropy. */
static void test_self_isotropy(void **state) {
  (void)state;
  es_pair g = paper_pair(0, 0, 2);
  for (int k = 0; k < 16; k++) {
    double th = 0.41 * k, e[2] = {cos(th), sin(th)}, X = -6.0 + k;
    double L = g.l + X;
    double def = 2 * es_substrate_project(&g.medium, 0, 0, e, e) -
                 es_substrate_project(&g.medium, L * e[0], L * e[1], e, e) -
                 es_substrate_project(&g.medium, -L * e[0], -L * e[1], e, e);
    ES_ASSERT_REL(def, es_compliance_self(&g, X), 16 * ES_EPS);
    es_compliance_pair_set(&g, th, 2.0 - th, 2.0 * g.l);
    double M[4];
    es_compliance_matrix(&g, X, X, M);
    ES_ASSERT_ABS(M[0], M[3], 0.0);
  }
}

/* M12 -> the point-dipole formula (doc/model.md §5) with relative error falling like (l/d)²:
 * the error ratio between successive doublings of d approaches 4. */
static void test_far_formula(void **state) {
  (void)state;
  const double ang[4][2] = {{M_PI / 2, M_PI / 2}, {0, 0}, {M_PI / 2, 0}, {0.3, 1.1}};
  const char *name[4] = {"A", "B", "C", "generic"};
  for (int a = 0; a < 4; a++) {
    double prev = 0;
    for (int k = 0; k < 8; k++) {
      double dl = 10.0 * pow(2.0, k);
      es_pair g = paper_pair(ang[a][0], ang[a][1], dl);
      double m = es_compliance_cross(&g, 1.5, -2.0), f = es_compliance_cross_asymptotic(&g, 1.5, -2.0);
      double e = fabs(m / f - 1);
      if (k > 0)
        ES_LOG("%s d/l=%g: |M12/formula - 1| = %.4g, (d/l)^2 x error = %.5g, ratio to d/2: %.4f",
               name[a], dl, e, e * dl * dl, prev / e);
      if (k >= 3) ES_ASSERT_REL(prev / e, 4.0, 0.05);
      prev = e;
    }
  }
}

static void test_far_large(void **state) {
  (void)state;
  const double ang[3][2] = {{M_PI / 2, M_PI / 2}, {0.0, 0.0}, {0.7, 2.9}};
  for (int a = 0; a < 3; a++)
    for (double dl = 1e6; dl <= 1e7 * 1.01; dl *= 10) {
      es_pair g = paper_pair(ang[a][0], ang[a][1], dl);
      assert_true(es_compliance_uses_far(&g));
      double m = es_compliance_cross(&g, 0.5, 0.25), f = es_compliance_cross_asymptotic(&g, 0.5, 0.25);
      ES_LOG("d/l = %g, angles (%g, %g): automatic M12 / formula - 1 = %.3g", dl, ang[a][0],
             ang[a][1], m / f - 1);
      ES_ASSERT_REL(m, f, 1e-9);
    }
}

/* The automatic path switches at d/l = far_switch; both paths agree there
 * and nearby (they are accurate to ~1e-13), so the switch is continuous. */
static void test_crossover(void **state) {
  (void)state;
  const double dls[] = {7.5, 7.9, 7.99, 8.0, 8.01, 8.1, 8.5};
  double worst = 0;
  for (int a = 0; a < 3; a++) {
    double t1 = 0.4 + a, t2 = 1.9 - 0.6 * a;
    for (size_t k = 0; k < sizeof dls / sizeof dls[0]; k++) {
      es_pair g = paper_pair(t1, t2, dls[k]);
      double dir = es_compliance_cross_direct(&g, 0.8, -1.2), far = es_compliance_cross_far(&g, 0.8, -1.2);
      worst = fmax(worst, es_test_relerr(far, dir));
      ES_ASSERT_REL(far, dir, 1e-10);
      assert_int_equal(es_compliance_uses_far(&g), dls[k] >= 8.0);
    }
    /* just below and at the switch */
    es_pair lo = paper_pair(t1, t2, 8.0 * (1 - 1e-13)), hi = paper_pair(t1, t2, 8.0);
    assert_false(es_compliance_uses_far(&lo));
    assert_true(es_compliance_uses_far(&hi));
    ES_ASSERT_REL(es_compliance_cross(&lo, 0.8, -1.2), es_compliance_cross(&hi, 0.8, -1.2), 1e-10);
  }
  ES_LOG("crossover at d/l = 8: max |far - direct| / |M12| = %.3g for d/l in [7.5, 8.5]", worst);
}

/* Overlap region d/l = 5..8 where the direct sum is still good to ~1e-14:
 * far and direct agree to 1e-12 for several σ (also σ comparable to d),
 * angles and extensions. */
static void test_overlap(void **state) {
  (void)state;
  const double sig[4] = {5.0, 0.5, 20.0, 60.0}, dls[5] = {5, 5.5, 6, 7, 8};
  double worst = 0;
  for (int si = 0; si < 4; si++)
    for (int k = 0; k < 5; k++)
      for (int a = 0; a < 3; a++) {
        es_pair g = paper_pair(0.2 + 1.1 * a, 2.5 - 0.8 * a, dls[k]);
        g.medium.sigma = sig[si];
        double X1 = a - 1.0, X2 = 2.0 - a;
        double dir = es_compliance_cross_direct(&g, X1, X2), far = es_compliance_cross_far(&g, X1, X2);
        worst = fmax(worst, es_test_relerr(far, dir));
        ES_ASSERT_REL(far, dir, 1e-12);
      }
  ES_LOG("overlap d/l = 5..8, sigma = 0.5..60: max |far - direct| / |direct| = %.3g", worst);
}

/* The far path against the quadruple-precision four-term sum over d/l from
 * 2.5 to 1e7, three σ regimes (σ << l, the paper's, σ comparable to d),
 * several orientations and extensions: relative error <= 1e-13. The direct
 * (double) sum's error is logged to show the ~2 log10(d/l) digits it loses. */
static void test_far_accuracy(void **state) {
  (void)state;
  const double dls[] = {2.5, 3, 5, 6, 8, 12, 20, 50, 100, 1e3, 1e4, 1e5, 1e6, 1e7};
  const double ang[4][2] = {{M_PI / 2, M_PI / 2}, {0, 0}, {M_PI / 2, 0}, {0.37, 2.21}};
  double worst = 0;
  for (size_t k = 0; k < sizeof dls / sizeof dls[0]; k++) {
    double wk = 0, wd = 0;
    for (int si = 0; si < 3; si++)
      for (int a = 0; a < 4; a++) {
        es_pair g = paper_pair(ang[a][0], ang[a][1], dls[k]);
        g.medium.sigma = si == 0 ? 0.05 : si == 1 ? 5.0 : g.d / 3;
        double X1 = 1.3, X2 = -0.7;
        double ref = es_quad_cross(&g, X1, X2);
        double far = es_compliance_cross_far(&g, X1, X2), dir = es_compliance_cross_direct(&g, X1, X2);
        double e = es_test_relerr(far, ref);
        wk = fmax(wk, e);
        wd = fmax(wd, es_test_relerr(dir, ref));
        ES_ASSERT_REL(far, ref, 1e-13);
      }
    worst = fmax(worst, wk);
    ES_LOG("d/l = %-6g far path max rel error %.3g; direct sum %.3g", dls[k], wk, wd);
  }
  ES_LOG("far path vs quad-precision sum: max relative error %.3g over d/l = 2.5..1e7", worst);
}

/* Gauss-Legendre convergence: 12 nodes per dimension are converged; the
 * difference to the same integral split into 2x2 sub-squares (effectively
 * 24 nodes) is at rounding level, even at d/l = 5 with X = 0.5 l. */
static void test_far_convergence(void **state) {
  (void)state;
  for (int a = 0; a < 3; a++) {
    es_pair g = paper_pair(0.1 + a, 0.9 * a, 5.0);
    double X = 0.5 * g.l, h = 0.5 * (g.l + X), full = es_compliance_cross_far(&g, X, X), split = 0;
    for (int s = -1; s <= 1; s += 2)
      for (int t = -1; t <= 1; t += 2) {
        /* sub-square centred at (s h/2, t h/2) in (u, v) */
        double cx = -g.d + s * 0.5 * h * g.e1[0] + t * 0.5 * h * g.e2[0];
        double cy = s * 0.5 * h * g.e1[1] + t * 0.5 * h * g.e2[1];
        split += es_substrate_mixed_difference(&g.medium, cx, cy, g.e1, 0.5 * h, g.e2, 0.5 * h);
      }
    /* cross_far = -mixed(+e2): the split uses +v, same sign convention */
    ES_LOG("GL 12 vs 2x2 x 12 nodes at d/l = 5, X = l/2: rel diff %.3g", es_test_relerr(-split, full));
    ES_ASSERT_REL(-split, full, 1e-14);
  }
}

/* The paper's self-response coefficient (M⁻¹)11/k (frozen geometry, scene
 * A) and the frequency shift it implies for a harmonic restoring term. */
static void test_paper_self(void **state) {
  (void)state;
  es_params p;
  es_params_default(&p);
  es_pair g = paper_pair(M_PI / 2, M_PI / 2, 2.0);
  double M[4], Mi[4], k = es_params_stiffness(&p);
  es_compliance_matrix(&g, 0, 0, M);
  ES_ASSERT_OK(es_compliance_inverse(M, Mi, NULL));
  double cs = Mi[0] / k, ci = Mi[1] / k;
  ES_LOG("paper parameters, scene A: M11 = %.12g um/nN, M12 = %.6g um/nN, self coefficient "
         "(Minv)11/k = %.6f, interaction (Minv)12/k = %.4g",
         M[0], M[1], cs, ci);
  ES_LOG("self part as a harmonic term x'' + (1 + %.4f) x: frequency shift sqrt(1 + c) - 1 = "
         "%.2f %%",
         cs, 100 * (sqrt(1 + cs) - 1));
  /* doc/model.md §12: about 0.048; a wide band, this only guards units and factors 2 */
  assert_true(cs > 0.04 && cs < 0.056);
  assert_true(fabs(ci) < 0.1 * cs);
}

/* Dynamic geometry: M_ii(X) finite, increasing and smooth for |X| < l, its
 * derivative dM/dX = -2 dKpar/dr (r = l + X) from the Bessel derivatives
 * matching central differences. */
static void test_self_dynamic(void **state) {
  (void)state;
  es_pair g = paper_pair(0, 0, 3);
  double prev = -INFINITY, s = g.medium.sigma, nu = g.medium.nu;
  double C = (1 + nu) / (sqrt(2 * M_PI) * g.medium.E * s);
  for (int k = -18; k <= 18; k++) {
    double X = g.l * k / 20.0, m = es_compliance_self(&g, X);
    assert_true(isfinite(m) && m > prev);
    prev = m;
    double r = g.l + X, f[6];
    es_greens_bessel_derivs(r * r / (4 * s * s), f);
    double dkpar = C * (-(1 - nu / 2) * f[1] + nu / 2 * (f[1] - f[3])) * r / (2 * s * s);
    double h = 1e-3, fd = (es_compliance_self(&g, X + h) - es_compliance_self(&g, X - h)) / (2 * h);
    /* truncation h²/L² ~ 1e-8, rounding ε/h ~ 1e-13 */
    ES_ASSERT_REL(fd, -2 * dkpar, 1e-7);
  }
}

/* es_compliance_matrix_batch is es_compliance_matrix bit for bit: random
 * orientations and distances (near the overlap limit to the far path at
 * d/l >= 8), extensions over the range a cycle visits and beyond, batch
 * lengths 1..9 (chunks and remainders). */
static void test_matrix_batch_bitwise(void **state) {
  (void)state;
  double X1[9], X2[9], M[9][4];
  long checked = 0, far = 0;
  for (int trial = 0; trial < 600; trial++) {
    double dl = trial % 7 == 6 ? 8.0 + 100.0 * lcg_uniform() : 1.6 + 5.0 * lcg_uniform();
    es_pair g = paper_pair(M_PI * lcg_uniform(), M_PI * lcg_uniform(), dl);
    if (es_compliance_check_separation(&g, g.theta1, g.theta2, g.d, NULL) != ES_OK) continue;
    int n = 1 + trial % 9;
    for (int p = 0; p < n; p++) {
      X1[p] = 6.0 * lcg_uniform() - 3.0;
      X2[p] = 6.0 * lcg_uniform() - 3.0;
    }
    es_compliance_matrix_batch(&g, n, X1, X2, M);
    for (int p = 0; p < n; p++) {
      double R[4];
      es_compliance_matrix(&g, X1[p], X2[p], R);
      assert_memory_equal(M[p], R, sizeof R);
      checked++;
      far += es_compliance_uses_far(&g);
    }
  }
  assert_true(far > 0 && far < checked);
  ES_LOG("batched M: %ld matrices (%ld on the far path) bit for bit equal to one-by-one",
         checked, far);
}

static void test_inverse(void **state) {
  (void)state;
  double M[4] = {2, 1, 1, 3}, Mi[4];
  ES_ASSERT_OK(es_compliance_inverse(M, Mi, NULL));
  ES_ASSERT_REL(M[0] * Mi[0] + M[1] * Mi[2], 1.0, 2 * ES_EPS);
  ES_ASSERT_ABS(M[0] * Mi[1] + M[1] * Mi[3], 0.0, 2 * ES_EPS);
  ES_ASSERT_ABS(M[2] * Mi[0] + M[3] * Mi[2], 0.0, 2 * ES_EPS);
  ES_ASSERT_REL(M[2] * Mi[1] + M[3] * Mi[3], 1.0, 2 * ES_EPS);
  es_err err;
  double S[4] = {1, 2, 2, 4};
  es_err_clear(&err);
  /* a premise of the model at the source (exit status 3), no caller converts it */
  assert_int_equal(es_compliance_inverse(S, Mi, &err), ES_EPREMISE);
  assert_int_equal(err.premise, ES_PREMISE_SINGULAR_M);
  assert_int_equal(es_err_exit_code(err.status), ES_EXIT_PREMISE);
  assert_non_null(strstr(err.msg, "singular compliance matrix"));
  assert_non_null(strstr(err.msg, "cells too close?"));
  double N[4] = {1, NAN, NAN, 1};
  es_err_clear(&err);
  assert_int_equal(es_compliance_inverse(N, Mi, &err), ES_EPREMISE);
  assert_int_equal(err.premise, ES_PREMISE_SINGULAR_M);
  double I[4] = {1, 0, 0, INFINITY};
  es_err_clear(&err);
  assert_int_equal(es_compliance_inverse(I, Mi, &err), ES_EPREMISE);
  assert_int_equal(err.premise, ES_PREMISE_SINGULAR_M);
}

static void test_force(void **state) {
  (void)state;
  es_params p;
  es_params_default(&p);
  double k = es_params_stiffness(&p);
  es_pair g = paper_pair(M_PI / 2, 0, 2.0);
  double X1 = 1.1, X2 = -0.6, self[2], inter[2], M[4], Mi[4];
  ES_ASSERT_OK(es_compliance_force(&g, k, X1, X2, self, inter, NULL));
  es_compliance_matrix(&g, X1, X2, M);
  ES_ASSERT_OK(es_compliance_inverse(M, Mi, NULL));
  ES_ASSERT_REL(self[0], Mi[0] * X1 / k, 2 * ES_EPS);
  ES_ASSERT_REL(inter[0], Mi[1] * X2 / k, 2 * ES_EPS);
  ES_ASSERT_REL(self[1], Mi[3] * X2 / k, 2 * ES_EPS);
  ES_ASSERT_REL(inter[1], Mi[2] * X1 / k, 2 * ES_EPS);
  /* F = M⁻¹X: M F = X */
  double F1 = k * (self[0] + inter[0]), F2 = k * (self[1] + inter[1]);
  ES_ASSERT_REL(M[0] * F1 + M[1] * F2, X1, 8 * ES_EPS);
  ES_ASSERT_REL(M[2] * F1 + M[3] * F2, X2, 8 * ES_EPS);
  /* frozen geometry: the given matrix M(0, 0) */
  double M0[4], s0[2], i0[2];
  es_compliance_matrix(&g, 0, 0, M0);
  ES_ASSERT_OK(es_compliance_force_matrix(M0, k, X1, X2, s0, i0, NULL));
  ES_ASSERT_OK(es_compliance_inverse(M0, Mi, NULL));
  ES_ASSERT_REL(i0[0], Mi[1] * X2 / k, 2 * ES_EPS);
  es_err err;
  es_err_clear(&err);
  assert_int_equal(es_compliance_force(&g, 0.0, X1, X2, self, inter, &err), ES_EINVAL);
}

/* Pole span p = 2 (poles at ±(l+X)) is the pair of cell length 2l evaluated
 * at extension 2X: a_i = (0.5·2)(l + X) and 0.5(2l + 2X) are the same double
 * (scaling by 2 is exact), so M agrees bit for bit on every path (direct
 * sum, far field, self part, leading asymptote); p = 2 with X = 0 is l -> 2l.
 * The overlap check uses the spanned length: scene B's cells (θ = 0, d = 50)
 * touch at 2σ. */
static void test_pole_span(void **state) {
  (void)state;
  double X[3][2] = {{0, 0}, {1.25, -0.7}, {-1.1, 0.4}};
  double dl[3] = {2.0, 2.5, 12.0}; /* 12: the far path */
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      es_pair g2 = paper_pair(0.3 * a + 0.2, 1.1 * b, dl[b]), gl = g2;
      g2.span = 2.0;
      gl.l = 2.0 * g2.l;
      /* the switch is in units of the pole separation p l, equal for both:
       * the same path at the same d */
      double M2[4], Ml[4];
      es_compliance_matrix(&g2, X[a][0], X[a][1], M2);
      es_compliance_matrix(&gl, 2 * X[a][0], 2 * X[a][1], Ml);
      for (int i = 0; i < 4; i++) assert_true(M2[i] == Ml[i]);
      assert_true(es_compliance_cross_asymptotic(&g2, X[a][0], X[a][1]) ==
                  es_compliance_cross_asymptotic(&gl, 2 * X[a][0], 2 * X[a][1]));
      assert_true(es_compliance_half_span(&g2, X[a][0]) == g2.l + X[a][0]);
    }
  es_pair g = paper_pair(0, 0, 2.5);
  es_err e;
  assert_int_equal(es_compliance_check_separation(&g, 0, 0, 50.0, &e), ES_OK);
  g.span = 2.0;
  es_err_clear(&e);
  assert_int_equal(es_compliance_check_separation(&g, 0, 0, 50.0, &e), ES_EPREMISE);
  assert_int_equal(e.premise, ES_PREMISE_OVERLAP);
  assert_non_null(strstr(e.msg, "cells overlap"));
}

ES_TEST_MAIN(es_test_setup_init, NULL, test_quad_reference_sane, test_reciprocity,
             test_self_isotropy, test_far_formula, test_far_large, test_crossover, test_overlap,
             test_far_accuracy, test_far_convergence, test_paper_self, test_self_dynamic,
             test_inverse, test_matrix_batch_bitwise, test_force, test_pole_span)

/* Unit tests of es_decay_compute, ΔΓ against the distance d: the distances
 * (log-spaced, exact end points), ΔΓ against es_gamma_compute at the same d,
 * the far-field constant C against an independent computation (frozen: ΔΓ
 * is linear in the constant interaction coefficient m, so C = |m d³| ΔΓ(m=1)
 * with m from the point-dipole M12; dynamic: ΔΓ d³ of the full model far
 * away), the local slope -> -3 and the least-squares slope against GSL's
 * fit on the same points, and the refusals (empty range, too few points,
 * overlapping cells). The pair is built from physical quantities
 * (es_compliance_pair_init, es_compliance_stiffness); cycle and PRC come
 * from the shared fixture. */
#include <gsl/gsl_fit.h>
#include <string.h>

#include "es_test.h"
#include "es_greens.h"

#include "es_compliance.h"
#include "es_decay.h"
#include "es_gamma.h"

#include "es_test_cycle.h"

static void ok_or_fail(es_status s, const es_err *err) {
  if (s != ES_OK) {
    print_error("%s\n", err->msg);
    fail();
  }
}

/* The group fixture: the shared cycle and Z, the paper's pair G and WS, a
 * Γ workspace for the cycle at the default Chebyshev degree. */
static es_pair G;
static es_gamma_workspace *WS;

static int setup(void **state) {
  if (es_test_cycle_setup(state) != 0) return -1;
  es_substrate m = {.type = &es_greens_halfspace, .sigma = P.sigma, .nu = P.nu, .E = P.E};
  es_compliance_pair_init(&G, &m, P.l, P.far_switch, P.theta1, P.theta2, P.d);
  es_err err;
  return es_gamma_workspace_alloc(&WS, &LC, &Z, P.cheb, &err) == ES_OK ? 0 : -1;
}

static int teardown(void **state) {
  es_gamma_workspace_free(WS);
  return es_test_cycle_teardown(state);
}

/* The coupling of the paper's parameters in geometry geom. */
static es_gamma_config coupling(es_geometry geom) {
  es_gamma_config c = {es_compliance_stiffness(P.sigma, P.kprime), geom, 1.0, P.cheb};
  return c;
}

/* *o = es_decay_compute of G with coupling(geom) over nd distances from dmin
 * to dmax; fails the test on an error. */
static void decay(es_geometry geom, double dmin, double dmax, int nd, es_decay *o) {
  es_gamma_config cp = coupling(geom);
  es_err err;
  ok_or_fail(es_decay_compute(&G, &cp, &LC, &Z, dmin, dmax, nd, o, &err), &err);
}

/* Frozen geometry, unit coefficient: ΔΓ per unit m. */
static es_status unit_coefficient(void *ctx, double X1, double X2, double *m, es_err *err) {
  (void)ctx, (void)X1, (void)X2, (void)err;
  *m = 1;
  return ES_OK;
}

/* Expected: d[0] = d_min and d[nd-1] = d_max bit for bit; constant ratios
 * d[i+1]/d[i] = (d_max/d_min)^(1/(nd-1)) to the rounding of exp(ln d)
 * (|ln d| <= 10 here: ~10 eps per value, 64 eps allowed for a ratio);
 * far_field = C/d³ exactly; ΔΓ equals es_gamma_compute at the same d (the
 * same workspace code path: 4 eps). */
static void test_distances(void **state) {
  (void)state;
  es_gamma_config cp = coupling(ES_GEOMETRY_DYNAMIC);
  es_decay o;
  const double dmin = 40, dmax = 400;
  const int nd = 7;
  decay(ES_GEOMETRY_DYNAMIC, dmin, dmax, nd, &o);
  assert_int_equal(o.nd, nd);
  assert_true(o.d[0] == dmin && o.d[nd - 1] == dmax);
  double q = pow(dmax / dmin, 1.0 / (nd - 1));
  for (int i = 0; i + 1 < nd; i++) ES_ASSERT_REL(o.d[i + 1] / o.d[i], q, 64 * ES_EPS);
  for (int s = 0; s < ES_DECAY_SCENES; s++) {
    double t1, t2;
    es_decay_scene_angles(s, &t1, &t2);
    for (int i = 0; i < nd; i++) {
      assert_true(o.far_field[s][i] == o.far_constant[s] / (o.d[i] * o.d[i] * o.d[i]));
      assert_true(o.dGamma[s][i] > 0);
      es_pair h = G;
      es_compliance_pair_set(&h, t1, t2, o.d[i]);
      es_err err;
      ok_or_fail(es_gamma_compute(WS, &h, cp.k, cp.geometry, cp.coupling_scale, &err), &err);
      ES_ASSERT_REL(o.dGamma[s][i], es_gamma_workspace_result(WS)->dGamma, 4 * ES_EPS);
    }
  }
  /* the scenes' orientations: A parallel side by side, B collinear, C a T */
  double t1, t2;
  es_decay_scene_angles(0, &t1, &t2);
  assert_true(t1 == M_PI / 2 && t2 == M_PI / 2);
  es_decay_scene_angles(1, &t1, &t2);
  assert_true(t1 == 0 && t2 == 0);
  es_decay_scene_angles(2, &t1, &t2);
  assert_true(t1 == M_PI / 2 && t2 == 0);
  es_decay_free(&o);
}

/* Expected (frozen): m = -M12 / (M11 M22 - M12²) is a constant, ΔΓ is
 * linear in it, so C = |M12_asym(d) d³ / M11(0)²| ΔΓ(m = 1): M12² d³ is
 * O(d⁻³) and drops out in the limit. Agreement to 1e-12: the two sides
 * round differently (d³ scalings, the Fourier sums), nothing is truncated.
 * es_decay_far_constant gives the same C as es_decay_compute, bit for bit. */
static void test_far_constant_frozen(void **state) {
  (void)state;
  es_gamma_config cp = coupling(ES_GEOMETRY_FROZEN);
  es_decay o;
  es_err err;
  decay(ES_GEOMETRY_FROZEN, 40, 200, 3, &o);
  for (int s = 0; s < ES_DECAY_SCENES; s++) {
    double t1, t2;
    es_decay_scene_angles(s, &t1, &t2);
    es_pair h = G;
    const double d = 100.0; /* any d: M12_asym d³ does not depend on it */
    es_compliance_pair_set(&h, t1, t2, d);
    double M11 = es_compliance_self(&h, 0);
    double m = es_compliance_cross_asymptotic(&h, 0, 0) * d * d * d / (M11 * M11);
    ok_or_fail(es_gamma_compute_custom(WS, &h, unit_coefficient, NULL, cp.k, cp.geometry,
                                       cp.coupling_scale, &err),
               &err);
    double C = fabs(m) * es_gamma_workspace_result(WS)->dGamma;
    ES_LOG("scene %c frozen: C = %.12g um^3 (es_decay %.12g)", 'A' + s, C, o.far_constant[s]);
    ES_ASSERT_REL(o.far_constant[s], C, 1e-12);
    double C2;
    ok_or_fail(es_decay_far_constant(&G, &cp, &LC, &Z, t1, t2, &C2, &err), &err);
    assert_true(C2 == o.far_constant[s]);
  }
  es_decay_free(&o);
}

/* Expected (dynamic, the paper's model): far away ΔΓ d³ of the full model
 * (far-field path of M12) approaches C with corrections O((l/d)²) = 1e-6
 * at d = 1000 l (measured: 1e-6 to 3e-6); allowed 1e-4. The local slope
 * there is a one-sided difference over d = 390 l .. 1000 l: -3 within
 * 1e-4 (measured <= 1.4e-5), the fit over the upper third within 1e-3
 * (measured <= 4e-5). The least-squares slope is GSL's gsl_fit_linear on
 * the same (ln d, ln ΔΓ) points. */
static void test_far_field_dynamic(void **state) {
  (void)state;
  es_decay o;
  const int nd = 9;
  decay(ES_GEOMETRY_DYNAMIC, 40, 1000 * P.l, nd, &o);
  for (int s = 0; s < ES_DECAY_SCENES; s++) {
    double d = o.d[nd - 1], far = o.dGamma[s][nd - 1] * d * d * d;
    ES_LOG("scene %c: C = %.10g, dGamma d^3 at d = %g: %.10g; slope there %.8f, fit %.8f; "
           "slope at d = %g: %.4f",
           'A' + s, o.far_constant[s], d, far, o.slope[s][nd - 1], o.fit_slope[s], o.d[0],
           o.slope[s][0]);
    ES_ASSERT_REL(far, o.far_constant[s], 1e-4);
    ES_ASSERT_ABS(o.slope[s][nd - 1], -3, 1e-4);
    ES_ASSERT_ABS(o.fit_slope[s], -3, 1e-3);
    /* the upper third: the last (nd + 2)/3 points */
    int n3 = (nd + 2) / 3, i0 = nd - n3;
    double x[9], y[9], c0, c1, cov00, cov01, cov11, sumsq;
    for (int i = 0; i < n3; i++) {
      x[i] = log(o.d[i0 + i]);
      y[i] = log(o.dGamma[s][i0 + i]);
    }
    gsl_fit_linear(x, 1, y, 1, (size_t)n3, &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
    /* the two sums round differently; ln d ~ 10 makes the normal equations
     * lose ~ (ln d / Δ ln d)² ~ 1e2 of precision: 1e-10 */
    ES_ASSERT_REL(o.fit_slope[s], c1, 1e-10);
    /* the slopes are centred differences: between two neighbours' secant
     * slopes, and exact for the middle point when the data are a power */
    for (int i = 1; i + 1 < nd; i++) {
      double left = (log(o.dGamma[s][i]) - log(o.dGamma[s][i - 1])) / (log(o.d[i]) - log(o.d[i - 1]));
      double right = (log(o.dGamma[s][i + 1]) - log(o.dGamma[s][i])) / (log(o.d[i + 1]) - log(o.d[i]));
      assert_true(o.slope[s][i] >= fmin(left, right) - 1e-12 && o.slope[s][i] <= fmax(left, right) + 1e-12);
    }
  }
  es_decay_free(&o);
}

/* Expected: 0 < d_min < d_max and nd >= 2, else ES_EINVAL naming the
 * distances; cells overlapping at d_min (scene B collinear: gap d - l must
 * exceed 2σ) refused; nothing allocated on a refusal. */
static void test_refusals(void **state) {
  (void)state;
  es_gamma_config cp = coupling(ES_GEOMETRY_DYNAMIC);
  es_decay o;
  const struct {
    double dmin, dmax;
    int nd;
  } bad[] = {{100, 100, 5}, {200, 100, 5}, {0, 100, 5}, {-10, 100, 5}, {NAN, 100, 5},
             {40, NAN, 5},  {40, 100, 1},  {40, 100, 0}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    es_err err;
    es_err_clear(&err);
    assert_int_equal(es_decay_compute(&G, &cp, &LC, &Z, bad[i].dmin, bad[i].dmax, bad[i].nd, &o, &err),
                     ES_EINVAL);
    assert_non_null(strstr(err.msg, "need 0 < d_min < d_max and at least 2 points"));
    assert_null(o.d);
  }
  /* collinear cells of l = 20 at d = 25: the poles are 5 um apart < 2 sigma */
  es_err err;
  es_err_clear(&err);
  assert_int_equal(es_decay_compute(&G, &cp, &LC, &Z, 25, 100, 3, &o, &err), ES_EPREMISE);
  assert_int_equal(err.premise, ES_PREMISE_OVERLAP); /* from the core: exit status 3 */
  assert_null(o.d);
  ES_LOG("overlap: %s", err.msg);
  assert_non_null(strstr(err.msg, "25"));
}

ES_TEST_MAIN(setup, teardown, test_distances, test_far_constant_frozen,
             test_far_field_dynamic, test_refusals)

/* Tests of es_rheology (doc/layer.md §9): the SLS modulus against its
 * defining formula and its limits (ω -> 0, ω -> inf, τ -> 0, τ -> inf), the
 * loss peak at ωτ = 1, reciprocity of the two factors, the harmonic filter,
 * and the time-domain Maxwell arm, whose steady response to a sinusoidal
 * elastic force must be E*(ω)/E_r; bad input. */
#include <string.h>

#include "es_test.h"
#include "es_rheology.h"

static const es_rheology sls = {ES_RHEOLOGY_SLS, 1.0, 3.0, 0.7};

static void test_formula(void **state) {
  (void)state;
  for (double w = -5.0; w <= 5.0; w += 0.37) {
    double complex want = sls.E_u - (sls.E_u - sls.E_r) / (1.0 + I * w * sls.tau);
    double complex got = es_rheology_modulus(&sls, w);
    ES_ASSERT_REL(creal(got), creal(want), 4 * ES_EPS);
    ES_ASSERT_ABS(cimag(got), cimag(want), 4 * ES_EPS * cabs(want));
    double complex f = es_rheology_stiffening(&sls, w), c = es_rheology_compliance(&sls, w);
    ES_ASSERT_ABS(cabs(f - want / sls.E_r), 0.0, 8 * ES_EPS * cabs(f));
    ES_ASSERT_ABS(cabs(f * c - 1.0), 0.0, 4 * ES_EPS);
    /* a real signal: E*(−ω) = conj E*(ω); a loss modulus of the sign of ω */
    ES_ASSERT_ABS(cabs(es_rheology_modulus(&sls, -w) - conj(got)), 0.0, 4 * ES_EPS * cabs(got));
    assert_true(w == 0.0 ? cimag(got) == 0.0 : cimag(got) * w > 0.0);
  }
  /* the loss modulus peaks at ωτ = 1 with (E_u − E_r)/2 */
  ES_ASSERT_REL(cimag(es_rheology_modulus(&sls, 1.0 / sls.tau)), 0.5 * (sls.E_u - sls.E_r),
                4 * ES_EPS);
  ES_ASSERT_REL(creal(es_rheology_modulus(&sls, 1.0 / sls.tau)), 0.5 * (sls.E_u + sls.E_r),
                4 * ES_EPS);
}

/* Limits: ω = 0 and τ = 0 give E_r exactly; τ = inf and ω -> inf give E_u;
 * near them the deviation is first order in ωτ (or 1/ωτ); elastic is 1. */
static void test_limits(void **state) {
  (void)state;
  double b = (sls.E_u - sls.E_r) / sls.E_r;
  assert_true(es_rheology_stiffening(&sls, 0.0) == 1.0);
  es_rheology s = sls;
  s.tau = 0.0;
  assert_true(es_rheology_stiffening(&s, 2.0) == 1.0);
  s.tau = INFINITY;
  assert_true(es_rheology_stiffening(&s, 2.0) == sls.E_u / sls.E_r);
  assert_true(es_rheology_stiffening(&s, 0.0) == 1.0); /* static even then */
  /* near the limits: exactly β (x² + ix)/(1 + x²) above E_r at ωτ = x, and
   * −β (x² − ix)/(1 + x²) below E_u at ωτ = 1/x (first order in x); the
   * differences are formed at the rounding level of E_u/E_r */
  double tol = 8 * ES_EPS * sls.E_u / sls.E_r;
  for (double x = 1e-2; x >= 1e-8; x /= 10.0) {
    s.tau = x;
    double complex d = es_rheology_stiffening(&s, 1.0) - 1.0;
    ES_ASSERT_ABS(cimag(d), b * x / (1 + x * x), tol);
    ES_ASSERT_ABS(creal(d), b * x * x / (1 + x * x), tol);
    s.tau = 1.0 / x;
    d = es_rheology_stiffening(&s, 1.0) - sls.E_u / sls.E_r;
    ES_ASSERT_ABS(cimag(d), b * x / (1 + x * x), tol);
    ES_ASSERT_ABS(creal(d), -b * x * x / (1 + x * x), tol);
  }
  s.tau = 1e300; /* no overflow in ωτ */
  ES_ASSERT_REL(creal(es_rheology_stiffening(&s, 1e10)), sls.E_u / sls.E_r, ES_EPS);
  es_rheology el = {ES_RHEOLOGY_ELASTIC, 2.0, 0.0, 0.0};
  assert_true(es_rheology_stiffening(&el, 3.0) == 1.0);
  assert_true(es_rheology_modulus(&el, 3.0) == 2.0);
  assert_true(es_rheology_maxwell_step(&el, 0.1, 0.0, 1.0) == 0.0);
}

static void test_harmonics(void **state) {
  (void)state;
  double complex c[6], d[6];
  for (int k = 0; k < 6; k++) c[k] = d[k] = (1.0 + k) - I * (0.5 * k);
  es_rheology_filter_harmonics(&sls, 2.0, 6, c);
  assert_true(c[0] == d[0]); /* the mean force is static */
  for (int k = 1; k < 6; k++)
    ES_ASSERT_ABS(cabs(c[k] - d[k] * es_rheology_stiffening(&sls, 2.0 * k)), 0.0,
                  4 * ES_EPS * cabs(c[k]));
}

/* The Maxwell arm driven by F_e = sin ωt, stepped exactly (F_e linear over
 * each step: the only error is that interpolation, O(dt²)) over 30
 * relaxation times; the last period's F = F_e + F_m, projected on e^{iωt},
 * is E*(ω)/E_r. Tolerance: (ω dt)² with dt = 1e-3 period. */
static void test_maxwell(void **state) {
  (void)state;
  const double ws[] = {0.3, 1.0 / 0.7, 5.0};
  for (int i = 0; i < 3; i++) {
    double w = ws[i], T = 2 * M_PI / w;
    int per = 1000;
    double dt = T / per, fm = 0.0, fe0 = 0.0, t = 0.0;
    int nper = (int)ceil(30.0 * sls.tau / T) + 2;
    double complex acc = 0.0;
    for (int p = 0; p < nper; p++)
      for (int k = 0; k < per; k++) {
        double fe1 = sin(w * (t + dt));
        fm = es_rheology_maxwell_step(&sls, dt, fm, fe1 - fe0);
        t += dt;
        fe0 = fe1;
        if (p == nper - 1) acc += (fe1 + fm) * cexp(-I * w * t) * dt; /* F = Im(f e^{iωt}) */
      }
    /* F(t) = Im(A e^{iωt}) = (A e^{iωt} − conj)/2i: projection gives A T/(2i) */
    double complex A = acc * 2.0 * I / T, want = es_rheology_stiffening(&sls, w);
    ES_LOG("omega = %g: Maxwell arm response %.9f%+.9fi, E*/E_r = %.9f%+.9fi", w, creal(A),
           cimag(A), creal(want), cimag(want));
    ES_ASSERT_ABS(cabs(A - want), 0.0, 4 * (w * dt) * (w * dt) * cabs(want));
  }
  /* the rate is the ODE's right-hand side */
  ES_ASSERT_REL(es_rheology_maxwell_rate(&sls, 0.5, 2.0), -0.5 / sls.tau + 2.0 * 2.0, 2 * ES_EPS);
  es_rheology s = sls;
  s.tau = INFINITY;
  ES_ASSERT_REL(es_rheology_maxwell_step(&s, 0.1, 0.5, 1.0), 0.5 + 2.0, ES_EPS);
  s.tau = 0.0;
  assert_true(es_rheology_maxwell_step(&s, 0.1, 0.5, 1.0) == 0.0);
  assert_true(es_rheology_maxwell_step(&sls, 0.0, 0.5, 0.0) == 0.5);
}

static void expect_einval(es_status st, const es_err *e, const char *word) {
  assert_int_equal(st, ES_EINVAL);
  if (!strstr(e->msg, word)) {
    print_error("message '%s' does not name '%s'\n", e->msg, word);
    fail();
  }
}

static void test_bad_input(void **state) {
  (void)state;
  es_err e;
  es_rheology s = sls;
  ES_ASSERT_OK(es_rheology_check(&s, NULL));
  s.E_u = 0.5;
  expect_einval(es_rheology_check(&s, &e), &e, "unrelaxed modulus");
  s = sls;
  s.tau = -1;
  expect_einval(es_rheology_check(&s, &e), &e, "relaxation time");
  s.tau = NAN;
  expect_einval(es_rheology_check(&s, &e), &e, "relaxation time");
  s = sls;
  s.E_r = 0;
  expect_einval(es_rheology_check(&s, &e), &e, "relaxed modulus");
  s = sls;
  s.tau = INFINITY;
  ES_ASSERT_OK(es_rheology_check(&s, NULL));
  s.kind = (es_rheology_kind)5;
  expect_einval(es_rheology_check(&s, &e), &e, "rheology");
  es_rheology_kind k;
  expect_einval(es_rheology_parse("maxwell", &k, &e), &e, "maxwell");
  ES_ASSERT_OK(es_rheology_parse("sls", &k, NULL));
  assert_int_equal(k, ES_RHEOLOGY_SLS);
  assert_string_equal(es_rheology_name(ES_RHEOLOGY_ELASTIC), "elastic");
}

ES_TEST_MAIN(es_test_setup_init, NULL, test_formula, test_limits, test_harmonics, test_maxwell,
             test_bad_input)

/* Tests of es_mcheb, the Chebyshev interpolants of M(X1, X2): against the
 * exact entries at points off the fitting and check grids, on the paper's
 * three scenes (the measured error stays within the requested tolerance, and
 * within it of the largest modulus of each entry); the box (outside: 1, M
 * untouched); a direct simulation with the interpolants against the kernels
 * (the paper's scene B: the same beats to rounding); bad arguments. */
#include "es_test.h"
#include "es_greens.h"

#include <math.h>
#include <string.h>

#include "es_compliance.h"
#include "es_dns.h"
#include "es_mcheb.h"
#include "es_scene.h"

#include "es_test_cycle.h"

static es_pair scene_pair(int s) {
  es_substrate m = {.type = &es_greens_halfspace, .sigma = P.sigma, .nu = P.nu, .E = P.E};
  const es_scene *sc = es_scene_get(s);
  es_pair g;
  es_compliance_pair_init(&g, &m, P.l, P.far_switch, sc->theta1, sc->theta2, sc->d_over_l * P.l);
  return g;
}

/* The interpolants of scene s on [-R, R]², asserted to fit. */
static void fit_scene(int s, double R, es_mcheb *f) {
  es_pair g = scene_pair(s);
  es_err err;
  assert_int_equal(es_mcheb_fit(f, &g, R, ES_DNS_CHEB_TOL, &err), ES_OK);
}

/* Expected: on 401 points of a pseudo-random scatter in the box, each entry
 * within tol (1e-12) of the largest modulus of that entry, times 4 (the
 * check grid is finite; measured: the error stays below the fit's own
 * estimate), and the fit's estimate itself <= tol. */
static void test_scenes_within_tolerance(void **state) {
  (void)state;
  for (int s = 0; s < ES_SCENE_COUNT; s++) {
    es_pair g = scene_pair(s);
    es_mcheb f;
    double R = ES_DNS_CHEB_MARGIN * LC.x_max;
    fit_scene(s, R, &f);
    assert_true(f.error <= ES_DNS_CHEB_TOL);
    double big[2] = {0, 0}, worst[2] = {0, 0};
    unsigned long u = 12345;
    for (int i = 0; i < 401; i++) {
      u = u * 6364136223846793005UL + 1442695040888963407UL;
      double a = (double)(u >> 11) / 9007199254740992.0;
      u = u * 6364136223846793005UL + 1442695040888963407UL;
      double b = (double)(u >> 11) / 9007199254740992.0;
      double X1 = R * (2 * a - 1), X2 = R * (2 * b - 1), Mf[4], Me[4];
      assert_int_equal(es_mcheb_matrix(&f, X1, X2, Mf), 0);
      es_compliance_matrix(&g, X1, X2, Me);
      assert_true(Mf[1] == Mf[2]);
      big[0] = fmax(big[0], fmax(fabs(Me[0]), fabs(Me[3])));
      big[1] = fmax(big[1], fabs(Me[1]));
      worst[0] = fmax(worst[0], fmax(fabs(Mf[0] - Me[0]), fabs(Mf[3] - Me[3])));
      worst[1] = fmax(worst[1], fabs(Mf[1] - Me[1]));
    }
    ES_LOG("scene %c: %d intervals (self), %d patches a side (cross); fit estimate %.2g; scatter: self %.2g, "
           "cross %.2g of their largest moduli", es_scene_get(s)->name, f.Ks, f.Kc, f.error,
           worst[0] / big[0], worst[1] / big[1]);
    assert_true(worst[0] <= 4 * ES_DNS_CHEB_TOL * big[0]);
    assert_true(worst[1] <= 4 * ES_DNS_CHEB_TOL * big[1]);
    es_mcheb_free(&f);
  }
}

/* Expected: a point outside the box returns 1 and leaves M as it was; the
 * box's edge is inside. */
static void test_box(void **state) {
  (void)state;
  es_mcheb f;
  fit_scene(1, 2.0, &f);
  double M[4] = {7, 7, 7, 7};
  assert_int_equal(es_mcheb_matrix(&f, 2.0000001, 0, M), 1);
  assert_int_equal(es_mcheb_matrix(&f, 0, -2.5, M), 1);
  assert_int_equal(es_mcheb_matrix(&f, NAN, 0, M), 1);
  for (int i = 0; i < 4; i++) assert_true(M[i] == 7);
  assert_int_equal(es_mcheb_matrix(&f, 2.0, -2.0, M), 0);
  es_mcheb_free(&f);
}

/* Expected: scene B simulated with the interpolants and with the kernels
 * gives the same beats (count) and Δφ to 1e-9 rad at every beat (M differs
 * by ~1e-13 relative; the run integrates it over ~300 beats), no point left
 * the box, and the result reports the degrees and the error. */
static void test_dns_against_kernels(void **state) {
  (void)state;
  es_pair g = scene_pair(1);
  es_dns_config c = {.sys = {.pair = &g, .mu = LC.mu, .k = es_compliance_stiffness(P.sigma, P.kprime),
                             .scale = 1, .geometry = ES_GEOMETRY_DYNAMIC},
                     .method = ES_DNS_RK4, .dt = 0.1, .tmax = 2000, .dphi0 = 1.0};
  es_dns_result ex, ch;
  es_err err;
  assert_int_equal(es_dns_run(&c, &LC, &ex, &err), ES_OK);
  c.compliance = ES_DNS_M_CHEBYSHEV;
  assert_int_equal(es_dns_run(&c, &LC, &ch, &err), ES_OK);
  assert_int_equal(ch.nbeats, ex.nbeats);
  double worst = 0;
  for (size_t i = 0; i < ex.nbeats; i++) worst = fmax(worst, fabs(ch.dphi[i] - ex.dphi[i]));
  ES_LOG("%zu beats: max |dphi_cheb - dphi_exact| = %.2g rad; %d x %d patches; error %.2g; "
         "fallbacks %zu", ex.nbeats, worst, ch.cheb_patches, ch.cheb_patches, ch.cheb_error,
         ch.cheb_fallbacks);
  assert_true(worst <= 1e-9);
  assert_int_equal(ch.cheb_fallbacks, 0);
  assert_true(ch.cheb_patches >= 4);
  assert_true(ch.cheb_error > 0 && ch.cheb_error <= ES_DNS_CHEB_TOL);
  assert_int_equal(ex.cheb_patches, 0); /* the kernels: no interpolant */
  es_dns_result_free(&ex);
  es_dns_result_free(&ch);
}

static void test_bad_arguments(void **state) {
  (void)state;
  es_pair g = scene_pair(0);
  es_mcheb f;
  es_err err;
  const double R[] = {0, -1, NAN, INFINITY};
  for (size_t i = 0; i < sizeof R / sizeof R[0]; i++) {
    assert_int_equal(es_mcheb_fit(&f, &g, R[i], 1e-12, &err), ES_EINVAL);
    assert_non_null(strstr(err.msg, "R ="));
  }
  const double tol[] = {0, 1e-16, 1, NAN};
  for (size_t i = 0; i < sizeof tol / sizeof tol[0]; i++) {
    assert_int_equal(es_mcheb_fit(&f, &g, 1, tol[i], &err), ES_EINVAL);
    assert_non_null(strstr(err.msg, "tolerance"));
  }
  assert_null(f.cs);
}

ES_TEST_MAIN(es_test_cycle_setup, es_test_cycle_teardown, test_scenes_within_tolerance,
             test_box, test_dns_against_kernels, test_bad_arguments)

/* Tests of the phase sensitivity Z: normalisation, half-wave symmetry,
 * Zy(0), agreement of the adjoint and the direct (kick) method within the
 * latter's own error, the κx-force scaling, the weakly nonlinear limit, the
 * spectrum, and es_prc_prepare (compute or read). */
#include "es_test.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_h5.h"
#include "es_limitcycle.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_stage.h"
#include "es_store.h"

#include "es_test_lc.h"

/* The cycles and Z of these tests: rtol = 1e-12. */
static es_limitcycle cycle(double mu, int n) { return es_test_cycle(mu, n, 1e-12); }
static es_prc adjoint(const es_limitcycle *lc) { return es_test_adjoint(lc, 1e-12); }

static double half_wave(const es_prc *z) {
  double e = 0;
  for (int k = 0; k < z->n / 2; k++)
    e = fmax(e, fmax(fabs(z->Zx[k] + z->Zx[k + z->n / 2]), fabs(z->Zy[k] + z->Zy[k + z->n / 2])));
  return e;
}

static void test_adjoint_mu1(void **state) {
  (void)state;
  es_limitcycle lc = cycle(1.0, 128);
  double t0 = es_test_now();
  es_prc z = adjoint(&lc);
  double dt = es_test_now() - t0;
  ES_LOG("timing: adjoint, mu = 1, n = 128: %.2f ms", 1e3 * dt);
  ES_LOG("Omega0 = %.17g, residual %.3g, half-wave %.3g, Zy(0) = %.17g, Zx(0) = %.3g", z.Omega0,
         z.residual, half_wave(&z), z.Zy[0], z.Zx[0]);
  ES_ASSERT_REL(z.Omega0, 2 * M_PI / lc.T0, ES_EPS);
  assert_true(z.residual <= 1e-10);
  assert_true(half_wave(&z) <= 1e-9);
  ES_ASSERT_ABS(z.Zy[0], -z.Omega0 / lc.x_max, 1e-10);
  for (int k = 0; k < z.n; k++) ES_ASSERT_REL(z.phase[k], lc.phase[k], 0);
  /* Independent of the grid: the n = 64 result on the even nodes. */
  es_limitcycle l64 = cycle(1.0, 64);
  es_prc z64 = adjoint(&l64);
  double e = 0;
  for (int k = 0; k < 64; k++)
    e = fmax(e, fmax(fabs(z64.Zx[k] - z.Zx[2 * k]), fabs(z64.Zy[k] - z.Zy[2 * k])));
  ES_LOG("n = 64 against n = 128 on common nodes: %.2g", e);
  assert_true(e <= 1e-10);
  es_prc_free(&z64);
  es_limitcycle_free(&l64);
  es_prc_free(&z);
  es_limitcycle_free(&lc);
}

/* Direct kicks, error C eps² from the symmetric difference: the estimate
 * (4/3)|Z(eps) - Z(eps/2)| bounds |Z(eps) - Z_true|, and the adjoint must
 * lie within it; the Richardson combination (4 Z(eps/2) - Z(eps))/3 must be
 * much closer still. */
static void direct_against_adjoint(double mu, int n, double eps) {
  es_limitcycle lc = cycle(mu, n);
  es_prc za = adjoint(&lc), z1, z2;
  es_err err;
  double t0 = es_test_now();
  assert_int_equal(es_prc_direct(&lc, eps, 1e-12, &z1, &err), ES_OK);
  double dt = es_test_now() - t0;
  assert_int_equal(es_prc_direct(&lc, eps / 2, 1e-12, &z2, &err), ES_OK);
  double est = 0, dev = 0, rich = 0, zmax = 0;
  for (int k = 0; k < n; k++) {
    const double *a[2] = {za.Zx, za.Zy}, *b[2] = {z1.Zx, z1.Zy}, *c[2] = {z2.Zx, z2.Zy};
    for (int v = 0; v < 2; v++) {
      est = fmax(est, 4.0 / 3 * fabs(b[v][k] - c[v][k]));
      dev = fmax(dev, fabs(b[v][k] - a[v][k]));
      rich = fmax(rich, fabs((4 * c[v][k] - b[v][k]) / 3 - a[v][k]));
      zmax = fmax(zmax, fabs(a[v][k]));
    }
  }
  ES_LOG("mu = %g, n = %d, eps = %g (%.0f ms): |direct - adjoint| = %.3g, error estimate %.3g, "
         "Richardson - adjoint = %.3g (max|Z| = %.3g); direct residual %.3g",
         mu, n, eps, 1e3 * dt, dev, est, rich, zmax, z1.residual);
  /* 1.5: slack for the O(eps⁴) and integration-noise parts of the estimate;
   * the floor 1e-10 is the adjoint's own accuracy. */
  assert_true(dev <= 1.5 * est + 1e-10);
  assert_true(rich <= 0.2 * est + 1e-10);
  assert_true(est <= 1e-4 * zmax); /* the kicks were small enough to mean something */
  es_prc_free(&za);
  es_prc_free(&z1);
  es_prc_free(&z2);
  es_limitcycle_free(&lc);
}

static void test_direct_mu1(void **state) {
  (void)state;
  direct_against_adjoint(1.0, 32, 1e-3);
}

/* Weakly attracting (ρ = exp(λT) = 0.73 per period): the relaxation is cut at
 * 40 periods and the decaying Floquet mode extrapolated away. */
static void test_direct_small_mu(void **state) {
  (void)state;
  direct_against_adjoint(0.05, 16, 1e-3);
}

static void test_direct_relaxation(void **state) {
  (void)state;
  direct_against_adjoint(10.0, 16, 1e-3);
}

static void test_large_mu(void **state) {
  (void)state;
  double mus[2] = {100, 1000};
  for (int i = 0; i < 2; i++) {
    es_limitcycle lc = cycle(mus[i], 128);
    double t0 = es_test_now();
    es_prc z = adjoint(&lc);
    double dt = es_test_now() - t0;
    ES_LOG("mu = %g: adjoint %.1f ms, residual %.3g (Omega0 %.3g), half-wave %.3g", mus[i],
           1e3 * dt, z.residual, z.Omega0, half_wave(&z));
    /* Relative to Ω0: the period's relative accuracy (~1e-14) amplified by
     * the fast jump through the section, |F(q0)| = x_max. */
    assert_true(z.residual <= 1e-7 * z.Omega0);
    assert_true(half_wave(&z) <= 1e-9);
    ES_ASSERT_REL(z.Zy[0], -z.Omega0 / lc.x_max, 1e-12);
    es_prc_free(&z);
    es_limitcycle_free(&lc);
  }
}

/* μ → 0: x = a cos φ, y = -a sin φ, a = 2/√3, φ = atan2(-y, x), so
 * Z = (-sin φ, -cos φ)/a, up to O(μ). */
static void test_weakly_nonlinear(void **state) {
  (void)state;
  es_limitcycle lc = cycle(0.01, 64);
  es_prc z = adjoint(&lc);
  double a = 2 / sqrt(3.0), e = 0;
  for (int k = 0; k < 64; k++) {
    e = fmax(e, fabs(z.Zx[k] + sin(z.phase[k]) / a));
    e = fmax(e, fabs(z.Zy[k] + cos(z.phase[k]) / a));
  }
  ES_LOG("mu = 0.01: max deviation from the harmonic Z: %.3g", e);
  assert_true(e <= 0.02); /* O(μ) with an O(1) coefficient */
  assert_true(e >= 1e-5); /* but not exactly harmonic */
  es_prc_free(&z);
  es_limitcycle_free(&lc);
}

/* f = κx (es_test_linear_force) maps to Rayleigh with μ' = μ/s, s = √(1+κ), in s t with X = s x:
 * the phase function is the same, so Zx = s Z'_X, Zy = Z'_Y. */
static void test_force_scaling(void **state) {
  (void)state;
  double kappa = 0.7, mu = 1.0, s = sqrt(1 + kappa);
  es_limitcycle lb = cycle(mu / s, 64), lf = es_test_linear_cycle(mu, 64, 1e-12, &kappa);
  es_prc zf = adjoint(&lf), zb = adjoint(&lb);
  double e = 0;
  for (int k = 0; k < 64; k++)
    e = fmax(e, fmax(fabs(zf.Zx[k] - s * zb.Zx[k]), fabs(zf.Zy[k] - zb.Zy[k])));
  ES_LOG("kappa = %g: max |Z - scaled Z'| = %.3g, residual %.3g", kappa, e, zf.residual);
  assert_true(e <= 1e-10);
  assert_true(zf.residual <= 1e-10);
  /* Zy(0) = -Ω0/(x_max + f(x_max)) with the force. */
  ES_ASSERT_REL(zf.Zy[0], -zf.Omega0 / ((1 + kappa) * lf.x_max), 1e-12);
  es_prc_free(&zf);
  es_limitcycle_free(&lf);
  /* Without f' the adjoint refuses (a difference quotient is too coarse). */
  es_err err;
  assert_int_equal(es_limitcycle_compute(&lf, mu, 64, 1e-12, es_test_linear_force, &kappa, &err), ES_OK);
  assert_int_equal(es_prc_adjoint(&lf, 1e-12, &zf, &err), ES_EINVAL);
  /* The direct method needs no derivative. */
  assert_int_equal(es_prc_direct(&lf, 1e-3, 1e-12, &zf, &err), ES_OK);
  double d = 0;
  for (int k = 0; k < 64; k++) d = fmax(d, fabs(zf.Zy[k] - zb.Zy[k]));
  ES_LOG("kappa = %g: direct (eps 1e-3) against the scaled adjoint: %.3g", kappa, d);
  assert_true(d <= 1e-5);
  es_prc_free(&zf);
  es_prc_free(&zb);
  es_limitcycle_free(&lf);
  es_limitcycle_free(&lb);
}

static void test_spectrum(void **state) {
  (void)state;
  const int n = 256;
  es_limitcycle lc = cycle(1.0, n);
  es_prc z = adjoint(&lc);
  const double *f[2] = {z.Zx, z.Zy};
  const char *name[2] = {"Zx", "Zy"};
  for (int v = 0; v < 2; v++) {
    double c[n / 2 + 1];
    for (int k = 0; k <= n / 2; k++) {
      double re = 0, im = 0;
      for (int j = 0; j < n; j++) {
        re += f[v][j] * cos(2 * M_PI * (double)k * j / n);
        im -= f[v][j] * sin(2 * M_PI * (double)k * j / n);
      }
      c[k] = hypot(re, im) / n;
    }
    char line[1024];
    int len = 0;
    double high = 0;
    for (int k = 1; k <= 61; k += 4) len += snprintf(line + len, sizeof line - len, " %d:%.1e", k, c[k] / c[1]);
    for (int k = 64; k <= n / 2; k++) high = fmax(high, c[k] / c[1]);
    ES_LOG("mu = 1 spectrum |c_k/c_1| of %s:%s; max k >= 64: %.1e", name[v], line, high);
    assert_true(high <= 1e-13); /* n = 128 resolves Z as well */
  }
  es_prc_free(&z);
  es_limitcycle_free(&lc);
}

static void test_prepare(void **state) {
  (void)state;
  es_params p;
  es_params_default(&p);
  p.mu = 1.5;
  p.n = 32;
  es_limitcycle lc;
  es_prc z;
  es_err err;
  assert_int_equal(es_stage_prepare_cycle(&p, &lc, &z, &err), ES_OK);
  assert_int_equal(lc.n, 32);
  assert_int_equal(z.n, 32);
  assert_true(z.residual <= 1e-10);
  /* Write it as bin/prc does and read it back. */
  char path[] = "/tmp/es_prc_test_XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  close(fd);
  es_h5 *h;
  size_t dims[1] = {32};
  assert_int_equal(es_h5_create(&h, path, "prc", &p, &err), ES_OK);
  assert_int_equal(es_store_write_cycle(h, &lc, &err), ES_OK);
  assert_int_equal(es_h5_write_double(h, "/Zx", z.Zx, 1, dims, "rad/um", &err), ES_OK);
  assert_int_equal(es_h5_write_double(h, "/Zy", z.Zy, 1, dims, "rad/(um*omega)", &err), ES_OK);
  assert_int_equal(es_h5_attr_double(h, "/", "Omega0", z.Omega0, &err), ES_OK);
  assert_int_equal(es_h5_attr_double(h, "/", "normalization_residual", z.residual, &err), ES_OK);
  assert_int_equal(es_h5_commit(h, &err), ES_OK);
  es_params q;
  es_params_default(&q);
  q.mu = 7; /* the file's μ and n win */
  q.n = 64;
  snprintf(q.input, sizeof q.input, "%s", path);
  es_limitcycle l2;
  es_prc z2;
  assert_int_equal(es_stage_prepare_cycle(&q, &l2, &z2, &err), ES_OK);
  assert_int_equal(l2.n, 32);
  ES_ASSERT_REL(l2.mu, 1.5, 0);
  ES_ASSERT_REL(l2.T0, lc.T0, 0);
  ES_ASSERT_REL(z2.Omega0, z.Omega0, 0);
  for (int k = 0; k < 32; k++) {
    ES_ASSERT_REL(z2.Zy[k], z.Zy[k], 0);
    ES_ASSERT_REL(l2.y[k], lc.y[k], 0);
  }
  /* The read cycle still integrates: state() between nodes works. */
  double s1[2], s2[2];
  assert_int_equal(es_limitcycle_state(&lc, 0.3, s1, &err), ES_OK);
  assert_int_equal(es_limitcycle_state(&l2, 0.3, s2, &err), ES_OK);
  ES_ASSERT_ABS(s2[0], s1[0], 1e-14);
  es_limitcycle_free(&l2);
  es_prc_free(&z2);
  /* Inconsistent files: Omega0 not 2π/T0, then a limitcycle-schema file. */
  assert_int_equal(es_h5_create(&h, path, "prc", &p, &err), ES_OK);
  assert_int_equal(es_store_write_cycle(h, &lc, &err), ES_OK);
  assert_int_equal(es_h5_write_double(h, "/Zx", z.Zx, 1, dims, "rad/um", &err), ES_OK);
  assert_int_equal(es_h5_write_double(h, "/Zy", z.Zy, 1, dims, "rad/(um*omega)", &err), ES_OK);
  assert_int_equal(es_h5_attr_double(h, "/", "Omega0", 1.01 * z.Omega0, &err), ES_OK);
  assert_int_equal(es_h5_attr_double(h, "/", "normalization_residual", z.residual, &err), ES_OK);
  assert_int_equal(es_h5_commit(h, &err), ES_OK);
  assert_int_equal(es_stage_prepare_cycle(&q, &l2, &z2, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "Omega0"));
  assert_int_equal(es_h5_create(&h, path, "limitcycle", &p, &err), ES_OK);
  assert_int_equal(es_store_write_cycle(h, &lc, &err), ES_OK);
  assert_int_equal(es_h5_commit(h, &err), ES_OK);
  assert_int_equal(es_stage_prepare_cycle(&q, &l2, &z2, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "bin/prc"));
  unlink(path);
  es_prc_free(&z);
  es_limitcycle_free(&lc);
}

ES_TEST_MAIN(es_test_setup_init, NULL, test_adjoint_mu1, test_direct_mu1, test_direct_small_mu,
             test_direct_relaxation, test_large_mu, test_weakly_nonlinear, test_force_scaling,
             test_spectrum, test_prepare)

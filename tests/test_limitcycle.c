/* Tests of the Rayleigh limit cycle: the μ = 1 oracles, the small- and
 * large-μ expansions of the period, the phase grid, the force hook and the
 * HDF5 round trip. The spectrum at μ = 1 is logged: it documents the
 * default n = 128. */
#include "es_test.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_h5.h"
#include "es_limitcycle.h"
#include "es_store.h"

#include "es_test_lc.h"

/* y'(φ) on the cycle, for locating the extremum of y. */
static double dy_at(double phi, void *vlc) {
  const es_limitcycle *lc = vlc;
  double q[2], F[2];
  es_err err;
  if (es_limitcycle_state(lc, phi, q, &err) != ES_OK) return NAN;
  es_limitcycle_field(lc, q, F);
  return F[1];
}

static void test_mu1_oracles(void **state) {
  (void)state;
  double t0 = es_test_now();
  es_limitcycle lc = es_test_cycle(1.0, 128, 1e-12);
  double t1 = es_test_now();
  ES_LOG("mu = 1, n = 128: compute %.2f ms", 1e3 * (t1 - t0));
  ES_LOG("T0 = %.17g (rel. err %.2g)", lc.T0, lc.T0 / 6.6632868593231301897 - 1);
  ES_LOG("x_max = %.17g (err %.2g)", lc.x_max, lc.x_max - 1.2544168353076);
  ES_LOG("floquet = %.17g (err %.2g)", lc.floquet, lc.floquet + 1.059376994841855);
  /* Oracle tolerances of the brief; observed errors are ~2e-13..5e-13 at
   * rtol = 1e-12. x_max is quoted with 14 digits. */
  ES_ASSERT_REL(lc.T0, 6.6632868593231301897, 1e-11);
  ES_ASSERT_ABS(lc.x_max, 1.2544168353076, 1e-10);
  ES_ASSERT_ABS(lc.floquet, -1.059376994841855, 1e-8);
  /* Phase origin at the maximum of x. */
  ES_ASSERT_REL(lc.x[0], lc.x_max, 0);
  ES_ASSERT_ABS(lc.y[0], 0.0, 0);
  for (int k = 0; k < lc.n; k++) {
    ES_ASSERT_REL(lc.phase[k], 2 * M_PI * k / lc.n, 2 * ES_EPS);
    assert_true(lc.x[k] <= lc.x_max);
  }
  /* Closing: one period from node 0 back to node 0. The integrator's global
   * error over a period, rtol·max|F|·(a few), is ~1e-12 here. */
  ES_LOG("closure |q(T0) - q(0)| = %.3g", lc.closure);
  assert_true(lc.closure <= 1e-11);
  es_limitcycle_flow *w;
  es_err err;
  assert_int_equal(es_limitcycle_flow_alloc(&w, &lc, 0, &err), ES_OK);
  double q[2] = {lc.x[0], lc.y[0]};
  assert_int_equal(es_limitcycle_flow_advance(w, q, NULL, lc.T0, &err), ES_OK);
  ES_ASSERT_ABS(q[0], lc.x[0], 1e-11);
  ES_ASSERT_ABS(q[1], lc.y[0], 1e-11);
  /* The section search from node 0 returns after exactly one period. */
  double q2[2] = {lc.x[0], lc.y[0]}, e;
  assert_int_equal(es_limitcycle_flow_to_section(w, q2, NULL, 2 * lc.T0, &e, &err), ES_OK);
  ES_ASSERT_REL(e, lc.T0, 1e-13);
  ES_ASSERT_REL(q2[0], lc.x_max, 1e-13);
  es_limitcycle_flow_free(w);
  /* max|y|: the minimum of y lies in (0, π), the maximum in (π, 2π); both
   * are roots of y'(φ), polished with Brent on es_limitcycle_state. */
  int kmin = 0, kmax = 0;
  for (int k = 0; k < lc.n; k++) {
    if (lc.y[k] < lc.y[kmin]) kmin = k;
    if (lc.y[k] > lc.y[kmax]) kmax = k;
  }
  double want = 2.00861986087484313651 / sqrt(3.0);
  int ks[2] = {kmin, kmax};
  gsl_root_fsolver *rs = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  for (int i = 0; i < 2; i++) {
    gsl_function g = {dy_at, &lc};
    double a = lc.phase[ks[i]] - 2 * M_PI / lc.n, b = lc.phase[ks[i]] + 2 * M_PI / lc.n;
    assert_int_equal(gsl_root_fsolver_set(rs, &g, a, b), GSL_SUCCESS);
    for (int it = 0; it < 100; it++) {
      gsl_root_fsolver_iterate(rs);
      a = gsl_root_fsolver_x_lower(rs);
      b = gsl_root_fsolver_x_upper(rs);
      if (b - a < 1e-14) break;
    }
    double qe[2];
    assert_int_equal(es_limitcycle_state(&lc, gsl_root_fsolver_root(rs), qe, &err), ES_OK);
    ES_LOG("extremum of y at phi = %.15f: |y| = %.17g (rel. err %.2g)", gsl_root_fsolver_root(rs),
           fabs(qe[1]), fabs(qe[1]) / want - 1);
    /* Integration from a node at rtol 1e-12 (observed ~1e-14). */
    ES_ASSERT_REL(fabs(qe[1]), want, 1e-12);
  }
  gsl_root_fsolver_free(rs);
  es_limitcycle_free(&lc);
}

/* T = 2π(1 + μ²/16 - 5μ⁴/3072 + c6 μ⁶ + ...): the residual after the μ⁴
 * term must scale like μ⁶. c6 = -431/884736 follows from inverting the van
 * der Pol frequency series 1 - μ²/16 + 17μ⁴/3072 + 35μ⁶/884736 (logged as a
 * consistency check only). */
static void test_small_mu_series(void **state) {
  (void)state;
  double mus[3] = {0.01, 0.05, 0.1}, res[3];
  for (int i = 0; i < 3; i++) {
    double m = mus[i];
    es_limitcycle lc = es_test_cycle(m, 16, 1e-14);
    double series = 2 * M_PI * (1 + m * m / 16 - 5 * pow(m, 4) / 3072);
    res[i] = lc.T0 - series;
    ES_LOG("mu = %g: T0 = %.17g, residual after mu^4 = %.4g, /mu^6 = %.6g (2 pi c6 = %.6g)", m,
           lc.T0, res[i], res[i] / pow(m, 6), -2 * M_PI * 431.0 / 884736.0);
    es_limitcycle_free(&lc);
  }
  /* μ = 0.01: μ⁶ term is 3e-15, below the integration error ~1e-14·T. */
  assert_true(fabs(res[0]) <= 1e-13);
  /* Scaling between 0.05 and 0.1: ratio 2⁶ = 64 up to the μ⁸ term (relative
   * O(μ²) = 1%) and integration error (~1e-14 of 4.8e-11). */
  ES_ASSERT_REL(res[2] / res[1], 64.0, 0.02);
  /* And the coefficient itself, to the μ⁸ correction. */
  ES_ASSERT_REL(res[2] / pow(0.1, 6), -2 * M_PI * 431.0 / 884736.0, 0.01);
}

/* Large μ: T = (3 - 2 ln 2)μ + 3α μ^(-1/3) - (2/3) ln μ/μ + O(1/μ) (the
 * van der Pol relaxation expansion; the Rayleigh period is the same since
 * w = √3 x' obeys van der Pol), α the first zero of Ai(-x). */
static void test_large_mu_asymptote(void **state) {
  (void)state;
  const double alpha = 2.338107410459767, lead = 3 - 2 * M_LN2;
  double mus[2] = {50, 100}, relmu[2], c[2];
  for (int i = 0; i < 2; i++) {
    double m = mus[i], t0 = es_test_now();
    es_limitcycle lc = es_test_cycle(m, 128, 1e-12);
    double dt = es_test_now() - t0;
    double rel = lc.T0 / (lead * m) - 1;
    relmu[i] = rel * pow(m, 4.0 / 3);
    double r = lc.T0 - lead * m - 3 * alpha * pow(m, -1.0 / 3);
    c[i] = r * m + 2.0 / 3 * log(m);
    ES_LOG("mu = %g: T0 = %.15g (%.1f ms), rel. dev. from (3-2ln2)mu = %.4g, times mu^(4/3) = %.5g "
           "(limit 3 alpha/(3-2ln2) = %.5g); (T - lead - 3 alpha mu^-1/3) mu + (2/3) ln mu = %.4f",
           m, lc.T0, 1e3 * dt, rel, relmu[i], 3 * alpha / lead, c[i]);
    /* The relative deviation is 3α/(3 - 2 ln 2) μ^(-4/3) up to the
     * -(2/3) ln μ/μ² term: 5% at μ = 50, 3% at μ = 100. */
    ES_ASSERT_REL(relmu[i], 3 * alpha / lead, 0.06);
    assert_true(lc.closure <= 1e-12 * 1e3 * lc.x_max);
    es_limitcycle_free(&lc);
  }
  /* Approaches the limit from below, as the negative next term says. */
  assert_true(relmu[0] < relmu[1] && relmu[1] < 3 * alpha / lead);
  /* What remains after the ln term is O(1/μ): μ·remainder is nearly the same
   * constant at 50 and 100 (drift O(μ^(-1/3) ln μ)). */
  ES_ASSERT_ABS(c[0] - c[1], 0.0, 0.1);
  assert_true(c[1] > -2 && c[1] < -1);
}

static void test_mu_range(void **state) {
  (void)state;
  double mus[3] = {1e-3, 300, 1000};
  for (int i = 0; i < 3; i++) {
    double t0 = es_test_now();
    es_limitcycle lc = es_test_cycle(mus[i], 128, 1e-12);
    ES_LOG("mu = %g: T0 = %.15g, x_max = %.15g, floquet = %.15g, closure %.2g (%.1f ms)", mus[i],
           lc.T0, lc.x_max, lc.floquet, lc.closure, 1e3 * (es_test_now() - t0));
    assert_true(lc.floquet < 0);
    /* Closure as a time error, |Δq| / |F(q0)| (|F(q0)| = x_max), relative to
     * T0: ~3e-15 observed at μ = 1000 (bsimp), bound 1e-12 = rtol. */
    assert_true(lc.closure / lc.x_max <= 1e-12 * lc.T0);
    if (mus[i] < 1) {
      /* Weakly nonlinear: amplitude 2/√3 and λ = -μ to O(μ²). */
      ES_ASSERT_REL(lc.x_max, 2 / sqrt(3.0), 1e-6);
      ES_ASSERT_REL(lc.floquet, -mus[i], 1e-6);
    } else {
      ES_ASSERT_REL(lc.T0, (3 - 2 * M_LN2) * mus[i], 0.01);
    }
    es_limitcycle_free(&lc);
  }
  es_limitcycle lc;
  es_err err;
  assert_int_equal(es_limitcycle_compute(&lc, 0.0, 128, 1e-12, NULL, NULL, &err), ES_EINVAL);
  assert_int_equal(es_limitcycle_compute(&lc, -1.0, 128, 1e-12, NULL, NULL, &err), ES_EINVAL);
  assert_int_equal(es_limitcycle_compute(&lc, 1.0, 7, 1e-12, NULL, NULL, &err), ES_EINVAL);
  assert_int_equal(strncmp(err.msg, "n: 7 ", 5), 0); /* the quantity; the CLI shows -n/--n */
}

/* A cycle computed again is the same bits (no state is carried between
 * calls: the stages and the maps rely on it); the time per cycle is logged
 * for the report (paper/lognumbers.sh), make bench measures speed. */
static void test_repeat_bitwise(void **state) {
  (void)state;
  int ns[2] = {128, 256};
  for (int i = 0; i < 2; i++) {
    es_limitcycle first = es_test_cycle(1.0, ns[i], 1e-12);
    double t0 = es_test_now();
    for (int r = 0; r < 10; r++) {
      es_limitcycle lc = es_test_cycle(1.0, ns[i], 1e-12);
      assert_true(lc.T0 == first.T0 && lc.floquet == first.floquet && lc.x_max == first.x_max);
      assert_memory_equal(lc.x, first.x, sizeof(double) * (size_t)ns[i]);
      assert_memory_equal(lc.y, first.y, sizeof(double) * (size_t)ns[i]);
      es_limitcycle_free(&lc);
    }
    ES_LOG("timing: mu = 1, n = %d: %.2f ms per cycle", ns[i], 1e2 * (es_test_now() - t0));
    es_limitcycle_free(&first);
  }
  double t0 = es_test_now();
  es_limitcycle lc = es_test_cycle(100.0, 128, 1e-12);
  ES_LOG("timing: mu = 100, n = 128: %.2f ms", 1e3 * (es_test_now() - t0));
  assert_true(isfinite(lc.T0) && lc.T0 > 0 && lc.floquet < 0);
  es_limitcycle_free(&lc);
}

static void test_state_between_nodes(void **state) {
  (void)state;
  es_limitcycle lc = es_test_cycle(1.0, 128, 1e-12);
  es_err err;
  double q[2];
  for (int k = 0; k < lc.n; k += 17) {
    assert_int_equal(es_limitcycle_state(&lc, lc.phase[k], q, &err), ES_OK);
    ES_ASSERT_REL(q[0], lc.x[k], 0);
    ES_ASSERT_REL(q[1], lc.y[k], 0);
  }
  /* Off-grid: a 64-point cycle interpolated with es_limitcycle_state must
   * hit the odd nodes of the 128-point cycle (independent integrations). */
  es_limitcycle lc64 = es_test_cycle(1.0, 64, 1e-12);
  double e = 0;
  for (int k = 1; k < lc.n; k += 2) {
    assert_int_equal(es_limitcycle_state(&lc64, lc.phase[k], q, &err), ES_OK);
    e = fmax(e, fmax(fabs(q[0] - lc.x[k]), fabs(q[1] - lc.y[k])));
  }
  ES_LOG("state() of the n = 64 cycle against the odd nodes of n = 128: %.2g", e);
  assert_true(e <= 1e-11);
  /* Periodic in φ, also for negative phases. */
  double a[2], b[2];
  assert_int_equal(es_limitcycle_state(&lc, 1.234, a, &err), ES_OK);
  assert_int_equal(es_limitcycle_state(&lc, 1.234 - 4 * M_PI, b, &err), ES_OK);
  ES_ASSERT_ABS(a[0], b[0], 1e-12);
  ES_ASSERT_ABS(a[1], b[1], 1e-12);
  assert_int_equal(es_limitcycle_state(&lc, NAN, a, &err), ES_EINVAL);
  es_limitcycle_free(&lc);
  es_limitcycle_free(&lc64);
}

/* Spectrum of x and y at μ = 1 on 256 points, |c_k|/|c_1|. The odd
 * harmonics fall below 1e-14 by k ≈ 45 (Z behaves alike, see test_prc), so
 * n = 128 resolves every harmonic up to its Nyquist limit 64 to the noise
 * floor, and the trapezoid rule for products of two such functions (Γ)
 * aliases only harmonics >= 128. Hence the default n = 128. */
static void spectrum(const double *f, int n, double c[]) {
  for (int k = 0; k <= n / 2; k++) {
    double re = 0, im = 0;
    for (int j = 0; j < n; j++) {
      re += f[j] * cos(2 * M_PI * (double)k * j / n);
      im -= f[j] * sin(2 * M_PI * (double)k * j / n);
    }
    c[k] = hypot(re, im) / n;
  }
}

static void test_spectrum_documents_n(void **state) {
  (void)state;
  const int n = 256;
  es_limitcycle lc = es_test_cycle(1.0, n, 1e-12);
  double c[n / 2 + 1];
  const double *f[2] = {lc.x, lc.y};
  const char *name[2] = {"x", "y"};
  for (int v = 0; v < 2; v++) {
    spectrum(f[v], n, c);
    char line[1024];
    int len = 0;
    for (int k = 1; k <= 61; k += 4) len += snprintf(line + len, sizeof line - len, " %d:%.1e", k, c[k] / c[1]);
    ES_LOG("mu = 1 spectrum |c_k/c_1| of %s:%s", name[v], line);
    double even = 0, high = 0;
    int k14 = 0;
    for (int k = 0; k <= n / 2; k++) {
      if (k % 2 == 0) even = fmax(even, c[k]);
      if (k >= 64) high = fmax(high, c[k] / c[1]);
      if (k % 2 == 1 && c[k] / c[1] >= 1e-14) k14 = k;
    }
    ES_LOG("%s: last odd harmonic above 1e-14: k = %d; max even %.1e; max k >= 64: %.1e", name[v],
           k14, even, high);
    /* Half-wave symmetry q(φ + π) = -q(φ) kills the even harmonics. */
    assert_true(even <= 1e-12);
    /* n = 128 is enough: nothing above the noise floor from k = 64 on. */
    assert_true(high <= 1e-13);
    assert_true(k14 < 64);
  }
  es_limitcycle_free(&lc);
}

/* f(x) = κx (es_test_linear_force): with s = √(1+κ) t and X = √(1+κ) x the equation becomes
 * Rayleigh in s with μ' = μ/√(1+κ), and y = dX/ds. So T = T0(μ')/√(1+κ),
 * x_max = x_max(μ')/√(1+κ), λ = √(1+κ) λ(μ'), y(φ) unchanged. */
static void test_force_hook_scaling(void **state) {
  (void)state;
  double kappas[2] = {0.5, 3.0}, mu = 1.3;
  for (int i = 0; i < 2; i++) {
    double kappa = kappas[i], s = sqrt(1 + kappa);
    es_limitcycle lb = es_test_cycle(mu / s, 128, 1e-12);
    es_limitcycle lf = es_test_linear_cycle(mu, 128, 1e-12, &kappa);
    ES_LOG("kappa = %g: T = %.17g, T0(mu/s)/s = %.17g", kappa, lf.T0, lb.T0 / s);
    ES_ASSERT_REL(lf.T0, lb.T0 / s, 1e-11);
    ES_ASSERT_REL(lf.x_max, lb.x_max / s, 1e-11);
    ES_ASSERT_REL(lf.floquet, lb.floquet * s, 1e-10);
    double e = 0;
    for (int k = 0; k < 128; k++) e = fmax(e, fmax(fabs(lf.x[k] - lb.x[k] / s), fabs(lf.y[k] - lb.y[k])));
    ES_LOG("kappa = %g: max grid deviation %.2g", kappa, e);
    assert_true(e <= 1e-11);
    es_limitcycle_free(&lf);
    /* The plain entry point (no derivative) gives the same cycle. */
    es_err err;
    assert_int_equal(es_limitcycle_compute(&lf, mu, 128, 1e-12, es_test_linear_force, &kappa, &err),
                     ES_OK);
    ES_ASSERT_REL(lf.T0, lb.T0 / s, 1e-11);
    es_limitcycle_free(&lf);
    es_limitcycle_free(&lb);
  }
}

static void test_h5_round_trip(void **state) {
  (void)state;
  es_limitcycle lc = es_test_cycle(2.0, 32, 1e-12), back;
  char path[] = "/tmp/es_lc_test_XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  close(fd);
  es_err err;
  es_h5 *h;
  assert_int_equal(es_h5_create(&h, path, "limitcycle", NULL, &err), ES_OK);
  assert_int_equal(es_store_write_cycle(h, &lc, &err), ES_OK);
  assert_int_equal(es_h5_commit(h, &err), ES_OK);
  assert_int_equal(es_store_read_cycle(&back, path, 1e-12, &err), ES_OK);
  assert_int_equal(back.n, 32);
  ES_ASSERT_REL(back.T0, lc.T0, 0);
  ES_ASSERT_REL(back.mu, 2.0, 0);
  ES_ASSERT_REL(back.floquet, lc.floquet, 0);
  for (int k = 0; k < 32; k++) ES_ASSERT_REL(back.x[k], lc.x[k], 0);
  es_limitcycle_free(&back);
  /* Wrong schema is refused with the option named. */
  assert_int_equal(es_h5_create(&h, path, "prc", NULL, &err), ES_OK);
  assert_int_equal(es_store_write_cycle(h, &lc, &err), ES_OK);
  assert_int_equal(es_h5_commit(h, &err), ES_OK);
  assert_int_equal(es_store_read_cycle(&back, path, 1e-12, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "-i/--input"));
  unlink(path);
  es_limitcycle_free(&lc);
}

ES_TEST_MAIN(es_test_setup_init, NULL, test_mu1_oracles, test_small_mu_series, test_large_mu_asymptote,
             test_mu_range, test_repeat_bitwise, test_state_between_nodes, test_spectrum_documents_n,
             test_force_hook_scaling, test_h5_round_trip)

/* Tests of es_lock, the convergence criterion, on records with known
 * answers: the linear law near a stable root (locks once the record covers
 * the window, not before), near an unstable root (never locks), a
 * saddle-node bottleneck (the rate has a floor: no lock), a steady drift
 * through 2π (drifting when the state is asked, running otherwise), the
 * time cap, noise below the significance of the slope, and the line fit. */
#include "es_test.h"

#include <stdlib.h>

#include "es_lock.h"

static const es_lock_config CFG = {.tol = 1e-3, .efolds = 3, .stop = ES_LOCK_STOP_STATE};

/* Samples every dt of Δφ(t) = φ* + a e^{st}, R = s a e^{st}, error e. */
static es_lock_verdict feed_linear(es_lock *L, double s, double a, double dt, int n, double e,
                                   int *at) {
  es_err err;
  assert_int_equal(es_lock_init(L, &CFG, &err), ES_OK);
  *at = -1;
  for (int i = 0; i < n; i++) {
    double t = i * dt, x = a * exp(s * t);
    es_lock_sample smp = {t, 1.0 + x, s * x, e, 1e-15};
    assert_int_equal(es_lock_push(L, &smp, &err), ES_OK);
    if (L->verdict != ES_LOCK_RUNNING && *at < 0) *at = i;
  }
  return L->verdict;
}

/* Expected: near a stable root (s = -1e-4) from 0.05 rad away, sampled
 * every 0.5/|s|: the lock is declared at the first sample that is within
 * tol (|R|/κ <= tol, Δφ within tol) and has a sample at least 3/κ before it
 * within tol too, i.e. ln(0.05/1e-3)/0.5 = 7.8 -> sample 8 enters the band,
 * sample 14 (3/κ = 6 samples later) locks; κ is measured to the rounding
 * of Δφ = 1 + x near the lock (differences ~1e-5 of numbers ~1: 1e-6). */
static void test_stable_root_locks_after_window(void **state) {
  (void)state;
  es_lock L;
  int at;
  assert_int_equal(feed_linear(&L, -1e-4, 0.05, 5000, 40, 1e-14, &at), ES_LOCK_LOCKED);
  ES_LOG("locked at sample %d, slope %.6g, window %.6g", at, L.slope, L.window);
  assert_int_equal(at, 14);
  ES_ASSERT_REL(L.slope, -1e-4, 1e-6);
  ES_ASSERT_REL(L.window, 3e4, 1e-6);
  es_lock_free(&L);
}

/* Expected: next to an unstable root (s = +1e-4) from 1e-6 rad, the
 * deviation grows; the measured slope is positive and nothing locks while
 * Δφ stays within tol (the first 9 samples) or after. */
static void test_unstable_root_never_locks(void **state) {
  (void)state;
  es_lock L;
  int at;
  assert_int_equal(feed_linear(&L, 1e-4, 1e-6, 5000, 14, 1e-14, &at), ES_LOCK_RUNNING);
  assert_true(L.slope > 0);
  es_lock_free(&L);
  /* from below the noise: rates insignificant, no slope, no lock */
  assert_int_equal(feed_linear(&L, 1e-4, 1e-12, 5000, 10, 1e-12, &at), ES_LOCK_RUNNING);
  assert_true(isnan(L.slope));
  es_lock_free(&L);
}

/* Expected: a bottleneck R = r0 + c (Δφ - φm)² with r0 = 1e-9 > 0 (no root;
 * the flow passes slowly) is not a lock: the rate has a floor, Δφ leaves
 * the tolerance band before the window (3/κ) is covered. Integrated exactly:
 * Δφ - φm = √(r0/c) tan(√(r0 c) (t - t0)). */
static void test_bottleneck_is_not_a_lock(void **state) {
  (void)state;
  es_lock L;
  es_err err;
  assert_int_equal(es_lock_init(&L, &CFG, &err), ES_OK);
  double r0 = 1e-9, c = 1e-4, w = sqrt(r0 * c), t0 = 0;
  for (int i = -60; i <= 60; i++) {
    double t = i * 0.05 / w, u = sqrt(r0 / c) * tan(w * (t - t0));
    if (fabs(w * t) >= 1.5) continue;
    es_lock_sample smp = {t + 1e6, 0.5 + u, r0 + c * u * u, 1e-15, 1e-15};
    assert_int_equal(es_lock_push(&L, &smp, &err), ES_OK);
  }
  ES_LOG("bottleneck: verdict %d, last slope %.3g", L.verdict, L.slope);
  assert_int_equal(L.verdict, ES_LOCK_RUNNING);
  es_lock_free(&L);
}

/* Expected: a steady drift R = 1e-3 is DRIFTING once Δφ has moved 2π when
 * only the state is asked, still RUNNING with stop = locked; the cap makes
 * it DRIFTING; a verdict stays. */
static void test_drift_and_cap(void **state) {
  (void)state;
  es_err err;
  for (int stop = ES_LOCK_STOP_LOCKED; stop <= ES_LOCK_STOP_STATE; stop++) {
    es_lock_config c = CFG;
    c.stop = (es_lock_stop)stop;
    es_lock L;
    assert_int_equal(es_lock_init(&L, &c, &err), ES_OK);
    int at = -1;
    for (int i = 0; i < 80; i++) {
      es_lock_sample smp = {i * 100.0, -3 + 1e-3 * i * 100.0, 1e-3, 1e-12, 1e-12};
      assert_int_equal(es_lock_push(&L, &smp, &err), ES_OK);
      if (L.verdict != ES_LOCK_RUNNING && at < 0) at = i;
    }
    if (stop == ES_LOCK_STOP_STATE) {
      assert_int_equal(L.verdict, ES_LOCK_DRIFTING);
      assert_int_equal(at, 63); /* 0.1 rad a sample: 2π after 63 */
    } else {
      assert_int_equal(L.verdict, ES_LOCK_RUNNING);
      es_lock_cap(&L);
      assert_int_equal(L.verdict, ES_LOCK_DRIFTING);
    }
    es_lock_free(&L);
  }
}

/* Expected: rates whose differences stay below 10 standard errors give no
 * slope, so no lock, however flat the record. */
static void test_noise_gives_no_slope(void **state) {
  (void)state;
  es_lock L;
  es_err err;
  assert_int_equal(es_lock_init(&L, &CFG, &err), ES_OK);
  for (int i = 0; i < 50; i++) {
    es_lock_sample smp = {i * 1000.0, 2.0 + 1e-9 * (i % 3), 1e-10 * ((i * 7) % 5 - 2), 1e-10, 1e-9};
    assert_int_equal(es_lock_push(&L, &smp, &err), ES_OK);
  }
  assert_true(isnan(L.slope));
  assert_int_equal(L.verdict, ES_LOCK_RUNNING);
  es_lock_free(&L);
}

/* Expected: the fit of an exact line returns its slope and end value to
 * rounding, error 0 (n > 2) or 0 by definition (n = 2); bad inputs refused. */
static void test_fit_line(void **state) {
  (void)state;
  double t[5] = {1e6, 1e6 + 6.5, 1e6 + 13, 1e6 + 19.5, 1e6 + 26}, y[5], b, e, end;
  es_err err;
  for (int i = 0; i < 5; i++) y[i] = 3.0 - 2e-5 * (t[i] - 1e6);
  assert_int_equal(es_lock_fit_line(t, y, 5, &b, &e, &end, NULL, &err), ES_OK);
  ES_ASSERT_REL(b, -2e-5, 1e-9);
  ES_ASSERT_ABS(end, y[4], 1e-14);
  assert_true(e < 1e-12);
  assert_int_equal(es_lock_fit_line(t, y, 1, &b, &e, &end, NULL, &err), ES_EINVAL);
  double same[2] = {1, 1};
  assert_int_equal(es_lock_fit_line(same, y, 2, &b, &e, &end, NULL, &err), ES_EINVAL);
  es_lock L;
  es_lock_config bad = CFG;
  bad.tol = 0;
  assert_int_equal(es_lock_init(&L, &bad, &err), ES_EINVAL);
  bad = CFG;
  bad.efolds = NAN;
  assert_int_equal(es_lock_init(&L, &bad, &err), ES_EINVAL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_stable_root_locks_after_window),
      cmocka_unit_test(test_unstable_root_never_locks),
      cmocka_unit_test(test_bottleneck_is_not_a_lock),
      cmocka_unit_test(test_drift_and_cap),
      cmocka_unit_test(test_noise_gives_no_slope),
      cmocka_unit_test(test_fit_line),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}

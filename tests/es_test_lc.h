/* Limit cycles and phase sensitivities computed by a test itself (besides
 * or instead of the shared fixture of es_test_cycle.h): computed or the test
 * fails with the message; the linear force f(x) = κx of the force-hook
 * tests. */
#ifndef ES_TEST_LC_H
#define ES_TEST_LC_H


#include "es_test.h"

#include "es_limitcycle.h"
#include "es_prc.h"

/* The cycle at (mu, n, rtol), no force. */
static inline es_limitcycle es_test_cycle(double mu, int n, double rtol) {
  es_limitcycle lc;
  es_err err;
  es_err_clear(&err);
  es_status s = es_limitcycle_compute(&lc, mu, n, rtol, NULL, NULL, &err);
  if (s != ES_OK) print_error("%s\n", err.msg);
  assert_int_equal(s, ES_OK);
  return lc;
}

/* Z of lc by the adjoint method at rtol. */
static inline es_prc es_test_adjoint(const es_limitcycle *lc, double rtol) {
  es_prc z;
  es_err err;
  es_err_clear(&err);
  es_status s = es_prc_adjoint(lc, rtol, &z, &err);
  if (s != ES_OK) print_error("%s\n", err.msg);
  assert_int_equal(s, ES_OK);
  return z;
}

/* f(x) = κx and f'(x) = κ, κ = *(double *)ctx. */
static inline double es_test_linear_force(double x, void *ctx) { return *(double *)ctx * x; }
static inline double es_test_linear_dforce(double x, void *ctx) {
  (void)x;
  return *(double *)ctx;
}

/* The cycle at (mu, n, rtol) with the force f(x) = κx and its derivative
 * (es_limitcycle_compute_ext), *kappa = κ. */
static inline es_limitcycle es_test_linear_cycle(double mu, int n, double rtol, double *kappa) {
  es_limitcycle lc;
  es_err err;
  es_err_clear(&err);
  es_status s = es_limitcycle_compute_ext(&lc, mu, n, rtol, es_test_linear_force,
                                          es_test_linear_dforce, kappa, &err);
  if (s != ES_OK) print_error("%s\n", err.msg);
  assert_int_equal(s, ES_OK);
  return lc;
}

#endif

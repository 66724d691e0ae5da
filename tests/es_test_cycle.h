/* The fixture shared by the tests that need the paper's limit cycle and its
 * phase sensitivity: P (defaults), LC and Z, set up once per test group by
 * es_test_cycle_setup (a group setup; a file with more to set up calls it
 * from its own) and freed by es_test_cycle_teardown. */
#ifndef ES_TEST_CYCLE_H
#define ES_TEST_CYCLE_H

#include "es_error.h"
#include "es_limitcycle.h"
#include "es_params.h"
#include "es_prc.h"

static es_params P;
static es_limitcycle LC;
static es_prc Z;

static inline int es_test_cycle_setup(void **state) {
  (void)state;
  es_err err;
  if (es_init(&err) != ES_OK) return -1;
  es_params_default(&P);
  if (es_limitcycle_compute(&LC, P.mu, P.n, P.rtol, NULL, NULL, &err) != ES_OK) return -1;
  if (es_prc_adjoint(&LC, P.rtol, &Z, &err) != ES_OK) return -1;
  return 0;
}

static inline int es_test_cycle_teardown(void **state) {
  (void)state;
  es_prc_free(&Z);
  es_limitcycle_free(&LC);
  return 0;
}

#endif

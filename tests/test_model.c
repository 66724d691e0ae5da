/* Tests of the model tiers: `auto` never exceeds its declared error against
 * the full (dynamic) model on a sample of configurations, and it is cheaper
 * where it can be (fewer evaluations of the compliance). */
#include "es_test.h"

#include <stdlib.h>
#include <string.h>

#include "es_model.h"
#include "es_params.h"

#include "es_test_cycle.h"

static void test_parse(void **state) {
  (void)state;
  es_model m;
  es_err err;
  assert_int_equal(es_model_parse("far-field", &m, &err), ES_OK);
  assert_int_equal(m, ES_MODEL_FAR_FIELD);
  assert_int_equal(es_model_parse("exact", &m, &err), ES_EINVAL);
  assert_int_equal(strncmp(err.msg, "model: ", 7), 0); /* the CLI shows --model */
}

static void test_auto_meets_declared_error(void **state) {
  (void)state;
  es_model_workspace *mw, *ref;
  es_err err;
  assert_int_equal(es_model_workspace_alloc(&mw, &LC, &Z, P.cheb, &err), ES_OK);
  assert_int_equal(es_model_workspace_alloc(&ref, &LC, &Z, P.cheb, &err), ES_OK);
  double cells[][3] = {{M_PI / 2, M_PI / 2, 2},  {0, 0, 2.5},       {M_PI / 2, 0, 2},
                       {0.55, 0.55, 2.5},        {0.3, 1.2, 3},     {1.0, 2.6, 6},
                       {0.3, 1.2, 20},           {M_PI / 2, M_PI / 2, 50}, {M_PI / 2, 0, 1000},
                       {0.7, 2.0, 1e4},          {0.4, 0.9, 6}};
  int ncell = sizeof cells / sizeof cells[0];
  double tols[] = {1e-2, 1e-4, 1e-6, 1e-9};
  double k = es_params_stiffness(&P);
  long cheap = 0;
  for (int c = 0; c < ncell; c++) {
    es_pair g;
    es_params_pair(&g, &P);
    es_compliance_pair_set(&g, cells[c][0], cells[c][1], cells[c][2] * P.l);
    es_model_choice ch;
    assert_int_equal(es_model_compute(ref, &g, k, ES_MODEL_DYNAMIC, 0, 1, &ch, &err), ES_OK);
    const es_gamma_result *r = es_model_result(ref);
    for (int t = 0; t < 4; t++) {
      assert_int_equal(es_model_compute(mw, &g, k, ES_MODEL_AUTO, tols[t], 1, &ch, &err), ES_OK);
      const es_gamma_result *a = es_model_result(mw);
      double worst = 0;
      for (int i = 0; i < 512; i++) {
        double x = -M_PI + 2 * M_PI * i / 512;
        double e = fabs(es_gamma_eval(a, 0, x, NULL) - es_gamma_eval(r, 0, x, NULL));
        if (e > worst) worst = e;
      }
      double actual = worst / r->dGamma;
      ES_LOG("cell (%.2f, %.2f, d/l %g) tol %.0e: %-9s estimate %.2e, actual %.2e, %ld M evals",
             cells[c][0], cells[c][1], cells[c][2], tols[t], es_model_name(ch.used),
             ch.error_estimate, actual, ch.m_evaluations);
      assert_true(actual <= tols[t]);
      assert_true(actual <= ch.error_estimate || ch.used == ES_MODEL_DYNAMIC);
      if (ch.used != ES_MODEL_DYNAMIC) cheap++;
    }
  }
  /* a cheaper tier serves every cell but the one at the state boundary at
   * 1e-2, and the far cells at tighter tolerances too */
  assert_true(cheap >= (ncell - 1) + 3);
  es_model_workspace_free(mw);
  es_model_workspace_free(ref);
}

ES_TEST_MAIN(es_test_cycle_setup, es_test_cycle_teardown, test_parse,
             test_auto_meets_declared_error)

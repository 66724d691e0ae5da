/* Γ workspaces for the tests of es_gamma and of its users: allocated or the
 * test fails with the message, and a Γ set by hand (one Fourier mode and a
 * constant) for the root finding and classification on synthetic series. */
#ifndef ES_TEST_GAMMA_H
#define ES_TEST_GAMMA_H

#include "es_test.h"

#include "es_gamma.h"

/* A workspace for lc and z at Chebyshev degree cheb. */
static inline es_gamma_workspace *es_test_gamma_workspace(const es_limitcycle *lc,
                                                          const es_prc *z, int cheb) {
  es_gamma_workspace *ws = NULL;
  es_err err;
  if (es_gamma_workspace_alloc(&ws, lc, z, cheb, &err) != ES_OK) {
    print_error("%s\n", err.msg);
    fail();
  }
  return ws;
}

/* Γ = Γ2 set by hand in ws's result and analysed: c_0 = c0 and c_m = re + i im,
 * all else 0, with Γ(x) = c_0 + Σ 2 Re(c_m e^{imx}). */
static inline const es_gamma_result *es_test_gamma_synthetic(es_gamma_workspace *ws, double c0,
                                                             int m, double re, double im) {
  es_gamma_result *r = es_gamma_workspace_result(ws);
  for (int i = 0; i < r->nmodes; i++) r->g1re[i] = r->g1im[i] = r->g2re[i] = r->g2im[i] = 0;
  r->g2re[0] = c0;
  r->g2re[m] = re;
  r->g2im[m] = im;
  es_err err;
  assert_int_equal(es_gamma_analyse(ws, &err), ES_OK);
  return r;
}

#endif

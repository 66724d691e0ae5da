/* dgamma: ΔΓ of the paper's scene A (θ1 = θ2 = π/2, d = 2l) through the core
 * library only, with the defaults of bin/gamma (so the two agree bit for bit).
 * Build: cc examples/dgamma.c $(pkg-config --cflags --libs elastosync) -o dgamma */
#include <stdio.h>

#include "es_compliance.h"
#include "es_defaults.h"
#include "es_gamma.h"
#include "es_greens.h"

#define PI 3.14159265358979323846 /* M_PI is not ISO C */

int main(void) {
  es_err err;
  es_limitcycle lc = {0};
  es_prc z = {0};
  es_gamma_workspace *ws = NULL;
  /* the half-space with the paper's values and the stages' numerical defaults (es_defaults.h) */
  es_substrate medium;
  es_substrate_init(&medium, &es_greens_halfspace, ES_PAPER_SIGMA, ES_PAPER_NU, ES_PAPER_E);
  double l = ES_PAPER_L, k = es_compliance_stiffness(ES_PAPER_SIGMA, ES_PAPER_KPRIME);
  es_pair g;
  es_compliance_pair_init(&g, &medium, l, ES_DEFAULT_FAR_SWITCH, PI / 2, PI / 2, 2 * l);
  es_err_clear(&err);
  es_status s = es_init(&err);
  if (s == ES_OK) s = es_limitcycle_compute(&lc, ES_PAPER_MU, ES_DEFAULT_N, ES_DEFAULT_RTOL, NULL,
                                            NULL, &err);
  if (s == ES_OK) s = es_prc_adjoint(&lc, ES_DEFAULT_RTOL, &z, &err);
  if (s == ES_OK) s = es_gamma_workspace_alloc(&ws, &lc, &z, ES_DEFAULT_CHEB, &err);
  if (s == ES_OK) s = es_gamma_compute(ws, &g, k, ES_GEOMETRY_DYNAMIC, 1.0, &err);
  if (s == ES_OK) printf("dGamma = %.17g\n", es_gamma_workspace_result(ws)->dGamma);
  else fprintf(stderr, "dgamma: %s\n", err.msg);
  es_gamma_workspace_free(ws);
  es_prc_free(&z);
  es_limitcycle_free(&lc);
  return s == ES_OK ? 0 : 1;
}

/* es_model: model tiers for Γ. Each computation declares the accuracy it
 * needs; `auto` picks the cheapest tier that meets it and records an error
 * estimate, measured as max_Δφ |Γ_tier - Γ_dynamic| / ΔΓ.
 *   far-field: dynamic geometry with the point-dipole M12(X1, X2) (∝ d⁻³) and
 *              the full self-compliances, no Bessel sums for the interaction
 *              (a priori error from the multipole remainder,
 *              ~((l + 2x_max)² + 4σ²)/d²);
 *   frozen:    M at X = 0 (1 evaluation of M);
 *   dynamic:   the full model, M(X1, X2) (Chebyshev degree p: (p+1)² of M).
 * The dynamic correction of a cheaper tier is estimated with a degree-2
 * expansion (9 evaluations of M), doubled for safety. */
#ifndef ES_MODEL_H
#define ES_MODEL_H

#include "es_compliance.h"
#include "es_error.h"
#include "es_gamma.h"

typedef enum {
  ES_MODEL_DYNAMIC = 0,
  ES_MODEL_FROZEN = 1,
  ES_MODEL_FAR_FIELD = 2,
  ES_MODEL_AUTO = 3
} es_model;

typedef struct {
  es_model used;
  double error_estimate; /* relative to ΔΓ; 0 for the full model */
  long m_evaluations;    /* evaluations of the compliance (cost measure) */
} es_model_choice;

es_status es_model_parse(const char *name, es_model *out, es_err *err);
const char *es_model_name(es_model m);

typedef struct es_model_workspace es_model_workspace;
es_status es_model_workspace_alloc(es_model_workspace **mw, const es_limitcycle *lc,
                                   const es_prc *z, int cheb, es_err *err);
void es_model_workspace_free(es_model_workspace *mw);
/* The result of the tier that was used. */
es_gamma_result *es_model_result(es_model_workspace *mw);
/* Γ with the given tier (ES_MODEL_AUTO: cheapest meeting tolerance). */
es_status es_model_compute(es_model_workspace *mw, const es_pair *g, double k, es_model model,
                           double tolerance, double scale, es_model_choice *choice,
                           es_err *err);
/* max_x |Γ_a(x) - Γ_b(x)| bounded by the coefficient differences. */
double es_model_series_distance(const es_gamma_result *a, const es_gamma_result *b);

#endif

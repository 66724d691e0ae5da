/* es_model: model tiers for Γ. Each computation declares the accuracy it
 * needs; `auto` picks the cheapest tier that meets it and records an error
 * estimate, measured as max_Δφ |Γ_tier - Γ_dynamic| / ΔΓ.
 *   far-field: dynamic geometry with the point-dipole M12(X1, X2) (∝ d⁻³) and
 *              the full self-compliances, no Bessel sums for the interaction
 *              (a priori error from the multipole remainder,
 *              ~((l + 2x_max)² + 4σ²)/d²);
 *   frozen:    M at X = 0 (1 evaluation of M);
 *   dynamic:   the full model, M(X1, X2) (Chebyshev degree p: (p+1)² of M).
 * The dynamic correction of a cheaper tier is estimated with a degree-3
 * expansion (16 evaluations of M), doubled for safety (degree 2 misses the
 * cubic terms that carry it, see es_model.c). On a layer, auto may also put
 * the half-space in its place where the two degree-3 Γ differ by less than
 * half the tolerance (doubled, as above); far-field needs the substrate's
 * point-dipole law (es_substrate far_power), which a layer lacks. */
#ifndef ES_MODEL_H
#define ES_MODEL_H

#include "es_compliance.h"
#include "es_error.h"
#include "es_gamma.h"

/* Chebyshev degree of the dynamic estimate of the frozen tier. */
#define ES_MODEL_LOW_DEGREE 3

typedef enum {
  ES_MODEL_DYNAMIC = 0,
  ES_MODEL_FROZEN = 1,
  ES_MODEL_FAR_FIELD = 2,
  ES_MODEL_AUTO = 3
} es_model;

typedef struct {
  es_model used;
  double error_estimate; /* relative to ΔΓ; 0 for the full model (plus substrate_estimate
                          * when the half-space stood in for the substrate) */
  long m_evaluations;    /* evaluations of the compliance (cost measure) */
  /* auto on a substrate other than the half-space (a layer): the estimated
   * effect on Γ, relative to ΔΓ, of the half-space of the same σ, ν, E in
   * its place, and whether it was used (estimate <= tolerance/2; the tier
   * then gets the rest of the tolerance). 0, 0 otherwise. */
  double substrate_estimate;
  int halfspace;
} es_model_choice;

/* "dynamic", "frozen", "far-field" or "auto" into *out; ES_EINVAL (naming
 * --model) for anything else, including NULL. */
es_status es_model_parse(const char *name, es_model *out, es_err *err);
/* The name es_model_parse accepts for m (static string). */
const char *es_model_name(es_model m);

typedef struct es_model_workspace es_model_workspace;
/* Two Γ workspaces (degree cheb for the result, ES_MODEL_LOW_DEGREE for the dynamic
 * estimate) for lc and z; errors of es_gamma_workspace_alloc, ES_ENOMEM. */
es_status es_model_workspace_alloc(es_model_workspace **mw, const es_limitcycle *lc,
                                   const es_prc *z, int cheb, es_err *err);
/* Frees the workspace (NULL: no-op). */
void es_model_workspace_free(es_model_workspace *mw);
/* The result of the tier that was used (owned by mw). */
es_gamma_result *es_model_result(es_model_workspace *mw);
/* Γ for g with the given tier (ES_MODEL_AUTO: the cheapest whose estimated
 * error, relative to ΔΓ, is <= tolerance; on a layer possibly with the
 * half-space), stiffness k [nN/µm] and coupling scale; *choice records the
 * tier, its estimate, the substrate choice and the cost. ES_EINVAL
 * ("model: ...") for far-field on a substrate without a point-dipole law;
 * errors of es_gamma_compute(_custom) (ES_EINVAL for a singular or
 * indefinite M). */
es_status es_model_compute(es_model_workspace *mw, const es_pair *g, double k, es_model model,
                           double tolerance, double scale, es_model_choice *choice,
                           es_err *err);
/* An upper bound of max_x |Γ_a(x) - Γ_b(x)|: |Δc_0| + 2 Σ_{m>=1} |Δc_m| over
 * the Fourier coefficients of Γ both results have. */
double es_model_series_distance(const es_gamma_result *a, const es_gamma_result *b);

#endif

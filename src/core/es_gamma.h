/* es_gamma: the phase-coupling function of two cells,
 *   Γ1(Δφ) = ⟨Zy(ψ) (-F̂1^int(X0(ψ), X0(ψ+Δφ)))⟩_ψ,
 *   Γ2(Δφ) = ⟨Zy(ψ+Δφ) (-F̂2^int(X0(ψ), X0(ψ+Δφ)))⟩_ψ,   Γ = Γ2 - Γ1,
 * its roots, their stability, ΔΓ and the paper's state classification.
 *
 * Method. The interaction coefficient m(X1, X2) = (M⁻¹)12 is smooth in the
 * extensions, so c = m·X2 and g = m·X1 are expanded in Chebyshev polynomials
 * T_a(ξ1) T_b(ξ2) on the cycle's range of X (exact at degree 1 for the
 * frozen geometry). Each ψ-average then becomes a sum of cross-correlations
 * of cycle-only functions, Zy·T_a(X0) and T_b(X0), whose Fourier spectra the
 * workspace computes once. Per configuration the cost is (p+1)² evaluations
 * of M plus (p+1)²·n/2 complex products; Γ comes out as a trigonometric
 * series, the spectral interpolant on which roots are polished
 * (doc/model.md §8-§10). Γ, Γ1, Γ2 and Ω are in rad per unit time (1/ω). */
#ifndef ES_GAMMA_H
#define ES_GAMMA_H

#include "es_compliance.h"
#include "es_error.h"
#include "es_limitcycle.h"
#include "es_phase.h"
#include "es_prc.h"

/* MULTISTABLE: stable roots that lock differently (es_gamma_classify_stable). */
typedef enum {
  ES_STATE_IN_PHASE = 0,
  ES_STATE_ANTI_PHASE = 1,
  ES_STATE_INTERMEDIATE = 2,
  ES_STATE_MULTISTABLE = 3
} es_state;
/* Number of state codes (counts arrays). */
#define ES_STATE_COUNT 4

typedef struct es_gamma_workspace es_gamma_workspace;

/* The coupling of a pair, for the modules that evaluate Γ over many
 * configurations (state maps, distance sweeps). */
typedef struct {
  double k;              /* cell stiffness k = 2πσ²k' [nN/µm] */
  es_geometry geometry;  /* dynamic or frozen poles */
  double coupling_scale; /* multiplies the interaction force (1: the model) */
  int cheb;              /* Chebyshev degree in X (dynamic geometry) */
} es_gamma_config;

typedef struct {
  int nmodes;                  /* Fourier modes m = 0..nmodes-1 */
  double *g1re, *g1im;         /* Γ1 coefficients: Γ1(x) = Σ_m c_m e^{imx} + c.c. */
  double *g2re, *g2im;
  double *gre, *gim;           /* Γ = Γ2 - Γ1 */
  double Omega;                /* Ω0 + ⟨Zy·(-F̂_self)⟩ (single-cell self-response) */
  double dGamma, Gamma_max, Gamma_min;
  int nstable, nunstable;
  double *stable, *unstable;   /* roots in (-π, π], ascending */
  double *slope_stable, *slope_unstable; /* Γ' at the roots */
  double dphi_star;            /* stable root with the widest basin; NAN if none */
  es_state state;
} es_gamma_result;

/* A workspace for the cycle lc and its Z (same grid of n >= 8 points; both
 * may be freed once this returns), Chebyshev degree cheb in [1, 64] for the
 * dynamic geometry. One workspace per thread. ES_EINVAL if lc or z is
 * missing, their grids differ or are too small, cheb is out of range, a
 * value is not finite or the cycle has zero amplitude; ES_ENOMEM; ES_EFAIL
 * if a GSL FFT fails. *ws is NULL on error. */
es_status es_gamma_workspace_alloc(es_gamma_workspace **ws, const es_limitcycle *lc,
                                   const es_prc *z, int cheb, es_err *err);
/* Frees the workspace and its result (NULL: no-op). */
void es_gamma_workspace_free(es_gamma_workspace *ws);
/* The result of the last computation, owned by the workspace (valid until
 * the next computation or es_gamma_workspace_free). */
es_gamma_result *es_gamma_workspace_result(es_gamma_workspace *ws);
/* The number n of phase points of the workspace. */
int es_gamma_workspace_n(const es_gamma_workspace *ws);
/* The Chebyshev degree p of the workspace. */
int es_gamma_workspace_degree(const es_gamma_workspace *ws);

/* Γ for the configuration g: k = 2πσ²k' [nN/µm]; scale multiplies the
 * interaction force (1: the model). Fills the workspace's result:
 * coefficients of Γ1, Γ2, Γ, Ω, ΔΓ, roots, Δφ* and state. ES_EINVAL if
 * k <= 0, a self-compliance is not positive, or M is singular or indefinite
 * at a Chebyshev node (cells too close); ES_EFAIL if an FFT fails. The
 * result is undefined on error. */
es_status es_gamma_compute(es_gamma_workspace *ws, const es_pair *g, double k,
                           es_geometry geometry, double scale, es_err *err);
/* Same with another model of the interaction coefficient m(X1, X2)
 * [nN/µm]: coef(ctx, X1, X2, &m, err) with X in µm, returning an es_status
 * (e.g. the far-field compliance); g still supplies the self-response for
 * Ω. Errors of coef are passed on. */
typedef es_status (*es_gamma_coefficient_fn)(void *ctx, double X1, double X2, double *m,
                                             es_err *err);
es_status es_gamma_compute_custom(es_gamma_workspace *ws, const es_pair *g,
                                  es_gamma_coefficient_fn coef, void *ctx, double k,
                                  es_geometry geometry, double scale, es_err *err);
/* Reference method: m(X0(ψ_i), X0(ψ_j)) at all n² node pairs, direct sums
 * (cost n² evaluations of M; used to validate the Chebyshev method). Same
 * result and errors as es_gamma_compute, plus ES_ENOMEM. */
es_status es_gamma_compute_nodal(es_gamma_workspace *ws, const es_pair *g, double k,
                                 es_geometry geometry, double scale, es_err *err);

/* Recomputes Γ = Γ2 - Γ1, ΔΓ, the roots and the state from the Γ1, Γ2
 * coefficients in the workspace's result (tests set them by hand); the
 * rules are those of doc/model.md §9. ES_EFAIL if the inverse FFT fails. */
es_status es_gamma_analyse(es_gamma_workspace *ws, es_err *err);
/* Evaluates a series of the result at dphi [rad]: which = 0 (Γ), 1 (Γ1),
 * 2 (Γ2); *deriv receives its derivative in Δφ unless deriv is NULL. */
double es_gamma_eval(const es_gamma_result *r, int which, double dphi, double *deriv);
/* The paper's rule: in-phase |Δφ*| < 0.1, anti-phase |π - |Δφ*|| < 0.1
 * (Δφ* in rad, wrapped first), intermediate otherwise and for NaN (no stable
 * root). */
es_state es_gamma_classify(double dphi_star);
/* The state from all n stable roots [rad] (Δφ* the widest basin's): with
 * one stable root, or roots whose magnitudes |Δφ| (wrapped) all lie within
 * 0.1 rad of |Δφ*| (the mirror pair ±Δφ is one lock with the cells
 * exchanged), the paper's rule es_gamma_classify(Δφ*); otherwise
 * ES_STATE_MULTISTABLE: the pair can lock in different states depending on
 * where it starts (e.g. 0 and ±2.76 at μ = 10). */
es_state es_gamma_classify_stable(const double *stable, int n, double dphi_star);
/* "in-phase", "anti-phase", "intermediate" or "multistable" (static strings). */
const char *es_gamma_state_name(es_state s);

#endif

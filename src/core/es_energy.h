/* es_energy: the substrate's elastic energy of two beating cells as a
 * function of their phase difference, and the split of the phase
 * sensitivity into the part that makes the phase dynamics a gradient flow of
 * that energy and the rest.
 *
 * Energies (fJ = nN·µm; L0 = 1 µm, so X̂0, the cycle's x, is in µm):
 *   displacement-controlled (the paper's H):
 *     H_X(Δφ) = ⟨½ XᵀM⁻¹X⟩_ψ,  X1 = X̂0(ψ), X2 = X̂0(ψ+Δφ);
 *   force-controlled (prescribed force dipoles, Cohen & Safran's picture):
 *     H_F(Δφ) = ⟨½ FᵀMF⟩_ψ,    F1 = k X̂0(ψ), F2 = k X̂0(ψ+Δφ).
 * Frozen geometry: M = M(0, 0), so H − const is the cross term alone,
 *   H_X − const = (M⁻¹)12 C(Δφ),  H_F − const = M12 k² C(Δφ),
 *   C(Δφ) = ⟨X̂0(ψ) X̂0(ψ+Δφ)⟩.
 * Dynamic geometry: M = M(X1, X2) evaluated pointwise along the cycle, for
 * both energies (for H_F the poles sit where the cycle's extensions put
 * them: the same M as H_X, the forces prescribed).
 *
 * Method (as es_gamma): the Δφ-dependent part of each integrand, a smooth
 * function of (X1, X2), is expanded in Chebyshev polynomials T_a(ξ1) T_b(ξ2)
 * on the cycle's range of X; the ψ-average becomes a sum of
 * cross-correlations of T_a(ξ(X̂0)), computed once per cycle by FFT. The
 * parts that depend on one extension only (½X_i²/M_ii(X_i), ½M_ii F_i²) are
 * Δφ-independent constants, averaged separately, so the cross term is
 * never computed as a small difference of large numbers.
 *
 * Gradient split. With Zy = c·dX̂0/dψ the interaction part of the phase
 * equation dφ1/dτ = Ω0 − Zy(φ1) (M⁻¹X)1/k is −(c/k) ∂H_X/∂φ1 in the frozen
 * geometry, and dΔφ/dτ = Γ(Δφ) = −(2c/k) dH_X/dΔφ: a descent of H_X for
 * c > 0, an ascent for c < 0. es_energy_split_prc splits Zy into its L²
 * projection on dX̂0/dψ = y/Ω0 (exact on the cycle, x' = y) and the rest. */
#ifndef ES_ENERGY_H
#define ES_ENERGY_H

#include "es_compliance.h"
#include "es_error.h"
#include "es_gamma.h"
#include "es_limitcycle.h"
#include "es_prc.h"
#include "es_scene.h"

typedef struct es_energy_workspace es_energy_workspace;

/* Which energy: displacement- or force-controlled. */
typedef enum { ES_ENERGY_HX = 0, ES_ENERGY_HF = 1 } es_energy_kind;

typedef struct {
  int nmodes;                 /* Fourier modes m = 0..nmodes-1 */
  /* Δφ-dependent parts: H(x) − const = Σ_m c_m e^{imx} + c.c. (m >= 1) + c_0 */
  double *re[2], *im[2];      /* [ES_ENERGY_HX], [ES_ENERGY_HF] [fJ] */
  double constant[2];         /* Δφ-independent parts [fJ] */
  double min_dphi[2];         /* minimiser in (-π, π] [rad] */
  double min[2], max[2];      /* extreme values of the full H [fJ] */
  double in_minus_anti[2];    /* H(0) − H(π) [fJ] */
  es_state state[2];          /* es_gamma_classify(min_dphi) */
} es_energy_result;

/* One workspace per thread, for the cycle lc (n >= 8 points, its x in µm)
 * and the Chebyshev degree cheb in [1, 64] used in the dynamic geometry.
 * ES_EINVAL for a bad grid, degree or a non-finite cycle; ES_ENOMEM. */
es_status es_energy_workspace_alloc(es_energy_workspace **ws, const es_limitcycle *lc, int cheb,
                                    es_err *err);
void es_energy_workspace_free(es_energy_workspace *ws);
es_energy_result *es_energy_workspace_result(es_energy_workspace *ws);

/* H_X and H_F of pair g (angles, d, medium) with stiffness k = 2πσ²k'
 * [nN/µm] in the given geometry; the result lives in the workspace.
 * ES_EINVAL if k <= 0 or M is singular or indefinite on the cycle's range
 * (cells too close). */
es_status es_energy_compute(es_energy_workspace *ws, const es_pair *g, double k,
                            es_geometry geometry, es_err *err);
/* Reference: the full ½XᵀM⁻¹X and ½FᵀMF at all n² node pairs (M inverted
 * per pair by es_compliance_inverse), H[kind][j] at Δφ_j = 2πj/n,
 * j = 0..n-1, into HX and HF (n values each) [fJ]. Cost n² evaluations of M. */
es_status es_energy_compute_nodal(const es_limitcycle *lc, const es_pair *g, double k,
                                  es_geometry geometry, double *HX, double *HF, es_err *err);
/* The full energy (constant included) at Δφ [rad]; deriv (may be NULL)
 * receives dH/dΔφ [fJ/rad]. */
double es_energy_eval(const es_energy_result *r, es_energy_kind kind, double dphi, double *deriv);

/* Zy = c·dX̂0/dψ + Zy⊥: c = ⟨Zy dX̂0/dψ⟩/⟨(dX̂0/dψ)²⟩ over the grid (ψ in
 * rad), cosine = c‖dX̂0/dψ‖/‖Zy‖ (the cosine of the angle between Zy and
 * dX̂0/dψ, scale-free). grad and perp (may be NULL) receive copies of z with
 * Zy replaced by each part (Zx set to 0 in grad, kept in perp: the force acts
 * on y alone, so only Zy enters Γ); free them with es_prc_free. ES_EINVAL if
 * the grids differ or the cycle does not move. */
es_status es_energy_split_prc(const es_limitcycle *lc, const es_prc *z, double *c,
                              double *cosine, es_prc *grad, es_prc *perp, es_err *err);

/* Γ of one configuration with the full Zy, its gradient part and the
 * remainder, and the shares of the slope at the selected root and of ΔΓ. */
typedef struct {
  double c, cosine;          /* es_energy_split_prc */
  double dphi_star;          /* selected root of the full Γ (NAN if none) */
  double slope, slope_grad, slope_perp; /* Γ', Γ'_grad, Γ'_⊥ at dphi_star */
  double gradient_share;     /* slope_grad / slope (NAN without a root) */
  double dGamma, dGamma_grad, dGamma_perp; /* ΔΓ of each part [rad/(1/ω)] */
  double descent[2];         /* −⟨Γ H'⟩/(‖Γ‖ ‖H'‖) over Δφ for H_X, H_F: +1 the
                                dynamics descends H, −1 ascends it, 0 neither
                                (NAN unless an energy result was given) */
} es_energy_split;

typedef struct es_energy_split_workspace es_energy_split_workspace;
/* Three es_gamma workspaces (full Zy, gradient part, remainder) for lc, z. */
es_status es_energy_split_alloc(es_energy_split_workspace **sw, const es_limitcycle *lc,
                                const es_prc *z, int cheb, es_err *err);
void es_energy_split_free(es_energy_split_workspace *sw);
/* Γ, Γ_grad, Γ_⊥ for pair g (es_gamma_compute's arguments); en (may be NULL)
 * is an es_energy_compute result of the same configuration for the descent
 * measure. The three es_gamma results stay readable through
 * es_energy_split_gamma. */
es_status es_energy_split_compute(es_energy_split_workspace *sw, const es_pair *g, double k,
                                  es_geometry geometry, double scale,
                                  const es_energy_result *en, es_energy_split *out, es_err *err);
/* which = 0 full, 1 gradient part, 2 remainder. */
const es_gamma_result *es_energy_split_gamma(es_energy_split_workspace *sw, int which);

/* A cell is multistable when Γ has at least two stable roots and they are
 * neither all within 0.1 rad of 0 nor all within 0.1 rad of π. */
int es_energy_multistable(const es_gamma_result *r);

/* Energetic states over the state-map grid of es_statemap (θ1 = (π/2)i/(n1−1),
 * θ2 = πj/(n2−1)), and, when z is given, the dynamical state, the
 * multistable cells and the gradient share per cell. */
typedef struct {
  es_pair pair;          /* medium, cell length, far switch */
  double k;              /* stiffness [nN/µm] */
  es_geometry geometry;
  int cheb;
  double coupling_scale; /* for Γ (with z) */
} es_energy_map_config;

typedef struct {
  int n1, n2;
  double d;
  double *theta1, *theta2;         /* n1, n2 */
  signed char *state_HX, *state_HF;/* n1 x n2 row-major, es_state codes */
  double *HX_in_minus_anti, *HF_in_minus_anti; /* n1 x n2 [fJ] */
  /* with z only (else NULL): */
  signed char *state;              /* dynamical state (es_gamma) */
  signed char *multistable;        /* es_energy_multistable */
  double *gradient_share;          /* n1 x n2 */
} es_energy_map;

/* The maps at distance d [µm] on n1 x n2 >= 2 x 2 angles (OpenMP; each cell
 * into its own slot: the same bits at any thread count). z may be NULL
 * (energies only). ES_EINVAL for a small grid or overlapping cells. */
es_status es_energy_map_compute(const es_energy_map_config *cfg, const es_limitcycle *lc,
                                const es_prc *z, double d, int n1, int n2, es_energy_map *m,
                                es_err *err);
void es_energy_map_free(es_energy_map *m);
/* Fraction of the n cells where a[i] == b[i]; with skip (may be NULL) cells
 * with skip[i] != 0 are left out. NAN if no cell is counted. */
double es_energy_agreement(const signed char *a, const signed char *b, const signed char *skip,
                           long n);

/* ---- the selections across mu (bin/energymu) ------------------------------------- */
/* The phase grid at mu: the relaxation cycle sharpens as mu grows,
 * n(mu) = max(n_min, 128 2^ceil(log2(mu/4))), at most 4096. */
int es_energy_mu_points(double mu, int n_min);

/* One map at distance d of the map's pairs (c->map.pair's orientations are
 * set cell by cell) on the cycle of each mu. */
typedef struct {
  es_energy_map_config map;
  double d;             /* distance of the map [µm] */
  int n_theta1, n_theta2;
  int n_min;            /* the phase grid is at least this */
  double rtol;          /* of the cycle and Z */
} es_energy_mu_config;

/* What one mu gives: the agreements of the energetic with the dynamical
 * state over the map (all cells, and without the multistable ones), the
 * cell counts, the projection of Zy on dX0/dpsi, the gradient share (map
 * median, and the scenes A, B, C at their own distances) and the premise's
 * verdict at the map's closest (collinear) pair. */
typedef struct {
  int n;                                  /* phase points used */
  double projection_coefficient, projection_cosine;
  double agree_HX, agree_HF, agree_HX_single, agree_HF_single;
  long multistable, intermediate, in_phase, anti_phase, HX_in_phase, HF_in_phase;
  double gradient_share_median, gradient_share_scene[ES_SCENE_COUNT];
  int weak_verdict;                       /* es_weak_verdict */
} es_energy_mu_row;

/* The row of mu: the cycle and Z on es_energy_mu_points(mu, c->n_min)
 * points, the energy map, the scenes' splits. Errors name mu. */
es_status es_energy_mu_compute(const es_energy_mu_config *c, double mu, es_energy_mu_row *row,
                               es_err *err);

#endif

/* es_limitcycle: the stable limit cycle of the Rayleigh oscillator
 * x' = y, y' = μ(1 - y²) y - x - f(x), f an optional extra restoring force
 * (the self-response of a cell; NULL for the bare oscillator).
 * Phase origin φ = 0 at the maximum of x (y = 0, y' < 0); the cycle is
 * stored on the uniform phase grid φ_k = 2πk/n, k = 0..n-1, i.e. at times
 * t_k = k T0/n (doc/model.md §2). Units: x in µm (= the dimensionless X̂,
 * L0 = 1 µm), time in 1/ω. */
#ifndef ES_LIMITCYCLE_H
#define ES_LIMITCYCLE_H

#include "es_error.h"

/* An extra restoring force f(x) (or its derivative f'(x)) on the oscillator,
 * in the units of x. */
typedef double (*es_force_fn)(double x, void *ctx);

typedef struct {
  double mu;
  double T0;       /* period [1/ω] */
  double x_max;    /* maximum of x */
  double floquet;  /* nontrivial Floquet exponent (1/T0)∫ tr J dt */
  int n;
  double *phase, *x, *y; /* n points each */
  /* What the flow of this cycle needs (set by es_limitcycle_compute*;
   * es_limitcycle_alloc leaves force, dforce, ctx NULL). ctx must outlive lc. */
  es_force_fn force;  /* f(x), NULL for the bare oscillator */
  es_force_fn dforce; /* f'(x), NULL if unknown (then no adjoint PRC) */
  void *ctx;
  double rtol;        /* integrator relative tolerance used */
  double closure;     /* |q(T0) - q(0)| integrating one period from node 0 */
} es_limitcycle;

/* Computes the cycle of μ > 0 on n >= 8 phase points by Newton shooting on
 * the section y = 0 (GSL rk8pd; bsimp for μ > 100) with relative tolerance
 * rtol in (0, 1); force/ctx may be NULL (bare oscillator), ctx must outlive
 * lc. Fills T0, x_max, floquet, closure and the grid; lc is freed by
 * es_limitcycle_free. ES_EINVAL for a bad μ, n or rtol; ES_ENOMEM;
 * ES_EFAIL if the cycle is not attracting (Poincaré slope >= 1), Newton
 * does not converge in 60 steps, a return to the section is not found, or
 * the integration fails. On error lc is left zeroed. */
es_status es_limitcycle_compute(es_limitcycle *lc, double mu, int n, double rtol,
                                es_force_fn force, void *ctx, es_err *err);
/* The same with the derivative f'(x) of the force (exact Jacobian; needed by
 * es_prc_adjoint when force != NULL). dforce may be NULL. Same errors. */
es_status es_limitcycle_compute_ext(es_limitcycle *lc, double mu, int n, double rtol,
                                    es_force_fn force, es_force_fn dforce, void *ctx,
                                    es_err *err);
/* Zeroes lc, allocates the three arrays of n points and fills the phase grid
 * (for cycles read from a file; no force; T0, x, y left to the caller).
 * ES_EINVAL if μ is not positive and finite, n < 8 or rtol is outside
 * (0, 1); ES_ENOMEM (lc then zeroed). */
es_status es_limitcycle_alloc(es_limitcycle *lc, double mu, int n, double rtol,
                              es_err *err);
/* Frees the arrays and zeroes lc (NULL: no-op). */
void es_limitcycle_free(es_limitcycle *lc);
/* State q = (x, y) at an arbitrary phase φ [rad], taken modulo 2π
 * (accurate to the integrator): integrates forward (the stable direction)
 * from the grid node at or below φ, by less than T0/n. Allocates a
 * workspace per call. ES_EINVAL if the cycle is not computed or φ is not
 * finite; errors of es_limitcycle_flow_alloc/_advance. */
es_status es_limitcycle_state(const es_limitcycle *lc, double phi, double q[2],
                              es_err *err);

/* The flow of the oscillator of lc (same μ, force and tolerance), with an
 * optional variational equation Φ' = J(q) Φ for the 2x2 transition matrix Φ
 * (row-major). One workspace, reused across calls (GSL style). */
typedef struct es_limitcycle_flow es_limitcycle_flow;
/* Allocates the flow into *out (NULL on error). ES_EINVAL if lc has no
 * valid μ and rtol, or variational != 0 with a force but no dforce;
 * ES_ENOMEM. */
es_status es_limitcycle_flow_alloc(es_limitcycle_flow **out, const es_limitcycle *lc,
                                   int variational, es_err *err);
/* Frees the flow (NULL: no-op). */
void es_limitcycle_flow_free(es_limitcycle_flow *w);
/* Advances q by time dt [1/ω] (and Phi if the flow is variational and Phi
 * is not NULL; Phi is the initial matrix on input, the identity if NULL).
 * dt < 0 integrates backward, which is unstable off the cycle: keep |dt|
 * short. ES_EFAIL if the GSL integration fails (including its step cap). */
es_status es_limitcycle_flow_advance(es_limitcycle_flow *w, double q[2], double Phi[4],
                                     double dt, es_err *err);
/* Advances q to the next crossing of the section y = 0 from y > 0 to y <= 0
 * (a maximum of x), landing exactly on y = 0 (Hénon's change of the
 * independent variable); *elapsed receives the time taken [1/ω]. ES_EFAIL
 * if there is none within tmax, the step cap is reached, y' >= 0 at the
 * crossing, or the integration fails. */
es_status es_limitcycle_flow_to_section(es_limitcycle_flow *w, double q[2], double Phi[4],
                                        double tmax, double *elapsed, es_err *err);
/* Right-hand side F(q) = (y, μ(1 - y²)y - x - f(x)) of the oscillator of lc
 * at q = (x, y); no errors. */
void es_limitcycle_field(const es_limitcycle *lc, const double q[2], double F[2]);

#endif

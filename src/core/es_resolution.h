/* es_resolution: how fine the phase grid must be for a requested accuracy,
 * from the spectral tail of the cycle and its phase sensitivity.
 *
 * The cycle x, y and Z are periodic and analytic, so their Fourier
 * coefficients decay geometrically, |c_k| ~ ρ^k. On n points the
 * trigonometric interpolant (and every ψ-average built from it, Γ and ΔΓ)
 * errs by the aliased coefficients near k = n/2, ≈ ρ^(n/2) = t², where
 * t = max_{k >= n/4} |c_k| / max_k |c_k| is the tail ratio measured at
 * k = n/4. The estimate is t² over x, y (and Zx, Zy when given). Measured
 * against n = 65536 (frozen geometry, θ1 = 0.3, θ2 = 2.1, d/l = 3): the
 * true relative error of ΔΓ lay below the estimate at every μ in
 * {0.01, 1, 10, 30, 100} and n in [64, 32768] where the estimate was below
 * 1e-2, by factors 1 to 1e4 (it is conservative for moderate μ). At
 * μ = 1, n = 128 the estimate is 1e-20; relaxation cycles need more:
 * μ = 10 n = 1024, μ = 30 n = 4096, μ = 100 n = 16384 for 1e-8. */
#ifndef ES_RESOLUTION_H
#define ES_RESOLUTION_H

#include "es_error.h"
#include "es_limitcycle.h"
#include "es_prc.h"

/* Largest phase grid the automatic choice goes to (2^17 points). */
#define ES_RESOLUTION_MAX_N 131072

/* The tail ratio t of the n >= 8 periodic samples v (see above); 0 for a
 * constant. ES_ENOMEM; ES_EINVAL if n < 8; ES_EFAIL if the FFT fails. */
es_status es_resolution_tail(const double *v, int n, double *t, es_err *err);
/* The estimated relative error t² of quantities averaged over the cycle lc
 * on its grid: the worst of x, y and, when z is not NULL, Zx, Zy. Errors of
 * es_resolution_tail. */
es_status es_resolution_cycle_error(const es_limitcycle *lc, const es_prc *z, double *est,
                                    es_err *err);
/* The cycle of μ with rtol on n0, 2 n0, 4 n0, ... points (at most
 * ES_RESOLUTION_MAX_N) until the estimate is at most accuracy; with
 * want_z != 0 Z (adjoint) is computed and enters the estimate. Fills lc, z
 * (if want_z) and *est (which exceeds accuracy only when the cap was
 * reached). Errors of es_limitcycle_compute, es_prc_adjoint and
 * es_resolution_tail; lc, z zeroed on error. */
es_status es_resolution_choose_cycle(double mu, int n0, double rtol, double accuracy,
                                     int want_z, es_limitcycle *lc, es_prc *z, double *est,
                                     es_err *err);

/* What a caller may add to the search: check (may be NULL) sees the cycle
 * of the first grid before anything finer is computed (a premise that fails
 * there is refused in a fraction of the search's time; its status ends the
 * search); progress (may be NULL) hears of each grid found too coarse (n,
 * its estimate and the next n). */
typedef struct {
  es_status (*check)(void *ctx, const es_limitcycle *lc, es_err *err);
  void (*progress)(void *ctx, int n, double est, int next_n);
  void *ctx;
} es_resolution_hooks;
/* es_resolution_choose_cycle with hooks (NULL: none). */
es_status es_resolution_choose_cycle_hooked(double mu, int n0, double rtol, double accuracy,
                                            int want_z, const es_resolution_hooks *hooks,
                                            es_limitcycle *lc, es_prc *z, double *est,
                                            es_err *err);

#endif

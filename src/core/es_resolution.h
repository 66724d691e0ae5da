/* es_resolution: how fine the phase grid must be for a requested accuracy,
 * and an estimate of the error of what is averaged over the cycle
 * (doc/resolution.md has the derivation and the measurements).
 *
 * The estimate is a bound of the error of Γ's terms relative to their size
 * (max |Γ1|, |Γ2|; the error of ΔΓ relative to ΔΓ is that times
 * κ = max|Γi|/ΔΓ, es_resolution_dgamma_bound). It is the sum of
 *  - the grid's part: the Fourier tail of what Γ averages (x and Zy; x, y
 *    without Z) extrapolated to k = n, the first wavenumber the n-point grid
 *    aliases onto the mean: t4 (t4/t8)^2 from the tail ratios at k >= n/4
 *    and k >= n/8. For geometric decay that is t4^2 (the classical estimate
 *    ρ^(n/2)); for the algebraic decay of a relaxation cycle whose jumps the
 *    grid does not resolve yet (μ >= 100) it is the tail's value at n, where
 *    t4^2 was 10-20 times below the measured error (μ = 300, n = 65536:
 *    measured 2.1e-8, t4^2 1.9e-9);
 *  - the samples' part: the integrator's relative tolerance, or the cycle's
 *    closure and Z's normalisation residual where those show more, times
 *    1/(1 - exp(λ T0)), the amplification of integration errors in the fixed
 *    point of a return map that contracts by exp(λ T0) (16 at μ = 0.01);
 * times the safety factor ES_RESOLUTION_SAFETY. tests/e2e_resolution.sh
 * checks measured error <= estimate on μ in [0.01, 300] in both geometries
 * against much finer runs. */
#ifndef ES_RESOLUTION_H
#define ES_RESOLUTION_H

#include "es_error.h"
#include "es_limitcycle.h"
#include "es_prc.h"

/* The factor on the sum of the two parts: over the μ grid of
 * tests/e2e_resolution.sh the measured error of ΔΓ reached 1.4 times κ times
 * the unscaled sum (μ = 0.1, where the integrator's part sets it, and μ = 100
 * on 4096 points; doc/resolution.md), so 4 leaves a margin of about 3 over
 * the worst measured case. */
#define ES_RESOLUTION_SAFETY 4.0

/* Largest phase grid the automatic choice goes to (2^17 points). */
#define ES_RESOLUTION_MAX_N 131072

/* The tail ratio t of the n >= 8 periodic samples v (see above); 0 for a
 * constant. ES_ENOMEM; ES_EINVAL if n < 8; ES_EFAIL if the FFT fails. */
es_status es_resolution_tail(const double *v, int n, double *t, es_err *err);
/* The estimated relative error of the averages of Γ over the cycle lc on its
 * grid (see above; with z NULL the averages of x and y). Errors of
 * es_resolution_tail. */
es_status es_resolution_cycle_error(const es_limitcycle *lc, const es_prc *z, double *est,
                                    es_err *err);
/* The cycle of μ with rtol on n0, 2 n0, 4 n0, ... points (at most
 * ES_RESOLUTION_MAX_N) until the estimate is at most accuracy, or its grid
 * part at most half of it (a finer grid cannot reduce the samples' part); with
 * want_z != 0 Z (adjoint) is computed and enters the estimate. Fills lc, z
 * (if want_z) and *est (which exceeds accuracy only when the cap was
 * reached). Errors of es_limitcycle_compute, es_prc_adjoint and
 * es_resolution_tail; lc, z zeroed on error. */
es_status es_resolution_choose_cycle(double mu, int n0, double rtol, double accuracy,
                                     int want_z, es_limitcycle *lc, es_prc *z, double *est,
                                     es_err *err);
/* The bound of ΔΓ's relative error from the estimate est of es_resolution_
 * cycle_error and Γ's two terms, given as their series (es_series_eval:
 * coefficients re1, im1 and re2, im2 of modes 0..nm-1): est times
 * κ = max(1, max|Γi| / dGamma), with max|Γi| bounded by |c_0| + 2 Σ|c_m|
 * (never below the sampled maximum; O(nm), where sampling costs O(nm n)).
 * Where Γ's terms nearly cancel (μ → 0, where the frozen Γ's odd part
 * vanishes: κ = 100 at μ = 0.01) ΔΓ is that much less accurate than the
 * terms. *kappa (may be NULL) receives κ; INFINITY where dGamma <= 0. */
double es_resolution_dgamma_bound(double est, const double *re1, const double *im1,
                                  const double *re2, const double *im2, int nm, double dGamma,
                                  double *kappa);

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

/* es_resolution: spectral-tail error estimate and the grid it chooses. */
#include "es_resolution.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The tail ratios of v: the largest |c_k| at k >= n/4 (t4) and at k >= n/8
 * (t8), relative to the largest |c_k|, k > 0, from one FFT. */
static es_status tails(const double *v, int n, double *t4, double *t8, es_err *err) {
  const char *fn = "es_resolution_tail";
  if (n < 8) return es_err_set(err, ES_EINVAL, fn, "%d points are too few (need 8)", n);
  double *a = malloc(sizeof(double) * (size_t)n);
  gsl_fft_real_wavetable *wt = gsl_fft_real_wavetable_alloc((size_t)n);
  gsl_fft_real_workspace *w = gsl_fft_real_workspace_alloc((size_t)n);
  es_status s = ES_OK;
  if (!a || !wt || !w) s = es_err_set(err, ES_ENOMEM, fn, "out of memory (%d points)", n);
  if (s == ES_OK) {
    memcpy(a, v, sizeof(double) * (size_t)n);
    if (gsl_fft_real_transform(a, 1, (size_t)n, wt, w) != GSL_SUCCESS)
      s = es_err_set(err, ES_EFAIL, fn, "FFT of %d points failed", n);
  }
  if (s == ES_OK) {
    /* halfcomplex: a[2k-1], a[2k] are Re, Im of c_k for 0 < k < n/2 */
    double mx = 0, tl4 = 0, tl8 = 0;
    for (int k = 1; 2 * k < n; k++) {
      double m = hypot(a[2 * k - 1], a[2 * k]);
      if (m > mx) mx = m;
      if (4 * k >= n && m > tl4) tl4 = m;
      if (8 * k >= n && m > tl8) tl8 = m;
    }
    *t4 = mx > 0 ? tl4 / mx : 0.0;
    *t8 = mx > 0 ? tl8 / mx : 0.0;
  }
  gsl_fft_real_wavetable_free(wt);
  gsl_fft_real_workspace_free(w);
  free(a);
  return s;
}

es_status es_resolution_tail(const double *v, int n, double *t, es_err *err) {
  double t8;
  return tails(v, n, t, &t8, err);
}

/* The tail of v extrapolated to k = n, the first wavenumber the grid aliases
 * onto k = 0 (where the averages of Γ take their error): t4 (t4/t8)^2 from
 * the tails t4 at k >= n/4 and t8 at k >= n/8. Geometric decay |c_k| ~ ρ^k
 * gives t4^2 (the classical estimate); an algebraic one, k^-p (a relaxation
 * cycle whose jumps the grid does not yet resolve), gives its value at n,
 * where t4^2 would be far too small. */
static es_status tail_at_n(const double *v, int n, double *g, es_err *err) {
  double t4, t8;
  if (tails(v, n, &t4, &t8, err) != ES_OK) return err->status;
  t8 = fmax(t8, t4);
  *g = t8 > 0 ? t4 * (t4 / t8) * (t4 / t8) : 0.0;
  return ES_OK;
}

/* The two parts of the estimate (before the safety factor): the grid's
 * (what a finer grid reduces) and the samples' (what it does not). */
static es_status parts(const es_limitcycle *lc, const es_prc *z, double *grid, double *samples,
                       es_err *err) {
  /* what Γ averages: the extension x and the phase sensitivity Zy (the force
   * acts on the velocity equation); without Z, the cycle x, y */
  const double *v[2] = {lc->x, z ? z->Zy : lc->y};
  *grid = 0;
  for (int i = 0; i < 2; i++) {
    double g = 0;
    if (tail_at_n(v[i], lc->n, &g, err) != ES_OK) return es_err_chain(err, "es_resolution_cycle_error");
    *grid = fmax(*grid, g);
  }
  /* the samples' own accuracy: the integrator's tolerance, or what the
   * cycle's closure and Z's normalisation residual show where larger */
  double xm = fabs(lc->x_max) > 0 ? fabs(lc->x_max) : 1.0;
  double sm = fmax(lc->rtol, lc->closure / xm); /* (a NaN closure is ignored) */
  if (z && fabs(z->Omega0) > 0) sm = fmax(sm, z->residual / fabs(z->Omega0));
  /* the cycle is the fixed point of the numerical return map, which contracts
   * by q = exp(λ T0): its integration errors are amplified by 1/(1 - q), 16
   * at μ = 0.01 (a weakly attracting cycle) and 1 from μ ≈ 1 on */
  double q = exp(lc->floquet * lc->T0);
  double amp = q < 1 ? 1.0 / (1.0 - q) : 1.0;
  if (!(amp >= 1) || !isfinite(amp)) amp = 1.0;
  *samples = amp * sm;
  return ES_OK;
}

es_status es_resolution_cycle_error(const es_limitcycle *lc, const es_prc *z, double *est,
                                    es_err *err) {
  double grid, samples;
  es_status s = parts(lc, z, &grid, &samples, err);
  if (s == ES_OK) *est = ES_RESOLUTION_SAFETY * (grid + samples);
  return s;
}

/* the bound |c_0| + 2 Σ_{m>=1} |c_m| of max |f| of the series (es_series_eval) */
static double series_sup(const double *re, const double *im, int nm) {
  double s = nm > 0 ? hypot(re[0], im[0]) : 0;
  for (int m = 1; m < nm; m++) s += 2 * hypot(re[m], im[m]);
  return s;
}

double es_resolution_dgamma_bound(double est, const double *re1, const double *im1,
                                  const double *re2, const double *im2, int nm, double dGamma,
                                  double *kappa) {
  double m = fmax(series_sup(re1, im1, nm), series_sup(re2, im2, nm));
  double k = dGamma > 0 ? fmax(1.0, m / dGamma) : INFINITY;
  if (kappa) *kappa = k;
  return est * k;
}

/* The factor (a power of 2, 2 to 8) by which n grows: in the geometric
 * regime est(n') = est(n)^(n'/n), so n' = n log(acc)/log(est) would do;
 * rounded up to a power of 2 and capped at 8 because before that regime
 * (est near 1) the extrapolation means nothing. */
static int next_factor(double est, double accuracy) {
  if (!(est > 0 && est < 1)) return 2;
  double want = log(accuracy) / log(est);
  int f = 2;
  while (f < 8 && f < want) f *= 2;
  return f;
}

es_status es_resolution_choose_cycle(double mu, int n0, double rtol, double accuracy,
                                     int want_z, es_limitcycle *lc, es_prc *z, double *est,
                                     es_err *err) {
  return es_resolution_choose_cycle_hooked(mu, n0, rtol, accuracy, want_z, NULL, lc, z, est, err);
}

es_status es_resolution_choose_cycle_hooked(double mu, int n0, double rtol, double accuracy,
                                            int want_z, const es_resolution_hooks *hooks,
                                            es_limitcycle *lc, es_prc *z, double *est,
                                            es_err *err) {
  const char *fn = "es_resolution_choose_cycle";
  memset(lc, 0, sizeof *lc);
  if (z) memset(z, 0, sizeof *z);
  if (want_z && !z) return es_err_set(err, ES_EINVAL, fn, "no place for Z");
  double grid = 1;
  for (int n = n0;; n *= next_factor(ES_RESOLUTION_SAFETY * grid, accuracy)) {
    double samples = 0;
    es_status s = es_limitcycle_compute(lc, mu, n, rtol, NULL, NULL, err);
    /* the premise on the first grid, before the finer (costlier) ones */
    if (s == ES_OK && n == n0 && hooks && hooks->check) s = hooks->check(hooks->ctx, lc, err);
    if (s == ES_OK && want_z) s = es_prc_adjoint(lc, rtol, z, err);
    if (s == ES_OK) s = parts(lc, want_z ? z : NULL, &grid, &samples, err);
    if (s != ES_OK) {
      es_limitcycle_free(lc);
      if (z) es_prc_free(z);
      return es_err_chain(err, fn);
    }
    *est = ES_RESOLUTION_SAFETY * (grid + samples);
    /* done when the estimate is met, or when the grid's part is (a finer grid
     * cannot reduce the samples' part: the integrator's tolerance sets it) */
    if (*est <= accuracy || ES_RESOLUTION_SAFETY * grid <= 0.5 * accuracy ||
        2 * n > ES_RESOLUTION_MAX_N)
      return ES_OK;
    while (n * next_factor(ES_RESOLUTION_SAFETY * grid, accuracy) > ES_RESOLUTION_MAX_N)
      grid = sqrt(grid);
    if (hooks && hooks->progress)
      hooks->progress(hooks->ctx, n, *est, n * next_factor(ES_RESOLUTION_SAFETY * grid, accuracy));
    es_limitcycle_free(lc);
    if (want_z) es_prc_free(z);
  }
}

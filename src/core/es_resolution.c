/* es_resolution: spectral-tail error estimate and the grid it chooses. */
#include "es_resolution.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

es_status es_resolution_tail(const double *v, int n, double *t, es_err *err) {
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
    double mx = 0, tl = 0;
    for (int k = 1; 2 * k < n; k++) {
      double m = hypot(a[2 * k - 1], a[2 * k]);
      if (m > mx) mx = m;
      if (4 * k >= n && m > tl) tl = m;
    }
    *t = mx > 0 ? tl / mx : 0.0;
  }
  gsl_fft_real_wavetable_free(wt);
  gsl_fft_real_workspace_free(w);
  free(a);
  return s;
}

es_status es_resolution_cycle_error(const es_limitcycle *lc, const es_prc *z, double *est,
                                    es_err *err) {
  const double *v[4] = {lc->x, lc->y, z ? z->Zx : NULL, z ? z->Zy : NULL};
  double worst = 0;
  for (int i = 0; i < 4; i++) {
    if (!v[i]) continue;
    double t;
    if (es_resolution_tail(v[i], lc->n, &t, err) != ES_OK)
      return es_err_chain(err, "es_resolution_cycle_error");
    worst = fmax(worst, t);
  }
  *est = worst * worst;
  return ES_OK;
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
  for (int n = n0;; n *= next_factor(*est, accuracy)) {
    es_status s = es_limitcycle_compute(lc, mu, n, rtol, NULL, NULL, err);
    /* the premise on the first grid, before the finer (costlier) ones */
    if (s == ES_OK && n == n0 && hooks && hooks->check) s = hooks->check(hooks->ctx, lc, err);
    if (s == ES_OK && want_z) s = es_prc_adjoint(lc, rtol, z, err);
    if (s == ES_OK) s = es_resolution_cycle_error(lc, want_z ? z : NULL, est, err);
    if (s != ES_OK) {
      es_limitcycle_free(lc);
      if (z) es_prc_free(z);
      return es_err_chain(err, fn);
    }
    if (*est <= accuracy || 2 * n > ES_RESOLUTION_MAX_N) return ES_OK;
    while (n * next_factor(*est, accuracy) > ES_RESOLUTION_MAX_N) *est = sqrt(*est);
    if (hooks && hooks->progress) hooks->progress(hooks->ctx, n, *est, n * next_factor(*est, accuracy));
    es_limitcycle_free(lc);
    if (want_z) es_prc_free(z);
  }
}

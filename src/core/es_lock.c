/* es_lock: the convergence criterion of a direct simulation (see the header). */
#include "es_lock.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* how far back a significant rate difference is looked for, and what is
 * significant: rates read from beats err by more than their scatter says
 * (the read-out's error depends on where a beat falls in a step, and
 * neighbouring samples share it), so ten standard errors */
#define LOOKBACK 256
#define SIGNIFICANT 10

es_status es_lock_init(es_lock *L, const es_lock_config *c, es_err *err) {
  memset(L, 0, sizeof *L);
  if (!(c->tol > 0) || !isfinite(c->tol))
    return es_err_set(err, ES_EINVAL, "es_lock_init", "lock tolerance %g rad must be positive", c->tol);
  if (!(c->efolds > 0) || !isfinite(c->efolds))
    return es_err_set(err, ES_EINVAL, "es_lock_init",
                      "lock window %g (e-folding times) must be positive", c->efolds);
  L->c = *c;
  L->slope = NAN;
  L->window = NAN;
  return ES_OK;
}

void es_lock_free(es_lock *L) {
  free(L->s);
  L->s = NULL;
  L->n = L->cap = 0;
}

const es_lock_sample *es_lock_last(const es_lock *L) { return L->n ? &L->s[L->n - 1] : NULL; }

void es_lock_cap(es_lock *L) {
  if (L->verdict == ES_LOCK_RUNNING) L->verdict = ES_LOCK_DRIFTING;
}

/* s at the last sample (NaN if no earlier rate differs significantly). */
static double slope_at_end(const es_lock *L) {
  const es_lock_sample *k = &L->s[L->n - 1];
  size_t stop = L->n > LOOKBACK ? L->n - 1 - LOOKBACK : 0;
  for (size_t j = L->n - 1; j-- > stop;) {
    const es_lock_sample *p = &L->s[j];
    double dr = k->rate - p->rate, dp = k->dphi - p->dphi;
    double se = sqrt(k->rate_err * k->rate_err + p->rate_err * p->rate_err);
    double sp = sqrt(k->dphi_err * k->dphi_err + p->dphi_err * p->dphi_err);
    if (fabs(dr) > SIGNIFICANT * se && fabs(dp) > SIGNIFICANT * sp && dp != 0) return dr / dp;
  }
  return NAN;
}

static int locked_at_end(es_lock *L) {
  double kappa = -L->slope;
  if (!(kappa > 0)) return 0;
  const es_lock_sample *k = &L->s[L->n - 1];
  double W = L->c.efolds / kappa, from = k->t - W, tol = L->c.tol;
  if (!(L->s[0].t <= from)) return 0; /* the record does not cover the window yet */
  for (size_t i = L->n; i-- > 0;) {
    const es_lock_sample *x = &L->s[i];
    if (fabs(x->dphi - k->dphi) > tol || fabs(x->rate) > kappa * tol) return 0;
    if (x->t <= from) break; /* the window's first sample checked */
  }
  L->window = W;
  return 1;
}

es_status es_lock_push(es_lock *L, const es_lock_sample *x, es_err *err) {
  if (L->n == L->cap) {
    size_t cap = L->cap ? 2 * L->cap : 64;
    es_lock_sample *s = realloc(L->s, sizeof *s * cap);
    if (!s) return es_err_set(err, ES_ENOMEM, "es_lock_push", "out of memory");
    L->s = s;
    L->cap = cap;
  }
  L->s[L->n++] = *x;
  double s = slope_at_end(L);
  if (!isnan(s)) L->slope = s;
  if (L->verdict != ES_LOCK_RUNNING) return ES_OK;
  if (locked_at_end(L)) L->verdict = ES_LOCK_LOCKED;
  else if (L->c.stop == ES_LOCK_STOP_STATE && fabs(x->dphi - L->s[0].dphi) >= 2 * M_PI)
    L->verdict = ES_LOCK_DRIFTING;
  return ES_OK;
}

void es_lock_set_slope(es_lock *L, double slope) {
  L->slope = slope;
  if (L->n && L->verdict == ES_LOCK_RUNNING && locked_at_end(L)) L->verdict = ES_LOCK_LOCKED;
}

es_status es_lock_fit_line(const double *t, const double *y, size_t n, double *slope,
                           double *slope_err, double *end, double *end_err, es_err *err) {
  if (n < 2) return es_err_set(err, ES_EINVAL, "es_lock_fit_line", "%zu points: need 2", n);
  /* about the means, for accuracy at large t */
  double tm = 0, ym = 0;
  for (size_t i = 0; i < n; i++) {
    tm += t[i];
    ym += y[i];
  }
  tm /= (double)n;
  ym /= (double)n;
  double stt = 0, sty = 0;
  for (size_t i = 0; i < n; i++) {
    stt += (t[i] - tm) * (t[i] - tm);
    sty += (t[i] - tm) * (y[i] - ym);
  }
  if (!(stt > 0)) return es_err_set(err, ES_EINVAL, "es_lock_fit_line", "all %zu times equal", n);
  double b = sty / stt, res = 0;
  for (size_t i = 0; i < n; i++) {
    double e = y[i] - ym - b * (t[i] - tm);
    res += e * e;
  }
  double s2 = n > 2 ? res / (double)(n - 2) : 0, dt = t[n - 1] - tm;
  if (slope) *slope = b;
  if (slope_err) *slope_err = sqrt(s2 / stt);
  if (end) *end = ym + b * dt;
  if (end_err) *end_err = sqrt(s2 * (1 / (double)n + dt * dt / stt));
  return ES_OK;
}

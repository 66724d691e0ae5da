/* es_rheology: standard linear solid (doc/layer.md §9). */
#include "es_rheology.h"

#include <math.h>
#include <string.h>

es_status es_rheology_check(const es_rheology *s, es_err *err) {
  static const char fn[] = "es_rheology_check";
  if (!s) return es_err_set(err, ES_EINVAL, fn, "no rheology given");
  if (s->kind != ES_RHEOLOGY_ELASTIC && s->kind != ES_RHEOLOGY_SLS)
    return es_err_set(err, ES_EINVAL, fn, "rheology %d is neither elastic nor sls", (int)s->kind);
  if (!(s->E_r > 0.0) || !isfinite(s->E_r))
    return es_err_set(err, ES_EINVAL, fn,
                      "relaxed modulus E_r = %g kPa must be positive and finite", s->E_r);
  if (s->kind == ES_RHEOLOGY_ELASTIC) return ES_OK;
  if (!(s->E_u >= s->E_r) || !isfinite(s->E_u))
    return es_err_set(err, ES_EINVAL, fn,
                      "unrelaxed modulus E_u = %g kPa must be finite and >= the relaxed modulus "
                      "E_r = %g kPa",
                      s->E_u, s->E_r);
  if (!(s->tau >= 0.0))
    return es_err_set(err, ES_EINVAL, fn, "relaxation time tau = %g (units of 1/omega) must be >= 0",
                      s->tau);
  return ES_OK;
}

const char *es_rheology_name(es_rheology_kind k) {
  switch (k) {
    case ES_RHEOLOGY_ELASTIC: return "elastic";
    case ES_RHEOLOGY_SLS: return "sls";
  }
  return NULL;
}

es_status es_rheology_parse(const char *name, es_rheology_kind *k, es_err *err) {
  if (name && strcmp(name, "elastic") == 0) *k = ES_RHEOLOGY_ELASTIC;
  else if (name && strcmp(name, "sls") == 0) *k = ES_RHEOLOGY_SLS;
  else
    return es_err_set(err, ES_EINVAL, "es_rheology_parse",
                      "rheology '%s' is neither elastic nor sls", name ? name : "(null)");
  return ES_OK;
}

/* 1/(1 + i x) without overflow: for |x| >= 1, (1/x² − i/x)/(1 + 1/x²)
 * (x = ±inf gives 0). */
static double complex relax(double x) {
  if (fabs(x) < 1.0) return (1.0 - I * x) / (1.0 + x * x);
  double y = 1.0 / x;
  return (y * y - I * y) / (1.0 + y * y);
}

/* ωτ with τ = inf and ω = 0 taken as 0 (the static response). */
static double omega_tau(const es_rheology *s, double omega) {
  return omega == 0.0 ? 0.0 : omega * s->tau;
}

double complex es_rheology_modulus(const es_rheology *s, double omega) {
  if (s->kind == ES_RHEOLOGY_ELASTIC) return s->E_r;
  return s->E_u - (s->E_u - s->E_r) * relax(omega_tau(s, omega));
}

double complex es_rheology_stiffening(const es_rheology *s, double omega) {
  if (s->kind == ES_RHEOLOGY_ELASTIC) return 1.0;
  double b = (s->E_u - s->E_r) / s->E_r;
  /* E*(ω)/E_r = 1 + β (1 − 1/(1 + iωτ)) = 1 + β iωτ/(1 + iωτ) */
  return 1.0 + b * (1.0 - relax(omega_tau(s, omega)));
}

double complex es_rheology_compliance(const es_rheology *s, double omega) {
  return 1.0 / es_rheology_stiffening(s, omega);
}

void es_rheology_filter_harmonics(const es_rheology *s, double omega, int n, double complex *c) {
  for (int k = 0; k < n; k++) c[k] *= es_rheology_stiffening(s, (double)k * omega);
}

double es_rheology_maxwell_rate(const es_rheology *s, double Fm, double dFe_dt) {
  if (s->kind == ES_RHEOLOGY_ELASTIC) return 0.0;
  double b = (s->E_u - s->E_r) / s->E_r;
  if (s->tau == 0.0) return 0.0; /* the arm relaxes at once: F_m = 0 */
  return -Fm / s->tau + b * dFe_dt;
}

double es_rheology_maxwell_step(const es_rheology *s, double dt, double Fm, double dFe) {
  if (s->kind == ES_RHEOLOGY_ELASTIC) return 0.0;
  double b = (s->E_u - s->E_r) / s->E_r;
  if (s->tau == 0.0) return 0.0;
  double x = dt / s->tau;
  if (x == 0.0) return Fm + b * dFe;
  return exp(-x) * Fm + b * dFe * (-expm1(-x) / x);
}

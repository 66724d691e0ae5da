/* es_rheology: the frequency response of the substrate's material
 * (doc/layer.md §9). A standard linear solid (SLS) with relaxed modulus E_r,
 * unrelaxed modulus E_u >= E_r and relaxation time τ, at constant ν:
 *   E*(ω) = E_u − (E_u − E_r)/(1 + iωτ)     (time dependence e^{+iωt}).
 * By the correspondence principle the compliance at frequency ω is the
 * elastic one at modulus E*(ω); every kernel is ∝ 1/E at fixed ν, so the
 * compliance scales by E_r/E*(ω) and the reaction force by E*(ω)/E_r.
 * In the time domain the same response is F = F_e + F_m with F_e the elastic
 * reaction at E_r and the Maxwell arm dF_m/dt + F_m/τ = β dF_e/dt,
 * β = (E_u − E_r)/E_r. τ = 0 is the elastic solid at E_r, τ = +inf the
 * elastic solid at E_u (for ω != 0). Units: moduli in kPa, τ in the units of
 * 1/ω (the model's time unit). */
#ifndef ES_RHEOLOGY_H
#define ES_RHEOLOGY_H

#include <complex.h>

#include "es_error.h"

typedef enum {
  ES_RHEOLOGY_ELASTIC = 0, /* instantaneous: E*(ω) = E_r */
  ES_RHEOLOGY_SLS = 1      /* standard linear solid */
} es_rheology_kind;

typedef struct {
  es_rheology_kind kind;
  double E_r; /* relaxed (static) modulus [kPa] (> 0) */
  double E_u; /* unrelaxed modulus [kPa] (>= E_r; unused when elastic) */
  double tau; /* relaxation time [1/ω] (>= 0, may be +inf; unused when elastic) */
} es_rheology;

/* ES_OK, or ES_EINVAL naming the quantity out of range. */
es_status es_rheology_check(const es_rheology *s, es_err *err);
/* "elastic" / "sls" (NULL for an unknown kind), and back (ES_EINVAL for any
 * other name). */
const char *es_rheology_name(es_rheology_kind k);
es_status es_rheology_parse(const char *name, es_rheology_kind *k, es_err *err);
/* E*(ω) [kPa] at angular frequency ω (any sign: E*(−ω) = conj E*(ω)). */
double complex es_rheology_modulus(const es_rheology *s, double omega);
/* E*(ω)/E_r: the factor on the reaction force (1 at ω = 0). */
double complex es_rheology_stiffening(const es_rheology *s, double omega);
/* E_r/E*(ω): the factor on every compliance (kernel, M). */
double complex es_rheology_compliance(const es_rheology *s, double omega);
/* Multiplies the one-sided spectrum c[k] of a real signal, the coefficient
 * of e^{ikωt} for k = 0..n-1, by E*(kω)/E_r: the reaction force harmonic by
 * harmonic. */
void es_rheology_filter_harmonics(const es_rheology *s, double omega, int n, double complex *c);
/* The Maxwell arm in the time domain: dF_m/dt for the current F_m and
 * dF_e/dt [force per time unit]; 0 when elastic or τ = 0 (then F_m = 0). */
double es_rheology_maxwell_rate(const es_rheology *s, double Fm, double dFe_dt);
/* F_m after a step dt >= 0 over which F_e changes by dFe, linearly in time:
 * exact, F_m e^{-dt/τ} + β dFe (1 − e^{-dt/τ}) τ/dt (τ = 0: 0; τ = inf:
 * F_m + β dFe). */
double es_rheology_maxwell_step(const es_rheology *s, double dt, double Fm, double dFe);

#endif

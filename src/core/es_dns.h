/* es_dns: direct simulation of two elastically coupled Rayleigh cells,
 *   x_i' = y_i,  y_i' = μ(1 - y_i²) y_i - x_i - F̂_i(X1, X2),  F̂ = M⁻¹X/k,
 * with fixed-step RK4 (the paper's) or an adaptive GSL rk8pd stepper, and
 * the per-beat phase read-out; plus the phase model dΔφ/dτ = Γ(Δφ). */
#ifndef ES_DNS_H
#define ES_DNS_H

#include <stddef.h>

#include "es_compliance.h"
#include "es_error.h"
#include "es_gamma.h"
#include "es_limitcycle.h"

typedef enum { ES_DNS_RK4 = 0, ES_DNS_ADAPTIVE = 1 } es_dns_method;

typedef struct {
  const es_pair *pair;
  double mu;
  double k;          /* stiffness [nN/µm] */
  double scale;      /* factor on the interaction force */
  es_geometry geometry;
  es_dns_method method;
  double dt;         /* RK4 step */
  double rtol;       /* adaptive tolerance */
  double tmax;
  double dphi0;      /* initial φ2 - φ1, both on the bare limit cycle */
} es_dns_config;

typedef struct {
  size_t nbeats, cap;
  double *t;         /* time of each maximum of x1 that opens a beat */
  double *dphi;      /* φ2 - φ1 at that beat, wrapped to (-π, π] */
  double period;     /* mean period of cell 1 over the second half */
  double final_dphi; /* Δφ of the last beat */
  double sync_time;  /* see es_dns_sync_time */
  size_t steps;      /* integrator steps taken */
} es_dns_result;

es_status es_dns_run(const es_dns_config *c, const es_limitcycle *lc, es_dns_result *r,
                     es_err *err);
void es_dns_result_free(es_dns_result *r);

/* First time after which Δφ stays within tol of the final value; INFINITY if
 * the last tenth of the record is not itself locked to within tol. */
double es_dns_sync_time(const double *t, const double *dphi, size_t n, double tol);

/* Integrates dΔφ/dτ = Γ(Δφ) (RK4 on the series, step h) from dphi0 to tmax,
 * storing one value every `every` time units (arrays allocated). */
es_status es_dns_phase_model(const es_gamma_result *g, double dphi0, double tmax, double every,
                             double **t, double **dphi, size_t *n, es_err *err);

/* What a direct simulation and its phase model say together. */
typedef struct {
  double T_over_T0;             /* locked period of the simulation / bare T0 */
  double final_dphi;            /* Δφ of the last beat [rad] */
  double sync_time;             /* of the simulation (es_dns_sync_time, 0.1 rad) [1/ω] */
  double phase_model_sync_time; /* the same for the phase model's Δφ(t) [1/ω] */
  double phase_model_final_dphi;/* the phase model's last Δφ [rad] */
  double T_over_T0_phase_model; /* Ω0/(Ω + Γ1(Δφ*)): first-order locked period */
  double T_over_T0_self_exact;  /* the same with the exact single-cell frequency */
  double steps;                 /* integrator steps */
} es_dns_summary;

/* Fills s from a simulation r, the coupling function g it is compared
 * with, the phase model's record (pt, pd, n >= 1 samples), the bare period
 * T0 [1/ω] and the exact frequency of one cell with its self-response
 * Omega_exact [ω]. Δφ* is g's selected root (0 when there is none). */
void es_dns_summarize(const es_dns_result *r, const es_gamma_result *g, const double *pt,
                      const double *pd, size_t n, double T0, double Omega_exact,
                      es_dns_summary *s);

#endif

/* es_dns: direct simulation of two elastically coupled Rayleigh cells,
 *   x_i' = y_i,  y_i' = μ(1 - y_i²) y_i - x_i - F̂_i(X1, X2),  F̂ = M⁻¹X/k,
 * with fixed-step RK4 (the paper's) or an adaptive GSL rk8pd stepper, and
 * the per-beat phase read-out; plus the phase model dΔφ/dτ = Γ(Δφ)
 * (doc/model.md §13). Units: x in µm, time in 1/ω, phases in rad. */
#ifndef ES_DNS_H
#define ES_DNS_H

#include <stddef.h>

#include "es_compliance.h"
#include "es_error.h"
#include "es_gamma.h"
#include "es_limitcycle.h"

typedef enum { ES_DNS_RK4 = 0, ES_DNS_ADAPTIVE = 1 } es_dns_method;
/* M in the dynamic geometry: the kernels at every evaluation (the paper's),
 * or Chebyshev interpolants over the cycle's range (es_mcheb, relative error
 * ES_DNS_CHEB_TOL; a point outside the box takes the kernels). */
typedef enum { ES_DNS_M_EXACT = 0, ES_DNS_M_CHEBYSHEV = 1 } es_dns_compliance;
#define ES_DNS_CHEB_TOL 1e-12
/* the box: this factor times the bare cycle's x_max in each extension */
#define ES_DNS_CHEB_MARGIN 1.25

/* The coupled pair itself: what the direct simulation and the Langevin runs
 * (es_noise) integrate. */
typedef struct {
  const es_pair *pair;
  double mu;
  double k;          /* stiffness [nN/µm] */
  double scale;      /* factor on the interaction force */
  es_geometry geometry;
} es_dns_system;

typedef struct {
  es_dns_system sys;
  es_dns_method method;
  double dt;         /* RK4 step */
  double rtol;       /* adaptive tolerance */
  double tmax;
  double dphi0;      /* initial φ2 - φ1, both on the bare limit cycle */
  es_dns_compliance compliance; /* how M is evaluated (dynamic geometry) */
} es_dns_config;

typedef struct {
  size_t nbeats, cap;
  double *t;         /* time of each maximum of x1 that opens a beat */
  double *dphi;      /* φ2 - φ1 at that beat, wrapped to (-π, π] */
  double period;     /* mean period of cell 1 over the second half */
  double final_dphi; /* Δφ of the last beat */
  double sync_time;  /* see es_dns_sync_time */
  size_t steps;      /* integrator steps taken */
  /* with ES_DNS_M_CHEBYSHEV: the interpolants' degrees (self, cross), their
   * measured relative error, and the evaluations outside the box (exact) */
  int cheb_degree[2];
  double cheb_error;
  size_t cheb_fallbacks;
} es_dns_result;

/* The right-hand side of c at the state q = (X1, Y1, X2, Y2) [µm, µm ω]
 * with Mi = M⁻¹ at its extensions (the frozen or the dynamic one, row-major)
 * into dq (the one place the model's equations are written). */
void es_dns_force(const es_dns_system *c, const double q[4], const double Mi[4], double dq[4]);
/* ES_OK if at the extensions (X1, X2) [µm] both cells keep a length
 * l + X > 10⁻³ l: their poles, at ±p(l + X)/2, meet at X = -l, where M is
 * singular (and an adaptive integrator creeps towards it with ever smaller
 * steps). Otherwise ES_EPREMISE (ES_PREMISE_BREAKDOWN), the message naming the extensions, or saying
 * that the run went away where they are far beyond -l or not finite.
 * Only the dynamic geometry needs it. */
es_status es_dns_check_extensions(const es_dns_system *c, double X1, double X2, es_err *err);

/* Runs c from cell 1 at phase 0 and cell 2 at phase c->dphi0 of the bare
 * cycle lc (used for the initial state and T0 only) up to c->tmax, and reads
 * Δφ at every beat of cell 1. Fills r (free with es_dns_result_free).
 * ES_EINVAL if tmax <= 0, an RK4 dt is outside (0, T0/4], the frozen M is
 * singular, or the run gives fewer than 4 beats; ES_EPREMISE
 * (ES_PREMISE_BREAKDOWN) if the run breaks down: the state stops being
 * finite, a cell's poles meet or M becomes singular on the way; ES_EFAIL if
 * the adaptive integration fails; ES_ENOMEM. r holds no arrays on error. */
es_status es_dns_run(const es_dns_config *c, const es_limitcycle *lc, es_dns_result *r,
                     es_err *err);
/* Frees the beat arrays of r (counts reset; the scalars are kept). */
void es_dns_result_free(es_dns_result *r);

/* First beat time t[i] from which Δφ stays within tol [rad] of the final
 * value (t[0] if it always does); INFINITY if n = 0 or the last tenth of
 * the record is not itself locked to within tol. */
double es_dns_sync_time(const double *t, const double *dphi, size_t n, double tol);

/* Integrates dΔφ/dτ = Γ(Δφ) of g (RK4 on the series, four steps per output
 * interval) from Δφ = dphi0 [rad] at τ = 0 to tmax, storing floor(tmax/every)
 * + 1 samples one every `every` time units, Δφ wrapped to (-π, π]. *t and
 * *dphi are allocated (caller frees), *n their length. ES_EINVAL if tmax
 * or every is not positive; ES_ENOMEM. */
es_status es_dns_phase_model(const es_gamma_result *g, double dphi0, double tmax, double every,
                             double **t, double **dphi, size_t *n, es_err *err);

/* Where in a step of length h [1/ω] the cubic Hermite interpolant of y
 * (values y0, y1 with y0 > 0 >= y1 or the reverse, slopes s0, s1) crosses
 * zero, as the fraction in [0, 1] of the step (60 bisections: to rounding);
 * fourth-order accurate, matching RK4's global error. */
double es_dns_hermite_root(double y0, double s0, double y1, double s1, double h);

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

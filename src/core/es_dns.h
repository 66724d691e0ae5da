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
#include "es_lock.h"
#include "es_mcheb.h"

typedef enum { ES_DNS_RK4 = 0, ES_DNS_ADAPTIVE = 1 } es_dns_method;
/* M in the dynamic geometry: the kernels at every evaluation (the paper's),
 * or piecewise Chebyshev interpolants over the cycle's range (es_mcheb,
 * relative error ES_DNS_CHEB_TOL; a point outside the box takes the
 * kernels). */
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

/* How the slow drift of Δφ is followed: every step of the full model (the
 * paper's), or projectively (RK4 only, doc/sweeps.md): short bursts of
 * the full model, each measuring Δφ and its rate R = dΔφ/dt on
 * ES_DNS_BURST_BEATS beats (doubled, up to ES_DNS_BURST_MAX, while the
 * rate's standard error exceeds 5 % of it, or near a lock a third of
 * κ lock.tol) after ES_DNS_BURST_HEAL, joined by jumps of the
 * phase difference over the time H between bursts along the local linear
 * law R(Δφ) ≈ R_k + s (Δφ - Δφ_k) (s: the secant slope of the last two
 * bursts): δ = R_k expm1(s H)/s, with |δ| <= ES_DNS_JUMP_MAX and |s| H
 * <= 1 (s > 0) or ES_DNS_DECAY_EFOLDS (s < 0). A jump moves one cell along
 * its own orbit by |δ|/Ω (the other stays), so both stay near the coupled
 * torus; its time is then the one the law needs for the displacement the
 * next burst measures. Where the drift is not slow against a burst (its
 * rate changes by more than 20 % between the burst's halves: strong
 * coupling) the rest of the run is plain. */
typedef enum { ES_DNS_PLAIN = 0, ES_DNS_PROJECTIVE = 1 } es_dns_integration;
#define ES_DNS_BURST_HEAL 2
#define ES_DNS_BURST_BEATS 12
#define ES_DNS_BURST_MAX 768
#define ES_DNS_JUMP_MAX 0.05
/* a run whose rates are all zero to their errors (it settled within its
 * first bursts, or started on a root) is displaced once by this [rad], so
 * that the criterion can measure the slope from its return (or escape) */
#define ES_DNS_PROBE 0.01
/* towards a lock (s < 0) a jump may span this many e-folding times 1/|s| */
#define ES_DNS_DECAY_EFOLDS 3
/* Beats per sample of the criterion in a plain run: a least-squares line
 * through this many beats gives Δφ and its rate. */
#define ES_DNS_BLOCK_BEATS 16
/* How a beat's crossing time is found inside an RK4 step: the cubic
 * Hermite interpolant (the paper's read-out; errs by O(Δt⁴) ~ 1e-6 rad,
 * varying with where the crossing falls in the step), or Newton on single
 * RK4 steps of the length to the crossing (the integrator's own solution:
 * ~1e-10 rad). */
typedef enum { ES_DNS_READOUT_HERMITE = 0, ES_DNS_READOUT_NEWTON = 1 } es_dns_readout;

typedef struct {
  es_dns_system sys;
  es_dns_method method;
  double dt;         /* RK4 step */
  double rtol;       /* adaptive tolerance */
  double tmax;       /* duration, or the cap when the criterion may stop the run */
  double dphi0;      /* initial φ2 - φ1, both on the bare limit cycle */
  es_dns_compliance compliance; /* how M is evaluated (dynamic geometry) */
  const es_mcheb *fit; /* with ES_DNS_M_CHEBYSHEV: interpolants fitted by the caller
                        * (on a box of ES_DNS_CHEB_MARGIN x_max), or NULL: fitted here */
  es_lock_config lock; /* the criterion (es_lock); lock.tol = 0: none */
  es_dns_integration integration;
  es_dns_readout readout;
} es_dns_config;

typedef struct {
  size_t nbeats, cap;
  double *t;         /* time of each maximum of x1 that opens a beat */
  double *dphi;      /* φ2 - φ1 at that beat, wrapped to (-π, π] */
  double period;     /* mean period of cell 1 over the second half */
  double final_dphi; /* Δφ of the last beat */
  double sync_time;  /* see es_dns_sync_time */
  size_t steps;      /* integrator steps taken */
  size_t extra_steps;/* RK4 steps of the Newton read-out and of the jumps (cost) */
  /* with ES_DNS_M_CHEBYSHEV: patches per axis of the interpolants, their
   * measured relative error, and the evaluations outside the box (exact) */
  int cheb_patches;
  double cheb_error;
  size_t cheb_fallbacks;
  /* the criterion (lock.tol > 0): its verdict (RUNNING when none was asked),
   * and at the last sample Δφ's rate with its standard error, the measured
   * slope s = dR/dΔφ (NaN if none), the window of a lock; the simulated
   * time the run ended at; samples and (projective) bursts */
  es_lock_verdict verdict;
  double rate, rate_err, slope, window;
  double t_end;
  size_t samples, bursts;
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
 * Δφ at every beat of cell 1 (a projective run records the beats of its
 * bursts, at simulated times). With a criterion (c->lock.tol > 0) the
 * record is sampled (plain: blocks of ES_DNS_BLOCK_BEATS beats; projective:
 * each burst) into es_lock, and the run ends early when the verdict is what
 * c->lock.stop asks for; at tmax an undecided run is DRIFTING.
 * Fills r (free with es_dns_result_free).
 * ES_EINVAL if tmax <= 0, an RK4 dt is outside (0, T0/4], the frozen M is
 * singular, the criterion's settings are bad, a projective run is not RK4,
 * or the run gives fewer than 4 beats; ES_EPREMISE (ES_PREMISE_BREAKDOWN)
 * if the run breaks down: the state stops being finite, a cell's poles
 * meet or M becomes singular on the way; ES_EFAIL if the adaptive
 * integration fails; ES_ENOMEM. r holds no arrays on error. */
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

/* Where the phase model dΔφ/dτ = Γ(Δφ) of g takes Δφ0 [rad]: the root its
 * flow reaches (the first in the direction of Γ(Δφ0); Δφ0 itself at a
 * root) into *dest, and the time [1/ω] it needs to come within tol [rad] of
 * it into *t_lock (RK4 with steps limited to 0.02 rad and 0.2/max|Γ'|).
 * Without a root on its way (Γ never changes sign) *dest is NaN and *t_lock
 * the time of one full 2π cycle. */
void es_dns_phase_model_fate(const es_gamma_result *g, double dphi0, double tol, double *dest,
                             double *t_lock);

/* The cost model of a run: the RK4 steps (counted as steps + extra_steps)
 * that the run c would take if the full model drifted as the phase model g
 * says (cycle period T0 [1/ω]): projective, the bursts and jumps planned by
 * the same rules from Γ's rates (read with a modelled error); plain, to the
 * phase model's lock and the window after it, or to the cap. Also the
 * verdict and end time it predicts. A relative measure: bin/sweep --dry-run
 * calibrates it against a sample of measured runs. */
double es_dns_predict_cost(const es_dns_config *c, const es_gamma_result *g, double T0,
                           es_lock_verdict *verdict, double *t_end);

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

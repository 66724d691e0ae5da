/* es_lock: when a direct simulation has answered its question (doc/sweeps.md,
 * "Runs that stop when answered"). A run reports samples of its phase difference: at simulated time t
 * [1/ω] the unwrapped Δφ [rad] and its drift rate R = dΔφ/dt [rad ω] with
 * the rate's standard error (a least-squares line through a block of
 * beats). Near a phase-locked state the drift is linear in the distance to
 * it, R ≈ s (Δφ - Δφ*), with s = Γ'(Δφ*) < 0 at a stable root and > 0 at an
 * unstable one; a lock is told from a slow drift by measuring s.
 *
 * A run is LOCKED at sample k when
 *   (1) the relaxation rate κ = -s is measured and positive: s is the
 *       secant (R_k - R_j)/(Δφ_k - Δφ_j) to the latest earlier sample j
 *       whose rate and Δφ both differ from R_k and Δφ_k by more than 10
 *       standard errors of the difference (no such sample: no lock yet);
 *   (2) the record covers the window [t_k - W, t_k], W = efolds/κ: a sample
 *       lies at or before t_k - W (near an unstable root a deviation grows
 *       by e^efolds over W; near a stable one it decays by as much);
 *   (3) every sample in the window has Δφ within tol of Δφ_k and a rate
 *       |R| <= κ tol (its distance to the lock by the linear law, |R|/κ,
 *       within tol).
 * It is DRIFTING when it is asked for the state only and Δφ has moved a
 * full 2π from its first sample (it passes every phase: no lock), or when
 * the caller's time cap ends it unlocked (es_lock_cap). */
#ifndef ES_LOCK_H
#define ES_LOCK_H

#include <stddef.h>

#include "es_error.h"

typedef enum { ES_LOCK_RUNNING = 0, ES_LOCK_LOCKED = 1, ES_LOCK_DRIFTING = 2 } es_lock_verdict;
/* what ends a run: its time cap only; a lock (or the cap); a lock or a full
 * 2π drift (the state is all that is asked) */
typedef enum { ES_LOCK_STOP_TMAX = 0, ES_LOCK_STOP_LOCKED = 1, ES_LOCK_STOP_STATE = 2 } es_lock_stop;

typedef struct {
  double tol;       /* [rad], > 0 */
  double efolds;    /* window in e-folding times 1/κ, > 0 */
  es_lock_stop stop;
} es_lock_config;

typedef struct {
  double t;         /* simulated time [1/ω] */
  double dphi;      /* unwrapped Δφ at t [rad] */
  double rate;      /* dΔφ/dt [rad ω] */
  double rate_err;  /* its standard error [rad ω], >= 0 */
  double dphi_err;  /* the standard error of dphi [rad], >= 0 */
} es_lock_sample;

typedef struct {
  es_lock_config c;
  es_lock_sample *s;
  size_t n, cap;
  double slope;     /* the latest measured s = dR/dΔφ [ω] (NaN before one is measured) */
  double window;    /* W of the lock [1/ω] (NaN unless locked) */
  es_lock_verdict verdict;
} es_lock;

/* An empty record under c. ES_EINVAL if tol or efolds is not positive and
 * finite. */
es_status es_lock_init(es_lock *L, const es_lock_config *c, es_err *err);
/* Appends a sample (times increasing) and updates L->slope and the verdict
 * (a verdict, once reached, stays). ES_ENOMEM. */
es_status es_lock_push(es_lock *L, const es_lock_sample *x, es_err *err);
/* A slope measured otherwise (a relaxation seen within a block of beats,
 * where all rates have vanished to their errors) for the record's end:
 * sets L->slope and re-decides at the last sample. */
void es_lock_set_slope(es_lock *L, double slope);
/* The caller's time cap ended the run: DRIFTING unless already decided. */
void es_lock_cap(es_lock *L);
/* The last sample (NULL when there is none). */
const es_lock_sample *es_lock_last(const es_lock *L);
void es_lock_free(es_lock *L);

/* The least-squares line through n >= 2 points (t[i], y[i]): its slope,
 * the slope's standard error, its value at t[n-1] and that value's
 * standard error (the errors 0 for n = 2) into the pointers (any may be
 * NULL). ES_EINVAL for n < 2 or equal times. */
es_status es_lock_fit_line(const double *t, const double *y, size_t n, double *slope,
                           double *slope_err, double *end, double *end_err, es_err *err);

#endif

/* es_noise: beat-to-beat variability. Independent white noise on each cell's
 * velocity equation,
 *   dŶi = [μ(1 − Ŷi²)Ŷi − X̂i − F̂i] dτ + √(2D) dWi,
 * reduces to first order to a phase difference
 *   dΔφ = Γ(Δφ) dτ + √(2 D_Δ) dW,   D_Δ = 2 D ⟨Zy²⟩_ψ,
 * and a free cell's phase diffuses with D_φ = D ⟨Zy²⟩, so its beat interval
 * has the coefficient of variation CV = √(2 D_φ T0)/(2π).
 *
 * Phase model: the stationary density of the Fokker–Planck equation on the
 * circle, P(Δφ) ∝ e^{φ(Δφ)} ∫_Δφ^{Δφ+2π} e^{−φ(y)} dy with φ = U/D_Δ, U' = Γ
 * (for ⟨Γ⟩ = 0 this is P ∝ e^{U/D_Δ}: stable roots, Γ' < 0, are maxima);
 * R = |⟨e^{iΔφ}⟩|, ⟨cos Δφ⟩ and the slip rate, 1/MFPT from Δφ to Δφ ± 2π.
 * Everything is a mean of a smooth periodic function, taken by the
 * trapezoid rule on a grid refined until it no longer changes (spectral).
 *
 * Langevin: the full coupled oscillators (the right-hand side of es_dns)
 * with additive noise, integrated by the stochastic Heun scheme (strong
 * order 1 for additive noise, deterministic order 2), ensembles of
 * realisations in OpenMP, each with its own GSL mt19937 stream seeded from
 * (seed, realisation index): the same seed gives the same bytes at any
 * thread count. */
#ifndef ES_NOISE_H
#define ES_NOISE_H

#include <stddef.h>

#include <gsl/gsl_rng.h>

#include "es_compliance.h"
#include "es_dns.h"
#include "es_error.h"
#include "es_gamma.h"
#include "es_limitcycle.h"
#include "es_prc.h"

/* ⟨Zy²⟩ over the phase grid of z (trapezoid on the periodic grid: spectral). */
double es_noise_zy2(const es_prc *z);
/* Beat-interval CV of a free cell, √(2 D ⟨Zy²⟩ T0)/(2π), for noise
 * intensity D [1/ω]; zy2 = ⟨Zy²⟩, T0 the period [1/ω]. */
double es_noise_beat_cv(double D, double zy2, double T0);
/* The inverse: D = (2π cv)² / (2 T0 ⟨Zy²⟩). */
double es_noise_D_from_cv(double cv, double zy2, double T0);

/* ---- phase model ---------------------------------------------------------- */
typedef struct {
  double R;          /* |⟨e^{iΔφ}⟩| */
  double arg;        /* arg ⟨e^{iΔφ}⟩ [rad] */
  double cos_mean;   /* ⟨cos Δφ⟩ (signed: +1 in phase, −1 anti-phase) */
  double slip_rate;  /* 1/MFPT from Δφ to Δφ ± 2π [ω], see es_noise_stationary */
  double mean_gamma; /* ⟨Γ⟩, the tilt of the potential [rad ω] */
  double barrier;    /* (max U − min U)/D_Δ of the periodic part of U */
  int n;             /* grid points used */
  double *x, *P;     /* density on x_j = −π + 2πj/n, j = 0..n−1 [1/rad] */
} es_noise_stationary;

/* Stationary density and its summaries for dΔφ = Γ dτ + √(2 D_Δ) dW, Γ the
 * series of g, D_Δ > 0 [rad²ω]. The grid starts at ≥ 4√B points (B = ΔU/D_Δ,
 * the barrier in units of the noise) and doubles until R, ⟨cos⟩ and both
 * means agree to 64(1 + B)ε between levels (the rounding of the exponent
 * U/D_Δ); ES_EINVAL if B > 1e9 or 2^20 points do not suffice. The slip rate
 * is 2 D_Δ / ((2π)² ⟨e^{Ũ/D_Δ}⟩⟨e^{−Ũ/D_Δ}⟩), Ũ the periodic part of U:
 * the exact inverse of the mean first-passage time from any Δφ to Δφ ± 2π
 * when ⟨Γ⟩ = 0 (the same at every start); with a tilt it errs by
 * O(|⟨Γ⟩| 2π/D_Δ), which the caller can read off mean_gamma. s is filled
 * (free with es_noise_stationary_free). */
es_status es_noise_stationary_compute(const es_gamma_result *g, double D_dphi,
                                      es_noise_stationary *s, es_err *err);
void es_noise_stationary_free(es_noise_stationary *s);

/* ---- the Heun scheme --------------------------------------------------------- */
/* Drift f(q) of an SDE dq = f(q) dτ + amp ∘ dW (additive, diagonal). Returns
 * nonzero on failure (the caller's ctx carries the reason). */
typedef int (*es_noise_field_fn)(void *ctx, const double *q, double *f);
/* One stochastic Heun step of size h: q̃ = q + f(q)h + ΔW,
 * q ← q + (f(q) + f(q̃))h/2 + ΔW, ΔW_i = amp[i] √h ξ_i (ξ standard normal
 * from r; components with amp[i] = 0 draw nothing). f0 holds f(q) on entry
 * and f(q_new) on return (one field evaluation a step is saved); work has
 * 2·dim doubles. Returns nonzero if the field failed. */
int es_noise_heun_step(es_noise_field_fn f, void *ctx, int dim, const double *amp, double *q,
                       double *f0, double h, gsl_rng *r, double *work);
/* Seeds of the per-realisation streams: a fixed hash of (seed, index). */
unsigned long es_noise_stream_seed(unsigned long seed, unsigned long index);

/* ---- Langevin simulation of the coupled pair ------------------------------------ */
typedef struct {
  es_dns_system sys; /* the deterministic pair (es_dns_force) */
  double D;          /* noise intensity on each Ŷ equation [1/ω], >= 0 */
  double dt;         /* Heun step [1/ω] */
  double tmax;       /* duration of each realisation [1/ω]; the first tenth is discarded */
  double dphi0;      /* initial Δφ = φ2 − φ1, both cells on the bare cycle [rad] */
  unsigned long seed;
  int realisations;  /* >= 2 (the standard errors come from their spread) */
  int nbins;         /* histogram bins on (−π, π] */
} es_noise_langevin_config;

typedef struct {
  double R, R_stderr;           /* |mean of e^{iΔφ}| over samples and realisations */
  double cos_mean, cos_stderr;
  double slip_rate, slip_stderr; /* passages of the lifted Δφ to ±2π from the last one [ω] */
  long slips;
  double measured_time;         /* summed over realisations [1/ω] */
  int nbins;
  double *bin_x, *hist;         /* bin centres [rad], density [1/rad] */
} es_noise_langevin_result;

/* Phase read-out shared by the Langevin runs: the asymptotic phase of a
 * state near the bare cycle to first order, φ = φc + Z(φc)·(q − q0(φc)), φc
 * the cycle phase at the state's angle atan2(−y, x) (periodic splines on
 * the cycle's grid; needs an angle that turns monotonically on the cycle). */
typedef struct es_noise_readout es_noise_readout;
es_status es_noise_readout_alloc(es_noise_readout **out, const es_limitcycle *lc,
                                 const es_prc *z, es_err *err);
void es_noise_readout_free(es_noise_readout *ro);
/* Phase [rad, in [0, 2π)] of q = (x, y) (thread-safe: no accelerator). */
double es_noise_readout_phase(const es_noise_readout *ro, const double q[2]);

/* Drift of the coupled pair q = (X1, Y1, X2, Y2) (es_dns's right-hand side).
 * Returns ES_EINVAL-free status: ES_EFAIL if M cannot be inverted. */
es_status es_noise_pair_field(const es_noise_langevin_config *c, const double q[4],
                              double f[4], es_err *err);
/* Advances q (4 values) by nsteps Heun steps of c->dt with noise c->D drawn
 * from r (r may be NULL when D = 0). */
es_status es_noise_pair_advance(const es_noise_langevin_config *c, double q[4], size_t nsteps,
                                gsl_rng *r, es_err *err);
/* The ensemble: R, ⟨cos Δφ⟩, slip rate with standard errors over
 * realisations, and the histogram of Δφ (arrays allocated; free with
 * es_noise_langevin_free). */
es_status es_noise_langevin_run(const es_noise_langevin_config *c, const es_limitcycle *lc,
                                const es_prc *z, es_noise_langevin_result *res, es_err *err);
void es_noise_langevin_free(es_noise_langevin_result *res);

/* ---- a free cell: the beat-interval CV ------------------------------------------------ */
typedef struct {
  double cv, cv_stderr;           /* of the intervals between maxima of x */
  double cv_iso, cv_iso_stderr;   /* the same with each maximum moved to its isochron */
  double mean_interval;           /* [1/ω] */
  long beats;
} es_noise_free_result;

/* Free Rayleigh cell (μ of lc) with noise D: intervals between maxima of x
 * (downward zero crossings of y at x > 0, located by cubic Hermite
 * interpolation) over `realisations` runs of tmax each (dt the Heun step),
 * CV = sd/mean with its standard error from the spread of the per-run CVs.
 * cv_iso shifts each maximum by −Zx(0)(x − x_max)/Ω0, the first-order phase
 * of the off-cycle state there, so that it estimates the phase-diffusion CV
 * (the raw CV adds the amplitude's jitter of the event). */
es_status es_noise_free_run(const es_limitcycle *lc, const es_prc *z, double D, double dt,
                            double tmax, unsigned long seed, int realisations,
                            es_noise_free_result *res, es_err *err);

/* ---- answers: thresholds of R ---------------------------------------------------------- */
/* Largest beat-interval CV at which the phase model's R >= target for the Γ
 * of g (bisection on log CV over [1e-6, 1], R falling with D; zy2 = ⟨Zy²⟩,
 * T0 [1/ω]). 0 if R < target already at 1e-6, 1 if R >= target at CV = 1. */
es_status es_noise_cv_at_R(const es_gamma_result *g, double zy2, double T0, double target,
                           double *cv, es_err *err);
/* Distance d in [d_min, d_max] [µm] at which R(d) crosses target for the
 * pair's orientations, coupling c and D_Δ (bisection on log d, Γ recomputed
 * in ws at each d; pair is modified). NAN if R − target does not change
 * sign between the ends. */
es_status es_noise_distance_at_R(es_gamma_workspace *ws, es_pair *pair, const es_gamma_config *c,
                                 double D_dphi, double d_min, double d_max, double target,
                                 double *d, es_err *err);

/* ---- the study of a noisy pair (bin/noise) ---------------------------------- */
typedef enum { ES_NOISE_PHASE = 0, ES_NOISE_LANGEVIN = 1, ES_NOISE_FREE = 2 } es_noise_method;

typedef struct {
  es_noise_method method;
  double D;          /* noise intensity [1/ω], >= 0; NaN: from beat_cv */
  double beat_cv;    /* the free cell's beat-interval CV (when D is NaN) */
  es_dns_system sys; /* the pair, k, coupling scale, geometry (mu: the cycle's) */
  int cheb;          /* Chebyshev degree of Γ */
  double d_min, d_max; /* R against distance on [d_min, d_max] [µm] (phase model) */
  int n_d;           /* log-spaced distances, >= 2 */
  double target;     /* the R of the thresholds cv_R_half, d_R_half (0.5) */
  /* Langevin runs and the free cell (ES_NOISE_LANGEVIN, ES_NOISE_FREE) */
  double dt, tmax;
  unsigned long seed;
  int realisations, nbins;
} es_noise_study_config;

typedef struct {
  double zy2, D, D_phi, D_dphi, beat_cv; /* the noise as used, and the CV it gives */
  double dGamma, mean_Gamma, dphi_star;   /* Γ of the pair */
  double cv_half;  /* beat CV at which R = target (phase model) */
  double d_half;   /* distance [µm] at which R = target; NaN if not crossed in range */
  es_noise_stationary st;        /* at the pair's distance (n = 0 when D = 0) */
  double *d, *R;                 /* R(d) on n_d distances (NULL when D = 0) */
  int n_d;
  es_noise_langevin_result lgv;  /* ES_NOISE_LANGEVIN */
  es_noise_free_result free;     /* ES_NOISE_FREE */
} es_noise_study;

/* The checks of es_noise_study_run that need no cycle: the noise is given,
 * and positive where the method needs it (c->sys is not read). */
es_status es_noise_study_check(const es_noise_study_config *c, es_err *err);
/* The study of the pair c->sys on the cycle lc with its Z: the noise from D
 * or beat_cv, Γ, the stationary density and R(d) of the phase model, the
 * thresholds, and by c->method a Langevin ensemble (started at the lock) or
 * the free cell's measured CV. ES_EINVAL naming the quantity ("D", "beat_cv")
 * when the noise is missing, when the phase model or the free cell is given
 * none, or when a positive noise underflows in D, D_Δ (too small to compute
 * with). s is filled (es_noise_study_free) even on failure. */
es_status es_noise_study_run(const es_noise_study_config *c, const es_limitcycle *lc,
                             const es_prc *z, es_noise_study *s, es_err *err);
void es_noise_study_free(es_noise_study *s);

#endif

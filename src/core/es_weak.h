/* es_weak: checks the premises of the phase reduction before Γ is trusted
 * (doc/model.md §12).
 *
 * The reaction force F̂ = M⁻¹X/k enters the oscillator beside its unit
 * restoring force x, so the dimensionless coefficients
 *   κ_self  = (M⁻¹)11/k        (self-response),
 *   κ_inter = s |(M⁻¹)12|/k    (interaction, s = coupling scale)
 * measure the perturbation. Calibration (μ = 1, measured by the extremes
 * tests' development runs: locking rate of the direct simulation against
 * Γ'(Δφ*) of the phase model, and Ω against es_selfcycle_exact_frequency):
 *  - the self-response costs the phase model ~0.55 κ_self in its locking
 *    rates (3% at the paper's σ = 5 µm, κ_self = 0.048; 10% at σ = 1 µm,
 *    κ_self = 0.19; 35% at σ = 0.25 µm, κ_self = 0.72) and O(κ²) in Ω
 *    (15% at κ_self = 1.8, 600% at κ_self = 177, σ = 1e-3 µm). κ_self grows
 *    like 0.18/σ for σ << l;
 *  - the interaction costs ~4 κ_inter (12-19% at κ_inter = 0.03-0.05, a
 *    factor 3.4 at κ_inter = 0.15); the paper's scenes have κ_inter <= 1.5e-3.
 * Warn at ~10%, refuse at ~50% or more.
 * The cycle's attraction matters too: the reduction assumes the coupling
 * slow against the relaxation of the amplitude, at the rate |λ| of the
 * nontrivial Floquet exponent (λ ≈ -μ for small μ). Measured for the paper's
 * scenes (direct simulation against the phase model, synchronisation time):
 * the error follows the product ρ = κ_inter κ_self / λ² — 0.6% at
 * ρ = 8e-4 (μ = 0.3), 1.5% at 7e-3 (μ = 0.1), 7% at 0.024 (μ = 0.03, coupling
 * scale 0.3), 80-125% at 0.05-0.08 (μ = 0.03), the wrong locked state at
 * 0.86 (μ = 0.01, scene B); at μ >= 1 ρ < 1e-4 (the κ limits above bind
 * first). Warn at ρ > 0.005, refuse at ρ >= 0.04. In the dynamic geometry the cell
 * length l + X must also stay positive over the cycle (x_max < l): at X = -l
 * the two poles of a cell meet and M11 vanishes (at μ = 100 the cycle's
 * x_max = 38.8 µm exceeds l = 20 µm). */
#ifndef ES_WEAK_H
#define ES_WEAK_H

#include "es_compliance.h"
#include "es_error.h"

#define ES_WEAK_SELF_WARN 0.2
#define ES_WEAK_SELF_FAIL 1.0
#define ES_WEAK_INTER_WARN 0.025
#define ES_WEAK_INTER_FAIL 0.1
#define ES_WEAK_RELAX_WARN 0.005
#define ES_WEAK_RELAX_FAIL 0.04

typedef enum { ES_WEAK_OK = 0, ES_WEAK_WARN = 1, ES_WEAK_FAIL = 2 } es_weak_verdict;

typedef struct {
  double kappa_self;   /* max of (M⁻¹)11/k, (M⁻¹)22/k over the cycle's X range */
  double kappa_inter;  /* max of s |(M⁻¹)12|/k over the same range */
  double relax;        /* κ_inter κ_self / λ²: coupling against the cycle's relaxation */
  double stretch;      /* x_max / l */
  double excess;       /* worst κ / its refusal limit: >= 1 means refused */
  es_weak_verdict verdict;
  int undefined;       /* 1: the model itself breaks down (the dynamic geometry's poles
                        * cross, or M is singular): no direct simulation either */
  char message[512];   /* empty when ES_WEAK_OK */
} es_weak_report;

/* Evaluates the premises for pair g, stiffness k [nN/µm], the cycle's
 * amplitude x_max [µm] and nontrivial Floquet exponent floquet (< 0, in the
 * oscillator's time unit: es_limitcycle.floquet), geometry and coupling
 * scale. In the dynamic geometry
 * the coefficients are sampled on a 9 x 9 grid of (X1, X2) over
 * [-x_max, x_max]²; frozen: X = 0. Returns ES_EPREMISE with the report's
 * message when the verdict is ES_WEAK_FAIL (so a stage can stop with exit
 * status 3; err->premise says which: weak coupling, poles crossing, singular
 * M), ES_EINVAL for bad arguments, ES_OK otherwise (a stage prints the message when it is
 * ES_WEAK_WARN). */
es_status es_weak_check(const es_pair *g, double k, double x_max, double floquet,
                        es_geometry geometry, double scale, es_weak_report *rep, es_err *err);

#endif

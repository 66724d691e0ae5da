/* es_greens: the elastic half-space as a substrate type (es_substrate.h):
 * the in-plane surface Green tensor of a point force (Boussinesq-Cerruti)
 * and its Gaussian-smoothed form K = G*S in closed form (exponentially
 * scaled modified Bessel functions), doc/model.md §3, doc/substrate.md.
 * Every use goes through the type's table; only the scaled Bessel functions
 * behind it are exported besides (the tests and es_quad check them).
 * Parameters: σ > 0 [µm], E > 0 [kPa], -1 < ν <= 0.5 (the type's check). */
#ifndef ES_GREENS_H
#define ES_GREENS_H

#include "es_substrate.h"

/* The half-space type: K = C [A(X) δ + ν j(X)/(4σ²) r r], X = r²/(4σ²),
 * C = (1+ν)/(√(2π) E σ), A = (1-ν/2) ĩ0 - (ν/2) ĩ1;
 * g_L = (1-ν)/(μ q), g_T = 1/(μ q), μ = E/(2(1+ν)); elastic response. */
extern const es_substrate_type es_greens_halfspace;

/* For the far-field compliance path (doc/model.md §5): the scaled Bessel
 * function ĩ0 = e^{-X} I0 and j = ĩ1/X with their derivatives in X
 * (X = r²/(4σ²) >= 0, dimensionless), each a positive integral computed
 * without cancellation: f = {ĩ0, -ĩ0' = ĩ0 - ĩ1, ĩ0'', j, -j', j''}. */
void es_greens_bessel_derivs(double X, double f[6]);
/* The hot-path pair ĩ0(X), j(X) = ĩ1(X)/X (X >= 0) behind every closed-form
 * kernel call: tables + asymptotic series, a few ulps from GSL. Thread-safe
 * (tables built once). */
void es_greens_bessel_i0_j(double X, double *i0, double *j);
/* The same pair for n independent arguments X[0..n-1] >= 0 (dimensionless), evaluated
 * together so that their latencies overlap: bit for bit equal to n calls of
 * es_greens_bessel_i0_j (same operations in the same order per value). */
void es_greens_bessel_i0_j_batch(int n, const double *X, double *i0, double *j);

#endif

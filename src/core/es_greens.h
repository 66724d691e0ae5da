/* es_greens: in-plane surface Green tensor of an elastic half-space (point
 * force, Boussinesq-Cerruti) and its Gaussian-smoothed form K = G*S in closed
 * form (exponentially scaled modified Bessel functions), doc/model.md §3.
 * Units: positions in µm, tensors in µm/nN. A symmetric 2x2 tensor is stored
 * as {xx, xy, yy}. The closed-form functions do no checks: they expect a
 * valid medium (σ > 0, E > 0, -1 < ν <= 0.5; the stages check the
 * parameters) and propagate NaN. */
#ifndef ES_GREENS_H
#define ES_GREENS_H

#include "es_error.h"

typedef struct {
  double sigma; /* Gaussian width of a pole [µm] */
  double nu;    /* Poisson ratio */
  double E;     /* Young's modulus [kPa = nN/µm²] */
} es_elastic;

/* Point tensor G [µm/nN] at (x, y) [µm] != 0 (singular at the origin). */
void es_greens_point(const es_elastic *m, double x, double y, double G[3]);
/* Radial decomposition K = Kpar r̂r̂ + Kperp (1 - r̂r̂) [µm/nN] at distance
 * r >= 0 [µm] (at r = 0 both equal K(0)). */
void es_greens_kernel_radial(const es_elastic *m, double r, double *kpar,
                             double *kperp);
/* Smoothed tensor K = G*S [µm/nN] at (x, y) [µm], any point including 0. */
void es_greens_kernel(const es_elastic *m, double x, double y, double K[3]);
/* a·K(x, y)·b [µm/nN] for unit vectors a, b and (x, y) in µm: what the
 * compliance sums need (no square root, finite at the origin). */
double es_greens_kernel_project(const es_elastic *m, double x, double y,
                                const double a[2], const double b[2]);
/* es_greens_kernel_project at n points (x[i], y[i]) into v[i], same values. */
void es_greens_kernel_project_n(const es_elastic *m, int n, const double *x, const double *y,
                                const double a[2], const double b[2], double *v);
/* K(0) = (1+ν)(2-ν)/(2√(2π) E σ) [µm/nN]: the isotropic self value. */
double es_greens_kernel_origin(const es_elastic *m);
/* Independent check: K = G*S [µm/nN] at (x, y) [µm] by adaptive 2-D
 * quadrature (GSL QAG in polar coordinates around the singularity; split
 * finite ranges up to r + 40σ, where the Gaussian underflows), relative
 * tolerance rtol. ES_EINVAL if the medium or point is invalid or rtol lies
 * outside [1e-14, 1e-2]; ES_ENOMEM; ES_EFAIL if QAG fails (K undefined). */
es_status es_greens_quadrature(const es_elastic *m, double x, double y,
                               double rtol, double K[3], es_err *err);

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
/* Second directional derivative (a·∇)(b·∇) of a·K(x, y)·b [µm/nN per µm²]
 * for unit vectors a, b at (x, y) [µm] (closed form, doc/model.md §3). */
double es_greens_kernel_dd(const es_elastic *m, double x, double y,
                           const double a[2], const double b[2]);
/* Mixed second difference Σ_{s,t=±1} s t a·K(d + s ha a + t hb b)·b
 * [µm/nN], d = (dx, dy) and half-lengths ha, hb in µm, evaluated without
 * cancellation as ∫∫ (a·∇)(b·∇)(a·K·b) du dv over [-ha, ha] x [-hb, hb] by
 * fixed 12x12-point Gauss-Legendre: meant for |d| >~ 5 (ha + hb), where the
 * integrand is smooth on the square. NaN if GSL could not build the
 * Gauss-Legendre table. */
double es_greens_mixed_difference(const es_elastic *m, double dx, double dy,
                                  const double a[2], double ha,
                                  const double b[2], double hb);

/* Radial table for bin/greens: r_k = rmax (k/(n-1))² [µm], k = 0..n-1 (dense
 * near 0); K along and across r̂, the point tensor G at r_k (k >= 1; entry 0
 * is left for the caller: G is singular there) [µm/nN] and, unless quad_rel
 * is NULL, the relative difference of the closed form to
 * es_greens_quadrature(rtol) at (r_k, 0) (the costly part: a 2-D adaptive
 * quadrature a point).
 * Arrays of n, allocated by the caller. ES_EINVAL if n < 2 or rmax <= 0;
 * errors of es_greens_quadrature are passed on (arrays then partly
 * filled). */
es_status es_greens_tabulate(const es_elastic *m, int n, double rmax, double rtol,
                             double *r, double *kpar, double *kperp,
                             double *gpar, double *gperp, double *quad_rel,
                             es_err *err);

#endif

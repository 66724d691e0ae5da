/* es_greens: in-plane surface Green tensor of an elastic half-space (point
 * force, Boussinesq-Cerruti) and its Gaussian-smoothed form K = G*S in closed
 * form (exponentially scaled modified Bessel functions). Units: r in µm,
 * tensors in µm/nN. A symmetric 2x2 tensor is stored as {xx, xy, yy}. */
#ifndef ES_GREENS_H
#define ES_GREENS_H

#include "es_error.h"

typedef struct {
  double sigma; /* Gaussian width of a pole [µm] */
  double nu;    /* Poisson ratio */
  double E;     /* Young's modulus [kPa = nN/µm²] */
} es_elastic;

/* Point tensor G at (x, y) != 0. */
void es_greens_point(const es_elastic *m, double x, double y, double G[3]);
/* Radial decomposition K = Kpar r̂r̂ + Kperp (1 - r̂r̂), valid for all r >= 0
 * (at r = 0 both equal K(0)). */
void es_greens_kernel_radial(const es_elastic *m, double r, double *kpar,
                             double *kperp);
/* Smoothed tensor K = G*S at (x, y), closed form. */
void es_greens_kernel(const es_elastic *m, double x, double y, double K[3]);
/* a·K(x, y)·b for unit vectors a, b: what the compliance sums need. */
double es_greens_kernel_project(const es_elastic *m, double x, double y,
                                const double a[2], const double b[2]);
/* es_greens_kernel_project at n points (x[i], y[i]) into v[i], same values. */
void es_greens_kernel_project_n(const es_elastic *m, int n, const double *x, const double *y,
                                const double a[2], const double b[2], double *v);
/* K(0) = (1+ν)(2-ν)/(2√(2π) E σ): the isotropic self value. */
double es_greens_kernel_origin(const es_elastic *m);
/* Independent check: G*S by adaptive 2-D quadrature (GSL QAG in polar
 * coordinates around the singularity; split finite ranges up to r + 40σ,
 * where the Gaussian underflows), relative tolerance rtol in [1e-14, 1e-2]. */
es_status es_greens_quadrature(const es_elastic *m, double x, double y,
                               double rtol, double K[3], es_err *err);

/* Added for the far-field compliance path. */
/* Scaled Bessel function ĩ0 = e^{-X} I0 and j = ĩ1/X with derivatives in X,
 * each a positive integral computed without cancellation:
 * f = {ĩ0, -ĩ0' = ĩ0 - ĩ1, ĩ0'', j, -j', j''}, X >= 0. */
void es_greens_bessel_derivs(double X, double f[6]);
/* The hot-path pair ĩ0(X), j(X) = ĩ1(X)/X (X >= 0) behind every closed-form
 * kernel call: tables + asymptotic series, a few ulps from GSL. */
void es_greens_bessel_i0_j(double X, double *i0, double *j);
/* Second directional derivative (a·∇)(b·∇) of a·K(x, y)·b (closed form). */
double es_greens_kernel_dd(const es_elastic *m, double x, double y,
                           const double a[2], const double b[2]);
/* Mixed second difference Σ_{s,t=±1} s t a·K(d + s ha a + t hb b)·b,
 * evaluated without cancellation as ∫∫ (a·∇)(b·∇)(a·K·b) du dv over
 * [-ha, ha] x [-hb, hb] by fixed 12x12-point Gauss-Legendre: meant for
 * |d| >~ 5 (ha + hb), where the integrand is smooth on the square. */
double es_greens_mixed_difference(const es_elastic *m, double dx, double dy,
                                  const double a[2], double ha,
                                  const double b[2], double hb);

/* Radial table for bin/greens: r_k = rmax (k/(n-1))², k = 0..n-1 (dense near
 * 0); K along and across r̂, the point tensor G at r_k (k >= 1; entry 0 is
 * left for the caller: G is singular there) and the relative difference of
 * the closed form to es_greens_quadrature(rtol) at (r_k, 0). Arrays of n. */
es_status es_greens_tabulate(const es_elastic *m, int n, double rmax, double rtol,
                             double *r, double *kpar, double *kperp,
                             double *gpar, double *gperp, double *quad_rel,
                             es_err *err);

#endif

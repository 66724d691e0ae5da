/* es_layer: in-plane surface response of an elastic layer of thickness h on
 * a rigid base (doc/layer.md): the Fourier compliances g_L(q), g_T(q) in
 * closed form, the Gaussian-smoothed kernel K(r) and the point kernel G(r)
 * by a Hankel quadrature with an error estimate, a Chebyshev table of K for
 * the hot paths, and the Merkel et al. (2007) empirical fit for comparison.
 *
 * Conventions are those of es_greens (doc/model.md §3): positions in µm,
 * tensors in µm/nN, a symmetric 2x2 tensor stored as {xx, xy, yy},
 * K = K∥ r̂r̂ + K⊥ (1 − r̂r̂); Fourier compliances in µm³/nN with
 * f(r) = ∫ d²q/(2π)² e^{iq·r} f̂(q), û = [g_L q̂q̂ + g_T (1 − q̂q̂)] t̂.
 *
 * Gauge. On a no-slip base K is the physical response. On a free-slip base a
 * net force has no finite response (g ~ 1/q² as q -> 0: the layer slides),
 * so K is defined up to a constant isotropic tensor; es_layer reports it in
 * the gauge K(0) = K_half(0), the half-space self value (the smoothed
 * kernel), and G(r) − G_half(r) -> 0 as r -> 0 (the point kernel). Only
 * differences of K are physical there; a force-free dipole feels only those.
 * With h = +inf every function returns the half-space (es_greens) values. */
#ifndef ES_LAYER_H
#define ES_LAYER_H

#include "es_error.h"

typedef enum {
  ES_LAYER_NO_SLIP = 0,  /* bonded to the base: u = 0 at z = -h */
  ES_LAYER_FREE_SLIP = 1 /* u_z = 0 and no shear traction at z = -h */
} es_layer_base;

typedef struct {
  double sigma;       /* Gaussian width of a pole [µm] (> 0) */
  double nu;          /* Poisson ratio, -1 < ν <= 0.5 */
  double E;           /* Young's modulus [kPa = nN/µm²] (> 0) */
  double h;           /* layer thickness [µm] (> 0; +inf: the half-space) */
  es_layer_base base; /* boundary condition at z = -h */
} es_layer_medium;

/* ES_OK, or ES_EINVAL naming the quantity that is out of range. */
es_status es_layer_check(const es_layer_medium *m, es_err *err);
/* "no-slip" / "free-slip" (NULL for an unknown value), and back: ES_EINVAL
 * for any other name. */
const char *es_layer_base_name(es_layer_base b);
es_status es_layer_base_parse(const char *s, es_layer_base *b, es_err *err);

/* Fourier compliances g_L (along q), g_T (across) [µm³/nN] at wavenumber
 * q > 0 [1/µm], accurate to a few ulps at every qh (closed forms for qh < 1,
 * half-space plus excess beyond). No checks (NaN propagates). */
void es_layer_fourier(const es_layer_medium *m, double q, double *gL, double *gT);
/* The excess over the half-space, g − g_half with g_half,L = (1−ν)/(μq),
 * g_half,T = 1/(μq), μ = E/(2(1+ν)) [µm³/nN]: without cancellation (it decays
 * like e^{-2qh}). */
void es_layer_fourier_excess(const es_layer_medium *m, double q, double *dgL, double *dgT);

/* Smoothed kernel K∥, K⊥ [µm/nN] at distance r >= 0 [µm] by quadrature:
 * half-space closed form plus the Hankel transform of the excess, composite
 * 20-point Gauss-Legendre, panels halved until two successive results agree.
 * *errest (may be NULL) is the conservative absolute error estimate
 * [µm/nN], at most rtol times the scale s = K_half(0) + ∫|excess integrand|.
 * ES_EINVAL for a bad medium, r or rtol (outside [1e-14, 1e-2]); ES_EFAIL if
 * rtol is not reached with 2^22 panels. */
es_status es_layer_kernel_exact(const es_layer_medium *m, double r, double rtol, double *kpar,
                                double *kperp, double *errest, es_err *err);
/* Point kernel G∥, G⊥ [µm/nN] at r > 0 [µm] (no smoothing), the same way;
 * the scale of rtol is |G_half(r)| + ∫|excess integrand|. h must be finite. */
es_status es_layer_point_exact(const es_layer_medium *m, double r, double rtol, double *gpar,
                               double *gperp, double *errest, es_err *err);
/* No-slip only: the offset c = K(0) − K_half(0) [µm/nN] (isotropic, < 0;
 * c ≈ −a(ν)/(4π μ h) for h >> σ, a(1/2) = (3/2) ln 2, doc/layer.md), with
 * the error estimate of es_layer_kernel_exact. ES_EINVAL on a free-slip base
 * (undefined there) or for a bad medium. */
es_status es_layer_offset(const es_layer_medium *m, double rtol, double *c, double *errest,
                          es_err *err);

/* The decay rate y0 of a no-slip layer's kernel, K ~ e^{-y0 r/h} beyond
 * r ~ h (doc/layer.md §6): the smallest positive root of
 * κ cos 2y - 2y² + (1+κ²)/2 = 0, κ = 3 - 4ν (the P-SV denominator at
 * q = i y/h), or π/2 (the pole of tanh qh) if that is nearer; 0.739085 at
 * ν = 1/2 (cos y = y). */
double es_layer_decay_rate(double nu);

/* The largest distance r [µm] at which the layer's kernel is served (the
 * table and its nodes): where a node's quadrature would start with more
 * than 4096 panels, r = 4·4096/min(9.5/σ, 30/h) (1.1e4 µm at h = 20 µm,
 * σ = 5 µm); +inf for h = inf. */
double es_layer_range(const es_layer_medium *m);

/* A Chebyshev table of K∥(r), K⊥(r) in u = r²: dyadic panels [0, σ²],
 * [σ², 2σ²], [2σ², 4σ²], ..., each fitted at the lowest degree 16, 32 or 64
 * (else bisected) whose error, measured against the exact quadrature at the
 * angular midpoints between the Chebyshev-Lobatto nodes, is at most tol
 * times s = |K(0)|. A panel depends on the medium and its place alone:
 * those up to rmax are built with the table, any other on its first use
 * (under a lock; published complete, never changed), so the values are the
 * same bits whatever was asked before, in any thread. Beyond
 * es_layer_range, or where a panel cannot be built, the values are NaN.
 * Thread-safe. */
typedef struct es_layer_table es_layer_table;
/* ES_EINVAL for a bad medium, rmax (> 0 µm) or tol ([1e-14, 1e-3]);
 * ES_ENOMEM; ES_EFAIL if a panel cannot be fitted. *t is NULL on error.
 * Panels up to min(rmax, range) are built now. */
es_status es_layer_table_build(es_layer_table **t, const es_layer_medium *m, double rmax,
                               double tol, es_err *err);
/* Builds the panels up to rmax [µm] now (reporting a failure, which a
 * value would only show as NaN). ES_EINVAL beyond es_layer_range. */
es_status es_layer_table_extend(es_layer_table *t, double rmax, es_err *err);
void es_layer_table_free(es_layer_table *t);
/* The largest error measured on the check grids of the panels built so
 * far, relative to s; s [µm/nN]; the tolerance asked; the range [µm]; the
 * number of panels and of coefficients built so far; the medium. */
double es_layer_table_error(const es_layer_table *t);
double es_layer_table_scale(const es_layer_table *t);
double es_layer_table_tolerance(const es_layer_table *t);
double es_layer_table_range(const es_layer_table *t);
int es_layer_table_panels(const es_layer_table *t);
int es_layer_table_coefficients(const es_layer_table *t);
const es_layer_medium *es_layer_table_medium(const es_layer_table *t);
/* K∥, K⊥ [µm/nN] at r >= 0 [µm]. */
void es_layer_table_radial(const es_layer_table *t, double r, double *kpar, double *kperp);
/* k = {K∥, K⊥} at r >= 0 [µm] with their derivatives in u = r²: d1 the
 * first [µm/nN per µm²], d2 the second [per µm⁴] (of the interpolant). NaN
 * for h = inf (es_greens has its own). */
void es_layer_table_derivs(const es_layer_table *t, double r, double k[2], double d1[2],
                           double d2[2]);
/* K at (x, y) [µm] into K[3] = {xx, xy, yy} [µm/nN]. */
void es_layer_table_kernel(const es_layer_table *t, double x, double y, double K[3]);
/* a·K(x, y)·b [µm/nN] for unit vectors a, b (no square root). */
double es_layer_table_project(const es_layer_table *t, double x, double y, const double a[2],
                              const double b[2]);
/* es_layer_table_project at n points into v[i], the same values. */
void es_layer_table_project_n(const es_layer_table *t, int n, const double *x, const double *y,
                              const double a[2], const double b[2], double *v);
/* K(0) [µm/nN] (isotropic). */
double es_layer_table_origin(const es_layer_table *t);

/* The empirical point kernel of Merkel et al. (Biophys. J. 93, 3314, 2007)
 * for a no-slip layer at ν = 1/2, in the form used by public TFM software:
 * G∥, G⊥ [µm/nN] at r > 0 [µm] for E [kPa] and h [µm] (doc/layer.md). */
void es_layer_merkel_point(double E, double h, double r, double *gpar, double *gperp);

#endif

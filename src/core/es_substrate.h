/* es_substrate: the substrate seam (doc/substrate.md). A substrate type is a
 * table of functions, one per quantity the model asks of the medium (as
 * GSL's gsl_odeiv2_step_type is for steppers); an es_substrate value is a
 * type and its physical parameters. Every kernel evaluation in the code goes
 * through the type's table, so a second type (an elastic layer) plugs in
 * without a change to the callers. Units: positions in µm, tensors in µm/nN,
 * wavenumbers in 1/µm, Fourier compliances in µm³/nN. A symmetric 2x2
 * tensor is stored as {xx, xy, yy}. The kernel functions do no checks (see
 * es_substrate_check) and propagate NaN. */
#ifndef ES_SUBSTRATE_H
#define ES_SUBSTRATE_H

#include "es_error.h"

typedef struct es_substrate_type es_substrate_type;

/* A substrate: its type and its parameters, a plain value (copied into
 * pairs and caches). A later type adds its parameters here (and to
 * es_substrate_equal). */
typedef struct {
  const es_substrate_type *type;
  double sigma; /* Gaussian width of a pole [µm]: the smoothing of K */
  double nu;    /* Poisson ratio, -1 < ν <= 0.5 */
  double E;     /* Young's modulus [kPa = nN/µm²]: the static (relaxed) one */
  double h;     /* layer thickness [µm]; +inf for the half-space */
  int base;     /* a layer's base (es_layer_base: 0 no-slip, 1 free-slip); 0 otherwise */
  const void *state; /* the type's precomputed, read-only data for these parameters
                      * (e.g. a tabulated kernel), owned by whoever built it and
                      * outliving every copy; NULL for the half-space */
} es_substrate;

struct es_substrate_type {
  const char *name; /* e.g. "half-space" */
  /* ES_EINVAL naming the parameter if s is outside the type's domain. */
  es_status (*check)(const es_substrate *s, es_err *err);

  /* ---- the smoothed surface kernel K = G*S [µm/nN] (S: the pole's
   * Gaussian of width σ). Only differences of K enter the compliance of a
   * force-free dipole: a uniform offset of K cancels in M. */
  /* K(0): isotropic, K(0) = Kpar(0) = Kperp(0). */
  double (*origin)(const es_substrate *s);
  /* Radial parts K = Kpar r̂r̂ + Kperp (1 - r̂r̂) at distance r >= 0. */
  void (*radial)(const es_substrate *s, double r, double *kpar, double *kperp);
  /* dKpar/dr [µm/nN per µm] at r >= 0. */
  double (*radial_slope)(const es_substrate *s, double r);
  /* The tensor K at (x, y), any point including 0. */
  void (*kernel)(const es_substrate *s, double x, double y, double K[3]);
  /* a·K(x, y)·b for unit vectors a, b: what the compliance sums use. */
  double (*project)(const es_substrate *s, double x, double y, const double a[2],
                    const double b[2]);
  /* The batched kernel: radial at nr distances r[i] into kpar[i], kperp[i]
   * and project at np points (x[i], y[i]) into v[i], as one batch (a
   * compliance matrix needs both: its latencies overlap). Bit for bit the
   * values of nr calls of radial and np calls of project; nr or np may be 0
   * (then their arrays are not read). */
  void (*batch)(const es_substrate *s, int nr, const double *r, double *kpar, double *kperp,
                int np, const double *x, const double *y, const double a[2], const double b[2],
                double *v);

  /* ---- the point kernel G [µm/nN] at (x, y) != 0 (unsmoothed). */
  void (*point)(const es_substrate *s, double x, double y, double G[3]);

  /* ---- Fourier compliances [µm³/nN] at wavenumber q > 0: with
   * f(r) = ∫ d²q/(2π)² e^{iq·r} f̂(q), a tangential surface traction t̂(q)
   * gives û = [g_L q̂q̂ + g_T (1 - q̂q̂)] t̂ (unsmoothed). */
  void (*fourier)(const es_substrate *s, double q, double *gL, double *gT);

  /* ---- far field: what the far-field path of M12 needs (doc/model.md §5). */
  /* (a·∇)(b·∇)(a·K(x, y)·b) [µm/nN per µm²]. */
  double (*kernel_dd)(const es_substrate *s, double x, double y, const double a[2],
                      const double b[2]);
  /* Σ_{s,t=±1} s t a·K(d + s ha a + t hb b)·b [µm/nN], d = (dx, dy),
   * half-lengths ha, hb [µm]; meant for |d| >~ 5 (ha + hb): without
   * cancellation, or (far_is_sum) the four-term sum of project. */
  double (*mixed_difference)(const es_substrate *s, double dx, double dy, const double a[2],
                             double ha, const double b[2], double hb);
  /* 1 if mixed_difference is the four-term sum of project (its rounding is
   * the sum's, es_compliance_direct_rounding), 0 if free of cancellation. */
  int far_is_sum;
  /* Leading far-field M12 [µm/nN] of two point dipoles of lengths L1, L2
   * [µm] at angles θ1, θ2 [rad] to their separation d [µm] (along x). */
  double (*dipole)(const es_substrate *s, double d, double theta1, double theta2, double L1,
                   double L2);
  /* A priori bound on the relative error of dipole(d, θ1, θ2, L0, L0) as
   * M12 of real dipoles of pole separation up to L [µm] (L0: at rest);
   * +inf where the type has no power law (far_power 0). */
  double (*dipole_error)(const es_substrate *s, double d, double theta1, double theta2,
                         double L0, double L);
  /* n of the point-dipole law M12 ~ d^-n that dipole computes (3 for the
   * half-space), or 0 if the type has none (dipole is then NaN: a no-slip
   * layer decays exponentially beyond d ~ h). */
  int (*far_power)(const es_substrate *s);

  /* ---- accuracy */
  /* A bound [µm/nN] on the error of origin, radial, kernel, project and
   * batch values beyond the few ulps of rounding that
   * es_compliance_direct_rounding counts (0 for a closed form; a table's
   * interpolation error). */
  double (*kernel_error)(const es_substrate *s);

  /* ---- an independent evaluation of K at (x, y) to relative tolerance
   * rtol, for checks (slow). ES_EINVAL for a bad point or rtol; ES_EFAIL if
   * the quadrature fails. */
  es_status (*reference)(const es_substrate *s, double x, double y, double rtol, double K[3],
                         es_err *err);
  /* The four-term sum of M12, Σ_{s,t=±1} s t a·K(-(d, 0) + s ha a - t hb b)·b
   * [µm/nN] (d, half-lengths ha, hb in µm), by an independent method into
   * *value with an error bound *abserr [µm/nN]: the reference of the
   * compliance's direct and far paths (slow; for checks and the trade-off
   * study). The half-space: es_quad's quadruple precision (a half-space
   * reference only); a layer: the exact quadrature of K at the four points.
   * ES_EFAIL if a quadrature fails. */
  es_status (*reference_cross)(const es_substrate *s, double d, const double a[2], double ha,
                               const double b[2], double hb, double *value, double *abserr,
                               es_err *err);

  /* ---- frequency response: the complex modulus ratio E*(ω)/E (E the
   * static modulus above) at angular frequency ω [1/time unit of the
   * oscillator] (time dependence e^{+iωt}); by the correspondence principle
   * every compliance at ω is the static one divided by it (all kernels are
   * ∝ 1/E at fixed ν). An elastic substrate answers 1
   * (es_substrate_response_elastic); a standard linear solid would answer
   * es_rheology_stiffening. (_Complex, not <complex.h>'s complex: this
   * header is included everywhere and must not define I.) */
  double _Complex (*response)(const es_substrate *s, double omega);
};

/* Fills s with type t and the parameters every type has (h = +inf, base 0,
 * no state: a layer adds its own, es_layer_substrate_init). */
void es_substrate_init(es_substrate *s, const es_substrate_type *t, double sigma, double nu,
                       double E);
/* 1 if a and b are the same type with the same parameters (bitwise), else
 * 0: the key of caches of anything computed from the kernel. */
int es_substrate_equal(const es_substrate *a, const es_substrate *b);
/* The type's check; ES_EINVAL also for a missing type. */
es_status es_substrate_check(const es_substrate *s, es_err *err);
/* The response of a purely elastic substrate: 1 at every ω. */
double _Complex es_substrate_response_elastic(const es_substrate *s, double omega);

/* The calls through the table (inline: no cost over a direct call). */
static inline double es_substrate_origin(const es_substrate *s) { return s->type->origin(s); }
static inline void es_substrate_radial(const es_substrate *s, double r, double *kpar,
                                       double *kperp) {
  s->type->radial(s, r, kpar, kperp);
}
static inline void es_substrate_batch(const es_substrate *s, int nr, const double *r,
                                      double *kpar, double *kperp, int np, const double *x,
                                      const double *y, const double a[2], const double b[2],
                                      double *v) {
  s->type->batch(s, nr, r, kpar, kperp, np, x, y, a, b, v);
}
/* The batch of radial parts alone, and of projections alone. */
static inline void es_substrate_radial_n(const es_substrate *s, int n, const double *r,
                                         double *kpar, double *kperp) {
  s->type->batch(s, n, r, kpar, kperp, 0, NULL, NULL, NULL, NULL, NULL);
}
static inline double es_substrate_radial_slope(const es_substrate *s, double r) {
  return s->type->radial_slope(s, r);
}
static inline void es_substrate_kernel(const es_substrate *s, double x, double y, double K[3]) {
  s->type->kernel(s, x, y, K);
}
static inline double es_substrate_project(const es_substrate *s, double x, double y,
                                          const double a[2], const double b[2]) {
  return s->type->project(s, x, y, a, b);
}
static inline void es_substrate_project_n(const es_substrate *s, int n, const double *x,
                                          const double *y, const double a[2],
                                          const double b[2], double *v) {
  s->type->batch(s, 0, NULL, NULL, NULL, n, x, y, a, b, v);
}
static inline void es_substrate_point(const es_substrate *s, double x, double y, double G[3]) {
  s->type->point(s, x, y, G);
}
static inline void es_substrate_fourier(const es_substrate *s, double q, double *gL,
                                        double *gT) {
  s->type->fourier(s, q, gL, gT);
}
static inline double es_substrate_kernel_dd(const es_substrate *s, double x, double y,
                                            const double a[2], const double b[2]) {
  return s->type->kernel_dd(s, x, y, a, b);
}
static inline double es_substrate_mixed_difference(const es_substrate *s, double dx, double dy,
                                                   const double a[2], double ha,
                                                   const double b[2], double hb) {
  return s->type->mixed_difference(s, dx, dy, a, ha, b, hb);
}
static inline double es_substrate_dipole(const es_substrate *s, double d, double theta1,
                                         double theta2, double L1, double L2) {
  return s->type->dipole(s, d, theta1, theta2, L1, L2);
}
static inline double es_substrate_dipole_error(const es_substrate *s, double d, double theta1,
                                               double theta2, double L0, double L) {
  return s->type->dipole_error(s, d, theta1, theta2, L0, L);
}
static inline int es_substrate_far_power(const es_substrate *s) {
  return s->type->far_power(s);
}
static inline double es_substrate_kernel_error(const es_substrate *s) {
  return s->type->kernel_error(s);
}
static inline es_status es_substrate_reference_cross(const es_substrate *s, double d,
                                                     const double a[2], double ha,
                                                     const double b[2], double hb,
                                                     double *value, double *abserr,
                                                     es_err *err) {
  return s->type->reference_cross(s, d, a, ha, b, hb, value, abserr, err);
}
static inline es_status es_substrate_reference(const es_substrate *s, double x, double y,
                                               double rtol, double K[3], es_err *err) {
  return s->type->reference(s, x, y, rtol, K, err);
}
static inline double _Complex es_substrate_response(const es_substrate *s, double omega) {
  return s->type->response(s, omega);
}

/* ---- built on the table, for every type ---- */

/* K's radial parts at r >= 0 [µm] from the type's Fourier compliances by the
 * Hankel transforms (doc/substrate.md)
 *   Kpar/perp = (1/2π) ∫_0^∞ q e^{-q²σ²/2} [(g_L+g_T)/2 J0(qr) ∓ (g_L-g_T)/2 J2(qr)] dq
 * (GSL QAG up to where the Gaussian is below 1e-20), relative tolerance
 * rtol in [1e-13, 1e-3] of K(0)'s scale; *abserr (may be NULL) the
 * quadrature's error estimate [µm/nN]. Needs q g(q) integrable at 0.
 * ES_EINVAL for bad r or rtol; ES_ENOMEM; ES_EFAIL if QAG fails. */
es_status es_substrate_hankel(const es_substrate *s, double r, double rtol, double *kpar,
                              double *kperp, double *abserr, es_err *err);
/* Radial table for bin/greens: r_k = rmax (k/(n-1))² [µm], k = 0..n-1 (dense
 * near 0); K along and across r̂, the point kernel G at r_k (k >= 1; entry 0
 * is left for the caller: G is singular there) [µm/nN] and, unless quad_rel
 * is NULL, the relative difference of K to the type's reference(rtol) at
 * (r_k, 0) (the costly part). Arrays of n, allocated by the caller.
 * ES_EINVAL if n < 2 or rmax <= 0; errors of the reference are passed on
 * (arrays then partly filled). */
es_status es_substrate_tabulate(const es_substrate *s, int n, double rmax, double rtol,
                                double *r, double *kpar, double *kperp, double *gpar,
                                double *gperp, double *quad_rel, es_err *err);

#endif

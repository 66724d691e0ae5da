/* es_layer_type: the layer as a substrate type (see the header, doc/substrate.md
 * and doc/layer.md §11). Every K value is the table's at E = 1 kPa divided by
 * E; a substrate without a table (its init failed) gives NaN. */
#include "es_layer_type.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "es_greens.h"

/* ---- the registry ------------------------------------------------------------ */

typedef struct entry {
  double h, sigma, nu;
  es_layer_base base;
  es_layer_table *t;
  struct entry *next;
} entry;

static pthread_mutex_t reg_lock = PTHREAD_MUTEX_INITIALIZER;
static entry *reg_head;

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

es_status es_layer_substrate_init(es_substrate *s, double sigma, double nu, double E, double h,
                                  es_layer_base base, double rmax, es_err *err) {
  static const char fn[] = "es_layer_substrate_init";
  if (isinf(h) && h > 0) {
    es_substrate_init(s, &es_greens_halfspace, sigma, nu, E);
    return ES_OK;
  }
  es_substrate_init(s, &es_layer_type, sigma, nu, E);
  s->h = h;
  s->base = (int)base;
  es_layer_medium m = {sigma, nu, E, h, base};
  if (es_layer_check(&m, err) != ES_OK) return es_err_chain(err, fn);
  double range = es_layer_range(&m);
  if (!(rmax >= 0.0) || !(rmax <= range))
    return es_err_set(err, ES_EINVAL, fn,
                      "distance %g um is beyond the range of the layer kernel, %.3g um at "
                      "thickness h = %g um and sigma = %g um",
                      rmax, range, h, sigma);
  m.E = 1.0; /* the table's modulus: K scales as 1/E */
  pthread_mutex_lock(&reg_lock);
  entry *e = reg_head;
  while (e && !(same(e->h, h) && same(e->sigma, sigma) && same(e->nu, nu) && e->base == base))
    e = e->next;
  es_status st = ES_OK;
  if (!e) {
    e = calloc(1, sizeof *e);
    if (!e) st = es_err_set(err, ES_ENOMEM, fn, "out of memory for the layer kernel table");
    if (e) st = es_layer_table_build(&e->t, &m, rmax > 0 ? rmax : sigma, ES_LAYER_TYPE_TOL, err);
    if (st == ES_OK) {
      e->h = h;
      e->sigma = sigma;
      e->nu = nu;
      e->base = base;
      e->next = reg_head;
      reg_head = e;
    } else {
      free(e);
      e = NULL;
    }
  }
  pthread_mutex_unlock(&reg_lock);
  if (st != ES_OK) return es_err_chain(err, fn);
  /* a table found: the panels up to rmax, now (thread-safe) */
  if (es_layer_table_extend(e->t, rmax, err) != ES_OK) return es_err_chain(err, fn);
  s->state = e->t;
  return ES_OK;
}

void es_layer_substrate_release_all(void) {
  pthread_mutex_lock(&reg_lock);
  while (reg_head) {
    entry *e = reg_head;
    reg_head = e->next;
    es_layer_table_free(e->t);
    free(e);
  }
  pthread_mutex_unlock(&reg_lock);
}

es_layer_medium es_layer_substrate_medium(const es_substrate *s) {
  es_layer_medium m = {s->sigma, s->nu, s->E, s->h, (es_layer_base)s->base};
  return m;
}

const es_layer_table *es_layer_substrate_table(const es_substrate *s) {
  return s->type == &es_layer_type ? s->state : NULL;
}

/* ---- the slots ----------------------------------------------------------------- */

static inline const es_layer_table *tab(const es_substrate *s) { return s->state; }

static es_status ly_check(const es_substrate *s, es_err *err) {
  static const char fn[] = "es_layer_type_check";
  es_layer_medium m = es_layer_substrate_medium(s);
  if (es_layer_check(&m, err) != ES_OK) return es_err_chain(err, fn);
  const es_layer_table *t = tab(s);
  if (!t) return es_err_set(err, ES_EINVAL, fn, "the layer has no kernel table (its init failed)");
  const es_layer_medium *tm = es_layer_table_medium(t);
  if (!(same(tm->h, s->h) && same(tm->sigma, s->sigma) && same(tm->nu, s->nu) &&
        (int)tm->base == s->base))
    return es_err_set(err, ES_EINVAL, fn,
                      "the layer's kernel table is for h = %g um, sigma = %g um, nu = %g, not "
                      "for the substrate's h = %g um, sigma = %g um, nu = %g",
                      tm->h, tm->sigma, tm->nu, s->h, s->sigma, s->nu);
  return ES_OK;
}

static double ly_origin(const es_substrate *s) {
  return tab(s) ? es_layer_table_origin(tab(s)) / s->E : NAN;
}

static void ly_radial(const es_substrate *s, double r, double *kpar, double *kperp) {
  if (!tab(s)) {
    *kpar = *kperp = NAN;
    return;
  }
  double a, b;
  es_layer_table_radial(tab(s), r, &a, &b);
  *kpar = a / s->E;
  *kperp = b / s->E;
}

/* dK∥/dr = 2 r dK∥/du (the interpolant's derivative). */
static double ly_radial_slope(const es_substrate *s, double r) {
  if (!tab(s)) return NAN;
  double k[2], d1[2], d2[2];
  es_layer_table_derivs(tab(s), r, k, d1, d2);
  return 2.0 * r * d1[0] / s->E;
}

static void ly_kernel(const es_substrate *s, double x, double y, double K[3]) {
  if (!tab(s)) {
    K[0] = K[1] = K[2] = NAN;
    return;
  }
  es_layer_table_kernel(tab(s), x, y, K);
  for (int i = 0; i < 3; i++) K[i] /= s->E;
}

static double ly_project(const es_substrate *s, double x, double y, const double a[2],
                         const double b[2]) {
  return tab(s) ? es_layer_table_project(tab(s), x, y, a, b) / s->E : NAN;
}

/* The table has no lanes to overlap: the scalar calls in order (bit for bit
 * those of radial and project). */
static void ly_batch(const es_substrate *s, int nr, const double *r, double *kpar, double *kperp,
                     int np, const double *x, const double *y, const double a[2],
                     const double b[2], double *v) {
  for (int i = 0; i < nr; i++) ly_radial(s, r[i], &kpar[i], &kperp[i]);
  for (int i = 0; i < np; i++) v[i] = ly_project(s, x[i], y[i], a, b);
}

/* G = G∥ r̂r̂ + G⊥ (1 - r̂r̂) by the quadrature (es_layer_point_exact, 1e-12 of
 * its scale); NaN at 0 or if the quadrature fails. */
static void ly_point(const es_substrate *s, double x, double y, double G[3]) {
  es_layer_medium m = es_layer_substrate_medium(s);
  double r = hypot(x, y), gp, gq;
  if (!(r > 0) || es_layer_point_exact(&m, r, 1e-12, &gp, &gq, NULL, NULL) != ES_OK) {
    G[0] = G[1] = G[2] = NAN;
    return;
  }
  double cx = x / r, cy = y / r, ani = gp - gq;
  G[0] = gq + ani * cx * cx;
  G[1] = ani * cx * cy;
  G[2] = gq + ani * cy * cy;
}

static void ly_fourier(const es_substrate *s, double q, double *gL, double *gT) {
  es_layer_medium m = es_layer_substrate_medium(s);
  es_layer_fourier(&m, q, gL, gT);
}

/* (a·∇)(b·∇)(a·K·b) from the table's derivatives in u = r²: with
 * a·K·b = K⊥ c + A p q, A = (K∥ - K⊥)/u, p = a·r, q = b·r, c = a·b,
 *   ∂a∂b (K⊥ c) = c (2 c K⊥' + 4 p q K⊥''),
 *   ∂a∂b (A p q) = 4 A'' p² q² + 2 A' (p² + q² + 3 c p q) + A (1 + c²)
 * (' = d/du). For the far field: A is formed by division, so it loses digits
 * as r -> 0 (NaN at 0). */
static double ly_kernel_dd(const es_substrate *s, double x, double y, const double a[2],
                           const double b[2]) {
  if (!tab(s)) return NAN;
  double u = x * x + y * y, k[2], d1[2], d2[2];
  if (!(u > 0)) return NAN;
  es_layer_table_derivs(tab(s), sqrt(u), k, d1, d2);
  double D = k[0] - k[1], D1 = d1[0] - d1[1], D2 = d2[0] - d2[1];
  double A = D / u, A1 = D1 / u - D / (u * u), A2 = D2 / u - 2.0 * D1 / (u * u) + 2.0 * D / (u * u * u);
  double p = a[0] * x + a[1] * y, q = b[0] * x + b[1] * y, c = a[0] * b[0] + a[1] * b[1];
  double dq = c * (2.0 * c * d1[1] + 4.0 * p * q * d2[1]);
  double dA = 4.0 * A2 * p * p * q * q + 2.0 * A1 * (p * p + q * q + 3.0 * c * p * q) + A * (1.0 + c * c);
  return (dq + dA) / s->E;
}

/* The four-term sum of project: the layer has no cancellation-free far
 * path. It needs none: the values carry the table's absolute error
 * (kernel_error), which exceeds the sum's rounding at any d (the
 * interpolant's second derivatives, the other choice, carry that error
 * times ~n⁴/(panel width)², more; doc/substrate.md, "The layer type"). */
static double ly_mixed_difference(const es_substrate *s, double dx, double dy, const double a[2],
                                  double ha, const double b[2], double hb) {
  double sum = 0.0;
  for (int i = -1; i <= 1; i += 2)
    for (int j = -1; j <= 1; j += 2)
      sum += i * j * ly_project(s, dx + i * ha * a[0] + j * hb * b[0],
                                dy + i * ha * a[1] + j * hb * b[1], a, b);
  return sum;
}

/* No power law: a no-slip layer decays like e^{-y0 d/h} beyond d ~ h; a
 * free-slip one tends to a membrane (d⁻², with 1/d⁴ and exponentially small
 * corrections, doc/layer.md §6) that is not written out here. */
static double ly_dipole(const es_substrate *s, double d, double t1, double t2, double L1,
                        double L2) {
  (void)s, (void)d, (void)t1, (void)t2, (void)L1, (void)L2;
  return NAN;
}

static double ly_dipole_error(const es_substrate *s, double d, double t1, double t2, double L0,
                              double L) {
  (void)s, (void)d, (void)t1, (void)t2, (void)L0, (void)L;
  return INFINITY;
}

static int ly_far_power(const es_substrate *s) {
  (void)s;
  return 0;
}

/* Each panel is within tol·|K(0)| of the exact kernel on its check grid
 * (measured at random points below that, doc/layer.md §8); a projection
 * combines K∥ and K⊥: twice that. */
static double ly_kernel_error(const es_substrate *s) {
  const es_layer_table *t = tab(s);
  return t ? 2.0 * es_layer_table_tolerance(t) * es_layer_table_scale(t) / s->E : NAN;
}

static es_status ly_reference(const es_substrate *s, double x, double y, double rtol, double K[3],
                              es_err *err) {
  static const char fn[] = "es_layer_type_reference";
  es_layer_medium m = es_layer_substrate_medium(s);
  if (!isfinite(x) || !isfinite(y))
    return es_err_set(err, ES_EINVAL, fn, "point (%g, %g) um is not finite", x, y);
  double r = hypot(x, y), kp, kq;
  if (es_layer_kernel_exact(&m, r, rtol, &kp, &kq, NULL, err) != ES_OK)
    return es_err_chain(err, fn);
  double ani = r > 0 ? (kp - kq) / (r * r) : 0.0;
  K[0] = kq + ani * x * x;
  K[1] = ani * x * y;
  K[2] = kq + ani * y * y;
  return ES_OK;
}

/* The four terms from es_layer_kernel_exact at 1e-13 of its scale (20
 * times below the table's tolerance; at 1e-14 the rounding of the ~10⁵
 * terms a node needs far out, r ~ 600 σ on a thin free-slip layer, does not
 * let the refinement converge), with its error estimate δ per point:
 * |δ(a·K·b)| <= δ (|a·b| + 2 |(a·r̂)(b·r̂)|). */
static es_status ly_reference_cross(const es_substrate *s, double d, const double a[2], double ha,
                                    const double b[2], double hb, double *value, double *abserr,
                                    es_err *err) {
  static const char fn[] = "es_layer_type_reference_cross";
  es_layer_medium m = es_layer_substrate_medium(s);
  double sum = 0.0, bound = 0.0, mag = 0.0, ab = a[0] * b[0] + a[1] * b[1];
  for (int i = -1; i <= 1; i += 2)
    for (int j = -1; j <= 1; j += 2) {
      double x = -d + i * ha * a[0] - j * hb * b[0], y = i * ha * a[1] - j * hb * b[1];
      double r = hypot(x, y), kp, kq, est;
      if (es_layer_kernel_exact(&m, r, 1e-13, &kp, &kq, &est, err) != ES_OK)
        return es_err_chain(err, fn);
      double ar = r > 0 ? (a[0] * x + a[1] * y) / r : 0.0, br = r > 0 ? (b[0] * x + b[1] * y) / r : 0.0;
      double v = kq * ab + (kp - kq) * ar * br;
      sum += i * j * v;
      mag += fabs(kq * ab) + fabs((kp - kq) * ar * br);
      bound += est * (fabs(ab) + 2.0 * fabs(ar * br));
    }
  *value = sum;
  *abserr = bound + 8.0 * DBL_EPSILON * mag;
  return ES_OK;
}

const es_substrate_type es_layer_type = {
    .name = "layer",
    .check = ly_check,
    .origin = ly_origin,
    .radial = ly_radial,
    .radial_slope = ly_radial_slope,
    .kernel = ly_kernel,
    .project = ly_project,
    .batch = ly_batch,
    .point = ly_point,
    .fourier = ly_fourier,
    .kernel_dd = ly_kernel_dd,
    .mixed_difference = ly_mixed_difference,
    .far_is_sum = 1,
    .dipole = ly_dipole,
    .dipole_error = ly_dipole_error,
    .far_power = ly_far_power,
    .kernel_error = ly_kernel_error,
    .reference = ly_reference,
    .reference_cross = ly_reference_cross,
    .response = es_substrate_response_elastic,
};

/* es_culture: the cells of a dish, their checks, the random culture and the
 * measurements on a run (doc/culture.md). The network is in
 * es_culture_net.c, the direct simulation in es_culture_dns.c. */
#include "es_culture.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_bessel.h>

#include "es_culture_impl.h"

es_status es_culture_cells_alloc(es_culture_cells *c, size_t n, es_err *err) {
  memset(c, 0, sizeof *c);
  double **f[] = {&c->x, &c->y, &c->theta, &c->l, &c->minor, &c->omega, &c->phi0};
  for (size_t k = 0; k < sizeof f / sizeof f[0]; k++) {
    *f[k] = calloc(n ? n : 1, sizeof(double));
    if (!*f[k]) {
      es_culture_cells_free(c);
      return es_err_set(err, ES_ENOMEM, "es_culture_cells_alloc", "out of memory for %zu cells", n);
    }
  }
  for (size_t i = 0; i < n; i++) {
    c->minor[i] = NAN;
    c->omega[i] = 1;
  }
  c->n = n;
  return ES_OK;
}

void es_culture_cells_free(es_culture_cells *c) {
  if (!c) return;
  free(c->x), free(c->y), free(c->theta), free(c->l), free(c->minor), free(c->omega), free(c->phi0);
  memset(c, 0, sizeof *c);
}

/* ---- bins ------------------------------------------------------------------- */
es_status es_culture_bins_make(es_culture_bins *b, const double *x, const double *y, size_t n,
                               double side, es_err *err) {
  memset(b, 0, sizeof *b);
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (size_t i = 0; i < n; i++) {
    x0 = fmin(x0, x[i]), x1 = fmax(x1, x[i]);
    y0 = fmin(y0, y[i]), y1 = fmax(y1, y[i]);
  }
  if (!n) x0 = y0 = x1 = y1 = 0;
  if (!(side > 0)) side = 1;
  /* at most 4n + 64 bins: a finer grid only costs memory */
  while (((x1 - x0) / side + 1) * ((y1 - y0) / side + 1) > 4.0 * n + 64) side *= 1.5;
  b->x0 = x0, b->y0 = y0, b->side = side;
  b->nx = (int)floor((x1 - x0) / side) + 1;
  b->ny = (int)floor((y1 - y0) / side) + 1;
  size_t nb = (size_t)b->nx * b->ny;
  b->start = calloc(nb + 1, sizeof *b->start);
  b->item = malloc((n ? n : 1) * sizeof *b->item);
  size_t *fill = calloc(nb, sizeof *fill);
  if (!b->start || !b->item || !fill) {
    free(fill);
    es_culture_bins_free(b);
    return es_err_set(err, ES_ENOMEM, "es_culture_bins_make", "out of memory for %zu bins", nb);
  }
  for (size_t i = 0; i < n; i++) {
    int bx, by;
    es_culture_bins_locate(b, x[i], y[i], &bx, &by);
    b->start[(size_t)by * b->nx + bx + 1]++;
  }
  for (size_t k = 0; k < nb; k++) b->start[k + 1] += b->start[k];
  for (size_t i = 0; i < n; i++) {
    int bx, by;
    es_culture_bins_locate(b, x[i], y[i], &bx, &by);
    size_t k = (size_t)by * b->nx + bx;
    b->item[b->start[k] + fill[k]++] = i;
  }
  free(fill);
  return ES_OK;
}

void es_culture_bins_free(es_culture_bins *b) {
  if (!b) return;
  free(b->start), free(b->item);
  memset(b, 0, sizeof *b);
}

void es_culture_bins_locate(const es_culture_bins *b, double x, double y, int *bx, int *by) {
  double fx = floor((x - b->x0) / b->side), fy = floor((y - b->y0) / b->side);
  *bx = fx < 0 ? 0 : fx >= b->nx ? b->nx - 1 : (int)fx;
  *by = fy < 0 ? 0 : fy >= b->ny ? b->ny - 1 : (int)fy;
}

/* ---- geometry ----------------------------------------------------------------- */
static double clamp01(double t) { return t < 0 ? 0 : t > 1 ? 1 : t; }

/* Closest points of segments P0 + s u and Q0 + t v, s, t in [0, 1]
 * (Ericson, Real-Time Collision Detection §5.1.9). */
double es_culture_segment_gap(double xa, double ya, double ta, double ha, double xb, double yb,
                              double tb, double hb) {
  double ux = 2 * ha * cos(ta), uy = 2 * ha * sin(ta), vx = 2 * hb * cos(tb), vy = 2 * hb * sin(tb);
  double px = xa - ux / 2, py = ya - uy / 2, qx = xb - vx / 2, qy = yb - vy / 2;
  double rx = px - qx, ry = py - qy;
  double a = ux * ux + uy * uy, e = vx * vx + vy * vy, f = vx * rx + vy * ry;
  double s, t;
  if (a <= 0 && e <= 0) {
    s = t = 0;
  } else if (a <= 0) {
    s = 0, t = clamp01(f / e);
  } else {
    double c = ux * rx + uy * ry;
    if (e <= 0) {
      t = 0, s = clamp01(-c / a);
    } else {
      double bb = ux * vx + uy * vy, den = a * e - bb * bb;
      s = den > 0 ? clamp01((bb * f - c * e) / den) : 0;
      t = (bb * s + f) / e;
      if (t < 0) t = 0, s = clamp01(-c / a);
      else if (t > 1) t = 1, s = clamp01((bb - c) / a);
    }
  }
  double dx = px + s * ux - (qx + t * vx), dy = py + s * uy - (qy + t * vy);
  return sqrt(dx * dx + dy * dy);
}

/* Half the pole separation of a cell of length l at X = 0. */
static double half_span(const es_pair *tmpl, double l) { return tmpl->span * l / 2; }

es_status es_culture_check(const es_culture_cells *c, const es_pair *tmpl, es_culture_defect *kind,
                           size_t *pi, size_t *pj, es_err *err) {
  const char *fn = "es_culture_check";
  *kind = ES_CULTURE_FINE;
  *pi = *pj = 0;
  double hmax = 0;
  for (size_t i = 0; i < c->n; i++) {
    double v[6] = {c->x[i], c->y[i], c->theta[i], c->l[i], c->omega[i], c->phi0[i]};
    for (int k = 0; k < 6; k++)
      if (!isfinite(v[k])) {
        *kind = ES_CULTURE_NOT_FINITE, *pi = i;
        return es_err_set(err, ES_EINVAL, fn, "cell %zu: a value is not a finite number", i);
      }
    if (!(c->l[i] > 0) || !(c->omega[i] > 0)) {
      *kind = ES_CULTURE_BAD_VALUE, *pi = i;
      return es_err_set(err, ES_EINVAL, fn,
                        "cell %zu: length %g um and frequency factor %g must be positive", i,
                        c->l[i], c->omega[i]);
    }
    hmax = fmax(hmax, half_span(tmpl, c->l[i]));
  }
  double gap2 = 2 * tmpl->medium.sigma, reach = 2 * hmax + gap2;
  es_culture_bins b;
  es_status s = es_culture_bins_make(&b, c->x, c->y, c->n, reach, err);
  if (s != ES_OK) return es_err_chain(err, fn);
  int r = (int)ceil(reach / b.side);
  for (size_t i = 0; i < c->n && *kind == ES_CULTURE_FINE; i++) {
    int bx, by;
    es_culture_bins_locate(&b, c->x[i], c->y[i], &bx, &by);
    size_t jbest = SIZE_MAX;
    es_culture_defect kbest = ES_CULTURE_FINE;
    for (int qy = by - r; qy <= by + r; qy++)
      for (int qx = bx - r; qx <= bx + r; qx++) {
        if (qx < 0 || qy < 0 || qx >= b.nx || qy >= b.ny) continue;
        size_t q = (size_t)qy * b.nx + qx;
        for (size_t m = b.start[q]; m < b.start[q + 1]; m++) {
          size_t j = b.item[m];
          if (j <= i || j >= jbest) continue;
          if (c->x[i] == c->x[j] && c->y[i] == c->y[j]) {
            jbest = j, kbest = ES_CULTURE_DUPLICATE;
            continue;
          }
          double gap = es_culture_segment_gap(c->x[i], c->y[i], c->theta[i], half_span(tmpl, c->l[i]),
                                              c->x[j], c->y[j], c->theta[j], half_span(tmpl, c->l[j]));
          if (!(gap > gap2)) jbest = j, kbest = ES_CULTURE_OVERLAP;
        }
      }
    if (kbest != ES_CULTURE_FINE) {
      *kind = kbest, *pi = i, *pj = jbest;
      if (kbest == ES_CULTURE_DUPLICATE)
        es_err_set(err, ES_EINVAL, fn, "cell %zu repeats cell %zu (the same centre)", jbest, i);
      else
        es_err_set(err, ES_EINVAL, fn,
                   "cells overlap: cells %zu and %zu, their pole segments come within 2 sigma = %g um", i,
                   jbest, gap2);
    }
  }
  es_culture_bins_free(&b);
  return *kind == ES_CULTURE_FINE ? ES_OK : ES_EINVAL;
}

/* ---- orientation order ------------------------------------------------------------ */
double es_culture_vonmises_order(double kappa) {
  if (!(kappa > 0)) return 0;
  if (kappa > 500) return 1 - 1 / (2 * kappa) - 1 / (8 * kappa * kappa); /* asymptotic */
  return gsl_sf_bessel_I1_scaled(kappa) / gsl_sf_bessel_I0_scaled(kappa);
}

double es_culture_vonmises_kappa(double S) {
  if (!(S > 0)) return 0;
  if (S >= 1) return INFINITY;
  double lo = 0, hi = 1;
  while (es_culture_vonmises_order(hi) < S) hi *= 2;
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; it++) {
    double mid = 0.5 * (lo + hi);
    if (es_culture_vonmises_order(mid) < S) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

/* Best & Fisher (1979): a von Mises deviate of concentration kappa, mean 0. */
static double vonmises_draw(gsl_rng *r, double kappa) {
  if (!(kappa > 1e-8)) return M_PI * (2 * gsl_rng_uniform(r) - 1);
  if (isinf(kappa)) return 0;
  double tau = 1 + sqrt(1 + 4 * kappa * kappa), rho = (tau - sqrt(2 * tau)) / (2 * kappa);
  double rr = (1 + rho * rho) / (2 * rho);
  for (;;) {
    double u1 = gsl_rng_uniform(r), u2 = gsl_rng_uniform_pos(r), u3 = gsl_rng_uniform(r);
    double z = cos(M_PI * u1), f = (1 + rr * z) / (rr + z), cc = kappa * (rr - f);
    if (cc * (2 - cc) - u2 > 0 || log(cc / u2) + 1 - cc >= 0)
      return (u3 < 0.5 ? -1 : 1) * acos(f > 1 ? 1 : f < -1 ? -1 : f);
  }
}

double es_culture_nematic_order(const es_culture_cells *c) {
  double sc = 0, ss = 0;
  for (size_t i = 0; i < c->n; i++) sc += cos(2 * c->theta[i]), ss += sin(2 * c->theta[i]);
  return c->n ? hypot(sc, ss) / c->n : 0;
}

/* ---- the random culture ---------------------------------------------------------- */
es_status es_culture_generate(const es_culture_generator *g, const es_pair *tmpl,
                              es_culture_cells *c, double *order_realised, es_err *err) {
  const char *fn = "es_culture_generate";
  memset(c, 0, sizeof *c);
  if (g->n < 1 || g->n > 100000000)
    return es_err_set(err, ES_EINVAL, fn, "generate: %zu cells (1 to 1e8)", g->n);
  if (!(g->density > 0) || !isfinite(g->density))
    return es_err_set(err, ES_EINVAL, fn, "density: %g cells/mm^2 must be positive", g->density);
  if (!(g->order >= 0 && g->order <= 1))
    return es_err_set(err, ES_EINVAL, fn, "order: %g is not in [0, 1]", g->order);
  if (!(g->l > 0)) return es_err_set(err, ES_EINVAL, fn, "l: %g um must be positive", g->l);
  double h = half_span(tmpl, g->l), gap2 = 2 * tmpl->medium.sigma, reach = 2 * h + gap2;
  /* the hard core excludes at least the capsule of one cell: area 4h sigma + pi sigma^2
   * (the packing fraction of random sequential placement stays well below 1) */
  double area = 4 * h * tmpl->medium.sigma + M_PI * tmpl->medium.sigma * tmpl->medium.sigma;
  if (g->density * 1e-6 * area > 0.9)
    return es_err_set(err, ES_EINVAL, fn,
                      "density: %g cells/mm^2 leaves less room than a cell's hard core "
                      "(%.0f um^2: length %g um, 2 sigma = %g um)",
                      g->density, area, g->l, gap2);
  double L = 1000 * sqrt((double)g->n / g->density); /* µm */
  es_status s = es_culture_cells_alloc(c, g->n, err);
  if (s != ES_OK) return es_err_chain(err, fn);
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  int nx = (int)fmax(1, floor(L / reach)), nb = nx * nx;
  double side = L / nx;
  long *head = malloc((size_t)nb * sizeof *head), *next = malloc(g->n * sizeof *next);
  if (!r || !head || !next) {
    gsl_rng_free(r), free(head), free(next);
    es_culture_cells_free(c);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for %zu cells", g->n);
  }
  gsl_rng_set(r, g->seed);
  for (int k = 0; k < nb; k++) head[k] = -1;
  double kappa = es_culture_vonmises_kappa(g->order);
  const long max_tries = 20000;
  for (size_t i = 0; i < g->n && s == ES_OK; i++) {
    long tries = 0;
    for (;; tries++) {
      if (tries == max_tries) {
        s = es_err_set(err, ES_EINVAL, fn,
                       "density: %g cells/mm^2 at order %g is beyond random placement with the "
                       "hard core (placed %zu of %zu cells)",
                       g->density, g->order, i, g->n);
        break;
      }
      double x = L * gsl_rng_uniform(r), y = L * gsl_rng_uniform(r);
      double th = 0.5 * vonmises_draw(r, kappa);
      int bx = (int)(x / side), by = (int)(y / side), ok = 1;
      if (bx >= nx) bx = nx - 1;
      if (by >= nx) by = nx - 1;
      for (int qy = by - 1; qy <= by + 1 && ok; qy++)
        for (int qx = bx - 1; qx <= bx + 1 && ok; qx++) {
          if (qx < 0 || qy < 0 || qx >= nx || qy >= nx) continue;
          for (long j = head[qy * nx + qx]; j >= 0 && ok; j = next[j])
            if (!(es_culture_segment_gap(x, y, th, h, c->x[j], c->y[j], c->theta[j], h) > gap2)) ok = 0;
        }
      if (!ok) continue;
      c->x[i] = x, c->y[i] = y, c->theta[i] = th < 0 ? th + M_PI : th, c->l[i] = g->l;
      next[i] = head[by * nx + bx];
      head[by * nx + bx] = (long)i;
      break;
    }
  }
  for (size_t i = 0; i < g->n && s == ES_OK; i++) c->phi0[i] = 2 * M_PI * gsl_rng_uniform(r);
  gsl_rng_free(r), free(head), free(next);
  if (s != ES_OK) {
    es_culture_cells_free(c);
    return s;
  }
  if (order_realised) *order_realised = es_culture_nematic_order(c);
  return ES_OK;
}

/* ---- measurements ------------------------------------------------------------------ */
es_status es_culture_local_order(const es_culture_cells *c, const double *phi, double radius,
                                 double *out, es_err *err) {
  es_culture_bins b;
  es_status s = es_culture_bins_make(&b, c->x, c->y, c->n, radius, err);
  if (s != ES_OK) return es_err_chain(err, "es_culture_local_order");
  int r = (int)ceil(radius / b.side);
  double r2 = radius * radius;
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < c->n; i++) {
    int bx, by;
    es_culture_bins_locate(&b, c->x[i], c->y[i], &bx, &by);
    double sc = 0, ss = 0;
    long cnt = 0;
    for (int qy = by - r; qy <= by + r; qy++)
      for (int qx = bx - r; qx <= bx + r; qx++) {
        if (qx < 0 || qy < 0 || qx >= b.nx || qy >= b.ny) continue;
        size_t q = (size_t)qy * b.nx + qx;
        for (size_t m = b.start[q]; m < b.start[q + 1]; m++) {
          size_t j = b.item[m];
          double dx = c->x[j] - c->x[i], dy = c->y[j] - c->y[i];
          if (dx * dx + dy * dy > r2) continue;
          sc += cos(phi[j]), ss += sin(phi[j]), cnt++;
        }
      }
    out[i] = hypot(sc, ss) / cnt;
  }
  es_culture_bins_free(&b);
  return ES_OK;
}

static size_t uf_find(size_t *p, size_t i) {
  while (p[i] != i) p[i] = p[p[i]], i = p[i];
  return i;
}

es_status es_culture_clusters(const es_culture_cells *c, const double *freq, double radius,
                              double tol, double *labels, size_t *ncl, size_t *largest,
                              es_err *err) {
  const char *fn = "es_culture_clusters";
  es_culture_bins b;
  es_status s = es_culture_bins_make(&b, c->x, c->y, c->n, radius, err);
  if (s != ES_OK) return es_err_chain(err, fn);
  size_t *p = malloc((c->n ? c->n : 1) * sizeof *p), *size = calloc(c->n ? c->n : 1, sizeof *size);
  if (!p || !size) {
    free(p), free(size), es_culture_bins_free(&b);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for %zu cells", c->n);
  }
  for (size_t i = 0; i < c->n; i++) p[i] = i;
  int r = (int)ceil(radius / b.side);
  double r2 = radius * radius;
  for (size_t i = 0; i < c->n; i++) {
    int bx, by;
    es_culture_bins_locate(&b, c->x[i], c->y[i], &bx, &by);
    for (int qy = by - r; qy <= by + r; qy++)
      for (int qx = bx - r; qx <= bx + r; qx++) {
        if (qx < 0 || qy < 0 || qx >= b.nx || qy >= b.ny) continue;
        size_t q = (size_t)qy * b.nx + qx;
        for (size_t m = b.start[q]; m < b.start[q + 1]; m++) {
          size_t j = b.item[m];
          if (j <= i) continue;
          double dx = c->x[j] - c->x[i], dy = c->y[j] - c->y[i];
          if (dx * dx + dy * dy > r2 || !(fabs(freq[i] - freq[j]) < tol)) continue;
          size_t a = uf_find(p, i), bb = uf_find(p, j);
          if (a != bb) p[a > bb ? a : bb] = a < bb ? a : bb; /* the lower root wins */
        }
      }
  }
  /* label = order of the component's lowest cell (its root) */
  size_t n = 0, big = 0;
  for (size_t i = 0; i < c->n; i++) {
    size_t root = uf_find(p, i);
    if (root == i) size[i] = n++; /* reuse size[] as label of a root first */
    labels[i] = (double)size[root];
  }
  memset(size, 0, c->n * sizeof *size);
  for (size_t i = 0; i < c->n; i++) {
    size_t k = (size_t)labels[i];
    if (++size[k] > big) big = size[k];
  }
  *ncl = n, *largest = big;
  free(p), free(size), es_culture_bins_free(&b);
  return ES_OK;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

double es_culture_nearest_median(const es_culture_cells *c) {
  if (c->n < 2) return NAN;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (size_t i = 0; i < c->n; i++)
    x0 = fmin(x0, c->x[i]), x1 = fmax(x1, c->x[i]), y0 = fmin(y0, c->y[i]), y1 = fmax(y1, c->y[i]);
  double side = sqrt(fmax((x1 - x0) * (y1 - y0), 1.0) / c->n) + 1e-9;
  es_culture_bins b;
  double *nn = malloc(c->n * sizeof *nn);
  if (!nn || es_culture_bins_make(&b, c->x, c->y, c->n, side, NULL) != ES_OK) {
    free(nn);
    return NAN;
  }
  for (size_t i = 0; i < c->n; i++) {
    int bx, by;
    es_culture_bins_locate(&b, c->x[i], c->y[i], &bx, &by);
    double best = INFINITY;
    /* rings of bins until the nearest found lies within the searched square */
    for (int r = 1;; r++) {
      for (int qy = by - r; qy <= by + r; qy++)
        for (int qx = bx - r; qx <= bx + r; qx++) {
          if (qx < 0 || qy < 0 || qx >= b.nx || qy >= b.ny) continue;
          if (r > 1 && abs(qx - bx) < r && abs(qy - by) < r) continue;
          size_t q = (size_t)qy * b.nx + qx;
          for (size_t m = b.start[q]; m < b.start[q + 1]; m++) {
            size_t j = b.item[m];
            if (j != i) best = fmin(best, hypot(c->x[j] - c->x[i], c->y[j] - c->y[i]));
          }
        }
      if (best <= r * b.side || (r > b.nx && r > b.ny)) break;
    }
    nn[i] = best;
  }
  qsort(nn, c->n, sizeof *nn, cmp_double);
  double med = c->n % 2 ? nn[c->n / 2] : 0.5 * (nn[c->n / 2 - 1] + nn[c->n / 2]);
  free(nn);
  es_culture_bins_free(&b);
  return med;
}

double es_culture_sync_time(const double *t, const double *R, size_t n, double threshold) {
  if (!n || !(R[n - 1] >= threshold)) return INFINITY;
  size_t k = n;
  while (k > 0 && R[k - 1] >= threshold) k--;
  if (k == 0) return t[0];
  /* R[k-1] < threshold <= R[k] */
  double f = (threshold - R[k - 1]) / (R[k] - R[k - 1]);
  return t[k - 1] + f * (t[k] - t[k - 1]);
}

/* ---- counter-based normal numbers ------------------------------------------------- */
static uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double es_culture_normal(unsigned long seed, size_t cell, long step, int k) {
  uint64_t h = mix64(mix64(mix64((uint64_t)seed) ^ (uint64_t)cell) ^ (uint64_t)step);
  uint64_t a = mix64(h ^ (uint64_t)(2 * k)), b = mix64(h ^ (uint64_t)(2 * k + 1));
  /* 53-bit uniforms in (0, 1] and [0, 1): Box-Muller */
  double u1 = ((a >> 11) + 1) * 0x1.0p-53, u2 = (b >> 11) * 0x1.0p-53;
  return sqrt(-2 * log(u1)) * cos(2 * M_PI * u2);
}

/* ---- defaults of a table ------------------------------------------------------------ */
#include <gsl/gsl_randist.h>

void es_culture_draw_phases(es_culture_cells *c, unsigned long seed) {
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  if (!r) return;
  gsl_rng_set(r, seed ^ 0x5deece66dUL);
  for (size_t i = 0; i < c->n; i++) c->phi0[i] = 2 * M_PI * gsl_rng_uniform(r);
  gsl_rng_free(r);
}

void es_culture_draw_omega(es_culture_cells *c, double spread, unsigned long seed) {
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  if (!r) return;
  gsl_rng_set(r, seed ^ 0x2545f4914f6cdd1dUL);
  for (size_t i = 0; i < c->n; i++) {
    double g;
    do g = gsl_ran_gaussian(r, 1.0);
    while (fabs(g) > 4);
    c->omega[i] = 1 + spread * g;
  }
  gsl_rng_free(r);
}

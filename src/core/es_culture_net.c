/* es_culture_net: the pair network of a dish on tiles, its tiers, and its
 * integration (doc/culture.md §3-§6). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "es_culture.h"
#include "es_culture_impl.h"
#include "es_noise.h"
#include "es_selfcycle.h"
#include "es_series.h"

/* Degree of the Chebyshev expansion of u_i(X) (dynamic geometry, several
 * cell lengths): P + 1 universal components. */
#define U_DEGREE 4
/* Highest harmonic the series keep (the cycle's Γ falls off far sooner). */
#define MAX_HARMONIC 24

typedef struct {
  double lo, hi;
} xrange;

struct es_culture_net {
  es_culture_config cfg;
  const es_culture_cells *cells;
  const es_limitcycle *lc;
  const es_prc *z;
  int cheb;
  size_t n;
  /* tiles and ownership */
  es_culture_bins tiles;
  size_t ntiles;
  int *tile_owner;
  size_t *part_first; /* tiles [part_first[q], part_first[q+1]) belong to part q */
  int rank, size;
  double diameter; /* of the dish [µm] */
  /* local cells: owned (tile order), then halo */
  size_t nown, nlocal;
  size_t *global;
  int32_t *loc_of; /* global -> local, -1 if not local */
  double *w;       /* frequency factors (owned) */
  double *Omega;   /* Ω_i + δΩ_i (owned) */
  double *dOmega;  /* δΩ_i (owned) */
  double *M0;      /* self-compliance at X = 0 (local) */
  double *U;       /* u_i components (local x nb) */
  /* series */
  int nb, na, kmax;
  int harm[MAX_HARMONIC];
  double *C; /* nb*nb functions of 1 + 2 na doubles */
  /* pair lists of the owned cells (CSR), in global index order */
  size_t *wstart, *nstart;
  int32_t *wj, *nj;
  double *ww, *nc; /* weights; near coefficients (1 + 2 na a pair) */
  /* work */
  double *E, *Q;   /* phasors, sources (local) */
  double *amp;     /* Σ_j max|H_ij| (owned) */
  xrange xr;       /* the cycle's range of X */
  double *stage[8];
  double noise_amp;
  int threaded; /* a step is worth waking the threads (2e6 pair terms and more: on a busy machine a wake-up costs a time slice) */
  es_culture_halo halo;
  es_culture_stats stats;
};

static double cpu_seconds(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ---- the serial communication table ---------------------------------------- */
static es_status serial_exchange(void *ctx, const es_culture_halo *h, double *values, int stride,
                                 es_err *err) {
  (void)ctx, (void)h, (void)values, (void)stride, (void)err;
  return ES_OK;
}
static es_status serial_allgatherv(void *ctx, const double *mine, int n, double *all,
                                   const int *counts, const int *displs, es_err *err) {
  (void)ctx, (void)counts, (void)err;
  if (all + displs[0] != mine) memcpy(all + displs[0], mine, (size_t)n * sizeof *all);
  return ES_OK;
}
static double serial_max(void *ctx, double v) { (void)ctx; return v; }
static void serial_sum(void *ctx, double *v, int n) { (void)ctx, (void)v, (void)n; }
const es_culture_comm_type es_culture_comm_serial = {"serial", serial_exchange, serial_allgatherv,
                                                     serial_max, serial_sum};

/* ---- small helpers ------------------------------------------------------------ */
/* The pair (lo, hi) in its canonical frame: lo at the origin, hi on the
 * positive x axis; lengths by the extension shift dl = l_hi - l_lo. */
static void canonical_pair(const es_culture_net *net, size_t lo, size_t hi, es_pair *g, double *dl) {
  const es_culture_cells *c = net->cells;
  double dx = c->x[hi] - c->x[lo], dy = c->y[hi] - c->y[lo];
  double beta = atan2(dy, dx), d = hypot(dx, dy);
  *g = net->cfg.pair;
  g->l = c->l[lo];
  es_compliance_pair_set(g, c->theta[lo] - beta, c->theta[hi] - beta, d);
  *dl = c->l[hi] - c->l[lo];
}

/* The far tier and the tail bound assume the point-dipole d⁻³ law (the
 * substrate's `dipole` entry, through es_compliance_cross_asymptotic): the
 * tier selection asks the substrate type table for its far-field power. A
 * layer on a rigid base has none (it decays exponentially beyond d ~ h):
 * then every pair within the cutoff is near and the tail has no bound. */
static int far_field_is_dipolar(const es_pair *g) {
  return es_substrate_far_power(&g->medium) == 3;
}

/* m(X1, X2) of the pair with cell 2 longer by dl: X2 shifted by dl. */
typedef struct {
  const es_pair *g;
  double dl;
} shifted_ctx;
static es_status shifted_coefficient(void *ctx, double X1, double X2, double *m, es_err *err) {
  const shifted_ctx *s = ctx;
  double M[4], Mi[4];
  es_compliance_matrix(s->g, X1, X2 + s->dl, M);
  es_status st = es_compliance_inverse(M, Mi, err);
  if (st == ES_OK) *m = Mi[1];
  return st;
}

/* s(X): the extension dependence of the far-field M12, M12^asym(X, 0) / M12^asym(0, 0)
 * (from the one formula, at a reference configuration of length l). */
static double far_span_factor(const es_pair *tmpl, double l, double X) {
  es_pair g = *tmpl;
  g.l = l;
  es_compliance_pair_set(&g, 0, 0, 1000 * l);
  return es_compliance_cross_asymptotic(&g, X, 0) / es_compliance_cross_asymptotic(&g, 0, 0);
}
static double u_value(const es_pair *tmpl, double l, double X) {
  es_pair g = *tmpl;
  g.l = l;
  return far_span_factor(tmpl, l, X) / es_compliance_self(&g, X);
}

/* u_i as Chebyshev components on the cycle's range (dynamic, several lengths)
 * or one number (the frozen 1/M11(0), or 1 when all lengths are equal). */
static void u_components(const es_culture_net *net, double l, const xrange *r, double *U,
                         double *tail) {
  const es_pair *t = &net->cfg.pair;
  if (net->cfg.geometry == ES_GEOMETRY_FROZEN) {
    es_pair g = *t;
    g.l = l;
    U[0] = 1 / es_compliance_self(&g, 0);
    *tail = 0;
    return;
  }
  if (net->nb == 1 || !far_field_is_dipolar(t)) { /* (without a far tier u is not used) */
    U[0] = 1;
    *tail = 0;
    return;
  }
  int q = U_DEGREE + 1;
  double c = 0.5 * (r->lo + r->hi), h = 0.5 * (r->hi - r->lo), T[U_DEGREE + 2];
  for (int a = 0; a < q; a++) U[a] = 0;
  for (int k = 0; k < q; k++) {
    double xi = cos(M_PI * (k + 0.5) / q), u = u_value(t, l, c + h * xi);
    es_series_chebyshev(U_DEGREE, xi, T);
    for (int a = 0; a < q; a++) U[a] += (a ? 2.0 : 1.0) / q * u * T[a];
  }
  *tail = fabs(U[U_DEGREE]) / fabs(U[0]);
}

/* The coefficient of a universal component: T_a(ξ1) T_b(ξ2), or u(X1) u(X2). */
typedef struct {
  const es_pair *tmpl;
  double l;
  int a, b;
  xrange r;
  int product; /* 1: u(X1) u(X2) */
  int frozen;  /* 1: the constant 1 */
} comp_ctx;
static es_status comp_coefficient(void *ctx, double X1, double X2, double *m, es_err *err) {
  (void)err;
  const comp_ctx *k = ctx;
  if (k->frozen) {
    *m = 1;
  } else if (k->product) {
    *m = u_value(k->tmpl, k->l, X1) * u_value(k->tmpl, k->l, X2);
  } else {
    double c = 0.5 * (k->r.lo + k->r.hi), h = 0.5 * (k->r.hi - k->r.lo), T1[U_DEGREE + 1],
           T2[U_DEGREE + 1];
    es_series_chebyshev(U_DEGREE, (X1 - c) / h, T1);
    es_series_chebyshev(U_DEGREE, (X2 - c) / h, T2);
    *m = T1[k->a] * T2[k->b];
  }
  return ES_OK;
}

/* Bound of max_x |f| of a series: |c0| + 2 Σ |c_m|. */
static double series_bound(const double *re, const double *im, int nm) {
  double s = fabs(re[0]);
  for (int m = 1; m < nm; m++) s += 2 * hypot(re[m], im[m]);
  return s;
}

/* Ω of one cell of length l: Ω0 of the cycle plus its self-response that
 * the cycle does not hold already, ⟨Zy (-(f_l(X0) - f_c(X0)))⟩ with f_l the
 * cell's (es_selfcycle_force) and f_c the cycle's own force (none for the
 * bare cycle: then this is es_gamma's Ω; for --cycle self, the correction
 * for a length other than the cycle's). */
static double self_frequency(const es_culture_net *net, double l) {
  const es_limitcycle *lc = net->lc;
  es_pair g = net->cfg.pair;
  g.l = l;
  es_selfcycle sc;
  es_selfcycle_init(&sc, &g, net->cfg.k, net->cfg.geometry);
  double sum = 0;
  for (int k = 0; k < lc->n; k++) {
    double x = lc->x[k], fc = lc->force ? lc->force(x, lc->ctx) : 0;
    sum += net->z->Zy[k] * -(es_selfcycle_force(&sc, x, NULL) - fc);
  }
  return 2 * M_PI / lc->T0 + sum / lc->n;
}

/* ---- universal functions, tier distance, harmonics --------------------------- */
typedef struct {
  int nmodes;
  double *re, *im; /* nb*nb functions of nmodes coefficients (all modes) */
} full_series;

static es_status universal_functions(es_culture_net *net, es_gamma_workspace *ws, double lref,
                                     const xrange *r, full_series *out, es_err *err) {
  int nb = net->nb, nm = es_gamma_workspace_result(ws)->nmodes;
  out->nmodes = nm;
  out->re = calloc((size_t)nb * nb * nm, sizeof(double));
  out->im = calloc((size_t)nb * nb * nm, sizeof(double));
  if (!out->re || !out->im)
    return es_err_set(err, ES_ENOMEM, "es_culture_net_build", "out of memory");
  es_pair g = net->cfg.pair;
  g.l = lref;
  es_compliance_pair_set(&g, 0, 0, 1000 * lref);
  for (int a = 0; a < nb; a++)
    for (int b = 0; b < nb; b++) {
      /* (without a far tier the functions serve the frozen near pairs only:
       * m = 1 there, and in the dynamic geometry they are not used) */
      comp_ctx k = {&net->cfg.pair, lref, a, b, *r, nb == 1,
                    net->cfg.geometry == ES_GEOMETRY_FROZEN || !far_field_is_dipolar(&net->cfg.pair)};
      es_status s = es_gamma_compute_custom(ws, &g, comp_coefficient, &k, net->cfg.k,
                                            net->cfg.geometry, net->cfg.scale, err);
      if (s != ES_OK) return s;
      const es_gamma_result *res = es_gamma_workspace_result(ws);
      memcpy(out->re + (size_t)(a * nb + b) * nm, res->g1re, nm * sizeof(double));
      memcpy(out->im + (size_t)(a * nb + b) * nm, res->g1im, nm * sizeof(double));
    }
  return ES_OK;
}

/* The far-tier Γ1 of the pair g (cell lengths lref) from the universal
 * functions: w Σ_ab U_a U_b C_ab, all modes, into re, im. */
static void far_series(const es_culture_net *net, const full_series *F, const es_pair *g,
                       const double *U, double *re, double *im) {
  double w = -es_compliance_cross_asymptotic(g, 0, 0);
  int nb = net->nb, nm = F->nmodes;
  for (int m = 0; m < nm; m++) re[m] = im[m] = 0;
  for (int a = 0; a < nb; a++)
    for (int b = 0; b < nb; b++) {
      double f = w * U[a] * U[b];
      for (int m = 0; m < nm; m++) {
        re[m] += f * F->re[(size_t)(a * nb + b) * nm + m];
        im[m] += f * F->im[(size_t)(a * nb + b) * nm + m];
      }
    }
}

/* The near tier's Γ1 of g (uniform length lref) into the workspace. */
static es_status near_gamma(const es_culture_net *net, es_gamma_workspace *ws, const es_pair *g,
                            double dl, es_err *err) {
  if (dl == 0) return es_gamma_compute(ws, g, net->cfg.k, net->cfg.geometry, net->cfg.scale, err);
  shifted_ctx sc = {g, dl};
  return es_gamma_compute_custom(ws, g, shifted_coefficient, &sc, net->cfg.k, net->cfg.geometry,
                                 net->cfg.scale, err);
}

/* Probes: the near tier against the far one at distances d_k = d0 2^{k/4}
 * and orientations on a 6 x 6 grid; error(d) = max |Γ1_near - Γ1_far| over
 * max |Γ1_near| (bounds from the coefficients). d_far: the first probe
 * distance from which every error is <= tolerance. Also the harmonics the
 * series need, from the universal functions and the nearest probes. */
static es_status choose_tiers(es_culture_net *net, es_gamma_workspace *ws, const full_series *F,
                              double lref, double d0, double dmax, const double *Uref,
                              double *d_far, double *far_err, double *d_cut, es_err *err) {
  int nm = F->nmodes;
  double *fre = malloc(2 * nm * sizeof(double)), *fim = fre + nm;
  if (!fre) return es_err_set(err, ES_ENOMEM, "es_culture_net_build", "out of memory");
  /* the harmonic tail: smallest K with Σ_{m>K} 2|c_m| <= tol/4 of the bound, for
   * every universal function and every probe pair at the shortest distance */
  int K = 1;
  double tol = net->cfg.tolerance;
  int nzero[MAX_HARMONIC + 1] = {0}; /* harmonics that are zero in every function */
  for (int m = 1; m <= MAX_HARMONIC; m++) nzero[m] = 1;
#define ES_CULTURE_TAIL(re, im)                                                     \
  do {                                                                              \
    double bnd = series_bound(re, im, nm), tail = 0;                                \
    int kk = nm - 1;                                                                \
    while (kk > 1 && tail + 2 * hypot((re)[kk], (im)[kk]) <= tol / 4 * bnd)         \
      tail += 2 * hypot((re)[kk], (im)[kk]), kk--;                                  \
    if (kk > K) K = kk;                                                             \
    for (int m = 1; m <= MAX_HARMONIC && m < nm; m++)                               \
      if (hypot((re)[m], (im)[m]) > 1e-15 * bnd) nzero[m] = 0;                      \
  } while (0)
  for (int f = 0; f < net->nb * net->nb; f++) ES_CULTURE_TAIL(F->re + (size_t)f * nm, F->im + (size_t)f * nm);
  double dfar = INFINITY, ferr = 0;
  int ok_from = -1, dip = far_field_is_dipolar(&net->cfg.pair);
  double errs[64], ds[64];
  int nd = 0;
  es_status s = ES_OK;
  double b0 = 0; /* without a far tier: the coupling scale at d0, for the cutoff */
  *d_cut = NAN;
  for (double d = d0; nd < 64 && (nd == 0 || d <= dmax * 1.0001); d *= pow(2, 0.25), nd++) {
    double emax = 0, bmax = 0;
    for (int a = 0; a < 6 && s == ES_OK; a++)
      for (int b = 0; b < 6 && s == ES_OK; b++) {
        es_pair g = net->cfg.pair;
        g.l = lref;
        double t1 = a * M_PI / 6, t2 = b * M_PI / 6;
        if (es_compliance_check_separation(&g, t1, t2, d, NULL) != ES_OK) continue;
        es_compliance_pair_set(&g, t1, t2, d);
        if ((s = near_gamma(net, ws, &g, 0, err)) != ES_OK) break;
        const es_gamma_result *res = es_gamma_workspace_result(ws);
        if (nd == 0) ES_CULTURE_TAIL(res->g1re, res->g1im);
        bmax = fmax(bmax, series_bound(res->g1re, res->g1im, nm));
        if (!dip) continue; /* no far tier to probe: the scale only */
        far_series(net, F, &g, Uref, fre, fim);
        double e = fabs(res->g1re[0] - fre[0]);
        for (int m = 1; m < nm; m++) e += 2 * hypot(res->g1re[m] - fre[m], res->g1im[m] - fim[m]);
        emax = fmax(emax, e);
      }
    if (s != ES_OK) break;
    ds[nd] = d;
    if (!dip) {
      /* a substrate without a power law (a layer on a rigid base decays
       * exponentially): the cutoff where the largest pair coupling has fallen
       * below tol of the closest pair's, three probe distances in a row */
      if (nd == 0) b0 = bmax;
      errs[nd] = b0 > 0 ? bmax / b0 : INFINITY;
      if (nd >= 2 && errs[nd] <= tol && errs[nd - 1] <= tol && errs[nd - 2] <= tol) {
        *d_cut = ds[nd - 2];
        nd++;
        break;
      }
      continue;
    }
    errs[nd] = bmax > 0 ? emax / bmax : INFINITY;
    /* the error falls like d⁻² beyond: three passing distances in a row
     * (a factor 1.7 in d) end the probes */
    if (nd >= 2 && errs[nd] <= tol && errs[nd - 1] <= tol && errs[nd - 2] <= tol) {
      nd++;
      break;
    }
  }
#undef ES_CULTURE_TAIL
  free(fre);
  if (s != ES_OK) return s;
  for (int k = nd - 1; dip && k >= 0 && errs[k] <= tol; k--) ok_from = k;
  if (ok_from >= 0) {
    dfar = ds[ok_from];
    ferr = errs[ok_from];
  }
  *d_far = dfar;
  *far_err = ferr;
  if (K > MAX_HARMONIC) K = MAX_HARMONIC;
  net->kmax = K;
  net->na = 0;
  for (int m = 1; m <= K; m++)
    if (!nzero[m]) net->harm[net->na++] = m;
  return ES_OK;
}

/* ---- decomposition ----------------------------------------------------------------- */
static es_status decompose(es_culture_net *net, es_err *err) {
  const char *fn = "es_culture_net_build";
  const es_culture_cells *c = net->cells;
  es_status s = es_culture_bins_make(&net->tiles, c->x, c->y, c->n, net->stats.cutoff, err);
  if (s != ES_OK) return s;
  es_culture_bins *t = &net->tiles;
  net->ntiles = (size_t)t->nx * t->ny;
  net->tile_owner = malloc(net->ntiles * sizeof(int));
  net->part_first = malloc((net->size + 1) * sizeof(size_t));
  net->loc_of = malloc(c->n * sizeof(int32_t));
  if (!net->tile_owner || !net->part_first || !net->loc_of)
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for %zu tiles", net->ntiles);
  /* contiguous tile ranges with about n/size cells each */
  size_t tile = 0;
  for (int q = 0; q <= net->size; q++) {
    size_t want = (size_t)((double)c->n * q / net->size + 0.5);
    while (tile < net->ntiles && t->start[tile] < want) tile++;
    net->part_first[q] = q == net->size ? net->ntiles : tile;
  }
  for (int q = 0; q < net->size; q++)
    for (size_t k = net->part_first[q]; k < net->part_first[q + 1]; k++) net->tile_owner[k] = q;
  double dens = 0, area = t->side * t->side * 1e-6;
  for (size_t k = 0; k < net->ntiles; k++) dens = fmax(dens, (t->start[k + 1] - t->start[k]) / area);
  net->stats.density_max = dens;
  /* owned cells, then the halo tiles' cells in tile order */
  int me = net->rank;
  size_t f0 = net->part_first[me], f1 = net->part_first[me + 1];
  char *halo = calloc(net->ntiles, 1);
  if (!halo) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  for (size_t k = f0; k < f1; k++) {
    int tx = (int)(k % t->nx), ty = (int)(k / t->nx);
    for (int qy = ty - 1; qy <= ty + 1; qy++)
      for (int qx = tx - 1; qx <= tx + 1; qx++) {
        if (qx < 0 || qy < 0 || qx >= t->nx || qy >= t->ny) continue;
        size_t u = (size_t)qy * t->nx + qx;
        if (net->tile_owner[u] != me) halo[u] = 1;
      }
  }
  size_t nown = t->start[f1] - t->start[f0], nloc = nown;
  for (size_t u = 0; u < net->ntiles; u++)
    if (halo[u]) nloc += t->start[u + 1] - t->start[u];
  net->nown = nown, net->nlocal = nloc;
  net->global = malloc((nloc ? nloc : 1) * sizeof(size_t));
  if (!net->global) {
    free(halo);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  for (size_t i = 0; i < c->n; i++) net->loc_of[i] = -1;
  size_t li = 0;
  for (size_t m = t->start[f0]; m < t->start[f1]; m++) net->global[li++] = t->item[m];
  for (size_t u = 0; u < net->ntiles; u++)
    if (halo[u])
      for (size_t m = t->start[u]; m < t->start[u + 1]; m++) net->global[li++] = t->item[m];
  for (size_t k = 0; k < nloc; k++) net->loc_of[net->global[k]] = (int32_t)k;
  /* the exchange pattern: from peer q the halo cells it owns; to peer q my
   * cells in tiles adjacent to q's (both in tile order) */
  es_culture_halo *h = &net->halo;
  int *sc = calloc(net->size, sizeof(int)), *rc = calloc(net->size, sizeof(int));
  char *to = calloc(net->size, 1);
  if (!sc || !rc || !to) {
    free(halo), free(sc), free(rc), free(to);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  for (size_t u = 0; u < net->ntiles; u++)
    if (halo[u]) rc[net->tile_owner[u]] += (int)(t->start[u + 1] - t->start[u]);
  for (int pass = 0; pass < 2; pass++) {
    for (size_t k = f0; k < f1; k++) {
      memset(to, 0, net->size);
      int tx = (int)(k % t->nx), ty = (int)(k / t->nx);
      for (int qy = ty - 1; qy <= ty + 1; qy++)
        for (int qx = tx - 1; qx <= tx + 1; qx++) {
          if (qx < 0 || qy < 0 || qx >= t->nx || qy >= t->ny) continue;
          int q = net->tile_owner[(size_t)qy * t->nx + qx];
          if (q != me) to[q] = 1;
        }
      for (int q = 0; q < net->size; q++)
        if (to[q]) {
          for (size_t m = t->start[k]; m < t->start[k + 1]; m++) {
            if (pass == 1) {
              int slot = -1;
              for (int p = 0; p < h->npeers; p++)
                if (h->peer[p] == q) slot = p;
              h->send_local[slot][sc[q]] = net->loc_of[t->item[m]];
            }
            sc[q]++;
          }
        }
    }
    if (pass == 0) {
      int np = 0;
      for (int q = 0; q < net->size; q++) np += sc[q] || rc[q];
      h->npeers = np;
      h->peer = calloc(np ? np : 1, sizeof(int));
      h->send_count = calloc(np ? np : 1, sizeof(int));
      h->recv_count = calloc(np ? np : 1, sizeof(int));
      h->send_local = calloc(np ? np : 1, sizeof(int *));
      h->recv_local = calloc(np ? np : 1, sizeof(int *));
      if (!h->peer || !h->send_count || !h->recv_count || !h->send_local || !h->recv_local) {
        s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
        break;
      }
      np = 0;
      for (int q = 0; q < net->size; q++)
        if (sc[q] || rc[q]) {
          h->peer[np] = q, h->send_count[np] = sc[q], h->recv_count[np] = rc[q];
          h->send_local[np] = malloc((sc[q] ? sc[q] : 1) * sizeof(int));
          h->recv_local[np] = malloc((rc[q] ? rc[q] : 1) * sizeof(int));
          if (!h->send_local[np] || !h->recv_local[np]) s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
          np++;
        }
      if (s != ES_OK) break;
      memset(sc, 0, net->size * sizeof(int));
    }
  }
  if (s == ES_OK) {
    memset(rc, 0, net->size * sizeof(int));
    for (size_t u = 0; u < net->ntiles; u++)
      if (halo[u]) {
        int q = net->tile_owner[u], slot = -1;
        for (int p = 0; p < h->npeers; p++)
          if (h->peer[p] == q) slot = p;
        for (size_t m = t->start[u]; m < t->start[u + 1]; m++)
          h->recv_local[slot][rc[q]++] = net->loc_of[t->item[m]];
      }
  }
  free(halo), free(sc), free(rc), free(to);
  return s;
}

/* The neighbours of owned cell li within the cutoff, in global order:
 * their local indices into nb (capacity cap), returns the count. */
typedef struct {
  size_t g;
  int32_t l;
  double d;
} nbr;
static int cmp_nbr(const void *a, const void *b) {
  size_t x = ((const nbr *)a)->g, y = ((const nbr *)b)->g;
  return (x > y) - (x < y);
}
static size_t neighbours(const es_culture_net *net, size_t li, nbr **buf, size_t *cap) {
  const es_culture_cells *c = net->cells;
  const es_culture_bins *t = &net->tiles;
  size_t gi = net->global[li], cnt = 0;
  double R = net->stats.cutoff, R2 = R * R;
  int bx, by;
  es_culture_bins_locate(t, c->x[gi], c->y[gi], &bx, &by);
  for (int qy = by - 1; qy <= by + 1; qy++)
    for (int qx = bx - 1; qx <= bx + 1; qx++) {
      if (qx < 0 || qy < 0 || qx >= t->nx || qy >= t->ny) continue;
      size_t u = (size_t)qy * t->nx + qx;
      for (size_t m = t->start[u]; m < t->start[u + 1]; m++) {
        size_t gj = t->item[m];
        if (gj == gi) continue;
        double dx = c->x[gj] - c->x[gi], dy = c->y[gj] - c->y[gi], d2 = dx * dx + dy * dy;
        if (d2 >= R2) continue;
        if (cnt == *cap) {
          size_t nc = *cap ? 2 * *cap : 256;
          nbr *nb = realloc(*buf, nc * sizeof *nb);
          if (!nb) return SIZE_MAX;
          *buf = nb, *cap = nc;
        }
        (*buf)[cnt++] = (nbr){gj, net->loc_of[gj], sqrt(d2)};
      }
    }
  qsort(*buf, cnt, sizeof **buf, cmp_nbr);
  return cnt;
}

/* The lists of the owned cells: counts, then the local indices in global
 * order (near entries: dynamic geometry and d < dfar). */
static es_status fill_lists(es_culture_net *net, double dfar, int dyn, es_err *err) {
  size_t nown = net->nown;
  int fail = 0;
  for (int pass = 0; pass < 2 && !fail; pass++) {
    if (pass == 1) {
      for (size_t li = 0; li < nown; li++)
        net->nstart[li + 1] += net->nstart[li], net->wstart[li + 1] += net->wstart[li];
      size_t nw = net->wstart[nown], nn = net->nstart[nown];
      net->wj = malloc((nw ? nw : 1) * sizeof(int32_t));
      net->ww = malloc((nw ? nw : 1) * sizeof(double));
      net->nj = malloc((nn ? nn : 1) * sizeof(int32_t));
      net->nc = malloc((nn ? nn : 1) * (1 + 2 * net->na) * sizeof(double));
      if (!net->wj || !net->ww || !net->nj || !net->nc) break;
      net->stats.near_pairs = (long)nn, net->stats.far_pairs = (long)nw;
    }
#pragma omp parallel
    {
      nbr *buf = NULL;
      size_t cap = 0;
#pragma omp for schedule(dynamic, 64)
      for (size_t li = 0; li < nown; li++) {
        size_t cnt = neighbours(net, li, &buf, &cap), kn = net->nstart[li], kw = net->wstart[li];
        if (cnt == SIZE_MAX) {
#pragma omp atomic write
          fail = 1;
          continue;
        }
        size_t near = 0;
        for (size_t k = 0; k < cnt; k++) {
          int isnear = dyn && buf[k].d < dfar;
          if (pass == 0) near += isnear;
          else if (isnear) net->nj[kn++] = buf[k].l;
          else net->wj[kw++] = buf[k].l;
        }
        if (pass == 0) net->nstart[li + 1] = near, net->wstart[li + 1] = cnt - near;
      }
      free(buf);
    }
  }
  if (fail || !net->wj || !net->ww || !net->nj || !net->nc)
    return es_err_set(err, ES_ENOMEM, "es_culture_net_build", "out of memory for the pair lists");
  return ES_OK;
}

/* The weights of the far entries (w = -M12^asym(0, 0)) and of the frozen
 * near ones (the exact m over u_i u_j); M12 at X = 0 into M12[]. */
static es_status weighted_entries(es_culture_net *net, double dfar, double *M12out, es_err *err) {
  es_status shared = ES_OK;
  es_err first = {0};
  long built = 0;
  double cpu0 = cpu_seconds();
  int nb = net->nb;
#pragma omp parallel reduction(+ : built)
  {
    es_err e = {0};
    es_status st = ES_OK;
#pragma omp for schedule(dynamic, 64)
    for (size_t li = 0; li < net->nown; li++) {
      if (st != ES_OK) continue;
      size_t gi = net->global[li];
      for (size_t k = net->wstart[li]; k < net->wstart[li + 1] && st == ES_OK; k++) {
        int32_t lj = net->wj[k];
        size_t gj = net->global[lj], lo = gi < gj ? gi : gj, hi = gi < gj ? gj : gi;
        es_pair g;
        double dl;
        canonical_pair(net, lo, hi, &g, &dl);
        if (g.d < dfar) {
          double M[4], Mi[4];
          es_compliance_matrix(&g, 0, dl, M);
          st = es_compliance_inverse(M, Mi, &e);
          if (st != ES_OK) break;
          net->ww[k] = Mi[1] / (net->U[li * nb] * net->U[(size_t)lj * nb]);
          M12out[k] = M[1];
        } else {
          double M12 = es_compliance_cross_asymptotic(&g, 0, dl);
          net->ww[k] = -M12;
          M12out[k] = M12;
        }
        built++;
      }
    }
    es_err_keep_first(st, &e, &shared, &first);
  }
  net->stats.pairs_built_far = built;
  net->stats.seconds_far = cpu_seconds() - cpu0;
  if (shared != ES_OK) *err = first;
  return shared;
}

/* Position of the entry of global cell g in the near list of owned cell lj. */
static size_t near_slot(const es_culture_net *net, size_t lj, size_t g) {
  size_t a = net->nstart[lj], b = net->nstart[lj + 1];
  while (a < b) {
    size_t mid = a + (b - a) / 2;
    if (net->global[net->nj[mid]] < g) a = mid + 1;
    else b = mid;
  }
  return a;
}

/* The near entries of the dynamic geometry: each pair computed once a part
 * in its canonical frame (where the lower cell is owned, by its cell;
 * otherwise by the higher one), its Γ1 into the lower cell's list and Γ2,
 * as a function of φ_lo - φ_hi (the conjugate coefficients), into the
 * higher cell's; M12 and m at X = 0 beside. */
static es_status near_entries(es_culture_net *net, double *M12out, double *mout, es_err *err) {
  es_status shared = ES_OK;
  es_err first = {0};
  long built = 0;
  double cpu0 = cpu_seconds(), herr = 0;
  int na = net->na, nc1 = 1 + 2 * na;
  size_t nown = net->nown;
#pragma omp parallel reduction(+ : built) reduction(max : herr)
  {
    es_err e = {0};
    es_gamma_workspace *ws = NULL;
    es_status st = es_gamma_workspace_alloc(&ws, net->lc, net->z, net->cheb, &e);
#pragma omp for schedule(dynamic, 16)
    for (size_t li = 0; li < nown; li++) {
      if (st != ES_OK) continue;
      size_t gi = net->global[li];
      for (size_t k = net->nstart[li]; k < net->nstart[li + 1] && st == ES_OK; k++) {
        size_t lj = (size_t)net->nj[k], gj = net->global[lj];
        int j_owned = lj < nown;
        if (gi > gj && j_owned) continue; /* the lower cell's thread writes it */
        size_t lo = gi < gj ? gi : gj, hi = gi < gj ? gj : gi;
        es_pair g;
        double dl, M[4], Mi[4];
        canonical_pair(net, lo, hi, &g, &dl);
        st = near_gamma(net, ws, &g, dl, &e);
        if (st == ES_OK) {
          es_compliance_matrix(&g, 0, dl, M);
          st = es_compliance_inverse(M, Mi, &e);
        }
        if (st != ES_OK) {
          es_err_context(&e, "a near pair");
          break;
        }
        built++;
        const es_gamma_result *r = es_gamma_workspace_result(ws);
        for (int side = 0; side < 2; side++) {
          size_t owner, slot;
          if (side == 0) owner = li, slot = k;
          else if (gi < gj && j_owned) owner = lj, slot = near_slot(net, lj, gi);
          else break;
          int is_lo = net->global[owner] == lo;
          const double *re = is_lo ? r->g1re : r->g2re, *im = is_lo ? r->g1im : r->g2im;
          double sg = is_lo ? 1 : -1, *h = net->nc + slot * nc1, kept = fabs(re[0]);
          h[0] = re[0];
          for (int a = 0; a < na; a++) {
            int m = net->harm[a];
            h[1 + 2 * a] = re[m], h[2 + 2 * a] = sg * im[m];
            kept += 2 * hypot(re[m], im[m]);
          }
          double bnd = series_bound(re, im, r->nmodes);
          if (bnd > 0) herr = fmax(herr, (bnd - kept) / bnd);
          M12out[slot] = M[1];
          mout[slot] = Mi[1];
        }
      }
    }
    es_gamma_workspace_free(ws);
    es_err_keep_first(st, &e, &shared, &first);
  }
  net->stats.pairs_built_near = built;
  net->stats.seconds_near = cpu_seconds() - cpu0;
  net->stats.harmonic_error = fmax(net->stats.harmonic_error, herr);
  if (shared != ES_OK) *err = first;
  return shared;
}

/* Per owned cell: the second-order self shift δΩ_i = -(⟨Zy X0⟩/k) Σ_j M_ij²/(M_ii² M_jj)
 * (frozen values), the collective coupling s Σ_j |m_ij| / k and the coupling
 * sum Σ_j max|H_ij|; the tail bound of the cutoff. */
static int cell_sums(es_culture_net *net, const double *wM12, const double *nM12, const double *nm) {
  const es_limitcycle *lc = net->lc;
  double zyx = 0;
  for (int k = 0; k < lc->n; k++) zyx += net->z->Zy[k] * lc->x[k];
  zyx /= lc->n * net->cfg.k;
  int nb = net->nb, na = net->na, nc1 = 1 + 2 * na;
  /* bound(C_ab) */
  double Cb[(U_DEGREE + 1) * (U_DEGREE + 1)];
  for (int f = 0; f < nb * nb; f++) {
    const double *C = net->C + (size_t)f * nc1;
    double s = fabs(C[0]);
    for (int a = 0; a < na; a++) s += 2 * hypot(C[1 + 2 * a], C[2 + 2 * a]);
    Cb[f] = s;
  }
  double kapmax = 0, ampmax = 0, shmax = 0;
  net->amp = malloc((net->nown ? net->nown : 1) * sizeof(double));
  if (!net->amp) return -1;
#pragma omp parallel for schedule(static) reduction(max : kapmax, ampmax, shmax)
  for (size_t li = 0; li < net->nown; li++) {
    double dinv = 0, kap = 0, amp = 0, Mi = net->M0[li];
    const double *Ui = net->U + li * nb;
    for (size_t k = net->wstart[li]; k < net->wstart[li + 1]; k++) {
      size_t lj = (size_t)net->wj[k];
      const double *Uj = net->U + lj * nb;
      dinv += wM12[k] * wM12[k] / (Mi * Mi * net->M0[lj]);
      double uu = 0;
      for (int a = 0; a < nb; a++)
        for (int b = 0; b < nb; b++) uu += fabs(Ui[a] * Uj[b]) * Cb[a * nb + b];
      amp += fabs(net->ww[k]) * uu;
      kap += fabs(net->ww[k] * Ui[0] * Uj[0]); /* m = w u_i(0) u_j(0) (frozen: exact) */
    }
    for (size_t k = net->nstart[li]; k < net->nstart[li + 1]; k++) {
      size_t lj = (size_t)net->nj[k];
      dinv += nM12[k] * nM12[k] / (Mi * Mi * net->M0[lj]);
      kap += fabs(nm[k]);
      const double *h = net->nc + k * nc1;
      double s = fabs(h[0]);
      for (int a = 0; a < na; a++) s += 2 * hypot(h[1 + 2 * a], h[2 + 2 * a]);
      amp += s;
    }
    net->dOmega[li] = -zyx * dinv;
    if (net->cfg.self_shift) net->Omega[li] += net->dOmega[li];
    kap *= net->cfg.scale / net->cfg.k;
    kapmax = fmax(kapmax, kap), ampmax = fmax(ampmax, amp);
    net->amp[li] = amp;
    shmax = fmax(shmax, fabs(net->dOmega[li]));
  }
  net->stats.kappa_collective = kapmax;
  net->stats.coupling_max = ampmax;
  net->stats.self_shift_max = shmax;
  /* tail: |Σ_{d > R} H_ij| <= W Σ_{d > R} d⁻³ <= W 2π ρ̂ / R, W the largest
   * |M12^asym| d³ over orientations times the largest u-weighted bound of the
   * universal functions, ρ̂ the largest tile density */
  /* (over all cells, not the part's: the same number at any decomposition) */
  const es_culture_cells *c = net->cells;
  double lmax = 0, Ubar[U_DEGREE + 1] = {0}, Ut[U_DEGREE + 1], lprev = NAN, tl;
  for (size_t i = 0; i < c->n; i++) {
    lmax = fmax(lmax, c->l[i]);
    if (c->l[i] != lprev) u_components(net, c->l[i], &net->xr, Ut, &tl);
    lprev = c->l[i];
    for (int a = 0; a < nb; a++) Ubar[a] = fmax(Ubar[a], fabs(Ut[a]));
  }
  es_pair g = net->cfg.pair;
  g.l = lmax;
  double fmx = 0;
  for (int a = 0; a < 36 && far_field_is_dipolar(&g); a++)
    for (int b = 0; b < 36; b++) {
      es_compliance_pair_set(&g, a * M_PI / 36, b * M_PI / 36, 1.0);
      fmx = fmax(fmx, fabs(es_compliance_cross_asymptotic(&g, 0, 0)));
    }
  double uu = 0;
  for (int a = 0; a < nb; a++)
    for (int b = 0; b < nb; b++) uu += Ubar[a] * Ubar[b] * Cb[a * nb + b];
  net->stats.tail_bound = fmx * uu * 2 * M_PI * net->stats.density_max * 1e-6 / net->stats.cutoff;
  if (net->stats.cutoff >= net->diameter) net->stats.tail_bound = 0; /* no pair is cut */
  else if (!far_field_is_dipolar(&net->cfg.pair)) net->stats.tail_bound = NAN; /* no d⁻³ law */
  size_t bytes = sizeof *net + net->ntiles * (sizeof(int) + 2 * sizeof(size_t)) +
                 net->n * (sizeof(int32_t) + sizeof(size_t)) +
                 net->nlocal * (sizeof(size_t) + (2 + nb + 2 * na + 1 + nb * nc1 + 8) * sizeof(double)) +
                 net->nown * (3 * sizeof(double) + 2 * sizeof(size_t)) +
                 net->wstart[net->nown] * (sizeof(int32_t) + sizeof(double)) +
                 net->nstart[net->nown] * (sizeof(int32_t) + nc1 * sizeof(double));
  net->stats.bytes = bytes;
  return 0;
}

/* ---- the build ------------------------------------------------------------------------ */
es_status es_culture_net_build(es_culture_net **out, const es_culture_cells *c,
                               const es_culture_config *cfg, const es_limitcycle *lc,
                               const es_prc *z, int cheb, const es_culture_comm *comm,
                               es_err *err) {
  const char *fn = "es_culture_net_build";
  *out = NULL;
  es_culture_defect kind;
  size_t bi, bj;
  es_status s = es_culture_check(c, &cfg->pair, &kind, &bi, &bj, err);
  if (s != ES_OK) return es_err_chain(err, fn);
  if (c->n < 1) return es_err_set(err, ES_EINVAL, fn, "the culture has no cells");
  if (c->n > INT32_MAX) return es_err_set(err, ES_EINVAL, fn, "%zu cells: at most 2^31 - 1", c->n);
  if (!(cfg->tolerance > 0 && cfg->tolerance < 1))
    return es_err_set(err, ES_EINVAL, fn, "tolerance: %g is not in (0, 1)", cfg->tolerance);
  if (!(cfg->D >= 0)) return es_err_set(err, ES_EINVAL, fn, "D: %g must not be negative", cfg->D);
  es_culture_net *net = calloc(1, sizeof *net);
  if (!net) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  net->cfg = *cfg, net->cells = c, net->lc = lc, net->z = z, net->cheb = cheb, net->n = c->n;
  net->rank = comm->rank, net->size = comm->size;
  double lmin = INFINITY, lmax = 0;
  for (size_t i = 0; i < c->n; i++) lmin = fmin(lmin, c->l[i]), lmax = fmax(lmax, c->l[i]);
  net->nb = (cfg->geometry == ES_GEOMETRY_DYNAMIC && lmin != lmax) ? U_DEGREE + 1 : 1;
  xrange xr = {INFINITY, -INFINITY};
  for (int k = 0; k < lc->n; k++) xr.lo = fmin(xr.lo, lc->x[k]), xr.hi = fmax(xr.hi, lc->x[k]);
  double pad = 1e-9 * (xr.hi - xr.lo);
  xr.lo -= pad, xr.hi += pad;
  es_gamma_workspace *ws = NULL;
  full_series F = {0};
  s = es_gamma_workspace_alloc(&ws, lc, z, cheb, err);
  /* the universal functions and the tiers, at the longest cell of the dish
   * (the far field's error grows with l) */
  double Uref[U_DEGREE + 1], tail;
  if (s == ES_OK) s = universal_functions(net, ws, lmax, &xr, &F, err);
  u_components(net, lmax, &xr, Uref, &tail);
  /* the dish's extent and density */
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (size_t i = 0; i < c->n; i++)
    x0 = fmin(x0, c->x[i]), x1 = fmax(x1, c->x[i]), y0 = fmin(y0, c->y[i]), y1 = fmax(y1, c->y[i]);
  double diam = hypot(x1 - x0, y1 - y0), area = fmax((x1 - x0) * (y1 - y0), 1.0);
  /* the mean spacing: of the box, or the median nearest-neighbour distance for
   * a dish whose box is degenerate (cells along a line) */
  double a_nn = c->n > 1 ? es_culture_nearest_median(c) : 0;
  double spacing = fmax(sqrt(area / c->n), isfinite(a_nn) ? a_nn : 0);
  double rho = 1 / (spacing * spacing); /* per µm² */
  double d0 = cfg->pair.span * lmax + 2 * cfg->pair.medium.sigma; /* no closer at any angle */
  double dmax = cfg->cutoff > 0 ? cfg->cutoff : fmax(64 * lmax, 8 / sqrt(rho));
  double dfar = INFINITY, ferr = 0, dcut = NAN;
  if (s == ES_OK) s = choose_tiers(net, ws, &F, lmax, d0, dmax, Uref, &dfar, &ferr, &dcut, err);
  double cutoff = cfg->cutoff > 0 ? cfg->cutoff : fmax(2 * dfar, 8 / sqrt(rho));
  if (!isfinite(cutoff)) cutoff = isfinite(dcut) ? dcut : 8 / sqrt(rho);
  cutoff = fmin(cutoff, fmax(diam * 1.0001, 1.0)) + 0; /* beyond the dish changes nothing */
  if (cfg->cutoff > 0) cutoff = cfg->cutoff;
  net->diameter = diam;
  net->xr = xr;
  net->stats.d_far = dfar, net->stats.far_error = ferr, net->stats.cutoff = cutoff;
  net->stats.ncomponents = net->nb, net->stats.harmonics = net->kmax, net->stats.nactive = net->na;
  net->stats.cheb_error = tail;
  /* the universal series, truncated to the active harmonics */
  int na = net->na, nc1 = 1 + 2 * na, nb = net->nb;
  if (s == ES_OK) {
    net->C = malloc((size_t)nb * nb * nc1 * sizeof(double));
    if (!net->C) s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  double herr = 0;
  for (int f = 0; s == ES_OK && f < nb * nb; f++) {
    const double *re = F.re + (size_t)f * F.nmodes, *im = F.im + (size_t)f * F.nmodes;
    double *C = net->C + (size_t)f * nc1, kept = 0;
    C[0] = re[0];
    for (int a = 0; a < na; a++) {
      C[1 + 2 * a] = re[net->harm[a]], C[2 + 2 * a] = im[net->harm[a]];
      kept += 2 * hypot(re[net->harm[a]], im[net->harm[a]]);
    }
    double bnd = series_bound(re, im, F.nmodes);
    if (bnd > 0) herr = fmax(herr, (bnd - fabs(re[0]) - kept) / bnd);
  }
  net->stats.harmonic_error = herr;
  if (s == ES_OK) s = decompose(net, err);
  size_t nloc = net->nlocal, nown = net->nown;
  if (s == ES_OK) {
    net->w = malloc((nown ? nown : 1) * sizeof(double));
    net->Omega = malloc((nown ? nown : 1) * sizeof(double));
    net->dOmega = calloc(nown ? nown : 1, sizeof(double));
    net->M0 = malloc((nloc ? nloc : 1) * sizeof(double));
    net->U = malloc((nloc ? nloc : 1) * nb * sizeof(double));
    net->E = malloc((nloc ? nloc : 1) * (2 * na + 1) * sizeof(double));
    net->Q = malloc((nloc ? nloc : 1) * nb * nc1 * sizeof(double));
    net->wstart = calloc(nown + 1, sizeof(size_t));
    net->nstart = calloc(nown + 1, sizeof(size_t));
    for (int k = 0; k < 8; k++) net->stage[k] = malloc((nloc ? nloc : 1) * sizeof(double));
    int bad = !net->w || !net->Omega || !net->dOmega || !net->M0 || !net->U || !net->E || !net->Q ||
              !net->wstart || !net->nstart;
    for (int k = 0; k < 8; k++) bad |= !net->stage[k];
    if (bad) s = es_err_set(err, ES_ENOMEM, fn, "out of memory for %zu cells", nloc);
  }
  /* per local cell: M11(0), u components; per owned cell: w_i, Ω(l_i) */
  double maxtail = 0;
  if (s == ES_OK) {
    double lprev = NAN, Oprev = NAN;
    for (size_t li = 0; li < nloc; li++) {
      size_t gi = net->global[li];
      es_pair g = cfg->pair;
      g.l = c->l[gi];
      net->M0[li] = es_compliance_self(&g, 0);
      u_components(net, c->l[gi], &xr, net->U + li * nb, &tail);
      maxtail = fmax(maxtail, tail);
      if (li < nown) {
        net->w[li] = c->omega[gi];
        if (c->l[gi] != lprev) {
          lprev = c->l[gi], Oprev = self_frequency(net, c->l[gi]);
        }
        net->Omega[li] = Oprev;
      }
    }
  }
  net->stats.cheb_error = fmax(net->stats.cheb_error, maxtail);
  es_gamma_workspace_free(ws);
  ws = NULL;
  free(F.re), free(F.im);
  /* the lists: neighbours within the cutoff in global order, the near ones
   * (dynamic geometry, d < d_far) apart */
  double dfar_eff = fmin(dfar, cutoff);
  int dyn = cfg->geometry == ES_GEOMETRY_DYNAMIC;
  if (s == ES_OK) s = fill_lists(net, dfar_eff, dyn, err);
  size_t nw = s == ES_OK ? net->wstart[nown] : 0, nn = s == ES_OK ? net->nstart[nown] : 0;
  double *wM12 = NULL, *nM12 = NULL, *nm = NULL;
  if (s == ES_OK) {
    wM12 = malloc((nw ? nw : 1) * sizeof(double));
    nM12 = malloc((nn ? nn : 1) * sizeof(double));
    nm = malloc((nn ? nn : 1) * sizeof(double));
    if (!wM12 || !nM12 || !nm) s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  if (s == ES_OK) s = weighted_entries(net, dfar_eff, wM12, err);
  if (s == ES_OK && dyn) s = near_entries(net, nM12, nm, err);
  if (s == ES_OK)
    net->threaded = net->wstart[nown] + (size_t)(1 + 2 * net->na) * net->nstart[nown] + 20 * nloc > 2000000;
  if (s == ES_OK && cell_sums(net, wM12, nM12, nm))
    s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
  free(wM12), free(nM12), free(nm);
  if (s != ES_OK) {
    es_culture_net_free(net);
    return es_err_chain(err, fn);
  }
  *out = net;
  return ES_OK;
}

void es_culture_net_free(es_culture_net *net) {
  if (!net) return;
  es_culture_bins_free(&net->tiles);
  free(net->tile_owner), free(net->part_first), free(net->loc_of), free(net->global);
  free(net->w), free(net->Omega), free(net->dOmega), free(net->M0), free(net->U), free(net->C);
  free(net->wstart), free(net->nstart), free(net->wj), free(net->nj), free(net->ww), free(net->nc);
  free(net->E), free(net->Q), free(net->amp);
  for (int k = 0; k < 8; k++) free(net->stage[k]);
  es_culture_halo *h = &net->halo;
  for (int p = 0; p < h->npeers; p++) {
    if (h->send_local) free(h->send_local[p]);
    if (h->recv_local) free(h->recv_local[p]);
  }
  free(h->peer), free(h->send_count), free(h->recv_count), free(h->send_local), free(h->recv_local);
  free(net);
}

const es_culture_stats *es_culture_net_stats(const es_culture_net *net) { return &net->stats; }

void es_culture_net_stats_total(const es_culture_net *net, const es_culture_comm *comm,
                                es_culture_stats *t) {
  *t = net->stats;
  double v[7] = {t->near_pairs, t->far_pairs, t->pairs_built_near, t->pairs_built_far,
                 t->seconds_near, t->seconds_far, (double)t->bytes};
  comm->type->sum(comm->ctx, v, 7);
  t->near_pairs = (long)v[0], t->far_pairs = (long)v[1];
  t->pairs_built_near = (long)v[2], t->pairs_built_far = (long)v[3];
  t->seconds_near = v[4], t->seconds_far = v[5], t->bytes = (size_t)v[6];
  /* the mean coupling sum in global order: the same bytes at any decomposition */
  double mean_amp = 0, *all = malloc((net->n ? net->n : 1) * sizeof(double));
  if (all && es_culture_gather(net, comm, net->amp, all, NULL) == ES_OK)
    for (size_t i = 0; i < net->n; i++) mean_amp += all[i];
  free(all);
  mean_amp /= net->n;
  t->tail_bound = comm->type->max(comm->ctx, t->tail_bound);
  t->tail_relative = mean_amp > 0 ? t->tail_bound / mean_amp : 0;
  t->coupling_max = comm->type->max(comm->ctx, t->coupling_max);
  t->kappa_collective = comm->type->max(comm->ctx, t->kappa_collective);
  t->self_shift_max = comm->type->max(comm->ctx, t->self_shift_max);
  t->harmonic_error = comm->type->max(comm->ctx, t->harmonic_error);
  t->cheb_error = comm->type->max(comm->ctx, t->cheb_error);
}

size_t es_culture_net_owned(const es_culture_net *net, const size_t **global) {
  if (global) *global = net->global;
  return net->nown;
}

es_status es_culture_gather(const es_culture_net *net, const es_culture_comm *comm,
                            const double *local, double *all, es_err *err) {
  const es_culture_bins *t = &net->tiles;
  int *counts = malloc(net->size * sizeof(int)), *displs = malloc(net->size * sizeof(int));
  double *sorted = malloc((net->n ? net->n : 1) * sizeof(double));
  if (!counts || !displs || !sorted) {
    free(counts), free(displs), free(sorted);
    return es_err_set(err, ES_ENOMEM, "es_culture_gather", "out of memory");
  }
  for (int q = 0; q < net->size; q++) {
    displs[q] = (int)t->start[net->part_first[q]];
    counts[q] = (int)(t->start[net->part_first[q + 1]] - t->start[net->part_first[q]]);
  }
  es_status s = comm->type->allgatherv(comm->ctx, local, (int)net->nown, sorted, counts, displs, err);
  if (s == ES_OK)
    for (size_t k = 0; k < net->n; k++) all[t->item[k]] = sorted[k];
  free(counts), free(displs), free(sorted);
  return s;
}

es_status es_culture_net_omega(const es_culture_net *net, const es_culture_comm *comm,
                               double *omega, es_err *err) {
  return es_culture_gather(net, comm, net->Omega, omega, err);
}

/* ---- integration --------------------------------------------------------------- */
es_status es_culture_state_init(const es_culture_net *net, const es_culture_cells *c,
                                es_culture_state *st, es_err *err) {
  memset(st, 0, sizeof *st);
  size_t nl = net->nlocal ? net->nlocal : 1;
  st->phi = malloc(nl * sizeof(double));
  st->k1 = malloc(nl * sizeof(double));
  if (!st->phi || !st->k1) {
    es_culture_state_free(st);
    return es_err_set(err, ES_ENOMEM, "es_culture_state_init", "out of memory");
  }
  for (size_t li = 0; li < net->nlocal; li++) st->phi[li] = c->phi0[net->global[li]];
  st->h = 1.0;
  return ES_OK;
}

void es_culture_state_free(es_culture_state *st) {
  if (!st) return;
  free(st->phi), free(st->k1);
  memset(st, 0, sizeof *st);
}

void es_culture_state_set(const es_culture_net *net, es_culture_state *st, const double *phi_all,
                          double t, double h, long steps) {
  for (size_t li = 0; li < net->nlocal; li++) st->phi[li] = phi_all[net->global[li]];
  st->t = t, st->h = h, st->steps = steps, st->have_k1 = 0;
}

/* Phasors e^{imφ} of the active harmonics and the sources U_b (1, e^{imφ})
 * of every local cell. */
static void prepare(es_culture_net *net, const double *phi) {
  int na = net->na, nb = net->nb, nc1 = 1 + 2 * na;
#pragma omp parallel for schedule(static) if (net->threaded)
  for (size_t li = 0; li < net->nlocal; li++) {
    double *E = net->E + li * 2 * na, *Q = net->Q + li * nb * nc1;
    for (int a = 0; a < na; a++) {
      double x = net->harm[a] * phi[li];
      E[2 * a] = cos(x), E[2 * a + 1] = sin(x);
    }
    for (int b = 0; b < nb; b++) {
      double u = net->U[li * nb + b];
      Q[b * nc1] = u;
      for (int t = 0; t < 2 * na; t++) Q[b * nc1 + 1 + t] = u * E[t];
    }
  }
}

/* S[t] = Σ_k w_k Q[j_k][t], t < width, k in [k0, k1): the same operations
 * in the same order whatever the width's spelling. */
static inline void accumulate_n(const double *restrict Q, const int32_t *restrict wj,
                                const double *restrict ww, size_t k0, size_t k1, int width,
                                double *restrict S) {
  for (int t = 0; t < width; t++) S[t] = 0;
  for (size_t k = k0; k < k1; k++) {
    const double *Qj = Q + (size_t)wj[k] * width, wv = ww[k];
    for (int t = 0; t < width; t++) S[t] += wv * Qj[t];
  }
}
/* The widths of one component with one to three harmonics (the common
 * cases), the sums in registers: the same operations in the same order as
 * accumulate_n. */
#define ES_CULTURE_ACC(W)                                                                  \
  static void accumulate##W(const double *restrict Q, const int32_t *restrict wj,          \
                            const double *restrict ww, size_t k0, size_t k1,               \
                            double *restrict S) {                                         \
    double a[W];                                                                           \
    for (int t = 0; t < W; t++) a[t] = 0;                                                 \
    for (size_t k = k0; k < k1; k++) {                                                     \
      const double *Qj = Q + (size_t)wj[k] * W, wv = ww[k];                                \
      _Pragma("GCC unroll 8") for (int t = 0; t < W; t++) a[t] += wv * Qj[t];              \
    }                                                                                      \
    for (int t = 0; t < W; t++) S[t] = a[t];                                              \
  }
ES_CULTURE_ACC(3)
ES_CULTURE_ACC(5)
ES_CULTURE_ACC(7)
#undef ES_CULTURE_ACC

static void rhs_prepared(const es_culture_net *net, double *dphi) {
  int na = net->na, nb = net->nb, nc1 = 1 + 2 * na, nbc = nb * nc1;
#pragma omp parallel for schedule(static) if (net->threaded)
  for (size_t li = 0; li < net->nown; li++) {
    double S[(U_DEGREE + 1) * (1 + 2 * MAX_HARMONIC)];
    size_t k0 = net->wstart[li], k1 = net->wstart[li + 1];
    /* the sums of the sources: the widths of one component with one to
     * three harmonics (the common cases) with the width known to the compiler */
    switch (nbc) {
    case 3: accumulate3(net->Q, net->wj, net->ww, k0, k1, S); break;
    case 5: accumulate5(net->Q, net->wj, net->ww, k0, k1, S); break;
    case 7: accumulate7(net->Q, net->wj, net->ww, k0, k1, S); break;
    default: accumulate_n(net->Q, net->wj, net->ww, k0, k1, nbc, S); break;
    }
    const double *Ei = net->E + li * 2 * na, *Ui = net->U + li * nb;
    double sum = 0;
    for (int a = 0; a < nb; a++) {
      double acc = 0;
      for (int b = 0; b < nb; b++) {
        const double *C = net->C + (size_t)(a * nb + b) * nc1, *Sb = S + b * nc1;
        acc += C[0] * Sb[0];
        for (int m = 0; m < na; m++) {
          double er = Ei[2 * m], ei = Ei[2 * m + 1], sr = Sb[1 + 2 * m], si = Sb[2 + 2 * m];
          double zr = er * sr + ei * si, zi = er * si - ei * sr; /* conj(E_i) S */
          acc += 2 * (C[1 + 2 * m] * zr - C[2 + 2 * m] * zi);
        }
      }
      sum += Ui[a] * acc;
    }
    if (net->nstart[li + 1] > net->nstart[li]) {
      double T[1 + 2 * MAX_HARMONIC];
      for (int t = 0; t < nc1; t++) T[t] = 0;
      for (size_t k = net->nstart[li]; k < net->nstart[li + 1]; k++) {
        const double *h = net->nc + k * nc1, *Ej = net->E + (size_t)net->nj[k] * 2 * na;
        T[0] += h[0];
        for (int m = 0; m < na; m++) {
          double hr = h[1 + 2 * m], hi = h[2 + 2 * m], er = Ej[2 * m], ei = Ej[2 * m + 1];
          T[1 + 2 * m] += hr * er - hi * ei;
          T[2 + 2 * m] += hr * ei + hi * er;
        }
      }
      double v = T[0];
      for (int m = 0; m < na; m++) v += 2 * (T[1 + 2 * m] * Ei[2 * m] + T[2 + 2 * m] * Ei[2 * m + 1]);
      sum += v;
    }
    dphi[li] = net->w[li] * (net->Omega[li] + sum);
  }
}

void es_culture_rhs(const es_culture_net *net, const double *phi, double *dphi) {
  prepare((es_culture_net *)net, phi);
  rhs_prepared(net, dphi);
}

static es_status eval(es_culture_net *net, const es_culture_comm *comm, double *y, double *k,
                      es_err *err) {
  es_status s = comm->type->exchange(comm->ctx, &net->halo, y, 1, err);
  if (s != ES_OK) return s;
  prepare(net, y);
  rhs_prepared(net, k);
  return ES_OK;
}

static es_status advance_noise(es_culture_net *net, const es_culture_comm *comm,
                               es_culture_state *st, double t_end, double dt, es_err *err) {
  const char *fn = "es_culture_advance";
  if (!(dt > 0)) return es_err_set(err, ES_EINVAL, fn, "dt: %g must be positive", dt);
  double *k1 = net->stage[0], *k2 = net->stage[1], *y = net->stage[7], *xi = net->stage[2];
  double amp = sqrt(2 * net->cfg.D * es_noise_zy2(net->z));
  while (st->t < t_end) {
    double h = fmin(dt, t_end - st->t);
    if (t_end - (st->t + h) < 1e-12 * fmax(1, t_end)) h = t_end - st->t;
    es_status s = eval(net, comm, st->phi, k1, err);
    if (s != ES_OK) return s;
    double sq = sqrt(h);
    for (size_t li = 0; li < net->nown; li++) {
      xi[li] = amp * sq * es_culture_normal(net->cfg.seed, net->global[li], st->steps, 0);
      y[li] = st->phi[li] + h * k1[li] + xi[li];
    }
    if ((s = eval(net, comm, y, k2, err)) != ES_OK) return s;
    double bad = 0;
    for (size_t li = 0; li < net->nown; li++) {
      st->phi[li] += 0.5 * h * (k1[li] + k2[li]) + xi[li];
      if (!isfinite(st->phi[li])) bad = 1;
    }
    if (comm->type->max(comm->ctx, bad) > 0)
      return es_err_set(err, ES_EFAIL, fn, "the phases are not finite at t = %g", st->t);
    st->t = (h == t_end - st->t) ? t_end : st->t + h;
    st->steps++;
    st->evaluations += 2;
  }
  return comm->type->exchange(comm->ctx, &net->halo, st->phi, 1, err);
}

es_status es_culture_advance(es_culture_net *net, const es_culture_comm *comm,
                             es_culture_state *st, double t_end, double atol, double dt,
                             es_err *err) {
  const char *fn = "es_culture_advance";
  if (net->cfg.D > 0) return advance_noise(net, comm, st, t_end, dt, err);
  if (!(atol > 0)) return es_err_set(err, ES_EINVAL, fn, "rtol: %g must be positive", atol);
  /* Dormand-Prince 5(4), first same as last */
  static const double c[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
  static const double A[7][6] = {
      {0},
      {1.0 / 5},
      {3.0 / 40, 9.0 / 40},
      {44.0 / 45, -56.0 / 15, 32.0 / 9},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
      {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  static const double Eb[7] = {71.0 / 57600, 0, -71.0 / 16695, 71.0 / 1920, -17253.0 / 339200,
                               22.0 / 525, -1.0 / 40};
  (void)c;
  double **K = net->stage, *y = net->stage[7];
  es_status s;
  if (!st->have_k1) {
    if ((s = eval(net, comm, st->phi, st->k1, err)) != ES_OK) return s;
    st->have_k1 = 1;
    st->evaluations++;
  }
  double span = fmax(1, fabs(t_end));
  while (st->t < t_end) {
    double hprop = st->h, h = fmin(hprop, t_end - st->t);
    int clipped = h < hprop;
    if (!(h > 1e-10 * span))
      return es_err_set(err, ES_EFAIL, fn, "the step fell to %g at t = %g (tolerance %g too small?)",
                        h, st->t, atol);
    memcpy(K[0], st->k1, net->nown * sizeof(double));
    for (int sgi = 1; sgi < 7; sgi++) {
      for (size_t li = 0; li < net->nown; li++) {
        double acc = 0;
        for (int q = 0; q < sgi; q++) acc += A[sgi][q] * K[q][li];
        y[li] = st->phi[li] + h * acc;
      }
      if ((s = eval(net, comm, y, K[sgi], err)) != ES_OK) return s;
    }
    st->evaluations += 6;
    double en = 0;
    for (size_t li = 0; li < net->nown; li++) {
      double e = 0;
      for (int q = 0; q < 7; q++) e += Eb[q] * K[q][li];
      e = fabs(h * e);
      if (!(e <= en)) en = isfinite(e) ? fmax(en, e) : INFINITY;
    }
    en = comm->type->max(comm->ctx, en) / atol;
    double fac = en > 0 ? 0.9 * pow(en, -0.2) : 5;
    fac = fac < 0.2 ? 0.2 : fac > 5 ? 5 : fac;
    if (!isfinite(en)) fac = 0.2;
    if (en <= 1) {
      /* accepted: the last stage is the new state, halo included */
      memcpy(st->phi, y, net->nlocal * sizeof(double));
      memcpy(st->k1, K[6], net->nown * sizeof(double));
      st->t = clipped ? t_end : st->t + h;
      st->steps++;
      st->h = clipped ? fmax(hprop, h * fac) : h * fac;
    } else {
      st->rejected++;
      st->h = h * fac;
    }
  }
  return ES_OK;
}

es_status es_culture_order(const es_culture_net *net, const es_culture_comm *comm,
                           const es_culture_state *st, double *R, double *psi, es_err *err) {
  const es_culture_bins *t = &net->tiles;
  size_t f0 = net->part_first[net->rank], f1 = net->part_first[net->rank + 1];
  double *mine = malloc(2 * (f1 - f0 + 1) * sizeof(double));
  double *all = malloc(2 * (net->ntiles + 1) * sizeof(double));
  int *counts = malloc(net->size * sizeof(int)), *displs = malloc(net->size * sizeof(int));
  if (!mine || !all || !counts || !displs) {
    free(mine), free(all), free(counts), free(displs);
    return es_err_set(err, ES_ENOMEM, "es_culture_order", "out of memory");
  }
  size_t base = t->start[f0];
  for (size_t k = f0; k < f1; k++) {
    double sc = 0, ss = 0;
    for (size_t m = t->start[k]; m < t->start[k + 1]; m++) {
      double p = st->phi[m - base];
      sc += cos(p), ss += sin(p);
    }
    mine[2 * (k - f0)] = sc, mine[2 * (k - f0) + 1] = ss;
  }
  for (int q = 0; q < net->size; q++) {
    displs[q] = (int)(2 * net->part_first[q]);
    counts[q] = (int)(2 * (net->part_first[q + 1] - net->part_first[q]));
  }
  es_status s = comm->type->allgatherv(comm->ctx, mine, (int)(2 * (f1 - f0)), all, counts, displs, err);
  if (s == ES_OK) {
    double sc = 0, ss = 0;
    for (size_t k = 0; k < net->ntiles; k++) sc += all[2 * k], ss += all[2 * k + 1];
    *R = hypot(sc, ss) / net->n;
    *psi = atan2(ss, sc);
  }
  free(mine), free(all), free(counts), free(displs);
  return s;
}

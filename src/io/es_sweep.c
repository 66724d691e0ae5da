#include "es_sweep.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "es_atomic.h"
#include "es_dns.h"
#include "es_gamma.h"
#include "es_phase.h"
#include "es_stage.h"
#include "es_weak.h"

static const struct {
  const char *name;
  int angle;
  const char *unit;
} kinds[ES_AXIS_KINDS] = {
    [ES_AXIS_THETA1] = {"theta1", 1, "rad"},   [ES_AXIS_THETA2] = {"theta2", 1, "rad"},
    [ES_AXIS_D] = {"d", 0, "um"},              [ES_AXIS_D_OVER_L] = {"d-over-l", 0, "1"},
    [ES_AXIS_MU] = {"mu", 0, "1"},             [ES_AXIS_NU] = {"nu", 0, "1"},
    [ES_AXIS_SIGMA] = {"sigma", 0, "um"},      [ES_AXIS_COUPLING_SCALE] = {"coupling-scale", 0, "1"}};

/* The results a point holds, in this order (dns adds the per-run blocks of
 * NRV values, R_* in this order, then the point's agreement). */
enum { V_DGAMMA, V_DPHI_STAR, V_OMEGA, V_STATE, V_NSTABLE, V_PHASE };
enum { R_FINAL, R_SYNC, R_STATE, R_RATE, R_MODEL_RATE, R_TEND, R_COST, R_SLOPE, NRV };
#define NOT_COMPUTED (-2.0)

size_t es_sweep_values_per_point(const es_sweep *w) {
  return V_PHASE + (w->method == ES_SWEEP_DNS ? NRV * (size_t)w->nruns + 2 : 0);
}

es_status es_sweep_parse_axis(const char *text, es_sweep_axis *a, es_err *err) {
  const char *fn = "es_sweep_parse_axis";
  memset(a, 0, sizeof *a);
  const char *eq = strchr(text, '=');
  if (!eq || eq == text || (size_t)(eq - text) >= sizeof a->name)
    return es_err_set(err, ES_EINVAL, fn, "--axis: '%s' is not NAME=START:STOP:COUNT", text);
  memcpy(a->name, text, (size_t)(eq - text));
  int kind = -1;
  for (int k = 0; k < ES_AXIS_KINDS; k++)
    if (!strcmp(a->name, kinds[k].name)) kind = k;
  if (kind < 0)
    return es_err_set(err, ES_EINVAL, fn,
                      "--axis: '%s' is not a sweepable parameter (theta1, theta2, d, d-over-l, "
                      "mu, nu, sigma, coupling-scale)", a->name);
  a->kind = (es_axis_kind)kind;
  char buf[256];
  snprintf(buf, sizeof buf, "%s", eq + 1);
  char *c1 = strchr(buf, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
  if (!c1 || !c2 || strchr(c2 + 1, ':'))
    return es_err_set(err, ES_EINVAL, fn, "--axis: '%s' is not NAME=START:STOP:COUNT", text);
  *c1 = *c2 = '\0';
  char key[40]; /* es_params_parse_double names it "--" key */
  snprintf(key, sizeof key, "axis %s", a->name);
  es_status s = es_params_parse_double(key, buf, kinds[kind].angle, &a->start, err);
  if (s == ES_OK) s = es_params_parse_double(key, c1 + 1, kinds[kind].angle, &a->stop, err);
  if (s != ES_OK) return s;
  char *end;
  errno = 0;
  long n = strtol(c2 + 1, &end, 10);
  if (*end || end == c2 + 1 || errno || n < 1 || n > 100000)
    return es_err_set(err, ES_EINVAL, fn, "--axis %s: COUNT '%s' is not a whole number in 1..100000",
                      a->name, c2 + 1);
  if (n == 1 && a->start != a->stop)
    return es_err_set(err, ES_EINVAL, fn, "--axis %s: one point needs START = STOP", a->name);
  if (n > 1 && a->start == a->stop)
    return es_err_set(err, ES_EINVAL, fn, "--axis %s: START = STOP with %ld points", a->name, n);
  a->count = (int)n;
  return ES_OK;
}

es_status es_sweep_parse_runs(const char *text, es_sweep *w, es_err *err) {
  const char *fn = "es_sweep_parse_runs";
  w->nruns = 0;
  /* item by item: an empty one ("1,,2", a trailing comma) is a typo, not
   * a value to drop */
  for (const char *item = text;; w->nruns++) {
    size_t len = strcspn(item, ",");
    char tok[128];
    if (w->nruns == ES_SWEEP_RUNS)
      return es_err_set(err, ES_EINVAL, fn, "--dphi0-list: more than %d values", ES_SWEEP_RUNS);
    if (len == 0)
      return es_err_set(err, ES_EINVAL, fn, "--dphi0-list: item %d of '%s' is empty",
                        w->nruns + 1, text);
    if (len >= sizeof tok)
      return es_err_set(err, ES_EINVAL, fn, "--dphi0-list: item %d is too long", w->nruns + 1);
    memcpy(tok, item, len);
    tok[len] = '\0';
    es_status s = es_params_parse_double("dphi0-list", tok, 1, &w->dphi0[w->nruns], err);
    if (s != ES_OK) return s;
    if (!item[len]) break;
    item += len + 1;
  }
  w->nruns++;
  return ES_OK;
}

/* FNV-1a, 64 bit: the checkpoint key and checksum (not cryptographic; it
 * tells a stale or damaged tile from a good one). */
static uint64_t fnv(uint64_t h, const void *data, size_t n) {
  const unsigned char *b = data;
  for (size_t i = 0; i < n; i++) {
    h ^= b[i];
    h *= 1099511628211ULL;
  }
  return h;
}
#define FNV0 14695981039346656037ULL

static void key_param(void *ctx, const char *key, double value, const char *text,
                      const char *unit) {
  uint64_t *h = ctx;
  (void)unit;
  *h = fnv(*h, key, strlen(key) + 1);
  if (text) *h = fnv(*h, text, strlen(text) + 1);
  else *h = fnv(*h, &value, sizeof value);
}

static double axis_value(const es_sweep_axis *a, int j);

/* The parameters at the axis indices idx[] (the d or d/l an axis leaves
 * follows from it). */
static void at_indices(const es_sweep *w, const int *idx, es_params *p) {
  *p = w->base;
  for (int a = 0; a < w->naxes; a++) {
    double v = axis_value(&w->axis[a], idx[a]);
    switch (w->axis[a].kind) {
      case ES_AXIS_THETA1: p->theta1 = v; break;
      case ES_AXIS_THETA2: p->theta2 = v; break;
      case ES_AXIS_D: p->d = v; break;
      case ES_AXIS_D_OVER_L: p->d_over_l = v; break;
      case ES_AXIS_MU: p->mu = v; break;
      case ES_AXIS_NU: p->nu = v; break;
      case ES_AXIS_SIGMA: p->sigma = v; break;
      case ES_AXIS_COUPLING_SCALE: p->coupling_scale = v; break;
      default: break;
    }
  }
  for (int a = 0; a < w->naxes; a++) {
    if (w->axis[a].kind == ES_AXIS_D_OVER_L) p->d = p->d_over_l * p->l;
    if (w->axis[a].kind == ES_AXIS_D) p->d_over_l = p->d / p->l;
  }
}

/* The stage's validation (es_params_validate) of the point at idx[]; a
 * refusal names the axis values ("--axis d: the value -40 is refused
 * (...)"). */
static es_status check_point(const es_sweep *w, const int *idx, int only, es_err *err) {
  es_params p;
  at_indices(w, idx, &p);
  es_err e;
  es_err_clear(&e);
  if (es_params_validate(&p, &e) == ES_OK) return ES_OK;
  char where[256] = "";
  for (int a = 0; a < w->naxes; a++) {
    if (only >= 0 && a != only) continue;
    size_t len = strlen(where);
    snprintf(where + len, sizeof where - len, "%s%s = %.10g", len ? ", " : "", w->axis[a].name,
             axis_value(&w->axis[a], idx[a]));
  }
  if (only >= 0)
    return es_err_set(err, ES_EINVAL, "es_sweep_init", "--axis %s: the value %s is refused (%s)",
                      w->axis[only].name, strchr(where, '=') + 2, e.msg);
  return es_err_set(err, ES_EINVAL, "es_sweep_init", "--axis: the point %s is refused (%s)", where,
                    e.msg);
}

/* Every point goes through the stage's validation before any work. Its
 * checks look at one parameter at a time, or are monotone in the ones they
 * combine (d <= 1e50 sigma), so each axis value (the others at their first)
 * and the corners of the grid stand for all its points. */
static es_status check_points(const es_sweep *w, es_err *err) {
  int idx[ES_SWEEP_AXES];
  for (int a = 0; a < w->naxes; a++)
    for (int j = 0; j < w->axis[a].count; j++) {
      memset(idx, 0, sizeof idx);
      idx[a] = j;
      if (check_point(w, idx, a, err) != ES_OK) return err->status;
    }
  for (int c = 0; c < 1 << w->naxes; c++) {
    for (int a = 0; a < w->naxes; a++) idx[a] = (c >> a) & 1 ? w->axis[a].count - 1 : 0;
    if (check_point(w, idx, -1, err) != ES_OK) return err->status;
  }
  return ES_OK;
}

/* The keys an axis sets point by point: given on the command line too, the
 * value would have no effect. */
static const char *axis_partner(es_axis_kind k) {
  return k == ES_AXIS_D ? "d-over-l" : k == ES_AXIS_D_OVER_L ? "d" : NULL;
}

es_status es_sweep_init(es_sweep *w, es_err *err) {
  const char *fn = "es_sweep_init";
  if (w->naxes < 1)
    return es_err_set(err, ES_EINVAL, fn, "--axis: give at least one axis");
  int seen[ES_AXIS_KINDS] = {0};
  size_t n = 1;
  for (int a = 0; a < w->naxes; a++) {
    if (seen[w->axis[a].kind]++)
      return es_err_set(err, ES_EINVAL, fn, "--axis %s: given twice", w->axis[a].name);
    if (n > (size_t)1e9 / (size_t)w->axis[a].count)
      return es_err_set(err, ES_EINVAL, fn, "--axis: more than 1e9 points");
    n *= (size_t)w->axis[a].count;
  }
  if (seen[ES_AXIS_D] && seen[ES_AXIS_D_OVER_L])
    return es_err_set(err, ES_EINVAL, fn, "--axis: sweep d or d-over-l, not both");
  for (int a = 0; a < w->naxes; a++) {
    const char *keys[2] = {kinds[w->axis[a].kind].name, axis_partner(w->axis[a].kind)};
    for (int i = 0; i < 2 && keys[i]; i++) {
      if (es_params_given(&w->base, keys[i]) == 2)
        return es_err_set(err, ES_EINVAL, fn, "--%s has no effect: --axis %s sets it; drop it",
                          keys[i], w->axis[a].name);
      es_params_mark_unused(&w->base, keys[i]); /* not recorded: /axes has the values */
    }
  }
  if (seen[ES_AXIS_MU] && w->base.input[0])
    return es_err_set(err, ES_EINVAL, fn,
                      "--axis mu: the cycle comes from -i '%s' (its mu); sweep mu without -i",
                      w->base.input);
  if (w->method == ES_SWEEP_DNS && w->nruns == 0) { /* the default: four starts */
    const double d0[4] = {-2.5, -1.0, 0.5, 2.0};
    w->nruns = 4;
    memcpy(w->dphi0, d0, sizeof d0);
  }
  if (check_points(w, err) != ES_OK) return err->status;
  w->npoints = n;
  if (w->tile <= 0) w->tile = w->method == ES_SWEEP_DNS ? 4 : 256;
  w->ntiles = (n + (size_t)w->tile - 1) / (size_t)w->tile;
  uint64_t h = FNV0;
  h = fnv(h, es_version, strlen(es_version) + 1);
  es_params_visit_all(&w->base, key_param, &h);
  int head[4] = {(int)w->method, w->naxes, w->tile, w->nruns};
  h = fnv(h, head, sizeof head);
  for (int a = 0; a < w->naxes; a++) {
    h = fnv(h, &w->axis[a].kind, sizeof w->axis[a].kind);
    h = fnv(h, &w->axis[a].start, sizeof(double));
    h = fnv(h, &w->axis[a].stop, sizeof(double));
    h = fnv(h, &w->axis[a].count, sizeof(int));
  }
  h = fnv(h, w->dphi0, sizeof(double) * (size_t)w->nruns);
  w->key = h;
  return ES_OK;
}

static double axis_value(const es_sweep_axis *a, int j) {
  if (a->count == 1) return a->start;
  if (j == a->count - 1) return a->stop; /* the end exactly */
  return a->start + (a->stop - a->start) * j / (a->count - 1);
}

void es_sweep_point_params(const es_sweep *w, size_t i, es_params *p) {
  int idx[ES_SWEEP_AXES] = {0};
  for (int a = w->naxes - 1; a >= 0; a--) { /* the last axis fastest */
    idx[a] = (int)(i % (size_t)w->axis[a].count);
    i /= (size_t)w->axis[a].count;
  }
  at_indices(w, idx, p);
}

void es_sweep_tile_range(const es_sweep *w, size_t t, size_t *first, size_t *n) {
  *first = t * (size_t)w->tile;
  size_t end = *first + (size_t)w->tile;
  if (end > w->npoints) end = w->npoints;
  *n = end > *first ? end - *first : 0;
}

/* ---- evaluation ------------------------------------------------------------------ */
struct es_sweep_worker {
  const es_sweep *w;
  int have_cycle;
  es_params cycle_p;  /* the parameters the cached cycle was made with */
  es_limitcycle lc;
  es_prc z;
  es_selfcycle self;
  double T0;
  es_gamma_workspace *ws;
};

es_status es_sweep_worker_alloc(es_sweep_worker **out, const es_sweep *w, es_err *err) {
  *out = calloc(1, sizeof **out);
  if (!*out) return es_err_set(err, ES_ENOMEM, "es_sweep_worker_alloc", "out of memory");
  (*out)->w = w;
  return ES_OK;
}

static void drop_cycle(es_sweep_worker *k) {
  es_gamma_workspace_free(k->ws);
  k->ws = NULL;
  es_prc_free(&k->z);
  es_limitcycle_free(&k->lc);
  k->have_cycle = 0;
}

void es_sweep_worker_free(es_sweep_worker *k) {
  if (!k) return;
  drop_cycle(k);
  free(k);
}

/* The cycle depends on μ, and on the self-response (σ, ν, ...) when the
 * phase reduction is built on the self cycle. */
static int same_cycle(const es_params *a, const es_params *b) {
  if (a->mu != b->mu) return 0;
  if (strcmp(a->cycle, "self")) return 1;
  return a->sigma == b->sigma && a->nu == b->nu && a->E == b->E && a->l == b->l &&
         a->kprime == b->kprime && a->geometry == b->geometry;
}

/* The phase reduction at point i into the worker (its parameters into *p,
 * its pair into *g); *ok = 0 where the point is outside the model's
 * premises (marked, not fatal). */
static es_status point_gamma(es_sweep_worker *k, size_t i, es_params *p, es_pair *g, int *ok,
                             es_err *err) {
  const es_sweep *w = k->w;
  *ok = 0;
  es_sweep_point_params(w, i, p);
  es_status s = ES_OK;
  if (!k->have_cycle || !same_cycle(&k->cycle_p, p)) {
    drop_cycle(k);
    s = es_stage_prepare_gamma(p, &k->self, &k->lc, &k->z, &k->T0, err);
    if (s == ES_OK) s = es_gamma_workspace_alloc(&k->ws, &k->lc, &k->z, p->cheb, err);
    if (s != ES_OK) return s;
    k->have_cycle = 1;
    k->cycle_p = *p;
  }
  es_params_pair(g, p);
  double kk = es_params_stiffness(p);
  es_err e;
  es_err_clear(&e);
  if (es_compliance_check_separation(g, p->theta1, p->theta2, p->d, &e) != ES_OK) return ES_OK;
  es_weak_report rep;
  if (es_weak_check(g, kk, k->lc.x_max, k->lc.floquet, p->geometry, p->coupling_scale, &rep, &e) != ES_OK &&
      (w->method == ES_SWEEP_PHASE || rep.undefined)) /* (no model to simulate either) */
    return ES_OK;
  s = es_gamma_compute(k->ws, g, kk, p->geometry, p->coupling_scale, err);
  *ok = s == ES_OK;
  return s;
}

/* The configuration of run `run` of a dns point (fit: the interpolants or NULL). */
static es_dns_config run_config(const es_sweep_worker *k, const es_params *p, const es_pair *g,
                                int run, const es_mcheb *fit) {
  es_dns_config c = es_stage_dns_config(p, g, &k->lc, ES_DNS_RK4, k->w->dphi0[run]);
  c.compliance = fit ? ES_DNS_M_CHEBYSHEV : ES_DNS_M_EXACT;
  c.fit = fit;
  return c;
}

es_status es_sweep_predict_point(es_sweep_worker *k, size_t i, double *steps, int *computed,
                                 es_err *err) {
  es_params p;
  es_pair g;
  int ok;
  *steps = 0;
  es_status s = point_gamma(k, i, &p, &g, &ok, err);
  *computed = ok;
  if (s != ES_OK || !ok || k->w->method != ES_SWEEP_DNS) return s;
  const es_gamma_result *r = es_gamma_workspace_result(k->ws);
  for (int run = 0; run < k->w->nruns; run++) {
    es_dns_config c = run_config(k, &p, &g, run, NULL);
    es_lock_verdict v;
    double t_end;
    *steps += es_dns_predict_cost(&c, r, k->lc.T0, &v, &t_end);
  }
  return ES_OK;
}

static es_status point(es_sweep_worker *k, size_t i, double *v, es_err *err) {
  const es_sweep *w = k->w;
  size_t vpp = es_sweep_values_per_point(w);
  for (size_t j = 0; j < vpp; j++) v[j] = NAN;
  v[V_STATE] = NOT_COMPUTED;
  es_params p;
  es_pair g;
  int ok;
  es_status s = point_gamma(k, i, &p, &g, &ok, err);
  if (s != ES_OK || !ok) return s;
  const es_gamma_result *r = es_gamma_workspace_result(k->ws);
  v[V_DGAMMA] = r->dGamma;
  v[V_DPHI_STAR] = r->dphi_star;
  v[V_OMEGA] = r->Omega;
  v[V_STATE] = (double)r->state;
  v[V_NSTABLE] = (double)r->nstable;
  if (w->method != ES_SWEEP_DNS) return ES_OK;
  /* the interpolants of M are fitted once for the point's runs */
  es_mcheb fit = {0};
  int cheb = !strcmp(p.compliance, "chebyshev") && p.geometry != ES_GEOMETRY_FROZEN;
  if (cheb && (s = es_mcheb_fit(&fit, &g, ES_DNS_CHEB_MARGIN * k->lc.x_max, ES_DNS_CHEB_TOL, err)) != ES_OK) {
    /* where M12 nearly vanishes its kernels' rounding is above 1e-12 of it: the kernels then */
    if (s != ES_EFAIL) return s;
    es_err_clear(err);
    s = ES_OK;
    cheb = 0;
  }
  v[V_PHASE + NRV * w->nruns + 1] = cheb;
  int agree = 0;
  for (int run = 0; run < w->nruns; run++) {
    es_dns_config c = run_config(k, &p, &g, run, cheb ? &fit : NULL);
    es_dns_result d = {0};
    double *b = v + V_PHASE + NRV * run;
    s = es_dns_run(&c, &k->lc, &d, err);
    if (s == ES_EPREMISE) { /* the model broke down on the way: this run is marked, the sweep goes on */
      b[R_STATE] = -2.0;
      es_dns_result_free(&d);
      es_err_clear(err);
      s = ES_OK;
      continue;
    }
    if (s != ES_OK) break;
    /* where the phase model's flow from the same Δφ0 ends */
    double dest, t_lock;
    es_dns_phase_model_fate(r, w->dphi0[run], p.lock_tol, &dest, &t_lock);
    int locked = c.lock.tol > 0 ? d.verdict == ES_LOCK_LOCKED : isfinite(d.sync_time);
    b[R_FINAL] = d.final_dphi;
    b[R_SYNC] = d.sync_time;
    b[R_STATE] = locked ? (double)es_gamma_classify(d.final_dphi)
                        : d.verdict == ES_LOCK_DRIFTING ? ES_SWEEP_DRIFTING : -1.0;
    b[R_RATE] = d.rate;
    b[R_MODEL_RATE] = es_gamma_eval(r, 0, d.final_dphi, NULL);
    b[R_TEND] = d.t_end;
    b[R_COST] = (double)(d.steps + d.extra_steps);
    b[R_SLOPE] = d.slope;
    agree += locked && isfinite(dest) && fabs(es_phase_wrap(d.final_dphi - dest)) < 0.1;
    es_dns_result_free(&d);
  }
  es_mcheb_free(&fit);
  if (s != ES_OK) return s;
  v[V_PHASE + NRV * w->nruns] = (double)agree / w->nruns;
  return ES_OK;
}

es_status es_sweep_compute_tile(es_sweep_worker *k, size_t t, double *values, es_err *err) {
  size_t first, n, vpp = es_sweep_values_per_point(k->w);
  es_sweep_tile_range(k->w, t, &first, &n);
  for (size_t i = 0; i < n; i++) {
    es_status s = point(k, first + i, values + i * vpp, err);
    if (s != ES_OK) return es_err_chain(err, "es_sweep_compute_tile");
  }
  return ES_OK;
}

/* ---- checkpoints ------------------------------------------------------------------ */
static const char magic[8] = "ESTILE1";

static void tile_path(const char *dir, size_t t, char *out, size_t size) {
  snprintf(out, size, "%s/tile-%06zu.bin", dir, t);
}

es_status es_sweep_checkpoint_load(const es_sweep *w, const char *dir, size_t t,
                                   double *values, int *loaded, es_err *err) {
  char path[ES_ATOMIC_PATH];
  tile_path(dir, t, path, sizeof path);
  *loaded = 0;
  struct stat sb;
  if (lstat(path, &sb) != 0 && errno == ENOENT) return ES_OK; /* not computed yet */
  size_t first, n, vpp = es_sweep_values_per_point(w);
  es_sweep_tile_range(w, t, &first, &n);
  /* a FIFO or device planted as a tile is refused before it can block; the
   * reads below take the tile's exact size (more: stale, recomputed); the
   * sweep replaces its own tiles (ES_ATOMIC_OWN) */
  FILE *f;
  es_status s = es_atomic_input(path, "--checkpoint", 0, ES_ATOMIC_OWN, &f, err);
  if (s != ES_OK) return s;
  char m[8];
  uint64_t head[4], want[4] = {w->key, (uint64_t)t, (uint64_t)n, (uint64_t)vpp}, sum;
  int ok = fread(m, 1, 8, f) == 8 && !memcmp(m, magic, 8) && fread(head, sizeof head, 1, f) == 1 &&
           !memcmp(head, want, sizeof head) && fread(values, sizeof(double), n * vpp, f) == n * vpp &&
           fread(&sum, sizeof sum, 1, f) == 1 && fgetc(f) == EOF;
  fclose(f);
  if (!ok) return ES_OK;
  uint64_t h = fnv(fnv(fnv(FNV0, m, 8), head, sizeof head), values, sizeof(double) * n * vpp);
  *loaded = h == sum;
  return ES_OK;
}

es_status es_sweep_checkpoint_store(const es_sweep *w, const char *dir, size_t t,
                                    const double *values, es_err *err) {
  char path[ES_ATOMIC_PATH];
  tile_path(dir, t, path, sizeof path);
  size_t first, n, vpp = es_sweep_values_per_point(w);
  es_sweep_tile_range(w, t, &first, &n);
  uint64_t head[4] = {w->key, (uint64_t)t, (uint64_t)n, (uint64_t)vpp};
  uint64_t h = fnv(fnv(fnv(FNV0, magic, 8), head, sizeof head), values, sizeof(double) * n * vpp);
  es_atomic a;
  FILE *f;
  es_status s = es_atomic_begin_stream(&a, path, "--checkpoint", NULL, &f, err);
  if (s != ES_OK) return s;
  fwrite(magic, 1, 8, f);
  fwrite(head, sizeof head, 1, f);
  fwrite(values, sizeof(double), n * vpp, f);
  fwrite(&h, sizeof h, 1, f);
  s = es_atomic_commit(&a, err);
  es_atomic_abort(&a);
  return s;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

void es_sweep_summarize(const es_sweep *w, const double *values, es_sweep_summary *sm) {
  memset(sm, 0, sizeof *sm);
  sm->drift_rel_median = NAN;
  if (w->method != ES_SWEEP_DNS) return;
  size_t vpp = es_sweep_values_per_point(w), runs = 0, ndrift = 0;
  double agree = 0, all = 0, multi = 0, inter = 0, nolock = 0, broke = 0, pmulti = 0, drift = 0;
  double *rel = malloc(sizeof(double) * (w->npoints * (size_t)w->nruns + 1));
  for (size_t i = 0; i < w->npoints; i++) {
    const double *v = values + i * vpp;
    if (v[V_STATE] == NOT_COMPUTED) continue;
    sm->computed++;
    double a = v[V_PHASE + NRV * w->nruns];
    sm->points_kernels += v[V_PHASE + NRV * w->nruns + 1] == 0;
    agree += a;
    all += a == 1.0;
    pmulti += v[V_NSTABLE] >= 2;
    int clusters = 0, has_inter = 0, has_free = 0, has_broken = 0, has_drift = 0;
    double seen[ES_SWEEP_RUNS];
    for (int r = 0; r < w->nruns; r++) {
      const double *b = v + V_PHASE + NRV * r;
      runs++;
      if (isfinite(b[R_COST])) sm->cost_steps += b[R_COST];
      if (b[R_STATE] < 0) {
        if (b[R_STATE] == -2.0) has_broken = 1;
        else if (b[R_STATE] == ES_SWEEP_DRIFTING) {
          has_drift = 1;
          double e = fabs(b[R_RATE] / b[R_MODEL_RATE] - 1);
          if (rel && isfinite(e)) rel[ndrift] = e;
          ndrift += rel && isfinite(e);
          sm->runs_drifting++;
        } else has_free = 1;
        continue;
      }
      has_inter |= b[R_STATE] == (double)ES_STATE_INTERMEDIATE;
      int known = 0;
      for (int c = 0; c < clusters; c++) known |= fabs(es_phase_wrap(b[R_FINAL] - seen[c])) < 0.1;
      if (!known) seen[clusters++] = b[R_FINAL];
    }
    multi += clusters >= 2;
    inter += has_inter;
    nolock += has_free;
    broke += has_broken;
    drift += has_drift;
  }
  double n = sm->computed ? (double)sm->computed : 1.0;
  sm->agree_all = all / n;
  sm->agree_mean = agree / n;
  sm->multistable = multi / n;
  sm->intermediate = inter / n;
  sm->not_locked = nolock / n;
  sm->broke_down = broke / n;
  sm->drifting = drift / n;
  sm->runs_drifting /= runs ? (double)runs : 1.0;
  sm->phase_multistable = pmulti / n;
  if (ndrift) {
    qsort(rel, ndrift, sizeof *rel, cmp_double);
    sm->drift_rel_median = ndrift % 2 ? rel[ndrift / 2] : 0.5 * (rel[ndrift / 2 - 1] + rel[ndrift / 2]);
  }
  free(rel);
}

void es_sweep_summary_values(const es_sweep_summary *sm, int to_file, es_stage_value *v) {
  /* the count is a double attribute, printed as an integer */
  const es_stage_value t[ES_SWEEP_SUMMARY_VALUES] = {
      {"points_computed", to_file ? ES_STAGE_DOUBLE : ES_STAGE_INT, (double)sm->computed, NULL, 0,
       NULL, 0},
      ES_STAGE_D("fraction_agree_all", sm->agree_all),
      ES_STAGE_D("mean_agreement", sm->agree_mean),
      ES_STAGE_D("fraction_multistable_dns", sm->multistable),
      ES_STAGE_D("fraction_intermediate_dns", sm->intermediate),
      ES_STAGE_D("fraction_not_locked", sm->not_locked),
      ES_STAGE_D("fraction_drifting", sm->drifting),
      ES_STAGE_D("fraction_runs_drifting", sm->runs_drifting),
      ES_STAGE_D("drift_rate_rel_error_median", sm->drift_rel_median),
      ES_STAGE_D("fraction_breakdown_dns", sm->broke_down),
      ES_STAGE_D("fraction_multistable_phase", sm->phase_multistable),
      ES_STAGE_D("cost_steps", sm->cost_steps),
      ES_STAGE_D("points_compliance_kernels", sm->points_kernels)};
  memcpy(v, t, sizeof t);
}

/* ---- the result ---------------------------------------------------------------------- */
static es_status column(es_h5 *h, const char *name, const double *values, size_t np, size_t vpp,
                        size_t off, size_t width, int as_int8, const char *units, es_err *err) {
  size_t count = np * width;
  double *buf = malloc(sizeof(double) * (count ? count : 1));
  signed char *b8 = as_int8 ? malloc(count ? count : 1) : NULL;
  if (!buf || (as_int8 && !b8)) {
    free(buf);
    free(b8);
    return es_err_set(err, ES_ENOMEM, "es_sweep_write", "out of memory");
  }
  for (size_t i = 0; i < np; i++)
    for (size_t j = 0; j < width; j++) buf[i * width + j] = values[i * vpp + off + NRV * j];
  size_t dims[2] = {np, width};
  es_status s;
  if (as_int8) {
    for (size_t i = 0; i < count; i++) b8[i] = (signed char)buf[i];
    s = es_h5_write_int8(h, name, b8, width > 1 ? 2 : 1, dims, units, err);
  } else {
    s = es_h5_write_double(h, name, buf, width > 1 ? 2 : 1, dims, units, err);
  }
  free(buf);
  free(b8);
  return s;
}

es_status es_sweep_write(const es_sweep *w, const double *values, es_h5 *h, es_err *err) {
  es_status s = ES_OK;
  char axes[256] = "";
  double shape[ES_SWEEP_AXES];
  for (int a = 0; s == ES_OK && a < w->naxes; a++) {
    const es_sweep_axis *ax = &w->axis[a];
    double *v = malloc(sizeof(double) * (size_t)ax->count);
    if (!v) return es_err_set(err, ES_ENOMEM, "es_sweep_write", "out of memory");
    for (int j = 0; j < ax->count; j++) v[j] = axis_value(ax, j);
    char name[64];
    snprintf(name, sizeof name, "/axes/%s", ax->name);
    size_t dims[1] = {(size_t)ax->count};
    s = es_h5_write_double(h, name, v, 1, dims, kinds[ax->kind].unit, err);
    free(v);
    size_t len = strlen(axes);
    snprintf(axes + len, sizeof axes - len, "%s%s", a ? "," : "", ax->name);
    shape[a] = ax->count;
  }
  size_t dn[1] = {(size_t)w->naxes}, np = w->npoints, vpp = es_sweep_values_per_point(w);
  if (s == ES_OK) s = es_h5_write_double(h, "/grid_shape", shape, 1, dn, "points", err);
  if (s == ES_OK) s = es_h5_attr_text(h, "/", "axes", axes, err);
  if (s == ES_OK)
    s = es_h5_attr_text(h, "/", "point_order", "row-major over the axes, the last fastest", err);
  if (s == ES_OK) s = es_h5_attr_text(h, "/", "method", w->method == ES_SWEEP_DNS ? "dns" : "phase", err);
  if (s == ES_OK) s = column(h, "/dGamma", values, np, vpp, V_DGAMMA, 1, 0, "rad/(1/omega)", err);
  if (s == ES_OK) s = column(h, "/dphi_star", values, np, vpp, V_DPHI_STAR, 1, 0, "rad", err);
  if (s == ES_OK) s = column(h, "/Omega", values, np, vpp, V_OMEGA, 1, 0, "omega", err);
  if (s == ES_OK)
    s = column(h, "/state", values, np, vpp, V_STATE, 1, 1,
               "0 in-phase, 1 anti-phase, 2 intermediate, -2 not computed (overlap or premise)",
               err);
  if (s == ES_OK) s = column(h, "/n_stable", values, np, vpp, V_NSTABLE, 1, 0, "1", err);
  if (s == ES_OK && w->method == ES_SWEEP_DNS) {
    size_t nr[1] = {(size_t)w->nruns};
    s = es_h5_write_double(h, "/dphi0", w->dphi0, 1, nr, "rad", err);
    size_t R = (size_t)w->nruns;
    const struct { const char *name; int off, int8; const char *unit; } runs[] = {
        {"/final_dphi", R_FINAL, 0, "rad"},
        {"/sync_time", R_SYNC, 0, "1/omega"},
        {"/state_dns", R_STATE, 1,
         "state of each run: locked by the criterion (0 in-phase, 1 anti-phase, 2 intermediate), "
         "-3 drifting (a full 2 pi drift, or not locked by tmax), -2 the model broke down on the "
         "way (a cell's poles met, or the run went away), -1 not locked (no criterion)"},
        {"/drift_rate", R_RATE, 0, "rad omega (d dphi/dt at the run's end)"},
        {"/phase_model_rate", R_MODEL_RATE, 0, "rad omega (Gamma at the run's final dphi)"},
        {"/t_end", R_TEND, 0, "1/omega (where the run stopped; tmax is the cap)"},
        {"/cost_steps", R_COST, 0, "RK4 steps the run took (its cost)"},
        {"/lock_slope", R_SLOPE, 0, "omega (measured d rate/d dphi at the run's end)"}};
    for (size_t i = 0; s == ES_OK && i < sizeof runs / sizeof runs[0]; i++)
      s = column(h, runs[i].name, values, np, vpp, V_PHASE + (size_t)runs[i].off, R, runs[i].int8,
                 runs[i].unit, err);
    if (s == ES_OK)
      s = column(h, "/agreement", values, np, vpp, V_PHASE + NRV * R, 1, 0,
                 "fraction of runs locking within 0.1 rad of where the phase model's flow from "
                 "the same dphi0 ends", err);
    es_sweep_summary sm;
    es_sweep_summarize(w, values, &sm);
    es_stage_value at[ES_SWEEP_SUMMARY_VALUES];
    es_sweep_summary_values(&sm, 1, at);
    if (s == ES_OK) s = es_stage_write_values(h, ES_STAGE_VALUES(at), err);
  }
  return s == ES_OK ? ES_OK : es_err_chain(err, "es_sweep_write");
}

/* es_tradeoff: error against cost for every numerical knob (see the header).
 * Γ-based knobs compare max_Δφ |Γ - Γ_ref| / ΔΓ_ref over the paper's scenes
 * A, B, C (dynamic geometry), evaluated on 1024 points of the series. */
#include "es_tradeoff.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "es_cli.h"
#include "es_compliance.h"
#include "es_dns.h"
#include "es_gamma.h"
#include "es_quad.h"
#include "es_greens_fft.h"
#include "es_limitcycle.h"
#include "es_prc.h"
#include "es_statemap.h"
#include "es_params.h"
#include "es_resolution.h"
#include "es_scene.h"
#include "es_stage.h"

#define NSCENES ES_SCENE_COUNT
#define EVAL_POINTS 1024
/* the error measure of every Γ-based knob (gamma_error) */
#define GAMMA_METRIC "max over scenes A, B, C of max |Gamma - Gamma_ref| / dGamma_ref"

/* ---- timing -----------------------------------------------------------------
 * The first call produces the result (and warms caches); then batches of
 * r calls, r chosen so that a batch lasts >= 20 ms, until 7 batches or a
 * budget of 0.5 s per setting; the time is the minimum batch mean (noise
 * from other processes only ever adds time). A call longer than the budget
 * is timed once: at that length interference averages out. */
typedef es_status (*task_fn)(void *ctx, es_err *err);

static es_status timed(task_fn f, void *ctx, double *best, es_err *err) {
  double t0 = es_cli_clock();
  es_status s = f(ctx, err);
  double t1 = es_cli_clock() - t0;
  if (s != ES_OK) return s;
  double b = t1, spent = t1, budget = 0.5;
  long reps = (long)ceil(0.02 / fmax(t1, 1e-7));
  for (int batch = 0; batch < 7 && spent < budget; batch++) {
    t0 = es_cli_clock();
    for (long r = 0; r < reps; r++)
      if ((s = f(ctx, err)) != ES_OK) return s;
    double dt = es_cli_clock() - t0;
    spent += dt;
    b = fmin(b, dt / (double)reps);
  }
  *best = b;
  return ES_OK;
}

/* ---- Γ snapshots ---------------------------------------------------------- */
typedef struct {
  int nm;
  double *re, *im, dGamma;
} snap;

static es_status snap_take(snap *s, const es_gamma_result *r, es_err *err) {
  if (s->nm != r->nmodes) {
    free(s->re);
    free(s->im);
    s->re = malloc(sizeof(double) * (size_t)r->nmodes);
    s->im = malloc(sizeof(double) * (size_t)r->nmodes);
    s->nm = r->nmodes;
    if (!s->re || !s->im) return es_err_set(err, ES_ENOMEM, "es_tradeoff", "out of memory");
  }
  memcpy(s->re, r->gre, sizeof(double) * (size_t)r->nmodes);
  memcpy(s->im, r->gim, sizeof(double) * (size_t)r->nmodes);
  s->dGamma = r->dGamma;
  return ES_OK;
}

static void snap_free(snap *s) {
  free(s->re);
  free(s->im);
  memset(s, 0, sizeof *s);
}

static double snap_eval(const snap *s, double x) {
  es_gamma_result r;
  memset(&r, 0, sizeof r);
  r.nmodes = s->nm;
  r.gre = s->re;
  r.gim = s->im;
  return es_gamma_eval(&r, 0, x, NULL);
}

/* max over the scenes of max_x |Γ - Γref| / ΔΓref */
static double gamma_error(const snap *a, const snap *ref) {
  double worst = 0;
  for (int s = 0; s < NSCENES; s++) {
    double e = 0;
    for (int i = 0; i < EVAL_POINTS; i++) {
      double x = -M_PI + 2 * M_PI * i / EVAL_POINTS;
      e = fmax(e, fabs(snap_eval(&a[s], x) - snap_eval(&ref[s], x)));
    }
    worst = fmax(worst, e / ref[s].dGamma);
  }
  return worst;
}

/* ---- the study's shared state --------------------------------------------------- */
typedef struct {
  const es_params *p;
  es_limitcycle lc;
  es_prc z;
  es_pair scene[NSCENES];
  double k;
  int verbose;
} study;

static void study_scenes(study *S, const es_params *p) {
  /* the paper's scenes A, B, C */
  for (int s = 0; s < NSCENES; s++) {
    es_params_pair(&S->scene[s], p);
    const es_scene *sc = es_scene_get(s);
    es_compliance_pair_set(&S->scene[s], sc->theta1, sc->theta2, sc->d_over_l * p->l);
  }
}

static es_tradeoff_knob *new_knob(es_tradeoff *t, const char *name, const char *family,
                                  const char *label) {
  es_tradeoff_knob *K = &t->knob[t->nknobs++];
  memset(K, 0, sizeof *K);
  snprintf(K->name, sizeof K->name, "%s", name);
  snprintf(K->family, sizeof K->family, "%s", family);
  snprintf(K->label, sizeof K->label, "%s", label);
  K->def = -1;
  return K;
}

static void add_point(es_tradeoff_knob *K, double setting, const char *text, double error,
                      double time, double ops, double aux, int is_default) {
  int i = K->n++;
  K->setting[i] = setting;
  K->is_reference[i] = strstr(text, "(reference)") != NULL;
  snprintf(K->setting_text[i], sizeof K->setting_text[i], "%s", text);
  K->error[i] = error;
  K->time[i] = time;
  K->ops[i] = ops;
  K->aux[i] = aux;
  if (is_default) K->def = i;
}

/* Index of the first point of K at setting, -1 if none: the "why" texts
 * quote measured values of the sweep instead of numbers typed by hand. */
static int point_at(const es_tradeoff_knob *K, double setting) {
  for (int i = 0; i < K->n; i++)
    if (K->setting[i] == setting) return i;
  return -1;
}

/* v[i] of a point found by point_at, NAN when there is none (i < 0). */
static double measured(const double *v, int i) { return i >= 0 ? v[i] : NAN; }

static void fmt_time(char *buf, size_t n, double t);

/* The time of point i of K as text, "?" when there is none (i < 0). */
static void time_at(char *buf, size_t n, const es_tradeoff_knob *K, int i) {
  if (i >= 0) fmt_time(buf, n, K->time[i]);
  else snprintf(buf, n, "?");
}

/* ---- Γ of the three scenes by a chosen coefficient ------------------------------- */
typedef struct {
  study *S;
  es_gamma_workspace *ws;
  snap out[NSCENES];
  int frozen; /* the frozen geometry (the mu knob: large cycles cross the poles) */
} gamma3_ctx;

static es_status gamma3_task(void *vc, es_err *err) {
  gamma3_ctx *c = vc;
  for (int s = 0; s < NSCENES; s++) {
    es_status st = es_gamma_compute(c->ws, &c->S->scene[s], c->S->k,
                                    c->frozen ? ES_GEOMETRY_FROZEN : ES_GEOMETRY_DYNAMIC, 1.0, err);
    if (st == ES_OK) st = snap_take(&c->out[s], es_gamma_workspace_result(c->ws), err);
    if (st != ES_OK) return st;
  }
  return ES_OK;
}

static es_status gamma3_nodal_task(void *vc, es_err *err) {
  gamma3_ctx *c = vc;
  for (int s = 0; s < NSCENES; s++) {
    es_status st = es_gamma_compute_nodal(c->ws, &c->S->scene[s], c->S->k, ES_GEOMETRY_DYNAMIC,
                                          1.0, err);
    if (st == ES_OK) st = snap_take(&c->out[s], es_gamma_workspace_result(c->ws), err);
    if (st != ES_OK) return st;
  }
  return ES_OK;
}

static void gamma3_free(gamma3_ctx *c) {
  for (int s = 0; s < NSCENES; s++) snap_free(&c->out[s]);
  es_gamma_workspace_free(c->ws);
  c->ws = NULL;
}

/* ---- kernel variants inside M ------------------------------------------------------ */
enum { KER_CLOSED = 0, KER_QUAD = 1, KER_FFT = 2 };

typedef struct {
  const es_pair *g;
  int kind;
  double rtol;
  const es_greens_grid *grid;
  /* self-compliances repeat over the Chebyshev nodes: cache them */
  int ncache[2];
  double cx[2][32], cm[2][32];
} kernel_ctx;

static es_status kernel_project(const kernel_ctx *c, double x, double y, const double a[2],
                                const double b[2], double *v, es_err *err) {
  if (c->kind == KER_FFT) {
    *v = es_greens_fft_project(c->grid, x, y, a, b);
    return ES_OK;
  }
  if (c->kind == KER_CLOSED) {
    *v = es_substrate_project(&c->g->medium, x, y, a, b);
    return ES_OK;
  }
  double K[3];
  es_status s = es_substrate_reference(&c->g->medium, x, y, c->rtol, K, err);
  if (s != ES_OK) return s;
  *v = a[0] * (K[0] * b[0] + K[1] * b[1]) + a[1] * (K[1] * b[0] + K[2] * b[1]);
  return ES_OK;
}

static es_status kernel_self(kernel_ctx *c, int cell, double X, double *M, es_err *err) {
  for (int i = 0; i < c->ncache[cell]; i++)
    if (c->cx[cell][i] == X) {
      *M = c->cm[cell][i];
      return ES_OK;
    }
  const double *e = cell == 0 ? c->g->e1 : c->g->e2;
  double L = 2.0 * es_compliance_half_span(c->g, X), k0, kl;
  es_status s = kernel_project(c, 0, 0, e, e, &k0, err);
  if (s == ES_OK) s = kernel_project(c, L * e[0], L * e[1], e, e, &kl, err);
  if (s != ES_OK) return s;
  *M = 2 * (k0 - kl);
  if (c->ncache[cell] < 32) {
    c->cx[cell][c->ncache[cell]] = X;
    c->cm[cell][c->ncache[cell]++] = *M;
  }
  return ES_OK;
}

static es_status kernel_coefficient(void *vc, double X1, double X2, double *m, es_err *err) {
  kernel_ctx *c = vc;
  const es_pair *g = c->g;
  double M11, M22, M12 = 0;
  es_status s = kernel_self(c, 0, X1, &M11, err);
  if (s == ES_OK) s = kernel_self(c, 1, X2, &M22, err);
  double x[4], y[4], w[4];
  es_compliance_cross_points(g, X1, X2, x, y, w);
  for (int q = 0; q < 4 && s == ES_OK; q++) {
    double v;
    s = kernel_project(c, x[q], y[q], g->e1, g->e2, &v, err);
    M12 += w[q] * v;
  }
  if (s != ES_OK) return s;
  double det = M11 * M22 - M12 * M12;
  if (!(det > 0))
    return es_err_set(err, ES_EFAIL, "es_tradeoff_kernel", "compliance not positive definite");
  *m = -M12 / det;
  return ES_OK;
}

typedef struct {
  study *S;
  es_gamma_workspace *ws;
  int kind;
  double rtol, L;
  int N;
  snap out[NSCENES];
} kernel3_ctx;

static es_status kernel3_task(void *vc, es_err *err) {
  kernel3_ctx *c = vc;
  es_greens_grid *grid = NULL;
  es_status s = ES_OK;
  if (c->kind == KER_FFT) s = es_greens_fft_alloc(&grid, &c->S->scene[0].medium, c->L, c->N, err);
  for (int sc = 0; sc < NSCENES && s == ES_OK; sc++) {
    kernel_ctx kc;
    memset(&kc, 0, sizeof kc);
    kc.g = &c->S->scene[sc];
    kc.kind = c->kind;
    kc.rtol = c->rtol;
    kc.grid = grid;
    s = es_gamma_compute_custom(c->ws, kc.g, kernel_coefficient, &kc, c->S->k,
                                ES_GEOMETRY_DYNAMIC, 1.0, err);
    if (s == ES_OK) s = snap_take(&c->out[sc], es_gamma_workspace_result(c->ws), err);
  }
  es_greens_fft_free(grid);
  return s;
}

static es_status knobs_kernel(study *S, es_tradeoff *t, es_err *err) {
  const es_params *p = S->p;
  kernel3_ctx ref = {.S = S, .kind = KER_QUAD, .rtol = 1e-13};
  es_status s = es_gamma_workspace_alloc(&ref.ws, &S->lc, &S->z, p->cheb, err);
  double tref = 0;
  if (s == ES_OK) s = timed(kernel3_task, &ref, &tref, err);
  es_tradeoff_knob *Kc = new_knob(t, "kernel_closed", "kernel", "kernel: closed form");
  es_tradeoff_knob *Kq = new_knob(t, "kernel_quadrature", "kernel", "kernel: quadrature");
  es_tradeoff_knob *Kf = new_knob(t, "kernel_fft", "kernel", "kernel: FFT grid");
  const char *refs = "Gamma with the kernel by adaptive 2-D quadrature (GSL QAG, rtol 1e-13)";
  es_tradeoff_knob *all[3] = {Kc, Kq, Kf};
  for (int i = 0; i < 3; i++) {
    snprintf(all[i]->metric, sizeof all[i]->metric, "%s", GAMMA_METRIC);
    snprintf(all[i]->reference, sizeof all[i]->reference, "%s", refs);
    snprintf(all[i]->cost, sizeof all[i]->cost,
             "Gamma of the three scenes (dynamic geometry, degree %d, n = %d)%s", p->cheb, p->n,
             i == 2 ? ", FFT grid set-up included" : "");
    snprintf(all[i]->ops_unit, sizeof all[i]->ops_unit, "%s",
             i == 2 ? "grid points N^2" : "kernel evaluations");
  }
  snprintf(Kc->setting_name, sizeof Kc->setting_name, "closed form (scaled Bessel)");
  snprintf(Kq->setting_name, sizeof Kq->setting_name, "quadrature rtol");
  snprintf(Kf->setting_name, sizeof Kf->setting_name, "box L [um], spacing h [um]");
  /* kernel calls per Γ: (p+1)² cross sums of 4, self values cached */
  double q = p->cheb + 1, calls = NSCENES * (q * q * 4 + 4 * q);
  if (s == ES_OK) {
    gamma3_ctx c = {.S = S};
    double tc = 0;
    s = es_gamma_workspace_alloc(&c.ws, &S->lc, &S->z, p->cheb, err);
    if (s == ES_OK) s = timed(gamma3_task, &c, &tc, err);
    if (s == ES_OK) add_point(Kc, 0, "closed form", gamma_error(c.out, ref.out), tc, calls, NAN, 1);
    gamma3_free(&c);
  }
  const double rt[2] = {1e-4, 1e-8};
  for (int i = 0; i < 2 && s == ES_OK; i++) {
    kernel3_ctx c = {.S = S, .kind = KER_QUAD, .rtol = rt[i]};
    double tq = 0;
    s = es_gamma_workspace_alloc(&c.ws, &S->lc, &S->z, p->cheb, err);
    if (s == ES_OK) s = timed(kernel3_task, &c, &tq, err);
    char txt[40];
    snprintf(txt, sizeof txt, "rtol %g", rt[i]);
    if (s == ES_OK) add_point(Kq, rt[i], txt, gamma_error(c.out, ref.out), tq, calls, NAN, 0);
    for (int sc = 0; sc < NSCENES; sc++) snap_free(&c.out[sc]);
    es_gamma_workspace_free(c.ws);
  }
  /* the reference's own cost, for the table (error 0 by definition) */
  if (s == ES_OK) add_point(Kq, 1e-13, "rtol 1e-13 (reference)", 0.0, tref, calls, NAN, 0);
  const double Ls[5] = {256, 512, 1024, 2048, 2048};
  const int Ns[5] = {128, 256, 512, 1024, 2048};
  for (int i = 0; i < 5 && s == ES_OK; i++) {
    kernel3_ctx c = {.S = S, .kind = KER_FFT, .L = Ls[i], .N = Ns[i]};
    double tf = 0;
    s = es_gamma_workspace_alloc(&c.ws, &S->lc, &S->z, p->cheb, err);
    if (s == ES_OK) s = timed(kernel3_task, &c, &tf, err);
    char txt[40];
    snprintf(txt, sizeof txt, "L %g, h %g", Ls[i], Ls[i] / Ns[i]);
    if (s == ES_OK)
      add_point(Kf, Ls[i], txt, gamma_error(c.out, ref.out), tf, (double)Ns[i] * Ns[i],
                Ls[i] / Ns[i], 0);
    for (int sc = 0; sc < NSCENES; sc++) snap_free(&c.out[sc]);
    es_gamma_workspace_free(c.ws);
  }
  snprintf(Kf->aux_name, sizeof Kf->aux_name, "grid spacing h [um]");
  for (int sc = 0; sc < NSCENES; sc++) snap_free(&ref.out[sc]);
  es_gamma_workspace_free(ref.ws);
  {
    /* measured: the closed form against the reference and the L = 2048 um,
     * h = 2 um grid */
    int ic = Kc->n > 0 ? 0 : -1, iq = point_at(Kq, 1e-13), iff = point_at(Kf, 2048);
    double tc = measured(Kc->time, ic);
    char tf[32];
    time_at(tf, sizeof tf, Kf, iff);
    snprintf(Kc->why, sizeof Kc->why,
             "The closed form (scaled Bessel functions from tables) is exact up to rounding: it "
             "matches the quadrature reference to rounding at ~1/%.0f of its cost. Quadrature's "
             "tolerance buys nothing (GSL's Gauss-Kronrod meets any tolerance at its first "
             "subdivision), and the periodic FFT grid of traction-force microscopy converges only "
             "like L^-3 in the compliance (its c/L offset cancels in the four-term sums, the images "
             "do not): %.2g at L = 2048 um already costs %s, %.0fx the closed form.",
             measured(Kq->time, iq) / tc, measured(Kf->error, iff), tf,
             measured(Kf->time, iff) / tc);
  }
  snprintf(Kq->why, sizeof Kq->why, "Independent check only (tests, bin/greens).");
  snprintf(Kf->why, sizeof Kf->why,
           "For comparison with traction-force-microscopy practice; not used by the stages.");
  return s;
}

/* ---- far-field switch -----------------------------------------------------------
 * Reference: the four-term sum in quadruple precision (es_quad_cross): even at
 * d/l = 1e4 the cancellation of (d/l)² leaves ~25 correct digits. */

#define SW_ND 25
#define SW_NA 4
#define SW_NX 2
#define SW_NPTS (SW_ND * SW_NA * SW_NX)

typedef struct {
  es_pair g[SW_NPTS];
  double X1[SW_NPTS], X2[SW_NPTS], ref[SW_NPTS], val[SW_NPTS];
} switch_ctx;

static es_status switch_task(void *vc, es_err *err) {
  (void)err;
  switch_ctx *c = vc;
  for (int i = 0; i < SW_NPTS; i++) c->val[i] = es_compliance_cross(&c->g[i], c->X1[i], c->X2[i]);
  return ES_OK;
}

static es_status knob_far_switch(study *S, es_tradeoff *t, es_err *err) {
  const es_params *p = S->p;
  switch_ctx *c = malloc(sizeof *c);
  if (!c) return es_err_set(err, ES_ENOMEM, "es_tradeoff", "out of memory");
  static const double ang[SW_NA][2] = {{M_PI / 2, M_PI / 2}, {0, 0}, {M_PI / 2, 0}, {0.37, 2.21}};
  int i = 0;
  for (int a = 0; a < SW_ND; a++) {
    double dl = 2.0 * pow(5e3, (double)a / (SW_ND - 1)); /* d/l from 2 to 1e4 */
    for (int o = 0; o < SW_NA; o++)
      for (int x = 0; x < SW_NX; x++, i++) {
        es_params_pair(&c->g[i], p);
        es_compliance_pair_set(&c->g[i], ang[o][0], ang[o][1], dl * p->l);
        c->X1[i] = x ? 1.25 : 0;
        c->X2[i] = x ? -1.25 : 0;
        c->ref[i] = es_quad_cross(&c->g[i], c->X1[i], c->X2[i]);
      }
  }
  es_tradeoff_knob *K = new_knob(t, "far_switch", "far_switch", "far-field switch");
  snprintf(K->setting_name, sizeof K->setting_name, "switch d/l (direct sum below)");
  snprintf(K->metric, sizeof K->metric,
           "max relative error of M12 over d/l = 2 ... 1e4 (25 log-spaced), orientations A, B, "
           "C and (0.37, 2.21), X = 0 and (1.25, -1.25) um");
  snprintf(K->reference, sizeof K->reference,
           "the four-term sum in quadruple precision (__float128)");
  snprintf(K->cost, sizeof K->cost, "one M12, averaged over the same d/l grid");
  snprintf(K->ops_unit, sizeof K->ops_unit, "kernel evaluations per M12 (mean)");
  const double sw[] = {2, 3, 4, 5, 6, 8, 12, 20, 50, 200, 1e3, 1e5};
  es_status s = ES_OK;
  for (size_t w = 0; w < sizeof sw / sizeof sw[0] && s == ES_OK; w++) {
    double nfar = 0;
    for (int q = 0; q < SW_NPTS; q++) {
      c->g[q].far_switch = sw[w];
      nfar += es_compliance_uses_far(&c->g[q]);
    }
    double tt = 0;
    s = timed(switch_task, c, &tt, err);
    double e = 0;
    for (int q = 0; q < SW_NPTS; q++) e = fmax(e, fabs(c->val[q] - c->ref[q]) / fabs(c->ref[q]));
    char txt[40];
    snprintf(txt, sizeof txt, sw[w] >= 1e5 ? "never (direct only)" : "d/l >= %g", sw[w]);
    /* far path: 12 x 12 Gauss-Legendre nodes of the second derivative */
    double ops = (nfar * 144 + (SW_NPTS - nfar) * 4) / SW_NPTS;
    if (s == ES_OK) add_point(K, sw[w], txt, e, tt / SW_NPTS, ops, NAN, sw[w] == p->far_switch);
  }
  {
    /* measured: far path everywhere (switch 2) against the direct sum only */
    int ifar = point_at(K, 2), idir = point_at(K, 1e5);
    char tfar[32], tdir[32];
    time_at(tfar, sizeof tfar, K, ifar);
    time_at(tdir, sizeof tdir, K, idir);
    snprintf(K->why, sizeof K->why,
             "Below the switch the four-term sum loses ~2 log10(d/l) digits to cancellation; the "
             "far path (12x12 Gauss-Legendre over the mixed second derivative) is exact to %.2g "
             "from d/l = 2 on but costs %.3gx a direct M12 (%s against %s). d/l = %g keeps the "
             "direct sum's loss (~(d/l)^2 eps) at the far path's floor; every map and scene of the "
             "paper (d/l <= 6) stays on the cheap direct path.",
             measured(K->error, ifar), measured(K->time, ifar) / measured(K->time, idir), tfar,
             tdir, p->far_switch);
  }
  free(c);
  return s;
}

/* ---- limit cycle tolerance and phase grid ------------------------------------------ */
typedef struct {
  double mu, rtol;
  int n;
  es_limitcycle lc;
  es_prc z;
} cycle_ctx;

static void cycle_free(cycle_ctx *c) {
  es_prc_free(&c->z);
  es_limitcycle_free(&c->lc);
}

static es_status cycle_task(void *vc, es_err *err) {
  cycle_ctx *c = vc;
  cycle_free(c);
  es_status s = es_limitcycle_compute(&c->lc, c->mu, c->n, c->rtol, NULL, NULL, err);
  if (s == ES_OK) s = es_prc_adjoint(&c->lc, c->rtol, &c->z, err);
  return s;
}

static es_status gamma3_for(study *S, const es_limitcycle *lc, const es_prc *z, int cheb,
                            int nodal, gamma3_ctx *c, double *time, es_err *err) {
  memset(c, 0, sizeof *c);
  c->S = S;
  es_status s = es_gamma_workspace_alloc(&c->ws, lc, z, cheb, err);
  if (s != ES_OK) return s;
  if (time) return timed(nodal ? gamma3_nodal_task : gamma3_task, c, time, err);
  return nodal ? gamma3_nodal_task(c, err) : gamma3_task(c, err);
}

/* The cycle and Z of c, then Γ of the three scenes on them at degree cheb
 * (timed into *time unless NULL). */
static es_status cycle_gamma(study *S, cycle_ctx *c, int cheb, gamma3_ctx *g, double *time,
                             es_err *err) {
  es_status s = cycle_task(c, err);
  if (s == ES_OK) s = gamma3_for(S, &c->lc, &c->z, cheb, 0, g, time, err);
  return s;
}

/* Frees n cycles and, when they were all computed (ok), their Γ. */
static void cycles_free(cycle_ctx *c, gamma3_ctx *g, int n, int ok) {
  for (int m = 0; m < n; m++) {
    if (ok) gamma3_free(&g[m]);
    cycle_free(&c[m]);
  }
}

#define T0_MU1 6.6632868593231301897

static es_status knob_rtol(study *S, es_tradeoff *t, es_err *err) {
  const es_params *p = S->p;
  cycle_ctx rc = {.mu = p->mu, .rtol = 1e-15, .n = p->n};
  gamma3_ctx ref;
  es_status s = cycle_gamma(S, &rc, p->cheb, &ref, NULL, err);
  es_tradeoff_knob *K = new_knob(t, "rtol", "rtol", "limit cycle + PRC tolerance");
  snprintf(K->setting_name, sizeof K->setting_name, "integrator rtol (--rtol)");
  snprintf(K->metric, sizeof K->metric, "%s", GAMMA_METRIC);
  snprintf(K->reference, sizeof K->reference, "cycle and Z at rtol 1e-15 (the smallest allowed)");
  snprintf(K->cost, sizeof K->cost, "limit cycle (Newton shooting) + adjoint PRC, n = %d", p->n);
  snprintf(K->aux_name, sizeof K->aux_name, "relative error of T0 (exact van der Pol value%s)",
           p->mu == 1 ? "" : ", mu = 1 only");
  const double rt[] = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14};
  for (size_t i = 0; i < sizeof rt / sizeof rt[0] && s == ES_OK; i++) {
    cycle_ctx c = {.mu = p->mu, .rtol = rt[i], .n = p->n};
    double tc = 0;
    gamma3_ctx g;
    s = timed(cycle_task, &c, &tc, err);
    if (s == ES_OK) s = gamma3_for(S, &c.lc, &c.z, p->cheb, 0, &g, NULL, err);
    char txt[40];
    snprintf(txt, sizeof txt, "%g", rt[i]);
    double t0e = p->mu == 1 ? fabs(c.lc.T0 - T0_MU1) / T0_MU1 : NAN;
    if (s == ES_OK)
      add_point(K, rt[i], txt, gamma_error(g.out, ref.out), tc, NAN, t0e, rt[i] == p->rtol);
    cycles_free(&c, &g, 1, s == ES_OK);
  }
  cycles_free(&rc, &ref, 1, s == ES_OK);
  {
    double tmax = 0;
    for (int i = 0; i < K->n; i++) tmax = fmax(tmax, K->time[i]);
    char ts[32];
    fmt_time(ts, sizeof ts, tmax);
    snprintf(K->why, sizeof K->why,
             "The whole cycle + PRC costs at most %s at any tolerance of the sweep, so the "
             "default takes the error down to %.2g of dGamma for a cost no stage notices; "
             "tighter settings only chase rounding.",
             ts, measured(K->error, K->def));
  }
  return s;
}

static es_status knob_n(study *S, es_tradeoff *t, es_err *err) {
  const es_params *p = S->p;
  /* at the default μ, and the same at μ = 3 (aux): how much margin the default leaves */
  const double mus[2] = {p->mu, 3.0};
  cycle_ctx rc[2];
  gamma3_ctx ref[2];
  es_status s = ES_OK;
  for (int m = 0; m < 2; m++) {
    rc[m] = (cycle_ctx){.mu = mus[m], .rtol = p->rtol, .n = 2048};
    if (s == ES_OK) s = cycle_gamma(S, &rc[m], p->cheb, &ref[m], NULL, err);
  }
  es_tradeoff_knob *K = new_knob(t, "n", "n", "phase grid n");
  snprintf(K->setting_name, sizeof K->setting_name, "phase grid points n (-n)");
  snprintf(K->metric, sizeof K->metric, "%s", GAMMA_METRIC);
  snprintf(K->reference, sizeof K->reference, "n = 2048");
  snprintf(K->cost, sizeof K->cost, "one Gamma (one state-map cell), degree %d", p->cheb);
  snprintf(K->ops_unit, sizeof K->ops_unit, "complex products per Gamma, 2 (p+1)^2 (n/2+1)");
  snprintf(K->aux_name, sizeof K->aux_name, "the same error at mu = 3");
  const int ns[] = {16, 24, 32, 48, 64, 96, 128, 192, 256, 512};
  double q = p->cheb + 1;
  for (size_t i = 0; i < sizeof ns / sizeof ns[0] && s == ES_OK; i++) {
    cycle_ctx c[2];
    gamma3_ctx g[2];
    double tg = 0; /* at the default μ */
    for (int m = 0; m < 2; m++) {
      c[m] = (cycle_ctx){.mu = mus[m], .rtol = p->rtol, .n = ns[i]};
      if (s == ES_OK) s = cycle_gamma(S, &c[m], p->cheb, &g[m], m ? NULL : &tg, err);
    }
    char txt[40];
    snprintf(txt, sizeof txt, "%d", ns[i]);
    if (s == ES_OK)
      add_point(K, ns[i], txt, gamma_error(g[0].out, ref[0].out), tg / NSCENES,
                2 * q * q * (ns[i] / 2 + 1), gamma_error(g[1].out, ref[1].out), ns[i] == p->n);
    cycles_free(c, g, 2, s == ES_OK);
  }
  cycles_free(rc, ref, 2, s == ES_OK);
  {
    int i96 = point_at(K, 96), i128 = point_at(K, 128);
    snprintf(K->why, sizeof K->why,
             "Gamma converges spectrally in n (the cycle is analytic). At mu = %g, n = 96 errs "
             "%.2g, at the rounding floor, for %.2g of the operations of n = 128 (a cell costs "
             "~(p+1)^2 (n/2+1) complex products), so by this measure alone 128 is not on the "
             "front. It is kept as the margin for sharper cycles: at mu = 3 (aux) n = 96 errs "
             "%.2g and 128 %.2g (outside this study, at mu = 5: 128 errs ~7e-9, 192 ~3e-12)",
             p->mu, measured(K->error, i96), measured(K->ops, i96) / measured(K->ops, i128),
             measured(K->aux, i96), measured(K->aux, i128));
  }
  return s;
}

/* The default resolution across mu: the grid --accuracy chooses (es_resolution)
 * against a grid 4 times finer (at most 32768), frozen geometry. */
static es_status knob_mu(study *S, es_tradeoff *t, es_err *err) {
  const es_params *p = S->p;
  const double mus[] = {0.01, 0.1, 1, 10, 30, 100};
  const double accuracy = 1e-8;
  es_tradeoff_knob *K = new_knob(t, "mu", "mu", "resolution across mu (defaults)");
  snprintf(K->setting_name, sizeof K->setting_name, "mu (n chosen by --accuracy %g)", accuracy);
  snprintf(K->metric, sizeof K->metric, "%s, frozen geometry", GAMMA_METRIC);
  snprintf(K->reference, sizeof K->reference, "the same mu on a grid 4n (at most 32768)");
  snprintf(K->cost, sizeof K->cost, "one Gamma at the chosen n, degree %d", p->cheb);
  snprintf(K->ops_unit, sizeof K->ops_unit, "phase grid points n chosen");
  snprintf(K->aux_name, sizeof K->aux_name, "the a-posteriori error estimate that chose n");
  es_status s = ES_OK;
  for (size_t i = 0; i < sizeof mus / sizeof mus[0] && s == ES_OK; i++) {
    cycle_ctx ch = {.mu = mus[i], .rtol = p->rtol}; /* n chosen here */
    double est = NAN, tg = 0;
    s = es_resolution_choose_cycle(mus[i], p->n, p->rtol, accuracy, 1, &ch.lc, &ch.z, &est, err);
    int n = ch.lc.n, nref = 4 * n > 32768 ? 32768 : 4 * n;
    cycle_ctx rc = {.mu = mus[i], .rtol = p->rtol, .n = nref};
    gamma3_ctx g = {0}, ref = {0};
    g.frozen = ref.frozen = 1;
    if (s == ES_OK) s = cycle_task(&rc, err);
    if (s == ES_OK) {
      g.S = ref.S = S;
      s = es_gamma_workspace_alloc(&g.ws, &ch.lc, &ch.z, p->cheb, err);
      if (s == ES_OK) s = timed(gamma3_task, &g, &tg, err);
      if (s == ES_OK) s = es_gamma_workspace_alloc(&ref.ws, &rc.lc, &rc.z, p->cheb, err);
      if (s == ES_OK) s = gamma3_task(&ref, err);
    }
    char txt[48];
    snprintf(txt, sizeof txt, "mu = %g (n = %d)", mus[i], n);
    if (s == ES_OK) add_point(K, mus[i], txt, gamma_error(g.out, ref.out), tg / NSCENES, n, est,
                              mus[i] == p->mu);
    gamma3_free(&g);
    gamma3_free(&ref);
    cycle_free(&rc);
    cycle_free(&ch);
  }
  snprintf(K->why, sizeof K->why,
           "Relaxation oscillations sharpen with mu, and a fixed grid fails silently; the grid "
           "grows until the spectral tail of x, y, Zx, Zy is below --accuracy, so the error stays "
           "near or below it at every mu at a cost that follows n");
  return s;
}

static es_status knob_cheb(study *S, es_tradeoff *t, es_err *err) {
  const es_params *p = S->p;
  gamma3_ctx ref;
  double tnodal = 0;
  es_status s = gamma3_for(S, &S->lc, &S->z, p->cheb, 1, &ref, &tnodal, err);
  es_tradeoff_knob *K = new_knob(t, "cheb", "cheb", "Chebyshev degree (dynamic geometry)");
  snprintf(K->setting_name, sizeof K->setting_name, "degree p (--cheb)");
  snprintf(K->metric, sizeof K->metric, "%s", GAMMA_METRIC);
  snprintf(K->reference, sizeof K->reference,
           "direct nodal sums over all n^2 node pairs (es_gamma_compute_nodal), n = %d", p->n);
  snprintf(K->cost, sizeof K->cost, "one Gamma (one state-map cell), n = %d", p->n);
  snprintf(K->ops_unit, sizeof K->ops_unit, "compliance evaluations (p+1)^2 per Gamma");
  const int ps[] = {1, 2, 3, 4, 5, 6, 8, 10, 12, 16};
  for (size_t i = 0; i < sizeof ps / sizeof ps[0] && s == ES_OK; i++) {
    gamma3_ctx g;
    double tg = 0;
    s = gamma3_for(S, &S->lc, &S->z, ps[i], 0, &g, &tg, err);
    char txt[40];
    snprintf(txt, sizeof txt, "%d", ps[i]);
    if (s == ES_OK)
      add_point(K, ps[i], txt, gamma_error(g.out, ref.out), tg / NSCENES,
                (double)(ps[i] + 1) * (ps[i] + 1), NAN, ps[i] == p->cheb);
    if (s == ES_OK) gamma3_free(&g);
  }
  if (s == ES_OK) {
    add_point(K, 0, "nodal (reference)", 0.0, tnodal / NSCENES, (double)p->n * p->n, NAN, 0);
    gamma3_free(&ref);
  }
  {
    int i5 = point_at(K, 5), i6 = point_at(K, 6);
    double tdef = measured(K->time, K->def), ratio = tnodal / NSCENES / tdef;
    double e5 = measured(K->error, i5), e6 = measured(K->error, i6);
    double t5 = measured(K->time, i5) / tdef, t6 = measured(K->time, i6) / tdef;
    snprintf(K->why, sizeof K->why,
             "m(X1, X2) is smooth over the cycle's small range of X (|X| <= %.3g um << l), so "
             "its Chebyshev expansion converges geometrically (about a digit per degree): the "
             "default is the lowest degree that reaches the rounding level of the nodal "
             "reference, at ~1/%.0f of its cost. Degree 5 or 6 gives %.2g or %.2g at %.2g or "
             "%.2g of the default's time; the default buys Gamma exact to rounding for a map of "
             "well under a second.",
             S->lc.x_max, ratio, e5, e6, t5, t6);
  }
  return s;
}

/* ---- direct simulation -------------------------------------------------------------- */
typedef struct {
  es_dns_config c;
  const es_limitcycle *lc;
  es_dns_result r;
} dns_ctx;

static es_status dns_task(void *vc, es_err *err) {
  dns_ctx *d = vc;
  es_dns_result_free(&d->r);
  return es_dns_run(&d->c, d->lc, &d->r, err);
}

static double dns_error(const es_dns_result *a, const es_dns_result *ref);

/* One point of a DNS knob: d run (timed) against ref, the period error as
 * aux; text from fmt with the setting. */
static es_status dns_point(es_tradeoff_knob *K, dns_ctx *d, const dns_ctx *ref, const char *fmt,
                           double setting, int is_default, es_err *err) {
  double tt = 0;
  es_status s = timed(dns_task, d, &tt, err);
  char txt[40];
  snprintf(txt, sizeof txt, fmt, setting);
  if (s == ES_OK)
    add_point(K, setting, txt, dns_error(&d->r, &ref->r), tt, (double)d->r.steps,
              fabs(d->r.period - ref->r.period) / ref->r.period, is_default);
  es_dns_result_free(&d->r);
  return s;
}

static double dns_error(const es_dns_result *a, const es_dns_result *ref) {
  size_t n = a->nbeats < ref->nbeats ? a->nbeats : ref->nbeats;
  double e = 0;
  for (size_t i = 0; i < n; i++) e = fmax(e, fabs(es_phase_wrap(a->dphi[i] - ref->dphi[i])));
  /* a lost or extra beat is a phase error of a whole beat */
  if (a->nbeats != ref->nbeats) e = fmax(e, 2 * M_PI);
  return e;
}

#define DNS_TMAX 4000.0
#define DNS_DPHI0 1.0

static es_status knobs_dns(study *S, es_tradeoff *t, es_err *err) {
  const es_params *p = S->p;
  es_dns_config base = {.sys = {.pair = &S->scene[1], .mu = S->lc.mu, .k = S->k, .scale = 1.0,
                        .geometry = ES_GEOMETRY_DYNAMIC}, .method = ES_DNS_ADAPTIVE, .dt = p->dt,
                        .rtol = 1e-13, .tmax = DNS_TMAX, .dphi0 = DNS_DPHI0};
  dns_ctx ref = {.c = base, .lc = &S->lc};
  double tref = 0;
  es_status s = timed(dns_task, &ref, &tref, err);
  es_tradeoff_knob *Kr = new_knob(t, "dns_rk4", "dns", "DNS: RK4 step");
  es_tradeoff_knob *Ka = new_knob(t, "dns_adaptive", "dns", "DNS: adaptive rk8pd");
  es_tradeoff_knob *all[2] = {Kr, Ka};
  for (int i = 0; i < 2; i++) {
    snprintf(all[i]->metric, sizeof all[i]->metric,
             "max over beats of |dphi_k - dphi_k,ref| [rad], scene B, dphi0 = %g, t <= %g",
             DNS_DPHI0, DNS_TMAX);
    snprintf(all[i]->reference, sizeof all[i]->reference,
             "adaptive rk8pd at rtol 1e-13 (the tightest the dns stage allows)");
    snprintf(all[i]->cost, sizeof all[i]->cost, "one run of %g time units (~%.0f beats)", DNS_TMAX,
             DNS_TMAX / S->lc.T0);
    snprintf(all[i]->ops_unit, sizeof all[i]->ops_unit, "integrator steps");
    snprintf(all[i]->aux_name, sizeof all[i]->aux_name, "relative error of the period T");
  }
  snprintf(Kr->setting_name, sizeof Kr->setting_name, "time step dt (--dt)");
  snprintf(Ka->setting_name, sizeof Ka->setting_name, "tolerance rtol (--rtol)");
  const double dts[] = {0.4, 0.2, 0.1, 0.05, 0.025, 0.0125};
  for (size_t i = 0; i < sizeof dts / sizeof dts[0] && s == ES_OK; i++) {
    dns_ctx d = {.c = base, .lc = &S->lc};
    d.c.method = ES_DNS_RK4;
    d.c.dt = dts[i];
    s = dns_point(Kr, &d, &ref, "dt %g", dts[i], dts[i] == p->dt, err);
  }
  const double rts[] = {1e-4, 1e-6, 1e-8, 1e-10, 1e-12};
  for (size_t i = 0; i < sizeof rts / sizeof rts[0] && s == ES_OK; i++) {
    dns_ctx d = {.c = base, .lc = &S->lc};
    d.c.rtol = rts[i];
    s = dns_point(Ka, &d, &ref, "rtol %g", rts[i], 0, err);
  }
  if (s == ES_OK) add_point(Ka, 1e-13, "rtol 1e-13 (reference)", 0.0, tref, (double)ref.r.steps, 0, 0);
  es_dns_result_free(&ref.r);
  {
    /* measured: the default step against the adaptive run at rtol 1e-6 */
    int ia = point_at(Ka, 1e-6), ir = Kr->def;
    double er = measured(Kr->error, ir), aux = measured(Kr->aux, ir);
    double ea = measured(Ka->error, ia);
    double ratio = measured(Ka->time, ia) / measured(Kr->time, ir);
    snprintf(Kr->why, sizeof Kr->why,
             "The paper's RK4 step dt = %g (~%.0f steps a period). Its O(dt^4) error is mostly a "
             "period error common to both cells (%.2g of T, ~%.1g rad of each cell's phase "
             "over the run, aux), which the phase difference does not see: it errs %.2g rad, "
             "%s the adaptive integrator at its nearest cost (rtol 1e-6: %.2g rad, ~%.2gx "
             "the time). Halving dt doubles the cost for a 16x smaller error, not needed for "
             "phases read to 0.1 rad.",
             p->dt, S->lc.T0 / p->dt, aux, aux * 2 * M_PI * DNS_TMAX / S->lc.T0, er,
             er < ea ? "better than" : "no better than", ea, ratio);
  }
  snprintf(Ka->why, sizeof Ka->why,
           "Available as --method adaptive (rtol = --rtol, 1e-12 by default, floored at 1e-13): "
           "for references and stiff cases.");
  /* how M is evaluated: the kernels, or the interpolants, each at the default step */
  es_tradeoff_knob *Kc = new_knob(t, "dns_compliance", "dns_m", "DNS: M from kernels or interpolants");
  snprintf(Kc->metric, sizeof Kc->metric,
           "max over beats of |dphi_k - dphi_k,ref| [rad], scene B, dphi0 = %g, t <= %g",
           DNS_DPHI0, DNS_TMAX);
  snprintf(Kc->reference, sizeof Kc->reference, "RK4 at dt = %g with the kernels", p->dt);
  snprintf(Kc->cost, sizeof Kc->cost, "one run of %g time units", DNS_TMAX);
  snprintf(Kc->ops_unit, sizeof Kc->ops_unit, "integrator steps");
  snprintf(Kc->aux_name, sizeof Kc->aux_name, "measured relative error of the interpolants of M");
  snprintf(Kc->setting_name, sizeof Kc->setting_name,
           "--compliance: 0 exact (kernels), 1 chebyshev");
  dns_ctx kr = {.c = base, .lc = &S->lc};
  kr.c.method = ES_DNS_RK4;
  if (s == ES_OK) s = dns_task(&kr, err);
  for (int m = 0; m < 2 && s == ES_OK; m++) {
    dns_ctx d = {.c = kr.c, .lc = &S->lc};
    d.c.compliance = m ? ES_DNS_M_CHEBYSHEV : ES_DNS_M_EXACT;
    double tt = 0;
    s = timed(dns_task, &d, &tt, err);
    if (s == ES_OK)
      add_point(Kc, m, m ? "chebyshev" : "exact (reference)", dns_error(&d.r, &kr.r), tt,
                (double)d.r.steps, d.r.cheb_error, m == 0);
    es_dns_result_free(&d.r);
  }
  es_dns_result_free(&kr.r);
  if (s == ES_OK) {
    int ic = point_at(Kc, 1), ie = Kc->def;
    snprintf(Kc->why, sizeof Kc->why,
             "The interpolants (degree 8 in each variable for 1e-12) reproduce M to %.2g and "
             "the phases to %.2g rad, at %.2gx the time of the kernels: the batched kernels "
             "cost about what a degree-8 tensor series does, so the paper's exact evaluation "
             "stays the default.",
             measured(Kc->aux, ic), measured(Kc->error, ic),
             measured(Kc->time, ic) / measured(Kc->time, ie));
  }
  return s;
}

/* ---- state-map grid ---------------------------------------------------------------- */
typedef struct {
  const es_params *p;
  const es_limitcycle *lc;
  const es_prc *z;
  double d;
  int n1, n2;
  es_statemap m;
} map_ctx;

static es_status map_task(void *vc, es_err *err) {
  map_ctx *c = vc;
  es_statemap_free(&c->m);
  es_statemap_config cfg;
  es_status s = es_stage_statemap_config(c->p, &cfg, err);
  if (s != ES_OK) return s;
  return es_statemap_compute(&cfg, c->lc, c->z, c->d, c->n1, c->n2, NULL, NULL, &c->m, err);
}

/* Fraction of the reference cells whose state differs from that of the
 * nearest cell of the coarse map (nearest-neighbour reconstruction). */
static double misclassified(const es_statemap *a, const es_statemap *ref) {
  long bad = 0;
  for (int i = 0; i < ref->n1; i++) {
    int ia = (int)lround(ref->theta1[i] / (0.5 * M_PI) * (a->n1 - 1));
    for (int j = 0; j < ref->n2; j++) {
      int ja = (int)lround(ref->theta2[j] / M_PI * (a->n2 - 1));
      bad += a->state[(size_t)ia * a->n2 + ja] != ref->state[(size_t)i * ref->n2 + j];
    }
  }
  return (double)bad / ((double)ref->n1 * ref->n2);
}

static es_status knob_statemap(study *S, es_tradeoff *t, es_err *err) {
  const es_params *p = S->p;
  double d = 2.5 * p->l;
  map_ctx ref = {.p = p, .lc = &S->lc, .z = &S->z, .d = d, .n1 = 181, .n2 = 361};
  double tref = 0;
  es_status s = timed(map_task, &ref, &tref, err);
  es_tradeoff_knob *K = new_knob(t, "statemap", "statemap", "state-map grid");
  snprintf(K->setting_name, sizeof K->setting_name, "n-theta1 x n-theta2");
  snprintf(K->metric, sizeof K->metric,
           "fraction of the reference map's area classified differently by the nearest cell "
           "of the coarse map, d/l = 2.5");
  snprintf(K->reference, sizeof K->reference, "181 x 361 cells (0.5 degree)");
  snprintf(K->cost, sizeof K->cost, "the whole map at d/l = 2.5 (OpenMP, %d threads)", t->threads);
  snprintf(K->ops_unit, sizeof K->ops_unit, "cells (one Gamma each)");
  const int g[][2] = {{4, 7}, {7, 13}, {10, 19}, {16, 31}, {31, 61}, {46, 91}, {91, 181}};
  for (size_t i = 0; i < sizeof g / sizeof g[0] && s == ES_OK; i++) {
    map_ctx c = {.p = p, .lc = &S->lc, .z = &S->z, .d = d, .n1 = g[i][0], .n2 = g[i][1]};
    double tt = 0;
    s = timed(map_task, &c, &tt, err);
    char txt[40];
    snprintf(txt, sizeof txt, "%d x %d (%.3g deg)", g[i][0], g[i][1], 90.0 / (g[i][0] - 1));
    if (s == ES_OK)
      add_point(K, g[i][0], txt, misclassified(&c.m, &ref.m), tt, (double)g[i][0] * g[i][1], NAN,
                g[i][0] == p->n_theta1 && g[i][1] == p->n_theta2);
    es_statemap_free(&c.m);
  }
  if (s == ES_OK) add_point(K, 181, "181 x 361 (reference)", 0.0, tref, 181.0 * 361, NAN, 0);
  es_statemap_free(&ref.m);
  snprintf(K->why, sizeof K->why,
           "The paper's 1 degree grid. The misclassified area falls like the grid step (only "
           "cells cut by the boundary err) while the cost grows like its inverse square; at 1 "
           "degree the whole map costs a fraction of a second, so the paper's resolution is "
           "kept.");
  return s;
}

/* ---- Pareto verdicts ---------------------------------------------------------------- */
static void fmt_time(char *buf, size_t n, double t) {
  if (t < 1e-6) snprintf(buf, n, "%.3g ns", t * 1e9);
  else if (t < 1e-3) snprintf(buf, n, "%.3g µs", t * 1e6);
  else if (t < 1) snprintf(buf, n, "%.3g ms", t * 1e3);
  else snprintf(buf, n, "%.3g s", t);
}

static void verdicts(es_tradeoff *t) {
  for (int a = 0; a < t->nknobs; a++) {
    es_tradeoff_knob *K = &t->knob[a];
    if (K->def < 0) {
      snprintf(K->verdict, sizeof K->verdict, "No default on this curve.");
      continue;
    }
    double e = K->error[K->def], tm = K->time[K->def];
    const es_tradeoff_knob *dom = NULL;
    int di = -1;
    for (int b = 0; b < t->nknobs && !dom; b++) {
      const es_tradeoff_knob *L = &t->knob[b];
      if (strcmp(L->family, K->family)) continue;
      for (int i = 0; i < L->n; i++) {
        if (L == K && i == K->def) continue;
        /* strictly better in one, not worse in the other (time within 5%
         * counts as equal: timing resolution) */
        int faster = L->time[i] < 0.95 * tm, not_slower = L->time[i] <= 1.05 * tm;
        int better = L->error[i] < e, not_worse = L->error[i] <= e;
        if ((faster && not_worse) || (not_slower && better && L->error[i] < 0.5 * e)) {
          dom = L;
          di = i;
          break;
        }
      }
    }
    K->on_front = dom == NULL;
    char ts[32], buf[400];
    fmt_time(ts, sizeof ts, tm);
    int len = snprintf(K->verdict, sizeof K->verdict, "Default %s: error %.2g at %s. ",
                       K->setting_text[K->def], e, ts);
    if (dom) {
      fmt_time(ts, sizeof ts, dom->time[di]);
      snprintf(buf, sizeof buf, "NOT on the Pareto front: %s %s errs %.2g at %s.", dom->label,
               dom->setting_text[di], dom->error[di], ts);
    } else {
      snprintf(buf, sizeof buf, "On the Pareto front of its family (no setting is both faster "
               "and more accurate).");
    }
    len += snprintf(K->verdict + len, sizeof K->verdict - (size_t)len, "%s", buf);
    /* the neighbouring settings of the sweep (by setting, not by time:
     * timings of nearby settings are within noise of each other) */
    for (int side = -1; side <= 1; side += 2) {
      int i = K->def + side;
      if (i < 0 || i >= K->n || len >= (int)sizeof K->verdict) continue;
      fmt_time(ts, sizeof ts, K->time[i]);
      len += snprintf(K->verdict + len, sizeof K->verdict - (size_t)len,
                      " Neighbouring setting %s: error %.2g at %s.", K->setting_text[i],
                      K->error[i], ts);
    }
  }
}

/* ---- driver -------------------------------------------------------------------------- */
es_status es_tradeoff_run(const es_params *p, int verbose, es_tradeoff *t, es_err *err) {
  const char *fn = "es_tradeoff_run";
  memset(t, 0, sizeof *t);
  double t0 = es_cli_clock();
#ifdef _OPENMP
  t->threads = omp_get_max_threads();
#else
  t->threads = 1;
#endif
  study S;
  memset(&S, 0, sizeof S);
  S.p = p;
  S.k = es_params_stiffness(p);
  S.verbose = verbose;
  study_scenes(&S, p);
  es_status s = es_limitcycle_compute(&S.lc, p->mu, p->n, p->rtol, NULL, NULL, err);
  if (s == ES_OK) s = es_prc_adjoint(&S.lc, p->rtol, &S.z, err);
  typedef es_status (*knob_fn)(study *, es_tradeoff *, es_err *);
  static const struct {
    knob_fn f;
    const char *what;
  } knobs[] = {{knobs_kernel, "kernel evaluation"}, {knob_far_switch, "far-field switch"},
               {knob_rtol, "integrator tolerance"}, {knob_n, "phase grid"},
               {knob_cheb, "Chebyshev degree"},     {knob_mu, "resolution across mu"},
               {knobs_dns, "DNS integrators"},
               {knob_statemap, "state-map grid"}};
  for (size_t i = 0; i < sizeof knobs / sizeof knobs[0] && s == ES_OK; i++) {
    double tk = es_cli_clock();
    s = knobs[i].f(&S, t, err);
    if (verbose && s == ES_OK)
      fprintf(stderr, "[%s] %-22s %6.2f s\n", es_cli_name("tradeoff"), knobs[i].what, es_cli_clock() - tk);
  }
  es_prc_free(&S.z);
  es_limitcycle_free(&S.lc);
  if (s != ES_OK) return es_err_chain(err, fn);
  verdicts(t);
  t->seconds = es_cli_clock() - t0;
  if (getloadavg(t->load, 1) != 1) t->load[0] = NAN;
  return ES_OK;
}

es_status es_tradeoff_write(es_h5 *h, const es_tradeoff *t, es_err *err) {
  es_status s = ES_OK;
  char name[96];
  for (int a = 0; a < t->nknobs && s == ES_OK; a++) {
    const es_tradeoff_knob *K = &t->knob[a];
    size_t n[1] = {(size_t)K->n};
    double isdef[ES_TRADEOFF_MAX_POINTS];
    for (int i = 0; i < K->n; i++) isdef[i] = i == K->def;
#define DS(field, arr, unit)                                           \
  if (s == ES_OK) {                                                    \
    snprintf(name, sizeof name, "/%s/%s", K->name, field);             \
    s = es_h5_write_double(h, name, arr, 1, n, unit, err);             \
  }
    DS("setting", K->setting, K->setting_name)
    DS("error", K->error, "1 (see the metric attribute)")
    DS("time", K->time, "s")
    DS("ops", K->ops, K->ops_unit[0] ? K->ops_unit : "none (NaN)")
    DS("is_default", isdef, "1")
    for (int i = 0; i < K->n; i++) isdef[i] = K->is_reference[i];
    DS("is_reference", isdef, "1")
    if (K->aux_name[0]) DS("aux", K->aux, K->aux_name)
#undef DS
    snprintf(name, sizeof name, "/%s", K->name);
    const char *an[] = {"label", "family", "metric", "reference", "cost", "why", "verdict"};
    const char *av[] = {K->label, K->family, K->metric, K->reference, K->cost, K->why, K->verdict};
    for (int i = 0; i < 7 && s == ES_OK; i++) s = es_h5_attr_text(h, name, an[i], av[i], err);
    if (s == ES_OK) s = es_h5_attr_int(h, name, "default_index", K->def, err);
    if (s == ES_OK) s = es_h5_attr_int(h, name, "default_on_front", K->on_front, err);
  }
  if (s == ES_OK) s = es_h5_attr_int(h, "/", "threads", t->threads, err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "study_seconds", t->seconds, err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "load_average", t->load[0], err);
  return s;
}

void es_tradeoff_markdown(FILE *f, const es_tradeoff *t) {
  fprintf(f, "| knob | setting | error | time | default |\n|---|---|---|---|---|\n");
  for (int a = 0; a < t->nknobs; a++) {
    const es_tradeoff_knob *K = &t->knob[a];
    for (int i = 0; i < K->n; i++) {
      char ts[32];
      fmt_time(ts, sizeof ts, K->time[i]);
      fprintf(f, "| %s | %s | %.2g | %s | %s |\n", i == 0 ? K->label : "", K->setting_text[i],
              K->error[i], ts, i == K->def ? "**default**" : "");
    }
  }
  fprintf(f, "\nErrors of exactly 0: bitwise identical to the reference. Times are the minimum "
          "over repeated batches on one core (the state map: %d OpenMP threads); the whole study "
          "took %.0f s at a load average of %.2f (other processes share the cores).\n\n",
          t->threads, t->seconds, t->load[0]);
  for (int a = 0; a < t->nknobs; a++) {
    const es_tradeoff_knob *K = &t->knob[a];
    fprintf(f, "- **%s** (%s). Error: %s. Reference: %s. Time: %s.", K->label, K->setting_name,
            K->metric, K->reference, K->cost);
    if (K->aux_name[0]) fprintf(f, " (The HDF5 file also records: %s.)", K->aux_name);
    fprintf(f, " %s %s\n", K->verdict, K->why);
  }
}

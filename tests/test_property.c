/* Property test: every fast path against its reference, over random
 * configurations and random values of every option that changes the
 * physics (doc/substrate.md, "Fast paths and their references"):
 *   options drawn: --pole-span, --geometry (dynamic/frozen), --cycle
 *   (bare/self), --coupling-scale, --far-switch, --model (auto, far-field,
 *   frozen, dynamic) with its --tolerance, --mu, --nu, --sigma, --l, --E,
 *   --kprime, --theta1, --theta2, --d, and on one draw in LAYER_SHARE the
 *   layer: --thickness (0.1 to 1000 sigma) and --base (no-slip, free-slip);
 *   checks: (1) batched against scalar kernels and compliances, bit for bit
 *   (the substrate's batch, es_compliance_cross_grid,
 *   es_compliance_matrix_batch); (2) the far-field path of M12 against the
 *   exact four-term sum (quadruple precision, es_quad_cross; and the double
 *   sum within its cancellation bound; on a layer: the exact quadrature of
 *   K at the four points, es_substrate_reference_cross, and the kernel
 *   itself against es_substrate_reference); (3) Chebyshev against nodal Γ
 *   (ΔΓ to 1e-10 relative, the same stable roots and state; degree 24); (4) the model
 *   tier's Γ against the full dynamic Γ, within the tier's own error
 *   estimate; (5) a small state map with mirror cells copied against the
 *   map computed cell by cell; (6) the Chebyshev-interpolated compliance
 *   (es_mcheb) against the direct one at random extensions.
 * A draw outside the model's valid region (cells overlap, the coupling is
 * not weak, the poles cross) must be refused, and the refusal is asserted.
 * Fixed seed; ES_PROPERTY_SEED, ES_PROPERTY_DRAWS and ES_PROPERTY_FROM (the
 * first draw) run other or more draws by hand, ES_PROPERTY_LAYERS another
 * share of layer draws (0 to 1). A failure prints the seed,
 * the draw's index and all its values. */
#include "es_test.h"

#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "es_compliance.h"
#include "es_dns.h"
#include "es_gamma.h"
#include "es_greens.h"
#include "es_layer_type.h"
#include "es_limitcycle.h"
#include "es_mcheb.h"
#include "es_model.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_quad.h"
#include "es_selfcycle.h"
#include "es_stage.h"
#include "es_statemap.h"
#include "es_weak.h"

#define DEFAULT_SEED 20260523ULL
#define DEFAULT_DRAWS 300
#define LAYER_SHARE 0.08 /* of the draws on a layer: each builds its kernel table */
static double layer_share = LAYER_SHARE; /* ES_PROPERTY_LAYERS overrides it */
#define NGRID 16 /* phase grid: both sides of every comparison use the same one */
#define CHEB 24  /* Chebyshev degree of the Γ checks: its truncation is below the rounding
                  * of ΔΓ in the region drawn (3000 draws of seed 11: at most 2.5e-11
                  * relative, 6e-11 at degree 16) */

/* ---- random numbers: splitmix64, one independent stream per draw ---------------- */
static unsigned long long mix(unsigned long long *s) {
  unsigned long long z = (*s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
static double uniform(unsigned long long *s, double a, double b) {
  return a + (b - a) * ((double)(mix(s) >> 11) * 0x1p-53);
}
static double loguniform(unsigned long long *s, double a, double b) {
  return exp(uniform(s, log(a), log(b)));
}

/* ---- a draw ------------------------------------------------------------------------ */
static const char *const MODELS[4] = {"auto", "far-field", "frozen", "dynamic"};

typedef struct {
  unsigned long long seed;
  int index;
  es_params p; /* the drawn options, as the command line would set them */
} draw;

static char where[768]; /* the draw being checked, for failure messages */

static void describe(const draw *w) {
  const es_params *p = &w->p;
  snprintf(where, sizeof where,
           "seed %llu draw %d (replay: ES_PROPERTY_SEED=%llu ES_PROPERTY_FROM=%d "
           "ES_PROPERTY_DRAWS=1): --mu %.17g --nu %.17g --sigma %.17g --l %.17g --E %.17g "
           "--kprime %.17g --pole-span %.17g --coupling-scale %.17g --far-switch %.17g "
           "--theta1 %.17g --theta2 %.17g --d %.17g --geometry %s --cycle %s --model %s "
           "--tolerance %.17g --thickness %.17g --base %s",
           w->seed, w->index, w->seed, w->index, p->mu, p->nu, p->sigma, p->l, p->E, p->kprime,
           p->pole_span, p->coupling_scale, p->far_switch, p->theta1, p->theta2, p->d,
           p->geometry == ES_GEOMETRY_FROZEN ? "frozen" : "dynamic", p->cycle, p->model,
           p->tolerance, p->thickness, p->base);
}

#define PCHECK(cond, ...)                                                     \
  do {                                                                        \
    if (!(cond)) {                                                            \
      print_error("property failed at %s:%d: ", __FILE__, __LINE__);          \
      print_error(__VA_ARGS__);                                               \
      print_error("\n  %s\n", where);                                         \
      fail();                                                                 \
    }                                                                         \
  } while (0)

static void make_draw(unsigned long long seed, int index, draw *w) {
  unsigned long long s = seed ^ (0xd1b54a32d192ed03ULL * (unsigned long long)(index + 1));
  mix(&s);
  w->seed = seed;
  w->index = index;
  es_params *p = &w->p;
  es_params_default(p);
  p->mu = loguniform(&s, 0.2, 4.0);
  p->nu = uniform(&s, -0.9, 0.5);
  p->sigma = loguniform(&s, 1.0, 12.0);
  p->l = loguniform(&s, 8.0, 40.0);
  p->E = loguniform(&s, 0.1, 10.0);
  p->kprime = loguniform(&s, 0.3, 3.0);
  /* the paper's span, the "half-distance" reading, or any in (0.5, 3) */
  double u = uniform(&s, 0, 1);
  p->pole_span = u < 0.3 ? 1.0 : u < 0.5 ? 2.0 : uniform(&s, 0.5, 3.0);
  p->coupling_scale = loguniform(&s, 0.1, 10.0);
  p->far_switch = loguniform(&s, 2.0, 40.0);
  p->theta1 = uniform(&s, 0, M_PI);
  p->theta2 = uniform(&s, 0, M_PI);
  /* in units of the resting pole separation p l: from touching cells to far */
  p->d = loguniform(&s, 0.8, 16.0) * p->pole_span * p->l;
  p->tolerance = loguniform(&s, 1e-8, 1e-2);
  p->geometry = uniform(&s, 0, 1) < 0.35 ? ES_GEOMETRY_FROZEN : ES_GEOMETRY_DYNAMIC;
  snprintf(p->cycle, sizeof p->cycle, "%s", uniform(&s, 0, 1) < 0.35 ? "self" : "bare");
  snprintf(p->model, sizeof p->model, "%s", MODELS[(int)uniform(&s, 0, 4)]);
  p->n = NGRID;
  p->cheb = CHEB;
  /* drawn last: the other values are those of the half-space draws before */
  if (uniform(&s, 0, 1) < layer_share) {
    p->thickness = loguniform(&s, 0.1, 1e3) * p->sigma;
    snprintf(p->base, sizeof p->base, "%s", uniform(&s, 0, 1) < 0.5 ? "no-slip" : "free-slip");
  }
  describe(w);
}

/* ---- the checks ------------------------------------------------------------------------ */

typedef struct {
  int draws, refused_overlap, refused_weak, refused_cycle, refused_model, checked, layers;
  long bits, far_points, gamma, tiers, map_cells, map_refused, mcheb_points, layer_points;
  double layer_err, layer_far; /* layer: max |fast - exact| / K(0), far path / its bound */
  double layer_gamma;          /* layer: max Chebyshev-vs-nodal dGamma / its bound */
  double far_err, direct_err, direct_ulps, gamma_err, root_err, tier_ratio, mcheb_err, mcheb_claim; /* mcheb: in units of tol */
  int mcheb_floored; /* fits whose M12 is noisier than tol */
  int tier_used[4], tier_void;
} tally;

/* (1) batched == scalar, bit for bit: kernels at points spread over both
 * branches of the Bessel tables (r from 1e-3 σ to 40 σ), M12 on a grid of
 * extensions, M at 1-7 points. */
static void check_batches(const es_pair *g, double xmax, unsigned long long *s, tally *t) {
  enum { NP = 37, N1 = 5, N2 = 3 };
  const es_substrate *m = &g->medium;
  double x[NP], y[NP], r[NP], v[NP], kp[NP], kt[NP];
  for (int i = 0; i < NP; i++) {
    double rr = m->sigma * loguniform(s, 1e-3, 40.0), phi = uniform(s, -M_PI, M_PI);
    x[i] = rr * cos(phi);
    y[i] = rr * sin(phi);
    r[i] = rr;
  }
  es_substrate_batch(m, NP, r, kp, kt, NP, x, y, g->e1, g->e2, v); /* mixed, as for M */
  for (int i = 0; i < NP; i++) {
    double a, b;
    es_substrate_radial(m, r[i], &a, &b);
    PCHECK(v[i] == es_substrate_project(m, x[i], y[i], g->e1, g->e2),
           "batch != project at (%.17g, %.17g)", x[i], y[i]);
    PCHECK(kp[i] == a && kt[i] == b, "batch != radial at r = %.17g", r[i]);
  }
  double X1[N1], X2[N2], M12[N1 * N2];
  for (int i = 0; i < N1; i++) X1[i] = uniform(s, -xmax, xmax);
  for (int j = 0; j < N2; j++) X2[j] = uniform(s, -xmax, xmax);
  es_compliance_cross_grid(g, N1, X1, N2, X2, M12);
  for (int i = 0; i < N1; i++)
    for (int j = 0; j < N2; j++)
      PCHECK(M12[i * N2 + j] == es_compliance_cross(g, X1[i], X2[j]),
             "cross_grid != cross at X = (%.17g, %.17g)", X1[i], X2[j]);
  int n = 1 + (int)uniform(s, 0, 7);
  double P1[7], P2[7], M[7][4], Ms[4];
  for (int q = 0; q < n; q++) P1[q] = uniform(s, -xmax, xmax), P2[q] = uniform(s, -xmax, xmax);
  es_compliance_matrix_batch(g, n, P1, P2, M);
  for (int q = 0; q < n; q++) {
    es_compliance_matrix(g, P1[q], P2[q], Ms);
    PCHECK(memcmp(Ms, M[q], sizeof Ms) == 0, "matrix_batch != matrix at X = (%.17g, %.17g)",
           P1[q], P2[q]);
  }
  t->bits += 2 * NP + N1 * N2 + n;
}

/* (2) Where M12 takes the far-field path: against the exact four-term sum
 * (quadruple precision), and the double four-term sum against it within its
 * cancellation bound es_compliance_direct_rounding (16 ε times the sizes of
 * the parts of the four terms; the tally reports the largest multiple of ε
 * of those sizes reached). */
static void check_far(const es_pair *g, double xmax, unsigned long long *s, tally *t) {
  if (!es_compliance_uses_far(g)) return;
  for (int q = 0; q < 3; q++) {
    double X1 = uniform(s, -xmax, xmax), X2 = uniform(s, -xmax, xmax), exact, ebound;
    double far = es_compliance_cross(g, X1, X2);
    es_err err;
    PCHECK(es_substrate_reference_cross(&g->medium, g->d, g->e1, es_compliance_half_span(g, X1),
                                        g->e2, es_compliance_half_span(g, X2), &exact, &ebound,
                                        &err) == ES_OK,
           "reference_cross: %s", err.msg);
    double direct = es_compliance_cross_direct(g, X1, X2);
    double ef = fabs(far - exact) / fabs(exact), bound = es_compliance_direct_rounding(g, X1, X2);
    if (g->medium.type->far_is_sum) { /* a layer: the table's error, not rounding, bounds it */
      double fb = es_compliance_cross_rounding(g, X1, X2) + ebound;
      PCHECK(fabs(far - exact) <= fb, "far path %.17g vs exact %.17g beyond its bound %.3g", far,
             exact, fb);
      t->layer_far = fmax(t->layer_far, fabs(far - exact) / fb);
      t->far_points++;
      continue;
    }
    PCHECK(ef <= 1e-12, "far path %.17g vs exact %.17g: rel. error %.3g at X = (%g, %g)", far,
           exact, ef, X1, X2);
    PCHECK(fabs(direct - exact) <= bound, "four-term sum %.17g vs exact %.17g beyond its bound %.3g",
           direct, exact, bound);
    PCHECK(fabs(far - direct) <= bound + 1e-12 * fabs(exact),
           "far path %.17g vs four-term sum %.17g beyond the sum's bound %.3g", far, direct, bound);
    t->far_err = fmax(t->far_err, ef);
    t->direct_err = fmax(t->direct_err, fabs(direct - exact) / fabs(exact));
    t->direct_ulps = fmax(t->direct_ulps, 16 * fabs(direct - exact) / bound);
    t->far_points++;
  }
}

/* (2b) A layer's kernel (its table) against the exact quadrature at points
 * the pair reaches (0 to d + the cells), within the type's kernel_error and
 * the quadrature's 1e-13 of K(0); the four-term M12 near the cells against
 * the same at the four points. */
static void check_layer(const es_pair *g, double xmax, unsigned long long *s, tally *t) {
  const es_substrate *m = &g->medium;
  double k0 = es_substrate_origin(m), kerr = es_substrate_kernel_error(m);
  double reach = fabs(g->d) + g->span * (g->l + 2 * xmax);
  es_err err;
  es_layer_medium lm = es_layer_substrate_medium(m);
  for (int q = 0; q < 4; q++) {
    double r = reach * uniform(s, 0, 1), phi = uniform(s, -M_PI, M_PI), kp, kq, est;
    double x = r * cos(phi), y = r * sin(phi);
    /* the type's reference (es_layer_kernel_exact), with its error estimate */
    PCHECK(es_layer_kernel_exact(&lm, r, 1e-13, &kp, &kq, &est, &err) == ES_OK, "reference: %s",
           err.msg);
    double ab = g->e1[0] * g->e2[0] + g->e1[1] * g->e2[1];
    double ar = r > 0 ? (g->e1[0] * x + g->e1[1] * y) / r : 0, br = r > 0 ? (g->e2[0] * x + g->e2[1] * y) / r : 0;
    double want = kq * ab + (kp - kq) * ar * br, tol = kerr + 3 * est + 8 * ES_EPS * fabs(kp);
    double got = es_substrate_project(m, x, y, g->e1, g->e2);
    PCHECK(fabs(got - want) <= tol, "layer kernel %.17g vs exact %.17g at (%g, %g): beyond %.3g",
           got, want, x, y, tol);
    t->layer_err = fmax(t->layer_err, fabs(got - want) / fabs(k0));
    t->layer_points++;
  }
  double X1 = uniform(s, -xmax, xmax), X2 = uniform(s, -xmax, xmax), exact, eb;
  PCHECK(es_substrate_reference_cross(m, g->d, g->e1, es_compliance_half_span(g, X1), g->e2,
                                      es_compliance_half_span(g, X2), &exact, &eb, &err) == ES_OK,
         "reference_cross: %s", err.msg);
  double direct = es_compliance_cross_direct(g, X1, X2), b = es_compliance_direct_rounding(g, X1, X2) + eb;
  PCHECK(fabs(direct - exact) <= b, "layer M12 %.17g vs exact %.17g beyond its bound %.3g", direct,
         exact, b);
}

/* The largest |Γ_a - Γ_b| on a fine grid of Δφ. */
static double gamma_distance(const es_gamma_result *a, const es_gamma_result *b) {
  double e = 0;
  for (int i = 0; i < 256; i++) {
    double x = -M_PI + 2 * M_PI * i / 256;
    e = fmax(e, fabs(es_gamma_eval(a, 0, x, NULL) - es_gamma_eval(b, 0, x, NULL)));
  }
  return e;
}

/* (3) Chebyshev against nodal Γ in the draw's geometry. */
static void check_gamma(es_gamma_workspace *wc, es_gamma_workspace *wn, const es_pair *g,
                        double k, es_geometry geom, double scale, tally *t) {
  es_err err;
  es_status a = es_gamma_compute(wc, g, k, geom, scale, &err);
  PCHECK(a == ES_OK, "es_gamma_compute: %s", err.msg);
  es_status b = es_gamma_compute_nodal(wn, g, k, geom, scale, &err);
  PCHECK(b == ES_OK, "es_gamma_compute_nodal: %s", err.msg);
  const es_gamma_result *c = es_gamma_workspace_result(wc), *n = es_gamma_workspace_result(wn);
  double e = fabs(c->dGamma - n->dGamma) / n->dGamma;
  /* a tabulated kernel (a layer) is smooth only to its error: the
   * interpolant in X may see it, relative to M12 (0 on the half-space) */
  double kern = 8 * es_substrate_kernel_error(&g->medium) / fabs(es_compliance_cross(g, 0, 0));
  PCHECK(e <= 1e-10 + kern, "Chebyshev dGamma %.17g vs nodal %.17g: rel. diff %.3g", c->dGamma,
         n->dGamma, e);
  PCHECK(c->state == n->state, "state %d (Chebyshev) vs %d (nodal)", (int)c->state, (int)n->state);
  PCHECK(c->nstable == n->nstable, "%d stable roots (Chebyshev) vs %d (nodal)", c->nstable,
         n->nstable);
  for (int i = 0; i < c->nstable; i++) { /* the nearest root: one at ±π may wrap */
    double d = INFINITY;
    for (int j = 0; j < n->nstable; j++) d = fmin(d, fabs(es_phase_wrap(c->stable[i] - n->stable[j])));
    PCHECK(d <= 1e-7 + kern, "stable root %.17g (Chebyshev): the nearest nodal one is %.3g away",
           c->stable[i], d);
    t->root_err = fmax(t->root_err, d);
  }
  if (kern > 0) t->layer_gamma = fmax(t->layer_gamma, e / (1e-10 + kern));
  else t->gamma_err = fmax(t->gamma_err, e);
  t->gamma++;
}

/* (4) The model tier's Γ against the full dynamic Γ (wc, degree CHEB; it
 * holds it already when the draw's geometry is dynamic): the measured
 * max|Γ_tier - Γ| / ΔΓ within the tier's error estimate (the auto tier's
 * estimate within --tolerance unless it fell back to the full model). */
static void check_tier(es_model_workspace *mw, es_gamma_workspace *wc, int have_ref,
                       const es_pair *g, double k, es_model model, double tolerance, double scale,
                       tally *t) {
  es_err err;
  es_model_choice ch;
  if (!have_ref)
    PCHECK(es_gamma_compute(wc, g, k, ES_GEOMETRY_DYNAMIC, scale, &err) == ES_OK, "%s", err.msg);
  PCHECK(es_model_compute(mw, g, k, model, tolerance, scale, &ch, &err) == ES_OK,
         "es_model_compute: %s", err.msg);
  const es_gamma_result *ref = es_gamma_workspace_result(wc), *r = es_model_result(mw);
  double measured = gamma_distance(r, ref) / ref->dGamma;
  /* an estimate of 50% or more claims no accuracy (the far-field tier asked
   * for at d ~ l: the multipole series does not converge there) */
  if (ch.error_estimate < 0.5)
    PCHECK(measured <= ch.error_estimate + 1e-9,
           "tier %s: measured error %.3g of dGamma beyond its estimate %.3g",
           es_model_name(ch.used), measured, ch.error_estimate);
  else
    t->tier_void++;
  if (model == ES_MODEL_AUTO && ch.used != ES_MODEL_DYNAMIC)
    PCHECK(ch.error_estimate <= tolerance, "auto chose %s with estimate %.3g > tolerance %.3g",
           es_model_name(ch.used), ch.error_estimate, tolerance);
  if (ch.error_estimate > 0 && ch.error_estimate < 0.5)
    t->tier_ratio = fmax(t->tier_ratio, measured / ch.error_estimate);
  t->tier_used[ch.used]++;
  t->tiers++;
}

/* (5) A 3 x 5 map (θ steps of π/4: mirror images are grid cells) with the
 * mirror cells copied against the map computed cell by cell: states equal,
 * ΔΓ within the mirror bound (64 ε of the map's largest ΔΓ + 1e-12 of the
 * cell's: the rounding of Γ2 - Γ1, test_speed_equiv), at least every
 * orbit's first cell bitwise. Both maps refuse alike, as a premise (cells overlapping
 * when collinear, M indefinite somewhere). */
static void check_map(const es_params *p, const es_limitcycle *lc, const es_prc *z, tally *t) {
  es_statemap_config cfg;
  es_err err;
  PCHECK(es_stage_statemap_config(p, &cfg, &err) == ES_OK, "%s", err.msg);
  cfg.coupling.cheb = 2; /* the copies do not depend on the degree: the cheapest */
  es_statemap sym, all;
  es_status a = es_statemap_compute(&cfg, lc, z, p->d, 3, 5, NULL, NULL, &sym, &err);
  cfg.no_symmetry = 1;
  es_status b = es_statemap_compute(&cfg, lc, z, p->d, 3, 5, NULL, NULL, &all, &err);
  PCHECK(a == b, "the map with mirror copies returns %d, the one cell by cell %d", (int)a, (int)b);
  if (a != ES_OK) {
    PCHECK(a == ES_EPREMISE, "map failed with status %d: %s", (int)a, err.msg);
    t->map_refused++;
    return;
  }
  double big = 0;
  int identical = 0;
  for (int c = 0; c < 15; c++) big = fmax(big, all.dGamma[c]);
  for (int c = 0; c < 15; c++) {
    PCHECK(sym.state[c] == all.state[c], "cell %d: state %d (copied map) vs %d (computed)", c,
           sym.state[c], all.state[c]);
    double e = fabs(sym.dGamma[c] - all.dGamma[c]);
    PCHECK(e <= 64 * ES_EPS * big + 1e-12 * all.dGamma[c],
           "cell %d: dGamma %.17g (copied map) vs %.17g (computed)", c, sym.dGamma[c],
           all.dGamma[c]);
    identical += sym.dGamma[c] == all.dGamma[c];
  }
  PCHECK(identical >= 9, "only %d of 15 cells bitwise equal (9 orbits)", identical);
  t->map_cells += 15;
  es_statemap_free(&sym);
  es_statemap_free(&all);
}

/* (6) es_mcheb's interpolants on the DNS's box [-R, R]², R = 1.25 x_max, at
 * the DNS's tolerance 1e-12 against es_compliance_matrix at random
 * extensions: within 4 tol of the largest modulus of each entry, or 4 times
 * M12's own rounding floor where that is larger (the fit measures its error
 * on a check grid between the nodes; random points must not do worse). */
static void check_mcheb(const es_pair *g, double xmax, unsigned long long *s, tally *t) {
  double R = ES_DNS_CHEB_MARGIN * xmax, tol = ES_DNS_CHEB_TOL;
  es_mcheb f;
  es_err err;
  PCHECK(es_mcheb_fit(&f, g, R, tol, &err) == ES_OK, "es_mcheb_fit: %s", err.msg);
  enum { NQ = 12 };
  double Mf[NQ][4], Md[NQ][4], big[2] = {0, 0};
  for (int q = 0; q < NQ; q++) {
    double X1 = uniform(s, -R, R), X2 = uniform(s, -R, R);
    PCHECK(es_mcheb_matrix(&f, X1, X2, Mf[q]) == 0, "point (%g, %g) outside the box", X1, X2);
    es_compliance_matrix(g, X1, X2, Md[q]);
    big[0] = fmax(big[0], fmax(fabs(Md[q][0]), fabs(Md[q][3])));
    big[1] = fmax(big[1], fabs(Md[q][1]));
  }
  /* the entries' scale is their largest modulus on the box, as the fit's:
   * the random points and the box's corners and centre (on a thin layer M12
   * changes by e^(0.75 Δd/h) across the box, ~50x) */
  static const double corner[5][2] = {{-1, -1}, {-1, 1}, {1, -1}, {1, 1}, {0, 0}};
  for (int k = 0; k < 5; k++)
    big[1] = fmax(big[1], fabs(es_compliance_cross(g, R * corner[k][0], R * corner[k][1])));
  for (int q = 0; q < NQ; q++)
    for (int e = 0; e < 4; e++) {
      int cross = e == 1 || e == 2;
      double b = cross ? big[1] : big[0], err1 = fabs(Mf[q][e] - Md[q][e]) / b;
      double want = cross ? fmax(tol, f.floor) : tol;
      PCHECK(err1 <= 4 * want, "M[%d] interpolated %.17g vs direct %.17g: %.3g of its scale", e,
             Mf[q][e], Md[q][e], err1);
      t->mcheb_err = fmax(t->mcheb_err, err1 / want);
    }
  t->mcheb_claim = fmax(t->mcheb_claim, f.error / fmax(tol, f.floor));
  t->mcheb_floored += f.floor > tol;
  t->mcheb_points += NQ;
  es_mcheb_free(&f);
}

/* ---- one draw ------------------------------------------------------------------------ */
static void run_draw(const draw *w, tally *t) {
  es_params p = w->p;
  es_err err;
  if (!isinf(p.thickness) && !strcmp(p.model, "far-field")) { /* no point-dipole law */
    PCHECK(es_params_validate(&p, &err) == ES_EINVAL && strstr(err.msg, "--model: far-field"),
           "far-field on a layer refused as: %s", err.msg);
    t->draws++;
    t->refused_model++;
    return;
  }
  PCHECK(es_params_validate(&p, &err) == ES_OK, "the draw is not a valid parameter set: %s",
         err.msg);
  es_pair g;
  es_params_pair(&g, &p);
  t->draws++;
  if (es_compliance_check_separation(&g, p.theta1, p.theta2, p.d, &err) != ES_OK) {
    PCHECK(err.status == ES_EPREMISE && err.premise == ES_PREMISE_OVERLAP &&
               strstr(err.msg, "overlap"),
           "overlap refused as: %s", err.msg);
    t->refused_overlap++;
    return;
  }
  es_limitcycle lc = {0};
  es_prc z = {0};
  es_selfcycle sc;
  es_status s = es_stage_prepare_gamma(&p, &sc, &lc, &z, NULL, &err);
  if (s != ES_OK) {
    /* only the self cycle may fail to exist (too strong a self-response) */
    PCHECK(!strcmp(p.cycle, "self") && s == ES_EFAIL && err.msg[0], "the cycle failed: %s",
           err.msg);
    t->refused_cycle++;
    return;
  }
  double k = es_params_stiffness(&p), xmax = lc.x_max;
  es_weak_report rep;
  s = es_weak_check(&g, k, lc.x_max, lc.floquet, p.geometry, p.coupling_scale, &rep, &err);
  if (s != ES_OK) {
    PCHECK(s == ES_EPREMISE && rep.verdict == ES_WEAK_FAIL && rep.message[0],
           "weak-coupling refusal: status %d, verdict %d", (int)s, (int)rep.verdict);
    t->refused_weak++;
  } else {
    unsigned long long rs = w->seed ^ (0x632be59bd9b4e019ULL * (unsigned long long)(w->index + 7));
    es_gamma_workspace *wc = NULL, *wn = NULL;
    es_model_workspace *mw = NULL;
    PCHECK(es_gamma_workspace_alloc(&wc, &lc, &z, CHEB, &err) == ES_OK, "%s", err.msg);
    PCHECK(es_gamma_workspace_alloc(&wn, &lc, &z, CHEB, &err) == ES_OK, "%s", err.msg);
    PCHECK(es_model_workspace_alloc(&mw, &lc, &z, CHEB, &err) == ES_OK, "%s", err.msg);
    es_model model;
    PCHECK(es_model_parse(p.model, &model, &err) == ES_OK, "%s", err.msg);
    check_batches(&g, xmax, &rs, t);
    check_far(&g, xmax, &rs, t);
    if (!isinf(p.thickness)) {
      check_layer(&g, xmax, &rs, t);
      t->layers++;
    }
    check_gamma(wc, wn, &g, k, p.geometry, p.coupling_scale, t);
    check_tier(mw, wc, p.geometry == ES_GEOMETRY_DYNAMIC, &g, k, model, p.tolerance,
               p.coupling_scale, t);
    check_map(&p, &lc, &z, t);
    check_mcheb(&g, xmax, &rs, t);
    es_model_workspace_free(mw);
    es_gamma_workspace_free(wn);
    es_gamma_workspace_free(wc);
    t->checked++;
  }
  es_prc_free(&z);
  es_limitcycle_free(&lc);
}

static unsigned long long env_ull(const char *name, unsigned long long def) {
  const char *v = getenv(name);
  return v && *v ? strtoull(v, NULL, 10) : def;
}

static void test_properties(void **state) {
  (void)state;
  unsigned long long seed = env_ull("ES_PROPERTY_SEED", DEFAULT_SEED);
  int n = (int)env_ull("ES_PROPERTY_DRAWS", DEFAULT_DRAWS), from = (int)env_ull("ES_PROPERTY_FROM", 0);
  const char *ls = getenv("ES_PROPERTY_LAYERS");
  if (ls && *ls) layer_share = atof(ls);
  tally t;
  memset(&t, 0, sizeof t);
  /* one thread: the 15-cell maps cost less than waking an OpenMP team on a
   * shared machine (the maps are the same bit for bit at any thread count:
   * e2e_determinism) */
  omp_set_num_threads(1);
  double t0 = es_test_now();
  for (int i = from; i < from + n; i++) {
    draw w;
    make_draw(seed, i, &w);
    run_draw(&w, &t);
  }
  ES_LOG("seed %llu, draws %d..%d in %.1f s: %d checked (%d on a layer), refused %d (overlap), "
         "%d (weak coupling), %d (no self cycle), %d (far-field on a layer)",
         seed, from, from + n - 1, es_test_now() - t0, t.checked, t.layers, t.refused_overlap,
         t.refused_weak, t.refused_cycle, t.refused_model);
  ES_LOG("layer: %ld kernel values vs exact, max error %.2g of K(0); far path (the four-term "
         "sum) vs exact at most %.2g of its bound; Chebyshev vs nodal dGamma at most %.2g of "
         "its bound (1e-10 + 8 kernel_error/|M12|)", t.layer_points, t.layer_err, t.layer_far,
         t.layer_gamma);
  ES_LOG("batched == scalar: %ld values bitwise; far path: %ld points, max rel. error %.2g "
         "(four-term sum %.2g, %.1f eps of its parts' sizes)",
         t.bits, t.far_points, t.far_err, t.direct_err, t.direct_ulps);
  ES_LOG("Chebyshev vs nodal: %ld, max rel. dGamma %.2g (half-space), roots %.2g rad; tiers: %ld (dynamic %d, "
         "frozen %d, far-field %d), max measured/estimate %.2g (%d estimates >= 50%%: no claim)",
         t.gamma, t.gamma_err, t.root_err, t.tiers, t.tier_used[ES_MODEL_DYNAMIC],
         t.tier_used[ES_MODEL_FROZEN], t.tier_used[ES_MODEL_FAR_FIELD], t.tier_ratio, t.tier_void);
  ES_LOG("maps: %ld cells copied == computed, %ld maps refused alike; mcheb: %ld points, max "
         "error %.2g tol (the fit's own estimate %.2g tol; %d fits at M12's rounding floor)",
         t.map_cells, t.map_refused, t.mcheb_points, t.mcheb_err, t.mcheb_claim, t.mcheb_floored);
  /* the draws must exercise the region, not only its refusals */
  assert_true(t.checked * 2 >= t.draws);
  es_layer_substrate_release_all();
}

ES_TEST_MAIN(es_test_setup_init, NULL, test_properties)

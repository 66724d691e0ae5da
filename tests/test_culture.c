/* es_culture: the N-cell compliance against an independent assembly from
 * the kernel, the network's tiers against the pair machinery (every option
 * that changes the physics, random values), the network against the N-cell
 * simulation (initial drift rates, N = 3, 6, 12 at coupling x10), the
 * generator, the checks, the measurements, threads and noise. */
#include "es_test.h"
#include "es_test_cycle.h"

#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_multifit.h>
#include <gsl/gsl_rng.h>

#include "es_culture.h"
#include "es_gamma.h"
#include "es_substrate.h"
#include "es_selfcycle.h"

static es_culture_comm COMM = {&es_culture_comm_serial, NULL, 0, 1};

static es_culture_config config(es_geometry geom, double scale) {
  es_culture_config c = {0};
  es_params_pair(&c.pair, &P);
  c.pair.far_switch = 32;
  c.k = es_params_stiffness(&P);
  c.geometry = geom, c.scale = scale, c.tolerance = 1e-2, c.self_shift = 1;
  return c;
}

/* ---- the N x N compliance ------------------------------------------------------ */
/* M_ij assembled in the lab frame from the kernel (no pair frame, no
 * es_compliance): Σ_{s,t} s t e_i·K(r_i^s - r_j^t)·e_j. */
static double lab_cross(const es_substrate *m, double span, const es_culture_cells *c, size_t i,
                        size_t j, double Xi, double Xj) {
  double ei[2] = {cos(c->theta[i]), sin(c->theta[i])}, ej[2] = {cos(c->theta[j]), sin(c->theta[j])};
  double ai = span * (c->l[i] + Xi) / 2, aj = span * (c->l[j] + Xj) / 2, sum = 0;
  for (int s = -1; s <= 1; s += 2)
    for (int t = -1; t <= 1; t += 2) {
      double x = c->x[i] + s * ai * ei[0] - c->x[j] - t * aj * ej[0];
      double y = c->y[i] + s * ai * ei[1] - c->y[j] - t * aj * ej[1];
      sum += s * t * es_substrate_project(m, x, y, ei, ej);
    }
  return sum;
}

static void test_compliance_superposition(void **state) {
  (void)state;
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  double worst = 0;
  for (int trial = 0; trial < 4; trial++) {
    es_pair tmpl;
    es_params_pair(&tmpl, &P);
    tmpl.medium.nu = 0.2 + 0.29 * gsl_rng_uniform(r);
    tmpl.span = trial == 3 ? 2 : 1;
    es_culture_cells c;
    ES_ASSERT_OK(es_culture_cells_alloc(&c, 6, NULL));
    size_t placed = 0;
    while (placed < 6) { /* random cells that keep apart */
      c.x[placed] = 200 * gsl_rng_uniform(r), c.y[placed] = 200 * gsl_rng_uniform(r);
      c.theta[placed] = M_PI * gsl_rng_uniform(r), c.l[placed] = 15 + 10 * gsl_rng_uniform(r);
      c.n = placed + 1;
      es_culture_defect k;
      size_t a, b;
      if (es_culture_check(&c, &tmpl, &k, &a, &b, NULL) == ES_OK) placed++;
    }
    c.n = 6;
    double X[6], M[36];
    for (int i = 0; i < 6; i++) X[i] = trial ? 1.2 * (2 * gsl_rng_uniform(r) - 1) : 0;
    es_culture_compliance(&c, &tmpl, trial ? X : NULL, M);
    for (size_t i = 0; i < 6; i++)
      for (size_t j = 0; j < 6; j++) {
        if (i == j) continue;
        double want = lab_cross(&tmpl.medium, tmpl.span, &c, i, j, X[i] * (trial != 0), X[j] * (trial != 0));
        double e = fabs(M[i * 6 + j] - want) / fabs(M[i * 6 + i]);
        worst = fmax(worst, e);
        assert_true(M[i * 6 + j] == M[j * 6 + i]);
      }
    es_culture_cells_free(&c);
  }
  gsl_rng_free(r);
  ES_LOG("N-cell compliance against the lab-frame kernel sum: %.2e of M_ii", worst);
  /* the four-term sums differ in their order of terms and frame only */
  assert_true(worst < 1e-13);
}

/* The largest max|Γ1| over orientations (6 x 6 grid) at distance d: the
 * scale the tiers' errors are measured against (doc/culture.md §3). */
static double orient_scale(const es_culture_config *cfg, double d) {
  es_gamma_workspace *ws;
  ES_ASSERT_OK(es_gamma_workspace_alloc(&ws, &LC, &Z, 8, NULL));
  double big = 0;
  for (int a = 0; a < 6; a++)
    for (int b = 0; b < 6; b++) {
      es_pair g = cfg->pair;
      es_compliance_pair_set(&g, a * M_PI / 6, b * M_PI / 6, d);
      ES_ASSERT_OK(es_gamma_compute(ws, &g, cfg->k, cfg->geometry, cfg->scale, NULL));
      for (int k = 0; k < 24; k++)
        big = fmax(big, fabs(es_gamma_eval(es_gamma_workspace_result(ws), 1, -M_PI + k * M_PI / 12, NULL)));
    }
  es_gamma_workspace_free(ws);
  return big;
}

/* ---- the tiers against the pair machinery ----------------------------------------- */
/* Cells 0 and 1 of a two-cell culture: the network's rates against es_gamma's
 * Γ1 (cell 0) and Γ2 (cell 1) of the pair in its frame, at several phase
 * differences; the maximum difference relative to max|Γ1|. */
static double pair_vs_network(const es_culture_config *cfg, double d, double t1, double t2,
                              double l0, double l1, int swap, const char **tier) {
  es_culture_cells c;
  ES_ASSERT_OK(es_culture_cells_alloc(&c, 2, NULL));
  /* lab frame: the line joining them at an angle beta */
  double beta = 0.7;
  size_t a = swap ? 1 : 0, b = swap ? 0 : 1;
  c.x[a] = 10, c.y[a] = -5, c.x[b] = 10 + d * cos(beta), c.y[b] = -5 + d * sin(beta);
  c.theta[a] = t1 + beta, c.theta[b] = t2 + beta, c.l[a] = l0, c.l[b] = l1;
  es_culture_net *net;
  es_err err;
  es_err_clear(&err);
  es_status s = es_culture_net_build(&net, &c, cfg, &LC, &Z, 8, &COMM, &err);
  if (s) print_error("%s\n", err.msg);
  assert_int_equal(s, ES_OK);
  const es_culture_stats *st = es_culture_net_stats(net);
  *tier = st->near_pairs ? "near" : d < st->d_far ? "near (frozen)" : "far";
  /* the pair in its frame, cell a first, lengths by shifting X2 */
  es_gamma_workspace *ws;
  ES_ASSERT_OK(es_gamma_workspace_alloc(&ws, &LC, &Z, 8, NULL));
  es_pair g = cfg->pair;
  g.l = l0;
  es_compliance_pair_set(&g, t1, t2, d);
  es_gamma_result *res = es_gamma_workspace_result(ws);
  ES_ASSERT_OK(es_gamma_compute(ws, &g, cfg->k, cfg->geometry, cfg->scale, NULL));
  /* unequal lengths (frozen): Γ1 = m A(x), m from the 2 x 2 inverse of the
   * lab-frame compliance, A = Γ1 / m of the equal pair */
  double fm = 1;
  if (l0 != l1) {
    double M[4], Me[4], Mi[4], Mie[4];
    es_culture_compliance(&c, &cfg->pair, NULL, M);
    if (swap) { double q = M[0]; M[0] = M[3], M[3] = q; }
    es_compliance_matrix(&g, 0, 0, Me);
    ES_ASSERT_OK(es_compliance_inverse(M, Mi, NULL));
    ES_ASSERT_OK(es_compliance_inverse(Me, Mie, NULL));
    fm = Mi[1] / Mie[1];
    for (int m = 0; m < res->nmodes; m++)
      res->g1re[m] *= fm, res->g1im[m] *= fm, res->g2re[m] *= fm, res->g2im[m] *= fm;
  }
  double phi[2], dphi[2], worst = 0, scale = 0;
  const size_t *glob;
  es_culture_net_owned(net, &glob);
  double Om[2];
  ES_ASSERT_OK(es_culture_net_omega(net, &COMM, Om, NULL));
  for (int k = 0; k < 12; k++) {
    double x = -M_PI + 2 * M_PI * k / 12;
    double ph[2];
    ph[a] = 0.3, ph[b] = 0.3 + x;
    for (int q = 0; q < 2; q++) phi[q] = ph[glob[q]];
    es_culture_rhs(net, phi, dphi);
    double got[2];
    for (int q = 0; q < 2; q++) got[glob[q]] = dphi[q] - Om[glob[q]];
    double w1 = es_gamma_eval(res, 1, x, NULL), w2 = es_gamma_eval(res, 2, x, NULL);
    worst = fmax(worst, fmax(fabs(got[a] - w1), fabs(got[b] - w2)));
    scale = fmax(scale, fabs(w1));
  }
  es_gamma_workspace_free(ws);
  es_culture_net_free(net);
  es_culture_cells_free(&c);
  if (!strcmp(*tier, "far")) scale = orient_scale(cfg, d);
  return worst / scale;
}

static void test_tiers_against_pair(void **state) {
  (void)state;
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, 11);
  double worst_near = 0, worst_far = 0;
  for (int trial = 0; trial < 10; trial++) {
    es_geometry geom = trial % 2 ? ES_GEOMETRY_FROZEN : ES_GEOMETRY_DYNAMIC;
    double scale = trial % 3 == 0 ? 10 : 1;
    es_culture_config cfg = config(geom, scale);
    cfg.pair.medium.nu = 0.3 + 0.19 * gsl_rng_uniform(r);
    double t1 = M_PI * gsl_rng_uniform(r), t2 = M_PI * gsl_rng_uniform(r);
    int far = trial >= 6, swap = trial % 4 == 1;
    double d = far ? 260 + 100 * gsl_rng_uniform(r) : 45 + 40 * gsl_rng_uniform(r);
    cfg.cutoff = far ? 1000 : 0;
    const char *tier;
    double e = pair_vs_network(&cfg, d, t1, t2, 20, 20, swap, &tier);
    if (trial == 5) {
      e = fmax(e, pair_vs_network(&cfg, d, t1, t2, 17, 23, 0, &tier));
      e = fmax(e, pair_vs_network(&cfg, d, t1, t2, 23, 17, 1, &tier));
    }
    ES_LOG("%-13s %s d = %5.1f um, theta = (%.2f, %.2f), x%g, cells %s: %.2e of max|Gamma1| (far: of the largest at d)", tier,
           geom == ES_GEOMETRY_FROZEN ? "frozen " : "dynamic", d, t1, t2, scale,
           swap ? "swapped" : "in order", e);
    if (far) worst_far = fmax(worst_far, e);
    else worst_near = fmax(worst_near, e);
  }
  gsl_rng_free(r);
  /* near: the same pair, truncated to the kept harmonics (tail <= tol/4 of
   * the bound); far: the asymptote within the tolerance of 1e-2 at d_far */
  assert_true(worst_near < 2.5e-3);
  assert_true(worst_far < 1e-2);
}

/* The far tier's separability: M12^asym(X1, X2) M12^asym(0, 0) = M12^asym(X1, 0) M12^asym(0, X2). */
static void test_far_separable(void **state) {
  (void)state;
  es_pair g;
  es_params_pair(&g, &P);
  double worst = 0;
  for (int k = 0; k < 20; k++) {
    es_compliance_pair_set(&g, 0.3 * k, 0.17 * k + 0.1, 100 + 13 * k);
    double X1 = -1.2 + 0.12 * k, X2 = 1.1 - 0.1 * k;
    double a = es_compliance_cross_asymptotic(&g, X1, X2) * es_compliance_cross_asymptotic(&g, 0, 0);
    double b = es_compliance_cross_asymptotic(&g, X1, 0) * es_compliance_cross_asymptotic(&g, 0, X2);
    if (a != 0) worst = fmax(worst, fabs(a - b) / fabs(a));
  }
  assert_true(worst < 1e-14);
}

/* ---- the network against the N-cell simulation --------------------------------------- */
/* Drift rates of φ_i - φ_0: least squares of a + b t + Σ_{h<=3} (c_h cos hΩt +
 * s_h sin hΩt) over [2 T, tmax] (T = 2π/Ω, Ω cell 0's mean frequency in
 * that run): the slope b, free of the within-cycle wiggle of the phases and
 * of the first periods' relaxation onto the coupled cycle. */
static void drift_rates(const double *t, const double *ph, size_t ns, size_t n, double *rate) {
  double Om = (ph[ns - 1] - ph[0]) / (t[ns - 1] - t[0]), T = 2 * M_PI / Om;
  size_t k0 = 0;
  while (t[k0] < 2 * T) k0++;
  size_t m = ns - k0;
  gsl_matrix *X = gsl_matrix_alloc(m, 8), *cov = gsl_matrix_alloc(8, 8);
  gsl_vector *y = gsl_vector_alloc(m), *c = gsl_vector_alloc(8);
  gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(m, 8);
  for (size_t k = 0; k < m; k++) {
    double tk = t[k0 + k];
    gsl_matrix_set(X, k, 0, 1), gsl_matrix_set(X, k, 1, tk);
    for (int h = 1; h <= 3; h++) {
      gsl_matrix_set(X, k, 2 * h, cos(h * Om * tk));
      gsl_matrix_set(X, k, 2 * h + 1, sin(h * Om * tk));
    }
  }
  for (size_t i = 1; i < n; i++) {
    for (size_t k = 0; k < m; k++) gsl_vector_set(y, k, ph[i * ns + k0 + k] - ph[k0 + k]);
    double chi2;
    gsl_multifit_linear(X, y, c, cov, &chi2, w);
    rate[i - 1] = gsl_vector_get(c, 1);
  }
  gsl_multifit_linear_free(w);
  gsl_matrix_free(X), gsl_matrix_free(cov), gsl_vector_free(y), gsl_vector_free(c);
}

typedef struct {
  const char *name;
  int n;
  double density; /* 0: the fixed geometries */
} dns_case;

static void make_cells(const dns_case *dc, const es_pair *tmpl, es_culture_cells *c) {
  if (dc->density > 0) {
    es_culture_generator g = {(size_t)dc->n, dc->density, 0.3, 20, 7};
    ES_ASSERT_OK(es_culture_generate(&g, tmpl, c, NULL, NULL));
    return;
  }
  ES_ASSERT_OK(es_culture_cells_alloc(c, 3, NULL));
  for (int i = 0; i < 3; i++) c->l[i] = 20, c->phi0[i] = 1.0 * i;
  if (!strcmp(dc->name, "line")) { /* side by side, 50 um apart */
    for (int i = 0; i < 3; i++) c->x[i] = 50 * i, c->y[i] = 0, c->theta[i] = M_PI / 2;
  } else { /* a triangle of side 50 um, orientations 0, 60, 120 deg */
    for (int i = 0; i < 3; i++) {
      c->x[i] = 50 / sqrt(3) * cos(2 * M_PI * i / 3), c->y[i] = 50 / sqrt(3) * sin(2 * M_PI * i / 3);
      c->theta[i] = M_PI / 3 * i;
    }
  }
}

static es_limitcycle LCS;
static es_prc ZS;
static es_selfcycle SC;

static void run_dns_case(void **state) {
  const dns_case *dc = *state;
  /* the reduction on the cycle with the self-response (--cycle self): on
   * the bare cycle the self-response alone costs ~5 % (doc/culture.md §7) */
  const es_limitcycle *lc = &LCS;
  const es_prc *zz = &ZS;
  {
    if (!LCS.n) {
      es_pair g;
      es_params_pair(&g, &P);
      es_selfcycle_init(&SC, &g, es_params_stiffness(&P), ES_GEOMETRY_FROZEN);
      ES_ASSERT_OK(es_selfcycle_compute(&SC, P.mu, P.n, P.rtol, &LCS, &ZS, NULL));
    }
  }
  es_culture_config cfg = config(ES_GEOMETRY_FROZEN, 10);
  es_culture_cells c;
  make_cells(dc, &cfg.pair, &c);
  size_t n = c.n, ns = 321;
  double tmax = 160, *t = malloc(ns * sizeof(double)), *pd = malloc(n * ns * sizeof(double)),
         *pn = malloc(n * ns * sizeof(double)), *all = malloc(n * sizeof(double));
  es_culture_dns_config d = {tmax, ns, 1e-10};
  long steps;
  ES_ASSERT_OK(es_culture_dns_run(&c, &cfg, lc, &d, t, pd, &steps, NULL));
  es_culture_net *net;
  ES_ASSERT_OK(es_culture_net_build(&net, &c, &cfg, lc, zz, 8, &COMM, NULL));
  es_culture_state st;
  ES_ASSERT_OK(es_culture_state_init(net, &c, &st, NULL));
  for (size_t k = 0; k < ns; k++) {
    ES_ASSERT_OK(es_culture_advance(net, &COMM, &st, t[k], 1e-10, 0.1, NULL));
    ES_ASSERT_OK(es_culture_gather(net, &COMM, st.phi, all, NULL));
    for (size_t i = 0; i < n; i++) pn[i * ns + k] = all[i];
  }
  double rd[64], rn[64], big = 0, worst = 0;
  drift_rates(t, pd, ns, n, rd);
  drift_rates(t, pn, ns, n, rn);
  for (size_t i = 0; i + 1 < n; i++) big = fmax(big, fabs(rn[i]));
  for (size_t i = 0; i + 1 < n; i++) worst = fmax(worst, fabs(rd[i] - rn[i]) / big);
  const es_culture_stats *cs = es_culture_net_stats(net);
  ES_LOG("%-8s N = %2zu: kappa_collective %.3g, nearest %.1f um", dc->name, n, cs->kappa_collective,
         es_culture_nearest_median(&c));
  ES_LOG("%-8s N = %2zu: initial drift rates of phi_i - phi_0 (t <= %g), network against "
         "the N-cell simulation (x%g, frozen): %.2f %% of the largest (%.2e rad/tau)",
         dc->name, n, tmax, cfg.scale, 100 * worst, big);
  /* measured 0.2-1.2 %: the phase reduction's own error at this coupling */
  assert_true(worst < 0.03);
  es_culture_state_free(&st);
  es_culture_net_free(net);
  es_culture_cells_free(&c);
  free(t), free(pd), free(pn), free(all);
}

static const dns_case DNS_CASES[] = {{"line", 3, 0}, {"triangle", 3, 0}, {"random", 6, 200}, {"random", 12, 200}};

/* ---- the generator and the checks ------------------------------------------------------ */
static void test_generator(void **state) {
  (void)state;
  es_pair tmpl;
  es_params_pair(&tmpl, &P);
  for (int k = 0; k < 3; k++) {
    double S = 0.4 * k + 0.1; /* 0.1, 0.5, 0.9 */
    es_culture_generator g = {2000, 800, S, 20, 3 + (unsigned long)k};
    es_culture_cells c;
    double got;
    ES_ASSERT_OK(es_culture_generate(&g, &tmpl, &c, &got, NULL));
    es_culture_defect kind;
    size_t i, j;
    assert_int_equal(es_culture_check(&c, &tmpl, &kind, &i, &j, NULL), ES_OK);
    double xmax = 0, ymax = 0;
    for (size_t q = 0; q < c.n; q++) xmax = fmax(xmax, c.x[q]), ymax = fmax(ymax, c.y[q]);
    ES_LOG("order %.1f: realised %.3f (hard core), box %.0f um", S, got, fmax(xmax, ymax));
    /* the hard core rejects some orientations: within 0.06 of the target */
    ES_ASSERT_ABS(got, S, 0.06);
    ES_ASSERT_REL(fmax(xmax, ymax), 1000 * sqrt(2000 / 800.0), 0.01);
    es_culture_cells_free(&c);
  }
  for (int k = 1; k < 9; k++) ES_ASSERT_REL(es_culture_vonmises_order(es_culture_vonmises_kappa(0.11 * k)), 0.11 * k, 1e-10);
  es_culture_generator g = {5000, 4000, 0, 20, 1};
  es_culture_cells c;
  es_err err;
  es_err_clear(&err);
  assert_int_equal(es_culture_generate(&g, &tmpl, &c, NULL, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "density"));
}

static void test_check_defects(void **state) {
  (void)state;
  es_pair tmpl;
  es_params_pair(&tmpl, &P);
  es_culture_cells c;
  ES_ASSERT_OK(es_culture_cells_alloc(&c, 5, NULL));
  for (int i = 0; i < 5; i++) c.x[i] = 60 * i, c.y[i] = 0, c.theta[i] = M_PI / 2, c.l[i] = 20;
  es_culture_defect kind;
  size_t i, j;
  assert_int_equal(es_culture_check(&c, &tmpl, &kind, &i, &j, NULL), ES_OK);
  c.y[3] = NAN;
  assert_int_equal(es_culture_check(&c, &tmpl, &kind, &i, &j, NULL), ES_EINVAL);
  assert_int_equal(kind, ES_CULTURE_NOT_FINITE);
  assert_int_equal(i, 3);
  c.y[3] = 0, c.x[4] = c.x[1];
  assert_int_equal(es_culture_check(&c, &tmpl, &kind, &i, &j, NULL), ES_EINVAL);
  assert_int_equal(kind, ES_CULTURE_DUPLICATE);
  assert_int_equal(i, 1), assert_int_equal(j, 4);
  c.x[4] = 240, c.x[2] = 69; /* side by side 9 um from cell 1: poles within 2 sigma */
  assert_int_equal(es_culture_check(&c, &tmpl, &kind, &i, &j, NULL), ES_EINVAL);
  assert_int_equal(kind, ES_CULTURE_OVERLAP);
  assert_int_equal(i, 1), assert_int_equal(j, 2);
  c.x[2] = 120, c.l[0] = -1;
  assert_int_equal(es_culture_check(&c, &tmpl, &kind, &i, &j, NULL), ES_EINVAL);
  assert_int_equal(kind, ES_CULTURE_BAD_VALUE);
  es_culture_cells_free(&c);
}

/* ---- measurements ------------------------------------------------------------------------- */
static void test_measurements(void **state) {
  (void)state;
  /* sync time: R crosses 0.9 upwards for good at t = 2.5 */
  double t[6] = {0, 1, 2, 3, 4, 5}, R[6] = {0.1, 0.95, 0.8, 0.95, 0.97, 0.99};
  ES_ASSERT_REL(es_culture_sync_time(t, R, 6, 0.9), 2 + 0.1 / 0.15, 1e-14);
  R[5] = 0.5;
  assert_true(isinf(es_culture_sync_time(t, R, 6, 0.9)));
  /* two groups of cells 100 um apart, each at its own frequency */
  es_culture_cells c;
  ES_ASSERT_OK(es_culture_cells_alloc(&c, 8, NULL));
  double f[8], phi[8], lab[8], loc[8];
  for (int i = 0; i < 8; i++) {
    c.x[i] = (i % 4) * 20 + (i >= 4) * 300, c.y[i] = 0, c.l[i] = 20;
    f[i] = i >= 4 ? 1.01 : 1.0;
    phi[i] = i >= 4 ? M_PI * (i % 2) : 0.1; /* group 2: anti-phase alternating */
  }
  size_t ncl, big;
  ES_ASSERT_OK(es_culture_clusters(&c, f, 25, 1e-3, lab, &ncl, &big, NULL));
  assert_int_equal(ncl, 2), assert_int_equal(big, 4);
  assert_true(lab[0] == 0 && lab[3] == 0 && lab[4] == 1 && lab[7] == 1);
  ES_ASSERT_OK(es_culture_local_order(&c, phi, 25, loc, NULL));
  ES_ASSERT_REL(loc[0], 1, 1e-14);                 /* cells 0, 1 in phase */
  ES_ASSERT_REL(loc[5], 1.0 / 3, 1e-14);           /* 4, 5, 6: two against one */
  ES_ASSERT_REL(es_culture_nearest_median(&c), 20, 1e-14);
  es_culture_cells_free(&c);
}

/* ---- threads, noise ---------------------------------------------------------------------- */
static void run_net(const es_culture_config *cfg, const es_culture_cells *c, double tmax, double *out) {
  es_culture_net *net;
  ES_ASSERT_OK(es_culture_net_build(&net, c, cfg, &LC, &Z, 8, &COMM, NULL));
  es_culture_state st;
  ES_ASSERT_OK(es_culture_state_init(net, c, &st, NULL));
  ES_ASSERT_OK(es_culture_advance(net, &COMM, &st, tmax, 1e-9, 0.5, NULL));
  ES_ASSERT_OK(es_culture_gather(net, &COMM, st.phi, out, NULL));
  es_culture_state_free(&st);
  es_culture_net_free(net);
}

static void test_threads(void **state) {
  (void)state;
  for (int geom = 0; geom < 2; geom++) {
    es_culture_config cfg = config(geom ? ES_GEOMETRY_FROZEN : ES_GEOMETRY_DYNAMIC, 1);
    es_culture_generator g = {geom ? 600 : 60, 700, 0.5, 20, 9};
    es_culture_cells c;
    ES_ASSERT_OK(es_culture_generate(&g, &cfg.pair, &c, NULL, NULL));
    es_culture_draw_omega(&c, 0.01, 4);
    double *a = malloc(c.n * sizeof(double)), *b = malloc(c.n * sizeof(double));
    int nt = omp_get_max_threads();
    omp_set_num_threads(1);
    run_net(&cfg, &c, 150, a);
    omp_set_num_threads(3);
    run_net(&cfg, &c, 150, b);
    omp_set_num_threads(nt);
    assert_memory_equal(a, b, c.n * sizeof(double));
    free(a), free(b);
    es_culture_cells_free(&c);
  }
}

static void test_noise_diffusion(void **state) {
  (void)state;
  /* uncoupled cells (scale 0): each phase diffuses with D_phi = D <Zy^2> */
  es_culture_config cfg = config(ES_GEOMETRY_FROZEN, 0);
  cfg.D = 1e-3, cfg.seed = 5, cfg.cutoff = 1; /* no pairs */
  es_culture_generator g = {2500, 300, 0, 20, 2};
  es_culture_cells c;
  ES_ASSERT_OK(es_culture_generate(&g, &cfg.pair, &c, NULL, NULL));
  double *a = malloc(c.n * sizeof(double)), T = 200;
  run_net(&cfg, &c, T, a);
  es_culture_net *net;
  ES_ASSERT_OK(es_culture_net_build(&net, &c, &cfg, &LC, &Z, 8, &COMM, NULL));
  double *om = malloc(c.n * sizeof(double));
  ES_ASSERT_OK(es_culture_net_omega(net, &COMM, om, NULL));
  double zy2 = 0;
  for (int k = 0; k < Z.n; k++) zy2 += Z.Zy[k] * Z.Zy[k];
  zy2 /= Z.n;
  double var = 0;
  for (size_t i = 0; i < c.n; i++) {
    double dev = a[i] - c.phi0[i] - om[i] * T;
    var += dev * dev;
  }
  var /= c.n;
  double want = 2 * cfg.D * zy2 * T;
  ES_LOG("phase variance %.4g against 2 D <Zy^2> t = %.4g (2500 cells)", var, want);
  /* the sample variance of 2500 normals: relative sd sqrt(2/2500) = 2.8 % */
  ES_ASSERT_REL(var, want, 0.1);
  es_culture_net_free(net);
  free(a), free(om);
  es_culture_cells_free(&c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_compliance_superposition),
      cmocka_unit_test(test_far_separable),
      cmocka_unit_test(test_tiers_against_pair),
      ES_TEST_CASE(dns_line, run_dns_case, &DNS_CASES[0]),
      ES_TEST_CASE(dns_triangle, run_dns_case, &DNS_CASES[1]),
      ES_TEST_CASE(dns_random_6, run_dns_case, &DNS_CASES[2]),
      ES_TEST_CASE(dns_random_12, run_dns_case, &DNS_CASES[3]),
      cmocka_unit_test(test_generator),
      cmocka_unit_test(test_check_defects),
      cmocka_unit_test(test_measurements),
      cmocka_unit_test(test_threads),
      cmocka_unit_test(test_noise_diffusion),
  };
  return cmocka_run_group_tests(tests, es_test_cycle_setup, es_test_cycle_teardown);
}

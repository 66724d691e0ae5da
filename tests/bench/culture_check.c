/* culture_check: the pair network against the direct simulation of N cells
 * through the full N x N compliance (doc/culture.md §7), the table of the
 * note: for N = 3 (a line, a triangle), 6 and 12 random cells at coupling
 * x10, frozen and dynamic geometry, on the bare and the self-response
 * cycle: the error of the initial drift rates (the slope of φ_i - φ_0 with
 * the within-cycle wiggle fitted out), and over a long run whether the
 * cells lock; where they do, the largest difference of the locked phase
 * differences; where they do not, the robust statistics (the spread of the
 * mean frequencies and the mean of R over the second half).
 * Not a test (it asserts nothing): run by `make culture-check`, which
 * writes $(DATA)/culture_check.md. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit.h>

#include "es_culture.h"
#include "es_gamma.h"
#include "es_limitcycle.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_selfcycle.h"

static es_culture_comm COMM = {&es_culture_comm_serial, NULL, 0, 1};

static void die(es_status s, const es_err *e) {
  if (s != ES_OK) {
    fprintf(stderr, "culture_check: %s\n", e->msg);
    exit(1);
  }
}

/* the slope of φ_i - φ_0 on [t_a, t_b] with three harmonics of the mean
 * frequency fitted out */
static double slope(const double *t, const double *ph, size_t ns, size_t i, double ta, double tb) {
  double Om = (ph[ns - 1] - ph[0]) / (t[ns - 1] - t[0]);
  size_t k0 = 0, k1 = ns;
  while (t[k0] < ta) k0++;
  while (k1 > 0 && t[k1 - 1] > tb) k1--;
  size_t m = k1 - k0;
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
    gsl_vector_set(y, k, ph[i * ns + k0 + k] - ph[k0 + k]);
  }
  double chi2;
  gsl_multifit_linear(X, y, c, cov, &chi2, w);
  double b = gsl_vector_get(c, 1);
  gsl_multifit_linear_free(w);
  gsl_matrix_free(X), gsl_matrix_free(cov), gsl_vector_free(y), gsl_vector_free(c);
  return b;
}

static double wrap(double x) { return x - 2 * M_PI * floor((x + M_PI) / (2 * M_PI)); }

typedef struct {
  double drift_err;   /* max |r_dns - r_net| / max |r_net| */
  int locked_dns, locked_net;
  double lock_diff;   /* max over i of |wrap((φi-φ0)_dns - (φi-φ0)_net)| at the end */
  double fsd_dns, fsd_net; /* sd of the mean frequencies over the second half */
  double Rm_dns, Rm_net;   /* mean R over the second half */
  double kappa;
} result;

/* locked: every φ_i - φ_0 moves by less than 0.1 rad over the last fifth */
static int locked(const double *t, const double *ph, size_t ns, size_t n) {
  size_t k0 = ns - ns / 5;
  for (size_t i = 1; i < n; i++) {
    double lo = INFINITY, hi = -INFINITY;
    for (size_t k = k0; k < ns; k++) {
      double d = ph[i * ns + k] - ph[k];
      lo = fmin(lo, d), hi = fmax(hi, d);
    }
    (void)t;
    if (hi - lo > 0.1) return 0;
  }
  return 1;
}

static void stats(const double *t, const double *ph, size_t ns, size_t n, double *fsd, double *Rm) {
  size_t h = ns / 2;
  double W = t[ns - 1] - t[h], s = 0, s2 = 0, R = 0;
  for (size_t i = 0; i < n; i++) {
    double f = (ph[i * ns + ns - 1] - ph[i * ns + h]) / W;
    s += f, s2 += f * f;
  }
  s /= n;
  *fsd = sqrt(fmax(0, s2 / n - s * s));
  for (size_t k = h; k < ns; k++) {
    double c = 0, q = 0;
    for (size_t i = 0; i < n; i++) c += cos(ph[i * ns + k]), q += sin(ph[i * ns + k]);
    R += hypot(c, q) / n;
  }
  *Rm = R / (ns - h);
}

static void make_cells(const char *name, int n, double density, const es_pair *tmpl,
                       es_culture_cells *c) {
  es_err e = {0};
  if (density > 0) {
    es_culture_generator g = {(size_t)n, density, 0.3, 20, 7};
    die(es_culture_generate(&g, tmpl, c, NULL, &e), &e);
    return;
  }
  if (!strcmp(name, "ring")) { /* n cells 50 um apart on a circle, along it: alike neighbourhoods */
    die(es_culture_cells_alloc(c, (size_t)n, &e), &e);
    double R = 50 / (2 * sin(M_PI / n));
    for (int i = 0; i < n; i++) {
      double a = 2 * M_PI * i / n;
      c->x[i] = R * cos(a), c->y[i] = R * sin(a), c->theta[i] = a + M_PI / 2, c->l[i] = 20;
    }
    es_culture_draw_phases(c, 5);
    return;
  }
  die(es_culture_cells_alloc(c, 3, &e), &e);
  for (int i = 0; i < 3; i++) c->l[i] = 20, c->phi0[i] = 1.0 * i;
  for (int i = 0; i < 3; i++) {
    if (!strcmp(name, "line")) {
      c->x[i] = 50 * i, c->y[i] = 0, c->theta[i] = M_PI / 2;
    } else {
      c->x[i] = 50 / sqrt(3) * cos(2 * M_PI * i / 3), c->y[i] = 50 / sqrt(3) * sin(2 * M_PI * i / 3);
      c->theta[i] = M_PI / 3 * i;
    }
  }
}

static result compare(const es_culture_cells *c, const es_culture_config *cfg, const es_limitcycle *lc,
                      const es_prc *z, double tshort, double tlong) {
  es_err e = {0};
  result r = {0};
  size_t n = c->n;
  for (int pass = 0; pass < 2; pass++) {
    double tm = pass ? tlong : tshort;
    size_t ns = pass ? (size_t)(tlong / 2) + 1 : (size_t)(tshort / 0.5) + 1;
    double *t = malloc(ns * sizeof(double)), *pd = malloc(n * ns * sizeof(double)),
           *pn = malloc(n * ns * sizeof(double)), *all = malloc(n * sizeof(double));
    es_culture_dns_config d = {tm, ns, 1e-10};
    long steps;
    die(es_culture_dns_run(c, cfg, lc, &d, t, pd, &steps, &e), &e);
    es_culture_net *net;
    die(es_culture_net_build(&net, c, cfg, lc, z, 8, &COMM, &e), &e);
    r.kappa = es_culture_net_stats(net)->kappa_collective;
    es_culture_state st;
    die(es_culture_state_init(net, c, &st, &e), &e);
    for (size_t k = 0; k < ns; k++) {
      die(es_culture_advance(net, &COMM, &st, t[k], 1e-10, 0.1, &e), &e);
      die(es_culture_gather(net, &COMM, st.phi, all, &e), &e);
      for (size_t i = 0; i < n; i++) pn[i * ns + k] = all[i];
    }
    if (!pass) {
      double T = 2 * M_PI / ((pd[ns - 1] - pd[0]) / tm), big = 0, worst = 0;
      for (size_t i = 1; i < n; i++) big = fmax(big, fabs(slope(t, pn, ns, i, 2 * T, tm)));
      for (size_t i = 1; i < n; i++)
        worst = fmax(worst, fabs(slope(t, pd, ns, i, 2 * T, tm) - slope(t, pn, ns, i, 2 * T, tm)));
      r.drift_err = worst / big;
    } else {
      r.locked_dns = locked(t, pd, ns, n), r.locked_net = locked(t, pn, ns, n);
      for (size_t i = 1; i < n; i++)
        r.lock_diff = fmax(r.lock_diff, fabs(wrap((pd[i * ns + ns - 1] - pd[ns - 1]) -
                                                   (pn[i * ns + ns - 1] - pn[ns - 1]))));
      stats(t, pd, ns, n, &r.fsd_dns, &r.Rm_dns);
      stats(t, pn, ns, n, &r.fsd_net, &r.Rm_net);
    }
    es_culture_state_free(&st);
    es_culture_net_free(net);
    free(t), free(pd), free(pn), free(all);
  }
  return r;
}

/* Many-body screening: the off-diagonal of the full N x N M⁻¹ against the
 * pair's m_ij = -M_ij/(M_ii M_jj - M_ij²), over the pairs whose |m_ij| is at
 * least 1 % of the largest: median and largest relative difference, and the
 * largest M_ij/M_ii. */
static void screening(const char *lab, const es_culture_cells *c, const es_pair *tmpl) {
  size_t n = c->n;
  double *M = malloc(n * n * sizeof(double)), *Mi = malloc(n * n * sizeof(double));
  double *rel = malloc(n * n * sizeof(double));
  es_culture_compliance(c, tmpl, NULL, M);
  memcpy(Mi, M, n * n * sizeof(double));
  gsl_matrix_view v = gsl_matrix_view_array(Mi, n, n);
  gsl_linalg_cholesky_decomp1(&v.matrix);
  gsl_linalg_cholesky_invert(&v.matrix);
  double big = 0, ratio = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      double det = M[i * n + i] * M[j * n + j] - M[i * n + j] * M[i * n + j];
      big = fmax(big, fabs(M[i * n + j] / det));
      ratio = fmax(ratio, fabs(M[i * n + j]) / M[i * n + i]);
    }
  size_t k = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i + 1; j < n; j++) {
      double det = M[i * n + i] * M[j * n + j] - M[i * n + j] * M[i * n + j], mp = -M[i * n + j] / det;
      if (fabs(mp) >= 0.01 * big) rel[k++] = fabs(Mi[i * n + j] - mp) / fabs(mp);
    }
  for (size_t a = 1; a < k; a++) /* insertion sort: k is small */
    for (size_t b = a; b > 0 && rel[b - 1] > rel[b]; b--) {
      double q = rel[b]; rel[b] = rel[b - 1], rel[b - 1] = q;
    }
  printf("| %s | %zu | %.3f | %.0f %% | %.0f %% |\n", lab, k, ratio, 100 * rel[k / 2], 100 * rel[k - 1]);
  free(M), free(Mi), free(rel);
}

int main(int argc, char **argv) {
  es_err e = {0};
  die(es_init(&e), &e);
  double tlong = argc > 1 ? atof(argv[1]) : 6000;
  es_params P;
  es_params_default(&P);
  es_limitcycle lc, lcs;
  es_prc z, zs;
  die(es_limitcycle_compute(&lc, P.mu, P.n, P.rtol, NULL, NULL, &e), &e);
  die(es_prc_adjoint(&lc, P.rtol, &z, &e), &e);
  struct {
    const char *name;
    int n;
    double density;
  } cases[] = {{"line", 3, 0}, {"triangle", 3, 0}, {"ring", 3, 0}, {"ring", 6, 0}, {"ring", 12, 0},
               {"random", 6, 200}, {"random", 12, 200}, {"random", 12, 300}};
  printf("The network against the N-cell simulation at coupling x10 (t_long = %g)\n\n", tlong);
  printf("| cells | geometry | cycle | kappa_coll | drift error | locked (dns, net) | locked: max |Δ(φi−φ0)| [rad] "
         "| sd of mean frequencies dns / net | ⟨R⟩ 2nd half dns / net |\n|---|---|---|---|---|---|---|---|---|\n");
  for (int geom = 0; geom < 2; geom++)
    for (int cyc = 0; cyc < 2; cyc++) {
      es_culture_config cfg = {0};
      es_params_pair(&cfg.pair, &P);
      cfg.pair.far_switch = 32;
      cfg.k = es_params_stiffness(&P);
      cfg.geometry = geom ? ES_GEOMETRY_DYNAMIC : ES_GEOMETRY_FROZEN;
      cfg.scale = 10, cfg.tolerance = 1e-2, cfg.self_shift = 1;
      const es_limitcycle *L = &lc;
      const es_prc *Zp = &z;
      es_selfcycle sc;
      if (cyc) {
        es_pair g;
        es_params_pair(&g, &P);
        es_selfcycle_init(&sc, &g, cfg.k, cfg.geometry);
        die(es_selfcycle_compute(&sc, P.mu, P.n, P.rtol, &lcs, &zs, &e), &e);
        L = &lcs, Zp = &zs;
      }
      for (size_t q = 0; q < sizeof cases / sizeof cases[0]; q++) {
        if (geom && (cases[q].n > 6 || cases[q].density > 0 && cases[q].n > 6)) continue; /* dynamic: small N */
        es_culture_cells c;
        make_cells(cases[q].name, cases[q].n, cases[q].density, &cfg.pair, &c);
        result r = compare(&c, &cfg, L, Zp, 160, tlong);
        char lab[64];
        if (cases[q].density > 0) snprintf(lab, sizeof lab, "%d random, %g/mm²", cases[q].n, cases[q].density);
        else snprintf(lab, sizeof lab, "%d, %s", cases[q].n, cases[q].name);
        char ld[32] = "–";
        if (r.locked_dns && r.locked_net) snprintf(ld, sizeof ld, "%.3f", r.lock_diff);
        printf("| %s | %s | %s | %.3g | %.2f %% | %s, %s | %s | %.2e / %.2e | %.3f / %.3f |\n", lab,
               geom ? "dynamic" : "frozen", cyc ? "self" : "bare", r.kappa, 100 * r.drift_err,
               r.locked_dns ? "yes" : "no", r.locked_net ? "yes" : "no", ld, r.fsd_dns, r.fsd_net,
               r.Rm_dns, r.Rm_net);
        fflush(stdout);
        es_culture_cells_free(&c);
      }
      if (cyc) es_prc_free(&zs), es_limitcycle_free(&lcs);
    }
  /* the screening of the pair coefficients by the other cells */
  printf("\nMany-body screening (frozen M): the off-diagonal of the N x N inverse against the pair's "
         "m_ij, over the pairs with |m_ij| >= 1 %% of the largest\n\n"
         "| dish | pairs | max M_ij/M_ii | median difference | largest |\n|---|---|---|---|---|\n");
  {
    es_pair tmpl;
    es_params_pair(&tmpl, &P);
    const double dens[] = {200, 300, 500, 800};
    for (int q = 0; q < 4; q++) {
      for (int nn = 12; nn <= 60; nn += 48) {
        es_culture_cells c;
        es_culture_generator g = {(size_t)nn, dens[q], 0.3, 20, 7};
        die(es_culture_generate(&g, &tmpl, &c, NULL, &e), &e);
        char lab[64];
        snprintf(lab, sizeof lab, "%d random, %g/mm²", nn, dens[q]);
        screening(lab, &c, &tmpl);
        es_culture_cells_free(&c);
      }
    }
  }
  /* the even part of a cell's Γ1: what a pair's Γ = Γ2 - Γ1 cancels */
  printf("\nThe even part of Γ1 (frozen, bare cycle): max|Γ1 even| / max|Γ1 odd| and Γ1(0) / max|Γ1 odd|\n\n"
         "| pair | d [µm] | even / odd | Γ1(0) / odd |\n|---|---|---|---|\n");
  {
    es_gamma_workspace *ws;
    die(es_gamma_workspace_alloc(&ws, &lc, &z, 8, &e), &e);
    const struct { const char *name; double t1, t2, d; } pc[] = {
        {"side by side (A)", M_PI / 2, M_PI / 2, 50}, {"collinear (B)", 0, 0, 50},
        {"perpendicular (C)", M_PI / 2, 0, 50}, {"side by side (A)", M_PI / 2, M_PI / 2, 150}};
    for (int q = 0; q < 4; q++) {
      es_pair g;
      es_params_pair(&g, &P);
      es_compliance_pair_set(&g, pc[q].t1, pc[q].t2, pc[q].d);
      die(es_gamma_compute(ws, &g, es_params_stiffness(&P), ES_GEOMETRY_FROZEN, 1, &e), &e);
      const es_gamma_result *r = es_gamma_workspace_result(ws);
      double ev = 0, od = 0;
      for (int k = 0; k < 256; k++) {
        double x = -M_PI + 2 * M_PI * k / 256, a = es_gamma_eval(r, 1, x, NULL), b = es_gamma_eval(r, 1, -x, NULL);
        ev = fmax(ev, fabs(a + b) / 2), od = fmax(od, fabs(a - b) / 2);
      }
      printf("| %s | %g | %.2f | %.2f |\n", pc[q].name, pc[q].d, ev / od, es_gamma_eval(r, 1, 0, NULL) / od);
    }
    es_gamma_workspace_free(ws);
  }
  es_prc_free(&z), es_limitcycle_free(&lc);
  return 0;
}

/* The fast state-map path against the reference computations it replaced:
 *  - the batched kernel (es_substrate_project_n, es_compliance_cross_grid)
 *    gives the same bits as the scalar es_substrate_project and
 *    es_compliance_cross, on both branches of the Bessel tables;
 *  - es_gamma_compute (batched M12) gives the same bits as the same method
 *    fed by the scalar interaction coefficient through es_gamma_compute_custom;
 *  - ΔΓ, Δφ* and the state of pinned configurations equal the values of the
 *    code before the speed work (1e-13 relative; they are in fact identical);
 *  - mirror cells computed both ways (no_symmetry) agree, and the map with
 *    the symmetry copies equals the map computed cell by cell: the computed
 *    cells bit for bit, the copies within the mirror bound (64 ε of the
 *    panel's largest ΔΓ), states identical.
 * Speed itself is measured by make bench, never here. */
#include "es_test.h"

#include <stdlib.h>
#include <string.h>

#include "es_compliance.h"
#include "es_gamma.h"
#include "es_greens.h"
#include "es_phase.h"
#include "es_params.h"
#include "es_stage.h"
#include "es_statemap.h"

#include "es_test_cycle.h"

static void test_kernel_batch_bits(void **state) {
  (void)state;
  es_substrate m = {.type = &es_greens_halfspace, .sigma = P.sigma, .nu = P.nu, .E = P.E};
  enum { N = 301 };
  double x[N], y[N], v[N], a[2] = {cos(0.3), sin(0.3)}, b[2] = {cos(2.2), sin(2.2)};
  /* X = r²/4σ² from 0 to ~170: the table (X < 64) and the asymptotic series */
  for (int i = 0; i < N; i++) {
    double r = 130.0 * i / (N - 1), phi = 0.37 * i;
    x[i] = r * cos(phi);
    y[i] = r * sin(phi);
  }
  es_substrate_project_n(&m, N, x, y, a, b, v);
  for (int i = 0; i < N; i++) assert_true(v[i] == es_substrate_project(&m, x[i], y[i], a, b));
  /* M12 at node pairs, direct (d/l < 8) and far-field path */
  es_pair g;
  es_params_pair(&g, &P);
  double X1[5] = {-1.9, -0.6, 0, 0.7, 2.0}, X2[4] = {-2.0, -0.1, 0.4, 1.9}, M12[20];
  double dl[3] = {2, 6, 9};
  for (int k = 0; k < 3; k++) {
    es_compliance_pair_set(&g, 0.4, 2.6, dl[k] * P.l);
    es_compliance_cross_grid(&g, 5, X1, 4, X2, M12);
    for (int i = 0; i < 5; i++)
      for (int j = 0; j < 4; j++) assert_true(M12[i * 4 + j] == es_compliance_cross(&g, X1[i], X2[j]));
  }
  ES_LOG("%d kernel values and 60 M12 values: batch == scalar bit for bit", N);
}

static es_status scalar_coefficient(void *ctx, double X1, double X2, double *mi, es_err *err) {
  double M[4], Minv[4];
  es_compliance_matrix(ctx, X1, X2, M);
  es_status s = es_compliance_inverse(M, Minv, err);
  *mi = Minv[1];
  return s;
}

/* The batch M12 changes nothing: the same method on the scalar coefficient
 * (M⁻¹)12 = -M12/det gives the same series bit for bit. */
static void test_fast_equals_scalar_path(void **state) {
  (void)state;
  es_gamma_workspace *fast = NULL, *ref = NULL;
  es_err err;
  assert_int_equal(es_gamma_workspace_alloc(&fast, &LC, &Z, P.cheb, &err), ES_OK);
  assert_int_equal(es_gamma_workspace_alloc(&ref, &LC, &Z, P.cheb, &err), ES_OK);
  es_pair g;
  es_params_pair(&g, &P);
  double k = es_params_stiffness(&P), dl[3] = {2.5, 6, 10};
  int cells = 0;
  for (int c = 0; c < 3; c++)
    for (int i = 0; i <= 6; i++)
      for (int j = 0; j <= 12; j++) {
        es_compliance_pair_set(&g, M_PI / 12 * i, M_PI / 12 * j, dl[c] * P.l);
        assert_int_equal(es_gamma_compute(fast, &g, k, ES_GEOMETRY_DYNAMIC, 1, &err), ES_OK);
        assert_int_equal(es_gamma_compute_custom(ref, &g, scalar_coefficient, &g, k,
                                                 ES_GEOMETRY_DYNAMIC, 1, &err), ES_OK);
        const es_gamma_result *a = es_gamma_workspace_result(fast), *b = es_gamma_workspace_result(ref);
        assert_true(a->dGamma == b->dGamma);
        assert_int_equal(a->state, b->state);
        assert_true(memcmp(&a->dphi_star, &b->dphi_star, sizeof(double)) == 0);
        assert_true(memcmp(a->gre, b->gre, sizeof(double) * (size_t)a->nmodes) == 0);
        assert_true(memcmp(a->gim, b->gim, sizeof(double) * (size_t)a->nmodes) == 0);
        cells++;
      }
  ES_LOG("%d configurations: batched and scalar coefficient give identical series", cells);
  es_gamma_workspace_free(fast);
  es_gamma_workspace_free(ref);
}

/* ΔΓ, Δφ* and state printed (%.17g) by the code before the speed work
 * (commit 6b4b3ac, default parameters, n = 128, degree 8). */
static void test_unchanged_values(void **state) {
  (void)state;
  static const double pin[5][6] = {
      {M_PI / 2, M_PI / 2, 2, 9.4413223249142567e-05, -4.4408920985006262e-16, 0},
      {0, 0, 2.5, 0.00050450838838999831, 8.8817841970012523e-16, 0},
      {M_PI / 2, 0, 2, 0.00034926969574945981, 3.1415926535897922, 1},
      {0.3, 1.2, 10, 2.603644960919298e-06, 3.1415926535897931, 1},
      {0.7, 2.1, 2.5, 9.5936224592007424e-05, 8.8817841970012523e-16, 0}};
  es_gamma_workspace *ws = NULL;
  es_err err;
  assert_int_equal(es_gamma_workspace_alloc(&ws, &LC, &Z, P.cheb, &err), ES_OK);
  es_pair g;
  es_params_pair(&g, &P);
  for (int c = 0; c < 5; c++) {
    es_compliance_pair_set(&g, pin[c][0], pin[c][1], pin[c][2] * P.l);
    assert_int_equal(es_gamma_compute(ws, &g, es_params_stiffness(&P), ES_GEOMETRY_DYNAMIC, 1, &err),
                     ES_OK);
    const es_gamma_result *r = es_gamma_workspace_result(ws);
    ES_LOG("pinned %d: dGamma %.17g (before %.17g), rel diff %.2g", c, r->dGamma, pin[c][3],
           fabs(r->dGamma / pin[c][3] - 1));
    ES_ASSERT_REL(r->dGamma, pin[c][3], 1e-13);
    /* the roots at 0 and π are rounding-level; 1e-13 rad is far inside the
     * 0.1 rad of the classification */
    ES_ASSERT_ABS(fabs(es_phase_wrap(r->dphi_star - pin[c][4])), 0, 1e-13);
    assert_int_equal((int)r->state, (int)pin[c][5]);
  }
  es_gamma_workspace_free(ws);
}

static void maps(double d_over_l, int n1, int n2, es_statemap *sym, es_statemap *all) {
  es_statemap_config cfg;
  es_err err;
  assert_int_equal(es_stage_statemap_config(&P, &cfg, &err), ES_OK);
  assert_int_equal(es_statemap_compute(&cfg, &LC, &Z, d_over_l * P.l, n1, n2, NULL, NULL, sym, &err),
                   ES_OK);
  cfg.no_symmetry = 1;
  assert_int_equal(es_statemap_compute(&cfg, &LC, &Z, d_over_l * P.l, n1, n2, NULL, NULL, all, &err),
                   ES_OK);
}

/* Mirror cells computed independently differ by the rounding of Γ2 - Γ1,
 * which cancels most where ΔΓ is smallest: the bound is relative to the
 * panel's largest ΔΓ, 64 ε of it (measured on the 1° maps: 8.7 ε at
 * d/l = 2.5, 37 ε at d/l = 6; on this 5° grid less), plus 1e-12 of the
 * cell's own ΔΓ. */
static double mirror_bound(const es_statemap *m, size_t c) {
  double big = 0;
  for (size_t i = 0; i < (size_t)m->n1 * m->n2; i++) big = fmax(big, m->dGamma[i]);
  return 64 * ES_EPS * big + 1e-12 * m->dGamma[c];
}

static void test_mirror_cells(void **state) {
  (void)state;
  double dl[2] = {2.5, 6};
  for (int k = 0; k < 2; k++) {
    es_statemap sym, all;
    int n1 = 19, n2 = 37; /* 5° in both angles: mirror images are grid cells */
    maps(dl[k], n1, n2, &sym, &all);
    double worst_mirror = 0, worst_copy = 0;
    long identical = 0, pairs = 0;
    for (int i = 0; i < n1; i++)
      for (int j = 0; j < n2; j++) {
        size_t a = (size_t)i * n2 + j;
        /* exchange (θ2 <= π/2) and exchange with reflection (θ2 >= π/2):
         * the labels swap, Δφ* changes sign */
        int im[2][2] = {{j, i}, {n2 - 1 - j, n2 - 1 - i}};
        int ok[2] = {j <= n1 - 1, j >= n1 - 1};
        for (int t = 0; t < 2; t++) {
          if (!ok[t]) continue;
          size_t b = (size_t)im[t][0] * n2 + im[t][1];
          assert_int_equal(all.state[a], all.state[b]);
          double e = fabs(all.dGamma[a] - all.dGamma[b]);
          assert_true(e <= mirror_bound(&all, a));
          worst_mirror = fmax(worst_mirror, e / all.dGamma[a]);
          if (all.state[a] != ES_STATE_INTERMEDIATE)
            ES_ASSERT_ABS(fabs(es_phase_wrap(all.dphi_star[b] + all.dphi_star[a])), 0, 1e-12);
          /* the symmetric map is exactly mirror-symmetric */
          assert_true(sym.dGamma[a] == sym.dGamma[b]);
          assert_int_equal(sym.state[a], sym.state[b]);
          pairs++;
        }
        /* against the cell computed on its own */
        assert_int_equal(sym.state[a], all.state[a]);
        double e = fabs(sym.dGamma[a] - all.dGamma[a]);
        assert_true(e <= mirror_bound(&all, a));
        worst_copy = fmax(worst_copy, e / all.dGamma[a]);
        identical += sym.dGamma[a] == all.dGamma[a];
      }
    ES_LOG("d/l = %g: %ld mirror pairs, computed both ways max |ΔΓ_a/ΔΓ_b - 1| = %.2g; symmetric "
           "map: %ld of %d cells bitwise equal to the cell computed alone, the rest within %.2g",
           dl[k], pairs, worst_mirror, identical, n1 * n2, worst_copy);
    assert_true(identical * 2 > (long)n1 * n2); /* every orbit's first cell is computed */
    es_statemap_free(&sym);
    es_statemap_free(&all);
  }
}

ES_TEST_MAIN(es_test_cycle_setup, es_test_cycle_teardown, test_kernel_batch_bits,
             test_fast_equals_scalar_path, test_unchanged_values, test_mirror_cells)

/* Tests of es_statemap and es_decay: the symmetries of the state map cell by
 * cell, the frozen geometry (no intermediate cells), stability of the counts
 * under grid refinement, and the far-field d⁻³ law of ΔΓ. */
#include "es_test.h"

#include <stdlib.h>

#include "es_decay.h"
#include "es_gamma.h"
#include "es_limitcycle.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_stage.h"
#include "es_statemap.h"

#include "es_test_cycle.h"

/* every_cell: compute mirror cells too (no_symmetry), as the symmetry test
 * needs; otherwise the map copies them as bin/statemap does */
static int every_cell;

static void map(es_statemap *m, es_geometry geom, double d_over_l, int n1, int n2) {
  es_params p = P;
  p.geometry = geom;
  es_err err;
  es_statemap_config cfg;
  int st = es_stage_statemap_config(&p, &cfg, &err);
  cfg.no_symmetry = every_cell;
  if (st != ES_OK ||
      es_statemap_compute(&cfg, &LC, &Z, d_over_l * p.l, n1, n2, NULL, NULL, m, &err) != ES_OK) {
    print_error("%s\n", err.msg);
    fail();
  }
}

/* Compares cell (i, j) with its image (i2, j2); flip: the image exchanges the
 * cells, so Δφ* changes sign. */
static void same_cell(const es_statemap *m, int i, int j, int i2, int j2, int flip) {
  int n2 = m->n2;
  size_t a = (size_t)i * n2 + j, b = (size_t)i2 * n2 + j2;
  if (m->state[a] != m->state[b]) {
    print_error("state (%d,%d) = %d but image (%d,%d) = %d\n", i, j, m->state[a], i2, j2,
                m->state[b]);
    fail();
  }
  ES_ASSERT_REL(m->dGamma[b], m->dGamma[a], 1e-9);
  if (m->state[a] != ES_STATE_INTERMEDIATE) {
    double want = flip ? -m->dphi_star[a] : m->dphi_star[a];
    ES_ASSERT_ABS(fabs(es_phase_wrap(m->dphi_star[b] - want)), 0, 1e-9);
  }
}

/* On the 5° grid the images of the paper's symmetries are grid cells:
 * exchange (θ1, θ2) -> (θ2, θ1) for θ2 <= π/2, exchange with reflection
 * (θ1, θ2) -> (π - θ2, π - θ1) for θ2 >= π/2, and reflection
 * (θ1, θ2) -> (π - θ1, π - θ2) ≡ (θ1, π - θ2) on the columns θ1 = 0, π/2. */
static void test_symmetries(void **state) {
  (void)state;
  es_statemap m;
  every_cell = 1;
  map(&m, ES_GEOMETRY_DYNAMIC, 2.5, 19, 37);
  every_cell = 0;
  int checked = 0;
  for (int i = 0; i < 19; i++)
    for (int j = 0; j < 37; j++) {
      if (j <= 18) same_cell(&m, i, j, j, i, 1), checked++;
      if (j >= 18) same_cell(&m, i, j, 36 - j, 36 - i, 1), checked++;
      if (i == 0 || i == 18) same_cell(&m, i, j, i, 36 - j, 0), checked++;
    }
  ES_LOG("%d symmetric images agree (state, dGamma to 1e-9, dphi*); counts %ld/%ld/%ld", checked,
         m.counts[0], m.counts[1], m.counts[2]);
  es_statemap_free(&m);
}

/* Frozen geometry: Γ = m·H(Δφ) with one fixed odd H, so every cell is in-phase
 * or anti-phase by the sign of m; no intermediate cell. */
static void test_frozen_has_no_intermediate(void **state) {
  (void)state;
  double dl[] = {2.5, 6};
  for (int k = 0; k < 2; k++) {
    es_statemap m;
    map(&m, ES_GEOMETRY_FROZEN, dl[k], 46, 91);
    ES_LOG("frozen d/l = %g: in-phase %ld, anti-phase %ld, intermediate %ld", dl[k], m.counts[0],
           m.counts[1], m.counts[2]);
    assert_int_equal(m.counts[2], 0);
    assert_true(m.counts[0] > 0 && m.counts[1] > 0);
    es_statemap_free(&m);
  }
}

static void test_counts_under_refinement(void **state) {
  (void)state;
  int grids[][2] = {{23, 45}, {46, 91}, {91, 181}};
  double f[3][3];
  for (int g = 0; g < 3; g++) {
    es_statemap m;
    map(&m, ES_GEOMETRY_DYNAMIC, 2.5, grids[g][0], grids[g][1]);
    double n = (double)m.n1 * m.n2;
    for (int s = 0; s < 3; s++) f[g][s] = m.counts[s] / n;
    ES_LOG("grid %3d x %3d: in-phase %.4f, anti-phase %.4f, intermediate %.5f", grids[g][0],
           grids[g][1], f[g][0], f[g][1], f[g][2]);
    es_statemap_free(&m);
  }
  /* area fractions converge: the boundary is a curve, its cells a fraction
   * O(grid spacing) of the map */
  for (int s = 0; s < 2; s++) {
    ES_ASSERT_ABS(f[1][s], f[2][s], 0.02);
    ES_ASSERT_ABS(f[0][s], f[2][s], 0.04);
  }
}

/* ΔΓ d³ approaches the far-field constant like (l/d)² and the local slope -3. */
static void test_decay_far_field(void **state) {
  (void)state;
  es_decay o;
  es_err err;
  es_pair pair;
  es_params_pair(&pair, &P);
  es_gamma_config coupling = es_params_gamma_config(&P);
  assert_int_equal(es_decay_compute(&pair, &coupling, &LC, &Z, 2 * P.l, 1e4 * P.l, 9, &o, &err),
                   ES_OK);
  for (int s = 0; s < ES_DECAY_SCENES; s++) {
    double prev = INFINITY;
    for (int i = 0; i < o.nd; i++) {
      double ratio = o.dGamma[s][i] / o.far_field[s][i];
      ES_LOG("scene %c d/l = %9.2f: dGamma d^3 / C = %.12f, slope %.8f", 'A' + s, o.d[i] / P.l,
             ratio, o.slope[s][i]);
      double dev = fabs(ratio - 1);
      if (i >= 3) assert_true(dev < prev || dev < 1e-10); /* monotone approach */
      prev = dev;
    }
    ES_ASSERT_REL(o.dGamma[s][o.nd - 1], o.far_field[s][o.nd - 1], 1e-7);
    ES_ASSERT_ABS(o.slope[s][o.nd - 1], -3, 1e-6);
  }
  /* the decay is faster for scene A, as its leading angular factor is smallest */
  assert_true(o.far_constant[0] < o.far_constant[2] && o.far_constant[2] < o.far_constant[1]);
  es_decay_free(&o);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_symmetries),
      cmocka_unit_test(test_frozen_has_no_intermediate),
      cmocka_unit_test(test_counts_under_refinement),
      cmocka_unit_test(test_decay_far_field),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}

/* Tests of es_energy: H_X and H_F against their closed frozen forms and
 * against direct sums over all node pairs (dynamic geometry), the symmetry
 * H(Δφ) = H(−Δφ) (and its exchange form for θ1 ≠ θ2), the opposite
 * energetic states of H_X and H_F in the frozen geometry, the gradient split
 * of Zy (gradient + remainder = full Γ, the frozen gradient identity
 * Γ_grad = −(2c/k) H_X', the isochronous limit c → 0), multistability and
 * the energetic maps. */
#include "es_test.h"

#include <stdlib.h>
#include <string.h>

#include "es_compliance.h"
#include "es_energy.h"
#include "es_gamma.h"
#include "es_limitcycle.h"
#include "es_params.h"
#include "es_prc.h"

#include "es_test_cycle.h"
#include "es_test_gamma.h"

static es_pair pair_at(double t1, double t2, double d) {
  es_pair g;
  es_params_pair(&g, &P);
  es_compliance_pair_set(&g, t1, t2, d);
  return g;
}

static es_energy_workspace *energy(const es_limitcycle *lc, const es_pair *g, es_geometry geom) {
  es_energy_workspace *ws = NULL;
  es_err err;
  if (es_energy_workspace_alloc(&ws, lc, P.cheb, &err) != ES_OK ||
      es_energy_compute(ws, g, es_params_stiffness(&P), geom, &err) != ES_OK) {
    print_error("%s\n", err.msg);
    fail();
  }
  return ws;
}

/* Frozen: H_X − const = (M⁻¹)12 C(Δφ), H_F − const = M12 k² C(Δφ), C by a
 * direct sum over the nodes; and the full H against es_energy_compute_nodal.
 * Both sides are sums of n terms of the same size: rounding ~ n ε relative
 * to the cross term's amplitude |m| C(0). */
static void test_frozen_closed_form(void **state) {
  (void)state;
  double angles[3][3] = {{M_PI / 2, M_PI / 2, 40}, {0, 0, 50}, {M_PI / 2, 0, 40}};
  int n = LC.n;
  double *C = malloc(sizeof(double) * 3 * (size_t)n), *HX = C + n, *HF = HX + n;
  double k = es_params_stiffness(&P);
  for (int s = 0; s < 3; s++) {
    es_pair g = pair_at(angles[s][0], angles[s][1], angles[s][2]);
    es_energy_workspace *ws = energy(&LC, &g, ES_GEOMETRY_FROZEN);
    const es_energy_result *r = es_energy_workspace_result(ws);
    double M[4], Mi[4];
    es_err err;
    es_compliance_matrix(&g, 0, 0, M);
    ES_ASSERT_OK(es_compliance_inverse(M, Mi, &err));
    for (int j = 0; j < n; j++) {
      double sum = 0;
      for (int i = 0; i < n; i++) sum += LC.x[i] * LC.x[(i + j) % n];
      C[j] = sum / n;
    }
    ES_ASSERT_OK(es_energy_compute_nodal(&LC, &g, k, ES_GEOMETRY_FROZEN, HX, HF, &err));
    double ex = 0, ef = 0, enx = 0, enf = 0;
    for (int j = 0; j < n; j++) {
      double x = 2 * M_PI * j / n;
      double hx = es_energy_eval(r, ES_ENERGY_HX, x, NULL) - r->constant[ES_ENERGY_HX];
      double hf = es_energy_eval(r, ES_ENERGY_HF, x, NULL) - r->constant[ES_ENERGY_HF];
      ex = fmax(ex, fabs(hx - Mi[1] * C[j]) / fabs(Mi[1] * C[0]));
      ef = fmax(ef, fabs(hf - M[1] * k * k * C[j]) / fabs(M[1] * k * k * C[0]));
      enx = fmax(enx, fabs(es_energy_eval(r, ES_ENERGY_HX, x, NULL) - HX[j]) / fabs(Mi[1] * C[0]));
      enf = fmax(enf, fabs(es_energy_eval(r, ES_ENERGY_HF, x, NULL) - HF[j]) / fabs(M[1] * k * k * C[0]));
    }
    ES_LOG("frozen scene %d: closed form H_X %.2e, H_F %.2e; nodal full H_X %.2e, H_F %.2e "
           "(of the cross amplitude)", s, ex, ef, enx, enf);
    assert_true(ex <= 4 * n * ES_EPS);
    assert_true(ef <= 4 * n * ES_EPS);
    /* the full H carries the constant (1/κ_inter ~ 10²–10³ times the cross term) */
    double big = (fabs(Mi[0]) + fabs(Mi[3])) / fabs(Mi[1]);
    assert_true(enx <= 4 * n * ES_EPS * big);
    assert_true(enf <= 4 * n * ES_EPS * (fabs(M[0]) + fabs(M[3])) / fabs(M[1]));
    /* H(0) − H(π) = 2 m C(0) exactly by half-wave symmetry */
    ES_ASSERT_REL(r->in_minus_anti[ES_ENERGY_HX], 2 * Mi[1] * C[0], 4 * n * ES_EPS);
    ES_ASSERT_REL(r->in_minus_anti[ES_ENERGY_HF], 2 * M[1] * k * k * C[0], 4 * n * ES_EPS);
    /* opposite signs of M12 and (M⁻¹)12 = −M12/det (det > 0): opposite states */
    assert_true(r->state[0] != ES_STATE_INTERMEDIATE);
    assert_int_equal(r->state[0] + r->state[1], 1);
    es_energy_workspace_free(ws);
  }
  free(C);
}

/* Dynamic geometry: the Chebyshev form against the direct sums over all n²
 * node pairs. The bound 1e-9 of the cross amplitude is what degree 8
 * interpolation of the smooth M(X1, X2) X1 X2 gives (measured 1e-12–1e-11,
 * logged); it is far below the 0.1 rad rule's needs. */
static void test_dynamic_nodal(void **state) {
  (void)state;
  double angles[4][3] = {{M_PI / 2, M_PI / 2, 40}, {0, 0, 50}, {M_PI / 2, 0, 40}, {0.3, 2.2, 50}};
  int n = LC.n;
  double *HX = malloc(sizeof(double) * 2 * (size_t)n), *HF = HX + n;
  for (int s = 0; s < 4; s++) {
    es_pair g = pair_at(angles[s][0], angles[s][1], angles[s][2]);
    es_energy_workspace *ws = energy(&LC, &g, ES_GEOMETRY_DYNAMIC);
    const es_energy_result *r = es_energy_workspace_result(ws);
    es_err err;
    ES_ASSERT_OK(es_energy_compute_nodal(&LC, &g, es_params_stiffness(&P), ES_GEOMETRY_DYNAMIC,
                                         HX, HF, &err));
    double amp[2] = {fabs(r->in_minus_anti[0]), fabs(r->in_minus_anti[1])}, e[2] = {0, 0};
    for (int j = 0; j < n; j++) {
      double x = 2 * M_PI * j / n;
      e[0] = fmax(e[0], fabs((es_energy_eval(r, 0, x, NULL) - es_energy_eval(r, 0, 0, NULL)) -
                             (HX[j] - HX[0])) / amp[0]);
      e[1] = fmax(e[1], fabs((es_energy_eval(r, 1, x, NULL) - es_energy_eval(r, 1, 0, NULL)) -
                             (HF[j] - HF[0])) / amp[1]);
    }
    /* the constants agree too (relative to the full energy) */
    ES_ASSERT_REL(es_energy_eval(r, 0, 0, NULL), HX[0], 1e-12);
    ES_ASSERT_REL(es_energy_eval(r, 1, 0, NULL), HF[0], 1e-12);
    ES_LOG("dynamic config %d: Δφ-dependence vs nodal: H_X %.2e, H_F %.2e of H(0) - H(pi)", s,
           e[0], e[1]);
    assert_true(e[0] < 1e-9);
    assert_true(e[1] < 1e-9);
    es_energy_workspace_free(ws);
  }
  free(HX);
}

/* H(Δφ) = H(−Δφ): exact for the frozen geometry (C is even) and for θ1 = θ2;
 * with θ1 ≠ θ2 in the dynamic geometry exchanging the cells maps
 * H(Δφ; θ1, θ2) to H(−Δφ; θ2, θ1). Bound: rounding of the sums (the node
 * values of M12(X1, X2) and M12(X2, X1) differ by the ordering of its four
 * terms), 1e3 ε of the amplitude. */
static void test_symmetry(void **state) {
  (void)state;
  double cases[4][3] = {{M_PI / 2, M_PI / 2, 40}, {0, 0, 50}, {0.7, 0.7, 45}, {M_PI / 2, 0, 40}};
  for (int s = 0; s < 4; s++)
    for (int geom = 0; geom < 2; geom++) {
      es_pair g = pair_at(cases[s][0], cases[s][1], cases[s][2]);
      es_pair gx = pair_at(cases[s][1], cases[s][0], cases[s][2]);
      es_energy_workspace *ws = energy(&LC, &g, (es_geometry)geom);
      es_energy_workspace *wx = energy(&LC, &gx, (es_geometry)geom);
      const es_energy_result *r = es_energy_workspace_result(ws);
      const es_energy_result *rx = es_energy_workspace_result(wx);
      int same = cases[s][0] == cases[s][1] || geom == ES_GEOMETRY_FROZEN;
      for (int e = 0; e < 2; e++) {
        double amp = fabs(r->in_minus_anti[e]), worst = 0;
        for (int i = 1; i < 50; i++) {
          double x = 0.0637 * i;
          const es_energy_result *o = same ? r : rx;
          worst = fmax(worst, fabs(es_energy_eval(r, e, x, NULL) - es_energy_eval(o, e, -x, NULL)));
        }
        if (!(worst <= 1e3 * ES_EPS * amp))
          print_error("case %d geometry %d energy %d: asymmetry %.3g of %.3g\n", s, geom, e,
                      worst, amp);
        assert_true(worst <= 1e3 * ES_EPS * amp);
      }
      es_energy_workspace_free(ws);
      es_energy_workspace_free(wx);
    }
}

static es_energy_split_workspace *split(const es_limitcycle *lc, const es_prc *z) {
  es_energy_split_workspace *sw = NULL;
  es_err err;
  if (es_energy_split_alloc(&sw, lc, z, P.cheb, &err) != ES_OK) {
    print_error("%s\n", err.msg);
    fail();
  }
  return sw;
}

/* Γ is linear in Zy: Γ_grad + Γ_⊥ = Γ, coefficient by coefficient, to the
 * rounding of the correlation sums (64 ε of the largest coefficient). */
static void test_split_sum(void **state) {
  (void)state;
  es_energy_split_workspace *sw = split(&LC, &Z);
  double cases[3][2] = {{M_PI / 2, M_PI / 2}, {0, 0}, {M_PI / 2, 0}};
  for (int s = 0; s < 3; s++)
    for (int geom = 0; geom < 2; geom++) {
      es_pair g = pair_at(cases[s][0], cases[s][1], 45);
      es_energy_split sp;
      es_err err;
      ES_ASSERT_OK(es_energy_split_compute(sw, &g, es_params_stiffness(&P), (es_geometry)geom,
                                           1.0, NULL, &sp, &err));
      const es_gamma_result *r = es_energy_split_gamma(sw, 0), *rg = es_energy_split_gamma(sw, 1),
                            *rp = es_energy_split_gamma(sw, 2);
      double big = 0, worst = 0;
      for (int m = 0; m < r->nmodes; m++) big = fmax(big, fabs(r->gre[m]) + fabs(r->gim[m]));
      for (int m = 0; m < r->nmodes; m++) {
        worst = fmax(worst, fabs(rg->gre[m] + rp->gre[m] - r->gre[m]));
        worst = fmax(worst, fabs(rg->gim[m] + rp->gim[m] - r->gim[m]));
      }
      assert_true(worst <= 64 * ES_EPS * big);
      ES_ASSERT_REL(sp.slope_grad + sp.slope_perp, sp.slope, 1e3 * ES_EPS);
    }
  es_energy_split_free(sw);
}

/* Frozen geometry: with Zy = c dX̂0/dψ, Γ = −(2c/k) dH_X/dΔφ. Our dX̂0/dψ is
 * y/Ω0 on the nodes, the derivative of H_X the spectral one of the sampled
 * cycle: they agree to the cycle's spectral truncation at n = 128 (es_gamma
 * converges in n to 3e-14 of ΔΓ), bound 1e-11 of max |Γ_grad|. */
static void test_gradient_identity(void **state) {
  (void)state;
  es_energy_split_workspace *sw = split(&LC, &Z);
  double k = es_params_stiffness(&P);
  double cases[3][2] = {{M_PI / 2, M_PI / 2}, {0, 0}, {M_PI / 2, 0}};
  for (int s = 0; s < 3; s++) {
    es_pair g = pair_at(cases[s][0], cases[s][1], 45);
    es_energy_workspace *ws = energy(&LC, &g, ES_GEOMETRY_FROZEN);
    const es_energy_result *en = es_energy_workspace_result(ws);
    es_energy_split sp;
    es_err err;
    ES_ASSERT_OK(es_energy_split_compute(sw, &g, k, ES_GEOMETRY_FROZEN, 1.0, en, &sp, &err));
    const es_gamma_result *rg = es_energy_split_gamma(sw, 1);
    double worst = 0, big = fmax(fabs(rg->Gamma_max), fabs(rg->Gamma_min));
    for (int i = 0; i < 64; i++) {
      double x = -M_PI + 2 * M_PI * i / 64, dh;
      es_energy_eval(en, ES_ENERGY_HX, x, &dh);
      worst = fmax(worst, fabs(es_gamma_eval(rg, 0, x, NULL) - (-2 * sp.c / k) * dh));
    }
    ES_LOG("gradient identity, scene %d: %.2e of max |Gamma_grad|", s, worst / big);
    assert_true(worst <= 1e-11 * big);
    es_energy_workspace_free(ws);
  }
  es_energy_split_free(sw);
}

/* The isochronous limit: for μ → 0 the cycle is harmonic, Zy ∝ X̂0 is
 * orthogonal to dX̂0/dψ, and the projection is O(μ): cosine(2μ)/cosine(μ)
 * → 2 (leading order; the next correction is O(μ²), bound 1 %). */
static void test_isochronous(void **state) {
  (void)state;
  double cosv[2], cv[2];
  for (int i = 0; i < 2; i++) {
    es_limitcycle lc = {0};
    es_prc z = {0};
    es_err err;
    ES_ASSERT_OK(es_limitcycle_compute(&lc, 0.01 * (i + 1), 128, 1e-12, NULL, NULL, &err));
    ES_ASSERT_OK(es_prc_adjoint(&lc, 1e-12, &z, &err));
    ES_ASSERT_OK(es_energy_split_prc(&lc, &z, &cv[i], &cosv[i], NULL, NULL, &err));
    es_prc_free(&z);
    es_limitcycle_free(&lc);
  }
  ES_LOG("isochronous limit: mu = 0.01: c = %.4e, cosine = %.4e; mu = 0.02: cosine = %.4e",
         cv[0], cosv[0], cosv[1]);
  assert_true(fabs(cosv[0]) < 0.02);
  ES_ASSERT_REL(cosv[1] / cosv[0], 2.0, 0.01);
  /* at μ = 1 (the fixture) the projection is far from zero */
  double c, cosine;
  es_err err;
  ES_ASSERT_OK(es_energy_split_prc(&LC, &Z, &c, &cosine, NULL, NULL, &err));
  assert_true(fabs(cosine) > 0.1);
}

/* Γ = -2 im sin(m x), set by hand. */
static const es_gamma_result *synthetic(es_gamma_workspace *ws, int m, double im) {
  return es_test_gamma_synthetic(ws, 0, m, 0, im);
}

static void test_multistable(void **state) {
  (void)state;
  es_gamma_workspace *ws = es_test_gamma_workspace(&LC, &Z, 4);
  assert_int_equal(es_energy_multistable(synthetic(ws, 1, 0.5)), 0);  /* -sin x: 0 only */
  assert_int_equal(es_energy_multistable(synthetic(ws, 1, -0.5)), 0); /* sin x: π only */
  assert_int_equal(es_energy_multistable(synthetic(ws, 2, 0.5)), 1);  /* -sin 2x: 0 and π */
  assert_int_equal(es_energy_multistable(synthetic(ws, 2, -0.5)), 1); /* sin 2x: ±π/2 */
  es_gamma_workspace_free(ws);
}

/* The map's cells are es_energy_compute's at the statemap grid angles; the
 * frozen map has H_X and H_F opposite everywhere. */
static void test_map(void **state) {
  (void)state;
  es_energy_map_config cfg;
  memset(&cfg, 0, sizeof cfg);
  es_params_pair(&cfg.pair, &P);
  cfg.k = es_params_stiffness(&P);
  cfg.cheb = P.cheb;
  cfg.coupling_scale = 1;
  for (int geom = 0; geom < 2; geom++) {
    cfg.geometry = (es_geometry)geom;
    es_energy_map m;
    es_err err;
    ES_ASSERT_OK(es_energy_map_compute(&cfg, &LC, &Z, 50, 4, 5, &m, &err));
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 5; j++) {
        int c = i * 5 + j;
        es_pair g = pair_at(m.theta1[i], m.theta2[j], 50);
        es_energy_workspace *ws = energy(&LC, &g, (es_geometry)geom);
        const es_energy_result *r = es_energy_workspace_result(ws);
        assert_int_equal(m.state_HX[c], r->state[0]);
        assert_int_equal(m.state_HF[c], r->state[1]);
        assert_true(m.HX_in_minus_anti[c] == r->in_minus_anti[0]);
        if (geom == ES_GEOMETRY_FROZEN) assert_int_equal(m.state_HX[c] + m.state_HF[c], 1);
        es_energy_workspace_free(ws);
      }
    ES_ASSERT_REL(es_energy_agreement(m.state_HX, m.state_HX, NULL, 20), 1.0, 0);
    es_energy_map_free(&m);
  }
  signed char a[4] = {0, 1, 1, 2}, b[4] = {0, 0, 1, 2}, skip[4] = {0, 1, 0, 0};
  ES_ASSERT_REL(es_energy_agreement(a, b, NULL, 4), 0.75, 0);
  ES_ASSERT_REL(es_energy_agreement(a, b, skip, 4), 1.0, 0);
  signed char all[4] = {1, 1, 1, 1};
  assert_true(isnan(es_energy_agreement(a, b, all, 4)));
}

static void test_bad_input(void **state) {
  (void)state;
  es_energy_workspace *ws = NULL;
  es_err err;
  es_err_clear(&err);
  assert_int_equal(es_energy_workspace_alloc(&ws, &LC, 0, &err), ES_EINVAL);
  assert_int_equal(strncmp(err.msg, "cheb: ", 6), 0); /* the quantity; the CLI shows --cheb */
  assert_null(ws);
  ES_ASSERT_OK(es_energy_workspace_alloc(&ws, &LC, 8, &err));
  es_pair g = pair_at(0, 0, 50);
  assert_int_equal(es_energy_compute(ws, &g, 0.0, ES_GEOMETRY_FROZEN, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "stiffness"));
  es_energy_workspace_free(ws);
  es_energy_map m;
  es_energy_map_config cfg;
  memset(&cfg, 0, sizeof cfg);
  es_params_pair(&cfg.pair, &P);
  cfg.k = 1;
  cfg.cheb = 8;
  assert_int_equal(es_energy_map_compute(&cfg, &LC, NULL, 50, 1, 5, &m, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "angle grid"));
}

ES_TEST_MAIN(es_test_cycle_setup, es_test_cycle_teardown, test_frozen_closed_form,
             test_dynamic_nodal, test_symmetry, test_split_sum, test_gradient_identity,
             test_isochronous, test_multistable, test_map, test_bad_input)

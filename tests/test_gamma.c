/* Tests of es_gamma: root finding on synthetic series, the structure of Γ
 * (odd in frozen geometry, exchange symmetry), the paper's scene states,
 * agreement of the Chebyshev method with direct nodal sums, convergence in
 * n and in the Chebyshev degree, and the self-response frequency shift. */
#include "es_test.h"

#include <stdlib.h>
#include <string.h>

#include "es_compliance.h"
#include "es_gamma.h"
#include "es_limitcycle.h"
#include "es_params.h"
#include "es_prc.h"

#include "es_test_cycle.h"
#include "es_test_gamma.h"
#include "es_test_lc.h"

/* WS, a workspace for the shared cycle and Z at the default Chebyshev
 * degree, is part of the group fixture (the tests of other degrees and
 * cycles make their own). */
static es_gamma_workspace *WS;

static int setup(void **state) {
  if (es_test_cycle_setup(state) != 0) return -1;
  es_err err;
  return es_gamma_workspace_alloc(&WS, &LC, &Z, P.cheb, &err) == ES_OK ? 0 : -1;
}

static int teardown(void **state) {
  es_gamma_workspace_free(WS);
  return es_test_cycle_teardown(state);
}

static const es_gamma_result *scene(es_gamma_workspace *ws, double t1, double t2, double d,
                                    es_geometry geom) {
  es_pair g;
  es_params_pair(&g, &P);
  es_compliance_pair_set(&g, t1, t2, d);
  es_err err;
  if (es_gamma_compute(ws, &g, es_params_stiffness(&P), geom, 1.0, &err) != ES_OK) {
    print_error("%s\n", err.msg);
    fail();
  }
  return es_gamma_workspace_result(ws);
}

static void test_synthetic_roots(void **state) {
  (void)state;
  es_gamma_workspace *ws = es_test_gamma_workspace(&LC, &Z, 4);
  /* Γ = -sin x: stable 0, unstable π; both fall on sampling nodes and must
   * be found exactly once each (π also sits on the ±π seam). */
  const es_gamma_result *r = es_test_gamma_synthetic(ws, 0, 1, 0, 0.5);
  assert_int_equal(r->nstable, 1);
  assert_int_equal(r->nunstable, 1);
  ES_ASSERT_ABS(r->stable[0], 0.0, 4 * ES_EPS);
  ES_ASSERT_ABS(r->unstable[0], M_PI, 8 * ES_EPS);
  assert_int_equal(r->state, ES_STATE_IN_PHASE);
  ES_ASSERT_REL(r->dGamma, 2.0, 16 * ES_EPS);
  /* Γ = +sin x: anti-phase, the root reported as +π (range (-π, π]) */
  r = es_test_gamma_synthetic(ws, 0, 1, 0, -0.5);
  assert_int_equal(r->nstable, 1);
  ES_ASSERT_ABS(r->stable[0], M_PI, 8 * ES_EPS);
  assert_int_equal(r->state, ES_STATE_ANTI_PHASE);
  /* Γ = -sin 2x: four roots, none counted twice */
  r = es_test_gamma_synthetic(ws, 0, 2, 0, 0.5);
  assert_int_equal(r->nstable + r->nunstable, 4);
  assert_int_equal(r->nstable, 2);
  /* Γ = 0.3 - sin x: stable asin 0.3, unstable π - asin 0.3, polished */
  r = es_test_gamma_synthetic(ws, 0.3, 1, 0, 0.5);
  assert_int_equal(r->nstable, 1);
  assert_int_equal(r->nunstable, 1);
  ES_ASSERT_ABS(r->stable[0], asin(0.3), 8 * ES_EPS);
  ES_ASSERT_ABS(r->unstable[0], M_PI - asin(0.3), 16 * ES_EPS);
  assert_int_equal(r->state, ES_STATE_INTERMEDIATE);
  /* Γ = 1.5 - sin x: no root at all (drift): intermediate, no Δφ* */
  r = es_test_gamma_synthetic(ws, 1.5, 1, 0, 0.5);
  assert_int_equal(r->nstable + r->nunstable, 0);
  assert_true(isnan(r->dphi_star));
  assert_int_equal(r->state, ES_STATE_INTERMEDIATE);
  es_gamma_workspace_free(ws);
}

static void test_classify(void **state) {
  (void)state;
  assert_int_equal(es_gamma_classify(0.0999), ES_STATE_IN_PHASE);
  assert_int_equal(es_gamma_classify(-0.0999), ES_STATE_IN_PHASE);
  assert_int_equal(es_gamma_classify(0.1001), ES_STATE_INTERMEDIATE);
  assert_int_equal(es_gamma_classify(M_PI - 0.0999), ES_STATE_ANTI_PHASE);
  assert_int_equal(es_gamma_classify(-M_PI + 0.05), ES_STATE_ANTI_PHASE);
  assert_int_equal(es_gamma_classify(NAN), ES_STATE_INTERMEDIATE);
  ES_ASSERT_ABS(es_phase_wrap(-M_PI), M_PI, 0);
  ES_ASSERT_ABS(es_phase_wrap(3 * M_PI), M_PI, 4 * ES_EPS);
}

/* Frozen geometry: F̂^int = m X_j/k with constant m, so Γ1(Δ) = Γ2(-Δ) and Γ is
 * odd: Γ(0) = Γ(π) = 0 up to the rounding of an n/2-term series. */
static void test_frozen_is_odd(void **state) {
  (void)state;
  es_gamma_workspace *ws = WS;
  double cells[][3] = {{M_PI / 2, M_PI / 2, 40}, {0, 0, 50}, {M_PI / 2, 0, 40}, {0.3, 1.2, 55}};
  for (int c = 0; c < 4; c++) {
    const es_gamma_result *r = scene(ws, cells[c][0], cells[c][1], cells[c][2], ES_GEOMETRY_FROZEN);
    double tol = 64 * ES_EPS * r->dGamma;
    ES_ASSERT_ABS(es_gamma_eval(r, 0, 0.0, NULL), 0.0, tol);
    ES_ASSERT_ABS(es_gamma_eval(r, 0, M_PI, NULL), 0.0, tol);
    for (double x = 0.1; x < 3; x += 0.7)
      ES_ASSERT_ABS(es_gamma_eval(r, 0, x, NULL), -es_gamma_eval(r, 0, -x, NULL), tol);
    assert_int_equal(r->nstable + r->nunstable, 2);
    /* the roots are exactly 0 and π: Δφ* must be one of them to rounding */
    double a = fabs(r->dphi_star);
    assert_true(a < 1e-12 || fabs(a - M_PI) < 1e-12);
  }
}

static void test_paper_scenes(void **state) {
  (void)state;
  es_gamma_workspace *ws = WS;
  for (int geom = 0; geom < 2; geom++) {
    double dG[3];
    double cells[3][3] = {{M_PI / 2, M_PI / 2, 40}, {0, 0, 50}, {M_PI / 2, 0, 40}};
    es_state want[3] = {ES_STATE_IN_PHASE, ES_STATE_IN_PHASE, ES_STATE_ANTI_PHASE};
    for (int c = 0; c < 3; c++) {
      const es_gamma_result *r = scene(ws, cells[c][0], cells[c][1], cells[c][2], (es_geometry)geom);
      ES_LOG("%s scene %c: dGamma = %.10e, dphi* = %+.3e, Omega = %.12f, %d stable, %d unstable",
             geom ? "frozen " : "dynamic", 'A' + c, r->dGamma, r->dphi_star, r->Omega, r->nstable,
             r->nunstable);
      assert_int_equal(r->state, want[c]);
      dG[c] = r->dGamma;
    }
    assert_true(dG[0] < dG[1]);
    assert_true(dG[0] < dG[2]);
  }
}

/* Chebyshev/FFT method against direct sums over all n² node pairs: the same
 * trapezoid rule, so they differ only by the Chebyshev truncation. */
static void test_nodal_agreement(void **state) {
  (void)state;
  es_gamma_workspace *ws = WS;
  es_pair g;
  es_params_pair(&g, &P);
  double k = es_params_stiffness(&P);
  double cells[][3] = {{M_PI / 2, M_PI / 2, 40}, {0.7, 2.1, 50}, {M_PI / 2, 0, 40}};
  for (int c = 0; c < 3; c++) {
    es_compliance_pair_set(&g, cells[c][0], cells[c][1], cells[c][2]);
    es_err err;
    assert_int_equal(es_gamma_compute(ws, &g, k, ES_GEOMETRY_DYNAMIC, 1, &err), ES_OK);
    const es_gamma_result *r = es_gamma_workspace_result(ws);
    double dG = r->dGamma, G[5];
    for (int i = 0; i < 5; i++) G[i] = es_gamma_eval(r, 0, -2 + i, NULL);
    assert_int_equal(es_gamma_compute_nodal(ws, &g, k, ES_GEOMETRY_DYNAMIC, 1, &err), ES_OK);
    ES_LOG("cell %d: chebyshev dGamma %.15e, nodal %.15e, rel diff %.2e", c, dG, r->dGamma,
           fabs(dG - r->dGamma) / r->dGamma);
    ES_ASSERT_REL(dG, r->dGamma, 1e-11);
    for (int i = 0; i < 5; i++) ES_ASSERT_ABS(G[i], es_gamma_eval(r, 0, -2 + i, NULL), 1e-11 * dG);
  }
}

static double dgamma_at(int n, int cheb, double t1, double t2, double d) {
  es_limitcycle lc = es_test_cycle(P.mu, n, P.rtol);
  es_prc z = es_test_adjoint(&lc, P.rtol);
  es_gamma_workspace *ws = es_test_gamma_workspace(&lc, &z, cheb);
  double v = scene(ws, t1, t2, d, ES_GEOMETRY_DYNAMIC)->dGamma;
  es_gamma_workspace_free(ws);
  es_prc_free(&z);
  es_limitcycle_free(&lc);
  return v;
}

static void test_convergence(void **state) {
  (void)state;
  /* a cell near the state boundary is the hardest: dynamic parts dominate */
  double cells[][3] = {{M_PI / 2, 0, 40}, {0.55, 0.55, 50}};
  for (int c = 0; c < 2; c++) {
    double t1 = cells[c][0], t2 = cells[c][1], d = cells[c][2];
    double ref = dgamma_at(512, 24, t1, t2, d);
    int ns[] = {16, 32, 64, 128, 256};
    for (int i = 0; i < 5; i++) {
      double v = dgamma_at(ns[i], 24, t1, t2, d);
      ES_LOG("cell %d: n = %4d (cheb 24): dGamma = %.15e, rel err %.2e", c, ns[i], v,
             fabs(v - ref) / ref);
      if (ns[i] == P.n) ES_ASSERT_REL(v, ref, 1e-8); /* the default: >= 8 digits */
    }
    int cs[] = {2, 4, 6, 8, 12, 16};
    for (int i = 0; i < 6; i++) {
      double v = dgamma_at(512, cs[i], t1, t2, d);
      ES_LOG("cell %d: cheb = %2d (n 512): dGamma = %.15e, rel err %.2e", c, cs[i], v,
             fabs(v - ref) / ref);
      if (cs[i] == P.cheb) ES_ASSERT_REL(v, ref, 1e-9);
    }
    double v = dgamma_at(P.n, P.cheb, t1, t2, d);
    ES_LOG("cell %d: defaults n = %d, cheb = %d: rel err %.2e", c, P.n, P.cheb, fabs(v - ref) / ref);
    ES_ASSERT_REL(v, ref, 1e-8);
  }
}

/* Exchanging the cells maps (θ1, θ2) to (θ2, θ1) and Δφ to -Δφ: Γ'(Δ) = -Γ(-Δ). */
static void test_exchange_symmetry(void **state) {
  (void)state;
  es_gamma_workspace *ws = WS;
  double G[7], dG;
  const es_gamma_result *r = scene(ws, 0.3, 1.1, 45, ES_GEOMETRY_DYNAMIC);
  dG = r->dGamma;
  for (int i = 0; i < 7; i++) G[i] = es_gamma_eval(r, 0, -3 + i, NULL);
  r = scene(ws, 1.1, 0.3, 45, ES_GEOMETRY_DYNAMIC);
  ES_ASSERT_REL(r->dGamma, dG, 1e-12);
  for (int i = 0; i < 7; i++) ES_ASSERT_ABS(es_gamma_eval(r, 0, 3 - i, NULL), -G[i], 1e-12 * dG);
  /* reflection y -> -y: (θ1, θ2) -> (π - θ1, π - θ2), Γ unchanged */
  r = scene(ws, M_PI - 0.3, M_PI - 1.1, 45, ES_GEOMETRY_DYNAMIC);
  for (int i = 0; i < 7; i++) ES_ASSERT_ABS(es_gamma_eval(r, 0, -3 + i, NULL), G[i], 1e-12 * dG);
}

static void test_coupling_scale_is_linear(void **state) {
  (void)state;
  es_gamma_workspace *ws = WS;
  es_pair g;
  es_params_pair(&g, &P);
  es_err err;
  double k = es_params_stiffness(&P);
  assert_int_equal(es_gamma_compute(ws, &g, k, ES_GEOMETRY_DYNAMIC, 1, &err), ES_OK);
  double a = es_gamma_workspace_result(ws)->dGamma;
  assert_int_equal(es_gamma_compute(ws, &g, k, ES_GEOMETRY_DYNAMIC, 8, &err), ES_OK);
  ES_ASSERT_REL(es_gamma_workspace_result(ws)->dGamma, 8 * a, 16 * ES_EPS);
}

typedef struct {
  es_pair g;
  double k;
} self_ctx;

static double self_force(double x, void *vctx) {
  self_ctx *c = vctx;
  return x / (es_compliance_self(&c->g, x) * c->k);
}

/* Ω from first-order phase reduction against the exact period of one cell
 * with its self-response. The reduction neglects terms of order κ², with
 * κ = 1/(M11 k) the relative stiffening, so the error must be below κ² and
 * fall like κ² when the stiffness is raised. */
static void test_self_frequency(void **state) {
  (void)state;
  double errs[2], kap[2];
  for (int pass = 0; pass < 2; pass++) {
    es_params p = P;
    p.kprime = pass == 0 ? 1.0 : 10.0;
    self_ctx c;
    es_params_pair(&c.g, &p);
    c.k = es_params_stiffness(&p);
    es_gamma_workspace *ws = es_test_gamma_workspace(&LC, &Z, p.cheb);
    es_err err;
    assert_int_equal(es_gamma_compute(ws, &c.g, c.k, ES_GEOMETRY_DYNAMIC, 1, &err), ES_OK);
    double Omega = es_gamma_workspace_result(ws)->Omega;
    es_gamma_workspace_free(ws);
    es_limitcycle lc;
    assert_int_equal(es_limitcycle_compute(&lc, p.mu, p.n, p.rtol, self_force, &c, &err), ES_OK);
    double exact = 2 * M_PI / lc.T0;
    kap[pass] = 1 / (es_compliance_self(&c.g, 0) * c.k);
    errs[pass] = fabs(Omega / exact - 1);
    ES_LOG("k' = %g: kappa = %.5f, T/T0 (exact) = %.10f, (phase reduction) = %.10f, rel err %.2e",
           p.kprime, kap[pass], LC.T0 > 0 ? lc.T0 / LC.T0 : 0, Z.Omega0 / Omega, errs[pass]);
    assert_true(errs[pass] < kap[pass] * kap[pass]);
    es_limitcycle_free(&lc);
  }
  assert_true(errs[0] / errs[1] > 0.5 * (kap[0] / kap[1]) * (kap[0] / kap[1]));
}

ES_TEST_MAIN(setup, teardown, test_classify, test_synthetic_roots,
             test_frozen_is_odd, test_paper_scenes, test_nodal_agreement, test_exchange_symmetry,
             test_coupling_scale_is_linear, test_self_frequency, test_convergence)

/* Extremes: the numbers stay finite, accurate and honest at the edges of
 * the parameter space. Each test states the behaviour it expects first.
 *   - σ from 1e-3 µm to σ comparable to d (self-response ∝ 1/σ; es_weak
 *     refuses where the weak-coupling premise fails and says by how much);
 *   - d/l up to 1e6 (far-field path, ΔΓ d³ → the point-dipole constant);
 *   - μ = 1e-3 (near-harmonic: the state-selecting odd part of Γ ∝ μ) and
 *     μ = 100 (relaxation oscillations);
 *   - ν = 0 and ν = 0.5;
 *   - a configuration exactly on the state boundary;
 *   - Δφ0 exactly at the unstable root of a direct simulation;
 *   - angles outside [0, π/2] x [0, π]. */
#include "es_test.h"

#include <stdlib.h>
#include <string.h>

#include "es_compliance.h"
#include "es_decay.h"
#include "es_dns.h"
#include "es_gamma.h"
#include "es_greens.h"
#include "es_limitcycle.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_weak.h"

#include "es_test_cycle.h"
#include "es_selfcycle.h"

static void ok_or_fail(es_status s, const es_err *err) {
  if (s != ES_OK) {
    print_error("%s\n", err->msg);
    fail();
  }
}

static es_gamma_workspace *workspace(const es_limitcycle *lc, const es_prc *z) {
  es_gamma_workspace *ws = NULL;
  es_err err;
  ok_or_fail(es_gamma_workspace_alloc(&ws, lc, z, P.cheb, &err), &err);
  return ws;
}

static es_pair pair_of(const es_params *p, double t1, double t2, double d) {
  es_pair g;
  es_params_pair(&g, p);
  es_compliance_pair_set(&g, t1, t2, d);
  return g;
}

static const es_gamma_result *gamma_at(es_gamma_workspace *ws, const es_params *p, double t1,
                                       double t2, double d, es_geometry geom, double scale) {
  es_pair g = pair_of(p, t1, t2, d);
  es_err err;
  ok_or_fail(es_gamma_compute(ws, &g, es_params_stiffness(p), geom, scale, &err), &err);
  return es_gamma_workspace_result(ws);
}

static int all_finite(const es_gamma_result *r) {
  int ok = isfinite(r->dGamma) && isfinite(r->Omega);
  for (int m = 0; m < r->nmodes; m++) ok = ok && isfinite(r->gre[m]) && isfinite(r->gim[m]);
  return ok;
}

/* ---- σ ------------------------------------------------------------------
 * Expected: K(0) σ is constant (closed form); the self coefficient
 * κ = (M⁻¹)11/k grows like 1/σ once σ << l (κσ → const, the K(l e) term
 * fades); es_weak_check accepts the paper's σ = 5, warns in between and
 * refuses σ = 1e-3 µm, saying by how much (κ = 177, 177x the limit 1); the
 * refusals agree with the measured failure of the first-order frequency
 * (es_selfcycle_exact_frequency). Up to σ comparable to d everything stays finite,
 * the closed form still matches quadrature, and cells whose poles would
 * overlap are refused by the separation check, naming --d. */
static void test_sigma_range(void **state) {
  (void)state;
  const double sig[] = {1e-3, 1e-2, 0.1, 0.5, 1, 5, 10, 15};
  double kap[8], K0s = 0;
  es_gamma_workspace *ws = workspace(&LC, &Z);
  for (int i = 0; i < 8; i++) {
    es_params p = P;
    p.sigma = sig[i];
    es_pair g = pair_of(&p, M_PI / 2, M_PI / 2, 40.0);
    double k = es_params_stiffness(&p);
    es_err err;
    es_weak_report w;
    es_status s = es_weak_check(&g, k, LC.x_max, LC.floquet, ES_GEOMETRY_DYNAMIC, 1.0, &w, &err);
    kap[i] = w.kappa_self;
    double K0 = es_substrate_origin(&g.medium) * sig[i];
    if (i == 0) K0s = K0;
    ES_ASSERT_REL(K0, K0s, 4 * ES_EPS);
    /* verdicts: κ >= 1 refused, 0.2 < κ < 1 warned, else accepted */
    if (w.kappa_self >= ES_WEAK_SELF_FAIL) {
      assert_int_equal(s, ES_EPREMISE);
      assert_int_equal(w.verdict, ES_WEAK_FAIL);
      assert_non_null(strstr(err.msg, "weak-coupling premise fails"));
      ES_ASSERT_REL(w.excess, w.kappa_self / ES_WEAK_SELF_FAIL, 0);
    } else {
      assert_int_equal(s, ES_OK);
      assert_int_equal(w.verdict, w.kappa_self > ES_WEAK_SELF_WARN ? ES_WEAK_WARN : ES_WEAK_OK);
    }
    /* the first-order Ω against the exact self-shifted cycle: the refusals
     * are where the theory has visibly failed (> 10%), the accepted ones
     * where it holds (< 1%) */
    const es_gamma_result *r = gamma_at(ws, &p, M_PI / 2, M_PI / 2, 40.0, ES_GEOMETRY_FROZEN, 1);
    assert_true(all_finite(r));
    double Om_exact;
    ok_or_fail(es_selfcycle_exact_frequency(&g, k, ES_GEOMETRY_FROZEN, P.mu, P.n, P.rtol, &Om_exact, &err),
               &err);
    double om_err = fabs(r->Omega - Om_exact) / Om_exact;
    if (w.verdict == ES_WEAK_FAIL) assert_true(om_err > 0.1);
    if (w.verdict == ES_WEAK_OK) assert_true(om_err < 0.01);
    ES_LOG("sigma = %-6g kappa_self = %-8.4g kappa*sigma = %-7.4g verdict %d (excess %.3g) "
           "first-order Omega error %.3g dGamma %.4g",
           sig[i], w.kappa_self, w.kappa_self * sig[i], w.verdict, w.excess, om_err, r->dGamma);
    if (w.verdict == ES_WEAK_FAIL) ES_LOG("  message: %s", w.message);
  }
  /* 1/σ law: κσ agrees between σ = 1e-3 and 1e-2 to the size of the
   * neglected K(l e)/K(0) ~ σ/l term (< 1e-3) */
  ES_ASSERT_REL(kap[0] * sig[0], kap[1] * sig[1], 1e-3);
  assert_true(kap[0] > 100); /* the premise fails by two orders of magnitude */
  /* σ comparable to d: closed form against quadrature at the partner's
   * distance (relative 1e-12: both are converged to ~1e-15), and refusal of
   * σ = 20 at d = 40 (2σ reaches the gap between the parallel cells) */
  es_substrate m = {.type = &es_greens_halfspace, .sigma = 15.0, .nu = P.nu, .E = P.E};
  double K[3], Q[3];
  es_err err;
  es_substrate_kernel(&m, 40.0, 7.0, K);
  ok_or_fail(es_substrate_reference(&m, 40.0, 7.0, 1e-12, Q, &err), &err);
  for (int c = 0; c < 3; c++) ES_ASSERT_REL(K[c], Q[c], 1e-12);
  es_params p = P;
  p.sigma = 20.0;
  assert_int_equal(es_params_check_separation(&p, M_PI / 2, M_PI / 2, 40.0, &err), ES_EPREMISE); /* overlap: a premise, exit 3 */
  assert_non_null(strstr(err.msg, "--d"));
  ES_LOG("sigma = 20 at d = 40: %s", err.msg);
  es_gamma_workspace_free(ws);
}

/* ---- d/l up to 1e6 --------------------------------------------------------
 * Expected: beyond the switch the far-field path is taken; ΔΓ stays finite
 * and positive (down to ~1e-20) with the right state, and ΔΓ d³ tends to
 * the point-dipole constant C of es_decay_far_constant, the relative
 * difference falling like (l/d)² (bounded by 10 (l/d)² + 1e-12). */
static void test_far_distance(void **state) {
  (void)state;
  es_gamma_workspace *ws = workspace(&LC, &Z);
  const double dl[] = {8, 1e2, 1e3, 1e4, 1e5, 1e6};
  for (int s = 0; s < ES_DECAY_SCENES; s++) {
    double t1, t2, C;
    es_decay_scene_angles(s, &t1, &t2);
    es_err err;
    es_pair pair;
    es_params_pair(&pair, &P);
    es_gamma_config coupling = es_params_gamma_config(&P);
    ok_or_fail(es_decay_far_constant(&pair, &coupling, &LC, &Z, t1, t2, &C, &err), &err);
    es_state near_state = gamma_at(ws, &P, t1, t2, 2.5 * P.l, P.geometry, 1)->state;
    for (int i = 0; i < 6; i++) {
      double d = dl[i] * P.l;
      es_pair g = pair_of(&P, t1, t2, d);
      assert_true(es_compliance_uses_far(&g));
      const es_gamma_result *r = gamma_at(ws, &P, t1, t2, d, P.geometry, 1);
      assert_true(all_finite(r));
      assert_true(r->dGamma > 0);
      double rel = fabs(r->dGamma * d * d * d / C - 1);
      ES_LOG("scene %c d/l = %-6g dGamma = %-10.4g dGamma d^3 / C - 1 = %.3g state %s", "ABC"[s],
             dl[i], r->dGamma, rel, es_gamma_state_name(r->state));
      assert_true(rel <= 10.0 / (dl[i] * dl[i]) + 1e-12);
      if (dl[i] >= 1e2) assert_int_equal(r->nstable, 1);
      /* far away the state is the far-field one: scenes A, B, C keep the
       * state they have at d/l = 2.5 (the paper's map at d/l = 6 matches) */
      if (dl[i] >= 1e2) assert_int_equal(r->state, near_state);
    }
  }
  es_gamma_workspace_free(ws);
}

/* ---- μ → 0 ------------------------------------------------------------------
 * Expected: the cycle tends to the harmonic one, T = 2π(1 + μ²/16 - 5μ⁴/3072)
 * and x_max → 2/√3; position coupling of harmonic oscillators is reactive,
 * Γ1 and Γ2 become even (cos Δφ) and cancel in Γ = Γ2 - Γ1, so the odd
 * part that selects the state vanishes linearly: ΔΓ / max|Γ1| = μ (to
 * O(μ²)), in frozen geometry exactly odd, in the dynamic geometry the odd
 * part of Γ (scene C, where Γ is not odd) scales the same way. */
static double odd_amplitude(const es_gamma_result *r, double *even) {
  double mo = 0, me = 0;
  for (int i = 0; i < 256; i++) {
    double x = 2 * M_PI * i / 256, a = es_gamma_eval(r, 0, x, NULL), b = es_gamma_eval(r, 0, -x, NULL);
    mo = fmax(mo, fabs(a - b) / 2);
    me = fmax(me, fabs(a + b) / 2);
  }
  if (even) *even = me;
  return mo;
}

static void test_mu_small(void **state) {
  (void)state;
  const double mus[] = {1e-3, 1e-2};
  double odd[2], oddC[2];
  for (int i = 0; i < 2; i++) {
    double mu = mus[i];
    es_limitcycle lc = {0};
    es_prc z = {0};
    es_err err;
    ok_or_fail(es_limitcycle_compute(&lc, mu, P.n, P.rtol, NULL, NULL, &err), &err);
    ok_or_fail(es_prc_adjoint(&lc, P.rtol, &z, &err), &err);
    double T = 2 * M_PI * (1 + mu * mu / 16 - 5 * pow(mu, 4) / 3072);
    ES_ASSERT_REL(lc.T0, T, 1e-11); /* next term O(μ⁶), integrator 1e-12 */
    ES_ASSERT_REL(lc.x_max, 2 / sqrt(3.0), 2 * mu * mu);
    es_gamma_workspace *ws = workspace(&lc, &z);
    const es_gamma_result *r = gamma_at(ws, &P, 0, 0, 2.5 * P.l, ES_GEOMETRY_FROZEN, 1);
    assert_true(all_finite(r));
    double g1 = 0;
    for (int j = 0; j < 256; j++) g1 = fmax(g1, fabs(es_gamma_eval(r, 1, 2 * M_PI * j / 256, NULL)));
    odd[i] = r->dGamma / g1;
    ES_ASSERT_REL(odd[i], mu, 0.01);
    assert_int_equal(r->state, ES_STATE_IN_PHASE); /* the selected state survives */
    double even;
    r = gamma_at(ws, &P, M_PI / 2, 0, 2 * P.l, ES_GEOMETRY_DYNAMIC, 1);
    oddC[i] = odd_amplitude(r, &even);
    ES_LOG("mu = %g: T0 = %.15g, dGamma/max|Gamma1| = %.6g (frozen B); scene C dynamic: odd "
           "%.4g, even %.4g, state %s", mu, lc.T0, odd[i], oddC[i], even,
           es_gamma_state_name(r->state));
    es_gamma_workspace_free(ws);
    es_prc_free(&z);
    es_limitcycle_free(&lc);
  }
  double slope = log(odd[1] / odd[0]) / log(mus[1] / mus[0]);
  double slopeC = log(oddC[1] / oddC[0]) / log(mus[1] / mus[0]);
  ES_LOG("state-selecting part ~ mu^%.5f (frozen B), mu^%.5f (dynamic C, odd part)", slope, slopeC);
  ES_ASSERT_ABS(slope, 1.0, 1e-3);
  ES_ASSERT_ABS(slopeC, 1.0, 1e-3);
}

/* ---- μ = 100 ------------------------------------------------------------
 * Expected: relaxation oscillations; T within 2% of (3 - 2 ln 2) μ (the
 * next term, 7.01 μ^{-1/3}, is 0.9%), a strongly negative Floquet exponent,
 * Z finite with the normalisation residual at integrator level (< 1e-8 Ω0)
 * and half-wave symmetric; Γ finite in frozen geometry. The dynamic geometry
 * is refused: x_max = 38.8 µm exceeds l = 20 µm, the poles of a cell would
 * cross. */
static void test_mu_large(void **state) {
  (void)state;
  es_limitcycle lc = {0};
  es_prc z = {0};
  es_err err;
  double mu = 100;
  ok_or_fail(es_limitcycle_compute(&lc, mu, P.n, P.rtol, NULL, NULL, &err), &err);
  ok_or_fail(es_prc_adjoint(&lc, P.rtol, &z, &err), &err);
  ES_ASSERT_REL(lc.T0, (3 - 2 * log(2.0)) * mu, 0.02);
  assert_true(lc.floquet < -100);
  assert_true(z.residual < 1e-8 * z.Omega0);
  double zmax = 0, asym = 0;
  for (int j = 0; j < z.n; j++) zmax = fmax(zmax, fmax(fabs(z.Zx[j]), fabs(z.Zy[j])));
  for (int j = 0; j < z.n / 2; j++)
    asym = fmax(asym, fmax(fabs(z.Zx[j] + z.Zx[j + z.n / 2]), fabs(z.Zy[j] + z.Zy[j + z.n / 2])));
  assert_true(isfinite(zmax) && zmax > 0);
  assert_true(asym < 1e-6 * zmax);
  es_gamma_workspace *ws = workspace(&lc, &z);
  const es_gamma_result *r = gamma_at(ws, &P, 0, 0, 2.5 * P.l, ES_GEOMETRY_FROZEN, 1);
  assert_true(all_finite(r));
  assert_true(r->dGamma > 0);
  es_pair g = pair_of(&P, 0, 0, 2.5 * P.l);
  es_weak_report w;
  assert_int_equal(es_weak_check(&g, es_params_stiffness(&P), lc.x_max, lc.floquet, ES_GEOMETRY_DYNAMIC, 1,
                                 &w, &err), ES_EPREMISE);
  assert_int_equal(err.premise, ES_PREMISE_POLES_CROSS);
  assert_non_null(strstr(err.msg, "poles of a cell would cross"));
  ES_ASSERT_REL(w.stretch, lc.x_max / P.l, 0);
  assert_int_equal(es_weak_check(&g, es_params_stiffness(&P), lc.x_max, lc.floquet, ES_GEOMETRY_FROZEN, 1,
                                 &w, &err), ES_OK);
  ES_LOG("mu = 100: T0 = %.10g ((3-2ln2)mu = %.10g), floquet %.5g, residual %.3g, half-wave "
         "asymmetry %.3g of max|Z|; frozen B dGamma %.4g state %s; x_max/l = %.3g (dynamic refused)",
         lc.T0, (3 - 2 * log(2.0)) * mu, lc.floquet, z.residual, asym / zmax, r->dGamma,
         es_gamma_state_name(r->state), w.stretch);
  es_gamma_workspace_free(ws);
  es_prc_free(&z);
  es_limitcycle_free(&lc);
}

/* ---- ν = 0 and ν = 0.5 -----------------------------------------------------
 * Expected: ν = 0 makes K isotropic (Kxy = 0, Kxx = Kyy exactly), ν = 0.5
 * (incompressible) is accepted and ν just above 0.5 is refused naming
 * --nu; at both the closed form matches quadrature (1e-12), M is positive
 * definite, the far path approaches the point-dipole formula (doc/model.md §5) as
 * O((l/d)²), and Γ is finite. At ν = 0 perpendicular cells (scene C)
 * decouple exactly (M12 = 0, ΔΓ at rounding level). */
static void test_poisson_limits(void **state) {
  (void)state;
  es_gamma_workspace *ws = workspace(&LC, &Z);
  const double nus[] = {0.0, 0.5};
  for (int i = 0; i < 2; i++) {
    es_params p = P;
    p.nu = nus[i];
    es_err err;
    ok_or_fail(es_params_validate(&p, &err), &err);
    es_substrate m = {.type = &es_greens_halfspace, .sigma = p.sigma, .nu = p.nu, .E = p.E};
    const double pts[4][2] = {{0, 0}, {3, 1}, {20, -7}, {60, 35}};
    for (int q = 0; q < 4; q++) {
      double K[3], Q[3];
      es_substrate_kernel(&m, pts[q][0], pts[q][1], K);
      ok_or_fail(es_substrate_reference(&m, pts[q][0], pts[q][1], 1e-12, Q, &err), &err);
      for (int c = 0; c < 3; c += 2) ES_ASSERT_REL(K[c], Q[c], 1e-12);
      ES_ASSERT_ABS(K[1], Q[1], 1e-12 * K[0]);
      if (nus[i] == 0) {
        assert_true(K[1] == 0);
        assert_true(K[0] == K[2]);
      }
    }
    for (int s = 0; s < ES_DECAY_SCENES; s++) {
      double t1, t2;
      es_decay_scene_angles(s, &t1, &t2);
      double dd = s == 1 ? 2.5 : 2.0;
      es_pair g = pair_of(&p, t1, t2, dd * p.l);
      double M[4], Mi[4];
      es_compliance_matrix(&g, 0, 0, M);
      ok_or_fail(es_compliance_inverse(M, Mi, &err), &err);
      assert_true(M[0] > 0 && M[0] * M[3] - M[1] * M[2] > 0);
      const es_gamma_result *r = gamma_at(ws, &p, t1, t2, dd * p.l, ES_GEOMETRY_DYNAMIC, 1);
      assert_true(all_finite(r));
      if (nus[i] == 0 && s == 2) {
        /* ν = 0 and perpendicular cells: K is isotropic, e1·K·e2 = 0, the
         * cells decouple exactly; only rounding of cos(π/2) is left */
        assert_true(fabs(M[1]) < 1e-15 * M[0]);
        assert_true(r->dGamma < 1e-25);
        ES_LOG("nu = 0 scene C: M12/M11 = %.3g, dGamma = %.3g (rounding): the state '%s' is "
               "classified from noise", M[1] / M[0], r->dGamma, es_gamma_state_name(r->state));
        continue;
      }
      assert_true(r->dGamma > 0);
      es_pair gf = pair_of(&p, t1, t2, 1e3 * p.l);
      double far = es_compliance_cross(&gf, 0, 0), asy = es_compliance_cross_asymptotic(&gf, 0, 0);
      ES_ASSERT_REL(far, asy, 10.0 / (1e3 * 1e3));
      ES_LOG("nu = %g scene %c: dGamma = %.5g state %s; M12(d/l = 1e3) / point dipole - 1 = %.3g",
             nus[i], "ABC"[s], r->dGamma, es_gamma_state_name(r->state), far / asy - 1);
    }
  }
  es_params p = P;
  p.nu = 0.5000001;
  es_err err;
  assert_int_equal(es_params_validate(&p, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "--nu"));
  es_gamma_workspace_free(ws);
}

/* ---- the state boundary ------------------------------------------------------
 * Along θ1 = θ2 Γ is odd (exchange symmetry), so 0 and π are always roots
 * and the state changes where Γ'(0) changes sign. Expected at d/l = 2.5:
 * bisection on the sign of Γ'(0) brackets the boundary θb to a few ulps;
 * there and on either side nothing crashes, every reported root is a root
 * (|Γ| tiny) with the reported stability, no root is reported twice, stable
 * and unstable roots alternate (equal counts); the in-phase side and the
 * boundary itself classify in-phase; just past it a supercritical pitchfork
 * puts two stable roots at ±Δφs with Δφs² ∝ θ - θb (in-phase while
 * Δφs < 0.1, intermediate beyond), which travel to π (anti-phase). Roots
 * closer than the sampling step 2π/(4n) are found as one (logged). */
static double gp0(es_gamma_workspace *ws, double th) {
  double d;
  es_gamma_eval(gamma_at(ws, &P, th, th, 2.5 * P.l, ES_GEOMETRY_DYNAMIC, 1), 0, 0, &d);
  return d;
}

static void check_roots(const es_gamma_result *r) {
  assert_int_equal(r->nstable, r->nunstable);
  double all[64];
  int n = 0;
  for (int i = 0; i < r->nstable && n < 64; i++) all[n++] = r->stable[i];
  for (int i = 0; i < r->nunstable && n < 64; i++) all[n++] = r->unstable[i];
  for (int i = 0; i < n; i++) {
    double d;
    double v = es_gamma_eval(r, 0, all[i], &d);
    ES_ASSERT_ABS(v, 0.0, 1e-9 * r->dGamma);
    for (int j = 0; j < i; j++) assert_true(fabs(es_phase_wrap(all[i] - all[j])) > 1e-9);
  }
  for (int i = 0; i < r->nstable; i++) assert_true(r->slope_stable[i] < 0);
  for (int i = 0; i < r->nunstable; i++) assert_true(r->slope_unstable[i] > 0);
}

static void test_state_boundary(void **state) {
  (void)state;
  es_gamma_workspace *ws = workspace(&LC, &Z);
  double a = 25 * M_PI / 180, b = 35 * M_PI / 180;
  assert_true(gp0(ws, a) < 0 && gp0(ws, b) > 0);
  while (b - a > 4 * ES_EPS * b) {
    double m = 0.5 * (a + b);
    if (gp0(ws, m) < 0) a = m;
    else b = m;
  }
  ES_LOG("boundary at d/l = 2.5 along theta1 = theta2: %.15g rad = %.12g deg", a, a * 180 / M_PI);
  const double dth[] = {-1e-2, -1e-4, -1e-9, 0, 1e-9, 1e-6, 4e-6, 1e-4, 1e-2};
  double phis[9] = {0};
  for (int i = 0; i < 9; i++) {
    const es_gamma_result *r = gamma_at(ws, &P, a + dth[i], a + dth[i], 2.5 * P.l,
                                        ES_GEOMETRY_DYNAMIC, 1);
    assert_true(all_finite(r));
    check_roots(r);
    if (dth[i] <= 0) {
      assert_int_equal(r->state, ES_STATE_IN_PHASE);
      assert_true(fabs(r->dphi_star) < (dth[i] < 0 ? 1e-6 : 1e-3));
    }
    /* past the boundary the state follows the pitchfork root: in-phase
     * while it is within 0.1 of 0, intermediate beyond (the rule) */
    if (dth[i] > 0) assert_int_equal(r->state, es_gamma_classify(r->dphi_star));
    if (dth[i] > 0 && dth[i] <= 1e-6) assert_int_equal(r->state, ES_STATE_IN_PHASE);
    if (dth[i] == 4e-6) assert_int_equal(r->state, ES_STATE_INTERMEDIATE);
    if (dth[i] == 1e-2) assert_int_equal(r->state, ES_STATE_ANTI_PHASE);
    if (r->nstable == 2) {
      /* the pitchfork pair: symmetric about 0 */
      ES_ASSERT_ABS(r->stable[0] + r->stable[1], 0.0, 1e-9);
      phis[i] = fabs(r->stable[0]);
    }
    ES_LOG("theta - theta_b = %-6g: %d stable, %d unstable, dphi* = %-10.4g state %s", dth[i],
           r->nstable, r->nunstable, r->dphi_star, es_gamma_state_name(r->state));
  }
  /* Δφs² ∝ θ - θb: quadrupling the distance doubles Δφs (5%: O(Δφs²)) */
  assert_true(phis[5] > 0 && phis[6] > 0);
  ES_ASSERT_REL(phis[6] / phis[5], 2.0, 0.05);
  es_gamma_workspace_free(ws);
}

/* ---- Δφ0 exactly at the unstable root -----------------------------------------
 * Scene B (θ1 = θ2 = 0, d/l = 2.5), coupling scaled by 10 so that it acts
 * within 2e4 time units (κ_inter = 0.015: es_weak accepts it). Γ is odd, its
 * unstable root is π, Γ'(π) = λ. Expected:
 *  - frozen geometry with an exactly antisymmetric start (q2 = -q1): the
 *    subspace q2 = -q1 is invariant (odd oscillator, linear coupling, and
 *    RK4 keeps F2 = -F1 bitwise), so Δφ stays at π forever: the read-out
 *    shows only its O(dt⁴) ~ 1e-6 crossing-time interpolation error;
 *  - frozen geometry from the computed cycle, whose half-period node is
 *    antisymmetric only to ~1e-12: the asymmetry grows like e^{λt}: Δφ
 *    stays near π for ~ln(0.1/δ0)/λ, then leaves and locks in-phase;
 *  - dynamic geometry: M(-X) != M(X) breaks the symmetry, and the start is
 *    off the coupled anti-phase orbit by O(coupling): it leaves sooner and
 *    locks in-phase. */
static double first_exit(const es_dns_result *r, double tol) {
  for (size_t i = 0; i < r->nbeats; i++)
    if (fabs(M_PI - fabs(r->dphi[i])) > tol) return r->t[i];
  return INFINITY;
}

static void test_dns_unstable_root(void **state) {
  (void)state;
  double scale = 10, k = es_params_stiffness(&P);
  es_pair g = pair_of(&P, 0, 0, 2.5 * P.l);
  es_err err;
  es_weak_report w;
  ok_or_fail(es_weak_check(&g, k, LC.x_max, LC.floquet, ES_GEOMETRY_DYNAMIC, scale, &w, &err), &err);
  /* ten times more (κ_inter = 0.15) is refused: there the direct
   * simulation's rates near the roots differ from Γ' by a factor ~3 */
  assert_int_equal(es_weak_check(&g, k, LC.x_max, LC.floquet, ES_GEOMETRY_DYNAMIC, 10 * scale, &w, &err),
                   ES_EPREMISE);
  assert_non_null(strstr(err.msg, "interaction"));
  ES_LOG("coupling scale 100: %s", err.msg);
  es_gamma_workspace *ws = workspace(&LC, &Z);
  const es_gamma_result *r = gamma_at(ws, &P, 0, 0, 2.5 * P.l, ES_GEOMETRY_FROZEN, scale);
  assert_int_equal(r->nunstable, 1);
  ES_ASSERT_ABS(fabs(r->unstable[0]), M_PI, 1e-12);
  double lambda;
  es_gamma_eval(r, 0, M_PI, &lambda);
  assert_true(lambda > 0);
  /* a copy of the cycle whose half-period node is exactly -node 0 */
  int n = LC.n, h = n / 2;
  es_limitcycle sym = LC;
  sym.x = malloc(sizeof(double) * (size_t)n);
  sym.y = malloc(sizeof(double) * (size_t)n);
  assert_non_null(sym.x);
  assert_non_null(sym.y);
  memcpy(sym.x, LC.x, sizeof(double) * (size_t)n);
  memcpy(sym.y, LC.y, sizeof(double) * (size_t)n);
  sym.x[h] = -sym.x[0];
  sym.y[h] = -sym.y[0];
  double delta0 = hypot(LC.x[h] + LC.x[0], LC.y[h] + LC.y[0]);
  es_dns_config c = {.sys = {.pair = &g, .mu = LC.mu, .k = k, .scale = scale,
                     .geometry = ES_GEOMETRY_FROZEN}, .method = ES_DNS_RK4, .dt = 0.1,
                     .rtol = 1e-10, .tmax = 2e4, .dphi0 = M_PI};
  es_dns_result exact = {0}, real = {0}, dyn = {0};
  ok_or_fail(es_dns_run(&c, &sym, &exact, &err), &err);
  ok_or_fail(es_dns_run(&c, &LC, &real, &err), &err);
  c.sys.geometry = ES_GEOMETRY_DYNAMIC;
  ok_or_fail(es_dns_run(&c, &LC, &dyn, &err), &err);
  double dev = 0;
  for (size_t i = 0; i < exact.nbeats; i++) dev = fmax(dev, fabs(M_PI - fabs(exact.dphi[i])));
  /* the state stays antisymmetric bitwise; what shows is the read-out's
   * Hermite interpolation of the crossing times, O(dt⁴) ~ 1e-6, which does
   * not grow */
  assert_true(dev < 1e-5);
  double t_real = first_exit(&real, 0.1), t_dyn = first_exit(&dyn, 0.1);
  /* predicted exits: the frozen run's true offset is the node asymmetry
   * δ0/x_max (its first beat shows only the read-out error); the dynamic
   * run's offset O(coupling) is visible at its first beat */
  double t_pred = log(0.1 * LC.x_max / delta0) / lambda;
  double lambda_dyn;
  r = gamma_at(ws, &P, 0, 0, 2.5 * P.l, ES_GEOMETRY_DYNAMIC, scale);
  es_gamma_eval(r, 0, M_PI, &lambda_dyn);
  double dev_dyn = fabs(M_PI - fabs(dyn.dphi[0])), t_pred_dyn = log(0.1 / dev_dyn) / lambda_dyn;
  ES_LOG("unstable root pi, lambda = Gamma'(pi) = %.4g: exact antisymmetric start max |dphi - pi| "
         "= %.3g over t = 2e4 (read-out only); computed cycle (node asymmetry %.3g) leaves 0.1 at "
         "t = %.1f (predicted ln(0.1 x_max/delta0)/lambda = %.1f); dynamic: first beat %.3g off, "
         "leaves at t = %.1f (predicted %.1f)", lambda, dev, delta0, t_real, t_pred, dev_dyn, t_dyn,
         t_pred_dyn);
  assert_true(isfinite(t_real) && isfinite(t_dyn));
  assert_true(t_real > 0.7 * t_pred && t_real < 1.5 * t_pred);
  assert_true(t_dyn > 0.7 * t_pred_dyn && t_dyn < 1.5 * t_pred_dyn);
  assert_true(t_dyn < t_real);
  assert_true(fabs(real.final_dphi) < 0.01 && fabs(dyn.final_dphi) < 0.01); /* in-phase */
  es_dns_result_free(&exact);
  es_dns_result_free(&real);
  es_dns_result_free(&dyn);
  free(sym.x);
  free(sym.y);
  es_gamma_workspace_free(ws);
}

/* ---- angles outside their range ------------------------------------------------
 * Expected: a cell is a dipole, so θ and θ + π describe the same cell
 * (e → -e swaps its poles); the mirror y → -y maps (θ1, θ2) to (-θ1, -θ2).
 * Angles outside [0, π/2] x [0, π] (negative, beyond π, several turns) are
 * therefore accepted by the parser and give the same ΔΓ, roots and state as
 * their wrapped equivalent, to rounding of cos/sin (1e-12 relative). */
static void test_angles_wrapped(void **state) {
  (void)state;
  es_gamma_workspace *ws = workspace(&LC, &Z);
  const double base[3][2] = {{0.4, 2.3}, {M_PI / 2, 0}, {1.1, 0.2}};
  for (int b = 0; b < 3; b++) {
    double t1 = base[b][0], t2 = base[b][1], d = 2.5 * P.l;
    const es_gamma_result *r = gamma_at(ws, &P, t1, t2, d, ES_GEOMETRY_DYNAMIC, 1);
    double dG = r->dGamma, star = r->dphi_star;
    es_state st = r->state;
    int ns = r->nstable;
    const double alt[5][2] = {{t1 + M_PI, t2}, {t1, t2 - M_PI}, {-t1, -t2},
                              {t1 - 3 * M_PI, t2 + 4 * M_PI}, {-t1 + M_PI, -t2 - M_PI}};
    for (int a = 0; a < 5; a++) {
      r = gamma_at(ws, &P, alt[a][0], alt[a][1], d, ES_GEOMETRY_DYNAMIC, 1);
      ES_ASSERT_REL(r->dGamma, dG, 1e-12);
      assert_int_equal(r->state, st);
      assert_int_equal(r->nstable, ns);
      ES_ASSERT_ABS(es_phase_wrap(r->dphi_star - star), 0.0, 1e-10);
    }
  }
  es_params p;
  es_params_default(&p);
  es_err err;
  ok_or_fail(es_params_set(&p, "theta1", "-30deg", &err), &err);
  ok_or_fail(es_params_set(&p, "theta2", "200deg", &err), &err);
  ok_or_fail(es_params_validate(&p, &err), &err);
  ES_ASSERT_REL(p.theta1, -M_PI / 6, 4 * ES_EPS);
  const es_gamma_result *r = gamma_at(ws, &p, p.theta1, p.theta2, 2.5 * P.l, ES_GEOMETRY_DYNAMIC, 1);
  double dG = r->dGamma;
  r = gamma_at(ws, &p, M_PI / 6, M_PI - 20 * M_PI / 180, 2.5 * P.l, ES_GEOMETRY_DYNAMIC, 1);
  ES_ASSERT_REL(r->dGamma, dG, 1e-12); /* (-30°, 200°) ≡ (30°, 160°) by the mirror */
  es_gamma_workspace_free(ws);
}

ES_TEST_MAIN(es_test_cycle_setup, es_test_cycle_teardown, test_sigma_range, test_far_distance,
             test_mu_small, test_mu_large, test_poisson_limits, test_state_boundary,
             test_dns_unstable_root, test_angles_wrapped)

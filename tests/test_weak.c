/* Unit tests of es_weak_check, the premises of the phase reduction: the
 * coefficients against an independent evaluation of M⁻¹ (frozen: X = 0;
 * dynamic: the 9 x 9 grid over [-x_max, x_max]²), the verdicts OK / WARN /
 * FAIL on either side of every threshold, the stretch refusal x_max >= l of
 * the dynamic geometry (not of the frozen one), the relaxation criterion
 * κ_inter κ_self/λ² against cycles of small μ (the header's measured
 * cases: scene B refused at μ = 0.03, warned at μ = 0.1, accepted at
 * μ = 0.3), and bad arguments. The pair
 * is built from physical quantities (es_compliance_pair_init,
 * es_compliance_stiffness), the cycle amplitude from the shared fixture. */
#include <math.h>
#include <string.h>

#include "es_test.h"
#include "es_greens.h"

#include "es_compliance.h"
#include "es_weak.h"

#include "es_test_cycle.h"

/* The paper's pair G (defaults of es_params) and its stiffness K, set up
 * once with the shared cycle. */
static es_pair G;
static double K;

static int setup(void **state) {
  if (es_test_cycle_setup(state) != 0) return -1;
  es_substrate m = {.type = &es_greens_halfspace, .sigma = P.sigma, .nu = P.nu, .E = P.E};
  es_compliance_pair_init(&G, &m, P.l, P.far_switch, P.theta1, P.theta2, P.d);
  K = es_compliance_stiffness(P.sigma, P.kprime);
  return 0;
}

/* M⁻¹ at (X1, X2), asserted to exist. */
static void minv(const es_pair *g, double X1, double X2, double Mi[4]) {
  double M[4];
  es_err err;
  es_compliance_matrix(g, X1, X2, M);
  assert_int_equal(es_compliance_inverse(M, Mi, &err), ES_OK);
}

/* Expected: the paper's parameters pass (κ_self ~ 0.05, κ_inter ~ 1e-3:
 * the header's calibration); frozen κ are (M⁻¹)11/k and s|(M⁻¹)12|/k at
 * X = 0, bit for bit (the same operations); stretch = x_max/l. */
static void test_paper_frozen(void **state) {
  (void)state;
  es_weak_report w;
  es_err err;
  es_err_clear(&err);
  assert_int_equal(es_weak_check(&G, K, LC.x_max, LC.floquet, ES_GEOMETRY_FROZEN, 1.0, &w, &err), ES_OK);
  assert_int_equal(w.verdict, ES_WEAK_OK);
  assert_string_equal(w.message, "");
  double Mi[4];
  minv(&G, 0, 0, Mi);
  assert_true(w.kappa_self == fmax(Mi[0], Mi[3]) / K);
  assert_true(w.kappa_inter == fmax(fabs(Mi[1]), fabs(Mi[2])) / K);
  assert_true(w.stretch == LC.x_max / P.l);
  assert_true(w.excess ==
              fmax(w.kappa_self / ES_WEAK_SELF_FAIL, w.kappa_inter / ES_WEAK_INTER_FAIL));
  ES_LOG("paper: kappa_self = %.4g, kappa_inter = %.4g, stretch = %.4g", w.kappa_self,
         w.kappa_inter, w.stretch);
  /* the calibration of the header: 0.048 and <= 1.5e-3 (two digits) */
  assert_true(w.kappa_self > 0.04 && w.kappa_self < 0.06);
  assert_true(w.kappa_inter > 0 && w.kappa_inter <= 1.5e-3);
  /* the interaction scales with the coupling scale, exactly (one product) */
  es_weak_report w2;
  assert_int_equal(es_weak_check(&G, K, LC.x_max, LC.floquet, ES_GEOMETRY_FROZEN, 2.0, &w2, &err), ES_OK);
  assert_true(w2.kappa_inter == 2.0 * fmax(fabs(Mi[1]), fabs(Mi[2])) / K);
  assert_true(w2.kappa_self == w.kappa_self);
}

/* Expected: the dynamic κ are the maxima over the 9 x 9 grid of X, which
 * contains X = 0 exactly (-x + 2x·4/8 = 0 in binary), so they are >= the
 * frozen ones; the independent grid maximum here is bit-identical. */
static void test_paper_dynamic(void **state) {
  (void)state;
  es_weak_report wd, wf;
  es_err err;
  assert_int_equal(es_weak_check(&G, K, LC.x_max, LC.floquet, ES_GEOMETRY_DYNAMIC, 1.0, &wd, &err), ES_OK);
  assert_int_equal(es_weak_check(&G, K, LC.x_max, LC.floquet, ES_GEOMETRY_FROZEN, 1.0, &wf, &err), ES_OK);
  assert_int_equal(wd.verdict, ES_WEAK_OK);
  double ks = 0, ki = 0, x = LC.x_max;
  for (int a = 0; a < 9; a++)
    for (int b = 0; b < 9; b++) {
      double Mi[4];
      minv(&G, -x + 2 * x * a / 8, -x + 2 * x * b / 8, Mi);
      ks = fmax(ks, fmax(Mi[0], Mi[3]) / K);
      ki = fmax(ki, fmax(fabs(Mi[1]), fabs(Mi[2])) / K);
    }
  assert_true(wd.kappa_self == ks);
  assert_true(wd.kappa_inter == ki);
  assert_true(wd.kappa_self >= wf.kappa_self && wd.kappa_inter >= wf.kappa_inter);
  /* the poles move, so the coefficients do change over the cycle */
  assert_true(wd.kappa_self > wf.kappa_self);
  ES_LOG("dynamic: kappa_self = %.4g (frozen %.4g), kappa_inter = %.4g (frozen %.4g)",
         wd.kappa_self, wf.kappa_self, wd.kappa_inter, wf.kappa_inter);
}

/* Runs the frozen check with κ_self set to ks_target (through k) and κ_inter
 * to ki_target (through the coupling scale), for a cycle of Floquet exponent
 * floquet. */
static es_status check_at_floquet(double ks_target, double ki_target, double floquet,
                                  es_weak_report *w, es_err *err) {
  double Mi[4];
  minv(&G, 0, 0, Mi);
  double k = fmax(Mi[0], Mi[3]) / ks_target;
  double s = ki_target * k / fmax(fabs(Mi[1]), fabs(Mi[2]));
  es_err_clear(err);
  es_status st = es_weak_check(&G, k, LC.x_max, floquet, ES_GEOMETRY_FROZEN, s, w, err);
  /* the targets are met to rounding (a few divisions: 8 eps) */
  ES_ASSERT_REL(w->kappa_self, ks_target, 8 * ES_EPS);
  ES_ASSERT_REL(w->kappa_inter, ki_target, 8 * ES_EPS);
  return st;
}

/* The κ thresholds alone: a cycle that relaxes fast (λ = -1000, so that
 * κ_inter κ_self/λ² stays far below its limits). */
static es_status check_at(double ks_target, double ki_target, es_weak_report *w, es_err *err) {
  return check_at_floquet(ks_target, ki_target, -1000, w, err);
}

/* Expected: a threshold is crossed at 10% either side of it (far above the
 * rounding of the targets): κ_self 0.18 OK, 0.22 WARN, 0.9 WARN, 1.1 FAIL;
 * κ_inter 0.0225 OK, 0.0275 WARN, 0.09 WARN, 0.11 FAIL. WARN is ES_OK with a
 * message naming the coefficient; FAIL is ES_EPREMISE (the premise
 * ES_PREMISE_WEAK_COUPLING: exit status 3) with the message in both the
 * report and err, and excess = κ / limit. */
static void test_thresholds(void **state) {
  (void)state;
  es_weak_report w;
  es_err err;
  const double lo = 0.9, hi = 1.1, tiny = 1e-9;
  /* self-response */
  assert_int_equal(check_at(lo * ES_WEAK_SELF_WARN, tiny, &w, &err), ES_OK);
  assert_int_equal(w.verdict, ES_WEAK_OK);
  assert_int_equal(check_at(hi * ES_WEAK_SELF_WARN, tiny, &w, &err), ES_OK);
  assert_int_equal(w.verdict, ES_WEAK_WARN);
  assert_non_null(strstr(w.message, "warning: weak coupling is marginal: self-response"));
  assert_int_equal(check_at(lo * ES_WEAK_SELF_FAIL, tiny, &w, &err), ES_OK);
  assert_int_equal(w.verdict, ES_WEAK_WARN);
  assert_int_equal(check_at(hi * ES_WEAK_SELF_FAIL, tiny, &w, &err), ES_EPREMISE);
  assert_int_equal(err.premise, ES_PREMISE_WEAK_COUPLING);
  assert_int_equal(w.verdict, ES_WEAK_FAIL);
  assert_int_equal(w.undefined, 0); /* the full model still runs */
  assert_non_null(strstr(w.message, "weak-coupling premise fails: self-response"));
  assert_string_equal(err.msg, w.message);
  ES_ASSERT_REL(w.excess, hi, 8 * ES_EPS);
  /* interaction */
  assert_int_equal(check_at(tiny, lo * ES_WEAK_INTER_WARN, &w, &err), ES_OK);
  assert_int_equal(w.verdict, ES_WEAK_OK);
  assert_int_equal(check_at(tiny, hi * ES_WEAK_INTER_WARN, &w, &err), ES_OK);
  assert_int_equal(w.verdict, ES_WEAK_WARN);
  assert_non_null(strstr(w.message, "marginal: interaction s|(M^-1)_12|/k"));
  assert_int_equal(check_at(tiny, lo * ES_WEAK_INTER_FAIL, &w, &err), ES_OK);
  assert_int_equal(w.verdict, ES_WEAK_WARN);
  assert_int_equal(check_at(tiny, hi * ES_WEAK_INTER_FAIL, &w, &err), ES_EPREMISE);
  assert_int_equal(w.verdict, ES_WEAK_FAIL);
  assert_int_equal(w.undefined, 0); /* the full model still runs */
  assert_non_null(strstr(w.message, "premise fails: interaction"));
  ES_ASSERT_REL(w.excess, hi, 8 * ES_EPS);
  /* both over: the message names the worse one relative to its limit */
  assert_int_equal(check_at(2 * ES_WEAK_SELF_FAIL, 3 * ES_WEAK_INTER_FAIL, &w, &err), ES_EPREMISE);
  assert_non_null(strstr(w.message, "interaction"));
  ES_ASSERT_REL(w.excess, 3, 8 * ES_EPS);
  assert_int_equal(check_at(3 * ES_WEAK_SELF_FAIL, 2 * ES_WEAK_INTER_FAIL, &w, &err), ES_EPREMISE);
  assert_non_null(strstr(w.message, "self-response"));
  /* the warning's error estimate is 0.55 κ_self + 4 κ_inter (in %) */
  assert_int_equal(check_at(0.5, 0.05, &w, &err), ES_OK);
  assert_non_null(strstr(w.message, "may err by ~48%"));
}

/* Expected: the dynamic geometry refuses x_max >= l (the poles of a cell
 * would cross) with stretch = excess = x_max/l, before any matrix; the
 * frozen geometry never moves the poles and accepts the same x_max. */
static void test_stretch(void **state) {
  (void)state;
  es_weak_report w;
  es_err err;
  const double xs[] = {P.l, 1.94 * P.l};
  for (int i = 0; i < 2; i++) {
    es_err_clear(&err);
    assert_int_equal(es_weak_check(&G, K, xs[i], LC.floquet, ES_GEOMETRY_DYNAMIC, 1.0, &w, &err), ES_EPREMISE);
    assert_int_equal(err.premise, ES_PREMISE_POLES_CROSS);
    assert_int_equal(w.verdict, ES_WEAK_FAIL);
    assert_int_equal(w.undefined, 1); /* no simulation either */
    assert_true(w.stretch == xs[i] / P.l && w.excess == w.stretch);
    assert_non_null(strstr(err.msg, "reaches the cell length"));
    assert_non_null(strstr(err.msg, "the frozen geometry or a smaller mu"));
    assert_int_equal(es_weak_check(&G, K, xs[i], LC.floquet, ES_GEOMETRY_FROZEN, 1.0, &w, &err), ES_OK);
    assert_int_equal(w.verdict, ES_WEAK_OK);
    assert_true(w.stretch == xs[i] / P.l);
  }
  /* below l the dynamic check samples the grid (whatever its verdict) */
  es_err_clear(&err);
  es_weak_check(&G, K, 0.5 * P.l, LC.floquet, ES_GEOMETRY_DYNAMIC, 1.0, &w, &err);
  assert_true(w.stretch == 0.5);
  assert_true(w.kappa_self > 0);
  assert_null(strstr(w.message, "reaches the cell length"));
}

/* Expected: non-positive or non-finite k, negative or non-finite x_max and
 * a negative scale are refused before anything is computed. */
static void test_bad_arguments(void **state) {
  (void)state;
  es_weak_report w;
  es_err err;
  const struct {
    double k, x, s;
  } bad[] = {{0, 1, 1}, {-1, 1, 1}, {NAN, 1, 1}, {INFINITY, 1, 1},
             {1, -1, 1}, {1, NAN, 1}, {1, INFINITY, 1}, {1, 1, -1}, {1, 1, NAN}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    es_err_clear(&err);
    assert_int_equal(es_weak_check(&G, bad[i].k, bad[i].x, LC.floquet, ES_GEOMETRY_FROZEN, bad[i].s, &w, &err),
                     ES_EINVAL);
    assert_non_null(strstr(err.msg, "bad arguments"));
  }
  /* the Floquet exponent of an attracting cycle is negative and finite */
  const double badf[] = {0, 1, NAN, -INFINITY};
  for (size_t i = 0; i < sizeof badf / sizeof badf[0]; i++) {
    es_err_clear(&err);
    assert_int_equal(es_weak_check(&G, K, LC.x_max, badf[i], ES_GEOMETRY_FROZEN, 1, &w, &err),
                     ES_EINVAL);
    assert_non_null(strstr(err.msg, "Floquet"));
  }
}

/* The relaxation criterion: ρ = κ_inter κ_self/λ² exactly as defined, from
 * the cycles' own Floquet exponents; scene B (θ = 0, d = 2.5 l) of the
 * paper's medium: ρ = 0.08 at μ = 0.03 (refused, the direct simulation is
 * 125% off the phase model there), 7e-3 at μ = 0.1 (warned; 1.5%), 8e-4 at
 * μ = 0.3 (accepted); at μ = 1 ρ is below 1e-4. */
static void test_relaxation(void **state) {
  (void)state;
  es_pair b = G;
  es_compliance_pair_set(&b, 0, 0, 2.5 * P.l);
  const struct { double mu; es_status st; es_weak_verdict v; } c[] = {
      {0.03, ES_EPREMISE, ES_WEAK_FAIL}, {0.1, ES_OK, ES_WEAK_WARN}, {0.3, ES_OK, ES_WEAK_OK},
      {1, ES_OK, ES_WEAK_OK}};
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
    es_limitcycle lc = {0};
    es_err err;
    es_err_clear(&err);
    assert_int_equal(es_limitcycle_compute(&lc, c[i].mu, 128, 1e-10, NULL, NULL, &err), ES_OK);
    assert_true(lc.floquet < 0);
    es_weak_report w;
    es_status st = es_weak_check(&b, K, lc.x_max, lc.floquet, ES_GEOMETRY_DYNAMIC, 1, &w, &err);
    ES_LOG("mu = %g: Floquet %.4g, kappa_self %.4g, kappa_inter %.4g, rho %.3g, verdict %d",
           c[i].mu, lc.floquet, w.kappa_self, w.kappa_inter, w.relax, (int)w.verdict);
    assert_int_equal(st, c[i].st);
    assert_int_equal(w.verdict, c[i].v);
    assert_true(w.relax == w.kappa_inter * w.kappa_self / (lc.floquet * lc.floquet));
    if (c[i].v != ES_WEAK_OK) assert_non_null(strstr(w.message, "relaxation"));
    if (c[i].st != ES_OK) assert_non_null(strstr(err.msg, "Floquet exponent"));
    if (c[i].mu == 1) assert_true(w.relax < 1e-4);
    es_limitcycle_free(&lc);
  }
  /* its thresholds at 10% either side, κ themselves below their warnings:
   * λ chosen so that ρ = κ_self κ_inter / λ² hits the target */
  const double ks = 0.1, ki = 0.01, t[4] = {0.9 * ES_WEAK_RELAX_WARN, 1.1 * ES_WEAK_RELAX_WARN,
                                            0.9 * ES_WEAK_RELAX_FAIL, 1.1 * ES_WEAK_RELAX_FAIL};
  const es_weak_verdict v[4] = {ES_WEAK_OK, ES_WEAK_WARN, ES_WEAK_WARN, ES_WEAK_FAIL};
  for (int i = 0; i < 4; i++) {
    es_weak_report w;
    es_err err;
    es_status st = check_at_floquet(ks, ki, -sqrt(ks * ki / t[i]), &w, &err);
    assert_int_equal(w.verdict, v[i]);
    assert_int_equal(st, v[i] == ES_WEAK_FAIL ? ES_EPREMISE : ES_OK);
    ES_ASSERT_REL(w.relax, t[i], 8 * ES_EPS);
    if (v[i] == ES_WEAK_FAIL) ES_ASSERT_REL(w.excess, 1.1, 8 * ES_EPS);
  }
}

ES_TEST_MAIN(setup, es_test_cycle_teardown, test_paper_frozen, test_paper_dynamic,
             test_thresholds, test_stretch, test_bad_arguments, test_relaxation)

/* Tests of es_dns: the phase read-out and its sign, the direct simulation
 * against the phase model (weak-coupling limit), locking of the paper's
 * scenes, the coupled period against the predicted frequency, and RK4
 * against the adaptive integrator. */
#include "es_test.h"
#include "es_test_cycle.h"

#include <stdlib.h>
#include <string.h>

#include "es_compliance.h"
#include "es_dns.h"
#include "es_gamma.h"
#include "es_limitcycle.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_selfcycle.h"

/* LC, Z: the bare cycle (es_test_cycle.h); LCS, ZS: with the self-response */
static es_limitcycle LCS;
static es_prc ZS;
static es_selfcycle SELF;

static int setup(void **state) {
  if (es_test_cycle_setup(state) != 0) return -1;
  es_err err;
  es_pair g;
  es_params_pair(&g, &P);
  es_selfcycle_init(&SELF, &g, es_params_stiffness(&P), ES_GEOMETRY_DYNAMIC);
  if (es_selfcycle_compute(&SELF, P.mu, P.n, P.rtol, &LCS, &ZS, &err) != ES_OK) return -1;
  return 0;
}

static int teardown(void **state) {
  es_prc_free(&ZS);
  es_limitcycle_free(&LCS);
  return es_test_cycle_teardown(state);
}

typedef struct {
  es_pair g;
  es_gamma_workspace *ws;
  es_dns_result r;
} run;

static void simulate_on(run *x, const es_limitcycle *lc, const es_prc *z, double t1, double t2,
                        double d, double scale, double dphi0, double tmax, es_dns_method method) {
  es_params_pair(&x->g, &P);
  es_compliance_pair_set(&x->g, t1, t2, d);
  es_err err;
  double k = es_params_stiffness(&P);
  assert_int_equal(es_gamma_workspace_alloc(&x->ws, lc, z, P.cheb, &err), ES_OK);
  assert_int_equal(es_gamma_compute(x->ws, &x->g, k, ES_GEOMETRY_DYNAMIC, scale, &err), ES_OK);
  es_dns_config c = {.sys = {.pair = &x->g, .mu = P.mu, .k = k, .scale = scale,
                     .geometry = ES_GEOMETRY_DYNAMIC}, .method = method, .dt = P.dt,
                     .rtol = 1e-11, .tmax = tmax, .dphi0 = dphi0};
  if (es_dns_run(&c, lc, &x->r, &err) != ES_OK) {
    print_error("%s\n", err.msg);
    fail();
  }
}

static void simulate(run *x, double t1, double t2, double d, double scale, double dphi0,
                     double tmax, es_dns_method method) {
  simulate_on(x, &LC, &Z, t1, t2, d, scale, dphi0, tmax, method);
}

static void release(run *x) {
  es_dns_result_free(&x->r);
  es_gamma_workspace_free(x->ws);
}

static void test_sync_time_rule(void **state) {
  (void)state;
  double t[20], d[20];
  for (int i = 0; i < 20; i++) {
    t[i] = i;
    d[i] = i < 8 ? 1.0 - 0.1 * i : 0.05 * (i % 2); /* locked to ~0 from i = 8 on */
  }
  d[19] = 0.0;
  ES_ASSERT_ABS(es_dns_sync_time(t, d, 20, 0.1), 8.0, 0);
  /* a record whose last tenth is not locked has no sync time */
  d[18] = 0.5;
  assert_true(isinf(es_dns_sync_time(t, d, 20, 0.1)));
}

/* Without interaction Δφ is conserved; its first reading has the sign of
 * Δφ0 (φ2 - φ1, not its negative) and differs from it only by the
 * isochron offset caused by the self-response transient, O(κ). */
static void test_readout_sign_and_conservation(void **state) {
  (void)state;
  double starts[] = {1.0, -2.0, 0.3};
  for (int i = 0; i < 3; i++) {
    run x;
    simulate(&x, M_PI / 2, 0, 40, 0.0, starts[i], 600, ES_DNS_RK4);
    const es_dns_result *r = &x.r;
    ES_LOG("dphi0 = %+.2f: first reading %+.6f, last %+.6f (%zu beats)", starts[i], r->dphi[0],
           r->final_dphi, r->nbeats);
    ES_ASSERT_ABS(r->dphi[0], starts[i], 0.05);
    /* after the transient (Floquet factor e^{-1.06 t}) nothing drifts */
    /* the read-out's cubic Hermite crossing times err by O(dt⁴) ~ 1e-6 rad,
     * varying with where a crossing falls inside a step */
    ES_ASSERT_ABS(r->dphi[r->nbeats - 1], r->dphi[r->nbeats / 2], 1e-5);
    release(&x);
  }
}

/* Phase model started from the first DNS reading (the isochron offset of the
 * self-response transient is not part of the phase model), linearly
 * interpolated between its samples one period apart. */
static double model_error(run *x, double *drift) {
  const es_dns_result *r = &x->r;
  const es_gamma_result *g = es_gamma_workspace_result(x->ws);
  double *pt, *pd;
  size_t np;
  es_err err;
  double t0 = r->t[0], tmax = r->t[r->nbeats - 1] - t0;
  assert_int_equal(es_dns_phase_model(g, r->dphi[0], tmax, 0.5, &pt, &pd, &np, &err), ES_OK);
  double worst = 0;
  for (size_t i = 0; i < r->nbeats; i++) {
    double u = (r->t[i] - t0) / 0.5;
    size_t j = (size_t)u;
    if (j + 1 >= np) break;
    double a = pd[j], b = a + es_phase_wrap(pd[j + 1] - a);
    double model = a + (u - j) * (b - a);
    double e = fabs(es_phase_wrap(r->dphi[i] - model));
    if (e > worst) worst = e;
  }
  *drift = fabs(es_phase_wrap(r->dphi[0] - pd[np - 1]));
  free(pt);
  free(pd);
  return worst;
}

/* With Γ built on the bare cycle (the paper's reduction) the DNS error has a
 * floor of order κ (the self-response stiffens each cell by κ ~ 5% and
 * reshapes its cycle, which the bare Γ ignores); built on the cycle with the
 * self-response, the error falls with the coupling, as weak coupling
 * demands. Both are measured; only the second must vanish. */
static void test_follows_phase_model(void **state) {
  (void)state;
  double scales[] = {16, 4, 1}, errs[2][3];
  for (int base = 0; base < 2; base++)
    for (int i = 0; i < 3; i++) {
      run x;
      /* run for 4/ΔΓ so that most of the drift happens in every case */
      simulate_on(&x, base ? &LCS : &LC, base ? &ZS : &Z, 0, 0, 50, scales[i], 2.5,
                  4 / (5.0e-4 * scales[i]), ES_DNS_RK4);
      double drift, e = model_error(&x, &drift);
      errs[base][i] = e / drift;
      ES_LOG("%s cycle, coupling x%-4g: max |DNS - phase model| = %.3e rad over a drift of %.3f "
             "rad (%.2f%%)",
             base ? "self" : "bare", scales[i], e, drift, 100 * errs[base][i]);
      release(&x);
    }
  /* bare cycle: a few percent, approaching the κ floor from above */
  assert_true(errs[0][0] < 0.1);
  assert_true(errs[0][2] < errs[0][0]);
  assert_true(errs[0][2] > 0.2 * 0.048); /* the floor is there: O(κ) */
  /* self cycle: a few percent at x16 and falling roughly like the coupling */
  assert_true(errs[1][0] < 0.05);
  assert_true(errs[1][1] < 0.5 * errs[1][0]);
  assert_true(errs[1][2] < 0.5 * errs[1][1]);
}

static void test_scenes_lock(void **state) {
  (void)state;
  struct {
    char name;
    double t1, t2, d, tmax;
    double want;
  } sc[] = {{'A', M_PI / 2, M_PI / 2, 40, 9e4, 0},
            {'B', 0, 0, 50, 2e4, 0},
            {'C', M_PI / 2, 0, 40, 3e4, M_PI}};
  for (int s = 0; s < 3; s++) {
    /* one start near the unstable root (π for A, B; 0 for C) */
    double starts[] = {1.5, -2.0, sc[s].want == 0 ? 2.9 : 0.2};
    for (int i = 0; i < 3; i++) {
      run x;
      /* leaving the unstable root takes longer: ~ ln(1/δ)/|Γ'| more */
      double tmax = sc[s].tmax * (i == 2 ? 1.6 : 1.0);
      simulate(&x, sc[s].t1, sc[s].t2, sc[s].d, 1.0, starts[i], tmax, ES_DNS_RK4);
      const es_gamma_result *g = es_gamma_workspace_result(x.ws);
      double *pt, *pd;
      size_t np;
      es_err err;
      assert_int_equal(es_dns_phase_model(g, starts[i], tmax, LC.T0, &pt, &pd, &np, &err), ES_OK);
      ES_LOG("scene %c, dphi0 = %+.2f: DNS final %+.5f (sync %.0f), phase model %+.5f (sync %.0f)",
             sc[s].name, starts[i], x.r.final_dphi, x.r.sync_time, pd[np - 1],
             es_dns_sync_time(pt, pd, np, 0.1));
      /* the same state by the paper's rule (|Δφ*| < 0.1 or |π - |Δφ*|| < 0.1) */
      es_state want = sc[s].want == 0 ? ES_STATE_IN_PHASE : ES_STATE_ANTI_PHASE;
      assert_int_equal(es_gamma_classify(x.r.final_dphi), want);
      assert_int_equal(es_gamma_classify(pd[np - 1]), want);
      assert_true(isfinite(x.r.sync_time));
      free(pt);
      free(pd);
      release(&x);
    }
  }
}

/* The locked pair beats at Ω + Γ1(Δφ*): with first-order Ω this is right to
 * O(κ²) ~ 3e-4, with the exact single-cell frequency far better. */
static void test_coupled_period(void **state) {
  (void)state;
  run x;
  simulate(&x, M_PI / 2, 0, 40, 1.0, 3.0, 2e4, ES_DNS_RK4);
  const es_gamma_result *g = es_gamma_workspace_result(x.ws);
  double k = es_params_stiffness(&P), om_exact;
  es_err err;
  assert_int_equal(
      es_selfcycle_exact_frequency(&x.g, k, ES_GEOMETRY_DYNAMIC, P.mu, P.n, P.rtol, &om_exact, &err), ES_OK);
  double g1 = es_gamma_eval(g, 1, g->dphi_star, NULL);
  double dns = x.r.period / LC.T0;
  double first = Z.Omega0 / (g->Omega + g1), exact = Z.Omega0 / (om_exact + g1);
  ES_LOG("T/T0: DNS %.8f, phase model %.8f (first-order Omega), %.8f (exact self frequency)", dns,
         first, exact);
  ES_ASSERT_ABS(dns, first, 1e-3);
  ES_ASSERT_ABS(dns, exact, 1e-4);
  release(&x);
}

static void test_rk4_against_adaptive(void **state) {
  (void)state;
  run a, b;
  simulate(&a, M_PI / 2, 0, 40, 1.0, 1.5708, 2.5e4, ES_DNS_RK4);
  simulate(&b, M_PI / 2, 0, 40, 1.0, 1.5708, 2.5e4, ES_DNS_ADAPTIVE);
  double dl = fabs(es_phase_wrap(a.r.final_dphi - b.r.final_dphi));
  double dsync = fabs(a.r.sync_time - b.r.sync_time) / b.r.sync_time;
  ES_LOG("RK4 dt = 0.1 (%zu steps) against rk8pd rtol 1e-11 (%zu steps): locked dphi differs by "
         "%.2e rad, sync time by %.2e relative, period by %.2e",
         a.r.steps, b.r.steps, dl, dsync, fabs(a.r.period / b.r.period - 1));
  /* RK4's global phase error at dt = 0.1 is ~1e-5 per period: tiny on both */
  assert_true(dl < 1e-3);
  assert_true(dsync < 1e-2);
  release(&a);
  release(&b);
}

/* A cell's poles meet at X = -l, where M is singular: the check refuses
 * extensions within 10⁻³ l of it and says the run went away far beyond it
 * or on a NaN. A coupling 10⁴ times the paper's drives cell 2 of scene B
 * there: the adaptive integrator used to creep towards X = -l with steps
 * of 1e-9 (hours for t = 50); now every method stops with that message. */
static void test_pole_crossing(void **state) {
  (void)state;
  es_pair g;
  es_params_pair(&g, &P);
  es_compliance_pair_set(&g, 0.0, 0.0, 50.0);
  es_dns_system sys = {.pair = &g, .mu = P.mu, .k = es_params_stiffness(&P), .scale = 1e4,
                       .geometry = ES_GEOMETRY_DYNAMIC};
  es_err err;
  double l = g.l;
  assert_int_equal(es_dns_check_extensions(&sys, 1.2, -1.2, &err), ES_OK);
  assert_int_equal(es_dns_check_extensions(&sys, 3 * l, -0.998 * l, &err), ES_OK);
  assert_int_equal(es_dns_check_extensions(&sys, 0.0, -0.9995 * l, &err), ES_EPREMISE);
  assert_int_equal(err.premise, ES_PREMISE_BREAKDOWN);
  assert_non_null(strstr(err.msg, "reached -l"));
  assert_int_equal(es_dns_check_extensions(&sys, -1.5 * l, 0.0, &err), ES_EPREMISE);
  assert_non_null(strstr(err.msg, "reached -l"));
  assert_int_equal(es_dns_check_extensions(&sys, -3 * l, 0.0, &err), ES_EPREMISE);
  assert_non_null(strstr(err.msg, "ran away"));
  assert_int_equal(es_dns_check_extensions(&sys, NAN, -0.5 * l, &err), ES_EPREMISE);
  assert_non_null(strstr(err.msg, "ran away"));
  const es_dns_method methods[2] = {ES_DNS_ADAPTIVE, ES_DNS_RK4};
  for (int m = 0; m < 2; m++) {
    es_dns_config c = {.sys = sys, .method = methods[m], .dt = P.dt, .rtol = 1e-11, .tmax = 50,
                       .dphi0 = 0.5};
    es_dns_result r;
    assert_int_equal(es_dns_run(&c, &LC, &r, &err), ES_EPREMISE); /* broke down: exit 3 */
    assert_int_equal(err.premise, ES_PREMISE_BREAKDOWN);
    ES_LOG("coupling x1e4, %s: %s", m ? "RK4" : "adaptive", err.msg);
    assert_true(strstr(err.msg, "reached -l") || strstr(err.msg, "ran away") ||
                strstr(err.msg, "not finite"));
  }
}


/* Runs of the pair (θ1, θ2) at d = 2.5 l, coupling x10 (locks within ~1e4
 * time units), from dphi0 with the criterion (tol 1e-3 rad, 3 e-folding
 * times, stop when locked) and M from the interpolants, plain or
 * projective. */
static void run_lock(run *x, double t1, double t2, double dphi0, double tmax,
                     es_dns_integration integ) {
  es_params_pair(&x->g, &P);
  es_compliance_pair_set(&x->g, t1, t2, 2.5 * P.l);
  es_err err;
  double k = es_params_stiffness(&P);
  assert_int_equal(es_gamma_workspace_alloc(&x->ws, &LC, &Z, P.cheb, &err), ES_OK);
  assert_int_equal(es_gamma_compute(x->ws, &x->g, k, ES_GEOMETRY_DYNAMIC, 10, &err), ES_OK);
  es_dns_config c = {.sys = {.pair = &x->g, .mu = P.mu, .k = k, .scale = 10,
                     .geometry = ES_GEOMETRY_DYNAMIC}, .method = ES_DNS_RK4, .dt = P.dt,
                     .tmax = tmax, .dphi0 = dphi0, .compliance = ES_DNS_M_CHEBYSHEV,
                     .lock = {.tol = 1e-3, .efolds = 3, .stop = ES_LOCK_STOP_LOCKED},
                     .integration = integ, .readout = ES_DNS_READOUT_NEWTON};
  if (es_dns_run(&c, &LC, &x->r, &err) != ES_OK) {
    print_error("%s\n", err.msg);
    fail();
  }
}

/* The reduced form of the subset comparison (tests/sweep_subset.sh runs the
 * 10° map at x1 against plain runs to 1e6): four pairs, two starts each, at
 * x10. Expected: plain and projective runs both lock (well before the cap),
 * at the same Δφ within the lock tolerance (1e-3 rad; both find the same
 * root of the same dynamics, measured: <= 1e-4), the plain run stops at its
 * lock (t_end < tmax), and the projective one costs a fraction of its
 * steps. */
static void test_projective_against_plain(void **state) {
  (void)state;
  const double cells[][2] = {{M_PI / 6, M_PI / 3}, {0, 0}, {M_PI / 2, 0}, {M_PI / 3, 2 * M_PI / 3}};
  const double starts[] = {-2.5, 2.0};
  double worst = 0, steps[2] = {0, 0};
  for (size_t i = 0; i < 4; i++)
    for (size_t j = 0; j < 2; j++) {
      run a, b;
      run_lock(&a, cells[i][0], cells[i][1], starts[j], 2e5, ES_DNS_PLAIN);
      run_lock(&b, cells[i][0], cells[i][1], starts[j], 2e5, ES_DNS_PROJECTIVE);
      double d = fabs(es_phase_wrap(a.r.final_dphi - b.r.final_dphi));
      ES_LOG("(%3.0f, %3.0f) deg from %+.1f: plain %+.6f at t = %.0f (%zu steps), projective "
             "%+.6f at t = %.0f (%zu steps, %zu bursts); slopes %.3g, %.3g", cells[i][0] * 180 / M_PI,
             cells[i][1] * 180 / M_PI, starts[j], a.r.final_dphi, a.r.t_end, a.r.steps + a.r.extra_steps,
             b.r.final_dphi, b.r.t_end, b.r.steps + b.r.extra_steps, b.r.bursts, a.r.slope, b.r.slope);
      assert_int_equal(a.r.verdict, ES_LOCK_LOCKED);
      assert_int_equal(b.r.verdict, ES_LOCK_LOCKED);
      assert_true(a.r.t_end < 2e5);
      assert_true(d < 1e-3);
      worst = fmax(worst, d);
      steps[0] += (double)(a.r.steps + a.r.extra_steps);
      steps[1] += (double)(b.r.steps + b.r.extra_steps);
      release(&a);
      release(&b);
    }
  ES_LOG("largest difference %.2e rad; projective/plain steps %.3f", worst, steps[1] / steps[0]);
  assert_true(steps[1] < 0.5 * steps[0]);
}

/* Expected: runs started next to the phase model's unstable root (1e-3 and
 * 1e-6 rad off, both sides) of two pairs leave it: none is declared locked
 * within 0.05 rad of it; they lock at a stable root instead (the false-lock
 * rate of make bench's lockcheck, reduced). */
static void test_no_lock_at_unstable_root(void **state) {
  (void)state;
  const double cells[][2] = {{M_PI / 6, M_PI / 3}, {M_PI / 2, 0}};
  for (size_t i = 0; i < 2; i++) {
    run x;
    run_lock(&x, cells[i][0], cells[i][1], 0.0, 100, ES_DNS_PLAIN); /* for Γ */
    const es_gamma_result *g = es_gamma_workspace_result(x.ws);
    assert_true(g->nunstable >= 1);
    double u = g->unstable[0];
    release(&x);
    const double off[] = {1e-3, -1e-3, 1e-6, -1e-6};
    for (size_t j = 0; j < 4; j++) {
      run y;
      run_lock(&y, cells[i][0], cells[i][1], u + off[j], 1e7, ES_DNS_PROJECTIVE);
      ES_LOG("(%3.0f, %3.0f) deg, unstable root %+.5f %+.0e: verdict %d at %+.5f, t = %.0f",
             cells[i][0] * 180 / M_PI, cells[i][1] * 180 / M_PI, u, off[j], y.r.verdict,
             y.r.final_dphi, y.r.t_end);
      assert_int_equal(y.r.verdict, ES_LOCK_LOCKED);
      assert_true(fabs(es_phase_wrap(y.r.final_dphi - u)) > 0.05);
      release(&y);
    }
  }
}

/* Expected: with stop = tmax a criterion still decides (locked) but the
 * run goes to tmax; without a criterion there is no verdict and no rate. */
static void test_criterion_without_stop(void **state) {
  (void)state;
  run x;
  es_params_pair(&x.g, &P);
  es_compliance_pair_set(&x.g, M_PI / 2, 0, 50);
  es_err err;
  double k = es_params_stiffness(&P);
  es_dns_config c = {.sys = {.pair = &x.g, .mu = P.mu, .k = k, .scale = 10,
                     .geometry = ES_GEOMETRY_DYNAMIC}, .method = ES_DNS_RK4, .dt = P.dt,
                     .tmax = 3e4, .dphi0 = 1.0,
                     .lock = {.tol = 1e-3, .efolds = 3, .stop = ES_LOCK_STOP_TMAX},
                     .readout = ES_DNS_READOUT_NEWTON};
  assert_int_equal(es_dns_run(&c, &LC, &x.r, &err), ES_OK);
  assert_int_equal(x.r.verdict, ES_LOCK_LOCKED);
  ES_ASSERT_ABS(x.r.t_end, 3e4, 1e-9);
  es_dns_result_free(&x.r);
  c.lock.tol = 0;
  c.readout = ES_DNS_READOUT_HERMITE;
  assert_int_equal(es_dns_run(&c, &LC, &x.r, &err), ES_OK);
  assert_int_equal(x.r.verdict, ES_LOCK_RUNNING);
  assert_true(isnan(x.r.rate));
  es_dns_result_free(&x.r);
  /* projective needs RK4 and a criterion */
  c.integration = ES_DNS_PROJECTIVE;
  assert_int_equal(es_dns_run(&c, &LC, &x.r, &err), ES_EINVAL);
  c.lock.tol = 1e-3;
  c.method = ES_DNS_ADAPTIVE;
  assert_int_equal(es_dns_run(&c, &LC, &x.r, &err), ES_EINVAL);
}

ES_TEST_MAIN(setup, teardown, test_sync_time_rule, test_readout_sign_and_conservation,
             test_follows_phase_model, test_coupled_period, test_rk4_against_adaptive,
             test_scenes_lock, test_pole_crossing, test_projective_against_plain,
             test_no_lock_at_unstable_root, test_criterion_without_stop)

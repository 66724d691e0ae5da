/* Tests of es_noise: the stochastic Heun scheme on an Ornstein–Uhlenbeck
 * process, its D → 0 limit against RK4 and the √D scaling of the noise's
 * effect, the stationary density against a closed form (sinusoidal Γ) and
 * against a finite-difference solution of the stationary Fokker–Planck
 * equation, phase-model R against Langevin R for scene C, determinism per
 * seed at any thread count, and the free cell's beat-interval CV against
 * the phase-diffusion prediction. */
#include "es_test.h"
#include "es_test_cycle.h"

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_sf_bessel.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "es_compliance.h"
#include "es_gamma.h"
#include "es_limitcycle.h"
#include "es_noise.h"
#include "es_params.h"
#include "es_prc.h"

static es_gamma_workspace *WS;
static es_pair PC; /* scene C */

static int setup(void **state) {
  if (es_test_cycle_setup(state) != 0) return -1;
  es_err err;
  if (es_gamma_workspace_alloc(&WS, &LC, &Z, P.cheb, &err) != ES_OK) return -1;
  P.theta1 = M_PI / 2;
  P.theta2 = 0;
  P.d = 2 * P.l;
  es_params_pair(&PC, &P);
  return 0;
}

static int teardown(void **state) {
  es_gamma_workspace_free(WS);
  return es_test_cycle_teardown(state);
}

/* ---- Ornstein–Uhlenbeck: dX = −θX dτ + √(2D) dW, stationary variance D/θ ---- */
typedef struct {
  double theta;
} ou_ctx;
static int ou_field(void *ctx, const double *q, double *f) {
  f[0] = -((ou_ctx *)ctx)->theta * q[0];
  return 0;
}

static void test_ou_variance(void **state) {
  (void)state;
  double theta = 1, D = 0.5, h = 0.05, amp[1] = {sqrt(2 * D)};
  ou_ctx c = {theta};
  int chains = 20000, steps = 200; /* 10 relaxation times from X = 0 */
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, 12345);
  double s2 = 0, s4 = 0;
  for (int j = 0; j < chains; j++) {
    double q[1] = {0}, f0[1], work[2];
    ou_field(&c, q, f0);
    for (int i = 0; i < steps; i++) es_noise_heun_step(ou_field, &c, 1, amp, q, f0, h, r, work);
    s2 += q[0] * q[0];
    s4 += q[0] * q[0] * q[0] * q[0];
  }
  gsl_rng_free(r);
  double var = s2 / chains, se = sqrt((s4 / chains - var * var) / chains);
  /* Heun's stationary variance differs from D/θ by −(θh)²/4 relative, and
   * the start at 0 leaves e^{−20}: both far below the statistical error */
  double want = D / theta, bias = want * theta * theta * h * h / 4;
  print_message("# OU variance %.5f +- %.5f, exact %.5f (Heun bias %.1e)\n", var, se, want, bias);
  ES_ASSERT_ABS(var, want, 3 * se + bias);
  /* the statistical error itself is what it should be: 2% at 20000 chains */
  assert_true(se < 0.02 * want);
}

/* ---- D → 0 ------------------------------------------------------------------ */
static es_noise_langevin_config pair_config(double D, double dt) {
  es_noise_langevin_config c = {.sys = {.pair = &PC, .mu = LC.mu, .k = es_params_stiffness(&P),
                                .scale = 1, .geometry = ES_GEOMETRY_DYNAMIC}, .D = D, .dt = dt,
                                .tmax = 0, .dphi0 = 1.0, .seed = 7, .realisations = 2,
                                .nbins = 16};
  return c;
}

static void start_state(double q[4]) {
  es_err err;
  double a[2], b[2];
  assert_int_equal(es_limitcycle_state(&LC, 0, a, &err), ES_OK);
  assert_int_equal(es_limitcycle_state(&LC, 1.0, b, &err), ES_OK);
  q[0] = a[0]; q[1] = a[1]; q[2] = b[0]; q[3] = b[1];
}

static void rk4(const es_noise_langevin_config *c, double q[4], double h, size_t n) {
  es_err err;
  for (size_t s = 0; s < n; s++) {
    double k1[4], k2[4], k3[4], k4[4], t[4];
    assert_int_equal(es_noise_pair_field(c, q, k1, &err), ES_OK);
    for (int i = 0; i < 4; i++) t[i] = q[i] + 0.5 * h * k1[i];
    assert_int_equal(es_noise_pair_field(c, t, k2, &err), ES_OK);
    for (int i = 0; i < 4; i++) t[i] = q[i] + 0.5 * h * k2[i];
    assert_int_equal(es_noise_pair_field(c, t, k3, &err), ES_OK);
    for (int i = 0; i < 4; i++) t[i] = q[i] + h * k3[i];
    assert_int_equal(es_noise_pair_field(c, t, k4, &err), ES_OK);
    for (int i = 0; i < 4; i++) q[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}

static double dist4(const double a[4], const double b[4]) {
  double s = 0;
  for (int i = 0; i < 4; i++) s += (a[i] - b[i]) * (a[i] - b[i]);
  return sqrt(s);
}

static void test_zero_noise_is_deterministic_order2(void **state) {
  (void)state;
  es_err err;
  double T = 20, ref[4], e[2];
  /* reference: RK4 at h = 0.001 (error ~1e-13, far below Heun's) */
  es_noise_langevin_config c = pair_config(0, 0.001);
  start_state(ref);
  rk4(&c, ref, 0.001, (size_t)(T / 0.001 + 0.5));
  double hs[2] = {0.02, 0.01};
  for (int k = 0; k < 2; k++) {
    double q[4];
    start_state(q);
    c = pair_config(0, hs[k]);
    assert_int_equal(es_noise_pair_advance(&c, q, (size_t)(T / hs[k] + 0.5), NULL, &err), ES_OK);
    e[k] = dist4(q, ref);
  }
  print_message("# Heun D = 0 vs RK4 over T = 20: %.3e (h = 0.02), %.3e (h = 0.01), ratio %.3f\n",
                e[0], e[1], e[0] / e[1]);
  /* deterministic Heun is second order: halving h divides the error by 4 */
  ES_ASSERT_ABS(e[0] / e[1], 4.0, 0.4);
  assert_true(e[1] < 1e-3);
}

static void test_small_noise_scales_as_sqrt_D(void **state) {
  (void)state;
  es_err err;
  double T = 20, h = 0.01, q0[4], dev[2], Ds[2] = {1e-6, 1e-8};
  start_state(q0);
  double det[4];
  memcpy(det, q0, sizeof det);
  es_noise_langevin_config c = pair_config(0, h);
  size_t n = (size_t)(T / h + 0.5);
  assert_int_equal(es_noise_pair_advance(&c, det, n, NULL, &err), ES_OK);
  for (int k = 0; k < 2; k++) {
    double q[4];
    memcpy(q, q0, sizeof q);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 99); /* the same path of W at both D */
    c = pair_config(Ds[k], h);
    assert_int_equal(es_noise_pair_advance(&c, q, n, r, &err), ES_OK);
    gsl_rng_free(r);
    dev[k] = dist4(q, det);
  }
  print_message("# deviation from D = 0: %.3e (D = 1e-6), %.3e (D = 1e-8), ratio %.4f\n", dev[0],
                dev[1], dev[0] / dev[1]);
  /* additive noise, same path: the deviation is linear in √(2D) up to the
   * O(D) nonlinear response, 1e-3 relative here */
  ES_ASSERT_REL(dev[0] / dev[1], 10.0, 1e-2);
}

/* ---- the stationary density ------------------------------------------------------ */
static void test_sinusoidal_closed_form(void **state) {
  (void)state;
  es_err err;
  double re[3] = {0, 0, 0}, im[3] = {0, 0, 0};
  es_gamma_result g = {0};
  g.nmodes = 3;
  g.gre = re;
  g.gim = im;
  double a = 1e-3; /* Γ = −a sin Δφ: U = a cos Δφ, stable root 0 */
  im[1] = a / 2;
  double Ds[3] = {1e-2, 1e-3, 1e-4};
  for (int k = 0; k < 3; k++) {
    es_noise_stationary s;
    assert_int_equal(es_noise_stationary_compute(&g, Ds[k], &s, &err), ES_OK);
    double kap = a / Ds[k], I0 = gsl_sf_bessel_I0_scaled(kap), I1 = gsl_sf_bessel_I1_scaled(kap);
    /* ⟨e^{±κ cos}⟩ = I0(κ): rate = 2D/((2π)² I0²) */
    double rate = 2 * Ds[k] / (4 * M_PI * M_PI * I0 * I0) * exp(-2 * kap);
    print_message("# kappa %g: R %.16f (exact %.16f), rate %.6e (exact %.6e), n %d\n", kap, s.R,
                  I1 / I0, s.slip_rate, rate, s.n);
    ES_ASSERT_ABS(s.R, I1 / I0, 16 * ES_EPS * (1 + kap));
    ES_ASSERT_ABS(s.cos_mean, I1 / I0, 16 * ES_EPS * (1 + kap));
    ES_ASSERT_REL(s.slip_rate, rate, 64 * ES_EPS * (1 + kap));
    ES_ASSERT_ABS(s.mean_gamma, 0, 0);
    es_noise_stationary_free(&s);
  }
}

/* Finite volumes on n cells: J_{i+1/2} = Γ_{i+1/2}(P_i + P_{i+1})/2 − D(P_{i+1} − P_i)/h,
 * ∑ flux differences = 0, one row replaced by the normalisation (second order). */
static void fp_solve(const es_gamma_result *g, double D, int n, double *P) {
  double h = 2 * M_PI / n; /* cell i centred on −π + h i */
  gsl_matrix *A = gsl_matrix_calloc((size_t)n, (size_t)n);
  gsl_vector *b = gsl_vector_calloc((size_t)n), *x = gsl_vector_alloc((size_t)n);
  gsl_permutation *perm = gsl_permutation_alloc((size_t)n);
  for (int i = 0; i < n; i++) {
    int ip = (i + 1) % n, im = (i + n - 1) % n;
    double xr = -M_PI + h * (i + 0.5), xl = -M_PI + h * (i - 0.5);
    double gr = es_gamma_eval(g, 0, xr, NULL), gl = es_gamma_eval(g, 0, xl, NULL);
    /* −(J_{i+1/2} − J_{i−1/2})/h = 0 */
    *gsl_matrix_ptr(A, (size_t)i, (size_t)i) += -gr / 2 - D / h + gl / 2 - D / h;
    *gsl_matrix_ptr(A, (size_t)i, (size_t)ip) += -gr / 2 + D / h;
    *gsl_matrix_ptr(A, (size_t)i, (size_t)im) += gl / 2 + D / h;
  }
  for (int j = 0; j < n; j++) gsl_matrix_set(A, 0, (size_t)j, h);
  gsl_vector_set(b, 0, 1);
  int sg;
  assert_int_equal(gsl_linalg_LU_decomp(A, perm, &sg), 0);
  assert_int_equal(gsl_linalg_LU_solve(A, perm, b, x), 0);
  for (int i = 0; i < n; i++) P[i] = gsl_vector_get(x, (size_t)i);
  gsl_matrix_free(A);
  gsl_vector_free(b);
  gsl_vector_free(x);
  gsl_permutation_free(perm);
}

static void test_density_against_fokker_planck(void **state) {
  (void)state;
  es_err err;
  assert_int_equal(es_gamma_compute(WS, &PC, es_params_stiffness(&P), ES_GEOMETRY_DYNAMIC, 1, &err),
                   ES_OK);
  const es_gamma_result *g = es_gamma_workspace_result(WS);
  double D = 2e-4; /* barrier/D ≈ 1.7: a broad, asymmetric-free density */
  es_noise_stationary s;
  assert_int_equal(es_noise_stationary_compute(g, D, &s, &err), ES_OK);
  /* the finite-volume cells are centred on −π + h i, nodes of the spectral
   * grid when n divides its size */
  double emax[2];
  int ns[2] = {128, 256};
  for (int k = 0; k < 2; k++) {
    int n = ns[k], step = s.n / n;
    assert_true(step >= 1 && step * n == s.n);
    double *fd = malloc(sizeof(double) * (size_t)n), e = 0;
    fp_solve(g, D, n, fd);
    for (int i = 0; i < n; i++) e = fmax(e, fabs(fd[i] - s.P[i * step]));
    emax[k] = e;
    free(fd);
  }
  double pmax = 0;
  for (int j = 0; j < s.n; j++) pmax = fmax(pmax, s.P[j]);
  print_message("# FP finite volumes vs spectral density: max error %.3e (n = 128), %.3e (256), "
                "ratio %.3f, P max %.3f, R %.6f\n", emax[0], emax[1], emax[0] / emax[1], pmax, s.R);
  /* second-order scheme: the error falls by 4 when the cells halve, and it
   * is small against the density */
  ES_ASSERT_ABS(emax[0] / emax[1], 4.0, 0.3);
  assert_true(emax[1] < 1e-3 * pmax);
  /* the peak is at the stable root (anti-phase): P(π) > P(0) */
  assert_true(s.P[0] > s.P[s.n / 2]);
  assert_true(s.cos_mean < 0);
  es_noise_stationary_free(&s);
}

/* ---- phase model against the Langevin ensemble, scene C --------------------------- */
static void test_phase_model_vs_langevin(void **state) {
  (void)state;
  es_err err;
  /* 16× the coupling: relaxation in ~200 time units keeps the ensemble
   * short; the phase model's own error there is ~4 % of the drift */
  double scale = 16, k = es_params_stiffness(&P);
  assert_int_equal(es_gamma_compute(WS, &PC, k, ES_GEOMETRY_DYNAMIC, scale, &err), ES_OK);
  const es_gamma_result *g = es_gamma_workspace_result(WS);
  double zy2 = es_noise_zy2(&Z), Ds[2] = {2.5e-3, 6e-3};
  for (int i = 0; i < 2; i++) {
    es_noise_stationary s;
    assert_int_equal(es_noise_stationary_compute(g, 2 * zy2 * Ds[i], &s, &err), ES_OK);
    es_noise_langevin_config c = {.sys = {.pair = &PC, .mu = LC.mu, .k = k, .scale = scale,
                                  .geometry = ES_GEOMETRY_DYNAMIC}, .D = Ds[i], .dt = 0.1,
                                  .tmax = 6000, .dphi0 = M_PI, .seed = 3, .realisations = 8,
                                  .nbins = 32};
    es_noise_langevin_result lr;
    assert_int_equal(es_noise_langevin_run(&c, &LC, &Z, &lr, &err), ES_OK);
    print_message("# D %g: R phase model %.4f, Langevin %.4f +- %.4f; cos %.4f vs %.4f +- %.4f; "
                  "slip rate %.3e vs %.3e +- %.1e\n", Ds[i], s.R, lr.R, lr.R_stderr, s.cos_mean,
                  lr.cos_mean, lr.cos_stderr, s.slip_rate, lr.slip_rate, lr.slip_stderr);
    ES_ASSERT_ABS(lr.R, s.R, 3 * lr.R_stderr);
    ES_ASSERT_ABS(lr.cos_mean, s.cos_mean, 3 * lr.cos_stderr);
    es_noise_langevin_free(&lr);
    es_noise_stationary_free(&s);
  }
}

/* ---- determinism ---------------------------------------------------------------- */
static void run_small(unsigned long seed, int threads, es_noise_langevin_result *lr) {
  es_err err;
  es_noise_langevin_config c = {.sys = {.pair = &PC, .mu = LC.mu, .k = es_params_stiffness(&P),
                                .scale = 16, .geometry = ES_GEOMETRY_DYNAMIC}, .D = 3e-3,
                                .dt = 0.1, .tmax = 200, .dphi0 = 1, .seed = seed,
                                .realisations = 5, .nbins = 16};
  omp_set_num_threads(threads);
  assert_int_equal(es_noise_langevin_run(&c, &LC, &Z, lr, &err), ES_OK);
}

static void test_same_seed_same_bytes(void **state) {
  (void)state;
  es_noise_langevin_result a, b, d;
  run_small(11, 1, &a);
  run_small(11, 2, &b);
  run_small(12, 2, &d);
  omp_set_num_threads(omp_get_num_procs());
  assert_memory_equal(&a.R, &b.R, sizeof a.R);
  assert_memory_equal(&a.R_stderr, &b.R_stderr, sizeof a.R);
  assert_memory_equal(&a.cos_mean, &b.cos_mean, sizeof a.R);
  assert_memory_equal(a.hist, b.hist, sizeof(double) * 16);
  /* another seed, another ensemble */
  assert_true(a.R != d.R);
  assert_true(memcmp(a.hist, d.hist, sizeof(double) * 16) != 0);
  assert_true(es_noise_stream_seed(11, 0) != es_noise_stream_seed(12, 0));
  assert_true(es_noise_stream_seed(11, 0) != es_noise_stream_seed(11, 1));
  es_noise_langevin_free(&a);
  es_noise_langevin_free(&b);
  es_noise_langevin_free(&d);
}

/* ---- free cell: beat-interval CV against the phase diffusion --------------------- */
static void test_free_cell_cv(void **state) {
  (void)state;
  es_err err;
  double zy2 = es_noise_zy2(&Z), cvs[2] = {0.003, 0.03};
  for (int i = 0; i < 2; i++) {
    double D = es_noise_D_from_cv(cvs[i], zy2, LC.T0);
    ES_ASSERT_REL(es_noise_beat_cv(D, zy2, LC.T0), cvs[i], 4 * ES_EPS);
    es_noise_free_result fr;
    assert_int_equal(es_noise_free_run(&LC, &Z, D, 0.01, 4000, 5, 8, &fr, &err), ES_OK);
    print_message("# free cell, predicted CV %.4f: raw %.5f +- %.5f, isochron %.5f +- %.5f, "
                  "%ld beats, mean interval/T0 %.6f\n", cvs[i], fr.cv, fr.cv_stderr, fr.cv_iso,
                  fr.cv_iso_stderr, fr.beats, fr.mean_interval / LC.T0);
    /* to first order in D the isochron-corrected CV is the prediction; the
     * next order is O(D) relative (1e-3 here) */
    ES_ASSERT_ABS(fr.cv_iso, cvs[i], 3 * fr.cv_iso_stderr + 0.02 * cvs[i]);
  }
}

ES_TEST_MAIN(setup, teardown, test_ou_variance, test_zero_noise_is_deterministic_order2,
             test_small_noise_scales_as_sqrt_D, test_sinusoidal_closed_form,
             test_density_against_fokker_planck, test_phase_model_vs_langevin,
             test_same_seed_same_bytes, test_free_cell_cv)

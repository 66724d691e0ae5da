/* Tests of es_layer (doc/layer.md): the closed-form Fourier compliances
 * against a transfer-matrix solve of the Navier equations, their half-space
 * and thin-layer limits; the real-space quadrature against an independent
 * adaptive quadrature of the full integrand; the approach to the half-space
 * as h grows (offset, kernel differences, dipole compliances M11, M12 and
 * their rates); the thin-layer kernels (simple shear, plane stress); the
 * Chebyshev table against the exact kernel over random media; ν = 1/2 and
 * negative ν; bad input; the Merkel et al. 2007 fit's error table. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_bessel.h>
#include <gsl/gsl_sf_expint.h>
#include <omp.h>
#include <string.h>

#include "es_test.h"
#include "es_greens.h"
#include "es_layer.h"

static double shear(const es_layer_medium *m) { return m->E / (2.0 * (1.0 + m->nu)); }

/* ---- the oracle for g_L, g_T: the transfer matrix of the Navier equations.
 * State y = (U, W, τ, σ) of u_x = iU e^{iqx}, u_z = W e^{iqx},
 * σ_xz = iτ e^{iqx}, σ_zz = σ e^{iqx}: y' = A y (Hooke + equilibrium,
 * finite at ν = 1/2), y(0) = e^{Ah} y(−h). The 4x4 system: the two base
 * conditions on y(−h) and τ(0) = 1, σ(0) = 0; then g_L = U(0). SH:
 * (V, T) with V' = T/μ, T' = μq²V, g_T = V(0) for T(0) = 1. */
static void transfer_solve(const es_layer_medium *m, double q0, double *gL, double *gT) {
  /* in units of h and μ (g = (h/μ) F(qh, ν)): matrix entries O(1) */
  double nu = m->nu, mu = 1.0, h = 1.0, q = q0 * m->h, unit = m->h / shear(m);
  double A[16] = {0, -q, 1 / mu, 0,
                  nu / (1 - nu) * q, 0, 0, (1 - 2 * nu) / (2 * mu * (1 - nu)),
                  2 * mu * q * q / (1 - nu), 0, 0, -nu / (1 - nu) * q,
                  0, 0, q, 0};
  for (int i = 0; i < 16; i++) A[i] *= h;
  gsl_matrix_view Av = gsl_matrix_view_array(A, 4, 4);
  gsl_matrix *P = gsl_matrix_alloc(4, 4), *S = gsl_matrix_calloc(4, 4);
  assert_int_equal(gsl_linalg_exponential_ss(&Av.matrix, P, GSL_PREC_DOUBLE), GSL_SUCCESS);
  /* base rows: no-slip U = W = 0; free-slip W = 0, τ = 0 */
  if (m->base == ES_LAYER_NO_SLIP) {
    gsl_matrix_set(S, 0, 0, 1);
    gsl_matrix_set(S, 1, 1, 1);
  } else {
    gsl_matrix_set(S, 0, 1, 1);
    gsl_matrix_set(S, 1, 2, 1);
  }
  for (int j = 0; j < 4; j++) {
    gsl_matrix_set(S, 2, j, gsl_matrix_get(P, 2, j));
    gsl_matrix_set(S, 3, j, gsl_matrix_get(P, 3, j));
  }
  double rhs[4] = {0, 0, 1, 0}, yb[4];
  gsl_vector_view bv = gsl_vector_view_array(rhs, 4), xv = gsl_vector_view_array(yb, 4);
  gsl_permutation *perm = gsl_permutation_alloc(4);
  int sg;
  gsl_linalg_LU_decomp(S, perm, &sg);
  gsl_linalg_LU_solve(S, perm, &bv.vector, &xv.vector);
  *gL = 0;
  for (int j = 0; j < 4; j++) *gL += gsl_matrix_get(P, 0, j) * yb[j];
  /* SH: exp of h [[0, 1/μ], [μq², 0]] */
  double B[4] = {0, h / mu, mu * q * q * h, 0};
  gsl_matrix_view Bv = gsl_matrix_view_array(B, 2, 2);
  gsl_matrix *Q = gsl_matrix_alloc(2, 2);
  assert_int_equal(gsl_linalg_exponential_ss(&Bv.matrix, Q, GSL_PREC_DOUBLE), GSL_SUCCESS);
  if (m->base == ES_LAYER_NO_SLIP) /* V(−h) = 0 */
    *gT = gsl_matrix_get(Q, 0, 1) / gsl_matrix_get(Q, 1, 1);
  else /* T(−h) = 0 */
    *gT = gsl_matrix_get(Q, 0, 0) / gsl_matrix_get(Q, 1, 0);
  *gL *= unit;
  *gT *= unit;
  gsl_permutation_free(perm);
  gsl_matrix_free(P);
  gsl_matrix_free(S);
  gsl_matrix_free(Q);
}

/* Closed forms against the transfer matrix over ν (ν = 1/2, negative ν),
 * both bases, qh from 1e-3 to 8. The propagator grows like e^{qh} and the
 * solve cancels such terms: its own rounding error is ~ ε e^{2qh}, hence the
 * tolerance 50 ε (1 + e^{2qh}) (at qh = 8 about 1e-7; the closed forms
 * themselves agree with 30-digit values to an ulp or two, checked once). */
static void test_fourier_transfer(void **state) {
  (void)state;
  const double nus[] = {0.5, 0.49, 0.3, 0.0, -0.5, -0.95};
  double worst = 0.0;
  for (int b = 0; b < 2; b++)
    for (int i = 0; i < 6; i++)
      for (double H = 1e-3; H <= 8.0; H *= 1.7) {
        es_layer_medium m = {5.0, nus[i], 2.5, 12.0, (es_layer_base)b};
        double q = H / m.h, gL, gT, tL, tT;
        es_layer_fourier(&m, q, &gL, &gT);
        transfer_solve(&m, q, &tL, &tT);
        double tol = 50 * ES_EPS * (1 + exp(2 * H));
        ES_ASSERT_REL(gL, tL, tol);
        ES_ASSERT_REL(gT, tT, tol);
        double e = fmax(es_test_relerr(gL, tL), es_test_relerr(gT, tT)) / (1 + exp(2 * H));
        if (e > worst) worst = e;
      }
  ES_LOG("g_L, g_T vs transfer-matrix solve: max rel. error / (1 + e^{2qh}) = %.3g", worst);
}

/* The excess equals g − g_half where no cancellation spoils the difference
 * (qh in [1, 6]); both forms of g meet continuously at qh = 1. */
static void test_fourier_excess(void **state) {
  (void)state;
  for (int b = 0; b < 2; b++)
    for (double nu = -0.9; nu <= 0.5; nu += 0.35) {
      es_layer_medium m = {5.0, nu, 1.0, 3.0, (es_layer_base)b};
      double mu = shear(&m);
      for (double H = 1.0; H <= 6.0; H += 0.5) {
        double q = H / m.h, gL, gT, dL, dT;
        es_layer_fourier(&m, q, &gL, &gT);
        es_layer_fourier_excess(&m, q, &dL, &dT);
        double hl = (1 - nu) / (mu * q), ht = 1 / (mu * q);
        ES_ASSERT_ABS((gL - hl) / hl, dL / hl, 8 * ES_EPS);
        ES_ASSERT_ABS((gT - ht) / ht, dT / ht, 8 * ES_EPS);
      }
      double lo[2], hi[2], q1 = 1.0 / m.h;
      es_layer_fourier(&m, q1 * (1 - 1e-12), &lo[0], &lo[1]);
      es_layer_fourier(&m, q1, &hi[0], &hi[1]);
      ES_ASSERT_REL(lo[0], hi[0], 1e-11);
      ES_ASSERT_REL(lo[1], hi[1], 1e-11);
    }
}

/* Limits: the half-space (1−ν)/(μq), 1/(μq) at qh = 40 (excess e^{-80});
 * thin no-slip: simple shear g -> h/μ with the next order
 * g_L μ/h = 1 − (3+4ν)/(6(1−ν)) (qh)², g_T μ/h = 1 − (qh)²/3; thin
 * free-slip: plane stress g_L -> (1−ν²)/(E h q²), g_T -> 1/(μ h q²), with
 * next order + (1−ν) h/(3μ), + h/(3μ). With the (qh)⁴ terms too
 * (doc/layer.md §4), at qh = 1e-2 the neglected terms are O((qh)⁶). */
static void test_fourier_limits(void **state) {
  (void)state;
  for (double nu = -0.9; nu <= 0.5; nu += 0.35) {
    es_layer_medium ns = {5.0, nu, 1.7, 10.0, ES_LAYER_NO_SLIP};
    es_layer_medium fs = ns;
    fs.base = ES_LAYER_FREE_SLIP;
    double mu = shear(&ns), gL, gT, H, q;
    q = 40.0 / ns.h;
    es_layer_fourier(&ns, q, &gL, &gT);
    ES_ASSERT_REL(gL, (1 - nu) / (mu * q), 2 * ES_EPS);
    ES_ASSERT_REL(gT, 1 / (mu * q), 2 * ES_EPS);
    es_layer_fourier(&fs, q, &gL, &gT);
    ES_ASSERT_REL(gL, (1 - nu) / (mu * q), 2 * ES_EPS);
    ES_ASSERT_REL(gT, 1 / (mu * q), 2 * ES_EPS);
    H = 1e-2;
    q = H / ns.h;
    es_layer_fourier(&ns, q, &gL, &gT);
    double H2 = H * H, H4 = H2 * H2, tol = 10 * H4 * H2;
    ES_ASSERT_REL(gL * mu / ns.h,
                  1 - (3 + 4 * nu) / (6 * (1 - nu)) * H2 +
                      (8 * nu * nu + 46 * nu + 21) / (60 * (1 - nu) * (1 - nu)) * H4,
                  tol);
    ES_ASSERT_REL(gT * mu / ns.h, 1 - H2 / 3 + 2 * H4 / 15, tol);
    es_layer_fourier(&fs, q, &gL, &gT);
    double h = fs.h;
    ES_ASSERT_REL(gL * mu * h * q * q, (1 - nu) / 2 * (1 + 2 * H2 / 3 + 2 * H4 / 45), tol);
    ES_ASSERT_REL(gT * mu * h * q * q, 1 + H2 / 3 - H4 / 45, tol);
  }
}

/* ---- an independent real-space reference: GSL QAG (Gauss-Kronrod 61,
 * adaptive) on the full integrand with the full g (no half-space
 * subtraction, GSL's J0 and J_2), up to qσ = 10. */
typedef struct {
  const es_layer_medium *m;
  double r;
  int part; /* 0: S (isotropic), 1: D (J2 part) */
} ref_ctx;

static double ref_integrand(double q, void *p) {
  const ref_ctx *c = p;
  if (q == 0.0) return 0.0;
  double gL, gT, x = q * c->r, s = c->m->sigma;
  es_layer_fourier(c->m, q, &gL, &gT);
  double w = q * exp(-0.5 * q * q * s * s) / (2 * M_PI);
  if (c->part == 1) return w * 0.5 * (gL - gT) * gsl_sf_bessel_Jn(2, x);
  double c0 = gsl_sf_bessel_J0(x);
  if (c->m->base == ES_LAYER_FREE_SLIP) /* the gauge: J0 − 1 (Taylor where it cancels) */
    c0 = x < 1e-2 ? -x * x / 4 + x * x * x * x / 64 : c0 - 1.0;
  return w * 0.5 * (gL + gT) * c0;
}

static void reference_kernel(const es_layer_medium *m, double r, double *kpar, double *kperp) {
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(4000);
  double v[2], e;
  es_substrate hm = {.type = &es_greens_halfspace, .sigma = m->sigma, .nu = m->nu, .E = m->E};
  double k0 = es_substrate_origin(&hm);
  for (int part = 0; part < 2; part++) {
    ref_ctx c = {m, r, part};
    gsl_function F = {ref_integrand, &c};
    int s = gsl_integration_qag(&F, 0.0, 10.0 / m->sigma, 5e-14 * k0, 0.0, 4000,
                                GSL_INTEG_GAUSS61, ws, &v[part], &e);
    assert_int_equal(s, GSL_SUCCESS);
  }
  gsl_integration_workspace_free(ws);
  if (m->base == ES_LAYER_FREE_SLIP) v[0] += k0; /* K(0) = K_half(0) */
  *kpar = v[0] - v[1];
  *kperp = v[0] + v[1];
}

/* The quadrature against the reference at 3 distances, both bases, h from
 * 2 to 50 µm, ν = 1/2, 0.49 and negative; agreement to 1e-12 of K(0)
 * (QAG's tolerance 1e-13 plus the exact path's rounding), and the error
 * estimate at least the actual difference up to that reference tolerance. */
static void test_exact_reference(void **state) {
  (void)state;
  const double hs[] = {2.0, 20.0, 50.0}, nus[] = {0.5, 0.49, -0.6}, rs[] = {0.0, 7.0, 40.0};
  double worst = 0.0;
  for (int b = 0; b < 2; b++)
    for (int i = 0; i < 3; i++) {
      es_layer_medium m = {5.0, nus[i], 1.3, hs[i], (es_layer_base)b};
      es_substrate hm = {.type = &es_greens_halfspace, .sigma = m.sigma, .nu = m.nu, .E = m.E};
      double k0 = es_substrate_origin(&hm);
      for (int j = 0; j < 3; j++) {
        double kp, kq, est, rp, rq;
        ES_ASSERT_OK(es_layer_kernel_exact(&m, rs[j], 1e-13, &kp, &kq, &est, NULL));
        reference_kernel(&m, rs[j], &rp, &rq);
        double e = fmax(fabs(kp - rp), fabs(kq - rq)) / k0;
        ES_ASSERT_ABS(e, 0.0, 1e-12);
        ES_ASSERT_ABS(e * k0, 0.0, est + 5e-14 * k0);
        if (e > worst) worst = e;
      }
    }
  ES_LOG("exact kernel vs QAG on the full integrand: max |dK|/K_half(0) = %.3g", worst);
}

/* Point kernel against a QAG integral of g − g_half formed from the full g
 * (not the excess routine) up to qh = 40. */
typedef struct {
  const es_layer_medium *m;
  double r;
  int part;
} pt_ctx;
static double pt_integrand(double q, void *p) {
  const pt_ctx *c = p;
  if (q == 0.0) return 0.0;
  double gL, gT, nu = c->m->nu, mu = shear(c->m), x = q * c->r;
  es_layer_fourier(c->m, q, &gL, &gT);
  gL -= (1 - nu) / (mu * q);
  gT -= 1 / (mu * q);
  double w = q / (2 * M_PI);
  if (c->part == 1) return w * 0.5 * (gL - gT) * gsl_sf_bessel_Jn(2, x);
  double c0 = gsl_sf_bessel_J0(x);
  if (c->m->base == ES_LAYER_FREE_SLIP) c0 = x < 1e-2 ? -x * x / 4 + x * x * x * x / 64 : c0 - 1.0;
  return w * 0.5 * (gL + gT) * c0;
}

static void test_point_reference(void **state) {
  (void)state;
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(4000);
  for (int b = 0; b < 2; b++)
    for (double r = 2.0; r <= 200.0; r *= 4.0) {
      es_layer_medium m = {5.0, 0.5, 1.0, 10.0, (es_layer_base)b};
      double gp, gq, est, v[2], e, G[3];
      ES_ASSERT_OK(es_layer_point_exact(&m, r, 1e-13, &gp, &gq, &est, NULL));
      for (int part = 0; part < 2; part++) {
        pt_ctx c = {&m, r, part};
        gsl_function F = {pt_integrand, &c};
        assert_int_equal(gsl_integration_qag(&F, 0.0, 40.0 / m.h, 1e-17, 1e-13, 4000,
                                             GSL_INTEG_GAUSS61, ws, &v[part], &e),
                         GSL_SUCCESS);
      }
      es_substrate hm = {.type = &es_greens_halfspace, .sigma = m.sigma, .nu = m.nu, .E = m.E};
      es_substrate_point(&hm, r, 0.0, G);
      double s = fabs(G[0]) + 1.0 / (shear(&m) * m.h); /* G and the excess scale */
      ES_ASSERT_ABS((gp - G[0] - (v[0] - v[1])) / s, 0.0, 1e-12);
      ES_ASSERT_ABS((gq - G[2] - (v[0] + v[1])) / s, 0.0, 1e-12);
    }
  gsl_integration_workspace_free(ws);
}

/* ---- the approach to the half-space ---------------------------------------- */

/* M11 = 2[K(0) − K∥(l)] and the four-term M12 (doc/model.md §4) of two
 * cells of length l at orientations th1, th2, centres D = (d, 0) apart,
 * with K from the radial pair kr (exact layer or half-space). */
typedef void (*radial_fn)(const void *ctx, double r, double *kpar, double *kperp);
static double project(radial_fn kr, const void *ctx, double x, double y, const double a[2],
                      const double b[2]) {
  double u = x * x + y * y, kp, kq;
  kr(ctx, sqrt(u), &kp, &kq);
  double ab = a[0] * b[0] + a[1] * b[1];
  if (u == 0.0) return kq * ab;
  return kq * ab + (kp - kq) * (a[0] * x + a[1] * y) * (b[0] * x + b[1] * y) / u;
}
static void dipole_m(radial_fn kr, const void *ctx, double l, double d, double th1, double th2,
                     double *m11, double *m12) {
  double k0p, k0q, kp, kq;
  kr(ctx, 0.0, &k0p, &k0q);
  kr(ctx, l, &kp, &kq);
  *m11 = 2 * (k0q - kp);
  double e1[2] = {cos(th1), sin(th1)}, e2[2] = {cos(th2), sin(th2)}, s = 0;
  for (int si = -1; si <= 1; si += 2)
    for (int ti = -1; ti <= 1; ti += 2) {
      double x = -d + si * 0.5 * l * e1[0] - ti * 0.5 * l * e2[0];
      double y = si * 0.5 * l * e1[1] - ti * 0.5 * l * e2[1];
      s += si * ti * project(kr, ctx, x, y, e1, e2);
    }
  *m12 = s;
}
static void layer_radial(const void *ctx, double r, double *kp, double *kq) {
  es_err e;
  if (es_layer_kernel_exact(ctx, r, 1e-14, kp, kq, NULL, &e) != ES_OK) *kp = *kq = NAN;
}
static void half_radial(const void *ctx, double r, double *kp, double *kq) {
  es_substrate_radial(ctx, r, kp, kq);
}

/* a(ν) = −∫₀^∞ μq (Δg_L + Δg_T) dH (the offset law c ≈ −a/(4πμh)) by QAGIU. */
static double offset_integrand(double H, void *p) {
  const es_layer_medium *m = p;
  double q = H / m->h, dL, dT;
  es_layer_fourier_excess(m, q, &dL, &dT);
  return shear(m) * q * (dL + dT);
}

/* No-slip, ν = 0.49 (the paper's), σ = 5, l = 20: the offset c(h) follows
 * −a(ν)/(4πμh) with a relative correction O(σ²/h²); K − c − K_half falls like
 * h^{-3} (the first r-dependent term of the excess, ~ r²/h³); the dipole
 * compliances at h = 1e6 µm equal the half-space ones to 1e-10 (both bases:
 * the free-slip gauge K(0) = K_half(0) converges too). */
static void test_halfspace_limit(void **state) {
  (void)state;
  const double l = 20.0;
  es_substrate hm = {.type = &es_greens_halfspace, .sigma = 5.0, .nu = 0.49, .E = 1.0};
  double k0 = es_substrate_origin(&hm);
  /* a(ν) */
  es_layer_medium m = {5.0, 0.49, 1.0, 1.0, ES_LAYER_NO_SLIP};
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(1000);
  gsl_function F = {offset_integrand, &m};
  double a, ae;
  assert_int_equal(gsl_integration_qagiu(&F, 0.0, 1e-14, 1e-13, 1000, ws, &a, &ae), GSL_SUCCESS);
  gsl_integration_workspace_free(ws);
  a = -a;
  for (int b = 0; b < 2; b++) {
    double prev = 0.0, slope = 0.0;
    m.base = (es_layer_base)b;
    for (double h = 1e2; h <= 1e5 * 1.0001; h *= 10.0) {
      m.h = h;
      double c = 0.0, est, dev = 0.0;
      if (b == ES_LAYER_NO_SLIP) {
        ES_ASSERT_OK(es_layer_offset(&m, 1e-14, &c, &est, NULL));
        double law = -a / (4 * M_PI * shear(&m) * h);
        ES_LOG("h = %g um: offset c = %.6e um/nN, c/(-a/(4 pi mu h)) - 1 = %.3g (a = %.12f)", h,
               c, c / law - 1, a);
        ES_ASSERT_ABS(c / law - 1, 0.0, 2.0 * (m.sigma * m.sigma) / (h * h));
      }
      for (double r = 0.0; r <= 100.0; r += 10.0) {
        double kp, kq, hp, hq;
        ES_ASSERT_OK(es_layer_kernel_exact(&m, r, 1e-14, &kp, &kq, NULL, NULL));
        es_substrate_radial(&hm, r, &hp, &hq);
        dev = fmax(dev, fmax(fabs(kp - c - hp), fabs(kq - c - hq)) / k0);
      }
      if (prev > 0) slope = log10(dev / prev);
      ES_LOG("%s h = %g um: max_{r<=100} |K - c - K_half|/K_half(0) = %.3e (slope per decade %.3f)",
             es_layer_base_name(m.base), h, dev, slope);
      if (h >= 1e4) ES_ASSERT_ABS(slope, -3.0, 0.05); /* asymptotic from h ~ 1e3 on */
      prev = dev;
    }
  }
  /* M at h = 1e6 µm, four orientations at d = 50 µm, both bases */
  const double th[4][2] = {{0, 0}, {M_PI / 2, M_PI / 2}, {0, M_PI / 2}, {M_PI / 4, -M_PI / 3}};
  for (int b = 0; b < 2; b++) {
    es_layer_medium big = {5.0, 0.49, 1.0, 1e6, (es_layer_base)b};
    double worst = 0.0;
    for (int k = 0; k < 4; k++) {
      double l11, l12, h11, h12;
      dipole_m(layer_radial, &big, l, 50.0, th[k][0], th[k][1], &l11, &l12);
      dipole_m(half_radial, &hm, l, 50.0, th[k][0], th[k][1], &h11, &h12);
      ES_ASSERT_REL(l11, h11, 1e-10);
      ES_ASSERT_REL(l12, h12, 1e-10);
      worst = fmax(worst, fmax(es_test_relerr(l11, h11), es_test_relerr(l12, h12)));
    }
    ES_LOG("%s, h = 1e6 um: M11, M12 vs half-space, max rel. difference %.3g",
           es_layer_base_name(big.base), worst);
  }
}

/* ---- thin layers ------------------------------------------------------------ */

/* No-slip, h << σ: simple shear, K -> (h/μ) e^{-r²/2σ²}/(2πσ²) δ (the
 * smoothing e^{-q²σ²/2} is a Gaussian of variance σ²), with a relative
 * correction O((h/σ)²) (the (qh)² terms of g): halving h divides the error by
 * 4. */
static void test_thin_noslip(void **state) {
  (void)state;
  double prev = 0.0;
  for (double h = 0.1; h >= 0.0499; h /= 2.0) {
    es_layer_medium m = {5.0, 0.45, 2.0, h, ES_LAYER_NO_SLIP};
    double amp = h / shear(&m) / (2 * M_PI * m.sigma * m.sigma), dev = 0.0;
    for (double r = 0.0; r <= 20.0; r += 2.5) {
      double kp, kq, want = amp * exp(-r * r / (2 * m.sigma * m.sigma));
      ES_ASSERT_OK(es_layer_kernel_exact(&m, r, 1e-14, &kp, &kq, NULL, NULL));
      dev = fmax(dev, fmax(fabs(kp - want), fabs(kq - want)) / amp);
    }
    ES_LOG("no-slip h/sigma = %g: max |K - K_shear|/K_shear(0) = %.4e", h / m.sigma, dev);
    ES_ASSERT_ABS(dev, 0.0, 2.0 * (h / m.sigma) * (h / m.sigma));
    if (prev > 0) ES_ASSERT_REL(prev / dev, 4.0, 0.05);
    prev = dev;
  }
}

/* Ein(Y) = γ + ln Y + E1(Y) = ∫₀^Y (1 − e^{-t})/t dt (series below 1). */
static double ein(double Y) {
  if (Y >= 1.0) return M_EULER + log(Y) + gsl_sf_expint_E1(Y);
  double s = 0, t = 1;
  for (int k = 1; k < 30; k++) {
    t *= Y / k;
    s += (k % 2 ? 1 : -1) * t / k;
  }
  return s;
}

/* Free-slip, h << σ: plane stress, g_L = (1−ν)/(2μh q²), g_T = 1/(μh q²).
 * Its smoothed differences in closed form (doc/layer.md §6): with
 * Y = r²/(2σ²), c̄ = (c_L + c_T)/2, c̃ = (c_L − c_T)/2,
 *   K(r) − K(0) = (1/2π)[−c̄ Ein(Y)/2 δ − c̃ (1/2 − (1 − e^{-Y})/(2Y)) R(β)].
 * The layer's K(r) − K(0) approaches it with a relative error O((h/σ)²). */
static void test_thin_freeslip(void **state) {
  (void)state;
  double prev = 0.0;
  for (double h = 0.1; h >= 0.0499; h /= 2.0) {
    es_layer_medium m = {5.0, 0.3, 1.0, h, ES_LAYER_FREE_SLIP};
    double mu = shear(&m), cl = (1 - m.nu) / (2 * mu * h), ct = 1 / (mu * h);
    double cb = 0.5 * (cl + ct), cd = 0.5 * (cl - ct), k0p, k0q, dev = 0.0, big = 0.0;
    ES_ASSERT_OK(es_layer_kernel_exact(&m, 0.0, 1e-14, &k0p, &k0q, NULL, NULL));
    for (double r = 2.5; r <= 40.0; r *= 2.0) {
      double Y = r * r / (2 * m.sigma * m.sigma), kp, kq;
      double iso = -cb * ein(Y) / 2 / (2 * M_PI), ani = cd * (0.5 + expm1(-Y) / (2 * Y)) / (2 * M_PI);
      ES_ASSERT_OK(es_layer_kernel_exact(&m, r, 1e-14, &kp, &kq, NULL, NULL));
      dev = fmax(dev, fmax(fabs(kp - k0p - (iso - ani)), fabs(kq - k0q - (iso + ani))));
      big = fmax(big, fabs(iso) + fabs(ani));
    }
    dev /= big;
    ES_LOG("free-slip h/sigma = %g: max |dK - dK_plane_stress| / max|dK_ps| = %.4e", h / m.sigma,
           dev);
    ES_ASSERT_ABS(dev, 0.0, 2.0 * (h / m.sigma) * (h / m.sigma));
    if (prev > 0) ES_ASSERT_REL(prev / dev, 4.0, 0.05);
    prev = dev;
  }
}

/* ---- the table -------------------------------------------------------------- */

/* Random media over every option that changes the physics (ν in (−1, 0.5]
 * with 0.5 itself, h from 0.1 to 1e4 µm, σ from 1 to 10 µm, E, both bases,
 * rmax): the table at tol = 1e-12 against the exact kernel at random points
 * (error <= tol of the table's scale, with the table's measured error <=
 * tol); kernel, project and project_n agree; beyond rmax (panels built on
 * demand) as close to the exact value. */
static void test_table_random(void **state) {
  (void)state;
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 26);
  double worst = 0.0;
  for (int c = 0; c < 4; c++) {
    es_layer_medium m;
    m.nu = c == 0 ? 0.5 : -0.99 + 1.49 * gsl_rng_uniform(rng);
    m.h = c == 1 ? 0.1 : pow(10.0, -1.0 + 5.0 * gsl_rng_uniform(rng));
    m.sigma = 1.0 + 9.0 * gsl_rng_uniform(rng);
    m.E = 0.1 + 10.0 * gsl_rng_uniform(rng);
    m.base = (es_layer_base)(c % 2);
    double rmax = 60.0 + 90.0 * gsl_rng_uniform(rng), tol = 1e-12;
    es_layer_table *t;
    ES_ASSERT_OK(es_layer_table_build(&t, &m, rmax, tol, NULL));
    double s = es_layer_table_scale(t), e = 0.0;
    assert_true(es_layer_table_error(t) <= tol);
    for (int k = 0; k < 40; k++) {
      double r = rmax * gsl_rng_uniform(rng), kp, kq, tp, tq;
      ES_ASSERT_OK(es_layer_kernel_exact(&m, r, 1e-14, &kp, &kq, NULL, NULL));
      es_layer_table_radial(t, r, &tp, &tq);
      e = fmax(e, fmax(fabs(tp - kp), fabs(tq - kq)) / s);
    }
    ES_LOG("%s nu=%.3f h=%.3g sigma=%.2f E=%.2f rmax=%.0f: %d panels, %d coefficients, "
           "measured %.2e, random points %.2e",
           es_layer_base_name(m.base), m.nu, m.h, m.sigma, m.E, rmax, es_layer_table_panels(t),
           es_layer_table_coefficients(t), es_layer_table_error(t), e);
    ES_ASSERT_ABS(e, 0.0, tol);
    worst = fmax(worst, e);
    /* the tensor forms from the same radial pair */
    double x[3] = {0.0, 13.0, -0.3 * rmax}, y[3] = {0.0, -7.0, 0.5 * rmax}, v[3];
    double a[2] = {0.6, 0.8}, b[2] = {-0.8, 0.6};
    es_layer_table_project_n(t, 3, x, y, a, b, v);
    for (int k = 0; k < 3; k++) {
      double K[3];
      es_layer_table_kernel(t, x[k], y[k], K);
      double want = a[0] * (K[0] * b[0] + K[1] * b[1]) + a[1] * (K[1] * b[0] + K[2] * b[1]);
      /* the rounding of the sum of the four products (a thin free-slip K
       * grows like -ln r beyond h: they may exceed s and cancel) */
      double sc = fmax(s, fabs(K[0]) + 2 * fabs(K[1]) + fabs(K[2]));
      ES_ASSERT_ABS(v[k] / sc, want / sc, 4 * ES_EPS);
      assert_true(v[k] == es_layer_table_project(t, x[k], y[k], a, b));
    }
    double kp, kq, tp, tq;
    es_layer_table_radial(t, 0.0, &tp, &tq);
    ES_ASSERT_ABS(es_layer_table_origin(t) / s, tq / s, 0.0);
    ES_ASSERT_ABS(tp / s, tq / s, tol);
    /* beyond rmax: panels built on first use, as accurate */
    ES_ASSERT_OK(es_layer_kernel_exact(&m, 1.5 * rmax, 1e-14, &kp, &kq, NULL, NULL));
    es_layer_table_radial(t, 1.5 * rmax, &tp, &tq);
    ES_ASSERT_ABS(tp / s, kp / s, tol);
    ES_ASSERT_ABS(tq / s, kq / s, tol);
    es_layer_table_free(t);
  }
  gsl_rng_free(rng);
  ES_LOG("table vs exact over random media: max error %.3g of the table scale", worst);
}

/* The table is the same at any thread count (each node is one independent
 * quadrature): 1 and 3 threads, bit for bit at 50 points. */
static void test_table_threads(void **state) {
  (void)state;
  es_layer_medium m = {5.0, 0.49, 1.0, 20.0, ES_LAYER_NO_SLIP};
  es_layer_table *t[2];
  int saved = omp_get_max_threads();
  for (int k = 0; k < 2; k++) {
    omp_set_num_threads(k == 0 ? 1 : 3);
    ES_ASSERT_OK(es_layer_table_build(&t[k], &m, 100.0, 1e-12, NULL));
  }
  omp_set_num_threads(saved);
  for (int i = 0; i < 50; i++) {
    double r = 2.0 * i, a[2], b[2];
    es_layer_table_radial(t[0], r, &a[0], &a[1]);
    es_layer_table_radial(t[1], r, &b[0], &b[1]);
    assert_memory_equal(a, b, sizeof a);
  }
  es_layer_table_free(t[0]);
  es_layer_table_free(t[1]);
}

/* h = inf: every path is the half-space closed form, bit for bit. */
static void test_halfspace_type(void **state) {
  (void)state;
  es_layer_medium m = {5.0, 0.49, 1.0, INFINITY, ES_LAYER_NO_SLIP};
  es_substrate hm = {.type = &es_greens_halfspace, .sigma = 5.0, .nu = 0.49, .E = 1.0};
  es_layer_table *t;
  ES_ASSERT_OK(es_layer_table_build(&t, &m, 100.0, 1e-12, NULL));
  for (double r = 0.0; r < 300.0; r += 17.0) {
    double kp, kq, hp, hq, tp, tq, est;
    ES_ASSERT_OK(es_layer_kernel_exact(&m, r, 1e-12, &kp, &kq, &est, NULL));
    es_substrate_radial(&hm, r, &hp, &hq);
    es_layer_table_radial(t, r, &tp, &tq);
    assert_true(kp == hp && kq == hq && tp == hp && tq == hq);
  }
  double gL, gT, q = 0.3, mu = shear(&m);
  es_layer_fourier(&m, q, &gL, &gT);
  ES_ASSERT_REL(gL, (1 - m.nu) / (mu * q), ES_EPS);
  ES_ASSERT_REL(gT, 1 / (mu * q), ES_EPS);
  es_layer_table_free(t);
}

/* ---- the Merkel et al. (2007) fit against the exact no-slip point kernel
 * at ν = 1/2 over s = r/h in [0.1, 10]. Errors in units of the half-space
 * value G_half,∥(r) (what the correction is applied to) and relative to the
 * exact value. Asserted: both tend to the half-space as s -> 0, and the fit
 * deviates from the exact kernel by more than rounding (so the table below
 * measures something). The printed table is doc/layer.md's. */
static void test_merkel(void **state) {
  (void)state;
  es_layer_medium m = {1.0, 0.5, 1.0, 10.0, ES_LAYER_NO_SLIP};
  es_substrate hm = {.type = &es_greens_halfspace, .sigma = 1.0, .nu = 0.5, .E = 1.0};
  const double s[] = {0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0, 7.0, 10.0};
  ES_LOG("Merkel 2007 fit vs exact no-slip layer, nu = 0.5 (point kernel, units of G_half,par(r)):");
  ES_LOG("| r/h | exact G∥/G½∥ | fit G∥/G½∥ | exact G⊥/G½∥ | fit G⊥/G½∥ | err G∥ | err G⊥ | rel err G∥ |");
  ES_LOG("|---|---|---|---|---|---|---|---|");
  double worst = 0.0;
  for (int i = 0; i < 12; i++) {
    double r = s[i] * m.h, gp, gq, fp, fq, G[3];
    ES_ASSERT_OK(es_layer_point_exact(&m, r, 1e-13, &gp, &gq, NULL, NULL));
    es_layer_merkel_point(m.E, m.h, r, &fp, &fq);
    es_substrate_point(&hm, r, 0.0, G);
    double n = G[0];
    ES_LOG("| %.1f | %.5f | %.5f | %.5f | %.5f | %+.2e | %+.2e | %+.2e |", s[i], gp / n, fp / n,
           gq / n, fq / n, (fp - gp) / n, (fq - gq) / n, (fp - gp) / gp);
    worst = fmax(worst, fmax(fabs(fp - gp), fabs(fq - gq)) / n);
  }
  assert_true(worst > 1e-6);
  /* s -> 0: fit = half-space + O(s); exact = half-space + O(s) */
  double r = 1e-6 * m.h, gp, gq, fp, fq, G[3];
  ES_ASSERT_OK(es_layer_point_exact(&m, r, 1e-13, &gp, &gq, NULL, NULL));
  es_layer_merkel_point(m.E, m.h, r, &fp, &fq);
  es_substrate_point(&hm, r, 0.0, G);
  ES_ASSERT_REL(fp, G[0], 1e-5);
  ES_ASSERT_REL(fq, G[2], 1e-5);
  ES_ASSERT_REL(gp, G[0], 1e-5);
  ES_ASSERT_REL(gq, G[2], 1e-5);
  ES_LOG("max |fit - exact| over r/h in [0.1, 10]: %.3g G_half,par(r)", worst);
}

/* ---- bad input ---------------------------------------------------------------- */
static void expect_einval(es_status s, es_err *e, const char *word) {
  assert_int_equal(s, ES_EINVAL);
  if (!strstr(e->msg, word)) {
    print_error("message '%s' does not name '%s'\n", e->msg, word);
    fail();
  }
}

static void test_bad_input(void **state) {
  (void)state;
  es_err e;
  double a, b, c;
  es_layer_table *t = (es_layer_table *)&e;
  const es_layer_medium good = {5.0, 0.49, 1.0, 20.0, ES_LAYER_NO_SLIP};
  es_layer_medium m = good;
  m.h = 0.0;
  expect_einval(es_layer_check(&m, &e), &e, "thickness");
  m.h = NAN;
  expect_einval(es_layer_check(&m, &e), &e, "thickness");
  m = good;
  m.nu = 0.5000001;
  expect_einval(es_layer_check(&m, &e), &e, "Poisson");
  m.nu = -1.0;
  expect_einval(es_layer_check(&m, &e), &e, "Poisson");
  m = good;
  m.E = -1;
  expect_einval(es_layer_check(&m, &e), &e, "Young");
  m = good;
  m.sigma = 0;
  expect_einval(es_layer_check(&m, &e), &e, "sigma");
  m = good;
  m.base = (es_layer_base)7;
  expect_einval(es_layer_check(&m, &e), &e, "base");
  es_layer_base bb;
  expect_einval(es_layer_base_parse("glued", &bb, &e), &e, "glued");
  ES_ASSERT_OK(es_layer_base_parse("free-slip", &bb, NULL));
  assert_int_equal(bb, ES_LAYER_FREE_SLIP);
  assert_string_equal(es_layer_base_name(ES_LAYER_NO_SLIP), "no-slip");
  expect_einval(es_layer_kernel_exact(&good, -1.0, 1e-12, &a, &b, &c, &e), &e, "distance");
  expect_einval(es_layer_kernel_exact(&good, 1.0, 1e-16, &a, &b, &c, &e), &e, "tolerance");
  expect_einval(es_layer_point_exact(&good, 0.0, 1e-12, &a, &b, &c, &e), &e, "r = 0");
  m = good;
  m.base = ES_LAYER_FREE_SLIP;
  expect_einval(es_layer_offset(&m, 1e-12, &a, &c, &e), &e, "free-slip");
  expect_einval(es_layer_table_build(&t, &good, -5.0, 1e-12, &e), &e, "rmax");
  assert_null(t);
  expect_einval(es_layer_table_build(&t, &good, 50.0, 1e-16, &e), &e, "tolerance");
  assert_null(t);
}

ES_TEST_MAIN(es_test_setup_init, NULL, test_fourier_transfer, test_fourier_excess,
             test_fourier_limits, test_exact_reference, test_point_reference,
             test_halfspace_limit, test_thin_noslip, test_thin_freeslip, test_table_random,
             test_table_threads, test_halfspace_type, test_merkel, test_bad_input)

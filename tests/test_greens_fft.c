/* Tests of es_greens_fft, the periodic FFT-grid evaluation of K = G*S:
 * its zero-mode offset c/L, the cancellation of that offset in the
 * compliance sums (left error O(l d/L³)), the symmetry of the grid, the
 * h-convergence of the interpolation and the rejection of bad grids. */
#include "es_test.h"

#include <string.h>

#include "es_compliance.h"
#include "es_greens.h"
#include "es_greens_fft.h"
#include "es_params.h"

static const es_substrate MED = {.type = &es_greens_halfspace, .sigma = 5.0, .nu = 0.49, .E = 1.0};

static es_greens_grid *grid(double L, int N) {
  es_greens_grid *g = NULL;
  es_err err;
  if (es_greens_fft_alloc(&g, &MED, L, N, &err) != ES_OK) {
    print_error("%s\n", err.msg);
    fail();
  }
  return g;
}

/* M12 by the four-term sum with the grid kernel (X = 0). */
static double cross_fft(const es_greens_grid *gr, const es_pair *g) {
  static const int S[4] = {1, -1, 1, -1}, T[4] = {1, -1, -1, 1};
  double a = 0.5 * g->l, sum = 0;
  for (int k = 0; k < 4; k++) {
    double x = -g->d + S[k] * a * g->e1[0] - T[k] * a * g->e2[0];
    double y = S[k] * a * g->e1[1] - T[k] * a * g->e2[1];
    sum += S[k] * T[k] * es_greens_fft_project(gr, x, y, g->e1, g->e2);
  }
  return sum;
}

/* Removing the k = 0 mode shifts K by an isotropic constant c/L: L times
 * the shift at the origin is the same for two boxes (to the O(1/L²) rest)
 * and the same for xx and yy, with no xy part. */
static void test_offset(void **state) {
  (void)state;
  double c[2];
  const double Ls[2] = {512, 1024};
  for (int i = 0; i < 2; i++) {
    es_greens_grid *g = grid(Ls[i], (int)(Ls[i] / 2));
    double K[3];
    es_greens_fft_node(g, 0, 0, K);
    double K0 = es_substrate_origin(&MED);
    c[i] = (K[0] - K0) * Ls[i];
    ES_ASSERT_REL(K[2], K[0], 1e-12);
    ES_ASSERT_ABS(K[1], 0.0, 1e-14 * K0);
    ES_LOG("L = %g: (K_fft(0) - K(0)) L = %.6g um^2/nN", Ls[i], c[i]);
    es_greens_fft_free(g);
  }
  assert_true(c[0] < 0);
  ES_ASSERT_REL(c[1], c[0], 1e-2);
}

/* The offset cancels in M12 (Σ s t = 0): its error falls like L^-3
 * (doubling L divides it by ~8), far below the c/L of K itself. */
static void test_compliance_convergence(void **state) {
  (void)state;
  es_params p;
  es_params_default(&p);
  es_pair g;
  es_params_pair(&g, &p);
  es_compliance_pair_set(&g, 0.3, 1.2, 50.0);
  double ref = es_compliance_cross_direct(&g, 0, 0), e[2];
  const double Ls[2] = {256, 512};
  for (int i = 0; i < 2; i++) {
    es_greens_grid *gr = grid(Ls[i], (int)(Ls[i] / 2));
    e[i] = fabs(cross_fft(gr, &g) - ref) / fabs(ref);
    ES_LOG("L = %g, h = 2: |M12_fft - M12| / |M12| = %.3g", Ls[i], e[i]);
    es_greens_fft_free(gr);
  }
  assert_true(e[0] / e[1] > 5 && e[0] / e[1] < 12);
}

/* K is even: the grid (an inverse transform of a real even spectrum) is
 * even too, K(-r) = K(r) at interpolated points, and symmetric under x <-> y
 * with xx <-> yy. Refining h at fixed L converges the interpolation (cubic:
 * O(h⁴)) until the box error of ~1e-2 (L = 256) is all that is left. */
static void test_symmetry_and_h(void **state) {
  (void)state;
  es_greens_grid *g = grid(256, 128);
  double a[3], b[3], c[3];
  es_greens_fft_kernel(g, 13.3, -4.1, a);
  es_greens_fft_kernel(g, -13.3, 4.1, b);
  es_greens_fft_kernel(g, -4.1, 13.3, c);
  for (int i = 0; i < 3; i++) ES_ASSERT_REL(b[i], a[i], 1e-12);
  ES_ASSERT_REL(c[0], a[2], 1e-12);
  ES_ASSERT_REL(c[2], a[0], 1e-12);
  es_greens_fft_free(g);
  /* interpolation: with the offset taken out at the origin, K between nodes
   * at h = 4 vs h = 1 (same L) */
  double err[2];
  const int Ns[2] = {64, 256};
  for (int i = 0; i < 2; i++) {
    es_greens_grid *gr = grid(256, Ns[i]);
    double K0[3], K[3], Kc[3], worst = 0;
    es_greens_fft_node(gr, 0, 0, K0);
    double off = K0[0] - es_substrate_origin(&MED);
    for (int q = 0; q < 20; q++) {
      double x = 0.37 + 0.91 * q, y = 0.13 * q;
      es_greens_fft_kernel(gr, x, y, K);
      es_substrate_kernel(&MED, x, y, Kc);
      worst = fmax(worst, fabs(K[0] - off - Kc[0]) / Kc[0]);
    }
    err[i] = worst;
    ES_LOG("L = 256, h = %g: max |K_fft - c/L - K| / K within 19 um = %.3g", 256.0 / Ns[i], worst);
    es_greens_fft_free(gr);
  }
  assert_true(err[1] < err[0]);
  assert_true(err[1] < 1e-3);
}

static void test_bad_grid(void **state) {
  (void)state;
  es_greens_grid *g = NULL;
  es_err err;
  assert_int_equal(es_greens_fft_alloc(&g, &MED, 256, 8, &err), ES_EINVAL);
  assert_null(g);
  assert_int_equal(es_greens_fft_alloc(&g, &MED, -1, 64, &err), ES_EINVAL);
  es_substrate bad = {.type = &es_greens_halfspace, .sigma = 5.0, .nu = 0.6, .E = 1.0};
  assert_int_equal(es_greens_fft_alloc(&g, &bad, 256, 64, &err), ES_EINVAL);
}

ES_TEST_MAIN(es_test_setup_init, NULL, test_offset, test_compliance_convergence,
             test_symmetry_and_h, test_bad_grid)

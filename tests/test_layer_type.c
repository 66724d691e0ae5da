/* Tests of the layer as a substrate type (es_layer_type, doc/substrate.md
 * "The layer type", doc/layer.md §11-§12): every slot filled; the registry
 * (one table per (h, σ, ν, base), E a prefactor); the kernels against the
 * exact quadrature within the type's error bound; the derivatives against
 * finite differences; the far path; panels built on demand give the same
 * bits in any order and thread; the approach of M and ΔΓ to the half-space
 * as h grows (the rate, and 1e-10 at h = 1e6 µm); --model auto's choice of
 * the half-space and the honesty of its estimate; the decay law on a
 * bonded layer. The thin-layer limits, the offset and K minus its offset
 * against the closed form are test_layer's (es_layer itself). */
#include <complex.h>
#include <omp.h>
#include <string.h>

#include "es_test.h"
#include "es_test_cycle.h"
#include "es_compliance.h"
#include "es_decay.h"
#include "es_gamma.h"
#include "es_greens.h"
#include "es_layer.h"
#include "es_layer_type.h"
#include "es_model.h"

static es_substrate layer(double h, es_layer_base base, double E, double rmax) {
  es_substrate s;
  es_err err;
  ES_ASSERT_OK(es_layer_substrate_init(&s, 5.0, 0.49, E, h, base, rmax, &err));
  return s;
}

/* ---- the table of the type --------------------------------------------------- */

static void test_slots(void **state) {
  (void)state;
  const es_substrate_type *t = &es_layer_type;
  assert_string_equal(t->name, "layer");
  void (*const fn[])(void) = {
      (void (*)(void))t->check,        (void (*)(void))t->origin,
      (void (*)(void))t->radial,       (void (*)(void))t->radial_slope,
      (void (*)(void))t->kernel,       (void (*)(void))t->project,
      (void (*)(void))t->batch,        (void (*)(void))t->point,
      (void (*)(void))t->fourier,      (void (*)(void))t->kernel_dd,
      (void (*)(void))t->mixed_difference, (void (*)(void))t->dipole,
      (void (*)(void))t->dipole_error, (void (*)(void))t->far_power,
      (void (*)(void))t->kernel_error, (void (*)(void))t->reference,
      (void (*)(void))t->reference_cross, (void (*)(void))t->response};
  for (size_t i = 0; i < sizeof fn / sizeof fn[0]; i++) assert_non_null(fn[i]);
  es_substrate s = layer(20.0, ES_LAYER_NO_SLIP, 1.0, 100.0), s2 = layer(20.0, ES_LAYER_NO_SLIP, 2.0, 50.0);
  es_err err;
  ES_ASSERT_OK(es_substrate_check(&s, &err));
  assert_true(s.type == &es_layer_type && s.state && s.state == s2.state); /* one table */
  es_substrate f = layer(20.0, ES_LAYER_FREE_SLIP, 1.0, 100.0);
  assert_true(f.state != s.state);
  assert_int_equal(es_substrate_far_power(&s), 0);
  assert_true(t->far_is_sum == 1 && isnan(es_substrate_dipole(&s, 100, 0, 0, 20, 20)) &&
              isinf(es_substrate_dipole_error(&s, 100, 0, 0, 20, 20)));
  assert_true(es_substrate_kernel_error(&s) > 0 &&
              es_substrate_kernel_error(&s) < 1e-11 * es_substrate_origin(&s));
  double complex r = es_substrate_response(&s, 0.7);
  assert_true(creal(r) == 1.0 && cimag(r) == 0.0);
  /* the table belongs to (h, σ, ν, base): a copy with other values is refused */
  es_substrate bad = s;
  bad.sigma = 6.0;
  assert_int_equal(es_substrate_check(&bad, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "kernel table is for"));
  bad = s;
  bad.state = NULL;
  assert_int_equal(es_substrate_check(&bad, &err), ES_EINVAL);
  assert_true(isnan(es_substrate_project(&bad, 10, 0, (double[]){1, 0}, (double[]){1, 0})));
  /* h = inf: the half-space itself */
  es_substrate hs;
  ES_ASSERT_OK(es_layer_substrate_init(&hs, 5.0, 0.49, 1.0, INFINITY, ES_LAYER_NO_SLIP, 0, &err));
  assert_true(hs.type == &es_greens_halfspace && hs.state == NULL);
  /* bad input names the quantity; beyond the range */
  assert_int_equal(es_layer_substrate_init(&bad, 5.0, 0.49, 1.0, 0.0, ES_LAYER_NO_SLIP, 10, &err),
                   ES_EINVAL);
  assert_non_null(strstr(err.msg, "thickness"));
  assert_int_equal(es_layer_substrate_init(&bad, 5.0, 0.6, 1.0, 20.0, ES_LAYER_NO_SLIP, 10, &err),
                   ES_EINVAL);
  assert_non_null(strstr(err.msg, "Poisson"));
  es_layer_medium m = es_layer_substrate_medium(&s);
  assert_int_equal(es_layer_substrate_init(&bad, 5.0, 0.49, 1.0, 20.0, ES_LAYER_NO_SLIP,
                                           2 * es_layer_range(&m), &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "range"));
}

/* E is a prefactor: the E = 1 table divided by E, to rounding. */
static void test_prefactor(void **state) {
  (void)state;
  es_substrate a = layer(20.0, ES_LAYER_NO_SLIP, 1.0, 100.0), b = layer(20.0, ES_LAYER_NO_SLIP, 3.7, 100.0);
  double e1[2] = {0.6, 0.8}, e2[2] = {-0.28, 0.96};
  ES_ASSERT_REL(3.7 * es_substrate_origin(&b), es_substrate_origin(&a), 2 * ES_EPS);
  for (double r = 0.5; r < 100; r *= 1.7) {
    double pa, qa, pb, qb;
    es_substrate_radial(&a, r, &pa, &qa);
    es_substrate_radial(&b, r, &pb, &qb);
    ES_ASSERT_REL(3.7 * pb, pa, 2 * ES_EPS);
    ES_ASSERT_REL(3.7 * qb, qa, 2 * ES_EPS);
    ES_ASSERT_REL(3.7 * es_substrate_project(&b, r, 0.3 * r, e1, e2),
                  es_substrate_project(&a, r, 0.3 * r, e1, e2), 4 * ES_EPS);
  }
}

/* The fast values against the exact quadrature (es_substrate_reference at
 * 1e-14) at random points, both bases, thin to thick: within the type's
 * kernel_error (2 tol |K(0)|); the largest error is logged. The point
 * kernel and the Fourier compliances are es_layer's own (test_layer). */
static void test_reference(void **state) {
  (void)state;
  const double hs[3] = {5.0, 20.0, 1e3};
  unsigned long long seed = 17;
  double worst = 0;
  for (int c = 0; c < 3; c++) {
    es_layer_base base = c == 1 ? ES_LAYER_FREE_SLIP : ES_LAYER_NO_SLIP;
    es_substrate s = layer(hs[c], base, 1.0, 120.0);
    double k0 = es_substrate_origin(&s), bound = es_substrate_kernel_error(&s), e = 0;
    for (int i = 0; i < 12; i++) {
      seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
      double u = (double)(seed >> 11) / 9007199254740992.0, phi = 6.283 * u * 7.3;
      double r = 150.0 * u * u, x = r * cos(phi), y = r * sin(phi), K[3], Q[3];
      double a[2] = {cos(1.1 * phi), sin(1.1 * phi)}, b[2] = {cos(0.4 - phi), sin(0.4 - phi)};
      es_err err;
      ES_ASSERT_OK(es_substrate_reference(&s, x, y, 1e-14, Q, &err));
      es_substrate_kernel(&s, x, y, K);
      double want = a[0] * (Q[0] * b[0] + Q[1] * b[1]) + a[1] * (Q[1] * b[0] + Q[2] * b[1]);
      double got = es_substrate_project(&s, x, y, a, b);
      for (int j = 0; j < 3; j++) ES_ASSERT_ABS(K[j], Q[j], bound / 2 + 1e-13 * k0);
      ES_ASSERT_ABS(got, want, bound + 1e-13 * k0);
      e = fmax(e, fabs(got - want) / k0);
    }
    ES_LOG("%s h = %g um: max |project - exact| = %.2g K(0) (bound %.2g K(0))",
           es_layer_base_name(base), hs[c], e, bound / k0);
    worst = fmax(worst, e);
  }
  ES_LOG("layer type vs exact quadrature: max error %.2g of K(0)", worst);
}

/* radial_slope against a central difference of radial, kernel_dd against
 * the mixed second difference of project over a small square (both
 * O(δ²) off); the far path is the four-term sum; batch is scalar, bitwise. */
static void test_derivatives(void **state) {
  (void)state;
  es_substrate s = layer(20.0, ES_LAYER_NO_SLIP, 1.0, 200.0);
  double k0 = es_substrate_origin(&s);
  for (double r = 3.0; r < 150; r *= 1.9) {
    double dl = 1e-4 * r, p1, q1, p0, q0;
    es_substrate_radial(&s, r + dl, &p1, &q1);
    es_substrate_radial(&s, r - dl, &p0, &q0);
    ES_ASSERT_ABS(es_substrate_radial_slope(&s, r) * 5.0 / k0, (p1 - p0) / (2 * dl) * 5.0 / k0, 1e-7);
  }
  double a[2] = {cos(0.3), sin(0.3)}, b[2] = {cos(2.0), sin(2.0)};
  for (double r = 40.0; r < 200; r *= 1.6) {
    double x = r * cos(0.7), y = r * sin(0.7), dl = 0.05, sum = 0;
    for (int i = -1; i <= 1; i += 2)
      for (int j = -1; j <= 1; j += 2)
        sum += i * j * es_substrate_project(&s, x + i * dl * a[0] + j * dl * b[0],
                                            y + i * dl * a[1] + j * dl * b[1], a, b);
    double fd = sum / (4 * dl * dl), dd = es_substrate_kernel_dd(&s, x, y, a, b);
    ES_ASSERT_ABS(dd, fd, 1e-4 * fabs(dd) + 1e-9 * k0 / 25.0);
    double md = es_substrate_mixed_difference(&s, x, y, a, 10.0, b, 7.0), ms = 0;
    for (int i = -1; i <= 1; i += 2)
      for (int j = -1; j <= 1; j += 2)
        ms += i * j * es_substrate_project(&s, x + i * 10.0 * a[0] + j * 7.0 * b[0],
                                           y + i * 10.0 * a[1] + j * 7.0 * b[1], a, b);
    assert_true(md == ms);
  }
  double r[5] = {0, 1, 17, 60, 333}, x[5] = {0, 3, -40, 120, 7}, y[5] = {0, -2, 9, 5, 300};
  double kp[5], kq[5], v[5];
  es_substrate_batch(&s, 5, r, kp, kq, 5, x, y, a, b, v);
  for (int i = 0; i < 5; i++) {
    double p, q;
    es_substrate_radial(&s, r[i], &p, &q);
    assert_true(p == kp[i] && q == kq[i] && v[i] == es_substrate_project(&s, x[i], y[i], a, b));
  }
}

/* Panels built on demand are the same bits whatever was built before, and
 * from many threads at once. */
static void test_on_demand(void **state) {
  (void)state;
  es_layer_medium m = {4.0, 0.45, 1.0, 12.0, ES_LAYER_FREE_SLIP};
  es_layer_table *small, *big;
  ES_ASSERT_OK(es_layer_table_build(&small, &m, 10.0, 1e-12, NULL));
  ES_ASSERT_OK(es_layer_table_build(&big, &m, 260.0, 1e-12, NULL));
  int before = es_layer_table_panels(small);
  double v[400];
#pragma omp parallel for num_threads(3) schedule(dynamic)
  for (int i = 0; i < 200; i++) {
    double r = 250.0 * ((i * 37) % 200) / 200.0;
    es_layer_table_radial(small, r, &v[2 * i], &v[2 * i + 1]);
  }
  assert_true(es_layer_table_panels(small) > before &&
              es_layer_table_panels(small) <= es_layer_table_panels(big));
  for (int i = 0; i < 200; i++) {
    double r = 250.0 * ((i * 37) % 200) / 200.0, p, q;
    es_layer_table_radial(big, r, &p, &q);
    assert_true(p == v[2 * i] && q == v[2 * i + 1]);
  }
  /* beyond the range: NaN, and extend refuses it */
  double p, q;
  es_layer_table_radial(small, 2 * es_layer_range(&m), &p, &q);
  assert_true(isnan(p) && isnan(q));
  es_err err;
  assert_int_equal(es_layer_table_extend(small, 2 * es_layer_range(&m), &err), ES_EINVAL);
  es_layer_table_free(small);
  es_layer_table_free(big);
  /* the kernel's decay rate: cos y = y at ν = 1/2 */
  ES_ASSERT_REL(es_layer_decay_rate(0.5), 0.73908513321516064, 1e-14);
  assert_true(es_layer_decay_rate(0.49) > 0.739 && es_layer_decay_rate(-0.9) <= M_PI / 2);
}

/* ---- the approach to the half-space --------------------------------------------
 * M11, M12 (frozen, X = 0) and ΔΓ (frozen and dynamic) of scenes A, B, C on
 * no-slip layers h = 1e2 ... 1e6 µm against the half-space: the relative
 * differences, their rate per decade, and 1e-10 at h = 1e6 µm. */
static void test_halfspace_limit(void **state) {
  (void)state;
  es_substrate hsub;
  es_substrate_init(&hsub, &es_greens_halfspace, P.sigma, P.nu, P.E);
  const double hs[5] = {1e2, 1e3, 1e4, 1e5, 1e6};
  const double theta[3][2] = {{M_PI / 2, M_PI / 2}, {0, 0}, {M_PI / 2, 0}}, dl[3] = {2.0, 2.5, 2.0};
  es_gamma_workspace *ws;
  es_err err;
  ES_ASSERT_OK(es_gamma_workspace_alloc(&ws, &LC, &Z, 8, &err));
  double k = es_compliance_stiffness(P.sigma, P.kprime), dm[5] = {0}, dg[5] = {0};
  for (int c = 0; c < 3; c++) {
    es_pair ph;
    es_compliance_pair_init(&ph, &hsub, P.l, P.far_switch, theta[c][0], theta[c][1], dl[c] * P.l);
    double Mh[4], gh[2];
    es_compliance_matrix(&ph, 0, 0, Mh);
    for (int geo = 0; geo < 2; geo++) {
      ES_ASSERT_OK(es_gamma_compute(ws, &ph, k, geo ? ES_GEOMETRY_FROZEN : ES_GEOMETRY_DYNAMIC, 1.0, &err));
      gh[geo] = es_gamma_workspace_result(ws)->dGamma;
    }
    for (int i = 0; i < 5; i++) {
      es_pair pl = ph;
      ES_ASSERT_OK(es_layer_substrate_init(&pl.medium, P.sigma, P.nu, P.E, hs[i], ES_LAYER_NO_SLIP,
                                           100.0, &err));
      double Ml[4];
      es_compliance_matrix(&pl, 0, 0, Ml);
      double e = fmax(es_test_relerr(Ml[0], Mh[0]), es_test_relerr(Ml[1], Mh[1]));
      for (int geo = 0; geo < 2; geo++) {
        ES_ASSERT_OK(es_gamma_compute(ws, &pl, k, geo ? ES_GEOMETRY_FROZEN : ES_GEOMETRY_DYNAMIC, 1.0, &err));
        dg[i] = fmax(dg[i], es_test_relerr(es_gamma_workspace_result(ws)->dGamma, gh[geo]));
      }
      dm[i] = fmax(dm[i], e);
    }
  }
  es_gamma_workspace_free(ws);
  ES_LOG("no-slip layer vs half-space, scenes A, B, C, max relative difference:");
  ES_LOG("| h [um] | M11, M12 (X = 0) | dGamma (frozen, dynamic) |");
  ES_LOG("|---|---|---|");
  for (int i = 0; i < 5; i++) ES_LOG("| %.0e | %.2e | %.2e |", hs[i], dm[i], dg[i]);
  ES_LOG("per decade: M %.0f, %.0f; dGamma %.0f, %.0f (1e2->1e3, 1e3->1e4)", dm[0] / dm[1],
         dm[1] / dm[2], dg[0] / dg[1], dg[1] / dg[2]);
  /* the h⁻³ law (a factor 1000 a decade) until the table's rounding */
  assert_true(dm[1] / dm[2] > 300 && dg[1] / dg[2] > 300);
  assert_true(dm[4] <= 1e-10 && dg[4] <= 1e-10);
}

/* --model auto on a layer: the half-space where the estimate allows it, and
 * the estimate bounds the actual difference of Γ; far-field is refused. */
static void test_auto_model(void **state) {
  (void)state;
  es_model_workspace *mw;
  es_gamma_workspace *ws;
  es_err err;
  ES_ASSERT_OK(es_model_workspace_alloc(&mw, &LC, &Z, 8, &err));
  ES_ASSERT_OK(es_gamma_workspace_alloc(&ws, &LC, &Z, 8, &err));
  double k = es_compliance_stiffness(P.sigma, P.kprime);
  const double hs[4] = {20.0, 1e3, 1e4, 1e6};
  for (int i = 0; i < 4; i++) {
    es_pair g;
    es_substrate s;
    ES_ASSERT_OK(es_layer_substrate_init(&s, P.sigma, P.nu, P.E, hs[i], ES_LAYER_NO_SLIP, 100.0, &err));
    es_compliance_pair_init(&g, &s, P.l, P.far_switch, M_PI / 2, M_PI / 2, 2.0 * P.l);
    es_model_choice ch;
    ES_ASSERT_OK(es_model_compute(mw, &g, k, ES_MODEL_AUTO, 1e-6, 1.0, &ch, &err));
    ES_ASSERT_OK(es_gamma_compute(ws, &g, k, ES_GEOMETRY_DYNAMIC, 1.0, &err));
    const es_gamma_result *full = es_gamma_workspace_result(ws);
    double actual = es_model_series_distance(es_model_result(mw), full) / full->dGamma;
    ES_LOG("h = %g um: auto used the %s (substrate estimate %.2g), tier %s, estimate %.2g, "
           "actual %.2g", hs[i], ch.halfspace ? "half-space" : "layer", ch.substrate_estimate,
           es_model_name(ch.used), ch.error_estimate, actual);
    assert_true(actual <= ch.error_estimate + 1e-9);
    assert_int_equal(ch.halfspace, hs[i] >= 1e4);
    if (i == 0) {
      assert_int_equal(es_model_compute(mw, &g, k, ES_MODEL_FAR_FIELD, 1e-6, 1.0, &ch, &err),
                       ES_EINVAL);
      assert_non_null(strstr(err.msg, "model: far-field"));
    }
  }
  es_gamma_workspace_free(ws);
  es_model_workspace_free(mw);
}

/* The decay on a bonded layer: no far constant (no power law), the kernel
 * error per distance, and an exponential law beyond 4h near the kernel's
 * own rate. */
static void test_decay(void **state) {
  (void)state;
  es_pair g;
  es_substrate s;
  es_err err;
  ES_ASSERT_OK(es_layer_substrate_init(&s, P.sigma, P.nu, P.E, 10.0, ES_LAYER_NO_SLIP, 200.0, &err));
  es_compliance_pair_init(&g, &s, P.l, P.far_switch, 0, 0, 40.0);
  es_gamma_config cp = {es_compliance_stiffness(P.sigma, P.kprime), ES_GEOMETRY_FROZEN, 1.0, 8};
  es_decay o;
  ES_ASSERT_OK(es_decay_compute(&g, &cp, &LC, &Z, 32.0, 160.0, 12, &o, &err));
  assert_int_equal(o.far_power, 0);
  double y0 = es_layer_decay_rate(P.nu);
  for (int sc = 0; sc < ES_DECAY_SCENES; sc++) {
    assert_true(isnan(o.far_constant[sc]) && isnan(o.far_field[sc][0]));
    assert_true(o.kernel_error[sc] && o.kernel_error[sc][0] > 0 && o.kernel_error[sc][0] < 1e-8);
    assert_true(o.exp_points[sc] >= 4);
    ES_LOG("scene %c: dGamma ~ exp(-%.3f d/h) (d/h)^-%.2f over d in [%g, %g] um (%d points); "
           "kernel rate %.3f", "ABC"[sc], o.exp_rate[sc], o.exp_power[sc], o.exp_from,
           o.exp_to[sc], o.exp_points[sc], y0);
    assert_true(fabs(o.exp_rate[sc] / y0 - 1) < 0.3);
  }
  es_decay_free(&o);
}

static int teardown(void **state) {
  es_layer_substrate_release_all();
  return es_test_cycle_teardown(state);
}

ES_TEST_MAIN(es_test_cycle_setup, teardown, test_slots, test_prefactor, test_reference,
             test_derivatives, test_on_demand, test_halfspace_limit, test_auto_model, test_decay)

/* Test helpers on top of cmocka: tolerance assertions in the style of
 * gsl_test_rel that print the numbers when they fail, log lines ("# ...")
 * that the runner keeps in the test log, and ES_TEST_MAIN, the main of a
 * test file. */
#ifndef ES_TEST_H
#define ES_TEST_H

#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <time.h>
#include <cmocka.h>

#include "es_error.h"

#define ES_EPS DBL_EPSILON

/* Seconds on the monotonic clock (for the times a test logs; speed itself
 * is measured by make bench). */
static inline double es_test_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline double es_test_relerr(double got, double want) {
  if (want == 0.0) return fabs(got);
  return fabs(got - want) / fabs(want);
}

static inline void es_test_rel(double got, double want, double tol, const char *expr,
                               const char *file, int line) {
  double e = es_test_relerr(got, want);
  if (!(e <= tol)) {
    print_error("%s = %.17g, expected %.17g: relative error %.3g > %.3g\n", expr, got, want, e,
                tol);
    _fail(file, line);
  }
}

static inline void es_test_abs(double got, double want, double tol, const char *expr,
                               const char *file, int line) {
  double e = fabs(got - want);
  if (!(e <= tol)) {
    print_error("%s = %.17g, expected %.17g: absolute error %.3g > %.3g\n", expr, got, want, e,
                tol);
    _fail(file, line);
  }
}

#define ES_ASSERT_REL(got, want, tol) es_test_rel((got), (want), (tol), #got, __FILE__, __LINE__)
#define ES_ASSERT_ABS(got, want, tol) es_test_abs((got), (want), (tol), #got, __FILE__, __LINE__)
#define ES_ASSERT_OK(call)                                                   \
  do {                                                                       \
    es_err es_t_err_;                                                        \
    es_err_clear(&es_t_err_);                                                \
    es_status es_t_s_ = (call);                                              \
    (void)es_t_err_;                                                         \
    if (es_t_s_ != ES_OK) {                                                  \
      print_error("%s failed with status %d\n", #call, (int)es_t_s_);        \
      _fail(__FILE__, __LINE__);                                             \
    }                                                                        \
  } while (0)
#define ES_LOG(...)          \
  do {                       \
    printf("# " __VA_ARGS__); \
    printf("\n");            \
    fflush(stdout);          \
  } while (0)

/* A group setup for the files that need only es_init (GSL's error handler
 * off, the FMA probe). */
static inline int es_test_setup_init(void **state) {
  (void)state;
  es_err err;
  es_err_clear(&err);
  return es_init(&err) == ES_OK ? 0 : -1;
}

/* ES_TEST_GROUP(test_a, test_b, ...) declares the array `tests` of
 * cmocka_unit_test(test_a), ... (1 to 24 names); ES_TEST_MAIN(setup,
 * teardown, test_a, ...) is the whole main of a file that runs that group.
 * The array keeps the name `tests`, which cmocka prints. */
#define ES_T_U1(a) cmocka_unit_test(a)
#define ES_T_U2(a, ...) cmocka_unit_test(a), ES_T_U1(__VA_ARGS__)
#define ES_T_U3(a, ...) cmocka_unit_test(a), ES_T_U2(__VA_ARGS__)
#define ES_T_U4(a, ...) cmocka_unit_test(a), ES_T_U3(__VA_ARGS__)
#define ES_T_U5(a, ...) cmocka_unit_test(a), ES_T_U4(__VA_ARGS__)
#define ES_T_U6(a, ...) cmocka_unit_test(a), ES_T_U5(__VA_ARGS__)
#define ES_T_U7(a, ...) cmocka_unit_test(a), ES_T_U6(__VA_ARGS__)
#define ES_T_U8(a, ...) cmocka_unit_test(a), ES_T_U7(__VA_ARGS__)
#define ES_T_U9(a, ...) cmocka_unit_test(a), ES_T_U8(__VA_ARGS__)
#define ES_T_U10(a, ...) cmocka_unit_test(a), ES_T_U9(__VA_ARGS__)
#define ES_T_U11(a, ...) cmocka_unit_test(a), ES_T_U10(__VA_ARGS__)
#define ES_T_U12(a, ...) cmocka_unit_test(a), ES_T_U11(__VA_ARGS__)
#define ES_T_U13(a, ...) cmocka_unit_test(a), ES_T_U12(__VA_ARGS__)
#define ES_T_U14(a, ...) cmocka_unit_test(a), ES_T_U13(__VA_ARGS__)
#define ES_T_U15(a, ...) cmocka_unit_test(a), ES_T_U14(__VA_ARGS__)
#define ES_T_U16(a, ...) cmocka_unit_test(a), ES_T_U15(__VA_ARGS__)
#define ES_T_U17(a, ...) cmocka_unit_test(a), ES_T_U16(__VA_ARGS__)
#define ES_T_U18(a, ...) cmocka_unit_test(a), ES_T_U17(__VA_ARGS__)
#define ES_T_U19(a, ...) cmocka_unit_test(a), ES_T_U18(__VA_ARGS__)
#define ES_T_U20(a, ...) cmocka_unit_test(a), ES_T_U19(__VA_ARGS__)
#define ES_T_U21(a, ...) cmocka_unit_test(a), ES_T_U20(__VA_ARGS__)
#define ES_T_U22(a, ...) cmocka_unit_test(a), ES_T_U21(__VA_ARGS__)
#define ES_T_U23(a, ...) cmocka_unit_test(a), ES_T_U22(__VA_ARGS__)
#define ES_T_U24(a, ...) cmocka_unit_test(a), ES_T_U23(__VA_ARGS__)
#define ES_T_NTH_(_1, _2, _3, _4, _5, _6, _7, _8, _9, _10, _11, _12, _13, _14, _15, _16, _17, _18, _19, _20, _21, _22, _23, _24, N, ...) N
#define ES_T_COUNT_(...) ES_T_NTH_(__VA_ARGS__, 24, 23, 22, 21, 20, 19, 18, 17, 16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0)
#define ES_T_CAT_(a, b) a##b
#define ES_T_XCAT_(a, b) ES_T_CAT_(a, b)
#define ES_TEST_GROUP(...) \
  const struct CMUnitTest tests[] = {ES_T_XCAT_(ES_T_U, ES_T_COUNT_(__VA_ARGS__))(__VA_ARGS__)}
/* ES_TEST_CASE(name, func, row) is one entry of such an array written by
 * hand: a test called name that runs func with *state = row, a row of a
 * table of cases (a table keeps one test, and one name, per case). */
#define ES_TEST_CASE(name, func, row) {#name, func, NULL, NULL, (void *)(row)}
#define ES_TEST_MAIN(setup, teardown, ...)                 \
  int main(void) {                                         \
    ES_TEST_GROUP(__VA_ARGS__);                            \
    return cmocka_run_group_tests(tests, setup, teardown); \
  }

#endif

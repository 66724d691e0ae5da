/* Unit tests of the claims ledger (es_claims): the expression language
 * (precedence and associativity, unary minus, functions, comparisons, IEEE
 * arithmetic, errors with their position), the criteria, the formatting of
 * values, and a small ledger evaluated against an HDF5 file written here
 * with es_h5 in a temporary directory. Exact comparisons are intended: every
 * expected value is exactly representable or the same IEEE operation. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_test.h"
#include "es_test_h5.h"
#include "es_test_tmp.h"

#include "es_claims.h"
#include "es_gamma.h"
#include "es_h5.h"

static es_claims *L; /* the ledger of the temporary directory */

static const char *ledger =
    "# a ledger for the tests\n"
    "file t = gamma t.h5\n"
    "file gone = gamma missing.h5\n"
    "def three = cat(1, 2, 3)\n"
    "def big = t:/x * t@k\n"
    "def loop = loop + 1\n"
    "number kk = t@k ; %.2f\n"
    "number tiny = 1.5e-7 ; %.1e s\n"
    "[ok]\n"
    "claim = the mean of x is 2.5\n"
    "paper = 2.5\n"
    "criterion = approx 2.5 0\n"
    "value = mean(t:/x)\n"
    "[bad]\n"
    "claim = every x is below 3\n"
    "paper = < 3\n"
    "criterion = lt 3\n"
    "value = t:/x\n"
    "[empty]\n"
    "claim = some x is above 10\n"
    "paper = > 10\n"
    "criterion = gt 10\n"
    "value = where(t:/x, t:/x > 10)\n"
    "[skip]\n"
    "claim = not ours to check\n"
    "paper = yes\n"
    "criterion = none the data are not public\n";

static int setup(void **state) {
  (void)state;
  es_err err;
  es_err_clear(&err);
  if (es_init(&err) != ES_OK) return -1;
  if (es_test_tmp_make("claims") != 0) return -1;
  /* t.h5: /x = 1 2 3 4 (attribute scale = 10 on it), /m a 2 x 3 map, k = 2.5 */
  es_h5 *h;
  if (es_test_h5_small(&h, "t.h5", "gamma", "/x", "/m", "k", 2.5, &err) != ES_OK) return -1;
  if (es_h5_attr_double(h, "/x", "scale", 10, &err) != ES_OK) {
    es_h5_discard(h);
    return -1;
  }
  if (es_h5_commit(h, &err) != ES_OK) return -1;
  char lp[256];
  path_in(lp, sizeof lp, "ledger.conf");
  FILE *f = fopen(lp, "w");
  if (!f) return -1;
  fputs(ledger, f);
  fclose(f);
  const char *files[1] = {lp};
  /* a copy of the name: the ledger keeps its own */
  return es_claims_load(&L, files, 1, &err) == ES_OK ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  es_claims_free(L);
  return es_test_tmp_remove();
}

/* Evaluates expr; fails the test on an error; returns the length, values in v. */
static size_t ev(const char *expr, double *v, size_t cap) {
  es_err err;
  es_err_clear(&err);
  double *r;
  size_t n;
  es_status s = es_claims_eval(L, dir, expr, &r, &n, &err);
  if (s != ES_OK) {
    print_error("'%s': %s\n", expr, err.msg);
    fail();
  }
  for (size_t i = 0; i < n && i < cap; i++) v[i] = r[i];
  free(r);
  return n;
}

/* The scalar value of expr. */
static double ev1(const char *expr) {
  double v[1];
  size_t n = ev(expr, v, 1);
  if (n != 1) {
    print_error("'%s' has %zu values, expected one\n", expr, n);
    fail();
  }
  return v[0];
}

/* Expects expr to fail; returns the message (static buffer). */
static const char *ev_err(const char *expr) {
  static es_err err;
  es_err_clear(&err);
  double *r = NULL;
  size_t n;
  es_status s = es_claims_eval(L, dir, expr, &r, &n, &err);
  if (s == ES_OK) {
    print_error("'%s' evaluated (%zu values), expected an error\n", expr, n);
    free(r);
    fail();
  }
  assert_null(r);
  return err.msg;
}

#define ASSERT_MSG(expr, text)                                              \
  do {                                                                      \
    const char *m_ = ev_err(expr);                                          \
    if (!strstr(m_, (text))) {                                              \
      print_error("'%s': message '%s' lacks '%s'\n", (expr), m_, (text));   \
      fail();                                                               \
    }                                                                       \
  } while (0)

/* Expressions with one value each, and that value: compared exactly. */
typedef struct {
  const char *expr;
  double want;
} scalar_case;

static void expect_scalars(const scalar_case *c, size_t n) {
  for (size_t k = 0; k < n; k++) {
    double v = ev1(c[k].expr);
    if (!(v == c[k].want)) {
      print_error("'%s' = %.17g, expected %.17g\n", c[k].expr, v, c[k].want);
      fail();
    }
  }
}
#define EXPECT_SCALARS(cases) expect_scalars((cases), sizeof(cases) / sizeof((cases)[0]))

static void test_precedence(void **state) {
  (void)state;
  static const scalar_case cases[] = {
      {"1 + 2 * 3", 7},
      {"(1 + 2) * 3", 9},
      {"1 - 2 * 3 ^ 2", -17},
      {"2 ^ 3 * 2", 16},
      {"12 / 2 * 3", 18}, /* * and / share a level, left to right */
      {"1 + 2 < 4", 1},   /* comparisons bind loosest */
      {"2 * 3 == 3 + 3", 1},
      /* left associativity of - and / */
      {"10 - 4 - 3", 3},
      {"64 / 4 / 2", 8},
      /* ^ is right associative */
      {"2 ^ 3 ^ 2", 512},
      {"(2 ^ 3) ^ 2", 64},
      /* whitespace is free */
      {"  2*(3+4)  ", 14},
      {".5 + 1e1", 10.5},
  };
  EXPECT_SCALARS(cases);
}

static void test_unary(void **state) {
  (void)state;
  static const scalar_case cases[] = {
      {"-3", -3},
      {"- - 3", 3},
      {"+3", 3},
      {"2 * -3", -6},
      {"2 - -1", 3},
      /* ^ binds tighter than unary minus, and takes a signed exponent */
      {"-2 ^ 2", -4},
      {"(-2) ^ 2", 4},
      {"2 ^ -1", 0.5},
      {"2 ^ -1 ^ 2", 0.5}, /* 2^(-(1^2)) */
      {"-2 ^ 2 * 3", -12},
  };
  EXPECT_SCALARS(cases);
  double v[3];
  assert_int_equal(ev("-three", v, 3), 3);
  assert_true(v[0] == -1 && v[2] == -3);
}

static void test_comparisons(void **state) {
  (void)state;
  static const struct {
    const char *expr;
    double want[3];
  } cases[] = {
      {"three < 2", {1, 0, 0}},  {"three <= 2", {1, 1, 0}}, {"three > 2", {0, 0, 1}},
      {"three >= 2", {0, 1, 1}}, {"three == 2", {0, 1, 0}}, {"three != 2", {1, 0, 1}},
      {"2 < three", {0, 0, 1}},  {"three == three", {1, 1, 1}},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    double v[3];
    assert_int_equal(ev(cases[k].expr, v, 3), 3);
    for (int i = 0; i < 3; i++)
      if (v[i] != cases[k].want[i]) {
        print_error("%s: element %d is %g, expected %g\n", cases[k].expr, i, v[i],
                    cases[k].want[i]);
        fail();
      }
  }
  /* a comparison with nan is false, != true (IEEE) */
  static const scalar_case with_nan[] = {{"0/0 == 0/0", 0}, {"0/0 != 0/0", 1}, {"0/0 < 1", 0}};
  EXPECT_SCALARS(with_nan);
}

static void test_functions(void **state) {
  (void)state;
  double v[8];
  const scalar_case cases[] = {
      {"min(cat(3, 1, 2))", 1},
      {"max(cat(3, 1, 2))", 3},
      {"sum(three)", 6},
      {"mean(three)", 2},
      {"median(cat(5, 1, 4, 2))", 3},
      {"median(cat(5, 1, 4))", 4},
      {"count(three >= 2)", 2},
      {"len(three)", 3},
      {"first(three)", 1},
      {"last(three)", 3},
      {"at(three, 1)", 2},
      {"all(three > 0)", 1},
      {"all(three > 1)", 0},
      {"any(three > 2)", 1},
      {"any(three > 3)", 0},
      {"abs(-2.5)", 2.5},
      {"sqrt(16)", 4},
      {"exp(0)", 1},
      {"log(1)", 0},
      {"log10(1000)", 3},
      {"sin(0)", 0},
      {"cos(0)", 1},
      {"tan(0)", 0},
      {"not(0)", 1},
      {"not(2)", 0},
      {"and(1, 0)", 0},
      {"and(2, 3)", 1},
      {"or(0, 0)", 0},
      {"or(0, -1)", 1},
      {"pi", M_PI},
      /* wrap() is es_phase_wrap, to (-pi, pi] */
      {"wrap(3 * pi / 2)", es_phase_wrap(3 * M_PI / 2)},
  };
  EXPECT_SCALARS(cases);
  assert_true(isinf(ev1("inf")) && ev1("inf") > 0);
  /* the two-argument forms broadcast a scalar */
  assert_int_equal(ev("fmin(three, 2)", v, 8), 3);
  assert_true(v[0] == 1 && v[1] == 2 && v[2] == 2);
  assert_int_equal(ev("fmax(2, three)", v, 8), 3);
  assert_true(v[0] == 2 && v[2] == 3);
  assert_int_equal(ev("three * 2 + 1", v, 8), 3);
  assert_true(v[0] == 3 && v[1] == 5 && v[2] == 7);
  assert_int_equal(ev("where(three, three != 2)", v, 8), 2);
  assert_true(v[0] == 1 && v[1] == 3);
  assert_int_equal(ev("seq(4)", v, 8), 4);
  assert_true(v[0] == 0 && v[3] == 3);
  assert_int_equal(ev("periodic(three)", v, 8), 2); /* drops the repeated end point */
  assert_int_equal(ev("cat(three, 7, three)", v, 8), 7);
  assert_true(v[3] == 7 && v[6] == 3);
  /* a pure first harmonic has all of its power there */
  ES_ASSERT_ABS(ev1("sinefrac(sin(2 * pi * seq(16) / 16))"), 1, 16 * ES_EPS);
  /* reducers of an empty selection: empty (min ...) or a count (len ...) */
  assert_int_equal(ev("min(where(three, three > 9))", v, 8), 0);
  assert_int_equal(ev("mean(where(three, three > 9))", v, 8), 0);
  assert_true(ev1("len(where(three, three > 9))") == 0);
  assert_true(ev1("sum(where(three, three > 9))") == 0);
  assert_true(ev1("any(where(three, three > 9))") == 0);
  /* min/max of data containing nan are nan */
  assert_true(isnan(ev1("min(cat(1, 0/0, 2))")));
  assert_true(isnan(ev1("max(cat(0/0, 1))")));
}

/* Division by zero and domain errors follow IEEE; they are no errors of the
 * language. A criterion is never met by nan (see test_judge). */
static void test_ieee(void **state) {
  (void)state;
  double a = ev1("1 / 0"), b = ev1("-1 / 0");
  assert_true(isinf(a) && a > 0);
  assert_true(isinf(b) && b < 0);
  assert_true(isnan(ev1("0 / 0")));
  assert_true(isnan(ev1("log(-1)")));
  assert_true(isnan(ev1("sqrt(-1)")));
  assert_true(ev1("1 / inf") == 0);
  assert_true(isnan(ev1("inf - inf")));
}

static void test_errors(void **state) {
  (void)state;
  /* syntax errors: the message quotes the expression and the offset */
  ASSERT_MSG("1 +", "expected a number, name or '(' (in '1 +' at offset 3)");
  ASSERT_MSG("(1 + 2", "expected ')' (in '(1 + 2' at offset 6)");
  ASSERT_MSG("1 2", "unexpected '2' (in '1 2' at offset 2)");
  ASSERT_MSG("1 = 2", "unexpected '= 2'");
  ASSERT_MSG("* 2", "at offset 0");
  ASSERT_MSG("1 < 2 < 3", "comparisons do not chain");
  ASSERT_MSG("1 < 2 < 3", "at offset 6");
  ASSERT_MSG("(1 == 1 != 0)", "comparisons do not chain");
  ASSERT_MSG("min(1, 2", "expected ',' or ')' in the arguments of min()");
  ASSERT_MSG("t@", "expected an attribute after 't@'");
  ASSERT_MSG("t:x", "dataset path 'x' must start with '/'");
  /* names */
  ASSERT_MSG("foo + 1", "unknown name 'foo'");
  ASSERT_MSG("nope(1)", "unknown function 'nope'");
  ASSERT_MSG("q@k", "unknown file alias 'q'");
  ASSERT_MSG("loop", "def 'loop' refers to itself");
  ASSERT_MSG("gone@k", "is missing");
  ASSERT_MSG("t:/nope", "/nope");
  /* arity, shapes and ranges */
  ASSERT_MSG("min(1, 2)", "min() takes 1 argument, got 2");
  ASSERT_MSG("at(three)", "at() takes 2 arguments, got 1");
  ASSERT_MSG("cat(1, 2) + three", "operands of '+' have 2 and 3 elements");
  ASSERT_MSG("at(three, 3)", "at(): index 3 outside 0..2");
  ASSERT_MSG("at(three, 0.5)", "outside");
  ASSERT_MSG("where(three, cat(1, 0))", "3 values but a mask of 2");
  ASSERT_MSG("transpose(three)", "transpose() needs a 2-D dataset");
  ASSERT_MSG("seq(-1)", "seq(n): n must be a scalar");
  ASSERT_MSG("sinefrac(three)", "at least 4 samples");
  /* nesting is bounded, by parentheses and by unary minus alike */
  char deep[512];
  size_t k = 0;
  for (int i = 0; i < 100; i++) deep[k++] = '(';
  deep[k++] = '1';
  for (int i = 0; i < 100; i++) deep[k++] = ')';
  deep[k] = 0;
  ASSERT_MSG(deep, "nested too deeply");
  k = 0;
  for (int i = 0; i < 200; i++) deep[k++] = '-';
  deep[k++] = '1';
  deep[k] = 0;
  ASSERT_MSG(deep, "nested too deeply");
  /* 32 levels are fine */
  k = 0;
  for (int i = 0; i < 32; i++) deep[k++] = '(';
  deep[k++] = '1';
  for (int i = 0; i < 32; i++) deep[k++] = ')';
  deep[k] = 0;
  assert_true(ev1(deep) == 1);
}

/* Attributes, datasets and defs read from t.h5. */
static void test_hdf5(void **state) {
  (void)state;
  double v[8];
  assert_true(ev1("t@k") == 2.5);
  assert_true(ev1("t@/x/scale") == 10);
  assert_true(ev1("t@/parameters/mu") == 1); /* es_h5_create records the parameters */
  assert_int_equal(ev("t:/x", v, 8), 4);
  assert_true(v[0] == 1 && v[3] == 4);
  assert_int_equal(ev("big", v, 8), 4);
  assert_true(v[1] == 5 && v[3] == 10);
  /* 2-D: row-major, transpose and square keep the shape */
  assert_int_equal(ev("t:/m", v, 8), 6);
  assert_true(v[1] == 2 && v[3] == 4);
  assert_int_equal(ev("transpose(t:/m)", v, 8), 6);
  assert_true(v[0] == 1 && v[1] == 4 && v[2] == 2 && v[5] == 6);
  assert_int_equal(ev("square(t:/m)", v, 8), 4);
  assert_true(v[0] == 1 && v[1] == 2 && v[2] == 4 && v[3] == 5);
  assert_true(ev1("sum(edge(t:/m))") == 6); /* every cell differs from a neighbour */
  assert_true(ev1("sum(near(t:/m, 5, 1))") == 6);
  assert_true(ev1("sum(near(t:/m, 1, 0))") == 1);
}

static void test_judge(void **state) {
  (void)state;
  es_err err;
  es_err_clear(&err);
  es_verdict vd;
  char r[256];
  double one = 1, two[2] = {1, 3}, nan1 = NAN, ph[2] = {2 * M_PI + 0.05, -0.05};
  const struct {
    const char *crit;
    const double *v;
    size_t n;
    es_verdict want;
  } cases[] = {
      {"approx 1.25 0.25", &one, 1, ES_VERDICT_REPRODUCED}, /* 0.25: exact in binary */
      {"approx 1.2 0.1", &one, 1, ES_VERDICT_DIFFERS},
      {"rel 1.1 0.1", &one, 1, ES_VERDICT_REPRODUCED},
      {"rel 2 0.1", &one, 1, ES_VERDICT_DIFFERS},
      {"between 1 3", two, 2, ES_VERDICT_REPRODUCED},
      {"between 1 2", two, 2, ES_VERDICT_DIFFERS},
      {"lt 3", two, 2, ES_VERDICT_DIFFERS},
      {"le 3", two, 2, ES_VERDICT_REPRODUCED},
      {"gt 1", two, 2, ES_VERDICT_DIFFERS},
      {"ge 1", two, 2, ES_VERDICT_REPRODUCED},
      {"inphase", ph, 2, ES_VERDICT_REPRODUCED},
      {"antiphase", ph, 2, ES_VERDICT_DIFFERS},
      {"decades 10 30 1", two, 2, ES_VERDICT_REPRODUCED},
      {"decades 100 300 1", two, 2, ES_VERDICT_DIFFERS},
      {"true", &one, 1, ES_VERDICT_REPRODUCED},
      {"true", NULL, 0, ES_VERDICT_NOT_CHECKABLE},
      {"lt 1e300", &nan1, 1, ES_VERDICT_DIFFERS}, /* nan meets no criterion */
      {"none not public", NULL, 0, ES_VERDICT_NOT_CHECKABLE},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    assert_int_equal(es_claims_judge(cases[k].crit, cases[k].v, cases[k].n, &vd, r, sizeof r, &err),
                     ES_OK);
    if (vd != cases[k].want) {
      print_error("criterion '%s': %s (%s), expected %s\n", cases[k].crit,
                  es_claims_verdict_name(vd), r, es_claims_verdict_name(cases[k].want));
      fail();
    }
  }
  assert_int_equal(es_claims_judge("approx 1.2 0.1", &one, 1, &vd, r, sizeof r, &err), ES_OK);
  assert_string_equal(r, "|ours - paper| = 0.2 > 0.1");
  assert_int_equal(es_claims_judge("none not public", NULL, 0, &vd, r, sizeof r, &err), ES_OK);
  assert_string_equal(r, "not public");
  assert_int_equal(es_claims_judge("about 1", &one, 1, &vd, r, sizeof r, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "unknown kind 'about'"));
  assert_int_equal(es_claims_judge("approx 1", &one, 1, &vd, r, sizeof r, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "'approx' takes 2 numbers"));
}

static void test_format(void **state) {
  (void)state;
  char b[256];
  double v[5] = {1, 2, 3, 4, 5}, e = 1.5e-7, z = -1e-9;
  es_claims_format("%.2f", v, 2, 0, b, sizeof b);
  assert_string_equal(b, "1.00, 2.00");
  es_claims_format("%.0f s", v, 5, 0, b, sizeof b);
  assert_string_equal(b, "1 to 5 s (5 values)");
  es_claims_format(NULL, NULL, 0, 0, b, sizeof b);
  assert_string_equal(b, "none");
  es_claims_format("%.1e", &e, 1, 1, b, sizeof b);
  assert_string_equal(b, "\\ensuremath{1.5\\times10^{-7}}");
  es_claims_format("%.3f", &z, 1, 0, b, sizeof b); /* no "-0.000" */
  assert_string_equal(b, "0.000");
  /* the ledger's notation in TeX: ~ is \sim (not an accent), _ after a
   * non-ASCII letter a subscript, a name's _ literal */
  es_claims_format("%.0f: τ_sync ~ 1/ΔΓ_A2, T_over_T0", v, 1, 1, b, sizeof b);
  assert_string_equal(b, "\\ensuremath{1}: τ\\textsubscript{sync} \\ensuremath{\\sim} "
                         "1/ΔΓ\\textsubscript{A2}, T\\_over\\_T0");
  es_claims_format("%.0f ΔΓ_ and Γ_{x}", v, 1, 1, b, sizeof b); /* nothing to subscript */
  assert_string_equal(b, "\\ensuremath{1} ΔΓ\\_ and Γ\\_\\{x\\}");
}

/* What write (es_claims_write_md or es_claims_write_tex) writes of L, in a
 * string to free. */
static char *written(es_status (*write)(const es_claims *, FILE *, es_err *)) {
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  assert_non_null(f);
  es_err err;
  es_err_clear(&err);
  assert_int_equal(write(L, f, &err), ES_OK);
  fclose(f);
  return buf;
}

/* The whole ledger: verdicts, the Markdown table and the TeX macros. */
static void test_ledger(void **state) {
  (void)state;
  es_err err;
  es_err_clear(&err);
  /* the alias 'gone' names a missing file that no claim uses */
  assert_int_equal(es_claims_evaluate(L, dir, &err), ES_OK);
  assert_int_equal(es_claims_count(L), 4);
  static const struct {
    const char *id;
    es_verdict v;
  } want[] = {{"ok", ES_VERDICT_REPRODUCED},
              {"bad", ES_VERDICT_DIFFERS},
              {"empty", ES_VERDICT_NOT_CHECKABLE},
              {"skip", ES_VERDICT_NOT_CHECKABLE}};
  for (int i = 0; i < 4; i++) {
    assert_string_equal(es_claims_id(L, i), want[i].id);
    assert_int_equal(es_claims_verdict(L, i), want[i].v);
  }
  char *buf = written(es_claims_write_md);
  assert_non_null(strstr(buf, "4 claims: 1 reproduced, 1 differ, 2 not checkable."));
  assert_non_null(strstr(buf, "| bad | every x is below 3 | — | < 3 | 1, 2, 3, 4 | **differs** | fails for (2 of 4 values) |"));
  assert_non_null(strstr(buf, "value `mean(t:/x)`; from t.h5 (gamma)"));
  free(buf);
  buf = written(es_claims_write_tex);
  assert_non_null(strstr(buf, "\\esdefval{kk}{\\ensuremath{2.50}}"));
  assert_non_null(strstr(buf, "\\esdefval{tiny}{\\ensuremath{1.5\\times10^{-7}} s}"));
  assert_non_null(strstr(buf, "\\esdefval{claims-reproduced}{1}"));
  free(buf);
}

/* Malformed ledgers: the message names file:line. */
static void test_load_errors(void **state) {
  (void)state;
  static const struct {
    const char *text, *msg;
  } cases[] = {
      {"[a]\nclaim = c\npaper = p\ncriterion = true\nvalue = 1\ncolour = red\n",
       "bad.conf:6: [a]: unknown key 'colour'"},
      {"[a]\nclaim = c\npaper = p\nvalue = 1\n", "bad.conf:1: [a]: no 'criterion'"},
      {"[a]\nclaim = c\npaper = p\ncriterion = about 3\nvalue = 1\n", "unknown kind 'about'"},
      {"[a]\nclaim = c\npaper = p\ncriterion = true\n", "no 'value'"},
      {"def x = 1\ndef x = 2\n", "bad.conf:2: def 'x' declared twice"},
      {"[a b]\n", "claim id 'a b'"},
      {"just words\n", "bad.conf:1: expected 'key = value'"},
      {"[a]\nclaim = c\npaper = p\ncriterion = true\nvalue = 1\nfile f = gamma f.h5\n",
       "'file' must come before the first claim"},
      {"number n = 1 ; %d\n", "needs one of %e %f %g"},
  };
  char p[256];
  path_in(p, sizeof p, "bad.conf");
  const char *files[1] = {p};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    write_text("bad.conf", cases[k].text);
    es_err err;
    es_err_clear(&err);
    es_claims *c = NULL;
    assert_int_equal(es_claims_load(&c, files, 1, &err), ES_EINVAL);
    assert_null(c);
    if (!strstr(err.msg, cases[k].msg)) {
      print_error("ledger %zu: message '%s' lacks '%s'\n", k, err.msg, cases[k].msg);
      fail();
    }
  }
  /* an expression error at evaluation names the claim */
  write_text("bad.conf", "[a]\nclaim = c\npaper = p\ncriterion = true\nvalue = 1 +\n");
  es_err err;
  es_err_clear(&err);
  es_claims *c = NULL;
  assert_int_equal(es_claims_load(&c, files, 1, &err), ES_OK);
  assert_int_equal(es_claims_evaluate(c, dir, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "bad.conf:1: [a] value: expected a number"));
  es_claims_free(c);
}

ES_TEST_MAIN(setup, teardown, test_precedence, test_unary, test_comparisons, test_functions,
             test_ieee, test_errors, test_hdf5, test_judge, test_format, test_ledger,
             test_load_errors)

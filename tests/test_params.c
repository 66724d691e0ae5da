/* Tests of the parameter struct, the parameter file and the option parser. */
#include "es_test.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_h5.h"
#include "es_params.h"

static const char *const opts[] = {"scene", "n", "dphi0", "method", "n-theta1", "n-theta2", "dt", "tmax", "d-min", "d-max", NULL};
static const es_stage stage = {.prog = "test", .purpose = "parser test", .options = opts,
                               .default_method = "rk4", .methods = "rk4|adaptive"};

static es_status parse(es_params *p, es_err *err, int argc, const char *const *argv) {
  int done = 0;
  es_err_clear(err);
  return es_params_parse_cli(p, &stage, argc, (char **)argv, &done, err);
}

static char *write_file(const char *text) {
  static char path[64];
  strcpy(path, "/tmp/es_params_test_XXXXXX");
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  assert_int_equal(write(fd, text, strlen(text)), (ssize_t)strlen(text));
  close(fd);
  return path;
}

static void test_defaults_are_the_papers(void **state) {
  (void)state;
  es_params p;
  es_err err;
  const char *argv[] = {"test"};
  assert_int_equal(parse(&p, &err, 1, argv), ES_OK);
  ES_ASSERT_REL(p.l, 20, 0);
  ES_ASSERT_REL(p.sigma, 5, 0);
  ES_ASSERT_REL(p.E, 1, 0);
  ES_ASSERT_REL(p.nu, 0.49, 0);
  ES_ASSERT_REL(p.mu, 1, 0);
  ES_ASSERT_REL(p.kprime, 1, 0);
  ES_ASSERT_REL(p.dt, 0.1, 0);
  /* k = 2πσ²k' ≈ 157.08 nN/µm as the paper states */
  ES_ASSERT_REL(es_params_stiffness(&p), 50 * M_PI, 2 * ES_EPS);
  assert_string_equal(p.method, "rk4");
}

static void test_options_and_units(void **state) {
  (void)state;
  es_params p;
  es_err err;
  const char *argv[] = {"test", "--theta1", "90deg", "--d-over-l", "2.5", "--nu=0.3", "-n", "64"};
  assert_int_equal(parse(&p, &err, 8, argv), ES_OK);
  ES_ASSERT_REL(p.theta1, M_PI / 2, ES_EPS);
  ES_ASSERT_REL(p.d, 50, ES_EPS);
  ES_ASSERT_REL(p.nu, 0.3, 0);
  assert_int_equal(p.n, 64);
}

static void test_scene_and_precedence(void **state) {
  (void)state;
  es_params p;
  es_err err;
  const char *a[] = {"test", "--scene", "B"};
  assert_int_equal(parse(&p, &err, 3, a), ES_OK);
  ES_ASSERT_ABS(p.theta1, 0, 0);
  ES_ASSERT_REL(p.d, 50, ES_EPS);
  /* an explicit option beats the scene, whatever the order */
  const char *b[] = {"test", "--theta2", "1", "--scene", "C", "--d", "60"};
  assert_int_equal(parse(&p, &err, 7, b), ES_OK);
  ES_ASSERT_REL(p.theta1, M_PI / 2, 0);
  ES_ASSERT_REL(p.theta2, 1, 0);
  ES_ASSERT_REL(p.d, 60, 0);
  /* the command line beats the file */
  char *f = write_file("# paper settings\nnu = 0.4\nd_over_l = 3   # trailing comment\nmu=2\n");
  const char *c[] = {"test", "--params", f, "--mu", "3"};
  assert_int_equal(parse(&p, &err, 5, c), ES_OK);
  ES_ASSERT_REL(p.nu, 0.4, 0);
  ES_ASSERT_REL(p.d, 60, ES_EPS);
  ES_ASSERT_REL(p.mu, 3, 0);
  /* --d on the command line overrides d_over_l from the file */
  const char *d[] = {"test", "--params", f, "--d", "45"};
  assert_int_equal(parse(&p, &err, 5, d), ES_OK);
  ES_ASSERT_REL(p.d, 45, 0);
  unlink(f);
}

static void expect_error(int argc, const char *const *argv, const char *needle) {
  es_params p;
  es_err err;
  es_status s = parse(&p, &err, argc, argv);
  /* a validation case must not pass merely because the option is unknown */
  int unknown_ok = strcmp(needle, "--foo") == 0;
  if (s != ES_EINVAL || !strstr(err.msg, needle) ||
      (!unknown_ok && strstr(err.msg, "unknown option"))) {
    print_error("expected ES_EINVAL with '%s', got %d: %s\n", needle, (int)s, err.msg);
    fail();
  }
}

/* Command lines that must be refused: the arguments after the program name
 * "test", separated by single spaces (so none is empty), and a word the
 * message must contain (one expect_error each). */
typedef struct {
  const char *args, *needle;
} bad_case;

static void expect_errors(const bad_case *c, size_t n) {
  for (size_t k = 0; k < n; k++) {
    char buf[256];
    const char *argv[8] = {"test"};
    int argc = 1;
    snprintf(buf, sizeof buf, "%s", c[k].args);
    for (char *t = strtok(buf, " "); t && argc < 8; t = strtok(NULL, " ")) argv[argc++] = t;
    expect_error(argc, argv, c[k].needle);
  }
}
#define EXPECT_ERRORS(cases) expect_errors((cases), sizeof(cases) / sizeof((cases)[0]))

/* Bad values, unknown options and stray words. */
static const bad_case bad_options[] = {
    {"--foo 1", "--foo"},
    {"--nu nan", "--nu"},
    {"--nu 0.6", "--nu"},
    {"--nu -1", "--nu"},
    {"--sigma 0", "--sigma"},
    {"--l -20", "--l"},
    {"--E inf", "--E"},
    {"--mu 0", "--mu"},
    {"-n 4", "-n"},
    {"-n 12x", "--n"},
    {"--theta1 1rad", "--theta1"},
    {"--method euler", "--method"},
    {"--d 40 --d-over-l 2", "--d-over-l"},
    {"--scene D", "--scene"},
    {"--n-theta1 100000 --n-theta2 100000", "--n-theta1"},
    {"stray", "stray"},
    {"--d", "--d"},
    {"--geometry bent", "--geometry"},
    {"--dt 0", "--dt"},
    {"--tmax -5", "--tmax"},
    {"--d-min 50 --d-max 40", "--d-max"},
    {"--d-min 50 --d-max 50.000001", "--d-max"},
};

static void test_bad_options(void **state) {
  (void)state;
  EXPECT_ERRORS(bad_options);
  const char *x[] = {"test", "--d-min", "50", "--d-max", "50.06"};
  es_params p;
  es_err err;
  assert_int_equal(parse(&p, &err, 5, x), ES_OK);
}

/* Item 11/12 of the robustness issue: a value-setting option given twice,
 * an abbreviated option name, --params twice or empty are refused. */
static const bad_case repeated_and_abbreviated[] = {
    {"--d 50 --d 60", "--d"},
    {"--d 50 --d 60", "given twice"},
    {"-o a.h5 -o b.h5", "-o/--output"},
    {"--scene A --scene B", "--scene"},
    {"-n 64 --n=32", "given twice"},
    {"--d-ov 2", "'--d-ov'"},
    {"--d-ov 2", "not abbreviated"},
    {"--sig=4", "'--sig'"},
    {"--params /nonexistent/first.conf --params /nonexistent/second.conf", "--params"},
    {"--params /nonexistent/first.conf --params /nonexistent/second.conf", "first.conf"},
};

static void test_repeated_and_abbreviated(void **state) {
  (void)state;
  EXPECT_ERRORS(repeated_and_abbreviated);
  /* empty values */
  const char *h[] = {"test", "--params", ""};
  expect_error(3, h, "--params: empty");
  const char *i[] = {"test", "-o", ""};
  expect_error(3, i, "empty");
  /* a flag may be repeated (it sets nothing new); the exact name still works */
  es_params p;
  es_err err;
  const char *ok[] = {"test", "-q", "--quiet", "--d-over-l", "2"};
  assert_int_equal(parse(&p, &err, 5, ok), ES_OK);
  ES_ASSERT_REL(p.d, 40, ES_EPS);
}

/* Items 14/15: decimal spellings only (strtod would take hex, inf, nan),
 * subnormal values named as such, no coupling refused. */
static void test_number_spellings(void **state) {
  (void)state;
  es_err err;
  double v = 0;
  const char *hex[] = {"0x32", "-0X1p4", " +0x10"};
  for (int i = 0; i < 3; i++) {
    assert_int_equal(es_params_parse_double("d", hex[i], 0, &v, &err), ES_EINVAL);
    assert_non_null(strstr(err.msg, "decimal"));
  }
  const char *nonfinite[] = {"inf", "-Infinity", "nan", "NAN(123)", "1e999"};
  for (int i = 0; i < 5; i++) {
    assert_int_equal(es_params_parse_double("d", nonfinite[i], 0, &v, &err), ES_EINVAL);
    assert_non_null(strstr(err.msg, "finite"));
  }
  assert_int_equal(es_params_parse_double("coupling-scale", "1e-310", 0, &v, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "subnormal"));
  assert_int_equal(es_params_parse_double("d", "1e-400", 0, &v, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "underflows"));
  assert_int_equal(es_params_parse_double("d", "50", 0, &v, &err), ES_OK);
  ES_ASSERT_REL(v, 50, 0);
  assert_int_equal(es_params_parse_double("d", "0", 0, &v, &err), ES_OK);
  assert_int_equal(es_params_parse_double("d", "2.5e-300", 0, &v, &err), ES_OK);
  const char *a[] = {"test", "-n", "0x10"};
  expect_error(3, a, "not an integer");
  char *f = write_file("coupling_scale = 0\n");
  const char *b[] = {"test", "--params", f};
  expect_error(3, b, "--coupling-scale: 0 means no coupling");
  unlink(f);
}

/* Item 14: parameter files with a NUL byte or a byte-order mark, and an
 * input that is not a regular file, are named for what they are. */
static void test_file_messages(void **state) {
  (void)state;
  static const char nul[] = "nu = 0.3\nmu\0 = 2\n";
  char path[] = "/tmp/es_params_nul_XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  assert_int_equal(write(fd, nul, sizeof nul - 1), (ssize_t)(sizeof nul - 1));
  close(fd);
  const char *a[] = {"test", "--params", path};
  expect_error(3, a, ":2: NUL byte");
  unlink(path);
  char *f = write_file("\xEF\xBB\xBFmu = 2\n");
  const char *b[] = {"test", "--params", f};
  expect_error(3, b, ":1: the file starts with a UTF-8 byte-order mark");
  unlink(f);
  es_err err;
  assert_int_equal(es_params_check_input("/dev/null", &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "not a regular file"));
  assert_non_null(strstr(err.msg, "-i/--input"));
  assert_int_equal(es_params_check_input("/tmp", &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "directory"));
  /* a missing file is left to the reader, which says so with the path */
  assert_int_equal(es_params_check_input("/nonexistent.h5", &err), ES_OK);
}

static void test_bad_files(void **state) {
  (void)state;
  struct {
    const char *text, *needle;
  } cases[] = {
      {"nu = 0.3\nnu = 0.4\n", "given twice"},
      {"bogus = 1\n", "unknown key 'bogus'"},
      {"nu 0.3\n", "expected 'key = value'"},
      {"sigma = -5\n", "--sigma"},
      {"mu = \n", "--mu"},
      {"help = 1\n", "unknown key"},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    char *f = write_file(cases[c].text);
    const char *argv[] = {"test", "--params", f};
    expect_error(3, argv, cases[c].needle);
    unlink(f);
  }
  const char *argv[] = {"test", "--params", "/nonexistent/file.conf"};
  expect_error(3, argv, "--params");
}

static void test_separation(void **state) {
  (void)state;
  es_params p;
  es_params_default(&p);
  es_err err;
  /* collinear cells: closest approach d - l must exceed 2σ = 10 µm */
  assert_int_equal(es_params_check_separation(&p, 0, 0, 30.5, &err), ES_OK);
  assert_int_equal(es_params_check_separation(&p, 0, 0, 29.5, &err), ES_EPREMISE);
  assert_int_equal(err.premise, ES_PREMISE_OVERLAP); /* exit status 3 */
  assert_int_equal(es_err_exit_code(err.status), 3);
  assert_non_null(strstr(err.msg, "--d"));
  /* side by side they may come closer */
  assert_int_equal(es_params_check_separation(&p, M_PI / 2, M_PI / 2, 10.5, &err), ES_OK);
  /* crossing cells */
  assert_int_equal(es_params_check_separation(&p, M_PI / 4, -M_PI / 4, 5, &err), ES_EPREMISE);
}

/* Parameters recorded in an HDF5 file read back to the same values. */
static void test_h5_roundtrip(void **state) {
  (void)state;
  es_params p;
  es_params_default(&p);
  p.nu = 0.25;
  char path[] = "/tmp/es_h5_test_XXXXXX";
  int fd = mkstemp(path);
  close(fd);
  es_h5 *h;
  es_err err;
  assert_int_equal(es_h5_create(&h, path, "test", &p, &err), ES_OK);
  double v[3] = {1, 2, 3};
  size_t n[1] = {3};
  assert_int_equal(es_h5_write_double(h, "/v", v, 1, n, "um", &err), ES_OK);
  assert_int_equal(es_h5_attr_double(h, "/", "answer", 42, &err), ES_OK);
  assert_int_equal(es_h5_commit(h, &err), ES_OK);
  assert_int_equal(es_h5_open(&h, path, "test", &err), ES_OK);
  double *r;
  size_t dims[2];
  int rank;
  assert_int_equal(es_h5_read_double(h, "/v", &r, dims, &rank, &err), ES_OK);
  assert_int_equal(dims[0], 3);
  ES_ASSERT_ABS(r[2], 3, 0);
  free(r);
  double nu, ans;
  assert_int_equal(es_h5_read_attr_double(h, "/parameters", "nu", &nu, &err), ES_OK);
  assert_int_equal(es_h5_read_attr_double(h, "/", "answer", &ans, &err), ES_OK);
  ES_ASSERT_ABS(nu, 0.25, 0);
  ES_ASSERT_ABS(ans, 42, 0);
  es_h5_close(h);
  /* the wrong schema is refused with the producing program's name */
  assert_int_equal(es_h5_open(&h, path, "prc", &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "bin/test"));
  unlink(path);
}

/* The core names a quantity by its key; the command line shows the option.
 * Only a leading "key:" of a known key is rewritten. */
static void test_option_message(void **state) {
  (void)state;
  static const char *const cases[][2] = {
      {"tmax: 0 must be positive", "--tmax: 0 must be positive"},
      {"n: 4 phase points, need at least 8", "-n/--n: 4 phase points, need at least 8"},
      {"d_over_l: 0.5 too small", "--d-over-l: 0.5 too small"},
      {"cheb: Chebyshev degree 0 must lie in [1, 64]", "--cheb: Chebyshev degree 0 must lie in [1, 64]"},
      {"--tmax: already an option", "--tmax: already an option"},
      {"prc.h5: cannot read", "prc.h5: cannot read"},
      {"frobnicate: not a key", "frobnicate: not a key"},
      {"tmax = 3 of the input", "tmax = 3 of the input"},
      {"mu", "mu"},
      {"", ""},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char out[128];
    es_params_option_message(cases[i][0], out, sizeof out);
    assert_string_equal(out, cases[i][1]);
  }
  char small[8]; /* truncated, still terminated */
  es_params_option_message("tmax: 0 must be positive", small, sizeof small);
  assert_string_equal(small, "--tmax:");
}

ES_TEST_MAIN(NULL, NULL, test_defaults_are_the_papers, test_options_and_units,
             test_scene_and_precedence, test_bad_options, test_bad_files, test_separation,
             test_h5_roundtrip, test_repeated_and_abbreviated, test_number_spellings,
             test_file_messages, test_option_message)

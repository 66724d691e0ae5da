/* Tests of es_plot (text columns, state-map colours, reproducible PDF dates)
 * and of es_h5_open_any, the schema-free reader bin/h5cols uses. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_test.h"
#include "es_test_tmp.h"

#include "es_h5.h"
#include "es_params.h"
#include "es_plot.h"

/* A small file as a stage would write it: /a = 0.1, 1/3, -2e300 (values that
 * need all 17 digits), /b = 1, 2, 3, /c (2 elements), /m (2 x 3), /ax (2),
 * /ay (3), root attribute T0. */
static void write_sample(const char *path, const char *program) {
  es_params p;
  es_params_default(&p);
  es_h5 *h;
  double a[] = {0.1, 1.0 / 3.0, -2e300}, b[] = {1, 2, 3}, c[] = {5, 6};
  double m[] = {11, 12, 13, 21, 22, 23}, ax[] = {1, 2}, ay[] = {10, 20, 30};
  size_t n3[] = {3}, n2[] = {2}, m23[] = {2, 3};
  ES_ASSERT_OK(es_h5_create(&h, path, program, &p, &es_t_err_));
  ES_ASSERT_OK(es_h5_write_double(h, "/a", a, 1, n3, "1", &es_t_err_));
  ES_ASSERT_OK(es_h5_write_double(h, "/b", b, 1, n3, "1", &es_t_err_));
  ES_ASSERT_OK(es_h5_write_double(h, "/c", c, 1, n2, "1", &es_t_err_));
  ES_ASSERT_OK(es_h5_write_double(h, "/m", m, 2, m23, "1", &es_t_err_));
  ES_ASSERT_OK(es_h5_write_double(h, "/ax", ax, 1, n2, "1", &es_t_err_));
  ES_ASSERT_OK(es_h5_write_double(h, "/ay", ay, 1, n3, "1", &es_t_err_));
  ES_ASSERT_OK(es_h5_attr_double(h, "/", "T0", 6.5, &es_t_err_));
  ES_ASSERT_OK(es_h5_commit(h, &es_t_err_));
}

/* Runs f on a memory stream and returns the text (caller frees). */
typedef es_status (*printer)(FILE *out, es_h5 *h, es_err *err);
static size_t capture_len; /* open_memstream keeps the pointers until fclose */
static char *capture_buf;
static char *capture(es_h5 *h, printer f, es_status *s) {
  capture_buf = NULL;
  FILE *out = open_memstream(&capture_buf, &capture_len);
  assert_non_null(out);
  es_err err;
  es_err_clear(&err);
  *s = f(out, h, &err);
  fclose(out);
  return capture_buf;
}

static es_status print_ab(FILE *o, es_h5 *h, es_err *e) {
  const char *names[] = {"/a", "/b"};
  return es_plot_columns(o, h, names, 2, e);
}
static es_status print_ac(FILE *o, es_h5 *h, es_err *e) {
  const char *names[] = {"/a", "/c"};
  return es_plot_columns(o, h, names, 2, e);
}
static es_status print_missing(FILE *o, es_h5 *h, es_err *e) {
  const char *names[] = {"/a", "/nope"};
  return es_plot_columns(o, h, names, 2, e);
}
static es_status print_m(FILE *o, es_h5 *h, es_err *e) {
  const char *names[] = {"/m"};
  return es_plot_columns(o, h, names, 1, e);
}
static es_status print_grid(FILE *o, es_h5 *h, es_err *e) {
  return es_plot_grid(o, h, "/ax", "/ay", "/m", e);
}
static es_status print_grid_swapped(FILE *o, es_h5 *h, es_err *e) {
  return es_plot_grid(o, h, "/ay", "/ax", "/m", e);
}
static es_status print_attr(FILE *o, es_h5 *h, es_err *e) { return es_plot_attr(o, h, "T0", e); }

static void test_open_any(void **state) {
  (void)state;
  char f[128], junk[128];
  path_in(f, sizeof f, "s.h5");
  path_in(junk, sizeof junk, "junk.txt");
  write_sample(f, "limitcycle");
  FILE *j = fopen(junk, "w");
  fputs("not hdf5\n", j);
  fclose(j);
  es_h5 *h = NULL;
  es_err err;
  es_err_clear(&err);
  assert_int_equal(es_h5_open_any(&h, f, &err), ES_OK);
  assert_non_null(h);
  es_h5_close(h);
  /* the schema check of es_h5_open still applies */
  assert_int_equal(es_h5_open(&h, f, "prc", &err), ES_EINVAL);
  assert_null(h);
  assert_non_null(strstr(err.msg, "limitcycle"));
  assert_int_equal(es_h5_open(&h, f, "limitcycle", &err), ES_OK);
  es_h5_close(h);
  assert_int_equal(es_h5_open_any(&h, junk, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "not an HDF5 file"));
  path_in(junk, sizeof junk, "missing.h5");
  assert_int_equal(es_h5_open_any(&h, junk, &err), ES_EINVAL);
  assert_null(h);
}

static void test_columns(void **state) {
  (void)state;
  char f[128];
  path_in(f, sizeof f, "s.h5");
  write_sample(f, "gamma");
  es_h5 *h;
  es_err err;
  es_err_clear(&err);
  assert_int_equal(es_h5_open_any(&h, f, &err), ES_OK);
  es_status s;
  char *t = capture(h, print_ab, &s);
  assert_int_equal(s, ES_OK);
  assert_string_equal(t, "# /a /b\n0.10000000000000001 1\n0.33333333333333331 2\n-2.0000000000000001e+300 3\n");
  /* %.17g round-trips: the text parses back to the same doubles */
  ES_ASSERT_REL(strtod(strchr(t, '\n') + 1, NULL), 0.1, 0.0);
  free(t);
  t = capture(h, print_ac, &s);
  assert_int_equal(s, ES_EINVAL); /* lengths 3 and 2 */
  free(t);
  t = capture(h, print_missing, &s);
  assert_int_equal(s, ES_EINVAL);
  free(t);
  t = capture(h, print_m, &s);
  assert_int_equal(s, ES_EINVAL); /* 2-D is not a column */
  free(t);
  t = capture(h, print_grid, &s);
  assert_int_equal(s, ES_OK);
  assert_string_equal(t, "# /ax /ay /m\n1 10 11\n1 20 12\n1 30 13\n\n2 10 21\n2 20 22\n2 30 23\n\n");
  free(t);
  t = capture(h, print_grid_swapped, &s);
  assert_int_equal(s, ES_EINVAL); /* /m is 2 x 3, not 3 x 2 */
  free(t);
  t = capture(h, print_attr, &s);
  assert_int_equal(s, ES_OK);
  assert_string_equal(t, "6.5\n");
  free(t);
  es_h5_close(h);
}

static void test_strength_and_colours(void **state) {
  (void)state;
  ES_ASSERT_ABS(es_plot_strength(1e-2, 1e-2, 2), 1.0, 0.0);
  ES_ASSERT_ABS(es_plot_strength(1e-3, 1e-2, 2), 0.5, 4 * ES_EPS);
  ES_ASSERT_ABS(es_plot_strength(1e-4, 1e-2, 2), 0.0, 4 * ES_EPS);
  ES_ASSERT_ABS(es_plot_strength(1e-9, 1e-2, 2), 0.0, 0.0); /* clamped below */
  ES_ASSERT_ABS(es_plot_strength(5e-2, 1e-2, 2), 1.0, 0.0); /* clamped above */
  ES_ASSERT_ABS(es_plot_strength(0.0, 1e-2, 2), 0.0, 0.0);
  ES_ASSERT_ABS(es_plot_strength(NAN, 1e-2, 2), 0.0, 0.0);
  unsigned char c[3], w[3];
  es_plot_state_rgb(ES_STATE_IN_PHASE, 1e-2, 1e-2, 2, c);
  assert_true(c[2] > 150 && c[0] < 40 && c[1] < 90); /* full blue */
  es_plot_state_rgb(ES_STATE_IN_PHASE, 1e-6, 1e-2, 2, w);
  assert_true(w[0] > 200 && w[1] > 200 && w[2] > 200); /* weak: nearly white */
  assert_true(w[2] > w[0]);                             /* ... but still bluish */
  es_plot_state_rgb(ES_STATE_ANTI_PHASE, 1e-2, 1e-2, 2, c);
  assert_true(c[0] > 150 && c[1] < 40 && c[2] < 40);
  es_plot_state_rgb(ES_STATE_ANTI_PHASE, 1e-6, 1e-2, 2, w);
  assert_true(w[0] > w[2]);
  es_plot_state_rgb(ES_STATE_INTERMEDIATE, 1e-2, 1e-2, 2, c);
  assert_true(c[0] == 0 && c[1] == 0 && c[2] == 0);
  es_plot_state_rgb(7, 1e-2, 1e-2, 2, c);
  assert_true(c[0] == 160 && c[1] == 160 && c[2] == 160);
  /* lighter = weaker: every channel grows as ΔΓ falls */
  unsigned char prev[3] = {0, 0, 0};
  for (int k = 0; k <= 20; k++) {
    es_plot_state_rgb(ES_STATE_ANTI_PHASE, 1e-2 * pow(10.0, -0.1 * k), 1e-2, 2, c);
    for (int i = 0; i < 3; i++) assert_true(c[i] >= prev[i]);
    memcpy(prev, c, 3);
  }
}

static void test_source_date(void **state) {
  (void)state;
  char iso[32], pdf[32];
  es_err err;
  es_err_clear(&err);
  unsetenv("SOURCE_DATE_EPOCH");
  assert_int_equal(es_plot_source_date(iso, pdf, &err), ES_OK);
  assert_string_equal(iso, "2026-01-01T00:00:00Z");
  assert_string_equal(pdf, "D:20260101000000");
  setenv("SOURCE_DATE_EPOCH", "86399", 1);
  assert_int_equal(es_plot_source_date(iso, pdf, &err), ES_OK);
  assert_string_equal(iso, "1970-01-01T23:59:59Z");
  setenv("SOURCE_DATE_EPOCH", "12x", 1);
  assert_int_equal(es_plot_source_date(iso, pdf, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "SOURCE_DATE_EPOCH"));
  unsetenv("SOURCE_DATE_EPOCH");
}

static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  char *buf = calloc(1, 4096);
  size_t n = fread(buf, 1, 4095, f);
  buf[n] = '\0';
  fclose(f);
  return buf;
}

static void test_pdf_date(void **state) {
  (void)state;
  char f[128];
  path_in(f, sizeof f, "t.pdf");
  const char *in =
      "%PDF-1.5\n1 0 obj\n<< /Producer (cairo)\n   /CreationDate (D:20261212142741Z)\n"
      "   /ModDate (D:20261212152741+01'00')\n>>\nendobj\n/CreationDate 5 0 R\n%%EOF\n";
  write_text("t.pdf", in);
  int n = 0;
  es_err err;
  es_err_clear(&err);
  assert_int_equal(es_plot_pdf_set_date(f, "D:20260101000000", &n, &err), ES_OK);
  assert_int_equal(n, 2); /* the indirect reference is left alone */
  char *out = read_text(f);
  assert_int_equal(strlen(out), strlen(in)); /* offsets unchanged */
  assert_non_null(strstr(out, "/CreationDate (D:20260101000000Z)\n"));
  assert_non_null(strstr(out, "/ModDate (D:20260101000000+00'00')\n"));
  assert_non_null(strstr(out, "/CreationDate 5 0 R\n"));
  free(out);
  /* idempotent */
  assert_int_equal(es_plot_pdf_set_date(f, "D:20260101000000", &n, &err), ES_OK);
  write_text("t.pdf", "%PDF-1.5\nno dates here\n");
  assert_int_equal(es_plot_pdf_set_date(f, "D:20260101000000", &n, &err), ES_EFAIL);
  write_text("t.pdf", "GIF89a\n/CreationDate (D:20261212142741Z)\n");
  assert_int_equal(es_plot_pdf_set_date(f, "D:20260101000000", &n, &err), ES_EINVAL);
  out = read_text(f); /* a rejected file is not touched */
  assert_non_null(strstr(out, "D:20261212142741Z"));
  free(out);
  assert_int_equal(es_plot_pdf_set_date(f, "2026", &n, &err), ES_EINVAL);
}

/* A 2 x 3 state map: all four kinds of cell, the legend block after it. */
static void test_statemap_rgb(void **state) {
  (void)state;
  char f[128];
  path_in(f, sizeof f, "map.h5");
  es_params p;
  es_params_default(&p);
  es_h5 *h;
  double t1[] = {0, 1}, t2[] = {0, 1, 2}, dg[] = {1e-2, 1e-3, 1e-4, 5e-5, 1e-3, 1e-2};
  signed char st[] = {0, 0, 1, 2, 1, 9};
  size_t n2[] = {2}, n3[] = {3}, d23[] = {2, 3};
  ES_ASSERT_OK(es_h5_create(&h, f, "statemap", &p, &es_t_err_));
  ES_ASSERT_OK(es_h5_write_double(h, "/theta1", t1, 1, n2, "rad", &es_t_err_));
  ES_ASSERT_OK(es_h5_write_double(h, "/theta2", t2, 1, n3, "rad", &es_t_err_));
  ES_ASSERT_OK(es_h5_write_double(h, "/dGamma", dg, 2, d23, "1", &es_t_err_));
  ES_ASSERT_OK(es_h5_write_int8(h, "/state", st, 2, d23, "1", &es_t_err_));
  ES_ASSERT_OK(es_h5_commit(h, &es_t_err_));
  es_err err;
  es_err_clear(&err);
  assert_int_equal(es_h5_open(&h, f, "statemap", &err), ES_OK);
  char *buf = NULL;
  size_t n = 0;
  FILE *out = open_memstream(&buf, &n);
  /* the maximum over in-/anti-phase cells is 1e-2 (cell (1,2) is "other") */
  assert_int_equal(es_plot_statemap_rgb(out, h, 0, 2, 3, &err), ES_OK);
  fclose(out);
  es_h5_close(h);
  ES_LOG("statemap text:\n%s", buf);
  unsigned char full[3], half[3], weak[3];
  es_plot_state_rgb(0, 1e-2, 1e-2, 2, full);
  es_plot_state_rgb(0, 1e-3, 1e-2, 2, half);
  es_plot_state_rgb(1, 1e-4, 1e-2, 2, weak);
  char want[256];
  snprintf(want, sizeof want, "0 0 %d %d %d\n0 1 %d %d %d\n0 2 %d %d %d\n\n1 0 0 0 0\n", full[0],
           full[1], full[2], half[0], half[1], half[2], weak[0], weak[1], weak[2]);
  assert_non_null(strstr(buf, want));
  assert_non_null(strstr(buf, "1 2 160 160 160\n\n\n# legend"));
  assert_non_null(strstr(buf, "in-phase 2, anti-phase 2, intermediate 1, other 1"));
  /* legend: 3 rows of 3 columns from log10(1e-4) to log10(1e-2) */
  char *leg = strstr(buf, "# legend");
  assert_non_null(leg);
  int rows = 0;
  for (char *q = strchr(leg, '\n') + 1; *q; q = strchr(q, '\n') + 1)
    if (*q != '\n') rows++;
  assert_int_equal(rows, 9);
  assert_non_null(strstr(leg, "\n-4 0 "));
  assert_non_null(strstr(leg, "\n-2 2 0 0 0\n"));
  free(buf);
}

static int setup(void **state) {
  (void)state;
  return es_test_tmp_make("plot");
}

ES_TEST_MAIN(setup, es_test_tmp_teardown, test_open_any, test_columns, test_strength_and_colours,
             test_source_date, test_pdf_date, test_statemap_rgb)

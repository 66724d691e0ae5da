/* Tests of the record importers and the comparison: es_npy (.npy of every
 * supported dtype, byte order, Fortran order, versions 1.0-3.0, malformed
 * files), es_import_table (CSV/TXT delimiters, headers, comments, errors),
 * HDF5 records and our own outputs (es_import_record/ours), es_compare
 * (identical, within tolerance, scaled by a constant, wrong shape) and the
 * manifest parser. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_test.h"
#include "es_test_h5.h"
#include "es_test_tmp.h"

#include "es_h5.h"
#include "es_import.h"
#include "es_npy.h"

/* A .npy file with a hand-made header (version major, dict text) and raw
 * data bytes, the header padded to a multiple of 64 as NumPy does. */
static void write_npy_raw(const char *name, int major, const char *dict, const void *data,
                          size_t nbytes) {
  char p[256];
  path_in(p, sizeof p, name);
  FILE *f = fopen(p, "wb");
  assert_non_null(f);
  size_t pre = major == 1 ? 10 : 12, dl = strlen(dict);
  size_t hlen = dl + 1, pad = (64 - (pre + hlen) % 64) % 64;
  hlen += pad;
  unsigned char m[12] = {0x93, 'N', 'U', 'M', 'P', 'Y', (unsigned char)major, 0};
  m[8] = (unsigned char)(hlen & 0xff);
  m[9] = (unsigned char)((hlen >> 8) & 0xff);
  m[10] = (unsigned char)((hlen >> 16) & 0xff);
  m[11] = (unsigned char)((hlen >> 24) & 0xff);
  fwrite(m, 1, pre, f);
  fwrite(dict, 1, dl, f);
  for (size_t i = 0; i < pad; i++) fputc(' ', f);
  fputc('\n', f);
  fwrite(data, 1, nbytes, f);
  fclose(f);
}

static es_status read_npy(const char *name, es_array *a, es_err *err) {
  char p[256];
  path_in(p, sizeof p, name);
  return es_npy_read(p, a, err);
}

static void test_npy_round_trip(void **state) {
  (void)state;
  double v[6] = {0.1, -1.0 / 3.0, 2e300, -0.0, 5e-324, 7};
  size_t sh[2] = {2, 3};
  char p[256];
  path_in(p, sizeof p, "rt.npy");
  ES_ASSERT_OK(es_npy_write(p, v, 2, sh, &es_t_err_));
  es_array a;
  es_err err;
  es_err_clear(&err);
  assert_int_equal(es_npy_read(p, &a, &err), ES_OK);
  assert_int_equal(a.ndim, 2);
  assert_int_equal(a.shape[0], 2);
  assert_int_equal(a.shape[1], 3);
  assert_int_equal(a.n, 6);
  /* bit for bit, including -0 and the smallest subnormal */
  assert_memory_equal(a.data, v, sizeof v);
  char txt[64];
  es_array_shape_text(&a, txt, sizeof txt);
  assert_string_equal(txt, "(2, 3)");
  es_array_free(&a);
  /* header: NumPy's layout, a multiple of 64 bytes with the newline last */
  FILE *f = fopen(p, "rb");
  unsigned char h[128];
  assert_int_equal(fread(h, 1, 128, f), 128);
  fclose(f);
  size_t hl = (size_t)h[8] | ((size_t)h[9] << 8);
  assert_int_equal((10 + hl) % 64, 0);
  assert_int_equal(h[10 + hl - 1], '\n');
  /* 1-D and 0-D */
  size_t s1[1] = {3};
  ES_ASSERT_OK(es_npy_write(p, v, 1, s1, &es_t_err_));
  assert_int_equal(es_npy_read(p, &a, &err), ES_OK);
  es_array_shape_text(&a, txt, sizeof txt);
  assert_string_equal(txt, "(3,)");
  es_array_free(&a);
  ES_ASSERT_OK(es_npy_write(p, v, 0, s1, &es_t_err_));
  assert_int_equal(es_npy_read(p, &a, &err), ES_OK);
  assert_int_equal(a.ndim, 0);
  assert_int_equal(a.n, 1);
  assert_true(a.data[0] == 0.1);
  es_array_free(&a);
}

static void test_npy_dtypes(void **state) {
  (void)state;
  es_array a;
  es_err err;
  es_err_clear(&err);
  /* big-endian doubles: 1.5 = 0x3FF8000000000000, -2 = 0xC000000000000000 */
  unsigned char be[16] = {0x3f, 0xf8, 0, 0, 0, 0, 0, 0, 0xc0, 0, 0, 0, 0, 0, 0, 0};
  write_npy_raw("be.npy", 1, "{'descr': '>f8', 'fortran_order': False, 'shape': (2,), }", be, 16);
  assert_int_equal(read_npy("be.npy", &a, &err), ES_OK);
  assert_true(a.data[0] == 1.5 && a.data[1] == -2);
  es_array_free(&a);
  /* little-endian float32, int32, uint8, int64, bool, float16 */
  float f4[3] = {0.5f, -3.25f, 1e-3f};
  write_npy_raw("f4.npy", 1, "{'descr': '<f4', 'fortran_order': False, 'shape': (3,), }", f4, 12);
  assert_int_equal(read_npy("f4.npy", &a, &err), ES_OK);
  assert_true(a.data[0] == 0.5 && a.data[1] == -3.25 && a.data[2] == (double)1e-3f);
  es_array_free(&a);
  int32_t i4[2] = {-7, 2147483647};
  write_npy_raw("i4.npy", 1, "{'descr': '<i4', 'fortran_order': False, 'shape': (2,), }", i4, 8);
  assert_int_equal(read_npy("i4.npy", &a, &err), ES_OK);
  assert_true(a.data[0] == -7 && a.data[1] == 2147483647.0);
  es_array_free(&a);
  unsigned char u1[3] = {0, 200, 255};
  write_npy_raw("u1.npy", 1, "{'descr': '|u1', 'fortran_order': False, 'shape': (3,), }", u1, 3);
  assert_int_equal(read_npy("u1.npy", &a, &err), ES_OK);
  assert_true(a.data[1] == 200 && a.data[2] == 255);
  es_array_free(&a);
  int64_t i8[1] = {-((int64_t)1 << 40)};
  write_npy_raw("i8.npy", 1, "{'descr': '<i8', 'fortran_order': False, 'shape': (1,), }", i8, 8);
  assert_int_equal(read_npy("i8.npy", &a, &err), ES_OK);
  assert_true(a.data[0] == -1099511627776.0);
  es_array_free(&a);
  unsigned char b1[2] = {1, 0};
  write_npy_raw("b1.npy", 1, "{'descr': '|b1', 'fortran_order': False, 'shape': (2,), }", b1, 2);
  assert_int_equal(read_npy("b1.npy", &a, &err), ES_OK);
  assert_true(a.data[0] == 1 && a.data[1] == 0);
  es_array_free(&a);
  /* float16: 1.0 = 0x3C00, -2.5 = 0xC100, smallest subnormal 0x0001 = 2^-24 */
  uint16_t f2[3] = {0x3C00, 0xC100, 0x0001};
  write_npy_raw("f2.npy", 1, "{'descr': '<f2', 'fortran_order': False, 'shape': (3,), }", f2, 6);
  assert_int_equal(read_npy("f2.npy", &a, &err), ES_OK);
  assert_true(a.data[0] == 1.0 && a.data[1] == -2.5 && a.data[2] == ldexp(1, -24));
  es_array_free(&a);
  /* version 2.0 (4-byte header length) with double quotes as NumPy 2 may write */
  double d2[2] = {3, 4};
  write_npy_raw("v2.npy", 2, "{\"descr\": \"<f8\", \"fortran_order\": False, \"shape\": (2,), }",
                d2, 16);
  assert_int_equal(read_npy("v2.npy", &a, &err), ES_OK);
  assert_true(a.data[0] == 3 && a.data[1] == 4);
  es_array_free(&a);
}

static void test_npy_fortran(void **state) {
  (void)state;
  /* the 2 x 3 matrix [[1 2 3] [4 5 6]] stored column by column */
  double col[6] = {1, 4, 2, 5, 3, 6};
  write_npy_raw("fo.npy", 1, "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }", col, 48);
  es_array a;
  es_err err;
  es_err_clear(&err);
  assert_int_equal(read_npy("fo.npy", &a, &err), ES_OK);
  for (int i = 0; i < 6; i++) assert_true(a.data[i] == i + 1);
  es_array_free(&a);
  /* 2 x 2 x 2 in Fortran order: element (i,j,k) at i + 2j + 4k */
  double f3[8];
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      for (int k = 0; k < 2; k++) f3[i + 2 * j + 4 * k] = 100 * i + 10 * j + k;
  write_npy_raw("f3.npy", 1, "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 2, 2), }", f3, 64);
  assert_int_equal(read_npy("f3.npy", &a, &err), ES_OK);
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      for (int k = 0; k < 2; k++) assert_true(a.data[4 * i + 2 * j + k] == 100 * i + 10 * j + k);
  es_array_free(&a);
}

static void expect_npy_error(const char *name, const char *words) {
  es_array a;
  es_err err;
  es_err_clear(&err);
  assert_int_equal(read_npy(name, &a, &err), ES_EINVAL);
  if (!strstr(err.msg, words)) fail_msg("message '%s' lacks '%s'", err.msg, words);
  assert_null(a.data);
}

static void test_npy_errors(void **state) {
  (void)state;
  double d[2] = {1, 2};
  write_text("not.npy", "hello, this is text\n");
  expect_npy_error("not.npy", "not a .npy file");
  write_npy_raw("c16.npy", 1, "{'descr': '<c16', 'fortran_order': False, 'shape': (1,), }", d, 16);
  expect_npy_error("c16.npy", "dtype '<c16' is not supported");
  write_npy_raw("str.npy", 1, "{'descr': [('a', '<f8')], 'fortran_order': False, 'shape': (1,), }", d, 8);
  expect_npy_error("str.npy", "structured dtypes");
  write_npy_raw("short.npy", 1, "{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }", d, 16);
  expect_npy_error("short.npy", "truncated data");
  write_npy_raw("v9.npy", 1, "{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }", d, 16);
  char p[256];
  path_in(p, sizeof p, "v9.npy");
  FILE *f = fopen(p, "r+b");
  fseek(f, 6, SEEK_SET);
  fputc(9, f);
  fclose(f);
  expect_npy_error("v9.npy", "version 9.0");
  write_npy_raw("noshape.npy", 1, "{'descr': '<f8', 'fortran_order': False, }", d, 16);
  expect_npy_error("noshape.npy", "no 'shape'");
  expect_npy_error("missing.npy", "cannot read");
}

static es_status read_table(const char *name, const char *col, es_array *a, es_err *err) {
  char p[256];
  path_in(p, sizeof p, name);
  return es_import_table(p, col, a, err);
}

static void test_table(void **state) {
  (void)state;
  es_array a;
  es_err err;
  es_err_clear(&err);
  write_text("h.csv", "# a comment\nx,y,\"z value\"\n1,2,3\n4, 5e-1 ,nan\n\n7,8,9\n");
  assert_int_equal(read_table("h.csv", "y", &a, &err), ES_OK);
  assert_int_equal(a.n, 3);
  assert_true(a.data[0] == 2 && a.data[1] == 0.5 && a.data[2] == 8);
  es_array_free(&a);
  assert_int_equal(read_table("h.csv", "z value", &a, &err), ES_OK);
  assert_true(isnan(a.data[1]) && a.data[2] == 9);
  es_array_free(&a);
  assert_int_equal(read_table("h.csv", "1", &a, &err), ES_OK);
  assert_true(a.data[0] == 1 && a.data[2] == 7);
  es_array_free(&a);
  /* the whole table as rows x columns */
  assert_int_equal(read_table("h.csv", NULL, &a, &err), ES_OK);
  assert_int_equal(a.ndim, 2);
  assert_int_equal(a.shape[0], 3);
  assert_int_equal(a.shape[1], 3);
  assert_true(a.data[3] == 4 && a.data[8] == 9);
  es_array_free(&a);
  /* whitespace, semicolon and tab delimiters; 17-digit values exact */
  write_text("w.txt", "  0.1   -3.3333333333333331e-01\n2e300 4\n");
  assert_int_equal(read_table("w.txt", "2", &a, &err), ES_OK);
  assert_true(a.data[0] == -1.0 / 3.0 && a.data[1] == 4);
  es_array_free(&a);
  write_text("s.csv", "1;2\n3;4\n");
  assert_int_equal(read_table("s.csv", "2", &a, &err), ES_OK);
  assert_true(a.data[0] == 2 && a.data[1] == 4);
  es_array_free(&a);
  write_text("t.tsv", "a\tb\n1\t2\n");
  assert_int_equal(read_table("t.tsv", "b", &a, &err), ES_OK);
  assert_true(a.n == 1 && a.data[0] == 2);
  es_array_free(&a);
  /* errors: ragged rows, a word among numbers, a missing column */
  write_text("r.csv", "1,2\n3\n");
  assert_int_equal(read_table("r.csv", "1", &a, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "r.csv:2: 1 fields, the table has 2"));
  write_text("bad.csv", "1,2\n3,abc\n");
  assert_int_equal(read_table("bad.csv", "1", &a, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "bad.csv:2: field 2 'abc' is not a number"));
  assert_int_equal(read_table("h.csv", "w", &a, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "no column named 'w'"));
  assert_int_equal(read_table("s.csv", "3", &a, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "column 3 outside 1..2"));
  write_text("empty.csv", "# nothing\n");
  assert_int_equal(read_table("empty.csv", "1", &a, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "has no data"));
}

/* HDF5 in a record (any producer) and ours (with the schema check). */
static void test_h5_and_specs(void **state) {
  (void)state;
  /* g.h5: /Gamma = 1 2 3 4, /map a 2 x 3 map, dGamma = 0.25 */
  es_h5 *h;
  ES_ASSERT_OK(es_test_h5_small(&h, "g.h5", "gamma", "/Gamma", "/map", "dGamma", 0.25, &es_t_err_));
  ES_ASSERT_OK(es_h5_commit(h, &es_t_err_));
  es_array a;
  es_err err;
  es_err_clear(&err);
  assert_int_equal(es_import_record(dir, "g.h5#/Gamma", &a, &err), ES_OK);
  assert_true(a.n == 4 && a.data[3] == 4);
  es_array_free(&a);
  assert_int_equal(es_import_record(dir, "g.h5#/@dGamma", &a, &err), ES_OK);
  assert_true(a.n == 1 && a.data[0] == 0.25);
  es_array_free(&a);
  assert_int_equal(es_import_ours(dir, "gamma:g.h5:/map", &a, &err), ES_OK);
  assert_true(a.ndim == 2 && a.shape[1] == 3 && a.data[5] == 6);
  es_array_free(&a);
  assert_int_equal(es_import_ours(dir, "gamma:g.h5@dGamma", &a, &err), ES_OK);
  assert_true(a.data[0] == 0.25);
  es_array_free(&a);
  /* wrong producer, missing selector, unknown format */
  assert_int_equal(es_import_ours(dir, "prc:g.h5:/map", &a, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "bin/gamma"));
  assert_int_equal(es_import_record(dir, "g.h5", &a, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "name the dataset"));
  assert_int_equal(es_import_record(dir, "g.xlsx", &a, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "unknown format"));
  /* a column of a 2-D .npy */
  double m[6] = {1, 2, 3, 4, 5, 6};
  size_t d23[2] = {2, 3};
  char path[256];
  path_in(path, sizeof path, "m.npy");
  ES_ASSERT_OK(es_npy_write(path, m, 2, d23, &es_t_err_));
  assert_int_equal(es_import_record(dir, "m.npy#2", &a, &err), ES_OK);
  assert_true(a.n == 2 && a.data[0] == 2 && a.data[1] == 5);
  es_array_free(&a);
  assert_int_equal(es_import_record(dir, "m.npy#4", &a, &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "(2, 3)"));
}

static es_array arr(double *v, size_t n) {
  es_array a = {v, n, 1, {n}};
  return a;
}

static void test_compare(void **state) {
  (void)state;
  double ours[5] = {1, -2, 3e-3, 0, 5}, rec[5];
  es_array o = arr(ours, 5), r = arr(rec, 5);
  es_cmp c;
  /* identical */
  memcpy(rec, ours, sizeof rec);
  es_compare(&r, &o, 0, 0, &c);
  assert_int_equal(c.cls, ES_CMP_IDENTICAL);
  assert_true(c.max_abs == 0 && c.max_rel == 0 && !c.has_factor);
  /* within tolerance: a few ulps and a small absolute offset on the zero */
  rec[0] = nextafter(1, 2);
  rec[3] = 1e-13;
  es_compare(&r, &o, 1e-12, 1e-12, &c);
  assert_int_equal(c.cls, ES_CMP_WITHIN);
  ES_ASSERT_REL(c.max_abs, 1e-13, 1e-12);
  assert_true(isinf(c.max_rel)); /* relative to an exact zero */
  /* the same beyond a tighter tolerance: differs, 1 of 5, no factor */
  es_compare(&r, &o, 1e-12, 1e-14, &c);
  assert_int_equal(c.cls, ES_CMP_DIFFERS);
  assert_int_equal(c.nbad, 1);
  assert_false(c.has_factor);
  /* scaled by 2π: the factor is found and named */
  for (int i = 0; i < 5; i++) rec[i] = 2 * M_PI * ours[i];
  es_compare(&r, &o, 1e-9, 0, &c);
  assert_int_equal(c.cls, ES_CMP_DIFFERS);
  assert_true(c.has_factor);
  ES_ASSERT_REL(c.factor, 2 * M_PI, 4 * ES_EPS);
  assert_true(c.factor_resid < 1e-14);
  assert_non_null(c.factor_name);
  assert_string_equal(c.factor_name, "2pi");
  ES_ASSERT_REL(c.max_rel, 2 * M_PI - 1, 1e-14);
  /* scaled by 157.08 with 0.1 % noise: a near-constant factor, unnamed */
  for (int i = 0; i < 5; i++) rec[i] = 157.08 * ours[i] * (1 + 1e-3 * (i % 2 ? 1 : -1));
  es_compare(&r, &o, 1e-6, 0, &c);
  assert_true(c.has_factor);
  ES_ASSERT_REL(c.factor, 157.08, 2e-3);
  assert_null(c.factor_name);
  ES_LOG("scaled by 157.08 with 0.1%% noise: factor %.6g, residual %.2g", c.factor, c.factor_resid);
  /* genuinely different values: no factor */
  double other[5] = {1, 2, 3, 4, 5};
  es_array ot = arr(other, 5);
  es_compare(&ot, &o, 1e-6, 0, &c);
  assert_int_equal(c.cls, ES_CMP_DIFFERS);
  assert_false(c.has_factor);
  /* wrong shape: 4 against 5 elements, and 2 x 3 against 3 x 2 */
  es_array r4 = arr(rec, 4);
  es_compare(&r4, &o, 1, 1, &c);
  assert_int_equal(c.cls, ES_CMP_SHAPE);
  double m[6] = {0};
  es_array a23 = {m, 6, 2, {2, 3}}, a32 = {m, 6, 2, {3, 2}}, a16 = {m, 6, 2, {1, 6}},
           v6 = {m, 6, 1, {6}};
  es_compare(&a23, &a32, 1, 1, &c);
  assert_int_equal(c.cls, ES_CMP_SHAPE);
  /* unit dimensions do not count: (1, 6) matches (6,) */
  es_compare(&a16, &v6, 0, 0, &c);
  assert_int_equal(c.cls, ES_CMP_IDENTICAL);
  /* NaN where NaN is identical; NaN against a number differs */
  double n1[2] = {NAN, 1}, n2[2] = {NAN, 1}, n3[2] = {0, 1};
  es_array an1 = arr(n1, 2), an2 = arr(n2, 2), an3 = arr(n3, 2);
  es_compare(&an1, &an2, 0, 0, &c);
  assert_int_equal(c.cls, ES_CMP_IDENTICAL);
  es_compare(&an1, &an3, 1, 1, &c);
  assert_int_equal(c.cls, ES_CMP_DIFFERS);
}

static void test_manifest(void **state) {
  (void)state;
  write_text("m.txt", "# comment\n\n"
                      "gA  gamma_A.csv#2  gamma:gamma_A.h5:/Gamma  rtol=1e-6 atol=1e-12 overlay=gamma_A x=gamma:gamma_A.h5:/dphi  # trailing\n"
                      "map maps.npy gamma:m.h5:/state rtol=0 atol=0.5\n");
  es_zentry *e;
  int n;
  es_err err;
  es_err_clear(&err);
  char p[256];
  path_in(p, sizeof p, "m.txt");
  assert_int_equal(es_import_manifest(p, &e, &n, &err), ES_OK);
  assert_int_equal(n, 2);
  assert_string_equal(e[0].record, "gamma_A.csv#2");
  assert_string_equal(e[0].overlay, "gamma_A");
  assert_string_equal(e[0].x, "gamma:gamma_A.h5:/dphi");
  assert_true(e[0].rtol == 1e-6 && e[0].atol == 1e-12 && e[1].atol == 0.5);
  assert_int_equal(e[1].line, 4);
  free(e);
  const char *bad[][2] = {{"a b c rtol=1\n", "needs both rtol= and atol="},
                          {"a b c rtol=x atol=0\n", "rtol='x' is not a number"},
                          {"a b c rtol=1 atol=1 colour=red\n", "unknown key 'colour'"},
                          {"a b\n", "need NAME RECORD OURS"},
                          {"a b c rtol=1 atol=1\na d e rtol=1 atol=1\n", "entry 'a' given twice"}};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    write_text("bad.txt", bad[i][0]);
    path_in(p, sizeof p, "bad.txt");
    assert_int_equal(es_import_manifest(p, &e, &n, &err), ES_EINVAL);
    if (!strstr(err.msg, bad[i][1])) fail_msg("message '%s' lacks '%s'", err.msg, bad[i][1]);
    assert_null(e);
  }
}

static int setup(void **state) {
  return es_test_setup_init(state) == 0 ? es_test_tmp_make("npy") : -1;
}

ES_TEST_MAIN(setup, es_test_tmp_teardown, test_npy_round_trip, test_npy_dtypes, test_npy_fortran,
             test_npy_errors, test_table, test_h5_and_specs, test_compare, test_manifest)

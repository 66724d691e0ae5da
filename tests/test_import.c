/* Unit tests of the CSV splitter of es_import_table (RFC 4180 quoting):
 * quoted fields holding the delimiter, doubled quotes, line breaks inside
 * quotes, quoted numbers and empty fields, delimiter detection outside
 * quotes, CRLF, and the malformed cases (unclosed quote, text after a
 * closing quote, too many fields). Values are small integers or halves:
 * exact, compared with ==. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_test.h"
#include "es_test_tmp.h"

#include "es_import.h"

static int setup(void **state) {
  (void)state;
  return es_test_tmp_make("import");
}

/* Writes text to dir/name and reads its column col (NULL: the whole table). */
static es_status table(const char *name, const char *text, const char *col, es_array *a,
                       es_err *err) {
  char p[256];
  write_text(name, text);
  path_in(p, sizeof p, name);
  es_err_clear(err);
  return es_import_table(p, col, a, err);
}

/* The column has exactly the values want[0..n-1]. */
static void expect(const char *text, const char *col, const double *want, size_t n) {
  es_array a;
  es_err err;
  es_status s = table("t.csv", text, col, &a, &err);
  if (s != ES_OK) {
    print_error("column '%s' of %s: %s\n", col, text, err.msg);
    fail();
  }
  assert_int_equal(a.n, n);
  for (size_t i = 0; i < n; i++)
    if (!(a.data[i] == want[i] || (isnan(a.data[i]) && isnan(want[i])))) {
      print_error("column '%s' element %zu: %g, expected %g\n", col, i, a.data[i], want[i]);
      fail();
    }
  es_array_free(&a);
}

/* Reading fails with a message that contains msg. */
static void expect_error(const char *text, const char *msg) {
  es_array a;
  es_err err;
  assert_int_equal(table("e.csv", text, "1", &a, &err), ES_EINVAL);
  if (!strstr(err.msg, msg)) {
    print_error("message '%s' lacks '%s'\n", err.msg, msg);
    fail();
  }
}

static void test_quoted_delimiter(void **state) {
  (void)state;
  const double one3[] = {1, 3}, two4[] = {2, 4};
  /* a header name with the delimiter in it */
  expect("\"a,b\",c\n1,2\n3,4\n", "a,b", one3, 2);
  expect("\"a,b\",c\n1,2\n3,4\n", "c", two4, 2);
  /* the delimiter is detected outside quotes: ';' here, not the ',' */
  expect("\"x,y\";z\n1;2\n3;4\n", "x,y", one3, 2);
  expect("\"x,y\";z\n1;2\n3;4\n", "2", two4, 2);
  /* a quoted tab in a tab-separated table */
  expect("\"p\tq\"\tr\n1\t2\n3\t4\n", "p\tq", one3, 2);
}

static void test_doubled_quotes(void **state) {
  (void)state;
  const double w[] = {5};
  expect("\"say \"\"x\"\"\",y\n5,6\n", "say \"x\"", w, 1);
  expect("\"\"\"\",y\n5,6\n", "\"", w, 1); /* a field that is one quote */
  expect("a,\"b \"\"c\"\", d\"\n5,6\n", "b \"c\", d", (const double[]){6}, 1);
}

static void test_quoted_values(void **state) {
  (void)state;
  const double w[] = {1.5, 0.5}, e[] = {NAN, 2};
  /* quoted numbers are numbers, so the first line is data, not a header */
  expect("\"1.5\",\"2\"\n\" 0.5 \",3\n", "1", w, 2);
  /* an empty quoted field is an empty field: NaN */
  expect("a,b\n\"\",1\n2,3\n", "a", e, 2);
  /* blanks around the quotes and CRLF line ends */
  expect(" \"a\" , \"b\" \r\n1,2\r\n0.5 , 3\r\n", "a", (const double[]){1, 0.5}, 2);
  /* single quotes around an unquoted field are dropped (hand-made tables) */
  expect("'a',b\n1,2\n", "a", (const double[]){1}, 1);
  /* a decimal comma inside quotes stays one field, and is not a number */
  expect_error("a;b\n1;\"2,5\"\n", "e.csv:2: field 2 '2,5' is not a number");
}

static void test_line_breaks(void **state) {
  (void)state;
  const double w[] = {1, 3};
  expect("\"two\nlines\",b\n1,2\n3,4\n", "two\nlines", w, 2);
  /* one column: no delimiter, the quotes make it CSV, not blank-separated */
  expect("\"two words\nand a line\"\n1\n3\n", "two words\nand a line", w, 2);
  /* line numbers after a record of two lines count both */
  expect_error("\"two\nlines\",b\n1,2\n3\n", "e.csv:4: 1 fields, the table has 2");
  /* the whole table keeps its shape */
  es_array a;
  es_err err;
  assert_int_equal(table("m.csv", "\"x\ny\",\"z\"\n1,2\n3,4\n5,6\n", NULL, &a, &err), ES_OK);
  assert_int_equal(a.ndim, 2);
  assert_int_equal(a.shape[0], 3);
  assert_int_equal(a.shape[1], 2);
  assert_true(a.data[5] == 6);
  es_array_free(&a);
}

static void test_malformed(void **state) {
  (void)state;
  expect_error("\"a,b\n1,2\n", "e.csv:1: a quoted field is not closed by the end of the file");
  expect_error("x,y\n\"1\"2,3\n", "e.csv:2: text between the closing quote of a field and the delimiter");
  /* more fields than the splitter holds (1024) */
  size_t len = 2 * 1100 + 2;
  char *wide = malloc(len);
  assert_non_null(wide);
  size_t k = 0;
  for (int i = 0; i < 1100; i++) {
    wide[k++] = '1';
    wide[k++] = i < 1099 ? ',' : '\n';
  }
  wide[k] = 0;
  expect_error(wide, "e.csv:1: more than 1024 fields");
  free(wide);
}

ES_TEST_MAIN(setup, es_test_tmp_teardown, test_quoted_delimiter, test_doubled_quotes, test_quoted_values,
             test_line_breaks, test_malformed)

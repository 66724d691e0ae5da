/* Schema versioning of the HDF5 files: es_h5_open refuses a file of another
 * schema version or of another stage, and says which program writes the
 * right file.
 *   test_h5_schema                          the unit tests
 *   test_h5_schema --write PATH PROG VER    writes a minimal file of schema
 *       PROG whose root attribute schema_version is VER (for
 *       tests/e2e_bad_input.sh: a file "from a newer build") */
#include "es_test.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_h5.h"
#include "es_params.h"

/* es_h5_create records schema_version = ES_H5_SCHEMA_VERSION; overwriting
 * the attribute before the commit gives a file as another build would. */
static es_status write_file(const char *path, const char *prog, long version, es_err *err) {
  es_params p;
  es_params_default(&p);
  es_h5 *h = NULL;
  es_status s = es_h5_create(&h, path, prog, &p, err);
  if (s != ES_OK) return s;
  double x[8] = {0};
  size_t n = 8;
  s = es_h5_write_double(h, "/phase", x, 1, &n, "rad", err);
  if (s == ES_OK) s = es_h5_attr_int(h, "/", "schema_version", version, err);
  if (s == ES_OK) return es_h5_commit(h, err);
  es_h5_discard(h);
  return s;
}

static char dir[64];

static const char *path_in_dir(const char *name) {
  static char buf[128];
  snprintf(buf, sizeof buf, "%s/%s", dir, name);
  return buf;
}

/* Opens path as schema; returns the status and leaves the message in err. */
static es_status try_open(const char *path, const char *schema, es_err *err) {
  es_h5 *h = NULL;
  es_err_clear(err);
  es_status s = es_h5_open(&h, path, schema, err);
  if (s == ES_OK) es_h5_close(h);
  ES_LOG("open %s as %s: %s", path, schema, s == ES_OK ? "ok" : err->msg);
  return s;
}

static void test_current_version_opens(void **state) {
  (void)state;
  es_err err;
  es_err_clear(&err);
  const char *path = path_in_dir("current.h5");
  assert_int_equal(write_file(path, "prc", ES_H5_SCHEMA_VERSION, &err), ES_OK);
  assert_int_equal(try_open(path, "prc", &err), ES_OK);
}

static void test_newer_version_is_refused_naming_the_program(void **state) {
  (void)state;
  es_err err;
  es_err_clear(&err);
  const char *path = path_in_dir("newer.h5");
  assert_int_equal(write_file(path, "prc", ES_H5_SCHEMA_VERSION + 1, &err), ES_OK);
  assert_int_equal(try_open(path, "prc", &err), ES_EINVAL);
  char want[64];
  snprintf(want, sizeof want, "schema version %d", ES_H5_SCHEMA_VERSION + 1);
  assert_non_null(strstr(err.msg, want));
  assert_non_null(strstr(err.msg, "bin/prc"));
  assert_non_null(strstr(err.msg, path));
}

static void test_older_version_is_refused(void **state) {
  (void)state;
  es_err err;
  es_err_clear(&err);
  const char *path = path_in_dir("older.h5");
  assert_int_equal(write_file(path, "limitcycle", ES_H5_SCHEMA_VERSION - 1, &err), ES_OK);
  assert_int_equal(try_open(path, "limitcycle", &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "schema version"));
  assert_non_null(strstr(err.msg, "bin/limitcycle"));
}

static void test_other_stage_is_refused_naming_both(void **state) {
  (void)state;
  es_err err;
  es_err_clear(&err);
  const char *path = path_in_dir("greens.h5");
  assert_int_equal(write_file(path, "greens", ES_H5_SCHEMA_VERSION, &err), ES_OK);
  assert_int_equal(try_open(path, "prc", &err), ES_EINVAL);
  /* who wrote it and who would write the right one */
  assert_non_null(strstr(err.msg, "bin/greens"));
  assert_non_null(strstr(err.msg, "bin/prc"));
}

static void test_not_hdf5_and_missing_are_refused(void **state) {
  (void)state;
  es_err err;
  const char *path = path_in_dir("text.h5");
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs("T0 = 6.66\n", f);
  fclose(f);
  assert_int_equal(try_open(path, "prc", &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "not an HDF5 file"));
  assert_int_equal(try_open(path_in_dir("none.h5"), "prc", &err), ES_EINVAL);
  assert_non_null(strstr(err.msg, "none.h5"));
}

static int setup(void **state) {
  (void)state;
  strcpy(dir, "/tmp/es_h5_schema_XXXXXX");
  return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  const char *names[] = {"current.h5", "newer.h5", "older.h5", "greens.h5", "text.h5"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) unlink(path_in_dir(names[i]));
  return rmdir(dir);
}

int main(int argc, char **argv) {
  if (argc == 5 && !strcmp(argv[1], "--write")) {
    es_err err;
    es_err_clear(&err);
    if (write_file(argv[2], argv[3], strtol(argv[4], NULL, 10), &err) != ES_OK) {
      fprintf(stderr, "test_h5_schema: %s\n", err.msg);
      return 1;
    }
    return 0;
  }
  ES_TEST_GROUP(test_current_version_opens, test_newer_version_is_refused_naming_the_program,
                test_older_version_is_refused, test_other_stage_is_refused_naming_both,
                test_not_hdf5_and_missing_are_refused);
  return cmocka_run_group_tests(tests, setup, teardown);
}

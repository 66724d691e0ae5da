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

/* A file written as prog with schema_version = ES_H5_SCHEMA_VERSION + dv,
 * opened as schema: the status, and what a refusal's message names: every
 * one of words, and with names_version and names_path also "schema version
 * V" (the version written) and the path. */
typedef struct {
  const char *file, *prog;
  int dv;
  const char *schema;
  es_status want;
  const char *words[3];
  int names_version, names_path;
} schema_case;

static const schema_case cases[] = {
    {"current.h5", "prc", 0, "prc", ES_OK, {NULL}, 0, 0},
    {"newer.h5", "prc", 1, "prc", ES_EINVAL, {"bin/prc"}, 1, 1},
    {"older.h5", "limitcycle", -1, "limitcycle", ES_EINVAL, {"schema version", "bin/limitcycle"}, 0, 0},
    /* who wrote it and who would write the right one */
    {"greens.h5", "greens", 0, "prc", ES_EINVAL, {"bin/greens", "bin/prc"}, 0, 0},
};

static void test_schema_case(void **state) {
  const schema_case *c = *state;
  es_err err;
  es_err_clear(&err);
  const char *path = path_in_dir(c->file);
  long version = ES_H5_SCHEMA_VERSION + c->dv;
  assert_int_equal(write_file(path, c->prog, version, &err), ES_OK);
  assert_int_equal(try_open(path, c->schema, &err), c->want);
  for (int i = 0; i < 3 && c->words[i]; i++) assert_non_null(strstr(err.msg, c->words[i]));
  if (c->names_version) {
    char want[64];
    snprintf(want, sizeof want, "schema version %ld", version);
    assert_non_null(strstr(err.msg, want));
  }
  if (c->names_path) assert_non_null(strstr(err.msg, path));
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
  const struct CMUnitTest tests[] = {
      ES_TEST_CASE(test_current_version_opens, test_schema_case, &cases[0]),
      ES_TEST_CASE(test_newer_version_is_refused_naming_the_program, test_schema_case, &cases[1]),
      ES_TEST_CASE(test_older_version_is_refused, test_schema_case, &cases[2]),
      ES_TEST_CASE(test_other_stage_is_refused_naming_both, test_schema_case, &cases[3]),
      cmocka_unit_test(test_not_hdf5_and_missing_are_refused),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}

/* Schema versioning of the HDF5 files: es_h5_open refuses a file of another
 * schema version or of another stage, and says which program writes the
 * right file.
 *   test_h5_schema                          the unit tests
 *   test_h5_schema --write PATH PROG VER    writes a minimal file of schema
 *       PROG whose root attribute schema_version is VER (for
 *       tests/e2e_bad_input.sh: a file "from a newer build")
 *   test_h5_schema --write-hostile PATH KIND TARGET [SCHEMA]
 *       writes a file whose dataset /x points into TARGET (KIND external:
 *       HDF5 external raw-data storage, TARGET any file; elink: an external
 *       link to TARGET's /phase; vds: a virtual dataset mapped from it),
 *       with the root attributes of SCHEMA's output if given: the files the
 *       readers must refuse rather than follow */
#include "es_test.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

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

/* /x of path points into target (see the header); 0 on success. */
static int write_hostile(const char *path, const char *kind, const char *target,
                         const char *schema) {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  /* checksummed metadata, as es_h5_create writes (VDS needs the 1.10 format) */
  H5Pset_libver_bounds(fapl, strcmp(kind, "vds") ? H5F_LIBVER_V18 : H5F_LIBVER_LATEST,
                       H5F_LIBVER_LATEST);
  hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (f < 0) return 1;
  int bad = 0;
  hsize_t n = 8;
  if (schema) {
    hid_t sp = H5Screate(H5S_SCALAR), t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, strlen(schema));
    hid_t a = H5Acreate2(f, "schema", t, sp, H5P_DEFAULT, H5P_DEFAULT);
    bad |= a < 0 || H5Awrite(a, t, schema) < 0;
    H5Aclose(a);
    long v = ES_H5_SCHEMA_VERSION;
    a = H5Acreate2(f, "schema_version", H5T_NATIVE_LONG, sp, H5P_DEFAULT, H5P_DEFAULT);
    bad |= a < 0 || H5Awrite(a, H5T_NATIVE_LONG, &v) < 0;
    H5Aclose(a);
    H5Tclose(t);
    H5Sclose(sp);
  }
  hid_t space = H5Screate_simple(1, &n, NULL), dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (!strcmp(kind, "external")) {
    bad |= H5Pset_external(dcpl, target, 0, (hsize_t)(n * sizeof(double))) < 0;
    hid_t ds = H5Dcreate2(f, "/x", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    bad |= ds < 0;
    H5Dclose(ds);
  } else if (!strcmp(kind, "elink")) {
    bad |= H5Lcreate_external(target, "/phase", f, "/x", H5P_DEFAULT, H5P_DEFAULT) < 0;
  } else if (!strcmp(kind, "vds")) {
    hid_t src = H5Screate_simple(1, &n, NULL);
    bad |= H5Pset_virtual(dcpl, space, target, "/phase", src) < 0;
    hid_t ds = H5Dcreate2(f, "/x", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    bad |= ds < 0;
    H5Dclose(ds);
    H5Sclose(src);
  } else {
    bad = 1;
  }
  H5Pclose(dcpl);
  H5Sclose(space);
  return H5Fclose(f) < 0 || bad;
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

/* A file pointing into another file is opened, but /x is not read, and the
 * message says why. */
typedef struct {
  const char *kind, *word;
} hostile_case;
static const hostile_case hostile[] = {
    {"external", "external storage"},
    {"elink", "external link"},
    {"vds", "virtual dataset"},
};

static void test_hostile_case(void **state) {
  const hostile_case *c = *state;
  es_err err;
  es_err_clear(&err);
  char target[128], path[128];
  snprintf(target, sizeof target, "%s", path_in_dir("target.h5"));
  snprintf(path, sizeof path, "%s/%s.h5", dir, c->kind);
  assert_int_equal(write_file(target, "limitcycle", ES_H5_SCHEMA_VERSION, &err), ES_OK);
  assert_int_equal(write_hostile(path, c->kind, target, "prc"), 0);
  es_h5 *h = NULL;
  assert_int_equal(es_h5_open(&h, path, "prc", &err), ES_OK);
  double *v = NULL;
  size_t dims[2];
  es_status s = es_h5_read_double(h, "/x", &v, dims, NULL, &err);
  ES_LOG("%s: %s", c->kind, s == ES_OK ? "read" : err.msg);
  assert_int_equal(s, ES_EINVAL);
  assert_null(v);
  assert_non_null(strstr(err.msg, c->word));
  assert_non_null(strstr(err.msg, "/x"));
  if (!strcmp(c->kind, "elink")) { /* attributes are not read through the link either */
    double a;
    es_err_clear(&err);
    assert_int_equal(es_h5_read_attr_double(h, "/x", "T0", &a, &err), ES_EINVAL);
    assert_non_null(strstr(err.msg, "external link"));
  }
  es_h5_close(h);
  unlink(path);
  unlink(target);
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
  if ((argc == 5 || argc == 6) && !strcmp(argv[1], "--write-hostile")) {
    if (write_hostile(argv[2], argv[3], argv[4], argc == 6 ? argv[5] : NULL) == 0) return 0;
    fprintf(stderr, "test_h5_schema: cannot write '%s'\n", argv[2]);
    return 1;
  }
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
      ES_TEST_CASE(test_external_storage_is_not_read, test_hostile_case, &hostile[0]),
      ES_TEST_CASE(test_external_link_is_not_followed, test_hostile_case, &hostile[1]),
      ES_TEST_CASE(test_virtual_dataset_is_not_read, test_hostile_case, &hostile[2]),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}

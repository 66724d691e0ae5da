/* The checks es_store makes of a cycle and Z it reads: the cycle must solve
 * its ODE and close on itself (one grid step from every node lands on the
 * next), x_max must be the maximum of the data, Z must satisfy
 * Z·dq0/dτ = Ω0. An edited file is refused with ES_EFAIL (exit status 1)
 * naming the check and the file.
 *   test_store_checks                         the unit tests
 *   test_store_checks --edit IN OUT x|z       writes a copy of the bin/prc
 *       output IN with x[5] set to 30 (x) or Z scaled by 1e6 (z), for
 *       tests/e2e_trust.sh */
#include "es_test.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_h5.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_store.h"

#include "es_test_lc.h"

/* Writes lc and z as bin/prc would (no checks on writing). */
static es_status write_prc(const char *path, const es_limitcycle *lc, const es_prc *z,
                           es_err *err) {
  es_params p;
  es_params_default(&p);
  es_h5 *h = NULL;
  es_status s = es_h5_create(&h, path, "prc", &p, err);
  if (s != ES_OK) return s;
  s = es_store_write_prc(h, lc, z, "adjoint", err);
  if (s == ES_OK) return es_h5_commit(h, err);
  es_h5_discard(h);
  return s;
}

/* The edits: 'x' sets x[5] = 30 (above x_max), 'i' moves x[5] by 1e-6 of
 * the amplitude (below x_max: only the ODE check sees it), 'z' scales Z by
 * 1e6. */
static void edit(es_limitcycle *lc, es_prc *z, char what) {
  if (what == 'x') lc->x[5] = 30;
  if (what == 'i') lc->x[5] -= 1e-6 * lc->x_max;
  if (what == 'z')
    for (int k = 0; k < z->n; k++) z->Zx[k] *= 1e6, z->Zy[k] *= 1e6;
}

static char dir[64];

static es_status read_edited(char what, es_err *err) {
  es_limitcycle lc = es_test_cycle(1.0, 64, 1e-12), back;
  es_prc z = es_test_adjoint(&lc, 1e-12), zb;
  es_err_clear(err);
  edit(&lc, &z, what);
  char path[128];
  snprintf(path, sizeof path, "%s/edited_%c.h5", dir, what);
  assert_int_equal(write_prc(path, &lc, &z, err), ES_OK);
  es_status s = es_store_read_prc(path, 1e-12, &back, &zb, err);
  ES_LOG("edit %c: %s", what, s == ES_OK ? "accepted" : err->msg);
  if (s == ES_OK) {
    es_limitcycle_free(&back);
    es_prc_free(&zb);
  } else {
    assert_non_null(strstr(err->msg, path));
  }
  unlink(path);
  es_limitcycle_free(&lc);
  es_prc_free(&z);
  return s;
}

/* The edits and what reading the edited file gives: ES_OK for none, else
 * ES_EFAIL with a message naming the check that failed. */
typedef struct {
  char what;
  es_status want;
  const char *check;
} edit_case;

static const edit_case edits[] = {
    {'-', ES_OK, NULL},
    {'x', ES_EFAIL, "x_max"},
    {'i', ES_EFAIL, "ODE"},
    {'z', ES_EFAIL, "normalisation"},
};

static void test_edit(void **state) {
  const edit_case *c = *state;
  es_err err;
  assert_int_equal(read_edited(c->what, &err), c->want);
  if (c->check) assert_non_null(strstr(err.msg, c->check));
}

static int setup(void **state) {
  (void)state;
  snprintf(dir, sizeof dir, "/tmp/es_store_checks.XXXXXX");
  return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  return rmdir(dir);
}

int main(int argc, char **argv) {
  if (argc == 5 && !strcmp(argv[1], "--edit")) {
    es_err err;
    es_err_clear(&err);
    es_limitcycle lc;
    es_prc z;
    es_status s = es_store_read_prc(argv[2], 1e-12, &lc, &z, &err);
    if (s == ES_OK) {
      edit(&lc, &z, argv[4][0]);
      s = write_prc(argv[3], &lc, &z, &err);
      es_limitcycle_free(&lc);
      es_prc_free(&z);
    }
    if (s != ES_OK) fprintf(stderr, "test_store_checks: %s\n", err.msg);
    return s == ES_OK ? 0 : 1;
  }
  const struct CMUnitTest tests[] = {
      ES_TEST_CASE(test_clean_file_is_read, test_edit, &edits[0]),
      ES_TEST_CASE(test_x_above_x_max_is_refused, test_edit, &edits[1]),
      ES_TEST_CASE(test_interior_edit_fails_the_ode_check, test_edit, &edits[2]),
      ES_TEST_CASE(test_scaled_z_fails_the_normalisation, test_edit, &edits[3]),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}

/* Replays the inputs that `make fuzz` found crashing (tests/fuzz/regressions/)
 * and the parameter-file seeds through the fuzz targets' own code, compiled
 * normally (no libFuzzer). Each must come back with a status and, when it is
 * refused, an error message; under `make check-asan` the sanitizers watch
 * the same paths. */
#include "es_test.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define ES_FUZZ_NO_MAIN
#include "fuzz/fuzz_h5.c"
#include "fuzz/fuzz_h5content.c"
#include "fuzz/fuzz_params.c"

typedef int (*one_fn)(const uint8_t *, size_t, es_status *, char *, size_t);

static unsigned char *slurp(const char *path, size_t *n) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long len = ftell(f);
  fseek(f, 0, SEEK_SET);
  unsigned char *buf = malloc((size_t)len + 1);
  assert_non_null(buf);
  assert_int_equal(fread(buf, 1, (size_t)len, f), (size_t)len);
  fclose(f);
  *n = (size_t)len;
  return buf;
}

/* Runs every file of dir; counts the refused ones. Returns the file count. */
static int replay(const char *dir, one_fn one, int *refused) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  struct dirent *e;
  int count = 0;
  while ((e = readdir(d))) {
    if (e->d_name[0] == '.') continue;
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    size_t n;
    unsigned char *buf = slurp(path, &n);
    es_status s = ES_EFAIL;
    char msg[ES_ERR_LEN] = "";
    assert_int_equal(one(buf, n, &s, msg, sizeof msg), 0);
    if (s != ES_OK) {
      if (!msg[0]) fail_msg("%s: refused without a message", path);
      /* damaged input is the user's: exit status 2, not a runtime failure
       * (fuzz_h5content's own writer may refuse an edit: not a reader case);
       * a well-formed file whose numbers fail a consistency check of the
       * cycle or Z (ODE, periodicity, normalisation) is exit status 1 */
      int consistency = s == ES_EFAIL && strstr(msg, "check of") != NULL;
      if (s != ES_EINVAL && !consistency && strncmp(msg, "cannot write", 12))
        fail_msg("%s: status %d, expected ES_EINVAL: %s", path, s, msg);
      (*refused)++;
    }
    ES_LOG("%s: %s", e->d_name, s == ES_OK ? "accepted" : msg);
    free(buf);
    count++;
  }
  closedir(d);
  return count;
}

static void test_h5_regressions_are_refused(void **state) {
  (void)state;
  int refused = 0;
  int n = replay("tests/fuzz/regressions/h5", es_fuzz_h5_one, &refused);
  assert_true(n >= 1);
  /* every stored input is a damaged file */
  assert_int_equal(refused, n);
}

/* Edits of a good prc file: the stored crashes (none so far) and the corpus
 * of a 10-minute run, each accepted or refused with a message. */
static void test_h5content_regressions_and_corpus(void **state) {
  (void)state;
  int refused = 0;
  int n = replay("tests/fuzz/regressions/h5content", es_fuzz_h5content_one, &refused);
  int m = replay("tests/fuzz/seeds/h5content", es_fuzz_h5content_one, &refused);
  ES_LOG("%d regression inputs, %d corpus inputs, %d refused", n, m, refused);
  assert_true(m >= 10);
  /* the corpus covers both outcomes */
  assert_true(refused >= 1);
  assert_true(refused < n + m);
}

static void test_params_regressions_and_seeds(void **state) {
  (void)state;
  int refused = 0;
  int n = replay("tests/fuzz/regressions/params", es_fuzz_params_one, &refused);
  int m = replay("tests/fuzz/seeds/params", es_fuzz_params_one, &refused);
  assert_true(m >= 1);
  /* the seeds "dup" and "nan" are refused, the others accepted */
  ES_LOG("%d regression inputs, %d seeds, %d refused", n, m, refused);
  assert_true(refused >= 2);
  assert_true(refused < n + m);
}

int main(void) {
  ES_TEST_GROUP(test_h5_regressions_are_refused, test_h5content_regressions_and_corpus,
                test_params_regressions_and_seeds);
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  if (es_fuzz_h5_tmp[0]) unlink(es_fuzz_h5_tmp);
  if (es_fuzz_content_tmp[0]) unlink(es_fuzz_content_tmp);
  if (es_fuzz_params_tmp[0]) unlink(es_fuzz_params_tmp);
  return rc;
}

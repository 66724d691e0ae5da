/* The fixture of the tests that write files: a temporary directory `dir`,
 * made by the group setup (es_test_tmp_make) and removed with everything in
 * it by the group teardown (es_test_tmp_remove), and helpers that name and
 * write files in it. */
#ifndef ES_TEST_TMP_H
#define ES_TEST_TMP_H

#include <stdlib.h>
#include <unistd.h>

#include "es_test.h"

static char dir[64];

/* Makes dir = /tmp/es_test_<tag>.XXXXXX; returns 0, or -1 (a group setup's
 * failure) if it cannot. */
static inline int es_test_tmp_make(const char *tag) {
  snprintf(dir, sizeof dir, "/tmp/es_test_%s.XXXXXX", tag);
  return mkdtemp(dir) ? 0 : -1;
}

/* Removes dir and its contents; returns 0, or -1 if rm fails. */
static inline int es_test_tmp_remove(void) {
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  return system(cmd) == 0 ? 0 : -1;
}

/* A group teardown that only removes dir. */
static inline int es_test_tmp_teardown(void **state) {
  (void)state;
  return es_test_tmp_remove();
}

/* buf (n bytes) = dir/name. */
static inline void path_in(char *buf, size_t n, const char *name) {
  snprintf(buf, n, "%s/%s", dir, name);
}

/* Writes text to dir/name; fails the test if the file cannot be opened. */
static inline void write_text(const char *name, const char *text) {
  char p[256];
  path_in(p, sizeof p, name);
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

#endif

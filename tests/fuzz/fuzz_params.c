/* libFuzzer target: the parameter-file parser and the option setter.
 * The input is written to a temporary file and read with --params (the whole
 * es_params_parse_cli path: lines, comments, keys, duplicates, scene and
 * d/d-over-l resolution, validation); its first line is also split at the
 * first '=' or blank and fed to es_params_set as key and value. Shared with
 * tests/test_fuzz_regressions.c, which replays stored inputs without
 * libFuzzer. */
#include <string.h>

#include "es_fuzz.h"
#include "es_params.h"

/* Every option a stage can take, so no "not used" note is printed. */
static const char *const es_fuzz_all_opts[] = {
    "x1", "x2", "coupling-scale", "scene", "n", "cheb", "far-switch", "rtol", "dt", "tmax",
    "dphi0", "method", "n-theta1", "n-theta2", "d-min", "d-max", "n-d", "at", "input", NULL};
static const es_stage es_fuzz_stage = {.prog = "fuzz", .purpose = "fuzz target",
                                       .options = es_fuzz_all_opts, .default_method = "rk4",
                                       .methods = "rk4|adaptive"};

/* The temporary file the input is written to (one per process). */
static char es_fuzz_params_tmp[80];

/* Returns 0; *status receives the parser's status, msg its message. */
static int es_fuzz_params_one(const uint8_t *data, size_t size, es_status *status,
                              char *msg, size_t msglen) {
  char *path = es_fuzz_params_tmp;
  es_fuzz_write_input(es_fuzz_params_tmp, "es_fuzz_params", "", 0, data, size);

  es_params p;
  es_err err;
  es_err_clear(&err);
  int done = 0;
  char *argv[] = {"fuzz", "-q", "--params", path, NULL};
  es_status s = es_params_parse_cli(&p, &es_fuzz_stage, 4, argv, &done, &err);
  if (s == ES_OK) {
    /* exercise the consumers of a parsed struct */
    es_err e2;
    es_err_clear(&e2);
    (void)es_params_check_separation(&p, p.theta1, p.theta2, p.d, &e2);
    FILE *null = fopen("/dev/null", "w");
    if (null) {
      es_params_print(null, &p);
      fclose(null);
    }
  }
  if (status) *status = s;
  if (msg) snprintf(msg, msglen, "%s", s == ES_OK ? "" : err.msg);

  /* first line as key and value for es_params_set */
  char line[512];
  size_t n = size < sizeof line - 1 ? size : sizeof line - 1;
  memcpy(line, data, n);
  line[n] = '\0';
  char *nl = strchr(line, '\n');
  if (nl) *nl = '\0';
  char *sep = strpbrk(line, "= \t");
  const char *value = NULL;
  if (sep) {
    *sep = '\0';
    value = sep + 1;
  }
  es_params q;
  es_params_default(&q);
  es_err_clear(&err);
  if (es_params_set(&q, line, value, &err) == ES_OK) {
    es_err_clear(&err);
    (void)es_params_validate(&q, &err);
  }
  return 0;
}

#ifndef ES_FUZZ_NO_MAIN
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  return es_fuzz_params_one(data, size, NULL, NULL, 0);
}
#endif

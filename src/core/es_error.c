#include "es_error.h"

#include <gsl/gsl_errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

es_status es_err_set(es_err *err, es_status status, const char *func,
                     const char *fmt, ...) {
  if (!err) return status;
  err->status = status;
  err->premise = ES_PREMISE_NONE;
  snprintf(err->trace, sizeof err->trace, "%s", func);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->msg, sizeof err->msg, fmt, ap);
  va_end(ap);
  return status;
}

es_status es_err_premise(es_err *err, es_premise premise, const char *func, const char *fmt,
                         ...) {
  if (!err) return ES_EPREMISE;
  err->status = ES_EPREMISE;
  err->premise = premise;
  snprintf(err->trace, sizeof err->trace, "%s", func);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->msg, sizeof err->msg, fmt, ap);
  va_end(ap);
  return ES_EPREMISE;
}

es_status es_err_as_premise(es_err *err, es_premise premise) {
  if (!err) return ES_EFAIL;
  err->status = ES_EPREMISE;
  err->premise = premise;
  return ES_EPREMISE;
}

const char *es_err_premise_name(es_premise premise) {
  static const char *const name[ES_PREMISE_COUNT] = {
      "none", "weak-coupling", "overlap", "poles-cross", "singular-M", "breakdown"};
  return premise >= 0 && premise < ES_PREMISE_COUNT ? name[premise] : "unknown";
}

/* buf = head + sep + buf, truncated to size (the tail is what is lost). */
static void prepend(char *buf, size_t size, const char *head, const char *sep) {
  char tmp[ES_ERR_LEN];
  snprintf(tmp, sizeof tmp, "%s%s%s", head, sep, buf);
  snprintf(buf, size, "%s", tmp);
}

es_status es_err_chain(es_err *err, const char *func) {
  if (!err) return ES_EFAIL;
  prepend(err->trace, sizeof err->trace, func, " < ");
  return err->status;
}

es_status es_err_context(es_err *err, const char *context) {
  if (!err) return ES_EFAIL;
  prepend(err->msg, sizeof err->msg, context, ": ");
  return err->status;
}

void es_err_keep_first(es_status status, const es_err *e, es_status *shared, es_err *first) {
  if (status == ES_OK) return;
#pragma omp critical
  if (*shared == ES_OK) {
    *shared = status;
    *first = *e;
  }
}

void es_err_clear(es_err *err) {
  if (!err) return;
  err->status = ES_OK;
  err->premise = ES_PREMISE_NONE;
  err->msg[0] = '\0';
  err->trace[0] = '\0';
}

es_status es_err_status(const es_err *err) {
  return err && err->status != ES_OK ? err->status : ES_EFAIL;
}

int es_err_exit_code(es_status status) {
  switch (status) {
    case ES_OK: return 0;
    case ES_EINVAL: return ES_EXIT_INPUT;
    case ES_EPREMISE: return ES_EXIT_PREMISE;
    default: return ES_EXIT_RUNTIME;
  }
}

es_status es_err_gsl(es_err *err, int gsl_status, const char *func,
                     const char *what) {
  if (gsl_status == GSL_SUCCESS) return ES_OK;
  return es_err_set(err, ES_EFAIL, func, "%s: GSL error %d (%s)", what,
                    gsl_status, gsl_strerror(gsl_status));
}

/* volatile keeps the compiler from folding the test at compile time. */
static volatile double fma_probe_a = 1.0 + 0x1p-30;
static volatile double fma_probe_c = -(1.0 + 0x1p-29);

es_status es_init(es_err *err) {
  gsl_set_error_handler_off();
  double a = fma_probe_a, c = fma_probe_c;
  /* a*a = 1 + 2^-29 + 2^-60: rounding drops 2^-60, so the unfused result is
   * exactly 0; a fused multiply-add would give 2^-60. */
  double r = a * a + c;
  if (r != 0.0)
    return es_err_set(err, ES_EFAIL, "es_init",
                      "floating-point contraction (FMA) is active; build with "
                      "-ffp-contract=off for reproducible results");
  return ES_OK;
}

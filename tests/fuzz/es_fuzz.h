/* What the fuzz targets share: the per-process temporary file the input is
 * written to, and the stages' reading of a cycle file (es_stage_prepare_cycle
 * as gamma, dns, statemap and decay do; es_store_read_cycle as prc does).
 * Included by each target and, all three together, by
 * tests/test_fuzz_regressions.c. */
#ifndef ES_FUZZ_H
#define ES_FUZZ_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "es_limitcycle.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_stage.h"
#include "es_store.h"

/* Names buf (80 bytes) <dir>/<stem>.<pid><ext> once (when buf is empty):
 * dir is $ES_FUZZ_TMP (set by make fuzz, removed after the run), else, with
 * ram set, a RAM-backed /dev/shm when writable (one file write per input),
 * else /tmp. Then writes the size bytes of data to it; aborts on failure. */
static inline void es_fuzz_write_input(char buf[80], const char *stem, const char *ext, int ram,
                                       const uint8_t *data, size_t size) {
  if (!buf[0]) {
    const char *dir = getenv("ES_FUZZ_TMP");
    if (!dir || !*dir) dir = ram && access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(buf, 80, "%.40s/%s.%ld%s", dir, stem, (long)getpid(), ext);
  }
  if (!data) return;
  FILE *f = fopen(buf, "wb");
  if (!f) abort();
  if (size && fwrite(data, 1, size, f) != size) abort();
  fclose(f);
}

/* Reads the cycle file path as the stages do. *status (if not NULL) receives
 * es_stage_prepare_cycle's status, msg (if not NULL) its message. With
 * strict set, a cycle that is accepted must be usable (n >= 8, finite and
 * positive T0, finite x, Zx, Zy), else abort(). */
static inline void es_fuzz_read_cycle(const char *path, int strict, es_status *status, char *msg,
                                      size_t msglen) {
  es_params p;
  es_params_default(&p);
  snprintf(p.input, sizeof p.input, "%s", path);
  es_err err;
  es_err_clear(&err);
  es_limitcycle lc;
  es_prc z;
  es_status s = es_stage_prepare_cycle(&p, &lc, &z, &err);
  if (s == ES_OK) {
    if (strict) {
      if (lc.n < 8 || z.n != lc.n || !isfinite(lc.T0) || !(lc.T0 > 0)) abort();
      for (int k = 0; k < lc.n; k++)
        if (!isfinite(z.Zx[k]) || !isfinite(z.Zy[k]) || !isfinite(lc.x[k])) abort();
    }
    es_prc_free(&z);
    es_limitcycle_free(&lc);
  }
  if (status) *status = s;
  if (msg) snprintf(msg, msglen, "%s", s == ES_OK ? "" : err.msg);
  es_err_clear(&err);
  if (es_store_read_cycle(&lc, path, p.rtol, &err) == ES_OK) es_limitcycle_free(&lc);
}

#endif

/* libFuzzer target: the HDF5 readers. The input bytes are written to a
 * temporary file that is opened as every reader of the stages opens it:
 * es_h5_open with the "prc" and "limitcycle" schemas (es_prc_prepare and
 * es_limitcycle_read: superblock, schema, attributes, datasets, plausibility
 * checks) and es_h5_read_double on every dataset name the stages read.
 * es_h5_open_any (bin/h5cols, no schema check) is left out: it hands any
 * HDF5 file to libhdf5's parser, whose memory errors on damaged files we
 * cannot fix. Seeds are real outputs of bin/limitcycle and bin/prc; shared
 * with tests/test_fuzz_regressions.c. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_h5.h"
#include "es_limitcycle.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_stage.h"
#include "es_store.h"

/* The temporary file the input is written to (one per process). */
static char es_fuzz_h5_tmp[80];

/* Returns 0; *status receives es_prc_prepare's status, msg its message. */
static int es_fuzz_h5_one(const uint8_t *data, size_t size, es_status *status, char *msg,
                          size_t msglen) {
  char *path = es_fuzz_h5_tmp;
  if (!path[0]) {
    /* $ES_FUZZ_TMP (set by make fuzz, removed after the run), else a
     * RAM-backed directory when there is one: one file write per input */
    const char *dir = getenv("ES_FUZZ_TMP");
    if (!dir || !*dir) dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    snprintf(es_fuzz_h5_tmp, sizeof es_fuzz_h5_tmp, "%.40s/es_fuzz_h5.%ld.h5", dir,
             (long)getpid());
  }
  FILE *f = fopen(path, "wb");
  if (!f) abort();
  if (size && fwrite(data, 1, size, f) != size) abort();
  fclose(f);

  es_params p;
  es_params_default(&p);
  snprintf(p.input, sizeof p.input, "%s", path);
  es_err err;
  es_err_clear(&err);
  es_limitcycle lc;
  es_prc z;
  es_status s = es_stage_prepare_cycle(&p, &lc, &z, &err);
  if (s == ES_OK) {
    es_prc_free(&z);
    es_limitcycle_free(&lc);
  }
  if (status) *status = s;
  if (msg) snprintf(msg, msglen, "%s", s == ES_OK ? "" : err.msg);

  es_err_clear(&err);
  if (es_store_read_cycle(&lc, path, p.rtol, &err) == ES_OK) es_limitcycle_free(&lc);

  es_h5 *h = NULL;
  es_err_clear(&err);
  if (es_h5_open(&h, path, "prc", &err) == ES_OK) {
    static const char *const names[] = {"/phase", "/x", "/y", "/Zx", "/Zy", "/state", NULL};
    for (const char *const *nm = names; *nm; nm++) {
      double *buf = NULL;
      size_t dims[2];
      int rank = 0;
      es_err_clear(&err);
      if (es_h5_read_double(h, *nm, &buf, dims, &rank, &err) == ES_OK) free(buf);
    }
    double v;
    es_err_clear(&err);
    (void)es_h5_read_attr_double(h, "/", "T0", &v, &err);
    es_err_clear(&err);
    (void)es_h5_read_attr_double(h, "/parameters", "mu", &v, &err);
    es_h5_close(h);
  }
  return 0;
}

#ifndef ES_FUZZ_NO_MAIN
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  return es_fuzz_h5_one(data, size, NULL, NULL, 0);
}
#endif

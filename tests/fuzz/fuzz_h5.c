/* libFuzzer target: the HDF5 readers. The input bytes are written to a
 * temporary file that is opened as every reader of the stages opens it:
 * es_h5_open with the "prc" and "limitcycle" schemas (es_prc_prepare and
 * es_limitcycle_read: superblock, schema, attributes, datasets, plausibility
 * checks) and es_h5_read_double on every dataset name the stages read.
 * es_h5_open_any (bin/h5cols, no schema check) is left out: it hands any
 * HDF5 file to libhdf5's parser, whose memory errors on damaged files we
 * cannot fix. Seeds are real outputs of bin/limitcycle and bin/prc; shared
 * with tests/test_fuzz_regressions.c. */
#include <stdlib.h>
#include <string.h>

#include "es_fuzz.h"
#include "es_h5.h"

/* The temporary file the input is written to (one per process). */
static char es_fuzz_h5_tmp[80];

/* Returns 0; *status receives es_prc_prepare's status, msg its message. */
static int es_fuzz_h5_one(const uint8_t *data, size_t size, es_status *status, char *msg,
                          size_t msglen) {
  const char *path = es_fuzz_h5_tmp;
  es_fuzz_write_input(es_fuzz_h5_tmp, "es_fuzz_h5", ".h5", 1, data, size);
  es_fuzz_read_cycle(path, 0, status, msg, msglen);

  es_h5 *h = NULL;
  es_err err;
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

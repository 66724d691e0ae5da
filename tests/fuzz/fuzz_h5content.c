/* libFuzzer target: the stages' HDF5 readers on well-formed files with
 * fuzzed content. Byte-level fuzzing (fuzz_h5.c) mostly ends at HDF5's
 * metadata checksums; here the input is a list of edits applied to a good
 * bin/prc output (n = 8) before it is written with the es_h5 API: values set
 * to NaN, inf, 0, huge or arbitrary doubles, datasets resized, dropped,
 * written as int8 or as 2-D, attributes written as text, another schema or
 * schema version. The file is then read by es_prc_prepare (what gamma, dns,
 * statemap and decay do) and es_limitcycle_read (what prc does): every edit
 * must be either accepted or refused with a message, never crash. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "es_fuzz.h"
#include "es_h5.h"

#define ES_FUZZ_NB 8   /* points of the base cycle */
#define ES_FUZZ_MAXN 64 /* longest fuzzed dataset (x 3 columns) */

typedef struct {
  const char *name;
  int dataset;      /* else a root attribute */
  int n, cols;      /* extent: n x cols (cols 1: rank 1) */
  int drop, as_int8, as_text, as_int;
  double v[ES_FUZZ_MAXN * 3];
} es_fuzz_field;

enum { F_PHASE, F_X, F_Y, F_ZX, F_ZY, F_T0, F_MU, F_XMAX, F_FLOQ, F_N, F_CLOS, F_OM, F_RES, NF };
static const char *const es_fuzz_names[NF] = {
    "/phase", "/x", "/y", "/Zx", "/Zy", "T0", "mu", "x_max", "floquet_exponent", "n",
    "closure", "Omega0", "normalization_residual"};

static es_fuzz_field es_fuzz_base[NF];
static char es_fuzz_content_tmp[80];

static void es_fuzz_init_base(void) {
  es_limitcycle lc;
  es_prc z;
  es_err err;
  es_err_clear(&err);
  if (es_limitcycle_compute(&lc, 1.0, ES_FUZZ_NB, 1e-12, NULL, NULL, &err) != ES_OK ||
      es_prc_adjoint(&lc, 1e-12, &z, &err) != ES_OK)
    abort();
  const double *vec[5] = {lc.phase, lc.x, lc.y, z.Zx, z.Zy};
  const double sc[8] = {lc.T0, lc.mu, lc.x_max, lc.floquet, lc.n, lc.closure, z.Omega0,
                        z.residual};
  for (int i = 0; i < NF; i++) {
    es_fuzz_field *f = &es_fuzz_base[i];
    memset(f, 0, sizeof *f);
    f->name = es_fuzz_names[i];
    f->cols = 1;
    if (i <= F_ZY) {
      f->dataset = 1;
      f->n = ES_FUZZ_NB;
      memcpy(f->v, vec[i], sizeof(double) * ES_FUZZ_NB);
    } else {
      f->n = 1;
      f->v[0] = sc[i - F_T0];
      f->as_int = i == F_N;
    }
  }
  es_prc_free(&z);
  es_limitcycle_free(&lc);
}

static const double es_fuzz_special[] = {0.0, -0.0, 1.0, -1.0, NAN, INFINITY, -INFINITY,
                                         1e308, -1e308, 5e-324, 2147483648.0, 1e20, 8, 7,
                                         6.283185307179586, 6.6632868593246739};

/* Applies the edits in data to a copy of the base; returns the schema
 * version to record and sets *schema. */
static long es_fuzz_edit(const uint8_t *data, size_t size, es_fuzz_field *fl,
                         const char **schema) {
  memcpy(fl, es_fuzz_base, sizeof es_fuzz_base);
  static const char *const schemas[] = {"prc", "prc", "limitcycle", "greens"};
  *schema = "prc";
  long version = ES_H5_SCHEMA_VERSION;
  if (size >= 1) {
    *schema = schemas[data[0] & 3];
    if (data[0] & 4) version = (signed char)data[0] >> 3;
    data++, size--;
  }
  while (size >= 3) {
    int op = data[0] % 7, which = data[1] % NF, idx = data[2];
    data += 3, size -= 3;
    es_fuzz_field *f = &fl[which];
    int len = f->n * f->cols;
    switch (op) {
      case 0: /* a special value */
        if (len && size >= 1) f->v[idx % len] = es_fuzz_special[data[0] % 16], data++, size--;
        break;
      case 1: /* an arbitrary double */
        if (len && size >= 8) {
          memcpy(&f->v[idx % len], data, 8);
          data += 8, size -= 8;
        }
        break;
      case 2: { /* resize (repeats the last value) */
        int n = idx % (ES_FUZZ_MAXN + 1);
        if (!f->dataset) n = n ? 1 : 0;
        for (int k = len; k < n * f->cols; k++) f->v[k] = len ? f->v[len - 1] : 0.0;
        f->n = n;
        break;
      }
      case 3: f->drop = !f->drop; break;
      case 4: /* another type: int8 dataset, text attribute */
        if (f->dataset) f->as_int8 = !f->as_int8;
        else f->as_text = !f->as_text;
        break;
      case 5: /* 2-D */
        if (f->dataset) {
          int c = 1 + idx % 3;
          if (f->n * c <= ES_FUZZ_MAXN * 3) f->cols = c;
        }
        break;
      case 6: f->as_int = !f->as_int; break;
    }
  }
  return version;
}

static es_status es_fuzz_write(const char *path, const es_fuzz_field *fl, const char *schema,
                               long version, es_err *err) {
  es_params p;
  es_params_default(&p);
  es_h5 *h = NULL;
  es_status s = es_h5_create(&h, path, schema, &p, err);
  if (s != ES_OK) return s;
  for (int i = 0; s == ES_OK && i < NF; i++) {
    const es_fuzz_field *f = &fl[i];
    if (f->drop) continue;
    if (f->dataset) {
      size_t dims[2] = {(size_t)f->n, (size_t)f->cols};
      int rank = f->cols > 1 ? 2 : 1;
      if (f->as_int8) {
        signed char c[ES_FUZZ_MAXN * 3];
        for (int k = 0; k < f->n * f->cols; k++)
          c[k] = isfinite(f->v[k]) && fabs(f->v[k]) < 127 ? (signed char)f->v[k] : 0;
        s = es_h5_write_int8(h, f->name, c, rank, dims, "1", err);
      } else {
        s = es_h5_write_double(h, f->name, f->v, rank, dims, "1", err);
      }
    } else if (f->n == 0) {
      continue;
    } else if (f->as_text) {
      s = es_h5_attr_text(h, "/", f->name, "6.66 um", err);
    } else if (f->as_int && isfinite(f->v[0]) && fabs(f->v[0]) < 9e18) {
      s = es_h5_attr_int(h, "/", f->name, (long)f->v[0], err);
    } else {
      s = es_h5_attr_double(h, "/", f->name, f->v[0], err);
    }
  }
  if (s == ES_OK && version != ES_H5_SCHEMA_VERSION)
    s = es_h5_attr_int(h, "/", "schema_version", version, err);
  if (s == ES_OK) return es_h5_commit(h, err);
  es_h5_discard(h);
  return s;
}

/* Returns 0; *status receives es_prc_prepare's status (ES_EFAIL if the file
 * could not be written), msg its message. */
static int es_fuzz_h5content_one(const uint8_t *data, size_t size, es_status *status, char *msg,
                                 size_t msglen) {
  const char *path = es_fuzz_content_tmp;
  if (!path[0]) {
    es_fuzz_write_input(es_fuzz_content_tmp, "es_fuzz_h5c", ".h5", 1, NULL, 0); /* names it */
    es_fuzz_init_base();
  }
  es_fuzz_field fl[NF];
  const char *schema;
  long version = es_fuzz_edit(data, size, fl, &schema);
  es_err err;
  es_err_clear(&err);
  es_status s = es_fuzz_write(path, fl, schema, version, &err);
  if (s != ES_OK) {
    if (status) *status = ES_EFAIL;
    if (msg) snprintf(msg, msglen, "cannot write: %s", err.msg);
    return 0;
  }
  /* strict: an accepted cycle must be what the stages then rely on */
  es_fuzz_read_cycle(path, 1, status, msg, msglen);
  return 0;
}

#ifndef ES_FUZZ_NO_MAIN
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  return es_fuzz_h5content_one(data, size, NULL, NULL, 0);
}
#endif

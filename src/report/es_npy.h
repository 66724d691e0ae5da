/* es_npy: NumPy .npy arrays (format versions 1.0, 2.0, 3.0) as doubles, for
 * comparing a published record with our outputs. Reads the numeric dtypes
 * f2 f4 f8, i1 i2 i4 i8, u1 u2 u4 u8 and b1 in either byte order, in C or
 * Fortran order (the result is always C order, row-major); writes '<f8' in
 * C order, version 1.0. Structured, complex, object and string dtypes are
 * refused with a message naming the dtype. */
#ifndef ES_NPY_H
#define ES_NPY_H

#include <stddef.h>

#include "es_error.h"

#define ES_ARRAY_MAXDIM 8
/* The largest record file read (.npy or a text table): 2 GiB, 2^28 doubles. */
#define ES_NPY_MAX_BYTES (1LL << 31)

/* An n-dimensional array of doubles, C order. ndim = 0 is a scalar (n = 1). */
typedef struct {
  double *data;
  size_t n;
  int ndim;
  size_t shape[ES_ARRAY_MAXDIM];
} es_array;

es_status es_npy_read(const char *path, es_array *a, es_err *err);
/* Parses a .npy image held in memory (len bytes). */
es_status es_npy_parse(const unsigned char *buf, size_t len, const char *name, es_array *a,
                       es_err *err);
/* Writes data (C order) as '<f8', version 1.0, through a temporary file. */
es_status es_npy_write(const char *path, const double *data, int ndim, const size_t *shape,
                       es_err *err);
void es_array_free(es_array *a);
/* "(3, 4)" style text of the shape into buf. */
void es_array_shape_text(const es_array *a, char *buf, size_t len);

#endif

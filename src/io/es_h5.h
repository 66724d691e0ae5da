/* es_h5: the only module that includes hdf5.h.
 * Writing: es_h5_create opens a temporary file beside the target and records
 * program, version, git revision, schema and the resolved parameters;
 * es_h5_commit closes it and renames it into place, es_h5_discard removes it.
 * Files are byte-stable (object time tracking off). Every dataset carries a
 * `units` attribute.
 * Reading: es_h5_open checks that the file is HDF5, of the expected schema
 * (the producing stage) and of a schema version this build understands. */
#ifndef ES_H5_H
#define ES_H5_H

#include <stddef.h>

#include "es_error.h"
#include "es_params.h"

#define ES_H5_SCHEMA_VERSION 1

typedef struct es_h5 es_h5;

es_status es_h5_create(es_h5 **out, const char *path, const char *program,
                       const es_params *p, es_err *err);
es_status es_h5_commit(es_h5 *h, es_err *err);
void es_h5_discard(es_h5 *h);

/* Datasets of rank 1 or 2 (dims[0] x dims[1], row-major). */
es_status es_h5_write_double(es_h5 *h, const char *name, const double *data,
                             int rank, const size_t *dims, const char *units,
                             es_err *err);
es_status es_h5_write_int8(es_h5 *h, const char *name, const signed char *data,
                           int rank, const size_t *dims, const char *units,
                           es_err *err);
/* Attributes on the root group ("/") or an existing dataset. */
es_status es_h5_attr_double(es_h5 *h, const char *object, const char *name,
                            double value, es_err *err);
es_status es_h5_attr_int(es_h5 *h, const char *object, const char *name,
                         long value, es_err *err);
es_status es_h5_attr_text(es_h5 *h, const char *object, const char *name,
                          const char *text, es_err *err);

/* Opens for reading; `schema` is the name of the stage that must have
 * produced the file (e.g. "prc"). */
es_status es_h5_open(es_h5 **out, const char *path, const char *schema,
                     es_err *err);
/* Opens any HDF5 file for reading, without the schema check (generic
 * readers such as bin/h5cols). */
es_status es_h5_open_any(es_h5 **out, const char *path, es_err *err);
void es_h5_close(es_h5 *h);
/* Reads a dataset of doubles into a fresh buffer (free with free()); dims
 * receives up to two extents, rank the rank. */
es_status es_h5_read_double(es_h5 *h, const char *name, double **data,
                            size_t dims[2], int *rank, es_err *err);
es_status es_h5_read_attr_double(es_h5 *h, const char *object,
                                 const char *name, double *value, es_err *err);
/* A recorded parameter is an attribute of "/parameters", e.g.
 * es_h5_read_attr_double(h, "/parameters", "mu", &mu, err). */
/* es_h5_read_attr_double with object and name in one path "object/name":
 * the object is what precedes the last '/' ("name" and "/name" are on the
 * root; an object beyond 511 bytes is cut there). */
es_status es_h5_read_attr_path(es_h5 *h, const char *path, double *value, es_err *err);
const char *es_h5_path(const es_h5 *h);
/* The names of the members of group (e.g. "/cells") in name order, each to
 * f(ctx, name). ES_EINVAL if there is no such group. */
typedef void (*es_h5_name_fn)(void *ctx, const char *name);
es_status es_h5_list(es_h5 *h, const char *group, es_h5_name_fn f, void *ctx, es_err *err);

#endif

/* A small HDF5 file in the temporary directory of es_test_tmp.h, for the
 * tests that read datasets and attributes back (the claims ledger, the
 * record importers). */
#ifndef ES_TEST_H5_H
#define ES_TEST_H5_H

#include "es_h5.h"
#include "es_params.h"
#include "es_test_tmp.h"

/* Creates dir/name as a file of schema `schema` (the default parameters)
 * with the dataset vec = 1 2 3 4, the 2 x 3 dataset map = 1 .. 6 (row-major,
 * unit "1") and the root attribute attr = value, and leaves it open in *h
 * for more before es_h5_commit. On a failure nothing is left and the status
 * is returned. */
static inline es_status es_test_h5_small(es_h5 **h, const char *name, const char *schema,
                                         const char *vec, const char *map, const char *attr,
                                         double value, es_err *err) {
  es_params p;
  es_params_default(&p);
  char path[256];
  path_in(path, sizeof path, name);
  double x[4] = {1, 2, 3, 4}, m[6] = {1, 2, 3, 4, 5, 6};
  size_t n4[1] = {4}, d23[2] = {2, 3};
  es_status s = es_h5_create(h, path, schema, &p, err);
  if (s != ES_OK) return s;
  s = es_h5_write_double(*h, vec, x, 1, n4, "1", err);
  if (s == ES_OK) s = es_h5_write_double(*h, map, m, 2, d23, "1", err);
  if (s == ES_OK) s = es_h5_attr_double(*h, "/", attr, value, err);
  if (s != ES_OK) es_h5_discard(*h);
  return s;
}

#endif

/* es_culture_impl: what the es_culture sources share and nothing else uses. */
#ifndef ES_CULTURE_IMPL_H
#define ES_CULTURE_IMPL_H

#include <stddef.h>

#include "es_culture.h"

/* Cells binned into squares of a side: bin b holds item[start[b] ..
 * start[b+1]) in increasing index order. */
typedef struct {
  double x0, y0, side;
  int nx, ny;
  size_t *start, *item;
} es_culture_bins;

/* Bins the n points (x, y) with the given side (raised when the box would
 * need more than 4n + 64 bins). ES_ENOMEM. */
es_status es_culture_bins_make(es_culture_bins *b, const double *x, const double *y, size_t n,
                               double side, es_err *err);
void es_culture_bins_free(es_culture_bins *b);
/* Bin coordinates of a point (clamped to the grid). */
void es_culture_bins_locate(const es_culture_bins *b, double x, double y, int *bx, int *by);

/* Closest approach of the pole segments of two cells: centres (xa, ya),
 * (xb, yb), orientations ta, tb, half-lengths ha, hb [µm]. */
double es_culture_segment_gap(double xa, double ya, double ta, double ha, double xb, double yb,
                              double tb, double hb);

/* A counter-based stream: a standard normal number from (seed, cell, step,
 * k), the same whatever else is drawn. */
double es_culture_normal(unsigned long seed, size_t cell, long step, int k);

#endif

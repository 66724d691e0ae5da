/* es_phase: arithmetic of phases on the circle. */
#ifndef ES_PHASE_H
#define ES_PHASE_H

#include "es_error.h"

/* phi wrapped to (-π, π] [rad]; exact up to the rounding of phi + π. */
double es_phase_wrap(double phi);

/* The uniform phase grid of n points, phase[k] = 2πk/n [rad], and two
 * arrays a, b of n values on it (uninitialised), all newly allocated (the
 * caller frees them). ES_ENOMEM, recorded in fn, with all three NULL. */
es_status es_phase_grid_alloc(int n, double **phase, double **a, double **b, const char *fn,
                              es_err *err);
/* Frees the three arrays of es_phase_grid_alloc and sets them to NULL. */
void es_phase_grid_free(double **phase, double **a, double **b);

#endif

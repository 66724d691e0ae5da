#include "es_phase.h"

#include <math.h>
#include <stdlib.h>

double es_phase_wrap(double phi) {
  double x = fmod(phi + M_PI, 2 * M_PI);
  if (x <= 0) x += 2 * M_PI;
  return x - M_PI;
}

es_status es_phase_grid_alloc(int n, double **phase, double **a, double **b, const char *fn,
                              es_err *err) {
  *phase = malloc(sizeof(double) * (size_t)n);
  *a = malloc(sizeof(double) * (size_t)n);
  *b = malloc(sizeof(double) * (size_t)n);
  if (!*phase || !*a || !*b) {
    es_phase_grid_free(phase, a, b);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for %d points", n);
  }
  for (int k = 0; k < n; k++) (*phase)[k] = 2.0 * M_PI * k / n;
  return ES_OK;
}

void es_phase_grid_free(double **phase, double **a, double **b) {
  free(*phase);
  free(*a);
  free(*b);
  *phase = *a = *b = NULL;
}

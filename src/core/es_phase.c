#include "es_phase.h"

#include <math.h>

double es_phase_wrap(double phi) {
  double x = fmod(phi + M_PI, 2 * M_PI);
  if (x <= 0) x += 2 * M_PI;
  return x - M_PI;
}

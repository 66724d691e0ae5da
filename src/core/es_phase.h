/* es_phase: arithmetic of phases on the circle. */
#ifndef ES_PHASE_H
#define ES_PHASE_H

/* phi wrapped to (-π, π] [rad]; exact up to the rounding of phi + π. */
double es_phase_wrap(double phi);

#endif

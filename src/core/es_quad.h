/* es_quad: quadruple-precision (__float128) references for the tests and
 * the trade-off study: independent of the double-precision code paths. */
#ifndef ES_QUAD_H
#define ES_QUAD_H

#include "es_compliance.h"

/* M12 [µm/nN] of g at extensions X1, X2 [µm] by the four-term sum
 * evaluated in quadruple precision, rounded to double. No checks; slow
 * (microseconds per term). */
double es_quad_cross(const es_pair *g, double X1, double X2);
/* ĩ0(X) = e^{-X} I0(X) and j(X) = ĩ1(X)/X (X >= 0) in quadruple precision,
 * rounded to double. */
void es_quad_bessel_i0_j(double X, double *i0, double *j);

#endif

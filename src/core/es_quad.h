/* es_quad: quadruple-precision (__float128) references for the tests and
 * the trade-off study: independent of the double-precision code paths. */
#ifndef ES_QUAD_H
#define ES_QUAD_H

#include "es_compliance.h"

/* M12 [µm/nN] of g at extensions X1, X2 [µm] by the four-term sum
 * evaluated in quadruple precision, rounded to double. No checks; slow
 * (microseconds per term). */
double es_quad_cross(const es_pair *g, double X1, double X2);
/* The half-space's reference_cross (es_substrate.h): Σ_{s,t} s t
 * a·K(-(d, 0) + s ha a - t hb b)·b [µm/nN] in quadruple precision, the pole
 * positions formed from the given d, ha, hb [µm] without rounding; *abserr
 * the rounding to double. Always ES_OK. */
es_status es_quad_reference_cross(const es_substrate *m, double d, const double a[2], double ha,
                                  const double b[2], double hb, double *value, double *abserr,
                                  es_err *err);
/* ĩ0(X) = e^{-X} I0(X) and j(X) = ĩ1(X)/X (X >= 0) in quadruple precision,
 * rounded to double. */
void es_quad_bessel_i0_j(double X, double *i0, double *j);

#endif

/* es_prc: the phase sensitivity function Z(φ) = (Zx, Zy) of the limit cycle,
 * normalised Z·F(q0) = Ω0 = 2π/T0, on the cycle's phase grid. */
#ifndef ES_PRC_H
#define ES_PRC_H

#include "es_error.h"
#include "es_limitcycle.h"

typedef struct {
  int n;
  double Omega0;
  double residual; /* max |Z·F - Ω0| over the grid */
  double *phase, *Zx, *Zy;
} es_prc;

/* Adjoint method: Z' = -Jᵀ Z integrated backward along the cycle. */
es_status es_prc_adjoint(const es_limitcycle *lc, double rtol, es_prc *z,
                         es_err *err);
/* Direct method: asymptotic phase shift after small kicks of size eps
 * (an independent check, error O(eps) plus integration error). */
es_status es_prc_direct(const es_limitcycle *lc, double eps, double rtol,
                        es_prc *z, es_err *err);
void es_prc_free(es_prc *z);

/* Zeroes z and allocates Z for n phase points (phase grid 2πk/n filled;
 * Zx, Zy left for the caller, e.g. a reader). */
es_status es_prc_alloc(es_prc *z, int n, es_err *err);

#endif

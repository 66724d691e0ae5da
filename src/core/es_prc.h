/* es_prc: the phase sensitivity function Z(φ) = (Zx, Zy) of the limit cycle,
 * normalised Z·F(q0) = Ω0 = 2π/T0, on the cycle's phase grid
 * (doc/model.md §7). Units: Zx in rad/µm, Zy in rad per (µm per unit time),
 * Ω0 in rad per unit time (L0 = 1 µm, time in 1/ω). */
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

/* Adjoint method: the periodic solution of Z' = -Jᵀ Z, obtained from the
 * forward transition matrices of the grid intervals, the left eigenvector
 * of the monodromy and the backward recursion Z_k = Φ_kᵀ Z_{k+1}; rtol in
 * (0, 1) is the integrator's tolerance. Fills z (free with es_prc_free) and
 * z->residual = max |Z·F - Ω0|. ES_EINVAL if the cycle is not computed, rtol
 * is out of range or the cycle has a force without f'; ES_ENOMEM; ES_EFAIL
 * if an integration fails or the monodromy is degenerate. z is zeroed on
 * error. */
es_status es_prc_adjoint(const es_limitcycle *lc, double rtol, es_prc *z,
                         es_err *err);
/* Direct method: asymptotic phase shifts after kicks ±eps in x and in y,
 * symmetric differences (an independent check, error O(eps²) plus
 * integration error). ES_EINVAL if the cycle is not computed, eps is not in
 * (0, 0.1) or rtol not in (0, 1); ES_ENOMEM; ES_EFAIL if an integration or
 * a section search fails. z is zeroed on error. */
es_status es_prc_direct(const es_limitcycle *lc, double eps, double rtol,
                        es_prc *z, es_err *err);
/* Frees the arrays and zeroes z (NULL: no-op). */
void es_prc_free(es_prc *z);

/* Zeroes z and allocates Z for n phase points (phase grid 2πk/n filled;
 * Zx, Zy, Omega0 left for the caller, e.g. a reader). ES_ENOMEM (z then
 * zeroed). */
es_status es_prc_alloc(es_prc *z, int n, es_err *err);

#endif

/* es_selfcycle: the self-response of one cell and the limit cycle it
 * shapes. Units: lengths in µm, k in nN/µm, time in 1/ω. */
#ifndef ES_SELFCYCLE_H
#define ES_SELFCYCLE_H

#include "es_compliance.h"
#include "es_error.h"
#include "es_limitcycle.h"
#include "es_prc.h"

/* The self-response of one cell, f(X) = X/(M11(X) k) in units of k L0
 * (doc/model.md §6), as a force on the oscillator (frozen geometry:
 * M11(0)). */
typedef struct {
  es_pair g;
  double k, M0;
  es_geometry geometry;
} es_selfcycle;
/* Fills c for the cell length and medium of g (copied), stiffness k
 * [nN/µm] and geometry. No checks. */
void es_selfcycle_init(es_selfcycle *c, const es_pair *g, double k, es_geometry geometry);
/* f(x) at extension x [µm]; *deriv receives f'(x) unless deriv is NULL. */
double es_selfcycle_force(const es_selfcycle *c, double x, double *deriv);
/* The limit cycle of μ on n points with the self-response and its Z
 * (adjoint, exact f', tolerance rtol): a phase reduction built on it leaves
 * out only the interaction. c must outlive lc. Errors of
 * es_limitcycle_compute_ext and es_prc_adjoint (ES_EFAIL if the cycle does
 * not exist, e.g. when the self-response is too strong). */
es_status es_selfcycle_compute(es_selfcycle *c, double mu, int n, double rtol, es_limitcycle *lc,
                              es_prc *z, es_err *err);
/* The exact frequency *Omega = 2π/T [rad per unit time] of one cell with
 * its self-response (the limit cycle of x'' - μ(1-x'²)x' + x = -x/(M11(x) k)
 * on n points at tolerance rtol), against which the first-order Ω of the
 * phase reduction errs by O(κ²), κ = 1/(M11 k). Errors of
 * es_limitcycle_compute. */
es_status es_selfcycle_exact_frequency(const es_pair *g, double k, es_geometry geometry, double mu, int n,
                              double rtol, double *Omega, es_err *err);
#endif

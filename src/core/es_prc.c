/* es_prc: phase sensitivity Z of the Rayleigh limit cycle.
 * Adjoint: the transition matrices Φ_k of the grid intervals are integrated
 * forward (the stable direction of the state), Z(0) is the left eigenvector
 * of the monodromy Φ_{n-1}···Φ_0 for the eigenvalue 1, and Z is carried
 * backward node by node, Z_k = Φ_kᵀ Z_{k+1}, which is the stable direction
 * of the adjoint equation. No state is ever integrated backward.
 * Direct: asymptotic phase shifts after small kicks, read off the section
 * crossing times. */
#include "es_prc.h"

#include "es_phase.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>


void es_prc_free(es_prc *z) {
  if (!z) return;
  es_phase_grid_free(&z->phase, &z->Zx, &z->Zy);
  memset(z, 0, sizeof *z);
}

static es_status prc_alloc(es_prc *z, int n, const char *fn, es_err *err) {
  memset(z, 0, sizeof *z);
  z->n = n;
  es_status s = es_phase_grid_alloc(n, &z->phase, &z->Zx, &z->Zy, fn, err);
  if (s != ES_OK) es_prc_free(z);
  return s;
}

es_status es_prc_alloc(es_prc *z, int n, es_err *err) {
  return prc_alloc(z, n, "es_prc_alloc", err);
}

static es_status check_cycle(const es_limitcycle *lc, const char *fn, es_err *err) {
  if (!lc || !lc->x || !lc->y || lc->n < 8 || !(lc->T0 > 0))
    return es_err_set(err, ES_EINVAL, fn, "the limit cycle is not computed");
  return ES_OK;
}

/* max_k |Z_k·F(q_k) - Ω0|. */
static double residual(const es_limitcycle *lc, const es_prc *z) {
  double r = 0.0;
  for (int k = 0; k < lc->n; k++) {
    double q[2] = {lc->x[k], lc->y[k]}, F[2];
    es_limitcycle_field(lc, q, F);
    double e = fabs(z->Zx[k] * F[0] + z->Zy[k] * F[1] - z->Omega0);
    if (!(e <= r)) r = e; /* NaN propagates */
  }
  return r;
}

es_status es_prc_adjoint(const es_limitcycle *lc, double rtol, es_prc *z, es_err *err) {
  const char *fn = "es_prc_adjoint";
  memset(z, 0, sizeof *z);
  es_status s = check_cycle(lc, fn, err);
  if (s != ES_OK) return s;
  if (!(rtol > 0 && rtol < 1)) return es_err_set(err, ES_EINVAL, fn, "rtol: %g must lie in (0, 1)", rtol);
  int n = lc->n;
  es_limitcycle tmp = *lc;
  tmp.rtol = rtol;
  es_limitcycle_flow *w = NULL;
  double *Phi = malloc(sizeof(double) * 4 * (size_t)n);
  if (!Phi) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  s = es_limitcycle_flow_alloc(&w, &tmp, 1, err);
  if (s == ES_OK) s = prc_alloc(z, n, fn, err);
  /* Monodromy M = Φ_{n-1} ··· Φ_0, accumulated as the Φ_k come. */
  double M[4] = {1, 0, 0, 1};
  for (int k = 0; s == ES_OK && k < n; k++) {
    double q[2] = {lc->x[k], lc->y[k]}, *P = Phi + 4 * k;
    P[0] = 1, P[1] = 0, P[2] = 0, P[3] = 1;
    s = es_limitcycle_flow_advance(w, q, P, lc->T0 / n, err);
    double A[4] = {P[0] * M[0] + P[1] * M[2], P[0] * M[1] + P[1] * M[3],
                   P[2] * M[0] + P[3] * M[2], P[2] * M[1] + P[3] * M[3]};
    memcpy(M, A, sizeof M);
  }
  es_limitcycle_flow_free(w);
  if (s != ES_OK) {
    free(Phi);
    es_prc_free(z);
    return es_err_chain(err, fn);
  }
  /* Left null vector of M - I: Z ⊥ each row of (M - I)ᵀ's rows, i.e.
   * (M - I)ᵀ Z = 0; take the better-conditioned of its two rows. */
  double a00 = M[0] - 1.0, a01 = M[2], a10 = M[1], a11 = M[3] - 1.0; /* (M - I)ᵀ */
  double Z0[2];
  if (hypot(a00, a01) >= hypot(a10, a11)) Z0[0] = -a01, Z0[1] = a00;
  else Z0[0] = -a11, Z0[1] = a10;
  double q0[2] = {lc->x[0], lc->y[0]}, F0[2];
  es_limitcycle_field(lc, q0, F0);
  double Omega0 = 2.0 * M_PI / lc->T0, dot = Z0[0] * F0[0] + Z0[1] * F0[1];
  if (!(fabs(dot) > 0) || !isfinite(dot)) {
    free(Phi);
    es_prc_free(z);
    return es_err_set(err, ES_EFAIL, fn, "degenerate monodromy matrix (Z(0).F = %g)", dot);
  }
  Z0[0] *= Omega0 / dot;
  Z0[1] *= Omega0 / dot;
  /* Backward recursion from Z(T0) = Z(0). */
  double Z[2] = {Z0[0], Z0[1]};
  for (int k = n - 1; k >= 1; k--) {
    const double *P = Phi + 4 * k;
    double zx = P[0] * Z[0] + P[2] * Z[1], zy = P[1] * Z[0] + P[3] * Z[1];
    Z[0] = zx, Z[1] = zy;
    z->Zx[k] = zx;
    z->Zy[k] = zy;
  }
  z->Zx[0] = Z0[0];
  z->Zy[0] = Z0[1];
  free(Phi);
  z->Omega0 = Omega0;
  z->residual = residual(lc, z);
  return ES_OK;
}


/* Asymptotic phase shift of the state q (at phase phi on the cycle before
 * the kick). Crossings j = M, M+1 after relaxing; their shifts differ by the
 * decaying Floquet mode a ρ^j, ρ = exp(λ T0), which is extrapolated away. */
static es_status phase_shift(es_limitcycle_flow *w, const es_limitcycle *lc, double q[2],
                             double phi, int M, double rho, double *dtheta, es_err *err) {
  double T0 = lc->T0, Om = 2.0 * M_PI / T0, tk = phi / Om;
  /* Run to phase 3π/2 (y > 0, far from the section), then to the sections. */
  double t = (M - 0.25) * T0 - tk, e;
  es_status s = es_limitcycle_flow_advance(w, q, NULL, t, err);
  if (s != ES_OK) return s;
  s = es_limitcycle_flow_to_section(w, q, NULL, T0, &e, err);
  if (s != ES_OK) return s;
  t += e;
  double d1 = es_phase_wrap(-phi - Om * t);
  s = es_limitcycle_flow_to_section(w, q, NULL, 2.0 * T0, &e, err);
  if (s != ES_OK) return s;
  t += e;
  double d2 = es_phase_wrap(-phi - Om * t);
  *dtheta = (d2 - rho * d1) / (1.0 - rho);
  return ES_OK;
}

es_status es_prc_direct(const es_limitcycle *lc, double eps, double rtol, es_prc *z,
                        es_err *err) {
  const char *fn = "es_prc_direct";
  memset(z, 0, sizeof *z);
  es_status s = check_cycle(lc, fn, err);
  if (s != ES_OK) return s;
  if (!(eps > 0 && eps < 0.1))
    return es_err_set(err, ES_EINVAL, fn, "kick size %g must lie in (0, 0.1)", eps);
  if (!(rtol > 0 && rtol < 1)) return es_err_set(err, ES_EINVAL, fn, "rtol: %g must lie in (0, 1)", rtol);
  es_limitcycle tmp = *lc;
  tmp.rtol = rtol;
  es_limitcycle_flow *w = NULL;
  s = es_limitcycle_flow_alloc(&w, &tmp, 0, err);
  if (s == ES_OK) s = prc_alloc(z, lc->n, fn, err);
  /* Relax until the transverse deviation has decayed by 1e-8 (then the
   * extrapolation only has to remove an already tiny remainder), but at most
   * 40 periods for weakly attracting cycles (small μ), where the
   * extrapolation carries the weight. */
  double lrho = lc->floquet * lc->T0, rho = exp(lrho);
  int M = (int)ceil(log(1e-8) / lrho);
  if (M < 2) M = 2;
  if (M > 40) M = 40;
  for (int k = 0; s == ES_OK && k < lc->n; k++) {
    double d[2][2];
    for (int c = 0; s == ES_OK && c < 2; c++)
      for (int sg = 0; s == ES_OK && sg < 2; sg++) {
        double q[2] = {lc->x[k], lc->y[k]};
        q[c] += sg ? -eps : eps;
        s = phase_shift(w, lc, q, z->phase[k], M, rho, &d[c][sg], err);
      }
    /* Symmetric difference: the O(eps) term of the quotient cancels. */
    z->Zx[k] = (d[0][0] - d[0][1]) / (2.0 * eps);
    z->Zy[k] = (d[1][0] - d[1][1]) / (2.0 * eps);
  }
  es_limitcycle_flow_free(w);
  if (s != ES_OK) {
    es_prc_free(z);
    return es_err_chain(err, fn);
  }
  z->Omega0 = 2.0 * M_PI / lc->T0;
  z->residual = residual(lc, z);
  return ES_OK;
}

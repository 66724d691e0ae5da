/* es_mcheb: the compliance matrix M(X1, X2) of a pair as Chebyshev
 * interpolants over a box of extensions, for direct simulations that need M
 * at every step (doc/model.md §13). The self-compliance M11(X) = M22(X)
 * depends on one extension (a 1-D series), M12 = M21 on both (a 2-D tensor
 * series). Each is interpolated at Chebyshev points on [-R, R] (in each
 * variable) at the lowest degree 2^k (4 <= 2^k <= 64) whose error, measured
 * on a check grid between the nodes against the exact evaluation, is at most
 * tol times the largest modulus of that entry on the box, or the rounding
 * error of the exact M12 itself where that is larger (floor below: at
 * d >> l or near a zero of M12's angular factor the four-term sum cancels,
 * and no interpolant can be closer to it than its own noise). */
#ifndef ES_MCHEB_H
#define ES_MCHEB_H

#include "es_compliance.h"
#include "es_error.h"

typedef struct {
  double R;        /* half-width of the box of extensions [µm] */
  int ps, pc;      /* degrees: self (1-D), cross (2-D, in each variable) */
  double *cs;      /* ps+1 coefficients of M11 in T_i(X/R) [µm/nN] */
  double *cc;      /* (pc+1)² coefficients of M12 in T_i(X1/R) T_j(X2/R), cc[i(pc+1)+j] */
  double error;    /* the larger measured relative error of the two series */
  double floor;    /* es_compliance_cross_rounding relative to the largest |M12|, at the
                    * box's corners and centre: the accuracy M12 reaches at most */
} es_mcheb;

/* Fits f for pair g on [-R, R]² (R > 0 [µm]) to relative error tol
 * (1e-15 <= tol < 1). ES_EINVAL for a bad R or tol; ES_EFAIL when degree 64
 * does not reach tol (the message names the entry and the error reached);
 * ES_ENOMEM. f is empty on error; free with es_mcheb_free. */
es_status es_mcheb_fit(es_mcheb *f, const es_pair *g, double R, double tol, es_err *err);
/* M at (X1, X2) [µm] into M[4] (row-major, M[1] = M[2]) from the series;
 * returns 0, or 1 (M untouched) when a point lies outside the box. */
int es_mcheb_matrix(const es_mcheb *f, double X1, double X2, double M[4]);
void es_mcheb_free(es_mcheb *f);

#endif

/* es_compliance: the 2x2 compliance matrix M of two Gaussian force dipoles,
 * X_i = Σ_j M_ij F_j, its inverse and the reaction force F̂ = M⁻¹X/k split into
 * self and interaction parts. Poles r_i^± = r_ic ± p ((l + X_i)/2) e_i,
 * r_2c - r_1c = (d, 0), p the pole-span factor (1: the paper's equation).
 * Dynamic geometry: M = M(X1, X2); frozen: X = 0. */
#ifndef ES_COMPLIANCE_H
#define ES_COMPLIANCE_H

#include "es_error.h"
#include "es_greens.h"

/* Dynamic: the poles move with the extensions X; frozen: M at X = 0. */
typedef enum { ES_GEOMETRY_DYNAMIC = 0, ES_GEOMETRY_FROZEN = 1 } es_geometry;

typedef struct {
  es_elastic medium;
  double l;          /* resting cell length [µm] */
  double theta1, theta2;
  double d;          /* centre distance [µm] */
  double far_switch; /* d/l at and beyond which M12 uses the far-field path */
  double span;       /* pole-span factor p: poles at ±p(l+X)/2 (1: the paper's) */
  double e1[2], e2[2];
} es_pair;

/* Fills a pair: medium (σ [µm], ν, E [kPa]), resting cell length l [µm],
 * far_switch (d/l of the far-field path), orientations θ1, θ2 [rad] and
 * centre distance d [µm]; pole-span factor 1. No checks: see
 * es_compliance_check_separation. */
void es_compliance_pair_init(es_pair *g, const es_elastic *medium, double l, double far_switch,
                             double theta1, double theta2, double d);
/* Half the pole separation of a cell at extension X [µm]: p (l + X)/2.
 * A span p = 2 reads the paper's "cell length" as the half-distance of the
 * poles (poles at ±(l + X)); the extension X itself is unchanged. */
double es_compliance_half_span(const es_pair *g, double X);
/* Cell stiffness k = 2πσ²k' [nN/µm] from σ [µm] and k' [nN/µm³]. */
double es_compliance_stiffness(double sigma, double kprime);
/* The cells of g placed at θ1, θ2 [rad] and distance d [µm] must not
 * overlap: the closest approach of the two pole segments (length p l) must
 * exceed 2σ. ES_EINVAL naming d, the angles and the gap otherwise. */
es_status es_compliance_check_separation(const es_pair *g, double theta1, double theta2,
                                         double d, es_err *err);
/* Same medium and cells at other angles/distance. */
void es_compliance_pair_set(es_pair *g, double theta1, double theta2, double d);

/* Self-compliance M_ii = 2 e·[K(0) - K(p(l+X) e)]·e: depends on X_i only. */
double es_compliance_self(const es_pair *g, double X);
/* M12 = M21, automatic choice of path (continuous across the switch). */
double es_compliance_cross(const es_pair *g, double X1, double X2);
/* The four-term sum Σ s t e1·K(r1^s - r2^t)·e2 (cancels for d >> l). */
double es_compliance_cross_direct(const es_pair *g, double X1, double X2);
/* The far-field path: accurate for d >> l where the direct sum cancels. */
double es_compliance_cross_far(const es_pair *g, double X1, double X2);
/* Leading far-field term of NOTES (point dipoles of length l+X_i). */
double es_compliance_cross_asymptotic(const es_pair *g, double X1, double X2);
/* M(X1, X2) as M[0..3] = {M11, M12, M21, M22}. */
void es_compliance_matrix(const es_pair *g, double X1, double X2, double M[4]);
/* Inverse of a 2x2 matrix; ES_EINVAL ("singular compliance matrix ... (cells
 * too close?)") if it is singular or not finite: a geometry problem. */
es_status es_compliance_inverse(const double M[4], double Minv[4], es_err *err);
/* Dimensionless reaction force F̂ = M⁻¹X/k (k = 2πσ²k' [nN/µm], L0 = 1 µm):
 * self[i] = (M⁻¹)_ii X_i / k, inter[i] = (M⁻¹)_ij X_j / k (j != i). */
es_status es_compliance_force(const es_pair *g, double k, double X1, double X2,
                              double self[2], double inter[2], es_err *err);

/* Added: */
/* 1 when es_compliance_cross takes the far-field path (|d| >= far_switch l). */
int es_compliance_uses_far(const es_pair *g);
/* es_compliance_force for a given matrix M (e.g. the frozen M(0, 0), computed
 * once): self[i] = (M⁻¹)_ii X_i / k, inter[i] = (M⁻¹)_ij X_j / k. The plain
 * es_compliance_force uses the dynamic M(X1, X2). */
es_status es_compliance_force_matrix(const double M[4], double k, double X1,
                                     double X2, double self[2], double inter[2],
                                     es_err *err);

#endif

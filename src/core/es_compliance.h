/* es_compliance: the 2x2 compliance matrix M of two Gaussian force dipoles,
 * X_i = Σ_j M_ij F_j, its inverse and the reaction force F̂ = M⁻¹X/k split into
 * self and interaction parts (doc/model.md §4-§6). Poles
 * r_i^± = r_ic ± p ((l + X_i)/2) e_i, r_2c - r_1c = (d, 0), p the pole-span
 * factor (1: the paper's equation). Dynamic geometry: M = M(X1, X2); frozen:
 * X = 0. The kernel comes from the pair's substrate (es_substrate.h): every
 * path below (scalar, batched, far field) evaluates it through the type's
 * table, with the pole positions of es_compliance_half_span. Units: lengths and extensions X in µm, compliances in µm/nN, k in
 * nN/µm. The evaluations of M do no checks (see
 * es_compliance_check_separation) and propagate NaN. */
#ifndef ES_COMPLIANCE_H
#define ES_COMPLIANCE_H

#include "es_error.h"
#include "es_substrate.h"

/* Dynamic: the poles move with the extensions X; frozen: M at X = 0. */
typedef enum { ES_GEOMETRY_DYNAMIC = 0, ES_GEOMETRY_FROZEN = 1 } es_geometry;

typedef struct {
  es_substrate medium; /* the substrate and the pole width σ */
  double l;          /* resting cell length [µm] */
  double theta1, theta2;
  double d;          /* centre distance [µm] */
  double far_switch; /* d/(p l) at and beyond which M12 uses the far-field path */
  double span;       /* pole-span factor p: poles at ±p(l+X)/2 (1: the paper's) */
  double e1[2], e2[2];
} es_pair;

/* Fills a pair: substrate (type, σ [µm], ν, E [kPa]), resting cell length l [µm],
 * far_switch (d/(p l) of the far-field path), orientations θ1, θ2 [rad] and
 * centre distance d [µm]; pole-span factor 1. No checks: see
 * es_compliance_check_separation. */
void es_compliance_pair_init(es_pair *g, const es_substrate *medium, double l, double far_switch,
                             double theta1, double theta2, double d);
/* Half the pole separation of a cell at extension X [µm]: p (l + X)/2.
 * A span p = 2 reads the paper's "cell length" as the half-distance of the
 * poles (poles at ±(l + X)); the extension X itself is unchanged. */
double es_compliance_half_span(const es_pair *g, double X);
/* 1 if a and b have the same substrate, l and pole span, so that their
 * self-compliances M11(X) are the same function (a cache key), else 0. */
int es_compliance_same_cells(const es_pair *a, const es_pair *b);
/* The four pole-pair separations r1^s - r2^t of the four-term sum at
 * extensions X1, X2 [µm] into (x[k], y[k]) [µm], with the signs s t into
 * w[k] (±1): M12 = Σ_k w[k] e1·K(x[k], y[k])·e2, added in k order. */
void es_compliance_cross_points(const es_pair *g, double X1, double X2, double x[4], double y[4],
                                double w[4]);
/* Cell stiffness k = 2πσ²k' [nN/µm] from σ [µm] and k' [nN/µm³]. */
double es_compliance_stiffness(double sigma, double kprime);
/* The cells of g placed at θ1, θ2 [rad] and distance d [µm] must not
 * overlap: the closest approach of the two pole segments (length p l) must
 * exceed 2σ. Otherwise ES_EPREMISE (premise ES_PREMISE_OVERLAP: exit status 3)
 * naming d, the angles and the gap. */
es_status es_compliance_check_separation(const es_pair *g, double theta1, double theta2,
                                         double d, es_err *err);
/* Same medium and cells at other angles θ1, θ2 [rad] and distance d [µm]
 * (sets the unit vectors e1, e2). */
void es_compliance_pair_set(es_pair *g, double theta1, double theta2, double d);

/* Self-compliance M_ii = 2 e·[K(0) - K(p(l+X) e)]·e [µm/nN] at extension
 * X [µm] of cell i: depends on X only (doc/model.md §4). */
double es_compliance_self(const es_pair *g, double X);
/* M12 = M21 [µm/nN] at extensions X1, X2 [µm]: the four-term sum below
 * d = far_switch p l, the far-field path at and beyond (the two agree to
 * rounding at the switch). */
double es_compliance_cross(const es_pair *g, double X1, double X2);
/* The four-term sum Σ s t e1·K(r1^s - r2^t)·e2 [µm/nN] (loses about
 * 2 log10(d/l) digits to cancellation for d >> l, doc/model.md §5). */
double es_compliance_cross_direct(const es_pair *g, double X1, double X2);
/* A bound [µm/nN] on the rounding error of the four-term sum at X1, X2
 * [µm] (es_compliance_cross_direct): 16 ε Σ_k (|Kperp (e1·e2)| +
 * |(Kpar - Kperp)(e1·r̂)(e2·r̂)|) over the four pole pairs, the two parts of
 * each term (they may cancel within a term, and the terms cancel in the sum:
 * at d >> l or near a zero of M12's angular factor the bound is >> |M12|);
 * each part carries a few ulps from the pole positions at d >> l,
 * X = r²/4σ² and the Bessel series (test_property measures at most ~1 ε of
 * these sizes over thousands of draws). */
double es_compliance_direct_rounding(const es_pair *g, double X1, double X2);
/* The same for es_compliance_cross: es_compliance_direct_rounding on the
 * four-term sum, 64 ε |M12| on the far-field path (no cancellation) unless
 * the substrate's far path is the four-term sum too (far_is_sum). The
 * direct bound adds 4 times the substrate's kernel_error (a table's). */
double es_compliance_cross_rounding(const es_pair *g, double X1, double X2);
/* M12 at every pair (X1[i], X2[j]), i < n1, j < n2, into M12[i n2 + j]: the
 * same values as es_compliance_cross, with the kernel evaluated in batches. */
void es_compliance_cross_grid(const es_pair *g, int n1, const double *X1, int n2,
                              const double *X2, double *M12);
/* The far-field path [µm/nN]: the mixed second difference as a Gauss-Legendre
 * integral of ∂∂K (doc/model.md §5), free of cancellation; meant for
 * d >~ 5 (l + X) (the default switch d/l = 8). */
double es_compliance_cross_far(const es_pair *g, double X1, double X2);
/* Leading far-field term [µm/nN], doc/model.md (5.1): point dipoles of
 * length l + X_i, exactly ∝ d⁻³; relative error ~((l+X)² + σ²)/d². */
double es_compliance_cross_asymptotic(const es_pair *g, double X1, double X2);
/* M(X1, X2) [µm/nN] as M[0..3] = {M11, M12, M21, M22}, M12 = M21 by
 * construction; X1, X2 in µm (0, 0 for the frozen geometry). */
void es_compliance_matrix(const es_pair *g, double X1, double X2, double M[4]);
/* M(X1[p], X2[p]) for n points p (extensions [µm]) as M[p][0..3], the
 * kernel evaluations of all of them (two self and four cross terms a point)
 * computed as one batch (the substrate type's batch) so that they overlap:
 * bit for bit equal to n calls of es_compliance_matrix. The far-field path
 * (es_compliance_uses_far) is taken as there. */
void es_compliance_matrix_batch(const es_pair *g, int n, const double *X1, const double *X2,
                                double (*M)[4]);
/* Inverse of a 2x2 matrix M (row-major) into Minv [nN/µm for a compliance].
 * ES_EPREMISE (premise ES_PREMISE_SINGULAR_M: "singular compliance matrix
 * ... (cells too close?)") if an entry is not finite or |det| is at the
 * rounding level of its products: the geometry fails the model's premise.
 * Minv is untouched on error. */
es_status es_compliance_inverse(const double M[4], double Minv[4], es_err *err);
/* Dimensionless reaction force F̂ = M⁻¹X/k (k = 2πσ²k' [nN/µm], L0 = 1 µm)
 * with the dynamic M(X1, X2), extensions in µm:
 * self[i] = (M⁻¹)_ii X_i / k, inter[i] = (M⁻¹)_ij X_j / k (j != i).
 * ES_EINVAL if k is not positive and finite; ES_EPREMISE if M is singular
 * (es_compliance_inverse). */
es_status es_compliance_force(const es_pair *g, double k, double X1, double X2,
                              double self[2], double inter[2], es_err *err);

/* 1 when es_compliance_cross takes the far-field path, |d| >= far_switch p l
 * (in units of the resting pole separation: the paper's p = 1 makes it d/l),
 * else 0. */
int es_compliance_uses_far(const es_pair *g);
/* es_compliance_force for a given matrix M [µm/nN] (e.g. the frozen M(0, 0),
 * computed once): self[i] = (M⁻¹)_ii X_i / k, inter[i] = (M⁻¹)_ij X_j / k.
 * Same errors as es_compliance_force. The plain es_compliance_force uses
 * the dynamic M(X1, X2). */
es_status es_compliance_force_matrix(const double M[4], double k, double X1,
                                     double X2, double self[2], double inter[2],
                                     es_err *err);

#endif

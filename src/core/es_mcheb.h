/* es_mcheb: the compliance matrix M(X1, X2) of a pair as piecewise Chebyshev
 * interpolants over a box of extensions, for direct simulations that need M
 * at every stage of every step (doc/model.md §13). M11(X) = M22(X) depends
 * on one extension: [-R, R] is cut into Ks intervals, on each the cubic
 * interpolant at its four Chebyshev points of the first kind. M12 = M21
 * depends on both: [-R, R]² is cut into Kc x Kc square patches, on each the
 * bicubic interpolant at the 4 x 4 tensor points. For M⁻¹ without a
 * division, 1/M11 is interpolated like M11, and h = 1/(1 - M12²/(M11 M22))
 * and q = -M12 h like M12. All are stored as
 * monomials in local coordinates t in [0, 1] (Horner: 3 and 15 multiply-adds a point,
 * instead of the 81 of one global degree-8 tensor series). Each K is the
 * smallest power of two (>= 4; Ks <= 4096, Kc <= 64) whose error, measured
 * against the kernels at each piece's ends, centre and the points halfway
 * between the ends and the centre (the extrema of T4: between the nodes),
 * in both variables for M12 and h, is at most tol times the largest
 * modulus of that function there, or, for M12, q and (M⁻¹)12, the rounding
 * error of the exact M12 itself where that is larger (floor below: at
 * d >> l or near a zero of M12's angular factor the four-term sum cancels,
 * and no interpolant can be closer to it than its own noise). */
#ifndef ES_MCHEB_H
#define ES_MCHEB_H

#include "es_compliance.h"
#include "es_error.h"

#define ES_MCHEB_DEGREE 3 /* of each patch, in each variable */

typedef struct {
  double R;        /* half-width of the box of extensions [µm] */
  int Ks, Kc;      /* intervals of M11, patches per axis of M12 */
  double scale_s, scale_c; /* K / (2R): piece index per µm */
  double *cs;      /* 4 monomial coefficients of M11 per interval, cs[4a + i] [µm/nN] */
  double *rs;      /* the same of 1/M11 [nN/µm] */
  double *cc;      /* 16 of M12 per patch (a, b), coefficient of u^i v^j at
                    * cc[16 (a Kc + b) + ES_MCHEB_AT(i, j)] */
  double *ch;      /* the same of h = 1/(1 - M12²/(M11 M22)) [1] */
  double *cq;      /* the same of q = -M12 h [µm/nN] */
  double error;    /* the largest measured relative error (M, M⁻¹); for M12, q and
                    * (M⁻¹)12 relative to max(tol, floor), in units of it times tol */
  double floor;    /* es_compliance_cross_rounding relative to the largest |M12|, at the
                    * box's corners and centre: the accuracy M12 reaches at most */
  int box_inside;  /* 1 when every cell keeps l + X > 1e-3 l inside the box */
  /* where the pieces cannot reach tol (Kc = 64): one global Chebyshev series
   * of degree gps (M11) and gpc (M12, in each variable) on the box instead */
  int global, gps, gpc;
  double *gcs, *gcc;
  double tol;      /* the tolerance asked */
} es_mcheb;

/* Fits M for pair g on [-R, R]² (R > 0 [µm]) to relative error tol
 * (1e-15 <= tol < 1). ES_EINVAL for a bad R or tol; ES_EFAIL when the
 * largest K does not reach tol (the message names the entry and the error reached);
 * ES_ENOMEM. f is empty on error; free with es_mcheb_free. */
es_status es_mcheb_fit(es_mcheb *f, const es_pair *g, double R, double tol, es_err *err);
/* M at (X1, X2) [µm] into M[4] (row-major, M[1] = M[2]) from the patches;
 * returns 0, or 1 (M untouched) when a point lies outside the box. */
int es_mcheb_matrix(const es_mcheb *f, double X1, double X2, double M[4]);

/* M⁻¹ at (X1, X2) [µm] into Mi[4] [nN/µm] from the patches without a
 * division: (M⁻¹)11 = h/M11, (M⁻¹)22 = h/M22, (M⁻¹)12 = q/(M11 M22);
 * 0, or 1 (Mi untouched) outside the box. */
int es_mcheb_inverse(const es_mcheb *f, double X1, double X2, double Mi[4]);

/* The global series' M and M⁻¹ (a division) with es_mcheb_matrix's
 * contract: for the inline evaluators' rare fallback. */
int es_mcheb_global_matrix(const es_mcheb *f, double X1, double X2, double M[4]);
int es_mcheb_global_inverse(const es_mcheb *f, double X1, double X2, double Mi[4]);

/* The piece of each extension and the local coordinates t in [0, 1] there
 * (self: us, vs; cross: u, v), and the pieces' offsets in the tables. */
#define ES_MCHEB_LOCATE(f, X1, X2)                                                       \
  double s1_ = ((X1) + (f)->R) * (f)->scale_s, s2_ = ((X2) + (f)->R) * (f)->scale_s;     \
  double c1_ = ((X1) + (f)->R) * (f)->scale_c, c2_ = ((X2) + (f)->R) * (f)->scale_c;     \
  int i1_ = (int)s1_, i2_ = (int)s2_, a_ = (int)c1_, b_ = (int)c2_;                      \
  if (i1_ > (f)->Ks - 1) i1_ = (f)->Ks - 1; /* X = R */                                  \
  if (i2_ > (f)->Ks - 1) i2_ = (f)->Ks - 1;                                              \
  if (a_ > (f)->Kc - 1) a_ = (f)->Kc - 1;                                                \
  if (b_ > (f)->Kc - 1) b_ = (f)->Kc - 1;                                                \
  double us = s1_ - i1_, vs = s2_ - i2_, u = c1_ - a_, v = c2_ - b_;                     \
  size_t o1_ = 4 * (size_t)i1_, o2_ = 4 * (size_t)i2_, oc_ = 16 * ((size_t)a_ * (f)->Kc + b_); \
  double us2 = us * us, vs2 = vs * vs, u2 = u * u, v2 = v * v

/* the evaluators are meant to be inlined into the simulations' steppers */
#if defined(__GNUC__)
#define ES_MCHEB_INLINE static inline __attribute__((always_inline))
#else
#define ES_MCHEB_INLINE static inline
#endif

/* Where a patch keeps the coefficient of u^i v^j: pairs of rows (i = 0, 1
 * and 2, 3) side by side for each j, so that two rows go in one SSE2
 * vector. */
#define ES_MCHEB_AT(i, j) (4 * (j) + 2 * ((i) / 2) + (i) % 2)

/* Estrin's form of the cubics: two independent halves, a short chain of
 * latencies (the simulations wait for M at every stage). */
ES_MCHEB_INLINE double es_mcheb_cubic(const double *p, double u, double u2) {
  return (p[1] * u + p[0]) + (p[3] * u + p[2]) * u2;
}
#if defined(__GNUC__)
typedef double es_mcheb_v2d __attribute__((vector_size(16)));
typedef long long es_mcheb_v2i __attribute__((vector_size(16)));
#endif
/* Σ c_ij u^i v^j: each row r_i = Σ_j c_ij v^j by es_mcheb_cubic, then
 * (r1 u + r0) + (r3 u + r2) u²; two rows a vector (each lane rounds as the
 * scalar code). */
ES_MCHEB_INLINE double es_mcheb_bicubic(const double *c, double u, double u2, double v, double v2) {
#if defined(__GNUC__)
  const es_mcheb_v2d *V = (const es_mcheb_v2d *)c;
  es_mcheb_v2d vv = {v, v}, ww = {v2, v2}, uu = {u, u};
  es_mcheb_v2d R01 = (V[2] * vv + V[0]) + (V[6] * vv + V[4]) * ww; /* r0, r1 */
  es_mcheb_v2d R23 = (V[3] * vv + V[1]) + (V[7] * vv + V[5]) * ww; /* r2, r3 */
  es_mcheb_v2d A = __builtin_shuffle(R01, R23, (es_mcheb_v2i){0, 2});
  es_mcheb_v2d B = __builtin_shuffle(R01, R23, (es_mcheb_v2i){1, 3});
  es_mcheb_v2d T = B * uu + A;
  return T[0] + T[1] * u2;
#else
  double r[4];
  for (int i = 0; i < 4; i++)
    r[i] = (c[ES_MCHEB_AT(i, 1)] * v + c[ES_MCHEB_AT(i, 0)]) +
           (c[ES_MCHEB_AT(i, 3)] * v + c[ES_MCHEB_AT(i, 2)]) * v2;
  return (r[1] * u + r[0]) + (r[3] * u + r[2]) * u2;
#endif
}

/* es_mcheb_matrix and es_mcheb_inverse for the inner loops of the
 * simulations (inlined there). */
ES_MCHEB_INLINE int es_mcheb_matrix_inline(const es_mcheb *f, double X1, double X2, double M[4]) {
  if (f->global) return es_mcheb_global_matrix(f, X1, X2, M);
  if (!(X1 >= -f->R && X1 <= f->R) || !(X2 >= -f->R && X2 <= f->R)) return 1;
  ES_MCHEB_LOCATE(f, X1, X2);
  M[0] = es_mcheb_cubic(f->cs + o1_, us, us2);
  M[3] = es_mcheb_cubic(f->cs + o2_, vs, vs2);
  M[1] = M[2] = es_mcheb_bicubic(f->cc + oc_, u, u2, v, v2);
  return 0;
}

ES_MCHEB_INLINE int es_mcheb_inverse_inline(const es_mcheb *f, double X1, double X2, double Mi[4]) {
  if (f->global) return es_mcheb_global_inverse(f, X1, X2, Mi);
  if (!(X1 >= -f->R && X1 <= f->R) || !(X2 >= -f->R && X2 <= f->R)) return 1;
  ES_MCHEB_LOCATE(f, X1, X2);
  double r1 = es_mcheb_cubic(f->rs + o1_, us, us2), r2 = es_mcheb_cubic(f->rs + o2_, vs, vs2);
  double h = es_mcheb_bicubic(f->ch + oc_, u, u2, v, v2);
  double q = es_mcheb_bicubic(f->cq + oc_, u, u2, v, v2);
  Mi[0] = r1 * h;
  Mi[3] = r2 * h;
  Mi[1] = Mi[2] = q * (r1 * r2);
  return 0;
}

void es_mcheb_free(es_mcheb *f);

#endif

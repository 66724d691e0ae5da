/* es_decay: ΔΓ against the distance d for the orientations of the paper's
 * scenes A, B, C, with the exact far-field asymptote C/d^n obtained from the
 * substrate's point-dipole compliance (the half-space: n = 3), and local
 * log-slopes (doc/model.md §14). A substrate without a point-dipole law (a
 * layer: es_substrate far_power 0) has no asymptote (NaN); on a layer of
 * finite thickness h the law beyond d = 2h is fitted instead (doc/layer.md
 * §12). */
#ifndef ES_DECAY_H
#define ES_DECAY_H

#include "es_error.h"
#include "es_limitcycle.h"
#include "es_compliance.h"
#include "es_gamma.h"
#include "es_prc.h"

#define ES_DECAY_SCENES 3

typedef struct {
  int nd;
  double *d;                              /* log-spaced distances [µm] */
  double *dGamma[ES_DECAY_SCENES];        /* A, B, C */
  double *far_field[ES_DECAY_SCENES];     /* C_s / d³ */
  double *slope[ES_DECAY_SCENES];         /* d ln ΔΓ / d ln d */
  double far_constant[ES_DECAY_SCENES];   /* C_s = lim ΔΓ d^n [µm^n] (NaN: no law) */
  double fit_slope[ES_DECAY_SCENES];      /* least-squares slope, upper third */
  int far_power;                          /* n of the asymptote; 0: none */
  /* a layer of finite h: the relative error of ΔΓ from the kernel's (M12's
   * error bound over |M12| at X = 0; NULL otherwise), and the least-squares
   * fit ln ΔΓ = c - rate d/h - power ln(d/h) over the distances d >= 4h
   * whose kernel error is <= ES_DECAY_FIT_ERROR (NaN if fewer than 4) */
  double *kernel_error[ES_DECAY_SCENES];
  double exp_rate[ES_DECAY_SCENES], exp_power[ES_DECAY_SCENES], exp_const[ES_DECAY_SCENES];
  int exp_points[ES_DECAY_SCENES];
  double exp_from, exp_to[ES_DECAY_SCENES]; /* the fitted range [µm] */
} es_decay;

/* The fit of the layer's law starts at d = ES_DECAY_FIT_FROM h (below, the
 * local rate -d ln ΔΓ/d(d/h) still falls steeply: 1.0-1.6 at 2h), and takes
 * the distances whose kernel error (relative to ΔΓ) is at most
 * ES_DECAY_FIT_ERROR. */
#define ES_DECAY_FIT_FROM 4.0
#define ES_DECAY_FIT_ERROR 1e-4

/* The orientations θ1, θ2 [rad] of scene s (0, 1, 2 for A, B, C; no other
 * value). */
void es_decay_scene_angles(int s, double *theta1, double *theta2);
/* ΔΓ of the three scenes at nd >= 2 log-spaced distances from d_min to
 * d_max [µm] (0 < d_min < d_max, both endpoints exact) for the pair's medium
 * and cell length and the given coupling, with C_s, local and fitted
 * slopes. Fills out (free with es_decay_free). ES_EINVAL if the range is
 * empty or the cells overlap at d_min; ES_ENOMEM; errors of
 * es_gamma_compute(_custom). out is zeroed on error. */
es_status es_decay_compute(const es_pair *pair, const es_gamma_config *coupling,
                           const es_limitcycle *lc, const es_prc *z, double d_min,
                           double d_max, int nd, es_decay *out, es_err *err);
/* C_s alone for orientations θ1, θ2 [rad]: ΔΓ of the far-field coupling
 * scaled by d³ [µm³ per unit time]. Errors of es_gamma_workspace_alloc and
 * es_gamma_compute_custom (ES_EFAIL if a self-compliance is not
 * positive). */
es_status es_decay_far_constant(const es_pair *pair, const es_gamma_config *coupling,
                                const es_limitcycle *lc, const es_prc *z, double theta1,
                                double theta2, double *C, es_err *err);
/* Frees the arrays and zeroes out. */
void es_decay_free(es_decay *out);

#endif

/* es_statemap: the paper's orientation-dependent state map at one distance,
 * θ1 on [0, π/2] and θ2 on [0, π] (endpoints included), in parallel with
 * OpenMP; each cell (one of each mirror orbit; the others are copied) is
 * computed independently into its own slot, so the result is the same bit
 * for bit at any thread count (doc/model.md §9). */
#ifndef ES_STATEMAP_H
#define ES_STATEMAP_H

#include "es_error.h"
#include "es_limitcycle.h"
#include "es_compliance.h"
#include "es_gamma.h"
#include "es_model.h"
#include "es_prc.h"

typedef struct {
  int n1, n2;
  double d;
  double *theta1, *theta2;   /* n1, n2 */
  signed char *state;        /* n1 x n2, row-major: es_state (0 in-phase, 1 anti, 2 intermediate, 3 multistable) */
  signed char *n_stable;     /* n1 x n2: number of stable roots (capped at 127) */
  double *dGamma, *dphi_star;/* n1 x n2 */
  signed char *model;        /* n1 x n2: tier used (es_model), only with p->model set */
  double *model_error;       /* n1 x n2: its error estimate (relative to ΔΓ) */
  long counts[ES_STATE_COUNT];
} es_statemap;

/* The orientation grid of the maps (es_statemap and es_energy_map share it,
 * so that their cells correspond one to one): θ1 = (π/2) i/(n1 - 1) and
 * θ2 = π j/(n2 - 1) [rad] into newly allocated *theta1 (n1) and *theta2
 * (n2); free() both. ES_EINVAL if n1 or n2 < 2, ES_ENOMEM (then both NULL). */
es_status es_statemap_grid_alloc(int n1, int n2, double **theta1, double **theta2, es_err *err);

/* progress: called from one thread with the fraction done (may be NULL). */
typedef void (*es_progress_fn)(void *ctx, double fraction);

/* What a map is computed with. */
typedef struct {
  es_pair pair;             /* medium, cell length, far switch (angles, d set per cell) */
  es_gamma_config coupling;
  int use_model;            /* 1: the model tier below chooses per cell (es_model) */
  es_model model;
  double tolerance;         /* declared relative error of the auto tier */
  int no_symmetry;          /* 1: compute every cell (0: mirror cells are copied) */
} es_statemap_config;

/* The map at distance d [µm] on n1 x n2 >= 2 x 2 angles (θ1_i = (π/2) i/(n1-1),
 * θ2_j = π j/(n2-1)) for the cycle lc and its Z, with the coupling of cfg.
 * progress may be NULL. Fills map (free with es_statemap_free). ES_EINVAL if
 * the grid is too small or the cells overlap at d (collinear, the closest
 * approach); ES_ENOMEM naming the size; otherwise the first error of a
 * cell's es_gamma_compute / es_model_compute. map is zeroed on error. */
es_status es_statemap_compute(const es_statemap_config *cfg, const es_limitcycle *lc,
                              const es_prc *z, double d, int n1, int n2,
                              es_progress_fn progress, void *ctx, es_statemap *map,
                              es_err *err);
/* Frees the arrays and zeroes map. */
void es_statemap_free(es_statemap *map);

#endif

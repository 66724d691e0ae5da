/* es_culture: a dish of cells. N Rayleigh cells at positions r_i, with
 * orientations α_i (lab frame) and lengths l_i, on one substrate; at first
 * order in the coupling their phases obey the pair network
 *   dφ_i/dτ = w_i [Ω_i + Σ_j H_ij(φ_j − φ_i)],
 * where H_ij is the Γ1 of the pair (i, j) in the frame of the line joining
 * them (es_gamma), Ω_i the cell's own frequency with its self-response and w_i
 * its intrinsic frequency factor (doc/culture.md). Each pair takes one of
 * three tiers, by distance:
 *   near  (d < d_far): the full pair from es_gamma (dynamic geometry: its own
 *         Fourier coefficients; frozen: the exact m_ij times one universal
 *         function);
 *   far   (d_far <= d < cutoff): the far-field asymptote, exactly separable,
 *         w_ij Σ_ab U_ia U_jb C_ab(Δφ) with w_ij ∝ d⁻³ and a few universal
 *         functions C_ab of the cycle;
 *   cut   (d >= cutoff): neglected, with a bound on the tail.
 * d_far is chosen by a tolerance on probes against the near tier.
 *
 * The network is integrated on tiles: cells are binned into square tiles of
 * side >= cutoff, a decomposition gives each of `size` parts (MPI ranks) a
 * contiguous range of tiles, and each part holds its own cells and a halo
 * (the cells of the adjacent tiles). Every sum runs over a cell's neighbours
 * in global index order and every pair is built in its canonical frame
 * (lower index first), so the numbers are the same whoever computes them:
 * the same bytes at any number of parts and threads. The communication goes
 * through a type table (es_culture_comm_type); this module holds no MPI.
 *
 * Units: lengths µm, angles rad, time 1/ω, phases rad, densities cells/mm². */
#ifndef ES_CULTURE_H
#define ES_CULTURE_H

#include <stddef.h>
#include <stdint.h>

#include "es_compliance.h"
#include "es_error.h"
#include "es_gamma.h"
#include "es_limitcycle.h"
#include "es_prc.h"

/* ---- cells -------------------------------------------------------------- */
typedef struct {
  size_t n;
  double *x, *y;  /* centre [µm] */
  double *theta;  /* orientation of the long axis against the x axis [rad] */
  double *l;      /* resting length [µm] */
  double *minor;  /* minor axis [µm] for drawing; NAN when unknown */
  double *omega;  /* intrinsic frequency factor w_i (1: the model's cell) */
  double *phi0;   /* initial phase [rad] */
} es_culture_cells;

/* Allocates n cells (all fields zero, minor NAN, omega 1). ES_ENOMEM. */
es_status es_culture_cells_alloc(es_culture_cells *c, size_t n, es_err *err);
/* Frees and zeroes (NULL: no-op). */
void es_culture_cells_free(es_culture_cells *c);

/* What es_culture_check found wrong with cells (i, and j for a pair). */
typedef enum {
  ES_CULTURE_FINE = 0,
  ES_CULTURE_NOT_FINITE, /* a value of cell i is NaN or infinite */
  ES_CULTURE_BAD_VALUE,  /* l_i <= 0 or w_i <= 0 */
  ES_CULTURE_DUPLICATE,  /* cell j repeats cell i (same centre, angle, length) */
  ES_CULTURE_OVERLAP     /* cells i and j overlap */
} es_culture_defect;
/* Checks the cells of a dish for the model: finite values, l > 0, w > 0, no
 * duplicate and no overlap. Cells overlap (the model's premise,
 * es_compliance_check_separation) when their pole segments, of length p l_i
 * (p the pole span of tmpl), come within 2σ. Uses a cell list: O(n). On a
 * defect returns ES_EINVAL with *kind, *i and *j (i < j for pairs; the
 * lowest i found, then the lowest j) set and a message naming the cells by
 * index; the reader turns them into row numbers. */
es_status es_culture_check(const es_culture_cells *c, const es_pair *tmpl, es_culture_defect *kind,
                           size_t *i, size_t *j, es_err *err);

/* A random culture: n cells in a square of side sqrt(n/density) mm,
 * hard-core (placed one by one, a candidate overlapping a placed cell by
 * the rule of es_culture_check is drawn again), orientations 2(θ − θ̄) from
 * a von Mises distribution whose mean resultant is the nematic order
 * S = ⟨cos 2(θ − θ̄)⟩ (θ̄ = 0), length l, initial phases uniform; GSL's
 * mt19937 from seed. ES_EINVAL (naming --density, --order or --generate) if
 * a value is out of range or the hard core cannot be met (the density is
 * beyond what random sequential placement reaches). *order_realised: the
 * order of the drawn angles. */
typedef struct {
  size_t n;
  double density;   /* cells/mm² */
  double order;     /* S in [0, 1] */
  double l;         /* cell length [µm] */
  unsigned long seed;
} es_culture_generator;
es_status es_culture_generate(const es_culture_generator *g, const es_pair *tmpl,
                              es_culture_cells *c, double *order_realised, es_err *err);
/* Initial phases uniform on [0, 2π) (GSL mt19937 from seed). */
void es_culture_draw_phases(es_culture_cells *c, unsigned long seed);
/* Frequency factors w_i = 1 + spread g_i, g_i standard normal truncated at
 * |g| <= 4 (spread <= 0.2 keeps w_i >= 0.2), from seed. */
void es_culture_draw_omega(es_culture_cells *c, double spread, unsigned long seed);
/* Nematic order |⟨e^{2iθ}⟩| of the orientations. */
double es_culture_nematic_order(const es_culture_cells *c);
/* Mean resultant I1(κ)/I0(κ) of a von Mises distribution, and its inverse
 * (S in [0, 1); S = 0 gives 0). */
double es_culture_vonmises_order(double kappa);
double es_culture_vonmises_kappa(double S);

/* ---- the coupling -------------------------------------------------------- */
typedef struct {
  es_pair pair;         /* template: medium, reference l, far switch, pole span */
  double k;             /* stiffness [nN/µm] */
  es_geometry geometry; /* frozen or dynamic poles */
  double scale;         /* factor on the interaction (1: the model) */
  double tolerance;     /* far tier and harmonics: error relative to the pair's scale */
  double cutoff;        /* [µm]; <= 0: chosen (see es_culture_net_build) */
  int self_shift;       /* 1: Ω_i with the second-order self term of its neighbours */
  double D;             /* noise on each velocity equation [1/ω] (0: none) */
  unsigned long seed;   /* noise streams */
} es_culture_config;

/* What the tiers cost and how good they are (filled by the build; the sums
 * over parts by es_culture_net_stats). */
typedef struct {
  double d_far;          /* near/far switch [µm] */
  double cutoff;         /* [µm] */
  double far_error;      /* probe-measured error of the far tier at d_far, relative */
  double harmonic_error; /* truncation of the series, relative, max over the universal
                          * functions and the near pairs */
  double cheb_error;     /* of the u_i expansion (dynamic, several lengths); 0 otherwise */
  double tail_bound;     /* bound on the neglected tail of one cell [rad/τ] */
  double tail_relative;  /* tail_bound over the mean cell's coupling sum Σ_j max|H_ij| */
  double coupling_max;   /* max_i Σ_j max|H_ij| [rad/τ] */
  double kappa_collective; /* max_i s Σ_j |m_ij| / k: the collective weak-coupling measure */
  double self_shift_max; /* max_i |δΩ_i| [rad/τ] */
  double density_max;    /* largest tile density [cells/mm²] */
  int harmonics;         /* highest harmonic kept */
  int nactive;           /* harmonics kept (nonzero ones) */
  int ncomponents;       /* universal components nb (1, or P+1 for several lengths) */
  long near_pairs, far_pairs; /* entries of this part's lists (each pair twice) */
  long pairs_built_near, pairs_built_far; /* pair computations done by this part */
  double seconds_near, seconds_far; /* CPU seconds of those (this part, all threads) */
  size_t bytes;          /* memory of this part's network */
} es_culture_stats;

/* ---- decomposition and communication ------------------------------------- */
typedef struct es_culture_net es_culture_net;

/* The exchange pattern of a part: for each other part q, the local cells
 * sent to it and the halo slots received from it (both in tile order). */
typedef struct {
  int npeers;
  int *peer;              /* part numbers */
  int *send_count, *recv_count;
  int **send_local, **recv_local; /* local indices */
} es_culture_halo;

/* How parts talk: every function is collective (all parts call it in the
 * same order). The serial table does nothing but copy. */
typedef struct {
  const char *name;
  /* values[local] for the halo cells (stride doubles a cell) from their owners */
  es_status (*exchange)(void *ctx, const es_culture_halo *h, double *values, int stride,
                        es_err *err);
  /* concatenation in part order: counts[q] doubles from part q at displs[q] */
  es_status (*allgatherv)(void *ctx, const double *mine, int n, double *all, const int *counts,
                          const int *displs, es_err *err);
  /* the maximum over parts (exact) */
  double (*max)(void *ctx, double v);
  /* the sum over parts of longs and doubles (statistics only) */
  void (*sum)(void *ctx, double *v, int n);
} es_culture_comm_type;

typedef struct {
  const es_culture_comm_type *type;
  void *ctx;
  int rank, size;
} es_culture_comm;
extern const es_culture_comm_type es_culture_comm_serial;

/* Builds the part comm->rank of comm->size of the network of cells c (all
 * cells, the same on every part; checked): tiles, ownership, halo, the
 * universal functions, the tier distances (probes at the shortest pair
 * distance of the dish and beyond), Ω_i and the pair lists of the owned
 * cells (OpenMP over cells). The cutoff, unless given, is
 * max(2 d_far, 8/√ρ) with ρ the dish's mean density, at most the dish's
 * diameter. lc and z: the cycle and its phase sensitivity (kept by
 * reference: they must outlive the network); cheb the Chebyshev degree of
 * es_gamma. ES_EINVAL for bad cells or parameters, errors of es_gamma;
 * ES_ENOMEM. */
es_status es_culture_net_build(es_culture_net **out, const es_culture_cells *c,
                               const es_culture_config *cfg, const es_limitcycle *lc,
                               const es_prc *z, int cheb, const es_culture_comm *comm,
                               es_err *err);
void es_culture_net_free(es_culture_net *net);
/* The statistics of the build (per part; es_culture_net_stats_total sums
 * counts and takes maxima over parts). */
const es_culture_stats *es_culture_net_stats(const es_culture_net *net);
void es_culture_net_stats_total(const es_culture_net *net, const es_culture_comm *comm,
                                es_culture_stats *total);
/* Owned cells of this part and their global indices (in tile order). */
size_t es_culture_net_owned(const es_culture_net *net, const size_t **global);
/* Ω_i (without w_i) of every cell [rad/τ] into omega[n] (global order;
 * collective). */
es_status es_culture_net_omega(const es_culture_net *net, const es_culture_comm *comm,
                               double *omega, es_err *err);

/* ---- integration ------------------------------------------------------------ */
typedef struct {
  double t;      /* time [1/ω] */
  double h;      /* next step (adaptive) */
  double *phi;   /* local cells: owned, then halo (unwrapped phases) */
  double *k1;    /* derivative at t (FSAL) */
  long steps, rejected, evaluations;
  int have_k1;
} es_culture_state;

/* The state at t = 0 from the cells' phi0 (its arrays sized for the
 * part). ES_ENOMEM. */
es_status es_culture_state_init(const es_culture_net *net, const es_culture_cells *c,
                                es_culture_state *st, es_err *err);
void es_culture_state_free(es_culture_state *st);
/* Sets the phases of all cells (global order, e.g. from a checkpoint) and
 * the time and step; the halo is taken from the same array. */
void es_culture_state_set(const es_culture_net *net, es_culture_state *st, const double *phi_all,
                          double t, double h, long steps);
/* Advances to exactly t_end: without noise Dormand-Prince 5(4) with the
 * step chosen by the local error, max over cells ≤ atol [rad] (the same
 * step on every part); with noise (cfg.D > 0) stochastic Heun at the fixed
 * step dt, the increments from a counter-based stream of (seed, cell,
 * step), independent of the decomposition. Collective. ES_EFAIL if the
 * step falls below 1e-9 (t_end − t) or the state is not finite. */
es_status es_culture_advance(es_culture_net *net, const es_culture_comm *comm,
                             es_culture_state *st, double t_end, double atol, double dt,
                             es_err *err);
/* Kuramoto order R e^{iψ} = (1/N) Σ e^{iφ_j}: per-tile sums added in tile
 * order (the same bytes at any decomposition). Collective. */
es_status es_culture_order(const es_culture_net *net, const es_culture_comm *comm,
                           const es_culture_state *st, double *R, double *psi, es_err *err);
/* The owned phases of every part into all[n] in global order. Collective. */
es_status es_culture_gather(const es_culture_net *net, const es_culture_comm *comm,
                            const double *local, double *all, es_err *err);
/* The right-hand side at the current phases into dphi (owned cells; the
 * halo of phi must be current). For tests and the drift-rate check. */
void es_culture_rhs(const es_culture_net *net, const double *phi, double *dphi);

/* ---- analysis (serial, on gathered arrays) ------------------------------------ */
/* Local order r_i = |Σ_{j: |r_j − r_i| <= radius} e^{iφ_j}| / count (cell i
 * included). */
es_status es_culture_local_order(const es_culture_cells *c, const double *phi, double radius,
                                 double *r, es_err *err);
/* Frequency-locked clusters: connected components of the pairs within
 * radius whose mean frequencies differ by less than tol [rad/τ]. labels[i]
 * (0-based, in order of the lowest cell), *ncl components (singletons
 * included), *largest cells in the largest. */
es_status es_culture_clusters(const es_culture_cells *c, const double *freq, double radius,
                              double tol, double *labels, size_t *ncl, size_t *largest,
                              es_err *err);
/* Median distance to the nearest other cell [µm]. */
double es_culture_nearest_median(const es_culture_cells *c);
/* The first time from which R stays at or above threshold to the end of
 * the record (linear interpolation of the crossing); INFINITY if R[n-1] is
 * below; t[0] if it never drops below. */
double es_culture_sync_time(const double *t, const double *R, size_t n, double threshold);

/* ---- the direct simulation of N cells (es_culture_dns.c) --------------------- */
/* The N x N compliance of the cells at extensions X [µm] (NULL: 0, the
 * frozen geometry) into M[n*n], row-major: M_ii the self-compliance of cell
 * i, M_ij the cross-compliance of the pair (i, j) in the frame of the line
 * joining them (superposition: the pair formula). */
void es_culture_compliance(const es_culture_cells *c, const es_pair *tmpl, const double *X,
                           double *M);
typedef struct {
  double tmax;       /* [1/ω] */
  size_t nsave;      /* saved times, equally spaced on [0, tmax] (>= 2) */
  double rtol;       /* rk8pd tolerance */
} es_culture_dns_config;
/* Integrates the N cells (x_i' = w_i y_i, y_i' = w_i [μ(1 − y_i²) y_i − x_i − F̂_i],
 * F̂ = self + s·interaction parts of M⁻¹X/k, M the N x N compliance, frozen
 * or dynamic as cfg->geometry) from the cycle states at phi0, and reads
 * each cell's phase at the saved times as the phase on the cycle lc of the
 * point with the state's polar angle (exact on the cycle), unwrapped:
 * phase[i*nsave + s]. N <= 64. ES_EINVAL (too many cells, noise), ES_EFAIL
 * (M singular or not positive definite, integration failure), ES_ENOMEM. */
es_status es_culture_dns_run(const es_culture_cells *c, const es_culture_config *cfg,
                             const es_limitcycle *lc, const es_culture_dns_config *d,
                             double *t, double *phase, long *steps, es_err *err);

#endif

/* es_sweep: parameter sweeps of the phase reduction or of direct simulations
 * over a grid of up to ES_SWEEP_AXES axes, cut into tiles of a fixed number
 * of points. A tile is the unit of work and of checkpointing: its results
 * depend only on the parameters and the points it holds, so the assembled
 * result is the same bit for bit whoever computes which tile (any number of
 * MPI ranks or threads, a restart from a checkpoint). This module holds no
 * MPI: bin/sweep distributes the tiles.
 *
 * Grid: the points are the product of the axes, the first axis slowest
 * (row-major); point i has axis values axis[a].values[idx_a(i)].
 * Checkpoint tile files (DIR/tile-NNNNNN.bin): a header with a key (a hash
 * of everything the results depend on: parameters, axes, method, tile size,
 * program version), the tile index and sizes, the values, and a checksum of
 * it all; written atomically. A file whose key, sizes or checksum do not
 * match is recomputed, never merged. */
#ifndef ES_SWEEP_H
#define ES_SWEEP_H

#include <stddef.h>
#include <stdint.h>

#include "es_error.h"
#include "es_h5.h"
#include "es_params.h"
#include "es_stage.h"

#define ES_SWEEP_AXES 4
#define ES_SWEEP_RUNS 16

typedef enum { ES_SWEEP_PHASE = 0, ES_SWEEP_DNS = 1 } es_sweep_method;

typedef enum {
  ES_AXIS_THETA1, ES_AXIS_THETA2, ES_AXIS_D, ES_AXIS_D_OVER_L, ES_AXIS_MU, ES_AXIS_NU,
  ES_AXIS_SIGMA, ES_AXIS_COUPLING_SCALE, ES_AXIS_KINDS
} es_axis_kind;

typedef struct {
  es_axis_kind kind;
  char name[24];       /* as given: theta1, d-over-l, ... */
  double start, stop;  /* inclusive ends (radians for angles) */
  int count;
} es_sweep_axis;

typedef struct {
  es_params base;                 /* everything the axes do not set */
  es_sweep_method method;
  int naxes;
  es_sweep_axis axis[ES_SWEEP_AXES];
  size_t npoints;
  int tile;                       /* points per tile */
  size_t ntiles;
  int nruns;                      /* dns: initial phase differences per point */
  double dphi0[ES_SWEEP_RUNS];    /* [rad] */
  uint64_t key;                   /* of the checkpoint tiles */
} es_sweep;

/* Values stored per point: phase: dGamma, dphi_star, Omega, state, n_stable;
 * dns adds, per run, final_dphi, sync_time, the run's state (its locked
 * state by the criterion es_lock, or ES_SWEEP_DRIFTING, or -2: broke down;
 * -1: not locked, only without a criterion), drift_rate (dΔφ/dt at the
 * end), phase_model_rate (Γ there), t_end (where the run stopped: the
 * lock, a 2π drift or the cap tmax), its cost in RK4 steps and the measured
 * slope dR/dΔφ, and per point the fraction of runs that lock where the
 * phase model's flow from the same Δφ0 ends (within 0.1 rad) and whether
 * M came from the interpolants (1) or the kernels (0: asked for, or where
 * the interpolants cannot reach 1e-12). */
#define ES_SWEEP_DRIFTING (-3.0)
size_t es_sweep_values_per_point(const es_sweep *w);

/* Parses "NAME=START:STOP:COUNT" (angles in radians or with the deg suffix;
 * COUNT >= 1; START = STOP needs COUNT = 1). ES_EINVAL naming --axis. */
es_status es_sweep_parse_axis(const char *text, es_sweep_axis *a, es_err *err);
/* Parses a comma-separated list of initial phase differences [rad, or deg]. */
es_status es_sweep_parse_runs(const char *text, es_sweep *w, es_err *err);
/* Completes w after the axes, runs and base parameters are set: checks
 * them (duplicate axes, d with d-over-l, an axis against -i, too many
 * points), the tile size (tile <= 0: the method's default) and the key. */
es_status es_sweep_init(es_sweep *w, es_err *err);
/* Applies the axis values of point i to a copy of the base parameters. */
void es_sweep_point_params(const es_sweep *w, size_t i, es_params *p);

/* One evaluator a process (it caches the cycle while μ stays the same). */
typedef struct es_sweep_worker es_sweep_worker;
es_status es_sweep_worker_alloc(es_sweep_worker **out, const es_sweep *w, es_err *err);
void es_sweep_worker_free(es_sweep_worker *k);
/* Computes the points of tile t into values[(i - first) * vpp + v] (vpp =
 * es_sweep_values_per_point). A point the premise check or the geometry
 * refuses gets NaN values and state -2 (not computed), not an error. */
es_status es_sweep_compute_tile(es_sweep_worker *k, size_t t, double *values, es_err *err);
/* The cost model of point i: the RK4 steps its dns runs would take by the
 * phase model (es_dns_predict_cost, summed; 0 for a phase sweep) into
 * *steps, and whether the point is computed at all (*computed: 0 where it
 * is marked, see es_sweep_compute_tile). */
es_status es_sweep_predict_point(es_sweep_worker *k, size_t i, double *steps, int *computed,
                                 es_err *err);
/* Points of tile t: [*first, *first + *n). */
void es_sweep_tile_range(const es_sweep *w, size_t t, size_t *first, size_t *n);

/* Checkpoint files. load sets *loaded = 1 when DIR holds a complete, matching
 * tile t (values filled), 0 otherwise (missing, stale or damaged: recompute);
 * it fails (ES_EINVAL) on a tile that is not a regular file (a FIFO, a
 * device), which the sweep could neither read nor replace. */
es_status es_sweep_checkpoint_load(const es_sweep *w, const char *dir, size_t t,
                                   double *values, int *loaded, es_err *err);
es_status es_sweep_checkpoint_store(const es_sweep *w, const char *dir, size_t t,
                                    const double *values, es_err *err);

/* What a simulation sweep found, over the points that were computed. */
typedef struct {
  size_t computed;            /* points with a result (not refused) */
  double agree_all;           /* fraction whose every run ends where the phase model does */
  double agree_mean;          /* mean over points of the fraction of such runs */
  double multistable;         /* fraction whose locked runs end on >= 2 attractors (0.1 rad apart) */
  double intermediate;        /* fraction with a run locked to an intermediate state */
  double not_locked;          /* fraction with a run without a verdict (no criterion) */
  double drifting;            /* fraction with a run declared drifting (state_dns -3) */
  double runs_drifting;       /* fraction of the computed runs declared drifting */
  double drift_rel_median;    /* median over drifting runs of |drift_rate/phase_model_rate - 1| */
  double cost_steps;          /* RK4 steps of all runs */
  double points_kernels;      /* computed points whose M came from the kernels */
  double broke_down;          /* fraction with a run where the model broke down on the way
                               * (a cell's poles met, or the run went away): state_dns -2 */
  double phase_multistable;   /* fraction the phase reduction gives >= 2 stable roots */
} es_sweep_summary;

/* Summary of a dns sweep's assembled values (zeros for a phase sweep). */
void es_sweep_summarize(const es_sweep *w, const double *values, es_sweep_summary *s);
/* The summary as named values, for the output's attributes (to_file) and
 * the result lines (points_computed printed as an integer). */
#define ES_SWEEP_SUMMARY_VALUES 13
void es_sweep_summary_values(const es_sweep_summary *sm, int to_file, es_stage_value *v);

/* Writes the assembled result (values of all points, in point order) to the
 * open output: /axes/<name> [unit], /grid_shape, and one dataset a result
 * (rank 1 over points, or rank 2 points x runs). */
es_status es_sweep_write(const es_sweep *w, const double *values, es_h5 *h, es_err *err);

#endif

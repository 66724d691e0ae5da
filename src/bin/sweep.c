/* sweep: the phase reduction (--method phase) or direct simulations
 * (--method dns) over a grid of parameters, the tiles of the grid spread
 * over MPI ranks (and OpenMP threads within a rank); restartable from
 * --checkpoint DIR. Built by `make sweep` (needs Open MPI); runs without
 * mpirun as a single process. The result is the same bit for bit at any
 * number of ranks and threads, and after any restart. */
#include <errno.h>
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "es_cli.h"
#include "es_stage.h"
#include "es_sweep.h"

static const char *const opts[] = {"input", "n", "rtol", "cycle", ES_STAGE_GAMMA_OPTIONS, "dt",
                                   "tmax", "method", "compliance", "stop", "lock-tol",
                                   "lock-window", "integration", NULL};
static const char *const examples[] = {
    "--axis theta1=0:90deg:10 --axis theta2=0:180deg:19 --d-over-l 3 -o map.h5", "the phase reduction on a 10 x 19 map",
    "--method dns --axis theta1=0:90deg:3 --axis theta2=0:90deg:2 --tmax 20000 -o dns.h5", "direct simulations on 6 points (under mpirun: the tiles spread over the ranks)",
    NULL};
static const char *const option_help[] = {
    "tmax", "duration of each direct simulation (--method dns)",
    "dt", "RK4 time step of the direct simulations (--method dns)",
    NULL};
/* the phase reduction has no time steps */
static const char *unused(const es_params *p, const char *key) {
  static const char *const dns_only[] = {"dt", "tmax", "compliance", "stop", "lock-tol",
                                         "lock-window", "integration", NULL};
  if (p->method_index != 0) return NULL;
  for (int i = 0; dns_only[i]; i++)
    if (!strcmp(key, dns_only[i])) return "with --method phase (the phase reduction has no direct simulations)";
  return NULL;
}
static const es_stage stage = {
    .prog = "sweep",
    .purpose = "Gamma or direct simulations over a grid of parameters, on MPI ranks",
    .description =
        "The phase reduction (--method phase) or direct simulations from several\n"
        "initial phase differences (--method dns) at each point of the product of\n"
        "the --axis grids; tiles of points spread over MPI ranks and OpenMP\n"
        "threads, the same bytes at any count; restartable from --checkpoint DIR.\n"
        "Every point is validated as the stages would before any work. Runs\n"
        "without mpirun as one process. With --method dns the runs stop when\n"
        "answered: unless given, --stop state, --integration projective,\n"
        "--compliance chebyshev (tmax is the cap; doc/sweeps.md).\n"
        "\n"
        "Prints key = value lines on stdout: points, tiles, tiles_computed,\n"
        "tiles_from_checkpoint (dns: the fractions of agreement, multistability,\n"
        "intermediate, drifting, breakdown, the cost in steps). -o FILE (required)\n"
        "gets /axes/*, /grid_shape, /dGamma, /dphi_star, /Omega, /state, /n_stable\n"
        "(dns: /dphi0, /final_dphi, /sync_time, /state_dns, /drift_rate,\n"
        "/phase_model_rate, /t_end, /cost_steps, /lock_slope, /agreement) and\n"
        "/parameters.",
    .examples = examples, .option_help = option_help,
    .extra_options =
        "      --axis NAME=START:STOP:COUNT  a grid axis (up to 4; NAME one of theta1,\n"
        "                            theta2, d, d-over-l, mu, nu, sigma, coupling-scale;\n"
        "                            angles in rad or with deg)\n"
        "      --dphi0-list A,B,...  initial phase differences of --method dns\n"
        "                            (default: -2.5,-1,0.5,2)\n"
        "      --tile N              points per tile (default: 256, dns: 4)\n"
        "      --checkpoint DIR      keep finished tiles in DIR; a rerun resumes\n"
        "      --dry-run             the cost of the job: the phase model's prediction\n"
        "                            of every point, calibrated by a timed sample\n",
    .options = opts, .default_method = "phase", .methods = "phase|dns", .unused = unused};

typedef struct {
  const char *axes[ES_SWEEP_AXES + 1];
  int naxes;
  const char *checkpoint, *runs, *tile;
  int dry_run;
} sweep_opts;

/* Takes the sweep's own options out of argv (the rest goes to the common
 * parser). Returns 0, or 2 after printing the problem (rank 0 only). */
static int take_options(int *argc, char **argv, sweep_opts *o, int rank) {
  int j = 1;
  for (int i = 1; i < *argc; i++) {
    const char *a = argv[i];
    const char **slot = NULL;
    const char *name = NULL;
    if (!strcmp(a, "--dry-run")) {
      o->dry_run = 1;
      continue;
    }
    if (!strcmp(a, "--axis")) name = "--axis";
    else if (!strcmp(a, "--checkpoint")) name = "--checkpoint", slot = &o->checkpoint;
    else if (!strcmp(a, "--dphi0-list")) name = "--dphi0-list", slot = &o->runs;
    else if (!strcmp(a, "--tile")) name = "--tile", slot = &o->tile;
    if (!name) {
      argv[j++] = argv[i];
      continue;
    }
    if (i + 1 >= *argc) {
      if (rank == 0) fprintf(stderr, "%s: error: %s needs a value\n", es_cli_name("sweep"), name);
      return 2;
    }
    const char *v = argv[++i];
    if (!slot) {
      if (o->naxes == ES_SWEEP_AXES) {
        if (rank == 0) fprintf(stderr, "%s: error: --axis: at most %d axes\n", es_cli_name("sweep"), ES_SWEEP_AXES);
        return 2;
      }
      o->axes[o->naxes++] = v;
    } else if (*slot) {
      if (rank == 0) fprintf(stderr, "%s: error: %s: given twice\n", es_cli_name("sweep"), name);
      return 2;
    } else {
      *slot = v;
    }
  }
  argv[j] = NULL;
  *argc = j;
  return 0;
}

/* A dns sweep asks for the state of each run: unless given otherwise its
 * runs stop when locked or after a full 2π drift, are integrated
 * projectively and take M from the interpolants (recorded as used). */
static void dns_defaults(es_params *p) {
  const struct { const char *key; char *field; const char *value; } d[] = {
      {"stop", p->stop, "state"},
      {"integration", p->integration, "projective"},
      {"compliance", p->compliance, "chebyshev"}};
  for (size_t i = 0; i < sizeof d / sizeof d[0]; i++)
    if (es_params_given(p, d[i].key) <= 0) snprintf(d[i].field, ES_NAME_LEN, "%s", d[i].value);
}

static es_status setup(es_sweep *w, const es_params *p, const sweep_opts *o, es_err *err) {
  memset(w, 0, sizeof *w);
  w->base = *p;
  w->method = p->method_index == 1 ? ES_SWEEP_DNS : ES_SWEEP_PHASE;
  for (int a = 0; a < o->naxes; a++) {
    es_status s = es_sweep_parse_axis(o->axes[a], &w->axis[a], err);
    if (s != ES_OK) return s;
    w->naxes++;
  }
  if (o->runs) {
    if (w->method != ES_SWEEP_DNS)
      return es_err_set(err, ES_EINVAL, "sweep", "--dphi0-list: only with --method dns");
    es_status s = es_sweep_parse_runs(o->runs, w, err);
    if (s != ES_OK) return s;
  }
  if (o->tile) {
    char *end;
    errno = 0;
    long t = strtol(o->tile, &end, 10);
    if (*end || end == o->tile || errno || t < 1 || t > 1000000)
      return es_err_set(err, ES_EINVAL, "sweep", "--tile: '%s' is not a whole number in 1..1e6",
                        o->tile);
    w->tile = (int)t;
  }
  if (o->checkpoint) {
    struct stat sb;
    /* every rank tries: another may have made it first (EEXIST) */
    if (stat(o->checkpoint, &sb) != 0 && mkdir(o->checkpoint, 0777) != 0 && errno != EEXIST)
      return es_err_set(err, ES_EINVAL, "sweep", "--checkpoint: cannot create '%s': %s",
                        o->checkpoint, strerror(errno));
    if (stat(o->checkpoint, &sb) != 0 || !S_ISDIR(sb.st_mode))
      return es_err_set(err, ES_EINVAL, "sweep", "--checkpoint: '%s' is not a directory",
                        o->checkpoint);
  }
  return es_sweep_init(w, err);
}

/* CPU time of the calling thread [s]: on shared cores wall time measures
 * the other processes too. */
static double thread_cpu(void) {
  struct timespec t;
  return clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t) == 0 ? (double)t.tv_sec + 1e-9 * (double)t.tv_nsec
                                                         : es_cli_clock();
}

static const double *sort_units; /* for qsort's comparison */
static int cmp_index(const void *a, const void *b) {
  double x = sort_units[*(const size_t *)a], y = sort_units[*(const size_t *)b];
  return (x > y) - (x < y);
}

/* The cost of the job (doc/sweeps.md, "Cost model"): the phase model of
 * every point predicts its runs' RK4 steps (es_sweep_predict_point); a
 * sample of points spread over those predictions (1 %, 8 to 64 points) is
 * computed and timed (CPU time); seconds = a + b steps_predicted is fitted
 * to the sample (in relative terms) and summed over the grid. Printed
 * beside it: the sample's own extrapolation (its mean times the points)
 * with its standard error, and the rms of the model's relative error on
 * the sample's points. */
static es_status dry_run(const es_sweep *w, int nranks, es_err *err) {
  es_sweep tw = *w; /* one-point tiles: tile i is point i */
  tw.tile = 1;
  tw.ntiles = w->npoints;
  es_sweep_worker *k = NULL;
  es_status s = es_sweep_worker_alloc(&k, &tw, err);
  size_t n = w->npoints, vpp = es_sweep_values_per_point(w), ncomp = 0;
  double *units = malloc(sizeof(double) * (n ? n : 1)), *v = malloc(sizeof(double) * vpp);
  size_t *idx = malloc(sizeof(size_t) * (n ? n : 1));
  if ((!units || !v || !idx) && s == ES_OK) s = es_err_set(err, ES_ENOMEM, "sweep", "out of memory");
  double c0 = thread_cpu(), total_units = 0;
  /* (a phase sweep's prediction would be the sweep itself: its points are sampled alike) */
  if (w->method != ES_SWEEP_DNS)
    for (size_t i = 0; i < n; i++) idx[ncomp++] = i, units[i] = 0;
  for (size_t i = 0; s == ES_OK && w->method == ES_SWEEP_DNS && i < n; i++) {
    int comp;
    s = es_sweep_predict_point(k, i, &units[i], &comp, err);
    if (s == ES_OK && comp) idx[ncomp++] = i, total_units += units[i];
  }
  double phase_s = thread_cpu() - c0;
  /* the sample: equally spaced quantiles of the predicted cost */
  size_t S = ncomp / 100;
  S = S < 8 ? 8 : S > 64 ? 64 : S;
  if (S > ncomp) S = ncomp;
  sort_units = units;
  if (s == ES_OK) qsort(idx, ncomp, sizeof *idx, cmp_index);
  double su = 0, sx = 0, sy = 0, syy = 0, ssteps = 0;
  double *xs = malloc(sizeof(double) * (S ? S : 1)), *ys = malloc(sizeof(double) * (S ? S : 1));
  if ((!xs || !ys) && s == ES_OK) s = es_err_set(err, ES_ENOMEM, "sweep", "out of memory");
  for (size_t q = 0; s == ES_OK && q < S; q++) {
    size_t i = idx[(size_t)(((double)q + 0.5) * (double)ncomp / (double)S)];
    double t0 = thread_cpu();
    s = es_sweep_compute_tile(k, i, v, err);
    double y = thread_cpu() - t0, x = units[i];
    xs[q] = x, ys[q] = y;
    su += x, sx += x, sy += y, syy += y * y;
    es_sweep_summary sm;
    tw.npoints = 1; /* the summary of this one point: its steps */
    es_sweep_summarize(&tw, v, &sm);
    tw.npoints = w->npoints;
    ssteps += sm.cost_steps;
  }
  es_sweep_worker_free(k);
  free(v);
  if (s != ES_OK) {
    free(units), free(idx), free(xs), free(ys);
    return s;
  }
  /* seconds = a + b units fitted to the sample in relative terms (minimise
   * Σ ((a + b x)/y - 1)²: cheap and dear points count alike) */
  double Sd = (double)(S ? S : 1), a = 0, b = sx > 0 ? sy / sx : 0;
  {
    double p11 = 0, p12 = 0, p22 = 0, r1 = 0, r2 = 0;
    for (size_t q = 0; q < S; q++) {
      double u1 = 1 / ys[q], u2 = xs[q] / ys[q];
      p11 += u1 * u1, p12 += u1 * u2, p22 += u2 * u2, r1 += u1, r2 += u2;
    }
    double dn = p11 * p22 - p12 * p12;
    if (S > 2 && dn > 0) {
      a = (r1 * p22 - r2 * p12) / dn;
      b = (p11 * r2 - p12 * r1) / dn;
    }
    if (!(a >= 0) || !(b >= 0)) a = 0, b = sx > 0 ? sy / sx : 0;
  }
  double pred_s = a * (double)ncomp + b * total_units + phase_s;
  if (w->method != ES_SWEEP_DNS) pred_s = sy / Sd * (double)n; /* the sample's mean, all points */
  /* the model's error on the sample: the rms of its per-point relative errors */
  double loo = 0;
  for (size_t q = 0; q < S; q++) {
    double e = (a + b * xs[q]) / ys[q] - 1;
    loo += e * e;
  }
  loo = S ? sqrt(loo / Sd) : NAN;
  double mean = sy / Sd, var = S > 1 ? (syy - Sd * mean * mean) / (Sd - 1) : 0;
  double samp_h = mean * (double)ncomp / 3600, samp_err = sqrt(var > 0 ? var : 0) / sqrt(Sd) * (double)ncomp / 3600;
  double mb = (double)n * (double)vpp * 8.0 * 2.0 / 1e6; /* values + output buffer */
  printf("points = %zu\n", n);
  printf("points_computed = %zu\n", ncomp);
  printf("tiles = %zu\n", w->ntiles);
  printf("phase_model_cpu_seconds = %.6g\n", phase_s);
  printf("predicted_steps = %.6g\n", total_units);
  printf("sample_points = %zu\n", S);
  printf("sample_cpu_seconds = %.6g\n", sy);
  printf("sample_steps_measured = %.6g\n", ssteps);
  printf("sample_steps_predicted = %.6g\n", su);
  printf("seconds_per_point = %.6g\n", mean);
  printf("core_hours_sample = %.6g\n", samp_h);
  printf("core_hours_sample_error = %.6g\n", samp_err);
  printf("model_fixed_seconds_per_point = %.6g\n", a);
  printf("model_seconds_per_predicted_step = %.6g\n", b);
  printf("model_point_rms_relative_error = %.6g\n", loo);
  printf("core_hours = %.6g\n", pred_s / 3600);
  printf("wall_hours_at_%d_ranks = %.6g\n", nranks, pred_s / 3600 / nranks);
  printf("memory_rank0_MB = %.6g\n", mb);
  free(units), free(idx), free(xs), free(ys);
  return ES_OK;
}

int main(int argc, char **argv) {
  /* Run without mpirun, Open MPI starts a helper daemon in case the
   * process spawns others, a cost at every start; sweep never spawns. (A user's own
   * setting is kept; other MPIs ignore the variable.) */
  setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  sweep_opts o;
  memset(&o, 0, sizeof o);
  es_cli_set_name(argv[0]);
  int rc = take_options(&argc, argv, &o, rank);
  if (rc) {
    MPI_Finalize();
    return rc;
  }
  es_stage_run run;
  if (rank != 0) { /* one rank speaks */
    if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)) return 1;
  }
  rc = es_stage_run_begin(&run, &stage, argc, argv);
  if (rc >= 0) {
    MPI_Finalize();
    return rc;
  }
  es_sweep w;
  /* an input's cycle as the stages read it: its mu, n and rtol are the ones
   * used and recorded, a conflicting command-line value is refused */
  es_status s = run.p.input[0] ? es_stage_run_cycle(&run) : ES_OK;
  if (run.p.method_index == 1) dns_defaults(&run.p);
  if (s == ES_OK) s = setup(&w, &run.p, &o, &run.err);
  if (s == ES_OK) run.p = w.base; /* what is recorded: the axes' keys marked unused */
  if (s == ES_OK && o.dry_run) {
    if (rank == 0) s = dry_run(&w, size, &run.err);
    MPI_Finalize();
    return es_stage_run_end(&run, s);
  }
  if (s == ES_OK && !run.p.output[0])
    s = es_err_set(&run.err, ES_EINVAL, "sweep", "-o/--output: no output file given");
  if (s == ES_OK && rank == 0) s = es_stage_run_output(&run); /* refuse a bad -o before work */
  int bad = s != ES_OK, any_bad = 0;
  MPI_Allreduce(&bad, &any_bad, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (any_bad) {
    MPI_Finalize();
    return es_stage_run_end(&run, s == ES_OK ? ES_EINVAL : s);
  }
  size_t vpp = es_sweep_values_per_point(&w), tvals = vpp * (size_t)w.tile;
  /* this rank's tiles: t = rank, rank + size, ... */
  size_t mine = w.ntiles > (size_t)rank ? (w.ntiles - (size_t)rank + (size_t)size - 1) / (size_t)size : 0;
  double *local = malloc(sizeof(double) * (tvals * (mine ? mine : 1)));
  if (!local) s = es_err_set(&run.err, ES_ENOMEM, "sweep", "out of memory for %zu tiles", mine);
  long done = 0, loaded = 0;
  es_status shared = s;
  es_err first = run.err;
#pragma omp parallel
  {
    es_err e;
    es_err_clear(&e);
    es_sweep_worker *k = NULL;
    es_status ls = shared == ES_OK ? es_sweep_worker_alloc(&k, &w, &e) : shared;
#pragma omp for schedule(dynamic, 1) reduction(+ : done, loaded)
    for (long m = 0; m < (long)mine; m++) {
      if (ls != ES_OK) continue;
      size_t t = (size_t)rank + (size_t)m * (size_t)size;
      double *v = local + (size_t)m * tvals;
      int have = 0;
      if (o.checkpoint) ls = es_sweep_checkpoint_load(&w, o.checkpoint, t, v, &have, &e);
      if (ls != ES_OK) continue;
      if (have) {
        loaded++;
        continue;
      }
      ls = es_sweep_compute_tile(k, t, v, &e);
      if (ls == ES_OK && o.checkpoint) ls = es_sweep_checkpoint_store(&w, o.checkpoint, t, v, &e);
      done++;
    }
    es_err_keep_first(ls, &e, &shared, &first);
    es_sweep_worker_free(k);
  }
  if (shared != ES_OK) {
    s = shared;
    run.err = first;
  }
  bad = s != ES_OK;
  MPI_Allreduce(&bad, &any_bad, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  if (any_bad) { /* the rank that failed says why; the others stop with it */
    free(local);
    MPI_Finalize();
    return es_stage_run_end(&run, s == ES_OK ? ES_EFAIL : s);
  }
  /* gather the tiles at rank 0, in tile order */
  double *all = NULL;
  if (rank == 0) {
    all = malloc(sizeof(double) * vpp * (w.npoints ? w.npoints : 1));
    if (!all) s = es_err_set(&run.err, ES_ENOMEM, "sweep", "out of memory for the result");
  }
  for (size_t t = 0; t < w.ntiles; t++) {
    int owner = (int)(t % (size_t)size);
    size_t m = t / (size_t)size, f, n;
    es_sweep_tile_range(&w, t, &f, &n);
    if (rank == 0 && owner == 0 && all) memcpy(all + f * vpp, local + m * tvals, sizeof(double) * n * vpp);
    else if (rank == 0 && all)
      MPI_Recv(all + f * vpp, (int)(n * vpp), MPI_DOUBLE, owner, (int)(t % 32768), MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
    else if (rank == 0)
      MPI_Recv(local, (int)(n * vpp), MPI_DOUBLE, owner, (int)(t % 32768), MPI_COMM_WORLD,
               MPI_STATUS_IGNORE); /* drain */
    else if (owner == rank)
      MPI_Send(local + m * tvals, (int)(n * vpp), MPI_DOUBLE, 0, (int)(t % 32768), MPI_COMM_WORLD);
  }
  if (rank == 0 && s == ES_OK) s = es_sweep_write(&w, all, run.out, &run.err);
  if (rank == 0 && s == ES_OK) s = es_stage_run_commit(&run);
  long tot_done = 0, tot_loaded = 0;
  MPI_Reduce(&done, &tot_done, 1, MPI_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  MPI_Reduce(&loaded, &tot_loaded, 1, MPI_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
  if (rank == 0 && s == ES_OK) {
    es_cli_print_int("points", (long)w.npoints);
    es_cli_print_int("tiles", (long)w.ntiles);
    es_cli_print_int("tiles_computed", tot_done);
    es_cli_print_int("tiles_from_checkpoint", tot_loaded);
    if (w.method == ES_SWEEP_DNS) {
      es_sweep_summary sm;
      es_stage_value v[ES_SWEEP_SUMMARY_VALUES];
      es_sweep_summarize(&w, all, &sm);
      es_sweep_summary_values(&sm, 0, v);
      es_stage_print_values(ES_STAGE_VALUES(v));
    }
    char what[160];
    snprintf(what, sizeof what, "sweep of %zu points (%s) on %d rank%s", w.npoints,
             w.method == ES_SWEEP_DNS ? "dns" : "phase", size, size > 1 ? "s" : "");
    es_stage_run_announce(&run, what);
  }
  free(local);
  free(all);
  MPI_Finalize();
  return es_stage_run_end(&run, s);
}

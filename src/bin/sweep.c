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

#include "es_cli.h"
#include "es_stage.h"
#include "es_sweep.h"

static const char *const opts[] = {"input", "n", "rtol", "cycle", ES_STAGE_GAMMA_OPTIONS, "dt",
                                   "tmax", "method", NULL};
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
  return p->method_index == 0 && (!strcmp(key, "dt") || !strcmp(key, "tmax"))
             ? "with --method phase (the phase reduction has no time steps)"
             : NULL;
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
        "without mpirun as one process.\n"
        "\n"
        "Prints key = value lines on stdout: points, tiles, tiles_computed,\n"
        "tiles_from_checkpoint (dns: the fractions of agreement, multistability,\n"
        "intermediate, not locked, breakdown). -o FILE (required) gets /axes/*,\n"
        "/grid_shape, /dGamma, /dphi_star, /Omega, /state, /n_stable (dns:\n"
        "/dphi0, /final_dphi, /sync_time, /state_dns, /agreement) and /parameters.",
    .examples = examples, .option_help = option_help,
    .extra_options =
        "      --axis NAME=START:STOP:COUNT  a grid axis (up to 4; NAME one of theta1,\n"
        "                            theta2, d, d-over-l, mu, nu, sigma, coupling-scale;\n"
        "                            angles in rad or with deg)\n"
        "      --dphi0-list A,B,...  initial phase differences of --method dns\n"
        "                            (default: -2.5,-1,0.5,2)\n"
        "      --tile N              points per tile (default: 256, dns: 4)\n"
        "      --checkpoint DIR      keep finished tiles in DIR; a rerun resumes\n"
        "      --dry-run             time a few points and print the cost of the job\n",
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
      if (rank == 0) fprintf(stderr, "sweep: error: %s needs a value\n", name);
      return 2;
    }
    const char *v = argv[++i];
    if (!slot) {
      if (o->naxes == ES_SWEEP_AXES) {
        if (rank == 0) fprintf(stderr, "sweep: error: --axis: at most %d axes\n", ES_SWEEP_AXES);
        return 2;
      }
      o->axes[o->naxes++] = v;
    } else if (*slot) {
      if (rank == 0) fprintf(stderr, "sweep: error: %s: given twice\n", name);
      return 2;
    } else {
      *slot = v;
    }
  }
  argv[j] = NULL;
  *argc = j;
  return 0;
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

/* Times a few points spread over the grid and prints the cost of the job. */
static es_status dry_run(const es_sweep *w, int nranks, es_err *err) {
  es_sweep tw = *w; /* one-point tiles: tile i is point i */
  tw.tile = 1;
  tw.ntiles = w->npoints;
  es_sweep_worker *k = NULL;
  es_status s = es_sweep_worker_alloc(&k, &tw, err);
  size_t vpp = es_sweep_values_per_point(w), sample = w->npoints < 4 ? w->npoints : 4;
  double *v = malloc(sizeof(double) * vpp);
  if (!v && s == ES_OK) s = es_err_set(err, ES_ENOMEM, "sweep", "out of memory");
  double t0 = es_cli_clock();
  if (s == ES_OK) s = es_sweep_compute_tile(k, 0, v, err); /* pays for the first cycle */
  double setup_s = es_cli_clock() - t0, spent = 0;
  for (size_t q = 0; s == ES_OK && q < sample; q++) {
    size_t i = sample > 1 ? q * (w->npoints - 1) / (sample - 1) : 0;
    t0 = es_cli_clock();
    s = es_sweep_compute_tile(k, i, v, err);
    spent += es_cli_clock() - t0;
  }
  es_sweep_worker_free(k);
  free(v);
  if (s != ES_OK) return s;
  double per = spent / (double)(sample ? sample : 1);
  double hours = per * (double)w->npoints / 3600.0;
  double mb = (double)w->npoints * (double)vpp * 8.0 * 2.0 / 1e6; /* values + output buffer */
  printf("points = %zu\n", w->npoints);
  printf("tiles = %zu\n", w->ntiles);
  printf("setup_seconds = %.6g\n", setup_s);
  printf("seconds_per_point = %.6g\n", per);
  printf("core_hours = %.6g\n", hours);
  printf("wall_hours_at_%d_ranks = %.6g\n", nranks, hours / nranks);
  printf("memory_rank0_MB = %.6g\n", mb);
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

/* culture: a dish of cells (a cell table or a random culture) as the pair
 * network of the phase reduction (--method network), or the N cells
 * through the full N x N compliance (--method dns, small N: the check of
 * the network); R(t), local order, frequency-locked clusters, the
 * synchronisation time (doc/culture.md). Built twice from this file: bin/culture
 * (one process) and, by `make culture-mpi`, bin/culture-mpi (tiles over
 * Open MPI ranks; the same bytes at any number of ranks and threads). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#ifdef ES_CULTURE_MPI
#include <mpi.h>
#endif

#include "es_cells.h"
#include "es_cli.h"
#include "es_culture.h"
#include "es_h5.h"
#include "es_stage.h"

static const char *const opts[] = {ES_STAGE_CYCLE_OPTIONS, ES_STAGE_GAMMA_OPTIONS, "method", "tmax",
                                   "dt", "D", "seed", "cells", "pixel-size", "generate", "density",
                                   "order", "omega-spread", "cutoff", "pair-tol", "phase-tol",
                                   "n-save", "r-sync", NULL};
static const char *const ignores[] = {"d", "d-over-l", "theta1", "theta2", "scene", NULL};
static const char *const examples[] = {
    "--generate 2000 --density 600 --order 0.8 --cycle self --tmax 20000 -o dish.h5",
    "a random culture of 2000 aligned cells",
    "--cells results.csv --pixel-size 0.65 --cycle self -o dish.h5",
    "the cells of a Fiji Fit-ellipse table of an uncalibrated image",
    "--cells three.csv --method dns --coupling-scale 10 --cycle self -o check.h5",
    "the N cells through the full N x N compliance (the check of the network)",
    NULL};
static const char *const option_help[] = {
    "tmax", "duration of the run",
    "dt", "time step of a run with noise (--D)",
    "seed", "seed of the random culture, the drawn phases and frequency factors, and the noise",
    NULL};
static const es_stage stage = {
    .prog = "culture",
    .purpose = "A dish of cells as the pair network of the phase reduction, or the N cells simulated",
    .description =
        "The cells of --cells FILE (a plain, Fiji or CellProfiler CSV table, or the\n"
        "/cells of an output) or of --generate N (--density, --order, --seed) as the\n"
        "pair network dphi_i/dt = w_i [Omega_i + sum_j H_ij(phi_j - phi_i)] with\n"
        "near, far-field and cut tiers (--method network), or the N cells through\n"
        "the full N x N compliance (--method dns, up to 64 cells). The cycle and Z\n"
        "come from -i (an output of prc) or are computed; use --cycle self.\n"
        "\n"
        "Prints key = value lines on stdout: R_final, sync_time, n_clusters,\n"
        "largest_cluster, cells, steps (network: the tiers, their errors and the\n"
        "costs). With -o FILE writes an HDF5 file: /t, /phase (cells x saved times),\n"
        "/R, /psi, /omega, /frequency, /local_order, /cluster, /cells/*, the tiers\n"
        "as attributes and /parameters. culture-mpi (built by make culture-mpi) runs on\n"
        "Open MPI ranks: the same bytes at any number of ranks and threads.",
    .examples = examples, .option_help = option_help,
    .extra_options = "      --checkpoint DIR      keep the state at each saved time in DIR; a rerun resumes\n",
    .options = opts, .default_method = "network", .methods = "network|dns", .ignores = ignores};
enum { METHOD_NETWORK, METHOD_DNS };

/* ---- communication ---------------------------------------------------------------- */
#ifdef ES_CULTURE_MPI
static es_status mpi_exchange(void *ctx, const es_culture_halo *h, double *values, int stride,
                              es_err *err) {
  (void)ctx;
  int np = h->npeers, tot_s = 0, tot_r = 0;
  for (int p = 0; p < np; p++) tot_s += h->send_count[p], tot_r += h->recv_count[p];
  double *sb = malloc((size_t)(tot_s + 1) * stride * sizeof(double));
  double *rb = malloc((size_t)(tot_r + 1) * stride * sizeof(double));
  MPI_Request *rq = malloc((size_t)(2 * np + 1) * sizeof *rq);
  if (!sb || !rb || !rq) {
    free(sb), free(rb), free(rq);
    return es_err_set(err, ES_ENOMEM, "culture", "out of memory for the halo");
  }
  int os = 0, orr = 0;
  for (int p = 0; p < np; p++) {
    MPI_Irecv(rb + (size_t)orr * stride, h->recv_count[p] * stride, MPI_DOUBLE, h->peer[p], 7,
              MPI_COMM_WORLD, &rq[p]);
    orr += h->recv_count[p];
  }
  for (int p = 0; p < np; p++) {
    for (int k = 0; k < h->send_count[p]; k++)
      memcpy(sb + (size_t)(os + k) * stride, values + (size_t)h->send_local[p][k] * stride,
             stride * sizeof(double));
    MPI_Isend(sb + (size_t)os * stride, h->send_count[p] * stride, MPI_DOUBLE, h->peer[p], 7,
              MPI_COMM_WORLD, &rq[np + p]);
    os += h->send_count[p];
  }
  MPI_Waitall(2 * np, rq, MPI_STATUSES_IGNORE);
  orr = 0;
  for (int p = 0; p < np; p++)
    for (int k = 0; k < h->recv_count[p]; k++, orr++)
      memcpy(values + (size_t)h->recv_local[p][k] * stride, rb + (size_t)orr * stride,
             stride * sizeof(double));
  free(sb), free(rb), free(rq);
  return ES_OK;
}
static es_status mpi_allgatherv(void *ctx, const double *mine, int n, double *all,
                                const int *counts, const int *displs, es_err *err) {
  (void)ctx, (void)err;
  MPI_Allgatherv(mine, n, MPI_DOUBLE, all, counts, displs, MPI_DOUBLE, MPI_COMM_WORLD);
  return ES_OK;
}
static double mpi_max(void *ctx, double v) {
  (void)ctx;
  double r;
  MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return r;
}
static void mpi_sum(void *ctx, double *v, int n) {
  (void)ctx;
  MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
}
static const es_culture_comm_type comm_mpi = {"mpi", mpi_exchange, mpi_allgatherv, mpi_max, mpi_sum};
#endif

/* The first failure on any rank fails every rank (collectively). */
static es_status all_ok(const es_culture_comm *comm, es_status s) {
  double bad = comm->type->max(comm->ctx, s != ES_OK ? (double)s : 0.0);
  return s != ES_OK ? s : bad > 0 ? ES_EFAIL : ES_OK;
}

/* ---- cells ------------------------------------------------------------------------------ */
static es_status load_cells(const es_params *p, const es_pair *tmpl, es_culture_cells *c,
                            es_cells_source *src, double *order_real, es_err *err) {
  const char *fn = "culture";
  int from_table = p->cells[0] != 0, gen = p->generate > 0;
  *order_real = NAN;
  memset(src, 0, sizeof *src);
  if (from_table == gen)
    return es_err_set(err, ES_EINVAL, fn, "give the cells: --cells FILE or --generate N (one of them)");
  if (gen && !isnan(p->pixel_size))
    return es_err_set(err, ES_EINVAL, fn, "--pixel-size: only for a --cells table");
  es_status s;
  if (gen) {
    es_culture_generator g = {(size_t)p->generate, p->density, p->order, p->l, (unsigned long)p->seed};
    s = es_culture_generate(&g, tmpl, c, order_real, err);
    if (s != ES_OK) return s;
    src->have_l = src->have_phi0 = 1;
  } else {
    if (es_params_given(p, "density") == 2 || es_params_given(p, "order") == 2)
      return es_err_set(err, ES_EINVAL, fn, "--density and --order describe a --generate culture, "
                        "not the table '%s'", p->cells);
    s = es_cells_read(p->cells, p->pixel_size, c, src, err);
    if (s != ES_OK) return s;
    if (!src->have_l)
      for (size_t i = 0; i < c->n; i++) c->l[i] = p->l;
    else if (es_params_given(p, "l") == 2)
      s = es_err_set(err, ES_EINVAL, fn, "--l: the table '%s' gives each cell's length", p->cells);
    if (!src->have_phi0) es_culture_draw_phases(c, (unsigned long)p->seed);
  }
  if (s == ES_OK && p->omega_spread > 0) {
    if (src->have_omega)
      s = es_err_set(err, ES_EINVAL, fn, "--omega-spread: the table '%s' gives each cell's omega", p->cells);
    else
      es_culture_draw_omega(c, p->omega_spread, (unsigned long)p->seed);
  }
  if (s == ES_OK) {
    es_culture_defect kind;
    size_t i, j;
    if (es_culture_check(c, tmpl, &kind, &i, &j, err) != ES_OK) {
      s = from_table ? es_cells_defect(src, p->cells, kind, i, j, err) : es_err_context(err, "--generate");
    }
  }
  if (s != ES_OK) {
    es_culture_cells_free(c);
    es_cells_source_free(src);
  }
  return s;
}

/* ---- the results ---------------------------------------------------------------------- */
typedef struct {
  size_t nsave;
  double *t, *R, *psi;
  double *phase;    /* n x nsave (rank 0) */
  double *omega;    /* Ω_i [rad/τ] */
  double *freq, *local, *label;
  double R_final, sync_time, local_radius, cluster_tol, local_mean, freq_sd;
  size_t ncl, largest;
} results;

static void results_free(results *r) {
  free(r->t), free(r->R), free(r->psi), free(r->phase), free(r->omega);
  free(r->freq), free(r->local), free(r->label);
}

static es_status results_alloc(results *r, size_t n, size_t nsave, int rank0, es_err *err) {
  memset(r, 0, sizeof *r);
  r->nsave = nsave;
  r->t = calloc(nsave, sizeof(double));
  r->R = calloc(nsave, sizeof(double));
  r->psi = calloc(nsave, sizeof(double));
  r->omega = calloc(n, sizeof(double));
  r->freq = calloc(n, sizeof(double));
  r->local = calloc(n, sizeof(double));
  r->label = calloc(n, sizeof(double));
  r->phase = rank0 ? calloc(n * nsave, sizeof(double)) : NULL;
  if (!r->t || !r->R || !r->psi || !r->omega || !r->freq || !r->local || !r->label || (rank0 && !r->phase))
    return es_err_set(err, ES_ENOMEM, "culture", "out of memory for %zu cells x %zu saved times", n, nsave);
  return ES_OK;
}

/* The measurements on the saved phases (serial): R_final, the sync time,
 * mean frequencies over the second half, the local order and clusters at
 * the end. */
static es_status analyse(const es_culture_cells *c, const es_params *p, results *r, es_err *err) {
  size_t n = c->n, ns = r->nsave, h = (ns - 1) / 2;
  r->R_final = r->R[ns - 1];
  r->sync_time = es_culture_sync_time(r->t, r->R, ns, p->r_sync);
  double W = r->t[ns - 1] - r->t[h];
  for (size_t i = 0; i < n; i++) r->freq[i] = (r->phase[i * ns + ns - 1] - r->phase[i * ns + h]) / W;
  double a = es_culture_nearest_median(c);
  r->local_radius = isfinite(a) ? 2 * a : 1;
  /* locked: less than half a cycle of relative drift over the window */
  r->cluster_tol = M_PI / W;
  double *last = malloc(n * sizeof(double));
  if (!last) return es_err_set(err, ES_ENOMEM, "culture", "out of memory");
  for (size_t i = 0; i < n; i++) last[i] = r->phase[i * ns + ns - 1];
  es_status s = es_culture_local_order(c, last, r->local_radius, r->local, err);
  free(last);
  if (s == ES_OK)
    s = es_culture_clusters(c, r->freq, r->local_radius, r->cluster_tol, r->label, &r->ncl,
                            &r->largest, err);
  double sl = 0, sf = 0, sf2 = 0;
  for (size_t i = 0; i < n; i++) sl += r->local[i], sf += r->freq[i];
  r->local_mean = sl / n, sf /= n;
  for (size_t i = 0; i < n; i++) sf2 += (r->freq[i] - sf) * (r->freq[i] - sf);
  r->freq_sd = sqrt(sf2 / n);
  return s;
}

static es_status write_results(es_h5 *h, const es_culture_cells *c, const results *r, es_err *err) {
  size_t n = c->n, ns = r->nsave, d1[1] = {ns}, dn[1] = {n}, d2[2] = {n, ns};
  es_status s = es_h5_write_double(h, "/t", r->t, 1, d1, "1/omega", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/phase", r->phase, 2, d2, "rad", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/R", r->R, 1, d1, "1", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/psi", r->psi, 1, d1, "rad", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/omega", r->omega, 1, dn, "rad omega", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/frequency", r->freq, 1, dn, "rad omega", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/local_order", r->local, 1, dn, "1", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/cluster", r->label, 1, dn, "1", err);
  if (s == ES_OK) s = es_cells_write(h, c, err);
  const struct {
    const char *name;
    double v;
  } a[] = {{"R_final", r->R_final}, {"sync_time", r->sync_time}, {"n_clusters", (double)r->ncl},
           {"largest_cluster", (double)r->largest}, {"local_radius", r->local_radius},
           {"cluster_tolerance", r->cluster_tol}, {"cells_n", (double)n},
           {"local_order_mean", r->local_mean}, {"frequency_sd", r->freq_sd}};
  for (size_t k = 0; s == ES_OK && k < sizeof a / sizeof a[0]; k++)
    s = es_h5_attr_double(h, "/", a[k].name, a[k].v, err);
  return s;
}

static void print_results(const results *r) {
  es_cli_print_double("R_final", r->R_final);
  es_cli_print_double("sync_time", r->sync_time);
  es_cli_print_int("n_clusters", (long)r->ncl);
  es_cli_print_int("largest_cluster", (long)r->largest);
}

/* The checkpoint key: the parameters (but where the output and the
 * checkpoint go), the cells and the program's version. */
static uint64_t run_key(const es_params *p, const es_culture_cells *c) {
  es_params q = *p;
  q.output[0] = 0;
  q.quiet = 0;
  char *buf = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&buf, &len);
  uint64_t h = 0;
  if (m) {
    es_params_print(m, &q);
    fclose(m);
    h = es_cells_hash(0, buf, len);
    free(buf);
  }
  const double *col[7] = {c->x, c->y, c->theta, c->l, c->omega, c->phi0, c->minor};
  for (int k = 0; k < 7; k++) h = es_cells_hash(h, col[k], c->n * sizeof(double));
  h = es_cells_hash(h, es_version, strlen(es_version));
  return h;
}

/* ---- the network run ---------------------------------------------------------------- */
/* --checkpoint DIR, taken out of argv before the common parser (like
 * bin/sweep's: where the state is kept is not a parameter of the result) */
static const char *ckdir = NULL;
static int take_checkpoint(int *argc, char **argv) {
  int j = 1;
  for (int i = 1; i < *argc; i++) {
    if (strcmp(argv[i], "--checkpoint")) {
      argv[j++] = argv[i];
      continue;
    }
    if (i + 1 >= *argc || ckdir) {
      fprintf(stderr, "culture: error: --checkpoint %s\n", ckdir ? "given twice" : "needs a value");
      return 2;
    }
    ckdir = argv[++i];
  }
  argv[j] = NULL;
  *argc = j;
  return 0;
}

static es_status run_network(es_stage_run *run, const es_culture_cells *c, const es_culture_config *cfg,
                             const es_culture_comm *comm, results *r, es_culture_stats *st,
                             long *steps, long *evals, int *resumed) {
  const es_params *p = &run->p;
  es_err *err = &run->err;
  es_culture_net *net = NULL;
  es_culture_state state = {0};
  int rank0 = comm->rank == 0;
  size_t n = c->n, ns = (size_t)p->n_save;
  double *all = malloc(n * sizeof(double));
  es_status s = all ? ES_OK : es_err_set(err, ES_ENOMEM, "culture", "out of memory");
  s = all_ok(comm, s);
  if (s == ES_OK) s = es_culture_net_build(&net, c, cfg, &run->lc, &run->z, run->p.cheb, comm, err);
  s = all_ok(comm, s);
  if (s == ES_OK) {
    es_culture_net_stats_total(net, comm, st);
    if (st->kappa_collective > 0.1)
      s = es_err_premise(err, ES_PREMISE_WEAK_COUPLING, "culture",
                     "the weak-coupling premise fails for the culture: a cell's interactions sum to "
                     "%.3g of its restoring force (max_i s sum_j |m_ij| / k; the phase reduction "
                     "needs << 1, refused above 0.1): lower --coupling-scale or --density", st->kappa_collective);
    else if (st->kappa_collective > 0.025 && !p->quiet && rank0)
      fprintf(stderr, "culture: warning: a cell's interactions sum to %.3g of its restoring force "
              "(the phase reduction is first order in it)\n", st->kappa_collective);
  }
  if (s == ES_OK) s = es_culture_state_init(net, c, &state, err);
  s = all_ok(comm, s);
  if (s == ES_OK) s = es_culture_net_omega(net, comm, r->omega, err);
  /* a checkpoint to resume from (rank 0 reads it; every rank takes the state) */
  size_t k0 = 0;
  es_cells_checkpoint ck = {0};
  if (s == ES_OK && ckdir) {
    ck.key = run_key(p, c), ck.n = n, ck.nsave = ns;
    ck.phi = all, ck.R = r->R, ck.psi = r->psi, ck.phase = r->phase;
    double got = 0, th[3] = {0};
    if (rank0 && es_cells_checkpoint_load(ckdir, &ck)) got = 1, th[0] = ck.t, th[1] = ck.h, th[2] = ck.steps;
#ifdef ES_CULTURE_MPI
    MPI_Bcast(&got, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (got) {
      MPI_Bcast(th, 3, MPI_DOUBLE, 0, MPI_COMM_WORLD);
      MPI_Bcast(all, (int)n, MPI_DOUBLE, 0, MPI_COMM_WORLD);
      unsigned long sv = ck.saved;
      MPI_Bcast(&sv, 1, MPI_UNSIGNED_LONG, 0, MPI_COMM_WORLD);
      MPI_Bcast(r->R, (int)ns, MPI_DOUBLE, 0, MPI_COMM_WORLD);
      MPI_Bcast(r->psi, (int)ns, MPI_DOUBLE, 0, MPI_COMM_WORLD);
      ck.saved = sv;
    }
#endif
    if (got) {
      es_culture_state_set(net, &state, all, th[0], th[1], (long)th[2]);
      k0 = ck.saved;
      *resumed = (int)k0;
    }
  }
  for (size_t k = 0; k < ns; k++) r->t[k] = p->tmax * (double)k / (double)(ns - 1);
  for (size_t k = k0; k < ns && s == ES_OK; k++) {
    if (k > 0) s = es_culture_advance(net, comm, &state, r->t[k], p->phase_tol, p->dt, err);
    s = all_ok(comm, s);
    if (s == ES_OK) s = es_culture_order(net, comm, &state, &r->R[k], &r->psi[k], err);
    if (s == ES_OK) s = es_culture_gather(net, comm, state.phi, all, err);
    if (s == ES_OK && rank0)
      for (size_t i = 0; i < n; i++) r->phase[i * ns + k] = all[i];
    if (s == ES_OK && ckdir && rank0) {
      ck.t = state.t, ck.h = state.h, ck.steps = state.steps, ck.saved = k + 1;
      s = es_cells_checkpoint_store(ckdir, &ck, err);
    }
    s = all_ok(comm, s);
  }
  *steps = state.steps;
  *evals = state.evaluations;
  es_culture_state_free(&state);
  es_culture_net_free(net);
  free(all);
  return s;
}

static es_status run_dns(es_stage_run *run, const es_culture_cells *c, const es_culture_config *cfg,
                         results *r, long *steps) {
  const es_params *p = &run->p;
  es_culture_dns_config d = {p->tmax, (size_t)p->n_save, p->rtol > 1e-13 ? p->rtol : 1e-13};
  es_status s = es_culture_dns_run(c, cfg, &run->lc, &d, r->t, r->phase, steps, &run->err);
  for (size_t k = 0; s == ES_OK && k < r->nsave; k++) {
    double sc = 0, ss = 0;
    for (size_t i = 0; i < c->n; i++) sc += cos(r->phase[i * r->nsave + k]), ss += sin(r->phase[i * r->nsave + k]);
    r->R[k] = hypot(sc, ss) / c->n, r->psi[k] = atan2(ss, sc);
  }
  for (size_t i = 0; i < c->n; i++) r->omega[i] = NAN; /* the simulation has no Ω_i */
  return s;
}

/* ---- main ------------------------------------------------------------------------------ */
static int culture_main(int argc, char **argv, es_culture_comm *comm) {
  es_stage_run run;
  int rc = take_checkpoint(&argc, argv);
  if (rc) return rc;
  rc = es_stage_run_begin(&run, &stage, argc, argv);
  if (rc >= 0) return rc;
  es_params *p = &run.p;
  es_err *err = &run.err;
  int rank0 = comm->rank == 0;
  es_culture_cells c = {0};
  es_cells_source src = {0};
  results r = {0};
  es_culture_stats st = {0};
  double order_real;
  /* the four-term sum of M12 up to 32 l (it loses at most 3 digits there,
   * against the pair's tolerance of 1e-2): the pair's far path costs ~40x
   * more an evaluation, and the near tier reaches ~10 l (doc/culture.md §3) */
  if (es_params_given(p, "far-switch") == 0) p->far_switch = 32;
  es_pair tmpl;
  es_params_pair(&tmpl, p);
  es_status s = ES_OK;
  if (p->method_index == METHOD_DNS && comm->size > 1)
    s = es_err_set(err, ES_EINVAL, "culture", "--method dns runs in one process (it is the small-N check)");
  if (s == ES_OK && !(p->tmax > 0))
    s = es_err_set(err, ES_EINVAL, "culture", "--tmax: %g must be positive", p->tmax);
  if (s == ES_OK) s = load_cells(p, &tmpl, &c, &src, &order_real, err);
  if (s == ES_OK && (double)c.n * p->n_save > 2e8)
    s = es_err_set(err, ES_EINVAL, "culture", "--n-save: %zu cells x %d saved phases exceed 2e8 "
                   "values (1.6 GB): save fewer times", c.n, p->n_save);
  if (s == ES_OK && ckdir && p->method_index == METHOD_DNS)
    s = es_err_set(err, ES_EINVAL, "culture", "--checkpoint: for --method network");
  if (s == ES_OK && ckdir && rank0) {
    struct stat sb;
    if (stat(ckdir, &sb) != 0 && mkdir(ckdir, 0777) != 0 && errno != EEXIST)
      s = es_err_set(err, ES_EINVAL, "culture", "--checkpoint '%s': %s", ckdir, strerror(errno));
  }
  /* the cycle and the Chebyshev degree (probe: two cells side by side at the
   * median nearest-neighbour distance, or as close as the cells allow) */
  if (s == ES_OK) {
    double d = es_culture_nearest_median(&c), d0 = tmpl.span * p->l + 2 * p->sigma;
    if (!(d > d0)) d = d0 * 1.01;
    es_compliance_pair_set(&tmpl, M_PI / 2, M_PI / 2, d);
    s = es_stage_run_cycle(&run);
    if (s == ES_OK) s = es_stage_run_cheb(&run, &tmpl, 1);
    if (s == ES_OK && rank0) s = es_stage_run_output(&run);
    if (s == ES_OK && rank0) s = es_stage_run_resolution(&run);
  }
  s = all_ok(comm, s);
  es_culture_config cfg = {0};
  if (s == ES_OK) {
    es_params_pair(&cfg.pair, p);
    cfg.k = es_params_stiffness(p), cfg.geometry = p->geometry, cfg.scale = p->coupling_scale;
    cfg.tolerance = p->pair_tol, cfg.cutoff = isnan(p->cutoff) ? 0 : p->cutoff, cfg.self_shift = 1;
    cfg.D = isnan(p->noise_D) ? 0 : p->noise_D, cfg.seed = (unsigned long)p->seed;
    s = results_alloc(&r, c.n, (size_t)p->n_save, rank0, err);
  }
  long steps = 0, evals = 0;
  int resumed = 0;
  if (s == ES_OK) {
    if (p->method_index == METHOD_DNS) s = run_dns(&run, &c, &cfg, &r, &steps);
    else s = run_network(&run, &c, &cfg, comm, &r, &st, &steps, &evals, &resumed);
  }
  if (s == ES_OK && rank0) s = analyse(&c, p, &r, err);
  if (s == ES_OK && rank0 && run.out) {
    s = write_results(run.out, &c, &r, err);
    es_h5 *h = run.out;
    if (s == ES_OK) s = es_h5_attr_text(h, "/", "cells_format", p->generate > 0 ? "generated" : es_cells_format_name(src.format), err);
    if (s == ES_OK) s = es_h5_attr_double(h, "/", "order_realised", p->generate > 0 ? order_real : es_culture_nematic_order(&c), err);
    if (s == ES_OK && p->method_index == METHOD_NETWORK) {
      const struct {
        const char *name;
        double v;
      } a[] = {{"d_far", st.d_far}, {"cutoff_used", st.cutoff}, {"far_error", st.far_error},
               {"harmonic_error", st.harmonic_error}, {"u_chebyshev_error", st.cheb_error},
               {"tail_bound", st.tail_bound}, {"tail_relative", st.tail_relative},
               {"coupling_max", st.coupling_max}, {"kappa_collective", st.kappa_collective},
               {"self_shift_max", st.self_shift_max}, {"density_max", st.density_max},
               {"harmonics", st.harmonics}, {"harmonics_active", st.nactive},
               {"components", st.ncomponents}, {"near_entries", (double)st.near_pairs},
               {"far_entries", (double)st.far_pairs}, {"steps", (double)steps}};
      for (size_t k = 0; s == ES_OK && k < sizeof a / sizeof a[0]; k++)
        s = es_h5_attr_double(h, "/", a[k].name, a[k].v, err);
    }
  }
  if (s == ES_OK && rank0) s = es_stage_run_commit(&run);
  s = all_ok(comm, s);
  if (s == ES_OK && rank0) {
    print_results(&r);
    es_cli_print_int("cells", (long)c.n);
    es_cli_print_int("steps", steps);
    if (p->method_index == METHOD_NETWORK) {
      es_cli_print_double("d_far", st.d_far);
      es_cli_print_double("cutoff", st.cutoff);
      es_cli_print_double("far_error", st.far_error);
      es_cli_print_double("tail_bound", st.tail_bound);
      es_cli_print_double("tail_relative", st.tail_relative);
      es_cli_print_double("kappa_collective", st.kappa_collective);
      es_cli_print_int("near_entries", st.near_pairs);
      es_cli_print_int("far_entries", st.far_pairs);
      /* costs (depend on the machine and the decomposition: not in the file) */
      es_cli_print_int("pairs_built_near", st.pairs_built_near);
      es_cli_print_int("pairs_built_far", st.pairs_built_far);
      es_cli_print_double("cpu_s_near", st.seconds_near);
      es_cli_print_double("cpu_s_far", st.seconds_far);
      es_cli_print_double("network_MB", st.bytes / 1e6);
      es_cli_print_int("ranks", comm->size);
      es_cli_print_int("evaluations", evals); /* right-hand sides since the start or the resume */
      if (ckdir) es_cli_print_int("resumed_from_save", resumed);
    }
    es_stage_run_print_resolution(&run);
    char what[160];
    snprintf(what, sizeof what, "%s of %zu cells, %ld steps", p->method_index == METHOD_DNS ? "direct simulation" : "network", c.n, steps);
    es_stage_run_announce(&run, what);
  }
  results_free(&r);
  es_culture_cells_free(&c);
  es_cells_source_free(&src);
  return es_stage_run_end(&run, s);
}

int main(int argc, char **argv) {
  es_culture_comm comm = {&es_culture_comm_serial, NULL, 0, 1};
#ifdef ES_CULTURE_MPI
  setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
  MPI_Init(&argc, &argv);
  MPI_Comm_rank(MPI_COMM_WORLD, &comm.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &comm.size);
  if (comm.size > 1) comm.type = &comm_mpi;
  if (comm.rank != 0 && (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr)))
    return 1;
  int rc = culture_main(argc, argv, &comm);
  MPI_Finalize();
  return rc;
#else
  return culture_main(argc, argv, &comm);
#endif
}

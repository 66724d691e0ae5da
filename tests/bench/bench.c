/* bench: the in-process half of `make bench` (tests/bench/bench.sh times the
 * stage programs and calls this). Measures
 *   - the two 1°x1° state maps (91 x 181 cells, dynamic geometry, default n)
 *     at d/l = 2.5 and 6 with all OpenMP threads (min of 3 runs);
 *   - one core's time per state-map cell on a subset of the cells;
 *   - DNS steps per second (scene B, RK4 dt = 0.1, dynamic and frozen
 *     geometry; the adaptive integrator);
 *   - µs per state-map cell of both maps on 1 thread and on 2 threads
 *     (mirror cells copied, as bin/statemap does), and per computed cell;
 *   - the NumPy/SciPy peer (tests/bench/statemap_peer.py, the nodal n²
 *     algorithm) on the same subset, side by side in this run: its ΔΓ
 *     against ours and the speed ratio, extrapolated to both full maps;
 *   - the algorithm-matched NumPy peer (tests/bench/statemap_peer_cheb.py,
 *     the same Chebyshev/correlation method batched over all cells) on every
 *     cell of both maps, compared cell by cell;
 *   - the floor: an operation count of the algorithm per cell;
 * and writes OUT/bench.h5 (es_h5) and OUT/bench.md.
 * usage: bench --params FILE --prc FILE --stages FILE --scratch DIR --out DIR
 *              [--peer "COMMAND"] [--peer-cheb "COMMAND"] [--cells N]
 * The stages file has lines "name seconds [steps]". */
#define _GNU_SOURCE /* sched_setaffinity: one measurement per core */
#include <math.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "es_cli.h"
#include "es_compliance.h"
#include "es_dns.h"
#include "es_mcheb.h"
#include "es_gamma.h"
#include "es_h5.h"
#include "es_prc.h"
#include "es_statemap.h"
#include "es_stage.h"
#include "es_params.h"

#define MAXSTAGES 32
#define NMAPS 2
#define MAXCPU 8
#define NDNS 4

typedef struct {
  char name[64];
  double seconds, steps;
} stage_time;

typedef struct {
  int ns;
  stage_time st[MAXSTAGES];
  double map_seconds[NMAPS], map_dl[NMAPS];
  long map_counts[NMAPS][3];
  int threads;
  double cell_1core;           /* one core, per cell, on the subset */
  int ncells;
  double *theta1, *theta2, *d; /* the subset */
  double *dg_ours, *dg_peer, *star_ours, *star_peer;
  int *state_ours, *state_peer;
  int peer_ran;
  double peer_seconds, peer_cell, max_rel_diff, max_star_diff;
  int states_agree;
  /* DNS variants: RK4 dynamic, the same with the Chebyshev interpolants of M,
   * RK4 frozen, adaptive dynamic (the first two are measured on every core) */
  double dns_rate[NDNS], dns_sim_rate[NDNS]; /* steps/s, simulated time per s */
  double cheb_dphi_diff, cheb_sync_rel;      /* interpolants against the kernels */
  double cell_map[2];          /* per map cell, both maps: 1 thread, 2 threads */
  double cell_map_cpu;         /* per map cell, 1 thread, CPU time of the thread */
  double cheb_cpu_cell;        /* the matched peer's CPU time per cell */
  double computed_fraction;    /* cells computed / cells (the rest are mirror copies) */
  int cheb_ran, cheb_cells, cheb_states_agree;
  double cheb_cell, cheb_max_rel, cheb_median_rel;
  double flops_cell;           /* operation count per computed cell */
  double mhz;
  double dns_cpu_rate[NDNS];           /* steps per second of this thread's CPU time */
  double load;
  /* one thread pinned to each core in turn: the cores of a virtual machine
   * need not be alike (here one ran everything ~1.4x slower, at times) */
  int ncpu, cpu_id[MAXCPU], best_cpu;
  double cell_on_cpu[MAXCPU], dns_on_cpu[MAXCPU]; /* s per map cell; RK4 dynamic steps/s */
  double dns_cheb_on_cpu[MAXCPU];                 /* the same with the interpolants */
} bench;

static es_status fail(es_err *err, const char *what) {
  return es_err_set(err, ES_EFAIL, "bench", "%s", what);
}

static es_status read_stages(const char *path, bench *b, es_err *err) {
  FILE *f = fopen(path, "r");
  if (!f) return es_err_set(err, ES_EFAIL, "bench", "cannot read '%s'", path);
  char line[512];
  while (fgets(line, sizeof line, f) && b->ns < MAXSTAGES) {
    stage_time *s = &b->st[b->ns];
    s->steps = NAN;
    int k = sscanf(line, "%63s %lf %lf", s->name, &s->seconds, &s->steps);
    if (k >= 2) b->ns++;
  }
  fclose(f);
  return ES_OK;
}

static double thread_cpu(void);

/* Both maps on t threads, min of 3 runs: seconds per map cell (wall), and
 * on 1 thread also of the thread's CPU time (cpu may be NULL). */
static es_status maps_per_cell(const es_params *p, const es_limitcycle *lc, const es_prc *z,
                               int t, double *per_cell, double *cpu, es_err *err) {
  const double dls[NMAPS] = {2.5, 6.0};
  double best = INFINITY, best_cpu = INFINITY;
#ifdef _OPENMP
  int keep_t = omp_get_max_threads();
  omp_set_num_threads(t);
#else
  (void)t;
#endif
  es_status s = ES_OK;
  for (int r = 0; r < 3 && s == ES_OK; r++) {
    double t0 = es_cli_clock(), c0 = thread_cpu();
    for (int m = 0; m < NMAPS && s == ES_OK; m++) {
      es_statemap map;
      es_statemap_config cfg;
      s = es_stage_statemap_config(p, &cfg, err);
      if (s == ES_OK)
        s = es_statemap_compute(&cfg, lc, z, dls[m] * p->l, p->n_theta1, p->n_theta2, NULL, NULL,
                                &map, err);
      if (s == ES_OK) es_statemap_free(&map);
    }
    best = fmin(best, es_cli_clock() - t0);
    best_cpu = fmin(best_cpu, thread_cpu() - c0);
  }
#ifdef _OPENMP
  omp_set_num_threads(keep_t);
#endif
  *per_cell = best / (NMAPS * (double)p->n_theta1 * p->n_theta2);
  if (cpu) *cpu = best_cpu / (NMAPS * (double)p->n_theta1 * p->n_theta2);
  return s;
}

/* Fraction of the cells the map computes (the others are mirror copies):
 * the orbits of es_statemap's symmetry, counted on the grid. */
static double computed_fraction(int n1, int n2) {
  if (n2 - 1 != 2 * (n1 - 1)) return 1.0;
  long cells = (long)n1 * n2, todo = 0;
  char *seen = calloc((size_t)cells, 1);
  if (!seen) return NAN;
  for (long c = 0; c < cells; c++) {
    if (seen[c]) continue;
    todo++;
    long orbit[16];
    int no = 1;
    orbit[0] = c;
    seen[c] = 1;
    for (int h = 0; h < no; h++) {
      int i = (int)(orbit[h] / n2), j = (int)(orbit[h] % n2);
      long img[3];
      int k = 0;
      if (j <= n1 - 1) img[k++] = (long)j * n2 + i;
      if (j >= n1 - 1) img[k++] = (long)(n2 - 1 - j) * n2 + (n2 - 1 - i);
      for (int t = 0; t < k; t++)
        if (!seen[img[t]] && no < 16) seen[img[t]] = 1, orbit[no++] = img[t];
    }
  }
  free(seen);
  return (double)todo / (double)cells;
}

/* Operation count of one computed cell (flops: +, -, *, /, sqrt), by stage:
 *  kernels: 4 (p+1)² points, each the position (6), X (4), the Horner
 *    chains of ĩ0 and j (2 x 14 x 2 = 56; the asymptotic branch 2 x 12 x 2
 *    + 5), the projection (15) and the sum over the pole pairs (2): ~83;
 *  M12 → m: 4 a node pair;
 *  Chebyshev transform: (p+1)³ (1 + 4) for the shared products and both
 *    first stages, 2 (p+1)³ 2 for the second stages, 2 (p+1)² weights;
 *  correlations: per Γ_i and degree a, the ~(p+1)/2 matching b times 4 real
 *    flops per packed harmonic (n/4 + 1 of them), and 8 for the product
 *    with the left spectrum;
 *  analysis: the 2n-point real inverse FFT (~2.5 N log2 N), the scan of the
 *    N samples (~3 a sample), and ~16 series evaluations of n/2 modes at
 *    ~20 flops a mode (two extrema, two roots by Newton). */
static double flops_per_cell(int n, int p) {
  double q = p + 1, nh = n / 4 + 1, N = 2.0 * n; /* es_gamma_analyse samples 2n points */
  double kern = 4 * q * q * 83, m12 = 4 * q * q;
  double cheb = q * q * q * 5 + 2 * q * q * q * 2 + 2 * q * q;
  double corr = 2 * q * (0.5 * q * 4 * nh + 8 * nh);
  double ana = 2.5 * N * log2(N) + 3 * N + 16 * (n / 2.0) * 20;
  return kern + m12 + cheb + corr + ana;
}

static double cpu_mhz(void) {
  FILE *f = fopen("/proc/cpuinfo", "r");
  if (!f) return NAN;
  char line[256];
  double mhz = NAN;
  while (fgets(line, sizeof line, f))
    if (sscanf(line, "cpu MHz : %lf", &mhz) == 1) break;
  fclose(f);
  return mhz;
}

static es_status maps(const es_params *p, const es_limitcycle *lc, const es_prc *z, bench *b,
                      es_statemap *keep, es_err *err) {
  const double dls[NMAPS] = {2.5, 6.0};
  for (int m = 0; m < NMAPS; m++) {
    b->map_dl[m] = dls[m];
    b->map_seconds[m] = INFINITY;
    for (int r = 0; r < 3; r++) {
      es_statemap map;
      double t0 = es_cli_clock();
      es_statemap_config cfg;
      es_status s = es_stage_statemap_config(p, &cfg, err);
      if (s == ES_OK) s = es_statemap_compute(&cfg, lc, z, dls[m] * p->l, p->n_theta1, p->n_theta2, NULL,
                                        NULL, &map, err);
      double dt = es_cli_clock() - t0;
      if (s != ES_OK) return s;
      b->map_seconds[m] = fmin(b->map_seconds[m], dt);
      if (r == 0) keep[m] = map;
      else es_statemap_free(&map);
    }
    for (int k = 0; k < 3; k++) b->map_counts[m][k] = keep[m].counts[k];
  }
  return ES_OK;
}

/* The subset: ncells/2 cells per map, evenly spread over the cell index. */
static es_status subset(const es_params *p, const es_limitcycle *lc, const es_prc *z,
                        const es_statemap *mp, bench *b, es_err *err) {
  int half = b->ncells / 2;
  size_t cells = (size_t)p->n_theta1 * p->n_theta2;
  long *idx = malloc(sizeof(long) * (size_t)b->ncells);
  if (!idx) return fail(err, "out of memory");
  for (int m = 0; m < NMAPS; m++)
    for (int i = 0; i < half; i++) {
      long c = (long)(((double)i + 0.5) * (double)cells / half);
      int q = m * half + i;
      idx[q] = c;
      b->theta1[q] = mp[m].theta1[c / p->n_theta2];
      b->theta2[q] = mp[m].theta2[c % p->n_theta2];
      b->d[q] = mp[m].d;
      b->dg_ours[q] = mp[m].dGamma[c];
      b->star_ours[q] = mp[m].dphi_star[c];
      b->state_ours[q] = mp[m].state[c];
    }
  /* one core: the same cells in sequence (min of 3 passes) */
  es_gamma_workspace *ws = NULL;
  es_status s = es_gamma_workspace_alloc(&ws, lc, z, p->cheb, err);
  es_pair g;
  es_params_pair(&g, p);
  double k = es_params_stiffness(p), best = INFINITY;
  for (int r = 0; r < 3 && s == ES_OK; r++) {
    double t0 = es_cli_clock();
    for (int q = 0; q < b->ncells && s == ES_OK; q++) {
      es_compliance_pair_set(&g, b->theta1[q], b->theta2[q], b->d[q]);
      s = es_gamma_compute(ws, &g, k, p->geometry, p->coupling_scale, err);
      /* the map and the sequential pass agree: bit for bit where the map
       * computed the cell, to the mirror rounding where it copied it */
      if (s == ES_OK && !(fabs(es_gamma_workspace_result(ws)->dGamma - b->dg_ours[q]) <=
                          1e-11 * b->dg_ours[q]))
        s = fail(err, "sequential cell differs from the map");
    }
    best = fmin(best, es_cli_clock() - t0);
  }
  es_gamma_workspace_free(ws);
  free(idx);
  b->cell_1core = best / b->ncells;
  return s;
}

/* CPU time of the calling thread: on shared cores the wall time of a
 * single-threaded run mostly measures the other processes. */
static double thread_cpu(void) {
  struct timespec t;
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t) != 0) return NAN;
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static es_status dns_rates(const es_params *p, const es_limitcycle *lc, bench *b, int variants,
                           es_err *err) {
  es_pair g;
  es_params_pair(&g, p);
  es_compliance_pair_set(&g, 0, 0, 2.5 * p->l); /* scene B */
  double tmax = 25000, fin[NDNS], sync[NDNS];
  /* the interpolants are fitted once, as a sweep fits them once a cell: the
   * rate is that of the stepping loop */
  es_mcheb fit;
  es_status fs = es_mcheb_fit(&fit, &g, ES_DNS_CHEB_MARGIN * lc->x_max, ES_DNS_CHEB_TOL, err);
  if (fs != ES_OK) return fs;
  for (int v = 0; v < variants; v++) {
    es_dns_config c = {.sys = {.pair = &g, .mu = lc->mu, .k = es_params_stiffness(p), .scale = 1,
                       .geometry = v == 2 ? ES_GEOMETRY_FROZEN : ES_GEOMETRY_DYNAMIC},
                       .method = v == 3 ? ES_DNS_ADAPTIVE : ES_DNS_RK4, .dt = 0.1,
                       .rtol = 1e-12, .tmax = tmax, .dphi0 = 1.0,
                       .compliance = v == 1 ? ES_DNS_M_CHEBYSHEV : ES_DNS_M_EXACT,
                       .fit = v == 1 ? &fit : NULL};
    double best = INFINITY, best_cpu = INFINITY;
    size_t steps = 0;
    for (int r = 0; r < 5; r++) {
      es_dns_result res;
      double t0 = es_cli_clock(), c0 = thread_cpu();
      es_status s = es_dns_run(&c, lc, &res, err);
      double dt = es_cli_clock() - t0, dc = thread_cpu() - c0;
      if (s != ES_OK) {
        es_mcheb_free(&fit);
        return s;
      }
      steps = res.steps;
      fin[v] = res.final_dphi;
      sync[v] = res.sync_time;
      es_dns_result_free(&res);
      best = fmin(best, dt);
      best_cpu = fmin(best_cpu, dc);
    }
    b->dns_rate[v] = (double)steps / best;
    b->dns_cpu_rate[v] = (double)steps / best_cpu;
    b->dns_sim_rate[v] = tmax / best;
  }
  es_mcheb_free(&fit);
  if (variants > 1) { /* the interpolants against the kernels */
    b->cheb_dphi_diff = fabs(fin[1] - fin[0]);
    b->cheb_sync_rel = fabs(sync[1] / sync[0] - 1);
  }
  return ES_OK;
}

static es_status run_peer(const char *cmd, const char *scratch, const char *prc,
                          const es_params *p, bench *b, es_err *err) {
  char cells[1200], out[1200], line[4096];
  snprintf(cells, sizeof cells, "%s/cells.txt", scratch);
  snprintf(out, sizeof out, "%s/peer.txt", scratch);
  FILE *f = fopen(cells, "w");
  if (!f) return es_err_set(err, ES_EFAIL, "bench", "cannot write '%s'", cells);
  for (int q = 0; q < b->ncells; q++)
    fprintf(f, "%.17g %.17g %.17g\n", b->theta1[q], b->theta2[q], b->d[q]);
  fclose(f);
  snprintf(line, sizeof line, "%s '%s' '%s' '%s' %.17g %.17g %.17g %.17g %.17g", cmd, prc, cells,
           out, p->l, p->sigma, p->E, p->nu, p->kprime);
  fprintf(stderr, "[bench] NumPy/SciPy peer on %d cells ...\n", b->ncells);
  if (system(line) != 0) return es_err_set(err, ES_EFAIL, "bench", "the peer failed: %s", line);
  f = fopen(out, "r");
  if (!f) return es_err_set(err, ES_EFAIL, "bench", "no peer output '%s'", out);
  es_status s = ES_OK;
  if (fscanf(f, "# seconds %lf", &b->peer_seconds) != 1) s = fail(err, "peer output: no time");
  for (int q = 0; q < b->ncells && s == ES_OK; q++)
    if (fscanf(f, "%lf %lf %d", &b->dg_peer[q], &b->star_peer[q], &b->state_peer[q]) != 3)
      s = fail(err, "peer output: too few cells");
  fclose(f);
  if (s != ES_OK) return s;
  b->peer_ran = 1;
  b->peer_cell = b->peer_seconds / b->ncells;
  b->states_agree = 0;
  for (int q = 0; q < b->ncells; q++) {
    b->max_rel_diff = fmax(b->max_rel_diff, fabs(b->dg_peer[q] - b->dg_ours[q]) / b->dg_ours[q]);
    b->states_agree += b->state_peer[q] == b->state_ours[q];
    if (isfinite(b->star_ours[q]) && isfinite(b->star_peer[q]))
      b->max_star_diff =
          fmax(b->max_star_diff, fabs(es_phase_wrap(b->star_peer[q] - b->star_ours[q])));
  }
  return ES_OK;
}

/* The algorithm-matched peer on every cell of both maps, compared cell by
 * cell with the maps of this run. */
static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static es_status run_peer_cheb(const char *cmd, const char *scratch, const char *prc,
                               const es_params *p, const es_limitcycle *lc, const es_statemap *mp,
                               bench *b, es_err *err) {
  char cells[1200], out[1200], line[4096];
  snprintf(cells, sizeof cells, "%s/cells_all.txt", scratch);
  snprintf(out, sizeof out, "%s/peer_cheb.txt", scratch);
  FILE *f = fopen(cells, "w");
  if (!f) return es_err_set(err, ES_EFAIL, "bench", "cannot write '%s'", cells);
  int n = 0;
  for (int m = 0; m < NMAPS; m++)
    for (int i = 0; i < mp[m].n1; i++)
      for (int j = 0; j < mp[m].n2; j++, n++)
        fprintf(f, "%.17g %.17g %.17g\n", mp[m].theta1[i], mp[m].theta2[j], mp[m].d);
  fclose(f);
  snprintf(line, sizeof line, "%s '%s' '%s' '%s' %.17g %.17g %.17g %.17g %.17g %d %.17g", cmd, prc,
           cells, out, p->l, p->sigma, p->E, p->nu, p->kprime, p->cheb, lc->x_max);
  fprintf(stderr, "[bench] algorithm-matched NumPy peer on all %d cells ...\n", n);
  if (system(line) != 0) return es_err_set(err, ES_EFAIL, "bench", "the peer failed: %s", line);
  f = fopen(out, "r");
  if (!f) return es_err_set(err, ES_EFAIL, "bench", "no peer output '%s'", out);
  double secs, *rel = malloc(sizeof(double) * (size_t)n);
  es_status s = rel ? ES_OK : fail(err, "out of memory");
  double cpu_secs = NAN;
  if (s == ES_OK && fscanf(f, "# seconds %lf cpu %lf", &secs, &cpu_secs) < 1)
    s = fail(err, "peer output: no time");
  int agree = 0, c = 0;
  for (int m = 0; m < NMAPS && s == ES_OK; m++)
    for (size_t k = 0; k < (size_t)mp[m].n1 * mp[m].n2 && s == ES_OK; k++, c++) {
      double dg, star;
      int st;
      if (fscanf(f, "%lf %lf %d", &dg, &star, &st) != 3) {
        s = fail(err, "peer output: too few cells");
        break;
      }
      rel[c] = fabs(dg - mp[m].dGamma[k]) / mp[m].dGamma[k];
      agree += st == mp[m].state[k];
    }
  fclose(f);
  if (s == ES_OK) {
    b->cheb_ran = 1;
    b->cheb_cells = n;
    b->cheb_cell = secs / n;
    b->cheb_cpu_cell = cpu_secs / n;
    b->cheb_states_agree = agree;
    qsort(rel, (size_t)n, sizeof(double), cmp_double);
    b->cheb_max_rel = rel[n - 1];
    b->cheb_median_rel = rel[n / 2];
  }
  free(rel);
  return s;
}

static double map_cells(const es_params *p) { return (double)p->n_theta1 * p->n_theta2; }

static es_status write_h5(const char *path, const es_params *p, const bench *b, es_err *err) {
  es_h5 *h = NULL;
  es_status s = es_h5_create(&h, path, "bench", p, err);
  if (s != ES_OK) return s;
  double secs[MAXSTAGES], steps[MAXSTAGES];
  char names[MAXSTAGES * 64] = "";
  for (int i = 0; i < b->ns; i++) {
    secs[i] = b->st[i].seconds;
    steps[i] = b->st[i].steps;
    if (i) strcat(names, ",");
    strcat(names, b->st[i].name);
  }
  size_t ns[1] = {(size_t)b->ns}, nc[1] = {(size_t)b->ncells}, nm[1] = {NMAPS};
  if (b->ns > 0) {
    s = es_h5_write_double(h, "/stages/seconds", secs, 1, ns, "s", err);
    if (s == ES_OK) s = es_h5_write_double(h, "/stages/steps", steps, 1, ns, "1 (DNS stages)", err);
    if (s == ES_OK) s = es_h5_attr_text(h, "/stages", "names", names, err);
  }
  double cnt[NMAPS * 3];
  for (int m = 0; m < NMAPS; m++)
    for (int k = 0; k < 3; k++) cnt[3 * m + k] = (double)b->map_counts[m][k];
  size_t nc3[2] = {NMAPS, 3};
  if (s == ES_OK) s = es_h5_write_double(h, "/maps/d_over_l", b->map_dl, 1, nm, "1", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/maps/seconds", b->map_seconds, 1, nm, "s", err);
  if (s == ES_OK)
    s = es_h5_write_double(h, "/maps/counts", cnt, 2, nc3, "cells: in, anti, intermediate", err);
  if (s == ES_OK) s = es_h5_attr_int(h, "/maps", "threads", b->threads, err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/maps", "cells_per_map", map_cells(p), err);
  double dns[2 * NDNS];
  for (int v = 0; v < NDNS; v++) dns[v] = b->dns_rate[v], dns[NDNS + v] = b->dns_sim_rate[v];
  size_t n8[1] = {2 * NDNS}, n4[1] = {NDNS};
  if (s == ES_OK)
    s = es_h5_write_double(h, "/dns/rates", dns, 1, n8,
                           "steps/s (RK4 dynamic, the same with the Chebyshev interpolants of "
                           "M, RK4 frozen, adaptive dynamic), then simulated time units per s "
                           "(same order)", err);
  if (s == ES_OK)
    s = es_h5_write_double(h, "/dns/cpu_rates", b->dns_cpu_rate, 1, n4,
                           "steps per s of CPU time (same order)", err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/dns", "cheb_final_dphi_difference", b->cheb_dphi_diff, err);
  if (s == ES_OK)
    s = es_h5_attr_double(h, "/dns", "dynamic_cheb_over_frozen_cpu_rate",
                          b->dns_cpu_rate[1] / b->dns_cpu_rate[2], err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/dns", "cheb_sync_time_rel_difference", b->cheb_sync_rel, err);
  if (s == ES_OK) s = es_h5_write_double(h, "/peer/theta1", b->theta1, 1, nc, "rad", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/peer/theta2", b->theta2, 1, nc, "rad", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/peer/d", b->d, 1, nc, "um", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/peer/dGamma_ours", b->dg_ours, 1, nc, "rad/(1/omega)", err);
  if (s == ES_OK && b->peer_ran)
    s = es_h5_write_double(h, "/peer/dGamma_peer", b->dg_peer, 1, nc, "rad/(1/omega)", err);
  double ratio = b->peer_ran ? b->peer_cell / b->cell_1core : NAN;
  double maps_total = b->map_seconds[0] + b->map_seconds[1];
  double peer_maps = b->peer_cell * NMAPS * map_cells(p);
  const char *an[] = {"cell_seconds_ours_1core", "cell_seconds_peer", "ratio_per_core",
                      "peer_both_maps_seconds_extrapolated", "ratio_wall_both_maps",
                      "max_rel_dGamma_difference", "max_dphi_star_difference", "load_average"};
  double av[] = {b->cell_1core, b->peer_ran ? b->peer_cell : NAN, ratio,
                 b->peer_ran ? peer_maps : NAN, b->peer_ran ? peer_maps / maps_total : NAN,
                 b->peer_ran ? b->max_rel_diff : NAN, b->peer_ran ? b->max_star_diff : NAN,
                 b->load};
  for (int i = 0; i < 8 && s == ES_OK; i++) s = es_h5_attr_double(h, "/peer", an[i], av[i], err);
  if (s == ES_OK) s = es_h5_attr_int(h, "/peer", "states_agree", b->states_agree, err);
  const char *cn[] = {"cell_seconds_1thread", "cell_seconds_2threads", "computed_fraction",
                      "computed_cell_seconds_1core", "flops_per_computed_cell",
                      "flops_per_map_cell", "cpu_mhz", "peer_cheb_cell_seconds",
                      "peer_cheb_max_rel_dGamma_difference",
                      "peer_cheb_median_rel_dGamma_difference"};
  double cv[] = {b->cell_map[0], b->cell_map[1], b->computed_fraction, b->cell_1core,
                 b->flops_cell, b->flops_cell * b->computed_fraction, b->mhz,
                 b->cheb_ran ? b->cheb_cell : NAN, b->cheb_ran ? b->cheb_max_rel : NAN,
                 b->cheb_ran ? b->cheb_median_rel : NAN};
  size_t n2[1] = {2};
  if (s == ES_OK)
    s = es_h5_write_double(h, "/cell/seconds_per_map_cell", b->cell_map, 1, n2,
                           "s (1 thread, 2 threads; both 1° maps, mirror cells copied)", err);
  for (int i = 0; i < 10 && s == ES_OK; i++) s = es_h5_attr_double(h, "/cell", cn[i], cv[i], err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/cell", "cell_cpu_seconds_1thread", b->cell_map_cpu, err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/cell", "peer_cheb_cpu_cell_seconds", b->cheb_cpu_cell, err);
  if (s == ES_OK) s = es_h5_attr_int(h, "/cell", "peer_cheb_states_agree", b->cheb_states_agree, err);
  if (s == ES_OK) s = es_h5_attr_int(h, "/cell", "peer_cheb_cells", b->cheb_cells, err);
  if (s == ES_OK) s = es_h5_attr_int(h, "/peer", "ran", b->peer_ran, err);
  double ids[MAXCPU];
  size_t ncpu[1] = {(size_t)b->ncpu};
  for (int i = 0; i < b->ncpu; i++) ids[i] = b->cpu_id[i];
  if (s == ES_OK && b->ncpu) {
    s = es_h5_write_double(h, "/cpu/id", ids, 1, ncpu, "core number", err);
    if (s == ES_OK)
      s = es_h5_write_double(h, "/cpu/seconds_per_map_cell", b->cell_on_cpu, 1, ncpu,
                             "s (1 thread pinned to the core; both 1° maps)", err);
    if (s == ES_OK)
      s = es_h5_write_double(h, "/cpu/dns_rk4_dynamic_rate", b->dns_on_cpu, 1, ncpu,
                             "steps/s (1 thread pinned to the core; scene B)", err);
    if (s == ES_OK)
      s = es_h5_write_double(h, "/cpu/dns_rk4_dynamic_cheb_rate", b->dns_cheb_on_cpu, 1, ncpu,
                             "steps/s (the same with the Chebyshev interpolants of M)", err);
    if (s == ES_OK) s = es_h5_attr_int(h, "/cpu", "best", b->best_cpu, err);
  }
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "both_maps_seconds", maps_total, err);
  if (s == ES_OK) s = es_h5_attr_int(h, "/", "goal_maps_5s", maps_total <= 5.0, err);
  if (s == ES_OK) s = es_h5_attr_int(h, "/", "goal_peer_300x", b->peer_ran && ratio >= 300, err);
  if (s == ES_OK) s = es_h5_commit(h, err);
  else es_h5_discard(h);
  return s;
}

static void fmt_t(char *buf, size_t n, double t) {
  if (!isfinite(t)) snprintf(buf, n, "–");
  else if (t < 1e-3) snprintf(buf, n, "%.3g µs", t * 1e6);
  else if (t < 1) snprintf(buf, n, "%.3g ms", t * 1e3);
  else snprintf(buf, n, "%.3g s", t);
}

static es_status write_md(const char *path, const es_params *p, const bench *b, es_err *err) {
  char tmp[1300];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) return es_err_set(err, ES_EFAIL, "bench", "cannot write '%s'", tmp);
  char t1[32], t2[32];
  fprintf(f, "Benchmarks (`make bench`), %d OpenMP threads, load average %.2f at the end of the "
          "run (other processes share the cores).\n\n", b->threads, b->load);
  fprintf(f, "| stage (paper's settings, whole program incl. I/O) | wall time | DNS steps/s |\n"
          "|---|---|---|\n");
  for (int i = 0; i < b->ns; i++) {
    fmt_t(t1, sizeof t1, b->st[i].seconds);
    if (isfinite(b->st[i].steps))
      fprintf(f, "| %s | %s | %.3g |\n", b->st[i].name, t1, b->st[i].steps / b->st[i].seconds);
    else
      fprintf(f, "| %s | %s | |\n", b->st[i].name, t1);
  }
  double maps_total = b->map_seconds[0] + b->map_seconds[1];
  fprintf(f, "\n| state map, %d x %d cells, dynamic geometry, n = %d, degree %d | time (%d threads) "
          "| in / anti / intermediate |\n|---|---|---|\n", p->n_theta1, p->n_theta2, p->n,
          p->cheb, b->threads);
  for (int m = 0; m < NMAPS; m++) {
    fmt_t(t1, sizeof t1, b->map_seconds[m]);
    fprintf(f, "| d/l = %g | %s | %ld / %ld / %ld |\n", b->map_dl[m], t1, b->map_counts[m][0],
            b->map_counts[m][1], b->map_counts[m][2]);
  }
  fmt_t(t1, sizeof t1, maps_total);
  fprintf(f, "| both maps (goal <= 5 s on 2 cores) | %s | %s |\n", t1,
          maps_total <= 5 ? "goal met" : "goal missed");
  fprintf(f, "\n| DNS, scene B, t = 25000 (best of 5) | steps/s (wall) | steps/s (CPU time) | "
          "simulated time / s (wall) |\n|---|---|---|---|\n");
  const char *dn[NDNS] = {"RK4 dt = 0.1, dynamic geometry",
                          "RK4 dt = 0.1, dynamic, `--compliance chebyshev` (piecewise M, M⁻¹)",
                          "RK4 dt = 0.1, frozen geometry", "adaptive rk8pd rtol 1e-12, dynamic"};
  for (int v = 0; v < NDNS; v++)
    fprintf(f, "| %s | %.3g | %.3g | %.3g |\n", dn[v], b->dns_rate[v], b->dns_cpu_rate[v],
            b->dns_sim_rate[v]);
  fprintf(f, "\nDynamic geometry against frozen, steps/s of CPU time: %.3f with the interpolants "
          "(goal >= 0.6), %.3f with the kernels.\n", b->dns_cpu_rate[1] / b->dns_cpu_rate[2],
          b->dns_cpu_rate[0] / b->dns_cpu_rate[2]);
  fprintf(f, "\nThe interpolants of M against the kernels in the same run: final Δφ differs by "
          "%.2g rad, the synchronisation time by %.2g relative.\n", b->cheb_dphi_diff,
          b->cheb_sync_rel);
  fmt_t(t1, sizeof t1, b->cell_1core);
  fprintf(f, "\nNumPy/SciPy peer (tests/bench/statemap_peer.py: i0e/i1e kernel, nodal sums "
          "over all n² node pairs, brentq roots) on %d cells of the two maps:\n\n",
          b->ncells);
  fprintf(f, "| | per cell, one core | both maps |\n|---|---|---|\n");
  fmt_t(t2, sizeof t2, maps_total);
  fprintf(f, "| elastosync (C, Chebyshev-Fourier) | %s | %s (%d threads) |\n", t1, t2, b->threads);
  if (b->peer_ran) {
    double ratio = b->peer_cell / b->cell_1core, peer_maps = b->peer_cell * NMAPS * map_cells(p);
    fmt_t(t1, sizeof t1, b->peer_cell);
    fmt_t(t2, sizeof t2, peer_maps);
    fprintf(f, "| peer (NumPy/SciPy) | %s | %s (1 thread, extrapolated) |\n", t1, t2);
    fprintf(f, "| ratio | **%.0fx** per core (goal >= 300x: %s) | %.0fx wall |\n\n", ratio,
            ratio >= 300 ? "met" : "missed", peer_maps / maps_total);
    fprintf(f, "Agreement on those cells: max |dGamma_peer / dGamma - 1| = %.2g, states agree in "
            "%d of %d, max |dphi*_peer - dphi*| = %.2g rad.\n", b->max_rel_diff,
            b->states_agree, b->ncells, b->max_star_diff);
  } else {
    fprintf(f, "| peer (NumPy/SciPy) | not run (python3-numpy/scipy/h5py missing) | |\n");
  }
  /* per map cell, the two peers and the floor */
  double fr = b->computed_fraction, fl = b->flops_cell * fr;
  fprintf(f, "\n### State-map cell (both 1° maps, %d x %d x 2 cells, n = %d, degree %d)\n\n",
          p->n_theta1, p->n_theta2, p->n, p->cheb);
  fprintf(f, "Mirror cells are copied: %.1f %% of the cells are computed (exchange and "
          "exchange+reflection of the cells), as bin/statemap does. On the shared 2-core machine "
          "wall times measure the other processes too; the thread's CPU time is the better "
          "single-core figure.\n\n", 100 * fr);
  fprintf(f, "| | µs per map cell | what it measures |\n|---|---|---|\n");
  fprintf(f, "| elastosync, 1 thread | **%.2f** (goal <= 5); %.2f of CPU time | "
          "es_statemap_compute on both maps, wall time (and the thread's CPU time) / cells |\n",
          1e6 * b->cell_map[0], 1e6 * b->cell_map_cpu);
  fprintf(f, "| elastosync, 2 threads | %.2f | the same on 2 OpenMP threads |\n",
          1e6 * b->cell_map[1]);
  fprintf(f, "| elastosync, one computed cell | %.2f | es_gamma_compute alone (no symmetry), "
          "one core |\n", 1e6 * b->cell_1core);
  if (b->cheb_ran)
    fprintf(f, "| NumPy peer, same algorithm | %.1f; %.1f of CPU time | statemap_peer_cheb.py: "
            "the same Chebyshev/correlation method batched over all %d cells, one core, every "
            "cell computed |\n", 1e6 * b->cheb_cell, 1e6 * b->cheb_cpu_cell, b->cheb_cells);
  if (b->peer_ran)
    fprintf(f, "| NumPy peer, nodal | %.0f | statemap_peer.py: M at all n² node pairs per cell "
            "(another algorithm), one core |\n", 1e6 * b->peer_cell);
  if (b->ncpu > 1) { /* the cores one by one: they need not be alike */
    fprintf(f, "\nOne thread pinned to each core in turn:");
    for (int c = 0; c < b->ncpu; c++)
      fprintf(f, "%s core %d %.2f µs a map cell, %.3g DNS steps/s (RK4, dynamic; %.3g with "
              "the interpolants of M)", c ? ";" : "", b->cpu_id[c], 1e6 * b->cell_on_cpu[c],
              b->dns_on_cpu[c], b->dns_cheb_on_cpu[c]);
    fprintf(f, ". The one-core figures above and both peers ran on the fastest, core %d.\n",
            b->best_cpu);
  }
  fprintf(f, "\nRatios (peer / elastosync on 1 thread, per map cell): ");
  if (b->cheb_ran)
    fprintf(f, "algorithm-matched peer **%.0fx** (%.0fx in CPU time; %.0fx per computed cell, "
            "i.e. without the symmetry, which the peer does not use); ",
            b->cheb_cell / b->cell_map[0], b->cheb_cpu_cell / b->cell_map_cpu,
            b->cheb_cell / b->cell_1core);
  if (b->peer_ran)
    fprintf(f, "nodal peer %.0fx (algorithm plus implementation). ", b->peer_cell / b->cell_map[0]);
  fprintf(f, "\n\n");
  if (b->cheb_ran)
    fprintf(f, "Algorithm-matched peer against our maps, cell by cell: states agree in %d of %d "
            "cells; |dGamma_peer / dGamma - 1| median %.2g, max %.2g (the max in the cells of "
            "smallest ΔΓ, where Γ2 - Γ1 cancels).\n\n", b->cheb_states_agree, b->cheb_cells,
            b->cheb_median_rel, b->cheb_max_rel);
  fprintf(f, "Floor from an operation count (tests/bench/bench.c: flops_per_cell): %.0f flops per "
          "computed cell, %.0f per map cell; at %.0f MHz with two adds and two multiplies a "
          "cycle (four FP pipes, as AMD Zen and recent Intel cores have; no FMA: "
          "-ffp-contract=off) %.2f µs scalar, %.2f µs with 2-wide SSE2, %.2f µs with 4-wide "
          "SIMD per map cell; with one add and one multiply a cycle twice that.\n",
          b->flops_cell, fl, b->mhz, fl / (4 * b->mhz), fl / (8 * b->mhz), fl / (16 * b->mhz));
  if (fclose(f) != 0 || rename(tmp, path) != 0) {
    remove(tmp);
    return es_err_set(err, ES_EFAIL, "bench", "cannot write '%s'", path);
  }
  return ES_OK;
}

/* Pins the calling thread to one core (cpu >= 0) or back to the set it had
 * (cpu < 0; *keep holds it, saved by the first call). */
static es_status pin(int cpu, cpu_set_t *keep, int *saved, es_err *err) {
  if (!*saved) {
    if (sched_getaffinity(0, sizeof *keep, keep) != 0) return fail(err, "sched_getaffinity failed");
    *saved = 1;
  }
  cpu_set_t one;
  CPU_ZERO(&one);
  if (cpu >= 0) CPU_SET(cpu, &one);
  if (sched_setaffinity(0, sizeof one, cpu >= 0 ? &one : keep) != 0)
    return fail(err, "sched_setaffinity failed");
  return ES_OK;
}

/* The one-thread map cell and the dynamic DNS rate on every core this
 * process may use; leaves the thread pinned to the fastest one (b->best_cpu). */
static es_status per_cpu(const es_params *p, const es_limitcycle *lc, const es_prc *z, bench *b,
                         cpu_set_t *keep, int *saved, es_err *err) {
  es_status s = pin(-1, keep, saved, err);
  b->ncpu = 0;
  for (int c = 0; s == ES_OK && c < CPU_SETSIZE && b->ncpu < MAXCPU; c++) {
    if (!CPU_ISSET(c, keep)) continue;
    int i = b->ncpu++;
    b->cpu_id[i] = c;
    s = pin(c, keep, saved, err);
    if (s == ES_OK) s = maps_per_cell(p, lc, z, 1, &b->cell_on_cpu[i], NULL, err);
    if (s == ES_OK) s = dns_rates(p, lc, b, 2, err); /* RK4 dynamic, kernels and interpolants */
    b->dns_on_cpu[i] = b->dns_rate[0];
    b->dns_cheb_on_cpu[i] = b->dns_rate[1];
  }
  int best = 0;
  for (int i = 1; i < b->ncpu; i++)
    if (b->cell_on_cpu[i] < b->cell_on_cpu[best]) best = i;
  b->best_cpu = b->ncpu ? b->cpu_id[best] : -1;
  if (s == ES_OK && b->ncpu) s = pin(b->best_cpu, keep, saved, err);
  return s;
}

/* The parameters of the runs: the paper's file and the input as a stage
 * would read them (-q). */
static es_status bench_params(const char *params, const char *prc, es_params *p, es_err *err) {
  static const char *const opts[] = {"input", NULL};
  static const es_stage st = {.prog = "bench", .purpose = "benchmarks", .options = opts};
  char *av[] = {"bench", "--params", (char *)params, "-i", (char *)prc, "-q", NULL};
  int done = 0;
  es_err_clear(err);
  es_status s = es_init(err);
  return s == ES_OK ? es_params_parse_cli(p, &st, 6, av, &done, err) : s;
}

/* bench --only cells: the one-thread µs per map cell alone (both maps, best
 * of 3), for profiling and instruction counts (perf stat) of that loop. */
static int cells_only(const char *params, const char *prc) {
  es_err err;
  es_params p;
  double wall = NAN, cpu = NAN;
  es_limitcycle lc = {0};
  es_prc z = {0};
  es_status s = bench_params(params, prc, &p, &err);
  if (s == ES_OK) s = es_stage_prepare_cycle(&p, &lc, &z, &err);
  if (s == ES_OK) s = maps_per_cell(&p, &lc, &z, 1, &wall, &cpu, &err);
  if (s == ES_OK) printf("us_per_map_cell = %.3f\nus_per_map_cell_cpu = %.3f\n", 1e6 * wall, 1e6 * cpu);
  es_prc_free(&z);
  es_limitcycle_free(&lc);
  if (s != ES_OK) fprintf(stderr, "bench: %s\n", err.msg);
  return s == ES_OK ? 0 : es_err_exit_code(s);
}

int main(int argc, char **argv) {
  const char *params = NULL, *prc = NULL, *stages = NULL, *scratch = NULL, *out = NULL,
             *peer = NULL, *peer_cheb = NULL, *only = NULL;
  int ncells = 200;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!strcmp(argv[i], "--params")) params = argv[i + 1];
    else if (!strcmp(argv[i], "--prc")) prc = argv[i + 1];
    else if (!strcmp(argv[i], "--stages")) stages = argv[i + 1];
    else if (!strcmp(argv[i], "--scratch")) scratch = argv[i + 1];
    else if (!strcmp(argv[i], "--out")) out = argv[i + 1];
    else if (!strcmp(argv[i], "--peer")) peer = argv[i + 1];
    else if (!strcmp(argv[i], "--peer-cheb")) peer_cheb = argv[i + 1];
    else if (!strcmp(argv[i], "--cells")) ncells = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--only")) only = argv[i + 1];
    else {
      fprintf(stderr, "bench: unknown option '%s'\n", argv[i]);
      return 2;
    }
  }
  if (only && strcmp(only, "cells")) {
    fprintf(stderr, "bench: --only: '%s' is not 'cells'\n", only);
    return 2;
  }
  if (only && params && prc) return cells_only(params, prc);
  if (!params || !prc || !stages || !scratch || !out || ncells < 2 || ncells % 2) {
    fprintf(stderr, "usage: bench --params FILE --prc FILE --stages FILE --scratch DIR --out DIR "
            "[--peer CMD] [--peer-cheb CMD] [--cells EVEN]\n"
            "       bench --params FILE --prc FILE --only cells   (µs per map cell, 1 thread)\n");
    return 2;
  }
  es_err err;
  es_params p;
  es_status s = bench_params(params, prc, &p, &err);
  bench *b = calloc(1, sizeof *b);
  es_limitcycle lc = {0};
  es_prc z = {0};
  es_statemap mp[NMAPS];
  memset(mp, 0, sizeof mp);
  if (s == ES_OK && !b) s = fail(&err, "out of memory");
  if (s == ES_OK) {
#ifdef _OPENMP
    b->threads = omp_get_max_threads();
#else
    b->threads = 1;
#endif
    b->ncells = ncells;
    double **arr[] = {&b->theta1, &b->theta2, &b->d, &b->dg_ours, &b->dg_peer, &b->star_ours,
                      &b->star_peer};
    for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++)
      if (!(*arr[i] = calloc((size_t)ncells, sizeof(double)))) s = fail(&err, "out of memory");
    b->state_ours = calloc((size_t)ncells, sizeof(int));
    b->state_peer = calloc((size_t)ncells, sizeof(int));
    if (!b->state_ours || !b->state_peer) s = fail(&err, "out of memory");
  }
  if (s == ES_OK) s = read_stages(stages, b, &err);
  if (s == ES_OK) s = es_stage_prepare_cycle(&p, &lc, &z, &err);
  if (s == ES_OK) fprintf(stderr, "[bench] state maps ...\n");
  /* the 2-thread maps first: OpenMP's threads are made here, on all cores */
  if (s == ES_OK) s = maps(&p, &lc, &z, b, mp, &err);
  cpu_set_t keep;
  int saved = 0;
  if (s == ES_OK) fprintf(stderr, "[bench] one thread on each core ...\n");
  if (s == ES_OK) s = per_cpu(&p, &lc, &z, b, &keep, &saved, &err);
  /* pinned to the fastest core from here to the 2-thread run */
  if (s == ES_OK) s = subset(&p, &lc, &z, mp, b, &err);
  if (s == ES_OK) fprintf(stderr, "[bench] µs per map cell on 1 and 2 threads ...\n");
  if (s == ES_OK) s = maps_per_cell(&p, &lc, &z, 1, &b->cell_map[0], &b->cell_map_cpu, &err);
  if (s == ES_OK) fprintf(stderr, "[bench] DNS steps per second ...\n");
  if (s == ES_OK) s = dns_rates(&p, &lc, b, NDNS, &err);
  if (s == ES_OK) s = pin(-1, &keep, &saved, &err);
  if (s == ES_OK) s = maps_per_cell(&p, &lc, &z, 2, &b->cell_map[1], NULL, &err);
  if (s == ES_OK) {
    b->computed_fraction = computed_fraction(p.n_theta1, p.n_theta2);
    b->flops_cell = flops_per_cell(p.n, p.cheb);
    b->mhz = cpu_mhz();
  }
  /* the peers on the same core as our one-core figures */
  char pinned[2][4200];
  const char *cmds[2] = {peer, peer_cheb};
  for (int i = 0; i < 2; i++)
    if (cmds[i] && *cmds[i]) {
      snprintf(pinned[i], sizeof pinned[i], "taskset -c %d %s", b->best_cpu, cmds[i]);
      cmds[i] = pinned[i];
    }
  if (s == ES_OK && peer && *peer) s = run_peer(cmds[0], scratch, prc, &p, b, &err);
  if (s == ES_OK && peer_cheb && *peer_cheb)
    s = run_peer_cheb(cmds[1], scratch, prc, &p, &lc, mp, b, &err);
  if (s == ES_OK && getloadavg(&b->load, 1) != 1) b->load = NAN;
  char h5[1200], md[1200];
  snprintf(h5, sizeof h5, "%s/bench.h5", out);
  snprintf(md, sizeof md, "%s/bench.md", out);
  if (s == ES_OK) s = write_h5(h5, &p, b, &err);
  if (s == ES_OK) s = write_md(md, &p, b, &err);
  for (int m = 0; m < NMAPS; m++) es_statemap_free(&mp[m]);
  es_prc_free(&z);
  es_limitcycle_free(&lc);
  if (b) {
    free(b->theta1); free(b->theta2); free(b->d); free(b->dg_ours); free(b->dg_peer);
    free(b->star_ours); free(b->star_peer); free(b->state_ours); free(b->state_peer);
  }
  free(b);
  if (s != ES_OK) {
    fprintf(stderr, "bench: %s\n", err.msg);
    return es_err_exit_code(s);
  }
  fprintf(stderr, "[bench] wrote %s and %s\n", h5, md);
  return 0;
}

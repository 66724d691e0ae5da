/* lockcheck: the lock criterion's false-lock rate, measured on direct
 * simulations started next to the phase model's unstable roots (part of
 * `make bench`; by hand for other settings). For every cell of a θ1 x θ2
 * grid at one distance and coupling, every unstable root u of Γ and every
 * offset δ, a run starts at u + δ with the criterion (stop when locked,
 * tmax the cap) and ends
 *   - locked more than 0.05 rad from u: right (it left the unstable root);
 *   - locked within 0.05 rad of u: a false lock;
 *   - drifting at the cap: undecided (counted apart).
 * Prints key = value lines: runs, false_locks, undecided, the false-lock
 * rate and its one-sided 95 % upper bound (3/runs when none is seen), then
 * one line a false lock.
 * usage: lockcheck --params FILE [--d-over-l X] [--coupling-scale S]
 *        [--n-theta1 N] [--n-theta2 N] [--tmax T] [--integration plain|projective]
 *        [--offsets d1,d2,...] (rad; each is used with both signs) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "es_dns.h"
#include "es_gamma.h"
#include "es_params.h"
#include "es_phase.h"
#include "es_prc.h"

#define MAXOFF 8

int main(int argc, char **argv) {
  const char *params = NULL, *integ = "projective", *offs = "1e-2,1e-4,1e-6";
  double dl = 2.5, scale = 1, tmax = 1e8;
  int n1 = 10, n2 = 19;
  for (int i = 1; i + 1 < argc; i += 2) {
    const char *k = argv[i], *v = argv[i + 1];
    if (!strcmp(k, "--params")) params = v;
    else if (!strcmp(k, "--d-over-l")) dl = atof(v);
    else if (!strcmp(k, "--coupling-scale")) scale = atof(v);
    else if (!strcmp(k, "--n-theta1")) n1 = atoi(v);
    else if (!strcmp(k, "--n-theta2")) n2 = atoi(v);
    else if (!strcmp(k, "--tmax")) tmax = atof(v);
    else if (!strcmp(k, "--integration")) integ = v;
    else if (!strcmp(k, "--offsets")) offs = v;
    else {
      fprintf(stderr, "lockcheck: error: unknown option '%s'\n", k);
      return 2;
    }
  }
  if (!params || n1 < 1 || n2 < 1 || !(tmax > 0) || (strcmp(integ, "plain") && strcmp(integ, "projective"))) {
    fprintf(stderr, "usage: lockcheck --params FILE [--d-over-l X] [--coupling-scale S] [--n-theta1 N] "
                    "[--n-theta2 N] [--tmax T] [--integration plain|projective] [--offsets d1,d2,...]\n");
    return 2;
  }
  double off[MAXOFF];
  int noff = 0;
  char buf[256];
  snprintf(buf, sizeof buf, "%s", offs);
  for (char *t = strtok(buf, ","); t && noff < MAXOFF; t = strtok(NULL, ",")) off[noff++] = fabs(atof(t));
  es_err err;
  es_params P;
  if (es_init(&err) != ES_OK) return 1;
  es_params_default(&P);
  const char *av[] = {"lockcheck", "--params", params, NULL};
  int done = 0;
  static const es_stage st = {"lockcheck", "", NULL, NULL, NULL, NULL};
  if (es_params_parse_cli(&P, &st, 3, (char **)av, &done, &err) != ES_OK) {
    fprintf(stderr, "lockcheck: %s\n", err.msg);
    return 2;
  }
  es_limitcycle lc;
  es_prc z;
  if (es_limitcycle_compute(&lc, P.mu, P.n, P.rtol, NULL, NULL, &err) != ES_OK ||
      es_prc_adjoint(&lc, P.rtol, &z, &err) != ES_OK) {
    fprintf(stderr, "lockcheck: %s\n", err.msg);
    return 1;
  }
  double k = es_params_stiffness(&P);
  long runs = 0, falses = 0, undecided = 0, roots = 0;
  int failed = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : runs, falses, undecided, roots, failed)
  for (int c = 0; c < n1 * n2; c++) {
    double t1 = n1 > 1 ? (M_PI / 2) * (c / n2) / (n1 - 1) : 0;
    double t2 = n2 > 1 ? M_PI * (c % n2) / (n2 - 1) : 0;
    es_err e;
    es_pair g;
    es_params_pair(&g, &P);
    es_compliance_pair_set(&g, t1, t2, dl * P.l);
    if (es_compliance_check_separation(&g, t1, t2, dl * P.l, &e) != ES_OK) continue;
    es_gamma_workspace *ws = NULL;
    if (es_gamma_workspace_alloc(&ws, &lc, &z, P.cheb, &e) != ES_OK ||
        es_gamma_compute(ws, &g, k, P.geometry, scale, &e) != ES_OK) {
      failed++;
      es_gamma_workspace_free(ws);
      continue;
    }
    const es_gamma_result *gr = es_gamma_workspace_result(ws);
    es_mcheb fit;
    int cheb = es_mcheb_fit(&fit, &g, ES_DNS_CHEB_MARGIN * lc.x_max, ES_DNS_CHEB_TOL, &e) == ES_OK;
    for (int u = 0; u < gr->nunstable; u++) {
      roots++;
      for (int j = 0; j < 2 * noff; j++) {
        double d0 = gr->unstable[u] + (j % 2 ? -1 : 1) * off[j / 2];
        es_dns_config cf = {.sys = {.pair = &g, .mu = lc.mu, .k = k, .scale = scale, .geometry = P.geometry},
                            .method = ES_DNS_RK4, .dt = P.dt, .tmax = tmax, .dphi0 = d0,
                            .compliance = cheb ? ES_DNS_M_CHEBYSHEV : ES_DNS_M_EXACT, .fit = cheb ? &fit : NULL,
                            .lock = {.tol = P.lock_tol, .efolds = P.lock_window, .stop = ES_LOCK_STOP_LOCKED},
                            .integration = strcmp(integ, "plain") ? ES_DNS_PROJECTIVE : ES_DNS_PLAIN,
                            .readout = ES_DNS_READOUT_NEWTON};
        es_dns_result r;
        if (es_dns_run(&cf, &lc, &r, &e) != ES_OK) {
          failed++;
          continue;
        }
        runs++;
        double away = fabs(es_phase_wrap(r.final_dphi - gr->unstable[u]));
        if (r.verdict != ES_LOCK_LOCKED) {
          undecided++;
        } else if (away <= 0.05) {
          falses++;
#pragma omp critical
          printf("false_lock theta1=%.1f theta2=%.1f unstable=%.6f dphi0=%.6f final=%.6f t_end=%.6g slope=%.3g\n",
                 t1 * 180 / M_PI, t2 * 180 / M_PI, gr->unstable[u], d0, r.final_dphi, r.t_end, r.slope);
        }
        es_dns_result_free(&r);
      }
    }
    if (cheb) es_mcheb_free(&fit);
    es_gamma_workspace_free(ws);
  }
  printf("cells = %d\nunstable_roots = %ld\nruns = %ld\nfalse_locks = %ld\nundecided = %ld\nfailed = %d\n",
         n1 * n2, roots, runs, falses, undecided, failed);
  printf("false_lock_rate = %.6g\n", runs ? (double)falses / runs : NAN);
  /* none in n: p <= 3/n at 95 % (the rule of three); otherwise the normal bound */
  double p = runs ? (double)falses / runs : NAN;
  printf("false_lock_rate_95 = %.6g\n", runs ? (falses ? p + 1.645 * sqrt(p * (1 - p) / runs) : 3.0 / runs) : NAN);
  es_prc_free(&z);
  es_limitcycle_free(&lc);
  return failed ? 1 : 0;
}

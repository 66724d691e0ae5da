#include "es_statemap.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "es_compliance.h"
#include "es_gamma.h"
#include "es_model.h"

void es_statemap_free(es_statemap *m) {
  free(m->theta1);
  free(m->theta2);
  free(m->state);
  free(m->n_stable);
  free(m->dGamma);
  free(m->dphi_star);
  free(m->model);
  free(m->model_error);
  memset(m, 0, sizeof *m);
}

es_status es_statemap_compute(const es_statemap_config *cfg, const es_limitcycle *lc,
                              const es_prc *z, double d, int n1, int n2,
                              es_progress_fn progress, void *ctx, es_statemap *m,
                              es_err *err) {
  const char *fn = "es_statemap_compute";
  memset(m, 0, sizeof *m);
  if (n1 < 2 || n2 < 2)
    return es_err_set(err, ES_EINVAL, fn, "angle grid %d x %d: need at least 2 points each", n1, n2);
  size_t cells = (size_t)n1 * (size_t)n2;
  m->n1 = n1;
  m->n2 = n2;
  m->d = d;
  m->theta1 = malloc(sizeof(double) * (size_t)n1);
  m->theta2 = malloc(sizeof(double) * (size_t)n2);
  m->state = malloc(cells);
  m->n_stable = malloc(cells);
  m->dGamma = malloc(sizeof(double) * cells);
  m->dphi_star = malloc(sizeof(double) * cells);
  int tiers = cfg->use_model;
  es_model model = cfg->model;
  const es_gamma_config *cp = &cfg->coupling;
  if (tiers) {
    m->model = malloc(cells);
    m->model_error = malloc(sizeof(double) * cells);
  }
  if (!m->theta1 || !m->theta2 || !m->state || !m->n_stable || !m->dGamma || !m->dphi_star ||
      (tiers && (!m->model || !m->model_error))) {
    es_statemap_free(m);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for %zu cells (%.3g MB)", cells,
                      cells * 26.0 / 1e6);
  }
  for (int i = 0; i < n1; i++) m->theta1[i] = 0.5 * M_PI * i / (n1 - 1);
  for (int j = 0; j < n2; j++) m->theta2[j] = M_PI * j / (n2 - 1);
  /* the closest approach over all orientations is the collinear one */
  es_status s = es_compliance_check_separation(&cfg->pair, 0.0, 0.0, d, err);
  if (s != ES_OK) {
    es_statemap_free(m);
    return es_err_chain(err, fn);
  }
  double k = cp->k;
  es_status shared = ES_OK;
  es_err first;
  es_err_clear(&first);
  long done = 0;
#pragma omp parallel
  {
    es_err e;
    es_err_clear(&e);
    es_gamma_workspace *ws = NULL;
    es_model_workspace *mw = NULL;
    es_status ls = tiers ? es_model_workspace_alloc(&mw, lc, z, cp->cheb, &e)
                         : es_gamma_workspace_alloc(&ws, lc, z, cp->cheb, &e);
    es_pair g = cfg->pair;
#pragma omp for schedule(dynamic, 8)
    for (long c = 0; c < (long)cells; c++) {
      if (ls != ES_OK) continue;
      int i = (int)(c / n2), j = (int)(c % n2);
      es_compliance_pair_set(&g, m->theta1[i], m->theta2[j], d);
      es_model_choice ch;
      if (tiers)
        ls = es_model_compute(mw, &g, k, model, cfg->tolerance, cp->coupling_scale, &ch, &e);
      else
        ls = es_gamma_compute(ws, &g, k, cp->geometry, cp->coupling_scale, &e);
      if (ls == ES_OK) {
        const es_gamma_result *r = tiers ? es_model_result(mw) : es_gamma_workspace_result(ws);
        if (tiers) {
          m->model[c] = (signed char)ch.used;
          m->model_error[c] = ch.error_estimate;
        }
        m->state[c] = (signed char)r->state;
        m->n_stable[c] = (signed char)(r->nstable > 127 ? 127 : r->nstable);
        m->dGamma[c] = r->dGamma;
        m->dphi_star[c] = r->dphi_star;
      }
      long nd;
#pragma omp atomic capture
      nd = ++done;
#ifdef _OPENMP
      if (progress && omp_get_thread_num() == 0) progress(ctx, (double)nd / (double)cells);
#else
      if (progress) progress(ctx, (double)nd / (double)cells);
#endif
    }
    if (ls != ES_OK) {
#pragma omp critical
      if (shared == ES_OK) {
        shared = ls;
        first = e;
      }
    }
    es_gamma_workspace_free(ws);
    es_model_workspace_free(mw);
  }
  if (shared != ES_OK) {
    *err = first;
    es_statemap_free(m);
    return es_err_chain(err, fn);
  }
  for (size_t c = 0; c < cells; c++) m->counts[(int)m->state[c]]++;
  return ES_OK;
}

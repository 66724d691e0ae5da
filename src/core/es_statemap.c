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

/* The mirror images of cell (i, j) that are grid cells. The pair is the
 * same physical configuration after
 *   exchange            (θ1, θ2) -> (θ2, θ1), θ2 <= π/2,
 *   exchange+reflection (θ1, θ2) -> (π - θ2, π - θ1), θ2 >= π/2,
 * both of which swap the cells' labels, turning Γ(Δφ) into -Γ(-Δφ): same ΔΓ
 * and state, Δφ* -> -Δφ*. The images are grid cells when the steps in θ1
 * and θ2 are equal, n2 - 1 = 2 (n1 - 1) (the 1° maps); on other grids every
 * cell is computed. Returns the number of images with their swap flags. */
static int mirror_images(int n1, int n2, int i, int j, long img[3], int swap[3]) {
  int k = 0, last2 = n2 - 1, last1 = n1 - 1;
  if (last2 == 2 * last1) {
    if (j <= last1) img[k] = (long)j * n2 + i, swap[k++] = 1;
    if (j >= last1) img[k] = (long)(last2 - j) * n2 + (last2 - i), swap[k++] = 1;
  }
  return k;
}

/* rep[c]: the smallest cell index of c's orbit under the mirror maps;
 * flip[c]: 1 if the path from rep[c] to c swaps the labels an odd number of
 * times. Orbits have at most 8 cells; a breadth-first walk finds them. */
static void mirror_orbits(int n1, int n2, long *rep, signed char *flip) {
  long cells = (long)n1 * n2;
  for (long c = 0; c < cells; c++) rep[c] = -1;
  for (long c = 0; c < cells; c++) {
    if (rep[c] >= 0) continue;
    long orbit[16];
    int no = 1;
    orbit[0] = c;
    rep[c] = c;
    flip[c] = 0;
    for (int h = 0; h < no; h++) {
      long img[3];
      int swap[3];
      long o = orbit[h];
      int k = mirror_images(n1, n2, (int)(o / n2), (int)(o % n2), img, swap);
      for (int t = 0; t < k; t++)
        if (rep[img[t]] < 0 && no < 16) {
          rep[img[t]] = c;
          flip[img[t]] = (signed char)(flip[o] ^ swap[t]);
          orbit[no++] = img[t];
        }
    }
  }
}

es_status es_statemap_grid_alloc(int n1, int n2, double **theta1, double **theta2, es_err *err) {
  *theta1 = *theta2 = NULL;
  if (n1 < 2 || n2 < 2)
    return es_err_set(err, ES_EINVAL, "es_statemap_grid_alloc",
                      "angle grid %d x %d: need at least 2 points each", n1, n2);
  *theta1 = malloc(sizeof(double) * (size_t)n1);
  *theta2 = malloc(sizeof(double) * (size_t)n2);
  if (!*theta1 || !*theta2) {
    free(*theta1), free(*theta2);
    *theta1 = *theta2 = NULL;
    return es_err_set(err, ES_ENOMEM, "es_statemap_grid_alloc", "out of memory for the angle grid");
  }
  for (int i = 0; i < n1; i++) (*theta1)[i] = 0.5 * M_PI * i / (n1 - 1);
  for (int j = 0; j < n2; j++) (*theta2)[j] = M_PI * j / (n2 - 1);
  return ES_OK;
}

es_status es_statemap_compute(const es_statemap_config *cfg, const es_limitcycle *lc,
                              const es_prc *z, double d, int n1, int n2,
                              es_progress_fn progress, void *ctx, es_statemap *m,
                              es_err *err) {
  const char *fn = "es_statemap_compute";
  memset(m, 0, sizeof *m);
  if (es_statemap_grid_alloc(n1, n2, &m->theta1, &m->theta2, err) != ES_OK)
    return es_err_chain(err, fn);
  size_t cells = (size_t)n1 * (size_t)n2;
  m->n1 = n1;
  m->n2 = n2;
  m->d = d;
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
  long *rep = malloc(sizeof(long) * cells), *todo = malloc(sizeof(long) * cells);
  signed char *flip = malloc(cells);
  if (!m->state || !m->n_stable || !m->dGamma || !m->dphi_star ||
      (tiers && (!m->model || !m->model_error)) || !rep || !todo || !flip) {
    free(rep), free(todo), free(flip);
    es_statemap_free(m);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for %zu cells (%.3g MB)", cells,
                      cells * 26.0 / 1e6);
  }
  /* the closest approach over all orientations is the collinear one */
  es_status s = es_compliance_check_separation(&cfg->pair, 0.0, 0.0, d, err);
  if (s != ES_OK) {
    free(rep), free(todo), free(flip);
    es_statemap_free(m);
    return es_err_chain(err, fn);
  }
  /* Each mirror orbit is computed once, at its first cell, and copied to the
   * others afterwards: the set of computed cells depends on the grid only,
   * so the map is the same at any thread count. */
  long ntodo = 0;
  if (cfg->no_symmetry)
    for (long c = 0; c < (long)cells; c++) rep[c] = c, flip[c] = 0;
  else
    mirror_orbits(n1, n2, rep, flip);
  for (long c = 0; c < (long)cells; c++)
    if (rep[c] == c) todo[ntodo++] = c;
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
    for (long t = 0; t < ntodo; t++) {
      if (ls != ES_OK) continue;
      long c = todo[t];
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
      if (progress && omp_get_thread_num() == 0) progress(ctx, (double)nd / (double)ntodo);
#else
      if (progress) progress(ctx, (double)nd / (double)ntodo);
#endif
    }
    es_err_keep_first(ls, &e, &shared, &first);
    es_gamma_workspace_free(ws);
    es_model_workspace_free(mw);
  }
  if (shared == ES_OK)
    for (long c = 0; c < (long)cells; c++) {
      long r = rep[c];
      if (r == c) continue;
      m->state[c] = m->state[r];
      m->n_stable[c] = m->n_stable[r];
      m->dGamma[c] = m->dGamma[r];
      /* the label swap mirrors Δφ, kept in (-π, π]: π stays π */
      double v = m->dphi_star[r];
      if (flip[c]) v = v >= M_PI ? v : -v;
      m->dphi_star[c] = v;
      if (tiers) {
        m->model[c] = m->model[r];
        m->model_error[c] = m->model_error[r];
      }
    }
  free(rep), free(todo), free(flip);
  if (shared != ES_OK) {
    *err = first;
    es_statemap_free(m);
    return es_err_chain(err, fn);
  }
  for (size_t c = 0; c < cells; c++) m->counts[(int)m->state[c]]++;
  return ES_OK;
}

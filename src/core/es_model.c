#include "es_model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "es_greens.h"

struct es_model_workspace {
  es_gamma_workspace *full; /* degree p: the result handed out */
  es_gamma_workspace *low;  /* degree ES_MODEL_LOW_DEGREE: estimates of the dynamic correction */
  double x_max;
};

es_status es_model_parse(const char *name, es_model *out, es_err *err) {
  static const char *names[] = {"dynamic", "frozen", "far-field", "auto"};
  for (int i = 0; i < 4; i++)
    if (name && !strcmp(name, names[i])) {
      *out = (es_model)i;
      return ES_OK;
    }
  return es_err_set(err, ES_EINVAL, "es_model_parse",
                    "model: '%s' is not one of auto, far-field, frozen, dynamic",
                    name ? name : "");
}

const char *es_model_name(es_model m) {
  switch (m) {
    case ES_MODEL_DYNAMIC: return "dynamic";
    case ES_MODEL_FROZEN: return "frozen";
    case ES_MODEL_FAR_FIELD: return "far-field";
    default: return "auto";
  }
}

es_status es_model_workspace_alloc(es_model_workspace **out, const es_limitcycle *lc,
                                   const es_prc *z, int cheb, es_err *err) {
  es_model_workspace *mw = calloc(1, sizeof *mw);
  if (!mw) return es_err_set(err, ES_ENOMEM, "es_model_workspace_alloc", "out of memory");
  mw->x_max = lc->x_max;
  es_status s = es_gamma_workspace_alloc(&mw->full, lc, z, cheb, err);
  if (s == ES_OK) s = es_gamma_workspace_alloc(&mw->low, lc, z, ES_MODEL_LOW_DEGREE, err);
  if (s != ES_OK) {
    es_model_workspace_free(mw);
    return es_err_chain(err, "es_model_workspace_alloc");
  }
  *out = mw;
  return ES_OK;
}

void es_model_workspace_free(es_model_workspace *mw) {
  if (!mw) return;
  es_gamma_workspace_free(mw->full);
  es_gamma_workspace_free(mw->low);
  free(mw);
}

es_gamma_result *es_model_result(es_model_workspace *mw) {
  return es_gamma_workspace_result(mw->full);
}

double es_model_series_distance(const es_gamma_result *a, const es_gamma_result *b) {
  double s = fabs(a->gre[0] - b->gre[0]);
  int nm = a->nmodes < b->nmodes ? a->nmodes : b->nmodes;
  for (int m = 1; m < nm; m++) s += 2 * hypot(a->gre[m] - b->gre[m], a->gim[m] - b->gim[m]);
  return s;
}

/* Point-dipole interaction coefficient, with the full self-compliances. */
static es_status far_coefficient(void *ctx, double X1, double X2, double *m, es_err *err) {
  const es_pair *g = ctx;
  double M11 = es_compliance_self(g, X1), M22 = es_compliance_self(g, X2);
  double M12 = es_compliance_cross_asymptotic(g, X1, X2);
  double det = M11 * M22 - M12 * M12;
  if (!(det > 0))
    return es_err_set(err, ES_EINVAL, "es_model_far_coefficient", "indefinite compliance");
  *m = -M12 / det;
  return ES_OK;
}

/* A priori bound on the relative error of the point-dipole M12 (the
 * substrate's dipole_error) for extensions up to x_max. */
static double far_field_bound(const es_pair *g, double x_max) {
  return es_substrate_dipole_error(&g->medium, g->d, g->theta1, g->theta2, g->span * g->l,
                                   g->span * (g->l + 2 * x_max));
}

/* Dynamic correction of the frozen tier: the full model at degree 3 against
 * the frozen result, relative to the frozen ΔΓ, doubled. Degree 2 is not
 * enough: the cycle's half-wave symmetry carries the leading dynamic part of
 * Γ in the cubic terms of m X (seed 7, draw 1441 of test_property: frozen
 * error 3.0e-3 of ΔΓ, degree 2 saw 4.7e-4, degree 3 all of it). */
static es_status dynamic_estimate(es_model_workspace *mw, const es_pair *g, double k,
                                  double scale, const es_gamma_result *frozen, double *eps,
                                  es_err *err) {
  es_status s = es_gamma_compute(mw->low, g, k, ES_GEOMETRY_DYNAMIC, scale, err);
  if (s != ES_OK) return s;
  const es_gamma_result *r = es_gamma_workspace_result(mw->low);
  *eps = frozen->dGamma > 0 ? 2 * es_model_series_distance(r, frozen) / frozen->dGamma : INFINITY;
  return ES_OK;
}

/* The effect of the half-space (gh) in place of the substrate of g: the
 * degree-3 dynamic Γ of both, their distance relative to the substrate's
 * ΔΓ, doubled (the truncation is alike on both sides: their difference is a
 * smooth function of M, which degree 3 resolves as for the frozen tier). */
static es_status substrate_estimate(es_model_workspace *mw, const es_pair *g, const es_pair *gh,
                                    double k, double scale, double *eps, es_err *err) {
  es_gamma_result *r = es_gamma_workspace_result(mw->low);
  es_status s = es_gamma_compute(mw->low, g, k, ES_GEOMETRY_DYNAMIC, scale, err);
  if (s != ES_OK) return s;
  es_gamma_result layer = *r; /* (the coefficients' arrays stay the workspace's: copied below) */
  int nm = r->nmodes;
  double *c = malloc(sizeof(double) * 2 * (size_t)(nm > 0 ? nm : 1));
  if (!c) return es_err_set(err, ES_ENOMEM, "es_model_substrate_estimate", "out of memory");
  memcpy(c, r->gre, sizeof(double) * (size_t)nm);
  memcpy(c + nm, r->gim, sizeof(double) * (size_t)nm);
  layer.gre = c;
  layer.gim = c + nm;
  s = es_gamma_compute(mw->low, gh, k, ES_GEOMETRY_DYNAMIC, scale, err);
  if (s == ES_OK)
    *eps = layer.dGamma > 0 ? 2 * es_model_series_distance(r, &layer) / layer.dGamma : INFINITY;
  free(c);
  return s;
}

es_status es_model_compute(es_model_workspace *mw, const es_pair *g0, double k, es_model model,
                           double tolerance, double scale, es_model_choice *ch, es_err *err) {
  const char *fn = "es_model_compute";
  es_status s = ES_OK;
  ch->error_estimate = 0;
  ch->m_evaluations = 0;
  ch->substrate_estimate = 0;
  ch->halfspace = 0;
  const es_pair *g = g0;
  es_pair gh;
  if (model == ES_MODEL_FAR_FIELD && es_substrate_far_power(&g0->medium) == 0)
    return es_err_set(err, ES_EINVAL, fn,
                      "model: far-field needs a point-dipole law of the substrate; the %s "
                      "(thickness h = %g um) has none",
                      g0->medium.type->name, g0->medium.h);
  if (model == ES_MODEL_AUTO && g0->medium.type != &es_greens_halfspace) {
    gh = *g0;
    es_substrate_init(&gh.medium, &es_greens_halfspace, g0->medium.sigma, g0->medium.nu,
                      g0->medium.E);
    double eps = INFINITY;
    s = substrate_estimate(mw, g0, &gh, k, scale, &eps, err);
    if (s != ES_OK) return es_err_chain(err, fn);
    ch->m_evaluations += 2 * (ES_MODEL_LOW_DEGREE + 1) * (ES_MODEL_LOW_DEGREE + 1);
    ch->substrate_estimate = eps;
    if (eps <= 0.5 * tolerance) {
      g = &gh;
      ch->halfspace = 1;
      tolerance -= eps;
    }
  }
  es_gamma_result *full = es_gamma_workspace_result(mw->full);
  if (model == ES_MODEL_FAR_FIELD || model == ES_MODEL_AUTO) {
    /* dynamic geometry with the point-dipole M12(X1, X2): cheap, since the
     * interaction needs no Bessel sums; only the multipole remainder is lost */
    ch->error_estimate = far_field_bound(g, mw->x_max);
    ch->used = ES_MODEL_FAR_FIELD;
    if (model == ES_MODEL_FAR_FIELD || ch->error_estimate <= tolerance) {
      s = es_gamma_compute_custom(mw->full, g, far_coefficient, (void *)g, k, ES_GEOMETRY_DYNAMIC,
                                  scale, err);
      if (s != ES_OK) return es_err_chain(err, fn);
      if (ch->halfspace) ch->error_estimate += ch->substrate_estimate;
      return ES_OK;
    }
  }
  if (model == ES_MODEL_FROZEN || model == ES_MODEL_AUTO) {
    s = es_gamma_compute(mw->full, g, k, ES_GEOMETRY_FROZEN, scale, err);
    double eps_dyn = 0;
    if (s == ES_OK) s = dynamic_estimate(mw, g, k, scale, full, &eps_dyn, err);
    if (s != ES_OK) return es_err_chain(err, fn);
    ch->m_evaluations += 1 + (ES_MODEL_LOW_DEGREE + 1) * (ES_MODEL_LOW_DEGREE + 1);
    ch->error_estimate = eps_dyn;
    ch->used = ES_MODEL_FROZEN;
    if (model == ES_MODEL_FROZEN || eps_dyn <= tolerance) {
      if (ch->halfspace) ch->error_estimate += ch->substrate_estimate;
      return ES_OK;
    }
  }
  s = es_gamma_compute(mw->full, g, k, ES_GEOMETRY_DYNAMIC, scale, err);
  if (s != ES_OK) return es_err_chain(err, fn);
  int q = es_gamma_workspace_degree(mw->full) + 1;
  ch->m_evaluations += (long)q * q;
  ch->error_estimate = ch->halfspace ? ch->substrate_estimate : 0;
  ch->used = ES_MODEL_DYNAMIC;
  return ES_OK;
}

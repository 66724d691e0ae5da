/* es_stage: what the stage programs share between parsing and writing:
 * the cycle and Z a stage computes with, and the premise check. */
#include "es_stage.h"

#include <stdio.h>
#include <string.h>

#include "es_cli.h"
#include "es_store.h"

es_status es_stage_prepare_cycle(const es_params *p, es_limitcycle *lc, es_prc *z, es_err *err) {
  const char *fn = "es_stage_prepare_cycle";
  memset(lc, 0, sizeof *lc);
  memset(z, 0, sizeof *z);
  if (p->input[0]) /* the file's μ and n win over the command line (they define the cycle) */
    return es_store_read_prc(p->input, p->rtol, lc, z, err) == ES_OK ? ES_OK
                                                                      : es_err_chain(err, fn);
  es_status s = es_limitcycle_compute(lc, p->mu, p->n, p->rtol, NULL, NULL, err);
  if (s == ES_OK) s = es_prc_adjoint(lc, p->rtol, z, err);
  if (s != ES_OK) {
    es_limitcycle_free(lc);
    return es_err_chain(err, fn);
  }
  return ES_OK;
}

es_status es_stage_prepare_gamma(const es_params *p, es_selfcycle *c, es_limitcycle *lc,
                                 es_prc *z, double *T0_bare, es_err *err) {
  es_status s = es_stage_prepare_cycle(p, lc, z, err);
  if (s == ES_OK && T0_bare) *T0_bare = lc->T0;
  if (s != ES_OK || strcmp(p->cycle, "self")) return s;
  es_pair g;
  es_params_pair(&g, p);
  es_selfcycle_init(c, &g, es_params_stiffness(p), p->geometry);
  double mu = lc->mu;
  int n = lc->n;
  es_prc_free(z);
  es_limitcycle_free(lc);
  return es_selfcycle_compute(c, mu, n, p->rtol, lc, z, err);
}

es_status es_stage_statemap_config(const es_params *p, es_statemap_config *c, es_err *err) {
  memset(c, 0, sizeof *c);
  es_params_pair(&c->pair, p);
  c->coupling = es_params_gamma_config(p);
  c->use_model = p->model[0] != '\0';
  c->tolerance = p->tolerance;
  c->model = ES_MODEL_DYNAMIC;
  if (c->use_model && es_model_parse(p->model, &c->model, err) != ES_OK)
    return es_err_context(err, "--model");
  return ES_OK;
}

es_status es_stage_weak_check(const es_params *p, const es_pair *g, double x_max,
                              const char *prog, int refuse, es_err *err) {
  es_weak_report rep;
  es_err e;
  es_err_clear(&e);
  es_status s = es_weak_check(g, es_params_stiffness(p), x_max, p->geometry,
                              p->coupling_scale, &rep, &e);
  if (s != ES_OK && refuse) {
    *err = e;
    return s;
  }
  if (rep.verdict != ES_WEAK_OK && !p->quiet)
    fprintf(stderr, "%s: %s%s\n", prog, rep.verdict == ES_WEAK_FAIL ? "warning: " : "",
            rep.message);
  return ES_OK;
}

int es_stage_run_begin(es_stage_run *r, const es_stage *st, int argc, char **argv) {
  memset(r, 0, sizeof *r);
  r->stage = st;
  int rc = es_cli_start(&r->p, st, argc, argv);
  es_err_clear(&r->err);
  r->t0 = es_cli_clock();
  return rc;
}

es_status es_stage_run_output(es_stage_run *r) {
  if (!r->p.output[0]) return ES_OK;
  return es_h5_create(&r->out, r->p.output, r->stage->prog, &r->p, &r->err);
}

es_status es_stage_run_cycle(es_stage_run *r) {
  return es_stage_prepare_gamma(&r->p, &r->self, &r->lc, &r->z, &r->T0_bare, &r->err);
}

es_status es_stage_run_commit(es_stage_run *r) {
  if (!r->out) return ES_OK;
  es_status s = es_h5_commit(r->out, &r->err);
  r->out = NULL;
  return s;
}

void es_stage_run_announce(const es_stage_run *r, const char *what) {
  es_cli_announce(&r->p, r->stage->prog, what, es_cli_clock() - r->t0);
}

int es_stage_run_end(es_stage_run *r, es_status s) {
  es_h5_discard(r->out);
  r->out = NULL;
  es_prc_free(&r->z);
  es_limitcycle_free(&r->lc);
  return s == ES_OK ? 0 : es_cli_fail(r->stage->prog, &r->err);
}

/* es_stage: glue between the parameters of a stage program and the core:
 * the cycle and phase sensitivity a stage computes with (read from -i or
 * computed), the configurations the core modules take, and the premise
 * check with its message on stderr. */
#ifndef ES_STAGE_H
#define ES_STAGE_H

#include "es_error.h"
#include "es_limitcycle.h"
#include "es_model.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_selfcycle.h"
#include "es_statemap.h"
#include "es_weak.h"

/* The cycle and Z: read from p->input (an output of bin/prc, schema
 * checked) if given, otherwise computed from p->mu, p->n, p->rtol. */
es_status es_stage_prepare_cycle(const es_params *p, es_limitcycle *lc, es_prc *z, es_err *err);
/* es_stage_prepare_cycle, then, with p->cycle = "self", the self-response
 * cycle in place of the bare one (c holds its force and must outlive lc);
 * T0_bare (may be NULL) receives the bare period. */
es_status es_stage_prepare_gamma(const es_params *p, es_selfcycle *c, es_limitcycle *lc,
                                 es_prc *z, double *T0_bare, es_err *err);
/* The state-map configuration of the parameters (ES_EINVAL naming --model
 * if the tier is unknown). */
es_status es_stage_statemap_config(const es_params *p, es_statemap_config *c, es_err *err);
/* es_weak_check on the stage's parameters; a warning (or, with refuse = 0,
 * a failure) is printed on stderr unless p->quiet; with refuse != 0 a
 * failure is returned as ES_EINVAL. */
es_status es_stage_weak_check(const es_params *p, const es_pair *g, double x_max,
                              const char *prog, int refuse, es_err *err);

#endif

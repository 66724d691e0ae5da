/* es_stage: glue between the parameters of a stage program and the core:
 * the cycle and phase sensitivity a stage computes with (read from -i or
 * computed), the configurations the core modules take, and the premise
 * check with its message on stderr. */
#ifndef ES_STAGE_H
#define ES_STAGE_H

#include "es_error.h"
#include "es_h5.h"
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
/* What a stage main holds from parsing to writing (parse → read → run →
 * write): its parameters, the error it reports, the clock, the output file
 * and the cycle with its Z. */
typedef struct {
  const es_stage *stage;
  es_params p;
  es_err err;
  double t0;        /* es_cli_clock() at the start */
  es_h5 *out;       /* the output file while it is written, NULL without -o */
  es_limitcycle lc; /* the cycle the phase reduction uses (es_stage_run_cycle) */
  es_prc z;
  es_selfcycle self;
  double T0_bare;   /* period of the bare cycle [1/ω] */
} es_stage_run;

/* Start-up of a stage: es_init, the command line, the clock. Returns -1 to
 * go on, otherwise the exit code main returns (0 after --help/--version). */
int es_stage_run_begin(es_stage_run *r, const es_stage *st, int argc, char **argv);
/* Creates the output file when -o was given (records the parameters). */
es_status es_stage_run_output(es_stage_run *r);
/* The cycle and Z the coupling function is built on (es_stage_prepare_gamma). */
es_status es_stage_run_cycle(es_stage_run *r);
/* Commits the output file, if any (after the stage wrote its data). */
es_status es_stage_run_commit(es_stage_run *r);
/* One line on stderr (unless -q): what was computed and how long it took. */
void es_stage_run_announce(const es_stage_run *r, const char *what);
/* Frees what r holds (an uncommitted output is discarded) and returns the
 * exit code for status s, after printing the error when s != ES_OK. */
int es_stage_run_end(es_stage_run *r, es_status s);

/* es_weak_check on the stage's parameters; a warning (or, with refuse = 0,
 * a failure) is printed on stderr unless p->quiet; with refuse != 0 a
 * failure is returned as ES_EINVAL. */
es_status es_stage_weak_check(const es_params *p, const es_pair *g, double x_max,
                              const char *prog, int refuse, es_err *err);

#endif

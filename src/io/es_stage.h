/* es_stage: glue between the parameters of a stage program and the core:
 * the cycle and phase sensitivity a stage computes with (read from -i or
 * computed), the configurations the core modules take, and the premise
 * check with its message on stderr. */
#ifndef ES_STAGE_H
#define ES_STAGE_H

#include "es_dns.h"
#include "es_error.h"
#include "es_h5.h"
#include "es_limitcycle.h"
#include "es_model.h"
#include "es_dns.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_resolution.h"
#include "es_selfcycle.h"
#include "es_statemap.h"
#include "es_weak.h"

/* Elements of the option lists of an es_stage (es_stage.options, without
 * the NULL end) for what the shared steps below read:
 *  - the phase grid and its resolution estimate (es_stage_run_limitcycle,
 *    es_stage_run_grid_check, es_stage_run_cheb); */
#define ES_STAGE_GRID_OPTIONS "n", "rtol", "accuracy", "strict"
/*  - the cycle and Z of es_stage_run_cycle: from -i or computed on that
 *    grid, bare or self-response (--cycle); */
#define ES_STAGE_CYCLE_OPTIONS "input", "cycle", ES_STAGE_GRID_OPTIONS
/*  - the coupling function on them (es_params_gamma_config and the far
 *    field of es_params_pair). */
#define ES_STAGE_GAMMA_OPTIONS "cheb", "coupling-scale", "far-switch"
/* The common keys that the stages of the bare cycle (bin/limitcycle,
 * bin/prc) do not use (es_stage.ignores): the pair and its substrate. */
#define ES_STAGE_CYCLE_IGNORES                                                                 \
  "l", "sigma", "E", "nu", "kprime", "d", "d-over-l", "theta1", "theta2", "geometry", "scene", \
      "pole-span", "thickness", "base"

/* The cycle and Z: read from p->input (an output of bin/prc, schema
 * checked) if given, otherwise computed from p->mu, p->n, p->rtol. */
es_status es_stage_prepare_cycle(const es_params *p, es_limitcycle *lc, es_prc *z, es_err *err);
/* With p->cycle = "self", the self-response cycle in place of the bare one
 * lc, z (same mu, n, rtol; c holds its force and must outlive lc); with
 * "bare" nothing changes. */
es_status es_stage_self_cycle(const es_params *p, es_selfcycle *c, es_limitcycle *lc,
                              es_prc *z, es_err *err);
/* es_stage_prepare_cycle, then es_stage_self_cycle: the cycle of a sweep's
 * point (the stages' es_stage_run_cycle also chooses the grid); T0_bare
 * (may be NULL) receives the bare period. */
es_status es_stage_prepare_gamma(const es_params *p, es_selfcycle *c, es_limitcycle *lc,
                                 es_prc *z, double *T0_bare, es_err *err);
/* The coupled system of the parameters on the cycle lc (its mu), for the
 * direct simulations and the Langevin runs. */
es_dns_system es_stage_dns_system(const es_params *p, const es_pair *g, const es_limitcycle *lc);
/* A direct simulation of the pair g from dphi0 by method, with the
 * parameters' dt, tmax, rtol (floored at 1e-13) and --compliance: what
 * bin/dns and the sweep's dns points run. */
es_dns_config es_stage_dns_config(const es_params *p, const es_pair *g, const es_limitcycle *lc,
                                  es_dns_method method, double dphi0);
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
  double grid_error; /* estimated relative error from the phase grid (es_resolution) */
  double cheb_error; /* estimated relative error from the Chebyshev degree (0: frozen) */
  /* What --accuracy asks for: the bound of ΔΓ's relative error over the
   * probe pairs of es_stage_run_prepare, κ grid_error + cheb_error
   * (es_resolution_dgamma_bound), and its κ; NAN before (and for stages
   * without Γ). grid_target: the accuracy the grid search asks of Γ's terms
   * (0: --accuracy itself; --accuracy / κ once κ is known). */
  double dgamma_bound, kappa, grid_target;
  /* where set (es_stage_run_prepare: its first probe), the grid search of
   * es_stage_run_cycle refuses on its first grid a pair whose model is
   * undefined there (es_weak_report.undefined) */
  const es_pair *premise;
} es_stage_run;

/* Start-up of a stage: es_init, the command line, the clock. Returns -1 to
 * go on, otherwise the exit code main returns (0 after --help/--version). */
int es_stage_run_begin(es_stage_run *r, const es_stage *st, int argc, char **argv);
/* Creates the output file when -o was given (records the parameters). */
es_status es_stage_run_output(es_stage_run *r);
/* The cycle and Z the coupling function is built on (es_stage_prepare_gamma),
 * with what was used recorded in r->p (call before es_stage_run_output):
 *  - from -i, the file's mu, n and rtol are the ones used; a value given
 *    in a parameter file or on the command line that differs is refused
 *    (ES_EINVAL naming the option and both values);
 *  - computed, n grows from -n (default 128) by doubling until the
 *    es_resolution estimate is at most --accuracy, unless -n was given;
 *  - a grid (explicit or from -i) whose estimate exceeds --accuracy gets a
 *    warning on stderr naming the estimate (ES_EINVAL under --strict).
 * r->grid_error receives the estimate. */
es_status es_stage_run_cycle(es_stage_run *r);
/* The cycle alone (bin/limitcycle, bin/prc) by the rules of
 * es_stage_run_cycle: from -i (an output of bin/limitcycle) with its mu, n,
 * rtol (conflicts refused), at an explicit -n, or on the grid the estimate
 * chooses (with_z != 0: the adjoint Z enters the estimate). */
es_status es_stage_run_limitcycle(es_stage_run *r, int with_z);
/* The estimate of the cycle r->lc (and z, may be NULL) into r->grid_error,
 * with the warning (or the --strict error) when it exceeds --accuracy. */
es_status es_stage_run_grid_check(es_stage_run *r, const es_prc *z);
/* The Chebyshev degree for the dynamic geometry: ΔΓ and the stable roots of
 * the n pairs g[] at degree p and 2p; unless --cheb was given p doubles (up
 * to 64) while twice their difference relative to ΔΓ (a bound of the error
 * at p where doubling p at least halves it) exceeds --accuracy; an
 * explicit degree that is too low is warned about (ES_EINVAL under
 * --strict). Sets r->p.cheb and r->cheb_error (0 in the frozen geometry).
 * Errors of es_gamma_compute. */
es_status es_stage_run_cheb(es_stage_run *r, const es_pair *g, int npairs);
/* The bound of ΔΓ's relative error for the npairs pairs g[] (the largest
 * over them) into r->dgamma_bound and r->kappa: κ r->grid_error +
 * r->cheb_error from Γ at the grid and degree chosen. Where it exceeds
 * --accuracy on a grid the stage chose (no -n, no -i), the grid search is
 * run again asking (--accuracy - cheb_error) / κ of Γ's terms (at most
 * twice, up to ES_RESOLUTION_MAX_N points) and the degree checked again;
 * otherwise (an explicit grid, the cap) a warning (ES_EINVAL under
 * --strict). Errors of the cycle, the degree and es_gamma_compute. */
es_status es_stage_run_dgamma(es_stage_run *r, const es_pair *g, int npairs);
/* Prints (unless -q) the resolution used on stderr and records it in the
 * output as root attributes n_used, cheb_used, resolution_error (Γ's terms)
 * and, once es_stage_run_dgamma ran, dgamma_error_bound and kappa. */
es_status es_stage_run_resolution(es_stage_run *r);
/* The opening of every stage built on Γ, in its order: the cycle
 * (es_stage_run_cycle: its parameters are the ones the output records), the
 * Chebyshev degree for the nprobe pairs probe[] (es_stage_run_cheb), the
 * bound of ΔΓ's error for them, which may refine the grid
 * (es_stage_run_dgamma), the output (es_stage_run_output) and the resolution record
 * (es_stage_run_resolution). The first failure is returned. */
es_status es_stage_run_prepare(es_stage_run *r, const es_pair *probe, int nprobe);
/* The resolution as result lines on stdout: n_used, cheb_used,
 * resolution_error and (after es_stage_run_dgamma) dgamma_error_bound. */
void es_stage_run_print_resolution(const es_stage_run *r);
/* Commits the output file, if any (after the stage wrote its data). */
es_status es_stage_run_commit(es_stage_run *r);
/* One line on stderr (unless -q): what was computed and how long it took. */
void es_stage_run_announce(const es_stage_run *r, const char *what);
/* Frees what r holds (an uncommitted output is discarded) and returns the
 * exit code for status s, after printing the error when s != ES_OK. */
int es_stage_run_end(es_stage_run *r, es_status s);
/* The whole main() of a stage program: es_stage_run_begin, body (the
 * stage between parsing and the exit code), es_stage_run_end. Returns the
 * exit code. */
int es_stage_main(const es_stage *st, es_status (*body)(es_stage_run *), int argc, char **argv);

/* A result under its name, for the tables a stage writes as root
 * attributes of its output and prints as key = value lines. */
typedef enum {
  ES_STAGE_DOUBLE, /* a double attribute, printed %.17g */
  ES_STAGE_INT,    /* an integer attribute, printed as an integer */
  ES_STAGE_COUNT,  /* a double attribute, printed as an integer (counts kept as doubles) */
  ES_STAGE_TEXT,   /* a text attribute */
  ES_STAGE_LIST    /* a list "a,b,c" on stdout only */
} es_stage_kind;
typedef struct {
  const char *name;
  es_stage_kind kind;
  double value;       /* DOUBLE, INT, COUNT */
  const char *text;   /* TEXT */
  int off;            /* nonzero: left out (a value of another method or case) */
  const double *list; /* LIST, count values */
  int count;
} es_stage_value;
#define ES_STAGE_D(name, v) {(name), ES_STAGE_DOUBLE, (v), NULL, 0, NULL, 0}
#define ES_STAGE_D_IF(on, name, v) {(name), ES_STAGE_DOUBLE, (v), NULL, !(on), NULL, 0}
#define ES_STAGE_I(name, v) {(name), ES_STAGE_INT, (double)(v), NULL, 0, NULL, 0}
#define ES_STAGE_I_IF(on, name, v) {(name), ES_STAGE_INT, (double)(v), NULL, !(on), NULL, 0}
#define ES_STAGE_C_IF(on, name, v) {(name), ES_STAGE_COUNT, (double)(v), NULL, !(on), NULL, 0}
#define ES_STAGE_T(name, t) {(name), ES_STAGE_TEXT, 0, (t), 0, NULL, 0}
#define ES_STAGE_T_IF(on, name, t) {(name), ES_STAGE_TEXT, 0, (t), !(on), NULL, 0}
#define ES_STAGE_L(name, v, n) {(name), ES_STAGE_LIST, 0, NULL, 0, (v), (n)}
#define ES_STAGE_VALUES(table) (table), sizeof(table) / sizeof((table)[0])
/* Writes the n values (those not off; lists are for stdout) as root
 * attributes of h, in order. */
es_status es_stage_write_values(es_h5 *h, const es_stage_value *v, size_t n, es_err *err);
/* Prints them as key = value lines on stdout, in order. */
void es_stage_print_values(const es_stage_value *v, size_t n);

/* es_weak_check on the stage's parameters; a warning (or, with refuse = 0,
 * a failure) is printed on stderr unless p->quiet; with refuse != 0 a
 * failure is returned as ES_EINVAL, and so is, whatever refuse, a failure
 * where the model itself breaks down (es_weak_report.undefined: the poles
 * of the dynamic geometry cross, M is singular), where a simulation
 * cannot run either. */
es_status es_stage_weak_check(const es_params *p, const es_pair *g, const es_limitcycle *lc,
                              const char *prog, int refuse, es_err *err);
/* The verdict of the last check as an output records it: "ok", "marginal"
 * or "fails". */
const char *es_stage_weak_verdict(const es_weak_report *rep);
/* es_stage_weak_check with the report in rep. */
es_status es_stage_weak_check_report(const es_params *p, const es_pair *g,
                                     const es_limitcycle *lc, const char *prog, int refuse,
                                     es_weak_report *rep, es_err *err);

/* The direct simulation's criterion and integration from p (--stop,
 * --lock-tol, --lock-window, --integration; es_params_validate has checked
 * their spellings) into c->lock, c->integration and c->readout: with a
 * criterion (stop other than tmax, or projective) beats are read by Newton
 * (the criterion measures rates near 1e-10 rad a period), without it by
 * the paper's Hermite read-out. A projective run needs RK4 and a criterion:
 * with --stop tmax it gets one that decides but does not stop. */
void es_stage_dns_criterion(const es_params *p, es_dns_config *c);

#endif

/* es_tradeoff: the price of every digit. For each numerical knob the study
 * measures the error against a converged reference of our own (the
 * strictest setting, or an independent higher-precision method) and the
 * cost (wall time of what the knob controls, the minimum over repeated
 * batches so that timings are not noise; and an operation count where one
 * is natural). Knobs measuring the same quantity share a family (the three
 * kernel evaluations; RK4 and the adaptive integrator) so that the Pareto
 * front is judged across them. */
#ifndef ES_TRADEOFF_H
#define ES_TRADEOFF_H

#include <stdio.h>

#include "es_error.h"
#include "es_h5.h"
#include "es_params.h"

#define ES_TRADEOFF_MAX_KNOBS 16
#define ES_TRADEOFF_MAX_POINTS 16

typedef struct {
  char name[32];         /* HDF5 group and text-file stem, e.g. "kernel_fft" */
  char family[32];       /* knobs of one family measure the same error */
  char label[64];        /* legend of the figure */
  char setting_name[64]; /* what the setting is, with its unit */
  char metric[240];      /* what the error measures */
  char reference[240];   /* the converged reference */
  char cost[200];        /* what the time covers */
  char ops_unit[80];     /* what the operation count counts ("" if none) */
  char aux_name[80];     /* an extra per-setting number ("" if none) */
  char why[700];         /* why the default is where it is (by hand) */
  char verdict[600];     /* measured: the default against its family */
  int n;
  double setting[ES_TRADEOFF_MAX_POINTS];
  char setting_text[ES_TRADEOFF_MAX_POINTS][40];
  double error[ES_TRADEOFF_MAX_POINTS];
  double time[ES_TRADEOFF_MAX_POINTS];
  double ops[ES_TRADEOFF_MAX_POINTS];
  double aux[ES_TRADEOFF_MAX_POINTS];
  int is_reference[ES_TRADEOFF_MAX_POINTS]; /* the reference itself (error 0) */
  int def;               /* index of the default setting, -1 if none */
  int on_front;          /* 1 if the default is Pareto-optimal in its family */
} es_tradeoff_knob;

typedef struct {
  int nknobs;
  es_tradeoff_knob knob[ES_TRADEOFF_MAX_KNOBS];
  int threads;           /* OpenMP threads of the state-map knob */
  double seconds;        /* wall time of the whole study */
  double load[1];        /* 1-minute load average at the end (timing context) */
} es_tradeoff;

/* Runs the study at the physical parameters of p (the paper's by default)
 * with es_params_default's numerical settings as the defaults. verbose:
 * one progress line per knob on stderr. */
es_status es_tradeoff_run(const es_params *p, int verbose, es_tradeoff *t, es_err *err);
/* Groups /<knob>/{setting, error, time, ops, is_default, is_reference[, aux]} with the
 * texts as attributes. */
es_status es_tradeoff_write(es_h5 *h, const es_tradeoff *t, es_err *err);
/* The Markdown table (knob, setting, error, time, default) and the notes
 * per knob (metric, reference, cost, default and why). */
void es_tradeoff_markdown(FILE *f, const es_tradeoff *t);

#endif

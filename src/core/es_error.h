/* es_error: status codes and chained error messages.
 * Every library function that can fail returns an es_status and fills an
 * es_err with two texts: msg, what the user reads (the quantity, option or
 * file and the problem), and trace, the chain of functions it came through
 * ("outer < inner"), shown only on request (ES_DEBUG=1 in the
 * environment). Callers add their name
 * to the trace with es_err_chain and user-facing context (an option name, a
 * file) to the message with es_err_context. */
#ifndef ES_ERROR_H
#define ES_ERROR_H

#include <stddef.h>

typedef enum {
  ES_OK = 0,
  ES_EINVAL = 2,   /* bad input from the user: exit status 2 */
  ES_EFAIL = 1,    /* runtime failure (I/O, numerics): exit status 1 */
  ES_ENOMEM = 3,   /* allocation failure: exit status 1 */
  ES_EPREMISE = 4  /* a premise of the model fails, or the model breaks down in a
                    * run (es_premise says which): exit status 3 */
} es_status;

/* Which premise failed (ES_EPREMISE). The names (es_err_premise_name) are
 * the "premise = " field of a refusal record: data for other programs, not
 * prose. */
typedef enum {
  ES_PREMISE_NONE = 0,
  ES_PREMISE_WEAK_COUPLING, /* the first-order phase reduction's coupling limits */
  ES_PREMISE_OVERLAP,       /* the cells (poles ± 2σ) overlap */
  ES_PREMISE_POLES_CROSS,   /* dynamic geometry: a cell's poles would cross (x_max >= l) */
  ES_PREMISE_SINGULAR_M,    /* the compliance matrix is singular or not positive definite */
  ES_PREMISE_BREAKDOWN      /* a simulation broke down on the way (poles met, ran away) */
} es_premise;
#define ES_PREMISE_COUNT 6

/* Exit statuses of every program (es_err_exit_code; doc/exit-status.md). */
#define ES_EXIT_RUNTIME 1
#define ES_EXIT_INPUT 2
#define ES_EXIT_PREMISE 3

#define ES_ERR_LEN 2048

#define ES_TRACE_LEN 512

typedef struct {
  es_status status;
  es_premise premise;       /* which premise, when status is ES_EPREMISE */
  char msg[ES_ERR_LEN];     /* for the user */
  char trace[ES_TRACE_LEN]; /* functions, outermost first */
} es_err;

/* Records a failure raised in func: err->status = status, the trace = func,
 * the message formatted from fmt (truncated to ES_ERR_LEN). err may be NULL
 * (then nothing is recorded). Returns status, so that
 * "return es_err_set(...)" works. */
es_status es_err_set(es_err *err, es_status status, const char *func,
                     const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* es_err_set with status ES_EPREMISE and the premise that failed. */
es_status es_err_premise(es_err *err, es_premise premise, const char *func, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* Marks the failure already recorded in err as the failed premise `premise`
 * (a premise failure seen by a caller that knows better which premise it is:
 * M singular in the middle of a run is the run breaking down). Returns
 * ES_EPREMISE (ES_EFAIL if err is NULL). */
es_status es_err_as_premise(es_err *err, es_premise premise);
/* "weak-coupling", "overlap", "poles-cross", "singular-M", "breakdown"
 * ("none" for ES_PREMISE_NONE, "unknown" out of range). */
const char *es_err_premise_name(es_premise premise);
/* Adds func to the front of the trace ("func < ..."); the message is left
 * alone. Returns err->status, or ES_EFAIL if err is NULL. */
es_status es_err_chain(es_err *err, const char *func);
/* Prepends "context: " to the user message (an option name, a file name).
 * Returns err->status, or ES_EFAIL if err is NULL. */
es_status es_err_context(es_err *err, const char *context);
/* The first failure among the threads of an OpenMP parallel region: if
 * status is not ES_OK and *shared still is, sets *shared = status and
 * *first = *e, one thread at a time. Call it inside the region (each thread
 * with its own status and e), after its work. */
void es_err_keep_first(es_status status, const es_err *e, es_status *shared, es_err *first);
/* Resets err to ES_OK with empty texts (NULL: no-op). */
void es_err_clear(es_err *err);
/* The status recorded in err, ES_EFAIL when none was (a failure must not
 * read as success). */
es_status es_err_status(const es_err *err);
/* Exit code for a status: 0 (ES_OK), 2 (ES_EINVAL: usage/input), 3
 * (ES_EPREMISE: a premise of the model fails) or 1 (ES_EFAIL, ES_ENOMEM:
 * runtime). */
int es_err_exit_code(es_status status);

/* Process-wide set-up every program calls first: switches GSL's aborting
 * error handler off and verifies at run time that the compiler did not
 * contract a*b+c into an FMA (results must not depend on the machine).
 * ES_OK, or ES_EFAIL if contraction is active (build with
 * -ffp-contract=off). */
es_status es_init(es_err *err);
/* Maps a GSL status to an es_status: ES_OK for GSL_SUCCESS (err untouched),
 * otherwise ES_EFAIL recorded in func with "what: GSL error N (reason)". */
es_status es_err_gsl(es_err *err, int gsl_status, const char *func,
                     const char *what);

#endif

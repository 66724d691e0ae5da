/* es_cli: shared plumbing of the stage programs' main(): start-up, the
 * `key = value` result lines on stdout, and failure reporting. */
#ifndef ES_CLI_H
#define ES_CLI_H

#include "es_error.h"
#include "es_params.h"

/* The name the program was invoked as, for its usage and messages: main
 * passes argv[0] (es_cli_start does) and es_cli_name(prog) is then its
 * basename: "gamma" as bin/gamma in the checkout, "elastosync-gamma" as
 * installed; prog (the stage's name) until then. Data (refusal records,
 * provenance) name the stage, not the command. */
void es_cli_set_name(const char *argv0);
const char *es_cli_name(const char *prog);
/* How to run another stage from this program, into buf: "elastosync-STAGE"
 * when this one runs installed (its name starts with elastosync-),
 * "bin/STAGE" in the checkout. Returns buf. */
const char *es_cli_stage_command(const char *stage, char *buf, size_t n);
/* The start of every program: es_cli_guard_stdout, then es_init. */
es_status es_cli_setup(const char *prog, es_err *err);
/* es_cli_setup + es_params_parse_cli. Returns -1 to continue, otherwise the exit
 * code main should return (0 after --help/--version, 2 on bad input). */
int es_cli_start(es_params *p, const es_stage *st, int argc, char **argv);
/* Refuses a closed stdout and registers an exit-time check that turns a
 * failed write or flush of stdout into "prog: error: ..." and exit status 1.
 * es_cli_start calls it; programs with their own main may too. */
es_status es_cli_guard_stdout(const char *prog, es_err *err);
/* Prints "NAME: error: message" (NAME: es_cli_name(prog)) on stderr and returns the exit code for err
 * (es_err_exit_code: 1 runtime, 2 bad input, 3 a premise fails). On a
 * premise (ES_EPREMISE) with ES_REFUSAL_FILE=PATH in the environment it
 * writes the refusal record to PATH first (es_cli_write_refusal; exit 1 if
 * that fails). */
int es_cli_fail(const char *prog, const es_err *err);
/* The first line of a refusal record. The record (doc/exit-status.md) is
 * "key = value" lines: program, status (3), premise (es_err_premise_name),
 * message (as printed), version, revision, command (the arguments). */
#define ES_CLI_REFUSAL_MAGIC "# elastosync refusal record"
/* Writes the refusal record of err (message msg, as printed) to path, atomically. */
es_status es_cli_write_refusal(const char *path, const char *prog, const es_err *err,
                               const char *msg, es_err *werr);
/* For the programs with their own getopt_long loop (opterr = 0): the exit
 * code (2) after "prog: error: option 'ARG' needs a value" (missing_value
 * != 0) or "prog: error: bad option 'ARG' (see --help)" on stderr, where
 * ARG is the option getopt_long refused (argv[optind - 1]). */
int es_cli_refuse_option(const char *prog, int missing_value, const char *arg);
void es_cli_print_double(const char *key, double value);
void es_cli_print_int(const char *key, long value);
void es_cli_print_text(const char *key, const char *text);
/* Prints a list "key = a,b,c" (or "key = " when empty). */
void es_cli_print_list(const char *key, const double *v, int n);
/* One line on stderr (unless quiet): what the stage computed and how long. */
void es_cli_announce(const es_params *p, const char *prog, const char *what,
                     double seconds);
/* Monotonic wall-clock seconds. */
double es_cli_clock(void);

#endif

#include "es_cli.h"

#include "es_atomic.h"
#include "es_params.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char *stdout_prog = "elastosync";
/* The basename of argv[0] (es_cli_set_name), NULL until a main sets it */
static const char *invoked;

void es_cli_set_name(const char *argv0) {
  if (!argv0 || !*argv0) return;
  const char *slash = strrchr(argv0, '/');
  if (slash && slash[1]) invoked = slash + 1;
  else if (!slash) invoked = argv0;
}

const char *es_cli_name(const char *prog) { return invoked ? invoked : prog; }

const char *es_cli_stage_command(const char *stage, char *buf, size_t n) {
  static const char pre[] = "elastosync-";
  int installed = invoked && !strncmp(invoked, pre, sizeof pre - 1);
  snprintf(buf, n, "%s%s", installed ? pre : "bin/", stage);
  return buf;
}

/* At exit: results that could not be written (disk full, closed pipe) must
 * not leave exit status 0. exit() cannot be called again from an atexit
 * handler, so the status is forced with _exit. */
static void check_stdout_at_exit(void) {
  int bad = ferror(stdout), e = 0;
  errno = 0;
  if (fflush(stdout) != 0) {
    bad = 1;
    e = errno;
  }
  if (fclose(stdout) != 0 && !bad) {
    bad = 1;
    e = errno;
  }
  if (!bad) return;
  fprintf(stderr, "%s: error: cannot write the results to stdout%s%s\n", es_cli_name(stdout_prog),
          e ? ": " : "", e ? strerror(e) : "");
  _exit(1);
}

es_status es_cli_guard_stdout(const char *prog, es_err *err) {
  stdout_prog = prog;
  es_atomic_track_inputs(); /* a program is one run: no output may replace an input */
  /* a closed fd 1 would be reused by the next open() (the output file), and
   * the results printed into it: refuse before opening anything */
  if (fcntl(STDOUT_FILENO, F_GETFD) == -1 && errno == EBADF)
    return es_err_set(err, ES_EFAIL, "es_cli_guard_stdout",
                      "stdout is closed: the results would be lost");
  static int registered;
  if (!registered && atexit(check_stdout_at_exit) != 0)
    return es_err_set(err, ES_EFAIL, "es_cli_guard_stdout", "cannot register the stdout check");
  registered = 1;
  return ES_OK;
}

es_status es_cli_setup(const char *prog, es_err *err) {
  es_status s = es_cli_guard_stdout(prog, err);
  return s == ES_OK ? es_init(err) : s;
}

/* The command line, for the refusal record */
static int cli_argc;
static char **cli_argv;

int es_cli_start(es_params *p, const es_stage *st, int argc, char **argv) {
  cli_argc = argc;
  cli_argv = argv;
  es_cli_set_name(argc > 0 ? argv[0] : NULL);
  es_err err;
  es_err_clear(&err);
  if (es_cli_setup(st->prog, &err) != ES_OK) return es_cli_fail(st->prog, &err);
  int done = 0;
  if (es_params_parse_cli(p, st, argc, argv, &done, &err) != ES_OK)
    return es_cli_fail(st->prog, &err);
  return done ? 0 : -1;
}

/* One line of text as a record value: line breaks become blanks. */
static void put_value(FILE *f, const char *key, const char *v) {
  fprintf(f, "%s = ", key);
  for (; *v; v++) fputc(*v == '\n' || *v == '\r' ? ' ' : *v, f);
  fputc('\n', f);
}

es_status es_cli_write_refusal(const char *path, const char *prog, const es_err *err,
                               const char *msg, es_err *werr) {
  es_atomic a;
  FILE *f;
  if (es_atomic_begin_stream(&a, path, "ES_REFUSAL_FILE", NULL, &f, werr) != ES_OK)
    return werr->status;
  fprintf(f, "%s\n", ES_CLI_REFUSAL_MAGIC);
  put_value(f, "program", prog);
  fprintf(f, "status = %d\n", es_err_exit_code(err->status));
  put_value(f, "premise", es_err_premise_name(err->premise));
  put_value(f, "message", msg);
  put_value(f, "version", es_version);
  put_value(f, "revision", es_git_revision);
  if (cli_argv) {
    fprintf(f, "command =");
    for (int i = 0; i < cli_argc; i++) {
      fputc(' ', f);
      for (const char *c = cli_argv[i]; *c; c++) fputc(*c == '\n' ? ' ' : *c, f);
    }
    fputc('\n', f);
  }
  if (ferror(f)) {
    es_status s = es_atomic_write_error(&a, 0, werr);
    es_atomic_abort(&a);
    return s;
  }
  return es_atomic_commit(&a, werr);
}

int es_cli_fail(const char *stage, const es_err *err) {
  const char *prog = es_cli_name(stage); /* as invoked; the record names the stage */
  char msg[ES_ERR_LEN];
  es_params_option_message(err->msg, msg, sizeof msg); /* the core names quantities */
  fprintf(stderr, "%s: error: %s\n", prog, msg);
  /* the chain of functions, for bug reports (ES_DEBUG=1 in the environment) */
  const char *dbg = getenv("ES_DEBUG");
  if (dbg && *dbg && *dbg != '0' && err->trace[0])
    fprintf(stderr, "%s: trace: %s\n", prog, err->trace);
  int code = es_err_exit_code(err->status);
  /* a refusal on a premise: the record other programs read instead of the message */
  const char *rec = getenv("ES_REFUSAL_FILE");
  if (err->status == ES_EPREMISE && rec && *rec) {
    es_err werr;
    es_err_clear(&werr);
    if (es_cli_write_refusal(rec, stage, err, msg, &werr) != ES_OK) {
      fprintf(stderr, "%s: error: the refusal record: %s\n", prog, werr.msg);
      return ES_EXIT_RUNTIME;
    }
  }
  return code ? code : 1;
}

int es_cli_refuse_option(const char *prog, int missing_value, const char *arg) {
  es_err err;
  es_err_clear(&err);
  if (missing_value) es_err_set(&err, ES_EINVAL, prog, "option '%s' needs a value", arg);
  else es_err_set(&err, ES_EINVAL, prog, "bad option '%s' (see --help)", arg);
  return es_cli_fail(prog, &err);
}

void es_cli_print_double(const char *key, double value) { printf("%s = %.17g\n", key, value); }
void es_cli_print_int(const char *key, long value) { printf("%s = %ld\n", key, value); }
void es_cli_print_text(const char *key, const char *text) { printf("%s = %s\n", key, text); }

void es_cli_print_list(const char *key, const double *v, int n) {
  printf("%s = ", key);
  for (int i = 0; i < n; i++) printf("%s%.17g", i ? "," : "", v[i]);
  printf("\n");
}

void es_cli_announce(const es_params *p, const char *prog, const char *what, double seconds) {
  if (p->quiet) return;
  fprintf(stderr, "[%s] %s (%.2f s)\n", es_cli_name(prog), what, seconds);
}

double es_cli_clock(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

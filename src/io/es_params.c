#include "es_params.h"
#include "es_atomic.h"
#include "es_cli.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <getopt.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "es_greens.h"
#include "es_layer_type.h"
#include "es_scene.h"
#include "es_text.h"

/* build/revision.h (written by make from VERSION and git) defines both */
#if defined(__has_include)
#if __has_include("revision.h")
#include "revision.h"
#endif
#endif
#ifndef ES_VERSION
#define ES_VERSION "unknown"
#endif
#ifndef ES_GIT_REVISION
#define ES_GIT_REVISION "unknown"
#endif
const char *es_version = ES_VERSION;
const char *es_git_revision = ES_GIT_REVISION;

typedef enum {
  K_DOUBLE, K_DOUBLE_INF, K_ANGLE, K_INT, K_NAME, K_PATH, K_GEOMETRY, K_SCENE, K_FLAG, K_XY,
  K_ACTION
} key_kind;

typedef struct {
  const char *name;  /* option spelling; the file accepts '_' for '-' */
  char shortopt;
  key_kind kind;
  size_t off;        /* of the member (XY: of X) */
  size_t size;       /* buffer size for K_NAME, K_PATH; XY: the offset of Y */
  const char *arg;   /* placeholder of the value in --help */
  const char *unit;
  const char *help;
  const char *def;   /* default, as a user would write it; "": none (a number: unset, NaN) */
} key_def;

/* The key table, from the one list (ES_PARAMS_LIST). */
#define OFF_DOUBLE(f) offsetof(es_params, f), 0
#define OFF_DOUBLE_INF(f) offsetof(es_params, f), 0
#define OFF_ANGLE(f) offsetof(es_params, f), 0
#define OFF_INT(f) offsetof(es_params, f), 0
#define OFF_NAME(f) offsetof(es_params, f), sizeof(((es_params *)0)->f)
#define OFF_PATH(f) offsetof(es_params, f), sizeof(((es_params *)0)->f)
#define OFF_GEOMETRY(f) offsetof(es_params, f), 0
#define OFF_SCENE(f) offsetof(es_params, f), 0
#define OFF_FLAG(f) offsetof(es_params, f), 0
#define OFF_XY(f) offsetof(es_params, f##_x), offsetof(es_params, f##_y)
#define OFF_ACTION(f) 0, 0
#define KEY_DEF(field, key, shortopt, kind, arg, unit, def, help) \
  {key, shortopt, K_##kind, OFF_##kind(field), arg, unit, help, def},
static const key_def keys[] = {ES_PARAMS_LIST(KEY_DEF)};
#define NKEYS ((int)(sizeof keys / sizeof keys[0]))
_Static_assert(sizeof keys / sizeof keys[0] <= ES_PARAMS_MAX_KEYS, "raise ES_PARAMS_MAX_KEYS");

static int uses_layer(const es_params *p);
static es_layer_base layer_base(const es_params *p);

static const char *const common_keys[] = {
    "l", "sigma", "E", "nu", "mu", "kprime", "d", "d-over-l", "theta1",
    "theta2", "geometry", "pole-span", "scene", "thickness", "base", "params", "output", "help",
    "version", "quiet", NULL};


double es_params_stiffness(const es_params *p) {
  return es_compliance_stiffness(p->sigma, p->kprime);
}

/* '-' and '_' are the same in keys; case matters (E vs e). */
static int key_equal(const char *a, const char *b) {
  for (; *a && *b; a++, b++) {
    char ca = *a == '_' ? '-' : *a, cb = *b == '_' ? '-' : *b;
    if (ca != cb) return 0;
  }
  return *a == *b;
}

static int key_index(const char *name) {
  for (int i = 0; i < NKEYS; i++)
    if (key_equal(keys[i].name, name)) return i;
  return -1;
}

void es_params_option_message(const char *msg, char *out, size_t len) {
  if (!len) return;
  size_t w = 0;
  while (msg[w] && (msg[w] == '-' || msg[w] == '_' || (msg[w] >= 'a' && msg[w] <= 'z') ||
                    (msg[w] >= 'A' && msg[w] <= 'Z') || (msg[w] >= '0' && msg[w] <= '9')))
    w++;
  char word[64];
  int i = -1;
  if (w > 0 && w < sizeof word && msg[w] == ':') { /* (no key starts with '-') */
    memcpy(word, msg, w);
    word[w] = 0;
    i = key_index(word);
  }
  if (i < 0) snprintf(out, len, "%s", msg);
  else if (keys[i].shortopt) snprintf(out, len, "-%c/--%s%s", keys[i].shortopt, keys[i].name, msg + w);
  else snprintf(out, len, "--%s%s", keys[i].name, msg + w);
}

int es_params_given(const es_params *p, const char *key) {
  int i = key_index(key);
  return i < 0 ? -1 : p->level[i];
}

void es_params_mark(es_params *p, const char *key, int level) {
  int i = key_index(key);
  if (i >= 0) p->level[i] = (signed char)level;
}

void es_params_mark_unused(es_params *p, const char *key) {
  int i = key_index(key);
  if (i >= 0) p->used[i] = 0;
}


static int stage_ignores(const es_stage *st, const char *name) {
  if (st && st->ignores)
    for (const char *const *k = st->ignores; *k; k++)
      if (key_equal(*k, name)) return 1;
  return 0;
}

static int stage_takes(const es_stage *st, const char *name) {
  if (stage_ignores(st, name)) return 0;
  for (const char *const *k = common_keys; *k; k++)
    if (key_equal(*k, name)) return 1;
  if (st && st->options)
    for (const char *const *k = st->options; *k; k++)
      if (key_equal(*k, name)) return 1;
  return 0;
}

es_status es_params_parse_double(const char *key, const char *text, int angle,
                                 double *out, es_err *err) {
  const char *fn = "es_params_parse_double";
  if (!text || !*text)
    return es_err_set(err, ES_EINVAL, fn, "--%s: empty value, expected a number", key);
  /* strtod also takes hexadecimal, "inf" and "nan": parameters are decimal
   * (and finite), so those spellings are refused before it sees them */
  const char *q = text;
  while (isspace((unsigned char)*q)) q++;
  if (*q == '+' || *q == '-') q++;
  if (q[0] == '0' && (q[1] == 'x' || q[1] == 'X'))
    return es_err_set(err, ES_EINVAL, fn,
                      "--%s: '%s' is not a decimal number (hexadecimal is not accepted)", key, text);
  if (!strncasecmp(q, "inf", 3) || !strncasecmp(q, "nan", 3))
    return es_err_set(err, ES_EINVAL, fn, "--%s: '%s' is not a finite number", key, text);
  char *end;
  errno = 0;
  double v = strtod(text, &end);
  if (end == text)
    return es_err_set(err, ES_EINVAL, fn, "--%s: '%s' is not a number", key, text);
  int range = errno == ERANGE;
  while (isspace((unsigned char)*end)) end++;
  if (angle && strcmp(end, "deg") == 0) {
    v *= M_PI / 180.0;
    end += 3;
  }
  if (*end)
    return es_err_set(err, ES_EINVAL, fn, "--%s: '%s' has trailing garbage '%s'%s",
                      key, text, end, angle ? " (only a 'deg' suffix is allowed)" : "");
  if (!isfinite(v) || (range && fabs(v) > 1))
    return es_err_set(err, ES_EINVAL, fn, "--%s: '%s' is not a finite number", key, text);
  /* below DBL_MIN precision is lost bit by bit, and any product with it
   * underflows: not a usable parameter */
  if (v != 0 && fabs(v) < DBL_MIN)
    return es_err_set(err, ES_EINVAL, fn,
                      "--%s: '%s' is subnormal (below %.3g): too small to compute with", key,
                      text, DBL_MIN);
  if (range)
    return es_err_set(err, ES_EINVAL, fn, "--%s: '%s' underflows to 0 (below %.3g)", key, text,
                      DBL_MIN);
  *out = v;
  return ES_OK;
}

static es_status parse_int(const char *key, const char *text, int *out, es_err *err) {
  const char *fn = "es_params_parse_int";
  if (!text || !*text)
    return es_err_set(err, ES_EINVAL, fn, "--%s: empty value, expected an integer", key);
  char *end;
  errno = 0;
  long v = strtol(text, &end, 10);
  while (isspace((unsigned char)*end)) end++;
  if (end == text || *end)
    return es_err_set(err, ES_EINVAL, fn, "--%s: '%s' is not an integer", key, text);
  if (errno == ERANGE || v > 2147483647L || v < -2147483647L)
    return es_err_set(err, ES_EINVAL, fn, "--%s: '%s' is out of range", key, text);
  *out = (int)v;
  return ES_OK;
}

static es_status set_index(es_params *p, int i, const char *value, es_err *err) {
  const key_def *k = &keys[i];
  char *base = (char *)p;
  es_status s = ES_OK;
  switch (k->kind) {
    case K_DOUBLE:
    case K_ANGLE:
      s = es_params_parse_double(k->name, value, k->kind == K_ANGLE,
                                 (double *)(base + k->off), err);
      break;
    case K_DOUBLE_INF: /* "inf" (exactly) is +infinity */
      if (value && !strcmp(value, "inf")) *(double *)(base + k->off) = INFINITY;
      else s = es_params_parse_double(k->name, value, 0, (double *)(base + k->off), err);
      break;
    case K_INT:
      s = parse_int(k->name, value, (int *)(base + k->off), err);
      break;
    case K_NAME:
    case K_PATH:
      /* "" would silently mean "not given" (no output file, default model) */
      if (value && !*value)
        return es_err_set(err, ES_EINVAL, "es_params_set", "--%s: empty value", k->name);
      if (!value)
        return es_err_set(err, ES_EINVAL, "es_params_set", "--%s: value missing", k->name);
      if (strlen(value) >= k->size)
        return es_err_set(err, ES_EINVAL, "es_params_set",
                          "--%s: value too long (%zu bytes; at most %zu%s)", k->name,
                          strlen(value), k->size - 1,
                          k->kind == K_PATH ? ", the system's PATH_MAX" : "");
      strcpy(base + k->off, value);
      break;
    case K_GEOMETRY:
      if (value && strcmp(value, "dynamic") == 0) p->geometry = ES_GEOMETRY_DYNAMIC;
      else if (value && strcmp(value, "frozen") == 0) p->geometry = ES_GEOMETRY_FROZEN;
      else
        return es_err_set(err, ES_EINVAL, "es_params_set",
                          "--geometry: '%s' is neither 'dynamic' nor 'frozen'",
                          value ? value : "");
      break;
    case K_SCENE:
      if (value && strlen(value) == 1 && strchr("ABC", value[0]))
        p->scene = value[0];
      else
        return es_err_set(err, ES_EINVAL, "es_params_set",
                          "--scene: '%s' is not one of A, B, C", value ? value : "");
      break;
    case K_FLAG: {
      int on = 1;
      if (value && *value) {
        if (!strcmp(value, "1") || !strcmp(value, "yes") || !strcmp(value, "true")) on = 1;
        else if (!strcmp(value, "0") || !strcmp(value, "no") || !strcmp(value, "false")) on = 0;
        else
          return es_err_set(err, ES_EINVAL, "es_params_set",
                            "--%s: '%s' is not a boolean (yes/no)", k->name, value);
      }
      *(int *)(base + k->off) = on;
      break;
    }
    case K_XY: {
      const char *comma = value ? strchr(value, ',') : NULL;
      if (!comma)
        return es_err_set(err, ES_EINVAL, "es_params_set",
                          "--%s: '%s' is not of the form X,Y", k->name, value ? value : "");
      char xs[128];
      size_t nx = (size_t)(comma - value);
      if (nx >= sizeof xs)
        return es_err_set(err, ES_EINVAL, "es_params_set", "--%s: value too long", k->name);
      memcpy(xs, value, nx);
      xs[nx] = '\0';
      double x, y;
      if ((s = es_params_parse_double(k->name, xs, 0, &x, err)) != ES_OK) break;
      if ((s = es_params_parse_double(k->name, comma + 1, 0, &y, err)) != ES_OK) break;
      *(double *)(base + k->off) = x;
      *(double *)(base + k->size) = y;
      break;
    }
    case K_ACTION:
      return es_err_set(err, ES_EINVAL, "es_params_set",
                        "'%s' is a command-line action, not a parameter", k->name);
  }
  return s;
}

void es_params_default(es_params *p) {
  memset(p, 0, sizeof *p);
  /* through the parser of the file and the command line, so that a default
   * means what the same text given by the user would */
  for (int i = 0; i < NKEYS; i++)
    if (*keys[i].def) set_index(p, i, keys[i].def, NULL);
    else if (keys[i].kind == K_DOUBLE) *(double *)((char *)p + keys[i].off) = NAN;
  memset(p->used, 1, sizeof p->used);
}

es_status es_params_set(es_params *p, const char *key, const char *value, es_err *err) {
  int i = key_index(key);
  if (i < 0)
    return es_err_set(err, ES_EINVAL, "es_params_set", "unknown key '%s'", key);
  return set_index(p, i, value, err);
}

/* Precedence levels: defaults < scene/file < command line. */
enum { LV_DEFAULT = 0, LV_FILE = 1, LV_CLI = 2 };


es_status es_params_read_lines(const char *path, es_params_line_fn f, void *ctx, es_err *err) {
  const char *fn = "es_params_read_file";
  FILE *in; /* a regular file of at most 1 MiB (not a FIFO, not /dev/zero) */
  if (es_atomic_input(path, "--params", 1 << 20, 0, &in, err) != ES_OK) return err->status;
  char *line = NULL;
  size_t cap = 0;
  ssize_t len;
  int lineno = 0;
  es_status s = ES_OK;
  while (s == ES_OK && (len = getline(&line, &cap, in)) >= 0) {
    lineno++;
    /* getline gives the length, so a NUL byte (a binary or UTF-16 file) is
     * told apart from a long line */
    if (memchr(line, '\0', (size_t)len)) {
      s = es_err_set(err, ES_EINVAL, fn, "%s:%d: NUL byte (not a text file?)", path, lineno);
      break;
    }
    if (len > 4095) {
      s = es_err_set(err, ES_EINVAL, fn, "%s:%d: line too long (more than 4095 bytes)", path,
                     lineno);
      break;
    }
    if (lineno == 1 && !strncmp(line, "\xEF\xBB\xBF", 3)) {
      s = es_err_set(err, ES_EINVAL, fn,
                     "%s:1: the file starts with a UTF-8 byte-order mark; save it without one",
                     path);
      break;
    }
    char *hash = strchr(line, '#');
    if (hash) *hash = '\0';
    char *t = es_text_trim(line);
    if (!*t) continue;
    char *eq = strchr(t, '=');
    if (!eq) {
      s = es_err_set(err, ES_EINVAL, fn, "%s:%d: expected 'key = value', got '%s'",
                     path, lineno, t);
      break;
    }
    *eq = '\0';
    s = f(ctx, es_text_trim(t), es_text_trim(eq + 1), lineno, err);
  }
  if (s == ES_OK && ferror(in)) /* e.g. a directory, which fopen accepts */
    s = es_err_set(err, ES_EINVAL, fn, "--params: cannot read '%s': %s", path, strerror(errno));
  free(line);
  fclose(in);
  return s;
}

/* What a stage's parameter file sets, line by line (es_params_read_lines). */
typedef struct {
  es_params *p;
  const es_stage *st;
  const char *path;
  int *level, *scene_level, *plain, *seen;
  const char **seen_in;
  char unused[1024]; /* the keys the stage does not take, for the note */
} file_ctx;

static es_status file_line(void *vctx, const char *key, const char *val, int lineno,
                           es_err *err) {
  file_ctx *c = vctx;
  const char *fn = "es_params_read_file", *path = c->path;
  int i = key_index(key);
  if (i < 0 || keys[i].kind == K_ACTION || key_equal(key, "params"))
    return es_err_set(err, ES_EINVAL, fn, "%s:%d: unknown key '%s'", path, lineno, key);
  if (c->seen[i]) {
    if (c->seen_in[i] == path)
      return es_err_set(err, ES_EINVAL, fn, "%s:%d: key '%s' given twice (first on line %d)",
                        path, lineno, key, c->seen[i]);
    return es_err_set(err, ES_EINVAL, fn, "%s:%d: key '%s' is also given in %s (line %d); "
                      "give it in one file", path, lineno, key, c->seen_in[i], c->seen[i]);
  }
  c->seen[i] = lineno;
  c->seen_in[i] = path;
  if (set_index(c->p, i, val, err) != ES_OK) {
    char where[ES_PATH_LEN + 32];
    snprintf(where, sizeof where, "%s:%d", path, lineno);
    return es_err_context(err, where);
  }
  c->level[i] = LV_FILE;
  c->plain[i] = !strstr(val, "deg");
  if (keys[i].kind == K_SCENE) *c->scene_level = LV_FILE;
  if (!stage_takes(c->st, keys[i].name) && !stage_ignores(c->st, keys[i].name) &&
      strlen(c->unused) + strlen(key) + 3 < sizeof c->unused) {
    if (*c->unused) strcat(c->unused, ", ");
    strcat(c->unused, key);
  }
  return ES_OK;
}

static es_status read_file(es_params *p, const es_stage *st, const char *path,
                           int *level, int *scene_level, int *plain, int *seen,
                           const char **seen_in, es_err *err) {
  file_ctx c = {p, st, path, level, scene_level, plain, seen, seen_in, ""};
  es_status s = es_params_read_lines(path, file_line, &c, err);
  if (s == ES_OK && *c.unused && !p->quiet && st)
    fprintf(stderr, "%s: note: keys in %s not used by this program: %s\n", es_cli_name(st->prog),
            path, c.unused);
  return s;
}

/* A line of the exit statuses in --help. */
static const struct {
  int code;
  const char *meaning;
} exit_statuses[] = {
    {0, "success"},
    {1, "runtime failure (I/O, numerics, memory)"},
    {2, "bad input: an option, a parameter file or an input file (the message names it)"},
    {ES_EXIT_PREMISE, "refused: a premise of the model fails (weak coupling, overlapping cells,\n"
                      "      poles crossing, singular M) or a simulation breaks down; with\n"
                      "      ES_REFUSAL_FILE=PATH a refusal record is written there (doc/exit-status.md)"},
};

static const char *option_help(const es_stage *st, const key_def *k) {
  if (st->option_help)
    for (const char *const *o = st->option_help; o[0]; o += 2)
      if (key_equal(o[0], k->name)) return o[1];
  return k->help;
}

/* --help: the usage, what the program does, reads, prints and writes, its
 * options with placeholders, units and defaults, the parameter files, the
 * exit statuses and examples; laid out for help2man (the man pages). */
static void print_help(const es_stage *st, const char *name) {
  printf("Usage: %s [OPTION]...\n%s\n", name, st->purpose);
  if (st->description) printf("\n%s\n", st->description);
  printf("\nOptions (units in brackets; defaults are the paper's):\n");
  for (int i = 0; i < NKEYS; i++) {
    const key_def *k = &keys[i];
    if (!stage_takes(st, k->name)) continue;
    int method = !strcmp(k->name, "method");
    const char *arg = method && st->methods ? st->methods : k->arg;
    char opt[96];
    if (k->shortopt) snprintf(opt, sizeof opt, "-%c, --%s%s%s", k->shortopt, k->name, *arg ? " " : "", arg);
    else snprintf(opt, sizeof opt, "    --%s%s%s", k->name, *arg ? " " : "", arg);
    printf("  %-26s%s%s", opt, strlen(opt) >= 26 ? "  " : "", option_help(st, k));
    if (*k->unit && strcmp(k->unit, "1")) printf(" [%s]", k->unit);
    const char *def = method && st->default_method ? st->default_method : k->def;
    if (*def) printf(" (default: %s)", def);
    else if (k->kind == K_DOUBLE || k->kind == K_ANGLE) printf(" (default: unset)");
    printf("\n");
  }
  if (st->extra_options) printf("%s", st->extra_options);
  printf("\nParameter files:\n"
         "  --params FILE reads one 'key = value' per line ('#' starts a comment; a key\n"
         "  is an option's name, '-' or '_'); options on the command line override it.\n"
         "  Give each option once, its name in full. A key this program does not use\n"
         "  is noted and not recorded; such an option on the command line is refused.\n"
         "\nExit status:\n");
  for (size_t i = 0; i < sizeof exit_statuses / sizeof exit_statuses[0]; i++)
    printf("  %d   %s\n", exit_statuses[i].code, exit_statuses[i].meaning);
  if (st->examples && st->examples[0]) {
    printf("\nExamples:\n");
    for (const char *const *e = st->examples; e[0]; e += 2)
      printf("  %s %s\n      %s\n", name, e[0], e[1]);
  }
}

es_status es_params_parse_cli(es_params *p, const es_stage *st, int argc, char **argv,
                              int *done, es_err *err) {
  const char *fn = "es_params_parse_cli";
  *done = 0;
  es_params_default(p);
  if (st->default_method) snprintf(p->method, sizeof p->method, "%s", st->default_method);

  struct option longopts[NKEYS + 1];
  char shortopts[3 * NKEYS + 2];
  int nl = 0, ns = 0;
  shortopts[ns++] = ':';
  for (int i = 0; i < NKEYS; i++) {
    /* ignored keys are parsed so that they can be refused by name */
    if (!stage_takes(st, keys[i].name) && !stage_ignores(st, keys[i].name)) continue;
    int arg = keys[i].kind == K_FLAG || keys[i].kind == K_ACTION ? no_argument : required_argument;
    longopts[nl++] = (struct option){keys[i].name, arg, NULL, 1000 + i};
    if (keys[i].shortopt) {
      shortopts[ns++] = keys[i].shortopt;
      if (arg == required_argument) shortopts[ns++] = ':';
    }
  }
  longopts[nl] = (struct option){0, 0, 0, 0};
  shortopts[ns] = '\0';

  /* Collect first so that --params is applied before every other option. */
  int *idx = malloc(sizeof(int) * (size_t)(argc + 1));
  char **val = malloc(sizeof(char *) * (size_t)(argc + 1));
  if (!idx || !val) {
    free(idx);
    free(val);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  int nset = 0, c;
  es_status s = ES_OK;
  opterr = 0;
  optind = 1;
  int given[NKEYS] = {0}; /* argv index (+1) where each option was first given */
  const char *given_val[NKEYS] = {0};
  while (s == ES_OK && (c = getopt_long(argc, argv, shortopts, longopts, NULL)) != -1) {
    int i = -1;
    /* the element just consumed: the option, or its separate value */
    int at = optarg && optarg == argv[optind - 1] ? optind - 2 : optind - 1;
    if (c >= 1000) {
      i = c - 1000;
      /* getopt_long accepts any unambiguous prefix (--d-ov for --d-over-l);
       * a parameter file does not, so the command line does not either */
      const char *tok = argv[at] + 2;
      size_t len = strcspn(tok, "=");
      if (len == strlen(keys[i].name) && !strncmp(tok, keys[i].name, len) &&
          stage_ignores(st, keys[i].name)) {
        s = es_err_set(err, ES_EINVAL, fn, "--%s has no effect on %s (it does not use it)",
                       keys[i].name, st->prog);
        break;
      }
      if (len != strlen(keys[i].name) || strncmp(tok, keys[i].name, len)) {
        s = es_err_set(err, ES_EINVAL, fn,
                       "option '--%.*s' is not known: options are not abbreviated (did you mean '--%s'?)",
                       (int)len, tok, keys[i].name);
        break;
      }
    } else if (c == '?' || c == ':') {
      const char *bad = argv[optind - 1];
      if (c == ':') s = es_err_set(err, ES_EINVAL, fn, "option '%s' needs a value", bad);
      /* getopt_long reports a value given to a flag (--quiet=yes) with the
       * flag's own code in optopt */
      else if (optopt >= 1000 && optopt < 1000 + NKEYS)
        s = es_err_set(err, ES_EINVAL, fn, "option '--%s' takes no value", keys[optopt - 1000].name);
      else if (optopt) s = es_err_set(err, ES_EINVAL, fn, "unknown option '-%c' (see --help)", optopt);
      else s = es_err_set(err, ES_EINVAL, fn, "unknown option '%s' (see --help)", bad);
      break;
    } else {
      for (int j = 0; j < NKEYS; j++)
        if (keys[j].shortopt == c && stage_takes(st, keys[j].name)) i = j;
    }
    if (i < 0) {
      s = es_err_set(err, ES_EINVAL, fn, "unknown option (see --help)");
      break;
    }
    /* a repeated value would silently replace the first (a repeated key in a
     * parameter file is refused too); a repeated flag changes nothing */
    int more = !strcmp(keys[i].name, "params") && given[i]; /* a further --params file */
    if (given[i] && !more && keys[i].kind != K_FLAG && keys[i].kind != K_ACTION) {
      char name[48];
      if (keys[i].shortopt) snprintf(name, sizeof name, "-%c/--%s", keys[i].shortopt, keys[i].name);
      else snprintf(name, sizeof name, "--%s", keys[i].name);
      s = es_err_set(err, ES_EINVAL, fn, "%s: given twice ('%s', then '%s'); give it once",
                     name, given_val[i] ? given_val[i] : "", optarg ? optarg : "");
      break;
    }
    if (!given[i]) {
      given[i] = at + 1;
      given_val[i] = optarg;
    }
    if (!strcmp(keys[i].name, "help")) {
      const char *slash = strrchr(argv[0], '/');
      print_help(st, slash ? slash + 1 : argv[0]);
      *done = 1;
    } else if (!strcmp(keys[i].name, "version")) {
      printf("%s (elastosync) %s, git %s\n", st->prog, es_version, es_git_revision);
      *done = 1;
    } else if (!strcmp(keys[i].name, "params")) {
      if (!*optarg)
        s = es_err_set(err, ES_EINVAL, fn, "--params: empty value, expected a file name");
      else if (strlen(optarg) >= sizeof p->params_file)
        s = es_err_set(err, ES_EINVAL, fn,
                       "--params: path too long (%zu bytes; at most %zu, the system's PATH_MAX)",
                       strlen(optarg), sizeof p->params_file - 1);
      else if (!more) strcpy(p->params_file, optarg);
      else {
        int f = 0;
        while (f < ES_PARAMS_MAX_FILES - 1 && p->params_more[f][0]) f++;
        if (f == ES_PARAMS_MAX_FILES - 1)
          s = es_err_set(err, ES_EINVAL, fn, "--params: at most %d files", ES_PARAMS_MAX_FILES);
        else strcpy(p->params_more[f], optarg);
      }
    } else {
      if (keys[i].kind == K_FLAG && !strcmp(keys[i].name, "quiet")) p->quiet = 1;
      idx[nset] = i;
      val[nset++] = keys[i].kind == K_FLAG ? NULL : optarg;
    }
  }
  if (s == ES_OK && !*done && optind < argc)
    s = es_err_set(err, ES_EINVAL, fn, "unexpected argument '%s' (options start with --)", argv[optind]);

  int level[NKEYS] = {0}, scene_level = -1;
  int plain[NKEYS] = {0}; /* an angle given without the deg suffix */
  int seen[NKEYS] = {0};
  const char *seen_in[NKEYS] = {0};
  if (s == ES_OK && !*done && p->params_file[0])
    s = read_file(p, st, p->params_file, level, &scene_level, plain, seen, seen_in, err);
  for (int f = 0; s == ES_OK && !*done && f < ES_PARAMS_MAX_FILES - 1 && p->params_more[f][0]; f++)
    s = read_file(p, st, p->params_more[f], level, &scene_level, plain, seen, seen_in, err);
  for (int k = 0; s == ES_OK && !*done && k < nset; k++) {
    s = set_index(p, idx[k], val[k], err);
    level[idx[k]] = LV_CLI;
    plain[idx[k]] = val[k] && !strstr(val[k], "deg");
    if (keys[idx[k]].kind == K_SCENE) scene_level = LV_CLI;
  }
  free(idx);
  free(val);
  for (int k = 0; k < NKEYS; k++) p->level[k] = (signed char)level[k];
  if (s != ES_OK || *done) return s;

  int id = key_index("d"), idl = key_index("d-over-l");
  if (p->scene) {
    const es_scene *sc = es_scene_find(p->scene); /* validated when it was set */
    if (sc && level[key_index("theta1")] < scene_level) p->theta1 = sc->theta1;
    if (sc && level[key_index("theta2")] < scene_level) p->theta2 = sc->theta2;
    if (sc && level[id] < scene_level && level[idl] < scene_level) {
      p->d_over_l = sc->d_over_l;
      level[idl] = scene_level;
    }
  }
  if (level[id] > LV_DEFAULT && level[id] == level[idl])
    return es_err_set(err, ES_EINVAL, fn, "give --d or --d-over-l, not both");
  if (!isnan(p->d_over_l) && level[idl] >= level[id]) {
    if (!(p->d_over_l > 0))
      return es_err_set(err, ES_EINVAL, fn, "--d-over-l: %g is not positive", p->d_over_l);
    p->d = p->d_over_l * p->l;
  } else {
    p->d_over_l = p->d / p->l;
  }
  if (st->methods && st->default_method) {
    /* method must be one of the '|'-separated names */
    const char *m = st->methods;
    size_t len = strlen(p->method);
    int ok = 0;
    for (int i = 0; *m; i++) {
      const char *bar = strchr(m, '|');
      size_t n = bar ? (size_t)(bar - m) : strlen(m);
      if (n == len && !strncmp(m, p->method, n)) {
        ok = 1;
        p->method_index = i; /* parsed once: stages switch on this */
      }
      m += n + (bar ? 1 : 0);
    }
    if (!ok)
      return es_err_set(err, ES_EINVAL, fn, "--method: '%s' is not one of %s",
                        p->method, st->methods);
  }
  /* what the stage uses: a key it does not use, given on the command line,
   * is an option with no effect, refused; from a file it is not recorded */
  for (int i = 0; i < NKEYS; i++) {
    const char *why = NULL;
    p->used[i] = (unsigned char)stage_takes(st, keys[i].name);
    /* the half-space has no thickness to record (--thickness inf is the
     * default, not an option without effect); --base needs a layer */
    if (p->used[i] && !strcmp(keys[i].name, "thickness") && isinf(p->thickness)) {
      p->used[i] = 0;
      continue;
    }
    if (p->used[i] && !strcmp(keys[i].name, "base") && isinf(p->thickness))
      why = "without a finite --thickness (the half-space has no base)";
    if (p->used[i] && !why && st->unused) why = st->unused(p, keys[i].name);
    if (!why) continue;
    p->used[i] = 0;
    if (level[i] == LV_CLI)
      return es_err_set(err, ES_EINVAL, fn, "--%s has no effect %s; drop it", keys[i].name, why);
  }
  if (es_params_validate(p, err) != ES_OK) return err->status;
  if (p->used[key_index("thickness")] && es_params_prepare_substrate(p, err) != ES_OK)
    return err->status;
  /* an angle beyond a full turn in radians is most likely meant in degrees;
   * a note only (it is a valid angle), and only once the input is accepted */
  for (int i = 0; i < NKEYS && !p->quiet; i++) {
    if (keys[i].kind != K_ANGLE || !plain[i]) continue; /* only angles are doubles here */
    double v = *(const double *)((const char *)p + keys[i].off);
    if (fabs(v) > 2 * M_PI)
      fprintf(stderr, "%s: warning: --%s %g is read in radians (beyond 2 pi); write %gdeg "
              "for degrees\n", es_cli_name(st->prog), keys[i].name, v, v);
  }
  return p->input[0] ? es_params_check_input(p->input, err) : ES_OK;
}

es_status es_params_check_input(const char *path, es_err *err) {
  const char *fn = "es_params_check_input";
  struct stat sb;
  /* a missing or unreadable file is reported by the reader with its reason */
  if (stat(path, &sb) != 0) return ES_OK;
  if (S_ISDIR(sb.st_mode))
    return es_err_set(err, ES_EINVAL, fn, "-i/--input: '%s' is a directory, not an HDF5 file",
                      path);
  /* HDF5 seeks in its file: a pipe (<(...)) or a device reads as garbage */
  if (!S_ISREG(sb.st_mode))
    return es_err_set(err, ES_EINVAL, fn,
                      "-i/--input: '%s' is not a regular file (a pipe or device cannot be "
                      "read: HDF5 needs a seekable file; copy it to a file first)",
                      path);
  return ES_OK;
}

#define CHECK(cond, ...) \
  do { if (!(cond)) return es_err_set(err, ES_EINVAL, fn, __VA_ARGS__); } while (0)

es_status es_params_validate(const es_params *p, es_err *err) {
  const char *fn = "es_params_validate";
  CHECK(p->l > 0, "--l: cell length %g must be positive [um]", p->l);
  CHECK(p->sigma > 0, "--sigma: pole width %g must be positive [um]", p->sigma);
  CHECK(p->E > 0, "--E: Young's modulus %g must be positive [kPa]", p->E);
  CHECK(p->nu > -1 && p->nu <= 0.5, "--nu: Poisson ratio %g must lie in (-1, 0.5]", p->nu);
  CHECK(p->mu > 0, "--mu: Rayleigh nonlinearity %g must be positive", p->mu);
  CHECK(p->mu <= 1000, "--mu: %g is beyond the supported range (0, 1000]", p->mu);
  CHECK(p->kprime > 0, "--kprime: %g must be positive [nN/um^3]", p->kprime);
  CHECK(p->d > 0, "--d: distance %g must be positive [um]", p->d);
  /* Far coordinates: the closed-form kernel's anisotropic part j ~ X^-3/2,
   * X = r^2/(4 sigma^2), becomes subnormal beyond r ~ 1e102 sigma (Kxx = Kyy
   * at 1e110), r^2 overflows at 1e154 (NaN), and the coupling ~ (l/d)^3 is
   * subnormal from d ~ 1e102 l at the paper's parameters. Lengths up to
   * 1e50 sigma keep every such quantity (also those ~ (l/d)^6) normal with
   * 100 decades left for E, k and l/sigma. */
  const double far = ES_PARAMS_FAR_LIMIT * p->sigma;
  CHECK(p->l <= far, "--l: %g um is beyond the computable range (at most %g sigma = %g um)",
        p->l, ES_PARAMS_FAR_LIMIT, far);
  CHECK(p->d <= far,
        "--d: distance %g um is beyond the computable range (at most %g sigma = %g um; "
        "farther, the coupling underflows)", p->d, ES_PARAMS_FAR_LIMIT, far);
  CHECK(fabs(p->at_x) <= far && fabs(p->at_y) <= far,
        "--at: (%g, %g) um is beyond the computable range (|X|, |Y| at most %g sigma = %g um; "
        "farther, the kernel underflows)", p->at_x, p->at_y, ES_PARAMS_FAR_LIMIT, far);
  /* the layer (doc/layer.md §8): thinner than 0.05 sigma its table's nodes
   * lose digits to rounding (a free-slip table at 1e-3 sigma cannot reach
   * 1e-12); distances within its kernel's range (es_layer_range) */
  CHECK((isinf(p->thickness) && p->thickness > 0) ||
            (p->thickness >= 0.05 * p->sigma && p->thickness <= far),
        "--thickness: %g um must lie in [0.05 sigma, %g sigma] = [%g, %g] um, or be inf (the "
        "half-space)", p->thickness, ES_PARAMS_FAR_LIMIT, 0.05 * p->sigma, far);
  CHECK(!strcmp(p->base, "no-slip") || !strcmp(p->base, "free-slip"),
        "--base: '%s' is neither no-slip nor free-slip", p->base);
  if (uses_layer(p)) {
    es_layer_medium m = {p->sigma, p->nu, p->E, p->thickness, layer_base(p)};
    double range = es_layer_range(&m), dm = isfinite(p->d_max) ? p->d_max : 0;
    CHECK(p->d <= range && dm <= range && hypot(p->at_x, p->at_y) <= range,
          "--thickness: distances beyond %.4g um (--d %g, --d-max %g) are out of the layer "
          "kernel's range at --thickness %g, --sigma %g", range, p->d, p->d_max, p->thickness,
          p->sigma);
    CHECK(strcmp(p->model, "far-field"),
          "--model: far-field needs the point-dipole law of the half-space (M12 ~ d^-3); a "
          "layer (--thickness %g) has none", p->thickness);
  }
  CHECK(p->coupling_scale >= 0, "--coupling-scale: %g must not be negative", p->coupling_scale);
  CHECK(p->pole_span > 0 && p->pole_span <= 10, "--pole-span: %g must lie in (0, 10]", p->pole_span);
  /* Γ ≡ 0: no roots, the state and Δφ* are undefined, nothing to compute */
  CHECK(p->coupling_scale > 0, "--coupling-scale: 0 means no coupling; give a positive factor");
  CHECK(fabs(p->x1) < p->l && fabs(p->x2) < p->l,
        "--x1/--x2: extensions (%g, %g) must be smaller than l = %g in magnitude", p->x1, p->x2, p->l);
  CHECK(!strcmp(p->cycle, "bare") || !strcmp(p->cycle, "self"),
        "--cycle: '%s' is neither 'bare' nor 'self'", p->cycle);
  CHECK(!p->model[0] || !strcmp(p->model, "auto") || !strcmp(p->model, "far-field") ||
            !strcmp(p->model, "frozen") || !strcmp(p->model, "dynamic"),
        "--model: '%s' is not one of auto, far-field, frozen, dynamic", p->model);
  CHECK(p->accuracy >= 1e-14 && p->accuracy < 1, "--accuracy: %g must lie in [1e-14, 1)",
        p->accuracy);
  CHECK(p->tolerance > 0 && p->tolerance < 1, "--tolerance: %g must lie in (0, 1)", p->tolerance);
  CHECK(!strcmp(p->stop, "tmax") || !strcmp(p->stop, "locked") || !strcmp(p->stop, "state"),
        "--stop: '%s' is not one of tmax, locked, state", p->stop);
  CHECK(!strcmp(p->integration, "plain") || !strcmp(p->integration, "projective"),
        "--integration: '%s' is neither 'plain' nor 'projective'", p->integration);
  CHECK(p->lock_tol > 0 && p->lock_tol < 1, "--lock-tol: %g rad must lie in (0, 1)", p->lock_tol);
  CHECK(p->lock_window > 0 && p->lock_window <= 100, "--lock-window: %g must lie in (0, 100]", p->lock_window);
  CHECK(p->n >= 8, "-n/--n: %d phase points are too few (need at least 8)", p->n);
  /* the cycle (phase, x, y) and Z (Zx, Zy) alone take 5 doubles a point */
  CHECK(p->n <= (1 << 20),
        "-n/--n: %d phase points exceed the limit 1048576 (would need at least %.3g MB)", p->n,
        5.0 * 8.0 * p->n / 1e6);
  CHECK(p->cheb >= 1 && p->cheb <= 64, "--cheb: degree %d must lie in [1, 64]", p->cheb);
  CHECK(p->far_switch >= 2, "--far-switch: %g must be at least 2 (d/(p l), p = --pole-span)", p->far_switch);
  CHECK(p->rtol >= 1e-15 && p->rtol <= 1e-2, "--rtol: %g must lie in [1e-15, 1e-2]", p->rtol);
  CHECK(p->dt > 0, "--dt: time step %g must be positive", p->dt);
  CHECK(p->tmax > 0, "--tmax: duration %g must be positive", p->tmax);
  CHECK(p->tmax / p->dt <= 1e10, "--tmax/--dt: %.3g steps exceed the limit 1e10", p->tmax / p->dt);
  CHECK(p->n_theta1 >= 2, "--n-theta1: %d must be at least 2 (endpoints included)", p->n_theta1);
  CHECK(p->n_theta2 >= 2, "--n-theta2: %d must be at least 2 (endpoints included)", p->n_theta2);
  CHECK((double)p->n_theta1 * p->n_theta2 <= 1e7,
        "--n-theta1 x --n-theta2: %.3g cells exceed the limit 1e7 (would need %.3g MB)",
        (double)p->n_theta1 * p->n_theta2, (double)p->n_theta1 * p->n_theta2 * 25 / 1e6);
  CHECK(p->d_min > 0, "--d-min: %g must be positive [um]", p->d_min);
  CHECK(p->d_max > p->d_min, "--d-max: %g must be larger than --d-min %g", p->d_max, p->d_min);
  CHECK(p->d_max <= far,
        "--d-max: %g um is beyond the computable range (at most %g sigma = %g um; farther, the "
        "coupling underflows)", p->d_max, ES_PARAMS_FAR_LIMIT, far);
  CHECK(p->n_d >= 2 && p->n_d <= 1000000, "--n-d: %d must lie in [2, 1000000]", p->n_d);
  /* The slopes are differences of ln dGamma over differences of ln d; dGamma
   * carries a relative noise of about 1e-8 (measured at the default rtol),
   * so a slope over a step h in ln d is off by about 2e-8/h. The whole range
   * (the fitted slope) must span h >= 1e-3 (error ~1e-5), adjacent distances
   * h >= 1e-6 (local slopes to ~1e-2); below that they are noise or NaN. */
  double span = log(p->d_max / p->d_min);
  CHECK(span >= 1e-3,
        "--d-max: %.15g is too close to --d-min %.15g: the range must span at least a factor "
        "1.001 for the decay slopes to be resolved", p->d_max, p->d_min);
  CHECK(span / (p->n_d - 1) >= 1e-6,
        "--n-d: %d distances on [%g, %g] are closer than a factor 1 + 1e-6 apart: the local "
        "slopes would be noise", p->n_d, p->d_min, p->d_max);
  CHECK(isnan(p->noise_D) || p->noise_D >= 0, "--D: noise intensity %g must not be negative",
        p->noise_D);
  CHECK(isnan(p->beat_cv) || (p->beat_cv >= 0 && p->beat_cv <= 0.5),
        "--beat-cv: %g must lie in [0, 0.5]", p->beat_cv);
  CHECK(!(!isnan(p->noise_D) && !isnan(p->beat_cv)), "give --D or --beat-cv, not both");
  CHECK(p->realisations >= 2 && p->realisations <= 1000000,
        "--realisations: %d must lie in [2, 1000000]", p->realisations);
  CHECK(p->seed >= 0, "--seed: %d must not be negative", p->seed);
  CHECK(p->generate >= 0 && p->generate <= 100000000, "--generate: %d cells (0 to 1e8)", p->generate);
  CHECK(p->density > 0 && p->density < 1e6, "--density: %g cells/mm^2 must lie in (0, 1e6)", p->density);
  CHECK(p->order >= 0 && p->order <= 1, "--order: %g is not in [0, 1]", p->order);
  CHECK(p->omega_spread >= 0 && p->omega_spread <= 0.2, "--omega-spread: %g must lie in [0, 0.2]", p->omega_spread);
  CHECK(isnan(p->cutoff) || (p->cutoff > 0 && p->cutoff < 1e9), "--cutoff: %g um must be positive", p->cutoff);
  CHECK(p->pair_tol > 0 && p->pair_tol < 1, "--pair-tol: %g is not in (0, 1)", p->pair_tol);
  CHECK(p->phase_tol > 0 && p->phase_tol < 1, "--phase-tol: %g rad is not in (0, 1)", p->phase_tol);
  CHECK(p->n_save >= 2 && p->n_save <= 1000000, "--n-save: %d must lie in [2, 1e6]", p->n_save);
  CHECK(p->r_sync > 0 && p->r_sync < 1, "--r-sync: %g is not in (0, 1)", p->r_sync);
  CHECK(p->mu_min > 0 && p->mu_min <= 1000, "--mu-min: %g must lie in (0, 1000]", p->mu_min);
  CHECK(p->mu_max >= p->mu_min && p->mu_max <= 1000,
        "--mu-max: %g must lie in [--mu-min, 1000] (--mu-min = %g)", p->mu_max, p->mu_min);
  CHECK(p->n_mu >= 1 && p->n_mu <= 10000, "--n-mu: %d must lie in [1, 10000]", p->n_mu);
  return ES_OK;
}

/* Distance between segments [a0,a1] and [b0,b1] in the plane. */
es_status es_params_check_separation(const es_params *p, double theta1, double theta2,
                                     double d, es_err *err) {
  es_pair g;
  es_params_pair(&g, p);
  if (es_compliance_check_separation(&g, theta1, theta2, d, err) != ES_OK)
    return es_err_context(err, "--d"); /* (ES_EPREMISE, overlap: exit 3) */
  return ES_OK;
}

/* 1 if p asks for a layer: a finite --thickness that the program uses (a
 * stage that ignores it, given in a shared parameter file, computes on the
 * half-space). */
static int uses_layer(const es_params *p) {
  return !isinf(p->thickness) && p->used[key_index("thickness")];
}

/* The layer's base of p (validated: no-slip or free-slip). */
static es_layer_base layer_base(const es_params *p) {
  return strcmp(p->base, "free-slip") ? ES_LAYER_NO_SLIP : ES_LAYER_FREE_SLIP;
}

/* The farthest pole separation the parameters reach: the largest distance
 * they name, plus both cells (extensions up to l each; the table grows on
 * demand beyond, so this only decides what is built at once). */
static double substrate_reach(const es_params *p) {
  double r = p->d;
  if (isfinite(p->d_max) && p->d_max > r) r = p->d_max;
  if (isfinite(p->at_x) && isfinite(p->at_y) && hypot(p->at_x, p->at_y) > r)
    r = hypot(p->at_x, p->at_y);
  return r + 2.0 * p->pole_span * p->l + 4.0 * p->sigma;
}

es_status es_params_prepare_substrate(const es_params *p, es_err *err) {
  if (!uses_layer(p)) return ES_OK;
  es_substrate s;
  double reach = substrate_reach(p);
  es_layer_medium m = {p->sigma, p->nu, p->E, p->thickness, layer_base(p)};
  double range = es_layer_range(&m);
  if (reach > range) reach = range; /* (the distances themselves are validated) */
  if (es_layer_substrate_init(&s, p->sigma, p->nu, p->E, p->thickness, layer_base(p), reach,
                              err) != ES_OK)
    return es_err_chain(err, "es_params_prepare_substrate");
  return ES_OK;
}

void es_params_substrate(es_substrate *s, const es_params *p) {
  if (!uses_layer(p)) { /* the half-space, as before the layer existed */
    es_substrate_init(s, &es_greens_halfspace, p->sigma, p->nu, p->E);
    return;
  }
  /* found in the registry (es_params_prepare_substrate built it); panels
   * beyond are built when first used */
  es_err e;
  if (es_layer_substrate_init(s, p->sigma, p->nu, p->E, p->thickness, layer_base(p), 0.0, &e) !=
      ES_OK)
    s->state = NULL; /* its check names the failure; its values are NaN */
}

void es_params_pair(es_pair *g, const es_params *p) {
  es_substrate m;
  es_params_substrate(&m, p);
  es_compliance_pair_init(g, &m, p->l, p->far_switch, p->theta1, p->theta2, p->d);
  g->span = p->pole_span;
}

es_gamma_config es_params_gamma_config(const es_params *p) {
  es_gamma_config c = {es_params_stiffness(p), p->geometry, p->coupling_scale, p->cheb};
  return c;
}

static void visit_key(const es_params *p, const key_def *k, es_params_visitor f, void *ctx) {
  const char *base = (const char *)p;
  char name[64];
  snprintf(name, sizeof name, "%s", k->name);
  for (char *c = name; *c; c++)
    if (*c == '-') *c = '_';
  switch (k->kind) {
    case K_DOUBLE:
    case K_DOUBLE_INF:
    case K_ANGLE: f(ctx, name, *(const double *)(base + k->off), NULL, k->unit); break;
    case K_INT: f(ctx, name, *(const int *)(base + k->off), NULL, k->unit); break;
    case K_FLAG: break;
    case K_NAME:
    case K_PATH: f(ctx, name, 0, base + k->off, ""); break;
    case K_GEOMETRY:
      f(ctx, name, 0, p->geometry == ES_GEOMETRY_FROZEN ? "frozen" : "dynamic", "");
      break;
    case K_SCENE: {
      char s[2] = {p->scene, 0};
      f(ctx, name, 0, s, "");
      break;
    }
    case K_XY: {
      char y[sizeof name + 2];
      snprintf(y, sizeof y, "%s_y", name);
      strcat(name, "_x");
      f(ctx, name, *(const double *)(base + k->off), NULL, k->unit);
      f(ctx, y, *(const double *)(base + k->size), NULL, k->unit);
      break;
    }
    case K_ACTION: break;
  }
}

static void visit(const es_params *p, int all, es_params_visitor f, void *ctx) {
  for (int i = 0; i < NKEYS; i++)
    /* the output path is where the record goes, not part of it: files must
     * not differ by where they were written */
    if ((all || p->used[i]) && strcmp(keys[i].name, "params") &&
        strcmp(keys[i].name, "output") && keys[i].kind != K_ACTION)
      visit_key(p, &keys[i], f, ctx);
}

void es_params_visit(const es_params *p, es_params_visitor f, void *ctx) { visit(p, 0, f, ctx); }
void es_params_visit_all(const es_params *p, es_params_visitor f, void *ctx) {
  visit(p, 1, f, ctx);
}

static void print_one(void *ctx, const char *key, double value, const char *text,
                      const char *unit) {
  FILE *out = ctx;
  (void)unit;
  if (text) fprintf(out, "%s = %s\n", key, text);
  else fprintf(out, "%s = %.17g\n", key, value);
}

void es_params_print(FILE *out, const es_params *p) { es_params_visit(p, print_one, out); }

/* confmk: parameter files as make variables. Every 'key = value' line of
 * each FILE.conf becomes
 *   es_conf_NAME__KEY := VALUE
 * (NAME the file name without directory and .conf, KEY with '-' for '_'),
 * written atomically to -o OUT. The figure pipeline includes OUT instead of
 * parsing the files in make: the files are read by the stages' own reader
 * (es_params_read_lines: comments, blanks, a key given twice refused). */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "es_atomic.h"
#include "es_cli.h"
#include "es_params.h"

static const char *prog = "confmk";

static void usage(void) {
  printf("Usage: %s -o OUT.mk FILE.conf...\n"
         "Parameter files as make variables, for the figure pipeline\n"
         "\n"
         "Reads each FILE.conf as the stages read --params files and writes one\n"
         "make assignment per line to OUT.mk: 'es_conf_NAME__KEY := VALUE', NAME\n"
         "the file's name without directory and .conf, KEY with '-' for '_'. A key\n"
         "given twice in a file, a name or key that is not made of letters, digits,\n"
         "'-' and '_', or a value ending in a backslash is refused. Nothing is\n"
         "printed on stdout; OUT.mk is replaced only when all files were read.\n"
         "\n"
         "Options:\n"
         "  -o, --output FILE         the make file to write (required)\n"
         "  -h, --help                print this help\n"
         "\n"
         "Exit status:\n"
         "  0   success\n"
         "  1   runtime failure (I/O)\n"
         "  2   bad input: an option or a parameter file (the message names it)\n"
         "\n"
         "Examples:\n"
         "  %s -o build/conf.mk data/params/*.conf\n"
         "      the variables of the pipeline's parameter files\n",
         es_cli_name(prog), es_cli_name(prog));
}

static int is_name(const char *s, size_t n) {
  if (!n) return 0;
  for (size_t i = 0; i < n; i++)
    if (!((s[i] >= 'a' && s[i] <= 'z') || (s[i] >= 'A' && s[i] <= 'Z') ||
          (s[i] >= '0' && s[i] <= '9') || s[i] == '-' || s[i] == '_'))
      return 0;
  return 1;
}

/* One file: its lines as assignments, keys seen once. */
typedef struct {
  FILE *out;
  const char *path;
  char name[256];
  char keys[256][64]; /* the keys seen so far, with their line */
  int lines[256];
  int nkeys;
} conf_ctx;

static es_status one_line(void *vctx, const char *key, const char *value, int lineno,
                          es_err *err) {
  conf_ctx *c = vctx;
  char k[64];
  size_t n = strlen(key);
  if (!is_name(key, n) || n >= sizeof k)
    return es_err_set(err, ES_EINVAL, prog, "%s:%d: key '%s' is not a name (letters, digits, "
                      "'-', '_'; at most 63)", c->path, lineno, key);
  for (size_t i = 0; i <= n; i++) k[i] = key[i] == '_' ? '-' : key[i];
  for (int i = 0; i < c->nkeys; i++)
    if (!strcmp(c->keys[i], k))
      return es_err_set(err, ES_EINVAL, prog, "%s:%d: key '%s' given twice (first on line %d)",
                        c->path, lineno, key, c->lines[i]);
  if (c->nkeys == (int)(sizeof c->lines / sizeof c->lines[0]))
    return es_err_set(err, ES_EINVAL, prog, "%s:%d: more than %d keys", c->path, lineno,
                      c->nkeys);
  size_t vn = strlen(value);
  if (vn && value[vn - 1] == '\\')
    return es_err_set(err, ES_EINVAL, prog, "%s:%d: the value of '%s' ends in a backslash",
                      c->path, lineno, key);
  strcpy(c->keys[c->nkeys], k);
  c->lines[c->nkeys++] = lineno;
  fprintf(c->out, "es_conf_%s__%s := ", c->name, k);
  for (const char *v = value; *v; v++) { /* make expands '$' */
    if (*v == '$') fputc('$', c->out);
    fputc(*v, c->out);
  }
  fputc('\n', c->out);
  return ES_OK;
}

int main(int argc, char **argv) {
  static const struct option lo[] = {{"output", required_argument, 0, 'o'},
                                     {"help", no_argument, 0, 'h'},
                                     {0, 0, 0, 0}};
  const char *outpath = NULL;
  es_err err;
  es_err_clear(&err);
  es_cli_set_name(argv[0]);
  if (es_cli_setup(prog, &err) != ES_OK) return es_cli_fail(prog, &err);
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, ":ho:", lo, NULL)) != -1) {
    if (c == 'h') {
      usage();
      return 0;
    }
    if (c != 'o') return es_cli_refuse_option(prog, c == ':', argv[optind - 1]);
    outpath = optarg;
  }
  if (!outpath) {
    es_err_set(&err, ES_EINVAL, prog, "-o/--output: no output file given");
    return es_cli_fail(prog, &err);
  }
  if (optind >= argc) {
    es_err_set(&err, ES_EINVAL, prog, "no parameter file given (see --help)");
    return es_cli_fail(prog, &err);
  }
  static conf_ctx ctx;
  es_atomic a;
  const char *const *inputs = (const char *const *)argv + optind;
  es_status s = es_atomic_begin_stream(&a, outpath, "-o", NULL, &ctx.out, &err);
  if (s == ES_OK)
    fprintf(ctx.out, "# written by %s from the parameter files; do not edit\n", prog);
  /* the names, first: the file's own sign that it was read */
  if (s == ES_OK) fprintf(ctx.out, "es_conf_files :=");
  for (int pass = 0; pass < 2 && s == ES_OK; pass++) {
    for (int i = 0; s == ES_OK && inputs[i]; i++) {
      const char *base = strrchr(inputs[i], '/');
      base = base ? base + 1 : inputs[i];
      size_t n = strlen(base);
      if (n > 5 && !strcmp(base + n - 5, ".conf")) n -= 5;
      if (!is_name(base, n) || n >= sizeof ctx.name) {
        s = es_err_set(&err, ES_EINVAL, prog, "'%s': the file name is not a name (letters, "
                       "digits, '-', '_')", inputs[i]);
        break;
      }
      memcpy(ctx.name, base, n);
      ctx.name[n] = '\0';
      if (pass == 0) {
        fprintf(ctx.out, " %s", ctx.name);
        continue;
      }
      ctx.path = inputs[i];
      ctx.nkeys = 0;
      s = es_params_read_lines(inputs[i], one_line, &ctx, &err);
    }
    if (pass == 0) fputc('\n', ctx.out);
  }
  if (s == ES_OK) s = es_atomic_commit(&a, &err);
  es_atomic_abort(&a);
  return s == ES_OK ? 0 : es_cli_fail(prog, &err);
}

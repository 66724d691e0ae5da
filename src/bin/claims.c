/* claims: evaluates the claims ledger against the HDF5 outputs and writes the
 * verdict table (Markdown) and/or the report's TeX macros.
 *   claims [--data DIR] [-o FILE.md] [--tex FILE.tex] [--eval EXPR] LEDGER...
 *   claims --tex-text FILE   (texts generated from the ledger, as TeX macros)
 * Outputs are written to a temporary file and renamed. Exit status: 0 (a
 * "differs" verdict is a finding, not an error), 2 bad input (ledger syntax,
 * missing data file), 1 runtime failure. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_cli.h"
#include "es_claims.h"
#include "es_atomic.h"

static const char prog[] = "claims";

static void usage(FILE *f) {
  fprintf(f,
          "Usage: %1$s [OPTION]... LEDGER...\n"
          "Evaluates the claims ledger against the stages' HDF5 outputs\n"
          "\n"
          "Each claim of the LEDGER files (paper/claims.conf) is computed from the\n"
          "outputs under --data DIR and judged by its criterion. The verdict table\n"
          "(claim | paper | ours | verdict | reason) goes to stdout, or to -o; a\n"
          "summary goes to stderr. A 'differs' verdict is a finding, not an error;\n"
          "rows of kind 'own' (checks of our own results) are not in the count.\n"
          "\n"
          "Options:\n"
          "      --data DIR            the stages' outputs (default: data)\n"
          "  -o FILE.md                the verdict table, in Markdown\n"
          "      --tex FILE.tex        \\esdefval / \\esdefclaim macros for\n"
          "                            paper/reproduction.tex\n"
          "      --tsv FILE            one line a claim: id, verdict, ours, reason\n"
          "                            (tab-separated)\n"
          "      --numbers FILE        one line a number of the ledgers: NAME<TAB>VALUE\n"
          "                            (plain text, for paper/docnumbers.sh)\n"
          "      --eval EXPR           print the value of one expression (with the\n"
          "                            ledgers' aliases)\n"
          "      --tex-text FILE       lines 'NAME<TAB>TEXT' (paper/hypreport.sh tex) as\n"
          "                            \\esdefval{NAME}{TEXT} on stdout, TEXT escaped for TeX\n"
          "                            as the ledger's own texts (no ledger needed)\n"
          "  -q, --quiet               no summary on stderr\n"
          "  -h, --help                print this help\n"
          "\n"
          "Exit status:\n"
          "  0   success (whatever the verdicts)\n"
          "  1   runtime failure (I/O, memory)\n"
          "  2   bad input: an option, a ledger or a data file (the message names it)\n"
          "\n"
          "Examples:\n"
          "  %1$s --data data -o claims.md paper/claims.conf\n"
          "      the verdicts of make claims' ledger\n"
          "  %1$s --eval 'gA@dGamma' paper/claims.conf\n"
          "      one value through the ledger's file aliases\n",
          es_cli_name(prog));
}

typedef es_status (*writer_fn)(const es_claims *, FILE *, es_err *);

/* Temporary file beside the target, renamed on success ("-" is stdout);
 * option names it in messages. es_atomic refuses a target that is a file
 * claims read (a ledger, a data file). */
static es_status write_atomic(const char *path, const char *option, writer_fn w,
                              const es_claims *c, es_err *err) {
  if (!strcmp(path, "-")) return w(c, stdout, err);
  es_atomic out;
  FILE *f;
  es_status s = es_atomic_begin_stream(&out, path, option, NULL, &f, err);
  if (s == ES_OK) s = w(c, f, err);
  if (s == ES_OK) s = es_atomic_commit(&out, err);
  es_atomic_abort(&out);
  return s;
}

/* --tex-text: "NAME<TAB>TEXT" lines to \\esdefval{NAME}{TEXT}; "NAME+<TAB>CELL<TAB>CELL..."
 * lines are the rows of a table, collected into \\esdefval{NAME}{CELL & CELL \\\\ ...}
 * (written after the texts, in the order the names first appear). */
#define TT_ROWS 16
static es_status tex_text(const char *path, es_err *err) {
  FILE *in = strcmp(path, "-") ? fopen(path, "r") : stdin;
  if (!in) return es_err_set(err, ES_EINVAL, prog, "--tex-text: cannot read '%s'", path);
  static char line[65536], out[3 * 65536];
  char *rname[TT_ROWS], *rtext[TT_ROWS];
  size_t rlen[TT_ROWS];
  int nr = 0, ln = 0;
  es_status s = ES_OK;
  while (s == ES_OK && fgets(line, sizeof line, in)) {
    ln++;
    line[strcspn(line, "\n")] = 0;
    if (!line[0]) continue;
    char *tab = strchr(line, '\t');
    if (!tab || tab == line) {
      s = es_err_set(err, ES_EINVAL, prog, "--tex-text: '%s' line %d is not NAME<TAB>TEXT", path, ln);
      break;
    }
    *tab = 0;
    size_t nl = strlen(line);
    if (line[nl - 1] != '+') {
      es_claims_tex_escape(tab + 1, out, sizeof out);
      printf("\\esdefval{%s}{%s}\n", line, out);
      continue;
    }
    line[nl - 1] = 0; /* a table row: each cell escaped, joined by & */
    int r = 0;
    while (r < nr && strcmp(rname[r], line)) r++;
    if (r == nr) {
      if (nr == TT_ROWS || !(rname[nr] = strdup(line))) {
        s = es_err_set(err, ES_EINVAL, prog, "--tex-text: more than %d tables", TT_ROWS);
        break;
      }
      rtext[nr] = NULL;
      rlen[nr++] = 0;
    }
    char *cell = tab + 1;
    for (int first = 1; cell; first = 0) {
      char *next = strchr(cell, '\t');
      if (next) *next++ = 0;
      es_claims_tex_escape(cell, out, sizeof out);
      size_t add = strlen(out) + 8;
      char *t = realloc(rtext[r], rlen[r] + add);
      if (!t) {
        s = es_err_set(err, ES_ENOMEM, prog, "out of memory");
        break;
      }
      rtext[r] = t;
      rlen[r] += (size_t)snprintf(t + rlen[r], add, "%s%s", first ? "" : " & ", out);
      cell = next;
    }
    char *t = s == ES_OK ? realloc(rtext[r], rlen[r] + 4) : NULL;
    if (!t) {
      if (s == ES_OK) s = es_err_set(err, ES_ENOMEM, prog, "out of memory");
      break;
    }
    rtext[r] = t;
    rlen[r] += (size_t)snprintf(t + rlen[r], 4, "\\\\\n");
  }
  for (int r = 0; r < nr; r++) {
    if (s == ES_OK) printf("\\esdefval{%s}{%s}\n", rname[r], rtext[r] ? rtext[r] : "");
    free(rname[r]);
    free(rtext[r]);
  }
  if (in != stdin) fclose(in);
  return s;
}

int main(int argc, char **argv) {
  static const struct option lo[] = {{"data", required_argument, 0, 'd'},
                                     {"output", required_argument, 0, 'o'},
                                     {"tex", required_argument, 0, 't'},
                                     {"eval", required_argument, 0, 'e'},
                                     {"tsv", required_argument, 0, 'T'},
                                     {"numbers", required_argument, 0, 'N'},
                                     {"tex-text", required_argument, 0, 'X'},
                                     {"quiet", no_argument, 0, 'q'},
                                     {"help", no_argument, 0, 'h'},
                                     {0, 0, 0, 0}};
  const char *data = "data", *md = NULL, *tex = NULL, *expr = NULL, *tsv = NULL, *text = NULL,
             *nums = NULL;
  int quiet = 0, c;
  es_err err;
  es_err_clear(&err);
  es_cli_set_name(argv[0]);
  if (es_cli_setup(prog, &err) != ES_OK) return es_cli_fail(prog, &err);
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":o:qh", lo, NULL)) != -1) {
    switch (c) {
      case 'd': data = optarg; break;
      case 'o': md = optarg; break;
      case 't': tex = optarg; break;
      case 'e': expr = optarg; break;
      case 'T': tsv = optarg; break;
      case 'N': nums = optarg; break;
      case 'X': text = optarg; break;
      case 'q': quiet = 1; break;
      case 'h': usage(stdout); return 0;
      default: return es_cli_refuse_option(prog, c == ':', argv[optind - 1]);
    }
  }
  if (text) return tex_text(text, &err) == ES_OK ? 0 : es_cli_fail(prog, &err);
  if (optind >= argc) {
    es_err_set(&err, ES_EINVAL, prog, "no ledger given (see --help)");
    return es_cli_fail(prog, &err);
  }
  es_claims *cl = NULL;
  es_status s = es_claims_load(&cl, (const char *const *)argv + optind, argc - optind, &err);
  if (s == ES_OK && expr) {
    double *v = NULL;
    size_t n = 0;
    s = es_claims_eval(cl, data, expr, &v, &n, &err);
    for (size_t i = 0; s == ES_OK && i < n; i++) printf("%.17g\n", v[i]);
    free(v);
    es_claims_free(cl);
    return s == ES_OK ? 0 : es_cli_fail(prog, &err);
  }
  if (s == ES_OK) s = es_claims_evaluate(cl, data, &err);
  if (s == ES_OK && md) s = write_atomic(md, "-o", es_claims_write_md, cl, &err);
  if (s == ES_OK && tex) s = write_atomic(tex, "--tex", es_claims_write_tex, cl, &err);
  if (s == ES_OK && tsv) s = write_atomic(tsv, "--tsv", es_claims_write_tsv, cl, &err);
  if (s == ES_OK && nums) s = write_atomic(nums, "--numbers", es_claims_write_numbers, cl, &err);
  if (s == ES_OK && !md && !tex && !tsv && !nums) s = es_claims_write_md(cl, stdout, &err);
  if (s == ES_OK && !quiet) {
    int cnt[ES_VERDICT_COUNT] = {0, 0, 0, 0}, n = 0, own = 0;
    for (int i = 0; i < es_claims_count(cl); i++) {
      if (es_claims_is_own(cl, i)) { /* not a statement of the paper: not counted */
        own++;
        continue;
      }
      cnt[es_claims_verdict(cl, i)]++;
      n++;
    }
    fprintf(stderr, "[%s] %d claims: %d reproduced, %d differ, %d not checkable", es_cli_name(prog), n, cnt[0],
            cnt[1], cnt[2]);
    if (cnt[3]) fprintf(stderr, ", %d refused (premise)", cnt[3]);
    if (own) fprintf(stderr, "; %d own checks not counted", own);
    fputc('\n', stderr);
  }
  es_claims_free(cl);
  return s == ES_OK ? 0 : es_cli_fail(prog, &err);
}

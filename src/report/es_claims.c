/* es_claims: parser and evaluator of the claims ledger (see es_claims.h). */
#include "es_claims.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "es_gamma.h"
#include "es_atomic.h"
#include "es_h5.h"
#include "es_text.h"

#define CL_MAX_DEPTH 64
#define CL_REASON 768

typedef struct {
  char *alias, *schema, *path;
  es_h5 *h;
  char *refusal; /* "program: message" when the file is a refusal record */
  int used; /* touched by the claim being evaluated */
} cl_file;

typedef struct {
  char *name, *expr;
  int busy; /* recursion guard */
} cl_def;

typedef struct {
  char *name, *expr, *fmt;
  const char *src;
  int line;
  char *text, *tex; /* formatted after evaluation */
} cl_number;

typedef struct {
  char *id, *claim, *paper, *criterion, *value, *format, *geometry, *note;
  char *finding; /* the finding the claim belongs to (variants share one) */
  char *require, *require_note; /* a condition every element of which must hold for
                                 * "reproduced" (e.g. every run locks into the
                                 * paper's state), and what it says */
  char *kind; /* "own": checks our own results, not a statement of the paper */
  const char *src;
  int line;
  double *v;
  size_t n;
  es_verdict verdict;
  char reason[CL_REASON];
  char *files_used;
} cl_claim;

struct es_claims {
  cl_file *files;
  int nfiles;
  cl_def *defs;
  int ndefs;
  cl_number *numbers;
  int nnumbers;
  cl_claim *claims;
  int nclaims;
  char **srcs; /* ledger file names */
  int nsrcs;
  char *data_dir;
  char refused[CL_REASON]; /* set when an evaluation touched a refusal record */
};

/* ---- small helpers ----------------------------------------------------------- */

static char *dupstr(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

/* Grows *arr (of *n elements of size sz) by one zeroed element. */
static void *grow(void **arr, int *n, size_t sz) {
  void *p = realloc(*arr, sz * (size_t)(*n + 1));
  if (!p) return NULL;
  *arr = p;
  void *e = (char *)p + sz * (size_t)*n;
  memset(e, 0, sz);
  (*n)++;
  return e;
}

/* Prepends context to the message already in err (es_err_set would read and
 * write err->msg at once). */
static es_status prefix_err(es_err *err, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static es_status prefix_err(es_err *err, const char *fmt, ...) {
  char pre[1024], old[ES_ERR_LEN];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(pre, sizeof pre, fmt, ap);
  va_end(ap);
  snprintf(old, sizeof old, "%s", err->msg);
  es_status st = err->status != ES_OK ? err->status : ES_EINVAL;
  return es_err_set(err, st, "es_claims", "%s%s", pre, old);
}

/* ---- values --------------------------------------------------------------------- */

typedef struct {
  double *v;
  size_t n, rows, cols; /* rank 2: rows x cols; rank 1: rows = n, cols = 1 */
  int rank;
} val;

typedef struct {
  es_claims *c;
  const char *s, *p; /* whole expression and cursor */
  es_err *err;
  int depth;
} px;

static int fail(px *x, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int fail(px *x, const char *fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (x->err->status != ES_OK) return 0; /* keep the innermost message */
  es_err_set(x->err, ES_EINVAL, "es_claims", "%s (in '%s' at offset %d)", msg, x->s,
             (int)(x->p - x->s));
  return 0;
}

static void val_free(val *a) {
  free(a->v);
  a->v = NULL;
  a->n = a->rows = a->cols = 0;
  a->rank = 1;
}

static int val_make(px *x, val *a, size_t n) {
  a->v = malloc(sizeof(double) * (n ? n : 1));
  if (!a->v) {
    es_err_set(x->err, ES_ENOMEM, "es_claims", "out of memory");
    return 0;
  }
  a->n = a->rows = n;
  a->cols = 1;
  a->rank = 1;
  return 1;
}

static int val_scalar(px *x, val *a, double d) {
  if (!val_make(x, a, 1)) return 0;
  a->v[0] = d;
  return 1;
}

/* ---- files --------------------------------------------------------------------- */

static cl_file *find_file(es_claims *c, const char *alias) {
  for (int i = 0; i < c->nfiles; i++)
    if (!strcmp(c->files[i].alias, alias)) return &c->files[i];
  return NULL;
}

/* "bin/program: message" of a refusal record into *out, NULL if path is not
 * one. Fails on a file that cannot be read (a FIFO, a device). */
static es_status read_refusal(const char *path, char **out, es_err *err) {
  *out = NULL;
  FILE *in;
  if (es_atomic_input(path, "data file", 0, 0, &in, err) != ES_OK) return err->status;
  char line[1024], prog[128] = "a stage", msg[900] = "";
  int is = fgets(line, sizeof line, in) && !strncmp(line, ES_CLAIMS_REFUSAL_MAGIC,
                                                    strlen(ES_CLAIMS_REFUSAL_MAGIC));
  while (is && fgets(line, sizeof line, in)) {
    line[strcspn(line, "\n")] = 0;
    if (!strncmp(line, "program = ", 10)) snprintf(prog, sizeof prog, "bin/%.100s", line + 10);
    else if (!strncmp(line, "message = ", 10)) snprintf(msg, sizeof msg, "%.899s", line + 10);
  }
  fclose(in);
  if (!is) return ES_OK;
  char buf[1100];
  snprintf(buf, sizeof buf, "%s: %s", prog, msg);
  *out = dupstr(buf);
  return *out ? ES_OK : es_err_set(err, ES_ENOMEM, "es_claims", "out of memory");
}

static int open_file(px *x, cl_file *f) {
  f->used = 1;
  if (f->h) return 1;
  const char *dir = x->c->data_dir ? x->c->data_dir : "data";
  size_t len = strlen(dir) + strlen(f->path) + 2;
  char *full = malloc(len);
  if (!full) return fail(x, "out of memory");
  snprintf(full, len, "%s/%s", dir, f->path);
  if (access(full, R_OK) != 0) {
    fail(x, "data file '%s' (alias %s) is missing: run `make claims`", full, f->alias);
    free(full);
    return 0;
  }
  if (!f->refusal && read_refusal(full, &f->refusal, x->err) != ES_OK) {
    free(full);
    es_err_chain(x->err, "es_claims");
    return 0;
  }
  if (f->refusal) {
    free(full);
    if (!x->c->refused[0])
      snprintf(x->c->refused, sizeof x->c->refused, "refused (premise) by %s", f->refusal);
    return fail(x, "data file '%s' is a refusal record", f->path);
  }
  es_status s = es_h5_open(&f->h, full, f->schema, x->err);
  free(full);
  if (s != ES_OK) {
    es_err_chain(x->err, "es_claims");
    return 0;
  }
  return 1;
}

/* ---- the expression parser and evaluator ---------------------------------------- */

static int parse_expr(px *x, val *out);

static void skip(px *x) {
  while (isspace((unsigned char)*x->p)) x->p++;
}

static int is_ident0(int ch) { return isalpha(ch) || ch == '_'; }
static int is_ident(int ch) { return isalnum(ch) || ch == '_'; }
static int is_path(int ch) { return isalnum(ch) || ch == '_' || ch == '/' || ch == '.'; }

/* Broadcasting binary operation; the result replaces a. */
static int binop(px *x, val *a, val *b, int op) {
  if (a->n != 1 && b->n != 1 && a->n != b->n)
    return fail(x, "operands of '%c' have %zu and %zu elements", op, a->n, b->n);
  val r;
  const val *shape = a->n == 1 ? b : a;
  if (!val_make(x, &r, shape->n)) return 0;
  r.rows = shape->rows;
  r.cols = shape->cols;
  r.rank = shape->rank;
  for (size_t i = 0; i < r.n; i++) {
    double u = a->v[a->n == 1 ? 0 : i], w = b->v[b->n == 1 ? 0 : i], z = 0;
    switch (op) {
      case '+': z = u + w; break;
      case '-': z = u - w; break;
      case '*': z = u * w; break;
      case '/': z = u / w; break;
      case '^': z = pow(u, w); break;
      case '<': z = u < w; break;
      case 'l': z = u <= w; break;
      case '>': z = u > w; break;
      case 'g': z = u >= w; break;
      case '=': z = u == w; break;
      case '!': z = u != w; break;
      case '&': z = (u != 0) && (w != 0); break;
      case '|': z = (u != 0) || (w != 0); break;
      case 'm': z = u < w ? u : w; break;
      case 'M': z = u > w ? u : w; break;
      default: break;
    }
    r.v[i] = z;
  }
  val_free(a);
  *a = r;
  return 1;
}

static int cmp_median(const void *a, const void *b) {
  double u = *(const double *)a, w = *(const double *)b;
  return (u > w) - (u < w);
}

/* Share of the power of a periodic sample (one period, uniform) in the first
 * harmonic, mean excluded. */
static double sinefrac(const double *v, size_t n) {
  double p1 = 0, tot = 0;
  for (size_t m = 1; m <= n / 2; m++) {
    double re = 0, im = 0;
    for (size_t k = 0; k < n; k++) {
      double a = 2 * M_PI * (double)((m * k) % n) / (double)n;
      re += v[k] * cos(a);
      im -= v[k] * sin(a);
    }
    double pw = re * re + im * im;
    if (m == 1) p1 = pw;
    tot += pw;
  }
  return tot > 0 ? p1 / tot : NAN;
}

static int need2d(px *x, const char *fn, const val *a) {
  if (a->rank != 2) return fail(x, "%s() needs a 2-D dataset", fn);
  return 1;
}

/* Function call: args already evaluated. The result goes to out. */
static int call(px *x, const char *fn, val *args, int na, val *out) {
  static const char *const reducers[] = {"min", "max",  "sum", "mean", "median", "count",
                                         "len", "first", "last", "all", "any", NULL};
  static const char *const unary[] = {"abs", "log", "log10", "exp", "sqrt", "sin",
                                      "cos", "tan", "wrap",  "not", NULL};
#define NARGS(k)                                                                   \
  do {                                                                             \
    if (na != (k)) return fail(x, "%s() takes %d argument%s, got %d", fn, (k),      \
                               (k) == 1 ? "" : "s", na);                           \
  } while (0)
  for (int r = 0; reducers[r]; r++) {
    if (strcmp(fn, reducers[r])) continue;
    NARGS(1);
    const val *a = &args[0];
    int empty_is_empty = !strcmp(fn, "min") || !strcmp(fn, "max") || !strcmp(fn, "mean") ||
                         !strcmp(fn, "median") || !strcmp(fn, "first") ||
                         !strcmp(fn, "last") || !strcmp(fn, "all");
    if (a->n == 0 && empty_is_empty) return val_make(x, out, 0);
    double z = 0;
    if (!strcmp(fn, "min") || !strcmp(fn, "max")) {
      z = a->v[0];
      for (size_t i = 1; i < a->n; i++) {
        if (isnan(a->v[i]) || isnan(z)) z = NAN;
        else if (fn[1] == 'i' ? a->v[i] < z : a->v[i] > z) z = a->v[i];
      }
    } else if (!strcmp(fn, "sum") || !strcmp(fn, "mean")) {
      for (size_t i = 0; i < a->n; i++) z += a->v[i];
      if (fn[0] == 'm') z /= (double)a->n;
    } else if (!strcmp(fn, "median")) {
      double *t = malloc(sizeof(double) * a->n);
      if (!t) return fail(x, "out of memory");
      memcpy(t, a->v, sizeof(double) * a->n);
      qsort(t, a->n, sizeof(double), cmp_median);
      z = a->n % 2 ? t[a->n / 2] : 0.5 * (t[a->n / 2 - 1] + t[a->n / 2]);
      free(t);
    } else if (!strcmp(fn, "count")) {
      for (size_t i = 0; i < a->n; i++) z += a->v[i] != 0;
    } else if (!strcmp(fn, "len")) {
      z = (double)a->n;
    } else if (!strcmp(fn, "first")) {
      z = a->v[0];
    } else if (!strcmp(fn, "last")) {
      z = a->v[a->n - 1];
    } else if (!strcmp(fn, "all")) {
      z = 1;
      for (size_t i = 0; i < a->n; i++) z = z && a->v[i] != 0;
    } else {
      for (size_t i = 0; i < a->n; i++) z = z || a->v[i] != 0;
    }
    return val_scalar(x, out, z);
  }
  for (int u = 0; unary[u]; u++) {
    if (strcmp(fn, unary[u])) continue;
    NARGS(1);
    *out = args[0];
    args[0].v = NULL; /* taken over */
    for (size_t i = 0; i < out->n; i++) {
      double a = out->v[i], z = a;
      switch (u) {
        case 0: z = fabs(a); break;
        case 1: z = log(a); break;
        case 2: z = log10(a); break;
        case 3: z = exp(a); break;
        case 4: z = sqrt(a); break;
        case 5: z = sin(a); break;
        case 6: z = cos(a); break;
        case 7: z = tan(a); break;
        case 8: z = es_phase_wrap(a); break;
        default: z = a == 0; break;
      }
      out->v[i] = z;
    }
    return 1;
  }
  static const struct {
    const char *name;
    int op;
  } bins[] = {{"and", '&'}, {"or", '|'}, {"fmin", 'm'}, {"fmax", 'M'}, {NULL, 0}};
  for (int b = 0; bins[b].name; b++) {
    if (strcmp(fn, bins[b].name)) continue;
    NARGS(2);
    if (!binop(x, &args[0], &args[1], bins[b].op)) return 0;
    *out = args[0];
    args[0].v = NULL;
    return 1;
  }
  if (!strcmp(fn, "at")) {
    NARGS(2);
    if (args[1].n != 1) return fail(x, "at(): the index must be a scalar");
    double fi = args[1].v[0];
    if (fi < 0 || fi >= (double)args[0].n || fi != floor(fi))
      return fail(x, "at(): index %g outside 0..%zu", fi, args[0].n ? args[0].n - 1 : 0);
    return val_scalar(x, out, args[0].v[(size_t)fi]);
  }
  if (!strcmp(fn, "where")) {
    NARGS(2);
    if (args[0].n != args[1].n)
      return fail(x, "where(): %zu values but a mask of %zu", args[0].n, args[1].n);
    if (!val_make(x, out, args[0].n)) return 0;
    size_t k = 0;
    for (size_t i = 0; i < args[0].n; i++)
      if (args[1].v[i] != 0) out->v[k++] = args[0].v[i];
    out->n = out->rows = k;
    return 1;
  }
  if (!strcmp(fn, "cat")) {
    size_t tot = 0;
    for (int i = 0; i < na; i++) tot += args[i].n;
    if (!val_make(x, out, tot)) return 0;
    size_t k = 0;
    for (int i = 0; i < na; i++)
      for (size_t j = 0; j < args[i].n; j++) out->v[k++] = args[i].v[j];
    return 1;
  }
  if (!strcmp(fn, "seq")) {
    NARGS(1);
    if (args[0].n != 1 || args[0].v[0] < 0 || args[0].v[0] > 1e8)
      return fail(x, "seq(n): n must be a scalar in 0..1e8");
    size_t m = (size_t)args[0].v[0];
    if (!val_make(x, out, m)) return 0;
    for (size_t i = 0; i < m; i++) out->v[i] = (double)i;
    return 1;
  }
  if (!strcmp(fn, "periodic")) {
    NARGS(1);
    if (args[0].rank != 1 || args[0].n < 2) return fail(x, "periodic() needs a 1-D series");
    *out = args[0];
    args[0].v = NULL;
    out->n = out->rows = out->n - 1;
    return 1;
  }
  if (!strcmp(fn, "sinefrac")) {
    NARGS(1);
    if (args[0].n < 4) return fail(x, "sinefrac() needs at least 4 samples");
    return val_scalar(x, out, sinefrac(args[0].v, args[0].n));
  }
  if (!strcmp(fn, "square") || !strcmp(fn, "transpose")) {
    NARGS(1);
    const val *a = &args[0];
    if (!need2d(x, fn, a)) return 0;
    size_t r = a->rows, c = a->cols;
    if (fn[0] == 's') r = c = r < c ? r : c;
    if (!val_make(x, out, r * c)) return 0;
    out->rank = 2;
    if (fn[0] == 's') {
      out->rows = out->cols = r;
      for (size_t i = 0; i < r; i++)
        for (size_t j = 0; j < r; j++) out->v[i * r + j] = a->v[i * a->cols + j];
    } else {
      out->rows = c;
      out->cols = r;
      for (size_t i = 0; i < r; i++)
        for (size_t j = 0; j < c; j++) out->v[j * r + i] = a->v[i * c + j];
    }
    return 1;
  }
  if (!strcmp(fn, "edge") || !strcmp(fn, "near")) {
    int is_near = fn[0] == 'n';
    NARGS(is_near ? 3 : 1);
    const val *a = &args[0];
    if (!need2d(x, fn, a)) return 0;
    double target = 0;
    long rad = 1;
    if (is_near) {
      if (args[1].n != 1 || args[2].n != 1 || args[2].v[0] < 0)
        return fail(x, "near(m, value, r): value and r must be scalars, r >= 0");
      target = args[1].v[0];
      rad = (long)args[2].v[0];
    }
    if (!val_make(x, out, a->n)) return 0;
    out->rank = 2;
    out->rows = a->rows;
    out->cols = a->cols;
    long R = (long)a->rows, C = (long)a->cols;
    for (long i = 0; i < R; i++)
      for (long j = 0; j < C; j++) {
        double self = a->v[i * C + j];
        int hit = 0;
        for (long di = -rad; di <= rad && !hit; di++)
          for (long dj = -rad; dj <= rad && !hit; dj++) {
            long p = i + di, q = j + dj;
            if (p < 0 || q < 0 || p >= R || q >= C) continue;
            if (!is_near && labs(di) + labs(dj) != 1) continue; /* 4-neighbours */
            double o = a->v[p * C + q];
            hit = is_near ? o == target : o != self;
          }
        out->v[i * C + j] = hit;
      }
    return 1;
  }
  return fail(x, "unknown function '%s'", fn);
#undef NARGS
}

static cl_def *find_def(es_claims *c, const char *name) {
  for (int i = 0; i < c->ndefs; i++)
    if (!strcmp(c->defs[i].name, name)) return &c->defs[i];
  return NULL;
}

static int eval_string(px *outer, const char *expr, val *out);

static int parse_primary(px *x, val *out) {
  skip(x);
  const char *p = x->p;
  if (*p == '(') {
    x->p++;
    if (!parse_expr(x, out)) return 0;
    skip(x);
    if (*x->p != ')') {
      val_free(out);
      return fail(x, "expected ')'");
    }
    x->p++;
    return 1;
  }
  if (isdigit((unsigned char)*p) || (*p == '.' && isdigit((unsigned char)p[1]))) {
    char *end;
    double d = strtod(p, &end);
    x->p = end;
    return val_scalar(x, out, d);
  }
  if (!is_ident0((unsigned char)*p)) return fail(x, "expected a number, name or '('");
  char name[128];
  size_t k = 0;
  while (is_ident((unsigned char)*x->p) && k + 1 < sizeof name) name[k++] = *x->p++;
  name[k] = 0;
  if (*x->p == '@' || *x->p == ':') {
    int attr = *x->p == '@';
    x->p++;
    char path[256];
    k = 0;
    while (is_path((unsigned char)*x->p) && k + 1 < sizeof path) path[k++] = *x->p++;
    path[k] = 0;
    if (!k) return fail(x, "expected an %s after '%s%c'", attr ? "attribute" : "dataset path",
                        name, attr ? '@' : ':');
    cl_file *f = find_file(x->c, name);
    if (!f) return fail(x, "unknown file alias '%s' (declare it with `file %s = ...`)", name, name);
    if (!open_file(x, f)) return 0;
    if (attr) {
      double d;
      if (es_h5_read_attr_path(f->h, path, &d, x->err) != ES_OK) {
        es_err_chain(x->err, "es_claims");
        return 0;
      }
      return val_scalar(x, out, d);
    }
    if (path[0] != '/') return fail(x, "dataset path '%s' must start with '/'", path);
    size_t dims[2];
    int rank = 1;
    double *data = NULL;
    if (es_h5_read_double(f->h, path, &data, dims, &rank, x->err) != ES_OK) {
      es_err_chain(x->err, "es_claims");
      return 0;
    }
    out->v = data;
    out->rank = rank;
    out->rows = dims[0];
    out->cols = rank > 1 ? dims[1] : 1;
    out->n = out->rows * out->cols;
    return 1;
  }
  skip(x);
  if (*x->p == '(') {
    x->p++;
    val args[64];
    int na = 0, ok = 1;
    skip(x);
    if (*x->p == ')') {
      x->p++;
    } else {
      for (;;) {
        if (na == 64) {
          ok = fail(x, "%s(): too many arguments", name);
          break;
        }
        if (!parse_expr(x, &args[na])) {
          ok = 0;
          break;
        }
        na++;
        skip(x);
        if (*x->p == ',') {
          x->p++;
          continue;
        }
        if (*x->p == ')') {
          x->p++;
          break;
        }
        ok = fail(x, "expected ',' or ')' in the arguments of %s()", name);
        break;
      }
    }
    if (ok) ok = call(x, name, args, na, out);
    for (int i = 0; i < na; i++) val_free(&args[i]);
    return ok;
  }
  if (!strcmp(name, "pi")) return val_scalar(x, out, M_PI);
  if (!strcmp(name, "inf")) return val_scalar(x, out, INFINITY);
  cl_def *d = find_def(x->c, name);
  if (!d) return fail(x, "unknown name '%s'", name);
  if (d->busy) return fail(x, "def '%s' refers to itself", name);
  d->busy = 1;
  int ok = eval_string(x, d->expr, out);
  d->busy = 0;
  return ok;
}

/* The binary operators, tightest last. Precedence climbing (parse_binary)
 * replaces one function a level: a level is a row here. Comparisons do not
 * chain (a < b < c is refused, not read as (a < b) < c); '^' is right
 * associative and binds tighter than unary minus (-2^2 = -4, 2^-1 = 0.5). */
enum { CL_LEFT, CL_RIGHT, CL_NONASSOC };
#define CL_PREC_POW 4
static const struct {
  const char *tok; /* longest tokens first within a shared prefix */
  int op;          /* code for binop() */
  int prec, assoc;
} cl_ops[] = {
    {"<=", 'l', 1, CL_NONASSOC}, {">=", 'g', 1, CL_NONASSOC}, {"==", '=', 1, CL_NONASSOC},
    {"!=", '!', 1, CL_NONASSOC}, {"<", '<', 1, CL_NONASSOC},  {">", '>', 1, CL_NONASSOC},
    {"+", '+', 2, CL_LEFT},      {"-", '-', 2, CL_LEFT},      {"*", '*', 3, CL_LEFT},
    {"/", '/', 3, CL_LEFT},      {"^", '^', CL_PREC_POW, CL_RIGHT},
};

/* The operator at the cursor (not consumed), or -1. */
static int peek_op(px *x) {
  skip(x);
  for (int i = 0; i < (int)(sizeof cl_ops / sizeof cl_ops[0]); i++)
    if (!strncmp(x->p, cl_ops[i].tok, strlen(cl_ops[i].tok))) return i;
  return -1;
}

static int parse_binary(px *x, val *out, int min_prec);

/* Unary minus and plus: the operand binds everything tighter than unary
 * ('^' only). */
static int parse_unary(px *x, val *out) {
  skip(x);
  if (*x->p == '-' || *x->p == '+') {
    int neg = *x->p == '-';
    x->p++;
    if (++x->depth > CL_MAX_DEPTH) return fail(x, "expression nested too deeply");
    int ok = parse_binary(x, out, CL_PREC_POW);
    x->depth--;
    if (ok && neg)
      for (size_t i = 0; i < out->n; i++) out->v[i] = -out->v[i];
    return ok;
  }
  return parse_primary(x, out);
}

/* An operand followed by operators of precedence >= min_prec. */
static int parse_binary(px *x, val *out, int min_prec) {
  if (!parse_unary(x, out)) return 0;
  int max_prec = CL_PREC_POW; /* lowered after a non-associative operator */
  for (;;) {
    int i = peek_op(x);
    if (i < 0 || cl_ops[i].prec < min_prec) return 1;
    if (cl_ops[i].prec > max_prec) {
      val_free(out);
      return fail(x, "comparisons do not chain: write and(a < b, b < c)");
    }
    x->p += strlen(cl_ops[i].tok);
    val b;
    int next = cl_ops[i].assoc == CL_RIGHT ? cl_ops[i].prec : cl_ops[i].prec + 1;
    if (!parse_binary(x, &b, next)) {
      val_free(out);
      return 0;
    }
    int ok = binop(x, out, &b, cl_ops[i].op);
    val_free(&b);
    if (!ok) {
      val_free(out);
      return 0;
    }
    if (cl_ops[i].assoc == CL_NONASSOC) max_prec = cl_ops[i].prec - 1;
  }
}

static int parse_expr(px *x, val *out) {
  if (++x->depth > CL_MAX_DEPTH) return fail(x, "expression nested too deeply");
  int ok = parse_binary(x, out, 1);
  x->depth--;
  return ok;
}

/* Evaluates a complete expression string (a def's body or a claim's value). */
static int eval_string(px *outer, const char *expr, val *out) {
  px x = {outer->c, expr, expr, outer->err, outer->depth};
  if (x.depth > CL_MAX_DEPTH) return fail(&x, "defs nested too deeply");
  if (!parse_expr(&x, out)) return 0;
  skip(&x);
  if (*x.p) {
    val_free(out);
    return fail(&x, "unexpected '%s'", x.p);
  }
  return 1;
}

/* ---- criteria ------------------------------------------------------------------ */

static void fmtg(char *b, size_t n, double d) { snprintf(b, n, "%.4g", d); }

es_status es_claims_judge(const char *criterion, const double *v, size_t n, es_verdict *verdict,
                          char *reason, size_t rlen, es_err *err) {
  char kind[32] = "";
  double a[3] = {NAN, NAN, NAN};
  int got = sscanf(criterion, "%31s %lf %lf %lf", kind, &a[0], &a[1], &a[2]);
  char tmp[CL_REASON] = "";
  static const struct {
    const char *name;
    int nargs;
  } kinds[] = {{"approx", 2}, {"rel", 2},    {"between", 2},   {"lt", 1},
               {"le", 1},     {"gt", 1},     {"ge", 1},        {"inphase", 0},
               {"antiphase", 0}, {"decades", 3}, {"true", 0}, {"none", -1}, {NULL, 0}};
  int k = 0;
  while (kinds[k].name && strcmp(kinds[k].name, kind)) k++;
  if (got < 1 || !kinds[k].name)
    return es_err_set(err, ES_EINVAL, "es_claims_judge", "criterion '%s': unknown kind '%s'",
                      criterion, kind);
  if (kinds[k].nargs >= 0 && got - 1 != kinds[k].nargs)
    return es_err_set(err, ES_EINVAL, "es_claims_judge",
                      "criterion '%s': '%s' takes %d number%s", criterion, kind,
                      kinds[k].nargs, kinds[k].nargs == 1 ? "" : "s");
  if (!strcmp(kind, "none")) {
    const char *r = criterion + 4;
    while (isspace((unsigned char)*r)) r++;
    *verdict = ES_VERDICT_NOT_CHECKABLE;
    if (reason) snprintf(reason, rlen, "%s", r);
    return ES_OK;
  }
  if (n == 0) {
    *verdict = ES_VERDICT_NOT_CHECKABLE;
    if (reason) snprintf(reason, rlen, "nothing to test: the selection is empty");
    return ES_OK;
  }
  size_t bad = 0;
  double worst = 0, lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < n; i++) {
    double x = v[i], dev = 0;
    int ok = 0;
    if (x < lo) lo = x;
    if (x > hi) hi = x;
    switch (k) {
      case 0: dev = fabs(x - a[0]); ok = dev <= a[1]; break;
      case 1: dev = fabs(x / a[0] - 1); ok = dev <= a[1]; break;
      case 2: ok = x >= a[0] && x <= a[1]; break;
      case 3: ok = x < a[0]; break;
      case 4: ok = x <= a[0]; break;
      case 5: ok = x > a[0]; break;
      case 6: ok = x >= a[0]; break;
      case 7: dev = fabs(es_phase_wrap(x)); ok = dev < 0.1; break;
      case 8: dev = fabs(M_PI - fabs(es_phase_wrap(x))); ok = dev < 0.1; break;
      case 9: ok = x >= a[0] * pow(10, -a[2]) && x <= a[1] * pow(10, a[2]); break;
      default: ok = x != 0; break;
    }
    if (isnan(x)) ok = 0, dev = INFINITY;
    if (!ok) bad++;
    if (dev > worst || isnan(dev)) worst = dev;
  }
  *verdict = bad ? ES_VERDICT_DIFFERS : ES_VERDICT_REPRODUCED;
  char s1[32], s2[32], s3[32], s4[32];
  fmtg(s1, sizeof s1, worst);
  fmtg(s2, sizeof s2, a[1]);
  fmtg(s3, sizeof s3, lo);
  fmtg(s4, sizeof s4, hi);
  const char *which = n > 1 ? "max " : "";
  char cnt[64] = "";
  if (n > 1 && bad) snprintf(cnt, sizeof cnt, " (%zu of %zu values)", bad, n);
  switch (k) {
    case 0: snprintf(tmp, sizeof tmp, "%s|ours - paper| = %s %s %s%s", which, s1,
                     bad ? ">" : "<=", s2, cnt); break;
    case 1: snprintf(tmp, sizeof tmp, "%s|ours/paper - 1| = %s %s %s%s", which, s1,
                     bad ? ">" : "<=", s2, cnt); break;
    case 7: case 8:
      snprintf(tmp, sizeof tmp, "%sdistance to %s = %s %s 0.1%s", which, k == 7 ? "0" : "pi", s1,
               bad ? ">=" : "<", cnt); break;
    case 9: {
      char b1[32], b2[32];
      fmtg(b1, sizeof b1, a[0] * pow(10, -a[2]));
      fmtg(b2, sizeof b2, a[1] * pow(10, a[2]));
      double f = hi > a[1] ? hi / a[1] : lo < a[0] ? a[0] / lo : 1;
      char fs[32];
      fmtg(fs, sizeof fs, f);
      if (bad)
        snprintf(tmp, sizeof tmp, "ours spans %s to %s: %zu of %zu values outside %s to %s "
                 "(the paper's range ± %g decade), up to ×%s %s it", s3, s4, bad, n, b1, b2,
                 a[2], fs, hi > a[1] ? "above" : "below");
      else
        snprintf(tmp, sizeof tmp, "ours spans %s to %s, within %s to %s", s3, s4, b1, b2);
      break;
    }
    default:
      if (bad) snprintf(tmp, sizeof tmp, "%s%s", n > 1 ? "fails for" : "criterion not met",
                        n > 1 ? cnt : "");
      break;
  }
  if (reason) snprintf(reason, rlen, "%s", tmp);
  return ES_OK;
}

/* ---- formatting ----------------------------------------------------------------- */

/* Splits FMT into prefix, one conversion (e.g. "%.4g") and suffix. */
static int split_fmt(const char *fmt, char *pre, char *conv, char *suf, size_t len) {
  const char *p = fmt;
  size_t k = 0;
  while (*p && !(p[0] == '%' && p[1] != '%')) {
    if (k + 1 < len) pre[k++] = *p;
    p += (p[0] == '%' && p[1] == '%') ? 2 : 1;
  }
  pre[k] = 0;
  if (!*p) return 0;
  k = 0;
  conv[k++] = *p++;
  while (*p && strchr("-+ #0123456789.", *p) && k + 2 < len) conv[k++] = *p++;
  if (!*p || !strchr("eEfgG", *p)) return 0;
  conv[k++] = *p++;
  conv[k] = 0;
  k = 0;
  while (*p) {
    if (k + 1 < len) suf[k++] = *p;
    p += (p[0] == '%' && p[1] == '%') ? 2 : 1;
  }
  suf[k] = 0;
  return 1;
}

/* The characters TeX gives a meaning in text, and what typesets each. */
static const char tex_specials[] = "\\{}$&%#_^~|<>";
static const char *const tex_of_special[] = {
    "\\textbackslash{}", "\\{", "\\}", "\\$", "\\&", "\\%", "\\#", "\\_", "\\^{}",
    "\\ensuremath{\\sim}", "\\textbar{}", "\\textless{}", "\\textgreater{}"};
_Static_assert(sizeof tex_of_special / sizeof tex_of_special[0] == sizeof tex_specials - 1,
               "one TeX text per special character");

/* TeX escapes of text (Unicode passes through: the report declares it).
 * The ledger's plain-text notation is typeset: "~" (within a factor, as in
 * "τ_sync ~ 1/ΔΓ") as \sim, not an accent, and "_" after a non-ASCII letter
 * followed by letters or digits ("ΔΓ_A", "τ_sync") as a subscript. Other "_"
 * (names of datasets and attributes: T_over_T0) stay literal. */
static void tex_escape(const char *s, char *out, size_t len) {
  size_t k = 0;
  const char *s0 = s;
  for (; *s && k + 20 < len; s++) {
    if (*s == '_' && s > s0 && (unsigned char)s[-1] >= 0x80 && isalnum((unsigned char)s[1])) {
      size_t run = 1;
      while (isalnum((unsigned char)s[run + 1])) run++;
      if (k + 20 + run >= len) break;
      k += (size_t)snprintf(out + k, len - k, "\\textsubscript{%.*s}", (int)run, s + 1);
      s += run;
      continue;
    }
    const char *hit = strchr(tex_specials, *s);
    const char *r = hit ? tex_of_special[hit - tex_specials] : NULL;
    if (r) {
      size_t rl = strlen(r);
      memcpy(out + k, r, rl);
      k += rl;
    } else {
      out[k++] = *s;
    }
  }
  out[k] = 0;
}

void es_claims_tex_escape(const char *s, char *out, size_t len) { tex_escape(s, out, len); }

static void fmt_one(const char *conv, double d, int tex, char *buf, size_t len) {
  if (isnan(d)) {
    snprintf(buf, len, "%s", tex ? "NaN" : "nan");
    return;
  }
  if (isinf(d)) {
    snprintf(buf, len, "%s%s", d < 0 ? "-" : "", tex ? "\\ensuremath{\\infty}" : "inf");
    return;
  }
  char t[64];
  snprintf(t, sizeof t, conv, d);
  /* "-0.000": a rounding-level negative shows without its sign */
  if (t[0] == '-' && !strpbrk(t, "123456789")) memmove(t, t + 1, strlen(t));
  if (!tex) {
    snprintf(buf, len, "%s", t);
    return;
  }
  char *e = strpbrk(t, "eE");
  /* \ensuremath: the macro works in text and inside $...$ alike */
  if (!e) {
    snprintf(buf, len, "\\ensuremath{%s}", t);
    return;
  }
  *e = 0;
  int ex = atoi(e + 1);
  if (!strcmp(t, "1")) snprintf(buf, len, "\\ensuremath{10^{%d}}", ex);
  else if (!strcmp(t, "-1")) snprintf(buf, len, "\\ensuremath{-10^{%d}}", ex);
  else snprintf(buf, len, "\\ensuremath{%s\\times10^{%d}}", t, ex);
}

void es_claims_format(const char *fmt, const double *v, size_t n, int tex, char *buf,
                      size_t len) {
  char pre[128], conv[32], suf[128], ptex[512], stex[512];
  if (!fmt || !*fmt || !split_fmt(fmt, pre, conv, suf, sizeof pre)) {
    pre[0] = suf[0] = 0;
    snprintf(conv, sizeof conv, "%%.4g");
  }
  if (tex) {
    tex_escape(pre, ptex, sizeof ptex);
    tex_escape(suf, stex, sizeof stex);
  } else {
    snprintf(ptex, sizeof ptex, "%s", pre);
    snprintf(stex, sizeof stex, "%s", suf);
  }
  if (n == 0) {
    snprintf(buf, len, "none");
    return;
  }
  char a[96], b[96];
  if (n > 4) {
    double lo = v[0], hi = v[0];
    for (size_t i = 1; i < n; i++) {
      if (v[i] < lo) lo = v[i];
      if (v[i] > hi) hi = v[i];
    }
    fmt_one(conv, lo, tex, a, sizeof a);
    fmt_one(conv, hi, tex, b, sizeof b);
    snprintf(buf, len, "%s%s to %s%s (%zu values)", ptex, a, b, stex, n);
    return;
  }
  size_t k = 0;
  buf[0] = 0;
  for (size_t i = 0; i < n && k < len; i++) {
    fmt_one(conv, v[i], tex, a, sizeof a);
    k += (size_t)snprintf(buf + k, len - k, "%s%s%s%s", i ? ", " : "", ptex, a, stex);
  }
}

/* ---- loading --------------------------------------------------------------------- */

static es_status lerr(es_err *err, const char *src, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static es_status lerr(es_err *err, const char *src, int line, const char *fmt, ...) {
  char msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return es_err_set(err, ES_EINVAL, "es_claims_load", "%s:%d: %s", src, line, msg);
}

static int valid_id(const char *s) {
  if (!*s) return 0;
  for (; *s; s++)
    if (!isalnum((unsigned char)*s) && *s != '-' && *s != '_' && *s != '.') return 0;
  return 1;
}

static es_status set_key(cl_claim *cl, const char *key, const char *value, const char *src,
                         int line, es_err *err) {
  static const char *const keys[] = {"claim", "paper", "criterion", "value",
                                     "format", "geometry", "note", "finding",
                                     "require", "require-note", "kind", NULL};
  char **slots[] = {&cl->claim, &cl->paper, &cl->criterion, &cl->value,
                    &cl->format, &cl->geometry, &cl->note, &cl->finding,
                    &cl->require, &cl->require_note, &cl->kind};
  for (int i = 0; keys[i]; i++) {
    if (strcmp(key, keys[i])) continue;
    if (*slots[i]) return lerr(err, src, line, "[%s]: '%s' given twice", cl->id, key);
    if (!(*slots[i] = dupstr(value))) return es_err_set(err, ES_ENOMEM, "es_claims_load", "oom");
    return ES_OK;
  }
  return lerr(err, src, line, "[%s]: unknown key '%s' (claim, paper, criterion, value, format, "
              "geometry, note, finding, require, require-note, kind)", cl->id, key);
}

static es_status check_claim(const cl_claim *cl, es_err *err) {
  if (!cl) return ES_OK;
  const char *miss = !cl->claim ? "claim" : !cl->paper ? "paper" : !cl->criterion ? "criterion" : NULL;
  if (miss) return lerr(err, cl->src, cl->line, "[%s]: no '%s'", cl->id, miss);
  if (!cl->value && strncmp(cl->criterion, "none", 4))
    return lerr(err, cl->src, cl->line, "[%s]: no 'value' (only criterion 'none' may omit it)",
                cl->id);
  if (cl->kind && strcmp(cl->kind, "own") && strcmp(cl->kind, "paper"))
    return lerr(err, cl->src, cl->line, "[%s]: kind '%s' is 'paper' or 'own'", cl->id, cl->kind);
  if (!cl->require != !cl->require_note)
    return lerr(err, cl->src, cl->line, "[%s]: 'require' and 'require-note' go together", cl->id);
  es_verdict v;
  char r[8];
  double one = 0;
  es_status s = es_claims_judge(cl->criterion, &one, 1, &v, r, sizeof r, err);
  if (s != ES_OK) return prefix_err(err, "%s:%d: [%s]: ", cl->src, cl->line, cl->id);
  return ES_OK;
}

static es_status load_one(es_claims *c, const char *src, es_err *err) {
  FILE *f; /* a regular file (not a FIFO) of at most 16 MiB */
  if (es_atomic_input(src, "ledger", 16 << 20, 0, &f, err) != ES_OK) return err->status;
  char line[4096];
  int ln = 0;
  cl_claim *cur = NULL;
  es_status s = ES_OK;
  while (s == ES_OK && fgets(line, sizeof line, f)) {
    ln++;
    if (!strchr(line, '\n') && !feof(f)) {
      s = lerr(err, src, ln, "line longer than %zu characters", sizeof line - 2);
      break;
    }
    char *t = es_text_trim(line);
    if (!*t || *t == '#') continue;
    if (*t == '[') {
      char *e = strchr(t, ']');
      if (!e || e[1]) {
        s = lerr(err, src, ln, "a claim header is '[ID]'");
        break;
      }
      *e = 0;
      char *id = es_text_trim(t + 1);
      if (!valid_id(id)) {
        s = lerr(err, src, ln, "claim id '%s': use letters, digits, '-', '_', '.'", id);
        break;
      }
      for (int i = 0; i < c->nclaims; i++)
        if (!strcmp(c->claims[i].id, id)) s = lerr(err, src, ln, "claim [%s] defined twice", id);
      if (s != ES_OK) break;
      s = check_claim(cur, err);
      if (s != ES_OK) break;
      cur = grow((void **)&c->claims, &c->nclaims, sizeof *c->claims);
      if (!cur || !(cur->id = dupstr(id))) {
        s = es_err_set(err, ES_ENOMEM, "es_claims_load", "out of memory");
        break;
      }
      cur->src = src;
      cur->line = ln;
      continue;
    }
    char *eq = strchr(t, '=');
    if (!eq) {
      s = lerr(err, src, ln, "expected 'key = value', '[ID]', 'file', 'def' or 'number'");
      break;
    }
    *eq = 0;
    char *key = es_text_trim(t), *value = es_text_trim(eq + 1);
    char word[32] = "", name[128] = "";
    int nw = sscanf(key, "%31s %127s", word, name);
    if (nw == 2 && (!strcmp(word, "file") || !strcmp(word, "def") || !strcmp(word, "number"))) {
      if (cur) {
        s = lerr(err, src, ln, "'%s' must come before the first claim", word);
        break;
      }
      if (!strcmp(word, "file")) {
        char schema[64], path[1024];
        if (sscanf(value, "%63s %1023s", schema, path) != 2) {
          s = lerr(err, src, ln, "file %s = SCHEMA PATH", name);
          break;
        }
        if (find_file(c, name)) {
          s = lerr(err, src, ln, "file alias '%s' declared twice", name);
          break;
        }
        cl_file *fl = grow((void **)&c->files, &c->nfiles, sizeof *c->files);
        if (!fl || !(fl->alias = dupstr(name)) || !(fl->schema = dupstr(schema)) ||
            !(fl->path = dupstr(path)))
          s = es_err_set(err, ES_ENOMEM, "es_claims_load", "out of memory");
      } else if (!strcmp(word, "def")) {
        if (find_def(c, name)) {
          s = lerr(err, src, ln, "def '%s' declared twice", name);
          break;
        }
        cl_def *d = grow((void **)&c->defs, &c->ndefs, sizeof *c->defs);
        if (!d || !(d->name = dupstr(name)) || !(d->expr = dupstr(value)))
          s = es_err_set(err, ES_ENOMEM, "es_claims_load", "out of memory");
      } else {
        for (int i = 0; i < c->nnumbers; i++)
          if (!strcmp(c->numbers[i].name, name))
            s = lerr(err, src, ln, "number '%s' declared twice", name);
        if (s != ES_OK) break;
        if (!valid_id(name)) {
          s = lerr(err, src, ln, "number name '%s': use letters, digits, '-', '_', '.'", name);
          break;
        }
        cl_number *nb = grow((void **)&c->numbers, &c->nnumbers, sizeof *c->numbers);
        char *semi = strchr(value, ';');
        const char *fmt = "%.4g";
        if (semi) {
          *semi = 0;
          fmt = es_text_trim(semi + 1);
        }
        if (!nb || !(nb->name = dupstr(name)) || !(nb->expr = dupstr(es_text_trim(value))) ||
            !(nb->fmt = dupstr(fmt))) {
          s = es_err_set(err, ES_ENOMEM, "es_claims_load", "out of memory");
          break;
        }
        nb->src = src;
        nb->line = ln;
        char pre[128], conv[32], suf[128];
        if (!split_fmt(nb->fmt, pre, conv, suf, sizeof pre))
          s = lerr(err, src, ln, "number %s: format '%s' needs one of %%e %%f %%g", name, nb->fmt);
      }
      continue;
    }
    if (!cur) {
      s = lerr(err, src, ln, "'%s = ...' outside a claim (start one with [ID])", key);
      break;
    }
    s = set_key(cur, key, value, src, ln, err);
    if (s == ES_OK && !strcmp(key, "format")) {
      char pre[128], conv[32], suf[128];
      if (!split_fmt(value, pre, conv, suf, sizeof pre))
        s = lerr(err, src, ln, "[%s]: format '%s' needs one of %%e %%f %%g", cur->id, value);
    }
  }
  if (s == ES_OK) s = check_claim(cur, err);
  fclose(f);
  return s;
}

es_status es_claims_load(es_claims **out, const char *const *files, int nfiles, es_err *err) {
  *out = NULL;
  es_claims *c = calloc(1, sizeof *c);
  if (!c) return es_err_set(err, ES_ENOMEM, "es_claims_load", "out of memory");
  c->srcs = calloc((size_t)(nfiles > 0 ? nfiles : 1), sizeof *c->srcs);
  if (!c->srcs) {
    free(c);
    return es_err_set(err, ES_ENOMEM, "es_claims_load", "out of memory");
  }
  es_status s = ES_OK;
  for (int i = 0; s == ES_OK && i < nfiles; i++) {
    if (!(c->srcs[i] = dupstr(files[i]))) s = es_err_set(err, ES_ENOMEM, "es_claims_load", "oom");
    c->nsrcs = i + 1;
    if (s == ES_OK) s = load_one(c, c->srcs[i], err);
  }
  if (s != ES_OK) {
    es_claims_free(c);
    return s;
  }
  *out = c;
  return ES_OK;
}

/* ---- evaluation ------------------------------------------------------------------- */

static es_status eval_top(es_claims *c, const char *expr, val *out, es_err *err) {
  px x = {c, expr, expr, err, 0};
  es_err_clear(err);
  for (int i = 0; i < c->nfiles; i++) c->files[i].used = 0;
  return eval_string(&x, expr, out) ? ES_OK : (err->status != ES_OK ? err->status : ES_EINVAL);
}

static char *files_used(const es_claims *c) {
  size_t len = 1;
  for (int i = 0; i < c->nfiles; i++)
    if (c->files[i].used) len += strlen(c->files[i].path) + strlen(c->files[i].schema) + 8;
  char *s = malloc(len);
  if (!s) return NULL;
  size_t k = 0;
  s[0] = 0;
  for (int i = 0; i < c->nfiles; i++)
    if (c->files[i].used)
      k += (size_t)snprintf(s + k, len - k, "%s%s (%s)", k ? ", " : "", c->files[i].path,
                            c->files[i].schema);
  return s;
}

/* The claim's requirement: every element of its value must be true (nonzero)
 * for the verdict to stand. A reproduced claim whose requirement fails
 * differs; one whose requirement reads a refusal record is refused; an empty
 * requirement leaves nothing to check. The reason says how many elements
 * fail and what the requirement is. */
static es_status apply_require(es_claims *c, cl_claim *cl, es_err *err) {
  val r = {0};
  c->refused[0] = 0;
  es_status s = eval_top(c, cl->require, &r, err);
  if (s != ES_OK && c->refused[0]) {
    val_free(&r);
    cl->verdict = ES_VERDICT_REFUSED;
    snprintf(cl->reason, sizeof cl->reason, "%s", c->refused);
    es_err_clear(err);
    return ES_OK;
  }
  if (s != ES_OK) return prefix_err(err, "%s:%d: [%s] require: ", cl->src, cl->line, cl->id);
  size_t bad = 0;
  char which[96] = "";
  for (size_t i = 0; i < r.n; i++)
    if (!(r.v[i] != 0) || isnan(r.v[i])) {
      size_t k = strlen(which);
      if (k + 16 < sizeof which) snprintf(which + k, sizeof which - k, "%s#%zu", bad ? ", " : "", i + 1);
      else if (!strstr(which, "...")) snprintf(which + k, sizeof which - k, ", ...");
      bad++;
    }
  size_t n = r.n;
  val_free(&r);
  char tmp[CL_REASON];
  if (n == 0 && cl->verdict == ES_VERDICT_REPRODUCED) {
    cl->verdict = ES_VERDICT_NOT_CHECKABLE;
    snprintf(cl->reason, sizeof cl->reason, "nothing to test: the requirement (%s) is empty",
             cl->require_note);
  } else if (bad) {
    snprintf(tmp, sizeof tmp, "%s", cl->reason);
    if (cl->verdict == ES_VERDICT_REPRODUCED) tmp[0] = 0;
    cl->verdict = cl->verdict == ES_VERDICT_NOT_CHECKABLE ? cl->verdict : ES_VERDICT_DIFFERS;
    snprintf(cl->reason, sizeof cl->reason, "requirement not met for %zu of %zu (%s): %s%s%s", bad,
             n, which, cl->require_note, tmp[0] ? "; " : "", tmp);
  }
  return ES_OK;
}

es_status es_claims_evaluate(es_claims *c, const char *data_dir, es_err *err) {
  free(c->data_dir);
  c->data_dir = dupstr(data_dir ? data_dir : "data");
  if (!c->data_dir) return es_err_set(err, ES_ENOMEM, "es_claims_evaluate", "out of memory");
  for (int i = 0; i < c->nclaims; i++) {
    cl_claim *cl = &c->claims[i];
    free(cl->v);
    cl->v = NULL;
    cl->n = 0;
    free(cl->files_used);
    cl->files_used = NULL;
    if (cl->value) {
      val r = {0};
      c->refused[0] = 0;
      es_status s = eval_top(c, cl->value, &r, err);
      if (s != ES_OK && c->refused[0]) { /* a premise refusal is a verdict, not an error */
        val_free(&r);
        cl->verdict = ES_VERDICT_REFUSED;
        snprintf(cl->reason, sizeof cl->reason, "%s", c->refused);
        if (!(cl->files_used = files_used(c)))
          return es_err_set(err, ES_ENOMEM, "es_claims_evaluate", "out of memory");
        es_err_clear(err);
        continue;
      }
      if (s != ES_OK) return prefix_err(err, "%s:%d: [%s] value: ", cl->src, cl->line, cl->id);
      cl->v = r.v;
      cl->n = r.n;
      if (!(cl->files_used = files_used(c)))
        return es_err_set(err, ES_ENOMEM, "es_claims_evaluate", "out of memory");
    }
    es_status s = es_claims_judge(cl->criterion, cl->v, cl->n, &cl->verdict, cl->reason,
                                  sizeof cl->reason, err);
    if (s != ES_OK) return s;
    if (cl->require && cl->verdict != ES_VERDICT_REFUSED) {
      s = apply_require(c, cl, err);
      if (s != ES_OK) return s;
    }
  }
  for (int i = 0; i < c->nnumbers; i++) {
    cl_number *nb = &c->numbers[i];
    val r = {0};
    c->refused[0] = 0;
    es_status s = eval_top(c, nb->expr, &r, err);
    if (s != ES_OK && c->refused[0]) { /* refused: an empty value */
      es_err_clear(err);
      val_free(&r);
      r = (val){0};
    } else if (s != ES_OK) {
      return prefix_err(err, "%s:%d: number %s: ", nb->src, nb->line, nb->name);
    }
    char buf[1024];
    free(nb->text);
    free(nb->tex);
    es_claims_format(nb->fmt, r.v, r.n, 0, buf, sizeof buf);
    nb->text = dupstr(buf);
    es_claims_format(nb->fmt, r.v, r.n, 1, buf, sizeof buf);
    nb->tex = dupstr(buf);
    val_free(&r);
    if (!nb->text || !nb->tex) return es_err_set(err, ES_ENOMEM, "es_claims_evaluate", "oom");
  }
  return ES_OK;
}

es_status es_claims_eval(es_claims *c, const char *data_dir, const char *expr, double **v,
                         size_t *n, es_err *err) {
  *v = NULL;
  *n = 0;
  if (!c->data_dir || strcmp(c->data_dir, data_dir ? data_dir : "data")) {
    free(c->data_dir);
    c->data_dir = dupstr(data_dir ? data_dir : "data");
    for (int i = 0; i < c->nfiles; i++) {
      es_h5_close(c->files[i].h);
      c->files[i].h = NULL;
    }
  }
  val r = {0};
  es_status s = eval_top(c, expr, &r, err);
  if (s != ES_OK) return s;
  *v = r.v;
  *n = r.n;
  return ES_OK;
}

/* ---- output ------------------------------------------------------------------------- */

const char *es_claims_verdict_name(es_verdict v) {
  return v == ES_VERDICT_REPRODUCED ? "reproduced"
         : v == ES_VERDICT_DIFFERS  ? "differs"
         : v == ES_VERDICT_REFUSED  ? "refused (premise)"
                                    : "not checkable";
}

int es_claims_count(const es_claims *c) { return c->nclaims; }
es_verdict es_claims_verdict(const es_claims *c, int i) { return c->claims[i].verdict; }
const char *es_claims_id(const es_claims *c, int i) { return c->claims[i].id; }

static void md_cell(FILE *f, const char *s) {
  for (; s && *s; s++) {
    if (*s == '|') fputs("\\|", f);
    else if (*s == '\n') fputc(' ', f);
    else fputc(*s, f);
  }
}

/* The computed cells of a claim's row: ours, the value in the claim's
 * format (tex: for LaTeX) or a dash where there is none to show (refused:
 * whether a refused claim's value is shown), and the reason with the note. */
static void row_cells(const cl_claim *cl, int tex, int refused, char *ours, size_t on,
                      char *reason, size_t rn) {
  if (cl->value && (refused || cl->verdict != ES_VERDICT_REFUSED))
    es_claims_format(cl->format, cl->v, cl->n, tex, ours, on);
  else snprintf(ours, on, "%s", tex ? "---" : "—");
  const char *r = cl->verdict == ES_VERDICT_REPRODUCED ? "" : cl->reason;
  snprintf(reason, rn, "%s%s%s", r, *r && cl->note ? "; " : "", cl->note ? cl->note : "");
}

/* Writes one claim's row of a table format, given its computed cells. */
typedef void (*row_fn)(FILE *f, const cl_claim *cl, const char *ours, const char *reason);

/* Every claim's row, in ledger order, by row (cells as row_cells makes them). */
static void write_rows(const es_claims *c, FILE *f, int tex, int refused, row_fn row) {
  for (int i = 0; i < c->nclaims; i++) {
    char ours[2048], reason[2048];
    row_cells(&c->claims[i], tex, refused, ours, sizeof ours, reason, sizeof reason);
    row(f, &c->claims[i], ours, reason);
  }
}

static int is_own(const cl_claim *cl) { return cl->kind && !strcmp(cl->kind, "own"); }

/* Verdicts of the statements of the paper (cnt; their number returned) and
 * of the rows that check our own results (own, may be NULL): only the first
 * make the reproduction count. */
static int count_verdicts(const es_claims *c, int cnt[ES_VERDICT_COUNT],
                          int own[ES_VERDICT_COUNT]) {
  int np = 0;
  for (int v = 0; v < ES_VERDICT_COUNT; v++) {
    cnt[v] = 0;
    if (own) own[v] = 0;
  }
  for (int i = 0; i < c->nclaims; i++) {
    if (!is_own(&c->claims[i])) {
      cnt[c->claims[i].verdict]++;
      np++;
    } else if (own) {
      own[c->claims[i].verdict]++;
    }
  }
  return np;
}

int es_claims_is_own(const es_claims *c, int i) { return is_own(&c->claims[i]); }

/* The claim as shown in a table: an own check says so first. */
static void claim_text(const cl_claim *cl, char *buf, size_t len) {
  snprintf(buf, len, "%s%s", is_own(cl) ? "(own check) " : "", cl->claim);
}

/* ES_OK, or ES_EFAIL in fn if a write to f failed. */
static es_status written(FILE *f, const char *fn, es_err *err) {
  return ferror(f) ? es_err_set(err, ES_EFAIL, fn, "write error") : ES_OK;
}

static void md_row(FILE *f, const cl_claim *cl, const char *ours, const char *reason) {
  char text[4096];
  claim_text(cl, text, sizeof text);
  fprintf(f, "| %s | ", cl->id);
  md_cell(f, text);
  fputs(" | ", f);
  md_cell(f, cl->geometry ? cl->geometry : "—");
  fputs(" | ", f);
  md_cell(f, cl->paper);
  fputs(" | ", f);
  md_cell(f, ours);
  fprintf(f, " | %s%s%s | ", cl->verdict == ES_VERDICT_DIFFERS ? "**" : "",
          es_claims_verdict_name(cl->verdict), cl->verdict == ES_VERDICT_DIFFERS ? "**" : "");
  md_cell(f, reason);
  fputs(" |\n", f);
}

es_status es_claims_write_md(const es_claims *c, FILE *f, es_err *err) {
  int cnt[ES_VERDICT_COUNT], own[ES_VERDICT_COUNT];
  int np = count_verdicts(c, cnt, own);
  fprintf(f, "# Claims ledger: the paper against this reproduction\n\n");
  fprintf(f, "Generated by `make claims` (bin/claims) from ");
  for (int i = 0; i < c->nsrcs; i++) fprintf(f, "%s`%s`", i ? ", " : "", c->srcs[i]);
  fprintf(f, " and the HDF5 outputs under `%s/`; do not edit by hand. "
             "`make check` fails when this file is out of date with the data.\n\n",
          c->data_dir ? c->data_dir : "data");
  fprintf(f, "%d claims: %d reproduced, %d differ, %d not checkable", np, cnt[0], cnt[1],
          cnt[2]);
  if (cnt[3]) fprintf(f, ", %d refused (premise)", cnt[3]);
  fprintf(f, ". A *differs* verdict is a finding of the reproduction, not a failure of the "
             "build.");
  if (np < c->nclaims) {
    fprintf(f, " Not counted: %d rows marked *(own check)* that check our own results rather "
               "than a statement of the paper (%d met, %d not met, %d with nothing to judge",
            c->nclaims - np, own[0], own[1], own[2]);
    if (own[3]) fprintf(f, ", %d refused (premise)", own[3]);
    fprintf(f, ").");
  }
  fprintf(f, "\n\n");
  fprintf(f, "| id | claim | geometry | paper | ours | verdict | reason |\n");
  fprintf(f, "|---|---|---|---|---|---|---|\n");
  write_rows(c, f, 0, 1, md_row);
  fprintf(f, "\n## Sources\n\nEach verdict is the criterion applied to every element of the "
             "value; paths are relative to `%s/`.\n\n", c->data_dir ? c->data_dir : "data");
  for (int i = 0; i < c->nclaims; i++) {
    const cl_claim *cl = &c->claims[i];
    fprintf(f, "- **%s** (%s:%d): criterion `%s`", cl->id, cl->src, cl->line, cl->criterion);
    if (cl->value) fprintf(f, "; value `%s`; from %s", cl->value, cl->files_used);
    if (cl->require) fprintf(f, "; require `%s` (%s)", cl->require, cl->require_note);
    fputs("\n", f);
  }
  return written(f, "es_claims_write_md", err);
}

static void tex_field(FILE *f, const char *s) {
  char buf[8192];
  tex_escape(s ? s : "", buf, sizeof buf);
  fprintf(f, "{%s}", buf);
}

static void tsv_cell(FILE *f, const char *s) {
  for (; s && *s; s++) fputc(*s == '\t' || *s == '\n' ? ' ' : *s, f);
}

static void tsv_row(FILE *f, const cl_claim *cl, const char *ours, const char *reason) {
  fprintf(f, "%s\t%s\t", cl->id, es_claims_verdict_name(cl->verdict));
  tsv_cell(f, ours);
  fputc('\t', f);
  tsv_cell(f, reason);
  fprintf(f, "\t%s\n", is_own(cl) ? "own" : "paper");
}

es_status es_claims_write_tsv(const es_claims *c, FILE *f, es_err *err) {
  write_rows(c, f, 0, 0, tsv_row);
  return written(f, "es_claims_write_tsv", err);
}

es_status es_claims_write_numbers(const es_claims *c, FILE *f, es_err *err) {
  for (int i = 0; i < c->nnumbers; i++) {
    fprintf(f, "%s\t", c->numbers[i].name);
    for (const char *t = c->numbers[i].text; t && *t; t++) fputc(*t == '\t' || *t == '\n' ? ' ' : *t, f);
    fputc('\n', f);
  }
  return written(f, "es_claims_write_numbers", err);
}

static void tex_row(FILE *f, const cl_claim *cl, const char *ours, const char *reason) {
  char text[4096];
  claim_text(cl, text, sizeof text);
  fprintf(f, "\\esdefclaim{%s}", cl->id);
  tex_field(f, text);
  tex_field(f, cl->geometry ? cl->geometry : "---");
  tex_field(f, cl->paper);
  fprintf(f, "{%s}{%s}", ours, es_claims_verdict_name(cl->verdict));
  tex_field(f, reason);
  fputs("\n", f);
}

es_status es_claims_write_tex(const es_claims *c, FILE *f, es_err *err) {
  int cnt[ES_VERDICT_COUNT];
  int np = count_verdicts(c, cnt, NULL);
  fprintf(f, "%% Generated by bin/claims from the HDF5 outputs; do not edit.\n");
  for (int i = 0; i < c->nnumbers; i++)
    fprintf(f, "\\esdefval{%s}{%s}\n", c->numbers[i].name, c->numbers[i].tex);
  fprintf(f, "\\esdefval{claims-n}{%d}\n\\esdefval{claims-reproduced}{%d}\n"
             "\\esdefval{claims-differs}{%d}\n\\esdefval{claims-notcheckable}{%d}\n"
             "\\esdefval{claims-refused}{%d}\n\\esdefval{claims-own}{%d}\n",
          np, cnt[0], cnt[1], cnt[2], cnt[3], c->nclaims - np);
  write_rows(c, f, 1, 1, tex_row);
  fprintf(f, "\\def\\esclaimrows{");
  for (int i = 0; i < c->nclaims; i++) fprintf(f, "\\esclaimrow{%s}", c->claims[i].id);
  fprintf(f, "}\n");
  return written(f, "es_claims_write_tex", err);
}

/* Frees the n blocks (texts, values) an element of the ledger owns. */
static void free_each(void *const owned[], size_t n) {
  for (size_t k = 0; k < n; k++) free(owned[k]);
}

void es_claims_free(es_claims *c) {
  if (!c) return;
  for (int i = 0; i < c->nfiles; i++) {
    cl_file *f = &c->files[i];
    es_h5_close(f->h);
    void *owned[] = {f->refusal, f->alias, f->schema, f->path};
    free_each(owned, sizeof owned / sizeof owned[0]);
  }
  free(c->files);
  for (int i = 0; i < c->ndefs; i++) {
    free(c->defs[i].name);
    free(c->defs[i].expr);
  }
  free(c->defs);
  for (int i = 0; i < c->nnumbers; i++) {
    cl_number *n = &c->numbers[i];
    void *owned[] = {n->name, n->expr, n->fmt, n->text, n->tex};
    free_each(owned, sizeof owned / sizeof owned[0]);
  }
  free(c->numbers);
  for (int i = 0; i < c->nclaims; i++) {
    cl_claim *cl = &c->claims[i];
    void *owned[] = {cl->id, cl->claim, cl->paper, cl->criterion, cl->value, cl->format,
                     cl->geometry, cl->note, cl->finding, cl->require, cl->require_note,
                     cl->kind, cl->v, cl->files_used};
    free_each(owned, sizeof owned / sizeof owned[0]);
  }
  free(c->claims);
  for (int i = 0; i < c->nsrcs; i++) free(c->srcs[i]);
  free(c->srcs);
  free(c->data_dir);
  free(c);
}

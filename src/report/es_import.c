/* es_import: record and ours readers, comparison, manifest (see es_import.h). */
#include "es_import.h"
#include <unistd.h>

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>

#include "es_atomic.h"
#include "es_h5.h"

/* ---- CSV / TXT tables ---------------------------------------------------------------- */

/* A blank around a field: space, tab (unless it delimits), line ends. */
static int blank(char ch, char delim) {
  return ch != delim && (ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n');
}

/* The record ends inside a quoted field (RFC 4180: a field that starts with
 * '"' runs to the next '"' not doubled, across delimiters and line breaks).
 * delim 0: not yet known, any of , ; tab ends a field. */
static int quote_open(const char *s, char delim) {
  int at_start = 1, inq = 0;
  for (; *s; s++) {
    if (inq) {
      if (*s == '"') {
        if (s[1] == '"') s++;
        else inq = 0;
      }
    } else if (delim ? *s == delim : strchr(",;\t", *s) != NULL) {
      at_start = 1;
    } else if (at_start && *s == '"') {
      inq = 1;
      at_start = 0;
    } else if (!blank(*s, delim)) {
      at_start = 0;
    }
  }
  return inq;
}

/* The first of ',' ';' tab outside quoted fields; else ',' for a record
 * with quotes (a one-column CSV), ' ' (blanks) without. */
static char detect_delim(const char *s) {
  static const char cand[] = {',', ';', '\t'};
  for (int k = 0; k < 3; k++) {
    int inq = 0;
    for (const char *p = s; *p; p++) {
      if (*p == '"') inq = !inq; /* a doubled quote toggles twice */
      else if (!inq && *p == cand[k]) return cand[k];
    }
  }
  return strchr(s, '"') ? ',' : ' ';
}

#define SPLIT_OPEN (-1)  /* a quoted field is not closed */
#define SPLIT_JUNK (-2)  /* text between a closing quote and the delimiter */
#define SPLIT_MANY (-3)  /* more than max fields */

/* Splits a record in place into at most max fields; returns the count or a
 * SPLIT_ code. delim ' ': fields are runs of non-blanks, no quoting.
 * Otherwise RFC 4180: a field may be quoted ("a,b", "say ""x""" for
 * say "x", line breaks kept); blanks around a field are dropped, and an
 * unquoted field in single quotes loses them (tables written by hand). */
static int split(char *line, char delim, char **f, int max) {
  int n = 0;
  char *p = line;
  if (delim == ' ') {
    while (*p && n < max) {
      while (isspace((unsigned char)*p)) p++;
      if (!*p) break;
      f[n++] = p;
      while (*p && !isspace((unsigned char)*p)) p++;
      if (*p) *p++ = 0;
    }
    return n;
  }
  for (;;) {
    if (n == max) return SPLIT_MANY;
    while (blank(*p, delim)) p++;
    char *start = p, *w;
    if (*p == '"') {
      w = start;
      for (p++;; p++) {
        if (!*p) return SPLIT_OPEN;
        if (*p == '"') {
          if (p[1] != '"') break;
          p++;
        }
        *w++ = *p;
      }
      p++;
      while (blank(*p, delim)) p++;
      if (*p && *p != delim) return SPLIT_JUNK;
    } else {
      while (*p && *p != delim) p++;
      w = p;
      while (w > start && blank(w[-1], delim)) w--;
      if (w - start >= 2 && *start == '\'' && w[-1] == '\'') {
        start++;
        w--;
      }
    }
    char end = *p; /* *w = 0 may overwrite the delimiter */
    *w = 0;
    f[n++] = start;
    if (!end) return n;
    p++;
  }
}

static int parse_num(const char *s, double *v) {
  if (!*s || !strcasecmp(s, "nan")) {
    *v = NAN;
    return 1;
  }
  char *end;
  *v = strtod(s, &end);
  while (isspace((unsigned char)*end)) end++;
  return end != s && !*end;
}

#define TAB_MAXCOL 1024

es_status es_import_table(const char *path, const char *column, es_array *a, es_err *err) {
  const char *fn = "es_import_table";
  memset(a, 0, sizeof *a);
  FILE *f; /* a regular file (a FIFO would block) of at most 2 GiB */
  if (es_atomic_input(path, "record", ES_NPY_MAX_BYTES, 0, &f, err) != ES_OK)
    return err->status;
  char *line = NULL;
  size_t cap = 0;
  ssize_t got;
  int ln = 0, ncol = -1, sel = -1;
  char delim = 0;
  char **names = NULL;
  double *vals = NULL;
  size_t nrow = 0, vcap = 0;
  es_status s = ES_OK;
  char *fld[TAB_MAXCOL];
  while (s == ES_OK && (got = getline(&line, &cap, f)) >= 0) {
    ln++;
    char *t = line;
    while (isspace((unsigned char)*t)) t++;
    if (!*t || *t == '#') continue;
    /* a quoted field may span lines: append them to the record (before the
     * delimiter is known, any of , ; tab may end a field) */
    int rec_ln = ln;
    size_t off = (size_t)(t - line);
    while (delim != ' ' && quote_open(line + off, delim)) {
      char *more = NULL;
      size_t mcap = 0;
      ssize_t mg = getline(&more, &mcap, f);
      if (mg < 0) {
        free(more);
        break; /* split reports the open quote */
      }
      ln++;
      size_t have = strlen(line);
      char *nl = realloc(line, have + (size_t)mg + 1);
      if (!nl) {
        free(more);
        s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
        break;
      }
      memcpy(nl + have, more, (size_t)mg + 1);
      free(more);
      line = nl;
      cap = have + (size_t)mg + 1;
    }
    if (s != ES_OK) break;
    t = line + off;
    if (!delim) delim = detect_delim(t);
    int nf = split(t, delim, fld, TAB_MAXCOL);
    if (nf < 0) {
      if (nf == SPLIT_MANY)
        s = es_err_set(err, ES_EINVAL, fn, "%s:%d: more than %d fields", path, rec_ln, TAB_MAXCOL);
      else
        s = es_err_set(err, ES_EINVAL, fn, "%s:%d: %s", path, rec_ln,
                       nf == SPLIT_OPEN ? "a quoted field is not closed by the end of the file"
                                        : "text between the closing quote of a field and the "
                                          "delimiter");
      break;
    }
    if (ncol < 0) {
      /* first data line: a header if any field is not a number */
      int header = 0;
      double v;
      for (int i = 0; i < nf; i++)
        if (!parse_num(fld[i], &v)) header = 1;
      ncol = nf;
      if (header) {
        names = calloc((size_t)nf, sizeof *names);
        if (!names) s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
        for (int i = 0; s == ES_OK && i < nf; i++)
          if (!(names[i] = strdup(fld[i]))) s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
        if (s != ES_OK) break;
        continue;
      }
    }
    if (nf != ncol) {
      s = es_err_set(err, ES_EINVAL, fn, "%s:%d: %d fields, the table has %d", path, rec_ln, nf, ncol);
      break;
    }
    if (nrow * (size_t)ncol + (size_t)ncol > vcap) {
      size_t nc = vcap ? vcap * 2 : 1024;
      while (nc < nrow * (size_t)ncol + (size_t)ncol) nc *= 2;
      double *nv = realloc(vals, nc * sizeof *nv);
      if (!nv) {
        s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
        break;
      }
      vals = nv;
      vcap = nc;
    }
    for (int i = 0; i < nf; i++)
      if (!parse_num(fld[i], &vals[nrow * (size_t)ncol + (size_t)i])) {
        s = es_err_set(err, ES_EINVAL, fn, "%s:%d: field %d '%s' is not a number", path, rec_ln,
                       i + 1, fld[i]);
        break;
      }
    nrow++;
  }
  free(line);
  fclose(f);
  if (s == ES_OK && ncol < 0) s = es_err_set(err, ES_EINVAL, fn, "'%s' has no data", path);
  if (s == ES_OK && column && *column) {
    char *end;
    long c = strtol(column, &end, 10);
    if (!*end && end != column) {
      if (c < 1 || c > ncol)
        s = es_err_set(err, ES_EINVAL, fn, "'%s': column %ld outside 1..%d", path, c, ncol);
      else sel = (int)c - 1;
    } else {
      for (int i = 0; names && i < ncol; i++)
        if (!strcmp(names[i], column)) sel = i;
      if (sel < 0)
        s = es_err_set(err, ES_EINVAL, fn, "'%s': no column named '%s'%s", path, column,
                       names ? "" : " (the table has no header line)");
    }
  }
  if (s == ES_OK) {
    size_t n = sel >= 0 || ncol == 1 ? nrow : nrow * (size_t)ncol;
    a->data = malloc(sizeof(double) * (n ? n : 1));
    if (!a->data) {
      s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
    } else if (sel >= 0 || ncol == 1) {
      for (size_t r = 0; r < nrow; r++) a->data[r] = vals[r * (size_t)ncol + (size_t)(sel >= 0 ? sel : 0)];
      a->n = nrow;
      a->ndim = 1;
      a->shape[0] = nrow;
    } else {
      memcpy(a->data, vals, sizeof(double) * n);
      a->n = n;
      a->ndim = 2;
      a->shape[0] = nrow;
      a->shape[1] = (size_t)ncol;
    }
  }
  for (int i = 0; names && i < ncol; i++) free(names[i]);
  free(names);
  free(vals);
  return s;
}

/* ---- record and ours specs ------------------------------------------------------- */

static int has_ext(const char *p, const char *const *exts) {
  const char *dot = strrchr(p, '.'), *slash = strrchr(p, '/');
  if (!dot || (slash && dot < slash)) return 0;
  for (int i = 0; exts[i]; i++)
    if (!strcasecmp(dot + 1, exts[i])) return 1;
  return 0;
}

static es_status from_h5(es_h5 *h, const char *ds, const char *attr, es_array *a, es_err *err) {
  memset(a, 0, sizeof *a);
  if (attr) {
    double v;
    es_status s = es_h5_read_attr_path(h, attr, &v, err);
    if (s != ES_OK) return s;
    a->data = malloc(sizeof(double));
    if (!a->data) return es_err_set(err, ES_ENOMEM, "es_import", "out of memory");
    a->data[0] = v;
    a->n = 1;
    a->ndim = 0;
    return ES_OK;
  }
  size_t dims[2];
  int rank = 1;
  es_status s = es_h5_read_double(h, ds, &a->data, dims, &rank, err);
  if (s != ES_OK) return s;
  a->ndim = rank;
  a->shape[0] = dims[0];
  if (rank > 1) a->shape[1] = dims[1];
  a->n = dims[0] * (rank > 1 ? dims[1] : 1);
  return ES_OK;
}

static void join(char *out, size_t len, const char *dir, const char *file) {
  if (!dir || !*dir || file[0] == '/') snprintf(out, len, "%s", file);
  else snprintf(out, len, "%s/%s", dir, file);
}

es_status es_import_record(const char *dir, const char *spec, es_array *a, es_err *err) {
  static const char *const tab[] = {"csv", "tsv", "txt", "dat", NULL};
  static const char *const npy[] = {"npy", NULL};
  static const char *const h5[] = {"h5", "hdf5", "he5", NULL};
  char file[1024], path[2048];
  const char *sel = NULL;
  snprintf(file, sizeof file, "%s", spec);
  char *hash = strrchr(file, '#');
  if (hash) {
    *hash = 0;
    sel = hash + 1;
  }
  join(path, sizeof path, dir, file);
  memset(a, 0, sizeof *a);
  if (has_ext(file, tab)) return es_import_table(path, sel, a, err);
  if (has_ext(file, npy)) {
    es_status s = es_npy_read(path, a, err);
    if (s != ES_OK || !sel || !*sel) return s;
    char *end;
    long c = strtol(sel, &end, 10);
    if (*end || end == sel || a->ndim != 2 || c < 1 || (size_t)c > a->shape[1]) {
      char sh[128];
      es_array_shape_text(a, sh, sizeof sh);
      es_array_free(a);
      return es_err_set(err, ES_EINVAL, "es_import_record",
                        "'%s': selector '#%s' needs a 2-D array and a column 1..ncols (shape %s)",
                        path, sel, sh);
    }
    size_t rows = a->shape[0], cols = a->shape[1];
    for (size_t r = 0; r < rows; r++) a->data[r] = a->data[r * cols + (size_t)(c - 1)];
    a->ndim = 1;
    a->n = rows;
    return ES_OK;
  }
  if (has_ext(file, h5)) {
    if (!sel || sel[0] != '/')
      return es_err_set(err, ES_EINVAL, "es_import_record",
                        "'%s': name the dataset, as FILE#/path/to/dataset", spec);
    es_h5 *h = NULL;
    es_status s = es_h5_open_any(&h, path, err);
    if (s != ES_OK) return s;
    char ds[512];
    snprintf(ds, sizeof ds, "%s", sel);
    char *at = strchr(ds, '@');
    if (at) *at++ = 0;
    s = from_h5(h, ds, at, a, err);
    es_h5_close(h);
    return s;
  }
  return es_err_set(err, ES_EINVAL, "es_import_record",
                    "'%s': unknown format (extensions .csv .tsv .txt .dat .npy .h5 .hdf5)", spec);
}

es_status es_import_ours(const char *data_dir, const char *spec, es_array *a, es_err *err) {
  memset(a, 0, sizeof *a);
  char schema[64], rest[1024], path[2048];
  const char *colon = strchr(spec, ':');
  if (!colon || colon == spec || (size_t)(colon - spec) >= sizeof schema)
    return es_err_set(err, ES_EINVAL, "es_import_ours",
                      "'%s': ours is SCHEMA:FILE:/dataset or SCHEMA:FILE@attribute", spec);
  memcpy(schema, spec, (size_t)(colon - spec));
  schema[colon - spec] = 0;
  snprintf(rest, sizeof rest, "%s", colon + 1);
  char *ds = strstr(rest, ":/"), *attr = NULL;
  if (ds) {
    *ds = 0;
    ds++;
  } else if ((attr = strrchr(rest, '@'))) {
    *attr++ = 0;
  } else {
    return es_err_set(err, ES_EINVAL, "es_import_ours",
                      "'%s': ours is SCHEMA:FILE:/dataset or SCHEMA:FILE@attribute", spec);
  }
  join(path, sizeof path, data_dir, rest);
  es_h5 *h = NULL;
  es_status s = es_h5_open(&h, path, schema, err);
  if (s != ES_OK) return s;
  s = from_h5(h, ds, attr, a, err);
  es_h5_close(h);
  return s;
}

/* ---- comparison -------------------------------------------------------------------- */

const char *es_compare_class_name(es_cmp_class c) {
  static const char *const n[] = {"identical", "within tolerance", "differs", "differs (shape)"};
  return n[c];
}

/* Shapes equal after dropping dimensions of extent 1. */
static int same_shape(const es_array *a, const es_array *b) {
  size_t sa[ES_ARRAY_MAXDIM], sb[ES_ARRAY_MAXDIM];
  int na = 0, nb = 0;
  for (int i = 0; i < a->ndim; i++)
    if (a->shape[i] != 1) sa[na++] = a->shape[i];
  for (int i = 0; i < b->ndim; i++)
    if (b->shape[i] != 1) sb[nb++] = b->shape[i];
  if (na != nb || a->n != b->n) return 0;
  for (int i = 0; i < na; i++)
    if (sa[i] != sb[i]) return 0;
  return 1;
}

void es_compare(const es_array *rec, const es_array *ours, double rtol, double atol,
                es_cmp *o) {
  memset(o, 0, sizeof *o);
  o->n = rec->n;
  if (!same_shape(rec, ours)) {
    o->cls = ES_CMP_SHAPE;
    o->max_abs = o->max_rel = NAN;
    return;
  }
  int identical = 1;
  double sab = 0, sbb = 0;
  for (size_t i = 0; i < rec->n; i++) {
    double a = rec->data[i], b = ours->data[i];
    if (isnan(a) && isnan(b)) continue;
    if (isnan(a) || isnan(b)) {
      identical = 0;
      o->nbad++;
      o->max_abs = o->max_rel = INFINITY;
      continue;
    }
    if (memcmp(&a, &b, sizeof a)) identical = 0;
    double d = fabs(a - b);
    if (a == b) d = 0; /* equal infinities */
    double r = d == 0 ? 0 : b != 0 ? d / fabs(b) : INFINITY;
    if (d > o->max_abs) o->max_abs = d;
    if (r > o->max_rel) o->max_rel = r;
    if (!(d <= atol + rtol * fabs(b))) o->nbad++;
    if (isfinite(a) && isfinite(b)) {
      sab += a * b;
      sbb += b * b;
    }
  }
  o->cls = identical ? ES_CMP_IDENTICAL : o->nbad ? ES_CMP_DIFFERS : ES_CMP_WITHIN;
  if (o->cls != ES_CMP_DIFFERS || sbb == 0) return;
  double s = sab / sbb, num = 0, den = 0;
  for (size_t i = 0; i < rec->n; i++) {
    double a = rec->data[i], b = ours->data[i];
    if (!isfinite(a) || !isfinite(b)) continue;
    if (fabs(a - s * b) > num) num = fabs(a - s * b);
    if (fabs(s * b) > den) den = fabs(s * b);
  }
  o->factor = s;
  o->factor_resid = den > 0 ? num / den : INFINITY;
  double ftol = rtol > 1e-2 ? rtol : 1e-2;
  /* a factor is a convention (units, normalisation), not rounding: it must
   * stand out from 1 by more than the tolerance, the residual and 1e-6 */
  double away = 10 * o->factor_resid;
  if (away < rtol) away = rtol;
  if (away < 1e-6) away = 1e-6;
  o->has_factor = o->factor_resid <= ftol && fabs(s - 1) > away && s != 0;
  if (o->has_factor) {
    static const struct {
      const char *name;
      double v;
    } k[] = {{"-1", -1},       {"2", 2},           {"1/2", 0.5},          {"pi", M_PI},
             {"1/pi", 1 / M_PI}, {"2pi", 2 * M_PI}, {"1/(2pi)", 0.5 / M_PI}, {"180/pi", 180 / M_PI},
             {"pi/180", M_PI / 180}, {"10", 10}, {"1/10", 0.1}, {"100", 100}, {"1/100", 0.01},
             {"1000", 1000}, {"1/1000", 1e-3}, {"1e6", 1e6}, {"1e-6", 1e-6}};
    double tol = o->factor_resid > 1e-9 ? o->factor_resid : 1e-9;
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++)
      if (fabs(s / k[i].v - 1) <= tol) o->factor_name = k[i].name;
  }
}

/* ---- manifest ------------------------------------------------------------------------ */

es_status es_import_manifest(const char *path, es_zentry **entries, int *n, es_err *err) {
  const char *fn = "es_import_manifest";
  *entries = NULL;
  *n = 0;
  FILE *f; /* a regular file (not a FIFO, not /dev/zero) of at most 1 MiB */
  if (es_atomic_input(path, "manifest", 1 << 20, 0, &f, err) != ES_OK) return err->status;
  char line[4096];
  int ln = 0, cap = 0;
  es_status s = ES_OK;
  while (s == ES_OK && fgets(line, sizeof line, f)) {
    ln++;
    char *h = strchr(line, '#');
    /* '#' starts a comment only at the start of a word (FILE#SEL uses it too) */
    while (h && h != line && !isspace((unsigned char)h[-1])) h = strchr(h + 1, '#');
    if (h) *h = 0;
    char *w[16];
    int nw = split(line, ' ', w, 16);
    if (nw == 0) continue;
    if (nw < 3) {
      s = es_err_set(err, ES_EINVAL, fn, "%s:%d: need NAME RECORD OURS rtol=R atol=A", path, ln);
      break;
    }
    if (*n == cap) {
      cap = cap ? 2 * cap : 16;
      es_zentry *ne = realloc(*entries, sizeof *ne * (size_t)cap);
      if (!ne) {
        s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
        break;
      }
      *entries = ne;
    }
    es_zentry *e = &(*entries)[*n];
    memset(e, 0, sizeof *e);
    e->line = ln;
    e->rtol = e->atol = NAN;
    snprintf(e->name, sizeof e->name, "%s", w[0]);
    snprintf(e->record, sizeof e->record, "%s", w[1]);
    snprintf(e->ours, sizeof e->ours, "%s", w[2]);
    for (int i = 0; i < *n; i++)
      if (!strcmp((*entries)[i].name, e->name))
        s = es_err_set(err, ES_EINVAL, fn, "%s:%d: entry '%s' given twice", path, ln, e->name);
    for (int i = 3; s == ES_OK && i < nw; i++) {
      char *eq = strchr(w[i], '=');
      if (!eq) {
        s = es_err_set(err, ES_EINVAL, fn, "%s:%d: '%s' is not key=value", path, ln, w[i]);
        break;
      }
      *eq = 0;
      const char *k = w[i], *v = eq + 1;
      char *end;
      if (!strcmp(k, "rtol") || !strcmp(k, "atol")) {
        double d = strtod(v, &end);
        if (*end || end == v || !(d >= 0))
          s = es_err_set(err, ES_EINVAL, fn, "%s:%d: %s='%s' is not a number >= 0", path, ln, k, v);
        else if (k[0] == 'r') e->rtol = d;
        else e->atol = d;
      } else if (!strcmp(k, "overlay")) {
        snprintf(e->overlay, sizeof e->overlay, "%s", v);
      } else if (!strcmp(k, "x")) {
        snprintf(e->x, sizeof e->x, "%s", v);
      } else if (!strcmp(k, "y")) {
        snprintf(e->y, sizeof e->y, "%s", v);
      } else {
        s = es_err_set(err, ES_EINVAL, fn, "%s:%d: unknown key '%s' (rtol atol overlay x y)",
                       path, ln, k);
      }
    }
    if (s == ES_OK && (isnan(e->rtol) || isnan(e->atol)))
      s = es_err_set(err, ES_EINVAL, fn, "%s:%d: '%s' needs both rtol= and atol= (state each "
                     "dataset's tolerance)", path, ln, e->name);
    if (s == ES_OK) (*n)++;
  }
  fclose(f);
  if (s != ES_OK) {
    free(*entries);
    *entries = NULL;
    *n = 0;
  }
  return s;
}

/* The record file of a spec (without #selector) exists under dir. */
int es_import_record_present(const char *dir, const char *spec) {
  char file[2048];
  snprintf(file, sizeof file, "%s/%s", dir, spec);
  char *h = strrchr(file, '#');
  if (h) *h = 0;
  return access(file, R_OK) == 0;
}


/* The file of ours (SCHEMA:FILE:/dataset or SCHEMA:FILE@attribute) under data. */
static void ours_file(const char *data_dir, const char *spec, char *path, size_t len) {
  const char *colon = strchr(spec, ':');
  char rest[1024];
  snprintf(rest, sizeof rest, "%s", colon ? colon + 1 : spec);
  char *cut = strstr(rest, ":/");
  if (!cut) cut = strrchr(rest, '@');
  if (cut) *cut = 0;
  join(path, len, data_dir, rest);
}

void es_import_note_inputs(const es_zentry *e, int n, const char *rec_dir, const char *data_dir) {
  es_err ignored;
  char path[2048];
  for (int i = 0; i < n; i++) {
    es_err_clear(&ignored);
    if (rec_dir && es_import_record_present(rec_dir, e[i].record)) {
      snprintf(path, sizeof path, "%s/%s", rec_dir, e[i].record);
      char *h = strrchr(path, '#');
      if (h) *h = 0;
      es_atomic_input(path, "record", 0, 0, NULL, &ignored);
    }
    const char *ours[] = {e[i].ours, e[i].x, e[i].y};
    for (int k = 0; k < 3; k++) {
      if (!ours[k][0]) continue;
      ours_file(data_dir, ours[k], path, sizeof path);
      if (access(path, F_OK) == 0) es_atomic_input(path, "ours", 0, 0, NULL, &ignored);
    }
  }
}


/* Overlay columns: 1-D "x rec ours", 2-D "x y rec ours" for cells outside
 * tolerance (where the record's state map disagrees with ours). */
es_status es_import_write_overlay(const char *dir, const es_zentry *e, const char *data,
                                  const es_array *rec, const es_array *ours, es_err *err) {
  es_array x = {0}, y = {0};
  es_status s = ES_OK;
  if (e->x[0]) s = es_import_ours(data, e->x, &x, err);
  if (s == ES_OK && e->y[0]) s = es_import_ours(data, e->y, &y, err);
  int two = rec->ndim == 2 && y.n;
  if (s == ES_OK && x.n && x.n != (two ? rec->shape[0] : rec->n))
    s = es_err_set(err, ES_EINVAL, "es_import_write_overlay", "%s: x= has %zu values for %zu", e->name, x.n,
                   two ? rec->shape[0] : rec->n);
  if (s == ES_OK && two && y.n != rec->shape[1])
    s = es_err_set(err, ES_EINVAL, "es_import_write_overlay", "%s: y= has %zu values for %zu", e->name, y.n,
                   rec->shape[1]);
  char path[2048];
  snprintf(path, sizeof path, "%s/%s.txt", dir, e->overlay);
  /* through es_atomic: a temporary file renamed, never over an input */
  es_atomic out;
  FILE *f = NULL;
  if (s == ES_OK) s = es_atomic_begin_stream(&out, path, "--overlay", NULL, &f, err);
  if (f) {
    fprintf(f, "# %s: record %s against ours %s\n", e->name, e->record, e->ours);
    if (two) {
      size_t c = rec->shape[1];
      for (size_t i = 0; i < rec->shape[0]; i++)
        for (size_t j = 0; j < c; j++) {
          double a = rec->data[i * c + j], b = ours->data[i * c + j];
          if (fabs(a - b) > e->atol + e->rtol * fabs(b) || isnan(a) != isnan(b))
            fprintf(f, "%.17g %.17g %.17g %.17g\n", x.n ? x.data[i] : (double)i, y.data[j], a, b);
        }
    } else {
      for (size_t i = 0; i < rec->n; i++)
        fprintf(f, "%.17g %.17g %.17g\n", x.n ? x.data[i] : (double)i, rec->data[i],
                i < ours->n ? ours->data[i] : NAN);
    }
    s = es_atomic_commit(&out, err);
    es_atomic_abort(&out);
  }
  es_array_free(&x);
  es_array_free(&y);
  return s;
}


static int es_import_is_dir(const char *p) {
  struct stat st;
  return p && stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static void fmt_err(char *b, size_t n, double v) {
  if (isnan(v)) snprintf(b, n, "-");
  else snprintf(b, n, "%.3g", v);
}

es_status es_import_compare_record(const es_zentry *e, int ne, const char *rec_dir,
                                   const char *data, FILE *rep, const char *ov, char *sum,
                                   size_t sumlen, int *unreadable, es_err *err) {
  /* cnt: identical, within, differs, 3: skipped, 4: unreadable */
  int present = es_import_is_dir(rec_dir), cnt[5] = {0, 0, 0, 0, 0}, rc = 0;
  es_status s = ES_OK;
  if (!present) {
    printf("skipped: record not present (%s)\n", rec_dir ? rec_dir : "no --record given");
    if (rep) fprintf(rep, "skipped: record not present (%s)\n", rec_dir ? rec_dir : "no --record");
    cnt[3] = ne;
  } else if (rep) {
    fprintf(rep, "| entry | record | ours | verdict | max abs | max rel | factor rec/ours |\n"
                 "|---|---|---|---|---|---|---|\n");
  }
  for (int i = 0; present && s == ES_OK && i < ne; i++) {
    es_array a = {0}, b = {0};
    char line[4096], ea[32], er[32], fac[160] = "", sa[128], sb[128];
    if (!es_import_record_present(rec_dir, e[i].record)) {
      printf("%s: skipped: record file not present (%s)\n", e[i].name, e[i].record);
      if (rep) fprintf(rep, "| %s | `%s` | `%s` | skipped: not in the record | | | |\n", e[i].name,
                       e[i].record, e[i].ours);
      cnt[3]++;
      continue;
    }
    es_err rerr;
    es_err_clear(&rerr);
    if (es_import_record(rec_dir, e[i].record, &a, &rerr) != ES_OK) {
      printf("%s: unreadable record: %s\n", e[i].name, rerr.msg);
      if (rep) fprintf(rep, "| %s | `%s` | `%s` | unreadable | | | |\n", e[i].name, e[i].record,
                       e[i].ours);
      cnt[4]++;
      rc = 1;
      continue;
    }
    s = es_import_ours(data, e[i].ours, &b, err);
    if (s != ES_OK) {
      es_array_free(&a);
      break;
    }
    es_cmp r;
    es_compare(&a, &b, e[i].rtol, e[i].atol, &r);
    cnt[r.cls == ES_CMP_SHAPE ? ES_CMP_DIFFERS : r.cls]++;
    fmt_err(ea, sizeof ea, r.max_abs);
    fmt_err(er, sizeof er, r.max_rel);
    es_array_shape_text(&a, sa, sizeof sa);
    es_array_shape_text(&b, sb, sizeof sb);
    if (r.has_factor)
      snprintf(fac, sizeof fac, "%.9g (residual %.2g%s%s)", r.factor, r.factor_resid,
               r.factor_name ? ", = " : "", r.factor_name ? r.factor_name : "");
    if (r.cls == ES_CMP_SHAPE)
      snprintf(line, sizeof line, "%s: differs: shape %s of the record, %s of ours", e[i].name, sa, sb);
    else
      snprintf(line, sizeof line, "%s: %s: max abs %s, max rel %s (rtol %g, atol %g; %zu of %zu outside)%s%s",
               e[i].name, es_compare_class_name(r.cls), ea, er, e[i].rtol, e[i].atol, r.nbad, r.n,
               r.has_factor ? "; record = ours x " : "", fac);
    printf("%s\n", line);
    if (rep)
      fprintf(rep, "| %s | `%s` %s | `%s` %s | %s | %s | %s | %s |\n", e[i].name, e[i].record, sa,
              e[i].ours, sb, es_compare_class_name(r.cls), ea, er, fac);
    if (ov && e[i].overlay[0] && r.cls != ES_CMP_SHAPE)
      s = es_import_write_overlay(ov, &e[i], data, &a, &b, err);
    es_array_free(&a);
    es_array_free(&b);
  }
  snprintf(sum, sumlen, "%d entries: %d identical, %d within tolerance, %d differ, %d skipped%s",
           ne, cnt[0], cnt[1], cnt[2], cnt[3], cnt[4] ? ", some unreadable" : "");
  if (s == ES_OK) printf("%s\n", sum);
  *unreadable = rc;
  return s;
}

#include "es_cells.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "es_atomic.h"

const char *es_cells_format_name(es_cells_format f) {
  static const char *const names[] = {"csv", "fiji", "cellprofiler", "hdf5"};
  return names[f];
}

void es_cells_source_free(es_cells_source *src) {
  if (!src) return;
  free(src->row);
  memset(src, 0, sizeof *src);
}

/* ---- CSV ------------------------------------------------------------------------ */
/* Fiji's measurement columns ("Set Measurements..."): accepted, unused. */
static const char *const fiji_known[] = {
    "", " ", "Label", "Area", "Mean", "StdDev", "Mode", "Min", "Max", "XM", "YM", "Perim.",
    "BX", "BY", "Width", "Height", "Circ.", "Feret", "IntDen", "Median", "Skew", "Kurt", "%Area",
    "RawIntDen", "Ch", "Slice", "Frame", "FeretX", "FeretY", "FeretAngle", "MinFeret", "AR",
    "Round", "Solidity", "MinThr", "MaxThr", NULL};
/* CellProfiler's measurement categories: accepted, unused. */
static const char *const cp_prefixes[] = {
    "AreaShape_", "Location_", "Intensity_", "Texture_", "Granularity_", "Neighbors_",
    "RadialDistribution_", "Children_", "Parent_", "Metadata_", "Number_", "Math_",
    "Classify_", "TrackObjects_", NULL};

enum { C_X, C_Y, C_THETA, C_L, C_OMEGA, C_PHI0, C_MINOR, C_IMAGE, C_NCOL };

typedef struct {
  char *buf;
  size_t len;
} text;

static int read_all(const char *path, text *t) {
  FILE *f = fopen(path, "rb");
  if (!f) return -1;
  size_t cap = 1 << 16;
  t->buf = malloc(cap);
  t->len = 0;
  size_t got;
  while (t->buf && (got = fread(t->buf + t->len, 1, cap - t->len - 1, f)) > 0) {
    t->len += got;
    if (t->len + 1 == cap) {
      char *nb = realloc(t->buf, cap *= 2);
      if (!nb) free(t->buf);
      t->buf = nb;
    }
  }
  int bad = ferror(f) || !t->buf;
  fclose(f);
  if (bad) {
    free(t->buf);
    t->buf = NULL;
    return -1;
  }
  t->buf[t->len] = 0;
  return 0;
}

/* Splits line into fields at delim in place (a field may be in double
 * quotes); returns the count (at most max). */
static int split(char *line, char delim, char **f, int max) {
  int n = 0;
  char *p = line;
  for (;;) {
    while (*p == ' ' && delim != ' ') p++;
    char *start = p;
    if (*p == '"') {
      start = ++p;
      while (*p && *p != '"') p++;
      if (*p == '"') *p++ = 0;
      while (*p && *p != delim) p++;
    } else {
      while (*p && *p != delim) p++;
    }
    char *end = p;
    int last = !*p;
    *p = 0;
    /* trim trailing blanks (not of a quoted field: already cut) */
    while (end > start && (end[-1] == ' ' || end[-1] == '\r')) *--end = 0;
    if (n < max) f[n++] = start;
    if (last) break;
    p++;
  }
  return n;
}

static int in_list(const char *s, const char *const *list) {
  for (; *list; list++)
    if (!strcmp(s, *list)) return 1;
  return 0;
}

static int has_prefix(const char *s, const char *const *list) {
  for (; *list; list++)
    if (!strncmp(s, *list, strlen(*list))) return 1;
  return 0;
}

static es_status read_csv(const char *path, double px, es_culture_cells *c, es_cells_source *src,
                          es_err *err) {
  const char *fn = "es_cells_read";
  text t;
  if (read_all(path, &t))
    return es_err_set(err, errno == ENOENT ? ES_EINVAL : ES_EFAIL, fn, "--cells '%s': %s", path,
                      strerror(errno ? errno : EIO));
  es_status s = ES_OK;
  /* lines */
  size_t nlines = 0;
  for (size_t i = 0; i < t.len; i++) nlines += t.buf[i] == '\n';
  char **line = malloc((nlines + 2) * sizeof *line);
  size_t *lineno = malloc((nlines + 2) * sizeof *lineno);
  char **field = NULL;
  if (!line || !lineno) {
    free(line), free(lineno), free(t.buf);
    return es_err_set(err, ES_ENOMEM, fn, "--cells '%s': out of memory", path);
  }
  size_t nl = 0, ln = 0;
  for (char *p = t.buf; p && *p;) {
    char *e = strchr(p, '\n');
    if (e) *e = 0;
    ln++;
    size_t L = strlen(p);
    if (L && p[L - 1] == '\r') p[--L] = 0;
    int blank = 1;
    for (size_t k = 0; k < L; k++) blank &= isspace((unsigned char)p[k]) != 0;
    if (!blank) line[nl] = p, lineno[nl++] = ln;
    p = e ? e + 1 : NULL;
  }
  if (nl < 1) {
    s = es_err_set(err, ES_EINVAL, fn, "--cells '%s': the table is empty", path);
    goto done;
  }
  char delim = strchr(line[0], '\t') ? '\t' : ',';
  int maxf = 1;
  for (char *p = line[0]; *p; p++) maxf += *p == delim;
  maxf += 8;
  field = malloc(maxf * sizeof *field);
  char **head = malloc(maxf * sizeof *head);
  if (!field || !head) {
    free(head);
    s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
    goto done;
  }
  /* a UTF-8 byte order mark before the first name */
  if (!strncmp(line[0], "\xef\xbb\xbf", 3)) line[0] += 3;
  int nh = split(line[0], delim, head, maxf);
  int col[C_NCOL];
  for (int k = 0; k < C_NCOL; k++) col[k] = -1;
  es_cells_format fmt = ES_CELLS_PLAIN;
  for (int k = 0; k < nh; k++)
    if (!strncmp(head[k], "AreaShape_", 10)) fmt = ES_CELLS_CELLPROFILER;
  if (fmt == ES_CELLS_PLAIN)
    for (int k = 0; k < nh; k++)
      if (!strcmp(head[k], "Major") || !strcmp(head[k], "Angle")) fmt = ES_CELLS_FIJI;
  static const char *const names[3][C_NCOL] = {
      {"x", "y", "theta", "l", "omega", "phi0", "minor", NULL},
      {"X", "Y", "Angle", "Major", NULL, NULL, "Minor", NULL},
      {"AreaShape_Center_X", "AreaShape_Center_Y", "AreaShape_Orientation",
       "AreaShape_MajorAxisLength", NULL, NULL, "AreaShape_MinorAxisLength", "ImageNumber"}};
  for (int k = 0; k < nh && s == ES_OK; k++) {
    int known = -1;
    for (int q = 0; q < C_NCOL; q++)
      if (names[fmt][q] && !strcmp(head[k], names[fmt][q])) known = q;
    if (known >= 0) {
      if (col[known] >= 0)
        s = es_err_set(err, ES_EINVAL, fn, "--cells '%s': column '%s' appears twice", path, head[k]);
      col[known] = k;
    } else if (!((fmt == ES_CELLS_FIJI && in_list(head[k], fiji_known)) ||
                 (fmt == ES_CELLS_CELLPROFILER &&
                  (has_prefix(head[k], cp_prefixes) || !strcmp(head[k], "ObjectNumber"))))) {
      s = es_err_set(err, ES_EINVAL, fn,
                     "--cells '%s': unknown column '%s' (column %d) for a %s table", path, head[k],
                     k + 1, es_cells_format_name(fmt));
    }
  }
  free(head);
  if (s != ES_OK) goto done;
  int need = fmt == ES_CELLS_PLAIN ? C_L : C_OMEGA; /* Fiji and CellProfiler: length required */
  for (int q = 0; q < need && s == ES_OK; q++)
    if (col[q] < 0)
      s = es_err_set(err, ES_EINVAL, fn, "--cells '%s': no column '%s' (a %s table)", path,
                     names[fmt][q], es_cells_format_name(fmt));
  if (s == ES_OK && fmt == ES_CELLS_CELLPROFILER && !(px > 0))
    s = es_err_set(err, ES_EINVAL, fn,
                   "--pixel-size: CellProfiler reports pixels; give the size of a pixel in um for '%s'",
                   path);
  if (s == ES_OK && fmt == ES_CELLS_PLAIN && px > 0)
    s = es_err_set(err, ES_EINVAL, fn, "--pixel-size: the plain table '%s' is in um already", path);
  if (s != ES_OK) goto done;
  double scale = px > 0 ? px : 1;
  size_t n = nl - 1;
  if ((s = es_culture_cells_alloc(c, n, err)) != ES_OK) goto done;
  src->format = fmt;
  src->row = malloc((n ? n : 1) * sizeof *src->row);
  if (!src->row) {
    s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
    goto done;
  }
  src->have_l = col[C_L] >= 0, src->have_omega = col[C_OMEGA] >= 0, src->have_phi0 = col[C_PHI0] >= 0;
  double image0 = NAN;
  for (size_t r = 0; r < n && s == ES_OK; r++) {
    int nf = split(line[r + 1], delim, field, maxf);
    if (nf != nh) {
      s = es_err_set(err, ES_EINVAL, fn, "--cells '%s': row %zu (line %zu) has %d fields, the "
                     "header %d", path, r + 1, lineno[r + 1], nf, nh);
      break;
    }
    double v[C_NCOL];
    for (int q = 0; q < C_NCOL; q++) {
      v[q] = NAN;
      if (col[q] < 0) continue;
      const char *f = field[col[q]];
      char *end;
      v[q] = *f ? strtod(f, &end) : NAN;
      if (*f && (end == f || *end)) {
        s = es_err_set(err, ES_EINVAL, fn, "--cells '%s': row %zu (line %zu), column '%s': '%s' "
                       "is not a number", path, r + 1, lineno[r + 1], names[fmt][q], f);
        break;
      }
    }
    if (s != ES_OK) break;
    if (col[C_IMAGE] >= 0) {
      if (r == 0) image0 = v[C_IMAGE];
      else if (v[C_IMAGE] != image0) {
        s = es_err_set(err, ES_EINVAL, fn, "--cells '%s': row %zu (line %zu) is of image %g, row 1 "
                       "of image %g: give the cells of one image", path, r + 1, lineno[r + 1],
                       v[C_IMAGE], image0);
        break;
      }
    }
    src->row[r] = r + 1;
    switch (fmt) {
    case ES_CELLS_PLAIN:
      c->x[r] = v[C_X], c->y[r] = v[C_Y], c->theta[r] = v[C_THETA];
      if (col[C_L] >= 0) c->l[r] = v[C_L];
      if (col[C_OMEGA] >= 0) c->omega[r] = v[C_OMEGA];
      if (col[C_PHI0] >= 0) c->phi0[r] = v[C_PHI0];
      c->minor[r] = v[C_MINOR];
      break;
    case ES_CELLS_FIJI:
      c->x[r] = scale * v[C_X], c->y[r] = -scale * v[C_Y];
      c->theta[r] = v[C_THETA] * M_PI / 180, c->l[r] = scale * v[C_L];
      c->minor[r] = scale * v[C_MINOR];
      break;
    default: /* CellProfiler */
      c->x[r] = scale * v[C_X], c->y[r] = -scale * v[C_Y];
      c->theta[r] = -v[C_THETA] * M_PI / 180, c->l[r] = scale * v[C_L];
      c->minor[r] = scale * v[C_MINOR];
      break;
    }
    /* the axis of a cell has no direction: theta in [0, pi) */
    if (isfinite(c->theta[r])) {
      c->theta[r] = fmod(c->theta[r], M_PI);
      if (c->theta[r] < 0) c->theta[r] += M_PI;
    }
  }
  if (s == ES_OK && n == 0) s = es_err_set(err, ES_EINVAL, fn, "--cells '%s': no cells (only a header)", path);
done:
  free(field), free(line), free(lineno), free(t.buf);
  if (s != ES_OK) {
    es_culture_cells_free(c);
    es_cells_source_free(src);
  }
  return s;
}

/* ---- HDF5 ---------------------------------------------------------------------------- */
static const char *const h5_names[] = {"x", "y", "theta", "l", "omega", "phi0", "minor", NULL};

typedef struct {
  char bad[128];
} list_check;
static void check_name(void *ctx, const char *name) {
  list_check *lc = ctx;
  if (!lc->bad[0] && !in_list(name, h5_names)) snprintf(lc->bad, sizeof lc->bad, "%s", name);
}

static es_status read_h5(const char *path, double px, es_culture_cells *c, es_cells_source *src,
                         es_err *err) {
  const char *fn = "es_cells_read";
  if (px > 0) return es_err_set(err, ES_EINVAL, fn, "--pixel-size: the HDF5 table '%s' is in um already", path);
  es_h5 *h;
  es_status s = es_h5_open_any(&h, path, err);
  if (s != ES_OK) return es_err_context(err, "--cells");
  list_check lc = {{0}};
  s = es_h5_list(h, "/cells", check_name, &lc, err);
  if (s == ES_OK && lc.bad[0])
    s = es_err_set(err, ES_EINVAL, fn, "--cells '%s': unknown dataset '/cells/%s'", path, lc.bad);
  double *col[7] = {0};
  size_t n = 0;
  for (int q = 0; q < 7 && s == ES_OK; q++) {
    char name[32];
    snprintf(name, sizeof name, "/cells/%s", h5_names[q]);
    size_t dims[2];
    int rank;
    es_err e2 = {0};
    es_status r = es_h5_read_double(h, name, &col[q], dims, &rank, &e2);
    if (r != ES_OK) {
      if (q < 3) s = es_err_set(err, ES_EINVAL, fn, "--cells '%s': no dataset %s", path, name);
      continue;
    }
    if (rank != 1 || (q > 0 && dims[0] != n) || (q == 0 && dims[0] == 0))
      s = es_err_set(err, ES_EINVAL, fn, "--cells '%s': %s is not a column of the table's %zu rows",
                     path, name, n);
    if (q == 0) n = dims[0];
  }
  es_h5_close(h);
  if (s == ES_OK) s = es_culture_cells_alloc(c, n, err);
  if (s == ES_OK) {
    src->format = ES_CELLS_HDF5;
    src->row = malloc(n * sizeof *src->row);
    if (!src->row) s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  if (s == ES_OK) {
    double *dst[7] = {c->x, c->y, c->theta, c->l, c->omega, c->phi0, c->minor};
    for (int q = 0; q < 7; q++)
      if (col[q]) memcpy(dst[q], col[q], n * sizeof(double));
    for (size_t r = 0; r < n; r++) src->row[r] = r + 1;
    src->have_l = col[3] != NULL, src->have_omega = col[4] != NULL, src->have_phi0 = col[5] != NULL;
  }
  for (int q = 0; q < 7; q++) free(col[q]);
  if (s != ES_OK) es_culture_cells_free(c);
  return s;
}

es_status es_cells_read(const char *path, double pixel_size, es_culture_cells *c,
                        es_cells_source *src, es_err *err) {
  memset(src, 0, sizeof *src);
  memset(c, 0, sizeof *c);
  if (!isnan(pixel_size) && !(pixel_size > 0 && isfinite(pixel_size)))
    return es_err_set(err, ES_EINVAL, "es_cells_read", "--pixel-size: %g must be positive", pixel_size);
  FILE *f = fopen(path, "rb");
  if (!f)
    return es_err_set(err, errno == ENOENT || errno == EACCES ? ES_EINVAL : ES_EFAIL,
                      "es_cells_read", "--cells '%s': %s", path, strerror(errno));
  unsigned char sig[8] = {0};
  size_t got = fread(sig, 1, 8, f);
  fclose(f);
  static const unsigned char h5sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (got == 8 && !memcmp(sig, h5sig, 8)) return read_h5(path, pixel_size, c, src, err);
  return read_csv(path, pixel_size, c, src, err);
}

es_status es_cells_defect(const es_cells_source *src, const char *path, es_culture_defect kind,
                          size_t i, size_t j, es_err *err) {
  const char *fn = "es_cells_read";
  size_t ri = src->row ? src->row[i] : i + 1, rj = src->row ? src->row[j] : j + 1;
  switch (kind) {
  case ES_CULTURE_NOT_FINITE:
    return es_err_set(err, ES_EINVAL, fn, "--cells '%s': row %zu: a value is missing or NaN", path, ri);
  case ES_CULTURE_BAD_VALUE:
    return es_err_set(err, ES_EINVAL, fn, "--cells '%s': row %zu: the length and the frequency "
                      "factor must be positive", path, ri);
  case ES_CULTURE_DUPLICATE:
    return es_err_set(err, ES_EINVAL, fn, "--cells '%s': row %zu duplicates row %zu (the same "
                      "centre)", path, rj, ri);
  case ES_CULTURE_OVERLAP:
    return es_err_set(err, ES_EINVAL, fn, "--cells '%s': rows %zu and %zu overlap (their pole "
                      "segments come within 2 sigma)", path, ri, rj);
  default:
    return es_err_set(err, ES_EINVAL, fn, "--cells '%s': row %zu is not a cell", path, ri);
  }
}

es_status es_cells_write(es_h5 *h, const es_culture_cells *c, es_err *err) {
  const double *col[7] = {c->x, c->y, c->theta, c->l, c->omega, c->phi0, c->minor};
  static const char *const units[7] = {"um", "um", "rad", "um", "1", "rad", "um"};
  size_t dims[1] = {c->n};
  es_status s = ES_OK;
  for (int q = 0; q < 7 && s == ES_OK; q++) {
    char name[32];
    snprintf(name, sizeof name, "/cells/%s", h5_names[q]);
    s = es_h5_write_double(h, name, col[q], 1, dims, units[q], err);
  }
  return s;
}

/* ---- checkpoints ------------------------------------------------------------------------ */
uint64_t es_cells_hash(uint64_t h, const void *data, size_t n) {
  const unsigned char *b = data;
  if (!h) h = 14695981039346656037ULL;
  for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ULL;
  return h;
}

static const char ck_magic[8] = {'E', 'S', 'C', 'U', 'L', 'T', '0', '1'};

static void ck_path(const char *dir, char *path, size_t len) {
  snprintf(path, len, "%s/culture.ckpt", dir);
}

int es_cells_checkpoint_load(const char *dir, es_cells_checkpoint *ck) {
  char path[ES_ATOMIC_PATH];
  ck_path(dir, path, sizeof path);
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  char m[8];
  uint64_t head[5], want[3] = {ck->key, ck->n, ck->nsave}, sum;
  double th[2];
  int keep = ck->phase != NULL, ok = fread(m, 1, 8, f) == 8 && !memcmp(m, ck_magic, 8) &&
                                     fread(head, sizeof head, 1, f) == 1 &&
                                     !memcmp(head, want, sizeof want) && head[4] == (uint64_t)keep &&
                                     head[3] >= 1 && head[3] <= ck->nsave &&
                                     fread(th, sizeof th, 1, f) == 1;
  long steps = 0;
  size_t saved = ok ? head[3] : 0;
  ok = ok && fread(&steps, sizeof steps, 1, f) == 1 && fread(ck->phi, sizeof(double), ck->n, f) == ck->n &&
       fread(ck->R, sizeof(double), ck->nsave, f) == ck->nsave &&
       fread(ck->psi, sizeof(double), ck->nsave, f) == ck->nsave &&
       (!keep || fread(ck->phase, sizeof(double), ck->n * ck->nsave, f) == ck->n * ck->nsave) &&
       fread(&sum, sizeof sum, 1, f) == 1 && fgetc(f) == EOF;
  fclose(f);
  if (!ok) return 0;
  uint64_t h = es_cells_hash(es_cells_hash(es_cells_hash(0, m, 8), head, sizeof head), th, sizeof th);
  h = es_cells_hash(h, &steps, sizeof steps);
  h = es_cells_hash(h, ck->phi, ck->n * sizeof(double));
  h = es_cells_hash(h, ck->R, ck->nsave * sizeof(double));
  h = es_cells_hash(h, ck->psi, ck->nsave * sizeof(double));
  if (keep) h = es_cells_hash(h, ck->phase, ck->n * ck->nsave * sizeof(double));
  if (h != sum) return 0;
  ck->t = th[0], ck->h = th[1], ck->steps = steps, ck->saved = saved;
  return 1;
}

es_status es_cells_checkpoint_store(const char *dir, const es_cells_checkpoint *ck, es_err *err) {
  char path[ES_ATOMIC_PATH];
  ck_path(dir, path, sizeof path);
  int keep = ck->phase != NULL;
  uint64_t head[5] = {ck->key, ck->n, ck->nsave, ck->saved, (uint64_t)keep};
  double th[2] = {ck->t, ck->h};
  long steps = ck->steps;
  uint64_t h = es_cells_hash(es_cells_hash(es_cells_hash(0, ck_magic, 8), head, sizeof head), th, sizeof th);
  h = es_cells_hash(h, &steps, sizeof steps);
  h = es_cells_hash(h, ck->phi, ck->n * sizeof(double));
  h = es_cells_hash(h, ck->R, ck->nsave * sizeof(double));
  h = es_cells_hash(h, ck->psi, ck->nsave * sizeof(double));
  if (keep) h = es_cells_hash(h, ck->phase, ck->n * ck->nsave * sizeof(double));
  es_atomic a;
  FILE *f;
  es_status s = es_atomic_begin_stream(&a, path, "--checkpoint", NULL, &f, err);
  if (s != ES_OK) return s;
  fwrite(ck_magic, 1, 8, f);
  fwrite(head, sizeof head, 1, f);
  fwrite(th, sizeof th, 1, f);
  fwrite(&steps, sizeof steps, 1, f);
  fwrite(ck->phi, sizeof(double), ck->n, f);
  fwrite(ck->R, sizeof(double), ck->nsave, f);
  fwrite(ck->psi, sizeof(double), ck->nsave, f);
  if (keep) fwrite(ck->phase, sizeof(double), ck->n * ck->nsave, f);
  fwrite(&h, sizeof h, 1, f);
  s = es_atomic_commit(&a, err);
  es_atomic_abort(&a);
  return s;
}

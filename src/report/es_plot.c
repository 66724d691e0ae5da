#include "es_plot.h"
#include "es_atomic.h"

#include <cairo-pdf.h>
#include <cairo.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* ---- text columns ---------------------------------------------------------- */

static es_status write_status(FILE *out, const char *fn, es_err *err) {
  if (fflush(out) != 0 || ferror(out))
    return es_err_set(err, ES_EFAIL, fn, "write error: %s", strerror(errno));
  return ES_OK;
}

/* Reads a 1-D dataset; a 2-D one is an input error here. */
static es_status read_1d(es_h5 *h, const char *name, double **v, size_t *n, es_err *err) {
  size_t dims[2];
  int rank = 0;
  es_status s = es_h5_read_double(h, name, v, dims, &rank, err);
  if (s != ES_OK) return s;
  if (rank != 1) {
    free(*v);
    *v = NULL;
    return es_err_set(err, ES_EINVAL, "es_plot", "'%s': dataset '%s' is %zu x %zu, not 1-D",
                      es_h5_path(h), name, dims[0], dims[1]);
  }
  *n = dims[0];
  return ES_OK;
}

es_status es_plot_columns(FILE *out, es_h5 *h, const char *const *names, int n, es_err *err) {
  const char *fn = "es_plot_columns";
  if (n < 1) return es_err_set(err, ES_EINVAL, fn, "no dataset named");
  double **col = calloc((size_t)n, sizeof *col);
  if (!col) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  size_t len = 0;
  es_status s = ES_OK;
  for (int k = 0; k < n && s == ES_OK; k++) {
    size_t m;
    s = read_1d(h, names[k], &col[k], &m, err);
    if (s == ES_OK && k > 0 && m != len)
      s = es_err_set(err, ES_EINVAL, fn, "'%s': '%s' has %zu elements but '%s' has %zu",
                     es_h5_path(h), names[k], m, names[0], len);
    len = m;
  }
  if (s == ES_OK) {
    fprintf(out, "#");
    for (int k = 0; k < n; k++) fprintf(out, " %s", names[k]);
    fprintf(out, "\n");
    for (size_t i = 0; i < len; i++)
      for (int k = 0; k < n; k++) fprintf(out, "%.17g%c", col[k][i], k + 1 < n ? ' ' : '\n');
    s = write_status(out, fn, err);
  }
  for (int k = 0; k < n; k++) free(col[k]);
  free(col);
  return s;
}

/* Reads axes x (n1), y (n2) and a field z (n1 x n2), checking the shapes. */
static es_status read_grid(es_h5 *h, const char *x, const char *y, const char *z,
                           double **xv, double **yv, double **zv, size_t *n1, size_t *n2,
                           es_err *err) {
  const char *fn = "es_plot_grid";
  size_t dims[2];
  int rank = 0;
  *xv = *yv = *zv = NULL;
  es_status s = read_1d(h, x, xv, n1, err);
  if (s == ES_OK) s = read_1d(h, y, yv, n2, err);
  if (s == ES_OK) s = es_h5_read_double(h, z, zv, dims, &rank, err);
  if (s == ES_OK && (rank != 2 || dims[0] != *n1 || dims[1] != *n2))
    s = es_err_set(err, ES_EINVAL, fn, "'%s': '%s' is %zu x %zu, expected %zu x %zu (%s x %s)",
                   es_h5_path(h), z, dims[0], rank == 2 ? dims[1] : 1, *n1, *n2, x, y);
  if (s != ES_OK) {
    free(*xv);
    free(*yv);
    free(*zv);
    *xv = *yv = *zv = NULL;
  }
  return s;
}

es_status es_plot_grid(FILE *out, es_h5 *h, const char *x, const char *y, const char *z,
                       es_err *err) {
  return es_plot_grid_multi(out, h, x, y, &z, 1, err);
}

es_status es_plot_grid_multi(FILE *out, es_h5 *h, const char *x, const char *y,
                             const char *const *z, int nz, es_err *err) {
  if (nz < 1) return es_err_set(err, ES_EINVAL, "es_plot_grid", "no field to print");
  double *xv = NULL, *yv = NULL, **zv = calloc((size_t)nz, sizeof *zv);
  size_t n1 = 0, n2 = 0;
  if (!zv) return es_err_set(err, ES_ENOMEM, "es_plot_grid", "out of memory");
  es_status s = ES_OK;
  for (int k = 0; s == ES_OK && k < nz; k++) {
    double *xk, *yk;
    size_t m1, m2;
    s = read_grid(h, x, y, z[k], &xk, &yk, &zv[k], &m1, &m2, err);
    if (s != ES_OK) break;
    if (k == 0) {
      xv = xk, yv = yk, n1 = m1, n2 = m2;
    } else {
      free(xk);
      free(yk);
    }
  }
  if (s == ES_OK) {
    fprintf(out, "# %s %s", x, y);
    for (int k = 0; k < nz; k++) fprintf(out, " %s", z[k]);
    fprintf(out, "\n");
    for (size_t i = 0; i < n1; i++) {
      for (size_t j = 0; j < n2; j++) {
        fprintf(out, "%.17g %.17g", xv[i], yv[j]);
        for (int k = 0; k < nz; k++) fprintf(out, " %.17g", zv[k][i * n2 + j]);
        fprintf(out, "\n");
      }
      fprintf(out, "\n");
    }
    s = write_status(out, "es_plot_grid", err);
  }
  free(xv);
  free(yv);
  for (int k = 0; k < nz; k++) free(zv[k]);
  free(zv);
  return s;
}

es_status es_plot_attr(FILE *out, es_h5 *h, const char *name, es_err *err) {
  double v;
  es_status s = es_h5_read_attr_double(h, "/", name, &v, err);
  if (s != ES_OK)
    return es_err_set(err, ES_EINVAL, "es_plot_attr",
                      "'%s': no numeric root attribute '%s'", es_h5_path(h), name);
  fprintf(out, "%.17g\n", v);
  return write_status(out, "es_plot_attr", err);
}

/* ---- Fig. 3 colours ----------------------------------------------------------- */

double es_plot_strength(double dg, double dg_max, double decades) {
  if (!(dg > 0) || !(dg_max > 0) || !(decades > 0)) return 0.0;
  double s = 1.0 + log10(dg / dg_max) / decades;
  return s < 0 ? 0.0 : s > 1 ? 1.0 : s;
}

void es_plot_state_rgb(int state, double dg, double dg_max, double decades,
                       unsigned char rgb[3]) {
  /* Full-strength hues: a saturated blue and red that stay apart when
   * printed in grey (different luminance). */
  static const double blue[3] = {0.05, 0.25, 0.80}, red[3] = {0.85, 0.08, 0.06};
  const double *c;
  if (state == ES_STATE_IN_PHASE) c = blue;
  else if (state == ES_STATE_ANTI_PHASE) c = red;
  else if (state == ES_STATE_MULTISTABLE) {
    /* one flat hue, apart from blue, red, black and the grey of "missing":
     * the state itself is the message, not its strength */
    rgb[0] = ES_PLOT_MULTISTABLE_R;
    rgb[1] = ES_PLOT_MULTISTABLE_G;
    rgb[2] = ES_PLOT_MULTISTABLE_B;
    return;
  } else {
    unsigned char v = state == ES_STATE_INTERMEDIATE ? 0 : 160;
    rgb[0] = rgb[1] = rgb[2] = v;
    return;
  }
  double t = ES_PLOT_TINT_MIN + (1.0 - ES_PLOT_TINT_MIN) * es_plot_strength(dg, dg_max, decades);
  for (int k = 0; k < 3; k++) rgb[k] = (unsigned char)lround(255.0 * (1.0 + (c[k] - 1.0) * t));
}

es_status es_plot_statemap_rgb(FILE *out, es_h5 *h, double dg_max, double decades, int nleg,
                               es_err *err) {
  const char *fn = "es_plot_statemap_rgb";
  if (!(decades > 0)) return es_err_set(err, ES_EINVAL, fn, "--decades: must be > 0");
  if (nleg < 2) return es_err_set(err, ES_EINVAL, fn, "legend needs at least 2 columns");
  double *t1, *t2, *dg, *st = NULL;
  size_t n1, n2, dims[2];
  int rank = 0;
  es_status s = read_grid(h, "/theta1", "/theta2", "/dGamma", &t1, &t2, &dg, &n1, &n2, err);
  if (s != ES_OK) return s;
  s = es_h5_read_double(h, "/state", &st, dims, &rank, err);
  if (s == ES_OK && (rank != 2 || dims[0] != n1 || dims[1] != n2))
    s = es_err_set(err, ES_EINVAL, fn, "'%s': /state is not %zu x %zu", es_h5_path(h), n1, n2);
  if (s == ES_OK) {
    long count[5] = {0};
    double file_max = 0.0;
    for (size_t k = 0; k < n1 * n2; k++) {
      int state = (int)st[k];
      count[state >= 0 && state <= 3 ? state : 4]++;
      if (state <= ES_STATE_ANTI_PHASE && state >= 0 && dg[k] > file_max) file_max = dg[k];
    }
    if (!(dg_max > 0)) dg_max = file_max;
    fprintf(out,
            "# state map of %s: dGamma_max = %.6g, decades = %g (colour strength "
            "1 + log10(dGamma/dGamma_max)/decades)\n# cells: in-phase %ld, anti-phase %ld, "
            "intermediate %ld, other %ld\n",
            es_h5_path(h), dg_max, decades, count[0], count[1], count[2], count[4]);
    /* only when present: fig3.gp draws the legend entry from this line */
    if (count[3]) fprintf(out, "# multistable cells: %ld\n", count[3]);
    unsigned char c[3];
    for (size_t i = 0; i < n1; i++) {
      for (size_t j = 0; j < n2; j++) {
        es_plot_state_rgb((int)st[i * n2 + j], dg[i * n2 + j], dg_max, decades, c);
        fprintf(out, "%.17g %.17g %d %d %d\n", t1[i], t2[j], c[0], c[1], c[2]);
      }
      fprintf(out, "\n");
    }
    fprintf(out, "\n# legend: log10(dGamma) row r g b\n");
    for (int row = 0; row < 3; row++) {
      for (int k = 0; k < nleg; k++) {
        double x = log10(dg_max) - decades * (1.0 - (double)k / (nleg - 1));
        es_plot_state_rgb(row, pow(10.0, x), dg_max, decades, c);
        fprintf(out, "%.17g %d %d %d %d\n", x, row, c[0], c[1], c[2]);
      }
      fprintf(out, "\n");
    }
    s = write_status(out, fn, err);
  }
  free(t1);
  free(t2);
  free(dg);
  free(st);
  return s;
}

/* ---- reproducible dates -------------------------------------------------------- */

es_status es_plot_source_date(char iso[32], char pdf[32], es_err *err) {
  const char *fn = "es_plot_source_date";
  long long epoch = ES_PLOT_FIXED_EPOCH;
  const char *env = getenv("SOURCE_DATE_EPOCH");
  if (env && *env) {
    char *end;
    errno = 0;
    epoch = strtoll(env, &end, 10);
    if (*end || errno || epoch < 0 || epoch > 253402300799LL)
      return es_err_set(err, ES_EINVAL, fn,
                        "SOURCE_DATE_EPOCH: '%s' is not a number of seconds in 1970..9999",
                        env);
  }
  time_t t = (time_t)epoch;
  struct tm tm;
  if (!gmtime_r(&t, &tm)) return es_err_set(err, ES_EFAIL, fn, "gmtime failed");
  strftime(iso, 32, "%Y-%m-%dT%H:%M:%SZ", &tm);
  strftime(pdf, 32, "D:%Y%m%d%H%M%S", &tm);
  return ES_OK;
}

/* Replaces the string after every `key` (PDF literal "(...)"). */
static es_status replace_dates(char *buf, size_t n, const char *key, const char *pdf16,
                               int *count, es_err *err) {
  const char *fn = "es_plot_pdf_set_date";
  size_t kl = strlen(key);
  for (size_t i = 0; i + kl < n; i++) {
    if (memcmp(buf + i, key, kl)) continue;
    size_t j = i + kl;
    while (j < n && (buf[j] == ' ' || buf[j] == '\n' || buf[j] == '\r')) j++;
    if (j >= n || buf[j] != '(') continue; /* e.g. an indirect reference */
    size_t k = j + 1;
    while (k < n && buf[k] != ')') k++;
    if (k >= n) return es_err_set(err, ES_EFAIL, fn, "%s string is not terminated", key);
    size_t len = k - j - 1;
    const char *zone;
    if (len == 16) zone = "";
    else if (len == 17) zone = "Z";
    else if (len == 22) zone = "+00'00";
    else if (len == 23) zone = "+00'00'";
    else
      return es_err_set(err, ES_EFAIL, fn,
                        "%s string of unexpected length %zu (cannot keep offsets)", key, len);
    memcpy(buf + j + 1, pdf16, 16);
    memcpy(buf + j + 17, zone, len - 16);
    (*count)++;
    i = k;
  }
  return ES_OK;
}

es_status es_plot_pdf_set_date(const char *path, const char *pdf16, int *count, es_err *err) {
  const char *fn = "es_plot_pdf_set_date";
  *count = 0;
  if (strlen(pdf16) != 16 || strncmp(pdf16, "D:", 2))
    return es_err_set(err, ES_EINVAL, fn, "date '%s' is not of the form D:YYYYMMDDHHMMSS",
                      pdf16);
  FILE *f; /* dated in place (ES_ATOMIC_OWN); a regular file of at most 1 GiB */
  if (es_atomic_input(path, "PDF file", 1LL << 30, ES_ATOMIC_OWN, &f, err) != ES_OK)
    return err->status;
  char *buf = NULL;
  size_t n = 0, cap = 0;
  for (;;) {
    if (n == cap) {
      cap = cap ? 2 * cap : 1 << 16;
      char *nb = realloc(buf, cap);
      if (!nb) {
        free(buf);
        fclose(f);
        return es_err_set(err, ES_ENOMEM, fn, "out of memory");
      }
      buf = nb;
    }
    size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0) break;
  }
  int bad = ferror(f);
  fclose(f);
  es_status s = ES_OK;
  if (bad) s = es_err_set(err, ES_EFAIL, fn, "read error on '%s'", path);
  else if (n < 5 || memcmp(buf, "%PDF-", 5))
    s = es_err_set(err, ES_EINVAL, fn, "'%s' is not a PDF file", path);
  if (s == ES_OK) s = replace_dates(buf, n, "/CreationDate", pdf16, count, err);
  if (s == ES_OK) s = replace_dates(buf, n, "/ModDate", pdf16, count, err);
  if (s == ES_OK && *count == 0)
    s = es_err_set(err, ES_EFAIL, fn, "'%s' has no /CreationDate or /ModDate string", path);
  es_atomic out;
  FILE *o = NULL;
  if (s == ES_OK) s = es_atomic_begin_stream(&out, path, "PDF file", NULL, &o, err);
  if (s == ES_OK) {
    errno = 0;
    if (fwrite(buf, 1, n, o) != n) s = es_atomic_write_error(&out, errno, err);
    if (s == ES_OK) s = es_atomic_commit(&out, err);
    es_atomic_abort(&out);
  }
  free(buf);
  return s;
}

/* ---- Fig. 1: geometry schematic ------------------------------------------------- */

/* Drawing frame: the region [X0, X1] x [Y0, Y1] of the substrate (µm) is
 * mapped to points at SCALE pt/µm, y up. */
enum { FIG1_FONT_MAIN = 14, FIG1_FONT_SUB = 10 };
typedef struct {
  cairo_t *cr;
  double x0, y1, scale;
} frame;

static double px(const frame *f, double x) { return (x - f->x0) * f->scale; }
static double py(const frame *f, double y) { return (f->y1 - y) * f->scale; }

/* Straight arrow in device coordinates with a filled head at (x1, y1). */
static void arrow(cairo_t *cr, double x0, double y0, double x1, double y1, double head) {
  double dx = x1 - x0, dy = y1 - y0, len = hypot(dx, dy);
  if (len <= 0) return;
  double ux = dx / len, uy = dy / len;
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1 - 0.8 * head * ux, y1 - 0.8 * head * uy);
  cairo_stroke(cr);
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, x1 - head * ux - 0.38 * head * uy, y1 - head * uy + 0.38 * head * ux);
  cairo_line_to(cr, x1 - head * ux + 0.38 * head * uy, y1 - head * uy - 0.38 * head * ux);
  cairo_close_path(cr);
  cairo_fill(cr);
}

/* The extents of a label's symbol (em) and subscript (es, zero without one). */
static void label_extents(cairo_t *cr, const char *main, const char *sub,
                          cairo_text_extents_t *em, cairo_text_extents_t *es) {
  memset(es, 0, sizeof *es);
  cairo_select_font_face(cr, "DejaVu Serif", CAIRO_FONT_SLANT_ITALIC, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, FIG1_FONT_MAIN);
  cairo_text_extents(cr, main, em);
  if (sub) {
    cairo_select_font_face(cr, "DejaVu Serif", CAIRO_FONT_SLANT_NORMAL,
                           CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, FIG1_FONT_SUB);
    cairo_text_extents(cr, sub, es);
  }
}

/* Italic symbol with an optional subscript, centred at (x, y) (device). */
static void label(cairo_t *cr, double x, double y, const char *main, const char *sub) {
  cairo_text_extents_t em, es;
  label_extents(cr, main, sub, &em, &es);
  double w = em.x_advance + (sub ? es.x_advance + 0.5 : 0);
  double bx = x - 0.5 * w, by = y + 0.35 * FIG1_FONT_MAIN;
  cairo_select_font_face(cr, "DejaVu Serif", CAIRO_FONT_SLANT_ITALIC, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, FIG1_FONT_MAIN);
  cairo_move_to(cr, bx, by);
  cairo_show_text(cr, main);
  if (sub) {
    cairo_select_font_face(cr, "DejaVu Serif", CAIRO_FONT_SLANT_NORMAL,
                           CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, FIG1_FONT_SUB);
    cairo_move_to(cr, bx + em.x_advance + 0.5, by + 0.3 * FIG1_FONT_SUB);
    cairo_show_text(cr, sub);
  }
}

/* Width and height (device) of what label() draws. */
static void label_size(cairo_t *cr, const char *main, const char *sub, double *w, double *h) {
  cairo_text_extents_t em, es;
  label_extents(cr, main, sub, &em, &es);
  *w = em.x_advance + (sub ? es.x_advance + 0.5 : 0);
  *h = FIG1_FONT_MAIN + (sub ? 0.3 * FIG1_FONT_SUB : 0);
}

static void plain_text(cairo_t *cr, double x, double y, const char *text) {
  cairo_text_extents_t e;
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11);
  cairo_text_extents(cr, text, &e);
  cairo_move_to(cr, x - 0.5 * e.x_advance, y + 0.35 * 11);
  cairo_show_text(cr, text);
}

/* Radius (µm) of the θ arcs: beyond the body's tip and the pole's dot, so
 * that the arrowhead lands on the bare cell axis. */
static double fig1_arc_radius(const es_plot_geometry *g) { return 0.5 * g->l + 1.2 * g->sigma; }

/* One cell: elongated body, the two Gaussian poles at ±l/2 along e, and the
 * contractile pole forces (the cell pulls the substrate inwards). */
static void draw_cell(const frame *f, const es_plot_geometry *g, double cx, double theta,
                      const char *fsub) {
  cairo_t *cr = f->cr;
  double ex = cos(theta), ey = sin(theta), s = f->scale;
  /* the body is l long, pole to pole (l is the cell length of the model;
   * the poles sit at its ends) */
  double a = 0.5 * g->l, b = 0.3 * g->l;
  /* cell axis, extended beyond the body and the θ arc: the reference of θ */
  double ext = fig1_arc_radius(g) + 2.5 - a;
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  cairo_set_line_width(cr, 0.8);
  double dash[] = {4.0, 3.0};
  cairo_set_dash(cr, dash, 2, 0);
  cairo_move_to(cr, px(f, cx - (a + ext) * ex), py(f, -(a + ext) * ey));
  cairo_line_to(cr, px(f, cx + (a + ext) * ex), py(f, (a + ext) * ey));
  cairo_stroke(cr);
  cairo_set_dash(cr, NULL, 0, 0);
  /* body */
  cairo_save(cr);
  cairo_translate(cr, px(f, cx), py(f, 0));
  cairo_rotate(cr, -theta);
  cairo_scale(cr, a * s, b * s);
  cairo_arc(cr, 0, 0, 1, 0, 2 * M_PI);
  cairo_restore(cr);
  cairo_set_source_rgba(cr, 0.98, 0.84, 0.70, 0.85);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.62, 0.32, 0.16);
  cairo_set_line_width(cr, 1.2);
  cairo_stroke(cr);
  /* poles: radial gradients sampling the Gaussian e^{-r²/2σ²} out to 2.5σ */
  for (int sg = -1; sg <= 1; sg += 2) {
    double qx = px(f, cx + sg * 0.5 * g->l * ex), qy = py(f, sg * 0.5 * g->l * ey);
    double R = 2.2 * g->sigma * s;
    cairo_pattern_t *pat = cairo_pattern_create_radial(qx, qy, 0, qx, qy, R);
    for (int k = 0; k <= 10; k++) {
      double r = 2.2 * k / 10.0;
      cairo_pattern_add_color_stop_rgba(pat, k / 10.0, 0.80, 0.10, 0.12,
                                        0.75 * exp(-0.5 * r * r));
    }
    cairo_set_source(cr, pat);
    cairo_arc(cr, qx, qy, R, 0, 2 * M_PI);
    cairo_fill(cr);
    cairo_pattern_destroy(pat);
    /* pole force on the substrate: towards the centre (contraction) */
    cairo_set_source_rgb(cr, 0.10, 0.10, 0.10);
    cairo_set_line_width(cr, 1.6);
    double tip = 0.5 * g->l - 1.15 * g->sigma;
    arrow(cr, qx, qy, px(f, cx + sg * tip * ex), py(f, sg * tip * ey), 7.0);
    cairo_arc(cr, qx, qy, 1.8, 0, 2 * M_PI);
    cairo_fill(cr);
  }
  /* force label beside the + pole's arrow (at its middle, off the axis on
   * the side away from the x axis) */
  double mid = 0.5 * (0.5 * g->l + (0.5 * g->l - 1.15 * g->sigma));
  double nx = -ey, ny = ex, side = (ny >= 0 ? 1.0 : -1.0) * 0.42 * b;
  label(cr, px(f, cx + mid * ex + side * nx), py(f, mid * ey + side * ny), "F", fsub);
  /* centre */
  cairo_arc(cr, px(f, cx), py(f, 0), 2.2, 0, 2 * M_PI);
  cairo_fill(cr);
}

/* θ arc from the x direction to the cell axis, with an arrowhead. */
static void draw_angle(const frame *f, double cx, double theta, double rho, const char *sub) {
  cairo_t *cr = f->cr;
  double r = rho * f->scale, X = px(f, cx), Y = py(f, 0);
  cairo_set_source_rgb(cr, 0.05, 0.25, 0.65);
  cairo_set_line_width(cr, 1.2);
  double back = 6.0 / r; /* leave room for the head */
  cairo_new_path(cr);
  cairo_arc_negative(cr, X, Y, r, 0, -(theta - back));
  cairo_stroke(cr);
  double tx = X + r * cos(theta), ty = Y - r * sin(theta);
  double bx = X + r * cos(theta - back), by = Y - r * sin(theta - back);
  arrow(cr, bx, by, tx, ty, 7.0);
  double lr = r + 11.0, mid = 0.5 * theta;
  label(cr, X + lr * cos(mid), Y - lr * sin(mid), "\xce\xb8", sub); /* θ */
}

/* Dimension line between device points p and q, offset already applied,
 * with extension ticks and a centred label on the side (nx, ny). */
static void dimension(cairo_t *cr, double x0, double y0, double x1, double y1, double nx,
                      double ny, const char *main, const char *sub) {
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 0.9);
  double mx = 0.5 * (x0 + x1), my = 0.5 * (y0 + y1);
  arrow(cr, mx, my, x0, y0, 7.0);
  arrow(cr, mx, my, x1, y1, 7.0);
  /* the label's box clear of the line: its extent along the normal, plus a gap */
  double lw, lh;
  label_size(cr, main, sub, &lw, &lh);
  double off = 0.5 * lw * fabs(nx) + 0.5 * lh * fabs(ny) + 3.0;
  label(cr, mx + off * nx, my + off * ny, main, sub);
}

static void draw_fig1(cairo_t *cr, const es_plot_geometry *g, double w, double h,
                      double scale, double x0, double y1) {
  frame f = {cr, x0, y1, scale};
  double d = g->d, l = g->l;
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr); /* the whole surface, including a partial last pixel */
  /* the elastic substrate the cells sit on: a tinted sheet under everything */
  cairo_set_source_rgb(cr, 0.93, 0.95, 0.97);
  cairo_rectangle(cr, 4, 4, w - 8, h - 8);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.72, 0.77, 0.83);
  cairo_set_line_width(cr, 0.8);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.35, 0.40, 0.48);
  {
    cairo_text_extents_t e;
    const char *t = "elastic substrate (E, \xce\xbd)"; /* ν */
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 10);
    cairo_text_extents(cr, t, &e);
    cairo_move_to(cr, w - 10 - e.x_advance, h - 10);
    cairo_show_text(cr, t);
  }
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  /* d dimension below the cells, with extension lines from the centres */
  double yd = -0.5 * l - 2.6 * g->sigma;
  cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
  cairo_set_line_width(cr, 0.6);
  for (int i = 0; i < 2; i++) {
    cairo_move_to(cr, px(&f, i * d), py(&f, -0.15 * l));
    cairo_line_to(cr, px(&f, i * d), py(&f, yd - 2));
  }
  cairo_stroke(cr);
  dimension(cr, px(&f, 0), py(&f, yd), px(&f, d), py(&f, yd), 0, -1, "d", NULL);
  /* x axis through both centres */
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 0.9);
  arrow(cr, px(&f, -0.5 * l - 2.2 * g->sigma), py(&f, 0), px(&f, d + 0.5 * l + 3 * g->sigma),
        py(&f, 0), 8.0);
  label(cr, px(&f, d + 0.5 * l + 3 * g->sigma) + 2, py(&f, 0) - 12, "x", NULL);
  draw_cell(&f, g, 0.0, g->theta1, "1");
  draw_cell(&f, g, d, g->theta2, "2");
  draw_angle(&f, 0.0, g->theta1, fig1_arc_radius(g), "1");
  draw_angle(&f, d, g->theta2, fig1_arc_radius(g), "2");
  /* l: pole-to-pole length of cell 1, offset to its upper left */
  double e1x = cos(g->theta1), e1y = sin(g->theta1), nx = -e1y, ny = e1x, off = 1.9 * g->sigma;
  double ax = -0.5 * l * e1x + off * nx, ay = -0.5 * l * e1y + off * ny;
  double bx = 0.5 * l * e1x + off * nx, by = 0.5 * l * e1y + off * ny;
  /* extension lines from the pole centres to just beyond the dimension line */
  cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
  cairo_set_line_width(cr, 0.6);
  for (int sg = -1; sg <= 1; sg += 2) {
    double qx = sg * 0.5 * l * e1x, qy = sg * 0.5 * l * e1y, gap = 0.35 * g->sigma;
    cairo_move_to(cr, px(&f, qx + gap * nx), py(&f, qy + gap * ny));
    cairo_line_to(cr, px(&f, qx + (off + 0.4 * g->sigma) * nx),
                  py(&f, qy + (off + 0.4 * g->sigma) * ny));
  }
  cairo_stroke(cr);
  dimension(cr, px(&f, ax), py(&f, ay), px(&f, bx), py(&f, by), nx, -ny, "l", "cell");
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  plain_text(cr, px(&f, 0), py(&f, 0.5 * l + 2.6 * g->sigma), "cell 1");
  plain_text(cr, px(&f, d), py(&f, 0.5 * l + 2.6 * g->sigma), "cell 2");
}

static es_status cairo_check(cairo_status_t st, const char *what, es_err *err) {
  if (st == CAIRO_STATUS_SUCCESS) return ES_OK;
  return es_err_set(err, ES_EFAIL, "es_plot_fig1", "%s: %s", what,
                    cairo_status_to_string(st));
}


es_status es_plot_fig1(const es_plot_geometry *g, const char *pdf_path, const char *png_path,
                       double dpi, es_err *err) {
  const char *fn = "es_plot_fig1";
  if (!(g->l > 0 && g->sigma > 0 && g->d > g->l))
    return es_err_set(err, ES_EINVAL, fn, "geometry needs l > 0, sigma > 0, d > l");
  if (!(dpi >= 50 && dpi <= 2400)) return es_err_set(err, ES_EINVAL, fn, "--dpi: not in 50..2400");
  /* Region drawn (µm): the two cells with their poles and the labels. */
  double x0 = -0.5 * g->l - 3.2 * g->sigma, x1 = g->d + 0.5 * g->l + 4.4 * g->sigma;
  double y0 = -0.5 * g->l - 4.2 * g->sigma, y1 = 0.5 * g->l + 3.4 * g->sigma;
  double scale = 440.0 / (x1 - x0); /* 440 pt ≈ 6.1 in wide */
  double w = (x1 - x0) * scale, h = (y1 - y0) * scale;
  char iso[32], pdfd[32];
  es_status s = es_plot_source_date(iso, pdfd, err);
  (void)iso;
  es_atomic out;
  if (s == ES_OK && pdf_path) s = es_atomic_begin(&out, pdf_path, "-o/--output", NULL, err);
  if (s == ES_OK && pdf_path) {
    cairo_surface_t *sf = cairo_pdf_surface_create(out.tmp, w, h);
    /* Not CAIRO_PDF_METADATA_CREATE_DATE: cairo 1.16 writes that one without
     * the "D:" prefix a PDF date needs ("(20260101000000Z)"). Its own
     * stamp (the current time, "D:...Z" or "D:...+HH'mm'") is overwritten
     * below with the same-length fixed date, as bin/pdfdate does. */
    cairo_pdf_surface_set_metadata(sf, CAIRO_PDF_METADATA_TITLE,
                                   "elastosync Fig. 1: geometry of two force dipoles");
    cairo_t *cr = cairo_create(sf);
    draw_fig1(cr, g, w, h, scale, x0, y1);
    s = cairo_check(cairo_status(cr), "drawing", err);
    cairo_destroy(cr);
    cairo_surface_finish(sf);
    if (s == ES_OK) s = cairo_check(cairo_surface_status(sf), pdf_path, err);
    cairo_surface_destroy(sf);
    int n;
    if (s == ES_OK) s = es_plot_pdf_set_date(out.tmp, pdfd, &n, err);
    if (s == ES_OK) s = es_atomic_commit(&out, err);
    es_atomic_abort(&out);
  }
  if (s == ES_OK && png_path) {
    double z = dpi / 72.0;
    cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)ceil(w * z),
                                                     (int)ceil(h * z));
    cairo_t *cr = cairo_create(sf);
    cairo_scale(cr, z, z);
    draw_fig1(cr, g, w, h, scale, x0, y1);
    s = cairo_check(cairo_status(cr), "drawing", err);
    cairo_destroy(cr);
    if (s == ES_OK) s = es_atomic_begin(&out, png_path, "-o/--output", NULL, err);
    if (s == ES_OK) {
      s = cairo_check(cairo_surface_write_to_png(sf, out.tmp), png_path, err);
      if (s == ES_OK) s = es_atomic_commit(&out, err);
      es_atomic_abort(&out);
    }
    cairo_surface_destroy(sf);
  }
  return s;
}

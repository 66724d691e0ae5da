/* es_plot: helpers of the figure programs (bin/h5cols, bin/fig1,
 * bin/pdfdate): HDF5 datasets as gnuplot text columns, the state-map colour
 * scale of Fig. 3, reproducible PDF dates and the Fig. 1 schematic (cairo). */
#ifndef ES_PLOT_H
#define ES_PLOT_H

#include <stdio.h>

#include "es_error.h"
#include "es_gamma.h"
#include "es_h5.h"

/* ---- text columns (gnuplot input) ---------------------------------------- */

/* Prints the 1-D datasets names[0..n-1] side by side, one row per element,
 * %.17g. All must be 1-D and of the same length (else ES_EINVAL). */
es_status es_plot_columns(FILE *out, es_h5 *h, const char *const *names, int n,
                          es_err *err);
/* Prints "x y z" lines for a 2-D dataset z (n1 x n2) over the axes x (n1) and
 * y (n2), a blank line after each x row (gnuplot grid/pm3d input). */
es_status es_plot_grid(FILE *out, es_h5 *h, const char *x, const char *y, const char *z,
                       es_err *err);
/* The same with nz >= 1 fields z[0..nz-1] of one shape: "x y z1 z2 ..." lines
 * (Fig. 5 compares maps cell by cell). */
es_status es_plot_grid_multi(FILE *out, es_h5 *h, const char *x, const char *y,
                             const char *const *z, int nz, es_err *err);
/* Prints one numeric root attribute, %.17g. */
es_status es_plot_attr(FILE *out, es_h5 *h, const char *name, es_err *err);

/* ---- Fig. 3 colours ------------------------------------------------------- */

/* Colour strength s in [0, 1] of a coupling amplitude on a logarithmic scale
 * spanning `decades` below dg_max: s = 1 + log10(dg/dg_max)/decades, clamped
 * (s = 0 for dg <= 0 or NaN). */
double es_plot_strength(double dg, double dg_max, double decades);
/* RGB (0..255) of one state-map cell: in-phase blue, anti-phase red, mixed
 * with white by the strength (lighter = weaker; the weakest still carries a
 * tint of ES_PLOT_TINT_MIN so that blue and red stay distinguishable);
 * intermediate black; multistable (several distinct stable locks) a flat
 * purple; any other state (missing) mid grey. */
#define ES_PLOT_TINT_MIN 0.12
#define ES_PLOT_MULTISTABLE_R 150
#define ES_PLOT_MULTISTABLE_G 60
#define ES_PLOT_MULTISTABLE_B 200
void es_plot_state_rgb(int state, double dg, double dg_max, double decades,
                       unsigned char rgb[3]);
/* Prints the state map of a bin/statemap file as gnuplot rgbimage data:
 * block 0 "theta1 theta2 r g b", then (after two blank lines) block 1, the
 * legend "log10(dGamma) row r g b" with row 0 in-phase, 1 anti-phase, 2
 * intermediate (nleg columns spanning the scale). dg_max <= 0 or NaN: the
 * largest ΔΓ of the file. */
es_status es_plot_statemap_rgb(FILE *out, es_h5 *h, double dg_max, double decades,
                               int nleg, es_err *err);

/* ---- reproducible dates --------------------------------------------------- */

/* The date stamped into figures: SOURCE_DATE_EPOCH (seconds, decimal) if set,
 * else ES_PLOT_FIXED_EPOCH (2026-01-01T00:00:00Z). iso gets
 * "YYYY-MM-DDTHH:MM:SSZ" (cairo metadata), pdf "D:YYYYMMDDHHMMSS" (no zone). */
#define ES_PLOT_FIXED_EPOCH 1767225600L
es_status es_plot_source_date(char iso[32], char pdf[32], es_err *err);
/* Overwrites every /CreationDate and /ModDate string of a PDF with `pdf16`
 * ("D:YYYYMMDDHHMMSS") plus a UTC zone of the same length as the original
 * ("Z" or "+00'00'"), so that byte offsets (xref) stay valid. Writes via a
 * temporary file and rename. *count receives the number of strings changed;
 * none found is ES_EFAIL. */
es_status es_plot_pdf_set_date(const char *path, const char *pdf16, int *count,
                               es_err *err);

/* ---- Fig. 1 -------------------------------------------------------------- */

/* The configuration drawn in the schematic (lengths in µm, angles rad). */
typedef struct {
  double l, sigma, d, theta1, theta2;
} es_plot_geometry;
/* Writes the geometry schematic to pdf_path and png_path (either may be
 * NULL); the PNG is rendered at `dpi` for the figure's physical size. */
es_status es_plot_fig1(const es_plot_geometry *g, const char *pdf_path,
                       const char *png_path, double dpi, es_err *err);

#endif

/* es_cells: the cell table of a dish, read from a file, and the culture's
 * checkpoints (doc/culture.md §2, §9).
 * Tables (CSV, comma or tab separated, one header line):
 *  - plain: x, y [µm], theta [rad, counter-clockwise from the x axis, y up],
 *    optional l [µm], omega (frequency factor), phi0 [rad], minor [µm];
 *  - ImageJ/Fiji "Fit ellipse" results: X, Y, Major, Minor, Angle (degrees
 *    0-180, counter-clockwise as displayed from the image's x axis; the
 *    image's y axis points down, so y = -Y); lengths in the image's
 *    calibrated unit, or pixels times --pixel-size; Fiji's other
 *    measurement columns are accepted and ignored;
 *  - CellProfiler objects: AreaShape_Center_X, AreaShape_Center_Y,
 *    AreaShape_Orientation (degrees -90..90 from the x axis; the origin is
 *    the top left, an object turned counter-clockwise as displayed has a
 *    negative orientation: theta = -Orientation, y = -Center_Y),
 *    AreaShape_MajorAxisLength (and MinorAxisLength), in pixels: needs
 *    --pixel-size; the other columns of CellProfiler's measurement
 *    categories are accepted and ignored.
 * HDF5: the group /cells of a bin/culture output (datasets x, y, theta, l,
 * omega, phi0, minor).
 * A column or dataset of no known name, a value that is not a number, and
 * (via es_culture_check) NaN rows, duplicated and overlapping cells are
 * refused naming the row (ES_EINVAL). */
#ifndef ES_CELLS_H
#define ES_CELLS_H

#include <stddef.h>
#include <stdint.h>

#include "es_culture.h"
#include "es_error.h"
#include "es_h5.h"

typedef enum { ES_CELLS_PLAIN, ES_CELLS_FIJI, ES_CELLS_CELLPROFILER, ES_CELLS_HDF5 } es_cells_format;

typedef struct {
  es_cells_format format;
  size_t *row;     /* the table row (1-based, after the header) of each cell */
  int have_l, have_omega, have_phi0;
} es_cells_source;

/* Reads path (HDF5 if it starts with the HDF5 signature, else a table)
 * into c; pixel_size [µm per pixel], NAN when not given. ES_EINVAL for a
 * bad table (message naming the file, row and column), ES_EFAIL for I/O. */
es_status es_cells_read(const char *path, double pixel_size, es_culture_cells *c,
                        es_cells_source *src, es_err *err);
void es_cells_source_free(es_cells_source *src);
/* "csv", "fiji", "cellprofiler" or "hdf5". */
const char *es_cells_format_name(es_cells_format f);
/* The message for a defect es_culture_check found (cells i, j), naming the
 * rows of the table path. Returns ES_EINVAL. */
es_status es_cells_defect(const es_cells_source *src, const char *path, es_culture_defect kind,
                          size_t i, size_t j, es_err *err);
/* Writes the cells as /cells/x ... (the HDF5 table this reader takes). */
es_status es_cells_write(es_h5 *h, const es_culture_cells *c, es_err *err);

/* ---- checkpoints --------------------------------------------------------------- */
/* A run's state at a saved time: the time, the next step, steps taken, the
 * index of the last saved time, every cell's phase, and the saved records
 * so far (R at each saved time, the phases at each saved time). Written
 * atomically to DIR/culture.ckpt with a key (a hash of everything the run
 * depends on) and a checksum; a file whose key, sizes or checksum do not
 * match is not used. */
typedef struct {
  uint64_t key;
  size_t n, nsave, saved; /* cells, saved times, saved so far */
  double t, h;
  long steps;
  double *phi;   /* n */
  double *R;     /* nsave */
  double *psi;   /* nsave */
  double *phase; /* n x nsave, or NULL when phases are not kept */
} es_cells_checkpoint;

/* 1 when DIR holds a checkpoint with this key and sizes (ck's arrays, which
 * the caller allocated, filled), 0 otherwise. */
int es_cells_checkpoint_load(const char *dir, es_cells_checkpoint *ck);
es_status es_cells_checkpoint_store(const char *dir, const es_cells_checkpoint *ck, es_err *err);
/* FNV-1a over bytes, chained from h (start with 0). */
uint64_t es_cells_hash(uint64_t h, const void *data, size_t n);

#endif

/* es_import: the data of a published record (CSV/TXT tables, NumPy .npy,
 * HDF5 datasets) and of our own outputs as arrays, their comparison, and the
 * comparison manifest that pairs them (zenodo/manifest.example).
 *
 * Record spec  FILE[#SEL], FILE relative to the record directory; the format
 *   follows the extension: .csv .tsv .txt .dat (SEL: 1-based column number or
 *   header name; none: the whole numeric table), .npy (SEL: 1-based column of
 *   a 2-D array; none: the array), .h5 .hdf5 (SEL: the dataset path).
 * Ours spec    SCHEMA:FILE:/dataset or SCHEMA:FILE@attribute, FILE relative to
 *   our data directory, SCHEMA the stage that wrote it.
 * Manifest     one entry per line, '#' comments:
 *   NAME RECORD-SPEC OURS-SPEC rtol=R atol=A [overlay=NAME] [x=OURS-SPEC] [y=OURS-SPEC] */
#ifndef ES_IMPORT_H
#define ES_IMPORT_H

#include <stddef.h>

#include <stdio.h>

#include "es_error.h"
#include "es_npy.h"

/* A column (or the whole table) of a CSV/TXT file: delimiter ',', ';', tab or
 * blanks (detected from the first data line, outside quotes), '#' comment
 * lines, an optional header line of names; empty fields and nan read as NaN.
 * With ',', ';' or tab fields may be quoted as in RFC 4180 ("a,b", doubled
 * quotes for a quote, line breaks inside quotes); error messages give the
 * first line of the record. */
es_status es_import_table(const char *path, const char *column, es_array *a, es_err *err);
/* A record spec resolved against dir. */
es_status es_import_record(const char *dir, const char *spec, es_array *a, es_err *err);
/* An ours spec resolved against data_dir (through es_h5, with the schema check). */
es_status es_import_ours(const char *data_dir, const char *spec, es_array *a, es_err *err);

typedef enum {
  ES_CMP_IDENTICAL = 0, /* bit for bit (NaN where NaN) */
  ES_CMP_WITHIN = 1,    /* |rec - ours| <= atol + rtol |ours| everywhere */
  ES_CMP_DIFFERS = 2,
  ES_CMP_SHAPE = 3      /* shapes differ (after dropping unit dimensions) */
} es_cmp_class;

typedef struct {
  es_cmp_class cls;
  size_t n, nbad;          /* elements compared, elements outside tolerance */
  double max_abs, max_rel; /* max |rec - ours|, max |rec - ours|/|ours| */
  int has_factor;          /* values differ by a near-constant factor */
  double factor;           /* least-squares rec/ours */
  double factor_resid;     /* max |rec - factor ours| / max |factor ours| */
  const char *factor_name; /* a named constant the factor matches, or NULL */
} es_cmp;

/* Compares a record array with ours. The factor is reported when the shapes
 * match, the values differ, and rec = factor·ours to a residual of at most
 * max(rtol, 1e-2), with |factor - 1| above rtol, 10 residuals and 1e-6. */
void es_compare(const es_array *rec, const es_array *ours, double rtol, double atol,
                es_cmp *out);
const char *es_compare_class_name(es_cmp_class c);

typedef struct {
  char name[64];
  char record[512], ours[512];
  double rtol, atol;
  char overlay[64];
  char x[512], y[512];
  int line;
} es_zentry;

/* Parses a manifest; *entries is malloc'ed (free()). */
es_status es_import_manifest(const char *path, es_zentry **entries, int *n, es_err *err);

/* The record file of a spec (without its #selector) is readable under dir. */
int es_import_record_present(const char *dir, const char *spec);
/* Remembers the files a comparison of the n entries will read (the record
 * files there are under rec_dir, ours under data_dir) as inputs
 * (es_atomic_input), so that an output naming one (-o, --overlay) is refused
 * before anything is compared. A file that cannot be read is left to the
 * comparison, which reports it. */
void es_import_note_inputs(const es_zentry *e, int n, const char *rec_dir, const char *data_dir);
/* Overlay columns for zenodo/fig*.gp, written atomically to DIR/<overlay>.txt:
 * 1-D "x rec ours"; 2-D "x y rec ours" for the cells outside tolerance. */
es_status es_import_write_overlay(const char *dir, const es_zentry *e, const char *data,
                                  const es_array *rec, const es_array *ours, es_err *err);

/* Compares every entry of a manifest with the record in rec_dir (absent:
 * every entry "skipped: record not present", never a pass): one line each on
 * stdout, a Markdown table row each on rep (may be NULL), overlay columns
 * into ov (may be NULL); sum receives the summary line, *unreadable is set
 * when a record file could not be read (exit status 1). */
es_status es_import_compare_record(const es_zentry *e, int ne, const char *rec_dir,
                                   const char *data, FILE *rep, const char *ov, char *sum,
                                   size_t sumlen, int *unreadable, es_err *err);

#endif

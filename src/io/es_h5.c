#include "es_h5.h"

#include "es_atomic.h"
#include "es_cli.h"

#include <hdf5.h>
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct es_h5 {
  hid_t file;
  int writing;
  char path[ES_PATH_LEN];
  es_atomic out; /* writing: the temporary file and its target */
};

/* No automatic error printing, and no library shutdown at exit: after a
 * failed H5Fclose (a full disk) HDF5 1.10 crashes in its exit handler while
 * closing the file a second time. The process ends anyway. */
static void quiet_hdf5(void) {
  static int done = 0;
  if (!done) H5dont_atexit();
  done = 1;
  H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

const char *es_h5_path(const es_h5 *h) { return h->path; }

static hid_t dcpl_stable(void) {
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (dcpl >= 0) H5Pset_obj_track_times(dcpl, 0);
  return dcpl;
}

static es_status write_attr(hid_t obj, const char *name, hid_t type, const void *value,
                            es_err *err) {
  hid_t space = H5Screate(H5S_SCALAR);
  if (H5Aexists(obj, name) > 0) H5Adelete(obj, name);
  hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  herr_t st = a >= 0 ? H5Awrite(a, type, value) : -1;
  if (a >= 0) H5Aclose(a);
  H5Sclose(space);
  if (st < 0)
    return es_err_set(err, ES_EFAIL, "es_h5_attr", "cannot write attribute '%s'", name);
  return ES_OK;
}

static es_status text_attr(hid_t obj, const char *name, const char *text, es_err *err) {
  hid_t t = H5Tcopy(H5T_C_S1);
  size_t n = strlen(text);
  H5Tset_size(t, n ? n : 1);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  es_status s = write_attr(obj, name, t, n ? text : "", err);
  H5Tclose(t);
  return s;
}

static hid_t open_object(es_h5 *h, const char *object) {
  if (!object || !strcmp(object, "/")) return H5Gopen2(h->file, "/", H5P_DEFAULT);
  return H5Oopen(h->file, object, H5P_DEFAULT);
}

static void close_object(hid_t o) { H5Oclose(o); }

/* One attribute on object (a path; NULL or "/": the root): text when text
 * is not NULL, else *value of the given type. fn names the public caller. */
static es_status attr_on(es_h5 *h, const char *object, const char *name, hid_t type,
                         const void *value, const char *text, const char *fn, es_err *err) {
  hid_t o = open_object(h, object);
  if (o < 0) return es_err_set(err, ES_EFAIL, fn, "no object '%s'", object);
  es_status s = text ? text_attr(o, name, text, err) : write_attr(o, name, type, value, err);
  close_object(o);
  return s;
}

es_status es_h5_attr_double(es_h5 *h, const char *object, const char *name, double value,
                            es_err *err) {
  return attr_on(h, object, name, H5T_NATIVE_DOUBLE, &value, NULL, "es_h5_attr_double", err);
}

es_status es_h5_attr_int(es_h5 *h, const char *object, const char *name, long value,
                         es_err *err) {
  return attr_on(h, object, name, H5T_NATIVE_LONG, &value, NULL, "es_h5_attr_int", err);
}

es_status es_h5_attr_text(es_h5 *h, const char *object, const char *name, const char *text,
                          es_err *err) {
  return attr_on(h, object, name, 0, NULL, text, "es_h5_attr_text", err);
}

typedef struct {
  hid_t group;
  es_err *err;
  es_status status;
  char units[4096];
} param_ctx;

static void record_param(void *vctx, const char *key, double value, const char *text,
                         const char *unit) {
  param_ctx *c = vctx;
  if (c->status != ES_OK) return;
  if (text) c->status = text_attr(c->group, key, text, c->err);
  else c->status = write_attr(c->group, key, H5T_NATIVE_DOUBLE, &value, c->err);
  if (!text && unit && *unit) {
    size_t n = strlen(c->units);
    snprintf(c->units + n, sizeof c->units - n, "%s%s: %s", n ? ", " : "", key, unit);
  }
}

es_status es_h5_create(es_h5 **out, const char *path, const char *program,
                       const es_params *p, es_err *err) {
  const char *fn = "es_h5_create";
  quiet_hdf5();
  *out = NULL;
  if (!path || !*path)
    return es_err_set(err, ES_EINVAL, fn, "-o/--output: no output file given");
  if (strlen(path) >= ES_PATH_LEN)
    return es_err_set(err, ES_EINVAL, fn, "-o/--output: path too long");
  es_h5 *h = calloc(1, sizeof *h);
  if (!h) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  strcpy(h->path, path);
  h->file = -1;
  const char *inputs[] = {p ? p->input : NULL, p ? p->params_file : NULL, NULL};
  es_status as = es_atomic_begin(&h->out, path, "-o/--output", inputs, err);
  if (as != ES_OK) {
    free(h);
    return as;
  }
  hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
  H5Pset_obj_track_times(fcpl, 0);
  /* The 1.8 file format checksums all metadata (superblock v2, object
   * headers v2): readers then detect a damaged file instead of parsing it. */
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18);
  errno = 0;
  h->file = H5Fcreate(h->out.tmp, H5F_ACC_TRUNC, fcpl, fapl);
  int e = errno;
  H5Pclose(fapl);
  H5Pclose(fcpl);
  if (h->file < 0) {
    es_atomic_write_error(&h->out, e, err);
    es_atomic_abort(&h->out);
    free(h);
    return ES_EFAIL;
  }
  h->writing = 1;
  es_status s = ES_OK;
  hid_t root = H5Gopen2(h->file, "/", H5P_DEFAULT);
  char rev[256];
  snprintf(rev, sizeof rev, "%s", es_git_revision);
  if (s == ES_OK) s = text_attr(root, "program", program, err);
  if (s == ES_OK) s = text_attr(root, "schema", program, err);
  long sv = ES_H5_SCHEMA_VERSION;
  if (s == ES_OK) s = write_attr(root, "schema_version", H5T_NATIVE_LONG, &sv, err);
  if (s == ES_OK) s = text_attr(root, "version", es_version, err);
  if (s == ES_OK) s = text_attr(root, "git_revision", rev, err);
  if (s == ES_OK)
    s = text_attr(root, "units",
                  "lengths um, forces nN, E kPa (nN/um^2), time 1/omega, angles rad", err);
  H5Gclose(root);
  if (s == ES_OK && p) {
    hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
    H5Pset_obj_track_times(gcpl, 0);
    hid_t g = H5Gcreate2(h->file, "/parameters", H5P_DEFAULT, gcpl, H5P_DEFAULT);
    H5Pclose(gcpl);
    param_ctx c = {.group = g, .err = err, .status = g < 0 ? ES_EFAIL : ES_OK};
    if (g >= 0) {
      es_params_visit(p, record_param, &c);
      if (c.status == ES_OK) c.status = text_attr(g, "units", c.units, err);
      H5Gclose(g);
    } else {
      es_err_set(err, ES_EFAIL, fn, "cannot create /parameters");
    }
    s = c.status;
  }
  if (s != ES_OK) {
    es_h5_discard(h);
    return es_err_chain(err, fn);
  }
  *out = h;
  return ES_OK;
}

/* Creates the missing groups on the way to name ("/a/b/ds": /a, /a/b)
 * without time stamps: HDF5's create-intermediate-group property would make
 * them with the current time in their headers, and the file would differ
 * from run to run. */
static es_status make_parents(es_h5 *h, const char *name, es_err *err) {
  char path[512];
  snprintf(path, sizeof path, "%s", name);
  for (char *c = strchr(path + 1, '/'); c; c = strchr(c + 1, '/')) {
    *c = '\0';
    if (H5Lexists(h->file, path, H5P_DEFAULT) <= 0) {
      hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
      H5Pset_obj_track_times(gcpl, 0);
      hid_t g = H5Gcreate2(h->file, path, H5P_DEFAULT, gcpl, H5P_DEFAULT);
      H5Pclose(gcpl);
      if (g < 0) return es_err_set(err, ES_EFAIL, "es_h5_write_dataset", "cannot create group '%s'", path);
      H5Gclose(g);
    }
    *c = '/';
  }
  return ES_OK;
}

static es_status write_data(es_h5 *h, const char *name, hid_t type, const void *data, int rank,
                            const size_t *dims, const char *units, es_err *err) {
  const char *fn = "es_h5_write_dataset";
  if (rank < 1 || rank > 2) return es_err_set(err, ES_EFAIL, fn, "%s: rank %d", name, rank);
  if (make_parents(h, name, err) != ES_OK) return ES_EFAIL;
  hsize_t hd[2] = {dims[0], rank > 1 ? dims[1] : 1};
  hid_t space = H5Screate_simple(rank, hd, NULL);
  hid_t dcpl = dcpl_stable();
  hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  errno = 0;
  hid_t ds = H5Dcreate2(h->file, name, type, space, lcpl, dcpl, H5P_DEFAULT);
  herr_t st = ds >= 0 ? H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : -1;
  es_status s = ES_OK;
  if (st < 0 && errno) s = es_atomic_write_error(&h->out, errno, err);
  else if (st < 0) s = es_err_set(err, ES_EFAIL, fn, "cannot write dataset '%s'", name);
  else s = text_attr(ds, "units", units ? units : "1", err);
  if (ds >= 0) H5Dclose(ds);
  H5Pclose(lcpl);
  H5Pclose(dcpl);
  H5Sclose(space);
  return s;
}

es_status es_h5_write_double(es_h5 *h, const char *name, const double *data, int rank,
                             const size_t *dims, const char *units, es_err *err) {
  return write_data(h, name, H5T_NATIVE_DOUBLE, data, rank, dims, units, err);
}

es_status es_h5_write_int8(es_h5 *h, const char *name, const signed char *data, int rank,
                           const size_t *dims, const char *units, es_err *err) {
  return write_data(h, name, H5T_NATIVE_SCHAR, data, rank, dims, units, err);
}

es_status es_h5_commit(es_h5 *h, es_err *err) {
  /* HDF5 writes most data when the file is closed: a full disk shows here */
  errno = 0;
  herr_t st = H5Fclose(h->file);
  int e = errno;
  h->file = -1;
  es_status s = st < 0 ? es_atomic_write_error(&h->out, e, err) : es_atomic_commit(&h->out, err);
  es_atomic_abort(&h->out); /* nothing left after a failure */
  free(h);
  return s;
}

void es_h5_discard(es_h5 *h) {
  if (!h) return;
  if (h->file >= 0) H5Fclose(h->file);
  if (h->writing) es_atomic_abort(&h->out);
  free(h);
}

void es_h5_close(es_h5 *h) { es_h5_discard(h); }

static es_status read_text_attr(hid_t obj, const char *name, char *buf, size_t n) {
  if (H5Aexists(obj, name) <= 0) return ES_EFAIL;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  es_status s = ES_EFAIL;
  hid_t sp = H5Aget_space(a);
  int scalar = sp >= 0 && H5Sget_simple_extent_npoints(sp) == 1;
  if (sp >= 0) H5Sclose(sp);
  if (scalar && H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0) {
    /* variable-length, as h5py writes strings */
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, H5T_VARIABLE);
    H5Tset_cset(mt, H5Tget_cset(t)); /* h5py writes UTF-8: no conversion */
    char *p = NULL;
    if (H5Aread(a, mt, &p) >= 0 && p) {
      snprintf(buf, n, "%s", p);
      s = ES_OK;
    }
    if (p) H5free_memory(p);
    H5Tclose(mt);
  } else if (scalar && H5Tget_class(t) == H5T_STRING) {
    size_t sz = H5Tget_size(t);
    char *tmp = calloc(sz + 1, 1);
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, sz);
    if (tmp && H5Aread(a, mt, tmp) >= 0) {
      snprintf(buf, n, "%s", tmp);
      s = ES_OK;
    }
    H5Tclose(mt);
    free(tmp);
  }
  H5Tclose(t);
  H5Aclose(a);
  return s;
}

static es_status read_long_attr(hid_t obj, const char *name, long *v) {
  if (H5Aexists(obj, name) <= 0) return ES_EFAIL;
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  if (a < 0) return ES_EFAIL;
  herr_t st = H5Aread(a, H5T_NATIVE_LONG, v);
  H5Aclose(a);
  return st < 0 ? ES_EFAIL : ES_OK;
}

/* es_h5_create writes superblock version 2 at offset 0, whose checksum (and
 * the object headers' ones) HDF5 verifies on reading. Older versions carry
 * no checksums, and HDF5 1.10's parser has memory errors on damaged files of
 * that kind (found by tests/fuzz): such files are refused before parsing. */
/* The superblock sits at offset 0 or, after a user block (h5jam), at 512,
 * 1024, 2048, ...: the version byte follows the 8-byte signature. */
static int checksummed(const char *path) {
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  FILE *f;
  es_err e;
  es_err_clear(&e);
  if (es_atomic_input(path, "-i/--input", 0, 0, &f, &e) != ES_OK) return 0;
  int ok = 0;
  for (long off = 0; off <= (1L << 30); off = off ? 2 * off : 512) {
    unsigned char b[9];
    if (fseek(f, off, SEEK_SET) != 0 || fread(b, 1, sizeof b, f) != sizeof b) break;
    if (!memcmp(b, sig, sizeof sig)) {
      ok = b[8] >= 2;
      break;
    }
  }
  fclose(f);
  return ok;
}

/* ---- reading only what is in the file ------------------------------------------
 * HDF5 follows, by default, external links (to objects of other files),
 * external raw-data storage (a dataset whose values are the bytes of any
 * file, say /etc/passwd) and virtual datasets (mapped from other files).
 * The readers refuse all three: every path is opened through link access
 * properties whose external-link callback refuses the traversal, and a
 * dataset's creation properties are checked before it is read. */
static herr_t refuse_elink(const char *parent_file, const char *parent_group,
                           const char *child_file, const char *child_object,
                           unsigned *acc_flags, hid_t fapl, void *op_data) {
  (void)parent_file, (void)parent_group, (void)child_object, (void)acc_flags, (void)fapl;
  char *seen = op_data;
  snprintf(seen, 256, "%s", child_file ? child_file : "?");
  return -1;
}
static char elink_seen[256]; /* the file an external link pointed to, "" if none */

/* Link (lapl) or dataset (dapl) access properties without external links. */
static hid_t no_elinks(hid_t cls) {
  hid_t pl = H5Pcreate(cls);
  if (pl >= 0 && H5Pset_elink_cb(pl, refuse_elink, elink_seen) < 0) {
    H5Pclose(pl);
    pl = -1;
  }
  return pl;
}

static es_status elink_refused(es_h5 *h, const char *name, es_err *err) {
  return es_err_set(err, ES_EINVAL, "es_h5_read",
                    "'%s': '%s' is an external link to the file '%s'; a file that points "
                    "into other files is not read", h->path, name, elink_seen);
}

/* ES_OK when the dataset keeps its values in this file. */
static es_status own_storage(es_h5 *h, hid_t ds, const char *name, es_err *err) {
  hid_t dcpl = H5Dget_create_plist(ds);
  if (dcpl < 0) return es_err_set(err, ES_EINVAL, "es_h5_read", "'%s': '%s': no creation "
                                  "properties (damaged file?)", h->path, name);
  int next = H5Pget_external_count(dcpl);
  H5D_layout_t lay = H5Pget_layout(dcpl);
  H5Pclose(dcpl);
  if (next != 0)
    return es_err_set(err, ES_EINVAL, "es_h5_read", "'%s': '%s' keeps its values in %s "
                      "(HDF5 external storage); a file that points into other files is "
                      "not read", h->path, name, next > 0 ? "other files" : "an unknown place");
  if (lay == H5D_VIRTUAL || lay < 0)
    return es_err_set(err, ES_EINVAL, "es_h5_read", "'%s': '%s' is %s; a file that "
                      "points into other files is not read", h->path, name,
                      lay < 0 ? "of an unknown layout" : "a virtual dataset (mapped from "
                      "other files)");
  return ES_OK;
}

/* schema == NULL (es_h5_open_any) skips the schema and version checks. */
static es_status open_file(es_h5 **out, const char *path, const char *schema, es_err *err) {
  const char *fn = schema ? "es_h5_open" : "es_h5_open_any";
  char cmd[128]; /* the stage that writes the schema, as this program would call it */
  if (schema) es_cli_stage_command(schema, cmd, sizeof cmd);
  quiet_hdf5();
  *out = NULL;
  if (!path || !*path) return es_err_set(err, ES_EINVAL, fn, "-i/--input: no input file given");
  /* before HDF5 opens it: a FIFO would block, and an output may not be read */
  if (es_atomic_input(path, "-i/--input", 0, 0, NULL, err) != ES_OK) return err->status;
  if (H5Fis_hdf5(path) <= 0)
    return es_err_set(err, ES_EINVAL, fn, "-i/--input: '%s' is not an HDF5 file", path);
  if (schema && !checksummed(path))
    return es_err_set(err, ES_EINVAL, fn,
                      "-i/--input: '%s' has HDF5 metadata without checksums (written by "
                      "another program or an older build); regenerate it with %s",
                      path, cmd);
  hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0)
    return es_err_set(err, ES_EINVAL, fn,
                      "-i/--input: '%s' cannot be opened (truncated or damaged HDF5?)", path);
  hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  char got[256] = "";
  es_status s = ES_OK;
  long sv = -1;
  if (!schema) {
    /* any HDF5 file will do */
  } else if (read_text_attr(root, "schema", got, sizeof got) != ES_OK) {
    s = es_err_set(err, ES_EINVAL, fn,
                   "-i/--input: '%s' is not an elastosync file (no schema attribute); "
                   "expected output of %s",
                   path, cmd);
  } else if (strcmp(got, schema)) {
    char writer[128];
    s = es_err_set(err, ES_EINVAL, fn,
                   "-i/--input: '%s' was written by %s, but this program needs the output "
                   "of %s",
                   path, es_cli_stage_command(got, writer, sizeof writer), cmd);
  } else if (read_long_attr(root, "schema_version", &sv) != ES_OK ||
             sv != ES_H5_SCHEMA_VERSION) {
    s = es_err_set(err, ES_EINVAL, fn,
                   "-i/--input: '%s' has schema version %ld, this build reads version %d; "
                   "regenerate it with %s",
                   path, sv, ES_H5_SCHEMA_VERSION, cmd);
  }
  H5Gclose(root);
  if (s != ES_OK) {
    H5Fclose(f);
    return s;
  }
  es_h5 *h = calloc(1, sizeof *h);
  if (!h) {
    H5Fclose(f);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  h->file = f;
  snprintf(h->path, sizeof h->path, "%s", path);
  *out = h;
  return ES_OK;
}

es_status es_h5_open(es_h5 **out, const char *path, const char *schema, es_err *err) {
  return open_file(out, path, schema, err);
}

es_status es_h5_open_any(es_h5 **out, const char *path, es_err *err) {
  return open_file(out, path, NULL, err);
}

es_status es_h5_read_double(es_h5 *h, const char *name, double **data, size_t dims[2],
                            int *rank, es_err *err) {
  const char *fn = "es_h5_read_double";
  *data = NULL;
  hid_t lapl = no_elinks(H5P_LINK_ACCESS), dapl = no_elinks(H5P_DATASET_ACCESS);
  elink_seen[0] = '\0';
  htri_t there = lapl >= 0 ? H5Lexists(h->file, name, lapl) : -1;
  hid_t ds = there > 0 && dapl >= 0 ? H5Dopen2(h->file, name, dapl) : -1;
  if (lapl >= 0) H5Pclose(lapl);
  if (dapl >= 0) H5Pclose(dapl);
  if (elink_seen[0]) {
    if (ds >= 0) H5Dclose(ds);
    return elink_refused(h, name, err);
  }
  if (there <= 0)
    return es_err_set(err, ES_EINVAL, fn, "'%s' has no dataset '%s'", h->path, name);
  if (ds < 0) return es_err_set(err, ES_EINVAL, fn, "'%s': cannot open '%s'", h->path, name);
  es_status own = own_storage(h, ds, name, err);
  if (own != ES_OK) {
    H5Dclose(ds);
    return own;
  }
  hid_t space = H5Dget_space(ds);
  int r = H5Sget_simple_extent_ndims(space);
  hsize_t hd[2] = {0, 1};
  es_status s = ES_OK;
  if (r < 1 || r > 2) {
    s = es_err_set(err, ES_EINVAL, fn, "'%s': '%s' has rank %d", h->path, name, r);
  } else {
    H5Sget_simple_extent_dims(space, hd, NULL);
    hsize_t n1 = r > 1 ? hd[1] : 1;
    /* A damaged file can claim any extent: refuse before allocating when the
     * byte count overflows, or when contiguous data (how es_h5 writes) would
     * not fit in the file. */
    hid_t ft = H5Dget_type(ds), dcpl = H5Dget_create_plist(ds);
    size_t esz = ft >= 0 ? H5Tget_size(ft) : 0;
    int contiguous = dcpl >= 0 && H5Pget_layout(dcpl) == H5D_CONTIGUOUS;
    hsize_t fsize = 0;
    if (H5Fget_filesize(h->file, &fsize) < 0) fsize = 0;
    if (ft >= 0) H5Tclose(ft);
    if (dcpl >= 0) H5Pclose(dcpl);
    size_t total = 0;
    if (n1 && hd[0] > (hsize_t)(SIZE_MAX / sizeof(double)) / n1)
      s = es_err_set(err, ES_EINVAL, fn, "'%s': '%s' claims %llu x %llu values, too many to "
                     "hold in memory (damaged file?)", h->path, name,
                     (unsigned long long)hd[0], (unsigned long long)n1);
    else if ((total = (size_t)(hd[0] * n1)) > (size_t)1 << 28 ||
             (contiguous && (double)total * (double)esz > (double)fsize))
      s = es_err_set(err, ES_EINVAL, fn, "'%s': '%s' claims %zu values (%.3g MB), more than "
                     "%s (truncated or damaged file?)", h->path, name, total,
                     (double)total * sizeof(double) / 1e6,
                     total > (size_t)1 << 28 ? "the limit 2^28" : "the file holds");
    double *buf = s == ES_OK ? malloc(sizeof(double) * (total ? total : 1)) : NULL;
    if (s != ES_OK) {
    } else if (!buf) {
      s = es_err_set(err, ES_ENOMEM, fn, "out of memory for '%s'", name);
    } else if (H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
      free(buf);
      s = es_err_set(err, ES_EINVAL, fn, "'%s': cannot read '%s' (truncated file?)", h->path,
                     name);
    } else {
      *data = buf;
      dims[0] = (size_t)hd[0];
      dims[1] = r > 1 ? (size_t)hd[1] : 1;
      if (rank) *rank = r;
    }
  }
  H5Sclose(space);
  H5Dclose(ds);
  return s;
}

es_status es_h5_read_attr_double(es_h5 *h, const char *object, const char *name,
                                 double *value, es_err *err) {
  const char *fn = "es_h5_read_attr_double";
  hid_t lapl = no_elinks(H5P_LINK_ACCESS);
  elink_seen[0] = '\0';
  hid_t o = lapl < 0 ? -1 : object && strcmp(object, "/") ? H5Oopen(h->file, object, lapl)
                                                         : H5Gopen2(h->file, "/", H5P_DEFAULT);
  if (lapl >= 0) H5Pclose(lapl);
  if (elink_seen[0]) {
    if (o >= 0) H5Oclose(o);
    return elink_refused(h, object, err);
  }
  if (o < 0) return es_err_set(err, ES_EINVAL, fn, "'%s' has no object '%s'", h->path, object);
  es_status s = ES_OK;
  if (H5Aexists(o, name) <= 0) {
    s = es_err_set(err, ES_EINVAL, fn, "'%s' has no attribute '%s' on '%s'", h->path, name,
                   object ? object : "/");
  } else {
    hid_t a = H5Aopen(o, name, H5P_DEFAULT);
    if (a < 0 || H5Aread(a, H5T_NATIVE_DOUBLE, value) < 0)
      s = es_err_set(err, ES_EINVAL, fn, "'%s': cannot read attribute '%s'", h->path, name);
    if (a >= 0) H5Aclose(a);
  }
  H5Oclose(o);
  return s;
}

es_status es_h5_read_attr_path(es_h5 *h, const char *path, double *value, es_err *err) {
  char obj[512] = "/";
  const char *name = path, *slash = strrchr(path, '/');
  if (slash) {
    size_t ol = (size_t)(slash - path);
    if (ol == 0) ol = 1;
    if (ol >= sizeof obj) ol = sizeof obj - 1;
    memcpy(obj, path, ol);
    obj[ol] = 0;
    name = slash + 1;
  }
  return es_h5_read_attr_double(h, obj, name, value, err);
}

typedef struct {
  es_h5_name_fn f;
  void *ctx;
} list_ctx;
static herr_t list_one(hid_t g, const char *name, const H5L_info_t *info, void *vctx) {
  (void)g, (void)info;
  list_ctx *c = vctx;
  c->f(c->ctx, name);
  return 0;
}

es_status es_h5_list(es_h5 *h, const char *group, es_h5_name_fn f, void *ctx, es_err *err) {
  if (H5Lexists(h->file, group, H5P_DEFAULT) <= 0)
    return es_err_set(err, ES_EINVAL, "es_h5_list", "'%s' has no group '%s'", h->path, group);
  hid_t g = H5Gopen2(h->file, group, H5P_DEFAULT);
  if (g < 0) return es_err_set(err, ES_EINVAL, "es_h5_list", "'%s': '%s' is not a group", h->path, group);
  list_ctx c = {f, ctx};
  hsize_t idx = 0;
  herr_t r = H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, &idx, list_one, &c);
  H5Gclose(g);
  if (r < 0) return es_err_set(err, ES_EFAIL, "es_h5_list", "'%s': cannot list '%s'", h->path, group);
  return ES_OK;
}

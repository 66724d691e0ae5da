/* es_npy: reader and writer of NumPy .npy files (see es_npy.h).
 * Layout: magic "\x93NUMPY", major and minor version bytes, the header
 * length (uint16 LE for 1.0, uint32 LE for 2.0/3.0), then an ASCII (3.0:
 * UTF-8) Python dict literal {'descr': '<f8', 'fortran_order': False,
 * 'shape': (3, 4), } padded with spaces to a multiple of 64 bytes and ended
 * by '\n', then the raw data. */
#include "es_npy.h"

#include "es_atomic.h"

#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void es_array_free(es_array *a) {
  if (!a) return;
  free(a->data);
  memset(a, 0, sizeof *a);
}

void es_array_shape_text(const es_array *a, char *buf, size_t len) {
  size_t k = (size_t)snprintf(buf, len, "(");
  for (int i = 0; i < a->ndim && k < len; i++)
    k += (size_t)snprintf(buf + k, len - k, "%s%zu", i ? ", " : "", a->shape[i]);
  if (k < len) snprintf(buf + k, len - k, a->ndim == 1 ? ",)" : ")");
}

/* The value of key 'name' in the header dict: pointer just after "'name':". */
static const char *dict_value(const char *h, const char *name) {
  char pat[64];
  snprintf(pat, sizeof pat, "'%s'", name);
  const char *p = strstr(h, pat);
  if (!p) {
    snprintf(pat, sizeof pat, "\"%s\"", name);
    p = strstr(h, pat);
  }
  if (!p) return NULL;
  p += strlen(pat);
  while (isspace((unsigned char)*p)) p++;
  if (*p != ':') return NULL;
  p++;
  while (isspace((unsigned char)*p)) p++;
  return p;
}

static double half_to_double(uint16_t h) {
  int e = (h >> 10) & 0x1f, m = h & 0x3ff;
  double s = (h & 0x8000) ? -1.0 : 1.0;
  if (e == 0) return s * ldexp(m, -24);
  if (e == 31) return m ? NAN : s * INFINITY;
  return s * ldexp(m + 1024, e - 25);
}

static int host_little(void) {
  uint16_t one = 1;
  unsigned char c;
  memcpy(&c, &one, 1);
  return c == 1;
}

/* Element k of the raw data as a double. */
static double element(const unsigned char *p, char kind, int size, int swap) {
  unsigned char b[8];
  for (int i = 0; i < size; i++) b[i] = swap ? p[size - 1 - i] : p[i];
  switch (kind) {
    case 'f':
      if (size == 2) {
        uint16_t h;
        memcpy(&h, b, 2);
        return half_to_double(h);
      }
      if (size == 4) {
        float f;
        memcpy(&f, b, 4);
        return f;
      } else {
        double d;
        memcpy(&d, b, 8);
        return d;
      }
    case 'i':
      if (size == 1) return (signed char)b[0];
      if (size == 2) { int16_t v; memcpy(&v, b, 2); return v; }
      if (size == 4) { int32_t v; memcpy(&v, b, 4); return v; }
      { int64_t v; memcpy(&v, b, 8); return (double)v; }
    case 'u':
      if (size == 1) return b[0];
      if (size == 2) { uint16_t v; memcpy(&v, b, 2); return v; }
      if (size == 4) { uint32_t v; memcpy(&v, b, 4); return v; }
      { uint64_t v; memcpy(&v, b, 8); return (double)v; }
    default: /* 'b' */
      return b[0] != 0;
  }
}

es_status es_npy_parse(const unsigned char *buf, size_t len, const char *name, es_array *a,
                       es_err *err) {
  const char *fn = "es_npy_read";
  memset(a, 0, sizeof *a);
  if (len < 10 || memcmp(buf, "\x93NUMPY", 6) != 0)
    return es_err_set(err, ES_EINVAL, fn, "'%s' is not a .npy file (no \\x93NUMPY magic)", name);
  int major = buf[6];
  size_t hlen, off;
  if (major == 1) {
    hlen = (size_t)buf[8] | ((size_t)buf[9] << 8);
    off = 10;
  } else if (major == 2 || major == 3) {
    if (len < 12) return es_err_set(err, ES_EINVAL, fn, "'%s': truncated header", name);
    hlen = (size_t)buf[8] | ((size_t)buf[9] << 8) | ((size_t)buf[10] << 16) |
           ((size_t)buf[11] << 24);
    off = 12;
  } else {
    return es_err_set(err, ES_EINVAL, fn, "'%s': .npy format version %d.%d is not supported",
                      name, major, buf[7]);
  }
  if (hlen > len - off) return es_err_set(err, ES_EINVAL, fn, "'%s': truncated header", name);
  char *h = malloc(hlen + 1);
  if (!h) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  memcpy(h, buf + off, hlen);
  h[hlen] = 0;
  es_status s = ES_OK;
  char order = '<', kind = 0;
  int size = 0, fortran = 0;
  const char *v = dict_value(h, "descr");
  if (!v || (*v != '\'' && *v != '"')) {
    s = es_err_set(err, ES_EINVAL, fn, "'%s': the header has no dtype string 'descr'%s", name,
                   v && *v == '[' ? " (structured dtypes are not supported)" : "");
  } else {
    char q = *v++, d[32];
    size_t k = 0;
    while (*v && *v != q && k + 1 < sizeof d) d[k++] = *v++;
    d[k] = 0;
    const char *t = d;
    if (*t == '<' || *t == '>' || *t == '|' || *t == '=') order = *t++;
    kind = *t ? *t++ : 0;
    size = atoi(t);
    int okk = (kind == 'f' && (size == 2 || size == 4 || size == 8)) ||
              ((kind == 'i' || kind == 'u') && (size == 1 || size == 2 || size == 4 || size == 8)) ||
              (kind == 'b' && size == 1);
    if (!okk) s = es_err_set(err, ES_EINVAL, fn, "'%s': dtype '%s' is not supported (numeric f2/f4/f8, i1..i8, u1..u8, b1 only)", name, d);
  }
  if (s == ES_OK) {
    v = dict_value(h, "fortran_order");
    if (!v) s = es_err_set(err, ES_EINVAL, fn, "'%s': the header has no 'fortran_order'", name);
    else fortran = !strncmp(v, "True", 4);
  }
  size_t total = 1;
  if (s == ES_OK) {
    v = dict_value(h, "shape");
    if (!v || *v != '(') {
      s = es_err_set(err, ES_EINVAL, fn, "'%s': the header has no 'shape' tuple", name);
    } else {
      v++;
      for (;;) {
        while (isspace((unsigned char)*v) || *v == ',') v++;
        if (*v == ')') break;
        if (!isdigit((unsigned char)*v)) {
          s = es_err_set(err, ES_EINVAL, fn, "'%s': bad 'shape' in the header", name);
          break;
        }
        if (a->ndim == ES_ARRAY_MAXDIM) {
          s = es_err_set(err, ES_EINVAL, fn, "'%s': more than %d dimensions", name, ES_ARRAY_MAXDIM);
          break;
        }
        char *end;
        unsigned long long e = strtoull(v, &end, 10);
        v = end;
        a->shape[a->ndim++] = (size_t)e;
        if (e && total > SIZE_MAX / 8 / e) {
          s = es_err_set(err, ES_EINVAL, fn, "'%s': shape too large", name);
          break;
        }
        total *= (size_t)e;
      }
    }
  }
  free(h);
  if (s != ES_OK) return s;
  size_t data_off = off + hlen, need = total * (size_t)size;
  if (len - data_off < need)
    return es_err_set(err, ES_EINVAL, fn, "'%s': truncated data (%zu bytes for %zu elements of %d bytes)",
                      name, len - data_off, total, size);
  a->data = malloc(sizeof(double) * (total ? total : 1));
  if (!a->data) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  a->n = total;
  int swap = size > 1 && ((order == '>' && host_little()) || (order == '<' && !host_little()));
  const unsigned char *raw = buf + data_off;
  for (size_t i = 0; i < total; i++) {
    size_t src = i;
    if (fortran && a->ndim > 1) {
      /* C-order index i -> multi-index -> Fortran-order offset */
      size_t rem = i, stride = 1, idx[ES_ARRAY_MAXDIM];
      for (int d = a->ndim - 1; d >= 0; d--) {
        idx[d] = rem % a->shape[d];
        rem /= a->shape[d];
      }
      src = 0;
      for (int d = 0; d < a->ndim; d++) {
        src += idx[d] * stride;
        stride *= a->shape[d];
      }
    }
    a->data[i] = element(raw + src * (size_t)size, kind, size, swap);
  }
  return ES_OK;
}

es_status es_npy_read(const char *path, es_array *a, es_err *err) {
  memset(a, 0, sizeof *a);
  FILE *f; /* a regular file (a FIFO would block) of at most 2 GiB */
  if (es_atomic_input(path, "record", ES_NPY_MAX_BYTES, 0, &f, err) != ES_OK)
    return err->status;
  size_t cap = 1 << 16, len = 0;
  unsigned char *buf = malloc(cap);
  es_status s = ES_OK;
  while (buf) {
    if (len == cap) {
      unsigned char *nb = realloc(buf, cap * 2);
      if (!nb) {
        free(buf);
        buf = NULL;
        break;
      }
      buf = nb;
      cap *= 2;
    }
    size_t got = fread(buf + len, 1, cap - len, f);
    len += got;
    if (got == 0) break;
  }
  if (!buf) s = es_err_set(err, ES_ENOMEM, "es_npy_read", "out of memory reading '%s'", path);
  else if (ferror(f)) s = es_err_set(err, ES_EFAIL, "es_npy_read", "read error on '%s'", path);
  fclose(f);
  if (s == ES_OK) s = es_npy_parse(buf, len, path, a, err);
  free(buf);
  return s;
}

es_status es_npy_write(const char *path, const double *data, int ndim, const size_t *shape,
                       es_err *err) {
  const char *fn = "es_npy_write";
  if (ndim < 0 || ndim > ES_ARRAY_MAXDIM)
    return es_err_set(err, ES_EINVAL, fn, "%d dimensions", ndim);
  char hdr[512], sh[256];
  size_t k = 0, total = 1;
  sh[0] = 0;
  for (int i = 0; i < ndim; i++) {
    k += (size_t)snprintf(sh + k, sizeof sh - k, "%zu%s", shape[i], ndim == 1 ? "," : i + 1 < ndim ? ", " : "");
    total *= shape[i];
  }
  int hl = snprintf(hdr, sizeof hdr, "{'descr': '<f8', 'fortran_order': False, 'shape': (%s), }", sh);
  size_t pad = 64 - ((size_t)(10 + hl + 1) % 64);
  if (pad == 64) pad = 0;
  size_t hlen = (size_t)hl + pad + 1;
  es_atomic out; /* a temporary file renamed, never over an input */
  FILE *f;
  es_status s = es_atomic_begin_stream(&out, path, "npy file", NULL, &f, err);
  if (s != ES_OK) return s;
  unsigned char pre[10] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0, (unsigned char)(hlen & 0xff),
                           (unsigned char)(hlen >> 8)};
  fwrite(pre, 1, 10, f);
  fwrite(hdr, 1, (size_t)hl, f);
  for (size_t i = 0; i < pad; i++) fputc(' ', f);
  fputc('\n', f);
  for (size_t i = 0; i < total; i++) {
    unsigned char b[8];
    memcpy(b, &data[i], 8);
    if (!host_little())
      for (int j = 0; j < 4; j++) {
        unsigned char t = b[j];
        b[j] = b[7 - j];
        b[7 - j] = t;
      }
    fwrite(b, 1, 8, f);
  }
  s = es_atomic_commit(&out, err);
  es_atomic_abort(&out);
  if (s != ES_OK) return s;
  return ES_OK;
}

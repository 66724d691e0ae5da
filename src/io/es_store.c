/* es_store: the HDF5 form of the stages' objects (cycle, Z) on top of es_h5. */
#include "es_store.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

es_status es_store_write_cycle(es_h5 *h, const es_limitcycle *lc, es_err *err) {
  size_t dims[1] = {(size_t)lc->n};
  es_status s = es_h5_write_double(h, "/phase", lc->phase, 1, dims, "rad", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/x", lc->x, 1, dims, "um", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/y", lc->y, 1, dims, "um*omega", err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "T0", lc->T0, err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "mu", lc->mu, err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "x_max", lc->x_max, err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "floquet_exponent", lc->floquet, err);
  if (s == ES_OK) s = es_h5_attr_int(h, "/", "n", lc->n, err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "closure", lc->closure, err);
  return s == ES_OK ? ES_OK : es_err_chain(err, "es_store_write_cycle");
}

es_status es_store_write_prc(es_h5 *h, const es_limitcycle *lc, const es_prc *z,
                             const char *method, es_err *err) {
  es_status s = es_store_write_cycle(h, lc, err);
  size_t dims[1] = {(size_t)z->n};
  if (s == ES_OK) s = es_h5_write_double(h, "/Zx", z->Zx, 1, dims, "rad/um", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/Zy", z->Zy, 1, dims, "rad/(um*omega)", err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "Omega0", z->Omega0, err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "normalization_residual", z->residual, err);
  if (s == ES_OK) s = es_h5_attr_text(h, "/", "method", method, err);
  return s == ES_OK ? ES_OK : es_err_chain(err, "es_store_write_prc");
}

/* Reads a rank-1 dataset of exactly n finite values (n < 0: any length,
 * returned in *n). */
static es_status read_vector(es_h5 *h, const char *name, int *n, double **out, es_err *err) {
  size_t dims[2];
  int rank;
  es_status s = es_h5_read_double(h, name, out, dims, &rank, err);
  if (s != ES_OK) return s;
  const char *path = es_h5_path(h);
  if (rank != 1 || dims[0] > (1u << 20))
    return es_err_set(err, ES_EINVAL, "es_store_read_cycle",
                      "-i/--input: '%s': %s is not a vector of at most 2^20 points", path, name);
  if (*n >= 0 && dims[0] != (size_t)*n)
    return es_err_set(err, ES_EINVAL, "es_store_read_cycle",
                      "-i/--input: '%s': %s has %zu points, expected %d", path, name, dims[0], *n);
  *n = (int)dims[0];
  for (size_t i = 0; i < dims[0]; i++)
    if (!isfinite((*out)[i]))
      return es_err_set(err, ES_EINVAL, "es_store_read_cycle",
                        "-i/--input: '%s': %s[%zu] is not finite", path, name, i);
  return ES_OK;
}

/* The stored cycle must be a solution of its ODE: every node, advanced by
 * one grid step T0/n, lands on the next node (the last on node 0: the
 * periodicity) to the stored tolerance. The bound, 1e3 rtol (plus 1e-12)
 * times the amplitude, leaves room for the integrator's accumulated error
 * over a step and is far below any edit that changes a result. */
static es_status check_flow(const es_limitcycle *lc, const char *path, es_err *err) {
  const char *fn = "es_store_read_cycle";
  es_limitcycle_flow *w = NULL;
  es_status s = es_limitcycle_flow_alloc(&w, lc, 0, err);
  double scale = 0;
  for (int k = 0; k < lc->n; k++) scale = fmax(scale, fmax(fabs(lc->x[k]), fabs(lc->y[k])));
  double tol = (1e3 * lc->rtol + 1e-12) * scale, worst = 0;
  int at = 0;
  for (int k = 0; s == ES_OK && k < lc->n; k++) {
    double q[2] = {lc->x[k], lc->y[k]};
    s = es_limitcycle_flow_advance(w, q, NULL, lc->T0 / lc->n, err);
    int j = (k + 1) % lc->n;
    double e = fmax(fabs(q[0] - lc->x[j]), fabs(q[1] - lc->y[j]));
    if (s == ES_OK && !(e <= worst)) worst = e, at = k;
  }
  es_limitcycle_flow_free(w);
  if (s != ES_OK) return s;
  if (!(worst <= tol))
    return es_err_set(err, ES_EFAIL, fn,
                      "-i/--input: '%s': check of the cycle's ODE failed: node %d advanced by "
                      "T0/n misses node %d by %.3g (tolerance %.3g at rtol %g; the file was "
                      "edited, is corrupt or has another mu)",
                      path, at, (at + 1) % lc->n, worst, tol, lc->rtol);
  return ES_OK;
}

es_status es_store_read_cycle_h5(es_limitcycle *lc, es_h5 *h, double rtol, es_err *err) {
  const char *fn = "es_store_read_cycle";
  const char *path = es_h5_path(h);
  double *ph = NULL, *x = NULL, *y = NULL, T0, mu, xm, fl, nd, closure = 0.0;
  int n = -1;
  memset(lc, 0, sizeof *lc);
  es_status s = es_h5_read_attr_double(h, "/", "T0", &T0, err);
  if (s == ES_OK) s = es_h5_read_attr_double(h, "/", "mu", &mu, err);
  if (s == ES_OK) s = es_h5_read_attr_double(h, "/", "x_max", &xm, err);
  if (s == ES_OK) s = es_h5_read_attr_double(h, "/", "floquet_exponent", &fl, err);
  if (s == ES_OK) s = es_h5_read_attr_double(h, "/", "n", &nd, err);
  if (s == ES_OK) {
    es_err tmp;
    es_err_clear(&tmp);
    if (es_h5_read_attr_double(h, "/", "closure", &closure, &tmp) != ES_OK) closure = NAN;
  }
  if (s == ES_OK) s = read_vector(h, "/phase", &n, &ph, err);
  if (s == ES_OK) s = read_vector(h, "/x", &n, &x, err);
  if (s == ES_OK) s = read_vector(h, "/y", &n, &y, err);
  if (s == ES_OK && !(n >= 8 && nd == n))
    s = es_err_set(err, ES_EINVAL, fn, "-i/--input: '%s': %d points (attribute n = %g), need >= 8 and equal",
                   path, n, nd);
  if (s == ES_OK && !(isfinite(T0) && T0 > 0 && isfinite(mu) && mu > 0 && mu <= 1000 &&
                      isfinite(xm) && xm > 0 && isfinite(fl) && fl < 0))
    s = es_err_set(err, ES_EINVAL, fn,
                   "-i/--input: '%s': implausible attributes T0 = %g, mu = %g, x_max = %g, "
                   "floquet_exponent = %g",
                   path, T0, mu, xm, fl);
  for (int k = 0; s == ES_OK && k < n; k++)
    if (fabs(ph[k] - 2.0 * M_PI * k / n) > 1e-12)
      s = es_err_set(err, ES_EINVAL, fn,
                     "-i/--input: '%s': /phase is not the uniform grid 2 pi k/n (k = %d)", path, k);
  /* Node 0 is the section point (x_max, 0) by construction. */
  if (s == ES_OK && (fabs(x[0] - xm) > 1e-9 * xm || fabs(y[0]) > 1e-9 * xm))
    s = es_err_set(err, ES_EINVAL, fn,
                   "-i/--input: '%s': node 0 (%g, %g) is not the maximum x_max = %g of x", path,
                   x[0], y[0], xm);
  /* The tolerance the cycle was computed with (its /parameters), when
   * recorded: the flow of a read cycle integrates at that tolerance. */
  if (s == ES_OK) {
    es_err tmp;
    es_err_clear(&tmp);
    double r;
    if (es_h5_read_attr_double(h, "/parameters", "rtol", &r, &tmp) == ES_OK && r >= 1e-15 &&
        r <= 1e-2)
      rtol = r;
  }
  /* x_max is the maximum of the data (node 0 holds it by construction) */
  for (int k = 0; s == ES_OK && k < n; k++)
    if (x[k] > xm * (1 + 1e-9))
      s = es_err_set(err, ES_EFAIL, fn,
                     "-i/--input: '%s': check of x_max failed: x[%d] = %g exceeds the stored "
                     "maximum x_max = %g (the file was edited or is corrupt)", path, k, x[k], xm);
  if (s == ES_OK) s = es_limitcycle_alloc(lc, mu, n, rtol, err);
  if (s == ES_OK) {
    memcpy(lc->x, x, sizeof(double) * (size_t)n);
    memcpy(lc->y, y, sizeof(double) * (size_t)n);
    lc->T0 = T0;
    lc->x_max = xm;
    lc->floquet = fl;
    lc->closure = closure;
  }
  if (s == ES_OK) s = check_flow(lc, path, err);
  free(ph);
  free(x);
  free(y);
  if (s != ES_OK) es_limitcycle_free(lc);
  return s == ES_OK ? ES_OK : es_err_chain(err, fn);
}

es_status es_store_read_cycle(es_limitcycle *lc, const char *path, double rtol, es_err *err) {
  es_h5 *h = NULL;
  memset(lc, 0, sizeof *lc);
  es_status s = es_h5_open(&h, path, "limitcycle", err);
  if (s != ES_OK) return s;
  s = es_store_read_cycle_h5(lc, h, rtol, err);
  es_h5_close(h);
  return s;
}

es_status es_store_read_prc(const char *path_in, double rtol, es_limitcycle *lc, es_prc *z,
                            es_err *err) {
  const char *fn = "es_store_read_prc";
  memset(lc, 0, sizeof *lc);
  memset(z, 0, sizeof *z);
  /* The file's μ and n win over the command line (they define the cycle). */
  es_h5 *h = NULL;
  es_status s = es_h5_open(&h, path_in, "prc", err);
  if (s != ES_OK) return es_err_chain(err, fn);
  const char *path = es_h5_path(h);
  s = es_store_read_cycle_h5(lc, h, rtol, err);
  double Om = NAN, res = NAN, *zx = NULL, *zy = NULL;
  size_t dx[2] = {0, 0}, dy[2] = {0, 0};
  int rx = 0, ry = 0;
  if (s == ES_OK) s = es_h5_read_attr_double(h, "/", "Omega0", &Om, err);
  if (s == ES_OK) s = es_h5_read_attr_double(h, "/", "normalization_residual", &res, err);
  if (s == ES_OK) s = es_h5_read_double(h, "/Zx", &zx, dx, &rx, err);
  if (s == ES_OK) s = es_h5_read_double(h, "/Zy", &zy, dy, &ry, err);
  if (s == ES_OK && (rx != 1 || ry != 1 || dx[0] != (size_t)lc->n || dy[0] != (size_t)lc->n))
    s = es_err_set(err, ES_EINVAL, fn,
                   "-i/--input: '%s': /Zx, /Zy have %zu, %zu points, /phase %d", path, dx[0],
                   dy[0], lc->n);
  if (s == ES_OK && !(fabs(Om * lc->T0 - 2.0 * M_PI) <= 1e-12 * 2.0 * M_PI))
    s = es_err_set(err, ES_EINVAL, fn, "-i/--input: '%s': Omega0 = %.17g is not 2 pi/T0", path,
                   Om);
  if (s == ES_OK && !(res >= 0 && isfinite(res)))
    s = es_err_set(err, ES_EINVAL, fn, "-i/--input: '%s': normalization_residual = %g is not a "
                   "finite non-negative number", path, res);
  for (int k = 0; s == ES_OK && k < lc->n; k++)
    if (!isfinite(zx[k]) || !isfinite(zy[k]))
      s = es_err_set(err, ES_EINVAL, fn, "-i/--input: '%s': Z[%d] is not finite", path, k);
  /* Z must be normalised on this cycle: Z·dq0/dτ = Ω0 at every node. The
   * adjoint method meets it to ~1e-12, the direct one to ~1e-8; 1e-6 Ω0
   * separates that from a Z that belongs to another cycle or was scaled. */
  for (int k = 0; s == ES_OK && k < lc->n; k++) {
    double q[2] = {lc->x[k], lc->y[k]}, F[2];
    es_limitcycle_field(lc, q, F);
    double zf = zx[k] * F[0] + zy[k] * F[1];
    if (!(fabs(zf - Om) <= 1e-6 * Om))
      s = es_err_set(err, ES_EFAIL, fn,
                     "-i/--input: '%s': check of the normalisation Z.dq0/dt = Omega0 failed: "
                     "%.6g at node %d against Omega0 = %.6g (the file was edited or is corrupt)",
                     path, zf, k, Om);
  }
  if (s == ES_OK) s = es_prc_alloc(z, lc->n, err);
  if (s == ES_OK) {
    memcpy(z->Zx, zx, sizeof(double) * (size_t)lc->n);
    memcpy(z->Zy, zy, sizeof(double) * (size_t)lc->n);
    z->Omega0 = Om;
    z->residual = res;
  }
  free(zx);
  free(zy);
  es_h5_close(h);
  if (s != ES_OK) {
    es_limitcycle_free(lc);
    es_prc_free(z);
    return es_err_chain(err, fn);
  }
  return ES_OK;
}

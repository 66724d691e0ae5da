#include "es_energy.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_halfcomplex.h>
#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include "es_phase.h"
#include "es_scene.h"
#include "es_series.h"
#include "es_statemap.h"
#include "es_weak.h"

struct es_energy_workspace {
  int n, nm, p, ns;
  double c, h;            /* X = c + h ξ maps [-1, 1] onto the cycle's range */
  int halfwave;           /* X̂0(ψ+π) = −X̂0(ψ): T_a(ξ(X̂0)) has harmonics of a's parity */
  double *x0;             /* the cycle's X̂0 [µm] */
  double *Bre, *Bim;      /* spectra of T_a(ξ(X̂0)), (p+1) x nm */
  double *Tn;             /* T_a at the Chebyshev nodes, (p+1) x (p+1) */
  double *M11;            /* M11 at the nodes, cached per medium */
  double *Xn, *M12;       /* the node extensions [µm] (p+1); M12 at the node pairs (p+1)² */
  es_pair ms_pair;        /* M11's cells (es_compliance_same_cells) */
  int ms_valid;
  double sx, sf;          /* ⟨X̂0²/M11(X̂0)⟩, ⟨M11(X̂0) X̂0²⟩, cached with M11 */
  double *FX, *FF, *D, *CX, *CF; /* scratch (p+1)² */
  double *buf;            /* scratch max(ns, 4 nm) */
  gsl_fft_real_wavetable *rwt;
  gsl_fft_real_workspace *rws;
  gsl_fft_halfcomplex_wavetable *hwt;
  gsl_fft_real_workspace *hws;
  es_energy_result res;
};

void es_energy_workspace_free(es_energy_workspace *ws) {
  if (!ws) return;
  free(ws->x0); free(ws->Bre); free(ws->Bim); free(ws->Tn); free(ws->M11); free(ws->Xn); free(ws->M12);
  free(ws->FX); free(ws->FF); free(ws->D); free(ws->CX); free(ws->CF); free(ws->buf);
  if (ws->rwt) gsl_fft_real_wavetable_free(ws->rwt);
  if (ws->rws) gsl_fft_real_workspace_free(ws->rws);
  if (ws->hwt) gsl_fft_halfcomplex_wavetable_free(ws->hwt);
  if (ws->hws) gsl_fft_real_workspace_free(ws->hws);
  for (int e = 0; e < 2; e++) {
    free(ws->res.re[e]);
    free(ws->res.im[e]);
  }
  free(ws);
}

es_energy_result *es_energy_workspace_result(es_energy_workspace *ws) { return &ws->res; }

/* c_m = (1/n) Σ_j f_j e^{-imψ_j}, m = 0..nm-1 (the Nyquist mode unhalved). */
static es_status spectrum(es_energy_workspace *ws, const double *f, double *re, double *im,
                          es_err *err) {
  return es_series_spectrum(ws->n, ws->nm, f, ws->buf, ws->rwt, ws->rws, re, im, "es_energy_spectrum", err);
}

es_status es_energy_workspace_alloc(es_energy_workspace **out, const es_limitcycle *lc, int cheb,
                                    es_err *err) {
  const char *fn = "es_energy_workspace_alloc";
  *out = NULL;
  if (!lc || lc->n < 8 || !lc->x)
    return es_err_set(err, ES_EINVAL, fn, "the cycle needs a grid of >= 8 points");
  if (cheb < 1 || cheb > 64)
    return es_err_set(err, ES_EINVAL, fn, "cheb: Chebyshev degree %d must lie in [1, 64]", cheb);
  es_energy_workspace *ws = calloc(1, sizeof *ws);
  if (!ws) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  int n = lc->n, p = cheb, q = p + 1, nm = n / 2 + 1;
  ws->n = n;
  ws->nm = nm;
  ws->p = p;
  ws->ns = 2 * n; /* samples π/n apart bracket the minimum; Newton polishes it */
  size_t qq = (size_t)q * q, qm = (size_t)q * nm;
  ws->x0 = malloc(sizeof(double) * (size_t)n);
  ws->Bre = malloc(sizeof(double) * qm);
  ws->Bim = malloc(sizeof(double) * qm);
  ws->Tn = malloc(sizeof(double) * qq);
  ws->M11 = malloc(sizeof(double) * (size_t)q);
  ws->Xn = malloc(sizeof(double) * (size_t)q);
  ws->M12 = malloc(sizeof(double) * qq);
  ws->FX = malloc(sizeof(double) * qq);
  ws->FF = malloc(sizeof(double) * qq);
  ws->D = malloc(sizeof(double) * qq);
  ws->CX = malloc(sizeof(double) * qq);
  ws->CF = malloc(sizeof(double) * qq);
  ws->buf = malloc(sizeof(double) * (size_t)(4 * nm > ws->ns ? 4 * nm : ws->ns));
  ws->rwt = gsl_fft_real_wavetable_alloc((size_t)n);
  ws->rws = gsl_fft_real_workspace_alloc((size_t)n);
  ws->hwt = gsl_fft_halfcomplex_wavetable_alloc((size_t)ws->ns);
  ws->hws = gsl_fft_real_workspace_alloc((size_t)ws->ns);
  ws->res.nmodes = nm;
  int ok = ws->x0 && ws->Bre && ws->Bim && ws->Tn && ws->M11 && ws->Xn && ws->M12 && ws->FX && ws->FF && ws->D &&
           ws->CX && ws->CF && ws->buf && ws->rwt && ws->rws && ws->hwt && ws->hws;
  for (int e = 0; e < 2; e++)
    ok = ok && (ws->res.re[e] = calloc((size_t)nm, sizeof(double))) &&
         (ws->res.im[e] = calloc((size_t)nm, sizeof(double)));
  if (!ok) {
    es_energy_workspace_free(ws);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for n = %d, degree %d", n, p);
  }
  double lo = lc->x[0], hi = lc->x[0];
  for (int j = 0; j < n; j++) {
    if (!isfinite(lc->x[j])) {
      es_energy_workspace_free(ws);
      return es_err_set(err, ES_EINVAL, fn, "cycle is not finite at node %d", j);
    }
    ws->x0[j] = lc->x[j];
    lo = fmin(lo, lc->x[j]);
    hi = fmax(hi, lc->x[j]);
  }
  /* the continuous cycle reaches ±x_max: keep every value inside the range */
  if (lc->x_max > hi) hi = lc->x_max;
  if (-lc->x_max < lo) lo = -lc->x_max;
  ws->c = 0.5 * (hi + lo);
  ws->h = 0.5 * (hi - lo) * (1 + 1e-12);
  if (!(ws->h > 0)) {
    es_energy_workspace_free(ws);
    return es_err_set(err, ES_EINVAL, fn, "degenerate cycle (zero amplitude)");
  }
  if (n % 2 == 0 && lo == -hi) {
    double ex = 0;
    for (int j = 0; j < n / 2; j++) ex = fmax(ex, fabs(ws->x0[j] + ws->x0[j + n / 2]));
    ws->halfwave = ex <= 1e-12 * hi;
    if (ws->halfwave) ws->c = 0;
  }
  for (int k = 0; k < q; k++) {
    double T[65];
    es_series_chebyshev(p, cos(M_PI * (k + 0.5) / q), T);
    for (int a = 0; a < q; a++) ws->Tn[a * q + k] = T[a];
  }
  double *fb = malloc(sizeof(double) * (size_t)n * q);
  if (!fb) {
    es_energy_workspace_free(ws);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  for (int j = 0; j < n; j++) {
    double T[65];
    es_series_chebyshev(p, (ws->x0[j] - ws->c) / ws->h, T);
    for (int a = 0; a < q; a++) fb[(size_t)a * n + j] = T[a];
  }
  es_status s = ES_OK;
  for (int a = 0; a < q && s == ES_OK; a++)
    s = spectrum(ws, fb + (size_t)a * n, ws->Bre + (size_t)a * nm, ws->Bim + (size_t)a * nm, err);
  free(fb);
  if (s != ES_OK) {
    es_energy_workspace_free(ws);
    return es_err_chain(err, fn);
  }
  *out = ws;
  return ES_OK;
}

double es_energy_eval(const es_energy_result *r, es_energy_kind kind, double dphi, double *deriv) {
  double v;
  es_series_eval(r->re[kind], r->im[kind], r->nmodes, dphi, &v, deriv, NULL);
  return v + r->constant[kind];
}

/* Ĥ_m = Σ_a conj(B̂_a,m) Σ_b C_ab B̂_b,m: the series of ⟨Σ C_ab T_a(ξ1) T_b(ξ2)⟩_ψ,
 * for both energies in one pass over the spectra. With half-wave symmetry
 * only a ≡ b (mod 2) and modes of that parity count. */
static void correlate(es_energy_workspace *ws, const double *CX, const double *CF,
                      es_energy_result *r) {
  int q = ws->p + 1, nm = ws->nm, sym = ws->halfwave;
  double *xre = r->re[0], *xim = r->im[0], *fre = r->re[1], *fim = r->im[1];
  double *sxr = ws->buf, *sxi = sxr + nm, *sfr = sxi + nm, *sfi = sfr + nm;
  for (int m = 0; m < nm; m++) xre[m] = xim[m] = fre[m] = fim[m] = 0;
  for (int a = 0; a < q; a++) {
    int m0 = sym ? (a & 1) : 0, dm = sym ? 2 : 1;
    for (int m = m0; m < nm; m += dm) sxr[m] = sxi[m] = sfr[m] = sfi[m] = 0;
    for (int b = 0; b < q; b++) {
      if (sym && ((a ^ b) & 1)) continue;
      double cx = CX[a * q + b], cf = CF[a * q + b];
      if (cx == 0 && cf == 0) continue;
      const double *rr = ws->Bre + (size_t)b * nm, *ri = ws->Bim + (size_t)b * nm;
      for (int m = m0; m < nm; m += dm) {
        sxr[m] += cx * rr[m];
        sxi[m] += cx * ri[m];
        sfr[m] += cf * rr[m];
        sfi[m] += cf * ri[m];
      }
    }
    const double *lr = ws->Bre + (size_t)a * nm, *li = ws->Bim + (size_t)a * nm;
    for (int m = m0; m < nm; m += dm) {
      xre[m] += lr[m] * sxr[m] + li[m] * sxi[m];
      xim[m] += lr[m] * sxi[m] - li[m] * sxr[m];
      fre[m] += lr[m] * sfr[m] + li[m] * sfi[m];
      fim[m] += lr[m] * sfi[m] - li[m] * sfr[m];
    }
  }
  if (ws->n % 2 == 0) { /* Nyquist term c_N cos(Nx) in the 2 Re form */
    xre[nm - 1] *= 0.5;
    fre[nm - 1] *= 0.5;
  }
}

/* 2-D Chebyshev coefficients of f sampled at the node pairs (f[i q + j]). */
static void cheb2(es_energy_workspace *ws, const double *f, double *C) {
  int q = ws->p + 1;
  for (int a = 0; a < q; a++)
    for (int j = 0; j < q; j++) {
      double sum = 0;
      for (int i = 0; i < q; i++) sum += ws->Tn[a * q + i] * f[i * q + j];
      ws->D[a * q + j] = sum;
    }
  for (int a = 0; a < q; a++)
    for (int b = 0; b < q; b++) {
      double sum = 0;
      for (int j = 0; j < q; j++) sum += ws->D[a * q + j] * ws->Tn[b * q + j];
      C[a * q + b] = (2.0 / q) * (2.0 / q) * (a == 0 ? 0.5 : 1.0) * (b == 0 ? 0.5 : 1.0) * sum;
    }
}

/* Minimum, maximum and minimiser of one energy series: zero-padded inverse
 * FFT samples at ns points, the minimum polished by Newton on H'. */
static es_status analyse(es_energy_workspace *ws, int e, es_err *err) {
  es_energy_result *r = &ws->res;
  int nm = ws->nm, ns = ws->ns;
  double *b = ws->buf;
  memset(b, 0, sizeof(double) * (size_t)ns);
  b[0] = r->re[e][0];
  for (int m = 1; m < nm; m++) { /* samples at x_i = -π + 2πi/ns */
    double sg = (m & 1) ? -1.0 : 1.0;
    b[2 * m - 1] = sg * r->re[e][m];
    b[2 * m] = sg * r->im[e][m];
  }
  int st = gsl_fft_halfcomplex_backward(b, 1, (size_t)ns, ws->hwt, ws->hws);
  if (st) return es_err_gsl(err, st, "es_energy_analyse", "inverse FFT");
  int imin = 0, imax = 0;
  for (int i = 1; i < ns; i++) {
    if (b[i] < b[imin]) imin = i;
    if (b[i] > b[imax]) imax = i;
  }
  double hstep = 2 * M_PI / ns, x0 = -M_PI + imin * hstep, x = x0, v, d1, d2;
  double vmin = b[imin], xmin = x0;
  for (int it = 0; it < 30; it++) {
    es_series_eval(r->re[e], r->im[e], nm, x, &v, &d1, &d2);
    if (!(d2 > 0)) break;
    double step = d1 / d2;
    x -= step;
    if (fabs(x - x0) > hstep) break;
    if (fabs(step) < 1e-15) {
      es_series_eval(r->re[e], r->im[e], nm, x, &v, NULL, NULL);
      if (v <= vmin) vmin = v, xmin = x;
      break;
    }
  }
  xmin = es_phase_wrap(xmin);
  if (xmin <= -M_PI) xmin = M_PI;
  r->min_dphi[e] = xmin;
  r->min[e] = vmin + r->constant[e];
  r->max[e] = b[imax] + r->constant[e];
  double h0, hpi;
  es_series_eval(r->re[e], r->im[e], nm, 0.0, &h0, NULL, NULL);
  es_series_eval(r->re[e], r->im[e], nm, M_PI, &hpi, NULL, NULL);
  r->in_minus_anti[e] = h0 - hpi;
  r->state[e] = es_gamma_classify(xmin);
  return ES_OK;
}

es_status es_energy_compute(es_energy_workspace *ws, const es_pair *g, double k,
                            es_geometry geometry, es_err *err) {
  const char *fn = "es_energy_compute";
  if (!(k > 0)) return es_err_set(err, ES_EINVAL, fn, "stiffness k = %g must be positive", k);
  int q = ws->p + 1, n = ws->n;
  es_energy_result *r = &ws->res;
  double k2 = k * k;
  if (geometry == ES_GEOMETRY_FROZEN) {
    double M[4], Mi[4];
    es_compliance_matrix(g, 0, 0, M);
    if (!(M[0] * M[3] - M[1] * M[2] > 0) || es_compliance_inverse(M, Mi, err) != ES_OK)
      return es_err_premise(err, ES_PREMISE_SINGULAR_M, fn,
                            "compliance matrix is singular or indefinite at X = 0 (cells too "
                            "close?)");
    double s2 = 0;
    for (int j = 0; j < n; j++) s2 += ws->x0[j] * ws->x0[j];
    s2 /= n;
    r->constant[ES_ENERGY_HX] = 0.5 * (Mi[0] + Mi[3]) * s2;
    r->constant[ES_ENERGY_HF] = 0.5 * k2 * (M[0] + M[3]) * s2;
    /* m X1 X2 with X = c + h ξ is exactly of degree one in each ξ */
    for (int i = 0; i < q * q; i++) ws->CX[i] = ws->CF[i] = 0;
    double mX = Mi[1], mF = k2 * M[1], c = ws->c, h = ws->h;
    double basis[4] = {c * c, c * h, c * h, h * h};
    int idx[4] = {0, 1, q, q + 1};
    for (int t = 0; t < 4 && q > 1; t++) {
      ws->CX[idx[t]] = mX * basis[t];
      ws->CF[idx[t]] = mF * basis[t];
    }
  } else {
    if (!ws->ms_valid || !es_compliance_same_cells(&ws->ms_pair, g)) {
      for (int i = 0; i < q; i++) ws->M11[i] = es_compliance_self(g, ws->c + ws->h * ws->Tn[q + i]);
      /* Δφ-independent parts ⟨½X²/M11(X)⟩, ⟨½k²M11(X)X²⟩ (one cell each):
       * like M11, they depend on the medium only */
      double sx = 0, sf = 0;
      for (int j = 0; j < n; j++) {
        double X = ws->x0[j], M11 = es_compliance_self(g, X);
        if (!(M11 > 0))
          return es_err_set(err, ES_EINVAL, fn, "self-compliance %g is not positive at X = %g",
                            M11, X);
        sx += X * X / M11;
        sf += M11 * X * X;
      }
      ws->sx = sx / n;
      ws->sf = sf / n;
      ws->ms_pair = *g;
      ws->ms_valid = 1;
    }
    r->constant[ES_ENERGY_HX] = ws->sx; /* ½ + ½ for the two cells */
    r->constant[ES_ENERGY_HF] = k2 * ws->sf;
    /* M12 at all node pairs in one batch (the same values as one at a time) */
    for (int i = 0; i < q; i++) ws->Xn[i] = ws->c + ws->h * ws->Tn[q + i];
    es_compliance_cross_grid(g, q, ws->Xn, q, ws->Xn, ws->M12);
    for (int i = 0; i < q; i++) {
      double X1 = ws->Xn[i], A1 = ws->M11[i];
      for (int j = 0; j < q; j++) {
        double X2 = ws->Xn[j], A2 = ws->M11[j];
        double M12 = ws->M12[i * q + j], det = A1 * A2 - M12 * M12;
        if (!(det > 0) || !isfinite(det))
          return es_err_set(err, ES_EINVAL, fn,
                            "compliance matrix is singular or indefinite at X = (%g, %g): "
                            "det = %g (cells too close?)", X1, X2, det);
        /* ½XᵀM⁻¹X − ½X1²/M11 − ½X2²/M22, written without cancellation:
         * (M⁻¹)11 − 1/M11 = M12²/(M11 det) */
        double r2 = M12 * M12 / det;
        ws->FX[i * q + j] = 0.5 * r2 * (X1 * X1 / A1 + X2 * X2 / A2) - M12 / det * X1 * X2;
        ws->FF[i * q + j] = k2 * M12 * X1 * X2;
      }
    }
    cheb2(ws, ws->FX, ws->CX);
    cheb2(ws, ws->FF, ws->CF);
  }
  correlate(ws, ws->CX, ws->CF, r);
  for (int e = 0; e < 2; e++)
    if (analyse(ws, e, err) != ES_OK) return es_err_chain(err, fn);
  return ES_OK;
}

es_status es_energy_compute_nodal(const es_limitcycle *lc, const es_pair *g, double k,
                                  es_geometry geometry, double *HX, double *HF, es_err *err) {
  const char *fn = "es_energy_compute_nodal";
  if (!(k > 0)) return es_err_set(err, ES_EINVAL, fn, "stiffness k = %g must be positive", k);
  int n = lc->n;
  double M[4], Mi[4];
  es_compliance_matrix(g, 0, 0, M);
  if (es_compliance_inverse(M, Mi, err) != ES_OK) return es_err_chain(err, fn);
  for (int j = 0; j < n; j++) {
    double sx = 0, sf = 0;
    for (int i = 0; i < n; i++) {
      double X1 = lc->x[i], X2 = lc->x[(i + j) % n];
      if (geometry != ES_GEOMETRY_FROZEN) {
        es_compliance_matrix(g, X1, X2, M);
        if (es_compliance_inverse(M, Mi, err) != ES_OK) return es_err_chain(err, fn);
      }
      sx += 0.5 * (X1 * (Mi[0] * X1 + Mi[1] * X2) + X2 * (Mi[2] * X1 + Mi[3] * X2));
      sf += 0.5 * k * k * (X1 * (M[0] * X1 + M[1] * X2) + X2 * (M[2] * X1 + M[3] * X2));
    }
    HX[j] = sx / n;
    HF[j] = sf / n;
  }
  return ES_OK;
}

/* ---- the gradient split ------------------------------------------------------------ */

es_status es_energy_split_prc(const es_limitcycle *lc, const es_prc *z, double *c,
                              double *cosine, es_prc *grad, es_prc *perp, es_err *err) {
  const char *fn = "es_energy_split_prc";
  if (grad) memset(grad, 0, sizeof *grad);
  if (perp) memset(perp, 0, sizeof *perp);
  if (!lc || !z || lc->n != z->n || lc->n < 2 || !(lc->T0 > 0))
    return es_err_set(err, ES_EINVAL, fn, "cycle and phase sensitivity must share a grid");
  int n = lc->n;
  double om = 2 * M_PI / lc->T0, zg = 0, gg = 0, zz = 0;
  /* dX̂0/dψ = (dx/dt)/Ω0 = y/Ω0 on the cycle */
  for (int j = 0; j < n; j++) {
    double dx = lc->y[j] / om;
    zg += z->Zy[j] * dx;
    gg += dx * dx;
    zz += z->Zy[j] * z->Zy[j];
  }
  if (!(gg > 0) || !(zz > 0))
    return es_err_set(err, ES_EINVAL, fn, "the cycle does not move or Zy vanishes");
  double cc = zg / gg;
  *c = cc;
  *cosine = zg / sqrt(gg * zz);
  es_status s = ES_OK;
  if (grad && (s = es_prc_alloc(grad, n, err)) == ES_OK) {
    grad->Omega0 = z->Omega0;
    grad->residual = z->residual;
    for (int j = 0; j < n; j++) {
      grad->Zx[j] = 0;
      grad->Zy[j] = cc * lc->y[j] / om;
    }
  }
  if (s == ES_OK && perp && (s = es_prc_alloc(perp, n, err)) == ES_OK) {
    perp->Omega0 = z->Omega0;
    perp->residual = z->residual;
    for (int j = 0; j < n; j++) {
      perp->Zx[j] = z->Zx[j];
      perp->Zy[j] = z->Zy[j] - cc * lc->y[j] / om;
    }
  }
  if (s != ES_OK) {
    if (grad) es_prc_free(grad);
    if (perp) es_prc_free(perp);
    return es_err_chain(err, fn);
  }
  return ES_OK;
}

struct es_energy_split_workspace {
  es_gamma_workspace *ws[3];
  double c, cosine;
};

void es_energy_split_free(es_energy_split_workspace *sw) {
  if (!sw) return;
  for (int i = 0; i < 3; i++) es_gamma_workspace_free(sw->ws[i]);
  free(sw);
}

es_status es_energy_split_alloc(es_energy_split_workspace **out, const es_limitcycle *lc,
                                const es_prc *z, int cheb, es_err *err) {
  const char *fn = "es_energy_split_alloc";
  *out = NULL;
  es_energy_split_workspace *sw = calloc(1, sizeof *sw);
  if (!sw) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  es_prc zg, zp;
  es_status s = es_energy_split_prc(lc, z, &sw->c, &sw->cosine, &zg, &zp, err);
  if (s == ES_OK) s = es_gamma_workspace_alloc(&sw->ws[0], lc, z, cheb, err);
  if (s == ES_OK) s = es_gamma_workspace_alloc(&sw->ws[1], lc, &zg, cheb, err);
  if (s == ES_OK) s = es_gamma_workspace_alloc(&sw->ws[2], lc, &zp, cheb, err);
  es_prc_free(&zg);
  es_prc_free(&zp);
  if (s != ES_OK) {
    es_energy_split_free(sw);
    return es_err_chain(err, fn);
  }
  *out = sw;
  return ES_OK;
}

const es_gamma_result *es_energy_split_gamma(es_energy_split_workspace *sw, int which) {
  return es_gamma_workspace_result(sw->ws[which]);
}

/* ⟨f g⟩ over the circle of two real series Σ c_m e^{imx} + c.c. */
static double inner(const double *fre, const double *fim, const double *gre, const double *gim,
                    int nm) {
  double s = fre[0] * gre[0];
  for (int m = 1; m < nm; m++) s += 2 * (fre[m] * gre[m] + fim[m] * gim[m]);
  return s;
}

es_status es_energy_split_compute(es_energy_split_workspace *sw, const es_pair *g, double k,
                                  es_geometry geometry, double scale,
                                  const es_energy_result *en, es_energy_split *o, es_err *err) {
  const char *fn = "es_energy_split_compute";
  for (int i = 0; i < 3; i++) {
    es_status s = es_gamma_compute(sw->ws[i], g, k, geometry, scale, err);
    /* the parts alone may have no roots or cancel: only the full Γ must be sound */
    if (s != ES_OK) return es_err_chain(err, fn);
  }
  const es_gamma_result *r = es_gamma_workspace_result(sw->ws[0]);
  const es_gamma_result *rg = es_gamma_workspace_result(sw->ws[1]);
  const es_gamma_result *rp = es_gamma_workspace_result(sw->ws[2]);
  o->c = sw->c;
  o->cosine = sw->cosine;
  o->dphi_star = r->dphi_star;
  o->dGamma = r->dGamma;
  o->dGamma_grad = rg->dGamma;
  o->dGamma_perp = rp->dGamma;
  o->slope = o->slope_grad = o->slope_perp = o->gradient_share = NAN;
  if (!isnan(r->dphi_star)) {
    es_gamma_eval(r, 0, r->dphi_star, &o->slope);
    es_gamma_eval(rg, 0, r->dphi_star, &o->slope_grad);
    es_gamma_eval(rp, 0, r->dphi_star, &o->slope_perp);
    o->gradient_share = o->slope_grad / o->slope;
  }
  o->descent[0] = o->descent[1] = NAN;
  if (en) {
    int nm = r->nmodes < en->nmodes ? r->nmodes : en->nmodes;
    double *dre = malloc(sizeof(double) * 2 * (size_t)nm);
    if (!dre) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
    double *dim = dre + nm;
    for (int e = 0; e < 2; e++) {
      for (int m = 0; m < nm; m++) { /* H' = Σ i m c_m e^{imx} + c.c. */
        dre[m] = -m * en->im[e][m];
        dim[m] = m * en->re[e][m];
      }
      double gh = inner(r->gre, r->gim, dre, dim, nm);
      double gg = inner(r->gre, r->gim, r->gre, r->gim, nm);
      double hh = inner(dre, dim, dre, dim, nm);
      o->descent[e] = gg > 0 && hh > 0 ? -gh / sqrt(gg * hh) : NAN;
    }
    free(dre);
  }
  return ES_OK;
}

int es_energy_multistable(const es_gamma_result *r) {
  if (r->nstable < 2) return 0;
  int near0 = 0, nearpi = 0;
  for (int i = 0; i < r->nstable; i++) {
    double a = fabs(es_phase_wrap(r->stable[i]));
    near0 += a < 0.1;
    nearpi += fabs(M_PI - a) < 0.1;
  }
  return near0 != r->nstable && nearpi != r->nstable;
}

/* ---- maps -------------------------------------------------------------------------- */

void es_energy_map_free(es_energy_map *m) {
  free(m->theta1); free(m->theta2); free(m->state_HX); free(m->state_HF);
  free(m->HX_in_minus_anti); free(m->HF_in_minus_anti);
  free(m->state); free(m->multistable); free(m->gradient_share);
  memset(m, 0, sizeof *m);
}

double es_energy_agreement(const signed char *a, const signed char *b, const signed char *skip,
                           long n) {
  long same = 0, count = 0;
  for (long i = 0; i < n; i++) {
    if (skip && skip[i]) continue;
    count++;
    same += a[i] == b[i];
  }
  return count ? (double)same / (double)count : NAN;
}

es_status es_energy_map_compute(const es_energy_map_config *cfg, const es_limitcycle *lc,
                                const es_prc *z, double d, int n1, int n2, es_energy_map *m,
                                es_err *err) {
  const char *fn = "es_energy_map_compute";
  memset(m, 0, sizeof *m);
  /* the grid of es_statemap, so that cells correspond one to one */
  es_status s = es_statemap_grid_alloc(n1, n2, &m->theta1, &m->theta2, err);
  if (s == ES_OK) s = es_compliance_check_separation(&cfg->pair, 0.0, 0.0, d, err);
  if (s != ES_OK) {
    es_energy_map_free(m);
    return es_err_chain(err, fn);
  }
  size_t cells = (size_t)n1 * (size_t)n2;
  m->n1 = n1;
  m->n2 = n2;
  m->d = d;
  m->state_HX = malloc(cells);
  m->state_HF = malloc(cells);
  m->HX_in_minus_anti = malloc(sizeof(double) * cells);
  m->HF_in_minus_anti = malloc(sizeof(double) * cells);
  int ok = m->state_HX && m->state_HF && m->HX_in_minus_anti &&
           m->HF_in_minus_anti;
  if (z) {
    m->state = malloc(cells);
    m->multistable = malloc(cells);
    m->gradient_share = malloc(sizeof(double) * cells);
    ok = ok && m->state && m->multistable && m->gradient_share;
  }
  if (!ok) {
    es_energy_map_free(m);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for %zu cells", cells);
  }
  es_status shared = ES_OK;
  es_err first;
  es_err_clear(&first);
#pragma omp parallel
  {
    es_err e;
    es_err_clear(&e);
    es_energy_workspace *ew = NULL;
    es_energy_split_workspace *sw = NULL;
    es_status ls = es_energy_workspace_alloc(&ew, lc, cfg->cheb, &e);
    if (ls == ES_OK && z) ls = es_energy_split_alloc(&sw, lc, z, cfg->cheb, &e);
    es_pair g = cfg->pair;
#pragma omp for schedule(dynamic, 8)
    for (long c = 0; c < (long)cells; c++) {
      if (ls != ES_OK) continue;
      int i = (int)(c / n2), j = (int)(c % n2);
      es_compliance_pair_set(&g, m->theta1[i], m->theta2[j], d);
      ls = es_energy_compute(ew, &g, cfg->k, cfg->geometry, &e);
      if (ls != ES_OK) continue;
      const es_energy_result *r = es_energy_workspace_result(ew);
      m->state_HX[c] = (signed char)r->state[ES_ENERGY_HX];
      m->state_HF[c] = (signed char)r->state[ES_ENERGY_HF];
      m->HX_in_minus_anti[c] = r->in_minus_anti[ES_ENERGY_HX];
      m->HF_in_minus_anti[c] = r->in_minus_anti[ES_ENERGY_HF];
      if (z) {
        es_energy_split sp;
        ls = es_energy_split_compute(sw, &g, cfg->k, cfg->geometry, cfg->coupling_scale, NULL,
                                     &sp, &e);
        if (ls != ES_OK) continue;
        const es_gamma_result *rg = es_energy_split_gamma(sw, 0);
        m->state[c] = (signed char)rg->state;
        m->multistable[c] = (signed char)es_energy_multistable(rg);
        m->gradient_share[c] = sp.gradient_share;
      }
    }
    es_err_keep_first(ls, &e, &shared, &first);
    es_energy_workspace_free(ew);
    es_energy_split_free(sw);
  }
  if (shared != ES_OK) {
    *err = first;
    es_energy_map_free(m);
    return es_err_chain(err, fn);
  }
  return ES_OK;
}

/* ---- the selections across mu ------------------------------------------------------ */
int es_energy_mu_points(double mu, int n_min) {
  int n = 128;
  if (mu > 4) n = 128 * (1 << (int)ceil(log2(mu / 4) - 1e-12));
  if (n > 4096) n = 4096;
  return n > n_min ? n : n_min;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Median of the finite values (NAN if none or out of memory). */
static double median(const double *v, long n) {
  double *w = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  if (!w) return NAN;
  long k = 0;
  for (long i = 0; i < n; i++)
    if (isfinite(v[i])) w[k++] = v[i];
  double m = NAN;
  if (k) {
    qsort(w, (size_t)k, sizeof(double), cmp_double);
    m = k % 2 ? w[k / 2] : 0.5 * (w[k / 2 - 1] + w[k / 2]);
  }
  free(w);
  return m;
}

es_status es_energy_mu_compute(const es_energy_mu_config *c, double mu, es_energy_mu_row *row,
                               es_err *err) {
  const es_energy_map_config *cfg = &c->map;
  es_limitcycle lc = {0};
  es_prc z = {0};
  es_energy_map m = {0};
  es_energy_split_workspace *sw = NULL;
  memset(row, 0, sizeof *row);
  row->n = es_energy_mu_points(mu, c->n_min);
  es_status s = es_limitcycle_compute(&lc, mu, row->n, c->rtol, NULL, NULL, err);
  if (s == ES_OK) s = es_prc_adjoint(&lc, c->rtol, &z, err);
  if (s == ES_OK)
    s = es_energy_split_prc(&lc, &z, &row->projection_coefficient, &row->projection_cosine,
                            NULL, NULL, err);
  if (s == ES_OK) { /* the premise at the closest (collinear) pair of the map */
    es_pair g = cfg->pair;
    es_compliance_pair_set(&g, 0, 0, c->d);
    es_weak_report rep;
    es_err e;
    es_err_clear(&e);
    es_weak_check(&g, cfg->k, lc.x_max, lc.floquet, cfg->geometry, cfg->coupling_scale, &rep, &e);
    row->weak_verdict = rep.verdict;
  }
  if (s == ES_OK) s = es_energy_map_compute(cfg, &lc, &z, c->d, c->n_theta1, c->n_theta2, &m, err);
  if (s == ES_OK) {
    long cells = (long)m.n1 * m.n2, cnt[3] = {0, 0, 0};
    for (long i = 0; i < cells; i++) {
      cnt[(int)m.state[i]]++;
      row->multistable += m.multistable[i] != 0;
      row->HX_in_phase += m.state_HX[i] == ES_STATE_IN_PHASE;
      row->HF_in_phase += m.state_HF[i] == ES_STATE_IN_PHASE;
    }
    row->agree_HX = es_energy_agreement(m.state, m.state_HX, NULL, cells);
    row->agree_HF = es_energy_agreement(m.state, m.state_HF, NULL, cells);
    row->agree_HX_single = es_energy_agreement(m.state, m.state_HX, m.multistable, cells);
    row->agree_HF_single = es_energy_agreement(m.state, m.state_HF, m.multistable, cells);
    row->in_phase = cnt[0];
    row->anti_phase = cnt[1];
    row->intermediate = cnt[2];
    row->gradient_share_median = median(m.gradient_share, cells);
  }
  if (s == ES_OK) s = es_energy_split_alloc(&sw, &lc, &z, cfg->cheb, err);
  for (int i = 0; s == ES_OK && i < ES_SCENE_COUNT; i++) {
    const es_scene *sc = es_scene_get(i);
    es_pair g = cfg->pair;
    es_compliance_pair_set(&g, sc->theta1, sc->theta2, sc->d_over_l * cfg->pair.l);
    es_energy_split sp;
    s = es_energy_split_compute(sw, &g, cfg->k, cfg->geometry, cfg->coupling_scale, NULL, &sp,
                                err);
    if (s == ES_OK) row->gradient_share_scene[i] = sp.gradient_share;
  }
  es_energy_split_free(sw);
  es_energy_map_free(&m);
  es_prc_free(&z);
  es_limitcycle_free(&lc);
  if (s != ES_OK) {
    char ctx[64];
    snprintf(ctx, sizeof ctx, "mu = %g", mu);
    return es_err_context(err, ctx);
  }
  return ES_OK;
}

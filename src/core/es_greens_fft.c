/* es_greens_fft: K = G*S on a periodic FFT grid (see the header for what the
 * grid costs in accuracy). */
#include "es_greens_fft.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_complex.h>
#include <math.h>
#include <stdlib.h>

struct es_greens_grid {
  double L, h;
  int N;
  double *kxx, *kxy, *kyy; /* node (i, j) at x = j h, y = i h: index i N + j */
};

void es_greens_fft_free(es_greens_grid *g) {
  if (!g) return;
  free(g->kxx);
  free(g->kxy);
  free(g->kyy);
  free(g);
}

/* In-place 2-D backward (unnormalised, e^{+ikx}) transform of N x N complex
 * values: rows, then columns. */
static int fft2_backward(double *z, int N, gsl_fft_complex_wavetable *wt,
                         gsl_fft_complex_workspace *ws) {
  for (int i = 0; i < N; i++) {
    int st = gsl_fft_complex_backward(z + 2 * (size_t)i * N, 1, (size_t)N, wt, ws);
    if (st) return st;
  }
  for (int j = 0; j < N; j++) {
    int st = gsl_fft_complex_backward(z + 2 * (size_t)j, (size_t)N, (size_t)N, wt, ws);
    if (st) return st;
  }
  return GSL_SUCCESS;
}

es_status es_greens_fft_alloc(es_greens_grid **out, const es_substrate *m, double L, int N,
                              es_err *err) {
  const char *fn = "es_greens_fft_alloc";
  *out = NULL;
  if (!(L > 0) || !isfinite(L) || N < 16 || N > 4096)
    return es_err_set(err, ES_EINVAL, fn, "box L = %g um, N = %d: need L > 0, 16 <= N <= 4096",
                      L, N);
  if (es_substrate_check(m, err) != ES_OK) return es_err_chain(err, fn);
  size_t nn = (size_t)N * (size_t)N;
  es_greens_grid *g = calloc(1, sizeof *g);
  double *z = malloc(sizeof(double) * 2 * nn);
  gsl_fft_complex_wavetable *wt = gsl_fft_complex_wavetable_alloc((size_t)N);
  gsl_fft_complex_workspace *ws = gsl_fft_complex_workspace_alloc((size_t)N);
  if (g) {
    g->kxx = malloc(sizeof(double) * nn);
    g->kxy = malloc(sizeof(double) * nn);
    g->kyy = malloc(sizeof(double) * nn);
  }
  es_status s = ES_OK;
  if (!g || !z || !wt || !ws || !g->kxx || !g->kxy || !g->kyy)
    s = es_err_set(err, ES_ENOMEM, fn, "out of memory for a %d x %d grid", N, N);
  if (s == ES_OK) {
    g->L = L;
    g->N = N;
    g->h = L / N;
    const double s2 = m->sigma * m->sigma, dk = 2 * M_PI / L, norm = 1 / (L * L);
    /* K̃ is real and even, so every component transforms to a real field:
     * two of them share one complex transform (xx real, xy imaginary). */
    for (int pass = 0; pass < 2 && s == ES_OK; pass++) {
      for (int i = 0; i < N; i++) {
        double ky = dk * (i < N / 2 ? i : i - N);
        for (int j = 0; j < N; j++) {
          double kx = dk * (j < N / 2 ? j : j - N), k2 = kx * kx + ky * ky;
          double *c = z + 2 * ((size_t)i * N + j);
          if (k2 == 0) { /* the zero mode: the 1/L offset of the header */
            c[0] = c[1] = 0;
            continue;
          }
          double gL, gT, pre = norm * exp(-0.5 * s2 * k2);
          es_substrate_fourier(m, sqrt(k2), &gL, &gT);
          /* g_L k̂k̂ + g_T (1 - k̂k̂) = g_T - (g_T - g_L) k̂k̂ */
          if (pass == 0) {
            c[0] = pre * (gT - (gT - gL) * kx * kx / k2);
            c[1] = -pre * (gT - gL) * kx * ky / k2;
          } else {
            c[0] = pre * (gT - (gT - gL) * ky * ky / k2);
            c[1] = 0;
          }
        }
      }
      int st = fft2_backward(z, N, wt, ws);
      if (st) {
        s = es_err_gsl(err, st, fn, "2-D FFT of the kernel");
        break;
      }
      for (size_t q = 0; q < nn; q++) {
        if (pass == 0) {
          g->kxx[q] = z[2 * q];
          g->kxy[q] = z[2 * q + 1];
        } else {
          g->kyy[q] = z[2 * q];
        }
      }
    }
  }
  free(z);
  if (wt) gsl_fft_complex_wavetable_free(wt);
  if (ws) gsl_fft_complex_workspace_free(ws);
  if (s != ES_OK) {
    es_greens_fft_free(g);
    return s;
  }
  *out = g;
  return ES_OK;
}

static inline int wrap_index(long i, int N) {
  long r = i % N;
  return (int)(r < 0 ? r + N : r);
}

/* Cubic Lagrange weights on the nodes -1, 0, 1, 2 for 0 <= t < 1. */
static inline void lagrange4(double t, double w[4]) {
  double tm1 = t - 1, tm2 = t - 2, tp1 = t + 1;
  w[0] = -t * tm1 * tm2 / 6;
  w[1] = tp1 * tm1 * tm2 / 2;
  w[2] = -tp1 * t * tm2 / 2;
  w[3] = tp1 * t * tm1 / 6;
}

void es_greens_fft_kernel(const es_greens_grid *g, double x, double y, double K[3]) {
  double u = x / g->h, v = y / g->h;
  double fu = floor(u), fv = floor(v), wx[4], wy[4];
  lagrange4(u - fu, wx);
  lagrange4(v - fv, wy);
  long j0 = (long)fu - 1, i0 = (long)fv - 1;
  int N = g->N, jj[4];
  for (int b = 0; b < 4; b++) jj[b] = wrap_index(j0 + b, N);
  double sxx = 0, sxy = 0, syy = 0;
  for (int a = 0; a < 4; a++) {
    size_t row = (size_t)wrap_index(i0 + a, N) * (size_t)N;
    double rxx = 0, rxy = 0, ryy = 0;
    for (int b = 0; b < 4; b++) {
      size_t q = row + (size_t)jj[b];
      rxx += wx[b] * g->kxx[q];
      rxy += wx[b] * g->kxy[q];
      ryy += wx[b] * g->kyy[q];
    }
    sxx += wy[a] * rxx;
    sxy += wy[a] * rxy;
    syy += wy[a] * ryy;
  }
  K[0] = sxx;
  K[1] = sxy;
  K[2] = syy;
}

double es_greens_fft_project(const es_greens_grid *g, double x, double y, const double a[2],
                             const double b[2]) {
  double K[3];
  es_greens_fft_kernel(g, x, y, K);
  return a[0] * (K[0] * b[0] + K[1] * b[1]) + a[1] * (K[1] * b[0] + K[2] * b[1]);
}

void es_greens_fft_node(const es_greens_grid *g, int i, int j, double K[3]) {
  size_t q = (size_t)wrap_index(i, g->N) * (size_t)g->N + (size_t)wrap_index(j, g->N);
  K[0] = g->kxx[q];
  K[1] = g->kxy[q];
  K[2] = g->kyy[q];
}

double es_greens_fft_spacing(const es_greens_grid *g) { return g->h; }
int es_greens_fft_size(const es_greens_grid *g) { return g->N; }

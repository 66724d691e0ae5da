#include "es_series.h"

#include <math.h>
#include <string.h>

es_status es_series_spectrum(int n, int nm, const double *f, double *buf,
                             const gsl_fft_real_wavetable *wt, gsl_fft_real_workspace *w,
                             double *re, double *im, const char *who, es_err *err) {
  memcpy(buf, f, sizeof(double) * (size_t)n);
  int st = gsl_fft_real_transform(buf, 1, (size_t)n, wt, w);
  if (st) return es_err_gsl(err, st, who, "real FFT");
  re[0] = buf[0] / n;
  im[0] = 0;
  for (int m = 1; m < nm; m++) {
    if (2 * m == n) {
      re[m] = buf[n - 1] / n;
      im[m] = 0;
    } else {
      re[m] = buf[2 * m - 1] / n;
      im[m] = buf[2 * m] / n;
    }
  }
  return ES_OK;
}

void es_series_eval(const double *re, const double *im, int nm, double x, double *v,
                    double *d1, double *d2) {
  double s0 = re[0], s1 = 0, s2 = 0;
  double cr = cos(x), ci = sin(x), er = 1, ei = 0;
  for (int m = 1; m < nm; m++) {
    double t = er * cr - ei * ci;
    ei = er * ci + ei * cr;
    er = t;
    double rp = re[m] * er - im[m] * ei; /* Re(c e^{imx}) */
    double ip = re[m] * ei + im[m] * er; /* Im(c e^{imx}) */
    s0 += 2 * rp;
    s1 += -2 * m * ip;
    s2 += -2.0 * m * m * rp;
  }
  *v = s0;
  if (d1) *d1 = s1;
  if (d2) *d2 = s2;
}

void es_series_chebyshev(int p, double xi, double *T) {
  T[0] = 1;
  if (p >= 1) T[1] = xi;
  for (int a = 2; a <= p; a++) T[a] = 2 * xi * T[a - 1] - T[a - 2];
}

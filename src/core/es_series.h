/* es_series: the trigonometric and Chebyshev series the phase reduction is
 * written in (es_gamma, es_energy): spectra of functions sampled on the
 * uniform phase grid, their evaluation, and Chebyshev polynomials. */
#ifndef ES_SERIES_H
#define ES_SERIES_H

#include <gsl/gsl_fft_real.h>

#include "es_error.h"

/* Forward DFT of n real samples f (n as the wavetable wt was made for):
 * c_m = (1/n) Σ_j f_j e^{-imψ_j}, m = 0..nm-1, into re, im; buf holds n
 * doubles of scratch. For even n the Nyquist mode c_{n/2} is left unhalved
 * (products of spectra need it so; a synthesis halves it). ES_EFAIL naming
 * who (the caller's name) if GSL fails. */
es_status es_series_spectrum(int n, int nm, const double *f, double *buf,
                             const gsl_fft_real_wavetable *wt, gsl_fft_real_workspace *w,
                             double *re, double *im, const char *who, es_err *err);
/* v = c_0 + Σ_{m=1}^{nm-1} 2 Re(c_m e^{imx}) at x [rad], and its first and
 * second derivatives in x (d1, d2 may be NULL). e^{imx} by rotation: the
 * rounding grows like m·ε, harmless for m <= n/2. */
void es_series_eval(const double *re, const double *im, int nm, double x, double *v,
                    double *d1, double *d2);
/* T_0(ξ) .. T_p(ξ) into T[0..p] by the three-term recurrence. */
void es_series_chebyshev(int p, double xi, double *T);

#endif

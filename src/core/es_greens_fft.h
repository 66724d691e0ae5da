/* es_greens_fft: the smoothed Green tensor K = G*S evaluated the way
 * traction-force-microscopy codes do, on a periodic N x N grid of a box of
 * side L (spacing h = L/N) by an inverse 2-D FFT of its Fourier form
 *   K̃(k) = 2(1+ν)/(E k) (δ - ν k̂k̂) e^{-σ²k²/2},
 * the k = 0 mode (where K̃ ~ 1/k diverges) set to zero, then interpolated
 * off the grid (tensor-product cubic Lagrange, 4 x 4 nodes).
 * What it costs in accuracy (measured by bin/tradeoff, see es_tradeoff):
 *  - the periodic sum equals K plus its periodic images minus their mean:
 *    K_fft(r) = K(r) + c/L + O(r²/L³) with a constant isotropic c. The
 *    constant cancels exactly in the compliance sums (Σ s t = 0), leaving
 *    O(l d/L³) there;
 *  - aliasing of the truncated spectrum, ~e^{-σ²(π/h)²/2};
 *  - the interpolation, O(h⁴ K'''') between nodes.
 * Memory: 3 N² doubles for the grid plus 2 N² during the set-up. */
#ifndef ES_GREENS_FFT_H
#define ES_GREENS_FFT_H

#include "es_error.h"
#include "es_greens.h"

typedef struct es_greens_grid es_greens_grid;

/* Builds the grid (cost 3 complex 2-D FFTs of N², N >= 16, N <= 4096);
 * L in µm. The medium is copied. */
es_status es_greens_fft_alloc(es_greens_grid **out, const es_elastic *m, double L, int N,
                              es_err *err);
void es_greens_fft_free(es_greens_grid *g);
/* K at (x, y) interpolated from the grid, {xx, xy, yy}; (x, y) is taken
 * modulo the box, so keep |x|, |y| << L/2. */
void es_greens_fft_kernel(const es_greens_grid *g, double x, double y, double K[3]);
/* a·K(x, y)·b, as es_greens_kernel_project. */
double es_greens_fft_project(const es_greens_grid *g, double x, double y, const double a[2],
                             const double b[2]);
/* The grid value at node (i, j) (periodic indices): no interpolation. */
void es_greens_fft_node(const es_greens_grid *g, int i, int j, double K[3]);
double es_greens_fft_spacing(const es_greens_grid *g);
int es_greens_fft_size(const es_greens_grid *g);

#endif

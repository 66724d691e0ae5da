/* es_greens_fft: the smoothed Green tensor K = G*S evaluated the way
 * traction-force-microscopy codes do, on a periodic N x N grid of a box of
 * side L (spacing h = L/N) by an inverse 2-D FFT of its Fourier form
 *   K̃(k) = [g_L k̂k̂ + g_T (δ - k̂k̂)] e^{-σ²k²/2}
 * with the substrate type's Fourier compliances (half-space:
 * g_T = 2(1+ν)/(E k), g_L = (1-ν) g_T), the k = 0 mode (where the
 * half-space's K̃ ~ 1/k diverges) set to zero, then interpolated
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
#include "es_substrate.h"

typedef struct es_greens_grid es_greens_grid;

/* Builds the grid of side L [µm] with N x N nodes (spacing h = L/N; cost
 * two complex 2-D FFTs of N²) into *out from the substrate's Fourier
 * compliances. ES_EINVAL if L is not positive and finite, N lies outside
 * [16, 4096] or the substrate is invalid (es_substrate_check); ES_ENOMEM;
 * ES_EFAIL if a GSL FFT fails. *out is NULL on error. */
es_status es_greens_fft_alloc(es_greens_grid **out, const es_substrate *m, double L, int N,
                              es_err *err);
/* Frees the grid (NULL: no-op). */
void es_greens_fft_free(es_greens_grid *g);
/* K [µm/nN] at (x, y) [µm] interpolated from the grid, {xx, xy, yy}; (x, y)
 * is taken modulo the box, so keep |x|, |y| << L/2. No errors. */
void es_greens_fft_kernel(const es_greens_grid *g, double x, double y, double K[3]);
/* a·K(x, y)·b [µm/nN] for unit vectors a, b, as es_substrate_project. */
double es_greens_fft_project(const es_greens_grid *g, double x, double y, const double a[2],
                             const double b[2]);
/* The grid value at node (i, j) (row i: y = i h; column j: x = j h; indices
 * taken modulo N): no interpolation. */
void es_greens_fft_node(const es_greens_grid *g, int i, int j, double K[3]);
/* The node spacing h = L/N [µm]. */
double es_greens_fft_spacing(const es_greens_grid *g);
/* The number N of nodes per side. */
int es_greens_fft_size(const es_greens_grid *g);

#endif

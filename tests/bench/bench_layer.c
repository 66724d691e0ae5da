/* bench_layer: the workloads tests/bench/bench_layer.sh counts under
 * callgrind (instruction counts: the machine is shared, wall times are not
 * quoted). The paper's medium (σ = 5 µm, ν = 0.49, E = 1 kPa) on a no-slip
 * layer of h = 20 µm.
 *   bench_layer build            build the layer's table to rmax = 150 µm
 *   bench_layer half N           N projections a·K·b of the half-space
 *   bench_layer table N          the same on the layer (its table; built first)
 *   bench_layer exact N          N exact layer kernels (es_layer_kernel_exact, 1e-12)
 * at points 10 to 110 µm from the origin; prints a checksum (so that nothing
 * is optimised away). The per-call count is the difference of two runs
 * (N and 2N) over N: the set-up cancels. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "es_greens.h"
#include "es_layer.h"
#include "es_layer_type.h"

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: bench_layer build | half N | table N | exact N\n");
    return 2;
  }
  const char *mode = argv[1];
  long n = argc > 2 ? atol(argv[2]) : 0;
  es_substrate s;
  es_err err;
  es_layer_medium m = {5.0, 0.49, 1.0, 20.0, ES_LAYER_NO_SLIP};
  double a[2] = {cos(0.3), sin(0.3)}, b[2] = {cos(1.9), sin(1.9)}, sum = 0;
  if (!strcmp(mode, "half")) {
    es_substrate_init(&s, &es_greens_halfspace, 5.0, 0.49, 1.0);
  } else if (!strcmp(mode, "table") || !strcmp(mode, "build")) {
    if (es_layer_substrate_init(&s, 5.0, 0.49, 1.0, 20.0, ES_LAYER_NO_SLIP, 150.0, &err) != ES_OK) {
      fprintf(stderr, "bench_layer: %s\n", err.msg);
      return 1;
    }
    if (!strcmp(mode, "build")) n = 0;
  } else if (strcmp(mode, "exact")) {
    fprintf(stderr, "bench_layer: unknown mode '%s'\n", mode);
    return 2;
  }
  /* 1000 points, computed first and cycled (a fixed set-up: it cancels in
   * the difference of two runs) */
  enum { NP = 1000 };
  double px[NP], py[NP];
  for (int i = 0; i < NP; i++) {
    double r = 10.0 + 100.0 * ((double)((i * 7919) % NP) + 0.5) / NP, phi = 0.37 * i;
    px[i] = r * cos(phi);
    py[i] = r * sin(phi);
  }
  int exact = !strcmp(mode, "exact");
  for (long i = 0; i < n; i++) {
    double x = px[i % NP], y = py[i % NP];
    if (exact) {
      double r = hypot(x, y);
      double kp, kq;
      if (es_layer_kernel_exact(&m, r, 1e-12, &kp, &kq, NULL, &err) != ES_OK) {
        fprintf(stderr, "bench_layer: %s\n", err.msg);
        return 1;
      }
      sum += kp - kq;
    } else {
      sum += es_substrate_project(&s, x, y, a, b);
    }
  }
  printf("%s %ld %.17g\n", mode, n, sum);
  return 0;
}

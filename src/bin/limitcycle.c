/* limitcycle: the Rayleigh limit cycle (period, amplitude, Floquet exponent)
 * on the uniform phase grid, written as HDF5. */
#include <stdio.h>

#include "es_cli.h"
#include "es_h5.h"
#include "es_limitcycle.h"
#include "es_store.h"

static const char *const opts[] = {"n", "rtol", NULL};
static const es_stage stage = {
    "limitcycle",
    "limit cycle of x'' - mu (1 - x'^2) x' + x = 0 by Newton shooting on the section x' = 0 "
    "(phase 0 at max x), resampled at t_k = k T0/n",
    opts, NULL, NULL};

int main(int argc, char **argv) {
  es_params p;
  int rc = es_cli_start(&p, &stage, argc, argv);
  if (rc >= 0) return rc;
  es_err err;
  es_err_clear(&err);
  es_h5 *h = NULL;
  es_limitcycle lc = {0};
  if (es_h5_create(&h, p.output, stage.prog, &p, &err) != ES_OK) return es_cli_fail(stage.prog, &err);
  double t0 = es_cli_clock();
  es_status s = es_limitcycle_compute(&lc, p.mu, p.n, p.rtol, NULL, NULL, &err);
  double t1 = es_cli_clock();
  if (s == ES_OK) s = es_store_write_cycle(h, &lc, &err);
  if (s == ES_OK) {
    s = es_h5_commit(h, &err);
    h = NULL;
  }
  if (s != ES_OK) {
    es_h5_discard(h);
    es_limitcycle_free(&lc);
    return es_cli_fail(stage.prog, &err);
  }
  char what[128];
  snprintf(what, sizeof what, "limit cycle at mu = %g on %d phase points", p.mu, p.n);
  es_cli_announce(&p, stage.prog, what, t1 - t0);
  es_cli_print_double("T0", lc.T0);
  es_cli_print_double("x_max", lc.x_max);
  es_cli_print_double("floquet_exponent", lc.floquet);
  es_limitcycle_free(&lc);
  return 0;
}

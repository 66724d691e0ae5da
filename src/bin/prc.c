/* prc: phase sensitivity Z = (Zx, Zy) of the limit cycle, by the adjoint
 * equation or by direct kicks, written as HDF5 together with the cycle. */
#include <stdio.h>
#include <string.h>

#include "es_cli.h"
#include "es_h5.h"
#include "es_limitcycle.h"
#include "es_prc.h"
#include "es_store.h"

/* Kick of the direct method: its O(eps^2) error and the O(rtol/eps)
 * integration noise balance near rtol^(1/3) = 1e-4 at rtol 1e-12. */
#define DIRECT_EPS 1e-4

static const char *const opts[] = {"input", "method", "rtol", "n", NULL};
static const es_stage stage = {
    "prc",
    "phase sensitivity Z of the cycle read with -i (an output of bin/limitcycle, whose mu and n "
    "then win over --mu/-n; without -i the cycle is computed from --mu and -n), normalised "
    "Z.F = Omega0 = 2 pi/T0; --method direct kicks each node by +-1e-4 instead",
    opts, "adjoint", "adjoint|direct"};

int main(int argc, char **argv) {
  es_params p;
  int rc = es_cli_start(&p, &stage, argc, argv);
  if (rc >= 0) return rc;
  es_err err;
  es_err_clear(&err);
  es_h5 *h = NULL;
  es_limitcycle lc = {0};
  es_prc z = {0};
  es_status s = ES_OK;
  /* Read the input before creating the output: a bad -i must leave -o alone. */
  if (p.input[0]) s = es_store_read_cycle(&lc, p.input, p.rtol, &err);
  /* The file's cycle wins over --mu/-n; record what was really used. */
  if (s == ES_OK && p.input[0]) p.mu = lc.mu, p.n = lc.n;
  if (s == ES_OK) s = es_h5_create(&h, p.output, stage.prog, &p, &err);
  if (s == ES_OK && !p.input[0]) s = es_limitcycle_compute(&lc, p.mu, p.n, p.rtol, NULL, NULL, &err);
  double t0 = es_cli_clock();
  int direct = !strcmp(p.method, "direct");
  if (s == ES_OK)
    s = direct ? es_prc_direct(&lc, DIRECT_EPS, p.rtol, &z, &err) : es_prc_adjoint(&lc, p.rtol, &z, &err);
  double t1 = es_cli_clock();
  if (s == ES_OK) s = es_store_write_cycle(h, &lc, &err);
  size_t dims[1] = {(size_t)z.n};
  if (s == ES_OK) s = es_h5_write_double(h, "/Zx", z.Zx, 1, dims, "rad/um", &err);
  if (s == ES_OK) s = es_h5_write_double(h, "/Zy", z.Zy, 1, dims, "rad/(um*omega)", &err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "Omega0", z.Omega0, &err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "normalization_residual", z.residual, &err);
  if (s == ES_OK) s = es_h5_attr_text(h, "/", "method", p.method, &err);
  if (s == ES_OK) {
    s = es_h5_commit(h, &err);
    h = NULL;
  }
  if (s != ES_OK) {
    es_h5_discard(h);
    es_limitcycle_free(&lc);
    es_prc_free(&z);
    return es_cli_fail(stage.prog, &err);
  }
  char what[128];
  snprintf(what, sizeof what, "Z by the %s method on %d phase points", p.method, z.n);
  es_cli_announce(&p, stage.prog, what, t1 - t0);
  es_cli_print_double("Omega0", z.Omega0);
  es_cli_print_double("normalization_residual", z.residual);
  es_cli_print_double("Zy0", z.Zy[0]);
  es_limitcycle_free(&lc);
  es_prc_free(&z);
  return 0;
}

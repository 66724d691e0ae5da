/* greens: the Gaussian-smoothed surface Green tensor K = G*S at a point
 * (--at X,Y) and, with -o, a radial table, with --quad-check checked against
 * quadrature (opt-in: it is 99% of the run time, and
 * tests/test_greens.c checks the same quadrature agreement).
 * Table layout: /r (0 .. 100 sigma, dense near 0), /K_parallel, /K_perp and
 * (--quad-check) /quad_rel_error on /r; /r_G = /r[1:] with /G_parallel,
 * /G_perp (the point tensor is singular at r = 0, so its arrays start at the
 * first r > 0). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "es_cli.h"
#include "es_substrate.h"
#include "es_h5.h"
#include "es_stage.h"

#define NTAB 241

static const char *const opts[] = {"at", "rtol", "quad-check", NULL};
static const char *const ignores[] = {"l", "mu", "kprime", "d", "d-over-l", "theta1",
                                      "theta2", "geometry", "scene", "pole-span", NULL};
static const char *const examples[] = {
    "--at 10,5", "K at X = 10 um, Y = 5 um from a pole",
    "-o greens.h5 --quad-check", "the radial table, checked against adaptive quadrature",
    NULL};
static const es_stage stage = {
    .prog = "greens",
    .purpose = "Gaussian-smoothed surface Green tensor K = G*S of the substrate",
    .description =
        "Evaluates K in closed form (scaled Bessel functions) for the medium given\n"
        "by --sigma, --nu, --E; with --thickness, for an elastic layer on a rigid\n"
        "base (--base): its Chebyshev table (--quad-check: against the layer's\n"
        "exact quadrature). On a no-slip base K is the physical response. On a\n"
        "free-slip base a net force has no finite response (the layer slides):\n"
        "K is defined up to a constant, and is reported in the gauge\n"
        "K(0) = K_half(0), the half-space's self value; only differences of K are\n"
        "physical there (a force-free dipole feels only those), and the point\n"
        "tensor G is reported with G - G_half -> 0 at r -> 0.\n"
        "\n"
        "Prints key = value lines on stdout: Kxx, Kxy, Kyy [um/nN] at --at X,Y (the\n"
        "origin by default; with -o only when --at is given) and, with --quad-check,\n"
        "quad_max_rel_error. With -o FILE writes an HDF5 file: the radial table /r,\n"
        "/K_parallel, /K_perp, the point tensor /r_G, /G_parallel, /G_perp,\n"
        "(--quad-check) /quad_rel_error, the attribute gauge and /parameters (the\n"
        "parameters used).",
    .examples = examples,
    .options = opts, .ignores = ignores};

static es_status write_table(es_h5 *h, const es_substrate *m, double rtol, int check,
                             double *maxerr, es_err *err) {
  double *buf = malloc(6 * NTAB * sizeof *buf);
  if (!buf) return es_err_set(err, ES_ENOMEM, "greens", "out of memory");
  double *r = buf, *kpar = r + NTAB, *kperp = kpar + NTAB, *gpar = kperp + NTAB,
         *gperp = gpar + NTAB, *qe = gperp + NTAB;
  es_status s = es_substrate_tabulate(m, NTAB, 100.0 * m->sigma, rtol, r, kpar, kperp, gpar, gperp,
                                   check ? qe : NULL, err);
  size_t n = NTAB, n1 = NTAB - 1;
  *maxerr = 0;
  for (int k = 0; check && s == ES_OK && k < NTAB; k++)
    if (qe[k] > *maxerr) *maxerr = qe[k];
  if (s == ES_OK) s = es_h5_write_double(h, "/r", r, 1, &n, "um", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/K_parallel", kpar, 1, &n, "um/nN", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/K_perp", kperp, 1, &n, "um/nN", err);
  if (check && s == ES_OK) s = es_h5_write_double(h, "/quad_rel_error", qe, 1, &n, "1", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/r_G", r + 1, 1, &n1, "um", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/G_parallel", gpar + 1, 1, &n1, "um/nN", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/G_perp", gperp + 1, 1, &n1, "um/nN", err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "K_origin", es_substrate_origin(m), err);
  if (check && s == ES_OK) s = es_h5_attr_double(h, "/", "quad_rtol", rtol, err);
  if (s == ES_OK && isfinite(m->h)) /* a layer: what its K means (the half-space's file is as before) */
    s = es_h5_attr_text(h, "/", "gauge",
                        m->base ? "free-slip: K(0) = K_half(0); K is defined up to a constant, only "
                                  "differences of K are physical"
                                : "no-slip: K is the physical response",
                        err);
  if (check && s == ES_OK) s = es_h5_attr_double(h, "/", "quad_max_rel_error", *maxerr, err);
  if (s == ES_OK)
    s = es_h5_attr_text(h, "/", "layout",
                        check ? "K_* and quad_rel_error on r; G_* on r_G = r[1:] (G is singular at r = 0)"
                              : "K_* on r; G_* on r_G = r[1:] (G is singular at r = 0)",
                        err);
  free(buf);
  return s;
}

/* The stage between parsing and the exit code. */
static es_status run_stage(es_stage_run *run) {
  es_params *p = &run->p;
  es_err *err = &run->err;
  es_substrate m;
  es_params_substrate(&m, p);
  double maxerr = 0;
  if (p->output[0]) {
    es_status s = es_stage_run_output(run);
    if (s == ES_OK) s = write_table(run->out, &m, p->rtol, p->quad_check, &maxerr, err);
    if (s == ES_OK) s = es_stage_run_commit(run);
    if (s != ES_OK) return s;
    char what[160];
    if (p->quad_check)
      snprintf(what, sizeof what, "table of K on %d radii to 100 sigma, max |closed - quadrature| "
               "= %.2g", NTAB, maxerr);
    else
      snprintf(what, sizeof what, "table of K on %d radii to 100 sigma", NTAB);
    es_stage_run_announce(run, what);
  }
  if (es_params_given(p, "at") > 0 || !p->output[0]) { /* without -o: K at --at (default: the origin) */
    double K[3];
    es_substrate_kernel(&m, p->at_x, p->at_y, K);
    es_cli_print_double("Kxx", K[0]);
    es_cli_print_double("Kxy", K[1]);
    es_cli_print_double("Kyy", K[2]);
  }
  if (p->output[0] && p->quad_check) es_cli_print_double("quad_max_rel_error", maxerr);
  return ES_OK;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

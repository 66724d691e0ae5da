/* compliance: the 2x2 compliance matrix M of the two cells (um/nN) and the
 * dimensionless self and interaction coefficients (M⁻¹)11/k, (M⁻¹)12/k. */
#include <stdio.h>

#include "es_cli.h"
#include "es_compliance.h"
#include "es_h5.h"
#include "es_params.h"
#include "es_stage.h"

static const char *const opts[] = {"x1", "x2", "far-switch", NULL};
static const char *const ignores[] = {"mu", NULL};
static const char *const examples[] = {
    "--theta1 90deg --theta2 0 --d-over-l 2 --x1 0.5 --x2 -0.5", "M of a perpendicular pair with its poles moved",
    "--scene C --geometry frozen", "M of the paper's scene C, poles at rest",
    NULL};
static const es_stage stage = {
    .prog = "compliance",
    .purpose = "Compliance matrix M (X = M F) of two Gaussian force dipoles",
    .description =
        "M(X1, X2) of the cells at --theta1, --theta2, --d with extensions --x1,\n"
        "--x2, its inverse and the coefficients of the reaction force M^-1 X / k; a\n"
        "cancellation-free far-field path for d >= --far-switch p l (p = --pole-span).\n"
        "\n"
        "Prints key = value lines on stdout: M11, M12, M21, M22, self_coefficient,\n"
        "interaction_coefficient, self_coefficient_2, interaction_coefficient_21,\n"
        "far_field_path. With -o FILE writes an HDF5 file: /M, /M_inverse,\n"
        "/coefficients and /parameters (the parameters used).",
    .examples = examples,
    .options = opts, .ignores = ignores};

static es_status write_out(es_h5 *h, const double M[4], const double Mi[4], double k,
                           double X1, double X2, int far, es_err *err) {
  size_t dims[2] = {2, 2};
  double c[4] = {Mi[0] / k, Mi[1] / k, Mi[2] / k, Mi[3] / k};
  es_status s = es_h5_write_double(h, "/M", M, 2, dims, "um/nN", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/M_inverse", Mi, 2, dims, "nN/um", err);
  if (s == ES_OK) s = es_h5_write_double(h, "/coefficients", c, 2, dims, "1", err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "self_coefficient", c[0], err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "interaction_coefficient", c[1], err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "stiffness_k", k, err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "x1_used", X1, err);
  if (s == ES_OK) s = es_h5_attr_double(h, "/", "x2_used", X2, err);
  if (s == ES_OK) s = es_h5_attr_int(h, "/", "far_field_path", far, err);
  return s;
}

/* The stage between parsing and the exit code. */
static es_status run_stage(es_stage_run *run) {
  es_params *p = &run->p;
  es_err *err = &run->err;
  es_status s = es_params_check_separation(p, p->theta1, p->theta2, p->d, err);
  if (s == ES_OK) s = es_stage_run_output(run);
  if (s != ES_OK) return s;
  es_pair g;
  es_params_pair(&g, p);
  /* frozen geometry: the poles do not move, X = 0 inside M */
  int frozen = p->geometry == ES_GEOMETRY_FROZEN;
  double X1 = frozen ? 0.0 : p->x1, X2 = frozen ? 0.0 : p->x2;
  double M[4], Mi[4], k = es_params_stiffness(p);
  int far = es_compliance_uses_far(&g);
  es_compliance_matrix(&g, X1, X2, M);
  s = es_compliance_inverse(M, Mi, err);
  if (s == ES_OK && run->out) s = write_out(run->out, M, Mi, k, X1, X2, far, err);
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s != ES_OK) return s;
  char what[160];
  snprintf(what, sizeof what, "compliance at d = %g um (d/l = %g), %s geometry, %s path", p->d,
           p->d / p->l, frozen ? "frozen" : "dynamic", far ? "far-field" : "direct");
  es_stage_run_announce(run, what);
  es_cli_print_double("M11", M[0]);
  es_cli_print_double("M12", M[1]);
  es_cli_print_double("M21", M[2]);
  es_cli_print_double("M22", M[3]);
  es_cli_print_double("self_coefficient", Mi[0] / k);
  es_cli_print_double("interaction_coefficient", Mi[1] / k);
  es_cli_print_double("self_coefficient_2", Mi[3] / k);
  es_cli_print_double("interaction_coefficient_21", Mi[2] / k);
  es_cli_print_int("far_field_path", far);
  return ES_OK;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

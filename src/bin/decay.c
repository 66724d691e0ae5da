/* decay: ΔΓ against d for the orientations of scenes A, B, C, with the exact
 * far-field asymptote C/d³ and the local log-slopes. */
#include <stdio.h>

#include "es_cli.h"
#include "es_decay.h"
#include "es_gamma.h"
#include "es_h5.h"
#include "es_layer.h"
#include "es_prc.h"
#include "es_weak.h"
#include "es_stage.h"
#include "es_selfcycle.h"
#include "es_params.h"

static const char *const opts[] = {ES_STAGE_CYCLE_OPTIONS, ES_STAGE_GAMMA_OPTIONS, "d-min",
                                   "d-max", "n-d", NULL};
static const char *const ignores[] = {"theta1", "theta2", "d", "d-over-l", "scene", NULL};
static const char *const examples[] = {
    "-i prc.h5 --d-min 40 --d-max 120 --n-d 33 -o decay.h5", "Fig. 4: dGamma of A, B, C over the paper's distances",
    NULL};
static const es_stage stage = {
    .prog = "decay",
    .purpose = "Coupling amplitude against distance for the paper's scenes A, B, C",
    .description =
        "dGamma at --n-d log-spaced distances on [--d-min, --d-max] for the\n"
        "orientations of A, B, C, the exact far-field asymptote a/d^3 and the\n"
        "local log-slopes. The cycle and Z come from -i (an output of prc) or are\n"
        "computed.\n"
        "\n"
        "Prints key = value lines on stdout: fit_slope_A/B/C (least-squares slope\n"
        "of ln dGamma on ln d over the last third), slope_at_dmax_A/B/C,\n"
        "far_constant_A/B/C, n_used, cheb_used, resolution_error (Gamma's terms),\n"
        "dgamma_error_bound (dGamma's relative error, the scenes at --d-min). With\n"
        "-o FILE writes an HDF5 file: /d, /dGamma_*, /far_field_*, /slope_*, the\n"
        "values as attributes and /parameters (the parameters used).\n"
        "\n"
        "On a layer (--thickness) there is no power law and no far_constant or\n"
        "/far_field_*: instead exp_rate_A/B/C and exp_power_A/B/C of the fit\n"
        "ln dGamma = c - rate d/h - power ln(d/h) over d >= 4h where the kernel\n"
        "resolves dGamma to 1e-4 (/kernel_error_*: its relative error), beside\n"
        "kernel_decay_rate, the kernel's own rate y0 (e^(-y0 r/h)); the file also\n"
        "has exp_const_A/B/C (c), exp_points_A/B/C, exp_from and exp_to_A/B/C.",
    .examples = examples,
    .options = opts, .ignores = ignores};

static es_status write_output(es_h5 *h, const es_decay *o, const es_pair *pair, es_err *err) {
  size_t n[1] = {(size_t)o->nd};
  es_status s = es_h5_write_double(h, "/d", o->d, 1, n, "um", err);
  const char *sc = "ABC";
  char name[64];
  int law = o->far_power > 0, layer = o->kernel_error[0] != NULL;
  if (s == ES_OK && layer) /* the kernel's own rate, beside the fitted ones */
    s = es_h5_attr_double(h, "/", "kernel_decay_rate", es_layer_decay_rate(pair->medium.nu), err);
  if (s == ES_OK && layer) s = es_h5_attr_double(h, "/", "exp_from", o->exp_from, err);
  for (int i = 0; s == ES_OK && i < ES_DECAY_SCENES; i++) {
    snprintf(name, sizeof name, "/dGamma_%c", sc[i]);
    s = es_h5_write_double(h, name, o->dGamma[i], 1, n, "rad/(1/omega)", err);
    snprintf(name, sizeof name, "/far_field_%c", sc[i]);
    if (s == ES_OK && law)
      s = es_h5_write_double(h, name, o->far_field[i], 1, n, "rad/(1/omega)", err);
    snprintf(name, sizeof name, "/kernel_error_%c", sc[i]);
    if (s == ES_OK && layer) s = es_h5_write_double(h, name, o->kernel_error[i], 1, n, "1", err);
    snprintf(name, sizeof name, "/slope_%c", sc[i]);
    if (s == ES_OK) s = es_h5_write_double(h, name, o->slope[i], 1, n, "1", err);
    snprintf(name, sizeof name, "far_constant_%c", sc[i]);
    if (s == ES_OK && law) s = es_h5_attr_double(h, "/", name, o->far_constant[i], err);
    snprintf(name, sizeof name, "exp_rate_%c", sc[i]);
    if (s == ES_OK && layer) s = es_h5_attr_double(h, "/", name, o->exp_rate[i], err);
    snprintf(name, sizeof name, "exp_power_%c", sc[i]);
    if (s == ES_OK && layer) s = es_h5_attr_double(h, "/", name, o->exp_power[i], err);
    snprintf(name, sizeof name, "exp_const_%c", sc[i]);
    if (s == ES_OK && layer) s = es_h5_attr_double(h, "/", name, o->exp_const[i], err);
    snprintf(name, sizeof name, "exp_points_%c", sc[i]);
    if (s == ES_OK && layer) s = es_h5_attr_int(h, "/", name, o->exp_points[i], err);
    snprintf(name, sizeof name, "exp_to_%c", sc[i]);
    if (s == ES_OK && layer) s = es_h5_attr_double(h, "/", name, o->exp_to[i], err);
    /* fit_slope_S, not slope_S: the dataset /slope_S is the local slope */
    snprintf(name, sizeof name, "fit_slope_%c", sc[i]);
    if (s == ES_OK) s = es_h5_attr_double(h, "/", name, o->fit_slope[i], err);
  }
  return s;
}

/* The stage between parsing and the exit code: read, run, write. */
static es_status run_stage(es_stage_run *run) {
  const es_params *p = &run->p;
  es_err *err = &run->err;
  es_decay o = {0};
  es_pair pair;
  es_params_pair(&pair, p);
  es_pair at_min[ES_DECAY_SCENES];
  for (int sc = 0; sc < ES_DECAY_SCENES; sc++) {
    double t1, t2;
    es_decay_scene_angles(sc, &t1, &t2);
    at_min[sc] = pair;
    es_compliance_pair_set(&at_min[sc], t1, t2, p->d_min);
  }
  es_status s = es_stage_run_prepare(run, at_min, ES_DECAY_SCENES);
  es_gamma_config coupling = es_params_gamma_config(p);
  for (int sc = 0; s == ES_OK && sc < ES_DECAY_SCENES; sc++) { /* strongest at d_min */
    es_pair g = pair;
    double t1, t2;
    es_decay_scene_angles(sc, &t1, &t2);
    es_compliance_pair_set(&g, t1, t2, p->d_min);
    s = es_compliance_check_separation(&g, t1, t2, p->d_min, err);
    if (s != ES_OK) es_err_context(err, "--d-min"); /* overlap (exit 3) at d_min */
    if (s == ES_OK) s = es_stage_weak_check(p, &g, &run->lc, stage.prog, 1, err);
  }
  if (s == ES_OK)
    s = es_decay_compute(&pair, &coupling, &run->lc, &run->z, p->d_min, p->d_max, p->n_d, &o, err);
  if (s == ES_OK && run->out) s = write_output(run->out, &o, &pair, err);
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s == ES_OK) {
    /* two slopes, named apart: the least-squares fit of ln ΔΓ on ln d over
     * the upper third of the range, and the local slope d ln ΔΓ/d ln d at
     * d_max (the last element of the dataset /slope_S) */
    const char *fits[] = {"fit_slope_A", "fit_slope_B", "fit_slope_C"};
    const char *ends[] = {"slope_at_dmax_A", "slope_at_dmax_B", "slope_at_dmax_C"};
    const char *consts[] = {"far_constant_A", "far_constant_B", "far_constant_C"};
    for (int i = 0; i < ES_DECAY_SCENES; i++) es_cli_print_double(fits[i], o.fit_slope[i]);
    for (int i = 0; i < ES_DECAY_SCENES; i++)
      es_cli_print_double(ends[i], o.slope[i][o.nd - 1]);
    const char *rates[] = {"exp_rate_A", "exp_rate_B", "exp_rate_C"};
    const char *powers[] = {"exp_power_A", "exp_power_B", "exp_power_C"};
    for (int i = 0; i < ES_DECAY_SCENES && o.far_power; i++)
      es_cli_print_double(consts[i], o.far_constant[i]);
    for (int i = 0; i < ES_DECAY_SCENES && o.kernel_error[0]; i++)
      es_cli_print_double(rates[i], o.exp_rate[i]);
    for (int i = 0; i < ES_DECAY_SCENES && o.kernel_error[0]; i++)
      es_cli_print_double(powers[i], o.exp_power[i]);
    if (o.kernel_error[0]) es_cli_print_double("kernel_decay_rate", es_layer_decay_rate(p->nu));
    es_stage_run_print_resolution(run);
    es_stage_run_announce(run, "coupling amplitude against distance");
  }
  es_decay_free(&o);
  return s;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

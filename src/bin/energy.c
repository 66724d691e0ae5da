/* energy: the substrate's elastic energy against the phase difference, the
 * displacement-controlled H_X = ⟨½XᵀM⁻¹X⟩ and the force-controlled
 * H_F = ⟨½FᵀMF⟩, their minima and the energetic states beside the dynamical
 * one, and the split of Γ into the part of Zy along dX̂0/dψ (a gradient flow
 * of H_X) and the rest. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "es_cli.h"
#include "es_energy.h"
#include "es_gamma.h"
#include "es_h5.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_selfcycle.h"
#include "es_stage.h"

static const char *const opts[] = {ES_STAGE_CYCLE_OPTIONS, ES_STAGE_GAMMA_OPTIONS, "scene", NULL};
static const char *const examples[] = {
    "-i prc.h5 --scene A -o energy_A.h5", "the energies and the gradient split of the paper's scene A",
    NULL};
static const es_stage stage = {
    .prog = "energy",
    .purpose = "Elastic energy of the substrate against the phase difference",
    .description =
        "H_X = <X^T M^-1 X/2> (displacement-controlled, the paper's H) and\n"
        "H_F = <F^T M F/2> (force dipoles) against dphi, their minima and energetic\n"
        "states beside the dynamical one; the split Zy = c dX0/dpsi + Zy_perp and\n"
        "the share of Gamma'(dphi*) and dGamma the gradient part carries. The cycle\n"
        "and Z come from -i (an output of prc) or are computed.\n"
        "\n"
        "Prints key = value lines on stdout: HX_in_minus_anti, HF_in_minus_anti,\n"
        "HX_min_dphi, HF_min_dphi, state_HX, state_HF, state_dynamical, dphi_star,\n"
        "projection_coefficient, projection_cosine, gradient_share, dGamma,\n"
        "dGamma_grad_share, dGamma_perp_share, descent_HX, descent_HF,\n"
        "gradient_flow. With -o FILE writes an HDF5 file: the energies against\n"
        "dphi, the values as attributes and /parameters (the parameters used).",
    .examples = examples,
    .options = opts};

static const char *flow_name(double c) {
  return c > 0 ? "descends H_X" : c < 0 ? "ascends H_X" : "neither";
}

static es_status write_output(es_h5 *h, const es_params *p, const es_limitcycle *lc,
                              const es_prc *z, const es_energy_result *en,
                              es_energy_split_workspace *sw, const es_energy_split *sp,
                              es_err *err) {
  int n = lc->n, np = n + 1; /* Δφ on [-π, π], both ends */
  double *buf = malloc(sizeof(double) * 6 * (size_t)np + sizeof(double) * 4 * (size_t)n);
  if (!buf) return es_err_set(err, ES_ENOMEM, "energy", "out of memory");
  double *ph = buf + 6 * (size_t)np;
  double om = 2 * M_PI / lc->T0;
  for (int i = 0; i < np; i++) {
    double x = -M_PI + 2 * M_PI * i / (np - 1);
    buf[i] = x;
    buf[np + i] = es_energy_eval(en, ES_ENERGY_HX, x, NULL);
    buf[2 * np + i] = es_energy_eval(en, ES_ENERGY_HF, x, NULL);
    for (int w = 0; w < 3; w++) buf[(3 + w) * np + i] = es_gamma_eval(es_energy_split_gamma(sw, w), 0, x, NULL);
  }
  for (int j = 0; j < n; j++) {
    ph[j] = lc->phase[j];
    ph[n + j] = z->Zy[j];
    ph[2 * n + j] = sp->c * lc->y[j] / om;
    ph[3 * n + j] = z->Zy[j] - ph[2 * n + j];
  }
  size_t d1[1] = {(size_t)np}, d2[1] = {(size_t)n};
  const char *names[] = {"/dphi", "/H_X", "/H_F", "/Gamma", "/Gamma_grad", "/Gamma_perp"};
  const char *units[] = {"rad", "fJ", "fJ", "rad/(1/omega)", "rad/(1/omega)", "rad/(1/omega)"};
  es_status s = ES_OK;
  for (int w = 0; s == ES_OK && w < 6; w++)
    s = es_h5_write_double(h, names[w], buf + (size_t)w * np, 1, d1, units[w], err);
  const char *pn[] = {"/phase", "/Zy", "/Zy_grad", "/Zy_perp"};
  const char *pu[] = {"rad", "rad/(nN/(nN/um))", "rad/(nN/(nN/um))", "rad/(nN/(nN/um))"};
  for (int w = 0; s == ES_OK && w < 4; w++)
    s = es_h5_write_double(h, pn[w], ph + (size_t)w * n, 1, d2, pu[w], err);
  free(buf);
  const es_gamma_result *r = es_energy_split_gamma(sw, 0);
  const es_stage_value attrs[] = {
      ES_STAGE_D("theta1", p->theta1), ES_STAGE_D("theta2", p->theta2), ES_STAGE_D("d", p->d),
      ES_STAGE_D("HX_in_minus_anti", en->in_minus_anti[0]),
      ES_STAGE_D("HF_in_minus_anti", en->in_minus_anti[1]),
      ES_STAGE_D("HX_min_dphi", en->min_dphi[0]), ES_STAGE_D("HF_min_dphi", en->min_dphi[1]),
      ES_STAGE_D("HX_min", en->min[0]), ES_STAGE_D("HX_max", en->max[0]),
      ES_STAGE_D("HF_min", en->min[1]), ES_STAGE_D("HF_max", en->max[1]),
      ES_STAGE_D("HX_constant", en->constant[0]), ES_STAGE_D("HF_constant", en->constant[1]),
      ES_STAGE_D("dphi_star", sp->dphi_star), ES_STAGE_D("projection_coefficient", sp->c),
      ES_STAGE_D("projection_cosine", sp->cosine), ES_STAGE_D("gradient_share", sp->gradient_share),
      ES_STAGE_D("slope", sp->slope), ES_STAGE_D("slope_grad", sp->slope_grad),
      ES_STAGE_D("slope_perp", sp->slope_perp), ES_STAGE_D("dGamma", sp->dGamma),
      ES_STAGE_D("dGamma_grad_share", sp->dGamma_grad / sp->dGamma),
      ES_STAGE_D("dGamma_perp_share", sp->dGamma_perp / sp->dGamma),
      ES_STAGE_D("descent_HX", sp->descent[0]), ES_STAGE_D("descent_HF", sp->descent[1]),
      ES_STAGE_T("state_HX", es_gamma_state_name(en->state[0])),
      ES_STAGE_T("state_HF", es_gamma_state_name(en->state[1])),
      ES_STAGE_T("state_dynamical", es_gamma_state_name(r->state)),
      /* numeric codes too, for the ledger's comparisons (0 in-phase, 1 anti, 2 intermediate) */
      ES_STAGE_I("code_HX", en->state[0]), ES_STAGE_I("code_HF", en->state[1]),
      ES_STAGE_I("code_dynamical", r->state), ES_STAGE_T("gradient_flow", flow_name(sp->c)),
      ES_STAGE_T("geometry", p->geometry == ES_GEOMETRY_FROZEN ? "frozen" : "dynamic")};
  if (s == ES_OK) s = es_stage_write_values(h, ES_STAGE_VALUES(attrs), err);
  return s;
}

/* The stage between parsing and the exit code. */
static es_status run_stage(es_stage_run *run) {
  es_params *p = &run->p;
  es_err *err = &run->err;
  es_energy_workspace *ew = NULL;
  es_energy_split_workspace *sw = NULL;
  es_energy_split sp;
  es_status s = es_params_check_separation(p, p->theta1, p->theta2, p->d, err);
  /* the cycle as the other stages read it: an input's μ, n and rtol must
   * agree with the command line, and the output records what was used */
  es_pair g;
  es_params_pair(&g, p);
  if (s == ES_OK) s = es_stage_run_prepare(run, &g, 1);
  double k = es_params_stiffness(p);
  if (s == ES_OK) s = es_stage_weak_check(p, &g, &run->lc, stage.prog, 1, err);
  if (s == ES_OK) s = es_energy_workspace_alloc(&ew, &run->lc, p->cheb, err);
  if (s == ES_OK) s = es_energy_compute(ew, &g, k, p->geometry, err);
  if (s == ES_OK) s = es_energy_split_alloc(&sw, &run->lc, &run->z, p->cheb, err);
  const es_energy_result *en = ew ? es_energy_workspace_result(ew) : NULL;
  if (s == ES_OK)
    s = es_energy_split_compute(sw, &g, k, p->geometry, p->coupling_scale, en, &sp, err);
  if (s == ES_OK && run->out) s = write_output(run->out, p, &run->lc, &run->z, en, sw, &sp, err);
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s == ES_OK) {
    const es_gamma_result *r = es_energy_split_gamma(sw, 0);
    const es_stage_value lines[] = {
        ES_STAGE_D("HX_in_minus_anti", en->in_minus_anti[0]),
        ES_STAGE_D("HF_in_minus_anti", en->in_minus_anti[1]),
        ES_STAGE_D("HX_min_dphi", en->min_dphi[0]), ES_STAGE_D("HF_min_dphi", en->min_dphi[1]),
        ES_STAGE_T("state_HX", es_gamma_state_name(en->state[0])),
        ES_STAGE_T("state_HF", es_gamma_state_name(en->state[1])),
        ES_STAGE_T("state_dynamical", es_gamma_state_name(r->state)),
        ES_STAGE_D("dphi_star", r->dphi_star), ES_STAGE_D("projection_coefficient", sp.c),
        ES_STAGE_D("projection_cosine", sp.cosine), ES_STAGE_D("gradient_share", sp.gradient_share),
        ES_STAGE_D("dGamma", sp.dGamma), ES_STAGE_D("dGamma_grad_share", sp.dGamma_grad / sp.dGamma),
        ES_STAGE_D("dGamma_perp_share", sp.dGamma_perp / sp.dGamma),
        ES_STAGE_D("descent_HX", sp.descent[0]), ES_STAGE_D("descent_HF", sp.descent[1]),
        ES_STAGE_T("gradient_flow", flow_name(sp.c))};
    es_stage_print_values(ES_STAGE_VALUES(lines));
    es_stage_run_announce(run, "elastic energies");
  }
  es_energy_workspace_free(ew);
  es_energy_split_free(sw);
  return s;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

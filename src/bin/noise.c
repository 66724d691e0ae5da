/* noise: how much beat-to-beat variability a pair synchronises through.
 * White noise of intensity D on each cell's velocity equation (or the free
 * cell's beat-interval CV it produces); the phase model's stationary density
 * of Δφ, R, ⟨cos Δφ⟩ and slip rate, or a Langevin ensemble of the full
 * coupled oscillators; R against distance and the thresholds R = 0.5. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "es_h5.h"
#include "es_noise.h"
#include "es_params.h"
#include "es_stage.h"

static const char *const opts[] = {ES_STAGE_CYCLE_OPTIONS, ES_STAGE_GAMMA_OPTIONS, "scene",
                                   "method", "D", "beat-cv", "realisations", "tmax", "dt", "seed",
                                   "d-min", "d-max", "n-d", NULL};
/* the phase model has no time steps, runs or random streams */
static const char *unused(const es_params *p, const char *key) {
  if (p->method_index == 0 && (!strcmp(key, "tmax") || !strcmp(key, "dt") ||
                               !strcmp(key, "realisations") || !strcmp(key, "seed")))
    return "with --method phase (the stationary density has no time steps or runs)";
  return NULL;
}
static const char *const examples[] = {
    "--scene C --beat-cv 0.01 -o noise_C.h5", "R and P(dphi) of scene C at a 1% beat-interval CV (phase model)",
    "--scene C --beat-cv 0.01 --method langevin --realisations 8 --tmax 20000 -o noise_C_langevin.h5",
    "the same from 8 Langevin runs of the full model",
    NULL};
static const char *const option_help[] = {
    "tmax", "duration of each Langevin realisation or free-cell run (--method langevin, free)",
    "dt", "stochastic Heun time step (--method langevin, free)",
    "d-min", "smallest distance of the R(d) sweep",
    "d-max", "largest distance of the R(d) sweep",
    "n-d", "number of log-spaced distances of the R(d) sweep",
    NULL};
static const es_stage stage = {
    .prog = "noise",
    .purpose = "Synchronisation of a pair through beat-to-beat noise",
    .description =
        "White noise sqrt(2D) on each cell's velocity equation, given as --D or as\n"
        "the free cell's beat-interval CV --beat-cv. --method phase: the phase\n"
        "model's stationary density of dphi, R = |<exp(i dphi)>|, <cos dphi>, the\n"
        "slip rate, R against d (--d-min..--d-max) and where R = 0.5; --method\n"
        "langevin: an ensemble of the full model (stochastic Heun); --method free:\n"
        "the free cell's measured beat CV. The cycle and Z come from -i (an output\n"
        "of prc) or are computed.\n"
        "\n"
        "Prints key = value lines on stdout: R, cos_mean, slip_rate (langevin: with\n"
        "their standard errors, slips and the phase model's values), beat_cv (free:\n"
        "the measured CVs), D, D_phi, D_dphi, dGamma, mean_Gamma, cv_R_half,\n"
        "d_R_half (NaN where R does not cross 0.5), weak_coupling. With -o FILE\n"
        "writes an HDF5 file: /dphi, /P, /d, /R (langevin: /hist_dphi, /hist), the\n"
        "values as attributes and /parameters (the parameters used).",
    .examples = examples, .option_help = option_help,
    .options = opts, .default_method = "phase", .methods = "phase|langevin|free",
    .unused = unused};

#define NBINS 64
#define R_HALF 0.5

static es_noise_study_config study_config(const es_params *p, const es_pair *g,
                                          const es_limitcycle *lc) {
  es_noise_study_config c = {
      .method = (es_noise_method)p->method_index, /* the order of stage.methods */
      .D = p->noise_D, .beat_cv = p->beat_cv, .cheb = p->cheb,
      .d_min = p->d_min, .d_max = p->d_max, .n_d = p->n_d, .target = R_HALF,
      .dt = p->dt, .tmax = p->tmax, .seed = (unsigned long)p->seed,
      .realisations = p->realisations, .nbins = NBINS};
  if (lc) c.sys = es_stage_dns_system(p, g, lc);
  return c;
}

static es_status write_data(es_h5 *h, const es_noise_study *r, int langevin, es_err *err) {
  es_status s = ES_OK;
  if (r->st.n) {
    size_t n1[1] = {(size_t)r->st.n}, n2[1] = {(size_t)r->n_d};
    s = es_h5_write_double(h, "/dphi", r->st.x, 1, n1, "rad", err);
    if (s == ES_OK) s = es_h5_write_double(h, "/P", r->st.P, 1, n1, "1/rad", err);
    if (s == ES_OK) s = es_h5_write_double(h, "/d", r->d, 1, n2, "um", err);
    if (s == ES_OK) s = es_h5_write_double(h, "/R", r->R, 1, n2, "1", err);
  }
  if (s == ES_OK && langevin) {
    size_t nb[1] = {NBINS};
    s = es_h5_write_double(h, "/hist_dphi", r->lgv.bin_x, 1, nb, "rad", err);
    if (s == ES_OK) s = es_h5_write_double(h, "/hist", r->lgv.hist, 1, nb, "1/rad", err);
  }
  return s;
}

/* The stage between parsing and the exit code: read, run, write. */
static es_status run_stage(es_stage_run *run) {
  const es_params *p = &run->p;
  es_err *err = &run->err;
  es_noise_study_config c = study_config(p, NULL, NULL);
  es_noise_study r;
  memset(&r, 0, sizeof r);
  es_pair g;
  es_params_pair(&g, p);
  /* the cheap checks first: the noise, the pair at d and at the sweep's
   * nearest distance */
  es_status s = es_noise_study_check(&c, err);
  if (s == ES_OK) s = es_params_check_separation(p, p->theta1, p->theta2, p->d, err);
  if (s == ES_OK && es_params_check_separation(p, p->theta1, p->theta2, p->d_min, err) != ES_OK)
    s = es_err_context(err, "--d-min");
  /* the cycle as the other stages read or compute it; the output records
   * what was used */
  if (s == ES_OK) s = es_stage_run_prepare(run, &g, 1);
  /* the phase model is first order in the coupling: warn, do not refuse, so
   * that its limits can be compared with the Langevin runs of the full model */
  es_weak_report rep = {0};
  if (s == ES_OK) s = es_stage_weak_check_report(p, &g, &run->lc, stage.prog, 0, &rep, err);
  if (s == ES_OK) {
    c = study_config(p, &g, &run->lc);
    s = es_noise_study_run(&c, &run->lc, &run->z, &r, err);
  }
  int lgv = c.method == ES_NOISE_LANGEVIN, fr = c.method == ES_NOISE_FREE, ph = r.st.n > 0;
  const char *method = lgv ? "langevin" : fr ? "free" : "phase";
  const char *premise = es_stage_weak_verdict(&rep);
  double R = lgv ? r.lgv.R : r.st.R, cosm = lgv ? r.lgv.cos_mean : r.st.cos_mean;
  double slip = lgv ? r.lgv.slip_rate : r.st.slip_rate;
  const es_stage_value attrs[] = {
      ES_STAGE_D("R", R), ES_STAGE_D("cos_mean", cosm), ES_STAGE_D("slip_rate", slip),
      ES_STAGE_D("beat_cv", r.beat_cv), ES_STAGE_D("D", r.D), ES_STAGE_D("D_phi", r.D_phi),
      ES_STAGE_D("D_dphi", r.D_dphi), ES_STAGE_D("Zy2", r.zy2), ES_STAGE_D("T0", run->lc.T0),
      ES_STAGE_D("dGamma", r.dGamma), ES_STAGE_D("mean_Gamma", r.mean_Gamma),
      ES_STAGE_D("barrier", ph ? r.st.barrier : NAN),
      ES_STAGE_D("R_phase_model", ph ? r.st.R : NAN),
      ES_STAGE_D("cos_mean_phase_model", ph ? r.st.cos_mean : NAN),
      ES_STAGE_D("slip_rate_phase_model", ph ? r.st.slip_rate : NAN),
      ES_STAGE_D("cv_R_half", r.cv_half), ES_STAGE_D("d_R_half", r.d_half),
      ES_STAGE_D("theta1", p->theta1), ES_STAGE_D("theta2", p->theta2), ES_STAGE_D("d", p->d),
      ES_STAGE_D_IF(lgv, "R_stderr", r.lgv.R_stderr),
      ES_STAGE_D_IF(lgv, "cos_mean_stderr", r.lgv.cos_stderr),
      ES_STAGE_D_IF(lgv, "slip_rate_stderr", r.lgv.slip_stderr),
      ES_STAGE_C_IF(lgv, "slips", r.lgv.slips),
      ES_STAGE_D_IF(lgv, "measured_time", r.lgv.measured_time),
      ES_STAGE_D_IF(fr, "beat_cv_measured", r.free.cv),
      ES_STAGE_D_IF(fr, "beat_cv_measured_stderr", r.free.cv_stderr),
      ES_STAGE_D_IF(fr, "beat_cv_isochron", r.free.cv_iso),
      ES_STAGE_D_IF(fr, "beat_cv_isochron_stderr", r.free.cv_iso_stderr),
      ES_STAGE_D_IF(fr, "mean_interval", r.free.mean_interval),
      ES_STAGE_C_IF(fr, "beats", r.free.beats),
      ES_STAGE_T("method", method), ES_STAGE_T("weak_coupling", premise)};
  const es_stage_value lines[] = {
      ES_STAGE_D("R", R), ES_STAGE_D_IF(lgv, "R_stderr", r.lgv.R_stderr),
      ES_STAGE_D("cos_mean", cosm), ES_STAGE_D_IF(lgv, "cos_mean_stderr", r.lgv.cos_stderr),
      ES_STAGE_D("slip_rate", slip), ES_STAGE_D_IF(lgv, "slip_rate_stderr", r.lgv.slip_stderr),
      ES_STAGE_C_IF(lgv, "slips", r.lgv.slips),
      ES_STAGE_D_IF(lgv && ph, "R_phase_model", r.st.R),
      ES_STAGE_D_IF(lgv && ph, "cos_mean_phase_model", r.st.cos_mean),
      ES_STAGE_D_IF(lgv && ph, "slip_rate_phase_model", r.st.slip_rate),
      ES_STAGE_D("beat_cv", r.beat_cv),
      ES_STAGE_D_IF(fr, "beat_cv_measured", r.free.cv),
      ES_STAGE_D_IF(fr, "beat_cv_measured_stderr", r.free.cv_stderr),
      ES_STAGE_D_IF(fr, "beat_cv_isochron", r.free.cv_iso),
      ES_STAGE_D_IF(fr, "beat_cv_isochron_stderr", r.free.cv_iso_stderr),
      ES_STAGE_D_IF(fr, "mean_interval_over_T0", r.free.mean_interval / run->lc.T0),
      ES_STAGE_C_IF(fr, "beats", r.free.beats),
      ES_STAGE_D("D", r.D), ES_STAGE_D("D_phi", r.D_phi), ES_STAGE_D("D_dphi", r.D_dphi),
      ES_STAGE_D("dGamma", r.dGamma), ES_STAGE_D("mean_Gamma", r.mean_Gamma),
      ES_STAGE_D("cv_R_half", r.cv_half), ES_STAGE_D("d_R_half", r.d_half),
      ES_STAGE_T("weak_coupling", premise)};
  if (s == ES_OK && run->out) s = write_data(run->out, &r, lgv, err);
  if (s == ES_OK && run->out) s = es_stage_write_values(run->out, ES_STAGE_VALUES(attrs), err);
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s == ES_OK) {
    es_stage_print_values(ES_STAGE_VALUES(lines));
    char what[160];
    if (fr) snprintf(what, sizeof what, "free noisy cell, %ld beats", r.free.beats);
    else if (lgv)
      snprintf(what, sizeof what, "Langevin ensemble, %d realisations of %g", p->realisations,
               p->tmax);
    else snprintf(what, sizeof what, "phase model of the noisy pair, %d-point density", r.st.n);
    es_stage_run_announce(run, what);
  }
  es_noise_study_free(&r);
  return s;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

/* noise: how much beat-to-beat variability a pair synchronises through.
 * White noise of intensity D on each cell's velocity equation (or the free
 * cell's beat-interval CV it produces); the phase model's stationary density
 * of Δφ, R, ⟨cos Δφ⟩ and slip rate, or a Langevin ensemble of the full
 * coupled oscillators; R against distance and the thresholds R = 0.5. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "es_cli.h"
#include "es_compliance.h"
#include "es_gamma.h"
#include "es_h5.h"
#include "es_noise.h"
#include "es_params.h"
#include "es_prc.h"
#include "es_selfcycle.h"
#include "es_stage.h"
#include "es_weak.h"

static const char *const opts[] = {ES_STAGE_CYCLE_OPTIONS, ES_STAGE_GAMMA_OPTIONS, "scene",
                                   "method", "D", "beat-cv", "realisations", "tmax", "dt", "seed",
                                   "d-min", "d-max", "n-d", NULL};
static const es_stage stage = {
    "noise",
    "Synchronisation through noise: R, <cos dphi>, slip rate and P(dphi) of a noisy pair "
    "(phase model, or a Langevin ensemble of the full model; input: bin/prc output; without "
    "-i the cycle is computed)",
    opts, "phase", "phase|langevin|free", NULL};

#define NBINS 64
#define R_HALF 0.5

/* The stage between parsing and the exit code. */
static es_status run_stage(es_stage_run *run) {
  es_params *p = &run->p;
  es_err *err = &run->err;
  int langevin = p->method[0] == 'l', free_cell = p->method[0] == 'f';
  es_gamma_workspace *ws = NULL;
  es_noise_stationary st = {0};
  es_noise_langevin_result lr = {0};
  double *Rd = NULL, *dd = NULL;
  es_status s = ES_OK;
  if (isnan(p->noise_D) && isnan(p->beat_cv))
    s = es_err_set(err, ES_EINVAL, stage.prog, "--D or --beat-cv: give the noise");
  if (s == ES_OK && free_cell && (p->noise_D == 0 || p->beat_cv == 0))
    s = es_err_set(err, ES_EINVAL, stage.prog, "%s: the free cell's beat CV needs a positive noise",
                   p->noise_D == 0 ? "--D" : "--beat-cv");
  if (s == ES_OK && !langevin && (p->noise_D == 0 || p->beat_cv == 0))
    s = es_err_set(err, ES_EINVAL, stage.prog,
                   "%s: the phase model needs a positive noise (its D = 0 limit is the lock)",
                   p->noise_D == 0 ? "--D" : "--beat-cv");
  if (s == ES_OK && (p->d_min < 0 || p->d_max <= p->d_min))
    s = es_err_set(err, ES_EINVAL, stage.prog, "--d-min/--d-max: bad range");
  if (s == ES_OK) s = es_params_check_separation(p, p->theta1, p->theta2, p->d, err);
  /* the sweep's nearest distance must be a valid configuration too */
  if (s == ES_OK) {
    s = es_params_check_separation(p, p->theta1, p->theta2, p->d_min, err);
    if (s != ES_OK) es_err_context(err, "--d-min");
  }
  /* the cycle as the other stages read or compute it: an input's μ, n and
   * rtol must agree with the command line, the grid follows --accuracy,
   * and the output records what was used */
  es_pair g;
  es_params_pair(&g, p);
  if (s == ES_OK) s = es_stage_run_prepare(run, &g, 1);
  double k = es_params_stiffness(p);
  /* the phase model is first order in the coupling: warn, do not refuse, so
   * that its limits can be compared with the Langevin runs of the full model */
  es_weak_report rep = {0};
  if (s == ES_OK) {
    es_err e;
    es_err_clear(&e);
    es_weak_check(&g, k, run->lc.x_max, run->lc.floquet, p->geometry, p->coupling_scale, &rep, &e);
    if (rep.undefined) { /* the model itself breaks down: no Langevin run either */
      *err = e;
      s = ES_EINVAL;
    } else if (rep.verdict != ES_WEAK_OK && !p->quiet)
      fprintf(stderr, "%s: %s%s\n", stage.prog, rep.verdict == ES_WEAK_FAIL ? "warning: " : "",
              rep.message);
  }
  double zy2 = 0, D = 0, cv = 0, D_dphi = 0, D_phi = 0;
  if (s == ES_OK) {
    zy2 = es_noise_zy2(&run->z);
    D = isnan(p->noise_D) ? es_noise_D_from_cv(p->beat_cv, zy2, run->lc.T0) : p->noise_D;
    cv = es_noise_beat_cv(D, zy2, run->lc.T0);
    D_phi = D * zy2;
    D_dphi = 2 * D_phi;
  }
  if (s == ES_OK) s = es_gamma_workspace_alloc(&ws, &run->lc, &run->z, p->cheb, err);
  if (s == ES_OK) s = es_gamma_compute(ws, &g, k, p->geometry, p->coupling_scale, err);
  const es_gamma_result *gr = ws ? es_gamma_workspace_result(ws) : NULL;
  double dGamma = gr ? gr->dGamma : 0;
  double cv_half = NAN, d_half = NAN;
  if (s == ES_OK && D_dphi > 0) {
    s = es_noise_stationary_compute(gr, D_dphi, &st, err);
    if (s != ES_OK) es_err_context(err, isnan(p->noise_D) ? "--beat-cv" : "--D");
  }
  if (s == ES_OK) s = es_noise_cv_at_R(gr, zy2, run->lc.T0, R_HALF, &cv_half, err);
  if (s == ES_OK && langevin) {
    es_noise_langevin_config c = {.sys = {.pair = &g, .mu = run->lc.mu, .k = k, .scale = p->coupling_scale,
                                  .geometry = p->geometry}, .D = D, .dt = p->dt, .tmax = p->tmax,
                                  /* at the lock: the stationary density is centred there,
                                   * so the discarded first tenth covers the transient */
                                  .dphi0 = isnan(gr->dphi_star) ? 0 : gr->dphi_star, .seed = (unsigned long)p->seed,
                                  .realisations = p->realisations, .nbins = NBINS};
    s = es_noise_langevin_run(&c, &run->lc, &run->z, &lr, err);
  }
  es_noise_free_result fr = {0};
  if (s == ES_OK && free_cell)
    s = es_noise_free_run(&run->lc, &run->z, D, p->dt, p->tmax, (unsigned long)p->seed, p->realisations, &fr, err);
  /* R against distance at this noise (phase model), and where it crosses 0.5 */
  int nd = p->n_d;
  if (s == ES_OK && D_dphi > 0) {
    Rd = malloc(sizeof(double) * (size_t)nd);
    dd = malloc(sizeof(double) * (size_t)nd);
    if (!Rd || !dd) s = es_err_set(err, ES_ENOMEM, stage.prog, "out of memory");
    es_pair gs = g;
    es_gamma_config gc = es_params_gamma_config(p);
    for (int i = 0; s == ES_OK && i < nd; i++) {
      dd[i] = p->d_min * pow(p->d_max / p->d_min, (double)i / (nd - 1));
      es_compliance_pair_set(&gs, p->theta1, p->theta2, dd[i]);
      es_noise_stationary si;
      s = es_gamma_compute(ws, &gs, k, p->geometry, p->coupling_scale, err);
      if (s == ES_OK) s = es_noise_stationary_compute(es_gamma_workspace_result(ws), D_dphi, &si, err);
      if (s == ES_OK) {
        Rd[i] = si.R;
        es_noise_stationary_free(&si);
      }
    }
    if (s == ES_OK)
      s = es_noise_distance_at_R(ws, &gs, &gc, D_dphi, p->d_min, p->d_max, R_HALF, &d_half, err);
  }
  const char *premise = rep.verdict == ES_WEAK_OK ? "ok" : rep.verdict == ES_WEAK_WARN ? "marginal" : "fails";
  double R = langevin ? lr.R : st.R, cosm = langevin ? lr.cos_mean : st.cos_mean;
  double slip = langevin ? lr.slip_rate : st.slip_rate;
  es_h5 *h = run->out;
  if (s == ES_OK && h) {
    if (st.n) {
      size_t n1[1] = {(size_t)st.n};
      s = es_h5_write_double(h, "/dphi", st.x, 1, n1, "rad", err);
      if (s == ES_OK) s = es_h5_write_double(h, "/P", st.P, 1, n1, "1/rad", err);
      size_t n2[1] = {(size_t)nd};
      if (s == ES_OK) s = es_h5_write_double(h, "/d", dd, 1, n2, "um", err);
      if (s == ES_OK) s = es_h5_write_double(h, "/R", Rd, 1, n2, "1", err);
    }
    if (s == ES_OK && langevin) {
      size_t nb[1] = {NBINS};
      s = es_h5_write_double(h, "/hist_dphi", lr.bin_x, 1, nb, "rad", err);
      if (s == ES_OK) s = es_h5_write_double(h, "/hist", lr.hist, 1, nb, "1/rad", err);
    }
    const char *names[] = {"R", "cos_mean", "slip_rate", "beat_cv", "D", "D_phi", "D_dphi",
                           "Zy2", "T0", "dGamma", "mean_Gamma", "barrier", "R_phase_model",
                           "cos_mean_phase_model", "slip_rate_phase_model", "cv_R_half",
                           "d_R_half", "theta1", "theta2", "d"};
    double vals[] = {R, cosm, slip, cv, D, D_phi, D_dphi, zy2, run->lc.T0, dGamma,
                     gr ? gr->gre[0] : NAN, st.n ? st.barrier : NAN, st.n ? st.R : NAN,
                     st.n ? st.cos_mean : NAN, st.n ? st.slip_rate : NAN, cv_half, d_half,
                     p->theta1, p->theta2, p->d};
    for (int i = 0; s == ES_OK && i < 20; i++) s = es_h5_attr_double(h, "/", names[i], vals[i], err);
    if (s == ES_OK && langevin) {
      const char *ln[] = {"R_stderr", "cos_mean_stderr", "slip_rate_stderr", "slips",
                          "measured_time"};
      double lv[] = {lr.R_stderr, lr.cos_stderr, lr.slip_stderr, (double)lr.slips,
                     lr.measured_time};
      for (int i = 0; s == ES_OK && i < 5; i++) s = es_h5_attr_double(h, "/", ln[i], lv[i], err);
    }
    if (s == ES_OK && free_cell) {
      const char *fn[] = {"beat_cv_measured", "beat_cv_measured_stderr", "beat_cv_isochron",
                          "beat_cv_isochron_stderr", "mean_interval", "beats"};
      double fv[] = {fr.cv, fr.cv_stderr, fr.cv_iso, fr.cv_iso_stderr, fr.mean_interval,
                     (double)fr.beats};
      for (int i = 0; s == ES_OK && i < 6; i++) s = es_h5_attr_double(h, "/", fn[i], fv[i], err);
    }
    if (s == ES_OK)
      s = es_h5_attr_text(h, "/", "method", langevin ? "langevin" : free_cell ? "free" : "phase", err);
    if (s == ES_OK) s = es_h5_attr_text(h, "/", "weak_coupling", premise, err);
  }
  if (s == ES_OK) s = es_stage_run_commit(run);
  if (s == ES_OK) {
    es_cli_print_double("R", R);
    if (langevin) es_cli_print_double("R_stderr", lr.R_stderr);
    es_cli_print_double("cos_mean", cosm);
    if (langevin) es_cli_print_double("cos_mean_stderr", lr.cos_stderr);
    es_cli_print_double("slip_rate", slip);
    if (langevin) es_cli_print_double("slip_rate_stderr", lr.slip_stderr);
    if (langevin) es_cli_print_int("slips", lr.slips);
    if (langevin && st.n) {
      es_cli_print_double("R_phase_model", st.R);
      es_cli_print_double("cos_mean_phase_model", st.cos_mean);
      es_cli_print_double("slip_rate_phase_model", st.slip_rate);
    }
    es_cli_print_double("beat_cv", cv);
    if (free_cell) {
      es_cli_print_double("beat_cv_measured", fr.cv);
      es_cli_print_double("beat_cv_measured_stderr", fr.cv_stderr);
      es_cli_print_double("beat_cv_isochron", fr.cv_iso);
      es_cli_print_double("beat_cv_isochron_stderr", fr.cv_iso_stderr);
      es_cli_print_double("mean_interval_over_T0", fr.mean_interval / run->lc.T0);
      es_cli_print_int("beats", fr.beats);
    }
    es_cli_print_double("D", D);
    es_cli_print_double("D_phi", D_phi);
    es_cli_print_double("D_dphi", D_dphi);
    es_cli_print_double("dGamma", dGamma);
    es_cli_print_double("mean_Gamma", gr->gre[0]);
    es_cli_print_double("cv_R_half", cv_half);
    es_cli_print_double("d_R_half", d_half);
    es_cli_print_text("weak_coupling", premise);
    char what[160];
    if (free_cell)
      snprintf(what, sizeof what, "free noisy cell, %ld beats", fr.beats);
    else if (langevin)
      snprintf(what, sizeof what, "Langevin ensemble, %d realisations of %g", p->realisations, p->tmax);
    else
      snprintf(what, sizeof what, "phase model of the noisy pair, %d-point density", st.n);
    es_stage_run_announce(run, what);
  }
  free(Rd);
  free(dd);
  es_noise_stationary_free(&st);
  es_noise_langevin_free(&lr);
  es_gamma_workspace_free(ws);
  return s;
}

int main(int argc, char **argv) { return es_stage_main(&stage, run_stage, argc, argv); }

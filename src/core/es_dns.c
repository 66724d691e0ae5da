#include "es_dns.h"

#include "es_mcheb.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  const es_dns_config *c;
  double Minv_frozen[4];
  const es_mcheb *fit;  /* the interpolants of M, or NULL: the kernels */
  size_t fallbacks;     /* evaluations outside the interpolants' box */
  es_status status;
  es_err *err;
} rhs_ctx;

/* The model's equations (es_dns_force), inlined into the steppers. */
static inline void force(const es_dns_system *c, const double q[4], const double Mi[4], double dq[4]) {
  double X1 = q[0], X2 = q[2];
  double F1 = (Mi[0] * X1 + c->scale * Mi[1] * X2) / c->k;
  double F2 = (Mi[3] * X2 + c->scale * Mi[2] * X1) / c->k;
  dq[0] = q[1];
  dq[1] = c->mu * (1 - q[1] * q[1]) * q[1] - q[0] - F1;
  dq[2] = q[3];
  dq[3] = c->mu * (1 - q[3] * q[3]) * q[3] - q[2] - F2;
}

void es_dns_force(const es_dns_system *c, const double q[4], const double Mi[4], double dq[4]) {
  force(c, q, Mi, dq);
}

es_status es_dns_check_extensions(const es_dns_system *c, double X1, double X2, es_err *err) {
  double l = c->pair->l;
  if (l + X1 > 1e-3 * l && l + X2 > 1e-3 * l) return ES_OK;
  if (isfinite(X1) && isfinite(X2) && X1 > -2 * l && X2 > -2 * l)
    return es_err_premise(err, ES_PREMISE_BREAKDOWN, "es_dns_check_extensions",
                          "the extensions X = (%.4g, %.4g) um reached -l = %.4g um: the poles of a "
                      "cell cross and the dynamic geometry breaks down (the oscillation or the "
                      "coupling, coupling-scale = %g, is too large for cells of this length; the "
                      "frozen geometry has no such limit)", X1, X2, -l, c->scale);
  return es_err_premise(err, ES_PREMISE_BREAKDOWN, "es_dns_check_extensions",
                        "the simulation ran away (X = (%.4g, %.4g) um): the time step is too large "
                    "for the substrate's stiffness here, or the pair is unstable (coupling-scale "
                    "= %g)", X1, X2, c->scale);
}

/* M⁻¹ at the extensions of n states qs[p] (n <= 2): the frozen matrix, or
 * the dynamic M(X1, X2) of all of them in one batch of kernel evaluations. */
static inline int minv(rhs_ctx *x, int n, const double *const qs[], double Mi[][4]) {
  const es_dns_system *c = &x->c->sys;
  if (c->geometry == ES_GEOMETRY_FROZEN) {
    for (int p = 0; p < n; p++) memcpy(Mi[p], x->Minv_frozen, sizeof Mi[p]);
    return 0;
  }
  double X1[2], X2[2], M[2][4];
  if (x->fit && x->fit->box_inside) { /* inside the box no cell is near its limit */
    for (int p = 0; p < n; p++)
      if (es_mcheb_inverse_inline(x->fit, qs[p][0], qs[p][2], Mi[p])) {
        if (es_dns_check_extensions(c, qs[p][0], qs[p][2], x->err) != ES_OK) {
          x->status = ES_EPREMISE;
          return 1;
        }
        es_compliance_matrix(c->pair, qs[p][0], qs[p][2], M[p]);
        x->fallbacks++;
        if (es_compliance_inverse(M[p], Mi[p], x->err) != ES_OK) {
          /* M singular on the way: the run broke down */
          x->status = es_err_as_premise(x->err, ES_PREMISE_BREAKDOWN);
          return 1;
        }
      }
    return 0;
  }
  for (int p = 0; p < n; p++) {
    X1[p] = qs[p][0];
    X2[p] = qs[p][2];
    if (es_dns_check_extensions(c, X1[p], X2[p], x->err) != ES_OK) {
      x->status = ES_EPREMISE;
      return 1;
    }
  }
  if (x->fit) { /* the interpolants inside their box, the kernels outside */
    for (int p = 0; p < n; p++)
      if (es_mcheb_matrix(x->fit, X1[p], X2[p], M[p])) {
        es_compliance_matrix(c->pair, X1[p], X2[p], M[p]);
        x->fallbacks++;
      }
  } else {
    es_compliance_matrix_batch(c->pair, n, X1, X2, M);
  }
  for (int p = 0; p < n; p++)
    if ((x->status = es_compliance_inverse(M[p], Mi[p], x->err)) != ES_OK) {
      /* (ES_EPREMISE) M singular on the way: the premise that failed is the run's,
       * it broke down (a singular M at the start is singular-M) */
      es_err_as_premise(x->err, ES_PREMISE_BREAKDOWN);
      return 1;
    }
  return 0;
}

static int rhs(double t, const double q[], double dq[], void *vctx) {
  (void)t;
  rhs_ctx *x = vctx;
  double Mi[1][4];
  const double *qs[1] = {q};
  if (minv(x, 1, qs, Mi)) return GSL_EBADFUNC;
  es_dns_force(&x->c->sys, q, Mi[0], dq);
  return GSL_SUCCESS;
}

/* One classical RK4 step q -> qn with k1 = f(q) given, and dqn = f(qn).
 * The stages' extensions X = (q[0], q[2]) move with the velocities, which
 * the previous stage already holds (f(q)[0] = q[1]): stages 2 and 3 need
 * only q and k1, stage 4 and the next step's first only k2 and k3. So M is
 * needed in two rounds of two points (twelve kernel evaluations each, in one
 * batch) rather than four rounds of one. The values and the operations on
 * them are those of the plain stage-by-stage loop. */
static int rk4_step(rhs_ctx *x, const double q[4], const double k1[4], double h, double qn[4],
                    double dqn[4]) {
  const es_dns_system *c = &x->c->sys;
  double t2[4], t3[4], t4[4], k2[4], k3[4], k4[4], Mi[2][4];
  for (int i = 0; i < 4; i++) t2[i] = q[i] + 0.5 * h * k1[i];
  t3[0] = q[0] + 0.5 * h * t2[1]; /* k2[0] = t2[1] */
  t3[2] = q[2] + 0.5 * h * t2[3];
  const double *r1[2] = {t2, t3};
  if (minv(x, 2, r1, Mi)) return 1;
  force(c, t2, Mi[0], k2);
  t3[1] = q[1] + 0.5 * h * k2[1];
  t3[3] = q[3] + 0.5 * h * k2[3];
  force(c, t3, Mi[1], k3);
  for (int i = 0; i < 4; i++) t4[i] = q[i] + h * k3[i];
  qn[0] = q[0] + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + t4[1]); /* k4[0] = t4[1] */
  qn[2] = q[2] + h / 6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + t4[3]);
  const double *r2[2] = {t4, qn};
  if (minv(x, 2, r2, Mi)) return 1;
  force(c, t4, Mi[0], k4);
  qn[1] = q[1] + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
  qn[3] = q[3] + h / 6 * (k1[3] + 2 * k2[3] + 2 * k3[3] + k4[3]);
  force(c, qn, Mi[1], dqn);
  return 0;
}

static es_status push(es_dns_result *r, double t, double dphi, es_err *err) {
  if (r->nbeats == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 1024;
    double *nt = realloc(r->t, sizeof(double) * cap);
    if (!nt) return es_err_set(err, ES_ENOMEM, "es_dns_push", "out of memory");
    r->t = nt;
    double *nd = realloc(r->dphi, sizeof(double) * cap);
    if (!nd) return es_err_set(err, ES_ENOMEM, "es_dns_push", "out of memory");
    r->dphi = nd;
    r->cap = cap;
  }
  r->t[r->nbeats] = t;
  r->dphi[r->nbeats++] = dphi;
  return ES_OK;
}

double es_dns_hermite_root(double y0, double s0, double y1, double s1, double h) {
  double a = 0, b = 1, fa = y0;
  for (int it = 0; it < 60; it++) {
    double m = 0.5 * (a + b), m2 = m * m, m3 = m2 * m;
    double v = (2 * m3 - 3 * m2 + 1) * y0 + (m3 - 2 * m2 + m) * h * s0 +
               (-2 * m3 + 3 * m2) * y1 + (m3 - m2) * h * s1;
    if ((v > 0) == (fa > 0)) {
      a = m;
      fa = v;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

/* Beat bookkeeping: maxima of x_i are downward zero crossings of y_i.
 * Beats are recorded at integrator time + shift (a projective run's jumps). */
typedef struct {
  double last1;      /* last maximum of cell 1 (NAN before the first) */
  double pending2;   /* first maximum of cell 2 after last1 (NAN if none) */
  double shift;      /* simulated time minus integrator time [1/ω] */
} beats;

static es_status on_crossing(beats *b, int cell, double tc, es_dns_result *r, es_err *err) {
  if (cell == 1) {
    if (!isnan(b->last1) && !isnan(b->pending2)) {
      double T = tc - b->last1;
      /* cell 2 peaks (t2 - t1)/T of a cycle after cell 1, so it lags */
      double dphi = es_phase_wrap(-2 * M_PI * (b->pending2 - b->last1) / T);
      es_status s = push(r, b->last1 + b->shift, dphi, err);
      if (s != ES_OK) return s;
    }
    b->last1 = tc;
    b->pending2 = NAN;
  } else if (!isnan(b->last1) && isnan(b->pending2)) {
    b->pending2 = tc;
  }
  return ES_OK;
}

/* Refines a crossing of y_i inside an adaptive step by Newton iteration on
 * single rk8pd steps from the step's start (eighth order, like the run). */
static double refine_crossing(gsl_odeiv2_step *st, const gsl_odeiv2_system *sys,
                              const double q0[4], double t0, double tau, int idx) {
  double q[4], e[4], dq[4];
  for (int it = 0; it < 8; it++) {
    memcpy(q, q0, sizeof q);
    gsl_odeiv2_step_reset(st);
    if (gsl_odeiv2_step_apply(st, t0, tau, q, e, NULL, NULL, sys) != GSL_SUCCESS) break;
    if (sys->function(t0 + tau, q, dq, sys->params) != GSL_SUCCESS) break;
    if (dq[idx] == 0) break;
    double step = q[idx] / dq[idx];
    tau -= step;
    if (fabs(step) < 1e-14 * (1 + fabs(t0))) break;
  }
  return t0 + tau;
}

/* The fraction of an RK4 step of length h from q (k1 = f(q)) at which y =
 * q[iy] crosses zero: the Hermite root u0, then (Newton read-out) Newton on
 * single RK4 steps of length u h from q, y' from the field at their end
 * (two iterations: the Hermite root is good to ~1e-6, Newton squares the
 * error). *extra counts the RK4 steps spent; -1 if M failed. */
static double crossing(rhs_ctx *x, const double q[4], const double k1[4], const double qn[4],
                       const double dqn[4], double h, int iy, size_t *extra) {
  double u = es_dns_hermite_root(q[iy], k1[iy], qn[iy], dqn[iy], h);
  if (x->c->readout != ES_DNS_READOUT_NEWTON) return u;
  for (int it = 0; it < 2; it++) {
    double qt[4], dqt[4];
    if (rk4_step(x, q, k1, u * h, qt, dqt)) return -1;
    ++*extra;
    if (dqt[iy] == 0) break;
    double un = u - qt[iy] / dqt[iy] / h;
    u = un < 0 ? 0 : un > 1 ? 1 : un;
  }
  return u;
}

/* ---- the run ----------------------------------------------------------------------- */

/* A running RK4 simulation: state, field, integrator step count, beats. */
typedef struct {
  rhs_ctx *x;
  const es_dns_config *c;
  double q[4], k1[4];
  size_t step;       /* steps since the start: integrator time step * h (+ lifted) */
  double t0;         /* integrator time at step 0 of the current stretch */
  beats b;
  es_lock lock;
  int lock_on;
  size_t block0;     /* first beat of the current sample's block */
} sim;

static double sim_time(const sim *m) { return m->t0 + (double)m->step * m->c->dt; }

/* The unwrapped Δφ of beats [from, to) of r into u (relative to dphi[from]). */
static void unwrap(const es_dns_result *r, size_t from, size_t to, double *u) {
  u[0] = r->dphi[from];
  for (size_t i = from + 1; i < to; i++) u[i - from] = u[i - from - 1] + es_phase_wrap(r->dphi[i] - r->dphi[i - 1]);
}

/* The line through the unwrapped Δφ of beats [from, to) of r: its rate
 * with the rate's standard error, and its value at the last beat. */
static es_status line_of(const es_dns_result *r, size_t from, size_t to, es_lock_sample *x,
                         es_err *err) {
  size_t n = to - from;
  double *u = malloc(sizeof(double) * n);
  if (!u) return es_err_set(err, ES_ENOMEM, "es_dns_run", "out of memory");
  unwrap(r, from, to, u);
  x->t = r->t[to - 1];
  es_status s = es_lock_fit_line(r->t + from, u, n, &x->rate, &x->rate_err, &x->dphi, &x->dphi_err, err);
  free(u);
  return s;
}

/* Appends x to the criterion, its Δφ unwrapped against the previous sample's. */
static es_status push_sample(sim *m, es_lock_sample x, es_err *err) {
  const es_lock_sample *prev = es_lock_last(&m->lock);
  if (prev) x.dphi = prev->dphi + es_phase_wrap(x.dphi - prev->dphi);
  return es_lock_push(&m->lock, &x, err);
}

/* A sample of the criterion from beats [from, to) of r. */
static es_status sample_from(sim *m, const es_dns_result *r, size_t from, size_t to, es_err *err) {
  es_lock_sample x;
  es_status s = line_of(r, from, to, &x, err);
  return s == ES_OK ? push_sample(m, x, err) : s;
}

/* The relaxation rate [ω] of beats [from, to) of r towards (< 0) or away
 * from (> 0) the phase phi: the line through ln|Δφ_i - phi| against t_i
 * over the beats with 1e-9 < |Δφ_i - phi| < 0.05 rad (at least 4), or NaN
 * (where it is not 10 standard errors from 0). For a run whose rates have
 * all vanished to their errors: it settled within one block or burst. */
static double relaxation(const es_dns_result *r, size_t from, size_t to, double phi) {
  size_t n = 0;
  double *t = malloc(sizeof(double) * (to - from + 1)), *y = malloc(sizeof(double) * (to - from + 1));
  for (size_t i = from; t && y && i < to; i++) {
    double d = fabs(es_phase_wrap(r->dphi[i] - phi));
    if (d > 1e-9 && d < 0.05) t[n] = r->t[i], y[n++] = log(d);
  }
  double s = NAN, se = NAN;
  es_err e;
  if (n >= 4 && es_lock_fit_line(t, y, n, &s, &se, NULL, NULL, &e) == ES_OK && !(fabs(s) > 10 * se)) s = NAN;
  free(t);
  free(y);
  return s;
}

/* After a sample: a run whose rates all vanished to their errors has no
 * slope from them; then the beats [from, to) give it by their relaxation
 * towards (or away from) phi. */
static void settle_slope(sim *m, const es_dns_result *r, size_t from, size_t to, double phi) {
  const es_lock_sample *k = es_lock_last(&m->lock);
  if (!isnan(m->lock.slope) || !k || !(fabs(k->rate) <= 10 * k->rate_err)) return;
  double s = relaxation(r, from, to, phi);
  if (!isnan(s)) es_lock_set_slope(&m->lock, s);
}

/* Whether the verdict ends the run. */
static int answered(const sim *m) {
  if (!m->lock_on || m->lock.verdict == ES_LOCK_RUNNING) return 0;
  return m->c->lock.stop == ES_LOCK_STOP_STATE ||
         (m->c->lock.stop == ES_LOCK_STOP_LOCKED && m->lock.verdict == ES_LOCK_LOCKED);
}

/* RK4 steps until step `last` or (want_beats > 0) until r holds want_beats
 * beats, or (plain run with a criterion) the verdict ends the run: *done. */
static es_status rk4_run(sim *m, size_t last, size_t want_beats, int plain_blocks,
                         es_dns_result *r, int *done, es_err *err) {
  const char *fn = "es_dns_run";
  rhs_ctx *x = m->x;
  double h = m->c->dt, qn[4], dqn[4];
  es_status s = ES_OK;
  *done = 0;
  while (m->step < last && s == ES_OK) {
    if (rk4_step(x, m->q, m->k1, h, qn, dqn)) break;
    double t = sim_time(m);
    /* the two cells' crossings inside one step are handled in time order */
    double tc[2] = {NAN, NAN};
    for (int cell = 0; cell < 2; cell++) {
      int iy = 2 * cell + 1;
      if (m->q[iy] > 0 && qn[iy] <= 0) {
        double u = crossing(x, m->q, m->k1, qn, dqn, h, iy, &r->extra_steps);
        if (u < 0) break;
        tc[cell] = t + u * h;
      }
    }
    if (x->status != ES_OK) break;
    int first = (!isnan(tc[1]) && (isnan(tc[0]) || tc[1] < tc[0])) ? 1 : 0;
    size_t before = r->nbeats;
    for (int o = 0; o < 2 && s == ES_OK; o++) {
      int cell = o == 0 ? first : 1 - first;
      if (!isnan(tc[cell])) s = on_crossing(&m->b, cell + 1, tc[cell], r, err);
    }
    memcpy(m->q, qn, sizeof qn);
    memcpy(m->k1, dqn, sizeof dqn);
    m->step++;
    r->steps++;
    for (int i = 0; i < 4 && s == ES_OK; i++)
      if (!isfinite(m->q[i]))
        s = es_err_premise(err, ES_PREMISE_BREAKDOWN, fn,
                           "state is not finite at t = %g: dt = %g is too large for the "
                           "substrate's stiffness here, or the pair is unstable (coupling-scale = "
                           "%g)", sim_time(m), h, m->c->sys.scale);
    if (s != ES_OK || r->nbeats == before) continue;
    if (plain_blocks && m->lock_on && r->nbeats - m->block0 >= ES_DNS_BLOCK_BEATS) {
      s = sample_from(m, r, m->block0, r->nbeats, err);
      if (s == ES_OK) settle_slope(m, r, 0, r->nbeats, r->dphi[r->nbeats - 1]);
      m->block0 = r->nbeats;
      if (s == ES_OK && answered(m)) {
        *done = 1;
        break;
      }
    }
    if (want_beats && r->nbeats >= want_beats) break;
  }
  if (s == ES_OK && x->status != ES_OK) s = x->status;
  return s;
}

/* Advances one cell of m's state along the coupled flow by time tau [1/ω]
 * (steps of at most dt), the other cell kept: the phase difference moves by
 * Ω tau (cell 2 advanced: up; cell 1: down). */
static es_status lift(sim *m, int cell, double tau, es_dns_result *r) {
  int n = (int)ceil(tau / m->c->dt - 1e-12);
  if (n < 1) return ES_OK;
  double q[4], k1[4], qn[4], dqn[4], h = tau / n;
  memcpy(q, m->q, sizeof q);
  memcpy(k1, m->k1, sizeof k1);
  for (int i = 0; i < n; i++) {
    if (rk4_step(m->x, q, k1, h, qn, dqn)) return m->x->status;
    memcpy(q, qn, sizeof q);
    memcpy(k1, dqn, sizeof k1);
    r->extra_steps++;
  }
  int o = 2 * (cell - 1);
  m->q[o] = q[o];
  m->q[o + 1] = q[o + 1];
  return rhs(0, m->q, m->k1, m->x) == GSL_SUCCESS ? ES_OK : m->x->status;
}

/* The mean beat interval of beats [from, nbeats) of r (one burst). */
static double burst_period(const es_dns_result *r, size_t from) {
  size_t n = r->nbeats - from;
  return n >= 2 ? (r->t[r->nbeats - 1] - r->t[from]) / (double)(n - 1) : NAN;
}

/* The step index at which the simulated time reaches tmax. */
static size_t cap_step(const sim *m) {
  double left = (m->c->tmax - m->b.shift) / m->c->dt;
  return left > 0 ? (size_t)ceil(left - 1e-9) : 0;
}

/* The time [1/ω] the local linear law R(φ) = R + s (φ - φ0) (s = 0: a
 * constant rate) needs to move Δφ by D from φ0; NaN if it never does. */
static double law_time(double R, double s, double D) {
  if (s == 0 || !isfinite(s)) return R != 0 ? D / R : NAN;
  double ratio = 1 + s * D / R;
  return ratio > 0 ? log(ratio) / s : NAN;
}

/* The measured beats of the next burst after one of n: the rate should be
 * resolved to 5 %, or near a lock to a third of κ tol. */
static size_t burst_beats(const es_lock *L, size_t n) {
  const es_lock_sample *x = es_lock_last(L);
  double kappa = -L->slope, need = fabs(x->rate) / 20;
  if (kappa > 0) need = fmax(need, kappa * L->c.tol / 3);
  if (x->rate_err > need && n < ES_DNS_BURST_MAX) return 2 * n;
  if (x->rate_err < need / 8 && n > ES_DNS_BURST_BEATS) return n / 2;
  return n;
}

/* The next jump from the criterion's record L at simulated time now, after
 * a burst of the given duration and a previous jump of `planned` (0: none):
 * its time H (<= 0: none, the cap is too close) and displacement *d, with
 * Δφ, its rate and the slope the jump starts from (*phi, *R, *sl). */
static double plan_jump(const es_lock *L, double tmax, double now, double burst, double planned,
                        double *phi, double *R, double *sl, double *d) {
  const es_lock_sample *k = es_lock_last(L);
  *sl = L->slope; /* the criterion's, from a significant rate difference */
  int lin = isfinite(*sl) && *sl != 0;
  /* Δφ and its rate now, a period or so after the sample's last beat */
  *phi = k->dphi + k->rate * (now - k->t);
  *R = k->rate + (lin ? *sl * (*phi - k->dphi) : 0);
  /* the first jump, before a slope is known, an eighth of the largest */
  double dmax = lin ? ES_DNS_JUMP_MAX : ES_DNS_JUMP_MAX / 8;
  double H = *R != 0 ? dmax / fabs(*R) : tmax;
  if (lin) H = fmin(H, (*sl < 0 ? ES_DNS_DECAY_EFOLDS : 1) / fabs(*sl));
  /* jumps grow at most eightfold from one to the next (the first from a burst) */
  H = fmin(H, 8 * fmax(planned, burst));
  H = fmin(H, tmax - now - 2 * burst); /* a burst (and its clock) after it */
  if (!(H > 0)) return H;
  *d = lin ? *R * expm1(*sl * H) / *sl : *R * H;
  if (fabs(*d) > dmax) { /* growing (s > 0): the time of the largest jump */
    *d = copysign(dmax, *d);
    H = lin ? log1p(*d * *sl / *R) / *sl : *d / *R;
  }
  return H;
}

/* The projective run (see es_dns_integration): bursts until the verdict
 * ends it or the simulated time reaches tmax. A jump's time is the one the
 * local linear law needs for the displacement the next burst finds (its
 * line extrapolated back to the jump): what the lift and the healing did to
 * Δφ is then part of the drift, not an error of the clock. */
static es_status projective(sim *m, es_dns_result *r, es_err *err) {
  const es_dns_config *c = m->c;
  int done = 0, jumped = 0, probed = 0;
  double probe_from = NAN; /* Δφ where the probe started (settled value) */
  size_t nmeas = ES_DNS_BURST_BEATS; /* measured beats of a burst: more where rates are small */
  double from_phi = 0, from_R = 0, from_s = 0, planned = 0; /* of the last jump */
  for (;;) {
    size_t b0 = r->nbeats, want = b0 + ES_DNS_BURST_HEAL + nmeas;
    double start = sim_time(m) + m->b.shift;
    es_status s = rk4_run(m, cap_step(m), want, 0, r, &done, err);
    if (s != ES_OK) return s;
    r->bursts++;
    size_t got = r->nbeats - b0; /* fewer than asked only at the cap */
    size_t from = b0 + (got >= ES_DNS_BURST_HEAL + 2 ? ES_DNS_BURST_HEAL : 0);
    if (got >= 2) {
      es_lock_sample x;
      if ((s = line_of(r, from, r->nbeats, &x, err)) != ES_OK) return s;
      if (jumped) { /* the jump's time from the displacement found */
        /* the law between the rates measured at both ends of the jump */
        double at_start = x.dphi - x.rate * (x.t - start), D = es_phase_wrap(at_start - from_phi);
        double H = law_time(from_R, D != 0 ? (x.rate - from_R) / D : from_s, D);
        if (isfinite(H) && H > 0) {
          double dt = H - planned;
          for (size_t i = b0; i < r->nbeats; i++) r->t[i] += dt;
          x.t += dt;
          m->b.shift += dt;
        }
      }
      if ((s = push_sample(m, x, err)) != ES_OK) return s;
      if (!isnan(probe_from)) { /* the probe's return (or escape) gives the slope */
        double sl = relaxation(r, b0, r->nbeats, probe_from);
        if (!isnan(sl) && isnan(m->lock.slope)) es_lock_set_slope(&m->lock, sl);
        probe_from = NAN;
      }
      nmeas = burst_beats(&m->lock, nmeas);
    }
    jumped = 0;
    double now = sim_time(m) + m->b.shift, T = burst_period(r, b0);
    if (answered(m) || r->nbeats < want || m->step >= cap_step(m) || !m->lock.n) return ES_OK;
    /* settled within the first bursts (strong coupling) or started on a root
     * (the last beats agree to 1e-8 rad): no rate differs from another, so no
     * slope. Probe (up to three times): displace Δφ by ES_DNS_PROBE and watch
     * it come back (or leave) */
    const es_lock_sample *kl = es_lock_last(&m->lock);
    int settled = r->nbeats >= b0 + 4;
    for (size_t i = r->nbeats - 4; settled && i < r->nbeats; i++)
      settled = fabs(es_phase_wrap(r->dphi[i] - r->dphi[r->nbeats - 1])) < 1e-8;
    if (probed < 3 && settled && m->lock.n >= 2 && isnan(m->lock.slope) &&
        fabs(kl->rate) <= 10 * kl->rate_err) {
      if ((s = lift(m, 2, ES_DNS_PROBE * T / (2 * M_PI), r)) != ES_OK) return s;
      m->b.last1 = m->b.pending2 = NAN;
      probed++;
      probe_from = r->dphi[r->nbeats - 1]; /* the settled beat (a line through a fast decay is not) */
      continue;
    }
    double phi, R, sl, d = 0, H = plan_jump(&m->lock, c->tmax, now, now - start, planned, &phi, &R, &sl, &d);
    if (!(H > 0)) continue; /* too close to the cap to jump: bursts to the end */
    int lin = isfinite(sl) && sl != 0;
    s = lift(m, d > 0 ? 2 : 1, fabs(d) * T / (2 * M_PI), r);
    if (s != ES_OK) return s;
    m->b.shift += H;
    m->b.last1 = m->b.pending2 = NAN; /* the beats start afresh after a jump */
    jumped = 1;
    from_phi = es_phase_wrap(phi);
    from_R = R;
    from_s = lin ? sl : 0;
    planned = H;
  }
}

/* The run itself, with the right-hand side's context x (see es_dns_run). */
static es_status integrate(const es_dns_config *c, const es_limitcycle *lc, rhs_ctx *x,
                           es_dns_result *r, es_err *err) {
  const char *fn = "es_dns_run";
  double q[4], q1[2], q2[2];
  es_status s = es_limitcycle_state(lc, 0.0, q1, err);
  if (s == ES_OK) s = es_limitcycle_state(lc, c->dphi0, q2, err);
  if (s != ES_OK) return es_err_chain(err, fn);
  q[0] = q1[0]; q[1] = q1[1]; q[2] = q2[0]; q[3] = q2[1];
  gsl_odeiv2_system sys = {rhs, NULL, 4, x};
  sim m = {.x = x, .c = c, .b = {NAN, NAN, 0}, .lock_on = c->lock.tol > 0};
  memcpy(m.q, q, sizeof q);
  double dq[4], t = 0;
  if (rhs(0, q, dq, x) != GSL_SUCCESS) return es_err_chain(err, fn);
  memcpy(m.k1, dq, sizeof dq);
  if (m.lock_on && (s = es_lock_init(&m.lock, &c->lock, err)) != ES_OK) return es_err_chain(err, fn);
  int done = 0;

  if (c->method == ES_DNS_RK4 && c->integration == ES_DNS_PROJECTIVE) {
    s = projective(&m, r, err);
  } else if (c->method == ES_DNS_RK4) {
    s = rk4_run(&m, cap_step(&m), 0, 1, r, &done, err);
  } else {
    gsl_odeiv2_step *st = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 4);
    gsl_odeiv2_step *st2 = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 4);
    gsl_odeiv2_control *ctl = gsl_odeiv2_control_y_new(c->rtol * 1e-2, c->rtol);
    gsl_odeiv2_evolve *ev = gsl_odeiv2_evolve_alloc(4);
    if (!st || !st2 || !ctl || !ev) s = es_err_set(err, ES_ENOMEM, fn, "out of memory");
    double h = 0.01;
    while (s == ES_OK && t < c->tmax && !done) {
      double q0[4], t0 = t;
      memcpy(q0, q, sizeof q0);
      int gs = gsl_odeiv2_evolve_apply(ev, ctl, st, &sys, &t, c->tmax, &h, q);
      if (gs != GSL_SUCCESS) {
        s = x->status != ES_OK ? x->status : es_err_gsl(err, gs, fn, "adaptive step");
        break;
      }
      r->steps++;
      double tc[2] = {NAN, NAN};
      for (int cell = 0; cell < 2; cell++) {
        int iy = 2 * cell + 1;
        if (q0[iy] > 0 && q[iy] <= 0)
          tc[cell] = refine_crossing(st2, &sys, q0, t0, 0.5 * (t - t0), iy);
      }
      int first = (!isnan(tc[1]) && (isnan(tc[0]) || tc[1] < tc[0])) ? 1 : 0;
      size_t before = r->nbeats;
      for (int o = 0; o < 2 && s == ES_OK; o++) {
        int cell = o == 0 ? first : 1 - first;
        if (!isnan(tc[cell])) s = on_crossing(&m.b, cell + 1, tc[cell], r, err);
      }
      if (s == ES_OK && m.lock_on && r->nbeats != before && r->nbeats - m.block0 >= ES_DNS_BLOCK_BEATS) {
        s = sample_from(&m, r, m.block0, r->nbeats, err);
        m.block0 = r->nbeats;
        done = s == ES_OK && answered(&m);
      }
    }
    if (ev) gsl_odeiv2_evolve_free(ev);
    if (ctl) gsl_odeiv2_control_free(ctl);
    if (st) gsl_odeiv2_step_free(st);
    if (st2) gsl_odeiv2_step_free(st2);
  }
  if (s == ES_OK && x->status != ES_OK) s = x->status;
  r->t_end = c->method == ES_DNS_RK4 ? sim_time(&m) + m.b.shift : t;
  if (m.lock_on) {
    if (!answered(&m)) es_lock_cap(&m.lock);
    r->verdict = m.lock.verdict;
    const es_lock_sample *k = es_lock_last(&m.lock);
    r->rate = k ? k->rate : NAN;
    r->rate_err = k ? k->rate_err : NAN;
    r->slope = m.lock.slope;
    r->window = m.lock.window;
    r->samples = m.lock.n;
    es_lock_free(&m.lock);
  } else {
    r->rate = r->rate_err = r->slope = r->window = NAN;
  }
  if (s != ES_OK) {
    es_dns_result_free(r);
    return es_err_chain(err, fn);
  }
  if (r->nbeats < 4) {
    es_dns_result_free(r);
    return es_err_set(err, ES_EINVAL, fn,
                      "tmax: %g gives fewer than 4 beats; run longer (T0 = %g)", c->tmax,
                      lc->T0);
  }
  if (c->integration == ES_DNS_PROJECTIVE) { /* over the last burst (the record has gaps) */
    size_t from = r->nbeats > ES_DNS_BURST_BEATS ? r->nbeats - ES_DNS_BURST_BEATS : 0;
    r->period = burst_period(r, from);
  } else {
    size_t half = r->nbeats / 2;
    r->period = (r->t[r->nbeats - 1] - r->t[half]) / (double)(r->nbeats - 1 - half);
  }
  r->final_dphi = r->dphi[r->nbeats - 1];
  r->sync_time = es_dns_sync_time(r->t, r->dphi, r->nbeats, 0.1);
  return ES_OK;
}

es_status es_dns_run(const es_dns_config *c, const es_limitcycle *lc, es_dns_result *r,
                     es_err *err) {
  const char *fn = "es_dns_run";
  memset(r, 0, sizeof *r);
  if (!(c->tmax > 0)) return es_err_set(err, ES_EINVAL, fn, "tmax: %g must be positive", c->tmax);
  if (c->method == ES_DNS_RK4 && !(c->dt > 0 && c->dt <= lc->T0 / 4))
    return es_err_set(err, ES_EINVAL, fn, "dt: %g must lie in (0, T0/4 = %g]", c->dt,
                      lc->T0 / 4);
  if (c->integration == ES_DNS_PROJECTIVE && c->method != ES_DNS_RK4)
    return es_err_set(err, ES_EINVAL, fn, "the projective integration needs the RK4 method");
  if (c->integration == ES_DNS_PROJECTIVE && !(c->lock.tol > 0))
    return es_err_set(err, ES_EINVAL, fn, "the projective integration needs the criterion (lock tolerance)");
  rhs_ctx x = {.c = c, .status = ES_OK, .err = err};
  if (c->sys.geometry == ES_GEOMETRY_FROZEN) {
    double M[4];
    es_compliance_matrix(c->sys.pair, 0, 0, M);
    if (es_compliance_inverse(M, x.Minv_frozen, err) != ES_OK) return es_err_chain(err, fn);
  }
  es_mcheb fit = {0};
  if (c->sys.geometry != ES_GEOMETRY_FROZEN && c->compliance == ES_DNS_M_CHEBYSHEV) {
    if (c->fit) {
      x.fit = c->fit;
    } else {
      if (es_mcheb_fit(&fit, c->sys.pair, ES_DNS_CHEB_MARGIN * lc->x_max, ES_DNS_CHEB_TOL, err) !=
          ES_OK)
        return es_err_chain(err, fn);
      x.fit = &fit;
    }
    r->cheb_patches = x.fit->Kc;
    r->cheb_error = x.fit->error;
  }
  es_status s = integrate(c, lc, &x, r, err);
  r->cheb_fallbacks = x.fallbacks;
  es_mcheb_free(&fit);
  return s;
}

void es_dns_result_free(es_dns_result *r) {
  free(r->t);
  free(r->dphi);
  r->t = r->dphi = NULL;
  r->nbeats = r->cap = 0;
}

double es_dns_sync_time(const double *t, const double *dphi, size_t n, double tol) {
  if (n == 0) return INFINITY;
  double fin = dphi[n - 1];
  size_t tail = n / 10 > 0 ? n / 10 : 1;
  for (size_t i = n - tail; i < n; i++)
    if (fabs(es_phase_wrap(dphi[i] - fin)) >= tol) return INFINITY;
  size_t i = n;
  while (i > 0 && fabs(es_phase_wrap(dphi[i - 1] - fin)) < tol) i--;
  return i == 0 ? t[0] : t[i];
}

es_status es_dns_phase_model(const es_gamma_result *g, double dphi0, double tmax, double every,
                             double **tout, double **dout, size_t *nout, es_err *err) {
  const char *fn = "es_dns_phase_model";
  if (!(tmax > 0) || !(every > 0)) return es_err_set(err, ES_EINVAL, fn, "bad time range");
  size_t n = (size_t)floor(tmax / every) + 1;
  double *t = malloc(sizeof(double) * n), *d = malloc(sizeof(double) * n);
  if (!t || !d) {
    free(t);
    free(d);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for %zu samples", n);
  }
  /* Γ varies on the scale 1/ΔΓ >> 1: RK4 with a step of `every` (~T0) is
   * far below the DNS error; substeps keep it so for strong coupling. */
  int sub = 4;
  double h = every / sub, x = dphi0;
  t[0] = 0;
  d[0] = es_phase_wrap(x);
  for (size_t i = 1; i < n; i++) {
    for (int k = 0; k < sub; k++) {
      double k1 = es_gamma_eval(g, 0, x, NULL);
      double k2 = es_gamma_eval(g, 0, x + 0.5 * h * k1, NULL);
      double k3 = es_gamma_eval(g, 0, x + 0.5 * h * k2, NULL);
      double k4 = es_gamma_eval(g, 0, x + h * k3, NULL);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    t[i] = (double)i * every;
    d[i] = es_phase_wrap(x);
  }
  *tout = t;
  *dout = d;
  *nout = n;
  return ES_OK;
}

double es_dns_predict_cost(const es_dns_config *c, const es_gamma_result *g, double T0,
                           es_lock_verdict *verdict, double *t_end) {
  double per_beat = ceil(T0 / c->dt), steps = 0;
  *verdict = ES_LOCK_RUNNING;
  *t_end = c->tmax;
  if (c->integration != ES_DNS_PROJECTIVE || !(c->lock.tol > 0)) {
    /* plain: to the phase model's lock and the window after it, or the cap */
    double dest, t_lock, t = c->tmax;
    es_dns_phase_model_fate(g, c->dphi0, c->lock.tol > 0 ? c->lock.tol : 0.1, &dest, &t_lock);
    if (c->lock.tol > 0 && c->lock.stop != ES_LOCK_STOP_TMAX && isfinite(dest)) {
      double slope;
      es_gamma_eval(g, 0, dest, &slope);
      double w = slope < 0 ? c->lock.efolds / -slope : INFINITY;
      if (t_lock + w < t) t = t_lock + w, *verdict = ES_LOCK_LOCKED;
    }
    *t_end = t;
    steps = ceil(t / c->dt);
    /* the Newton read-out: two steps a crossing, two crossings a period */
    if (c->readout == ES_DNS_READOUT_NEWTON) steps += 4 * t / T0;
    return steps;
  }
  /* projective: the bursts and jumps planned from Γ's rates, read with an
   * error that falls as the burst's length to the 3/2 (measured: ~1e-10 rad
   * ω for 12 beats at dt = 0.1, scaling as dt^4) */
  es_lock L;
  es_err err;
  if (es_lock_init(&L, &c->lock, &err) != ES_OK) return NAN;
  double phi = c->dphi0, t = 0, planned = 0, sigma12 = 1e-10 * pow(c->dt / 0.1, 4);
  size_t n = ES_DNS_BURST_BEATS;
  for (int it = 0; it < 100000 && t < c->tmax; it++) {
    double B = (ES_DNS_BURST_HEAL + (double)n + 1.5) * T0, R = es_gamma_eval(g, 0, phi, NULL);
    if (t + B > c->tmax) B = c->tmax - t;
    phi += R * B;
    t += B;
    steps += per_beat * B / T0 + 4 * B / T0; /* the burst and its Newton read-out */
    es_lock_sample x = {t, phi, es_gamma_eval(g, 0, phi, NULL), sigma12 * pow(12.0 / (double)n, 1.5),
                        sigma12 * 12 * T0 * pow(12.0 / (double)n, 0.5)};
    if (es_lock_push(&L, &x, &err) != ES_OK) break;
    int answered = L.verdict != ES_LOCK_RUNNING &&
                   (c->lock.stop == ES_LOCK_STOP_STATE ||
                    (c->lock.stop == ES_LOCK_STOP_LOCKED && L.verdict == ES_LOCK_LOCKED));
    if (answered || t >= c->tmax) break;
    n = burst_beats(&L, n);
    double ph, Rj, sl, d = 0, H = plan_jump(&L, c->tmax, t, B, planned, &ph, &Rj, &sl, &d);
    if (!(H > 0)) continue;
    phi = ph + d;
    double R1 = es_gamma_eval(g, 0, phi, NULL), Ha = d != 0 ? law_time(Rj, (R1 - Rj) / d, d) : H;
    t += isfinite(Ha) && Ha > 0 ? Ha : H;
    planned = H;
    steps += fabs(d) / (2 * M_PI) * per_beat + 1; /* the lift */
  }
  if (L.verdict == ES_LOCK_RUNNING) es_lock_cap(&L);
  *verdict = L.verdict;
  *t_end = t;
  es_lock_free(&L);
  return steps;
}

void es_dns_phase_model_fate(const es_gamma_result *g, double dphi0, double tol, double *dest,
                             double *t_lock) {
  double x = dphi0, g0 = es_gamma_eval(g, 0, x, NULL);
  *dest = NAN;
  *t_lock = 0;
  if (g0 == 0) {
    *dest = es_phase_wrap(x);
    return;
  }
  /* the first root in the direction of the flow (the roots are sorted in (-π, π]) */
  double best = INFINITY, sign = g0 > 0 ? 1 : -1;
  const double *lists[2] = {g->stable, g->unstable};
  int counts[2] = {g->nstable, g->nunstable};
  for (int l = 0; l < 2; l++)
    for (int i = 0; i < counts[l]; i++) {
      double dist = fmod(sign * (lists[l][i] - x) + 4 * M_PI, 2 * M_PI); /* along the flow */
      if (dist == 0) dist = 2 * M_PI;
      if (dist < best) best = dist, *dest = lists[l][i];
    }
  /* the stiffest rate anywhere bounds the step */
  double smax = 0;
  for (int i = 0; i < 64; i++) {
    double d;
    es_gamma_eval(g, 0, -M_PI + 2 * M_PI * i / 64, &d);
    smax = fmax(smax, fabs(d));
  }
  double target = isfinite(best) ? best - tol : 2 * M_PI, moved = 0, t = 0;
  if (!(target > 0)) return;
  double hmax = smax > 0 ? 0.2 / smax : INFINITY;
  /* RK4 in time, the step limited by the phase moved and by the stiffness */
  for (int it = 0; it < 1000000 && moved < target; it++) {
    double r = es_gamma_eval(g, 0, x, NULL);
    if (!(fabs(r) > 0)) break;
    double h = fmin(0.02 / fabs(r), hmax);
    double k2 = es_gamma_eval(g, 0, x + 0.5 * h * r, NULL);
    double k3 = es_gamma_eval(g, 0, x + 0.5 * h * k2, NULL);
    double k4 = es_gamma_eval(g, 0, x + h * k3, NULL);
    double dx = h / 6 * (r + 2 * k2 + 2 * k3 + k4);
    if (sign * dx <= 0) break; /* at the root to rounding */
    if (moved + sign * dx > target) { /* the last part linearly */
      t += h * (target - moved) / (sign * dx);
      moved = target;
      break;
    }
    x += dx;
    moved += sign * dx;
    t += h;
  }
  *t_lock = moved >= target ? t : INFINITY;
}

void es_dns_summarize(const es_dns_result *r, const es_gamma_result *g, const double *pt,
                      const double *pd, size_t n, double T0, double Omega_exact,
                      es_dns_summary *s) {
  double star = isnan(g->dphi_star) ? 0 : g->dphi_star;
  double Om0 = 2 * M_PI / T0; /* the bare cycle's, whichever cycle Γ is built on */
  s->T_over_T0 = r->period / T0;
  s->final_dphi = r->final_dphi;
  s->sync_time = r->sync_time;
  s->phase_model_sync_time = es_dns_sync_time(pt, pd, n, 0.1);
  s->phase_model_final_dphi = pd[n - 1];
  s->T_over_T0_phase_model = Om0 / (g->Omega + es_gamma_eval(g, 1, star, NULL));
  s->T_over_T0_self_exact = Om0 / (Omega_exact + es_gamma_eval(g, 1, star, NULL));
  s->steps = (double)r->steps;
}

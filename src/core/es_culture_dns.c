/* es_culture_dns: N Rayleigh cells through the full N x N compliance, the
 * check of the pair network at small N (doc/culture.md §7). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_odeiv2.h>

#include "es_culture.h"

#define DNS_MAX 64

void es_culture_compliance(const es_culture_cells *c, const es_pair *tmpl, const double *X,
                           double *M) {
  size_t n = c->n;
  for (size_t i = 0; i < n; i++) {
    es_pair g = *tmpl;
    g.l = c->l[i];
    M[i * n + i] = es_compliance_self(&g, X ? X[i] : 0);
    for (size_t j = i + 1; j < n; j++) {
      /* the pair (i, j) in the frame of the line joining them, i first */
      double dx = c->x[j] - c->x[i], dy = c->y[j] - c->y[i], beta = atan2(dy, dx);
      es_compliance_pair_set(&g, c->theta[i] - beta, c->theta[j] - beta, hypot(dx, dy));
      double dl = c->l[j] - c->l[i];
      M[i * n + j] = M[j * n + i] = es_compliance_cross(&g, X ? X[i] : 0, (X ? X[j] : 0) + dl);
    }
  }
}

typedef struct {
  const es_culture_cells *c;
  const es_culture_config *cfg;
  double mu;
  size_t n;
  double *M, *Minv, *X;
  gsl_matrix_view mv;
  int failed; /* 1: M singular, 2: a cell's poles met */
} dns_sys;

/* M⁻¹ of the N x N compliance (Cholesky: M is symmetric positive definite
 * for cells apart). */
static int invert(dns_sys *s) {
  size_t n = s->n;
  memcpy(s->Minv, s->M, n * n * sizeof(double));
  gsl_matrix_view m = gsl_matrix_view_array(s->Minv, n, n);
  if (gsl_linalg_cholesky_decomp1(&m.matrix) != GSL_SUCCESS) return -1;
  if (gsl_linalg_cholesky_invert(&m.matrix) != GSL_SUCCESS) return -1;
  return 0;
}

static int dns_rhs(double t, const double q[], double dq[], void *params) {
  (void)t;
  dns_sys *s = params;
  size_t n = s->n;
  if (s->cfg->geometry == ES_GEOMETRY_DYNAMIC) {
    for (size_t i = 0; i < n; i++) {
      s->X[i] = q[2 * i];
      if (!(s->c->l[i] + s->X[i] > 1e-3 * s->c->l[i])) {
        s->failed = 2;
        return GSL_EBADFUNC;
      }
    }
    es_culture_compliance(s->c, &s->cfg->pair, s->X, s->M);
    if (invert(s)) {
      s->failed = 1;
      return GSL_EBADFUNC;
    }
  }
  double k = s->cfg->k, sc = s->cfg->scale;
  for (size_t i = 0; i < n; i++) {
    double self = s->Minv[i * n + i] * q[2 * i], inter = 0;
    for (size_t j = 0; j < n; j++)
      if (j != i) inter += s->Minv[i * n + j] * q[2 * j];
    double F = (self + sc * inter) / k, x = q[2 * i], y = q[2 * i + 1], w = s->c->omega[i];
    dq[2 * i] = w * y;
    dq[2 * i + 1] = w * (s->mu * (1 - y * y) * y - x - F);
  }
  return GSL_SUCCESS;
}

/* The phase on the cycle of the point with the polar angle a = atan2(-y, x)
 * of the state: cubic Hermite in a between the cycle's nodes, with the
 * exact slope dφ/da = Ω0 / (da/dt). */
typedef struct {
  int n;
  double *a, *phi, *slope; /* n + 1 nodes, a unwrapped from 0 to 2π */
} angle_map;

static int angle_map_make(angle_map *m, const es_limitcycle *lc) {
  int n = lc->n;
  m->n = n;
  m->a = malloc(3 * (n + 1) * sizeof(double));
  if (!m->a) return -1;
  m->phi = m->a + n + 1, m->slope = m->phi + n + 1;
  double Om = 2 * M_PI / lc->T0, prev = 0;
  for (int k = 0; k <= n; k++) {
    double q[2] = {lc->x[k % n], lc->y[k % n]}, F[2];
    es_limitcycle_field(lc, q, F);
    double a = atan2(-q[1], q[0]);
    while (a < prev - 1e-12) a += 2 * M_PI;
    if (k == 0) a = 0;
    if (k == n) a = 2 * M_PI;
    m->a[k] = prev = a;
    m->phi[k] = 2 * M_PI * k / n;
    double dadt = (-q[0] * F[1] + q[1] * F[0]) / (q[0] * q[0] + q[1] * q[1]);
    if (!(dadt > 0)) return -1; /* the cycle is not star-shaped about the origin */
    m->slope[k] = Om / dadt;
  }
  for (int k = 0; k < n; k++)
    if (!(m->a[k + 1] > m->a[k])) return -1;
  return 0;
}

static double angle_phase(const angle_map *m, double x, double y) {
  double a = atan2(-y, x);
  if (a < 0) a += 2 * M_PI;
  int lo = 0, hi = m->n;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (m->a[mid] <= a) lo = mid;
    else hi = mid;
  }
  double h = m->a[lo + 1] - m->a[lo], t = (a - m->a[lo]) / h;
  double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
  double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
  return h00 * m->phi[lo] + h10 * h * m->slope[lo] + h01 * m->phi[lo + 1] + h11 * h * m->slope[lo + 1];
}

static double wrap_pi(double x) {
  x = fmod(x, 2 * M_PI);
  if (x > M_PI) x -= 2 * M_PI;
  if (x <= -M_PI) x += 2 * M_PI;
  return x;
}

es_status es_culture_dns_run(const es_culture_cells *c, const es_culture_config *cfg,
                             const es_limitcycle *lc, const es_culture_dns_config *d,
                             double *t, double *phase, long *steps, es_err *err) {
  const char *fn = "es_culture_dns_run";
  size_t n = c->n;
  if (n < 1 || n > DNS_MAX)
    return es_err_set(err, ES_EINVAL, fn, "method dns: %zu cells (1 to %d): the full "
                      "simulation is the small-N check of the network", n, DNS_MAX);
  if (cfg->D > 0)
    return es_err_set(err, ES_EINVAL, fn, "D: the dns method is deterministic (noise: bin/noise "
                      "for a pair, the network for a dish)");
  if (!(d->tmax > 0) || d->nsave < 2)
    return es_err_set(err, ES_EINVAL, fn, "tmax: %g must be positive (with at least 2 saved times)",
                      d->tmax);
  dns_sys s = {c, cfg, lc->mu, n, NULL, NULL, NULL, {{0}}, 0};
  s.M = malloc(2 * n * n * sizeof(double));
  s.X = calloc(n, sizeof(double));
  double *q = malloc(2 * n * sizeof(double)), *last = malloc(n * sizeof(double));
  angle_map am = {0};
  es_status st = ES_OK;
  if (!s.M || !s.X || !q || !last) {
    st = es_err_set(err, ES_ENOMEM, fn, "out of memory");
    goto done;
  }
  s.Minv = s.M + n * n;
  if (angle_map_make(&am, lc)) {
    st = es_err_set(err, ES_EFAIL, fn, "the cycle's polar angle is not monotonic: no phase read-out");
    goto done;
  }
  es_culture_compliance(c, &cfg->pair, NULL, s.M);
  if (invert(&s)) {
    st = es_err_premise(err, ES_PREMISE_SINGULAR_M, fn, "the %zu x %zu compliance is not positive "
                        "definite (cells too close?)", n, n);
    goto done;
  }
  for (size_t i = 0; i < n; i++) {
    double qq[2];
    if ((st = es_limitcycle_state(lc, c->phi0[i], qq, err)) != ES_OK) goto done;
    q[2 * i] = qq[0], q[2 * i + 1] = qq[1];
    last[i] = angle_phase(&am, qq[0], qq[1]);
    phase[i * d->nsave] = c->phi0[i];
  }
  t[0] = 0;
  gsl_odeiv2_system sys = {dns_rhs, NULL, 2 * n, &s};
  gsl_odeiv2_step *stp = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 2 * n);
  gsl_odeiv2_control *ctl = gsl_odeiv2_control_standard_new(1e-14, d->rtol, 1, 1);
  gsl_odeiv2_evolve *ev = gsl_odeiv2_evolve_alloc(2 * n);
  if (!stp || !ctl || !ev) {
    st = es_err_set(err, ES_ENOMEM, fn, "out of memory");
  } else {
    double tt = 0, h = 0.01, *cur = malloc(n * sizeof(double));
    long nsteps = 0;
    for (size_t i = 0; i < n && cur; i++) cur[i] = c->phi0[i];
    if (!cur) st = es_err_set(err, ES_ENOMEM, fn, "out of memory");
    for (size_t k = 1; k < d->nsave && st == ES_OK; k++) {
      double tk = d->tmax * (double)k / (double)(d->nsave - 1);
      while (tt < tk && st == ES_OK) {
        int r = gsl_odeiv2_evolve_apply(ev, ctl, stp, &sys, &tt, tk, &h, q);
        if (r != GSL_SUCCESS) {
          st = s.failed == 2 ? es_err_premise(err, ES_PREMISE_BREAKDOWN, fn, "a cell's poles met at t = %g "
                                              "(oscillation or coupling too large)", tt)
             : s.failed == 1 ? es_err_premise(err, ES_PREMISE_SINGULAR_M, fn,
                                              "the compliance became singular at t = %g", tt)
                             : es_err_gsl(err, r, fn, "the N-cell integration");
          break;
        }
        nsteps++;
        for (size_t i = 0; i < n; i++) {
          if (!isfinite(q[2 * i]) || !isfinite(q[2 * i + 1])) {
            st = es_err_set(err, ES_EFAIL, fn, "the state is not finite at t = %g", tt);
            break;
          }
          double a = angle_phase(&am, q[2 * i], q[2 * i + 1]);
          cur[i] += wrap_pi(a - last[i]);
          last[i] = a;
        }
      }
      t[k] = tk;
      for (size_t i = 0; i < n; i++) phase[i * d->nsave + k] = cur[i];
    }
    free(cur);
    if (steps) *steps = nsteps;
  }
  if (ev) gsl_odeiv2_evolve_free(ev);
  if (ctl) gsl_odeiv2_control_free(ctl);
  if (stp) gsl_odeiv2_step_free(stp);
done:
  free(s.M), free(s.X), free(q), free(last), free(am.a);
  return st;
}

#include "es_noise.h"
#include "es_phase.h"
#include "es_dns.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_complex.h>
#include <gsl/gsl_interp.h>
#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <float.h>

#define TWO_PI (2 * M_PI)

double es_noise_zy2(const es_prc *z) {
  double s = 0;
  for (int i = 0; i < z->n; i++) s += z->Zy[i] * z->Zy[i];
  return s / z->n;
}

double es_noise_beat_cv(double D, double zy2, double T0) {
  return sqrt(2 * D * zy2 * T0) / TWO_PI;
}

double es_noise_D_from_cv(double cv, double zy2, double T0) {
  double a = TWO_PI * cv;
  return a * a / (2 * T0 * zy2);
}

/* ---- phase model ---------------------------------------------------------------- */

/* U(x) = Σ_{m≥1} (2/m)(re_m sin mx + im_m cos mx): the termwise integral of
 * the periodic part of Γ (U' = Γ − ⟨Γ⟩). */
static double potential(const es_gamma_result *g, double x) {
  double s = 0, cr = cos(x), ci = sin(x), er = 1, ei = 0;
  for (int m = 1; m < g->nmodes; m++) {
    double t = er * cr - ei * ci;
    ei = er * ci + ei * cr;
    er = t;
    s += 2.0 / m * (g->gre[m] * ei + g->gim[m] * er);
  }
  return s;
}

typedef struct {
  double R, arg, cosm, ep, em, lo, hi;
} level;

/* One grid level: density on n points and its means. With a tilt c = ⟨Γ⟩/D
 * the zero-flux solution is replaced by the constant-flux one,
 * P ∝ e^{Ũ/D} Σ_k b_k g_k e^{ikx}, b_k the Fourier coefficients of e^{−Ũ/D},
 * g_k = (1 − e^{−2πc})/(c − ik) (→ 2π δ_k0 as c → 0). */
static es_status density_level(const es_gamma_result *g, double D, int n, double *x, double *P,
                               level *lv, es_err *err) {
  const char *fn = "es_noise_stationary_compute";
  double h = TWO_PI / n, lo = INFINITY, hi = -INFINITY;
  double *z = malloc(sizeof(double) * 2 * (size_t)n);
  if (!z) return es_err_set(err, ES_ENOMEM, fn, "out of memory for %d points", n);
  /* U on the grid by one inverse FFT of its termwise-integrated series,
   * U_m = c_m/(im), shifted to start at −π (factor (−1)^m) */
  memset(z, 0, sizeof(double) * 2 * (size_t)n);
  for (int m = 1; m < g->nmodes && m < n / 2; m++) {
    double sg = (m % 2) ? -1.0 : 1.0;
    double ur = sg * g->gim[m] / m, ui = -sg * g->gre[m] / m; /* (re + i im)/(i m) */
    z[2 * m] = ur;
    z[2 * m + 1] = ui;
    z[2 * (n - m)] = ur;
    z[2 * (n - m) + 1] = -ui;
  }
  int gs0 = gsl_fft_complex_radix2_backward(z, 1, (size_t)n);
  if (gs0 != GSL_SUCCESS) {
    free(z);
    return es_err_gsl(err, gs0, fn, "FFT of the potential");
  }
  for (int j = 0; j < n; j++) {
    x[j] = -M_PI + h * j;
    P[j] = z[2 * j] / D;
    lo = fmin(lo, P[j]);
    hi = fmax(hi, P[j]);
  }
  double c = g->gre[0] / D, sp = 0, sm = 0;
  if (c == 0) {
    free(z);
    z = NULL;
  }
  for (int j = 0; j < n; j++) {
    double u = P[j];
    double em = exp(-(u - lo));
    sp += exp(u - hi);
    sm += em;
    if (z) {
      z[2 * j] = em;
      z[2 * j + 1] = 0;
    }
    P[j] = exp(u - hi);
  }
  if (z) {
    int gs = gsl_fft_complex_radix2_forward(z, 1, (size_t)n);
    double a = -expm1(-TWO_PI * c);
    for (int i = 0; gs == GSL_SUCCESS && i < n; i++) {
      int k = i <= n / 2 ? i : i - n;
      /* g = a/(c − ik) = a (c + ik)/(c² + k²) */
      double den = c * c + (double)k * k, gr = a * c / den, gi = a * k / den;
      if (i == n / 2) gi = 0; /* Nyquist: keep the result real */
      double br = z[2 * i], bi = z[2 * i + 1];
      z[2 * i] = br * gr - bi * gi;
      z[2 * i + 1] = br * gi + bi * gr;
    }
    if (gs == GSL_SUCCESS) gs = gsl_fft_complex_radix2_backward(z, 1, (size_t)n);
    if (gs != GSL_SUCCESS) {
      free(z);
      return es_err_gsl(err, gs, fn, "FFT of the stationary density");
    }
    for (int j = 0; j < n; j++) P[j] *= z[2 * j] / n;
    free(z);
  }
  double sum = 0;
  for (int j = 0; j < n; j++) sum += P[j];
  double zr = 0, zi = 0;
  for (int j = 0; j < n; j++) {
    P[j] /= sum * h;
    zr += P[j] * cos(x[j]);
    zi += P[j] * sin(x[j]);
  }
  zr *= h;
  zi *= h;
  lv->R = hypot(zr, zi);
  lv->arg = atan2(zi, zr);
  lv->cosm = zr;
  lv->ep = sp / n;
  lv->em = sm / n;
  lv->lo = lo;
  lv->hi = hi;
  return ES_OK;
}

es_status es_noise_stationary_compute(const es_gamma_result *g, double D_dphi,
                                      es_noise_stationary *s, es_err *err) {
  const char *fn = "es_noise_stationary_compute";
  memset(s, 0, sizeof *s);
  if (!(D_dphi > 0) || !isfinite(D_dphi))
    return es_err_set(err, ES_EINVAL, fn, "phase-difference diffusion D_dphi = %g must be positive",
                      D_dphi);
  /* The peak of e^{U/D_Δ} is ~ (B/2)^{-1/2} wide for a barrier B = ΔU/D_Δ;
   * the trapezoid rule reaches rounding at h ≈ 0.7 of that width, so the
   * grid starts near 4√B points (one doubling short) instead of climbing
   * from 256. */
  double ulo = INFINITY, uhi = -INFINITY;
  for (int j = 0; j < 256; j++) {
    double u = potential(g, -M_PI + TWO_PI * j / 256);
    ulo = fmin(ulo, u);
    uhi = fmax(uhi, u);
  }
  double B = (uhi - ulo) / D_dphi;
  if (!(B <= 1e9))
    return es_err_set(err, ES_EINVAL, fn,
                      "D_dphi = %g: the stationary density is too narrow to resolve "
                      "(barrier/D = %.3g > 1e9); give a larger noise", D_dphi, B);
  int n0 = 256;
  while (n0 < 4 * sqrt(B) && n0 < (1 << 19)) n0 *= 2;
  level prev = {0}, cur = {0};
  double *x = NULL, *P = NULL;
  for (int n = n0; n <= (1 << 20); n *= 2) {
    double *nx = realloc(x, sizeof(double) * (size_t)n), *nP = NULL;
    if (nx) x = nx;
    if (nx) nP = realloc(P, sizeof(double) * (size_t)n);
    if (nP) P = nP;
    if (!nx || !nP) {
      free(x);
      free(P);
      return es_err_set(err, ES_ENOMEM, fn, "out of memory for %d points", n);
    }
    es_status st = density_level(g, D_dphi, n, x, P, &cur, err);
    if (st != ES_OK) {
      free(x);
      free(P);
      return es_err_chain(err, fn);
    }
    /* the exponent U/D_Δ carries rounding ~ B·ε, so agreement is asked to
     * 64 (1 + B) ε between levels */
    double tol = 64 * DBL_EPSILON * (1 + B);
    if (n > n0 && fabs(cur.R - prev.R) <= tol && fabs(cur.cosm - prev.cosm) <= tol &&
        fabs(cur.ep - prev.ep) <= tol * cur.ep && fabs(cur.em - prev.em) <= tol * cur.em) {
      s->n = n;
      break;
    }
    prev = cur;
  }
  if (!s->n) {
    free(x);
    free(P);
    return es_err_set(err, ES_EINVAL, fn,
                      "D_dphi = %g: the stationary density is too narrow for 2^20 grid points "
                      "(barrier/D = %.3g); give a larger noise", D_dphi, cur.hi - cur.lo);
  }
  s->x = x;
  s->P = P;
  s->R = cur.R;
  s->arg = cur.arg;
  s->cos_mean = cur.cosm;
  s->mean_gamma = g->gre[0];
  s->barrier = cur.hi - cur.lo;
  /* MFPT T = (2π)² ⟨e^{Ũ/D}⟩⟨e^{−Ũ/D}⟩/(2D): both means were scaled by
   * e^{-hi} and e^{lo}, so T carries e^{hi - lo} (kept in logarithms). */
  double logT = 2 * log(TWO_PI) + log(cur.ep) + log(cur.em) + (cur.hi - cur.lo) - log(2 * D_dphi);
  s->slip_rate = exp(-logT);
  return ES_OK;
}

/* Frees a density's abscissae and values and marks it empty (the
 * stationary density, the Langevin histogram). */
static void density_free(double **x, double **p, int *n) {
  free(*x);
  free(*p);
  *x = *p = NULL;
  *n = 0;
}

void es_noise_stationary_free(es_noise_stationary *s) { density_free(&s->x, &s->P, &s->n); }

/* ---- Heun ------------------------------------------------------------------------ */

int es_noise_heun_step(es_noise_field_fn f, void *ctx, int dim, const double *amp, double *q,
                       double *f0, double h, gsl_rng *r, double *work) {
  double *dw = work, *qt = work + dim, sh = sqrt(h);
  for (int i = 0; i < dim; i++) {
    dw[i] = amp[i] != 0 ? amp[i] * sh * gsl_ran_gaussian_ziggurat(r, 1.0) : 0;
    qt[i] = q[i] + f0[i] * h + dw[i];
  }
  double f1[8];
  if (dim > 8 || f(ctx, qt, f1)) return 1;
  for (int i = 0; i < dim; i++) q[i] += 0.5 * h * (f0[i] + f1[i]) + dw[i];
  return f(ctx, q, f0);
}

/* splitmix64: a fixed, well-mixed map of (seed, index) to a stream seed. */
static uint64_t splitmix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

unsigned long es_noise_stream_seed(unsigned long seed, unsigned long index) {
  uint64_t h = splitmix64(splitmix64((uint64_t)seed) ^ (uint64_t)index);
  /* mt19937 takes 32 bits and replaces 0 by its default: avoid both */
  return (unsigned long)(h % 4294967295ULL) + 1UL;
}

/* ---- phase read-out -------------------------------------------------------------- */

struct es_noise_readout {
  int n;
  double theta0;
  /* n + 1 points each (periodic closure): the angle grid θ_k with the
   * phase's excess over it, φ_k − (θ_k − θ0); the phase grid φ_k with the
   * cycle and Z on it */
  double *th, *dph, *pg, *x0, *y0, *zx, *zy;
  gsl_interp *i_ph, *i_x, *i_y, *i_zx, *i_zy;
};

void es_noise_readout_free(es_noise_readout *ro) {
  if (!ro) return;
  gsl_interp *list[] = {ro->i_ph, ro->i_x, ro->i_y, ro->i_zx, ro->i_zy};
  for (int i = 0; i < 5; i++)
    if (list[i]) gsl_interp_free(list[i]);
  free(ro->th);
  free(ro);
}

es_status es_noise_readout_alloc(es_noise_readout **out, const es_limitcycle *lc,
                                 const es_prc *z, es_err *err) {
  const char *fn = "es_noise_readout_alloc";
  *out = NULL;
  int n = lc->n;
  if (z->n != n) return es_err_set(err, ES_EINVAL, fn, "cycle and Z grids differ (%d, %d)", n, z->n);
  es_noise_readout *ro = calloc(1, sizeof *ro);
  size_t m = (size_t)n + 1;
  double *buf = malloc(sizeof(double) * 7 * m);
  if (!ro || !buf) {
    free(ro);
    free(buf);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  ro->n = n;
  ro->th = buf;
  ro->dph = buf + m;
  ro->pg = buf + 2 * m;
  ro->x0 = buf + 3 * m;
  ro->y0 = buf + 4 * m;
  ro->zx = buf + 5 * m;
  ro->zy = buf + 6 * m;
  double prev = 0;
  for (int k = 0; k <= n; k++) {
    int i = k % n;
    double th = atan2(-lc->y[i], lc->x[i]);
    if (k == 0) ro->theta0 = th;
    else {
      while (th <= prev - M_PI) th += TWO_PI;
      if (k == n) th = ro->theta0 + TWO_PI;
    }
    if (k > 0 && !(th > prev)) {
      es_noise_readout_free(ro);
      return es_err_set(err, ES_EINVAL, fn,
                        "the angle atan2(-y, x) does not turn monotonically on the cycle "
                        "(mu = %g): the phase read-out needs mu < 2", lc->mu);
    }
    ro->th[k] = prev = th;
    ro->pg[k] = TWO_PI * k / n;
    ro->dph[k] = ro->pg[k] - (th - ro->theta0);
    ro->x0[k] = lc->x[i];
    ro->y0[k] = lc->y[i];
    ro->zx[k] = z->Zx[i];
    ro->zy[k] = z->Zy[i];
  }
  ro->pg[n] = TWO_PI;
  ro->dph[n] = ro->dph[0];
  const gsl_interp_type *T = gsl_interp_cspline_periodic;
  gsl_interp **list[] = {&ro->i_ph, &ro->i_x, &ro->i_y, &ro->i_zx, &ro->i_zy};
  const double *xs[] = {ro->th, ro->pg, ro->pg, ro->pg, ro->pg};
  const double *ys[] = {ro->dph, ro->x0, ro->y0, ro->zx, ro->zy};
  int gs = 0;
  for (int i = 0; !gs && i < 5; i++) {
    *list[i] = gsl_interp_alloc(T, m);
    gs = *list[i] ? gsl_interp_init(*list[i], xs[i], ys[i], m) : GSL_ENOMEM;
  }
  if (gs) {
    es_noise_readout_free(ro);
    return es_err_gsl(err, gs, fn, "phase read-out splines");
  }
  *out = ro;
  return ES_OK;
}

static double wrap2pi(double a) {
  a = fmod(a, TWO_PI);
  return a < 0 ? a + TWO_PI : a;
}

double es_noise_readout_phase(const es_noise_readout *ro, const double q[2]) {
  double t = ro->theta0 + wrap2pi(atan2(-q[1], q[0]) - ro->theta0);
  if (!(t < ro->th[ro->n])) t = ro->th[0];
  double phc = wrap2pi(t - ro->theta0 + gsl_interp_eval(ro->i_ph, ro->th, ro->dph, t, NULL));
  double x0 = gsl_interp_eval(ro->i_x, ro->pg, ro->x0, phc, NULL);
  double y0 = gsl_interp_eval(ro->i_y, ro->pg, ro->y0, phc, NULL);
  double zx = gsl_interp_eval(ro->i_zx, ro->pg, ro->zx, phc, NULL);
  double zy = gsl_interp_eval(ro->i_zy, ro->pg, ro->zy, phc, NULL);
  return wrap2pi(phc + zx * (q[0] - x0) + zy * (q[1] - y0));
}

/* ---- the coupled pair --------------------------------------------------------------- */

typedef struct {
  const es_noise_langevin_config *c;
  double Minv_frozen[4];
  int frozen;
  es_err *err;
} pair_ctx;

static int pair_field(void *vctx, const double *q, double *f) {
  pair_ctx *x = vctx;
  const es_noise_langevin_config *c = x->c;
  double Mi[4];
  if (x->frozen) {
    memcpy(Mi, x->Minv_frozen, sizeof Mi);
  } else {
    double M[4];
    if (es_dns_check_extensions(&c->sys, q[0], q[2], x->err) != ES_OK) return 1;
    es_compliance_matrix(c->sys.pair, q[0], q[2], M);
    if (es_compliance_inverse(M, Mi, x->err) != ES_OK) { /* (ES_EPREMISE) */
      es_err_as_premise(x->err, ES_PREMISE_BREAKDOWN); /* singular on the way: broke down */
      return 1;
    }
  }
  es_dns_force(&c->sys, q, Mi, f);
  return 0;
}

static es_status pair_ctx_init(pair_ctx *x, const es_noise_langevin_config *c, es_err *err) {
  memset(x, 0, sizeof *x);
  x->c = c;
  x->err = err;
  x->frozen = c->sys.geometry == ES_GEOMETRY_FROZEN;
  if (x->frozen) {
    double M[4];
    es_compliance_matrix(c->sys.pair, 0, 0, M);
    if (es_compliance_inverse(M, x->Minv_frozen, err) != ES_OK)
      return es_err_chain(err, "es_noise_pair");
  }
  return ES_OK;
}

es_status es_noise_pair_field(const es_noise_langevin_config *c, const double q[4], double f[4],
                              es_err *err) {
  pair_ctx x;
  if (pair_ctx_init(&x, c, err) != ES_OK) return err->status;
  if (pair_field(&x, q, f)) return es_err_chain(err, "es_noise_pair_field");
  return ES_OK;
}

es_status es_noise_pair_advance(const es_noise_langevin_config *c, double q[4], size_t nsteps,
                                gsl_rng *r, es_err *err) {
  const char *fn = "es_noise_pair_advance";
  if (!(c->D >= 0)) return es_err_set(err, ES_EINVAL, fn, "D: %g must not be negative", c->D);
  if (c->D > 0 && !r) return es_err_set(err, ES_EINVAL, fn, "noise without a random stream");
  pair_ctx x;
  if (pair_ctx_init(&x, c, err) != ES_OK) return es_err_chain(err, fn);
  double a = sqrt(2 * c->D), amp[4] = {0, a, 0, a}, f0[4], work[8];
  if (pair_field(&x, q, f0)) return es_err_chain(err, fn);
  for (size_t i = 0; i < nsteps; i++)
    if (es_noise_heun_step(pair_field, &x, 4, amp, q, f0, c->dt, r, work))
      return es_err_chain(err, fn);
  return ES_OK;
}

typedef struct {
  double zr, zi, slips, time;
  long count;
  es_status status;
  es_err err;
} real_out;

static void one_realisation(const es_noise_langevin_config *c, const es_noise_readout *ro,
                            const double q0[4], unsigned long index, long *hist, real_out *o) {
  memset(o, 0, sizeof *o);
  es_err_clear(&o->err);
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  if (!r) {
    o->status = es_err_set(&o->err, ES_ENOMEM, "es_noise_langevin_run", "out of memory");
    return;
  }
  gsl_rng_set(r, es_noise_stream_seed(c->seed, index));
  pair_ctx x;
  if ((o->status = pair_ctx_init(&x, c, &o->err)) != ES_OK) {
    gsl_rng_free(r);
    return;
  }
  double q[4], f0[4], work[8], a = sqrt(2 * c->D), amp[4] = {0, a, 0, a};
  memcpy(q, q0, sizeof q);
  size_t nsteps = (size_t)ceil(c->tmax / c->dt - 1e-9), burn = nsteps / 10;
  /* Δφ moves by ~√(2 D_Δ) per unit time: sampling once per time unit is
   * dense against its correlation time (≳ 1/ΔΓ) and keeps the lift exact */
  size_t every = (size_t)fmax(1, floor(1 / c->dt + 0.5));
  double lift = 0, prev = 0, ref = 0;
  int started = 0;
  if (pair_field(&x, q, f0)) o->status = es_err_status(&o->err);
  for (size_t i = 0; o->status == ES_OK && i < nsteps; i++) {
    if (es_noise_heun_step(pair_field, &x, 4, amp, q, f0, c->dt, r, work)) {
      o->status = es_err_status(&o->err); /* (the field's: a breakdown is ES_EPREMISE) */
      break;
    }
    if (i + 1 <= burn || (i + 1 - burn) % every) continue;
    if (!isfinite(q[0] + q[1] + q[2] + q[3])) {
      o->status = es_err_premise(&o->err, ES_PREMISE_BREAKDOWN, "es_noise_langevin_run",
                                 "state is not finite at t = %g: dt = %g is too large for the substrate's "
                                 "stiffness here, or the pair is unstable (coupling-scale = %g)",
                                 (double)(i + 1) * c->dt, c->dt, c->sys.scale);
      break;
    }
    double dphi = es_phase_wrap(es_noise_readout_phase(ro, q + 2) - es_noise_readout_phase(ro, q));
    if (!started) {
      lift = ref = prev = dphi;
      started = 1;
    }
    lift += es_phase_wrap(dphi - prev);
    prev = dphi;
    if (lift - ref >= TWO_PI) {
      o->slips++;
      ref += TWO_PI;
    } else if (lift - ref <= -TWO_PI) {
      o->slips++;
      ref -= TWO_PI;
    }
    o->zr += cos(dphi);
    o->zi += sin(dphi);
    o->count++;
    int b = (int)floor((dphi + M_PI) / TWO_PI * c->nbins);
    if (b < 0) b = 0;
    if (b >= c->nbins) b = c->nbins - 1;
    hist[b]++;
  }
  if (o->status != ES_OK && o->err.msg[0] == '\0')
    es_err_set(&o->err, o->status, "es_noise_langevin_run", "the right-hand side failed");
  o->time = (double)(nsteps - burn) * c->dt;
  gsl_rng_free(r);
}

es_status es_noise_langevin_run(const es_noise_langevin_config *c, const es_limitcycle *lc,
                                const es_prc *z, es_noise_langevin_result *res, es_err *err) {
  const char *fn = "es_noise_langevin_run";
  memset(res, 0, sizeof *res);
  if (!(c->D >= 0)) return es_err_set(err, ES_EINVAL, fn, "D: %g must not be negative", c->D);
  if (!(c->dt > 0 && c->dt <= lc->T0 / 4))
    return es_err_set(err, ES_EINVAL, fn, "dt: %g must lie in (0, T0/4 = %g]", c->dt, lc->T0 / 4);
  if (!(c->tmax >= 10 * lc->T0))
    return es_err_set(err, ES_EINVAL, fn, "tmax: %g must be at least 10 periods (%g)", c->tmax,
                      10 * lc->T0);
  if (c->realisations < 2)
    return es_err_set(err, ES_EINVAL, fn, "realisations: %d must be at least 2 (for the errors)",
                      c->realisations);
  if (c->nbins < 1) return es_err_set(err, ES_EINVAL, fn, "histogram bins %d < 1", c->nbins);
  es_noise_readout *ro = NULL;
  es_status s = es_noise_readout_alloc(&ro, lc, z, err);
  double q0[4], a[2], b[2];
  if (s == ES_OK) s = es_limitcycle_state(lc, 0.0, a, err);
  if (s == ES_OK) s = es_limitcycle_state(lc, c->dphi0, b, err);
  if (s != ES_OK) {
    es_noise_readout_free(ro);
    return es_err_chain(err, fn);
  }
  q0[0] = a[0];
  q0[1] = a[1];
  q0[2] = b[0];
  q0[3] = b[1];
  int nr = c->realisations, nb = c->nbins;
  real_out *outs = malloc(sizeof *outs * (size_t)nr);
  long *hist = calloc((size_t)nr * (size_t)nb, sizeof(long));
  res->bin_x = malloc(sizeof(double) * (size_t)nb);
  res->hist = malloc(sizeof(double) * (size_t)nb);
  if (!outs || !hist || !res->bin_x || !res->hist) {
    free(outs);
    free(hist);
    es_noise_readout_free(ro);
    es_noise_langevin_free(res);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for %d realisations", nr);
  }
  /* each realisation has its own stream and output slot: the sums below run
   * in index order, so the result does not depend on the thread count */
#pragma omp parallel for schedule(dynamic, 1)
  for (int j = 0; j < nr; j++) one_realisation(c, ro, q0, (unsigned long)j, hist + (size_t)j * nb, &outs[j]);
  for (int j = 0; j < nr && s == ES_OK; j++)
    if (outs[j].status != ES_OK) {
      *err = outs[j].err;
      s = es_err_chain(err, fn);
    }
  if (s == ES_OK) {
    double zr = 0, zi = 0, tot = 0, rate = 0;
    long count = 0;
    for (int j = 0; j < nr; j++) {
      zr += outs[j].zr / outs[j].count;
      zi += outs[j].zi / outs[j].count;
      rate += outs[j].slips / outs[j].time;
      res->slips += (long)outs[j].slips;
      tot += outs[j].time;
      count += outs[j].count;
    }
    zr /= nr;
    zi /= nr;
    rate /= nr;
    res->R = hypot(zr, zi);
    res->cos_mean = zr;
    res->slip_rate = rate;
    res->measured_time = tot;
    /* standard errors from the spread over realisations; R's by the delta
     * method along the mean direction (biased upward where R ≲ its error) */
    double ur = res->R > 0 ? zr / res->R : 1, ui = res->R > 0 ? zi / res->R : 0;
    double vR = 0, vc = 0, vs = 0;
    for (int j = 0; j < nr; j++) {
      double xr = outs[j].zr / outs[j].count, xi = outs[j].zi / outs[j].count;
      double p = xr * ur + xi * ui - res->R;
      double sr = outs[j].slips / outs[j].time - rate;
      vR += p * p;
      vc += (xr - zr) * (xr - zr);
      vs += sr * sr;
    }
    res->R_stderr = sqrt(vR / (nr - 1) / nr);
    res->cos_stderr = sqrt(vc / (nr - 1) / nr);
    res->slip_stderr = sqrt(vs / (nr - 1) / nr);
    res->nbins = nb;
    double w = TWO_PI / nb;
    for (int k = 0; k < nb; k++) {
      long h = 0;
      for (int j = 0; j < nr; j++) h += hist[(size_t)j * nb + k];
      res->bin_x[k] = -M_PI + (k + 0.5) * w;
      res->hist[k] = (double)h / ((double)count * w);
    }
  }
  free(outs);
  free(hist);
  es_noise_readout_free(ro);
  if (s != ES_OK) es_noise_langevin_free(res);
  return s;
}

void es_noise_langevin_free(es_noise_langevin_result *res) {
  density_free(&res->bin_x, &res->hist, &res->nbins);
}

/* ---- free cell ----------------------------------------------------------------------- */

typedef struct {
  double mu;
} free_ctx;

static int free_field(void *vctx, const double *q, double *f) {
  const free_ctx *x = vctx;
  f[0] = q[1];
  f[1] = x->mu * (1 - q[1] * q[1]) * q[1] - q[0];
  return 0;
}

typedef struct {
  double s1, s2, i1, i2; /* sums of intervals and squares: raw, isochron-corrected */
  long n;
} free_out;

static void cv_of(double s1, double s2, long n, double *cv) {
  double m = s1 / n, v = (s2 - n * m * m) / (n - 1);
  *cv = sqrt(v > 0 ? v : 0) / m;
}

es_status es_noise_free_run(const es_limitcycle *lc, const es_prc *z, double D, double dt,
                            double tmax, unsigned long seed, int realisations,
                            es_noise_free_result *res, es_err *err) {
  const char *fn = "es_noise_free_run";
  memset(res, 0, sizeof *res);
  if (!(D > 0)) return es_err_set(err, ES_EINVAL, fn, "D: %g must be positive", D);
  if (!(dt > 0 && dt <= lc->T0 / 4))
    return es_err_set(err, ES_EINVAL, fn, "dt: %g must lie in (0, T0/4 = %g]", dt, lc->T0 / 4);
  if (!(tmax >= 20 * lc->T0))
    return es_err_set(err, ES_EINVAL, fn, "tmax: %g must be at least 20 periods", tmax);
  if (realisations < 2)
    return es_err_set(err, ES_EINVAL, fn, "realisations: %d must be at least 2", realisations);
  free_out *outs = calloc((size_t)realisations, sizeof *outs);
  if (!outs) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  double x_max = lc->x[0], zx0 = z->Zx[0], Om = TWO_PI / lc->T0;
  size_t nsteps = (size_t)ceil(tmax / dt - 1e-9);
#pragma omp parallel for schedule(dynamic, 1)
  for (int j = 0; j < realisations; j++) {
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    if (!r) continue; /* counted as a failure below (no beats) */
    gsl_rng_set(r, es_noise_stream_seed(seed, (unsigned long)j));
    free_ctx fc = {lc->mu};
    double q[2] = {lc->x[0], lc->y[0]}, f0[2], work[4], amp[2] = {0, sqrt(2 * D)};
    free_field(&fc, q, f0);
    double last = NAN, last_iso = NAN;
    long beats = 0;
    free_out o = {0};
    for (size_t i = 0; i < nsteps; i++) {
      double qa[2] = {q[0], q[1]}, fa[2] = {f0[0], f0[1]};
      es_noise_heun_step(free_field, &fc, 2, amp, q, f0, dt, r, work);
      if (!(qa[1] > 0 && q[1] <= 0 && q[0] > 0)) continue;
      double u = es_dns_hermite_root(qa[1], fa[1], q[1], f0[1], dt);
      double tc = ((double)i + u) * dt, xc = qa[0] + u * (q[0] - qa[0]);
      if (!isnan(last) && tc - last < lc->T0 / 4) continue; /* noise re-crossing */
      double tiso = tc - zx0 * (xc - x_max) / Om;
      /* the first two beats carry the start on the cycle */
      if (beats >= 2) {
        double T = tc - last, Ti = tiso - last_iso;
        o.s1 += T;
        o.s2 += T * T;
        o.i1 += Ti;
        o.i2 += Ti * Ti;
        o.n++;
      }
      beats++;
      last = tc;
      last_iso = tiso;
    }
    outs[j] = o;
    gsl_rng_free(r);
  }
  double s1 = 0, s2 = 0, i1 = 0, i2 = 0, cvs = 0, cvs2 = 0, cis = 0, cis2 = 0;
  long n = 0;
  es_status s = ES_OK;
  for (int j = 0; j < realisations; j++) {
    if (outs[j].n < 3) {
      s = es_err_set(err, ES_EFAIL, fn, "realisation %d has %ld beats: run longer or less noise", j,
                     outs[j].n);
      break;
    }
    double cj, ij;
    cv_of(outs[j].s1, outs[j].s2, outs[j].n, &cj);
    cv_of(outs[j].i1, outs[j].i2, outs[j].n, &ij);
    cvs += cj;
    cvs2 += cj * cj;
    cis += ij;
    cis2 += ij * ij;
    s1 += outs[j].s1;
    s2 += outs[j].s2;
    i1 += outs[j].i1;
    i2 += outs[j].i2;
    n += outs[j].n;
  }
  free(outs);
  if (s != ES_OK) return s;
  int nr = realisations;
  cv_of(s1, s2, n, &res->cv);
  cv_of(i1, i2, n, &res->cv_iso);
  double m = cvs / nr, mi = cis / nr;
  res->cv_stderr = sqrt(fmax(0, (cvs2 - nr * m * m) / (nr - 1)) / nr);
  res->cv_iso_stderr = sqrt(fmax(0, (cis2 - nr * mi * mi) / (nr - 1)) / nr);
  res->mean_interval = s1 / n;
  res->beats = n;
  return ES_OK;
}

/* ---- thresholds ------------------------------------------------------------------------- */

static es_status R_at(const es_gamma_result *g, double D_dphi, double *R, es_err *err) {
  es_noise_stationary st;
  es_status s = es_noise_stationary_compute(g, D_dphi, &st, err);
  if (s == ES_EINVAL && D_dphi > 0) {
    /* too narrow for the grid: barrier/D_Δ > ~1e6, locked to R = 1 − O(D/barrier),
     * far above any threshold of interest */
    es_err_clear(err);
    *R = 1;
    return ES_OK;
  }
  if (s != ES_OK) return s;
  *R = st.R;
  es_noise_stationary_free(&st);
  return ES_OK;
}

es_status es_noise_cv_at_R(const es_gamma_result *g, double zy2, double T0, double target,
                           double *cv, es_err *err) {
  const char *fn = "es_noise_cv_at_R";
  double lo = log(1e-6), hi = 0, Rlo = 0, Rhi = 0;
  if (R_at(g, 2 * zy2 * es_noise_D_from_cv(exp(lo), zy2, T0), &Rlo, err) != ES_OK ||
      R_at(g, 2 * zy2 * es_noise_D_from_cv(exp(hi), zy2, T0), &Rhi, err) != ES_OK)
    return es_err_chain(err, fn);
  if (Rlo < target) {
    *cv = 0;
    return ES_OK;
  }
  if (Rhi >= target) {
    *cv = 1;
    return ES_OK;
  }
  /* 44 halvings of a 14-unit log interval: the CV to 1e-12 */
  for (int it = 0; it < 44; it++) {
    double mid = 0.5 * (lo + hi), R = 0;
    if (R_at(g, 2 * zy2 * es_noise_D_from_cv(exp(mid), zy2, T0), &R, err) != ES_OK)
      return es_err_chain(err, fn);
    if (R >= target) lo = mid;
    else hi = mid;
  }
  *cv = exp(0.5 * (lo + hi));
  return ES_OK;
}

static es_status R_at_d(es_gamma_workspace *ws, es_pair *pair, const es_gamma_config *c,
                        double D_dphi, double d, double *R, es_err *err) {
  es_compliance_pair_set(pair, pair->theta1, pair->theta2, d);
  if (es_gamma_compute(ws, pair, c->k, c->geometry, c->coupling_scale, err) != ES_OK)
    return err->status;
  return R_at(es_gamma_workspace_result(ws), D_dphi, R, err);
}

es_status es_noise_distance_at_R(es_gamma_workspace *ws, es_pair *pair, const es_gamma_config *c,
                                 double D_dphi, double d_min, double d_max, double target,
                                 double *d, es_err *err) {
  const char *fn = "es_noise_distance_at_R";
  double lo = log(d_min), hi = log(d_max), Rlo = 0, Rhi = 0;
  if (R_at_d(ws, pair, c, D_dphi, d_min, &Rlo, err) != ES_OK ||
      R_at_d(ws, pair, c, D_dphi, d_max, &Rhi, err) != ES_OK)
    return es_err_chain(err, fn);
  *d = NAN;
  if ((Rlo >= target) == (Rhi >= target)) return ES_OK;
  int up = Rlo >= target; /* R falls with d: the usual case */
  for (int it = 0; it < 40; it++) {
    double mid = 0.5 * (lo + hi), R = 0;
    if (R_at_d(ws, pair, c, D_dphi, exp(mid), &R, err) != ES_OK) return es_err_chain(err, fn);
    if ((R >= target) == up) lo = mid;
    else hi = mid;
  }
  *d = exp(0.5 * (lo + hi));
  return ES_OK;
}

/* ---- the study of a noisy pair ----------------------------------------------- */
void es_noise_study_free(es_noise_study *s) {
  if (!s) return;
  es_noise_stationary_free(&s->st);
  es_noise_langevin_free(&s->lgv);
  free(s->d);
  free(s->R);
  memset(s, 0, sizeof *s);
}

es_status es_noise_study_check(const es_noise_study_config *c, es_err *err) {
  const char *fn = "es_noise_study_check";
  const char *name = isnan(c->D) ? "beat_cv" : "D";
  double given = isnan(c->D) ? c->beat_cv : c->D;
  if (isnan(given))
    return es_err_set(err, ES_EINVAL, fn,
                      "beat_cv: no noise given (the free cell's beat-interval CV, or the "
                      "intensity D)");
  if (given == 0 && c->method == ES_NOISE_FREE)
    return es_err_set(err, ES_EINVAL, fn, "%s: the free cell's beat CV needs a positive noise",
                      name);
  if (given == 0 && c->method == ES_NOISE_PHASE)
    return es_err_set(err, ES_EINVAL, fn,
                      "%s: the phase model needs a positive noise (its D = 0 limit is the lock)",
                      name);
  return ES_OK;
}

/* The noise as given (D or the free cell's CV) and what follows from it. */
static es_status study_noise(const es_noise_study_config *c, const es_limitcycle *lc,
                             const es_prc *z, es_noise_study *s, es_err *err) {
  const char *fn = "es_noise_study_run";
  int from_cv = isnan(c->D);
  const char *name = from_cv ? "beat_cv" : "D";
  double given = from_cv ? c->beat_cv : c->D;
  if (es_noise_study_check(c, err) != ES_OK) return err->status;
  s->zy2 = es_noise_zy2(z);
  s->D = from_cv ? es_noise_D_from_cv(c->beat_cv, s->zy2, lc->T0) : c->D;
  s->beat_cv = es_noise_beat_cv(s->D, s->zy2, lc->T0);
  s->D_phi = s->D * s->zy2;
  s->D_dphi = 2 * s->D_phi;
  /* a positive noise must stay a positive, normal number through the
   * conversions: a CV of 1e-300 gives D = 0, and R = 0 would be reported */
  if (given > 0 && !(s->D >= DBL_MIN && s->D_dphi >= DBL_MIN && isfinite(s->D_dphi)))
    return es_err_set(err, ES_EINVAL, fn,
                      "%s: %g gives the noise intensity D = %g, D_dphi = %g, which %s: too %s "
                      "to compute with", name, given, s->D, s->D_dphi,
                      isfinite(s->D_dphi) ? "underflow (below 2.2e-308)" : "overflow",
                      isfinite(s->D_dphi) ? "small" : "large");
  return ES_OK;
}

/* R against log-spaced distances and where it crosses c->target. */
static es_status study_distance(const es_noise_study_config *c, es_gamma_workspace *ws,
                                es_noise_study *s, es_err *err) {
  int nd = c->n_d;
  s->d = malloc(sizeof(double) * (size_t)nd);
  s->R = malloc(sizeof(double) * (size_t)nd);
  if (!s->d || !s->R) return es_err_set(err, ES_ENOMEM, "es_noise_study_run", "out of memory");
  s->n_d = nd;
  es_pair gs = *c->sys.pair;
  es_gamma_config gc = {c->sys.k, c->sys.geometry, c->sys.scale, c->cheb};
  es_status st = ES_OK;
  for (int i = 0; st == ES_OK && i < nd; i++) {
    s->d[i] = c->d_min * pow(c->d_max / c->d_min, (double)i / (nd - 1));
    es_compliance_pair_set(&gs, gs.theta1, gs.theta2, s->d[i]);
    es_noise_stationary si;
    st = es_gamma_compute(ws, &gs, c->sys.k, c->sys.geometry, c->sys.scale, err);
    if (st == ES_OK) st = es_noise_stationary_compute(es_gamma_workspace_result(ws), s->D_dphi, &si, err);
    if (st == ES_OK) {
      s->R[i] = si.R;
      es_noise_stationary_free(&si);
    }
  }
  if (st == ES_OK)
    st = es_noise_distance_at_R(ws, &gs, &gc, s->D_dphi, c->d_min, c->d_max, c->target,
                                &s->d_half, err);
  return st;
}

es_status es_noise_study_run(const es_noise_study_config *c, const es_limitcycle *lc,
                             const es_prc *z, es_noise_study *s, es_err *err) {
  const char *fn = "es_noise_study_run";
  memset(s, 0, sizeof *s);
  s->cv_half = s->d_half = s->dphi_star = NAN;
  es_gamma_workspace *ws = NULL;
  es_status st = study_noise(c, lc, z, s, err);
  if (st == ES_OK) st = es_gamma_workspace_alloc(&ws, lc, z, c->cheb, err);
  if (st == ES_OK)
    st = es_gamma_compute(ws, c->sys.pair, c->sys.k, c->sys.geometry, c->sys.scale, err);
  const es_gamma_result *g = st == ES_OK ? es_gamma_workspace_result(ws) : NULL;
  if (g) {
    s->dGamma = g->dGamma;
    s->mean_Gamma = g->gre[0];
    s->dphi_star = g->dphi_star;
  }
  if (st == ES_OK && s->D_dphi > 0) {
    st = es_noise_stationary_compute(g, s->D_dphi, &s->st, err);
    if (st != ES_OK) es_err_context(err, isnan(c->D) ? "beat_cv" : "D");
  }
  if (st == ES_OK) st = es_noise_cv_at_R(g, s->zy2, lc->T0, c->target, &s->cv_half, err);
  if (st == ES_OK && c->method == ES_NOISE_LANGEVIN) {
    /* at the lock: the stationary density is centred there, so the
     * discarded first tenth covers the transient */
    es_noise_langevin_config lc_ = {.sys = c->sys, .D = s->D, .dt = c->dt, .tmax = c->tmax,
                                    .dphi0 = isnan(g->dphi_star) ? 0 : g->dphi_star,
                                    .seed = c->seed, .realisations = c->realisations,
                                    .nbins = c->nbins};
    st = es_noise_langevin_run(&lc_, lc, z, &s->lgv, err);
  }
  if (st == ES_OK && c->method == ES_NOISE_FREE)
    st = es_noise_free_run(lc, z, s->D, c->dt, c->tmax, c->seed, c->realisations, &s->free, err);
  if (st == ES_OK && s->D_dphi > 0) st = study_distance(c, ws, s, err);
  es_gamma_workspace_free(ws);
  return st == ES_OK ? ES_OK : es_err_chain(err, fn);
}

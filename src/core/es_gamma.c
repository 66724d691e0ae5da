#include "es_gamma.h"
#include "es_series.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_halfcomplex.h>
#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct es_gamma_workspace {
  int n, nm, p;          /* grid points, Fourier modes, Chebyshev degree */
  int ns;                /* samples of Γ used to bracket roots and extrema */
  double Omega0;
  double c, h;           /* X = c + h ξ maps [-1, 1] onto the cycle's range */
  double *x0, *zy;       /* the cycle: X0(ψ_j), Zy(ψ_j) */
  double *Are, *Aim;     /* spectra of Zy·T_a(ξ(X0)), (p+1) x nm */
  double *Bre, *Bim;     /* spectra of T_a(ξ(X0)) */
  double *Tn;            /* T_a(ξ_k) at the Chebyshev nodes, (p+1) x (p+1) */
  double *Xn;            /* X = c + h ξ_k at the nodes, p+1 */
  double *W;             /* weights of the 2-D Chebyshev transform, (p+1)² */
  double *M12;           /* scratch (p+1)²: M12 at the node pairs */
  /* with half-wave symmetry: the spectra of parity m0 = (a + par) & 1 only,
   * packed (entry t is harmonic m0 + 2t), so the correlations run over
   * contiguous arrays; npk[P] harmonics of parity P */
  int npk[2], pstride;   /* rows of pstride (even) entries, zero-padded */
  double *Apre, *Apim, *Bpre, *Bpim; /* (p+1) x (nm/2 + 1) */
  double *pore, *poim;   /* scratch, packed output of one parity */
  double *F, *D, *Cc, *Cg; /* scratch (p+1)² */
  double *sre, *sim;     /* scratch nm */
  double *buf;           /* scratch max(n, ns) for FFTs */
  gsl_fft_real_wavetable *rwt;
  gsl_fft_real_workspace *rws;
  gsl_fft_halfcomplex_wavetable *hwt;
  gsl_fft_real_workspace *hws;
  es_gamma_result res;
  /* Ω depends only on the medium, l and k: cached across configurations */
  int omega_valid;
  es_pair om_pair;       /* ... for these cells (es_compliance_same_cells) */
  double om_key[2];      /* ... and k, geometry */
  int cycle_has_self;    /* the cycle already includes the self-response */
  int halfwave;          /* X0(ψ+π) = -X0(ψ), Zy(ψ+π) = -Zy(ψ): half the spectra vanish */
  double *Mself;         /* M11 at the Chebyshev nodes, cached for one medium */
  double *roots, *slopes;/* scratch ns: roots of Γ and Γ' there */
  int mself_valid;
  es_pair ms_pair;       /* Mself's cells (es_compliance_same_cells) */
};


es_state es_gamma_classify(double dphi_star) {
  if (isnan(dphi_star)) return ES_STATE_INTERMEDIATE;
  double a = fabs(es_phase_wrap(dphi_star));
  if (a < 0.1) return ES_STATE_IN_PHASE;
  if (fabs(M_PI - a) < 0.1) return ES_STATE_ANTI_PHASE;
  return ES_STATE_INTERMEDIATE;
}

es_state es_gamma_classify_stable(const double *stable, int n, double dphi_star) {
  double ref = fabs(es_phase_wrap(dphi_star));
  for (int i = 0; i < n && !isnan(ref); i++)
    if (!(fabs(fabs(es_phase_wrap(stable[i])) - ref) < 0.1)) return ES_STATE_MULTISTABLE;
  return es_gamma_classify(dphi_star);
}

const char *es_gamma_state_name(es_state s) {
  switch (s) {
    case ES_STATE_IN_PHASE: return "in-phase";
    case ES_STATE_ANTI_PHASE: return "anti-phase";
    case ES_STATE_MULTISTABLE: return "multistable";
    default: return "intermediate";
  }
}

void es_gamma_workspace_free(es_gamma_workspace *ws) {
  if (!ws) return;
  free(ws->x0); free(ws->zy);
  free(ws->Are); free(ws->Aim); free(ws->Bre); free(ws->Bim);
  free(ws->Tn); free(ws->Xn); free(ws->W); free(ws->M12); free(ws->F);
  free(ws->Apre); free(ws->Apim); free(ws->Bpre); free(ws->Bpim); free(ws->pore); free(ws->poim); free(ws->D); free(ws->Cc); free(ws->Cg);
  free(ws->sre); free(ws->sim); free(ws->buf); free(ws->Mself);
  free(ws->roots); free(ws->slopes);
  if (ws->rwt) gsl_fft_real_wavetable_free(ws->rwt);
  if (ws->rws) gsl_fft_real_workspace_free(ws->rws);
  if (ws->hwt) gsl_fft_halfcomplex_wavetable_free(ws->hwt);
  if (ws->hws) gsl_fft_real_workspace_free(ws->hws);
  es_gamma_result *r = &ws->res;
  free(r->g1re); free(r->g1im); free(r->g2re); free(r->g2im); free(r->gre); free(r->gim);
  free(r->stable); free(r->unstable); free(r->slope_stable); free(r->slope_unstable);
  free(ws);
}

es_gamma_result *es_gamma_workspace_result(es_gamma_workspace *ws) { return &ws->res; }
int es_gamma_workspace_n(const es_gamma_workspace *ws) { return ws->n; }
int es_gamma_workspace_degree(const es_gamma_workspace *ws) { return ws->p; }

/* Forward DFT of n real samples, c_m = (1/n) Σ_j f_j e^{-imψ_j}, m = 0..nm-1,
 * so that f(x) = c_0 + Σ_{m>=1} 2 Re(c_m e^{imx}) except at the Nyquist mode
 * of even n, whose term is c_N cos(Nx): synthesis() halves it to fit the
 * uniform formula. Products of spectra need the unhalved values. */
static es_status spectrum(es_gamma_workspace *ws, const double *f, double *re, double *im,
                          es_err *err) {
  return es_series_spectrum(ws->n, ws->nm, f, ws->buf, ws->rwt, ws->rws, re, im, "es_gamma_spectrum", err);
}

static void synthesis(const es_gamma_workspace *ws, double *re) {
  if (ws->n % 2 == 0) re[ws->nm - 1] *= 0.5;
}

/* GCC's generic vector of two doubles (SSE2): element-wise IEEE operations,
 * each lane rounds exactly as the scalar code. */
typedef double es_v2d __attribute__((vector_size(16)));

es_status es_gamma_workspace_alloc(es_gamma_workspace **out, const es_limitcycle *lc,
                                   const es_prc *z, int cheb, es_err *err) {
  const char *fn = "es_gamma_workspace_alloc";
  *out = NULL;
  if (!lc || !z || lc->n != z->n || lc->n < 8)
    return es_err_set(err, ES_EINVAL, fn, "cycle and phase sensitivity must share a grid of >= 8 points");
  if (cheb < 1 || cheb > 64)
    return es_err_set(err, ES_EINVAL, fn, "cheb: Chebyshev degree %d must lie in [1, 64]", cheb);
  es_gamma_workspace *ws = calloc(1, sizeof *ws);
  if (!ws) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  int n = lc->n, p = cheb, q = p + 1, nm = n / 2 + 1;
  ws->n = n;
  ws->nm = nm;
  ws->p = p;
  /* 2n samples: four a period of the highest harmonic n/2 (the zero padding
   * needs ns >= n + 1); 4n gave the same states and ΔΓ to 2e-16 on the 1°
   * maps at 35 % more cost a cell */
  ws->ns = 2 * n;
  ws->Omega0 = 2 * M_PI / lc->T0;
  ws->cycle_has_self = lc->force != NULL;
  size_t qq = (size_t)q * (size_t)q, qm = (size_t)q * (size_t)nm;
  size_t nb = (size_t)(ws->ns > n ? ws->ns : n);
  ws->x0 = malloc(sizeof(double) * (size_t)n);
  ws->zy = malloc(sizeof(double) * (size_t)n);
  ws->Are = malloc(sizeof(double) * qm);
  ws->Aim = malloc(sizeof(double) * qm);
  ws->Bre = malloc(sizeof(double) * qm);
  ws->Bim = malloc(sizeof(double) * qm);
  ws->Tn = malloc(sizeof(double) * qq);
  ws->Xn = malloc(sizeof(double) * (size_t)q);
  ws->W = malloc(sizeof(double) * qq);
  ws->M12 = malloc(sizeof(double) * qq);
  size_t npk = (size_t)((nm / 2 + 2) & ~1);
  ws->pstride = (int)npk;
  ws->Apre = calloc((size_t)q * npk, sizeof(double));
  ws->Apim = calloc((size_t)q * npk, sizeof(double));
  ws->Bpre = calloc((size_t)q * npk, sizeof(double));
  ws->Bpim = calloc((size_t)q * npk, sizeof(double));
  ws->pore = malloc(sizeof(double) * 2 * npk);
  ws->poim = malloc(sizeof(double) * 2 * npk);
  ws->F = malloc(sizeof(double) * qq);
  ws->D = malloc(sizeof(double) * 2 * qq);
  ws->Cc = malloc(sizeof(double) * qq);
  ws->Cg = malloc(sizeof(double) * qq);
  ws->Mself = malloc(sizeof(double) * (size_t)q);
  ws->roots = malloc(sizeof(double) * (size_t)ws->ns);
  ws->slopes = malloc(sizeof(double) * (size_t)ws->ns);
  ws->sre = malloc(sizeof(double) * (size_t)nm);
  ws->sim = malloc(sizeof(double) * (size_t)nm);
  ws->buf = malloc(sizeof(double) * nb);
  ws->rwt = gsl_fft_real_wavetable_alloc((size_t)n);
  ws->rws = gsl_fft_real_workspace_alloc((size_t)n);
  ws->hwt = gsl_fft_halfcomplex_wavetable_alloc((size_t)ws->ns);
  ws->hws = gsl_fft_real_workspace_alloc((size_t)ws->ns);
  es_gamma_result *r = &ws->res;
  r->nmodes = nm;
  double **arrays[] = {&r->g1re, &r->g1im, &r->g2re, &r->g2im, &r->gre, &r->gim};
  int ok = ws->x0 && ws->zy && ws->Are && ws->Aim && ws->Bre && ws->Bim && ws->Tn && ws->F &&
           ws->Xn && ws->W && ws->M12 && ws->Apre && ws->Apim && ws->Bpre && ws->Bpim &&
           ws->pore && ws->poim &&
           ws->D && ws->Cc && ws->Cg && ws->Mself && ws->roots && ws->slopes && ws->sre && ws->sim && ws->buf && ws->rwt && ws->rws &&
           ws->hwt && ws->hws;
  for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++)
    ok = ok && (*arrays[i] = calloc((size_t)nm, sizeof(double)));
  ok = ok && (r->stable = calloc((size_t)ws->ns, sizeof(double))) &&
       (r->unstable = calloc((size_t)ws->ns, sizeof(double))) &&
       (r->slope_stable = calloc((size_t)ws->ns, sizeof(double))) &&
       (r->slope_unstable = calloc((size_t)ws->ns, sizeof(double)));
  if (!ok) {
    es_gamma_workspace_free(ws);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory for n = %d, degree %d", n, p);
  }
  double lo = lc->x[0], hi = lc->x[0];
  for (int j = 0; j < n; j++) {
    ws->x0[j] = lc->x[j];
    ws->zy[j] = z->Zy[j];
    if (!isfinite(lc->x[j]) || !isfinite(z->Zy[j])) {
      es_gamma_workspace_free(ws);
      return es_err_set(err, ES_EINVAL, fn, "cycle or phase sensitivity is not finite at node %d", j);
    }
    if (lc->x[j] < lo) lo = lc->x[j];
    if (lc->x[j] > hi) hi = lc->x[j];
  }
  /* the continuous cycle reaches ±x_max; a small margin keeps every grid
   * value strictly inside the interpolation interval */
  if (lc->x_max > hi) hi = lc->x_max;
  if (-lc->x_max < lo) lo = -lc->x_max;
  ws->c = 0.5 * (hi + lo);
  ws->h = 0.5 * (hi - lo) * (1 + 1e-12);
  /* The Rayleigh cycle is half-wave symmetric. Then, with c = 0, T_a(ξ(X0))
   * has only harmonics of the parity of a, Zy T_a those of a + 1, and the
   * correlations need only matching parities: a quarter of the products. */
  if (n % 2 == 0) {
    double ex = 0, ez = 0, zmax = 0;
    for (int j = 0; j < n / 2; j++) {
      ex = fmax(ex, fabs(ws->x0[j] + ws->x0[j + n / 2]));
      ez = fmax(ez, fabs(ws->zy[j] + ws->zy[j + n / 2]));
      zmax = fmax(zmax, fabs(ws->zy[j]));
    }
    ws->halfwave = ex <= 1e-12 * lc->x_max && ez <= 1e-12 * zmax && lo == -hi;
    if (ws->halfwave) ws->c = 0;
  }
  if (!(ws->h > 0)) {
    es_gamma_workspace_free(ws);
    return es_err_set(err, ES_EINVAL, fn, "degenerate cycle (zero amplitude)");
  }
  for (int k = 0; k < q; k++) {
    double xi = cos(M_PI * (k + 0.5) / q);
    double T[65];
    es_series_chebyshev(p, xi, T);
    for (int a = 0; a < q; a++) ws->Tn[a * q + k] = T[a];
  }
  for (int k = 0; k < q; k++) ws->Xn[k] = ws->c + ws->h * ws->Tn[q + k];
  for (int a = 0; a < q; a++)
    for (int bb = 0; bb < q; bb++)
      ws->W[a * q + bb] = (2.0 / q) * (2.0 / q) * (a == 0 ? 0.5 : 1.0) * (bb == 0 ? 0.5 : 1.0);
  /* spectra of the cycle-only functions */
  double *fa = malloc(sizeof(double) * (size_t)n * 2 * (size_t)q);
  if (!fa) {
    es_gamma_workspace_free(ws);
    return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  }
  double *fb = fa + (size_t)n * (size_t)q;
  for (int j = 0; j < n; j++) {
    double T[65];
    es_series_chebyshev(p, (ws->x0[j] - ws->c) / ws->h, T);
    for (int a = 0; a < q; a++) {
      fa[(size_t)a * n + j] = ws->zy[j] * T[a];
      fb[(size_t)a * n + j] = T[a];
    }
  }
  es_status s = ES_OK;
  for (int a = 0; a < q && s == ES_OK; a++) {
    s = spectrum(ws, fa + (size_t)a * n, ws->Are + (size_t)a * nm, ws->Aim + (size_t)a * nm, err);
    if (s == ES_OK)
      s = spectrum(ws, fb + (size_t)a * n, ws->Bre + (size_t)a * nm, ws->Bim + (size_t)a * nm, err);
  }
  free(fa);
  if (s != ES_OK) {
    es_gamma_workspace_free(ws);
    return es_err_chain(err, fn);
  }
  /* packed spectra: Zy·T_a has harmonics of parity a + 1, T_a of parity a */
  for (int P = 0; P < 2; P++) ws->npk[P] = P < nm ? (nm - 1 - P) / 2 + 1 : 0;
  for (int a = 0; a < q; a++) {
    int pa = (a + 1) & 1, pb = a & 1;
    for (int t = 0; t < ws->npk[pa]; t++) {
      ws->Apre[(size_t)a * npk + t] = ws->Are[(size_t)a * nm + pa + 2 * t];
      ws->Apim[(size_t)a * npk + t] = ws->Aim[(size_t)a * nm + pa + 2 * t];
    }
    for (int t = 0; t < ws->npk[pb]; t++) {
      ws->Bpre[(size_t)a * npk + t] = ws->Bre[(size_t)a * nm + pb + 2 * t];
      ws->Bpim[(size_t)a * npk + t] = ws->Bim[(size_t)a * nm + pb + 2 * t];
    }
  }
  *out = ws;
  return ES_OK;
}

/* Interaction coefficient (M⁻¹)12 = -M12/det at extensions (X1, X2). */
static es_status interaction_coefficient(const es_pair *g, double X1, double X2, double *m,
                                         es_err *err) {
  double M11 = es_compliance_self(g, X1), M22 = es_compliance_self(g, X2);
  double M12 = es_compliance_cross(g, X1, X2);
  double det = M11 * M22 - M12 * M12;
  if (!(det > 0) || !isfinite(det))
    return es_err_set(err, ES_EINVAL, "es_gamma_interaction",
                      "compliance matrix is singular or indefinite at X = (%g, %g): det = %g "
                      "(cells too close?)",
                      X1, X2, det);
  *m = -M12 / det;
  return ES_OK;
}

/* Ω = Ω0 + ⟨Zy (-X0/(M11(X0) k))⟩: the single-cell self-response. */
static es_status self_frequency(es_gamma_workspace *ws, const es_pair *g, double k,
                                es_geometry geometry, es_err *err) {
  double key[2] = {k, (double)geometry};
  if (ws->omega_valid && es_compliance_same_cells(&ws->om_pair, g) &&
      !memcmp(key, ws->om_key, sizeof key))
    return ES_OK;
  if (ws->cycle_has_self) {
    ws->res.Omega = ws->Omega0;
    return ES_OK;
  }
  double sum = 0, Mfrozen = es_compliance_self(g, 0.0);
  for (int j = 0; j < ws->n; j++) {
    double M11 = geometry == ES_GEOMETRY_FROZEN ? Mfrozen : es_compliance_self(g, ws->x0[j]);
    if (!(M11 > 0))
      return es_err_set(err, ES_EINVAL, "es_gamma_self_frequency",
                        "self-compliance %g is not positive at X = %g", M11, ws->x0[j]);
    sum += ws->zy[j] * (-ws->x0[j] / (M11 * k));
  }
  ws->res.Omega = ws->Omega0 + sum / ws->n;
  ws->om_pair = *g;
  memcpy(ws->om_key, key, sizeof key);
  ws->omega_valid = 1;
  return ES_OK;
}

/* series_eval at two points at once, each lane with exactly the scalar
 * operations: the two rotation recurrences are independent chains, so
 * together they take about the time of one. */
static void series_eval2(const double *re, const double *im, int nm, const double x[2],
                         double v[2], double d1[2], double d2[2]) {
  double s0a = re[0], s1a = 0, s2a = 0, s0b = re[0], s1b = 0, s2b = 0;
  double cra = cos(x[0]), cia = sin(x[0]), era = 1, eia = 0;
  double crb = cos(x[1]), cib = sin(x[1]), erb = 1, eib = 0;
  for (int m = 1; m < nm; m++) {
    double ta = era * cra - eia * cia, tb = erb * crb - eib * cib;
    eia = era * cia + eia * cra;
    eib = erb * cib + eib * crb;
    era = ta;
    erb = tb;
    double rpa = re[m] * era - im[m] * eia, rpb = re[m] * erb - im[m] * eib;
    double ipa = re[m] * eia + im[m] * era, ipb = re[m] * eib + im[m] * erb;
    s0a += 2 * rpa;
    s0b += 2 * rpb;
    s1a += -2 * m * ipa;
    s1b += -2 * m * ipb;
    s2a += -2.0 * m * m * rpa;
    s2b += -2.0 * m * m * rpb;
  }
  v[0] = s0a, v[1] = s0b;
  d1[0] = s1a, d1[1] = s1b;
  d2[0] = s2a, d2[1] = s2b;
}

double es_gamma_eval(const es_gamma_result *r, int which, double dphi, double *deriv) {
  const double *re = which == 1 ? r->g1re : which == 2 ? r->g2re : r->gre;
  const double *im = which == 1 ? r->g1im : which == 2 ? r->g2im : r->gim;
  double v;
  es_series_eval(re, im, r->nmodes, dphi, &v, deriv, NULL);
  return v;
}

/* Modes of Γ that matter: coefficients below 1e-18 of the largest add
 * nothing a double can hold, and the spectra of the smooth cycle fall to
 * that level well before n/2. */
static int active_modes(const es_gamma_result *r) {
  double big = 0;
  for (int m = 0; m < r->nmodes; m++) big = fmax(big, fabs(r->gre[m]) + fabs(r->gim[m]));
  int last = r->nmodes;
  while (last > 1 && fabs(r->gre[last - 1]) + fabs(r->gim[last - 1]) <= 1e-18 * big) last--;
  return last;
}

/* Root of Γ in [a, b] by Newton iteration safeguarded by bisection (Γ' comes
 * with Γ from the same series sum). The bracket came from FFT samples; the
 * series, rounded differently, may put a root lying on a node (e.g. exactly
 * at π) just outside it: then the endpoint nearer to zero is the root. */
static double polish_root(const es_gamma_result *r, int nm, double a, double b, double *slope) {
  double ab[2] = {a, b}, f2[2], g2[2], h2[2];
  series_eval2(r->gre, r->gim, nm, ab, f2, g2, h2);
  double fa = f2[0], fb = f2[1], da = g2[0], db = g2[1];
  if (fa == 0 || ((fa > 0) == (fb > 0) && fabs(fa) <= fabs(fb))) {
    *slope = da;
    return a;
  }
  if (fb == 0 || (fa > 0) == (fb > 0)) {
    *slope = db;
    return b;
  }
  double x = a - fa * (b - a) / (fb - fa), fx, dx = 0; /* secant start */
  for (int it = 0; it < 60; it++) {
    es_series_eval(r->gre, r->gim, nm, x, &fx, &dx, NULL);
    if (fx == 0) break;
    if ((fx > 0) == (fa > 0)) a = x, fa = fx;
    else b = x;
    double xn = dx != 0 ? x - fx / dx : 0.5 * (a + b);
    if (!(xn > a && xn < b)) xn = 0.5 * (a + b); /* Newton left the bracket */
    double step = fabs(xn - x);
    x = xn;
    if (step <= 2e-16 * (1 + fabs(x)) || b - a <= 4e-16 * (1 + fabs(x))) break;
  }
  es_series_eval(r->gre, r->gim, nm, x, &fx, &dx, NULL);
  *slope = dx;
  return x;
}

/* Newton on Γ' = 0 from a sampled extremum; keeps the sample if it fails.
 * The maximum and the minimum are polished side by side (polish_extrema),
 * each lane exactly as polish_extremum would. */
static void polish_extrema(const es_gamma_result *r, int nm, const double x0[2], double h,
                           const double v0[2], double out[2]) {
  double x[2] = {x0[0], x0[1]}, v[2], d1[2], d2[2];
  int run[2] = {1, 1}, far[2] = {0, 0};
  for (int it = 0; it < 20 && (run[0] || run[1]); it++) {
    if (run[0] && run[1]) series_eval2(r->gre, r->gim, nm, x, v, d1, d2);
    else {
      int l = run[0] ? 0 : 1;
      es_series_eval(r->gre, r->gim, nm, x[l], &v[l], &d1[l], &d2[l]);
    }
    for (int l = 0; l < 2; l++) {
      if (!run[l]) continue;
      if (d2[l] == 0) {
        run[l] = 0;
        continue;
      }
      double step = d1[l] / d2[l];
      x[l] -= step;
      if (fabs(x[l] - x0[l]) > h) far[l] = 1, run[l] = 0;
      else if (fabs(step) < 1e-15) run[l] = 0;
    }
  }
  if (!far[0] && !far[1]) series_eval2(r->gre, r->gim, nm, x, v, d1, d2);
  else
    for (int l = 0; l < 2; l++)
      if (!far[l]) es_series_eval(r->gre, r->gim, nm, x[l], &v[l], NULL, NULL);
  for (int l = 0; l < 2; l++) out[l] = far[l] ? v0[l] : v[l];
}

/* Samples Γ, finds each root once (half-open sign tests on the circle),
 * polishes it on the series, and classifies the state. */
es_status es_gamma_analyse(es_gamma_workspace *ws, es_err *err) {
  es_gamma_result *r = &ws->res;
  int nm = ws->nm, ns = ws->ns;
  for (int m = 0; m < nm; m++) {
    r->gre[m] = r->g2re[m] - r->g1re[m];
    r->gim[m] = r->g2im[m] - r->g1im[m];
  }
  /* samples at x_i = -π + 2πi/ns by a zero-padded inverse FFT: GSL's
   * backward transform of the halfcomplex array z gives
   * Σ_k z_k e^{2πiki/ns} with z_{-k} = conj z_k, so z_k = (-1)^k c_k. */
  double *b = ws->buf;
  /* entries 0..2nm-2 are set below; the rest is the zero padding */
  memset(b + 2 * nm - 1, 0, sizeof(double) * (size_t)(ns - 2 * nm + 1));
  b[0] = r->gre[0];
  for (int m = 1; m < nm; m++) {
    double sg = (m & 1) ? -1.0 : 1.0;
    b[2 * m - 1] = sg * r->gre[m];
    b[2 * m] = sg * r->gim[m];
  }
  int st = gsl_fft_halfcomplex_backward(b, 1, (size_t)ns, ws->hwt, ws->hws);
  if (st) return es_err_gsl(err, st, "es_gamma_analyse", "inverse FFT");
  double h = 2 * M_PI / ns;
  /* the first index of the largest (smallest) sample, as a running strict
   * comparison finds it: the extreme value from four independent partial
   * scans (no chain of dependent compares), then its first occurrence */
  int imax = 0, imin = 0;
  double mx[4] = {b[0], b[0], b[0], b[0]}, mn[4] = {b[0], b[0], b[0], b[0]};
  int i4 = 1;
  for (; i4 + 3 < ns; i4 += 4)
    for (int t = 0; t < 4; t++) {
      double v = b[i4 + t];
      mx[t] = v > mx[t] ? v : mx[t];
      mn[t] = v < mn[t] ? v : mn[t];
    }
  for (; i4 < ns; i4++) {
    mx[0] = b[i4] > mx[0] ? b[i4] : mx[0];
    mn[0] = b[i4] < mn[0] ? b[i4] : mn[0];
  }
  double bmax = mx[0], bmin = mn[0];
  for (int t = 1; t < 4; t++) {
    bmax = mx[t] > bmax ? mx[t] : bmax;
    bmin = mn[t] < bmin ? mn[t] : bmin;
  }
  while (imax < ns && !(b[imax] == bmax)) imax++;
  while (imin < ns && !(b[imin] == bmin)) imin++;
  if (imax == ns) imax = 0; /* b[0] is NaN: the strict scan never moves */
  if (imin == ns) imin = 0;
  int na = active_modes(r);
  double ex0[2] = {-M_PI + imax * h, -M_PI + imin * h}, ev0[2] = {b[imax], b[imin]}, ev[2];
  polish_extrema(r, na, ex0, h, ev0, ev);
  r->Gamma_max = ev[0];
  r->Gamma_min = ev[1];
  if (r->Gamma_max < b[imax]) r->Gamma_max = b[imax];
  if (r->Gamma_min > b[imin]) r->Gamma_min = b[imin];
  r->dGamma = r->Gamma_max - r->Gamma_min;
  r->nstable = r->nunstable = 0;
  r->dphi_star = NAN;
  /* Γ = Γ2 - Γ1 can cancel to rounding (e.g. an exactly symmetric pair);
   * its roots then mean nothing: report no coupling instead */
  double size = 0;
  for (int m = 0; m < nm; m++)
    size += fabs(r->g1re[m]) + fabs(r->g1im[m]) + fabs(r->g2re[m]) + fabs(r->g2im[m]);
  if (!(r->dGamma > 1e-13 * size)) {
    r->state = ES_STATE_INTERMEDIATE;
    return ES_OK;
  }
  int nroot = 0;
  double *all = ws->roots, *slope = ws->slopes;
  for (int i = 0; i < ns; i++) {
    double a = b[i], c = i + 1 < ns ? b[i + 1] : b[0];
    /* non-short-circuit: one well-predicted branch a sample */
    if (!((a == 0) | ((a < 0) & (c > 0)) | ((a > 0) & (c < 0)))) continue;
    double xa = -M_PI + i * h, x, d;
    if (a == 0) es_series_eval(r->gre, r->gim, na, x = xa, &c, &d, NULL);
    else x = polish_root(r, na, xa, xa + h, &d);
    x = es_phase_wrap(x);
    /* a root at the seam is π: -π + rounding must not stand for it */
    if (x < -M_PI + 16 * 2.2e-16 * M_PI) x = M_PI;
    all[nroot] = x;
    slope[nroot++] = d;
  }
  /* sort ascending on (-π, π] (only the root at the seam can be out of order) */
  for (int i = 1; i < nroot; i++)
    for (int j = i; j > 0 && all[j] < all[j - 1]; j--) {
      double t = all[j]; all[j] = all[j - 1]; all[j - 1] = t;
      t = slope[j]; slope[j] = slope[j - 1]; slope[j - 1] = t;
    }
  for (int i = 0; i < nroot; i++) {
    if (slope[i] < 0) {
      r->stable[r->nstable] = all[i];
      r->slope_stable[r->nstable++] = slope[i];
    } else {
      r->unstable[r->nunstable] = all[i];
      r->slope_unstable[r->nunstable++] = slope[i];
    }
  }
  /* widest basin: arc between the unstable roots on either side */
  double best = -1;
  for (int i = 0; i < nroot; i++) {
    if (!(slope[i] < 0)) continue;
    double left = 2 * M_PI, right = 2 * M_PI;
    for (int j = 0; j < nroot; j++) {
      if (slope[j] < 0) continue;
      double dr = fmod(all[j] - all[i] + 4 * M_PI, 2 * M_PI);
      double dl = fmod(all[i] - all[j] + 4 * M_PI, 2 * M_PI);
      if (dr < right) right = dr;
      if (dl < left) left = dl;
    }
    double basin = left + right;
    if (basin > best + 1e-12) {
      best = basin;
      r->dphi_star = all[i];
    }
  }
  r->state = es_gamma_classify_stable(r->stable, r->nstable, r->dphi_star);
  return ES_OK;
}

/* Γ̂1_m = -(s/k) Σ_ab C_ab conj(Â_a,m) B̂_b,m ;  Γ̂2_m = -(s/k) Σ_ab G_ab conj(B̂_a,m) Â_b,m */
/* Γ̂_m = factor Σ_ab C_ab conj(L̂_a,m) R̂_b,m. With half-wave symmetry L_a has
 * harmonics of parity (a + lpar) only and R_b of parity (b + rpar). */
static void correlate(es_gamma_workspace *ws, int q, const double *C, const double *Lre,
                      const double *Lim, int lpar, const double *Rre, const double *Rim,
                      int rpar, double factor, double *outre, double *outim) {
  int nm = ws->nm, sym = ws->halfwave;
  for (int m = 0; m < nm; m++) outre[m] = outim[m] = 0;
  for (int a = 0; a < q; a++) {
    int par = (a + lpar) & 1, m0 = sym ? par : 0, dm = sym ? 2 : 1;
    double *sre = ws->sre, *sim = ws->sim;
    for (int m = m0; m < nm; m += dm) sre[m] = sim[m] = 0;
    for (int bb = 0; bb < q; bb++) {
      if (sym && ((bb + rpar) & 1) != par) continue;
      double cab = C[a * q + bb];
      if (cab == 0) continue;
      const double *rr = Rre + (size_t)bb * nm, *ri = Rim + (size_t)bb * nm;
      for (int m = m0; m < nm; m += dm) {
        sre[m] += cab * rr[m];
        sim[m] += cab * ri[m];
      }
    }
    const double *lr = Lre + (size_t)a * nm, *li = Lim + (size_t)a * nm;
    for (int m = m0; m < nm; m += dm) {
      outre[m] += lr[m] * sre[m] + li[m] * sim[m];
      outim[m] += lr[m] * sim[m] - li[m] * sre[m];
    }
  }
  for (int m = 0; m < nm; m++) {
    outre[m] *= factor;
    outim[m] *= factor;
  }
}

/* correlate() on the packed spectra (half-wave symmetry): the same sums in
 * the same order, over contiguous arrays the compiler vectorises. */
static void correlate_packed(es_gamma_workspace *ws, int q, const double *C, const double *Lre,
                             const double *Lim, int lpar, const double *Rre, const double *Rim,
                             int rpar, double factor, double *outre, double *outim) {
  int st = ws->pstride;
  double *pr[2] = {ws->pore, ws->pore + st}, *pi[2] = {ws->poim, ws->poim + st};
  for (int P = 0; P < 2; P++)
    for (int t = 0; t < st; t++) pr[P][t] = pi[P][t] = 0;
  for (int a = 0; a < q; a++) {
    int par = (a + lpar) & 1, np = ws->npk[par], nb = 0;
    double cb[65];
    const double *rr[65], *ri[65];
    for (int bb = 0; bb < q; bb++) {
      if (((bb + rpar) & 1) != par) continue;
      double cab = C[a * q + bb];
      if (cab == 0) continue;
      cb[nb] = cab;
      rr[nb] = Rre + (size_t)bb * st;
      ri[nb++] = Rim + (size_t)bb * st;
    }
    const double *restrict lr = Lre + (size_t)a * st, *restrict li = Lim + (size_t)a * st;
    double *restrict orr = pr[par], *restrict oi = pi[par];
    /* Σ_b C_ab R_b,t accumulated in registers, b ascending from 0 as in
     * correlate() */
    for (int t = 0; t < np; t += 2) { /* two harmonics a step (rows padded to even) */
      es_v2d sr = {0, 0}, si = {0, 0};
      for (int k = 0; k < nb; k++) {
        es_v2d c = {cb[k], cb[k]}, vr, vi;
        memcpy(&vr, rr[k] + t, sizeof vr);
        memcpy(&vi, ri[k] + t, sizeof vi);
        sr += c * vr;
        si += c * vi;
      }
      es_v2d l_r, l_i, o_r, o_i;
      memcpy(&l_r, lr + t, sizeof l_r);
      memcpy(&l_i, li + t, sizeof l_i);
      memcpy(&o_r, orr + t, sizeof o_r);
      memcpy(&o_i, oi + t, sizeof o_i);
      o_r += l_r * sr + l_i * si;
      o_i += l_r * si - l_i * sr;
      memcpy(orr + t, &o_r, sizeof o_r);
      memcpy(oi + t, &o_i, sizeof o_i);
    }
  }
  for (int P = 0; P < 2; P++)
    for (int t = 0; t < ws->npk[P]; t++) {
      outre[P + 2 * t] = pr[P][t] * factor;
      outim[P + 2 * t] = pi[P][t] * factor;
    }
}

static es_status full_coefficient(void *ctx, double X1, double X2, double *m, es_err *err) {
  return interaction_coefficient(ctx, X1, X2, m, err);
}

es_status es_gamma_compute(es_gamma_workspace *ws, const es_pair *g, double k,
                           es_geometry geometry, double scale, es_err *err) {
  return es_gamma_compute_custom(ws, g, full_coefficient, (void *)g, k, geometry, scale, err);
}

es_status es_gamma_compute_custom(es_gamma_workspace *ws, const es_pair *g,
                                  es_gamma_coefficient_fn coef, void *ctx, double k,
                                  es_geometry geometry, double scale, es_err *err) {
  const char *fn = "es_gamma_compute";
  if (!(k > 0)) return es_err_set(err, ES_EINVAL, fn, "stiffness k = %g must be positive", k);
  int p = ws->p, q = p + 1;
  es_status s = self_frequency(ws, g, k, geometry, err);
  if (s != ES_OK) return es_err_chain(err, fn);
  for (int i = 0; i < q * q; i++) ws->Cc[i] = ws->Cg[i] = 0;
  if (geometry == ES_GEOMETRY_FROZEN) {
    /* m is constant: c = m X2 and g = m X1 are exactly of degree one */
    double m;
    if ((s = coef(ctx, 0, 0, &m, err)) != ES_OK) return es_err_chain(err, fn);
    ws->Cc[0] = m * ws->c;
    ws->Cc[1] = m * ws->h;       /* T_0(ξ1) T_1(ξ2) */
    ws->Cg[0] = m * ws->c;
    ws->Cg[1 * q] = m * ws->h;   /* T_1(ξ1) T_0(ξ2) */
  } else if (coef == full_coefficient) {
    /* the full model: M11 at the nodes depends on the medium only */
    if (!ws->mself_valid || !es_compliance_same_cells(&ws->ms_pair, g)) {
      for (int i = 0; i < q; i++) ws->Mself[i] = es_compliance_self(g, ws->c + ws->h * ws->Tn[q + i]);
      ws->ms_pair = *g;
      ws->mself_valid = 1;
    }
    es_compliance_cross_grid(g, q, ws->Xn, q, ws->Xn, ws->M12);
    for (int i = 0; i < q; i++)
      for (int j = 0; j < q; j++) {
        double X1 = ws->Xn[i], X2 = ws->Xn[j];
        double M12 = ws->M12[i * q + j];
        double det = ws->Mself[i] * ws->Mself[j] - M12 * M12;
        if (!(det > 0) || !isfinite(det))
          return es_err_set(err, ES_EINVAL, fn,
                            "compliance matrix is singular or indefinite at X = (%g, %g): "
                            "det = %g (cells too close?)", X1, X2, det);
        ws->F[i * q + j] = -M12 / det;
      }
  } else {
    for (int i = 0; i < q; i++) {
      double X1 = ws->c + ws->h * ws->Tn[1 * q + i];
      for (int j = 0; j < q; j++) {
        double X2 = ws->c + ws->h * ws->Tn[1 * q + j];
        double m;
        if ((s = coef(ctx, X1, X2, &m, err)) != ES_OK) return es_err_chain(err, fn);
        ws->F[i * q + j] = m;
      }
    }
  }
  if (geometry != ES_GEOMETRY_FROZEN) {
    /* 2-D Chebyshev transform of c = m X2 and g = m X1 at the nodes; the
     * sums run in the order of the plain triple loop (i, then j), written
     * so that the innermost loop is contiguous */
    const double *restrict Tn = ws->Tn, *restrict F = ws->F, *restrict Xn = ws->Xn;
    double *restrict D0 = ws->D, *restrict D1 = ws->D + q * q;
    /* both passes share the products T_a(ξ_i) m_ij */
    for (int a = 0; a < q; a++)
      for (int j = 0; j < q; j++) {
        double s0 = 0, s1 = 0;
        for (int i = 0; i < q; i++) {
          double tf = Tn[a * q + i] * F[i * q + j];
          s0 += tf * Xn[j];
          s1 += tf * Xn[i];
        }
        D0[a * q + j] = s0;
        D1[a * q + j] = s1;
      }
    for (int pass = 0; pass < 2; pass++) {
      double *restrict C = pass == 0 ? ws->Cc : ws->Cg;
      const double *restrict D = pass == 0 ? D0 : D1;
      for (int a = 0; a < q; a++)
        for (int bb = 0; bb < q; bb++) {
          double sum = 0;
          for (int j = 0; j < q; j++) sum += D[a * q + j] * Tn[bb * q + j];
          C[a * q + bb] = ws->W[a * q + bb] * sum;
        }
    }
  }
  es_gamma_result *r = &ws->res;
  double factor = -scale / k;
  if (ws->halfwave) {
    correlate_packed(ws, q, ws->Cc, ws->Apre, ws->Apim, 1, ws->Bpre, ws->Bpim, 0, factor,
                     r->g1re, r->g1im);
    correlate_packed(ws, q, ws->Cg, ws->Bpre, ws->Bpim, 0, ws->Apre, ws->Apim, 1, factor,
                     r->g2re, r->g2im);
  } else {
    correlate(ws, q, ws->Cc, ws->Are, ws->Aim, 1, ws->Bre, ws->Bim, 0, factor, r->g1re, r->g1im);
    correlate(ws, q, ws->Cg, ws->Bre, ws->Bim, 0, ws->Are, ws->Aim, 1, factor, r->g2re, r->g2im);
  }
  synthesis(ws, r->g1re);
  synthesis(ws, r->g2re);
  if ((s = es_gamma_analyse(ws, err)) != ES_OK) return es_err_chain(err, fn);
  return ES_OK;
}

es_status es_gamma_compute_nodal(es_gamma_workspace *ws, const es_pair *g, double k,
                                 es_geometry geometry, double scale, es_err *err) {
  const char *fn = "es_gamma_compute_nodal";
  if (!(k > 0)) return es_err_set(err, ES_EINVAL, fn, "stiffness k = %g must be positive", k);
  int n = ws->n;
  es_status s = self_frequency(ws, g, k, geometry, err);
  if (s != ES_OK) return es_err_chain(err, fn);
  double *g1 = calloc((size_t)n * 2, sizeof(double));
  if (!g1) return es_err_set(err, ES_ENOMEM, fn, "out of memory");
  double *g2 = g1 + n, mfrozen = 0;
  if (geometry == ES_GEOMETRY_FROZEN &&
      (s = interaction_coefficient(g, 0, 0, &mfrozen, err)) != ES_OK) {
    free(g1);
    return es_err_chain(err, fn);
  }
  for (int i = 0; i < n && s == ES_OK; i++)
    for (int j = 0; j < n; j++) {
      int ij = (i + j) % n; /* ψ_i + Δφ_j */
      double m = mfrozen;
      if (geometry != ES_GEOMETRY_FROZEN &&
          (s = interaction_coefficient(g, ws->x0[i], ws->x0[ij], &m, err)) != ES_OK)
        break;
      g1[j] += ws->zy[i] * m * ws->x0[ij];
      g2[j] += ws->zy[ij] * m * ws->x0[i];
    }
  if (s != ES_OK) {
    free(g1);
    return es_err_chain(err, fn);
  }
  for (int j = 0; j < n; j++) {
    g1[j] *= -scale / (k * n);
    g2[j] *= -scale / (k * n);
  }
  es_gamma_result *r = &ws->res;
  s = spectrum(ws, g1, r->g1re, r->g1im, err);
  if (s == ES_OK) s = spectrum(ws, g2, r->g2re, r->g2im, err);
  free(g1);
  synthesis(ws, r->g1re);
  synthesis(ws, r->g2re);
  if (s == ES_OK) s = es_gamma_analyse(ws, err);
  return s == ES_OK ? ES_OK : es_err_chain(err, fn);
}

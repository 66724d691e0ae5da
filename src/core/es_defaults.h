/* es_defaults: the paper's values (Tomiie & Uchida 2026, "Results" and
 * "Methods"), stated once, and the numerical defaults of the stages. The
 * parameter list of the I/O layer makes its defaults from them, the
 * examples and tests use them. Plain decimal literals: the table reads each
 * as the text a user would give (ES_DEFAULTS_TEXT), so a default means what
 * the same option on the command line would. */
#ifndef ES_DEFAULTS_H
#define ES_DEFAULTS_H

/* ---- the paper's ---- */
#define ES_PAPER_L 20         /* resting cell length l_cell [µm] */
#define ES_PAPER_SIGMA 5      /* Gaussian width of each pole σ_cell [µm] */
#define ES_PAPER_E 1          /* Young's modulus of the substrate [kPa] */
#define ES_PAPER_NU 0.49      /* Poisson ratio */
#define ES_PAPER_MU 1         /* Rayleigh nonlinearity */
#define ES_PAPER_KPRIME 1     /* k' = k/(2πσ²) [nN/µm³] */
#define ES_PAPER_D 40         /* centre distance [µm]: 2 l_cell, scenes A and C */
#define ES_PAPER_THETA_DEG 90 /* orientation [degrees]: perpendicular, scene A */
#define ES_PAPER_DT 0.1       /* RK4 time step of the direct simulations [1/ω] */

/* ---- the numerics the stages default to (ours, not the paper's) ---- */
#define ES_DEFAULT_N 128        /* phase grid points (the estimate starts here) */
#define ES_DEFAULT_CHEB 8       /* Chebyshev degree in X for the dynamic geometry */
#define ES_DEFAULT_FAR_SWITCH 8 /* d/l beyond which M12 takes the far-field path */
#define ES_DEFAULT_RTOL 1e-12   /* relative tolerance of adaptive integrators */
#define ES_DEFAULT_ACCURACY 1e-8 /* relative error asked of dGamma and the roots */

/* A value above as the text of an option ("20", "0.49"). */
#define ES_DEFAULTS_TEXT(v) ES_DEFAULTS_TEXT_(v)
#define ES_DEFAULTS_TEXT_(v) #v

#endif

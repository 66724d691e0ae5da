/* es_params: the one parameter struct of elastosync, its defaults (the
 * paper's), the `key = value` parameter file and the --long-options.
 * Units: lengths in µm, forces in nN, E in kPa = nN/µm², time in 1/ω. */
#ifndef ES_PARAMS_H
#define ES_PARAMS_H

#include <stdio.h>

#include "es_compliance.h"
#include "es_error.h"
#include "es_gamma.h"

#define ES_PATH_LEN 1024
#define ES_NAME_LEN 32
/* Largest length (--l, --d, --d-max, --at), in units of sigma, whose
 * results keep double precision (see es_params_validate). */
#define ES_PARAMS_FAR_LIMIT 1e50
/* Room for the level of every key (es_params.c checks it). */
#define ES_PARAMS_MAX_KEYS 64
/* --params may be given this often (files read in order; a key may appear
 * in only one of them). */
#define ES_PARAMS_MAX_FILES 4

typedef struct {
  /* physical */
  double l;              /* resting cell length l_cell [µm] */
  double sigma;          /* Gaussian pole width σ_cell [µm] */
  double E;              /* Young's modulus [kPa] */
  double nu;             /* Poisson ratio, (-1, 0.5] */
  double mu;             /* Rayleigh nonlinearity, > 0 */
  double kprime;         /* k' = k/(2πσ²) [nN/µm³] */
  double d;              /* centre-to-centre distance [µm] */
  double d_over_l;       /* alternative to d; NAN unless given */
  double theta1, theta2; /* orientations [rad] */
  double x1, x2;         /* extensions used by `compliance` [µm] */
  es_geometry geometry;  /* dynamic (poles move with X) or frozen */
  double coupling_scale; /* multiplies the interaction force (studies) */
  double pole_span;      /* poles at ±p(l+X)/2 (1: the paper's equation) */
  char scene;            /* 'A', 'B', 'C' or 0 */
  /* numerical */
  int n;                 /* phase grid points */
  int cheb;              /* Chebyshev degree in X for the dynamic geometry */
  double far_switch;     /* d/l beyond which M12 uses the far-field path */
  double rtol;           /* relative tolerance of adaptive integrators */
  double dt;             /* RK4 time step [1/ω] */
  double tmax;           /* DNS duration [1/ω] */
  double dphi0;          /* DNS initial phase difference [rad] */
  char method[ES_NAME_LEN]; /* stage-specific method name */
  int method_index;         /* its position in the stage's methods list (0: the first) */
  char compliance[ES_NAME_LEN]; /* exact or chebyshev (bin/dns) */
  char model[ES_NAME_LEN];  /* "" (as geometry), auto, far-field, frozen, dynamic */
  double tolerance;         /* declared relative error of the auto tier */
  char cycle[ES_NAME_LEN];  /* "bare" or "self": cycle the phase reduction uses */
  int n_theta1, n_theta2;   /* state-map grid */
  double d_min, d_max;      /* decay range [µm] */
  int n_d;                  /* decay points */
  double mu_min, mu_max;    /* μ sweep range (energymu) */
  int n_mu;                 /* μ sweep points */
  double at_x, at_y;        /* greens --at point [µm] */
  double noise_D;           /* noise intensity on each velocity equation [1/omega]; NAN unless given */
  double beat_cv;           /* free cell's beat-interval CV (instead of noise_D); NAN unless given */
  int realisations;         /* Langevin realisations */
  int seed;                 /* Langevin random seed */
  int have_at;
  int quad_check;           /* greens -o: check the table against quadrature */
  /* files and behaviour */
  char input[ES_PATH_LEN];
  char output[ES_PATH_LEN];
  char params_file[ES_PATH_LEN]; /* the first --params file */
  char params_more[ES_PARAMS_MAX_FILES - 1][ES_PATH_LEN]; /* further ones, in order */
  int quiet;
  /* resolution */
  double accuracy;          /* requested relative error of dGamma and the roots */
  int strict;               /* an explicit -n/--cheb too coarse for accuracy is an error */
  /* where each key's value came from (es_params_given), by key index */
  signed char level[ES_PARAMS_MAX_KEYS];
} es_params;

/* A stage program: its name, one-line purpose and the option names it takes
 * beyond the common ones (NULL-terminated). */
typedef struct {
  const char *prog;
  const char *purpose;
  const char *const *options;
  const char *default_method; /* NULL if the stage has no --method */
  const char *methods;        /* "a|b" list of allowed methods */
  /* common keys this stage does not use (NULL-terminated, may be NULL): on
   * the command line they are refused ("--theta1 has no effect on ..."), in
   * a parameter file (shared by all stages) they are ignored */
  const char *const *ignores;
} es_stage;

/* Fills p with the defaults (the paper's values; a number without one is
 * NaN, unset; every key at the default level). Cannot fail. */
void es_params_default(es_params *p);

/* Full command-line handling: defaults, --params FILE, options, --scene,
 * resolution of --d-over-l, validation. *done is set to 1 when --help or
 * --version was handled (caller exits 0). */
es_status es_params_parse_cli(es_params *p, const es_stage *st, int argc,
                              char **argv, int *done, es_err *err);

/* A message of the core, which names a quantity by its parameter key
 * ("tmax: 0 must be positive"), as the command line names it: a leading
 * "key:" of a known key becomes the option ("--tmax:", "-n/--n:"); any other
 * message is copied as it is. out gets at most len bytes, NUL-terminated. */
void es_params_option_message(const char *msg, char *out, size_t len);
/* Where the value of key came from: 0 the default (or a scene), 1 a
 * parameter file, 2 the command line; -1 for an unknown key. */
int es_params_given(const es_params *p, const char *key);
/* Marks key as given at level (0 default, 1 file, 2 command line). */
void es_params_mark(es_params *p, const char *key, int level);

/* Sets one key (file or option spelling, '-' and '_' equivalent). */
es_status es_params_set(es_params *p, const char *key, const char *value,
                        es_err *err);
/* Physical and numerical range checks, naming the offending option. */
es_status es_params_validate(const es_params *p, es_err *err);
/* -i/--input: refuses a directory or a file that is not regular (a pipe,
 * a device), which HDF5 cannot seek in; a missing file passes (its reader
 * reports it). Called by es_params_parse_cli. */
es_status es_params_check_input(const char *path, es_err *err);
/* es_compliance_check_separation for the parameters' cells, the message
 * naming --d. */
es_status es_params_check_separation(const es_params *p, double theta1,
                                     double theta2, double d, es_err *err);
/* k = 2πσ²k' [nN/µm]. */
double es_params_stiffness(const es_params *p);
/* The core's view of the parameters: the pair (medium, l, far switch,
 * θ1, θ2, d) and the coupling (k, geometry, coupling scale, degree). */
void es_params_pair(es_pair *g, const es_params *p);
es_gamma_config es_params_gamma_config(const es_params *p);

/* Iterates over every parameter with its resolved value: numeric ones get
 * value and unit, text ones get text. Used to record parameters in outputs. */
typedef void (*es_params_visitor)(void *ctx, const char *key, double value,
                                  const char *text, const char *unit);
void es_params_visit(const es_params *p, es_params_visitor f, void *ctx);

/* Writes the resolved parameters as a parameter file. */
void es_params_print(FILE *out, const es_params *p);

/* Parses a number, with the "deg" suffix allowed when angle != 0. key is the
 * option without its dashes ("sigma", "axis d"): messages say "--KEY". */
es_status es_params_parse_double(const char *key, const char *text, int angle,
                                 double *out, es_err *err);

extern const char *es_version;
extern const char *es_git_revision;

#endif

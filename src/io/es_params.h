/* es_params: the one parameter struct of elastosync, its defaults (the
 * paper's), the `key = value` parameter file and the --long-options.
 * Units: lengths in µm, forces in nN, E in kPa = nN/µm², time in 1/ω. */
#ifndef ES_PARAMS_H
#define ES_PARAMS_H

#include <limits.h>
#include <stdio.h>

#include "es_compliance.h"
#include "es_defaults.h"
#include "es_error.h"
#include "es_gamma.h"

/* a path may be as long as the system allows (PATH_MAX, counting the NUL) */
#ifdef PATH_MAX
#define ES_PATH_LEN PATH_MAX
#else
#define ES_PATH_LEN 4096
#endif
#define ES_NAME_LEN 32
/* Largest length (--l, --d, --d-max, --at), in units of sigma, whose
 * results keep double precision (see es_params_validate). */
#define ES_PARAMS_FAR_LIMIT 1e50
/* Room for the level of every key (es_params.c checks it). */
#define ES_PARAMS_MAX_KEYS 72
/* --params may be given this often (files read in order; a key may appear
 * in only one of them). */
#define ES_PARAMS_MAX_FILES 4

/* The parameters, one line each (the one list: the struct below, the key
 * table of the parameter file and the options, their units, defaults and
 * --help come from it):
 *   X(field, key, short, kind, arg, unit, default, help)
 * field: the member of es_params (kind XY: the pair field_x, field_y;
 *        ACTION: none);
 * key:   the option --key and the parameter-file key ('-' or '_');
 * short: a one-letter option, or 0;
 * kind:  DOUBLE, DOUBLE_INF (a double or "inf"), ANGLE (a double in rad,
 *        "deg" suffix allowed), INT, NAME
 *        (text up to ES_NAME_LEN), PATH (up to ES_PATH_LEN), GEOMETRY, SCENE,
 *        FLAG, XY (two doubles "X,Y"), ACTION (--help, --version);
 * arg:   the value's placeholder in --help ("" for flags);
 * unit:  "1" dimensionless, "" text;
 * default: the text a user would write (es_defaults.h's values, read by the
 *        same parser); "" none (a number: NaN, unset);
 * help:  one line of --help.
 * Adding a parameter is one line here (and its range check in
 * es_params_validate). */
#define ES_PARAMS_DEF(v) ES_DEFAULTS_TEXT(v)
#define ES_PARAMS_LIST(X) \
  /* physical */ \
  X(l, "l", 0, DOUBLE, "UM", "um", ES_PARAMS_DEF(ES_PAPER_L), "resting cell length l_cell") \
  X(sigma, "sigma", 0, DOUBLE, "UM", "um", ES_PARAMS_DEF(ES_PAPER_SIGMA), "Gaussian width of each pole") \
  X(E, "E", 0, DOUBLE, "KPA", "kPa", ES_PARAMS_DEF(ES_PAPER_E), "Young's modulus of the substrate") \
  X(nu, "nu", 0, DOUBLE, "NU", "1", ES_PARAMS_DEF(ES_PAPER_NU), "Poisson ratio, in (-1, 0.5]") \
  X(mu, "mu", 0, DOUBLE, "MU", "1", ES_PARAMS_DEF(ES_PAPER_MU), "Rayleigh nonlinearity, in (0, 1000]") \
  X(kprime, "kprime", 0, DOUBLE, "K", "nN/um^3", ES_PARAMS_DEF(ES_PAPER_KPRIME), "k' = k/(2 pi sigma^2)") \
  X(d, "d", 0, DOUBLE, "UM", "um", ES_PARAMS_DEF(ES_PAPER_D), "centre-to-centre distance") \
  X(d_over_l, "d-over-l", 0, DOUBLE, "R", "1", "", "distance in units of l (instead of --d)") \
  X(theta1, "theta1", 0, ANGLE, "ANGLE", "rad", ES_PARAMS_DEF(ES_PAPER_THETA_DEG) "deg", "orientation of cell 1 (suffix deg for degrees)") \
  X(theta2, "theta2", 0, ANGLE, "ANGLE", "rad", ES_PARAMS_DEF(ES_PAPER_THETA_DEG) "deg", "orientation of cell 2 (suffix deg for degrees)") \
  X(geometry, "geometry", 0, GEOMETRY, "dynamic|frozen", "", "dynamic", "dynamic (poles move with X) or frozen (X = 0 in M)") \
  X(x1, "x1", 0, DOUBLE, "UM", "um", "0", "extension X1 of cell 1 (dynamic geometry)") \
  X(x2, "x2", 0, DOUBLE, "UM", "um", "0", "extension X2 of cell 2 (dynamic geometry)") \
  X(coupling_scale, "coupling-scale", 0, DOUBLE, "F", "1", "1", "factor on the interaction force (studies, tests)") \
  X(pole_span, "pole-span", 0, DOUBLE, "P", "1", "1", "poles at +-p(l+X)/2 along the cell axis (1: the paper's; 2: poles at +-(l+X))") \
  X(scene, "scene", 0, SCENE, "A|B|C", "", "", "paper's scene A, B or C: sets theta1, theta2 and d") \
  /* the substrate (doc/layer.md) */ \
  X(thickness, "thickness", 0, DOUBLE_INF, "UM", "um", "inf", "substrate thickness h: an elastic layer on a rigid base (inf: the half-space)") \
  X(base, "base", 0, NAME, "no-slip|free-slip", "", "no-slip", "the layer's base (with a finite --thickness): no-slip (bonded to glass) or free-slip") \
  /* numerical */ \
  X(n, "n", 'n', INT, "N", "1", ES_PARAMS_DEF(ES_DEFAULT_N), "points of the uniform phase grid") \
  X(cheb, "cheb", 0, INT, "P", "1", ES_PARAMS_DEF(ES_DEFAULT_CHEB), "Chebyshev degree in X1, X2 for the dynamic geometry") \
  X(far_switch, "far-switch", 0, DOUBLE, "R", "1", ES_PARAMS_DEF(ES_DEFAULT_FAR_SWITCH), "d/(p l) (p = --pole-span) at and beyond which M12 uses the far-field path") \
  X(rtol, "rtol", 0, DOUBLE, "TOL", "1", ES_PARAMS_DEF(ES_DEFAULT_RTOL), "relative tolerance of adaptive integrators") \
  X(dt, "dt", 0, DOUBLE, "DT", "1/omega", ES_PARAMS_DEF(ES_PAPER_DT), "RK4 time step") \
  X(tmax, "tmax", 0, DOUBLE, "T", "1/omega", "40000", "duration of the direct simulation") \
  X(dphi0, "dphi0", 0, ANGLE, "ANGLE", "rad", "90deg", "initial phase difference phi2 - phi1") \
  X(method, "method", 0, NAME, "NAME", "", "", "numerical method") \
  X(compliance, "compliance", 0, NAME, "exact|chebyshev", "", "exact", "M in the dynamic direct simulation: exact (the kernels at every evaluation, the paper's) or chebyshev (interpolants over the cycle's range, 1e-12 relative)") \
  X(stop, "stop", 0, NAME, "tmax|locked|state", "", "tmax", "what ends a direct simulation: tmax (the paper's), locked (the lock criterion, tmax a cap) or state (locked or a full 2 pi drift)") \
  X(lock_tol, "lock-tol", 0, DOUBLE, "RAD", "rad", "1e-3", "lock criterion: Delta phi and its distance to the lock within this") \
  X(lock_window, "lock-window", 0, DOUBLE, "E", "1", "3", "lock criterion: window in e-folding times of the measured relaxation") \
  X(integration, "integration", 0, NAME, "plain|projective", "", "plain", "dns: plain (every step) or projective (bursts of the full model joined by jumps of the slow drift; needs RK4)") \
  X(model, "model", 0, NAME, "TIER", "", "", "model tier: auto, far-field, frozen or dynamic (default: as --geometry)") \
  X(tolerance, "tolerance", 0, DOUBLE, "TOL", "1", "1e-6", "error the auto model tier may make, relative to dGamma") \
  X(cycle, "cycle", 0, NAME, "bare|self", "", "bare", "cycle of the phase reduction: bare (the paper's) or self (with the self-response)") \
  X(n_theta1, "n-theta1", 0, INT, "N", "1", "91", "grid points in theta1 on [0, pi/2]") \
  X(n_theta2, "n-theta2", 0, INT, "N", "1", "181", "grid points in theta2 on [0, pi]") \
  X(d_min, "d-min", 0, DOUBLE, "UM", "um", "40", "smallest distance") \
  X(d_max, "d-max", 0, DOUBLE, "UM", "um", "120", "largest distance") \
  X(n_d, "n-d", 0, INT, "N", "1", "33", "number of log-spaced distances") \
  X(noise_D, "D", 0, DOUBLE, "D", "1/omega", "", "noise intensity on each cell's velocity equation (or --beat-cv)") \
  X(beat_cv, "beat-cv", 0, DOUBLE, "CV", "1", "", "free cell's beat-interval CV, converted to --D by the phase diffusion") \
  X(realisations, "realisations", 0, INT, "N", "1", "16", "Langevin realisations (at least 2)") \
  X(seed, "seed", 0, INT, "S", "1", "1", "random seed of the Langevin streams (>= 0)") \
  X(mu_min, "mu-min", 0, DOUBLE, "MU", "1", "0.05", "smallest Rayleigh nonlinearity of a sweep") \
  X(mu_max, "mu-max", 0, DOUBLE, "MU", "1", "30", "largest Rayleigh nonlinearity of a sweep") \
  X(n_mu, "n-mu", 0, INT, "N", "1", "25", "number of log-spaced values of mu") \
  X(at, "at", 0, XY, "X,Y", "um", "", "evaluation point X,Y") \
  X(quad_check, "quad-check", 0, FLAG, "", "", "", "check the -o table against adaptive quadrature (~1 s)") \
  X(every_cell, "every-cell", 0, FLAG, "", "", "", "compute every cell, mirror images too (default: cells mirror-symmetric on the grid are copied)") \
  X(accuracy, "accuracy", 0, DOUBLE, "EPS", "1", ES_PARAMS_DEF(ES_DEFAULT_ACCURACY), "relative error asked of dGamma and the roots: chooses -n and --cheb unless given") \
  X(strict, "strict", 0, FLAG, "", "", "", "an explicit -n or --cheb estimated too coarse for --accuracy is an error") \
  /* a dish of cells (bin/culture, doc/culture.md) */ \
  X(cells, "cells", 0, PATH, "FILE", "", "", "cell table: CSV (plain x,y,theta; Fiji Fit ellipse; CellProfiler AreaShape) or HDF5") \
  X(pixel_size, "pixel-size", 0, DOUBLE, "UM", "um", "", "size of a pixel of an uncalibrated image's table") \
  X(generate, "generate", 0, INT, "N", "1", "0", "draw a random culture of N cells (instead of --cells)") \
  X(density, "density", 0, DOUBLE, "RHO", "1/mm^2", "500", "density of the random culture") \
  X(order, "order", 0, DOUBLE, "S", "1", "0", "nematic order <cos 2(theta - mean)> of the random culture, in [0, 1]") \
  X(omega_spread, "omega-spread", 0, DOUBLE, "S", "1", "0", "relative spread (standard deviation) of the cells' frequency factors") \
  X(cutoff, "cutoff", 0, DOUBLE, "UM", "um", "", "pairs beyond are neglected (default: chosen, doc/culture.md)") \
  X(pair_tol, "pair-tol", 0, DOUBLE, "TOL", "1", "0.01", "error of the far-field tier and of the series, relative to the pair's coupling") \
  X(phase_tol, "phase-tol", 0, DOUBLE, "RAD", "rad", "1e-8", "local error of an adaptive network step") \
  X(n_save, "n-save", 0, INT, "N", "1", "101", "saved times on [0, tmax]") \
  X(r_sync, "r-sync", 0, DOUBLE, "R", "1", "0.9", "order R above which the dish counts as synchronised") \
  /* files and behaviour */ \
  X(input, "input", 'i', PATH, "FILE", "", "", "input HDF5 file") \
  X(output, "output", 'o', PATH, "FILE", "", "", "output HDF5 file") \
  X(params_file, "params", 0, PATH, "FILE", "", "", "parameter file of key = value lines (up to 4 files, read in order)") \
  X(quiet, "quiet", 'q', FLAG, "", "", "", "no progress or notes on stderr") \
  X(help, "help", 'h', ACTION, "", "", "", "print this help") \
  X(version, "version", 0, ACTION, "", "", "", "print version and git revision")

/* The members of each kind. */
#define ES_PARAMS_MEMBER_DOUBLE(f) double f;
#define ES_PARAMS_MEMBER_DOUBLE_INF(f) double f;
#define ES_PARAMS_MEMBER_ANGLE(f) double f;
#define ES_PARAMS_MEMBER_INT(f) int f;
#define ES_PARAMS_MEMBER_NAME(f) char f[ES_NAME_LEN];
#define ES_PARAMS_MEMBER_PATH(f) char f[ES_PATH_LEN];
#define ES_PARAMS_MEMBER_GEOMETRY(f) es_geometry f;
#define ES_PARAMS_MEMBER_SCENE(f) char f;
#define ES_PARAMS_MEMBER_FLAG(f) int f;
#define ES_PARAMS_MEMBER_XY(f) double f##_x, f##_y;
#define ES_PARAMS_MEMBER_ACTION(f)
#define ES_PARAMS_MEMBER(field, key, shortopt, kind, arg, unit, def, help) \
  ES_PARAMS_MEMBER_##kind(field)

typedef struct {
  ES_PARAMS_LIST(ES_PARAMS_MEMBER)
  /* further --params files, in order (the first is params_file) */
  char params_more[ES_PARAMS_MAX_FILES - 1][ES_PATH_LEN];
  int method_index; /* --method's position in the stage's methods list (0: the first) */
  /* where each key's value came from (es_params_given), by key index */
  signed char level[ES_PARAMS_MAX_KEYS];
  /* whether the program uses the key (es_params_parse_cli; all by default):
   * only those are recorded (es_params_visit) */
  unsigned char used[ES_PARAMS_MAX_KEYS];
} es_params;

/* A stage program: its name, its --help text and the option names it takes
 * beyond the common ones (NULL-terminated). Written with designated
 * initializers; what is not given is NULL. */
typedef struct {
  const char *prog;
  const char *purpose;     /* one line, what the program is (the man page's NAME) */
  /* what it reads, prints on stdout and writes with -o (--help's paragraphs,
   * lines of at most 79 columns) */
  const char *description;
  /* pairs {arguments, what they do}, NULL-terminated: --help's examples */
  const char *const *examples;
  /* pairs {key, help}, NULL-terminated: this program's help of a key where
   * the list's text (ES_PARAMS_LIST) would not fit it */
  const char *const *option_help;
  /* the program's own options, as --help lines (may be NULL) */
  const char *extra_options;
  const char *const *options;
  const char *default_method; /* NULL if the stage has no --method */
  const char *methods;        /* "a|b" list of allowed methods */
  /* common keys this stage does not use (NULL-terminated, may be NULL): on
   * the command line they are refused ("--theta1 has no effect on ..."), in
   * a parameter file (shared by all stages) they are ignored */
  const char *const *ignores;
  /* May be NULL. For a key the stage takes, NULL if the resolved parameters
   * p use it, otherwise why not ("with --n-mu 1"): such a key given on the
   * command line is refused ("--mu-max has no effect with --n-mu 1"), and
   * from a parameter file it is not recorded. */
  const char *(*unused)(const es_params *p, const char *key);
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
/* Marks key as not used by the program (not recorded by es_params_visit):
 * a sweep axis sets it point by point. */
void es_params_mark_unused(es_params *p, const char *key);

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
/* The core's view of the parameters: the substrate (type, σ, ν, E; with a
 * finite --thickness the layer on --base, its kernel table from the core's
 * registry, es_layer_type.h), the pair (substrate, l, far switch, θ1, θ2, d,
 * pole span) and the coupling (k, geometry, coupling scale, degree). A
 * layer's table is built by es_params_parse_cli (which reports a failure);
 * failing later, the substrate has no table (NaN, refused by its check). */
void es_params_substrate(es_substrate *s, const es_params *p);
/* Builds the substrate's precomputed data (a layer's table, to the
 * distances the parameters reach) and reports a failure; ES_OK at once for
 * the half-space. Called by es_params_parse_cli when the stage uses
 * --thickness. */
es_status es_params_prepare_substrate(const es_params *p, es_err *err);
void es_params_pair(es_pair *g, const es_params *p);
es_gamma_config es_params_gamma_config(const es_params *p);

/* Iterates over the parameters the program uses (p->used) with their
 * resolved values: numeric ones get value and unit, text ones get text.
 * Records the parameters in outputs. (Flags, actions, --params and -o are
 * not visited: an output must not differ by where it was written.) */
typedef void (*es_params_visitor)(void *ctx, const char *key, double value,
                                  const char *text, const char *unit);
void es_params_visit(const es_params *p, es_params_visitor f, void *ctx);
/* The same over every parameter, used or not (a checkpoint's key). */
void es_params_visit_all(const es_params *p, es_params_visitor f, void *ctx);

/* Reads a file of 'key = value' lines ('#' starts a comment, blank lines
 * skipped; a NUL byte, a line over 4095 bytes, a byte-order mark or a line
 * without '=' refused naming FILE:LINE), calling f with each trimmed key and
 * value; f's failure ends the reading. The one reader of parameter files:
 * the stages' --params and the make variables (bin/confmk). */
typedef es_status (*es_params_line_fn)(void *ctx, const char *key, const char *value,
                                       int lineno, es_err *err);
es_status es_params_read_lines(const char *path, es_params_line_fn f, void *ctx, es_err *err);

/* Writes the resolved parameters as a parameter file. */
void es_params_print(FILE *out, const es_params *p);

/* Parses a number, with the "deg" suffix allowed when angle != 0. key is the
 * option without its dashes ("sigma", "axis d"): messages say "--KEY". */
es_status es_params_parse_double(const char *key, const char *text, int angle,
                                 double *out, es_err *err);

extern const char *es_version;
extern const char *es_git_revision;

#endif

/* h5cols: HDF5 datasets as whitespace-separated text columns for gnuplot.
 *   h5cols FILE /a /b ...          1-D datasets side by side (%.17g)
 *   h5cols --grid FILE /x /y /z... "x y z..." lines of 2-D fields over x, y
 *   h5cols --attr NAME FILE        one numeric root attribute
 *   h5cols --statemap-rgb FILE     bin/statemap output as gnuplot rgbimage
 * -o OUT writes the text atomically (temporary file, rename) instead of to
 * stdout, as the pipeline's rules do. Reads through es_h5 only. Exit status 0, 2 bad input, 1 runtime failure. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "es_atomic.h"
#include "es_cli.h"
#include "es_plot.h"

static const char prog[] = "h5cols";

static void usage(FILE *f) {
  fprintf(f,
          "Usage: %1$s [OPTION]... FILE /ds1 [/ds2 ...]\n"
          "  or: %1$s [OPTION]... --grid FILE /x /y /z [/z2 ...]\n"
          "  or: %1$s [OPTION]... --attr NAME FILE\n"
          "  or: %1$s [OPTION]... --statemap-rgb FILE\n"
          "HDF5 datasets of the stages as text columns for gnuplot\n"
          "\n"
          "Prints the datasets of FILE side by side, one row per element, each\n"
          "number as %%.17g; --grid: 'x y z' lines over a 2-D /z, a blank line after\n"
          "each x row; --attr: one numeric root attribute; --statemap-rgb: a state\n"
          "map as 'theta1 theta2 r g b' (block 0) and its legend (block 1), the\n"
          "colour strength logarithmic in dGamma. Nothing else goes to stdout; -o\n"
          "writes the same to a file.\n"
          "\n"
          "Options:\n"
          "  -o, --output OUT          write to OUT (atomically) instead of stdout\n"
          "      --schema PROG         require a file written by the stage PROG\n"
          "      --grid                2-D /z (n1 x n2) over /x (n1), /y (n2); several\n"
          "                            fields of one shape: 'x y z z2 ...'\n"
          "      --attr NAME           print the numeric root attribute NAME\n"
          "      --statemap-rgb        the state map's colours and legend\n"
          "      --dgamma-max X        top of the colour scale, > 0 (default: the file's\n"
          "                            maximum)\n"
          "      --decades D           decades of dGamma the scale spans, > 0 (default 2)\n"
          "  -h, --help                print this help\n"
          "\n"
          "Exit status:\n"
          "  0   success\n"
          "  1   runtime failure (I/O, memory)\n"
          "  2   bad input: an option or FILE (the message names it)\n"
          "\n"
          "Examples:\n"
          "  %1$s --schema gamma data/gamma_A.h5 /dphi /Gamma\n"
          "      Gamma of scene A against dphi, as Fig. 2 plots it\n"
          "  %1$s --schema noise --attr R data/fig6/lgv_kp_C_0.01_100.h5\n"
          "      one number: R of a Langevin run\n",
          es_cli_name(prog));
}

int main(int argc, char **argv) {
  static const struct option lo[] = {
      {"schema", required_argument, 0, 's'}, {"grid", no_argument, 0, 'g'},
      {"attr", required_argument, 0, 'a'},   {"statemap-rgb", no_argument, 0, 'r'},
      {"dgamma-max", required_argument, 0, 'm'}, {"decades", required_argument, 0, 'd'},
      {"help", no_argument, 0, 'h'},         {"output", required_argument, 0, 'o'},
      {0, 0, 0, 0}};
  const char *schema = NULL, *attr = NULL, *outpath = NULL;
  int grid = 0, rgb = 0, c;
  double dg_max = 0, decades = 2;
  es_err err;
  es_err_clear(&err);
  es_cli_set_name(argv[0]);
  if (es_cli_guard_stdout(prog, &err) != ES_OK) return es_cli_fail(prog, &err);
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":ho:", lo, NULL)) != -1) {
    double *num = NULL;
    switch (c) {
      case 's': schema = optarg; break;
      case 'o': outpath = optarg; break;
      case 'g': grid = 1; break;
      case 'a': attr = optarg; break;
      case 'r': rgb = 1; break;
      case 'm': num = &dg_max; break;
      case 'd': num = &decades; break;
      case 'h': usage(stdout); return 0;
      default: return es_cli_refuse_option(prog, 0, argv[optind - 1]);
    }
    /* a number as the stages read one (finite, decimal), and positive: 0 or
     * a negative top would silently mean the file's maximum */
    const char *key = c == 'm' ? "dgamma-max" : "decades";
    if (num && es_params_parse_double(key, optarg, 0, num, &err) != ES_OK)
      return es_cli_fail(prog, &err);
    if (num && !(*num > 0)) {
      es_err_set(&err, ES_EINVAL, prog, "--%s: %g must be positive%s", key, *num,
                 c == 'm' ? " (leave it out for the file's maximum)" : "");
      return es_cli_fail(prog, &err);
    }
  }
  int npos = argc - optind, want = grid ? 4 : attr || rgb ? 1 : -1;
  if (grid + (attr != NULL) + rgb > 1 || npos < 1 || (want > 0 && npos != want && !grid) ||
      (grid && npos < want) || (want < 0 && npos < 2)) {
    es_err_set(&err, ES_EINVAL, prog,
               "wrong arguments: need %s (see --help)",
               grid ? "FILE /x /y /z [/z2 ...]" : attr || rgb ? "exactly one FILE"
                                                    : "FILE and at least one dataset");
    if (grid + (attr != NULL) + rgb > 1)
      es_err_set(&err, ES_EINVAL, prog, "--grid, --attr and --statemap-rgb exclude each other");
    return es_cli_fail(prog, &err);
  }
  const char *file = argv[optind];
  es_h5 *h = NULL;
  es_status s = es_init(&err);
  if (s == ES_OK) s = schema ? es_h5_open(&h, file, schema, &err) : es_h5_open_any(&h, file, &err);
  const char *const *names = (const char *const *)argv + optind + 1;
  es_atomic out;
  FILE *f = stdout;
  const char *inputs[] = {file, NULL};
  if (s == ES_OK && outpath) s = es_atomic_begin_stream(&out, outpath, "-o", inputs, &f, &err);
  if (s == ES_OK) {
    if (grid) s = es_plot_grid_multi(f, h, names[0], names[1], names + 2, npos - 3, &err);
    else if (attr) s = es_plot_attr(f, h, attr, &err);
    else if (rgb) s = es_plot_statemap_rgb(f, h, dg_max, decades, 128, &err);
    else s = es_plot_columns(f, h, names, npos - 1, &err);
  }
  if (outpath && s == ES_OK) s = es_atomic_commit(&out, &err);
  if (outpath) es_atomic_abort(&out);
  es_h5_close(h);
  return s == ES_OK ? 0 : es_cli_fail(prog, &err);
}

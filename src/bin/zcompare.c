/* zcompare: compares the datasets of a (Zenodo) record with ours, entry by
 * entry of a manifest (zenodo/manifest.example; format in es_import.h):
 *   zcompare --record DIR [--data DIR] [-o REPORT.md] [--overlay DIR] MANIFEST
 * Per entry: identical / within tolerance / differs (or differs in shape),
 * the largest absolute and relative error and, where the values differ by a
 * near-constant factor, that factor. A record that is not there is reported
 * as "skipped: record not present", never as a pass. --overlay writes the
 * record's values as text columns for the overlay figures (zenodo/fig*.gp).
 * Exit status: 0 (differences are findings), 2 bad input (manifest, our
 * data), 1 an unreadable record file. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "es_cli.h"
#include "es_import.h"
#include "es_atomic.h"

static const char prog[] = "zcompare";

static void usage(FILE *f) {
  fprintf(f,
          "Usage: %1$s --record DIR [OPTION]... MANIFEST\n"
          "Compares a published record (Zenodo) with our outputs\n"
          "\n"
          "For each dataset MANIFEST lists: identical, within tolerance\n"
          "(|rec - ours| <= atol + rtol |ours|) or differs, with the largest\n"
          "absolute and relative error and a near-constant factor rec/ours where\n"
          "there is one; one line a dataset on stdout.\n"
          "\n"
          "Options:\n"
          "      --record DIR          the record's files (zenodo/fetch); absent:\n"
          "                            every entry skipped\n"
          "      --data DIR            our outputs (default: data)\n"
          "  -o FILE                   a Markdown report besides the lines on stdout\n"
          "      --overlay DIR         record values as text columns for the overlay\n"
          "                            figures\n"
          "  -h, --help                print this help\n"
          "\n"
          "Exit status:\n"
          "  0   success (differences are findings)\n"
          "  1   a record file that cannot be read, or a runtime failure\n"
          "  2   bad input: an option or MANIFEST (the message names it)\n"
          "\n"
          "Examples:\n"
          "  %1$s --record /tmp/record --data data zenodo/manifest.example\n"
          "      a fetched record (zenodo/fetch -o /tmp/record ID) against make all's outputs\n",
          es_cli_name(prog));
}

static int is_dir(const char *p) {
  struct stat st;
  return p && stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}


int main(int argc, char **argv) {
  static const struct option lo[] = {{"record", required_argument, 0, 'r'},
                                     {"data", required_argument, 0, 'd'},
                                     {"output", required_argument, 0, 'o'},
                                     {"overlay", required_argument, 0, 'v'},
                                     {"help", no_argument, 0, 'h'},
                                     {0, 0, 0, 0}};
  const char *rec_dir = NULL, *data = "data", *md = NULL, *ov = NULL;
  es_err err;
  es_err_clear(&err);
  es_cli_set_name(argv[0]);
  if (es_cli_setup(prog, &err) != ES_OK) return es_cli_fail(prog, &err);
  int c;
  opterr = 0;
  while ((c = getopt_long(argc, argv, ":o:h", lo, NULL)) != -1) {
    switch (c) {
      case 'r': rec_dir = optarg; break;
      case 'd': data = optarg; break;
      case 'o': md = optarg; break;
      case 'v': ov = optarg; break;
      case 'h': usage(stdout); return 0;
      default: return es_cli_refuse_option(prog, c == ':', argv[optind - 1]);
    }
  }
  if (optind != argc - 1) {
    es_err_set(&err, ES_EINVAL, prog, "need exactly one MANIFEST (see --help)");
    return es_cli_fail(prog, &err);
  }
  es_zentry *e = NULL;
  int ne = 0;
  if (es_import_manifest(argv[optind], &e, &ne, &err) != ES_OK) return es_cli_fail(prog, &err);
  if (ov && !is_dir(ov)) {
    free(e);
    es_err_set(&err, ES_EINVAL, prog, "--overlay: '%s' is not a directory", ov);
    return es_cli_fail(prog, &err);
  }
  /* what will be read, before -o is opened: an -o naming one is refused */
  es_import_note_inputs(e, ne, rec_dir, data);
  FILE *rep = NULL;
  es_atomic out;
  if (md) {
    if (es_atomic_begin_stream(&out, md, "-o", NULL, &rep, &err) != ES_OK) {
      free(e);
      return es_cli_fail(prog, &err);
    }
    fprintf(rep, "# Comparison with the record\n\nManifest `%s`, record `%s`, ours `%s/`.\n\n",
            argv[optind], rec_dir ? rec_dir : "(none)", data);
  }
  char sum[256];
  int rc = 0;
  es_status s = es_import_compare_record(e, ne, rec_dir, data, rep, ov, sum, sizeof sum, &rc, &err);
  if (rep) {
    fprintf(rep, "\n%s\n", sum);
    if (s == ES_OK) s = es_atomic_commit(&out, &err);
    es_atomic_abort(&out);
  }
  free(e);
  return s != ES_OK ? es_cli_fail(prog, &err) : rc;
}

/* pdfdate: makes PDFs written by gnuplot's pdfcairo terminal reproducible.
 * cairo 1.16 stamps the current time into /CreationDate and ignores
 * SOURCE_DATE_EPOCH, and gnuplot 5.4 offers no way to set it; this tool
 * overwrites every /CreationDate and /ModDate string in place with the
 * SOURCE_DATE_EPOCH date (or 2026-01-01T00:00:00Z), keeping its length so
 * that the cross-reference offsets stay valid. */
#include <stdio.h>
#include <string.h>

#include "es_cli.h"
#include "es_plot.h"

int main(int argc, char **argv) {
  es_cli_set_name(argv[0]);
  if (argc < 2 || !strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
    printf("Usage: %1$s FILE.pdf...\n"
           "Makes PDF files that gnuplot's pdfcairo wrote reproducible\n"
           "\n"
           "Overwrites every /CreationDate and /ModDate of each FILE.pdf in place with\n"
           "the SOURCE_DATE_EPOCH date (default 2026-01-01T00:00:00Z), keeping each\n"
           "string's length so that the cross-reference offsets stay valid. Prints\n"
           "nothing.\n"
           "\n"
           "Exit status:\n"
           "  0   success\n"
           "  1   runtime failure (I/O)\n"
           "  2   bad input: no file, or a file that is not such a PDF (the message\n"
           "      names it)\n"
           "\n"
           "Examples:\n"
           "  %1$s figures/fig2.pdf\n"
           "      as the figure pipeline runs it after gnuplot\n",
           es_cli_name("pdfdate"));
    return argc < 2 ? 2 : 0;
  }
  es_err err;
  es_err_clear(&err);
  char iso[32], pdf[32];
  if (es_init(&err) != ES_OK || es_plot_source_date(iso, pdf, &err) != ES_OK)
    return es_cli_fail("pdfdate", &err);
  for (int i = 1; i < argc; i++) {
    int n;
    if (es_plot_pdf_set_date(argv[i], pdf, &n, &err) != ES_OK) return es_cli_fail("pdfdate", &err);
  }
  return 0;
}

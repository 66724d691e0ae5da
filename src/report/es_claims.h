/* es_claims: the claims ledger of the reproduction. A ledger (paper/claims.conf)
 * lists statements of the paper, each with the paper's value, a criterion and
 * an expression over our HDF5 outputs that answers it; es_claims evaluates it
 * and writes the verdict table (Markdown) and TeX macros for the report.
 *
 * Ledger syntax (one directive per line, '#' starts a comment outside values):
 *   file ALIAS = SCHEMA PATH      an HDF5 output of stage SCHEMA, PATH relative
 *                                 to the data directory
 *   def NAME = EXPR               a named sub-expression
 *   number NAME = EXPR [; FMT]    a value for the report (TeX macro only)
 *   [ID]                          starts a claim; its keys follow as KEY = VALUE:
 *     claim, paper, criterion, value, format, geometry, note, finding (the
 *     finding a claim belongs to, shared by its variants; not in the table),
 *     require (an expression every element of which must be true for the
 *     verdict "reproduced": else "differs", the reason saying how many fail)
 *     with require-note (what it requires, in words), kind (paper, the
 *     default: a statement of the paper; own: a check of our own results,
 *     marked "(own check)" and kept out of the reproduction count)
 * Expressions: numbers, pi, inf, + - * / ^, comparisons (< <= > >= == !=,
 * giving 0/1), ALIAS@attr (root attribute), ALIAS@/obj/attr, ALIAS:/dataset,
 * NAME of a def, and functions (see es_claims.c: min max sum mean median count
 * len first last at where cat abs log log10 exp sqrt sin cos tan wrap not and
 * or fmin fmax all any seq periodic sinefrac square transpose edge near).
 * Precedence, loosest first: comparisons (do not chain: a < b < c is an
 * error), + -, * /, unary - +, ^ (right associative: 2^3^2 = 2^9, -2^2 = -4,
 * 2^-1 = 0.5); + - * / are left associative.
 * Values are vectors (2-D datasets keep their shape); arithmetic broadcasts
 * scalars. Arithmetic is IEEE: 1/0 = inf, 0/0 and log(-1) = nan; a criterion
 * is never met by nan. Errors name the expression and the offset of the
 * cursor, unknown names and aliases by name.
 * Criteria: approx P TOL | rel P RTOL | between LO HI | lt X | le X | gt X |
 * ge X | inphase | antiphase | decades LO HI TOL | true | none REASON.
 * Every element of the value must meet the criterion; an empty value is
 * "not checkable"; a value reading a refusal record is "refused (premise)". */
#ifndef ES_CLAIMS_H
#define ES_CLAIMS_H

#include <stddef.h>
#include <stdio.h>

#include "es_cli.h"
#include "es_error.h"

typedef enum {
  ES_VERDICT_REPRODUCED = 0,
  ES_VERDICT_DIFFERS = 1,
  ES_VERDICT_NOT_CHECKABLE = 2,
  /* a file the claim reads is a refusal record (paper/hyprun.sh): the stage
   * refused the configuration on a premise (weak coupling, overlapping
   * cells), so the claim has no value under it */
  ES_VERDICT_REFUSED = 3
} es_verdict;
#define ES_VERDICT_COUNT 4

/* First line of a refusal record: a text file standing where a stage's HDF5
 * output would be, with "program = ...", "premise = ..." and "message = ..."
 * lines (written by the stage itself, es_cli_write_refusal). */
#define ES_CLAIMS_REFUSAL_MAGIC ES_CLI_REFUSAL_MAGIC

typedef struct es_claims es_claims;

/* Parses one or more ledger files (aliases and defs are shared). */
es_status es_claims_load(es_claims **out, const char *const *files, int nfiles, es_err *err);
/* Evaluates every claim and number against the HDF5 files under data_dir. */
es_status es_claims_evaluate(es_claims *c, const char *data_dir, es_err *err);
/* The verdict table and the per-claim sources (deterministic: no dates). */
es_status es_claims_write_md(const es_claims *c, FILE *f, es_err *err);
/* One line a claim: id TAB verdict TAB ours TAB reason (tabs and line
 * breaks inside fields become spaces). */
es_status es_claims_write_tsv(const es_claims *c, FILE *f, es_err *err);
/* One line a number of the ledgers: name TAB value, formatted as for the
 * Markdown table (plain text; for paper/docnumbers.sh and the docs). */
es_status es_claims_write_numbers(const es_claims *c, FILE *f, es_err *err);
/* \esdefval{name}{value} for numbers, \esdefclaim{id}{...} for claims. */
es_status es_claims_write_tex(const es_claims *c, FILE *f, es_err *err);
void es_claims_free(es_claims *c);

int es_claims_count(const es_claims *c);
/* 1 if claim i is of kind "own" (not in the reproduction count). */
int es_claims_is_own(const es_claims *c, int i);
/* TeX escape of a text as the ledger's own texts are escaped (the report
 * declares the Unicode it uses; "~" is \sim, "_" after a non-ASCII letter a
 * subscript). */
void es_claims_tex_escape(const char *s, char *out, size_t len);
/* Verdict of claim i (after evaluation) and its id. */
es_verdict es_claims_verdict(const es_claims *c, int i);
const char *es_claims_id(const es_claims *c, int i);
const char *es_claims_verdict_name(es_verdict v);

/* Evaluates one expression against the ledger's aliases and defs (tests,
 * debugging). *v is malloc'ed (free()); n receives its length. */
es_status es_claims_eval(es_claims *c, const char *data_dir, const char *expr, double **v,
                         size_t *n, es_err *err);
/* Judges values against a criterion string; reason (may be NULL) receives a
 * short explanation. Returns ES_EINVAL for a malformed criterion. */
es_status es_claims_judge(const char *criterion, const double *v, size_t n, es_verdict *verdict,
                          char *reason, size_t reason_len, es_err *err);
/* Formats a value list for display: FMT is a printf format with one
 * floating conversion (or "phase"); tex != 0 writes TeX (a×10^{b} in math). */
void es_claims_format(const char *fmt, const double *v, size_t n, int tex, char *buf,
                      size_t len);

#endif

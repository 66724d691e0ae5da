/* es_text: small text helpers of the readers of line-based files
 * (parameter files, the claims ledger, CSV records). */
#ifndef ES_TEXT_H
#define ES_TEXT_H

/* Strips leading and trailing white space (isspace) of s in place:
 * returns the first non-blank character, with the end cut by a NUL. */
char *es_text_trim(char *s);

#endif

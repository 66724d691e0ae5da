/* es_atomic: every output file of elastosync is written to a temporary file
 * in the directory of its target and renamed into place only when it is
 * complete, so that a reader sees the old file or the new one, never a
 * partial one. The one implementation of that rule:
 *  - a symbolic link as target is written through: the temporary file is
 *    made in the directory of the link's (final) target, the link stays;
 *  - a target that exists and is not a regular file (directory, device,
 *    FIFO, socket) is refused, and so is a target that is the same file
 *    (device and inode) as one of the inputs;
 *  - the temporary name is short (".<up to 24 bytes of the name>.tmp.<pid>.
 *    XXXXXX"), so a target name of up to NAME_MAX bytes works;
 *  - SIGINT, SIGTERM and SIGHUP remove the temporary files of the process
 *    before it dies; temporaries of dead processes are removed when the
 *    same target is written again;
 *  - write errors are reported with the system's reason (e.g. "No space
 *    left on device") and the target, the old target left intact.
 * Errors: ES_EINVAL for a bad target (naming the option), ES_EFAIL for a
 * failure of the system (full disk, I/O error). */
#ifndef ES_ATOMIC_H
#define ES_ATOMIC_H

#include <stdio.h>

#include "es_error.h"

#define ES_ATOMIC_PATH 4096

typedef struct {
  char target[ES_ATOMIC_PATH]; /* the file that is replaced (symlinks resolved) */
  char tmp[ES_ATOMIC_PATH];    /* the temporary file, "" when none */
  char option[64];             /* option that named the target, for messages */
  FILE *stream;                /* from es_atomic_stream, NULL otherwise */
} es_atomic;

/* Starts writing path: checks the target (see above; inputs is a
 * NULL-terminated list of files the program reads, may be NULL), creates
 * the temporary file (closed: for libraries that open files by name, such
 * as HDF5) and registers it for removal on signals. option names the
 * target in messages ("-o/--output"). On failure nothing is left. */
es_status es_atomic_begin(es_atomic *a, const char *path, const char *option,
                          const char *const *inputs, es_err *err);
/* es_atomic_begin, then the temporary file opened as a stdio stream. */
es_status es_atomic_begin_stream(es_atomic *a, const char *path, const char *option,
                                 const char *const *inputs, FILE **out, es_err *err);
/* Flushes and closes the stream (if any), syncs the file and renames it over
 * the target. On failure the temporary file is removed and the target is
 * untouched; the message names the target and the system's reason. */
es_status es_atomic_commit(es_atomic *a, es_err *err);
/* Removes the temporary file (the target is untouched). Safe to call twice
 * or after a failed begin. */
void es_atomic_abort(es_atomic *a);
/* The message for a failed write to the temporary file of a: the system's
 * reason for errno_value (or "write error" without one), naming the target. */
es_status es_atomic_write_error(const es_atomic *a, int errno_value, es_err *err);

#endif

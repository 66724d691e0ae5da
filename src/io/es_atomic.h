/* es_atomic: every output file of elastosync is written to a temporary file
 * in the directory of its target and renamed into place only when it is
 * complete, so that a reader sees the old file or the new one, never a
 * partial one. The one implementation of that rule:
 *  - a symbolic link as target is written through: the temporary file is
 *    made in the directory of the link's (final) target, the link stays;
 *  - a target that exists and is not a regular file (directory, device,
 *    FIFO, socket) is refused, and so is a target that is the same file
 *    (device and inode, so also through a symbolic or hard link) as one of
 *    the inputs: those given, and every file the process has read through
 *    es_atomic_input (see below);
 *  - a file name (any component of the path) longer than the file
 *    system's NAME_MAX is refused as bad input, naming the limit;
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
  long serial;                 /* its entry among the outputs being written, 0 if none */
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

/* ---- inputs ------------------------------------------------------------------
 * Every file elastosync reads is opened here, or, for a library that opens
 * files by name (HDF5), checked here first:
 *  - a file that is not a regular file (a FIFO, a device such as /dev/zero,
 *    a socket, a directory) is refused before anything can block on it:
 *    the type is taken with stat, the file opened with O_NONBLOCK and the
 *    type taken again with fstat on what was opened;
 *  - a file larger than max_bytes (when > 0) is refused, so what a reader
 *    takes in is bounded;
 *  - the file is remembered (device and inode; from es_atomic_track_inputs
 *    on): es_atomic_begin refuses an output that is one of them; and an
 *    input that is an output being written is refused here (and then that
 *    output's commit too), whichever of the two is opened first.
 * what names the file in messages ("--params", "ledger"). f == NULL only
 * checks (and remembers) the file; otherwise *f is the open stream ("rb").
 * Errors: ES_EINVAL (missing, unreadable, not a regular file, too large, an
 * output), ES_EFAIL (the system). */
#define ES_ATOMIC_OWN 1u /* a file the program itself replaces (a checkpoint tile, a PDF
                          * dated in place): not remembered as an input */
es_status es_atomic_input(const char *path, const char *what, long long max_bytes,
                          unsigned flags, FILE **f, es_err *err);
/* Inputs are remembered from now on, for the rest of the process. A command
 * line program is one run, which reads its inputs and writes its outputs:
 * es_cli_guard_stdout (which every program calls first) turns this on. A
 * library caller that writes, reads back and rewrites one file (the unit
 * tests, the fuzzers) leaves it off. */
void es_atomic_track_inputs(void);

#endif

/* fileio.h — whole-file reads with a size bound, atomic writes, and the
 * checks on output paths that every front end makes before it runs.
 *
 * Everything evadyn writes goes to a temporary file beside the target and is
 * renamed over it only when complete, so a failure never leaves half a file.
 * Symbolic links are written through: the temporary goes beside the link's
 * target and replaces the target, not the link. A target that is not a
 * regular file (a terminal, /dev/null, a FIFO) is written in place, and so is
 * a target that is the file standard output already writes to.
 */
#ifndef EVA_FILEIO_H
#define EVA_FILEIO_H

#include <stdio.h>
#include "diag.h"

/* Read a whole regular file (at most EVA_FILE_MAX bytes, no NUL bytes) into
 * a malloc'd, NUL-terminated buffer. FIFOs, devices and directories are
 * refused without blocking. Returns NULL with diag on failure. */
char *eva_read_file(const char *path, eva_diag *d);

/* 0 when path names a regular file that can be opened for reading, -1 with
 * diag otherwise ("is a FIFO, expected a regular file"); never blocks. */
int eva_input_check(const char *path, eva_diag *d);

/* Open a regular file for reading (eva_input_check's rules), NULL with diag. */
FILE *eva_open_input(const char *path, eva_diag *d);

typedef struct {
    FILE *fp;                  /* stream to write to */
    char path[EVA_PATH_MAX];   /* path as given, for messages; "-" for stdout */
    char target[EVA_PATH_MAX]; /* the file replaced: path with symlinks followed */
    char tmp[EVA_PATH_MAX];    /* temporary file, "" when written in place */
    int slot;                  /* index in the signal clean-up list, -1 if none */
} eva_atomic;

/* Open `path` for atomic writing ("-" writes to stdout). An existing target
 * keeps its mode and (where permitted) its owner and group. Returns 0 or -1
 * with diag. */
int eva_atomic_open(eva_atomic *a, const char *path, eva_diag *d);

/* Flush, fsync and rename into place. Returns 0 or -1 with diag (the
 * temporary is removed on failure). */
int eva_atomic_commit(eva_atomic *a, eva_diag *d);

/* Write a whole NUL-terminated text to path atomically ("-": stdout).
 * Returns 0 or -1 with diag. */
int eva_write_text(const char *path, const char *text, eva_diag *d);

/* The same for text a formatter allocated, freed here; NULL text (the
 * formatter ran out of memory) is an error naming what: "out of memory
 * while formatting WHAT". */
int eva_write_owned(const char *path, char *text, const char *what, eva_diag *d);

/* Drop the temporary file; the target is untouched. */
void eva_atomic_abort(eva_atomic *a);

/* Let SIGINT, SIGTERM, SIGHUP and SIGPIPE remove every temporary of an open
 * eva_atomic, then end the process by the same signal (status 128+signal
 * to a shell). Signals the parent ignores stay ignored. For headless
 * commands; the explorer has its own handlers. */
void eva_atomic_cleanup_on_signals(void);

/* Directory part of a path ("." if none) into buf. */
void eva_dirname(const char *path, char *buf, size_t n);

/* ---- output path checks (before any work is done) --------------------- */

typedef struct {
    const char *path;   /* file name as given; "-" is standard output */
    const char *role;   /* what it is, for messages: "--csv", "the scenario" */
} eva_named_path;

/* 0 when `path` can be written: its directory exists and takes new files
 * (probed with a temporary that is removed at once), it is not a
 * directory, its name fits. "-" is always fine. -1 with diag otherwise. */
int eva_output_check(const char *path, eva_diag *d);

/* Every output checked with eva_output_check, and none of them the same
 * file as an input or as another output (device and inode; for files that
 * do not exist yet, their directory and name). Devices, FIFOs and "-" may
 * repeat. Returns 0, or -1 with diag naming the output. */
int eva_outputs_check(const eva_named_path *outs, int nout, const eva_named_path *ins, int nin,
                      eva_diag *d);

#endif

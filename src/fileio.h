/* fileio.h — whole-file reads with a size bound, and atomic writes.
 *
 * Everything evadyn writes goes to a temporary file beside the target and is
 * renamed over it only when complete, so a failure never leaves half a file.
 */
#ifndef EVA_FILEIO_H
#define EVA_FILEIO_H

#include <stdio.h>
#include "diag.h"

/* Read a whole file (at most EVA_FILE_MAX bytes, no NUL bytes) into a
 * malloc'd, NUL-terminated buffer. Returns NULL with diag on failure. */
char *eva_read_file(const char *path, eva_diag *d);

typedef struct {
    FILE *fp;                  /* stream to write to */
    char path[EVA_PATH_MAX];   /* final path, "-" for stdout */
    char tmp[EVA_PATH_MAX];    /* temporary file, "" for stdout */
} eva_atomic;

/* Open `path` for atomic writing ("-" writes to stdout). Returns 0 or -1
 * with diag. */
int eva_atomic_open(eva_atomic *a, const char *path, eva_diag *d);

/* Flush, fsync and rename into place. Returns 0 or -1 with diag (the
 * temporary is removed on failure). */
int eva_atomic_commit(eva_atomic *a, eva_diag *d);

/* Drop the temporary file; the target is untouched. */
void eva_atomic_abort(eva_atomic *a);

/* Directory part of a path ("." if none) into buf. */
void eva_dirname(const char *path, char *buf, size_t n);

#endif

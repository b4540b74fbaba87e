/* diag.h — diagnostics for bad input: where it is and what was expected.
 *
 * Bad input is not a crash and not an assert: a reader fills an eva_diag and
 * returns -1; the caller prints it ("evadyn: FILE:LINE:COL: message") and
 * exits with status 2.
 */
#ifndef EVA_DIAG_H
#define EVA_DIAG_H

#include <stdio.h>
#include "evadyn.h"

typedef struct {
    char file[EVA_PATH_MAX]; /* input file, "" when not about a file */
    int line;                /* 1-based line, 0 when unknown */
    int col;                 /* 1-based column, 0 when unknown */
    char msg[512];           /* what was wrong and what was expected */
} eva_diag;

/* Record a diagnostic; file may be NULL, line/col 0 when unknown. Returns -1
 * so that readers can write `return eva_diag_set(...)`. */
int eva_diag_set(eva_diag *d, const char *file, int line, int col,
                 const char *fmt, ...) __attribute__((format(printf, 5, 6)));

/* Clear a diagnostic. */
void eva_diag_clear(eva_diag *d);

/* Format as "FILE:LINE:COL: msg" (or "msg" without a file) into buf. */
void eva_diag_format(const eva_diag *d, char *buf, size_t n);

/* Write s to `to` with control bytes (C0 and DEL) as \xNN, so that text
 * echoed from an input cannot drive the terminal; other bytes as they are. */
void eva_print_escaped(FILE *to, const char *s);

/* Print "evadyn: FILE:LINE:COL: msg\n" to `to`, escaped as above. */
void eva_diag_print(const eva_diag *d, FILE *to);

#endif

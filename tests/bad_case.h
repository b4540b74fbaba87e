/* bad_case.h — tables of rejected inputs for the readers' tests (.eva,
 * .sd): each case a text, where its diagnostic must point and a phrase its
 * message must hold, checked by one loop (built into the test helper
 * library, see json_read.h). */
#ifndef EVA_TEST_BAD_CASE_H
#define EVA_TEST_BAD_CASE_H

#include <stddef.h>

#include "diag.h"

typedef struct {
    const char *text;    /* the whole input */
    int line, col;       /* where the diagnostic must point (1-based) */
    const char *phrase;  /* a part of its message */
} bad_case;

/* A reader under test: text read as file fname into ctx; 0 on success, -1
 * with d set. */
typedef int (*bad_case_reader)(const char *text, const char *fname, void *ctx, eva_diag *d);

/* Every case must be refused (-1) at fname:line:col with its phrase in the
 * message; fails the test on the first that is not, printing the case, what
 * came and the input. */
void bad_cases_check(const bad_case *cases, size_t n, const char *fname, bad_case_reader read,
                     void *ctx);

#endif

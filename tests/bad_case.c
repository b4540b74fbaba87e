/* bad_case.c — see bad_case.h. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "bad_case.h"

void bad_cases_check(const bad_case *cases, size_t n, const char *fname, bad_case_reader read,
                     void *ctx)
{
    size_t i;
    for (i = 0; i < n; i++) {
        const bad_case *c = &cases[i];
        eva_diag d;
        int rc;
        eva_diag_clear(&d);
        rc = read(c->text, fname, ctx, &d);
        if (rc != -1 || strcmp(d.file, fname) != 0 || d.line != c->line || d.col != c->col ||
            !strstr(d.msg, c->phrase))
            fail_msg("case %zu: got rc %d at %s:%d:%d: %s\n  wanted %s:%d:%d with \"%s\"\n"
                     "--- input ---\n%s",
                     i, rc, d.file, d.line, d.col, d.msg, fname, c->line, c->col, c->phrase,
                     c->text);
    }
}

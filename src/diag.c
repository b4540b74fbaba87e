/* diag.c — diagnostics for bad input. */
#include "diag.h"

#include <stdarg.h>
#include <string.h>

int eva_diag_set(eva_diag *d, const char *file, int line, int col,
                 const char *fmt, ...)
{
    va_list ap;
    if (!d)
        return -1;
    snprintf(d->file, sizeof d->file, "%s", file ? file : "");
    d->line = line;
    d->col = col;
    va_start(ap, fmt);
    vsnprintf(d->msg, sizeof d->msg, fmt, ap);
    va_end(ap);
    return -1;
}

void eva_diag_clear(eva_diag *d)
{
    memset(d, 0, sizeof *d);
}

void eva_diag_format(const eva_diag *d, char *buf, size_t n)
{
    if (d->file[0] && d->line > 0 && d->col > 0)
        snprintf(buf, n, "%s:%d:%d: %s", d->file, d->line, d->col, d->msg);
    else if (d->file[0] && d->line > 0)
        snprintf(buf, n, "%s:%d: %s", d->file, d->line, d->msg);
    else if (d->file[0])
        snprintf(buf, n, "%s: %s", d->file, d->msg);
    else
        snprintf(buf, n, "%s", d->msg);
}

void eva_print_escaped(FILE *to, const char *s)
{
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c < 0x20 || c == 0x7f)
            fprintf(to, "\\x%02x", c);
        else
            fputc(c, to);
    }
}

void eva_diag_print(const eva_diag *d, FILE *to)
{
    char buf[EVA_PATH_MAX + 600];
    eva_diag_format(d, buf, sizeof buf);
    fputs("evadyn: ", to);
    eva_print_escaped(to, buf);
    fputc('\n', to);
}

/* sdwrite.c — writing a model as an SD/FAST system description file. */
#include "sdwrite.h"

#include <locale.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"

typedef struct {
    char *buf;  /* text so far, NUL-terminated */
    size_t len; /* bytes used */
    size_t cap; /* bytes allocated */
    int oom;    /* an allocation failed */
} sbuf;

static void put(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void put(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    int w;
    if (b->oom)
        return;
    for (;;) {
        va_start(ap, fmt);
        w = vsnprintf(b->buf + b->len, b->cap - b->len, fmt, ap);
        va_end(ap);
        if (w < 0) {
            b->oom = 1;
            return;
        }
        if ((size_t)w < b->cap - b->len) {
            b->len += (size_t)w;
            return;
        }
        {
            size_t ncap = 2 * b->cap + (size_t)w + 64;
            char *nb = realloc(b->buf, ncap);
            if (!nb) {
                b->oom = 1;
                return;
            }
            b->buf = nb;
            b->cap = ncap;
        }
    }
}

/* The shortest "%.Ng" (N >= 6) that reads back to x; -0 as 0. */
static const char *num(double x, char out[32])
{
    int p;
    if (x == 0.0)
        x = 0.0;
    for (p = 6; p < 17; p++) {
        snprintf(out, 32, "%.*g", p, x);
        if (strtod(out, NULL) == x)
            return out;
    }
    snprintf(out, 32, "%.17g", x);
    return out;
}

static void put_vec(sbuf *b, const char *key, const double v[2])
{
    char x[32], y[32];
    put(b, "  %s = %s %s 0\n", key, num(v[0], x), num(v[1], y));
}

static void put_body(sbuf *b, const eva_model *m, int k)
{
    const eva_body *bd = &m->body[k];
    const char *inb = bd->parent >= 0 ? m->body[bd->parent].name : "$ground";
    char v[32], w[32];
    if (bd->joint == EVA_JOINT_PIN)
        put(b, "\n# pin joint between %s and %s\n", inb, bd->name);
    else
        put(b, "\n# %s welded to %s\n", bd->name, inb);
    put(b, "body = %s  inb = %s  joint = %s\n", bd->name, inb,
        bd->joint == EVA_JOINT_PIN ? "pin" : "weld");
    put(b, "  mass = %s\n", num(bd->mass, v));
    /* Planar: only Izz matters; all three principal moments equal, which
     * every rigid body can have (SD/FAST checks the triangle inequality). */
    num(bd->izz, w);
    put(b, "  inertia = %s %s %s\n", w, w, w);
    put_vec(b, "bodytojoint", bd->btj);
    put_vec(b, "inbtojoint", bd->itj);
    if (bd->joint == EVA_JOINT_PIN)
        put(b, "  pin = 0 0 1\n");
}

char *sdwrite_format(const eva_model *m, const char *header)
{
    sbuf b = {NULL, 0, 0, 0};
    locale_t cloc, old = (locale_t)0;
    char gx[32], gy[32];
    int k;
    b.cap = 4096;
    b.buf = malloc(b.cap);
    if (!b.buf)
        return NULL;
    b.buf[0] = '\0';
    /* '.' as the decimal point whatever the front end's locale. */
    cloc = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (cloc)
        old = uselocale(cloc);
    while (header && *header) {
        const char *e = strchr(header, '\n');
        size_t n = e ? (size_t)(e - header) : strlen(header);
        put(&b, "#%s%.*s\n", n ? " " : "", (int)n, header);
        header += n + (e ? 1 : 0);
    }
    put(&b, "# Sagittal-plane model, x anterior, y superior, z to the right; pins about +z.\n");
    put(&b, "# Reference configuration: all joint angles 0.\n");
    put(&b, "gravity = %s %s 0\n", num(m->gravity[0], gx), num(m->gravity[1], gy));
    for (k = 0; k < m->nbody; k++)
        put_body(&b, m, k);
    if (cloc) {
        uselocale(old);
        freelocale(cloc);
    }
    if (b.oom) {
        free(b.buf);
        return NULL;
    }
    return b.buf;
}

int sdwrite_file(const eva_model *m, const char *header, const char *path, eva_diag *d)
{
    return eva_write_owned(path, sdwrite_format(m, header), "the model", d);
}

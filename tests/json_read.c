/* json_read.c — see json_read.h. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "json_read.h"

/* The reader's position and whether it met an error. */
typedef struct {
    const char *p;       /* next character */
    int err;             /* 1 once the text is invalid */
} jp;

static jv *jvalue(jp *s, int depth);

static void jws(jp *s)
{
    while (*s->p == ' ' || *s->p == '\t' || *s->p == '\n' || *s->p == '\r')
        s->p++;
}

static jv *jnew(jtype t)
{
    jv *v = calloc(1, sizeof *v);
    assert_non_null(v);
    v->type = t;
    return v;
}

static void jpush(jv *v, char *key, jv *item)
{
    v->items = realloc(v->items, sizeof *v->items * (size_t)(v->n + 1));
    assert_non_null(v->items);
    if (v->type == J_OBJ) {
        v->keys = realloc(v->keys, sizeof *v->keys * (size_t)(v->n + 1));
        assert_non_null(v->keys);
        v->keys[v->n] = key;
    }
    v->items[v->n++] = item;
}

static void put_utf8(char **o, unsigned cp)
{
    if (cp < 0x80) {
        *(*o)++ = (char)cp;
    } else if (cp < 0x800) {
        *(*o)++ = (char)(0xc0 | (cp >> 6));
        *(*o)++ = (char)(0x80 | (cp & 0x3f));
    } else {
        *(*o)++ = (char)(0xe0 | (cp >> 12));
        *(*o)++ = (char)(0x80 | ((cp >> 6) & 0x3f));
        *(*o)++ = (char)(0x80 | (cp & 0x3f));
    }
}

static char *jstring(jp *s)
{
    size_t cap = strlen(s->p) + 1;
    char *buf = malloc(cap), *o = buf;
    assert_non_null(buf);
    if (*s->p != '"') {
        s->err = 1;
        free(buf);
        return NULL;
    }
    s->p++;
    while (*s->p && *s->p != '"') {
        unsigned char c = (unsigned char)*s->p;
        if (c < 0x20) {   /* raw control characters are not allowed */
            s->err = 1;
            break;
        }
        if (c == '\\') {
            s->p++;
            switch (*s->p) {
            case '"': *o++ = '"'; break;
            case '\\': *o++ = '\\'; break;
            case '/': *o++ = '/'; break;
            case 'b': *o++ = '\b'; break;
            case 'f': *o++ = '\f'; break;
            case 'n': *o++ = '\n'; break;
            case 'r': *o++ = '\r'; break;
            case 't': *o++ = '\t'; break;
            case 'u': {
                unsigned cp = 0;
                int i;
                for (i = 1; i <= 4; i++) {
                    char h = s->p[i];
                    cp <<= 4;
                    if (h >= '0' && h <= '9')
                        cp |= (unsigned)(h - '0');
                    else if (h >= 'a' && h <= 'f')
                        cp |= (unsigned)(h - 'a' + 10);
                    else if (h >= 'A' && h <= 'F')
                        cp |= (unsigned)(h - 'A' + 10);
                    else
                        s->err = 1;
                }
                if (s->err)
                    break;
                put_utf8(&o, cp);
                s->p += 4;
                break;
            }
            default: s->err = 1;
            }
            if (s->err)
                break;
            s->p++;
        } else {
            *o++ = (char)c;
            s->p++;
        }
    }
    if (*s->p != '"')
        s->err = 1;
    else
        s->p++;
    *o = '\0';
    return buf;
}

static jv *jnumber(jp *s)
{
    const char *q = s->p;
    char *end;
    jv *v;
    /* JSON grammar: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)? */
    if (*q == '-')
        q++;
    if (*q == '0')
        q++;
    else if (*q >= '1' && *q <= '9')
        while (*q >= '0' && *q <= '9')
            q++;
    else {
        s->err = 1;
        return NULL;
    }
    if (*q == '.') {
        q++;
        if (!(*q >= '0' && *q <= '9')) {
            s->err = 1;
            return NULL;
        }
        while (*q >= '0' && *q <= '9')
            q++;
    }
    if (*q == 'e' || *q == 'E') {
        q++;
        if (*q == '+' || *q == '-')
            q++;
        if (!(*q >= '0' && *q <= '9')) {
            s->err = 1;
            return NULL;
        }
        while (*q >= '0' && *q <= '9')
            q++;
    }
    v = jnew(J_NUM);
    v->num = strtod(s->p, &end);
    if (end != q)
        s->err = 1;
    s->p = q;
    return v;
}

/* After a member or an element: 1 when a ',' says another follows, 0 at
 * `close` (consumed) or on anything else (then s->err is set). */
static int jmore(jp *s, char close)
{
    jws(s);
    if (*s->p == ',') {
        s->p++;
        return 1;
    }
    if (*s->p == close)
        s->p++;
    else
        s->err = 1;
    return 0;
}

/* An object or array opened at s->p: the new value in *v, past the
 * bracket; 1 when it closes at once (empty, past the close too). */
static int jopen(jp *s, jtype kind, char close, jv **v)
{
    *v = jnew(kind);
    s->p++;
    jws(s);
    if (*s->p != close)
        return 0;
    s->p++;
    return 1;
}

static jv *jvalue(jp *s, int depth)
{
    jv *v;
    jws(s);
    if (depth > 32) {
        s->err = 1;
        return NULL;
    }
    if (*s->p == '{') {
        if (jopen(s, J_OBJ, '}', &v))
            return v;
        for (;;) {
            char *key;
            jv *item;
            jws(s);
            key = jstring(s);
            if (s->err)
                return v;
            jws(s);
            if (*s->p != ':') {
                s->err = 1;
                return v;
            }
            s->p++;
            item = jvalue(s, depth + 1);
            if (s->err)
                return v;
            jpush(v, key, item);
            if (!jmore(s, '}'))
                return v;
        }
    }
    if (*s->p == '[') {
        if (jopen(s, J_ARR, ']', &v))
            return v;
        for (;;) {
            jv *item = jvalue(s, depth + 1);
            if (s->err)
                return v;
            jpush(v, NULL, item);
            if (!jmore(s, ']'))
                return v;
        }
    }
    if (*s->p == '"') {
        v = jnew(J_STR);
        v->str = jstring(s);
        return v;
    }
    if (!strncmp(s->p, "null", 4)) {
        s->p += 4;
        return jnew(J_NULL);
    }
    if (!strncmp(s->p, "true", 4) || !strncmp(s->p, "false", 5)) {
        v = jnew(J_BOOL);
        v->num = s->p[0] == 't';
        s->p += v->num ? 4 : 5;
        return v;
    }
    return jnumber(s);
}

jv *jparse(const char *text)
{
    jp s = {text, 0};
    jv *v = jvalue(&s, 0);
    jws(&s);
    if (s.err || *s.p)
        fail_msg("invalid JSON near offset %ld: %.40s", (long)(s.p - text), s.p);
    return v;
}

void jfree(jv *v)
{
    int i;
    if (!v)
        return;
    for (i = 0; i < v->n; i++) {
        jfree(v->items[i]);
        if (v->keys)
            free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
    free(v->str);
    free(v);
}

jv *jfind(const jv *o, const char *key)
{
    int i;
    assert_non_null(o);
    assert_int_equal(o->type, J_OBJ);
    for (i = 0; i < o->n; i++)
        if (!strcmp(o->keys[i], key))
            return o->items[i];
    return NULL;
}

jv *jget(const jv *o, const char *key)
{
    jv *v = jfind(o, key);
    if (!v)
        fail_msg("JSON key \"%s\" missing", key);
    return v;
}

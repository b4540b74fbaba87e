/* text.c — see text.h. */
#include "text.h"

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int txt_blank(int c)
{
    return c == ' ' || c == '\t';
}

int txt_ctrl(int c)
{
    return (c >= 0 && c < 0x20) || c == 0x7f;
}

size_t txt_utf8_seq(const char *s, size_t avail)
{
    const unsigned char *u = (const unsigned char *)s;
    unsigned lo = 0x80, hi = 0xbf; /* range of the second byte */
    size_t n, k;
    if (avail == 0)
        return 0;
    if (u[0] < 0x80)
        return 1;
    if (u[0] >= 0xc2 && u[0] <= 0xdf)
        n = 2;
    else if (u[0] >= 0xe0 && u[0] <= 0xef)
        n = 3;
    else if (u[0] >= 0xf0 && u[0] <= 0xf4)
        n = 4;
    else
        return 0; /* a continuation byte, 0xc0/0xc1 (overlong) or 0xf5.. */
    if (u[0] == 0xe0)
        lo = 0xa0; /* overlong below U+0800 */
    else if (u[0] == 0xed)
        hi = 0x9f; /* surrogates U+D800..DFFF */
    else if (u[0] == 0xf0)
        lo = 0x90; /* overlong below U+10000 */
    else if (u[0] == 0xf4)
        hi = 0x8f; /* above U+10FFFF */
    if (avail < n || u[1] < lo || u[1] > hi)
        return 0;
    for (k = 2; k < n; k++)
        if (u[k] < 0x80 || u[k] > 0xbf)
            return 0;
    return n;
}

size_t txt_utf8_prefix(const char *s, size_t len)
{
    size_t i = 0, n;
    while (i < len && (n = txt_utf8_seq(s + i, len - i)) > 0)
        i += n;
    return i;
}

const char *txt_echo(const char *s, size_t len, size_t max, char *buf, size_t n)
{
    size_t i = 0, o = 0, m = len > max ? max : len;
    if (m > n - 4)
        m = n - 4;
    /* control bytes and bytes that are not UTF-8 shown as '?'; a character
     * is copied whole or not at all */
    while (i < m) {
        size_t k = txt_utf8_seq(s + i, len - i);
        if (k == 0 || txt_ctrl((unsigned char)s[i])) {
            buf[o++] = '?';
            i++;
        } else if (i + k > m)
            break;
        else {
            memcpy(buf + o, s + i, k);
            o += k;
            i += k;
        }
    }
    if (i < len) {
        memcpy(buf + o, "...", 3);
        o += 3;
    }
    buf[o] = '\0';
    return buf;
}

static int ascii_lower(int c)
{
    return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c;
}

int txt_word_eq(const char *a, const char *b)
{
    return txt_word_eqn(a, strlen(a), b);
}

int txt_word_eqn(const char *a, size_t alen, const char *b)
{
    size_t i;
    for (i = 0; i < alen; i++)
        if (!b[i] || ascii_lower((unsigned char)a[i]) != ascii_lower((unsigned char)b[i]))
            return 0;
    return b[alen] == '\0';
}

/* ------------------------------------------------------------------ */
/* The C locale, made once for every thread                            */

static locale_t c_loc = (locale_t)0;
static pthread_once_t c_loc_once = PTHREAD_ONCE_INIT;

static void c_loc_make(void)
{
    c_loc = newlocale(LC_ALL_MASK, "C", (locale_t)0);
}

/* Switch the calling thread to the C locale; returns the locale to restore
 * (0 when the C locale could not be made: then nothing was switched). */
static locale_t c_enter(void)
{
    pthread_once(&c_loc_once, c_loc_make);
    return c_loc != (locale_t)0 ? uselocale(c_loc) : (locale_t)0;
}

static void c_leave(locale_t old)
{
    if (old != (locale_t)0)
        uselocale(old);
}

/* ------------------------------------------------------------------ */
/* Numbers                                                             */

txt_num txt_parse_number(const char *s, size_t len, double *out, size_t *stop)
{
    char small[128], *buf = small, *end;
    double v;
    size_t i, used;
    int plain = 1, e;
    locale_t old;
    if (stop)
        *stop = 0;
    if (len == 0 || txt_blank((unsigned char)s[0]))
        return TXT_NUM_JUNK;
    for (i = 0; i < len; i++)
        if (s[i] == '\0' || !strchr("0123456789+-.eE", s[i]))
            plain = 0;
    if (len >= sizeof small && !(buf = malloc(len + 1)))
        return TXT_NUM_JUNK; /* longer than any number written by hand */
    memcpy(buf, s, len);
    buf[len] = '\0';
    old = c_enter();
    errno = 0;
    v = strtod(buf, &end);
    e = errno;
    c_leave(old);
    used = (size_t)(end - buf);
    if (buf != small)
        free(buf);
    if (stop)
        *stop = used;
    if (used != len)
        return TXT_NUM_JUNK;
    if (e == ERANGE && fabs(v) > 1.0)
        return TXT_NUM_HUGE;
    if (!isfinite(v))
        return TXT_NUM_NONFINITE;
    if (!plain)
        return TXT_NUM_JUNK; /* hexadecimal and the like */
    *out = v;
    return TXT_NUM_OK;
}

int txt_parse_long(const char *s, long lo, long hi, long *out, const char **end)
{
    char *e;
    errno = 0;
    *out = strtol(s, &e, 10);
    if (end)
        *end = e;
    if (e == s || errno == ERANGE || (!end && *e != '\0'))
        return -1;
    return *out < lo || *out > hi ? -1 : 0;
}

const char *txt_num_why(txt_num r)
{
    switch (r) {
    case TXT_NUM_OK: return "";
    case TXT_NUM_JUNK: return " (not a number)";
    case TXT_NUM_NONFINITE: return " (not a finite number)";
    case TXT_NUM_HUGE: return " (too large for a double)";
    }
    return " (out of range)";
}

void txt_fmt_double(double v, char *buf, size_t n)
{
    char tmp[64], out[64];
    int p;
    size_t i, o = 0;
    locale_t old = c_enter();
    for (p = 15; p <= 17; p++) {
        double r;
        snprintf(tmp, sizeof tmp, "%.*g", p, v);
        r = strtod(tmp, NULL);
        if (memcmp(&r, &v, sizeof v) == 0)
            break;
    }
    c_leave(old);
    for (i = 0; tmp[i] && o < sizeof out - 1; i++) {
        out[o++] = tmp[i];
        if (tmp[i] == 'e') {
            i++;
            if (tmp[i] == '-')
                out[o++] = '-';
            else if (tmp[i] != '+')
                i--;
            while (tmp[i + 1] == '0' && tmp[i + 2] >= '0' && tmp[i + 2] <= '9')
                i++;
        }
    }
    out[o] = '\0';
    snprintf(buf, n, "%s", out);
}

/* ------------------------------------------------------------------ */
/* CSV and the clock                                                   */

static int needs_quotes(const char *s, char sep)
{
    for (; s && *s; s++)
        if (*s == sep || *s == '"' || *s == '\n' || *s == '\r')
            return 1;
    return 0;
}

static void put_quoted(FILE *out, const char *s)
{
    for (; s && *s; s++) {
        if (*s == '"')
            fputc('"', out);
        fputc(*s, out);
    }
}

void txt_csv_field(FILE *out, char sep, const char *text, const char *suffix)
{
    if (!needs_quotes(text, sep) && !needs_quotes(suffix, sep)) {
        fputs(text, out);
        if (suffix)
            fputs(suffix, out);
        return;
    }
    fputc('"', out);
    put_quoted(out, text);
    put_quoted(out, suffix);
    fputc('"', out);
}

double txt_clock_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

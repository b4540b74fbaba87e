/* sdfile_lex.c — the .sd reader's lexer: words and '=', comments, line
 * length checks, keywords and numbers (the rules in sdfile.c's header
 * comment). The statement reader in sdfile.c consumes its tokens.
 */
#include "sdfile_impl.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "evadyn.h"
#include "text.h"

/* ---- small ASCII helpers (locale independent) ------------------------- */

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

int sd_is_digit(char c)
{
    return c >= '0' && c <= '9';
}

int sd_is_alpha(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

static char to_lower(char c)
{
    return (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c;
}

/* Case-insensitive: does s[0..n) equal the NUL-terminated word w? */
int sd_word_eq(const char *s, size_t n, const char *w)
{
    size_t i;
    for (i = 0; i < n; i++)
        if (w[i] == '\0' || to_lower(s[i]) != to_lower(w[i]))
            return 0;
    return w[n] == '\0';
}

/* A printable, bounded copy of a token for messages. */
/* Token text for a message (at most 40 bytes, txt_echo). */
static const char *show(const char *s, size_t n, char buf[64])
{
    return txt_echo(s, n, 40, buf, 64);
}

const char *sd_show_tok(const tok *t, char buf[64])
{
    if (t->kind == T_END)
        return "end of file";
    return show(t->s, t->len, buf);
}

static int check_line(ctx *c)
{
    lexer *lx = &c->lx;
    size_t n = strcspn(lx->line_start, "\n");
    if (n > 0 && lx->line_start[n - 1] == '\r')
        n--;
    lx->line_ok = 1;
    if (n > EVA_LINE_MAX)
        return eva_diag_set(c->d, c->fname, lx->line, EVA_LINE_MAX + 1,
                            "line is longer than the limit of %d characters", EVA_LINE_MAX);
    return 0;
}

/* Next token into *t. Returns 0, or -1 with diag (line too long). */
int sd_lex_next(ctx *c, tok *t)
{
    lexer *lx = &c->lx;
    const char *p;
    if (!lx->line_ok && check_line(c) < 0)
        return -1;
    for (;;) {
        p = lx->p;
        while (is_space(*p))
            p++;
        if (*p == '#')
            while (*p && *p != '\n')
                p++;
        if (*p == '\n') {
            lx->p = p + 1;
            lx->line_start = lx->p;
            lx->line++;
            if (check_line(c) < 0)
                return -1;
            continue;
        }
        break;
    }
    t->s = p;
    t->line = lx->line;
    t->col = (int)(p - lx->line_start) + 1;
    if (*p == '\0') {
        t->kind = T_END;
        t->len = 0;
    } else if (*p == '=') {
        t->kind = T_EQ;
        t->len = 1;
        p++;
    } else {
        t->kind = T_WORD;
        while (*p && !is_space(*p) && *p != '\n' && *p != '=' && *p != '#')
            p++;
        t->len = (size_t)(p - t->s);
    }
    lx->p = p;
    return 0;
}

/* Look at the next token without consuming it. */
int sd_lex_peek(ctx *c, tok *t)
{
    lexer save = c->lx;
    int r = sd_lex_next(c, t);
    c->lx = save;
    return r;
}

/* ---- keywords ---------------------------------------------------------- */

static const struct {
    const char *word;
    kw_id id;
} keywords[] = {
    {"gravity", KW_GRAVITY},       {"language", KW_LANGUAGE},
    {"prefix", KW_PREFIX},         {"body", KW_BODY},
    {"inb", KW_INB},               {"inboard", KW_INB},
    {"joint", KW_JOINT},           {"mass", KW_MASS},
    {"inertia", KW_INERTIA},       {"bodytojoint", KW_BTJ},
    {"btj", KW_BTJ},               {"inbtojoint", KW_ITJ},
    {"itj", KW_ITJ},               {"pin", KW_PIN},
    {"prescribed", KW_PRESCRIBED}, {"loop", KW_LOOP},
    {"loops", KW_LOOP},            {"loopjoint", KW_LOOP},
    {"constraint", KW_CONSTRAINT}, {"constraints", KW_CONSTRAINT},
    {"stabvel", KW_STAB},          {"stabpos", KW_STAB},
};

kw_id sd_keyword_of(const tok *t)
{
    size_t i;
    if (t->kind != T_WORD)
        return KW_NONE;
    for (i = 0; i < sizeof keywords / sizeof keywords[0]; i++)
        if (sd_word_eq(t->s, t->len, keywords[i].word))
            return keywords[i].id;
    return KW_NONE;
}

/* ---- numbers ----------------------------------------------------------- */

int sd_looks_numeric(const tok *t)
{
    char ch;
    size_t i = 0;
    if (t->kind != T_WORD)
        return 0;
    ch = t->s[0];
    if (sd_is_digit(ch) || ch == '+' || ch == '-' || ch == '.' || ch == '?')
        return 1;
    /* nan / inf / infinity, so that they get a "not finite" message */
    while (i < t->len && sd_is_alpha(t->s[i]))
        i++;
    return sd_word_eq(t->s, i, "nan") || sd_word_eq(t->s, i, "inf") ||
           sd_word_eq(t->s, i, "infinity");
}

static int parse_number(ctx *c, const tok *t, int allow_bare, num *out)
{
    const char *s = t->s;
    size_t n = t->len, i = 0, j, digits = 0, stop;
    char buf[64];
    double v = 0.0;
    txt_num r;
    out->line = t->line;
    out->col = t->col;
    out->bare = 0;
    out->v = 0.0;
    if (n > 0 && s[n - 1] == '?')
        n--;
    if (n == 0) {
        if (allow_bare) {
            out->bare = 1;
            return 0;
        }
        return eva_diag_set(c->d, c->fname, t->line, t->col,
                            "a bare '?' (a value left to run time) is not supported here: "
                            "evadyn needs a value, e.g. 1.5?");
    }
    j = (s[0] == '+' || s[0] == '-') ? 1 : 0;
    if (sd_word_eq(s + j, n - j, "nan") || sd_word_eq(s + j, n - j, "inf") ||
        sd_word_eq(s + j, n - j, "infinity"))
        return eva_diag_set(c->d, c->fname, t->line, t->col,
                            "'%s' is not a finite number: every value must be finite",
                            show(s, t->len, buf));
    /* [+-] (digits [. digits] | . digits) [(e|E) [+-] digits] */
    i = j;
    while (i < n && sd_is_digit(s[i]))
        i++, digits++;
    if (i < n && s[i] == '.') {
        i++;
        while (i < n && sd_is_digit(s[i]))
            i++, digits++;
    }
    if (digits > 0 && i < n && (s[i] == 'e' || s[i] == 'E')) {
        size_t k = i + 1, ed = 0;
        if (k < n && (s[k] == '+' || s[k] == '-'))
            k++;
        while (k < n && sd_is_digit(s[k]))
            k++, ed++;
        if (ed > 0)
            i = k;
    }
    if (digits == 0)
        return eva_diag_set(c->d, c->fname, t->line, t->col,
                            "expected a number, found '%s': write a decimal number such as "
                            "1.5, -2e-3 or 0.8?", show(s, t->len, buf));
    if (i != n) {
        char cb[64];
        return eva_diag_set(c->d, c->fname, t->line, t->col + (int)i,
                            "unexpected '%s' after the number in '%s': expected a decimal "
                            "number such as 1.5, -2e-3 or 0.8?", show(s + i, 1, cb),
                            show(s, t->len, buf));
    }
    r = txt_parse_number(s, n, &v, &stop);
    if (r == TXT_NUM_JUNK)
        return eva_diag_set(c->d, c->fname, t->line, t->col + (int)stop,
                            "cannot read the number '%s'", show(s, t->len, buf));
    if (r != TXT_NUM_OK)
        return eva_diag_set(c->d, c->fname, t->line, t->col,
                            "number '%s' is out of range: every value must be a finite double",
                            show(s, t->len, buf));
    if (fabs(v) > SD_VALUE_MAX)
        return eva_diag_set(c->d, c->fname, t->line, t->col,
                            "number '%s' is out of range: evadyn takes values up to %g in "
                            "magnitude (SI units)", show(s, t->len, buf), SD_VALUE_MAX);
    out->v = v;
    return 0;
}

/* After `kw =`: read the numbers that follow, up to NUM_CAP of them (the
 * statement then checks the count). */
int sd_read_numbers(ctx *c, int allow_bare, num *out, int *count)
{
    tok t;
    *count = 0;
    while (*count < NUM_CAP) {
        if (sd_lex_peek(c, &t) < 0)
            return -1;
        if (!sd_looks_numeric(&t))
            break;
        (void)sd_lex_next(c, &t);
        if (parse_number(c, &t, allow_bare, &out[*count]) < 0)
            return -1;
        (*count)++;
    }
    return 0;
}

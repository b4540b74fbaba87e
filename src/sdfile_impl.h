/* sdfile_impl.h — what the .sd reader's lexer (sdfile_lex.c: tokens,
 * keywords, numbers) gives its statement reader (sdfile.c). Private to
 * sdfile*.c.
 */
#ifndef EVA_SDFILE_IMPL_H
#define EVA_SDFILE_IMPL_H

#include <stddef.h>

#include "diag.h"

/* ---- lexer ------------------------------------------------------------- */

typedef enum { T_END, T_WORD, T_EQ } tok_kind;

typedef struct {
    tok_kind kind;
    const char *s; /* start of the token in the text */
    size_t len;    /* bytes */
    int line;      /* 1-based */
    int col;       /* 1-based byte column */
} tok;

typedef struct {
    const char *p;          /* next unread character */
    const char *line_start; /* first character of the current line */
    int line;               /* 1-based current line */
    int line_ok;            /* the current line's length has been checked */
} lexer;

typedef struct {
    const char *fname; /* for diagnostics, never NULL */
    eva_diag *d;
    lexer lx;
} ctx;


typedef enum {
    KW_NONE = 0,
    KW_GRAVITY,
    KW_LANGUAGE,
    KW_PREFIX,
    KW_BODY,
    KW_INB,
    KW_JOINT,
    KW_MASS,
    KW_INERTIA,
    KW_BTJ,
    KW_ITJ,
    KW_PIN,
    KW_PRESCRIBED,
    KW_LOOP,       /* rejected */
    KW_CONSTRAINT, /* rejected */
    KW_STAB,       /* rejected */
    KW_COUNT
} kw_id;

typedef struct {
    double v;  /* value (0 when bare) */
    int bare;  /* the token was a lone '?' */
    int line;  /* where the token is */
    int col;
} num;

#define NUM_CAP 10 /* one more than the largest count any statement takes */
#define SD_VALUE_MAX 1e12 /* largest magnitude of any number (SI units) */

/* ASCII classes, locale independent. */
int sd_is_alpha(char c);
int sd_is_digit(char c);
/* The keyword a word token spells (any case), KW_NONE if none. */
kw_id sd_keyword_of(const tok *t);
/* Next token into *t. Returns 0, or -1 with diag (line too long). */
int sd_lex_next(ctx *c, tok *t);
/* The next token without consuming it. */
int sd_lex_peek(ctx *c, tok *t);
/* 1 when a word token starts like a number (or is a bare '?'). */
int sd_looks_numeric(const tok *t);
/* After `kw =`: the numbers that follow, up to NUM_CAP of them, into
 * out[*count]; allow_bare accepts a lone '?'. Returns 0 or -1 with diag. */
int sd_read_numbers(ctx *c, int allow_bare, num *out, int *count);
/* A printable, bounded copy of a token for messages. */
const char *sd_show_tok(const tok *t, char buf[64]);
/* Case-insensitive: does s[0..n) equal the NUL-terminated word w? */
int sd_word_eq(const char *s, size_t n, const char *w);

#endif

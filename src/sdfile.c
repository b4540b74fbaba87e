/* sdfile.c — reader for the planar subset of SD/FAST system description
 * files (.sd), SPEC §2.
 *
 * Grammar, as read here:
 *
 *   file       := statement*
 *   statement  := KEYWORD '=' values | 'prescribed' [ '=' numbers ]
 *   values     := NAME | WORD | number+
 *
 * Tokens are words (maximal runs of characters other than white space, '='
 * and '#') and '='; '#' starts a comment that runs to the end of the line.
 * Statements are free-form: several may share a line and a statement's
 * numbers are all the number-looking tokens that follow its '=', across
 * line ends, up to the next keyword. Keywords and joint types are
 * case-insensitive; body names are case-sensitive, but two bodies may not
 * differ only in case, and `$ground` is matched in any case.
 *
 * Decisions the SD/FAST manual leaves to us (documented in evadyn(1)):
 *   - bodytojoint / inbtojoint default to 0 0 0 when absent, inertia to 0,
 *     and the pin axis of a pin joint to 0 0 1. `inb`, `joint` and `mass`
 *     are required for every body.
 *   - A pin axis must be 0 0 z with z > 0 (any positive length; SD/FAST
 *     normalises it). 0 0 -1 is rejected rather than flipped.
 *   - Vectors (gravity, bodytojoint, inbtojoint) take exactly 3 numbers and
 *     the z component must be 0.
 *   - inertia takes 3 numbers (principal moments Ixx Iyy Izz) or 9 (the
 *     matrix by rows). In the 9-number form a bare '?' in an off-diagonal
 *     position stands for its symmetric entry, which must then be a number;
 *     given entries must be symmetric; diagonal entries must be >= 0. Only
 *     Izz is kept.
 *   - mass must be >= 0 (a massless body is allowed).
 *   - A number is decimal: [+-] digits [. digits] [e [+-] digits], optionally
 *     followed by '?'; hex, nan and inf are rejected, as are values that
 *     overflow a double (underflow to zero is accepted) and magnitudes above
 *     SD_VALUE_MAX, so that every sum and product of a model (total mass,
 *     c.m., mass matrix) stays finite.
 *   - A bare '?' anywhere else (SD/FAST's "value given at run time") is
 *     rejected: evadyn needs a value.
 *   - `language = WORD` and `prefix = WORD` are accepted with no effect; the
 *     word is optional (taken only when on the same line). `prescribed`
 *     and `prescribed = numbers` are accepted with no effect.
 *   - A statement may appear only once per body (`gravity` once per file);
 *     `language`, `prefix` and `prescribed` may repeat.
 *   - A weld joint may not have a `pin =` statement.
 *   - Columns count bytes from 1 (a tab is one column).
 *   - On error the model is left partly filled and must not be used.
 *
 * The lexer (tokens, keywords, numbers) is sdfile_lex.c.
 */
#include "sdfile.h"
#include "sdfile_impl.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "text.h"


/* What the planar subset supports, for messages. */
#define SUBSET_BODIES \
    "the planar subset supports a tree of bodies, each joined to its inboard " \
    "body by one pin (about z) or weld"
#define SUBSET_KEYWORDS \
    "the planar subset supports gravity, language, prefix, body, inb, joint, " \
    "mass, inertia, bodytojoint, inbtojoint, pin and prescribed"
#define SUBSET_JOINTS "the planar subset supports pin (about z) and weld"
#define SUBSET_PLANE "the planar subset supports vectors in the x-y plane only"

/* ---- the parser -------------------------------------------------------- */

typedef struct {
    int active;              /* a body is open */
    tok kw;                  /* its "body" keyword token */
    char name[EVA_NAME_MAX]; /* its name */
    int seen[KW_COUNT];      /* line of the first statement of each kind, 0 if none */
    tok seen_tok[KW_COUNT];  /* that statement's keyword token */
    int parent;              /* inboard index, -1 for $ground */
    eva_joint_type joint;
    double mass;             /* kg */
    double izz;              /* kg*m^2 */
    double btj[2];           /* m */
    double itj[2];           /* m */
} pending;

typedef struct {
    ctx c;
    eva_model *m;
    int gravity_line; /* line of the gravity statement, 0 if none */
    pending b;
} parser;

static int expect_eq(parser *ps, const tok *kw)
{
    tok t;
    char b1[64], b2[64];
    if (sd_lex_next(&ps->c, &t) < 0)
        return -1;
    if (t.kind == T_EQ)
        return 0;
    if (t.kind == T_END)
        return eva_diag_set(ps->c.d, ps->c.fname, kw->line, kw->col + (int)kw->len,
                            "expected '=' after '%s'", sd_show_tok(kw, b1));
    return eva_diag_set(ps->c.d, ps->c.fname, t.line, t.col,
                        "expected '=' after '%s', found '%s'", sd_show_tok(kw, b1),
                        sd_show_tok(&t, b2));
}

/* Position just after the '=' that was consumed last: for "missing value"
 * diagnostics at end of file. */
static tok after_last(parser *ps)
{
    tok t;
    t.kind = T_END;
    t.s = ps->c.lx.p;
    t.len = 0;
    t.line = ps->c.lx.line;
    t.col = (int)(ps->c.lx.p - ps->c.lx.line_start) + 1;
    return t;
}

/* '=' and then a single word (name or type) after keyword kw. */
static int expect_eq_word(parser *ps, const tok *kw, const char *what, tok *t)
{
    char b1[64], b2[64];
    tok eq_end;
    if (expect_eq(ps, kw) < 0)
        return -1;
    eq_end = after_last(ps);
    if (sd_lex_next(&ps->c, t) < 0)
        return -1;
    if (t->kind == T_WORD)
        return 0;
    if (t->kind == T_END)
        return eva_diag_set(ps->c.d, ps->c.fname, eq_end.line, eq_end.col,
                            "expected %s after '%s =', found end of file", what,
                            sd_show_tok(kw, b1));
    return eva_diag_set(ps->c.d, ps->c.fname, t->line, t->col,
                        "expected %s after '%s =', found '%s'", what, sd_show_tok(kw, b1),
                        sd_show_tok(t, b2));
}

/* Too few numbers after `kw =` (n of them read): point at what stopped the
 * list. A word that is no keyword (mass = x) or a second '=' is the offending token;
 * otherwise (the next statement, end of file) the place just after the
 * last number or the '=', saying what came instead. */
static int too_few_numbers(parser *ps, const tok *kw, int n, const char *what)
{
    char b[64], b2[64];
    tok t, end = after_last(ps);
    if (sd_lex_peek(&ps->c, &t) < 0)
        return -1;
    if (t.kind == T_EQ || (t.kind == T_WORD && sd_keyword_of(&t) == KW_NONE))
        return eva_diag_set(ps->c.d, ps->c.fname, t.line, t.col,
                            "'%s' takes %s: expected %s, found '%s'", sd_show_tok(kw, b), what,
                            n ? "another number" : "a number", sd_show_tok(&t, b2));
    return eva_diag_set(ps->c.d, ps->c.fname, end.line, end.col,
                        "'%s' takes %s, found %d before %s%s%s", sd_show_tok(kw, b), what, n,
                        t.kind == T_END ? "" : "'", sd_show_tok(&t, b2),
                        t.kind == T_END ? "" : "'");
}

static int count_error(parser *ps, const tok *kw, const num *v, int n, int want,
                       const char *what)
{
    char b[64];
    if (n > want)
        return eva_diag_set(ps->c.d, ps->c.fname, v[want].line, v[want].col,
                            "too many numbers for '%s': it takes %s", sd_show_tok(kw, b), what);
    return too_few_numbers(ps, kw, n, what);
}

/* Exactly 3 numbers, the z component 0. */
static int read_plane_vector(parser *ps, const tok *kw, double out[2])
{
    num v[NUM_CAP];
    int n;
    char b[64];
    if (sd_read_numbers(&ps->c, 0, v, &n) < 0)
        return -1;
    if (n != 3)
        return count_error(ps, kw, v, n, 3, "3 numbers (x y z)");
    if (v[2].v != 0.0)
        return eva_diag_set(ps->c.d, ps->c.fname, v[2].line, v[2].col,
                            "z component of '%s' must be 0: " SUBSET_PLANE, sd_show_tok(kw, b));
    out[0] = v[0].v;
    out[1] = v[1].v;
    return 0;
}

static int valid_name(parser *ps, const tok *t)
{
    char b[64];
    size_t i;
    int ok = sd_is_alpha(t->s[0]) || t->s[0] == '_';
    for (i = 1; ok && i < t->len; i++)
        ok = sd_is_alpha(t->s[i]) || sd_is_digit(t->s[i]) || t->s[i] == '_';
    if (!ok)
        return eva_diag_set(ps->c.d, ps->c.fname, t->line, t->col,
                            "body name '%s' is not valid: use letters, digits and '_', "
                            "starting with a letter or '_'", sd_show_tok(t, b));
    if (t->len >= EVA_NAME_MAX)
        return eva_diag_set(ps->c.d, ps->c.fname, t->line, t->col,
                            "body name '%s' is longer than %d characters", sd_show_tok(t, b),
                            EVA_NAME_MAX - 1);
    if (sd_keyword_of(t) != KW_NONE)
        return eva_diag_set(ps->c.d, ps->c.fname, t->line, t->col,
                            "'%s' is a keyword, not a body name: expected a name after "
                            "'body ='", sd_show_tok(t, b));
    return 0;
}

/* Body index whose name matches t in any case, -1 if none. */
static int find_body_nocase(const eva_model *m, const tok *t)
{
    int k;
    for (k = 0; k < m->nbody; k++)
        if (sd_word_eq(t->s, t->len, m->body[k].name))
            return k;
    return -1;
}

/* Close the open body: check it is complete and add it to the model. */
static int commit_body(parser *ps)
{
    pending *b = &ps->b;
    eva_diag *d = ps->c.d;
    const char *f = ps->c.fname;
    int k;
    if (!b->active)
        return 0;
    b->active = 0;
    if (!b->seen[KW_INB])
        return eva_diag_set(d, f, b->kw.line, b->kw.col,
                            "body '%s' has no 'inb =' statement: every body needs its inboard "
                            "body ($ground or a body defined earlier)", b->name);
    if (!b->seen[KW_JOINT])
        return eva_diag_set(d, f, b->kw.line, b->kw.col,
                            "body '%s' has no 'joint =' statement: every body needs a joint "
                            "to its inboard body (pin or weld)", b->name);
    if (!b->seen[KW_MASS])
        return eva_diag_set(d, f, b->kw.line, b->kw.col,
                            "body '%s' has no 'mass =' statement: every body needs a mass",
                            b->name);
    if (b->joint == EVA_JOINT_WELD && b->seen[KW_PIN])
        return eva_diag_set(d, f, b->seen_tok[KW_PIN].line, b->seen_tok[KW_PIN].col,
                            "body '%s' has a weld joint, which has no pin axis: remove "
                            "'pin =' or make the joint a pin", b->name);
    k = eva_model_add_body(ps->m, b->name, b->parent, b->joint, b->mass, b->izz, b->btj,
                           b->itj, d);
    if (k < 0) {
        /* Limits were checked before; keep the position if it happens. */
        d->line = b->kw.line;
        d->col = b->kw.col;
        return -1;
    }
    ps->m->body[k].line = b->kw.line;
    return 0;
}

static int stmt_body(parser *ps, const tok *kw)
{
    tok name;
    char bn[64];
    int k;
    if (expect_eq_word(ps, kw, "a body name", &name) < 0)
        return -1;
    if (commit_body(ps) < 0)
        return -1;
    if (sd_word_eq(name.s, name.len, "$ground"))
        return eva_diag_set(ps->c.d, ps->c.fname, name.line, name.col,
                            "'$ground' is reserved for the ground, not a body name");
    if (valid_name(ps, &name) < 0)
        return -1;
    k = find_body_nocase(ps->m, &name);
    if (k >= 0)
        return eva_diag_set(ps->c.d, ps->c.fname, name.line, name.col,
                            "duplicate body name '%s' (body '%s' is on line %d): every body "
                            "needs its own name (names differing only in case count as the "
                            "same)", sd_show_tok(&name, bn), ps->m->body[k].name,
                            ps->m->body[k].line);
    if (ps->m->nbody >= EVA_MAX_BODIES)
        return eva_diag_set(ps->c.d, ps->c.fname, kw->line, kw->col,
                            "too many bodies: the limit is %d", EVA_MAX_BODIES);
    memset(&ps->b, 0, sizeof ps->b);
    ps->b.active = 1;
    ps->b.kw = *kw;
    memcpy(ps->b.name, name.s, name.len);
    ps->b.name[name.len] = '\0';
    ps->b.parent = -1;
    ps->b.joint = EVA_JOINT_PIN;
    return 0;
}

static int stmt_inb(parser *ps, const tok *kw)
{
    tok name;
    char b1[64];
    int k;
    if (expect_eq_word(ps, kw, "an inboard body name", &name) < 0)
        return -1;
    if (sd_word_eq(name.s, name.len, "$ground")) {
        ps->b.parent = -1;
        return 0;
    }
    if (name.len == strlen(ps->b.name) && memcmp(name.s, ps->b.name, name.len) == 0)
        return eva_diag_set(ps->c.d, ps->c.fname, name.line, name.col,
                            "body '%s' cannot be its own inboard body: expected $ground or a "
                            "body defined earlier", ps->b.name);
    for (k = 0; k < ps->m->nbody; k++) {
        const char *bn = ps->m->body[k].name;
        if (name.len == strlen(bn) && memcmp(name.s, bn, name.len) == 0) {
            ps->b.parent = k;
            return 0;
        }
    }
    k = find_body_nocase(ps->m, &name);
    if (k >= 0)
        return eva_diag_set(ps->c.d, ps->c.fname, name.line, name.col,
                            "unknown inboard body '%s' (names are case-sensitive: did you "
                            "mean '%s'?)", sd_show_tok(&name, b1), ps->m->body[k].name);
    return eva_diag_set(ps->c.d, ps->c.fname, name.line, name.col,
                        "unknown inboard body '%s': expected $ground or a body defined "
                        "earlier in the file", sd_show_tok(&name, b1));
}

static int stmt_joint(parser *ps, const tok *kw)
{
    static const char *const unsupported[] = {
        "slider", "sliding", "ujoint", "gimbal", "3dpin", "ball", "free", "sixdof",
        "6dof", "bearing", "bushing", "cylinder", "cylindrical", "planar", "rslider",
        "rpin", "rplanar", "rbearing", "rbushing", "rsixdof", "rfree", "rball",
        "universal", "revolute", "prismatic", "translational",
    };
    tok t;
    char b1[64];
    size_t i;
    if (expect_eq_word(ps, kw, "a joint type (pin or weld)", &t) < 0)
        return -1;
    if (sd_word_eq(t.s, t.len, "pin")) {
        ps->b.joint = EVA_JOINT_PIN;
        return 0;
    }
    if (sd_word_eq(t.s, t.len, "weld")) {
        ps->b.joint = EVA_JOINT_WELD;
        return 0;
    }
    for (i = 0; i < sizeof unsupported / sizeof unsupported[0]; i++)
        if (sd_word_eq(t.s, t.len, unsupported[i]))
            return eva_diag_set(ps->c.d, ps->c.fname, t.line, t.col,
                                "joint type '%s' is not supported: " SUBSET_JOINTS,
                                sd_show_tok(&t, b1));
    return eva_diag_set(ps->c.d, ps->c.fname, t.line, t.col,
                        "unknown joint type '%s': " SUBSET_JOINTS, sd_show_tok(&t, b1));
}

static int stmt_mass(parser *ps, const tok *kw)
{
    num v[NUM_CAP];
    int n;
    if (expect_eq(ps, kw) < 0 || sd_read_numbers(&ps->c, 0, v, &n) < 0)
        return -1;
    if (n != 1)
        return count_error(ps, kw, v, n, 1, "1 number (kg)");
    if (v[0].v < 0.0)
        return eva_diag_set(ps->c.d, ps->c.fname, v[0].line, v[0].col,
                            "mass must not be negative");
    ps->b.mass = v[0].v;
    return 0;
}

static int stmt_inertia(parser *ps, const tok *kw)
{
    static const char *const entry[9] = {"Ixx", "Ixy", "Ixz", "Iyx", "Iyy",
                                         "Iyz", "Izx", "Izy", "Izz"};
    num v[NUM_CAP];
    double a[9];
    int n, i, r, col;
    if (expect_eq(ps, kw) < 0 || sd_read_numbers(&ps->c, 1, v, &n) < 0)
        return -1;
    if (n > 9)
        return count_error(ps, kw, v, n, 9, "3 numbers (Ixx Iyy Izz) or 9 (the matrix by rows)");
    if (n != 3 && n != 9)
        return too_few_numbers(ps, kw, n, "3 numbers (Ixx Iyy Izz) or 9 (the matrix by rows)");
    if (n == 3) {
        for (i = 0; i < 3; i++) {
            if (v[i].bare)
                return eva_diag_set(ps->c.d, ps->c.fname, v[i].line, v[i].col,
                                    "a bare '?' stands only for a symmetric off-diagonal "
                                    "entry of a 9-number inertia: expected a number");
            if (v[i].v < 0.0)
                return eva_diag_set(ps->c.d, ps->c.fname, v[i].line, v[i].col,
                                    "moment of inertia %s must not be negative",
                                    entry[4 * i]);
        }
        ps->b.izz = v[2].v;
        return 0;
    }
    for (i = 0; i < 9; i++) {
        r = i / 3;
        col = i % 3;
        if (v[i].bare) {
            int sym = col * 3 + r;
            if (r == col)
                return eva_diag_set(ps->c.d, ps->c.fname, v[i].line, v[i].col,
                                    "a bare '?' cannot stand for the diagonal entry %s: "
                                    "expected a number", entry[i]);
            if (v[sym].bare) {
                const num *later = sym > i ? &v[sym] : &v[i];
                return eva_diag_set(ps->c.d, ps->c.fname, later->line, later->col,
                                    "%s and %s are both '?': a bare '?' stands for the "
                                    "symmetric entry, which must be a number",
                                    entry[i], entry[sym]);
            }
            a[i] = v[sym].v;
        } else {
            a[i] = v[i].v;
        }
    }
    for (i = 0; i < 9; i++) {
        int sym;
        r = i / 3;
        col = i % 3;
        sym = col * 3 + r;
        if (r == col && a[i] < 0.0)
            return eva_diag_set(ps->c.d, ps->c.fname, v[i].line, v[i].col,
                                "moment of inertia %s must not be negative", entry[i]);
        if (r > col) {
            double x = a[i], y = a[sym];
            double scale = fmax(1.0, fmax(fabs(x), fabs(y)));
            if (fabs(x - y) > 1e-9 * scale)
                return eva_diag_set(ps->c.d, ps->c.fname, v[i].line, v[i].col,
                                    "inertia is not symmetric: %s = %g but %s = %g",
                                    entry[i], x, entry[sym], y);
        }
    }
    ps->b.izz = a[8];
    return 0;
}

static int stmt_pin(parser *ps, const tok *kw)
{
    num v[NUM_CAP];
    int n, i;
    if (expect_eq(ps, kw) < 0 || sd_read_numbers(&ps->c, 0, v, &n) < 0)
        return -1;
    if (n != 3)
        return count_error(ps, kw, v, n, 3, "3 numbers (the axis, 0 0 1)");
    for (i = 0; i < 2; i++)
        if (v[i].v != 0.0)
            return eva_diag_set(ps->c.d, ps->c.fname, v[i].line, v[i].col,
                                "tilted pin axis: the planar subset supports pins parallel "
                                "to +z only (pin = 0 0 1)");
    if (v[2].v < 0.0)
        return eva_diag_set(ps->c.d, ps->c.fname, v[2].line, v[2].col,
                            "pin axis points along -z: the planar subset supports pins along "
                            "+z only (write pin = 0 0 1; the angle is counter-clockwise "
                            "about +z)");
    if (v[2].v == 0.0)
        return eva_diag_set(ps->c.d, ps->c.fname, v[2].line, v[2].col,
                            "pin axis is zero: the planar subset supports pins along +z "
                            "(pin = 0 0 1)");
    return 0;
}

static int stmt_gravity(parser *ps, const tok *kw)
{
    if (expect_eq(ps, kw) < 0)
        return -1;
    return read_plane_vector(ps, kw, ps->m->gravity);
}

/* language = WORD, prefix = WORD: the word is optional and taken only from
 * the same line and when it is not a keyword. */
static int stmt_ignored_word(parser *ps, const tok *kw)
{
    tok t, eq;
    if (expect_eq(ps, kw) < 0)
        return -1;
    eq = after_last(ps);
    if (sd_lex_peek(&ps->c, &t) < 0)
        return -1;
    if (t.kind == T_WORD && t.line == eq.line && sd_keyword_of(&t) == KW_NONE)
        (void)sd_lex_next(&ps->c, &t);
    return 0;
}

/* prescribed, or prescribed = numbers (0/1 flags, '?' allowed). */
static int stmt_prescribed(parser *ps, const tok *kw)
{
    tok t;
    num v[NUM_CAP];
    int n;
    char b[64];
    if (sd_lex_peek(&ps->c, &t) < 0)
        return -1;
    if (t.kind != T_EQ)
        return 0;
    (void)sd_lex_next(&ps->c, &t);
    if (sd_read_numbers(&ps->c, 1, v, &n) < 0)
        return -1;
    if (n == 0)
        return count_error(ps, kw, v, n, 1, "flags (0, 1 or ?) after '='");
    if (n >= NUM_CAP)
        return eva_diag_set(ps->c.d, ps->c.fname, v[n - 1].line, v[n - 1].col,
                            "too many numbers for '%s'", sd_show_tok(kw, b));
    return 0;
}

static int statement(parser *ps, const tok *kw)
{
    kw_id id = sd_keyword_of(kw);
    eva_diag *d = ps->c.d;
    const char *f = ps->c.fname;
    char b[64];
    switch (id) {
    case KW_NONE:
        if (sd_looks_numeric(kw))
            return eva_diag_set(d, f, kw->line, kw->col,
                                "unexpected number '%s': numbers belong after a keyword "
                                "and '='", sd_show_tok(kw, b));
        return eva_diag_set(d, f, kw->line, kw->col, "unknown keyword '%s': " SUBSET_KEYWORDS,
                            sd_show_tok(kw, b));
    case KW_LOOP:
        return eva_diag_set(d, f, kw->line, kw->col,
                            "loop joints are not supported: " SUBSET_BODIES);
    case KW_CONSTRAINT:
        return eva_diag_set(d, f, kw->line, kw->col,
                            "constraints are not supported: " SUBSET_BODIES);
    case KW_STAB:
        return eva_diag_set(d, f, kw->line, kw->col,
                            "'%s' is not supported: it tunes loop and constraint "
                            "stabilisation, and " SUBSET_BODIES, sd_show_tok(kw, b));
    case KW_LANGUAGE:
    case KW_PREFIX:
        return stmt_ignored_word(ps, kw);
    case KW_GRAVITY:
        if (ps->gravity_line)
            return eva_diag_set(d, f, kw->line, kw->col,
                                "gravity is given twice (first on line %d)", ps->gravity_line);
        ps->gravity_line = kw->line;
        return stmt_gravity(ps, kw);
    case KW_BODY:
        return stmt_body(ps, kw);
    default:
        break;
    }
    /* Statements about the open body. */
    if (!ps->b.active)
        return eva_diag_set(d, f, kw->line, kw->col,
                            "'%s' must follow a 'body = NAME' statement: each body's data "
                            "come after its name", sd_show_tok(kw, b));
    if (id != KW_PRESCRIBED) {
        if (ps->b.seen[id])
            return eva_diag_set(d, f, kw->line, kw->col,
                                "'%s' is given twice for body '%s' (first on line %d)",
                                sd_show_tok(kw, b), ps->b.name, ps->b.seen[id]);
        ps->b.seen[id] = kw->line;
        ps->b.seen_tok[id] = *kw;
    }
    switch (id) {
    case KW_INB:
        return stmt_inb(ps, kw);
    case KW_JOINT:
        return stmt_joint(ps, kw);
    case KW_MASS:
        return stmt_mass(ps, kw);
    case KW_INERTIA:
        return stmt_inertia(ps, kw);
    case KW_BTJ:
        if (expect_eq(ps, kw) < 0)
            return -1;
        return read_plane_vector(ps, kw, ps->b.btj);
    case KW_ITJ:
        if (expect_eq(ps, kw) < 0)
            return -1;
        return read_plane_vector(ps, kw, ps->b.itj);
    case KW_PIN:
        return stmt_pin(ps, kw);
    case KW_PRESCRIBED:
        return stmt_prescribed(ps, kw);
    default:
        assert(0 && "unhandled keyword");
        return -1;
    }
}

static int parse_all(parser *ps)
{
    tok t;
    for (;;) {
        if (sd_lex_next(&ps->c, &t) < 0)
            return -1;
        if (t.kind == T_END)
            break;
        if (t.kind == T_EQ)
            return eva_diag_set(ps->c.d, ps->c.fname, t.line, t.col,
                                "unexpected '=': expected a keyword such as body, mass or "
                                "inertia before it");
        if (statement(ps, &t) < 0)
            return -1;
    }
    if (commit_body(ps) < 0)
        return -1;
    if (ps->m->nbody == 0)
        return eva_diag_set(ps->c.d, ps->c.fname, 0, 0,
                            "no bodies: expected at least one 'body = NAME' statement");
    return eva_model_finish(ps->m, ps->c.d);
}

int sdfile_parse(const char *text, const char *fname, eva_model *m, eva_diag *d)
{
    parser *ps;
    int r;
    assert(text && m);
    if (!fname)
        fname = "";
    eva_model_init(m);
    snprintf(m->path, sizeof m->path, "%s", fname);
    if (strlen(text) > (size_t)EVA_FILE_MAX)
        return eva_diag_set(d, fname, 0, 0, "file is larger than the limit of %ld bytes",
                            (long)EVA_FILE_MAX);
    ps = calloc(1, sizeof *ps);
    if (!ps)
        return eva_diag_set(d, fname, 0, 0, "out of memory");
    ps->c.fname = fname;
    ps->c.d = d;
    /* A UTF-8 byte-order mark (editors on Windows write one) is not text,
     * as in .eva files; columns count from after it. */
    if ((unsigned char)text[0] == 0xEF && (unsigned char)text[1] == 0xBB &&
        (unsigned char)text[2] == 0xBF)
        text += 3;
    ps->c.lx.p = text;
    ps->c.lx.line_start = text;
    ps->c.lx.line = 1;
    ps->m = m;
    /* Numbers are read with '.' as the decimal point whatever the locale
     * the program runs in (txt_parse_number). */
    r = parse_all(ps);
    free(ps);
    return r;
}

int sdfile_read(const char *path, eva_model *m, eva_diag *d)
{
    char *text = eva_read_file(path, d);
    int r;
    if (!text)
        return -1;
    r = sdfile_parse(text, path, m, d);
    free(text);
    return r;
}


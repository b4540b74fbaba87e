/* scenario_format.c — writing scenarios: the clean format (every section,
 * each key with its unit comment), or keeping the comments and layout of
 * the text the scenario was loaded from, rewriting only changed values and
 * appending new keys and sections. */
#include "scenario_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"

/* ------------------------------------------------------------------ */
/* Growable output buffer                                              */

typedef struct {
    char *p;      /* text, NUL-terminated when not oom */
    size_t len;   /* bytes used */
    size_t cap;   /* bytes allocated */
    int oom;      /* 1 after an allocation failure */
} sbuf;

static void sb_add(sbuf *b, const char *s, size_t n)
{
    if (b->oom)
        return;
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 1024;
        char *np;
        while (cap < b->len + n + 1)
            cap *= 2;
        np = realloc(b->p, cap);
        if (!np) {
            b->oom = 1;
            return;
        }
        b->p = np;
        b->cap = cap;
    }
    memcpy(b->p + b->len, s, n);
    b->len += n;
    b->p[b->len] = '\0';
}

static void sb_str(sbuf *b, const char *s)
{
    sb_add(b, s, strlen(s));
}

static void sb_spaces(sbuf *b, size_t n)
{
    while (n--)
        sb_add(b, " ", 1);
}

/* ------------------------------------------------------------------ */
/* The clean format                                                    */

#define COMMENT_COL 27 /* 0-based column of '#' in the clean format */

/* "  # comment" from where the line started, aligned to COMMENT_COL. */
static void emit_comment(sbuf *b, size_t start, const char *comment)
{
    size_t w;
    if (!comment)
        return;
    w = b->oom ? 0 : b->len - start;
    sb_spaces(b, w < COMMENT_COL ? COMMENT_COL - w : 1);
    sb_str(b, "# ");
    sb_str(b, comment);
}

static void emit_key(sbuf *b, const void *base, const scn_key *k)
{
    char v[EVA_PATH_MAX + 8];
    size_t start = b->len;
    scnk_get(base, k, v, sizeof v);
    sb_str(b, k->name);
    sb_str(b, *v ? " = " : " =");
    sb_str(b, v);
    emit_comment(b, start, k->comment);
    sb_str(b, "\n");
}

/* [name] or [name.ELEM] (elem NULL for a plain section). */
static void emit_header(sbuf *b, scn_sec_id sec, const char *elem)
{
    size_t start = b->len;
    sb_str(b, "[");
    sb_str(b, scn_sections[sec].name);
    if (elem) {
        sb_str(b, ".");
        sb_str(b, elem);
    }
    sb_str(b, "]");
    emit_comment(b, start, scn_sections[sec].comment);
    sb_str(b, "\n");
}

/* Key k needs writing: required, not at its default, or always written. */
static int key_wanted(const void *base, const scn_key *k, const char *elem, int always)
{
    return (always && (k->flags & SCN_F_ALWAYS)) || scnk_required(base, k) ||
           scnk_differs_default(base, k, elem);
}

/* 0 for a plain section with nothing to write ([crew] and [payload] when
 * not used): the clean format leaves it out. */
static int section_wanted(const eva_scenario *s, scn_sec_id sec)
{
    int k;
    if (scn_sections[sec].kind != SCN_PLAIN)
        return 1;
    for (k = 0; k < scn_nkeys; k++)
        if (scn_keys[k].sec == sec && key_wanted(s, &scn_keys[k], "", 1))
            return 1;
    return 0;
}

/* A whole section (element i of a family) the clean way. */
static void emit_section(sbuf *b, const eva_scenario *s, scn_sec_id sec, int i)
{
    const void *base = scnk_cbase(s, sec, i);
    char en[EVA_NAME_MAX];
    int k;
    scnk_elem_name(s, sec, i, en, sizeof en);
    emit_header(b, sec, scn_sections[sec].kind == SCN_PLAIN ? NULL : en);
    for (k = 0; k < scn_nkeys; k++)
        if (scn_keys[k].sec == sec && key_wanted(base, &scn_keys[k], en, 1))
            emit_key(b, base, &scn_keys[k]);
}

static char *format_clean(const eva_scenario *s)
{
    sbuf b = {0};
    int sec, i, first = 1;
    sb_str(&b, "# evadyn scenario: SI units (m, s, kg, N*m), angles in degrees.\n");
    for (sec = 0; sec < SCN_NSEC; sec++)
        for (i = 0; i < scnk_count(s, (scn_sec_id)sec); i++) {
            if (!section_wanted(s, (scn_sec_id)sec))
                continue;
            if (!first)
                sb_str(&b, "\n");
            first = 0;
            emit_section(&b, s, (scn_sec_id)sec, i);
        }
    if (b.oom) {
        free(b.p);
        return NULL;
    }
    return b.p;
}

/* ------------------------------------------------------------------ */
/* Keeping the original's layout                                       */

/* The line with its value replaced by val, keeping the comment (aligned
 * where it was when there is room; on a line of its own above when the
 * result would be longer than a line may be). */
static void rewrite_line(sbuf *b, const char *p, size_t len, const scnp_line *ls,
                         const char *val)
{
    size_t start = b->len, w;
    size_t tail = ls->comment < len ? 1 + (len - ls->comment) : 0;
    if (ls->val + 1 + strlen(val) + tail > EVA_LINE_MAX) {
        if (ls->comment < len) {
            sb_add(b, p + ls->comment, len - ls->comment);
            sb_str(b, "\n");
        }
        sb_add(b, p + ls->name, ls->name_len);
        sb_str(b, *val ? " = " : " =");
        sb_str(b, val);
        sb_str(b, "\n");
        return;
    }
    if (ls->val_len > 0) {
        sb_add(b, p, ls->val);
    } else {
        sb_add(b, p, ls->eq + 1);
        if (*val)
            sb_str(b, " ");
    }
    sb_str(b, val);
    if (ls->comment < len) {
        w = b->oom ? 0 : b->len - start;
        sb_spaces(b, w < ls->comment ? ls->comment - w : 1);
        sb_add(b, p + ls->comment, len - ls->comment);
    }
    sb_str(b, "\n");
}

typedef struct {
    int sec;      /* section, -1 before any section */
    int sj;       /* element index in s (families; 0 for plain sections) */
    int oj;       /* element index in the original */
    int drop;     /* 1: element not in s, leave the section out */
    sbuf *out;    /* where its lines go: the text, or its element's buffer */
} fmt_cur;

typedef struct {
    const eva_scenario *s;       /* what is written */
    const eva_scenario *o;       /* what the original text holds */
    int slot0[SCN_NSEC];         /* first slot of each section */
    unsigned char *written;      /* [slot][key]: key already in the output */
    unsigned char *present;      /* [slot]: section / element in the original */
    /* An indexed family whose elements s still knows by the original's
     * header lines (the explorer's segment list inserts, deletes and
     * reorders them): each original section follows its element to its new
     * N, comments and all, and the family is written in s's order. */
    int ident[SCN_NSEC];         /* 1: the family is matched by header line */
    int *o2s;                    /* [slot of an original element]: s element, -1 gone */
    sbuf *elem;                  /* [slot of an s element]: its section's text */
    size_t splice[SCN_NSEC];     /* where in the text the family goes */
    int spliced[SCN_NSEC];       /* 1: splice holds a place */
} fmt_state;

static int slot(const fmt_state *st, int sec, int elem)
{
    return st->slot0[sec] + elem;
}

static unsigned char *written(fmt_state *st, int sec, int elem, int k)
{
    return &st->written[(size_t)slot(st, sec, elem) * (size_t)scn_nkeys + (size_t)k];
}

/* Keys of the current section that the original lacks but the scenario
 * needs (required, or not at the default). */
static void flush_missing(sbuf *b, fmt_state *st, const fmt_cur *c)
{
    const void *base;
    char en[EVA_NAME_MAX];
    int k;
    if (c->sec < 0 || c->drop)
        return;
    base = scnk_cbase(st->s, (scn_sec_id)c->sec, c->sj);
    scnk_elem_name(st->s, (scn_sec_id)c->sec, c->sj, en, sizeof en);
    for (k = 0; k < scn_nkeys; k++) {
        unsigned char *wr;
        if ((int)scn_keys[k].sec != c->sec)
            continue;
        wr = written(st, c->sec, c->sj, k);
        if (*wr)
            continue;
        if (key_wanted(base, &scn_keys[k], en, 0))
            emit_key(b, base, &scn_keys[k]);
        *wr = 1;
    }
}

/* A section header of the original: which section and element it starts. */
static void on_header(fmt_state *st, fmt_cur *c, const char *p, const scnp_line *ls)
{
    const char *en = NULL;
    size_t el = 0;
    c->sec = scnp_section_of(p + ls->name, ls->name_len, &en, &el);
    c->sj = c->oj = 0;
    c->drop = c->sec < 0;
    if (c->drop || scn_sections[c->sec].kind == SCN_PLAIN) {
        if (!c->drop)
            st->present[slot(st, c->sec, 0)] = 1;
        return;
    }
    c->oj = scnk_find_elem(st->o, (scn_sec_id)c->sec, en, el);
    if (st->ident[c->sec]) /* the element that has this section's header line */
        c->sj = c->oj >= 0 ? st->o2s[slot(st, c->sec, c->oj)] : -1;
    else
        c->sj = scnk_find_elem(st->s, (scn_sec_id)c->sec, en, el);
    c->drop = c->sj < 0 || c->oj < 0;
    if (!c->drop)
        st->present[slot(st, c->sec, c->sj)] = 1;
    if (!c->drop && st->ident[c->sec])
        c->out = &st->elem[slot(st, c->sec, c->sj)];
}

/* The header line of an element that keeps its section under a new N:
 * [name.N] with the rest of the line (a comment) as it was. */
static void renamed_header(sbuf *b, const fmt_state *st, const fmt_cur *c, const char *p,
                           size_t raw, const scnp_line *ls)
{
    char en[EVA_NAME_MAX];
    scnk_elem_name(st->s, (scn_sec_id)c->sec, c->sj, en, sizeof en);
    sb_add(b, p, ls->name);
    sb_str(b, scn_sections[c->sec].name);
    sb_str(b, ".");
    sb_str(b, en);
    sb_add(b, p + ls->name + ls->name_len, raw - ls->name - ls->name_len);
    sb_str(b, "\n");
}

/* Match the elements of each indexed family to the original's sections by
 * header line; a family is matched so when some element has a line and
 * every line given is a distinct header of the original (else elements
 * are matched by N, as named families always are). */
static void match_families(fmt_state *st)
{
    int sec, i, k;
    for (sec = 0; sec < SCN_NSEC; sec++) {
        int ns, no, some = 0, ok = 1;
        if (scn_sections[sec].kind != SCN_INDEXED)
            continue;
        ns = scnk_count(st->s, (scn_sec_id)sec);
        no = scnk_count(st->o, (scn_sec_id)sec);
        for (k = 0; k < no; k++)
            st->o2s[slot(st, sec, k)] = -1;
        for (i = 0; i < ns && ok; i++) {
            int line = scnk_elem_line(st->s, (scn_sec_id)sec, i);
            if (!line)
                continue;
            some = 1;
            for (k = 0; k < no && scnk_elem_line(st->o, (scn_sec_id)sec, k) != line; k++)
                ;
            if (k == no || st->o2s[slot(st, sec, k)] >= 0)
                ok = 0;
            else
                st->o2s[slot(st, sec, k)] = i;
        }
        st->ident[sec] = some && ok;
    }
}

/* Blank and comment lines waiting at a header (pend; cut: its bytes up to
 * and with the last blank line): when a matched family's section ends or
 * begins there, the comment block right above the header goes with the
 * next section and the rest stays with the one that ended; otherwise all
 * of it stays in the text where it was. */
static void place_pending(sbuf *b, const fmt_state *st, const fmt_cur *prev,
                          const fmt_cur *next, const sbuf *pend, size_t cut)
{
    int fam_prev = prev->sec >= 0 && st->ident[prev->sec];
    int fam_next = next->sec >= 0 && st->ident[next->sec];
    const char *t = pend->p ? pend->p : "";
    if (!fam_prev && !fam_next) {
        sb_add(b, t, pend->len);
        return;
    }
    sb_add(fam_prev && !prev->drop ? prev->out : b, t, cut);
    if (!fam_next)
        sb_add(b, t + cut, pend->len - cut);
    else if (!next->drop)
        sb_add(next->out, t + cut, pend->len - cut); /* a deleted one's comments go too */
}

static int ends_blank(const sbuf *b)
{
    return b->len >= 2 && b->p[b->len - 1] == '\n' &&
           (b->p[b->len - 2] == '\n' || (b->len >= 3 && b->p[b->len - 2] == '\r' &&
                                         b->p[b->len - 3] == '\n'));
}

/* Each matched family at its place in the text: its elements in s's
 * order, the original's section where one has it (under its new N), a new
 * element the clean way; a blank line between two that were not next to
 * each other. */
static void splice_families(sbuf *b, fmt_state *st)
{
    int sec, j, k;
    for (sec = 0; sec < SCN_NSEC; sec++) {
        sbuf blk = {0};
        int ns, no, prev = -2;
        if (!st->ident[sec] || !st->spliced[sec])
            continue;
        ns = scnk_count(st->s, (scn_sec_id)sec);
        no = scnk_count(st->o, (scn_sec_id)sec);
        for (j = 0; j < ns; j++) {
            const sbuf *e = &st->elem[slot(st, sec, j)];
            for (k = 0; k < no && st->o2s[slot(st, sec, k)] != j; k++)
                ;
            if (k == no || !st->present[slot(st, sec, j)])
                k = -1;
            if (blk.len && !(k >= 0 && k == prev + 1) && !ends_blank(&blk))
                sb_str(&blk, "\n");
            if (k >= 0) {
                sb_add(&blk, e->p ? e->p : "", e->len);
            } else {
                emit_section(&blk, st->s, (scn_sec_id)sec, j);
                st->present[slot(st, sec, j)] = 1;
            }
            prev = k >= 0 ? k : -2; /* after a new one, nothing follows on */
        }
        if (prev != no - 1 && blk.len && b->len > st->splice[sec] && !ends_blank(&blk))
            sb_str(&blk, "\n");
        if (blk.oom) {
            b->oom = 1;
        } else if (blk.len) { /* b = b[0, splice) blk b[splice, len) */
            size_t at = st->splice[sec], tail = b->len - at;
            sb_add(b, blk.p, blk.len); /* room, then move */
            if (!b->oom) {
                memmove(b->p + at + blk.len, b->p + at, tail);
                memcpy(b->p + at, blk.p, blk.len);
            }
        }
        free(blk.p);
    }
}

/* A key line of the original: kept when its value is unchanged. */
static void on_keyline(sbuf *b, fmt_state *st, const fmt_cur *c, const char *p, size_t len,
                       size_t raw, const scnp_line *ls)
{
    char a[EVA_PATH_MAX + 8], v[EVA_PATH_MAX + 8];
    int k = c->sec >= 0 ? scnk_find((scn_sec_id)c->sec, p + ls->name, ls->name_len) : -1;
    unsigned char *wr;
    if (k < 0) /* cannot happen for text that parsed */
        return;
    wr = written(st, c->sec, c->sj, k);
    if (*wr) /* duplicate: cannot happen for text that parsed */
        return;
    *wr = 1;
    scnk_get(scnk_cbase(st->o, (scn_sec_id)c->sec, c->oj), &scn_keys[k], a, sizeof a);
    scnk_get(scnk_cbase(st->s, (scn_sec_id)c->sec, c->sj), &scn_keys[k], v, sizeof v);
    if (strcmp(a, v) == 0) {
        sb_add(b, p, raw);
        sb_str(b, "\n");
    } else if (!*v && scn_keys[k].kind == SCN_PATH) {
        /* a path no longer used (model.file of a scenario now on [crew]):
         * the line goes, an empty path would not read back */
    } else {
        rewrite_line(b, p, len, ls, v);
    }
}

/* Sections and elements the original lacks, at the end. */
static void append_missing(sbuf *b, fmt_state *st)
{
    int sec, i;
    for (sec = 0; sec < SCN_NSEC; sec++) {
        if (scn_sections[sec].kind != SCN_PLAIN) {
            for (i = 0; i < scnk_count(st->s, (scn_sec_id)sec); i++) {
                if (st->present[slot(st, sec, i)])
                    continue;
                sb_str(b, "\n");
                emit_section(b, st->s, (scn_sec_id)sec, i);
            }
        } else if (!st->present[slot(st, sec, 0)]) {
            sbuf keysb = {0};
            fmt_cur tc = {sec, 0, 0, 0, &keysb};
            flush_missing(&keysb, st, &tc);
            if (keysb.len) {
                sb_str(b, "\n");
                emit_header(b, (scn_sec_id)sec, NULL);
                sb_add(b, keysb.p, keysb.len);
            }
            if (keysb.oom)
                b->oom = 1;
            free(keysb.p);
        }
    }
}

/* Walk the original line by line; blank and comment lines inside a section
 * wait in pend so that missing keys go before a trailing comment block. */
static int keep_lines(sbuf *b, fmt_state *st, const char *orig)
{
    sbuf pend = {0};
    fmt_cur c = {-1, 0, 0, 0, b};
    size_t pos = scnp_skip_bom(orig), len, raw, cut = 0;
    const char *p;
    if (pos)
        sb_add(b, orig, pos);
    while (scnp_next_line(orig, &pos, &p, &len, &raw)) {
        scnp_line ls;
        if (scnp_scan_line(p, len, &ls) || raw > EVA_LINE_MAX) {
            free(pend.p);
            return -1; /* cannot happen for text that parsed */
        }
        if (ls.kind == SCNP_SECTION) {
            fmt_cur next = {-1, 0, 0, 0, b};
            flush_missing(c.out, st, &c);
            on_header(st, &next, p, &ls);
            place_pending(b, st, &c, &next, &pend, cut);
            pend.len = cut = 0;
            if (next.sec >= 0 && st->ident[next.sec] && !st->spliced[next.sec]) {
                st->spliced[next.sec] = 1; /* the family's place in the text */
                st->splice[next.sec] = b->len;
            }
            c = next;
            if (c.drop)
                continue;
            if (st->ident[c.sec]) {
                renamed_header(c.out, st, &c, p, raw, &ls);
            } else {
                sb_add(b, p, raw);
                sb_str(b, "\n");
            }
        } else if (c.drop) {
            continue;
        } else if (ls.kind == SCNP_BLANK) {
            sbuf *to = c.sec < 0 ? b : &pend;
            sb_add(to, p, raw);
            sb_str(to, "\n");
            if (to == &pend && ls.comment == len) /* blank, not a comment */
                cut = pend.len;
        } else {
            sb_add(c.out, pend.p ? pend.p : "", pend.len);
            pend.len = cut = 0;
            on_keyline(c.out, st, &c, p, len, raw, &ls);
        }
    }
    flush_missing(c.out, st, &c);
    sb_add(b, pend.p ? pend.p : "", pend.len);
    if (pend.oom)
        b->oom = 1;
    free(pend.p);
    return 0;
}

static char *format_keep(const eva_scenario *s, const char *orig, const eva_scenario *o)
{
    sbuf b = {0};
    fmt_state st;
    int sec, slots = 0, rc;
    memset(&st, 0, sizeof st);
    st.s = s;
    st.o = o;
    for (sec = 0; sec < SCN_NSEC; sec++) {
        st.slot0[sec] = slots;
        slots += scn_sections[sec].kind == SCN_PLAIN ? 1 : scn_sections[sec].max;
    }
    st.written = calloc((size_t)slots * (size_t)scn_nkeys, 1);
    st.present = calloc((size_t)slots, 1);
    st.o2s = calloc((size_t)slots, sizeof *st.o2s);
    st.elem = calloc((size_t)slots, sizeof *st.elem);
    if (!st.written || !st.present || !st.o2s || !st.elem) {
        free(st.written);
        free(st.present);
        free(st.o2s);
        free(st.elem);
        return NULL;
    }
    match_families(&st);
    rc = keep_lines(&b, &st, orig);
    if (rc == 0) {
        splice_families(&b, &st);
        append_missing(&b, &st);
    }
    for (sec = 0; sec < slots; sec++) {
        if (st.elem[sec].oom)
            b.oom = 1;
        free(st.elem[sec].p);
    }
    free(st.written);
    free(st.present);
    free(st.o2s);
    free(st.elem);
    if (rc) {
        free(b.p);
        return format_clean(s);
    }
    if (b.oom) {
        free(b.p);
        return NULL;
    }
    if (!b.p) {
        b.p = malloc(1);
        if (b.p)
            b.p[0] = '\0';
    }
    return b.p;
}

char *scn_format(const eva_scenario *s, const char *orig_text)
{
    if (orig_text) {
        eva_diag d;
        eva_scenario *o = malloc(sizeof *o);
        char *out = NULL;
        if (!o)
            return NULL;
        if (scn_parse(orig_text, "", o, &d) == 0)
            out = format_keep(s, orig_text, o);
        else
            out = format_clean(s);
        free(o);
        return out;
    }
    return format_clean(s);
}

int scn_save(const eva_scenario *s, const char *orig_text, const char *path, eva_diag *d)
{
    return eva_write_owned(path, scn_format(s, orig_text), "the scenario", d);
}

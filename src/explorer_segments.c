/* explorer_segments.c — the segment list of a `shape = path` scenario (p):
 * the [segment.N] sections one a line, the selected one's keys below them
 * (from the key table, the keys its kind uses), and the keys that edit,
 * add, delete and reorder them. Every change is one session edit
 * (ses_set, or ses_replace for a change of several keys or of the
 * numbering), so u undoes it and the run is redone as after any edit.
 * The list operations on a scenario value (insert, delete, move, kind,
 * circle -> path, join times) need no terminal and are unit-tested
 * (tests/test_explorer_segments.c). */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "path.h"

/* ---- the list on a scenario value (no terminal) ------------------------- */

int xsg_insert(eva_scenario *s, int after, eva_diag *d)
{
    eva_segment_cfg g;
    char name[16];
    int at = after + 1, i;
    if (after < -1 || after >= s->nseg) /* past the end: last */
        at = s->nseg;
    snprintf(name, sizeof name, "%d", s->nseg + 1);
    if (scn_add(s, SCN_SEC_SEGMENT, name, d) < 0) /* the key defaults, at the end */
        return -1;
    g = s->seg[s->nseg - 1];
    for (i = s->nseg - 1; i > at; i--) /* ... then moved up to its place */
        s->seg[i] = s->seg[i - 1];
    s->seg[at] = g;
    return at;
}

int xsg_delete(eva_scenario *s, int i, eva_diag *d)
{
    if (i < 0 || i >= s->nseg)
        return eva_diag_set(d, NULL, 0, 0, "no segment %d to delete", i + 1);
    if (s->nseg == 1 && s->traj.shape == EVA_SHAPE_PATH)
        return eva_diag_set(d, NULL, 0, 0, "a path needs at least one segment (set "
                                           "trajectory.shape = circle to drop the last)");
    memmove(&s->seg[i], &s->seg[i + 1], (size_t)(s->nseg - 1 - i) * sizeof s->seg[0]);
    s->nseg--;
    return 0;
}

int xsg_move(eva_scenario *s, int i, int dir, eva_diag *d)
{
    eva_segment_cfg g;
    int j = i + (dir < 0 ? -1 : 1);
    if (i < 0 || i >= s->nseg)
        return eva_diag_set(d, NULL, 0, 0, "no segment %d to move", i + 1);
    if (j < 0 || j >= s->nseg)
        return eva_diag_set(d, NULL, 0, 0, "segment %d is already the %s", i + 1,
                            j < 0 ? "first" : "last");
    g = s->seg[i];
    s->seg[i] = s->seg[j];
    s->seg[j] = g;
    return j;
}

int xsg_set_kind(eva_scenario *s, int i, const char *word, eva_diag *d)
{
    int kind = path_kind_parse(word);
    eva_segment_cfg *g;
    if (i < 0 || i >= s->nseg)
        return eva_diag_set(d, NULL, 0, 0, "no segment %d", i + 1);
    if (kind < 0)
        return eva_diag_set(d, NULL, 0, 0, "key 'segment.%d.kind': expected line, rotate, "
                                           "hold or arc, got '%s'", i + 1, word);
    g = &s->seg[i];
    g->kind = kind;
    /* what the new kind cannot have goes (path_segment_invalid refuses it) */
    if (kind == PATH_HOLD || kind == PATH_ROTATE) {
        g->to[0] = g->to[1] = 0.0;
        g->has_to = 0;
    }
    if (kind == PATH_HOLD)
        g->turn = 0.0;
    if (kind == PATH_ARC && !(g->radius > 0.0))
        g->radius = 0.1; /* the key's default */
    return 0;
}

/* The circle as one arc when a segment can say it exactly (no ramp: the
 * constant profile; arc_is_circle in tests/test_path.c), 0 when not. */
static int circle_as_arc(const eva_scenario *s, eva_segment_cfg *g)
{
    const eva_trajectory_cfg *c = &s->traj;
    double sweep = 360.0 * c->revolutions * (c->direction == EVA_DIR_CW ? -1.0 : 1.0);
    if (c->ramp > 0.0 || !(c->radius > 0.0) || fabs(sweep) > 3600.0)
        return 0;
    g->kind = PATH_ARC;
    g->profile = PATH_CONSTANT;
    g->radius = c->radius;
    g->center_angle = c->center_angle;
    g->sweep = sweep;
    g->duration = c->period * c->revolutions;
    return 1;
}

int xsg_to_path(eva_scenario *s, char *what, size_t n)
{
    eva_diag d;
    s->traj.shape = EVA_SHAPE_PATH;
    what[0] = '\0';
    if (s->nseg > 0)
        return 0;
    if (xsg_insert(s, -1, &d) < 0) {
        snprintf(what, n, "%s", d.msg);
        return -1;
    }
    if (circle_as_arc(s, &s->seg[0]))
        snprintf(what, n, "segment.1 is the circle as an arc (%g m, %g deg in %g s, constant "
                          "speed)", s->seg[0].radius, s->seg[0].sweep, s->seg[0].duration);
    else
        snprintf(what, n, "segment.1 added: a line of %g s at the key defaults (to 0 0)",
                 s->seg[0].duration);
    return 0;
}

int xsg_join_times(const eva_scenario *s, double *t, int max)
{
    double at = 0.0;
    int i, n = 0;
    if (s->traj.shape != EVA_SHAPE_PATH)
        return 0;
    for (i = 0; i + 1 < s->nseg && n < max; i++) {
        at += s->seg[i].duration; /* as path_init adds them up */
        t[n++] = at;
    }
    return n;
}

int xsg_key_used(const eva_segment_cfg *g, const scn_key *k)
{
    const char *n = k->name;
    if (!strcmp(n, "kind") || !strcmp(n, "duration"))
        return 1;
    if (!strcmp(n, "to"))
        return g->kind == PATH_LINE;
    if (!strcmp(n, "turn"))
        return g->kind != PATH_HOLD;
    if (!strcmp(n, "radius") || !strcmp(n, "center_angle") || !strcmp(n, "sweep"))
        return g->kind == PATH_ARC;
    if (!strcmp(n, "profile"))
        return g->kind != PATH_HOLD;
    if (!strcmp(n, "ramp"))
        return g->kind != PATH_HOLD && g->profile == PATH_SMOOTH;
    return 1; /* a key added to the table later shows until it says otherwise */
}

void xsg_describe(const eva_segment_cfg *g, int utf8, char *buf, size_t n)
{
    const char *deg = utf8 ? "°" : "d";
    char turn[32] = "";
    if (g->turn != 0.0)
        snprintf(turn, sizeof turn, " %+g%s", g->turn, deg);
    switch (g->kind) {
    case PATH_LINE: /* the unit where there is room for it */
        snprintf(buf, n, "line %g %g%s%s", g->has_to ? g->to[0] : 0.0,
                 g->has_to ? g->to[1] : 0.0, turn[0] ? "" : " m", turn);
        break;
    case PATH_ROTATE:
        snprintf(buf, n, "rotate%s", turn[0] ? turn : " 0");
        break;
    case PATH_ARC:
        snprintf(buf, n, "arc r%g %+g%s", g->radius, g->sweep, deg);
        break;
    default:
        snprintf(buf, n, "hold");
    }
}

/* ---- the rows of the view ---------------------------------------------- */

/* Rows: 0..nseg-1 the segments, then the keys of segment `seg` that its
 * kind uses (the key table's labelled [segment.N] keys, in its order). */
static int key_rows(const eva_segment_cfg *g, const scn_key **out, int max)
{
    int k, n = 0;
    for (k = 0; k < scn_nkeys && n < max; k++)
        if (scn_keys[k].sec == SCN_SEC_SEGMENT && scn_keys[k].label &&
            (!g || xsg_key_used(g, &scn_keys[k])))
            out[n++] = &scn_keys[k];
    return n;
}

#define MAX_KEY_ROWS 16

/* Keep the selection inside the scenario (after an undo, a load, a delete). */
static void clamp(xp_state *st)
{
    xp_segment_view *v = &st->segv;
    const eva_scenario *s = &st->ses->scn;
    const scn_key *k[MAX_KEY_ROWS];
    int nk;
    if (v->seg >= s->nseg)
        v->seg = s->nseg - 1;
    if (v->seg < 0)
        v->seg = 0;
    nk = s->nseg > 0 ? key_rows(&s->seg[v->seg], k, MAX_KEY_ROWS) : 0;
    if (v->row >= s->nseg + nk)
        v->row = s->nseg + nk - 1;
    if (v->row < 0)
        v->row = 0;
    if (v->row < s->nseg)
        v->seg = v->row;
}

/* The key of the selected row, NULL on a segment row. */
static const scn_key *row_key(const xp_state *st)
{
    const eva_scenario *s = &st->ses->scn;
    const scn_key *k[MAX_KEY_ROWS];
    int nk, i = st->segv.row - s->nseg;
    if (i < 0 || s->nseg == 0)
        return NULL;
    nk = key_rows(&s->seg[st->segv.seg], k, MAX_KEY_ROWS);
    return i < nk ? k[i] : NULL;
}

static void full_key(const xp_state *st, const scn_key *k, char *buf, size_t n)
{
    char elem[16];
    snprintf(elem, sizeof elem, "%d", st->segv.seg + 1);
    scn_key_name(k, elem, buf, n);
}

/* ---- edits through the session ----------------------------------------- */

/* Make `next` the scenario (one undo step) and re-run; msg and *ok = 1 on
 * success, the session's error and *ok = 0 when it refuses. */
static int replace(xp_state *st, const eva_scenario *next, const char *msg, int *ok)
{
    eva_diag d;
    char b[700];
    *ok = 0;
    if (ses_replace(st->ses, next, &d) != 0) {
        eva_diag_format(&d, b, sizeof b);
        xp_msg(st, XR_ERROR, "%s", b);
        return XD_ALL;
    }
    *ok = 1;
    xp_msg(st, XR_NORMAL, "%s (u undoes)", msg);
    return xp_after_session_change(st) | XD_ALL;
}

/* A copy of the scenario to edit, NULL (with a message) without memory. */
static eva_scenario *copy_scn(xp_state *st)
{
    eva_scenario *c = malloc(sizeof *c);
    if (!c)
        xp_msg(st, XR_ERROR, "out of memory");
    else
        *c = st->ses->scn;
    return c;
}

int xsg_set_shape(xp_state *st, const char *word)
{
    eva_scenario *c;
    char what[200], msg[300];
    int flags, ok;
    if (strcasecmp(word, "path") != 0 || st->ses->scn.traj.shape == EVA_SHAPE_PATH)
        return xp_apply_set(st, "trajectory.shape", word);
    if (!(c = copy_scn(st)))
        return XD_STATUS;
    if (xsg_to_path(c, what, sizeof what) != 0) {
        xp_msg(st, XR_ERROR, "%s", what);
        free(c);
        return XD_STATUS;
    }
    snprintf(msg, sizeof msg, "shape = path%s%s; p lists the segments",
             what[0] ? ": " : "", what);
    flags = replace(st, c, msg, &ok);
    free(c);
    return flags;
}

int xsg_add(xp_state *st)
{
    eva_scenario *c = copy_scn(st);
    eva_diag d;
    char msg[120];
    int at, flags, ok;
    if (!c)
        return XD_STATUS;
    at = xsg_insert(c, st->ses->scn.nseg ? st->segv.seg : -1, &d);
    if (at < 0) {
        xp_msg(st, XR_ERROR, "%s", d.msg);
        free(c);
        return XD_STATUS;
    }
    snprintf(msg, sizeof msg, "added segment.%d: a line of %g s (to 0 0); Enter edits its keys",
             at + 1, c->seg[at].duration);
    flags = replace(st, c, msg, &ok);
    free(c);
    if (ok)
        st->segv.row = st->segv.seg = at;
    return flags;
}

int xsg_remove(xp_state *st)
{
    eva_scenario *c = copy_scn(st);
    eva_diag d;
    char msg[160], what[64];
    int i = st->segv.seg, flags, ok;
    if (!c)
        return XD_STATUS;
    if (i < c->nseg)
        xsg_describe(&c->seg[i], st->utf8, what, sizeof what);
    if (xsg_delete(c, i, &d) != 0) {
        xp_msg(st, XR_WARN, "%s", d.msg);
        free(c);
        return XD_STATUS;
    }
    snprintf(msg, sizeof msg, "deleted segment.%d (%s, %g s); the ones after it moved up", i + 1,
             what, st->ses->scn.seg[i].duration);
    flags = replace(st, c, msg, &ok);
    free(c);
    clamp(st);
    return flags;
}

int xsg_reorder(xp_state *st, int dir)
{
    eva_scenario *c = copy_scn(st);
    eva_diag d;
    char msg[120];
    int i = st->segv.seg, j, flags, ok;
    if (!c)
        return XD_STATUS;
    j = xsg_move(c, i, dir, &d);
    if (j < 0) {
        xp_msg(st, XR_WARN, "%s", d.msg);
        free(c);
        return XD_STATUS;
    }
    snprintf(msg, sizeof msg, "segment.%d is now segment.%d", i + 1, j + 1);
    flags = replace(st, c, msg, &ok);
    free(c);
    if (ok) { /* the selection moves with the segment */
        st->segv.seg = j;
        if (st->segv.row < st->ses->scn.nseg)
            st->segv.row = j;
    }
    return flags;
}

/* The kind of the selected segment: what the new kind cannot have goes in
 * the same edit (a hold keeps no `to`). */
static int set_kind(xp_state *st, const char *word)
{
    eva_scenario *c = copy_scn(st);
    eva_diag d;
    char msg[120];
    int flags, ok;
    if (!c)
        return XD_STATUS;
    if (xsg_set_kind(c, st->segv.seg, word, &d) != 0) {
        xp_msg(st, XR_ERROR, "%s", d.msg);
        free(c);
        return XD_STATUS;
    }
    snprintf(msg, sizeof msg, "segment.%d.kind = %s", st->segv.seg + 1,
             path_kind_name((path_kind)c->seg[st->segv.seg].kind));
    flags = replace(st, c, msg, &ok);
    free(c);
    return flags;
}

int xsg_apply_text(xp_state *st, const char *text)
{
    const scn_key *k = row_key(st);
    char key[64];
    if (!k)
        return 0;
    if (!strcmp(k->name, "kind"))
        return set_kind(st, text);
    full_key(st, k, key, sizeof key);
    return xp_apply_set(st, key, text);
}

int xsg_nudge(xp_state *st, int dir, int big)
{
    const scn_key *k = row_key(st);
    char key[64], cur[64], val[64];
    double v;
    if (!k) {
        xp_msg(st, XR_DIM, "select a key of the segment (Down) to change it");
        return XD_STATUS;
    }
    full_key(st, k, key, sizeof key);
    if (scn_get(&st->ses->scn, key, cur, sizeof cur) != 0)
        return 0;
    if (k->kind == SCN_ENUM) {
        int n = 0, at = 0;
        while (k->words[n]) {
            if (strcasecmp(k->words[n], cur) == 0)
                at = n;
            n++;
        }
        snprintf(val, sizeof val, "%s", k->words[((at + dir) % n + n) % n]);
        return xsg_apply_text(st, val);
    }
    if (k->kind != SCN_NUM || !(k->nudge[0] > 0)) {
        xp_msg(st, XR_WARN, "%s has no steps: Enter to type it", key);
        return XD_STATUS;
    }
    v = strtod(cur, NULL) + dir * k->nudge[big ? 1 : 0];
    if (fabs(v) < 1e-12)
        v = 0;
    snprintf(val, sizeof val, "%.10g", v);
    return xp_apply_set(st, key, val);
}

/* ---- the view ------------------------------------------------------------ */

int xsg_selected(const xp_state *st)
{
    int i;
    for (i = 0; i < st->depth; i++)
        if (st->view[i] == &xsg_view)
            return st->segv.seg < st->ses->scn.nseg ? st->segv.seg : -1;
    return -1;
}

/* Line of the pane's list a row is on: the heading sits between the
 * segments and the keys. */
static int row_line(const xp_state *st, int row)
{
    return row < st->ses->scn.nseg ? row : row + 1;
}

/* Screen position of row's value cell (inline editor); 0, -1 off screen. */
static int value_pos(const xp_state *st, int row, int *y, int *x, int *w)
{
    const xp_rect *r = &st->lay.params;
    int vis = row_line(st, row) - st->segv.top;
    if (st->lay.too_small || vis < 0 || vis >= r->h - 2)
        return -1;
    *y = r->y + 1 + vis;
    *x = r->x + 14;
    *w = r->w - 14;
    return 0;
}

static void edit_where(const xp_state *st, int *y, int *x, int *w, void *arg)
{
    (void)arg;
    if (value_pos(st, st->segv.row, y, x, w) != 0) {
        *y = LINES - 1;
        *x = 0;
        *w = COLS;
    }
}

/* s padded with blanks to `cols` columns, or cut to them ending in an
 * ellipsis (every character one column; UTF-8 sequences kept whole). */
static void pad_cols(char *s, size_t n, int cols, int utf8)
{
    size_t i = 0, cut = 0;
    int c = 0;
    while (s[i] && c < cols) {
        if (c == cols - 1)
            cut = i; /* where the ellipsis goes if more follows */
        i++;
        while (((unsigned char)s[i] & 0xc0) == 0x80) /* continuation bytes */
            i++;
        c++;
    }
    if (s[i] && n > cut + 4) {
        snprintf(s + cut, n - cut, "%s", utf8 ? "…" : "~");
        return;
    }
    for (; c < cols && i + 1 < n; c++)
        s[i++] = ' ';
    s[i < n ? i : n - 1] = '\0';
}

/* The text of list line `line` and its role. */
static xp_role line_text(const xp_state *st, int line, char *buf, size_t n)
{
    const eva_scenario *s = &st->ses->scn;
    const xp_segment_view *v = &st->segv;
    const scn_key *k[MAX_KEY_ROWS];
    char what[64], val[64], key[64];
    double t0 = 0;
    int i, nk, mark, row = line < s->nseg ? line : line - 1;
    buf[0] = '\0';
    if (line < s->nseg) { /* a segment: number, what it does, how long */
        xsg_describe(&s->seg[line], st->utf8, what, sizeof what);
        pad_cols(what, sizeof what, 17, st->utf8);
        snprintf(buf, n, "%2d %s %5gs", line + 1, what, s->seg[line].duration);
        return row == v->row ? XR_SELECTED : line == v->seg ? XR_TITLE : XR_NORMAL;
    }
    if (s->nseg == 0)
        return XR_NORMAL;
    for (i = 0; i < v->seg; i++)
        t0 += s->seg[i].duration;
    if (line == s->nseg) { /* the heading of the selected segment's keys */
        snprintf(buf, n, "segment.%d  %g-%g s", v->seg + 1, t0, t0 + s->seg[v->seg].duration);
        return XR_KEY;
    }
    nk = key_rows(&s->seg[v->seg], k, MAX_KEY_ROWS);
    if (row - s->nseg >= nk)
        return XR_NORMAL;
    full_key(st, k[row - s->nseg], key, sizeof key);
    if (scn_get(s, key, val, sizeof val) != 0)
        val[0] = '\0';
    mark = xs_marked(st, key); /* a sweep key: its number in the margin */
    snprintf(buf, n, "%c%-12s %6s %s", mark ? '0' + mark : ' ', k[row - s->nseg]->label, val,
             k[row - s->nseg]->unit ? k[row - s->nseg]->unit : "");
    return row == v->row ? XR_SELECTED : XR_NORMAL;
}

#define MAX_FOOT 4

/* Lines the list has: the segments, the heading, the selected one's keys. */
static int last_line(const xp_state *st)
{
    const eva_scenario *s = &st->ses->scn;
    const scn_key *k[MAX_KEY_ROWS];
    return s->nseg == 0 ? 0 : s->nseg + 1 + key_rows(&s->seg[st->segv.seg], k, MAX_KEY_ROWS);
}

/* The table's foot labels ("a add", ...) laid out over as many lines of w
 * columns as they need (at most MAX_FOOT); lines used. */
static int footer_lines(char out[][64], int w)
{
    char all[240], *p, *next;
    int n = 0;
    xv_footer(&xsg_view, all, sizeof all);
    out[0][0] = '\0';
    for (p = all + strspn(all, " "); *p && n < MAX_FOOT; p = next) {
        size_t len, have = strlen(out[n]);
        next = strstr(p, "  ");
        len = next ? (size_t)(next - p) : strlen(p);
        next = next ? next + 2 : p + len;
        if (have && (int)(have + 2 + len) > w - 1) {
            if (++n == MAX_FOOT)
                break;
            out[n][0] = '\0';
            have = 0;
        }
        snprintf(out[n] + have, 64 - have, "%s%.*s", have ? "  " : " ", (int)len, p);
    }
    return n < MAX_FOOT && out[n][0] ? n + 1 : n;
}

static void seg_draw(xp_state *st, int flags)
{
    const xp_rect *r = &st->lay.params;
    const eva_scenario *s = &st->ses->scn;
    xp_segment_view *v = &st->segv;
    char title[80], foot[MAX_FOOT][64], buf[160], more[16];
    double T = 0;
    int i, vis, nlines, sel, nfoot;
    (void)flags;
    if (st->lay.too_small || r->h < 8)
        return; /* the main view beneath says so */
    clamp(st);
    nfoot = footer_lines(foot, r->w);
    vis = r->h - 1 - nfoot;
    for (i = 0; i < s->nseg; i++)
        T += s->seg[i].duration;
    nlines = last_line(st);
    sel = row_line(st, v->row);
    if (sel < v->top)
        v->top = sel > 0 && sel == s->nseg + 1 ? sel - 1 : sel; /* keep the heading */
    if (sel >= v->top + vis)
        v->top = sel - vis + 1;
    xd_clear_rect(r);
    if (s->traj.shape == EVA_SHAPE_PATH)
        snprintf(title, sizeof title, " Path  %d segment%s, %g s", s->nseg,
                 s->nseg == 1 ? "" : "s", T);
    else
        snprintf(title, sizeof title, " Segments (unused: circle)");
    /* lines above or below the pane: an arrow at the title's end */
    snprintf(more, sizeof more, "%s%s", v->top > 0 ? (st->utf8 ? "↑" : "^") : "",
             v->top + vis < last_line(st) ? (st->utf8 ? "↓" : "v") : "");
    xd_title_bar(r, 1, title, more);
    if (s->nseg == 0)
        xt_put(r->y + 1, r->x, r->w, XR_DIM, " no segments: a adds one");
    for (i = 0; i < vis && v->top + i < nlines; i++) {
        xp_role role = line_text(st, v->top + i, buf, sizeof buf);
        xt_put(r->y + 1 + i, r->x, r->w, role, buf);
    }
    for (i = 0; i < nfoot; i++)
        xt_put(r->y + r->h - nfoot + i, r->x, r->w, XR_KEY, foot[i]);
}

static int h_move(xp_state *st, int key)
{
    xp_segment_view *v = &st->segv;
    v->row += key == 'k' || key == XK(KEY_UP) ? -1 : 1;
    clamp(st);
    return XD_ALL;
}

static int h_enter(xp_state *st, int key)
{
    const scn_key *k;
    char buf[256], name[64];
    (void)key;
    if (st->segv.row < st->ses->scn.nseg) { /* a segment: on to its keys */
        st->segv.seg = st->segv.row;
        st->segv.row = st->ses->scn.nseg;
        return XD_ALL;
    }
    if (!(k = row_key(st)))
        return 0;
    full_key(st, k, name, sizeof name);
    if (scn_get(&st->ses->scn, name, buf, sizeof buf) != 0)
        buf[0] = '\0';
    if (!xe_edit_line(st, "", buf, sizeof buf, edit_where, NULL, 0))
        return XD_ALL;
    return xsg_apply_text(st, buf) | XD_ALL;
}

static int h_nudge(xp_state *st, int key)
{
    int dir = (key == '+' || key == '=' || key == '>' || key == XK(KEY_PPAGE)) ? 1 : -1;
    int big = key == '>' || key == '<' || key == XK(KEY_PPAGE) || key == XK(KEY_NPAGE);
    return xsg_nudge(st, dir, big) | XD_ALL;
}

static int h_add(xp_state *st, int key)
{
    (void)key;
    return xsg_add(st);
}

static int h_delete(xp_state *st, int key)
{
    (void)key;
    return xsg_remove(st);
}

static int h_reorder(xp_state *st, int key)
{
    return xsg_reorder(st, key == 'K' || key == XK(KEY_SR) ? -1 : 1);
}

/* The selected key as a sweep key (S then maps it, as for a parameter). */
static int h_vary(xp_state *st, int key)
{
    const scn_key *k = row_key(st);
    char name[64];
    (void)key;
    if (!k || !scn_key_numeric(k) || !(k->nudge[1] > 0)) {
        xp_msg(st, XR_WARN, "select a numeric key of the segment (duration, turn, ...) to "
                            "sweep it");
        return XD_STATUS;
    }
    full_key(st, k, name, sizeof name);
    return xs_toggle_key(st, name, k->nudge[1]) | XD_ALL;
}

static int h_close(xp_state *st, int key)
{
    (void)st;
    (void)key;
    return XD_CLOSE | XD_ALL;
}

/* Every other key does what it does in the main view (undo, save, play,
 * the time cursor, joints, exports, ':'), whose panes stay in sight. */
static int h_other(xp_state *st, int key)
{
    int flags = xv_dispatch(st, &xm_view, key);
    return flags < 0 ? XD_STATUS : flags | XD_ALL;
}

/* A click on a segment or key row selects it; elsewhere as in the main
 * view. */
static int h_mouse(xp_state *st, int key)
{
    const xp_rect *r = &st->lay.params;
    MEVENT ev;
    int line, nseg = st->ses->scn.nseg;
    if (getmouse(&ev) != OK)
        return XD_STATUS;
    if (!(ev.bstate & (BUTTON1_PRESSED | BUTTON1_CLICKED)) || ev.x >= r->x + r->w ||
        ev.y <= r->y || ev.y >= r->y + r->h) {
        ungetmouse(&ev);
        return h_other(st, key);
    }
    line = st->segv.top + ev.y - r->y - 1;
    if (line < nseg || (line > nseg && line <= last_line(st)))
        st->segv.row = line < nseg ? line : line - 1;
    clamp(st);
    return XD_ALL;
}

static int tick(xp_state *st)
{
    return xm_view.tick ? xm_view.tick(st) : 0;
}

static int wait_ms(const xp_state *st)
{
    return xm_view.wait_ms ? xm_view.wait_ms(st) : 250;
}

static const xp_key keys[] = {
    { { XK(KEY_UP), 'k', 0 }, "Up k", "previous segment / key", NULL, h_move, 0 },
    { { XK(KEY_DOWN), 'j', 0 }, "Down j", "next segment / key (the segment's keys follow the "
      "list)", NULL, h_move, 0 },
    { { '\r', '\n', XK(KEY_ENTER), 0 }, "Enter", "on a segment: go to its keys; on a key: "
      "edit it", "Enter edit", h_enter, 0 },
    { { '+', '=', '-', 0 }, "+ -", "nudge the key (kind and profile cycle)", "+ - nudge",
      h_nudge, 0 },
    { { '>', '<', XK(KEY_PPAGE), XK(KEY_NPAGE) }, "> < PgUp PgDn", "nudge by a large step",
      NULL, h_nudge, 0 },
    { { 'a', XK(KEY_IC), 0 }, "a Ins", "add a segment after the selected one", "a add", h_add,
      0 },
    { { 'd', XK(KEY_DC), 0 }, "d Del", "delete the selected segment (the rest renumber)",
      "d del", h_delete, 0 },
    { { 'K', XK(KEY_SR), 0 }, "K S-Up", "move the selected segment up", "K J move", h_reorder,
      0 },
    { { 'J', XK(KEY_SF), 0 }, "J S-Down", "move the selected segment down", NULL, h_reorder,
      0 },
    { { 'v', 0 }, "v", "mark / unmark the key as a sweep key (S: the map)", NULL, h_vary, 0 },
    { { 'u', 0 }, "u", "undo (any edit, as in the main view)", "u undo", h_other, 0 },
    { { 'U', XK_CTRL('r'), 0 }, "U C-r", "redo", NULL, h_other, 0 },
    { { 's', 0 }, "s", "save the scenario (as in the main view)", NULL, h_other, 0 },
    { { '?', XK(KEY_F(1)), 0 }, "? F1", "the help", NULL, xpg_help, 0 },
    { { XK(KEY_MOUSE), 0 }, "mouse", "click a segment or a key to select it", NULL, h_mouse,
      0 },
    { { 'q', 27, 'p', 0 }, "q Esc p", "close the list (back to the parameters)", "q back",
      h_close, XKF_ANYSIZE },
    { { 0 }, "other keys", "as in the main view (Space, h l, t, b, g, c, :, e)",
      NULL, NULL, 0 },
};

const xp_view xsg_view = {
    .title = "Segment list (p): the path of shape = path",
    .keys = keys,
    .nkeys = (int)(sizeof keys / sizeof keys[0]),
    .draw = seg_draw,
    .tick = tick,
    .wait_ms = wait_ms,
    .unbound = h_other,
    .after_key = XD_STATUS,
    .overlay = 1,
    .sized = 1,
    .clears_msg = 1,
};

int xsg_open(xp_state *st, int key)
{
    (void)key;
    if (st->ses->scn.traj.shape != EVA_SHAPE_PATH)
        xp_msg(st, XR_WARN, "trajectory.shape = circle: segments are not run until shape = "
                            "path (the shape row)");
    clamp(st);
    return xv_run(st, &xsg_view) | XD_ALL;
}

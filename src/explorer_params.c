/* explorer_params.c — the editable parameter rows of the explorer, derived
 * once from the scenario's key table (scn_keys): every labelled key that can
 * be nudged becomes a row, in the table's order, with the table's label,
 * unit and nudge steps. Sections of more than one row get a heading; a
 * named family (the joints) gets a selector row and shows the selected
 * element's keys. Numbers without nudge steps move along a 1-2-5 series,
 * choices cycle through their words, 'min max' pairs give two rows. What
 * each row shows, which key it edits, and how +/- nudge it live here. */
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "text.h"

#define MAX_ROWS 96

/* 1-2-5 series for numbers without nudge steps (the output step). */
static const double steps[] = { 0.0001, 0.0002, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.02,
                                0.05,   0.1,    0.2,    0.5,   1,     2,     5 };
#define NSTEPS ((int)(sizeof steps / sizeof steps[0]))

/* Sections the explorer does not list (edited with ':set'): the scenario's
 * name, the model it reads, the solver's tolerances. */
static const scn_sec_id hidden[] = { SCN_SEC_SCENARIO, SCN_SEC_MODEL, SCN_SEC_SOLVER };

/* Joint keys that only act on a compliant joint (shown dim otherwise). */
static const char *const spring_keys[] = { "stiffness", "damping", "rest" };

static xp_param rows[MAX_ROWS];
static int nrows = -1; /* built on first use */

/* ---- the rows, from the key table --------------------------------------- */

static int is_hidden(scn_sec_id sec)
{
    size_t i;
    for (i = 0; i < sizeof hidden / sizeof hidden[0]; i++)
        if (hidden[i] == sec)
            return 1;
    return 0;
}

/* XPK_* of a key's row, -1 when it has none (texts, paths, names, and
 * choices of one word). */
static int row_kind(const scn_key *k)
{
    int n = 0;
    if (!k->label)
        return -1;
    switch (k->kind) {
    case SCN_NUM:
    case SCN_OPTNUM:
        return k->nudge[0] > 0 ? XPK_NUM : XPK_STEP;
    case SCN_PAIR:
        return XPK_LIMIT;
    case SCN_ENUM:
        while (k->words && k->words[n])
            n++;
        return n >= 2 ? XPK_CHOICE : -1;
    default:
        return -1;
    }
}

static xp_param *add_row(int kind, const char *label)
{
    xp_param *p;
    assert(nrows < MAX_ROWS);
    p = &rows[nrows++];
    memset(p, 0, sizeof *p);
    p->kind = kind;
    snprintf(p->label, sizeof p->label, "%s", label);
    return p;
}

/* One row (two for a pair) for key k. */
static void add_key_rows(const scn_key *k, int kind)
{
    int side, nside = kind == XPK_LIMIT ? 2 : 1;
    for (side = 0; side < nside; side++) {
        char label[sizeof rows[0].label];
        xp_param *p;
        const char *u;
        size_t o = 0;
        snprintf(label, sizeof label, "%s%s", k->label,
                 kind != XPK_LIMIT ? "" : side ? " max" : " min");
        p = add_row(kind, label);
        p->k = k;
        p->side = side;
        p->per_joint = scn_sections[k->sec].kind == SCN_NAMED;
        if (p->per_joint)
            snprintf(p->key, sizeof p->key, "%s", k->name);
        else
            snprintf(p->key, sizeof p->key, "%s.%s", scn_sections[k->sec].name, k->name);
        for (u = k->unit ? k->unit : ""; *u && o + 1 < sizeof p->unit; u++)
            if (*u != '*') /* N*m/rad reads Nm/rad on screen */
                p->unit[o++] = *u;
        p->small = k->nudge[0];
        p->large = k->nudge[1];
    }
}

static void build_rows(void)
{
    int sec, i;
    nrows = 0;
    for (sec = 0; sec < SCN_NSEC; sec++) {
        int n = 0;
        if (is_hidden((scn_sec_id)sec))
            continue;
        if (scn_sections[sec].kind == SCN_INDEXED) { /* a list: one row opens its view */
            xp_param *p = add_row(XPK_LIST, scn_sections[sec].name);
            snprintf(p->label, sizeof p->label, "%ss", scn_sections[sec].name);
            snprintf(p->key, sizeof p->key, "%s", scn_sections[sec].name);
            snprintf(p->unit, sizeof p->unit, "(p)");
            continue;
        }
        for (i = 0; i < scn_nkeys; i++)
            if (scn_keys[i].sec == (scn_sec_id)sec && row_kind(&scn_keys[i]) >= 0)
                n++;
        if (n == 0)
            continue;
        if (scn_sections[sec].kind == SCN_NAMED) {
            xp_param *p = add_row(XPK_JOINT, scn_sections[sec].name);
            p->small = p->large = 1;
        } else if (n > 1) {
            add_row(XPK_HEADING, scn_sections[sec].name);
        }
        for (i = 0; i < scn_nkeys; i++)
            if (scn_keys[i].sec == (scn_sec_id)sec && row_kind(&scn_keys[i]) >= 0)
                add_key_rows(&scn_keys[i], row_kind(&scn_keys[i]));
    }
}

int xpp_count(void)
{
    if (nrows < 0)
        build_rows();
    return nrows;
}

const xp_param *xpp_row(int i)
{
    return i >= 0 && i < xpp_count() ? &rows[i] : NULL;
}

int xpp_selectable(int i)
{
    return i >= 0 && i < xpp_count() && rows[i].kind != XPK_HEADING;
}

int xpp_first_row(const eva_scenario *s)
{
    int i;
    for (i = 0; i < xpp_count(); i++) {
        const xp_param *p = &rows[i];
        if (s->traj.shape == EVA_SHAPE_PATH ? p->kind == XPK_LIST
                                           : p->k && p->k->sec == SCN_SEC_TRAJECTORY &&
                                                 strcmp(p->k->name, "shape") != 0)
            return i;
    }
    return 1;
}

int xpp_joint_row(void)
{
    int i;
    for (i = 0; i < xpp_count(); i++)
        if (rows[i].kind == XPK_JOINT)
            return i;
    return 0;
}

/* ---- values ---------------------------------------------------------------- */

/* Name of the selected joint row, NULL when none; a pin without a section
 * shows its defaults (scn_get_or_default) and a set adds the section. */
static const char *sel_joint(const xp_state *st)
{
    if (st->joint < 0 || st->joint >= xp_nrows(st))
        return NULL;
    return xp_row_name(st, st->joint);
}

/* The selected row's mode: its section's, fixed for a pin without one. */
static eva_mode sel_mode(const xp_state *st)
{
    const eva_joint_cfg *c = xp_row_cfg(st, st->joint);
    return c ? c->mode : EVA_MODE_FIXED;
}

static void fmt_num(double v, char *buf, size_t n)
{
    snprintf(buf, n, "%.6g", v);
    if (strcmp(buf, "-0") == 0)
        snprintf(buf, n, "0");
}

void xpp_key(const xp_state *st, int i, char *buf, size_t n)
{
    const xp_param *p = xpp_row(i);
    const char *j = sel_joint(st);
    if (!p || !p->k) {
        snprintf(buf, n, "%s", "");
        return;
    }
    scn_key_name(p->k, p->per_joint ? (j ? j : "?") : "", buf, n);
}

/* The row's value as the scenario writes it ("" when none). */
static int row_text(const xp_state *st, int i, char *buf, size_t n)
{
    char key[EVA_NAME_MAX + 48];
    xpp_key(st, i, key, sizeof key);
    buf[0] = '\0';
    return key[0] && scn_get_or_default(&st->ses->scn, key, buf, n) == 0 ? 0 : -1;
}

/* Both numbers of a pair row's key; 0 when it has none. */
static int row_pair(const xp_state *st, int i, double lim[2])
{
    char text[128], *end;
    if (row_text(st, i, text, sizeof text) != 0 || !text[0])
        return 0;
    lim[0] = strtod(text, &end);
    lim[1] = strtod(end, NULL);
    return 1;
}

/* Current numeric value of a NUM/STEP/LIMIT row; 0 when there is none. */
static int row_number(const xp_state *st, int i, double *v)
{
    const xp_param *p = &rows[i];
    char key[EVA_NAME_MAX + 48];
    if (p->kind == XPK_LIMIT) {
        double lim[2];
        if (!row_pair(st, i, lim))
            return 0;
        *v = lim[p->side];
        return 1;
    }
    xpp_key(st, i, key, sizeof key);
    return scn_get_number_or_default(&st->ses->scn, key, v) == 0; /* rest without a value: start */
}

/* The circle's keys of [trajectory] (all but shape): unused by a path. */
static int is_circle_key(const xp_param *p)
{
    return p->k && p->k->sec == SCN_SEC_TRAJECTORY && strcmp(p->k->name, "shape") != 0;
}

static int is_spring_key(const xp_param *p)
{
    size_t k;
    for (k = 0; k < sizeof spring_keys / sizeof spring_keys[0]; k++)
        if (p->per_joint && strcmp(p->key, spring_keys[k]) == 0)
            return 1;
    return 0;
}

void xpp_value(const xp_state *st, int i, char *buf, size_t n, int *dim)
{
    const xp_param *p = xpp_row(i);
    const eva_scenario *s = &st->ses->scn;
    const char *j = sel_joint(st);
    char text[128];
    double v;
    *dim = 0;
    buf[0] = '\0';
    if (!p || p->kind == XPK_HEADING)
        return;
    if (p->kind == XPK_JOINT) {
        if (j)
            snprintf(buf, n, "%s %d/%d", j, st->joint + 1, xp_nrows(st));
        return;
    }
    if (p->per_joint && !j)
        return;
    if (p->kind == XPK_LIST) { /* how many, and the key that lists them */
        snprintf(buf, n, "%d", s->nseg);
        *dim = s->traj.shape != EVA_SHAPE_PATH; /* a circle runs none of them */
        return;
    }
    if (s->traj.shape == EVA_SHAPE_PATH && is_circle_key(p))
        *dim = 1;
    if (p->kind == XPK_CHOICE) {
        row_text(st, i, buf, n);
        return;
    }
    if (j && sel_mode(st) != EVA_MODE_COMPLIANT && is_spring_key(p))
        *dim = 1;
    if (!row_number(st, i, &v)) {
        snprintf(buf, n, "%s", "none");
        *dim = 1;
        return;
    }
    fmt_num(v, buf, n);
    /* an optional number without a value shows what it reads as, dim */
    if (p->k->kind == SCN_OPTNUM && row_text(st, i, text, sizeof text) == 0 && !text[0])
        *dim = 1;
}

void xpp_edit_text(const xp_state *st, int i, char *buf, size_t n)
{
    const xp_param *p = xpp_row(i);
    double v;
    int dim;
    buf[0] = '\0';
    if (!p)
        return;
    if (p->kind == XPK_NUM || p->kind == XPK_STEP || p->kind == XPK_LIMIT) {
        if (row_number(st, i, &v))
            fmt_num(v, buf, n);
        return;
    }
    if (p->kind == XPK_CHOICE) {
        xpp_value(st, i, buf, n, &dim);
        return;
    }
    if (p->kind == XPK_JOINT) {
        const char *j = sel_joint(st);
        if (j)
            snprintf(buf, n, "%s", j);
    }
}

/* ---- edits ----------------------------------------------------------------- */

/* Select a joint by name or 1-based number. */
static int pick_joint(xp_state *st, const char *text)
{
    long k;
    int i;
    if (txt_parse_long(text, 1, xp_nrows(st), &k, NULL) == 0) {
        st->joint = (int)k - 1;
        return XD_ALL;
    }
    for (i = 0; i < xp_nrows(st); i++)
        if (strcmp(xp_row_name(st, i), text) == 0) {
            st->joint = i;
            return XD_ALL;
        }
    xp_msg(st, XR_ERROR, "no joint '%s'", text);
    return XD_STATUS;
}

/* One side of a pair typed: the pair with the other side kept (with no
 * data yet, a band symmetric about zero). */
static int apply_pair_side(xp_state *st, int i, const char *key, const char *text)
{
    const xp_param *p = &rows[i];
    double lim[2], x;
    char *end, val[160];
    int has = row_pair(st, i, lim);
    if (!*text)
        return xp_apply_set(st, key, "");
    x = strtod(text, &end);
    if (end == text || *end)
        return xp_apply_set(st, key, text); /* let the scenario's own check word the error */
    if (has) {
        if (p->side == 0)
            snprintf(val, sizeof val, "%.10g %.10g", x, lim[1]);
        else
            snprintf(val, sizeof val, "%.10g %.10g", lim[0], x);
    } else if (p->side == 0) {
        snprintf(val, sizeof val, "%.10g %.10g", x, fabs(x));
    } else {
        snprintf(val, sizeof val, "%.10g %.10g", -fabs(x), x);
    }
    return xp_apply_set(st, key, val);
}

int xpp_apply_text(xp_state *st, int i, const char *text)
{
    const xp_param *p = xpp_row(i);
    char key[EVA_NAME_MAX + 48];
    if (!p || p->kind == XPK_HEADING || p->kind == XPK_LIST)
        return 0;
    if (p->kind == XPK_JOINT)
        return pick_joint(st, text);
    if (p->per_joint && !sel_joint(st))
        return 0;
    xpp_key(st, i, key, sizeof key);
    if (p->kind == XPK_LIMIT)
        return apply_pair_side(st, i, key, text);
    if (strcmp(key, "trajectory.shape") == 0) /* to path: a first segment when none */
        return xsg_set_shape(st, text);
    return xp_apply_set(st, key, text);
}

int xpp_step_series(double cur, int dir, int places, double *next)
{
    int k;
    /* exact member of the series: move `places` places; between two: the
     * first place is the neighbour in that direction */
    if (dir > 0) {
        for (k = 0; k < NSTEPS && steps[k] <= cur * (1 + 1e-9); k++)
            ;
        k += places - 1;
    } else {
        for (k = NSTEPS - 1; k >= 0 && steps[k] >= cur * (1 - 1e-9); k--)
            ;
        k -= places - 1;
    }
    if (k < 0 || k >= NSTEPS)
        return -1;
    *next = steps[k];
    return 0;
}

/* The next word of a choice (dir +-1, cyclic). */
static int nudge_choice(xp_state *st, int i, const char *key, int dir)
{
    const char *const *w = rows[i].k->words;
    char cur[64];
    int n = 0, at = 0;
    row_text(st, i, cur, sizeof cur);
    while (w[n]) {
        if (strcasecmp(w[n], cur) == 0)
            at = n;
        n++;
    }
    if (strcmp(key, "trajectory.shape") == 0) /* to path: a first segment when none */
        return xsg_set_shape(st, w[((at + dir) % n + n) % n]);
    return xp_apply_set(st, key, w[((at + dir) % n + n) % n]);
}

/* A number along the 1-2-5 series (three places for a large step). */
static int nudge_series(xp_state *st, int i, const char *key, int dir, int big)
{
    const xp_param *p = &rows[i];
    double v, next;
    char val[64];
    if (!row_number(st, i, &v))
        return 0;
    if (xpp_step_series(v, dir, big ? 3 : 1, &next) != 0) {
        xp_msg(st, XR_WARN, "%s stays %g %s (the nudge range is %g to %g %s; "
                            "Enter to type any value)", p->label, v, p->unit, steps[0],
               steps[NSTEPS - 1], p->unit);
        return XD_STATUS;
    }
    snprintf(val, sizeof val, "%g", next);
    return xp_apply_set(st, key, val);
}

int xpp_nudge(xp_state *st, int i, int dir, int big)
{
    const xp_param *p = xpp_row(i);
    char key[EVA_NAME_MAX + 48], val[64];
    double v;
    if (!p || p->kind == XPK_HEADING)
        return 0;
    if (p->kind == XPK_LIST) {
        xp_msg(st, XR_DIM, "Enter or p lists the segments (edit, add, delete, reorder)");
        return XD_STATUS;
    }
    if (p->kind == XPK_JOINT) {
        if (xp_nrows(st) > 0)
            st->joint = (st->joint + dir + xp_nrows(st)) % xp_nrows(st);
        return XD_ALL;
    }
    if (p->per_joint && !sel_joint(st))
        return 0;
    xpp_key(st, i, key, sizeof key);
    switch (p->kind) {
    case XPK_CHOICE:
        return nudge_choice(st, i, key, dir);
    case XPK_STEP:
        return nudge_series(st, i, key, dir, big);
    case XPK_LIMIT:
        if (!row_number(st, i, &v)) {
            xp_msg(st, XR_WARN, "%s has no limit data; press Enter to type one", key);
            return XD_STATUS;
        }
        snprintf(val, sizeof val, "%.10g", v + dir * (big ? p->large : p->small));
        return xpp_apply_text(st, i, val);
    default:
        if (!row_number(st, i, &v))
            return 0;
        v += dir * (big ? p->large : p->small);
        if (fabs(v) < 1e-12)
            v = 0;
        snprintf(val, sizeof val, "%.10g", v);
        return xp_apply_set(st, key, val);
    }
}

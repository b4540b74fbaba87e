/* explorer_sweep.c — the sweep view: a map of where the task stays within
 * limits over one or two marked parameters, run by the same sweep code as
 * `evadyn sweep` (threads, cells, ratios) and drawn full screen.
 *
 * `v` marks the selected parameter (two at most; the first marked varies
 * along the columns), `S` opens the map. The map is computed again only
 * when the scenario or the ranges changed since the last one.
 */
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "sweep_out.h"

#define XS_MAX_COLS 41 /* key1 values in a default range */
#define XS_MAX_ROWS 21 /* key2 values in a default range */

int xs_marked(const xp_state *st, const char *key)
{
    int i;
    for (i = 0; i < st->sw.n; i++)
        if (strcmp(st->sw.key[i], key) == 0)
            return i + 1;
    return 0;
}

void xs_free(xp_state *st)
{
    sweep_result_free(&st->sw.res);
    st->sw.have = 0;
}

int xs_toggle(xp_state *st)
{
    const xp_param *p = xpp_row(st->par.row);
    char key[160];
    if (!p || p->kind != XPK_NUM || !scn_key_numeric(p->k)) {
        xp_msg(st, XR_WARN, "only numeric parameters can be swept (radius, period, "
                            "stiffness, ...)");
        return XD_STATUS;
    }
    xpp_key(st, st->par.row, key, sizeof key);
    return xs_toggle_key(st, key, p->large);
}

int xs_toggle_key(xp_state *st, const char *key, double big)
{
    int k = xs_marked(st, key);
    if (k) {
        /* Unmark; a second key moves up to be the first. */
        if (k == 1 && st->sw.n == 2) {
            memcpy(st->sw.key[0], st->sw.key[1], sizeof st->sw.key[0]);
            st->sw.big[0] = st->sw.big[1];
        }
        st->sw.n--;
    } else {
        if (st->sw.n == 2) { /* keep the newer of the two */
            memcpy(st->sw.key[0], st->sw.key[1], sizeof st->sw.key[0]);
            st->sw.big[0] = st->sw.big[1];
            st->sw.n = 1;
        }
        snprintf(st->sw.key[st->sw.n], sizeof st->sw.key[0], "%s", key);
        st->sw.big[st->sw.n] = big;
        st->sw.n++;
    }
    if (st->sw.n == 0)
        xp_msg(st, XR_NORMAL, "no sweep keys marked");
    else if (st->sw.n == 1)
        xp_msg(st, XR_NORMAL, "sweep: %s (mark a second key with v; S opens the map)",
               st->sw.key[0]);
    else
        xp_msg(st, XR_NORMAL, "sweep: %s across, %s down (S opens the map)", st->sw.key[0],
               st->sw.key[1]);
    return XD_PARAMS | XD_STATUS;
}

/* Current numeric value of a scenario key; 0 on failure. */
static double key_value(const xp_state *st, const char *key)
{
    double v;
    return scn_get_number(&st->ses->scn, key, &v) == 0 && isfinite(v) ? v : 0.0;
}

/* 1 when key names one number of this scenario (what a sweep can vary). */
static int sweepable(const xp_state *st, const char *key)
{
    scn_ref ref;
    double v;
    return scn_lookup(key, &ref, NULL) == 0 && scn_key_numeric(ref.key) &&
           scn_get_number(&st->ses->scn, key, &v) == 0;
}

/* Default axis around the current value: half to one and a half times it,
 * or four large nudges up from zero. */
static void default_axis(const xp_state *st, int a, int n, sweep_axis *ax)
{
    double v = key_value(st, st->sw.key[a]);
    snprintf(ax->key, sizeof ax->key, "%s", st->sw.key[a]);
    if (v != 0.0) {
        ax->from = v - 0.5 * fabs(v);
        ax->to = v + 0.5 * fabs(v);
    } else {
        ax->from = 0.0;
        ax->to = 4.0 * st->sw.big[a];
    }
    ax->n = n;
}

/* The axes follow the marks: defaults sized to the screen whenever the
 * marked keys differ from the ones the axes were made for. */
static void ensure_axes(xp_state *st)
{
    sweep_spec *sp = &st->sw.spec;
    int a, same = sp->nax == st->sw.n;
    for (a = 0; same && a < st->sw.n; a++)
        same = strcmp(sp->ax[a].key, st->sw.key[a]) == 0;
    if (same)
        return;
    sp->nax = st->sw.n;
    for (a = 0; a < st->sw.n; a++) {
        int cols = (COLS - 16) / 2, rows = LINES - 9;
        int n = a == 0 ? (cols < XS_MAX_COLS ? cols : XS_MAX_COLS)
                       : (rows < XS_MAX_ROWS ? rows : XS_MAX_ROWS);
        default_axis(st, a, n < 3 ? 3 : n, &sp->ax[a]);
    }
    st->sw.have = 0;
}

/* ---- running ------------------------------------------------------------ */

/* Progress on the view's second line; any key (or a signal) stops. */
static int poll_sweep(void *user, long done, long count)
{
    xp_state *st = user;
    int key, w = COLS - 2, bar;
    char line[160];
    snprintf(line, sizeof line, " running %ld/%ld cells (%.0f%%), any key stops", done, count,
             count > 0 ? 100.0 * (double)done / (double)count : 0.0);
    xt_fill(2, 0, COLS, XR_NORMAL);
    bar = count > 0 ? (int)((double)w * (double)done / (double)count) : 0;
    xt_fill(2, 1, bar, XR_SELECTED);
    xt_putc(2, 1, w, XR_WARN, line);
    refresh();
    if (xt_signal_pending())
        return 1;
    timeout(0);
    if (xt_getkey(&key) == 0 && key != XK(KEY_RESIZE)) {
        st->sw.stopped = 1;
        return 1;
    }
    return 0;
}

static void run_sweep(xp_state *st)
{
    sweep_spec *sp = &st->sw.spec;
    eva_diag d;
    xs_free(st);
    sp->base = &st->ses->scn;
    sp->model = &st->ses->model;
    sp->jobs = sweep_default_jobs(); /* as `evadyn sweep` does: affinity, Slurm */
    sp->first = 0;
    sp->count = sweep_total(sp->ax, sp->nax);
    sp->poll = poll_sweep;
    sp->poll_user = st;
    st->sw.stopped = 0;
    if (sweep_run(sp, &st->sw.res, &d) != 0) {
        char b[600];
        eva_diag_format(&d, b, sizeof b);
        xp_msg(st, XR_ERROR, "sweep: %s", b);
        return;
    }
    st->sw.have = 1;
    st->sw.gen = st->ses->gen;
}

/* ---- drawing ------------------------------------------------------------ */

static xp_role status_role(sweep_status s)
{
    switch (s) {
    case SWEEP_OK: return XR_OK;
    case SWEEP_EXCEEDED: return XR_EXCEEDED;
    case SWEEP_FAILED: return XR_WARN;
    case SWEEP_AT_LIMIT: return XR_WARN;
    case SWEEP_INVALID: case EVA_OUTCOME_NONE: break;
    }
    return XR_DIM;
}

/* Grid index of the value nearest v along an axis. */
static int nearest(const sweep_axis *ax, double v)
{
    int i, best = 0;
    for (i = 1; i < ax->n; i++)
        if (fabs(sweep_value(ax, i) - v) < fabs(sweep_value(ax, best) - v))
            best = i;
    return best;
}

/* The cell index of v on an axis, -1 when v lies off the grid (more than
 * half a step from every value). */
static int on_axis(const sweep_axis *ax, double v)
{
    int i = nearest(ax, v);
    double step = ax->n > 1 ? fabs(ax->to - ax->from) / (ax->n - 1) : 0.0;
    return fabs(sweep_value(ax, i) - v) <= 0.5 * step + 1e-12 * fabs(v) ? i : -1;
}

static void draw_view(xp_state *st, int running)
{
    const sweep_spec *sp = &st->sw.spec;
    const sweep_axis *x = &sp->ax[0], *y = sp->nax > 1 ? &sp->ax[1] : NULL;
    const sweep_result *r = &st->sw.res;
    int ny = y ? y->n : 1, lw = 6, i1, i2, top = 4, cw = 2, cur_x, cur_y;
    char a[64], b[64], line[1100];
    erase();
    xt_fill(0, 0, COLS, XR_HEADER);
    if (y)
        snprintf(line, sizeof line, " Sweep: %s across, %s down", x->key, y->key);
    else
        snprintf(line, sizeof line, " Sweep: %s", x->key);
    xt_put(0, 0, COLS, XR_HEADER, line);
    if (st->sw.have && sp->bisect)
        xt_putf(1, 1, COLS - 2, XR_DIM,
                "%ld of %ld cells (boundary by bisection; b: the whole map), %d jobs, %.2f s%s",
                r->count, sweep_total(sp->ax, sp->nax), sp->jobs, r->seconds,
                st->sw.stopped ? ", stopped" : "");
    else if (st->sw.have)
        xt_putf(1, 1, COLS - 2, XR_DIM, "%ld cells, %d jobs, %.2f s%s", r->count, sp->jobs,
                r->seconds, st->sw.stopped ? ", stopped (? cells not run)" : "");
    /* Column labels: the first and last key1 value. */
    for (i2 = 0; y && i2 < ny; i2++) {
        int l;
        sweep_value_text(y, i2, a, sizeof a);
        l = (int)strlen(a);
        lw = l > lw ? l : lw;
    }
    if (x->n * cw > COLS - lw - 20)
        cw = 1;
    sweep_value_text(x, 0, a, sizeof a);
    sweep_value_text(x, x->n - 1, b, sizeof b);
    xt_putc(top - 1, lw + 3, COLS - lw - 3, XR_KEY, a);
    {
        /* the last value right-aligned over the last column, clear of the first */
        int xb = lw + 3 + (x->n - 1) * cw + 1 - (int)strlen(b);
        int xmin = lw + 4 + (int)strlen(a);
        xt_putc(top - 1, xb > xmin ? xb : xmin, COLS, XR_KEY, b);
        if (lw + 4 + x->n * cw + 12 < COLS)
            xt_putc(top - 1, lw + 4 + x->n * cw, COLS, XR_DIM, " largest ok");
    }
    cur_x = on_axis(x, key_value(st, x->key));
    cur_y = y ? on_axis(y, key_value(st, y->key)) : 0;
    for (i2 = 0; i2 < ny && top + i2 < LINES - 4; i2++) {
        int yy = top + i2, best;
        if (y) {
            sweep_value_text(y, i2, a, sizeof a);
            xt_putf(yy, 1, lw, XR_KEY, "%*s", lw, a);
        }
        for (i1 = 0; i1 < x->n && lw + 3 + i1 * cw < COLS - 1; i1++) {
            const sweep_cell *c = st->sw.have ? sweep_grid_cell(sp, r, i1, i2) : NULL;
            char ch[2] = {c ? sweep_status_char(c->status) : ' ', '\0'};
            xp_role role = c ? status_role(c->status) : XR_DIM;
            if (!running && i1 == st->sw.x && i2 == st->sw.y)
                role = XR_SELECTED;
            else if (i1 == cur_x && i2 == cur_y)
                role = XR_CURSOR; /* the scenario as it is */
            xt_put(yy, lw + 3 + i1 * cw, 1, role, ch);
        }
        /* The boundary, as `evadyn sweep` reports it. */
        if (st->sw.have && lw + 4 + x->n * cw + 12 < COLS) {
            best = sweep_row_best(sp, r, i2);
            if (best >= 0)
                sweep_value_text(x, best, a, sizeof a);
            xt_putf(yy, lw + 4 + x->n * cw, COLS - (lw + 4 + x->n * cw), XR_DIM, " %s",
                    best >= 0 ? a : "none");
        }
    }
    xt_putc(LINES - 4, 1, COLS - 2, XR_DIM,
            ". ok  ~ at limit  X exceeded  F failed  ? invalid or not run   right: largest value "
            "within limits");
    if (st->sw.have && !running) {
        const sweep_cell *c = sweep_grid_cell(sp, r, st->sw.x, st->sw.y);
        char why[400];
        sweep_value_text(x, st->sw.x, a, sizeof a);
        if (y)
            sweep_value_text(y, st->sw.y, b, sizeof b);
        if (c)
            sweep_cell_text(r, c, why, sizeof why);
        if (y)
            snprintf(line, sizeof line, " %s = %s, %s = %s: %s", x->key, a, y->key, b,
                     c ? why : "not run");
        else
            snprintf(line, sizeof line, " %s = %s: %s", x->key, a, c ? why : "not run");
        xt_put(LINES - 3, 0, COLS, c ? status_role(c->status) : XR_NORMAL, line);
    }
    if (st->msg.text[0])
        xt_put(LINES - 2, 0, COLS, st->msg.role, st->msg.text);
    xv_footer(&xs_view, line, sizeof line);
    xt_fill(LINES - 1, 0, COLS, XR_DIM);
    xt_put(LINES - 1, 0, COLS, XR_DIM, line);
}

/* ---- the view ----------------------------------------------------------- */

/* "K1=F:T:N [K2=F:T:N]" for the range editor. */
static void axes_text(const sweep_spec *sp, char *buf, size_t n)
{
    int a;
    size_t used = 0;
    buf[0] = '\0';
    for (a = 0; a < sp->nax && used < n; a++)
        used += (size_t)snprintf(buf + used, n - used, "%s%s=%.6g:%.6g:%d", a ? " " : "",
                                 sp->ax[a].key, sp->ax[a].from, sp->ax[a].to, sp->ax[a].n);
}

/* Read new ranges (and possibly keys) from the user. Returns 1 changed. */
static int edit_ranges(xp_state *st)
{
    char buf[400], *tok, *save = NULL;
    sweep_axis ax[SWEEP_MAX_AXES];
    eva_diag d;
    int n = 0, a;
    axes_text(&st->sw.spec, buf, sizeof buf);
    if (!xe_edit_line(st, "sweep ranges (KEY=FROM:TO:N, one or two): ", buf, sizeof buf, NULL,
                      NULL, 0))
        return 0;
    for (tok = strtok_r(buf, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
        if (n == SWEEP_MAX_AXES) {
            xp_msg(st, XR_ERROR, "sweep: at most two keys");
            return 0;
        }
        if (sweep_parse_axis(tok, &ax[n], &d) != 0) {
            char b[600];
            eva_diag_format(&d, b, sizeof b);
            xp_msg(st, XR_ERROR, "sweep %.60s: %s", tok, b);
            return 0;
        }
        if (!sweepable(st, ax[n].key)) {
            xp_msg(st, XR_ERROR, "sweep: '%s' is not a numeric key of this scenario",
                   ax[n].key);
            return 0;
        }
        n++;
    }
    if (n == 0)
        return 0;
    st->sw.spec.nax = n;
    st->sw.n = n;
    for (a = 0; a < n; a++) {
        st->sw.spec.ax[a] = ax[a];
        memcpy(st->sw.key[a], ax[a].key, sizeof st->sw.key[a]);
        st->sw.big[a] = fabs(ax[a].to - ax[a].from) / 4.0;
    }
    st->msg.text[0] = '\0';
    return 1;
}

/* Write the map to ./NAME-sweep.gp (gnuplot) or ./NAME-sweep.csv. */
static void export_map(xp_state *st, int gnuplot)
{
    char path[EVA_PATH_MAX];
    eva_atomic f;
    eva_diag d;
    const eva_scenario *s = &st->ses->scn;
    if (gnuplot && st->sw.spec.bisect && st->sw.spec.nax > 1) {
        xp_msg(st, XR_ERROR, "the gnuplot map needs every cell: b runs the whole map");
        return;
    }
    xp_export_name(st, gnuplot ? "-sweep.gp" : "-sweep.csv", path, sizeof path);
    if (eva_atomic_open(&f, path, &d) == 0) {
        if (gnuplot)
            sweep_gnuplot(&st->sw.spec, &st->sw.res, s->name[0] ? s->name : path, path, f.fp);
        else
            sweep_csv(&st->sw.spec, &st->sw.res, 1, f.fp);
        if (eva_atomic_commit(&f, &d) == 0) {
            if (gnuplot)
                xp_msg(st, XR_OK, "wrote the map's gnuplot script ./%s (gnuplot %s draws a PNG)",
                       path, path);
            else
                xp_msg(st, XR_OK, "wrote the map's cells ./%s", path);
            return;
        }
    }
    {
        char b[700];
        eva_diag_format(&d, b, sizeof b);
        xp_msg(st, XR_ERROR, "export failed: %s", b);
    }
}

/* Put the cursor on the cell of the scenario's current values. */
static void cursor_to_current(xp_state *st)
{
    const sweep_spec *sp = &st->sw.spec;
    st->sw.x = nearest(&sp->ax[0], key_value(st, sp->ax[0].key));
    st->sw.y = sp->nax > 1 ? nearest(&sp->ax[1], key_value(st, sp->ax[1].key)) : 0;
}

/* Use the cell under the cursor: set its values (one undo step each) and
 * leave the view; the main view re-runs. */
static int use_cell(xp_state *st)
{
    const sweep_spec *sp = &st->sw.spec;
    int a, idx[2] = {st->sw.x, st->sw.y};
    eva_diag d;
    for (a = 0; a < sp->nax; a++) {
        char val[64];
        sweep_value_text(&sp->ax[a], idx[a], val, sizeof val);
        if (ses_set(st->ses, sp->ax[a].key, val, &d) != 0) {
            char b[600];
            eva_diag_format(&d, b, sizeof b);
            xp_msg(st, XR_ERROR, "%s", b);
            return XD_ALL | XD_LAYOUT;
        }
    }
    if (sp->nax > 1) {
        char v0[64], v1[64];
        sweep_value_text(&sp->ax[0], idx[0], v0, sizeof v0);
        sweep_value_text(&sp->ax[1], idx[1], v1, sizeof v1);
        xp_msg(st, XR_NORMAL, "%s = %s, %s = %s (from the sweep; u undoes)", sp->ax[0].key, v0,
               sp->ax[1].key, v1);
    }
    return xp_after_session_change(st) | XD_ALL | XD_LAYOUT;
}

/* ---- keys -------------------------------------------------------------- */

/* Run the map again (new ranges or scenario) with the progress shown. */
static void rerun_map(xp_state *st, int recentre)
{
    draw_view(st, 1);
    run_sweep(st);
    if (recentre)
        cursor_to_current(st);
}

static int h_move(xp_state *st, int key)
{
    xp_sweep_view *sw = &st->sw;
    if (key == 'h' || key == XK(KEY_LEFT))
        sw->x -= sw->x > 0;
    else if (key == 'l' || key == XK(KEY_RIGHT))
        sw->x += sw->x < sw->spec.ax[0].n - 1;
    else if (key == 'k' || key == XK(KEY_UP))
        sw->y -= sw->y > 0;
    else
        sw->y += sw->spec.nax > 1 && sw->y < sw->spec.ax[1].n - 1;
    return XD_ALL;
}

static int h_use(xp_state *st, int key)
{
    (void)key;
    return st->sw.have ? use_cell(st) | XD_CLOSE : XD_ALL;
}

static int h_ranges(xp_state *st, int key)
{
    (void)key;
    if (edit_ranges(st))
        rerun_map(st, 1);
    return XD_ALL;
}

static int h_rerun(xp_state *st, int key)
{
    (void)key;
    rerun_map(st, 0);
    return XD_ALL;
}

/* b: the boundary alone, by bisection of the first key (fewer cells: the
 * map shows only those run), or the whole map again. */
static int h_bisect(xp_state *st, int key)
{
    (void)key;
    st->sw.spec.bisect = !st->sw.spec.bisect;
    rerun_map(st, 0);
    return XD_ALL;
}

static int h_export(xp_state *st, int key)
{
    if (st->sw.have)
        export_map(st, key == 'g');
    return XD_ALL;
}

static int h_close(xp_state *st, int key)
{
    (void)st;
    (void)key;
    return XD_ALL | XD_LAYOUT | XD_CLOSE;
}

static const xp_key keys[] = {
    { { 'h', XK(KEY_LEFT), 0 }, "Left h", "previous value of the first key", "arrows/hjkl move",
      h_move, 0 },
    { { 'l', XK(KEY_RIGHT), 0 }, "Right l", "next value of the first key", NULL, h_move, 0 },
    { { 'k', XK(KEY_UP), 0 }, "Up k", "previous value of the second key", NULL, h_move, 0 },
    { { 'j', XK(KEY_DOWN), 0 }, "Down j", "next value of the second key", NULL, h_move, 0 },
    { { '\r', '\n', XK(KEY_ENTER), 0 }, "Enter", "use this cell's values (u undoes) and close",
      "Enter use this cell", h_use, 0 },
    { { 'r', 0 }, "r", "edit the ranges (KEY=FROM:TO:N, one or two) and run them", "r ranges",
      h_ranges, 0 },
    { { 'R', 0 }, "R", "run the map again", "R re-run", h_rerun, 0 },
    { { 'b', 0 }, "b", "the boundary alone, by bisection of the first key (fewer cells); "
      "b again: the whole map", "b boundary", h_bisect, 0 },
    { { 'g', 'c', 0 }, "g c", "export the map: ./NAME-sweep.gp (gnuplot), ./NAME-sweep.csv",
      "g c export", h_export, 0 },
    { { '?', XK(KEY_F(1)), 0 }, "? F1", "the help", NULL, xpg_help, 0 },
    { { 'q', 27, 'S', 0 }, "q Esc S", "close the map", "q close", h_close, 0 },
};

/* Draw the map, the cursor kept inside it. */
static void sweep_draw(xp_state *st, int flags)
{
    xp_sweep_view *sw = &st->sw;
    (void)flags;
    if (sw->have) {
        if (sw->x >= sw->spec.ax[0].n)
            sw->x = sw->spec.ax[0].n - 1;
        if (sw->y >= (sw->spec.nax > 1 ? sw->spec.ax[1].n : 1))
            sw->y = 0;
    }
    draw_view(st, 0);
}

const xp_view xs_view = {
    .title = "Sweep view (S)",
    .keys = keys,
    .nkeys = (int)(sizeof keys / sizeof keys[0]),
    .draw = sweep_draw,
    .clears_msg = 1,
};

int xs_open(xp_state *st)
{
    if (st->sw.n == 0) {
        /* Nothing marked: sweep the selected parameter alone. */
        int flags = xs_toggle(st);
        if (st->sw.n == 0)
            return flags;
    }
    st->msg.text[0] = '\0';
    ensure_axes(st);
    if (!st->sw.have || st->sw.gen != st->ses->gen)
        rerun_map(st, 1);
    return xv_run(st, &xs_view);
}

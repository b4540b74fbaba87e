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
#include <unistd.h>

#include "fileio.h"

#define XS_MAX_COLS 41 /* key1 values in a default range */
#define XS_MAX_ROWS 21 /* key2 values in a default range */

int xs_marked(const xp_state *st, const char *key)
{
    int i;
    for (i = 0; i < st->nsweep; i++)
        if (strcmp(st->sweep_key[i], key) == 0)
            return i + 1;
    return 0;
}

void xs_free(xp_state *st)
{
    sweep_result_free(&st->sw_res);
    st->sw_have = 0;
}

int xs_toggle(xp_state *st)
{
    const xp_param *p = xpp_row(st->param_row);
    char key[160];
    int k;
    if (!p || p->kind != XPK_NUM) {
        xp_msg(st, XR_WARN, "only numeric parameters can be swept (radius, period, "
                            "stiffness, ...)");
        return XD_STATUS;
    }
    xpp_key(st, st->param_row, key, sizeof key);
    k = xs_marked(st, key);
    if (k) {
        /* Unmark; a second key moves up to be the first. */
        if (k == 1 && st->nsweep == 2) {
            memcpy(st->sweep_key[0], st->sweep_key[1], sizeof st->sweep_key[0]);
            st->sweep_big[0] = st->sweep_big[1];
        }
        st->nsweep--;
    } else {
        if (st->nsweep == 2) { /* keep the newer of the two */
            memcpy(st->sweep_key[0], st->sweep_key[1], sizeof st->sweep_key[0]);
            st->sweep_big[0] = st->sweep_big[1];
            st->nsweep = 1;
        }
        memcpy(st->sweep_key[st->nsweep], key, sizeof st->sweep_key[0]);
        st->sweep_big[st->nsweep] = p->large;
        st->nsweep++;
    }
    if (st->nsweep == 0)
        xp_msg(st, XR_NORMAL, "no sweep keys marked");
    else if (st->nsweep == 1)
        xp_msg(st, XR_NORMAL, "sweep: %s (mark a second key with v; S opens the map)",
               st->sweep_key[0]);
    else
        xp_msg(st, XR_NORMAL, "sweep: %s across, %s down (S opens the map)", st->sweep_key[0],
               st->sweep_key[1]);
    return XD_PARAMS | XD_STATUS;
}

/* 1 when text is one finite number and nothing else (a numeric key). */
static int is_number(const char *text)
{
    char *end;
    double v = strtod(text, &end);
    while (*end == ' ')
        end++;
    return end != text && *end == '\0' && isfinite(v);
}

/* Current numeric value of a scenario key; 0 on failure. */
static double key_value(const xp_state *st, const char *key)
{
    char buf[64];
    double v;
    if (scn_get(&st->ses->scn, key, buf, sizeof buf) != 0)
        return 0.0;
    v = strtod(buf, NULL);
    return isfinite(v) ? v : 0.0;
}

/* Default axis around the current value: half to one and a half times it,
 * or four large nudges up from zero. */
static void default_axis(const xp_state *st, int a, int n, sweep_axis *ax)
{
    double v = key_value(st, st->sweep_key[a]);
    snprintf(ax->key, sizeof ax->key, "%s", st->sweep_key[a]);
    if (v != 0.0) {
        ax->from = v - 0.5 * fabs(v);
        ax->to = v + 0.5 * fabs(v);
    } else {
        ax->from = 0.0;
        ax->to = 4.0 * st->sweep_big[a];
    }
    ax->n = n;
}

/* The axes follow the marks: defaults sized to the screen whenever the
 * marked keys differ from the ones the axes were made for. */
static void ensure_axes(xp_state *st)
{
    sweep_spec *sp = &st->sw_spec;
    int a, same = sp->nax == st->nsweep;
    for (a = 0; same && a < st->nsweep; a++)
        same = strcmp(sp->ax[a].key, st->sweep_key[a]) == 0;
    if (same)
        return;
    sp->nax = st->nsweep;
    for (a = 0; a < st->nsweep; a++) {
        int cols = (COLS - 16) / 2, rows = LINES - 9;
        int n = a == 0 ? (cols < XS_MAX_COLS ? cols : XS_MAX_COLS)
                       : (rows < XS_MAX_ROWS ? rows : XS_MAX_ROWS);
        default_axis(st, a, n < 3 ? 3 : n, &sp->ax[a]);
    }
    st->sw_have = 0;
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
        st->sw_stopped = 1;
        return 1;
    }
    return 0;
}

static void run_sweep(xp_state *st)
{
    sweep_spec *sp = &st->sw_spec;
    eva_diag d;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    xs_free(st);
    sp->base = &st->ses->scn;
    sp->model = &st->ses->model;
    sp->jobs = cores < 1 ? 1 : (cores > SWEEP_MAX_JOBS ? SWEEP_MAX_JOBS : (int)cores);
    sp->first = 0;
    sp->count = sweep_total(sp->ax, sp->nax);
    sp->progress = 0;
    sp->poll = poll_sweep;
    sp->poll_user = st;
    st->sw_stopped = 0;
    if (sweep_run(sp, &st->sw_res, &d) != 0) {
        char b[600];
        eva_diag_format(&d, b, sizeof b);
        xp_msg(st, XR_ERROR, "sweep: %s", b);
        return;
    }
    st->sw_have = 1;
    st->sw_gen = st->ses->gen;
}

/* ---- drawing ------------------------------------------------------------ */

static xp_role status_role(sweep_status s)
{
    switch (s) {
    case SWEEP_OK: return XR_OK;
    case SWEEP_EXCEEDED: return XR_EXCEEDED;
    case SWEEP_FAILED: return XR_WARN;
    case SWEEP_INVALID: break;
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
    const sweep_spec *sp = &st->sw_spec;
    const sweep_axis *x = &sp->ax[0], *y = sp->nax > 1 ? &sp->ax[1] : NULL;
    const sweep_result *r = &st->sw_res;
    int ny = y ? y->n : 1, lw = 6, i1, i2, top = 4, cw = 2, cur_x, cur_y;
    char a[64], b[64], line[1100];
    erase();
    xt_fill(0, 0, COLS, XR_HEADER);
    if (y)
        snprintf(line, sizeof line, " Sweep: %s across, %s down", x->key, y->key);
    else
        snprintf(line, sizeof line, " Sweep: %s", x->key);
    xt_put(0, 0, COLS, XR_HEADER, line);
    if (st->sw_have)
        xt_putf(1, 1, COLS - 2, XR_DIM, "%ld cells, %d jobs, %.2f s%s", r->count, sp->jobs,
                r->seconds, st->sw_stopped ? ", stopped (? cells not run)" : "");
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
            const sweep_cell *c = st->sw_have ? sweep_grid_cell(sp, r, i1, i2) : NULL;
            char ch[2] = {c ? sweep_status_char(c->status) : ' ', '\0'};
            xp_role role = c ? status_role(c->status) : XR_DIM;
            if (!running && i1 == st->sw_x && i2 == st->sw_y)
                role = XR_SELECTED;
            else if (i1 == cur_x && i2 == cur_y)
                role = XR_CURSOR; /* the scenario as it is */
            xt_put(yy, lw + 3 + i1 * cw, 1, role, ch);
        }
        /* The boundary, as `evadyn sweep` reports it. */
        if (st->sw_have && lw + 4 + x->n * cw + 12 < COLS) {
            best = sweep_row_best(sp, r, i2);
            if (best >= 0)
                sweep_value_text(x, best, a, sizeof a);
            xt_putf(yy, lw + 4 + x->n * cw, COLS - (lw + 4 + x->n * cw), XR_DIM, " %s",
                    best >= 0 ? a : "none");
        }
    }
    xt_putc(LINES - 4, 1, COLS - 2, XR_DIM,
            ". ok  X limit exceeded  F failed  ? invalid or not run   right: largest value "
            "within limits");
    if (st->sw_have && !running) {
        const sweep_cell *c = sweep_grid_cell(sp, r, st->sw_x, st->sw_y);
        char why[400];
        sweep_value_text(x, st->sw_x, a, sizeof a);
        if (y)
            sweep_value_text(y, st->sw_y, b, sizeof b);
        if (c)
            sweep_cell_text(r, c, why, sizeof why);
        if (y)
            snprintf(line, sizeof line, " %s = %s, %s = %s: %s", x->key, a, y->key, b,
                     c ? why : "");
        else
            snprintf(line, sizeof line, " %s = %s: %s", x->key, a, c ? why : "");
        xt_put(LINES - 3, 0, COLS, c ? status_role(c->status) : XR_NORMAL, line);
    }
    if (st->msg[0])
        xt_put(LINES - 2, 0, COLS, st->msg_role, st->msg);
    xt_fill(LINES - 1, 0, COLS, XR_DIM);
    xt_put(LINES - 1, 0, COLS, XR_DIM,
           " arrows/hjkl move  Enter use this cell  r ranges  R re-run  g c export  q close");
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
    axes_text(&st->sw_spec, buf, sizeof buf);
    if (!xk_edit_line(st, "sweep ranges (KEY=FROM:TO:N, one or two): ", buf, sizeof buf, NULL,
                      NULL, 0))
        return 0;
    for (tok = strtok_r(buf, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
        char val[64];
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
        if (scn_get(&st->ses->scn, ax[n].key, val, sizeof val) != 0 || !is_number(val)) {
            xp_msg(st, XR_ERROR, "sweep: '%s' is not a numeric key of this scenario",
                   ax[n].key);
            return 0;
        }
        n++;
    }
    if (n == 0)
        return 0;
    st->sw_spec.nax = n;
    st->nsweep = n;
    for (a = 0; a < n; a++) {
        st->sw_spec.ax[a] = ax[a];
        memcpy(st->sweep_key[a], ax[a].key, sizeof st->sweep_key[a]);
        st->sweep_big[a] = fabs(ax[a].to - ax[a].from) / 4.0;
    }
    st->msg[0] = '\0';
    return 1;
}

/* Write the map to ./NAME-sweep.gp (gnuplot) or ./NAME-sweep.csv. */
static void export_map(xp_state *st, int gnuplot)
{
    char path[EVA_PATH_MAX];
    eva_atomic f;
    eva_diag d;
    const eva_scenario *s = &st->ses->scn;
    xk_export_name(st, gnuplot ? "-sweep.gp" : "-sweep.csv", path, sizeof path);
    if (eva_atomic_open(&f, path, &d) == 0) {
        if (gnuplot)
            sweep_gnuplot(&st->sw_spec, &st->sw_res, s->name[0] ? s->name : path, path, f.fp);
        else
            sweep_csv(&st->sw_spec, &st->sw_res, 1, f.fp);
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
    const sweep_spec *sp = &st->sw_spec;
    st->sw_x = nearest(&sp->ax[0], key_value(st, sp->ax[0].key));
    st->sw_y = sp->nax > 1 ? nearest(&sp->ax[1], key_value(st, sp->ax[1].key)) : 0;
}

/* Use the cell under the cursor: set its values (one undo step each) and
 * leave the view; the main view re-runs. */
static int use_cell(xp_state *st)
{
    const sweep_spec *sp = &st->sw_spec;
    int a, idx[2] = {st->sw_x, st->sw_y};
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

int xs_view(xp_state *st)
{
    if (st->nsweep == 0) {
        /* Nothing marked: sweep the selected parameter alone. */
        int flags = xs_toggle(st);
        if (st->nsweep == 0)
            return flags;
    }
    st->msg[0] = '\0';
    ensure_axes(st);
    if (!st->sw_have || st->sw_gen != st->ses->gen) {
        draw_view(st, 1);
        run_sweep(st);
        cursor_to_current(st);
    }
    for (;;) {
        int key;
        draw_view(st, 0);
        refresh();
        timeout(250);
        for (;;) {
            if (xt_signal_pending())
                return XD_ALL | XD_LAYOUT;
            if (xt_getkey(&key) == 0)
                break;
        }
        st->msg[0] = '\0';
        switch (key) {
        case XK(KEY_RESIZE): xd_layout(st); break;
        case 'h': case XK(KEY_LEFT): st->sw_x -= st->sw_x > 0; break;
        case 'l': case XK(KEY_RIGHT): st->sw_x += st->sw_x < st->sw_spec.ax[0].n - 1; break;
        case 'k': case XK(KEY_UP): st->sw_y -= st->sw_y > 0; break;
        case 'j': case XK(KEY_DOWN):
            st->sw_y += st->sw_spec.nax > 1 && st->sw_y < st->sw_spec.ax[1].n - 1;
            break;
        case '\r': case '\n': case XK(KEY_ENTER):
            if (st->sw_have)
                return use_cell(st);
            break;
        case 'r':
            if (edit_ranges(st)) {
                draw_view(st, 1);
                run_sweep(st);
                cursor_to_current(st);
            }
            break;
        case 'R':
            draw_view(st, 1);
            run_sweep(st);
            break;
        case 'g': case 'c':
            if (st->sw_have)
                export_map(st, key == 'g');
            break;
        case 'q': case 27: case 'S':
            return XD_ALL | XD_LAYOUT;
        default: break;
        }
        if (st->sw_have) {
            if (st->sw_x >= st->sw_spec.ax[0].n)
                st->sw_x = st->sw_spec.ax[0].n - 1;
            if (st->sw_y >= (st->sw_spec.nax > 1 ? st->sw_spec.ax[1].n : 1))
                st->sw_y = 0;
        }
    }
}

/* explorer_draw.c — layout and panes: header, parameters, limit table,
 * trace, stick figure, status line. Everything here only reads the session;
 * canvases are sized by the layout, so a frame allocates nothing. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"
#include "kinematics.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

#define RAD2DEG (180.0 / 3.14159265358979323846)
#define PARAM_W 28      /* parameter pane width */
#define LABEL_W 7       /* trace y-axis labels */

/* ---- layout ---------------------------------------------------------- */

static void canvas_size(xp_canvas *c, int cw, int ch, int utf8)
{
    size_t need;
    if (cw < 0)
        cw = 0;
    if (ch < 0)
        ch = 0;
    need = (size_t)cw * (size_t)ch;
    if (need > c->cap) {
        unsigned char *b = realloc(c->bits, need ? need : 1);
        unsigned char *r;
        if (!b) {
            cw = ch = 0;
            need = 0;
        } else {
            c->bits = b;
            r = realloc(c->role, need ? need : 1);
            if (!r) {
                cw = ch = 0;
                need = 0;
            } else {
                c->role = r;
                c->cap = need;
            }
        }
    }
    c->cw = cw;
    c->ch = ch;
    c->sx = utf8 ? 2 : 1;
    c->sy = utf8 ? 4 : 1;
    c->dw = cw * c->sx;
    c->dh = ch * c->sy;
}

void xd_canvas_free(xp_canvas *c)
{
    free(c->bits);
    free(c->role);
    memset(c, 0, sizeof *c);
}

void xd_layout(xp_state *st)
{
    xp_layout *L = &st->lay;
    int H = LINES, W = COLS, nq = st->ses->scn.njoint;
    int rx, rw, th, by, bh, fw;
    memset(L, 0, sizeof *L);
    L->lines = H;
    L->cols = W;
    L->nq = nq;
    L->too_small = W < XP_MIN_COLS || H < XP_MIN_LINES;
    if (L->too_small)
        return;
    L->header = (xp_rect){ 0, 0, 1, W };
    L->status = (xp_rect){ H - 1, 0, 1, W };
    L->params = (xp_rect){ 1, 0, H - 2, PARAM_W };
    rx = PARAM_W + 1;
    rw = W - rx;
    th = 2 + (nq > 0 ? nq : 1);
    if (th > (H - 2) / 2)
        th = (H - 2) / 2;
    L->table = (xp_rect){ 1, rx, th, rw };
    by = 1 + th;
    bh = H - 2 - th;
    /* the figure wants a square-ish scene: a cell is about twice as tall
     * as wide, so 2 columns a row */
    fw = bh * 2;
    if (fw > rw * 2 / 5)
        fw = rw * 2 / 5;
    if (fw < 18)
        fw = 18;
    L->trace = (xp_rect){ by, rx, bh, rw - fw - 1 };
    L->figure = (xp_rect){ by, rx + rw - fw, bh, fw };
    canvas_size(&st->trace_cv, L->trace.w - LABEL_W, L->trace.h - 2, st->utf8);
    canvas_size(&st->fig_cv, L->figure.w, L->figure.h - 1, st->utf8);
}

/* ---- canvas ---------------------------------------------------------- */

static int role_prio(int r)
{
    switch (r) {
    case XR_DIM: case XR_PATH: case XR_LIMIT: return 1;
    case XR_DATA: return 2;
    case XR_FIGURE: return 3;
    case XR_JOINT: return 4;
    case XR_PAYLOAD: return 5;
    case XR_EXCEEDED: return 6;
    case XR_CURSOR: return 7;
    default: return 0;
    }
}

static void cv_clear(xp_canvas *c)
{
    size_t n = (size_t)c->cw * (size_t)c->ch;
    if (n) {
        memset(c->bits, 0, n);
        memset(c->role, 0, n);
    }
}

static void cv_dot(xp_canvas *c, int x, int y, int role)
{
    static const unsigned char bit[2][4] = { { 0x01, 0x02, 0x04, 0x40 },
                                             { 0x08, 0x10, 0x20, 0x80 } };
    int cx, cy;
    size_t i;
    if (x < 0 || y < 0 || x >= c->dw || y >= c->dh)
        return;
    cx = x / c->sx;
    cy = y / c->sy;
    i = (size_t)cy * (size_t)c->cw + (size_t)cx;
    if (c->sx == 2)
        c->bits[i] |= bit[x % 2][y % 4];
    else
        c->bits[i] = 1;
    if (role_prio(role) >= role_prio(c->role[i]))
        c->role[i] = (unsigned char)role;
}

static void cv_line(xp_canvas *c, int x0, int y0, int x1, int y1, int role)
{
    int dx = abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
    int dy = -abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
    int err = dx + dy, guard = 0;
    for (;;) {
        cv_dot(c, x0, y0, role);
        if ((x0 == x1 && y0 == y1) || ++guard > 20000)
            break;
        {
            int e2 = 2 * err;
            if (e2 >= dy) {
                err += dy;
                x0 += sx;
            }
            if (e2 <= dx) {
                err += dx;
                y0 += sy;
            }
        }
    }
}

static wchar_t ascii_glyph(int role)
{
    switch (role) {
    case XR_LIMIT: return L'-';
    case XR_DIM: case XR_PATH: return L'.';
    case XR_EXCEEDED: return L'#';
    case XR_FIGURE: return L'#';
    case XR_JOINT: return L'o';
    case XR_PAYLOAD: return L'@';
    case XR_CURSOR: return L'|';
    default: return L'*';
    }
}

/* Put the canvas on the screen at (y, x), runs of one role at a time. */
static void cv_blit(const xp_canvas *c, int y, int x)
{
    wchar_t run[512];
    int row, col;
    for (row = 0; row < c->ch; row++) {
        int start = 0, n = 0, cur = -1;
        for (col = 0; col <= c->cw; col++) {
            int role = -1;
            wchar_t wc = L' ';
            if (col < c->cw) {
                size_t i = (size_t)row * (size_t)c->cw + (size_t)col;
                if (c->bits[i]) {
                    role = c->role[i];
                    wc = c->sx == 2 ? (wchar_t)(0x2800 + c->bits[i]) : ascii_glyph(role);
                } else {
                    role = XR_NORMAL;
                }
            }
            if (role != cur || n >= (int)(sizeof run / sizeof run[0]) - 1) {
                if (n > 0) {
                    attrset(xt_attr((xp_role)cur));
                    mvaddnwstr(y + row, x + start, run, n);
                }
                start = col;
                n = 0;
                cur = role;
            }
            if (col < c->cw)
                run[n++] = wc;
        }
    }
    attrset(A_NORMAL);
}

/* ---- helpers ---------------------------------------------------------- */

static void clear_rect(const xp_rect *r)
{
    int i;
    for (i = 0; i < r->h; i++)
        xt_fill(r->y + i, r->x, r->w, XR_NORMAL);
}

static void title_bar(const xp_rect *r, int focused, const char *left, const char *right)
{
    xp_role role = focused ? XR_TITLE_FOCUS : XR_TITLE;
    int rw = right ? xt_width(right) : 0;
    xt_fill(r->y, r->x, r->w, role);
    xt_put(r->y, r->x, r->w, role, left);
    if (right && rw + xt_width(left) + 2 <= r->w)
        xt_put(r->y, r->x + r->w - rw - 1, rw, role, right);
}

static void fmt_fit1(char *buf, size_t n, int w, double v);

/* Number in w columns, right-aligned, at least one blank before it. */
static void fmt_fit(char *buf, size_t n, int w, double v)
{
    w--;
    if (w < 1)
        w = 1;
    fmt_fit1(buf + 1, n - 1, w, v);
    buf[0] = ' ';
}

static void fmt_fit1(char *buf, size_t n, int w, double v)
{
    if (isnan(v)) {
        snprintf(buf, n, "%*s", w, "-");
        return;
    }
    if (fabs(v) < 0.05)
        v = 0.0; /* no "-0.0" */
    snprintf(buf, n, "%*.1f", w, v);
    if ((int)strlen(buf) > w)
        snprintf(buf, n, "%*.0f", w, v);
    if ((int)strlen(buf) > w)
        snprintf(buf, n, "%*.2g", w, v);
}

static void fmt_time(char *buf, size_t n, double t)
{
    if (t < 10)
        snprintf(buf, n, "%.2fs", t);
    else if (t < 100)
        snprintf(buf, n, "%.1fs", t);
    else
        snprintf(buf, n, "%.0fs", t);
}

const eva_result *xp_result(const xp_state *st)
{
    return st->ses->have_result ? &st->ses->res : NULL;
}

int xp_cursor_sample(const xp_state *st)
{
    const eva_result *r = xp_result(st);
    int lo = 0, hi;
    if (!r || r->n <= 0)
        return -1;
    hi = r->n - 1;
    if (st->cursor_t <= r->t[0])
        return 0;
    if (st->cursor_t >= r->t[hi])
        return hi;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (r->t[mid] <= st->cursor_t)
            lo = mid;
        else
            hi = mid;
    }
    return st->cursor_t - r->t[lo] <= r->t[hi] - st->cursor_t ? lo : hi;
}

static const char *qty_name(int q)
{
    static const char *const names[XQ_N] = { "torque", "angle", "velocity", "acceleration" };
    return names[q];
}

static const char *qty_unit(int q)
{
    static const char *const units[XQ_N] = { "Nm", "deg", "deg/s", "deg/s2" };
    return units[q];
}

static double qty_value(const eva_result *r, int q, int k, int j)
{
    size_t i = (size_t)k * (size_t)r->nq + (size_t)j;
    switch (q) {
    case XQ_TORQUE: return r->tau[i];
    case XQ_ANGLE: return r->q[i] * RAD2DEG;
    case XQ_VELOCITY: return r->qd[i] * RAD2DEG;
    default: return r->qdd[i] * RAD2DEG;
    }
}

/* Limits of a quantity for joint j of the result's scenario; 0 if none. */
static int qty_limits(const xp_state *st, int q, int j, double lim[2])
{
    const eva_joint_cfg *jc = &st->ses->res_scn.joint[j];
    if (q == XQ_TORQUE && jc->has_torque_limits) {
        lim[0] = jc->torque_limits[0];
        lim[1] = jc->torque_limits[1];
        return 1;
    }
    if (q == XQ_ANGLE && jc->has_angle_limits) {
        lim[0] = jc->angle_limits[0];
        lim[1] = jc->angle_limits[1];
        return 1;
    }
    return 0;
}

/* ---- header and status -------------------------------------------------- */

static void draw_header(const xp_state *st)
{
    const eva_session *s = st->ses;
    const xp_rect *r = &st->lay.header;
    const char *base = strrchr(s->path, '/');
    char left[EVA_PATH_MAX + 300], right[120];
    snprintf(left, sizeof left, " evadyn  %s%s  %s", base ? base + 1 : s->path,
             ses_dirty(s) ? " [modified]" : "", s->scn.name);
    snprintf(right, sizeof right, "%s? help  q quit ", st->playing ? "playing  " : "");
    xt_fill(r->y, r->x, r->w, XR_HEADER);
    xt_put(r->y, r->x, r->w - xt_width(right) - 3, XR_HEADER, left);
    xt_put(r->y, r->x + r->w - xt_width(right), -1, XR_HEADER, right);
}

static void draw_status(const xp_state *st)
{
    const eva_session *s = st->ses;
    const xp_rect *r = &st->lay.status;
    char buf[900], part[700];
    int x = r->x;
    xt_fill(r->y, r->x, r->w, XR_NORMAL);
    if (s->run_state == SES_RUN_INPUT) {
        if (strcmp(s->run_err.file, s->scn.path) == 0)
            snprintf(part, sizeof part, "%s", s->run_err.msg);
        else
            eva_diag_format(&s->run_err, part, sizeof part);
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_ERROR, " cannot run ");
        snprintf(buf, sizeof buf, " %s", part);
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_WARN, buf);
    } else if (s->run_state == SES_RUN_FAILED) {
        const eva_result *res = &s->res;
        if (res->fail_joint >= 0 && res->fail_joint < s->res_scn.njoint)
            snprintf(buf, sizeof buf, " FAILED at t=%.3g s (%s): %s ", res->fail_t,
                     s->res_scn.joint[res->fail_joint].name, res->fail_reason);
        else
            snprintf(buf, sizeof buf, " FAILED at t=%.3g s: %s ", res->fail_t,
                     res->fail_reason);
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_ERROR, buf);
        snprintf(buf, sizeof buf, " %.0f ms", s->run_ms);
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_DIM, buf);
    } else if (s->run_state == SES_RUN_OK) {
        int exc = s->sum.exceeded;
        snprintf(buf, sizeof buf, " %s ", exc ? "EXCEEDED" : "ok");
        x += xt_putc(r->y, x, r->w - (x - r->x), exc ? XR_EXCEEDED : XR_OK, buf);
        snprintf(buf, sizeof buf, "run %.0f ms, %d samples", s->run_ms, s->res.n);
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_DIM, buf);
    }
    if (st->msg[0] && x < r->x + r->w - 4) {
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_DIM, "  |  ");
        xt_putc(r->y, x, r->w - (x - r->x), st->msg_role, st->msg);
    }
}

/* ---- parameter pane -------------------------------------------------- */

int xd_param_value_pos(const xp_state *st, int row, int *y, int *x, int *w)
{
    const xp_rect *r = &st->lay.params;
    int vis = row - st->param_top;
    if (st->lay.too_small || vis < 0 || vis >= r->h - 1)
        return -1;
    *y = r->y + 1 + vis;
    *x = r->x + 14;
    *w = r->w - 14;
    return 0;
}

int xd_param_row_at(const xp_state *st, int y)
{
    const xp_rect *r = &st->lay.params;
    int i = y - r->y - 1 + st->param_top;
    if (y <= r->y || y >= r->y + r->h || i < 0 || i >= xpp_count())
        return -1;
    return i;
}

static void draw_params(xp_state *st)
{
    const xp_rect *r = &st->lay.params;
    int focused = st->focus == XP_PANE_PARAMS;
    int nrow = xpp_count(), vis = r->h - 1, i;
    char right[40];
    if (st->param_row < st->param_top)
        st->param_top = st->param_row;
    if (st->param_row >= st->param_top + vis)
        st->param_top = st->param_row - vis + 1;
    if (st->param_top > 0 && st->param_top + vis > nrow)
        st->param_top = nrow - vis > 0 ? nrow - vis : 0;
    clear_rect(r);
    snprintf(right, sizeof right, "%s", st->param_top > 0 ? "more above" : "");
    title_bar(r, focused, " Parameters", right);
    for (i = 0; i < vis && st->param_top + i < nrow; i++) {
        int row = st->param_top + i, y = r->y + 1 + i, dim;
        const xp_param *p = xpp_row(row);
        char val[80], line[160];
        int sel = row == st->param_row;
        xp_role role;
        xpp_value(st, row, val, sizeof val, &dim);
        if (p->kind == XPK_HEADING) {
            xt_put(y, r->x, r->w, XR_KEY, p->label);
            continue;
        }
        if (p->kind == XPK_JOINT) {
            snprintf(line, sizeof line, "joint %-*s", r->w - 6, val);
            role = sel ? (focused ? XR_SELECTED : XR_TITLE) : XR_KEY;
            xt_put(y, r->x, r->w, role, line);
            continue;
        }
        {
            char key[160];
            int mark;
            xpp_key(st, row, key, sizeof key);
            mark = xs_marked(st, key); /* sweep key 1 or 2: its number in the margin */
            snprintf(line, sizeof line, "%c%-12s %6s %s", mark ? '0' + mark : ' ', p->label, val,
                     strcmp(val, "none") ? p->unit : "");
        }
        role = dim ? XR_DIM : XR_NORMAL;
        if (sel)
            role = focused ? XR_SELECTED : XR_TITLE;
        xt_put(y, r->x, r->w, role, line);
    }
    if (st->param_top + vis < nrow)
        xt_put(r->y + r->h - 1, r->x + r->w - 6, 6, XR_DIM, " more");
}

/* ---- limit table ------------------------------------------------------ */

enum { C_NAME, C_MODE, C_AMIN, C_AMAX, C_ALIM, C_TMIN, C_TMAX, C_TLIM, C_STATUS, NCOL };

static const int col_w[NCOL] = { 10, 10, 7, 7, 12, 7, 7, 12, 13 };
/* columns in order of importance; pairs go together */
static const int col_prio[][2] = {
    { C_NAME, -1 }, { C_STATUS, -1 }, { C_AMIN, C_AMAX }, { C_TMIN, C_TMAX },
    { C_TLIM, -1 }, { C_ALIM, -1 },   { C_MODE, -1 },
};

int xd_table_joint_at(const xp_state *st, int y)
{
    const xp_rect *r = &st->lay.table;
    int j = y - r->y - 2;
    if (y < r->y + 2 || y >= r->y + r->h || j >= st->ses->scn.njoint)
        return -1;
    return j;
}

static void pair_text(char *buf, size_t n, int has, const double v[2])
{
    char t[64];
    if (!has) {
        snprintf(buf, n, "%12s", "no data");
        return;
    }
    snprintf(t, sizeof t, "%.4g..%.4g", v[0], v[1]);
    snprintf(buf, n, "%12s", t);
}

static void draw_table(const xp_state *st)
{
    const xp_rect *r = &st->lay.table;
    const eva_session *s = st->ses;
    const eva_summary *sm = &s->sum;
    int show[NCOL] = { 0 }, used = 0, i, c, j;
    int focused = st->focus == XP_PANE_TABLE;
    int have = s->have_result;
    const eva_scenario *sc = have ? &s->res_scn : &s->scn;
    char title[200], right[80];
    static const char *const head_u[NCOL] = { "joint", "mode", "θ min", "θ max", "θ limits",
                                              "τ min", "τ max", "τ limits", "status" };
    static const char *const head_a[NCOL] = { "joint", "mode", "a.min", "a.max", "a.limits",
                                              "t.min", "t.max", "t.limits", "status" };
    const char *const *head = st->utf8 ? head_u : head_a;

    for (i = 0; i < (int)(sizeof col_prio / sizeof col_prio[0]); i++) {
        int need = col_w[col_prio[i][0]] + (col_prio[i][1] >= 0 ? col_w[col_prio[i][1]] : 0);
        if (used + need > r->w)
            continue;
        used += need;
        show[col_prio[i][0]] = 1;
        if (col_prio[i][1] >= 0)
            show[col_prio[i][1]] = 1;
    }
    clear_rect(r);
    snprintf(title, sizeof title, " Limits  %s, %s%s", st->utf8 ? "θ deg" : "angle deg",
             st->utf8 ? "τ Nm" : "torque Nm", sc->bilateral ? " per side" : "");
    right[0] = '\0';
    if (have && s->run_state == SES_RUN_INPUT)
        snprintf(right, sizeof right, "last good result (%s)",
                 s->res.failed ? "failed" : sm->exceeded ? "exceeded" : "ok");
    else if (have)
        snprintf(right, sizeof right, "%s",
                 s->res.failed ? "run failed" : sm->exceeded ? "LIMITS EXCEEDED" : "all within limits");
    title_bar(r, focused, title, right);
    /* column headings */
    {
        int x = r->x;
        for (c = 0; c < NCOL; c++) {
            if (!show[c])
                continue;
            if (c == C_NAME)
                xt_putf(r->y + 1, x, col_w[c], XR_KEY, "%s", head[c]);
            else if (c == C_MODE || c == C_STATUS)
                xt_putf(r->y + 1, x, col_w[c], XR_KEY, " %s", head[c]);
            else
                xt_putf(r->y + 1, x, col_w[c], XR_KEY, "%*s", col_w[c], head[c]);
            x += col_w[c];
        }
    }
    for (j = 0; j < sc->njoint && 2 + j < r->h; j++) {
        const eva_joint_cfg *jc = &sc->joint[j];
        const eva_joint_summary *js = &sm->joint[j];
        int y = r->y + 2 + j, x = r->x, sel = j == st->joint;
        xp_role base = sel ? (focused ? XR_SELECTED : XR_TITLE) : XR_NORMAL;
        int ok_data = have && j < sm->nq && sm->samples > 0;
        xt_fill(y, r->x, r->w, sel ? base : XR_NORMAL);
        for (c = 0; c < NCOL; c++) {
            char buf[64];
            xp_role role = base;
            if (!show[c])
                continue;
            switch (c) {
            case C_NAME:
                snprintf(buf, sizeof buf, "%d %s", j + 1, jc->name);
                break;
            case C_MODE:
                snprintf(buf, sizeof buf, " %-9s", scn_mode_name(jc->mode));
                break;
            case C_AMIN: case C_AMAX: case C_TMIN: case C_TMAX: {
                const eva_range *rg = c < C_TMIN ? &js->angle : &js->torque;
                double v = (c == C_AMIN || c == C_TMIN) ? (ok_data ? rg->min : NAN)
                                                        : (ok_data ? rg->max : NAN);
                int has = c < C_TMIN ? jc->has_angle_limits : jc->has_torque_limits;
                const double *lim = c < C_TMIN ? jc->angle_limits : jc->torque_limits;
                fmt_fit(buf, sizeof buf, col_w[c], v);
                if (!sel && has && !isnan(v) && (v < lim[0] || v > lim[1]))
                    role = XR_EXCEEDED;
                break;
            }
            case C_ALIM:
                pair_text(buf, sizeof buf, jc->has_angle_limits, jc->angle_limits);
                if (!sel && !jc->has_angle_limits)
                    role = XR_DIM;
                break;
            case C_TLIM:
                pair_text(buf, sizeof buf, jc->has_torque_limits, jc->torque_limits);
                if (!sel && !jc->has_torque_limits)
                    role = XR_DIM;
                break;
            case C_STATUS: {
                char t[24];
                if (!ok_data) {
                    snprintf(buf, sizeof buf, " -");
                } else if (js->angle_exceeded || js->torque_exceeded) {
                    double first = js->angle_exceeded ? js->angle_first_s : js->torque_first_s;
                    const char *what = js->angle_exceeded && js->torque_exceeded ? "BOTH"
                                       : js->angle_exceeded                      ? "ANGLE"
                                                                                 : "TORQUE";
                    if (js->angle_exceeded && js->torque_exceeded &&
                        js->torque_first_s < first)
                        first = js->torque_first_s;
                    fmt_time(t, sizeof t, first);
                    snprintf(buf, sizeof buf, " %s %s", what, t);
                    role = sel ? base : XR_EXCEEDED;
                } else if (!jc->has_angle_limits && !jc->has_torque_limits) {
                    snprintf(buf, sizeof buf, " no limits");
                    role = sel ? base : XR_DIM;
                } else {
                    snprintf(buf, sizeof buf, " ok");
                    role = sel ? base : XR_OK;
                }
                break;
            }
            default:
                buf[0] = '\0';
            }
            xt_put(y, x, col_w[c], role, buf);
            x += col_w[c];
        }
    }
}

/* ---- trace ------------------------------------------------------------ */

static double trace_t1(const eva_result *r)
{
    double t1 = r->duration;
    if (r->n > 0 && r->t[r->n - 1] > t1)
        t1 = r->t[r->n - 1];
    return t1 > 0 ? t1 : 1;
}

int xd_trace_time_at(const xp_state *st, int x, double *t)
{
    const xp_rect *r = &st->lay.trace;
    const eva_result *res = xp_result(st);
    const xp_canvas *c = &st->trace_cv;
    int x0 = r->x + LABEL_W;
    if (!res || res->n <= 0 || c->cw < 2 || x < x0 || x >= x0 + c->cw)
        return -1;
    *t = (double)(x - x0) / (double)(c->cw - 1) * trace_t1(res);
    return 0;
}

/* Largest magnitude of a quantity over the run (for "is this zero"). */
static double hi_all(const eva_result *r, int q, int j)
{
    double m = 0;
    int k;
    for (k = 0; k < r->n; k++) {
        double v = fabs(qty_value(r, q, k, j));
        if (v > m)
            m = v;
    }
    return m;
}

static void draw_trace(xp_state *st)
{
    const xp_rect *r = &st->lay.trace;
    const eva_result *res = xp_result(st);
    xp_canvas *c = &st->trace_cv;
    int focused = st->focus == XP_PANE_TRACE;
    int j = st->joint, q = st->qty, k, ks;
    double lo = HUGE_VAL, hi = -HUGE_VAL, lim[2], t1;
    int has_lim, lim_in[2] = { 1, 1 };
    char title[200], right[120];
    clear_rect(r);
    if (!res || res->n <= 0 || j < 0 || j >= res->nq || c->cw < 2 || c->ch < 2) {
        title_bar(r, focused, " Trace", NULL);
        xt_put(r->y + 2, r->x + 2, r->w - 4, XR_DIM,
               res ? "no samples for this joint" : "no result yet");
        return;
    }
    has_lim = qty_limits(st, q, j, lim);
    ks = xp_cursor_sample(st);
    snprintf(title, sizeof title, " %s %s %s", st->ses->res_scn.joint[j].name, qty_name(q),
             qty_unit(q));
    {
        double v = qty_value(res, q, ks, j);
        if (fabs(v) < 1e-9 * (fabs(hi_all(res, q, j)) + 1e-300))
            v = 0;
        snprintf(right, sizeof right, "t=%.2f s  %s=%.4g", res->t[ks], qty_name(q), v);
        if (xt_width(right) + xt_width(title) + 2 > r->w)
            snprintf(right, sizeof right, "t=%.2f %.4g", res->t[ks], v);
        if (xt_width(right) + xt_width(title) + 2 > r->w)
            snprintf(right, sizeof right, "%.4g", v); /* the time is in the figure's title */
    }
    title_bar(r, focused, title, right);
    for (k = 0; k < res->n; k++) {
        double v = qty_value(res, q, k, j);
        if (v < lo)
            lo = v;
        if (v > hi)
            hi = v;
    }
    /* a limit far outside the data (more than twice the data's span away)
     * would squash the trace flat: it is then marked off scale instead */
    if (has_lim) {
        double span = hi - lo > 0 ? hi - lo : (fabs(hi) > 0 ? fabs(hi) * 0.2 : 1);
        int i;
        for (i = 0; i < 2; i++)
            lim_in[i] = lim[i] >= lo - 2 * span && lim[i] <= hi + 2 * span;
        if (lim_in[0] && lim[0] < lo)
            lo = lim[0];
        if (lim_in[1] && lim[1] > hi)
            hi = lim[1];
    }
    if (!(hi - lo > 1e-9 * (fabs(hi) + fabs(lo)) && hi - lo > 1e-12)) {
        double m = fabs(hi) > 0 ? fabs(hi) * 0.1 : 1;
        lo -= m;
        hi += m;
    } else {
        double pad = (hi - lo) * 0.06;
        lo -= pad;
        hi += pad;
    }
    t1 = trace_t1(res);
    cv_clear(c);
#define TX(t) ((int)lround((t) / t1 * (c->dw - 1)))
#define VY(v) ((int)lround((hi - (v)) / (hi - lo) * (c->dh - 1)))
    if (lo < 0 && hi > 0)
        for (k = 0; k < c->dw; k += 4)
            cv_dot(c, k, VY(0.0), XR_DIM);
    if (has_lim) {
        int i;
        for (i = 0; i < 2; i++)
            if (lim_in[i]) {
                int y = VY(lim[i]);
                cv_line(c, 0, y, c->dw - 1, y, XR_LIMIT);
            }
    }
    {
        int px = 0, py = 0, pout = 0;
        for (k = 0; k < res->n; k++) {
            double v = qty_value(res, q, k, j);
            int x = TX(res->t[k]), y = VY(v);
            int out = has_lim && (v < lim[0] || v > lim[1]);
            if (k == 0)
                cv_dot(c, x, y, out ? XR_EXCEEDED : XR_DATA);
            else
                cv_line(c, px, py, x, y, (out || pout) ? XR_EXCEEDED : XR_DATA);
            px = x;
            py = y;
            pout = out;
        }
    }
    cv_blit(c, r->y + 1, r->x + LABEL_W);
    /* cursor column */
    {
        int cx = r->x + LABEL_W + TX(res->t[ks]) / c->sx, row;
        for (row = 0; row < c->ch; row++) {
            size_t i = (size_t)row * (size_t)c->cw + (size_t)(cx - r->x - LABEL_W);
            if (c->bits[i])
                mvchgat(r->y + 1 + row, cx, 1, A_REVERSE, 0, NULL);
            else
                xt_put(r->y + 1 + row, cx, 1, XR_CURSOR, st->utf8 ? "│" : "|");
        }
    }
    /* y labels: top, bottom, limits */
    {
        char lab[32];
        int rows_used[3] = { -1, -1, -1 }, n = 0, i;
        snprintf(lab, sizeof lab, "%6.4g", hi);
        xt_put(r->y + 1, r->x, LABEL_W - 1, XR_DIM, lab);
        snprintf(lab, sizeof lab, "%6.4g", lo);
        xt_put(r->y + c->ch, r->x, LABEL_W - 1, XR_DIM, lab);
        rows_used[n++] = 0;
        rows_used[n++] = c->ch - 1;
        if (has_lim)
            for (i = 0; i < 2; i++) {
                int row, clash = 0, u;
                if (!lim_in[i]) {
                    /* off scale: an arrow and the value next to the edge */
                    row = i == 1 ? 1 : c->ch - 2;
                    if (c->ch < 5)
                        continue;
                    snprintf(lab, sizeof lab, "%s%.4g", i == 1 ? (st->utf8 ? "↑" : "^")
                                                               : (st->utf8 ? "↓" : "v"),
                             lim[i]);
                    xt_put(r->y + 1 + row, r->x, LABEL_W - 1, XR_LIMIT, lab);
                    rows_used[n < 3 ? n++ : 2] = row;
                    continue;
                }
                row = VY(lim[i]) / c->sy;
                for (u = 0; u < n; u++)
                    if (abs(rows_used[u] - row) < 1)
                        clash = 1;
                if (clash)
                    continue;
                snprintf(lab, sizeof lab, "%6.4g", lim[i]);
                xt_put(r->y + 1 + row, r->x, LABEL_W - 1, XR_LIMIT, lab);
                if (n < 3)
                    rows_used[n++] = row;
            }
        if (lo < 0 && hi > 0) {
            int row = VY(0.0) / c->sy, clash = 0, u;
            for (u = 0; u < n; u++)
                if (abs(rows_used[u] - row) < 1)
                    clash = 1;
            if (!clash)
                xt_put(r->y + 1 + row, r->x, LABEL_W - 1, XR_DIM, "     0");
        }
    }
    /* time axis */
    {
        int y = r->y + 1 + c->ch, x0 = r->x + LABEL_W;
        char lab[32];
        xt_put(y, x0, 2, XR_DIM, "0");
        snprintf(lab, sizeof lab, "%.3g s", t1);
        xt_put(y, x0 + c->cw - xt_width(lab), -1, XR_DIM, lab);
        snprintf(lab, sizeof lab, "%.3g", t1 / 2);
        if (c->cw > 20)
            xt_put(y, x0 + c->cw / 2 - xt_width(lab) / 2, -1, XR_DIM, lab);
        if (res->failed) {
            int fx = x0 + TX(res->fail_t) / c->sx;
            if (fx < x0 + c->cw)
                xt_put(y, fx, 1, XR_EXCEEDED, "x");
        }
    }
#undef TX
#undef VY
}

/* ---- stick figure --------------------------------------------------------- */

/* Joint point P and c.m. C of every body for angles q (rad), from the
 * model's forward kinematics. */
static void fk(const eva_model *m, const double *q, double P[][2], double C[][2])
{
    kin_pos kp;
    int k;
    kin_positions(m, q, &kp);
    for (k = 0; k < m->nbody; k++) {
        P[k][0] = kp.jp[k][0];
        P[k][1] = kp.jp[k][1];
        C[k][0] = kp.com[k][0];
        C[k][1] = kp.com[k][1];
    }
}

static void grow(double lo[2], double hi[2], const double p[2])
{
    int i;
    for (i = 0; i < 2; i++) {
        if (p[i] < lo[i])
            lo[i] = p[i];
        if (p[i] > hi[i])
            hi[i] = p[i];
    }
}

/* Scene bounds over the whole run, once per result. */
static void figure_bounds(xp_state *st)
{
    const eva_session *s = st->ses;
    const eva_result *r = &s->res;
    const eva_model *m = &s->res_model;
    double P[EVA_MAX_BODIES][2], C[EVA_MAX_BODIES][2];
    int k, b, every;
    if (st->fig_serial == s->res_serial)
        return;
    st->fig_serial = s->res_serial;
    st->fig_lo[0] = st->fig_lo[1] = HUGE_VAL;
    st->fig_hi[0] = st->fig_hi[1] = -HUGE_VAL;
    every = r->n > 400 ? r->n / 400 : 1;
    for (k = 0; k < r->n; k += every) {
        fk(m, &r->q[(size_t)k * (size_t)r->nq], P, C);
        for (b = 0; b < m->nbody; b++) {
            grow(st->fig_lo, st->fig_hi, P[b]);
            grow(st->fig_lo, st->fig_hi, C[b]);
        }
        grow(st->fig_lo, st->fig_hi, &r->target[(size_t)k * 3]);
    }
    /* room for the foot restraint drawn under each ground joint */
    for (b = 0; b < m->nbody; b++)
        if (m->body[b].parent < 0) {
            double g[2];
            g[0] = m->body[b].itj[0];
            g[1] = m->body[b].itj[1] - 0.06;
            grow(st->fig_lo, st->fig_hi, g);
        }
}

static void draw_figure(xp_state *st)
{
    const xp_rect *r = &st->lay.figure;
    const eva_session *s = st->ses;
    const eva_result *res = xp_result(st);
    const eva_model *m = &s->res_model;
    xp_canvas *c = &st->fig_cv;
    double P[EVA_MAX_BODIES][2], C[EVA_MAX_BODIES][2], cx, cy, kx, ky, w, h, kk;
    int ks, k, b, heavy = -1, has_child[EVA_MAX_BODIES];
    char title[120], right[60];
    clear_rect(r);
    if (!res || res->n <= 0 || c->cw < 4 || c->ch < 4) {
        title_bar(r, 0, " Figure", NULL);
        return;
    }
    ks = xp_cursor_sample(st);
    snprintf(title, sizeof title, " Figure");
    snprintf(right, sizeof right, "%s t=%.2f s", st->playing ? (st->utf8 ? "▶" : ">") : "",
             res->t[ks]);
    if (st->speed != 1.0 && st->playing) {
        size_t l = strlen(right);
        snprintf(right + l, sizeof right - l, " %gx", st->speed);
    }
    title_bar(r, 0, title, right);
    figure_bounds(st);
    w = st->fig_hi[0] - st->fig_lo[0];
    h = st->fig_hi[1] - st->fig_lo[1];
    if (!(w > 0))
        w = 1;
    if (!(h > 0))
        h = 1;
    w *= 1.12;
    h *= 1.12;
    /* cell widths per metre; a cell is about twice as tall as wide */
    kk = (double)c->cw / w;
    if (2.0 * c->ch / h < kk)
        kk = 2.0 * c->ch / h;
    kx = kk * c->sx;          /* dots per metre, x */
    ky = kk * c->sy / 2.0;    /* dots per metre, y */
    cx = (st->fig_lo[0] + st->fig_hi[0]) / 2;
    cy = (st->fig_lo[1] + st->fig_hi[1]) / 2;
#define FX(x) ((int)lround(c->dw / 2.0 + ((x) - cx) * kx))
#define FY(y) ((int)lround(c->dh / 2.0 - ((y) - cy) * ky))
    cv_clear(c);
    /* the hand path over the whole run */
    {
        int every = res->n > 2000 ? res->n / 2000 : 1;
        for (k = 0; k < res->n; k += every)
            cv_dot(c, FX(res->target[(size_t)k * 3]), FY(res->target[(size_t)k * 3 + 1]),
                   XR_PATH);
    }
    fk(m, &res->q[(size_t)ks * (size_t)res->nq], P, C);
    for (b = 0; b < m->nbody; b++)
        has_child[b] = 0;
    for (b = 0; b < m->nbody; b++) {
        if (m->body[b].parent >= 0)
            has_child[m->body[b].parent] = 1;
        if (heavy < 0 || m->body[b].mass > m->body[heavy].mass)
            heavy = b;
    }
    /* foot restraint under the ground joint */
    for (b = 0; b < m->nbody; b++)
        if (m->body[b].parent < 0) {
            int gx = FX(P[b][0]), gy = FY(P[b][1]) + 1, half = (int)lround(0.12 * kx);
            cv_line(c, gx - half, gy, gx + half, gy, XR_DIM);
            cv_line(c, gx - half, gy + 1, gx + half, gy + 1, XR_DIM);
        }
    /* segments: joint point -> c.m. -> children's joint points */
    for (b = 0; b < m->nbody; b++) {
        const eva_body *bd = &m->body[b];
        int role = b == heavy && bd->mass > 0.5 * m->total_mass ? XR_PAYLOAD : XR_FIGURE;
        if (role == XR_PAYLOAD)
            role = XR_DIM; /* the payload's lever arm: thin */
        cv_line(c, FX(P[b][0]), FY(P[b][1]), FX(C[b][0]), FY(C[b][1]), role);
        for (k = 0; k < m->nbody; k++)
            if (m->body[k].parent == b)
                cv_line(c, FX(C[b][0]), FY(C[b][1]), FX(P[k][0]), FY(P[k][1]), XR_FIGURE);
        if (!has_child[b] && b != heavy) {
            /* a leaf: carry the segment on past its c.m. */
            double ex = 2 * C[b][0] - P[b][0], ey = 2 * C[b][1] - P[b][1];
            cv_line(c, FX(C[b][0]), FY(C[b][1]), FX(ex), FY(ey), XR_FIGURE);
        }
    }
    /* joints, red when beyond a limit at this instant */
    for (b = 0; b < m->nbody; b++) {
        const eva_body *bd = &m->body[b];
        int role = XR_JOINT;
        if (bd->joint != EVA_JOINT_PIN || bd->q < 0)
            continue;
        if (bd->q < s->res_scn.njoint) {
            const eva_joint_cfg *jc = &s->res_scn.joint[bd->q];
            double a = res->q[(size_t)ks * (size_t)res->nq + (size_t)bd->q] * RAD2DEG;
            double t = res->tau[(size_t)ks * (size_t)res->nq + (size_t)bd->q];
            if ((jc->has_angle_limits && (a < jc->angle_limits[0] || a > jc->angle_limits[1])) ||
                (jc->has_torque_limits && (t < jc->torque_limits[0] || t > jc->torque_limits[1])))
                role = XR_EXCEEDED;
        }
        {
            int x = FX(P[b][0]), y = FY(P[b][1]);
            cv_dot(c, x, y, role);
            if (c->sx == 2) {
                cv_dot(c, x + 1, y, role);
                cv_dot(c, x, y + 1, role);
                cv_dot(c, x + 1, y + 1, role);
            }
        }
    }
    /* the payload */
    if (heavy >= 0) {
        int x = FX(C[heavy][0]), y = FY(C[heavy][1]), rr = c->sx == 2 ? 3 : 0, dx, dy;
        for (dy = -rr; dy <= rr; dy++)
            for (dx = -rr; dx <= rr; dx++)
                if (dx * dx + dy * dy <= rr * rr + 1)
                    cv_dot(c, x + dx, y + dy, XR_PAYLOAD);
    }
#undef FX
#undef FY
    cv_blit(c, r->y + 1, r->x);
}

/* ---- everything ------------------------------------------------------------ */

void xd_draw_too_small(const xp_state *st)
{
    char l1[80], l2[80];
    const char *l3 = "resize, or q to quit";
    int y = LINES / 2 - 1;
    (void)st;
    erase();
    snprintf(l1, sizeof l1, "terminal too small");
    snprintf(l2, sizeof l2, "(need %dx%d, have %dx%d)", XP_MIN_COLS, XP_MIN_LINES, COLS, LINES);
    if (COLS >= (int)(strlen(l1) + strlen(l2) + 1)) {
        char one[160];
        snprintf(one, sizeof one, "%s %s", l1, l2);
        xt_put(y, (COLS - (int)strlen(one)) / 2 > 0 ? (COLS - (int)strlen(one)) / 2 : 0, -1,
               XR_WARN, one);
    } else {
        xt_put(y, (COLS - (int)strlen(l1)) / 2 > 0 ? (COLS - (int)strlen(l1)) / 2 : 0, -1,
               XR_WARN, l1);
        xt_put(y + 1, (COLS - (int)strlen(l2)) / 2 > 0 ? (COLS - (int)strlen(l2)) / 2 : 0, -1,
               XR_WARN, l2);
    }
    xt_put(y + 2, (COLS - (int)strlen(l3)) / 2 > 0 ? (COLS - (int)strlen(l3)) / 2 : 0, -1,
           XR_DIM, l3);
}

void xd_draw(xp_state *st, int flags)
{
    const xp_layout *L = &st->lay;
    if (L->too_small) {
        xd_draw_too_small(st);
        return;
    }
    if (flags & XD_HEADER)
        draw_header(st);
    if (flags & XD_PARAMS)
        draw_params(st);
    if (flags & XD_TABLE)
        draw_table(st);
    if (flags & XD_TRACE)
        draw_trace(st);
    if (flags & XD_FIGURE)
        draw_figure(st);
    if (flags & XD_STATUS)
        draw_status(st);
    if (flags & (XD_PARAMS | XD_TABLE | XD_TRACE | XD_FIGURE)) {
        xt_vline(L->params.y, L->params.x + L->params.w, L->params.h, XR_DIM, st->utf8);
        xt_vline(L->trace.y, L->trace.x + L->trace.w, L->trace.h, XR_DIM, st->utf8);
    }
}

/* explorer_draw.c — the main view's text panes: header, status line,
 * parameter pane and limit table, and xd_draw, which draws the panes a
 * handler's flags name (the trace and the figure have files of their own).
 * Everything here only reads the session. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"
#include "inputs.h"
#include "text.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- helpers ---------------------------------------------------------- */

void xd_clear_rect(const xp_rect *r)
{
    int i;
    for (i = 0; i < r->h; i++)
        xt_fill(r->y + i, r->x, r->w, XR_NORMAL);
}

void xd_title_bar(const xp_rect *r, int focused, const char *left, const char *right)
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

/* ---- header and status -------------------------------------------------- */

static void draw_header(const xp_state *st)
{
    const eva_session *s = st->ses;
    const xp_rect *r = &st->lay.header;
    const char *base = strrchr(s->path, '/');
    char left[EVA_PATH_MAX + 1200], right[120], foot[100], who[300], pin[400] = "";
    /* which crew and payload the figures show (SPEC §10) */
    inputs_short(&s->model, s->scn.endpoint, who, sizeof who);
    if (st->base.have) { /* what the pinned baseline was, first: it must fit at 80 columns */
        pin[0] = '[';
        xb_describe(&st->base, &s->res_scn, pin + 1, sizeof pin - 4);
        strcat(pin, "]  ");
    }
    snprintf(left, sizeof left, " evadyn  %s%s%s  %s  |  %s", pin, base ? base + 1 : s->path,
             ses_dirty(s) ? " [modified]" : "", s->scn.name, who);
    xv_footer(&xm_view, foot, sizeof foot); /* the table's foot labels: "? help  q quit" */
    snprintf(right, sizeof right, "%s%s ", st->play.playing ? "playing  " : "", foot + 1);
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
    if (s->run_state == EVA_OUTCOME_INVALID) {
        if (strcmp(s->run_err.file, s->scn.path) == 0)
            snprintf(part, sizeof part, "%s", s->run_err.msg);
        else
            eva_diag_format(&s->run_err, part, sizeof part);
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_ERROR, " cannot run ");
        snprintf(buf, sizeof buf, " %s", part);
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_WARN, buf);
    } else if (s->run_state == EVA_OUTCOME_FAILED) {
        const eva_result *res = &s->res;
        sim_fail_msg f = {SIM_FAIL_TEXT_PAREN, " FAILED", 3, res->fail_t, 0.0,
                          res->fail_joint >= 0 && res->fail_joint < s->res_task.nq
                              ? s->res_task.joint[res->fail_joint].name : NULL,
                          res->fail_kind, res->fail_reason};
        size_t k = (size_t)sim_fail_text(buf, sizeof buf - 1, &f);
        if (k < sizeof buf - 1)
            memcpy(buf + k, " ", 2); /* the label's closing margin */
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_ERROR, buf);
        snprintf(buf, sizeof buf, " %.0f ms", s->run_ms);
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_DIM, buf);
    } else if (s->run_state == EVA_OUTCOME_OK) {
        int exc = s->sum.exceeded, at = s->sum.at_limit;
        snprintf(buf, sizeof buf, " %s ", exc ? "EXCEEDED" : at ? "AT LIMIT" : "ok");
        x += xt_putc(r->y, x, r->w - (x - r->x), exc ? XR_EXCEEDED : at ? XR_WARN : XR_OK, buf);
        snprintf(buf, sizeof buf, "run %.0f ms, %d samples", s->run_ms, s->res.n);
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_DIM, buf);
    }
    if (st->msg.text[0] && x < r->x + r->w - 4) {
        int room;
        x += xt_putc(r->y, x, r->w - (x - r->x), XR_DIM, "  |  ");
        room = r->w - (x - r->x);
        if (xt_width(st->msg.text) > room && room > 12) { /* cut: say where it is whole */
            x += xt_putc(r->y, x, room - 7, st->msg.role, st->msg.text);
            xt_putc(r->y, x, r->w - (x - r->x), XR_KEY, st->utf8 ? " \xe2\x80\xa6 e " : " ... e");
        } else {
            xt_putc(r->y, x, room, st->msg.role, st->msg.text);
        }
    }
}

/* ---- parameter pane -------------------------------------------------- */

int xd_param_value_pos(const xp_state *st, int row, int *y, int *x, int *w)
{
    const xp_rect *r = &st->lay.params;
    int vis = row - st->par.top;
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
    int i = y - r->y - 1 + st->par.top;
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
    if (st->par.row < st->par.top)
        st->par.top = st->par.row;
    if (st->par.row >= st->par.top + vis)
        st->par.top = st->par.row - vis + 1;
    if (st->par.top > 0 && st->par.top + vis > nrow)
        st->par.top = nrow - vis > 0 ? nrow - vis : 0;
    xd_clear_rect(r);
    snprintf(right, sizeof right, "%s", st->par.top > 0 ? "more above" : "");
    xd_title_bar(r, focused, " Parameters", right);
    for (i = 0; i < vis && st->par.top + i < nrow; i++) {
        int row = st->par.top + i, y = r->y + 1 + i, dim;
        const xp_param *p = xpp_row(row);
        char val[80], line[160];
        int sel = row == st->par.row;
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
    if (st->par.top + vis < nrow)
        xt_put(r->y + r->h - 1, r->x + r->w - 6, 6, XR_DIM, " more");
}

/* ---- limit table ------------------------------------------------------ */

enum { C_NAME, C_MODE, C_AMIN, C_AMAX, C_ALIM, C_TMIN, C_TMAX, C_TLIM, C_STATUS,
       C_LOAD, C_DTAU, C_DANG, C_SPARK, NCOL };

/* C_LOAD: endurance index D (an estimate), or positive work without strength
 * data (xd_load_text); C_DTAU, C_DANG: differences against a pinned baseline (only then);
 * C_SPARK: the sparkline, as wide as the layout gives it (0: none) */
static const int col_w[NCOL] = { 10, 10, 7, 7, 12, 7, 7, 12, 13, 8, 8, 8, 0 };
/* columns in order of importance; pairs go together */
static const int col_prio[][2] = {
    { C_NAME, -1 }, { C_STATUS, -1 }, { C_DTAU, C_DANG }, { C_AMIN, C_AMAX },
    { C_TMIN, C_TMAX }, { C_TLIM, -1 }, { C_ALIM, -1 }, { C_MODE, -1 }, { C_SPARK, -1 },
    { C_LOAD, -1 },
};

static int col_width(const xp_state *st, int c)
{
    return c == C_SPARK ? st->lay.spark_w : col_w[c];
}

int xd_table_joint_at(const xp_state *st, int y)
{
    const xp_rect *r = &st->lay.table;
    int j = y - r->y - 2;
    if (y < r->y + 2 || y >= r->y + r->h || j >= xp_nrows(st))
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

/* Which columns fit in w cells, in order of importance. */
static void table_columns(const xp_state *st, int w, int show[NCOL])
{
    int i, used = 0;
    for (i = 0; i < NCOL; i++)
        show[i] = 0;
    for (i = 0; i < (int)(sizeof col_prio / sizeof col_prio[0]); i++) {
        int c0 = col_prio[i][0], c1 = col_prio[i][1];
        int need = col_width(st, c0) + (c1 >= 0 ? col_width(st, c1) : 0);
        if (used + need > w || need == 0 || (c0 == C_DTAU && !st->base.have))
            continue;
        used += need;
        show[col_prio[i][0]] = 1;
        if (col_prio[i][1] >= 0)
            show[col_prio[i][1]] = 1;
    }
}

/* Title bar and column headings. */
static void table_head(const xp_state *st, const int show[NCOL])
{
    static const char *const head_u[NCOL] = { "joint", "mode", "θ min", "θ max", "θ limits",
                                              "τ min", "τ max", "τ limits", "status",
                                              "D est", "Δτ pk", "Δθ", "run" };
    static const char *const head_a[NCOL] = { "joint", "mode", "a.min", "a.max", "a.limits",
                                              "t.min", "t.max", "t.limits", "status",
                                              "D est", "d.t pk", "d.a", "run" };
    const char *const *head = st->utf8 ? head_u : head_a;
    const xp_rect *r = &st->lay.table;
    const eva_session *s = st->ses;
    const eva_summary *sm = &s->sum;
    int have = s->have_result, x = r->x, c;
    const eva_task *tk = have ? &s->res_task : &s->task;
    char title[200], right[80];
    snprintf(title, sizeof title, " Limits  %s, %s%s", st->utf8 ? "θ deg" : "angle deg",
             st->utf8 ? "τ Nm" : "torque Nm", tk->bilateral ? " per side" : "");
    right[0] = '\0';
    if (have && s->run_state == EVA_OUTCOME_INVALID)
        snprintf(right, sizeof right, "last good result (%s)",
                 s->res.failed ? "failed" : sum_status(sm));
    else if (have)
        snprintf(right, sizeof right, "%s",
                 s->res.failed    ? "run failed"
                 : sm->exceeded ? "LIMITS EXCEEDED"
                 : sm->at_limit ? "AT LIMIT (within tolerance)"
                                : "all within limits");
    xd_title_bar(r, st->focus == XP_PANE_TABLE, title, right);
    for (c = 0; c < NCOL; c++) {
        if (!show[c])
            continue;
        int w = col_width(st, c);
        if (c == C_NAME)
            xt_putf(r->y + 1, x, w, XR_KEY, "%s", head[c]);
        else if (c == C_MODE || c == C_STATUS || c == C_SPARK)
            xt_putf(r->y + 1, x, w, XR_KEY, " %s", head[c]);
        else /* right-aligned by display width (θ, τ, Δ are one column, several bytes) */
            xt_putf(r->y + 1, x, w, XR_KEY, "%*s%s", w - xt_width(head[c]), "", head[c]);
        x += w;
    }
}

/* The status cell of a joint: what was exceeded first and when. */
static xp_role status_cell(const eva_task_joint *jc, const eva_joint_summary *js, int ok_data,
                           char *buf, size_t n)
{
    char t[24];
    if (!ok_data) {
        snprintf(buf, n, " -");
        return XR_NORMAL;
    }
    if (js->angle_exceeded || js->torque_exceeded) {
        double first = js->angle_exceeded ? js->angle_first_s : js->torque_first_s;
        const char *what = js->angle_exceeded && js->torque_exceeded ? "BOTH"
                           : js->angle_exceeded                      ? "ANGLE"
                                                                     : "TORQUE";
        if (js->angle_exceeded && js->torque_exceeded && js->torque_first_s < first)
            first = js->torque_first_s;
        fmt_time(t, sizeof t, first);
        snprintf(buf, n, " %s %s", what, t);
        return XR_EXCEEDED;
    }
    if (!jc || (!jc->has_angle_limits && !jc->has_torque_limits)) {
        snprintf(buf, n, " no limits");
        return XR_DIM;
    }
    if (js->angle_at_limit || js->torque_at_limit) {
        snprintf(buf, n, " at limit");
        return XR_WARN;
    }
    snprintf(buf, n, " ok");
    return XR_OK;
}

int xd_load_text(const effort_joint *ld, int w, char *buf, size_t n)
{
    char t[32];
    int kind;
    if (ld->has_strength && !isnan(ld->endurance)) {
        snprintf(t, sizeof t, ld->endurance < 0.0005 ? "0" : "%.3g", ld->endurance);
        kind = ld->endurance_flag ? 2 : 1;
    } else if (isnan(ld->work_pos)) {
        snprintf(t, sizeof t, "-");
        kind = 0;
    } else {
        snprintf(t, sizeof t, "%.3gJ", ld->work_pos);
        kind = 0;
    }
    snprintf(buf, n, "%*s", w, t);
    return kind;
}

/* A difference right-aligned in w columns with its sign; "0" when it
 * rounds to nothing at the shown precision. */
static void delta_text(char *buf, size_t n, int w, double d)
{
    char t[32];
    if (isnan(d))
        snprintf(t, sizeof t, "-");
    else if (fabs(d) < 0.05)
        snprintf(t, sizeof t, "0");
    else
        snprintf(t, sizeof t, fabs(d) < 1000 ? "%+.1f" : "%+.3g", d);
    snprintf(buf, n, "%*s", w, t);
}

/* Row j's limits as shown: angles in degrees, torques per side (the task
 * holds radians and both sides); 0 when it has none. */
static int shown_limits(const xp_state *st, int j, int torque, double lim[2])
{
    const eva_session *s = st->ses;
    const eva_task_joint *jc = xp_row_shown(st, j);
    return torque ? task_torque_limits_side(s->have_result ? &s->res_task : &s->task, jc, lim)
                  : task_angle_limits_deg(jc, lim);
}

/* Text of cell c of joint row j and its role (base: the row's). */
static xp_role table_cell(const xp_state *st, int j, int c, int sel, xp_role base, char *buf,
                          size_t n)
{
    const eva_session *s = st->ses;
    const eva_task_joint *jc = xp_row_shown(st, j);
    int rj = xp_row_res(st, j);
    const eva_joint_summary *js = &s->sum.joint[rj >= 0 ? rj : 0];
    int ok_data = s->have_result && rj >= 0 && rj < s->sum.nq && s->sum.samples > 0;
    xp_role role = base;
    switch (c) {
    case C_NAME:
        snprintf(buf, n, "%d %s", j + 1, xp_row_name(st, j));
        break;
    case C_MODE:
        snprintf(buf, n, " %-9s", scn_mode_name(jc ? jc->mode : EVA_MODE_FIXED));
        break;
    case C_AMIN: case C_AMAX: case C_TMIN: case C_TMAX: {
        const eva_range *rg = c < C_TMIN ? &js->angle : &js->torque;
        double v = (c == C_AMIN || c == C_TMIN) ? (ok_data ? rg->min : NAN)
                                                : (ok_data ? rg->max : NAN);
        double lim[2];
        int has = shown_limits(st, j, c >= C_TMIN, lim);
        fmt_fit(buf, n, col_w[c], v);
        if (!sel && has && !isnan(v) && (v < lim[0] || v > lim[1]))
            role = XR_EXCEEDED;
        break;
    }
    case C_ALIM: case C_TLIM: {
        double lim[2];
        int has = shown_limits(st, j, c == C_TLIM, lim);
        pair_text(buf, n, has, lim);
        if (!sel && !has)
            role = XR_DIM;
        break;
    }
    case C_STATUS: {
        xp_role st_role = status_cell(jc, js, ok_data, buf, n);
        if (!sel && ok_data)
            role = st_role;
        break;
    }
    case C_LOAD: {
        int kind;
        if (!ok_data) {
            snprintf(buf, n, "%*s", col_w[c], "-");
            break;
        }
        kind = xd_load_text(&js->load, col_w[c], buf, n);
        if (!sel)
            role = kind == 2 ? XR_EXCEEDED : kind == 0 ? XR_DIM : role;
        break;
    }
    case C_DTAU: case C_DANG: {
        int bj = xb_joint(&st->base, xp_row_name(st, j));
        xb_diff d;
        if (!ok_data || bj < 0 || bj >= st->base.sum.nq) {
            snprintf(buf, n, "%*s", col_w[c], "-");
            break;
        }
        xb_delta(&st->base.sum.joint[bj], js, &d);
        delta_text(buf, n, col_w[c], c == C_DTAU ? d.peak_torque : d.angle);
        if (!sel && strchr(buf, '+') == NULL && strchr(buf, '-') == NULL)
            role = XR_DIM; /* no change */
        break;
    }
    case C_SPARK:
        xsp_cell(st, rj, buf, n);
        if (!sel)
            role = XR_DATA;
        break;
    default:
        buf[0] = '\0';
    }
    return role;
}

static void draw_table(const xp_state *st)
{
    const xp_rect *r = &st->lay.table;
    int show[NCOL], c, j, focused = st->focus == XP_PANE_TABLE;
    table_columns(st, r->w, show);
    xd_clear_rect(r);
    table_head(st, show);
    for (j = 0; j < xp_nrows(st) && 2 + j < r->h; j++) {
        int y = r->y + 2 + j, x = r->x, sel = j == st->joint;
        xp_role base = sel ? (focused ? XR_SELECTED : XR_TITLE) : XR_NORMAL;
        xt_fill(y, r->x, r->w, sel ? base : XR_NORMAL);
        for (c = 0; c < NCOL; c++) {
            char buf[128];
            xp_role role;
            if (!show[c])
                continue;
            role = table_cell(st, j, c, sel, base, buf, sizeof buf);
            xt_put(y, x, col_width(st, c), role, buf);
            x += col_width(st, c);
        }
    }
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
        xtr_draw(st);
    if (flags & XD_FIGURE)
        xf_draw(st);
    if (flags & XD_STATUS)
        draw_status(st);
    if (flags & (XD_PARAMS | XD_TABLE | XD_TRACE | XD_FIGURE)) {
        xt_vline(L->params.y, L->params.x + L->params.w, L->params.h, XR_DIM, st->utf8);
        xt_vline(L->trace.y, L->trace.x + L->trace.w, L->trace.h, XR_DIM, st->utf8);
    }
}

/* explorer_trace.c — the trace pane: one quantity (torque, angle, velocity,
 * acceleration, muscle torque in % of strength) of the selected joint over the run, its limits as lines
 * (or arrows when far off scale), the time cursor, the failure time, and
 * where a path's segments join (dotted lines, ticks on the time axis). */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"
#include "muscle.h"
#include "text.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


/* The plot's scales: data range with its limits, and the dot mapping. */
typedef struct {
    double lo, hi;                   /* quantity units, bottom and top of the plot */
    double t1;                       /* s, right edge */
    double lim[2];                   /* quantity units, the limits when has_lim */
    int has_lim;                     /* the quantity has limits for this joint */
    int lim_in[2];                   /* each limit lies on the scale (else an arrow) */
} trace_scale;

static const char *qty_name(int q)
{
    static const char *const names[XQ_N] = { "torque", "angle", "velocity", "acceleration",
                                               "strength" };
    return names[q];
}

static const char *qty_unit(int q)
{
    static const char *const units[XQ_N] = { "Nm", "deg", "deg/s", "deg/s2", "%" };
    return units[q];
}

static double qty_value(const eva_result *r, int q, int k, int j)
{
    size_t i = (size_t)k * (size_t)r->nq + (size_t)j;
    switch (q) {
    case XQ_TORQUE: return r->tau[i];
    case XQ_ANGLE: return r->q[i] * TXT_RAD2DEG;
    case XQ_VELOCITY: return r->qd[i] * TXT_RAD2DEG;
    case XQ_STRENGTH: /* NaN where the joint has no strength data */
        return r->muscle && r->strength_lo && r->strength_hi ? musc_strength_pct(r, k, j) : NAN;
    default: return r->qdd[i] * TXT_RAD2DEG;
    }
}

/* Coordinate of the selected row in the result, -1 none. */
static int trace_joint(const xp_state *st)
{
    return xp_row_res(st, st->joint);
}

/* Limits of a quantity for joint j of the result's task, as shown (deg, N*m
 * per side); 0 if none. */
static int qty_limits(const xp_state *st, int q, int j, double lim[2])
{
    const eva_task *t = &st->ses->res_task;
    const eva_task_joint *jc = &t->joint[j];
    if (q == XQ_TORQUE)
        return task_torque_limits_side(t, jc, lim);
    if (q == XQ_STRENGTH) { /* |muscle| / strength: one limit, 100 % */
        lim[0] = -HUGE_VAL;
        lim[1] = 100.0;
        return 1;
    }
    if (q == XQ_ANGLE)
        return task_angle_limits_deg(jc, lim);
    return 0;
}

int xtr_strength_samples(const eva_result *r, int j, int n, double *peak)
{
    int k, m = 0;
    *peak = 0;
    if (!r->muscle || !r->strength_lo || !r->strength_hi || j < 0 || j >= r->nq)
        return 0;
    for (k = 0; k < n && k < r->n; k++) {
        double p = musc_strength_pct(r, k, j);
        if (isnan(p))
            continue;
        m++;
        if (p > *peak)
            *peak = p;
    }
    return m;
}

static double trace_t1(const eva_result *r)
{
    double t1 = r->duration;
    if (r->n > 0 && r->t[r->n - 1] > t1)
        t1 = r->t[r->n - 1];
    return t1 > 0 ? t1 : 1;
}

int xtr_time_at(const xp_state *st, int x, double *t)
{
    const xp_rect *r = &st->lay.trace;
    const eva_result *res = xp_result(st);
    const xp_canvas *c = &st->trace.cv;
    int x0 = r->x + XP_LABEL_W;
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
        if (v > m && isfinite(v))
            m = v;
    }
    return m;
}

/* Title: joint, quantity, and the value under the cursor as room allows. */
static void trace_title(const xp_state *st, const eva_result *res, int ks)
{
    const xp_rect *r = &st->lay.trace;
    int j = trace_joint(st), q = st->trace.qty;
    char title[200], right[120];
    double v = qty_value(res, q, ks, j);
    snprintf(title, sizeof title, " %s %s %s%s", st->ses->res_task.joint[j].name, qty_name(q),
             qty_unit(q), st->base.have ? (st->utf8 ? "  ┄ baseline" : "  .. baseline") : "");
    if (fabs(v) < 1e-9 * (fabs(hi_all(res, q, j)) + 1e-300))
        v = 0;
    snprintf(right, sizeof right, "t=%.2f s  %s=%.4g", res->t[ks], qty_name(q), v);
    if (xt_width(right) + xt_width(title) + 2 > r->w)
        snprintf(right, sizeof right, "t=%.2f %.4g", res->t[ks], v);
    if (xt_width(right) + xt_width(title) + 2 > r->w)
        snprintf(right, sizeof right, "%.4g", v); /* the time is in the figure's title */
    xd_title_bar(r, st->focus == XP_PANE_TRACE, title, right);
}

/* The data range, widened to the limits that lie near it, padded. */
static void trace_scale_of(const xp_state *st, const eva_result *res, trace_scale *sc)
{
    int j = trace_joint(st), q = st->trace.qty, k;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    sc->has_lim = qty_limits(st, q, j, sc->lim);
    sc->lim_in[0] = sc->lim_in[1] = 1;
    for (k = 0; k < res->n; k++) {
        double v = qty_value(res, q, k, j);
        if (!isfinite(v))
            continue;
        if (v < lo)
            lo = v;
        if (v > hi)
            hi = v;
    }
    if (q == XQ_STRENGTH) { /* from 0 and always up to the 100 % line */
        lo = 0;
        hi = hi > 100.0 ? hi : 100.0;
    }
    /* a limit far outside the data (more than twice the data's span away)
     * would squash the trace flat: it is then marked off scale instead */
    if (sc->has_lim) {
        double span = hi - lo > 0 ? hi - lo : (fabs(hi) > 0 ? fabs(hi) * 0.2 : 1);
        int i;
        for (i = 0; i < 2; i++)
            sc->lim_in[i] = isfinite(sc->lim[i]) && sc->lim[i] >= lo - 2 * span && sc->lim[i] <= hi + 2 * span;
        if (sc->lim_in[0] && sc->lim[0] < lo)
            lo = sc->lim[0];
        if (sc->lim_in[1] && sc->lim[1] > hi)
            hi = sc->lim[1];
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
    sc->lo = lo;
    sc->hi = hi;
    sc->t1 = trace_t1(res);
}

static int tx(const xp_canvas *c, const trace_scale *sc, double t)
{
    return (int)lround(t / sc->t1 * (c->dw - 1));
}

static int vy(const xp_canvas *c, const trace_scale *sc, double v)
{
    return (int)lround((sc->hi - v) / (sc->hi - sc->lo) * (c->dh - 1));
}

/* The pinned baseline's curve of the same joint (matched by name) and
 * quantity, dim, beneath the data; on the current run's scales. */
static void trace_baseline(xp_state *st, const trace_scale *sc)
{
    const xp_baseline *b = &st->base;
    xp_canvas *c = &st->trace.cv;
    int bj = xb_joint(b, st->ses->res_task.joint[trace_joint(st)].name), k, px = 0, py = 0;
    if (bj < 0 || bj >= b->nq || st->trace.qty == XQ_STRENGTH) /* no muscle pinned */
        return;
    for (k = 0; k < b->n; k++) {
        size_t i = (size_t)k * (size_t)b->nq + (size_t)bj;
        double v = st->trace.qty == XQ_TORQUE  ? b->tau[i]
                   : st->trace.qty == XQ_ANGLE ? b->q[i] * TXT_RAD2DEG
                   : st->trace.qty == XQ_VELOCITY ? b->qd[i] * TXT_RAD2DEG
                                                  : b->qdd[i] * TXT_RAD2DEG;
        int x = tx(c, sc, b->t[k]), y = vy(c, sc, v);
        if (b->t[k] > sc->t1)
            break;
        if (k > 0)
            xc_line(c, px, py, x, y, XR_DIM);
        px = x;
        py = y;
    }
}

/* Where the path's segments join (the result's scenario; none for a
 * circle): a dotted vertical line each, beneath the data. */
static void trace_joins(xp_state *st, const trace_scale *sc)
{
    xp_canvas *c = &st->trace.cv;
    double t[EVA_MAX_SEGMENTS];
    int n = xsg_join_times(&st->ses->res_scn, t, EVA_MAX_SEGMENTS), i, y;
    for (i = 0; i < n; i++)
        if (t[i] <= sc->t1)
            for (y = 0; y < c->dh; y += 3)
                xc_dot(c, tx(c, sc, t[i]), y, XR_DIM);
}

/* Zero line, limit lines, segment joins and the data, red where beyond a
 * limit. */
static void trace_plot(xp_state *st, const eva_result *res, const trace_scale *sc)
{
    xp_canvas *c = &st->trace.cv;
    int j = trace_joint(st), q = st->trace.qty, k, i, px = 0, py = 0, pout = 0, havep = 0;
    xc_clear(c);
    if (sc->lo < 0 && sc->hi > 0)
        for (k = 0; k < c->dw; k += 4)
            xc_dot(c, k, vy(c, sc, 0.0), XR_DIM);
    for (i = 0; sc->has_lim && i < 2; i++)
        if (sc->lim_in[i]) {
            int y = vy(c, sc, sc->lim[i]);
            xc_line(c, 0, y, c->dw - 1, y, XR_LIMIT);
        }
    trace_joins(st, sc);
    trace_baseline(st, sc);
    for (k = 0; k < res->n; k++) {
        double v = qty_value(res, q, k, j);
        int x, y, out;
        if (isnan(v)) { /* no strength data at this sample: a gap */
            havep = 0;
            continue;
        }
        if (isinf(v))
            v = sc->hi; /* zero strength against a load: pinned to the top */
        x = tx(c, sc, res->t[k]);
        y = vy(c, sc, v);
        out = sc->has_lim && (v < sc->lim[0] || v > sc->lim[1]);
        if (!havep)
            xc_dot(c, x, y, out ? XR_EXCEEDED : XR_DATA);
        else
            xc_line(c, px, py, x, y, (out || pout) ? XR_EXCEEDED : XR_DATA);
        px = x;
        py = y;
        pout = out;
        havep = 1;
    }
}

/* The cursor column: reversed over the data, a bar elsewhere. */
static void trace_cursor(const xp_state *st, const eva_result *res, const trace_scale *sc,
                         int ks)
{
    const xp_rect *r = &st->lay.trace;
    const xp_canvas *c = &st->trace.cv;
    int cx = r->x + XP_LABEL_W + tx(c, sc, res->t[ks]) / c->sx, row;
    for (row = 0; row < c->ch; row++) {
        size_t i = (size_t)row * (size_t)c->cw + (size_t)(cx - r->x - XP_LABEL_W);
        if (c->bits[i])
            mvchgat(r->y + 1 + row, cx, 1, A_REVERSE, 0, NULL);
        else
            xt_put(r->y + 1 + row, cx, 1, XR_CURSOR, st->utf8 ? "│" : "|");
    }
}

/* 1 when row is within a row of one already labelled. */
static int clashes(const int *used, int n, int row)
{
    int u;
    for (u = 0; u < n; u++)
        if (abs(used[u] - row) < 1)
            return 1;
    return 0;
}

/* y labels: top, bottom, the limits (arrows when off scale), zero. */
static void trace_labels(const xp_state *st, const trace_scale *sc)
{
    const xp_rect *r = &st->lay.trace;
    const xp_canvas *c = &st->trace.cv;
    char lab[32];
    int rows_used[3] = { -1, -1, -1 }, n = 0, i;
    snprintf(lab, sizeof lab, "%6.4g", sc->hi);
    xt_put(r->y + 1, r->x, XP_LABEL_W - 1, XR_DIM, lab);
    snprintf(lab, sizeof lab, "%6.4g", sc->lo);
    xt_put(r->y + c->ch, r->x, XP_LABEL_W - 1, XR_DIM, lab);
    rows_used[n++] = 0;
    rows_used[n++] = c->ch - 1;
    for (i = 0; sc->has_lim && i < 2; i++) {
        int row;
        if (isinf(sc->lim[i]))
            continue; /* a one-sided limit (strength %) */
        if (!sc->lim_in[i]) {
            /* off scale: an arrow and the value next to the edge */
            row = i == 1 ? 1 : c->ch - 2;
            if (c->ch < 5)
                continue;
            snprintf(lab, sizeof lab, "%s%.4g",
                     i == 1 ? (st->utf8 ? "↑" : "^") : (st->utf8 ? "↓" : "v"), sc->lim[i]);
            xt_put(r->y + 1 + row, r->x, XP_LABEL_W - 1, XR_LIMIT, lab);
            rows_used[n < 3 ? n++ : 2] = row;
            continue;
        }
        row = vy(c, sc, sc->lim[i]) / c->sy;
        if (clashes(rows_used, n, row))
            continue;
        snprintf(lab, sizeof lab, "%6.4g", sc->lim[i]);
        xt_put(r->y + 1 + row, r->x, XP_LABEL_W - 1, XR_LIMIT, lab);
        if (n < 3)
            rows_used[n++] = row;
    }
    if (sc->lo < 0 && sc->hi > 0) {
        int row = vy(c, sc, 0.0) / c->sy;
        if (!clashes(rows_used, n, row))
            xt_put(r->y + 1 + row, r->x, XP_LABEL_W - 1, XR_DIM, "     0");
    }
}

/* Time axis: 0, the middle, the end, a tick at each join of two segments
 * (the labels win where they meet), and an x where the run failed. */
static void trace_time_axis(const xp_state *st, const eva_result *res, const trace_scale *sc)
{
    const xp_rect *r = &st->lay.trace;
    const xp_canvas *c = &st->trace.cv;
    int y = r->y + 1 + c->ch, x0 = r->x + XP_LABEL_W;
    char lab[32];
    double tj[EVA_MAX_SEGMENTS];
    int nj = xsg_join_times(&st->ses->res_scn, tj, EVA_MAX_SEGMENTS), i;
    for (i = 0; i < nj; i++) /* a tick under each join of two segments */
        if (tj[i] <= sc->t1)
            xt_put(y, x0 + tx(c, sc, tj[i]) / c->sx, 1, XR_WARN, st->utf8 ? "┴" : "^");
    xt_put(y, x0, 2, XR_DIM, "0");
    snprintf(lab, sizeof lab, "%.3g s", sc->t1);
    xt_put(y, x0 + c->cw - xt_width(lab), -1, XR_DIM, lab);
    snprintf(lab, sizeof lab, "%.3g", sc->t1 / 2);
    if (c->cw > 20)
        xt_put(y, x0 + c->cw / 2 - xt_width(lab) / 2, -1, XR_DIM, lab);
    if (res->failed) {
        int fx = x0 + tx(c, sc, res->fail_t) / c->sx;
        if (fx < x0 + c->cw)
            xt_put(y, fx, 1, XR_EXCEEDED, "x");
    }
}

void xtr_draw(xp_state *st)
{
    const xp_rect *r = &st->lay.trace;
    const eva_result *res = xp_result(st);
    const xp_canvas *c = &st->trace.cv;
    trace_scale sc;
    double peak;
    int ks;
    xd_clear_rect(r);
    if (!res || res->n <= 0 || trace_joint(st) < 0 || trace_joint(st) >= res->nq || c->cw < 2 ||
        c->ch < 2) {
        xd_title_bar(r, st->focus == XP_PANE_TRACE, " Trace", NULL);
        xt_put(r->y + 2, r->x + 2, r->w - 4, XR_DIM,
               res ? "no samples for this joint" : "no result yet");
        return;
    }
    ks = xp_cursor_sample(st);
    if (st->trace.qty == XQ_STRENGTH &&
        !xtr_strength_samples(res, trace_joint(st), res->n, &peak)) {
        trace_title(st, res, ks);
        xt_put(r->y + 2, r->x + 2, r->w - 4, XR_DIM, "no strength data for this joint");
        return;
    }
    trace_title(st, res, ks);
    trace_scale_of(st, res, &sc);
    trace_plot(st, res, &sc);
    xc_blit(c, r->y + 1, r->x + XP_LABEL_W);
    trace_cursor(st, res, &sc, ks);
    trace_labels(st, &sc);
    trace_time_axis(st, res, &sc);
}

/* explorer_spark.c — the limit table's sparklines: one joint's quantity
 * over the run in a few cells (block characters on UTF-8 terminals, ASCII
 * otherwise), so every joint's course shows at once. xsp_sample is pure
 * (tests/test_explorer_spark.c); xsp_cell turns it into the cell text. */
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int xsp_sample(const double *v, size_t stride, int n, int cells, int absval, double lo, double hi,
               int levels, int *out)
{
    int k;
    if (n <= 0 || cells <= 0 || levels < 2)
        return 0;
    for (k = 0; k < cells; k++) {
        /* bucket k: samples [a, b); fewer samples than cells repeat one */
        int a = (int)((long)k * n / cells), b = (int)((long)(k + 1) * n / cells);
        double m = -HUGE_VAL, f;
        if (b <= a)
            b = a + 1;
        for (int i = a; i < b && i < n; i++) {
            double x = v[(size_t)i * stride];
            if (absval)
                x = fabs(x);
            if (x > m)
                m = x; /* the bucket's largest: a peak is never averaged away */
        }
        f = hi > lo ? (m - lo) / (hi - lo) : 0.0;
        f = f < 0 ? 0 : f > 1 ? 1 : f;
        out[k] = (int)lround(f * (levels - 1));
    }
    return cells;
}

void xsp_cell(const xp_state *st, int j, char *buf, size_t n)
{
    static const char *const blocks[8] = { "\xe2\x96\x81", "\xe2\x96\x82", "\xe2\x96\x83",
                                           "\xe2\x96\x84", "\xe2\x96\x85", "\xe2\x96\x86",
                                           "\xe2\x96\x87", "\xe2\x96\x88" };
    static const char ascii[] = "_.-=^";
    const eva_session *s = st->ses;
    const eva_result *r = &s->res;
    int cells = st->lay.spark_w - 1, q = st->trace.qty == XQ_STRENGTH ? XQ_TORQUE : st->trace.qty, lv[32], ns, k;
    const double *v;
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    size_t used = 0;
    buf[0] = '\0';
    if (!s->have_result || j < 0 || j >= r->nq || cells <= 0 || n < 2)
        return;
    if (cells > (int)(sizeof lv / sizeof lv[0]))
        cells = (int)(sizeof lv / sizeof lv[0]);
    ns = s->sum.samples > 0 && s->sum.samples < r->n ? s->sum.samples : r->n; /* before a failure */
    v = q == XQ_TORQUE ? r->tau : q == XQ_ANGLE ? r->q : q == XQ_VELOCITY ? r->qd : r->qdd;
    for (k = 0; k < ns; k++) {
        double x = v[(size_t)k * (size_t)r->nq + (size_t)j];
        x = q == XQ_TORQUE ? fabs(x) : x;
        lo = x < lo ? x : lo;
        hi = x > hi ? x : hi;
    }
    if (q == XQ_TORQUE) { /* torque: size from zero, to the strength limit when there is one */
        double tl[2];
        lo = 0;
        if (j < s->res_task.nq && task_torque_limits_side(&s->res_task, &s->res_task.joint[j], tl))
            hi = fmax(hi, fmax(fabs(tl[0]), fabs(tl[1])));
    }
    /* levels are scale-free: lo and hi are in the series' own units (rad or N*m) */
    xsp_sample(v + j, (size_t)r->nq, ns, cells, q == XQ_TORQUE, lo, hi,
               st->utf8 ? 8 : (int)strlen(ascii), lv);
    buf[used++] = ' ';
    for (k = 0; k < cells && used + 4 < n; k++) {
        const char *g = st->utf8 ? blocks[lv[k]] : (const char[2]){ ascii[lv[k]], 0 };
        memcpy(buf + used, g, strlen(g));
        used += strlen(g);
    }
    buf[used] = '\0';
}

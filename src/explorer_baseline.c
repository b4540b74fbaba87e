/* explorer_baseline.c — a pinned baseline run (`b`): a copy of the shown
 * result's time series and summary, the joint names and the parameter
 * values it was run with, held in the explorer's own state (the session,
 * which alone writes run data, never sees it). Re-runs leave it alone; the
 * trace overlays it, the limit table shows differences against it, and the
 * header names the parameter that differs. The pure parts (differences,
 * joint matching, the description) need no terminal. */
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void xb_clear(xp_baseline *b)
{
    free(b->t);
    free(b->q);
    free(b->qd);
    free(b->qdd);
    free(b->tau);
    memset(b, 0, sizeof *b);
}

static double *dup_series(const double *v, size_t n)
{
    double *c = malloc(n ? n * sizeof *c : 1);
    if (c && n)
        memcpy(c, v, n * sizeof *c);
    return c;
}

int xb_pin(xp_baseline *b, const xp_state *st)
{
    const eva_session *s = st->ses;
    const eva_result *r = &s->res;
    size_t nn = (size_t)r->n * (size_t)r->nq;
    int i;
    xb_clear(b);
    if (!s->have_result || r->n <= 0)
        return -1;
    b->n = r->n;
    b->nq = r->nq;
    b->t = dup_series(r->t, (size_t)r->n);
    b->q = dup_series(r->q, nn);
    b->qd = dup_series(r->qd, nn);
    b->qdd = dup_series(r->qdd, nn);
    b->tau = dup_series(r->tau, nn);
    if (!b->t || !b->q || !b->qd || !b->qdd || !b->tau) {
        xb_clear(b);
        return -1;
    }
    b->sum = s->sum;
    b->njoint = s->res_task.nq < XB_MAX_JOINTS ? s->res_task.nq : XB_MAX_JOINTS;
    for (i = 0; i < b->njoint; i++) /* by the result's coordinate, as b->sum */
        snprintf(b->name[i], sizeof b->name[i], "%s", s->res_task.joint[i].name);
    /* the values of every parameter row, to say later which one changed */
    for (i = 0; i < xpp_count() && b->nkeys < XB_MAX_KEYS; i++) {
        const xp_param *p = xpp_row(i);
        if (!p->k)
            continue;
        xpp_key(st, i, b->key[b->nkeys], sizeof b->key[0]);
        if (scn_get_or_default(&s->res_scn, b->key[b->nkeys], b->val[b->nkeys],
                               sizeof b->val[0]) == 0)
            b->nkeys++;
    }
    b->have = 1;
    return 0;
}

int xb_joint(const xp_baseline *b, const char *name)
{
    for (int i = 0; b->have && i < b->njoint; i++)
        if (strcmp(b->name[i], name) == 0)
            return i;
    return -1;
}

double xb_peak_torque(const eva_joint_summary *js)
{
    return fmax(fabs(js->torque.min), fabs(js->torque.max));
}

void xb_delta(const eva_joint_summary *base, const eva_joint_summary *cur, xb_diff *d)
{
    d->peak_torque = xb_peak_torque(cur) - xb_peak_torque(base);
    d->angle_min = cur->angle.min - base->angle.min;
    d->angle_max = cur->angle.max - base->angle.max;
    /* the angle that moved most, with its sign: the change a reader looks for */
    d->angle = fabs(d->angle_max) >= fabs(d->angle_min) ? d->angle_max : d->angle_min;
    d->angle_margin = (isnan(cur->angle_margin) || isnan(base->angle_margin))
                          ? NAN : cur->angle_margin - base->angle_margin;
}

int xb_describe(const xp_baseline *b, const eva_scenario *now, char *buf, size_t n)
{
    int i, ndiff = 0, first = -1;
    char cur[sizeof b->val[0]], first_now[sizeof b->val[0]] = "";
    for (i = 0; i < b->nkeys; i++) {
        if (scn_get_or_default(now, b->key[i], cur, sizeof cur) != 0 || strcmp(cur, b->val[i]) == 0)
            continue;
        if (first < 0) {
            first = i;
            snprintf(first_now, sizeof first_now, "%s", cur);
        }
        ndiff++;
    }
    if (first < 0) {
        snprintf(buf, n, "base: same parameters");
    } else { /* the key's last part is enough on a header line: "radius" */
        const char *dot = strrchr(b->key[first], '.');
        snprintf(buf, n, "base: %s=%s, now %s%s", dot ? dot + 1 : b->key[first], b->val[first],
                 first_now, ndiff > 1 ? " +more" : "");
    }
    return ndiff;
}

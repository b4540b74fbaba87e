/* explorer_params.c — the editable parameter rows of the explorer: what
 * each row shows, which scenario key it edits, and how +/- nudge it. */
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const xp_param rows[] = {
    { "trajectory", NULL, XPK_HEADING, 0, 0, 0, 0, "" },
    { "radius", "trajectory.radius", XPK_NUM, 0, 0, 0.005, 0.05, "m" },
    { "period", "trajectory.period", XPK_NUM, 0, 0, 0.5, 5, "s" },
    { "revolutions", "trajectory.revolutions", XPK_NUM, 0, 0, 0.25, 1, "" },
    { "direction", "trajectory.direction", XPK_DIR, 0, 0, 0, 0, "" },
    { "centre angle", "trajectory.center_angle", XPK_NUM, 0, 0, 5, 45, "deg" },
    { "ramp", "trajectory.ramp", XPK_NUM, 0, 0, 0.5, 5, "s" },
    { "output step", "output.step", XPK_STEP, 0, 0, 1, 3, "s" },
    { "joint", NULL, XPK_JOINT, 1, 0, 1, 1, "" },
    { "start", "start", XPK_NUM, 1, 0, 1, 10, "deg" },
    { "mode", "mode", XPK_MODE, 1, 0, 0, 0, "" },
    { "stiffness", "stiffness", XPK_NUM, 1, 0, 10, 100, "Nm/rad" },
    { "damping", "damping", XPK_NUM, 1, 0, 5, 50, "Nms/rad" },
    { "rest", "rest", XPK_NUM, 1, 0, 1, 10, "deg" },
    { "angle min", "angle_limits", XPK_LIMIT, 1, 0, 1, 10, "deg" },
    { "angle max", "angle_limits", XPK_LIMIT, 1, 1, 1, 10, "deg" },
    { "torque min", "torque_limits", XPK_LIMIT, 1, 0, 1, 10, "Nm" },
    { "torque max", "torque_limits", XPK_LIMIT, 1, 1, 1, 10, "Nm" },
};

#define NROWS ((int)(sizeof rows / sizeof rows[0]))

/* 1-2-5 series for the output step. */
static const double steps[] = { 0.0001, 0.0002, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.02,
                                0.05,   0.1,    0.2,    0.5,   1,     2,     5 };
#define NSTEPS ((int)(sizeof steps / sizeof steps[0]))

int xpp_count(void)
{
    return NROWS;
}

const xp_param *xpp_row(int i)
{
    return i >= 0 && i < NROWS ? &rows[i] : NULL;
}

int xpp_selectable(int i)
{
    return i >= 0 && i < NROWS && rows[i].kind != XPK_HEADING;
}

int xpp_joint_row(void)
{
    int i;
    for (i = 0; i < NROWS; i++)
        if (rows[i].kind == XPK_JOINT)
            return i;
    return 0;
}

static const eva_joint_cfg *sel_joint(const xp_state *st)
{
    const eva_scenario *s = &st->ses->scn;
    if (st->joint < 0 || st->joint >= s->njoint)
        return NULL;
    return &s->joint[st->joint];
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
    const eva_joint_cfg *j = sel_joint(st);
    if (!p || !p->key) {
        snprintf(buf, n, "%s", "");
        return;
    }
    if (p->per_joint)
        snprintf(buf, n, "joint.%s.%s", j ? j->name : "?", p->key);
    else
        snprintf(buf, n, "%s", p->key);
}

/* Current numeric value of a NUM/STEP/LIMIT row; 0 when there is none. */
static int row_number(const xp_state *st, int i, double *v)
{
    const xp_param *p = &rows[i];
    const eva_scenario *s = &st->ses->scn;
    const eva_joint_cfg *j = sel_joint(st);
    if (p->per_joint && !j)
        return 0;
    if (p->kind == XPK_LIMIT) {
        int angle = strcmp(p->key, "angle_limits") == 0;
        if (angle ? !j->has_angle_limits : !j->has_torque_limits)
            return 0;
        *v = angle ? j->angle_limits[p->side] : j->torque_limits[p->side];
        return 1;
    }
    if (!p->per_joint) {
        if (strcmp(p->key, "trajectory.radius") == 0) *v = s->traj.radius;
        else if (strcmp(p->key, "trajectory.period") == 0) *v = s->traj.period;
        else if (strcmp(p->key, "trajectory.revolutions") == 0) *v = s->traj.revolutions;
        else if (strcmp(p->key, "trajectory.center_angle") == 0) *v = s->traj.center_angle;
        else if (strcmp(p->key, "trajectory.ramp") == 0) *v = s->traj.ramp;
        else if (strcmp(p->key, "output.step") == 0) *v = s->step;
        else return 0;
        return 1;
    }
    if (strcmp(p->key, "start") == 0) *v = j->start;
    else if (strcmp(p->key, "stiffness") == 0) *v = j->stiffness;
    else if (strcmp(p->key, "damping") == 0) *v = j->damping;
    else if (strcmp(p->key, "rest") == 0) *v = j->has_rest ? j->rest : j->start;
    else return 0;
    return 1;
}

void xpp_value(const xp_state *st, int i, char *buf, size_t n, int *dim)
{
    const xp_param *p = xpp_row(i);
    const eva_scenario *s = &st->ses->scn;
    const eva_joint_cfg *j = sel_joint(st);
    double v;
    *dim = 0;
    buf[0] = '\0';
    if (!p)
        return;
    switch (p->kind) {
    case XPK_HEADING:
        return;
    case XPK_DIR:
        snprintf(buf, n, "%s", scn_direction_name(s->traj.direction));
        return;
    case XPK_JOINT:
        if (j)
            snprintf(buf, n, "%s %d/%d", j->name, st->joint + 1, s->njoint);
        return;
    case XPK_MODE:
        if (j)
            snprintf(buf, n, "%s", scn_mode_name(j->mode));
        return;
    default:
        break;
    }
    if (p->per_joint && j && j->mode != EVA_MODE_COMPLIANT &&
        (strcmp(p->key, "stiffness") == 0 || strcmp(p->key, "damping") == 0 ||
         strcmp(p->key, "rest") == 0))
        *dim = 1;
    if (!row_number(st, i, &v)) {
        snprintf(buf, n, "%s", "none");
        *dim = 1;
        return;
    }
    fmt_num(v, buf, n);
    if (p->per_joint && j && strcmp(p->key, "rest") == 0 && !j->has_rest)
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
    if (p->kind == XPK_DIR || p->kind == XPK_MODE) {
        xpp_value(st, i, buf, n, &dim);
        return;
    }
    if (p->kind == XPK_JOINT) {
        const eva_joint_cfg *j = sel_joint(st);
        if (j)
            snprintf(buf, n, "%s", j->name);
    }
}

/* Select a joint by name or 1-based number. */
static int pick_joint(xp_state *st, const char *text)
{
    const eva_scenario *s = &st->ses->scn;
    char *end;
    long k = strtol(text, &end, 10);
    int i;
    if (end != text && *end == '\0' && k >= 1 && k <= s->njoint) {
        st->joint = (int)k - 1;
        return XD_ALL;
    }
    for (i = 0; i < s->njoint; i++)
        if (strcmp(s->joint[i].name, text) == 0) {
            st->joint = i;
            return XD_ALL;
        }
    xp_msg(st, XR_ERROR, "no joint '%s'", text);
    return XD_STATUS;
}

int xpp_apply_text(xp_state *st, int i, const char *text)
{
    const xp_param *p = xpp_row(i);
    const eva_joint_cfg *j = sel_joint(st);
    char key[EVA_NAME_MAX + 40], val[160];
    if (!p || p->kind == XPK_HEADING)
        return 0;
    if (p->kind == XPK_JOINT)
        return pick_joint(st, text);
    xpp_key(st, i, key, sizeof key);
    if (p->kind == XPK_LIMIT && j) {
        int angle = strcmp(p->key, "angle_limits") == 0;
        int has = angle ? j->has_angle_limits : j->has_torque_limits;
        const double *lim = angle ? j->angle_limits : j->torque_limits;
        char *end;
        double x;
        if (!*text)
            return xp_apply_set(st, key, "");
        x = strtod(text, &end);
        if (end == text || *end) {
            /* let the scenario's own check word the error */
            return xp_apply_set(st, key, text);
        }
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

int xpp_nudge(xp_state *st, int i, int dir, int big)
{
    const xp_param *p = xpp_row(i);
    const eva_scenario *s = &st->ses->scn;
    const eva_joint_cfg *j = sel_joint(st);
    char key[EVA_NAME_MAX + 40], val[64];
    double v;
    if (!p)
        return 0;
    xpp_key(st, i, key, sizeof key);
    switch (p->kind) {
    case XPK_HEADING:
        return 0;
    case XPK_JOINT:
        if (s->njoint > 0)
            st->joint = (st->joint + dir + s->njoint) % s->njoint;
        return XD_ALL;
    case XPK_DIR:
        return xp_apply_set(st, key, s->traj.direction == EVA_DIR_CCW ? "cw" : "ccw");
    case XPK_MODE:
        if (!j)
            return 0;
        return xp_apply_set(st, key, scn_mode_name((eva_mode)(((int)j->mode + dir + 3) % 3)));
    case XPK_STEP: {
        double next;
        if (xpp_step_series(s->step, dir, big ? 3 : 1, &next) != 0) {
            xp_msg(st, XR_WARN, "output step stays %g s (the nudge range is %g to %g s; "
                                "Enter to type any value)", s->step, steps[0], steps[NSTEPS - 1]);
            return XD_STATUS;
        }
        snprintf(val, sizeof val, "%g", next);
        return xp_apply_set(st, key, val);
    }
    case XPK_LIMIT:
        if (!row_number(st, i, &v)) {
            xp_msg(st, XR_WARN, "%s has no limit data; press Enter to type one", key);
            return XD_STATUS;
        }
        v += dir * (big ? p->large : p->small);
        {
            char text[64];
            snprintf(text, sizeof text, "%.10g", v);
            return xpp_apply_text(st, i, text);
        }
    case XPK_NUM:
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

/* explorer_figure.c — the stick figure pane: the model's posture at the
 * cursor time (forward kinematics of the result's model), the whole
 * prescribed hand path (the circle, or the segments with a mark at each
 * join of two; the one the segment list has selected brighter), the foot
 * restraint, the payload, and joints drawn red while beyond a limit. Scene
 * bounds and the path are computed once per result. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"
#include "crew.h"
#include "kinematics.h"

#include <curses.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* The prescribed path of the result's scenario (its circle or its
 * segments) from the run's start pose, over its whole planned time: a run
 * that stopped early still shows where the hand was to go. */
static void figure_plan(xp_state *st)
{
    const eva_session *s = st->ses;
    const eva_result *r = &s->res;
    const eva_task *t = &s->res_task; /* what the result ran */
    traj_motion *tm = &st->fig.plan;
    st->fig.have_plan = 0;
    if (r->n > 0) {
        const double start[3] = { r->target[0], r->target[1], r->target[2] };
        tm->is_path = t->is_path;
        st->fig.have_plan = t->is_path ? path_init(&tm->path, t->seg, t->nseg, start) == 0
                                       : traj_init(&tm->circle, &t->circle, start) == 0;
    }
}

/* Point k of n along the plan (the segments' share by their durations),
 * its x, y in m. */
static void plan_point(const traj_motion *tm, int k, int n, double p[3])
{
    double T = traj_motion_duration(tm);
    traj_motion_eval(tm, T * k / n, p, NULL, NULL);
}

#define PLAN_POINTS 720 /* points the figure draws the planned path through */

/* Scene bounds over the whole run and the planned path, once per result. */
static void figure_bounds(xp_state *st)
{
    const eva_session *s = st->ses;
    const eva_result *r = &s->res;
    const eva_model *m = &s->res_model;
    double P[EVA_MAX_BODIES][2], C[EVA_MAX_BODIES][2];
    int k, b, every;
    if (st->fig.serial == s->res_serial)
        return;
    st->fig.serial = s->res_serial;
    st->fig.lo[0] = st->fig.lo[1] = HUGE_VAL;
    st->fig.hi[0] = st->fig.hi[1] = -HUGE_VAL;
    figure_plan(st);
    for (k = 0; st->fig.have_plan && k <= PLAN_POINTS; k += 4) {
        double p[3];
        plan_point(&st->fig.plan, k, PLAN_POINTS, p);
        grow(st->fig.lo, st->fig.hi, p);
    }
    every = r->n > 400 ? r->n / 400 : 1;
    for (k = 0; k < r->n; k += every) {
        fk(m, &r->q[(size_t)k * (size_t)r->nq], P, C);
        for (b = 0; b < m->nbody; b++) {
            grow(st->fig.lo, st->fig.hi, P[b]);
            grow(st->fig.lo, st->fig.hi, C[b]);
        }
        grow(st->fig.lo, st->fig.hi, &r->target[(size_t)k * 3]);
    }
    /* room for the foot restraint drawn under each ground joint */
    for (b = 0; b < m->nbody; b++)
        if (m->body[b].parent < 0) {
            double g[2];
            g[0] = m->body[b].itj[0];
            g[1] = m->body[b].itj[1] - 0.06;
            grow(st->fig.lo, st->fig.hi, g);
        }
}

/* Metres to canvas dots: the scene centred, one scale for both axes. */
typedef struct {
    double cx, cy;                   /* m, scene centre */
    double kx, ky;                   /* dots per metre, x and y */
    double dw2, dh2;                 /* dots, canvas centre */
} fig_proj;

static int fx(const fig_proj *pj, double x)
{
    return (int)lround(pj->dw2 + (x - pj->cx) * pj->kx);
}

static int fy(const fig_proj *pj, double y)
{
    return (int)lround(pj->dh2 - (y - pj->cy) * pj->ky);
}

static void fig_line(xp_canvas *c, const fig_proj *pj, const double a[2], const double b[2],
                     int role)
{
    xc_line(c, fx(pj, a[0]), fy(pj, a[1]), fx(pj, b[0]), fy(pj, b[1]), role);
}

/* The projection that fits the run's scene bounds into the canvas. */
static void fig_projection(const xp_state *st, const xp_canvas *c, fig_proj *pj)
{
    double w = st->fig.hi[0] - st->fig.lo[0], h = st->fig.hi[1] - st->fig.lo[1], kk;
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
    pj->kx = kk * c->sx;
    pj->ky = kk * c->sy / 2.0;
    pj->cx = (st->fig.lo[0] + st->fig.hi[0]) / 2;
    pj->cy = (st->fig.lo[1] + st->fig.hi[1]) / 2;
    pj->dw2 = c->dw / 2.0;
    pj->dh2 = c->dh / 2.0;
}

/* The payload: the heaviest body (index, -1 for none). */
static int heaviest(const eva_model *m)
{
    int b, heavy = -1;
    for (b = 0; b < m->nbody; b++)
        if (heavy < 0 || m->body[b].mass > m->body[heavy].mass)
            heavy = b;
    return heavy;
}

/* Foot restraint under each ground joint, then the segments: joint point
 * -> c.m. -> children's joint points; leaves carry on past their c.m. */
static void fig_body(xp_canvas *c, const fig_proj *pj, const eva_model *m,
                     double P[][2], double C[][2], int heavy)
{
    int has_child[EVA_MAX_BODIES], b, k;
    for (b = 0; b < m->nbody; b++)
        has_child[b] = 0;
    for (b = 0; b < m->nbody; b++)
        if (m->body[b].parent >= 0)
            has_child[m->body[b].parent] = 1;
    for (b = 0; b < m->nbody; b++)
        if (m->body[b].parent < 0) {
            int gx = fx(pj, P[b][0]), gy = fy(pj, P[b][1]) + 1, half = (int)lround(0.12 * pj->kx);
            xc_line(c, gx - half, gy, gx + half, gy, XR_DIM);
            xc_line(c, gx - half, gy + 1, gx + half, gy + 1, XR_DIM);
        }
    for (b = 0; b < m->nbody; b++) {
        const eva_body *bd = &m->body[b];
        /* the payload's lever arm: thin */
        int role = b == heavy && bd->mass > 0.5 * m->total_mass ? XR_DIM : XR_FIGURE;
        fig_line(c, pj, P[b], C[b], role);
        for (k = 0; k < m->nbody; k++)
            if (m->body[k].parent == b)
                fig_line(c, pj, C[b], P[k], XR_FIGURE);
        if (!has_child[b] && b != heavy) {
            double e[2] = { 2 * C[b][0] - P[b][0], 2 * C[b][1] - P[b][1] };
            fig_line(c, pj, C[b], e, XR_FIGURE);
        }
    }
}

/* 1 when joint q of the result is beyond a limit at sample ks. */
static int beyond_limit(const eva_session *s, const eva_result *res, int ks, int q)
{
    const eva_task_joint *jc = &s->res_task.joint[q];
    double a = res->q[(size_t)ks * (size_t)res->nq + (size_t)q]; /* rad, as the task's limits */
    double t = res->tau[(size_t)ks * (size_t)res->nq + (size_t)q] / s->res_task.torque_scale;
    return (jc->has_angle_limits && (a < jc->angle_limits[0] || a > jc->angle_limits[1])) ||
           (jc->has_torque_limits && (t < jc->torque_limits[0] || t > jc->torque_limits[1]));
}

/* Pin joints as 2x2 dots, red when beyond a limit at this instant. */
static void fig_joints(xp_canvas *c, const fig_proj *pj, const eva_session *s,
                       const eva_result *res, int ks, double P[][2])
{
    const eva_model *m = &s->res_model;
    int b;
    for (b = 0; b < m->nbody; b++) {
        const eva_body *bd = &m->body[b];
        int role = XR_JOINT, x, y;
        if (bd->joint != EVA_JOINT_PIN || bd->q < 0)
            continue;
        if (bd->q < s->res_task.nq && beyond_limit(s, res, ks, bd->q))
            role = XR_EXCEEDED;
        x = fx(pj, P[b][0]);
        y = fy(pj, P[b][1]);
        xc_dot(c, x, y, role);
        if (c->sx == 2) {
            xc_dot(c, x + 1, y, role);
            xc_dot(c, x, y + 1, role);
            xc_dot(c, x + 1, y + 1, role);
        }
    }
}

/* The payload: a disc at its c.m. */
static void fig_payload(xp_canvas *c, const fig_proj *pj, const double C[2])
{
    int x = fx(pj, C[0]), y = fy(pj, C[1]), rr = c->sx == 2 ? 3 : 0, dx, dy;
    for (dy = -rr; dy <= rr; dy++)
        for (dx = -rr; dx <= rr; dx++)
            if (dx * dx + dy * dy <= rr * rr + 1)
                xc_dot(c, x + dx, y + dy, XR_PAYLOAD);
}

/* A polygon of n body-frame points (m, about body b's c.m.) at positions kp. */
static void fig_body_poly(xp_canvas *c, const fig_proj *pj, const kin_pos *kp, int b,
                          const double (*v)[2], int n, int role)
{
    double a[2], e[2];
    int i;
    for (i = 0; i < n; i++) {
        const double *p0 = v[i], *p1 = v[(i + 1) % n];
        a[0] = kp->com[b][0] + kp->cs[b][0] * p0[0] - kp->cs[b][1] * p0[1];
        a[1] = kp->com[b][1] + kp->cs[b][1] * p0[0] + kp->cs[b][0] * p0[1];
        e[0] = kp->com[b][0] + kp->cs[b][0] * p1[0] - kp->cs[b][1] * p1[1];
        e[1] = kp->com[b][1] + kp->cs[b][1] * p1[0] + kp->cs[b][0] * p1[1];
        fig_line(c, pj, a, e, role);
    }
}

/* The head (a circle on the trunk, crew_head) and, when [payload] gives
 * its size, the payload's outline to scale. */
static void fig_head_and_payload(xp_canvas *c, const fig_proj *pj, const eva_model *m,
                                 const double *q, int heavy)
{
    double v[16][2], hc[2], hr;
    int tr = crew_head(m, hc, &hr), i;
    kin_pos kp;
    kin_positions(m, q, &kp);
    if (tr >= 0) {
        for (i = 0; i < 16; i++) {
            v[i][0] = hc[0] + hr * cos(2 * 3.14159265358979323846 * i / 16);
            v[i][1] = hc[1] + hr * sin(2 * 3.14159265358979323846 * i / 16);
        }
        fig_body_poly(c, pj, &kp, tr, (const double (*)[2])v, 16, XR_FIGURE);
    }
    if (heavy >= 0 && m->payload_size[0] > 0) {
        double hx = 0.5 * m->payload_size[0], hy = 0.5 * m->payload_size[1];
        double box[4][2] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
        fig_body_poly(c, pj, &kp, heavy, (const double (*)[2])box, 4, XR_PAYLOAD);
    }
}

/* A small cross at a join of two segments. */
static void fig_join_mark(xp_canvas *c, const fig_proj *pj, const double p[2])
{
    int x = fx(pj, p[0]), y = fy(pj, p[1]), a = c->sx == 2 ? 2 : 0;
    xc_line(c, x - a, y, x + a, y, XR_WARN);
    xc_line(c, x, y - a, x, y + a, XR_WARN);
}

/* The planned path as lines, each segment through points in proportion to
 * its duration (the one the segment list has selected brighter), and a
 * mark at every join; without a plan, the run's targets as dots. */
static void fig_path(xp_state *st, xp_canvas *c, const fig_proj *pj, const eva_result *res)
{
    const traj_motion *tm = &st->fig.plan;
    int sel = tm->is_path ? xsg_selected(st) : -1, k, i, every;
    double p[3], q[3];
    if (!st->fig.have_plan) {
        every = res->n > 2000 ? res->n / 2000 : 1;
        for (k = 0; k < res->n; k += every)
            xc_dot(c, fx(pj, res->target[(size_t)k * 3]),
                   fy(pj, res->target[(size_t)k * 3 + 1]), XR_PATH);
        return;
    }
    plan_point(tm, 0, PLAN_POINTS, p);
    for (k = 1; k <= PLAN_POINTS; k++) {
        double T = traj_motion_duration(tm), tk = T * (k - 0.5) / PLAN_POINTS;
        int role = sel >= 0 && path_segment_at(&tm->path, tk) == sel ? XR_KEY : XR_PATH;
        plan_point(tm, k, PLAN_POINTS, q);
        fig_line(c, pj, p, q, role);
        p[0] = q[0];
        p[1] = q[1];
    }
    for (i = 1; tm->is_path && i < tm->path.n; i++)
        fig_join_mark(c, pj, tm->path.p0[i]);
}

void xf_draw(xp_state *st)
{
    const xp_rect *r = &st->lay.figure;
    const eva_session *s = st->ses;
    const eva_result *res = xp_result(st);
    const eva_model *m = &s->res_model;
    xp_canvas *c = &st->fig.cv;
    double P[EVA_MAX_BODIES][2], C[EVA_MAX_BODIES][2];
    fig_proj pj;
    int ks, heavy;
    char right[60];
    xd_clear_rect(r);
    if (!res || res->n <= 0 || c->cw < 4 || c->ch < 4) {
        xd_title_bar(r, 0, " Figure", NULL);
        return;
    }
    /* title: playing mark, cursor time, speed */
    ks = xp_cursor_sample(st);
    snprintf(right, sizeof right, "%s t=%.2f s", st->play.playing ? (st->utf8 ? "▶" : ">") : "",
             res->t[ks]);
    if (st->play.speed != 1.0 && st->play.playing) {
        size_t l = strlen(right);
        snprintf(right + l, sizeof right - l, " %gx", st->play.speed);
    }
    xd_title_bar(r, 0, " Figure", right);
    /* scene: the hand path over the whole run, then the posture at ks */
    figure_bounds(st);
    fig_projection(st, c, &pj);
    xc_clear(c);
    fig_path(st, c, &pj, res);
    fk(m, &res->q[(size_t)ks * (size_t)res->nq], P, C);
    heavy = heaviest(m);
    fig_body(c, &pj, m, P, C, heavy);
    fig_joints(c, &pj, s, res, ks, P);
    fig_head_and_payload(c, &pj, m, &res->q[(size_t)ks * (size_t)res->nq], heavy);
    if (heavy >= 0)
        fig_payload(c, &pj, C[heavy]);
    xc_blit(c, r->y + 1, r->x);
}

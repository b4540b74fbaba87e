/* test_path.c — segment paths: minimum-jerk closed forms, derivatives
 * against finite differences, joins, the arc against the circle. */
#include "testutil.h"

#include "dynamics.h"
#include "kinematics.h"
#include "path.h"
#include "sdfile.h"
#include "sim.h"
#include "trajectory.h"

static path_segment seg(path_kind k, path_profile pr, double T)
{
    path_segment s;
    memset(&s, 0, sizeof s);
    s.kind = k;
    s.profile = pr;
    s.duration = T;
    return s;
}

/* A line of D = 1.3 m over T = 8 s: the closed forms of Flash & Hogan
 * (1985): peak speed 15/8 D/T at T/2; peak acceleration 10/sqrt(3) D/T^2
 * (5.774) at u = (3 -+ sqrt(3))/6 (0.2113, 0.7887); the speed is largest
 * there on a fine grid; rest at both ends. */
static void test_minjerk_closed_forms(void **state)
{
    path_segment s = seg(PATH_LINE, PATH_MINJERK, 8.0);
    path_plan p;
    const double start[3] = {0.2, -0.1, 0.4}, D = 1.3, T = 8.0;
    const double u1 = (3.0 - sqrt(3.0)) / 6.0, u2 = (3.0 + sqrt(3.0)) / 6.0;
    double x[3], v[3], a[3], vmax = 0.0, amax = 0.0, t;
    (void)state;
    s.to[0] = D * 0.6;
    s.to[1] = D * 0.8;
    assert_int_equal(path_init(&p, &s, 1, start), 0);
    assert_close(path_duration(&p), T, 0);
    path_eval(&p, T / 2, x, v, a);
    assert_close(hypot(v[0], v[1]), 1.875 * D / T, 1e-14);
    assert_close(hypot(a[0], a[1]), 0.0, 1e-14);
    assert_close(x[0], start[0] + 0.5 * s.to[0], 1e-14);
    path_eval(&p, u1 * T, NULL, v, a);
    assert_close(hypot(a[0], a[1]), 10.0 / sqrt(3.0) * D / (T * T), 1e-14);
    assert_close(hypot(a[0], a[1]), 5.774 * D / (T * T), 5e-4 * D / (T * T)); /* 4 digits */
    path_eval(&p, u2 * T, NULL, v, a);
    assert_close(hypot(a[0], a[1]), 10.0 / sqrt(3.0) * D / (T * T), 1e-14);
    assert_true(a[0] < 0.0); /* decelerating */
    for (t = 0.0; t <= T; t += T / 4000.0) {
        path_eval(&p, t, NULL, v, a);
        vmax = fmax(vmax, hypot(v[0], v[1]));
        amax = fmax(amax, hypot(a[0], a[1]));
    }
    assert_true(vmax <= 1.875 * D / T * (1 + 1e-14));
    assert_true(amax <= 10.0 / sqrt(3.0) * D / (T * T) * (1 + 1e-14));
    assert_true(amax >= 10.0 / sqrt(3.0) * D / (T * T) * (1 - 1e-5));
    path_eval(&p, 0.0, x, v, a);
    assert_close(x[0], start[0], 0);
    assert_close(hypot(v[0], v[1]) + hypot(a[0], a[1]), 0.0, 0);
    path_eval(&p, T, x, v, a);
    assert_close(x[0], start[0] + s.to[0], 1e-15);
    assert_close(x[1], start[1] + s.to[1], 1e-15);
    assert_close(x[2], start[2], 0);
    assert_close(hypot(v[0], v[1]) + hypot(a[0], a[1]), 0.0, 1e-15);
}

/* A mixed path; returns the number of segments in sg[]. */
static int mixed_path(path_segment *sg, path_profile pr)
{
    sg[0] = seg(PATH_LINE, pr, 3.0);
    sg[0].to[0] = 0.4;
    sg[0].to[1] = -0.1;
    sg[0].turn = 0.3;
    sg[1] = seg(PATH_HOLD, pr, 1.5);
    sg[2] = seg(PATH_ROTATE, pr, 2.0);
    sg[2].turn = -0.5;
    sg[3] = seg(PATH_ARC, pr, 4.0);
    sg[3].radius = 0.2;
    sg[3].center_angle = 2.0;
    sg[3].sweep = -4.0;
    sg[3].turn = 0.2;
    sg[4] = seg(PATH_LINE, pr, 2.5);
    sg[4].to[0] = -0.3;
    return 5;
}

/* Velocity and acceleration equal central differences of the position
 * (and of the velocity) inside every segment, for every profile. */
static void test_derivatives_fd(void **state)
{
    static const path_profile prs[] = {PATH_MINJERK, PATH_CONSTANT, PATH_SMOOTH};
    const double start[3] = {0.5, 1.0, -0.2}, h = 1e-5;
    path_segment sg[PATH_MAX_SEGMENTS];
    path_plan p;
    int k, i, c;
    (void)state;
    for (k = 0; k < 3; k++) {
        int n = mixed_path(sg, prs[k]);
        for (i = 0; i < n; i++)
            sg[i].ramp = 0.3 * sg[i].duration;
        assert_int_equal(path_init(&p, sg, n, start), 0);
        for (i = 0; i < n; i++) {
            double t;
            for (t = p.t0[i] + 0.013; t < p.t0[i + 1] - 2 * h; t += 0.0917) {
                double xp[3], xm[3], vp[3], vm[3], v[3], a[3];
                path_eval(&p, t + h, xp, vp, NULL);
                path_eval(&p, t - h, xm, vm, NULL);
                path_eval(&p, t, NULL, v, a);
                for (c = 0; c < 3; c++) {
                    assert_close(v[c], (xp[c] - xm[c]) / (2 * h), 1e-8);
                    assert_close(a[c], (vp[c] - vm[c]) / (2 * h), 1e-6);
                }
            }
        }
    }
}

/* Every segment starts where the previous ended; minjerk joins are at
 * rest with zero acceleration; the join times add the durations; constant
 * joins jump, and path_join_jump says by how much. */
static void test_joins(void **state)
{
    const double start[3] = {0.5, 1.0, -0.2};
    path_segment sg[PATH_MAX_SEGMENTS];
    path_plan p;
    int n = mixed_path(sg, PATH_MINJERK), i, c;
    double T = 0.0;
    (void)state;
    assert_int_equal(path_init(&p, sg, n, start), 0);
    for (i = 0; i < n; i++) {
        double x[3], v[3], a[3], xe[3];
        assert_close(p.t0[i], T, 1e-15);
        assert_int_equal(path_segment_at(&p, p.t0[i]), i);
        assert_int_equal(path_segment_at(&p, p.t0[i] + 0.5 * sg[i].duration), i);
        path_eval(&p, p.t0[i], x, v, a);
        for (c = 0; c < 3; c++) {
            assert_close(x[c], p.p0[i][c], 1e-15);
            assert_close(v[c], 0.0, 0);
            assert_close(a[c], 0.0, 0);
        }
        /* the end of segment i, approached from inside, is the next start */
        path_eval(&p, p.t0[i + 1] - 1e-12, xe, v, a);
        for (c = 0; c < 3; c++) {
            assert_close(xe[c], p.p0[i + 1][c], 1e-11);
            assert_close(v[c], 0.0, 1e-10);
            assert_close(a[c], 0.0, 1e-9);
        }
        if (i > 0)
            assert_close(path_join_jump(&p, i, NULL), 0.0, 1e-15);
        T += sg[i].duration;
    }
    assert_close(path_duration(&p), T, 1e-15);
    /* the pose after all of it: line, rotate and arc turns add up */
    assert_close(p.p0[n][2], start[2] + 0.3 - 0.5 + 0.2, 1e-15);
    assert_close(p.p0[1][0], start[0] + 0.4, 1e-15);

    /* constant: the line's speed |to|/T jumps to zero at the hold */
    n = mixed_path(sg, PATH_CONSTANT);
    assert_int_equal(path_init(&p, sg, n, start), 0);
    {
        double dang;
        assert_close(path_join_jump(&p, 1, &dang), hypot(0.4, -0.1) / 3.0, 1e-15);
        assert_close(dang, 0.3 / 3.0, 1e-15);
    }
}

/* The endpoint follows the geometry: a line stays on its segment, an arc
 * on its circle, a rotate and a hold do not move the c.m., and the
 * orientation is start + s*turn with the same s as the position. */
static void test_geometry(void **state)
{
    const double start[3] = {0.5, 1.0, -0.2};
    path_segment sg[PATH_MAX_SEGMENTS];
    path_plan p;
    int n = mixed_path(sg, PATH_MINJERK);
    double t;
    (void)state;
    assert_int_equal(path_init(&p, sg, n, start), 0);
    assert_close(p.center[3][0], p.p0[3][0] + 0.2 * cos(2.0), 1e-15);
    for (t = 0.0; t <= path_duration(&p); t += 0.01) {
        int i = path_segment_at(&p, t);
        double x[3];
        path_eval(&p, t, x, NULL, NULL);
        if (sg[i].kind == PATH_LINE) {
            /* along to: the cross product with to vanishes, and the
             * fraction of to done is the fraction of turn done */
            double dx = x[0] - p.p0[i][0], dy = x[1] - p.p0[i][1];
            double s = (dx * sg[i].to[0] + dy * sg[i].to[1]) /
                       (sg[i].to[0] * sg[i].to[0] + sg[i].to[1] * sg[i].to[1]);
            assert_close(dx * sg[i].to[1] - dy * sg[i].to[0], 0.0, 1e-15);
            assert_close(x[2], p.p0[i][2] + s * sg[i].turn, 1e-14);
        } else if (sg[i].kind == PATH_ARC) {
            assert_close(hypot(x[0] - p.center[i][0], x[1] - p.center[i][1]), 0.2, 1e-15);
        } else {
            assert_close(x[0], p.p0[i][0], 0);
            assert_close(x[1], p.p0[i][1], 0);
        }
    }
}

/* The smooth profile: continuous rate at the ramp ends, constant rate
 * 1/(1 - r) between, s(1/2) = 1/2 by symmetry; ramp = T/2 has no constant
 * part; a vanishing ramp tends to the constant profile. */
static void test_smooth_profile(void **state)
{
    double s[3], s2[3], r = 0.25;
    (void)state;
    path_profile_eval(PATH_SMOOTH, r, r - 1e-12, s);
    path_profile_eval(PATH_SMOOTH, r, r + 1e-12, s2);
    assert_close(s[1], s2[1], 1e-10);
    assert_close(s2[1], 1.0 / (1.0 - r), 1e-10);
    assert_close(s[0], s2[0], 1e-10);
    path_profile_eval(PATH_SMOOTH, r, 0.5, s);
    assert_close(s[0], 0.5, 1e-15);
    path_profile_eval(PATH_SMOOTH, r, 1.0, s);
    assert_close(s[0], 1.0, 1e-15);
    assert_close(s[1], 0.0, 1e-15);
    path_profile_eval(PATH_SMOOTH, r, 0.0, s);
    assert_close(s[0] + s[1], 0.0, 0);
    path_profile_eval(PATH_SMOOTH, 0.5, 0.5, s);
    assert_close(s[0], 0.5, 1e-15);
    assert_close(s[1], 2.0, 1e-15);
    path_profile_eval(PATH_SMOOTH, 1e-9, 0.3, s);
    assert_close(s[0], 0.3, 1e-8);
}

/* One arc, constant profile, 360 deg over the period equals the circle
 * (SPEC §3) of the same radius, period and centre angle, sample for sample. */
static void test_arc_is_circle(void **state)
{
    traj_circle_cfg c;
    traj_circle tr;
    path_segment s = seg(PATH_ARC, PATH_CONSTANT, 10.0);
    path_plan p;
    const double start[3] = {0.41, 0.93, 0.7};
    long k;
    (void)state;
    memset(&c, 0, sizeof c);
    c.radius = 0.15;
    c.period = 10.0;
    c.revolutions = 1;
    c.sign = 1.0; /* ccw */
    c.center_angle = 30.0 * M_PI / 180.0;
    assert_int_equal(traj_init(&tr, &c, start), 0);
    s.radius = 0.15;
    s.center_angle = 30.0 * M_PI / 180.0;
    s.sweep = 2.0 * M_PI;
    assert_int_equal(path_init(&p, &s, 1, start), 0);
    assert_close(path_duration(&p), tr.duration, 1e-15);
    for (k = 0; k <= 1000; k++) {
        double t = k * 0.01, x1[3], v1[3], a1[3], x2[3], v2[3], a2[3];
        int i;
        traj_eval(&tr, t, x1, v1, a1);
        path_eval(&p, t, x2, v2, a2);
        for (i = 0; i < 3; i++) {
            assert_close(x1[i], x2[i], 1e-14);
            assert_close(v1[i], v2[i], 1e-14);
            assert_close(a1[i], a2[i], 1e-14);
        }
    }
}

/* Invalid segments are refused with a reason; path_init names the first. */
static void test_invalid(void **state)
{
    path_segment sg[3];
    path_plan p;
    const double start[3] = {0, 0, 0};
    (void)state;
    sg[0] = seg(PATH_LINE, PATH_MINJERK, 1.0);
    assert_null(path_segment_invalid(&sg[0]));
    sg[1] = seg(PATH_ARC, PATH_MINJERK, 1.0);
    assert_non_null(path_segment_invalid(&sg[1])); /* zero radius */
    sg[1].radius = 0.1;
    assert_null(path_segment_invalid(&sg[1]));
    sg[2] = seg(PATH_LINE, PATH_MINJERK, 0.0);
    assert_non_null(path_segment_invalid(&sg[2]));
    assert_int_equal(path_init(&p, sg, 3, start), 3);
    sg[2].duration = -1;
    assert_non_null(path_segment_invalid(&sg[2]));
    sg[2].duration = 1;
    sg[2].to[0] = NAN;
    assert_non_null(path_segment_invalid(&sg[2]));
    sg[2].to[0] = 0;
    sg[2].profile = PATH_SMOOTH;
    sg[2].ramp = 0.6;
    assert_non_null(path_segment_invalid(&sg[2]));
    sg[2].ramp = 0.5;
    assert_null(path_segment_invalid(&sg[2]));
    sg[2].kind = PATH_HOLD;
    sg[2].turn = 0.1;
    assert_non_null(path_segment_invalid(&sg[2]));
    assert_int_equal(path_init(&p, sg, 0, start), -1);
    assert_int_equal(path_init(&p, sg, PATH_MAX_SEGMENTS + 1, start), -1);
    assert_int_equal(path_kind_parse("arc"), PATH_ARC);
    assert_int_equal(path_kind_parse("circle"), -1);
    assert_int_equal(path_profile_parse("smooth"), PATH_SMOOTH);
    assert_string_equal(path_profile_name(PATH_MINJERK), "minjerk");
}


/* ---- runs along a path (sim.c with shape = path) ---- */

enum { ANKLE, KNEE, HIP, SHOULDER, ELBOW, WRIST };

static eva_model astro;

static int setup_model(void **state)
{
    eva_diag d;
    (void)state;
    if (sdfile_read("../presets/astronaut.sd", &astro, &d) != 0) {
        eva_diag_print(&d, stderr);
        return -1;
    }
    return astro.nq == 6 ? 0 : -1;
}

/* Segment i of s (1-based n as in the file). */
static eva_segment_cfg *add_seg(eva_scenario *s, int kind, int profile, double T)
{
    eva_segment_cfg *g = &s->seg[s->nseg++];
    memset(g, 0, sizeof *g);
    g->kind = kind;
    g->profile = profile;
    g->duration = T;
    g->has_to = 1;
    return g;
}

/* The study's fixed-lower-body posture, arms driven, shape = path and no
 * segments yet. */
static void fixed_path_scenario(eva_scenario *s, double step)
{
    static const double start[6] = {21, 48, -53.5, 20, 125, 0};
    int i;
    tu_scenario(s, &astro, "hand", 0.15, 10, step);
    s->bilateral = 1;
    for (i = 0; i < 6; i++)
        s->joint[i].start = start[i];
    s->joint[SHOULDER].mode = s->joint[ELBOW].mode = s->joint[WRIST].mode = EVA_MODE_DRIVEN;
    s->traj.shape = EVA_SHAPE_PATH;
    s->nseg = 0;
}

/* Line with a turn, hold, smooth rotate back, half an arc. */
static void four_segments(eva_scenario *s)
{
    eva_segment_cfg *g = add_seg(s, PATH_LINE, PATH_MINJERK, 3);
    g->to[0] = 0.05;
    g->to[1] = 0.03;
    g->turn = 10;
    add_seg(s, PATH_HOLD, PATH_MINJERK, 1);
    g = add_seg(s, PATH_ROTATE, PATH_SMOOTH, 2);
    g->turn = -10;
    g->ramp = 0.5;
    g = add_seg(s, PATH_ARC, PATH_MINJERK, 4);
    g->radius = 0.05;
    g->center_angle = 90;
    g->sweep = 180;
}

/* The start pose and the path laid out from it, independently of sim. */
static void layout(const eva_model *m, const eva_scenario *s, path_plan *p)
{
    path_segment sg[PATH_MAX_SEGMENTS];
    double q[EVA_MAX_BODIES], pose[3];
    kin_pos kp;
    int i;
    for (i = 0; i < m->nq; i++)
        q[i] = s->joint[i].start * M_PI / 180;
    kin_positions(m, q, &kp);
    kin_body_pose(&kp, eva_model_find_body(m, s->endpoint), pose);
    scn_path_segments(s, sg);
    assert_int_equal(path_init(p, sg, s->nseg, pose), 0);
}

static double kinetic(const eva_model *m, const eva_result *r, long i)
{
    return dyn_kinetic_energy(m, r->q + i * r->nq, r->qd + i * r->nq);
}

/* Work of the torques (less damper dissipation, plus spring energy when
 * k, c are given for the compliant joints) against the change of kinetic
 * energy, Simpson's rule from sample i0 to every even sample up to i1. */
static void power_balance(const eva_model *m, const eva_result *r, const eva_scenario *s,
                          long i0, long i1, double tol)
{
    double work = 0;
    long i;
    int j, k;
    for (i = i0; i + 2 <= i1; i += 2) {
        double p[3], h = r->t[i + 1] - r->t[i], E = kinetic(m, r, i + 2) - kinetic(m, r, i0);
        for (k = 0; k < 3; k++) {
            const double *tau = r->tau + (i + k) * r->nq, *qd = r->qd + (i + k) * r->nq;
            p[k] = 0;
            for (j = 0; j < r->nq; j++) {
                const eva_joint_cfg *jc = &s->joint[j];
                double side = s->bilateral ? 2 : 1;
                if (jc->mode == EVA_MODE_COMPLIANT)
                    p[k] -= side * jc->damping * qd[j] * qd[j]; /* the damper's loss */
                else
                    p[k] += tau[j] / r->torque_scale * qd[j];
            }
        }
        for (j = 0; j < r->nq; j++) {
            const eva_joint_cfg *jc = &s->joint[j];
            if (jc->mode == EVA_MODE_COMPLIANT) {
                double side = s->bilateral ? 2 : 1, rest = jc->start * M_PI / 180;
                double a = r->q[(i + 2) * r->nq + j] - rest, b = r->q[i0 * r->nq + j] - rest;
                E += 0.5 * side * jc->stiffness * (a * a - b * b);
            }
        }
        work += h / 3 * (p[0] + 4 * p[1] + p[2]);
        assert_close(work, E, tol);
    }
}

/* Sample index of time t (a join on the output grid). */
static long at(const eva_result *r, double t)
{
    long i = lround(t / (r->t[1] - r->t[0]));
    assert_close(r->t[i], t, 1e-9);
    return i;
}

/* A kinematic run along four segments: the hand follows the path laid out
 * independently to 1e-9 m, its orientation turns by `turn`, it is at rest
 * at every join, and the torques' work equals the change of kinetic energy
 * over every segment. */
static void test_run_follows_path(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    path_plan p;
    double kmax = 0;
    long i;
    int k;
    (void)state;
    fixed_path_scenario(&s, 0.002);
    four_segments(&s);
    layout(&astro, &s, &p);
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    assert_close(r.duration, 10, 1e-12);
    assert_close(r.t[r.n - 1], 10, 1e-12);
    for (i = 0; i < r.n; i++) {
        double x[3];
        path_eval(&p, r.t[i], x, NULL, NULL);
        for (k = 0; k < 3; k++) {
            assert_close(r.pose[i * 3 + k], x[k], 1e-9);
            assert_close(r.target[i * 3 + k], x[k], 1e-12);
        }
        kmax = fmax(kmax, kinetic(&astro, &r, i));
    }
    assert_true(kmax > 0);
    /* orientation: +10 deg after the line, back after the rotate */
    assert_close(r.pose[at(&r, 3) * 3 + 2] - r.pose[2], 10 * M_PI / 180, 1e-9);
    assert_close(r.pose[at(&r, 6) * 3 + 2] - r.pose[2], 0, 1e-9);
    /* at rest at every join (minjerk and smooth) */
    for (k = 0; k <= 4; k++) {
        long j = at(&r, p.t0[k]);
        int c;
        for (c = 0; c < 6; c++)
            assert_close(r.qd[j * 6 + c], 0, 1e-9);
        assert_close(kinetic(&astro, &r, j), 0, 1e-15);
    }
    for (k = 0; k < 4; k++)
        power_balance(&astro, &r, &s, at(&r, p.t0[k]), at(&r, p.t0[k + 1]), 1e-6 * kmax);
    sim_result_free(&r);
}

/* One arc, constant profile, 360 deg over the period: the same run as the
 * circle of that radius and period, sample for sample. */
static void test_run_arc_is_circle(void **state)
{
    eva_scenario sc, sp;
    eva_result rc, rp;
    eva_diag d;
    eva_segment_cfg *g;
    long i;
    int k;
    (void)state;
    fixed_path_scenario(&sc, 0.01);
    sc.traj.shape = EVA_SHAPE_CIRCLE;
    sc.traj.radius = 0.15;
    sc.traj.period = 10;
    sc.traj.center_angle = 30;
    sp = sc;
    sp.traj.shape = EVA_SHAPE_PATH;
    g = add_seg(&sp, PATH_ARC, PATH_CONSTANT, 10);
    g->radius = 0.15;
    g->center_angle = 30;
    g->sweep = 360;
    sim_result_init(&rc);
    sim_result_init(&rp);
    assert_int_equal(tu_run(&astro, &sc, &rc, &d), 0);
    assert_int_equal(tu_run(&astro, &sp, &rp, &d), 0);
    assert_int_equal(rc.n, rp.n);
    for (i = 0; i < rc.n; i++) {
        assert_close(rc.t[i], rp.t[i], 0);
        for (k = 0; k < 3; k++)
            assert_close(rc.target[i * 3 + k], rp.target[i * 3 + k], 1e-14);
        for (k = 0; k < 6; k++) {
            assert_close(rc.q[i * 6 + k], rp.q[i * 6 + k], 1e-10);
            assert_close(rc.tau[i * 6 + k], rp.tau[i * 6 + k], 1e-6 * (1 + fabs(rc.tau[i * 6 + k])));
        }
    }
    sim_result_free(&rc);
    sim_result_free(&rp);
}

/* The study's compliant legs: a 5 cm move then a hold; work of the driven
 * torques minus the dampers' loss equals the change of kinetic plus spring
 * energy over each segment. */
static void test_run_compliant_power(void **state)
{
    static const double start[6] = {21, 48, -53.5, 0, 90, 0};
    eva_scenario s;
    eva_result r;
    eva_diag d;
    eva_segment_cfg *g;
    double kmax = 0;
    long i;
    (void)state;
    fixed_path_scenario(&s, 0.002);
    for (i = 0; i < 6; i++)
        s.joint[i].start = start[i];
    for (i = ANKLE; i <= HIP; i++) {
        s.joint[i].mode = EVA_MODE_COMPLIANT;
        s.joint[i].stiffness = 150;
        s.joint[i].damping = 30;
    }
    s.rtol = 1e-10;
    s.atol = 1e-12;
    g = add_seg(&s, PATH_LINE, PATH_MINJERK, 4);
    g->to[0] = 0.05;
    add_seg(&s, PATH_HOLD, PATH_MINJERK, 3);
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    assert_true(r.compliant);
    for (i = 0; i < r.n; i++)
        kmax = fmax(kmax, kinetic(&astro, &r, i));
    assert_true(kmax > 0);
    power_balance(&astro, &r, &s, 0, at(&r, 4), 1e-5 * kmax + 1e-9);
    power_balance(&astro, &r, &s, at(&r, 4), at(&r, 7), 1e-5 * kmax + 1e-9);
    sim_result_free(&r);
}

/* A hold after a move, one compliant joint: a heavy base on a spring-damper
 * pin carries a massless 3R arm holding a 5 kg hand. During the move the
 * hand's inertia pushes the base; during the hold the hand is still, the
 * massless arm carries no load, and the base is a free damped oscillator
 * of inertia I = izz + m a^2 about its pin: from its state at the start of
 * the hold, theta(t) follows the closed form. */
static void test_hold_settles(void **state)
{
    eva_model m;
    eva_scenario s;
    eva_result r;
    eva_diag d;
    eva_segment_cfg *g;
    const double mb = 10, izz = 1, a = 0.4, k = 50, c = 1;
    const double I = izz + mb * a * a, wn = sqrt(k / I), z = c / (2 * sqrt(k * I));
    const double wd = wn * sqrt(1 - z * z);
    double x0, v0, amp = 0;
    long i, i1;
    (void)state;
    eva_model_init(&m);
    tu_add_link(&m, "base", -1, 0, 0, mb, izz, -a); /* c.m. a above its pin */
    tu_add_link(&m, "upper", 0, -2 * a, -a, 1e-9, 1e-12, 0.15);
    tu_add_link(&m, "fore", 1, 0.3, 0.15, 1e-9, 1e-12, 0.12);
    tu_add_link(&m, "hand", 2, 0.27, 0.12, 5, 0.05, 0.06);
    assert_int_equal(eva_model_finish(&m, NULL), 0);
    tu_scenario(&s, &m, "hand", 0.05, 3, 0.005);
    s.joint[0].mode = EVA_MODE_COMPLIANT;
    s.joint[0].stiffness = k;
    s.joint[0].damping = c;
    s.joint[1].start = 30;
    s.joint[2].start = -80;
    s.joint[3].start = 20;
    s.joint[1].mode = s.joint[2].mode = s.joint[3].mode = EVA_MODE_DRIVEN;
    s.rtol = 1e-11;
    s.atol = 1e-13;
    s.traj.shape = EVA_SHAPE_PATH;
    g = add_seg(&s, PATH_LINE, PATH_MINJERK, 1.5);
    g->to[0] = 0.1;
    add_seg(&s, PATH_HOLD, PATH_MINJERK, 6);
    sim_result_init(&r);
    assert_int_equal(tu_run(&m, &s, &r, &d), 0);
    i1 = at(&r, 1.5);
    x0 = r.q[i1 * 4];
    v0 = r.qd[i1 * 4];
    assert_true(fabs(x0) + fabs(v0) / wn > 1e-3); /* the move did excite it */
    for (i = i1; i < r.n; i++) {
        double t = r.t[i] - 1.5, e = exp(-z * wn * t);
        double x = e * (x0 * cos(wd * t) + (v0 + z * wn * x0) / wd * sin(wd * t));
        assert_close(r.q[i * 4], x, 1e-7);
        amp = fmax(amp, fabs(x));
    }
    /* and it did settle: the last second's swing is the decay e^{-z wn t} */
    assert_true(fabs(r.q[(r.n - 1) * 4]) < amp * exp(-z * wn * 5) * 1.5);
    sim_result_free(&r);
}

/* "Move the payload 1 m forward" leaves the arm's reach: the run stops
 * there (outcome 1) with the samples before it kept and the segment named. */
static void test_run_out_of_reach(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    eva_segment_cfg *g;
    long i;
    (void)state;
    fixed_path_scenario(&s, 0.01);
    g = add_seg(&s, PATH_LINE, PATH_MINJERK, 20);
    g->to[0] = 1.0;
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 1);
    assert_true(r.failed);
    assert_non_null(strstr(r.fail_reason, "segment 1 leaves the reach of upperarm, forearm, hand at t = 7.8"));
    assert_int_equal(r.fail_kind, SIM_FAIL_OUT_OF_REACH);
    assert_true(r.n > 10);
    assert_true(r.fail_t > 0 && r.fail_t < 20);
    for (i = 0; i < r.n; i++)
        assert_true(r.t[i] <= r.fail_t);
    sim_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_minjerk_closed_forms),
        cmocka_unit_test(test_derivatives_fd),
        cmocka_unit_test(test_joins),
        cmocka_unit_test(test_geometry),
        cmocka_unit_test(test_smooth_profile),
        cmocka_unit_test(test_arc_is_circle),
        cmocka_unit_test(test_invalid),
        cmocka_unit_test(test_run_follows_path),
        cmocka_unit_test(test_run_arc_is_circle),
        cmocka_unit_test(test_run_compliant_power),
        cmocka_unit_test(test_hold_settles),
        cmocka_unit_test(test_run_out_of_reach),
    };
    return cmocka_run_group_tests(tests, setup_model, NULL);
}

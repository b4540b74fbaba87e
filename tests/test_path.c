/* test_path.c — segment paths: minimum-jerk closed forms, derivatives
 * against finite differences, joins, the arc against the circle. */
#include "testutil.h"

#include "path.h"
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
    eva_trajectory_cfg c;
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
    c.direction = EVA_DIR_CCW;
    c.center_angle = 30.0;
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
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_trajectory.c — the circle path: geometry, derivatives, the ramp. */
#include "testutil.h"

#include "trajectory.h"

static void cfg(traj_circle_cfg *c, double r, double T, double rev, int cw, double ca,
                double ramp)
{
    memset(c, 0, sizeof *c);
    c->radius = r;
    c->period = T;
    c->revolutions = rev;
    c->sign = cw ? -1.0 : 1.0;
    c->center_angle = ca * M_PI / 180.0;
    c->ramp = ramp;
}

static void test_geometry(void **state)
{
    traj_circle_cfg c;
    traj_circle tr;
    const double start[3] = {0.4, 1.1, 0.3};
    double p[3], t;
    (void)state;
    cfg(&c, 0.15, 10, 1, 0, 90, 0);
    assert_int_equal(traj_init(&tr, &c, start), 0);
    /* centre 0.15 m from the start in direction 90 deg (straight up) */
    assert_close(tr.center[0], 0.4, 1e-15);
    assert_close(tr.center[1], 1.25, 1e-15);
    assert_close(tr.duration, 10, 1e-12);
    for (t = 0; t <= 10; t += 0.37) {
        traj_eval(&tr, t, p, NULL, NULL);
        assert_close(hypot(p[0] - tr.center[0], p[1] - tr.center[1]), 0.15, 1e-14);
        assert_close(p[2], 0.3, 0);
    }
    traj_eval(&tr, 0, p, NULL, NULL);
    assert_close(p[0], start[0], 1e-15);
    assert_close(p[1], start[1], 1e-15);
    traj_eval(&tr, 10, p, NULL, NULL);
    assert_close(p[0], start[0], 1e-14);
    assert_close(p[1], start[1], 1e-14);
}

/* ccw seen from +z: a quarter period after starting below the centre
 * (centre_angle 90), the point is at the centre's +x side. */
static void test_direction(void **state)
{
    traj_circle_cfg c;
    traj_circle tr;
    const double start[3] = {0, 0, 0};
    double p[3];
    (void)state;
    cfg(&c, 1, 4, 1, 0, 90, 0);
    traj_init(&tr, &c, start);
    traj_eval(&tr, 1, p, NULL, NULL);
    assert_close(p[0], 1, 1e-14);
    assert_close(p[1], 1, 1e-14);
    cfg(&c, 1, 4, 1, 1, 90, 0);
    traj_init(&tr, &c, start);
    traj_eval(&tr, 1, p, NULL, NULL);
    assert_close(p[0], -1, 1e-14);
}

static void check_derivatives(const traj_circle *tr, double t)
{
    const double h = 1e-5;
    double pp[3], pm[3], vp[3], vm[3], v[3], a[3];
    int i;
    traj_eval(tr, t + h, pp, vp, NULL);
    traj_eval(tr, t - h, pm, vm, NULL);
    traj_eval(tr, t, NULL, v, a);
    for (i = 0; i < 2; i++) {
        assert_close(v[i], (pp[i] - pm[i]) / (2 * h), 1e-8);
        assert_close(a[i], (vp[i] - vm[i]) / (2 * h), 1e-7);
    }
}

static void test_derivatives(void **state)
{
    traj_circle_cfg c;
    traj_circle tr;
    const double start[3] = {0.2, -0.1, 0};
    double t;
    (void)state;
    cfg(&c, 0.3, 7, 2, 1, 30, 0);
    traj_init(&tr, &c, start);
    for (t = 0.1; t < 14; t += 0.71)
        check_derivatives(&tr, t);
    cfg(&c, 0.3, 7, 2, 0, -45, 3);
    traj_init(&tr, &c, start);
    for (t = 0.05; t < 14; t += 0.31)
        check_derivatives(&tr, t);
}

/* The ramp starts from rest, reaches full speed, keeps the acceleration
 * continuous, and the run lasts until the revolutions are done. */
static void test_ramp(void **state)
{
    traj_circle_cfg c;
    traj_circle tr;
    const double start[3] = {0, 0, 0};
    double v[3], a[3], a2[3], p[3], speed;
    (void)state;
    cfg(&c, 0.2, 10, 1, 0, 0, 4);
    assert_int_equal(traj_init(&tr, &c, start), 0);
    traj_eval(&tr, 0, NULL, v, a);
    assert_close(hypot(v[0], v[1]), 0, 1e-15);
    assert_close(hypot(a[0], a[1]), 0, 1e-15);
    traj_eval(&tr, 4 - 1e-9, NULL, NULL, a);
    traj_eval(&tr, 4 + 1e-9, NULL, v, a2);
    speed = hypot(v[0], v[1]);
    assert_close(speed, 0.2 * 2 * M_PI / 10, 1e-12);
    assert_close(a[0], a2[0], 1e-7);
    assert_close(a[1], a2[1], 1e-7);
    /* end time: ramp + rest of the angle at full speed; back at the start */
    assert_close(tr.duration, 12, 1e-12);
    traj_eval(&tr, tr.duration, p, NULL, NULL);
    assert_close(p[0], 0, 1e-13);
    assert_close(p[1], 0, 1e-13);
    /* a ramp that alone exceeds the revolutions is refused */
    cfg(&c, 0.2, 10, 1, 0, 0, 25);
    assert_int_equal(traj_init(&tr, &c, start), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_geometry),
        cmocka_unit_test(test_direction),
        cmocka_unit_test(test_derivatives),
        cmocka_unit_test(test_ramp),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

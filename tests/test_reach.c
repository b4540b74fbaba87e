/* test_reach.c — the reach of the driven joints: every posture's pose is
 * inside, stretched-arm poses pushed out are outside by the push, and a
 * path's first exit is where the profile says. */
#include "testutil.h"

#include "ik.h"
#include "kinematics.h"
#include "path.h"
#include "reach.h"

/* A trunk pin (held) and a 3R arm (as test_ik). */
static void build_arm(eva_model *m)
{
    eva_model_init(m);
    tu_add_link(m, "trunk", -1, 0, 0, 40, 2, -0.3);
    {
        double btj[2] = {0, 0.15}, itj[2] = {0, 0.25};
        eva_model_add_body(m, "upper", 0, EVA_JOINT_PIN, 2, 0.02, btj, itj, NULL);
    }
    tu_add_link(m, "fore", 1, 0.3, 0.15, 1.3, 0.01, 0.12);
    tu_add_link(m, "hand", 2, 0.27, 0.12, 0.5, 0.001, 0.06);
    assert_int_equal(eva_model_finish(m, NULL), 0);
}

static const int drv[3] = {1, 2, 3};

/* The annulus of the two links 0.3 and 0.27 m; the pose of any posture is
 * inside it, and poses the IK can reach are inside, those it cannot are
 * outside. */
static void test_postures_inside(void **state)
{
    eva_model m;
    reach_arm arm;
    ik_problem pr;
    kin_pos kp;
    uint64_t rng = 7;
    double q[4] = {0, 0.3, 1.2, -0.4}, pose[3];
    int k, out = 0;
    (void)state;
    build_arm(&m);
    reach_setup(&arm, &m, 3, drv, 3, q);
    assert_close(arm.rmax, 0.57, 1e-15);
    assert_close(arm.rmin, 0.03, 1e-15);
    for (k = 0; k < 200; k++) {
        double qq[4] = {0, tu_rand(&rng, -3, 3), tu_rand(&rng, -3, 3), tu_rand(&rng, -3, 3)};
        kin_positions(&m, qq, &kp);
        kin_body_pose(&kp, 3, pose);
        assert_true(reach_outside(&arm, pose) <= 1e-12);
    }
    ik_setup(&pr, &m, 3, drv, 3, q);
    for (k = 0; k < 200; k++) {
        double qq[4], target[3] = {tu_rand(&rng, -0.8, 0.8), tu_rand(&rng, -0.6, 1.0),
                                   tu_rand(&rng, -3, 3)};
        double e = reach_outside(&arm, target);
        ik_status st;
        if (fabs(e) < 1e-3)
            continue; /* too close to the border to call */
        memcpy(qq, q, sizeof qq);
        st = ik_solve(&m, &pr, target, qq, &kp, NULL);
        if (e > 0) {
            assert_true(st != IK_OK);
            out++;
        } else if (st == IK_OK) {
            double got[3];
            kin_body_pose(&kp, 3, got);
            assert_close(got[0], target[0], 1e-9);
        }
    }
    assert_true(out > 20);
}

/* Straight arm: pushing the pose out along the arm by d puts it d outside;
 * pulling it in puts it inside. */
static void test_stretched(void **state)
{
    eva_model m;
    reach_arm arm;
    kin_pos kp;
    double q[4] = {0, 0.7, 0, 0.2}, pose[3], dir[2];
    (void)state;
    build_arm(&m);
    reach_setup(&arm, &m, 3, drv, 3, q);
    kin_positions(&m, q, &kp);
    kin_body_pose(&kp, 3, pose);
    dir[0] = (kp.jp[3][0] - arm.base[0]) / arm.rmax;
    dir[1] = (kp.jp[3][1] - arm.base[1]) / arm.rmax;
    assert_close(reach_outside(&arm, pose), 0.0, 1e-14);
    pose[0] += 0.05 * dir[0];
    pose[1] += 0.05 * dir[1];
    assert_close(reach_outside(&arm, pose), 0.05, 1e-14);
    pose[0] -= 0.15 * dir[0];
    pose[1] -= 0.15 * dir[1];
    assert_close(reach_outside(&arm, pose), -0.1, 1e-14);
}

/* A hold, then a minimum-jerk line of D = 0.3 m outward from 0.1 m inside
 * the reach: it leaves where s(u) D = 0.1 (u found here by bisection of
 * the closed form), 0.2 m outside at its end. */
static void test_path_exit(void **state)
{
    eva_model m;
    reach_arm arm;
    kin_pos kp;
    path_segment sg[2];
    path_plan p;
    reach_result res;
    double q[4] = {0, 0.7, 0.6, 0.2}, pose[3], dir[2], d, lo = 0, hi = 1;
    (void)state;
    build_arm(&m);
    reach_setup(&arm, &m, 3, drv, 3, q);
    kin_positions(&m, q, &kp);
    kin_body_pose(&kp, 3, pose);
    dir[0] = kp.jp[3][0] - arm.base[0];
    dir[1] = kp.jp[3][1] - arm.base[1];
    d = hypot(dir[0], dir[1]);
    memset(sg, 0, sizeof sg);
    sg[0].kind = PATH_HOLD;
    sg[0].duration = 2.0;
    sg[1].kind = PATH_LINE;
    sg[1].duration = 5.0;
    sg[1].to[0] = (arm.rmax - d + 0.2) * dir[0] / d;
    sg[1].to[1] = (arm.rmax - d + 0.2) * dir[1] / d;
    assert_int_equal(path_init(&p, sg, 2, pose), 0);
    assert_int_equal(reach_check_path(&arm, &p, 200, &res), 1);
    while (hi - lo > 1e-12) {
        double u = 0.5 * (lo + hi), s = u * u * u * (10 - 15 * u + 6 * u * u);
        if (s * (arm.rmax - d + 0.2) > arm.rmax - d)
            hi = u;
        else
            lo = u;
    }
    assert_close(res.t, 2.0 + 5.0 * lo, 2e-6);
    assert_close(res.worst, 0.2, 1e-12);
    assert_close(res.t_worst, 7.0, 1e-12);
    /* the same path shortened to stay inside passes */
    sg[1].to[0] = (arm.rmax - d - 0.01) * dir[0] / d;
    sg[1].to[1] = (arm.rmax - d - 0.01) * dir[1] / d;
    assert_int_equal(path_init(&p, sg, 2, pose), 0);
    assert_int_equal(reach_check_path(&arm, &p, 200, &res), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_postures_inside),
        cmocka_unit_test(test_stretched),
        cmocka_unit_test(test_path_exit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

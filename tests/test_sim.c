/* test_sim.c — whole runs held to physics: the hand stays on its circle,
 * the joint torques' work equals the change of kinetic energy, springs
 * behave like springs, failures are reported with time and joint. */
#include "testutil.h"

#include <stdlib.h>

#include "dynamics.h"
#include "ik.h"
#include "kinematics.h"
#include "sdfile.h"
#include "sim.h"
#include "text.h"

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

/* The study's fixed-lower-body posture, arms driven (SPEC §3). */
static void fixed_scenario(eva_scenario *s, double radius, double period, double step)
{
    static const double start[6] = {21, 48, -53.5, 20, 125, 0};
    int i;
    tu_scenario(s, &astro, "hand", radius, period, step);
    s->bilateral = 1;
    for (i = 0; i < 6; i++)
        s->joint[i].start = start[i];
    s->joint[SHOULDER].mode = s->joint[ELBOW].mode = s->joint[WRIST].mode = EVA_MODE_DRIVEN;
}

static void compliant_scenario(eva_scenario *s, double k, double c)
{
    static const double start[6] = {21, 48, -53.5, 0, 90, 0};
    int i;
    fixed_scenario(s, 0.075, 20, 0.01);
    for (i = 0; i < 6; i++)
        s->joint[i].start = start[i];
    for (i = ANKLE; i <= HIP; i++) {
        s->joint[i].mode = EVA_MODE_COMPLIANT;
        s->joint[i].stiffness = k;
        s->joint[i].damping = c;
    }
}

static double kinetic(const eva_model *m, const eva_result *r, long i)
{
    return dyn_kinetic_energy(m, r->q + i * r->nq, r->qd + i * r->nq);
}

/* The hand c.m. follows the circle with its orientation held, and the run
 * has samples at 0, step, ... and the end time. */
static void test_fixed_follows_circle(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    kin_pos kp;
    double start[3], centre[2];
    long i;
    (void)state;
    fixed_scenario(&s, 0.15, 10, 0.01);
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    assert_int_equal(r.n, 1001);
    assert_close(r.t[r.n - 1], 10, 1e-12);
    kin_positions(&astro, r.q, &kp);
    kin_body_pose(&kp, eva_model_find_body(&astro, "hand"), start);
    centre[0] = start[0] + 0.15; /* center_angle 0: anterior */
    centre[1] = start[1];
    for (i = 0; i < r.n; i++) {
        double pose[3];
        kin_positions(&astro, r.q + i * r.nq, &kp);
        kin_body_pose(&kp, eva_model_find_body(&astro, "hand"), pose);
        assert_close(hypot(pose[0] - centre[0], pose[1] - centre[1]), 0.15, 1e-10);
        assert_close(pose[2], start[2], 1e-10);
        /* the legs did not move */
        assert_close(r.q[i * r.nq + HIP], -53.5 * M_PI / 180, 1e-15);
        assert_close(r.qd[i * r.nq + KNEE], 0, 0);
    }
    sim_result_free(&r);
}

/* Kinematic runs solve the arm in closed form (ik_solve_closed); before,
 * Newton from the predicted posture (ik_solve_at) gave the angles, then
 * the rates and accelerations from the Jacobian and the torques from
 * inverse dynamics. That computation, redone here at every sample of the
 * fixed preset with the endpoint velocity and acceleration the run
 * reached, agrees with the run's: angles to 1e-12 rad and torques to
 * 1e-12 of each joint's largest (issue 17 allows 1e-12 relative). The
 * largest differences are printed. */
static void test_closed_form_matches_newton_run(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    ik_problem pr;
    double q[6], qd[6], qdd[6], tau[6], big[6] = {0}, dq = 0.0, dtau = 0.0;
    const int drv[3] = {SHOULDER, ELBOW, WRIST};
    int hand = eva_model_find_body(&astro, "hand"), i, j;
    long k;
    (void)state;
    fixed_scenario(&s, 0.15, 10, 0.01);
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    ik_setup(&pr, &astro, hand, drv, 3, r.q);
    memcpy(q, r.q, sizeof q);
    memset(qd, 0, sizeof qd);
    memset(qdd, 0, sizeof qdd);
    for (k = 0; k < r.n; k++)
        for (i = 0; i < 6; i++)
            big[i] = fmax(big[i], fabs(r.tau[k * 6 + i]));
    for (k = 0; k < r.n; k++) {
        const double *qk = r.q + k * 6, *qdk = r.qd + k * 6, *qddk = r.qdd + k * 6;
        double J[18], v[3] = {0, 0, 0}, a[3], b[3], x[6], dt = k ? r.t[k] - r.t[k - 1] : 0.0;
        kin_pos kp;
        kin_vel kv;
        kin_acc ka;
        /* the endpoint's velocity and acceleration in the run */
        kin_positions(&astro, qk, &kp);
        kin_jacobian(&astro, &kp, hand, J);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 6; j++)
                v[i] += J[i * 6 + j] * qdk[j];
        kin_motion(&astro, &kp, qdk, qddk, &kv, &ka);
        a[0] = ka.acc[hand][0];
        a[1] = ka.acc[hand][1];
        a[2] = ka.alpha[hand];
        /* Newton from the prediction, then rates, accelerations, torques */
        for (i = 0; i < 3; i++)
            q[drv[i]] += qd[drv[i]] * dt + 0.5 * qdd[drv[i]] * dt * dt;
        assert_int_equal(ik_solve(&astro, &pr, r.target + 3 * k, q, &kp, NULL), IK_OK);
        kin_jacobian(&astro, &kp, hand, J);
        assert_int_equal(ik_lsolve(&pr, J, 6, v, x, NULL), 0);
        for (i = 0; i < 3; i++)
            qd[drv[i]] = x[i];
        kin_motion(&astro, &kp, qd, NULL, &kv, &ka);
        b[0] = a[0] - ka.acc[hand][0];
        b[1] = a[1] - ka.acc[hand][1];
        b[2] = a[2];
        assert_int_equal(ik_lsolve(&pr, J, 6, b, x, NULL), 0);
        for (i = 0; i < 3; i++)
            qdd[drv[i]] = x[i];
        dyn_inverse_at(&astro, &kp, qd, qdd, tau);
        for (i = 0; i < 6; i++) {
            dq = fmax(dq, fabs(q[i] - qk[i]));
            dtau = fmax(dtau, fabs(tau[i] * r.torque_scale - r.tau[k * 6 + i]) / big[i]);
        }
    }
    print_message("closed form vs Newton over %d samples: angles within %.2g rad, torques "
                  "within %.2g of each joint's largest\n", r.n, dq, dtau);
    assert_true(dq < 1e-12);
    assert_true(dtau < 1e-12);
    sim_result_free(&r);
}

/* Compliant runs solve the arm in closed form too (sim_solve_driven), from
 * the last posture with the legs moved; before, Newton from the predicted
 * posture. At every sample of the compliant preset (the legs as the
 * integrator left them) the driven angles are Newton's solution for that
 * target, started 0.05 rad away: within 1e-12 rad (Newton stops within its
 * scaled tolerance 1e-12 and polishes once more; the arm's conditioning,
 * above 0.05 here, magnifies that by at most 20: 2e-11 would still pass a
 * correct solve, a wrong branch or an unconverged start is 0.05 away).
 * The hand c.m. is on the target to 1e-12 m and 1e-12 rad (a residual of
 * rounding, 1e-16, where Newton's tolerance would allow 6e-13 m), and the
 * driven rates give the circle's velocity, omega x (hand - centre), to
 * 1e-12 m/s. The largest differences are printed. */
static void test_compliant_closed_form_matches_newton(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    ik_problem pr;
    const int drv[3] = {SHOULDER, ELBOW, WRIST};
    const double w = 2.0 * M_PI / 20.0; /* rad/s, the preset's circle, ccw */
    double centre[2], dq = 0.0, dpos = 0.0, dvel = 0.0;
    int hand = eva_model_find_body(&astro, "hand"), i, j;
    long k;
    (void)state;
    compliant_scenario(&s, 150, 30);
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    assert_int_equal(r.n, 2001);
    ik_setup(&pr, &astro, hand, drv, 3, r.q);
    centre[0] = r.target[0] + 0.075; /* center_angle 0: anterior of the start */
    centre[1] = r.target[1];
    for (k = 0; k < r.n; k++) {
        const double *qk = r.q + k * 6, *qdk = r.qd + k * 6, *tg = r.target + 3 * k;
        double q[6], J[18], pose[3], v[3] = {0, 0, 0};
        kin_pos kp;
        /* the hand where the run put it, and how fast it moves */
        kin_positions(&astro, qk, &kp);
        kin_body_pose(&kp, hand, pose);
        kin_jacobian(&astro, &kp, hand, J);
        for (i = 0; i < 3; i++)
            for (j = 0; j < 6; j++)
                v[i] += J[i * 6 + j] * qdk[j];
        dpos = fmax(dpos, fmax(hypot(pose[0] - tg[0], pose[1] - tg[1]),
                               fabs(kin_wrap(pose[2] - tg[2]))));
        dvel = fmax(dvel, fmax(hypot(v[0] + w * (tg[1] - centre[1]),
                                     v[1] - w * (tg[0] - centre[0])), fabs(v[2])));
        /* Newton for the same target, legs as they are, from 0.05 rad off */
        memcpy(q, qk, sizeof q);
        for (i = 0; i < 3; i++)
            q[drv[i]] += 0.05;
        assert_int_equal(ik_solve(&astro, &pr, tg, q, &kp, NULL), IK_OK);
        for (i = 0; i < 6; i++)
            dq = fmax(dq, fabs(q[i] - qk[i]));
    }
    print_message("compliant closed form vs Newton over %d samples: angles within %.2g rad; "
                  "hand on the target within %.2g m, on the circle's velocity within %.2g "
                  "m/s\n", r.n, dq, dpos, dvel);
    assert_true(dq < 1e-12);
    assert_true(dpos < 1e-12);
    assert_true(dvel < 1e-12);
    sim_result_free(&r);
}

/* Rates and accelerations are the derivatives of the angles. */
static void test_fixed_derivatives_consistent(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    long i;
    int j;
    (void)state;
    fixed_scenario(&s, 0.15, 10, 0.001);
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    for (i = 1; i + 1 < r.n; i += 97)
        for (j = SHOULDER; j <= WRIST; j++) {
            double h = r.t[i + 1] - r.t[i];
            double fd = (r.q[(i + 1) * 6 + j] - r.q[(i - 1) * 6 + j]) / (2 * h);
            double fdd = (r.qd[(i + 1) * 6 + j] - r.qd[(i - 1) * 6 + j]) / (2 * h);
            assert_close(r.qd[i * 6 + j], fd, 1e-5 * (1 + fabs(fd)));
            assert_close(r.qdd[i * 6 + j], fdd, 1e-4 * (1 + fabs(fdd)));
        }
    sim_result_free(&r);
}

/* Power balance: the integral of sum(tau*qdot) equals the change of kinetic
 * energy over every stretch of the run (Simpson's rule on a fine step). */
static void check_power_balance(const eva_model *m, const eva_result *r, double rel)
{
    double work = 0, kmax = 0;
    long i;
    int j;
    for (i = 0; i < r->n; i++)
        if (kinetic(m, r, i) > kmax)
            kmax = kinetic(m, r, i);
    for (i = 0; i + 2 < r->n; i += 2) {
        double p[3], h = r->t[i + 1] - r->t[i];
        int k;
        for (k = 0; k < 3; k++) {
            p[k] = 0;
            for (j = 0; j < r->nq; j++)
                p[k] += r->tau[(i + k) * r->nq + j] / r->torque_scale * r->qd[(i + k) * r->nq + j];
        }
        work += h / 3 * (p[0] + 4 * p[1] + p[2]);
        assert_close(work, kinetic(m, r, i + 2) - kinetic(m, r, 0), rel * kmax);
    }
}

static void test_fixed_power_balance(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    (void)state;
    fixed_scenario(&s, 0.15, 10, 0.002);
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    check_power_balance(&astro, &r, 1e-6);
    /* with a ramp too, where the kinetic energy really changes */
    s.traj.ramp = 3;
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    assert_close(kinetic(&astro, &r, 0), 0, 1e-20);
    check_power_balance(&astro, &r, 1e-6);
    sim_result_free(&r);
}

/* Mirror symmetry: cw around a centre straight above equals ccw mirrored
 * in time... simpler and exact: reversing the direction with the centre
 * straight ahead gives the mirror image in y of the hand path. */
static void test_direction_mirror(void **state)
{
    eva_scenario s;
    eva_result a, b;
    eva_diag d;
    long i;
    (void)state;
    fixed_scenario(&s, 0.1, 8, 0.02);
    sim_result_init(&a);
    sim_result_init(&b);
    assert_int_equal(tu_run(&astro, &s, &a, &d), 0);
    s.traj.direction = EVA_DIR_CW;
    assert_int_equal(tu_run(&astro, &s, &b, &d), 0);
    assert_int_equal(a.n, b.n);
    for (i = 0; i < a.n; i++) {
        assert_close(a.target[i * 3] , b.target[i * 3], 1e-12);
        assert_close(a.target[i * 3 + 1] - a.target[1], -(b.target[i * 3 + 1] - b.target[1]),
                     1e-12);
    }
    sim_result_free(&a);
    sim_result_free(&b);
}

static void test_too_few_driven(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    (void)state;
    fixed_scenario(&s, 0.15, 10, 0.01);
    s.joint[WRIST].mode = EVA_MODE_FIXED;
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), -1);
    assert_non_null(strstr(d.msg, "upperarm"));
    assert_non_null(strstr(d.msg, "forearm"));
    assert_null(strstr(d.msg, "hand"));
    assert_int_equal(tu_check(&astro, &s, &d), -1);
    sim_result_free(&r);
}

/* Four driven joints: the least-squares (minimum-norm) motion still puts
 * the hand on the circle, and the power balance holds. */
static void test_redundant(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    (void)state;
    fixed_scenario(&s, 0.15, 10, 0.002);
    s.joint[HIP].mode = EVA_MODE_DRIVEN;
    s.rtol = 1e-11; /* resolved rates are integrated: hold them tight */
    s.atol = 1e-13;
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    assert_true(r.integrated);
    assert_true(fabs(r.qd[(r.n / 2) * 6 + HIP]) > 1e-4); /* the hip helps */
    {
        /* the hand stays on the path, and the rates are minimum-norm:
         * orthogonal to the arm's self-motion (the null space of J_D) */
        long i;
        for (i = 0; i < r.n; i += 50) {
            kin_pos kp;
            double J[18], A[3][4], n[4], dot = 0, nn = 0, xx = 0;
            int row, c;
            kin_positions(&astro, r.q + i * 6, &kp);
            kin_jacobian(&astro, &kp, eva_model_find_body(&astro, "hand"), J);
            for (row = 0; row < 3; row++)
                for (c = 0; c < 4; c++)
                    A[row][c] = J[row * 6 + HIP + c];
            tu_null_vector(A, n);
            for (c = 0; c < 4; c++) {
                dot += n[c] * r.qd[i * 6 + HIP + c];
                nn += n[c] * n[c];
                xx += r.qd[i * 6 + HIP + c] * r.qd[i * 6 + HIP + c];
            }
            if (xx > 0)
                assert_close(dot / sqrt(nn * xx), 0, 1e-9);
            assert_close(r.pose[i * 3], r.target[i * 3], 1e-8);
            assert_close(r.pose[i * 3 + 1], r.target[i * 3 + 1], 1e-8);
            assert_close(r.pose[i * 3 + 2], r.target[i * 3 + 2], 1e-8);
        }
    }
    check_power_balance(&astro, &r, 1e-6);
    sim_result_free(&r);
}

/* A path far out of reach stops the run with the time, a joint and the
 * reason, and keeps the samples before it. */
static void test_out_of_reach(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    (void)state;
    fixed_scenario(&s, 1.0, 10, 0.01);
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 1);
    assert_true(r.failed);
    assert_true(r.n > 10 && r.n < 1001);
    assert_true(r.fail_t > 0 && r.fail_t < 10);
    assert_close(r.fail_t, r.t[r.n - 1] + 0.01, 1e-9);
    assert_non_null(strstr(r.fail_reason, "reach"));
    assert_int_equal(r.fail_kind, SIM_FAIL_OUT_OF_REACH);
    assert_true(r.fail_joint >= SHOULDER && r.fail_joint <= WRIST);
    sim_result_free(&r);
}

static void test_singular_start(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    (void)state;
    fixed_scenario(&s, 0.15, 10, 0.01);
    s.joint[ELBOW].start = 0; /* straight arm */
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 1);
    assert_int_equal(r.n, 0);
    assert_int_equal(r.fail_joint, ELBOW);
    assert_non_null(strstr(r.fail_reason, "singular"));
    assert_int_equal(r.fail_kind, SIM_FAIL_SINGULAR);
    sim_result_free(&r);
}

/* Sample count: the last row is at the end time even off the step grid. */
static void test_sample_times(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    (void)state;
    fixed_scenario(&s, 0.15, 1.05, 0.1);
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    assert_int_equal(r.n, 12);
    assert_close(r.t[10], 1.0, 1e-12);
    assert_close(r.t[11], 1.05, 1e-12);
    s.step = 1e-9;
    s.traj.period = 1e6;
    assert_int_equal(tu_sample_count(&astro, &s, NULL, &d), -1);
    assert_non_null(strstr(d.msg, "limit"));
    sim_result_free(&r);
}

/* The sample limit is exact: a run of EVA_MAX_SAMPLES samples runs (the
 * count is n = T/step + 1 on the grid), one more is refused and the
 * message gives the count itself, not a rounded one. */
static void test_sample_limit_exact(void **state)
{
    eva_scenario s;
    eva_diag d;
    char want[64];
    (void)state;
    fixed_scenario(&s, 0.15, 1.0, 1.0 / (double)(EVA_MAX_SAMPLES - 1));
    assert_int_equal(tu_sample_count(&astro, &s, NULL, &d), EVA_MAX_SAMPLES);
    s.step = 1.0 / (double)EVA_MAX_SAMPLES;
    assert_int_equal(tu_sample_count(&astro, &s, NULL, &d), -1);
    snprintf(want, sizeof want, "needs %ld samples; the limit is %ld", EVA_MAX_SAMPLES + 1,
             EVA_MAX_SAMPLES);
    assert_non_null(strstr(d.msg, want));
}

/* A run too long because of trajectory.revolutions names that key, at its
 * line and column when it came from the file. */
static void test_sample_limit_names_revolutions(void **state)
{
    static const char text[] = "[model]\nfile = x.sd\n[trajectory]\nperiod = 10\n"
                               "revolutions =  300000\nradius = 0.1\n[output]\nstep = 0.01\n";
    eva_scenario s;
    eva_diag d;
    (void)state;
    assert_int_equal(scn_parse(text, "r.eva", &s, &d), 0);
    assert_int_equal(tu_sample_count(&astro, &s, NULL, &d), -1);
    assert_string_equal(d.file, "r.eva");
    assert_int_equal(d.line, 5);
    assert_int_equal(d.col, 16);
    assert_non_null(strstr(d.msg, "trajectory.revolutions = 300000"));
    /* set afterwards: no longer the file's place */
    assert_int_equal(scn_set(&s, "trajectory.revolutions", "400000", &d), 0);
    assert_int_equal(tu_sample_count(&astro, &s, NULL, &d), -1);
    assert_int_equal(d.line, 0);
    /* one revolution at a tiny step: the step is to blame */
    assert_int_equal(scn_set(&s, "trajectory.revolutions", "1", &d), 0);
    assert_int_equal(scn_parse("[model]\nfile = x.sd\n[trajectory]\nradius = 0.1\nperiod = 1\n"
                               "[output]\nstep = 1e-7\n", "t.eva", &s, &d), 0);
    assert_int_equal(tu_sample_count(&astro, &s, NULL, &d), -1);
    assert_int_equal(d.line, 7);
    assert_int_equal(d.col, 8);
}

/* ---- compliant runs ---- */

/* One free pendulum-like body beside a 3R arm on ground, springs only on
 * it: I qdd = -k (q - rest) - c qd, the damped oscillator's closed form. */
static void test_spring_damper_closed_form(void **state)
{
    eva_model m;
    eva_scenario s;
    eva_result r;
    eva_diag d;
    const double I = 0.8 + 2.0 * 0.3 * 0.3, k = 40, c = 1.2, x0 = 0.2;
    double wn = sqrt(k / I), z = c / (2 * sqrt(k * I)), wd = wn * sqrt(1 - z * z);
    long i;
    (void)state;
    eva_model_init(&m);
    tu_add_link(&m, "bob", -1, 0, 0, 2.0, 0.8, 0.3);
    {
        double btj[2] = {0, -0.15}, itj[2] = {1, 0};
        eva_model_add_body(&m, "upper", -1, EVA_JOINT_PIN, 2, 0.02, btj, itj, NULL);
    }
    tu_add_link(&m, "fore", 1, -0.3, -0.15, 1.3, 0.01, -0.12);
    tu_add_link(&m, "hand", 2, -0.27, -0.12, 0.5, 0.001, -0.06);
    assert_int_equal(eva_model_finish(&m, NULL), 0);
    tu_scenario(&s, &m, "hand", 0.05, 3, 0.01);
    s.joint[0].mode = EVA_MODE_COMPLIANT;
    s.joint[0].stiffness = k;
    s.joint[0].damping = c;
    s.joint[0].has_rest = 1;
    s.joint[0].rest = -x0 * 180 / M_PI;
    s.joint[1].start = 30;
    s.joint[2].start = -80;
    s.joint[3].start = 20;
    s.joint[1].mode = s.joint[2].mode = s.joint[3].mode = EVA_MODE_DRIVEN;
    s.rtol = 1e-10;
    s.atol = 1e-12;
    sim_result_init(&r);
    assert_int_equal(tu_run(&m, &s, &r, &d), 0);
    assert_true(r.compliant);
    assert_true(r.steps > 0 && r.rhs_evals >= r.steps);
    for (i = 0; i < r.n; i++) {
        double t = r.t[i];
        double x = exp(-z * wn * t) * (x0 * cos(wd * t) + z * wn * x0 / wd * sin(wd * t));
        assert_close(r.q[i * 4] + x0, x, 1e-7);
        /* its reported torque is the spring-damper's */
        assert_close(r.tau[i * 4], -k * (r.q[i * 4] + x0) - c * r.qd[i * 4], 1e-6);
    }
    sim_result_free(&r);
}

/* Energy: work of the driven torques minus damper dissipation equals the
 * change of kinetic plus spring energy. */
static void test_compliant_energy(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    double work = 0, kmax = 0;
    long i;
    int j;
    (void)state;
    compliant_scenario(&s, 150, 30);
    s.step = 0.002;
    s.rtol = 1e-10;
    s.atol = 1e-12;
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    for (i = 0; i < r.n; i++)
        kmax = fmax(kmax, kinetic(&astro, &r, i));
    for (i = 0; i + 2 < r.n; i += 2) {
        double p[3], h = r.t[i + 1] - r.t[i], E, E0 = kinetic(&astro, &r, 0);
        int k;
        for (k = 0; k < 3; k++) {
            const double *tau = r.tau + (i + k) * 6, *qd = r.qd + (i + k) * 6;
            p[k] = 0;
            for (j = SHOULDER; j <= WRIST; j++) /* driven work */
                p[k] += tau[j] / r.torque_scale * qd[j];
            for (j = ANKLE; j <= HIP; j++) /* damper dissipation (lumped) */
                p[k] -= 2 * 30 * qd[j] * qd[j];
        }
        work += h / 3 * (p[0] + 4 * p[1] + p[2]);
        E = kinetic(&astro, &r, i + 2) - E0;
        for (j = ANKLE; j <= HIP; j++) {
            double dq = r.q[(i + 2) * 6 + j] - r.q[j];
            E += 0.5 * 2 * 150 * dq * dq;
        }
        assert_close(work, E, 1e-5 * kmax + 1e-9);
    }
    sim_result_free(&r);
}

/* Very stiff legs converge to the fixed-lower-body result. */
static void test_stiff_limit(void **state)
{
    eva_scenario s;
    eva_result rf, rc;
    eva_diag d;
    double errs[2], peak = 0;
    int pass;
    (void)state;
    sim_result_init(&rf);
    sim_result_init(&rc);
    compliant_scenario(&s, 150, 30);
    for (pass = 0; pass < 3; pass++)
        s.joint[pass].mode = EVA_MODE_FIXED;
    assert_int_equal(tu_run(&astro, &s, &rf, &d), 0);
    for (pass = 0; pass < 2; pass++) {
        long i;
        double k = pass == 0 ? 1e4 : 1e6, e = 0;
        compliant_scenario(&s, k, 2 * sqrt(k) * 3);
        assert_int_equal(tu_run(&astro, &s, &rc, &d), 0);
        assert_int_equal(rc.n, rf.n);
        /* After the first second: at t = 0 the legs are at rest length, so
         * the springs hold nothing yet whatever their stiffness. */
        for (i = 100; i < rf.n; i++) {
            int j;
            for (j = SHOULDER; j <= WRIST; j++) {
                e = fmax(e, fabs(rc.tau[i * 6 + j] - rf.tau[i * 6 + j]));
                peak = fmax(peak, fabs(rf.tau[i * 6 + j]));
            }
        }
        errs[pass] = e;
    }
    fprintf(stderr, "stiff: err(1e4)=%g err(1e6)=%g peak=%g\n", errs[0], errs[1], peak);
    assert_true(errs[1] < errs[0]);
    assert_true(errs[1] < 0.01 * peak);
    sim_result_free(&rf);
    sim_result_free(&rc);
}

/* Radius 0: the hand stays put, so nothing moves. */
static void test_zero_path_rest(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    long i;
    int j;
    (void)state;
    compliant_scenario(&s, 150, 30);
    s.traj.radius = 0;
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    for (i = 0; i < r.n; i++)
        for (j = 0; j < 6; j++) {
            assert_close(r.qd[i * 6 + j], 0, 1e-9);
            assert_close(r.tau[i * 6 + j], 0, 1e-6);
        }
    sim_result_free(&r);
}

/* Tightening rtol converges: the error against a tight reference shrinks. */
static void test_rtol_convergence(void **state)
{
    eva_scenario s;
    eva_result ref, r;
    eva_diag d;
    double err[3];
    static const double tols[3] = {1e-4, 1e-6, 1e-8};
    int k;
    (void)state;
    sim_result_init(&ref);
    sim_result_init(&r);
    compliant_scenario(&s, 150, 30);
    s.rtol = 1e-12;
    s.atol = 1e-14;
    assert_int_equal(tu_run(&astro, &s, &ref, &d), 0);
    for (k = 0; k < 3; k++) {
        long i;
        double e = 0;
        s.rtol = tols[k];
        s.atol = tols[k] * 1e-2;
        assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
        for (i = 0; i < r.n; i++)
            e = fmax(e, fabs(r.q[i * 6 + HIP] - ref.q[i * 6 + HIP]));
        err[k] = e;
    }
    assert_true(err[1] < err[0]);
    assert_true(err[2] < err[1]);
    sim_result_free(&ref);
    sim_result_free(&r);
}

/* Legs starting at rest under a tight absolute tolerance (the presets'
 * rtol 1e-8, atol 1e-10) on a fast circle: the run completes and agrees
 * with a much tighter one. Difference quotients scaled by atol vanish for
 * components at zero; with them this run went wrong within 10 ms and
 * stopped at 0.034 s with an error-test failure. */
static void test_rest_start_tight_atol(void **state)
{
    eva_scenario s;
    eva_result ref, r;
    eva_diag d;
    double e = 0;
    long i;
    int j;
    (void)state;
    sim_result_init(&ref);
    sim_result_init(&r);
    compliant_scenario(&s, 150, 30);
    s.traj.radius = 0.0505;
    s.traj.period = 10;
    s.rtol = 1e-11;
    s.atol = 1e-13;
    assert_int_equal(tu_run(&astro, &s, &ref, &d), 0);
    s.rtol = 1e-8;
    s.atol = 1e-10;
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    assert_int_equal(r.n, ref.n);
    for (i = 0; i < r.n; i++)
        for (j = ANKLE; j <= HIP; j++)
            e = fmax(e, fabs(r.q[i * 6 + j] - ref.q[i * 6 + j]));
    assert_true(e < 1e-6);
    sim_result_free(&ref);
    sim_result_free(&r);
}

/* A stop function ends a long run (a very stiff ankle under a tight rtol,
 * within the spring bound: many integrator steps) after its first poll;
 * the samples kept are those of the full run, bit for bit. */
static int stop_at_once(void *user)
{
    int *calls = user;
    (*calls)++;
    return 1;
}

static void test_stoppable(void **state)
{
    eva_scenario s;
    eva_result full, part;
    eva_diag d;
    int calls = 0, rc;
    long i;
    (void)state;
    sim_result_init(&full);
    sim_result_init(&part);
    compliant_scenario(&s, 150, 30);
    s.rtol = 1e-12;
    s.joint[ANKLE].stiffness = 9e9; /* the bound: 1 / (1e-10 + 1e-12 * 21 deg) = 9.96e9 */
    s.joint[ANKLE].damping = 0;
    s.traj.period = 2; /* keep the unstopped reference short */
    assert_int_equal(tu_run_data(NULL, &astro, &s, &part, &d, stop_at_once, &calls), 1);
    assert_true(calls == 1);
    assert_true(part.failed);
    assert_non_null(strstr(part.fail_reason, "stopped before the end"));
    assert_int_equal(part.fail_kind, SIM_FAIL_STOPPED);
    assert_true(part.n > 0);
    rc = tu_run(&astro, &s, &full, &d);
    assert_int_equal(rc, full.failed ? 1 : 0);
    assert_true(part.n < full.n);
    for (i = 0; i < part.n * 6; i++) {
        assert_true(part.q[i] == full.q[i]);
        assert_true(part.tau[i] == full.tau[i]);
    }
    sim_result_free(&full);
    sim_result_free(&part);
}

/* A free ankle (no spring, no damper) under the driven arm: the body
 * swings, the arm straightens to keep the hand on its circle, and the
 * accelerations that takes grow without bound before the arm is exactly
 * singular. The run says so and names the elbow; the samples kept show the
 * elbow nearly straight (0 deg) and the ankle's acceleration blowing up. */
static void test_near_singular_compliant(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    double a0, alast;
    (void)state;
    sim_result_init(&r);
    fixed_scenario(&s, 0.15, 10, 0.01);
    s.joint[ANKLE].mode = EVA_MODE_COMPLIANT;
    s.joint[ANKLE].stiffness = 0;
    s.joint[ANKLE].damping = 0;
    assert_int_equal(tu_run(&astro, &s, &r, &d), 1);
    assert_non_null(strstr(r.fail_reason, "nears a singular posture"));
    assert_int_equal(r.fail_kind, SIM_FAIL_SINGULAR);
    assert_int_equal(r.fail_joint, ELBOW);
    s.step = 0.0001; /* fine samples up to the blow-up, which is abrupt */
    assert_int_equal(tu_run(&astro, &s, &r, &d), 1);
    assert_true(r.n > 10);
    assert_true(r.q[(r.n - 1) * 6 + ELBOW] < 5.0 * M_PI / 180.0);
    a0 = fabs(r.qdd[ANKLE]);
    alast = fabs(r.qdd[(r.n - 1) * 6 + ANKLE]);
    assert_true(alast > 100.0 * a0);
    sim_result_free(&r);
}

static void test_compliant_needs_three(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    (void)state;
    compliant_scenario(&s, 150, 30);
    s.joint[WRIST].mode = EVA_MODE_FIXED;
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), -1);
    assert_non_null(strstr(d.msg, "three driven"));
    compliant_scenario(&s, 150, 30);
    s.joint[HIP].mode = EVA_MODE_DRIVEN;
    assert_int_equal(tu_run(&astro, &s, &r, &d), -1);
    assert_non_null(strstr(d.msg, "exactly three"));
    sim_result_free(&r);
}

/* Run data reused across runs gives the samples a fresh one gives: run A
 * on fresh data, then B (another compliant run of the same size, so CVODE
 * is reinitialised, not remade), a kinematic run and a redundant one (a
 * different size), then A again: bit for bit the first A, counters
 * included. */
static void assert_same_run(const eva_result *a, const eva_result *b)
{
    long i;
    assert_int_equal(a->n, b->n);
    assert_int_equal(a->failed, b->failed);
    assert_int_equal(a->steps, b->steps);
    assert_int_equal(a->rhs_evals, b->rhs_evals);
    assert_int_equal(a->ik_iterations, b->ik_iterations);
    for (i = 0; i < a->n; i++)
        assert_true(a->t[i] == b->t[i]);
    for (i = 0; i < a->n * a->nq; i++) {
        assert_true(a->q[i] == b->q[i]);
        assert_true(a->qd[i] == b->qd[i]);
        assert_true(a->qdd[i] == b->qdd[i]);
        assert_true(a->tau[i] == b->tau[i]);
    }
    for (i = 0; i < a->n * 3; i++)
        assert_true(a->pose[i] == b->pose[i]);
}

static void test_reused_data(void **state)
{
    eva_scenario a, b, kin, red;
    eva_result ra, rb, rx;
    eva_diag d;
    sim_data *fresh = sim_data_new(), *sd = sim_data_new();
    (void)state;
    assert_non_null(fresh);
    assert_non_null(sd);
    sim_result_init(&ra);
    sim_result_init(&rb);
    sim_result_init(&rx);
    compliant_scenario(&a, 150, 30);
    compliant_scenario(&b, 120, 25);
    b.traj.radius = 0.05;
    b.traj.period = 16;
    fixed_scenario(&kin, 0.1, 5, 0.01);
    fixed_scenario(&red, 0.1, 5, 0.01);
    red.joint[HIP].mode = EVA_MODE_DRIVEN;
    assert_int_equal(tu_run_data(fresh, &astro, &a, &ra, &d, NULL, NULL), 0);
    assert_true(ra.steps > 10);

    assert_int_equal(tu_run_data(sd, &astro, &a, &rb, &d, NULL, NULL), 0);
    assert_same_run(&ra, &rb);
    assert_int_equal(tu_run_data(sd, &astro, &b, &rx, &d, NULL, NULL), 0);
    assert_true(rx.steps != ra.steps || rx.q[rx.n * 6 - 6] != ra.q[ra.n * 6 - 6]);
    assert_int_equal(tu_run_data(sd, &astro, &kin, &rx, &d, NULL, NULL), 0);
    assert_int_equal(tu_run_data(sd, &astro, &red, &rx, &d, NULL, NULL), 0);
    assert_true(rx.integrated);
    assert_int_equal(tu_run_data(sd, &astro, &a, &rb, &d, NULL, NULL), 0);
    assert_same_run(&ra, &rb);
    /* and after B directly (same size: CVodeReInit) */
    assert_int_equal(tu_run_data(sd, &astro, &b, &rx, &d, NULL, NULL), 0);
    assert_int_equal(tu_run_data(sd, &astro, &a, &rb, &d, NULL, NULL), 0);
    assert_same_run(&ra, &rb);
    /* a run that fails midway leaves nothing behind either */
    b.joint[ANKLE].stiffness = 0;
    b.joint[ANKLE].damping = 0;
    b.traj.radius = 0.15;
    assert_int_equal(tu_run_data(sd, &astro, &b, &rx, &d, NULL, NULL), 1);
    assert_int_equal(tu_run_data(sd, &astro, &a, &rb, &d, NULL, NULL), 0);
    assert_same_run(&ra, &rb);
    sim_result_free(&ra);
    sim_result_free(&rb);
    sim_result_free(&rx);
    sim_data_free(fresh);
    sim_data_free(sd);
}

/* The astronaut with every mass and inertia times f (0: massless). */
static void scaled_model(eva_model *m, double f)
{
    eva_diag d;
    int k;
    *m = astro;
    for (k = 0; k < m->nbody; k++) {
        m->body[k].mass *= f;
        m->body[k].izz *= f;
    }
    assert_int_equal(eva_model_finish(m, &d), 0);
}

/* Degenerate models (issue 16). Kane's equations are linear in the masses
 * and inertias: a fixed run of the astronaut scaled by f has the same
 * motion and f times its torques, down to a massless one (no torque at
 * all). A compliant run is refused before it starts when its compliant
 * joints move no inertia (singular) or so little that the solver gives no
 * meaningful accelerations, naming the joint; a light model above that
 * runs and, its legs being light, moves like mode = fixed. */
static void test_degenerate_masses(void **state)
{
    static eva_model light;
    static const double scale[3] = {1e-12, 1e-6, 0.0};
    eva_scenario s;
    eva_result ref, r;
    eva_diag d;
    long i;
    int k;
    (void)state;
    sim_result_init(&ref);
    sim_result_init(&r);
    fixed_scenario(&s, 0.15, 10, 0.05);
    assert_int_equal(tu_run(&astro, &s, &ref, &d), 0);
    for (k = 0; k < 3; k++) {
        double f = scale[k], peak = 0.0, e = 0.0;
        scaled_model(&light, f);
        assert_int_equal(tu_run(&light, &s, &r, &d), 0);
        assert_int_equal(r.n, ref.n);
        for (i = 0; i < r.n * 6; i++) {
            assert_true(r.q[i] == ref.q[i]); /* the kinematics know no mass */
            peak = fmax(peak, fabs(ref.tau[i]));
            e = fmax(e, fabs(r.tau[i] - f * ref.tau[i]));
        }
        assert_true(e <= 1e-12 * f * peak);
    }
    /* compliant: massless and 1e-12 are refused at the joint's mode key */
    compliant_scenario(&s, 150, 30);
    s.joint[KNEE].mode_line = 7;
    s.joint[KNEE].mode_col = 8;
    scaled_model(&light, 0.0);
    assert_int_equal(tu_run(&light, &s, &r, &d), EVA_OUTCOME_INVALID);
    assert_non_null(strstr(d.msg, "key 'joint.shank.mode': compliant, but what joint 'shank' "
                                  "moves has no mass or inertia"));
    scaled_model(&light, 1e-12);
    assert_int_equal(tu_run(&light, &s, &r, &d), EVA_OUTCOME_INVALID);
    assert_non_null(strstr(d.msg, "key 'joint.thigh.mode': compliant, but joint 'thigh' moves "
                                  "only "));
    assert_non_null(strstr(d.msg, "mode = fixed"));
    assert_int_equal(d.line, 7);
    assert_int_equal(d.col, 8);
    /* 1e-6: runs; angles as with the legs fixed to 1e-4 deg, accelerations
     * to 1 deg/s^2 after the start (at t = 0 the legs are free: at rest,
     * their springs hold nothing yet) */
    scaled_model(&light, 1e-6);
    assert_int_equal(tu_run(&light, &s, &r, &d), 0);
    for (k = 0; k < 3; k++)
        s.joint[k].mode = EVA_MODE_FIXED;
    assert_int_equal(tu_run(&light, &s, &ref, &d), 0);
    assert_int_equal(r.n, ref.n);
    for (i = 6; i < r.n * 6; i++) {
        assert_true(fabs(r.q[i] - ref.q[i]) < 1e-4 * TXT_DEG);
        assert_true(fabs(r.qdd[i] - ref.qdd[i]) < 1.0 * TXT_DEG);
    }
    sim_result_free(&ref);
    sim_result_free(&r);
}

/* Two driven joints about the same point (a zero-length forearm) move the
 * endpoint alike in every posture: refused before the run, at the model's
 * body, naming both joints (here named after their bodies). */
static void test_zero_length_segment(void **state)
{
    static eva_model m;
    eva_scenario s;
    eva_result r;
    eva_diag d;
    int hand = eva_model_find_body(&astro, "hand");
    int forearm = eva_model_find_body(&astro, "forearm");
    (void)state;
    sim_result_init(&r);
    m = astro;
    m.body[forearm].btj[0] = m.body[forearm].btj[1] = 0.0;
    m.body[hand].itj[0] = m.body[hand].itj[1] = 0.0;
    assert_int_equal(eva_model_finish(&m, &d), 0);
    fixed_scenario(&s, 0.15, 10, 0.01);
    assert_int_equal(tu_run(&m, &s, &r, &d), EVA_OUTCOME_INVALID);
    assert_non_null(strstr(d.msg, "driven joints 'forearm' and 'hand' are at the same point in "
                                  "every posture"));
    assert_int_equal(d.line, m.body[hand].line);
    sim_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fixed_follows_circle),
        cmocka_unit_test(test_closed_form_matches_newton_run),
        cmocka_unit_test(test_compliant_closed_form_matches_newton),
        cmocka_unit_test(test_fixed_derivatives_consistent),
        cmocka_unit_test(test_fixed_power_balance),
        cmocka_unit_test(test_direction_mirror),
        cmocka_unit_test(test_too_few_driven),
        cmocka_unit_test(test_redundant),
        cmocka_unit_test(test_out_of_reach),
        cmocka_unit_test(test_singular_start),
        cmocka_unit_test(test_sample_times),
        cmocka_unit_test(test_sample_limit_exact),
        cmocka_unit_test(test_sample_limit_names_revolutions),
        cmocka_unit_test(test_spring_damper_closed_form),
        cmocka_unit_test(test_compliant_energy),
        cmocka_unit_test(test_stiff_limit),
        cmocka_unit_test(test_zero_path_rest),
        cmocka_unit_test(test_rtol_convergence),
        cmocka_unit_test(test_rest_start_tight_atol),
        cmocka_unit_test(test_stoppable),
        cmocka_unit_test(test_near_singular_compliant),
        cmocka_unit_test(test_compliant_needs_three),
        cmocka_unit_test(test_reused_data),
        cmocka_unit_test(test_degenerate_masses),
        cmocka_unit_test(test_zero_length_segment),
    };
    return cmocka_run_group_tests(tests, setup_model, NULL);
}

/* test_ik.c — inverse kinematics: round trips, minimum norm, reach. */
#include "testutil.h"

#include <string.h>

#include <sundials/sundials_dense.h>

#include "ik.h"
#include "kinematics.h"

/* A trunk pin (held) and a 3R arm; optional fourth arm joint. */
static void build_arm(eva_model *m, int four)
{
    eva_model_init(m);
    tu_add_link(m, "trunk", -1, 0, 0, 40, 2, -0.3); /* c.m. above the pin */
    {
        double btj[2] = {0, 0.15}, itj[2] = {0, 0.25};
        eva_model_add_body(m, "upper", 0, EVA_JOINT_PIN, 2, 0.02, btj, itj, NULL);
    }
    tu_add_link(m, "fore", 1, 0.3, 0.15, 1.3, 0.01, 0.12);
    tu_add_link(m, "hand", 2, 0.27, 0.12, 0.5, 0.001, 0.06);
    if (four)
        tu_add_link(m, "finger", 3, 0.12, 0.06, 0.1, 0.0001, 0.03);
    assert_int_equal(eva_model_finish(m, NULL), 0);
}

/* A random posture of build_arm's arm, bent clear of straight and folded
 * (to one side or, with flip, the other). */
static void arm_posture(uint64_t *rng, int flip, double qt[4])
{
    double bend = tu_rand(rng, 0.3, 2.5) * (flip ? -1.0 : 1.0);
    qt[0] = tu_rand(rng, -0.5, 0.5);
    qt[1] = tu_rand(rng, -1, 2.5);
    qt[2] = bend;
    qt[3] = tu_rand(rng, -0.8, 0.8);
}

static void test_round_trip(void **state)
{
    eva_model m;
    ik_problem pr;
    kin_pos kp;
    uint64_t rng = 4;
    int d[3] = {1, 2, 3}, trial, reached = 0;
    (void)state;
    build_arm(&m, 0);
    for (trial = 0; trial < 200; trial++) {
        double qt[4] = {0.2, tu_rand(&rng, -1, 2.5), tu_rand(&rng, 0.3, 2.5),
                        tu_rand(&rng, -0.8, 0.8)};
        double q[4], target[3], pose[3];
        int i;
        ik_status st;
        kin_positions(&m, qt, &kp);
        kin_body_pose(&kp, 3, target);
        for (i = 0; i < 4; i++)
            q[i] = qt[i] + (i ? tu_rand(&rng, -0.2, 0.2) : 0);
        ik_setup(&pr, &m, 3, d, 3, q);
        st = ik_solve(&m, &pr, target, q, &kp, NULL);
        assert_int_equal(st, IK_OK);
        kin_body_pose(&kp, 3, pose);
        assert_close(pose[0], target[0], 1e-11);
        assert_close(pose[1], target[1], 1e-11);
        assert_close(kin_wrap(pose[2] - target[2]), 0, 1e-11);
        assert_close(q[0], qt[0], 0); /* the held joint is untouched */
        /* same elbow branch as the truth: the unique solution */
        if (fabs(q[2] - qt[2]) < 1e-8)
            reached++;
    }
    assert_int_equal(reached, 200);
}

static void test_out_of_reach(void **state)
{
    eva_model m;
    ik_problem pr;
    kin_pos kp;
    int d[3] = {1, 2, 3};
    double q[4] = {0, 0.5, 1.0, 0}, target[3];
    (void)state;
    build_arm(&m, 0);
    kin_positions(&m, q, &kp);
    kin_body_pose(&kp, 3, target);
    target[0] += 2.0; /* two metres beyond: the arm is 0.75 m long */
    ik_setup(&pr, &m, 3, d, 3, q);
    assert_int_equal(ik_solve(&m, &pr, target, q, &kp, NULL), IK_OUT_OF_REACH);
    /* the arm stretched toward it: the elbow is the joint concerned */
    assert_int_equal(ik_singular_joint(&m, &pr, q), 2);
    /* far beyond (a kilometre, and 1e300 m): Newton's bounded steps leave
     * the arm bent, but the target is past the arm's span all the same */
    kin_body_pose(&kp, 3, target);
    target[0] += 1000.0;
    q[1] = 0;
    q[2] = 0.5;
    q[3] = 1.0;
    kin_positions(&m, q, &kp);
    assert_int_equal(ik_solve(&m, &pr, target, q, &kp, NULL), IK_OUT_OF_REACH);
    target[1] = 1e300;
    assert_int_equal(ik_solve(&m, &pr, target, q, &kp, NULL), IK_OUT_OF_REACH);
}

/* A straight elbow makes the arm singular, and the elbow is named. */
static void test_singular_elbow(void **state)
{
    eva_model m;
    ik_problem pr;
    kin_pos kp;
    int d[3] = {1, 2, 3};
    double q[4] = {0, 0.8, 0.0, 0.3}, J[12], b[3] = {0.01, 0, 0}, x[3], cond;
    (void)state;
    build_arm(&m, 0);
    ik_setup(&pr, &m, 3, d, 3, q);
    kin_positions(&m, q, &kp);
    kin_jacobian(&m, &kp, 3, J);
    assert_int_equal(ik_lsolve(&pr, J, 4, b, x, &cond), -1);
    assert_true(cond < 1e-7);
    assert_int_equal(ik_singular_joint(&m, &pr, q), 2);
    q[2] = 1.0;
    kin_positions(&m, q, &kp);
    kin_jacobian(&m, &kp, 3, J);
    assert_int_equal(ik_lsolve(&pr, J, 4, b, x, &cond), 0);
}

/* With four driven joints the rates solve J x = b with x orthogonal to
 * the null space: the minimum-norm solution. */
static void test_minimum_norm(void **state)
{
    eva_model m;
    ik_problem pr;
    kin_pos kp;
    int d[4] = {1, 2, 3, 4}, i, r;
    double q[5] = {0, 0.5, 1.2, -0.3, 0.4}, J[15], b[3] = {0.05, -0.02, 0.3}, x[4];
    double A[3][4], n[4], dot = 0, nn = 0, xn = 0;
    (void)state;
    build_arm(&m, 1);
    ik_setup(&pr, &m, 4, d, 4, q);
    kin_positions(&m, q, &kp);
    kin_jacobian(&m, &kp, 4, J);
    assert_int_equal(ik_lsolve(&pr, J, 5, b, x, NULL), 0);
    for (r = 0; r < 3; r++) {
        double s = 0;
        for (i = 0; i < 4; i++) {
            s += J[r * 5 + d[i]] * x[i];
            A[r][i] = J[r * 5 + d[i]] / (r < 2 ? pr.len : 1.0);
        }
        assert_close(s, b[r], 1e-12);
    }
    tu_null_vector(A, n);
    for (i = 0; i < 4; i++) {
        dot += x[i] * n[i];
        nn += n[i] * n[i];
        xn += x[i] * x[i];
    }
    assert_true(nn > 1e-12);
    assert_close(dot / sqrt(nn * xn), 0, 1e-10);
}

/* Weighted minimum norm: with weights w the rates still solve J x = b and
 * minimise sum w_j x_j^2, i.e. x is W-orthogonal to the null space
 * (sum w_j x_j n_j = 0); a heavier weight moves its joint less than the
 * plain minimum norm does. */
static void test_weighted_minimum_norm(void **state)
{
    eva_model m;
    ik_problem pr;
    kin_pos kp;
    int d[4] = {1, 2, 3, 4}, i, r;
    double q[5] = {0, 0.5, 1.2, -0.3, 0.4}, J[15], b[3] = {0.05, -0.02, 0.3}, x[4], x1[4];
    double wt[4] = {25, 1, 0.5, 2}, A[3][4], n[4], dot = 0, nn = 0, xn = 0;
    (void)state;
    build_arm(&m, 1);
    ik_setup(&pr, &m, 4, d, 4, q);
    kin_positions(&m, q, &kp);
    kin_jacobian(&m, &kp, 4, J);
    assert_int_equal(ik_lsolve(&pr, J, 5, b, x1, NULL), 0);
    ik_set_weights(&pr, wt);
    assert_int_equal(ik_lsolve(&pr, J, 5, b, x, NULL), 0);
    for (r = 0; r < 3; r++) {
        double s = 0;
        for (i = 0; i < 4; i++) {
            s += J[r * 5 + d[i]] * x[i];
            A[r][i] = J[r * 5 + d[i]];
        }
        assert_close(s, b[r], 1e-12);
    }
    tu_null_vector(A, n);
    for (i = 0; i < 4; i++) {
        dot += wt[i] * x[i] * n[i];
        nn += wt[i] * n[i] * n[i];
        xn += wt[i] * x[i] * x[i];
    }
    assert_true(nn > 1e-12);
    assert_close(dot / sqrt(nn * xn), 0, 1e-10);
    assert_true(fabs(x[0]) < fabs(x1[0]));
    /* the dual form agrees */
    {
        double xd[4], y[3];
        assert_int_equal(ik_lsolve_dual(&pr, J, 5, b, xd, y), 0);
        for (i = 0; i < 4; i++)
            assert_close(xd[i], x[i], 1e-12);
    }
}

/* The written-out 3x3 LU agrees with SUNDIALS' denseGETRF/GETRS on random
 * systems: diagonally dominated (pivot rows as given), with a pivot forced
 * away from the diagonal, unstructured, and small integers (ties in the
 * pivot search: the first largest wins, and exact zeros). The same pivots
 * and, being the same operations, the same factors bit for bit; the
 * reciprocal pivots are the factorisation's 1/pivot; the solve (multiplying
 * by them where GETRS divides) is within rounding of GETRS's and solves
 * the system. Every pivot pattern (the row of step 0, a swap at step 1 or
 * not) occurs. */
static void test_lu3_matches_sundials(void **state)
{
    uint64_t rng = 99;
    int trial, i, j, seen[3][2] = {{0}}, singular = 0;
    (void)state;
    for (trial = 0; trial < 4000; trial++) {
        double a[3][3], lu[3][3], *cols[3] = {lu[0], lu[1], lu[2]}, b[3], x[3], y[3];
        sunindextype piv[3];
        ik_lu3 f;
        int rc, perm[3] = {0, 1, 2};
        for (j = 0; j < 3; j++) {
            for (i = 0; i < 3; i++)
                a[j][i] = trial % 4 == 3 ? (double)(int)tu_rand(&rng, -2.99, 2.99)
                                         : tu_rand(&rng, -1.0, 1.0);
            b[j] = tu_rand(&rng, -5.0, 5.0);
        }
        if (trial % 4 == 1)
            for (j = 0; j < 3; j++)
                a[j][j] += j == 0 ? 0.0 : 2.5; /* dominant, pivot rows as given */
        else if (trial % 4 == 0)
            a[0][0] = 1e-3 * a[0][0]; /* the first pivot must come from below */
        memcpy(lu, a, sizeof lu);
        rc = SUNDlsMat_denseGETRF(cols, 3, 3, piv);
        if (rc != 0) { /* a zero pivot: singular for both */
            assert_true(ik_lu3_factor((const double(*)[3])a, &f) == 0.0);
            singular++;
            continue;
        }
        assert_true(ik_lu3_factor((const double(*)[3])a, &f) > 0.0);
        for (j = 0; j < 3; j++) {
            int t;
            assert_int_equal(f.piv[j], (int)piv[j]);
            for (i = 0; i < 3; i++)
                assert_true(f.lu[j][i] == lu[j][i]);
            assert_true(f.rpiv[j] == 1.0 / lu[j][j]);
            t = perm[j]; /* the swaps one after the other */
            perm[j] = perm[piv[j]];
            perm[piv[j]] = t;
        }
        for (j = 0; j < 3; j++)
            assert_int_equal(f.perm[j], perm[j]);
        seen[piv[0]][piv[1] == 2]++;
        memcpy(x, b, sizeof x);
        memcpy(y, b, sizeof y);
        SUNDlsMat_denseGETRS(cols, 3, piv, x);
        ik_lu3_solve(&f, y);
        for (i = 0; i < 3; i++) {
            double r = -b[i], scale = fabs(b[i]);
            assert_close(y[i], x[i], 1e-12 * (1.0 + fabs(x[i])));
            for (j = 0; j < 3; j++) {
                r += a[j][i] * y[j];
                scale += fabs(a[j][i] * y[j]);
            }
            assert_close(r, 0.0, 1e-14 * scale);
        }
    }
    for (i = 0; i < 3; i++)
        for (j = 0; j < 2; j++)
            assert_true(seen[i][j] > 0);
    assert_true(singular > 0); /* the integer matrices include singular ones */
    {
        /* an exactly singular matrix is reported as such */
        double a[3][3] = {{1, 2, 3}, {2, 4, 6}, {0, 1, 1}};
        ik_lu3 f;
        assert_true(ik_lu3_factor((const double(*)[3])a, &f) == 0.0);
    }
}

/* A known inverse: A (det 1, integer inverse) pivots off the diagonal at
 * both steps (rows 0 and 2 swapped, then 1 and 2) and none of its pivots
 * (-5, -11/5, 1/11) has an exact reciprocal. Solving for the unit vectors
 * gives the columns of A^-1 to rounding; any reciprocal pivot taken from
 * the wrong entry, or before the swap, or not the reciprocal, misses by
 * far more. Column-major: a[j] is column j of A. */
static void test_lu3_known_inverse(void **state)
{
    const double A[3][3] = {{-4, 1, -2}, {-2, 1, -1}, {-5, 4, -3}}; /* rows */
    const double inv[3][3] = {{1, -5, 1}, {-1, 2, 0}, {-3, 11, -2}}; /* rows */
    double a[3][3];
    ik_lu3 f;
    int i, j, k;
    (void)state;
    for (j = 0; j < 3; j++)
        for (i = 0; i < 3; i++)
            a[j][i] = A[i][j];
    assert_true(ik_lu3_factor((const double(*)[3])a, &f) > 0.0);
    assert_int_equal(f.piv[0], 2);
    assert_int_equal(f.piv[1], 2);
    assert_close(f.lu[0][0], -5.0, 0);
    assert_close(f.lu[1][1], -11.0 / 5.0, 1e-15);
    assert_close(f.lu[2][2], 1.0 / 11.0, 1e-15);
    for (k = 0; k < 3; k++)
        assert_close(f.rpiv[k] * f.lu[k][k], 1.0, 2.3e-16);
    assert_close(f.cond, (1.0 / 11.0) / 5.0, 1e-15); /* smallest over largest |pivot| */
    for (k = 0; k < 3; k++) {
        double e[3] = {0, 0, 0};
        e[k] = 1.0;
        ik_lu3_solve(&f, e);
        for (i = 0; i < 3; i++)
            assert_close(e[i], inv[i][k], 1e-13);
    }
}

/* The arm's factorisation solves its system: ik_fsolve's rates satisfy
 * J_D x = b (the unscaled Jacobian, an independent check of the scaling
 * by 1/len and the weights), ik_fsolve_n gives ik_fsolve's values bit for
 * bit for each right-hand side, and 1/len is the reciprocal of len. */
static void test_fsolve_residual(void **state)
{
    eva_model m;
    ik_problem pr;
    ik_factor fac;
    kin_pos kp;
    uint64_t rng = 31;
    int d[3] = {1, 2, 3}, trial, i, k, r;
    const double wt[3] = {4.0, 1.0, 0.25};
    (void)state;
    build_arm(&m, 0);
    for (trial = 0; trial < 200; trial++) {
        double q[4], J[12], b[4][3], x[4][EVA_MAX_BODIES], xn[4][EVA_MAX_BODIES];
        arm_posture(&rng, trial % 2, q);
        ik_setup(&pr, &m, 3, d, 3, q);
        assert_true(pr.inv_len == 1.0 / pr.len);
        if (trial % 3 == 2)
            ik_set_weights(&pr, wt);
        kin_positions(&m, q, &kp);
        kin_jacobian(&m, &kp, 3, J);
        assert_int_equal(ik_factorise(&pr, J, 4, &fac), 0);
        for (k = 0; k < 4; k++) {
            for (r = 0; r < 3; r++)
                b[k][r] = tu_rand(&rng, -2.0, 2.0);
            assert_int_equal(ik_fsolve(&pr, &fac, b[k], x[k]), 0);
            for (r = 0; r < 3; r++) {
                double s = -b[k][r], scale = fabs(b[k][r]);
                for (i = 0; i < 3; i++) {
                    s += J[r * 4 + d[i]] * x[k][i];
                    scale += fabs(J[r * 4 + d[i]] * x[k][i]);
                }
                assert_close(s, 0.0, 1e-14 * scale);
            }
        }
        assert_int_equal(ik_fsolve_n(&pr, &fac, 4, (const double(*)[3])b, xn), 0);
        for (k = 0; k < 4; k++)
            assert_memory_equal(xn[k], x[k], 3 * sizeof(double));
    }
}

/* The closed form for three driven pins agrees with Newton to 1e-12 from
 * the same start (the "upper" pin's body hangs off the trunk with an
 * offset, so u, v and e are not along the links' axes), reaches the
 * target, keeps the elbow's side; out of reach and a straight elbow are
 * declined with q untouched. The driven joints are given out of order
 * ({3, 1, 2}): the closed form sorts them from ground outward. */
static void test_closed_form_matches_newton(void **state)
{
    eva_model m;
    ik_problem pr;
    kin_pos kp;
    uint64_t rng = 17;
    int d[3] = {3, 1, 2}, trial, i;
    (void)state;
    build_arm(&m, 0);
    for (trial = 0; trial < 400; trial++) {
        double qt[4];
        arm_posture(&rng, trial % 2, qt);
        double q[4], qc[4], qn[4], target[3], pose[3];
        kin_positions(&m, qt, &kp);
        kin_body_pose(&kp, 3, target);
        for (i = 0; i < 4; i++)
            q[i] = qt[i] + (i ? tu_rand(&rng, -0.2, 0.2) : 0);
        ik_setup(&pr, &m, 3, d, 3, q);
        memcpy(qc, q, sizeof q);
        memcpy(qn, q, sizeof q);
        kin_positions(&m, qc, &kp);
        assert_int_equal(ik_closed_form(&m, &pr, target, NULL, qc, &kp), 0);
        assert_int_equal(ik_solve(&m, &pr, target, qn, &kp, NULL), IK_OK);
        /* Newton stops within its tolerance (1e-12 of the scaled residual);
         * a second call polishes its answer to rounding level */
        assert_int_equal(ik_solve(&m, &pr, target, qn, &kp, NULL), IK_OK);
        for (i = 0; i < 4; i++)
            assert_close(qc[i], qn[i], 1e-12);
        assert_true(qc[0] == q[0]); /* the held joint is untouched */
        {
            /* given the target angle's cos and sin (what runs pass) */
            double qs[4], tcs[2] = {cos(target[2]), sin(target[2])};
            memcpy(qs, q, sizeof q);
            kin_positions(&m, qs, &kp);
            assert_int_equal(ik_closed_form(&m, &pr, target, tcs, qs, &kp), 0);
            for (i = 0; i < 4; i++)
                assert_close(qs[i], qn[i], 1e-12);
        }
        kin_positions(&m, qc, &kp);
        kin_body_pose(&kp, 3, pose);
        assert_close(pose[0], target[0], 1e-12);
        assert_close(pose[1], target[1], 1e-12);
        assert_close(kin_wrap(pose[2] - target[2]), 0, 1e-12);
        /* and checked: ik_solve_closed accepts it as one iteration */
        {
            int its = -1;
            memcpy(qc, q, sizeof q);
            kin_positions(&m, qc, &kp);
            assert_int_equal(ik_solve_closed(&m, &pr, target, qc, &kp, &its), IK_OK);
            assert_int_equal(its, 1);
            for (i = 0; i < 4; i++)
                assert_close(qc[i], qn[i], 1e-12);
        }
    }
    {
        /* out of reach: declined, q as it was */
        double q[4] = {0, 0.5, 1.0, 0.2}, q0[4], far[3] = {5, 5, 0};
        memcpy(q0, q, sizeof q);
        kin_positions(&m, q, &kp);
        assert_int_equal(ik_closed_form(&m, &pr, far, NULL, q, &kp), -1);
        assert_memory_equal(q, q0, sizeof q);
        /* straight elbow: which side to bend to is Newton's business */
        q[2] = 0.0;
        kin_positions(&m, q, &kp);
        kin_body_pose(&kp, 3, far);
        far[0] -= 0.05;
        memcpy(q0, q, sizeof q);
        assert_int_equal(ik_closed_form(&m, &pr, far, NULL, q, &kp), -1);
        assert_memory_equal(q, q0, sizeof q);
    }
}

/* The arm's base (the trunk) turns under the arm, which rides on it:
 * ik_solve_closed_moved from the positions before the turn (the arm's) and
 * after it (the trunk's) gives ik_solve_closed's angles from the positions
 * after the turn to rounding (the target moved into the base's old frame:
 * 1e-14 rad is some fifty roundings), as one iteration, and leaves kp as
 * kin_positions gives it bit for bit; out of reach it declines with q as
 * it was, kp current all the same. */
static void test_closed_form_moved_base(void **state)
{
    eva_model m;
    ik_problem pr;
    kin_pos kp, ref;
    ik_base was;
    uint64_t rng = 23;
    int d[3] = {1, 2, 3}, trial, i, k, its;
    (void)state;
    build_arm(&m, 0);
    for (trial = 0; trial < 400; trial++) {
        double qt[4];
        arm_posture(&rng, trial % 2, qt);
        double q[4], qm[4], target[3];
        kin_positions(&m, qt, &kp);
        kin_body_pose(&kp, 3, target);
        for (i = 1; i < 4; i++)
            q[i] = qt[i] + tu_rand(&rng, -0.2, 0.2);
        q[0] = qt[0] + tu_rand(&rng, -0.3, 0.3); /* the trunk before the turn */
        ik_setup(&pr, &m, 3, d, 3, q);
        assert_int_equal(pr.base, 0);
        kin_positions(&m, q, &kp);
        ik_base_save(&pr, &kp, &was);
        q[0] = qt[0]; /* the turn: the trunk's positions anew, the arm's as they were */
        kin_positions_bodies(&m, q, 1, &kp);
        memcpy(qm, q, sizeof q);
        {
            /* with the target angle's cos and sin given (turned into the
             * base's old frame as the target is): the same angles */
            double qs[4], tcs[2] = {cos(target[2]), sin(target[2])};
            kin_pos ks = kp;
            memcpy(qs, q, sizeof q);
            assert_int_equal(ik_solve_closed_moved(&m, &pr, target, tcs, &was, qs, &ks, &its),
                             IK_OK);
            assert_int_equal(ik_solve_closed_moved(&m, &pr, target, NULL, &was, qm, &kp, &its),
                             IK_OK);
            for (i = 0; i < 4; i++)
                assert_close(qs[i], qm[i], 1e-14);
        }
        assert_int_equal(its, 1);
        kin_positions(&m, q, &ref);
        assert_int_equal(ik_solve_closed(&m, &pr, target, q, &ref, &its), IK_OK);
        for (i = 0; i < 4; i++)
            assert_close(qm[i], q[i], 1e-14);
        kin_positions(&m, qm, &ref);
        for (k = 0; k < m.nbody; k++) {
            assert_true(kp.theta[k] == ref.theta[k]);
            for (i = 0; i < 2; i++) {
                assert_true(kp.com[k][i] == ref.com[k][i]);
                assert_true(kp.jp[k][i] == ref.jp[k][i]);
                assert_true(kp.cs[k][i] == ref.cs[k][i]);
            }
        }
    }
    {
        double q[4] = {0.1, 0.5, 1.0, 0.2}, q0[4], far[3] = {5, 5, 0};
        kin_positions(&m, q, &kp);
        ik_base_save(&pr, &kp, &was);
        q[0] = -0.2;
        kin_positions_bodies(&m, q, 1, &kp);
        memcpy(q0, q, sizeof q);
        assert_int_equal(ik_solve_closed_moved(&m, &pr, far, NULL, &was, q, &kp, &its),
                         IK_NO_CONVERGENCE);
        assert_int_equal(its, 0);
        assert_memory_equal(q, q0, sizeof q);
        kin_positions(&m, q, &ref);
        for (k = 0; k < m.nbody; k++)
            assert_true(kp.com[k][0] == ref.com[k][0] && kp.com[k][1] == ref.com[k][1]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_out_of_reach),
        cmocka_unit_test(test_singular_elbow),
        cmocka_unit_test(test_minimum_norm),
        cmocka_unit_test(test_weighted_minimum_norm),
        cmocka_unit_test(test_lu3_matches_sundials),
        cmocka_unit_test(test_lu3_known_inverse),
        cmocka_unit_test(test_fsolve_residual),
        cmocka_unit_test(test_closed_form_matches_newton),
        cmocka_unit_test(test_closed_form_moved_base),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

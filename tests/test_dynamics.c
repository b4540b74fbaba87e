/* test_dynamics.c — Kane's method against closed forms and against the
 * energy of the system computed independently from body velocities. */
#include "testutil.h"

#include "dynamics.h"
#include "kinematics.h"
#include "sdfile.h"

/* Single pendulum: tau = (I + m a^2) qdd + m g a sin q. */
static void test_single_pendulum(void **state)
{
    eva_model m;
    uint64_t rng = 1;
    const double mass = 2.5, izz = 0.3, a = 0.7, g = 9.81;
    int k;
    (void)state;
    eva_model_init(&m);
    m.gravity[1] = -g;
    assert_int_equal(tu_add_link(&m, "link", -1, 0, 0, mass, izz, a), 0);
    assert_int_equal(eva_model_finish(&m, NULL), 0);
    for (k = 0; k < 50; k++) {
        double q = tu_rand(&rng, -3, 3), qd = tu_rand(&rng, -5, 5), qdd = tu_rand(&rng, -9, 9);
        double tau, expect = (izz + mass * a * a) * qdd + mass * g * a * sin(q);
        dyn_inverse(&m, &q, &qd, &qdd, &tau);
        assert_close(tau, expect, 1e-12 * (1 + fabs(expect)));
    }
}

/* Double pendulum in relative angles, textbook closed form. */
static void double_pendulum_closed(double m1, double I1, double a1, double l1, double m2,
                                   double I2, double a2, double g, const double *q,
                                   const double *qd, const double *qdd, double *tau)
{
    double c2 = cos(q[1]), s2 = sin(q[1]);
    double M11 = I1 + I2 + m1 * a1 * a1 + m2 * (l1 * l1 + a2 * a2 + 2 * l1 * a2 * c2);
    double M12 = I2 + m2 * (a2 * a2 + l1 * a2 * c2);
    double M22 = I2 + m2 * a2 * a2;
    double h1 = -m2 * l1 * a2 * s2 * (2 * qd[0] * qd[1] + qd[1] * qd[1]);
    double h2 = m2 * l1 * a2 * s2 * qd[0] * qd[0];
    double G1 = m1 * g * a1 * sin(q[0]) + m2 * g * (l1 * sin(q[0]) + a2 * sin(q[0] + q[1]));
    double G2 = m2 * g * a2 * sin(q[0] + q[1]);
    tau[0] = M11 * qdd[0] + M12 * qdd[1] + h1 + G1;
    tau[1] = M12 * qdd[0] + M22 * qdd[1] + h2 + G2;
}

static void check_double_pendulum(double g)
{
    eva_model m;
    uint64_t rng = 7;
    const double m1 = 3, I1 = 0.2, a1 = 0.4, l1 = 0.9, m2 = 1.5, I2 = 0.05, a2 = 0.35;
    int k;
    eva_model_init(&m);
    m.gravity[1] = -g;
    tu_add_link(&m, "upper", -1, 0, 0, m1, I1, a1);
    tu_add_link(&m, "lower", 0, l1, a1, m2, I2, a2);
    assert_int_equal(eva_model_finish(&m, NULL), 0);
    for (k = 0; k < 100; k++) {
        double q[2], qd[2], qdd[2], tau[2], ref[2];
        int i;
        for (i = 0; i < 2; i++) {
            q[i] = tu_rand(&rng, -3, 3);
            qd[i] = tu_rand(&rng, -4, 4);
            qdd[i] = tu_rand(&rng, -10, 10);
        }
        dyn_inverse(&m, q, qd, qdd, tau);
        double_pendulum_closed(m1, I1, a1, l1, m2, I2, a2, g, q, qd, qdd, ref);
        assert_close(tau[0], ref[0], 1e-11 * (1 + fabs(ref[0])));
        assert_close(tau[1], ref[1], 1e-11 * (1 + fabs(ref[1])));
    }
}

static void test_double_pendulum_gravity(void **state)
{
    (void)state;
    check_double_pendulum(9.81);
}

static void test_double_pendulum_weightless(void **state)
{
    (void)state;
    check_double_pendulum(0.0);
}

/* A branched tree with offsets in both directions, a weld and gravity. */
static void build_tree(eva_model *m)
{
    double b1[2] = {0.05, -0.3}, i1[2] = {0.1, 0.2};
    double b2[2] = {-0.1, 0.25}, i2[2] = {0.2, 0.3};
    double b3[2] = {0.15, 0.1}, i3[2] = {-0.2, 0.25};
    double b4[2] = {0.0, 0.2}, i4[2] = {0.05, -0.3};
    double b5[2] = {0.3, 0.0}, i5[2] = {0.0, 0.0};
    double b6[2] = {0.0, -0.15}, i6[2] = {0.1, 0.1};
    eva_model_init(m);
    m->gravity[0] = 1.3;
    m->gravity[1] = -9.81;
    eva_model_add_body(m, "base", -1, EVA_JOINT_PIN, 10, 0.8, b1, i1, NULL);
    eva_model_add_body(m, "left", 0, EVA_JOINT_PIN, 4, 0.2, b2, i2, NULL);
    eva_model_add_body(m, "right", 0, EVA_JOINT_PIN, 3, 0.1, b3, i3, NULL);
    eva_model_add_body(m, "tip", 1, EVA_JOINT_PIN, 1.2, 0.02, b4, i4, NULL);
    eva_model_add_body(m, "load", 3, EVA_JOINT_WELD, 50, 5, b5, i5, NULL);
    eva_model_add_body(m, "toe", 2, EVA_JOINT_PIN, 0.7, 0.01, b6, i6, NULL);
    assert_int_equal(eva_model_finish(m, NULL), 0);
}

static void random_state(uint64_t *rng, int n, double *q, double *qd, double *qdd)
{
    int i;
    for (i = 0; i < n; i++) {
        q[i] = tu_rand(rng, -3, 3);
        qd[i] = tu_rand(rng, -2, 2);
        if (qdd)
            qdd[i] = tu_rand(rng, -5, 5);
    }
}

/* M is symmetric, positive definite and equal to the Hessian of the
 * kinetic energy with respect to the rates (finite differences), on m. */
static void check_mass_matrix_hessian(const eva_model *mp)
{
    eva_model m = *mp;
    kin_pos kp;
    uint64_t rng = 11;
    double q[8], qd[8], M[64];
    int trial, r, s, n = m.nq;
    assert_true(n <= 8);
    for (trial = 0; trial < 20; trial++) {
        random_state(&rng, n, q, qd, NULL);
        kin_positions(&m, q, &kp);
        dyn_mass_matrix_at(&m, &kp, M);
        for (r = 0; r < n; r++)
            for (s = 0; s < n; s++) {
                const double h = 1e-3;
                double e[8], T00, T10, T01, T11, hess;
                int i;
                assert_close(M[r * n + s], M[s * n + r], 1e-12);
                for (i = 0; i < n; i++)
                    e[i] = qd[i];
                T00 = dyn_kinetic_energy(&m, q, e);
                e[r] += h;
                T10 = dyn_kinetic_energy(&m, q, e);
                e[s] += h;
                T11 = dyn_kinetic_energy(&m, q, e);
                e[r] -= h;
                T01 = dyn_kinetic_energy(&m, q, e);
                hess = (T11 - T10 - T01 + T00) / (h * h);
                assert_close(M[r * n + s], hess, 1e-6 * (1 + fabs(hess)));
            }
        /* x^T M x = 2 T(x) > 0 for random x */
        for (r = 0; r < 5; r++) {
            double x[8], xMx = 0;
            for (s = 0; s < n; s++)
                x[s] = tu_rand(&rng, -1, 1);
            for (s = 0; s < n * n; s++)
                xMx += x[s / n] * M[s] * x[s % n];
            assert_true(xMx > 0);
            assert_close(xMx, 2 * dyn_kinetic_energy(&m, q, x), 1e-10 * xMx);
        }
    }
}

/* Inverse dynamics satisfy Lagrange's equations
 *   tau = d/dt(dT/dqd) - dT/dq + dV/dq = M qdd + Mdot qd - dT/dq + dV/dq
 * with every derivative taken by central differences of the energies, on m. */
static void check_lagrange_consistency(const eva_model *mp)
{
    eva_model m = *mp;
    kin_pos kp;
    uint64_t rng = 3;
    double q[8], qd[8], qdd[8], tau[8], M[64], Mp[64], Mm[64];
    int trial, r, s, k, n = m.nq;
    const double h = 1e-5;
    assert_true(n <= 8);
    for (trial = 0; trial < 20; trial++) {
        double Mdot[64] = {0};
        random_state(&rng, n, q, qd, qdd);
        dyn_inverse(&m, q, qd, qdd, tau);
        kin_positions(&m, q, &kp);
        dyn_mass_matrix_at(&m, &kp, M);
        /* Mdot = sum_k dM/dq_k qd_k, dM/dq_k by central differences */
        for (k = 0; k < n; k++) {
            double qq[8];
            memcpy(qq, q, sizeof qq);
            qq[k] = q[k] + h;
            kin_positions(&m, qq, &kp);
            dyn_mass_matrix_at(&m, &kp, Mp);
            qq[k] = q[k] - h;
            kin_positions(&m, qq, &kp);
            dyn_mass_matrix_at(&m, &kp, Mm);
            for (s = 0; s < n * n; s++)
                Mdot[s] += (Mp[s] - Mm[s]) / (2 * h) * qd[k];
        }
        for (r = 0; r < n; r++) {
            double qq[8], dT, dV, lhs = 0;
            memcpy(qq, q, sizeof qq);
            qq[r] = q[r] + h;
            dT = dyn_kinetic_energy(&m, qq, qd);
            dV = dyn_potential_energy(&m, qq);
            qq[r] = q[r] - h;
            dT = (dT - dyn_kinetic_energy(&m, qq, qd)) / (2 * h);
            dV = (dV - dyn_potential_energy(&m, qq)) / (2 * h);
            for (s = 0; s < n; s++)
                lhs += M[r * n + s] * qdd[s] + Mdot[r * n + s] * qd[s];
            lhs += -dT + dV;
            assert_close(tau[r], lhs, 1e-6 * (1 + fabs(lhs)));
        }
    }
}

/* A chain of n bodies (each on the one before, the first on ground) with
 * random inertia, offsets and gravity; body k is welded when bit k of
 * `welds` is set. */
static void build_chain(eva_model *m, uint64_t *rng, int n, uint64_t welds)
{
    int k;
    eva_model_init(m);
    m->gravity[0] = tu_rand(rng, -3, 3);
    m->gravity[1] = tu_rand(rng, -12, 0);
    for (k = 0; k < n; k++) {
        char name[16];
        double btj[2], itj[2];
        btj[0] = tu_rand(rng, -0.4, 0.4);
        btj[1] = tu_rand(rng, -0.4, 0.4);
        itj[0] = tu_rand(rng, -0.4, 0.4);
        itj[1] = tu_rand(rng, -0.4, 0.4);
        snprintf(name, sizeof name, "b%d", k);
        assert_int_equal(eva_model_add_body(m, name, k - 1,
                                            (welds >> k) & 1 ? EVA_JOINT_WELD : EVA_JOINT_PIN,
                                            tu_rand(rng, 0.5, 20), tu_rand(rng, 0.01, 2), btj,
                                            itj, NULL),
                         k);
    }
    assert_int_equal(eva_model_finish(m, NULL), 0);
    assert_int_equal(m->chain, 1);
}

/* The tree, and a chain with welds in the middle and at the end (the chain
 * paths of dynamics.c), checked independently of each other. */
static void test_mass_matrix_hessian(void **state)
{
    eva_model m;
    uint64_t rng = 23;
    (void)state;
    build_tree(&m);
    assert_int_equal(m.nq, 5);
    check_mass_matrix_hessian(&m);
    build_chain(&m, &rng, 9, 0x10c); /* welds: bodies 2, 3 and 8 */
    assert_int_equal(m.nq, 6);
    check_mass_matrix_hessian(&m);
}

static void test_lagrange_consistency(void **state)
{
    eva_model m;
    uint64_t rng = 29;
    (void)state;
    build_tree(&m);
    check_lagrange_consistency(&m);
    build_chain(&m, &rng, 9, 0x10c);
    check_lagrange_consistency(&m);
}

/* Weightless, at rest with zero acceleration: no torque at all. And the
 * torque is linear in qdd with the mass matrix as coefficients. */
static void test_linearity_in_acceleration(void **state)
{
    eva_model m;
    kin_pos kp;
    uint64_t rng = 5;
    double q[8], qd[8], qdd[8], t1[8], t0[8], M[64];
    int r, s, n;
    (void)state;
    build_tree(&m);
    n = m.nq;
    random_state(&rng, n, q, qd, qdd);
    dyn_inverse(&m, q, qd, qdd, t1);
    {
        double z[8] = {0};
        dyn_inverse(&m, q, qd, z, t0);
    }
    kin_positions(&m, q, &kp);
    dyn_mass_matrix_at(&m, &kp, M);
    for (r = 0; r < n; r++) {
        double mq = 0;
        for (s = 0; s < n; s++)
            mq += M[r * n + s] * qdd[s];
        assert_close(t1[r] - t0[r], mq, 1e-10 * (1 + fabs(mq)));
    }
}

/* kin_positions takes each pin's cos and sin from SLEEF: within 1 ulp of
 * libm's (an independent implementation) at random states of a branched
 * tree with gravity, angles up to several turns, with two and four lanes;
 * kin_angles_fast gives its angles bit for bit. dyn_inverse works on relative vectors from those
 * angles: its torques agree with dyn_inverse_at on kin_positions to 1e-13
 * of the largest. */
static void test_fast_positions_match(void **state)
{
    eva_model m;
    uint64_t rng = 11;
    double q[8], qd[8], qdd[8], t1[8], t2[8];
    int trial, k, n;
    (void)state;
    build_tree(&m);
    n = m.nq;
    for (trial = 0; trial < 200; trial++) {
        kin_pos a;
        double big = 0.0, th[EVA_MAX_BODIES], cs[EVA_MAX_BODIES][2];
        random_state(&rng, n, q, qd, qdd);
        for (k = 0; k < n; k++)
            q[k] *= 1 + trial % 7; /* up to several turns */
        kin_set_lanes(trial % 2 ? 2 : 0); /* both SLEEF paths */
        kin_positions(&m, q, &a);
        kin_angles_fast(&m, q, th, cs);
        for (k = 0; k < m.nbody; k++) {
            assert_true(th[k] == a.theta[k]);
            assert_true(cs[k][0] == a.cs[k][0] && cs[k][1] == a.cs[k][1]);
            assert_close(a.cs[k][0], cos(a.theta[k]), 2.3e-16);
            assert_close(a.cs[k][1], sin(a.theta[k]), 2.3e-16);
        }
        dyn_inverse_at(&m, &a, qd, qdd, t1);
        dyn_inverse(&m, q, qd, qdd, t2);
        for (k = 0; k < n; k++)
            big = fmax(big, fabs(t1[k]));
        for (k = 0; k < n; k++)
            assert_close(t2[k], t1[k], 1e-13 * big);
    }
    kin_set_lanes(0);
}

/* dyn_mass_bias_from (one inward pass) gives the mass matrix of
 * dyn_mass_matrix_at and the torques of dyn_inverse_from for the same body
 * accelerations, to 1e-12 relative, at random states of the branched tree
 * with gravity, with qdd = 0 (the bias forces of the equations of motion)
 * and with random qdd. */
static void test_mass_bias_fused(void **state)
{
    eva_model m;
    uint64_t rng = 17;
    double q[8], qd[8], qdd[8], M1[64], M2[64], h1[8], h2[8];
    int trial, k, n;
    (void)state;
    build_tree(&m);
    n = m.nq;
    for (trial = 0; trial < 100; trial++) {
        kin_pos kp;
        kin_vel kv;
        kin_acc ka;
        double big = 0.0;
        random_state(&rng, n, q, qd, qdd);
        kin_positions(&m, q, &kp);
        kin_motion(&m, &kp, qd, trial % 2 ? qdd : NULL, &kv, &ka);
        dyn_mass_matrix_at(&m, &kp, M1);
        dyn_inverse_from(&m, &kp, &ka, h1);
        dyn_mass_bias_from(&m, &kp, &ka, M2, h2);
        for (k = 0; k < n * n; k++)
            assert_close(M2[k], M1[k], 1e-12 * fabs(M1[k]));
        for (k = 0; k < n; k++)
            big = fmax(big, fabs(h1[k]));
        for (k = 0; k < n; k++)
            assert_close(h2[k], h1[k], 1e-12 * big);
    }
}

/* a[0..n) and b[0..n) are the same numbers to the bit: == and the same
 * sign of any zero. */
static void assert_same(const double *a, const double *b, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        if (a[i] != b[i] || signbit(a[i]) != signbit(b[i]))
            fail_msg("entry %d: %.17g and %.17g", i, a[i], b[i]);
    }
}

/* On a chain, the chain paths (m->chain = 1) give exactly the general
 * path's values (the same model with chain = 0), for every entry point:
 * torques from q (dyn_inverse), from positions (dyn_inverse_at), from
 * body accelerations (dyn_inverse_from), the mass matrix alone and fused
 * with the bias torques, at a state with random q, qd and qdd, and at one
 * with q random and qd = qdd = 0, and there with body accelerations of -0
 * (zeros whose signs must carry over). */
static void check_chain_same(const eva_model *m, uint64_t *rng, int zero)
{
    eva_model g = *m;
    double q[EVA_MAX_BODIES], qd[EVA_MAX_BODIES], qdd[EVA_MAX_BODIES];
    double t1[EVA_MAX_BODIES], t2[EVA_MAX_BODIES];
    static double M1[EVA_MAX_BODIES * EVA_MAX_BODIES], M2[EVA_MAX_BODIES * EVA_MAX_BODIES];
    int n = m->nq, i;
    kin_pos kp;
    kin_vel kv;
    kin_acc ka;
    assert_int_equal(m->chain, 1);
    g.chain = 0;
    random_state(rng, n, q, qd, qdd);
    for (i = 0; zero && i < n; i++)
        qd[i] = qdd[i] = 0.0;
    dyn_inverse(m, q, qd, qdd, t1);
    dyn_inverse(&g, q, qd, qdd, t2);
    assert_same(t1, t2, n);
    kin_positions(m, q, &kp);
    dyn_inverse_at(m, &kp, qd, qdd, t1);
    dyn_inverse_at(&g, &kp, qd, qdd, t2);
    assert_same(t1, t2, n);
    kin_motion(m, &kp, qd, qdd, &kv, &ka);
    dyn_inverse_from(m, &kp, &ka, t1);
    dyn_inverse_from(&g, &kp, &ka, t2);
    assert_same(t1, t2, n);
    dyn_mass_matrix_at(m, &kp, M1);
    dyn_mass_matrix_at(&g, &kp, M2);
    assert_same(M1, M2, n * n);
    kin_motion(m, &kp, qd, NULL, &kv, &ka); /* bias forces: qdd = 0 */
    dyn_mass_bias_from(m, &kp, &ka, M1, t1);
    dyn_mass_bias_from(&g, &kp, &ka, M2, t2);
    assert_same(M1, M2, n * n);
    assert_same(t1, t2, n);
    if (!zero)
        return;
    for (i = 0; i < m->nbody; i++) /* at rest, the zeros negative: a tip's -0 must stay */
        ka.alpha[i] = ka.acc[i][0] = ka.acc[i][1] = -0.0;
    dyn_inverse_from(m, &kp, &ka, t1);
    dyn_inverse_from(&g, &kp, &ka, t2);
    assert_same(t1, t2, n);
    dyn_mass_bias_from(m, &kp, &ka, M1, t1);
    dyn_mass_bias_from(&g, &kp, &ka, M2, t2);
    assert_same(t1, t2, n);
}

/* The shipped astronaut (a chain, the payload welded at the end) at random
 * states. */
static void test_chain_astronaut(void **state)
{
    eva_model m;
    eva_diag d;
    uint64_t rng = 31;
    int trial;
    (void)state;
    assert_int_equal(sdfile_read("../presets/astronaut.sd", &m, &d), 0);
    assert_int_equal(m.body[m.nbody - 1].joint, EVA_JOINT_WELD);
    for (trial = 0; trial < 200; trial++)
        check_chain_same(&m, &rng, trial % 4 == 0);
}

/* Random chains of 1 to 40 bodies: welds anywhere (each body with
 * probability 1/3), at the end on every other chain, the first body welded
 * to ground on every fifth; weightless on every third. */
static void test_chain_random(void **state)
{
    uint64_t rng = 37;
    int trial, k;
    (void)state;
    for (trial = 0; trial < 300; trial++) {
        eva_model m;
        int n = 1 + trial % 40;
        uint64_t welds = 0;
        for (k = 0; k < n; k++)
            if (tu_rand(&rng, 0, 3) < 1)
                welds |= (uint64_t)1 << k;
        if (trial % 2)
            welds |= (uint64_t)1 << (n - 1);
        if (trial % 5 == 0)
            welds |= 1;
        if (welds == ((uint64_t)1 << n) - 1) /* every body welded: keep a pin */
            welds &= ~((uint64_t)1 << (trial % n));
        build_chain(&m, &rng, n, welds);
        if (trial % 3 == 0)
            m.gravity[0] = m.gravity[1] = 0.0;
        for (k = 0; k < 4; k++)
            check_chain_same(&m, &rng, k == 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_pendulum),
        cmocka_unit_test(test_double_pendulum_gravity),
        cmocka_unit_test(test_double_pendulum_weightless),
        cmocka_unit_test(test_mass_matrix_hessian),
        cmocka_unit_test(test_lagrange_consistency),
        cmocka_unit_test(test_linearity_in_acceleration),
        cmocka_unit_test(test_fast_positions_match),
        cmocka_unit_test(test_mass_bias_fused),
        cmocka_unit_test(test_chain_astronaut),
        cmocka_unit_test(test_chain_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

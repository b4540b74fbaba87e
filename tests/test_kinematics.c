/* test_kinematics.c — forward kinematics, the Jacobian and Jdot*qdot
 * against geometry and finite differences. */
#include "testutil.h"

#include "kinematics.h"
#include "sdfile.h"

static void build_chain(eva_model *m)
{
    /* three links of lengths 0.5, 0.4, 0.3 hanging from the origin, plus
     * a welded load offset sideways */
    eva_model_init(m);
    tu_add_link(m, "a", -1, 0, 0, 2, 0.1, 0.25);
    tu_add_link(m, "b", 0, 0.5, 0.25, 1.5, 0.05, 0.2);
    tu_add_link(m, "c", 1, 0.4, 0.2, 1, 0.02, 0.15);
    {
        double btj[2] = {-0.2, 0.05}, itj[2] = {0, 0};
        eva_model_add_body(m, "load", 2, EVA_JOINT_WELD, 10, 1, btj, itj, NULL);
    }
    assert_int_equal(eva_model_finish(m, NULL), 0);
}

/* Links hang along -y at q = 0; a quarter turn ccw swings them to +x. */
static void test_geometry(void **state)
{
    eva_model m;
    kin_pos kp;
    double q[3] = {M_PI / 2, 0, 0};
    (void)state;
    build_chain(&m);
    kin_positions(&m, q, &kp);
    assert_close(kp.com[0][0], 0.25, 1e-15);
    assert_close(kp.com[0][1], 0.0, 1e-15);
    assert_close(kp.jp[1][0], 0.5, 1e-15);
    assert_close(kp.com[2][0], 0.5 + 0.4 + 0.15, 1e-15);
    assert_close(kp.theta[3], M_PI / 2, 0);
    /* the weld: load c.m. = c_c - R(theta) btj */
    assert_close(kp.com[3][0], kp.jp[3][0] - (0 * -0.2 - 1 * 0.05), 1e-15);
    assert_close(kp.com[3][1], kp.jp[3][1] - (1 * -0.2 + 0 * 0.05), 1e-15);
    /* the sum of link angles is the tip angle */
    q[1] = 0.3;
    q[2] = -0.7;
    kin_positions(&m, q, &kp);
    assert_close(kp.theta[3], M_PI / 2 + 0.3 - 0.7, 1e-15);
}

static void pose_at(const eva_model *m, const double *q, int b, double p[3])
{
    kin_pos kp;
    kin_positions(m, q, &kp);
    kin_body_pose(&kp, b, p);
}

static void test_jacobian_fd(void **state)
{
    eva_model m;
    kin_pos kp;
    uint64_t rng = 9;
    double q[3], J[9];
    int trial, b, r, i;
    (void)state;
    build_chain(&m);
    for (trial = 0; trial < 20; trial++) {
        for (i = 0; i < 3; i++)
            q[i] = tu_rand(&rng, -3, 3);
        kin_positions(&m, q, &kp);
        for (b = 0; b < m.nbody; b++) {
            kin_jacobian(&m, &kp, b, J);
            for (r = 0; r < 3; r++) {
                double qq[3], pp[3], pm[3];
                const double h = 1e-6;
                memcpy(qq, q, sizeof qq);
                qq[r] += h;
                pose_at(&m, qq, b, pp);
                qq[r] -= 2 * h;
                pose_at(&m, qq, b, pm);
                for (i = 0; i < 3; i++)
                    assert_close(J[i * 3 + r], (pp[i] - pm[i]) / (2 * h), 1e-8);
            }
        }
    }
}

/* Along q(t) = q + qd t (qdd = 0) the acceleration of each pose is
 * Jdot*qdot: kin_motion's accelerations with qdd NULL. */
static void test_jdot_qdot_fd(void **state)
{
    eva_model m;
    kin_pos kp;
    kin_vel kv;
    kin_acc ka;
    uint64_t rng = 21;
    double q[3], qd[3], out[3];
    int trial, i, b;
    (void)state;
    build_chain(&m);
    for (trial = 0; trial < 20; trial++) {
        for (i = 0; i < 3; i++) {
            q[i] = tu_rand(&rng, -3, 3);
            qd[i] = tu_rand(&rng, -2, 2);
        }
        kin_positions(&m, q, &kp);
        for (b = 0; b < m.nbody; b++) {
            double qp[3], qm[3], pp[3], p0[3], pm[3];
            const double h = 1e-4;
            kin_motion(&m, &kp, qd, NULL, &kv, &ka);
            out[0] = ka.acc[b][0];
            out[1] = ka.acc[b][1];
            out[2] = ka.alpha[b];
            for (i = 0; i < 3; i++) {
                qp[i] = q[i] + qd[i] * h;
                qm[i] = q[i] - qd[i] * h;
            }
            pose_at(&m, qp, b, pp);
            pose_at(&m, q, b, p0);
            pose_at(&m, qm, b, pm);
            for (i = 0; i < 3; i++)
                assert_close(out[i], (pp[i] - 2 * p0[i] + pm[i]) / (h * h), 1e-5);
        }
    }
}

/* Velocities equal the time derivative of positions. */
static void test_velocities_fd(void **state)
{
    eva_model m;
    kin_pos kp, kpp, kpm;
    kin_vel kv;
    double q[3] = {0.3, -1.1, 2.0}, qd[3] = {0.7, -0.4, 1.3}, qp[3], qm[3];
    const double h = 1e-6;
    int i, b;
    (void)state;
    build_chain(&m);
    kin_positions(&m, q, &kp);
    kin_velocities(&m, &kp, qd, &kv);
    for (i = 0; i < 3; i++) {
        qp[i] = q[i] + qd[i] * h;
        qm[i] = q[i] - qd[i] * h;
    }
    kin_positions(&m, qp, &kpp);
    kin_positions(&m, qm, &kpm);
    for (b = 0; b < m.nbody; b++) {
        assert_close(kv.vel[b][0], (kpp.com[b][0] - kpm.com[b][0]) / (2 * h), 1e-8);
        assert_close(kv.vel[b][1], (kpp.com[b][1] - kpm.com[b][1]) / (2 * h), 1e-8);
        assert_close(kv.omega[b], (kpp.theta[b] - kpm.theta[b]) / (2 * h), 1e-8);
    }
}

/* Jdot is the time derivative of J along q(t) = q + qd t. */
static void test_jacobian_dot_fd(void **state)
{
    eva_model m;
    kin_pos kp, kpp, kpm;
    kin_vel kv;
    double q[3] = {0.4, 1.2, -0.6}, qd[3] = {-0.8, 0.5, 1.1}, qp[3], qm[3];
    double Jd[9], Jp[9], Jm[9];
    const double h = 1e-6;
    int i, b;
    (void)state;
    build_chain(&m);
    for (i = 0; i < 3; i++) {
        qp[i] = q[i] + qd[i] * h;
        qm[i] = q[i] - qd[i] * h;
    }
    kin_positions(&m, q, &kp);
    kin_velocities(&m, &kp, qd, &kv);
    kin_positions(&m, qp, &kpp);
    kin_positions(&m, qm, &kpm);
    for (b = 0; b < m.nbody; b++) {
        kin_jacobian_dot(&m, &kp, &kv, b, Jd);
        kin_jacobian(&m, &kpp, b, Jp);
        kin_jacobian(&m, &kpm, b, Jm);
        for (i = 0; i < 9; i++)
            assert_close(Jd[i], (Jp[i] - Jm[i]) / (2 * h), 1e-8);
    }
}

static void test_wrap(void **state)
{
    (void)state;
    assert_close(kin_wrap(3 * M_PI), M_PI, 1e-12);
    assert_close(kin_wrap(-3 * M_PI / 2), M_PI / 2, 1e-12);
    assert_close(kin_wrap(0.25), 0.25, 0);
}

/* kin_positions_update after some pins moved gives kin_positions' values
 * bit for bit, and so does kin_positions_bodies for the bodies they move. */
static void test_update_exact(void **state)
{
    eva_model m;
    uint64_t rng = 31;
    int trial, i, k;
    (void)state;
    build_chain(&m);
    for (trial = 0; trial < 200; trial++) {
        double q[EVA_MAX_BODIES];
        uint64_t changed = 0, bodies = 0;
        kin_pos full, upd, byb;
        for (i = 0; i < m.nq; i++)
            q[i] = tu_rand(&rng, -3, 3);
        kin_positions(&m, q, &upd);
        byb = upd;
        for (i = 0; i < m.nq; i++)
            if (tu_rand(&rng, 0, 1) < 0.5) {
                q[i] += tu_rand(&rng, -0.5, 0.5);
                changed |= (uint64_t)1 << i;
            }
        kin_positions_update(&m, q, changed, &upd);
        kin_positions(&m, q, &full);
        for (k = 0; k < m.nbody; k++)
            if (m.body[k].qmask & changed)
                bodies |= (uint64_t)1 << k;
        kin_positions_bodies(&m, q, bodies, &byb);
        for (k = 0; k < m.nbody; k++) {
            assert_true(upd.theta[k] == full.theta[k]);
            assert_true(byb.theta[k] == full.theta[k]);
            for (i = 0; i < 2; i++) {
                assert_true(upd.com[k][i] == full.com[k][i]);
                assert_true(upd.jp[k][i] == full.jp[k][i]);
                assert_true(upd.cs[k][i] == full.cs[k][i]);
                assert_true(byb.com[k][i] == full.com[k][i]);
                assert_true(byb.jp[k][i] == full.jp[k][i]);
                assert_true(byb.cs[k][i] == full.cs[k][i]);
            }
        }
    }
}

/* kin_accelerations_add: the accelerations with qdd zero for some pins,
 * plus what those pins' qdd add, are kin_motion's with every qdd (to
 * rounding), at random states of the chain. */
static void test_accelerations_add(void **state)
{
    eva_model m;
    uint64_t rng = 47;
    int trial, i, k;
    (void)state;
    build_chain(&m);
    for (trial = 0; trial < 200; trial++) {
        double q[EVA_MAX_BODIES], qd[EVA_MAX_BODIES], qdd[EVA_MAX_BODIES],
            part[EVA_MAX_BODIES];
        uint64_t coords = 0;
        kin_pos kp;
        kin_vel kv;
        kin_acc ka, kb;
        for (i = 0; i < m.nq; i++) {
            q[i] = tu_rand(&rng, -3, 3);
            qd[i] = tu_rand(&rng, -2, 2);
            qdd[i] = part[i] = tu_rand(&rng, -5, 5);
            if (tu_rand(&rng, 0, 1) < 0.5) {
                coords |= (uint64_t)1 << i;
                part[i] = 0.0;
            }
        }
        kin_positions(&m, q, &kp);
        kin_motion(&m, &kp, qd, qdd, &kv, &ka);
        kin_motion(&m, &kp, qd, part, &kv, &kb);
        kin_accelerations_add(&m, &kp, qdd, coords, &kb);
        for (k = 0; k < m.nbody; k++) {
            assert_close(kb.alpha[k], ka.alpha[k], 1e-12 * (1 + fabs(ka.alpha[k])));
            assert_close(kb.acc[k][0], ka.acc[k][0], 1e-12 * (1 + fabs(ka.acc[k][0])));
            assert_close(kb.acc[k][1], ka.acc[k][1], 1e-12 * (1 + fabs(ka.acc[k][1])));
        }
    }
}

/* A random chain of n bodies (3..12) on random geometry, welds where
 * `weld` has a bit (body k welded to body k - 1, body 0 to ground): the
 * chain paths' model. Some lengths are exactly zero, as the astronaut's
 * x offsets are, for the signed zeros. */
static void build_random_chain(eva_model *m, uint64_t *rng, int n, uint64_t weld)
{
    int k;
    eva_model_init(m);
    for (k = 0; k < n; k++) {
        double btj[2], itj[2];
        int i;
        for (i = 0; i < 2; i++) {
            btj[i] = tu_rand(rng, 0, 1) < 0.3 ? 0.0 : tu_rand(rng, -0.4, 0.4);
            itj[i] = tu_rand(rng, 0, 1) < 0.3 ? 0.0 : tu_rand(rng, -0.4, 0.4);
        }
        assert_int_equal(eva_model_add_body(m, "b", k - 1,
                                            weld >> k & 1 ? EVA_JOINT_WELD : EVA_JOINT_PIN,
                                            tu_rand(rng, 0.5, 20), tu_rand(rng, 0.01, 2), btj,
                                            itj, NULL),
                         k);
    }
    assert_int_equal(eva_model_finish(m, NULL), 0);
    assert_int_equal(m->chain, 1);
}

/* A random value for a state, now and then exactly zero of either sign. */
static double state_value(uint64_t *rng, double span)
{
    double u = tu_rand(rng, 0, 1);
    return u < 0.05 ? 0.0 : u < 0.1 ? -0.0 : tu_rand(rng, -span, span);
}

/* Every kinematics function on chain model m (its chain paths) and on g,
 * the same model with chain = 0 (the general paths), at random states and
 * masks: the same bytes. Each kin_pos starts from the same stale positions
 * (those at another q), so a mask's unlisted bodies and the parents of its
 * first body are read the same way on both paths. */
static void chain_agrees(const eva_model *m, uint64_t *rng, int trials)
{
    eva_model g = *m;
    int n = m->nbody, nq = m->nq, trial, i;
    assert_int_equal(m->chain, 1);
    g.chain = 0;
    for (trial = 0; trial < trials; trial++) {
        double q[EVA_MAX_BODIES], q0[EVA_MAX_BODIES], qd[EVA_MAX_BODIES], qdd[EVA_MAX_BODIES];
        double Jc[3 * EVA_MAX_BODIES], Jg[3 * EVA_MAX_BODIES];
        uint64_t changed = 0, bodies = 0, coords = 0;
        kin_pos stale, pc, pg;
        kin_vel vc, vg;
        kin_acc ac, ag;
        int lo = (int)tu_rand(rng, 0, n), hi = lo + (int)tu_rand(rng, 0, n - lo), b;
        for (i = 0; i < nq; i++) {
            q0[i] = state_value(rng, 3);
            q[i] = tu_rand(rng, 0, 1) < 0.5 ? q0[i] : state_value(rng, 3);
            qd[i] = state_value(rng, 2);
            qdd[i] = state_value(rng, 5);
            if (q[i] != q0[i] || tu_rand(rng, 0, 1) < 0.2)
                changed |= (uint64_t)1 << i;
            if (tu_rand(rng, 0, 1) < 0.5)
                coords |= (uint64_t)1 << i;
        }
        memset(&stale, 0, sizeof stale);
        kin_positions(&g, q0, &stale);

        /* all bodies, then those the changed pins move */
        pc = pg = stale;
        kin_positions(m, q, &pc);
        kin_positions(&g, q, &pg);
        assert_memory_equal(&pc, &pg, sizeof pc);
        pc = pg = stale;
        kin_positions_update(m, q, changed, &pc);
        kin_positions_update(&g, q, changed, &pg);
        assert_memory_equal(&pc, &pg, sizeof pc);

        /* a range lo..hi (the chain path), then any mask (the general way
         * when it is not a range) */
        for (b = lo; b <= hi; b++)
            bodies |= (uint64_t)1 << b;
        pc = pg = stale;
        kin_positions_bodies(m, q, bodies, &pc);
        kin_positions_bodies(&g, q, bodies, &pg);
        assert_memory_equal(&pc, &pg, sizeof pc);
        bodies = 0;
        for (b = 0; b < n; b++)
            if (tu_rand(rng, 0, 1) < 0.5)
                bodies |= (uint64_t)1 << b;
        pc = pg = stale;
        kin_positions_bodies(m, q, bodies, &pc);
        kin_positions_bodies(&g, q, bodies, &pg);
        assert_memory_equal(&pc, &pg, sizeof pc);
        /* at the q kp holds, any mask recomputes kin_positions' values */
        pc = stale;
        kin_positions_bodies(m, q0, bodies, &pc);
        assert_memory_equal(&pc, &stale, sizeof pc);

        /* motion at the positions at q, with qdd, without, velocities alone */
        kin_positions(&g, q, &pg);
        memset(&vc, 0, sizeof vc);
        memset(&ac, 0, sizeof ac);
        vg = vc;
        ag = ac;
        kin_motion(m, &pg, qd, qdd, &vc, &ac);
        kin_motion(&g, &pg, qd, qdd, &vg, &ag);
        assert_memory_equal(&vc, &vg, sizeof vc);
        assert_memory_equal(&ac, &ag, sizeof ac);
        kin_motion(m, &pg, qd, NULL, &vc, &ac);
        kin_motion(&g, &pg, qd, NULL, &vg, &ag);
        assert_memory_equal(&vc, &vg, sizeof vc);
        assert_memory_equal(&ac, &ag, sizeof ac);
        kin_velocities(m, &pg, qd, &vc);
        kin_velocities(&g, &pg, qd, &vg);
        assert_memory_equal(&vc, &vg, sizeof vc);
        kin_motion_acc(m, &pg, qd, qdd, &vc, &ac);
        kin_motion_acc(&g, &pg, qd, qdd, &vg, &ag);
        assert_memory_equal(vc.omega, vg.omega, sizeof vc.omega);
        assert_memory_equal(&ac, &ag, sizeof ac);
        kin_motion_acc(m, &pg, qd, NULL, &vc, &ac);
        kin_motion_acc(&g, &pg, qd, NULL, &vg, &ag);
        assert_memory_equal(vc.omega, vg.omega, sizeof vc.omega);
        assert_memory_equal(&ac, &ag, sizeof ac);
        kin_accelerations_add(m, &pg, qdd, coords, &ac);
        kin_accelerations_add(&g, &pg, qdd, coords, &ag);
        assert_memory_equal(&ac, &ag, sizeof ac);

        /* Jacobian columns of every body: all, then those of `coords`
         * over a filled J (the others must stay) */
        for (b = 0; b < n; b++) {
            for (i = 0; i < 3 * nq; i++)
                Jc[i] = Jg[i] = 7.0;
            kin_jacobian(m, &pg, b, Jc);
            kin_jacobian(&g, &pg, b, Jg);
            assert_memory_equal(Jc, Jg, 3 * (size_t)nq * sizeof Jc[0]);
            for (i = 0; i < 3 * nq; i++)
                Jc[i] = Jg[i] = 7.0;
            kin_jacobian_cols(m, &pg, b, coords, Jc);
            kin_jacobian_cols(&g, &pg, b, coords, Jg);
            assert_memory_equal(Jc, Jg, 3 * (size_t)nq * sizeof Jc[0]);
            /* and those columns are kin_jacobian's */
            kin_jacobian(&g, &pg, b, Jg);
            for (i = 0; i < 3 * nq; i++)
                if (coords >> (i % nq) & 1)
                    assert_memory_equal(&Jc[i], &Jg[i], sizeof Jc[i]);
                else
                    assert_true(Jc[i] == 7.0);
        }
    }
}

/* The shipped astronaut (a chain: six pins, the payload welded to the
 * hand): its chain paths give the general paths' bytes. */
static void test_chain_astronaut(void **state)
{
    eva_model m;
    eva_diag d;
    uint64_t rng = 53;
    (void)state;
    if (sdfile_read("../presets/astronaut.sd", &m, &d) != 0)
        fail_msg("%s", d.msg);
    assert_int_equal(m.nbody, 7);
    chain_agrees(&m, &rng, 300);
}

/* Random chains with welds in the middle and at the end, and one welded
 * to ground first: the same bytes on both paths. */
static void test_chain_random(void **state)
{
    eva_model m;
    uint64_t rng = 59;
    int model;
    (void)state;
    for (model = 0; model < 40; model++) {
        int n = 3 + (int)tu_rand(&rng, 0, 10), k;
        uint64_t weld = (uint64_t)1 << (n - 1) | (uint64_t)1 << (n / 2); /* end, middle */
        for (k = 0; k < n - 1; k++)
            if (tu_rand(&rng, 0, 1) < 0.25)
                weld |= (uint64_t)1 << k;
        if (model % 4 == 0)
            weld |= 1; /* body 0 welded to ground */
        weld &= ~((uint64_t)1 << 1); /* at least one pin */
        build_random_chain(&m, &rng, n, weld);
        chain_agrees(&m, &rng, 50);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_geometry),
        cmocka_unit_test(test_jacobian_fd),
        cmocka_unit_test(test_jdot_qdot_fd),
        cmocka_unit_test(test_velocities_fd),
        cmocka_unit_test(test_jacobian_dot_fd),
        cmocka_unit_test(test_wrap),
        cmocka_unit_test(test_update_exact),
        cmocka_unit_test(test_accelerations_add),
        cmocka_unit_test(test_chain_astronaut),
        cmocka_unit_test(test_chain_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

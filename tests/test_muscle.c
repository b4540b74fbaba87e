/* test_muscle.c — the suit in runs: muscle = torque - suit against closed
 * forms, the suit inside the compliant dynamics (oscillator, dissipation,
 * power balance), strength per sample, warnings. */
#include "testutil.h"

#include <stdlib.h>

#include "dynamics.h"
#include "muscle.h"
#include "sdfile.h"
#include "sim.h"
#include "strength.h"
#include "suit.h"

#define D2R (M_PI / 180.0)

enum { ANKLE, KNEE, HIP, SHOULDER, ELBOW, WRIST };

/* A "bob" pendulum on ground beside a 3R arm: the bob's pin is joint 0
 * (I about the pin = 0.8 + 2*0.3^2), the arm carries the endpoint. */
static void bob_model(eva_model *m, double gy)
{
    double btj[2] = {0, -0.15}, itj[2] = {1, 0};
    eva_model_init(m);
    tu_add_link(m, "bob", -1, 0, 0, 2.0, 0.8, 0.3);
    eva_model_add_body(m, "upper", -1, EVA_JOINT_PIN, 2, 0.02, btj, itj, NULL);
    tu_add_link(m, "fore", 1, -0.3, -0.15, 1.3, 0.01, -0.12);
    tu_add_link(m, "hand", 2, -0.27, -0.12, 0.5, 0.001, -0.06);
    m->gravity[1] = gy;
    assert_int_equal(eva_model_finish(m, NULL), 0);
}

static void bob_scenario(eva_scenario *s, const eva_model *m)
{
    tu_scenario(s, m, "hand", 0.05, 3, 0.01);
    s->joint[1].start = 30;
    s->joint[2].start = -80;
    s->joint[3].start = 20;
    s->joint[1].mode = s->joint[2].mode = s->joint[3].mode = EVA_MODE_DRIVEN;
    s->suit_model = EVA_SUIT_CUSTOM;
    s->suit_pressure = SUIT_EMU_PRESSURE;
}

static void set_suit(eva_joint_cfg *j, double k, double neutral_deg, double tau_h)
{
    j->has_suit_stiffness = j->has_suit_neutral = j->has_suit_hysteresis = 1;
    j->suit_stiffness = k;
    j->suit_neutral = neutral_deg;
    j->suit_hysteresis = tau_h;
}

/* A single fixed pin under gravity with a suit spring, no payload: holding
 * it takes m g a sin(q0), the suit gives -k (q0 - qn), so the muscle
 * supplies m g a sin(q0) + k (q0 - qn). */
static void test_single_pin_closed_form(void **state)
{
    eva_model m;
    eva_scenario s;
    eva_result r;
    eva_diag d;
    const double k = 25, qn = 10 * D2R, q0 = 40 * D2R, g = 9.81;
    long i;
    (void)state;
    bob_model(&m, -g);
    bob_scenario(&s, &m);
    s.joint[0].start = q0 / D2R;
    set_suit(&s.joint[0], k, qn / D2R, 4.0);
    sim_result_init(&r);
    assert_int_equal(tu_run(&m, &s, &r, &d), 0);
    for (i = 0; i < r.n; i++) {
        assert_close(r.tau[i * 4], 2.0 * g * 0.3 * sin(q0), 1e-9);
        assert_close(r.suit[i * 4], -k * (q0 - qn), 1e-12);
        assert_close(r.muscle[i * 4], 2.0 * g * 0.3 * sin(q0) + k * (q0 - qn), 1e-9);
        /* the driven arm has no suit: muscle = torque */
        assert_close(r.muscle[i * 4 + 2], r.tau[i * 4 + 2], 0);
    }
    sim_result_free(&r);
}

/* The same pin compliant, with a suit spring and no hysteresis: the suit
 * acts in the dynamics, so the bob oscillates with stiffness k + ks about
 * (k rest + ks qn) / (k + ks); its muscle torque is the spring-damper's. */
static void test_compliant_oscillator(void **state)
{
    eva_model m;
    eva_scenario s;
    eva_result r;
    eva_diag d;
    const double I = 0.8 + 2.0 * 0.3 * 0.3, k = 40, c = 1.2, ks = 15;
    const double rest = -0.2, qn = 0.3, qs = (k * rest + ks * qn) / (k + ks);
    double K = k + ks, wn = sqrt(K / I), z = c / (2 * sqrt(K * I)), wd = wn * sqrt(1 - z * z);
    long i;
    (void)state;
    bob_model(&m, 0);
    bob_scenario(&s, &m);
    s.joint[0].mode = EVA_MODE_COMPLIANT;
    s.joint[0].stiffness = k;
    s.joint[0].damping = c;
    s.joint[0].has_rest = 1;
    s.joint[0].rest = rest / D2R;
    set_suit(&s.joint[0], ks, qn / D2R, 0.0);
    s.rtol = 1e-10;
    s.atol = 1e-12;
    sim_result_init(&r);
    assert_int_equal(tu_run(&m, &s, &r, &d), 0);
    for (i = 0; i < r.n; i++) {
        double t = r.t[i], x0 = -qs;
        double x = exp(-z * wn * t) * (x0 * cos(wd * t) + z * wn * x0 / wd * sin(wd * t));
        double q = r.q[i * 4], qd = r.qd[i * 4];
        assert_close(q - qs, x, 1e-7);
        assert_close(r.suit[i * 4], -ks * (q - qn), 1e-12);
        assert_close(r.muscle[i * 4], -k * (q - rest) - c * qd, 1e-6);
    }
    sim_result_free(&r);
}

/* Hysteresis alone (a spring, no damper): the oscillation loses exactly
 * the energy the tanh term takes, integral of tau_h tanh(qd/omega0) qd. */
static void test_hysteresis_dissipation(void **state)
{
    eva_model m;
    eva_scenario s;
    eva_result r;
    eva_diag d;
    const double I = 0.8 + 2.0 * 0.3 * 0.3, k = 40, rest = -0.25, th = 0.4;
    suit_joint sj = {0, 0, th};
    double lost = 0, E0;
    long i;
    (void)state;
    bob_model(&m, 0);
    bob_scenario(&s, &m);
    s.joint[0].mode = EVA_MODE_COMPLIANT;
    s.joint[0].stiffness = k;
    s.joint[0].has_rest = 1;
    s.joint[0].rest = rest / D2R;
    set_suit(&s.joint[0], 0, 0, th);
    s.step = 0.0005;
    s.rtol = 1e-10;
    s.atol = 1e-12;
    sim_result_init(&r);
    assert_int_equal(tu_run(&m, &s, &r, &d), 0);
    E0 = 0.5 * k * rest * rest;
    for (i = 0; i + 2 < r.n; i += 2) {
        double h = r.t[i + 1] - r.t[i], p[3], E;
        int j;
        for (j = 0; j < 3; j++)
            p[j] = suit_dissipation(&sj, r.qd[(i + j) * 4]);
        lost += h / 3 * (p[0] + 4 * p[1] + p[2]);
        E = 0.5 * I * r.qd[(i + 2) * 4] * r.qd[(i + 2) * 4] +
            0.5 * k * (r.q[(i + 2) * 4] - rest) * (r.q[(i + 2) * 4] - rest);
        assert_close(E0 - E, lost, 2e-4 * E0);
    }
    assert_true(lost > 0.1 * E0); /* it does dissipate */
    sim_result_free(&r);
}

static eva_model astro;

static int setup_model(void **state)
{
    eva_diag d;
    (void)state;
    if (sdfile_read("../presets/astronaut.sd", &astro, &d) != 0)
        return -1;
    return astro.nq == 6 ? 0 : -1;
}

static void astro_scenario(eva_scenario *s, int compliant)
{
    static const double st_fixed[6] = {21, 48, -53.5, 20, 125, 0};
    static const double st_comp[6] = {21, 48, -53.5, 0, 90, 0};
    static const char *names[6] = {"ankle", "knee", "hip", "shoulder", "elbow", "wrist"};
    int i;
    tu_scenario(s, &astro, "hand", compliant ? 0.075 : 0.15, compliant ? 20 : 10, 0.01);
    s->bilateral = 1;
    for (i = 0; i < 6; i++) {
        snprintf(s->joint[i].name, sizeof s->joint[i].name, "%s", names[i]);
        s->joint[i].start = compliant ? st_comp[i] : st_fixed[i];
        if (i >= SHOULDER)
            s->joint[i].mode = EVA_MODE_DRIVEN;
        else if (compliant) {
            s->joint[i].mode = EVA_MODE_COMPLIANT;
            s->joint[i].stiffness = 150;
            s->joint[i].damping = 30;
        }
    }
    s->suit_model = EVA_SUIT_EMU;
    s->suit_pressure = SUIT_EMU_PRESSURE;
}

/* The task of s on the astronaut (static: large). */
static const eva_task *astro_task(const eva_scenario *s)
{
    static eva_task t;
    eva_diag d;
    assert_int_equal(scn_compile(s, &astro, &t, &d), 0);
    return &t;
}

/* Power balance with the suit: the driven torques' work plus the work of
 * every compliant joint's spring, damper and suit (their closed forms)
 * equals the change of kinetic energy. */
static void test_power_balance_with_suit(void **state)
{
    eva_scenario s;
    eva_result r;
    eva_diag d;
    double work = 0, kmax = 0;
    suit_joint sj[3];
    long i;
    int j;
    (void)state;
    astro_scenario(&s, 1);
    s.step = 0.002;
    s.rtol = 1e-10;
    s.atol = 1e-12;
    for (j = ANKLE; j <= HIP; j++) { /* every value from the emu table */
        const eva_task *t = astro_task(&s);
        assert_true(t->joint[j].has_suit && t->joint[j].suit_uncalibrated);
        musc_suit_side(t, j, &sj[j]);
    }
    sim_result_init(&r);
    assert_int_equal(tu_run(&astro, &s, &r, &d), 0);
    for (i = 0; i < r.n; i++)
        kmax = fmax(kmax, dyn_kinetic_energy(&astro, r.q + i * 6, r.qd + i * 6));
    for (i = 0; i + 2 < r.n; i += 2) {
        double p[3], h = r.t[i + 1] - r.t[i], dk;
        int k;
        for (k = 0; k < 3; k++) {
            const double *q = r.q + (i + k) * 6, *qd = r.qd + (i + k) * 6;
            const double *tau = r.tau + (i + k) * 6;
            p[k] = 0;
            for (j = SHOULDER; j <= WRIST; j++)
                p[k] += 2 * tau[j] * qd[j];
            for (j = ANKLE; j <= HIP; j++) {
                double passive = -150 * (q[j] - s.joint[j].start * D2R) - 30 * qd[j] +
                                 suit_torque(&sj[j], q[j], qd[j]);
                p[k] += 2 * passive * qd[j]; /* both sides */
            }
        }
        work += h / 3 * (p[0] + 4 * p[1] + p[2]);
        dk = dyn_kinetic_energy(&astro, r.q + (i + 2) * 6, r.qd + (i + 2) * 6) -
             dyn_kinetic_energy(&astro, r.q, r.qd);
        assert_close(work, dk, 1e-5 * kmax + 1e-9);
    }
    sim_result_free(&r);
}

/* Every sample: suit from its closed form, muscle + suit = torque, and the
 * stored strength is torque_limits (arms) or Anderson 2007 at the sample's
 * angle and rate (legs, with the shipped crew: 80 kg, 1.78 m, male). */
static void test_fill_per_sample(void **state)
{
    const eva_task *t;
    eva_scenario s;
    eva_result r;
    eva_diag d;
    long i;
    int j;
    (void)state;
    astro_scenario(&s, 0);
    s.joint[WRIST].has_torque_limits = 1;
    s.joint[WRIST].torque_limits[0] = -17.2;
    s.joint[WRIST].torque_limits[1] = 13.1;
    s.joint[WRIST].has_strength_factor = 1;
    s.joint[WRIST].strength_factor = 0.65; /* a glove */
    for (j = ANKLE; j <= HIP; j++)
        s.joint[j].strength = EVA_STRENGTH_ANDERSON2007;
    sim_result_init(&r);
    assert_true(tu_run(&astro, &s, &r, &d) >= 0);
    t = astro_task(&s);
    for (i = 0; i < r.n; i++)
        for (j = 0; j < 6; j++) {
            long ix = i * 6 + j;
            suit_joint sj;
            musc_suit_side(t, j, &sj);
            assert_close(r.suit[ix], suit_torque(&sj, r.q[ix], r.qd[ix]), 1e-12);
            assert_close(r.muscle[ix] + r.suit[ix], r.tau[ix], 1e-9);
            if (j <= HIP) {
                double lo, hi;
                strength_limits(j == ANKLE ? STRENGTH_ANKLE : j == KNEE ? STRENGTH_KNEE
                                                                        : STRENGTH_HIP,
                                STRENGTH_MALE, 80, 1.78, 1.0, r.q[ix], r.qd[ix], &lo, &hi);
                assert_close(r.strength_lo[ix], lo, 1e-9);
                assert_close(r.strength_hi[ix], hi, 1e-9);
            } else if (j == WRIST) {
                assert_close(r.strength_lo[ix], -17.2 * 0.65, 1e-12);
                assert_close(r.strength_hi[ix], 13.1 * 0.65, 1e-12);
            } else {
                assert_true(isnan(r.strength_lo[ix]) && isnan(r.strength_hi[ix]));
            }
        }
    /* the run fills each sample as it stores it; musc_fill over the whole
     * result afterwards gives the same arrays to the bit */
    {
        size_t cells = (size_t)r.n * 6, bytes = cells * sizeof(double);
        double *keep = malloc(4 * bytes);
        assert_non_null(keep);
        memcpy(keep, r.suit, bytes);
        memcpy(keep + cells, r.muscle, bytes);
        memcpy(keep + 2 * cells, r.strength_lo, bytes);
        memcpy(keep + 3 * cells, r.strength_hi, bytes);
        memset(r.suit, 0, bytes);
        memset(r.muscle, 0, bytes);
        memset(r.strength_lo, 0, bytes);
        memset(r.strength_hi, 0, bytes);
        musc_fill(&astro, t, &r);
        assert_memory_equal(keep, r.suit, bytes);
        assert_memory_equal(keep + cells, r.muscle, bytes);
        assert_memory_equal(keep + 2 * cells, r.strength_lo, bytes);
        assert_memory_equal(keep + 3 * cells, r.strength_hi, bytes);
        free(keep);
    }
    assert_true(musc_uncalibrated(astro_task(&s)));
    s.suit_model = EVA_SUIT_NONE;
    assert_false(musc_uncalibrated(astro_task(&s)));
    sim_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_pin_closed_form),
        cmocka_unit_test(test_compliant_oscillator),
        cmocka_unit_test(test_hysteresis_dissipation),
        cmocka_unit_test(test_power_balance_with_suit),
        cmocka_unit_test(test_fill_per_sample),
    };
    return cmocka_run_group_tests(tests, setup_model, NULL);
}

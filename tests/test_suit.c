/* test_suit.c — the suit torque: closed forms, the cylinder bound, the
 * hysteresis as Coulomb friction for fast motion. */
#include "testutil.h"

#include "suit.h"

static void test_closed_form(void **state)
{
    suit_joint j = {12.0, 90.0 * M_PI / 180.0, 3.0};
    (void)state;
    /* at neutral and at rest: nothing */
    assert_close(suit_torque(&j, j.neutral, 0.0), 0.0, 1e-15);
    /* spring: 12 N*m/rad over 0.5 rad */
    assert_close(suit_torque(&j, j.neutral + 0.5, 0.0), -6.0, 1e-14);
    /* rate: tanh(1) at omega0, opposing the motion */
    assert_close(suit_torque(&j, j.neutral, SUIT_OMEGA0), -3.0 * tanh(1.0), 1e-14);
    assert_close(suit_torque(&j, j.neutral, -SUIT_OMEGA0), 3.0 * tanh(1.0), 1e-14);
    /* fast motion: the full hysteresis torque */
    assert_close(suit_torque(&j, j.neutral - 0.25, 2.0), 3.0 - 3.0, 1e-12);
    assert_close(suit_spring_torque(&j, j.neutral - 0.25) + suit_hysteresis_torque(&j, 2.0),
                 suit_torque(&j, j.neutral - 0.25, 2.0), 1e-15);
}

/* Without hysteresis the torque's rate part is the formula's signed zero,
 * -tau_h * tanh(qd / omega0) to the bit (sign included), for tau_h = +0
 * and -0 and rates from zero to past where qd / omega0 overflows; NaN
 * stays NaN. */
static void test_no_hysteresis_sign(void **state)
{
    const double qd[] = {0.0, -0.0, 1e-300, -1e-300, 3.0, -3.0, 1e308, -1e308, INFINITY, -INFINITY};
    const double th[] = {0.0, -0.0};
    size_t i, k;
    (void)state;
    for (k = 0; k < 2; k++)
        for (i = 0; i < sizeof qd / sizeof qd[0]; i++) {
            suit_joint j = {12.0, 0.3, th[k]};
            double want = -th[k] * tanh(qd[i] / SUIT_OMEGA0), got = suit_hysteresis_torque(&j, qd[i]);
            assert_true(got == want && signbit(got) == signbit(want));
        }
    {
        suit_joint j = {12.0, 0.3, 0.0};
        assert_true(isnan(suit_hysteresis_torque(&j, NAN)));
    }
}

/* The numbers literature.md quotes for 29.6 kPa and the assumed diameters
 * (wrist 4.0, ankle 11.6, elbow 15.5, shoulder 39, knee 48 N*m). */
static void test_cylinder_bound(void **state)
{
    (void)state;
    assert_close(suit_cylinder_torque(29.6, 0.07), 4.0, 0.05);
    assert_close(suit_cylinder_torque(29.6, 0.10), 11.6, 0.05);
    assert_close(suit_cylinder_torque(29.6, 0.11), 15.5, 0.05);
    assert_close(suit_cylinder_torque(29.6, 0.15), 39.0, 0.5);
    assert_close(suit_cylinder_torque(29.6, 0.16), 48.0, 0.5);
    /* linear in pressure, cubic in diameter */
    assert_close(suit_cylinder_torque(59.2, 0.1), 2 * suit_cylinder_torque(29.6, 0.1), 1e-12);
    assert_close(suit_cylinder_torque(29.6, 0.2), 8 * suit_cylinder_torque(29.6, 0.1), 1e-11);
}

/* EMU rows: never above the bound inside the mobility range, and reaching
 * it at the far end when moving away fast. */
static void test_emu_bounded(void **state)
{
    static const char *names[] = {"wrist", "elbow", "shoulder", "hip", "knee", "ankle"};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof names / sizeof names[0]; i++) {
        const suit_emu_row *row = suit_emu_find(names[i]);
        suit_joint j;
        double bound, far, a;
        assert_non_null(row);
        assert_int_equal(suit_emu(names[i], SUIT_EMU_PRESSURE, &j), 0); /* uncalibrated */
        bound = suit_cylinder_torque(SUIT_EMU_PRESSURE, row->diameter);
        far = j.neutral + row->reach * M_PI / 180.0;
        assert_close(suit_torque(&j, far, 100.0), -bound, 1e-9 * bound);
        for (a = -row->reach; a <= row->reach; a += row->reach / 50)
            assert_true(fabs(suit_torque(&j, j.neutral + a * M_PI / 180.0, 100.0)) <=
                        bound * (1 + 1e-12));
    }
    {
        suit_joint j;
        assert_int_equal(suit_emu("neck", SUIT_EMU_PRESSURE, &j), -1);
        assert_close(suit_torque(&j, 1.0, 1.0), 0.0, 0.0);
    }
}

/* Over a fast cycle q = A sin(w t) (peak rate far above omega0) the spring
 * gives back what it took and the hysteresis takes about tau_h times the
 * angle travelled (4 A per cycle), as Coulomb friction would. */
static void test_cycle_work(void **state)
{
    suit_joint j = {20.0, 0.3, 2.5};
    const double A = 0.5, w = 2 * M_PI, T = 1.0;
    const int n = 200000;
    double spring = 0, hyst = 0, diss = 0;
    int i;
    (void)state;
    for (i = 0; i < n; i++) {
        double t = (i + 0.5) * T / n, dt = T / n;
        double q = j.neutral + A * sin(w * t), qd = A * w * cos(w * t);
        spring += suit_spring_torque(&j, q) * qd * dt;
        hyst += suit_hysteresis_torque(&j, qd) * qd * dt;
        diss += suit_dissipation(&j, qd) * dt;
    }
    assert_close(spring, 0.0, 1e-9);
    assert_close(hyst, -diss, 1e-12);
    assert_close(diss, 2.5 * 4 * A, 0.01 * 2.5 * 4 * A);
    assert_true(diss < 2.5 * 4 * A); /* tanh < 1 near the reversals */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_closed_form),
        cmocka_unit_test(test_no_hysteresis_sign),
        cmocka_unit_test(test_cylinder_bound),
        cmocka_unit_test(test_emu_bounded),
        cmocka_unit_test(test_cycle_work),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

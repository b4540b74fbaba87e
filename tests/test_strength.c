/* test_strength.c — Anderson et al. 2007 joint strength: the model's own
 * anchor points, the paper's check values, and the mapping to evadyn's
 * angles and torque signs. */
#include "testutil.h"

#include "strength.h"

#define DEG (M_PI / 180.0)

/* At theta = c3 and zero rate: c1*m*g*h; the velocity factor is 0.75 at
 * c4 and 0.5 at c5; every row, both sexes. */
static void test_anchor_points(void **state)
{
    int j, sex, dir;
    (void)state;
    for (j = 0; j < STRENGTH_NJOINT; j++)
        for (sex = 0; sex < 2; sex++)
            for (dir = 0; dir < 2; dir++) {
                const strength_coef *c = strength_anderson_coef(j, sex, dir);
                double m = 63.0, h = 1.62, iso = c->c1 * m * 9.81 * h;
                assert_close(strength_anderson_torque(c, m, h, c->c3, 0.0), iso, 1e-12 * iso);
                assert_close(strength_velocity_factor(c, c->c4), 0.75, 1e-14);
                assert_close(strength_velocity_factor(c, c->c5), 0.5, 1e-14);
                assert_close(strength_anderson_torque(c, m, h, c->c3, c->c4), 0.75 * iso,
                             1e-12 * iso);
                /* eccentric: isometric (documented, conservative) */
                assert_close(strength_velocity_factor(c, -c->c4), 1.0, 0.0);
                /* away from the peak the cosine shape: half at pi/(3 c2) */
                assert_close(strength_anderson_torque(c, m, h, c->c3 + M_PI / (3 * c->c2), 0),
                             0.5 * iso, 1e-12 * iso);
                /* outside the active range: none, not negative */
                assert_close(strength_anderson_torque(c, m, h, c->c3 + 0.6 * M_PI / c->c2, 0),
                             0.0, 0.0);
                /* the factor falls monotonically with concentric rate */
                assert_true(strength_velocity_factor(c, 0.5 * c->c4) > 0.75);
                assert_true(strength_velocity_factor(c, 0.5 * (c->c4 + c->c5)) < 0.75);
                assert_true(strength_velocity_factor(c, 0.5 * (c->c4 + c->c5)) > 0.5);
            }
}

/* literature.md: a 75 kg, 1.75 m man at the peak angle and zero rate. */
static void test_check_values(void **state)
{
    const double m = 75, h = 1.75;
    double lo, hi;
    (void)state;
    /* hip extension (positive evadyn torque) peaks at -c3 in evadyn angles */
    strength_limits(STRENGTH_HIP, STRENGTH_MALE, m, h, 1.0, -0.932, 0.0, &lo, &hi);
    assert_close(hi, 207, 0.5);
    /* knee extension (negative evadyn torque), knee flexed 1.133 rad */
    strength_limits(STRENGTH_KNEE, STRENGTH_MALE, m, h, 1.0, 1.133, 0.0, &lo, &hi);
    assert_close(lo, -210, 0.5);
    /* ankle plantarflexion (positive) in dorsiflexion: evadyn q = -0.408 */
    strength_limits(STRENGTH_ANKLE, STRENGTH_MALE, m, h, 1.0, -0.408, 0.0, &lo, &hi);
    assert_close(hi, 122, 0.5);
    /* ankle dorsiflexion (negative) in plantarflexion: evadyn q = +0.187 */
    strength_limits(STRENGTH_ANKLE, STRENGTH_MALE, m, h, 1.0, 0.187, 0.0, &lo, &hi);
    assert_close(lo, -42.5, 0.1);
}

/* The mapping, checked against physiology rather than the table: knee
 * extensors are stronger with the knee bent than straight; plantarflexors
 * stronger with the foot dorsiflexed (evadyn ankle angle negative) than
 * plantarflexed; hip extensors stronger with the hip flexed (evadyn hip
 * angle negative) than extended. */
static void test_mapping_physiology(void **state)
{
    double lo1, hi1, lo2, hi2;
    (void)state;
    strength_limits(STRENGTH_KNEE, STRENGTH_FEMALE, 60, 1.65, 1.0, 65 * DEG, 0, &lo1, &hi1);
    strength_limits(STRENGTH_KNEE, STRENGTH_FEMALE, 60, 1.65, 1.0, 5 * DEG, 0, &lo2, &hi2);
    assert_true(-lo1 > -lo2);
    strength_limits(STRENGTH_ANKLE, STRENGTH_MALE, 80, 1.78, 1.0, -20 * DEG, 0, &lo1, &hi1);
    strength_limits(STRENGTH_ANKLE, STRENGTH_MALE, 80, 1.78, 1.0, 30 * DEG, 0, &lo2, &hi2);
    assert_true(hi1 > hi2);
    strength_limits(STRENGTH_HIP, STRENGTH_MALE, 80, 1.78, 1.0, -60 * DEG, 0, &lo1, &hi1);
    strength_limits(STRENGTH_HIP, STRENGTH_MALE, 80, 1.78, 1.0, 0, 0, &lo2, &hi2);
    assert_true(hi1 > hi2);
    assert_true(lo1 <= 0 && lo2 <= 0 && hi1 >= 0 && hi2 >= 0);
    /* angle mapping itself */
    assert_close(strength_anderson_angle(STRENGTH_HIP, -0.5), 0.5, 0);
    assert_close(strength_anderson_angle(STRENGTH_KNEE, 0.5), 0.5, 0);
    assert_close(strength_anderson_angle(STRENGTH_ANKLE, 0.5), -0.5, 0);
    assert_int_equal(strength_find("knee"), STRENGTH_KNEE);
    assert_int_equal(strength_find("elbow"), -1);
}

/* Rate: extending the knee (evadyn qd < 0) is concentric for the knee
 * extensors (negative torque) and eccentric for the flexors. */
static void test_velocity_direction(void **state)
{
    const strength_coef *ext = strength_anderson_coef(STRENGTH_KNEE, STRENGTH_MALE, 1);
    const strength_coef *flx = strength_anderson_coef(STRENGTH_KNEE, STRENGTH_MALE, 0);
    double lo0, hi0, lo, hi, q = 60 * DEG;
    (void)state;
    strength_limits(STRENGTH_KNEE, STRENGTH_MALE, 80, 1.78, 1.0, q, 0.0, &lo0, &hi0);
    strength_limits(STRENGTH_KNEE, STRENGTH_MALE, 80, 1.78, 1.0, q, -ext->c4, &lo, &hi);
    assert_close(lo, 0.75 * lo0, 1e-12);
    assert_close(hi, hi0, 0);
    strength_limits(STRENGTH_KNEE, STRENGTH_MALE, 80, 1.78, 0.8, q, flx->c5, &lo, &hi);
    assert_close(hi, 0.8 * 0.5 * hi0, 1e-12);
    assert_close(lo, 0.8 * lo0, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_anchor_points),
        cmocka_unit_test(test_check_values),
        cmocka_unit_test(test_mapping_physiology),
        cmocka_unit_test(test_velocity_direction),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

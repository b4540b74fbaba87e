/* test_explorer_spark.c — sparkline sampling (xsp_sample in
 * explorer_spark.c) of known series: a ramp gives rising levels, a spike
 * in a bucket is kept (the bucket's largest), |v| for torque, clamping to
 * the scale, fewer samples than cells. No terminal. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include <cmocka.h>

#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

static void test_ramp(void **state)
{
    double v[80];
    int lv[8], k;
    (void)state;
    for (k = 0; k < 80; k++)
        v[k] = k / 79.0; /* 0..1 */
    assert_int_equal(xsp_sample(v, 1, 80, 8, 0, 0.0, 1.0, 8, lv), 8);
    /* bucket k holds samples 10k..10k+9, its largest (10k+9)/79 */
    for (k = 0; k < 8; k++) {
        int want = (int)lround((10.0 * k + 9) / 79.0 * 7);
        assert_int_equal(lv[k], want);
    }
    assert_int_equal(lv[7], 7);
    for (k = 1; k < 8; k++)
        assert_true(lv[k] >= lv[k - 1]);
}

static void test_spike_kept_abs_and_stride(void **state)
{
    double v[2 * 40]; /* two interleaved series, as a result stores joints */
    int lv[4], k;
    (void)state;
    for (k = 0; k < 40; k++) {
        v[2 * k] = 0.0;
        v[2 * k + 1] = 1.0;
    }
    v[2 * 25] = -4.0; /* one negative spike in bucket 2 of the first series */
    xsp_sample(v, 2, 40, 4, 1, 0.0, 4.0, 5, lv);
    assert_int_equal(lv[0], 0);
    assert_int_equal(lv[1], 0);
    assert_int_equal(lv[2], 4); /* |-4| of 4: the top level */
    assert_int_equal(lv[3], 0);
    /* signed, the spike is the bucket's smallest: not shown */
    xsp_sample(v, 2, 40, 4, 0, -4.0, 4.0, 5, lv);
    assert_int_equal(lv[2], 2); /* 0 in -4..4 is the middle level */
    /* the second series, outside the scale: clamped */
    xsp_sample(v + 1, 2, 40, 4, 0, -1.0, 0.5, 5, lv);
    for (k = 0; k < 4; k++)
        assert_int_equal(lv[k], 4);
}

static void test_few_samples_and_empty(void **state)
{
    double v[2] = { 0.0, 1.0 };
    int lv[6], k;
    (void)state;
    assert_int_equal(xsp_sample(v, 1, 2, 6, 0, 0.0, 1.0, 2, lv), 6);
    for (k = 0; k < 3; k++)
        assert_int_equal(lv[k], 0);
    for (k = 3; k < 6; k++)
        assert_int_equal(lv[k], 1);
    assert_int_equal(xsp_sample(v, 1, 0, 6, 0, 0.0, 1.0, 2, lv), 0);
    assert_int_equal(xsp_sample(v, 1, 2, 0, 0, 0.0, 1.0, 2, lv), 0);
}

/* the layout gives the sparklines room only on wide terminals */
static void test_layout_width(void **state)
{
    xp_layout L;
    (void)state;
    xl_compute(24, 80, 6, &L);
    assert_int_equal(L.spark_w, 0);
    xl_compute(34, 110, 6, &L);
    assert_int_equal(L.spark_w, 0); /* the other columns first */
    xl_compute(40, 120, 6, &L);
    assert_true(L.spark_w >= 6 && L.spark_w <= 16);
    xl_compute(50, 200, 6, &L);
    assert_int_equal(L.spark_w, 16);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ramp),
        cmocka_unit_test(test_spike_kept_abs_and_stride),
        cmocka_unit_test(test_few_samples_and_empty),
        cmocka_unit_test(test_layout_width),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

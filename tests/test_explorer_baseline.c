/* test_explorer_baseline.c — the pinned baseline (explorer_baseline.c):
 * differences computed from two summaries by hand, a pin that re-runs
 * leave alone, differences against the session's own run equal to the
 * summaries' differences, and the description naming the edited key. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#include <cmocka.h>

#include "testutil_explorer.h"

static void test_delta_of_two_summaries(void **state)
{
    eva_joint_summary a, b;
    xb_diff d;
    (void)state;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    a.torque = (eva_range){ -30.0, 20.0 }; /* peak 30 */
    b.torque = (eva_range){ -10.0, 42.5 }; /* peak 42.5 */
    a.angle = (eva_range){ 5.0, 60.0 };
    b.angle = (eva_range){ 2.0, 61.0 };
    a.angle_margin = 5.0;
    b.angle_margin = 2.0;
    xb_delta(&a, &b, &d);
    assert_true(xb_peak_torque(&a) == 30.0);
    assert_true(d.peak_torque == 12.5);
    assert_true(d.angle_min == -3.0 && d.angle_max == 1.0);
    assert_true(d.angle == -3.0); /* the larger change, signed */
    assert_true(d.angle_margin == -3.0);
    /* against itself: nothing changed */
    xb_delta(&a, &a, &d);
    assert_true(d.peak_torque == 0 && d.angle == 0 && d.angle_margin == 0);
    /* no margin on one side: no margin difference */
    b.angle_margin = NAN;
    xb_delta(&a, &b, &d);
    assert_true(isnan(d.angle_margin));
}

static void test_pin_survives_rerun(void **state)
{
    xp_state *st = *state;
    eva_summary before = st->ses->sum;
    char desc[200];
    int n0 = st->ses->res.n, j;
    assert_int_equal(xb_pin(&st->base, st), 0);
    assert_true(st->base.have);
    assert_int_equal(st->base.n, n0);
    assert_int_equal(xb_describe(&st->base, &st->ses->res_scn, desc, sizeof desc), 0);
    assert_string_equal(desc, "base: same parameters");
    /* an edit re-runs: the session's result changes, the baseline does not */
    assert_true(xp_apply_set(st, "trajectory.radius", "0.1") & XD_ALL);
    assert_true(st->ses->sum.joint[5].torque.max != before.joint[5].torque.max);
    assert_true(st->base.sum.joint[5].torque.max == before.joint[5].torque.max);
    /* the differences the table shows are those of the two summaries */
    for (j = 0; j < st->ses->sum.nq; j++) {
        xb_diff d;
        int bj = xb_joint(&st->base, st->ses->res_scn.joint[j].name);
        assert_int_equal(bj, j);
        xb_delta(&st->base.sum.joint[bj], &st->ses->sum.joint[j], &d);
        assert_true(fabs(d.peak_torque - (xb_peak_torque(&st->ses->sum.joint[j]) -
                                          xb_peak_torque(&before.joint[j]))) < 1e-12);
    }
    /* the header names what differs */
    assert_int_equal(xb_describe(&st->base, &st->ses->res_scn, desc, sizeof desc), 1);
    assert_non_null(strstr(desc, "radius="));
    assert_non_null(strstr(desc, "now 0.1"));
    assert_int_equal(xb_joint(&st->base, "no such joint"), -1);
    xb_clear(&st->base);
    assert_false(st->base.have);
    assert_null(st->base.t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_delta_of_two_summaries),
        cmocka_unit_test_setup_teardown(test_pin_survives_rerun, tu_xp_setup, tu_xp_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_explorer_sweep.c — marking keys for the sweep view (explorer_sweep.c)
 * on a real session without a terminal: `v` marks the selected numeric
 * parameter with its full key, two at most (a third keeps the newer of the
 * two), unmarking the first moves the second up, and rows that are not
 * numbers are refused. Runs with cwd = tests/ (presets at ../presets/). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "testutil_explorer.h"

/* Select the row editing `key` (without "joint.NAME.") and press v. */
static int mark(xp_state *st, const char *key)
{
    int i;
    for (i = 0; i < xpp_count(); i++) {
        const xp_param *p = xpp_row(i);
        if (p->k && strcmp(p->key, key) == 0) {
            st->par.row = i;
            return xs_toggle(st);
        }
    }
    fail_msg("no parameter row for %s", key);
    return 0;
}

static void test_mark_two(void **state)
{
    xp_state *st = *state;
    mark(st, "trajectory.radius");
    assert_int_equal(st->sw.n, 1);
    assert_int_equal(xs_marked(st, "trajectory.radius"), 1);
    mark(st, "trajectory.period");
    assert_int_equal(st->sw.n, 2);
    assert_int_equal(xs_marked(st, "trajectory.radius"), 1);
    assert_int_equal(xs_marked(st, "trajectory.period"), 2);
    assert_int_equal(xs_marked(st, "trajectory.ramp"), 0);
    /* the message says which varies across and which down */
    assert_non_null(strstr(st->msg.text, "radius across, trajectory.period down"));
}

static void test_third_keeps_the_newer(void **state)
{
    xp_state *st = *state;
    mark(st, "trajectory.radius");
    mark(st, "trajectory.period");
    mark(st, "trajectory.ramp");
    assert_int_equal(st->sw.n, 2);
    assert_int_equal(xs_marked(st, "trajectory.radius"), 0);
    assert_int_equal(xs_marked(st, "trajectory.period"), 1);
    assert_int_equal(xs_marked(st, "trajectory.ramp"), 2);
}

static void test_unmark_moves_up(void **state)
{
    xp_state *st = *state;
    mark(st, "trajectory.radius");
    mark(st, "trajectory.period");
    mark(st, "trajectory.radius"); /* unmark the first */
    assert_int_equal(st->sw.n, 1);
    assert_int_equal(xs_marked(st, "trajectory.period"), 1);
    assert_int_equal(xs_marked(st, "trajectory.radius"), 0);
    mark(st, "trajectory.period");
    assert_int_equal(st->sw.n, 0);
}

static void test_joint_keys_marked_in_full(void **state)
{
    xp_state *st = *state;
    int i;
    st->joint = scn_find_joint(&st->ses->scn, "elbow");
    mark(st, "start");
    assert_int_equal(xs_marked(st, "joint.elbow.start"), 1);
    assert_int_equal(xs_marked(st, "start"), 0);
    /* its large nudge sizes the default range */
    for (i = 0; i < xpp_count(); i++)
        if (xpp_row(i)->k && strcmp(xpp_row(i)->key, "start") == 0)
            assert_true(st->sw.big[0] == xpp_row(i)->large);
    /* the same key of another joint is another key */
    st->joint = scn_find_joint(&st->ses->scn, "wrist");
    mark(st, "start");
    assert_int_equal(xs_marked(st, "joint.elbow.start"), 1);
    assert_int_equal(xs_marked(st, "joint.wrist.start"), 2);
}

static void test_non_numeric_refused(void **state)
{
    xp_state *st = *state;
    mark(st, "trajectory.direction");
    assert_int_equal(st->sw.n, 0);
    assert_non_null(strstr(st->msg.text, "only numeric parameters"));
    mark(st, "mode");
    assert_int_equal(st->sw.n, 0);
    /* the joint selector is no key */
    st->par.row = xpp_joint_row();
    xs_toggle(st);
    assert_int_equal(st->sw.n, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_mark_two, tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_third_keeps_the_newer, tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_unmark_moves_up, tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_joint_keys_marked_in_full,
                                        tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_non_numeric_refused, tu_xp_setup, tu_xp_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

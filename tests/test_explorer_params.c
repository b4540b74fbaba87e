/* test_explorer_params.c — the explorer's parameter rows (explorer_params.c)
 * on a real session without a terminal: +/- and >/< move a value by the
 * row's small and large step and nothing else, each nudge is one undo step,
 * per-joint rows edit the selected joint only, limit rows move one side,
 * choices cycle back to where they started, and the output step walks the
 * 1-2-5 series. The rows themselves come from the scenario's key table:
 * labels, units and steps are the table's, in its order. Runs with
 * cwd = tests/ (presets at ../presets/). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "testutil_explorer.h"
#include "testutil.h"

/* The row that edits `key` (without "joint.NAME."), -1 if none. */
static int row_of(const char *key, int side)
{
    int i;
    for (i = 0; i < xpp_count(); i++) {
        const xp_param *p = xpp_row(i);
        if (p->k && strcmp(p->key, key) == 0 && p->side == side)
            return i;
    }
    fail_msg("no parameter row for %s", key);
    return -1;
}

static double get_num(const xp_state *st, const char *key)
{
    char buf[128];
    if (scn_get(&st->ses->scn, key, buf, sizeof buf) != 0)
        fail_msg("no key %s", key);
    return strtod(buf, NULL);
}

static void get_text(const xp_state *st, const char *key, char *buf, size_t n)
{
    if (scn_get(&st->ses->scn, key, buf, n) != 0)
        fail_msg("no key %s", key);
}

static void test_nudge_steps(void **state)
{
    xp_state *st = *state;
    int row = row_of("trajectory.radius", 0);
    const xp_param *p = xpp_row(row);
    double v0 = get_num(st, "trajectory.radius"), period = get_num(st, "trajectory.period");
    int h0 = st->ses->hpos;
    assert_true(p->small > 0 && p->large > p->small);
    xpp_nudge(st, row, -1, 0);
    assert_close(get_num(st, "trajectory.radius"), v0 - p->small, 1e-12);
    xpp_nudge(st, row, +1, 1);
    assert_close(get_num(st, "trajectory.radius"), v0 - p->small + p->large, 1e-12);
    xpp_nudge(st, row, -1, 1);
    xpp_nudge(st, row, +1, 0);
    assert_close(get_num(st, "trajectory.radius"), v0, 1e-12);
    /* only that key moved, and each nudge is one undo step */
    assert_close(get_num(st, "trajectory.period"), period, 0);
    assert_int_equal(st->ses->hpos, h0 + 4);
    /* and each re-ran: the result belongs to the current scenario */
    assert_true(ses_result_current(st->ses));
}

static void test_nudge_through_zero_is_zero(void **state)
{
    xp_state *st = *state;
    int row = row_of("trajectory.center_angle", 0);
    char buf[64];
    xpp_nudge(st, row, +1, 0);
    xpp_nudge(st, row, -1, 0);
    xpp_nudge(st, row, -1, 0);
    xpp_nudge(st, row, +1, 0);
    get_text(st, "trajectory.center_angle", buf, sizeof buf);
    assert_string_equal(buf, "0");
}

static void test_joint_rows_edit_the_selected_joint(void **state)
{
    xp_state *st = *state;
    int row = row_of("start", 0), w = scn_find_joint(&st->ses->scn, "wrist");
    int e = scn_find_joint(&st->ses->scn, "elbow");
    double wrist0 = get_num(st, "joint.wrist.start"), elbow0 = get_num(st, "joint.elbow.start");
    char key[160];
    assert_true(w >= 0 && e >= 0);
    st->joint = w;
    xpp_key(st, row, key, sizeof key);
    assert_string_equal(key, "joint.wrist.start");
    xpp_nudge(st, row, +1, 1);
    assert_close(get_num(st, "joint.wrist.start"), wrist0 + xpp_row(row)->large, 1e-12);
    assert_close(get_num(st, "joint.elbow.start"), elbow0, 0);
    st->joint = e;
    xpp_nudge(st, row, -1, 0);
    assert_close(get_num(st, "joint.elbow.start"), elbow0 - xpp_row(row)->small, 1e-12);
    assert_close(get_num(st, "joint.wrist.start"), wrist0 + xpp_row(row)->large, 1e-12);
}

static void test_limit_rows_move_one_side(void **state)
{
    xp_state *st = *state;
    int lo = row_of("angle_limits", 0), hi = row_of("angle_limits", 1);
    const eva_joint_cfg *j;
    double a0, a1;
    st->joint = scn_find_joint(&st->ses->scn, "wrist");
    j = &st->ses->scn.joint[st->joint];
    assert_true(j->has_angle_limits);
    a0 = j->angle_limits[0];
    a1 = j->angle_limits[1];
    xpp_nudge(st, lo, +1, 0);
    j = &st->ses->scn.joint[st->joint];
    assert_close(j->angle_limits[0], a0 + xpp_row(lo)->small, 1e-9);
    assert_close(j->angle_limits[1], a1, 1e-9);
    xpp_nudge(st, hi, -1, 1);
    j = &st->ses->scn.joint[st->joint];
    assert_close(j->angle_limits[0], a0 + xpp_row(lo)->small, 1e-9);
    assert_close(j->angle_limits[1], a1 - xpp_row(hi)->large, 1e-9);
}

static void test_choices_cycle(void **state)
{
    xp_state *st = *state;
    int dir = row_of("trajectory.direction", 0), mode = row_of("mode", 0), k;
    char d0[32], d1[32], m0[32], m[32];
    get_text(st, "trajectory.direction", d0, sizeof d0);
    xpp_nudge(st, dir, +1, 0);
    get_text(st, "trajectory.direction", d1, sizeof d1);
    assert_string_not_equal(d0, d1);
    xpp_nudge(st, dir, -1, 0);
    get_text(st, "trajectory.direction", d1, sizeof d1);
    assert_string_equal(d0, d1);
    /* three modes: three nudges come back (through states that may not run) */
    st->joint = scn_find_joint(&st->ses->scn, "ankle");
    get_text(st, "joint.ankle.mode", m0, sizeof m0);
    for (k = 0; k < 3; k++)
        xpp_nudge(st, mode, +1, 0);
    get_text(st, "joint.ankle.mode", m, sizeof m);
    assert_string_equal(m, m0);
}

static void test_dim_rows(void **state)
{
    xp_state *st = *state;
    int rest = row_of("rest", 0), stiff = row_of("stiffness", 0), dim;
    char val[64];
    st->joint = scn_find_joint(&st->ses->scn, "ankle");
    assert_int_equal(xp_apply_set(st, "joint.ankle.mode", "fixed") & XD_STATUS, XD_STATUS);
    /* spring keys are dim on a joint that is not compliant */
    xpp_value(st, stiff, val, sizeof val, &dim);
    assert_int_equal(dim, 1);
    xp_apply_set(st, "joint.ankle.mode", "compliant");
    xp_apply_set(st, "joint.ankle.stiffness", "100");
    xp_apply_set(st, "joint.ankle.damping", "10");
    xp_apply_set(st, "joint.ankle.rest", "");
    xpp_value(st, stiff, val, sizeof val, &dim);
    assert_int_equal(dim, 0);
    assert_string_equal(val, "100");
    /* a rest without a value shows the start angle it reads as, dim */
    xpp_value(st, rest, val, sizeof val, &dim);
    assert_int_equal(dim, 1);
    assert_true(strtod(val, NULL) == get_num(st, "joint.ankle.start"));
    xp_apply_set(st, "joint.ankle.rest", "7");
    xpp_value(st, rest, val, sizeof val, &dim);
    assert_int_equal(dim, 0);
    assert_string_equal(val, "7");
}

static void test_joint_row_wraps(void **state)
{
    xp_state *st = *state;
    int row = xpp_joint_row(), nj = st->ses->scn.njoint;
    assert_int_equal(xpp_row(row)->kind, XPK_JOINT);
    st->joint = nj - 1;
    xpp_nudge(st, row, +1, 0);
    assert_int_equal(st->joint, 0);
    xpp_nudge(st, row, -1, 0);
    assert_int_equal(st->joint, nj - 1);
    /* the scenario did not change */
    assert_false(ses_dirty(st->ses));
}

static void test_step_series(void **state)
{
    static const double series[] = { 0.0001, 0.0002, 0.0005, 0.001, 0.002, 0.005, 0.01, 0.02,
                                     0.05,   0.1,    0.2,    0.5,   1,     2,     5 };
    const int n = (int)(sizeof series / sizeof series[0]);
    double next;
    int k;
    (void)state;
    /* members move by places, both ways, and come back */
    for (k = 0; k < n; k++) {
        if (k + 1 < n) {
            assert_int_equal(xpp_step_series(series[k], +1, 1, &next), 0);
            assert_close(next, series[k + 1], 0);
            assert_int_equal(xpp_step_series(next, -1, 1, &next), 0);
            assert_close(next, series[k], 0);
        }
        if (k + 3 < n) {
            assert_int_equal(xpp_step_series(series[k], +1, 3, &next), 0);
            assert_close(next, series[k + 3], 0);
        }
        if (k >= 3) {
            assert_int_equal(xpp_step_series(series[k], -1, 3, &next), 0);
            assert_close(next, series[k - 3], 0);
        }
    }
    /* a value between two members: the neighbour in that direction */
    assert_int_equal(xpp_step_series(0.03, +1, 1, &next), 0);
    assert_close(next, 0.05, 0);
    assert_int_equal(xpp_step_series(0.03, -1, 1, &next), 0);
    assert_close(next, 0.02, 0);
    /* a member written with rounding error still counts as the member */
    assert_int_equal(xpp_step_series(0.1 * (1 + 1e-12), +1, 1, &next), 0);
    assert_close(next, 0.2, 0);
    /* off the ends */
    assert_int_equal(xpp_step_series(5, +1, 1, &next), -1);
    assert_int_equal(xpp_step_series(0.0001, -1, 1, &next), -1);
    assert_int_equal(xpp_step_series(2, +1, 3, &next), -1);
}

static void test_step_row_follows_series(void **state)
{
    xp_state *st = *state;
    int row = row_of("output.step", 0);
    double s0 = get_num(st, "output.step"), want;
    assert_int_equal(xpp_row(row)->kind, XPK_STEP);
    assert_int_equal(xpp_step_series(s0, +1, 1, &want), 0);
    xpp_nudge(st, row, +1, 0);
    assert_close(get_num(st, "output.step"), want, 1e-15);
    xpp_nudge(st, row, -1, 0);
    assert_close(get_num(st, "output.step"), s0, 1e-15);
}

/* Rows of key k, in order (a pair has two). */
static int rows_of_key(const scn_key *k, int *first)
{
    int i, n = 0;
    for (i = 0; i < xpp_count(); i++)
        if (xpp_row(i)->k == k) {
            if (n++ == 0)
                *first = i;
        }
    return n;
}

static void test_rows_from_the_key_table(void **state)
{
    int i, last = -1, first = 0;
    (void)state;
    for (i = 0; i < scn_nkeys; i++) {
        const scn_key *k = &scn_keys[i];
        int n = rows_of_key(k, &first), r;
        if (n == 0)
            continue;
        /* table order */
        assert_true(first > last);
        last = first;
        /* a pair gives a min and a max row, anything else one row */
        assert_int_equal(n, k->kind == SCN_PAIR ? 2 : 1);
        for (r = first; r < first + n; r++) {
            const xp_param *p = xpp_row(r);
            char unit[32] = "", label[64];
            size_t o = 0;
            const char *u;
            for (u = k->unit ? k->unit : ""; *u; u++)
                if (*u != '*')
                    unit[o++] = *u;
            assert_string_equal(p->unit, unit);
            snprintf(label, sizeof label, "%s%s", k->label,
                     k->kind != SCN_PAIR ? "" : p->side ? " max" : " min");
            assert_string_equal(p->label, label);
            assert_true(p->small == k->nudge[0] && p->large == k->nudge[1]);
            assert_int_equal(p->per_joint, scn_sections[k->sec].kind == SCN_NAMED);
            /* numbers without steps walk the series */
            if (scn_key_numeric(k))
                assert_int_equal(p->kind, k->nudge[0] > 0 ? XPK_NUM : XPK_STEP);
        }
    }
    /* every key with nudge steps in the task's sections is a row */
    for (i = 0; i < scn_nkeys; i++) {
        const scn_key *k = &scn_keys[i];
        if ((k->sec == SCN_SEC_TRAJECTORY || k->sec == SCN_SEC_JOINT) && k->nudge[0] > 0)
            if (rows_of_key(k, &first) == 0)
                fail_msg("key %s has nudge steps but no row", k->name);
        /* texts and names are edited with ':set' */
        if (k->kind == SCN_TEXT || k->kind == SCN_PATH || k->kind == SCN_NAME)
            assert_int_equal(rows_of_key(k, &first), 0);
    }
}

static void test_rows_name_keys_of_the_scenario(void **state)
{
    xp_state *st = *state;
    int i;
    st->joint = 0;
    for (i = 0; i < xpp_count(); i++) {
        const xp_param *p = xpp_row(i);
        char key[160], val[128];
        if (!p->k)
            continue;
        xpp_key(st, i, key, sizeof key);
        if (scn_get(&st->ses->scn, key, val, sizeof val) != 0)
            fail_msg("row %s: no key %s in the scenario", p->label, key);
        assert_int_equal(xpp_selectable(i), 1);
    }
}

/* An explorer state on a scenario of the shipped astronaut with the arm
 * driven (wrist, elbow, shoulder sections in that order) after `first`
 * (more sections, may be ""); its file in path (unlink it). */
static xp_state *state_on(char path[], const char *first)
{
    char model[4096];
    xp_state *st;
    FILE *f;
    int fd;
    assert_non_null(realpath("../presets/astronaut.sd", model));
    fd = mkstemp(path);
    assert_true(fd >= 0);
    f = fdopen(fd, "w");
    assert_non_null(f);
    fprintf(f, "[model]\nfile = %s\nendpoint = hand\n[trajectory]\nradius = 0.15\n"
               "period = 10\n[output]\nstep = 0.1\n%s"
               "[joint.wrist]\nbody = hand\nmode = driven\n"
               "[joint.elbow]\nbody = forearm\nstart = 125\nmode = driven\n"
               "[joint.shoulder]\nbody = upperarm\nstart = 20\nmode = driven\n",
            model, first);
    fclose(f);
    st = xp_state_new(path, 0);
    assert_non_null(st);
    return st;
}

/* Rows follow the file: its joints in file order, then the pins without a
 * section (their defaults shown); editing such a pin gives it a section at
 * the end of the file and the selection stays on it. */
static void test_rows_in_file_order(void **state)
{
    char path[] = "/tmp/evadyn-test-rows-XXXXXX", buf[128];
    int row = row_of("mode", 0), dim;
    xp_state *st = state_on(path, "");
    (void)state;
    assert_int_equal(xp_nrows(st), 6);
    assert_string_equal(xp_row_name(st, 0), "wrist");
    assert_string_equal(xp_row_name(st, 2), "shoulder");
    assert_string_equal(xp_row_name(st, 3), "shank"); /* pins in model order */
    assert_string_equal(xp_row_name(st, 5), "trunk");
    assert_null(xp_row_cfg(st, 4));
    assert_int_equal(xp_row_coord(st, 0), 5);
    assert_int_equal(xp_row_res(st, 0), 5);  /* the result's wrist column */
    assert_int_equal(xp_res_row(st, 3), 2);  /* its shoulder column: row 2 */
    st->joint = 4;                            /* thigh: defaults shown */
    xpp_value(st, row, buf, sizeof buf, &dim);
    assert_non_null(strstr(buf, "fixed"));
    xpp_nudge(st, row, +1, 0);               /* fixed -> compliant: a section */
    assert_int_equal(st->ses->scn.njoint, 4);
    assert_string_equal(st->ses->scn.joint[3].name, "thigh");
    assert_string_equal(xp_row_name(st, st->joint), "thigh"); /* still selected */
    assert_int_equal(st->joint, 3);
    xp_state_free(st);
    unlink(path);
}

/* A pin whose body name a joint of the file has taken is named NAME_2; an
 * edit of it gives it a section that names its body, in one undo step. */
static void test_renamed_pin_edit(void **state)
{
    char path[] = "/tmp/evadyn-test-rows-XXXXXX";
    int row = row_of("start", 0), h0;
    xp_state *st = state_on(path, "[joint.thigh]\nbody = trunk\n"); /* the hip, renamed */
    (void)state;
    assert_string_equal(xp_row_name(st, 5), "thigh_2"); /* after shank, the pins in order */ /* the thigh body's pin */
    h0 = st->ses->hpos;
    st->joint = 5;
    xpp_nudge(st, row, +1, 0);
    assert_int_equal(st->ses->hpos, h0 + 1);
    assert_int_equal(st->ses->scn.njoint, 5);
    assert_string_equal(st->ses->scn.joint[4].name, "thigh_2");
    assert_string_equal(st->ses->scn.joint[4].body, "thigh");
    assert_true(st->ses->scn.joint[4].start > 0);
    assert_string_equal(xp_row_name(st, st->joint), "thigh_2");
    xp_state_free(st);
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_nudge_steps, tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_nudge_through_zero_is_zero,
                                        tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_joint_rows_edit_the_selected_joint, tu_xp_setup,
                                        tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_limit_rows_move_one_side, tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_choices_cycle, tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_dim_rows, tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_joint_row_wraps, tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test(test_step_series),
        cmocka_unit_test_setup_teardown(test_step_row_follows_series, tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test(test_rows_from_the_key_table),
        cmocka_unit_test(test_rows_in_file_order),
        cmocka_unit_test(test_renamed_pin_edit),
        cmocka_unit_test_setup_teardown(test_rows_name_keys_of_the_scenario,
                                        tu_xp_setup, tu_xp_teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_scenario_compile.c — scn_compile: the task's values computed
 * independently from the scenario text (degrees to radians, per side to
 * both sides), coordinates matched by body whatever the joint order, pins
 * without a section fixed at 0, the circle in SI, check tolerances, suit
 * and strength. */
#include "testutil.h"

#include "load.h"
#include "sdfile.h"
#include "suit.h"

#define COMPLIANT_PRESET "../presets/sts63-compliant.eva"
#define MODEL_FILE "../presets/astronaut.sd"

static eva_scenario S;
static eva_model M;
static eva_task T, U;

static void load_ok(const char *const *sets, int nset)
{
    eva_diag d;
    if (eva_load(COMPLIANT_PRESET, sets, nset, &S, NULL, &M, &d) != 0)
        fail_msg("load: %s", d.msg);
}

static void compile_ok(const eva_scenario *s, eva_task *t)
{
    eva_diag d;
    if (scn_compile(s, &M, t, &d) != 0)
        fail_msg("scn_compile: %s", d.msg);
}

/* The ankle of the preset: 21 deg, 150 N*m/rad and 30 N*m*s/rad per side,
 * bilateral, limits -40 40 deg, no torque data; the shoulder's torque
 * limits -66.4 71.2 N*m per side. */
static void test_units(void **state)
{
    const double pi = 3.14159265358979323846;
    const eva_task_joint *ankle, *shoulder;
    (void)state;
    load_ok(NULL, 0);
    compile_ok(&S, &T);
    assert_int_equal(T.nq, 6);
    ankle = &T.joint[0];
    shoulder = &T.joint[3];
    assert_string_equal(ankle->name, "ankle");
    assert_string_equal(shoulder->name, "shoulder");
    assert_int_equal(ankle->mode, EVA_MODE_COMPLIANT);
    assert_int_equal(shoulder->mode, EVA_MODE_DRIVEN);
    assert_close(ankle->start, 21.0 * pi / 180.0, 1e-15);
    assert_close(ankle->rest, 21.0 * pi / 180.0, 1e-15); /* no rest key: rest = start */
    assert_close(ankle->stiffness, 300.0, 0);            /* both legs */
    assert_close(ankle->damping, 60.0, 0);
    assert_int_equal(ankle->has_angle_limits, 1);
    assert_close(ankle->angle_limits[0], -40.0 * pi / 180.0, 1e-15);
    assert_close(ankle->angle_limits[1], 40.0 * pi / 180.0, 1e-15);
    assert_int_equal(ankle->has_torque_limits, 0);
    assert_int_equal(shoulder->has_torque_limits, 1);
    assert_close(shoulder->torque_limits[0], -132.8, 1e-12);
    assert_close(shoulder->torque_limits[1], 142.4, 1e-12);
    assert_close(T.torque_scale, 0.5, 0);
    assert_close(T.step, S.step, 0);
    assert_int_equal(T.endpoint, eva_model_find_body(&M, "hand"));
}

/* One side: the values as written; a rest angle of its own. */
static void test_unilateral_rest(void **state)
{
    const char *sets[] = {"model.bilateral=no", "joint.knee.rest=-10.5"};
    const double pi = 3.14159265358979323846;
    (void)state;
    load_ok(sets, 2);
    compile_ok(&S, &T);
    assert_close(T.joint[1].stiffness, 150.0, 0);
    assert_close(T.joint[1].damping, 30.0, 0);
    assert_close(T.joint[1].start, 48.0 * pi / 180.0, 1e-15);
    assert_close(T.joint[1].rest, -10.5 * pi / 180.0, 1e-15);
    assert_close(T.joint[3].torque_limits[1], 71.2, 0);
    assert_close(T.torque_scale, 1.0, 0);
}

/* The circle in SI: centre angle in radians, direction as a sign. */
static void test_circle(void **state)
{
    const char *sets[] = {"trajectory.center_angle=-135", "trajectory.direction=cw",
                          "trajectory.radius=0.07", "trajectory.ramp=2"};
    const double pi = 3.14159265358979323846;
    (void)state;
    load_ok(sets, 4);
    compile_ok(&S, &T);
    assert_int_equal(T.is_path, 0);
    assert_close(T.circle.center_angle, -0.75 * pi, 1e-15);
    assert_close(T.circle.sign, -1.0, 0);
    assert_close(T.circle.radius, 0.07, 0);
    assert_close(T.circle.ramp, 2.0, 0);
    assert_close(T.circle.period, S.traj.period, 0);
}

/* Coordinates are matched by body: the scenario parsed without resolving,
 * its sections in file order, with one section removed, compiles to the
 * same task as the resolved one, the missing pin fixed at 0 deg. */
static void test_by_body(void **state)
{
    const char *sets[] = {"joint.wrist.mode=fixed", "joint.wrist.start=0"};
    eva_scenario *raw = malloc(sizeof *raw);
    eva_diag d;
    char *text;
    int i;
    (void)state;
    assert_non_null(raw);
    load_ok(sets, 2);
    compile_ok(&S, &T);
    text = tu_slurp(COMPLIANT_PRESET);
    assert_non_null(text);
    assert_int_equal(scn_parse(text, COMPLIANT_PRESET, raw, &d), 0);
    free(text);
    /* the wrist's section gone: reversed order of the rest */
    for (i = 0; i < raw->njoint; i++)
        if (strcmp(raw->joint[i].name, "wrist") == 0)
            raw->joint[i] = raw->joint[--raw->njoint];
    for (i = 0; i < raw->njoint / 2; i++) {
        eva_joint_cfg tmp = raw->joint[i];
        raw->joint[i] = raw->joint[raw->njoint - 1 - i];
        raw->joint[raw->njoint - 1 - i] = tmp;
    }
    compile_ok(raw, &U);
    for (i = 0; i < T.nq; i++) { /* the wrist (5) without its section keeps no limits */
        assert_int_equal(T.joint[i].mode, U.joint[i].mode);
        assert_close(T.joint[i].start, U.joint[i].start, 0);
        assert_close(T.joint[i].stiffness, U.joint[i].stiffness, 0);
        if (i < 5)
            assert_close(T.joint[i].torque_limits[0], U.joint[i].torque_limits[0], 0);
    }
    assert_string_equal(U.joint[5].name, "hand"); /* no section: named after its body */
    assert_int_equal(U.joint[5].scn_joint, -1);
    assert_int_equal(U.joint[5].has_angle_limits, 0);
    free(raw);
}

/* What summary, muscle and the reports read (issue 11): the check
 * tolerances in radians and on the model, strength source and factor, the
 * suit on the model (custom keys per side doubled, neutral in radians;
 * emu's values marked uncalibrated, as suit_emu gives them), the section
 * line. */
static void test_check_suit_strength(void **state)
{
    const char *sets[] = {"check.angle_tolerance=0.5", "check.torque_tolerance=2",
                          "check.failure_window=0.25", "suit.model=custom",
                          "joint.elbow.suit_stiffness=3", "joint.elbow.suit_neutral=90",
                          "joint.elbow.suit_hysteresis=0.5", "joint.wrist.strength_factor=0.65",
                          "joint.hip.strength=anderson2007"};
    const char *emu[] = {"suit.model=emu", "suit.pressure=29.6"};
    const double pi = 3.14159265358979323846;
    suit_joint ref;
    (void)state;
    load_ok(sets, 9);
    compile_ok(&S, &T);
    assert_close(T.angle_tol, 0.5 * pi / 180.0, 1e-17);
    assert_close(T.torque_tol, 4.0, 0); /* both sides */
    assert_close(T.failure_window, 0.25, 0);
    assert_int_equal(T.bilateral, 1);
    assert_int_equal(T.suit_model, EVA_SUIT_CUSTOM);
    assert_int_equal(T.joint[4].has_suit, 1);
    assert_int_equal(T.joint[4].suit_uncalibrated, 0);
    assert_close(T.joint[4].suit.stiffness, 6.0, 0);
    assert_close(T.joint[4].suit.hysteresis, 1.0, 0);
    assert_close(T.joint[4].suit.neutral, pi / 2, 1e-15);
    assert_int_equal(T.joint[3].has_suit, 0); /* custom: only the keys given */
    assert_close(T.joint[5].strength_factor, 0.65, 0);
    assert_close(T.joint[4].strength_factor, 1.0, 0);
    assert_int_equal(T.joint[2].strength, EVA_STRENGTH_ANDERSON2007);
    assert_int_equal(T.joint[4].strength, EVA_STRENGTH_TABLE);
    assert_int_equal(T.joint[4].line, S.joint[scn_find_joint(&S, "elbow")].line);
    assert_true(T.joint[4].line > 0);
    load_ok(emu, 2);
    compile_ok(&S, &T);
    assert_int_equal(suit_emu("knee", 29.6, &ref), 0); /* a row of the table, uncalibrated */
    assert_int_equal(T.joint[1].has_suit, 1);
    assert_int_equal(T.joint[1].suit_uncalibrated, 1);
    assert_close(T.joint[1].suit.stiffness, 2.0 * ref.stiffness, 0);
    assert_close(T.joint[1].suit.neutral, ref.neutral, 0);
}

static void test_errors(void **state)
{
    eva_diag d;
    (void)state;
    load_ok(NULL, 0);
    snprintf(S.endpoint, sizeof S.endpoint, "nosuch");
    assert_int_equal(scn_compile(&S, &M, &T, &d), -1);
    assert_non_null(strstr(d.msg, "nosuch"));
    load_ok(NULL, 0);
    snprintf(S.joint[0].body, sizeof S.joint[0].body, "payload"); /* welded */
    assert_int_equal(scn_compile(&S, &M, &T, &d), -1);
    assert_non_null(strstr(d.msg, "payload"));
}

/* What cannot be simulated is refused by the compiler, at the key: Anderson
 * et al. 2007 has no elbow; a spring over the solver's bound (the check
 * reads the task: the place of the value kept from the file). */
static void test_refused(void **state)
{
    const char *anderson[] = {"joint.elbow.strength=anderson2007"};
    eva_diag d;
    int elbow, hip;
    (void)state;
    load_ok(anderson, 1);
    elbow = scn_find_joint(&S, "elbow");
    assert_int_equal(scn_compile(&S, &M, &T, &d), -1);
    assert_non_null(strstr(d.msg, "joint.elbow.strength = anderson2007"));
    assert_string_equal(d.file, COMPLIANT_PRESET);
    assert_int_equal(d.line, S.joint[elbow].line);
    load_ok(NULL, 0);
    compile_ok(&S, &T);
    hip = scn_find_joint(&S, "hip");
    S.joint[hip].stiffness = 1e50;
    assert_int_equal(scn_compile(&S, &M, &U, &d), -1);
    assert_non_null(strstr(d.msg, "key 'joint.hip.stiffness'"));
    assert_int_equal(d.line, S.joint[hip].stiffness_line);
    assert_int_equal(d.col, S.joint[hip].stiffness_col);
    assert_true(d.line > 0);
    /* the same from the task the scenario compiled to, made too stiff */
    T.joint[2].stiffness = 2e50; /* the hip, on the model: both sides */
    assert_int_equal(scn_check_springs(&T, &d), -1);
    assert_non_null(strstr(d.msg, "key 'joint.hip.stiffness': 1e+50 N*m/rad is too stiff"));
    assert_int_equal(d.line, S.joint[hip].stiffness_line);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_units),
        cmocka_unit_test(test_unilateral_rest),
        cmocka_unit_test(test_circle),
        cmocka_unit_test(test_by_body),
        cmocka_unit_test(test_check_suit_strength),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_scenario.c — .eva files: the shipped presets hold the SPEC's numbers;
 * malformed text is rejected at the right line and column with a message
 * saying what was expected; --set and get agree; save -> load gives back
 * exactly the same scenario (clean and comment-keeping formats); comments
 * survive an edited save; resolve against a hand-built model (the task's
 * mapping, the scenario left as written, errors); hostile input never crashes.
 * Run from tests/ (presets are ../presets/). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <unistd.h>

#include <cmocka.h>

#include "fileio.h"
#include "load.h"
#include "model.h"
#include "scenario.h"
#include "sdfile.h"
#include "testutil.h"
#include "bad_case.h"

#define FIXED_PRESET "../presets/sts63-fixed.eva"
#define COMPLIANT_PRESET "../presets/sts63-compliant.eva"

/* Large values: keep them off the stack. */
static eva_scenario S, T, U;
static eva_model M;

/* ------------------------------------------------------------------ */
/* helpers                                                             */

static int same_double(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

#define assert_same(a, b)                                                                \
    do {                                                                                 \
        double a_ = (a), b_ = (b);                                                       \
        if (!same_double(a_, b_))                                                        \
            fail_msg("%s = %.17g differs from %s = %.17g", #a, a_, #b, b_);              \
    } while (0)

static void assert_joint_equal(const eva_joint_cfg *a, const eva_joint_cfg *b)
{
    assert_string_equal(a->name, b->name);
    assert_string_equal(a->body, b->body);
    assert_same(a->start, b->start);
    assert_int_equal(a->mode, b->mode);
    assert_same(a->stiffness, b->stiffness);
    assert_same(a->damping, b->damping);
    assert_int_equal(a->has_rest, b->has_rest);
    if (a->has_rest)
        assert_same(a->rest, b->rest);
    assert_int_equal(a->has_angle_limits, b->has_angle_limits);
    if (a->has_angle_limits) {
        assert_same(a->angle_limits[0], b->angle_limits[0]);
        assert_same(a->angle_limits[1], b->angle_limits[1]);
    }
    assert_int_equal(a->has_torque_limits, b->has_torque_limits);
    if (a->has_torque_limits) {
        assert_same(a->torque_limits[0], b->torque_limits[0]);
        assert_same(a->torque_limits[1], b->torque_limits[1]);
    }
}

/* Every saved field equal (path and lines aside); joints matched by name. */
static void assert_scn_equal(const eva_scenario *a, const eva_scenario *b)
{
    int i;
    assert_string_equal(a->name, b->name);
    assert_string_equal(a->model_file, b->model_file);
    assert_string_equal(a->endpoint, b->endpoint);
    assert_int_equal(a->bilateral, b->bilateral);
    assert_int_equal(a->traj.shape, b->traj.shape);
    assert_same(a->traj.radius, b->traj.radius);
    assert_same(a->traj.period, b->traj.period);
    assert_same(a->traj.revolutions, b->traj.revolutions);
    assert_int_equal(a->traj.direction, b->traj.direction);
    assert_same(a->traj.center_angle, b->traj.center_angle);
    assert_same(a->traj.ramp, b->traj.ramp);
    assert_same(a->step, b->step);
    assert_same(a->rtol, b->rtol);
    assert_same(a->atol, b->atol);
    for (i = 0; i < a->njoint; i++) {
        int k = scn_find_joint(b, a->joint[i].name);
        if (k < 0)
            fail_msg("joint '%s' missing after the round trip", a->joint[i].name);
        assert_joint_equal(&a->joint[i], &b->joint[k]);
    }
    assert_int_equal(a->njoint, b->njoint);
}

static void load_ok(const char *path, eva_scenario *s, char **text)
{
    eva_diag d;
    eva_diag_clear(&d);
    if (scn_load(path, s, text, &d)) {
        char buf[1200];
        eva_diag_format(&d, buf, sizeof buf);
        fail_msg("%s", buf);
    }
}

static void set_ok(eva_scenario *s, const char *key, const char *value)
{
    eva_diag d;
    eva_diag_clear(&d);
    if (scn_set(s, key, value, &d))
        fail_msg("scn_set(%s, %s): %s", key, value, d.msg);
}

static void parse_ok(const char *text, eva_scenario *s)
{
    eva_diag d;
    eva_diag_clear(&d);
    if (scn_parse(text, "t.eva", s, &d)) {
        char buf[1200];
        eva_diag_format(&d, buf, sizeof buf);
        fail_msg("%s\n--- text ---\n%s", buf, text);
    }
}

static const eva_joint_cfg *joint(const eva_scenario *s, const char *name)
{
    int i = scn_find_joint(s, name);
    if (i < 0)
        fail_msg("no joint '%s'", name);
    return &s->joint[i];
}

static void check_joint(const eva_scenario *s, int i, const char *name, const char *body,
                        double start, eva_mode mode, double amin, double amax, int has_t,
                        double tmin, double tmax)
{
    const eva_joint_cfg *j = &s->joint[i];
    assert_string_equal(j->name, name);
    assert_string_equal(j->body, body);
    assert_true(j->start == start);
    assert_int_equal(j->mode, mode);
    assert_int_equal(j->has_rest, 0);
    assert_int_equal(j->has_angle_limits, 1);
    assert_true(j->angle_limits[0] == amin);
    assert_true(j->angle_limits[1] == amax);
    assert_int_equal(j->has_torque_limits, has_t);
    if (has_t) {
        assert_true(j->torque_limits[0] == tmin);
        assert_true(j->torque_limits[1] == tmax);
    }
}

/* The SPEC §3 limits table, common to both presets. */
static void check_limits_and_arms(const eva_scenario *s, double sh, double el, double wr)
{
    check_joint(s, 3, "shoulder", "upperarm", sh, EVA_MODE_DRIVEN, 0, 180, 1, -66.4, 71.2);
    check_joint(s, 4, "elbow", "forearm", el, EVA_MODE_DRIVEN, 0, 130, 1, -48.1, 45.6);
    check_joint(s, 5, "wrist", "hand", wr, EVA_MODE_DRIVEN, -28.3, 22.8, 1, -17.2, 13.1);
}

/* ------------------------------------------------------------------ */
/* presets                                                             */

static void test_preset_fixed(void **state)
{
    eva_mode f = EVA_MODE_FIXED;
    (void)state;
    load_ok(FIXED_PRESET, &S, NULL);
    assert_string_equal(S.path, FIXED_PRESET);
    assert_string_equal(S.name, "STS-63 Spartan handling, fixed lower body");
    assert_string_equal(S.model_file, "astronaut.sd");
    assert_string_equal(S.endpoint, "hand");
    assert_int_equal(S.bilateral, 1);
    assert_int_equal(S.traj.shape, EVA_SHAPE_CIRCLE);
    assert_true(S.traj.radius == 0.15);
    assert_true(S.traj.period == 10);
    assert_true(S.traj.revolutions == 1);
    assert_int_equal(S.traj.direction, EVA_DIR_CCW);
    assert_true(S.traj.center_angle == 0);
    assert_true(S.traj.ramp == 0);
    assert_true(S.step == 0.01);
    assert_true(S.rtol == 1e-8);
    assert_true(S.atol == 1e-10);
    assert_int_equal(S.njoint, 6);
    check_joint(&S, 0, "ankle", "shank", 21, f, -40, 40, 0, 0, 0);
    check_joint(&S, 1, "knee", "thigh", 48, f, 0, 120, 0, 0, 0);
    check_joint(&S, 2, "hip", "trunk", -53.5, f, -70, 0, 0, 0, 0);
    check_limits_and_arms(&S, 20, 125, 0);
}

static void test_preset_compliant(void **state)
{
    eva_mode c = EVA_MODE_COMPLIANT;
    int i;
    (void)state;
    load_ok(COMPLIANT_PRESET, &S, NULL);
    assert_string_equal(S.model_file, "astronaut.sd");
    assert_string_equal(S.endpoint, "hand");
    assert_int_equal(S.bilateral, 1);
    assert_true(S.traj.radius == 0.075);
    assert_true(S.traj.period == 20);
    assert_true(S.traj.revolutions == 1);
    assert_true(S.traj.ramp == 0);
    assert_int_equal(S.njoint, 6);
    check_joint(&S, 0, "ankle", "shank", 21, c, -40, 40, 0, 0, 0);
    check_joint(&S, 1, "knee", "thigh", 48, c, 0, 120, 0, 0, 0);
    check_joint(&S, 2, "hip", "trunk", -53.5, c, -70, 0, 0, 0, 0);
    for (i = 0; i < 3; i++) {
        assert_true(S.joint[i].stiffness == 150);
        assert_true(S.joint[i].damping == 30);
        assert_int_equal(S.joint[i].has_rest, 0); /* rest = start */
    }
    check_limits_and_arms(&S, 0, 90, 0);
}

/* ------------------------------------------------------------------ */
/* malformed text                                                      */

#define MODEL "[model]\nfile = a.sd\n"                  /* lines 1-2 */
#define TRAJ "[trajectory]\nradius = 0.1\nperiod = 1\n" /* 3 lines */
#define OK MODEL TRAJ                                   /* lines 1-5 */

static const bad_case bad_cases[] = {
    /* unknown key: column of the key */
    {OK "[output]\n  stepp = 0.1\n", 7, 3, "unknown key 'output.stepp'"},
    {OK "[joint.hip]\nbody = trunk\nstifness = 3\n", 8, 1, "unknown key 'joint.hip.stifness'"},
    /* unknown section: column of its name */
    {OK "[trajectry]\n", 6, 2, "unknown section [trajectry]"},
    {OK "[joint]\n", 6, 2, "unknown section [joint]"},
    {OK "[joint.]\n", 6, 2, "bad joint name"},
    /* names and text reach CSV, JSON and plot titles: UTF-8 only (shown as
     * '?' in the message); a UTF-8 name is fine */
    {OK "[joint.wr\xffist]\n", 6, 2, "bad joint name in [joint.wr?ist]"},
    {OK "[joint.ab\xc3]\n", 6, 2, "bad joint name in [joint.ab?]"},
    {OK "[joint.\xed\xa0\x80]\n", 6, 2, "bad joint name"},
    {OK "[scenario]\nname = caf\xc3\n", 7, 8, "got 'caf?'"},
    /* bad numbers: column of the value */
    {MODEL "[trajectory]\nradius = abc\nperiod = 1\n", 4, 10,
     "key 'trajectory.radius': expected a length in metres >= 0, got 'abc' (not a number)"},
    {MODEL "[trajectory]\nradius = 0.1 m  # with a unit\nperiod = 1\n", 4, 10,
     "got '0.1 m' (not a number)"},
    {MODEL "[trajectory]\nradius = 0x1p-3\nperiod = 1\n", 4, 10, "not a number"},
    {MODEL "[trajectory]\nradius = 0.1\nperiod =   nan\n", 5, 12,
     "key 'trajectory.period': expected a time in seconds > 0, got 'nan' "
     "(not a finite number)"},
    {MODEL "[trajectory]\nradius = inf\nperiod = 1\n", 4, 10, "not a finite number"},
    {MODEL "[trajectory]\nradius = -infinity\nperiod = 1\n", 4, 10, "not a finite number"},
    {MODEL "[trajectory]\nradius = 1e999\nperiod = 1\n", 4, 10, "too large for a double"},
    {MODEL "[trajectory]\nradius =\nperiod = 1\n", 4, 9, "got nothing"},
    /* out of range */
    {MODEL "[trajectory]\nradius = -0.1\nperiod = 1\n", 4, 10,
     "expected a length in metres >= 0, got '-0.1' (out of range)"},
    {MODEL "[trajectory]\nradius = 0.1\nperiod = 0\n", 5, 10,
     "key 'trajectory.period': expected a time in seconds > 0, got '0'"},
    {OK "[trajectory]\n", 6, 2, "duplicate section [trajectory] (first at line 3)"},
    {MODEL "[trajectory]\nradius = 0.1\nperiod = 1\nrevolutions = -1\n", 6, 15,
     "expected a number of revolutions > 0"},
    {MODEL "[trajectory]\nradius = 0.1\nperiod = 1\ndirection = up\n", 6, 13,
     "expected ccw or cw"},
    {MODEL "[trajectory]\nradius = 0.1\nperiod = 1\nshape = square\n", 6, 9, "expected circle"},
    {MODEL "[trajectory]\nradius = 0.1\nperiod = 1\nramp = -1\n", 6, 8,
     "key 'trajectory.ramp'"},
    {OK "[solver]\nrtol = 1\n", 7, 8, "expected a relative tolerance > 0 and < 1"},
    {OK "[solver]\natol = 0\n", 7, 8, "expected an absolute tolerance > 0"},
    {OK "[output]\nstep = -0.01\n", 7, 8, "key 'output.step': expected a time in seconds > 0"},
    {"[model]\nfile = a.sd\nbilateral = maybe\n" TRAJ, 3, 13, "expected yes or no"},
    {"[model]\nfile = a.sd\nendpoint = left hand\n" TRAJ, 3, 12, "expected a body name"},
    {"[model]\nfile = a.sd # comment\nfile = b.sd\n" TRAJ, 3, 1,
     "duplicate key 'model.file' (first given at line 2)"},
    {OK "[joint.hip]\nbody = trunk\nstart = 400\n", 8, 9, "key 'joint.hip.start'"},
    /* joints */
    {OK "[joint.hip]\nbody = trunk\nmode = floppy\n", 8, 8,
     "key 'joint.hip.mode': expected fixed, compliant or driven, got 'floppy'"},
    {OK "[joint.hip]\nbody = trunk\nangle_limits = 40 -40\n", 8, 16,
     "key 'joint.hip.angle_limits'"},
    {OK "[joint.hip]\nbody = trunk\nangle_limits = 40 -40\n", 8, 16,
     "min is greater than max"},
    {OK "[joint.hip]\nbody = trunk\ntorque_limits = 5\n", 8, 17, "(one number)"},
    {OK "[joint.hip]\nbody = trunk\ntorque_limits = 1 2 3\n", 8, 17, "more than two numbers"},
    {OK "[joint.hip]\nbody = trunk\ntorque_limits = -5   x\n", 8, 22, "not a number"},
    {OK "[joint.hip]\nbody = trunk\nstiffness = -1\n", 8, 13,
     "expected a stiffness in N*m/rad >= 0"},
    {OK "[joint.hip]\nbody = trunk\ndamping = 1e400\n", 8, 11, "too large"},
    {OK "[joint.hip]\nstart = 3\n", 6, 1, "missing required key 'joint.hip.body'"},
    {OK "[joint.hip]\nbody = trunk\nmode = compliant\nstiffness = 1\n", 6, 1,
     "missing required key 'joint.hip.damping'"},
    {OK "[joint.hip]\nbody = trunk\n[joint.hip]\nbody = thigh\n", 8, 2,
     "duplicate section [joint.hip] (first at line 6)"},
    {OK "[joint.hip]\nbody = trunk\nbody = thigh\n", 8, 1, "duplicate key 'joint.hip.body'"},
    /* required keys and structure */
    {TRAJ "[model]\nendpoint = hand\n", 4, 1, "missing required key 'model.file'"},
    {MODEL "[trajectory]\nradius = 0.1\n", 3, 1, "missing required key 'trajectory.period'"},
    {MODEL, 2, 1, "missing required key 'trajectory.radius'"},
    {"radius = 0.1\n" OK, 1, 1, "comes before any [section] header"},
    {OK "[output\n", 6, 8, "expected ']'"},
    {OK "[output] step = 1\n", 6, 10, "unexpected text after ']'"},
    {OK "[output]\nstep 0.1\n", 7, 6, "expected '=' after the key"},
    {OK "[output]\n= 0.1\n", 7, 1, "expected a key before '='"},
    {OK "[scenario]\nname = a\001b\n", 7, 8, "key 'scenario.name'"},
};

static int read_scn(const char *text, const char *fname, void *s, eva_diag *d)
{
    return scn_parse(text, fname, s, d);
}

static void test_malformed(void **state)
{
    (void)state;
    bad_cases_check(bad_cases, sizeof bad_cases / sizeof bad_cases[0], "bad.eva", read_scn, &S);
}

static void test_structure_limits(void **state)
{
    eva_diag d;
    char *text = malloc(EVA_LINE_MAX * 2 + 200 * 70);
    size_t n;
    int i;
    (void)state;
    /* a line over EVA_LINE_MAX */
    n = (size_t)sprintf(text, OK "[scenario]\nname = ");
    memset(text + n, 'x', EVA_LINE_MAX);
    text[n + EVA_LINE_MAX] = '\0';
    assert_int_equal(scn_parse(text, "big.eva", &S, &d), -1);
    assert_int_equal(d.line, 7);
    assert_int_equal(d.col, EVA_LINE_MAX + 1);
    assert_non_null(strstr(d.msg, "longer than"));
    /* more joint sections than EVA_MAX_BODIES */
    n = (size_t)sprintf(text, OK);
    for (i = 0; i <= EVA_MAX_BODIES; i++)
        n += (size_t)sprintf(text + n, "[joint.j%d]\nbody = b%d\n", i, i);
    assert_int_equal(scn_parse(text, "many.eva", &S, &d), -1);
    assert_int_equal(d.line, 6 + 2 * EVA_MAX_BODIES);
    assert_non_null(strstr(d.msg, "too many joint sections"));
    /* exactly EVA_MAX_BODIES is fine */
    n = (size_t)sprintf(text, OK);
    for (i = 0; i < EVA_MAX_BODIES; i++)
        n += (size_t)sprintf(text + n, "[joint.j%d]\nbody = b%d\n", i, i);
    parse_ok(text, &S);
    assert_int_equal(S.njoint, EVA_MAX_BODIES);
    /* a name too long for a joint */
    sprintf(text, OK "[joint.%s]\nbody = x\n", "abcdefghijklmnopqrstuvwxyz0123456789");
    assert_int_equal(scn_parse(text, "long.eva", &S, &d), -1);
    assert_int_equal(d.line, 6);
    assert_non_null(strstr(d.msg, "bad joint name"));
    free(text);
}

/* What a file may look like: BOM, CR-LF, comments everywhere, blank lines,
 * spacing, case of enumerated words, defaults. */
static void test_lenient_forms(void **state)
{
    (void)state;
    parse_ok("\xEF\xBB\xBF# a scenario\r\n\r\n  [ model ]   # the model\r\n"
             "file=a b.sd\r\n[trajectory]\r\nradius\t=\t0.25#m\r\nperiod = 2.5e1\r\n"
             "direction = CW\r\n[joint.hip]\r\nbody = trunk\r\nmode = Driven\r\n"
             "rest =   # same as start\r\nangle_limits = \t-70\t 0 \r\ntorque_limits =\r\n",
             &S);
    assert_string_equal(S.model_file, "a b.sd");
    assert_true(S.traj.radius == 0.25);
    assert_true(S.traj.period == 25);
    assert_int_equal(S.traj.direction, EVA_DIR_CW);
    assert_int_equal(S.njoint, 1);
    assert_int_equal(S.joint[0].mode, EVA_MODE_DRIVEN);
    assert_int_equal(S.joint[0].has_rest, 0);
    assert_int_equal(S.joint[0].has_angle_limits, 1);
    assert_true(S.joint[0].angle_limits[0] == -70 && S.joint[0].angle_limits[1] == 0);
    assert_int_equal(S.joint[0].has_torque_limits, 0);
    assert_int_equal(S.joint[0].line, 9);
    /* defaults of keys not given */
    assert_string_equal(S.name, "");
    assert_string_equal(S.endpoint, "hand");
    assert_int_equal(S.bilateral, 0);
    assert_true(S.traj.revolutions == 1);
    assert_true(S.traj.center_angle == 0);
    assert_true(S.traj.ramp == 0);
    assert_true(S.step == 0.01);
    assert_true(S.rtol == 1e-8);
    assert_true(S.atol == 1e-10);
    assert_true(S.joint[0].start == 0);
    assert_true(S.joint[0].stiffness == 0 && S.joint[0].damping == 0);
    /* UTF-8 names and text are taken as they are */
    parse_ok("[scenario]\nname = \xc3\xa9paule \xe2\x86\x92 \xf0\x9f\x9a\x80\n[model]\nfile = a.sd\n"
             "[trajectory]\nradius = 0.1\nperiod = 1\n[joint.\xc3\xa9paule]\nbody = trunk\n", &S);
    assert_string_equal(S.name, "\xc3\xa9paule \xe2\x86\x92 \xf0\x9f\x9a\x80");
    assert_string_equal(S.joint[0].name, "\xc3\xa9paule");
}

/* ------------------------------------------------------------------ */
/* set / get                                                           */

static void test_set_get(void **state)
{
    eva_diag d;
    char buf[256];
    (void)state;
    load_ok(FIXED_PRESET, &S, NULL);

    assert_int_equal(scn_set_assign(&S, "trajectory.radius=0.1", &d), 0);
    assert_true(S.traj.radius == 0.1);
    assert_int_equal(scn_get(&S, "trajectory.radius", buf, sizeof buf), 0);
    assert_string_equal(buf, "0.1");
    assert_int_equal(scn_set_assign(&S, " joint.hip.stiffness = 200 ", &d), 0);
    assert_true(joint(&S, "hip")->stiffness == 200);
    set_ok(&S, "joint.hip.mode", "compliant");
    assert_int_equal(joint(&S, "hip")->mode, EVA_MODE_COMPLIANT);
    set_ok(&S, "joint.hip.rest", "-50");
    assert_int_equal(scn_get(&S, "joint.hip.rest", buf, sizeof buf), 0);
    assert_string_equal(buf, "-50");
    set_ok(&S, "joint.hip.rest", "");
    assert_int_equal(joint(&S, "hip")->has_rest, 0);
    assert_int_equal(scn_get(&S, "joint.hip.rest", buf, sizeof buf), 0);
    assert_string_equal(buf, "");
    set_ok(&S, "joint.wrist.torque_limits", "");
    assert_int_equal(joint(&S, "wrist")->has_torque_limits, 0);
    set_ok(&S, "joint.knee.torque_limits", "-10 10");
    assert_int_equal(scn_get(&S, "joint.knee.torque_limits", buf, sizeof buf), 0);
    assert_string_equal(buf, "-10 10");
    set_ok(&S, "model.bilateral", "no");
    assert_int_equal(scn_get(&S, "model.bilateral", buf, sizeof buf), 0);
    assert_string_equal(buf, "no");
    set_ok(&S, "solver.rtol", "1e-6");
    assert_int_equal(scn_get(&S, "solver.rtol", buf, sizeof buf), 0);
    assert_string_equal(buf, "1e-6");
    assert_int_equal(scn_get(&S, "scenario.name", buf, sizeof buf), 0);
    assert_string_equal(buf, "STS-63 Spartan handling, fixed lower body");

    /* a new joint NAME creates the section with body = NAME */
    set_ok(&S, "joint.neck.start", "5");
    assert_int_equal(S.njoint, 7);
    assert_string_equal(joint(&S, "neck")->body, "neck");
    assert_int_equal(joint(&S, "neck")->mode, EVA_MODE_FIXED);

    /* errors leave the scenario as it was and name the key */
    T = S;
    eva_diag_clear(&d);
    assert_int_equal(scn_set(&S, "trajectory.radius", "-1", &d), -1);
    assert_string_equal(d.file, "");
    assert_non_null(strstr(d.msg, "key 'trajectory.radius': expected a length in metres >= 0"));
    assert_int_equal(scn_set(&S, "joint.new.mode", "floppy", &d), -1);
    assert_non_null(strstr(d.msg, "key 'joint.new.mode': expected fixed, compliant or driven"));
    assert_int_equal(scn_set(&S, "joint.hip.angle_limits", "10 0", &d), -1);
    assert_int_equal(scn_set(&S, "scenario.name", "Test #3", &d), -1);
    assert_int_equal(scn_set(&S, "trajectory.radiuss", "1", &d), -1);
    assert_non_null(strstr(d.msg, "unknown key 'trajectory.radiuss'"));
    assert_int_equal(scn_set(&S, "nosuch.key", "1", &d), -1);
    assert_non_null(strstr(d.msg, "unknown key 'nosuch.key'"));
    assert_int_equal(scn_set(&S, "joint.hip", "1", &d), -1);
    assert_int_equal(scn_set(&S, "joint.hip.bogus", "1", &d), -1);
    assert_int_equal(scn_set(&S, "joint.h]p.start", "1", &d), -1);
    assert_int_equal(scn_set(&S, "radius", "1", &d), -1);
    assert_int_equal(scn_set_assign(&S, "trajectory.radius", &d), -1);
    assert_non_null(strstr(d.msg, "expected KEY=VALUE"));
    assert_int_equal(scn_set_assign(&S, "=1", &d), -1);
    assert_scn_equal(&T, &S);
    assert_int_equal(T.njoint, S.njoint);

    assert_int_equal(scn_get(&S, "joint.nosuch.start", buf, sizeof buf), -1);
    assert_int_equal(scn_get(&S, "trajectory.nosuch", buf, sizeof buf), -1);
}

/* Every key of the table can be read, and setting what was read changes
 * nothing; each key is in the table once. */
static void test_key_list(void **state)
{
    char key[160], val[EVA_PATH_MAX];
    int i, j;
    (void)state;
    load_ok(COMPLIANT_PRESET, &S, NULL);
    set_ok(&S, "joint.hip.rest", "-40");
    for (i = 0; i < scn_nkeys; i++) {
        const char *elem;
        tu_key_instance(&scn_keys[i], key, sizeof key, &elem);
        tu_key_element(&S, &scn_keys[i]);
        if (scn_get(&S, key, val, sizeof val))
            fail_msg("scn_get(%s) failed", key);
        T = S;
        set_ok(&T, key, val);
        assert_scn_equal(&S, &T);
        for (j = 0; j < i; j++)
            if (scn_keys[j].sec == scn_keys[i].sec &&
                strcmp(scn_keys[j].name, scn_keys[i].name) == 0)
                fail_msg("key %s is in the table twice", key);
    }
}

/* Every key's value as text equal in a and b, for every element of a
 * (hidden ones aside) that b has too. */
static void assert_keys_equal(const eva_scenario *a, const eva_scenario *b)
{
    char key[160], va[EVA_PATH_MAX + 8], vb[EVA_PATH_MAX + 8];
    int k, i;
    for (k = 0; k < scn_nkeys; k++) {
        const scn_key *K = &scn_keys[k];
        if (scn_sections[K->sec].kind == SCN_PLAIN) {
            scn_key_name(K, NULL, key, sizeof key);
            assert_int_equal(scn_get(a, key, va, sizeof va), 0);
            assert_int_equal(scn_get(b, key, vb, sizeof vb), 0);
            if (strcmp(va, vb) != 0)
                fail_msg("%s: '%s' became '%s'", key, va, vb);
            continue;
        }
        for (i = 0; K->sec == SCN_SEC_JOINT && i < a->njoint; i++) {
            scn_key_name(K, a->joint[i].name, key, sizeof key);
            assert_int_equal(scn_get(a, key, va, sizeof va), 0);
            if (scn_get(b, key, vb, sizeof vb) != 0)
                fail_msg("%s missing after the round trip", key);
            if (strcmp(va, vb) != 0)
                fail_msg("%s: '%s' became '%s'", key, va, vb);
        }
    }
}

/* Set key (an element's key as tu_key_instance names it) to a valid value
 * other than the one it has: a number, pair, word or text by its kind. */
static void set_other_value(eva_scenario *s, const scn_key *k, const char *key)
{
    static const char *const nums[] = {"0.375", "2.5", "-12.25", "1e-3", "250", "1.625", "62.5",
                                       NULL};
    static const char *const pairs[] = {"-12.5 30.25", "0.125 0.5", NULL};
    static const char *const texts[] = {"round trip text", "other dir/model.sd", NULL};
    static const char *const names[] = {"trunk", "payload", NULL};
    const char *const *cand = (k->kind == SCN_PAIR || k->kind == SCN_VEC2) ? pairs
                              : k->kind == SCN_ENUM ? k->words
                              : k->kind == SCN_NAME ? names
                              : (k->kind == SCN_TEXT || k->kind == SCN_PATH) ? texts : nums;
    char was[EVA_PATH_MAX + 8], now[EVA_PATH_MAX + 8];
    eva_diag d;
    int i;
    assert_int_equal(scn_get(s, key, was, sizeof was), 0);
    if (k->kind == SCN_ENUM && !k->words[1])
        return; /* one possible value: round trip it as it is */
    for (i = 0; cand[i]; i++) {
        eva_scenario t = *s;
        if (scn_set(&t, key, cand[i], &d) != 0)
            continue;
        assert_int_equal(scn_get(&t, key, now, sizeof now), 0);
        if (strcmp(now, was) != 0) {
            *s = t;
            return;
        }
    }
    fail_msg("no test value for %s: add one to set_other_value", key);
}

/* For every key of the table: a changed value survives format and parse,
 * clean and keeping the original's layout; no other key moves. */
static void test_table_round_trip(void **state)
{
    char key[160], *text = NULL;
    eva_diag dd;
    int k;
    (void)state;
    load_ok(COMPLIANT_PRESET, &T, &text);
    for (k = 0; k < scn_nkeys; k++) {
        const char *elem, *orig[2] = {NULL, text};
        int f;
        S = T;
        tu_key_instance(&scn_keys[k], key, sizeof key, &elem);
        tu_key_element(&S, &scn_keys[k]);
        if (scn_keys[k].sec == SCN_SEC_CREW) {
            /* [crew] replaces model.file: a crew scenario of the preset */
            S.model_file[0] = '\0';
            S.model_line = S.model_col = 0;
            assert_int_equal(scn_set(&S, "crew.stature", "1.78", &dd), 0);
            assert_int_equal(scn_set(&S, "crew.mass", "80", &dd), 0);
        }
        set_other_value(&S, &scn_keys[k], key);
        for (f = 0; f < 2; f++) {
            eva_scenario *u = malloc(sizeof *u);
            char *out = scn_format(&S, orig[f]);
            assert_non_null(u);
            assert_non_null(out);
            parse_ok(out, u);
            assert_keys_equal(&S, u);
            free(out);
            free(u);
        }
    }
    free(text);
}

/* Every indexed family ([segment.N]): N = 1, 2, 3 ... in order. A file
 * whose first such section is N = 2 is an error at that header's line and
 * column; --set may add only the next N; get of a missing N fails. (Runs
 * for each SCN_INDEXED section the table holds.) */
static void test_indexed_families(void **state)
{
    char *text, *bad, key[160], val[EVA_PATH_MAX + 8];
    int sec, k, nfam = 0;
    eva_diag d;
    (void)state;
    text = tu_slurp(COMPLIANT_PRESET);
    assert_non_null(text);
    for (sec = 0; sec < SCN_NSEC; sec++) {
        const scn_section *F = &scn_sections[sec];
        size_t n = strlen(text) + 200;
        int lines = 1;
        const char *c;
        if (F->kind != SCN_INDEXED)
            continue;
        nfam++;
        for (k = 0; k < scn_nkeys && scn_keys[k].sec != (scn_sec_id)sec; k++)
            ;
        assert_true(k < scn_nkeys);
        for (c = text; *c; c++)
            lines += *c == '\n';
        bad = malloc(n);
        assert_non_null(bad);
        snprintf(bad, n, "%s\n[%s.2]\n", text, F->name);
        assert_int_equal(scn_parse(bad, "t.eva", &S, &d), -1);
        assert_int_equal(d.line, lines + 1);
        assert_int_equal(d.col, (int)strlen(F->name) + 3); /* at the N */
        free(bad);
        load_ok(COMPLIANT_PRESET, &S, NULL);
        scn_key_name(&scn_keys[k], "2", key, sizeof key);
        assert_int_equal(scn_get(&S, key, val, sizeof val), -1);
        assert_int_equal(scn_add(&S, (scn_sec_id)sec, "1", NULL), 0);
        scn_key_name(&scn_keys[k], "1", key, sizeof key);
        assert_int_equal(scn_get(&S, key, val, sizeof val), 0);
        scn_key_name(&scn_keys[k], "3", key, sizeof key);
        assert_int_equal(scn_set(&S, key, val, &d), -1); /* a gap */
        scn_key_name(&scn_keys[k], "2", key, sizeof key);
        assert_int_equal(scn_set(&S, key, val, &d), 0); /* the next one */
        assert_int_equal(scn_count(&S, (scn_sec_id)sec), 2);
    }
    free(text);
    (void)nfam; /* none yet is fine: the test covers families as they are added */
}

/* --set, then save and load: the override is what the file now says. */
static void test_set_round_trip(void **state)
{
    const char *sets[] = {"trajectory.radius=0.123", "trajectory.direction=cw",
                          "joint.elbow.start=100.25", "joint.ankle.mode=driven",
                          "joint.extra.body=payload", "scenario.name=  renamed  "};
    eva_diag d;
    char *out;
    size_t i;
    (void)state;
    load_ok(FIXED_PRESET, &S, NULL);
    for (i = 0; i < sizeof sets / sizeof sets[0]; i++)
        assert_int_equal(scn_set_assign(&S, sets[i], &d), 0);
    assert_string_equal(S.name, "renamed");
    out = scn_format(&S, NULL);
    assert_non_null(out);
    parse_ok(out, &T);
    assert_scn_equal(&S, &T);
    assert_true(T.traj.radius == 0.123);
    assert_int_equal(T.traj.direction, EVA_DIR_CW);
    assert_true(joint(&T, "elbow")->start == 100.25);
    assert_string_equal(joint(&T, "extra")->body, "payload");
    free(out);
}

/* Numbers come back bit for bit, in their shortest form. */
static void test_number_round_trip(void **state)
{
    static const char *const shortest[][2] = {
        {"0.15", "0.15"}, {"1e-08", "1e-8"}, {"1E-10", "1e-10"}, {"10", "10"},
        {"0.1e1", "1"}, {"+2.50", "2.5"}, {"1e300", "1e300"}, {"0.30000000000000004",
        "0.30000000000000004"}, {"123456789012345678", "1.2345678901234568e17"}, {"-0", "-0"},
    };
    uint64_t st = 12345;
    char in[64], buf[64];
    size_t i;
    (void)state;
    scn_defaults(&S);
    for (i = 0; i < sizeof shortest / sizeof shortest[0]; i++) {
        set_ok(&S, "trajectory.ramp", shortest[i][0]);
        assert_int_equal(scn_get(&S, "trajectory.ramp", buf, sizeof buf), 0);
        if (strcmp(buf, shortest[i][1]) != 0)
            fail_msg("%s formatted as %s, wanted %s", shortest[i][0], buf, shortest[i][1]);
    }
    for (i = 0; i < 20000; i++) {
        double v, back;
        uint64_t bits;
        st = st * 6364136223846793005ULL + 1442695040888963407ULL;
        bits = st & ~((uint64_t)1 << 63); /* positive */
        memcpy(&v, &bits, sizeof v);
        if (!isfinite(v))
            continue;
        snprintf(in, sizeof in, "%.17g", v);
        set_ok(&S, "trajectory.radius", in);
        assert_int_equal(scn_get(&S, "trajectory.radius", buf, sizeof buf), 0);
        set_ok(&S, "trajectory.radius", buf);
        back = S.traj.radius;
        if (!same_double(back, v))
            fail_msg("%.17g -> '%s' -> %.17g", v, buf, back);
    }
}

/* ------------------------------------------------------------------ */
/* save -> load                                                        */

/* Edits covering every kind of value, including ones a file does not
 * hold yet. */
static void edit(eva_scenario *s)
{
    set_ok(s, "scenario.name", "edited: 0.1 + 0.2");
    set_ok(s, "model.file", "../other/model file.sd");
    set_ok(s, "model.endpoint", "payload");
    set_ok(s, "model.bilateral", "no");
    set_ok(s, "trajectory.radius", "0.30000000000000004");
    set_ok(s, "trajectory.period", "7.7");
    set_ok(s, "trajectory.revolutions", "2.5");
    set_ok(s, "trajectory.direction", "cw");
    set_ok(s, "trajectory.center_angle", "-90");
    set_ok(s, "trajectory.ramp", "1.5");
    set_ok(s, "output.step", "0.005");
    set_ok(s, "solver.rtol", "1e-7");
    set_ok(s, "solver.atol", "3e-12");
    set_ok(s, "joint.ankle.mode", "compliant");  /* stiffness/damping must now be written */
    set_ok(s, "joint.knee.rest", "45.5");        /* key the file lacks */
    set_ok(s, "joint.hip.angle_limits", "");     /* limits removed */
    set_ok(s, "joint.wrist.torque_limits", "-1e-3 1e300");
    set_ok(s, "joint.elbow.start", "-0");
    set_ok(s, "joint.shoulder.body", "upperarm");
    set_ok(s, "joint.neck.body", "head");        /* a new section */
    set_ok(s, "joint.neck.mode", "compliant");
    set_ok(s, "joint.neck.stiffness", "0");
    set_ok(s, "joint.neck.damping", "0");
}

static void test_save_load_clean(void **state)
{
    char *out;
    (void)state;
    load_ok(FIXED_PRESET, &S, NULL);
    out = scn_format(&S, NULL);
    assert_non_null(out);
    parse_ok(out, &T);
    assert_scn_equal(&S, &T);
    /* the clean format says what the units are */
    assert_non_null(strstr(out, "radius = 0.15              # m\n"));
    assert_non_null(strstr(out, "\n[joint.wrist]\n"));
    free(out);

    edit(&S);
    out = scn_format(&S, NULL);
    assert_non_null(out);
    parse_ok(out, &T);
    assert_scn_equal(&S, &T);
    free(out);
    /* and from the compliant preset, and from bare defaults */
    load_ok(COMPLIANT_PRESET, &S, NULL);
    out = scn_format(&S, NULL);
    parse_ok(out, &T);
    assert_scn_equal(&S, &T);
    free(out);
    scn_defaults(&S);
    set_ok(&S, "model.file", "m.sd");
    out = scn_format(&S, NULL);
    parse_ok(out, &T);
    assert_scn_equal(&S, &T);
    free(out);
}

/* Split text into lines (pointers into a copy). */
static int split_lines(char *text, char **lines, int max)
{
    int n = 0;
    char *p = text;
    while (*p && n < max) {
        char *nl = strchr(p, '\n');
        lines[n++] = p;
        if (!nl)
            break;
        *nl = '\0';
        p = nl + 1;
    }
    return n;
}

static int has_line(char **lines, int n, const char *line)
{
    int i;
    for (i = 0; i < n; i++)
        if (strcmp(lines[i], line) == 0)
            return i;
    return -1;
}

static void test_save_load_keep(void **state)
{
    char *orig = NULL, *out, *oc, *nc;
    char *ol[200], *nl[200];
    int no, nn, i, at, knee, hip;
    (void)state;
    load_ok(FIXED_PRESET, &S, &orig);
    assert_non_null(orig);

    /* unchanged: the text comes back byte for byte */
    out = scn_format(&S, orig);
    assert_non_null(out);
    assert_string_equal(out, orig);
    free(out);

    /* edited: the same scenario comes back ... */
    edit(&S);
    out = scn_format(&S, orig);
    assert_non_null(out);
    parse_ok(out, &T);
    assert_scn_equal(&S, &T);

    /* ... every comment survives, unchanged lines are kept verbatim ... */
    oc = strdup(orig);
    nc = strdup(out);
    no = split_lines(oc, ol, 200);
    nn = split_lines(nc, nl, 200);
    for (i = 0; i < no; i++) {
        const char *hash = strchr(ol[i], '#');
        int found = 0, k;
        if (!hash)
            continue;
        for (k = 0; k < nn; k++)
            if (strstr(nl[k], hash))
                found = 1;
        if (!found)
            fail_msg("comment lost: %s", ol[i]);
    }
    assert_true(has_line(nl, nn, "# Lower body: fixed in the weightless neutral posture (study).")
                >= 0);
    assert_true(has_line(nl, nn, "shape = circle             # study") >= 0);
    /* ... changed values are rewritten in place, comment kept in its column ... */
    assert_true(has_line(nl, nn, "radius = 0.30000000000000004 # m (study)") >= 0);
    assert_true(has_line(nl, nn, "period = 7.7               # s per revolution (study)") >= 0);
    assert_true(has_line(nl, nn, "angle_limits =             # deg (SPEC table)") >= 0);
    assert_true(has_line(nl, nn, "torque_limits = -0.001 1e300 # N*m per side (SPEC table)")
                >= 0);
    assert_true(has_line(nl, nn, "radius = 0.15              # m (study)") < 0);
    /* ... keys the file lacked go at the end of their section ... */
    at = has_line(nl, nn, "rest = 45.5                # deg, spring rest angle; empty = start");
    knee = has_line(nl, nn, "[joint.knee]");
    hip = has_line(nl, nn, "[joint.hip]");
    assert_true(at > knee && at < hip);
    assert_true(has_line(nl, nn, "stiffness = 0              # N*m/rad (per side if bilateral)")
                > has_line(nl, nn, "[joint.ankle]"));
    /* ... and new sections at the end */
    at = has_line(nl, nn, "[joint.neck]");
    assert_true(at > has_line(nl, nn, "[joint.wrist]"));
    assert_true(has_line(nl, nn, "body = head                # the pin joint of this body") > at);
    free(oc);
    free(nc);

    /* a long comment and a value that grows: the line stays within
     * EVA_LINE_MAX (the comment moves above the key) */
    {
        char *big = malloc(EVA_LINE_MAX + 200), *o2, name[128];
        size_t n = (size_t)sprintf(big, OK "[scenario]\nname = x   # ");
        memset(big + n, 'c', EVA_LINE_MAX - 13);
        strcpy(big + n + EVA_LINE_MAX - 13, "\n");
        parse_ok(big, &U);
        memset(name, 'n', 127);
        name[127] = '\0';
        set_ok(&U, "scenario.name", name);
        o2 = scn_format(&U, big);
        parse_ok(o2, &T);
        assert_scn_equal(&U, &T);
        assert_non_null(strstr(o2, "# cccc"));
        free(o2);
        free(big);
        parse_ok(out, &T);
    }

    /* a second round on the saved text changes nothing more */
    {
        char *again = scn_format(&T, out);
        assert_string_equal(again, out);
        free(again);
    }
    free(out);
    free(orig);
}

static void test_save_file(void **state)
{
    char dir[] = "/tmp/evadyn-scn-XXXXXX", path[256], *orig = NULL, *text = NULL;
    eva_diag d;
    DIR *dp;
    struct dirent *de;
    int entries = 0;
    (void)state;
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/saved.eva", dir);
    load_ok(COMPLIANT_PRESET, &S, &orig);
    edit(&S);
    assert_int_equal(scn_save(&S, orig, path, &d), 0);
    load_ok(path, &T, &text);
    assert_scn_equal(&S, &T);
    assert_non_null(strstr(text, "# s per revolution (study)"));
    /* overwrite with the clean form */
    assert_int_equal(scn_save(&S, NULL, path, &d), 0);
    load_ok(path, &U, NULL);
    assert_scn_equal(&S, &U);
    /* no temporary left behind */
    dp = opendir(dir);
    assert_non_null(dp);
    while ((de = readdir(dp)))
        if (strcmp(de->d_name, ".") && strcmp(de->d_name, ".."))
            entries++;
    closedir(dp);
    assert_int_equal(entries, 1);
    /* a directory that does not exist is an error, not a crash */
    snprintf(path, sizeof path, "%s/no/such/dir.eva", dir);
    assert_int_equal(scn_save(&S, NULL, path, &d), -1);
    snprintf(path, sizeof path, "%s/saved.eva", dir);
    unlink(path);
    rmdir(dir);
    free(orig);
    free(text);
}

/* ------------------------------------------------------------------ */
/* resolve                                                             */

/* ground -pin- a -pin- b -weld- c ; a -pin- d (a branch): pins a, b, d. */
static void build_model(eva_model *m)
{
    static const double z[2] = {0, 0}, v[2] = {0, -0.5};
    eva_diag d;
    eva_model_init(m);
    assert_int_equal(eva_model_add_body(m, "a", -1, EVA_JOINT_PIN, 1, 0.1, v, z, &d), 0);
    assert_int_equal(eva_model_add_body(m, "b", 0, EVA_JOINT_PIN, 1, 0.1, v, v, &d), 1);
    assert_int_equal(eva_model_add_body(m, "c", 1, EVA_JOINT_WELD, 1, 0.1, v, v, &d), 2);
    assert_int_equal(eva_model_add_body(m, "d", 0, EVA_JOINT_PIN, 1, 0.1, v, v, &d), 3);
    assert_int_equal(eva_model_finish(m, &d), 0);
    assert_int_equal(m->nq, 3);
}

#define RBASE "[model]\nfile = m.sd\nendpoint = c\n[trajectory]\nradius = 0.1\nperiod = 1\n"

/* The task's coordinate of scenario joint i, -1 none. */
static int coord_of(const eva_task *t, int i)
{
    int r;
    for (r = 0; r < t->nq; r++)
        if (t->joint[r].scn_joint == i)
            return r;
    return -1;
}

static void test_resolve(void **state)
{
    static eva_task t;
    eva_diag d;
    char *out, *text;
    (void)state;
    build_model(&M);
    text = "[model]\nfile = m.sd\nendpoint = c\n[trajectory]\nradius = 0.1\nperiod = 1\n"
           "[joint.jd]\nbody = d\nstart = 30\nmode = driven\n"
           "[joint.ja]\nbody = a\nstart = 10\n";
    parse_ok(text, &S);
    T = S;
    assert_int_equal(scn_resolve(&S, &M, &d), 0);
    /* the scenario is left as written: file order, no joint added */
    assert_scn_equal(&T, &S);
    assert_int_equal(S.njoint, 2);
    assert_string_equal(S.joint[0].name, "jd");
    assert_string_equal(S.joint[1].name, "ja");
    out = scn_format(&S, text); /* save after load: the file itself */
    assert_string_equal(out, text);
    free(out);
    out = scn_format(&S, NULL);
    assert_null(strstr(out, "[joint.b]"));
    assert_true(strstr(out, "[joint.jd]") < strstr(out, "[joint.ja]"));
    free(out);

    /* the mapping is the compiled task's: a <- ja, d <- jd, b a pin
     * without a section, fixed at 0 and named after its body */
    assert_int_equal(scn_compile_joints(&S, &M, &t, &d), 0);
    assert_int_equal(t.nq, 3);
    assert_int_equal(coord_of(&t, 1), 0);
    assert_int_equal(coord_of(&t, 0), 2);
    assert_string_equal(t.joint[0].name, "ja");
    assert_close(t.joint[0].start, 10 * M_PI / 180, 1e-15);
    assert_string_equal(t.joint[1].name, "b");
    assert_int_equal(t.joint[1].scn_joint, -1);
    assert_int_equal(t.joint[1].mode, EVA_MODE_FIXED);
    assert_true(t.joint[1].start == 0);
    assert_int_equal(t.joint[1].line, 0);
    assert_string_equal(t.joint[2].name, "jd");
    assert_int_equal(t.joint[2].mode, EVA_MODE_DRIVEN);
    assert_int_equal(t.joint[2].line, 7);
    /* the pin without a section shows its defaults, and a set adds it at the end */
    {
        char buf[64];
        double v;
        assert_int_equal(scn_get(&S, "joint.b.mode", buf, sizeof buf), -1);
        assert_int_equal(scn_get_or_default(&S, "joint.b.mode", buf, sizeof buf), 0);
        assert_string_equal(buf, "fixed");
        assert_int_equal(scn_get_number_or_default(&S, "joint.b.rest", &v), 0);
        assert_true(v == 0);
        assert_int_equal(scn_get_or_default(&S, "joint.b.body", buf, sizeof buf), 0);
        assert_string_equal(buf, "b");
    }
    T = S;
    set_ok(&T, "joint.b.start", "5");
    assert_int_equal(scn_resolve(&T, &M, &d), 0);
    assert_int_equal(T.njoint, 3);
    assert_string_equal(T.joint[2].name, "b");
    assert_true(T.joint[2].start == 5);
    out = scn_format(&T, text);
    assert_non_null(strstr(out, "[joint.b]\nbody = b"));
    assert_int_equal(strncmp(out, text, strlen(text)), 0); /* the file first, as it was */
    free(out);
    assert_int_equal(scn_compile_joints(&T, &M, &t, &d), 0);
    assert_int_equal(t.joint[1].scn_joint, 2);
    assert_close(t.joint[1].start, 5 * M_PI / 180, 1e-15);

    /* a pin's name already taken by a joint of the file gets a suffix */
    parse_ok(RBASE "[joint.b]\nbody = d\n", &S);
    assert_int_equal(scn_resolve(&S, &M, &d), 0);
    assert_int_equal(S.njoint, 1);
    assert_int_equal(scn_compile_joints(&S, &M, &t, &d), 0);
    assert_string_equal(t.joint[1].name, "b_2");
    assert_string_equal(t.joint[2].name, "b");
    assert_string_equal(t.joint[0].name, "a");
}

static void test_resolve_errors(void **state)
{
    eva_diag d;
    (void)state;
    build_model(&M);
    /* no such body: at the joint's section line, naming the pin bodies */
    parse_ok(RBASE "[joint.ja]\nbody = a\n[joint.jx]\nbody = x\n", &S);
    T = S;
    assert_int_equal(scn_resolve(&S, &M, &d), -1);
    assert_string_equal(d.file, "t.eva");
    assert_int_equal(d.line, 9);
    assert_int_equal(d.col, 1);
    assert_non_null(strstr(d.msg, "joint 'jx'"));
    assert_non_null(strstr(d.msg, "'x'"));
    assert_non_null(strstr(d.msg, "a, b, d"));
    assert_scn_equal(&T, &S); /* unchanged on failure */
    /* a welded body */
    parse_ok(RBASE "[joint.jc]\nbody = c\n", &S);
    assert_int_equal(scn_resolve(&S, &M, &d), -1);
    assert_int_equal(d.line, 7);
    assert_non_null(strstr(d.msg, "welded"));
    assert_non_null(strstr(d.msg, "a, b, d"));
    /* two joints on one body */
    parse_ok(RBASE "[joint.j1]\nbody = b\n[joint.j2]\nbody = b\n", &S);
    assert_int_equal(scn_resolve(&S, &M, &d), -1);
    assert_int_equal(d.line, 9);
    assert_non_null(strstr(d.msg, "'j1'"));
    assert_non_null(strstr(d.msg, "'j2'"));
    /* endpoint not a body */
    parse_ok("[model]\nfile = m.sd\nendpoint = hand\n[trajectory]\nradius = 0.1\nperiod = 1\n",
             &S);
    assert_int_equal(scn_resolve(&S, &M, &d), -1);
    assert_non_null(strstr(d.msg, "model.endpoint"));
    assert_non_null(strstr(d.msg, "'hand'"));
    /* values out of range in a hand-edited struct */
    parse_ok(RBASE, &S);
    S.traj.radius = NAN;
    assert_int_equal(scn_resolve(&S, &M, &d), -1);
    assert_non_null(strstr(d.msg, "trajectory.radius"));
    parse_ok(RBASE "[joint.ja]\nbody = a\n", &S);
    S.joint[0].angle_limits[0] = 5;
    S.joint[0].angle_limits[1] = -5;
    S.joint[0].has_angle_limits = 1;
    assert_int_equal(scn_resolve(&S, &M, &d), -1);
    assert_int_equal(d.line, 7);
    assert_non_null(strstr(d.msg, "joint.ja.angle_limits"));
}

static void test_model_path(void **state)
{
    char buf[EVA_PATH_MAX];
    (void)state;
    scn_defaults(&S);
    snprintf(S.model_file, sizeof S.model_file, "astronaut.sd");
    snprintf(S.path, sizeof S.path, "../presets/x.eva");
    scn_model_path(&S, buf, sizeof buf);
    assert_string_equal(buf, "../presets/astronaut.sd");
    snprintf(S.path, sizeof S.path, "x.eva");
    scn_model_path(&S, buf, sizeof buf);
    assert_string_equal(buf, "astronaut.sd");
    snprintf(S.path, sizeof S.path, "/x.eva");
    scn_model_path(&S, buf, sizeof buf);
    assert_string_equal(buf, "/astronaut.sd");
    snprintf(S.path, sizeof S.path, "a/b/x.eva");
    snprintf(S.model_file, sizeof S.model_file, "/abs/m.sd");
    scn_model_path(&S, buf, sizeof buf);
    assert_string_equal(buf, "/abs/m.sd");
}

/* ------------------------------------------------------------------ */
/* load.c: the whole sequence with the shipped astronaut               */

static void test_load_sequence(void **state)
{
    const char *sets[] = {"trajectory.radius=0.1", "joint.hip.mode=compliant",
                          "joint.hip.stiffness=200", "joint.hip.damping=10"};
    const char *bad[] = {"trajectory.radius=0.1", "trajectory.radius=abc"};
    const char *badbody[] = {"joint.hip.body=payload"};
    static const char *const order[] = {"ankle", "knee", "hip", "shoulder", "elbow", "wrist"};
    eva_diag d;
    char *text = NULL, buf[EVA_PATH_MAX];
    int i;
    (void)state;
    eva_diag_clear(&d);
    if (eva_load(FIXED_PRESET, sets, 4, &S, &text, &M, &d)) {
        eva_diag_format(&d, buf, sizeof buf);
        fail_msg("%s", buf);
    }
    assert_non_null(text);
    assert_int_equal(M.nq, 6);
    assert_int_equal(S.njoint, 6);
    for (i = 0; i < 6; i++) {
        assert_string_equal(S.joint[i].name, order[i]); /* the file's order, the model's too */
        assert_int_equal(M.body[M.q_body[i]].q, i);
        assert_string_equal(M.body[M.q_body[i]].name, S.joint[i].body);
    }
    assert_true(S.traj.radius == 0.1);
    assert_int_equal(joint(&S, "hip")->mode, EVA_MODE_COMPLIANT);
    free(text);
    /* loading (which resolves) and saving gives the file back, byte for byte */
    {
        static const char *const presets[] = {FIXED_PRESET, COMPLIANT_PRESET};
        for (i = 0; i < 2; i++) {
            char *again;
            text = NULL;
            assert_int_equal(eva_load(presets[i], NULL, 0, &S, &text, &M, &d), 0);
            again = scn_format(&S, text);
            assert_string_equal(again, text);
            free(again);
            free(text);
        }
    }

    /* a bad --set: no file, says which --set */
    T = S;
    assert_int_equal(eva_load(FIXED_PRESET, bad, 2, &S, NULL, &M, &d), -1);
    assert_string_equal(d.file, "");
    assert_non_null(strstr(d.msg, "--set trajectory.radius=abc: "));
    assert_non_null(strstr(d.msg, "expected a length in metres >= 0"));
    assert_scn_equal(&T, &S); /* untouched */
    /* a --set naming a welded body fails at resolve */
    assert_int_equal(eva_load(FIXED_PRESET, badbody, 1, &S, NULL, &M, &d), -1);
    assert_non_null(strstr(d.msg, "welded"));
    /* a missing scenario file */
    assert_int_equal(eva_load("no-such.eva", NULL, 0, &S, NULL, &M, &d), -1);
    assert_string_equal(d.file, "no-such.eva");

    /* both presets load and resolve as they are */
    assert_int_equal(eva_load(COMPLIANT_PRESET, NULL, 0, &S, NULL, &M, &d), 0);
    assert_int_equal(S.njoint, 6);
    /* reload after editing model.file to something missing keeps the old model */
    set_ok(&S, "model.file", "missing.sd");
    T = S;
    assert_int_equal(eva_reload_model(&S, &M, &d), -1);
    assert_non_null(strstr(d.file, "missing.sd"));
    assert_int_equal(M.nq, 6);
}

/* Where a file gave a joint's spring keys and suit.pressure is kept (the
 * value's line and column), an edit forgets it; the spring bound points
 * there, and at the --set that gave the value otherwise. */
static void test_spring_key_places(void **state)
{
    static const char *const text =
        "[model]\nfile = a.sd\n[suit]\nmodel = custom\npressure = 10\n"
        "[joint.hip]\nbody = trunk\nmode = compliant\nstiffness =   150\ndamping = 30\n"
        "suit_stiffness = 2\nsuit_hysteresis = 1\n" TRAJ;
    const char *sets[] = {"joint.hip.mode=compliant", "joint.hip.stiffness=150",
                          "joint.hip.damping=1", "joint.hip.stiffness = 1e50"};
    static eva_task tk; /* large */
    const eva_joint_cfg *j;
    const eva_task_joint *tj;
    eva_diag d;
    int hip;
    (void)state;
    assert_int_equal(sdfile_read("../presets/astronaut.sd", &M, &d), 0);
    parse_ok(text, &S);
    j = joint(&S, "hip");
    assert_int_equal(j->stiffness_line, 9);
    assert_int_equal(j->stiffness_col, 15);
    assert_int_equal(j->damping_line, 10);
    assert_int_equal(j->damping_col, 11);
    assert_int_equal(j->suit_stiffness_line, 11);
    assert_int_equal(j->suit_hysteresis_line, 12);
    assert_int_equal(S.suit_pressure_line, 5);
    assert_int_equal(S.suit_pressure_col, 12);
    /* the compiled task carries the places, and its check points there */
    assert_int_equal(scn_compile(&S, &M, &tk, &d), 0);
    hip = M.body[eva_model_find_body(&M, "trunk")].q;
    tj = &tk.joint[hip];
    assert_int_equal(tj->stiffness_at.line, 9);
    assert_int_equal(tj->stiffness_at.col, 15);
    assert_int_equal(tj->damping_at.line, 10);
    assert_int_equal(tj->suit_stiffness_at.line, 11);
    assert_int_equal(tj->suit_hysteresis_at.line, 12);
    assert_int_equal(tk.suit_pressure_at.line, 5);
    assert_string_equal(tk.file, "t.eva");
    assert_int_equal(scn_check_springs(&tk, &d), 0);
    tk.joint[hip].stiffness = 1e50;
    assert_int_equal(scn_check_springs(&tk, &d), -1);
    assert_int_equal(d.line, 9);
    assert_int_equal(d.col, 15);
    /* over the bound in the file: at the value (scn_resolve and scn_compile) */
    S.joint[scn_find_joint(&S, "hip")].stiffness = 1e50;
    assert_int_equal(scn_resolve(&S, &M, &d), -1);
    assert_int_equal(d.line, 9);
    assert_int_equal(d.col, 15);
    assert_non_null(strstr(d.msg, "key 'joint.hip.stiffness': the spring of joint 'hip', "
                                  "1e+50 + suit 2 = 1e+50 N*m/rad, is too stiff"));
    assert_int_equal(scn_compile(&S, &M, &tk, &d), -1);
    assert_int_equal(d.line, 9);
    assert_int_equal(d.col, 15);
    assert_non_null(strstr(d.msg, "key 'joint.hip.stiffness': the spring of joint 'hip', "
                                  "1e+50 + suit 2 = 1e+50 N*m/rad, is too stiff"));
    /* an edit forgets the place */
    set_ok(&S, "joint.hip.stiffness", "1e50");
    set_ok(&S, "suit.pressure", "20");
    j = joint(&S, "hip");
    assert_int_equal(j->stiffness_line, 0);
    assert_int_equal(j->stiffness_col, 0);
    assert_int_equal(j->damping_line, 10);
    assert_int_equal(S.suit_pressure_line, 0);
    assert_int_equal(scn_resolve(&S, &M, &d), -1);
    assert_int_equal(d.line, 0);
    assert_int_equal(scn_compile(&S, &M, &tk, &d), -1);
    assert_int_equal(d.line, 0);
    /* the loader names the (last) --set that gave the value */
    assert_int_equal(eva_load(FIXED_PRESET, sets, 4, &S, NULL, &M, &d), -1);
    assert_string_equal(d.file, "");
    assert_non_null(strstr(d.msg, "--set joint.hip.stiffness = 1e50: key 'joint.hip.stiffness': "
                                  "1e+50 N*m/rad is too stiff for the solver; the largest "
                                  "meaningful value is "));
    assert_non_null(strstr(d.msg, "mode = fixed"));
}

/* Keys the joint's mode or the suit model ignores are warnings, one a
 * line, at the joint's section. */
static void test_warnings(void **state)
{
    char *buf = NULL, want[160];
    size_t len = 0;
    FILE *mem;
    (void)state;
    load_ok(FIXED_PRESET, &S, NULL);
    set_ok(&S, "joint.shoulder.stiffness", "100"); /* driven: ignored */
    set_ok(&S, "joint.hip.damping", "3");          /* fixed: ignored */
    mem = open_memstream(&buf, &len);
    assert_non_null(mem);
    assert_int_equal(scn_warnings(&S, mem), 2);
    fclose(mem);
    snprintf(want, sizeof want, "evadyn: warning: %s:%d: joint.shoulder: stiffness and damping "
             "are ignored: the joint is driven", FIXED_PRESET, joint(&S, "shoulder")->line);
    assert_non_null(strstr(buf, want));
    assert_non_null(strstr(buf, "joint.hip: stiffness and damping are ignored: the joint is "
                                "fixed"));
    free(buf);
    load_ok(FIXED_PRESET, &S, NULL);
    set_ok(&S, "suit.model", "none");
    set_ok(&S, "joint.knee.suit_stiffness", "1");
    buf = NULL;
    mem = open_memstream(&buf, &len);
    assert_non_null(mem);
    assert_int_equal(scn_warnings(&S, mem), 1);
    fclose(mem);
    assert_non_null(strstr(buf, "joint.knee: suit_stiffness, suit_neutral and suit_hysteresis "
                                "are ignored: suit.model = none"));
    free(buf);
}

static void test_default_scenario(void **state)
{
    char buf[EVA_PATH_MAX];
    (void)state;
    setenv("EVADYN_PRESETS", "../presets", 1);
    assert_int_equal(eva_default_scenario("/nonexistent/evadyn", "sts63-compliant.eva", buf,
                                          sizeof buf), 0);
    assert_string_equal(buf, "../presets/sts63-compliant.eva");
    assert_int_equal(eva_default_scenario(NULL, "sts63-fixed", buf, sizeof buf), 0);
    assert_string_equal(buf, "../presets/sts63-fixed.eva");
    assert_int_equal(eva_default_scenario("x", "no-such-preset.eva", buf, sizeof buf), -1);
    unsetenv("EVADYN_PRESETS");
    /* next to the binary: argv0 ../build/evadyn -> ../build/presets (absent),
     * ../x/evadyn with presets beside it */
    assert_int_equal(eva_default_scenario("../presets/../evadyn", "sts63-fixed.eva", buf,
                                          sizeof buf), 0);
    assert_string_equal(buf, "../presets/../presets/sts63-fixed.eva");
}

/* ------------------------------------------------------------------ */
/* hostile input                                                       */

static void check_hostile(const char *text)
{
    eva_diag d;
    eva_diag_clear(&d);
    if (scn_parse(text, "fuzz.eva", &S, &d) == 0) {
        char *out = scn_format(&S, text), *clean = scn_format(&S, NULL);
        assert_non_null(out);
        assert_non_null(clean);
        parse_ok(out, &T);
        assert_scn_equal(&S, &T);
        parse_ok(clean, &T);
        assert_scn_equal(&S, &T);
        build_model(&M);
        (void)scn_resolve(&S, &M, &d);
        free(out);
        free(clean);
    } else {
        assert_true(d.line > 0);
        assert_true(d.msg[0] != '\0');
    }
}

static void test_hostile(void **state)
{
    static const char alphabet[] = "[]=#.\n \t-+0123456789eE.xjointbodymodefixed\r\001\377";
    char *orig = NULL, *buf;
    uint64_t st = 99;
    size_t n, i;
    int round;
    (void)state;
    load_ok(COMPLIANT_PRESET, &S, &orig);
    n = strlen(orig);
    buf = malloc(n + 64);
    for (round = 0; round < 3000; round++) {
        int edits = 1 + round % 8, e;
        memcpy(buf, orig, n + 1);
        for (e = 0; e < edits; e++) {
            size_t at;
            st = st * 6364136223846793005ULL + 1442695040888963407ULL;
            at = (size_t)(st >> 33) % n;
            buf[at] = alphabet[(st >> 17) % (sizeof alphabet - 1)];
        }
        check_hostile(buf);
    }
    for (round = 0; round < 2000; round++) {
        size_t len = 1 + round % 60;
        for (i = 0; i < len; i++) {
            st = st * 6364136223846793005ULL + 1442695040888963407ULL;
            buf[i] = alphabet[(st >> 17) % (sizeof alphabet - 1)];
        }
        buf[len] = '\0';
        check_hostile(buf);
    }
    check_hostile("");
    check_hostile("\n\n\n");
    free(buf);
    free(orig);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_preset_fixed),
        cmocka_unit_test(test_preset_compliant),
        cmocka_unit_test(test_malformed),
        cmocka_unit_test(test_structure_limits),
        cmocka_unit_test(test_lenient_forms),
        cmocka_unit_test(test_set_get),
        cmocka_unit_test(test_key_list),
        cmocka_unit_test(test_table_round_trip),
        cmocka_unit_test(test_indexed_families),
        cmocka_unit_test(test_set_round_trip),
        cmocka_unit_test(test_number_round_trip),
        cmocka_unit_test(test_save_load_clean),
        cmocka_unit_test(test_save_load_keep),
        cmocka_unit_test(test_save_file),
        cmocka_unit_test(test_resolve),
        cmocka_unit_test(test_resolve_errors),
        cmocka_unit_test(test_model_path),
        cmocka_unit_test(test_load_sequence),
        cmocka_unit_test(test_spring_key_places),
        cmocka_unit_test(test_warnings),
        cmocka_unit_test(test_default_scenario),
        cmocka_unit_test(test_hostile),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* scenario_keys.c — the key table: every scenario key once, with its
 * syntax, range, default, unit, flags and where its value lives; and the
 * one codec that reads and writes a value of any key (get, set, defaults,
 * lookup by full name). HACKING.md, "Adding a scenario key", says how to
 * add a key, a plain section or a family of sections.
 */
#include "scenario_impl.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "text.h"

/* ------------------------------------------------------------------ */
/* The tables                                                          */

static void joint_init(void *elem, const char *name)
{
    eva_joint_cfg *j = elem;
    snprintf(j->name, sizeof j->name, "%s", name);
    snprintf(j->body, sizeof j->body, "%s", name); /* body = NAME unless given */
}

const scn_section scn_sections[SCN_NSEC] = {
    [SCN_SEC_SCENARIO] = {.name = "scenario"},
    [SCN_SEC_MODEL] = {.name = "model"},
    [SCN_SEC_CREW] = {.name = "crew", .comment = "the body from anthropometry, instead of model.file"},
    [SCN_SEC_PAYLOAD] = {.name = "payload", .comment = "the body welded to the endpoint"},
    [SCN_SEC_TRAJECTORY] = {.name = "trajectory", .comment = "path of the endpoint body's c.m."},
    [SCN_SEC_OUTPUT] = {.name = "output"},
    [SCN_SEC_SOLVER] = {.name = "solver", .comment = "compliant runs only"},
    [SCN_SEC_CHECK] = {.name = "check", .comment = "how limits are judged (SPEC 12)"},
    [SCN_SEC_SEGMENT] = {.name = "segment", .kind = SCN_INDEXED, .example = "segment.1.duration",
                         .comment = "shape = path: one piece of the endpoint's path",
                         .array = offsetof(eva_scenario, seg),
                         .elem_size = sizeof(eva_segment_cfg),
                         .count = offsetof(eva_scenario, nseg), .max = EVA_MAX_SEGMENTS,
                         .line_off = offsetof(eva_segment_cfg, line)},
    [SCN_SEC_SUIT] = {.name = "suit", .comment = "the space suit's torque on every joint"},
    [SCN_SEC_JOINT] = {.name = "joint", .kind = SCN_NAMED, .example = "joint.hip.stiffness",
                       .array = offsetof(eva_scenario, joint),
                       .elem_size = sizeof(eva_joint_cfg),
                       .count = offsetof(eva_scenario, njoint), .max = EVA_MAX_BODIES,
                       .name_off = offsetof(eva_joint_cfg, name),
                       .line_off = offsetof(eva_joint_cfg, line),
                       .init = joint_init},
};

static const char *const w_yesno[] = {"no", "yes", NULL};
static const char *const w_shape[] = {"circle", "path", NULL};
static const char *const w_kind[] = {"line", "rotate", "hold", "arc", NULL};     /* path_kind */
static const char *const w_profile[] = {"minjerk", "constant", "smooth", NULL}; /* path_profile */
static const char *const w_direction[] = {"ccw", "cw", NULL};
static const char *const w_mode[] = {"fixed", "compliant", "driven", NULL};
static const char *const w_sex[] = {"male", "female", NULL}; /* eva_sex order */

int scn_has_crew(const eva_scenario *s)
{
    return s->crew.has_stature || s->crew.has_mass || s->crew.sex != EVA_SEX_MALE;
}

static int needs_crew(const void *base)
{
    return scn_has_crew(base);
}

static int needs_model_file(const void *base)
{
    return !scn_has_crew(base);
}
static const char *const w_suit[] = {"none", "emu", "custom", NULL};
static const char *const w_strength[] = {"table", "anderson2007", NULL};

static int needs_spring(const void *elem)
{
    return ((const eva_joint_cfg *)elem)->mode == EVA_MODE_COMPLIANT;
}

static int is_circle(const void *base)
{
    return ((const eva_scenario *)base)->traj.shape == EVA_SHAPE_CIRCLE;
}

static int is_arc(const void *elem)
{
    return ((const eva_segment_cfg *)elem)->kind == PATH_ARC;
}

static int is_smooth(const void *elem)
{
    return ((const eva_segment_cfg *)elem)->profile == PATH_SMOOTH;
}

/* Ranges of numbers. */
#define R_ANY .lo = -HUGE_VAL, .hi = HUGE_VAL
#define R_GE0 .lo = 0.0, .hi = HUGE_VAL
#define R_GT0 .lo = 0.0, .hi = HUGE_VAL, .open = 1
#define R_ANGLE .lo = -360.0, .hi = 360.0
#define R_TOL .lo = 0.0, .hi = 1.0, .open = 3
/* Where a value lives. */
#define S_AT(f) .off = offsetof(eva_scenario, f)
#define S_TEXT(f) S_AT(f), .size = sizeof(((eva_scenario *)0)->f)
#define J_AT(f) .off = offsetof(eva_joint_cfg, f)
#define J_TEXT(f) J_AT(f), .size = sizeof(((eva_joint_cfg *)0)->f)
#define J_HAS(f) .has_off = offsetof(eva_joint_cfg, f)
#define G_AT(f) .off = offsetof(eva_segment_cfg, f)
#define R_TURN .lo = -3600.0, .hi = 3600.0

#define EXPECT_BODY "a body name (1 to 31 bytes of UTF-8 text without spaces, '#', '=', '[' or ']')"
#define TOP SCN_F_ALWAYS

const scn_key scn_keys[] = {
    {SCN_SEC_SCENARIO, "name", SCN_TEXT, .flags = TOP, S_TEXT(name), .label = "name",
     .expect = "UTF-8 text of at most 127 bytes without '#' or control characters"},

    {SCN_SEC_MODEL, "file", SCN_PATH, .flags = SCN_F_MODEL, .needed = needs_model_file,
     S_TEXT(model_file), .label = "model file",
     .expect = "a file path (1 to 1023 characters without '#' or control characters)",
     .comment = "SD/FAST system description, relative to this file",
     .missing = " (the path of an SD/FAST .sd file) in [model], or a [crew] section"},
    {SCN_SEC_MODEL, "endpoint", SCN_NAME, .flags = TOP, S_TEXT(endpoint), .def = "hand",
     .label = "endpoint", .expect = EXPECT_BODY,
     .comment = "body whose c.m. pose follows the trajectory"},
    {SCN_SEC_MODEL, "bilateral", SCN_ENUM, .flags = TOP, S_AT(bilateral), .words = w_yesno,
     .def = "no", .label = "bilateral", .expect = "yes or no",
     .comment = "yes: report torques and limits per side"},

    {SCN_SEC_TRAJECTORY, "shape", SCN_ENUM, .flags = TOP, S_AT(traj.shape), .words = w_shape,
     .def = "circle", .label = "shape", .expect = "circle or path",
     .comment = "circle | path (the [segment.N] sections)"},
    {SCN_SEC_TRAJECTORY, "radius", SCN_NUM, .flags = TOP, .needed = is_circle, S_AT(traj.radius),
     R_GE0, .unit = "m", .def = "0.15", .label = "radius", .nudge = {0.005, 0.05},
     .expect = "a length in metres >= 0", .comment = "m"},
    {SCN_SEC_TRAJECTORY, "period", SCN_NUM, .flags = TOP, .needed = is_circle, S_AT(traj.period),
     R_GT0, .unit = "s", .def = "10", .label = "period", .nudge = {0.5, 5},
     .expect = "a time in seconds > 0", .comment = "s per revolution"},
    {SCN_SEC_TRAJECTORY, "revolutions", SCN_NUM, .flags = TOP, S_AT(traj.revolutions), R_GT0,
     .def = "1", .label = "revolutions", .nudge = {0.25, 1},
     .expect = "a number of revolutions > 0", .comment = "number of revolutions (> 0)"},
    {SCN_SEC_TRAJECTORY, "direction", SCN_ENUM, .flags = TOP, S_AT(traj.direction),
     .words = w_direction, .def = "ccw", .label = "direction", .expect = "ccw or cw",
     .comment = "ccw | cw, seen from +z"},
    {SCN_SEC_TRAJECTORY, "center_angle", SCN_NUM, .flags = TOP, S_AT(traj.center_angle),
     R_ANGLE, .unit = "deg", .label = "centre angle", .nudge = {5, 45},
     .expect = "an angle in degrees from -360 to 360",
     .comment = "deg, direction start -> centre, 0 = +x (anterior)"},
    {SCN_SEC_TRAJECTORY, "ramp", SCN_NUM, .flags = TOP, S_AT(traj.ramp), R_GE0, .unit = "s",
     .label = "ramp", .nudge = {0.5, 5}, .expect = "a time in seconds >= 0",
     .comment = "s to reach full path speed (0: start at full speed)"},

    {SCN_SEC_OUTPUT, "step", SCN_NUM, .flags = TOP, S_AT(step), R_GT0, .unit = "s",
     .def = "0.01", .label = "output step", .expect = "a time in seconds > 0",
     .comment = "s between samples"},

    {SCN_SEC_SOLVER, "rtol", SCN_NUM, .flags = TOP, S_AT(rtol), R_TOL, .def = "1e-8",
     .label = "rtol", .expect = "a relative tolerance > 0 and < 1",
     .comment = "relative tolerance"},
    {SCN_SEC_SOLVER, "atol", SCN_NUM, .flags = TOP, S_AT(atol), R_GT0, .def = "1e-10",
     .label = "atol", .expect = "an absolute tolerance > 0", .comment = "absolute tolerance"},

    /* [crew]: de Leva (1996) segments (crew.h); the ranges are what a
     * human can have (NASA's crew range 1.486-1.946 m is a warning, load.c) */
    {SCN_SEC_CREW, "stature", SCN_OPTNUM, .flags = SCN_F_MODEL, .needed = needs_crew,
     S_AT(crew.stature), .has_off = offsetof(eva_scenario, crew.has_stature), .lo = 0.5,
     .hi = 2.5, .open = 3, .unit = "m", .label = "stature", .nudge = {0.01, 0.1},
     .expect = "a stature in metres > 0.5 and < 2.5", .comment = "m"},
    {SCN_SEC_CREW, "mass", SCN_OPTNUM, .flags = SCN_F_MODEL, .needed = needs_crew,
     S_AT(crew.mass), .has_off = offsetof(eva_scenario, crew.has_mass), .lo = 20, .hi = 250,
     .open = 3, .unit = "kg", .label = "body mass", .nudge = {1, 10},
     .expect = "a body mass in kg > 20 and < 250", .comment = "kg"},
    {SCN_SEC_CREW, "sex", SCN_ENUM, .flags = SCN_F_MODEL, .needed = needs_crew, S_AT(crew.sex),
     .words = w_sex, .def = "male", .label = "sex", .expect = "male or female",
     .comment = "male | female: de Leva (1996) segment tables"},

    {SCN_SEC_PAYLOAD, "mass", SCN_OPTNUM, .flags = SCN_F_MODEL, S_AT(payload.mass),
     .has_off = offsetof(eva_scenario, payload.has_mass), R_GE0, .unit = "kg",
     .label = "payload mass", .nudge = {10, 100},
     .expect = "a mass in kg >= 0, or nothing (the model's)", .comment = "kg"},
    {SCN_SEC_PAYLOAD, "izz", SCN_OPTNUM, .flags = SCN_F_MODEL, S_AT(payload.izz),
     .has_off = offsetof(eva_scenario, payload.has_izz), R_GE0, .unit = "kg*m^2",
     .label = "payload Izz", .nudge = {1, 10},
     .expect = "a moment of inertia in kg*m^2 >= 0, or nothing (the model's)",
     .comment = "kg*m^2 about its c.m."},
    {SCN_SEC_PAYLOAD, "grip", SCN_VEC2, .flags = SCN_F_MODEL, S_AT(payload.grip),
     .has_off = offsetof(eva_scenario, payload.has_grip), .lo = -100, .hi = 100, .unit = "m",
     .label = "grip",
     .expect = "two lengths in metres 'distal sideways', each from -100 to 100, or nothing "
               "(the model's)",
     .comment = "m: c.m. beyond the endpoint c.m., distal along it, then sideways (+x)"},
    {SCN_SEC_PAYLOAD, "size", SCN_VEC2, .flags = SCN_F_MODEL, S_AT(payload.size),
     .has_off = offsetof(eva_scenario, payload.has_size), .lo = 0, .hi = 100, .open = 1,
     .unit = "m", .label = "size",
     .expect = "two lengths in metres 'width height', each > 0 and <= 100, or nothing",
     .comment = "m, width and height, for figures only"},
    {SCN_SEC_CHECK, "angle_tolerance", SCN_NUM, S_AT(check.angle_tolerance), R_GE0,
     .unit = "deg", .def = "0.1", .label = "angle tol", .nudge = {0.05, 0.5},
     .expect = "an angle in degrees >= 0",
     .comment = "deg: a violation up to this is 'at limit', not exceeded"},
    {SCN_SEC_CHECK, "torque_tolerance", SCN_NUM, S_AT(check.torque_tolerance), R_GE0,
     .unit = "N*m", .def = "0.1", .label = "torque tol", .nudge = {0.05, 0.5},
     .expect = "a torque in N*m >= 0",
     .comment = "N*m (per side if bilateral): the same for torque"},
    {SCN_SEC_CHECK, "failure_window", SCN_NUM, S_AT(check.failure_window), R_GE0,
     .unit = "s", .def = "0.1", .label = "fail window", .nudge = {0.05, 0.5},
     .expect = "a time in seconds >= 0",
     .comment = "s: samples this close before a failure are flagged, not summarised"},
    {SCN_SEC_SEGMENT, "kind", SCN_ENUM, .flags = SCN_F_REQUIRED | SCN_F_ALWAYS, G_AT(kind),
     .words = w_kind, .def = "line", .label = "kind", .expect = "line, rotate, hold or arc",
     .comment = "line | rotate | hold | arc"},
    {SCN_SEC_SEGMENT, "to", SCN_VEC2, G_AT(to), .has_off = offsetof(eva_segment_cfg, has_to),
     .lo = -100.0, .hi = 100.0, .unit = "m",
     .def = "0 0", .label = "to",
     .expect = "a displacement 'x y' in metres, each from -100 to 100 (nothing: 0 0)",
     .comment = "m, displacement of the endpoint c.m. (x anterior, y superior)"},
    {SCN_SEC_SEGMENT, "turn", SCN_NUM, G_AT(turn), R_TURN, .unit = "deg", .label = "turn",
     .nudge = {1, 10}, .expect = "an angle in degrees from -3600 to 3600",
     .comment = "deg, change of the endpoint's orientation (line, rotate, arc)"},
    {SCN_SEC_SEGMENT, "radius", SCN_NUM, G_AT(radius), R_GT0, .unit = "m", .needed = is_arc,
     .def = "0.1",
     .label = "radius", .nudge = {0.005, 0.05}, .expect = "a length in metres > 0",
     .comment = "m, arc radius",
     .missing = ": an arc needs its radius (m, > 0)"},
    {SCN_SEC_SEGMENT, "center_angle", SCN_NUM, G_AT(center_angle), R_ANGLE, .unit = "deg",
     .label = "centre angle", .nudge = {5, 45},
     .expect = "an angle in degrees from -360 to 360",
     .comment = "deg, direction segment start -> arc centre, 0 = +x"},
    {SCN_SEC_SEGMENT, "sweep", SCN_NUM, G_AT(sweep), R_TURN, .unit = "deg", .label = "sweep",
     .nudge = {5, 45}, .expect = "an angle in degrees from -3600 to 3600",
     .comment = "deg along the arc, positive ccw"},
    {SCN_SEC_SEGMENT, "duration", SCN_NUM, .flags = SCN_F_REQUIRED | SCN_F_ALWAYS,
     G_AT(duration), R_GT0, .unit = "s", .def = "1", .label = "duration", .nudge = {0.5, 5},
     .expect = "a time in seconds > 0", .comment = "s",
     .missing = ": every segment needs its duration (s, > 0), a turn or a hold too"},
    {SCN_SEC_SEGMENT, "profile", SCN_ENUM, G_AT(profile), .words = w_profile, .def = "minjerk",
     .label = "profile", .expect = "minjerk, constant or smooth",
     .comment = "minjerk (Flash & Hogan 1985) | constant | smooth"},
    {SCN_SEC_SEGMENT, "ramp", SCN_NUM, G_AT(ramp), R_GT0, .unit = "s", .needed = is_smooth,
     .def = "1",
     .label = "ramp", .nudge = {0.5, 5}, .expect = "a time in seconds > 0",
     .comment = "s, each ramp of a smooth profile (<= duration/2)",
     .missing = ": a smooth profile needs its ramp (s, > 0, at most duration/2)"},
    {SCN_SEC_SUIT, "model", SCN_ENUM, S_AT(suit_model), .words = w_suit, .def = "none",
     .label = "suit", .expect = "none, emu or custom",
     .comment = "none | emu (uncalibrated placeholder values) | custom (joint keys only)"},
    {SCN_SEC_SUIT, "pressure", SCN_NUM, S_AT(suit_pressure), R_GT0, .unit = "kPa",
     .def = "29.6", .label = "suit pressure", .nudge = {1, 5},
     .expect = "a pressure in kPa > 0", .comment = "kPa (EMU: 29.6 = 4.3 psi); scales emu values"},

    {SCN_SEC_JOINT, "body", SCN_NAME, .flags = SCN_F_REQUIRED | SCN_F_JOINTS, J_TEXT(body),
     .label = "body", .expect = EXPECT_BODY, .comment = "the pin joint of this body",
     .missing = "; expected " EXPECT_BODY " naming the body whose pin joint this is"},
    {SCN_SEC_JOINT, "start", SCN_NUM, .flags = SCN_F_ALWAYS, J_AT(start), R_ANGLE,
     .unit = "deg", .label = "start", .nudge = {1, 10},
     .expect = "an angle in degrees from -360 to 360", .comment = "deg at t = 0"},
    {SCN_SEC_JOINT, "mode", SCN_ENUM, .flags = SCN_F_ALWAYS, J_AT(mode), .words = w_mode,
     .def = "fixed", .label = "mode", .expect = "fixed, compliant or driven",
     .comment = "fixed | compliant | driven"},
    {SCN_SEC_JOINT, "stiffness", SCN_NUM, J_AT(stiffness), R_GE0, .unit = "N*m/rad",
     .needed = needs_spring, .label = "stiffness", .nudge = {10, 100},
     .expect = "a stiffness in N*m/rad >= 0", .comment = "N*m/rad (per side if bilateral)",
     .missing = ": a compliant joint needs stiffness (N*m/rad) and damping (N*m*s/rad)"},
    {SCN_SEC_JOINT, "damping", SCN_NUM, J_AT(damping), R_GE0, .unit = "N*m*s/rad",
     .needed = needs_spring, .label = "damping", .nudge = {5, 50},
     .expect = "a damping in N*m*s/rad >= 0", .comment = "N*m*s/rad (per side if bilateral)",
     .missing = ": a compliant joint needs stiffness (N*m/rad) and damping (N*m*s/rad)"},
    {SCN_SEC_JOINT, "rest", SCN_OPTNUM, J_AT(rest), J_HAS(has_rest), R_ANGLE, .unit = "deg",
     .label = "rest", .nudge = {1, 10},
     .expect = "an angle in degrees from -360 to 360, or nothing (rest = start)",
     .comment = "deg, spring rest angle; empty = start"},
    {SCN_SEC_JOINT, "angle_limits", SCN_PAIR, .flags = SCN_F_ALWAYS, J_AT(angle_limits),
     J_HAS(has_angle_limits), R_ANGLE, .unit = "deg", .label = "angle", .nudge = {1, 10},
     .expect = "two angles in degrees 'min max' with min <= max, each from -360 to 360, "
               "or nothing for no data",
     .comment = "deg min max, space-suit mobility; empty = no data"},
    {SCN_SEC_JOINT, "torque_limits", SCN_PAIR, .flags = SCN_F_ALWAYS, J_AT(torque_limits),
     J_HAS(has_torque_limits), R_ANY, .unit = "N*m", .label = "torque", .nudge = {1, 10},
     .expect = "two torques in N*m 'min max' with min <= max, or nothing for no data",
     .comment = "N*m min max (per side if bilateral); empty = no data"},
    {SCN_SEC_JOINT, "weight", SCN_NUM, J_AT(weight), R_GT0, .def = "1", .label = "weight",
     .nudge = {0.1, 1}, .expect = "a weight > 0",
     .comment = "driven joints beyond three: weight in the minimum-norm rates"},
    {SCN_SEC_JOINT, "suit_stiffness", SCN_OPTNUM, J_AT(suit_stiffness),
     J_HAS(has_suit_stiffness), R_GE0, .unit = "N*m/rad", .label = "suit stiffness",
     .nudge = {1, 10}, .expect = "a stiffness in N*m/rad >= 0, or nothing (the suit model's)",
     .comment = "N*m/rad (per side if bilateral) about suit_neutral; empty = suit model's"},
    {SCN_SEC_JOINT, "suit_neutral", SCN_OPTNUM, J_AT(suit_neutral), J_HAS(has_suit_neutral),
     R_ANGLE, .unit = "deg", .label = "suit neutral", .nudge = {1, 10},
     .expect = "an angle in degrees from -360 to 360, or nothing (the suit model's)",
     .comment = "deg, where the suit holds the joint by itself; empty = suit model's"},
    {SCN_SEC_JOINT, "suit_hysteresis", SCN_OPTNUM, J_AT(suit_hysteresis),
     J_HAS(has_suit_hysteresis), R_GE0, .unit = "N*m", .label = "suit hysteresis",
     .nudge = {0.5, 5}, .expect = "a torque in N*m >= 0, or nothing (the suit model's)",
     .comment = "N*m (per side if bilateral), tau_h*tanh(qdot/0.05 rad/s); empty = suit model's"},
    {SCN_SEC_JOINT, "strength", SCN_ENUM, J_AT(strength), .words = w_strength, .def = "table",
     .label = "strength", .expect = "table or anderson2007",
     .comment = "table (torque_limits) | anderson2007 (hip, knee, ankle)"},
    {SCN_SEC_JOINT, "strength_factor", SCN_OPTNUM, J_AT(strength_factor),
     J_HAS(has_strength_factor), R_GE0, .label = "strength factor", .nudge = {0.05, 0.25},
     .expect = "a factor >= 0, or nothing (1)",
     .comment = "multiplies strength (suit or glove reduction); empty = 1"},
};

const int scn_nkeys = (int)(sizeof scn_keys / sizeof scn_keys[0]);

/* The codec stores enums through an int. */
_Static_assert(sizeof(eva_mode) == sizeof(int) && sizeof(eva_direction) == sizeof(int) &&
                   sizeof(eva_shape) == sizeof(int) && sizeof(eva_suit_model) == sizeof(int) &&
                   sizeof(eva_strength_kind) == sizeof(int),
               "enum keys are stored as int");

/* ------------------------------------------------------------------ */
/* Elements of families                                                */

int scnk_count(const eva_scenario *s, scn_sec_id sec)
{
    const scn_section *S = &scn_sections[sec];
    int n;
    if (S->kind == SCN_PLAIN)
        return 1;
    memcpy(&n, (const char *)s + S->count, sizeof n);
    return n;
}

static void set_count(eva_scenario *s, scn_sec_id sec, int n)
{
    memcpy((char *)s + scn_sections[sec].count, &n, sizeof n);
}

void *scnk_base(eva_scenario *s, scn_sec_id sec, int i)
{
    const scn_section *S = &scn_sections[sec];
    if (S->kind == SCN_PLAIN)
        return s;
    assert(i >= 0 && i < S->max);
    return (char *)s + S->array + (size_t)i * S->elem_size;
}

const void *scnk_cbase(const eva_scenario *s, scn_sec_id sec, int i)
{
    return scnk_base((eva_scenario *)s, sec, i);
}

void scnk_elem_name(const eva_scenario *s, scn_sec_id sec, int i, char *buf, size_t n)
{
    const scn_section *S = &scn_sections[sec];
    if (S->kind == SCN_NAMED)
        snprintf(buf, n, "%s", (const char *)scnk_cbase(s, sec, i) + S->name_off);
    else if (S->kind == SCN_INDEXED)
        snprintf(buf, n, "%d", i + 1);
    else
        snprintf(buf, n, "%s", "");
}

int scnk_find_elem(const eva_scenario *s, scn_sec_id sec, const char *name, size_t len)
{
    int i, n = scnk_count(s, sec);
    char nm[EVA_NAME_MAX];
    for (i = 0; i < n; i++) {
        scnk_elem_name(s, sec, i, nm, sizeof nm);
        if (strlen(nm) == len && memcmp(nm, name, len) == 0)
            return i;
    }
    return -1;
}

int scnk_elem_line(const eva_scenario *s, scn_sec_id sec, int i)
{
    const scn_section *S = &scn_sections[sec];
    int line = 0;
    if (S->kind != SCN_PLAIN)
        memcpy(&line, (const char *)scnk_cbase(s, sec, i) + S->line_off, sizeof line);
    return line;
}

void scnk_elem_defaults(scn_sec_id sec, void *elem, const char *name)
{
    const scn_section *S = &scn_sections[sec];
    char err[400];
    size_t epos;
    int k;
    memset(elem, 0, S->elem_size);
    for (k = 0; k < scn_nkeys; k++)
        if (scn_keys[k].sec == sec && scn_keys[k].def) {
            int rc = scnk_set(elem, &scn_keys[k], scn_keys[k].def, err, sizeof err, &epos);
            assert(rc == 0); /* a default the key refuses is a table error */
            (void)rc;
        }
    if (S->init)
        S->init(elem, name);
}

int scnk_valid_elem(scn_sec_id sec, const char *s, size_t len)
{
    const scn_section *S = &scn_sections[sec];
    size_t i;
    long v = 0;
    if (S->kind == SCN_NAMED)
        return scnk_valid_name(s, len);
    if (len == 0 || len > 6 || s[0] == '0')
        return 0;
    for (i = 0; i < len; i++) {
        if (s[i] < '0' || s[i] > '9')
            return 0;
        v = 10 * v + (s[i] - '0');
    }
    return v >= 1 && v <= S->max;
}

int scnk_add_elem(eva_scenario *s, scn_sec_id sec, const char *name, size_t len)
{
    const scn_section *S = &scn_sections[sec];
    int n = scnk_count(s, sec);
    char nm[EVA_NAME_MAX];
    if (n >= S->max)
        return -1;
    snprintf(nm, sizeof nm, "%.*s", (int)len, name);
    scnk_elem_defaults(sec, scnk_base(s, sec, n), nm);
    set_count(s, sec, n + 1);
    return n;
}

/* ------------------------------------------------------------------ */
/* Names and messages                                                  */

int scnk_valid_name(const char *s, size_t len)
{
    size_t i;
    if (len == 0 || len >= EVA_NAME_MAX)
        return 0;
    for (i = 0; i < len; i++) {
        unsigned char c = (unsigned char)s[i];
        if (txt_ctrl(c) || c == ' ' || c == '#' || c == '=' || c == '[' || c == ']')
            return 0;
    }
    return txt_utf8_prefix(s, len) == len; /* names reach CSV, JSON and plot titles */
}

int scnk_find(scn_sec_id sec, const char *name, size_t len)
{
    int k;
    for (k = 0; k < scn_nkeys; k++)
        if (scn_keys[k].sec == sec && strlen(scn_keys[k].name) == len &&
            memcmp(scn_keys[k].name, name, len) == 0)
            return k;
    return -1;
}

void scnk_names(scn_sec_id sec, char *buf, size_t n)
{
    size_t used = 0;
    int k;
    buf[0] = '\0';
    for (k = 0; k < scn_nkeys; k++) {
        int w;
        if (scn_keys[k].sec != sec)
            continue;
        w = snprintf(buf + used, n - used, "%s%s", used ? ", " : "", scn_keys[k].name);
        if (w < 0 || (size_t)w >= n - used)
            return;
        used += (size_t)w;
    }
}

/* "NAME" or "N": how a family's element is spelled in patterns. */
static const char *elem_pattern(scn_sec_id sec)
{
    return scn_sections[sec].kind == SCN_INDEXED ? "N" : "NAME";
}

void scnk_section_list(char *buf, size_t n, int brackets)
{
    size_t used = 0;
    int sec;
    buf[0] = '\0';
    for (sec = 0; sec < SCN_NSEC; sec++) {
        const scn_section *S = &scn_sections[sec];
        const char *sep = sec == 0 ? "" : sec == SCN_NSEC - 1 ? " or " : ", ";
        char one[80];
        int w;
        if (S->kind == SCN_PLAIN)
            snprintf(one, sizeof one, brackets ? "[%s]" : "%s.KEY", S->name);
        else
            snprintf(one, sizeof one, brackets ? "[%s.%s]" : "%s.%s.KEY", S->name,
                     elem_pattern((scn_sec_id)sec));
        w = snprintf(buf + used, n - used, "%s%s", sep, one);
        if (w < 0 || (size_t)w >= n - used)
            return;
        used += (size_t)w;
    }
}

void scnk_full(const scn_key *k, const char *elem, char *buf, size_t n)
{
    if (scn_sections[k->sec].kind != SCN_PLAIN)
        snprintf(buf, n, "%s.%s.%s", scn_sections[k->sec].name, elem, k->name);
    else
        snprintf(buf, n, "%s.%s", scn_sections[k->sec].name, k->name);
}

void scn_key_name(const scn_key *k, const char *elem, char *buf, size_t n)
{
    scnk_full(k, elem ? elem : elem_pattern(k->sec), buf, n);
}

int scn_key_numeric(const scn_key *k)
{
    return k->kind == SCN_NUM || k->kind == SCN_OPTNUM;
}

/* ------------------------------------------------------------------ */
/* The value codec                                                     */

static double *num_at(void *base, const scn_key *k)
{
    return (double *)((char *)base + k->off);
}

static int *int_at(void *base, size_t off)
{
    return (int *)((char *)base + off);
}

static void fmt_pair(int has, const double v[2], char *buf, size_t n)
{
    char a[40], b[40];
    if (!has) {
        snprintf(buf, n, "%s", "");
        return;
    }
    txt_fmt_double(v[0], a, sizeof a);
    txt_fmt_double(v[1], b, sizeof b);
    snprintf(buf, n, "%s %s", a, b);
}

static const char *enum_word(const scn_key *k, int v)
{
    int i;
    for (i = 0; k->words[i]; i++)
        if (i == v)
            return k->words[i];
    return "?";
}

void scnk_get(const void *cbase, const scn_key *k, char *buf, size_t n)
{
    void *base = (void *)cbase; /* read only */
    switch (k->kind) {
    case SCN_NUM: txt_fmt_double(*num_at(base, k), buf, n); return;
    case SCN_OPTNUM:
        if (*int_at(base, k->has_off))
            txt_fmt_double(*num_at(base, k), buf, n);
        else
            snprintf(buf, n, "%s", "");
        return;
    case SCN_PAIR: case SCN_VEC2:
        fmt_pair(*int_at(base, k->has_off), num_at(base, k), buf, n);
        return;
    case SCN_ENUM: snprintf(buf, n, "%s", enum_word(k, *int_at(base, k->off))); return;
    case SCN_TEXT: case SCN_PATH: case SCN_NAME:
        snprintf(buf, n, "%s", (const char *)base + k->off);
        return;
    }
    buf[0] = '\0';
}

static int in_range(const scn_key *k, double v)
{
    return ((k->open & 1) ? v > k->lo : v >= k->lo) && ((k->open & 2) ? v < k->hi : v <= k->hi);
}

/* "expected X, got 'v' (why)" into err. */
static void expected(char *err, size_t errn, const char *expect, const char *v, const char *why)
{
    char e[80];
    if (*v)
        snprintf(err, errn, "expected %s, got '%s'%s", expect, txt_echo(v, strlen(v), SCNK_ECHO, e, sizeof e),
                 why);
    else
        snprintf(err, errn, "expected %s, got nothing", expect);
}

static const char *num_why(txt_num r)
{
    return r == TXT_NUM_OK ? " (out of range)" : txt_num_why(r);
}

static int want_num(const scn_key *k, const char *v, double *out, char *err, size_t errn)
{
    double x = 0.0;
    txt_num r = txt_parse_number(v, strlen(v), &x, NULL);
    if (r == TXT_NUM_OK && in_range(k, x)) {
        *out = x;
        return 0;
    }
    expected(err, errn, k->expect, v, num_why(r));
    return -1;
}

/* "min max" or nothing. *errpos: offset in v of the trouble. */
static int want_pair(const scn_key *k, const char *v, int *has, double out[2], char *err,
                     size_t errn, size_t *errpos)
{
    size_t off[3], len[3], i = 0;
    int ntok = 0, t;
    double x[2];
    while (v[i]) {
        while (txt_blank((unsigned char)v[i]))
            i++;
        if (!v[i] || ntok == 3)
            break;
        off[ntok] = i;
        while (v[i] && !txt_blank((unsigned char)v[i]))
            i++;
        len[ntok] = i - off[ntok];
        ntok++;
    }
    if (ntok == 0) {
        *has = 0;
        return 0;
    }
    if (ntok != 2) {
        expected(err, errn, k->expect, v, ntok == 1 ? " (one number)" : " (more than two numbers)");
        return -1;
    }
    for (t = 0; t < 2; t++) {
        txt_num r = txt_parse_number(v + off[t], len[t], &x[t], NULL);
        if (r != TXT_NUM_OK || !in_range(k, x[t])) {
            expected(err, errn, k->expect, v, num_why(r));
            *errpos = off[t];
            return -1;
        }
    }
    if (k->kind == SCN_PAIR && x[0] > x[1]) {
        expected(err, errn, k->expect, v, " (min is greater than max)");
        return -1;
    }
    *has = 1;
    out[0] = x[0];
    out[1] = x[1];
    return 0;
}

static int want_text(const scn_key *k, const char *v, char *dst, char *err, size_t errn)
{
    size_t len = strlen(v), i;
    int ok = len < k->size;
    if (k->kind == SCN_NAME)
        ok = len < k->size && scnk_valid_name(v, len);
    else if (k->kind == SCN_PATH && len == 0)
        ok = 0;
    else if (k->kind == SCN_TEXT)
        ok = len < k->size && txt_utf8_prefix(v, len) == len; /* printed in every output */
    for (i = 0; ok && i < len; i++)
        if (txt_ctrl((unsigned char)v[i]) || v[i] == '#')
            ok = 0;
    if (!ok) {
        expected(err, errn, k->expect, v, "");
        return -1;
    }
    memcpy(dst, v, len + 1);
    return 0;
}

int scnk_set(void *base, const scn_key *k, const char *v, char *err, size_t errn,
             size_t *errpos)
{
    double x = 0.0, pr[2] = {0.0, 0.0};
    int has = 0, i;
    *errpos = 0;
    switch (k->kind) {
    case SCN_NUM: return want_num(k, v, num_at(base, k), err, errn);
    case SCN_OPTNUM:
        if (*v && want_num(k, v, &x, err, errn))
            return -1;
        *int_at(base, k->has_off) = *v != '\0';
        *num_at(base, k) = x;
        return 0;
    case SCN_PAIR: case SCN_VEC2:
        if (want_pair(k, v, &has, pr, err, errn, errpos))
            return -1;
        *int_at(base, k->has_off) = has;
        memcpy(num_at(base, k), pr, sizeof pr);
        return 0;
    case SCN_ENUM:
        for (i = 0; k->words[i]; i++)
            if (txt_word_eq(v, k->words[i])) {
                *int_at(base, k->off) = i;
                return 0;
            }
        expected(err, errn, k->expect, v, "");
        return -1;
    case SCN_TEXT: case SCN_PATH: case SCN_NAME:
        return want_text(k, v, (char *)base + k->off, err, errn);
    }
    expected(err, errn, k->expect, v, "");
    return -1;
}

int scnk_required(const void *base, const scn_key *k)
{
    if (k->flags & SCN_F_REQUIRED)
        return 1;
    return k->needed && base && k->needed(base);
}

int scnk_differs_default(const void *base, const scn_key *k, const char *elem)
{
    char a[EVA_PATH_MAX + 8], b[EVA_PATH_MAX + 8];
    const scn_section *S = &scn_sections[k->sec];
    void *d;
    if (S->kind == SCN_PLAIN) {
        d = malloc(sizeof(eva_scenario));
        if (d)
            scn_defaults(d);
    } else {
        d = malloc(S->elem_size);
        if (d)
            scnk_elem_defaults(k->sec, d, elem);
    }
    if (!d)
        return 1;
    scnk_get(base, k, a, sizeof a);
    scnk_get(d, k, b, sizeof b);
    free(d);
    return strcmp(a, b) != 0;
}

/* ------------------------------------------------------------------ */
/* Defaults                                                            */

void scn_defaults(eva_scenario *s)
{
    char err[400];
    size_t epos;
    int k;
    memset(s, 0, sizeof *s);
    for (k = 0; k < scn_nkeys; k++)
        if (scn_sections[scn_keys[k].sec].kind == SCN_PLAIN && scn_keys[k].def) {
            int rc = scnk_set(s, &scn_keys[k], scn_keys[k].def, err, sizeof err, &epos);
            assert(rc == 0); /* a default the key refuses is a table error */
            (void)rc;
        }
}

const char *scn_mode_name(eva_mode m)
{
    return (unsigned)m < 3 ? w_mode[m] : "?";
}

const char *scn_direction_name(eva_direction d)
{
    return (unsigned)d < 2 ? w_direction[d] : "?";
}

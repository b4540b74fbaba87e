/* scenario.h — the task a planner states: model, hand path, joint modes,
 * limits, output and solver settings (.eva files, SPEC §3).
 *
 * eva_scenario is a plain value (copyable with `=`), so the session can keep
 * an undo history of them. It holds the file as the user wrote it: angles
 * in degrees, per-side values, joints in file order and only those the file
 * (or a set) names. What a run reads is the compiled task (scn_compile,
 * task.h): model coordinates, radians, both sides; nothing converts or
 * reorders the scenario itself.
 */
#ifndef EVA_SCENARIO_H
#define EVA_SCENARIO_H

#include <stddef.h>
#include <stdio.h>
#include "diag.h"
#include "evadyn.h"
#include "model.h"
#include "path_cfg.h"
#include "task.h"

typedef struct {
    char name[EVA_NAME_MAX];  /* NAME of the [joint.NAME] section */
    char body[EVA_NAME_MAX];  /* body whose pin joint this is, "" = NAME */
    double start;             /* deg, angle at t = 0 */
    eva_mode mode;            /* fixed | compliant | driven */
    double stiffness;         /* N*m/rad per side (compliant) */
    double damping;           /* N*m*s/rad per side (compliant) */
    int has_rest;             /* 0: rest = start */
    double rest;              /* deg, spring rest angle when has_rest */
    int has_angle_limits;     /* 0: no mobility data */
    double angle_limits[2];   /* deg, min max (space-suit mobility) */
    int has_torque_limits;    /* 0: no strength data */
    double torque_limits[2];  /* N*m per side, min max (strength) */
    double weight;            /* dimensionless > 0, driven joints: weight in the
                               * minimum-norm rates of a redundant arm (default 1) */
    int has_suit_stiffness;   /* 0: the suit model's value */
    double suit_stiffness;    /* N*m/rad per side, about suit_neutral */
    int has_suit_neutral;     /* 0: the suit model's value */
    double suit_neutral;      /* deg, where the suit holds the joint by itself */
    int has_suit_hysteresis;  /* 0: the suit model's value */
    double suit_hysteresis;   /* N*m per side, tau_h of -tau_h*tanh(qdot/omega0) */
    eva_strength_kind strength; /* where strength comes from (table by default) */
    int has_strength_factor;  /* 0: factor 1 */
    double strength_factor;   /* multiplies strength (suit or glove reduction) */
    int line;                 /* line of the section header, 0 if none */
    /* where a file gave these values (line, column of the value), 0 when
     * set otherwise (--set, an edit, a default): for messages about them */
    int mode_line, mode_col;
    int stiffness_line, stiffness_col;
    int damping_line, damping_col;
    int suit_stiffness_line, suit_stiffness_col;
    int suit_hysteresis_line, suit_hysteresis_col;
} eva_joint_cfg;

/* [crew]: the body from anthropometry instead of model.file (SPEC §10). */
typedef struct {
    int has_stature;          /* 0: not given */
    double stature;           /* m */
    int has_mass;             /* 0: not given */
    double mass;              /* kg, body mass */
    int sex;                  /* eva_sex: male | female (de Leva's table) */
} eva_crew_cfg;

/* [payload]: the body welded to the endpoint; each given key replaces the
 * model's value (SPEC §10). */
typedef struct {
    int has_mass;             /* 0: the model's */
    double mass;              /* kg */
    int has_izz;              /* 0: the model's */
    double izz;               /* kg*m^2 about its c.m. */
    int has_grip;             /* 0: the model's */
    double grip[2];           /* m: c.m. beyond the endpoint c.m., distal along the
                               * endpoint body, then sideways (+x of its frame) */
    int has_size;             /* 0: not given (figures draw a 0.3 m square) */
    double size[2];           /* m, width and height, figures only */
} eva_payload_cfg;

typedef struct eva_scenario {
    char path[EVA_PATH_MAX];       /* scenario file it was read from, "" if none */
    char name[128];                /* [scenario] name */
    char model_file[EVA_PATH_MAX]; /* [model] file, relative to the scenario file */
    int model_line, model_col;     /* where the model.file value was read, 0 when
                                    * set otherwise (--set, an edit, a default) */
    char endpoint[EVA_NAME_MAX];   /* [model] endpoint body */
    int endpoint_line, endpoint_col;       /* where model.endpoint was read, as model_line */
    int revolutions_line, revolutions_col; /* where trajectory.revolutions was read, likewise */
    int step_line, step_col;               /* where output.step was read, likewise */
    int suit_pressure_line, suit_pressure_col; /* where suit.pressure was read, likewise */
    int bilateral;                 /* [model] bilateral: torques/limits per side */
    eva_crew_cfg crew;             /* [crew], instead of model.file */
    eva_payload_cfg payload;       /* [payload] */
    eva_trajectory_cfg traj;       /* [trajectory] */
    double step;                   /* s, [output] step between samples */
    double rtol;                   /* [solver] relative tolerance */
    double atol;                   /* [solver] absolute tolerance */
    struct {
        double angle_tolerance;    /* deg: a violation up to this is "at limit" */
        double torque_tolerance;   /* N*m (per side when bilateral): the same for torque */
        double failure_window;     /* s: samples this close before a failure are flagged */
    } check;                       /* [check] (SPEC §12) */
    eva_suit_model suit_model;     /* [suit] model */
    double suit_pressure;          /* kPa, [suit] pressure (scales emu values) */
    int njoint;                    /* joint sections */
    eva_joint_cfg joint[EVA_MAX_BODIES];
    int nseg;                      /* [segment.N] sections, N = 1..nseg */
    eva_segment_cfg seg[EVA_MAX_SEGMENTS];
} eva_scenario;

/* ------------------------------------------------------------------ */
/* The key table (scenario_keys.c): every key once. Parsing, get/set,
 * saving, --help and the man page check, the explorer's rows, the sweep's
 * numeric test and undo's "joints changed" test all read it. HACKING.md
 * ("Adding a scenario key") says how to add a key, a section, a family. */

/* Sections, in the order the clean format writes them. */
typedef enum {
    SCN_SEC_SCENARIO, SCN_SEC_MODEL, SCN_SEC_TRAJECTORY, SCN_SEC_SEGMENT, SCN_SEC_OUTPUT,
    SCN_SEC_SOLVER, SCN_SEC_CREW, SCN_SEC_PAYLOAD,
    SCN_SEC_CHECK, SCN_SEC_SUIT,
    SCN_SEC_JOINT,
    SCN_NSEC
} scn_sec_id;

typedef enum {
    SCN_PLAIN = 0,   /* [name], at most once; values live in eva_scenario */
    SCN_NAMED,       /* [name.NAME], one element per NAME (joint.hip) */
    SCN_INDEXED      /* [name.N], N = 1, 2, 3 ... in order, no gaps */
} scn_sec_kind;

typedef struct {
    const char *name;     /* "trajectory", "joint" */
    scn_sec_kind kind;    /* plain section or a family */
    const char *comment;  /* written after the header by the clean format, NULL: none */
    const char *example;  /* families: a full key for messages ("joint.hip.stiffness") */
    /* Families only (0 for plain sections): where the elements live. */
    size_t array;         /* offsetof(eva_scenario, ARRAY): first element */
    size_t elem_size;     /* bytes of one element */
    size_t count;         /* offsetof(eva_scenario, COUNT), an int */
    int max;              /* capacity of the array */
    size_t name_off;      /* SCN_NAMED: offset of the char[EVA_NAME_MAX] name */
    size_t line_off;      /* offset of the int header line (0 when not from a file) */
    void (*init)(void *elem, const char *name); /* after the key defaults: the rest
                           * of a new element (name is its NAME or N), NULL: none */
} scn_section;

typedef enum {
    SCN_NUM,      /* double */
    SCN_OPTNUM,   /* double or nothing: an int presence flag at has_off */
    SCN_PAIR,     /* 'min max' (double[2], min <= max) or nothing (has_off) */
    SCN_VEC2,     /* 'a b' (double[2], any order) or nothing (has_off) */
    SCN_ENUM,     /* int, one of words[] (any case); the index is the value */
    SCN_TEXT,     /* char[size], no '#' or control characters */
    SCN_PATH,     /* same, not empty */
    SCN_NAME      /* a body / joint name (1 to EVA_NAME_MAX-1, no blanks, '#=[]') */
} scn_kind;

enum {
    SCN_F_REQUIRED = 1 << 0, /* a file must hold it */
    SCN_F_ALWAYS = 1 << 1,   /* the clean format writes it even at its default */
    SCN_F_MODEL = 1 << 2,    /* names the model: a change re-reads it; where the
                              * file gave it is kept (model_line, model_col) */
    SCN_F_JOINTS = 1 << 3    /* which joints the scenario has: a change re-resolves */
};

typedef struct {
    scn_sec_id sec;           /* section it belongs to */
    const char *name;         /* key inside the section */
    scn_kind kind;            /* value syntax and storage */
    const char *unit;         /* unit of the value as written ("m", "deg", "" none) */
    double lo, hi;            /* numbers: allowed range (-HUGE_VAL/HUGE_VAL: none) */
    int open;                 /* 1: lo excluded, 2: hi excluded, 3: both */
    const char *const *words; /* SCN_ENUM: NULL-terminated value words */
    const char *def;          /* default as file text, NULL: zero / empty */
    const char *expect;       /* what a value must be, for diagnostics */
    const char *comment;      /* units / meaning, written by the clean format */
    const char *missing;      /* text after "missing required key 'K' in [S]", NULL:
                               * " (EXPECT) in [S]" */
    unsigned flags;           /* SCN_F_* */
    int (*needed)(const void *elem); /* required when this says so (NULL: flags) */
    size_t off;               /* value: offset in eva_scenario (plain) or element */
    size_t has_off;           /* SCN_OPTNUM, SCN_PAIR: offset of the int presence flag */
    size_t size;              /* text kinds: capacity in bytes */
    const char *label;        /* short label for the explorer's rows */
    double nudge[2];          /* explorer +/- steps: small, large (0: not nudged) */
} scn_key;

extern const scn_section scn_sections[SCN_NSEC];
extern const scn_key scn_keys[];
extern const int scn_nkeys;

/* A key named in full: "trajectory.radius", "joint.hip.start", "segment.2.x". */
typedef struct {
    const scn_key *key;        /* the key */
    char elem[EVA_NAME_MAX];   /* families: NAME or N, "" for plain sections */
} scn_ref;

/* Look up a full key name. Returns 0, or -1 with a message saying what keys
 * there are (no file). */
int scn_lookup(const char *key, scn_ref *r, eva_diag *d);

/* "section.key", "joint.NAME.key", "segment.N.key" of key k; elem NULL gives
 * the pattern (NAME / N), as --help and the man page spell it. */
void scn_key_name(const scn_key *k, const char *elem, char *buf, size_t n);

/* 1 when the key holds one number (what a sweep can vary). */
int scn_key_numeric(const scn_key *k);

/* Numeric value of a full key (rest without a value reads as start: what the
 * spring uses). Returns 0, or -1 if the key is not numeric, has no value or
 * names no element. */
int scn_get_number(const eva_scenario *s, const char *key, double *v);

/* Elements of family sec in s (1 for a plain section), and the NAME or N
 * of element i ("" for a plain section). */
int scn_count(const eva_scenario *s, scn_sec_id sec);
void scn_elem_name(const eva_scenario *s, scn_sec_id sec, int i, char *buf, size_t n);

/* Add an element NAME (or the next N) to family sec with every key at its
 * default. Returns its index, or -1 with diag (bad name, exists, full). */
int scn_add(eva_scenario *s, scn_sec_id sec, const char *name, eva_diag *d);

/* 1 when a and b differ in any key with one of `flags`, or (for families
 * holding such a key) in their elements' number or names. */
int scn_differs(const eva_scenario *a, const eva_scenario *b, unsigned flags);

/* Compile the scenario against its model into the task a run reads
 * (task.h): every model coordinate with its joint, joint[r].scn_joint the
 * scenario joint it came from (a pin without a section: -1, fixed at 0 deg,
 * named after its body, with a suffix when a joint of the file has that
 * name), angles in radians, stiffness, damping and torque limits on the
 * model (both sides when bilateral), the suit and strength, the path in SI,
 * the check tolerances, and for messages the file and where it gave the
 * values a check names. Joints are matched to coordinates by body. Then
 * what cannot be simulated at all is refused as bad input: strength =
 * anderson2007 on a joint Anderson has no data for, a spring or damper
 * over scn_spring_bounds (scn_check_springs). Returns 0, or -1 with diag
 * (unknown endpoint or body, a bad path, those checks). */
int scn_compile(const eva_scenario *s, const eva_model *m, eva_task *t, eva_diag *d);

/* The joints part of scn_compile alone (nq, joint[], bilateral,
 * torque_scale): what a run's columns are when the rest (the path) may not
 * compile. Returns 0, or -1 with diag (a body without a pin). */
int scn_compile_joints(const eva_scenario *s, const eva_model *m, eva_task *t, eva_diag *d);

/* 1 when key is joint.NAME.KEY and NAME a coordinate of t without a
 * section (a model pin the file does not name): a key that exists with its
 * default (scn_get_or_default), and a set adds the section. */
int scn_task_pin_key(const eva_task *t, const char *key);

/* The part of scn_compile that needs no model: the path (is_path, circle,
 * segments) into t. Returns 0, or -1 with diag. */
int scn_compile_path(const eva_scenario *s, eva_task *t, eva_diag *d);

/* Defaults for every key (SPEC §3); no joints. */
void scn_defaults(eva_scenario *s);

/* Parse scenario text. `fname` names it in diagnostics and is stored as
 * s->path. Returns 0 or -1 with diag (file, line, column, key). */
int scn_parse(const char *text, const char *fname, eva_scenario *s, eva_diag *d);

/* Read and parse a file (bounded by EVA_FILE_MAX). On success *text_out (if
 * not NULL) receives the malloc'd file text for comment-preserving save. */
int scn_load(const char *path, eva_scenario *s, char **text_out, eva_diag *d);

/* Set one key, "section.key" or "joint.NAME.key", value as in a file
 * ("-40 40" for limits, "" for no limits). A new joint NAME creates the
 * section. Returns 0 or -1 with diag (no file). */
int scn_set(eva_scenario *s, const char *key, const char *value, eva_diag *d);

/* Parse "KEY=VALUE" (the --set form) and apply it. */
int scn_set_assign(eva_scenario *s, const char *assign, eva_diag *d);

/* Current value of a key as text (the form a file would hold). Returns 0
 * or -1 if the key does not exist. */
int scn_get(const eva_scenario *s, const char *key, char *buf, size_t n);

/* scn_get and scn_get_number, and for a key of a family element s lacks
 * (joint.NAME of a pin without a section), the value it would have if
 * added: its default. */
int scn_get_or_default(const eva_scenario *s, const char *key, char *buf, size_t n);
int scn_get_number_or_default(const eva_scenario *s, const char *key, double *v);

/* Largest stiffness (N*m/rad) and damping (N*m*s/rad), per side, of
 * compliant joint j of task t whose torque the solver's tolerances
 * (solver.rtol, solver.atol) still give to within 1 N*m, the suit's part
 * included; scn_check_springs() refuses larger values. */
void scn_spring_bounds(const eva_task *t, const eva_task_joint *j, double *kmax,
                       double *cmax);

/* Every compliant joint's spring and damper in the compiled task, the
 * suit's part included, within scn_spring_bounds (scn_compile checks it,
 * so a sweep cell or an edited scenario is checked too; scn_resolve checks
 * the scenario's joints the same way before it matches them to the
 * model). The joints in file order. Returns 0, or -1 with diag at the
 * key's line and column (no line when the value came from --set or an
 * edit). */
int scn_check_springs(const eva_task *t, eva_diag *d);

/* Warnings, one a line, "evadyn: warning: FILE:LINE: joint.NAME: ...": keys
 * that the joint's mode or the suit model ignores (stiffness on a driven
 * joint, suit_* keys with [suit] model = none). Returns how many. */
int scn_warnings(const eva_scenario *s, FILE *out);

/* Check the scenario against a model: every joint names a pin body (one
 * joint a pin), the endpoint exists, values in range. The scenario is left
 * as written: which coordinate each joint drives and the pins without a
 * section (fixed at 0 deg) are the compiled task's (scn_compile). Returns
 * 0 or -1 with diag. */
int scn_resolve(const eva_scenario *s, const eva_model *m, eva_diag *d);

/* Path of the model file: model_file relative to the scenario's directory
 * (absolute paths kept). */
void scn_model_path(const eva_scenario *s, char *buf, size_t n);

/* Write the scenario to `path` atomically. When orig_text is the text it
 * was loaded from, comments and layout are kept and only changed values are
 * rewritten; new keys and sections are appended. Returns 0 or -1 with diag. */
int scn_save(const eva_scenario *s, const char *orig_text, const char *path, eva_diag *d);

/* Render the scenario as file text (malloc'd), same rules as scn_save. */
char *scn_format(const eva_scenario *s, const char *orig_text);

/* Index of the joint named `name` in s->joint[], -1 if none. */
int scn_find_joint(const eva_scenario *s, const char *name);

/* The [segment.N] sections of a path scenario in SI units: out must hold
 * s->nseg of them. Returns s->nseg. */
int scn_path_segments(const eva_scenario *s, path_segment *out);

/* The segments laid out from the start pose (x m, y m, angle rad).
 * Returns 0, or -1 when shape is not path or a segment is invalid. */
int scn_path_layout(const eva_scenario *s, const double start[3], path_plan *p);

/* Check the segments of a path scenario: at least one, each one runnable
 * (path_segment_invalid). Returns 0, or -1 with diag at the segment's
 * header line ("segment.N: ..."). */
int scn_path_check(const eva_scenario *s, eva_diag *d);

/* 1 when the scenario builds its body from [crew] (stature, mass or a
 * female sex given) instead of reading model.file. */
int scn_has_crew(const eva_scenario *s);

/* What a planner should know about a valid path: where the endpoint's
 * velocity jumps (a constant profile at a join, or starting a run at
 * speed). Returns 1 with the text in buf, 0 when there is nothing to say. */
int scn_path_warning(const eva_scenario *s, char *buf, size_t n);

/* Text names of enum values. */
const char *scn_mode_name(eva_mode m);
const char *scn_direction_name(eva_direction d);

#endif

/* scenario.h — the task a planner states: model, hand path, joint modes,
 * limits, output and solver settings (.eva files, SPEC §3).
 *
 * eva_scenario is a plain value (copyable with `=`), so the session can keep
 * an undo history of them. Angles are stored in degrees as written; the
 * simulation converts. After scn_resolve() the joints are in model
 * coordinate order: joint[i] is coordinate i.
 */
#ifndef EVA_SCENARIO_H
#define EVA_SCENARIO_H

#include <stddef.h>
#include "diag.h"
#include "evadyn.h"
#include "model.h"

typedef enum {
    EVA_MODE_FIXED = 0,     /* held at start; torque is what holding it takes */
    EVA_MODE_COMPLIANT = 1, /* passive spring-damper about rest */
    EVA_MODE_DRIVEN = 2     /* actuated so the endpoint follows the trajectory */
} eva_mode;

typedef enum {
    EVA_SHAPE_CIRCLE = 0,   /* the circle of SPEC §3 */
    EVA_SHAPE_PATH = 1      /* the [segment.N] sections (SPEC §9) */
} eva_shape;

#define EVA_MAX_SEGMENTS 32  /* [segment.N] sections (= PATH_MAX_SEGMENTS) */

/* One [segment.N] section, as written (angles in degrees). */
typedef struct {
    int kind;                 /* path_kind: line | rotate | hold | arc */
    int profile;              /* path_profile: minjerk | constant | smooth */
    double to[2];             /* m, displacement of the endpoint c.m. (x anterior, y superior) */
    double turn;              /* deg, change of the endpoint's orientation (line, rotate, arc) */
    double radius;            /* m, arc radius */
    double center_angle;      /* deg, direction segment start -> arc centre */
    double sweep;             /* deg along the arc, positive ccw */
    double duration;          /* s */
    double ramp;              /* s, each ramp of a smooth profile */
    int line;                 /* line of the section header, 0 if none */
} eva_segment_cfg;

typedef enum {
    EVA_DIR_CCW = 0,        /* counter-clockwise seen from +z */
    EVA_DIR_CW = 1
} eva_direction;

typedef struct {
    char name[EVA_NAME_MAX];  /* NAME of the [joint.NAME] section */
    char body[EVA_NAME_MAX];  /* body whose pin joint this is */
    int q;                    /* model coordinate, -1 until resolved */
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
    int line;                 /* line of the section header, 0 if none */
    int implicit;             /* 1: added by scn_resolve() for a pin without a
                               * section (fixed at 0 deg); never saved. A
                               * scn_set() on the joint makes it explicit. */
} eva_joint_cfg;

typedef struct {
    eva_shape shape;          /* path shape */
    double radius;            /* m */
    double period;            /* s per revolution */
    double revolutions;       /* revolutions (> 0) */
    eva_direction direction;  /* ccw | cw, seen from +z */
    double center_angle;      /* deg, direction start -> centre, 0 = +x (anterior) */
    double ramp;              /* s to reach full path speed, 0 = start at full speed */
} eva_trajectory_cfg;

typedef struct {
    char path[EVA_PATH_MAX];       /* scenario file it was read from, "" if none */
    char name[128];                /* [scenario] name */
    char model_file[EVA_PATH_MAX]; /* [model] file, relative to the scenario file */
    int model_line, model_col;     /* where the model.file value was read, 0 when
                                    * set otherwise (--set, an edit, a default) */
    char endpoint[EVA_NAME_MAX];   /* [model] endpoint body */
    int bilateral;                 /* [model] bilateral: torques/limits per side */
    eva_trajectory_cfg traj;       /* [trajectory] */
    double step;                   /* s, [output] step between samples */
    double rtol;                   /* [solver] relative tolerance */
    double atol;                   /* [solver] absolute tolerance */
    int njoint;                    /* joint sections */
    eva_joint_cfg joint[EVA_MAX_BODIES];
    int nseg;                      /* [segment.N] sections, N = 1..nseg */
    eva_segment_cfg seg[EVA_MAX_SEGMENTS];
} eva_scenario;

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

/* Check the scenario against a model: every joint names a pin body, the
 * endpoint exists, values in range; then put joints in coordinate order,
 * adding a fixed joint at 0 deg (named after its body) for every pin that
 * has no section. Returns 0 or -1 with diag. */
int scn_resolve(eva_scenario *s, const eva_model *m, eva_diag *d);

/* Path of the model file: model_file relative to the scenario's directory
 * (absolute paths kept). */
void scn_model_path(const eva_scenario *s, char *buf, size_t n);

/* Write the scenario to `path` atomically. When orig_text is the text it
 * was loaded from, comments and layout are kept and only changed values are
 * rewritten; new keys and sections are appended. Returns 0 or -1 with diag. */
int scn_save(const eva_scenario *s, const char *orig_text, const char *path, eva_diag *d);

/* Render the scenario as file text (malloc'd), same rules as scn_save. */
char *scn_format(const eva_scenario *s, const char *orig_text);

/* Every settable key pattern, NULL-terminated ("trajectory.radius",
 * "joint.NAME.start", ...), for --help, the man page test and completion. */
extern const char *const scn_key_list[];

/* Index of the joint named `name` in s->joint[], -1 if none. */
int scn_find_joint(const eva_scenario *s, const char *name);

/* The [segment.N] sections of a path scenario in SI units (path.h's
 * path_segment; declared void to keep that header out of this one): out
 * must hold s->nseg of them. Returns s->nseg. */
int scn_path_segments(const eva_scenario *s, void *out);

/* Check the segments of a path scenario: at least one, each one runnable
 * (path_segment_invalid). Returns 0, or -1 with diag at the segment's
 * header line ("segment.N: ..."). */
int scn_path_check(const eva_scenario *s, eva_diag *d);

/* Text names of enum values. */
const char *scn_mode_name(eva_mode m);
const char *scn_direction_name(eva_direction d);

#endif

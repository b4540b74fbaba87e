/* task.h — a scenario compiled against its model (scn_compile in
 * scenario_compile.c), in the manner of MuJoCo's mjSpec -> mjModel: what a
 * run needs, once, in SI units and model coordinates. Degrees and per-side
 * values are converted here and nowhere else; sim reads the task and
 * nothing of the scenario: what its messages about bad input need (the
 * file, where a key's value was written) is in the task too.
 *
 * Adding an input: a field (with its unit) in eva_task_joint for something
 * per joint (suit, strength, ...) or in eva_task for the run (crew, payload,
 * segments, ...), filled in scn_compile from the scenario's key, converted
 * to SI there. HACKING.md, "The compiled task", says the same.
 */
#ifndef EVA_TASK_H
#define EVA_TASK_H

#include "evadyn.h"
#include "path.h"
#include "suit.h"
#include "text.h"
#include "trajectory.h"

typedef enum {
    EVA_MODE_FIXED = 0,     /* held at start; torque is what holding it takes */
    EVA_MODE_COMPLIANT = 1, /* passive spring-damper about rest */
    EVA_MODE_DRIVEN = 2     /* actuated so the endpoint follows the trajectory */
} eva_mode;

typedef enum {
    EVA_SUIT_NONE = 0,      /* no suit: the study's unsuited astronaut */
    EVA_SUIT_EMU = 1,       /* EMU placeholder values (suit.h), uncalibrated */
    EVA_SUIT_CUSTOM = 2     /* only the joints' own suit_* keys */
} eva_suit_model;

/* Where the scenario file gave a value, for messages about it: the line
 * and column of the value; 0 when --set, an edit or a default gave it. */
typedef struct {
    int line;                 /* line in the scenario file, 0: not from the file */
    int col;                  /* column of the value there */
} eva_src_pos;

typedef enum {
    EVA_STRENGTH_TABLE = 0,       /* torque_limits, constant */
    EVA_STRENGTH_ANDERSON2007 = 1 /* Anderson et al. 2007 by angle and rate (strength.h) */
} eva_strength_kind;

/* One model coordinate as the run sees it. */
typedef struct {
    char name[EVA_NAME_MAX];  /* joint name the outputs show */
    int scn_joint;            /* index in the scenario's joint[], -1: a pin without a
                               * section (fixed at 0) */
    eva_mode mode;            /* fixed | compliant | driven */
    double start;             /* rad, angle at t = 0 */
    double rest;              /* rad, spring rest angle (= start unless given) */
    double stiffness;         /* N*m/rad on the model: both sides when bilateral */
    double damping;           /* N*m*s/rad on the model: both sides when bilateral */
    double weight;            /* dimensionless > 0, IK weight of a driven joint (1 default) */
    int has_angle_limits;     /* 0: no mobility data */
    double angle_limits[2];   /* rad, min max */
    int has_torque_limits;    /* 0: no strength data */
    double torque_limits[2];  /* N*m on the model (both sides when bilateral), min max */
    eva_strength_kind strength; /* where strength comes from: torque_limits or Anderson 2007 */
    double strength_factor;   /* dimensionless, multiplies strength (1 when not given) */
    int has_suit;             /* 0: no suit torque on this joint */
    int suit_uncalibrated;    /* 1: some of suit's values are the emu placeholders */
    suit_joint suit;          /* the suit on the model: stiffness N*m/rad and hysteresis
                               * N*m both sides when bilateral, neutral rad */
    int own_suit_stiffness;   /* 1: the joint's suit_stiffness key gave suit.stiffness
                               * (0: the suit model, scaled by suit.pressure) */
    int own_suit_hysteresis;  /* 1: likewise for suit_hysteresis */
    /* for messages only: where the file gave the joint and its values */
    int line;                 /* line of the [joint.NAME] header, 0: none */
    eva_src_pos mode_at;      /* joint.NAME.mode */
    eva_src_pos stiffness_at; /* joint.NAME.stiffness */
    eva_src_pos damping_at;   /* joint.NAME.damping */
    eva_src_pos suit_stiffness_at;  /* joint.NAME.suit_stiffness */
    eva_src_pos suit_hysteresis_at; /* joint.NAME.suit_hysteresis */
} eva_task_joint;

/* The whole run. */
typedef struct {
    int nq;                              /* model coordinates */
    eva_task_joint joint[EVA_MAX_BODIES]; /* by model coordinate */
    int endpoint;                        /* body whose c.m. follows the path */
    double torque_scale;                 /* reported torque / model torque (0.5 bilateral) */
    int is_path;                         /* 0: the circle, 1: the segments */
    traj_circle_cfg circle;              /* the circle, SI */
    int nseg;                            /* segments when is_path */
    path_segment seg[PATH_MAX_SEGMENTS]; /* the segments, SI */
    double step;                         /* s between output samples */
    double rtol;                         /* integrator relative tolerance */
    double atol;                         /* integrator absolute tolerance */
    int bilateral;                       /* 1: one model joint stands for both sides;
                                          * outputs report torques per side */
    eva_suit_model suit_model;           /* [suit] model */
    double suit_pressure;                /* kPa, [suit] pressure */
    double angle_tol;                    /* rad: a violation up to this is "at limit" */
    double torque_tol;                   /* N*m on the model (both sides when bilateral) */
    double failure_window;               /* s: samples this close before a failure are
                                          * flagged (summary.h) */
    /* for messages only (bad input found by the run's checks): the file
     * and where it gave the values a message names */
    char file[EVA_PATH_MAX];             /* scenario file, "" when not from a file */
    eva_src_pos revolutions_at;          /* trajectory.revolutions */
    eva_src_pos step_at;                 /* output.step */
    eva_src_pos suit_pressure_at;        /* suit.pressure */
} eva_task;

/* Joint j's limits as outputs show them (the one conversion back, at the
 * print edge): angles in degrees; torques per side, like the reported
 * torques (times torque_scale, a power of two: exact). 0 when j has none. */
static inline int task_angle_limits_deg(const eva_task_joint *j, double lim[2])
{
    if (!j || !j->has_angle_limits)
        return 0;
    lim[0] = j->angle_limits[0] * TXT_RAD2DEG;
    lim[1] = j->angle_limits[1] * TXT_RAD2DEG;
    return 1;
}

static inline int task_torque_limits_side(const eva_task *t, const eva_task_joint *j,
                                          double lim[2])
{
    if (!j || !j->has_torque_limits)
        return 0;
    lim[0] = j->torque_limits[0] * t->torque_scale;
    lim[1] = j->torque_limits[1] * t->torque_scale;
    return 1;
}

#endif

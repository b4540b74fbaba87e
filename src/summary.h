/* summary.h — per-joint extremes, limit checks and margins of a run
 * (SPEC §5, §12).
 *
 * Honest margins (SPEC §12): a sample past a limit by no more than the
 * scenario's tolerance (check.angle_tolerance deg, check.torque_tolerance
 * N*m) makes the joint "at limit", not exceeded; so does a sample that comes
 * within the tolerance of the limit from inside. A margin is the least distance inside a limit band over the samples
 * summarised (negative when past it), in the quantity's unit and in % of
 * the band's width.
 *
 * After a failure, the samples of the last check.failure_window seconds
 * before it are flagged: near a singular arm or the edge of the reach the
 * solution is dominated by the singularity (a torque spike of a few
 * samples), so extremes, violations and margins come from the samples
 * before them, and the summary says where those end. */
#ifndef EVA_SUMMARY_H
#define EVA_SUMMARY_H

#include "model.h"
#include "sim.h"
#include "task.h"
#include "effort.h"

typedef struct {
    double min, max;
} eva_range;

typedef struct {
    eva_range angle;          /* deg */
    eva_range velocity;       /* deg/s */
    eva_range acceleration;   /* deg/s^2 */
    eva_range torque;         /* N*m per side (as reported) */
    eva_range suit;           /* N*m per side, the suit's torque (muscle.h) */
    eva_range muscle;         /* N*m per side, torque - suit; limits check this */
    eva_range strength_pct;   /* % of strength the muscle uses (NaN: no strength data) */
    effort_joint load;        /* load measures of the muscle torque (effort.h) */
    int angle_exceeded;       /* 1 when any sample is outside angle_limits */
    double angle_first_s;     /* s, first sample outside */
    double angle_worst;       /* deg, largest distance outside the limits */
    int torque_exceeded;      /* 1 when any sample's muscle torque is outside strength
                               * (torque_limits, or Anderson 2007 at the sample) */
    double torque_first_s;    /* s */
    double torque_worst;      /* N*m, largest distance outside */
    int angle_at_limit;       /* 1: within the tolerance of an angle limit, either side */
    int torque_at_limit;      /* 1: the same for the torque limits */
    double angle_margin;      /* deg, least distance inside the angle limits (< 0: past); NaN none */
    double angle_margin_pct;  /* %, angle_margin of the limit band's width; NaN none */
    double torque_margin;     /* N*m, least distance inside the torque limits; NaN none */
    double torque_margin_pct; /* %, of the torque band's width; NaN none */
} eva_joint_summary;

typedef struct {
    int nq;                   /* joints */
    int samples;              /* samples summarised (the result's, less the flagged ones) */
    int flagged;              /* samples before a failure left out (see above) */
    double valid_end_s;       /* s, time of the last sample summarised; NaN when none */
    double angle_tol;         /* deg, tolerance used (check.angle_tolerance) */
    double torque_tol;        /* N*m, tolerance used (check.torque_tolerance) */
    double failure_window;    /* s, window used (check.failure_window) */
    int exceeded;             /* 1 when any joint exceeded any limit past its tolerance */
    int at_limit;             /* 1 when any joint is at a limit (and none exceeded it) */
    int failed;               /* copy of result->failed */
    eva_joint_summary joint[EVA_MAX_BODIES];
} eva_summary;

/* Summarise a result against the compiled task's limits and check
 * tolerances (t NULL: no limits, zero tolerances). */
void sum_compute(const eva_task *t, const eva_result *r, eva_summary *out);

/* sum_compute without the load measures (every joint's `load` left zero):
 * status, extremes, limit checks and margins, what a sweep cell reads, at
 * a fraction of the cost (the endurance index's powers are most of it). */
void sum_compute_limits(const eva_task *t, const eva_result *r, eva_summary *out);

/* Status word of one joint: "ok", "at limit", "ANGLE", "TORQUE" or
 * "ANGLE+TORQUE" (exceeded past the tolerance). */
const char *sum_joint_status(const eva_joint_summary *js);

/* Status word for a whole run: "ok", "at limit", "exceeded" or "failed". */
const char *sum_status(const eva_summary *sm);

#endif

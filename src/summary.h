/* summary.h — per-joint extremes and limit checks of a run (SPEC §5). */
#ifndef EVA_SUMMARY_H
#define EVA_SUMMARY_H

#include "model.h"
#include "scenario.h"
#include "sim.h"

typedef struct {
    double min, max;
} eva_range;

typedef struct {
    eva_range angle;          /* deg */
    eva_range velocity;       /* deg/s */
    eva_range acceleration;   /* deg/s^2 */
    eva_range torque;         /* N*m per side (as reported) */
    int angle_exceeded;       /* 1 when any sample is outside angle_limits */
    double angle_first_s;     /* s, first sample outside */
    double angle_worst;       /* deg, largest distance outside the limits */
    int torque_exceeded;      /* 1 when any sample is outside torque_limits */
    double torque_first_s;    /* s */
    double torque_worst;      /* N*m, largest distance outside */
} eva_joint_summary;

typedef struct {
    int nq;                   /* joints */
    int samples;              /* samples summarised */
    int exceeded;             /* 1 when any joint exceeded any limit */
    int failed;               /* copy of result->failed */
    eva_joint_summary joint[EVA_MAX_BODIES];
} eva_summary;

/* Summarise a result against the scenario's limits. */
void sum_compute(const eva_scenario *s, const eva_result *r, eva_summary *out);

/* Status word of one joint: "ok", "ANGLE", "TORQUE" or "ANGLE+TORQUE". */
const char *sum_joint_status(const eva_joint_summary *js);

/* Status word for a whole run: "ok", "exceeded" or "failed". */
const char *sum_status(const eva_summary *sm);

#endif

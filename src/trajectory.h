/* trajectory.h — the prescribed endpoint path (pure maths).
 *
 * Circle (SPEC §3): the start is the endpoint's c.m. in the start posture;
 * the centre lies `radius` from it in direction center_angle; the path
 * angle is theta = theta0 + sign*phi(t) with theta0 = pi + center_angle,
 * sign +1 for ccw. Without a ramp phi = omega*t; with one, the path speed
 * rises from rest to omega over `ramp` seconds as omega*(3u^2 - 2u^3),
 * u = t/ramp, so the acceleration is continuous. The orientation is held at
 * its start value. The module knows nothing of scenarios or models: it is
 * handed the circle in SI (traj_circle_cfg) and the start pose
 * (tests/e2e_layers.sh checks what it includes).
 */
#ifndef EVA_TRAJECTORY_H
#define EVA_TRAJECTORY_H

#include "path.h"

typedef struct {
    double center[2];  /* m, circle centre */
    double radius;     /* m */
    double theta0;     /* rad, path angle at the start point */
    double sign;       /* +1 ccw, -1 cw */
    double omega;      /* rad/s, full path angular speed */
    double ramp;       /* s, time to reach full speed */
    double angle;      /* rad, endpoint orientation held */
    double duration;   /* s, end of the run: revolutions done */
} traj_circle;

/* The circle as a run needs it, in SI. */
typedef struct {
    double radius;        /* m */
    double period;        /* s per revolution */
    double revolutions;   /* revolutions (> 0) */
    double sign;          /* +1 counter-clockwise seen from +z, -1 clockwise */
    double center_angle;  /* rad, direction start -> centre, 0 = +x */
    double ramp;          /* s to reach full path speed, 0 = start at full speed */
} traj_circle_cfg;

/* Set up from the circle and the endpoint's start pose (x, y, angle).
 * Returns 0, or -1 when the ramp alone would exceed the revolutions. */
int traj_init(traj_circle *tr, const traj_circle_cfg *cfg, const double start[3]);

/* Pose, its rate and its acceleration at time t (s): x, y (m, m/s, m/s^2)
 * and angle (rad, rad/s, rad/s^2). Any output pointer may be NULL. */
void traj_eval(const traj_circle *tr, double t, double p[3], double v[3], double a[3]);

/* The endpoint motion a run follows: the circle (shape = circle, SPEC §3)
 * or a segment path (shape = path, SPEC §9, path.h). */
typedef struct {
    int is_path;         /* 0: circle, 1: path */
    traj_circle circle;  /* the circle when !is_path */
    path_plan path;      /* the segments when is_path */
} traj_motion;

/* Pose, rate and acceleration at t, as traj_eval / path_eval. */
void traj_motion_eval(const traj_motion *tm, double t, double p[3], double v[3], double a[3]);

/* Planned end time of the motion, s. */
double traj_motion_duration(const traj_motion *tm);

#endif

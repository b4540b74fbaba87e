/* reach.h — how far the driven joints can carry the endpoint (pure maths).
 *
 * The driven joints lie on the chain from ground to the endpoint. Given a
 * target pose (x, y, angle), the pivot of the last driven joint is fixed by
 * it (the bodies beyond it do not move relative to the endpoint), and the
 * pivots of the driven joints form a planar chain of links between them. A
 * chain of links L1..Lk spans every distance from its base in
 * [max(0, 2 max L - sum L), sum L], whatever the angles, so a target whose
 * last pivot lies outside that annulus cannot be reached by any posture
 * (joint angle limits are not counted: they are checked on the result).
 * The base and link lengths are taken at the start posture; compliant legs
 * may move the base during a run, which the run itself then reports.
 * The module knows the model and paths, nothing of scenarios.
 */
#ifndef EVA_REACH_H
#define EVA_REACH_H

#include "model.h"
#include "path.h"

typedef struct {
    double base[2];   /* m, pivot of the first driven joint (start posture) */
    double offset[2]; /* m, last driven pivot relative to the endpoint c.m., endpoint frame */
    double rmax;      /* m, farthest distance base -> last pivot the chain spans */
    double rmin;      /* m, nearest such distance */
} reach_arm;

/* Where the path first leaves the reach, and the worst of that segment. */
typedef struct {
    int segment;      /* 0-based segment that leaves the reach, -1 when none does */
    double t;         /* s, first instant outside (to 1e-6 s) */
    double worst;     /* m, largest distance outside over that segment */
    double t_worst;   /* s, when */
} reach_result;

/* The arm of driven coordinates d[nd] (in chain order, as model coordinates
 * are) moving body `endpoint`, at configuration q (rad). */
void reach_setup(reach_arm *arm, const eva_model *m, int endpoint, const int *d, int nd,
                 const double *q);

/* Distance (m) by which the pose (x m, y m, angle rad) lies outside the
 * reach: positive outside, zero or negative inside. */
double reach_outside(const reach_arm *arm, const double pose[3]);

/* Sample every segment of the path (`per_segment` samples each, at least
 * 2) against the reach; returns res->segment (-1 when all is inside). */
int reach_check_path(const reach_arm *arm, const path_plan *p, int per_segment,
                     reach_result *res);

#endif

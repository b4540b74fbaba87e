/* summary.c — per-joint extremes and limit checks of a run (SPEC §5).
 *
 * Reads the samples a result holds (all of them, also when the run stopped
 * early) and, for every joint, the extremes of angle, velocity, acceleration
 * and reported torque, and for each limit band the scenario gives: whether a
 * sample lies outside, the time of the first such sample and the largest
 * distance outside the band.
 */
#include "summary.h"

#include <math.h>
#include <string.h>

#include "text.h"


static void range_reset(eva_range *r)
{
    r->min = HUGE_VAL;
    r->max = -HUGE_VAL;
}

static void range_add(eva_range *r, double v)
{
    if (v < r->min)
        r->min = v;
    if (v > r->max)
        r->max = v;
}

/* No samples: the extremes are unknown (NaN; reports print them as such). */
static void range_finish(eva_range *r, int n)
{
    if (n <= 0) {
        r->min = NAN;
        r->max = NAN;
    }
}

/* Distance of v outside [lo, hi]; 0 inside (and for NaN). */
static double excess(double v, const double lim[2])
{
    if (v < lim[0])
        return lim[0] - v;
    if (v > lim[1])
        return v - lim[1];
    return 0.0;
}

/* One limit check: first sample outside and the worst excess. */
static void check_limit(double v, double t, const double lim[2], int *exceeded,
                        double *first_s, double *worst)
{
    double e = excess(v, lim);
    if (e > 0.0) {
        if (!*exceeded) {
            *exceeded = 1;
            *first_s = t;
        }
        if (e > *worst)
            *worst = e;
    }
}

void sum_compute(const eva_scenario *s, const eva_result *r, eva_summary *out)
{
    int i, k, nq = r->nq, n = r->n;
    memset(out, 0, sizeof *out);
    if (nq > EVA_MAX_BODIES)
        nq = EVA_MAX_BODIES;
    if (n < 0)
        n = 0;
    out->nq = nq;
    out->samples = n;
    out->failed = r->failed;
    for (i = 0; i < nq; i++) {
        eva_joint_summary *js = &out->joint[i];
        const eva_joint_cfg *jc = (s && i < s->njoint) ? &s->joint[i] : NULL;
        int angle_lim = jc && jc->has_angle_limits;
        int torque_lim = jc && jc->has_torque_limits;
        range_reset(&js->angle);
        range_reset(&js->velocity);
        range_reset(&js->acceleration);
        range_reset(&js->torque);
        for (k = 0; k < n; k++) {
            size_t ix = (size_t)k * (size_t)r->nq + (size_t)i;
            double a = r->q[ix] * TXT_RAD2DEG;
            double tq = r->tau[ix];
            range_add(&js->angle, a);
            range_add(&js->velocity, r->qd[ix] * TXT_RAD2DEG);
            range_add(&js->acceleration, r->qdd[ix] * TXT_RAD2DEG);
            range_add(&js->torque, tq);
            if (angle_lim)
                check_limit(a, r->t[k], jc->angle_limits, &js->angle_exceeded,
                            &js->angle_first_s, &js->angle_worst);
            if (torque_lim)
                check_limit(tq, r->t[k], jc->torque_limits, &js->torque_exceeded,
                            &js->torque_first_s, &js->torque_worst);
        }
        range_finish(&js->angle, n);
        range_finish(&js->velocity, n);
        range_finish(&js->acceleration, n);
        range_finish(&js->torque, n);
        if (js->angle_exceeded || js->torque_exceeded)
            out->exceeded = 1;
    }
}

const char *sum_joint_status(const eva_joint_summary *js)
{
    if (js->angle_exceeded && js->torque_exceeded)
        return "ANGLE+TORQUE";
    if (js->angle_exceeded)
        return "ANGLE";
    if (js->torque_exceeded)
        return "TORQUE";
    return "ok";
}

const char *sum_status(const eva_summary *sm)
{
    if (sm->failed)
        return "failed";
    return sm->exceeded ? "exceeded" : "ok";
}

/* summary.c — per-joint extremes and limit checks of a run (SPEC §5).
 *
 * Reads the samples a result holds (after a failure, those before the
 * flagged window; summary.h) and, for every joint, the extremes of angle,
 * velocity, acceleration and reported torque, and for each limit band the
 * scenario gives: whether a sample lies outside by more than the
 * tolerance, the time of the first such sample, the largest distance
 * outside the band, whether the joint reached the band ("at limit"), and the
 * least distance inside it (the margin).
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

/* The check of one quantity against one limit band over the samples. */
typedef struct {
    int on;          /* the joint has this limit */
    double lim[2];   /* the band, in the quantity's reported unit */
    double tol;      /* tolerance, same unit */
    int exceeded;    /* some sample past the band by more than tol */
    int touched;     /* some sample within tol of the band, or past it */
    double first_s;  /* s, first sample past by more than tol */
    double worst;    /* largest distance outside */
    double margin;   /* least distance inside (negative: past) */
} limit_check;

static void check_init(limit_check *c, int on, const double lim[2], double tol)
{
    memset(c, 0, sizeof *c);
    c->on = on;
    if (on) {
        c->lim[0] = lim[0];
        c->lim[1] = lim[1];
    }
    c->tol = tol;
    c->margin = HUGE_VAL;
}

static void check_add(limit_check *c, double v, double t)
{
    double e, inside;
    if (!c->on || isnan(v))
        return;
    e = excess(v, c->lim);
    inside = fmin(v - c->lim[0], c->lim[1] - v);
    if (inside < c->margin)
        c->margin = inside;
    if (inside <= c->tol)
        c->touched = 1;
    if (e > c->worst)
        c->worst = e;
    if (e > c->tol && !c->exceeded) {
        c->exceeded = 1;
        c->first_s = t;
    }
}

/* Copy a finished check into the joint summary's fields. */
static void check_finish(const limit_check *c, int n, int *exceeded, int *at_limit,
                         double *first_s, double *worst, double *margin, double *pct)
{
    double width = c->lim[1] - c->lim[0];
    *exceeded = c->exceeded;
    *at_limit = c->on && !c->exceeded && c->touched;
    *first_s = c->first_s;
    *worst = c->exceeded ? c->worst : 0.0;
    if (!c->on || n <= 0) {
        *margin = NAN;
        *pct = NAN;
        return;
    }
    *margin = c->margin;
    *pct = width > 0.0 ? 100.0 * c->margin / width : NAN;
}

/* Samples summarised: all of them, or after a failure those before the
 * last `window` seconds (at least the first sample). */
static int valid_samples(const eva_result *r, double window)
{
    int n = r->n < 0 ? 0 : r->n;
    if (!r->failed || n == 0 || !(window > 0.0))
        return n;
    while (n > 1 && r->t[n - 1] > r->fail_t - window)
        n--;
    return n;
}

/* Strength band of sample ix: what the run stored (muscle.h), else the
 * constant torque_limits per side (results built without musc_fill). */
static int strength_at(const eva_task *t, const eva_task_joint *jc, const eva_result *r,
                       size_t ix, double lim[2])
{
    if (r->strength_lo && r->strength_hi) {
        lim[0] = r->strength_lo[ix];
        lim[1] = r->strength_hi[ix];
        return !isnan(lim[0]) && !isnan(lim[1]);
    }
    return task_torque_limits_side(t, jc, lim);
}

/* Per cent of the strength in the muscle torque's direction. */
static double strength_pct(double mu, const double lim[2])
{
    double st = mu >= 0.0 ? lim[1] : -lim[0];
    if (mu == 0.0)
        return 0.0;
    return st > 0.0 ? 100.0 * fabs(mu) / st : HUGE_VAL;
}

/* Where joint i's strength for the load measures comes from (effort.h):
 * the stored bands, the constant torque_limits per side (results built
 * without musc_fill; tl set), or none. */
typedef enum { LOAD_NONE, LOAD_STORED, LOAD_CONST } load_source;

/* Start joint i's load measures; returns the strength's source. */
static load_source load_begin(const eva_task *t, const eva_task_joint *jc, const eva_result *r,
                              effort_acc *ea, double tl[2])
{
    load_source src = LOAD_NONE;
    if (r->strength_lo && r->strength_hi) {
        src = LOAD_STORED;
    } else if (!r->strength_lo && task_torque_limits_side(t, jc, tl)) {
        src = LOAD_CONST;
    }
    effort_begin(ea, effort_et_for(jc ? jc->name : ""), src != LOAD_NONE);
    return src;
}

/* Sample ix (at time tk) of joint i into its load measures. */
static inline void load_add(effort_acc *ea, load_source src, const double tl[2],
                            const eva_result *r, size_t ix, double tk)
{
    double mu = r->muscle ? r->muscle[ix] : r->tau[ix];
    double lo = src == LOAD_STORED ? r->strength_lo[ix] : src == LOAD_CONST ? tl[0] : NAN;
    double hi = src == LOAD_STORED ? r->strength_hi[ix] : src == LOAD_CONST ? tl[1] : NAN;
    effort_add(ea, tk, r->qd[ix], mu, lo, hi);
}

#define SUM_BLOCK 512 /* samples a block (with every joint's arrays: some 200 kB) */

/* Sample ix (at time tk) of one joint into its extremes and checks. */
static inline void sample_add(const eva_task *t, const eva_task_joint *jc, const eva_result *r,
                              size_t ix, double tk, eva_joint_summary *js, limit_check *ca,
                              limit_check *ct)
{
    double a = r->q[ix] * TXT_RAD2DEG;
    double mu = r->muscle ? r->muscle[ix] : r->tau[ix];
    double lim[2];
    range_add(&js->angle, a);
    range_add(&js->velocity, r->qd[ix] * TXT_RAD2DEG);
    range_add(&js->acceleration, r->qdd[ix] * TXT_RAD2DEG);
    range_add(&js->torque, r->tau[ix]);
    range_add(&js->suit, r->suit ? r->suit[ix] : 0.0);
    range_add(&js->muscle, mu);
    check_add(ca, r->q[ix], tk);
    if (strength_at(t, jc, r, ix, lim)) {
        /* strength may vary from sample to sample (anderson2007) */
        ct->on = 1;
        ct->lim[0] = lim[0];
        ct->lim[1] = lim[1];
        check_add(ct, mu, tk);
        range_add(&js->strength_pct, strength_pct(mu, lim));
    }
}

/* A joint's extremes and checks finished over n samples. */
static void joint_finish(eva_joint_summary *js, const limit_check *ca, const limit_check *ct,
                         int n)
{
    range_finish(&js->angle, n);
    range_finish(&js->velocity, n);
    range_finish(&js->acceleration, n);
    range_finish(&js->torque, n);
    check_finish(ca, n, &js->angle_exceeded, &js->angle_at_limit, &js->angle_first_s,
                 &js->angle_worst, &js->angle_margin, &js->angle_margin_pct);
    js->angle_worst *= TXT_RAD2DEG;
    js->angle_margin *= TXT_RAD2DEG;
    check_finish(ct, n, &js->torque_exceeded, &js->torque_at_limit, &js->torque_first_s,
                 &js->torque_worst, &js->torque_margin, &js->torque_margin_pct);
    range_finish(&js->suit, n);
    range_finish(&js->muscle, n);
    if (js->strength_pct.min > js->strength_pct.max)
        range_finish(&js->strength_pct, 0);
}

/* The summary, with the load measures of every joint when want_load. */
static void summarise(const eva_task *t, const eva_result *r, eva_summary *out, int want_load)
{
    limit_check ca[EVA_MAX_BODIES], ct[EVA_MAX_BODIES];
    effort_acc ea[EVA_MAX_BODIES];
    load_source src[EVA_MAX_BODIES];
    double tl[EVA_MAX_BODIES][2];
    int i, k, k0, k1, nq = r->nq, n;
    memset(out, 0, sizeof *out);
    if (nq > EVA_MAX_BODIES)
        nq = EVA_MAX_BODIES;

    /* Stage 1: the tolerances (as reported: deg, N*m per side), and which
     * samples count. */
    out->angle_tol = t ? t->angle_tol * TXT_RAD2DEG : 0.0;
    out->torque_tol = t ? t->torque_tol * t->torque_scale : 0.0;
    out->failure_window = t ? t->failure_window : 0.0;
    n = valid_samples(r, out->failure_window);
    out->nq = nq;
    out->samples = n;
    out->flagged = (r->n > 0 ? r->n : 0) - n;
    out->valid_end_s = n > 0 ? r->t[n - 1] : NAN;
    out->failed = r->failed;

    /* Stage 2: extremes, both limit checks and the load measures of every
     * joint, block by block of samples: a long run's arrays are read from
     * memory once, not once per joint (each joint's samples are taken in
     * the same order). */
    for (i = 0; i < nq; i++) {
        eva_joint_summary *js = &out->joint[i];
        const eva_task_joint *jc = (t && i < t->nq) ? &t->joint[i] : NULL;
        /* angles checked in the model's radians, reported in degrees */
        check_init(&ca[i], jc && jc->has_angle_limits, jc ? jc->angle_limits : NULL,
                   t ? t->angle_tol : 0.0);
        check_init(&ct[i], 0, NULL, out->torque_tol); /* on with the first strength band */
        range_reset(&js->angle);
        range_reset(&js->velocity);
        range_reset(&js->acceleration);
        range_reset(&js->torque);
        range_reset(&js->suit);
        range_reset(&js->muscle);
        range_reset(&js->strength_pct);
        if (want_load)
            src[i] = load_begin(t, jc, r, &ea[i], tl[i]);
    }
    for (k0 = 0; k0 < n; k0 = k1) {
        k1 = n - k0 > SUM_BLOCK ? k0 + SUM_BLOCK : n;
        for (i = 0; i < nq; i++) {
            const eva_task_joint *jc = (t && i < t->nq) ? &t->joint[i] : NULL;
            eva_joint_summary *js = &out->joint[i];
            for (k = k0; k < k1; k++) {
                size_t ix = (size_t)k * (size_t)r->nq + (size_t)i;
                sample_add(t, jc, r, ix, r->t[k], js, &ca[i], &ct[i]);
                if (want_load)
                    load_add(&ea[i], src[i], tl[i], r, ix, r->t[k]);
            }
        }
    }

    /* Stage 3: per joint, the checks' verdicts and the load measures. */
    for (i = 0; i < nq; i++) {
        eva_joint_summary *js = &out->joint[i];
        joint_finish(js, &ca[i], &ct[i], n);
        if (want_load)
            effort_end(&ea[i], &js->load);
        if (js->angle_exceeded || js->torque_exceeded)
            out->exceeded = 1;
        else if (js->angle_at_limit || js->torque_at_limit)
            out->at_limit = 1;
    }
    if (out->exceeded)
        out->at_limit = 0;
}

void sum_compute(const eva_task *t, const eva_result *r, eva_summary *out)
{
    summarise(t, r, out, 1);
}

void sum_compute_limits(const eva_task *t, const eva_result *r, eva_summary *out)
{
    summarise(t, r, out, 0);
}

const char *sum_joint_status(const eva_joint_summary *js)
{
    if (js->angle_exceeded && js->torque_exceeded)
        return "ANGLE+TORQUE";
    if (js->angle_exceeded)
        return "ANGLE";
    if (js->torque_exceeded)
        return "TORQUE";
    if (js->angle_at_limit || js->torque_at_limit)
        return "at limit";
    return "ok";
}

const char *sum_status(const eva_summary *sm)
{
    if (sm->failed)
        return "failed";
    return sm->exceeded ? "exceeded" : sm->at_limit ? "at limit" : "ok";
}

/* test_summary.c — extremes and limit checks on synthetic runs whose
 * extremes and crossing times follow from their construction. */
#define _GNU_SOURCE /* sched_setaffinity, CPU_SET */
#include <math.h>
#include <sched.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "summary.h"
#include "testutil.h"
#include "text.h"

#define PI 3.14159265358979323846
#define D2R (PI / 180.0)

/* Construction of the synthetic run:
 *   joint 0: angle  C0 + A0 sin(w t) deg, torque T0 cos(w t)
 *   joint 1: angle  C1 + A1 sin(w t) deg, torque T1 sin(w t), no limits
 *   joint 2: angle  C2 + A2 sin(w t) deg, torque 0, a narrow angle band
 * with w = 2 pi / P, sampled every H seconds from 0 to 2 P. */
#define P 4.0
#define H 0.01
#define NS 801          /* 2 P / H + 1 */
#define C0 30.0
#define A0 20.0
#define T0 50.0
#define C1 -10.0
#define A1 5.0
#define T1 7.0
#define C2 0.0
#define A2 10.0

typedef struct {
    eva_scenario s;
    eva_result r;
} fixture;

static double w(void)
{
    return 2.0 * PI / P;
}

static void fill(eva_result *r, int nq, int n)
{
    int k, i;
    memset(r, 0, sizeof *r);
    r->nq = nq;
    r->n = n;
    r->cap = n;
    r->duration = 2.0 * P;
    r->t = calloc((size_t)n + 1, sizeof *r->t);
    r->q = calloc((size_t)(n + 1) * nq, sizeof *r->q);
    r->qd = calloc((size_t)(n + 1) * nq, sizeof *r->qd);
    r->qdd = calloc((size_t)(n + 1) * nq, sizeof *r->qdd);
    r->tau = calloc((size_t)(n + 1) * nq, sizeof *r->tau);
    r->pose = calloc((size_t)(n + 1) * 3, sizeof *r->pose);
    r->target = calloc((size_t)(n + 1) * 3, sizeof *r->target);
    r->fail_joint = -1;
    for (k = 0; k < n; k++) {
        double t = k * H, sn = sin(w() * t), cs = cos(w() * t);
        const double C[3] = {C0, C1, C2}, A[3] = {A0, A1, A2};
        r->t[k] = t;
        for (i = 0; i < nq; i++) {
            size_t ix = (size_t)k * nq + i;
            r->q[ix] = (C[i] + A[i] * sn) * D2R;
            r->qd[ix] = A[i] * w() * cs * D2R;
            r->qdd[ix] = -A[i] * w() * w() * sn * D2R;
        }
        r->tau[(size_t)k * nq + 0] = T0 * cs;
        r->tau[(size_t)k * nq + 1] = T1 * sn;
        r->tau[(size_t)k * nq + 2] = 0.0;
    }
}

static void joint(eva_scenario *s, int i, const char *name)
{
    eva_joint_cfg *j = &s->joint[i];
    memset(j, 0, sizeof *j);
    snprintf(j->name, sizeof j->name, "%s", name);
    snprintf(j->body, sizeof j->body, "%s", name);
    j->mode = EVA_MODE_DRIVEN;
}

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    eva_scenario *s = &f->s;
    snprintf(s->name, sizeof s->name, "synthetic");
    s->njoint = 3;
    joint(s, 0, "a");
    joint(s, 1, "b");
    joint(s, 2, "c");
    /* joint 0: only the upper angle limit is crossed (at sin = 1/2), only
     * the lower torque limit (at cos = -0.8). */
    s->joint[0].has_angle_limits = 1;
    s->joint[0].angle_limits[0] = C0 - A0 - 1.0;
    s->joint[0].angle_limits[1] = C0 + 0.5 * A0;
    s->joint[0].has_torque_limits = 1;
    s->joint[0].torque_limits[0] = -0.8 * T0;
    s->joint[0].torque_limits[1] = 2.0 * T0;
    /* joint 2: both sides of a narrow band are crossed. */
    s->joint[2].has_angle_limits = 1;
    s->joint[2].angle_limits[0] = C2 - 0.9 * A2;
    s->joint[2].angle_limits[1] = C2 + 0.2 * A2;
    fill(&f->r, 3, NS);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    tu_free_result(&f->r);
    free(f);
    return 0;
}

/* The scenario compiled against a chain of three pins a, b, c (what
 * scn_compile needs: bodies for the joints), then the summary on it. */
static void summarise(const eva_scenario *s, const eva_result *r, eva_summary *sm)
{
    eva_model *m = malloc(sizeof *m);
    eva_task *t = malloc(sizeof *t);
    eva_scenario *c = malloc(sizeof *c);
    eva_diag d;
    assert_non_null(m);
    assert_non_null(t);
    assert_non_null(c);
    eva_model_init(m);
    tu_add_link(m, "a", -1, 0, 0, 1.0, 0.1, 0.2);
    tu_add_link(m, "b", 0, 0.4, 0.2, 1.0, 0.1, 0.2);
    tu_add_link(m, "c", 1, 0.4, 0.2, 1.0, 0.1, 0.2);
    assert_int_equal(eva_model_finish(m, NULL), 0);
    *c = *s;
    snprintf(c->endpoint, sizeof c->endpoint, "c");
    assert_int_equal(scn_compile(c, m, t, &d), 0);
    sum_compute(t, r, sm);
    free(c);
    free(t);
    free(m);
}

/* First sample time strictly after t_cross. */
static double first_sample_after(double t_cross)
{
    double k = ceil(t_cross / H - 1e-9);
    if (k * H <= t_cross + 1e-12)
        k += 1.0;
    return k * H;
}

static void test_extremes(void **state)
{
    fixture *f = *state;
    eva_summary sm;
    double tol = 1e-9;
    summarise(&f->s, &f->r, &sm);
    assert_int_equal(sm.nq, 3);
    assert_int_equal(sm.samples, NS);
    assert_int_equal(sm.failed, 0);
    /* Peaks of the sine fall on samples (t = P/4, 3P/4, ...). */
    assert_true(fabs(sm.joint[0].angle.max - (C0 + A0)) < tol);
    assert_true(fabs(sm.joint[0].angle.min - (C0 - A0)) < tol);
    assert_true(fabs(sm.joint[1].angle.max - (C1 + A1)) < tol);
    assert_true(fabs(sm.joint[1].angle.min - (C1 - A1)) < tol);
    /* Velocity A w cos, extremes at t = 0 and P/2 (deg/s). */
    assert_true(fabs(sm.joint[0].velocity.max - A0 * w()) < tol);
    assert_true(fabs(sm.joint[0].velocity.min + A0 * w()) < tol);
    /* Acceleration -A w^2 sin. */
    assert_true(fabs(sm.joint[0].acceleration.min + A0 * w() * w()) < tol);
    assert_true(fabs(sm.joint[0].acceleration.max - A0 * w() * w()) < tol);
    /* Torque as reported, no unit change. */
    assert_true(fabs(sm.joint[0].torque.max - T0) < tol);
    assert_true(fabs(sm.joint[0].torque.min + T0) < tol);
    assert_true(fabs(sm.joint[1].torque.max - T1) < tol);
    assert_true(fabs(sm.joint[2].torque.max) < tol);
}

/* Every extreme equals a brute-force scan of the samples in the reported
 * unit (each angle, rate and acceleration times 180/pi before comparing),
 * to the bit, over more samples than one block and with a suit array
 * (the summary takes extremes in radians and converts them once). */
static void test_extremes_brute_force(void **state)
{
    fixture *f = *state;
    eva_result *r = &f->r;
    eva_summary sm;
    size_t cells = (size_t)NS * 3;
    int i, k, q;
    r->suit = calloc(cells, sizeof *r->suit);
    r->muscle = calloc(cells, sizeof *r->muscle);
    assert_true(r->suit && r->muscle);
    for (k = 0; k < NS; k++)
        for (i = 0; i < 3; i++) {
            size_t ix = (size_t)k * 3 + i;
            r->suit[ix] = (i + 1) * 0.37 * cos(1.7 * w() * r->t[k]);
            r->muscle[ix] = r->tau[ix] - r->suit[ix];
        }
    r->qd[5 * 3 + 1] = -0.0; /* a signed zero among the rates */
    summarise(&f->s, r, &sm);
    for (i = 0; i < 3; i++) {
        const double *col[6] = {r->q, r->qd, r->qdd, r->tau, r->suit, r->muscle};
        const eva_range *got[6] = {&sm.joint[i].angle, &sm.joint[i].velocity,
                                   &sm.joint[i].acceleration, &sm.joint[i].torque,
                                   &sm.joint[i].suit, &sm.joint[i].muscle};
        for (q = 0; q < 6; q++) {
            double lo = HUGE_VAL, hi = -HUGE_VAL;
            for (k = 0; k < NS; k++) {
                double v = col[q][(size_t)k * 3 + i] * (q < 3 ? 180.0 / PI : 1.0);
                lo = v < lo ? v : lo;
                hi = v > hi ? v : hi;
            }
            assert_true(got[q]->min == lo && got[q]->max == hi);
            assert_true(signbit(got[q]->min) == signbit(lo) &&
                        signbit(got[q]->max) == signbit(hi));
        }
    }
    free(r->suit);
    free(r->muscle);
    r->suit = r->muscle = NULL;
}

/* Angle checks of neighbouring joints that both have limits (the summary
 * takes such pairs together) against a scan of each joint alone: margin,
 * worst distance, first time past, at limit and exceeded to the bit;
 * joint 0 crosses its upper limit, joint 1 its lower, joint 2 both, one
 * sample of joint 1 is NaN (skipped), and a tolerance applies. */
static void test_angle_pairs_brute_force(void **state)
{
    fixture *f = *state;
    eva_scenario s = f->s;
    eva_result *r = &f->r;
    eva_summary sm;
    int i, k;
    s.check.angle_tolerance = 0.3;
    s.joint[1].has_angle_limits = 1;
    s.joint[1].angle_limits[0] = C1 - A1 + 0.8;
    s.joint[1].angle_limits[1] = C1 + A1 + 0.2; /* within the tolerance: touched */
    r->q[(size_t)7 * 3 + 1] = NAN;
    summarise(&s, r, &sm);
    for (i = 0; i < 3; i++) {
        const eva_joint_summary *js = &sm.joint[i];
        double lo = s.joint[i].angle_limits[0] * TXT_DEG, hi = s.joint[i].angle_limits[1] * TXT_DEG;
        double tol = 0.3 * TXT_DEG, margin = HUGE_VAL, worst = 0.0, first = 0.0;
        int touched = 0, exceeded = 0;
        for (k = 0; k < NS; k++) {
            double v = r->q[(size_t)k * 3 + i], e, in;
            if (isnan(v))
                continue;
            e = v < lo ? lo - v : v > hi ? v - hi : 0.0;
            in = fmin(v - lo, hi - v);
            margin = in < margin ? in : margin;
            touched |= in <= tol;
            worst = e > worst ? e : worst;
            if (e > tol && !exceeded) {
                exceeded = 1;
                first = r->t[k];
            }
        }
        assert_int_equal(js->angle_exceeded, exceeded);
        assert_int_equal(js->angle_at_limit, !exceeded && touched);
        assert_true(js->angle_margin == margin * TXT_RAD2DEG);
        assert_true(js->angle_margin_pct == 100.0 * margin / (hi - lo));
        assert_true(js->angle_first_s == first);
        assert_true(js->angle_worst == (exceeded ? worst : 0.0) * TXT_RAD2DEG);
    }
    assert_true(sm.joint[0].angle_exceeded && sm.joint[1].angle_exceeded &&
                sm.joint[2].angle_exceeded);
    assert_true(sm.joint[0].angle_first_s != sm.joint[1].angle_first_s);
    r->q[(size_t)7 * 3 + 1] = (C1 + A1 * sin(w() * 7 * H)) * D2R;
}

static void test_violations(void **state)
{
    fixture *f = *state;
    eva_summary sm;
    double tol = 1e-9, t_cross;
    summarise(&f->s, &f->r, &sm);
    assert_int_equal(sm.exceeded, 1);
    assert_string_equal(sum_status(&sm), "exceeded");

    /* joint 0 angle: above C0 + A0/2 once sin(w t) > 1/2. */
    assert_int_equal(sm.joint[0].angle_exceeded, 1);
    t_cross = asin(0.5) / w();
    assert_true(fabs(sm.joint[0].angle_first_s - first_sample_after(t_cross)) < 1e-9);
    assert_true(fabs(sm.joint[0].angle_worst - 0.5 * A0) < tol);

    /* joint 0 torque: below -0.8 T0 once cos(w t) < -0.8. */
    assert_int_equal(sm.joint[0].torque_exceeded, 1);
    t_cross = acos(-0.8) / w();
    assert_true(fabs(sm.joint[0].torque_first_s - first_sample_after(t_cross)) < 1e-9);
    assert_true(fabs(sm.joint[0].torque_worst - 0.2 * T0) < tol);

    /* joint 1 has no limits: never exceeded. */
    assert_int_equal(sm.joint[1].angle_exceeded, 0);
    assert_int_equal(sm.joint[1].torque_exceeded, 0);

    /* joint 2: the upper side is crossed first (sin > 0.2) and worst
     * (A - 0.2 A against 0.1 A below); no torque limits. */
    assert_int_equal(sm.joint[2].angle_exceeded, 1);
    t_cross = asin(0.2) / w();
    assert_true(fabs(sm.joint[2].angle_first_s - first_sample_after(t_cross)) < 1e-9);
    assert_true(fabs(sm.joint[2].angle_worst - 0.8 * A2) < tol);
    assert_int_equal(sm.joint[2].torque_exceeded, 0);
}

static void test_ok_when_within(void **state)
{
    fixture *f = *state;
    eva_scenario s = f->s;
    eva_summary sm;
    /* Limits exactly at the extremes: touching is not exceeding, but the
     * joint is at its limit (SPEC §12). */
    s.joint[0].angle_limits[0] = C0 - A0;
    s.joint[0].angle_limits[1] = C0 + A0;
    s.joint[0].torque_limits[0] = -T0;
    s.joint[0].torque_limits[1] = T0;
    s.joint[2].has_angle_limits = 0;
    summarise(&s, &f->r, &sm);
    assert_int_equal(sm.exceeded, 0);
    assert_int_equal(sm.joint[0].angle_exceeded, 0);
    assert_int_equal(sm.joint[0].torque_exceeded, 0);
    assert_string_equal(sum_status(&sm), "at limit");
}

static void test_failed_partial(void **state)
{
    fixture *f = *state;
    eva_result r = f->r;
    eva_summary sm;
    int kept = 180;  /* t = 0 .. 1.79 s: the first peak (t = 1) is in, the trough not */
    r.n = kept;
    r.failed = 1;
    r.fail_t = kept * H;
    r.fail_joint = 1;
    snprintf(r.fail_reason, sizeof r.fail_reason, "target out of reach");
    summarise(&f->s, &r, &sm);
    assert_int_equal(sm.samples, kept);
    assert_int_equal(sm.failed, 1);
    assert_string_equal(sum_status(&sm), "failed");
    assert_true(fabs(sm.joint[0].angle.max - (C0 + A0)) < 1e-9);
    /* Over [0, 1.79] s the sine's minimum is at t = 0. */
    assert_true(fabs(sm.joint[0].angle.min - C0) < 1e-9);
    /* The violation that had begun is still reported. */
    assert_int_equal(sm.joint[0].angle_exceeded, 1);
    /* The torque crossing (cos < -0.8 from t = 1.59 s)... */
    assert_true(acos(-0.8) / w() < (kept - 1) * H);
    assert_int_equal(sm.joint[0].torque_exceeded, 1);
    /* ...but its worst (cos = -1 at t = 2 s) was never reached. */
    assert_true(sm.joint[0].torque_worst < 0.2 * T0 - 1e-6);
    assert_true(fabs(sm.joint[0].torque_worst -
                     (-0.8 * T0 - T0 * cos(w() * (kept - 1) * H))) < 1e-9);
}

static void test_failed_without_samples(void **state)
{
    fixture *f = *state;
    eva_result r = f->r;
    eva_summary sm;
    r.n = 0;
    r.failed = 1;
    summarise(&f->s, &r, &sm);
    assert_int_equal(sm.samples, 0);
    assert_int_equal(sm.exceeded, 0);
    assert_true(isnan(sm.joint[0].angle.min));
    assert_true(isnan(sm.joint[0].torque.max));
    assert_string_equal(sum_status(&sm), "failed");
}

static void test_more_joints_than_sections(void **state)
{
    fixture *f = *state;
    eva_scenario s = f->s;
    eva_summary sm;
    /* An unresolved scenario with fewer sections: the rest have no limits. */
    s.njoint = 1;
    summarise(&s, &f->r, &sm);
    assert_int_equal(sm.nq, 3);
    assert_int_equal(sm.joint[2].angle_exceeded, 0);
    assert_int_equal(sm.joint[0].angle_exceeded, 1);
}

/* SPEC §12: a violation no larger than the tolerance is "at limit", not
 * exceeded; a larger one is exceeded. Joint 0's angle peaks at C0 + A0
 * exactly (a sample at t = P/4). */
static void test_tolerance_at_limit(void **state)
{
    fixture *f = *state;
    eva_scenario s = f->s;
    eva_summary sm;
    s.check.angle_tolerance = 0.1;
    s.check.torque_tolerance = 0.1;
    s.joint[0].angle_limits[1] = C0 + A0 - 0.05;   /* 0.05 deg past at the peak */
    s.joint[0].torque_limits[0] = -2.0 * T0;       /* torque well inside */
    s.joint[2].has_angle_limits = 0;
    summarise(&s, &f->r, &sm);
    assert_int_equal(sm.joint[0].angle_exceeded, 0);
    assert_int_equal(sm.joint[0].angle_at_limit, 1);
    assert_int_equal(sm.exceeded, 0);
    assert_int_equal(sm.at_limit, 1);
    assert_string_equal(sum_joint_status(&sm.joint[0]), "at limit");
    assert_string_equal(sum_status(&sm), "at limit");
    assert_true(fabs(sm.joint[0].angle_margin - -0.05) < 1e-9);

    s.joint[0].angle_limits[1] = C0 + A0 - 0.2;    /* 0.2 deg past: exceeded */
    summarise(&s, &f->r, &sm);
    assert_int_equal(sm.joint[0].angle_exceeded, 1);
    assert_int_equal(sm.joint[0].angle_at_limit, 0);
    assert_true(fabs(sm.joint[0].angle_worst - 0.2) < 1e-9);
    assert_string_equal(sum_status(&sm), "exceeded");
    assert_int_equal(sm.at_limit, 0);

    s.joint[0].angle_limits[1] = C0 + A0;          /* exactly on it: at limit */
    summarise(&s, &f->r, &sm);
    assert_int_equal(sm.joint[0].angle_exceeded, 0);
    assert_int_equal(sm.joint[0].angle_at_limit, 1);
    assert_true(fabs(sm.joint[0].angle_margin) < 1e-9);
}

/* Margins: the least distance inside the band over the samples, in units
 * and in % of the band's width, negative when past it. */
static void test_margins(void **state)
{
    fixture *f = *state;
    eva_scenario s = f->s;
    eva_summary sm;
    double width;
    s.joint[0].angle_limits[0] = C0 - A0 - 1.0;    /* 1 deg below the trough */
    s.joint[0].angle_limits[1] = C0 + A0 + 3.0;    /* 3 deg above the peak */
    summarise(&s, &f->r, &sm);
    width = 2.0 * A0 + 4.0;
    assert_true(fabs(sm.joint[0].angle_margin - 1.0) < 1e-9);
    assert_true(fabs(sm.joint[0].angle_margin_pct - 100.0 / width) < 1e-9);
    assert_int_equal(sm.joint[0].angle_at_limit, 0);
    assert_int_equal(sm.joint[0].angle_exceeded, 0);
    /* torque T0 cos reaches -T0 against a lower limit of -0.8 T0 */
    assert_true(fabs(sm.joint[0].torque_margin - -0.2 * T0) < 1e-9);
    assert_true(fabs(sm.joint[0].torque_margin_pct - 100.0 * -0.2 * T0 / (2.8 * T0)) < 1e-9);
    /* a joint without limits has none */
    assert_true(isnan(sm.joint[1].angle_margin) && isnan(sm.joint[1].torque_margin));
}

/* After a failure the samples of the last check.failure_window seconds are
 * flagged: a spike there sets no extreme and no violation, and the summary
 * says where the samples it used end. */
static void test_failure_window_flags_spike(void **state)
{
    fixture *f = *state;
    eva_scenario s = f->s;
    eva_summary sm;
    int n = 500, k, i;
    f->r.n = n;
    f->r.failed = 1;
    f->r.fail_t = f->r.t[n - 1] + H;
    for (k = n - 3; k < n; k++)            /* the singular spike */
        for (i = 0; i < 3; i++)
            f->r.tau[(size_t)k * 3 + i] = 1e6;
    s.check.failure_window = 0.05;          /* samples after fail_t - 0.05 */
    summarise(&s, &f->r, &sm);
    assert_int_equal(sm.flagged, 4);        /* t > fail_t - 0.05: the last 4 */
    assert_int_equal(sm.samples, n - 4);
    assert_true(fabs(sm.valid_end_s - f->r.t[n - 5]) < 1e-12);
    for (i = 0; i < 3; i++)
        assert_true(sm.joint[i].torque.max < 1e3);
    assert_int_equal(sm.joint[0].torque_exceeded, 1);  /* the real violation stays */
    /* without the window the spike is what the summary sees */
    s.check.failure_window = 0.0;
    summarise(&s, &f->r, &sm);
    assert_int_equal(sm.flagged, 0);
    assert_true(sm.joint[1].torque.max == 1e6);
}

/* Equal, or both NaN. */
static int same(double a, double b)
{
    return a == b || (isnan(a) && isnan(b));
}

/* Strength bands stored per sample (as musc_fill leaves them), varying,
 * NaN at some samples of joint 1 (either side) and at every sample of
 * joint 2: the
 * torque check, margin and per cent of strength against a reference
 * taken sample by sample here, and the load measures against
 * effort_compute over the whole column at once (the summary reads the
 * samples block by block). */
static void test_stored_bands(void **state)
{
    fixture *f = *state;
    eva_result *r = &f->r;
    eva_summary sm;
    size_t cells = (size_t)NS * 3;
    int i, k;
    r->muscle = calloc(cells, sizeof *r->muscle);
    r->suit = calloc(cells, sizeof *r->suit);
    r->strength_lo = calloc(cells, sizeof *r->strength_lo);
    r->strength_hi = calloc(cells, sizeof *r->strength_hi);
    assert_true(r->muscle && r->suit && r->strength_lo && r->strength_hi);
    for (k = 0; k < NS; k++)
        for (i = 0; i < 3; i++) {
            size_t ix = (size_t)k * 3 + i;
            double t = r->t[k];
            r->suit[ix] = 0.1 * i * sin(w() * t);
            r->muscle[ix] = r->tau[ix] - r->suit[ix];
            r->strength_hi[ix] = 40.0 + 10.0 * sin(3.0 * w() * t);
            r->strength_lo[ix] = -(30.0 + 5.0 * cos(w() * t));
            if ((i == 1 && k % 7 == 3) || i == 2)
                r->strength_lo[ix] = NAN;
            if (i == 1 && k % 11 == 5)
                r->strength_hi[ix] = NAN;
        }
    summarise(&f->s, r, &sm);
    for (i = 0; i < 3; i++) {
        const eva_joint_summary *js = &sm.joint[i];
        double margin = HUGE_VAL, worst = 0.0, first = 0.0, pmin = HUGE_VAL, pmax = -HUGE_VAL;
        double lo = 0.0, hi = 0.0;
        int on = 0, exceeded = 0;
        effort_joint load;
        for (k = 0; k < NS; k++) {
            size_t ix = (size_t)k * 3 + i;
            double mu = r->muscle[ix], st, pct, e;
            if (isnan(r->strength_lo[ix]) || isnan(r->strength_hi[ix]))
                continue;
            on = 1;
            lo = r->strength_lo[ix];
            hi = r->strength_hi[ix];
            margin = fmin(margin, fmin(mu - lo, hi - mu));
            e = mu < lo ? lo - mu : mu > hi ? mu - hi : 0.0;
            worst = fmax(worst, e);
            if (e > sm.torque_tol && !exceeded) {
                exceeded = 1;
                first = r->t[k];
            }
            st = mu >= 0.0 ? hi : -lo;
            pct = mu == 0.0 ? 0.0 : 100.0 * fabs(mu) / st;
            pmin = fmin(pmin, pct);
            pmax = fmax(pmax, pct);
        }
        assert_int_equal(js->torque_exceeded, exceeded);
        if (!on) {
            assert_true(isnan(js->torque_margin) && isnan(js->strength_pct.min));
        } else {
            assert_true(js->torque_margin == margin);
            assert_true(js->torque_margin_pct == 100.0 * margin / (hi - lo));
            assert_true(js->strength_pct.min == pmin && js->strength_pct.max == pmax);
            assert_true(!exceeded || (js->torque_worst == worst && js->torque_first_s == first));
        }
        effort_compute(r->t, NS, r->qd + i, r->muscle + i, 3, r->strength_lo + i,
                       r->strength_hi + i, 3, effort_et_for(f->s.joint[i].name), &load);
        assert_true(same(js->load.work_pos, load.work_pos) &&
                    same(js->load.work_neg, load.work_neg) &&
                    same(js->load.impulse, load.impulse) && same(js->load.rms, load.rms));
        assert_int_equal(js->load.has_strength, load.has_strength);
        assert_true(same(js->load.peak_pct, load.peak_pct) &&
                    same(js->load.above_half_s, load.above_half_s) &&
                    same(js->load.endurance, load.endurance));
    }
    assert_true(sm.joint[0].load.has_strength && !sm.joint[1].load.has_strength);
    free(r->muscle);
    free(r->suit);
    free(r->strength_lo);
    free(r->strength_hi);
}

/* A long run's summary, which takes two threads with part of the joints
 * each where the process may use two CPUs, equals the one-thread summary
 * of the process held to one CPU, to the bit (stored bands with gaps, so
 * that every kind of joint is in it). */
static void test_two_parts_same(void **state)
{
    fixture *f = *state;
    eva_result r;
    eva_summary *one = malloc(sizeof *one), *two = malloc(sizeof *two);
    cpu_set_t all, first;
    int n = 300001, i, k, c;
    size_t cells = (size_t)n * 3;
    assert_true(one && two);
    if (sched_getaffinity(0, sizeof all, &all) != 0 || CPU_COUNT(&all) < 2) {
        free(one);
        free(two);
        skip(); /* one CPU: every summary is one part */
    }
    fill(&r, 3, n);
    r.muscle = calloc(cells, sizeof *r.muscle);
    r.suit = calloc(cells, sizeof *r.suit);
    r.strength_lo = calloc(cells, sizeof *r.strength_lo);
    r.strength_hi = calloc(cells, sizeof *r.strength_hi);
    assert_true(r.muscle && r.suit && r.strength_lo && r.strength_hi);
    for (k = 0; k < n; k++)
        for (i = 0; i < 3; i++) {
            size_t ix = (size_t)k * 3 + i;
            r.suit[ix] = 0.1 * i * sin(w() * r.t[k]);
            r.muscle[ix] = r.tau[ix] - r.suit[ix];
            r.strength_hi[ix] = 40.0 + 10.0 * sin(3.0 * w() * r.t[k]);
            r.strength_lo[ix] = i == 2 || (i == 1 && k % 7 == 3) ? NAN : -(30.0 + 5.0 * cos(w() * r.t[k]));
        }
    summarise(&f->s, &r, two);
    for (c = 0; !CPU_ISSET(c, &all); c++)
        ;
    CPU_ZERO(&first);
    CPU_SET(c, &first);
    assert_int_equal(sched_setaffinity(0, sizeof first, &first), 0);
    summarise(&f->s, &r, one);
    assert_int_equal(sched_setaffinity(0, sizeof all, &all), 0);
    assert_int_equal(one->samples, n);
    assert_true(one->joint[0].load.has_strength && !one->joint[2].load.has_strength);
    assert_memory_equal(one, two, sizeof *one);
    free(r.muscle);
    free(r.suit);
    free(r.strength_lo);
    free(r.strength_hi);
    r.muscle = r.suit = r.strength_lo = r.strength_hi = NULL;
    tu_free_result(&r);
    free(one);
    free(two);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_extremes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_extremes_brute_force, setup, teardown),
        cmocka_unit_test_setup_teardown(test_angle_pairs_brute_force, setup, teardown),
        cmocka_unit_test_setup_teardown(test_violations, setup, teardown),
        cmocka_unit_test_setup_teardown(test_ok_when_within, setup, teardown),
        cmocka_unit_test_setup_teardown(test_failed_partial, setup, teardown),
        cmocka_unit_test_setup_teardown(test_failed_without_samples, setup, teardown),
        cmocka_unit_test_setup_teardown(test_more_joints_than_sections, setup, teardown),
        cmocka_unit_test_setup_teardown(test_tolerance_at_limit, setup, teardown),
        cmocka_unit_test_setup_teardown(test_margins, setup, teardown),
        cmocka_unit_test_setup_teardown(test_failure_window_flags_spike, setup, teardown),
        cmocka_unit_test_setup_teardown(test_stored_bands, setup, teardown),
        cmocka_unit_test_setup_teardown(test_two_parts_same, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* effort.c — cumulative load on a joint (see effort.h). */
#include "effort.h"

#include <math.h>
#include <string.h>

/* A sample whose strength is zero (outside Anderson's active range, or past
 * the fitted maximum rate) while the muscle pulls counts as this fraction
 * of strength, so the measures stay finite and still say "far too much". */
#define EFFORT_F_CAP 100.0

/* Frey-Law & Avin 2010, Ergonomics 53:109, Table 2: ET = b0 * f^b1 (s). */
static const effort_et et_rows[] = {
    {"ankle", 34.71, -2.06},
    {"knee", 19.38, -1.88},
    {"trunk", 22.69, -2.27},    /* also the hip (SPEC §11: trunk/hip) */
    {"shoulder", 14.86, -1.83},
    {"elbow", 17.98, -2.21},
    {"general", 21.92, -1.98},  /* every other joint, the wrist included */
};

const effort_et *effort_et_for(const char *joint)
{
    size_t i;
    if (strcmp(joint, "hip") == 0)
        return &et_rows[2];
    for (i = 0; i < sizeof et_rows / sizeof et_rows[0] - 1; i++)
        if (strcmp(et_rows[i].region, joint) == 0)
            return &et_rows[i];
    return &et_rows[sizeof et_rows / sizeof et_rows[0] - 1];
}

double effort_endurance_time(const effort_et *e, double f)
{
    if (!(f > 0.0))
        return HUGE_VAL;
    return e->b0 * pow(f, e->b1);
}

/* Fraction of strength at one sample; NaN without strength data. */
static double fraction(double muscle, double strength)
{
    double a = fabs(muscle);
    if (isnan(strength))
        return NAN;
    if (a == 0.0)
        return 0.0;
    if (!(strength > 0.0) || a / strength > EFFORT_F_CAP)
        return EFFORT_F_CAP;
    return a / strength;
}

void effort_begin(effort_acc *a, const effort_et *et, int strength)
{
    memset(a, 0, sizeof *a);
    a->et = et;
    a->have = strength;
}

/* max(x, 0) and min(x, 0) as fmax(x, 0.0) and fmin(x, 0.0) give them (0
 * for a NaN x, +0 for -0), without the library call. */
static inline double pos_part(double x)
{
    return x > 0.0 ? x : 0.0;
}

static inline double neg_part(double x)
{
    return x < 0.0 ? x : 0.0;
}

/* One sample into the measures (effort_add and effort_add_samples); b0
 * and b1 are a->et's, read once by the caller. */
static inline void add_one(effort_acc *a, double b0, double b1, double t, double qd, double m,
                           double lo, double hi)
{
    effort_joint *out = &a->out;
    double p = m * qd;
    double st = !a->have ? NAN : m >= 0.0 ? hi : -lo;
    double f = fraction(m, st);
    double h = f > 0.5 ? 1.0 : 0.0;     /* above half of strength */
    double r = f > 0.0 ? 1.0 / (b0 * pow(f, b1)) : 0.0; /* 1 / effort_endurance_time */
    if (isnan(f))
        a->have = 0;
    else if (f > a->peak)
        a->peak = f;
    if (a->n > 0) {
        /* trapezoids over [t_prev, t] */
        double dt = t - a->t_prev;
        out->work_pos += 0.5 * dt * (pos_part(a->p0) + pos_part(p));
        out->work_neg += 0.5 * dt * (neg_part(a->p0) + neg_part(p));
        out->impulse += 0.5 * dt * (a->a0 + fabs(m));
        a->sq += 0.5 * dt * (a->s0 + m * m);
        out->above_half_s += 0.5 * dt * (a->h0 + h);
        out->endurance += 0.5 * dt * (a->r0 + r);
    } else {
        a->t_first = t;
        a->m_first = m;
    }
    a->p0 = p;
    a->a0 = fabs(m);
    a->s0 = m * m;
    a->h0 = h;
    a->r0 = r;
    a->t_prev = t;
    a->n++;
}

void effort_add(effort_acc *a, double t, double qd, double m, double lo, double hi)
{
    add_one(a, a->et->b0, a->et->b1, t, qd, m, lo, hi);
}

void effort_add_samples(effort_acc *a, const double *t, int n, const double *qd,
                        const double *muscle, int stride, const double *lo, const double *hi,
                        int sstride)
{
    /* the measures in a local copy while the samples are read: the
     * compiler keeps them in registers (the arrays cannot alias it) */
    effort_acc acc = *a;
    double b0 = acc.et->b0, b1 = acc.et->b1;
    int i, have = lo != NULL && hi != NULL;
    for (i = 0; i < n; i++)
        add_one(&acc, b0, b1, t[i], qd[(long)i * stride], muscle[(long)i * stride],
                have ? lo[(long)i * sstride] : NAN, have ? hi[(long)i * sstride] : NAN);
    *a = acc;
}

void effort_end(const effort_acc *a, effort_joint *out)
{
    double duration = a->n > 1 ? a->t_prev - a->t_first : 0.0;
    *out = a->out;
    out->rms = duration > 0.0 ? sqrt(a->sq / duration) : (a->n > 0 ? fabs(a->m_first) : 0.0);
    out->has_strength = a->have && a->n > 0;
    if (out->has_strength) {
        out->peak_pct = 100.0 * a->peak;
        out->endurance_flag = out->endurance >= 1.0;
    } else {
        out->peak_pct = NAN;
        out->above_half_s = NAN;
        out->endurance = NAN;
    }
}

void effort_compute(const double *t, int n, const double *qd, const double *muscle, int stride,
                    const double *lo, const double *hi, int sstride, const effort_et *et,
                    effort_joint *out)
{
    effort_acc a;
    effort_begin(&a, et, lo != NULL && hi != NULL);
    effort_add_samples(&a, t, n, qd, muscle, stride, lo, hi, sstride);
    effort_end(&a, out);
}

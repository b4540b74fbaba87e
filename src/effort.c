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

/* Samples whose fractions and endurance rates are taken before their
 * integrals (effort_add_samples); some 2 kB of stack. */
#define EFFORT_CHUNK 128

/* add_one's above-half flag h[i] and endurance rate r[i] = 1/ET(f) of
 * samples 0..n-1 while each has strength data, the peak fraction kept in
 * a; returns the samples rated: n, or the first without strength data
 * (a->have is then 0, and the measures that need strength are NaN
 * whatever the later samples hold). The powers are library calls: taken
 * here, apart from the integrals, they do not force those out of
 * registers at every sample. */
static int rate_chunk(effort_acc *a, const double *muscle, int stride, const double *lo,
                      const double *hi, int sstride, int n, double *h, double *r)
{
    double b0 = a->et->b0, b1 = a->et->b1, peak = a->peak, f_was = 0.0, r_was = 0.0;
    int i;
    for (i = 0; i < n; i++) {
        double m = muscle[(long)i * stride];
        double f = fraction(m, m >= 0.0 ? hi[(long)i * sstride] : -lo[(long)i * sstride]);
        if (isnan(f)) {
            a->have = 0;
            break;
        }
        peak = f > peak ? f : peak;
        h[i] = f > 0.5 ? 1.0 : 0.0;
        /* the same power again (a hold) is the same number: no call */
        if (f != f_was) {
            f_was = f;
            r_was = f > 0.0 ? 1.0 / (b0 * pow(f, b1)) : 0.0;
        }
        r[i] = r_was;
    }
    a->peak = peak;
    return i;
}

/* The state of add_one's integrals in locals while a chunk is summed:
 * the compiler keeps them in registers (the arrays cannot alias them). */
typedef struct {
    double work_pos, work_neg, impulse, sq, above, endurance; /* the sums (effort_acc) */
    double tp;             /* s, the last sample's time */
    double pp0, pn0;       /* W, max and min of its power and 0 */
    double a0, s0, h0, r0; /* its |muscle|, muscle^2, above-half flag, 1/ET */
} sums;

/* Samples 0..n-1 into the sums, those that need strength (h, r) too
 * when `rated`; always inlined with a constant `rated`: two loops. */
static inline void sum_samples(sums *z, const double *t, const double *qd, const double *muscle,
                               int stride, int i, int n, const double *h, const double *r,
                               int rated)
{
    sums s = *z;
    for (; i < n; i++) {
        double m = muscle[(long)i * stride], p = m * qd[(long)i * stride];
        double am = fabs(m), sq = m * m, pp = pos_part(p), pn = neg_part(p);
        double hdt = 0.5 * (t[i] - s.tp); /* 0.5 * dt, as add_one's products */
        s.work_pos += hdt * (s.pp0 + pp);
        s.work_neg += hdt * (s.pn0 + pn);
        s.impulse += hdt * (s.a0 + am);
        s.sq += hdt * (s.s0 + sq);
        if (rated) {
            s.above += hdt * (s.h0 + h[i]);
            s.endurance += hdt * (s.r0 + r[i]);
            s.h0 = h[i];
            s.r0 = r[i];
        }
        s.pp0 = pp;
        s.pn0 = pn;
        s.a0 = am;
        s.s0 = sq;
        s.tp = t[i];
    }
    *z = s;
}

/* add_one's integrals over samples 0..n-1, in time order, with their
 * flags h and rates r from rate_chunk; h and r NULL when the joint has no
 * strength data (a->have 0): the time above half and the endurance index
 * are NaN then (effort_end), so they are not summed. */
static void integrate_chunk(effort_acc *a, const double *t, const double *qd,
                            const double *muscle, int stride, int n, const double *h,
                            const double *r)
{
    sums s;
    int i = 0;
    if (n <= 0)
        return;
    s.work_pos = a->out.work_pos;
    s.work_neg = a->out.work_neg;
    s.impulse = a->out.impulse;
    s.sq = a->sq;
    s.above = a->out.above_half_s;
    s.endurance = a->out.endurance;
    s.tp = a->t_prev;
    s.pp0 = pos_part(a->p0);
    s.pn0 = neg_part(a->p0);
    s.a0 = a->a0;
    s.s0 = a->s0;
    s.h0 = a->h0;
    s.r0 = a->r0;
    if (a->n == 0) { /* the first sample: no trapezoid yet */
        double m = muscle[0], p = m * qd[0];
        a->t_first = t[0];
        a->m_first = m;
        s.pp0 = pos_part(p);
        s.pn0 = neg_part(p);
        s.a0 = fabs(m);
        s.s0 = m * m;
        s.h0 = h ? h[0] : 0.0;
        s.r0 = r ? r[0] : 0.0;
        s.tp = t[0];
        i = 1;
    }
    if (h) {
        sum_samples(&s, t, qd, muscle, stride, i, n, h, r, 1);
    } else {
        sum_samples(&s, t, qd, muscle, stride, i, n, NULL, NULL, 0);
        s.h0 = s.r0 = 0.0; /* add_one's, without strength data */
    }
    a->out.work_pos = s.work_pos;
    a->out.work_neg = s.work_neg;
    a->out.impulse = s.impulse;
    a->sq = s.sq;
    a->out.above_half_s = s.above;
    a->out.endurance = s.endurance;
    a->t_prev = s.tp;
    /* the last power itself: muscle * qdot again, the same product */
    a->p0 = muscle[(long)(n - 1) * stride] * qd[(long)(n - 1) * stride];
    a->a0 = s.a0;
    a->s0 = s.s0;
    a->h0 = s.h0;
    a->r0 = s.r0;
    a->n += n;
}

void effort_add_samples(effort_acc *a, const double *t, int n, const double *qd,
                        const double *muscle, int stride, const double *lo, const double *hi,
                        int sstride)
{
    double h[EFFORT_CHUNK], r[EFFORT_CHUNK];
    int i0, len;
    if (n > 0 && (!lo || !hi))
        a->have = 0; /* add_one's NaN strength at the first sample */
    /* chunk by chunk: the rates (the powers) first, then the integrals */
    for (i0 = 0; i0 < n; i0 += len) {
        long o = (long)i0 * stride;
        int rated = 0;
        len = n - i0 < EFFORT_CHUNK ? n - i0 : EFFORT_CHUNK;
        if (a->have)
            rated = rate_chunk(a, muscle + o, stride, lo + (long)i0 * sstride,
                               hi + (long)i0 * sstride, sstride, len, h, r);
        integrate_chunk(a, t + i0, qd + o, muscle + o, stride, rated, h, r);
        integrate_chunk(a, t + i0 + rated, qd + o + (long)rated * stride,
                        muscle + o + (long)rated * stride, stride, len - rated, NULL, NULL);
    }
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

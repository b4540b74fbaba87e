/* effort.c — cumulative load on a joint (see effort.h). */
#include "effort.h"

#include <emmintrin.h>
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

/* add_one's above-half flag h = hr[2i] and endurance rate r = hr[2i + 1] = 1/ET(f) of
 * samples 0..n-1 while each has strength data, the peak fraction kept in
 * a; returns the samples rated: n, or the first without strength data
 * (a->have is then 0, and the measures that need strength are NaN
 * whatever the later samples hold). The powers are library calls: taken
 * here, apart from the integrals, they do not force those out of
 * registers at every sample. */
static int rate_chunk(effort_acc *a, const double *muscle, int stride, const double *lo,
                      const double *hi, int sstride, int n, double *hr)
{
    double b0 = a->et->b0, b1 = a->et->b1, peak = a->peak, f_was = 0.0, r_was = 0.0;
    int i, rated;
    /* the fractions first (hr[2i + 1] holds f until its rate replaces it), */
    for (i = 0; i < n; i++) {
        double m = muscle[(long)i * stride];
        double f = fraction(m, m >= 0.0 ? hi[(long)i * sstride] : -lo[(long)i * sstride]);
        if (isnan(f)) {
            a->have = 0;
            break;
        }
        peak = f > peak ? f : peak;
        hr[2 * i] = f > 0.5 ? 1.0 : 0.0;
        hr[2 * i + 1] = f;
    }
    a->peak = peak;
    rated = i;
    /* then their rates, in a loop of little else around the library call */
    for (i = 0; i < rated; i++) {
        double f = hr[2 * i + 1];
        if (f != f_was) { /* the same power again (a hold) is the same number */
            f_was = f;
            r_was = f > 0.0 ? 1.0 / (b0 * pow(f, b1)) : 0.0;
        }
        hr[2 * i + 1] = r_was;
    }
    return rated;
}

/* The state of add_one's integrals while a chunk is summed, the six sums
 * and the last sample's terms in pairs of SSE2 lanes: each lane takes
 * add_one's operations for its sum in the same order. */
typedef struct {
    __m128d work;      /* J: work_pos, work_neg */
    __m128d sq;        /* N*m*s, N^2*m^2*s: impulse, the integral of muscle^2 */
    __m128d dose;      /* s, 1: above_half_s, endurance */
    __m128d p0;        /* W: max and min of the last power and 0 */
    __m128d a0;        /* N*m, N^2*m^2: the last |muscle|, muscle^2 */
    __m128d h0;        /* 1, 1/s: the last above-half flag, 1/ET */
    double tp;         /* s, the last sample's time */
} sums;

/* A sample's (max(p, 0), min(p, 0)) for its power p: pos_part and
 * neg_part, _mm_max_pd(x, 0) being x > 0 ? x : 0 and _mm_min_pd x < 0 ? x : 0. */
static inline __m128d power_parts(double p)
{
    __m128d v = _mm_set1_pd(p), z = _mm_setzero_pd();
    return _mm_move_sd(_mm_min_pd(v, z), _mm_max_pd(v, z));
}

/* A sample's (|m|, m^2) (fabs clears the sign bit). */
static inline __m128d muscle_parts(double m)
{
    __m128d v = _mm_set1_pd(m);
    __m128d abs = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
    return _mm_move_sd(_mm_mul_pd(v, v), _mm_and_pd(v, abs));
}

/* Samples i..n-1 into the sums, the time above half and the endurance
 * index too (flags and rates interleaved in hr) when `rated`; always
 * inlined with a constant `rated`: two loops. */
static inline void sum_samples(sums *z, const double *t, const double *qd, const double *muscle,
                               int stride, int i, int n, const double *hr, int rated)
{
    sums s = *z;
    for (; i < n; i++) {
        double m = muscle[(long)i * stride];
        __m128d p = power_parts(m * qd[(long)i * stride]), a = muscle_parts(m);
        __m128d hdt = _mm_set1_pd(0.5 * (t[i] - s.tp)); /* 0.5 * dt, as add_one's products */
        s.work = _mm_add_pd(s.work, _mm_mul_pd(hdt, _mm_add_pd(s.p0, p)));
        s.sq = _mm_add_pd(s.sq, _mm_mul_pd(hdt, _mm_add_pd(s.a0, a)));
        if (rated) {
            __m128d h = _mm_loadu_pd(hr + 2 * i);
            s.dose = _mm_add_pd(s.dose, _mm_mul_pd(hdt, _mm_add_pd(s.h0, h)));
            s.h0 = h;
        }
        s.p0 = p;
        s.a0 = a;
        s.tp = t[i];
    }
    *z = s;
}

/* add_one's integrals over samples 0..n-1, in time order, with their
 * flags and rates hr from rate_chunk; hr NULL when the joint has no
 * strength data (a->have 0): the time above half and the endurance index
 * are NaN then (effort_end), so they are not summed. */
static void integrate_chunk(effort_acc *a, const double *t, const double *qd,
                            const double *muscle, int stride, int n, const double *hr)
{
    sums s;
    int i = 0;
    if (n <= 0)
        return;
    s.work = _mm_set_pd(a->out.work_neg, a->out.work_pos);
    s.sq = _mm_set_pd(a->sq, a->out.impulse);
    s.dose = _mm_set_pd(a->out.endurance, a->out.above_half_s);
    s.p0 = power_parts(a->p0);
    s.a0 = _mm_set_pd(a->s0, a->a0);
    s.h0 = _mm_set_pd(a->r0, a->h0);
    s.tp = a->t_prev;
    if (a->n == 0) { /* the first sample: no trapezoid yet */
        double m = muscle[0];
        a->t_first = t[0];
        a->m_first = m;
        s.p0 = power_parts(m * qd[0]);
        s.a0 = muscle_parts(m);
        s.h0 = hr ? _mm_loadu_pd(hr) : _mm_setzero_pd();
        s.tp = t[0];
        i = 1;
    }
    if (hr) {
        sum_samples(&s, t, qd, muscle, stride, i, n, hr, 1);
    } else {
        sum_samples(&s, t, qd, muscle, stride, i, n, NULL, 0);
        s.h0 = _mm_setzero_pd(); /* add_one's, without strength data */
    }
    _mm_storel_pd(&a->out.work_pos, s.work);
    _mm_storeh_pd(&a->out.work_neg, s.work);
    _mm_storel_pd(&a->out.impulse, s.sq);
    _mm_storeh_pd(&a->sq, s.sq);
    _mm_storel_pd(&a->out.above_half_s, s.dose);
    _mm_storeh_pd(&a->out.endurance, s.dose);
    /* the last power itself: muscle * qdot again, the same product */
    a->p0 = muscle[(long)(n - 1) * stride] * qd[(long)(n - 1) * stride];
    _mm_storel_pd(&a->a0, s.a0);
    _mm_storeh_pd(&a->s0, s.a0);
    _mm_storel_pd(&a->h0, s.h0);
    _mm_storeh_pd(&a->r0, s.h0);
    a->t_prev = s.tp;
    a->n += n;
}

void effort_add_samples(effort_acc *a, const double *t, int n, const double *qd,
                        const double *muscle, int stride, const double *lo, const double *hi,
                        int sstride)
{
    double hr[2 * EFFORT_CHUNK];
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
                               hi + (long)i0 * sstride, sstride, len, hr);
        integrate_chunk(a, t + i0, qd + o, muscle + o, stride, rated, hr);
        integrate_chunk(a, t + i0 + rated, qd + o + (long)rated * stride,
                        muscle + o + (long)rated * stride, stride, len - rated, NULL);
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

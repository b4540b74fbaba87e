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
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include "summary.h"

#include <emmintrin.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>

#include "text.h"


static void range_reset(eva_range *r)
{
    r->min = HUGE_VAL;
    r->max = -HUGE_VAL;
}

/* (NaN changes nothing; written as selections the compiler can do
 * without a branch) */
static inline void range_add(eva_range *r, double v)
{
    r->min = v < r->min ? v : r->min;
    r->max = v > r->max ? v : r->max;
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

/* fmin(x, y) as the library gives it for the numbers met here, without
 * the call: the smaller, the other one when one is NaN (x86-64 glibc's
 * minsd: y for equal numbers, so fmin(+0, -0) is -0). */
static inline double min_of(double x, double y)
{
    if (isnan(x))
        return y;
    if (isnan(y))
        return x;
    return x < y ? x : y;
}

static inline void check_add(limit_check *c, double v, double t)
{
    double e, inside;
    if (!c->on || isnan(v))
        return;
    e = excess(v, c->lim);
    inside = min_of(v - c->lim[0], c->lim[1] - v);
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

/* Where a joint's strength band comes from for the torque check and the
 * load measures: what the run stored for every sample (muscle.h), else
 * the constant torque_limits per side (results built without musc_fill;
 * tl set), or none. */
typedef enum { BAND_NONE, BAND_STORED, BAND_CONST } band_source;

static band_source band_of(const eva_task *t, const eva_task_joint *jc, const eva_result *r,
                           double tl[2])
{
    if (r->strength_lo && r->strength_hi)
        return BAND_STORED;
    return task_torque_limits_side(t, jc, tl) ? BAND_CONST : BAND_NONE;
}

/* Per cent of the strength in the muscle torque's direction. */
static double strength_pct(double mu, const double lim[2])
{
    double st = mu >= 0.0 ? lim[1] : -lim[0];
    if (mu == 0.0)
        return 0.0;
    return st > 0.0 ? 100.0 * fabs(mu) / st : HUGE_VAL;
}

/* Start joint i's load measures (effort.h) on the strength band src
 * (band_of) says the torque check uses. */
static void load_begin(const eva_task_joint *jc, band_source src, effort_acc *ea)
{
    effort_begin(ea, effort_et_for(jc ? jc->name : ""), src != BAND_NONE);
}

/* Samples k0..k1-1 of joint i into its load measures. */
static void load_block(effort_acc *ea, band_source src, const double tl[2], const eva_result *r,
                       int i, int k0, int k1)
{
    size_t nq = (size_t)r->nq, ix = (size_t)k0 * nq + (size_t)i;
    const double *mu = r->muscle ? r->muscle : r->tau;
    const double *lo = src == BAND_STORED ? r->strength_lo + ix : src == BAND_CONST ? &tl[0] : NULL;
    const double *hi = src == BAND_STORED ? r->strength_hi + ix : src == BAND_CONST ? &tl[1] : NULL;
    effort_add_samples(ea, r->t + k0, k1 - k0, r->qd + ix, mu + ix, r->nq, lo, hi,
                       src == BAND_STORED ? r->nq : 0);
}

#define SUM_BLOCK 256 /* samples a block (with every joint's arrays: some 110 kB) */

/* One joint's extremes (angle, velocity and acceleration in the model's
 * rad, rad/s, rad/s^2 until joint_finish; torques in N*m per side; %) and
 * both checks while its samples are read. */
typedef struct {
    eva_range angle, velocity, acceleration, torque, suit, muscle, strength_pct;
    limit_check ca;  /* angle, rad */
    limit_check ct;  /* muscle torque against strength, N*m per side */
} joint_acc;

/* Samples k0..k1-1 of joint i into its extremes. The angles and rates
 * stay in radians here: a product with the positive RAD2DEG keeps the
 * order of any two numbers (rounding is monotonic) and their signs, so
 * the extreme of the products is the product of the extreme (joint_finish
 * takes it). The extremes in locals: the compiler keeps them in registers
 * (the arrays cannot alias them). */
static void extremes_block(joint_acc *acc, const eva_result *r, int i, int k0, int k1)
{
    static const double zero = 0.0; /* the suit of a result without one */
    size_t nq = (size_t)r->nq, ix = (size_t)k0 * nq + (size_t)i, n = (size_t)(k1 - k0), k;
    const double *q = r->q + ix, *qd = r->qd + ix, *qdd = r->qdd + ix, *tau = r->tau + ix;
    const double *mu = (r->muscle ? r->muscle : r->tau) + ix;
    const double *su = r->suit ? r->suit + ix : &zero;
    size_t ss = r->suit ? nq : 0;
    eva_range a = acc->angle, v = acc->velocity, ac = acc->acceleration, tq = acc->torque;
    eva_range sr = acc->suit, mr = acc->muscle;
    for (k = 0; k < n; k++) {
        range_add(&a, q[k * nq]);
        range_add(&v, qd[k * nq]);
        range_add(&ac, qdd[k * nq]);
        range_add(&tq, tau[k * nq]);
        range_add(&sr, su[k * ss]);
        range_add(&mr, mu[k * nq]);
    }
    acc->angle = a;
    acc->velocity = v;
    acc->acceleration = ac;
    acc->torque = tq;
    acc->suit = sr;
    acc->muscle = mr;
}

/* One quantity of two neighbouring joints (a sample's pair of numbers at
 * p) into their extremes, one SSE2 lane each: _mm_min_pd(v, m) is
 * v < m ? v : m and _mm_max_pd(v, m) is v > m ? v : m in every lane
 * (the second operand where either is NaN), range_add's selections. */
static inline void pair_add(__m128d *mn, __m128d *mx, const double *p)
{
    __m128d v = _mm_loadu_pd(p);
    *mn = _mm_min_pd(v, *mn);
    *mx = _mm_max_pd(v, *mx);
}

/* The extremes of two joints' same quantity into SSE2 lanes (a's low, b's
 * high), and back. */
static inline void range_pair_get(const eva_range *a, const eva_range *b, __m128d *mn,
                                  __m128d *mx)
{
    *mn = _mm_set_pd(b->min, a->min);
    *mx = _mm_set_pd(b->max, a->max);
}

static inline void range_pair_put(__m128d mn, __m128d mx, eva_range *a, eva_range *b)
{
    _mm_storel_pd(&a->min, mn);
    _mm_storeh_pd(&b->min, mn);
    _mm_storel_pd(&a->max, mx);
    _mm_storeh_pd(&b->max, mx);
}

/* extremes_block for joints i and i + 1 at once (a sample's joints are
 * neighbours in memory): the same selections in the same order for
 * each. */
static void extremes_pair(joint_acc *acc, const eva_result *r, int i, int k0, int k1)
{
    static const double zero[2] = {0.0, 0.0}; /* the suit of a result without one */
    size_t nq = (size_t)r->nq, ix = (size_t)k0 * nq + (size_t)i, n = (size_t)(k1 - k0), k;
    const double *q = r->q + ix, *qd = r->qd + ix, *qdd = r->qdd + ix, *tau = r->tau + ix;
    const double *mu = (r->muscle ? r->muscle : r->tau) + ix;
    const double *su = r->suit ? r->suit + ix : zero;
    size_t ss = r->suit ? nq : 0;
    joint_acc *b = acc + 1;
    __m128d an, ax, vn, vx, cn, cx, tn, tx, sn, sx, mn, mx;
    range_pair_get(&acc->angle, &b->angle, &an, &ax);
    range_pair_get(&acc->velocity, &b->velocity, &vn, &vx);
    range_pair_get(&acc->acceleration, &b->acceleration, &cn, &cx);
    range_pair_get(&acc->torque, &b->torque, &tn, &tx);
    range_pair_get(&acc->suit, &b->suit, &sn, &sx);
    range_pair_get(&acc->muscle, &b->muscle, &mn, &mx);
    for (k = 0; k < n; k++) {
        pair_add(&an, &ax, q + k * nq);
        pair_add(&vn, &vx, qd + k * nq);
        pair_add(&cn, &cx, qdd + k * nq);
        pair_add(&tn, &tx, tau + k * nq);
        pair_add(&sn, &sx, su + k * ss);
        pair_add(&mn, &mx, mu + k * nq);
    }
    range_pair_put(an, ax, &acc->angle, &b->angle);
    range_pair_put(vn, vx, &acc->velocity, &b->velocity);
    range_pair_put(cn, cx, &acc->acceleration, &b->acceleration);
    range_pair_put(tn, tx, &acc->torque, &b->torque);
    range_pair_put(sn, sx, &acc->suit, &b->suit);
    range_pair_put(mn, mx, &acc->muscle, &b->muscle);
}

/* Samples k0..k1-1 of joint i against its angle limits (rad). */
static void angle_block(limit_check *ca, const eva_result *r, int i, int k0, int k1)
{
    limit_check c = *ca;
    size_t nq = (size_t)r->nq, ix = (size_t)k0 * nq + (size_t)i;
    int k;
    for (k = k0; k < k1; k++, ix += nq)
        check_add(&c, r->q[ix], r->t[k]);
    *ca = c;
}

/* Two limit checks (neighbouring joints, both on) in SSE2 lanes while a
 * block is read: limit_check's fields, a lane each. */
typedef struct {
    __m128d lo, hi, tol;       /* the bands and tolerances */
    __m128d margin, worst;     /* least distance inside, largest outside */
    __m128d touched, exceeded; /* all-ones lanes where set */
    double first_s[2];         /* s, first sample past by more than tol */
} check_pair;

static void pair_load(check_pair *c, const limit_check *a, const limit_check *b)
{
    c->lo = _mm_set_pd(b->lim[0], a->lim[0]);
    c->hi = _mm_set_pd(b->lim[1], a->lim[1]);
    c->tol = _mm_set_pd(b->tol, a->tol);
    c->margin = _mm_set_pd(b->margin, a->margin);
    c->worst = _mm_set_pd(b->worst, a->worst);
    c->touched = _mm_castsi128_pd(_mm_set_epi64x(-(long long)b->touched, -(long long)a->touched));
    c->exceeded = _mm_castsi128_pd(_mm_set_epi64x(-(long long)b->exceeded, -(long long)a->exceeded));
    c->first_s[0] = a->first_s;
    c->first_s[1] = b->first_s;
}

static void pair_store(const check_pair *c, limit_check *a, limit_check *b)
{
    int t = _mm_movemask_pd(c->touched), x = _mm_movemask_pd(c->exceeded);
    _mm_storel_pd(&a->margin, c->margin);
    _mm_storeh_pd(&b->margin, c->margin);
    _mm_storel_pd(&a->worst, c->worst);
    _mm_storeh_pd(&b->worst, c->worst);
    a->touched = t & 1;
    b->touched = (t >> 1) & 1;
    a->exceeded = x & 1;
    b->exceeded = (x >> 1) & 1;
    a->first_s = c->first_s[0];
    b->first_s = c->first_s[1];
}

/* check_add in both lanes at time tk: the same numbers, selections and
 * comparisons, written as masks (a NaN lane, which check_add skips,
 * changes nothing: its distances are NaN and its excess 0, and it cannot
 * be past the band). */
static inline void pair_check(check_pair *c, __m128d v, double tk)
{
    __m128d dlo = _mm_sub_pd(v, c->lo), dhi = _mm_sub_pd(c->hi, v);
    __m128d below = _mm_cmplt_pd(v, c->lo), above = _mm_cmpgt_pd(v, c->hi);
    /* excess(): lo - v below, v - hi above, else 0 */
    __m128d e = _mm_or_pd(_mm_and_pd(below, _mm_sub_pd(c->lo, v)),
                          _mm_andnot_pd(below, _mm_and_pd(above, _mm_sub_pd(v, c->hi))));
    /* min_of(dlo, dhi): _mm_min_pd gives dhi where either is NaN; dlo
     * where only dhi is */
    __m128d hnan = _mm_cmpunord_pd(dhi, dhi);
    __m128d inside = _mm_or_pd(_mm_and_pd(hnan, dlo), _mm_andnot_pd(hnan, _mm_min_pd(dlo, dhi)));
    __m128d past = _mm_andnot_pd(c->exceeded,
                                 _mm_and_pd(_mm_cmpgt_pd(e, c->tol), _mm_cmpord_pd(v, v)));
    c->margin = _mm_min_pd(inside, c->margin); /* inside < margin ? inside : margin */
    c->touched = _mm_or_pd(c->touched, _mm_cmple_pd(inside, c->tol));
    c->worst = _mm_max_pd(e, c->worst);        /* e > worst ? e : worst */
    if (_mm_movemask_pd(past)) {               /* rare: the first sample past */
        int m = _mm_movemask_pd(past);
        if (m & 1)
            c->first_s[0] = tk;
        if (m & 2)
            c->first_s[1] = tk;
        c->exceeded = _mm_or_pd(c->exceeded, past);
    }
}

/* angle_block for joints i and i + 1 at once (both have angle limits). */
static void angle_pair(limit_check *a, limit_check *b, const eva_result *r, int i, int k0, int k1)
{
    check_pair c;
    size_t nq = (size_t)r->nq, ix = (size_t)k0 * nq + (size_t)i;
    int k;
    pair_load(&c, a, b);
    for (k = k0; k < k1; k++, ix += nq)
        pair_check(&c, _mm_loadu_pd(r->q + ix), r->t[k]);
    pair_store(&c, a, b);
}

/* A sample's muscle torque mu (N*m) at time tk (s) against its strength
 * band [lo, hi]: the torque check (on from the first band; strength may
 * vary from sample to sample, anderson2007) and the per cent used. */
static inline void band_add(limit_check *ct, eva_range *pct, double mu, double lo, double hi,
                            double tk)
{
    double lim[2] = {lo, hi};
    ct->on = 1;
    ct->lim[0] = lo;
    ct->lim[1] = hi;
    check_add(ct, mu, tk);
    range_add(pct, strength_pct(mu, lim));
}

/* Samples k0..k1-1 of joint i's muscle torque against its strength band;
 * src and tl say where that comes from (band_of). */
static void band_block(joint_acc *acc, band_source src, const double tl[2], const eva_result *r,
                       int i, int k0, int k1)
{
    limit_check c = acc->ct;
    eva_range pct = acc->strength_pct;
    size_t nq = (size_t)r->nq, ix = (size_t)k0 * nq + (size_t)i;
    const double *mu = r->muscle ? r->muscle : r->tau;
    int k;
    if (src == BAND_STORED) {
        for (k = k0; k < k1; k++, ix += nq) {
            double lo = r->strength_lo[ix], hi = r->strength_hi[ix];
            if (!isnan(lo) && !isnan(hi))
                band_add(&c, &pct, mu[ix], lo, hi, r->t[k]);
        }
    } else if (src == BAND_CONST) {
        for (k = k0; k < k1; k++, ix += nq)
            band_add(&c, &pct, mu[ix], tl[0], tl[1], r->t[k]);
    }
    acc->ct = c;
    acc->strength_pct = pct;
}

/* Samples k0..k1-1 of every joint into its extremes and checks; band[i]
 * and tb[i] say where joint i's strength band comes from (band_of).
 * Neighbouring joints two at a time where both take the same path. */
static void joints_block(joint_acc *acc, const band_source *band, const double (*tb)[2],
                         const eva_result *r, uint64_t joints, int k0, int k1)
{
    int i, nq = r->nq < EVA_MAX_BODIES ? r->nq : EVA_MAX_BODIES; /* as summarise clamps */
#define SUM_IN(j) ((j) < nq && (joints >> (j) & 1))
    for (i = 0; i < nq; i++) {
        if (!SUM_IN(i))
            continue;
        if (SUM_IN(i + 1)) {
            extremes_pair(&acc[i], r, i, k0, k1);
            i++;
        } else {
            extremes_block(&acc[i], r, i, k0, k1);
        }
    }
    for (i = 0; i < nq; i++) {
        if (!SUM_IN(i) || !acc[i].ca.on)
            continue;
        if (SUM_IN(i + 1) && acc[i + 1].ca.on) {
            angle_pair(&acc[i].ca, &acc[i + 1].ca, r, i, k0, k1);
            i++;
        } else {
            angle_block(&acc[i].ca, r, i, k0, k1);
        }
    }
    for (i = 0; i < nq; i++)
        if (SUM_IN(i))
            band_block(&acc[i], band[i], tb[i], r, i, k0, k1);
#undef SUM_IN
}

/* The joints in `joints` (bit i: joint i) of the summary's stage 2: their
 * extremes, checks and (with want_load) load measures over samples
 * 0..n-1, block by block. A joint's sums see its samples in order whatever
 * the other joints do, so parts of the joints may run at the same time. */
typedef struct {
    joint_acc *acc;
    effort_acc *ea;
    const band_source *band;
    const double (*tb)[2];   /* N*m per side, the constant bands */
    const eva_result *r;
    uint64_t joints;
    int n, want_load;
} sum_part;

static void *sum_part_run(void *arg)
{
    const sum_part *p = arg;
    int i, k0, k1;
    for (k0 = 0; k0 < p->n; k0 = k1) {
        k1 = p->n - k0 > SUM_BLOCK ? k0 + SUM_BLOCK : p->n;
        joints_block(p->acc, p->band, p->tb, p->r, p->joints, k0, k1);
        for (i = 0; i < EVA_MAX_BODIES && p->want_load; i++)
            if (p->joints >> i & 1)
                load_block(&p->ea[i], p->band[i], p->tb[i], p->r, i, k0, k1);
    }
    return NULL;
}

/* Samples from which a full summary (sum_compute) takes two threads, each
 * with part of the joints, where the process may run on two CPUs: a
 * 1,000,001-sample run spent a quarter of its time summarising. Below, and
 * for sum_compute_limits (a sweep cell's, in its worker: the sweep's jobs
 * already hold the CPUs), one. */
#define SUM_THREADS_MIN 200000

/* The joints of the second part, so that both parts cost about the same:
 * a joint's extremes and checks weigh 1, with a strength band and the load
 * measures (the endurance's power, the fraction's division) 6 in all
 * (callgrind on a fixed run: some 80 and 520 instructions a sample). The
 * heavy joints go one by one, then the light ones two neighbours at a time
 * (so that they keep their SSE2 pairs), each to the lighter part. */
static uint64_t sum_split(const band_source *band, int nq, int want_load)
{
    int load[2] = {0, 0}, i, pass;
    uint64_t second = 0;
    for (pass = 0; pass < 2; pass++)
        for (i = 0; i < nq; i++) {
            int heavy = want_load && band[i] != BAND_NONE, w = 1, to;
            uint64_t bits = (uint64_t)1 << i;
            if (heavy != (pass == 0))
                continue;
            if (heavy) {
                w = 6;
            } else if (i + 1 < nq && !(want_load && band[i + 1] != BAND_NONE)) {
                bits |= bits << 1; /* its light neighbour along */
                w = 2;
                i++;
            }
            to = load[1] < load[0];
            load[to] += w;
            if (to)
                second |= bits;
        }
    return second;
}

/* Stage 2 of the summary: every joint in one part, or in two at once (a
 * second thread) for a long run where the process may use two CPUs. */
static void sum_parts(sum_part *all)
{
    cpu_set_t set;
    pthread_t th;
    sum_part two[2];
    if (all->want_load && all->n >= SUM_THREADS_MIN && (all->joints & (all->joints - 1)) != 0 &&
        sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) >= 2) {
        two[0] = two[1] = *all;
        two[1].joints = sum_split(all->band, 64 - __builtin_clzll(all->joints), all->want_load);
        two[0].joints = all->joints & ~two[1].joints;
        if (pthread_create(&th, NULL, sum_part_run, &two[1]) == 0) {
            sum_part_run(&two[0]);
            pthread_join(th, NULL);
            return;
        }
    }
    sum_part_run(all); /* one CPU, a short run, or no thread to be had */
}

/* A joint's extremes and checks finished over n samples. */
static void joint_finish(eva_joint_summary *js, const joint_acc *a, int n)
{
    js->angle = a->angle;
    js->velocity = a->velocity;
    js->acceleration = a->acceleration;
    js->angle.min *= TXT_RAD2DEG; /* extremes_block: the extreme of the products */
    js->angle.max *= TXT_RAD2DEG;
    js->velocity.min *= TXT_RAD2DEG;
    js->velocity.max *= TXT_RAD2DEG;
    js->acceleration.min *= TXT_RAD2DEG;
    js->acceleration.max *= TXT_RAD2DEG;
    js->torque = a->torque;
    js->suit = a->suit;
    js->muscle = a->muscle;
    js->strength_pct = a->strength_pct;
    range_finish(&js->angle, n);
    range_finish(&js->velocity, n);
    range_finish(&js->acceleration, n);
    range_finish(&js->torque, n);
    check_finish(&a->ca, n, &js->angle_exceeded, &js->angle_at_limit, &js->angle_first_s,
                 &js->angle_worst, &js->angle_margin, &js->angle_margin_pct);
    js->angle_worst *= TXT_RAD2DEG;
    js->angle_margin *= TXT_RAD2DEG;
    check_finish(&a->ct, n, &js->torque_exceeded, &js->torque_at_limit, &js->torque_first_s,
                 &js->torque_worst, &js->torque_margin, &js->torque_margin_pct);
    range_finish(&js->suit, n);
    range_finish(&js->muscle, n);
    if (js->strength_pct.min > js->strength_pct.max)
        range_finish(&js->strength_pct, 0);
}

/* The summary, with the load measures of every joint when want_load. */
static void summarise(const eva_task *t, const eva_result *r, eva_summary *out, int want_load)
{
    joint_acc acc[EVA_MAX_BODIES];
    effort_acc ea[EVA_MAX_BODIES];
    band_source band[EVA_MAX_BODIES];
    double tb[EVA_MAX_BODIES][2];
    int i, nq = r->nq, n;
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
        const eva_task_joint *jc = (t && i < t->nq) ? &t->joint[i] : NULL;
        joint_acc *a = &acc[i];
        /* angles checked in the model's radians, reported in degrees */
        check_init(&a->ca, jc && jc->has_angle_limits, jc ? jc->angle_limits : NULL,
                   t ? t->angle_tol : 0.0);
        check_init(&a->ct, 0, NULL, out->torque_tol); /* on with the first strength band */
        range_reset(&a->angle);
        range_reset(&a->velocity);
        range_reset(&a->acceleration);
        range_reset(&a->torque);
        range_reset(&a->suit);
        range_reset(&a->muscle);
        range_reset(&a->strength_pct);
        band[i] = band_of(t, jc, r, tb[i]);
        if (want_load)
            load_begin(jc, band[i], &ea[i]);
    }
    {
        uint64_t every = nq < 64 ? ((uint64_t)1 << nq) - 1 : ~(uint64_t)0;
        sum_part all = {acc, ea, band, (const double(*)[2])tb, r, every, n, want_load};
        sum_parts(&all);
    }

    /* Stage 3: per joint, the checks' verdicts and the load measures. */
    for (i = 0; i < nq; i++) {
        eva_joint_summary *js = &out->joint[i];
        joint_finish(js, &acc[i], n);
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

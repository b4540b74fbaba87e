/* muscle.c — suit, muscle and strength of every sample (see muscle.h). */
#include "muscle.h"

#include <math.h>
#include <string.h>

#include "crew.h"

int musc_uncalibrated(const eva_task *t)
{
    int i;
    for (i = 0; i < t->nq; i++)
        if (t->joint[i].has_suit && t->joint[i].suit_uncalibrated)
            return 1;
    return 0;
}

void musc_crew(const eva_model *m, double *mass, double *stature, strength_sex *sex)
{
    eva_crew c;
    if (m && m->crew.known)
        c = m->crew;
    else
        crew_default(&c);
    *mass = c.mass;
    *stature = c.stature;
    *sex = c.sex == EVA_SEX_FEMALE ? STRENGTH_FEMALE : STRENGTH_MALE;
}

int musc_strength(const eva_model *m, const eva_task *t, int i, double q, double qd,
                  double *lo, double *hi)
{
    const eva_task_joint *j = &t->joint[i];
    double tl[2];
    *lo = *hi = NAN;
    if (j->strength == EVA_STRENGTH_ANDERSON2007) {
        int a = strength_find(j->name);
        double mass, h;
        strength_sex sex;
        if (a < 0)
            return 0;
        musc_crew(m, &mass, &h, &sex);
        strength_limits((strength_joint)a, sex, mass, h, j->strength_factor, q, qd, lo, hi);
        return 1;
    }
    if (!task_torque_limits_side(t, j, tl)) /* per side, like the torques */
        return 0;
    *lo = j->strength_factor * tl[0];
    *hi = j->strength_factor * tl[1];
    return 1;
}

void musc_suit_side(const eva_task *t, int i, suit_joint *out)
{
    *out = t->joint[i].suit;
    out->stiffness *= t->torque_scale;
    out->hysteresis *= t->torque_scale;
}

void musc_prepare(musc_plan *p, const eva_model *m, const eva_task *t, int nq)
{
    int i;
    p->nq = nq > EVA_MAX_BODIES ? EVA_MAX_BODIES : nq;
    p->nsuited = p->nanderson = 0;
    musc_crew(m, &p->mass, &p->stature, &p->sex);
    for (i = 0; i < p->nq; i++) {
        const eva_task_joint *j = i < t->nq ? &t->joint[i] : NULL;
        /* a joint the task does not have: no suit, no strength data */
        if (j && j->has_suit) {
            musc_suit_side(t, i, &p->suit[i]);
            p->suited[p->nsuited++] = i;
        }
        /* strength by angle and rate (anderson2007) at every sample; a
         * table's band (or none) is the same at every sample: once */
        p->anderson[i] = j && j->strength == EVA_STRENGTH_ANDERSON2007 ? strength_find(j->name) : -1;
        if (p->anderson[i] >= 0)
            p->by_angle[p->nanderson++] = i;
        p->factor[i] = j ? j->strength_factor : 0.0;
        p->lo[i] = p->hi[i] = NAN;
        if (j && j->strength != EVA_STRENGTH_ANDERSON2007)
            musc_strength(m, t, i, 0.0, 0.0, &p->lo[i], &p->hi[i]);
    }
}

void musc_sample(const musc_plan *p, eva_result *r, long k)
{
    size_t base = (size_t)k * (size_t)r->nq;
    const double *q = r->q + base, *qd = r->qd + base, *tau = r->tau + base;
    double *su = r->suit + base, *mu = r->muscle + base;
    double *lo = r->strength_lo + base, *hi = r->strength_hi + base;
    int i, j;
    /* Every joint first as one without a suit and with its constant band
     * (NaN: none): the suit's 0 leaves the torque as it is (tau - 0 is
     * tau, to the bit), */
    for (i = 0; i < p->nq; i++) {
        su[i] = 0.0;
        mu[i] = tau[i];
        lo[i] = p->lo[i];
        hi[i] = p->hi[i];
    }
    /* then the suited joints' suit and muscle, */
    for (j = 0; j < p->nsuited; j++) {
        double st;
        i = p->suited[j];
        st = suit_torque(&p->suit[i], q[i], qd[i]);
        su[i] = st;
        mu[i] = tau[i] - st;
    }
    /* and the strength of the joints whose strength follows angle and rate. */
    for (j = 0; j < p->nanderson; j++) {
        i = p->by_angle[j];
        strength_limits((strength_joint)p->anderson[i], p->sex, p->mass, p->stature,
                        p->factor[i], q[i], qd[i], &lo[i], &hi[i]);
    }
}

void musc_fill(const eva_model *m, const eva_task *t, eva_result *r)
{
    musc_plan p;
    long k;
    musc_prepare(&p, m, t, r->nq);
    for (k = 0; k < r->n; k++)
        musc_sample(&p, r, k);
}

double musc_strength_pct(const eva_result *r, int k, int i)
{
    size_t ix = (size_t)k * (size_t)r->nq + (size_t)i;
    double m = r->muscle[ix];
    double st = m >= 0.0 ? r->strength_hi[ix] : -r->strength_lo[ix];
    if (isnan(st))
        return NAN;
    if (m == 0.0)
        return 0.0;
    if (!(st > 0.0))
        return HUGE_VAL;
    return 100.0 * fabs(m) / st;
}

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

#define MUSC_BLOCK 512 /* samples a block: a long run's arrays are read from memory once */

void musc_fill(const eva_model *m, const eva_task *t, eva_result *r)
{
    suit_joint sj[EVA_MAX_BODIES];
    int has_suit[EVA_MAX_BODIES], varies[EVA_MAX_BODIES];
    double lo[EVA_MAX_BODIES], hi[EVA_MAX_BODIES];
    int i, k, k0, k1, nq = r->nq > EVA_MAX_BODIES ? EVA_MAX_BODIES : r->nq;
    for (i = 0; i < nq; i++) {
        int in_task = i < t->nq;
        has_suit[i] = in_task && t->joint[i].has_suit;
        /* strength by angle and rate (anderson2007) per sample; a table's
         * band (or none) is the same at every sample: once */
        varies[i] = in_task && t->joint[i].strength == EVA_STRENGTH_ANDERSON2007;
        lo[i] = hi[i] = NAN;
        if (has_suit[i])
            musc_suit_side(t, i, &sj[i]);
        if (in_task && !varies[i])
            musc_strength(m, t, i, 0.0, 0.0, &lo[i], &hi[i]);
    }
    for (k0 = 0; k0 < r->n; k0 = k1) {
        k1 = r->n - k0 > MUSC_BLOCK ? k0 + MUSC_BLOCK : r->n;
        for (i = 0; i < nq; i++)
            for (k = k0; k < k1; k++) {
                size_t ix = (size_t)k * (size_t)r->nq + (size_t)i;
                double q = r->q[ix], qd = r->qd[ix];
                double st = has_suit[i] ? suit_torque(&sj[i], q, qd) : 0.0;
                r->suit[ix] = st;
                r->muscle[ix] = r->tau[ix] - st;
                if (varies[i]) {
                    musc_strength(m, t, i, q, qd, &r->strength_lo[ix], &r->strength_hi[ix]);
                } else {
                    r->strength_lo[ix] = lo[i];
                    r->strength_hi[ix] = hi[i];
                }
            }
    }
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

/* muscle.c — suit, muscle and strength of every sample (see muscle.h). */
#include "muscle.h"

#include <math.h>
#include <string.h>

#include "crew.h"

#define DEG (3.14159265358979323846 / 180.0)

musc_suit_source musc_suit_joint(const eva_scenario *s, int i, suit_joint *out)
{
    const eva_joint_cfg *j = &s->joint[i];
    int emu = 0, user = 0;
    memset(out, 0, sizeof *out);
    if (s->suit_model == EVA_SUIT_NONE)
        return MUSC_SUIT_OFF;
    if (s->suit_model == EVA_SUIT_EMU && suit_emu(j->name, s->suit_pressure, out) >= 0)
        emu = 1;
    if (j->has_suit_stiffness)
        out->stiffness = j->suit_stiffness;
    if (j->has_suit_neutral)
        out->neutral = j->suit_neutral * DEG;
    if (j->has_suit_hysteresis)
        out->hysteresis = j->suit_hysteresis;
    user = j->has_suit_stiffness + j->has_suit_neutral + j->has_suit_hysteresis;
    if (emu)
        return user == 3 ? MUSC_SUIT_USER : user ? MUSC_SUIT_MIXED : MUSC_SUIT_EMU;
    return user ? MUSC_SUIT_USER : MUSC_SUIT_OFF;
}

int musc_uncalibrated(const eva_scenario *s)
{
    int i;
    for (i = 0; i < s->njoint; i++) {
        suit_joint sj;
        musc_suit_source src = musc_suit_joint(s, i, &sj);
        if (src == MUSC_SUIT_EMU || src == MUSC_SUIT_MIXED)
            return 1;
    }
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

static double factor_of(const eva_joint_cfg *j)
{
    return j->has_strength_factor ? j->strength_factor : 1.0;
}

int musc_strength(const eva_model *m, const eva_scenario *s, int i, double q, double qd,
                  double *lo, double *hi)
{
    const eva_joint_cfg *j = &s->joint[i];
    *lo = *hi = NAN;
    if (j->strength == EVA_STRENGTH_ANDERSON2007) {
        int a = strength_find(j->name);
        double mass, h;
        strength_sex sex;
        if (a < 0)
            return 0;
        musc_crew(m, &mass, &h, &sex);
        strength_limits((strength_joint)a, sex, mass, h, factor_of(j), q, qd, lo, hi);
        return 1;
    }
    if (!j->has_torque_limits)
        return 0;
    *lo = factor_of(j) * j->torque_limits[0];
    *hi = factor_of(j) * j->torque_limits[1];
    return 1;
}

void musc_fill(const eva_model *m, const eva_scenario *s, eva_result *r)
{
    int i, k, nq = r->nq;
    for (i = 0; i < nq; i++) {
        suit_joint sj;
        int has_suit = i < s->njoint && musc_suit_joint(s, i, &sj) != MUSC_SUIT_OFF;
        for (k = 0; k < r->n; k++) {
            size_t ix = (size_t)k * (size_t)nq + (size_t)i;
            double q = r->q[ix], qd = r->qd[ix];
            double st = has_suit ? suit_torque(&sj, q, qd) : 0.0;
            r->suit[ix] = st;
            r->muscle[ix] = r->tau[ix] - st;
            if (i < s->njoint)
                musc_strength(m, s, i, q, qd, &r->strength_lo[ix], &r->strength_hi[ix]);
            else
                r->strength_lo[ix] = r->strength_hi[ix] = NAN;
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

int musc_check(const eva_scenario *s, eva_diag *d)
{
    int i;
    for (i = 0; i < s->njoint; i++) {
        const eva_joint_cfg *j = &s->joint[i];
        if (j->strength == EVA_STRENGTH_ANDERSON2007 && strength_find(j->name) < 0)
            return eva_diag_set(d, s->path, j->line, 0,
                                "joint.%s.strength = anderson2007: Anderson et al. 2007 has "
                                "data for the joints named hip, knee and ankle only (use "
                                "strength = table with torque_limits)",
                                j->name);
    }
    return 0;
}

static void warn(FILE *out, const eva_scenario *s, const eva_joint_cfg *j, const char *what)
{
    fprintf(out, "evadyn: warning: ");
    if (s->path[0])
        fprintf(out, "%s:%d: ", s->path, j->line);
    fprintf(out, "joint.%s: %s\n", j->name, what);
}

int musc_warnings(const eva_scenario *s, FILE *out)
{
    int i, n = 0;
    for (i = 0; i < s->njoint; i++) {
        const eva_joint_cfg *j = &s->joint[i];
        if (j->implicit)
            continue;
        if (j->mode != EVA_MODE_COMPLIANT && (j->stiffness != 0.0 || j->damping != 0.0)) {
            warn(out, s, j, j->mode == EVA_MODE_DRIVEN
                                ? "stiffness and damping are ignored: the joint is driven "
                                  "(they act on compliant joints; the suit's own stiffness "
                                  "is suit_stiffness)"
                                : "stiffness and damping are ignored: the joint is fixed "
                                  "(they act on compliant joints; the suit's own stiffness "
                                  "is suit_stiffness)");
            n++;
        }
        if (s->suit_model == EVA_SUIT_NONE &&
            (j->has_suit_stiffness || j->has_suit_neutral || j->has_suit_hysteresis)) {
            warn(out, s, j, "suit_stiffness, suit_neutral and suit_hysteresis are ignored: "
                            "suit.model = none (set it to custom or emu)");
            n++;
        }
    }
    return n;
}

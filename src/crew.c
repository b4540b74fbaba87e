/* crew.c — the planar astronaut from stature, mass and sex (de Leva 1996),
 * and the payload welded to the endpoint. The construction is
 * reference/astronaut-derivation.md's, step for step. */
#include "crew.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* One de Leva segment as tabulated: joint-centre length at the reference
 * subject, mass share, c.m. from de Leva's proximal end, radius of gyration
 * about the mediolateral axis (the "transverse" column, the one the
 * derivation uses for the male table). */
typedef struct {
    double length_mm; /* mm at the reference stature */
    double mass_pct;  /* % of body mass, one side */
    double com_pct;   /* % of length from de Leva's proximal end */
    double rgyr_pct;  /* % of length */
} deleva_row;

typedef struct {
    double stature;        /* m, de Leva's reference subject */
    deleva_row shank;      /* knee - ankle joint centres (proximal: knee) */
    deleva_row thigh;      /* hip - knee (proximal: hip) */
    deleva_row trunk;      /* mid-shoulder - mid-hip joint centres (proximal: mid-shoulder) */
    deleva_row head;       /* vertex - C7 (c.m. % unused: placed by HEAD_ABOVE_SHOULDER) */
    deleva_row upperarm;   /* shoulder - elbow (proximal: shoulder) */
    deleva_row forearm;    /* elbow - wrist (proximal: elbow) */
    deleva_row hand;       /* wrist - MET3 (proximal: wrist) */
} deleva_table;

/* de Leva 1996 (J Biomech 29:1223), Table 4, male, the joint-centre rows
 * (the alternative definitions in its lower half for trunk and shank):
 * every number as reference/astronaut-derivation.md gives it. */
static const deleva_table deleva_male = {
    1.741,                             /* de Leva 1996: male reference stature 174.1 cm */
    {440.3, 4.33, 43.95, 24.6},        /* shank KJC-AJC, de Leva 1996 Table 4 */
    {422.2, 14.16, 40.95, 32.9},       /* thigh HJC-KJC, de Leva 1996 Table 4 */
    {515.5, 43.46, 43.10, 35.8},       /* trunk MIDS-MIDH, de Leva 1996 Table 4 */
    {242.9, 6.94, 50.02, 31.5},        /* head VERT-C7, de Leva 1996 Table 4 */
    {281.7, 2.71, 57.72, 26.9},        /* upper arm SJC-EJC, de Leva 1996 Table 4 */
    {268.9, 1.62, 45.74, 26.5},        /* forearm EJC-WJC, de Leva 1996 Table 4 */
    {86.2, 0.61, 79.00, 51.3},         /* hand WJC-MET3, de Leva 1996 Table 4 */
};

/* de Leva 1996 (J Biomech 29:1223), Table 4, female, the same joint-centre
 * rows, as transcribed in Gurchiek's deleva.m (2018; its male column of
 * these rows agrees digit for digit with the derivation's male table, and
 * its female upper arm, forearm, hand and thigh with literature.md).
 * Shank and trunk are the joint-centre alternatives (KJC-AJC, MIDS-MIDH),
 * not the KJC-LMAL and SUPR-MIDH rows literature.md lists. */
static const deleva_table deleva_female = {
    1.735,                             /* de Leva 1996: female reference stature 173.5 cm */
    {438.6, 4.81, 43.52, 26.3},        /* shank KJC-AJC, de Leva 1996 Table 4 */
    {368.5, 14.78, 36.12, 36.4},       /* thigh HJC-KJC, de Leva 1996 Table 4 */
    {497.9, 42.57, 37.82, 36.1},       /* trunk MIDS-MIDH, de Leva 1996 Table 4 */
    {243.7, 6.68, 48.41, 29.5},        /* head VERT-C7, de Leva 1996 Table 4 */
    {275.1, 2.55, 57.54, 26.0},        /* upper arm SJC-EJC, de Leva 1996 Table 4 */
    {264.3, 1.38, 45.59, 25.7},        /* forearm EJC-WJC, de Leva 1996 Table 4 */
    {78.0, 0.56, 74.74, 45.4},         /* hand WJC-MET3, de Leva 1996 Table 4 */
};

/* Head and neck c.m. above the mid-shoulder joint centre, at 1.78 m
 * stature, scaled with stature: an evadyn assumption of the derivation
 * (astronaut-derivation.md), used for both sexes. */
#define HEAD_ABOVE_SHOULDER 0.17 /* m at 1.78 m */
#define HEAD_REF_STATURE 1.78    /* m */

/* The study's payload as astronaut.sd holds it (astronaut-derivation.md:
 * the mass from the study, izz and grip evadyn assumptions). */
#define SPARTAN_MASS 1201.0 /* kg, STS-63 study */
#define SPARTAN_IZZ 290.0   /* kg*m^2, evadyn assumption */
#define SPARTAN_GRIP 0.65   /* m beyond the hand c.m., evadyn assumption */

void crew_default(eva_crew *c)
{
    c->known = 1;
    c->stature = 1.78; /* m, astronaut-derivation.md */
    c->mass = 80.0;    /* kg, astronaut-derivation.md */
    c->sex = EVA_SEX_MALE;
}

void crew_default_payload(crew_payload *p)
{
    memset(p, 0, sizeof *p);
    p->mass = SPARTAN_MASS;
    p->izz = SPARTAN_IZZ;
    p->grip[0] = SPARTAN_GRIP;
    p->grip[1] = 0.0;
}

const char *crew_sex_name(eva_sex s)
{
    return s == EVA_SEX_FEMALE ? "female" : "male";
}

int crew_sex_parse(const char *word, eva_sex *out)
{
    static const char *const names[2] = {"male", "female"};
    int k;
    for (k = 0; k < 2; k++) {
        const char *a = word, *b = names[k];
        while (*a && *b && (*a | 0x20) == *b) {
            a++;
            b++;
        }
        if (!*a && !*b) {
            *out = k == 0 ? EVA_SEX_MALE : EVA_SEX_FEMALE;
            return 0;
        }
    }
    return -1;
}

int crew_check(const eva_crew *c, char *warn, size_t n, eva_diag *d)
{
    if (n)
        warn[0] = '\0';
    if (!(c->stature > CREW_STATURE_MIN && c->stature < CREW_STATURE_MAX))
        return eva_diag_set(d, NULL, 0, 0,
                            "stature %g m: expected a human stature in metres, more than %g "
                            "and less than %g", c->stature, CREW_STATURE_MIN, CREW_STATURE_MAX);
    if (!(c->mass > CREW_MASS_MIN && c->mass < CREW_MASS_MAX))
        return eva_diag_set(d, NULL, 0, 0,
                            "mass %g kg: expected a human body mass in kg, more than %g and "
                            "less than %g", c->mass, CREW_MASS_MIN, CREW_MASS_MAX);
    if (c->sex != EVA_SEX_MALE && c->sex != EVA_SEX_FEMALE)
        return eva_diag_set(d, NULL, 0, 0, "sex: expected male or female");
    if (c->stature < CREW_STATURE_NASA_MIN || c->stature > CREW_STATURE_NASA_MAX) {
        if (n)
            snprintf(warn, n,
                     "crew stature %g m is outside NASA's crew range %g-%g m "
                     "(NASA-STD-3001 / HIDH): de Leva's proportions are extrapolated",
                     c->stature, CREW_STATURE_NASA_MIN, CREW_STATURE_NASA_MAX);
        return 1;
    }
    return 0;
}

/* Length, mass (both sides when `sides` = 2) and central inertia of one
 * row scaled to the crew member: L = mm/1000 * H/H_ref, m = pct/100 * M,
 * I = m (r L)^2 (astronaut-derivation.md). */
static void scale_row(const deleva_row *r, double s, double M, int sides, crew_segment *out)
{
    double L = r->length_mm / 1000.0 * s;
    double m = r->mass_pct / 100.0 * M;
    double k = r->rgyr_pct / 100.0 * L;
    out->length = L;
    out->mass = m * sides;
    out->izz = m * k * k * sides;
}

void crew_segments(const eva_crew *c, crew_segment seg[CREW_NSEG])
{
    static const char *const names[CREW_NSEG][2] = {
        {"shank", "ankle"},   {"thigh", "knee"},    {"trunk", "hip"},
        {"upperarm", "shoulder"}, {"forearm", "elbow"}, {"hand", "wrist"},
    };
    const deleva_table *t = c->sex == EVA_SEX_FEMALE ? &deleva_female : &deleva_male;
    double s = c->stature / t->stature, M = c->mass;
    crew_segment head;
    double trunk_com, head_com, mt;
    int k;
    assert(crew_check(c, NULL, 0, NULL) >= 0);

    /* Legs run ankle -> hip, against de Leva's proximal-distal sense: the
     * c.m. from the inboard joint is (1 - com%) of the length. */
    scale_row(&t->shank, s, M, 2, &seg[CREW_SHANK]);
    seg[CREW_SHANK].com = (1.0 - t->shank.com_pct / 100.0) * seg[CREW_SHANK].length;
    scale_row(&t->thigh, s, M, 2, &seg[CREW_THIGH]);
    seg[CREW_THIGH].com = (1.0 - t->thigh.com_pct / 100.0) * seg[CREW_THIGH].length;

    /* Trunk from the hip, carrying head and neck: masses add, the c.m. is
     * their mass-weighted mean on the trunk axis, the inertia each part's
     * own plus m d^2 to the common c.m. */
    scale_row(&t->trunk, s, M, 1, &seg[CREW_TRUNK]);
    scale_row(&t->head, s, M, 1, &head);
    trunk_com = (1.0 - t->trunk.com_pct / 100.0) * seg[CREW_TRUNK].length;
    head_com = seg[CREW_TRUNK].length + HEAD_ABOVE_SHOULDER * (c->stature / HEAD_REF_STATURE);
    mt = seg[CREW_TRUNK].mass + head.mass;
    seg[CREW_TRUNK].com = (seg[CREW_TRUNK].mass * trunk_com + head.mass * head_com) / mt;
    seg[CREW_TRUNK].izz =
        seg[CREW_TRUNK].izz +
        seg[CREW_TRUNK].mass * (trunk_com - seg[CREW_TRUNK].com) * (trunk_com - seg[CREW_TRUNK].com) +
        head.izz + head.mass * (head_com - seg[CREW_TRUNK].com) * (head_com - seg[CREW_TRUNK].com);
    seg[CREW_TRUNK].mass = mt;

    /* Arms from the shoulder down, in de Leva's own sense. */
    scale_row(&t->upperarm, s, M, 2, &seg[CREW_UPPERARM]);
    seg[CREW_UPPERARM].com = t->upperarm.com_pct / 100.0 * seg[CREW_UPPERARM].length;
    scale_row(&t->forearm, s, M, 2, &seg[CREW_FOREARM]);
    seg[CREW_FOREARM].com = t->forearm.com_pct / 100.0 * seg[CREW_FOREARM].length;
    scale_row(&t->hand, s, M, 2, &seg[CREW_HAND]);
    seg[CREW_HAND].com = t->hand.com_pct / 100.0 * seg[CREW_HAND].length;

    for (k = 0; k < CREW_NSEG; k++) {
        seg[k].name = names[k][0];
        seg[k].joint = names[k][1];
    }
}

/* 6 significant digits, as the derivation wrote the file. */
static double round6(double x)
{
    char buf[40];
    snprintf(buf, sizeof buf, "%.6g", x);
    return strtod(buf, NULL);
}

int crew_head(const eva_model *m, double centre[2], double *radius)
{
    double H = m->crew.known ? m->crew.stature : HEAD_REF_STATURE, u[2], len;
    int trunk = eva_model_find_body(m, "trunk"), k, sh = -1;
    if (trunk < 0)
        return -1;
    for (k = trunk + 1; k < m->nbody && sh < 0; k++)
        if (m->body[k].parent == trunk && m->body[k].joint == EVA_JOINT_PIN)
            sh = k;
    if (sh < 0)
        return -1;
    /* hip at btj, shoulder at the child's itj, both from the trunk c.m. */
    u[0] = m->body[sh].itj[0] - m->body[trunk].btj[0];
    u[1] = m->body[sh].itj[1] - m->body[trunk].btj[1];
    len = sqrt(u[0] * u[0] + u[1] * u[1]);
    if (!(len > 0))
        return -1;
    centre[0] = m->body[sh].itj[0] + u[0] / len * HEAD_ABOVE_SHOULDER * H / HEAD_REF_STATURE;
    centre[1] = m->body[sh].itj[1] + u[1] / len * HEAD_ABOVE_SHOULDER * H / HEAD_REF_STATURE;
    *radius = 0.1 * H / HEAD_REF_STATURE;
    return trunk;
}

int crew_payload_body(const eva_model *m, int endpoint)
{
    int k;
    for (k = 0; k < m->nbody; k++)
        if (m->body[k].parent == endpoint && endpoint >= 0 && m->body[k].joint == EVA_JOINT_WELD)
            return k;
    return -1;
}

int crew_payload_of(const eva_model *m, int endpoint, crew_payload *p)
{
    int k = endpoint >= 0 ? crew_payload_body(m, endpoint) : -1;
    memset(p, 0, sizeof *p);
    p->size[0] = m->payload_size[0];
    p->size[1] = m->payload_size[1];
    if (k < 0)
        return -1;
    /* payload c.m. - endpoint c.m. = itj - btj = (sideways, -distal) */
    p->mass = m->body[k].mass;
    p->izz = m->body[k].izz;
    p->grip[0] = m->body[k].btj[1] - m->body[k].itj[1];
    p->grip[1] = m->body[k].itj[0] - m->body[k].btj[0];
    return k;
}

int crew_apply_payload(eva_model *m, int endpoint, const crew_payload *p, eva_diag *d)
{
    /* grip (distal, sideways) in the endpoint frame -> the weld point at
     * the endpoint's c.m., the payload c.m. at (sideways, -distal) from it.
     * 0.0 - x keeps a zero offset +0 (an exact copy of the .sd values). */
    double btj[2], itj[2] = {0.0, 0.0};
    int k;
    assert(endpoint >= 0 && endpoint < m->nbody);
    if (!(p->mass >= 0.0 && isfinite(p->mass)) || !(p->izz >= 0.0 && isfinite(p->izz)) ||
        !isfinite(p->grip[0]) || !isfinite(p->grip[1]))
        return eva_diag_set(d, NULL, 0, 0,
                            "payload: expected mass >= 0 kg, izz >= 0 kg*m^2 and a finite grip");
    btj[0] = 0.0 - p->grip[1];
    btj[1] = p->grip[0];
    k = crew_payload_body(m, endpoint);
    if (k < 0) {
        k = eva_model_add_body(m, "payload", endpoint, EVA_JOINT_WELD, p->mass, p->izz, btj, itj,
                               d);
        if (k < 0)
            return -1;
    } else {
        eva_body *b = &m->body[k];
        b->mass = p->mass;
        b->izz = p->izz;
        b->btj[0] = btj[0];
        b->btj[1] = btj[1];
        b->itj[0] = itj[0];
        b->itj[1] = itj[1];
    }
    if (p->size[0] > 0 && p->size[1] > 0) {
        m->payload_size[0] = p->size[0];
        m->payload_size[1] = p->size[1];
    }
    return eva_model_finish(m, d);
}

int crew_build(const eva_crew *c, const crew_payload *p, eva_model *m, eva_diag *d)
{
    crew_segment seg[CREW_NSEG];
    int k, parent = -1;
    if (crew_check(c, NULL, 0, d) < 0)
        return -1;
    crew_segments(c, seg);
    eva_model_init(m);
    /* Chain ankle -> hand, all pins, reference configuration upright with
     * the arms hanging: legs and trunk along +y, arms along -y. The joint
     * to the next segment sits at the segment's far end. */
    for (k = 0; k < CREW_NSEG; k++) {
        int up = k <= CREW_TRUNK;           /* segment points along +y */
        double btj[2] = {0.0, 0.0}, itj[2] = {0.0, 0.0};
        btj[1] = round6(up ? -seg[k].com : seg[k].com);
        if (k > 0) {
            /* inboard c.m. -> this joint: the rest of the inboard segment */
            const crew_segment *in = &seg[k - 1];
            int in_up = k - 1 <= CREW_TRUNK;
            double rest = in->length - in->com;
            itj[1] = round6(in_up ? rest : -rest);
        }
        parent = eva_model_add_body(m, seg[k].name, parent, EVA_JOINT_PIN, round6(seg[k].mass),
                                    round6(seg[k].izz), btj, itj, d);
        if (parent < 0)
            return -1;
    }
    m->crew = *c;
    m->crew.known = 1;
    return crew_apply_payload(m, parent, p, d);
}

/* strength.c — Anderson, Madigan & Nussbaum 2007 joint strength
 * (J Biomech 40:3105, Table 3; conventions in strength.h).
 *
 * Coefficients: Table 3, young adults (18-25), means; as transcribed in
 * RBDL's addons/muscle/Millard2016TorqueMuscle.cc (Anderson2007Table3Mean)
 * and in shared/reference/literature.md, which agree. Check values the
 * paper's numbers give for a 75 kg, 1.75 m man at the peak angle and zero
 * rate: hip extension 207 N*m, knee extension 210, ankle plantarflexion
 * 122, dorsiflexion 42.5 (test_strength holds the code to them).
 */
#include "strength.h"

#include <math.h>
#include <string.h>

/* [joint][sex][dir], dir 0 = positive evadyn torque, 1 = negative.
 * Columns c1, c2, c3, c4, c5, c6 (Anderson et al. 2007, Table 3). */
static const strength_coef table3[STRENGTH_NJOINT][2][2] = {
    [STRENGTH_HIP] = {
        /* male: hip extension, hip flexion */
        {{.161, .958, .932, 1.578, 3.19, .242}, {.113, .738, -.214, 2.095, 4.267, .218}},
        /* female */
        {{.181, .697, 1.242, 1.567, 3.164, .164}, {.127, .65, -.35, 2.136, 4.349, .156}},
    },
    [STRENGTH_KNEE] = {
        /* male: knee flexion, knee extension */
        {{.087, .869, .522, 2.008, 5.233, .304}, {.163, 1.258, 1.133, 1.517, 3.952, .095}},
        /* female */
        {{.080, .873, .635, 1.698, 4.412, .175}, {.159, 1.187, 1.274, 1.393, 3.623, .173}},
    },
    [STRENGTH_ANKLE] = {
        /* male: plantarflexion, dorsiflexion */
        {{.095, 1.391, .408, .987, 3.558, .295}, {.033, 1.51, -.187, .699, 1.94, .828}},
        /* female */
        {{.104, 1.399, .424, .862, 3.109, .189}, {.027, 1.079, -.302, .864, 2.399, .771}},
    },
};

/* theta_Anderson = sign * q_evadyn (strength.h). */
static const double angle_sign[STRENGTH_NJOINT] = {
    [STRENGTH_HIP] = -1.0, [STRENGTH_KNEE] = 1.0, [STRENGTH_ANKLE] = -1.0,
};

int strength_find(const char *joint)
{
    if (strcmp(joint, "hip") == 0)
        return STRENGTH_HIP;
    if (strcmp(joint, "knee") == 0)
        return STRENGTH_KNEE;
    if (strcmp(joint, "ankle") == 0)
        return STRENGTH_ANKLE;
    return -1;
}

const strength_coef *strength_anderson_coef(strength_joint j, strength_sex sex, int dir)
{
    return &table3[j][sex][dir ? 1 : 0];
}

double strength_anderson_angle(strength_joint j, double q)
{
    return angle_sign[j] * q;
}

double strength_velocity_factor(const strength_coef *c, double omega)
{
    double num, den, f;
    if (omega <= 0.0)
        return 1.0;
    num = 2.0 * c->c4 * c->c5 + omega * (c->c5 - 3.0 * c->c4);
    den = 2.0 * c->c4 * c->c5 + omega * (2.0 * c->c5 - 4.0 * c->c4);
    if (num <= 0.0 || den <= 0.0)
        return 0.0; /* past the fitted maximum rate */
    f = num / den;
    return f < 0.0 ? 0.0 : f > 1.0 ? 1.0 : f;
}

double strength_anderson_torque(const strength_coef *c, double mass, double stature,
                                double theta, double omega)
{
    double shape = cos(c->c2 * (theta - c->c3));
    if (shape < 0.0)
        shape = 0.0; /* outside the active range: no strength */
    return c->c1 * mass * STRENGTH_G * stature * shape * strength_velocity_factor(c, omega);
}

void strength_limits(strength_joint j, strength_sex sex, double mass, double stature,
                     double factor, double q, double qd, double *tmin, double *tmax)
{
    double th = strength_anderson_angle(j, q);
    /* concentric for positive torque when qd > 0, for negative when qd < 0 */
    *tmax = factor * strength_anderson_torque(&table3[j][sex][0], mass, stature, th, qd);
    *tmin = -factor * strength_anderson_torque(&table3[j][sex][1], mass, stature, th, -qd);
}

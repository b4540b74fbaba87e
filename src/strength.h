/* strength.h — joint strength that depends on posture and speed: Anderson,
 * Madigan & Nussbaum 2007 (J Biomech 40:3105), hip, knee and ankle
 * (SPEC §11). Pure maths: nothing of scenarios.
 *
 * Their model, per joint and direction (Table 3, young adults 18-25):
 *   T = c1*m*g*h * cos(c2*(theta - c3)) * f(omega)
 * m body mass, h stature, theta in their convention, f the concentric
 * velocity factor through (0, 1), (c4, 0.75), (c5, 0.5):
 *   f(omega) = (2*c4*c5 + omega*(c5 - 3*c4)) / (2*c4*c5 + omega*(2*c5 - 4*c4)).
 *
 * Angle convention (theirs): 0 at anatomical neutral, hip flexion, knee
 * flexion and ankle dorsiflexion positive. Each c3 agrees with it: knee
 * extensors peak at 65 deg of knee flexion (c3 1.133), hip extensors at
 * 53 deg of hip flexion (0.932), plantarflexors in dorsiflexion (0.408),
 * dorsiflexors in plantarflexion (-0.187). evadyn's (SPEC §2): knee flexion
 * and plantarflexion positive, hip flexion negative. So
 *   theta_hip = -q_hip,  theta_knee = q_knee,  theta_ankle = -q_ankle,
 * and a positive evadyn torque is hip extension, knee flexion and ankle
 * plantarflexion (strength_max), a negative one hip flexion, knee
 * extension and ankle dorsiflexion (strength_min).
 *
 * Velocity: omega > 0 is concentric in the torque's direction (the muscle
 * shortens: muscle torque and joint rate of one sign). Eccentric rates use
 * the isometric value (f = 1): eccentric strength is at least isometric, so
 * this errs towards reporting less strength; their eccentric term (c6) is
 * not used.
 */
#ifndef EVA_STRENGTH_H
#define EVA_STRENGTH_H

#define STRENGTH_G 9.81     /* m/s^2, g in c1*m*g*h (Anderson 2007) */

typedef enum { STRENGTH_MALE = 0, STRENGTH_FEMALE = 1 } strength_sex;

typedef enum {
    STRENGTH_HIP = 0,
    STRENGTH_KNEE = 1,
    STRENGTH_ANKLE = 2,
    STRENGTH_NJOINT = 3
} strength_joint;

/* One direction of one joint (Table 3 row): c2 1/rad, c3 rad, c4 and c5
 * rad/s, c1 dimensionless. */
typedef struct {
    double c1;  /* peak isometric torque / (m*g*h) */
    double c2;  /* 1/rad, pi / width of the active angle range */
    double c3;  /* rad, angle of peak torque (their convention) */
    double c4;  /* rad/s, concentric rate at 75 % of isometric */
    double c5;  /* rad/s, concentric rate at 50 % */
    double c6;  /* eccentric coefficient (tabulated, unused) */
} strength_coef;

/* Joint by evadyn name ("hip", "knee", "ankle"), -1 if Anderson has none. */
int strength_find(const char *joint);

/* Table 3 coefficients. dir 0: the direction of positive evadyn torque
 * (hip extension, knee flexion, ankle plantarflexion); dir 1: negative
 * (hip flexion, knee extension, ankle dorsiflexion). */
const strength_coef *strength_anderson_coef(strength_joint j, strength_sex sex, int dir);

/* Their angle from evadyn's, rad. */
double strength_anderson_angle(strength_joint j, double q);

/* Concentric velocity factor f(omega) in [0, 1]; 1 for omega <= 0. */
double strength_velocity_factor(const strength_coef *c, double omega);

/* Strength of one direction, N*m: c1*m*g*h * max(0, cos(c2*(theta - c3)))
 * * f(omega), theta in their convention, omega concentric-positive. */
double strength_anderson_torque(const strength_coef *c, double mass, double stature,
                                double theta, double omega);

/* Strength in both directions at evadyn angle q (rad) and rate qd (rad/s),
 * times `factor` (suit or glove reduction), N*m of one leg: *tmax >= 0 for
 * positive torque, *tmin <= 0 for negative. */
void strength_limits(strength_joint j, strength_sex sex, double mass, double stature,
                     double factor, double q, double qd, double *tmin, double *tmax);

#endif

/* suit.h — the pressurised suit's torque on a joint (SPEC §11).
 *
 * Pure maths: knows joint names and numbers, nothing of scenarios.
 *
 *   suit(q, qdot) = -stiffness*(q - neutral) - hysteresis*tanh(qdot/omega0)
 *
 * with omega0 = SUIT_OMEGA0. The spring part is conservative (energy stored
 * about the suit's neutral posture); the tanh part is a smoothed Coulomb
 * term standing for the suit's hysteresis: it always opposes motion and
 * dissipates hysteresis*tanh(qdot/omega0)*qdot >= 0 per second.
 *
 * `emu` values (suit_emu): measured EMU torque-angle tables (Schmidt 2001,
 * Frazer 2003, Matty 2010) were not available to evadyn, so every EMU
 * joint is a placeholder bounded by the torque of bending a pressurised
 * unconvoluted cylinder, p*pi*D^3/8 (Newman 1997; Harris 2001), with the
 * diameters stated in suit.c, and is marked uncalibrated (SUIT_UNCALIBRATED_NOTE)
 * wherever it is shown.
 */
#ifndef EVA_SUIT_H
#define EVA_SUIT_H

#include <math.h>

#define SUIT_OMEGA0 0.05          /* rad/s, rate scale of the hysteresis tanh */
#define SUIT_EMU_PRESSURE 29.6    /* kPa, EMU operating pressure (4.3 psi) */

/* The words every output prints beside values that came from suit_emu. */
#define SUIT_UNCALIBRATED_NOTE                                                          \
    "emu suit values are uncalibrated placeholders: bounded by the pressurised-"      \
    "cylinder torque p*pi*D^3/8 with assumed diameters, not measured EMU data"

typedef struct {
    double stiffness;   /* N*m/rad per side, about neutral */
    double neutral;     /* rad, angle at which the suit holds the joint by itself */
    double hysteresis;  /* N*m per side, tau_h of the tanh term */
} suit_joint;

/* The spring part alone, -stiffness*(q - neutral), N*m. */
static inline double suit_spring_torque(const suit_joint *j, double q)
{
    return -j->stiffness * (q - j->neutral);
}

/* The hysteresis part alone, -hysteresis*tanh(qd/omega0), N*m. No
 * hysteresis (no suit, or none on this joint): the zero without the tanh
 * and the division, with the same sign (qd / omega0 has qd's sign, and
 * tanh keeps it, +-1 where the quotient overflows; an infinite qd takes
 * the formula: 0 * inf would be NaN). */
static inline double suit_hysteresis_torque(const suit_joint *j, double qd)
{
    if (j->hysteresis == 0.0 && isfinite(qd))
        return -j->hysteresis * qd;
    return -j->hysteresis * tanh(qd / SUIT_OMEGA0);
}

/* Suit torque on the joint, N*m per side (same sign convention as joint
 * torques: positive drives q positive). Inline: every right-hand side of
 * a compliant run takes it for each leg joint, and a call there makes the
 * compiler reload everything around it. */
static inline double suit_torque(const suit_joint *j, double q, double qd)
{
    return suit_spring_torque(j, q) + suit_hysteresis_torque(j, qd);
}

/* Bending torque of a pressurised unconvoluted cylinder, N*m:
 * pressure_kpa (kPa) * 1000 * pi * diameter^3 / 8 (diameter in m). */
double suit_cylinder_torque(double pressure_kpa, double diameter);

/* One joint of the EMU placeholder table (see suit.c for the sources). */
typedef struct {
    const char *joint;     /* evadyn joint name (wrist, elbow, ...) */
    double diameter;       /* m, assumed diameter of the suit's soft goods there */
    double neutral;        /* deg, assumed neutral angle (evadyn's convention) */
    double reach;          /* deg, largest distance from neutral to an end of the
                            * joint's default mobility range (SPEC §3) */
    double hysteresis_frac;/* share of the cylinder bound taken by the tanh term */
    int calibrated;        /* 1 when from measured suit data (none so far) */
    const char *source;    /* short citation printed with the values */
} suit_emu_row;

/* EMU row for a joint name, NULL when the table has none. */
const suit_emu_row *suit_emu_find(const char *joint);

/* Fill `out` with EMU values for a joint at pressure_kpa: the spring and
 * hysteresis together reach the cylinder bound at the end of the mobility
 * range, spring k = (1 - frac) * bound / reach, tau_h = frac * bound.
 * Returns 1 when calibrated, 0 uncalibrated, -1 when the joint has no row
 * (out zeroed: no suit torque). */
int suit_emu(const char *joint, double pressure_kpa, suit_joint *out);

/* Power the suit's hysteresis takes out of the joint, W per side:
 * -suit_hysteresis_torque*qd = hysteresis*tanh(qd/omega0)*qd >= 0. */
double suit_dissipation(const suit_joint *j, double qd);

#endif

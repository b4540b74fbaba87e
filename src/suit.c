/* suit.c — the pressurised suit's torque on a joint (SPEC §11).
 *
 * The EMU table below is evadyn's placeholder, not measured data. The
 * measured EMU/Orlan torque-angle data (Schmidt 2001, MIT PhD "Modeling
 * space suit mobility"; Schmidt, Newman & Hodgson, SAE 2001-01-2162;
 * Frazer 2003; Matty 2010, NTRS 20100017776) could not be obtained here, so
 * each joint is bounded by the bending torque of a pressurised unconvoluted
 * cylinder, p*pi*D^3/8, independent of angle (Newman 1997; Harris 2001).
 * Real convoluted joints sit below that bound; an MIT study of the EMU elbow
 * at 29.6 kPa measured up to about 20 N*m over 25-105 deg (as summarised in
 * shared/reference/literature.md), above the 15.5 N*m this table's elbow
 * reaches, so the bound is not conservative everywhere either.
 *
 * How a row becomes suit values: the spring and the hysteresis together
 * reach the bound at the end of the joint's default mobility range that lies
 * farthest from neutral, a quarter of it hysteresis (assumed):
 *   tau_h = frac*B,  k = (1 - frac)*B / reach.
 */
#include "suit.h"

#include <math.h>
#include <string.h>

#define SUIT_PI 3.14159265358979323846

/* Diameters: wrist 0.07, ankle 0.10, elbow 0.11, shoulder 0.15, knee 0.16 m
 * are the assumed diameters of literature.md's cylinder bounds (4.0, 11.6,
 * 15.5, 39, 48 N*m at 29.6 kPa); hip 0.18 m is evadyn's own assumption (the
 * thigh opening of the lower torso). Neutral angles: hip, knee and ankle at
 * the study's weightless neutral posture (-53.5, 48, 21 deg); elbow 90 deg
 * (SPEC §11 example); wrist 0; shoulder 40 deg assumed. Reach: from neutral
 * to the farther end of the SPEC §3 default mobility range (wrist
 * -28.3..22.8, elbow 0..130, shoulder 0..180, hip -70..0, knee 0..120,
 * ankle -40..40 deg). All uncalibrated. */
static const suit_emu_row emu_rows[] = {
    {"wrist", 0.07, 0.0, 28.3, 0.25, 0, "cylinder bound, D 0.07 m (uncalibrated)"},
    {"elbow", 0.11, 90.0, 90.0, 0.25, 0, "cylinder bound, D 0.11 m (uncalibrated)"},
    {"shoulder", 0.15, 40.0, 140.0, 0.25, 0, "cylinder bound, D 0.15 m (uncalibrated)"},
    {"hip", 0.18, -53.5, 53.5, 0.25, 0, "cylinder bound, D 0.18 m (uncalibrated)"},
    {"knee", 0.16, 48.0, 72.0, 0.25, 0, "cylinder bound, D 0.16 m (uncalibrated)"},
    {"ankle", 0.10, 21.0, 61.0, 0.25, 0, "cylinder bound, D 0.10 m (uncalibrated)"},
};

double suit_dissipation(const suit_joint *j, double qd)
{
    return -suit_hysteresis_torque(j, qd) * qd;
}

double suit_cylinder_torque(double pressure_kpa, double diameter)
{
    return pressure_kpa * 1000.0 * SUIT_PI * diameter * diameter * diameter / 8.0;
}

const suit_emu_row *suit_emu_find(const char *joint)
{
    size_t i;
    for (i = 0; i < sizeof emu_rows / sizeof emu_rows[0]; i++)
        if (strcmp(emu_rows[i].joint, joint) == 0)
            return &emu_rows[i];
    return NULL;
}

int suit_emu(const char *joint, double pressure_kpa, suit_joint *out)
{
    const suit_emu_row *row = suit_emu_find(joint);
    double bound;
    memset(out, 0, sizeof *out);
    if (!row)
        return -1;
    bound = suit_cylinder_torque(pressure_kpa, row->diameter);
    out->neutral = row->neutral * SUIT_PI / 180.0;
    out->hysteresis = row->hysteresis_frac * bound;
    out->stiffness = (1.0 - row->hysteresis_frac) * bound / (row->reach * SUIT_PI / 180.0);
    return row->calibrated;
}

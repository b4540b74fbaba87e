/* kinematics.h — forward kinematics of a planar tree (pure maths).
 *
 * Knows the model and nothing else. All arrays are indexed by body. Angles
 * in rad, lengths in m, positive counter-clockwise about +z.
 */
#ifndef EVA_KINEMATICS_H
#define EVA_KINEMATICS_H

#include "model.h"

/* Positions of every body for one configuration q. */
typedef struct {
    double theta[EVA_MAX_BODIES];   /* rad, absolute body angle */
    double com[EVA_MAX_BODIES][2];  /* m, body c.m. */
    double jp[EVA_MAX_BODIES][2];   /* m, point of the body's inboard joint */
    double cs[EVA_MAX_BODIES][2];   /* 1, cos and sin of theta */
} kin_pos;

/* Velocities of every body for (q, qdot). */
typedef struct {
    double omega[EVA_MAX_BODIES];   /* rad/s, absolute angular velocity */
    double vel[EVA_MAX_BODIES][2];  /* m/s, c.m. velocity */
} kin_vel;

/* Accelerations of every body for (q, qdot, qddot). */
typedef struct {
    double alpha[EVA_MAX_BODIES];   /* rad/s^2, absolute angular acceleration */
    double acc[EVA_MAX_BODIES][2];  /* m/s^2, c.m. acceleration */
} kin_acc;

/* Body angles, c.m. and joint points for q[nq] (rad). The cos and sin of
 * the pins' angles come from SLEEF's vectorised sincos (Debian's libsleef,
 * each within 1 ulp; four angles a call with AVX2, else two), here and in
 * every function below that computes positions. */
void kin_positions(const eva_model *m, const double *q, kin_pos *kp);

/* SLEEF calls of two lanes (lanes = 2) or the widest the processor has
 * (0: four with AVX2 and FMA, the default), for tests and benchmarks; the
 * values are the same within 1 ulp either way. Call it before runs start
 * (sweep workers read the choice). */
void kin_set_lanes(int lanes);

/* The same after the coordinates in the bit mask `changed` (bit r for
 * coordinate r) moved: only the bodies they move are recomputed, so kp must
 * hold the positions at q for every other coordinate on entry. */
void kin_positions_update(const eva_model *m, const double *q, uint64_t changed, kin_pos *kp);

/* The positions of the bodies in the bit mask `bodies` (bit k for body k)
 * at q, in body order; every other body is left as kp holds it, so each
 * listed body's inboard bodies must be current or listed too. */
void kin_positions_bodies(const eva_model *m, const double *q, uint64_t bodies, kin_pos *kp);

/* The angles of kin_positions alone, the same bits: theta[k] (rad) and
 * cs[k] (its cos and sin) of every body k for q[nq], for a caller that
 * needs no point (dyn_inverse). */
void kin_angles_fast(const eva_model *m, const double *q, double *theta, double (*cs)[2]);

/* Angular and c.m. velocities for qd[nq] (rad/s) at positions kp. */
void kin_velocities(const eva_model *m, const kin_pos *kp, const double *qd, kin_vel *kv);

/* Velocities and, when ka is not NULL, accelerations for qd[nq] (rad/s)
 * and qdd[nq] (rad/s^2; NULL = all zero, which gives the velocity-product
 * terms alone), in one outward pass. */
void kin_motion(const eva_model *m, const kin_pos *kp, const double *qd, const double *qdd,
                kin_vel *kv, kin_acc *ka);

/* kin_motion for the angular velocities (kv->omega; the c.m. velocities
 * kv->vel are not computed) and the accelerations (qdd NULL = all zero):
 * the same values, for a caller that needs no c.m. velocity (inverse
 * dynamics, kin_accelerations_add). */
void kin_motion_acc(const eva_model *m, const kin_pos *kp, const double *qd, const double *qdd,
                    kin_vel *kv, kin_acc *ka);

/* Adds to accelerations ka, found with qdd[r] = 0 for the coordinates r in
 * the bit mask `coords`, what their qdd[r] (rad/s^2) contribute: for each
 * body k they move, alpha_k += qdd_r and a_k += qdd_r ez x (c_k - P_r)
 * (accelerations are linear in qdd). Each body on its own, not waiting on
 * its parent as a second outward pass would; kin_motion's values with
 * every qdd to rounding. */
void kin_accelerations_add(const eva_model *m, const kin_pos *kp, const double *qdd,
                           uint64_t coords, kin_acc *ka);

/* Pose of body b's c.m.: x (m), y (m), angle (rad). */
void kin_body_pose(const kin_pos *kp, int b, double pose[3]);

/* Jacobian of body b's c.m. pose with respect to q: J is 3 x nq, row-major
 * (row 0: x, row 1: y, row 2: angle). Column r is ez x (c_b - P_r) and 1
 * when coordinate r moves b, zero otherwise. */
void kin_jacobian(const eva_model *m, const kin_pos *kp, int b, double *J);

/* The columns r of kin_jacobian whose bit r is set in `cols` (the same
 * values); the other columns of J are left as they are. */
void kin_jacobian_cols(const eva_model *m, const kin_pos *kp, int b, uint64_t cols, double *J);

/* Time derivative of the Jacobian of body b (3 x nq, row-major) at
 * positions kp and velocities kv: column r is ez x (v_b - v_P_r), 0. */
void kin_jacobian_dot(const eva_model *m, const kin_pos *kp, const kin_vel *kv, int b,
                      double *Jd);

/* Wrap an angle to (-pi, pi]. */
double kin_wrap(double a);

#endif

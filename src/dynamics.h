/* dynamics.h — equations of motion by Kane's method (pure maths).
 *
 * For every body k and generalized speed r (the pin rates qdot_r) the
 * partial velocity of the c.m. is v_kr = ez x (c_k - P_r) and the partial
 * angular velocity w_kr = 1, when pin r lies between ground and body k;
 * both are zero otherwise. Then
 *   mass matrix        M_rs = sum_k m_k v_kr.v_ks + Izz_k w_kr w_ks
 *   inertia forces     F*_r = -sum_k m_k a_k.v_kr + Izz_k alpha_k w_kr
 *   active forces      F_r  =  tau_r + sum_k m_k g.v_kr
 * and Kane's equations F_r + F*_r = 0 give the joint torques. Torques here
 * are those of the model as written (lumped sides); per-side scaling is the
 * caller's business. A chain (m->chain) takes shorter paths, one loop
 * each way with the parent in registers, with the same operations in the
 * same order: the same values as any other model's path would give.
 */
#ifndef EVA_DYNAMICS_H
#define EVA_DYNAMICS_H

#include "kinematics.h"
#include "model.h"

/* Joint torques (N*m) that produce qdd (rad/s^2) at (q, qd), given the
 * positions kp for q. tau has nq entries. */
void dyn_inverse_at(const eva_model *m, const kin_pos *kp, const double *qd,
                    const double *qdd, double *tau);

/* Joint torques (N*m) for given body accelerations ka (from
 * kin_motion at positions kp): Kane's equations alone, for callers
 * that already have the accelerations. */
void dyn_inverse_from(const eva_model *m, const kin_pos *kp, const kin_acc *ka, double *tau);

/* Same as dyn_inverse_at, from q: the angles from kin_angles_fast (those of
 * kin_positions), then one pass outward and one inward on relative
 * vectors (no body's position), so torques within about 1e-14 of the
 * largest of dyn_inverse_at on kin_positions. For a caller with q alone
 * (runs have the positions already and use dyn_inverse_at/_from). */
void dyn_inverse(const eva_model *m, const double *q, const double *qd, const double *qdd,
                 double *tau);

/* Mass matrix (kg*m^2), nq x nq row-major, at positions kp. */
void dyn_mass_matrix_at(const eva_model *m, const kin_pos *kp, double *M);

/* The mass matrix M (kg*m^2, nq x nq row-major) and the torques h (N*m,
 * nq) of dyn_inverse_from for the body accelerations ka, at positions kp,
 * in one pass over the bodies: the same values as dyn_mass_matrix_at and
 * dyn_inverse_from (for the bias forces of the equations of motion, ka from
 * kin_motion with qdd = 0). */
void dyn_mass_bias_from(const eva_model *m, const kin_pos *kp, const kin_acc *ka, double *M,
                        double *h);

/* Kinetic energy (J) at (q, qd). */
double dyn_kinetic_energy(const eva_model *m, const double *q, const double *qd);

/* Gravitational potential energy (J) at q: -sum m_k g.c_k. */
double dyn_potential_energy(const eva_model *m, const double *q);

#endif

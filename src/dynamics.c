/* dynamics.c — Kane's method for a planar tree of pins and welds. */
#include "dynamics.h"

#include <stdint.h>

void dyn_inverse_from(const eva_model *m, const kin_pos *kp, const kin_acc *ka, double *tau)
{
    double Fs[EVA_MAX_BODIES][2]; /* N, sum over the body's subtree of m_k (a_k - g) */
    double Ns[EVA_MAX_BODIES];    /* N*m, subtree moment about the body's joint point */
    int k;

    /* Kane's equations, tau_r = -F*_r - (F_r - tau_r), summed over the
     * bodies whose partial velocities for r are not zero, the subtree of
     * pin r. With v_kr = ez x d, d = c_k - P_r and f_k = m_k (a_k - g):
     * f_k.v_kr = d_x f_y - d_y f_x, the moment of f_k about P_r. So tau_r is
     * the moment about P_r of the subtree's f_k plus its Izz_k alpha_k,
     * gathered in one pass from the tips inward (bodies come after their
     * inboard body): each body's subtree sum Fs and moment Ns about its own
     * joint point, moved to the inboard joint point by
     * Ns_p += Ns_k + (P_k - P_p) x Fs_k. */
    for (k = 0; k < m->nbody; k++) {
        const eva_body *b = &m->body[k];
        double dx = kp->com[k][0] - kp->jp[k][0], dy = kp->com[k][1] - kp->jp[k][1];
        Fs[k][0] = b->mass * (ka->acc[k][0] - m->gravity[0]);
        Fs[k][1] = b->mass * (ka->acc[k][1] - m->gravity[1]);
        Ns[k] = dx * Fs[k][1] - dy * Fs[k][0] + b->izz * ka->alpha[k];
    }
    for (k = m->nbody - 1; k >= 0; k--) {
        const eva_body *b = &m->body[k];
        if (b->q >= 0)
            tau[b->q] = Ns[k];
        if (b->parent >= 0) {
            int p = b->parent;
            double dx = kp->jp[k][0] - kp->jp[p][0], dy = kp->jp[k][1] - kp->jp[p][1];
            Ns[p] += Ns[k] + dx * Fs[k][1] - dy * Fs[k][0];
            Fs[p][0] += Fs[k][0];
            Fs[p][1] += Fs[k][1];
        }
    }
}

void dyn_inverse_at(const eva_model *m, const kin_pos *kp, const double *qd,
                    const double *qdd, double *tau)
{
    kin_vel kv;
    kin_acc ka;
    /* Accelerations of every c.m. and body from (q, qd, qdd), then Kane
     * (which needs no c.m. velocity). */
    kin_motion_acc(m, kp, qd, qdd, &kv, &ka);
    dyn_inverse_from(m, kp, &ka, tau);
}

void dyn_inverse(const eva_model *m, const double *q, const double *qd, const double *qdd,
                 double *tau)
{
    kin_pos kp;
    kin_positions_fast(m, q, &kp); /* SLEEF's sincos: within 1 ulp of kin_positions */
    dyn_inverse_at(m, &kp, qd, qdd, tau);
}

void dyn_mass_matrix_at(const eva_model *m, const kin_pos *kp, double *M)
{
    /* M_rs = sum_k m_k v_kr.v_ks + Izz_k over the bodies k that both pins
     * move. With v_kr = ez x (c_k - P_r), v_kr.v_ks = (c_k - P_r).(c_k - P_s).
     * When pin r lies inboard of pin s (or r = s) those bodies are the
     * subtree of s, and writing c_k - P_r = (c_k - P_s) + (P_s - P_r):
     *   M_rs = A_s + (P_s - P_r).B_s,
     *   A_s = sum_k m_k |c_k - P_s|^2 + Izz_k,   B_s = sum_k m_k (c_k - P_s),
     * sums over the subtree of s. Pins on different branches share no body:
     * M_rs = 0. A and B of every body's subtree about its own joint point
     * come from one pass from the tips inward, a child's moved to its
     * parent's joint point P_p with d = P_k - P_p:
     *   A_p += A_k + 2 d.B_k + |d|^2 m_k,   B_p += B_k + d m_k
     * (m_k the subtree mass); then nq^2 products. */
    double A[EVA_MAX_BODIES], B[EVA_MAX_BODIES][2], S[EVA_MAX_BODIES];
    int nq = m->nq, r, s, k;
    for (k = 0; k < m->nbody; k++) {
        const eva_body *b = &m->body[k];
        double dx = kp->com[k][0] - kp->jp[k][0], dy = kp->com[k][1] - kp->jp[k][1];
        S[k] = b->mass;
        B[k][0] = b->mass * dx;
        B[k][1] = b->mass * dy;
        A[k] = b->mass * (dx * dx + dy * dy) + b->izz;
    }
    for (k = m->nbody - 1; k >= 0; k--) {
        int p = m->body[k].parent;
        double dx, dy;
        if (p < 0)
            continue;
        dx = kp->jp[k][0] - kp->jp[p][0];
        dy = kp->jp[k][1] - kp->jp[p][1];
        A[p] += A[k] + 2.0 * (dx * B[k][0] + dy * B[k][1]) + (dx * dx + dy * dy) * S[k];
        B[p][0] += B[k][0] + dx * S[k];
        B[p][1] += B[k][1] + dy * S[k];
        S[p] += S[k];
    }
    for (s = 0; s < nq; s++) {
        int sb = m->q_body[s];
        uint64_t moves_s = m->body[sb].qmask; /* pins inboard of s, and s */
        /* in locals: the stores to M could alias kp and m for the compiler */
        double as = A[sb], bx = B[sb][0], by = B[sb][1];
        double px = kp->jp[sb][0], py = kp->jp[sb][1];
        double *Ms = M + (size_t)s * (size_t)nq;
        Ms[s] = as;
        for (r = 0; r < s; r++) {
            double v = 0.0;
            if (moves_s & ((uint64_t)1 << r)) {
                int rb = m->q_body[r];
                v = as + (px - kp->jp[rb][0]) * bx + (py - kp->jp[rb][1]) * by;
            }
            M[r * nq + s] = Ms[r] = v;
        }
    }
}

double dyn_kinetic_energy(const eva_model *m, const double *q, const double *qd)
{
    kin_pos kp;
    kin_vel kv;
    double T = 0.0;
    int k;
    kin_positions(m, q, &kp);
    kin_velocities(m, &kp, qd, &kv);
    for (k = 0; k < m->nbody; k++) {
        const eva_body *b = &m->body[k];
        T += 0.5 * b->mass * (kv.vel[k][0] * kv.vel[k][0] + kv.vel[k][1] * kv.vel[k][1]) +
             0.5 * b->izz * kv.omega[k] * kv.omega[k];
    }
    return T;
}

double dyn_potential_energy(const eva_model *m, const double *q)
{
    kin_pos kp;
    double V = 0.0;
    int k;
    kin_positions(m, q, &kp);
    for (k = 0; k < m->nbody; k++)
        V -= m->body[k].mass * (m->gravity[0] * kp.com[k][0] + m->gravity[1] * kp.com[k][1]);
    return V;
}

/* dynamics.c — Kane's method for a planar tree of pins and welds. */
#include "dynamics.h"

void dyn_inverse_at(const eva_model *m, const kin_pos *kp, const double *qd,
                    const double *qdd, double *tau)
{
    kin_vel kv;
    kin_acc ka;
    double f[EVA_MAX_BODIES][2]; /* N, m_k (a_k - g): inertia minus gravity */
    int k, r;

    /* Stage 1: accelerations of every c.m. and body from (q, qd, qdd). */
    kin_velocities(m, kp, qd, &kv);
    kin_accelerations(m, kp, &kv, qdd, &ka);
    for (k = 0; k < m->nbody; k++) {
        f[k][0] = m->body[k].mass * (ka.acc[k][0] - m->gravity[0]);
        f[k][1] = m->body[k].mass * (ka.acc[k][1] - m->gravity[1]);
    }

    /* Stage 2: Kane's equations, tau_r = -F*_r - (F_r - tau_r), summed over
     * the bodies whose partial velocities for r are not zero. With
     * v_kr = ez x d, d = c_k - P_r:  f.v_kr = d_x f_y - d_y f_x. */
    for (r = 0; r < m->nq; r++) {
        int jb = m->q_body[r];
        uint64_t sub = m->body[jb].submask;
        double t = 0.0;
        const double px = kp->jp[jb][0], py = kp->jp[jb][1];
        for (k = jb; k < m->nbody; k++) {
            double dx, dy;
            if (!(sub & ((uint64_t)1 << k)))
                continue;
            dx = kp->com[k][0] - px;
            dy = kp->com[k][1] - py;
            t += dx * f[k][1] - dy * f[k][0] + m->body[k].izz * ka.alpha[k];
        }
        tau[r] = t;
    }
}

void dyn_inverse(const eva_model *m, const double *q, const double *qd, const double *qdd,
                 double *tau)
{
    kin_pos kp;
    kin_positions(m, q, &kp);
    dyn_inverse_at(m, &kp, qd, qdd, tau);
}

void dyn_mass_matrix_at(const eva_model *m, const kin_pos *kp, double *M)
{
    int nq = m->nq, r, s, k;
    for (r = 0; r < nq * nq; r++)
        M[r] = 0.0;
    /* Sum over bodies of the partial-velocity products; only pins that
     * move body k contribute. */
    for (k = 0; k < m->nbody; k++) {
        const eva_body *b = &m->body[k];
        double vx[EVA_MAX_BODIES], vy[EVA_MAX_BODIES];
        int idx[EVA_MAX_BODIES], n = 0, i, j;
        for (r = 0; r < nq; r++) {
            if (b->qmask & ((uint64_t)1 << r)) {
                int jb = m->q_body[r];
                vx[n] = -(kp->com[k][1] - kp->jp[jb][1]);
                vy[n] = kp->com[k][0] - kp->jp[jb][0];
                idx[n++] = r;
            }
        }
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) {
                r = idx[i];
                s = idx[j];
                M[r * nq + s] += b->mass * (vx[i] * vx[j] + vy[i] * vy[j]) + b->izz;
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

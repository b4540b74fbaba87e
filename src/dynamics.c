/* dynamics.c — Kane's method for a planar tree of pins and welds. */
#include "dynamics.h"

#include <emmintrin.h>
#include <stdint.h>

/* The inward pass of Kane's equations and of the mass matrix; inlined with
 * `want_tau` and `want_mass` constant, so that each use compiles without the
 * work it does not need, and the fused use (dyn_mass_bias_from) walks the
 * bodies once for both, with the same operations for each quantity as the
 * separate uses (so the same values).
 *
 * Torques (want_tau): Kane's equations, tau_r = -F*_r - (F_r - tau_r),
 * summed over the bodies whose partial velocities for r are not zero, the
 * subtree of pin r. With v_kr = ez x d, d = c_k - P_r and
 * f_k = m_k (a_k - g): f_k.v_kr = d_x f_y - d_y f_x, the moment of f_k
 * about P_r. So tau_r is the moment about P_r of the subtree's f_k plus its
 * Izz_k alpha_k, gathered from the tips inward (bodies come after their
 * inboard body): each body's subtree sum Fs and moment Ns about its own
 * joint point, moved to the inboard joint point by
 * Ns_p += Ns_k + (P_k - P_p) x Fs_k.
 *
 * Mass matrix (want_mass): M_rs = sum_k m_k v_kr.v_ks + Izz_k over the
 * bodies k that both pins move. With v_kr = ez x (c_k - P_r),
 * v_kr.v_ks = (c_k - P_r).(c_k - P_s). When pin r lies inboard of pin s
 * (or r = s) those bodies are the subtree of s, and writing
 * c_k - P_r = (c_k - P_s) + (P_s - P_r):
 *   M_rs = A_s + (P_s - P_r).B_s,
 *   A_s = sum_k m_k |c_k - P_s|^2 + Izz_k,   B_s = sum_k m_k (c_k - P_s),
 * sums over the subtree of s. Pins on different branches share no body:
 * M_rs = 0. A and B of every body's subtree about its own joint point come
 * from the same pass, a child's moved to its parent's joint point P_p with
 * d = P_k - P_p:
 *   A_p += A_k + 2 d.B_k + |d|^2 m_k,   B_p += B_k + d m_k
 * (m_k the subtree mass); mass_fill then makes the nq^2 products. Always
 * inlined: GCC would otherwise keep one copy testing the flags at run time. */
__attribute__((always_inline)) static inline void
inward_pass(const eva_model *m, const kin_pos *kp, const kin_acc *ka, double *tau,
            double A[EVA_MAX_BODIES], double B[EVA_MAX_BODIES][2], const int want_tau,
            const int want_mass)
{
    double Fs[EVA_MAX_BODIES][2]; /* N, sum over the body's subtree of m_k (a_k - g) */
    double Ns[EVA_MAX_BODIES];    /* N*m, subtree moment about the body's joint point */
    double S[EVA_MAX_BODIES];     /* kg, subtree mass */
    double cN = 0.0, cF[2] = {0.0, 0.0}, cA = 0.0, cB[2] = {0.0, 0.0}, cS = 0.0;
    int k, n = m->nbody, child = -1; /* cN..cS: the sums of a child for `child` */
    for (k = 0; k < n; k++) {
        const eva_body *b = &m->body[k];
        double dx = kp->com[k][0] - kp->jp[k][0], dy = kp->com[k][1] - kp->jp[k][1];
        if (want_tau) {
            Fs[k][0] = b->mass * (ka->acc[k][0] - m->gravity[0]);
            Fs[k][1] = b->mass * (ka->acc[k][1] - m->gravity[1]);
            Ns[k] = dx * Fs[k][1] - dy * Fs[k][0] + b->izz * ka->alpha[k];
        }
        if (want_mass) {
            S[k] = b->mass;
            B[k][0] = b->mass * dx;
            B[k][1] = b->mass * dy;
            A[k] = b->mass * (dx * dx + dy * dy) + b->izz;
        }
    }
    /* tips inward; the sums of the body before carried in registers when
     * this one is its parent (a chain), so each body waits on the
     * arithmetic, not also on a store and a load. A body's child just
     * after it is always its last (children come after their parent), so
     * the sums add up in the same order either way: the same values. */
    for (k = n - 1; k >= 0; k--) {
        const eva_body *b = &m->body[k];
        int p = b->parent;
        double dx, dy;
        if (child == k) {
            if (want_tau) {
                Ns[k] += cN;
                Fs[k][0] += cF[0];
                Fs[k][1] += cF[1];
            }
            if (want_mass) {
                A[k] += cA;
                B[k][0] += cB[0];
                B[k][1] += cB[1];
                S[k] += cS;
            }
        }
        child = -1;
        if (want_tau && b->q >= 0)
            tau[b->q] = Ns[k];
        if (p < 0)
            continue;
        dx = kp->jp[k][0] - kp->jp[p][0];
        dy = kp->jp[k][1] - kp->jp[p][1];
        if (want_tau) {
            cN = Ns[k] + dx * Fs[k][1] - dy * Fs[k][0];
            cF[0] = Fs[k][0];
            cF[1] = Fs[k][1];
        }
        if (want_mass) {
            cA = A[k] + 2.0 * (dx * B[k][0] + dy * B[k][1]) + (dx * dx + dy * dy) * S[k];
            cB[0] = B[k][0] + dx * S[k];
            cB[1] = B[k][1] + dy * S[k];
            cS = S[k];
        }
        if (p == k - 1) {
            child = p;
            continue;
        }
        if (want_tau) {
            Ns[p] += cN;
            Fs[p][0] += cF[0];
            Fs[p][1] += cF[1];
        }
        if (want_mass) {
            A[p] += cA;
            B[p][0] += cB[0];
            B[p][1] += cB[1];
            S[p] += cS;
        }
    }
}

/* inward_pass for a chain (m->chain): the parent of body k is body k - 1,
 * so the sums to add to a body are always those of the body just done,
 * carried in registers: one loop from the tip, no per-body arrays, no
 * parent tests. Each value takes inward_pass's operations in its order
 * (the body's own terms, then += the child's sums), so the same bits. The
 * carried sums start at -0.0, which adds to any value exactly (x + -0.0 is
 * x when rounding to nearest, a zero's sign included), so the tip needs no
 * test. A, B and the joint points P go out by coordinate (B and P as x and
 * y rows) for chain_mass_fill: a chain's pins come in body order. */
__attribute__((always_inline)) static inline void
chain_inward_pass(const eva_model *m, const kin_pos *kp, const kin_acc *ka, double *tau,
                  double A[EVA_MAX_BODIES], double B[2][EVA_MAX_BODIES],
                  double P[2][EVA_MAX_BODIES], const int want_tau, const int want_mass)
{
    double gx = m->gravity[0], gy = m->gravity[1];
    double cN = -0.0, cFx = -0.0, cFy = -0.0;             /* N*m, N: the child's sums */
    double cA = -0.0, cBx = -0.0, cBy = -0.0, cS = -0.0; /* kg*m^2, kg*m, kg */
    int k;
    for (k = m->nbody - 1; k >= 0; k--) {
        /* in locals: the stores to tau could alias m and kp for the compiler */
        const eva_body *b = &m->body[k];
        double mass = b->mass, izz = b->izz, jx = kp->jp[k][0], jy = kp->jp[k][1];
        double dx = kp->com[k][0] - jx, dy = kp->com[k][1] - jy;
        double Fx = 0.0, Fy = 0.0, Nk = 0.0, Ak = 0.0, Bx = 0.0, By = 0.0, Sk = 0.0;
        int q = b->q;
        if (want_tau) {
            Fx = mass * (ka->acc[k][0] - gx);
            Fy = mass * (ka->acc[k][1] - gy);
            Nk = dx * Fy - dy * Fx + izz * ka->alpha[k];
            Nk += cN;
            Fx += cFx;
            Fy += cFy;
        }
        if (want_mass) {
            Sk = mass;
            Bx = mass * dx;
            By = mass * dy;
            Ak = mass * (dx * dx + dy * dy) + izz;
            Ak += cA;
            Bx += cBx;
            By += cBy;
            Sk += cS;
        }
        if (k > 0) { /* to the parent's joint point */
            dx = jx - kp->jp[k - 1][0];
            dy = jy - kp->jp[k - 1][1];
            if (want_tau) {
                cN = Nk + dx * Fy - dy * Fx;
                cFx = Fx;
                cFy = Fy;
            }
            if (want_mass) {
                cA = Ak + 2.0 * (dx * Bx + dy * By) + (dx * dx + dy * dy) * Sk;
                cBx = Bx + dx * Sk;
                cBy = By + dy * Sk;
                cS = Sk;
            }
        }
        if (q < 0)
            continue;
        if (want_tau)
            tau[q] = Nk;
        if (want_mass) {
            A[q] = Ak;
            B[0][q] = Bx;
            B[1][q] = By;
            P[0][q] = jx;
            P[1][q] = jy;
        }
    }
}

/* mass_fill for a chain from chain_inward_pass's A, B and P (by
 * coordinate; B and P as x and y rows): every pin r < s lies inboard of
 * pin s, so M_rs = A_s + (P_s - P_r).B_s throughout, no mask test. Two
 * columns s, s + 1 at a time in SSE2's two lanes, each lane mass_fill's
 * operations in its order (so the same bits): for each row r < s the pair
 * M_r,s M_r,s+1 is one store and its mirror two. Inlined, the arrays are
 * the caller's locals, so the compiler knows the stores to M leave them. */
__attribute__((always_inline)) static inline void
chain_mass_fill(int nq, const double A[EVA_MAX_BODIES], const double B[2][EVA_MAX_BODIES],
                const double P[2][EVA_MAX_BODIES], double *M)
{
    const double *Bx = B[0], *By = B[1], *Px = P[0], *Py = P[1];
    size_t n = (size_t)nq, r, s;
    for (s = 0; s + 1 < n; s += 2) {
        __m128d a = _mm_loadu_pd(A + s), bx = _mm_loadu_pd(Bx + s), by = _mm_loadu_pd(By + s);
        __m128d px = _mm_loadu_pd(Px + s), py = _mm_loadu_pd(Py + s);
        double *M0 = M + s * n, *M1 = M0 + n; /* rows s and s + 1 */
        for (r = 0; r < s; r++) {
            __m128d v = _mm_add_pd(a, _mm_mul_pd(_mm_sub_pd(px, _mm_set1_pd(Px[r])), bx));
            v = _mm_add_pd(v, _mm_mul_pd(_mm_sub_pd(py, _mm_set1_pd(Py[r])), by));
            _mm_storeu_pd(M + r * n + s, v);
            _mm_storel_pd(M0 + r, v);
            _mm_storeh_pd(M1 + r, v);
        }
        M0[s] = A[s];
        M1[s + 1] = A[s + 1];
        M0[s + 1] = M1[s] = A[s + 1] + (Px[s + 1] - Px[s]) * Bx[s + 1] + (Py[s + 1] - Py[s]) * By[s + 1];
    }
    if (s < n) { /* the last column of an odd count alone */
        double as = A[s], bx = Bx[s], by = By[s], px = Px[s], py = Py[s], *Ms = M + s * n;
        for (r = 0; r < s; r++)
            M[r * n + s] = Ms[r] = as + (px - Px[r]) * bx + (py - Py[r]) * by;
        Ms[s] = as;
    }
}

/* M (nq x nq, row-major) from the subtree sums A and B of inward_pass. */
static void mass_fill(const eva_model *m, const kin_pos *kp, const double A[EVA_MAX_BODIES],
                      const double B[EVA_MAX_BODIES][2], double *M)
{
    int nq = m->nq, r, s;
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

void dyn_inverse_from(const eva_model *m, const kin_pos *kp, const kin_acc *ka, double *tau)
{
    if (m->chain)
        chain_inward_pass(m, kp, ka, tau, NULL, NULL, NULL, 1, 0);
    else
        inward_pass(m, kp, ka, tau, NULL, NULL, 1, 0);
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

/* dyn_inverse for any tree, on the angles' cos and sin cs. */
static void rne_tree(const eva_model *m, const double (*cs)[2], const double *qd,
                     const double *qdd, double *tau)
{
    /* Kane's equations as dyn_inverse_at gathers them, from relative
     * vectors alone (the recursive Newton-Euler form: no body's absolute
     * position is needed, only each body's two lever arms), in one outward
     * pass for angles, accelerations and each body's force and one inward
     * pass for the subtree sums. The same terms as kin_positions,
     * kin_motion_acc and dyn_inverse_from, with the lever arms taken from
     * the rotations rather than as differences of points and each body's
     * terms summed before they meet the parent's, so the torques agree to
     * rounding (1e-13 of the largest, test_fast_positions_match; against a
     * long double evaluation on the same angles the error is no larger than
     * dyn_inverse_at's). Its time is the chain from the ground to the tip
     * and back, each link waiting on the one before: hence the short
     * chains. */
    double e[EVA_MAX_BODIES][2];  /* m, P_k - c_p: parent's c.m. to the joint point */
    double f[EVA_MAX_BODIES][2];  /* m, c_k - P_k: joint point to the body's c.m. */
    double w[EVA_MAX_BODIES];     /* rad/s, angular velocity */
    double al[EVA_MAX_BODIES];    /* rad/s^2, angular acceleration */
    double a[EVA_MAX_BODIES][2];  /* m/s^2, c.m. acceleration */
    double F[EVA_MAX_BODIES][2];  /* N, subtree sum of m_k (a_k - g) */
    double N[EVA_MAX_BODIES];     /* N*m, subtree moment about the joint point P_k */
    double gx = m->gravity[0], gy = m->gravity[1];
    double wp = 0.0, alp = 0.0, apx = 0.0, apy = 0.0; /* the parent's w, alpha, a */
    double cFx = 0.0, cFy = 0.0, cN = 0.0;             /* a child's F and N for its parent */
    int n = m->nbody, k, child = -1;                   /* the body cFx, cFy, cN are for */

    /* outward: the parent's state (ground: at rest) is carried in
     * registers from the body before when that is the parent (a chain), so
     * each body waits on one addition, not on a store and a load */
    for (k = 0; k < n; k++) {
        const eva_body *b = &m->body[k];
        int p = b->parent;
        double ck = cs[k][0], sk = cs[k][1], ex = 0.0, ey = 0.0, fx, fy, wk, alk;
        if (p != k - 1) {
            wp = p >= 0 ? w[p] : 0.0;
            alp = p >= 0 ? al[p] : 0.0;
            apx = p >= 0 ? a[p][0] : 0.0;
            apy = p >= 0 ? a[p][1] : 0.0;
        }
        /* e: itj in the parent's frame (ground's points do not move); f: -btj
         * in the body's */
        if (p >= 0) {
            ex = cs[p][0] * b->itj[0] - cs[p][1] * b->itj[1];
            ey = cs[p][1] * b->itj[0] + cs[p][0] * b->itj[1];
        }
        fx = -(ck * b->btj[0] - sk * b->btj[1]);
        fy = -(sk * b->btj[0] + ck * b->btj[1]);
        wk = wp;
        alk = alp;
        if (b->q >= 0) {
            wk += qd[b->q];
            alk += qdd[b->q];
        }
        /* a_P = a_cp + alpha_p x e - w_p^2 e, a_c = a_P + alpha x f - w^2 f:
         * the terms first, then one addition to the parent's */
        apx += (-alp * ey - wp * wp * ex) + (-alk * fy - wk * wk * fx);
        apy += (alp * ex - wp * wp * ey) + (alk * fx - wk * wk * fy);
        wp = w[k] = wk;
        alp = al[k] = alk;
        a[k][0] = apx;
        a[k][1] = apy;
        e[k][0] = ex;
        e[k][1] = ey;
        f[k][0] = fx;
        f[k][1] = fy;
        /* f_k = m_k (a_k - g), its moment about P_k with Izz_k alpha_k */
        F[k][0] = b->mass * (apx - gx);
        F[k][1] = b->mass * (apy - gy);
        N[k] = fx * F[k][1] - fy * F[k][0] + b->izz * alk;
    }
    /* tips inward, P_k - P_p = f_p + e_k; the sums of the body after
     * carried in registers when this one is its parent, as outward */
    for (k = n - 1; k >= 0; k--) {
        const eva_body *b = &m->body[k];
        int p = b->parent;
        double Fx = F[k][0], Fy = F[k][1], Nk = N[k];
        if (child == k) {
            Fx += cFx;
            Fy += cFy;
            Nk += cN;
        }
        child = -1;
        if (b->q >= 0)
            tau[b->q] = Nk;
        if (p >= 0) {
            double dx = f[p][0] + e[k][0], dy = f[p][1] + e[k][1];
            cN = (dx * Fy - dy * Fx) + Nk;
            cFx = Fx;
            cFy = Fy;
            if (p == k - 1) {
                child = p;
            } else {
                N[p] += cN;
                F[p][0] += cFx;
                F[p][1] += cFy;
            }
        }
    }
}

/* The outward state rne_chain carries from a body to the next. */
typedef struct {
    double w;    /* rad/s, angular velocity */
    double al;   /* rad/s^2, angular acceleration */
    double a[2]; /* m/s^2, c.m. acceleration */
    double f[2]; /* m, c_k - P_k: joint point to the c.m. */
} rne_carry;

/* Body k of rne_chain's outward pass, its parent's state in c (ground's,
 * all zero, for body 0), e = P_k - c_{k-1} (zero for body 0): rne_tree's
 * operations for body k, and the lever arm d = P_k - P_{k-1} = f_{k-1} + e
 * that rne_tree forms inward, formed here (the same addition). */
__attribute__((always_inline)) static inline void
rne_chain_body(const eva_model *m, int k, const double cs[2], double ex, double ey,
               const double *qd, const double *qdd, rne_carry *c, double d[2], double F[2],
               double *N)
{
    const eva_body *b = &m->body[k];
    double ck = cs[0], sk = cs[1], wp = c->w, alp = c->al, wk = wp, alk = alp, fx, fy;
    fx = -(ck * b->btj[0] - sk * b->btj[1]);
    fy = -(sk * b->btj[0] + ck * b->btj[1]);
    if (b->q >= 0) {
        wk += qd[b->q];
        alk += qdd[b->q];
    }
    c->a[0] += (-alp * ey - wp * wp * ex) + (-alk * fy - wk * wk * fx);
    c->a[1] += (alp * ex - wp * wp * ey) + (alk * fx - wk * wk * fy);
    d[0] = c->f[0] + ex;
    d[1] = c->f[1] + ey;
    c->w = wk;
    c->al = alk;
    c->f[0] = fx;
    c->f[1] = fy;
    F[0] = b->mass * (c->a[0] - m->gravity[0]);
    F[1] = b->mass * (c->a[1] - m->gravity[1]);
    *N = fx * F[1] - fy * F[0] + b->izz * alk;
}

/* rne_tree for a chain (m->chain): the parent of body k is body k - 1, so
 * its state is always the one carried from the body before, and only what
 * the inward pass reads is stored; no parent tests. Each value takes
 * rne_tree's operations in its order, so the same bits. The carried sums
 * inward start at -0.0, which adds to any value exactly (as in
 * chain_inward_pass), so the tip needs no test. */
static void rne_chain(const eva_model *m, const double (*cs)[2], const double *qd,
                      const double *qdd, double *tau)
{
    double d[EVA_MAX_BODIES][2]; /* m, P_k - P_{k-1} (k > 0) */
    double F[EVA_MAX_BODIES][2]; /* N, m_k (a_k - g) */
    double N[EVA_MAX_BODIES];    /* N*m, its moment about P_k with Izz_k alpha_k */
    rne_carry c = {0.0, 0.0, {0.0, 0.0}, {0.0, 0.0}}; /* ground: at rest */
    double cFx = -0.0, cFy = -0.0, cN = -0.0;         /* N, N*m: the child's sums */
    int n = m->nbody, k;
    rne_chain_body(m, 0, cs[0], 0.0, 0.0, qd, qdd, &c, d[0], F[0], &N[0]);
    for (k = 1; k < n; k++) {
        const double *itj = m->body[k].itj; /* e: itj in the parent's frame */
        double ex = cs[k - 1][0] * itj[0] - cs[k - 1][1] * itj[1];
        double ey = cs[k - 1][1] * itj[0] + cs[k - 1][0] * itj[1];
        rne_chain_body(m, k, cs[k], ex, ey, qd, qdd, &c, d[k], F[k], &N[k]);
    }
    for (k = n - 1;; k--) {
        double Fx = F[k][0] + cFx, Fy = F[k][1] + cFy, Nk = N[k] + cN;
        if (m->body[k].q >= 0)
            tau[m->body[k].q] = Nk;
        if (k == 0)
            break;
        cN = (d[k][0] * Fy - d[k][1] * Fx) + Nk;
        cFx = Fx;
        cFy = Fy;
    }
}

void dyn_inverse(const eva_model *m, const double *q, const double *qd, const double *qdd,
                 double *tau)
{
    double th[EVA_MAX_BODIES], cs[EVA_MAX_BODIES][2]; /* rad; cos, sin of each body */
    kin_angles_fast(m, q, th, cs);
    if (m->chain)
        rne_chain(m, (const double (*)[2])cs, qd, qdd, tau);
    else
        rne_tree(m, (const double (*)[2])cs, qd, qdd, tau);
}

/* M, and with want_tau the torques from ka into tau, in one walk from the
 * tips (the chain's path or the tree's); inlined with want_tau constant. */
__attribute__((always_inline)) static inline void
mass_and_torques(const eva_model *m, const kin_pos *kp, const kin_acc *ka, double *M,
                 double *tau, const int want_tau)
{
    if (m->chain) {
        double A[EVA_MAX_BODIES], B[2][EVA_MAX_BODIES], P[2][EVA_MAX_BODIES]; /* by coordinate */
        chain_inward_pass(m, kp, ka, tau, A, B, P, want_tau, 1);
        chain_mass_fill(m->nq, A, B, P, M);
    } else {
        double A[EVA_MAX_BODIES], B[EVA_MAX_BODIES][2]; /* by body */
        inward_pass(m, kp, ka, tau, A, B, want_tau, 1);
        mass_fill(m, kp, A, B, M);
    }
}

void dyn_mass_matrix_at(const eva_model *m, const kin_pos *kp, double *M)
{
    mass_and_torques(m, kp, NULL, M, NULL, 0);
}

void dyn_mass_bias_from(const eva_model *m, const kin_pos *kp, const kin_acc *ka, double *M,
                        double *h)
{
    mass_and_torques(m, kp, ka, M, h, 1); /* one walk from the tips for both */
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

/* kinematics.c — forward kinematics of a planar tree.
 *
 * Every body frame is aligned with ground in the reference configuration,
 * so a body's absolute angle is the sum of the pin angles from ground to it
 * and its geometry is two fixed vectors: itj (inboard c.m. -> joint point,
 * in the inboard frame) and btj (own c.m. -> joint point, own frame).
 * Bodies come after their inboard body, so one forward pass suffices.
 */
#include "kinematics.h"

#include <immintrin.h>
#include <math.h>

#include <sleef.h>

/* SLEEF declares its 256-bit functions only for a compilation that may use
 * AVX; this file may not (it must run on any x86-64), so the one it calls
 * is declared here as sleef.h does, and called only from a function
 * compiled for AVX2 (the ABI of __m256d) and only where the processor has
 * AVX2 and FMA (pins_sincos). */
#ifndef __AVX__
typedef struct {
    __m256d x, y; /* the sines, the cosines */
} Sleef___m256d_2;
__attribute__((target("avx2,fma"))) Sleef___m256d_2 Sleef_sincosd4_u10avx2(__m256d);
#endif

/* The cos and sin of four angles (rad), SLEEF's AVX2 code. */
__attribute__((target("avx2,fma"))) static void sincos4(const double *ang, double *cn,
                                                        double *sn)
{
    Sleef___m256d_2 r = Sleef_sincosd4_u10avx2(_mm256_loadu_pd(ang));
    _mm256_storeu_pd(sn, r.x);
    _mm256_storeu_pd(cn, r.y);
}

#define KIN_LANES 4 /* angles pins_sincos reads at a time */

static int kin_two_lanes; /* 1: kin_set_lanes(2) asked for the two-lane code */

void kin_set_lanes(int lanes)
{
    kin_two_lanes = lanes == 2;
}

/* The cos and sin of np angles (rad) from SLEEF's vectorised sincos
 * (Debian's libsleef; within 1 ulp of the exact values, lane by lane, so a
 * value does not depend on which angles share its call): four at a time
 * with AVX2 and FMA, else two at a time (SSE2, any x86-64; where the
 * processor has FMA SLEEF's two-lane code uses it, and gives the four-lane
 * code's bits). ang, cn and sn hold np + KIN_LANES - 1 (the last call's
 * lanes past np are padded). Three angles take one call instead of three
 * libm sincos. The processor is asked each time (__builtin_cpu_supports
 * reads what the runtime found at start-up): no state for the sweep's
 * threads to share. */
static void pins_sincos(double *ang, int np, double *cn, double *sn)
{
    int i;
    for (i = np; i < np + KIN_LANES - 1; i++)
        ang[i] = 0.0;
    if (!kin_two_lanes && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
        for (i = 0; i < np; i += 4)
            sincos4(ang + i, cn + i, sn + i);
        return;
    }
    for (i = 0; i < np; i += 2) {
        Sleef___m128d_2 r = Sleef_sincosd2_u10(_mm_loadu_pd(ang + i));
        _mm_storeu_pd(sn + i, r.x);
        _mm_storeu_pd(cn + i, r.y);
    }
}

/* Rotate v by angle (cos c, sin s). */
static void rot(double c, double s, const double v[2], double out[2])
{
    out[0] = c * v[0] - s * v[1];
    out[1] = s * v[0] + c * v[1];
}

/* Body k's joint point and c.m. from its parent's (already in kp) and its
 * own cos and sin (already in kp for a body with a pin; a welded body's
 * angle is its parent's, copied here, so it needs no trigonometry). Inlined
 * into each pass: a call per body cost as much as its arithmetic. */
static inline void body_points(const eva_model *m, int k, kin_pos *kp)
{
    const eva_body *b = &m->body[k];
    double r[2];
    if (b->parent >= 0) {
        int p = b->parent;
        rot(kp->cs[p][0], kp->cs[p][1], b->itj, r);
        kp->jp[k][0] = kp->com[p][0] + r[0];
        kp->jp[k][1] = kp->com[p][1] + r[1];
        if (b->q < 0) {
            kp->cs[k][0] = kp->cs[p][0];
            kp->cs[k][1] = kp->cs[p][1];
        }
    } else {
        kp->jp[k][0] = b->itj[0];
        kp->jp[k][1] = b->itj[1];
        if (b->q < 0) {
            kp->cs[k][0] = 1.0;
            kp->cs[k][1] = 0.0;
        }
    }
    rot(kp->cs[k][0], kp->cs[k][1], b->btj, r);
    kp->com[k][0] = kp->jp[k][0] - r[0];
    kp->com[k][1] = kp->jp[k][1] - r[1];
}

/* Body k's absolute angle, the parent's (already in kp) plus its pin's. */
static inline double body_angle(const eva_model *m, const double *q, int k, const kin_pos *kp)
{
    const eva_body *b = &m->body[k];
    double th = (b->parent >= 0 ? kp->theta[b->parent] : 0.0);
    if (b->q >= 0)
        th += q[b->q];
    return th;
}

/* Positions of the bodies in the bit mask `bodies` (every other body as kp
 * holds it), in three stages: every angle (a sum of pins), then the cos
 * and sin of the pins' (pins_sincos, all in one go), then the points, which
 * need the parents' cos and sin. The cos and sin of each body's angle are
 * kept in kp, so that a body's children (and a welded body, whose angle is
 * its parent's) need no trigonometry of their own: at most one sincos per
 * pin. Always inlined, so that kin_positions tests no mask. */
__attribute__((always_inline)) static inline void
positions_of(const eva_model *m, const double *q, uint64_t bodies, kin_pos *kp)
{
    double ang[EVA_MAX_BODIES + KIN_LANES], cn[EVA_MAX_BODIES + KIN_LANES],
        sn[EVA_MAX_BODIES + KIN_LANES];
    int pin[EVA_MAX_BODIES], k, i, np = 0, n = m->nbody;
    for (k = 0; k < n; k++)
        if (bodies >> k & 1) {
            kp->theta[k] = body_angle(m, q, k, kp);
            if (m->body[k].q >= 0) {
                pin[np] = k;
                ang[np++] = kp->theta[k];
            }
        }
    pins_sincos(ang, np, cn, sn);
    for (i = 0; i < np; i++) {
        kp->cs[pin[i]][0] = cn[i];
        kp->cs[pin[i]][1] = sn[i];
    }
    for (k = 0; k < n; k++)
        if (bodies >> k & 1)
            body_points(m, k, kp);
}

/* positions_of for the bodies lo..hi of a chain (m->chain; body lo - 1,
 * if any, current in kp): the same operations in the same order, with the
 * parent the body before, carried in registers, and no mask to test. The
 * pins' cos and sin are taken in body order, as positions_of does. */
__attribute__((always_inline)) static inline void
chain_positions(const eva_model *m, const double *q, int lo, int hi, kin_pos *kp)
{
    double ang[EVA_MAX_BODIES + KIN_LANES], cn[EVA_MAX_BODIES + KIN_LANES],
        sn[EVA_MAX_BODIES + KIN_LANES];
    double th = lo > 0 ? kp->theta[lo - 1] : 0.0, c, s, px, py; /* parent's angle, cs, c.m. */
    int k, i = 0, np = 0;
    for (k = lo; k <= hi; k++) {
        int r = m->body[k].q;
        if (r >= 0) {
            th += q[r];
            ang[np++] = th;
        }
        kp->theta[k] = th;
    }
    pins_sincos(ang, np, cn, sn);
    k = lo;
    if (lo == 0) { /* on ground: the joint point is itj itself, as body_points has it */
        const eva_body *b = &m->body[0];
        if (b->q >= 0) {
            c = cn[i];
            s = sn[i++];
        } else {
            c = 1.0;
            s = 0.0;
        }
        kp->cs[0][0] = c;
        kp->cs[0][1] = s;
        kp->jp[0][0] = b->itj[0];
        kp->jp[0][1] = b->itj[1];
        kp->com[0][0] = px = b->itj[0] - (c * b->btj[0] - s * b->btj[1]);
        kp->com[0][1] = py = b->itj[1] - (s * b->btj[0] + c * b->btj[1]);
        k = 1;
    } else {
        c = kp->cs[lo - 1][0];
        s = kp->cs[lo - 1][1];
        px = kp->com[lo - 1][0];
        py = kp->com[lo - 1][1];
    }
    for (; k <= hi; k++) {
        const eva_body *b = &m->body[k];
        double jx = px + (c * b->itj[0] - s * b->itj[1]);
        double jy = py + (s * b->itj[0] + c * b->itj[1]);
        if (b->q >= 0) { /* a weld keeps its parent's cos and sin */
            c = cn[i];
            s = sn[i++];
        }
        kp->cs[k][0] = c;
        kp->cs[k][1] = s;
        kp->jp[k][0] = jx;
        kp->jp[k][1] = jy;
        kp->com[k][0] = px = jx - (c * b->btj[0] - s * b->btj[1]);
        kp->com[k][1] = py = jy - (s * b->btj[0] + c * b->btj[1]);
    }
}

void kin_positions(const eva_model *m, const double *q, kin_pos *kp)
{
    if (m->chain)
        chain_positions(m, q, 0, m->nbody - 1, kp);
    else
        positions_of(m, q, ~(uint64_t)0, kp);
}

void kin_positions_update(const eva_model *m, const double *q, uint64_t changed, kin_pos *kp)
{
    uint64_t bodies = 0;
    int k, nq = m->nq;
    if (nq < 64)
        changed &= ((uint64_t)1 << nq) - 1;
    if (m->chain) { /* the first changed pin's body and every body after it */
        if (changed)
            chain_positions(m, q, m->q_body[__builtin_ctzll(changed)], m->nbody - 1, kp);
        return;
    }
    /* Only the bodies that a changed pin moves: the others' positions, and
     * their cos and sin, are those at q already (Newton moving the arm
     * leaves the legs where they are). */
    for (k = 0; k < m->nbody; k++)
        if (m->body[k].qmask & changed)
            bodies |= (uint64_t)1 << k;
    positions_of(m, q, bodies, kp);
}

void kin_positions_bodies(const eva_model *m, const double *q, uint64_t bodies, kin_pos *kp)
{
    int n = m->nbody, lo;
    if (n < 64)
        bodies &= ((uint64_t)1 << n) - 1;
    lo = bodies ? __builtin_ctzll(bodies) : 0;
    /* a chain's range lo..hi (the legs) by the chain path, any other mask
     * the general way */
    if (m->chain && bodies && ((bodies >> lo) & ((bodies >> lo) + 1)) == 0)
        chain_positions(m, q, lo, 63 - __builtin_clzll(bodies), kp);
    else
        positions_of(m, q, bodies, kp);
}

void kin_angles_fast(const eva_model *m, const double *q, double *theta, double (*cs)[2])
{
    double ang[EVA_MAX_BODIES + KIN_LANES], sn[EVA_MAX_BODIES + KIN_LANES],
        cn[EVA_MAX_BODIES + KIN_LANES];
    int n = m->nbody, np = 0, i, k;
    /* First every angle (a sum of pins), the pins' in body order, then
     * their cos and sin (pins_sincos); the i-th pin in body order takes
     * the i-th pair, a weld its parent's. */
    for (k = 0; k < n; k++) {
        const eva_body *b = &m->body[k];
        theta[k] = (b->parent >= 0 ? theta[b->parent] : 0.0);
        if (b->q >= 0) {
            theta[k] += q[b->q];
            ang[np++] = theta[k];
        }
    }
    pins_sincos(ang, np, cn, sn);
    for (k = 0, i = 0; k < n; k++) {
        int p = m->body[k].parent;
        if (m->body[k].q >= 0) {
            cs[k][0] = cn[i];
            cs[k][1] = sn[i++];
        } else {
            cs[k][0] = p >= 0 ? cs[p][0] : 1.0;
            cs[k][1] = p >= 0 ? cs[p][1] : 0.0;
        }
    }
}

/* The outward pass of kin_motion; inlined with `want_acc`, `want_vel` and
 * `chain` constant, so that each use compiles without the work it does not
 * need (the accelerations read the angular velocities only). A chain
 * (m->chain) has the body before as every parent: its c.m. is carried in
 * registers too, and no parent is tested or looked up (body 0 starts from
 * ground's zeros). The same operations in the same order either way. */
__attribute__((always_inline)) static inline void
motion_pass(const eva_model *m, const kin_pos *kp, const double *qd, const double *qdd,
            kin_vel *kv, kin_acc *ka, const int want_acc, const int want_vel, const int chain)
{
    /* the body before's results, carried in registers for its child (a
     * chain): each body then waits on its parent's arithmetic, not also on
     * a store and a load (the same values) */
    double pw = 0.0, pal = 0.0, pv[2] = {0.0, 0.0}, pa[2] = {0.0, 0.0}, pc[2] = {0.0, 0.0};
    int k, n = m->nbody;
    for (k = 0; k < n; k++) {
        const eva_body *b = &m->body[k];
        double vj[2] = {0.0, 0.0}, aj[2] = {0.0, 0.0}, w = 0.0, al = 0.0, dx, dy;
        if (chain ? k > 0 : b->parent >= 0) {
            /* the joint point P, fixed in the parent (d = P - c_p):
             * v_P = v_cp + w_p x d,  a_P = a_cp + alpha_p x d - w_p^2 d */
            int p = chain ? k - 1 : b->parent;
            if (!chain && p != k - 1) {
                pw = kv->omega[p];
                if (want_vel) {
                    pv[0] = kv->vel[p][0];
                    pv[1] = kv->vel[p][1];
                }
                if (want_acc) {
                    pal = ka->alpha[p];
                    pa[0] = ka->acc[p][0];
                    pa[1] = ka->acc[p][1];
                }
            }
            if (!chain) {
                pc[0] = kp->com[p][0];
                pc[1] = kp->com[p][1];
            }
            w = pw;
            dx = kp->jp[k][0] - pc[0];
            dy = kp->jp[k][1] - pc[1];
            if (want_vel) {
                vj[0] = pv[0] - w * dy;
                vj[1] = pv[1] + w * dx;
            }
            if (want_acc) {
                al = pal;
                aj[0] = pa[0] - al * dy - w * w * dx;
                aj[1] = pa[1] + al * dx - w * w * dy;
            }
        }
        if (b->q >= 0) {
            w += qd[b->q];
            if (qdd)
                al += qdd[b->q];
        }
        /* then the c.m. from P, d = c - P, with the body's own w and alpha */
        kv->omega[k] = pw = w;
        if (chain) {
            pc[0] = kp->com[k][0];
            pc[1] = kp->com[k][1];
        }
        dx = kp->com[k][0] - kp->jp[k][0];
        dy = kp->com[k][1] - kp->jp[k][1];
        if (want_vel) {
            kv->vel[k][0] = pv[0] = vj[0] - w * dy;
            kv->vel[k][1] = pv[1] = vj[1] + w * dx;
        }
        if (want_acc) {
            ka->alpha[k] = pal = al;
            ka->acc[k][0] = pa[0] = aj[0] - al * dy - w * w * dx;
            ka->acc[k][1] = pa[1] = aj[1] + al * dx - w * w * dy;
        }
    }
}

void kin_motion(const eva_model *m, const kin_pos *kp, const double *qd, const double *qdd,
                kin_vel *kv, kin_acc *ka)
{
    if (!m->chain) {
        if (ka)
            motion_pass(m, kp, qd, qdd, kv, ka, 1, 1, 0);
        else
            motion_pass(m, kp, qd, NULL, kv, NULL, 0, 1, 0);
    } else if (!ka) {
        motion_pass(m, kp, qd, NULL, kv, NULL, 0, 1, 1);
    } else if (qdd) {
        motion_pass(m, kp, qd, qdd, kv, ka, 1, 1, 1);
    } else {
        motion_pass(m, kp, qd, NULL, kv, ka, 1, 1, 1);
    }
}

void kin_motion_acc(const eva_model *m, const kin_pos *kp, const double *qd, const double *qdd,
                    kin_vel *kv, kin_acc *ka)
{
    if (!m->chain)
        motion_pass(m, kp, qd, qdd, kv, ka, 1, 0, 0);
    else if (qdd)
        motion_pass(m, kp, qd, qdd, kv, ka, 1, 0, 1);
    else
        motion_pass(m, kp, qd, NULL, kv, ka, 1, 0, 1); /* the bias terms: no qdd to add */
}

void kin_accelerations_add(const eva_model *m, const kin_pos *kp, const double *qdd,
                           uint64_t coords, kin_acc *ka)
{
    int k, n = m->nbody;
    for (k = 0; k < n; k++) {
        uint64_t moves = m->body[k].qmask & coords;
        double al = 0.0, ax = 0.0, ay = 0.0;
        while (moves) {
            int r = __builtin_ctzll(moves), jb = m->q_body[r];
            moves &= moves - 1;
            al += qdd[r];
            ax -= qdd[r] * (kp->com[k][1] - kp->jp[jb][1]);
            ay += qdd[r] * (kp->com[k][0] - kp->jp[jb][0]);
        }
        ka->alpha[k] += al;
        ka->acc[k][0] += ax;
        ka->acc[k][1] += ay;
    }
}

void kin_velocities(const eva_model *m, const kin_pos *kp, const double *qd, kin_vel *kv)
{
    kin_motion(m, kp, qd, NULL, kv, NULL);
}

void kin_body_pose(const kin_pos *kp, int b, double pose[3])
{
    pose[0] = kp->com[b][0];
    pose[1] = kp->com[b][1];
    pose[2] = kp->theta[b];
}

/* Column r of body b's Jacobian: zero unless pin r moves b. */
static inline void jacobian_col(const eva_model *m, const kin_pos *kp, int b, int r, double *J)
{
    int nq = m->nq;
    if (m->body[b].qmask & ((uint64_t)1 << r)) {
        int jb = m->q_body[r];
        /* ez x (c_b - P_r) = (-(dy), dx) */
        J[r] = -(kp->com[b][1] - kp->jp[jb][1]);
        J[nq + r] = kp->com[b][0] - kp->jp[jb][0];
        J[2 * nq + r] = 1.0;
    } else {
        J[r] = J[nq + r] = J[2 * nq + r] = 0.0;
    }
}

void kin_jacobian(const eva_model *m, const kin_pos *kp, int b, double *J)
{
    int r, nq = m->nq;
    for (r = 0; r < nq; r++)
        jacobian_col(m, kp, b, r, J);
}

void kin_jacobian_cols(const eva_model *m, const kin_pos *kp, int b, uint64_t cols, double *J)
{
    int nq = m->nq;
    uint64_t moves;
    double cx = kp->com[b][0], cy = kp->com[b][1]; /* m; read once: J may alias kp */
    if (nq < 64)
        cols &= ((uint64_t)1 << nq) - 1;
    /* kin_jacobian's columns, only those asked for (a Newton step needs
     * the driven joints', a kinematic sample no others): first those of
     * the pins that move b, then the zero ones, with no test per column */
    moves = cols & m->body[b].qmask;
    for (cols &= ~moves; moves; moves &= moves - 1) {
        int r = __builtin_ctzll(moves), jb = m->q_body[r];
        /* ez x (c_b - P_r) = (-(dy), dx), as jacobian_col */
        J[r] = -(cy - kp->jp[jb][1]);
        J[nq + r] = cx - kp->jp[jb][0];
        J[2 * nq + r] = 1.0;
    }
    for (; cols; cols &= cols - 1) {
        int r = __builtin_ctzll(cols);
        J[r] = J[nq + r] = J[2 * nq + r] = 0.0;
    }
}

void kin_jacobian_dot(const eva_model *m, const kin_pos *kp, const kin_vel *kv, int b,
                      double *Jd)
{
    int r, nq = m->nq;
    uint64_t mask = m->body[b].qmask;
    for (r = 0; r < nq; r++) {
        Jd[2 * nq + r] = 0.0;
        if (mask & ((uint64_t)1 << r)) {
            int jb = m->q_body[r];
            /* the joint point is fixed in body jb: v_P = v_c + w x (P - c) */
            double w = kv->omega[jb];
            double vpx = kv->vel[jb][0] - w * (kp->jp[jb][1] - kp->com[jb][1]);
            double vpy = kv->vel[jb][1] + w * (kp->jp[jb][0] - kp->com[jb][0]);
            Jd[r] = -(kv->vel[b][1] - vpy);
            Jd[nq + r] = kv->vel[b][0] - vpx;
        } else {
            Jd[r] = Jd[nq + r] = 0.0;
        }
    }
}

double kin_wrap(double a)
{
    if (a > -M_PI && a <= M_PI)
        return a; /* the usual case (residuals), without the division */
    a = fmod(a, 2.0 * M_PI);
    if (a > M_PI)
        a -= 2.0 * M_PI;
    else if (a <= -M_PI)
        a += 2.0 * M_PI;
    return a;
}

/* ik.c — Newton inverse kinematics with step control. */
#include "ik.h"

#include <assert.h>
#include <math.h>
#include <string.h>

#include <sundials/sundials_dense.h>

const char *ik_status_text(ik_status s)
{
    switch (s) {
    case IK_OK: return "ok";
    case IK_OUT_OF_REACH: return "target out of reach";
    case IK_SINGULAR: return "singular arm";
    case IK_NO_CONVERGENCE: return "inverse kinematics did not converge";
    }
    return "?";
}

void ik_setup(ik_problem *pr, const eva_model *m, int endpoint, const int *d, int nd,
              const double *q)
{
    kin_pos kp;
    double len = 0.0;
    int i;
    assert(nd >= 3 && nd <= m->nq);
    memset(pr, 0, sizeof *pr);
    pr->endpoint = endpoint;
    pr->nd = nd;
    for (i = 0; i < nd; i++) {
        pr->d[i] = d[i];
        pr->dmask |= (uint64_t)1 << d[i];
        pr->wscale[i] = 1.0;
    }
    /* Length scale: the farthest driven joint from the endpoint, so that
     * position and angle residuals weigh alike. */
    kin_positions(m, q, &kp);
    for (i = 0; i < nd; i++) {
        int jb = m->q_body[d[i]];
        double dx = kp.com[endpoint][0] - kp.jp[jb][0];
        double dy = kp.com[endpoint][1] - kp.jp[jb][1];
        double l = sqrt(dx * dx + dy * dy);
        if (l > len)
            len = l;
    }
    pr->len = len > 1e-6 ? len : 1.0;
    pr->inv_len = 1.0 / pr->len;
    /* The driven pins in order from ground outward (by body: a body comes
     * after its inboard body), for the closed form. */
    for (i = 0; i < nd && nd == 3; i++) {
        int j, r = d[i];
        for (j = i; j > 0 && m->q_body[pr->chain[j - 1]] > m->q_body[r]; j--)
            pr->chain[j] = pr->chain[j - 1];
        pr->chain[j] = r;
    }
    pr->base = nd == 3 ? m->body[m->q_body[pr->chain[0]]].parent : -1;
    pr->tol = 1e-12;
    pr->max_iter = 60;
    pr->max_step = 0.3;
    pr->sing_tol = 1e-7;
}

void ik_set_weights(ik_problem *pr, const double *w)
{
    int j;
    for (j = 0; j < pr->nd; j++) {
        assert(w[j] > 0.0);
        pr->wscale[j] = w[j] == 1.0 ? 1.0 : 1.0 / sqrt(w[j]);
    }
}

/* Scaled driven Jacobian A = S J_D W^-1/2 (3 x nd) into column-major
 * columns cols[j]; the solutions z of A z = S b are unscaled by
 * x = W^-1/2 z (unweight()). With unit weights both are exact no-ops. */
__attribute__((always_inline)) static inline void
scaled_columns_n(const ik_problem *pr, const double *J, int nq, double cols[][3], const int nd)
{
    int j;
#pragma GCC unroll 3
    for (j = 0; j < nd; j++) {
        int r = pr->d[j];
        double c = pr->wscale[j], cl = pr->inv_len * c;
        cols[j][0] = J[r] * cl;
        cols[j][1] = J[nq + r] * cl;
        cols[j][2] = J[2 * nq + r] * c;
    }
}

static void scaled_columns(const ik_problem *pr, const double *J, int nq, double cols[][3])
{
    scaled_columns_n(pr, J, nq, cols, pr->nd);
}

__attribute__((always_inline)) static inline void unweight_n(const ik_problem *pr, double *x,
                                                             const int nd)
{
    int j;
#pragma GCC unroll 3
    for (j = 0; j < nd; j++)
        x[j] *= pr->wscale[j];
}

static void unweight(const ik_problem *pr, double *x)
{
    unweight_n(pr, x, pr->nd);
}

/* Gram matrix G = A A^T + lambda I (3x3, column pointers for SUNDIALS). */
static void gram(const ik_problem *pr, double cols[][3], double lambda, double g[3][3])
{
    int a, b, j;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) {
            double s = a == b ? lambda : 0.0;
            for (j = 0; j < pr->nd; j++)
                s += cols[j][a] * cols[j][b];
            g[b][a] = s;
        }
}

double ik_lu3_factor(const double a[3][3], ik_lu3 *f)
{
    /* SUNDIALS' denseGETRF for n = 3, written out: for each column k the
     * pivot is the first entry of largest magnitude on or below the
     * diagonal, rows are swapped across all columns, the column below the
     * diagonal is scaled by mult = 1/pivot and the columns to the right
     * are updated. The same pivots and operations in the same order, so
     * the factors are the library call's; the mults are kept (f->rpiv)
     * for the solves. Row swaps are selects on the pivot comparisons and
     * loads at the pivot's index rather than branches (which row wins
     * depends on the data and mispredicts), and the library's skip of a
     * zero a_kj is gone (subtracting 0 * m is exact). */
    double p0, r0, m1, m2, u01, u02, b11, b21, b12, b22, p1, r1, m21, p2, r2;
    double umin, rmin;
    int l0, i1, i2, s1;

    /* Step 0: the pivot row l0 of column 0 (the first largest), and
     * rows 1 and 2 after swapping rows 0 and l0 (i1, i2: where they come
     * from), read at those indices. */
    {
        double c0 = fabs(a[0][0]), c1 = fabs(a[0][1]), c2 = fabs(a[0][2]);
        int t1 = c1 > c0, t2 = c2 > (c1 > c0 ? c1 : c0); /* maxsd */
        l0 = t1 + ((2 - t1) & -t2); /* t2 ? 2 : t1, in integer arithmetic */
        i1 = l0 != 1;
        i2 = 2 * (l0 != 2);
    }
    f->piv[0] = l0;
    p0 = a[0][l0];
    if (p0 == 0.0)
        return f->cond = 0.0;
    r0 = 1.0 / p0;
    m1 = a[0][i1] * r0;
    m2 = a[0][i2] * r0;
    u01 = a[1][l0];
    u02 = a[2][l0];
    b11 = a[1][i1] - u01 * m1;
    b21 = a[1][i2] - u01 * m2;
    b12 = a[2][i1] - u02 * m1;
    b22 = a[2][i2] - u02 * m2;

    /* Step 1: rows 1 and 2 swapped (all columns, the multipliers too)
     * when row 2's entry is larger: both rows read back at the pivot's
     * index (the compiler turns selects on doubles into branches). */
    s1 = fabs(b21) > fabs(b11);
    f->piv[1] = 1 + s1;
    {
        const double rows[2][3] = {{m1, b11, b12}, {m2, b21, b22}};
        const double *top = rows[s1], *bot = rows[1 - s1];
        m1 = top[0];
        p1 = top[1];
        b12 = top[2];
        m2 = bot[0];
        b21 = bot[1];
        b22 = bot[2];
    }
    if (p1 == 0.0)
        return f->cond = 0.0;
    r1 = 1.0 / p1;
    m21 = b21 * r1;
    b22 -= b12 * m21;

    /* Step 2: the last pivot. */
    f->piv[2] = 2;
    p2 = b22;
    if (p2 == 0.0)
        return f->cond = 0.0;
    r2 = 1.0 / p2;

    f->lu[0][0] = p0;
    f->lu[0][1] = m1;
    f->lu[0][2] = m2;
    f->lu[1][0] = u01;
    f->lu[1][1] = p1;
    f->lu[1][2] = m21;
    f->lu[2][0] = u02;
    f->lu[2][1] = b12;
    f->lu[2][2] = p2;
    f->rpiv[0] = r0;
    f->rpiv[1] = r1;
    f->rpiv[2] = r2;
    /* The two swaps as one gather: the rows that ended up first, second
     * and third. */
    f->perm[0] = l0;
    f->perm[1] = i1 ^ ((i1 ^ i2) & -s1); /* s1 ? i2 : i1, without a branch */
    f->perm[2] = i1 ^ i2 ^ f->perm[1];
    /* Conditioning: smallest over largest |pivot|, as the smallest |pivot|
     * times the smallest |1/pivot| (which is the rounded 1/largest:
     * rounding keeps the order), within a rounding of the quotient. */
    umin = fabs(p1) < fabs(p0) ? fabs(p1) : fabs(p0);
    umin = fabs(p2) < umin ? fabs(p2) : umin;
    rmin = fabs(r1) < fabs(r0) ? fabs(r1) : fabs(r0);
    rmin = fabs(r2) < rmin ? fabs(r2) : rmin;
    return f->cond = umin * rmin;
}

/* ik_lu3_solve from b into x (may be b), inlined into fsolve3. */
static inline void lu3_solve(const ik_lu3 *f, const double b[3], double x[3])
{
    /* denseGETRS for n = 3 in the library's order: permute (one gather),
     * forward with the unit lower factor, back with the upper one,
     * multiplying by the reciprocal pivots where the library divides by
     * the pivots. */
    const double (*lu)[3] = f->lu;
    double y0 = b[f->perm[0]], y1 = b[f->perm[1]], y2 = b[f->perm[2]];
    y1 -= y0 * lu[0][1];
    y2 -= y0 * lu[0][2];
    y2 -= y1 * lu[1][2];
    y2 *= f->rpiv[2];
    y0 -= y2 * lu[2][0];
    y1 -= y2 * lu[2][1];
    y1 *= f->rpiv[1];
    y0 -= y1 * lu[1][0];
    y0 *= f->rpiv[0];
    x[0] = y0;
    x[1] = y1;
    x[2] = y2;
}

void ik_lu3_solve(const ik_lu3 *f, double b[3])
{
    lu3_solve(f, b, b);
}

/* Wide (or damped) system by Cholesky: x = A^T ys, ys = (A A^T + lambda I)^-1 bs.
 * ys (may be NULL) receives ys. Returns the conditioning measure from the
 * Cholesky pivots (0 when not positive definite). */
static double solve_gram(const ik_problem *pr, double cols[][3], const double bs[3],
                         double lambda, double *x, double ys[3])
{
    double g[3][3], y[3] = {bs[0], bs[1], bs[2]}, *ap[3], lmin, lmax;
    int j;
    gram(pr, cols, lambda, g);
    for (j = 0; j < 3; j++)
        ap[j] = g[j];
    if (SUNDlsMat_densePOTRF(ap, 3) != 0)
        return 0.0;
    lmin = lmax = g[0][0];
    for (j = 1; j < 3; j++) {
        lmin = g[j][j] < lmin ? g[j][j] : lmin;
        lmax = g[j][j] > lmax ? g[j][j] : lmax;
    }
    SUNDlsMat_densePOTRS(ap, 3, y);
    for (j = 0; j < pr->nd; j++)
        x[j] = cols[j][0] * y[0] + cols[j][1] * y[1] + cols[j][2] * y[2];
    if (ys)
        for (j = 0; j < 3; j++)
            ys[j] = y[j];
    return lmax > 0.0 ? lmin / lmax : 0.0;
}

/* Solve the scaled system, minimum norm, with optional damping lambda.
 * Returns the conditioning measure (0 when exactly singular). */
static double solve_scaled(const ik_problem *pr, double cols[][3], const double bs[3],
                           double lambda, double *x)
{
    if (pr->nd == 3 && lambda == 0.0) {
        /* Square: LU with partial pivoting; conditioning from the pivots. */
        ik_lu3 f;
        int j;
        if (ik_lu3_factor((const double(*)[3])cols, &f) == 0.0)
            return 0.0;
        for (j = 0; j < 3; j++)
            x[j] = bs[j];
        ik_lu3_solve(&f, x);
        unweight(pr, x);
        return f.cond;
    }
    {
        double cond = solve_gram(pr, cols, bs, lambda, x, NULL);
        unweight(pr, x);
        return cond;
    }
}

int ik_factorise(const ik_problem *pr, const double *J, int nq, ik_factor *f)
{
    if (pr->nd == 3) { /* a square arm: the columns with nd known, then the LU */
        scaled_columns_n(pr, J, nq, f->cols, 3);
        f->cond = ik_lu3_factor((const double(*)[3])f->cols, &f->lu);
    } else {
        scaled_columns(pr, J, nq, f->cols);
        f->cond = 1.0; /* wide: conditioning comes with each solve (Cholesky) */
    }
    return f->cond < pr->sing_tol ? -1 : 0;
}

/* One right-hand side of a square arm (three driven) on its LU: scaled
 * as the residuals are, solved, unweighted. */
static inline void fsolve3(const ik_problem *pr, const ik_factor *f, const double b[3], double *x)
{
    double bs[3] = {b[0] * pr->inv_len, b[1] * pr->inv_len, b[2]};
    lu3_solve(&f->lu, bs, x);
    unweight_n(pr, x, 3);
}

int ik_fsolve(const ik_problem *pr, ik_factor *f, const double b[3], double *x)
{
    if (pr->nd == 3) {
        if (f->cond == 0.0)
            return -1;
        fsolve3(pr, f, b, x);
    } else {
        double bs[3] = {b[0] * pr->inv_len, b[1] * pr->inv_len, b[2]};
        f->cond = solve_gram(pr, f->cols, bs, 0.0, x, NULL);
        unweight(pr, x);
    }
    return f->cond < pr->sing_tol ? -1 : 0;
}

int ik_fsolve_n(const ik_problem *pr, ik_factor *f, int nrhs, const double (*b)[3],
                double (*x)[EVA_MAX_BODIES])
{
    int k;
    if (pr->nd != 3) {
        for (k = 0; k < nrhs; k++)
            if (ik_fsolve(pr, f, b[k], x[k]) != 0)
                return -1;
        return 0;
    }
    if (f->cond == 0.0)
        return -1;
    /* ik_fsolve's operations for each right-hand side, in one loop */
    for (k = 0; k < nrhs; k++)
        fsolve3(pr, f, b[k], x[k]);
    return f->cond < pr->sing_tol ? -1 : 0;
}

int ik_lsolve_n(const ik_problem *pr, const double *J, int nq, int nrhs, const double (*b)[3],
                double (*x)[EVA_MAX_BODIES], double *cond)
{
    ik_factor f;
    int k, rc = ik_factorise(pr, J, nq, &f);
    /* One factorisation for every right-hand side. */
    for (k = 0; k < nrhs && rc == 0; k++)
        rc = ik_fsolve(pr, &f, b[k], x[k]);
    if (cond)
        *cond = f.cond;
    return rc;
}

int ik_lsolve(const ik_problem *pr, const double *J, int nq, const double b[3], double *x,
              double *cond)
{
    ik_factor f;
    int rc = ik_factorise(pr, J, nq, &f);
    if (rc == 0)
        rc = ik_fsolve(pr, &f, b, x);
    if (cond)
        *cond = f.cond;
    return rc;
}

int ik_lsolve_dual(const ik_problem *pr, const double *J, int nq, const double b[3],
                   double *x, double y[3])
{
    double cols[EVA_MAX_BODIES][3], bs[3], ys[3];
    scaled_columns(pr, J, nq, cols);
    bs[0] = b[0] * pr->inv_len;
    bs[1] = b[1] * pr->inv_len;
    bs[2] = b[2];
    if (solve_gram(pr, cols, bs, 0.0, x, ys) < pr->sing_tol)
        return -1;
    unweight(pr, x);
    /* A_s = S J with S = diag(1/len, 1/len, 1): x = A_s^T ys, y = S ys. */
    y[0] = ys[0] * pr->inv_len;
    y[1] = ys[1] * pr->inv_len;
    y[2] = ys[2];
    return 0;
}

/* Scaled residual target - pose and its max-norm. */
static double residual(const ik_problem *pr, const kin_pos *kp, const double target[3],
                       double r[3])
{
    double e;
    int b = pr->endpoint;
    r[0] = target[0] - kp->com[b][0];
    r[1] = target[1] - kp->com[b][1];
    r[2] = kin_wrap(target[2] - kp->theta[b]);
    /* max(|r0|, |r1|) / len as max(|r0|, |r1|) * (1/len): multiplying by
     * a positive number keeps the order, so it is the larger of the two
     * scaled ones; selects (maxsd), no branches */
    e = fabs(r[1]) > fabs(r[0]) ? fabs(r[1]) : fabs(r[0]);
    e *= pr->inv_len;
    return fabs(r[2]) > e ? fabs(r[2]) : e;
}

/* det(A A^T) of the scaled driven Jacobian at q: smooth in q, zero where
 * the arm is singular. */
static double gram_det(const eva_model *m, const ik_problem *pr, const double *q)
{
    kin_pos kp;
    double J[3 * EVA_MAX_BODIES], cols[EVA_MAX_BODIES][3], g[3][3];
    kin_positions(m, q, &kp);
    kin_jacobian(m, &kp, pr->endpoint, J);
    scaled_columns(pr, J, m->nq, cols);
    gram(pr, cols, 0.0, g);
    return g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1]) -
           g[1][0] * (g[0][1] * g[2][2] - g[0][2] * g[2][1]) +
           g[2][0] * (g[0][1] * g[1][2] - g[0][2] * g[1][1]);
}

double ik_manipulability(const eva_model *m, const ik_problem *pr, const double *q)
{
    double det = gram_det(m, pr, q);
    return det > 0.0 ? sqrt(det) : 0.0;
}

int ik_singular_joint(const eva_model *m, const ik_problem *pr, const double *q)
{
    double qq[EVA_MAX_BODIES], best = -1.0, mid = gram_det(m, pr, q);
    int j, who = pr->d[0];
    const double h = 1e-4;
    memcpy(qq, q, sizeof(double) * (size_t)m->nq);
    /* Score each driven joint by how much moving it changes det(A A^T):
     * first and second differences, since at an exact singularity the
     * first vanishes (det is quadratic there). */
    for (j = 0; j < pr->nd; j++) {
        int r = pr->d[j];
        double up, dn, g;
        qq[r] = q[r] + h;
        up = gram_det(m, pr, qq);
        qq[r] = q[r] - h;
        dn = gram_det(m, pr, qq);
        qq[r] = q[r];
        g = fabs(up - dn) + fabs(up + dn - 2.0 * mid);
        if (g > best) {
            best = g;
            who = r;
        }
    }
    return who;
}

/* The angle atan2(y, x) of a vector of length r (> 0), by asin(y / r)
 * where the angle is small (a third of atan2's time: from one sample to
 * the next a joint turns by hundredths of a radian), else atan2. Both are
 * within rounding of the angle there: asin's slope is near 1 and an error
 * of r scales only the small y / r. */
static double small_angle(double y, double x, double r)
{
    if (x > 0.0 && fabs(y) < 0.5 * r)
        return asin(y / r);
    return atan2(y, x);
}

int ik_closed_form(const eva_model *m, const ik_problem *pr, const double target[3],
                   const double tcs[2], double *q, const kin_pos *kp)
{
    const double *P1, *P2, *P3, *C;
    double u[2], v[2], e[2], d[2], w[2], a2, b2, ab, rab, c0, s0, cg, sg, c2, s2, dt, ct, st;
    double d1, d2;
    if (pr->nd != 3)
        return -1;
    /* The pins from ground outward, P1, P2, P3, and the endpoint C. Only
     * the driven pins move, so P1 stays, u = P2 - P1, v = P3 - P2 and
     * e = C - P3 keep their lengths, and the endpoint angle turns by
     * dt = d1 + d2 + d3. The target pose fixes where P3 must go:
     * P3* = C* - R(dt) e. Its distance from P1 fixes the angle between u
     * and v (law of cosines), on the side the arm bends now; then d1
     * turns u + R(d2) v onto P3* - P1 and d3 is what is left of dt. */
    P1 = kp->jp[m->q_body[pr->chain[0]]];
    P2 = kp->jp[m->q_body[pr->chain[1]]];
    P3 = kp->jp[m->q_body[pr->chain[2]]];
    C = kp->com[pr->endpoint];
    u[0] = P2[0] - P1[0];
    u[1] = P2[1] - P1[1];
    v[0] = P3[0] - P2[0];
    v[1] = P3[1] - P2[1];
    e[0] = C[0] - P3[0];
    e[1] = C[1] - P3[1];
    dt = kin_wrap(target[2] - kp->theta[pr->endpoint]);
    if (tcs) {
        /* R(dt) = R(target) R(endpoint now)^T, from cos and sin at hand:
         * no trigonometry on the way to the solution */
        const double *ce = kp->cs[pr->endpoint];
        ct = tcs[0] * ce[0] + tcs[1] * ce[1];
        st = tcs[1] * ce[0] - tcs[0] * ce[1];
    } else {
        ct = cos(dt);
        st = sin(dt);
    }
    d[0] = target[0] - (ct * e[0] - st * e[1]) - P1[0];
    d[1] = target[1] - (st * e[0] + ct * e[1]) - P1[1];
    a2 = u[0] * u[0] + u[1] * u[1];
    b2 = v[0] * v[0] + v[1] * v[1];
    ab = sqrt(a2 * b2);
    if (!(ab > 0.0))
        return -1;
    rab = 1.0 / ab; /* one division; the three quotients multiply by it */
    c0 = (u[0] * v[0] + u[1] * v[1]) * rab; /* the bend now, cos and sin */
    s0 = (u[0] * v[1] - u[1] * v[0]) * rab;
    cg = (d[0] * d[0] + d[1] * d[1] - a2 - b2) * (0.5 * rab); /* the bend wanted */
    /* Out of reach, or (nearly) straight or folded: which side to bend to
     * is not given by the posture; Newton's step control decides. */
    if (!(cg > -1.0 && cg < 1.0) || fabs(s0) < 1e-6)
        return -1;
    sg = copysign(sqrt(1.0 - cg * cg), s0);
    c2 = cg * c0 + sg * s0; /* R(d2) = R(wanted) R(now)^T */
    s2 = sg * c0 - cg * s0;
    d2 = small_angle(s2, c2, 1.0);
    w[0] = u[0] + c2 * v[0] - s2 * v[1];
    w[1] = u[1] + s2 * v[0] + c2 * v[1];
    d1 = small_angle(w[0] * d[1] - w[1] * d[0], w[0] * d[0] + w[1] * d[1],
                     sqrt((w[0] * w[0] + w[1] * w[1]) * (d[0] * d[0] + d[1] * d[1])));
    q[pr->chain[0]] += d1;
    q[pr->chain[1]] += d2;
    q[pr->chain[2]] += dt - d1 - d2;
    return 0;
}

void ik_base_save(const ik_problem *pr, const kin_pos *kp, ik_base *was)
{
    int b = pr->base;
    assert(b >= 0);
    was->com[0] = kp->com[b][0];
    was->com[1] = kp->com[b][1];
    was->cs[0] = kp->cs[b][0];
    was->cs[1] = kp->cs[b][1];
    was->theta = kp->theta[b];
}

/* The target in the frame the arm's stale positions are in: the base
 * moved from `was` to kp's pose, so the target is moved back with it,
 * R(old - new) about the base's c.m. (no trigonometry: the cos and sin of
 * the difference from those of both angles). */
static void base_frame_target(const ik_problem *pr, const ik_base *was, const kin_pos *kp,
                              const double target[3], const double tcs[2], double local[3],
                              double lcs[2])
{
    int b = pr->base;
    double c = was->cs[0] * kp->cs[b][0] + was->cs[1] * kp->cs[b][1];
    double s = was->cs[1] * kp->cs[b][0] - was->cs[0] * kp->cs[b][1];
    double dx = target[0] - kp->com[b][0], dy = target[1] - kp->com[b][1];
    local[0] = was->com[0] + c * dx - s * dy;
    local[1] = was->com[1] + s * dx + c * dy;
    local[2] = target[2] + (was->theta - kp->theta[b]);
    if (tcs) { /* the cos and sin of local[2]: the target's turned by (c, s) */
        lcs[0] = c * tcs[0] - s * tcs[1];
        lcs[1] = s * tcs[0] + c * tcs[1];
    }
}

ik_status ik_solve_closed_moved(const eva_model *m, const ik_problem *pr, const double target[3],
                                const double tcs[2], const ik_base *was, double *q, kin_pos *kp,
                                int *iters)
{
    double r[3], save[3], local[3], lcs[2], e0, e1;
    const double *ltcs = tcs; /* cos and sin of local[2], NULL if not given */
    int j, stale = (was != NULL) & (pr->base >= 0); /* & : no branch */
    *iters = 0;
    if (pr->nd != 3) {
        if (stale)
            kin_positions_update(m, q, pr->dmask, kp);
        return IK_NO_CONVERGENCE;
    }
    /* The residual and the closed form where kp's arm positions hold:
     * the base's old frame when they are stale (the arm moved with it). */
    if (stale) {
        base_frame_target(pr, was, kp, target, tcs, local, lcs);
        ltcs = tcs ? lcs : NULL;
    } else {
        memcpy(local, target, sizeof local);
    }
    e0 = residual(pr, kp, local, r);
    if (e0 == 0.0 && !stale)
        return IK_OK; /* there already */
    for (j = 0; j < 3; j++)
        save[j] = q[pr->chain[j]];
    if (e0 == 0.0 || ik_closed_form(m, pr, local, ltcs, q, kp) != 0) {
        if (stale)
            kin_positions_update(m, q, pr->dmask, kp);
        return e0 < pr->tol ? IK_OK : IK_NO_CONVERGENCE;
    }
    kin_positions_update(m, q, pr->dmask, kp);
    e1 = residual(pr, kp, target, r);
    /* Accepted within the tolerance; from a start within it already (a
     * run's first sample: the path starts where the arm is, to rounding),
     * only if it is closer, as ik_solve's polishing step. */
    if (e1 < pr->tol && (e0 >= pr->tol || e1 < e0)) {
        *iters = 1;
        return IK_OK;
    }
    for (j = 0; j < 3; j++)
        q[pr->chain[j]] = save[j];
    kin_positions_update(m, q, pr->dmask, kp);
    return e0 < pr->tol ? IK_OK : IK_NO_CONVERGENCE;
}

ik_status ik_solve_closed(const eva_model *m, const ik_problem *pr, const double target[3],
                          double *q, kin_pos *kp, int *iters)
{
    return ik_solve_closed_moved(m, pr, target, NULL, NULL, q, kp, iters);
}

ik_status ik_solve(const eva_model *m, const ik_problem *pr, const double target[3],
                   double *q, kin_pos *kp, int *iters)
{
    kin_positions(m, q, kp);
    return ik_solve_at(m, pr, target, q, kp, iters);
}

/* 1 when the target's position is farther from the innermost driven pin
 * than the arm can stretch: the distances from pin to pin and from the
 * last pin to the endpoint c.m. added up (they do not change while only
 * the driven joints move). Newton's steps are bounded, so a target
 * kilometres away ends its iterations with the arm still bent, and the
 * stretched-arm test alone called it "did not converge". */
static int beyond_span(const eva_model *m, const ik_problem *pr, const kin_pos *kp,
                       const double target[3])
{
    int order[EVA_MAX_BODIES], i, j, n = pr->nd;
    double span = 0.0;
    const double *p0, *c = kp->com[pr->endpoint];
    for (i = 0; i < n; i++) { /* driven bodies from ground outward */
        int b = m->q_body[pr->d[i]];
        for (j = i; j > 0 && order[j - 1] > b; j--)
            order[j] = order[j - 1];
        order[j] = b;
    }
    for (i = 0; i + 1 < n; i++)
        span += hypot(kp->jp[order[i + 1]][0] - kp->jp[order[i]][0],
                      kp->jp[order[i + 1]][1] - kp->jp[order[i]][1]);
    span += hypot(c[0] - kp->jp[order[n - 1]][0], c[1] - kp->jp[order[n - 1]][1]);
    p0 = kp->jp[order[0]];
    return !(hypot(target[0] - p0[0], target[1] - p0[1]) <= span * (1.0 + 1e-9));
}

ik_status ik_solve_at(const eva_model *m, const ik_problem *pr, const double target[3],
                      double *q, kin_pos *kp, int *iters)
{
    double J[3 * EVA_MAX_BODIES], cols[EVA_MAX_BODIES][3];
    double r[3], bs[3], dx[EVA_MAX_BODIES], qtry[EVA_MAX_BODIES];
    double e, cond = 1.0;
    int it, j, nq = m->nq;

    /* Only the driven joints move from here on: positions are updated for
     * the bodies they move (kin_positions_update), the rest stays. */
    e = residual(pr, kp, target, r);
    for (it = 0; it < pr->max_iter; it++) {
        double big = 0.0, alpha = 1.0, lambda = 0.0;
        int k, improved = 0, tries = 12;
        /* Converged. A start already within the tolerance (a warm start
         * predicted over a tiny step) still takes one Newton step, so the
         * answer is polished to rounding level instead of carrying the
         * start's error: an integrator calling this from its right-hand
         * side needs a smooth function of time, not one that is only good
         * to the tolerance. */
        if (e < pr->tol && (it > 0 || e == 0.0))
            break;
        if (e < pr->tol)
            tries = 1; /* polishing: no backtracking below rounding level */
        /* Newton step on the analytic Jacobian; damped where singular. */
        kin_jacobian_cols(m, kp, pr->endpoint, pr->dmask, J); /* the driven columns */
        scaled_columns(pr, J, nq, cols);
        bs[0] = r[0] * pr->inv_len;
        bs[1] = r[1] * pr->inv_len;
        bs[2] = r[2];
        cond = solve_scaled(pr, cols, bs, 0.0, dx);
        if (cond < pr->sing_tol) {
            lambda = 1e-6 + e * e;
            solve_scaled(pr, cols, bs, lambda, dx);
        }
        /* Step control: limit the largest joint change, then backtrack
         * until the residual falls. */
        for (j = 0; j < pr->nd; j++)
            if (fabs(dx[j]) > big)
                big = fabs(dx[j]);
        if (big > pr->max_step)
            alpha = pr->max_step / big;
        memcpy(qtry, q, sizeof(double) * (size_t)nq);
        for (k = 0; k < tries; k++) {
            double rt[3], et;
            for (j = 0; j < pr->nd; j++)
                qtry[pr->d[j]] = q[pr->d[j]] + alpha * dx[j];
            kin_positions_update(m, qtry, pr->dmask, kp);
            et = residual(pr, kp, target, rt);
            if (et < e) {
                memcpy(q, qtry, sizeof(double) * (size_t)nq);
                memcpy(r, rt, sizeof rt);
                e = et;
                improved = 1;
                break;
            }
            alpha *= 0.5;
        }
        if (!improved) {
            kin_positions_update(m, q, pr->dmask, kp);
            break;
        }
    }
    if (iters)
        *iters = it;

    /* Converged: conditioning is the caller's next solve's business (the
     * rates); otherwise tell a stretched arm, or a target beyond the
     * arm's span, from plain non-convergence. */
    if (e < pr->tol * 1e3 && e < 1e-9)
        return IK_OK;
    if (beyond_span(m, pr, kp, target))
        return IK_OUT_OF_REACH;
    kin_jacobian(m, kp, pr->endpoint, J);
    scaled_columns(pr, J, nq, cols);
    bs[0] = bs[1] = bs[2] = 0.0;
    cond = solve_scaled(pr, cols, bs, 0.0, dx);
    return cond < 1e-3 ? IK_OUT_OF_REACH : IK_NO_CONVERGENCE;
}

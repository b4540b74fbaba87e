/* sim_integrate.c — the integrated runs: compliant joints (the mixed
 * problem, CVODE on the compliant angles while the driven joints hold the
 * path) and redundant arms (resolved rates integrated by CVODE), with the
 * CVODE memory kept in the run data from run to run. The stages before and
 * after (classifying, kinematic runs, storing samples) are in sim.c; the
 * workspace is in sim_impl.h.
 *
 * Nothing in the right-hand-side path allocates.
 */
#include "sim_impl.h"

#include "cvlin.h"
#include "cvvec.h"

#include <assert.h>
#include <emmintrin.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The compliant rows of the equations of motion with the constraint put in
 * (mixed_eval): the right-hand side z and the nc x nc matrix, column-major
 * into sys with ld entries a column (sys[j * ld + i] is row i of column
 * j), from M, h, g and G. Row r's driven entries and the driven joints'
 * indices are read once, and the outputs are restrict (sys is w->sys, or
 * a caller's 3x3; nothing read through w is written), so no store makes
 * the compiler reload the workspace. Always inlined, so that nc and ld
 * are constants where the caller makes them so (three legs: unrolled). */
__attribute__((always_inline)) static inline void
reduce_rows(const sim_ws *restrict w, const int nc, double *restrict z,
            const double (*restrict gG)[EVA_MAX_BODIES], const double *restrict h,
            double *restrict sys, const int ld)
{
    const int nq = w->nq, d0 = w->drv[0], d1 = w->drv[1], d2 = w->drv[2];
    int i, j;
#pragma GCC unroll 3
    for (i = 0; i < nc; i++) {
        int r = w->cmp[i];
        const double *Mr = &w->M[r * nq];
        double m0 = Mr[d0], m1 = Mr[d1], m2 = Mr[d2], zi;
        zi = -h[r] - w->kk[r] * (w->q[r] - w->rest[r]) - w->cc[r] * w->qd[r] +
             suit_torque(&w->suit[r], w->q[r], w->qd[r]);
        zi -= m0 * gG[0][0];
        zi -= m1 * gG[0][1];
        zi -= m2 * gG[0][2];
        z[i] = zi;
#pragma GCC unroll 3
        for (j = 0; j < nc; j++) {
            double sij = Mr[w->cmp[j]];
            sij += m0 * gG[1 + j][0];
            sij += m1 * gG[1 + j][1];
            sij += m2 * gG[1 + j][2];
            sys[j * ld + i] = sij;
        }
    }
}

/* The accelerations from the reduced system's solution z (the compliant
 * joints') and qdd_D = g + G z; inlined with nc constant where the caller
 * makes it one. */
__attribute__((always_inline)) static inline void
set_qdd(sim_ws *w, const int nc, double gG[1 + EVA_MAX_BODIES][EVA_MAX_BODIES], const double *z)
{
    int i, k;
    for (i = 0; i < nc; i++)
        w->qdd[w->cmp[i]] = z[i];
#pragma GCC unroll 3
    for (k = 0; k < 3; k++) {
        double x = gG[0][k];
        for (i = 0; i < nc; i++)
            x += gG[1 + i][k] * z[i];
        w->qdd[w->drv[k]] = x;
    }
}

/* The reduced system of the mixed problem at t (mixed_eval): the driven
 * joints solved, the nc x nc matrix in w->sys (in a3 instead when a3 is
 * given and nc is 3), its right-hand side in z, g and G in gG, the bias
 * forces in h. Returns 0 or -1 after sim_set_failure. */
static int mixed_system(sim_ws *w, double t, const double *qc, const double *qdc, double *z,
                        double gG[1 + EVA_MAX_BODIES][EVA_MAX_BODIES], double *h,
                        double (*a3)[3])
{
    double J[3 * EVA_MAX_BODIES], v[3], a[3];
    double rhs3[1 + EVA_MAX_BODIES][3];            /* right-hand sides for g, then G */
    ik_base was;                                   /* the arm's base before the move */
    const ik_base *moved = NULL;
    kin_vel kv;
    kin_acc ka;
    int i, k, nq = w->nq, nc = w->nc;

    assert(w->nd == 3); /* classify(): compliant runs have three driven joints */
    if (w->arm_rides && w->ik.base >= 0) {
        ik_base_save(&w->ik, &w->kp, &was);
        moved = &was;
    }
    for (i = 0; i < nc; i++) {
        w->q[w->cmp[i]] = qc[i];
        w->qd[w->cmp[i]] = qdc[i];
    }
    /* The compliant angles moved the legs and the arm's base. The arm
     * rides on its base: the legs' positions anew, then the arm in closed
     * form in its base's frame, where its positions from the last
     * evaluation still hold (it keeps the side the arm bends to), and its
     * positions once, at the solution: one sincos per pin in all. (A
     * compliant joint within the arm: every body anew, then the arm.)
     * Where Newton has to take over, it starts from a prediction only
     * while the arm is well conditioned: near a singularity the rates grow
     * without bound and a prediction could carry the arm across to the
     * other posture that reaches the same target. */
    if (w->arm_rides)
        kin_positions_bodies(w->m, w->q, w->moved, &w->kp);
    else
        kin_positions(w->m, w->q, &w->kp);
    traj_motion_eval(&w->tr, t, w->target, v, a);
    if (sim_solve_driven(w, t, v, J, w->cond > MIXED_PREDICT_COND, moved) != 0)
        return -1;
    w->t_prev = t;

    /* Bias forces h = ID(q, qd, 0) and the mass matrix. The accelerations
     * at qdd = 0 give both h and the endpoint's Jdot qd. */
    kin_motion_acc(w->m, &w->kp, w->qd, NULL, &kv, &ka); /* no c.m. velocity needed */
    dyn_mass_bias_from(w->m, &w->kp, &ka, w->M, h);       /* one inward pass for both */

    /* The constraint: g and G, all with the arm's one factorisation. */
    rhs3[0][0] = a[0] - ka.acc[w->endpoint][0];
    rhs3[0][1] = a[1] - ka.acc[w->endpoint][1];
    rhs3[0][2] = a[2];
    for (i = 0; i < nc; i++) {
        int c = w->cmp[i];
#pragma GCC unroll 3
        for (k = 0; k < 3; k++)
            rhs3[1 + i][k] = -J[k * nq + c];
    }
    if (ik_fsolve_n(&w->ik, &w->fac, 1 + nc, (const double(*)[3])rhs3, gG) != 0)
        goto singular;

    /* The compliant rows, reduced: three compliant joints (the legs) with
     * the loops' sizes known, so that they unroll; any other count the
     * same operations with its own. */
    {
        const double(*g)[EVA_MAX_BODIES] = (const double(*)[EVA_MAX_BODIES])gG;
        if (nc == 3 && a3)
            reduce_rows(w, 3, z, g, h, a3[0], 3);
        else if (nc == 3)
            reduce_rows(w, 3, z, g, h, w->sys[0], EVA_MAX_BODIES);
        else
            reduce_rows(w, nc, z, g, h, w->sys[0], EVA_MAX_BODIES);
    }
    return 0;

singular:
    sim_fail_singular(w, t);
    return -1;
}

/* tau = M qdd + h, each tau_i summed over j in order. M is symmetric
 * (mass_fill writes both halves from one value), so row i's entries are
 * column i's: two rows at a time are two adjacent entries of each column
 * (SSE2 lanes, each lane the scalar sum's operations). */
static void torques(sim_ws *w, const double *h)
{
    const double *M = w->M, *qdd = w->qdd;
    int i, j, nq = w->nq;
    for (i = 0; i + 1 < nq; i += 2) {
        __m128d tq = _mm_loadu_pd(h + i);
        for (j = 0; j < nq; j++)
            tq = _mm_add_pd(tq, _mm_mul_pd(_mm_loadu_pd(M + j * nq + i), _mm_set1_pd(qdd[j])));
        _mm_storeu_pd(w->tau + i, tq);
    }
    for (; i < nq; i++) {
        double tq = h[i];
        for (j = 0; j < nq; j++)
            tq += M[i * nq + j] * qdd[j];
        w->tau[i] = tq;
    }
}

/* The mixed problem of a compliant run at time t for compliant angles qc
 * and rates qdc: driven joints from the constraint, then the accelerations
 * of the active joints (compliant C, driven D; fixed joints are locked) from
 *   M_CC qdd_C + M_CD qdd_D = tau_spring - h_C    compliant rows of the equations of motion
 *   J_C  qdd_C + J_D  qdd_D = a - Jdot qd         endpoint acceleration
 * This is the full system [M_AA -S_D; J_A 0] in (qdd_A, tau_D) without its
 * driven rows: they are the only ones holding the unknown driven torques,
 * so they fix nothing but those torques, which the caller takes from
 * inverse dynamics afterwards. With J_D square (three driven joints) the
 * constraint gives
 *   qdd_D = g + G qdd_C,   J_D g = a - Jdot qd,   J_D G = -J_C,
 * (solved with the rates' factorisation of the arm, w->fac) and
 * the compliant rows become the nc x nc system
 *   (M_CC + M_CD G) qdd_C = tau_spring - h_C - M_CD g,
 * solved by SUNDIALS' dense LU (written out for nc = 3: ik_lu3). With
 * want_tau, every joint's torque too (an output sample); CVODE's
 * right-hand sides need the accelerations alone. Returns 0 or -1 after sim_set_failure. */
static int mixed_eval(sim_ws *w, double t, const double *qc, const double *qdc, int want_tau)
{
    double gG[1 + EVA_MAX_BODIES][EVA_MAX_BODIES]; /* g, then the columns of G */
    double *cols[EVA_MAX_BODIES], z[EVA_MAX_BODIES], h[EVA_MAX_BODIES];
    double a3[3][3]; /* the reduced system of three compliant joints (columns) */
    sunindextype piv[EVA_MAX_BODIES];
    int j, nc = w->nc;

    if (mixed_system(w, t, qc, qdc, z, gG, h, a3) != 0)
        return -1;
    if (nc == 3) {
        /* three compliant joints (the legs): the written-out 3x3 LU (the
         * library's pivots and factors; its solve multiplies by 1/pivot) */
        ik_lu3 f;
        if (ik_lu3_factor((const double(*)[3])a3, &f) == 0.0)
            goto singular;
        ik_lu3_solve(&f, z);
    } else {
        for (j = 0; j < nc; j++)
            cols[j] = w->sys[j];
        if (SUNDlsMat_denseGETRF(cols, nc, nc, piv) != 0)
            goto singular;
        SUNDlsMat_denseGETRS(cols, nc, piv, z);
    }
    if (nc == 3)
        set_qdd(w, 3, gG, z);
    else
        set_qdd(w, nc, gG, z);
    /* Every joint's torque, tau = M qdd + h: inverse dynamics, linear in
     * qdd, from the pieces already at hand. */
    if (want_tau)
        torques(w, h);
    return 0;

singular:
    sim_fail_singular(w, t);
    return -1;
}

/* Largest error (rad/s^2) the solver's tolerances may give a compliant
 * joint's acceleration, above which a run is refused. The solver holds
 * each angle to about atol + rtol|q| and each rate to atol, so a joint's
 * spring and damper (the suit's included) give their torque only to
 * k (atol + rtol|q|) + c atol (the stiffness bound keeps that within 1
 * N*m, scn_spring_bounds); over the inertia the compliant joints move
 * (the inverse of the reduced system) that is an error of acceleration. A
 * joint that moves next to no inertia turns it into anything: with every
 * mass and inertia scaled by 1e-8 (a 0.8 ug astronaut) the estimate is 190
 * rad/s^2 and the accelerations came out up to 71 deg/s^2 off those of
 * mode = fixed, which such light legs must match (angles and torques
 * agreed to 1e-7). The estimate is pessimistic (scaled by 1e-6: 1.9 rad/s^2
 * estimated, 0.4 deg/s^2 seen); the shipped astronaut stays under 1.5
 * rad/s^2 even with every leg spring at its bound. */
#define SIM_ACC_ERR_MAX 10.0

/* The inertia each compliant joint moves at the start (the reduced system
 * of the mixed problem, the driven joints holding the path), checked
 * before the run: a singular system (a massless model) cannot be
 * integrated at all, and one so light that the solver's tolerances leave
 * its accelerations uncertain by more than SIM_ACC_ERR_MAX gives no
 * meaningful accelerations. The workspace is left as it was. Returns 0 or
 * -1 with diag at the joint's mode key. */
int sim_check_inertia(sim_ws *w, eva_diag *d)
{
    double qc[EVA_MAX_BODIES] = {0}, qdc[EVA_MAX_BODIES] = {0}, z[EVA_MAX_BODIES];
    double h[EVA_MAX_BODIES];
    double gG[1 + EVA_MAX_BODIES][EVA_MAX_BODIES], inv[EVA_MAX_BODIES][EVA_MAX_BODIES];
    double *cols[EVA_MAX_BODIES], worst = 0.0;
    sunindextype piv[EVA_MAX_BODIES];
    void *save = malloc(SIM_WS_STATE); /* the state; the scratch need not be kept */
    int i, j, nc = w->nc, bad = -1, singular = 0, rc = 0;
    if (!save)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    memcpy(save, w, SIM_WS_STATE);
    for (i = 0; i < nc; i++)
        qc[i] = w->q0[w->cmp[i]];
    if (mixed_system(w, 0.0, qc, qdc, z, gG, h, NULL) != 0)
        goto out; /* the arm cannot hold the start: the run reports it */
    for (j = 0; j < nc; j++)
        cols[j] = w->sys[j];
    j = (int)SUNDlsMat_denseGETRF(cols, nc, nc, piv);
    if (j != 0) {
        bad = w->cmp[j - 1]; /* its column depends on the ones before */
        singular = 1;
    }
    for (i = 0; !singular && i < nc; i++) {
        memset(inv[i], 0, sizeof inv[i]);
        inv[i][i] = 1.0;
        SUNDlsMat_denseGETRS(cols, nc, piv, inv[i]); /* column i of the inverse */
    }
    /* joint i's acceleration error from every compliant joint's torque
     * error (spring and damper, the suit's included) */
    for (i = 0; !singular && i < nc; i++) {
        double acc = 0.0;
        for (j = 0; j < nc; j++) {
            int c = w->cmp[j];
            double q = fmax(fabs(w->q0[c]), fabs(w->rest[c]));
            acc += fabs(inv[j][i]) *
                   ((w->kk[c] + w->suit[c].stiffness) * (w->task->atol + w->task->rtol * q) +
                    (w->cc[c] + w->suit[c].hysteresis / SUIT_OMEGA0) * w->task->atol);
        }
        if (!isfinite(inv[i][i]) || !(inv[i][i] > 0.0)) {
            bad = w->cmp[i];
            singular = 1;
        } else if (!(acc <= worst)) {
            worst = acc;
            if (acc > SIM_ACC_ERR_MAX)
                bad = w->cmp[i];
        }
    }
    if (bad >= 0) {
        const eva_task_joint *tj = &w->task->joint[bad];
        int line = tj->mode_at.line, col = tj->mode_at.col, at = -1;
        const char *model = w->m->path[0] ? w->m->path : "built from [crew]";
        for (i = 0; i < nc; i++)
            if (w->cmp[i] == bad)
                at = i;
        if (singular)
            rc = eva_diag_set(d, w->task->file, line, col,
                              "key 'joint.%s.mode': compliant, but what joint '%s' moves has no "
                              "mass or inertia (model %.150s), so its equation of motion has "
                              "no acceleration to solve for; give the bodies mass or use "
                              "mode = fixed", tj->name, tj->name, model);
        else
            rc = eva_diag_set(d, w->task->file, line, col,
                              "key 'joint.%s.mode': compliant, but joint '%s' moves only %.3g "
                              "kg*m^2 (model %.150s), so the solver gives its acceleration "
                              "only to %.2g rad/s^2 (over %g); give the bodies real masses or "
                              "use mode = fixed", tj->name, tj->name,
                              1.0 / inv[at][at], model, worst, SIM_ACC_ERR_MAX);
    }
out:
    memcpy(w, save, SIM_WS_STATE);
    free(save);
    return rc;
}

/* A right-hand side failed: remember why in rhs_fail_*, clear the run's
 * failure, and return 1 so that CVODE retries with a smaller step; the
 * reason is reported only if CVODE gives up. */
static int defer_failure(sim_ws *w)
{
    w->rhs_fail_t = w->fail_t;
    w->rhs_fail_joint = w->fail_joint;
    w->rhs_fail_kind = w->fail_kind;
    memcpy(w->rhs_fail_reason, w->fail_reason, sizeof w->fail_reason);
    w->fail_reason[0] = '\0';
    return 1;
}

/* CVODE right-hand side: y = [qc, qdc], ydot = [qdc, qddc]. */
static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    sim_ws *w = user;
    const double *yy = N_VGetArrayPointer(y);
    double *yd = N_VGetArrayPointer(ydot);
    int i, nc = w->nc;
    if (mixed_eval(w, t, yy, yy + nc, 0) != 0) {
        return defer_failure(w);
    }
    for (i = 0; i < nc; i++) {
        yd[i] = yy[nc + i];
        yd[nc + i] = w->qdd[w->cmp[i]];
    }
    return 0;
}

/* Redundant arms (more than three driven joints, no compliant joint) move
 * by resolved rates, the minimum-norm joint rates
 *   qd_D = J^+ w,   w = v + K e,   e = target - pose,
 * integrated by CVODE (K pulls any drift back onto the path). The
 * accelerations are the exact time derivative of that law:
 *   qdd_D = J^+ (wdot - Jdot qd - J_D z) + z,   z = W^-1 Jdot_D^T y,
 * y = (J_D W^-1 J_D^T)^-1 w (W the joint weights, J^+ weighted alike), wdot = a + K (v - J qd); this keeps angles, rates and
 * accelerations consistent, so the power balance holds. */
#define RR_GAIN 10.0 /* 1/s, drift feedback */

/* State at time t for driven angles qdrv: qd, and qdd when want_acc. */
static int resolved_rate_eval(sim_ws *w, double t, const double *qdrv, int want_acc)
{
    double J[3 * EVA_MAX_BODIES], Jd[3 * EVA_MAX_BODIES], v[3], a[3], e[3], ww[3];
    double x[EVA_MAX_BODIES], y[3], z[EVA_MAX_BODIES], jdq[3], b[3], u[EVA_MAX_BODIES];
    int i, r, nq = w->nq, nd = w->nd;
    kin_vel kv;
    for (i = 0; i < nd; i++)
        w->q[w->drv[i]] = qdrv[i];
    kin_positions(w->m, w->q, &w->kp);
    kin_body_pose(&w->kp, w->endpoint, w->pose);
    traj_motion_eval(&w->tr, t, w->target, v, a);
    for (r = 0; r < 3; r++)
        e[r] = r == 2 ? kin_wrap(w->target[2] - w->pose[2]) : w->target[r] - w->pose[r];
    if (fabs(e[0]) + fabs(e[1]) > 1e-3 * w->ik.len + 1e-6 || fabs(e[2]) > 1e-3) {
        sim_set_failure(w, SIM_FAIL_DRIFT, t, ik_singular_joint(w->m, &w->ik, w->q),
                    "the redundant arm drifted off the path (target out of reach?)");
        return -1;
    }
    for (r = 0; r < 3; r++)
        ww[r] = v[r] + RR_GAIN * e[r];
    kin_jacobian(w->m, &w->kp, w->endpoint, J);
    if (ik_lsolve_dual(&w->ik, J, nq, ww, x, y) != 0) {
        sim_fail_singular(w, t);
        return -1;
    }
    for (i = 0; i < nd; i++)
        w->qd[w->drv[i]] = x[i];
    if (!want_acc)
        return 0;
    kin_velocities(w->m, &w->kp, w->qd, &kv);
    kin_jacobian_dot(w->m, &w->kp, &kv, w->endpoint, Jd);
    for (r = 0; r < 3; r++) {
        double jq = 0.0;
        jdq[r] = 0.0;
        for (i = 0; i < nq; i++) {
            jq += J[r * nq + i] * w->qd[i];
            jdq[r] += Jd[r * nq + i] * w->qd[i];
        }
        b[r] = a[r] + RR_GAIN * (v[r] - jq) - jdq[r];
    }
    for (i = 0; i < nd; i++) {
        int c = w->drv[i];
        double wi = w->ik.wscale[i] * w->ik.wscale[i]; /* 1/weight: z = W^-1 Jdot_D^T y */
        z[i] = (Jd[c] * y[0] + Jd[nq + c] * y[1] + Jd[2 * nq + c] * y[2]) * wi;
    }
    for (r = 0; r < 3; r++)
        for (i = 0; i < nd; i++)
            b[r] -= J[r * nq + w->drv[i]] * z[i];
    if (ik_lsolve(&w->ik, J, nq, b, u, NULL) != 0) {
        sim_fail_singular(w, t);
        return -1;
    }
    for (i = 0; i < nd; i++)
        w->qdd[w->drv[i]] = u[i] + z[i];
    return 0;
}

static int rr_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    sim_ws *w = user;
    const double *yy = N_VGetArrayPointer(y);
    double *yd = N_VGetArrayPointer(ydot);
    int i;
    if (resolved_rate_eval(w, t, yy, 0) != 0) {
        return defer_failure(w);
    }
    for (i = 0; i < w->nd; i++)
        yd[i] = w->qd[w->drv[i]];
    return 0;
}

/* Jacobian of the right-hand side for CVODE's Newton iteration, by forward
 * differences of rhs() (or rr_rhs()). CVODE's own difference quotients
 * scale each increment by the absolute tolerance when a component is near
 * zero, and the legs start at rest: with atol = 1e-10 the rate increments
 * fell to 1e-21, below the rounding of the accelerations, the damping
 * columns came out zero and the run converged to a wrong solution (1% off
 * after 10 ms, then an error-test failure). Here each increment is
 * sqrt(eps) times the component or its natural unit (1 rad, 1 rad/s),
 * whichever is larger. */
static int fd_jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix Jac, void *user,
                       N_Vector tmp1, N_Vector tmp2, N_Vector tmp3)
{
    sim_ws *w = user;
    double *yy = N_VGetArrayPointer(y);
    const double *f0 = N_VGetArrayPointer(fy), *f1 = N_VGetArrayPointer(tmp1);
    sunindextype n = N_VGetLength(y), i, j;
    (void)tmp2;
    (void)tmp3;
    for (j = 0; j < n; j++) {
        double save = yy[j], inc = SIM_SQRT_EPS * (fabs(save) > 1.0 ? fabs(save) : 1.0);
        double *col = SUNDenseMatrix_Column(Jac, j);
        int rc;
        yy[j] = save + inc;
        inc = yy[j] - save; /* the increment actually represented */
        rc = w->nc > 0 ? rhs(t, y, tmp1, user) : rr_rhs(t, y, tmp1, user);
        yy[j] = save;
        if (rc != 0)
            return rc; /* recoverable: CVODE retries with a smaller step */
        for (i = 0; i < n; i++)
            col[i] = (f1[i] - f0[i]) / inc;
    }
    return 0;
}

/* State at time t from the integrator's vector: mixed (compliant) or
 * resolved-rate (redundant) evaluation, accelerations and torques
 * included. */
static int integrated_eval(sim_ws *w, double t, const double *yy)
{
    if (w->nc > 0)
        return mixed_eval(w, t, yy, yy + w->nc, 1);
    if (resolved_rate_eval(w, t, yy, 1) != 0)
        return -1;
    dyn_inverse_at(w->m, &w->kp, w->qd, w->qdd, w->tau);
    return 0;
}

/* CVODE reports errors through this instead of printing them: the run's
 * failure record carries the message. */
static void cvode_error(int code, const char *module, const char *function, char *msg,
                        void *user)
{
    sim_ws *w = user;
    (void)code;
    (void)module;
    (void)function;
    snprintf(w->cvode_msg, sizeof w->cvode_msg, "%s", msg);
}

/* Either right-hand side, by the kind of run: one function, so that the
 * CVODE memory made for one kind serves the next run of the other. */
static int any_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    const sim_ws *w = user;
    return w->nc > 0 ? rhs(t, y, ydot, user) : rr_rhs(t, y, ydot, user);
}

/* Release the CVODE memory, vectors, matrix and solver (not the context). */
void sim_cvode_release(sim_data *sd)
{
    if (sd->cv)
        CVodeFree(&sd->cv);
    if (sd->ls)
        SUNLinSolFree(sd->ls);
    if (sd->A)
        SUNMatDestroy(sd->A);
    if (sd->y)
        N_VDestroy(sd->y);
    sd->cv = NULL;
    sd->ls = NULL;
    sd->A = NULL;
    sd->y = NULL;
    sd->ny = 0;
}

/* The state vector for ny unknowns: kept from the last run when it has the
 * same length, else made anew (with the CVODE memory, which is tied to the
 * length). Returns it, or NULL after sim_set_failure. */
static N_Vector cvode_vector(sim_data *sd, int ny)
{
    if (!sd->ctx && SUNContext_Create(NULL, &sd->ctx) != 0) {
        sd->ctx = NULL;
        sim_set_failure(&sd->w, SIM_FAIL_SETUP, 0.0, -1, "cannot create the SUNDIALS context");
        return NULL;
    }
    if (sd->y && sd->ny == ny)
        return sd->y;
    sim_cvode_release(sd);
    sd->y = N_VNew_Serial(ny, sd->ctx);
    if (!sd->y) {
        sim_set_failure(&sd->w, SIM_FAIL_SETUP, 0.0, -1, "out of memory");
        return NULL;
    }
    N_VEnableFusedOps_Serial(sd->y, SUNTRUE);
    cvv_install(sd->y); /* the hot vector kernels, compiled here (cvvec.h) */
    return sd->y;
}

/* CVODE at t0 from the state in sd->y: CVodeReInit of the memory kept from
 * the last run of the same size (counters, history and step size start
 * afresh, the allocations stay), or a new memory with its linear
 * solver. Then this run's tolerances and end. Returns 0 or -1 after
 * set_failure. */
static int cvode_start(sim_data *sd, double t0, double tend)
{
    sim_ws *w = &sd->w;
    int ny = (int)N_VGetLength(sd->y);
    if (sd->cv && sd->ny == ny) {
        if (CVodeReInit(sd->cv, t0, sd->y) != CV_SUCCESS) {
            sim_set_failure(w, SIM_FAIL_SETUP, 0.0, -1, "cannot set up the CVODE integrator");
            return -1;
        }
    } else {
        /* BDF with Newton iteration on a dense Jacobian (ny is at most
         * twice the joints). The legs are mildly stiff: damping over the
         * small effective inertia the arm constraint leaves gives modes
         * near -35 1/s, where Adams at high order is held to
         * sub-millisecond steps by stability (40,000 steps of 0.8 ms were
         * seen on a 38 s run); BDF takes the steps accuracy asks for. */
        sd->cv = CVodeCreate(CV_BDF, sd->ctx);
        if (!sd->cv || CVodeInit(sd->cv, any_rhs, t0, sd->y) != CV_SUCCESS ||
            CVodeSetUserData(sd->cv, w) != CV_SUCCESS ||
            CVodeSetErrHandlerFn(sd->cv, cvode_error, w) != CV_SUCCESS) {
            sim_set_failure(w, SIM_FAIL_SETUP, 0.0, -1, "cannot set up the CVODE integrator");
            return -1;
        }
        sd->A = SUNDenseMatrix(ny, ny, sd->ctx);
        /* The Newton systems by their Schur complement (cvlin.h), any
         * other matrix by SUNDIALS' dense LU. */
        sd->ls = sd->A ? cvlin_new(sd->y, sd->A, sd->ctx) : NULL;
        if (!sd->ls || CVodeSetLinearSolver(sd->cv, sd->ls, sd->A) != CV_SUCCESS ||
            CVodeSetJacFn(sd->cv, fd_jacobian) != CV_SUCCESS) {
            sim_set_failure(w, SIM_FAIL_SETUP, 0.0, -1, "cannot set up the CVODE linear solver");
            return -1;
        }
        sd->ny = ny;
    }
    if (CVodeSStolerances(sd->cv, w->task->rtol, w->task->atol) != CV_SUCCESS ||
        CVodeSetStopTime(sd->cv, tend) != CV_SUCCESS) {
        sim_set_failure(w, SIM_FAIL_SETUP, 0.0, -1, "cannot set up the CVODE integrator");
        return -1;
    }
    return 0;
}

/* Stage: an integrated run (compliant joints, or a redundant arm), CVODE
 * between output samples. */
void sim_run_integrated(sim_data *sd, eva_result *r, long n)
{
    sim_ws *w = &sd->w;
    N_Vector y;
    void *cv;
    double *yy, t0 = 0.0, tn = t0; /* s, the end of CVODE's last step */
    int i, nc = w->nc, ny = nc > 0 ? 2 * nc : w->nd;
    long k;

    /* Initial state: compliant joints at start, at rest; the t = 0 sample. */
    y = cvode_vector(sd, ny);
    if (!y)
        return;
    yy = N_VGetArrayPointer(y);
    for (i = 0; i < nc; i++) {
        yy[i] = w->q0[w->cmp[i]];
        yy[nc + i] = 0.0;
    }
    for (i = 0; nc == 0 && i < w->nd; i++)
        yy[i] = w->q0[w->drv[i]];
    if (integrated_eval(w, t0, yy) != 0 || sim_store(w, r, t0) != 0)
        return;
    if (cvode_start(sd, t0, r->duration) != 0) {
        sim_cvode_release(sd); /* half made: the next run starts afresh */
        return;
    }
    cv = sd->cv;

    for (k = 1; k < n; k++) {
        double t = sim_sample_time(w->task, r->duration, k, n), tret = 0.0;
        long used = 0;
        int flag;
        if (t <= tn) {
            /* Within the step CVODE took last (samples come several to a
             * step): what CVode in CV_NORMAL mode returns for such a t is
             * CVodeGetDky's interpolation, asked for here without its
             * stopping tests and the step budget's calls. */
            flag = CVodeGetDky(cv, t, 0, y);
            tret = t;
        } else {
            /* The whole run shares one step budget, so that a stiff joint
             * fails in seconds instead of grinding through every sample. */
            CVodeGetNumSteps(cv, &used);
            CVodeSetMaxNumSteps(cv, SIM_MAX_STEPS - used < 200000 ? SIM_MAX_STEPS - used
                                                                  : 200000);
            flag = CVode(cv, t, y, &tret, CV_NORMAL);
            if (flag >= 0)
                CVodeGetCurrentTime(cv, &tn); /* where the last step ended */
        }
        if (flag == CV_TOO_MUCH_WORK && CVodeGetNumSteps(cv, &used) == CV_SUCCESS &&
            used >= SIM_MAX_STEPS && !w->rhs_fail_reason[0]) {
            sim_set_failure(w, SIM_FAIL_STEPS, tret, -1,
                        "integrator failure: more than " SIM_MAX_STEPS_TEXT " steps (a very "
                        "long run or stiff joints: shorten the run, lower stiffness or "
                        "damping, or raise solver.rtol)");
            break;
        }
        if (flag < 0) {
            char why[160];
            int rhs_flag = flag == CV_RHSFUNC_FAIL || flag == CV_FIRST_RHSFUNC_ERR ||
                           flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR;
            int near_singular = w->nc > 0 && w->cond < MIXED_PREDICT_COND;
            if (w->rhs_fail_reason[0] && (rhs_flag || !near_singular)) {
                /* CVODE gave up because the constraint could not be met
                 * (it says so), or its iteration failed on trial states
                 * that break it away from a singular arm. */
                sim_set_failure(w, w->rhs_fail_kind, w->rhs_fail_t, w->rhs_fail_joint,
                            w->rhs_fail_reason);
            } else if (near_singular) {
                /* The integrator gave up (too many steps, or its Newton
                 * iteration failing, trial states out of reach among them)
                 * where the arm is close to singular: the accelerations it
                 * needs to hold the path grow without bound there (the
                 * legs take them up), which is the cause. */
                sim_set_failure(w, SIM_FAIL_SINGULAR, tret, ik_singular_joint(w->m, &w->ik, w->q),
                            "the arm nears a singular posture: the accelerations that hold "
                            "the path grow without bound");
            } else {
                char *flagname = CVodeGetReturnFlagName(flag); /* malloc'd by CVODE */
                snprintf(why, sizeof why, "integrator failure (%s%s%.100s)",
                         flagname ? flagname : "?", w->cvode_msg[0] ? ": " : "",
                         w->cvode_msg);
                free(flagname);
                sim_set_failure(w, SIM_FAIL_INTEGRATOR, tret, -1, why);
            }
            break;
        }
        w->rhs_fail_reason[0] = '\0';
        /* The output sample: the exact constraint at t, then torques. */
        if (integrated_eval(w, t, yy) != 0)
            break;
        if (sim_store(w, r, t) != 0 || sim_stop_requested(w, t))
            break;
    }
    {
        long steps = 0, nfe = 0;
        CVodeGetNumSteps(cv, &steps);
        CVodeGetNumRhsEvals(cv, &nfe);
        r->steps = steps;
        r->rhs_evals = nfe;
    }
}

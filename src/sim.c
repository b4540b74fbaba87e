/* sim.c — kinematic and compliant runs of a compiled task.
 *
 * A run is a list of stages: classify the joints, find the start pose and
 * the path, then for each output sample either solve the arm kinematically
 * (no compliant joint) or integrate the compliant joints with CVODE while
 * the driven joints follow the endpoint constraint exactly. Every sample
 * ends with inverse dynamics for all joints, so each torque — driven,
 * spring, or what holding a fixed joint takes — comes from the equations
 * of motion (Kane's passes, or M qdd + h where a compliant evaluation has
 * M and h already).
 *
 * This file holds the stages and the kinematic runs; the integrated runs
 * (compliant joints, redundant arms: CVODE) are in sim_integrate.c, the
 * workspace they share in sim_impl.h. The workspace is allocated once per
 * run; nothing in the per-sample or right-hand-side path allocates.
 */
#include "sim_impl.h"

#include <assert.h>
#include <emmintrin.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

#include "muscle.h"
#include "text.h"

void sim_result_init(eva_result *r)
{
    memset(r, 0, sizeof *r);
    r->fail_joint = -1;
}

void sim_result_free(eva_result *r)
{
    free(r->t);
    sim_result_init(r);
}

#define SIM_HUGE_PAGE ((size_t)2 << 20) /* bytes, a transparent huge page (x86-64) */

/* A block for the samples. Long runs (a million samples are some 200 MB)
 * spent more time in the kernel's page faults, one per 4 kB touched, than
 * in their sampling: blocks of several huge pages are aligned to one and
 * asked to be backed by huge pages (a hint; the kernel may refuse). */
static void *block_alloc(size_t bytes)
{
    void *p = NULL;
    if (bytes < 4 * SIM_HUGE_PAGE)
        return malloc(bytes);
    if (posix_memalign(&p, SIM_HUGE_PAGE, bytes) != 0)
        return NULL;
#ifdef MADV_HUGEPAGE
    (void)madvise(p, bytes - bytes % SIM_HUGE_PAGE, MADV_HUGEPAGE);
#endif
    return p;
}

/* Allocate the result for n samples of nq joints (one block). A result
 * that is too small for the next run grows to twice its size at least: a
 * sweep whose cells get longer (a period axis) would otherwise make a new
 * block, and fault in its pages anew, at every step of that axis. */
static int result_alloc(eva_result *r, int nq, long n)
{
    size_t per = (size_t)(1 + 8 * nq + 6);
    if (r->t && r->cap >= n && r->nq == nq) {
        r->n = 0;
        return 0;
    }
    if (r->t && r->nq == nq && n < 2L * r->cap)
        n = 2L * r->cap < (long)EVA_MAX_SAMPLES ? 2L * r->cap : (long)EVA_MAX_SAMPLES;
    free(r->t);
    r->t = block_alloc(sizeof(double) * per * (size_t)n);
    if (!r->t) {
        sim_result_init(r);
        return -1;
    }
    r->cap = (int)n;
    r->nq = nq;
    r->q = r->t + n;
    r->qd = r->q + (size_t)n * nq;
    r->qdd = r->qd + (size_t)n * nq;
    r->tau = r->qdd + (size_t)n * nq;
    r->pose = r->tau + (size_t)n * nq;
    r->target = r->pose + (size_t)n * 3;
    r->suit = r->target + (size_t)n * 3;
    r->muscle = r->suit + (size_t)n * nq;
    r->strength_lo = r->muscle + (size_t)n * nq;
    r->strength_hi = r->strength_lo + (size_t)n * nq;
    r->n = 0;
    return 0;
}

/* The segment path of a task from the start pose. */
static int path_motion(traj_motion *tm, const eva_task *t, const double start[3], eva_diag *d)
{
    tm->is_path = 1;
    if (path_init(&tm->path, t->seg, t->nseg, start) != 0)
        return eva_diag_set(d, t->file, 0, 0, "the path's segments cannot be laid out");
    return 0;
}

/* A run longer than EVA_MAX_SAMPLES samples: the exact count, and the key
 * that made it long, at its place in the file when it came from there
 * (revolutions when there are several, else the output step). */
static int too_many_samples(const eva_task *t, double T, double need, eva_diag *d)
{
    char count[48];
    if (need < 1e15)
        snprintf(count, sizeof count, "%.0f", need);
    else
        snprintf(count, sizeof count, "%.3g", need);
    if (!t->is_path && t->circle.revolutions > 1)
        return eva_diag_set(d, t->file, t->revolutions_at.line, t->revolutions_at.col,
                            "trajectory.revolutions = %g makes a run of %g s, which at "
                            "output.step %g s needs %s samples; the limit is %ld (fewer "
                            "revolutions or a larger output.step)",
                            t->circle.revolutions, T, t->step, count, (long)EVA_MAX_SAMPLES);
    return eva_diag_set(d, t->file, t->step_at.line, t->step_at.col,
                        "a run of %g s at output.step %g s needs %s samples; the limit is %ld "
                        "(raise output.step)",
                        T, t->step, count, (long)EVA_MAX_SAMPLES);
}

/* The count, with the path laid out in the workspace w's motion (scratch
 * here: a run rewrites it after counting). */
static long sample_count(sim_ws *w, const eva_task *t, double *duration, eva_diag *d)
{
    traj_motion *tm = &w->tr;
    traj_circle *tr = &tm->circle;
    const double zero[3] = {0, 0, 0};
    double T, k, need;
    long n;
    if (t->is_path) {
        if (!(t->step > 0))
            return eva_diag_set(d, t->file, 0, 0, "output step must be positive");
        if (path_motion(tm, t, zero, d) != 0)
            return -1;
    } else if (!(t->circle.period > 0) || !(t->circle.revolutions > 0) || !(t->step > 0))
        return eva_diag_set(d, t->file, 0, 0,
                            "period, revolutions and output step must be positive");
    else if ((tm->is_path = 0, traj_init(tr, &t->circle, zero)) != 0)
        return eva_diag_set(d, t->file, 0, 0,
                            "trajectory.ramp of %g s covers more than the %g revolutions "
                            "(the ramp alone takes ramp/(2*period) revolutions)",
                            t->circle.ramp, t->circle.revolutions);
    T = traj_motion_duration(tm);
    k = floor(T / t->step + 1e-9);
    need = k + 1;
    if (isfinite(k) && T - k * t->step > 1e-9 * (T > 1 ? T : 1))
        need++; /* last sample at the end time itself */
    if (!isfinite(need) || need > (double)EVA_MAX_SAMPLES)
        return too_many_samples(t, T, need, d);
    n = (long)need;
    if (duration)
        *duration = T;
    return n;
}

long sim_sample_count(sim_data *sd, const eva_task *t, double *duration, eva_diag *d)
{
    long n;
    if (sd)
        return sample_count(&sd->w, t, duration, d);
    /* no run data given: a workspace for this call (the path is too large
     * for a caller's stack) */
    sd = sim_data_new();
    if (!sd)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    n = sample_count(&sd->w, t, duration, d);
    sim_data_free(sd);
    return n;
}

double sim_sample_time(const eva_task *t, double T, long i, long n)
{
    return i == n - 1 ? T : (double)i * t->step;
}

/* Names of the given coordinates, comma separated. */
static void joint_list(const eva_task *t, const int *idx, int n, char *buf, size_t len)
{
    size_t used = 0;
    int i;
    buf[0] = '\0';
    for (i = 0; i < n && used + 2 < len; i++)
        used += (size_t)snprintf(buf + used, len - used, "%s%s", i ? ", " : "",
                                 t->joint[idx[i]].name);
    if (n == 0)
        snprintf(buf, len, "none");
}

/* Stage: classify joints and check the task can run on the model. */
static int classify(sim_ws *w, const eva_model *m, const eva_task *t, eva_diag *d)
{
    char names[512];
    int i;
    memset(w, 0, SIM_WS_STATE); /* the scratch is written before it is read */
    w->m = m;
    w->task = t;
    w->nq = m->nq;
    w->fail_joint = -1;
    assert(t->nq == m->nq); /* compiled against this model */
    w->endpoint = t->endpoint;
    for (i = 0; i < m->nq; i++) {
        const eva_task_joint *j = &t->joint[i];
        if (j->mode == EVA_MODE_DRIVEN) {
            if (!(m->body[w->endpoint].qmask & ((uint64_t)1 << i)))
                return eva_diag_set(d, t->file, j->line, 0,
                                    "joint '%s' is driven but does not move the endpoint '%s'; "
                                    "only joints between ground and the endpoint can drive it",
                                    j->name, m->body[w->endpoint].name);
            w->drv[w->nd++] = i;
            w->jmask |= (uint64_t)1 << i;
        } else if (j->mode == EVA_MODE_COMPLIANT) {
            w->cmp[w->nc++] = i;
            w->jmask |= (uint64_t)1 << i;
        }
    }
    joint_list(t, w->drv, w->nd, names, sizeof names);
    if (w->nd < 3)
        return eva_diag_set(d, t->file, 0, 0,
                            "the endpoint pose (x, y, angle) needs at least three driven joints; "
                            "driven now: %s", names);
    if (w->nc > 0 && w->nd != 3)
        return eva_diag_set(d, t->file, 0, 0,
                            "a run with compliant joints needs exactly three driven joints "
                            "(the redundant case has no unique motion); driven now: %s", names);
    return 0;
}

/* Which bodies a change of the compliant angles moves apart from the arm
 * (w->moved), and whether it moves the arm only with the arm's base (no
 * compliant joint within the arm): then mixed_system recomputes those
 * bodies alone and solves the arm in its base's frame, where the arm's
 * positions from the last evaluation still hold. */
static void split_bodies(sim_ws *w)
{
    const eva_model *m = w->m;
    uint64_t dmask = w->ik.dmask, cmask = w->jmask & ~dmask;
    uint64_t base = w->ik.base >= 0 ? m->body[w->ik.base].qmask : 0;
    int k;
    w->moved = 0;
    w->arm_rides = w->nd == 3 && w->nc > 0;
    for (k = 0; k < m->nbody; k++) {
        uint64_t qm = m->body[k].qmask;
        if (qm & dmask)
            w->arm_rides &= !(qm & cmask & ~base);
        else if (qm & cmask)
            w->moved |= (uint64_t)1 << k;
    }
}

/* Stage: start posture, springs and the path. */
static int prepare(sim_ws *w, eva_diag *d)
{
    const eva_task *t = w->task;
    int i;
    for (i = 0; i < w->nq; i++) {
        const eva_task_joint *j = &t->joint[i];
        w->q0[i] = j->start;
        w->rest[i] = j->rest;
        w->kk[i] = j->stiffness;
        w->cc[i] = j->damping;
        w->suit[i] = j->suit; /* on the model (zero without a suit) */
        w->q[i] = w->q0[i];
        w->qd[i] = w->qdd[i] = 0.0;
    }
    w->scale = t->torque_scale;
    w->tcs_of = NAN; /* no target angle's cos and sin yet */
    musc_prepare(&w->musc, w->m, t, w->nq);
    kin_positions(w->m, w->q, &w->kp);
    kin_body_pose(&w->kp, w->endpoint, w->pose);
    w->tr.is_path = 0;
    if (t->is_path) {
        if (path_motion(&w->tr, t, w->pose, d) != 0)
            return -1;
    } else if (traj_init(&w->tr.circle, &t->circle, w->pose) != 0) {
        return eva_diag_set(d, t->file, 0, 0, "trajectory.ramp is longer than the run");
    }
    ik_setup(&w->ik, w->m, w->endpoint, w->drv, w->nd, w->q);
    if (w->nd > 3) {
        double wt[EVA_MAX_BODIES];
        for (i = 0; i < w->nd; i++)
            wt[i] = t->joint[w->drv[i]].weight;
        ik_set_weights(&w->ik, wt);
    }
    split_bodies(w);
    return 0;
}

/* Stage: no two driven joints turn about the same point. Such a pair moves
 * the endpoint along the same direction, so the arm is singular in every
 * posture where it holds (a zero-length segment between them: always).
 * Returns 0 or -1 with diag: at the outer body in the model file when the
 * pins coincide in the reference configuration too, else at the outer
 * joint's section (its start posture folds the arm onto itself). */
static int check_arm_pins(sim_ws *w, eva_diag *d)
{
    const eva_model *m = w->m;
    double tol = 1e-9 * w->ik.len, zero[EVA_MAX_BODIES] = {0};
    kin_pos *ref = malloc(sizeof *ref);
    int i, j, rc = 0;
    if (!ref)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    kin_positions(m, zero, ref);
    for (i = 0; i < w->nd && rc == 0; i++)
        for (j = i + 1; j < w->nd && rc == 0; j++) {
            int bi = m->q_body[w->drv[i]], bj = m->q_body[w->drv[j]];
            const eva_task_joint *ji = &w->task->joint[w->drv[i]];
            const eva_task_joint *jj = &w->task->joint[w->drv[j]];
            int line = jj->line;
            if (hypot(w->kp.jp[bi][0] - w->kp.jp[bj][0], w->kp.jp[bi][1] - w->kp.jp[bj][1]) >
                tol)
                continue;
            if (hypot(ref->jp[bi][0] - ref->jp[bj][0], ref->jp[bi][1] - ref->jp[bj][1]) <= tol)
                rc = eva_diag_set(d, m->path, m->body[bj].line, m->body[bj].line ? 1 : 0,
                                  "the pins of driven joints '%s' and '%s' are at the same "
                                  "point in every posture (body '%s' has no length between "
                                  "them), so the arm is singular everywhere: give the segment "
                                  "a length or drive other joints", ji->name, jj->name,
                                  m->body[m->body[bj].parent].name);
            else
                rc = eva_diag_set(d, w->task->file, line, line ? 1 : 0,
                                  "the start posture puts the pins of driven joints '%s' and "
                                  "'%s' at the same point (the arm folded onto itself), where "
                                  "the arm is singular: change the joints' start angles",
                                  ji->name, jj->name);
        }
    free(ref);
    return rc;
}

/* Stage: a path checked against the reach of the driven joints before the
 * run (SPEC §9); where it leaves the reach the run will stop. */
static void check_reach(sim_ws *w)
{
    reach_arm arm;
    reach_result rr;
    char names[96];
    w->reach_t = HUGE_VAL;
    if (!w->tr.is_path)
        return;
    reach_setup(&arm, w->m, w->endpoint, w->drv, w->nd, w->q0);
    if (reach_check_path(&arm, &w->tr.path, 400, &rr) < 0)
        return;
    joint_list(w->task, w->drv, w->nd, names, sizeof names);
    w->reach_t = rr.t;
    snprintf(w->reach_reason, sizeof w->reach_reason,
             "segment %d leaves the reach of %.40s at t = %.4g s, by up to %.3g m",
             rr.segment + 1, names, rr.t, rr.worst);
}

void sim_set_failure(sim_ws *w, sim_fail_kind kind, double t, int joint, const char *reason)
{
    if (w->fail_reason[0])
        return; /* keep the first */
    w->fail_t = t;
    w->fail_joint = joint;
    w->fail_kind = kind;
    snprintf(w->fail_reason, sizeof w->fail_reason, "%s", reason);
}

/* The failure kind of an inverse-kinematics status other than IK_OK. */
static sim_fail_kind ik_fail_kind(ik_status st)
{
    switch (st) {
    case IK_OUT_OF_REACH: return SIM_FAIL_OUT_OF_REACH;
    case IK_SINGULAR: return SIM_FAIL_SINGULAR;
    default: return SIM_FAIL_NO_CONVERGENCE;
    }
}

/* The arm is singular at t: record it against the joint responsible. */
void sim_fail_singular(sim_ws *w, double t)
{
    sim_set_failure(w, SIM_FAIL_SINGULAR, t, ik_singular_joint(w->m, &w->ik, w->q),
                ik_status_text(IK_SINGULAR));
}

/* The driven joints' rates at the solved posture (w->kp at w->q) given the
 * other joints' rates in w->qd: J_D qd_D = v - J_other qd_other, with the
 * arm's factorisation kept in w->fac for the accelerations. Fills pose and
 * the driven and compliant columns of J (3 x nq); returns 0 or -1 after sim_set_failure. */
static int driven_rates(sim_ws *w, double t, const double v[3], double *J)
{
    double b[3], x[EVA_MAX_BODIES];
    int i, r, nq = w->nq;
    kin_body_pose(&w->kp, w->endpoint, w->pose);
    kin_jacobian_cols(w->m, &w->kp, w->endpoint, w->jmask, J); /* driven, compliant */
    for (r = 0; r < 3; r++) {
        b[r] = v[r];
        for (i = 0; i < w->nc; i++)
            b[r] -= J[r * nq + w->cmp[i]] * w->qd[w->cmp[i]];
    }
    if (ik_factorise(&w->ik, J, nq, &w->fac) != 0 || ik_fsolve(&w->ik, &w->fac, b, x) != 0) {
        w->cond = w->fac.cond;
        sim_fail_singular(w, t);
        return -1;
    }
    w->cond = w->fac.cond;
    for (i = 0; i < w->nd; i++)
        w->qd[w->drv[i]] = x[i];
    return 0;
}

/* The outcome of an inverse-kinematics solve at t: 0, or -1 after
 * sim_set_failure. */
static int ik_outcome(sim_ws *w, double t, ik_status st, int its)
{
    w->ik_iters += its;
    if (st == IK_OK)
        return 0;
    sim_set_failure(w, ik_fail_kind(st), t, ik_singular_joint(w->m, &w->ik, w->q),
                    ik_status_text(st));
    return -1;
}

/* Solve the driven joints for the target at t (others as in w->q) and
 * their rates given the other joints' rates in w->qd; w->kp holds the
 * positions at w->q on entry. Three driven pins in closed form from the
 * posture in w->q (one sincos, two asin or atan2, one position update of
 * the arm); where that does not apply (more joints, an arm nearly straight
 * or folded, a target out of reach) Newton, from the posture predicted
 * with the last rates and accelerations when `predict` says so. Fills kp,
 * pose and the arm's factorisation; returns 0 or -1 after sim_set_failure. */
int sim_solve_driven(sim_ws *w, double t, const double v[3], double *J, int predict,
                     const ik_base *was)
{
    int its = 0;
    ik_status st;
    if (w->target[2] != w->tcs_of) { /* a new target angle (a circle keeps one) */
        w->tcs_of = w->target[2];
        w->tcs[0] = cos(w->tcs_of);
        w->tcs[1] = sin(w->tcs_of);
    }
    st = ik_solve_closed_moved(w->m, &w->ik, w->target, w->tcs, was, w->q, &w->kp, &its);
    if (st != IK_OK) {
        if (predict) {
            sim_predict_driven(w, t);
            kin_positions_update(w->m, w->q, w->ik.dmask, &w->kp); /* only the arm moved */
        }
        st = ik_solve_at(w->m, &w->ik, w->target, w->q, &w->kp, &its);
    }
    if (ik_outcome(w, t, st, its) != 0)
        return -1;
    return driven_rates(w, t, v, J);
}

/* Warm start of the next solve at time t: the driven joints moved on from
 * the last solved state (at t_prev, an output step or an integrator step
 * ago) with its rates and accelerations, so Newton starts close (one
 * iteration, usually). */
void sim_predict_driven(sim_ws *w, double t)
{
    double dt = t - w->t_prev;
    int i;
    for (i = 0; i < w->nd; i++) {
        int r = w->drv[i];
        w->q[r] += w->qd[r] * dt + 0.5 * w->qdd[r] * dt * dt;
    }
}

/* One sample of a kinematic run at time t, for the target pose tg[3] and
 * its rates v[3] and accelerations a[3]. */
static int kinematic_sample(sim_ws *w, double t, const double tg[3], const double v[3],
                            const double a[3])
{
    double J[3 * EVA_MAX_BODIES], b[3], x[EVA_MAX_BODIES];
    kin_vel kv;
    kin_acc ka;
    int i;
    /* The arm from the last posture (w->kp holds its positions), Newton
     * from the predicted one where the closed form does not apply. */
    memcpy(w->target, tg, sizeof w->target);
    if (sim_solve_driven(w, t, v, J, 1, NULL) != 0)
        return -1;
    /* J_D qdd_D = a - Jdot qd, Jdot qd being the endpoint acceleration at
     * qdd = 0; then the accelerations again with qdd, for the torques. */
    kin_motion_acc(w->m, &w->kp, w->qd, NULL, &kv, &ka); /* no c.m. velocity needed */
    for (i = 0; i < 2; i++)
        b[i] = a[i] - ka.acc[w->endpoint][i];
    b[2] = a[2];
    if (ik_fsolve(&w->ik, &w->fac, b, x) != 0) { /* the rates' factorisation */
        sim_fail_singular(w, t);
        return -1;
    }
    for (i = 0; i < w->nd; i++)
        w->qdd[w->drv[i]] = x[i];
    /* the driven joints' qdd added to the accelerations at qdd = 0 (the
     * other joints are held: qdd = 0) */
    kin_accelerations_add(w->m, &w->kp, w->qdd, w->ik.dmask, &ka);
    dyn_inverse_from(w->m, &w->kp, &ka, w->tau);
    w->t_prev = t;
    return 0;
}

/* A stored value is not finite: the failure at t, against the first such
 * joint, or the endpoint pose when every joint is finite. */
static int store_overflow(sim_ws *w, double t)
{
    int i;
    for (i = 0; i < w->nq; i++)
        if (!isfinite(w->q[i]) || !isfinite(w->qd[i]) || !isfinite(w->qdd[i]) ||
            !isfinite(w->tau[i] * w->scale))
            break;
    if (i < w->nq)
        sim_set_failure(w, SIM_FAIL_OVERFLOW, t, i,
                        "joint values overflow (the motion is too fast or too large for "
                        "double precision)");
    else
        sim_set_failure(w, SIM_FAIL_OVERFLOW, t, -1,
                        "endpoint pose overflows (the path is too large for double "
                        "precision)");
    return -1;
}

/* Copy the workspace state into sample i of the result. */
int sim_store(sim_ws *w, eva_result *r, double t)
{
    int i, nq = w->nq;
    long k = r->n;
    const double *q = w->q, *qd = w->qd, *qdd = w->qdd, *tau = w->tau, *pose = w->pose;
    double *rq = r->q + k * nq, *rqd = r->qd + k * nq, *rqdd = r->qdd + k * nq;
    double *rtau = r->tau + k * nq, *rp = r->pose + k * 3, *rt = r->target + k * 3;
    double bad = 0.0, sc = w->scale;
    if (t >= w->reach_t) { /* the path leaves the reach here (check_reach) */
        sim_set_failure(w, SIM_FAIL_OUT_OF_REACH, w->reach_t, -1, w->reach_reason);
        return -1;
    }
    /* Overflow (e.g. an absurdly fast path) is numerical trouble, not a
     * result: stop before a non-finite sample gets into the output. One
     * test for all, joints and pose: x - x is 0 for a finite x and NaN
     * otherwise (the sample is kept only once r->n counts it). */
    {   /* two joints at a time in SSE2 lanes (the same operations) */
        __m128d bad2 = _mm_setzero_pd(), sc2 = _mm_set1_pd(sc);
        for (i = 0; i + 1 < nq; i += 2) {
            __m128d a = _mm_loadu_pd(q + i), b = _mm_loadu_pd(qd + i);
            __m128d c = _mm_loadu_pd(qdd + i), d = _mm_mul_pd(_mm_loadu_pd(tau + i), sc2);
            bad2 = _mm_add_pd(bad2, _mm_add_pd(_mm_add_pd(_mm_sub_pd(a, a), _mm_sub_pd(b, b)),
                                               _mm_add_pd(_mm_sub_pd(c, c), _mm_sub_pd(d, d))));
            _mm_storeu_pd(rq + i, a);
            _mm_storeu_pd(rqd + i, b);
            _mm_storeu_pd(rqdd + i, c);
            _mm_storeu_pd(rtau + i, d);
        }
        bad += _mm_cvtsd_f64(_mm_add_sd(bad2, _mm_unpackhi_pd(bad2, bad2)));
    }
    for (; i < nq; i++) {
        double tq = tau[i] * sc;
        bad += (q[i] - q[i]) + (qd[i] - qd[i]) + (qdd[i] - qdd[i]) + (tq - tq);
        rq[i] = q[i];
        rqd[i] = qd[i];
        rqdd[i] = qdd[i];
        rtau[i] = tq;
    }
    for (i = 0; i < 3; i++) {
        bad += pose[i] - pose[i];
        rp[i] = pose[i];
        rt[i] = w->target[i];
    }
    if (bad != bad)
        return store_overflow(w, t); /* which: a joint first, else the pose */
    r->t[k] = t;
    musc_sample(&w->musc, r, k); /* suit, muscle, strength while the sample is hot */
    r->n++; /* the sample is kept only now */
    return 0;
}

#define SIM_POLL_S 0.05 /* s of run time between calls of the stop function */

/* Asked to stop (polled every SIM_POLL_S)? Records the failure at t. */
int sim_stop_requested(sim_ws *w, double t)
{
    double now;
    if (!w->stop)
        return 0;
    now = txt_clock_s();
    if (now < w->next_poll)
        return 0;
    w->next_poll = now + SIM_POLL_S;
    if (!w->stop(w->stop_user))
        return 0;
    sim_set_failure(w, SIM_FAIL_STOPPED, t, -1, "stopped before the end (interrupted)");
    return 1;
}

#define SIM_PATH_BLOCK 64 /* samples whose targets a kinematic run evaluates together */

/* Stage: the kinematic run, sample by sample. The path's targets of a
 * block of samples first (they do not depend on the arm): their
 * trigonometry then overlaps, instead of starting each sample's chain of
 * dependent work (the closed form waits on the target). */
static void run_kinematic(sim_ws *w, eva_result *r, long n)
{
    double t[SIM_PATH_BLOCK], tg[SIM_PATH_BLOCK][3], v[SIM_PATH_BLOCK][3], a[SIM_PATH_BLOCK][3];
    long i0, i;
    for (i0 = 0; i0 < n; i0 += SIM_PATH_BLOCK) {
        long nb = n - i0 < SIM_PATH_BLOCK ? n - i0 : SIM_PATH_BLOCK;
        for (i = 0; i < nb; i++) {
            t[i] = sim_sample_time(w->task, r->duration, i0 + i, n);
            traj_motion_eval(&w->tr, t[i], tg[i], v[i], a[i]);
        }
        for (i = 0; i < nb; i++)
            if (kinematic_sample(w, t[i], tg[i], v[i], a[i]) != 0 || sim_store(w, r, t[i]) != 0)
                return;
        if (sim_stop_requested(w, t[nb - 1])) /* the clock, every block */
            return;
    }
}

int sim_check(const eva_model *m, const eva_task *t, eva_diag *d)
{
    sim_data *sd = sim_data_new();
    int rc;
    if (!sd)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    rc = classify(&sd->w, m, t, d);
    if (rc == 0 && sim_sample_count(sd, t, NULL, d) < 0)
        rc = -1;
    sim_data_free(sd);
    return rc;
}

sim_data *sim_data_new(void)
{
    return calloc(1, sizeof(sim_data));
}

void sim_data_free(sim_data *sd)
{
    if (!sd)
        return;
    sim_cvode_release(sd);
    if (sd->ctx)
        SUNContext_Free(&sd->ctx);
    free(sd);
}

/* sim_run_task on fresh run data, released after the run. */
static eva_outcome run_once(const eva_model *m, const eva_task *t, eva_result *r, eva_diag *d,
                            sim_stop_fn stop, void *user)
{
    sim_data *sd = sim_data_new();
    eva_outcome rc;
    if (!sd) {
        eva_diag_set(d, NULL, 0, 0, "out of memory");
        return EVA_OUTCOME_INVALID;
    }
    rc = sim_run_task(sd, m, t, r, d, stop, user);
    sim_data_free(sd);
    return rc;
}

eva_outcome sim_run_task(sim_data *sd, const eva_model *m, const eva_task *t, eva_result *r,
                         eva_diag *d, sim_stop_fn stop, void *user)
{
    sim_ws *w;
    double T = 0.0;
    long n;

    if (!sd)
        return run_once(m, t, r, d, stop, user);
    w = &sd->w;
    /* Stage 1: what kind of run, how many samples; the result's arrays
     * (re)allocated only when they are too small. */
    n = sim_sample_count(sd, t, &T, d);
    if (n < 0)
        return EVA_OUTCOME_INVALID;
    if (classify(w, m, t, d) != 0 || prepare(w, d) != 0)
        return EVA_OUTCOME_INVALID;
    if (check_arm_pins(w, d) != 0 || (w->nc > 0 && sim_check_inertia(w, d) != 0))
        return EVA_OUTCOME_INVALID;
    check_reach(w);
    if (result_alloc(r, m->nq, n) != 0) {
        eva_diag_set(d, NULL, 0, 0, "out of memory for %ld samples", n);
        return EVA_OUTCOME_INVALID;
    }
    w->stop = stop;
    w->stop_user = user;
    w->next_poll = stop ? txt_clock_s() + SIM_POLL_S : 0.0;
    r->duration = T;
    r->torque_scale = w->scale;
    r->compliant = w->nc > 0;
    r->integrated = w->nc > 0 || w->nd > 3;
    r->steps = r->rhs_evals = r->ik_iterations = 0;
    r->failed = 0;
    r->fail_t = 0.0;
    r->fail_joint = -1;
    r->fail_kind = SIM_FAIL_NONE;
    r->fail_reason[0] = '\0';

    /* Stage 2: the run itself. */
    if (w->nc > 0 || w->nd > 3)
        sim_run_integrated(sd, r, n);
    else
        run_kinematic(w, r, n);

    /* Stage 3: a failure is a result, with the samples up to it kept. */
    r->ik_iterations = w->ik_iters;
    if (w->fail_reason[0] || r->n < n) {
        r->failed = 1;
        r->fail_t = w->fail_t;
        r->fail_joint = w->fail_joint;
        r->fail_kind = w->fail_reason[0] ? w->fail_kind : SIM_FAIL_EARLY;
        snprintf(r->fail_reason, sizeof r->fail_reason, "%s",
                 w->fail_reason[0] ? w->fail_reason : "run stopped early");
        if (w->reach_reason[0] && w->fail_t >= w->reach_t) { /* at the edge: the reach */
            r->fail_t = w->reach_t;
            r->fail_joint = -1;
            r->fail_kind = SIM_FAIL_OUT_OF_REACH;
            snprintf(r->fail_reason, sizeof r->fail_reason, "%s", w->reach_reason);
        } else if (w->reach_reason[0]) { /* stopped before the edge, the arm near straight */
            r->fail_kind = SIM_FAIL_OUT_OF_REACH; /* the cause; the detail names both */
            /* the earlier failure's headline: up to its first colon (the
             * singular posture's explanation would be cut mid-word) */
            int head = (int)strcspn(w->fail_reason, ":");
            snprintf(r->fail_reason, sizeof r->fail_reason, "%.100s; before that: %.*s",
                     w->reach_reason, head < 44 ? head : 44, w->fail_reason);
        }
    }

    return r->failed ? EVA_OUTCOME_FAILED : EVA_OUTCOME_OK;
}

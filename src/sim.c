/* sim.c — kinematic and compliant runs of a scenario.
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
 * The workspace is allocated once per run; nothing in the per-sample or
 * right-hand-side path allocates.
 */
#include "sim.h"

#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_dense.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "dynamics.h"
#include "ik.h"
#include "kinematics.h"
#include "path.h"
#include "reach.h"
#include "muscle.h"
#include "trajectory.h"
#include "text.h"

#define SIM_MAX_STEPS 1000000L      /* integrator steps in one run (a few seconds) */
#define SIM_MAX_STEPS_TEXT "1000000"
#define SIM_SQRT_EPS 1.4901161193847656e-08 /* sqrt(DBL_EPSILON), difference quotients */

/* Run workspace: what one run needs besides the const model and scenario. */
typedef struct {
    const eva_model *m;          /* the model */
    const eva_scenario *s;       /* the resolved scenario (names, file for messages) */
    eva_task task;               /* what the run reads: the scenario compiled (scn_compile) */
    int nq;                      /* coordinates */
    int endpoint;                /* endpoint body */
    int nd, nc;                  /* driven, compliant joints */
    int drv[EVA_MAX_BODIES];     /* driven coordinates */
    int cmp[EVA_MAX_BODIES];     /* compliant coordinates */
    double q0[EVA_MAX_BODIES];   /* rad, start angles */
    double rest[EVA_MAX_BODIES]; /* rad, spring rest angles */
    double kk[EVA_MAX_BODIES];   /* N*m/rad, spring stiffness on the model (lumped) */
    double cc[EVA_MAX_BODIES];   /* N*m*s/rad, damping on the model (lumped) */
    suit_joint suit[EVA_MAX_BODIES]; /* the suit on the model (lumped; muscle.h) */
    double scale;                /* reported torque / model torque */
    ik_problem ik;               /* endpoint inverse kinematics */
    traj_motion tr;              /* the path: circle or segments */
    double reach_t;              /* s, when the path leaves the arm's reach (HUGE_VAL: never) */
    char reach_reason[128];      /* what the reach check found, "" when all is in reach */
    /* current state, also the warm start of the next solve */
    double q[EVA_MAX_BODIES];    /* rad */
    double qd[EVA_MAX_BODIES];   /* rad/s */
    double qdd[EVA_MAX_BODIES];  /* rad/s^2 */
    double tau[EVA_MAX_BODIES];  /* N*m, model torques */
    double pose[3];              /* endpoint pose reached */
    double target[3];            /* endpoint pose prescribed */
    kin_pos kp;                  /* positions at q */
    double t_prev;               /* s, time of the last accepted state */
    double cond;                 /* conditioning of the arm there, 0..1 (ik_factorise) */
    ik_factor fac;               /* the arm's factorisation at q (rates, accelerations) */
    /* compliant runs: the reduced system of the compliant rows */
    double sys[EVA_MAX_BODIES][EVA_MAX_BODIES];
    double M[EVA_MAX_BODIES * EVA_MAX_BODIES];
    long ik_iters;               /* Newton iterations so far */
    /* the first failure */
    int fail_joint;              /* coordinate, -1 none */
    double fail_t;               /* s */
    sim_fail_kind fail_kind;     /* cause, SIM_FAIL_NONE none */
    char fail_reason[160];       /* text */
    /* the last failed right-hand-side evaluation (CVODE may recover) */
    int rhs_fail_joint;          /* coordinate, -1 none */
    double rhs_fail_t;           /* s */
    sim_fail_kind rhs_fail_kind; /* cause */
    char rhs_fail_reason[160];   /* text, "" none */
    char cvode_msg[160];         /* CVODE's last error message, "" none */
    /* stopping from outside (sim_run_stoppable) */
    sim_stop_fn stop;            /* NULL: runs to the end */
    void *stop_user;             /* its argument */
    double next_poll;            /* s (monotonic clock), when to call stop next */
} sim_ws;

/* Run data: the workspace and the CVODE memory, kept from run to run. */
struct sim_data {
    sim_ws w;              /* the run workspace (CVODE's user data) */
    SUNContext ctx;        /* SUNDIALS context, NULL until the first integrated run */
    N_Vector y;            /* integrator state, ny entries */
    SUNMatrix A;           /* dense ny x ny iteration matrix */
    SUNLinearSolver ls;    /* dense LU on A */
    void *cv;              /* CVODE memory */
    int ny;                /* length the vectors above were made for, 0 when none */
};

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

/* Allocate the result for n samples of nq joints (one block). */
static int result_alloc(eva_result *r, int nq, long n)
{
    size_t per = (size_t)(1 + 8 * nq + 6);
    if (r->t && r->cap >= n && r->nq == nq) {
        r->n = 0;
        return 0;
    }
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
static int path_motion(traj_motion *tm, const eva_task *t, const eva_scenario *s,
                       const double start[3], eva_diag *d)
{
    tm->is_path = 1;
    if (path_init(&tm->path, t->seg, t->nseg, start) != 0)
        return eva_diag_set(d, s->path, 0, 0, "the path's segments cannot be laid out");
    return 0;
}

/* A run longer than EVA_MAX_SAMPLES samples: the exact count, and the key
 * that made it long, at its place in the file when it came from there
 * (revolutions when there are several, else the output step). */
static int too_many_samples(const eva_scenario *s, double T, double need, eva_diag *d)
{
    char count[48];
    if (need < 1e15)
        snprintf(count, sizeof count, "%.0f", need);
    else
        snprintf(count, sizeof count, "%.3g", need);
    if (s->traj.shape != EVA_SHAPE_PATH && s->traj.revolutions > 1)
        return eva_diag_set(d, s->path, s->revolutions_line, s->revolutions_col,
                            "trajectory.revolutions = %g makes a run of %g s, which at "
                            "output.step %g s needs %s samples; the limit is %ld (fewer "
                            "revolutions or a larger output.step)",
                            s->traj.revolutions, T, s->step, count, (long)EVA_MAX_SAMPLES);
    return eva_diag_set(d, s->path, s->step_line, s->step_col,
                        "a run of %g s at output.step %g s needs %s samples; the limit is %ld "
                        "(raise output.step)",
                        T, s->step, count, (long)EVA_MAX_SAMPLES);
}

long sim_sample_count(const eva_scenario *s, double *duration, eva_diag *d)
{
    static _Thread_local traj_motion tm; /* a path is too large for every caller's stack */
    static _Thread_local eva_task tt;    /* so is the task's path */
    traj_circle *tr = &tm.circle;
    const double zero[3] = {0, 0, 0};
    double T, k, need;
    long n;
    if (scn_compile_path(s, &tt, d) != 0)
        return -1;
    if (tt.is_path) {
        if (!(s->step > 0))
            return eva_diag_set(d, s->path, 0, 0, "output step must be positive");
        if (path_motion(&tm, &tt, s, zero, d) != 0)
            return -1;
    } else if (!(s->traj.period > 0) || !(s->traj.revolutions > 0) || !(s->step > 0))
        return eva_diag_set(d, s->path, 0, 0,
                            "period, revolutions and output step must be positive");
    else if ((tm.is_path = 0, traj_init(tr, &tt.circle, zero)) != 0)
        return eva_diag_set(d, s->path, 0, 0,
                            "trajectory.ramp of %g s covers more than the %g revolutions "
                            "(the ramp alone takes ramp/(2*period) revolutions)",
                            s->traj.ramp, s->traj.revolutions);
    T = traj_motion_duration(&tm);
    k = floor(T / s->step + 1e-9);
    need = k + 1;
    if (isfinite(k) && T - k * s->step > 1e-9 * (T > 1 ? T : 1))
        need++; /* last sample at the end time itself */
    if (!isfinite(need) || need > (double)EVA_MAX_SAMPLES)
        return too_many_samples(s, T, need, d);
    n = (long)need;
    if (duration)
        *duration = T;
    return n;
}

static double sample_time(const eva_scenario *s, double T, long i, long n)
{
    return i == n - 1 ? T : (double)i * s->step;
}

/* Names of the given coordinates, comma separated. */
static void joint_list(const eva_scenario *s, const int *idx, int n, char *buf, size_t len)
{
    size_t used = 0;
    int i;
    buf[0] = '\0';
    for (i = 0; i < n && used + 2 < len; i++)
        used += (size_t)snprintf(buf + used, len - used, "%s%s", i ? ", " : "",
                                 s->joint[idx[i]].name);
    if (n == 0)
        snprintf(buf, len, "none");
}

/* Stage: classify joints and check the scenario can run on the model. */
static int classify(sim_ws *w, const eva_model *m, const eva_scenario *s, eva_diag *d)
{
    char names[512];
    int i;
    memset(w, 0, sizeof *w);
    if (musc_check(s, d) != 0) /* strength data the joint has */
        return -1;
    w->m = m;
    w->s = s;
    w->nq = m->nq;
    w->fail_joint = -1;
    if (s->njoint != m->nq)
        return eva_diag_set(d, s->path, 0, 0,
                            "scenario has %d joints but the model has %d pins (not resolved?)",
                            s->njoint, m->nq);
    if (scn_compile(s, m, &w->task, d) != 0)
        return -1;
    w->endpoint = w->task.endpoint;
    for (i = 0; i < m->nq; i++) {
        const eva_joint_cfg *j = &s->joint[i];
        if (w->task.joint[i].mode == EVA_MODE_DRIVEN) {
            if (!(m->body[w->endpoint].qmask & ((uint64_t)1 << i)))
                return eva_diag_set(d, s->path, j->line, 0,
                                    "joint '%s' is driven but does not move the endpoint '%s'; "
                                    "only joints between ground and the endpoint can drive it",
                                    j->name, s->endpoint);
            w->drv[w->nd++] = i;
        } else if (w->task.joint[i].mode == EVA_MODE_COMPLIANT) {
            w->cmp[w->nc++] = i;
        }
    }
    joint_list(s, w->drv, w->nd, names, sizeof names);
    if (w->nd < 3)
        return eva_diag_set(d, s->path, 0, 0,
                            "the endpoint pose (x, y, angle) needs at least three driven joints; "
                            "driven now: %s", names);
    if (w->nc > 0 && w->nd != 3)
        return eva_diag_set(d, s->path, 0, 0,
                            "a run with compliant joints needs exactly three driven joints "
                            "(the redundant case has no unique motion); driven now: %s", names);
    return 0;
}

/* Stage: start posture, springs and the path. */
static int prepare(sim_ws *w, eva_diag *d)
{
    const eva_task *t = &w->task;
    int i;
    for (i = 0; i < w->nq; i++) {
        const eva_task_joint *j = &t->joint[i];
        w->q0[i] = j->start;
        w->rest[i] = j->rest;
        w->kk[i] = j->stiffness;
        w->cc[i] = j->damping;
        /* the suit on the model: per side values times the sides */
        if (j->scn_joint >= 0)
            musc_suit_joint(w->s, j->scn_joint, &w->suit[i]);
        else
            memset(&w->suit[i], 0, sizeof w->suit[i]);
        w->suit[i].stiffness /= t->torque_scale;
        w->suit[i].hysteresis /= t->torque_scale;
        w->q[i] = w->q0[i];
        w->qd[i] = w->qdd[i] = 0.0;
    }
    w->scale = t->torque_scale;
    kin_positions(w->m, w->q, &w->kp);
    kin_body_pose(&w->kp, w->endpoint, w->pose);
    w->tr.is_path = 0;
    if (t->is_path) {
        if (path_motion(&w->tr, t, w->s, w->pose, d) != 0)
            return -1;
    } else if (traj_init(&w->tr.circle, &t->circle, w->pose) != 0) {
        return eva_diag_set(d, w->s->path, 0, 0, "trajectory.ramp is longer than the run");
    }
    ik_setup(&w->ik, w->m, w->endpoint, w->drv, w->nd, w->q);
    if (w->nd > 3) {
        double wt[EVA_MAX_BODIES];
        for (i = 0; i < w->nd; i++)
            wt[i] = t->joint[w->drv[i]].weight;
        ik_set_weights(&w->ik, wt);
    }
    return 0;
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
    joint_list(w->s, w->drv, w->nd, names, sizeof names);
    w->reach_t = rr.t;
    snprintf(w->reach_reason, sizeof w->reach_reason,
             "segment %d leaves the reach of %.40s at t = %.4g s, by up to %.3g m",
             rr.segment + 1, names, rr.t, rr.worst);
}

static void set_failure(sim_ws *w, sim_fail_kind kind, double t, int joint, const char *reason)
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
static void fail_singular(sim_ws *w, double t)
{
    set_failure(w, SIM_FAIL_SINGULAR, t, ik_singular_joint(w->m, &w->ik, w->q),
                ik_status_text(IK_SINGULAR));
}

/* Solve the driven joints for the target at t (others as in w->q) and
 * their rates given the other joints' rates in w->qd; w->kp holds the
 * positions at w->q on entry. Fills kp, target, pose and the arm's factorisation; returns 0 or -1
 * after set_failure. */
static int solve_driven(sim_ws *w, double t, const double v[3], double *J)
{
    double b[3], x[EVA_MAX_BODIES];
    int i, r, its = 0, nq = w->nq;
    ik_status st = ik_solve_at(w->m, &w->ik, w->target, w->q, &w->kp, &its);
    w->ik_iters += its;
    if (st != IK_OK) {
        set_failure(w, ik_fail_kind(st), t, ik_singular_joint(w->m, &w->ik, w->q),
                    ik_status_text(st));
        return -1;
    }
    kin_body_pose(&w->kp, w->endpoint, w->pose);
    kin_jacobian(w->m, &w->kp, w->endpoint, J);
    /* J_D qd_D = v - J_other qd_other */
    for (r = 0; r < 3; r++) {
        b[r] = v[r];
        for (i = 0; i < w->nc; i++)
            b[r] -= J[r * nq + w->cmp[i]] * w->qd[w->cmp[i]];
    }
    if (ik_factorise(&w->ik, J, nq, &w->fac) != 0 || ik_fsolve(&w->ik, &w->fac, b, x) != 0) {
        w->cond = w->fac.cond;
        fail_singular(w, t);
        return -1;
    }
    w->cond = w->fac.cond;
    for (i = 0; i < w->nd; i++)
        w->qd[w->drv[i]] = x[i];
    return 0;
}

/* Warm start of the next solve at time t: the driven joints moved on from
 * the last solved state (at t_prev, an output step or an integrator step
 * ago) with its rates and accelerations, so Newton starts close (one
 * iteration, usually). */
static void predict_driven(sim_ws *w, double t)
{
    double dt = t - w->t_prev;
    int i;
    for (i = 0; i < w->nd; i++) {
        int r = w->drv[i];
        w->q[r] += w->qd[r] * dt + 0.5 * w->qdd[r] * dt * dt;
    }
}

#define MIXED_PREDICT_COND 0.05 /* conditioning above which compliant runs predict */

/* One sample of a kinematic run at time t. */
static int kinematic_sample(sim_ws *w, double t)
{
    double J[3 * EVA_MAX_BODIES], v[3], a[3], b[3], x[EVA_MAX_BODIES];
    kin_vel kv;
    kin_acc ka;
    int i;
    /* Newton from the predicted posture. (ik_solve_closed from the last
     * posture, with the prediction only where it declines, would save about
     * a fifth of the sample, but its answer differs from Newton's in the
     * last bits, which shows in the outputs: HACKING, performance notes.) */
    predict_driven(w, t);
    kin_positions_update(w->m, w->q, w->ik.dmask, &w->kp); /* only the arm moved */
    traj_motion_eval(&w->tr, t, w->target, v, a);
    if (solve_driven(w, t, v, J) != 0)
        return -1;
    /* J_D qdd_D = a - Jdot qd, Jdot qd being the endpoint acceleration at
     * qdd = 0; then the accelerations again with qdd, for the torques. */
    kin_motion(w->m, &w->kp, w->qd, NULL, &kv, &ka);
    for (i = 0; i < 2; i++)
        b[i] = a[i] - ka.acc[w->endpoint][i];
    b[2] = a[2];
    if (ik_fsolve(&w->ik, &w->fac, b, x) != 0) { /* the rates' factorisation */
        fail_singular(w, t);
        return -1;
    }
    for (i = 0; i < w->nd; i++)
        w->qdd[w->drv[i]] = x[i];
    kin_accelerations(w->m, &w->kp, &kv, w->qdd, &ka); /* the same kv */
    dyn_inverse_from(w->m, &w->kp, &ka, w->tau);
    w->t_prev = t;
    return 0;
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
 * solved by SUNDIALS' dense LU (written out for nc = 3: ik_lu3). Returns 0 or -1 after set_failure. */
static int mixed_eval(sim_ws *w, double t, const double *qc, const double *qdc)
{
    double J[3 * EVA_MAX_BODIES], v[3], a[3], h[EVA_MAX_BODIES];
    double rhs3[1 + EVA_MAX_BODIES][3];            /* right-hand sides for g, then G */
    double gG[1 + EVA_MAX_BODIES][EVA_MAX_BODIES]; /* g, then the columns of G */
    double *cols[EVA_MAX_BODIES], z[EVA_MAX_BODIES];
    sunindextype piv[EVA_MAX_BODIES];
    kin_vel kv;
    kin_acc ka;
    int i, j, k, nq = w->nq, nc = w->nc;
    const double *g = gG[0];

    assert(w->nd == 3); /* classify(): compliant runs have three driven joints */
    for (i = 0; i < nc; i++) {
        w->q[w->cmp[i]] = qc[i];
        w->qd[w->cmp[i]] = qdc[i];
    }
    /* Warm start only while the arm is well conditioned: near a
     * singularity the rates grow without bound and a prediction could carry
     * the arm across to the other posture that reaches the same target. */
    if (w->cond > MIXED_PREDICT_COND)
        predict_driven(w, t);
    kin_positions(w->m, w->q, &w->kp);
    traj_motion_eval(&w->tr, t, w->target, v, a);
    if (solve_driven(w, t, v, J) != 0)
        return -1;
    w->t_prev = t;

    /* Bias forces h = ID(q, qd, 0) and the mass matrix. The accelerations
     * at qdd = 0 give both h and the endpoint's Jdot qd. */
    kin_motion(w->m, &w->kp, w->qd, NULL, &kv, &ka);
    dyn_inverse_from(w->m, &w->kp, &ka, h);
    dyn_mass_matrix_at(w->m, &w->kp, w->M);

    /* The constraint: g and G, all with the arm's one factorisation. */
    rhs3[0][0] = a[0] - ka.acc[w->endpoint][0];
    rhs3[0][1] = a[1] - ka.acc[w->endpoint][1];
    rhs3[0][2] = a[2];
    for (i = 0; i < nc; i++)
        for (k = 0; k < 3; k++)
            rhs3[1 + i][k] = -J[k * nq + w->cmp[i]];
    for (i = 0; i < 1 + nc; i++)
        if (ik_fsolve(&w->ik, &w->fac, rhs3[i], gG[i]) != 0)
            goto singular;

    /* The compliant rows, reduced (column-major: sys[j][i] is row i). */
    for (i = 0; i < nc; i++) {
        int r = w->cmp[i];
        const double *Mr = &w->M[r * nq];
        z[i] = -h[r] - w->kk[r] * (w->q[r] - w->rest[r]) - w->cc[r] * w->qd[r] +
               suit_torque(&w->suit[r], w->q[r], w->qd[r]);
        for (k = 0; k < 3; k++)
            z[i] -= Mr[w->drv[k]] * g[k];
        for (j = 0; j < nc; j++) {
            double sij = Mr[w->cmp[j]];
            for (k = 0; k < 3; k++)
                sij += Mr[w->drv[k]] * gG[1 + j][k];
            w->sys[j][i] = sij;
        }
    }
    if (nc == 3) {
        /* three compliant joints (the legs): the written-out 3x3 LU, the
         * same operations as the library's */
        double a3[3][3];
        ik_lu3 f;
        for (j = 0; j < 3; j++)
            for (i = 0; i < 3; i++)
                a3[j][i] = w->sys[j][i];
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
    for (i = 0; i < nc; i++)
        w->qdd[w->cmp[i]] = z[i];
    for (k = 0; k < 3; k++) {
        double x = g[k];
        for (i = 0; i < nc; i++)
            x += gG[1 + i][k] * z[i];
        w->qdd[w->drv[k]] = x;
    }
    /* Every joint's torque, tau = M qdd + h: inverse dynamics, linear in
     * qdd, from the pieces already at hand. */
    for (i = 0; i < nq; i++) {
        double tq = h[i];
        for (j = 0; j < nq; j++)
            tq += w->M[i * nq + j] * w->qdd[j];
        w->tau[i] = tq;
    }
    return 0;

singular:
    fail_singular(w, t);
    return -1;
}

/* Copy the workspace state into sample i of the result. */
static int store(sim_ws *w, eva_result *r, double t)
{
    int i, nq = w->nq;
    long k = r->n;
    if (t >= w->reach_t) { /* the path leaves the reach here (check_reach) */
        set_failure(w, SIM_FAIL_OUT_OF_REACH, w->reach_t, -1, w->reach_reason);
        return -1;
    }
    /* Overflow (e.g. an absurdly fast path) is numerical trouble, not a
     * result: stop before a non-finite sample gets into the output. */
    for (i = 0; i < nq; i++)
        if (!isfinite(w->q[i]) || !isfinite(w->qd[i]) || !isfinite(w->qdd[i]) ||
            !isfinite(w->tau[i] * w->scale)) {
            set_failure(w, SIM_FAIL_OVERFLOW, t, i, "joint values overflow (the motion is too fast or too "
                                 "large for double precision)");
            return -1;
        }
    if (!isfinite(w->pose[0]) || !isfinite(w->pose[1]) || !isfinite(w->pose[2])) {
        set_failure(w, SIM_FAIL_OVERFLOW, t, -1, "endpoint pose overflows (the path is too large for double "
                              "precision)");
        return -1;
    }
    r->t[k] = t;
    for (i = 0; i < nq; i++) {
        r->q[k * nq + i] = w->q[i];
        r->qd[k * nq + i] = w->qd[i];
        r->qdd[k * nq + i] = w->qdd[i];
        r->tau[k * nq + i] = w->tau[i] * w->scale;
    }
    for (i = 0; i < 3; i++) {
        r->pose[k * 3 + i] = w->pose[i];
        r->target[k * 3 + i] = w->target[i];
    }
    r->n++;
    return 0;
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
    if (mixed_eval(w, t, yy, yy + nc) != 0) {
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
        set_failure(w, SIM_FAIL_DRIFT, t, ik_singular_joint(w->m, &w->ik, w->q),
                    "the redundant arm drifted off the path (target out of reach?)");
        return -1;
    }
    for (r = 0; r < 3; r++)
        ww[r] = v[r] + RR_GAIN * e[r];
    kin_jacobian(w->m, &w->kp, w->endpoint, J);
    if (ik_lsolve_dual(&w->ik, J, nq, ww, x, y) != 0) {
        fail_singular(w, t);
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
        fail_singular(w, t);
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

#define SIM_POLL_S 0.05 /* s of run time between calls of the stop function */

/* Asked to stop (polled every SIM_POLL_S)? Records the failure at t. */
static int stop_requested(sim_ws *w, double t)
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
    set_failure(w, SIM_FAIL_STOPPED, t, -1, "stopped before the end (interrupted)");
    return 1;
}

/* Stage: the kinematic run, sample by sample. */
static void run_kinematic(sim_ws *w, eva_result *r, long n)
{
    long i;
    for (i = 0; i < n; i++) {
        double t = sample_time(w->s, r->duration, i, n);
        if (kinematic_sample(w, t) != 0 || store(w, r, t) != 0)
            return;
        if ((i & 63) == 63 && stop_requested(w, t)) /* the clock, every 64 samples */
            return;
    }
}

/* State at time t from the integrator's vector: mixed (compliant) or
 * resolved-rate (redundant) evaluation, accelerations and torques
 * included. */
static int integrated_eval(sim_ws *w, double t, const double *yy)
{
    if (w->nc > 0)
        return mixed_eval(w, t, yy, yy + w->nc);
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
static void cvode_release(sim_data *sd)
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
 * length). Returns it, or NULL after set_failure. */
static N_Vector cvode_vector(sim_data *sd, int ny)
{
    if (!sd->ctx && SUNContext_Create(NULL, &sd->ctx) != 0) {
        sd->ctx = NULL;
        set_failure(&sd->w, SIM_FAIL_SETUP, 0.0, -1, "cannot create the SUNDIALS context");
        return NULL;
    }
    if (sd->y && sd->ny == ny)
        return sd->y;
    cvode_release(sd);
    sd->y = N_VNew_Serial(ny, sd->ctx);
    if (!sd->y)
        set_failure(&sd->w, SIM_FAIL_SETUP, 0.0, -1, "out of memory");
    return sd->y;
}

/* CVODE at t0 from the state in sd->y: CVodeReInit of the memory kept from
 * the last run of the same size (counters, history and step size start
 * afresh, the allocations stay), or a new memory with its dense linear
 * solver. Then this run's tolerances and end. Returns 0 or -1 after
 * set_failure. */
static int cvode_start(sim_data *sd, double t0, double tend)
{
    sim_ws *w = &sd->w;
    int ny = (int)N_VGetLength(sd->y);
    if (sd->cv && sd->ny == ny) {
        if (CVodeReInit(sd->cv, t0, sd->y) != CV_SUCCESS) {
            set_failure(w, SIM_FAIL_SETUP, 0.0, -1, "cannot set up the CVODE integrator");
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
            set_failure(w, SIM_FAIL_SETUP, 0.0, -1, "cannot set up the CVODE integrator");
            return -1;
        }
        sd->A = SUNDenseMatrix(ny, ny, sd->ctx);
        sd->ls = sd->A ? SUNLinSol_Dense(sd->y, sd->A, sd->ctx) : NULL;
        if (!sd->ls || CVodeSetLinearSolver(sd->cv, sd->ls, sd->A) != CV_SUCCESS ||
            CVodeSetJacFn(sd->cv, fd_jacobian) != CV_SUCCESS) {
            set_failure(w, SIM_FAIL_SETUP, 0.0, -1, "cannot set up the CVODE linear solver");
            return -1;
        }
        sd->ny = ny;
    }
    if (CVodeSStolerances(sd->cv, w->task.rtol, w->task.atol) != CV_SUCCESS ||
        CVodeSetStopTime(sd->cv, tend) != CV_SUCCESS) {
        set_failure(w, SIM_FAIL_SETUP, 0.0, -1, "cannot set up the CVODE integrator");
        return -1;
    }
    return 0;
}

/* Stage: an integrated run (compliant joints, or a redundant arm), CVODE
 * between output samples. */
static void run_integrated(sim_data *sd, eva_result *r, long n)
{
    sim_ws *w = &sd->w;
    N_Vector y;
    void *cv;
    double *yy, t0 = 0.0;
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
    if (integrated_eval(w, t0, yy) != 0 || store(w, r, t0) != 0)
        return;
    if (cvode_start(sd, t0, r->duration) != 0) {
        cvode_release(sd); /* half made: the next run starts afresh */
        return;
    }
    cv = sd->cv;

    for (k = 1; k < n; k++) {
        double t = sample_time(w->s, r->duration, k, n), tret = 0.0;
        long used = 0;
        int flag;
        /* The whole run shares one step budget, so that a stiff joint fails
         * in seconds instead of grinding through every sample. */
        CVodeGetNumSteps(cv, &used);
        CVodeSetMaxNumSteps(cv, SIM_MAX_STEPS - used < 200000 ? SIM_MAX_STEPS - used : 200000);
        flag = CVode(cv, t, y, &tret, CV_NORMAL);
        if (flag == CV_TOO_MUCH_WORK && CVodeGetNumSteps(cv, &used) == CV_SUCCESS &&
            used >= SIM_MAX_STEPS && !w->rhs_fail_reason[0]) {
            set_failure(w, SIM_FAIL_STEPS, tret, -1,
                        "integrator failure: more than " SIM_MAX_STEPS_TEXT " steps (a very "
                        "long run or stiff joints: shorten the run, lower stiffness or "
                        "damping, or raise solver.rtol)");
            break;
        }
        if (flag < 0) {
            char why[160];
            if (w->rhs_fail_reason[0]) {
                /* CVODE gave up because the constraint could not be met. */
                set_failure(w, w->rhs_fail_kind, w->rhs_fail_t, w->rhs_fail_joint,
                            w->rhs_fail_reason);
            } else if (w->nc > 0 && w->cond < MIXED_PREDICT_COND) {
                /* The integrator gave up where the arm is close to singular:
                 * the accelerations it needs to hold the path grow without
                 * bound there (the legs take them up), which is the cause. */
                set_failure(w, SIM_FAIL_SINGULAR, tret, ik_singular_joint(w->m, &w->ik, w->q),
                            "the arm nears a singular posture: the accelerations that hold "
                            "the path grow without bound");
            } else {
                char *flagname = CVodeGetReturnFlagName(flag); /* malloc'd by CVODE */
                snprintf(why, sizeof why, "integrator failure (%s%s%.100s)",
                         flagname ? flagname : "?", w->cvode_msg[0] ? ": " : "",
                         w->cvode_msg);
                free(flagname);
                set_failure(w, SIM_FAIL_INTEGRATOR, tret, -1, why);
            }
            break;
        }
        w->rhs_fail_reason[0] = '\0';
        /* The output sample: the exact constraint at t, then torques. */
        if (integrated_eval(w, t, yy) != 0)
            break;
        if (store(w, r, t) != 0 || stop_requested(w, t))
            break;
    }
    {
        long steps = 0, nfe = 0;
        CVodeGetNumSteps(cv, &steps);
        CVodeGetNumRhsEvals(cv, &nfe);
        r->steps = steps;
        r->rhs_evals = nfe;
    }
    {
        long steps = 0, nfe = 0;
        CVodeGetNumSteps(cv, &steps);
        CVodeGetNumRhsEvals(cv, &nfe);
        r->steps = steps;
        r->rhs_evals = nfe;
    }
}

int sim_check(const eva_model *m, const eva_scenario *s, eva_diag *d)
{
    sim_ws *w = malloc(sizeof *w);
    int rc;
    if (!w)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    rc = classify(w, m, s, d);
    free(w);
    if (rc == 0 && sim_sample_count(s, NULL, d) < 0)
        rc = -1;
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
    cvode_release(sd);
    if (sd->ctx)
        SUNContext_Free(&sd->ctx);
    free(sd);
}

eva_outcome sim_run(const eva_model *m, const eva_scenario *s, eva_result *r, eva_diag *d)
{
    return sim_run_stoppable(m, s, r, d, NULL, NULL);
}

eva_outcome sim_run_stoppable(const eva_model *m, const eva_scenario *s, eva_result *r, eva_diag *d,
                      sim_stop_fn stop, void *user)
{
    sim_data *sd = sim_data_new();
    eva_outcome rc;
    if (!sd) {
        eva_diag_set(d, NULL, 0, 0, "out of memory");
        return EVA_OUTCOME_INVALID;
    }
    rc = sim_run_data(sd, m, s, r, d, stop, user);
    sim_data_free(sd);
    return rc;
}

eva_outcome sim_run_data(sim_data *sd, const eva_model *m, const eva_scenario *s, eva_result *r,
                 eva_diag *d, sim_stop_fn stop, void *user)
{
    sim_ws *w = &sd->w;
    double T = 0.0;
    long n;

    /* Stage 1: what kind of run, how many samples; the result's arrays
     * (re)allocated only when they are too small. */
    n = sim_sample_count(s, &T, d);
    if (n < 0)
        return EVA_OUTCOME_INVALID;
    if (classify(w, m, s, d) != 0 || prepare(w, d) != 0)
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
        run_integrated(sd, r, n);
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
            snprintf(r->fail_reason, sizeof r->fail_reason, "%.100s; before that: %.44s",
                     w->reach_reason, w->fail_reason);
        }
    }

    /* Stage 4: suit, muscle and strength of every sample kept. */
    musc_fill(m, s, r);
    return r->failed ? EVA_OUTCOME_FAILED : EVA_OUTCOME_OK;
}

/* sim_impl.h — private to sim.c and sim_integrate.c: the run workspace
 * (sim_ws, CVODE's user data), the run data that holds it with the CVODE
 * memory, and the stages the two files share. Nothing else includes it. */
#ifndef EVA_SIM_IMPL_H
#define EVA_SIM_IMPL_H

#include "sim.h"

#include <stddef.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_dense.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "dynamics.h"
#include "ik.h"
#include "kinematics.h"
#include "muscle.h"
#include "path.h"
#include "reach.h"
#include "trajectory.h"

#define SIM_MAX_STEPS 1000000L      /* integrator steps in one run (a few seconds) */
#define SIM_MAX_STEPS_TEXT "1000000"
#define SIM_SQRT_EPS 1.4901161193847656e-08 /* sqrt(DBL_EPSILON), difference quotients */

/* Run workspace: what one run needs besides the const model and task. */
typedef struct {
    const eva_model *m;          /* the model */
    const eva_task *task;        /* what the run reads: the scenario compiled (scn_compile);
                                  * the caller's, for the length of the run */
    int nq;                      /* coordinates */
    int endpoint;                /* endpoint body */
    int nd, nc;                  /* driven, compliant joints */
    int drv[EVA_MAX_BODIES];     /* driven coordinates */
    int cmp[EVA_MAX_BODIES];     /* compliant coordinates */
    uint64_t jmask;              /* bit r set for each driven or compliant coordinate r */
    double q0[EVA_MAX_BODIES];   /* rad, start angles */
    double rest[EVA_MAX_BODIES]; /* rad, spring rest angles */
    double kk[EVA_MAX_BODIES];   /* N*m/rad, spring stiffness on the model (lumped) */
    double cc[EVA_MAX_BODIES];   /* N*m*s/rad, damping on the model (lumped) */
    suit_joint suit[EVA_MAX_BODIES]; /* the suit on the model (lumped; muscle.h) */
    double scale;                /* reported torque / model torque */
    musc_plan musc;              /* suit, muscle and strength of each stored sample */
    ik_problem ik;               /* endpoint inverse kinematics */
    uint64_t moved;              /* bodies the compliant joints move and the driven ones do not
                                  * (bit per body) */
    int arm_rides;               /* 1: the compliant joints move the arm only with its base
                                  * (mixed_system updates `moved`, solves the arm in its frame) */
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
    double tcs_of;               /* rad, the target angle tcs is for (NaN: none) */
    double tcs[2];               /* its cos and sin, for the closed form */
    kin_pos kp;                  /* positions at q */
    double t_prev;               /* s, time of the last accepted state */
    double cond;                 /* conditioning of the arm there, 0..1 (ik_factorise) */
    ik_factor fac;               /* the arm's factorisation at q (rates, accelerations) */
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
    /* stopping from outside (sim_run_task's stop) */
    sim_stop_fn stop;            /* NULL: runs to the end */
    void *stop_user;             /* its argument */
    double next_poll;            /* s (monotonic clock), when to call stop next */
    /* Scratch of each evaluation of a compliant run (mixed_system writes
     * both before anything reads them), last so that the state above can
     * be cleared and saved without their 64 kB (SIM_WS_STATE). */
    double sys[EVA_MAX_BODIES][EVA_MAX_BODIES]; /* the reduced system of the compliant rows
                                                 * (kg*m^2, column-major) */
    double M[EVA_MAX_BODIES * EVA_MAX_BODIES];  /* kg*m^2, the mass matrix, nq x nq */
} sim_ws;

/* Bytes of sim_ws that hold state: everything before the scratch. */
#define SIM_WS_STATE offsetof(sim_ws, sys)

/* Run data: the workspace and the CVODE memory, kept from run to run. */
struct sim_data {
    sim_ws w;              /* the run workspace (CVODE's user data) */
    SUNContext ctx;        /* SUNDIALS context, NULL until the first integrated run */
    N_Vector y;            /* integrator state, ny entries */
    SUNMatrix A;           /* dense ny x ny iteration matrix */
    SUNLinearSolver ls;    /* the Newton systems on A (cvlin.h) */
    void *cv;              /* CVODE memory */
    int ny;                /* length the vectors above were made for, 0 when none */
};
#define MIXED_PREDICT_COND 0.05 /* conditioning above which compliant runs predict */

/* Record the run's first failure (later ones are ignored). */
void sim_set_failure(sim_ws *w, sim_fail_kind kind, double t, int joint, const char *reason);

/* The arm is singular at t: the failure, against the joint responsible. */
void sim_fail_singular(sim_ws *w, double t);

/* Driven joints for the target in w->target at t and their rates:
 * closed form (in the arm's base frame when `was` is not NULL: the arm's
 * positions in w->kp are from before its base left `was`), else Newton
 * (from the predicted posture when `predict`; see sim.c); 0 or -1 after
 * sim_set_failure. */
int sim_solve_driven(sim_ws *w, double t, const double v[3], double *J, int predict,
                     const ik_base *was);

/* Warm start of the next solve at t from the last solved state. */
void sim_predict_driven(sim_ws *w, double t);

/* Copy the workspace state into the next sample of r; -1 after
 * sim_set_failure when the state cannot be stored (reach, overflow). */
int sim_store(sim_ws *w, eva_result *r, double t);

/* Nonzero (after recording the failure at t) when the stop function asks. */
int sim_stop_requested(sim_ws *w, double t);

/* Time of output sample i of n over [0, T]. */
double sim_sample_time(const eva_task *t, double T, long i, long n);

/* Release the CVODE memory, vectors, matrix and solver (not the context). */
void sim_cvode_release(sim_data *sd);

/* Stage, before a compliant run: each compliant joint moves enough
 * inertia for its equation of motion to be solved and its accelerations
 * to mean something (sim_integrate.c says how much). Returns 0 or -1 with
 * diag; the workspace is left as it was. */
int sim_check_inertia(sim_ws *w, eva_diag *d);

/* Stage: the integrated run (compliant or redundant arm), sample by sample. */
void sim_run_integrated(sim_data *sd, eva_result *r, long n);

#endif

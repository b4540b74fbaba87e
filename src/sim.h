/* sim.h — running a compiled task on its model: the run state ("mjData").
 *
 * sim_run_task() reads a const model and the const task compiled from the
 * scenario against it (scn_compile, task.h) and writes an eva_result: one
 * row per output sample with every joint's angle, rate, acceleration and
 * torque, and the endpoint pose. Nothing else writes run data; reports and
 * the explorer only read it. The run knows nothing of the scenario: its
 * messages about bad input take the file and the keys' positions from the
 * task.
 *
 * Three outcomes (eva_outcome, sim_fail.h):
 *   EVA_OUTCOME_OK (0)        the run completed;
 *   EVA_OUTCOME_FAILED (1)    numerical trouble (target out of reach, singular arm, integrator
 *       failure): result->failed is set with the time, joint, kind and
 *       reason, and the samples computed up to then are kept;
 *  EVA_OUTCOME_INVALID (-1)  the scenario cannot be run on this model (bad input: e.g. fewer than
 *       three driven joints); diag names the joints.
 */
#ifndef EVA_SIM_H
#define EVA_SIM_H

#include "diag.h"
#include "model.h"
#include "sim_fail.h"
#include "task.h"

typedef struct {
    int nq;              /* joints (model coordinates) per sample */
    int n;               /* samples stored */
    int cap;             /* samples allocated */
    double duration;     /* s, planned end time of the run */
    double *t;           /* [n] s */
    double *q;           /* [n*nq] rad, joint angles */
    double *qd;          /* [n*nq] rad/s */
    double *qdd;         /* [n*nq] rad/s^2 */
    double *tau;         /* [n*nq] N*m, reported torque (per side when bilateral) */
    double *pose;        /* [n*3] endpoint c.m. x (m), y (m), angle (rad) */
    double *target;      /* [n*3] prescribed endpoint pose, same units */
    double *suit;        /* [n*nq] N*m, suit torque on the joint (muscle.h), same scale as tau */
    double *muscle;      /* [n*nq] N*m, tau - suit: what the astronaut supplies */
    double *strength_lo; /* [n*nq] N*m (<= 0), strength for negative torque; NaN: no data */
    double *strength_hi; /* [n*nq] N*m (>= 0), strength for positive torque; NaN: no data */
    double torque_scale; /* reported torque = model torque * torque_scale (0.5 bilateral) */
    int compliant;       /* 1 when compliant joints are present */
    int integrated;      /* 1 when CVODE integrated it (compliant or redundant arm) */
    long steps;          /* integrator steps (integrated runs) */
    long rhs_evals;      /* right-hand-side evaluations (integrated runs) */
    long ik_iterations;  /* Newton iterations over the whole run */
    int failed;          /* 1 when the run stopped early */
    double fail_t;       /* s, time of the failure */
    int fail_joint;      /* coordinate concerned, -1 if none */
    sim_fail_kind fail_kind; /* cause of the failure, SIM_FAIL_NONE when none */
    char fail_reason[160]; /* detail text, e.g. "target out of reach" */
} eva_result;

/* Zero-initialised result (no allocation). */
void sim_result_init(eva_result *r);

/* Release the sample arrays. */
void sim_result_free(eva_result *r);

/* Check that the task can run on the model (driven-joint count, modes,
 * endpoint, sample count), without running it. Returns 0 or -1 with diag. */
int sim_check(const eva_model *m, const eva_task *t, eva_diag *d);

/* Run data ("mjData"): the workspace of a run and the CVODE memory (its
 * context, state vector, dense matrix and linear solver), allocated on
 * first use and kept from run to run: the next integrated run of the same
 * size starts with CVodeReInit instead of new allocations. Everything a run
 * computes is rewritten at its start, so a run gives the same samples on
 * fresh or reused data. One per thread of runs (the session holds one,
 * each sweep worker one); not shared between threads. */
typedef struct sim_data sim_data;

/* New, empty run data (NULL when out of memory). */
sim_data *sim_data_new(void);

/* Release run data and its CVODE memory (NULL is allowed). */
void sim_data_free(sim_data *sd);

/* Asked about every 50 ms of a run: nonzero stops it. */
typedef int (*sim_stop_fn)(void *user);

/* Run the task compiled against m (see the outcomes above) on the run
 * data sd, or on fresh run data for this run when sd is NULL. The result's
 * arrays are (re)allocated only when too small; r may be reused across
 * runs. `stop` (may be NULL) can end the run early: it then stops as
 * failed, "stopped before the end (interrupted)", at the last sample, with
 * the samples so far kept (outcome 1). */
eva_outcome sim_run_task(sim_data *sd, const eva_model *m, const eva_task *t, eva_result *r,
                         eva_diag *d, sim_stop_fn stop, void *user);

/* Number of samples and end time the task asks for; -1 with diag when
 * over EVA_MAX_SAMPLES or otherwise impossible. The path is laid out in the
 * workspace of the run data sd (it is scratch there: a run rewrites it);
 * sd NULL allocates a workspace for the call. */
long sim_sample_count(sim_data *sd, const eva_task *t, double *duration, eva_diag *d);

#endif

/* ik.h — inverse kinematics of the endpoint pose (pure maths).
 *
 * The driven joints are solved so that the endpoint body's c.m. pose (x, y,
 * angle) matches a target, the other joints held as given. Newton on the
 * analytic Jacobian with step control (step limit, backtracking, and
 * Levenberg-Marquardt damping near a singularity), warm-started by the
 * caller. Linear algebra is SUNDIALS' small dense LU / Cholesky. Exactly
 * three driven joints give the unique solution; more give the minimum-norm
 * step (the least-squares solution of the rates and accelerations),
 * weighted: with joint weights w the rates minimise sum w_j x_j^2, so a
 * heavily weighted joint moves less (all weights 1: the plain minimum norm).
 */
#ifndef EVA_IK_H
#define EVA_IK_H

#include "kinematics.h"
#include "model.h"

typedef enum {
    IK_OK = 0,          /* converged, arm well conditioned */
    IK_OUT_OF_REACH,    /* no posture reaches the target */
    IK_SINGULAR,        /* reached, but the arm is singular (e.g. elbow straight) */
    IK_NO_CONVERGENCE   /* Newton did not converge for another reason */
} ik_status;

typedef struct {
    int endpoint;          /* body whose c.m. pose is prescribed */
    int nd;                /* driven coordinates, >= 3 */
    int d[EVA_MAX_BODIES]; /* their coordinate indices */
    uint64_t dmask;        /* bit d[i] set for each driven coordinate */
    int chain[3];          /* three driven: their coordinates from ground outward */
    int base;              /* three driven: the body inboard of chain[0]'s, -1 ground */
    double len;            /* m, length scale: position residuals are scaled by 1/len */
    double inv_len;        /* 1/m, 1 / len: the scaling multiplies by it (no division) */
    double tol;            /* convergence bound on the scaled residual (dimensionless) */
    int max_iter;          /* Newton iterations per solve */
    double max_step;       /* rad, largest change of one joint per iteration */
    double sing_tol;       /* conditioning below which the arm counts as singular */
    double wscale[EVA_MAX_BODIES]; /* 1/sqrt(weight) of each driven joint (dimensionless),
                                    * 1 unless ik_set_weights() */
} ik_problem;

/* LU factors of a 3x3 matrix with partial pivoting, column-major as
 * SUNDIALS' dense routines keep them (lu[j] is column j). */
typedef struct {
    double lu[3][3];  /* unit-lower and upper factors, column-major */
    double rpiv[3];   /* 1 / lu[k][k], the reciprocal pivots (1/units of a) */
    int piv[3];       /* row swapped with row k at step k */
    int perm[3];      /* the swaps in one: row i of P b is b[perm[i]] */
    double cond;      /* smallest over largest |pivot|, 0 when singular (1) */
} ik_lu3;

/* Factorise the 3x3 matrix with columns a[j]: SUNDIALS' denseGETRF for
 * n = 3 written out (the same pivots, the same operations in the same
 * order, so the same factors; the bench's "3x3 LU + solve" rows compare
 * the two), without branches on the data but the zero-pivot check.
 * Keeps the reciprocal pivots the elimination computes (f->rpiv) for the
 * solves. Returns the conditioning measure f->cond (0 when a pivot is
 * zero). */
double ik_lu3_factor(const double a[3][3], ik_lu3 *f);

/* Solve with the factors in place: b (3) becomes the solution. denseGETRS
 * for n = 3 in its order, but multiplying by the reciprocal pivots where
 * it divides by the pivots: within a rounding of it, not bit for bit. */
void ik_lu3_solve(const ik_lu3 *f, double b[3]);

/* The factorisation of the arm's scaled driven Jacobian J_D at one posture,
 * returned by ik_factorise and passed to ik_fsolve for every right-hand
 * side with that Jacobian (a sample's rates and accelerations; a compliant
 * run's constraint). Square arms keep an LU; wide ones their columns (each
 * solve is a Cholesky of J_D J_D^T). */
typedef struct {
    double cols[EVA_MAX_BODIES][3]; /* scaled columns of J_D (m/m, rad/rad) */
    ik_lu3 lu;                      /* their LU (three driven joints) */
    double cond;                    /* conditioning measure, 0..1 (1 best) */
} ik_factor;

/* Factorise J_D (J is 3 x nq, row-major, the endpoint Jacobian) into f.
 * Returns 0, or -1 when singular (f->cond below pr->sing_tol). */
int ik_factorise(const ik_problem *pr, const double *J, int nq, ik_factor *f);

/* Minimum-norm x[nd] of J_D x = b with the factorisation f. Returns 0, or
 * -1 when singular (a wide arm's f->cond is updated by each solve). */
int ik_fsolve(const ik_problem *pr, ik_factor *f, const double b[3], double *x);

/* ik_fsolve for nrhs right-hand sides b[k] with the one factorisation:
 * x[k] the solution for b[k], the same values. Returns 0, or -1 when
 * singular. */
int ik_fsolve_n(const ik_problem *pr, ik_factor *f, int nrhs, const double (*b)[3],
                double (*x)[EVA_MAX_BODIES]);

/* Fill the problem for `endpoint` and driven coordinates d[nd]; the length
 * scale is taken from the geometry at q (rad). */
void ik_setup(ik_problem *pr, const eva_model *m, int endpoint, const int *d, int nd,
              const double *q);

/* Weights w[nd] (> 0, dimensionless) of the driven joints for the
 * minimum-norm solutions with more than three driven joints. */
void ik_set_weights(ik_problem *pr, const double *w);

/* Solve the driven entries of q[nq] (rad, in place, warm start on entry) for
 * target (x m, y m, angle rad). IK_OK says converged; whether the arm is
 * singular there is told by the next ik_lsolve (the rates). On return kp
 * holds the positions at q and *iters (may be NULL) the iterations used. */
ik_status ik_solve(const eva_model *m, const ik_problem *pr, const double target[3],
                   double *q, kin_pos *kp, int *iters);

/* ik_solve with kp already holding the positions at q on entry (the
 * caller moved some joints and updated them, e.g. kin_positions_update):
 * saves the first evaluation. */
ik_status ik_solve_at(const eva_model *m, const ik_problem *pr, const double target[3],
                      double *q, kin_pos *kp, int *iters);

/* Closed form for exactly three driven pins (all between ground and the
 * endpoint, as the problem requires): the driven entries of q (rad) moved
 * so that the endpoint reaches target, from the positions kp at q, keeping
 * the side the arm bends to now. Two atan2 (asin for a small turn), no
 * iteration; tcs, the cos and sin of target[2], saves the one sincos
 * (NULL: computed here, from the turn the endpoint has to make).
 * Returns 0, or -1 (q untouched) when it does not apply: not three driven
 * joints, target out of reach, or the arm (nearly) straight or folded,
 * where the side to bend to is Newton's to find. kp is not updated. */
int ik_closed_form(const eva_model *m, const ik_problem *pr, const double target[3],
                   const double tcs[2], double *q, const kin_pos *kp);

/* ik_closed_form checked: kp (the positions at q on entry) is updated and
 * the residual must be within the tolerance. IK_OK then, with *iters 1 (0
 * when q reached the target already); otherwise q and kp are as on entry,
 * *iters is 0 and IK_NO_CONVERGENCE says to use ik_solve_at. */
ik_status ik_solve_closed(const eva_model *m, const ik_problem *pr, const double target[3],
                          double *q, kin_pos *kp, int *iters);

/* Where the arm's base (pr->base) is, kept before the joints inboard of
 * the arm move it (ik_solve_closed_moved). */
typedef struct {
    double com[2]; /* m, the base's c.m. */
    double cs[2];  /* cos and sin of its angle */
    double theta;  /* rad, its angle */
} ik_base;

/* The base's pose from the positions kp (pr->base >= 0). */
void ik_base_save(const ik_problem *pr, const kin_pos *kp, ik_base *was);

/* ik_solve_closed after joints inboard of the arm moved its base from
 * `was` (ik_base_save) to where kp has it now: kp holds the positions at
 * q of every body but the arm's (the bodies the driven joints move), which
 * are still those from before, so the posture is solved in the base's
 * frame, where they hold, and the arm's positions are updated after. On
 * return kp holds the positions at q for every body; otherwise as
 * ik_solve_closed. With was NULL (the arm's positions current): ik_solve_closed.
 * tcs (may be NULL) holds the cos and sin of target[2] (ik_closed_form). */
ik_status ik_solve_closed_moved(const eva_model *m, const ik_problem *pr, const double target[3],
                                const double tcs[2], const ik_base *was, double *q, kin_pos *kp,
                                int *iters);

/* Minimum-norm solution x[nd] of J_D x = b, where J (3 x nq, row-major) is
 * the endpoint Jacobian and J_D its driven columns. *cond (may be NULL)
 * receives a conditioning measure in [0, 1] (1 best). Returns 0, or -1 when
 * singular (cond below pr->sing_tol). */
int ik_lsolve(const ik_problem *pr, const double *J, int nq, const double b[3], double *x,
              double *cond);

/* The same for nrhs right-hand sides b[k] with one Jacobian: x[k] holds
 * the solution for b[k]. Returns 0, or -1 when singular. */
int ik_lsolve_n(const ik_problem *pr, const double *J, int nq, int nrhs, const double (*b)[3],
                double (*x)[EVA_MAX_BODIES], double *cond);

/* Minimum-norm solution as above, computed as x = W^-1 J_D^T y with
 * y = (J_D W^-1 J_D^T)^-1 b (W the weights), and y returned too (units of b per (m/rad)^2): the
 * resolved-rate acceleration needs it. Returns 0, or -1 when singular. */
int ik_lsolve_dual(const ik_problem *pr, const double *J, int nq, const double b[3],
                   double *x, double y[3]);

/* The driven joint most responsible for a singularity at q: the one whose
 * motion changes the arm's manipulability most (an elbow at straight arm).
 * Returns a coordinate index. */
int ik_singular_joint(const eva_model *m, const ik_problem *pr, const double *q);

/* Manipulability sqrt(det(J_D J_D^T)) of the scaled Jacobian at q. */
double ik_manipulability(const eva_model *m, const ik_problem *pr, const double *q);

/* "target out of reach", ... */
const char *ik_status_text(ik_status s);

#endif

/* test_cvlin.c — the Newton-system solver against the full matrix: the
 * residual of A x = b computed from A itself (not from the Schur
 * complement the solver uses), the solution of SUNLinSol_Dense on the same
 * matrix, the fallback on matrices without the structure, a singular S
 * reported as a recoverable failure, and CVODE integrating damped
 * oscillators with it against their closed form. */
#include "testutil.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "cvlin.h"

#define MAXN 6 /* largest n (state of 2n) tried */

/* A = I - gamma J for J = [[0, I], [Jq, Jv]] (n x n blocks, column-major
 * jq[j][i] = Jq(i, j)), formed as CVODE forms it: J copied, scaled by
 * -gamma, I added (SUNMatScaleAddI). */
static void newton_matrix(SUNMatrix A, int n, double gamma, double jq[][MAXN],
                          double jv[][MAXN])
{
    int i, j;
    SUNMatZero(A);
    for (i = 0; i < n; i++) {
        SM_ELEMENT_D(A, i, n + i) = 1.0;
        for (j = 0; j < n; j++) {
            SM_ELEMENT_D(A, n + i, j) = jq[j][i];
            SM_ELEMENT_D(A, n + i, n + j) = jv[j][i];
        }
    }
    assert_int_equal(SUNMatScaleAddI(-gamma, A), 0);
}

/* Random blocks: Jq of stiffness over inertia (up to -1e3 1/s^2 on the
 * diagonal), Jv of damping (down to -50 1/s), coupled; gamma of a BDF
 * step (1e-4 .. 0.1 s). */
static double random_blocks(uint64_t *st, int n, double jq[][MAXN], double jv[][MAXN])
{
    int i, j;
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            jq[j][i] = tu_rand(st, -50.0, 50.0) - (i == j ? tu_rand(st, 0.0, 1e3) : 0.0);
            jv[j][i] = tu_rand(st, -5.0, 5.0) - (i == j ? tu_rand(st, 0.0, 50.0) : 0.0);
        }
    return pow(10.0, tu_rand(st, -4.0, -1.0));
}

/* max |A x - b| over max(|A| |x|) + max |b|: the backward error, from the
 * full matrix. */
static double residual(SUNMatrix A, const double *x, const double *b, int ny)
{
    double worst = 0.0, scale = 0.0;
    int i, j;
    for (i = 0; i < ny; i++) {
        double r = -b[i], s = fabs(b[i]);
        for (j = 0; j < ny; j++) {
            r += SM_ELEMENT_D(A, i, j) * x[j];
            s += fabs(SM_ELEMENT_D(A, i, j) * x[j]);
        }
        worst = fmax(worst, fabs(r));
        scale = fmax(scale, s);
    }
    return worst / scale;
}

/* Solve A x = b with ls (setup on a copy of A, as the solver may factorise
 * it in place) into x; the setup's return. */
static int solve_with(SUNLinearSolver ls, SUNMatrix A, SUNMatrix work, N_Vector x, N_Vector b)
{
    int rc;
    assert_int_equal(SUNMatCopy(A, work), 0);
    assert_int_equal(SUNLinSolInitialize(ls), 0);
    rc = SUNLinSolSetup(ls, work);
    if (rc == 0)
        assert_int_equal(SUNLinSolSolve(ls, work, x, b, 0.0), 0);
    return rc;
}

typedef struct {
    SUNContext ctx;
    N_Vector b, x, xd;    /* right-hand side, this solver's and the library's x */
    SUNMatrix A, w1, w2;  /* the matrix and the two solvers' working copies */
    SUNLinearSolver mine; /* cvlin */
    SUNLinearSolver dense; /* SUNLinSol_Dense */
} rig;

static void rig_make(rig *r, int ny)
{
    assert_int_equal(SUNContext_Create(NULL, &r->ctx), 0);
    r->b = N_VNew_Serial(ny, r->ctx);
    r->x = N_VClone(r->b);
    r->xd = N_VClone(r->b);
    r->A = SUNDenseMatrix(ny, ny, r->ctx);
    r->w1 = SUNMatClone(r->A);
    r->w2 = SUNMatClone(r->A);
    r->mine = cvlin_new(r->b, r->A, r->ctx);
    r->dense = SUNLinSol_Dense(r->b, r->A, r->ctx);
    assert_non_null(r->mine);
    assert_non_null(r->dense);
}

static void rig_free(rig *r)
{
    SUNLinSolFree(r->mine);
    SUNLinSolFree(r->dense);
    SUNMatDestroy(r->A);
    SUNMatDestroy(r->w1);
    SUNMatDestroy(r->w2);
    N_VDestroy(r->b);
    N_VDestroy(r->x);
    N_VDestroy(r->xd);
    SUNContext_Free(&r->ctx);
}

/* Structured 6x6 systems (n = 3): backward error at rounding level, and
 * the library's solution to 1e-12. */
static void test_structured_solves(void **state)
{
    uint64_t st = 1717;
    int rep, i;
    rig r;
    (void)state;
    rig_make(&r, 6);
    for (rep = 0; rep < 1000; rep++) {
        double jq[MAXN][MAXN], jv[MAXN][MAXN], g = random_blocks(&st, 3, jq, jv);
        double *x = NV_DATA_S(r.x), *xd = NV_DATA_S(r.xd), xmax = 0.0;
        newton_matrix(r.A, 3, g, jq, jv);
        for (i = 0; i < 6; i++)
            NV_Ith_S(r.b, i) = tu_rand(&st, -1.0, 1.0) * (i < 3 ? 1e-6 : 1e-3);
        assert_int_equal(solve_with(r.mine, r.A, r.w1, r.x, r.b), 0);
        assert_true(cvlin_structured(r.mine));
        assert_true(residual(r.A, x, NV_DATA_S(r.b), 6) < 1e-14);
        assert_int_equal(solve_with(r.dense, r.A, r.w2, r.xd, r.b), 0);
        for (i = 0; i < 6; i++)
            xmax = fmax(xmax, fabs(xd[i]));
        for (i = 0; i < 6; i++)
            assert_true(fabs(x[i] - xd[i]) <= 1e-12 * xmax);
    }
    rig_free(&r);
}

/* x and b the same vector (allowed by the API): the same solution. */
static void test_solve_in_place(void **state)
{
    uint64_t st = 99;
    double jq[MAXN][MAXN], jv[MAXN][MAXN], g;
    rig r;
    int i;
    (void)state;
    rig_make(&r, 6);
    g = random_blocks(&st, 3, jq, jv);
    newton_matrix(r.A, 3, g, jq, jv);
    for (i = 0; i < 6; i++)
        NV_Ith_S(r.b, i) = tu_rand(&st, -1.0, 1.0);
    assert_int_equal(solve_with(r.mine, r.A, r.w1, r.x, r.b), 0);
    assert_int_equal(SUNLinSolSolve(r.mine, r.w1, r.b, r.b, 0.0), 0);
    assert_memory_equal(NV_DATA_S(r.x), NV_DATA_S(r.b), 6 * sizeof(double));
    rig_free(&r);
}

/* Matrices the Schur path does not take (a full random one, odd size, a
 * top-right block whose diagonal differs in one place, a top-left with one
 * entry off the identity, structured ones of n = 1, 2 and 6): factorised
 * whole by SUNDIALS' dense LU, so the same solution as SUNLinSol_Dense to
 * the bit. */
static void test_fallback(void **state)
{
    static const int sizes[] = {6, 5, 6, 6, 2, 4, 12};
    uint64_t st = 4711;
    int kind, i, j;
    (void)state;
    for (kind = 0; kind < 7; kind++) {
        int ny = sizes[kind];
        rig r;
        rig_make(&r, ny);
        if (kind < 2) {
            for (j = 0; j < ny; j++)
                for (i = 0; i < ny; i++)
                    SM_ELEMENT_D(r.A, i, j) = tu_rand(&st, -1.0, 1.0) + (i == j ? 3.0 : 0.0);
        } else {
            double jq[MAXN][MAXN], jv[MAXN][MAXN], g = random_blocks(&st, ny / 2, jq, jv);
            newton_matrix(r.A, ny / 2, g, jq, jv);
            if (kind == 2)
                SM_ELEMENT_D(r.A, 2, 5) *= 1.0 + 1e-15;
            else if (kind == 3)
                SM_ELEMENT_D(r.A, 0, 1) = 1e-300;
        }
        for (i = 0; i < ny; i++)
            NV_Ith_S(r.b, i) = tu_rand(&st, -1.0, 1.0);
        assert_int_equal(solve_with(r.mine, r.A, r.w1, r.x, r.b), 0);
        assert_false(cvlin_structured(r.mine));
        assert_true(residual(r.A, NV_DATA_S(r.x), NV_DATA_S(r.b), ny) < 1e-14);
        assert_int_equal(solve_with(r.dense, r.A, r.w2, r.xd, r.b), 0);
        assert_memory_equal(NV_DATA_S(r.x), NV_DATA_S(r.xd), (size_t)ny * sizeof(double));
        rig_free(&r);
    }
}

/* A singular S (row 0 of S = A22 + gamma A21 exactly zero: Jv row 0 zero,
 * Jq(0, 0) = 1/gamma^2, the rest of Jq's row 0 zero; row 0 of the lower
 * block is then -2 times row 0 of the upper one, so A is singular as
 * well): setup fails recoverably (positive, SUNLinSol_Dense's
 * SUNLS_LUFACT_FAIL) and says so in lastflag; the same matrix made regular
 * sets up. */
static void test_singular_schur(void **state)
{
    uint64_t st = 5;
    double jq[MAXN][MAXN], jv[MAXN][MAXN], g = 0.5;
    int j;
    rig r;
    (void)state;
    rig_make(&r, 6);
    random_blocks(&st, 3, jq, jv);
    for (j = 0; j < 3; j++)
        jq[j][0] = jv[j][0] = 0.0;
    jq[0][0] = 1.0 / (g * g);
    newton_matrix(r.A, 3, g, jq, jv);
    assert_int_equal(solve_with(r.mine, r.A, r.w1, r.x, r.b), SUNLS_LUFACT_FAIL);
    assert_true(cvlin_structured(r.mine));
    assert_int_equal(SUNLinSolLastFlag(r.mine), 4);
    jv[0][0] = -1.0;
    newton_matrix(r.A, 3, g, jq, jv);
    assert_int_equal(solve_with(r.mine, r.A, r.w1, r.x, r.b), 0);
    assert_int_equal(SUNLinSolLastFlag(r.mine), 0);
    rig_free(&r);
}

/* The solver's interface: a direct solver, refuses a matrix of another
 * size or a vector that does not match. */
static void test_interface(void **state)
{
    SUNContext ctx;
    N_Vector y, y5;
    SUNMatrix A, B;
    SUNLinearSolver ls;
    long lrw, liw;
    (void)state;
    assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
    y = N_VNew_Serial(6, ctx);
    y5 = N_VNew_Serial(5, ctx);
    A = SUNDenseMatrix(6, 6, ctx);
    B = SUNDenseMatrix(4, 4, ctx);
    assert_null(cvlin_new(y5, A, ctx));
    ls = cvlin_new(y, A, ctx);
    assert_non_null(ls);
    assert_int_equal(SUNLinSolGetType(ls), SUNLINEARSOLVER_DIRECT);
    assert_int_equal(SUNLinSolSetup(ls, B), SUNLS_ILL_INPUT);
    assert_int_equal(SUNLinSolSpace(ls, &lrw, &liw), 0);
    assert_true(lrw > 0 && liw > 0);
    SUNLinSolFree(ls);
    SUNMatDestroy(A);
    SUNMatDestroy(B);
    N_VDestroy(y);
    N_VDestroy(y5);
    SUNContext_Free(&ctx);
}

/* Three uncoupled damped oscillators q'' = -w^2 q - 2 z w q' (y = [q, qd],
 * the compliant state's layout) from q = 1 at rest. */
static const double osc_w[3] = {3.0, 10.0, 30.0};  /* rad/s */
static const double osc_z[3] = {0.05, 0.3, 0.7};   /* damping ratio */

static int osc_rhs(sunrealtype t, N_Vector y, N_Vector yd, void *user)
{
    const double *q = NV_DATA_S(y);
    double *f = NV_DATA_S(yd);
    int i;
    (void)t;
    (void)user;
    for (i = 0; i < 3; i++) {
        f[i] = q[3 + i];
        f[3 + i] = -osc_w[i] * osc_w[i] * q[i] - 2.0 * osc_z[i] * osc_w[i] * q[3 + i];
    }
    return 0;
}

static int osc_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user,
                   N_Vector t1, N_Vector t2, N_Vector t3)
{
    int i;
    (void)t, (void)y, (void)fy, (void)user, (void)t1, (void)t2, (void)t3;
    SUNMatZero(J);
    for (i = 0; i < 3; i++) {
        SM_ELEMENT_D(J, i, 3 + i) = 1.0;
        SM_ELEMENT_D(J, 3 + i, i) = -osc_w[i] * osc_w[i];
        SM_ELEMENT_D(J, 3 + i, 3 + i) = -2.0 * osc_z[i] * osc_w[i];
    }
    return 0;
}

/* CVODE (BDF, Newton) with this solver: the closed-form solution at
 * t = 2 s to the tolerance, the structured path taken. */
static void test_cvode_oscillators(void **state)
{
    SUNContext ctx;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver ls;
    void *cv;
    double t = 0.0, T = 2.0;
    long nsetups = 0;
    int i;
    (void)state;
    assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
    y = N_VNew_Serial(6, ctx);
    for (i = 0; i < 6; i++)
        NV_Ith_S(y, i) = i < 3 ? 1.0 : 0.0;
    A = SUNDenseMatrix(6, 6, ctx);
    ls = cvlin_new(y, A, ctx);
    cv = CVodeCreate(CV_BDF, ctx);
    assert_non_null(cv);
    assert_int_equal(CVodeInit(cv, osc_rhs, 0.0, y), CV_SUCCESS);
    assert_int_equal(CVodeSStolerances(cv, 1e-10, 1e-12), CV_SUCCESS);
    assert_int_equal(CVodeSetLinearSolver(cv, ls, A), CV_SUCCESS);
    assert_int_equal(CVodeSetJacFn(cv, osc_jac), CV_SUCCESS);
    assert_int_equal(CVodeSetMaxNumSteps(cv, 100000), CV_SUCCESS);
    assert_int_equal(CVode(cv, T, y, &t, CV_NORMAL), CV_SUCCESS);
    assert_int_equal(CVodeGetNumLinSolvSetups(cv, &nsetups), CV_SUCCESS);
    assert_true(nsetups > 0);
    assert_true(cvlin_structured(ls));
    for (i = 0; i < 3; i++) {
        double w = osc_w[i], z = osc_z[i], wd = w * sqrt(1.0 - z * z);
        double q = exp(-z * w * t) * (cos(wd * t) + z * w / wd * sin(wd * t));
        assert_true(fabs(NV_Ith_S(y, i) - q) < 1e-7);
    }
    CVodeFree(&cv);
    SUNLinSolFree(ls);
    SUNMatDestroy(A);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_structured_solves),
        cmocka_unit_test(test_solve_in_place),
        cmocka_unit_test(test_fallback),
        cmocka_unit_test(test_singular_schur),
        cmocka_unit_test(test_interface),
        cmocka_unit_test(test_cvode_oscillators),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

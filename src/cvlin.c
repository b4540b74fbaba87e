/* cvlin.c — CVODE's Newton systems by the Schur complement of their
 * identity block (cvlin.h says why that is exact and when it applies). */
#include "cvlin.h"

#include <stdlib.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "ik.h"

typedef struct {
    sunindextype ny;     /* rows and columns of CVODE's matrix */
    int structured;      /* the last setup factorised S (1) or the whole matrix (0) */
    double gamma;        /* s, CVODE's gamma read from the top-right block at setup */
    ik_lu3 lu3;          /* S's factors */
    sunindextype *piv;   /* the whole matrix's pivots (ny), when factorised whole */
    sunindextype last;   /* the last setup's flag (cvlin.h) */
} cvlin_content;

#define CONTENT(S) ((cvlin_content *)(S)->content)

static SUNLinearSolver_Type cvlin_gettype(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID cvlin_getid(SUNLinearSolver S)
{
    (void)S;
    return SUNLINEARSOLVER_CUSTOM;
}

static int cvlin_initialize(SUNLinearSolver S)
{
    CONTENT(S)->last = SUNLS_SUCCESS;
    return SUNLS_SUCCESS;
}

/* The top blocks of the column-major 6x6 matrix a: 1 and *gamma when
 * the top-left is exactly I and the top-right exactly -gamma I, else 0. */
static int schur_blocks(double *const *a, double *gamma)
{
    int i, j;
    double g = -a[3][0];
    for (j = 0; j < 3; j++)
        for (i = 0; i < 3; i++) {
            int d = i == j;
            if (a[j][i] != (d ? 1.0 : 0.0) || a[3 + j][i] != (d ? -g : 0.0))
                return 0;
        }
    *gamma = g;
    return 1;
}

/* S = A22 + gamma A21 (3 x 3) factorised; 0 or SUNLS_LUFACT_FAIL. */
static int factor_schur(cvlin_content *c, double *const *a)
{
    double s[3][3], g = c->gamma;
    int i, j;
    for (j = 0; j < 3; j++)
        for (i = 0; i < 3; i++)
            s[j][i] = a[3 + j][3 + i] + g * a[j][3 + i];
    c->last = ik_lu3_factor((const double(*)[3])s, &c->lu3) > 0.0 ? 0 : 4;
    return c->last > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

static int cvlin_setup(SUNLinearSolver S, SUNMatrix A)
{
    cvlin_content *c = CONTENT(S);
    double **a;
    if (SUNMatGetID(A) != SUNMATRIX_DENSE || SUNDenseMatrix_Rows(A) != c->ny ||
        SUNDenseMatrix_Columns(A) != c->ny)
        return (int)(c->last = SUNLS_ILL_INPUT);
    a = SM_COLS_D(A);
    c->structured = c->ny == 6 && schur_blocks(a, &c->gamma);
    if (c->structured)
        return factor_schur(c, a);
    /* Any other matrix: SUNLinSol_Dense's LU, in place. */
    c->last = SUNDlsMat_denseGETRF(a, c->ny, c->ny, c->piv);
    return c->last > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

static int cvlin_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol)
{
    const cvlin_content *c = CONTENT(S);
    double *xx = NV_DATA_S(x), *const *a = SM_COLS_D(A), b1[3], x2[3];
    const double *bb = NV_DATA_S(b);
    int i;
    (void)tol;
    if (!c->structured) {
        if (xx != bb)
            memcpy(xx, bb, sizeof *xx * (size_t)c->ny);
        SUNDlsMat_denseGETRS(SM_COLS_D(A), c->ny, c->piv, xx);
        return SUNLS_SUCCESS;
    }
    /* x2 = S^-1 (b2 - A21 b1), then x1 = b1 + gamma x2; b read whole
     * before x is written (they may be one vector). */
    for (i = 0; i < 3; i++)
        b1[i] = bb[i];
    for (i = 0; i < 3; i++)
        x2[i] = bb[3 + i] - a[0][3 + i] * b1[0] - a[1][3 + i] * b1[1] - a[2][3 + i] * b1[2];
    ik_lu3_solve(&c->lu3, x2);
    for (i = 0; i < 3; i++) {
        xx[i] = b1[i] + c->gamma * x2[i];
        xx[3 + i] = x2[i];
    }
    return SUNLS_SUCCESS;
}

static sunindextype cvlin_lastflag(SUNLinearSolver S)
{
    return CONTENT(S)->last;
}

static int cvlin_space(SUNLinearSolver S, long int *lenrw, long int *leniw)
{
    const cvlin_content *c = CONTENT(S);
    *lenrw = 13; /* the 3x3 factors and gamma */
    *leniw = (long)c->ny + 3;
    return SUNLS_SUCCESS;
}

static int cvlin_free(SUNLinearSolver S)
{
    if (!S)
        return SUNLS_SUCCESS;
    if (S->content) {
        cvlin_content *c = CONTENT(S);
        free(c->piv);
        free(c);
        S->content = NULL;
    }
    SUNLinSolFreeEmpty(S);
    return SUNLS_SUCCESS;
}

SUNLinearSolver cvlin_new(N_Vector y, SUNMatrix A, SUNContext ctx)
{
    SUNLinearSolver S;
    cvlin_content *c;
    sunindextype ny;
    if (!y || !A || SUNMatGetID(A) != SUNMATRIX_DENSE ||
        N_VGetVectorID(y) != SUNDIALS_NVEC_SERIAL)
        return NULL;
    ny = SUNDenseMatrix_Rows(A);
    if (SUNDenseMatrix_Columns(A) != ny || N_VGetLength(y) != ny || ny < 1)
        return NULL;
    S = SUNLinSolNewEmpty(ctx);
    if (!S)
        return NULL;
    S->ops->gettype = cvlin_gettype;
    S->ops->getid = cvlin_getid;
    S->ops->initialize = cvlin_initialize;
    S->ops->setup = cvlin_setup;
    S->ops->solve = cvlin_solve;
    S->ops->lastflag = cvlin_lastflag;
    S->ops->space = cvlin_space;
    S->ops->free = cvlin_free;
    S->content = c = calloc(1, sizeof *c);
    if (!c) {
        SUNLinSolFreeEmpty(S);
        return NULL;
    }
    c->ny = ny;
    c->piv = malloc(sizeof *c->piv * (size_t)ny);
    if (!c->piv) {
        cvlin_free(S);
        return NULL;
    }
    return S;
}

int cvlin_structured(SUNLinearSolver S)
{
    return CONTENT(S)->structured;
}

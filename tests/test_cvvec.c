/* test_cvvec.c — the compiled vector kernels against SUNDIALS' own serial
 * ones: the same numbers to the bit in every case each distinguishes (z
 * among the inputs or not, coefficients of one, minus one, equal or
 * opposite), and the vectors CVODE clones carry them. */
#include "testutil.h"

#include <sundials/sundials_context.h>

#include "cvvec.h"

#define NV 8  /* vectors */
#define LEN 9 /* longest vector */

/* Numbers of all magnitudes and both signs (a fixed LCG: reproducible). */
static double next(unsigned long *s)
{
    *s = *s * 6364136223846793005UL + 1442695040888963407UL;
    return ((double)(*s >> 11) / 9007199254740992.0 - 0.5) * pow(10.0, (double)(*s % 13) - 6.0);
}

static void test_same_as_library(void **state)
{
    SUNContext ctx;
    N_Vector v[NV], mine, lib;
    unsigned long seed = 12345;
    int n, nvec, mode, i, j, rep;
    (void)state;
    assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
    for (n = 1; n <= LEN; n++) {
        for (i = 0; i < NV; i++)
            v[i] = N_VNew_Serial(n, ctx);
        mine = N_VNew_Serial(n, ctx);
        lib = N_VNew_Serial(n, ctx);
        for (nvec = 1; nvec < NV; nvec++)
            for (mode = 0; mode < 4; mode++)
                for (rep = 0; rep < 20; rep++) {
                    /* mode 0: z apart; 1: z is X[0], c[0] = 1; 2: z is X[0];
                     * 3: z is X[nvec - 1] (read while written) */
                    sunrealtype c[NV];
                    N_Vector xm[NV], xl[NV];
                    double z0[LEN];
                    for (i = 0; i < NV; i++) {
                        c[i] = rep == 0 && i == 1 ? -1.0 : next(&seed);
                        for (j = 0; j < n; j++)
                            NV_Ith_S(v[i], j) = next(&seed);
                    }
                    if (mode == 1)
                        c[0] = 1.0;
                    for (j = 0; j < n; j++)
                        z0[j] = next(&seed);
                    for (i = 0; i < nvec; i++)
                        xm[i] = xl[i] = v[i];
                    if (mode == 1 || mode == 2)
                        xm[0] = mine, xl[0] = lib;
                    if (mode == 3 && nvec > 1)
                        xm[nvec - 1] = mine, xl[nvec - 1] = lib;
                    for (j = 0; j < n; j++)
                        NV_Ith_S(mine, j) = NV_Ith_S(lib, j) = z0[j];
                    assert_int_equal(cvv_linear_combination(nvec, c, xm, mine),
                                     N_VLinearCombination_Serial(nvec, c, xl, lib));
                    assert_memory_equal(NV_DATA_S(mine), NV_DATA_S(lib), sizeof(double) * n);
                }
        assert_int_equal(cvv_linear_combination(0, NULL, v, mine), -1);
        for (i = 0; i < NV; i++)
            N_VDestroy(v[i]);
        N_VDestroy(mine);
        N_VDestroy(lib);
    }
    SUNContext_Free(&ctx);
}

/* Installed on a vector, the kernel is what N_VLinearCombination calls for
 * it and for its clones (CVODE's history vectors are clones of the state). */
static void test_install_reaches_clones(void **state)
{
    SUNContext ctx;
    N_Vector y, k;
    (void)state;
    assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
    y = N_VNew_Serial(3, ctx);
    N_VEnableFusedOps_Serial(y, SUNTRUE);
    cvv_install(y);
    k = N_VClone(y);
    assert_ptr_equal(y->ops->nvlinearcombination, cvv_linear_combination);
    assert_ptr_equal(k->ops->nvlinearcombination, cvv_linear_combination);
    assert_ptr_equal(k->ops->nvlinearsum, cvv_linear_sum);
    assert_ptr_equal(k->ops->nvscale, cvv_scale);
    assert_ptr_equal(k->ops->nvwrmsnorm, cvv_wrms_norm);
    assert_ptr_equal(k->ops->nvscaleaddmulti, cvv_scale_add_multi);
    assert_ptr_equal(k->ops->nvprod, N_VProd_Serial); /* the rest stays SUNDIALS' */
    N_VDestroy(k);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
}

/* The linear sum in each of the library's cases (a, b of 1, -1, 0, equal,
 * opposite or neither; z apart, z = x, z = y, all three the same), the
 * scaling (c of 1, -1, 0 or other; in place or not) and the norm, against
 * N_VLinearSum_Serial, N_VScale_Serial and N_VWrmsNorm_Serial to the bit. */
static void test_sum_scale_norm_as_library(void **state)
{
    SUNContext ctx;
    N_Vector x, y, xm, ym, zm, xl, yl, zl;
    unsigned long seed = 777;
    const double r1 = 0.37, r2 = -2.5;
    const double as[] = {1.0, -1.0, 0.0, r1, r2, -r1}, bs[] = {1.0, -1.0, 0.0, r1, r2};
    int n, ia, ib, alias, j;
    (void)state;
    assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
    for (n = 1; n <= LEN; n += 4) {
        x = N_VNew_Serial(n, ctx);
        y = N_VNew_Serial(n, ctx);
        xm = N_VNew_Serial(n, ctx), ym = N_VNew_Serial(n, ctx), zm = N_VNew_Serial(n, ctx);
        xl = N_VNew_Serial(n, ctx), yl = N_VNew_Serial(n, ctx), zl = N_VNew_Serial(n, ctx);
        for (ia = 0; ia < 6; ia++)
            for (ib = 0; ib < 5; ib++)
                for (alias = 0; alias < 4; alias++) {
                    /* alias 0: z apart; 1: z is x; 2: z is y; 3: x, y, z one */
                    N_Vector am = xm, bm = alias == 3 ? xm : ym, cm = zm;
                    N_Vector al = xl, bl = alias == 3 ? xl : yl, cl = zl;
                    for (j = 0; j < n; j++) {
                        NV_Ith_S(x, j) = next(&seed);
                        NV_Ith_S(y, j) = next(&seed);
                    }
                    N_VScale_Serial(1.0, x, xm), N_VScale_Serial(1.0, x, xl);
                    N_VScale_Serial(1.0, y, ym), N_VScale_Serial(1.0, y, yl);
                    if (alias == 1 || alias == 3)
                        cm = am, cl = al;
                    if (alias == 2)
                        cm = bm, cl = bl;
                    cvv_linear_sum(as[ia], am, bs[ib], bm, cm);
                    N_VLinearSum_Serial(as[ia], al, bs[ib], bl, cl);
                    assert_memory_equal(NV_DATA_S(cm), NV_DATA_S(cl), sizeof(double) * n);
                    if (ib < 4) {
                        cvv_scale(as[ia], am, alias ? am : cm);
                        N_VScale_Serial(as[ia], al, alias ? al : cl);
                        assert_memory_equal(NV_DATA_S(alias ? am : cm), NV_DATA_S(alias ? al : cl),
                                            sizeof(double) * n);
                    }
                    assert_true(cvv_wrms_norm(am, bm) == N_VWrmsNorm_Serial(al, bl));
                }
        N_VConst_Serial(0.0, x);
        assert_true(cvv_wrms_norm(x, y) == N_VWrmsNorm_Serial(x, y) && cvv_wrms_norm(x, y) == 0.0);
        N_VDestroy(x), N_VDestroy(y);
        N_VDestroy(xm), N_VDestroy(ym), N_VDestroy(zm);
        N_VDestroy(xl), N_VDestroy(yl), N_VDestroy(zl);
    }
    SUNContext_Free(&ctx);
}

/* Scaled additions to several vectors, in place (Y is Z) or not, and for
 * one vector, against N_VScaleAddMulti_Serial to the bit. */
static void test_scale_add_multi_as_library(void **state)
{
    SUNContext ctx;
    N_Vector x, y[NV], ym[NV], yl[NV], zm[NV], zl[NV];
    unsigned long seed = 4242;
    sunrealtype a[NV];
    int nvec, inplace, i, j, n = 6;
    (void)state;
    assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
    x = N_VNew_Serial(n, ctx);
    for (i = 0; i < NV; i++) {
        y[i] = N_VNew_Serial(n, ctx), ym[i] = N_VNew_Serial(n, ctx), yl[i] = N_VNew_Serial(n, ctx);
        zm[i] = N_VNew_Serial(n, ctx), zl[i] = N_VNew_Serial(n, ctx);
    }
    for (nvec = 1; nvec < NV; nvec++)
        for (inplace = 0; inplace < 2; inplace++) {
            for (j = 0; j < n; j++)
                NV_Ith_S(x, j) = next(&seed);
            for (i = 0; i < NV; i++) {
                a[i] = i == 1 ? 1.0 : i == 2 ? -1.0 : next(&seed);
                for (j = 0; j < n; j++)
                    NV_Ith_S(y[i], j) = next(&seed);
                N_VScale_Serial(1.0, y[i], ym[i]);
                N_VScale_Serial(1.0, y[i], yl[i]);
            }
            assert_int_equal(cvv_scale_add_multi(nvec, a, x, ym, inplace ? ym : zm),
                             N_VScaleAddMulti_Serial(nvec, a, x, yl, inplace ? yl : zl));
            for (i = 0; i < nvec; i++)
                assert_memory_equal(NV_DATA_S(inplace ? ym[i] : zm[i]),
                                    NV_DATA_S(inplace ? yl[i] : zl[i]), sizeof(double) * n);
        }
    assert_int_equal(cvv_scale_add_multi(0, a, x, ym, zm), -1);
    N_VDestroy(x);
    for (i = 0; i < NV; i++) {
        N_VDestroy(y[i]), N_VDestroy(ym[i]), N_VDestroy(yl[i]);
        N_VDestroy(zm[i]), N_VDestroy(zl[i]);
    }
    SUNContext_Free(&ctx);
}

/* The step's other kernels against the library to the bit: the scaled
 * arrays of 1 to 6 vectors (in place or not), and the element-wise
 * constant, absolute value, inverse and added constant (in place or
 * not). */
static void test_array_and_elementwise_as_library(void **state)
{
    enum { NM = 6 };
    SUNContext ctx;
    N_Vector xm, xl, Ym[NM], Yl[NM], Zm[NM], Zl[NM];
    sunrealtype a[NM];
    unsigned long seed = 4242;
    const double cs[] = {1.0, -1.0, 0.0, 0.37, -2.5};
    int n, nvec, inplace, k, j, ic;
    (void)state;
    assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
    for (n = 1; n <= LEN; n += 4) {
        xm = N_VNew_Serial(n, ctx), xl = N_VNew_Serial(n, ctx);
        for (k = 0; k < NM; k++) {
            Ym[k] = N_VNew_Serial(n, ctx), Yl[k] = N_VNew_Serial(n, ctx);
            Zm[k] = N_VNew_Serial(n, ctx), Zl[k] = N_VNew_Serial(n, ctx);
        }
        for (nvec = 1; nvec <= NM; nvec++)
            for (inplace = 0; inplace < 2; inplace++) {
                for (j = 0; j < n; j++)
                    NV_Ith_S(xm, j) = NV_Ith_S(xl, j) = next(&seed);
                for (k = 0; k < nvec; k++) {
                    a[k] = cs[(k + nvec) % 5] * (k + 1);
                    for (j = 0; j < n; j++)
                        NV_Ith_S(Ym[k], j) = NV_Ith_S(Yl[k], j) = next(&seed);
                }
                assert_int_equal(cvv_scale_vector_array(nvec, a, Ym, inplace ? Ym : Zm), 0);
                assert_int_equal(N_VScaleVectorArray_Serial(nvec, a, Yl, inplace ? Yl : Zl), 0);
                for (k = 0; k < nvec; k++)
                    assert_memory_equal(NV_DATA_S(inplace ? Ym[k] : Zm[k]),
                                        NV_DATA_S(inplace ? Yl[k] : Zl[k]), sizeof(double) * n);
            }
        for (inplace = 0; inplace < 2; inplace++)
            for (ic = 0; ic < 5; ic++) {
                N_Vector om = inplace ? xm : Zm[0], ol = inplace ? xl : Zl[0];
                for (j = 0; j < n; j++)
                    NV_Ith_S(xm, j) = NV_Ith_S(xl, j) = next(&seed);
                cvv_add_const(xm, cs[ic], om);
                N_VAddConst_Serial(xl, cs[ic], ol);
                assert_memory_equal(NV_DATA_S(om), NV_DATA_S(ol), sizeof(double) * n);
                cvv_abs(xm, om);
                N_VAbs_Serial(xl, ol);
                assert_memory_equal(NV_DATA_S(om), NV_DATA_S(ol), sizeof(double) * n);
                cvv_inv(xm, om);
                N_VInv_Serial(xl, ol);
                assert_memory_equal(NV_DATA_S(om), NV_DATA_S(ol), sizeof(double) * n);
                cvv_const(cs[ic], om);
                N_VConst_Serial(cs[ic], ol);
                assert_memory_equal(NV_DATA_S(om), NV_DATA_S(ol), sizeof(double) * n);
            }
        N_VDestroy(xm), N_VDestroy(xl);
        for (k = 0; k < NM; k++) {
            N_VDestroy(Ym[k]), N_VDestroy(Yl[k]);
            N_VDestroy(Zm[k]), N_VDestroy(Zl[k]);
        }
    }
    SUNContext_Free(&ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_as_library),
        cmocka_unit_test(test_sum_scale_norm_as_library),
        cmocka_unit_test(test_scale_add_multi_as_library),
        cmocka_unit_test(test_array_and_elementwise_as_library),
        cmocka_unit_test(test_install_reaches_clones),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

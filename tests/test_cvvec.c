/* test_cvvec.c — the compiled linear combination against SUNDIALS' own
 * serial kernel: the same numbers to the bit in every case the kernel
 * distinguishes (z among the inputs or not, c[0] one or not, one and two
 * vectors), and the vectors CVODE clones carry it. */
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
    assert_ptr_equal(k->ops->nvlinearsum, N_VLinearSum_Serial); /* the rest stays SUNDIALS' */
    N_VDestroy(k);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_as_library),
        cmocka_unit_test(test_install_reaches_clones),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

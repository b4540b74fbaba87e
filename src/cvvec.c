/* cvvec.c — a vector kernel for the CVODE state vectors (see cvvec.h). */
#include "cvvec.h"

int cvv_linear_combination(int nvec, sunrealtype *c, N_Vector *X, N_Vector z)
{
    sunindextype j, n;
    sunrealtype *zd;
    int i;
    if (nvec < 1)
        return -1;
    if (nvec == 1) {
        N_VScale_Serial(c[0], X[0], z);
        return 0;
    }
    if (nvec == 2) {
        N_VLinearSum_Serial(c[0], X[0], c[1], X[1], z);
        return 0;
    }
    for (i = 1; i < nvec; i++)
        if (X[i] == z) /* read while it is written: the library's order decides */
            return N_VLinearCombination_Serial(nvec, c, X, z);
    n = NV_LENGTH_S(z);
    zd = NV_DATA_S(z);
    for (j = 0; j < n; j++) {
        /* the first term: z itself (times c[0] unless that is one), or
         * c[0] X[0] */
        sunrealtype s = X[0] == z ? (c[0] == 1.0 ? zd[j] : zd[j] * c[0])
                                  : c[0] * NV_DATA_S(X[0])[j];
        for (i = 1; i < nvec; i++)
            s += c[i] * NV_DATA_S(X[i])[j];
        zd[j] = s;
    }
    return 0;
}

void cvv_install(N_Vector y)
{
    y->ops->nvlinearcombination = cvv_linear_combination;
}

/* cvvec.c — the vector kernels for the CVODE state vectors (see cvvec.h). */
#include "cvvec.h"

#include <emmintrin.h>
#include <math.h>

/* Most vectors a combination reads at once from pointers kept in locals
 * (CVODE's interpolation takes up to six); more go element by element. */
#define CVV_MAXVEC 8

int cvv_linear_combination(int nvec, sunrealtype *c, N_Vector *X, N_Vector z)
{
    const sunrealtype *xd[CVV_MAXVEC];
    sunindextype j, n;
    sunrealtype *zd;
    int i, self;
    if (nvec < 1)
        return -1;
    if (nvec == 1) {
        cvv_scale(c[0], X[0], z);
        return 0;
    }
    if (nvec == 2) {
        cvv_linear_sum(c[0], X[0], c[1], X[1], z);
        return 0;
    }
    for (i = 1; i < nvec; i++)
        if (X[i] == z) /* read while it is written: the library's order decides */
            return N_VLinearCombination_Serial(nvec, c, X, z);
    n = NV_LENGTH_S(z);
    zd = NV_DATA_S(z);
    self = X[0] == z;
    if (nvec <= CVV_MAXVEC) {
        /* the data pointers looked up once, not once per element, and two
         * elements a time (SSE2 lanes: each element's operations the
         * same, in the same order) */
        __m128d c0 = _mm_set1_pd(c[0]);
        for (i = 0; i < nvec; i++)
            xd[i] = NV_DATA_S(X[i]);
        for (j = 0; j + 1 < n; j += 2) {
            __m128d sv = _mm_loadu_pd(xd[0] + j);
            if (!self)
                sv = _mm_mul_pd(c0, sv);
            else if (c[0] != 1.0)
                sv = _mm_mul_pd(sv, c0);
            for (i = 1; i < nvec; i++)
                sv = _mm_add_pd(sv, _mm_mul_pd(_mm_set1_pd(c[i]), _mm_loadu_pd(xd[i] + j)));
            _mm_storeu_pd(zd + j, sv);
        }
        if (j < n) {
            sunrealtype sj = self ? (c[0] == 1.0 ? zd[j] : zd[j] * c[0]) : c[0] * xd[0][j];
            for (i = 1; i < nvec; i++)
                sj += c[i] * xd[i][j];
            zd[j] = sj;
        }
        return 0;
    }
    for (j = 0; j < n; j++) {
        /* the first term: z itself (times c[0] unless that is one), or
         * c[0] X[0] */
        sunrealtype sj = self ? (c[0] == 1.0 ? zd[j] : zd[j] * c[0]) : c[0] * NV_DATA_S(X[0])[j];
        for (i = 1; i < nvec; i++)
            sj += c[i] * NV_DATA_S(X[i])[j];
        zd[j] = sj;
    }
    return 0;
}

void cvv_linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    sunrealtype *zd = NV_DATA_S(z);
    sunindextype j, n = NV_LENGTH_S(x);
    /* the library's cases in its order of tests; element by element, so
     * z may be x or y */
    if (a == 1.0 && b == 1.0 && z == x && z != y) {
        /* x += y: CVODE's prediction, q (q + 1) / 2 of them a step; two
         * elements a time */
        for (j = 0; j + 1 < n; j += 2)
            _mm_storeu_pd(zd + j, _mm_add_pd(_mm_loadu_pd(zd + j), _mm_loadu_pd(yd + j)));
        if (j < n)
            zd[j] += yd[j];
    } else if ((b == 1.0 && z == y) || (a == 1.0 && z == x)) {
        /* z += c w: one of them is added to z in place */
        const sunrealtype *wd = z == y && b == 1.0 ? xd : yd;
        sunrealtype c = z == y && b == 1.0 ? a : b;
        if (c == 1.0)
            for (j = 0; j < n; j++)
                zd[j] += wd[j];
        else if (c == -1.0)
            for (j = 0; j < n; j++)
                zd[j] -= wd[j];
        else
            for (j = 0; j < n; j++)
                zd[j] += c * wd[j];
    } else if (a == 1.0 && b == 1.0) {
        for (j = 0; j < n; j++)
            zd[j] = xd[j] + yd[j];
    } else if (a == 1.0 && b == -1.0) {
        for (j = 0; j < n; j++)
            zd[j] = xd[j] - yd[j];
    } else if (a == -1.0 && b == 1.0) {
        for (j = 0; j < n; j++)
            zd[j] = yd[j] - xd[j];
    } else if (a == 1.0) {
        for (j = 0; j < n; j++)
            zd[j] = b * yd[j] + xd[j];
    } else if (b == 1.0) {
        for (j = 0; j < n; j++)
            zd[j] = a * xd[j] + yd[j];
    } else if (a == -1.0) {
        for (j = 0; j < n; j++)
            zd[j] = b * yd[j] - xd[j];
    } else if (b == -1.0) {
        for (j = 0; j < n; j++)
            zd[j] = a * xd[j] - yd[j];
    } else if (a == b) {
        for (j = 0; j < n; j++)
            zd[j] = a * (xd[j] + yd[j]);
    } else if (a == -b) {
        for (j = 0; j < n; j++)
            zd[j] = a * (xd[j] - yd[j]);
    } else {
        for (j = 0; j < n; j++)
            zd[j] = a * xd[j] + b * yd[j];
    }
}

void cvv_scale(sunrealtype c, N_Vector x, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    sunindextype j, n = NV_LENGTH_S(x);
    if (z == x)
        for (j = 0; j < n; j++)
            zd[j] *= c;
    else if (c == 1.0)
        for (j = 0; j < n; j++)
            zd[j] = xd[j];
    else if (c == -1.0)
        for (j = 0; j < n; j++)
            zd[j] = -xd[j];
    else
        for (j = 0; j < n; j++)
            zd[j] = c * xd[j];
}

sunrealtype cvv_wrms_norm(N_Vector x, N_Vector w)
{
    const sunrealtype *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
    sunindextype j, n = NV_LENGTH_S(x);
    sunrealtype sum = 0.0;
    for (j = 0; j < n; j++) {
        sunrealtype p = xd[j] * wd[j];
        sum += p * p;
    }
    sum /= (sunrealtype)n;
    return sum <= 0.0 ? 0.0 : sqrt(sum);
}

/* Z[k] = a[k] x + Y[k] (Y[k] += a[k] x when Z is Y: the same sum). */
int cvv_scale_add_multi(int nvec, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunindextype j, n = NV_LENGTH_S(x);
    int i;
    if (nvec < 1)
        return -1;
    if (nvec == 1) {
        cvv_linear_sum(a[0], x, 1.0, Y[0], Z[0]);
        return 0;
    }
    for (i = 0; i < nvec; i++) {
        const sunrealtype *yd = NV_DATA_S(Y[i]);
        sunrealtype *zd = NV_DATA_S(Z[i]);
        if (Y == Z) /* the library's in-place form, y += a x */
            for (j = 0; j < n; j++)
                zd[j] += a[i] * xd[j];
        else
            for (j = 0; j < n; j++)
                zd[j] = a[i] * xd[j] + yd[j];
    }
    return 0;
}

/* Z[k] = c[k] X[k]. */
int cvv_scale_vector_array(int nvec, sunrealtype *c, N_Vector *X, N_Vector *Z)
{
    int k;
    if (nvec < 1)
        return -1;
    for (k = 0; k < nvec; k++)
        cvv_scale(c[k], X[k], Z[k]);
    return 0;
}

void cvv_const(sunrealtype c, N_Vector z)
{
    sunrealtype *zd = NV_DATA_S(z);
    sunindextype j, n = NV_LENGTH_S(z);
    for (j = 0; j < n; j++)
        zd[j] = c;
}

void cvv_abs(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    sunindextype j, n = NV_LENGTH_S(x);
    for (j = 0; j < n; j++)
        zd[j] = fabs(xd[j]);
}

void cvv_inv(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    sunindextype j, n = NV_LENGTH_S(x);
    for (j = 0; j < n; j++)
        zd[j] = 1.0 / xd[j];
}

void cvv_add_const(N_Vector x, sunrealtype b, N_Vector z)
{
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    sunindextype j, n = NV_LENGTH_S(x);
    for (j = 0; j < n; j++)
        zd[j] = xd[j] + b;
}

void cvv_install(N_Vector y)
{
    y->ops->nvlinearcombination = cvv_linear_combination;
    y->ops->nvlinearsum = cvv_linear_sum;
    y->ops->nvscale = cvv_scale;
    y->ops->nvwrmsnorm = cvv_wrms_norm;
    y->ops->nvscaleaddmulti = cvv_scale_add_multi;
    y->ops->nvscalevectorarray = cvv_scale_vector_array;
    y->ops->nvconst = cvv_const;
    y->ops->nvabs = cvv_abs;
    y->ops->nvinv = cvv_inv;
    y->ops->nvaddconst = cvv_add_const;
}

/* cvvec.h — vector kernels for the CVODE state vectors, compiled with the
 * program.
 *
 * Debian's SUNDIALS 6.4.1 is built without optimisation (its serial vector
 * kernels keep every operand on the stack: N_VLinearCombination_Serial
 * takes some 1,000 instructions for six vectors of six numbers). CVODE
 * calls it through the vector's operation table once for every output
 * sample (CVodeGetDky, the interpolation at the sample's time), and the
 * linear sums, scaled additions, scalings, norms and error weights of every
 * step the same way. cvv_install() puts the same kernels, compiled here,
 * into a serial vector's table; the vectors CVODE clones from it inherit
 * them. They do the same operations in the same order (the results are
 * equal to the bit); the integration itself stays SUNDIALS'. Knows CVODE's vectors
 * only. */
#ifndef EVA_CVVEC_H
#define EVA_CVVEC_H

#include <nvector/nvector_serial.h>

/* z = sum c[i] X[i] over nvec serial vectors, as N_VLinearCombination_Serial
 * computes it (element by element: c[0] X[0] first, or z itself when
 * X[0] is z, then c[i] X[i] added for i = 1, 2, ...; one and two vectors
 * as N_VScale_Serial and N_VLinearSum_Serial). Returns 0, or -1 for
 * nvec < 1. */
int cvv_linear_combination(int nvec, sunrealtype *c, N_Vector *X, N_Vector z);

/* z = a x + b y as N_VLinearSum_Serial computes it (its special cases for
 * a or b of +-1, a = +-b, z being x or y, each with its own formula). */
void cvv_linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z);

/* z = c x as N_VScale_Serial computes it. */
void cvv_scale(sunrealtype c, N_Vector x, N_Vector z);

/* The weighted root-mean-square norm of x, as N_VWrmsNorm_Serial computes
 * it (squares summed in order, then the root of the mean). */
sunrealtype cvv_wrms_norm(N_Vector x, N_Vector w);

/* Z[i] = a[i] x + Y[i] for nvec vectors, as N_VScaleAddMulti_Serial
 * computes it (Y[i] += a[i] x when Y is Z). Returns 0, or -1 for nvec < 1. */
int cvv_scale_add_multi(int nvec, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z);

/* Z[k] = c[k] X[k] for k < nvec, as N_VScaleVectorArray_Serial. Returns
 * 0, or -1 for nvec < 1. */
int cvv_scale_vector_array(int nvec, sunrealtype *c, N_Vector *X, N_Vector *Z);

/* z = c, |x|, 1/x and x + b, element by element (the error weights). */
void cvv_const(sunrealtype c, N_Vector z);
void cvv_abs(N_Vector x, N_Vector z);
void cvv_inv(N_Vector x, N_Vector z);
void cvv_add_const(N_Vector x, sunrealtype b, N_Vector z);

/* Use these for y and the vectors cloned from it. */
void cvv_install(N_Vector y);

#endif

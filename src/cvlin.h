/* cvlin.h — the linear solver for CVODE's Newton iteration on a compliant
 * run.
 *
 * A compliant run's state is y = [q, qd] (n compliant joints, y of 2n), its
 * right-hand side [qd, qdd], so the Jacobian is [[0, I], [Jq, Jv]] (the top
 * rows' difference quotients are exact) and CVODE's Newton matrix
 * A = I - gamma J is
 *     [[ I,  -gamma I ],
 *      [ A21, A22     ]]    A21 = -gamma Jq, A22 = I - gamma Jv.
 * A x = b then reduces to the n x n Schur complement of the top-left I:
 *     S = A22 + gamma A21,   S x2 = b2 - A21 b1,   x1 = b1 + gamma x2,
 * an exact identity for any matrix with those two top blocks.
 *
 * For n = 3 (the three legs of the presets, a 6x6 A) setup checks the two
 * top blocks in the matrix CVODE passes, bit for bit (top-left I, top-right
 * -gamma I for one gamma), and factorises S with the written-out 3x3 LU of
 * ik.h; a solve is then nine products, ik_lu3_solve and three more, in
 * place of SUNDIALS' 6x6 denseGETRS (Debian builds SUNDIALS without
 * optimisation; the bench's "Newton setup" and "Newton solve" rows compare
 * the two). Any other matrix (another size, a redundant arm's
 * resolved-rate system, a 6x6 without the blocks) is factorised whole in
 * place with SUNDIALS' denseGETRF and solved with denseGETRS, the
 * operations of SUNLinSol_Dense, so those runs keep its results to the bit.
 * (n = 1 or 2 by the Schur complement as well was tried: the rounding
 * differs from the full LU, and on a free ankle blowing up near a singular
 * arm CVODE then gave up by repeated right-hand-side failures instead of
 * its step limit, so the run's diagnosis turned from the singular posture
 * to the out-of-reach trial state; those runs are rare and gain little.)
 *
 * Knows SUNDIALS' dense matrices and serial vectors only. */
#ifndef EVA_CVLIN_H
#define EVA_CVLIN_H

#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

/* A direct linear solver for the ny x ny dense matrix A (the one given to
 * CVodeSetLinearSolver with it), y a serial vector of length ny (CVODE's
 * vectors are its clones). Setup returns 0, SUNLS_LUFACT_FAIL (positive:
 * CVODE retries with a smaller step, as with SUNLinSol_Dense) for a
 * singular S or matrix, SUNLS_ILL_INPUT for a matrix not dense or of
 * another size. lastflag: 0 after a success, SUNLS_ILL_INPUT, or the
 * 1-based column of the whole matrix where its LU met a zero pivot (4 for
 * a singular S: the 3x3 LU does not say which of its columns). NULL when out of memory or y and A
 * do not match. Freed with SUNLinSolFree. */
SUNLinearSolver cvlin_new(N_Vector y, SUNMatrix A, SUNContext ctx);

/* Nonzero when the last setup took the Schur complement path, 0 when it
 * factorised the whole matrix (for the tests). */
int cvlin_structured(SUNLinearSolver S);

#endif

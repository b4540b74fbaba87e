/* bench_id.c — inverse dynamics alone, for `make bench` to time this tree
 * and an older one (the issue 17 "before", commit OLDREV in the Makefile)
 * with one harness, each built from its own sources: dyn_inverse (positions
 * from q, trigonometry included) on the astronaut at random states, as the
 * bench's "inverse dynamics" row. Uses only what both trees have
 * (sdfile_read, dyn_inverse). Prints "MEDIAN BEST" in ns per call.
 *
 * usage: bench_id MODEL.sd
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_util.h"
#include "dynamics.h"
#include "sdfile.h"

#define NSTATE 256
#define REPS 201

static volatile double sink;

int main(int argc, char **argv)
{
    static double q[NSTATE][EVA_MAX_BODIES], qd[NSTATE][EVA_MAX_BODIES],
        qdd[NSTATE][EVA_MAX_BODIES];
    static eva_model m;
    double tau[EVA_MAX_BODIES], t[REPS], acc = 0.0;
    uint64_t st = 12345;
    eva_diag d;
    int i, j, rep;
    if (argc != 2 || sdfile_read(argv[1], &m, &d) != 0) {
        fprintf(stderr, "usage: bench_id MODEL.sd\n");
        return 2;
    }
    for (i = 0; i < NSTATE; i++)
        for (j = 0; j < m.nq; j++) {
            q[i][j] = urand(&st, -3.141592653589793, 3.141592653589793);
            qd[i][j] = urand(&st, -2.0, 2.0);
            qdd[i][j] = urand(&st, -5.0, 5.0);
        }
    for (rep = 0; rep < REPS; rep++) {
        double t0 = now_s();
        for (i = 0; i < NSTATE; i++) {
            dyn_inverse(&m, q[i], qd[i], qdd[i], tau);
            acc += tau[0];
        }
        t[rep] = now_s() - t0;
    }
    sink = acc;
    qsort(t, REPS, sizeof t[0], cmp_double);
    printf("%.2f %.2f\n", 1e9 * t[REPS / 2] / NSTATE, 1e9 * t[0] / NSTATE);
    return 0;
}

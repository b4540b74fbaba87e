/* compare.h — two runs side by side (SPEC §12): `evadyn compare A.eva
 * B.eva` or one scenario against itself with `--vs KEY=VALUE` changes.
 *
 * Each side is a session (session.h): loaded, edited with the overrides,
 * run. The comparison pairs joints by name (a joint only one side has is
 * shown with "-" on the other) and reads, never writes, the two results.
 * Differences are always B - A.
 */
#ifndef EVA_COMPARE_H
#define EVA_COMPARE_H

#include <stdio.h>
#include "diag.h"
#include "session.h"

#define CMP_MAX_EDITS 256      /* --set plus --vs overrides */

typedef struct {
    char name[EVA_NAME_MAX];   /* joint name */
    int q[2];                  /* coordinate on side A and side B, -1 when absent */
} cmp_joint;

typedef struct {
    eva_session *side[2];      /* A and B, each loaded, edited and run */
    int outcome[2];            /* ses_run: 0 completed, 1 failed numerically */
    char label[2][200];        /* "sts63-fixed.eva" or "sts63-fixed.eva, trajectory.radius=0.1" */
    int nj;                    /* joints in the union, A's order then B's extra */
    cmp_joint joint[2 * EVA_MAX_BODIES];
} eva_compare;

/* What to compare: path_b NULL means "A with the vs edits". sets apply to
 * both sides, vs to side B only; both as "KEY=VALUE". */
typedef struct {
    const char *path_a;
    const char *path_b;
    const char *const *sets;
    int nset;
    const char *const *vs;
    int nvs;
} cmp_spec;

/* Load, edit and run both sides. Returns 0, or -1 with diag when a side
 * cannot be loaded, an edit is refused, or a run cannot start (bad input).
 * Numerical failures are results (outcome 1), as for a single run. */
int cmp_open(eva_compare *c, const cmp_spec *sp, eva_diag *d);

void cmp_close(eva_compare *c);

/* Summary table: per joint the extremes of angle and torque on each side
 * with B - A, and each side's status; then each side's violations. */
void cmp_table(const eva_compare *c, FILE *out);

/* {"a": RUN, "b": RUN, "differences": {...}} with each RUN the single-run
 * JSON summary (report_json) of that side. */
void cmp_json(const eva_compare *c, FILE *out);

/* Self-contained gnuplot script: one panel per joint with both sides'
 * angle (left axis) and torque (right axis) overlaid, A solid, B dashed.
 * target is the script's path (figure BASE.png beside it). */
void cmp_gnuplot(const eva_compare *c, const char *target, FILE *out);

/* Self-contained HTML page: both labels, the comparison table, each side's
 * summary table, the overlay figure. Returns 0 or -1 with diag. */
int cmp_html(const eva_compare *c, FILE *out, eva_diag *d);

/* `evadyn compare ...` with argv[0] = "compare". Returns the exit status. */
int cmp_main(int argc, char **argv);

#endif

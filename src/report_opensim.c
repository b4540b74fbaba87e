/* report_opensim.c — OpenSim motion (.mot: joint angles, degrees) and
 * storage (.sto: joint torques) files.
 */
#include <stdio.h>

#include "inputs.h"
#include "report_impl.h"

/* ---------------------------------------------------------------------- */
/* OpenSim motion / storage                                                */

/* Text that must stay on one line (header and comment lines). */
static void put_oneline(FILE *out, const char *s)
{
    for (; *s; s++)
        fputc((unsigned char)*s < 0x20 ? ' ' : *s, out);
}

/* The Storage header's name line: the scenario name on one line. */
static void storage_name(const eva_report_in *in, FILE *out)
{
    put_oneline(out, rpt_title(in));
    fputc('\n', out);
}

static void storage(const eva_report_in *in, FILE *out, int torques)
{
    const eva_result *r = in->res;
    int nq = njoints(in), i, k;
    storage_name(in, out);
    fprintf(out, "version=1\nnRows=%d\nnColumns=%d\ninDegrees=%s\n", r->n, nq + 1,
            torques ? "no" : "yes");
    if (torques)
        fprintf(out, "evadyn %s: joint torques in N*m%s\n", EVA_VERSION,
                per_side(in) ? " per side" : "");
    else
        fprintf(out, "evadyn %s: joint angles in degrees\n", EVA_VERSION);
    if (in->model) {
        char line[1024];
        inputs_oneline(in->model, in->inputs, line, sizeof line);
        fputs("inputs: ", out);
        put_oneline(out, line);
        fputc('\n', out);
    }
    fprintf(out, "endheader\ntime");
    for (i = 0; i < nq; i++)
        fprintf(out, torques ? "\t%s_moment" : "\t%s", jname(in, i));
    fputc('\n', out);
    for (k = 0; k < r->n; k++) {
        fprintf(out, "%.9g", r->t[k]);
        for (i = 0; i < nq; i++)
            fprintf(out, "\t%.9g",
                    torques ? sample(r->tau, r, k, i) : sample(r->q, r, k, i) * TXT_RAD2DEG);
        fputc('\n', out);
    }
}

void report_mot(const eva_report_in *in, FILE *out)
{
    storage(in, out, 0);
}

void report_sto(const eva_report_in *in, FILE *out)
{
    storage(in, out, 1);
}

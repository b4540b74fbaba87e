/* report_csv.c — the time series as CSV (SPEC §5): a column per joint and
 * quantity, degrees and N·m.
 */
#include <stdio.h>
#include <string.h>

#include "report_impl.h"
#include "report_load.h"

/* ---------------------------------------------------------------------- */
/* CSV                                                                     */

/* sep, then NAME_suffix as one field (quoted when the name needs it). */
static void csv_name(FILE *out, char sep, const char *name, const char *suffix)
{
    char sfx[64];
    snprintf(sfx, sizeof sfx, "_%s", suffix);
    fputc(sep, out);
    txt_csv_field(out, sep, name, sfx);
}

void rpt_csv_header(const eva_report_in *in, FILE *out, char sep, int with_target)
{
    int i;
    fprintf(out, "t_s");
    for (i = 0; i < njoints(in); i++) {
        const char *n = jname(in, i);
        csv_name(out, sep, n, "angle_deg");
        csv_name(out, sep, n, "velocity_degps");
        csv_name(out, sep, n, "acceleration_degps2");
        csv_name(out, sep, n, "torque_Nm");
    }
    fprintf(out, "%cendpoint_x_m%cendpoint_y_m%cendpoint_angle_deg", sep, sep, sep);
    if (with_target)
        fprintf(out, "%ctarget_x_m%ctarget_y_m", sep, sep);
    rload_csv_header(in, out, sep);
    fputc('\n', out);
}

void rpt_csv_row(const eva_report_in *in, FILE *out, int k, char sep, int with_target)
{
    const eva_result *r = in->res;
    int i;
    fprintf(out, "%.9g", r->t[k]);
    for (i = 0; i < njoints(in); i++)
        fprintf(out, "%c%.9g%c%.9g%c%.9g%c%.9g", sep, sample(r->q, r, k, i) * TXT_RAD2DEG, sep,
                sample(r->qd, r, k, i) * TXT_RAD2DEG, sep, sample(r->qdd, r, k, i) * TXT_RAD2DEG, sep,
                sample(r->tau, r, k, i));
    fprintf(out, "%c%.9g%c%.9g%c%.9g", sep, r->pose[3 * (size_t)k], sep,
            r->pose[3 * (size_t)k + 1], sep, r->pose[3 * (size_t)k + 2] * TXT_RAD2DEG);
    if (with_target) {
        if (r->target)
            fprintf(out, "%c%.9g%c%.9g", sep, r->target[3 * (size_t)k], sep,
                    r->target[3 * (size_t)k + 1]);
        else
            fprintf(out, "%cnan%cnan", sep, sep);
    }
    rload_csv_row(in, out, k, sep);
    fputc('\n', out);
}

void report_csv(const eva_report_in *in, FILE *out)
{
    int k;
    rpt_csv_header(in, out, ',', 0);
    for (k = 0; k < in->res->n; k++)
        rpt_csv_row(in, out, k, ',', 0);
}

/* Shared with report_load.c. */
void report_csv_name(FILE *out, char sep, const char *name, const char *suffix)
{
    csv_name(out, sep, name, suffix);
}

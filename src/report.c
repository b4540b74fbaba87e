/* report.c — report_write(): one kind of output of a run to a stream, and
 * the atomic-file wrappers around it. The writers live one per format:
 * report_table.c, report_csv.c, report_json.c, report_gnuplot.c,
 * report_opensim.c (.mot/.sto) and report_html.c; report_impl.h holds the
 * helpers they share.
 */
#include "report.h"

#include <assert.h>

#include "fileio.h"

/* ---------------------------------------------------------------------- */
/* Names                                                                   */

const eva_report_format report_formats[] = {
    {EVA_REPORT_TABLE, "--table", "table", "", 0, 1,
     "print the summary table (default when no other output)"},
    {EVA_REPORT_CSV, "--csv", "csv", ".csv", 1, 1, "time series as CSV"},
    {EVA_REPORT_JSON, "--json", "json", ".json", 1, 1, "summary as JSON"},
    {EVA_REPORT_GNUPLOT, "--gnuplot", "gnuplot", ".gp", 1, 0,
     "self-contained gnuplot script (gnuplot FILE renders a PNG)"},
    {EVA_REPORT_MOT, "--mot", "mot", ".mot", 1, 1, "joint angles as an OpenSim motion file"},
    {EVA_REPORT_STO, "--sto", "sto", ".sto", 1, 1, "joint torques as an OpenSim storage file"},
    {EVA_REPORT_HTML, "--report", "report", ".html", 1, 1,
     "self-contained HTML page for a review (figures need gnuplot)"},
};
const int report_nformats = (int)(sizeof report_formats / sizeof report_formats[0]);

/* ---------------------------------------------------------------------- */
/* Files                                                                   */

int report_write(const eva_report_in *in, eva_report_kind kind, const char *target, FILE *out,
                 eva_diag *d)
{
    switch (kind) {
    case EVA_REPORT_TABLE: report_table(in, out); break;
    case EVA_REPORT_CSV: report_csv(in, out); break;
    case EVA_REPORT_JSON: report_json(in, out); break;
    case EVA_REPORT_GNUPLOT: report_gnuplot(in, target, out); break;
    case EVA_REPORT_MOT: report_mot(in, out); break;
    case EVA_REPORT_STO: report_sto(in, out); break;
    case EVA_REPORT_HTML: return report_html(in, out, d);
    default:
        assert(!"unknown report kind");
        return eva_diag_set(d, target, 0, 0, "unknown report kind");
    }
    return 0;
}

int report_write_atomic(const eva_report_in *in, eva_report_kind kind, eva_atomic *a,
                        eva_diag *d)
{
    if (report_write(in, kind, a->path, a->fp, d) != 0) {
        eva_atomic_abort(a);
        return -1;
    }
    return eva_atomic_commit(a, d); /* checks the stream's error flag */
}

int report_write_file(const eva_report_in *in, eva_report_kind kind, const char *path,
                      eva_diag *d)
{
    eva_atomic a;
    if (eva_atomic_open(&a, path, d) != 0)
        return -1;
    return report_write_atomic(in, kind, &a, d);
}

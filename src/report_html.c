/* report_html.c — `--report FILE.html`: one self-contained page a planner
 * can attach to a review (SPEC §12).
 *
 * Stages: the title and status; the inputs the run came from; the summary
 * table exactly as `evadyn run` prints it (limits, status, violations, and
 * whatever blocks the table carries, so the page and the terminal never
 * disagree); then the run's figures, rendered from the same gnuplot script
 * `--gnuplot` writes, as inline SVG. No network, no other file.
 */
#define _POSIX_C_SOURCE 200809L
#include "report.h"
#include "report_impl.h"

#include <stdlib.h>
#include <string.h>

#include "evadyn.h"
#include "html.h"
#include "inputs.h"

/* The figure writer html_gnuplot_figures calls. */
static void write_run_script(const void *user, const char *target, FILE *out)
{
    report_gnuplot((const eva_report_in *)user, target, out);
}

/* What a report writer prints to a stream, as a malloc'd string. */
static char *capture(void (*writer)(const eva_report_in *, FILE *), const eva_report_in *in)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    if (!fp)
        return NULL;
    writer(in, fp);
    if (fclose(fp) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

static const char *status_class(const eva_report_in *in)
{
    const char *s = sum_status(in->sum);
    return strcmp(s, "ok") == 0 ? "ok" : s;
}

static void put_input(FILE *out, const char *what, const char *value)
{
    fputs("<tr><th>", out);
    html_text(out, what);
    fputs("</th><td>", out);
    html_text(out, value);
    fputs("</td></tr>\n", out);
}

static void put_inputs(const eva_report_in *in, FILE *out)
{
    const eva_inputs *ins = in->inputs;
    fputs("<h2>Inputs</h2>\n<table>\n", out);
    if (ins) {
        put_input(out, "scenario file", ins->file[0] ? ins->file : "(not from a file)");
        if (in->model && in->model->crew.known)
            put_input(out, "model", "[crew] (de Leva 1996 segments)");
        else
            put_input(out, "model file", ins->model_file);
        put_input(out, "endpoint", ins->endpoint);
    }
    if (in->model) {
        /* who and what (SPEC §10) */
        char buf[512];
        put_input(out, "model sha256",
                  in->model->source_sha256[0] ? in->model->source_sha256 : "(unknown)");
        inputs_crew(in->model, buf, sizeof buf);
        put_input(out, "crew", buf);
        inputs_payload(in->model, ins ? ins->endpoint : NULL, buf, sizeof buf);
        put_input(out, "payload", buf);
        if (inputs_warning(in->model, buf, sizeof buf))
            put_input(out, "warning", buf);
    }
    put_input(out, "evadyn", EVA_VERSION);
    fputs("</table>\n", out);
}

int report_html(const eva_report_in *in, FILE *out, eva_diag *d)
{
    const char *suffix[3] = {"", "-posture", "-load"};
    const char *caption[3] = {
        "Figure 1. Joint angles (left axis) and torques (right axis) with their limits; "
        "points mark samples past a limit.",
        "Figure 2. Stick figures along the run with the payload and the hand path.",
        "Figure 3. Muscle torque (torque minus the suit's) in per cent of strength; dashed: "
        "50 % and 100 %."};
    const char *title = rpt_title(in);
    char *table;

    /* Title and status first: what a reviewer reads before anything else. */
    html_page_begin(out, title);
    fputs("<h1>evadyn report: ", out);
    html_text(out, title);
    fprintf(out, "</h1>\n<p>Status: <span class=\"%s\">%s</span></p>\n", status_class(in),
            sum_status(in->sum));

    put_inputs(in, out);

    /* The summary table, as the terminal shows it. */
    table = capture(report_table, in);
    if (!table)
        return eva_diag_set(d, NULL, 0, 0, "out of memory writing the report");
    fputs("<h2>Limits, violations and load</h2>\n", out);
    html_pre(out, "table", table);
    free(table);

    /* The figures, from the same script --gnuplot writes. */
    fputs("<h2>Figures</h2>\n", out);
    if (!in->model) {
        suffix[1] = suffix[2]; /* no stick figures without a model */
        caption[1] = "Figure 2. Muscle torque (torque minus the suit's) in per cent of "
                     "strength; dashed: 50 % and 100 %.";
    }
    if (html_gnuplot_figures(out, write_run_script, in, suffix, caption, in->model ? 3 : 2,
                             d) != 0)
        return -1;
    html_page_end(out);
    return 0;
}

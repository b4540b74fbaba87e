/* report_json.c — the run as one JSON document (SPEC §5): inputs, summary,
 * margins and the samples.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "inputs.h"
#include "text.h"

#include "report_impl.h"
#include "report_load.h"

/* ---------------------------------------------------------------------- */
/* JSON                                                                    */

void report_json_string(FILE *out, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    size_t left = strlen(s);
    fputc('"', out);
    for (; *p; p++, left--) {
        size_t n = txt_utf8_seq((const char *)p, left);
        if (n == 0) {
            fputs("\\ufffd", out); /* not UTF-8: the replacement character */
            continue;
        }
        if (n > 1) {
            fwrite(p, 1, n, out);
            p += n - 1;
            left -= n - 1;
            continue;
        }
        switch (*p) {
        case '"': fputs("\\\"", out); break;
        case '\\': fputs("\\\\", out); break;
        case '\b': fputs("\\b", out); break;
        case '\f': fputs("\\f", out); break;
        case '\n': fputs("\\n", out); break;
        case '\r': fputs("\\r", out); break;
        case '\t': fputs("\\t", out); break;
        default:
            if (*p < 0x20 || *p == 0x7f)
                fprintf(out, "\\u%04x", *p);
            else
                fputc(*p, out);
        }
    }
    fputc('"', out);
}

void report_json_num(FILE *out, double v)
{
    if (!isfinite(v))
        fputs("null", out); /* no samples */
    else
        fprintf(out, "%.9g", v == 0.0 ? 0.0 : v);
}

void report_json_put(FILE *out, const char *before, double v)
{
    fputs(before, out);
    report_json_num(out, v);
}

void report_json_range(FILE *out, const char *key, const eva_range *r)
{
    fprintf(out, "\"%s\": {\"min\": ", key);
    report_json_num(out, r->min);
    report_json_put(out, ", \"max\": ", r->max);
    fputc('}', out);
}

static void json_limits(FILE *out, const char *key, int has, const double lim[2])
{
    fprintf(out, "\"%s\": ", key);
    if (!has) {
        fputs("null", out);
        return;
    }
    fputc('[', out);
    report_json_num(out, lim[0]);
    report_json_put(out, ", ", lim[1]);
    fputc(']', out);
}

/* Which samples the summary covers and the tolerances it used (SPEC §12). */
static void json_summary_scope(const eva_summary *sm, FILE *out)
{
    fprintf(out, ",\n  \"summary\": {\"samples\": %d, \"flagged\": %d, \"valid_until_s\": ",
            sm->samples, sm->flagged);
    report_json_num(out, sm->valid_end_s);
    report_json_put(out, ", \"flagged_window_s\": ", sm->failure_window);
    report_json_put(out, "},\n  \"check\": {\"angle_tolerance_deg\": ", sm->angle_tol);
    report_json_put(out, ", \"torque_tolerance_Nm\": ", sm->torque_tol);
    fputc('}', out);
}

/* "margins": how far inside each limit the joint stayed (negative: past). */
static void json_margins(const eva_joint_summary *js, const eva_task_joint *c, FILE *out)
{
    int q;
    fputs("\"margins\": {", out);
    for (q = 0; q < 2; q++) {
        int has = c && (q ? c->has_torque_limits : c->has_angle_limits);
        double m = q ? js->torque_margin : js->angle_margin;
        double pct = q ? js->torque_margin_pct : js->angle_margin_pct;
        fprintf(out, "%s\"%s\": ", q ? ", " : "", q ? "torque" : "angle");
        if (!has || !isfinite(m)) {
            fputs("null", out);
            continue;
        }
        report_json_put(out, "{\"value\": ", m);
        report_json_put(out, ", \"pct\": ", pct);
        fprintf(out, ", \"at_limit\": %s}",
                (q ? js->torque_at_limit : js->angle_at_limit) ? "true" : "false");
    }
    fputc('}', out);
}

void report_json(const eva_report_in *in, FILE *out)
{
    const eva_result *r = in->res;
    const eva_summary *sm = in->sum;
    int nq = njoints(in), i;

    fputs("{\n  \"scenario\": ", out);
    report_json_string(out, rpt_title(in));
    if (in->model) {
        fputs(",\n  \"inputs\": ", out);
        inputs_json(in->model, in->inputs, 2, out);
    }
    fputs(",\n  \"status\": ", out);
    report_json_string(out, sum_status(sm));
    report_json_put(out, ",\n  \"duration_s\": ", r->duration);
    fprintf(out, ",\n  \"samples\": %d", r->n > 0 ? r->n : 0);
    fputs(",\n  \"end_s\": ", out);
    if (r->n > 0)
        report_json_num(out, r->t[r->n - 1]);
    else
        fputs("null", out);
    json_summary_scope(sm, out);
    fprintf(out, ",\n  \"bilateral\": %s", per_side(in) ? "true" : "false");
    fprintf(out, ",\n  \"units\": {\"angle\": \"deg\", \"velocity\": \"deg/s\", "
                 "\"acceleration\": \"deg/s^2\", \"torque\": \"%s\", \"time\": \"s\"}",
            per_side(in) ? "N*m per side" : "N*m");
    fputs(",\n  \"joints\": [", out);
    for (i = 0; i < nq; i++) {
        const eva_joint_summary *js = &sm->joint[i];
        const eva_task_joint *c = jtask(in, i);
        double alim[2], tlim[2];
        int has_a = angle_lim_deg(in, i, alim), has_t = torque_lim_side(in, i, tlim);
        int first = 1;
        fputs(i ? ",\n    {" : "\n    {", out);
        fputs("\"name\": ", out);
        report_json_string(out, jname(in, i));
        fputs(", \"mode\": ", out);
        report_json_string(out, jmode(in, i));
        fputs(", \"status\": ", out);
        report_json_string(out, sum_joint_status(js));
        fputs(",\n     ", out);
        report_json_range(out, "angle", &js->angle);
        fputs(", ", out);
        report_json_range(out, "velocity", &js->velocity);
        fputs(",\n     ", out);
        report_json_range(out, "acceleration", &js->acceleration);
        fputs(", ", out);
        report_json_range(out, "torque", &js->torque);
        fputs(",\n     ", out);
        json_limits(out, "angle_limits", has_a, alim);
        fputs(", ", out);
        json_limits(out, "torque_limits", has_t, tlim);
        fputs(",\n     \"violations\": [", out);
        if (js->angle_exceeded) {
            report_json_put(out, "{\"quantity\": \"angle\", \"first_s\": ", js->angle_first_s);
            report_json_put(out, ", \"worst\": ", js->angle_worst);
            fputc('}', out);
            first = 0;
        }
        if (js->torque_exceeded) {
            if (!first)
                fputs(", ", out);
            report_json_put(out, "{\"quantity\": \"torque\", \"first_s\": ", js->torque_first_s);
            report_json_put(out, ", \"worst\": ", js->torque_worst);
            fputc('}', out);
        }
        fputs("],\n     ", out);
        json_margins(js, c, out);
        fputs("}", out);
    }
    fputs(nq ? "\n  ],\n" : "],\n", out);
    rload_json(in, out);
    fputs("  \"failure\": ", out);
    if (r->failed) {
        report_json_put(out, "{\"t_s\": ", r->fail_t);
        fputs(", \"joint\": ", out);
        if (r->fail_joint >= 0 && r->fail_joint < nq)
            report_json_string(out, jname(in, r->fail_joint));
        else
            fputs("null", out);
        fputs(", \"reason\": ", out);
        {
            char buf[400];
            sim_fail_msg f = {SIM_FAIL_TEXT_REASON, NULL, 6, r->fail_t, 0.0, NULL,
                              r->fail_kind, r->fail_reason};
            sim_fail_text(buf, sizeof buf, &f);
            report_json_string(out, buf);
        }
        fputc('}', out);
    } else {
        fputs("null", out);
    }
    fprintf(out, ",\n  \"solver\": {\"compliant\": %s, \"steps\": %ld, \"rhs_evals\": %ld, "
                 "\"ik_iterations\": %ld}\n}\n",
            r->compliant ? "true" : "false", r->steps, r->rhs_evals, r->ik_iterations);
}

/* Shared with report_load.c (report_csv_name is in report_csv.c). */
const char *report_joint_name(const eva_report_in *in, int i)
{
    return jname(in, i);
}

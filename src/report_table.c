/* report_table.c — the summary table `run` prints (SPEC §5): inputs, the
 * run's status, a row per joint with extremes and limits, violations and
 * margins. Angles in degrees, torques per side for a bilateral model.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "inputs.h"
#include "text.h"

#include "report_impl.h"
#include "report_load.h"

/* ---------------------------------------------------------------------- */
/* Table                                                                   */

/* A number for a 6-wide table cell. */
static void cell_num(char *buf, size_t n, double v)
{
    if (!isfinite(v)) {
        snprintf(buf, n, "-");
        return;
    }
    if (v == 0.0)
        v = 0.0;    /* -0 as 0; a tiny negative stays "-0.0", below a 0 limit */
    snprintf(buf, n, "%.1f", v);
    if (strlen(buf) > 6)
        snprintf(buf, n, "%.0f", v);
    if (strlen(buf) > 6)
        snprintf(buf, n, "%.0e", v);
}

static void limit_str(char *buf, size_t n, int has, const double lim[2])
{
    if (!has)
        snprintf(buf, n, "-");
    else
        snprintf(buf, n, "%.4g..%.4g", lim[0], lim[1]);
}

/* The strength a joint's torque is checked against: its torque_limits
 * (times strength_factor), or "anderson2007" (varies with the sample). */
static void strength_str(char *buf, size_t n, const eva_report_in *in, int i)
{
    const eva_task_joint *c = jtask(in, i);
    double lim[2];
    int has = torque_lim_side(in, i, lim);
    if (c && c->strength == EVA_STRENGTH_ANDERSON2007) {
        snprintf(buf, n, "anderson2007");
        return;
    }
    if (has) {
        lim[0] *= c->strength_factor;
        lim[1] *= c->strength_factor;
    }
    limit_str(buf, n, has, lim);
}

/* Centre `s` in a field of width w. */
static void put_centered(FILE *out, const char *s, int w)
{
    int len = (int)strlen(s);
    int left = len < w ? (w - len) / 2 : 0;
    int right = len < w ? w - len - left : 0;
    fprintf(out, "%*s%s%*s", left, "", s, right, "");
}

static void put_rule(FILE *out, int w)
{
    int i;
    for (i = 0; i < w; i++)
        fputc('-', out);
    fputc('\n', out);
}

/* Column widths of the table: the longest name, limit text and status. */
typedef struct {
    int nw, alw, tlw, sw;  /* characters: name, angle limits, torque limits, status */
    int gap;               /* spaces before the limit and status columns */
    int width;             /* characters of a row */
} table_cols;

static void table_widths(const eva_report_in *in, table_cols *tc)
{
    int nq = njoints(in), i;
    char buf[64];
    tc->nw = 5;
    tc->alw = 9;
    tc->tlw = 10;
    tc->sw = 6;
    for (i = 0; i < nq; i++) {
        double alim[2];
        int has_a = angle_lim_deg(in, i, alim);
        int l = (int)strlen(jname(in, i));
        if (l > tc->nw)
            tc->nw = l;
        limit_str(buf, sizeof buf, has_a, alim);
        if ((int)strlen(buf) > tc->alw)
            tc->alw = (int)strlen(buf);
        strength_str(buf, sizeof buf, in, i);
        if ((int)strlen(buf) > tc->tlw)
            tc->tlw = (int)strlen(buf);
        l = (int)strlen(sum_joint_status(&in->sum->joint[i]));
        if (l > tc->sw)
            tc->sw = l;
    }
    /* Two spaces before the limit and status columns when that fits in
     * 120 columns, one otherwise. */
    tc->width = tc->nw + 1 + 9 + 4 * 14 + tc->alw + tc->tlw + tc->sw;
    tc->gap = tc->width + 6 <= 120 ? 2 : 1;
    tc->width += 3 * tc->gap;
}

static int count_at_limit(const eva_report_in *in)
{
    int i, c = 0;
    for (i = 0; i < njoints(in); i++)
        if (in->sum->joint[i].angle_at_limit || in->sum->joint[i].torque_at_limit)
            c++;
    return c;
}

/* The lines above the table: inputs, the run, its status, where it stopped
 * and which samples the summary covers. */
static void table_header(const eva_report_in *in, FILE *out)
{
    const eva_result *r = in->res;
    const eva_summary *sm = in->sum;
    int nq = njoints(in), nbad = count_exceeded(in), nat = count_at_limit(in);
    fprintf(out, "scenario  %s\n", rpt_title(in));
    if (in->model)
        inputs_table(in->model, in->inputs, out); /* what the run came from (SPEC §10) */
    fprintf(out, "run       %g s planned, %d samples", r->duration, r->n > 0 ? r->n : 0);
    if (r->n > 0)
        fprintf(out, " (t = %g .. %g s)", r->t[0], r->t[r->n - 1]);
    fprintf(out, ", %s\n", r->compliant ? "compliant (integrated)" : "kinematic");
    if (sm->failed)
        fprintf(out, "status    FAILED%s\n", nbad ? " (limits exceeded before it stopped)" : "");
    else if (nbad)
        fprintf(out, "status    EXCEEDED: %d of %d joints past a limit\n", nbad, nq);
    else if (nat)
        fprintf(out, "status    AT LIMIT: %d of %d joints on a limit or past it by no more than "
                     "the tolerance (%g deg, %g N*m)\n",
                nat, nq, sm->angle_tol, sm->torque_tol);
    else
        fprintf(out, "status    ok: every joint within its limits\n");
    fprintf(out, "units     angle deg, velocity deg/s, acceleration deg/s^2, torque N*m%s\n",
            per_side(in) ? " per side (limits too)" : "");
    if (r->failed) {
        char buf[400];
        sim_fail_msg f = {SIM_FAIL_TEXT_TRAILING, "run stopped", 6, r->fail_t, 0.0,
                          r->fail_joint >= 0 && r->fail_joint < nq ? jname(in, r->fail_joint)
                                                                   : NULL,
                          r->fail_kind, r->fail_reason};
        sim_fail_text(buf, sizeof buf, &f);
        fprintf(out, "%s\n", buf);
    }
    if (sm->flagged > 0)
        fprintf(out, "summary   of the %d samples t = %g .. %g s: the last %d, within %g s of "
                     "the failure, are flagged and left out\n",
                sm->samples, r->t[0], sm->valid_end_s, sm->flagged, sm->failure_window);
    fputc('\n', out);
}

/* One row per joint: extremes, limits, status. */
static void table_rows(const eva_report_in *in, const table_cols *tc, FILE *out)
{
    static const char *const group[4] = {"angle (deg)", "vel (deg/s)", "acc (deg/s^2)",
                                         "torque (N*m)"};
    int nq = njoints(in), i, g, gap = tc->gap;
    char buf[64];
    fprintf(out, "%-*s %-9s", tc->nw, "", "");
    for (g = 0; g < 4; g++) {
        fputc(' ', out);
        put_centered(out, group[g], 13);
    }
    fprintf(out, "%*s%-*s%*s%s\n", gap, "", tc->alw, "angle lim", gap, "", "torque lim");
    fprintf(out, "%-*s %-9s", tc->nw, "joint", "mode");
    for (g = 0; g < 4; g++)
        fprintf(out, " %6s %6s", "min", "max");
    fprintf(out, "%*s%-*s%*s%-*s%*s%s\n", gap, "", tc->alw, "(deg)", gap, "", tc->tlw, "(N*m)",
            gap, "", "status");
    put_rule(out, tc->width);
    for (i = 0; i < nq; i++) {
        const eva_joint_summary *js = &in->sum->joint[i];
        double alim[2];
        int has_a = angle_lim_deg(in, i, alim);
        const eva_range *rg[4];
        rg[0] = &js->angle;
        rg[1] = &js->velocity;
        rg[2] = &js->acceleration;
        rg[3] = &js->torque;
        fprintf(out, "%-*s %-9s", tc->nw, jname(in, i), jmode(in, i));
        for (g = 0; g < 4; g++) {
            char a[32], b[32];
            cell_num(a, sizeof a, rg[g]->min);
            cell_num(b, sizeof b, rg[g]->max);
            fprintf(out, " %6s %6s", a, b);
        }
        limit_str(buf, sizeof buf, has_a, alim);
        fprintf(out, "%*s%-*s", gap, "", tc->alw, buf);
        strength_str(buf, sizeof buf, in, i);
        fprintf(out, "%*s%-*s%*s%s\n", gap, "", tc->tlw, buf, gap, "", sum_joint_status(js));
    }
    put_rule(out, tc->width);
}

/* Violations: when each started and how far past the band it went. */
static void table_violations(const eva_report_in *in, const table_cols *tc, FILE *out)
{
    int nq = njoints(in), i, nw = tc->nw;
    char buf[64];
    if (!count_exceeded(in)) {
        if (!in->sum->failed)
            fprintf(out, "no limit exceeded (\"-\": no limit data for that joint)\n");
        return;
    }
    fprintf(out, "limit violations:\n  %-*s  %-6s  %14s  %12s  %s\n", nw, "joint", "limit",
            "first past (s)", "worst excess", "limits");
    for (i = 0; i < nq; i++) {
        const eva_joint_summary *js = &in->sum->joint[i];
        const eva_task_joint *c = jtask(in, i);
        double alim[2];
        char worst[32];
        if (js->angle_exceeded && angle_lim_deg(in, i, alim)) {
            limit_str(buf, sizeof buf, 1, alim);
            snprintf(worst, sizeof worst, "%.3g deg", js->angle_worst);
            fprintf(out, "  %-*s  %-6s  %14.3f  %12s  %s deg\n", nw, jname(in, i), "angle",
                    js->angle_first_s, worst, buf);
        }
        if (js->torque_exceeded && c) {
            strength_str(buf, sizeof buf, in, i);
            snprintf(worst, sizeof worst, "%.3g N*m", js->torque_worst);
            fprintf(out, "  %-*s  %-6s  %14.3f  %12s  %s%s\n", nw, jname(in, i), "torque",
                    js->torque_first_s, worst, buf,
                    c->strength == EVA_STRENGTH_ANDERSON2007 ? "" : " N*m");
        }
    }
}

/* "12.3 deg  9.5%" (or "-" without a limit), a margin cell. */
static void margin_str(char *buf, size_t n, double m, double pct, const char *unit, int at)
{
    if (!isfinite(m)) {
        snprintf(buf, n, "-");
        return;
    }
    snprintf(buf, n, "%.3g %s (%.3g%%)%s", m == 0.0 ? 0.0 : m, unit, pct == 0.0 ? 0.0 : pct,
             at ? " at limit" : "");
}

/* Margins: the least distance inside each limit over the run. */
static void table_margins(const eva_report_in *in, const table_cols *tc, FILE *out)
{
    int nq = njoints(in), i;
    fprintf(out, "margins (least distance inside each limit over the samples summarised, "
                 "and %% of the limit range; negative: past it):\n"
                 "  %-*s  %-32s  %s\n",
            tc->nw, "joint", "angle", "torque");
    for (i = 0; i < nq; i++) {
        const eva_joint_summary *js = &in->sum->joint[i];
        char a[64], t[64];
        margin_str(a, sizeof a, js->angle_margin, js->angle_margin_pct, "deg",
                   js->angle_at_limit);
        margin_str(t, sizeof t, js->torque_margin, js->torque_margin_pct, "N*m",
                   js->torque_at_limit);
        fprintf(out, "  %-*s  %-32s  %s\n", tc->nw, jname(in, i), a, t);
    }
}

void report_table(const eva_report_in *in, FILE *out)
{
    table_cols tc;
    table_widths(in, &tc);
    table_header(in, out);
    table_rows(in, &tc, out);
    table_violations(in, &tc, out);
    table_margins(in, &tc, out);
    rload_table(in, out);
}

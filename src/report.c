/* report.c — outputs of a run: summary table, CSV, JSON, gnuplot script,
 * OpenSim motion (.mot) and storage (.sto) files (SPEC §5).
 *
 * Every writer only reads the run (eva_report_in is all const) and writes to
 * a stream; report_write_file() puts any of them behind an atomic write.
 * Angles are reported in degrees, torques as the result holds them (per side
 * for a bilateral model).
 */
#include "report.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <string.h>

#include "evadyn.h"
#include "fileio.h"
#include "crew.h"
#include "gnuplot.h"
#include "inputs.h"
#include "kinematics.h"
#include "report_load.h"
#include "text.h"


/* Number of instants drawn as stick figures in the posture figure. */
#define POSTURE_INSTANTS 8

/* ---------------------------------------------------------------------- */
/* Shared helpers                                                          */

/* Joint i's name: the scenario's section name, else the body's name. */
static const char *jname(const eva_report_in *in, int i)
{
    if (in->scn && i < in->scn->njoint && in->scn->joint[i].name[0])
        return in->scn->joint[i].name;
    if (in->model && i < in->model->nq)
        return in->model->body[in->model->q_body[i]].name;
    return "?";
}

static const char *mode_word(eva_mode m)
{
    switch (m) {
    case EVA_MODE_FIXED: return "fixed";
    case EVA_MODE_COMPLIANT: return "compliant";
    case EVA_MODE_DRIVEN: return "driven";
    }
    return "?";
}

static const char *jmode(const eva_report_in *in, int i)
{
    if (in->scn && i < in->scn->njoint)
        return mode_word(in->scn->joint[i].mode);
    return "fixed";
}

static const eva_joint_cfg *jcfg(const eva_report_in *in, int i)
{
    if (in->scn && i < in->scn->njoint)
        return &in->scn->joint[i];
    return NULL;
}

static int has_alim(const eva_report_in *in, int i)
{
    const eva_joint_cfg *c = jcfg(in, i);
    return c && c->has_angle_limits;
}

static int has_tlim(const eva_report_in *in, int i)
{
    const eva_joint_cfg *c = jcfg(in, i);
    return c && c->has_torque_limits;
}

static const char *scn_title(const eva_report_in *in)
{
    if (in->scn && in->scn->name[0])
        return in->scn->name;
    return "evadyn run";
}

static int per_side(const eva_report_in *in)
{
    return in->scn && in->scn->bilateral;
}

/* Joints reported: the result's, bounded by what the summary holds. */
static int njoints(const eva_report_in *in)
{
    int nq = in->res->nq;
    if (nq > EVA_MAX_BODIES)
        nq = EVA_MAX_BODIES;
    return nq < 0 ? 0 : nq;
}

/* Sample k of joint i; -0 printed as 0. */
static double sample(const double *a, const eva_result *r, int k, int i)
{
    double v = a[(size_t)k * (size_t)r->nq + (size_t)i];
    return v == 0.0 ? 0.0 : v;
}

static int count_exceeded(const eva_report_in *in)
{
    int i, c = 0;
    for (i = 0; i < njoints(in); i++)
        if (in->sum->joint[i].angle_exceeded || in->sum->joint[i].torque_exceeded)
            c++;
    return c;
}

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
static void strength_str(char *buf, size_t n, const eva_joint_cfg *c)
{
    double f = c && c->has_strength_factor ? c->strength_factor : 1.0;
    double lim[2];
    if (c && c->strength == EVA_STRENGTH_ANDERSON2007) {
        snprintf(buf, n, "anderson2007");
        return;
    }
    if (c) {
        lim[0] = f * c->torque_limits[0];
        lim[1] = f * c->torque_limits[1];
    }
    limit_str(buf, n, c && c->has_torque_limits, c ? lim : NULL);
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
        const eva_joint_cfg *c = jcfg(in, i);
        int l = (int)strlen(jname(in, i));
        if (l > tc->nw)
            tc->nw = l;
        limit_str(buf, sizeof buf, c && c->has_angle_limits, c ? c->angle_limits : NULL);
        if ((int)strlen(buf) > tc->alw)
            tc->alw = (int)strlen(buf);
        strength_str(buf, sizeof buf, c);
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
    fprintf(out, "scenario  %s\n", scn_title(in));
    if (in->model)
        inputs_table(in->model, in->scn, out); /* what the run came from (SPEC §10) */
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
        fprintf(out, "run stopped at t = %g s: %s", r->fail_t,
                r->fail_reason[0] ? r->fail_reason : "simulation failed");
        if (r->fail_joint >= 0 && r->fail_joint < nq)
            fprintf(out, " (joint %s)", jname(in, r->fail_joint));
        fputc('\n', out);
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
        const eva_joint_cfg *c = jcfg(in, i);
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
        limit_str(buf, sizeof buf, c && c->has_angle_limits, c ? c->angle_limits : NULL);
        fprintf(out, "%*s%-*s", gap, "", tc->alw, buf);
        strength_str(buf, sizeof buf, c);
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
        const eva_joint_cfg *c = jcfg(in, i);
        char worst[32];
        if (js->angle_exceeded) {
            limit_str(buf, sizeof buf, 1, c->angle_limits);
            snprintf(worst, sizeof worst, "%.3g deg", js->angle_worst);
            fprintf(out, "  %-*s  %-6s  %14.3f  %12s  %s deg\n", nw, jname(in, i), "angle",
                    js->angle_first_s, worst, buf);
        }
        if (js->torque_exceeded) {
            strength_str(buf, sizeof buf, c);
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

static void csv_header(const eva_report_in *in, FILE *out, char sep, int with_target)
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

static void csv_row(const eva_report_in *in, FILE *out, int k, char sep, int with_target)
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
    csv_header(in, out, ',', 0);
    for (k = 0; k < in->res->n; k++)
        csv_row(in, out, k, ',', 0);
}

/* ---------------------------------------------------------------------- */
/* JSON                                                                    */

/* Bytes of the well-formed UTF-8 sequence at p (RFC 3629: no overlongs, no
 * surrogates, at most U+10FFFF), 0 when it is not one. */
static int utf8_seq(const unsigned char *p)
{
    unsigned char lo = 0x80, hi = 0xBF;
    int n, i;
    if (p[0] < 0x80)
        return 1;
    if (p[0] >= 0xC2 && p[0] <= 0xDF)
        n = 2;
    else if (p[0] >= 0xE0 && p[0] <= 0xEF)
        n = 3;
    else if (p[0] >= 0xF0 && p[0] <= 0xF4)
        n = 4;
    else
        return 0;
    if (p[0] == 0xE0)
        lo = 0xA0;
    else if (p[0] == 0xED)
        hi = 0x9F;
    else if (p[0] == 0xF0)
        lo = 0x90;
    else if (p[0] == 0xF4)
        hi = 0x8F;
    if (p[1] < lo || p[1] > hi)
        return 0;
    for (i = 2; i < n; i++)
        if (p[i] < 0x80 || p[i] > 0xBF)
            return 0;
    return n;
}

void report_json_string(FILE *out, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    fputc('"', out);
    for (; *p; p++) {
        int n = utf8_seq(p);
        if (n == 0) {
            fputs("\\ufffd", out); /* not UTF-8: the replacement character */
            continue;
        }
        if (n > 1) {
            fwrite(p, 1, (size_t)n, out);
            p += n - 1;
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

/* A JSON number; NaN and infinities (no samples) as null. */
static void json_num(FILE *out, double v)
{
    if (!isfinite(v))
        fputs("null", out);
    else
        fprintf(out, "%.9g", v == 0.0 ? 0.0 : v);
}

static void json_range(FILE *out, const char *key, const eva_range *r)
{
    fprintf(out, "\"%s\": {\"min\": ", key);
    json_num(out, r->min);
    fputs(", \"max\": ", out);
    json_num(out, r->max);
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
    json_num(out, lim[0]);
    fputs(", ", out);
    json_num(out, lim[1]);
    fputc(']', out);
}

/* Which samples the summary covers and the tolerances it used (SPEC §12). */
static void json_summary_scope(const eva_summary *sm, FILE *out)
{
    fprintf(out, ",\n  \"summary\": {\"samples\": %d, \"flagged\": %d, \"valid_until_s\": ",
            sm->samples, sm->flagged);
    json_num(out, sm->valid_end_s);
    fputs(", \"flagged_window_s\": ", out);
    json_num(out, sm->failure_window);
    fputs("},\n  \"check\": {\"angle_tolerance_deg\": ", out);
    json_num(out, sm->angle_tol);
    fputs(", \"torque_tolerance_Nm\": ", out);
    json_num(out, sm->torque_tol);
    fputc('}', out);
}

/* "margins": how far inside each limit the joint stayed (negative: past). */
static void json_margins(const eva_joint_summary *js, const eva_joint_cfg *c, FILE *out)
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
        fputs("{\"value\": ", out);
        json_num(out, m);
        fputs(", \"pct\": ", out);
        json_num(out, pct);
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
    report_json_string(out, scn_title(in));
    if (in->model) {
        fputs(",\n  \"inputs\": ", out);
        inputs_json(in->model, in->scn, 2, out);
    }
    fputs(",\n  \"status\": ", out);
    report_json_string(out, sum_status(sm));
    fputs(",\n  \"duration_s\": ", out);
    json_num(out, r->duration);
    fprintf(out, ",\n  \"samples\": %d", r->n > 0 ? r->n : 0);
    fputs(",\n  \"end_s\": ", out);
    if (r->n > 0)
        json_num(out, r->t[r->n - 1]);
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
        const eva_joint_cfg *c = jcfg(in, i);
        int first = 1;
        fputs(i ? ",\n    {" : "\n    {", out);
        fputs("\"name\": ", out);
        report_json_string(out, jname(in, i));
        fputs(", \"mode\": ", out);
        report_json_string(out, jmode(in, i));
        fputs(", \"status\": ", out);
        report_json_string(out, sum_joint_status(js));
        fputs(",\n     ", out);
        json_range(out, "angle", &js->angle);
        fputs(", ", out);
        json_range(out, "velocity", &js->velocity);
        fputs(",\n     ", out);
        json_range(out, "acceleration", &js->acceleration);
        fputs(", ", out);
        json_range(out, "torque", &js->torque);
        fputs(",\n     ", out);
        json_limits(out, "angle_limits", c && c->has_angle_limits, c ? c->angle_limits : NULL);
        fputs(", ", out);
        json_limits(out, "torque_limits", c && c->has_torque_limits, c ? c->torque_limits : NULL);
        fputs(",\n     \"violations\": [", out);
        if (js->angle_exceeded) {
            fputs("{\"quantity\": \"angle\", \"first_s\": ", out);
            json_num(out, js->angle_first_s);
            fputs(", \"worst\": ", out);
            json_num(out, js->angle_worst);
            fputc('}', out);
            first = 0;
        }
        if (js->torque_exceeded) {
            if (!first)
                fputs(", ", out);
            fputs("{\"quantity\": \"torque\", \"first_s\": ", out);
            json_num(out, js->torque_first_s);
            fputs(", \"worst\": ", out);
            json_num(out, js->torque_worst);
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
        fputs("{\"t_s\": ", out);
        json_num(out, r->fail_t);
        fputs(", \"joint\": ", out);
        if (r->fail_joint >= 0 && r->fail_joint < nq)
            report_json_string(out, jname(in, r->fail_joint));
        else
            fputs("null", out);
        fputs(", \"reason\": ", out);
        report_json_string(out, r->fail_reason[0] ? r->fail_reason : "simulation failed");
        fputc('}', out);
    } else {
        fputs("null", out);
    }
    fprintf(out, ",\n  \"solver\": {\"compliant\": %s, \"steps\": %ld, \"rhs_evals\": %ld, "
                 "\"ik_iterations\": %ld}\n}\n",
            r->compliant ? "true" : "false", r->steps, r->rhs_evals, r->ik_iterations);
}

/* Shared with report_load.c. */
const char *report_joint_name(const eva_report_in *in, int i)
{
    return jname(in, i);
}

void report_csv_name(FILE *out, char sep, const char *name, const char *suffix)
{
    csv_name(out, sep, name, suffix);
}

void report_json_num(FILE *out, double v)
{
    json_num(out, v);
}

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
    put_oneline(out, scn_title(in));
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
        inputs_oneline(in->model, in->scn, line, sizeof line);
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

/* ---------------------------------------------------------------------- */
/* gnuplot                                                                 */

/* An axis range covering the data and the limits, padded. */
static void gp_range(double lo, double hi, int has_lim, const double lim[2], double *a,
                     double *b)
{
    double span, pad;
    if (!isfinite(lo) || !isfinite(hi)) {
        lo = has_lim ? lim[0] : -1.0;
        hi = has_lim ? lim[1] : 1.0;
    }
    if (has_lim) {
        if (lim[0] < lo)
            lo = lim[0];
        if (lim[1] > hi)
            hi = lim[1];
    }
    span = hi - lo;
    if (span < 1e-9 * (fabs(lo) + fabs(hi)) || span < 1e-12) {
        pad = fabs(lo) * 0.05;
        if (pad < 1.0)
            pad = 1.0;
        *a = lo - pad;
        *b = hi + pad;
        return;
    }
    *a = lo - 0.08 * span;
    *b = hi + 0.18 * span;  /* room for the key */
}

static void gp_panel_title(const eva_report_in *in, int i, int torque, char *buf, size_t n)
{
    const eva_joint_summary *js = &in->sum->joint[i];
    int len = snprintf(buf, n, "%s (%s) %s: ", jname(in, i), jmode(in, i),
                       torque ? "torque" : "angle");
    if (len < 0 || (size_t)len >= n)
        return;
    if (!torque && js->angle_exceeded)
        snprintf(buf + len, n - (size_t)len, "past its limits from %.2f s (worst %.3g°)",
                 js->angle_first_s, js->angle_worst);
    else if (torque && js->torque_exceeded)
        snprintf(buf + len, n - (size_t)len, "past its limits from %.2f s (worst %.3g N·m)",
                 js->torque_first_s, js->torque_worst);
    else if (torque ? !has_tlim(in, i) : !has_alim(in, i))
        snprintf(buf + len, n - (size_t)len, "no %s data, no limit to check",
                 torque ? "strength" : "mobility");
    else
        snprintf(buf + len, n - (size_t)len, "ok");
}

/* A figure title and, on a second line, the crew and payload it belongs to
 * (SPEC §10: two runs with different payloads never look the same). */
static void gp_title_inputs(const eva_report_in *in, FILE *out, const char *title)
{
    char sub[400];
    gp_str(out, title);
    if (!in->model)
        return;
    inputs_short(in->model, in->scn, sub, sizeof sub);
    fputs(".\"\\n\".", out);
    gp_str(out, sub);
}

static void gp_header(const eva_report_in *in, const char *target, FILE *out, int width,
                      int height)
{
    const char *suffix[3] = {"", "-posture", "-load"};
    const char *what[3] = {"a row per joint: angle and torque against time, each with its limits",
                           "stick figures, payload and hand path",
                           "one panel per joint: muscle torque in % of strength"};
    char title[400];
    if (!in->model) {
        suffix[1] = suffix[2];
        what[1] = what[2];
    }
    snprintf(title, sizeof title, "the run of scenario \"%s\"", scn_title(in));
    gp_preamble(out, target, title, "every sample", suffix, what, in->model ? 3 : 2, width,
                height);
}

#define GP_ANGLE_RGB "#1f5fa8"
#define GP_ANGLE_DARK "#0b2d5e"
#define GP_TORQUE_RGB "#c8461e"
#define GP_TORQUE_DARK "#7a1f06"

/* The two dashed limit lines of one quantity, and, when the joint went
 * past them, points on the samples of data column `col` outside the band.
 * `nplot` says whether a plot clause came before. Returns the clauses
 * added. */
static int gp_limit_plots(FILE *out, int nplot, const char *what, const double lim[2], int col,
                          int exceeded, const char *rgb, const char *dark)
{
    fprintf(out, "%s%.9g with lines dt 2 lw 1.5 lc rgb \"%s\" title \"%s limits\", \\\n"
                 "         %.9g with lines dt 2 lw 1.5 lc rgb \"%s\" notitle",
            nplot ? ", \\\n         " : "", lim[0], rgb, what, lim[1], rgb);
    if (exceeded)
        fprintf(out, ", \\\n         $data using 1:(($%d < %.9g || $%d > %.9g) ? $%d : "
                     "NaN) with points pt 7 ps 0.55 lc rgb \"%s\" title \"past %s limit\"",
                col, lim[0], col, lim[1], col, dark, what);
    return 2;
}

/* One panel: a quantity of joint i against time, its limits when the joint
 * has them, and otherwise a note that there is no such data. */
static void gp_quantity_panel(const eva_report_in *in, FILE *out, int i, int torque)
{
    const eva_joint_summary *js = &in->sum->joint[i];
    const eva_joint_cfg *c = jcfg(in, i);
    int col = torque ? 5 + 4 * i : 2 + 4 * i;
    int has = torque ? has_tlim(in, i) : has_alim(in, i);
    const double *lim = !c ? NULL : torque ? c->torque_limits : c->angle_limits;
    const eva_range *rg = torque ? &js->torque : &js->angle;
    int exceeded = torque ? js->torque_exceeded : js->angle_exceeded;
    const char *rgb = torque ? GP_TORQUE_RGB : GP_ANGLE_RGB;
    const char *dark = torque ? GP_TORQUE_DARK : GP_ANGLE_DARK;
    char title[512];
    double lo, hi;
    int nplot = 0;

    /* The scale comes from the summarised samples and the limits only, so
     * samples flagged before a failure cannot stretch it. */
    gp_range(rg->min, rg->max, has, lim, &lo, &hi);
    gp_panel_title(in, i, torque, title, sizeof title);
    fprintf(out, "    # joint %d: %s %s (column %d)\n    set title ", i, jname(in, i),
            torque ? "torque" : "angle", col);
    gp_str(out, title);
    fprintf(out, " tc rgb \"%s\" font \",11\"\n", exceeded ? "#b00000" : "#202020");
    fprintf(out, "    set ylabel \"%s\" tc rgb \"%s\"\n    set ytics tc rgb \"%s\"\n",
            torque ? (per_side(in) ? "torque (N·m per side)" : "torque (N·m)") : "angle (deg)",
            rgb, rgb);
    fprintf(out, "    set yrange [%.9g:%.9g]\n", lo, hi);
    fprintf(out, "    plot ");
    if (in->res->n > 0 && in->sum->flagged > 0) {
        /* the samples summarised, then the flagged ones in grey */
        double v = in->sum->valid_end_s;
        fprintf(out, "$data using 1:(($1 <= %.9g) ? $%d : NaN) with lines lw 2 lc rgb \"%s\" "
                     "title \"%s\", \\\n"
                     "         $data using 1:(($1 >= %.9g) ? $%d : NaN) with lines lw 1.5 "
                     "lc rgb \"#a0a0a0\" title \"flagged: approaching the failure\"",
                v, col, rgb, torque ? "torque" : "angle", v, col);
        nplot += 2;
    } else if (in->res->n > 0) {
        fprintf(out, "$data using 1:%d with lines lw 2 lc rgb \"%s\" title \"%s\"", col, rgb,
                torque ? "torque" : "angle");
        nplot++;
    }
    if (has)
        nplot += gp_limit_plots(out, nplot, torque ? "strength" : "mobility", lim, col, exceeded,
                                rgb, dark);
    if (!nplot)
        fprintf(out, "NaN notitle");
    fputc('\n', out);
}

/* Figure 1: a row per joint, its angle on the left and its torque on the
 * right, each panel with its own scale and its own limits. */
static void gp_joint_panels(const eva_report_in *in, FILE *out, int rows)
{
    const eva_result *r = in->res;
    int nq = njoints(in), i;
    char title[512];
    double tend = r->duration;
    if (r->n > 0 && r->t[r->n - 1] > tend)
        tend = r->t[r->n - 1];
    if (!(tend > 0.0))
        tend = 1.0;

    fprintf(out, "    reset\n"
                 "    set encoding utf8\n"
                 "    set grid xtics ytics lc rgb \"#e0e0e0\" lw 1 dt 1\n"
                 "    set border lw 1.2\n"
                 "    set xrange [0:%.9g]\n"
                 "    set key top right horizontal opaque font \",9\" samplen 2\n",
            tend);
    if (r->failed)
        fprintf(out, "    set arrow 1 from %.9g, graph 0 to %.9g, graph 1 nohead lc rgb "
                     "\"#b00000\" lw 1.5 dt 3 front\n"
                     "    set label 2 \"run stopped\" at %.9g, graph 0.08 right offset -0.5, 0 "
                     "tc rgb \"#b00000\"\n",
                r->fail_t, r->fail_t, r->fail_t);
    if (in->model) {
        /* the crew and payload under the figure (SPEC §10) */
        char sub[400];
        inputs_short(in->model, in->scn, sub, sizeof sub);
        fprintf(out, "    set label 106 ");
        gp_str(out, sub);
        fprintf(out, " at screen 0.5, screen 0.012 center font \",10\"\n");
    }
    fprintf(out, "    set multiplot layout %d,2 rowsfirst margins 0.06, 0.98, 0.045, 0.93 "
                 "spacing 0.07, %.3f title ",
            rows, rows > 3 ? 0.045 : 0.08);
    snprintf(title, sizeof title, "%s: joint angles (left) and torques%s (right), status %s",
             scn_title(in), per_side(in) ? " per side" : "", sum_status(in->sum));
    gp_str(out, title);
    fprintf(out, " font \",15\"\n");
    for (i = 0; i < nq; i++) {
        if (i == nq - 1)   /* x label on the bottom row only */
            fprintf(out, "    set xlabel \"t (s)\" offset 0, 0.5\n");
        gp_quantity_panel(in, out, i, 0);
        gp_quantity_panel(in, out, i, 1);
        if (i == 0)
            fprintf(out, "    unset label 106\n");
    }
    fprintf(out, "    unset multiplot\n");
}

/* Sample index of instant s of nsel: spread evenly from t = 0; the last
 * sample is included when the run failed (where it stopped matters), left
 * out otherwise (a closed path ends where it began). */
static int instant(const eva_result *r, int s, int nsel)
{
    int den = r->failed ? nsel - 1 : nsel;
    if (den < 1)
        return 0;
    return (int)lround((double)s * (r->n - 1) / den);
}

/* Which bodies have bodies outboard (haschild), and which are drawn as
 * the payload: welded bodies with nothing outboard. Returns how many
 * payload bodies there are. */
static int body_roles(const eva_model *m, int haschild[EVA_MAX_BODIES],
                      int payload[EVA_MAX_BODIES])
{
    int b, n = 0;
    memset(haschild, 0, sizeof(int) * EVA_MAX_BODIES);
    for (b = 0; b < m->nbody; b++)
        if (m->body[b].parent >= 0)
            haschild[m->body[b].parent] = 1;
    for (b = 0; b < m->nbody; b++) {
        payload[b] = m->body[b].joint == EVA_JOINT_WELD && !haschild[b];
        n += payload[b];
    }
    return n;
}

/* One segment a-b at time t, as a datablock pair of lines. */
static void put_segment(FILE *out, const double a[2], const double b[2], double t)
{
    fprintf(out, "%.6f %.6f %.9g\n%.6f %.6f %.9g\n\n", a[0], a[1], t, b[0], b[1], t);
}

/* The head (figures only, crew_head): a circle on the trunk at each
 * instant; x_m y_m t_s. Opens the datablock the caller closes. */
static void gp_head_data(const eva_model *m, const kin_pos *p, const double *t, int nsel,
                         FILE *out)
{
    double hc[2], hr;
    int tr = crew_head(m, hc, &hr), s, v;
    fprintf(out, "EOD\n# head: a %.3g m circle on the trunk (figures only); x_m y_m t_s\n"
                 "$head << EOD\n", tr >= 0 ? hr : 0.0);
    if (tr < 0)
        return;
    for (s = 0; s < nsel; s++) {
        double c = cos(p[s].theta[tr]), sn = sin(p[s].theta[tr]);
        double cx = p[s].com[tr][0] + c * hc[0] - sn * hc[1];
        double cy = p[s].com[tr][1] + sn * hc[0] + c * hc[1];
        for (v = 0; v <= 24; v++) {
            double a = 2 * 3.14159265358979323846 * v / 24;
            fprintf(out, "%.6f %.6f %.9g\n", cx + hr * cos(a), cy + hr * sin(a), t[s]);
        }
        fputc('\n', out);
    }
}

/* Posture datablocks: stick figures at a few instants, joint points, the
 * payload (welded leaf bodies) as a thick segment and a box. */
static void gp_posture_data(const eva_report_in *in, FILE *out, int *ninst)
{
    static const double corner[5][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}};
    const eva_model *m = in->model;
    const eva_result *r = in->res;
    int nsel = r->n < POSTURE_INSTANTS ? r->n : POSTURE_INSTANTS;
    int payload[EVA_MAX_BODIES], haschild[EVA_MAX_BODIES];
    int s, b, j;
    double t[POSTURE_INSTANTS];    /* s, time of each instant */
    kin_pos p[POSTURE_INSTANTS];   /* positions at each instant */

    *ninst = nsel;
    body_roles(m, haschild, payload);
    for (s = 0; s < nsel; s++) {
        int k = instant(r, s, nsel);
        t[s] = r->t[k];
        kin_positions(m, r->q + (size_t)k * (size_t)r->nq, &p[s]);
    }

    fprintf(out, "# stick figures: x_m y_m t_s, one segment per pair of lines\n"
                 "$posture << EOD\n");
    for (s = 0; s < nsel; s++)
        for (b = 0; b < m->nbody; b++) {
            if (payload[b])
                continue; /* drawn below */
            for (j = b + 1; j < m->nbody; j++)
                if (m->body[j].parent == b)
                    put_segment(out, p[s].jp[b], p[s].jp[j], t[s]);
            if (!haschild[b])
                put_segment(out, p[s].jp[b], p[s].com[b], t[s]);
        }
    fprintf(out, "EOD\n# joint points (pins): x_m y_m t_s\n$joints << EOD\n");
    for (s = 0; s < nsel; s++)
        for (b = 0; b < m->nbody; b++)
            if (m->body[b].joint == EVA_JOINT_PIN)
                fprintf(out, "%.6f %.6f %.9g\n", p[s].jp[b][0], p[s].jp[b][1], t[s]);
    fprintf(out, "EOD\n# payload: thick segment from its attachment to its c.m.; "
                 "x_m y_m t_s\n$payload << EOD\n");
    for (s = 0; s < nsel; s++)
        for (b = 0; b < m->nbody; b++)
            if (payload[b])
                put_segment(out, p[s].jp[b], p[s].com[b], t[s]);
    if (m->payload_size[0] > 0)
        fprintf(out, "EOD\n# payload outline: %g m wide, %g m high about its c.m. ([payload] "
                     "size); x_m y_m t_s\n$box << EOD\n",
                m->payload_size[0], m->payload_size[1]);
    else
        fprintf(out, "EOD\n# payload outline: a 0.3 m square about its c.m.; x_m y_m t_s\n"
                     "$box << EOD\n");
    for (s = 0; s < nsel; s++)
        for (b = 0; b < m->nbody; b++) {
            double c = cos(p[s].theta[b]), sn = sin(p[s].theta[b]), hx = 0.15, hy = 0.15;
            int v;
            if (!payload[b])
                continue;
            if (m->payload_size[0] > 0) {
                hx = 0.5 * m->payload_size[0];
                hy = 0.5 * m->payload_size[1];
            }
            for (v = 0; v < 5; v++) {
                double x = hx * corner[v][0], y = hy * corner[v][1];
                fprintf(out, "%.6f %.6f %.9g\n", p[s].com[b][0] + c * x - sn * y,
                        p[s].com[b][1] + sn * x + c * y, t[s]);
            }
            fputc('\n', out);
        }
    gp_head_data(m, p, t, nsel, out);
    fprintf(out, "EOD\n# foot restraint: joint points on $ground, x_m y_m\n$ground << EOD\n");
    for (b = 0; b < m->nbody; b++)
        if (m->body[b].parent < 0)
            fprintf(out, "%.6f %.6f\n", m->body[b].itj[0], m->body[b].itj[1]);
    fprintf(out, "EOD\n\n");
}

/* shape = path: the whole planned path ($plan, every segment, also past a
 * failure) and its joins ($joins: x, y, segment number starting there),
 * laid out from the prescribed start pose. Returns 1 when written. */
static int gp_path_data(const eva_report_in *in, FILE *out)
{
    const eva_result *r = in->res;
    path_plan p;
    int i, k;
    if (!in->scn || r->n <= 0 || scn_path_layout(in->scn, r->target, &p) != 0)
        return 0;
    fprintf(out, "# the planned path, 100 points a segment, and the segment joins\n$plan << EOD\n");
    for (i = 0; i < p.n; i++)
        for (k = i ? 1 : 0; k <= 100; k++) {
            double x[3];
            path_eval(&p, p.t0[i] + (p.t0[i + 1] - p.t0[i]) * k / 100.0, x, NULL, NULL);
            fprintf(out, "%.9g %.9g\n", x[0], x[1]);
        }
    fprintf(out, "EOD\n$joins << EOD\n");
    for (i = 0; i <= p.n; i++)
        fprintf(out, "%.9g %.9g \"%s%d (%.4g s)\"\n", p.p0[i][0], p.p0[i][1],
                i < p.n ? "" : "end ", i < p.n ? i + 1 : p.n, p.t0[i]);
    fprintf(out, "EOD\n\n");
    return 1;
}

static void gp_posture_plot(const eva_report_in *in, FILE *out, int ninst, int path)
{
    const eva_result *r = in->res;
    int ex = 2 + 4 * njoints(in), ey = ex + 1;
    int tx = ex + 3, ty = ex + 4;
    char title[512];
    int haschild[EVA_MAX_BODIES], payload[EVA_MAX_BODIES];
    double hc[2], hr;
    double t0 = r->n > 0 ? r->t[0] : 0.0, t1 = r->n > 0 ? r->t[r->n - 1] : 1.0;
    if (!(t1 > t0))
        t1 = t0 + 1.0;
    fprintf(out, "    reset\n"
                 "    set encoding utf8\n"
                 "    set size ratio -1\n"
                 "    set grid lc rgb \"#e8e8e8\"\n"
                 "    set xlabel \"x (m, anterior)\"\n"
                 "    set ylabel \"y (m, superior)\"\n"
                 "    set cbrange [%.9g:%.9g]\n"
                 "    set cblabel \"t (s)\"\n"
                 "    set palette defined (0 \"#9ecae1\", 0.5 \"#3182bd\", 1 \"#08306b\")\n"
                 "    set key bottom right box opaque font \",11\"\n"
                 "    set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n",
            t0, t1);
    snprintf(title, sizeof title, "%s: posture at %d instants (colour = time) and hand path",
             scn_title(in), ninst);
    fprintf(out, "    set title ");
    gp_title_inputs(in, out, title);
    fprintf(out, " font \",15\"\n");
    if (r->n <= 0) {
        fprintf(out, "    set label 1 \"no samples\" at graph 0.5, graph 0.5 center\n"
                     "    set xrange [-1:1]\n    set yrange [-1:1]\n    unset colorbox\n"
                     "    plot $ground using 1:2 with points pt 5 ps 2 lc rgb \"#606060\" "
                     "title \"foot restraint\"\n");
        return;
    }
    fprintf(out, "    plot $posture using 1:2:3 with lines lw 4 lc palette title \"body segments\", "
                 "\\\n");
    if (body_roles(in->model, haschild, payload))
        fprintf(out, "         $payload using 1:2:3 with lines lw 8 lc palette title \"payload\", "
                     "\\\n"
                     "         $box using 1:2:3 with lines lw 2 lc palette notitle, \\\n");
    if (crew_head(in->model, hc, &hr) >= 0)
        fprintf(out, "         $head using 1:2:3 with lines lw 2 lc palette notitle, \\\n");
    if (path)
        fprintf(out, "         $plan using 1:2 with lines dt 3 lw 1.5 lc rgb \"#2ca02c\" "
                     "title \"planned path (every segment)\", \\\n"
                     "         $joins using 1:2:3 with labels point pt 6 ps 1.6 lc rgb "
                     "\"#2ca02c\" offset 1.2,0.8 font \",10\" title \"segment joins\", \\\n");
    fprintf(out, "         $joints using 1:2:3 with points pt 7 ps 1.1 lc palette notitle, \\\n"
                 "         $data using %d:%d with lines dt 2 lw 1.5 lc rgb \"#909090\" "
                 "title \"prescribed hand path\", \\\n"
                 "         $data using %d:%d with lines lw 2 lc rgb \"#d62728\" "
                 "title \"hand path (endpoint c.m.)\", \\\n"
                 "         $ground using 1:2 with points pt 5 ps 2 lc rgb \"#606060\" "
                 "title \"foot restraint\"\n",
            tx, ty, ex, ey);
}

void report_gnuplot(const eva_report_in *in, const char *target, FILE *out)
{
    const eva_result *r = in->res;
    int nq = njoints(in), k, ninst = 0, path = 0;
    int rows = nq > 0 ? nq : 1;
    int width = 1600, height = 80 + 240 * rows;
    if (height < 900)
        height = 900;

    gp_header(in, target, out, width, height);

    fprintf(out, "# every sample; the columns of the CSV export, then the prescribed path\n"
                 "# ");
    csv_header(in, out, ' ', 1);
    fprintf(out, "$data << EOD\n");
    for (k = 0; k < r->n; k++)
        csv_row(in, out, k, ' ', 1);
    fprintf(out, "EOD\n\n");
    if (in->model) {
        gp_posture_data(in, out, &ninst);
        path = gp_path_data(in, out);
    }

    gp_destinations(out);

    fprintf(out, "# figure 1: a row per joint, angle (left) and torque (right), each with its "
                 "limits\n"
                 "do for [dest in dests] {\n");
    gp_terminal(out, "", 0);
    gp_joint_panels(in, out, rows);
    fprintf(out, "    if (dest eq \"file\") { set output }\n}\n\n");

    if (in->model) {
        fprintf(out, "# figure 2: stick figures along the run, payload and hand path\n"
                     "do for [dest in dests] {\n");
        gp_terminal(out, "-posture", 1);
        gp_posture_plot(in, out, ninst, path);
        fprintf(out, "    if (dest eq \"file\") { set output }\n}\n");
    }
    fprintf(out, "\n# figure %d: one panel per joint, muscle torque (torque - suit) in %% of "
                 "strength\ndo for [dest in dests] {\n", in->model ? 3 : 2);
    gp_terminal(out, "-load", in->model ? 2 : 1);
    rload_gnuplot_panels(in, out, 1 + 4 * nq + 3 + 2 + 1, (nq + 1) / 2 > 0 ? (nq + 1) / 2 : 1,
                         nq > 1 ? 2 : 1);
    fprintf(out, "    if (dest eq \"file\") { set output }\n}\n");
}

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

/* compare.c — two runs side by side (see compare.h).
 *
 * Stages of cmp_open: load each side into its own session, apply the
 * overrides (--set to both, --vs to B), run both, then pair the joints by
 * name. The writers only read the two sessions' results; every per-run
 * figure (extremes, statuses, the JSON of each side) comes from the same
 * summary a single `evadyn run` reports, so a comparison can never disagree
 * with the two runs it compares.
 */
#define _POSIX_C_SOURCE 200809L
#include "compare.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gnuplot.h"
#include "html.h"
#include "report.h"
#include "summary.h"
#include "text.h"


/* ---------------------------------------------------------------------- */
/* Opening                                                                 */

/* "KEY=VALUE" applied to a session. */
static int apply_assign(eva_session *s, const char *assign, eva_diag *d)
{
    const char *eq = strchr(assign, '=');
    char key[256];
    if (!eq || eq == assign || (size_t)(eq - assign) >= sizeof key)
        return eva_diag_set(d, NULL, 0, 0, "'%s': expected KEY=VALUE", assign);
    memcpy(key, assign, (size_t)(eq - assign));
    key[eq - assign] = '\0';
    return ses_set(s, key, eq + 1, d);
}

/* Last path component, for labels. */
static const char *base_name(const char *p)
{
    const char *s = strrchr(p, '/');
    return s ? s + 1 : p;
}

static void make_label(char *buf, size_t n, const char *path, const char *const *vs, int nvs)
{
    size_t used;
    int i;
    snprintf(buf, n, "%s", base_name(path));
    for (i = 0; i < nvs; i++) {
        used = strlen(buf);
        snprintf(buf + used, n - used, "%s%s", i == 0 ? ", " : " ", vs[i]);
    }
}

/* Coordinate of joint `name` on a side, -1 when it has none. */
static int side_joint(const eva_session *s, const char *name)
{
    int j;
    for (j = 0; j < s->res.nq && j < s->res_task.nq; j++)
        if (strcmp(s->res_task.joint[j].name, name) == 0)
            return j;
    return -1;
}

static void pair_joints(eva_compare *c)
{
    int side, j;
    c->nj = 0;
    for (side = 0; side < 2; side++) {
        const eva_session *s = c->side[side];
        for (j = 0; j < s->res.nq && j < s->res_task.nq; j++) {
            const char *name = s->res_task.joint[j].name;
            int k, seen = 0;
            for (k = 0; k < c->nj; k++)
                if (strcmp(c->joint[k].name, name) == 0)
                    seen = 1;
            if (seen)
                continue;
            snprintf(c->joint[c->nj].name, EVA_NAME_MAX, "%s", name);
            c->joint[c->nj].q[0] = side_joint(c->side[0], name);
            c->joint[c->nj].q[1] = side_joint(c->side[1], name);
            c->nj++;
        }
    }
}

int cmp_open(eva_compare *c, const cmp_spec *sp, eva_diag *d)
{
    int side, i;
    memset(c, 0, sizeof *c);
    for (side = 0; side < 2; side++) {
        const char *path = side == 1 && sp->path_b ? sp->path_b : sp->path_a;
        eva_session *s = ses_new();
        if (!s) {
            cmp_close(c);
            return eva_diag_set(d, NULL, 0, 0, "out of memory");
        }
        c->side[side] = s;
        /* Stage 1: the scenario and its model. */
        if (ses_load(s, path, d) != 0) {
            cmp_close(c);
            return -1;
        }
        /* Stage 2: overrides — --set on both sides, --vs on B. */
        for (i = 0; i < sp->nset; i++)
            if (apply_assign(s, sp->sets[i], d) != 0) {
                cmp_close(c);
                return -1;
            }
        for (i = 0; side == 1 && i < sp->nvs; i++)
            if (apply_assign(s, sp->vs[i], d) != 0) {
                cmp_close(c);
                return -1;
            }
        make_label(c->label[side], sizeof c->label[side], path, side == 1 ? sp->vs : NULL,
                   side == 1 ? sp->nvs : 0);
        /* Stage 3: the run; a numerical failure is a result. */
        c->outcome[side] = ses_run(s, d);
        if (c->outcome[side] < 0) {
            cmp_close(c);
            return -1;
        }
    }
    pair_joints(c);
    return 0;
}

void cmp_close(eva_compare *c)
{
    ses_free(c->side[0]);
    ses_free(c->side[1]);
    c->side[0] = c->side[1] = NULL;
}

/* ---------------------------------------------------------------------- */
/* Table                                                                   */

/* The four compared quantities of a joint summary: angle min/max (deg),
 * torque min/max (N*m as reported). NaN when the side lacks the joint. */
static double quantity(const eva_compare *c, int side, int k, int which)
{
    int q = c->joint[k].q[side];
    const eva_joint_summary *js;
    if (q < 0)
        return NAN;
    js = &c->side[side]->sum.joint[q];
    switch (which) {
    case 0: return js->angle.min;
    case 1: return js->angle.max;
    case 2: return js->torque.min;
    default: return js->torque.max;
    }
}

static void num(char *buf, size_t n, double v, int sign)
{
    if (!isfinite(v)) {
        snprintf(buf, n, "-");
        return;
    }
    if (v == 0.0 || fabs(v) < 0.05)
        v = sign ? 0.0 : v;   /* a difference that rounds to zero prints as 0.0 */
    snprintf(buf, n, sign && v != 0.0 ? "%+.1f" : "%.1f", v);
    if (strlen(buf) > 7)
        snprintf(buf, n, "%.0e", v);
}

/* "  A B B-A" of one quantity, A and B in fields of width w. */
static void put_triple(FILE *out, double va, double vb, int w)
{
    char a[32], b[32], dd[32];
    num(a, sizeof a, va, 0);
    num(b, sizeof b, vb, 0);
    num(dd, sizeof dd, vb - va, 1);
    fprintf(out, "  %*s %*s %7s", w, a, w, b, dd);
}

static const char *side_status(const eva_compare *c, int side, int k)
{
    int q = c->joint[k].q[side];
    return q < 0 ? "-" : sum_joint_status(&c->side[side]->sum.joint[q]);
}

static void put_rule(FILE *out, int w)
{
    while (w-- > 0)
        fputc('-', out);
    fputc('\n', out);
}

/* Margin (which 0 angle, 1 torque) of joint k on a side; NaN when absent. */
static double margin(const eva_compare *c, int side, int k, int which)
{
    int q = c->joint[k].q[side];
    const eva_joint_summary *js;
    if (q < 0)
        return NAN;
    js = &c->side[side]->sum.joint[q];
    return which ? js->torque_margin : js->angle_margin;
}

/* The margins block: each limit's least distance inside (negative: past),
 * as in the single-run table, on both sides and B - A. */
static void cmp_margins(const eva_compare *c, int nw, FILE *out)
{
    int k, q;
    fprintf(out, "margins (least distance inside each limit; negative: past it):\n"
                 "%-*s  %-23s  %s\n%-*s",
            nw, "", "angle (deg)", "torque (N*m)", nw, "joint");
    for (q = 0; q < 2; q++)
        fprintf(out, "  %7s %7s %7s", "A", "B", "B-A");
    fputc('\n', out);
    for (k = 0; k < c->nj; k++) {
        fprintf(out, "%-*s", nw, c->joint[k].name);
        for (q = 0; q < 2; q++)
            put_triple(out, margin(c, 0, k, q), margin(c, 1, k, q), 7);
        fputc('\n', out);
    }
}

void cmp_table(const eva_compare *c, FILE *out)
{
    static const char *const head[4] = {"angle min (deg)", "angle max (deg)",
                                        "torque min (N*m)", "torque max (N*m)"};
    int k, g, side, nw = 5, width;
    for (k = 0; k < c->nj; k++)
        if ((int)strlen(c->joint[k].name) > nw)
            nw = (int)strlen(c->joint[k].name);
    width = nw + 4 * 23 + 2 * 13 + 1;

    /* Header: what each side is. */
    for (side = 0; side < 2; side++) {
        const eva_session *s = c->side[side];
        fprintf(out, "%-9s %c  %s: %s\n", side == 0 ? "compare" : "", 'A' + side, c->label[side],
                s->res_scn.name[0] ? s->res_scn.name : "(unnamed)");
    }
    fprintf(out, "status    A %s, B %s\n", sum_status(&c->side[0]->sum),
            sum_status(&c->side[1]->sum));
    fprintf(out, "units     angle deg, torque N*m%s; differences B - A\n\n",
            c->side[0]->res_task.bilateral ? " per side" : "");

    /* Column heads. */
    fprintf(out, "%-*s", nw, "");
    for (g = 0; g < 4; g++)
        fprintf(out, "  %-21s", head[g]);
    fprintf(out, "  status\n%-*s", nw, "joint");
    for (g = 0; g < 4; g++)
        fprintf(out, "  %6s %6s %7s", "A", "B", "B-A");
    fprintf(out, "  %-12s %s\n", "A", "B");
    put_rule(out, width);

    /* One row per joint. */
    for (k = 0; k < c->nj; k++) {
        fprintf(out, "%-*s", nw, c->joint[k].name);
        for (g = 0; g < 4; g++)
            put_triple(out, quantity(c, 0, k, g), quantity(c, 1, k, g), 6);
        fprintf(out, "  %-12s %s\n", side_status(c, 0, k), side_status(c, 1, k));
    }
    put_rule(out, width);
    cmp_margins(c, nw, out);

    /* Where a side stopped early. */
    for (side = 0; side < 2; side++) {
        const eva_result *r = &c->side[side]->res;
        char buf[400], lead[] = "A stopped";
        sim_fail_msg f = {SIM_FAIL_TEXT_TRAILING, lead, 6, r->fail_t, 0.0, NULL, r->fail_kind,
                          r->fail_reason};
        if (!r->failed)
            continue;
        lead[0] = (char)('A' + side);
        sim_fail_text(buf, sizeof buf, &f);
        fprintf(out, "%s\n", buf);
    }
}

/* ---------------------------------------------------------------------- */
/* JSON                                                                    */

static void json_num(FILE *out, double v)
{
    if (isfinite(v))
        fprintf(out, "%.17g", v);
    else
        fputs("null", out);
}

void cmp_json(const eva_compare *c, FILE *out)
{
    static const char *const key[4][2] = {
        {"angle", "min"}, {"angle", "max"}, {"torque", "min"}, {"torque", "max"}};
    int side, k, g;
    fputs("{\n", out);
    for (side = 0; side < 2; side++) {
        eva_report_in in = ses_report_in(c->side[side]);
        fprintf(out, "\"%c\": ", 'a' + side);
        report_json(&in, out);
        fputs(",\n", out);
    }
    fputs("\"differences\": {\"of\": \"b - a\", \"joints\": [", out);
    for (k = 0; k < c->nj; k++) {
        fprintf(out, "%s\n  {\"name\": ", k ? "," : "");
        report_json_string(out, c->joint[k].name);
        for (g = 0; g < 4; g++) {
            if (g % 2 == 0)
                fprintf(out, ", \"%s\": {", key[g][0]);
            fprintf(out, "\"%s\": ", key[g][1]);
            json_num(out, quantity(c, 1, k, g) - quantity(c, 0, k, g));
            fputs(g % 2 == 0 ? ", " : "}", out);
        }
        fputs(", \"margins\": {\"angle\": ", out);
        json_num(out, margin(c, 1, k, 0) - margin(c, 0, k, 0));
        fputs(", \"torque\": ", out);
        json_num(out, margin(c, 1, k, 1) - margin(c, 0, k, 1));
        fputs("}}", out);
    }
    fputs("\n]}\n}\n", out);
}

/* ---------------------------------------------------------------------- */
/* gnuplot overlays                                                        */

static void gp_side_data(const eva_compare *c, int side, FILE *out)
{
    const eva_result *r = &c->side[side]->res;
    int s, k;
    fprintf(out, "# side %c: t, then per joint of the comparison angle (deg) and torque\n"
                 "$%c << EOD\n", 'A' + side, 'a' + side);
    for (s = 0; s < r->n; s++) {
        fprintf(out, "%.9g", r->t[s]);
        for (k = 0; k < c->nj; k++) {
            int q = c->joint[k].q[side];
            if (q < 0) {
                fputs(" NaN NaN", out);
                continue;
            }
            fprintf(out, " %.9g %.9g", r->q[(size_t)s * (size_t)r->nq + (size_t)q] * TXT_RAD2DEG,
                    r->tau[(size_t)s * (size_t)r->nq + (size_t)q]);
        }
        fputc('\n', out);
    }
    fputs("EOD\n\n", out);
}

/* Range of angle (which 0) or torque (which 2) of joint k over both sides,
 * padded; at least one unit wide. */
static void joint_span(const eva_compare *c, int k, int which, double *lo, double *hi)
{
    int side;
    double a = HUGE_VAL, b = -HUGE_VAL, pad;
    for (side = 0; side < 2; side++) {
        double v0 = quantity(c, side, k, which), v1 = quantity(c, side, k, which + 1);
        if (isfinite(v0) && v0 < a)
            a = v0;
        if (isfinite(v1) && v1 > b)
            b = v1;
    }
    if (!(a <= b)) {
        a = -1.0;
        b = 1.0;
    }
    pad = 0.08 * (b - a);
    if (pad < 1.0)
        pad = 1.0;
    *lo = a - pad;
    *hi = b + pad + 0.1 * (b - a);   /* room for the key */
}

void cmp_gnuplot(const eva_compare *c, const char *target, FILE *out)
{
    static const char *const suffix[1] = {""};
    static const char *const what[1] = {"one panel per joint, both runs overlaid"};
    int cols = c->nj <= 3 ? 1 : 2, rows = c->nj > 0 ? (c->nj + cols - 1) / cols : 1, k;
    char title[600];
    double tend = 0.0;
    int side;
    for (side = 0; side < 2; side++) {
        const eva_result *r = &c->side[side]->res;
        if (r->duration > tend)
            tend = r->duration;
    }
    if (!(tend > 0.0))
        tend = 1.0;
    snprintf(title, sizeof title, "a comparison: A %s, B %s", c->label[0], c->label[1]);
    gp_preamble(out, target, title, "every sample of both runs", suffix, what, 1, 1600,
                60 + 310 * rows < 900 ? 900 : 60 + 310 * rows);
    gp_side_data(c, 0, out);
    gp_side_data(c, 1, out);
    gp_destinations(out);
    fputs("# figure 1: one panel per joint; A solid, B dashed\ndo for [dest in dests] {\n", out);
    gp_terminal(out, "", 0);
    fprintf(out, "    reset\n    set encoding utf8\n"
                 "    set grid xtics ytics lc rgb \"#e0e0e0\"\n    set xrange [0:%.9g]\n"
                 "    set ytics nomirror tc rgb \"#1f5fa8\"\n"
                 "    set y2tics nomirror tc rgb \"#c8461e\"\n"
                 "    set ylabel \"angle (deg)\" tc rgb \"#1f5fa8\"\n"
                 "    set y2label \"torque (N·m)\" tc rgb \"#c8461e\"\n"
                 "    set key top left horizontal font \",9\"\n"
                 "    set multiplot layout %d,%d rowsfirst title ",
            tend, rows, cols);
    snprintf(title, sizeof title, "A: %s   B: %s (dashed)", c->label[0], c->label[1]);
    gp_str(out, title);
    fputs(" font \",13\"\n", out);
    for (k = 0; k < c->nj; k++) {
        int ca = 2 + 2 * k, ct = 3 + 2 * k;
        double lo, hi;
        fputs("    set title ", out);
        gp_str(out, c->joint[k].name);
        /* Both sides on one angle scale; a joint held still gets a band of
         * a degree either side instead of gnuplot's empty-range warning. */
        joint_span(c, k, 0, &lo, &hi);
        fprintf(out, "\n    set yrange [%.9g:%.9g]\n", lo, hi);
        if (k >= c->nj - cols)
            fputs("    set xlabel \"t (s)\"\n", out);
        fputs("    plot ", out);
        fprintf(out, "$a using 1:%d axes x1y1 with lines lw 2 lc rgb \"#1f5fa8\" title \"angle A\", "
                     "\\\n         $b using 1:%d axes x1y1 with lines lw 2 dt 2 lc rgb \"#0b2d5e\" "
                     "title \"angle B\", \\\n"
                     "         $a using 1:%d axes x1y2 with lines lw 2 lc rgb \"#c8461e\" "
                     "title \"torque A\", \\\n"
                     "         $b using 1:%d axes x1y2 with lines lw 2 dt 2 lc rgb \"#7a1f06\" "
                     "title \"torque B\"\n",
                ca, ca, ct, ct);
    }
    fputs("    unset multiplot\n    if (dest eq \"file\") { set output }\n}\n", out);
}

/* ---------------------------------------------------------------------- */
/* HTML                                                                    */

static void write_overlay(const void *user, const char *target, FILE *out)
{
    cmp_gnuplot((const eva_compare *)user, target, out);
}

static char *capture_table(const eva_compare *c, int side)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    if (!fp)
        return NULL;
    if (side < 0) {
        cmp_table(c, fp);
    } else {
        eva_report_in in = ses_report_in(c->side[side]);
        report_table(&in, fp);
    }
    if (fclose(fp) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

int cmp_html(const eva_compare *c, FILE *out, eva_diag *d)
{
    static const char *const suffix[1] = {""};
    static const char *const caption[1] = {
        "Figure 1. Each joint's angle (left axis) and torque (right axis), A solid, B dashed."};
    char title[450];
    int part;
    snprintf(title, sizeof title, "evadyn comparison: %s vs %s", c->label[0], c->label[1]);
    html_page_begin(out, title);
    fputs("<h1>", out);
    html_text(out, title);
    fputs("</h1>\n", out);
    for (part = -1; part < 2; part++) {
        char *t = capture_table(c, part);
        if (!t)
            return eva_diag_set(d, NULL, 0, 0, "out of memory writing the report");
        fputs(part < 0 ? "<h2>Side by side</h2>\n" : "<h2>", out);
        if (part >= 0) {
            fprintf(out, "%c: ", 'A' + part);
            html_text(out, c->label[part]);
            fputs("</h2>\n", out);
        }
        html_pre(out, "table", t);
        free(t);
    }
    fputs("<h2>Figures</h2>\n", out);
    if (html_gnuplot_figures(out, write_overlay, c, suffix, caption, 1, d) != 0)
        return -1;
    html_page_end(out);
    return 0;
}

/* report_gnuplot.c — a self-contained gnuplot script: angle and torque
 * panels per joint with their limits, and a posture figure of stick figures
 * at a few instants.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "crew.h"
#include "gnuplot.h"
#include "inputs.h"
#include "kinematics.h"
#include "text.h"

#include "report_impl.h"
#include "report_load.h"

/* Number of instants drawn as stick figures in the posture figure. */
#define POSTURE_INSTANTS 8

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
    inputs_short(in->model, in->inputs ? in->inputs->endpoint : NULL, sub, sizeof sub);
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
    snprintf(title, sizeof title, "the run of scenario \"%s\"", rpt_title(in));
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
    double lim[2];
    int col = torque ? 5 + 4 * i : 2 + 4 * i;
    int has = torque ? torque_lim_side(in, i, lim) : angle_lim_deg(in, i, lim);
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
    double tend = rpt_end_time(r);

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
        inputs_short(in->model, in->inputs ? in->inputs->endpoint : NULL, sub, sizeof sub);
        fprintf(out, "    set label 106 ");
        gp_str(out, sub);
        fprintf(out, " at screen 0.5, screen 0.012 center font \",10\"\n");
    }
    fprintf(out, "    set multiplot layout %d,2 rowsfirst margins 0.06, 0.98, 0.045, 0.93 "
                 "spacing 0.07, %.3f title ",
            rows, rows > 3 ? 0.045 : 0.08);
    snprintf(title, sizeof title, "%s: joint angles (left) and torques%s (right), status %s",
             rpt_title(in), per_side(in) ? " per side" : "", sum_status(in->sum));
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

/* Joins closer than this (m) are drawn as one point with one label: a
 * hold starts where the segment before it ends, and a path that comes back
 * ends where it started; two labels there print over each other. */
#define JOIN_SAME_M 1e-3

static int join_same(const path_plan *p, int i, int j)
{
    return hypot(p->p0[i][0] - p->p0[j][0], p->p0[i][1] - p->p0[j][1]) < JOIN_SAME_M;
}

/* Join i is the first of the joins at its point. */
static int join_first(const path_plan *p, int i)
{
    int j;
    for (j = 0; j < i; j++)
        if (join_same(p, i, j))
            return 0;
    return 1;
}

/* One $joins row: the point of join i, and every join there in one label,
 * "2 (20 s), end (25 s)" (join n is the end of the path). */
static void join_label(const path_plan *p, int i, FILE *out)
{
    const char *sep = "";
    int j;
    fprintf(out, "%.9g %.9g \"", p->p0[i][0], p->p0[i][1]);
    for (j = i; j <= p->n; j++)
        if (join_same(p, i, j)) {
            if (j < p->n)
                fprintf(out, "%s%d (%.4g s)", sep, j + 1, p->t0[j]);
            else
                fprintf(out, "%send (%.4g s)", sep, p->t0[j]);
            sep = ", ";
        }
    fprintf(out, "\"\n");
}

/* shape = path: the whole planned path ($plan, every segment, also past a
 * failure) and its joins ($joins: x, y, segment number starting there),
 * laid out from the prescribed start pose. Returns 1 when written. */
static int gp_path_data(const eva_report_in *in, FILE *out)
{
    const eva_result *r = in->res;
    path_plan p;
    int i, k;
    if (!in->task || !in->task->is_path || in->task->nseg < 1 || r->n <= 0 ||
        path_init(&p, in->task->seg, in->task->nseg, r->target) != 0)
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
        if (join_first(&p, i))
            join_label(&p, i, out);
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
             rpt_title(in), ninst);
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
    rpt_csv_header(in, out, ' ', 1);
    fprintf(out, "$data << EOD\n");
    for (k = 0; k < r->n; k++)
        rpt_csv_row(in, out, k, ' ', 1);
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

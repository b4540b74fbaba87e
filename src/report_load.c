/* report_load.c — the suit, strength and load parts of the outputs (see
 * report_load.h). Load measures are per side like the torques, and the
 * endurance index is labelled an estimate wherever it appears. */
#include "report_load.h"

#include <math.h>
#include <string.h>

#include "effort.h"
#include "gnuplot.h"
#include "muscle.h"
#include "report_impl.h"
#include "suit.h"

#define ENDURANCE_NOTE                                                                  \
    "endurance index D = integral dt / ET(f) is an estimate (Frey-Law & Avin 2010, "    \
    "Ergonomics 53:109; fitted mostly above 25 % of strength, wide prediction "         \
    "intervals)"

static const char *suit_model_word(eva_suit_model m)
{
    switch (m) {
    case EVA_SUIT_NONE: return "none";
    case EVA_SUIT_EMU: return "emu";
    case EVA_SUIT_CUSTOM: return "custom";
    }
    return "?";
}

static int nj(const eva_report_in *in)
{
    int n = in->res->nq;
    return n > EVA_MAX_BODIES ? EVA_MAX_BODIES : n < 0 ? 0 : n;
}

/* "table", "anderson2007" or NULL (no strength data for the joint). */
static const char *strength_word(const eva_report_in *in, int i)
{
    const eva_task_joint *c = jtask(in, i);
    if (!c)
        return NULL;
    if (c->strength == EVA_STRENGTH_ANDERSON2007)
        return "anderson2007";
    return c->has_torque_limits ? "table" : NULL;
}

static int any_anderson(const eva_report_in *in)
{
    int i;
    for (i = 0; i < nj(in); i++) {
        const eva_task_joint *c = jtask(in, i);
        if (c && c->strength == EVA_STRENGTH_ANDERSON2007)
            return 1;
    }
    return 0;
}

void rload_suit_line(const eva_report_in *in, char *buf, size_t n)
{
    const eva_task *s = in->task;
    if (!s || s->suit_model == EVA_SUIT_NONE) {
        snprintf(buf, n, "suit none (muscle torque = torque)");
        return;
    }
    snprintf(buf, n, "suit %s at %g kPa%s%s", suit_model_word(s->suit_model), s->suit_pressure,
             musc_uncalibrated(s) ? " - UNCALIBRATED: " : "",
             musc_uncalibrated(s) ? SUIT_UNCALIBRATED_NOTE : "");
}

/* A table cell: "-" for no value, one decimal while it fits in 8. */
static void cell(char *buf, size_t n, double v)
{
    if (!isfinite(v)) {
        snprintf(buf, n, "-");
        return;
    }
    snprintf(buf, n, "%.1f", v == 0.0 ? 0.0 : v);
    if (strlen(buf) > 8)
        snprintf(buf, n, "%.2e", v);
}

/* Text in lines of at most 118 columns, each indented by two spaces. */
static void put_wrapped(FILE *out, const char *text)
{
    const int w = 116;
    while (*text) {
        int n = (int)strlen(text), cut = n;
        if (n > w) {
            for (cut = w; cut > 0 && text[cut] != ' '; cut--)
                ;
            if (cut == 0)
                cut = w;
        }
        fprintf(out, "  %.*s\n", cut, text);
        text += cut;
        while (*text == ' ')
            text++;
    }
}

void rload_table(const eva_report_in *in, FILE *out)
{
    int i, nw = 5, flagged = 0;
    char line[512];
    double m, h;
    strength_sex sex;
    if (!in->sum)
        return;
    for (i = 0; i < nj(in); i++) {
        int l = (int)strlen(report_joint_name(in, i));
        if (l > nw)
            nw = l;
    }
    rload_suit_line(in, line, sizeof line);
    fprintf(out, "\nload (muscle torque = torque - suit, checked against strength; N*m, J, s%s)\n",
            per_side(in) ? ", per side" : "");
    put_wrapped(out, line);
    if (in->task && any_anderson(in)) {
        musc_crew(in->model, &m, &h, &sex);
        fprintf(out, "  strength anderson2007: Anderson, Madigan & Nussbaum 2007 at each sample's "
                     "angle and rate, %g kg, %g m, %s\n",
                m, h, sex == STRENGTH_FEMALE ? "female" : "male");
    }
    fprintf(out, "  %-*s %8s %8s %8s %8s %8s %8s %8s %8s %8s %6s %8s\n", nw, "joint", "suit min",
            "suit max", "musc min", "musc max", "work +", "work -", "impulse", "rms", "peak %",
            ">50% s", "D (est)");
    for (i = 0; i < nj(in); i++) {
        const eva_joint_summary *js = &in->sum->joint[i];
        const effort_joint *ld = &js->load;
        double v[9] = {js->suit.min, js->suit.max, js->muscle.min, js->muscle.max,
                       ld->work_pos, ld->work_neg, ld->impulse, ld->rms, ld->peak_pct};
        char c[9][32], a[32], d[32];
        int g;
        for (g = 0; g < 9; g++)
            cell(c[g], sizeof c[g], v[g]);
        cell(a, sizeof a, ld->above_half_s);
        if (isfinite(ld->endurance))
            snprintf(d, sizeof d, "%.3g%s", ld->endurance, ld->endurance_flag ? " !" : "");
        else
            snprintf(d, sizeof d, "-");
        flagged += ld->endurance_flag;
        fprintf(out, "  %-*s %8s %8s %8s %8s %8s %8s %8s %8s %8s %6s %8s\n", nw,
                report_joint_name(in, i), c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8],
                a, d);
    }
    fprintf(out, "  peak %% and >50%% s: of strength (torque_limits or anderson2007; "
                 "\"-\": no strength data)\n");
    put_wrapped(out, ENDURANCE_NOTE);
    if (flagged)
        fprintf(out, "  ! D >= 1: %d joint%s would reach the typical endurance time holding "
                     "this load\n",
                flagged, flagged == 1 ? "" : "s");
}

void rload_csv_header(const eva_report_in *in, FILE *out, char sep)
{
    int i;
    for (i = 0; i < nj(in); i++) {
        const char *n = report_joint_name(in, i);
        report_csv_name(out, sep, n, "suit_Nm");
        report_csv_name(out, sep, n, "muscle_Nm");
        report_csv_name(out, sep, n, "strength_pct");
    }
}

void rload_csv_row(const eva_report_in *in, FILE *out, int k, char sep)
{
    const eva_result *r = in->res;
    int i;
    for (i = 0; i < nj(in); i++) {
        size_t ix = (size_t)k * (size_t)r->nq + (size_t)i;
        double su = r->suit ? r->suit[ix] : 0.0;
        double mu = r->muscle ? r->muscle[ix] : r->tau[ix];
        double pct = r->muscle && r->strength_lo ? musc_strength_pct(r, k, i) : NAN;
        fprintf(out, "%c%.9g%c%.9g%c", sep, su == 0.0 ? 0.0 : su, sep, mu == 0.0 ? 0.0 : mu,
                sep);
        if (!isnan(pct))
            fprintf(out, "%.9g", pct);
        else if (sep == ' ')
            fputs("NaN", out); /* gnuplot's datablock: a field must hold something */
    }
}

void rload_json(const eva_report_in *in, FILE *out)
{
    const eva_task *s = in->task;
    int i;
    char line[512];
    if (!in->sum)
        return;
    fputs("  \"load\": {\"per_side\": ", out);
    fputs(s && s->bilateral ? "true" : "false", out);
    fputs(", \"suit\": {\"model\": ", out);
    report_json_string(out, suit_model_word(s ? s->suit_model : EVA_SUIT_NONE));
    report_json_put(out, ", \"pressure_kpa\": ",
                    s && s->suit_model != EVA_SUIT_NONE ? s->suit_pressure : NAN);
    fprintf(out, ", \"uncalibrated\": %s, \"note\": ", s && musc_uncalibrated(s) ? "true" : "false");
    rload_suit_line(in, line, sizeof line);
    report_json_string(out, line);
    fputs("},\n   \"endurance_note\": ", out);
    report_json_string(out, ENDURANCE_NOTE);
    fputs(",\n   \"joints\": [", out);
    for (i = 0; i < nj(in); i++) {
        const eva_joint_summary *js = &in->sum->joint[i];
        const effort_joint *ld = &js->load;
        const char *sw = strength_word(in, i);
        const eva_task_joint *tj = jtask(in, i);
        suit_joint sj;
        fputs(i ? ",\n    {" : "\n    {", out);
        fputs("\"name\": ", out);
        report_json_string(out, report_joint_name(in, i));
        fputs(", \"strength\": ", out);
        if (sw)
            report_json_string(out, sw);
        else
            fputs("null", out);
        fputs(", \"suit_values\": ", out);
        if (!tj || !tj->has_suit) {
            fputs("null", out);
        } else {
            musc_suit_side(s, i, &sj); /* per side, like the torques */
            report_json_put(out, "{\"stiffness_Nm_per_rad\": ", sj.stiffness);
            report_json_put(out, ", \"neutral_deg\": ", sj.neutral * TXT_RAD2DEG);
            report_json_put(out, ", \"hysteresis_Nm\": ", sj.hysteresis);
            fprintf(out, ", \"uncalibrated\": %s}",
                    tj->suit_uncalibrated ? "true" : "false");
        }
        fputs(",\n     ", out);
        report_json_range(out, "suit", &js->suit);
        fputs(", ", out);
        report_json_range(out, "muscle", &js->muscle);
        report_json_put(out, ",\n     \"work_positive_J\": ", ld->work_pos);
        report_json_put(out, ", \"work_negative_J\": ", ld->work_neg);
        report_json_put(out, ", \"impulse_Nms\": ", ld->impulse);
        report_json_put(out, ", \"rms_Nm\": ", ld->rms);
        report_json_put(out, ",\n     \"peak_strength_pct\": ", ld->peak_pct);
        report_json_put(out, ", \"above_half_strength_s\": ", ld->above_half_s);
        report_json_put(out, ", \"endurance_index_estimate\": ", ld->endurance);
        fprintf(out, ", \"endurance_flag\": %s}", ld->endurance_flag ? "true" : "false");
    }
    fputs(nj(in) ? "\n   ]},\n" : "]},\n", out);
}

void rload_gnuplot_panels(const eva_report_in *in, FILE *out, int col0, int rows, int cols)
{
    const eva_result *r = in->res;
    int i;
    double tend = rpt_end_time(r);
    fprintf(out, "    reset\n"
                 "    set encoding utf8\n"
                 "    set grid xtics ytics lc rgb \"#e0e0e0\" lw 1 dt 1\n"
                 "    set xrange [0:%.9g]\n"
                 "    set ylabel \"muscle torque (%% of strength)\"\n"
                 "    set yrange [0:100<*]\n"
                 "    unset key\n",
            tend);
    fprintf(out, "    set multiplot layout %d,%d rowsfirst margins 0.055, 0.945, 0.065, 0.89 "
                 "spacing 0.1, %.3f title ",
            rows, cols, rows > 3 ? 0.07 : 0.1);
    {
        char title[1024], line[512];
        rload_suit_line(in, line, sizeof line);
        snprintf(title, sizeof title, "%s: muscle torque in %% of strength (%s)",
                 rpt_title(in), line);
        gp_str(out, title);
    }
    fprintf(out, " font \",12\"\n");
    for (i = 0; i < nj(in); i++) {
        const char *sw = strength_word(in, i);
        int col = col0 + 3 * i + 2;
        char title[128];
        snprintf(title, sizeof title, "%s%s", report_joint_name(in, i),
                 sw ? (strcmp(sw, "table") == 0 ? " (strength: torque_limits)"
                                                : " (strength: Anderson 2007)")
                    : " (no strength data)");
        fprintf(out, "    set title ");
        gp_str(out, title);
        fprintf(out, " font \",11\"\n");
        if (i == nj(in) - cols)
            fprintf(out, "    set xlabel \"t (s)\" offset 0, 0.5\n");
        if (sw && r->n > 0)
            fprintf(out, "    plot $data using 1:%d with lines lw 2 lc rgb \"#6a3d9a\", "
                         "50 with lines dt 2 lc rgb \"#808080\", "
                         "100 with lines dt 2 lw 1.5 lc rgb \"#b00000\"\n",
                    col);
        else
            fprintf(out, "    set label 1 \"no strength data\" at graph 0.5, graph 0.5 center\n"
                         "    set yrange [0:100]\n    plot -1 notitle\n"
                         "    unset label 1\n    set yrange [0:100<*]\n");
    }
    fprintf(out, "    unset multiplot\n");
}

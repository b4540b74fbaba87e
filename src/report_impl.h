/* report_impl.h — helpers the report writers share (private to report*.c).
 *
 * static inline: each writer compiles its own copy of the few it uses.
 */
#ifndef EVA_REPORT_IMPL_H
#define EVA_REPORT_IMPL_H

#include <math.h>
#include <string.h>

#include "report.h"
#include "evadyn.h"
#include "text.h"

/* Coordinate i of the task, NULL without one. */
static inline const eva_task_joint *jtask(const eva_report_in *in, int i)
{
    if (in->task && i >= 0 && i < in->task->nq)
        return &in->task->joint[i];
    return NULL;
}

/* Joint i's name: the scenario's section name, else the body's name. */
static inline const char *jname(const eva_report_in *in, int i)
{
    const eva_task_joint *j = jtask(in, i);
    if (j && j->name[0])
        return j->name;
    if (in->model && i < in->model->nq)
        return in->model->body[in->model->q_body[i]].name;
    return "?";
}

static inline const char *mode_word(eva_mode m)
{
    switch (m) {
    case EVA_MODE_FIXED: return "fixed";
    case EVA_MODE_COMPLIANT: return "compliant";
    case EVA_MODE_DRIVEN: return "driven";
    }
    return "?";
}

static inline const char *jmode(const eva_report_in *in, int i)
{
    const eva_task_joint *j = jtask(in, i);
    return mode_word(j ? j->mode : EVA_MODE_FIXED);
}

static inline int has_alim(const eva_report_in *in, int i)
{
    const eva_task_joint *j = jtask(in, i);
    return j && j->has_angle_limits;
}

static inline int has_tlim(const eva_report_in *in, int i)
{
    const eva_task_joint *j = jtask(in, i);
    return j && j->has_torque_limits;
}

/* Joint i's limits as reported: angles in degrees, torques per side
 * (converted here, at the print edge). 0 when the joint has none. */
static inline int angle_lim_deg(const eva_report_in *in, int i, double lim[2])
{
    return task_angle_limits_deg(jtask(in, i), lim);
}

static inline int torque_lim_side(const eva_report_in *in, int i, double lim[2])
{
    return task_torque_limits_side(in->task, jtask(in, i), lim);
}

static inline const char *rpt_title(const eva_report_in *in)
{
    if (in->inputs && in->inputs->name[0])
        return in->inputs->name;
    return "evadyn run";
}

static inline int per_side(const eva_report_in *in)
{
    return in->task && in->task->bilateral;
}

/* Joints reported: the result's, bounded by what the summary holds. */
static inline int njoints(const eva_report_in *in)
{
    int nq = in->res->nq;
    if (nq > EVA_MAX_BODIES)
        nq = EVA_MAX_BODIES;
    return nq < 0 ? 0 : nq;
}

/* Sample k of joint i; -0 printed as 0. */
static inline double sample(const double *a, const eva_result *r, int k, int i)
{
    double v = a[(size_t)k * (size_t)r->nq + (size_t)i];
    return v == 0.0 ? 0.0 : v;
}

static inline int count_exceeded(const eva_report_in *in)
{
    int i, c = 0;
    for (i = 0; i < njoints(in); i++)
        if (in->sum->joint[i].angle_exceeded || in->sum->joint[i].torque_exceeded)
            c++;
    return c;
}

/* The CSV header line and sample k's row (report_csv.c); the gnuplot script
 * embeds the same columns as its datablock. with_target adds the target
 * point's columns. */
void rpt_csv_header(const eva_report_in *in, FILE *out, char sep, int with_target);
void rpt_csv_row(const eva_report_in *in, FILE *out, int k, char sep, int with_target);

/* The figures' time axis: to the planned duration, or the last sample if
 * later; 1 s when there is neither. */
static inline double rpt_end_time(const eva_result *r)
{
    double tend = r->duration;
    if (r->n > 0 && r->t[r->n - 1] > tend)
        tend = r->t[r->n - 1];
    return tend > 0.0 ? tend : 1.0;
}

#endif

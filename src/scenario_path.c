/* scenario_path.c — the [segment.N] sections of `shape = path` (SPEC §9):
 * their conversion to the path module's SI segments and the checks that
 * need a whole segment (the key table checks each value). */
#include "scenario.h"

#include <math.h>
#include <stdio.h>

#include "path.h"

#define DEG (M_PI / 180.0)

_Static_assert(EVA_MAX_SEGMENTS == PATH_MAX_SEGMENTS, "one segment limit");

static void to_si(const eva_segment_cfg *c, path_segment *p)
{
    p->kind = (path_kind)c->kind;
    p->profile = (path_profile)c->profile;
    p->to[0] = c->has_to ? c->to[0] : 0.0;
    p->to[1] = c->has_to ? c->to[1] : 0.0;
    p->turn = c->turn * DEG;
    p->radius = c->radius;
    p->center_angle = c->center_angle * DEG;
    p->sweep = c->sweep * DEG;
    p->duration = c->duration;
    p->ramp = c->ramp;
}

int scn_path_segments(const eva_scenario *s, path_segment *out)
{
    int i;
    for (i = 0; i < s->nseg; i++)
        to_si(&s->seg[i], &out[i]);
    return s->nseg;
}

int scn_path_layout(const eva_scenario *s, const double start[3], path_plan *p)
{
    path_segment seg[PATH_MAX_SEGMENTS];
    if (s->traj.shape != EVA_SHAPE_PATH || s->nseg < 1)
        return -1;
    scn_path_segments(s, seg);
    return path_init(p, seg, s->nseg, start) == 0 ? 0 : -1;
}

int scn_path_check(const eva_scenario *s, eva_diag *d)
{
    int i;
    if (s->traj.shape != EVA_SHAPE_PATH)
        return 0;
    if (s->nseg < 1)
        return eva_diag_set(d, s->path, 0, 0,
                            "trajectory.shape = path needs at least one [segment.1] section "
                            "(kind, duration, ...)");
    for (i = 0; i < s->nseg; i++) {
        path_segment p;
        const char *why;
        to_si(&s->seg[i], &p);
        why = path_segment_invalid(&p);
        if (why)
            return eva_diag_set(d, s->path, s->seg[i].line, s->seg[i].line ? 1 : 0,
                                "segment.%d (%s): %s", i + 1, path_kind_name(p.kind), why);
    }
    return 0;
}

int scn_path_warning(const eva_scenario *s, char *buf, size_t n)
{
    static const double zero[3] = {0, 0, 0};
    path_plan p;
    double v[3], worst = 0.0, wang = 0.0;
    int i, first = 0, count = 0;
    if (n)
        buf[0] = '\0';
    if (scn_path_layout(s, zero, &p) != 0)
        return 0;
    /* the start: a run begins at rest */
    path_eval(&p, 0.0, NULL, v, NULL);
    if (hypot(v[0], v[1]) > 0.0 || v[2] != 0.0) {
        first = 1;
        count = 1;
        worst = hypot(v[0], v[1]);
        wang = fabs(v[2]);
    }
    for (i = 1; i < p.n; i++) {
        double dang, dv = path_join_jump(&p, i, &dang);
        if (dv > 1e-12 || dang > 1e-12) {
            if (!count)
                first = i + 1;
            count++;
            worst = fmax(worst, dv);
            wang = fmax(wang, dang);
        }
    }
    if (!count)
        return 0;
    snprintf(buf, n,
             "the endpoint velocity jumps at %d segment start%s (first: segment %d; up to "
             "%.3g m/s, %.3g deg/s): constant profiles start at full speed, so the torques "
             "there are impulses the samples do not show; minjerk or smooth join at rest",
             count, count > 1 ? "s" : "", first, worst, wang * 180.0 / M_PI);
    return 1;
}

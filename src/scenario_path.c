/* scenario_path.c — the [segment.N] sections of `shape = path` (SPEC §9):
 * their conversion to the path module's SI segments and the checks that
 * need a whole segment (the key table checks each value). */
#include "scenario.h"

#include <math.h>

#include "path.h"

#define DEG (M_PI / 180.0)

_Static_assert(EVA_MAX_SEGMENTS == PATH_MAX_SEGMENTS, "one segment limit");

static void to_si(const eva_segment_cfg *c, path_segment *p)
{
    p->kind = (path_kind)c->kind;
    p->profile = (path_profile)c->profile;
    p->to[0] = c->to[0];
    p->to[1] = c->to[1];
    p->turn = c->turn * DEG;
    p->radius = c->radius;
    p->center_angle = c->center_angle * DEG;
    p->sweep = c->sweep * DEG;
    p->duration = c->duration;
    p->ramp = c->ramp;
}

int scn_path_segments(const eva_scenario *s, void *out)
{
    path_segment *p = out;
    int i;
    for (i = 0; i < s->nseg; i++)
        to_si(&s->seg[i], &p[i]);
    return s->nseg;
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

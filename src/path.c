/* path.c — segment paths: layout, profiles, analytic pose derivatives. */
#include "path.h"

#include <math.h>
#include <string.h>

static const char *const kind_names[] = {"line", "rotate", "hold", "arc"};
static const char *const profile_names[] = {"minjerk", "constant", "smooth"};

const char *path_kind_name(path_kind k)
{
    return (unsigned)k < 4 ? kind_names[k] : "?";
}

const char *path_profile_name(path_profile pr)
{
    return (unsigned)pr < 3 ? profile_names[pr] : "?";
}

int path_kind_parse(const char *s)
{
    int i;
    for (i = 0; i < 4; i++)
        if (strcmp(s, kind_names[i]) == 0)
            return i;
    return -1;
}

int path_profile_parse(const char *s)
{
    int i;
    for (i = 0; i < 3; i++)
        if (strcmp(s, profile_names[i]) == 0)
            return i;
    return -1;
}

const char *path_segment_invalid(const path_segment *sg)
{
    if (!isfinite(sg->to[0]) || !isfinite(sg->to[1]) || !isfinite(sg->turn) ||
        !isfinite(sg->radius) || !isfinite(sg->center_angle) || !isfinite(sg->sweep) ||
        !isfinite(sg->duration) || !isfinite(sg->ramp))
        return "values must be finite numbers";
    if ((unsigned)sg->kind > PATH_ARC)
        return "kind must be line, rotate, hold or arc";
    if ((unsigned)sg->profile > PATH_SMOOTH)
        return "profile must be minjerk, constant or smooth";
    if (!(sg->duration > 0.0))
        return "duration must be positive (s)";
    if (sg->kind == PATH_ARC && !(sg->radius > 0.0))
        return "an arc needs a positive radius (m)";
    if (sg->kind == PATH_HOLD && (sg->to[0] != 0.0 || sg->to[1] != 0.0 || sg->turn != 0.0))
        return "a hold keeps the endpoint still: no `to` or `turn`";
    if (sg->kind == PATH_ROTATE && (sg->to[0] != 0.0 || sg->to[1] != 0.0))
        return "a rotate turns in place: no `to` (a line moves and turns)";
    if (sg->profile == PATH_SMOOTH && !(sg->ramp > 0.0 && sg->ramp <= 0.5 * sg->duration))
        return "a smooth profile needs 0 < ramp <= duration/2 (s)";
    return NULL;
}

static void seg_geometry(const path_segment *sg, const double a[3], const double c[2],
                         double s, double sd, double sdd, double p[3], double v[3],
                         double acc[3]);

int path_init(path_plan *p, const path_segment *seg, int n, const double start[3])
{
    int i;
    if (n < 1 || n > PATH_MAX_SEGMENTS)
        return -1;
    memset(p, 0, sizeof *p);
    p->n = n;
    p->t0[0] = 0.0;
    memcpy(p->p0[0], start, sizeof p->p0[0]);
    for (i = 0; i < n; i++) {
        const path_segment *sg = &seg[i];
        if (path_segment_invalid(sg))
            return i + 1;
        p->seg[i] = *sg;
        if (sg->kind == PATH_ARC) {
            p->center[i][0] = p->p0[i][0] + sg->radius * cos(sg->center_angle);
            p->center[i][1] = p->p0[i][1] + sg->radius * sin(sg->center_angle);
        }
        seg_geometry(sg, p->p0[i], p->center[i], 1.0, 0.0, 0.0, p->p0[i + 1], NULL, NULL);
        p->t0[i + 1] = p->t0[i] + sg->duration;
    }
    return 0;
}

double path_duration(const path_plan *p)
{
    return p->t0[p->n];
}

int path_segment_at(const path_plan *p, double t)
{
    int i = 0;
    while (i + 1 < p->n && t >= p->t0[i + 1])
        i++;
    return i;
}

void path_profile_eval(path_profile pr, double ramp_u, double u, double s[3])
{
    if (u < 0.0)
        u = 0.0;
    if (u > 1.0)
        u = 1.0;
    switch (pr) {
    case PATH_MINJERK: {
        double u2 = u * u, u3 = u2 * u;
        s[0] = u3 * (10.0 - 15.0 * u + 6.0 * u2);
        s[1] = 30.0 * u2 * (1.0 - 2.0 * u + u2);
        s[2] = 60.0 * u * (1.0 - 3.0 * u + 2.0 * u2);
        break;
    }
    case PATH_SMOOTH: {
        /* Peak rate vm = 1/(1 - r): each ramp covers vm*r/2, the middle
         * vm*(1 - 2r), together 1. The fall mirrors the rise. */
        double r = ramp_u, vm = 1.0 / (1.0 - r), mirror = u > 0.5 ? -1.0 : 1.0;
        double w = u > 0.5 ? 1.0 - u : u;
        if (w < r) {
            double x = w / r;
            s[0] = vm * r * (x * x * x - 0.5 * x * x * x * x);
            s[1] = vm * (3.0 * x * x - 2.0 * x * x * x);
            s[2] = vm * (6.0 * x - 6.0 * x * x) / r;
        } else {
            s[0] = vm * (w - 0.5 * r);
            s[1] = vm;
            s[2] = 0.0;
        }
        if (mirror < 0.0) {
            s[0] = 1.0 - s[0];
            s[2] = -s[2];
        }
        break;
    }
    case PATH_CONSTANT:
    default:
        s[0] = u;
        s[1] = 1.0;
        s[2] = 0.0;
        break;
    }
}

/* Pose, rate and acceleration of segment sg (start pose a, arc centre c)
 * at profile value s with time derivatives sd (1/s) and sdd (1/s^2). */
static void seg_geometry(const path_segment *sg, const double a[3], const double c[2],
                         double s, double sd, double sdd, double p[3], double v[3],
                         double acc[3])
{
    double x = a[0], y = a[1], vx = 0.0, vy = 0.0, ax = 0.0, ay = 0.0;
    double turn = sg->kind == PATH_HOLD ? 0.0 : sg->turn;
    switch (sg->kind) {
    case PATH_LINE:
        x += s * sg->to[0];
        y += s * sg->to[1];
        vx = sd * sg->to[0];
        vy = sd * sg->to[1];
        ax = sdd * sg->to[0];
        ay = sdd * sg->to[1];
        break;
    case PATH_ARC: {
        /* theta = theta0 + s*sweep, theta0 = pi + center_angle: the start
         * is on the circle opposite the centre direction. */
        double r = sg->radius, th = M_PI + sg->center_angle + s * sg->sweep;
        double thd = sd * sg->sweep, thdd = sdd * sg->sweep, ct = cos(th), st = sin(th);
        x = c[0] + r * ct;
        y = c[1] + r * st;
        vx = -r * st * thd;
        vy = r * ct * thd;
        ax = -r * st * thdd - r * ct * thd * thd;
        ay = r * ct * thdd - r * st * thd * thd;
        break;
    }
    case PATH_ROTATE:
    case PATH_HOLD:
    default:
        break;
    }
    if (p) {
        p[0] = x;
        p[1] = y;
        p[2] = a[2] + s * turn;
    }
    if (v) {
        v[0] = vx;
        v[1] = vy;
        v[2] = sd * turn;
    }
    if (acc) {
        acc[0] = ax;
        acc[1] = ay;
        acc[2] = sdd * turn;
    }
}

/* Segment i at local time tl (s from its start). */
static void seg_eval(const path_plan *p, int i, double tl, double pos[3], double vel[3],
                     double acc[3])
{
    const path_segment *sg = &p->seg[i];
    double T = sg->duration, s[3];
    path_profile_eval(sg->profile, sg->ramp / T, tl / T, s);
    seg_geometry(sg, p->p0[i], p->center[i], s[0], s[1] / T, s[2] / (T * T), pos, vel, acc);
}

void path_eval(const path_plan *p, double t, double pos[3], double vel[3], double acc[3])
{
    int i = path_segment_at(p, t);
    seg_eval(p, i, t - p->t0[i], pos, vel, acc);
}

double path_join_jump(const path_plan *p, int i, double *dang)
{
    double vb[3], va[3];
    if (i < 1 || i >= p->n) {
        if (dang)
            *dang = 0.0;
        return 0.0;
    }
    seg_eval(p, i - 1, p->seg[i - 1].duration, NULL, vb, NULL);
    seg_eval(p, i, 0.0, NULL, va, NULL);
    if (dang)
        *dang = fabs(va[2] - vb[2]);
    return hypot(va[0] - vb[0], va[1] - vb[1]);
}

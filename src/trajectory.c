/* trajectory.c — circle path with an optional smooth speed ramp. */
#include "trajectory.h"

#include <math.h>

int traj_init(traj_circle *tr, const traj_circle_cfg *cfg, const double start[3])
{
    double ca = cfg->center_angle;
    double total = 2.0 * M_PI * cfg->revolutions; /* rad of path angle */
    tr->radius = cfg->radius;
    tr->center[0] = start[0] + cfg->radius * cos(ca);
    tr->center[1] = start[1] + cfg->radius * sin(ca);
    tr->theta0 = M_PI + ca;
    tr->sign = cfg->sign;
    tr->omega = 2.0 * M_PI / cfg->period;
    tr->ramp = cfg->ramp;
    tr->angle = start[2];
    /* The ramp covers omega*ramp/2 of path angle; the rest runs at omega. */
    if (tr->omega * tr->ramp / 2.0 > total)
        return -1;
    tr->duration = tr->ramp + (total - tr->omega * tr->ramp / 2.0) / tr->omega;
    return 0;
}

/* Path angle phi and its first two derivatives at t. */
static void path_angle(const traj_circle *tr, double t, double *phi, double *phid,
                       double *phidd)
{
    double w = tr->omega, R = tr->ramp;
    if (R > 0.0 && t < R) {
        double u = t / R;
        *phi = w * R * (u * u * u - 0.5 * u * u * u * u);
        *phid = w * (3.0 * u * u - 2.0 * u * u * u);
        *phidd = w * (6.0 * u - 6.0 * u * u) / R;
    } else {
        *phi = w * (t - 0.5 * R);
        *phid = w;
        *phidd = 0.0;
    }
}

void traj_eval(const traj_circle *tr, double t, double p[3], double v[3], double a[3])
{
    double phi, phid, phidd, th, c, s, thd, thdd, r = tr->radius;
    path_angle(tr, t, &phi, &phid, &phidd);
    th = tr->theta0 + tr->sign * phi;
    thd = tr->sign * phid;
    thdd = tr->sign * phidd;
    c = cos(th);
    s = sin(th);
    if (p) {
        p[0] = tr->center[0] + r * c;
        p[1] = tr->center[1] + r * s;
        p[2] = tr->angle;
    }
    if (v) {
        v[0] = -r * s * thd;
        v[1] = r * c * thd;
        v[2] = 0.0;
    }
    if (a) {
        a[0] = -r * s * thdd - r * c * thd * thd;
        a[1] = r * c * thdd - r * s * thd * thd;
        a[2] = 0.0;
    }
}

void traj_motion_eval(const traj_motion *tm, double t, double p[3], double v[3], double a[3])
{
    if (tm->is_path)
        path_eval(&tm->path, t, p, v, a);
    else
        traj_eval(&tm->circle, t, p, v, a);
}

double traj_motion_duration(const traj_motion *tm)
{
    return tm->is_path ? path_duration(&tm->path) : tm->circle.duration;
}

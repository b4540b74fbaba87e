/* reach.c — the annulus a chain of driven joints spans, and a path against it. */
#include "reach.h"

#include <math.h>

#include "kinematics.h"

void reach_setup(reach_arm *arm, const eva_model *m, int endpoint, const int *d, int nd,
                 const double *q)
{
    kin_pos kp;
    double sum = 0.0, lmax = 0.0, dx, dy, c, s;
    int k, first = m->q_body[d[0]], last = m->q_body[d[nd - 1]];
    kin_positions(m, q, &kp);
    for (k = 0; k + 1 < nd; k++) {
        const double *a = kp.jp[m->q_body[d[k]]], *b = kp.jp[m->q_body[d[k + 1]]];
        double l = hypot(b[0] - a[0], b[1] - a[1]);
        sum += l;
        lmax = fmax(lmax, l);
    }
    arm->base[0] = kp.jp[first][0];
    arm->base[1] = kp.jp[first][1];
    arm->rmax = sum;
    arm->rmin = fmax(0.0, 2.0 * lmax - sum);
    /* the last pivot in the endpoint's frame */
    dx = kp.jp[last][0] - kp.com[endpoint][0];
    dy = kp.jp[last][1] - kp.com[endpoint][1];
    c = cos(kp.theta[endpoint]);
    s = sin(kp.theta[endpoint]);
    arm->offset[0] = c * dx + s * dy;
    arm->offset[1] = -s * dx + c * dy;
}

double reach_outside(const reach_arm *arm, const double pose[3])
{
    double c = cos(pose[2]), s = sin(pose[2]);
    double px = pose[0] + c * arm->offset[0] - s * arm->offset[1];
    double py = pose[1] + s * arm->offset[0] + c * arm->offset[1];
    double r = hypot(px - arm->base[0], py - arm->base[1]);
    return fmax(r - arm->rmax, arm->rmin - r);
}

static double outside_at(const reach_arm *arm, const path_plan *p, double t)
{
    double x[3];
    path_eval(p, t, x, NULL, NULL);
    return reach_outside(arm, x);
}

int reach_check_path(const reach_arm *arm, const path_plan *p, int per_segment,
                     reach_result *res)
{
    int i, k;
    if (per_segment < 2)
        per_segment = 2;
    res->segment = -1;
    res->t = res->worst = res->t_worst = 0.0;
    for (i = 0; i < p->n; i++) {
        double t0 = p->t0[i], T = p->t0[i + 1] - t0, prev = t0;
        for (k = 0; k <= per_segment; k++) {
            double t = t0 + T * k / per_segment, e = outside_at(arm, p, t);
            if (e > 0.0 && res->segment < 0) {
                /* bisect the first crossing between the last inside sample and t */
                double lo = prev, hi = t;
                while (k > 0 && hi - lo > 1e-6) {
                    double mid = 0.5 * (lo + hi);
                    if (outside_at(arm, p, mid) > 0.0)
                        hi = mid;
                    else
                        lo = mid;
                }
                res->segment = i;
                res->t = hi;
            }
            if (res->segment == i && e > res->worst) {
                res->worst = e;
                res->t_worst = t;
            }
            prev = t;
        }
        if (res->segment >= 0)
            return res->segment;
    }
    return -1;
}

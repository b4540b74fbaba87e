/* path.h — endpoint paths as EVA training states them (pure maths, SPEC §9).
 *
 * A path is a list of segments run one after the other, each starting at
 * the pose (x, y, angle) where the previous one ended:
 *   line    moves the endpoint c.m. by `to` and turns it by `turn`;
 *   rotate  turns it by `turn` in place (about the endpoint c.m.);
 *   hold    keeps it still;
 *   arc     moves it along a circle of `radius` whose centre lies `radius`
 *           from the segment's start in direction center_angle, by `sweep`
 *           (positive ccw), turning it by `turn` on the way.
 * Along each segment the geometry is run through a profile s(u) of the
 * normalised time u = (t - t_start)/duration, s(0) = 0, s(1) = 1:
 *   minjerk   s = 10u^3 - 15u^4 + 6u^5, the minimum-jerk profile of a
 *             rest-to-rest move (Flash & Hogan 1985, J Neurosci 5:1688):
 *             zero velocity and acceleration at both ends, peak speed
 *             1.875/duration at u = 1/2;
 *   constant  s = u, constant speed (its joins jump in velocity);
 *   smooth    the speed rises from rest as 3x^2 - 2x^3 over `ramp` seconds
 *             (x the fraction of the ramp done), holds, and falls the same
 *             way over the last `ramp` seconds.
 * Position, velocity and acceleration are analytic at every instant. The
 * module knows nothing of scenarios or models.
 */
#ifndef EVA_PATH_H
#define EVA_PATH_H

#define PATH_MAX_SEGMENTS 32 /* segments in one path */

typedef enum {
    PATH_LINE = 0,   /* straight move, optional turn */
    PATH_ROTATE = 1, /* turn in place */
    PATH_HOLD = 2,   /* stay still */
    PATH_ARC = 3     /* circular arc */
} path_kind;

typedef enum {
    PATH_MINJERK = 0,  /* Flash & Hogan 1985 minimum jerk, rest to rest (default) */
    PATH_CONSTANT = 1, /* constant speed */
    PATH_SMOOTH = 2    /* cubic speed ramps of `ramp` s at each end, constant between */
} path_profile;

/* One segment as stated (SI units, angles in rad). */
typedef struct {
    path_kind kind;        /* line | rotate | hold | arc */
    path_profile profile;  /* minjerk | constant | smooth */
    double to[2];          /* m, displacement of the endpoint c.m. (line) */
    double turn;           /* rad, change of the endpoint's orientation (line, rotate, arc) */
    double radius;         /* m, arc radius (arc) */
    double center_angle;   /* rad, direction segment start -> arc centre, 0 = +x (arc) */
    double sweep;          /* rad along the arc, positive ccw (arc) */
    double duration;       /* s, > 0 */
    double ramp;           /* s, each ramp of a smooth profile, 0 < ramp <= duration/2 */
} path_segment;

/* A path ready to evaluate: the segments and where and when each starts. */
typedef struct {
    int n;                                 /* segments, 1..PATH_MAX_SEGMENTS */
    path_segment seg[PATH_MAX_SEGMENTS];   /* as stated */
    double t0[PATH_MAX_SEGMENTS + 1];      /* s, start time of segment i; t0[n] = end */
    double p0[PATH_MAX_SEGMENTS + 1][3];   /* start pose of segment i (m, m, rad); p0[n] = end */
    double center[PATH_MAX_SEGMENTS][2];   /* m, arc centre (arc segments) */
} path_plan;

/* Why one segment cannot be run, or NULL when it can: non-finite values,
 * duration <= 0, an arc of zero radius, a smooth ramp outside
 * (0, duration/2], a hold with a turn or displacement. */
const char *path_segment_invalid(const path_segment *sg);

/* Lay out n segments from the start pose (x m, y m, angle rad). Returns 0,
 * or the 1-based number of the first segment path_segment_invalid()
 * refuses (n outside 1..PATH_MAX_SEGMENTS returns -1). */
int path_init(path_plan *p, const path_segment *seg, int n, const double start[3]);

/* Planned end time, s. */
double path_duration(const path_plan *p);

/* Segment running at time t (0-based): the last one whose start is <= t
 * (a join belongs to the segment it starts); t outside [0, end] clamps. */
int path_segment_at(const path_plan *p, double t);

/* Pose, its rate and its acceleration at time t (s): x, y (m, m/s, m/s^2)
 * and angle (rad, rad/s, rad/s^2). Any output pointer may be NULL. */
void path_eval(const path_plan *p, double t, double pos[3], double vel[3], double acc[3]);

/* Profile value s, ds/du and d2s/du2 at u in [0, 1]; `ramp_u` is the smooth
 * profile's ramp as a fraction of the duration (ignored otherwise). */
void path_profile_eval(path_profile pr, double ramp_u, double u, double s[3]);

/* Jump in the endpoint velocity at the start of segment i (1 <= i < n):
 * |v after - v before| of the c.m. (m/s) and of the angle (rad/s) in
 * *dang (may be NULL). Zero for minjerk and smooth joins. */
double path_join_jump(const path_plan *p, int i, double *dang);

/* Text names ("line", "minjerk", ...), and the reverse (-1 if unknown). */
const char *path_kind_name(path_kind k);
const char *path_profile_name(path_profile pr);
int path_kind_parse(const char *s);
int path_profile_parse(const char *s);

#endif

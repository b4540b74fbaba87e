/* scenario.c — .eva scenario files (SPEC §3): parse, --set, get, resolve
 * against a model, and save (clean, or keeping the comments and layout of
 * the file it was loaded from).
 *
 * Rules a user sees (the man page documents them):
 *   - `[section]` headers, `key = value` lines, `#` starts a comment anywhere
 *     (so text values cannot hold `#`); blank lines ignored; a UTF-8 BOM and
 *     CR-LF line ends are accepted. Section names, keys and joint NAMEs are
 *     case-sensitive; the words of enumerated values (ccw, fixed, yes, ...)
 *     are not.
 *   - Each section at most once, each key at most once per section.
 *   - Required in a file: model.file, trajectory.radius, trajectory.period,
 *     joint.NAME.body, and stiffness and damping of a compliant joint.
 *   - A joint created by --set (joint.NAME.key for a new NAME) starts with
 *     body = NAME, start 0, mode fixed, stiffness and damping 0, rest = start,
 *     no limits.
 *   - `rest =` (empty) means rest = start; `angle_limits =` / `torque_limits =`
 *     (empty) mean no data.
 *   - Numbers are decimal (strtod syntax without hex, inf or nan), finite;
 *     parsed and printed in the C locale whatever the front end's locale.
 */
#include "scenario.h"

#include <assert.h>
#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"

/* ------------------------------------------------------------------ */
/* Sections and keys                                                   */

typedef enum {
    SEC_SCENARIO, SEC_MODEL, SEC_TRAJECTORY, SEC_OUTPUT, SEC_SOLVER, SEC_JOINT, NSEC
} sec_id;

#define NTOPSEC SEC_JOINT

static const char *const sec_names[NSEC] = {
    "scenario", "model", "trajectory", "output", "solver", "joint"
};

/* Comment written after the section header by the clean format. */
static const char *const sec_comments[NSEC] = {
    NULL, NULL, "path of the endpoint body's c.m.", NULL, "compliant runs only", NULL
};

typedef enum {
    K_NAME, K_FILE, K_ENDPOINT, K_BILATERAL,
    K_SHAPE, K_RADIUS, K_PERIOD, K_REVOLUTIONS, K_DIRECTION, K_CENTER_ANGLE, K_RAMP,
    K_STEP, K_RTOL, K_ATOL,
    K_BODY, K_START, K_MODE, K_STIFFNESS, K_DAMPING, K_REST, K_ANGLE_LIMITS,
    K_TORQUE_LIMITS,
    NKEY
} key_id;

#define EXPECT_BODY "a body name (1 to 31 characters without spaces, '#', '=', '[' or ']')"

typedef struct {
    sec_id sec;             /* section the key belongs to */
    const char *key;        /* key inside the section */
    const char *expect;     /* what a value must be, for diagnostics */
    const char *comment;    /* units / meaning, written by the clean format */
} key_def;

static const key_def keydefs[NKEY] = {
    {SEC_SCENARIO, "name", "text of at most 127 characters without '#' or control characters",
     NULL},
    {SEC_MODEL, "file", "a file path (1 to 1023 characters without '#' or control characters)",
     "SD/FAST system description, relative to this file"},
    {SEC_MODEL, "endpoint", EXPECT_BODY, "body whose c.m. pose follows the trajectory"},
    {SEC_MODEL, "bilateral", "yes or no", "yes: report torques and limits per side"},
    {SEC_TRAJECTORY, "shape", "circle (the only shape so far)", "the only shape so far"},
    {SEC_TRAJECTORY, "radius", "a length in metres >= 0", "m"},
    {SEC_TRAJECTORY, "period", "a time in seconds > 0", "s per revolution"},
    {SEC_TRAJECTORY, "revolutions", "a number of revolutions > 0", "number of revolutions (> 0)"},
    {SEC_TRAJECTORY, "direction", "ccw or cw", "ccw | cw, seen from +z"},
    {SEC_TRAJECTORY, "center_angle", "an angle in degrees from -360 to 360",
     "deg, direction start -> centre, 0 = +x (anterior)"},
    {SEC_TRAJECTORY, "ramp", "a time in seconds >= 0",
     "s to reach full path speed (0: start at full speed)"},
    {SEC_OUTPUT, "step", "a time in seconds > 0", "s between samples"},
    {SEC_SOLVER, "rtol", "a relative tolerance > 0 and < 1", "relative tolerance"},
    {SEC_SOLVER, "atol", "an absolute tolerance > 0", "absolute tolerance"},
    {SEC_JOINT, "body", EXPECT_BODY, "the pin joint of this body"},
    {SEC_JOINT, "start", "an angle in degrees from -360 to 360", "deg at t = 0"},
    {SEC_JOINT, "mode", "fixed, compliant or driven", "fixed | compliant | driven"},
    {SEC_JOINT, "stiffness", "a stiffness in N*m/rad >= 0", "N*m/rad (per side if bilateral)"},
    {SEC_JOINT, "damping", "a damping in N*m*s/rad >= 0", "N*m*s/rad (per side if bilateral)"},
    {SEC_JOINT, "rest", "an angle in degrees from -360 to 360, or nothing (rest = start)",
     "deg, spring rest angle; empty = start"},
    {SEC_JOINT, "angle_limits",
     "two angles in degrees 'min max' with min <= max, each from -360 to 360, "
     "or nothing for no data",
     "deg min max, space-suit mobility; empty = no data"},
    {SEC_JOINT, "torque_limits",
     "two torques in N*m 'min max' with min <= max, or nothing for no data",
     "N*m min max (per side if bilateral); empty = no data"},
};

const char *const scn_key_list[] = {
    "scenario.name",
    "model.file",
    "model.endpoint",
    "model.bilateral",
    "trajectory.shape",
    "trajectory.radius",
    "trajectory.period",
    "trajectory.revolutions",
    "trajectory.direction",
    "trajectory.center_angle",
    "trajectory.ramp",
    "output.step",
    "solver.rtol",
    "solver.atol",
    "joint.NAME.body",
    "joint.NAME.start",
    "joint.NAME.mode",
    "joint.NAME.stiffness",
    "joint.NAME.damping",
    "joint.NAME.rest",
    "joint.NAME.angle_limits",
    "joint.NAME.torque_limits",
    NULL
};

static int find_key(sec_id sec, const char *name, size_t len)
{
    int k;
    for (k = 0; k < NKEY; k++)
        if (keydefs[k].sec == sec && strlen(keydefs[k].key) == len &&
            memcmp(keydefs[k].key, name, len) == 0)
            return k;
    return -1;
}

/* "a, b, c" of the keys of a section, for "unknown key" messages. */
static void key_names(sec_id sec, char *buf, size_t n)
{
    size_t used = 0;
    int k;
    buf[0] = '\0';
    for (k = 0; k < NKEY; k++) {
        int w;
        if (keydefs[k].sec != sec)
            continue;
        w = snprintf(buf + used, n - used, "%s%s", used ? ", " : "", keydefs[k].key);
        if (w < 0 || (size_t)w >= n - used)
            return;
        used += (size_t)w;
    }
}

/* ------------------------------------------------------------------ */
/* Small helpers                                                       */

static int is_space(int c)
{
    return c == ' ' || c == '\t';
}

static int is_ctrl(unsigned char c)
{
    return c < 0x20 || c == 0x7f;
}

static int ascii_lower(int c)
{
    return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c;
}

static int word_eq(const char *a, const char *b)
{
    while (*a && *b && ascii_lower((unsigned char)*a) == ascii_lower((unsigned char)*b)) {
        a++;
        b++;
    }
    return *a == '\0' && *b == '\0';
}

/* Up to 60 bytes of s for a message, control bytes shown as '?'. */
static const char *echo(const char *s, size_t len, char *buf, size_t n)
{
    size_t i, m = len > 60 ? 60 : len;
    if (m > n - 4)
        m = n - 4;
    for (i = 0; i < m; i++)
        buf[i] = is_ctrl((unsigned char)s[i]) ? '?' : s[i];
    if (m < len) {
        memcpy(buf + i, "...", 3);
        i += 3;
    }
    buf[i] = '\0';
    return buf;
}

/* A joint NAME or body name: 1 to EVA_NAME_MAX-1 bytes, none of them blank,
 * control, '#', '=', '[' or ']'. */
static int valid_name(const char *s, size_t len)
{
    size_t i;
    if (len == 0 || len >= EVA_NAME_MAX)
        return 0;
    for (i = 0; i < len; i++) {
        unsigned char c = (unsigned char)s[i];
        if (is_ctrl(c) || c == ' ' || c == '#' || c == '=' || c == '[' || c == ']')
            return 0;
    }
    return 1;
}

/* strtod and printf in the "C" locale, whatever setlocale() the front end
 * did (a ',' decimal point would break files). */
typedef struct {
    locale_t old; /* locale to restore */
    int on;       /* 1 when switched */
} cloc_guard;

static locale_t c_locale(void)
{
    static locale_t loc = (locale_t)0;
    if (loc == (locale_t)0)
        loc = newlocale(LC_ALL_MASK, "C", (locale_t)0);
    return loc;
}

static void cloc_enter(cloc_guard *g)
{
    locale_t c = c_locale();
    g->on = c != (locale_t)0;
    if (g->on)
        g->old = uselocale(c);
}

static void cloc_leave(cloc_guard *g)
{
    if (g->on)
        uselocale(g->old);
}

enum { NUM_OK, NUM_JUNK, NUM_NONFINITE, NUM_HUGE };

/* Parse exactly str[0..len) as a finite decimal number. */
static int parse_double(const char *str, size_t len, double *out)
{
    char *end;
    double v;
    size_t i;
    int plain = 1, e;
    cloc_guard g;
    if (len == 0)
        return NUM_JUNK;
    for (i = 0; i < len; i++)
        if (!strchr("0123456789+-.eE", str[i]) || str[i] == '\0')
            plain = 0;
    if (is_space((unsigned char)str[0]))
        return NUM_JUNK;
    cloc_enter(&g);
    errno = 0;
    v = strtod(str, &end);
    e = errno;
    cloc_leave(&g);
    if (end != str + len)
        return NUM_JUNK;
    if (e == ERANGE && fabs(v) > 1.0)
        return NUM_HUGE;
    if (!isfinite(v))
        return NUM_NONFINITE;
    if (!plain)
        return NUM_JUNK; /* hexadecimal and the like */
    *out = v;
    return NUM_OK;
}

/* Shortest of %.15g, %.16g, %.17g that reads back as the same double, with
 * a tidy exponent ("1e-08" -> "1e-8"). */
static void fmt_double(double v, char *buf, size_t n)
{
    char tmp[64], out[64];
    int p;
    size_t i, o = 0;
    cloc_guard g;
    cloc_enter(&g);
    for (p = 15; p <= 17; p++) {
        double r;
        snprintf(tmp, sizeof tmp, "%.*g", p, v);
        r = strtod(tmp, NULL);
        if (memcmp(&r, &v, sizeof v) == 0)
            break;
    }
    cloc_leave(&g);
    for (i = 0; tmp[i] && o < sizeof out - 1; i++) {
        out[o++] = tmp[i];
        if (tmp[i] == 'e') {
            i++;
            if (tmp[i] == '-')
                out[o++] = '-';
            else if (tmp[i] != '+')
                i--;
            while (tmp[i + 1] == '0' && tmp[i + 2] >= '0' && tmp[i + 2] <= '9')
                i++;
        }
    }
    out[o] = '\0';
    snprintf(buf, n, "%s", out);
}

/* ------------------------------------------------------------------ */
/* Growable output buffer                                              */

typedef struct {
    char *p;      /* text, NUL-terminated when not oom */
    size_t len;   /* bytes used */
    size_t cap;   /* bytes allocated */
    int oom;      /* 1 after an allocation failure */
} sbuf;

static void sb_add(sbuf *b, const char *s, size_t n)
{
    if (b->oom)
        return;
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 1024;
        char *np;
        while (cap < b->len + n + 1)
            cap *= 2;
        np = realloc(b->p, cap);
        if (!np) {
            b->oom = 1;
            return;
        }
        b->p = np;
        b->cap = cap;
    }
    memcpy(b->p + b->len, s, n);
    b->len += n;
    b->p[b->len] = '\0';
}

static void sb_str(sbuf *b, const char *s)
{
    sb_add(b, s, strlen(s));
}

static void sb_spaces(sbuf *b, size_t n)
{
    while (n--)
        sb_add(b, " ", 1);
}

/* ------------------------------------------------------------------ */
/* Values: defaults, get, set                                          */

void scn_defaults(eva_scenario *s)
{
    memset(s, 0, sizeof *s);
    snprintf(s->endpoint, sizeof s->endpoint, "hand");
    s->bilateral = 0;
    s->traj.shape = EVA_SHAPE_CIRCLE;
    s->traj.radius = 0.15;
    s->traj.period = 10.0;
    s->traj.revolutions = 1.0;
    s->traj.direction = EVA_DIR_CCW;
    s->traj.center_angle = 0.0;
    s->traj.ramp = 0.0;
    s->step = 0.01;
    s->rtol = 1e-8;
    s->atol = 1e-10;
    s->njoint = 0;
}

static void joint_defaults(eva_joint_cfg *j, const char *name, size_t len)
{
    memset(j, 0, sizeof *j);
    snprintf(j->name, sizeof j->name, "%.*s", (int)len, name);
    snprintf(j->body, sizeof j->body, "%.*s", (int)len, name);
    j->q = -1;
    j->mode = EVA_MODE_FIXED;
}

const char *scn_mode_name(eva_mode m)
{
    switch (m) {
    case EVA_MODE_FIXED: return "fixed";
    case EVA_MODE_COMPLIANT: return "compliant";
    case EVA_MODE_DRIVEN: return "driven";
    }
    return "?";
}

const char *scn_direction_name(eva_direction d)
{
    switch (d) {
    case EVA_DIR_CCW: return "ccw";
    case EVA_DIR_CW: return "cw";
    }
    return "?";
}

static const char *shape_name(eva_shape sh)
{
    return sh == EVA_SHAPE_CIRCLE ? "circle" : "?";
}

int scn_find_joint(const eva_scenario *s, const char *name)
{
    int i;
    for (i = 0; i < s->njoint; i++)
        if (strcmp(s->joint[i].name, name) == 0)
            return i;
    return -1;
}

static void fmt_pair(int has, const double v[2], char *buf, size_t n)
{
    char a[40], b[40];
    if (!has) {
        snprintf(buf, n, "%s", "");
        return;
    }
    fmt_double(v[0], a, sizeof a);
    fmt_double(v[1], b, sizeof b);
    snprintf(buf, n, "%s %s", a, b);
}

/* The file form of key k (j: the joint for joint keys). */
static void get_value(const eva_scenario *s, const eva_joint_cfg *j, key_id k, char *buf,
                      size_t n)
{
    switch (k) {
    case K_NAME: snprintf(buf, n, "%s", s->name); break;
    case K_FILE: snprintf(buf, n, "%s", s->model_file); break;
    case K_ENDPOINT: snprintf(buf, n, "%s", s->endpoint); break;
    case K_BILATERAL: snprintf(buf, n, "%s", s->bilateral ? "yes" : "no"); break;
    case K_SHAPE: snprintf(buf, n, "%s", shape_name(s->traj.shape)); break;
    case K_RADIUS: fmt_double(s->traj.radius, buf, n); break;
    case K_PERIOD: fmt_double(s->traj.period, buf, n); break;
    case K_REVOLUTIONS: fmt_double(s->traj.revolutions, buf, n); break;
    case K_DIRECTION: snprintf(buf, n, "%s", scn_direction_name(s->traj.direction)); break;
    case K_CENTER_ANGLE: fmt_double(s->traj.center_angle, buf, n); break;
    case K_RAMP: fmt_double(s->traj.ramp, buf, n); break;
    case K_STEP: fmt_double(s->step, buf, n); break;
    case K_RTOL: fmt_double(s->rtol, buf, n); break;
    case K_ATOL: fmt_double(s->atol, buf, n); break;
    case K_BODY: snprintf(buf, n, "%s", j->body); break;
    case K_START: fmt_double(j->start, buf, n); break;
    case K_MODE: snprintf(buf, n, "%s", scn_mode_name(j->mode)); break;
    case K_STIFFNESS: fmt_double(j->stiffness, buf, n); break;
    case K_DAMPING: fmt_double(j->damping, buf, n); break;
    case K_REST:
        if (j->has_rest)
            fmt_double(j->rest, buf, n);
        else
            snprintf(buf, n, "%s", "");
        break;
    case K_ANGLE_LIMITS: fmt_pair(j->has_angle_limits, j->angle_limits, buf, n); break;
    case K_TORQUE_LIMITS: fmt_pair(j->has_torque_limits, j->torque_limits, buf, n); break;
    case NKEY: buf[0] = '\0'; break;
    }
}

enum { R_ANY, R_GE0, R_GT0, R_ANGLE, R_TOL };

static int in_range(double v, int r)
{
    switch (r) {
    case R_GE0: return v >= 0.0;
    case R_GT0: return v > 0.0;
    case R_ANGLE: return v >= -360.0 && v <= 360.0;
    case R_TOL: return v > 0.0 && v < 1.0;
    default: return 1;
    }
}

/* "expected X, got 'v' (why)" into err. */
static void expected(char *err, size_t errn, const char *expect, const char *v, const char *why)
{
    char e[80];
    if (*v)
        snprintf(err, errn, "expected %s, got '%s'%s", expect, echo(v, strlen(v), e, sizeof e),
                 why);
    else
        snprintf(err, errn, "expected %s, got nothing", expect);
}

static const char *num_why(int r)
{
    switch (r) {
    case NUM_JUNK: return " (not a number)";
    case NUM_NONFINITE: return " (not a finite number)";
    case NUM_HUGE: return " (too large for a double)";
    default: return " (out of range)";
    }
}

static int want_num(const char *v, int range, const char *expect, double *out, char *err,
                    size_t errn)
{
    double x = 0.0;
    int r = parse_double(v, strlen(v), &x);
    if (r == NUM_OK && in_range(x, range)) {
        *out = x;
        return 0;
    }
    expected(err, errn, expect, v, num_why(r));
    return -1;
}

/* "min max" or nothing. *errpos: offset in v of the trouble. */
static int want_pair(const char *v, int range, const char *expect, int *has, double out[2],
                     char *err, size_t errn, size_t *errpos)
{
    size_t off[3], len[3], i = 0;
    int ntok = 0, t;
    double x[2];
    while (v[i]) {
        while (is_space((unsigned char)v[i]))
            i++;
        if (!v[i])
            break;
        if (ntok == 3)
            break;
        off[ntok] = i;
        while (v[i] && !is_space((unsigned char)v[i]))
            i++;
        len[ntok] = i - off[ntok];
        ntok++;
    }
    if (ntok == 0) {
        *has = 0;
        return 0;
    }
    if (ntok != 2) {
        expected(err, errn, expect, v, ntok == 1 ? " (one number)" : " (more than two numbers)");
        return -1;
    }
    for (t = 0; t < 2; t++) {
        int r = parse_double(v + off[t], len[t], &x[t]);
        if (r != NUM_OK || !in_range(x[t], range)) {
            expected(err, errn, expect, v, num_why(r));
            *errpos = off[t];
            return -1;
        }
    }
    if (x[0] > x[1]) {
        expected(err, errn, expect, v, " (min is greater than max)");
        return -1;
    }
    *has = 1;
    out[0] = x[0];
    out[1] = x[1];
    return 0;
}

enum { TXT_TEXT, TXT_PATH, TXT_NAME };

static int want_text(const char *v, int kind, size_t cap, const char *expect, char *dst,
                     char *err, size_t errn)
{
    size_t len = strlen(v), i;
    int ok = len < cap;
    if (kind == TXT_NAME)
        ok = valid_name(v, len);
    else if (kind == TXT_PATH && len == 0)
        ok = 0;
    for (i = 0; ok && i < len; i++)
        if (is_ctrl((unsigned char)v[i]) || v[i] == '#')
            ok = 0;
    if (!ok) {
        expected(err, errn, expect, v, "");
        return -1;
    }
    memcpy(dst, v, len + 1);
    return 0;
}

/* Validate v for key k and store it (nothing is stored on error). v is
 * trimmed. err gets "expected ..., got ..."; *errpos the offset in v. */
static int set_value(eva_scenario *s, eva_joint_cfg *j, key_id k, const char *v, char *err,
                     size_t errn, size_t *errpos)
{
    const char *ex = keydefs[k].expect;
    double x = 0.0;
    *errpos = 0;
    switch (k) {
    case K_NAME: return want_text(v, TXT_TEXT, sizeof s->name, ex, s->name, err, errn);
    case K_FILE:
        return want_text(v, TXT_PATH, sizeof s->model_file, ex, s->model_file, err, errn);
    case K_ENDPOINT:
        return want_text(v, TXT_NAME, sizeof s->endpoint, ex, s->endpoint, err, errn);
    case K_BILATERAL:
        if (word_eq(v, "yes"))
            s->bilateral = 1;
        else if (word_eq(v, "no"))
            s->bilateral = 0;
        else
            break;
        return 0;
    case K_SHAPE:
        if (!word_eq(v, "circle"))
            break;
        s->traj.shape = EVA_SHAPE_CIRCLE;
        return 0;
    case K_RADIUS: return want_num(v, R_GE0, ex, &s->traj.radius, err, errn);
    case K_PERIOD: return want_num(v, R_GT0, ex, &s->traj.period, err, errn);
    case K_REVOLUTIONS: return want_num(v, R_GT0, ex, &s->traj.revolutions, err, errn);
    case K_DIRECTION:
        if (word_eq(v, "ccw"))
            s->traj.direction = EVA_DIR_CCW;
        else if (word_eq(v, "cw"))
            s->traj.direction = EVA_DIR_CW;
        else
            break;
        return 0;
    case K_CENTER_ANGLE: return want_num(v, R_ANGLE, ex, &s->traj.center_angle, err, errn);
    case K_RAMP: return want_num(v, R_GE0, ex, &s->traj.ramp, err, errn);
    case K_STEP: return want_num(v, R_GT0, ex, &s->step, err, errn);
    case K_RTOL: return want_num(v, R_TOL, ex, &s->rtol, err, errn);
    case K_ATOL: return want_num(v, R_GT0, ex, &s->atol, err, errn);
    case K_BODY: return want_text(v, TXT_NAME, sizeof j->body, ex, j->body, err, errn);
    case K_START: return want_num(v, R_ANGLE, ex, &j->start, err, errn);
    case K_MODE:
        if (word_eq(v, "fixed"))
            j->mode = EVA_MODE_FIXED;
        else if (word_eq(v, "compliant"))
            j->mode = EVA_MODE_COMPLIANT;
        else if (word_eq(v, "driven"))
            j->mode = EVA_MODE_DRIVEN;
        else
            break;
        return 0;
    case K_STIFFNESS: return want_num(v, R_GE0, ex, &j->stiffness, err, errn);
    case K_DAMPING: return want_num(v, R_GE0, ex, &j->damping, err, errn);
    case K_REST:
        if (!*v) {
            j->has_rest = 0;
            j->rest = 0.0;
            return 0;
        }
        if (want_num(v, R_ANGLE, ex, &x, err, errn))
            return -1;
        j->has_rest = 1;
        j->rest = x;
        return 0;
    case K_ANGLE_LIMITS: {
        double pr[2] = {0.0, 0.0};
        int has = 0;
        if (want_pair(v, R_ANGLE, ex, &has, pr, err, errn, errpos))
            return -1;
        j->has_angle_limits = has;
        j->angle_limits[0] = pr[0];
        j->angle_limits[1] = pr[1];
        return 0;
    }
    case K_TORQUE_LIMITS: {
        double pr[2] = {0.0, 0.0};
        int has = 0;
        if (want_pair(v, R_ANY, ex, &has, pr, err, errn, errpos))
            return -1;
        j->has_torque_limits = has;
        j->torque_limits[0] = pr[0];
        j->torque_limits[1] = pr[1];
        return 0;
    }
    case NKEY: break;
    }
    expected(err, errn, ex, v, "");
    return -1;
}

/* "trajectory.radius" / "joint.hip.stiffness" into buf. */
static void full_key(const eva_joint_cfg *j, key_id k, char *buf, size_t n)
{
    if (keydefs[k].sec == SEC_JOINT)
        snprintf(buf, n, "joint.%s.%s", j ? j->name : "NAME", keydefs[k].key);
    else
        snprintf(buf, n, "%s.%s", sec_names[keydefs[k].sec], keydefs[k].key);
}

/* Which keys a file needs to hold. */
static int key_required(const eva_joint_cfg *j, key_id k)
{
    switch (k) {
    case K_FILE: case K_RADIUS: case K_PERIOD: case K_BODY: return 1;
    case K_STIFFNESS: case K_DAMPING: return j && j->mode == EVA_MODE_COMPLIANT;
    default: return 0;
    }
}

static int key_differs(const eva_scenario *s, const eva_joint_cfg *j, key_id k)
{
    char a[EVA_PATH_MAX], b[EVA_PATH_MAX];
    get_value(s, j, k, a, sizeof a);
    if (keydefs[k].sec == SEC_JOINT) {
        eva_joint_cfg dj;
        joint_defaults(&dj, j->name, strlen(j->name));
        get_value(s, &dj, k, b, sizeof b);
    } else {
        eva_scenario *ds = malloc(sizeof *ds);
        if (!ds)
            return 1;
        scn_defaults(ds);
        get_value(ds, NULL, k, b, sizeof b);
        free(ds);
    }
    return strcmp(a, b) != 0;
}

/* Written by the clean format even at the default value. */
static int key_always(key_id k)
{
    if (keydefs[k].sec != SEC_JOINT)
        return 1;
    return k == K_START || k == K_MODE || k == K_ANGLE_LIMITS || k == K_TORQUE_LIMITS;
}

/* ------------------------------------------------------------------ */
/* Line scanner                                                        */

enum { LN_BLANK, LN_SECTION, LN_KEY };

typedef struct {
    int kind;           /* LN_BLANK, LN_SECTION or LN_KEY */
    size_t name;        /* offset of the section name (inside []) or key */
    size_t name_len;    /* its length */
    size_t eq;          /* offset of '=' (key lines) */
    size_t val;         /* offset of the trimmed value (key lines) */
    size_t val_len;     /* its length */
    size_t comment;     /* offset of '#', or the line length when none */
    size_t err_at;      /* offset of the trouble when scanning fails */
    const char *err;    /* what was expected, NULL when the line is fine */
} line_scan;

static int scan_line(const char *p, size_t len, line_scan *ls)
{
    size_t i = 0, e;
    memset(ls, 0, sizeof *ls);
    ls->comment = len;
    while (i < len && is_space((unsigned char)p[i]))
        i++;
    if (i == len || p[i] == '#') {
        ls->kind = LN_BLANK;
        ls->comment = i;
        return 0;
    }
    if (p[i] == '[') {
        ls->kind = LN_SECTION;
        i++;
        while (i < len && is_space((unsigned char)p[i]))
            i++;
        ls->name = i;
        while (i < len && p[i] != ']' && p[i] != '#')
            i++;
        if (i == len || p[i] != ']') {
            ls->err_at = i;
            ls->err = "expected ']' to close the section header";
            return -1;
        }
        e = i;
        while (e > ls->name && is_space((unsigned char)p[e - 1]))
            e--;
        ls->name_len = e - ls->name;
        if (ls->name_len == 0) {
            ls->err_at = ls->name;
            ls->err = "empty section name; expected [scenario], [model], [trajectory], "
                      "[output], [solver] or [joint.NAME]";
            return -1;
        }
        i++;
        while (i < len && is_space((unsigned char)p[i]))
            i++;
        if (i < len && p[i] != '#') {
            ls->err_at = i;
            ls->err = "unexpected text after ']'; expected a comment or the end of the line";
            return -1;
        }
        ls->comment = i;
        return 0;
    }
    ls->kind = LN_KEY;
    ls->name = i;
    while (i < len && !is_space((unsigned char)p[i]) && p[i] != '=' && p[i] != '#')
        i++;
    ls->name_len = i - ls->name;
    while (i < len && is_space((unsigned char)p[i]))
        i++;
    if (i == len || p[i] != '=') {
        ls->err_at = i;
        ls->err = ls->name_len ? "expected '=' after the key (key = value)"
                               : "expected 'key = value' or a [section] header";
        return -1;
    }
    if (ls->name_len == 0) {
        ls->err_at = i;
        ls->err = "expected a key before '=' (key = value)";
        return -1;
    }
    ls->eq = i++;
    while (i < len && is_space((unsigned char)p[i]))
        i++;
    ls->val = i;
    while (i < len && p[i] != '#')
        i++;
    ls->comment = i;
    e = i;
    while (e > ls->val && is_space((unsigned char)p[e - 1]))
        e--;
    ls->val_len = e - ls->val;
    return 0;
}

/* Next line of text at *pos: sets *line and *len (without "\n" or "\r\n");
 * *raw_len includes everything up to the newline. Returns 0 at the end. */
static int next_line(const char *text, size_t *pos, const char **line, size_t *len,
                     size_t *raw_len)
{
    const char *p = text + *pos, *nl;
    size_t n;
    if (!*p)
        return 0;
    nl = strchr(p, '\n');
    n = nl ? (size_t)(nl - p) : strlen(p);
    *line = p;
    *raw_len = n;
    *pos += n + (nl ? 1 : 0);
    if (n > 0 && p[n - 1] == '\r')
        n--;
    *len = n;
    return 1;
}

static size_t skip_bom(const char *text)
{
    return (unsigned char)text[0] == 0xEF && (unsigned char)text[1] == 0xBB &&
                   (unsigned char)text[2] == 0xBF
               ? 3
               : 0;
}

/* Section header text -> section id; for joints *jname and *jlen get NAME.
 * Returns -1 for an unknown section. */
static int section_of(const char *name, size_t len, const char **jname, size_t *jlen)
{
    int k;
    for (k = 0; k < NTOPSEC; k++)
        if (strlen(sec_names[k]) == len && memcmp(sec_names[k], name, len) == 0)
            return k;
    if (len >= 6 && memcmp(name, "joint.", 6) == 0) {
        *jname = name + 6;
        *jlen = len - 6;
        return SEC_JOINT;
    }
    return -1;
}

/* ------------------------------------------------------------------ */
/* Parsing                                                             */

typedef struct {
    eva_scenario s;                            /* result being built */
    int sec_line[NSEC];                        /* header line of each section, 0 if absent */
    int top_key_line[NKEY];                    /* line of each top-level key, 0 if absent */
    int joint_key_line[EVA_MAX_BODIES][NKEY];  /* same for each joint section */
    int nlines;                                /* lines in the text */
} parse_state;

static int parse_into(const char *text, const char *fname, parse_state *ps, eva_diag *d)
{
    eva_scenario *s = &ps->s;
    size_t pos = skip_bom(text), len, raw;
    const char *p;
    int lineno = 0, cur = -1, cj = -1, k;
    char err[400], kb[EVA_NAME_MAX + 40], e1[80];
    char *val = malloc(EVA_LINE_MAX + 1);
    if (!val)
        return eva_diag_set(d, fname, 0, 0, "out of memory");
    scn_defaults(s);
    snprintf(s->path, sizeof s->path, "%s", fname ? fname : "");
#define FAIL(col, ...) do { eva_diag_set(d, fname, lineno, (int)(col), __VA_ARGS__); \
                            free(val); return -1; } while (0)
    while (next_line(text, &pos, &p, &len, &raw)) {
        line_scan ls;
        lineno++;
        if (raw > EVA_LINE_MAX)
            FAIL(EVA_LINE_MAX + 1, "line is longer than %d characters", EVA_LINE_MAX);
        if (scan_line(p, len, &ls))
            FAIL(ls.err_at + 1, "%s", ls.err);
        if (ls.kind == LN_BLANK)
            continue;
        if (ls.kind == LN_SECTION) {
            const char *jn = NULL;
            size_t jl = 0;
            int sec = section_of(p + ls.name, ls.name_len, &jn, &jl);
            if (sec < 0)
                FAIL(ls.name + 1,
                     "unknown section [%s]; expected [scenario], [model], [trajectory], "
                     "[output], [solver] or [joint.NAME]",
                     echo(p + ls.name, ls.name_len, e1, sizeof e1));
            if (sec == SEC_JOINT) {
                eva_joint_cfg *j;
                char nm[EVA_NAME_MAX];
                if (!valid_name(jn, jl))
                    FAIL(ls.name + 1,
                         "bad joint name in [%s]; expected [joint.NAME] with NAME 1 to %d "
                         "characters without spaces, '#', '=', '[' or ']'",
                         echo(p + ls.name, ls.name_len, e1, sizeof e1), EVA_NAME_MAX - 1);
                snprintf(nm, sizeof nm, "%.*s", (int)jl, jn);
                cj = scn_find_joint(s, nm);
                if (cj >= 0)
                    FAIL(ls.name + 1, "duplicate section [joint.%s] (first at line %d)", nm,
                         s->joint[cj].line);
                if (s->njoint >= EVA_MAX_BODIES)
                    FAIL(ls.name + 1, "too many joint sections (the limit is %d)",
                         EVA_MAX_BODIES);
                cj = s->njoint++;
                j = &s->joint[cj];
                joint_defaults(j, jn, jl);
                j->line = lineno;
                memset(ps->joint_key_line[cj], 0, sizeof ps->joint_key_line[cj]);
            } else {
                if (ps->sec_line[sec])
                    FAIL(ls.name + 1, "duplicate section [%s] (first at line %d)",
                         sec_names[sec], ps->sec_line[sec]);
                ps->sec_line[sec] = lineno;
                cj = -1;
            }
            cur = sec;
            continue;
        }
        /* key = value */
        if (cur < 0)
            FAIL(ls.name + 1, "key '%s' comes before any [section] header",
                 echo(p + ls.name, ls.name_len, e1, sizeof e1));
        k = find_key((sec_id)cur, p + ls.name, ls.name_len);
        if (k < 0) {
            char names[200];
            key_names((sec_id)cur, names, sizeof names);
            if (cur == SEC_JOINT)
                FAIL(ls.name + 1, "unknown key 'joint.%s.%s'; expected one of: %s",
                     s->joint[cj].name, echo(p + ls.name, ls.name_len, e1, sizeof e1), names);
            FAIL(ls.name + 1, "unknown key '%s.%s'; expected one of: %s", sec_names[cur],
                 echo(p + ls.name, ls.name_len, e1, sizeof e1), names);
        }
        {
            int *seen = cur == SEC_JOINT ? &ps->joint_key_line[cj][k] : &ps->top_key_line[k];
            eva_joint_cfg *j = cj >= 0 ? &s->joint[cj] : NULL;
            size_t epos = 0;
            full_key(j, (key_id)k, kb, sizeof kb);
            if (*seen)
                FAIL(ls.name + 1, "duplicate key '%s' (first given at line %d)", kb, *seen);
            *seen = lineno;
            memcpy(val, p + ls.val, ls.val_len);
            val[ls.val_len] = '\0';
            if (set_value(s, j, (key_id)k, val, err, sizeof err, &epos))
                FAIL(ls.val + epos + 1, "key '%s': %s", kb, err);
            if (k == K_FILE) {
                s->model_line = lineno;
                s->model_col = (int)ls.val + 1;
            }
        }
    }
    ps->nlines = lineno;
    /* Required keys. */
    for (k = 0; k < NKEY; k++) {
        sec_id sec = keydefs[k].sec;
        if (sec == SEC_JOINT || !key_required(NULL, (key_id)k) || ps->top_key_line[k])
            continue;
        full_key(NULL, (key_id)k, kb, sizeof kb);
        lineno = ps->sec_line[sec] ? ps->sec_line[sec] : (lineno > 0 ? lineno : 1);
        FAIL(1, "missing required key '%s' (%s) in [%s]", kb, keydefs[k].expect,
             sec_names[sec]);
    }
    for (cj = 0; cj < s->njoint; cj++) {
        eva_joint_cfg *j = &s->joint[cj];
        for (k = 0; k < NKEY; k++) {
            if (keydefs[k].sec != SEC_JOINT || !key_required(j, (key_id)k) ||
                ps->joint_key_line[cj][k])
                continue;
            full_key(j, (key_id)k, kb, sizeof kb);
            lineno = j->line;
            if (k == K_BODY)
                FAIL(1, "missing required key '%s' in [joint.%s]; expected %s naming the "
                        "body whose pin joint this is", kb, j->name, keydefs[k].expect);
            FAIL(1, "missing required key '%s' in [joint.%s]: a compliant joint needs "
                    "stiffness (N*m/rad) and damping (N*m*s/rad)", kb, j->name);
        }
    }
#undef FAIL
    free(val);
    return 0;
}

int scn_parse(const char *text, const char *fname, eva_scenario *s, eva_diag *d)
{
    parse_state *ps = calloc(1, sizeof *ps);
    int rc;
    if (!ps)
        return eva_diag_set(d, fname, 0, 0, "out of memory");
    rc = parse_into(text ? text : "", fname, ps, d);
    if (rc == 0)
        *s = ps->s;
    free(ps);
    return rc;
}

int scn_load(const char *path, eva_scenario *s, char **text_out, eva_diag *d)
{
    char *text = eva_read_file(path, d);
    if (text_out)
        *text_out = NULL;
    if (!text)
        return -1;
    if (scn_parse(text, path, s, d)) {
        free(text);
        return -1;
    }
    if (text_out)
        *text_out = text;
    else
        free(text);
    return 0;
}

/* ------------------------------------------------------------------ */
/* Keys by name: set / get                                             */

typedef struct {
    key_id k;              /* key */
    int joint;             /* 1 for joint.NAME.key */
    char jname[EVA_NAME_MAX]; /* NAME for joint keys */
} key_ref;

/* Split "section.key" / "joint.NAME.key". Returns 0, or -1 with msg. */
static int split_key(const char *key, key_ref *r, char *msg, size_t n)
{
    char e[80], names[200];
    const char *dot;
    size_t klen = strlen(key);
    memset(r, 0, sizeof *r);
    echo(key, klen, e, sizeof e);
    if (klen > 6 && memcmp(key, "joint.", 6) == 0) {
        const char *nm = key + 6;
        int k;
        dot = strrchr(nm, '.');
        if (!dot || dot == nm) {
            snprintf(msg, n, "key '%s': expected joint.NAME.KEY, e.g. joint.hip.stiffness", e);
            return -1;
        }
        if (!valid_name(nm, (size_t)(dot - nm))) {
            snprintf(msg, n,
                     "key '%s': bad joint NAME; expected 1 to %d characters without spaces, "
                     "'#', '=', '[' or ']'", e, EVA_NAME_MAX - 1);
            return -1;
        }
        k = find_key(SEC_JOINT, dot + 1, strlen(dot + 1));
        if (k < 0) {
            key_names(SEC_JOINT, names, sizeof names);
            snprintf(msg, n, "unknown key '%s'; a joint takes: %s", e, names);
            return -1;
        }
        r->k = (key_id)k;
        r->joint = 1;
        snprintf(r->jname, sizeof r->jname, "%.*s", (int)(dot - nm), nm);
        return 0;
    }
    dot = strchr(key, '.');
    if (dot) {
        const char *jn;
        size_t jl;
        int sec = section_of(key, (size_t)(dot - key), &jn, &jl), k;
        if (sec >= 0 && sec != SEC_JOINT) {
            k = find_key((sec_id)sec, dot + 1, strlen(dot + 1));
            if (k >= 0) {
                r->k = (key_id)k;
                return 0;
            }
            key_names((sec_id)sec, names, sizeof names);
            snprintf(msg, n, "unknown key '%s'; [%s] takes: %s", e, sec_names[sec], names);
            return -1;
        }
    }
    snprintf(msg, n,
             "unknown key '%s'; expected scenario.KEY, model.KEY, trajectory.KEY, "
             "output.KEY, solver.KEY or joint.NAME.KEY", e);
    return -1;
}

int scn_set(eva_scenario *s, const char *key, const char *value, eva_diag *d)
{
    key_ref r;
    char msg[400], err[400], kb[EVA_NAME_MAX + 40];
    char *val;
    size_t vlen, epos = 0;
    int rc;
    if (split_key(key, &r, msg, sizeof msg))
        return eva_diag_set(d, NULL, 0, 0, "%s", msg);
    if (!value)
        value = "";
    while (is_space((unsigned char)*value))
        value++;
    vlen = strlen(value);
    while (vlen > 0 && is_space((unsigned char)value[vlen - 1]))
        vlen--;
    if (vlen > EVA_LINE_MAX)
        return eva_diag_set(d, NULL, 0, 0, "key '%s': value is longer than %d characters",
                            echo(key, strlen(key), msg, 80), EVA_LINE_MAX);
    val = malloc(vlen + 1);
    if (!val)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    memcpy(val, value, vlen);
    val[vlen] = '\0';
    if (r.joint) {
        int i = scn_find_joint(s, r.jname);
        eva_joint_cfg j;
        if (i < 0) {
            if (s->njoint >= EVA_MAX_BODIES) {
                free(val);
                return eva_diag_set(d, NULL, 0, 0,
                                    "key '%s': too many joints (the limit is %d)", key,
                                    EVA_MAX_BODIES);
            }
            joint_defaults(&j, r.jname, strlen(r.jname));
        } else {
            j = s->joint[i];
        }
        full_key(&j, r.k, kb, sizeof kb);
        rc = set_value(s, &j, r.k, val, err, sizeof err, &epos);
        if (rc == 0) {
            j.implicit = 0;
            if (i < 0)
                i = s->njoint++;
            s->joint[i] = j;
        }
    } else {
        full_key(NULL, r.k, kb, sizeof kb);
        rc = set_value(s, NULL, r.k, val, err, sizeof err, &epos);
        if (rc == 0 && r.k == K_FILE)
            s->model_line = s->model_col = 0; /* no longer the file's value */
    }
    free(val);
    if (rc)
        return eva_diag_set(d, NULL, 0, 0, "key '%s': %s", kb, err);
    return 0;
}

int scn_set_assign(eva_scenario *s, const char *assign, eva_diag *d)
{
    const char *eq = strchr(assign, '=');
    char key[256], e[80];
    size_t a = 0, b;
    if (!eq)
        return eva_diag_set(d, NULL, 0, 0, "expected KEY=VALUE, got '%s'",
                            echo(assign, strlen(assign), e, sizeof e));
    b = (size_t)(eq - assign);
    while (a < b && is_space((unsigned char)assign[a]))
        a++;
    while (b > a && is_space((unsigned char)assign[b - 1]))
        b--;
    if (b - a >= sizeof key)
        return eva_diag_set(d, NULL, 0, 0, "unknown key '%s'", echo(assign + a, b - a, e, sizeof e));
    memcpy(key, assign + a, b - a);
    key[b - a] = '\0';
    if (!key[0])
        return eva_diag_set(d, NULL, 0, 0, "expected KEY=VALUE, got '%s'",
                            echo(assign, strlen(assign), e, sizeof e));
    return scn_set(s, key, eq + 1, d);
}

int scn_get(const eva_scenario *s, const char *key, char *buf, size_t n)
{
    key_ref r;
    char msg[400];
    const eva_joint_cfg *j = NULL;
    if (n == 0 || split_key(key, &r, msg, sizeof msg))
        return -1;
    if (r.joint) {
        int i = scn_find_joint(s, r.jname);
        if (i < 0)
            return -1;
        j = &s->joint[i];
    }
    get_value(s, j, r.k, buf, n);
    return 0;
}

/* ------------------------------------------------------------------ */
/* Resolve against a model                                             */

static void pin_list(const eva_model *m, char *buf, size_t n)
{
    size_t used = 0;
    int r;
    buf[0] = '\0';
    for (r = 0; r < m->nq; r++) {
        int w = snprintf(buf + used, n - used, "%s%s", r ? ", " : "",
                         m->body[m->q_body[r]].name);
        if (w < 0 || (size_t)w >= n - used)
            return;
        used += (size_t)w;
    }
}

/* Every value within what a file could hold (the struct may have been
 * edited directly): the file form must read back. */
static int check_values(const eva_scenario *s, eva_diag *d)
{
    eva_scenario *t = malloc(sizeof *t);
    char v[EVA_PATH_MAX + 8], err[400], kb[EVA_NAME_MAX + 40];
    size_t epos;
    int k, i;
    if (!t)
        return eva_diag_set(d, s->path, 0, 0, "out of memory");
    *t = *s;
    for (k = 0; k < NKEY; k++) {
        if (keydefs[k].sec == SEC_JOINT)
            continue;
        get_value(s, NULL, (key_id)k, v, sizeof v);
        if (set_value(t, NULL, (key_id)k, v, err, sizeof err, &epos)) {
            full_key(NULL, (key_id)k, kb, sizeof kb);
            free(t);
            return eva_diag_set(d, s->path, 0, 0, "key '%s': %s", kb, err);
        }
    }
    for (i = 0; i < s->njoint; i++) {
        eva_joint_cfg j = s->joint[i];
        int i2;
        for (i2 = 0; i2 < i; i2++)
            if (strcmp(s->joint[i2].name, j.name) == 0) {
                free(t);
                return eva_diag_set(d, s->path, j.line, j.line ? 1 : 0,
                                    "two joints are named '%s'", j.name);
            }
        if (j.implicit) /* defaults, named after a model body */
            continue;
        for (k = 0; k < NKEY; k++) {
            if (keydefs[k].sec != SEC_JOINT || (k == K_BODY && !j.body[0]))
                continue;
            get_value(s, &s->joint[i], (key_id)k, v, sizeof v);
            if (set_value(t, &j, (key_id)k, v, err, sizeof err, &epos)) {
                full_key(&j, (key_id)k, kb, sizeof kb);
                free(t);
                return eva_diag_set(d, s->path, s->joint[i].line, s->joint[i].line ? 1 : 0,
                                    "key '%s': %s", kb, err);
            }
        }
    }
    free(t);
    return 0;
}

int scn_resolve(eva_scenario *s, const eva_model *m, eva_diag *d)
{
    eva_joint_cfg *out;
    int of_q[EVA_MAX_BODIES];   /* explicit joint index of each coordinate, -1 none */
    int i, r;
    char pins[600];
    assert(s->njoint >= 0 && s->njoint <= EVA_MAX_BODIES);
    assert(m->nq >= 0 && m->nq <= EVA_MAX_BODIES);
    if (check_values(s, d))
        return -1;
    pin_list(m, pins, sizeof pins);
    if (eva_model_find_body(m, s->endpoint) < 0) {
        char bodies[600];
        size_t used = 0;
        int k;
        bodies[0] = '\0';
        for (k = 0; k < m->nbody; k++) {
            int w = snprintf(bodies + used, sizeof bodies - used, "%s%s", k ? ", " : "",
                             m->body[k].name);
            if (w < 0 || (size_t)w >= sizeof bodies - used)
                break;
            used += (size_t)w;
        }
        return eva_diag_set(d, s->path, 0, 0,
                            "key 'model.endpoint': no body '%s' in the model; bodies are: %s",
                            s->endpoint, bodies);
    }
    for (r = 0; r < EVA_MAX_BODIES; r++)
        of_q[r] = -1;
    for (i = 0; i < s->njoint; i++) {
        const eva_joint_cfg *j = &s->joint[i];
        const char *body = j->body[0] ? j->body : j->name;
        int col = j->line ? 1 : 0, k;
        if (j->implicit)
            continue;
        k = eva_model_find_body(m, body);
        if (k < 0)
            return eva_diag_set(d, s->path, j->line, col,
                                "joint '%s': no body '%s' in the model; the bodies with a "
                                "pin joint are: %s", j->name, body, pins);
        if (m->body[k].q < 0)
            return eva_diag_set(d, s->path, j->line, col,
                                "joint '%s': body '%s' is welded to its inboard body, so it has "
                                "no pin joint; the bodies with a pin joint are: %s",
                                j->name, body, pins);
        r = m->body[k].q;
        if (of_q[r] >= 0)
            return eva_diag_set(d, s->path, j->line, col,
                                "joint '%s': body '%s' already has joint '%s' (line %d); each "
                                "pin takes one joint section", j->name, body,
                                s->joint[of_q[r]].name, s->joint[of_q[r]].line);
        of_q[r] = i;
    }
    out = malloc(sizeof(eva_joint_cfg) * EVA_MAX_BODIES);
    if (!out)
        return eva_diag_set(d, s->path, 0, 0, "out of memory");
    for (r = 0; r < m->nq; r++) {
        eva_joint_cfg *j = &out[r];
        if (of_q[r] >= 0) {
            *j = s->joint[of_q[r]];
            if (!j->body[0])
                snprintf(j->body, sizeof j->body, "%s", j->name);
        } else {
            /* A pin without a section: fixed at 0 deg, named after its body
             * (with a suffix if an explicit joint already has that name). */
            const char *bn = m->body[m->q_body[r]].name;
            char nm[EVA_NAME_MAX];
            int suffix = 1, taken;
            snprintf(nm, sizeof nm, "%s", bn);
            do {
                taken = 0;
                for (i = 0; i < s->njoint; i++)
                    if (!s->joint[i].implicit && strcmp(s->joint[i].name, nm) == 0)
                        taken = 1;
                if (taken) {
                    char sfx[16];
                    int w = snprintf(sfx, sizeof sfx, "_%d", ++suffix);
                    snprintf(nm, sizeof nm, "%.*s%s", EVA_NAME_MAX - 1 - w, bn, sfx);
                }
            } while (taken);
            joint_defaults(j, nm, strlen(nm));
            snprintf(j->body, sizeof j->body, "%s", bn);
            j->implicit = 1;
        }
        j->q = r;
    }
    memcpy(s->joint, out, sizeof(eva_joint_cfg) * (size_t)m->nq);
    s->njoint = m->nq;
    free(out);
    return 0;
}

void scn_model_path(const eva_scenario *s, char *buf, size_t n)
{
    char dir[EVA_PATH_MAX];
    if (s->model_file[0] == '/' || !s->path[0]) {
        snprintf(buf, n, "%s", s->model_file);
        return;
    }
    eva_dirname(s->path, dir, sizeof dir);
    if (strcmp(dir, ".") == 0)
        snprintf(buf, n, "%s", s->model_file);
    else if (strcmp(dir, "/") == 0)
        snprintf(buf, n, "/%s", s->model_file);
    else
        snprintf(buf, n, "%s/%s", dir, s->model_file);
}

/* ------------------------------------------------------------------ */
/* Formatting                                                          */

#define COMMENT_COL 27 /* 0-based column of '#' in the clean format */

static void emit_kv(sbuf *b, const char *key, const char *val, const char *comment)
{
    size_t start = b->len, w;
    sb_str(b, key);
    sb_str(b, *val ? " = " : " =");
    sb_str(b, val);
    if (comment) {
        w = b->oom ? 0 : b->len - start;
        sb_spaces(b, w < COMMENT_COL ? COMMENT_COL - w : 1);
        sb_str(b, "# ");
        sb_str(b, comment);
    }
    sb_str(b, "\n");
}

static void emit_key(sbuf *b, const eva_scenario *s, const eva_joint_cfg *j, key_id k)
{
    char v[EVA_PATH_MAX + 8];
    get_value(s, j, k, v, sizeof v);
    emit_kv(b, keydefs[k].key, v, keydefs[k].comment);
}

static void emit_header(sbuf *b, sec_id sec, const eva_joint_cfg *j)
{
    size_t start = b->len, w;
    sb_str(b, "[");
    sb_str(b, sec_names[sec]);
    if (j) {
        sb_str(b, ".");
        sb_str(b, j->name);
    }
    sb_str(b, "]");
    if (sec_comments[sec]) {
        w = b->oom ? 0 : b->len - start;
        sb_spaces(b, w < COMMENT_COL ? COMMENT_COL - w : 1);
        sb_str(b, "# ");
        sb_str(b, sec_comments[sec]);
    }
    sb_str(b, "\n");
}

/* A whole section the clean way (j: the joint for SEC_JOINT). */
static void emit_section(sbuf *b, const eva_scenario *s, sec_id sec, const eva_joint_cfg *j)
{
    int k;
    emit_header(b, sec, j);
    for (k = 0; k < NKEY; k++) {
        if (keydefs[k].sec != sec)
            continue;
        if (key_always((key_id)k) || key_required(j, (key_id)k) || key_differs(s, j, (key_id)k))
            emit_key(b, s, j, (key_id)k);
    }
}

static char *format_clean(const eva_scenario *s)
{
    sbuf b = {0};
    int sec, i;
    sb_str(&b, "# evadyn scenario: SI units (m, s, kg, N*m), angles in degrees.\n");
    for (sec = 0; sec < NTOPSEC; sec++) {
        if (sec)
            sb_str(&b, "\n");
        emit_section(&b, s, (sec_id)sec, NULL);
    }
    for (i = 0; i < s->njoint; i++) {
        if (s->joint[i].implicit)
            continue;
        sb_str(&b, "\n");
        emit_section(&b, s, SEC_JOINT, &s->joint[i]);
    }
    if (b.oom) {
        free(b.p);
        return NULL;
    }
    return b.p;
}

/* The line with its value replaced by val, keeping the comment (aligned
 * where it was when there is room; on a line of its own above when the
 * result would be longer than a line may be). */
static void rewrite_line(sbuf *b, const char *p, size_t len, const line_scan *ls,
                         const char *val)
{
    size_t start = b->len, w;
    size_t tail = ls->comment < len ? 1 + (len - ls->comment) : 0;
    if (ls->val + 1 + strlen(val) + tail > EVA_LINE_MAX) {
        if (ls->comment < len) {
            sb_add(b, p + ls->comment, len - ls->comment);
            sb_str(b, "\n");
        }
        sb_add(b, p + ls->name, ls->name_len);
        sb_str(b, *val ? " = " : " =");
        sb_str(b, val);
        sb_str(b, "\n");
        return;
    }
    if (ls->val_len > 0) {
        sb_add(b, p, ls->val);
    } else {
        sb_add(b, p, ls->eq + 1);
        if (*val)
            sb_str(b, " ");
    }
    sb_str(b, val);
    if (ls->comment < len) {
        w = b->oom ? 0 : b->len - start;
        sb_spaces(b, w < ls->comment ? ls->comment - w : 1);
        sb_add(b, p + ls->comment, len - ls->comment);
    }
    sb_str(b, "\n");
}

typedef struct {
    int sec;      /* section id, -1 before any section */
    int sj;       /* joint index in s (SEC_JOINT), -1 otherwise */
    int oj;       /* joint index in the original */
    int drop;     /* 1: joint not in s, leave the section out */
} fmt_cur;

/* Keys of the current section that the original lacks but the scenario
 * needs (required, or not at the default). */
static void flush_missing(sbuf *b, const eva_scenario *s, const fmt_cur *c,
                          unsigned char written[][NKEY], unsigned char *top_written)
{
    const eva_joint_cfg *j;
    int k;
    if (c->sec < 0 || c->drop)
        return;
    j = c->sec == SEC_JOINT ? &s->joint[c->sj] : NULL;
    for (k = 0; k < NKEY; k++) {
        unsigned char *wr;
        if ((int)keydefs[k].sec != c->sec)
            continue;
        wr = j ? &written[c->sj][k] : &top_written[k];
        if (*wr)
            continue;
        if (key_required(j, (key_id)k) || key_differs(s, j, (key_id)k))
            emit_key(b, s, j, (key_id)k);
        *wr = 1;
    }
}

typedef struct {
    unsigned char top_written[NKEY];                 /* top key already in the output */
    unsigned char written[EVA_MAX_BODIES][NKEY];     /* same per joint of s */
    int sec_present[NSEC];                           /* top section in the original */
    int joint_present[EVA_MAX_BODIES];               /* joint of s in the original */
} fmt_state;

static char *format_keep(const eva_scenario *s, const char *orig, const eva_scenario *o)
{
    sbuf b = {0}, pend = {0};
    fmt_state *st = calloc(1, sizeof *st);
    fmt_cur c = {-1, -1, -1, 0};
    size_t pos = skip_bom(orig), len, raw;
    const char *p;
    char a[EVA_PATH_MAX + 8], v[EVA_PATH_MAX + 8];
    int sec, i;
    if (!st)
        return NULL;
    if (pos)
        sb_add(&b, orig, pos);
    while (next_line(orig, &pos, &p, &len, &raw)) {
        line_scan ls;
        if (scan_line(p, len, &ls) || raw > EVA_LINE_MAX) {
            /* Cannot happen for text that parsed; fall back to clean. */
            free(b.p);
            free(pend.p);
            free(st);
            return format_clean(s);
        }
        if (ls.kind == LN_SECTION) {
            const char *jn = NULL;
            size_t jl = 0;
            flush_missing(&b, s, &c, st->written, st->top_written);
            if (pend.len)
                sb_add(&b, pend.p, pend.len);
            pend.len = 0;
            c.sec = section_of(p + ls.name, ls.name_len, &jn, &jl);
            c.sj = c.oj = -1;
            c.drop = 0;
            if (c.sec == SEC_JOINT) {
                char nm[EVA_NAME_MAX];
                snprintf(nm, sizeof nm, "%.*s", (int)jl, jn);
                c.oj = scn_find_joint(o, nm);
                c.sj = scn_find_joint(s, nm);
                if (c.sj >= 0 && s->joint[c.sj].implicit)
                    c.sj = -1;
                c.drop = c.sj < 0 || c.oj < 0;
                if (!c.drop)
                    st->joint_present[c.sj] = 1;
            } else if (c.sec >= 0) {
                st->sec_present[c.sec] = 1;
            } else {
                c.drop = 1;
            }
            if (!c.drop) {
                sb_add(&b, p, raw);
                sb_str(&b, "\n");
            }
            continue;
        }
        if (c.drop)
            continue;
        if (ls.kind == LN_BLANK) {
            if (c.sec < 0) {
                sb_add(&b, p, raw);
                sb_str(&b, "\n");
            } else {
                sb_add(&pend, p, raw);
                sb_str(&pend, "\n");
            }
            continue;
        }
        /* key line */
        {
            int k = c.sec >= 0 ? find_key((sec_id)c.sec, p + ls.name, ls.name_len) : -1;
            const eva_joint_cfg *sj = c.sj >= 0 ? &s->joint[c.sj] : NULL;
            const eva_joint_cfg *oj = c.oj >= 0 ? &o->joint[c.oj] : NULL;
            unsigned char *wr;
            if (pend.len)
                sb_add(&b, pend.p, pend.len);
            pend.len = 0;
            if (k < 0) /* cannot happen for text that parsed */
                continue;
            wr = sj ? &st->written[c.sj][k] : &st->top_written[k];
            if (*wr) /* duplicate: cannot happen for text that parsed */
                continue;
            *wr = 1;
            get_value(o, oj, (key_id)k, a, sizeof a);
            get_value(s, sj, (key_id)k, v, sizeof v);
            if (strcmp(a, v) == 0) {
                sb_add(&b, p, raw);
                sb_str(&b, "\n");
            } else {
                rewrite_line(&b, p, len, &ls, v);
            }
        }
    }
    flush_missing(&b, s, &c, st->written, st->top_written);
    if (pend.len)
        sb_add(&b, pend.p, pend.len);
    free(pend.p);
    if (pend.oom)
        b.oom = 1;
    /* Sections the original lacks. */
    for (sec = 0; sec < NTOPSEC; sec++) {
        sbuf keysb = {0};
        fmt_cur tc = {sec, -1, -1, 0};
        if (st->sec_present[sec])
            continue;
        flush_missing(&keysb, s, &tc, st->written, st->top_written);
        if (keysb.len) {
            sb_str(&b, "\n");
            emit_header(&b, (sec_id)sec, NULL);
            sb_add(&b, keysb.p, keysb.len);
        }
        if (keysb.oom)
            b.oom = 1;
        free(keysb.p);
    }
    for (i = 0; i < s->njoint; i++) {
        if (s->joint[i].implicit || st->joint_present[i])
            continue;
        sb_str(&b, "\n");
        emit_section(&b, s, SEC_JOINT, &s->joint[i]);
    }
    free(st);
    if (b.oom) {
        free(b.p);
        return NULL;
    }
    if (!b.p) {
        b.p = malloc(1);
        if (b.p)
            b.p[0] = '\0';
    }
    return b.p;
}

char *scn_format(const eva_scenario *s, const char *orig_text)
{
    if (orig_text) {
        eva_diag d;
        eva_scenario *o = malloc(sizeof *o);
        char *out = NULL;
        if (!o)
            return NULL;
        if (scn_parse(orig_text, "", o, &d) == 0)
            out = format_keep(s, orig_text, o);
        else
            out = format_clean(s);
        free(o);
        return out;
    }
    return format_clean(s);
}

int scn_save(const eva_scenario *s, const char *orig_text, const char *path, eva_diag *d)
{
    eva_atomic a;
    char *text = scn_format(s, orig_text);
    if (!text)
        return eva_diag_set(d, path, 0, 0, "out of memory while formatting the scenario");
    if (eva_atomic_open(&a, path, d)) {
        free(text);
        return -1;
    }
    if (fputs(text, a.fp) == EOF) {
        free(text);
        eva_atomic_abort(&a);
        return eva_diag_set(d, path, 0, 0, "write error");
    }
    free(text);
    return eva_atomic_commit(&a, d);
}

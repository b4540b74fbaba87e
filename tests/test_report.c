/* test_report.c — outputs of a run on a synthetic result: CSV, JSON, table,
 * OpenSim .mot/.sto, the gnuplot script (rendered when gnuplot is present)
 * and atomic writing. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>

#include "model.h"
#include "testutil.h"
#include "report.h"
#include "summary.h"
#include "json_read.h"

#define PI 3.14159265358979323846
#define D2R (PI / 180.0)
#define R2D (180.0 / PI)

/* ---------------------------------------------------------------------- */
/* Fixture: the default astronaut's chain (numbers of the shipped .sd), six
 * joints with the SPEC's default limits, and a synthetic arm motion: legs
 * held, shoulder, elbow and wrist on sines, so that the elbow passes its
 * angle limit and the shoulder its torque limit. */

#define NQ 6
#define STEP 0.01
#define DUR 10.0
#define NS 1001

typedef struct {
    eva_model m;
    eva_scenario s;
    eva_task t;      /* s compiled on m: what the reports read */
    eva_inputs ins;  /* s as the outputs echo it */
    eva_result r;
    eva_summary sum;
    eva_report_in in;
    char dir[256];   /* scratch directory */
} fixture;

static const char *const names[NQ] = {"ankle", "knee", "hip", "shoulder", "elbow", "wrist"};
static const char *const bodies[NQ] = {"shank", "thigh", "trunk", "upperarm", "forearm", "hand"};

static void add(eva_model *m, const char *name, int parent, eva_joint_type j, double mass,
                double izz, double bx, double by, double ix, double iy)
{
    const double btj[2] = {bx, by}, itj[2] = {ix, iy};
    eva_diag d;
    assert_true(eva_model_add_body(m, name, parent, j, mass, izz, btj, itj, &d) >= 0);
}

static void build_model(eva_model *m)
{
    eva_diag d;
    eva_model_init(m);
    add(m, "shank", -1, EVA_JOINT_PIN, 6.928, 0.0849607, 0, -0.252316, 0, 0);
    add(m, "thigh", 0, EVA_JOINT_PIN, 22.656, 0.456935, 0, -0.254894, 0, 0.197847);
    add(m, "trunk", 1, EVA_JOINT_PIN, 40.32, 2.02691, 0, -0.354578, 0, 0.176764);
    add(m, "upperarm", 2, EVA_JOINT_PIN, 4.336, 0.0260262, 0, 0.16624, 0, 0.17247);
    add(m, "forearm", 3, EVA_JOINT_PIN, 2.592, 0.0137579, 0, 0.12575, 0, -0.121771);
    add(m, "hand", 4, EVA_JOINT_PIN, 0.976, 0.00199499, 0, 0.0696235, 0, -0.149174);
    add(m, "payload", 5, EVA_JOINT_WELD, 1201, 290, 0, 0.65, 0, 0);
    assert_int_equal(eva_model_finish(m, &d), 0);
    assert_int_equal(m->nq, NQ);
}

static void set_joint(eva_scenario *s, int i, eva_mode mode, double start, int hal, double a0,
                      double a1, int htl, double t0, double t1)
{
    eva_joint_cfg *j = &s->joint[i];
    memset(j, 0, sizeof *j);
    snprintf(j->name, sizeof j->name, "%s", names[i]);
    snprintf(j->body, sizeof j->body, "%s", bodies[i]);
    j->start = start;
    j->mode = mode;
    j->has_angle_limits = hal;
    j->angle_limits[0] = a0;
    j->angle_limits[1] = a1;
    j->has_torque_limits = htl;
    j->torque_limits[0] = t0;
    j->torque_limits[1] = t1;
}

/* Independent forward kinematics of the chain: hand c.m. and angle. */
static void hand_pose(const eva_model *m, const double *q, double pose[3])
{
    double th = 0, cx = 0, cy = 0;
    int b;
    for (b = 0; b <= 5; b++) {
        const eva_body *bd = &m->body[b];
        double jx = cx + cos(th) * bd->itj[0] - sin(th) * bd->itj[1];
        double jy = cy + sin(th) * bd->itj[0] + cos(th) * bd->itj[1];
        th += q[b];
        cx = jx - (cos(th) * bd->btj[0] - sin(th) * bd->btj[1]);
        cy = jy - (sin(th) * bd->btj[0] + cos(th) * bd->btj[1]);
    }
    pose[0] = cx;
    pose[1] = cy;
    pose[2] = th;
}

static void alloc_result(eva_result *r, int nq, int n)
{
    memset(r, 0, sizeof *r);
    r->nq = nq;
    r->n = n;
    r->cap = n;
    r->t = calloc((size_t)n + 1, sizeof(double));
    r->q = calloc((size_t)(n + 1) * nq, sizeof(double));
    r->qd = calloc((size_t)(n + 1) * nq, sizeof(double));
    r->qdd = calloc((size_t)(n + 1) * nq, sizeof(double));
    r->tau = calloc((size_t)(n + 1) * nq, sizeof(double));
    r->pose = calloc((size_t)(n + 1) * 3, sizeof(double));
    r->target = calloc((size_t)(n + 1) * 3, sizeof(double));
    r->fail_joint = -1;
    r->torque_scale = 0.5;
}

static void fill_motion(const eva_model *m, eva_result *r)
{
    static const double start[NQ] = {21, 48, -53.5, 20, 125, 0};
    static const double amp[NQ] = {0, 0, 0, 25, 10, 8};
    static const double tq[NQ] = {30, -60, 45, 80, 30, 5};
    double w = 2 * PI / DUR;
    int k, i;
    r->duration = DUR;
    for (k = 0; k < r->n; k++) {
        double t = k * STEP, q[NQ];
        r->t[k] = t;
        for (i = 0; i < NQ; i++) {
            double ph = 0.7 * i;
            size_t ix = (size_t)k * NQ + i;
            q[i] = (start[i] + amp[i] * sin(w * t + ph) - amp[i] * sin(ph)) * D2R;
            r->q[ix] = q[i];
            r->qd[ix] = amp[i] * w * cos(w * t + ph) * D2R;
            r->qdd[ix] = -amp[i] * w * w * sin(w * t + ph) * D2R;
            r->tau[ix] = tq[i] * sin(w * t + 0.3 * i);
        }
        hand_pose(m, q, &r->pose[3 * (size_t)k]);
        r->target[3 * (size_t)k] = r->pose[3 * (size_t)k] + 0.002;
        r->target[3 * (size_t)k + 1] = r->pose[3 * (size_t)k + 1];
        r->target[3 * (size_t)k + 2] = r->pose[3 * (size_t)k + 2];
    }
    r->ik_iterations = 2 * r->n;
}

static void rm_rf(const char *dir)
{
    DIR *dp = opendir(dir);
    struct dirent *e;
    char p[512];
    if (!dp)
        return;
    while ((e = readdir(dp)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        unlink(p);
    }
    closedir(dp);
    rmdir(dir);
}

/* The scenario (as a test left it) compiled, and the summary of the run. */
static void summarise(fixture *f)
{
    eva_scenario *c = malloc(sizeof *c);
    eva_diag d;
    assert_non_null(c);
    *c = f->s; /* the fixture names no endpoint: the compiler wants a body */
    snprintf(c->endpoint, sizeof c->endpoint, "%s", f->m.body[f->m.nbody - 1].name);
    assert_int_equal(scn_compile(c, &f->m, &f->t, &d), 0);
    free(c);
    inputs_of(&f->s, &f->ins);
    sum_compute(&f->t, &f->r, &f->sum);
}

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    eva_scenario *s = &f->s;
    build_model(&f->m);
    snprintf(s->name, sizeof s->name, "STS-63 synthetic, arms on sines");
    s->bilateral = 1;
    s->step = STEP;
    s->njoint = NQ;
    set_joint(s, 0, EVA_MODE_FIXED, 21, 1, -40, 40, 0, 0, 0);
    set_joint(s, 1, EVA_MODE_FIXED, 48, 1, 0, 120, 0, 0, 0);
    set_joint(s, 2, EVA_MODE_FIXED, -53.5, 1, -70, 0, 0, 0, 0);
    set_joint(s, 3, EVA_MODE_DRIVEN, 20, 1, 0, 180, 1, -66.4, 71.2);
    set_joint(s, 4, EVA_MODE_DRIVEN, 125, 1, 0, 130, 1, -48.1, 45.6);
    set_joint(s, 5, EVA_MODE_DRIVEN, 0, 1, -28.3, 22.8, 1, -17.2, 13.1);
    alloc_result(&f->r, NQ, NS);
    fill_motion(&f->m, &f->r);
    summarise(f);
    f->in.model = &f->m;
    f->in.task = &f->t;
    f->in.inputs = &f->ins;
    f->in.res = &f->r;
    f->in.sum = &f->sum;
    snprintf(f->dir, sizeof f->dir, "/tmp/evadyn-test-report-XXXXXX");
    assert_non_null(mkdtemp(f->dir));
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    tu_free_result(&f->r);
    if (!getenv("KEEP_TEST_OUTPUT"))
        rm_rf(f->dir);
    else
        fprintf(stderr, "output kept in %s\n", f->dir);
    free(f);
    return 0;
}

/* Make the run a failure at sample `kept` (samples beyond are dropped). */
static void make_failed(fixture *f, int kept, int joint, const char *reason)
{
    f->r.n = kept;
    f->r.failed = 1;
    f->r.fail_t = kept * STEP;
    f->r.fail_joint = joint;
    snprintf(f->r.fail_reason, sizeof f->r.fail_reason, "%s", reason);
    summarise(f);
}

/* Render one report into a malloc'd string. */
typedef void (*writer_fn)(const eva_report_in *, FILE *);
static char *render(const eva_report_in *in, writer_fn fn)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    assert_non_null(fp);
    fn(in, fp);
    assert_int_equal(fclose(fp), 0);
    return buf;
}

/* Split a line (in place) on `sep`; returns the field count. */
static int split(char *line, char sep, char **fields, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        char *e = strchr(p, sep);
        if (n < max)
            fields[n] = p;
        n++;
        if (!e)
            break;
        *e = '\0';
        p = e + 1;
    }
    return n;
}

/* Next line of a buffer (in place), NULL at the end. */
static char *next_line(char **cursor)
{
    char *p = *cursor, *e;
    if (!p || !*p)
        return NULL;
    e = strchr(p, '\n');
    if (e) {
        *e = '\0';
        *cursor = e + 1;
    } else {
        *cursor = p + strlen(p);
    }
    return p;
}

/* |got - want| <= rel * max(|want|, 1). */
static void assert_close_rel(double got, double want, double rel)
{
    double tol = rel * (fabs(want) > 1.0 ? fabs(want) : 1.0);
    if (!(fabs(got - want) <= tol))
        fail_msg("value %.12g, expected %.12g (tolerance %.3g)", got, want, tol);
}

/* ---------------------------------------------------------------------- */
/* CSV                                                                     */

static void test_csv_header_exact(void **state)
{
    fixture *f = *state;
    char *out = render(&f->in, report_csv), *cur = out, *line;
    const char *want =
        "t_s,"
        "ankle_angle_deg,ankle_velocity_degps,ankle_acceleration_degps2,ankle_torque_Nm,"
        "knee_angle_deg,knee_velocity_degps,knee_acceleration_degps2,knee_torque_Nm,"
        "hip_angle_deg,hip_velocity_degps,hip_acceleration_degps2,hip_torque_Nm,"
        "shoulder_angle_deg,shoulder_velocity_degps,shoulder_acceleration_degps2,"
        "shoulder_torque_Nm,"
        "elbow_angle_deg,elbow_velocity_degps,elbow_acceleration_degps2,elbow_torque_Nm,"
        "wrist_angle_deg,wrist_velocity_degps,wrist_acceleration_degps2,wrist_torque_Nm,"
        "endpoint_x_m,endpoint_y_m,endpoint_angle_deg,"
        /* SPEC §11: suit, muscle and strength per joint after the endpoint */
        "ankle_suit_Nm,ankle_muscle_Nm,ankle_strength_pct,"
        "knee_suit_Nm,knee_muscle_Nm,knee_strength_pct,"
        "hip_suit_Nm,hip_muscle_Nm,hip_strength_pct,"
        "shoulder_suit_Nm,shoulder_muscle_Nm,shoulder_strength_pct,"
        "elbow_suit_Nm,elbow_muscle_Nm,elbow_strength_pct,"
        "wrist_suit_Nm,wrist_muscle_Nm,wrist_strength_pct";
    line = next_line(&cur);
    assert_non_null(line);
    assert_string_equal(line, want);
    free(out);
}

static void test_csv_rows_round_trip(void **state)
{
    fixture *f = *state;
    char *out = render(&f->in, report_csv), *cur = out, *line;
    char *fld[64];
    int rows = 0, i;
    next_line(&cur);
    while ((line = next_line(&cur)) != NULL) {
        int k = rows, nf = split(line, ',', fld, 64);
        assert_int_equal(nf, 1 + 4 * NQ + 3 + 3 * NQ);
        assert_true(k < f->r.n);
        assert_close_rel(strtod(fld[0], NULL), f->r.t[k], 1e-8);
        for (i = 0; i < NQ; i++) {
            size_t ix = (size_t)k * NQ + i;
            assert_close_rel(strtod(fld[1 + 4 * i], NULL), f->r.q[ix] * R2D, 1e-8);
            assert_close_rel(strtod(fld[2 + 4 * i], NULL), f->r.qd[ix] * R2D, 1e-8);
            assert_close_rel(strtod(fld[3 + 4 * i], NULL), f->r.qdd[ix] * R2D, 1e-8);
            assert_close_rel(strtod(fld[4 + 4 * i], NULL), f->r.tau[ix], 1e-8);
        }
        assert_close_rel(strtod(fld[1 + 4 * NQ], NULL), f->r.pose[3 * k], 1e-8);
        assert_close_rel(strtod(fld[2 + 4 * NQ], NULL), f->r.pose[3 * k + 1], 1e-8);
        assert_close_rel(strtod(fld[3 + 4 * NQ], NULL), f->r.pose[3 * k + 2] * R2D, 1e-8);
        /* no suit in this result: suit 0, muscle = torque */
        for (i = 0; i < NQ; i++) {
            size_t ix = (size_t)k * NQ + i;
            assert_close(strtod(fld[4 + 4 * NQ + 3 * i], NULL), 0.0, 0.0);
            assert_close_rel(strtod(fld[5 + 4 * NQ + 3 * i], NULL), f->r.tau[ix], 1e-8);
        }
        rows++;
    }
    assert_int_equal(rows, f->r.n);
    /* The last row is the end time. */
    assert_close_rel(f->r.t[rows - 1], DUR, 1e-12);
    free(out);
}

static void test_csv_failed_keeps_samples(void **state)
{
    fixture *f = *state;
    char *out, *cur, *line;
    int rows = 0;
    make_failed(f, 321, 4, "singular arm");
    out = render(&f->in, report_csv);
    cur = out;
    next_line(&cur);
    while ((line = next_line(&cur)) != NULL)
        rows++;
    assert_int_equal(rows, 321);
    free(out);
}

static void test_json_structure(void **state)
{
    fixture *f = *state;
    char *out = render(&f->in, report_json);
    jv *root = jparse(out), *joints, *v;
    static const char *const jkeys[] = {"name", "mode", "angle", "velocity", "acceleration",
                                        "torque", "angle_limits", "torque_limits",
                                        "violations"};
    int i, k, any = 0;

    assert_string_equal(jget(root, "scenario")->str, f->s.name);
    assert_string_equal(jget(root, "status")->str, "exceeded");
    assert_close_rel(jget(root, "duration_s")->num, DUR, 1e-12);
    assert_int_equal((int)jget(root, "samples")->num, NS);
    assert_int_equal(jget(root, "failure")->type, J_NULL);
    v = jget(root, "solver");
    assert_int_equal(jget(v, "steps")->type, J_NUM);
    assert_int_equal(jget(v, "rhs_evals")->type, J_NUM);
    assert_int_equal((long)jget(v, "ik_iterations")->num, f->r.ik_iterations);

    joints = jget(root, "joints");
    assert_int_equal(joints->type, J_ARR);
    assert_int_equal(joints->n, NQ);
    for (i = 0; i < NQ; i++) {
        jv *j = joints->items[i], *viol;
        const eva_joint_summary *js = &f->sum.joint[i];
        for (k = 0; k < (int)(sizeof jkeys / sizeof jkeys[0]); k++)
            jget(j, jkeys[k]);
        assert_string_equal(jget(j, "name")->str, names[i]);
        assert_string_equal(jget(j, "mode")->str, i < 3 ? "fixed" : "driven");
        assert_close_rel(jget(jget(j, "angle"), "min")->num, js->angle.min, 1e-8);
        assert_close_rel(jget(jget(j, "angle"), "max")->num, js->angle.max, 1e-8);
        assert_close_rel(jget(jget(j, "velocity"), "max")->num, js->velocity.max, 1e-8);
        assert_close_rel(jget(jget(j, "acceleration"), "min")->num, js->acceleration.min, 1e-8);
        assert_close_rel(jget(jget(j, "torque"), "max")->num, js->torque.max, 1e-8);
        /* Legs have no strength data: null, not an empty array or zeros. */
        if (i < 3) {
            assert_int_equal(jget(j, "torque_limits")->type, J_NULL);
        } else {
            v = jget(j, "torque_limits");
            assert_int_equal(v->type, J_ARR);
            assert_int_equal(v->n, 2);
            assert_close_rel(v->items[0]->num, f->s.joint[i].torque_limits[0], 1e-12);
            assert_close_rel(v->items[1]->num, f->s.joint[i].torque_limits[1], 1e-12);
        }
        v = jget(j, "angle_limits");
        assert_int_equal(v->type, J_ARR);
        assert_close_rel(v->items[1]->num, f->s.joint[i].angle_limits[1], 1e-12);
        viol = jget(j, "violations");
        assert_int_equal(viol->type, J_ARR);
        assert_int_equal(viol->n, js->angle_exceeded + js->torque_exceeded);
        for (k = 0; k < viol->n; k++) {
            jv *e = viol->items[k];
            const char *qty = jget(e, "quantity")->str;
            int is_angle = !strcmp(qty, "angle");
            assert_true(is_angle || !strcmp(qty, "torque"));
            assert_close_rel(jget(e, "first_s")->num,
                         is_angle ? js->angle_first_s : js->torque_first_s, 1e-9);
            assert_close_rel(jget(e, "worst")->num, is_angle ? js->angle_worst : js->torque_worst,
                         1e-8);
            any = 1;
        }
    }
    /* The construction puts the elbow past 130 deg (125 + 10 (sin - sin 2.8)). */
    assert_true(f->sum.joint[4].angle_exceeded);
    assert_true(any);
    jfree(root);
    free(out);
}

static void test_json_failure_and_escaping(void **state)
{
    fixture *f = *state;
    char *out;
    jv *root, *fl;
    const char *name = "tab\there \"quoted\" back\\slash\nnewline \x01 ctl, d\xc3\xa9j\xc3\xa0";
    snprintf(f->s.name, sizeof f->s.name, "%s", name);
    make_failed(f, 250, 4, "arm is singular (elbow \"straight\")");
    out = render(&f->in, report_json);
    root = jparse(out);
    assert_string_equal(jget(root, "scenario")->str, name);
    assert_string_equal(jget(root, "status")->str, "failed");
    assert_int_equal((int)jget(root, "samples")->num, 250);
    fl = jget(root, "failure");
    assert_int_equal(fl->type, J_OBJ);
    assert_close_rel(jget(fl, "t_s")->num, 2.5, 1e-12);
    assert_string_equal(jget(fl, "joint")->str, "elbow");
    assert_string_equal(jget(fl, "reason")->str, "arm is singular (elbow \"straight\")");
    jfree(root);
    free(out);

    /* A failure not tied to a joint: "joint": null. */
    f->r.fail_joint = -1;
    out = render(&f->in, report_json);
    root = jparse(out);
    assert_int_equal(jget(jget(root, "failure"), "joint")->type, J_NULL);
    jfree(root);
    free(out);

    /* No samples at all: extremes are null, still valid JSON. */
    make_failed(f, 0, 4, "target out of reach");
    out = render(&f->in, report_json);
    root = jparse(out);
    assert_int_equal((int)jget(root, "samples")->num, 0);
    assert_int_equal(jget(jget(jget(root, "joints")->items[0], "angle"), "min")->type, J_NULL);
    jfree(root);
    free(out);
}

/* ---------------------------------------------------------------------- */
/* Table                                                                   */

static void test_table(void **state)
{
    fixture *f = *state;
    char *out = render(&f->in, report_table), *cur = out, *line;
    int i, rows_with_name[NQ] = {0};
    while ((line = next_line(&cur)) != NULL) {
        assert_true(strlen(line) <= 120);
        for (i = 0; i < NQ; i++)
            if (!strncmp(line, names[i], strlen(names[i])) && line[strlen(names[i])] == ' ')
                rows_with_name[i]++;
    }
    free(out);
    out = render(&f->in, report_table);
    assert_non_null(strstr(out, f->s.name));
    assert_non_null(strstr(out, "deg/s^2"));
    assert_non_null(strstr(out, "N*m per side"));
    assert_non_null(strstr(out, "ANGLE"));
    assert_non_null(strstr(out, "1001 samples"));
    for (i = 0; i < NQ; i++)
        assert_true(rows_with_name[i] >= 1);
    assert_null(strstr(out, "run stopped"));
    free(out);

    make_failed(f, 400, 5, "target out of reach");
    out = render(&f->in, report_table);
    assert_non_null(strstr(out, "run stopped at t = 4 s: target out of reach (joint wrist)"));
    assert_non_null(strstr(out, "FAILED"));
    free(out);
}

static void test_table_ok(void **state)
{
    fixture *f = *state;
    char *out;
    int i;
    for (i = 0; i < NQ; i++) {
        f->s.joint[i].has_angle_limits = 0;
        f->s.joint[i].has_torque_limits = 0;
    }
    summarise(f);
    out = render(&f->in, report_table);
    assert_null(strstr(out, "ANGLE"));
    assert_null(strstr(out, "TORQUE"));
    assert_non_null(strstr(out, "status    ok"));
    free(out);
}

/* ---------------------------------------------------------------------- */
/* OpenSim .mot / .sto                                                     */

static void check_storage(fixture *f, writer_fn fn, int torques)
{
    char *out = render(&f->in, fn), *cur = out, *line, *fld[64];
    long nrows = -1, ncols = -1;
    int in_deg = -1, rows = 0, i, nf;
    line = next_line(&cur);
    assert_string_equal(line, f->s.name);
    while ((line = next_line(&cur)) != NULL && strcmp(line, "endheader") != 0) {
        if (!strncmp(line, "nRows=", 6))
            nrows = strtol(line + 6, NULL, 10);
        else if (!strncmp(line, "nColumns=", 9))
            ncols = strtol(line + 9, NULL, 10);
        else if (!strncmp(line, "inDegrees=", 10))
            in_deg = !strcmp(line + 10, "yes");
    }
    assert_non_null(line);
    assert_int_equal(in_deg, !torques);
    assert_int_equal(ncols, 1 + NQ);
    line = next_line(&cur);
    nf = split(line, '\t', fld, 64);
    assert_int_equal(nf, ncols);
    assert_string_equal(fld[0], "time");
    for (i = 0; i < NQ; i++) {
        char want[64];
        snprintf(want, sizeof want, torques ? "%s_moment" : "%s", names[i]);
        assert_string_equal(fld[1 + i], want);
    }
    while ((line = next_line(&cur)) != NULL) {
        nf = split(line, '\t', fld, 64);
        assert_int_equal(nf, ncols);
        assert_close_rel(strtod(fld[0], NULL), f->r.t[rows], 1e-8);
        for (i = 0; i < NQ; i++) {
            size_t ix = (size_t)rows * NQ + i;
            assert_close_rel(strtod(fld[1 + i], NULL), torques ? f->r.tau[ix] : f->r.q[ix] * R2D,
                         1e-8);
        }
        rows++;
    }
    assert_int_equal(rows, nrows);
    assert_int_equal(rows, f->r.n);
    free(out);
}

static void test_mot(void **state)
{
    check_storage(*state, report_mot, 0);
}

static void test_sto(void **state)
{
    check_storage(*state, report_sto, 1);
}

/* ---------------------------------------------------------------------- */
/* gnuplot                                                                 */

static int have_gnuplot(void)
{
    return system("command -v gnuplot >/dev/null 2>&1") == 0;
}

/* Width and height from a PNG's IHDR chunk; 0 on a bad file. */
static int png_size(const char *path, unsigned *w, unsigned *h)
{
    unsigned char b[24];
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    FILE *fp = fopen(path, "rb");
    size_t got;
    if (!fp)
        return 0;
    got = fread(b, 1, sizeof b, fp);
    fclose(fp);
    if (got != sizeof b || memcmp(b, sig, 8) != 0 || memcmp(b + 12, "IHDR", 4) != 0)
        return 0;
    *w = (unsigned)b[16] << 24 | (unsigned)b[17] << 16 | (unsigned)b[18] << 8 | b[19];
    *h = (unsigned)b[20] << 24 | (unsigned)b[21] << 16 | (unsigned)b[22] << 8 | b[23];
    return 1;
}

/* Integer value of `if (!exists("NAME")) NAME = V` in the script. */
static long script_var(const char *script, const char *name)
{
    char pat[96];
    const char *p;
    snprintf(pat, sizeof pat, "if (!exists(\"%s\")) %s = ", name, name);
    p = strstr(script, pat);
    assert_non_null(p);
    return strtol(p + strlen(pat), NULL, 10);
}

/* Rows of datablock $NAME (comment lines excluded); times into t[] when
 * not NULL. */
static int datablock_rows(const char *script, const char *name, double *t, int max)
{
    char pat[64];
    const char *p, *e;
    int rows = 0;
    snprintf(pat, sizeof pat, "$%s << EOD\n", name);
    p = strstr(script, pat);
    assert_non_null(p);
    p += strlen(pat);
    for (;;) {
        e = strchr(p, '\n');
        assert_non_null(e);
        if (e - p == 3 && !strncmp(p, "EOD", 3))
            break;
        if (*p != '#' && e > p) {
            if (t && rows < max)
                t[rows] = strtod(p, NULL);
            rows++;
        }
        p = e + 1;
    }
    return rows;
}

static void test_gnuplot_datablock(void **state)
{
    fixture *f = *state;
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    double *t = calloc(NS, sizeof *t);
    double px, py;
    const char *p;
    int rows, k;
    report_gnuplot(&f->in, "out/fig.gp", fp);
    fclose(fp);
    rows = datablock_rows(buf, "data", t, NS);
    assert_int_equal(rows, f->r.n);
    for (k = 0; k < rows; k++)
        assert_close_rel(t[k], f->r.t[k], 1e-9);
    /* Output named after the script's path as given. */
    assert_non_null(strstr(buf, "if (!exists(\"base\")) base = \"out/fig\"\n"));
    assert_non_null(strstr(buf, "if (!exists(\"fmt\")) fmt = \"png\""));
    assert_true(script_var(buf, "width") >= 1200);
    assert_true(script_var(buf, "height") >= 900);
    /* The payload segment starts at the hand c.m. (its attachment), which
     * the report's kinematics must place where the run's endpoint is. */
    p = strstr(buf, "$payload << EOD\n");
    assert_non_null(p);
    p += strlen("$payload << EOD\n");
    assert_int_equal(sscanf(p, "%lf %lf", &px, &py), 2);
    assert_true(fabs(px - f->r.pose[0]) < 1e-5);
    assert_true(fabs(py - f->r.pose[1]) < 1e-5);
    free(t);
    free(buf);
}

/* Figure 1 gives every joint its own angle panel and torque panel: a
 * panel draws limit lines exactly when the joint has that limit, says "no
 * ... data" otherwise, and its scale holds its extremes and its limits. */
static void test_gnuplot_panels_own_limits(void **state)
{
    fixture *f = *state;
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    int i, torque;
    report_gnuplot(&f->in, "fig.gp", fp);
    fclose(fp);
    for (i = 0; i < f->r.nq; i++) {
        const eva_joint_cfg *c = &f->s.joint[i];
        for (torque = 0; torque < 2; torque++) {
            char head[96];
            const char *p, *e;
            double lo, hi;
            int has = torque ? c->has_torque_limits : c->has_angle_limits;
            const double *lim = torque ? c->torque_limits : c->angle_limits;
            const eva_range *rg = torque ? &f->sum.joint[i].torque : &f->sum.joint[i].angle;
            snprintf(head, sizeof head, "    # joint %d: %s %s ", i, names[i],
                     torque ? "torque" : "angle");
            p = strstr(buf, head);
            assert_non_null(p);
            e = strstr(p + 1, "    # joint ");
            if (!e)
                e = strstr(p, "unset multiplot");
            assert_non_null(e);
            {
                char *panel = strndup(p, (size_t)(e - p));
                const char *yr = strstr(panel, "set yrange [");
                int limits = strstr(panel, torque ? "title \"strength limits\""
                                                  : "title \"mobility limits\"") != NULL;
                int note = strstr(panel, torque ? "no strength data" : "no mobility data") != NULL;
                assert_non_null(yr);
                assert_int_equal(sscanf(yr, "set yrange [%lf:%lf]", &lo, &hi), 2);
                if (limits != has || note == has)
                    fail_msg("joint %s %s: limits drawn %d, note %d, has limits %d", names[i],
                             torque ? "torque" : "angle", limits, note, has);
                assert_true(lo <= rg->min && hi >= rg->max);
                if (has)
                    assert_true(lo <= lim[0] && hi >= lim[1]);
                free(panel);
            }
        }
    }
    free(buf);
}

/* Run gnuplot on a script in dir (cwd = dir); returns its exit status and
 * leaves its stderr in dir/gnuplot.err. */
static int run_gnuplot(const char *dir, const char *args)
{
    char cmd[1024];
    snprintf(cmd, sizeof cmd,
             "cd '%s' && env -u DISPLAY -u WAYLAND_DISPLAY -u GNUTERM gnuplot %s "
             "</dev/null >/dev/null 2>gnuplot.err",
             dir, args);
    return system(cmd);
}

static void assert_empty_file(const char *path)
{
    char *s = tu_slurp(path);
    assert_non_null(s);
    if (s[0])
        fail_msg("gnuplot said:\n%s", s);
    free(s);
}

static void test_gnuplot_renders(void **state)
{
    fixture *f = *state;
    char path[512], png[512], err[512], *script;
    unsigned w = 0, h = 0;
    eva_diag d;
    if (!have_gnuplot()) {
        fprintf(stderr, "gnuplot not on PATH: rendering not tested\n");
        skip();
    }
    /* A relative target, as a user in that directory would type it: the
     * script must name fig.png relative to where gnuplot runs. */
    snprintf(path, sizeof path, "%s/fig.gp", f->dir);
    {
        char cwd[512];
        assert_non_null(getcwd(cwd, sizeof cwd));
        assert_int_equal(chdir(f->dir), 0);
        assert_int_equal(report_write_file(&f->in, EVA_REPORT_GNUPLOT, "fig.gp", &d), 0);
        assert_int_equal(chdir(cwd), 0);
    }
    assert_int_equal(run_gnuplot(f->dir, "fig.gp"), 0);
    snprintf(err, sizeof err, "%s/gnuplot.err", f->dir);
    assert_empty_file(err);
    script = tu_slurp(path);
    snprintf(png, sizeof png, "%s/fig.png", f->dir);
    assert_true(png_size(png, &w, &h));
    assert_int_equal(w, (unsigned)script_var(script, "width"));
    assert_int_equal(h, (unsigned)script_var(script, "height"));
    assert_true(w >= 1200 && h >= 900);
    snprintf(png, sizeof png, "%s/fig-posture.png", f->dir);
    assert_true(png_size(png, &w, &h));
    assert_true(w >= 1200 && h >= 900);
    free(script);
}

static void test_gnuplot_formats_and_failure(void **state)
{
    fixture *f = *state;
    char path[512], out[512], err[512];
    struct stat st;
    eva_diag d;
    if (!have_gnuplot())
        skip();
    /* A failed run with no torque limits on the legs, svg and pdf output. */
    make_failed(f, 600, 3, "integrator failure");
    snprintf(path, sizeof path, "%s/failed.gp", f->dir);
    assert_int_equal(report_write_file(&f->in, EVA_REPORT_GNUPLOT, path, &d), 0);
    assert_int_equal(run_gnuplot(f->dir, "-e 'fmt=\"svg\"' failed.gp"), 0);
    snprintf(err, sizeof err, "%s/gnuplot.err", f->dir);
    assert_empty_file(err);
    /* The script named its output after its absolute path. */
    snprintf(out, sizeof out, "%s/failed.svg", f->dir);
    assert_int_equal(stat(out, &st), 0);
    assert_true(st.st_size > 1000);
    snprintf(out, sizeof out, "%s/failed-posture.svg", f->dir);
    assert_int_equal(stat(out, &st), 0);
    assert_int_equal(run_gnuplot(f->dir, "-e 'fmt=\"pdf\"' failed.gp"), 0);
    assert_empty_file(err);
    snprintf(out, sizeof out, "%s/failed.pdf", f->dir);
    assert_int_equal(stat(out, &st), 0);
    assert_true(st.st_size > 1000);
}

static void test_gnuplot_no_samples(void **state)
{
    fixture *f = *state;
    char path[512], png[512], err[512];
    unsigned w, h;
    eva_diag d;
    int i;
    if (!have_gnuplot())
        skip();
    /* A run that failed before its first sample, one joint without any
     * limits: the script still renders, silently. */
    make_failed(f, 0, -1, "target out of reach");
    f->s.joint[0].has_angle_limits = 0;
    summarise(f);
    snprintf(path, sizeof path, "%s/empty.gp", f->dir);
    assert_int_equal(report_write_file(&f->in, EVA_REPORT_GNUPLOT, path, &d), 0);
    {
        char *script = tu_slurp(path);
        assert_non_null(script);
        assert_int_equal(datablock_rows(script, "data", NULL, 0), 0);
        free(script);
    }
    assert_int_equal(run_gnuplot(f->dir, "empty.gp"), 0);
    snprintf(err, sizeof err, "%s/gnuplot.err", f->dir);
    assert_empty_file(err);
    snprintf(png, sizeof png, "%s/empty.png", f->dir);
    assert_true(png_size(png, &w, &h));
    snprintf(png, sizeof png, "%s/empty-posture.png", f->dir);
    assert_true(png_size(png, &w, &h));
    for (i = 0; i < NQ; i++)
        assert_int_equal(f->sum.joint[i].angle_exceeded, 0);
}

/* ---------------------------------------------------------------------- */
/* Atomic writes                                                           */

static int count_entries(const char *dir)
{
    DIR *dp = opendir(dir);
    struct dirent *e;
    int n = 0;
    assert_non_null(dp);
    while ((e = readdir(dp)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            n++;
    closedir(dp);
    return n;
}

static void test_write_file_kinds(void **state)
{
    fixture *f = *state;
    static const eva_report_kind kinds[] = {EVA_REPORT_TABLE, EVA_REPORT_CSV, EVA_REPORT_JSON,
                                            EVA_REPORT_GNUPLOT, EVA_REPORT_MOT, EVA_REPORT_STO};
    static const writer_fn fns[] = {report_table, report_csv, report_json, NULL, report_mot,
                                    report_sto};
    char path[512];
    eva_diag d;
    int i;
    for (i = 0; i < 6; i++) {
        char *got, *want;
        snprintf(path, sizeof path, "%s/out%d", f->dir, i);
        assert_int_equal(report_write_file(&f->in, kinds[i], path, &d), 0);
        got = tu_slurp(path);
        assert_non_null(got);
        assert_true(strlen(got) > 100);
        if (fns[i]) {
            want = render(&f->in, fns[i]);
            assert_string_equal(got, want);
            free(want);
        }
        free(got);
    }
    /* Only the six files, no temporaries. */
    assert_int_equal(count_entries(f->dir), 6);
}

static void test_write_file_missing_dir(void **state)
{
    fixture *f = *state;
    char path[512], sub[512];
    struct stat st;
    eva_diag d;
    snprintf(sub, sizeof sub, "%s/no-such-dir", f->dir);
    snprintf(path, sizeof path, "%.400s/out.csv", sub);
    eva_diag_clear(&d);
    assert_int_equal(report_write_file(&f->in, EVA_REPORT_CSV, path, &d), -1);
    assert_true(d.msg[0] != '\0');
    assert_int_not_equal(stat(path, &st), 0);
    assert_int_not_equal(stat(sub, &st), 0);
    assert_int_equal(count_entries(f->dir), 0);
}

static void test_write_file_fails_midway(void **state)
{
    fixture *f = *state;
    char path[512];
    char *old;
    pid_t pid;
    int status;
    FILE *fp;
    snprintf(path, sizeof path, "%s/run.csv", f->dir);
    fp = fopen(path, "w");
    assert_non_null(fp);
    fputs("previous contents\n", fp);
    fclose(fp);
    /* In a child, cap the file size far below the CSV's: the writes fail
     * part-way (EFBIG), the target must keep its old contents and no
     * temporary may be left behind. */
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        struct rlimit rl = {4096, 4096};
        eva_diag d;
        int rc;
        signal(SIGXFSZ, SIG_IGN);
        if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
            _exit(3);
        rc = report_write_file(&f->in, EVA_REPORT_CSV, path, &d);
        _exit(rc == -1 && d.msg[0] ? 0 : 1);
    }
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
    old = tu_slurp(path);
    assert_non_null(old);
    assert_string_equal(old, "previous contents\n");
    free(old);
    assert_int_equal(count_entries(f->dir), 1);
}

/* The one name -> kind table: every kind once, in enum order, with a run
 * option and a script command; no option, command or ending twice. */
static void test_format_table(void **state)
{
    int i, j;
    (void)state;
    assert_int_equal(report_nformats, EVA_REPORT_HTML + 1);
    for (i = 0; i < report_nformats; i++) {
        const eva_report_format *f = &report_formats[i];
        assert_int_equal(f->kind, i);
        assert_non_null(f->opt);
        assert_non_null(f->cmd);
        assert_non_null(f->help);
        /* the run option is the script command with "--" before it */
        assert_true(strncmp(f->opt, "--", 2) == 0 && strcmp(f->opt + 2, f->cmd) == 0);
        assert_true(f->takes_file || f->ext[0] == '\0');
        for (j = 0; j < i; j++) {
            const eva_report_format *g = &report_formats[j];
            assert_string_not_equal(f->opt, g->opt);
            assert_string_not_equal(f->cmd, g->cmd);
            if (f->ext[0])
                assert_string_not_equal(f->ext, g->ext);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_csv_header_exact, setup, teardown),
        cmocka_unit_test_setup_teardown(test_csv_rows_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(test_csv_failed_keeps_samples, setup, teardown),
        cmocka_unit_test_setup_teardown(test_json_structure, setup, teardown),
        cmocka_unit_test_setup_teardown(test_json_failure_and_escaping, setup, teardown),
        cmocka_unit_test_setup_teardown(test_table, setup, teardown),
        cmocka_unit_test_setup_teardown(test_table_ok, setup, teardown),
        cmocka_unit_test_setup_teardown(test_mot, setup, teardown),
        cmocka_unit_test_setup_teardown(test_sto, setup, teardown),
        cmocka_unit_test_setup_teardown(test_gnuplot_datablock, setup, teardown),
        cmocka_unit_test_setup_teardown(test_gnuplot_panels_own_limits, setup, teardown),
        cmocka_unit_test_setup_teardown(test_gnuplot_renders, setup, teardown),
        cmocka_unit_test_setup_teardown(test_gnuplot_formats_and_failure, setup, teardown),
        cmocka_unit_test_setup_teardown(test_gnuplot_no_samples, setup, teardown),
        cmocka_unit_test(test_format_table),
        cmocka_unit_test_setup_teardown(test_write_file_kinds, setup, teardown),
        cmocka_unit_test_setup_teardown(test_write_file_missing_dir, setup, teardown),
        cmocka_unit_test_setup_teardown(test_write_file_fails_midway, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_session.c — the session layer: load/set/run/undo/redo/save/export,
 * every scripted-session command (scripts as a whole: test_cli_script.c).
 * Runs with cwd = tests/ (presets at ../presets/). */
#define _GNU_SOURCE
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "evadyn.h"
#include "session.h"
#include "testutil.h"
#include "scratch.h"
#include "json_read.h"

#define FIXED "../presets/sts63-fixed.eva"
#define COMPLIANT "../presets/sts63-compliant.eva"

#define assert_double_equal(a, b, tol)                                                    \
    do {                                                                                 \
        double a_ = (a), b_ = (b);                                                       \
        if (!(fabs(a_ - b_) <= (tol)))                                                   \
            fail_msg("%s = %.17g, expected %.17g", #a, a_, b_);                          \
    } while (0)

static eva_session *loaded(const char *path)
{
    eva_diag d;
    eva_session *s = ses_new();
    assert_non_null(s);
    if (ses_load(s, path, &d) != 0)
        fail_msg("cannot load %s: %s", path, d.msg);
    return s;
}

/* Run a command, capture what it prints. Returns the command's status. */
static int cmd(eva_session *s, const char *line, char **out, eva_diag *d)
{
    size_t len = 0;
    FILE *mem;
    int rc;
    *out = NULL;
    mem = open_memstream(out, &len);
    assert_non_null(mem);
    rc = ses_command(s, line, mem, d);
    fclose(mem);
    return rc;
}

/* Command that must succeed (status 0); returns its output (free it). */
static char *ok(eva_session *s, const char *line)
{
    char *out;
    eva_diag d;
    int rc = cmd(s, line, &out, &d);
    if (rc != 0)
        fail_msg("'%s' returned %d: %s", line, rc, d.msg);
    return out;
}

/* Command that must fail (-1); returns the diagnostic message. */
static void fails(eva_session *s, const char *line, const char *msg_part)
{
    char *out;
    eva_diag d;
    int rc = cmd(s, line, &out, &d);
    free(out);
    if (rc != -1)
        fail_msg("'%s' returned %d, expected -1", line, rc);
    if (msg_part && !strstr(d.msg, msg_part))
        fail_msg("'%s': message '%s' lacks '%s'", line, d.msg, msg_part);
}

/* A copy of a preset in the temp dir, its model named by absolute path. */
static void copy_preset(const char *preset, const char *name, char *out, size_t n)
{
    char model[PATH_MAX], set[PATH_MAX + 32];
    eva_session *s = loaded(preset);
    char *o;
    assert_non_null(realpath("../presets/astronaut.sd", model));
    snprintf(set, sizeof set, "set model.file %s", model);
    free(ok(s, set));
    scratch_path(out, n, name);
    snprintf(set, sizeof set, "save %s", out);
    o = ok(s, set);
    free(o);
    ses_free(s);
}

/* ---- load, set, undo, redo ------------------------------------------- */

static void test_load(void **state)
{
    eva_session *s = ses_new();
    eva_diag d;
    (void)state;
    assert_false(s->loaded);
    assert_int_equal(ses_load(s, "no-such-file.eva", &d), -1);
    assert_false(s->loaded);
    assert_non_null(strstr(d.file, "no-such-file.eva"));
    assert_int_equal(ses_load(s, FIXED, &d), 0);
    assert_true(s->loaded);
    assert_int_equal(s->scn.njoint, s->model.nq);
    assert_true(s->scn.njoint >= 3);
    assert_false(ses_dirty(s));
    assert_false(ses_can_undo(s));
    assert_false(ses_can_redo(s));
    assert_false(s->have_result);
    ses_free(s);
}

static void test_set_undo_exact(void **state)
{
    eva_session *s = loaded(FIXED);
    eva_scenario *before = malloc(sizeof *before);
    eva_diag d;
    (void)state;
    *before = s->scn;
    assert_int_equal(ses_set(s, "trajectory.radius", "0.1", &d), 0);
    assert_int_equal(ses_set(s, "joint.elbow.start", "110", &d), 0);
    assert_double_equal(s->scn.traj.radius, 0.1, 0);
    assert_true(ses_dirty(s));
    assert_int_equal(ses_undo(s, &d), 0);
    assert_int_equal(ses_undo(s, &d), 0);
    /* the exact value, byte for byte */
    assert_memory_equal(&s->scn, before, sizeof *before);
    assert_false(ses_dirty(s));
    assert_int_equal(ses_undo(s, &d), -1);
    assert_non_null(strstr(d.msg, "nothing to undo"));
    /* redo re-applies both */
    assert_int_equal(ses_redo(s, &d), 0);
    assert_int_equal(ses_redo(s, &d), 0);
    assert_double_equal(s->scn.traj.radius, 0.1, 0);
    assert_double_equal(s->scn.joint[scn_find_joint(&s->scn, "elbow")].start, 110, 0);
    assert_int_equal(ses_redo(s, &d), -1);
    /* a new edit after undo drops the redo states */
    assert_int_equal(ses_undo(s, &d), 0);
    assert_int_equal(ses_set(s, "trajectory.period", "12", &d), 0);
    assert_false(ses_can_redo(s));
    free(before);
    ses_free(s);
}

static void test_set_error_changes_nothing(void **state)
{
    eva_session *s = loaded(FIXED);
    eva_scenario *before = malloc(sizeof *before);
    eva_diag d;
    unsigned long gen = s->gen;
    (void)state;
    *before = s->scn;
    assert_int_equal(ses_set(s, "trajectory.radius", "-1", &d), -1);
    assert_int_equal(ses_set(s, "trajectory.radius", "abc", &d), -1);
    assert_int_equal(ses_set(s, "no.such_key", "1", &d), -1);
    assert_int_equal(ses_set(s, "joint.elbow.mode", "wobbly", &d), -1);
    assert_int_equal(ses_set(s, "model.file", "no-such-model.sd", &d), -1);
    assert_int_equal(ses_set(s, "model.endpoint", "nobody", &d), -1);
    assert_memory_equal(&s->scn, before, sizeof *before);
    assert_int_equal(s->gen, gen);
    assert_false(ses_can_undo(s));
    assert_false(ses_dirty(s));
    free(before);
    ses_free(s);
}

/* ses_replace: several keys in one edit, one undo step back to the exact
 * value; a state that does not check (a path without segments, a missing
 * model) changes nothing. */
static void test_replace_is_one_edit(void **state)
{
    eva_session *s = loaded(FIXED);
    eva_scenario *before = malloc(sizeof *before), *c = malloc(sizeof *c);
    eva_diag d;
    unsigned long gen;
    int h0 = s->hpos;
    (void)state;
    *before = s->scn;
    *c = s->scn;
    c->traj.radius = 0.1;
    c->traj.period = 12;
    assert_int_equal(ses_replace(s, c, &d), 0);
    assert_int_equal(s->hpos, h0 + 1);
    assert_double_equal(s->scn.traj.radius, 0.1, 0);
    assert_double_equal(s->scn.traj.period, 12, 0);
    assert_true(ses_dirty(s));
    assert_int_equal(ses_undo(s, &d), 0);
    assert_memory_equal(&s->scn, before, sizeof *before);
    gen = s->gen;
    *c = s->scn;
    c->traj.shape = EVA_SHAPE_PATH; /* no [segment.1] */
    assert_int_equal(ses_replace(s, c, &d), -1);
    assert_non_null(strstr(d.msg, "segment"));
    *c = s->scn;
    snprintf(c->model_file, sizeof c->model_file, "no-such-model.sd");
    assert_int_equal(ses_replace(s, c, &d), -1);
    assert_memory_equal(&s->scn, before, sizeof *before);
    assert_int_equal(s->gen, gen);
    assert_int_equal(s->hpos, h0);
    free(before);
    free(c);
    ses_free(s);
}

static void test_history_bound(void **state)
{
    eva_session *s = loaded(FIXED);
    eva_diag d;
    char v[32];
    int i, undos = 0;
    (void)state;
    for (i = 1; i <= SES_HISTORY + 50; i++) {
        snprintf(v, sizeof v, "%d", 5 + i);
        assert_int_equal(ses_set(s, "trajectory.period", v, &d), 0);
    }
    while (ses_undo(s, &d) == 0)
        undos++;
    assert_int_equal(undos, SES_HISTORY - 1);
    /* the oldest state kept is the one SES_HISTORY-1 edits back */
    snprintf(v, sizeof v, "%d", 5 + 50 + 1);
    assert_double_equal(s->scn.traj.period, atof(v), 0);
    /* the loaded state was dropped, so nothing here is "as saved" */
    assert_true(ses_dirty(s));
    ses_free(s);
}

/* ---- runs --------------------------------------------------------------- */

static double max_dist_from_start(const eva_result *r)
{
    double m = 0;
    int k;
    for (k = 0; k < r->n; k++) {
        double dx = r->pose[k * 3] - r->pose[0], dy = r->pose[k * 3 + 1] - r->pose[1];
        double dd = sqrt(dx * dx + dy * dy);
        if (dd > m)
            m = dd;
    }
    return m;
}

static void test_run_and_radius(void **state)
{
    eva_session *s = loaded(FIXED);
    eva_diag d;
    int k, i;
    (void)state;
    assert_int_equal(ses_run(s, &d), 0);
    assert_int_equal(s->run_state, EVA_OUTCOME_OK);
    assert_true(ses_result_current(s));
    assert_true(s->res.n > 10);
    assert_true(s->run_ms >= 0);
    /* the hand goes round a circle: farthest from the start is a diameter */
    assert_true(fabs(max_dist_from_start(&s->res) - 2 * s->scn.traj.radius) < 1e-6);
    assert_int_equal(ses_set(s, "trajectory.radius", "0.05", &d), 0);
    assert_false(ses_result_current(s));
    assert_int_equal(ses_run(s, &d), 0);
    assert_true(fabs(max_dist_from_start(&s->res) - 0.1) < 1e-6);
    /* radius 0: the endpoint stays put and no joint moves */
    assert_int_equal(ses_set(s, "trajectory.radius", "0", &d), 0);
    assert_int_equal(ses_run(s, &d), 0);
    assert_true(max_dist_from_start(&s->res) < 1e-9);
    for (k = 0; k < s->res.n; k++)
        for (i = 0; i < s->res.nq; i++)
            assert_true(fabs(s->res.qd[k * s->res.nq + i]) < 1e-9);
    ses_free(s);
}

static void test_run_failure_keeps_partial(void **state)
{
    eva_session *s = loaded(FIXED);
    eva_diag d;
    (void)state;
    /* a 2 m circle is far beyond an arm's reach */
    assert_int_equal(ses_set(s, "trajectory.radius", "1", &d), 0);
    assert_int_equal(ses_run(s, &d), 1);
    assert_int_equal(s->run_state, EVA_OUTCOME_FAILED);
    assert_true(s->res.failed);
    assert_true(s->have_result);
    assert_true(ses_result_current(s));
    assert_true(s->res.t[s->res.n - 1] < s->res.duration);
    assert_non_null(strstr(d.msg, "simulation failed at t="));
    /* ensure_run does not run again, it reports the same outcome */
    {
        unsigned long serial = s->res_serial;
        assert_int_equal(ses_ensure_run(s, &d), 1);
        assert_int_equal(s->res_serial, serial);
    }
    ses_free(s);
}

static void test_bad_input_keeps_last_good(void **state)
{
    eva_session *s = loaded(FIXED);
    eva_diag d;
    unsigned long serial;
    double r0;
    (void)state;
    assert_int_equal(ses_run(s, &d), 0);
    serial = s->res_serial;
    r0 = s->res_scn.traj.radius;
    /* two driven joints cannot make the hand follow a path */
    assert_int_equal(ses_set(s, "joint.wrist.mode", "fixed", &d), 0);
    assert_int_equal(ses_set(s, "trajectory.radius", "0.1", &d), 0);
    assert_int_equal(ses_run(s, &d), -1);
    assert_int_equal(s->run_state, EVA_OUTCOME_INVALID);
    assert_true(s->run_err.msg[0] != '\0');
    assert_true(s->have_result);
    assert_int_equal(s->res_serial, serial);
    assert_double_equal(s->res_scn.traj.radius, r0, 0);
    assert_false(ses_result_current(s));
    /* undoing the bad edit makes it runnable again */
    assert_int_equal(ses_undo(s, &d), 0);
    assert_int_equal(ses_undo(s, &d), 0);
    assert_int_equal(ses_ensure_run(s, &d), 0);
    ses_free(s);
}

static void test_compliant_runs(void **state)
{
    eva_session *s = loaded(COMPLIANT);
    eva_diag d;
    (void)state;
    assert_int_equal(ses_run(s, &d), 0);
    assert_true(s->res.compliant);
    assert_int_equal(s->sum.nq, s->scn.njoint);
    ses_free(s);
}

/* ---- save / load ----------------------------------------------------------- */

static void test_save_load_roundtrip(void **state)
{
    char path[PATH_MAX], line[PATH_MAX + 16];
    eva_session *s, *t;
    eva_diag d;
    char *text;
    int i;
    (void)state;
    copy_preset(FIXED, "copy.eva", path, sizeof path);
    s = loaded(path);
    free(ok(s, "set trajectory.radius 0.12"));
    free(ok(s, "set joint.elbow.start=115"));
    free(ok(s, "set joint.hip.mode compliant"));
    free(ok(s, "set joint.hip.stiffness 200"));
    free(ok(s, "set joint.hip.damping 20"));
    free(ok(s, "set joint.knee.torque_limits -80 80"));
    free(ok(s, "set scenario.name \"round trip\""));
    assert_true(ses_dirty(s));
    assert_int_equal(ses_save(s, NULL, &d), 0);
    assert_false(ses_dirty(s));
    /* comments of the original file survive */
    text = tu_slurp(path);
    assert_non_null(text);
    assert_non_null(strstr(text, "# deg, plantarflexion (study)"));
    free(text);
    t = loaded(path);
    for (i = 0; i < scn_nkeys; i++) {
        char k[160], a[EVA_LINE_MAX], b[EVA_LINE_MAX];
        if (scn_sections[scn_keys[i].sec].kind != SCN_PLAIN)
            continue;
        scn_key_name(&scn_keys[i], NULL, k, sizeof k);
        assert_int_equal(scn_get(&s->scn, k, a, sizeof a), 0);
        assert_int_equal(scn_get(&t->scn, k, b, sizeof b), 0);
        assert_string_equal(a, b);
    }
    assert_int_equal(t->scn.njoint, s->scn.njoint);
    for (i = 0; i < s->scn.njoint; i++) {
        static const char *const jk[] = { "body", "start", "mode", "stiffness", "damping",
                                          "rest", "angle_limits", "torque_limits" };
        size_t k;
        for (k = 0; k < sizeof jk / sizeof jk[0]; k++) {
            char key[80], a[EVA_LINE_MAX], b[EVA_LINE_MAX];
            snprintf(key, sizeof key, "joint.%s.%s", s->scn.joint[i].name, jk[k]);
            assert_int_equal(scn_get(&s->scn, key, a, sizeof a), 0);
            assert_int_equal(scn_get(&t->scn, key, b, sizeof b), 0);
            assert_string_equal(a, b);
        }
    }
    assert_string_equal(t->scn.name, "round trip");
    /* "save FILE" writes a copy and keeps the session's own file */
    free(ok(s, "set trajectory.period 11"));
    scratch_path(line, sizeof line, "other.eva");
    {
        char c[PATH_MAX + 40];
        snprintf(c, sizeof c, "save %s", line);
        free(ok(s, c));
    }
    assert_true(ses_dirty(s));
    assert_string_equal(s->path, path);
    ses_free(t);
    t = loaded(line);
    assert_double_equal(t->scn.traj.period, 11, 0);
    ses_free(t);
    ses_free(s);
}

/* ---- the scenario as written ------------------------------------------------ */

/* Joints out of model order and pins without a section: loading, setting,
 * undo and save keep the file's order and text (the coordinates are the
 * task's), and the run's columns follow the model. */
static void test_file_order_kept(void **state)
{
    char path[PATH_MAX], model[PATH_MAX], text[PATH_MAX + 1024], *saved, *out;
    eva_session *s;
    eva_diag d;
    FILE *f;
    (void)state;
    assert_non_null(realpath("../presets/astronaut.sd", model));
    snprintf(text, sizeof text,
             "[model]\nfile = %s\nendpoint = hand\nbilateral = yes\n"
             "[trajectory]\nradius = 0.15  # m\nperiod = 10\n[output]\nstep = 0.1\n"
             "[joint.wrist]\nbody = hand\nmode = driven\n"
             "[joint.elbow]\nbody = forearm\nstart = 125\nmode = driven\n"
             "[joint.shoulder]\nbody = upperarm\nstart = 20\nmode = driven\n"
             "angle_limits = 0 180\n"
             "[joint.hip]\nbody = trunk\nstart = -53.5\n",
             model);
    scratch_path(path, sizeof path, "order.eva");
    f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    s = loaded(path);
    /* as written: four joints in file order; the task has all six pins */
    assert_int_equal(s->scn.njoint, 4);
    assert_string_equal(s->scn.joint[0].name, "wrist");
    assert_string_equal(s->scn.joint[3].name, "hip");
    assert_int_equal(s->task.nq, 6);
    assert_string_equal(s->task.joint[0].name, "shank"); /* pins named after their body */
    assert_int_equal(s->task.joint[0].scn_joint, -1);
    assert_string_equal(s->task.joint[5].name, "wrist");
    assert_int_equal(s->task.joint[5].scn_joint, 0);
    /* save after load gives the file back */
    assert_int_equal(ses_save(s, NULL, &d), 0);
    saved = tu_slurp(path);
    assert_string_equal(saved, text);
    free(saved);
    /* a pin without a section has its keys at their defaults; others do not exist */
    out = ok(s, "get joint.shank.start");
    assert_string_equal(out, "joint.shank.start = 0\n");
    free(out);
    fails(s, "get joint.foo.start", "unknown key");
    /* the run's columns are the model's coordinates */
    assert_true(ses_run(s, &d) >= 0);
    assert_int_equal(s->res.nq, 6);
    assert_string_equal(s->res_task.joint[3].name, "shoulder");
    assert_true(isfinite(s->sum.joint[3].angle_margin)); /* the shoulder's limits, there */
    assert_true(isnan(s->sum.joint[5].angle_margin));    /* the wrist has none */
    /* a set on a joint keeps the order; on a pin without a section appends it */
    free(ok(s, "set joint.elbow.start 120"));
    assert_string_equal(s->scn.joint[1].name, "elbow");
    free(ok(s, "set joint.thigh.start 5"));
    assert_int_equal(s->scn.njoint, 5);
    assert_string_equal(s->scn.joint[4].name, "thigh");
    assert_int_equal(s->task.joint[1].scn_joint, 4);
    out = scn_format(&s->scn, s->text);
    assert_int_equal(strncmp(out, text, strlen("[model]")), 0);
    assert_non_null(strstr(out, "[joint.thigh]"));
    free(out);
    /* undo twice: the file as loaded, byte for byte */
    assert_int_equal(ses_undo(s, &d), 0);
    assert_int_equal(ses_undo(s, &d), 0);
    assert_int_equal(s->scn.njoint, 4);
    assert_int_equal(s->task.joint[1].scn_joint, -1);
    out = scn_format(&s->scn, s->text);
    assert_string_equal(out, text);
    free(out);
    assert_false(ses_dirty(s));
    ses_free(s);
}

/* ---- commands ---------------------------------------------------------------- */

static void test_commands(void **state)
{
    eva_session *s = ses_new();
    char *out, path[PATH_MAX], line[PATH_MAX + 32];
    char *text;
    jv *root;
    eva_diag d;
    (void)state;
    /* blank lines and comments */
    out = ok(s, "");
    assert_true(!out || !*out);
    free(out);
    free(ok(s, "   # a comment"));
    free(ok(s, "\t"));
    /* help lists every command */
    out = ok(s, "help");
    assert_non_null(strstr(out, "load FILE"));
    assert_non_null(strstr(out, "gnuplot FILE"));
    assert_non_null(strstr(out, "undo"));
    free(out);
    /* nothing loaded yet */
    fails(s, "run", "no scenario loaded");
    fails(s, "table", "no scenario loaded");
    fails(s, "load", "needs a FILE");
    fails(s, "load nowhere.eva", "cannot open");
    free(ok(s, "load " FIXED "   # trailing comment"));
    /* get / set */
    out = ok(s, "get trajectory.radius");
    assert_string_equal(out, "trajectory.radius = 0.15\n");
    free(out);
    free(ok(s, "set trajectory.radius 0.1"));
    free(ok(s, "set trajectory.period=12"));
    free(ok(s, "set trajectory.revolutions = 2"));
    out = ok(s, "get trajectory.radius");
    assert_string_equal(out, "trajectory.radius = 0.1\n");
    free(out);
    out = ok(s, "get trajectory.revolutions");
    assert_string_equal(out, "trajectory.revolutions = 2\n");
    free(out);
    free(ok(s, "set joint.knee.torque_limits="));
    out = ok(s, "get joint.knee.torque_limits");
    assert_string_equal(out, "joint.knee.torque_limits = \n");
    free(out);
    fails(s, "set trajectory.radius", "needs a value");
    fails(s, "set", "set needs KEY VALUE");
    fails(s, "set trajectory.radius -3", "trajectory.radius");
    fails(s, "get", "needs a KEY");
    fails(s, "get no.such", "unknown key");
    /* undo / redo */
    free(ok(s, "undo"));
    out = ok(s, "get joint.knee.torque_limits");
    assert_string_equal(out, "joint.knee.torque_limits = \n");
    free(out);
    free(ok(s, "undo"));
    free(ok(s, "undo"));
    free(ok(s, "undo"));
    fails(s, "undo", "nothing to undo");
    free(ok(s, "redo"));
    out = ok(s, "get trajectory.radius");
    assert_string_equal(out, "trajectory.radius = 0.1\n");
    free(out);
    fails(s, "undo now", "takes no argument");
    /* table runs first when needed */
    assert_false(ses_result_current(s));
    out = ok(s, "table");
    assert_true(ses_result_current(s));
    assert_non_null(strstr(out, "elbow"));
    assert_non_null(strstr(out, "wrist"));
    free(out);
    /* run prints a status line */
    out = ok(s, "run");
    assert_true(strncmp(out, "run: ", 5) == 0);
    free(out);
    fails(s, "run fast", "takes no argument");
    /* csv/json to standard output */
    out = ok(s, "csv -");
    assert_true(strncmp(out, "t_s,", 4) == 0);
    free(out);
    out = ok(s, "json -");
    root = jparse(out);
    assert_int_equal(jget(root, "status")->type, J_STR);
    assert_int_equal(jget(root, "failure")->type, J_NULL);
    assert_int_equal(jget(root, "joints")->n, s->model.nq);
    jfree(root);
    free(out);
    fails(s, "csv", "needs a FILE");
    fails(s, "gnuplot -", "needs a FILE");
    /* files */
    scratch_path(path, sizeof path, "out.csv");
    snprintf(line, sizeof line, "csv %s", path);
    free(ok(s, line));
    text = tu_slurp(path);
    assert_non_null(text);
    assert_true(strncmp(text, "t_s,", 4) == 0);
    free(text);
    scratch_path(path, sizeof path, "out.json");
    snprintf(line, sizeof line, "json %s", path);
    free(ok(s, line));
    text = tu_slurp(path);
    assert_non_null(text);
    root = jparse(text);
    assert_int_equal(jget(root, "joints")->type, J_ARR);
    assert_int_equal((int)jget(root, "samples")->num, s->res.n);
    jfree(root);
    free(text);
    scratch_path(path, sizeof path, "out.gp");
    snprintf(line, sizeof line, "gnuplot %s", path);
    free(ok(s, line));
    text = tu_slurp(path);
    assert_non_null(text);
    assert_non_null(strstr(text, "plot"));
    free(text);
    scratch_path(path, sizeof path, "out.mot");
    snprintf(line, sizeof line, "mot %s", path);
    free(ok(s, line));
    text = tu_slurp(path);
    assert_non_null(text);
    free(text);
    scratch_path(path, sizeof path, "out.sto");
    snprintf(line, sizeof line, "sto %s", path);
    free(ok(s, line));
    text = tu_slurp(path);
    assert_non_null(text);
    free(text);
    fails(s, "csv /no/such/dir/x.csv", NULL);
    /* save */
    scratch_path(path, sizeof path, "saved.eva");
    snprintf(line, sizeof line, "save %s", path);
    free(ok(s, line));
    text = tu_slurp(path);
    assert_non_null(text);
    assert_non_null(strstr(text, "radius = 0.1"));
    free(text);
    /* a copy saved in another directory still finds its model */
    snprintf(line, sizeof line, "load %s", path);
    free(ok(s, line));
    out = ok(s, "run");
    assert_true(strncmp(out, "run: ", 5) == 0);
    free(out);
    /* unknown */
    fails(s, "frobnicate", "unknown command 'frobnicate'");
    (void)d;
    ses_free(s);
}

static void test_failure_command_status(void **state)
{
    eva_session *s = loaded(FIXED);
    char *out;
    eva_diag d;
    jv *root;
    (void)state;
    free(ok(s, "set trajectory.radius 1"));
    assert_int_equal(cmd(s, "run", &out, &d), 1);
    assert_true(strncmp(out, "run: failed", 11) == 0);
    assert_non_null(strstr(d.msg, "simulation failed"));
    free(out);
    /* reports of the partial run are still written */
    assert_int_equal(cmd(s, "json -", &out, &d), 1);
    root = jparse(out);
    assert_string_equal(jget(root, "status")->str, "failed");
    assert_int_equal(jget(root, "failure")->type, J_OBJ);
    assert_int_equal((int)jget(root, "samples")->num, s->res.n);
    jfree(root);
    free(out);
    /* a run that cannot start is an error */
    free(ok(s, "set trajectory.radius 0.1"));
    free(ok(s, "set joint.wrist.mode fixed"));
    assert_int_equal(cmd(s, "table", &out, &d), -1);
    free(out);
    ses_free(s);
}

/* Edits kept on a signal: beside the scenario, or when that cannot be
 * written (here a name too long for the directory) under
 * $XDG_STATE_HOME/evadyn/, a file that loads as the edited scenario. */
static void test_recovery_fallback(void **state)
{
    char name[300], path[PATH_MAX], state_home[PATH_MAX], where[EVA_PATH_MAX + 16];
    char cmd[2 * PATH_MAX];
    eva_session *s, *back;
    eva_diag d;
    (void)state;
    memset(name, 'n', 250);
    strcpy(name + 250, ".eva"); /* 254 bytes: NAME.recover does not fit NAME_MAX */
    snprintf(path, sizeof path, "%s/%s", scratch_dir(), name);
    snprintf(cmd, sizeof cmd, "sed 's|^file = astronaut.sd|file = %s/../presets/astronaut.sd|' %s > '%s'",
             getcwd(state_home, sizeof state_home), FIXED, path);
    assert_int_equal(system(cmd), 0);
    scratch_path(state_home, sizeof state_home, "state");
    setenv("XDG_STATE_HOME", state_home, 1);
    s = loaded(path);
    assert_int_equal(ses_set(s, "trajectory.radius", "0.07", &d), 0);
    assert_int_equal(ses_save_recovery(s, where, sizeof where, &d), 0);
    assert_true(strncmp(where, state_home, strlen(state_home)) == 0);
    assert_non_null(strstr(where, "/evadyn/"));
    back = loaded(where);
    assert_true(back->scn.traj.radius == 0.07);
    ses_free(back);
    /* a short name goes beside the scenario */
    scratch_path(path, sizeof path, "short.eva");
    assert_int_equal(ses_save(s, path, &d), 0);
    ses_free(s);
    s = loaded(path);
    assert_int_equal(ses_set(s, "trajectory.radius", "0.08", &d), 0);
    assert_int_equal(ses_save_recovery(s, where, sizeof where, &d), 0);
    assert_non_null(strstr(where, "short.eva.recover"));
    ses_free(s);
    unsetenv("XDG_STATE_HOME");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_load),
        cmocka_unit_test(test_set_undo_exact),
        cmocka_unit_test(test_set_error_changes_nothing),
        cmocka_unit_test(test_replace_is_one_edit),
        cmocka_unit_test(test_history_bound),
        cmocka_unit_test(test_run_and_radius),
        cmocka_unit_test(test_run_failure_keeps_partial),
        cmocka_unit_test(test_bad_input_keeps_last_good),
        cmocka_unit_test(test_compliant_runs),
        cmocka_unit_test(test_save_load_roundtrip),
        cmocka_unit_test(test_file_order_kept),
        cmocka_unit_test(test_commands),
        cmocka_unit_test(test_failure_command_status),
        cmocka_unit_test(test_recovery_fallback),
    };
    return cmocka_run_group_tests(tests, scratch_setup, scratch_teardown);
}

/* session.c — load/set/run/undo/save shared by `evadyn script` and the
 * explorer. */
#define _POSIX_C_SOURCE 200809L
#include "session.h"

#include <assert.h>
#include <ctype.h>
#include <limits.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "fileio.h"
#include "load.h"
#include "text.h"

const char ses_help_text[] =
    "load FILE           read a scenario (.eva) and its model\n"
    "set KEY VALUE       change a key (also KEY=VALUE), e.g. set trajectory.radius 0.1\n"
    "get KEY             print a key's current value\n"
    "run                 run the simulation and print its status\n"
    "table               print the summary table\n"
    "csv FILE|-          write the time series (CSV)\n"
    "json FILE|-         write the summary (JSON)\n"
    "gnuplot FILE        write a self-contained gnuplot script\n"
    "mot FILE|-          write an OpenSim motion file (joint angles)\n"
    "sto FILE|-          write an OpenSim storage file (joint torques)\n"
    "report FILE|-       write a self-contained HTML page for a review\n"
    "save [FILE]         save the scenario (own file, or a copy to FILE)\n"
    "undo                undo the last change\n"
    "redo                redo what undo undid\n"
    "help                this list\n";

double ses_now_ms(void)
{
    return 1e3 * txt_clock_s();
}

eva_session *ses_new(void)
{
    eva_session *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->hist = calloc(SES_HISTORY, sizeof *s->hist);
    s->hgen = calloc(SES_HISTORY, sizeof *s->hgen);
    s->sd = sim_data_new();
    if (!s->hist || !s->hgen || !s->sd) {
        free(s->hist);
        free(s->hgen);
        sim_data_free(s->sd);
        free(s);
        return NULL;
    }
    sim_result_init(&s->res);
    s->run_state = EVA_OUTCOME_NONE;
    sim_result_init(&s->work);
    scn_defaults(&s->scn);
    s->saved_pos = -1;
    return s;
}

void ses_free(eva_session *s)
{
    if (!s)
        return;
    sim_result_free(&s->res);
    sim_result_free(&s->work);
    sim_data_free(s->sd);
    free(s->text);
    free(s->hist);
    free(s->hgen);
    free(s);
}

/* The current scenario's joints on its model (it was resolved against it). */
static void compile_current(eva_session *s)
{
    eva_diag d;
    if (scn_compile_joints(&s->scn, &s->model, &s->task, &d) != 0)
        assert(!"a resolved scenario's joints compile");
}

static int need_loaded(const eva_session *s, eva_diag *d)
{
    if (s->loaded)
        return 0;
    return eva_diag_set(d, NULL, 0, 0, "no scenario loaded; start with 'load FILE'");
}

int ses_load(eva_session *s, const char *path, eva_diag *d)
{
    eva_scenario *scn = malloc(sizeof *scn);
    eva_model *m = malloc(sizeof *m);
    char *text = NULL;
    if (!scn || !m) {
        free(scn);
        free(m);
        return eva_diag_set(d, path, 0, 0, "out of memory");
    }
    if (strlen(path) >= sizeof s->path) {
        free(scn);
        free(m);
        return eva_diag_set(d, NULL, 0, 0, "scenario path is too long");
    }
    if (eva_load(path, NULL, 0, scn, &text, m, d) != 0) {
        free(scn);
        free(m);
        free(text);
        return -1;
    }
    s->scn = *scn;
    s->model = *m;
    compile_current(s);
    free(scn);
    free(m);
    free(s->text);
    s->text = text;
    snprintf(s->path, sizeof s->path, "%s", path);
    s->loaded = 1;
    s->gen = ++s->next_gen;
    s->load_gen++;
    s->hist[0] = s->scn;
    s->hgen[0] = s->gen;
    s->hcount = 1;
    s->hpos = 0;
    s->saved_pos = 0;
    s->have_result = 0;
    s->res_gen = 0;
    s->run_state = EVA_OUTCOME_NONE;
    s->run_gen = 0;
    s->run_ms = 0;
    eva_diag_clear(&s->run_err);
    return 0;
}

/* Another model file, or joints that differ in number, names or bodies:
 * the model must be re-read and the scenario re-resolved. */
static int model_changed(const eva_scenario *a, const eva_scenario *b)
{
    return scn_differs(a, b, SCN_F_MODEL | SCN_F_JOINTS);
}

/* Make `next` the current state, dropping any redo states. */
static void push_state(eva_session *s, const eva_scenario *next)
{
    if (s->hpos + 1 >= SES_HISTORY) {
        /* drop the oldest state */
        memmove(&s->hist[0], &s->hist[1], (size_t)(SES_HISTORY - 1) * sizeof s->hist[0]);
        memmove(&s->hgen[0], &s->hgen[1], (size_t)(SES_HISTORY - 1) * sizeof s->hgen[0]);
        s->hpos--;
        if (s->saved_pos >= 0)
            s->saved_pos--;
    }
    s->hpos++;
    s->hcount = s->hpos + 1;
    if (s->saved_pos >= s->hcount)
        s->saved_pos = -1;
    s->scn = *next;
    compile_current(s);
    s->gen = ++s->next_gen;
    s->hist[s->hpos] = s->scn;
    s->hgen[s->hpos] = s->gen;
}

/* Make the edited copy c the current state: the model re-read when the
 * edit changed the model file or the joints, else c resolved against the
 * model; on error nothing changes (s->err says why). */
static int commit(eva_session *s, eva_scenario *c, eva_diag *d)
{
    int rc = 0;
    if (model_changed(c, &s->scn)) {
        eva_model *m = malloc(sizeof *m);
        if (!m)
            rc = eva_diag_set(d, NULL, 0, 0, "out of memory");
        else if (eva_reload_model(c, m, d) != 0)
            rc = -1;
        else
            s->model = *m;
        free(m);
    } else if (scn_resolve(c, &s->model, d) != 0) {
        rc = -1;
    }
    if (rc == 0)
        push_state(s, c);
    else
        s->err = *d;
    return rc;
}

/* A scenario to edit, copied from `from` (the heap: the struct is large);
 * NULL with d set when nothing is loaded or memory ran out. */
static eva_scenario *edit_copy(const eva_session *s, const eva_scenario *from, eva_diag *d)
{
    eva_scenario *c;
    if (need_loaded(s, d))
        return NULL;
    if (!(c = malloc(sizeof *c))) {
        eva_diag_set(d, NULL, 0, 0, "out of memory");
        return NULL;
    }
    *c = *from;
    return c;
}

int ses_set(eva_session *s, const char *key, const char *value, eva_diag *d)
{
    eva_scenario *c = edit_copy(s, &s->scn, d);
    int rc;
    if (!c)
        return -1;
    if (scn_set(c, key, value, d) != 0) {
        s->err = *d;
        rc = -1;
    } else {
        rc = commit(s, c, d);
    }
    free(c);
    return rc;
}

int ses_replace(eva_session *s, const eva_scenario *next, eva_diag *d)
{
    eva_scenario *c = edit_copy(s, next, d);
    int rc;
    if (!c)
        return -1;
    rc = commit(s, c, d);
    free(c);
    return rc;
}

static void fail_diag(const eva_session *s, eva_diag *d)
{
    const eva_result *r = &s->res;
    char buf[400];
    sim_fail_msg f = {SIM_FAIL_TEXT_PAREN, "simulation failed", 4, r->fail_t, 0.0,
                      r->fail_joint >= 0 && r->fail_joint < s->res_task.nq
                          ? s->res_task.joint[r->fail_joint].name : NULL,
                      r->fail_kind, r->fail_reason};
    sim_fail_text(buf, sizeof buf, &f);
    eva_diag_set(d, NULL, 0, 0, "%s", buf);
}

int ses_run(eva_session *s, eva_diag *d)
{
    double t0;
    eva_outcome rc;
    if (need_loaded(s, d))
        return -1;
    t0 = ses_now_ms();
    /* the scenario compiled once: the run reads it, and the result kept
     * is read with it (res_task) */
    rc = scn_compile(&s->scn, &s->model, &s->run_task, d) != 0
             ? EVA_OUTCOME_INVALID
             : sim_run_task(s->sd, &s->model, &s->run_task, &s->work, d, s->stop, s->stop_user);
    s->run_ms = ses_now_ms() - t0;
    s->run_gen = s->gen;
    if (rc == EVA_OUTCOME_INVALID) {
        s->run_state = EVA_OUTCOME_INVALID;
        s->run_err = *d;
        s->err = *d;
        return -1;
    }
    {
        eva_result tmp = s->res;
        s->res = s->work;
        s->work = tmp;
    }
    s->res_scn = s->scn;
    s->res_model = s->model;
    s->res_task = s->run_task;
    inputs_of(&s->res_scn, &s->res_inputs);
    s->res_gen = s->gen;
    s->have_result = 1;
    s->res_serial++;
    sum_compute(&s->res_task, &s->res, &s->sum);
    eva_diag_clear(&s->run_err);
    if (rc == EVA_OUTCOME_FAILED || s->res.failed) {
        s->run_state = EVA_OUTCOME_FAILED;
        fail_diag(s, d);
        s->err = *d;
        return 1;
    }
    s->run_state = EVA_OUTCOME_OK;
    return 0;
}

void ses_set_stop(eva_session *s, sim_stop_fn stop, void *user)
{
    s->stop = stop;
    s->stop_user = user;
}

int ses_ensure_run(eva_session *s, eva_diag *d)
{
    if (need_loaded(s, d))
        return -1;
    if (s->run_state == EVA_OUTCOME_NONE || s->run_gen != s->gen)
        return ses_run(s, d);
    switch (s->run_state) {
    case EVA_OUTCOME_INVALID:
        *d = s->run_err;
        return -1;
    case EVA_OUTCOME_FAILED:
        fail_diag(s, d);
        return 1;
    default:
        return 0;
    }
}

int ses_result_current(const eva_session *s)
{
    return s->loaded && s->have_result && s->res_gen == s->gen;
}

int ses_can_undo(const eva_session *s)
{
    return s->loaded && s->hpos > 0;
}

int ses_can_redo(const eva_session *s)
{
    return s->loaded && s->hpos + 1 < s->hcount;
}

/* Move to history state `pos`, re-reading the model if that state names
 * another model file or other joints. */
static int goto_state(eva_session *s, int pos, eva_diag *d)
{
    const eva_scenario *t = &s->hist[pos];
    if (model_changed(t, &s->scn)) {
        eva_scenario *c = malloc(sizeof *c);
        eva_model *m = malloc(sizeof *m);
        int rc = 0;
        if (!c || !m) {
            rc = eva_diag_set(d, NULL, 0, 0, "out of memory");
        } else {
            *c = *t;
            if (eva_reload_model(c, m, d) != 0)
                rc = -1;
            else
                s->model = *m;
        }
        free(c);
        free(m);
        if (rc)
            return -1;
    }
    s->hpos = pos;
    s->scn = s->hist[pos];
    compile_current(s);
    s->gen = s->hgen[pos];
    return 0;
}

int ses_undo(eva_session *s, eva_diag *d)
{
    if (need_loaded(s, d))
        return -1;
    if (!ses_can_undo(s))
        return eva_diag_set(d, NULL, 0, 0, "nothing to undo");
    return goto_state(s, s->hpos - 1, d);
}

int ses_redo(eva_session *s, eva_diag *d)
{
    if (need_loaded(s, d))
        return -1;
    if (!ses_can_redo(s))
        return eva_diag_set(d, NULL, 0, 0, "nothing to redo");
    return goto_state(s, s->hpos + 1, d);
}

void ses_recovery_path(const char *path, char *buf, size_t n)
{
    snprintf(buf, n, "%s.recover", path);
}

/* $XDG_STATE_HOME/evadyn (or ~/.local/state/evadyn), made 0700 if need be,
 * into buf. -1 when neither variable gives a directory. */
static int state_dir(char *buf, size_t n)
{
    const char *xdg = getenv("XDG_STATE_HOME"), *home = getenv("HOME");
    char base[EVA_PATH_MAX];
    if (xdg && xdg[0] == '/')
        snprintf(base, sizeof base, "%s", xdg);
    else if (home && home[0] == '/')
        snprintf(base, sizeof base, "%s/.local/state", home);
    else
        return -1;
    if ((size_t)snprintf(buf, n, "%s/evadyn", base) >= n)
        return -1;
    {
        /* mkdir -p for the one or two levels that may be missing */
        char part[EVA_PATH_MAX];
        size_t i;
        snprintf(part, sizeof part, "%s", buf);
        for (i = 1; part[i]; i++)
            if (part[i] == '/') {
                part[i] = '\0';
                (void)mkdir(part, 0700);
                part[i] = '/';
            }
        (void)mkdir(part, 0700);
    }
    return 0;
}

int ses_save_recovery(eva_session *s, char *where, size_t n, eva_diag *d)
{
    char dir[EVA_PATH_MAX], fallback[EVA_PATH_MAX + 16];
    const char *base;
    eva_diag first;
    ses_recovery_path(s->path, where, n);
    if (strlen(s->path) + 9 < n && ses_save(s, where, &first) == 0)
        return 0;
    /* beside the scenario failed (read-only directory, long name) */
    base = strrchr(s->path, '/');
    base = base ? base + 1 : s->path;
    if (state_dir(dir, sizeof dir) != 0 ||
        (size_t)snprintf(fallback, sizeof fallback, "%s/%.200s.recover", dir, base) >=
            sizeof fallback || strlen(fallback) >= n) {
        *d = first;
        return -1;
    }
    snprintf(where, n, "%s", fallback);
    return ses_save(s, where, d);
}

int ses_dirty(const eva_session *s)
{
    return s->loaded && s->hpos != s->saved_pos;
}

static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (strcmp(a, b) == 0)
        return 1;
    if (stat(a, &sa) != 0 || stat(b, &sb) != 0)
        return 0;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/* Both paths' directories are the same directory. */
static int same_dir(const char *a, const char *b)
{
    char da[EVA_PATH_MAX], db[EVA_PATH_MAX];
    struct stat sa, sb;
    eva_dirname(a, da, sizeof da);
    eva_dirname(b, db, sizeof db);
    if (strcmp(da, db) == 0)
        return 1;
    if (stat(da, &sa) != 0 || stat(db, &sb) != 0)
        return 0;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

/* A segment of sc known by its header line in the old text gets its line
 * in the new one (old[i] -> now[i], m pairs); one the new text lacks, 0. */
static void remap_lines(eva_scenario *sc, const int *old, const int *now, int m)
{
    int j, i;
    for (j = 0; j < sc->nseg; j++) {
        int line = sc->seg[j].line, to = 0;
        for (i = 0; i < m && line; i++)
            if (old[i] == line)
                to = now[i];
        sc->seg[j].line = to;
    }
}

/* After a save rewrote the session's text: every state's segments carry
 * their header lines in the new text, so that the next comment-keeping
 * save still finds each segment's own section after an insert, delete or
 * reorder (scenario_format.c matches them by line). */
static void resync_segment_lines(eva_session *s)
{
    eva_scenario *n = malloc(sizeof *n);
    int old[EVA_MAX_SEGMENTS] = {0}, now[EVA_MAX_SEGMENTS] = {0}, m, h, i;
    eva_diag d;
    if (n && scn_parse(s->text, s->path, n, &d) == 0 && n->nseg == s->scn.nseg) {
        m = s->scn.nseg;
        for (i = 0; i < m; i++) {
            old[i] = s->scn.seg[i].line;
            now[i] = n->seg[i].line;
        }
        for (h = 0; h < s->hcount; h++)
            if (h != s->hpos)
                remap_lines(&s->hist[h], old, now, m);
        remap_lines(&s->res_scn, old, now, m);
        for (i = 0; i < m; i++) /* the state saved: its segments are the text's */
            s->scn.seg[i].line = s->hist[s->hpos].seg[i].line = now[i];
    }
    free(n);
}

void ses_protect(eva_session *s, const char *path)
{
    snprintf(s->protect, sizeof s->protect, "%s", path ? path : "");
}

/* An output (role: "save", "csv", ...) checked like a headless run's: its
 * directory takes new files, and it is none of the session's inputs (the
 * scenario unless own_ok, its model file, the protected file; by device
 * and inode, through links). Returns 0 or -1 with diag. */
static int output_ok(const eva_session *s, const char *path, const char *role, int own_ok,
                     eva_diag *d)
{
    eva_named_path out = {path, role}, ins[3];
    char mp[EVA_PATH_MAX];
    int nin = 0;
    if (!own_ok && s->path[0]) {
        ins[nin].path = s->path;
        ins[nin++].role = "the scenario";
    }
    if (!scn_has_crew(&s->scn) && s->scn.model_file[0]) {
        scn_model_path(&s->scn, mp, sizeof mp);
        ins[nin].path = mp;
        ins[nin++].role = "its model";
    }
    if (s->protect[0]) {
        ins[nin].path = s->protect;
        ins[nin++].role = "the script";
    }
    return eva_outputs_check(&out, 1, ins, nin, d);
}

int ses_save(eva_session *s, const char *path, eva_diag *d)
{
    int own;
    if (need_loaded(s, d))
        return -1;
    if (!path || !*path) {
        if (!s->path[0])
            return eva_diag_set(d, NULL, 0, 0, "the scenario has no file yet; save FILE");
        path = s->path;
    }
    if (output_ok(s, path, "save", 1, d) != 0)
        return -1;
    own = same_file(path, s->path);
    if (!own && !same_dir(path, s->scn.path) && s->scn.model_file[0] &&
        s->scn.model_file[0] != '/') { /* ([crew] scenarios name no model file) */
        /* a copy in another directory: name the model so that it still
         * loads from there */
        eva_scenario *c = malloc(sizeof *c);
        char mp[EVA_PATH_MAX], abs[PATH_MAX];
        int rc;
        if (!c)
            return eva_diag_set(d, NULL, 0, 0, "out of memory");
        *c = s->scn;
        scn_model_path(&s->scn, mp, sizeof mp);
        if (realpath(mp, abs) && strlen(abs) < sizeof c->model_file)
            memcpy(c->model_file, abs, strlen(abs) + 1);
        rc = scn_save(c, s->text, path, d);
        free(c);
        return rc;
    }
    if (scn_save(&s->scn, s->text, path, d) != 0)
        return -1;
    own = same_file(path, s->path);
    if (own) {
        char *t = scn_format(&s->scn, s->text);
        s->saved_pos = s->hpos;
        if (t) {
            free(s->text);
            s->text = t;
            resync_segment_lines(s);
        }
    }
    return 0;
}

eva_report_in ses_report_in(const eva_session *s)
{
    eva_report_in in;
    in.model = &s->res_model;
    in.task = &s->res_task;
    in.inputs = &s->res_inputs;
    in.res = &s->res;
    in.sum = &s->sum;
    return in;
}

int ses_export(eva_session *s, eva_report_kind kind, const char *path, eva_diag *d)
{
    eva_report_in in;
    eva_diag fd;
    int rc;
    if (need_loaded(s, d) || output_ok(s, path, report_formats[kind].cmd, 0, d) != 0)
        return -1;
    rc = ses_ensure_run(s, d);
    if (rc < 0)
        return -1;
    fd = *d;
    in = ses_report_in(s);
    if (report_write_file(&in, kind, path, d) != 0)
        return -1;
    if (rc > 0)
        *d = fd;
    return rc;
}

int ses_export_stream(eva_session *s, eva_report_kind kind, const char *target, FILE *out,
                      eva_diag *d)
{
    eva_report_in in;
    int rc = ses_ensure_run(s, d);
    if (rc < 0)
        return -1;
    in = ses_report_in(s);
    if (report_write(&in, kind, target, out, d) != 0)
        return -1;
    fflush(out);
    return rc;
}

/* ---- command parsing -------------------------------------------------- */

static char *trim(char *p)
{
    char *e;
    while (*p == ' ' || *p == '\t')
        p++;
    e = p + strlen(p);
    while (e > p && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r' || e[-1] == '\n'))
        *--e = '\0';
    return p;
}

/* Drop a trailing comment: '#' at the start or after a blank. */
static void strip_comment(char *p)
{
    char *q;
    for (q = p; *q; q++)
        if (*q == '#' && (q == p || q[-1] == ' ' || q[-1] == '\t')) {
            *q = '\0';
            return;
        }
}

/* "x" or 'x' -> x */
static char *unquote(char *p)
{
    size_t n = strlen(p);
    if (n >= 2 && (p[0] == '"' || p[0] == '\'') && p[n - 1] == p[0]) {
        p[n - 1] = '\0';
        return p + 1;
    }
    return p;
}

static const char *status_word(const eva_session *s)
{
    return s->run_state == EVA_OUTCOME_FAILED ? "failed" : sum_status(&s->sum);
}

static int print_run(eva_session *s, int rc, FILE *out)
{
    if (rc < 0)
        return rc;
    fprintf(out, "run: %s, %d samples, %.6g s of %.6g s\n", status_word(s), s->res.n,
            s->res.n > 0 ? s->res.t[s->res.n - 1] : 0.0, s->res.duration);
    return rc;
}

static int command(eva_session *s, const char *line, FILE *out, eva_diag *d);

int ses_command(eva_session *s, const char *line, FILE *out, eva_diag *d)
{
    int rc = command(s, line, out, d);
    if (rc < 0)
        s->err = *d;
    return rc;
}

int ses_tokenize(char *buf, ses_tokens *t, eva_diag *d)
{
    char *p, *val, sep;
    memset(t, 0, sizeof *t);
    strip_comment(buf);
    p = trim(buf);
    t->cmd = p;
    while (*p && *p != ' ' && *p != '\t')
        p++;
    if (*p)
        *p++ = '\0';
    t->arg = trim(p);
    if (strcmp(t->cmd, "set") != 0) {
        t->arg = unquote(t->arg);
        return 0;
    }
    /* set KEY VALUE, set KEY=VALUE, set KEY = VALUE */
    t->key = val = t->arg;
    while (*val && *val != ' ' && *val != '\t' && *val != '=')
        val++;
    if (val == t->key)
        return eva_diag_set(d, NULL, 0, 0, "set needs KEY VALUE (or KEY=VALUE)");
    if ((size_t)(val - t->key) >= SES_KEY_MAX)
        return eva_diag_set(d, NULL, 0, 0, "key is too long");
    sep = *val;
    *val = '\0';
    if (sep)
        val++;
    while (sep != '=' && (*val == ' ' || *val == '\t'))
        val++;
    if (sep != '=' && *val == '=')
        val++;
    else if (sep != '=' && !*val)
        return eva_diag_set(d, NULL, 0, 0, "set %s needs a value (use %s= for an empty value)",
                            t->key, t->key);
    t->value = unquote(trim(val));
    return 0;
}

static int command(eva_session *s, const char *line, FILE *out, eva_diag *d)
{
    char buf[EVA_LINE_MAX + 1];
    const char *cmd, *arg;
    ses_tokens t;
    int i;
    eva_diag_clear(d);
    if (strlen(line) > EVA_LINE_MAX)
        return eva_diag_set(d, NULL, 0, 0, "line is longer than %d characters", EVA_LINE_MAX);
    snprintf(buf, sizeof buf, "%s", line);
    if (ses_tokenize(buf, &t, d) != 0)
        return -1;
    cmd = t.cmd;
    arg = t.arg;
    if (!*cmd)
        return 0;
    if (strcmp(cmd, "set") == 0)
        return ses_set(s, t.key, t.value, d);
    if (strcmp(cmd, "help") == 0) {
        fputs(ses_help_text, out);
        return 0;
    }
    if (strcmp(cmd, "load") == 0) {
        if (!*arg)
            return eva_diag_set(d, NULL, 0, 0, "load needs a FILE");
        return ses_load(s, arg, d);
    }
    if (strcmp(cmd, "get") == 0) {
        char v[EVA_LINE_MAX];
        if (need_loaded(s, d))
            return -1;
        if (!*arg)
            return eva_diag_set(d, NULL, 0, 0, "get needs a KEY");
        if (scn_get(&s->scn, arg, v, sizeof v) != 0 &&
            !(scn_task_pin_key(&s->task, arg) && scn_get_or_default(&s->scn, arg, v, sizeof v) == 0))
            return eva_diag_set(d, NULL, 0, 0, "unknown key '%s'", arg);
        fprintf(out, "%s = %s\n", arg, v);
        return 0;
    }
    if (strcmp(cmd, "run") == 0) {
        if (*arg)
            return eva_diag_set(d, NULL, 0, 0, "run takes no argument");
        return print_run(s, ses_run(s, d), out);
    }
    for (i = 0; i < report_nformats; i++) {
        const eva_report_format *f = &report_formats[i];
        if (strcmp(cmd, f->cmd) != 0)
            continue;
        if (!f->takes_file) {
            if (*arg)
                return eva_diag_set(d, NULL, 0, 0, "%s takes no argument", cmd);
            return ses_export_stream(s, f->kind, "-", out, d);
        }
        if (!*arg)
            return eva_diag_set(d, NULL, 0, 0, "%s needs a FILE%s", cmd,
                                f->dash_ok ? " (or - for standard output)" : "");
        if (strcmp(arg, "-") == 0) {
            if (!f->dash_ok)
                return eva_diag_set(d, NULL, 0, 0,
                                    "%s needs a FILE (its picture is written beside it)", cmd);
            return ses_export_stream(s, f->kind, "-", out, d);
        }
        return ses_export(s, f->kind, arg, d);
    }
    if (strcmp(cmd, "save") == 0)
        return ses_save(s, *arg ? arg : NULL, d);
    if (strcmp(cmd, "undo") == 0 || strcmp(cmd, "redo") == 0) {
        if (*arg)
            return eva_diag_set(d, NULL, 0, 0, "%s takes no argument", cmd);
        return cmd[0] == 'u' ? ses_undo(s, d) : ses_redo(s, d);
    }
    return eva_diag_set(d, NULL, 0, 0, "unknown command '%s' (try 'help')", cmd);
}

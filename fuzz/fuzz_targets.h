/* fuzz_targets.h — the entry points shared by the libFuzzer harnesses
 * (fuzz/fuzz_main.c, built once per target) and the regression replay test
 * (tests/test_fuzz_regress.c), so that a crashing input found by the fuzzer
 * replays through exactly the same code in `make test`.
 *
 *   ft_init(root)     once: read the presets under root/presets, make a
 *                     sandbox directory for the script target
 *   ft_sdfile(...)    .sd text -> sdfile_parse; a model that parses must be
 *                     sane, and a short kinematic run on it must end cleanly
 *   ft_scenario(...)  .eva text, then NUL, then up to FT_MAX_SETS lines of
 *                     "KEY=VALUE" (scn_set_assign) or "KEY VALUE" (scn_set);
 *                     every formatted scenario must re-parse to equal values
 *                     (and format to the same text again); resolved against
 *                     the default astronaut, a short run must end cleanly
 *   ft_script(...)    scripted-session lines (ses_command) against a session
 *                     loaded from a sandbox copy of sts63-fixed.eva
 *   ft_sweep_merge(...) up to FT_MAX_SHARDS shard CSVs of `evadyn sweep
 *                     --shard` separated by NULs, read by sweep_merge_read
 *                     as `evadyn sweep merge` does; a merge that succeeds
 *                     must hold each cell once, in order, and its CSV, map
 *                     and gnuplot map must be written cleanly
 *   ft_cleanup()      remove the sandbox
 *
 * Inputs are text up to the first NUL (the merge target: NUL-separated files) (files with a NUL never reach the
 * parsers: eva_read_file rejects them). A violated invariant prints what
 * went wrong and calls abort(): libFuzzer records the input as a crash, the
 * replay test dies with it.
 *
 * The script target keeps the fuzzer off the real file system: every file a
 * command names (load, save, csv, json, gnuplot, mot, sto, and the value of
 * `set model.file`) is mapped to a fixed name inside the sandbox, which is
 * reset before every input. Runs are budgeted (FT_MAX_RUNS per input, at most
 * FT_MAX_SAMPLES samples, no integrated run with extreme stiffness or
 * tolerances) so that the fuzzer spends its time on input handling rather
 * than on long, valid simulations; the e2e tests cover those.
 *
 * Everything is static inline so that each harness compiles only what it
 * uses without warnings.
 */
#ifndef EVA_FUZZ_TARGETS_H
#define EVA_FUZZ_TARGETS_H

#include <dirent.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "diag.h"
#include "evadyn.h"
#include "fileio.h"
#include "model.h"
#include "report.h"
#include "scenario.h"
#include "sdfile.h"
#include "session.h"
#include "sim.h"
#include "summary.h"
#include "sweep_merge.h"
#include "sweep_out.h"

#define FT_MAX_SETS 8          /* scn_set calls per scenario input */
#define FT_MAX_LINES 64        /* session commands per script input */
#define FT_MAX_RUNS 2          /* simulations per script input */
#define FT_MAX_SAMPLES 401L    /* samples a fuzzed run may ask for */
#define FT_RUN_SAMPLES 64L     /* samples of the runs the parser targets try */
#define FT_MAX_SHARDS 3        /* shard files per merge input */
#define FT_MERGE_OUT 20000L    /* merged cells whose outputs are written */

typedef struct {
    int ready;                 /* ft_init succeeded */
    char root[EVA_PATH_MAX];   /* source tree (holds presets/) */
    char box[EVA_PATH_MAX];    /* sandbox directory, "" when none */
    char *model_text;          /* presets/astronaut.sd */
    char *fixed_text;          /* presets/sts63-fixed.eva */
    char *compliant_text;      /* presets/sts63-compliant.eva */
    eva_model *astronaut;      /* parsed model_text */
    FILE *devnull;             /* where reports go */
} ft_global;

static ft_global ft;

/* A violated invariant: say what and where, then abort (a crash for
 * libFuzzer, a failed test for the replay). */
#define FT_REQUIRE(cond, ...)                                                     \
    do {                                                                          \
        if (!(cond)) {                                                            \
            fprintf(stderr, "fuzz invariant failed at %s:%d: %s\n  ", __FILE__,   \
                    __LINE__, #cond);                                             \
            fprintf(stderr, __VA_ARGS__);                                         \
            fputc('\n', stderr);                                                  \
            abort();                                                              \
        }                                                                         \
    } while (0)

/* ---- helpers ---------------------------------------------------------- */

/* The input up to its first NUL, as a malloc'd C string; *used gets the
 * bytes consumed including the NUL (size when there is none). */
static inline char *ft_cstr(const uint8_t *data, size_t size, size_t *used)
{
    const uint8_t *nul = memchr(data, 0, size);
    size_t n = nul ? (size_t)(nul - data) : size;
    char *s = malloc(n + 1);
    if (!s)
        abort();
    memcpy(s, data, n);
    s[n] = '\0';
    if (used)
        *used = nul ? n + 1 : size;
    return s;
}

static inline int ft_count_lines(const char *text)
{
    int n = 1;
    for (; *text; text++)
        n += *text == '\n';
    return n;
}

/* A diagnostic from a failed reader: a message, a sane position. */
static inline void ft_check_diag(const eva_diag *d, const char *fname, const char *text)
{
    FT_REQUIRE(d->msg[0] != '\0', "empty diagnostic message");
    FT_REQUIRE(d->line >= 0 && d->col >= 0, "negative position %d:%d", d->line, d->col);
    FT_REQUIRE(d->col <= EVA_LINE_MAX + 2, "column %d past the line limit", d->col);
    FT_REQUIRE(memchr(d->msg, '\n', strlen(d->msg)) == NULL, "newline in message '%s'",
               d->msg);
    if (text) {
        FT_REQUIRE(d->line <= ft_count_lines(text), "line %d past the end (%d lines): %s",
                   d->line, ft_count_lines(text), d->msg);
    }
    if (fname && d->line > 0)
        FT_REQUIRE(strcmp(d->file, fname) == 0, "diagnostic names '%s', expected '%s'",
                   d->file, fname);
}

static inline int ft_finite2(const double v[2])
{
    return isfinite(v[0]) && isfinite(v[1]);
}

static inline void ft_check_model(const eva_model *m)
{
    int k, nq = 0;
    FT_REQUIRE(m->nbody >= 1 && m->nbody <= EVA_MAX_BODIES, "nbody %d", m->nbody);
    FT_REQUIRE(m->nq >= 1 && m->nq <= m->nbody, "nq %d of %d bodies", m->nq, m->nbody);
    FT_REQUIRE(ft_finite2(m->gravity), "gravity not finite");
    FT_REQUIRE(isfinite(m->total_mass) && m->total_mass >= 0.0, "total mass %g",
               m->total_mass);
    for (k = 0; k < m->nbody; k++) {
        const eva_body *b = &m->body[k];
        size_t len = strnlen(b->name, EVA_NAME_MAX);
        FT_REQUIRE(len > 0 && len < EVA_NAME_MAX, "body %d: bad name", k);
        FT_REQUIRE(b->parent >= -1 && b->parent < k, "body %d: parent %d", k, b->parent);
        FT_REQUIRE(isfinite(b->mass) && b->mass >= 0.0, "body %s: mass %g", b->name,
                   b->mass);
        FT_REQUIRE(isfinite(b->izz) && b->izz >= 0.0, "body %s: izz %g", b->name, b->izz);
        FT_REQUIRE(ft_finite2(b->btj) && ft_finite2(b->itj), "body %s: vector", b->name);
        if (b->joint == EVA_JOINT_PIN) {
            FT_REQUIRE(b->q == nq && m->q_body[nq] == k, "body %s: coordinate", b->name);
            nq++;
        } else {
            FT_REQUIRE(b->q == -1, "weld body %s has a coordinate", b->name);
        }
    }
    FT_REQUIRE(nq == m->nq, "pins %d, nq %d", nq, m->nq);
}

/* The checks every scenario value must pass (a file could hold it). */
static inline void ft_check_scenario(const eva_scenario *s)
{
    int i;
    FT_REQUIRE(s->njoint >= 0 && s->njoint <= EVA_MAX_BODIES, "njoint %d", s->njoint);
    FT_REQUIRE(memchr(s->name, 0, sizeof s->name) && memchr(s->model_file, 0,
               sizeof s->model_file) && memchr(s->endpoint, 0, sizeof s->endpoint),
               "unterminated text");
    FT_REQUIRE(isfinite(s->traj.radius) && s->traj.radius >= 0, "radius %g", s->traj.radius);
    FT_REQUIRE(isfinite(s->traj.period) && s->traj.period > 0, "period %g", s->traj.period);
    FT_REQUIRE(isfinite(s->traj.revolutions) && s->traj.revolutions > 0, "revolutions %g",
               s->traj.revolutions);
    FT_REQUIRE(isfinite(s->traj.center_angle) && isfinite(s->traj.ramp) &&
               s->traj.ramp >= 0, "center_angle/ramp");
    FT_REQUIRE(isfinite(s->step) && s->step > 0, "step %g", s->step);
    FT_REQUIRE(s->rtol > 0 && s->rtol < 1 && isfinite(s->atol) && s->atol > 0, "tolerances");
    for (i = 0; i < s->njoint; i++) {
        const eva_joint_cfg *j = &s->joint[i];
        FT_REQUIRE(memchr(j->name, 0, sizeof j->name) && memchr(j->body, 0, sizeof j->body),
                   "joint %d: unterminated name", i);
        FT_REQUIRE(j->name[0], "joint %d: empty name", i);
        FT_REQUIRE(isfinite(j->start) && fabs(j->start) <= 360, "joint %s: start", j->name);
        FT_REQUIRE(isfinite(j->stiffness) && j->stiffness >= 0 && isfinite(j->damping) &&
                   j->damping >= 0, "joint %s: stiffness/damping", j->name);
        FT_REQUIRE(!j->has_rest || (isfinite(j->rest) && fabs(j->rest) <= 360),
                   "joint %s: rest", j->name);
        FT_REQUIRE(!j->has_angle_limits || (ft_finite2(j->angle_limits) &&
                   j->angle_limits[0] <= j->angle_limits[1]), "joint %s: angle limits",
                   j->name);
        FT_REQUIRE(!j->has_torque_limits || (ft_finite2(j->torque_limits) &&
                   j->torque_limits[0] <= j->torque_limits[1]), "joint %s: torque limits",
                   j->name);
    }
}

/* The task's joints against the scenario they were compiled from: one per
 * model coordinate, every joint of the file on exactly one coordinate under
 * its own name, the others (pins without a section) fixed. */
static inline void ft_check_mapping(const eva_scenario *s, const eva_task *t, int nq)
{
    int seen[EVA_MAX_BODIES] = {0}, r;
    FT_REQUIRE(t->nq == nq, "task of %d coordinates on %d pins", t->nq, nq);
    for (r = 0; r < t->nq; r++) {
        int j = t->joint[r].scn_joint;
        FT_REQUIRE(j >= -1 && j < s->njoint, "coordinate %d from joint %d", r, j);
        if (j < 0) {
            FT_REQUIRE(t->joint[r].mode == EVA_MODE_FIXED, "a pin without a section moves");
            continue;
        }
        FT_REQUIRE(!seen[j]++, "joint %d on two coordinates", j);
        FT_REQUIRE(strcmp(t->joint[r].name, s->joint[j].name) == 0, "coordinate %d named %s",
                   r, t->joint[r].name);
    }
    for (r = 0; r < s->njoint; r++)
        FT_REQUIRE(seen[r] == 1, "joint %s on no coordinate", s->joint[r].name);
}

/* Same values (paths and line numbers aside). Returns NULL when equal,
 * else what differs. */
static inline const char *ft_scn_diff(const eva_scenario *a, const eva_scenario *b)
{
    int i, na = 0;
    if (strcmp(a->name, b->name) != 0)
        return "scenario.name";
    if (strcmp(a->model_file, b->model_file) != 0)
        return "model.file";
    if (strcmp(a->endpoint, b->endpoint) != 0)
        return "model.endpoint";
    if (a->bilateral != b->bilateral)
        return "model.bilateral";
    if (a->traj.shape != b->traj.shape || a->traj.radius != b->traj.radius ||
        a->traj.period != b->traj.period || a->traj.revolutions != b->traj.revolutions ||
        a->traj.direction != b->traj.direction ||
        a->traj.center_angle != b->traj.center_angle || a->traj.ramp != b->traj.ramp)
        return "trajectory";
    if (a->step != b->step || a->rtol != b->rtol || a->atol != b->atol)
        return "output/solver";
    for (i = 0; i < a->njoint; i++) {
        const eva_joint_cfg *x = &a->joint[i], *y;
        int k;
        na++;
        k = scn_find_joint(b, x->name);
        if (k < 0)
            return "a joint is missing";
        y = &b->joint[k];
        if (strcmp(x->body, y->body) != 0 || x->start != y->start || x->mode != y->mode ||
            x->stiffness != y->stiffness || x->damping != y->damping ||
            x->has_rest != y->has_rest || (x->has_rest && x->rest != y->rest) ||
            x->has_angle_limits != y->has_angle_limits ||
            (x->has_angle_limits && (x->angle_limits[0] != y->angle_limits[0] ||
                                     x->angle_limits[1] != y->angle_limits[1])) ||
            x->has_torque_limits != y->has_torque_limits ||
            (x->has_torque_limits && (x->torque_limits[0] != y->torque_limits[0] ||
                                      x->torque_limits[1] != y->torque_limits[1])))
            return "joint values";
    }
    if (na != b->njoint)
        return "joint count";
    return NULL;
}

/* Fields of a CSV line (RFC 4180 quotes). */
static inline int ft_csv_fields(const char *line)
{
    int n = 1, quoted = 0;
    for (; *line && *line != '\n'; line++) {
        if (*line == '"')
            quoted = !quoted;
        else if (*line == ',' && !quoted)
            n++;
    }
    return n;
}

/* No gnuplot command of a script holds a bare backquote (gnuplot runs
 * `...` as a shell command, even inside double quotes). */
static inline void ft_check_gnuplot(const char *buf)
{
    const char *line;
    for (line = buf; line && *line; line = strchr(line, '\n') ? strchr(line, '\n') + 1 : NULL) {
        const char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '#')
            continue;
        for (; *p && *p != '\n'; p++) {
            const char *q = p;
            while (q > line && q[-1] == '\\')
                q--;
            FT_REQUIRE(*p != '`' || (p - q) % 2 == 1,
                       "bare backquote in a gnuplot command: %.120s", line);
        }
    }
}

/* No text of the scenario may escape its field: the CSV header has its
 * columns, and no gnuplot command holds a bare backquote (gnuplot runs
 * `...` as a shell command, even inside double quotes). */
static inline void ft_check_reports(const eva_report_in *in)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&buf, &len);
    int want = 1 + 4 * in->model->nq + 3 + 3 * in->model->nq; /* SPEC §5 + §11 */
    if (!mem)
        abort();
    report_csv(in, mem);
    fclose(mem);
    FT_REQUIRE(ft_csv_fields(buf) == want, "CSV header has %d fields, expected %d: %.200s",
               ft_csv_fields(buf), want, buf);
    free(buf);
    buf = NULL;
    mem = open_memstream(&buf, &len);
    if (!mem)
        abort();
    report_gnuplot(in, "fuzz.gp", mem);
    fclose(mem);
    ft_check_gnuplot(buf);
    free(buf);
}

/* A result as sim_run_task leaves it, and the reports on it (the task it
 * ran). */
static inline void ft_check_result(const eva_model *m, const eva_scenario *s,
                                   const eva_task *task, const eva_result *r, long want_n)
{
    eva_summary *sum = malloc(sizeof *sum);
    eva_inputs *ins = malloc(sizeof *ins);
    eva_report_in in;
    int i;
    if (!sum || !ins)
        abort();
    FT_REQUIRE(r->n >= 0 && r->n <= r->cap && r->nq == m->nq, "n %d cap %d", r->n, r->cap);
    if (!r->failed)
        FT_REQUIRE(r->n == want_n, "complete run with %d of %ld samples", r->n, want_n);
    else
        FT_REQUIRE(r->fail_reason[0] && r->fail_joint >= -1 && r->fail_joint < m->nq,
                   "failure record");
    for (i = 1; i < r->n; i++)
        FT_REQUIRE(r->t[i] > r->t[i - 1], "sample times not increasing at %d", i);
    inputs_of(s, ins);
    sum_compute(task, r, sum);
    in.model = m;
    in.task = task;
    in.inputs = ins;
    in.res = r;
    in.sum = sum;
    report_table(&in, ft.devnull);
    report_json(&in, ft.devnull);
    report_mot(&in, ft.devnull);
    report_sto(&in, ft.devnull);
    ft_check_reports(&in);
    free(sum);
    free(ins);
}

/* A short run when the scenario is cheap: kinematic (exactly three driven
 * joints, nothing compliant) and at most FT_RUN_SAMPLES samples. */
static inline void ft_short_run(const eva_model *m, const eva_scenario *s)
{
    eva_task *task = malloc(sizeof *task);
    eva_result r;
    eva_diag d;
    long n;
    int i, nd = 0, nc = 0, rc;
    if (!task)
        abort();
    eva_diag_clear(&d);
    if (scn_compile(s, m, task, &d) != 0 || sim_check(m, task, &d) != 0) {
        ft_check_diag(&d, NULL, NULL);
        free(task);
        return;
    }
    for (i = 0; i < s->njoint; i++) {
        nd += s->joint[i].mode == EVA_MODE_DRIVEN;
        nc += s->joint[i].mode == EVA_MODE_COMPLIANT;
    }
    n = sim_sample_count(NULL, task, NULL, &d);
    if (n < 0 || n > FT_RUN_SAMPLES || nc > 0 || nd != 3) {
        free(task);
        return;
    }
    sim_result_init(&r);
    rc = sim_run_task(NULL, m, task, &r, &d, NULL, NULL);
    FT_REQUIRE(rc >= 0, "sim_run_task refused a checked task: %s", d.msg);
    ft_check_result(m, s, task, &r, n);
    sim_result_free(&r);
    free(task);
}

/* ---- set-up ----------------------------------------------------------- */

static inline int ft_write(const char *dir, const char *name, const char *text)
{
    char path[EVA_PATH_MAX * 2];
    FILE *fp;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    fp = fopen(path, "w");
    if (!fp)
        return -1;
    fputs(text, fp);
    return fclose(fp);
}

/* Empty the sandbox. */
static inline void ft_box_clear(void)
{
    DIR *dir;
    struct dirent *e;
    if (!ft.box[0] || !(dir = opendir(ft.box)))
        return;
    while ((e = readdir(dir))) {
        char path[EVA_PATH_MAX * 2];
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        snprintf(path, sizeof path, "%s/%s", ft.box, e->d_name);
        unlink(path);
    }
    closedir(dir);
}

/* The sandbox as every script input starts (whatever the last input
 * saved over them): the presets as a.eva (fixed) and b.eva (compliant)
 * beside astronaut.sd, and a malformed bad.sd. */
static inline void ft_box_reset(void)
{
    ft_box_clear();
    if (ft_write(ft.box, "a.eva", ft.fixed_text) || ft_write(ft.box, "b.eva", ft.compliant_text) ||
        ft_write(ft.box, "astronaut.sd", ft.model_text) ||
        ft_write(ft.box, "bad.sd", "body = upperarm inb = $ground joint = slider\n"))
        FT_REQUIRE(0, "cannot write the sandbox %s", ft.box);
}

static inline void ft_cleanup(void)
{
    if (ft.box[0]) {
        ft_box_clear();
        rmdir(ft.box);
        ft.box[0] = '\0';
    }
    free(ft.model_text);
    free(ft.fixed_text);
    free(ft.compliant_text);
    free(ft.astronaut);
    if (ft.devnull)
        fclose(ft.devnull);
    memset(&ft, 0, sizeof ft);
}

/* Read the presets under root and make the sandbox. Returns 0, or -1 with a
 * message on stderr. */
static inline int ft_init(const char *root)
{
    char path[EVA_PATH_MAX + 64];
    eva_diag d;
    const char *tmp = getenv("TMPDIR");
    struct stat st;
    if (ft.ready)
        return 0;
    memset(&ft, 0, sizeof ft);
    snprintf(ft.root, sizeof ft.root, "%s", root && *root ? root : ".");
    eva_diag_clear(&d);
    snprintf(path, sizeof path, "%s/presets/astronaut.sd", ft.root);
    ft.model_text = eva_read_file(path, &d);
    snprintf(path, sizeof path, "%s/presets/sts63-fixed.eva", ft.root);
    ft.fixed_text = ft.model_text ? eva_read_file(path, &d) : NULL;
    snprintf(path, sizeof path, "%s/presets/sts63-compliant.eva", ft.root);
    ft.compliant_text = ft.fixed_text ? eva_read_file(path, &d) : NULL;
    ft.astronaut = malloc(sizeof *ft.astronaut);
    ft.devnull = fopen("/dev/null", "w");
    if (!ft.compliant_text || !ft.astronaut || !ft.devnull ||
        sdfile_parse(ft.model_text, "astronaut.sd", ft.astronaut, &d) != 0) {
        eva_diag_print(&d, stderr);
        fprintf(stderr, "fuzz: cannot set up from %s (set EVADYN_SRCDIR to the source tree)\n",
                ft.root);
        ft_cleanup();
        return -1;
    }
    /* tmpfs when there is one: the atomic writes fsync. */
    if (!tmp || !*tmp)
        tmp = stat("/dev/shm", &st) == 0 && S_ISDIR(st.st_mode) && access("/dev/shm", W_OK) == 0
                  ? "/dev/shm"
                  : "/tmp";
    snprintf(ft.box, sizeof ft.box, "%s/evadyn-fuzz-XXXXXX", tmp);
    if (!mkdtemp(ft.box)) {
        fprintf(stderr, "fuzz: cannot make a sandbox under %s\n", tmp);
        ft.box[0] = '\0';
        ft_cleanup();
        return -1;
    }
    ft.ready = 1;
    return 0;
}

/* ---- target: .sd files ------------------------------------------------ */

static inline int ft_sdfile(const uint8_t *data, size_t size)
{
    char *text = ft_cstr(data, size, NULL);
    eva_model *m = malloc(sizeof *m);
    eva_scenario *s = malloc(sizeof *s);
    eva_diag d;
    if (!m || !s)
        abort();
    eva_diag_clear(&d);
    if (sdfile_parse(text, "fuzz.sd", m, &d) != 0) {
        ft_check_diag(&d, "fuzz.sd", text);
    } else {
        int i, k;
        ft_check_model(m);
        eva_model_print(m, ft.devnull);
        /* The last body follows a small, quick circle on the last three
         * pins; the other pins are fixed at 0. */
        scn_defaults(s);
        snprintf(s->name, sizeof s->name, "fuzz");
        snprintf(s->model_file, sizeof s->model_file, "fuzz.sd");
        snprintf(s->endpoint, sizeof s->endpoint, "%s", m->body[m->nbody - 1].name);
        s->traj.radius = 0.01;
        s->traj.period = 1.0;
        s->step = 0.125;
        for (i = m->nq - 3 < 0 ? 0 : m->nq - 3; i < m->nq; i++) {
            eva_joint_cfg *j = &s->joint[s->njoint++];
            k = m->q_body[i];
            memset(j, 0, sizeof *j);
            snprintf(j->name, sizeof j->name, "%s", m->body[k].name);
            snprintf(j->body, sizeof j->body, "%s", m->body[k].name);
            j->mode = EVA_MODE_DRIVEN;
            j->start = 10.0 * (i % 3 + 1);
        }
        if (scn_resolve(s, m, &d) != 0) {
            ft_check_diag(&d, NULL, NULL);
        } else {
            FT_REQUIRE(s->njoint == m->nq, "resolved %d joints of %d", s->njoint, m->nq);
            ft_short_run(m, s);
        }
    }
    free(s);
    free(m);
    free(text);
    return 0;
}

/* ---- target: .eva files and --set ------------------------------------- */

/* Format s (clean, or keeping orig's layout), re-parse, compare; then format
 * the re-parsed scenario against that text: it must come back unchanged. */
static inline void ft_round_trip(const eva_scenario *s, const char *orig)
{
    eva_scenario *b = malloc(sizeof *b);
    eva_diag d;
    char *out, *again;
    const char *diff;
    if (!b)
        abort();
    out = scn_format(s, orig);
    FT_REQUIRE(out != NULL, "scn_format returned NULL");
    eva_diag_clear(&d);
    if (scn_parse(out, "formatted.eva", b, &d) != 0) {
        fprintf(stderr, "---- formatted scenario (%s) ----\n%s---- end ----\n",
                orig ? "keeping the layout" : "clean", out);
        FT_REQUIRE(0, "formatted scenario does not re-parse: %s:%d:%d: %s", d.file, d.line,
                   d.col, d.msg);
    }
    diff = ft_scn_diff(s, b);
    if (diff)
        fprintf(stderr, "---- formatted scenario ----\n%s---- end ----\n", out);
    FT_REQUIRE(diff == NULL, "re-parsed scenario differs (%s)", diff);
    again = scn_format(b, out);
    FT_REQUIRE(again != NULL, "scn_format returned NULL");
    if (strcmp(again, out) != 0)
        fprintf(stderr, "---- first ----\n%s---- second ----\n%s---- end ----\n", out, again);
    FT_REQUIRE(strcmp(again, out) == 0, "formatting is not stable (%s)",
               orig ? "keeping the layout" : "clean");
    free(again);
    free(out);
    free(b);
}

/* Every key reads back with scn_get and sets again to the same value. */
static inline void ft_get_set(const eva_scenario *s)
{
    eva_scenario *t = malloc(sizeof *t);
    char key[EVA_NAME_MAX + 40], v[EVA_PATH_MAX + 8];
    eva_diag d;
    int i, k;
    if (!t)
        abort();
    *t = *s;
    for (k = 0; k < scn_nkeys; k++) {
        const scn_key *K = &scn_keys[k];
        int plain = scn_sections[K->sec].kind == SCN_PLAIN;
        for (i = 0; i < scn_count(s, K->sec); i++) {
            char elem[EVA_NAME_MAX];
            scn_elem_name(s, K->sec, i, elem, sizeof elem);
            scn_key_name(K, plain ? NULL : elem, key, sizeof key);
            FT_REQUIRE(scn_get(s, key, v, sizeof v) == 0, "scn_get(%s) failed", key);
            FT_REQUIRE(scn_set(t, key, v, &d) == 0, "scn_set(%s, '%s') of its own value: %s",
                       key, v, d.msg);
        }
    }
    FT_REQUIRE(ft_scn_diff(s, t) == NULL, "get/set changed %s", ft_scn_diff(s, t));
    free(t);
}

static inline int ft_scenario(const uint8_t *data, size_t size)
{
    size_t used;
    char *text = ft_cstr(data, size, &used);
    char *tail = ft_cstr(data + used, size - used, NULL);
    eva_scenario *s = malloc(sizeof *s), *r = malloc(sizeof *r);
    eva_diag d;
    char *line, *next;
    int nops = 0, changed = 0;
    if (!s || !r)
        abort();
    if (!memchr(data, 0, size)) { /* no tail: no edits */
        free(tail);
        tail = NULL;
    }
    eva_diag_clear(&d);
    if (scn_parse(text, "fuzz.eva", s, &d) != 0) {
        ft_check_diag(&d, "fuzz.eva", text);
        goto out;
    }
    ft_check_scenario(s);
    ft_round_trip(s, NULL);
    ft_round_trip(s, text);
    /* The tail: one edit a line. */
    for (line = tail; line && nops < FT_MAX_SETS; line = next, nops++) {
        int rc;
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        *r = *s;
        if (strchr(line, '=')) {
            rc = scn_set_assign(s, line, &d);
        } else {
            char *val = strchr(line, ' ');
            if (val)
                *val++ = '\0';
            rc = scn_set(s, line, val, &d);
        }
        if (rc != 0) {
            ft_check_diag(&d, NULL, NULL);
            FT_REQUIRE(ft_scn_diff(r, s) == NULL, "a failed set changed the scenario");
        } else {
            changed = 1;
        }
        ft_check_scenario(s);
    }
    if (changed) {
        ft_round_trip(s, NULL);
        ft_round_trip(s, text);
    }
    ft_get_set(s);
    /* Resolved against the default astronaut. */
    *r = *s;
    if (scn_resolve(r, ft.astronaut, &d) != 0) {
        ft_check_diag(&d, NULL, NULL);
    } else {
        eva_task *t = malloc(sizeof *t);
        if (!t)
            abort();
        FT_REQUIRE(ft_scn_diff(r, s) == NULL, "resolving changed the scenario");
        FT_REQUIRE(scn_compile_joints(r, ft.astronaut, t, &d) == 0, "resolved, not compiled");
        ft_check_mapping(r, t, ft.astronaut->nq);
        free(t);
        ft_short_run(ft.astronaut, r);
    }
out:
    free(r);
    free(s);
    free(tail);
    free(text);
    return 0;
}

/* ---- target: scripted sessions ---------------------------------------- */

static inline uint32_t ft_hash(const char *s)
{
    uint32_t h = 2166136261u;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 16777619u;
    return h;
}

/* A sandbox file for a name the input gave: words in the name pick the
 * obvious file, anything else hashes onto the list. */
static inline void ft_map(const char *arg, const char *const *names, int n, char *out,
                          size_t len)
{
    const char *pick = names[ft_hash(arg) % (uint32_t)n];
    if (strstr(arg, "compliant"))
        pick = "b.eva";
    else if (strstr(arg, "fixed"))
        pick = "a.eva";
    else if (strstr(arg, "astronaut"))
        pick = "astronaut.sd";
    snprintf(out, len, "%s/%s", ft.box, pick);
}

/* Samples a run of the session's scenario would take (compiled as ses_run
 * compiles it), -1 when it is refused before any work. */
static inline long ft_sample_count(const eva_session *s, eva_diag *d)
{
    eva_task *t = malloc(sizeof *t);
    long n = -1;
    if (!t)
        abort();
    if (scn_compile(&s->scn, &s->model, t, d) == 0)
        n = sim_sample_count(NULL, t, NULL, d);
    free(t);
    return n;
}

/* Would this command run a simulation, and may it? */
static inline int ft_run_allowed(const eva_session *s, const char *cmd, int *runs)
{
    eva_diag d;
    long n;
    int i;
    if (!s->loaded)
        return 1; /* fails at once: nothing loaded */
    if (strcmp(cmd, "run") != 0 && s->run_state != EVA_OUTCOME_NONE && s->run_gen == s->gen)
        return 1; /* the last result (or failure) is reused */
    eva_diag_clear(&d);
    n = ft_sample_count(s, &d);
    if (n < 0)
        return 1; /* refused before any work */
    if (*runs >= FT_MAX_RUNS || n > FT_MAX_SAMPLES)
        return 0;
    for (i = 0; i < s->scn.njoint; i++) {
        const eva_joint_cfg *j = &s->scn.joint[i];
        if (j->mode == EVA_MODE_COMPLIANT && (j->stiffness > 1e6 || j->damping > 1e6))
            return 0;
    }
    if (s->scn.rtol < 1e-10 || s->scn.atol < 1e-12)
        return 0;
    (*runs)++;
    return 1;
}

/* Rewrite one input line for the sandbox into out. Returns 0 to skip the
 * line, 1 to run out. *saved gets the file a save command writes ("" when
 * not a save). */
static inline int ft_script_line(const eva_session *s, const char *line, char *out, size_t n,
                                 int *runs, char *saved, size_t sn)
{
    static const char *const loads[] = {"a.eva", "b.eva", "s0.eva", "s1.eva", "none.eva",
                                        "astronaut.sd", "bad.sd", "nodir/x.eva"};
    static const char *const saves[] = {"s0.eva", "s1.eva", "a.eva", "nodir/x.eva"};
    static const char *const models[] = {"astronaut.sd", "bad.sd", "none.sd", "a.eva"};
    static const char *const exports[] = {"csv", "json", "gnuplot", "mot", "sto"};
    char buf[EVA_LINE_MAX + 1], path[EVA_PATH_MAX * 2];
    const char *cmd, *arg;
    ses_tokens t;
    eva_diag d;
    size_t i;
    saved[0] = '\0';
    snprintf(out, n, "%s", line);
    if (strlen(line) > EVA_LINE_MAX)
        return 1; /* refused as too long */
    /* the session's own tokenizer, so the harness reads what it reads */
    snprintf(buf, sizeof buf, "%s", line);
    if (ses_tokenize(buf, &t, &d) != 0 || !*t.cmd)
        return 1; /* refused, or nothing to do */
    cmd = t.cmd;
    arg = t.arg;
    if (strcmp(cmd, "set") == 0) {
        if (strcmp(t.key, "model.file") != 0)
            return 1;
        if (!*t.value)
            return 1; /* empty model file: refused */
        ft_map(t.value, models, 4, path, sizeof path);
        /* relative to the scenario, which lives in the sandbox */
        snprintf(out, n, "set model.file=%s", path + strlen(ft.box) + 1);
        return 1;
    }
    if (strcmp(cmd, "report") == 0)
        return 0; /* renders through gnuplot and writes anywhere: not fuzzed here */
    if (strcmp(cmd, "load") == 0) {
        if (!*arg)
            return 1;
        ft_map(arg, loads, 8, path, sizeof path);
        snprintf(out, n, "load %s", path);
        return 1;
    }
    if (strcmp(cmd, "save") == 0) {
        if (!*arg) {
            snprintf(saved, sn, "%s", s->path);
            return 1;
        }
        ft_map(arg, saves, 4, path, sizeof path);
        snprintf(out, n, "save %s", path);
        snprintf(saved, sn, "%s", path);
        return 1;
    }
    if (strcmp(cmd, "run") == 0 || strcmp(cmd, "table") == 0)
        return ft_run_allowed(s, cmd, runs);
    for (i = 0; i < sizeof exports / sizeof exports[0]; i++) {
        if (strcmp(cmd, exports[i]) != 0)
            continue;
        if (!*arg)
            return 1;
        if (!ft_run_allowed(s, cmd, runs))
            return 0;
        if (strcmp(arg, "-") != 0) {
            const char *outs[3] = {"out", "out2", "nodir/out"};
            char name[64];
            snprintf(name, sizeof name, "%s.%s", outs[ft_hash(arg) % 3], exports[i]);
            snprintf(out, n, "%s %s/%s", exports[i], ft.box, name);
        }
        return 1;
    }
    return 1;
}

static inline void ft_check_session(const eva_session *s)
{
    if (!s->loaded)
        return;
    FT_REQUIRE(s->hpos >= 0 && s->hpos < s->hcount && s->hcount <= SES_HISTORY,
               "history %d of %d", s->hpos, s->hcount);
    FT_REQUIRE(s->saved_pos >= -1 && s->saved_pos < s->hcount, "saved_pos %d", s->saved_pos);
    ft_check_mapping(&s->scn, &s->task, s->model.nq);
    ft_check_scenario(&s->scn);
    if (s->have_result) {
        FT_REQUIRE(s->res.n >= 0 && s->res.n <= s->res.cap && s->res.nq == s->res_model.nq,
                   "result %d of %d", s->res.n, s->res.cap);
        /* every sample summarised or flagged (those in the failure window
         * before a failure, summary.h), none twice */
        FT_REQUIRE(s->sum.samples >= 0 && s->sum.flagged >= 0 &&
                       s->sum.samples + s->sum.flagged == s->res.n,
                   "summary of %d samples and %d flagged, result %d", s->sum.samples,
                   s->sum.flagged, s->res.n);
    }
}

static inline int ft_script(const uint8_t *data, size_t size)
{
    char *text = ft_cstr(data, size, NULL);
    char *line, *next, *cmdline = malloc(EVA_LINE_MAX + 2 * EVA_PATH_MAX);
    char saved[EVA_PATH_MAX * 2], start[EVA_PATH_MAX * 2];
    eva_session *s = ses_new();
    eva_scenario *back = malloc(sizeof *back);
    eva_diag d;
    int nlines = 0, runs = 0;
    if (!s || !back || !cmdline)
        abort();
    ft_box_reset();
    snprintf(start, sizeof start, "%s/a.eva", ft.box);
    eva_diag_clear(&d);
    FT_REQUIRE(ses_load(s, start, &d) == 0, "cannot load the sandbox preset: %s", d.msg);
    for (line = text; line && nlines < FT_MAX_LINES; line = next, nlines++) {
        int rc;
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        if (!ft_script_line(s, line, cmdline, EVA_LINE_MAX + 2 * EVA_PATH_MAX, &runs, saved,
                            sizeof saved))
            continue;
        rc = ses_command(s, cmdline, ft.devnull, &d);
        if (rc < 0)
            ft_check_diag(&d, NULL, NULL);
        else if (rc > 0)
            FT_REQUIRE(d.msg[0], "a failed run without a message");
        ft_check_session(s);
        /* What was saved reads back as the session's scenario. */
        if (rc == 0 && saved[0]) {
            FT_REQUIRE(scn_load(saved, back, NULL, &d) == 0,
                       "saved scenario %s does not load: %s:%d:%d: %s", saved, d.file, d.line,
                       d.col, d.msg);
            FT_REQUIRE(ft_scn_diff(&s->scn, back) == NULL, "saved scenario differs (%s)",
                       ft_scn_diff(&s->scn, back));
        }
    }
    ses_free(s);
    free(back);
    free(cmdline);
    free(text);
    return 0;
}

/* ---- target: sweep shards (evadyn sweep merge) ------------------------ */

/* What a successful merge holds: every cell once or named missing, rows in
 * their index's slot, runs of named cells inside the grid. */
static inline void ft_check_merged(const sweep_merged *m, int nfiles)
{
    long k, held = 0;
    int i;
    FT_REQUIRE(m->res.count >= 1 && m->res.count <= SWEEP_MAX_CELLS, "count %ld",
               m->res.count);
    FT_REQUIRE(m->header && m->scn && m->spec.merged == nfiles, "merged %d of %d files",
               m->spec.merged, nfiles);
    FT_REQUIRE(m->res.nj >= 0 && m->res.nj <= EVA_MAX_BODIES, "nj %d", m->res.nj);
    for (k = 0; k < m->res.count; k++) {
        const sweep_cell *c = &m->res.cell[k];
        if (!m->row[k]) {
            FT_REQUIRE(m->part[k] == -1, "cell %ld: no row but file %d", k, m->part[k]);
            continue;
        }
        held++;
        FT_REQUIRE(m->part[k] >= 0 && m->part[k] < nfiles, "cell %ld: file %d", k, m->part[k]);
        FT_REQUIRE(strtol(m->row[k], NULL, 10) == k, "row of cell %ld: %.60s", k, m->row[k]);
        FT_REQUIRE(c->limiting_joint >= -1 && c->limiting_joint < m->res.nj,
                   "cell %ld: limiting joint %d of %d", k, c->limiting_joint, m->res.nj);
        for (i = 0; i < SWEEP_NSTATUS && sweep_status_at(i) != c->status; i++)
            ;
        FT_REQUIRE(i < SWEEP_NSTATUS, "cell %ld: a row without its outcome (status %d)", k,
                   (int)c->status);
        FT_REQUIRE(memchr(c->reason, 0, sizeof c->reason), "cell %ld: reason", k);
    }
    FT_REQUIRE(held + m->nmissing == m->res.count, "%ld held + %ld missing of %ld", held,
               m->nmissing, m->res.count);
    FT_REQUIRE(m->nmiss_span <= SWEEP_MERGE_NAMED && m->nrep_span <= SWEEP_MERGE_NAMED &&
               (m->nmissing > 0) == (m->nmiss_span > 0), "spans %d %d", m->nmiss_span,
               m->nrep_span);
    for (i = 0; i < m->nmiss_span + m->nrep_span; i++) {
        const sweep_merge_span *s =
            i < m->nmiss_span ? &m->missing[i] : &m->repeated[i - m->nmiss_span];
        FT_REQUIRE(s->lo >= 0 && s->lo <= s->hi && s->hi < m->res.count, "span %ld..%ld",
                   s->lo, s->hi);
        FT_REQUIRE(i < m->nmiss_span || (s->part >= 0 && s->part < nfiles && s->other >= 0 &&
                                         s->other < nfiles), "repeated span's files");
    }
}

/* The whole sweep's outputs, as `evadyn sweep merge` writes them when no
 * cell is missing or repeated: one CSV line per cell under the header, the
 * map and report, a gnuplot map without a bare backquote. */
static inline void ft_merge_outputs(const sweep_merged *m)
{
    char *buf = NULL, cell[400];
    size_t len = 0;
    long k, lines = 0;
    FILE *mem = open_memstream(&buf, &len);
    if (!mem)
        abort();
    sweep_merge_csv(m, mem);
    fclose(mem);
    for (k = 0; buf[k]; k++)
        lines += buf[k] == '\n';
    FT_REQUIRE(lines == m->res.count + 1, "merged CSV has %ld lines for %ld cells", lines,
               m->res.count);
    free(buf);
    buf = NULL;
    mem = open_memstream(&buf, &len);
    if (!mem)
        abort();
    sweep_gnuplot(&m->spec, &m->res, m->scn->name[0] ? m->scn->name : m->scn->path,
                  "fuzz.gp", mem);
    fclose(mem);
    ft_check_gnuplot(buf);
    free(buf);
    sweep_report(&m->spec, &m->res, ft.devnull);
    for (k = 0; k < m->res.count && k < 64; k++)
        sweep_cell_text(&m->res, &m->res.cell[k], cell, sizeof cell);
}

static inline int ft_sweep_merge(const uint8_t *data, size_t size)
{
    char paths[FT_MAX_SHARDS][EVA_PATH_MAX + 32], *texts[FT_MAX_SHARDS];
    const char *pp[FT_MAX_SHARDS];
    sweep_merged *m = malloc(sizeof *m);
    eva_diag d;
    size_t off = 0;
    int n = 0, i;
    if (!m)
        abort();
    ft_box_clear();
    /* the files: NUL-separated parts of the input, at least one */
    while (n < FT_MAX_SHARDS && (n == 0 || off < size)) {
        size_t used;
        char name[32];
        texts[n] = ft_cstr(data + off, size - off, &used);
        snprintf(name, sizeof name, "part%d.csv", n + 1);
        FT_REQUIRE(ft_write(ft.box, name, texts[n]) == 0, "cannot write %s", name);
        snprintf(paths[n], sizeof paths[n], "%s/%s", ft.box, name);
        pp[n] = paths[n];
        off += used;
        n++;
    }
    eva_diag_clear(&d);
    if (sweep_merge_read(pp, n, m, &d) != 0) {
        const char *text = NULL;
        for (i = 0; i < n; i++)
            if (strcmp(d.file, paths[i]) == 0)
                text = texts[i];
        ft_check_diag(&d, NULL, text);
    } else {
        ft_check_merged(m, n);
        if (!m->nmissing && !m->nrepeated && m->res.count <= FT_MERGE_OUT)
            ft_merge_outputs(m);
    }
    sweep_merge_free(m);
    free(m);
    for (i = 0; i < n; i++)
        free(texts[i]);
    return 0;
}

#endif

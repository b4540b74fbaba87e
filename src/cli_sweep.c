/* cli_sweep.c — `evadyn sweep SCENARIO --vary ...` and `evadyn sweep merge
 * PART.csv...`: the command lines around the sweep engine.
 *
 * Stages of a sweep: parse the command line; find the shard (--shard I/N,
 * or auto from a Slurm array job) and the number of jobs (the CPUs this
 * process may use); load the scenario (with --set) and its model once;
 * open the outputs, so that a bad path fails before a long sweep; run the
 * slice (or the bisection); write the CSV, the gnuplot map and the report.
 * A merge reads the shards' CSVs and writes the same outputs for the whole.
 */
#include "cli_sweep.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cliopt.h"
#include "evadyn.h"
#include "fileio.h"
#include "load.h"
#include "sweep.h"
#include "sweep_merge.h"
#include "sweep_out.h"
#include "text.h"

/* The varied key must name something in the loaded scenario: a key it
 * has, or a joint key of a model pin without a section (a cell then adds
 * the section, from the key's default). */
static int check_key(const eva_scenario *base, const eva_model *model, const sweep_axis *ax,
                     const char *spec)
{
    char val[EVA_PATH_MAX + 8];
    eva_scenario *t;
    eva_task *tk;
    eva_diag d;
    if (scn_get(base, ax->key, val, sizeof val) == 0)
        return 0;
    if (strncmp(ax->key, "joint.", 6) == 0 && strchr(ax->key + 6, '.')) {
        const char *nm = ax->key + 6;
        size_t len = (size_t)(strchr(nm, '.') - nm), used = 0;
        char names[600];
        int i, pin = 0;
        names[0] = '\0';
        tk = malloc(sizeof *tk);
        if (tk && scn_compile_joints(base, model, tk, &d) == 0) {
            pin = scn_task_pin_key(tk, ax->key);
            for (i = 0; i < tk->nq && used + 40 < sizeof names; i++) /* the file's and the pins */
                used += (size_t)snprintf(names + used, sizeof names - used, "%s%s",
                                         i ? ", " : "", tk->joint[i].name);
        }
        free(tk);
        if (pin && scn_get_or_default(base, ax->key, val, sizeof val) == 0)
            return 0;
        fprintf(stderr, "evadyn: --vary %s: no joint '%.*s' in the scenario; joints: %s\n",
                spec, (int)len, nm, names);
        return -1;
    }
    /* scn_set says what is wrong with the key. */
    t = malloc(sizeof *t);
    eva_diag_clear(&d);
    if (t) {
        *t = *base;
        if (scn_set(t, ax->key, "0", &d) == 0)
            eva_diag_set(&d, NULL, 0, 0, "unknown key '%s'", ax->key);
        free(t);
    } else {
        eva_diag_set(&d, NULL, 0, 0, "out of memory");
    }
    fprintf(stderr, "evadyn: --vary %s: %s\n", spec, d.msg);
    return -1;
}

/* ------------------------------------------------------------------ */
/* evadyn sweep                                                        */

/* What the command line asks for. */
typedef struct {
    const char *scn_path;       /* the scenario */
    const char *csv_path;       /* --csv, NULL none, "-" stdout */
    const char *gp_path;        /* --gnuplot, likewise */
    const char *boundary;       /* --boundary KEY, NULL none */
    const char *vary_spec[SWEEP_MAX_AXES]; /* the --vary arguments, for messages */
    const char *sets[CLI_MAX_SETS]; /* --set KEY=VALUE */
    int nset;                   /* of them */
    int shard_auto;             /* 1: --shard auto */
    int shard_i, shard_n;       /* --shard I/N; 0, 0 when none */
    long jobs;                  /* --jobs, 0 for the default */
} sweep_args;

static int parse_shard(const char *v, sweep_args *a)
{
    const char *slash = strchr(v, '/');
    long si, sn;
    char part[32];
    if (strcmp(v, "auto") == 0) {
        a->shard_auto = 1;
        return 0;
    }
    if (!slash || (size_t)(slash - v) >= sizeof part)
        return cli_usage_error("--shard %s: expected I/N, e.g. 2/4, or auto", v);
    memcpy(part, v, (size_t)(slash - v));
    part[slash - v] = '\0';
    if (txt_parse_long(slash + 1, 1, 1000000, &sn, NULL) != 0 ||
        txt_parse_long(part, 1, sn, &si, NULL) != 0)
        return cli_usage_error("--shard %s: expected I/N with 1 <= I <= N", v);
    a->shard_i = (int)si;
    a->shard_n = (int)sn;
    a->shard_auto = 0;
    return 0;
}

static int parse_args(int argc, char **argv, sweep_args *a, sweep_spec *sp)
{
    eva_diag d;
    int i, rc = 0;
    memset(a, 0, sizeof *a);
    for (i = 1; i < argc && rc == 0; i++) {
        const char *o = argv[i], *v;
        if ((rc = cli_take_set(argc, argv, &i, a->sets, &a->nset)) ||
            (rc = cli_take_file(argc, argv, &i, "--csv", 1, &a->csv_path)) ||
            (rc = cli_take_file(argc, argv, &i, "--gnuplot", 1, &a->gp_path))) {
            rc = rc < 0 ? -rc : 0;
        } else if (cli_is_opt(o, "--vary")) {
            if (!(v = cli_opt_value(argc, argv, &i, "--vary")))
                return cli_usage_error("%s needs KEY=FROM:TO:N", "--vary");
            if (sp->nax >= SWEEP_MAX_AXES)
                return cli_usage_error("--vary %s: a sweep varies one or two keys", v);
            if (sweep_parse_axis(v, &sp->ax[sp->nax], &d) != 0) {
                fprintf(stderr, "evadyn: --vary %s: %s\n", v, d.msg);
                return EVA_EXIT_INPUT;
            }
            if (sp->nax == 1 && strcmp(sp->ax[0].key, sp->ax[1].key) == 0) {
                fprintf(stderr, "evadyn: --vary %s: key '%s' is varied twice\n", v,
                        sp->ax[1].key);
                return EVA_EXIT_INPUT;
            }
            a->vary_spec[sp->nax++] = v;
        } else if (cli_is_opt(o, "--jobs")) {
            if (!(v = cli_opt_value(argc, argv, &i, "--jobs")) ||
                txt_parse_long(v, 1, SWEEP_MAX_JOBS, &a->jobs, NULL) != 0)
                return cli_usage_error("--jobs needs a whole number of workers from 1 to %s",
                                       "256");
        } else if (cli_is_opt(o, "--shard")) {
            if (!(v = cli_opt_value(argc, argv, &i, "--shard")))
                return cli_usage_error("%s needs I/N, e.g. 2/4, or auto", "--shard");
            rc = parse_shard(v, a);
        } else if (cli_is_opt(o, "--boundary")) {
            if (!(v = cli_opt_value(argc, argv, &i, "--boundary")) || !*v)
                return cli_usage_error("%s needs one of the --vary keys", "--boundary");
            a->boundary = v;
        } else if (o[0] == '-' && o[1] != '\0') {
            return cli_usage_error("unknown option '%s' for 'sweep'", o);
        } else {
            if (a->scn_path)
                return cli_usage_error("one scenario per sweep; extra argument '%s'", o);
            a->scn_path = o;
        }
    }
    return rc;
}

/* The combinations of the command line that cannot run. */
static int check_args(sweep_args *a, sweep_spec *sp)
{
    long total;
    if (!a->scn_path)
        return cli_usage_error("'sweep' needs a scenario file%s", "");
    if (a->csv_path && a->gp_path && strcmp(a->csv_path, "-") == 0 &&
        strcmp(a->gp_path, "-") == 0)
        return cli_usage_error("--csv and --gnuplot cannot both go to standard output%s", "");
    if (sp->nax == 0)
        return cli_usage_error("'sweep' needs --vary KEY=FROM:TO:N (one or two)%s", "");
    total = sweep_total(sp->ax, sp->nax);
    if (total > SWEEP_MAX_CELLS) {
        char lim[32];
        snprintf(lim, sizeof lim, "%ld", SWEEP_MAX_CELLS);
        fprintf(stderr, "evadyn: --vary: %ld combinations; the limit is %s\n", total, lim);
        return EVA_EXIT_INPUT;
    }
    if (a->boundary) {
        /* The boundary is along the first axis (the map's columns). */
        if (sp->nax > 1 && strcmp(a->boundary, sp->ax[1].key) == 0) {
            sweep_axis t = sp->ax[0];
            const char *ts = a->vary_spec[0];
            sp->ax[0] = sp->ax[1];
            sp->ax[1] = t;
            a->vary_spec[0] = a->vary_spec[1];
            a->vary_spec[1] = ts;
        }
        if (strcmp(a->boundary, sp->ax[0].key) != 0)
            return cli_usage_error("--boundary %s: expected one of the --vary keys", a->boundary);
        if (a->shard_auto || a->shard_n)
            return cli_usage_error("--boundary searches the whole grid; it takes no --shard%s",
                                   "");
        if (a->gp_path)
            return cli_usage_error("--gnuplot maps the full grid; --boundary runs only part "
                                   "of it%s", "");
        sp->bisect = 1;
    }
    if (a->shard_auto) {
        eva_diag d;
        eva_diag_clear(&d);
        if (cli_sweep_slurm_shard(getenv("SLURM_ARRAY_TASK_ID"), getenv("SLURM_ARRAY_TASK_MIN"),
                                  getenv("SLURM_ARRAY_TASK_COUNT"),
                                  getenv("SLURM_ARRAY_TASK_STEP"), &a->shard_i, &a->shard_n,
                                  &d) != 0) {
            fprintf(stderr, "evadyn: %s\n", d.msg);
            return EVA_EXIT_INPUT;
        }
    }
    sp->jobs = a->jobs > 0 ? (int)a->jobs : sweep_default_jobs();
    if (a->shard_n > 0) {
        sp->shard = a->shard_i;
        sp->nshard = a->shard_n;
        sweep_shard(total, a->shard_i, a->shard_n, &sp->first, &sp->count);
    }
    return 0;
}

/* Progress on a terminal: cells done, time so far and left. */
typedef struct {
    double t0;                  /* when the sweep started (txt_clock_s, s) */
    int shown;                  /* 1 once a line was drawn */
} progress;

static int show_progress(void *user, long done, long count)
{
    progress *p = user;
    char line[120];
    double el;
    int w;
    el = txt_clock_s() - p->t0;
    if (done > 0 && done < count)
        w = snprintf(line, sizeof line, "sweep: %ld/%ld cells (%.0f%%), %.1f s, about %.1f s left",
                     done, count, 100.0 * (double)done / (double)count, el,
                     el * (double)(count - done) / (double)done);
    else
        w = snprintf(line, sizeof line, "sweep: %ld/%ld cells, %.1f s", done, count, el);
    fprintf(stderr, "\r%-*s", w < 72 ? 72 : w, line);
    fflush(stderr);
    p->shown = 1;
    return 0;
}

/* Check the outputs asked for (writable, none of them an input or each
 * other) and open them; on failure nothing is left behind. */
static int open_outputs(const char *csv_path, const char *gp_path, const eva_named_path *ins,
                        int nin, eva_atomic *csv, eva_atomic *gp)
{
    eva_named_path outs[2];
    int nout = 0;
    eva_diag d;
    memset(csv, 0, sizeof *csv);
    memset(gp, 0, sizeof *gp);
    eva_diag_clear(&d);
    if (csv_path) {
        outs[nout].path = csv_path;
        outs[nout++].role = "--csv";
    }
    if (gp_path) {
        outs[nout].path = gp_path;
        outs[nout++].role = "--gnuplot";
    }
    if (eva_outputs_check(outs, nout, ins, nin, &d) != 0) {
        eva_diag_print(&d, stderr);
        return -1;
    }
    if ((csv_path && eva_atomic_open(csv, csv_path, &d) != 0) ||
        (gp_path && eva_atomic_open(gp, gp_path, &d) != 0)) {
        eva_diag_print(&d, stderr);
        if (csv_path && csv->fp)
            eva_atomic_abort(csv);
        return -1;
    }
    return 0;
}

static void abort_outputs(const char *csv_path, const char *gp_path, eva_atomic *csv,
                          eva_atomic *gp)
{
    if (csv_path)
        eva_atomic_abort(csv);
    if (gp_path)
        eva_atomic_abort(gp);
}

static int commit(eva_atomic *a)
{
    eva_diag d;
    eva_diag_clear(&d);
    if (eva_atomic_commit(a, &d) == 0)
        return EVA_EXIT_OK;
    eva_diag_print(&d, stderr);
    return EVA_EXIT_INPUT;
}

/* 1 when neither output goes to standard output, so the report can. */
static int stdout_free(const char *csv_path, const char *gp_path)
{
    return (!csv_path || strcmp(csv_path, "-") != 0) && (!gp_path || strcmp(gp_path, "-") != 0);
}

/* The base scenario cannot run at all: every cell is invalid. Bad input,
 * as for `evadyn run` (exit 2, nothing written); d says why. */
static int all_invalid(const sweep_result *r, eva_diag *d)
{
    long i;
    if (r->count <= 0)
        return 0;
    for (i = 0; i < r->count; i++)
        if (r->cell[i].status != SWEEP_INVALID)
            return 0;
    eva_diag_set(d, NULL, 0, 0, "no combination can run; the first says: %s", r->cell[0].reason);
    return 1;
}

static int run_sweep(const sweep_args *a, sweep_spec *sp)
{
    sweep_result res;
    eva_atomic csv, gp;
    eva_named_path ins[2];
    char mp[EVA_PATH_MAX];
    progress pr;
    eva_diag d;
    int rc = EVA_EXIT_OK, rc2;

    /* Open the outputs before the (possibly long) sweep, so a bad path
     * fails at once; none may overwrite the scenario or its model. */
    scn_model_path(sp->base, mp, sizeof mp);
    ins[0].path = a->scn_path;
    ins[0].role = "the scenario";
    ins[1].path = mp;
    ins[1].role = "its model";
    if (open_outputs(a->csv_path, a->gp_path, ins, 2, &csv, &gp) != 0)
        return EVA_EXIT_INPUT;
    memset(&pr, 0, sizeof pr);
    pr.t0 = txt_clock_s();
    if (isatty(STDERR_FILENO)) {
        sp->poll = show_progress;
        sp->poll_user = &pr;
    }
    eva_diag_clear(&d);
    rc2 = sweep_run(sp, &res, &d);
    if (pr.shown)
        fprintf(stderr, "\r%72s\r", "");
    if (rc2 != 0 || all_invalid(&res, &d)) {
        eva_diag_print(&d, stderr);
        abort_outputs(a->csv_path, a->gp_path, &csv, &gp);
        if (rc2 == 0)
            sweep_result_free(&res);
        return EVA_EXIT_INPUT;
    }
    if (a->csv_path) {
        sweep_csv(sp, &res, 1, csv.fp);
        rc = commit(&csv);
    }
    if (a->gp_path) {
        sweep_gnuplot(sp, &res, sp->base->name[0] ? sp->base->name : a->scn_path, a->gp_path,
                      gp.fp);
        if ((rc2 = commit(&gp)) != EVA_EXIT_OK)
            rc = rc2;
    }
    if (stdout_free(a->csv_path, a->gp_path)) {
        sweep_report(sp, &res, stdout);
        fflush(stdout);
    }
    sweep_result_free(&res);
    return rc;
}

static int sweep_command(int argc, char **argv)
{
    sweep_spec sp = sweep_default_spec();
    sweep_args a;
    eva_scenario *base = NULL;
    eva_model *model = NULL;
    eva_diag d;
    int rc, i;

    /* Stage 1: the command line, the shard and the jobs. */
    if ((rc = parse_args(argc, argv, &a, &sp)) != 0 || (rc = check_args(&a, &sp)) != 0)
        return rc;

    /* Stage 2: scenario and model, once. */
    base = malloc(sizeof *base);
    model = malloc(sizeof *model);
    eva_diag_clear(&d);
    if (!base || !model) {
        fprintf(stderr, "evadyn: out of memory\n");
        rc = EVA_EXIT_INPUT;
    } else if (eva_load(a.scn_path, a.sets, a.nset, base, NULL, model, &d) != 0) {
        eva_diag_print(&d, stderr);
        rc = EVA_EXIT_INPUT;
    }
    for (i = 0; rc == 0 && i < sp.nax; i++)
        if (check_key(base, model, &sp.ax[i], a.vary_spec[i]) != 0)
            rc = EVA_EXIT_INPUT;

    /* Stage 3: the cells and the outputs. */
    if (rc == 0) {
        sp.base = base;
        sp.model = model;
        rc = run_sweep(&a, &sp);
    }
    free(base);
    free(model);
    return rc;
}

/* ------------------------------------------------------------------ */
/* evadyn sweep merge                                                  */

/* The key values of a cell: "KEY1=V1, KEY2=V2". */
static void cell_values(const sweep_spec *sp, long index, char *buf, size_t n)
{
    size_t used = 0;
    long rest = index;
    int a;
    buf[0] = '\0';
    for (a = 0; a < sp->nax && used < n; a++) {
        char v[64];
        sweep_value_text(&sp->ax[a], (int)(rest % sp->ax[a].n), v, sizeof v);
        rest /= sp->ax[a].n;
        used += (size_t)snprintf(buf + used, n - used, "%s%s=%s", a ? ", " : "", sp->ax[a].key, v);
    }
}

/* "cell 5 (KEY=V, ...) is" or "cells 5..9 (5 cells, KEY=V, ... to KEY=V, ...) are" */
static void span_name(const sweep_spec *sp, const sweep_merge_span *s, char *buf, size_t n)
{
    char a[300], b[300];
    cell_values(sp, s->lo, a, sizeof a);
    if (s->lo == s->hi) {
        snprintf(buf, n, "cell %ld (%s) is", s->lo, a);
        return;
    }
    cell_values(sp, s->hi, b, sizeof b);
    snprintf(buf, n, "cells %ld..%ld (%ld cells, %s to %s) are", s->lo, s->hi, s->hi - s->lo + 1,
             a, b);
}

/* Every missing and repeated run of cells named (the first
 * SWEEP_MERGE_NAMED of each); 0 when there is none. */
static int merge_problems(const sweep_merged *m, char **paths)
{
    char name[800];
    int k;
    for (k = 0; k < m->nmiss_span; k++) {
        span_name(&m->spec, &m->missing[k], name, sizeof name);
        fprintf(stderr, "evadyn: sweep merge: %s in none of the shards\n", name);
    }
    for (k = 0; k < m->nrep_span; k++) {
        const sweep_merge_span *s = &m->repeated[k];
        span_name(&m->spec, s, name, sizeof name);
        if (s->part == s->other)
            fprintf(stderr, "evadyn: sweep merge: %s twice in %s\n", name, paths[s->part]);
        else
            fprintf(stderr, "evadyn: sweep merge: %s in both %s and %s\n", name,
                    paths[s->part], paths[s->other]);
    }
    if (m->more_spans)
        fprintf(stderr, "evadyn: sweep merge: (and more: only the first %d runs of each are "
                        "named)\n", SWEEP_MERGE_NAMED);
    if (m->nmissing || m->nrepeated)
        fprintf(stderr, "evadyn: sweep merge: %ld missing, %ld repeated of %ld cells; nothing "
                        "written\n", m->nmissing, m->nrepeated, m->res.count);
    return m->nmissing || m->nrepeated;
}

/* The inputs an output of the merge must not be: the shards (ins[0..n-1])
 * and the scenario they name (in the slot after them). Returns the count. */
static int with_scenario(eva_named_path *ins, int n, const sweep_merged *m)
{
    if (m->scn && m->scn->path[0]) {
        ins[n].path = m->scn->path;
        ins[n++].role = "the shards' scenario";
    }
    return n;
}

static int merge_command(int argc, char **argv)
{
    const char *csv_path = NULL, *gp_path = NULL;
    char **parts = calloc((size_t)argc + 1, sizeof *parts);
    eva_named_path *ins = calloc((size_t)argc + 1, sizeof *ins);
    int nparts = 0, table = 0, i, rc = 0, rc2;
    sweep_merged m;
    eva_atomic csv, gp;
    eva_diag d;

    /* Stage 1: the command line. */
    if (!parts || !ins) {
        free(parts);
        free(ins);
        return cli_usage_error("out of memory%s", "");
    }
    for (i = 2; i < argc && rc == 0; i++) {
        const char *o = argv[i];
        if ((rc = cli_take_file(argc, argv, &i, "--csv", 1, &csv_path)) ||
            (rc = cli_take_file(argc, argv, &i, "--gnuplot", 1, &gp_path)))
            rc = rc < 0 ? -rc : 0;
        else if (strcmp(o, "--table") == 0)
            table = 1;
        else if (o[0] == '-' && o[1] != '\0')
            rc = cli_usage_error("unknown option '%s' for 'sweep merge'", o);
        else {
            ins[nparts].path = argv[i];
            ins[nparts].role = "a shard";
            parts[nparts++] = argv[i];
        }
    }
    if (rc == 0 && nparts == 0)
        rc = cli_usage_error("'sweep merge' needs the shards' CSV files%s", "");
    if (rc == 0 && !stdout_free(csv_path, gp_path) && (table || (csv_path && gp_path)))
        rc = cli_usage_error("only one of --csv -, --gnuplot - and --table can use standard "
                             "output%s", "");
    if (rc != 0) {
        free(parts);
        free(ins);
        return rc;
    }

    /* Stage 2: the shards, every cell once. */
    eva_diag_clear(&d);
    if (sweep_merge_read((const char *const *)parts, nparts, &m, &d) != 0) {
        eva_diag_print(&d, stderr);
        rc = EVA_EXIT_INPUT;
    } else if (merge_problems(&m, parts)) {
        rc = EVA_EXIT_INPUT;
    } else if (open_outputs(csv_path, gp_path, ins, with_scenario(ins, nparts, &m), &csv,
                            &gp) != 0) {
        rc = EVA_EXIT_INPUT;
    } else {
        /* Stage 3: the whole sweep's outputs. */
        if (csv_path) {
            sweep_merge_csv(&m, csv.fp);
            rc = commit(&csv);
        }
        if (gp_path) {
            sweep_gnuplot(&m.spec, &m.res, m.scn->name[0] ? m.scn->name : m.scn->path, gp_path,
                          gp.fp);
            if ((rc2 = commit(&gp)) != EVA_EXIT_OK)
                rc = rc2;
        }
        if (table || stdout_free(csv_path, gp_path)) {
            sweep_report(&m.spec, &m.res, stdout);
            fflush(stdout);
        }
    }
    sweep_merge_free(&m);
    free(parts);
    free(ins);
    return rc;
}

int sweep_main(int argc, char **argv)
{
    if (argc > 1 && strcmp(argv[1], "merge") == 0)
        return merge_command(argc, argv);
    return sweep_command(argc, argv);
}

/* ------------------------------------------------------------------ */
/* Shards and jobs                                                     */

int cli_sweep_slurm_shard(const char *id, const char *min, const char *count,
                          const char *step, int *i, int *n, eva_diag *d)
{
    long vid, vmin, vcount, vstep = 1;
    if (!id || !min || !count)
        return eva_diag_set(d, NULL, 0, 0, "--shard auto: %s is not set (not a Slurm array "
                                           "job? give --shard I/N)",
                            !id ? "SLURM_ARRAY_TASK_ID"
                                : !min ? "SLURM_ARRAY_TASK_MIN" : "SLURM_ARRAY_TASK_COUNT");
    if (txt_parse_long(id, 0, 100000000, &vid, NULL) != 0 ||
        txt_parse_long(count, 1, 1000000, &vcount, NULL) != 0 ||
        txt_parse_long(min, 0, 100000000, &vmin, NULL) != 0 ||
        (step && *step && txt_parse_long(step, 1, 100000000, &vstep, NULL) != 0))
        return eva_diag_set(d, NULL, 0, 0, "--shard auto: the SLURM_ARRAY_TASK_* variables are "
                                           "not whole numbers (ID '%.20s', COUNT '%.20s')",
                            id, count);
    if (vid < vmin || (vid - vmin) % vstep != 0 || (vid - vmin) / vstep + 1 > vcount)
        return eva_diag_set(d, NULL, 0, 0, "--shard auto: task %ld is not one of %ld tasks from "
                                           "%ld in steps of %ld (an --array list with gaps? "
                                           "give --shard I/N)",
                            vid, vcount, vmin, vstep);
    *i = (int)((vid - vmin) / vstep + 1);
    *n = (int)vcount;
    return 0;
}

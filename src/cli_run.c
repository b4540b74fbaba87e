/* cli_run.c — `evadyn run SCENARIO [options]`: a headless run and its
 * outputs (SPEC §1). Every output is checked and opened before the run, so
 * a bad path fails at once and a run that ends by a signal leaves no
 * temporaries (fileio.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cliopt.h"
#include "diag.h"
#include "evadyn.h"
#include "fileio.h"
#include "inputs.h"
#include "load.h"
#include "model.h"
#include "muscle.h"
#include "report.h"
#include "scenario.h"
#include "sim.h"
#include "summary.h"

#define RUN_MAX_OUTPUTS 16

typedef struct {
    const char *scn_path;                  /* the scenario file */
    const char *sets[CLI_MAX_SETS];        /* --set KEY=VALUE, in order */
    int nset;                              /* how many */
    struct {
        eva_report_kind kind;              /* what to write */
        const char *path;                  /* where, "-" stdout */
        const char *opt;                   /* the option that asked, for messages */
    } out[RUN_MAX_OUTPUTS];
    int nout;                              /* outputs asked for */
    int table;                             /* 1: print the summary table */
    int check;                             /* 1: --check, exit 1 past a limit */
} run_opts;

/* The command line into o. Returns 0 or the exit status of a usage error. */
static int parse(int argc, char **argv, run_opts *o)
{
    int i, r;
    memset(o, 0, sizeof *o);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v = NULL;
        int k;
        if (strcmp(a, "--check") == 0) {
            o->check = 1;
            continue;
        }
        if ((r = cli_take_set(argc, argv, &i, o->sets, &o->nset)) < 0)
            return -r;
        if (r)
            continue;
        for (k = 0, r = 0; k < report_nformats && !r; k++) {
            const eva_report_format *f = &report_formats[k];
            if (!f->takes_file) {
                if ((r = strcmp(a, f->opt) == 0))
                    o->table = 1;
                continue;
            }
            if ((r = cli_take_file(argc, argv, &i, f->opt, f->dash_ok, &v)) < 0)
                return -r;
            if (r && !f->dash_ok && strcmp(v, "-") == 0)
                return cli_usage_error("%s needs a file name (its picture is written beside it)",
                                       f->opt);
            if (r && o->nout >= RUN_MAX_OUTPUTS)
                return cli_usage_error("too many outputs (limit %s)", "16");
            if (r) {
                o->out[o->nout].kind = f->kind;
                o->out[o->nout].path = v;
                o->out[o->nout].opt = f->opt;
                o->nout++;
            }
        }
        if (r)
            continue;
        if (a[0] == '-' && a[1] != '\0')
            return cli_usage_error("unknown option '%s' for 'run'", a);
        if (o->scn_path)
            return cli_usage_error("one scenario per run; extra argument '%s'", a);
        o->scn_path = a;
    }
    if (!o->scn_path)
        return cli_usage_error("'run' needs a scenario file%s", "");
    if (!o->table && o->nout == 0)
        o->table = 1;
    /* Standard output holds one format: two would interleave unreadably. */
    for (i = 0, r = o->table; i < o->nout; i++)
        if (strcmp(o->out[i].path, "-") == 0 && r++)
            return cli_usage_error("only one output can go to standard output ('-'); %s and "
                                   "another output both asked for it",
                                   o->out[i].opt);
    return 0;
}

/* Check every output against the inputs and each other, then open each.
 * Returns 0, or -1 with diag and nothing left open. */
static int open_outputs(const run_opts *o, const eva_scenario *s, eva_atomic *a, eva_diag *d)
{
    eva_named_path ins[2], outs[RUN_MAX_OUTPUTS];
    char mp[EVA_PATH_MAX];
    int i;
    scn_model_path(s, mp, sizeof mp);
    ins[0].path = o->scn_path;
    ins[0].role = "the scenario";
    ins[1].path = mp;
    ins[1].role = "its model";
    for (i = 0; i < o->nout; i++) {
        outs[i].path = o->out[i].path;
        outs[i].role = o->out[i].opt;
    }
    if (eva_outputs_check(outs, o->nout, ins, 2, d) != 0)
        return -1;
    for (i = 0; i < o->nout; i++)
        if (eva_atomic_open(&a[i], o->out[i].path, d) != 0) {
            while (i-- > 0)
                eva_atomic_abort(&a[i]);
            return -1;
        }
    return 0;
}

static void abort_outputs(eva_atomic *a, int n)
{
    int i;
    for (i = 0; i < n; i++)
        eva_atomic_abort(&a[i]);
}

/* "run stopped at t = T s: REASON (joint NAME)" on stderr. */
static void say_failure(const eva_task *t, const eva_result *res)
{
    int j = res->fail_joint;
    char buf[400];
    sim_fail_msg f = {SIM_FAIL_TEXT_TRAILING, "run stopped", 4, res->fail_t, 0.0,
                      j >= 0 && j < t->nq ? t->joint[j].name : NULL, res->fail_kind,
                      res->fail_reason};
    sim_fail_text(buf, sizeof buf, &f);
    fprintf(stderr, "evadyn: %s\n", buf);
}

typedef struct {
    eva_scenario scn;                      /* the scenario, overrides applied */
    eva_model model;                       /* its model */
    eva_task task;                         /* the scenario compiled against it */
    eva_inputs inputs;                     /* what the outputs echo of the scenario */
    eva_result res;                        /* the run */
    eva_summary sum;                       /* its summary */
    eva_atomic out[RUN_MAX_OUTPUTS];       /* outputs, open before the run */
} run_work;

int cli_run(int argc, char **argv)
{
    run_opts o;
    run_work *w;
    eva_diag d;
    eva_report_in in;
    int rc, i, write_failed = 0;

    /* Stage 1: the command line. */
    if ((rc = parse(argc, argv, &o)) != 0)
        return rc;
    w = malloc(sizeof *w);
    if (!w) {
        fprintf(stderr, "evadyn: out of memory\n");
        return EVA_EXIT_INPUT;
    }

    /* Stage 2: scenario, overrides and model; then the outputs, so that
     * nothing is computed for a file that cannot be written. */
    eva_diag_clear(&d);
    if (eva_load(o.scn_path, o.sets, o.nset, &w->scn, NULL, &w->model, &d) != 0 ||
        scn_compile(&w->scn, &w->model, &w->task, &d) != 0 ||
        sim_check(&w->model, &w->task, &d) != 0 ||
        open_outputs(&o, &w->scn, w->out, &d) != 0) {
        eva_diag_print(&d, stderr);
        free(w);
        return EVA_EXIT_INPUT;
    }

    /* A crew outside NASA's range runs, but says so (SPEC §10). */
    {
        char warn[256];
        if (inputs_warning(&w->model, warn, sizeof warn))
            fprintf(stderr, "evadyn: warning: %s: %s\n", w->scn.path, warn);
    }
    scn_warnings(&w->scn, stderr); /* keys the joint's mode or the suit ignores */

    /* Stage 3: run; a numerical failure still reports what was computed. */
    sim_result_init(&w->res);
    if (sim_run_task(NULL, &w->model, &w->task, &w->res, &d, NULL, NULL) ==
        EVA_OUTCOME_INVALID) {
        eva_diag_print(&d, stderr);
        abort_outputs(w->out, o.nout);
        sim_result_free(&w->res);
        free(w);
        return EVA_EXIT_INPUT;
    }
    sum_compute(&w->task, &w->res, &w->sum);
    inputs_of(&w->scn, &w->inputs);
    in.model = &w->model;
    in.task = &w->task;
    in.inputs = &w->inputs;
    in.res = &w->res;
    in.sum = &w->sum;

    /* Stage 4: outputs, each committed whole or not at all. */
    if (o.table)
        report_table(&in, stdout);
    for (i = 0; i < o.nout; i++)
        if (report_write_atomic(&in, o.out[i].kind, &w->out[i], &d) != 0) {
            eva_diag_print(&d, stderr);
            write_failed = 1;
        }
    if (w->res.failed)
        say_failure(&w->task, &w->res);

    if (write_failed)
        rc = EVA_EXIT_INPUT;
    else if (w->res.failed)
        rc = EVA_EXIT_SIM;
    else if (o.check && w->sum.exceeded)
        rc = EVA_EXIT_LIMIT;
    else
        rc = EVA_EXIT_OK;
    sim_result_free(&w->res);
    free(w);
    return rc;
}

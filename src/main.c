/* main.c — the evadyn command line (SPEC §1).
 *
 *   evadyn [SCENARIO]            explorer
 *   evadyn run SCENARIO [opts]   headless run
 *   evadyn script FILE|-         scripted session
 *   evadyn model FILE.sd         describe a model
 *   evadyn sweep SCENARIO ...    parameter sweep
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_sweep.h"
#include "cliopt.h"
#include "diag.h"
#include "evadyn.h"
#include "compare.h"
#include "explorer.h"
#include "fileio.h"
#include "load.h"
#include "model.h"
#include "report.h"
#include "scenario.h"
#include "sdfile.h"
#include "session.h"
#include "sim.h"
#include "summary.h"
#include "sweep.h"

static const char usage_text[] =
    "usage: evadyn [SCENARIO]                 interactive explorer (default: sts63-compliant)\n"
    "       evadyn run SCENARIO [options]     headless run\n"
    "       evadyn script FILE|-              scripted session, one command a line\n"
    "       evadyn model FILE.sd              describe a system description file\n"
    "       evadyn sweep SCENARIO --vary KEY=FROM:TO:N [--vary ...] [options]\n"
    "       evadyn sweep merge PART.csv... [--csv FILE] [--gnuplot FILE] [--table]\n"
    "       evadyn compare A.eva [B.eva] [--vs KEY=VALUE ...] [options]\n"
    "       evadyn --help | --version\n"
    "\n"
    "run options:\n"
    "  --set KEY=VALUE   override a scenario key (repeatable), e.g.\n"
    "                    --set trajectory.radius=0.1 --set joint.hip.stiffness=200\n"
    "  --table           print the summary table (default when no other output)\n"
    "  --csv FILE|-      time series as CSV\n"
    "  --json FILE|-     summary as JSON\n"
    "  --gnuplot FILE    self-contained gnuplot script (gnuplot FILE renders a PNG)\n"
    "  --mot FILE        joint angles as an OpenSim motion file\n"
    "  --sto FILE        joint torques as an OpenSim storage file\n"
    "  --report FILE     self-contained HTML page for a review (figures need gnuplot)\n"
    "  --check           exit 1 when any limit is exceeded\n"
    "\n"
    "sweep options:\n"
    "  --vary KEY=FROM:TO:N  vary a key over N values (one or two keys)\n"
    "  --set KEY=VALUE       override a key for every cell (repeatable)\n"
    "  --jobs N              parallel workers (default: the CPUs this process may use,\n"
    "                        at most SLURM_CPUS_PER_TASK)\n"
    "  --csv FILE|-          one row per combination\n"
    "  --gnuplot FILE|-      gnuplot script of the map (gnuplot FILE renders a PNG)\n"
    "  --shard I/N|auto      run slice I of N (1-based) of the combinations; auto: from\n"
    "                        a Slurm array job (SLURM_ARRAY_TASK_ID, _MIN, _COUNT)\n"
    "  --boundary KEY        bisect KEY (a --vary key) for the largest value within\n"
    "                        limits at each value of the other key: fewer cells\n"
    "\n"
    "sweep merge options:\n"
    "  --csv FILE|-          the whole sweep's CSV from the shards' CSVs\n"
    "  --gnuplot FILE|-      its gnuplot map\n"
    "  --table               the map, boundary and counts (default unless - is used)\n"
    "\n"
    "compare options (two scenarios, or one and its --vs changes):\n"
    "  --vs KEY=VALUE        change a key of side B only (repeatable)\n"
    "  --set KEY=VALUE       override a key on both sides (repeatable)\n"
    "  --table               side-by-side table (default when no other output)\n"
    "  --json FILE|-         both summaries and their differences (B - A)\n"
    "  --gnuplot FILE        both runs overlaid, one panel per joint\n"
    "  --report FILE         self-contained HTML page of the comparison\n"
    "\n"
    "exit status: 0 ok, 1 limit exceeded (--check), 2 usage or input error,\n"
    "3 the simulation could not be carried out.\n"
    "Scenario keys, model format, explorer keys: see evadyn(1).\n";

typedef struct {
    eva_report_kind kind;  /* what to write */
    const char *path;      /* where, "-" stdout */
    const char *opt;       /* the option that asked for it, for messages */
} output_req;

static int cmd_run(int argc, char **argv)
{
    const char *scn_path = NULL;
    const char *sets[256];
    output_req outs[16];
    int nset = 0, nout = 0, table = 0, check = 0, i, rc;
    eva_scenario *s;
    eva_model *m;
    eva_result res;
    eva_summary sum;
    eva_diag d;
    eva_report_in in;
    static const struct {
        const char *opt;
        eva_report_kind kind;
    } kinds[] = {
        {"--csv", EVA_REPORT_CSV},   {"--json", EVA_REPORT_JSON}, {"--gnuplot", EVA_REPORT_GNUPLOT},
        {"--mot", EVA_REPORT_MOT},   {"--sto", EVA_REPORT_STO},   {"--report", EVA_REPORT_HTML},
    };

    /* Stage 1: the command line. */
    for (i = 2; i < argc; i++) {
        const char *a = argv[i], *v;
        size_t k;
        int matched = 0;
        if (strcmp(a, "--table") == 0) {
            table = 1;
            continue;
        }
        if (strcmp(a, "--check") == 0) {
            check = 1;
            continue;
        }
        if (cli_is_opt(a, "--set")) {
            if (!(v = cli_opt_value(argc, argv, &i, "--set")))
                return cli_usage_error("%s needs KEY=VALUE", a);
            if (nset >= (int)(sizeof sets / sizeof sets[0]))
                return cli_usage_error("too many --set options (limit %s)", "256");
            sets[nset++] = v;
            continue;
        }
        for (k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
            if (cli_is_opt(a, kinds[k].opt)) {
                if (!(v = cli_opt_value(argc, argv, &i, kinds[k].opt)) || !*v)
                    return cli_usage_error("%s needs a file name", kinds[k].opt);
                if (nout >= (int)(sizeof outs / sizeof outs[0]))
                    return cli_usage_error("too many outputs%s", "");
                outs[nout].kind = kinds[k].kind;
                outs[nout].path = v;
                outs[nout].opt = kinds[k].opt;
                nout++;
                matched = 1;
                break;
            }
        }
        if (matched)
            continue;
        if (a[0] == '-' && a[1] != '\0')
            return cli_usage_error("unknown option '%s' for 'run'", a);
        if (scn_path)
            return cli_usage_error("one scenario per run; extra argument '%s'", a);
        scn_path = a;
    }
    if (!scn_path)
        return cli_usage_error("'run' needs a scenario file%s", "");
    if (!table && nout == 0)
        table = 1;

    /* Stage 2: load scenario, overrides and model. */
    s = malloc(sizeof *s);
    m = malloc(sizeof *m);
    if (!s || !m) {
        free(s);
        free(m);
        fprintf(stderr, "evadyn: out of memory\n");
        return EVA_EXIT_INPUT;
    }
    eva_diag_clear(&d);
    if (eva_load(scn_path, sets, nset, s, NULL, m, &d) != 0 || sim_check(m, s, &d) != 0) {
        eva_diag_print(&d, stderr);
        free(s);
        free(m);
        return EVA_EXIT_INPUT;
    }

    /* Every output can be written and overwrites no input: checked before
     * the (possibly long) run. */
    {
        eva_named_path ins[2], op[16];
        char mp[EVA_PATH_MAX];
        scn_model_path(s, mp, sizeof mp);
        ins[0].path = scn_path;
        ins[0].role = "the scenario";
        ins[1].path = mp;
        ins[1].role = "its model";
        for (i = 0; i < nout; i++) {
            op[i].path = outs[i].path;
            op[i].role = outs[i].opt;
        }
        if (eva_outputs_check(op, nout, ins, 2, &d) != 0) {
            eva_diag_print(&d, stderr);
            free(s);
            free(m);
            return EVA_EXIT_INPUT;
        }
    }

    /* Stage 3: run; a numerical failure still reports what was computed. */
    sim_result_init(&res);
    rc = sim_run(m, s, &res, &d);
    if (rc < 0) {
        eva_diag_print(&d, stderr);
        sim_result_free(&res);
        free(s);
        free(m);
        return EVA_EXIT_INPUT;
    }
    sum_compute(s, &res, &sum);
    in.model = m;
    in.scn = s;
    in.res = &res;
    in.sum = &sum;

    /* Stage 4: outputs, each written atomically. */
    if (table)
        report_table(&in, stdout);
    for (i = 0; i < nout; i++) {
        if (report_write_file(&in, outs[i].kind, outs[i].path, &d) != 0) {
            eva_diag_print(&d, stderr);
            rc = -2;
        }
    }
    if (res.failed)
        fprintf(stderr, "evadyn: run stopped at t = %.4g s: %s%s%s%s\n", res.fail_t,
                res.fail_reason, res.fail_joint >= 0 ? " (joint " : "",
                res.fail_joint >= 0 ? s->joint[res.fail_joint].name : "",
                res.fail_joint >= 0 ? ")" : "");
    fflush(stdout);

    if (rc == -2)
        rc = EVA_EXIT_INPUT;
    else if (res.failed)
        rc = EVA_EXIT_SIM;
    else if (check && sum.exceeded)
        rc = EVA_EXIT_LIMIT;
    else
        rc = EVA_EXIT_OK;
    sim_result_free(&res);
    free(s);
    free(m);
    return rc;
}

static int cmd_model(int argc, char **argv)
{
    eva_model *m;
    eva_diag d;
    if (argc != 3)
        return cli_usage_error("'model' needs exactly one .sd file%s", "");
    m = malloc(sizeof *m);
    if (!m)
        return EVA_EXIT_INPUT;
    eva_diag_clear(&d);
    if (sdfile_read(argv[2], m, &d) != 0) {
        eva_diag_print(&d, stderr);
        free(m);
        return EVA_EXIT_INPUT;
    }
    eva_model_print(m, stdout);
    free(m);
    return EVA_EXIT_OK;
}

int main(int argc, char **argv)
{
    const char *cmd = argc > 1 ? argv[1] : NULL;
    char path[EVA_PATH_MAX];

    if (cmd && (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 ||
                strcmp(cmd, "help") == 0)) {
        fputs(usage_text, stdout);
        return EVA_EXIT_OK;
    }
    /* `evadyn run --help` and friends: the usage, which covers every
     * command's options (a file named --help can still be given as
     * ./--help). */
    if (cmd && (strcmp(cmd, "run") == 0 || strcmp(cmd, "sweep") == 0 ||
                strcmp(cmd, "script") == 0 || strcmp(cmd, "model") == 0 ||
                strcmp(cmd, "compare") == 0)) {
        int i;
        for (i = 2; i < argc; i++)
            if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
                fputs(usage_text, stdout);
                return EVA_EXIT_OK;
            }
    }
    if (cmd && (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0)) {
        printf("evadyn %s\n", EVA_VERSION);
        return EVA_EXIT_OK;
    }
    if (cmd && strcmp(cmd, "run") == 0)
        return cmd_run(argc, argv);
    if (cmd && strcmp(cmd, "model") == 0)
        return cmd_model(argc, argv);
    if (cmd && strcmp(cmd, "script") == 0) {
        if (argc != 3)
            return cli_usage_error("'script' needs one file (or - for standard input)%s", "");
        return ses_script(argv[2], stdout, stderr);
    }
    if (cmd && strcmp(cmd, "sweep") == 0)
        return sweep_main(argc - 1, argv + 1);
    if (cmd && strcmp(cmd, "compare") == 0)
        return cmp_main(argc - 1, argv + 1);
    if (cmd && cmd[0] == '-')
        return cli_usage_error("unknown option '%s'", cmd);
    if (argc > 2)
        return cli_usage_error("the explorer takes one scenario; extra argument '%s'", argv[2]);

    /* The explorer, on the given scenario or the installed default. */
    if (!cmd) {
        if (eva_default_scenario(argv[0], "sts63-compliant.eva", path, sizeof path) != 0) {
            fprintf(stderr, "evadyn: cannot find the default scenario sts63-compliant.eva "
                            "(set EVADYN_PRESETS or give a scenario file)\n");
            return EVA_EXIT_INPUT;
        }
        cmd = path;
    }
    return explorer_main(cmd, argv[0]);
}

/* main.c — the evadyn command line (SPEC §1): usage, and the dispatch to
 * the front ends (cli.h, sweep_main, explorer_main).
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

#include "cli.h"
#include "report.h"
#include "cli_sweep.h"
#include "cliopt.h"
#include "evadyn.h"
#include "compare.h"
#include "explorer.h"
#include "fileio.h"
#include "load.h"
#include "sweep.h"

/* Up to the run output formats. */
static const char usage_text[] =
    "usage: evadyn [SCENARIO]                 interactive explorer (default: sts63-compliant)\n"
    "       evadyn run SCENARIO [options]     headless run\n"
    "       evadyn script FILE|-              scripted session, one command a line\n"
    "       evadyn model FILE.sd              describe a system description file\n"
    "       evadyn model SCENARIO.eva [--set KEY=VALUE ...] [--write FILE.sd]\n"
    "                                         the model a scenario builds ([crew], [payload])\n"
    "       evadyn sweep SCENARIO --vary KEY=FROM:TO:N [--vary ...] [options]\n"
    "       evadyn sweep merge PART.csv... [--csv FILE] [--gnuplot FILE] [--table]\n"
    "       evadyn compare A.eva [B.eva] [--vs KEY=VALUE ...] [options]\n"
    "       evadyn --help | --version\n"
    "\n"
    "run options:\n"
    "  --set KEY=VALUE   override a scenario key (repeatable), e.g.\n"
    "                    --set trajectory.radius=0.1 --set joint.hip.stiffness=200\n"
    ;

/* After the run output formats, which report_formats[] lists. */
static const char usage_tail[] =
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
    "model options (with a scenario):\n"
    "  --set KEY=VALUE       override a scenario key (repeatable)\n"
    "  --write FILE.sd|-     write the model as a system description file (SD/FAST reads it)\n"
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
    "paths: trajectory.shape = path follows [segment.N] sections (kind line | rotate |\n"
    "hold | arc, duration, to, turn, radius, center_angle, sweep, profile minjerk |\n"
    "constant | smooth, ramp), e.g. --set segment.1.to=\"0.5 0\" --vary segment.1.duration=5:30:6;\n"
    "a path leaving the driven joints' reach stops the run there (exit 3).\n"
    "\n"
    "suit and strength (SPEC 11): --set suit.model=emu adds the suit's torque; its emu\n"
    "values are UNCALIBRATED placeholders (bounded by the pressurised-cylinder torque\n"
    "p*pi*D^3/8 with assumed diameters, not measured EMU data). joint.NAME.strength=\n"
    "anderson2007 gives hip, knee and ankle strength by angle and rate. Limits are\n"
    "checked on the muscle torque (torque - suit); load measures are estimates.\n"
    "Scenario keys, model format, explorer keys: see evadyn(1).\n";

/* The usage: the run options' formats come from report_formats[], the
 * one table the run command line and the script read too. */
static void print_usage(FILE *out)
{
    int k;
    fputs(usage_text, out);
    for (k = 0; k < report_nformats; k++) {
        const eva_report_format *f = &report_formats[k];
        char label[32];
        snprintf(label, sizeof label, "%s%s", f->opt,
                 !f->takes_file ? "" : f->dash_ok ? " FILE|-" : " FILE");
        fprintf(out, "  %-17s %s\n", label, f->help);
    }
    fputs(usage_tail, out);
}

int main(int argc, char **argv)
{
    const char *cmd = argc > 1 ? argv[1] : NULL;
    char path[EVA_PATH_MAX];

    if (cmd && (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 ||
                strcmp(cmd, "help") == 0)) {
        print_usage(stdout);
        return cli_finish_stdout(EVA_EXIT_OK);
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
                print_usage(stdout);
                return cli_finish_stdout(EVA_EXIT_OK);
            }
    }
    if (cmd && (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0)) {
        printf("evadyn %s\n", EVA_VERSION);
        return cli_finish_stdout(EVA_EXIT_OK);
    }
    /* Headless commands: a signal removes the temporaries of outputs being
     * written, and a write error on standard output is an error. */
    if (cmd && (strcmp(cmd, "run") == 0 || strcmp(cmd, "sweep") == 0 ||
                strcmp(cmd, "script") == 0 || strcmp(cmd, "model") == 0 ||
                strcmp(cmd, "compare") == 0))
        eva_atomic_cleanup_on_signals();
    if (cmd && strcmp(cmd, "run") == 0)
        return cli_finish_stdout(cli_run(argc - 1, argv + 1));
    if (cmd && strcmp(cmd, "model") == 0)
        return cli_finish_stdout(cli_model(argc - 1, argv + 1));
    if (cmd && strcmp(cmd, "script") == 0)
        return cli_finish_stdout(cli_script_main(argc - 1, argv + 1));
    if (cmd && strcmp(cmd, "sweep") == 0)
        return cli_finish_stdout(sweep_main(argc - 1, argv + 1));
    if (cmd && strcmp(cmd, "compare") == 0)
        return cli_finish_stdout(cmp_main(argc - 1, argv + 1));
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

/* cli.h — the command-line front ends (SPEC §1). Each takes its command's
 * arguments (argv[0] is the command word), prints its own messages and
 * returns the exit status (evadyn.h); main.c dispatches to them. The
 * engine modules they call (sim, session, sweep, report) touch neither
 * argv, nor stderr, nor exit codes.
 *
 *   cli_run.c     evadyn run SCENARIO [options]
 *   cli_model.c   evadyn model FILE.sd
 *   cli_script.c  evadyn script FILE|-
 *   cliopt.c      the option helpers they share
 */
#ifndef EVA_CLI_H
#define EVA_CLI_H

#include <stdio.h>

int cli_run(int argc, char **argv);
int cli_model(int argc, char **argv);
int cli_script_main(int argc, char **argv);

/* Run a scripted session from path ("-" = standard input, named
 * "<stdin>"). The first error (unknown command, bad value, unreadable
 * file, a run that cannot start, a write error on out) is printed on err
 * as "evadyn: FILE:LINE: message", control bytes escaped, and stops the
 * script with status 2. A simulation that fails numerically is reported
 * the same way but does not stop the script. At the end the status is 3
 * when the last run failed numerically, 0 otherwise. */
int cli_script(const char *path, FILE *out, FILE *err);

#endif

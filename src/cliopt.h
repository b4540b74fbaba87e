/* cliopt.h — command-line helpers shared by the front ends (cli_run.c,
 * cli_model.c, cli_script.c, the sweep's): option values, --set lists,
 * output options, and the end of standard output. */
#ifndef EVA_CLIOPT_H
#define EVA_CLIOPT_H

#include <stdio.h>

#define CLI_MAX_SETS 256     /* --set options on one command line */

/* Print "evadyn: " fmt (with one %s argument) and the --help hint to
 * stderr; returns EVA_EXIT_INPUT. */
int cli_usage_error(const char *fmt, const char *arg);

/* 1 when argument a is option `name`, alone or as "name=VALUE". */
int cli_is_opt(const char *a, const char *name);

/* The value of option `name` at argv[*i]: "--opt VALUE" (advancing *i) or
 * "--opt=VALUE"; NULL when it is missing. */
const char *cli_opt_value(int argc, char **argv, int *i, const char *name);

/* --set KEY=VALUE at argv[*i], appended to sets[*nset] (at most
 * CLI_MAX_SETS). Returns 1 when taken, 0 when argv[*i] is another option,
 * or the exit status of a usage error (already printed) as a negative
 * number. */
int cli_take_set(int argc, char **argv, int *i, const char **sets, int *nset);

/* An output option `opt` FILE at argv[*i] into *path (dash_ok: "-" is
 * standard output). Same returns as cli_take_set. */
int cli_take_file(int argc, char **argv, int *i, const char *opt, int dash_ok,
                  const char **path);

/* 0 when everything written to `out` so far reached it; otherwise says
 * once on `err` "evadyn: standard output: write error: ..." and returns
 * -1 (`> /dev/full`). */
int cli_out_check(FILE *out, FILE *err);

/* The end of a headless command: flush and close standard output; a write
 * error turns status rc into EVA_EXIT_INPUT. */
int cli_finish_stdout(int rc);

#endif

/* cliopt.h — small command-line helpers shared by the subcommands. */
#ifndef EVA_CLIOPT_H
#define EVA_CLIOPT_H

/* Print "evadyn: " fmt (with one %s argument) and the --help hint to
 * stderr; returns EVA_EXIT_INPUT. */
int cli_usage_error(const char *fmt, const char *arg);

/* 1 when argument a is option `name`, alone or as "name=VALUE". */
int cli_is_opt(const char *a, const char *name);

/* The value of option `name` at argv[*i]: "--opt VALUE" (advancing *i) or
 * "--opt=VALUE"; NULL when it is missing. */
const char *cli_opt_value(int argc, char **argv, int *i, const char *name);

#endif

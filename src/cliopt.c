/* cliopt.c — small command-line helpers shared by the subcommands. */
#include "cliopt.h"

#include <stdio.h>
#include <string.h>

#include "evadyn.h"

int cli_usage_error(const char *fmt, const char *arg)
{
    fprintf(stderr, "evadyn: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\nTry 'evadyn --help'.\n");
    return EVA_EXIT_INPUT;
}

int cli_is_opt(const char *a, const char *name)
{
    size_t n = strlen(name);
    return strncmp(a, name, n) == 0 && (a[n] == '\0' || a[n] == '=');
}

const char *cli_opt_value(int argc, char **argv, int *i, const char *name)
{
    size_t n = strlen(name);
    const char *a = argv[*i];
    if (strncmp(a, name, n) == 0 && a[n] == '=')
        return a + n + 1;
    if (strcmp(a, name) == 0 && *i + 1 < argc)
        return argv[++*i];
    return NULL;
}

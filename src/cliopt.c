/* cliopt.c — command-line helpers shared by the front ends. */
#include "cliopt.h"

#include <errno.h>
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

int cli_take_set(int argc, char **argv, int *i, const char **sets, int *nset)
{
    const char *v;
    if (!cli_is_opt(argv[*i], "--set"))
        return 0;
    if (!(v = cli_opt_value(argc, argv, i, "--set")))
        return -cli_usage_error("%s needs KEY=VALUE", "--set");
    if (*nset >= CLI_MAX_SETS)
        return -cli_usage_error("too many --set options (limit %s)", "256");
    sets[(*nset)++] = v;
    return 1;
}

int cli_take_file(int argc, char **argv, int *i, const char *opt, int dash_ok,
                  const char **path)
{
    const char *v;
    if (!cli_is_opt(argv[*i], opt))
        return 0;
    if (!(v = cli_opt_value(argc, argv, i, opt)) || !*v)
        return -cli_usage_error(dash_ok ? "%s needs a file name (or - for standard output)"
                                        : "%s needs a file name",
                                opt);
    *path = v;
    return 1;
}

static int out_reported; /* the write error on standard output was told */

/* Say it once; errno is the failed write's when known (a stream that
 * failed earlier keeps only its error flag). */
static void say_out_error(FILE *err, int e)
{
    if (out_reported)
        return;
    if (e)
        fprintf(err, "evadyn: standard output: write error: %s\n", strerror(e));
    else
        fprintf(err, "evadyn: standard output: write error\n");
    out_reported = 1;
}

int cli_out_check(FILE *out, FILE *err)
{
    errno = 0;
    if (fflush(out) == 0 && !ferror(out))
        return 0;
    say_out_error(err, errno);
    return -1;
}

int cli_finish_stdout(int rc)
{
    if (cli_out_check(stdout, stderr) != 0)
        return EVA_EXIT_INPUT;
    errno = 0;
    if (fclose(stdout) != 0) {
        say_out_error(stderr, errno);
        return EVA_EXIT_INPUT;
    }
    return rc;
}

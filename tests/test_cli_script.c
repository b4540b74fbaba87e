/* test_cli_script.c — `evadyn script`: scripts with their exit status and
 * the script's positions in messages, control bytes escaped, write errors
 * on the output. Runs with cwd = tests/ (presets at ../presets/). */
#define _GNU_SOURCE
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include "testutil.h"
#include "scratch.h"

#include "cli.h"
#include "evadyn.h"

#define FIXED "../presets/sts63-fixed.eva"

/* ---- scripts ------------------------------------------------------------------ */

static int script(const char *text, char **out, char **err)
{
    char path[PATH_MAX];
    size_t lo = 0, le = 0;
    FILE *fo, *fe;
    int rc;
    scratch_path(path, sizeof path, "script.txt");
    scratch_write(path, text);
    fo = open_memstream(out, &lo);
    fe = open_memstream(err, &le);
    rc = cli_script(path, fo, fe);
    fclose(fo);
    fclose(fe);
    return rc;
}

static void test_script_ok(void **state)
{
    char *out, *err;
    (void)state;
    assert_int_equal(script("# a scripted session\n"
                            "load " FIXED "\n"
                            "\n"
                            "set trajectory.radius 0.05\n"
                            "get trajectory.radius\n"
                            "run\n"
                            "table\n",
                            &out, &err),
                     0);
    assert_non_null(strstr(out, "trajectory.radius = 0.05"));
    assert_non_null(strstr(out, "run: "));
    assert_string_equal(err, "");
    free(out);
    free(err);
}

static void test_script_error_line(void **state)
{
    char *out, *err, expect[PATH_MAX + 64];
    (void)state;
    assert_int_equal(script("load " FIXED "\n"
                            "set trajectory.radius 0.1\n"
                            "set trajectory.radius banana\n"
                            "get trajectory.radius\n",
                            &out, &err),
                     EVA_EXIT_INPUT);
    snprintf(expect, sizeof expect, "evadyn: %s/script.txt:3: ", scratch_dir());
    assert_true(strncmp(err, expect, strlen(expect)) == 0);
    assert_non_null(strstr(err, "trajectory.radius"));
    /* stopped at the first error: line 4 did not run */
    assert_null(strstr(out, "trajectory.radius ="));
    free(out);
    free(err);
    /* an unknown command, and a command before any load */
    assert_int_equal(script("\n# nothing yet\nrun\n", &out, &err), EVA_EXIT_INPUT);
    snprintf(expect, sizeof expect, "evadyn: %s/script.txt:3: no scenario loaded", scratch_dir());
    assert_true(strncmp(err, expect, strlen(expect)) == 0);
    free(out);
    free(err);
    /* a bad scenario file names both places */
    {
        char bad[256], text[300];
        scratch_path(bad, sizeof bad, "bad.eva");
        scratch_write(bad, "[scenario]\nname = x\n[trajectory]\nradius = -2\n");
        snprintf(text, sizeof text, "load %s\n", bad);
        assert_int_equal(script(text, &out, &err), EVA_EXIT_INPUT);
        snprintf(expect, sizeof expect, "evadyn: %s/script.txt:1: %s", scratch_dir(), bad);
        assert_true(strncmp(err, expect, strlen(expect)) == 0);
        free(out);
        free(err);
    }
    /* a run that cannot start stops the script */
    assert_int_equal(script("load " FIXED "\nset joint.wrist.mode fixed\nrun\nget "
                            "trajectory.radius\n",
                            &out, &err),
                     EVA_EXIT_INPUT);
    snprintf(expect, sizeof expect, "evadyn: %s/script.txt:3: ", scratch_dir());
    assert_true(strncmp(err, expect, strlen(expect)) == 0);
    assert_null(strstr(out, "trajectory.radius ="));
    free(out);
    free(err);
}

static void test_script_sim_failure(void **state)
{
    char *out, *err, expect[PATH_MAX + 64];
    (void)state;
    /* a failed run is reported and the script goes on; status 3 at the end */
    assert_int_equal(script("load " FIXED "\n"
                            "set trajectory.radius 1\n"
                            "run\n"
                            "get trajectory.radius\n",
                            &out, &err),
                     EVA_EXIT_SIM);
    snprintf(expect, sizeof expect, "evadyn: %s/script.txt:3: simulation failed at t=", scratch_dir());
    assert_true(strncmp(err, expect, strlen(expect)) == 0);
    assert_non_null(strstr(out, "trajectory.radius = 1"));
    free(out);
    free(err);
    /* when a later run succeeds, the status is 0 again */
    assert_int_equal(script("load " FIXED "\n"
                            "set trajectory.radius 1\n"
                            "run\n"
                            "undo\n"
                            "run\n",
                            &out, &err),
                     EVA_EXIT_OK);
    free(out);
    free(err);
}

static void test_script_missing_file(void **state)
{
    char *out = NULL, *err = NULL;
    size_t lo = 0, le = 0;
    FILE *fo = open_memstream(&out, &lo), *fe = open_memstream(&err, &le);
    (void)state;
    assert_int_equal(cli_script("/no/such/script", fo, fe), EVA_EXIT_INPUT);
    fclose(fo);
    fclose(fe);
    assert_true(strncmp(err, "evadyn: /no/such/script: ", 25) == 0);
    free(out);
    free(err);
}

static void test_script_long_line(void **state)
{
    char *text = malloc(EVA_LINE_MAX + 200), *out, *err, expect[PATH_MAX + 64];
    (void)state;
    strcpy(text, "load " FIXED "\nset scenario.name ");
    memset(text + strlen(text), 'x', EVA_LINE_MAX + 10);
    strcpy(text + strlen("load " FIXED "\nset scenario.name ") + EVA_LINE_MAX + 10, "\nrun\n");
    assert_int_equal(script(text, &out, &err), EVA_EXIT_INPUT);
    snprintf(expect, sizeof expect, "evadyn: %s/script.txt:2: line is longer", scratch_dir());
    assert_true(strncmp(err, expect, strlen(expect)) == 0);
    free(text);
    free(out);
    free(err);
}

/* A script line echoed in a message keeps its control bytes out of the
 * terminal: ESC and BEL come out as \x1b and \x07. */
static void test_script_control_bytes_escaped(void **state)
{
    char *out, *err;
    (void)state;
    assert_int_equal(script("frobnicate\033]0;pwned\007\n", &out, &err), EVA_EXIT_INPUT);
    assert_null(strchr(err, '\033'));
    assert_null(strchr(err, '\007'));
    assert_non_null(strstr(err, "frobnicate\\x1b]0;pwned\\x07"));
    free(out);
    free(err);
}

/* A write error on the output stops the script with status 2 and one
 * message. */
static void test_script_output_error(void **state)
{
    char path[PATH_MAX];
    char *err = NULL;
    size_t le = 0;
    FILE *fo = fopen("/dev/full", "w"), *fe;
    int rc;
    (void)state;
    if (!fo)
        skip();
    scratch_path(path, sizeof path, "full.txt");
    scratch_write(path, "help\nhelp\n");
    fe = open_memstream(&err, &le);
    rc = cli_script(path, fo, fe);
    fclose(fe);
    fclose(fo);
    assert_int_equal(rc, EVA_EXIT_INPUT);
    assert_non_null(strstr(err, "standard output: write error"));
    assert_null(strstr(strstr(err, "write error") + 1, "write error")); /* said once */
    free(err);
}

/* A FIFO as the script is refused at once, not waited on. */
static void test_script_fifo_refused(void **state)
{
    char path[PATH_MAX];
    char *out = NULL, *err = NULL;
    size_t lo = 0, le = 0;
    FILE *fo, *fe;
    (void)state;
    scratch_path(path, sizeof path, "script.fifo");
    assert_int_equal(mkfifo(path, 0600), 0);
    fo = open_memstream(&out, &lo);
    fe = open_memstream(&err, &le);
    alarm(10);
    assert_int_equal(cli_script(path, fo, fe), EVA_EXIT_INPUT);
    alarm(0);
    fclose(fo);
    fclose(fe);
    assert_non_null(strstr(err, "FIFO"));
    free(out);
    free(err);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_script_ok),
        cmocka_unit_test(test_script_error_line),
        cmocka_unit_test(test_script_sim_failure),
        cmocka_unit_test(test_script_missing_file),
        cmocka_unit_test(test_script_long_line),
        cmocka_unit_test(test_script_control_bytes_escaped),
        cmocka_unit_test(test_script_output_error),
        cmocka_unit_test(test_script_fifo_refused),
    };
    return cmocka_run_group_tests(tests, scratch_setup, scratch_teardown);
}

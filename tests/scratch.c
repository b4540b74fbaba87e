/* scratch.c — see scratch.h. */
#define _GNU_SOURCE
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "scratch.h"

static char dir[128];   /* the directory, "" before setup */

int scratch_setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/evadyn-test-XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

int scratch_teardown(void **state)
{
    char cmd[sizeof dir + 16];
    (void)state;
    if (!dir[0])
        return 0;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    dir[0] = '\0';
    return system(cmd) == 0 ? 0 : -1;
}

const char *scratch_dir(void)
{
    return dir;
}

void scratch_path(char *buf, size_t n, const char *name)
{
    assert_true(strlen(dir) + strlen(name) + 2 <= n);
    snprintf(buf, n, "%s/%s", dir, name);
}

void scratch_write(const char *path, const char *text)
{
    FILE *fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    assert_int_equal(fclose(fp), 0);
}

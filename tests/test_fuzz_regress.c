/* test_fuzz_regress.c — replay the fuzz seed corpora (fuzz/corpus/NAME/)
 * and every input the fuzzer ever crashed on (tests/fuzz-regress/NAME/)
 * through the same entry points the libFuzzer harnesses use
 * (fuzz/fuzz_targets.h), without libFuzzer. An input that breaks an
 * invariant aborts this binary, after printing the file name.
 *
 * Run from tests/ (as tests/run_tests.sh does) or from the top of the tree;
 * EVADYN_SRCDIR overrides where the tree is.
 */
#include <dirent.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <cmocka.h>

#include "../fuzz/fuzz_targets.h"

typedef int (*target_fn)(const uint8_t *data, size_t size);

static const char *src_root(void)
{
    static const char *const tries[] = {".", "..", "../.."};
    const char *env = getenv("EVADYN_SRCDIR");
    struct stat st;
    size_t i;
    if (env && *env)
        return env;
    for (i = 0; i < sizeof tries / sizeof tries[0]; i++) {
        char p[EVA_PATH_MAX];
        snprintf(p, sizeof p, "%s/fuzz/fuzz_targets.h", tries[i]);
        if (stat(p, &st) == 0)
            return tries[i];
    }
    return ".";
}

static int setup(void **state)
{
    (void)state;
    return ft_init(src_root());
}

static int teardown(void **state)
{
    (void)state;
    ft_cleanup();
    return 0;
}

static int cmp_names(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Feed every regular file of root/sub/name to fn, in name order. Returns the
 * number of files, -1 when the directory does not exist. */
static int replay_dir(const char *sub, const char *name, target_fn fn)
{
    char dir[EVA_PATH_MAX], path[EVA_PATH_MAX * 2];
    char *names[4096];
    DIR *dp;
    struct dirent *e;
    int n = 0, i;
    snprintf(dir, sizeof dir, "%s/%s/%s", src_root(), sub, name);
    dp = opendir(dir);
    if (!dp)
        return -1;
    while ((e = readdir(dp)) && n < (int)(sizeof names / sizeof names[0])) {
        if (e->d_name[0] == '.')
            continue;
        names[n] = strdup(e->d_name);
        assert_non_null(names[n]);
        n++;
    }
    closedir(dp);
    qsort(names, (size_t)n, sizeof names[0], cmp_names);
    for (i = 0; i < n; i++) {
        struct stat st;
        FILE *fp;
        uint8_t *buf;
        size_t got;
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        if (stat(path, &st) != 0 || !S_ISREG(st.st_mode)) {
            free(names[i]);
            continue;
        }
        fp = fopen(path, "rb");
        assert_non_null(fp);
        buf = malloc((size_t)st.st_size + 1);
        assert_non_null(buf);
        got = fread(buf, 1, (size_t)st.st_size, fp);
        fclose(fp);
        assert_int_equal(got, (size_t)st.st_size);
        /* Named before it runs: an abort leaves the culprit in the log. */
        fprintf(stderr, "replay %s\n", path);
        fn(buf, got);
        free(buf);
        free(names[i]);
    }
    return n;
}

static void replay(const char *name, target_fn fn)
{
    int seeds = replay_dir("fuzz/corpus", name, fn);
    int regress = replay_dir("tests/fuzz-regress", name, fn);
    /* The seed corpus must be there; the regression corpus may be empty. */
    assert_true(seeds > 0);
    print_message("%s: %d seed inputs, %d regression inputs\n", name, seeds,
                  regress < 0 ? 0 : regress);
}

static void test_sdfile(void **state)
{
    (void)state;
    replay("sdfile", ft_sdfile);
}

static void test_scenario(void **state)
{
    (void)state;
    replay("scenario", ft_scenario);
}

static void test_script(void **state)
{
    (void)state;
    replay("script", ft_script);
}

static void test_sweep_merge(void **state)
{
    (void)state;
    replay("sweep_merge", ft_sweep_merge);
}

/* The harnesses' own checks catch what they are meant to catch. */
static void test_round_trip_detects_difference(void **state)
{
    eva_scenario *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    (void)state;
    assert_non_null(a);
    assert_non_null(b);
    scn_defaults(a);
    *b = *a;
    assert_null(ft_scn_diff(a, b));
    b->traj.radius = nextafter(a->traj.radius, 1.0);
    assert_non_null(ft_scn_diff(a, b));
    *b = *a;
    assert_int_equal(scn_set(b, "joint.extra.mode", "driven", NULL), 0);
    assert_non_null(ft_scn_diff(a, b));
    assert_non_null(ft_scn_diff(b, a));
    free(a);
    free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_detects_difference),
        cmocka_unit_test(test_sdfile),
        cmocka_unit_test(test_scenario),
        cmocka_unit_test(test_script),
        cmocka_unit_test(test_sweep_merge),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}

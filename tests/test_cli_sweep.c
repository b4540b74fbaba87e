/* test_cli_sweep.c — where `evadyn sweep` takes its shard and its jobs
 * from: Slurm array variables (0- and 1-based arrays, steps, lists that
 * cannot be mapped) and the affinity mask (set here with
 * sched_setaffinity, as taskset or Slurm would). */
#define _GNU_SOURCE /* sched_setaffinity, CPU_SET */
#include "testutil.h"

#include <sched.h>
#include <stdlib.h>
#include <unistd.h>

#include "cli_sweep.h"
#include "sweep.h"

/* Every task of an array maps to a different shard, 1..N in order. */
static void check_array(long min, long step, int count)
{
    int t, i, n;
    eva_diag d;
    for (t = 0; t < count; t++) {
        char id[32], mn[32], cnt[32], st[32];
        snprintf(id, sizeof id, "%ld", min + t * step);
        snprintf(mn, sizeof mn, "%ld", min);
        snprintf(cnt, sizeof cnt, "%d", count);
        snprintf(st, sizeof st, "%ld", step);
        assert_int_equal(cli_sweep_slurm_shard(id, mn, cnt, step == 1 ? NULL : st, &i, &n, &d), 0);
        assert_int_equal(i, t + 1);
        assert_int_equal(n, count);
    }
}

static void test_slurm_arrays(void **state)
{
    int i = 0, n = 0;
    eva_diag d;
    (void)state;
    check_array(0, 1, 7);   /* --array=0-6 */
    check_array(1, 1, 7);   /* --array=1-7 */
    check_array(100, 1, 3); /* --array=100-102 */
    check_array(0, 10, 4);  /* --array=0-30:10 */
    check_array(5, 1, 1);   /* one task */
    /* a list with gaps (--array=1,5,9: MIN 1, COUNT 3) cannot be mapped */
    assert_int_equal(cli_sweep_slurm_shard("9", "1", "3", NULL, &i, &n, &d), -1);
    assert_non_null(strstr(d.msg, "--shard I/N"));
    assert_int_equal(cli_sweep_slurm_shard("4", "0", "4", NULL, &i, &n, &d), -1);
    assert_int_equal(cli_sweep_slurm_shard("3", "0", "4", "2", &i, &n, &d), -1); /* off step */
    /* not an array job */
    assert_int_equal(cli_sweep_slurm_shard(NULL, NULL, NULL, NULL, &i, &n, &d), -1);
    assert_non_null(strstr(d.msg, "SLURM_ARRAY_TASK_ID is not set"));
    assert_int_equal(cli_sweep_slurm_shard("2", NULL, "4", NULL, &i, &n, &d), -1);
    assert_non_null(strstr(d.msg, "SLURM_ARRAY_TASK_MIN"));
    assert_int_equal(cli_sweep_slurm_shard("x", "0", "4", NULL, &i, &n, &d), -1);
    assert_int_equal(cli_sweep_slurm_shard("1", "0", "0", NULL, &i, &n, &d), -1);
}

/* The default jobs follow the affinity mask, and SLURM_CPUS_PER_TASK caps
 * them; the mask is restored afterwards. */
static void test_default_jobs_affinity(void **state)
{
    cpu_set_t old, one;
    int all;
    (void)state;
    unsetenv("SLURM_CPUS_PER_TASK");
    assert_int_equal(sched_getaffinity(0, sizeof old, &old), 0);
    all = sweep_default_jobs();
    assert_int_equal(all, CPU_COUNT(&old) < SWEEP_MAX_JOBS ? CPU_COUNT(&old) : SWEEP_MAX_JOBS);
    CPU_ZERO(&one);
    CPU_SET(sched_getcpu() >= 0 ? sched_getcpu() : 0, &one);
    if (sched_setaffinity(0, sizeof one, &one) == 0) {
        assert_int_equal(sweep_default_jobs(), 1);
        assert_int_equal(sched_setaffinity(0, sizeof old, &old), 0);
    }
    assert_int_equal(sweep_default_jobs(), all);
    setenv("SLURM_CPUS_PER_TASK", "1", 1);
    assert_int_equal(sweep_default_jobs(), 1);
    setenv("SLURM_CPUS_PER_TASK", "4096", 1); /* more than the mask: the mask */
    assert_int_equal(sweep_default_jobs(), all);
    setenv("SLURM_CPUS_PER_TASK", "junk", 1);
    assert_int_equal(sweep_default_jobs(), all);
    unsetenv("SLURM_CPUS_PER_TASK");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_slurm_arrays),
        cmocka_unit_test(test_default_jobs_affinity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

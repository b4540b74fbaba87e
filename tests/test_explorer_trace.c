/* test_explorer_trace.c — xtr_strength_samples (explorer_trace.c): which
 * samples of a joint have strength data and the largest per cent of
 * strength among them, on a hand-built two-joint result whose values give
 * the per cent in closed form (|muscle| / strength in its direction). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

enum { N = 4, NQ = 2 };

/* Joint 0: strength everywhere; joint 1: none (NaN), except sample 2. */
static void fill(eva_result *r, double *mu, double *lo, double *hi)
{
    static const double m0[N] = { 10, -30, 0, 45 };
    int k;
    memset(r, 0, sizeof *r);
    r->nq = NQ;
    r->n = N;
    r->muscle = mu;
    r->strength_lo = lo;
    r->strength_hi = hi;
    for (k = 0; k < N; k++) {
        mu[k * NQ] = m0[k];
        lo[k * NQ] = -60; /* -30 of -60: 50 % */
        hi[k * NQ] = 50;  /* 45 of 50: 90 %, the peak */
        mu[k * NQ + 1] = 5;
        lo[k * NQ + 1] = k == 2 ? -20 : NAN;
        hi[k * NQ + 1] = k == 2 ? 20 : NAN;
    }
}

static void test_peak_and_count(void **state)
{
    eva_result r;
    double mu[N * NQ], lo[N * NQ], hi[N * NQ], peak;
    (void)state;
    fill(&r, mu, lo, hi);
    assert_int_equal(xtr_strength_samples(&r, 0, N, &peak), N);
    assert_true(fabs(peak - 90.0) < 1e-12);
    /* the first two samples only: -30 / 60 */
    assert_int_equal(xtr_strength_samples(&r, 0, 2, &peak), 2);
    assert_true(fabs(peak - 50.0) < 1e-12);
    /* joint 1: only sample 2 has data, 5 of 20 */
    assert_int_equal(xtr_strength_samples(&r, 1, N, &peak), 1);
    assert_true(fabs(peak - 25.0) < 1e-12);
}

static void test_no_strength_data(void **state)
{
    eva_result r;
    double mu[N * NQ], lo[N * NQ], hi[N * NQ], peak = -1;
    (void)state;
    fill(&r, mu, lo, hi);
    assert_int_equal(xtr_strength_samples(&r, 1, 2, &peak), 0);
    assert_true(peak == 0.0);
    r.strength_lo = NULL; /* a result without strength arrays */
    assert_int_equal(xtr_strength_samples(&r, 0, N, &peak), 0);
    assert_int_equal(xtr_strength_samples(&r, 5, N, &peak), 0); /* no such joint */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_peak_and_count),
        cmocka_unit_test(test_no_strength_data),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* bench_util.h — what bench.c and bench_id.c share: a monotonic clock, a
 * qsort comparison and a deterministic generator. Header-only and free of
 * evadyn's headers, since bench_id.c is also built on an old tree's
 * sources. */
#ifndef EVA_BENCH_UTIL_H
#define EVA_BENCH_UTIL_H

#include <stdint.h>
#include <time.h>

static inline double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Deterministic uniform numbers in [lo, hi): a 64-bit LCG's top 53 bits. */
static inline double urand(uint64_t *st, double lo, double hi)
{
    *st = *st * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(*st >> 11) / 9007199254740992.0;
}

#endif

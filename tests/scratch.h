/* scratch.h — a test's scratch directory: made fresh under /tmp by a cmocka
 * group setup, removed with everything in it by the group teardown, and
 * paths and files inside it. One directory per test binary (built into the
 * test helper library, see json_read.h). */
#ifndef EVA_TEST_SCRATCH_H
#define EVA_TEST_SCRATCH_H

#include <stddef.h>

/* Group setup: make /tmp/evadyn-test-XXXXXX; 0, or -1 when it cannot. */
int scratch_setup(void **state);

/* Group teardown: remove the directory and what it holds. */
int scratch_teardown(void **state);

/* The directory (valid between setup and teardown). */
const char *scratch_dir(void);

/* buf = DIR/name; fails the test when it does not fit in n. */
void scratch_path(char *buf, size_t n, const char *name);

/* Write text to path (create or truncate); fails the test on error. */
void scratch_write(const char *path, const char *text);

#endif

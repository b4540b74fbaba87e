/* testutil_explorer.h — an explorer state on the fixed preset, without a
 * terminal, as cmocka setup/teardown for the test_explorer_* tests.
 * Runs with cwd = tests/ (presets at ../presets/). */
#ifndef EVA_TESTUTIL_EXPLORER_H
#define EVA_TESTUTIL_EXPLORER_H

#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#define TU_FIXED "../presets/sts63-fixed.eva"

static inline int tu_xp_setup(void **state)
{
    xp_state *st = xp_state_new(TU_FIXED, 0);
    *state = st;
    return st ? 0 : -1;
}

static inline int tu_xp_teardown(void **state)
{
    xp_state_free(*state);
    return 0;
}

#endif

/* fuzz_scenario.c — libFuzzer harness: ft_scenario() of fuzz_targets.h (see there for
 * what the input is and which invariants abort). Built and run by
 * `make fuzz`; crashes it finds go to tests/fuzz-regress/scenario/. */
#include <stdint.h>
#include <stdlib.h>

#include "fuzz_targets.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    if (ft_init(getenv("EVADYN_SRCDIR")) != 0)
        exit(2);
    atexit(ft_cleanup);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return ft_scenario(data, size);
}

/* fuzz_main.c — the libFuzzer harness of one target of fuzz_targets.h
 * (see there for what each input is and which invariants abort). `make
 * fuzz` builds it once per target, with FUZZ_TARGET set to ft_sdfile,
 * ft_scenario or ft_script; crashes it finds go to
 * tests/fuzz-regress/NAME/. */
#include <stdint.h>
#include <stdlib.h>

#include "fuzz_targets.h"

#ifndef FUZZ_TARGET
#error "build with -DFUZZ_TARGET=ft_NAME (make fuzz does)"
#endif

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
    return FUZZ_TARGET(data, size);
}

/* sweep.c — parameter sweeps (not built yet: reports so). */
#include "sweep.h"

#include <stdio.h>

#include "evadyn.h"

int sweep_main(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    fprintf(stderr, "evadyn: sweep is not available in this build\n");
    return EVA_EXIT_INPUT;
}

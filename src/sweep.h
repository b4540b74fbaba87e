/* sweep.h — parameter sweeps: every combination of one or two varied keys,
 * run in parallel, with the worst peak-to-limit ratio of each joint. */
#ifndef EVA_SWEEP_H
#define EVA_SWEEP_H

/* `evadyn sweep ...` with argv[0] = "sweep". Returns the exit status. */
int sweep_main(int argc, char **argv);

#endif

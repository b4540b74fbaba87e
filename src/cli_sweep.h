/* cli_sweep.h — `evadyn sweep` and `evadyn sweep merge`: the command line,
 * where a shard and the number of jobs come from, messages and exit codes
 * around the engine (sweep.h), its outputs (sweep_out.h) and the merge
 * (sweep_merge.h). */
#ifndef EVA_CLI_SWEEP_H
#define EVA_CLI_SWEEP_H

#include <stddef.h>
#include "diag.h"

/* `evadyn sweep ...` with argv[0] = "sweep" (argv[1] = "merge" for the
 * merge). Returns the exit status. */
int sweep_main(int argc, char **argv);

/* --shard auto: slice I of N from a Slurm array job's variables (NULL when
 * unset; STEP may be): I = (ID - MIN) / STEP + 1, N = COUNT, so 0- and 1-based arrays and
 * stepped ranges (--array=0-30:10) all give 1..N. A list with gaps
 * (--array=1,5,9) cannot be told apart from a range and is refused when an
 * ID falls outside 1..N. Returns 0, or -1 with diag saying which variable. */
int cli_sweep_slurm_shard(const char *id, const char *min, const char *count,
                          const char *step, int *i, int *n, eva_diag *d);

#endif

/* sweep.h — the sweep engine: every combination of one or two varied keys,
 * run in parallel, with the worst peak-to-limit ratio of each joint. It
 * touches no argv, stderr or exit code: the outputs are in sweep_out.h, the
 * merge of shards in sweep_merge.h, `evadyn sweep` in cli_sweep.h.
 *
 * A sweep is a grid: axis 0 (the first --vary, "key1") varies fastest, so
 * combination `index` has key1 value index % n1 and key2 value index / n1.
 * Each combination (a "cell") is the base scenario with the varied keys set
 * (scn_set), compiled once (scn_compile), run on that task by sim_run_task
 * and summarised by sum_compute_limits; the cell keeps the outcome and, for
 * every joint, the ratios of its peaks to its limits.
 *
 * Ratio of a quantity (angle in deg, or reported torque in N*m per side) to
 * its limit band [lo, hi] over a run whose extremes are vmin and vmax, from
 * a reference value ref: the joint's start angle for angles, zero torque
 * for torques (sweep_band_ratio, SPEC §12):
 *   - inside the band: the fraction of the room available from ref to each
 *     limit that the run used, max((vmax - ref)/(hi - ref),
 *     (ref - vmin)/(ref - lo)) over the sides it moved to by more than
 *     1e-9 (1 + |ref|) (rounding of a held joint is no motion); 1 when a
 *     sample sits on a limit, including a start on it;
 *   - past the band by e: 1 + e/(hi - lo).
 * So an elbow starting at 125 deg of 0..130 that does not move scores 0,
 * not 0.92; the ratio is 1 exactly at a limit and above 1 only when a sample
 * lies outside the band. Whether that is "at limit" or exceeded is the
 * summary's tolerance (check.*_tolerance), carried in the cell's status.
 * A band of zero width gives 1 when every sample sits on it, else +inf.
 */
#ifndef EVA_SWEEP_H
#define EVA_SWEEP_H

#include <stdio.h>
#include "diag.h"
#include "model.h"
#include "scenario.h"
#include "sim_fail.h"

#define SWEEP_MAX_AXES 2         /* varied keys */
#define SWEEP_MAX_N 100000       /* values of one key */
#define SWEEP_MAX_CELLS 1000000L /* combinations of one sweep */
#define SWEEP_MAX_JOBS 256       /* worker threads */

typedef struct {
    char key[160];     /* scenario key, "trajectory.radius", "joint.hip.stiffness" */
    double from, to;   /* first and last value (key units), inclusive */
    int n;             /* values, >= 1; n == 1 means `from` alone */
} sweep_axis;

/* A cell's outcome is the run's eva_outcome (sim_fail.h), judged against
 * the limits when the run reached the end. */
typedef eva_outcome sweep_status;
#define SWEEP_OK EVA_OUTCOME_OK             /* ran to the end, every joint within its limits */
#define SWEEP_EXCEEDED EVA_OUTCOME_EXCEEDED /* ran to the end, some limit exceeded */
#define SWEEP_FAILED EVA_OUTCOME_FAILED     /* stopped early; ratios from the samples kept */
#define SWEEP_INVALID EVA_OUTCOME_INVALID   /* could not run: bad value, or cannot run */
#define SWEEP_AT_LIMIT EVA_OUTCOME_AT_LIMIT /* ran to the end within limits, some joint at one */
#define SWEEP_NSTATUS 5                     /* outcomes a cell can have (all but NONE) */

/* Position 0..SWEEP_NSTATUS-1 of a cell outcome, for counts and tables. */
int sweep_status_index(sweep_status s);

/* The cell outcome at position i (0..SWEEP_NSTATUS-1), sweep_status_index's inverse. */
sweep_status sweep_status_at(int i);

/* 1 for the outcomes that pass --check: ok and at limit. */
int sweep_status_within(sweep_status s);

typedef struct {
    sweep_status status;  /* outcome */
    int limiting_joint;   /* column (joint of the base scenario) of the worst ratio, -1 none */
    int limiting_qty;     /* 0 angle, 1 torque (when limiting_joint >= 0) */
    double worst;         /* largest ratio over joints and quantities, NAN when none */
    double fail_t;        /* s, where a failed run stopped */
    char reason[240];     /* failed: the reason (and joint); invalid: the diagnostic */
} sweep_cell;

/* What to run. Start from sweep_default_spec() and set what differs. */
typedef struct {
    const eva_scenario *base; /* as written, loaded and resolved (--set applied); read
                               * only: each cell sets the varied keys on a copy and
                               * compiles it (scn_compile), the run and its ratios read
                               * that task; base's own text is only echoed (name, file,
                               * the fingerprint) */
    const eva_model *model;   /* its model; read only, shared by the workers */
    int nax;                  /* varied keys, 1 or 2 */
    sweep_axis ax[SWEEP_MAX_AXES];
    int jobs;                 /* worker threads (>= 1); capped at the cells to run */
    long first, count;        /* the slice of the index range to run; count < 0: to the end */
    int shard, nshard;        /* the slice is shard I of N (1-based; 0, 0: not a shard) */
    int bisect;               /* 1: find the boundary by bisecting key1 at each key2
                               * (sweep_run runs only the cells the search needs) */
    int merged;               /* shards merged into the result (evadyn sweep merge), else 0 */
    /* Called by the waiting thread about ten times a second with the cells
     * finished so far (NULL: none). Nonzero stops the sweep: the cells
     * running finish, the ones not started are marked invalid, "not run". */
    int (*poll)(void *user, long done, long count);
    void *poll_user;          /* its argument */
} sweep_spec;

/* What came out: cells first .. first+count-1 of the grid, or with index
 * set (bisection) the count cells at those grid indices. */
typedef struct {
    int nj;                   /* joints per cell: the base task's model coordinates */
    char (*jname)[EVA_NAME_MAX]; /* [nj] their names */
    long first, count;        /* the slice */
    long *index;              /* [count] grid index of each cell, ascending; NULL: the slice */
    sweep_cell *cell;         /* [count] */
    double *ratio;            /* [count * nj * 2]: joint j's angle ratio at [2j], torque at
                               * [2j+1]; NAN where the joint has no such limit (or no samples) */
    double seconds;           /* s, wall-clock time of the slice (merged: the shards' sum) */
} sweep_result;

/* The defaults: no axes, one job, the whole grid, not a shard, no poll. */
sweep_spec sweep_default_spec(void);

/* The jobs a sweep uses by default (`evadyn sweep` without --jobs, the
 * explorer's sweep view): the CPUs this process may run on (its affinity
 * mask, as taskset, cgroups or Slurm set it), at most SLURM_CPUS_PER_TASK
 * when that is a whole number, at least 1 and at most SWEEP_MAX_JOBS. */
int sweep_default_jobs(void);

/* Parse "KEY=FROM:TO:N" into ax. Returns 0, or -1 with diag ("expected ...",
 * without the "--vary ARG:" prefix, which the caller adds). */
int sweep_parse_axis(const char *spec, sweep_axis *ax, eva_diag *d);

/* Combinations of the axes (product of their n). */
long sweep_total(const sweep_axis *ax, int nax);

/* Value i of an axis, linearly spaced, the last exactly `to`; and the same
 * as the text given to scn_set and printed ("%.12g", so `evadyn run --set
 * KEY=TEXT` reproduces a cell exactly). */
double sweep_value(const sweep_axis *ax, int i);
void sweep_value_text(const sweep_axis *ax, int i, char *buf, size_t n);

/* Ratio of the extremes [vmin, vmax] to the band lim = {lo, hi} from ref
 * (above). */
double sweep_band_ratio(const double lim[2], double ref, double vmin, double vmax);

/* Slice I (1-based) of N of `total` combinations: contiguous blocks,
 * [floor((I-1)*total/N), floor(I*total/N)). */
void sweep_shard(long total, int i, int n, long *first, long *count);

/* Grid index of the result's cell k. */
long sweep_cell_index(const sweep_result *r, long k);

/* 1 when the result holds every cell of the grid. */
int sweep_complete(const sweep_spec *sp, const sweep_result *r);

/* Run the slice with sp->jobs threads (or, with sp->bisect, the cells the
 * boundary search needs: each row's two ends, then halving the interval
 * between the largest ok and the smallest other cell, so a row of n values
 * costs at most 2 + ceil(log2(n - 1)) cells; it finds the full grid's
 * boundary wherever a row is ok below some value and not above it).
 * Each worker has its own scenario copy, result and run data (allocated
 * once per batch of cells, reused across its cells); the model is
 * shared unless a varied key is model.file, then each cell re-reads it.
 * Invalid and failing cells are results, not errors. Returns 0, or -1 with
 * diag (out of memory, threads). Free with sweep_result_free. */
int sweep_run(const sweep_spec *sp, sweep_result *out, eva_diag *d);

void sweep_result_free(sweep_result *r);

/* Map character of a status: '.' ok, '~' at limit, 'X' exceeded, 'F' failed,
 * '?' invalid. */
char sweep_status_char(sweep_status s);

/* The cell at grid position (i1 along key1, i2 along key2), NULL when
 * outside the result's slice. */
const sweep_cell *sweep_grid_cell(const sweep_spec *sp, const sweep_result *r, int i1, int i2);

/* The boundary at row i2: the grid column of the largest key1 value within
 * limits (status ok), -1 when none. */
int sweep_row_best(const sweep_spec *sp, const sweep_result *r, int i2);

/* Status word: "ok", "exceeded", "failed", "invalid", "at_limit". */
const char *sweep_status_name(sweep_status s);

#endif

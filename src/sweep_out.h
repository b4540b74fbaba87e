/* sweep_out.h — a sweep's outputs: CSV (whole or shard), terminal report,
 * gnuplot map. The engine and the grid are in sweep.h. */
#ifndef EVA_SWEEP_OUT_H
#define EVA_SWEEP_OUT_H

#include <stdio.h>
#include "sweep.h"

/* First words of a shard CSV's first line. */
#define SWEEP_SHARD_TAG "# evadyn sweep shard"

/* CSV, one row per cell in index order; the header line first when
 * `header`. Columns: index,KEY1[,KEY2],status,limiting_joint,
 * limiting_quantity,worst_ratio, then NAME_angle_ratio,NAME_torque_ratio for
 * every joint (empty when the joint has no such limit).
 *
 * A shard (sp->nshard > 0) writes the same header and rows (so the rows
 * of all shards are the whole sweep's rows), with comment lines that make
 * it self-describing for evadyn sweep merge:
 *   # evadyn sweep shard I/N: cells A..B of T (...)     SWEEP_SHARD_TAG first
 *   # scenario: NAME        # file: PATH
 *   # inputs: SHA-256 of the base scenario's text (after --set) and the model
 *   # vary: KEY=FROM:TO:N   (FROM, TO to 17 digits; one line per key)
 *   # joint: NAME           (one line per column joint, in order)
 *   # jobs: J               # seconds: S
 *   index,...               the header, then the rows
 *   # cell INDEX STATUS JOINT QUANTITY WORST FAIL_T REASON   (one per row)
 */
void sweep_csv(const sweep_spec *sp, const sweep_result *r, int header, FILE *out);

/* Terminal report: the status map (rows key2, columns key1), the boundary
 * (largest key1 within limits at each key2) and a count of each outcome.
 * A part of the grid (a shard) says so and shows neither map nor boundary;
 * a bisection (sp->bisect) says how many cells it ran and shows the
 * boundary alone. */
void sweep_report(const sweep_spec *sp, const sweep_result *r, FILE *out);

/* What stops a cell: "wrist torque reaches 1.21x its limit", the failure,
 * or why it could not run. */
void sweep_cell_text(const sweep_result *r, const sweep_cell *c, char *buf, size_t n);

/* Self-contained gnuplot script of the sweep (gnuplot.h conventions):
 * two keys give a heat map of each cell's worst ratio with failed and
 * invalid cells marked and the boundary drawn; one key a line of the worst
 * ratio against the key with the limit at 1. name titles it; target is the
 * script's path (figure BASE.png beside it). */
void sweep_gnuplot(const sweep_spec *sp, const sweep_result *r, const char *name,
                   const char *target, FILE *out);

#endif

/* sweep_merge.h — the whole sweep rebuilt from its shards' CSVs
 * (`evadyn sweep merge`). A shard CSV (sweep_out.h) carries the sweep's
 * definition in comment lines, the whole sweep's rows for its cells, and
 * each cell's outcome to full precision; the shards may come in any order.
 * The rebuilt CSV is the rows in index order under the common header, so
 * it is byte for byte the one-machine sweep's; the map, boundary, gnuplot
 * script and counts come from the cells as sweep_out.c writes them.
 */
#ifndef EVA_SWEEP_MERGE_H
#define EVA_SWEEP_MERGE_H

#include <stdio.h>
#include "diag.h"
#include "scenario.h"
#include "sweep.h"

#define SWEEP_MERGE_NAMED 20 /* runs of missing or repeated cells kept for messages */

/* A run of consecutive cells missing, or held twice by the same files. */
typedef struct {
    long lo, hi;                /* grid indices, first and last */
    int part, other;            /* repeated: the shard files (argument order) */
} sweep_merge_span;

typedef struct {
    sweep_spec spec;            /* the sweep the shards are parts of (base = scn) */
    eva_scenario *scn;          /* only its name and path are set */
    sweep_result res;           /* every cell, index order; ratio NULL (the rows hold them) */
    char inputs[80];            /* the first shard's "# inputs:" fingerprint */
    char *header;               /* the CSV header line, no newline */
    char **row;                 /* [total] each cell's CSV row, no newline; NULL missing */
    int *part;                  /* [total] file the row came from, -1 none */
    int *last;                  /* [total] last file that had the row, -1 none */
    long nmissing, nrepeated;   /* cells in no shard; rows found again (in any file) */
    int nmiss_span, nrep_span;  /* runs of them kept (at most SWEEP_MERGE_NAMED) */
    sweep_merge_span missing[SWEEP_MERGE_NAMED];  /* the first runs of missing cells */
    sweep_merge_span repeated[SWEEP_MERGE_NAMED]; /* the first runs of repeated rows */
    int more_spans;             /* 1: there were more runs than kept */
} sweep_merged;

/* Read the shard CSVs paths[0..n). Returns 0 (then check nmissing and
 * nrepeated before using the result), or -1 with diag (FILE:LINE:COL) when
 * a file cannot be read, is not a shard CSV, or belongs to another sweep.
 * Free with sweep_merge_free in either case. */
int sweep_merge_read(const char *const *paths, int n, sweep_merged *m, eva_diag *d);

/* The whole sweep's CSV: the header and every row in index order. */
void sweep_merge_csv(const sweep_merged *m, FILE *out);

void sweep_merge_free(sweep_merged *m);

#endif

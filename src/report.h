/* report.h — outputs of a run: table, CSV, JSON, gnuplot, OpenSim files.
 *
 * Writers take an open stream; report_write_file() wraps any of them in an
 * atomic write (temporary file, then rename; "-" is stdout).
 */
#ifndef EVA_REPORT_H
#define EVA_REPORT_H

#include <stdio.h>
#include "diag.h"
#include "fileio.h"
#include "inputs.h"
#include "model.h"
#include "sim.h"
#include "summary.h"
#include "task.h"

typedef enum {
    EVA_REPORT_TABLE,
    EVA_REPORT_CSV,
    EVA_REPORT_JSON,
    EVA_REPORT_GNUPLOT,
    EVA_REPORT_MOT,    /* OpenSim motion file: joint angles, degrees */
    EVA_REPORT_STO,    /* OpenSim storage file: joint torques */
    EVA_REPORT_HTML    /* self-contained review page, figures as inline SVG (report_html.c) */
} eva_report_kind;

/* One output format: how the run command line, the script and --help name
 * it. report_formats[] holds every kind once, in eva_report_kind order. */
typedef struct {
    eva_report_kind kind;   /* the format */
    const char *opt;        /* run option, e.g. "--csv" */
    const char *cmd;        /* script command, e.g. "csv" */
    const char *ext;        /* usual file name ending, "" for the table */
    int takes_file;         /* 0: no FILE argument (the table goes to standard output) */
    int dash_ok;            /* 1: "-" writes it to standard output */
    const char *help;       /* one line for --help */
} eva_report_format;

extern const eva_report_format report_formats[];
extern const int report_nformats;

/* Everything a report reads; all const. */
typedef struct {
    const eva_model *model;     /* the model the run used */
    const eva_task *task;       /* the compiled scenario: joint i is coordinate i (names,
                                 * modes, limits in model units, suit, strength, path);
                                 * NULL: a result without one (no limits) */
    const eva_inputs *inputs;   /* the scenario's text, only to echo it (file, name,
                                 * path keys as written); NULL: none */
    const eva_result *res;      /* the run */
    const eva_summary *sum;     /* its summary (sum_compute on task) */
} eva_report_in;

void report_table(const eva_report_in *in, FILE *out);
void report_csv(const eva_report_in *in, FILE *out);
void report_json(const eva_report_in *in, FILE *out);
/* `target` is the script's own path: the PNG/SVG/PDF goes beside it. */
void report_gnuplot(const eva_report_in *in, const char *target, FILE *out);
void report_mot(const eva_report_in *in, FILE *out);
void report_sto(const eva_report_in *in, FILE *out);

/* Self-contained HTML page: inputs, the summary table, the figures rendered
 * by gnuplot as inline SVG. Returns 0, or -1 with diag (gnuplot missing or
 * failing). */
int report_html(const eva_report_in *in, FILE *out, eva_diag *d);

/* s as a JSON string, quotes included. */
void report_json_string(FILE *out, const char *s);

/* v as a JSON number (%.9g; -0 as 0; NaN and infinities as null), and the
 * same after the text `before` (a key: ", \"mass_kg\": "). */
void report_json_num(FILE *out, double v);
void report_json_put(FILE *out, const char *before, double v);

/* "KEY": {"min": MIN, "max": MAX} */
void report_json_range(FILE *out, const char *key, const eva_range *r);

/* Write one kind of report to a stream (`target` names the file for the
 * gnuplot script's pictures). Returns 0 or -1 with diag (only the HTML page
 * can fail before writing). */
int report_write(const eva_report_in *in, eva_report_kind kind, const char *target, FILE *out,
                 eva_diag *d);

/* Write one kind of report into an eva_atomic the caller opened (outputs
 * are opened before a long run, so a bad path fails at once) and commit
 * it; aborted on failure. Returns 0 or -1 with diag. */
int report_write_atomic(const eva_report_in *in, eva_report_kind kind, eva_atomic *a,
                        eva_diag *d);

/* Write one kind of report to path atomically. Returns 0 or -1 with diag. */
int report_write_file(const eva_report_in *in, eva_report_kind kind, const char *path,
                      eva_diag *d);

#endif

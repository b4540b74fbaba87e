/* report_load.h — the suit, strength and load parts of a run's outputs
 * (SPEC §11): the table's load block, the CSV columns after the endpoint
 * columns, the JSON "load" object and the gnuplot %-of-strength figure.
 * report.c calls these where each output has its place; report_load.c
 * reads the summary's load measures (summary.h) and the result's suit,
 * muscle and strength samples (muscle.h).
 */
#ifndef EVA_REPORT_LOAD_H
#define EVA_REPORT_LOAD_H

#include <stdio.h>
#include "report.h"

/* The load block of the summary table (after the limit table). */
void rload_table(const eva_report_in *in, FILE *out);

/* CSV: per joint NAME_suit_Nm, NAME_muscle_Nm, NAME_strength_pct, each
 * field preceded by sep (header, then sample k). */
void rload_csv_header(const eva_report_in *in, FILE *out, char sep);
void rload_csv_row(const eva_report_in *in, FILE *out, int k, char sep);

/* JSON: `"load": {...},` at the object's top level (two-space indent). */
void rload_json(const eva_report_in *in, FILE *out);

/* gnuplot: one panel per joint, the muscle torque in % of strength, from
 * the datablock $data whose first load column is `col0` (1-based). */
void rload_gnuplot_panels(const eva_report_in *in, FILE *out, int col0, int rows, int cols);

/* The words outputs print about the suit and strength sources: "suit none",
 * "suit emu at 29.6 kPa (UNCALIBRATED: ...)", ... */
void rload_suit_line(const eva_report_in *in, char *buf, size_t n);

/* Shared with report.c (defined there). */
const char *report_joint_name(const eva_report_in *in, int i);
void report_csv_name(FILE *out, char sep, const char *name, const char *suffix);
void report_json_num(FILE *out, double v);

#endif

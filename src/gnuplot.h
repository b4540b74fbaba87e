/* gnuplot.h — plumbing of evadyn's self-contained gnuplot scripts, shared
 * by the run figures (report.c) and the sweep map (sweep.c): quoting, the
 * commented header with its settings (fmt, out, base, width, height), and
 * where each figure goes (files, windows, or both). Knows nothing of
 * scenarios or results.
 */
#ifndef EVA_GNUPLOT_H
#define EVA_GNUPLOT_H

#include <stdio.h>

/* s as a gnuplot double-quoted string (quotes, backslashes and backquotes
 * escaped; control characters as spaces). */
void gp_str(FILE *out, const char *s);

/* Output path without extension: the script's path minus ".gp" (or
 * ".gnuplot", ".plt", ".plot"); "evadyn-plot" when the script goes to
 * standard output (target NULL, "" or "-"). */
void gp_base(const char *target, char *buf, size_t n);

/* The header: what the script draws ("the run of scenario \"X\""), where
 * its data is ("every sample"), how to run it, and the settings with their
 * defaults. Figure i is written to BASE + suffix[i] + ".png" and shows
 * what[i]; width and height in pixels. */
void gp_preamble(FILE *out, const char *target, const char *title, const char *data,
                 const char *const *suffix, const char *const *what, int nfig, int width,
                 int height);

/* The block that decides the destinations (`dests`) from `out` and the
 * terminal gnuplot started with. After gp_preamble, before the figures. */
void gp_destinations(FILE *out);

/* Terminal selection at the start of a figure inside
 * `do for [dest in dests] { ... }`: the file BASE + suffix + ".EXT", or
 * window number id. */
void gp_terminal(FILE *out, const char *suffix, int id);

#endif

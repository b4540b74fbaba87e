/* html.h — self-contained HTML pages for reviews: escaping, the page
 * skeleton, preformatted blocks, and figures rendered by gnuplot's svg
 * terminal and inlined, so the page needs no network and no other file.
 * Knows nothing of scenarios or results.
 */
#ifndef EVA_HTML_H
#define EVA_HTML_H

#include <stdio.h>
#include "diag.h"

/* Text with &, <, >, " escaped; control bytes other than tab and newline
 * and invalid UTF-8 sequences become U+FFFD, so the page stays valid. */
void html_text(FILE *out, const char *s);

/* The document head (title, inline style) and the opening of the body;
 * html_page_end closes both. */
void html_page_begin(FILE *out, const char *title);
void html_page_end(FILE *out);

/* <pre> block of text (escaped). `cls` is the CSS class, may be NULL. */
void html_pre(FILE *out, const char *cls, const char *text);

/* Writes a gnuplot script of the figures to `out`; `target` is the path the
 * script is written to (its figures go beside it, gnuplot.h conventions). */
typedef void (*html_gp_writer)(const void *user, const char *target, FILE *out);

/* Render the figures of a gnuplot script with gnuplot's svg terminal in a
 * temporary directory and put each one in the page (an <img> whose source
 * is the SVG itself as a data: URI, so the page stays valid HTML and needs
 * no other file) with its caption.
 * Figure i is the file BASE + suffix[i] + ".svg". The program run is
 * $EVADYN_GNUPLOT, else "gnuplot". Returns 0, or -1 with diag when gnuplot
 * is missing (naming the Debian package), fails, or writes no figure. */
int html_gnuplot_figures(FILE *out, html_gp_writer write, const void *user,
                         const char *const *suffix, const char *const *caption, int nfig,
                         eva_diag *d);

#endif

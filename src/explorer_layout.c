/* explorer_layout.c — where the main view's panes go for a terminal size:
 * header and status lines, the parameter pane on the left, the limit table
 * on top of the right, trace and figure below it. xl_compute is pure (the
 * unit tests call it for many sizes); xl_layout applies it and sizes the
 * canvases. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <curses.h>
#include <string.h>

void xl_compute(int lines, int cols, int nq, xp_layout *L)
{
    int H = lines, W = cols;
    int rx, rw, th, by, bh, fw;
    memset(L, 0, sizeof *L);
    L->lines = H;
    L->cols = W;
    L->nq = nq;
    L->too_small = W < XP_MIN_COLS || H < XP_MIN_LINES;
    if (L->too_small)
        return;
    L->header = (xp_rect){ 0, 0, 1, W };
    L->status = (xp_rect){ H - 1, 0, 1, W };
    L->params = (xp_rect){ 1, 0, H - 2, XP_PARAM_W };
    rx = XP_PARAM_W + 1;
    rw = W - rx;
    th = 2 + (nq > 0 ? nq : 1);
    if (th > (H - 2) / 2)
        th = (H - 2) / 2;
    L->table = (xp_rect){ 1, rx, th, rw };
    /* the sparklines take what the table's other columns (85 cells) leave,
     * a few cells at least, 16 at most; the load column comes after them
     * (it shows where 8 more cells are left) */
    L->spark_w = rw - 85 >= 6 ? (rw - 85 < 16 ? rw - 85 : 16) : 0;
    by = 1 + th;
    bh = H - 2 - th;
    /* the figure wants a square-ish scene: a cell is about twice as tall
     * as wide, so 2 columns a row */
    fw = bh * 2;
    if (fw > rw * 2 / 5)
        fw = rw * 2 / 5;
    if (fw < 18)
        fw = 18;
    L->trace = (xp_rect){ by, rx, bh, rw - fw - 1 };
    L->figure = (xp_rect){ by, rx + rw - fw, bh, fw };
}

void xl_layout(xp_state *st)
{
    const xp_layout *L = &st->lay;
    xl_compute(LINES, COLS, xp_nrows(st), &st->lay);
    if (L->too_small)
        return;
    xc_size(&st->trace.cv, L->trace.w - XP_LABEL_W, L->trace.h - 2, st->utf8);
    xc_size(&st->fig.cv, L->figure.w, L->figure.h - 1, st->utf8);
}

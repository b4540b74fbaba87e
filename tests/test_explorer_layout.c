/* test_explorer_layout.c — the main view's pane rectangles (xl_compute in
 * explorer_layout.c) for many terminal sizes and joint counts: the panes
 * stay on the screen, do not overlap, tile the area between the header and
 * the status line with one separator column each, give the limit table a
 * row per joint while it fits in half the height, and keep the figure
 * square-ish; below 80x24 the layout says "too small". No terminal needed. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

static int inside(const xp_rect *r, int lines, int cols)
{
    return r->y >= 0 && r->x >= 0 && r->h > 0 && r->w > 0 && r->y + r->h <= lines &&
           r->x + r->w <= cols;
}

static int overlap(const xp_rect *a, const xp_rect *b)
{
    return a->x < b->x + b->w && b->x < a->x + a->w && a->y < b->y + b->h && b->y < a->y + a->h;
}

/* Every cell of the screen belongs to at most one pane, and the cells no
 * pane covers are the two separator columns. */
static void check_tiling(const xp_layout *L)
{
    const xp_rect *p[6] = { &L->header, &L->params, &L->table, &L->trace, &L->figure,
                            &L->status };
    int y, x, i, j;
    for (i = 0; i < 6; i++)
        for (j = i + 1; j < 6; j++)
            if (overlap(p[i], p[j]))
                fail_msg("%dx%d: panes %d and %d overlap", L->cols, L->lines, i, j);
    for (y = 0; y < L->lines; y++)
        for (x = 0; x < L->cols; x++) {
            int n = 0;
            for (i = 0; i < 6; i++)
                n += x >= p[i]->x && x < p[i]->x + p[i]->w && y >= p[i]->y &&
                     y < p[i]->y + p[i]->h;
            if (n == 0) {
                int sep = x == L->params.x + L->params.w ||
                          (x == L->trace.x + L->trace.w && y >= L->trace.y);
                if (!sep)
                    fail_msg("%dx%d: cell (%d,%d) is in no pane", L->cols, L->lines, y, x);
            }
        }
}

static void check_size(int lines, int cols, int nq)
{
    xp_layout L;
    int th_want = 2 + (nq > 0 ? nq : 1), rw;
    xl_compute(lines, cols, nq, &L);
    assert_int_equal(L.lines, lines);
    assert_int_equal(L.cols, cols);
    assert_int_equal(L.nq, nq);
    assert_false(L.too_small);
    assert_true(inside(&L.header, lines, cols));
    assert_true(inside(&L.params, lines, cols));
    assert_true(inside(&L.table, lines, cols));
    assert_true(inside(&L.trace, lines, cols));
    assert_true(inside(&L.figure, lines, cols));
    assert_true(inside(&L.status, lines, cols));
    /* header on the first line, status on the last, full width */
    assert_int_equal(L.header.y, 0);
    assert_int_equal(L.header.w, cols);
    assert_int_equal(L.status.y, lines - 1);
    assert_int_equal(L.status.w, cols);
    /* the parameter pane: fixed width, every line between header and status */
    assert_int_equal(L.params.x, 0);
    assert_int_equal(L.params.w, XP_PARAM_W);
    assert_int_equal(L.params.h, lines - 2);
    /* the limit table: a title, a heading and a row a joint, at most half */
    if (th_want > (lines - 2) / 2)
        th_want = (lines - 2) / 2;
    assert_int_equal(L.table.h, th_want);
    assert_int_equal(L.table.x, XP_PARAM_W + 1);
    assert_int_equal(L.table.x + L.table.w, cols);
    /* trace and figure below it, side by side, to the bottom */
    assert_int_equal(L.trace.y, L.table.y + L.table.h);
    assert_int_equal(L.figure.y, L.trace.y);
    assert_int_equal(L.trace.y + L.trace.h, lines - 1);
    assert_int_equal(L.figure.h, L.trace.h);
    assert_int_equal(L.trace.x, L.table.x);
    assert_int_equal(L.trace.x + L.trace.w + 1, L.figure.x);
    assert_int_equal(L.figure.x + L.figure.w, cols);
    /* the figure: two columns a row (square-ish), at most 2/5 of the width,
     * at least 18 columns */
    rw = cols - (XP_PARAM_W + 1);
    assert_true(L.figure.w >= 18);
    assert_true(L.figure.w <= 2 * L.figure.h || L.figure.w == 18);
    assert_true(L.figure.w <= rw * 2 / 5 || L.figure.w == 18);
    /* room for the trace's labels and a plot */
    assert_true(L.trace.w > XP_LABEL_W + 2);
    check_tiling(&L);
}

static void test_sizes(void **state)
{
    static const int sizes[][2] = { { 24, 80 },  { 34, 110 }, { 40, 120 }, { 24, 200 },
                                    { 60, 80 },  { 60, 200 }, { 100, 300 }, { 25, 81 } };
    static const int nqs[] = { 0, 1, 3, 6, 12, 40 };
    size_t i, k;
    (void)state;
    for (i = 0; i < sizeof sizes / sizeof sizes[0]; i++)
        for (k = 0; k < sizeof nqs / sizeof nqs[0]; k++)
            check_size(sizes[i][0], sizes[i][1], nqs[k]);
}

static void test_six_joints_at_80x24(void **state)
{
    xp_layout L;
    (void)state;
    /* the shipped model at the smallest size: every joint has its row */
    xl_compute(24, 80, 6, &L);
    assert_int_equal(L.table.h, 8);
    assert_int_equal(L.trace.h, 14);
}

static void test_too_small(void **state)
{
    static const int sizes[][2] = { { 23, 80 }, { 24, 79 }, { 10, 40 }, { 0, 0 }, { 100, 20 } };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        xp_layout L;
        xl_compute(sizes[i][0], sizes[i][1], 6, &L);
        assert_true(L.too_small);
        /* no pane is placed */
        assert_int_equal(L.params.w, 0);
        assert_int_equal(L.trace.w, 0);
        assert_int_equal(L.figure.w, 0);
        assert_int_equal(L.lines, sizes[i][0]);
        assert_int_equal(L.cols, sizes[i][1]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sizes),
        cmocka_unit_test(test_six_joints_at_80x24),
        cmocka_unit_test(test_too_small),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

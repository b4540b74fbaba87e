/* test_explorer_view.c — the explorer's key tables and what is generated
 * from them (explorer_view.c): no key bound twice in a view, every bound
 * row named in `?` exactly once in its view's section, footers made of the
 * tables' foot labels in order, and lookups/dispatch that find every bound
 * key and nothing else. No terminal needed. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

static char help[16384];

/* The help section of view v: from its "#title" line to the next '#'. */
static const char *section(const xp_view *v, size_t *len)
{
    char head[200];
    const char *a, *b;
    snprintf(head, sizeof head, "#%s\n", v->title);
    a = strstr(help, head);
    if (!a)
        fail_msg("help has no section '%s'", v->title);
    a += strlen(head);
    b = strchr(a, '#');
    *len = b ? (size_t)(b - a) : strlen(a);
    return a;
}

/* How often "  NAME " starts a line within [s, s+len). */
static int count_rows(const char *s, size_t len, const char *name)
{
    char pat[64];
    const char *p = s;
    int n = 0;
    snprintf(pat, sizeof pat, "\n  %s ", name);
    /* the section starts right after a newline */
    if (len > strlen(pat) - 1 && strncmp(s, pat + 1, strlen(pat) - 1) == 0)
        n++;
    while ((p = strstr(p, pat)) != NULL && p < s + len) {
        n++;
        p++;
    }
    return n;
}

static void test_no_key_bound_twice(void **state)
{
    int v, i, k, i2, k2;
    (void)state;
    for (v = 0; v < xv_nhelp_views; v++) {
        const xp_view *view = xv_help_views[v];
        for (i = 0; i < view->nkeys; i++)
            for (k = 0; k < 4 && view->keys[i].keys[k]; k++)
                for (i2 = 0; i2 < view->nkeys; i2++)
                    for (k2 = 0; k2 < 4 && view->keys[i2].keys[k2]; k2++)
                        if ((i2 != i || k2 != k) &&
                            view->keys[i].keys[k] == view->keys[i2].keys[k2])
                            fail_msg("%s: key %d bound in rows %d and %d", view->title,
                                     view->keys[i].keys[k], i, i2);
    }
}

static void test_rows_well_formed(void **state)
{
    int v, i;
    (void)state;
    for (v = 0; v < xv_nhelp_views; v++) {
        const xp_view *view = xv_help_views[v];
        assert_non_null(view->draw);
        for (i = 0; i < view->nkeys; i++) {
            const xp_key *r = &view->keys[i];
            if (r->keys[0]) {
                /* a bound row has a handler and is named, or continues a named row */
                assert_non_null(r->fn);
                if (!r->name && (i == 0 || !view->keys[i - 1].fn || view->keys[i - 1].fn != r->fn))
                    fail_msg("%s: row %d has no name and continues no row", view->title, i);
            } else {
                /* a help-only note: no handler */
                assert_null(r->fn);
                assert_non_null(r->name);
            }
            if (r->name)
                assert_non_null(r->help);
        }
    }
}

static void test_help_lists_every_row_once(void **state)
{
    int v, i;
    (void)state;
    xv_help_text(help, sizeof help);
    assert_true(strlen(help) < sizeof help - 1); /* nothing clipped */
    for (v = 0; v < xv_nhelp_views; v++) {
        const xp_view *view = xv_help_views[v];
        size_t len;
        const char *s = section(view, &len);
        for (i = 0; i < view->nkeys; i++) {
            const char *name = view->keys[i].name;
            if (!name)
                continue;
            if (count_rows(s, len, name) != 1)
                fail_msg("%s: '%s' appears %d times in its help section", view->title, name,
                         count_rows(s, len, name));
            if (!strstr(s, view->keys[i].help))
                fail_msg("%s: help line of '%s' missing", view->title, name);
        }
    }
    /* the ':' commands follow the keys */
    assert_non_null(strstr(help, "#Commands after ':'"));
}

static void test_help_names_the_sweep_keys(void **state)
{
    size_t len;
    const char *s;
    (void)state;
    xv_help_text(help, sizeof help);
    s = section(&xs_view, &len);
    assert_int_equal(count_rows(s, len, "r"), 1);
    assert_int_equal(count_rows(s, len, "Enter"), 1);
    /* the main view's section comes first */
    assert_true(strstr(help, xm_view.title) < strstr(help, xs_view.title));
}

static void test_footer_from_foot_labels(void **state)
{
    int v, i;
    (void)state;
    for (v = 0; v < xv_nhelp_views; v++) {
        const xp_view *view = xv_help_views[v];
        char foot[400], want[400] = "";
        size_t used = 0;
        xv_footer(view, foot, sizeof foot);
        for (i = 0; i < view->nkeys; i++)
            if (view->keys[i].foot)
                used += (size_t)snprintf(want + used, sizeof want - used, "%s%s",
                                         used ? "  " : " ", view->keys[i].foot);
        assert_string_equal(foot, want);
    }
    /* the sweep view's footer says how to move, use, re-range, export, close */
    {
        char foot[400];
        xv_footer(&xs_view, foot, sizeof foot);
        assert_non_null(strstr(foot, "Enter use this cell"));
        assert_non_null(strstr(foot, "q close"));
        assert_true(strstr(foot, "move") < strstr(foot, "q close"));
    }
}

static void test_footer_clipped(void **state)
{
    char small[8];
    (void)state;
    xv_footer(&xs_view, small, sizeof small);
    assert_true(strlen(small) == sizeof small - 1);
}

static void test_lookup_finds_every_bound_key(void **state)
{
    int v, i, k;
    (void)state;
    for (v = 0; v < xv_nhelp_views; v++) {
        const xp_view *view = xv_help_views[v];
        for (i = 0; i < view->nkeys; i++)
            for (k = 0; k < 4 && view->keys[i].keys[k]; k++)
                assert_ptr_equal(xv_lookup(view, view->keys[i].keys[k]), &view->keys[i]);
        /* a function key no view binds */
        assert_null(xv_lookup(view, XK(0777)));
        assert_null(xv_lookup(view, 0));
    }
}

static void test_dispatch_unbound(void **state)
{
    (void)state;
    /* the sweep view ignores keys it does not bind: dispatch says so */
    assert_null(xs_view.unbound);
    assert_int_equal(xv_dispatch(NULL, &xs_view, XK(0777)), -1);
}

static void test_quit_and_redraw_work_when_small(void **state)
{
    const xp_key *q = xv_lookup(&xm_view, 'q'), *l = xv_lookup(&xm_view, XK_CTRL('l'));
    const xp_key *plus = xv_lookup(&xm_view, '+');
    (void)state;
    assert_non_null(q);
    assert_non_null(l);
    assert_non_null(plus);
    assert_true(q->flags & XKF_ANYSIZE);
    assert_true(l->flags & XKF_ANYSIZE);
    assert_false(plus->flags & XKF_ANYSIZE);
    /* the header hint is the main view's footer */
    {
        char foot[100];
        xv_footer(&xm_view, foot, sizeof foot);
        assert_string_equal(foot, " ? help  b base  q quit");
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_key_bound_twice),
        cmocka_unit_test(test_rows_well_formed),
        cmocka_unit_test(test_help_lists_every_row_once),
        cmocka_unit_test(test_help_names_the_sweep_keys),
        cmocka_unit_test(test_footer_from_foot_labels),
        cmocka_unit_test(test_footer_clipped),
        cmocka_unit_test(test_lookup_finds_every_bound_key),
        cmocka_unit_test(test_dispatch_unbound),
        cmocka_unit_test(test_quit_and_redraw_work_when_small),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

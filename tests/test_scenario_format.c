/* test_scenario_format.c — the comment-keeping save (scenario_format.c)
 * of a path whose segments were reordered, deleted or inserted (the
 * explorer's segment list): each original [segment.N] section follows its
 * segment to its new N with its comments and the comment block above its
 * header, a deleted segment's lines and comments go, an inserted one is
 * written the clean way, the text reads back as the edited scenario, and
 * an unchanged scenario comes back byte for byte. Segments are matched by
 * the header lines the parse recorded. Runs with cwd = tests/. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "scenario.h"

#define MOVE15 "../presets/move-15cm-forward.eva"

static eva_scenario S, T;

static char *load(eva_scenario *s)
{
    char *text = NULL;
    eva_diag d;
    if (scn_load(MOVE15, s, &text, &d) != 0)
        fail_msg("%s: %s", MOVE15, d.msg);
    return text;
}

/* The text of section `hdr` ("[segment.2]") up to the next header; the
 * comment lines right above it in *above (NULL when none). */
static char *section(const char *text, const char *hdr, char **above)
{
    const char *at = strstr(text, hdr), *end, *start;
    char *out;
    if (!at) {
        fail_msg("no %s in\n%s", hdr, text);
        return NULL;
    }
    end = strstr(at + 1, "\n[");
    end = end ? end + 1 : at + strlen(at);
    out = strndup(at, (size_t)(end - at));
    /* comment lines directly above (no blank line between) */
    start = at;
    while (start > text && start[-1] == '\n' && start - 1 > text) {
        const char *ls = start - 1;
        while (ls > text && ls[-1] != '\n')
            ls--;
        if (*ls != '#')
            break;
        start = ls;
    }
    *above = start < at ? strndup(start, (size_t)(at - start)) : NULL;
    return out;
}

static void reread(const char *text, eva_scenario *s)
{
    eva_diag d;
    if (scn_parse(text, "saved.eva", s, &d) != 0)
        fail_msg("does not read back: %s\n%s", d.msg, text);
}

static void test_unchanged_is_byte_identical(void **state)
{
    char *orig = load(&S), *out;
    (void)state;
    out = scn_format(&S, orig);
    assert_string_equal(out, orig);
    free(out);
    free(orig);
}

static void test_swapped_segments_keep_their_comments(void **state)
{
    char *orig = load(&S), *out, *s1, *s2, *a1, *a2;
    eva_segment_cfg g;
    (void)state;
    g = S.seg[0];
    S.seg[0] = S.seg[1];
    S.seg[1] = g;
    out = scn_format(&S, orig);
    reread(out, &T);
    assert_int_equal(T.nseg, 2);
    assert_int_equal(T.seg[0].kind, 2); /* hold */
    assert_true(T.seg[0].duration == 5.0);
    assert_int_equal(T.seg[1].kind, 0); /* line */
    assert_true(T.seg[1].to[0] == 0.15 && T.seg[1].duration == 20.0);
    s1 = section(out, "[segment.1]", &a1);
    s2 = section(out, "[segment.2]", &a2);
    assert_non_null(strstr(s1, "kind = hold                # the legs settle"));
    assert_null(strstr(s1, "anterior"));
    assert_non_null(strstr(s2, "to = 0.15 0                # m, anterior"));
    assert_non_null(strstr(s2, "profile = minjerk          # Flash & Hogan 1985"));
    /* the comment block above the line's header went with it */
    assert_null(a1);
    assert_non_null(a2);
    assert_non_null(strstr(a2, "# A move of the kind the training sentence asks for"));
    /* nothing else moved: the same text outside the segments */
    assert_non_null(strstr(out, "[output]\nstep = 0.01"));
    free(s1);
    free(s2);
    free(a2);
    /* swapped back: the original text */
    g = S.seg[0];
    S.seg[0] = S.seg[1];
    S.seg[1] = g;
    free(out);
    out = scn_format(&S, orig);
    assert_string_equal(out, orig);
    free(out);
    free(orig);
}

static void test_deleted_segment_goes_with_its_comments(void **state)
{
    char *orig = load(&S), *out, *s1, *a1;
    (void)state;
    S.seg[0] = S.seg[1]; /* delete segment 1: the hold is segment.1 */
    S.nseg = 1;
    out = scn_format(&S, orig);
    reread(out, &T);
    assert_int_equal(T.nseg, 1);
    assert_int_equal(T.seg[0].kind, 2);
    assert_null(strstr(out, "[segment.2]"));
    assert_null(strstr(out, "anterior (evadyn: 0.2 m"));
    assert_null(strstr(out, "# A move of the kind"));
    s1 = section(out, "[segment.1]", &a1);
    assert_non_null(strstr(s1, "# the legs settle"));
    assert_null(a1);
    free(s1);
    free(out);
    free(orig);
}

static void test_inserted_segment_is_written_clean(void **state)
{
    char *orig = load(&S), *out, *s1, *s2, *s3, *a1, *a2, *a3;
    eva_segment_cfg g;
    eva_diag d;
    (void)state;
    /* a new segment first: the others become 2 and 3 */
    assert_int_equal(scn_add(&S, SCN_SEC_SEGMENT, "3", &d), 2);
    g = S.seg[2]; /* the key defaults */
    S.seg[2] = S.seg[1];
    S.seg[1] = S.seg[0];
    S.seg[0] = g;
    S.seg[0].kind = 3; /* arc */
    S.seg[0].radius = 0.05;
    S.seg[0].sweep = 90;
    S.seg[0].duration = 4;
    out = scn_format(&S, orig);
    reread(out, &T);
    assert_int_equal(T.nseg, 3);
    assert_int_equal(T.seg[0].kind, 3);
    assert_true(T.seg[0].radius == 0.05 && T.seg[0].sweep == 90.0);
    assert_int_equal(T.seg[1].kind, 0);
    assert_int_equal(T.seg[2].kind, 2);
    s1 = section(out, "[segment.1]", &a1);
    s2 = section(out, "[segment.2]", &a2);
    s3 = section(out, "[segment.3]", &a3);
    assert_non_null(strstr(s1, "kind = arc"));
    assert_non_null(strstr(s1, "# line | rotate | hold | arc")); /* the clean way */
    assert_non_null(strstr(s2, "to = 0.15 0                # m, anterior"));
    assert_non_null(a2);
    assert_non_null(strstr(s3, "# the legs settle"));
    /* a blank line between the new one and the next */
    assert_non_null(strstr(out, "\n\n# A move of the kind"));
    /* the segments stay where they were in the file: before [output] */
    assert_true(strstr(out, "[segment.3]") < strstr(out, "[output]"));
    assert_true(strstr(out, "[segment.1]") > strstr(out, "[trajectory]"));
    free(s1);
    free(s2);
    free(s3);
    free(a2);
    free(out);
    free(orig);
}

/* Segments that do not carry the original's header lines (a scenario
 * built otherwise) are matched by N, as before. */
static void test_without_lines_matched_by_number(void **state)
{
    char *orig = load(&S), *out, *s1, *a1;
    (void)state;
    S.seg[0].line = S.seg[1].line = 0;
    S.seg[0].duration = 30;
    out = scn_format(&S, orig);
    reread(out, &T);
    assert_true(T.seg[0].duration == 30.0);
    s1 = section(out, "[segment.1]", &a1);
    assert_non_null(strstr(s1, "anterior"));
    free(s1);
    free(a1);
    free(out);
    free(orig);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unchanged_is_byte_identical),
        cmocka_unit_test(test_swapped_segments_keep_their_comments),
        cmocka_unit_test(test_deleted_segment_goes_with_its_comments),
        cmocka_unit_test(test_inserted_segment_is_written_clean),
        cmocka_unit_test(test_without_lines_matched_by_number),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_explorer_segments.c — the explorer's segment list
 * (explorer_segments.c) without a terminal: inserting, deleting and moving
 * segments keep N = 1..nseg contiguous (the scenario written out reads back
 * with the segments in the new order, and a gap would not read), join
 * times are the cumulative durations (the ones path_init lays the path out
 * with), a kind change drops what the kind cannot have, the circle turned
 * into a path is the same motion, and on a session every list edit is one
 * undo step and re-runs. Segments are told apart by distinct durations.
 * Runs with cwd = tests/ (presets at ../presets/). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "testutil_explorer.h"
#include "testutil.h"
#include "path.h"
#include "trajectory.h"

#define TU_MOVE15 "../presets/move-15cm-forward.eva"

/* A path of n line segments with durations 1, 2, ..., n s. */
static void path_of(eva_scenario *s, int n)
{
    char key[64], val[32];
    int i;
    scn_defaults(s);
    assert_int_equal(scn_set(s, "model.file", "astronaut.sd", NULL), 0);
    assert_int_equal(scn_set(s, "trajectory.shape", "path", NULL), 0);
    for (i = 1; i <= n; i++) {
        snprintf(key, sizeof key, "segment.%d.duration", i);
        snprintf(val, sizeof val, "%d", i);
        assert_int_equal(scn_set(s, key, val, NULL), 0);
        snprintf(key, sizeof key, "segment.%d.to", i);
        snprintf(val, sizeof val, "%d 0", i);
        assert_int_equal(scn_set(s, key, val, NULL), 0);
    }
    assert_int_equal(s->nseg, n);
}

/* The durations in order must be want[0..n-1]. */
static void assert_order(const eva_scenario *s, const double *want, int n)
{
    int i;
    assert_int_equal(s->nseg, n);
    for (i = 0; i < n; i++)
        assert_true(s->seg[i].duration == want[i]);
}

/* Written out and read back: the same segments in the same order, under
 * [segment.1] ... [segment.n] (the reader refuses a gap). */
static void assert_round_trip(const eva_scenario *s)
{
    eva_scenario *b = malloc(sizeof *b);
    char *text = scn_format(s, NULL), hdr[32];
    eva_diag d;
    int i;
    assert_non_null(b);
    assert_non_null(text);
    for (i = 1; i <= s->nseg; i++) {
        snprintf(hdr, sizeof hdr, "[segment.%d]", i);
        assert_non_null(strstr(text, hdr));
    }
    snprintf(hdr, sizeof hdr, "[segment.%d]", s->nseg + 1);
    assert_null(strstr(text, hdr));
    if (scn_parse(text, "rt.eva", b, &d) != 0)
        fail_msg("written scenario does not read back: %s\n%s", d.msg, text);
    assert_int_equal(b->nseg, s->nseg);
    for (i = 0; i < s->nseg; i++) {
        assert_int_equal(b->seg[i].kind, s->seg[i].kind);
        assert_true(b->seg[i].duration == s->seg[i].duration);
        assert_true(b->seg[i].to[0] == s->seg[i].to[0]);
    }
    free(text);
    free(b);
}

static void test_insert_renumbers(void **state)
{
    eva_scenario *s = malloc(sizeof *s);
    const double after1[] = { 1, 1, 2, 3 }, first[] = { 1, 1, 1, 2, 3 };
    eva_diag d;
    (void)state;
    path_of(s, 3);
    /* after the first: the new one is segment.2 at the key defaults */
    assert_int_equal(xsg_insert(s, 0, &d), 1);
    assert_order(s, after1, 4);
    assert_int_equal(s->seg[1].kind, PATH_LINE);
    assert_true(s->seg[1].to[0] == 0.0 && s->seg[1].to[1] == 0.0);
    assert_true(s->seg[2].to[0] == 2.0 && s->seg[3].to[0] == 3.0); /* moved down intact */
    assert_round_trip(s);
    /* -1: before everything */
    assert_int_equal(xsg_insert(s, -1, &d), 0);
    assert_order(s, first, 5);
    assert_true(s->seg[1].to[0] == 1.0);
    /* a full list refuses */
    while (s->nseg < EVA_MAX_SEGMENTS)
        assert_true(xsg_insert(s, s->nseg - 1, &d) >= 0);
    assert_int_equal(xsg_insert(s, 0, &d), -1);
    assert_int_equal(s->nseg, EVA_MAX_SEGMENTS);
    free(s);
}

static void test_delete_renumbers(void **state)
{
    eva_scenario *s = malloc(sizeof *s);
    const double mid[] = { 1, 3, 4 }, ends[] = { 3 };
    eva_diag d;
    (void)state;
    path_of(s, 4);
    assert_int_equal(xsg_delete(s, 1, &d), 0);
    assert_order(s, mid, 3);
    assert_true(s->seg[1].to[0] == 3.0);
    assert_round_trip(s);
    assert_int_equal(xsg_delete(s, 2, &d), 0); /* the last */
    assert_int_equal(xsg_delete(s, 0, &d), 0); /* the first */
    assert_order(s, ends, 1);
    /* a path keeps one; out of range refused */
    assert_int_equal(xsg_delete(s, 0, &d), -1);
    assert_non_null(strstr(d.msg, "at least one"));
    assert_int_equal(xsg_delete(s, 5, &d), -1);
    assert_int_equal(s->nseg, 1);
    /* a circle runs none: its last segment may go */
    s->traj.shape = EVA_SHAPE_CIRCLE;
    assert_int_equal(xsg_delete(s, 0, &d), 0);
    assert_int_equal(s->nseg, 0);
    free(s);
}

static void test_move_reorders(void **state)
{
    eva_scenario *s = malloc(sizeof *s), *orig = malloc(sizeof *orig);
    const double down[] = { 2, 1, 3 }, last[] = { 2, 3, 1 };
    eva_diag d;
    (void)state;
    path_of(s, 3);
    *orig = *s;
    assert_int_equal(xsg_move(s, 0, +1, &d), 1);
    assert_order(s, down, 3);
    assert_int_equal(xsg_move(s, 1, +1, &d), 2);
    assert_order(s, last, 3);
    assert_round_trip(s);
    /* the ends refuse and change nothing */
    assert_int_equal(xsg_move(s, 2, +1, &d), -1);
    assert_int_equal(xsg_move(s, 0, -1, &d), -1);
    assert_order(s, last, 3);
    /* up twice: back where it was, every byte of every segment */
    assert_int_equal(xsg_move(s, 2, -1, &d), 1);
    assert_int_equal(xsg_move(s, 1, -1, &d), 0);
    assert_memory_equal(s->seg, orig->seg, sizeof s->seg);
    free(s);
    free(orig);
}

static void test_join_times_are_cumulative_durations(void **state)
{
    eva_scenario *s = malloc(sizeof *s);
    const double start[3] = { 0.3, -0.2, 0.1 };
    path_plan *p = malloc(sizeof *p);
    double t[EVA_MAX_SEGMENTS];
    int n, i;
    (void)state;
    path_of(s, 5); /* 1 + 2 + 3 + 4 + 5 s: joins at 1, 3, 6, 10 */
    assert_int_equal(scn_set(s, "segment.2.duration", "0.1", NULL), 0);
    n = xsg_join_times(s, t, EVA_MAX_SEGMENTS);
    assert_int_equal(n, 4);
    assert_close(t[0], 1.0, 1e-15);
    assert_close(t[1], 1.1, 1e-15);
    assert_close(t[2], 4.1, 1e-15);
    assert_close(t[3], 8.1, 1e-15);
    /* the times the path is laid out with, exactly */
    assert_int_equal(scn_path_layout(s, start, p), 0);
    for (i = 0; i < n; i++)
        assert_true(t[i] == p->t0[i + 1]);
    /* room for fewer; a circle has no joins */
    assert_int_equal(xsg_join_times(s, t, 2), 2);
    s->traj.shape = EVA_SHAPE_CIRCLE;
    assert_int_equal(xsg_join_times(s, t, EVA_MAX_SEGMENTS), 0);
    free(p);
    free(s);
}

static void test_kind_change_drops_what_it_cannot_have(void **state)
{
    eva_scenario *s = malloc(sizeof *s);
    eva_diag d;
    (void)state;
    path_of(s, 2);
    assert_int_equal(scn_set(s, "segment.1.turn", "30", NULL), 0);
    assert_int_equal(xsg_set_kind(s, 0, "rotate", &d), 0);
    assert_int_equal(s->seg[0].has_to, 0);
    assert_true(s->seg[0].turn == 30.0); /* a rotate keeps its turn */
    assert_int_equal(scn_path_check(s, &d), 0);
    assert_int_equal(xsg_set_kind(s, 1, "hold", &d), 0);
    assert_true(s->seg[1].turn == 0.0 && s->seg[1].to[0] == 0.0);
    assert_int_equal(scn_path_check(s, &d), 0);
    assert_int_equal(xsg_set_kind(s, 1, "arc", &d), 0);
    assert_true(s->seg[1].radius > 0);
    assert_int_equal(scn_path_check(s, &d), 0);
    assert_int_equal(xsg_set_kind(s, 1, "spiral", &d), -1);
    assert_int_equal(s->seg[1].kind, PATH_ARC);
    free(s);
}

/* The keys a row list shows: a hold only its kind and duration; an arc its
 * geometry; a ramp only with a smooth profile. */
static void test_keys_used_by_kind(void **state)
{
    eva_segment_cfg g;
    int k, hold = 0, arc = 0;
    (void)state;
    memset(&g, 0, sizeof g);
    for (k = 0; k < scn_nkeys; k++) {
        const scn_key *key = &scn_keys[k];
        if (key->sec != SCN_SEC_SEGMENT)
            continue;
        g.kind = PATH_HOLD;
        hold += xsg_key_used(&g, key);
        g.kind = PATH_ARC;
        g.profile = PATH_MINJERK;
        arc += xsg_key_used(&g, key);
        if (!strcmp(key->name, "ramp")) {
            assert_int_equal(xsg_key_used(&g, key), 0);
            g.profile = PATH_SMOOTH;
            assert_int_equal(xsg_key_used(&g, key), 1);
        }
        if (!strcmp(key->name, "to")) {
            g.kind = PATH_LINE;
            assert_int_equal(xsg_key_used(&g, key), 1);
        }
    }
    assert_int_equal(hold, 2); /* kind, duration */
    assert_int_equal(arc, 7);  /* kind, turn, radius, centre angle, sweep, duration, profile */
}

/* shape = path on a circle scenario: segment.1 is the same circle, so the
 * endpoint goes through the same poses at the same times. */
static void test_circle_to_path_is_the_same_motion(void **state)
{
    eva_scenario *s = malloc(sizeof *s);
    eva_task *task = malloc(sizeof *task);
    const double start[3] = { 0.4, 0.9, 0.3 };
    traj_motion *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    char what[200];
    eva_diag d;
    int k;
    (void)state;
    scn_defaults(s);
    assert_int_equal(scn_set(s, "trajectory.radius", "0.12", NULL), 0);
    assert_int_equal(scn_set(s, "trajectory.revolutions", "1.5", NULL), 0);
    assert_int_equal(scn_set(s, "trajectory.direction", "cw", NULL), 0);
    assert_int_equal(scn_set(s, "trajectory.center_angle", "30", NULL), 0);
    assert_int_equal(scn_compile_path(s, task, &d), 0);
    a->is_path = 0;
    assert_int_equal(traj_init(&a->circle, &task->circle, start), 0);
    assert_int_equal(xsg_to_path(s, what, sizeof what), 0);
    assert_non_null(strstr(what, "arc"));
    assert_int_equal(s->nseg, 1);
    assert_int_equal(scn_compile_path(s, task, &d), 0);
    b->is_path = 1;
    assert_int_equal(path_init(&b->path, task->seg, task->nseg, start), 0);
    assert_close(traj_motion_duration(b), traj_motion_duration(a), 1e-12);
    for (k = 0; k <= 100; k++) {
        double t = traj_motion_duration(a) * k / 100, pa[3], pb[3];
        traj_motion_eval(a, t, pa, NULL, NULL);
        traj_motion_eval(b, t, pb, NULL, NULL);
        assert_close(pb[0], pa[0], 1e-9);
        assert_close(pb[1], pa[1], 1e-9);
        assert_close(pb[2], pa[2], 1e-12);
    }
    /* a ramp no arc says exactly: a line at the defaults, said so */
    scn_defaults(s);
    assert_int_equal(scn_set(s, "trajectory.ramp", "1", NULL), 0);
    assert_int_equal(xsg_to_path(s, what, sizeof what), 0);
    assert_int_equal(s->nseg, 1);
    assert_int_equal(s->seg[0].kind, PATH_LINE);
    assert_non_null(strstr(what, "line"));
    /* segments already there stay as they are */
    assert_int_equal(xsg_to_path(s, what, sizeof what), 0);
    assert_int_equal(s->nseg, 1);
    assert_string_equal(what, "");
    free(a);
    free(b);
    free(task);
    free(s);
}

/* ---- on a session (xp_state without a terminal) ---- */

static int move_setup(void **state)
{
    xp_state *st = xp_state_new(TU_MOVE15, 0);
    *state = st;
    return st ? 0 : -1;
}

/* Each list edit: one undo step, the run redone for the new scenario. */
static void test_session_edits_undo_and_rerun(void **state)
{
    xp_state *st = *state;
    eva_session *s = st->ses;
    eva_segment_cfg seg0[EVA_MAX_SEGMENTS];
    eva_diag d;
    int h0 = s->hpos, n0 = s->scn.nseg;
    double T0 = s->res.t[s->res.n - 1];
    memcpy(seg0, s->scn.seg, sizeof seg0);
    assert_int_equal(n0, 2);
    /* add after segment 1: one step, a longer run by its 1 s */
    st->segv.seg = st->segv.row = 0;
    xsg_add(st);
    assert_int_equal(s->scn.nseg, 3);
    assert_int_equal(s->hpos, h0 + 1);
    assert_true(ses_result_current(s));
    assert_close(s->res.t[s->res.n - 1], T0 + s->scn.seg[1].duration, 1e-9);
    assert_int_equal(st->segv.seg, 1); /* the new one is selected */
    /* move it down, then delete it */
    xsg_reorder(st, +1);
    assert_int_equal(st->segv.seg, 2);
    assert_int_equal(s->scn.seg[1].kind, PATH_HOLD);
    assert_int_equal(s->hpos, h0 + 2);
    xsg_remove(st);
    assert_int_equal(s->hpos, h0 + 3);
    assert_memory_equal(s->scn.seg, seg0, (size_t)n0 * sizeof seg0[0]);
    assert_true(ses_result_current(s));
    /* three undos: back to the file's segments, one step each */
    assert_int_equal(ses_undo(s, &d), 0);
    assert_int_equal(s->scn.nseg, 3);
    assert_int_equal(ses_undo(s, &d), 0);
    assert_int_equal(ses_undo(s, &d), 0);
    assert_int_equal(s->scn.nseg, n0);
    assert_memory_equal(s->scn.seg, seg0, (size_t)n0 * sizeof seg0[0]);
    /* the last segment of a path is not deleted: a message, no step */
    st->segv.seg = 0;
    xsg_remove(st);
    xsg_remove(st);
    assert_int_equal(s->scn.nseg, 1);
    h0 = s->hpos;
    xsg_remove(st);
    assert_int_equal(s->scn.nseg, 1);
    assert_int_equal(s->hpos, h0);
    assert_non_null(strstr(st->msg.text, "at least one"));
}

/* A key row typed or nudged edits the selected segment only; kind cycles
 * and takes `to` away from a hold in the same step. */
static void test_session_key_rows(void **state)
{
    xp_state *st = *state;
    eva_session *s = st->ses;
    eva_diag d;
    int h0 = s->hpos, row_kind = s->scn.nseg, row_dur;
    st->segv.seg = 0;
    st->segv.row = row_kind; /* the first key row: kind */
    xsg_nudge(st, +1, 0);    /* line -> rotate: `to` goes with it */
    assert_int_equal(s->scn.seg[0].kind, PATH_ROTATE);
    assert_int_equal(s->scn.seg[0].has_to, 0);
    assert_int_equal(s->hpos, h0 + 1);
    assert_int_equal(s->run_state == EVA_OUTCOME_INVALID, 0);
    assert_int_equal(ses_undo(s, &d), 0);
    assert_true(s->scn.seg[0].to[0] == 0.15);
    /* duration: the row after to and turn of a line */
    row_dur = row_kind + 3;
    st->segv.row = row_dur;
    xsg_nudge(st, +1, 1);
    assert_close(s->scn.seg[0].duration, 20.0 + 5.0, 1e-12);
    assert_true(s->scn.seg[1].duration == 5.0);
    xsg_apply_text(st, "12.5");
    assert_true(s->scn.seg[0].duration == 12.5);
    assert_true(ses_result_current(s));
    assert_close(s->res.t[s->res.n - 1], 12.5 + 5.0, 1e-9);
    /* a bad value: refused with the key table's words, nothing changes */
    h0 = s->hpos;
    xsg_apply_text(st, "-1");
    assert_int_equal(s->hpos, h0);
    assert_non_null(strstr(st->msg.text, "segment.1.duration"));
}

/* trajectory.shape is a parameter row; to path on a circle scenario adds
 * the circle as segment.1 in the same (one) undo step. */
static void test_shape_row(void **state)
{
    xp_state *st = *state;
    eva_session *s = st->ses;
    eva_diag d;
    int i, row = -1, h0 = s->hpos;
    for (i = 0; i < xpp_count(); i++)
        if (xpp_row(i)->k && !strcmp(xpp_row(i)->key, "trajectory.shape"))
            row = i;
    assert_true(row >= 0);
    assert_int_equal(xpp_row(row)->kind, XPK_CHOICE);
    assert_int_equal(s->scn.traj.shape, EVA_SHAPE_CIRCLE);
    assert_int_equal(s->scn.nseg, 0);
    xpp_nudge(st, row, +1, 0);
    assert_int_equal(s->scn.traj.shape, EVA_SHAPE_PATH);
    assert_int_equal(s->scn.nseg, 1);
    assert_int_equal(s->scn.seg[0].kind, PATH_ARC);
    assert_int_equal(s->hpos, h0 + 1);
    assert_int_equal(s->run_state, EVA_OUTCOME_OK);
    assert_true(ses_result_current(s));
    assert_int_equal(ses_undo(s, &d), 0);
    assert_int_equal(s->scn.traj.shape, EVA_SHAPE_CIRCLE);
    assert_int_equal(s->scn.nseg, 0);
    /* the list row names the family and shows its count */
    for (i = 0; i < xpp_count(); i++)
        if (xpp_row(i)->kind == XPK_LIST) {
            char val[32];
            int dim;
            assert_string_equal(xpp_row(i)->label, "segments");
            xpp_value(st, i, val, sizeof val, &dim);
            assert_string_equal(val, "0");
            assert_int_equal(dim, 1); /* a circle runs none */
            return;
        }
    fail_msg("no segments row");
}

/* A whole file into memory (NULL when it cannot be read). */
static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    long n;
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
        (buf = calloc(1, (size_t)n + 1)) && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    return buf;
}

static void spit(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fputs(text, f) >= 0, 1);
    fclose(f);
}

/* Saved after a reorder, the file keeps each segment's comments with it;
 * reordered back and saved again, it is the original byte for byte; an
 * undo past the second save and a third save give the first file again
 * (the session keeps the segments' header lines in step with its text). */
static void test_saves_keep_comments_with_segments(void **state)
{
    char dir[] = "/tmp/evadyn-segXXXXXX", scn[64], sd[64];
    char *orig, *model, *first, *now;
    xp_state *st;
    eva_session *s;
    eva_diag d;
    (void)state;
    assert_non_null(mkdtemp(dir));
    snprintf(scn, sizeof scn, "%s/move.eva", dir);
    snprintf(sd, sizeof sd, "%s/astronaut.sd", dir);
    orig = slurp(TU_MOVE15);
    model = slurp("../presets/astronaut.sd");
    assert_non_null(orig);
    assert_non_null(model);
    spit(scn, orig);
    spit(sd, model);
    st = xp_state_new(scn, 0);
    assert_non_null(st);
    s = st->ses;
    st->segv.seg = st->segv.row = 0;
    xsg_reorder(st, +1); /* the hold first */
    assert_int_equal(ses_save(s, NULL, &d), 0);
    first = slurp(scn);
    assert_non_null(strstr(first, "[segment.1]\nkind = hold                # the legs settle"));
    assert_non_null(strstr(first, "[segment.2]\nkind = line\nto = 0.15 0                # m, anterior"));
    xsg_reorder(st, -1); /* back */
    assert_int_equal(ses_save(s, NULL, &d), 0);
    now = slurp(scn);
    assert_string_equal(now, orig);
    free(now);
    assert_int_equal(ses_undo(s, &d), 0);
    assert_int_equal(s->scn.seg[0].kind, PATH_HOLD);
    assert_int_equal(ses_save(s, NULL, &d), 0);
    now = slurp(scn);
    assert_string_equal(now, first);
    free(now);
    free(first);
    xp_state_free(st);
    unlink(scn);
    unlink(sd);
    rmdir(dir);
    free(orig);
    free(model);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_insert_renumbers),
        cmocka_unit_test(test_delete_renumbers),
        cmocka_unit_test(test_move_reorders),
        cmocka_unit_test(test_join_times_are_cumulative_durations),
        cmocka_unit_test(test_kind_change_drops_what_it_cannot_have),
        cmocka_unit_test(test_keys_used_by_kind),
        cmocka_unit_test(test_circle_to_path_is_the_same_motion),
        cmocka_unit_test_setup_teardown(test_session_edits_undo_and_rerun, move_setup,
                                        tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_session_key_rows, move_setup, tu_xp_teardown),
        cmocka_unit_test_setup_teardown(test_shape_row, tu_xp_setup, tu_xp_teardown),
        cmocka_unit_test(test_saves_keep_comments_with_segments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

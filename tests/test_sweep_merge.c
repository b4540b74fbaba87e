/* test_sweep_merge.c — shards back into the whole sweep: a round trip
 * (the grid run once, written as shards by sweep_csv, read back in a
 * shuffled order) gives every cell exactly (status, joint, the worst ratio
 * to the bit, failure time and reason) and the whole CSV byte for byte;
 * missing, repeated and foreign shards are told apart. Runs from tests/. */
#include "testutil.h"

#include <stdlib.h>
#include <unistd.h>

#include "load.h"
#include "sweep_merge.h"
#include "sweep_out.h"

#define FIXED "../presets/sts63-fixed.eva"

typedef struct {
    eva_scenario *s;
    eva_model *m;
    sweep_spec sp;
    sweep_result whole;
    char dir[64];
} fixture;

static void setup_grid(fixture *f, const char *a0, const char *a1)
{
    eva_diag d;
    f->s = malloc(sizeof *f->s);
    f->m = malloc(sizeof *f->m);
    assert_non_null(f->s);
    assert_non_null(f->m);
    assert_int_equal(eva_load(FIXED, NULL, 0, f->s, NULL, f->m, &d), 0);
    f->sp = sweep_default_spec();
    f->sp.base = f->s;
    f->sp.model = f->m;
    f->sp.jobs = 2;
    assert_int_equal(sweep_parse_axis(a0, &f->sp.ax[0], &d), 0);
    f->sp.nax = 1;
    if (a1) {
        assert_int_equal(sweep_parse_axis(a1, &f->sp.ax[1], &d), 0);
        f->sp.nax = 2;
    }
    assert_int_equal(sweep_run(&f->sp, &f->whole, &d), 0);
    snprintf(f->dir, sizeof f->dir, "/tmp/test_sweep_merge.XXXXXX");
    assert_non_null(mkdtemp(f->dir));
}

static void teardown_grid(fixture *f, int nfiles)
{
    char p[128];
    int i;
    for (i = 0; i < nfiles; i++) {
        snprintf(p, sizeof p, "%s/part-%d.csv", f->dir, i + 1);
        unlink(p);
    }
    rmdir(f->dir);
    sweep_result_free(&f->whole);
    free(f->s);
    free(f->m);
}

/* Shard i of n written as `evadyn sweep --shard i/n --csv` would. The
 * cells are copied out of the whole run: the same bits as running them. */
static void write_shard(fixture *f, int i, int n)
{
    sweep_spec sp = f->sp;
    sweep_result r = f->whole;
    char path[128];
    FILE *fp;
    snprintf(path, sizeof path, "%s/part-%d.csv", f->dir, i);
    sp.shard = i;
    sp.nshard = n;
    sweep_shard(sweep_total(sp.ax, sp.nax), i, n, &r.first, &r.count);
    r.cell = f->whole.cell + r.first;
    r.ratio = f->whole.ratio + (size_t)r.first * 2 * (size_t)r.nj;
    fp = fopen(path, "w");
    assert_non_null(fp);
    sweep_csv(&sp, &r, 1, fp);
    fclose(fp);
}

static char *whole_csv(const fixture *f)
{
    FILE *fp = tmpfile();
    sweep_spec sp = f->sp;
    assert_non_null(fp);
    sweep_csv(&sp, &f->whole, 1, fp);
    return tu_slurp_stream(fp);
}

static char *merged_csv(const sweep_merged *m)
{
    FILE *fp = tmpfile();
    assert_non_null(fp);
    sweep_merge_csv(m, fp);
    return tu_slurp_stream(fp);
}

static void test_round_trip(void **state)
{
    fixture f;
    sweep_merged m;
    eva_diag d;
    char paths[7][128], *a, *b;
    const char *order[7];
    static const int shuffle[7] = {5, 2, 7, 1, 4, 6, 3};
    long k, nfail = 0;
    int i;
    (void)state;
    /* radius past reach fails: failed cells with reasons and times */
    setup_grid(&f, "trajectory.radius=0.02:0.2:10", "trajectory.period=5:20:4");
    for (i = 1; i <= 7; i++)
        write_shard(&f, i, 7);
    for (i = 0; i < 7; i++) {
        snprintf(paths[i], sizeof paths[i], "%s/part-%d.csv", f.dir, shuffle[i]);
        order[i] = paths[i];
    }
    assert_int_equal(sweep_merge_read(order, 7, &m, &d), 0);
    assert_int_equal(m.nmissing, 0);
    assert_int_equal(m.nrepeated, 0);
    assert_int_equal(m.spec.merged, 7);
    assert_int_equal(m.res.count, f.whole.count);
    assert_int_equal(m.res.nj, f.whole.nj);
    assert_string_equal(m.scn->name, f.s->name);
    for (i = 0; i < m.spec.nax; i++) { /* the axes to the bit, from 17 digits */
        assert_string_equal(m.spec.ax[i].key, f.sp.ax[i].key);
        assert_true(m.spec.ax[i].from == f.sp.ax[i].from && m.spec.ax[i].to == f.sp.ax[i].to);
        assert_int_equal(m.spec.ax[i].n, f.sp.ax[i].n);
    }
    for (k = 0; k < m.res.count; k++) {
        const sweep_cell *x = &m.res.cell[k], *y = &f.whole.cell[k];
        assert_int_equal(x->status, y->status);
        assert_int_equal(x->limiting_joint, y->limiting_joint);
        if (y->limiting_joint >= 0)
            assert_int_equal(x->limiting_qty, y->limiting_qty);
        assert_true(x->worst == y->worst || (isnan(x->worst) && isnan(y->worst)));
        assert_true(x->fail_t == y->fail_t);
        assert_string_equal(x->reason, y->reason);
        nfail += y->status == SWEEP_FAILED;
    }
    assert_true(nfail > 0); /* the reasons were exercised */
    a = whole_csv(&f);
    b = merged_csv(&m);
    assert_string_equal(a, b);
    free(a);
    free(b);
    sweep_merge_free(&m);
    teardown_grid(&f, 7);
}

static void test_missing_and_repeated(void **state)
{
    fixture f;
    sweep_merged m;
    eva_diag d;
    char p[5][128];
    const char *order[5];
    int i;
    (void)state;
    setup_grid(&f, "trajectory.radius=0.02:0.2:12", NULL);
    for (i = 1; i <= 4; i++) {
        write_shard(&f, i, 4);
        snprintf(p[i - 1], sizeof p[i - 1], "%s/part-%d.csv", f.dir, i);
    }
    /* shard 3 (cells 6..8) left out, shard 2 (cells 3..5) twice */
    order[0] = p[1];
    order[1] = p[0];
    order[2] = p[3];
    order[3] = p[1];
    assert_int_equal(sweep_merge_read(order, 4, &m, &d), 0);
    assert_int_equal(m.nmissing, 3);
    assert_int_equal(m.nmiss_span, 1);
    assert_int_equal(m.missing[0].lo, 6);
    assert_int_equal(m.missing[0].hi, 8);
    assert_int_equal(m.nrepeated, 3);
    assert_int_equal(m.nrep_span, 1);
    assert_int_equal(m.repeated[0].lo, 3);
    assert_int_equal(m.repeated[0].hi, 5);
    assert_int_equal(m.repeated[0].part, 0);
    assert_int_equal(m.repeated[0].other, 3);
    sweep_merge_free(&m);
    /* a shard of another sweep */
    {
        fixture g;
        char q[128];
        setup_grid(&g, "trajectory.radius=0.02:0.2:13", NULL);
        write_shard(&g, 1, 2);
        snprintf(q, sizeof q, "%s/part-1.csv", g.dir);
        order[0] = p[0];
        order[1] = q;
        assert_int_equal(sweep_merge_read(order, 2, &m, &d), -1);
        assert_non_null(strstr(d.msg, "another sweep"));
        assert_string_equal(d.file, q);
        sweep_merge_free(&m);
        teardown_grid(&g, 1);
    }
    teardown_grid(&f, 4);
}

/* A row whose "# cell" line is missing (another cell's line standing in
 * for it, so the counts agree) is refused: its outcome would otherwise be
 * taken as ok whatever the row says (seen while writing the sweep_merge
 * fuzz harness, whose invariant now checks it too). */
static void test_row_without_outcome(void **state)
{
    fixture f;
    sweep_merged m;
    eva_diag d;
    char p[128], *text, *one, *end, *zero;
    const char *order[1];
    FILE *fp;
    (void)state;
    setup_grid(&f, "trajectory.radius=0.02:0.2:3", NULL);
    write_shard(&f, 1, 1);
    snprintf(p, sizeof p, "%s/part-1.csv", f.dir);
    order[0] = p;
    assert_int_equal(sweep_merge_read(order, 1, &m, &d), 0);
    sweep_merge_free(&m);
    /* "# cell 1 ..." replaced by a second "# cell 0 ..." */
    text = tu_slurp(p);
    assert_non_null(text);
    one = strstr(text, "\n# cell 1 ");
    assert_non_null(one);
    end = strchr(one + 1, '\n');
    assert_non_null(end);
    fp = fopen(p, "w");
    assert_non_null(fp);
    fwrite(text, 1, (size_t)(one + 1 - text), fp);
    zero = strstr(text, "# cell 0 ");
    assert_non_null(zero);
    fwrite(zero, 1, (size_t)(strchr(zero, '\n') + 1 - zero), fp);
    fputs(end + 1, fp);
    fclose(fp);
    free(text);
    assert_int_equal(sweep_merge_read(order, 1, &m, &d), -1);
    assert_non_null(strstr(d.msg, "cell 1 has no '# cell 1"));
    assert_string_equal(d.file, p);
    sweep_merge_free(&m);
    teardown_grid(&f, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_missing_and_repeated),
        cmocka_unit_test(test_row_without_outcome),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

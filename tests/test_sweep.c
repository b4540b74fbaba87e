/* test_sweep.c — parameter sweeps: the ratio definition's closed forms,
 * --vary parsing and spacing, shards that tile the grid, and sweeps that
 * agree with single runs of the same settings, whatever the number of jobs
 * or shards. Runs from tests/ (presets in ../presets). */
#include "testutil.h"

#include <stdlib.h>

#include "load.h"
#include "sim.h"
#include "summary.h"
#include "sweep_out.h"

#define FIXED "../presets/sts63-fixed.eva"
#define COMPLIANT "../presets/sts63-compliant.eva"

typedef struct {
    eva_scenario *s;
    eva_model *m;
} loaded;

static loaded load_preset(const char *path)
{
    loaded l;
    eva_diag d;
    l.s = malloc(sizeof *l.s);
    l.m = malloc(sizeof *l.m);
    assert_non_null(l.s);
    assert_non_null(l.m);
    if (eva_load(path, NULL, 0, l.s, NULL, l.m, &d) != 0)
        fail_msg("cannot load %s: %s", path, d.msg);
    return l;
}

static void unload(loaded *l)
{
    free(l->s);
    free(l->m);
}

/* A spec over the whole grid of one or two axes. */
static sweep_spec spec2(const loaded *l, const char *a0, const char *a1, int jobs)
{
    sweep_spec sp = sweep_default_spec();
    eva_diag d;
    sp.base = l->s;
    sp.model = l->m;
    assert_int_equal(sweep_parse_axis(a0, &sp.ax[0], &d), 0);
    sp.nax = 1;
    if (a1) {
        assert_int_equal(sweep_parse_axis(a1, &sp.ax[1], &d), 0);
        sp.nax = 2;
    }
    sp.jobs = jobs;
    sp.first = 0;
    sp.count = sweep_total(sp.ax, sp.nax);
    return sp;
}

/* The CSV of a result as a malloc'd string. */
static char *csv_text(const sweep_spec *sp, const sweep_result *r, int header)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    sweep_csv(sp, r, header, f);
    return tu_slurp_stream(f);
}

/* ---- the ratio: 1 exactly at a limit, above 1 only outside ---------- */

static void test_band_ratio_closed_forms(void **state)
{
    const double wrist_tq[2] = {-17.2, 13.1}; /* around zero */
    const double elbow[2] = {0.0, 130.0};
    const double shoulder[2] = {0.0, 180.0};
    const double point[2] = {5.0, 5.0};
    (void)state;
    /* torque from zero: the fraction of the way to the limit on the side reached */
    assert_close(sweep_band_ratio(wrist_tq, 0.0, -8.6, 0.0), 0.5, 1e-15);
    assert_close(sweep_band_ratio(wrist_tq, 0.0, -1.0, 6.55), 0.5, 1e-15);
    assert_close(sweep_band_ratio(wrist_tq, 0.0, 2.0, 3.0), 3.0 / 13.1, 1e-15); /* one-sided */
    assert_close(sweep_band_ratio(wrist_tq, 0.0, -17.2, 13.1), 1.0, 1e-15);      /* on both */
    /* past the band: 1 plus the excess in band widths */
    assert_close(sweep_band_ratio(wrist_tq, 0.0, -1.0, 26.2), 1.0 + 13.1 / 30.3, 1e-15);
    /* angle from the start posture (SPEC §12): an elbow starting at 125 of
     * 0..130 that does not move uses none of its room, not 0.92 of it */
    assert_close(sweep_band_ratio(elbow, 125.0, 125.0, 125.0), 0.0, 0.0);
    assert_close(sweep_band_ratio(elbow, 125.0, 62.5, 127.5), 0.5, 1e-15);   /* both sides half */
    assert_close(sweep_band_ratio(elbow, 125.0, 100.0, 129.0), 0.8, 1e-15);  /* 4 of 5 up */
    assert_close(sweep_band_ratio(elbow, 125.0, 25.0, 125.0), 0.8, 1e-15);   /* 100 of 125 down */
    /* a start on a limit: reaching it is 1, going past it by e is 1 + e/width */
    assert_close(sweep_band_ratio(shoulder, 0.0, 0.0, 25.6), 1.0, 0.0);
    assert_close(sweep_band_ratio(shoulder, 0.0, -0.0287, 25.6), 1.0 + 0.0287 / 180.0, 1e-15);
    /* a start outside the band counts from the nearer limit */
    assert_close(sweep_band_ratio(elbow, 140.0, 65.0, 100.0), 0.5, 1e-15);
    /* limits given max first are the same band */
    {
        const double rev[2] = {130.0, 0.0};
        assert_close(sweep_band_ratio(rev, 125.0, 100.0, 129.0), 0.8, 1e-15);
    }
    /* a band of zero width: on it 1, off it infinite */
    assert_close(sweep_band_ratio(point, 5.0, 5.0, 5.0), 1.0, 0.0);
    assert_true(isinf(sweep_band_ratio(point, 5.0, 5.0, 5.1)));
    /* no samples */
    assert_true(isnan(sweep_band_ratio(elbow, 0.0, NAN, NAN)));
}

/* Over many random bands, references and ranges: ratio > 1 exactly when the
 * range leaves the band, ratio >= 1 exactly when it reaches it, and the
 * ratio grows with the excursion. */
static void test_band_ratio_matches_exceeded(void **state)
{
    uint64_t rng = 99;
    int k;
    (void)state;
    for (k = 0; k < 20000; k++) {
        double lim[2], lo, hi, a, b, vmin, vmax, ref, r, r2;
        lo = tu_rand(&rng, -100, 100);
        hi = lo + tu_rand(&rng, 0.1, 100);
        lim[0] = lo;
        lim[1] = hi;
        ref = tu_rand(&rng, lo, hi);
        a = tu_rand(&rng, -150, 150);
        b = tu_rand(&rng, -150, 150);
        vmin = a < b ? a : b;
        vmax = a < b ? b : a;
        if (vmin > ref)   /* a run starts at its reference */
            vmin = ref;
        if (vmax < ref)
            vmax = ref;
        r = sweep_band_ratio(lim, ref, vmin, vmax);
        if (vmin < lo || vmax > hi)
            assert_true(r > 1.0);
        else
            assert_true(r <= 1.0 && r >= 0.0);
        r2 = sweep_band_ratio(lim, ref, vmin - 1.0, vmax + 1.0);
        assert_true(r2 >= r);
    }
}

/* ---- axes and shards ------------------------------------------------ */

static void test_parse_axis(void **state)
{
    sweep_axis ax;
    eva_diag d;
    char buf[64];
    (void)state;
    assert_int_equal(sweep_parse_axis("trajectory.radius=0.05:0.3:6", &ax, &d), 0);
    assert_string_equal(ax.key, "trajectory.radius");
    assert_int_equal(ax.n, 6);
    assert_close(sweep_value(&ax, 0), 0.05, 0.0);
    assert_close(sweep_value(&ax, 5), 0.3, 0.0); /* the last is TO exactly */
    assert_close(sweep_value(&ax, 2), 0.15, 1e-15);
    sweep_value_text(&ax, 2, buf, sizeof buf);
    assert_string_equal(buf, "0.15");
    /* decreasing ranges and a single value */
    assert_int_equal(sweep_parse_axis("joint.hip.stiffness=300:100:3", &ax, &d), 0);
    assert_close(sweep_value(&ax, 1), 200.0, 1e-12);
    assert_int_equal(sweep_parse_axis("trajectory.period=7:99:1", &ax, &d), 0);
    assert_close(sweep_value(&ax, 0), 7.0, 0.0);
    /* bad syntax */
    assert_int_equal(sweep_parse_axis("trajectory.radius", &ax, &d), -1);
    assert_int_equal(sweep_parse_axis("=0:1:2", &ax, &d), -1);
    assert_int_equal(sweep_parse_axis("trajectory.radius=0:1", &ax, &d), -1);
    assert_int_equal(sweep_parse_axis("trajectory.radius=0:1:2:3", &ax, &d), -1);
    assert_int_equal(sweep_parse_axis("trajectory.radius=a:1:2", &ax, &d), -1);
    assert_int_equal(sweep_parse_axis("trajectory.radius=0:1e999:2", &ax, &d), -1);
    assert_int_equal(sweep_parse_axis("trajectory.radius=0:1:0", &ax, &d), -1);
    assert_int_equal(sweep_parse_axis("trajectory.radius=0:1:2.5", &ax, &d), -1);
    assert_int_equal(sweep_parse_axis("trajectory.radius=0:1:", &ax, &d), -1);
    assert_int_equal(sweep_parse_axis("trajectory.radius=0:1:-3", &ax, &d), -1);
}

/* --vary reads numbers as --set does: a subnormal such as 1e-320 is one
 * (scn_set takes it), and the values between ends whose difference
 * overflows are finite, the middle of a symmetric range exactly 0. */
static void test_axis_extremes(void **state)
{
    sweep_axis ax;
    eva_diag d;
    eva_scenario s;
    char text[64];
    int i;
    (void)state;
    assert_int_equal(sweep_parse_axis("trajectory.ramp=1e-320:1e-319:2", &ax, &d), 0);
    assert_true(ax.from == 1e-320);
    sweep_value_text(&ax, 0, text, sizeof text);
    scn_defaults(&s);
    assert_int_equal(scn_set(&s, "trajectory.ramp", text, &d), 0);
    assert_true(s.traj.ramp == 1e-320);
    assert_int_equal(sweep_parse_axis("joint.hip.stiffness=-1.7e308:1.7e308:5", &ax, &d), 0);
    for (i = 0; i < 5; i++)
        assert_true(isfinite(sweep_value(&ax, i)));
    assert_true(sweep_value(&ax, 2) == 0.0);
    assert_true(fabs(sweep_value(&ax, 1) + 0.85e308) <= 0.85e308 * 1e-15);
    assert_true(sweep_value(&ax, 4) == 1.7e308);
}

/* Shards are contiguous, in order, tile [0, total) and differ in size by
 * at most one. */
static void test_shards_tile(void **state)
{
    static const long totals[] = {1, 2, 7, 12, 100, 2500, 99991};
    size_t t;
    (void)state;
    for (t = 0; t < sizeof totals / sizeof totals[0]; t++) {
        int n;
        for (n = 1; n <= 13; n++) {
            long next = 0, lo = totals[t], hi = 0;
            int i;
            for (i = 1; i <= n; i++) {
                long first, count;
                sweep_shard(totals[t], i, n, &first, &count);
                assert_int_equal(first, next);
                assert_true(count >= 0);
                next = first + count;
                lo = count < lo ? count : lo;
                hi = count > hi ? count : hi;
            }
            assert_int_equal(next, totals[t]);
            assert_true(hi - lo <= 1);
        }
    }
}

/* ---- sweeps against single runs --------------------------------------- */

/* Run one cell by hand: the base scenario with the keys set as the sweep
 * prints them, scn_compile, sim_run_task, sum_compute; then check the
 * sweep's cell. */
static void check_cell_by_hand(const loaded *l, const sweep_spec *sp, const sweep_result *r,
                               long index)
{
    eva_scenario *s = malloc(sizeof *s);
    eva_task *t = malloc(sizeof *t); /* the cell compiled: which joint each column is */
    const sweep_cell *c = &r->cell[index - r->first];
    const double *ratio = &r->ratio[(size_t)(index - r->first) * 2 * (size_t)r->nj];
    eva_result res;
    eva_summary sum;
    eva_diag d;
    long rest = index;
    int a, j, rc, worst_j = -1, worst_q = 0;
    double worst = NAN;
    assert_non_null(s);
    assert_non_null(t);
    *s = *l->s;
    for (a = 0; a < sp->nax; a++) {
        char val[64];
        snprintf(val, sizeof val, "%.12g", sweep_value(&sp->ax[a], (int)(rest % sp->ax[a].n)));
        rest /= sp->ax[a].n;
        if (scn_set(s, sp->ax[a].key, val, &d) != 0) {
            assert_int_equal(c->status, SWEEP_INVALID);
            free(s);
            free(t);
            return;
        }
    }
    sim_result_init(&res);
    rc = scn_compile(s, l->m, t, &d) != 0 ? EVA_OUTCOME_INVALID
                                           : sim_run_task(NULL, l->m, t, &res, &d, NULL, NULL);
    if (rc < 0) {
        assert_int_equal(c->status, SWEEP_INVALID);
        goto out;
    }
    sum_compute(t, &res, &sum);
    if (res.failed)
        assert_int_equal(c->status, SWEEP_FAILED);
    else
        assert_int_equal(c->status, sum.exceeded   ? SWEEP_EXCEEDED
                                    : sum.at_limit ? SWEEP_AT_LIMIT
                                                   : SWEEP_OK);
    /* The ratios, from the summary's extremes by the documented rule,
     * written out here independently of sweep_band_ratio. */
    for (j = 0; j < t->nq; j++) { /* column j: coordinate j, its joint as written */
        int sj = t->joint[j].scn_joint;
        const eva_joint_cfg *jc = sj >= 0 ? &s->joint[sj] : NULL;
        const eva_joint_summary *js = &sum.joint[j];
        int q;
        for (q = 0; q < 2 && jc; q++) {
            int has = q ? jc->has_torque_limits : jc->has_angle_limits;
            const double *lim = q ? jc->torque_limits : jc->angle_limits;
            double vmin = q ? js->torque.min : js->angle.min;
            double vmax = q ? js->torque.max : js->angle.max;
            int exceeded = q ? js->torque_exceeded : js->angle_exceeded;
            double expect;
            if (!has) {
                assert_true(isnan(ratio[2 * j + q]));
                continue;
            }
            {
                /* the documented rule, from the start angle (or zero torque) */
                double ref = q ? 0.0 : jc->start, width = lim[1] - lim[0];
                double past = fmax(vmax - lim[1], lim[0] - vmin);
                if (ref < lim[0])
                    ref = lim[0];
                if (ref > lim[1])
                    ref = lim[1];
                if (past > 0.0)
                    expect = 1.0 + past / width;
                else if (vmax >= lim[1] || vmin <= lim[0])
                    expect = 1.0;
                else
                    expect = fmax(vmax > ref + 1e-9 * (1 + fabs(ref))
                                      ? (vmax - ref) / (lim[1] - ref) : 0.0,
                                  vmin < ref - 1e-9 * (1 + fabs(ref))
                                      ? (ref - vmin) / (ref - lim[0]) : 0.0);
            }
            assert_close(ratio[2 * j + q], expect, 1e-12 * (1 + fabs(expect)));
            /* and it says what the summary says: exceeded only past the
             * tolerance, so a ratio above 1 may still be "at limit" */
            if (exceeded)
                assert_true(ratio[2 * j + q] > 1.0);
            if (ratio[2 * j + q] <= 1.0)
                assert_int_equal(exceeded, 0);
            if (isnan(worst) || expect > worst) {
                worst = expect;
                worst_j = j;
                worst_q = q;
            }
        }
    }
    assert_int_equal(c->limiting_joint, worst_j);
    if (worst_j >= 0) {
        assert_int_equal(c->limiting_qty, worst_q);
        assert_close(c->worst, worst, 1e-12 * (1 + fabs(worst)));
    }
out:
    sim_result_free(&res);
    free(s);
    free(t);
}

static void test_cells_equal_single_runs_fixed(void **state)
{
    loaded l = load_preset(FIXED);
    sweep_spec sp = spec2(&l, "trajectory.radius=0.05:0.3:4", "trajectory.period=5:20:3", 2);
    sweep_result r;
    eva_diag d;
    long k, seen[SWEEP_NSTATUS] = {0};
    (void)state;
    assert_int_equal(sweep_run(&sp, &r, &d), 0);
    assert_int_equal(r.count, 12);
    assert_int_equal(r.nj, 6);
    for (k = 0; k < r.count; k++) {
        check_cell_by_hand(&l, &sp, &r, k);
        seen[sweep_status_index(r.cell[k].status)]++;
    }
    /* the grid spans the interesting outcomes: within limits, past them,
     * and out of reach */
    assert_true(seen[sweep_status_index(SWEEP_OK)] > 0);
    assert_true(seen[sweep_status_index(SWEEP_EXCEEDED)] > 0);
    assert_true(seen[sweep_status_index(SWEEP_FAILED)] > 0);
    sweep_result_free(&r);
    unload(&l);
}

static void test_cells_equal_single_runs_compliant(void **state)
{
    loaded l = load_preset(COMPLIANT);
    sweep_spec sp = spec2(&l, "joint.hip.stiffness=100:400:3", "trajectory.radius=0.05:0.1:2", 2);
    sweep_result r;
    eva_diag d;
    long k;
    (void)state;
    assert_int_equal(sweep_run(&sp, &r, &d), 0);
    assert_int_equal(r.count, 6);
    for (k = 0; k < r.count; k++)
        check_cell_by_hand(&l, &sp, &r, k);
    sweep_result_free(&r);
    unload(&l);
}

/* A poll that stops at once: cells are taken in index order, so those run
 * form a prefix, each equal to a single run; the rest say they were not
 * run. (A 50 x 50 compliant grid takes seconds, the first poll comes after
 * 0.1 s, so some cells are always left.) */
static int stop_now(void *user, long done, long count)
{
    long *calls = user;
    assert_true(done >= 0 && done <= count);
    (*calls)++;
    return 1;
}

static void test_poll_stops(void **state)
{
    loaded l = load_preset(COMPLIANT);
    sweep_spec sp = spec2(&l, "trajectory.radius=0.025:0.15:50", "trajectory.period=10:40:50", 2);
    sweep_result r;
    eva_diag d;
    long k, calls = 0, run = 0;
    (void)state;
    sp.poll = stop_now;
    sp.poll_user = &calls;
    assert_int_equal(sweep_run(&sp, &r, &d), 0);
    assert_int_equal(r.count, 2500);
    assert_true(calls >= 1);
    while (run < r.count && !strstr(r.cell[run].reason, "not run"))
        run++;
    assert_true(run < r.count);
    for (k = 0; k < run && k < 4; k++)
        check_cell_by_hand(&l, &sp, &r, k);
    for (k = run; k < r.count; k++) {
        assert_int_equal(r.cell[k].status, SWEEP_INVALID);
        assert_non_null(strstr(r.cell[k].reason, "not run"));
        assert_true(isnan(r.ratio[(size_t)k * 2 * (size_t)r.nj]));
    }
    sweep_result_free(&r);
    unload(&l);
}

/* The gnuplot map's boundary is, at each period, the largest radius whose
 * cell is ok (worked out here from the cells), and its cells block holds
 * every cell once. */
static void test_gnuplot_boundary(void **state)
{
    loaded l = load_preset(FIXED);
    sweep_spec sp = spec2(&l, "trajectory.radius=0.02:0.2:10", "trajectory.period=5:20:4", 2);
    sweep_result r;
    eva_diag d;
    FILE *f = tmpfile();
    char *text, *b, *line, *save = NULL;
    int i1, i2, nb = 0, ncell = 0, in_cells = 0, in_bound = 0, nexpect = 0;
    double bx[8], by[8];
    (void)state;
    assert_non_null(f);
    assert_int_equal(sweep_run(&sp, &r, &d), 0);
    sweep_gnuplot(&sp, &r, "test", "map.gp", f);
    text = tu_slurp_stream(f);
    for (line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        if (strncmp(line, "$cells << EOD", 13) == 0) {
            in_cells = 1;
            continue;
        }
        if (strncmp(line, "$boundary << EOD", 16) == 0) {
            in_bound = 1;
            continue;
        }
        if (strcmp(line, "EOD") == 0) {
            in_cells = in_bound = 0;
            continue;
        }
        if (in_cells && line[0] != '#')
            ncell++;
        if (in_bound) {
            assert_true(nb < 8);
            assert_int_equal(sscanf(line, "%lf %lf", &bx[nb], &by[nb]), 2);
            nb++;
        }
    }
    assert_int_equal(ncell, 40);
    b = NULL;
    for (i2 = 0, i1 = 0; i2 < 4; i2++) {
        double best = NAN, period = sweep_value(&sp.ax[1], i2);
        int k;
        for (i1 = 0; i1 < 10; i1++)
            if (r.cell[i2 * 10 + i1].status == SWEEP_OK)
                best = sweep_value(&sp.ax[0], i1); /* radii ascend */
        if (isnan(best))
            continue;
        nexpect++;
        for (k = 0; k < nb && fabs(by[k] - period) > 1e-9; k++)
            ;
        assert_true(k < nb);
        assert_close(bx[k], best, 1e-9);
        b = text; /* at least one period has an ok cell */
    }
    assert_non_null(b);
    assert_int_equal(nb, nexpect); /* no line where nothing is within limits */
    free(text);
    sweep_result_free(&r);
    unload(&l);
}

/* Values the key does not accept are marked invalid, not fatal. */
static void test_invalid_cells(void **state)
{
    loaded l = load_preset(FIXED);
    sweep_spec sp = spec2(&l, "trajectory.radius=-0.1:0.1:3", NULL, 2);
    sweep_result r;
    eva_diag d;
    (void)state;
    assert_int_equal(sweep_run(&sp, &r, &d), 0);
    assert_int_equal(r.cell[0].status, SWEEP_INVALID);
    assert_non_null(strstr(r.cell[0].reason, "trajectory.radius"));
    assert_true(isnan(r.cell[0].worst));
    assert_int_equal(r.cell[0].limiting_joint, -1);
    assert_int_not_equal(r.cell[1].status, SWEEP_INVALID);
    assert_int_not_equal(r.cell[2].status, SWEEP_INVALID);
    check_cell_by_hand(&l, &sp, &r, 1);
    sweep_result_free(&r);
    unload(&l);
}

/* A joint key varies like any other: the held wrist angle of the fixed
 * preset's start posture, each cell against its own run. */
static void test_joint_key_cells(void **state)
{
    loaded l = load_preset(FIXED);
    sweep_spec sp = spec2(&l, "joint.wrist.start=-10:10:3", NULL, 3);
    sweep_result r;
    eva_diag d;
    long k;
    (void)state;
    assert_int_equal(sweep_run(&sp, &r, &d), 0);
    for (k = 0; k < r.count; k++)
        check_cell_by_hand(&l, &sp, &r, k);
    sweep_result_free(&r);
    unload(&l);
}

/* The number of jobs never changes the bytes. */
static void test_jobs_identical_csv(void **state)
{
    loaded l = load_preset(FIXED);
    sweep_spec sp1 = spec2(&l, "trajectory.radius=0.05:0.3:5", "trajectory.period=5:20:4", 1);
    sweep_spec sp2 = sp1, sp7 = sp1;
    sweep_result r1, r2, r7;
    eva_diag d;
    char *c1, *c2, *c7;
    (void)state;
    sp2.jobs = 2;
    sp7.jobs = 7;
    assert_int_equal(sweep_run(&sp1, &r1, &d), 0);
    assert_int_equal(sweep_run(&sp2, &r2, &d), 0);
    assert_int_equal(sweep_run(&sp7, &r7, &d), 0);
    c1 = csv_text(&sp1, &r1, 1);
    c2 = csv_text(&sp2, &r2, 1);
    c7 = csv_text(&sp7, &r7, 1);
    assert_string_equal(c1, c2);
    assert_string_equal(c1, c7);
    free(c1);
    free(c2);
    free(c7);
    sweep_result_free(&r1);
    sweep_result_free(&r2);
    sweep_result_free(&r7);
    unload(&l);
}

/* Shards, header only in the first, concatenate to the whole sweep. */
static void test_shards_concatenate(void **state)
{
    loaded l = load_preset(FIXED);
    sweep_spec whole = spec2(&l, "trajectory.radius=0.05:0.3:4", "trajectory.period=5:20:3", 2);
    sweep_result r;
    eva_diag d;
    char *all, *joined;
    int i, n = 5;
    FILE *f;
    (void)state;
    assert_int_equal(sweep_run(&whole, &r, &d), 0);
    all = csv_text(&whole, &r, 1);
    sweep_result_free(&r);
    f = tmpfile();
    assert_non_null(f);
    for (i = 1; i <= n; i++) {
        sweep_spec sp = whole;
        sweep_shard(sweep_total(sp.ax, sp.nax), i, n, &sp.first, &sp.count);
        assert_int_equal(sweep_run(&sp, &r, &d), 0);
        sweep_csv(&sp, &r, i == 1, f);
        sweep_result_free(&r);
    }
    joined = tu_slurp_stream(f);
    assert_string_equal(all, joined);
    /* one header line, then index order 0..11 */
    {
        const char *p = all;
        long want = 0;
        p = strchr(p, '\n') + 1;
        while (*p) {
            assert_int_equal(strtol(p, NULL, 10), want++);
            p = strchr(p, '\n') + 1;
        }
        assert_int_equal(want, 12);
    }
    free(all);
    free(joined);
    unload(&l);
}

/* The CSV's header names the keys and every joint's two ratios. */
static void test_csv_header(void **state)
{
    loaded l = load_preset(FIXED);
    sweep_spec sp = spec2(&l, "trajectory.radius=0.1:0.1:1", "trajectory.period=10:10:1", 1);
    sweep_result r;
    eva_diag d;
    char *c;
    const char *want =
        "index,trajectory.radius,trajectory.period,status,limiting_joint,limiting_quantity,"
        "worst_ratio,ankle_angle_ratio,ankle_torque_ratio,knee_angle_ratio,knee_torque_ratio,"
        "hip_angle_ratio,hip_torque_ratio,shoulder_angle_ratio,shoulder_torque_ratio,"
        "elbow_angle_ratio,elbow_torque_ratio,wrist_angle_ratio,wrist_torque_ratio\n";
    (void)state;
    assert_int_equal(sweep_run(&sp, &r, &d), 0);
    c = csv_text(&sp, &r, 1);
    assert_memory_equal(c, want, strlen(want));
    /* the fixed ankle uses none of its room from its start (ratio 0), and
     * legs have no strength data: their torque ratios are empty */
    assert_non_null(strstr(c + strlen(want), ",0,,0,,0,,"));
    free(c);
    sweep_result_free(&r);
    unload(&l);
}

/* ---- the boundary by bisection ---------------------------------------- */

/* Row i2 of a full grid is monotone: ok up to some column, not above it
 * (columns in increasing value). */
static int row_monotone(const sweep_spec *sp, const sweep_result *r, int i2)
{
    int i1, seen_bad = 0;
    for (i1 = 0; i1 < sp->ax[0].n; i1++) {
        int c = sp->ax[0].to >= sp->ax[0].from ? i1 : sp->ax[0].n - 1 - i1;
        int ok = sweep_grid_cell(sp, r, c, i2)->status == SWEEP_OK;
        if (ok && seen_bad)
            return 0;
        seen_bad |= !ok;
    }
    return 1;
}

/* Bisection against the full grid of the same axes: where every row is
 * monotone, the same boundary cell in each row, each cell it ran equal to
 * the grid's, and at most 2 + ceil(log2(n - 1)) cells a row. */
static void check_bisect(const char *a0, const char *a1, int n, int ny)
{
    loaded l = load_preset(FIXED);
    sweep_spec sp = spec2(&l, a0, a1, 2), bs;
    sweep_result full, bis;
    eva_diag d;
    long k;
    int i2, steps = 0, nok = 0, nnone = 0;
    assert_int_equal(sweep_run(&sp, &full, &d), 0);
    bs = sp;
    bs.bisect = 1;
    assert_int_equal(sweep_run(&bs, &bis, &d), 0);
    assert_non_null(bis.index);
    while ((1 << steps) < n - 1)
        steps++;
    assert_true(bis.count <= (long)ny * (2 + steps));
    assert_true(bis.count < full.count);
    for (k = 1; k < bis.count; k++)
        assert_true(bis.index[k] > bis.index[k - 1]); /* ascending, no repeats */
    for (k = 0; k < bis.count; k++) {
        const sweep_cell *c = &full.cell[bis.index[k]];
        assert_int_equal(bis.cell[k].status, c->status);
        assert_int_equal(bis.cell[k].limiting_joint, c->limiting_joint);
        assert_true(bis.cell[k].worst == c->worst || (isnan(c->worst) && isnan(bis.cell[k].worst)));
    }
    for (i2 = 0; i2 < ny; i2++) {
        int fb = sweep_row_best(&sp, &full, i2);
        assert_true(row_monotone(&sp, &full, i2)); /* the grid is one where bisection holds */
        assert_int_equal(sweep_row_best(&bs, &bis, i2), fb);
        nok += fb >= 0;
        nnone += fb < 0;
    }
    assert_true(nok > 0); /* the grid has boundaries to find */
    (void)nnone;
    sweep_result_free(&full);
    sweep_result_free(&bis);
    unload(&l);
}

static void test_bisect_matches_full_grid(void **state)
{
    (void)state;
    check_bisect("trajectory.radius=0.02:0.2:19", "trajectory.period=5:20:4", 19, 4);
    /* decreasing values along the axis: "largest" is by value */
    check_bisect("trajectory.radius=0.2:0.02:19", "trajectory.period=5:20:4", 19, 4);
    /* one key */
    check_bisect("trajectory.radius=0.02:0.2:37", NULL, 37, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_band_ratio_closed_forms),
        cmocka_unit_test(test_band_ratio_matches_exceeded),
        cmocka_unit_test(test_parse_axis),
        cmocka_unit_test(test_axis_extremes),
        cmocka_unit_test(test_shards_tile),
        cmocka_unit_test(test_cells_equal_single_runs_fixed),
        cmocka_unit_test(test_cells_equal_single_runs_compliant),
        cmocka_unit_test(test_invalid_cells),
        cmocka_unit_test(test_poll_stops),
        cmocka_unit_test(test_gnuplot_boundary),
        cmocka_unit_test(test_joint_key_cells),
        cmocka_unit_test(test_jobs_identical_csv),
        cmocka_unit_test(test_shards_concatenate),
        cmocka_unit_test(test_csv_header),
        cmocka_unit_test(test_bisect_matches_full_grid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* sweep.c — parameter sweeps: `evadyn sweep SCENARIO --vary KEY=FROM:TO:N`.
 *
 * Stages: parse the command line; load the scenario (with --set) and its
 * model once; run the slice of the grid on a pool of worker threads, each
 * with its own scenario copy and eva_result (allocated once per worker and
 * reused for all its cells); then write the CSV (in index order, so the
 * number of jobs never changes the bytes) and the terminal map.
 *
 * Workers take the next cell index from an atomic counter and write only
 * their own cell's slot of the result arrays, so the only shared writes are
 * the two counters. The model is shared read-only, except when a varied key
 * is model.file: then every cell re-reads its model (eva_reload_model).
 */
#include "sweep.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cliopt.h"
#include "gnuplot.h"
#include "evadyn.h"
#include "fileio.h"
#include "load.h"
#include "sim.h"
#include "summary.h"

/* ------------------------------------------------------------------ */
/* Axes and ratios                                                     */

const char *sweep_status_name(sweep_status s)
{
    switch (s) {
    case SWEEP_OK: return "ok";
    case SWEEP_EXCEEDED: return "exceeded";
    case SWEEP_FAILED: return "failed";
    case SWEEP_INVALID: return "invalid";
    }
    return "?";
}

char sweep_status_char(sweep_status s)
{
    static const char ch[] = {'.', 'X', 'F', '?'};
    return (unsigned)s < sizeof ch ? ch[s] : '?';
}

/* A finite number filling exactly s[0..len). */
static int parse_num(const char *s, size_t len, double *out)
{
    char buf[64], *end;
    if (len == 0 || len >= sizeof buf)
        return -1;
    memcpy(buf, s, len);
    buf[len] = '\0';
    errno = 0;
    *out = strtod(buf, &end);
    if (*end != '\0' || errno == ERANGE || !isfinite(*out))
        return -1;
    return 0;
}

int sweep_parse_axis(const char *spec, sweep_axis *ax, eva_diag *d)
{
    const char *eq = strchr(spec, '='), *c1, *c2, *nstr;
    char *end;
    long n;
    size_t klen;
    memset(ax, 0, sizeof *ax);
    if (!eq || eq == spec)
        return eva_diag_set(d, NULL, 0, 0, "expected KEY=FROM:TO:N, e.g. "
                                           "trajectory.radius=0.05:0.3:6");
    klen = (size_t)(eq - spec);
    if (klen >= sizeof ax->key)
        return eva_diag_set(d, NULL, 0, 0, "the key is longer than %d characters",
                            (int)sizeof ax->key - 1);
    memcpy(ax->key, spec, klen);
    ax->key[klen] = '\0';
    c1 = strchr(eq + 1, ':');
    c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || !c2 || strchr(c2 + 1, ':'))
        return eva_diag_set(d, NULL, 0, 0,
                            "expected three fields FROM:TO:N after '=', separated by ':'");
    if (parse_num(eq + 1, (size_t)(c1 - eq - 1), &ax->from))
        return eva_diag_set(d, NULL, 0, 0, "FROM '%.*s' is not a finite number",
                            (int)(c1 - eq - 1 < 40 ? c1 - eq - 1 : 40), eq + 1);
    if (parse_num(c1 + 1, (size_t)(c2 - c1 - 1), &ax->to))
        return eva_diag_set(d, NULL, 0, 0, "TO '%.*s' is not a finite number",
                            (int)(c2 - c1 - 1 < 40 ? c2 - c1 - 1 : 40), c1 + 1);
    nstr = c2 + 1;
    errno = 0;
    n = strtol(nstr, &end, 10);
    if (!*nstr || *end != '\0' || errno == ERANGE || n < 1 || n > SWEEP_MAX_N)
        return eva_diag_set(d, NULL, 0, 0, "N '%.40s' must be a whole number from 1 to %d",
                            nstr, SWEEP_MAX_N);
    ax->n = (int)n;
    return 0;
}

long sweep_total(const sweep_axis *ax, int nax)
{
    long t = 1;
    int a;
    for (a = 0; a < nax; a++)
        t *= ax[a].n;
    return t;
}

double sweep_value(const sweep_axis *ax, int i)
{
    if (ax->n <= 1 || i <= 0)
        return ax->from;
    if (i >= ax->n - 1)
        return ax->to;
    return ax->from + (ax->to - ax->from) * (double)i / (double)(ax->n - 1);
}

void sweep_value_text(const sweep_axis *ax, int i, char *buf, size_t n)
{
    snprintf(buf, n, "%.12g", sweep_value(ax, i));
}

/* See sweep.h for the definition and why it is 1 exactly at a limit. */
double sweep_band_ratio(const double lim[2], double vmin, double vmax)
{
    double lo = lim[0] < lim[1] ? lim[0] : lim[1];
    double hi = lim[0] < lim[1] ? lim[1] : lim[0];
    double mid, half, a, b;
    if (isnan(vmin) || isnan(vmax))
        return NAN;
    if (lo < 0.0 && hi > 0.0) {
        a = vmax / hi;
        b = vmin / lo;
        return a > b ? a : b;
    }
    mid = 0.5 * (lo + hi);
    half = 0.5 * (hi - lo);
    a = vmax - mid;
    b = mid - vmin;
    if (b > a)
        a = b;
    if (half <= 0.0)
        return a <= 0.0 ? 1.0 : HUGE_VAL;
    return a / half;
}

void sweep_shard(long total, int i, int n, long *first, long *count)
{
    long lo = (long)((long long)(i - 1) * total / n);
    long hi = (long)((long long)i * total / n);
    *first = lo;
    *count = hi - lo;
}

/* ------------------------------------------------------------------ */
/* Running the cells                                                   */

typedef struct {
    const sweep_spec *sp;
    sweep_result *out;
    int reload;                 /* 1: a varied key is model.file (re-read per cell) */
    int resolve;                /* 1: a varied key moves joints (resolve per cell) */
    atomic_long next;           /* next cell (offset in the slice) to take */
    atomic_long done;           /* cells finished */
    atomic_int stop;            /* 1: take no further cell (sp->poll said stop) */
    pthread_mutex_t mu;         /* guards finished and the condition */
    pthread_cond_t cv;          /* signalled when a worker finishes */
    int finished;               /* workers that have returned */
} sweep_shared;

typedef struct {
    sweep_shared *sh;
    eva_scenario *scn;          /* this worker's scenario copy */
    eva_model *model;           /* own model (reload only), else NULL */
    eva_summary *sum;           /* summary scratch */
    eva_result res;             /* reused across the worker's cells */
    sim_data *sd;               /* run data (workspace, CVODE memory), reused likewise */
} sweep_worker;

static void cell_invalid(sweep_cell *c, const eva_diag *d)
{
    c->status = SWEEP_INVALID;
    eva_diag_format(d, c->reason, sizeof c->reason);
}

/* Column j of the base scenario in the cell's scenario (same index unless
 * the cell's joints moved). */
static int cell_joint(const eva_scenario *cs, const sweep_result *r, int j)
{
    if (j < cs->njoint && strcmp(cs->joint[j].name, r->jname[j]) == 0)
        return j;
    return scn_find_joint(cs, r->jname[j]);
}

static void eval_cell(sweep_worker *w, long index, sweep_cell *c, double *ratio)
{
    const sweep_spec *sp = w->sh->sp;
    const sweep_result *r = w->sh->out;
    const eva_model *m = sp->model;
    eva_scenario *s = w->scn;
    eva_diag d;
    long rest = index;
    int a, j, rc;

    memset(c, 0, sizeof *c);
    c->status = SWEEP_INVALID;
    c->limiting_joint = -1;
    c->worst = NAN;
    for (j = 0; j < 2 * r->nj; j++)
        ratio[j] = NAN;
    eva_diag_clear(&d);

    /* Stage 1: this cell's scenario. */
    *s = *sp->base;
    for (a = 0; a < sp->nax; a++) {
        char val[64];
        sweep_value_text(&sp->ax[a], (int)(rest % sp->ax[a].n), val, sizeof val);
        rest /= sp->ax[a].n;
        if (scn_set(s, sp->ax[a].key, val, &d) != 0) {
            cell_invalid(c, &d);
            return;
        }
    }
    if (w->sh->reload) {
        if (eva_reload_model(s, w->model, &d) != 0) {
            cell_invalid(c, &d);
            return;
        }
        m = w->model;
    } else if (w->sh->resolve && scn_resolve(s, m, &d) != 0) {
        cell_invalid(c, &d);
        return;
    }

    /* Stage 2: the run. */
    rc = sim_run_data(w->sd, m, s, &w->res, &d, NULL, NULL);
    if (rc < 0) {
        cell_invalid(c, &d);
        return;
    }
    sum_compute(s, &w->res, w->sum);
    if (w->res.failed) {
        int fj = w->res.fail_joint;
        c->status = SWEEP_FAILED;
        c->fail_t = w->res.fail_t;
        snprintf(c->reason, sizeof c->reason, "%s%s%s%s", w->res.fail_reason,
                 fj >= 0 && fj < s->njoint ? " (joint " : "",
                 fj >= 0 && fj < s->njoint ? s->joint[fj].name : "",
                 fj >= 0 && fj < s->njoint ? ")" : "");
    } else {
        c->status = w->sum->exceeded ? SWEEP_EXCEEDED : SWEEP_OK;
    }

    /* Stage 3: ratios of every joint, and the worst. */
    for (j = 0; j < r->nj; j++) {
        int k = cell_joint(s, r, j), q;
        const eva_joint_cfg *jc;
        const eva_joint_summary *js;
        if (k < 0 || w->sum->samples <= 0)
            continue;
        jc = &s->joint[k];
        js = &w->sum->joint[k];
        if (jc->has_angle_limits)
            ratio[2 * j] = sweep_band_ratio(jc->angle_limits, js->angle.min, js->angle.max);
        if (jc->has_torque_limits)
            ratio[2 * j + 1] =
                sweep_band_ratio(jc->torque_limits, js->torque.min, js->torque.max);
        for (q = 0; q < 2; q++) {
            double v = ratio[2 * j + q];
            if (!isnan(v) && (isnan(c->worst) || v > c->worst)) {
                c->worst = v;
                c->limiting_joint = j;
                c->limiting_qty = q;
            }
        }
    }
}

static void *worker_main(void *arg)
{
    sweep_worker *w = arg;
    sweep_shared *sh = w->sh;
    sweep_result *r = sh->out;
    for (;;) {
        long k;
        if (atomic_load(&sh->stop))
            break;
        k = atomic_fetch_add(&sh->next, 1);
        if (k >= r->count)
            break;
        eval_cell(w, r->first + k, &r->cell[k], &r->ratio[(size_t)k * 2 * (size_t)r->nj]);
        atomic_fetch_add(&sh->done, 1);
    }
    pthread_mutex_lock(&sh->mu);
    sh->finished++;
    pthread_cond_signal(&sh->cv);
    pthread_mutex_unlock(&sh->mu);
    return NULL;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void show_progress(long done, long count, double elapsed)
{
    char line[120];
    int w;
    if (done > 0 && done < count)
        w = snprintf(line, sizeof line, "sweep: %ld/%ld cells (%.0f%%), %.1f s, about %.1f s left",
                     done, count, 100.0 * (double)done / (double)count, elapsed,
                     elapsed * (double)(count - done) / (double)done);
    else
        w = snprintf(line, sizeof line, "sweep: %ld/%ld cells, %.1f s", done, count, elapsed);
    fprintf(stderr, "\r%-*s", w < 72 ? 72 : w, line);
    fflush(stderr);
}

static void free_workers(sweep_worker *wk, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        free(wk[i].scn);
        free(wk[i].model);
        free(wk[i].sum);
        sim_result_free(&wk[i].res);
        sim_data_free(wk[i].sd);
    }
    free(wk);
}

void sweep_result_free(sweep_result *r)
{
    free(r->cell);
    free(r->ratio);
    free(r->jname);
    memset(r, 0, sizeof *r);
}

int sweep_run(const sweep_spec *sp, sweep_result *out, eva_diag *d)
{
    sweep_shared sh;
    sweep_worker *wk = NULL;
    pthread_t *tid = NULL;
    int jobs = sp->jobs < 1 ? 1 : sp->jobs, started = 0, i, a, rc = 0;
    long c;
    double t0 = now_s();

    memset(out, 0, sizeof *out);
    out->first = sp->first;
    out->count = sp->count < 0 ? 0 : sp->count;
    out->nj = sp->base->njoint;
    out->cell = calloc((size_t)(out->count > 0 ? out->count : 1), sizeof *out->cell);
    out->ratio = calloc((size_t)(out->count > 0 ? out->count : 1) * 2 * (size_t)(out->nj + 1),
                        sizeof *out->ratio);
    out->jname = calloc((size_t)out->nj + 1, sizeof *out->jname);
    if (!out->cell || !out->ratio || !out->jname) {
        sweep_result_free(out);
        return eva_diag_set(d, NULL, 0, 0, "out of memory for %ld sweep cells", sp->count);
    }
    for (i = 0; i < out->nj; i++)
        snprintf(out->jname[i], sizeof out->jname[i], "%s", sp->base->joint[i].name);
    if (out->count == 0)
        return 0;
    if (jobs > out->count)
        jobs = (int)out->count;

    memset(&sh, 0, sizeof sh);
    sh.sp = sp;
    sh.out = out;
    for (a = 0; a < sp->nax; a++) {
        const char *k = sp->ax[a].key;
        size_t kl = strlen(k);
        if (strcmp(k, "model.file") == 0)
            sh.reload = 1;
        else if (strcmp(k, "model.endpoint") == 0 ||
                 (strncmp(k, "joint.", 6) == 0 && kl > 5 && strcmp(k + kl - 5, ".body") == 0))
            sh.resolve = 1;
    }
    atomic_init(&sh.next, 0);
    atomic_init(&sh.done, 0);
    atomic_init(&sh.stop, 0);
    pthread_mutex_init(&sh.mu, NULL);
    pthread_cond_init(&sh.cv, NULL);

    /* One allocation per worker, before any cell runs. */
    wk = calloc((size_t)jobs, sizeof *wk);
    tid = calloc((size_t)jobs, sizeof *tid);
    if (!wk || !tid) {
        rc = eva_diag_set(d, NULL, 0, 0, "out of memory for %d sweep workers", jobs);
        goto out;
    }
    for (i = 0; i < jobs; i++) {
        wk[i].sh = &sh;
        sim_result_init(&wk[i].res);
        wk[i].scn = malloc(sizeof *wk[i].scn);
        wk[i].sum = malloc(sizeof *wk[i].sum);
        wk[i].sd = sim_data_new();
        if (sh.reload)
            wk[i].model = malloc(sizeof *wk[i].model);
        if (!wk[i].scn || !wk[i].sum || !wk[i].sd || (sh.reload && !wk[i].model)) {
            rc = eva_diag_set(d, NULL, 0, 0, "out of memory for %d sweep workers", jobs);
            goto out;
        }
    }
    for (i = 0; i < jobs; i++) {
        int e = pthread_create(&tid[i], NULL, worker_main, &wk[i]);
        if (e != 0) {
            if (started == 0) {
                rc = eva_diag_set(d, NULL, 0, 0, "cannot start a sweep thread: %s", strerror(e));
                goto out;
            }
            break; /* fewer workers than asked; the ones running take every cell */
        }
        started++;
    }

    /* Wait for the workers, showing progress at most 10 times a second. */
    pthread_mutex_lock(&sh.mu);
    while (sh.finished < started) {
        if (sp->progress || sp->poll) {
            struct timespec ts;
            long nsec;
            clock_gettime(CLOCK_REALTIME, &ts);
            nsec = ts.tv_nsec + 100000000L;
            ts.tv_sec += nsec / 1000000000L;
            ts.tv_nsec = nsec % 1000000000L;
            pthread_cond_timedwait(&sh.cv, &sh.mu, &ts);
            if (sh.finished < started) {
                long done = atomic_load(&sh.done);
                pthread_mutex_unlock(&sh.mu);
                if (sp->progress)
                    show_progress(done, out->count, now_s() - t0);
                if (sp->poll && sp->poll(sp->poll_user, done, out->count))
                    atomic_store(&sh.stop, 1);
                pthread_mutex_lock(&sh.mu);
            }
        } else {
            pthread_cond_wait(&sh.cv, &sh.mu);
        }
    }
    pthread_mutex_unlock(&sh.mu);
    for (i = 0; i < started; i++)
        pthread_join(tid[i], NULL);
    if (sp->progress)
        fprintf(stderr, "\r%72s\r", "");
    /* Stopped: the cells never taken are results too, marked as such. */
    for (c = atomic_load(&sh.next); c < out->count; c++) {
        sweep_cell *cell = &out->cell[c];
        memset(cell, 0, sizeof *cell);
        cell->status = SWEEP_INVALID;
        cell->limiting_joint = -1;
        cell->worst = NAN;
        snprintf(cell->reason, sizeof cell->reason, "not run (the sweep was stopped)");
        for (a = 0; a < 2 * out->nj; a++)
            out->ratio[(size_t)c * 2 * (size_t)out->nj + (size_t)a] = NAN;
    }

out:
    if (wk)
        free_workers(wk, jobs);
    free(tid);
    pthread_mutex_destroy(&sh.mu);
    pthread_cond_destroy(&sh.cv);
    out->seconds = now_s() - t0;
    if (rc != 0)
        sweep_result_free(out);
    return rc;
}

/* ------------------------------------------------------------------ */
/* Outputs                                                             */

/* A ratio for the CSV: empty when there is none. */
static void put_ratio(FILE *out, double v)
{
    if (isnan(v))
        return;
    if (isinf(v))
        fputs(v > 0 ? "inf" : "-inf", out);
    else
        fprintf(out, "%.6g", v);
}

static const char *const qty_name[2] = {"angle", "torque"};

void sweep_csv(const sweep_spec *sp, const sweep_result *r, int header, FILE *out)
{
    long k;
    int a, j;
    if (header) {
        fputs("index", out);
        for (a = 0; a < sp->nax; a++)
            fprintf(out, ",%s", sp->ax[a].key);
        fputs(",status,limiting_joint,limiting_quantity,worst_ratio", out);
        for (j = 0; j < r->nj; j++)
            fprintf(out, ",%s_angle_ratio,%s_torque_ratio", r->jname[j], r->jname[j]);
        fputc('\n', out);
    }
    for (k = 0; k < r->count; k++) {
        const sweep_cell *c = &r->cell[k];
        const double *ratio = &r->ratio[(size_t)k * 2 * (size_t)r->nj];
        long index = r->first + k, rest = index;
        fprintf(out, "%ld", index);
        for (a = 0; a < sp->nax; a++) {
            char val[64];
            sweep_value_text(&sp->ax[a], (int)(rest % sp->ax[a].n), val, sizeof val);
            rest /= sp->ax[a].n;
            fprintf(out, ",%s", val);
        }
        fprintf(out, ",%s,%s,%s,", sweep_status_name(c->status),
                c->limiting_joint >= 0 ? r->jname[c->limiting_joint] : "",
                c->limiting_joint >= 0 ? qty_name[c->limiting_qty] : "");
        put_ratio(out, c->worst);
        for (j = 0; j < 2 * r->nj; j++) {
            fputc(',', out);
            put_ratio(out, ratio[j]);
        }
        fputc('\n', out);
    }
}

const sweep_cell *sweep_grid_cell(const sweep_spec *sp, const sweep_result *r, int i1, int i2)
{
    long index = (long)i2 * sp->ax[0].n + i1;
    if (index < r->first || index >= r->first + r->count)
        return NULL;
    return &r->cell[index - r->first];
}

int sweep_row_best(const sweep_spec *sp, const sweep_result *r, int i2)
{
    const sweep_axis *x = &sp->ax[0];
    int i1, ib = -1;
    for (i1 = 0; i1 < x->n; i1++) {
        const sweep_cell *c = sweep_grid_cell(sp, r, i1, i2);
        if (c && c->status == SWEEP_OK && (ib < 0 || sweep_value(x, i1) > sweep_value(x, ib)))
            ib = i1;
    }
    return ib;
}

void sweep_cell_text(const sweep_result *r, const sweep_cell *c, char *buf, size_t n)
{
    if (c->status == SWEEP_INVALID)
        snprintf(buf, n, "invalid: %s", c->reason);
    else if (c->status == SWEEP_FAILED)
        snprintf(buf, n, "failed at t = %.4g s: %s", c->fail_t, c->reason);
    else if (c->limiting_joint < 0)
        snprintf(buf, n, "%s, no limits to compare", sweep_status_name(c->status));
    else
        snprintf(buf, n, "%s %s reaches %.3gx its limit", r->jname[c->limiting_joint],
                 qty_name[c->limiting_qty], c->worst);
}

/* A number for a datablock: NaN where there is none. */
static void gp_num(FILE *out, double v)
{
    if (isnan(v))
        fputs("NaN", out);
    else
        fprintf(out, "%.9g", v);
}

void sweep_gnuplot(const sweep_spec *sp, const sweep_result *r, const char *name,
                   const char *target, FILE *out)
{
    static const char *const suffix[1] = {""};
    const sweep_axis *x = &sp->ax[0], *y = sp->nax > 1 ? &sp->ax[1] : NULL;
    const char *what[1];
    char fig[600], title[610];
    int ny = y ? y->n : 1, i1, i2;
    long k, nfail = 0, ninvalid = 0;
    double top = 0.0;
    double dx = x->n > 1 ? fabs(sweep_value(x, 1) - sweep_value(x, 0)) : 1.0;
    double dy = y && y->n > 1 ? fabs(sweep_value(y, 1) - sweep_value(y, 0)) : 1.0;

    /* Header and data: every cell of the slice, and the boundary. */
    what[0] = y ? "the worst peak-to-limit ratio over both keys, and the boundary"
                : "the worst peak-to-limit ratio against the key";
    if (y)
        snprintf(fig, sizeof fig, "sweep of scenario \"%s\" over %s and %s", name, x->key,
                 y->key);
    else
        snprintf(fig, sizeof fig, "sweep of scenario \"%s\" over %s", name, x->key);
    snprintf(title, sizeof title, "a %s", fig);
    gp_preamble(out, target, title, "every cell", suffix, what, 1, 1200, y ? 900 : 700);
    fprintf(out, "# every cell: %s%s, the worst ratio of a peak to its limit (1 at a limit),\n"
                 "# the status (0 ok, 1 exceeded, 2 failed, 3 invalid)\n$cells << EOD\n",
            x->key, y ? " and the second key" : "");
    for (i2 = 0; i2 < ny; i2++) {
        for (i1 = 0; i1 < x->n; i1++) {
            const sweep_cell *c = sweep_grid_cell(sp, r, i1, i2);
            if (!c)
                continue;
            char v1[64], v2[64];
            sweep_value_text(x, i1, v1, sizeof v1); /* as in the CSV and the map */
            if (y)
                sweep_value_text(y, i2, v2, sizeof v2);
            fprintf(out, "%s %s ", v1, y ? v2 : "0");
            gp_num(out, c->status == SWEEP_INVALID ? NAN : c->worst);
            fprintf(out, " %d\n", (int)c->status);
        }
        if (y)
            fputc('\n', out); /* a blank line between rows: a grid for gnuplot */
    }
    fprintf(out, "EOD\n\n# the largest %s within limits at each value of the other key\n"
                 "$boundary << EOD\n", x->key);
    for (i2 = 0; y && i2 < ny; i2++) {
        int b = sweep_row_best(sp, r, i2);
        if (b < 0)
            continue;
        char v1[64], v2[64];
        sweep_value_text(x, b, v1, sizeof v1);
        sweep_value_text(y, i2, v2, sizeof v2);
        fprintf(out, "%s %s\n", v1, v2);
    }
    fprintf(out, "EOD\n\n");

    /* What there is to mark, and (one key) the height that shows the
     * completed cells: failed ones can reach any ratio before they stop. */
    for (k = 0; k < r->count; k++) {
        const sweep_cell *c = &r->cell[k];
        nfail += c->status == SWEEP_FAILED;
        ninvalid += c->status == SWEEP_INVALID;
        if ((c->status == SWEEP_OK || c->status == SWEEP_EXCEEDED) && c->worst > top)
            top = c->worst;
    }
    top = top * 1.15 > 1.5 ? top * 1.15 : 1.5;

    /* The figure. */
    gp_destinations(out);
    fprintf(out, "do for [dest in dests] {\n");
    gp_terminal(out, "", 0);
    fprintf(out, "    set title ");
    gp_str(out, fig);
    fprintf(out, " noenhanced\n    set xlabel ");
    gp_str(out, x->key);
    fprintf(out, " noenhanced\n    set grid front\n    set key below horizontal\n"
                 "    set xrange [%.9g:%.9g]\n",
            fmin(sweep_value(x, 0), sweep_value(x, x->n - 1)) - (y ? dx / 2 : 0.0),
            fmax(sweep_value(x, 0), sweep_value(x, x->n - 1)) + (y ? dx / 2 : 0.0));
    if (y) {
        fprintf(out, "    set ylabel ");
        gp_str(out, y->key);
        fprintf(out,
                " noenhanced\n"
                "    set cblabel \"worst peak / limit (past 1: a limit exceeded)\"\n"
                "    set cbrange [0:2]\n"
                "    set palette defined (0 \"#1a9850\", 0.6 \"#a6d96a\", 0.999 \"#fee08b\", "
                "1 \"#f46d43\", 2 \"#a50026\")\n"
                "    set yrange [%.9g:%.9g]\n",
                fmin(sweep_value(y, 0), sweep_value(y, y->n - 1)) - dy / 2,
                fmax(sweep_value(y, 0), sweep_value(y, y->n - 1)) + dy / 2);
        fprintf(out, "    plot $cells using 1:2:($3 > 2 ? 2 : $3) with image notitle");
        if (nfail)
            fprintf(out, ", \\\n         $cells using 1:($4 == 2 ? $2 : NaN) with points pt 2 "
                         "ps 1.2 lc rgb \"black\" title \"failed (run stopped early)\"");
        if (ninvalid)
            fprintf(out, ", \\\n         $cells using 1:($4 == 3 ? $2 : NaN) with points pt 6 "
                         "ps 1.2 lc rgb \"#606060\" title \"invalid or not run\"");
        fprintf(out, ", \\\n         $boundary using 1:2 with linespoints lw 2 pt 7 ps 0.8 "
                     "lc rgb \"#08306b\" title ");
        snprintf(title, sizeof title, "largest %s within limits", x->key);
        gp_str(out, title);
        fputc('\n', out);
    } else {
        fprintf(out,
                "    set ylabel \"worst peak / limit\"\n"
                "    set yrange [0:%.3g]\n"
                "    plot $cells using 1:($4 < 2 ? $3 : NaN) with linespoints lw 2 pt 7 "
                "lc rgb \"#1f5fa8\" title \"worst ratio (runs to the end)\", \\\n"
                "         1 with lines dt 2 lw 1.5 lc rgb \"#c8461e\" title \"at a limit\"",
                top);
        if (nfail)
            fprintf(out, ", \\\n         $cells using 1:($4 == 2 ? ($3 > %.3g ? %.3g : $3) : NaN) "
                         "with points pt 2 ps 1.5 lc rgb \"black\" "
                         "title \"failed (run stopped early; clipped at the top)\"",
                    top, top);
        fputc('\n', out);
    }
    fprintf(out, "    if (dest eq \"file\") { set output }\n}\n");
}

void sweep_report(const sweep_spec *sp, const sweep_result *r, FILE *out)
{
    const sweep_axis *x = &sp->ax[0], *y = sp->nax > 1 ? &sp->ax[1] : NULL;
    int ny = y ? y->n : 1, i1, i2, lw = 0, sep = x->n <= 60;
    long count[4] = {0, 0, 0, 0}, k;
    const sweep_cell *first_bad[4] = {NULL, NULL, NULL, NULL};
    long first_bad_ix[4] = {0, 0, 0, 0};
    char a[64], b[64];

    /* Header: what was swept. */
    sweep_value_text(x, 0, a, sizeof a);
    sweep_value_text(x, x->n - 1, b, sizeof b);
    fprintf(out, "%s: %ld run%s", sp->base->name[0] ? sp->base->name : "sweep", r->count,
            r->count == 1 ? "" : "s");
    if (r->count != sweep_total(sp->ax, sp->nax))
        fprintf(out, " (cells %ld..%ld of %ld)", r->first, r->first + r->count - 1,
                sweep_total(sp->ax, sp->nax));
    fprintf(out, ", %d job%s, %.2f s\n", sp->jobs, sp->jobs == 1 ? "" : "s", r->seconds);
    fprintf(out, "columns: %s, %d value%s from %s to %s\n", x->key, x->n, x->n == 1 ? "" : "s",
            a, b);
    if (y) {
        sweep_value_text(y, 0, a, sizeof a);
        sweep_value_text(y, y->n - 1, b, sizeof b);
        fprintf(out, "rows:    %s, %d value%s from %s to %s\n", y->key, y->n,
                y->n == 1 ? "" : "s", a, b);
        for (i2 = 0; i2 < ny; i2++) {
            sweep_value_text(y, i2, a, sizeof a);
            if ((int)strlen(a) > lw)
                lw = (int)strlen(a);
        }
    }
    fputc('\n', out);

    /* Column axis: first value at the first cell, last value ending at the
     * last cell when both fit, else "first .. last". */
    {
        int width = sep ? 2 * x->n - 1 : x->n;
        sweep_value_text(x, 0, a, sizeof a);
        sweep_value_text(x, x->n - 1, b, sizeof b);
        fprintf(out, "%*s%s", lw + (lw ? 2 : 0), "", a);
        if (x->n > 1) {
            int gap = width - (int)strlen(a) - (int)strlen(b);
            if (gap >= 1)
                fprintf(out, "%*s%s", gap, "", b);
            else
                fprintf(out, " .. %s", b);
        }
        fputc('\n', out);
    }
    /* The map. */
    for (i2 = 0; i2 < ny; i2++) {
        if (y) {
            sweep_value_text(y, i2, a, sizeof a);
            fprintf(out, "%*s  ", lw, a);
        }
        for (i1 = 0; i1 < x->n; i1++) {
            const sweep_cell *c = sweep_grid_cell(sp, r, i1, i2);
            if (sep && i1)
                fputc(' ', out);
            fputc(c ? sweep_status_char(c->status) : ' ', out);
        }
        fputc('\n', out);
    }
    fputs("\n. ok   X limit exceeded   F failed   ? invalid\n\n", out);

    /* Boundary: the largest key1 value within limits at each key2 value,
     * and what limits the next value beyond it. */
    if (y)
        fprintf(out, "largest %s within limits at each %s:\n", x->key, y->key);
    else
        fprintf(out, "largest %s within limits:", x->key);
    for (i2 = 0; i2 < ny; i2++) {
        const sweep_cell *best = NULL, *next = NULL;
        int ib = sweep_row_best(sp, r, i2), in = -1, any = 0;
        char why[400];
        if (ib >= 0)
            best = sweep_grid_cell(sp, r, ib, i2);
        for (i1 = 0; i1 < x->n; i1++)
            any |= sweep_grid_cell(sp, r, i1, i2) != NULL;
        for (i1 = 0; i1 < x->n; i1++) {
            const sweep_cell *c = sweep_grid_cell(sp, r, i1, i2);
            if (!c || c->status == SWEEP_OK || (best && sweep_value(x, i1) <= sweep_value(x, ib)))
                continue;
            if (!next || sweep_value(x, i1) < sweep_value(x, in)) {
                next = c;
                in = i1;
            }
        }
        if (!any)
            continue;
        if (y) {
            sweep_value_text(y, i2, a, sizeof a);
            fprintf(out, "  %*s  ", lw, a);
        } else {
            fputc(' ', out);
        }
        if (best)
            sweep_value_text(x, ib, a, sizeof a);
        else
            snprintf(a, sizeof a, "none");
        fputs(a, out);
        if (next) {
            int pad = y && strlen(a) < 14 ? 14 - (int)strlen(a) : 1;
            sweep_value_text(x, in, b, sizeof b);
            sweep_cell_text(r, next, why, sizeof why);
            fprintf(out, "%*s(at %s: %s)", pad, "", b, why);
        }
        fputc('\n', out);
    }

    /* Outcome counts, with the first failed and invalid cell's reason. */
    for (k = 0; k < r->count; k++) {
        sweep_status s = r->cell[k].status;
        count[s]++;
        if (!first_bad[s]) {
            first_bad[s] = &r->cell[k];
            first_bad_ix[s] = r->first + k;
        }
    }
    fprintf(out, "\n%ld ok, %ld exceeded, %ld failed, %ld invalid\n", count[SWEEP_OK],
            count[SWEEP_EXCEEDED], count[SWEEP_FAILED], count[SWEEP_INVALID]);
    for (k = SWEEP_FAILED; k <= SWEEP_INVALID; k++) {
        long rest;
        int ax;
        if (!first_bad[k])
            continue;
        fprintf(out, "first %s cell (index %ld,", sweep_status_name((sweep_status)k),
                first_bad_ix[k]);
        rest = first_bad_ix[k];
        for (ax = 0; ax < sp->nax; ax++) {
            sweep_value_text(&sp->ax[ax], (int)(rest % sp->ax[ax].n), a, sizeof a);
            rest /= sp->ax[ax].n;
            fprintf(out, " %s=%s", sp->ax[ax].key, a);
        }
        if (k == SWEEP_FAILED)
            fprintf(out, "): stopped at t = %.4g s: %s\n", first_bad[k]->fail_t,
                    first_bad[k]->reason);
        else
            fprintf(out, "): %s\n", first_bad[k]->reason);
    }
}

/* ------------------------------------------------------------------ */
/* The command                                                         */

/* A whole number in [lo, hi] filling s. */
static int parse_int(const char *s, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    *out = strtol(s, &end, 10);
    return (!*s || *end != '\0' || errno == ERANGE || *out < lo || *out > hi) ? -1 : 0;
}

/* The varied key must name something in the loaded scenario. */
static int check_key(const eva_scenario *base, const sweep_axis *ax, const char *spec)
{
    char val[EVA_PATH_MAX + 8];
    eva_scenario *t;
    eva_diag d;
    if (scn_get(base, ax->key, val, sizeof val) == 0)
        return 0;
    if (strncmp(ax->key, "joint.", 6) == 0 && strchr(ax->key + 6, '.')) {
        const char *nm = ax->key + 6;
        char names[600];
        size_t used = 0;
        int i;
        names[0] = '\0';
        for (i = 0; i < base->njoint && used + 40 < sizeof names; i++)
            used += (size_t)snprintf(names + used, sizeof names - used, "%s%s", i ? ", " : "",
                                     base->joint[i].name);
        fprintf(stderr, "evadyn: --vary %s: no joint '%.*s' in the scenario; joints: %s\n",
                spec, (int)(strchr(nm, '.') - nm), nm, names);
        return -1;
    }
    /* scn_set says what is wrong with the key. */
    t = malloc(sizeof *t);
    eva_diag_clear(&d);
    if (t) {
        *t = *base;
        if (scn_set(t, ax->key, "0", &d) == 0)
            eva_diag_set(&d, NULL, 0, 0, "unknown key '%s'", ax->key);
        free(t);
    } else {
        eva_diag_set(&d, NULL, 0, 0, "out of memory");
    }
    fprintf(stderr, "evadyn: --vary %s: %s\n", spec, d.msg);
    return -1;
}

int sweep_main(int argc, char **argv)
{
    const char *scn_path = NULL, *csv_path = NULL, *gp_path = NULL, *vary_spec[SWEEP_MAX_AXES];
    const char *sets[256];
    int nset = 0, i, rc = EVA_EXIT_OK, shard_i = 1, shard_n = 1;
    long jobs = 0, total;
    sweep_spec sp;
    sweep_result res;
    eva_scenario *base = NULL;
    eva_model *model = NULL;
    eva_atomic csv, gp;
    eva_diag d;

    memset(&sp, 0, sizeof sp);
    memset(&csv, 0, sizeof csv);
    memset(&gp, 0, sizeof gp);
    eva_diag_clear(&d);

    /* Stage 1: the command line. */
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        if (cli_is_opt(a, "--vary")) {
            if (!(v = cli_opt_value(argc, argv, &i, "--vary")))
                return cli_usage_error("%s needs KEY=FROM:TO:N", "--vary");
            if (sp.nax >= SWEEP_MAX_AXES)
                return cli_usage_error("--vary %s: a sweep varies one or two keys", v);
            if (sweep_parse_axis(v, &sp.ax[sp.nax], &d) != 0) {
                fprintf(stderr, "evadyn: --vary %s: %s\n", v, d.msg);
                return EVA_EXIT_INPUT;
            }
            if (sp.nax == 1 && strcmp(sp.ax[0].key, sp.ax[1].key) == 0) {
                fprintf(stderr, "evadyn: --vary %s: key '%s' is varied twice\n", v,
                        sp.ax[1].key);
                return EVA_EXIT_INPUT;
            }
            vary_spec[sp.nax++] = v;
        } else if (cli_is_opt(a, "--set")) {
            if (!(v = cli_opt_value(argc, argv, &i, "--set")))
                return cli_usage_error("%s needs KEY=VALUE", "--set");
            if (nset >= (int)(sizeof sets / sizeof sets[0]))
                return cli_usage_error("too many --set options (limit %s)", "256");
            sets[nset++] = v;
        } else if (cli_is_opt(a, "--jobs")) {
            if (!(v = cli_opt_value(argc, argv, &i, "--jobs")) ||
                parse_int(v, 1, SWEEP_MAX_JOBS, &jobs) != 0)
                return cli_usage_error("--jobs needs a whole number of workers from 1 to %s",
                                   "256");
        } else if (cli_is_opt(a, "--csv")) {
            if (!(v = cli_opt_value(argc, argv, &i, "--csv")) || !*v)
                return cli_usage_error("%s needs a file name (or - for standard output)", "--csv");
            csv_path = v;
        } else if (cli_is_opt(a, "--gnuplot")) {
            if (!(v = cli_opt_value(argc, argv, &i, "--gnuplot")) || !*v)
                return cli_usage_error("%s needs a file name (or - for standard output)",
                                       "--gnuplot");
            gp_path = v;
        } else if (cli_is_opt(a, "--shard")) {
            const char *slash;
            long si, sn;
            char part[32];
            if (!(v = cli_opt_value(argc, argv, &i, "--shard")))
                return cli_usage_error("%s needs I/N, e.g. 2/4", "--shard");
            slash = strchr(v, '/');
            if (!slash || (size_t)(slash - v) >= sizeof part)
                return cli_usage_error("--shard %s: expected I/N, e.g. 2/4", v);
            memcpy(part, v, (size_t)(slash - v));
            part[slash - v] = '\0';
            if (parse_int(slash + 1, 1, 1000000, &sn) != 0 || parse_int(part, 1, sn, &si) != 0)
                return cli_usage_error("--shard %s: expected I/N with 1 <= I <= N", v);
            shard_i = (int)si;
            shard_n = (int)sn;
        } else if (a[0] == '-' && a[1] != '\0') {
            return cli_usage_error("unknown option '%s' for 'sweep'", a);
        } else {
            if (scn_path)
                return cli_usage_error("one scenario per sweep; extra argument '%s'", a);
            scn_path = a;
        }
    }
    if (!scn_path)
        return cli_usage_error("'sweep' needs a scenario file%s", "");
    if (csv_path && gp_path && strcmp(csv_path, "-") == 0 && strcmp(gp_path, "-") == 0)
        return cli_usage_error("--csv and --gnuplot cannot both go to standard output%s", "");
    if (sp.nax == 0)
        return cli_usage_error("'sweep' needs --vary KEY=FROM:TO:N (one or two)%s", "");
    total = sweep_total(sp.ax, sp.nax);
    if (total > SWEEP_MAX_CELLS) {
        char lim[32];
        snprintf(lim, sizeof lim, "%ld", SWEEP_MAX_CELLS);
        fprintf(stderr, "evadyn: --vary: %ld combinations; the limit is %s\n", total, lim);
        return EVA_EXIT_INPUT;
    }
    if (jobs == 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        jobs = n < 1 ? 1 : n > SWEEP_MAX_JOBS ? SWEEP_MAX_JOBS : n;
    }

    /* Stage 2: scenario and model, once. */
    base = malloc(sizeof *base);
    model = malloc(sizeof *model);
    if (!base || !model) {
        fprintf(stderr, "evadyn: out of memory\n");
        rc = EVA_EXIT_INPUT;
        goto out;
    }
    if (eva_load(scn_path, sets, nset, base, NULL, model, &d) != 0) {
        eva_diag_print(&d, stderr);
        rc = EVA_EXIT_INPUT;
        goto out;
    }
    for (i = 0; i < sp.nax; i++)
        if (check_key(base, &sp.ax[i], vary_spec[i]) != 0) {
            rc = EVA_EXIT_INPUT;
            goto out;
        }

    /* Open the CSV before the (possibly long) sweep, so a bad path fails
     * at once. */
    if ((csv_path && eva_atomic_open(&csv, csv_path, &d) != 0) ||
        (gp_path && eva_atomic_open(&gp, gp_path, &d) != 0)) {
        eva_diag_print(&d, stderr);
        if (csv_path && csv.fp)
            eva_atomic_abort(&csv);
        rc = EVA_EXIT_INPUT;
        goto out;
    }

    /* Stage 3: the slice. */
    sp.base = base;
    sp.model = model;
    sp.jobs = (int)jobs;
    sweep_shard(total, shard_i, shard_n, &sp.first, &sp.count);
    sp.progress = isatty(STDERR_FILENO);
    if (sweep_run(&sp, &res, &d) != 0) {
        eva_diag_print(&d, stderr);
        if (csv_path)
            eva_atomic_abort(&csv);
        if (gp_path)
            eva_atomic_abort(&gp);
        rc = EVA_EXIT_INPUT;
        goto out;
    }

    /* Stage 4: outputs. The header only in the first shard, so that the
     * shards' files concatenated in order equal the whole sweep's. */
    if (csv_path) {
        sweep_csv(&sp, &res, shard_i == 1, csv.fp);
        if (eva_atomic_commit(&csv, &d) != 0) {
            eva_diag_print(&d, stderr);
            rc = EVA_EXIT_INPUT;
        }
    }
    if (gp_path) {
        sweep_gnuplot(&sp, &res, base->name[0] ? base->name : scn_path, gp_path, gp.fp);
        if (eva_atomic_commit(&gp, &d) != 0) {
            eva_diag_print(&d, stderr);
            rc = EVA_EXIT_INPUT;
        }
    }
    if ((!csv_path || strcmp(csv_path, "-") != 0) && (!gp_path || strcmp(gp_path, "-") != 0)) {
        sweep_report(&sp, &res, stdout);
        fflush(stdout);
    }
    sweep_result_free(&res);
out:
    free(base);
    free(model);
    return rc;
}

/* sweep.c — the sweep engine: axes, ratios, and the cells of a grid run
 * on a pool of worker threads, each with its own scenario copy and
 * eva_result (allocated once per worker and reused for all its cells).
 * It knows nothing of the command line or the terminal: outputs are in
 * sweep_out.c, `evadyn sweep` in cli_sweep.c.
 *
 * Workers take the next cell index from an atomic counter and write only
 * their own cell's slot of the result arrays, so the only shared writes are
 * the two counters. The model is shared read-only, except when a varied key
 * is model.file: then every cell re-reads its model (eva_reload_model).
 */
#define _GNU_SOURCE /* sched_getaffinity, CPU_COUNT */
#include "sweep.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "evadyn.h"
#include "load.h"
#include "sim.h"
#include "text.h"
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
    case SWEEP_AT_LIMIT: return "at_limit";
    case EVA_OUTCOME_NONE: break;
    }
    return "?";
}

/* The cell outcomes in the order of their positions (the order of the old
 * sweep_status numbers). */
static const sweep_status status_order[SWEEP_NSTATUS] = {SWEEP_OK, SWEEP_EXCEEDED, SWEEP_FAILED,
                                                         SWEEP_INVALID, SWEEP_AT_LIMIT};

int sweep_status_index(sweep_status s)
{
    int i;
    for (i = 0; i < SWEEP_NSTATUS; i++)
        if (status_order[i] == s)
            return i;
    assert(!"not a cell outcome");
    return 0;
}

sweep_status sweep_status_at(int i)
{
    assert(i >= 0 && i < SWEEP_NSTATUS);
    return status_order[i];
}

char sweep_status_char(sweep_status s)
{
    static const char ch[SWEEP_NSTATUS] = {'.', 'X', 'F', '?', '~'};
    return s == EVA_OUTCOME_NONE ? '?' : ch[sweep_status_index(s)];
}

int sweep_status_within(sweep_status s)
{
    return s == SWEEP_OK || s == SWEEP_AT_LIMIT;
}

/* A finite number filling exactly s[0..len), read as --set reads it. */
static int parse_num(const char *s, size_t len, double *out)
{
    return txt_parse_number(s, len, out, NULL) == TXT_NUM_OK ? 0 : -1;
}

int sweep_parse_axis(const char *spec, sweep_axis *ax, eva_diag *d)
{
    const char *eq = strchr(spec, '='), *c1, *c2, *nstr;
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
    if (txt_parse_long(nstr, 1, SWEEP_MAX_N, &n, NULL) != 0)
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
    if (!isfinite(ax->to - ax->from)) {
        /* the span overflows (-1.7e308..1.7e308): weigh the ends instead */
        double f = (double)i / (double)(ax->n - 1);
        return ax->from * (1.0 - f) + ax->to * f;
    }
    return ax->from + (ax->to - ax->from) * (double)i / (double)(ax->n - 1);
}

void sweep_value_text(const sweep_axis *ax, int i, char *buf, size_t n)
{
    snprintf(buf, n, "%.12g", sweep_value(ax, i));
}

/* See sweep.h for the definition and why it is 1 exactly at a limit. */
double sweep_band_ratio(const double lim[2], double ref, double vmin, double vmax)
{
    double lo = lim[0] < lim[1] ? lim[0] : lim[1];
    double hi = lim[0] < lim[1] ? lim[1] : lim[0];
    double past, eps, r = 0.0;
    if (isnan(vmin) || isnan(vmax) || isnan(ref))
        return NAN;
    /* Past the band: 1 plus the excess in band widths. */
    past = vmax - hi > lo - vmin ? vmax - hi : lo - vmin;
    if (past > 0.0)
        return hi > lo ? 1.0 + past / (hi - lo) : HUGE_VAL;
    if (vmax >= hi || vmin <= lo)
        return 1.0;                   /* on a limit */
    /* Inside: the share of the room from the reference used on each side;
     * motions at rounding level (a held joint's degrees from radians) are
     * none. */
    ref = ref < lo ? lo : ref > hi ? hi : ref;
    eps = 1e-9 * (1.0 + fabs(ref));
    if (vmax > ref + eps)
        r = (vmax - ref) / (hi - ref);
    if (vmin < ref - eps && (ref - vmin) / (ref - lo) > r)
        r = (ref - vmin) / (ref - lo);
    return r;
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

/* A batch of cells for the pool: n cells at grid indices idx[k] (or
 * first + k when idx is NULL), written to cell[k] and ratio[k * 2 nj]. */
typedef struct {
    const long *idx;            /* [n] grid indices, or NULL */
    long first, n;              /* first index (idx NULL), cells */
    sweep_cell *cell;           /* [n] */
    double *ratio;              /* [n * 2 * nj] */
} sweep_batch;

typedef struct {
    const sweep_spec *sp;
    const sweep_result *out;    /* joint names and count */
    const sweep_batch *b;       /* the cells to run */
    long done_before, count_all; /* for poll: cells finished earlier, and expected in all */
    int reload;                 /* 1: a varied key is model.file (re-read per cell) */
    int resolve;                /* 1: a varied key moves joints (resolve per cell) */
    atomic_long next;           /* next cell (offset in the batch) to take */
    atomic_long done;           /* cells finished */
    atomic_int stop;            /* 1: take no further cell (sp->poll said stop) */
    pthread_mutex_t mu;         /* guards finished and the condition */
    pthread_cond_t cv;          /* signalled when a worker finishes */
    int finished;               /* workers that have returned */
} sweep_shared;

typedef struct {
    sweep_shared *sh;
    eva_scenario *scn;          /* this worker's scenario copy (keys are set on it) */
    eva_task *task;             /* the cell's scenario compiled: what its run is read with */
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

/* Column j (a coordinate of the base task) in the cell's task: the same
 * index unless the cell's joints moved; -1 when the cell lacks the joint. */
static int cell_joint(const eva_task *ct, const sweep_result *r, int j)
{
    int i;
    if (j < ct->nq && strcmp(ct->joint[j].name, r->jname[j]) == 0)
        return j;
    for (i = 0; i < ct->nq; i++)
        if (strcmp(ct->joint[i].name, r->jname[j]) == 0)
            return i;
    return -1;
}

/* The ratio of coordinate k's peaks to its limits (sweep.h), the task's
 * radians converted to the summary's degrees. */
static void joint_ratios(const eva_task *t, int k, const eva_joint_summary *js, double *ratio)
{
    const eva_task_joint *jc = &t->joint[k];
    double lim[2];
    if (task_angle_limits_deg(jc, lim))
        ratio[0] = sweep_band_ratio(lim, jc->start * TXT_RAD2DEG, js->angle.min, js->angle.max);
    if (task_torque_limits_side(t, jc, lim)) /* per side, like the torques */
        ratio[1] = sweep_band_ratio(lim, 0.0, js->torque.min, js->torque.max);
}

static void eval_cell(sweep_worker *w, long index, sweep_cell *c, double *ratio)
{
    const sweep_spec *sp = w->sh->sp;
    const sweep_result *r = w->sh->out;
    const eva_model *m = sp->model;
    eva_scenario *s = w->scn;
    eva_diag d;
    long rest = index;
    int a, j;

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

    /* Stage 2: the cell compiled once, run and summarised on that task. */
    if (scn_compile(s, m, w->task, &d) != 0 ||
        sim_run_task(w->sd, m, w->task, &w->res, &d, NULL, NULL) == EVA_OUTCOME_INVALID) {
        cell_invalid(c, &d);
        return;
    }
    sum_compute_limits(w->task, &w->res, w->sum); /* the cell needs no load measures */
    if (w->res.failed) {
        int fj = w->res.fail_joint;
        sim_fail_msg f = {SIM_FAIL_TEXT_REASON, NULL, 4, w->res.fail_t, 0.0,
                          fj >= 0 && fj < w->task->nq ? w->task->joint[fj].name : NULL,
                          w->res.fail_kind, w->res.fail_reason};
        c->status = SWEEP_FAILED;
        c->fail_t = w->res.fail_t;
        sim_fail_text(c->reason, sizeof c->reason, &f);
    } else {
        c->status = w->sum->exceeded   ? SWEEP_EXCEEDED
                    : w->sum->at_limit ? SWEEP_AT_LIMIT
                                       : SWEEP_OK;
    }

    /* Stage 3: ratios of every joint, and the worst. */
    for (j = 0; j < r->nj; j++) {
        int k = cell_joint(w->task, r, j), q;
        if (k < 0 || w->sum->samples <= 0)
            continue;
        joint_ratios(w->task, k, &w->sum->joint[k], &ratio[2 * j]);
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
    const sweep_batch *b = sh->b;
    size_t stride = 2 * (size_t)sh->out->nj;
    for (;;) {
        long k;
        if (atomic_load(&sh->stop))
            break;
        k = atomic_fetch_add(&sh->next, 1);
        if (k >= b->n)
            break;
        eval_cell(w, b->idx ? b->idx[k] : b->first + k, &b->cell[k], &b->ratio[(size_t)k * stride]);
        atomic_fetch_add(&sh->done, 1);
    }
    pthread_mutex_lock(&sh->mu);
    sh->finished++;
    pthread_cond_signal(&sh->cv);
    pthread_mutex_unlock(&sh->mu);
    return NULL;
}

static void free_workers(sweep_worker *wk, int n)
{
    int i;
    for (i = 0; i < n; i++) {
        free(wk[i].scn);
        free(wk[i].task);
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
    free(r->index);
    memset(r, 0, sizeof *r);
}

sweep_spec sweep_default_spec(void)
{
    sweep_spec sp;
    memset(&sp, 0, sizeof sp);
    sp.jobs = 1;
    sp.count = -1;
    return sp;
}

int sweep_default_jobs(void)
{
    cpu_set_t set;
    long n = sysconf(_SC_NPROCESSORS_ONLN), per;
    const char *cpt = getenv("SLURM_CPUS_PER_TASK");
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
        n = CPU_COUNT(&set);
    if (cpt && txt_parse_long(cpt, 1, 1000000, &per, NULL) == 0 && per < n)
        n = per;
    return n < 1 ? 1 : n > SWEEP_MAX_JOBS ? SWEEP_MAX_JOBS : (int)n;
}

/* Which varied keys need more than scn_set per cell. */
static void key_needs(const sweep_spec *sp, int *reload, int *resolve)
{
    int a;
    *reload = *resolve = 0;
    for (a = 0; a < sp->nax; a++) {
        const char *k = sp->ax[a].key;
        size_t kl = strlen(k);
        scn_ref ref;
        /* keys that name or build the model (model.file, [crew], [payload]) */
        if (scn_lookup(k, &ref, NULL) == 0 && (ref.key->flags & SCN_F_MODEL))
            *reload = 1;
        else if (strcmp(k, "model.endpoint") == 0 ||
                 (strncmp(k, "joint.", 6) == 0 && kl > 5 && strcmp(k + kl - 5, ".body") == 0))
            *resolve = 1;
    }
}

static void cell_not_run(sweep_cell *cell, double *ratio, int nj)
{
    int a;
    memset(cell, 0, sizeof *cell);
    cell->status = SWEEP_INVALID;
    cell->limiting_joint = -1;
    cell->worst = NAN;
    snprintf(cell->reason, sizeof cell->reason, "not run (the sweep was stopped)");
    for (a = 0; a < 2 * nj; a++)
        ratio[a] = NAN;
}

/* Wait for the workers, calling sp->poll at most 10 times a second. */
static void wait_workers(sweep_shared *sh, int started)
{
    const sweep_spec *sp = sh->sp;
    pthread_mutex_lock(&sh->mu);
    while (sh->finished < started) {
        if (sp->poll) {
            struct timespec ts;
            long nsec;
            clock_gettime(CLOCK_REALTIME, &ts);
            nsec = ts.tv_nsec + 100000000L;
            ts.tv_sec += nsec / 1000000000L;
            ts.tv_nsec = nsec % 1000000000L;
            pthread_cond_timedwait(&sh->cv, &sh->mu, &ts);
            if (sh->finished < started) {
                long done = atomic_load(&sh->done);
                pthread_mutex_unlock(&sh->mu);
                if (sp->poll(sp->poll_user, sh->done_before + done, sh->count_all))
                    atomic_store(&sh->stop, 1);
                pthread_mutex_lock(&sh->mu);
            }
        } else {
            pthread_cond_wait(&sh->cv, &sh->mu);
        }
    }
    pthread_mutex_unlock(&sh->mu);
}

/* Run one batch on the pool. Returns 0 (*stopped set when the poll
 * stopped it: the cells not taken are marked "not run"), or -1 with diag. */
static int run_batch(const sweep_spec *sp, const sweep_result *out, const sweep_batch *b,
                     long done_before, long count_all, int *stopped, eva_diag *d)
{
    sweep_shared sh;
    sweep_worker *wk = NULL;
    pthread_t *tid = NULL;
    int jobs = sp->jobs < 1 ? 1 : sp->jobs, started = 0, i, rc = 0;
    long c;

    if (b->n <= 0)
        return 0;
    if (jobs > b->n)
        jobs = (int)b->n;
    memset(&sh, 0, sizeof sh);
    sh.sp = sp;
    sh.out = out;
    sh.b = b;
    sh.done_before = done_before;
    sh.count_all = count_all;
    key_needs(sp, &sh.reload, &sh.resolve);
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
        wk[i].task = malloc(sizeof *wk[i].task);
        wk[i].sum = malloc(sizeof *wk[i].sum);
        wk[i].sd = sim_data_new();
        if (sh.reload)
            wk[i].model = malloc(sizeof *wk[i].model);
        if (!wk[i].scn || !wk[i].task || !wk[i].sum || !wk[i].sd ||
            (sh.reload && !wk[i].model)) {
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
    wait_workers(&sh, started);
    for (i = 0; i < started; i++)
        pthread_join(tid[i], NULL);
    /* Stopped: the cells never taken are results too, marked as such. */
    for (c = atomic_load(&sh.next); c < b->n; c++)
        cell_not_run(&b->cell[c], &b->ratio[(size_t)c * 2 * (size_t)out->nj], out->nj);
    *stopped = atomic_load(&sh.stop);

out:
    if (wk)
        free_workers(wk, jobs);
    free(tid);
    pthread_mutex_destroy(&sh.mu);
    pthread_cond_destroy(&sh.cv);
    return rc;
}

/* The result's arrays for `cap` cells, and the joint names. */
static int result_alloc(const sweep_spec *sp, sweep_result *out, long cap, int indexed,
                        eva_diag *d)
{
    int i;
    size_t n = (size_t)(cap > 0 ? cap : 1);
    eva_task *bt = malloc(sizeof *bt); /* the base compiled: the columns are its coordinates */
    if (!bt)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    if (scn_compile_joints(sp->base, sp->model, bt, d) != 0) {
        free(bt);
        return -1;
    }
    out->nj = bt->nq;
    out->cell = calloc(n, sizeof *out->cell);
    out->ratio = calloc(n * 2 * (size_t)(out->nj + 1), sizeof *out->ratio);
    out->jname = calloc((size_t)out->nj + 1, sizeof *out->jname);
    out->index = indexed ? calloc(n, sizeof *out->index) : NULL;
    if (!out->cell || !out->ratio || !out->jname || (indexed && !out->index)) {
        free(bt);
        sweep_result_free(out);
        return eva_diag_set(d, NULL, 0, 0, "out of memory for %ld sweep cells", cap);
    }
    for (i = 0; i < out->nj; i++)
        snprintf(out->jname[i], sizeof out->jname[i], "%s", bt->joint[i].name);
    free(bt);
    return 0;
}

static int run_slice(const sweep_spec *sp, sweep_result *out, eva_diag *d)
{
    long total = sweep_total(sp->ax, sp->nax);
    sweep_batch b;
    int stopped = 0;
    out->first = sp->first;
    out->count = sp->count < 0 ? total - sp->first : sp->count;
    if (out->count < 0)
        out->count = 0;
    if (result_alloc(sp, out, out->count, 0, d) != 0)
        return -1;
    b.idx = NULL;
    b.first = out->first;
    b.n = out->count;
    b.cell = out->cell;
    b.ratio = out->ratio;
    return run_batch(sp, out, &b, 0, out->count, &stopped, d);
}

/* ------------------------------------------------------------------ */
/* Boundary by bisection                                               */

/* One row of the search, in positions p = 0..n-1 along key1 in
 * increasing value: lo the largest position known ok, hi the smallest
 * known not ok (-1 and n before the ends are run). */
typedef struct {
    int lo, hi;                 /* positions, see above */
} bisect_row;

/* Grid column of position p (values may decrease along the axis). */
static int pos_col(const sweep_axis *x, int p)
{
    return x->to >= x->from ? p : x->n - 1 - p;
}

/* What the row runs next after its cells so far; -1 when it is done. */
static int bisect_next(const bisect_row *w, int n)
{
    if (w->lo < 0 && w->hi == n)
        return n - 1;                       /* nothing run: the top (and the bottom) */
    if (w->lo >= 0 && w->hi - w->lo > 1)
        return w->lo + (w->hi - w->lo) / 2; /* ok below, not at hi: halve */
    return -1;                              /* top ok, bottom not ok, or adjacent */
}

static int cmp_cell_order(const void *a, const void *b)
{
    const long *x = a, *y = b;
    return (x[0] > y[0]) - (x[0] < y[0]);
}

/* Sort the result's cells by grid index (they come row by row, round
 * by round). */
static int sort_cells(sweep_result *out, eva_diag *d)
{
    long (*ord)[2] = malloc((size_t)(out->count > 0 ? out->count : 1) * sizeof *ord);
    sweep_cell *cell = malloc((size_t)(out->count > 0 ? out->count : 1) * sizeof *cell);
    size_t stride = 2 * (size_t)out->nj;
    double *ratio = malloc((size_t)(out->count > 0 ? out->count : 1) * (stride + 1) * sizeof *ratio);
    long k;
    if (!ord || !cell || !ratio) {
        free(ord);
        free(cell);
        free(ratio);
        return eva_diag_set(d, NULL, 0, 0, "out of memory for %ld sweep cells", out->count);
    }
    for (k = 0; k < out->count; k++) {
        ord[k][0] = out->index[k];
        ord[k][1] = k;
    }
    qsort(ord, (size_t)out->count, sizeof *ord, cmp_cell_order);
    for (k = 0; k < out->count; k++) {
        cell[k] = out->cell[ord[k][1]];
        memcpy(&ratio[(size_t)k * stride], &out->ratio[(size_t)ord[k][1] * stride],
               stride * sizeof *ratio);
        out->index[k] = ord[k][0];
    }
    free(out->cell);
    free(out->ratio);
    free(ord);
    out->cell = cell;
    out->ratio = ratio;
    return 0;
}

static int run_bisect(const sweep_spec *sp, sweep_result *out, eva_diag *d)
{
    const sweep_axis *x = &sp->ax[0];
    int n = x->n, ny = sp->nax > 1 ? sp->ax[1].n : 1, i2, stopped = 0, steps = 1, rc = 0;
    long cap;
    bisect_row *row = calloc((size_t)ny, sizeof *row);

    while ((1 << steps) < n - 1 && steps < 30)
        steps++;
    cap = (long)ny * (2 + steps);
    out->first = 0;
    out->count = 0;
    if (!row)
        return eva_diag_set(d, NULL, 0, 0, "out of memory for %d sweep rows", ny);
    if (result_alloc(sp, out, cap, 1, d) != 0) {
        free(row);
        return -1;
    }
    for (i2 = 0; i2 < ny; i2++) {
        row[i2].lo = -1;
        row[i2].hi = n;
    }
    /* Rounds: every unfinished row contributes its next cell (the first
     * round both ends), run together on the pool. */
    while (!stopped) {
        sweep_batch b;
        long k0 = out->count, k;
        for (i2 = 0; i2 < ny; i2++) {
            bisect_row *w = &row[i2];
            int p = bisect_next(w, n);
            if (p < 0)
                continue;
            if (w->hi == n && n > 1) /* the first round: the bottom with the top */
                out->index[out->count++] = (long)i2 * n + pos_col(x, 0);
            out->index[out->count++] = (long)i2 * n + pos_col(x, p);
        }
        if (out->count == k0)
            break;
        b.idx = &out->index[k0];
        b.first = 0;
        b.n = out->count - k0;
        b.cell = &out->cell[k0];
        b.ratio = &out->ratio[(size_t)k0 * 2 * (size_t)out->nj];
        if ((rc = run_batch(sp, out, &b, k0, cap, &stopped, d)) != 0)
            break;
        /* What the cells say about their rows. */
        for (k = k0; k < out->count; k++) {
            int r2 = (int)(out->index[k] / n), col = (int)(out->index[k] % n);
            int p = x->to >= x->from ? col : n - 1 - col;
            bisect_row *w = &row[r2];
            if (sweep_status_within(out->cell[k].status)) {
                if (p > w->lo)
                    w->lo = p;
            } else if (p < w->hi) {
                w->hi = p;
            }
        }
    }
    free(row);
    if (rc == 0)
        rc = sort_cells(out, d);
    if (rc != 0)
        sweep_result_free(out);
    return rc;
}

int sweep_run(const sweep_spec *sp, sweep_result *out, eva_diag *d)
{
    double t0 = txt_clock_s();
    int rc;
    memset(out, 0, sizeof *out);
    rc = sp->bisect ? run_bisect(sp, out, d) : run_slice(sp, out, d);
    out->seconds = txt_clock_s() - t0;
    if (rc != 0)
        sweep_result_free(out);
    return rc;
}

/* ------------------------------------------------------------------ */
/* The grid                                                            */

long sweep_cell_index(const sweep_result *r, long k)
{
    return r->index ? r->index[k] : r->first + k;
}

int sweep_complete(const sweep_spec *sp, const sweep_result *r)
{
    return !r->index && r->first == 0 && r->count == sweep_total(sp->ax, sp->nax);
}

const sweep_cell *sweep_grid_cell(const sweep_spec *sp, const sweep_result *r, int i1, int i2)
{
    long index = (long)i2 * sp->ax[0].n + i1, lo = 0, hi = r->count;
    if (!r->index) {
        if (index < r->first || index >= r->first + r->count)
            return NULL;
        return &r->cell[index - r->first];
    }
    while (lo < hi) { /* the indices are ascending */
        long mid = lo + (hi - lo) / 2;
        if (r->index[mid] < index)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < r->count && r->index[lo] == index ? &r->cell[lo] : NULL;
}

int sweep_row_best(const sweep_spec *sp, const sweep_result *r, int i2)
{
    const sweep_axis *x = &sp->ax[0];
    int i1, ib = -1;
    for (i1 = 0; i1 < x->n; i1++) {
        const sweep_cell *c = sweep_grid_cell(sp, r, i1, i2);
        if (c && sweep_status_within(c->status) &&
            (ib < 0 || sweep_value(x, i1) > sweep_value(x, ib)))
            ib = i1;
    }
    return ib;
}

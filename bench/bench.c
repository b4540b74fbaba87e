/* bench.c — `make bench`: how fast the core is, against the targets.
 *
 * Every figure is the median of repeated timings (CLOCK_MONOTONIC), printed
 * beside its target, with the best (fastest) repetition next to it: on a
 * shared machine the median moves with other work, the best much less.
 * Nothing here passes or fails on time: the figures depend on the machine,
 * so they are printed only. Run from the top of the tree (scenarios are read
 * from presets/).
 *
 * Before/after in one run (issues 11 and 17): `make bench` passes the old
 * tree's binary (--old, /work/baseline/evadyn-old or OLD=...) and this
 * tree's (--evadyn), timed on the same compliant sweep through the command
 * line, and two builds of bench_id.c (--id-old from the sources of commit
 * OLDREV, --id-new from this tree), timed alike; a missing one is skipped
 * with a note.
 */
#define _GNU_SOURCE /* sincos */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_dense.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "bench_util.h"
#include "cvlin.h"
#include "dynamics.h"
#include "ik.h"
#include "kinematics.h"
#include "load.h"
#include "model.h"
#include "report.h"
#include "scenario.h"
#include "sdfile.h"
#include "explorer.h"
#include "inputs.h"
#include "session.h"
#include "sim.h"
#include "summary.h"
#include "sweep.h"

#define MAX_REPS 256

typedef struct {
    double med;  /* median of the repetitions */
    double best; /* fastest repetition */
} timing;

/* Median and best of n repetitions, each scaled by `scale`. */
static timing summarise(double *v, int n, double scale)
{
    timing t;
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    t.med = scale * (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
    t.best = scale * v[0];
    return t;
}

static void fmt(double v, char *buf, size_t n)
{
    if (isnan(v))
        snprintf(buf, n, "n/a");
    else
        snprintf(buf, n, v < 10 ? "%.3g" : "%.1f", v);
}

/* One row of the table: figure, median, best, unit, target ("" if none;
 * "< X" otherwise, and the median is then marked met or missed), note. */
static void row(const char *what, timing t, const char *unit, const char *target,
                const char *note)
{
    char m[32], b[32];
    const char *verdict = "";
    fmt(t.med, m, sizeof m);
    fmt(t.best, b, sizeof b);
    if (target[0] == '<' && !isnan(t.med))
        verdict = t.med < strtod(target + 1, NULL) ? "met" : "missed";
    printf("  %-42s %8s %8s %-8s %-7s %-6s %s\n", what, m, b, unit, target, verdict,
           note ? note : "");
}

static volatile double sink; /* keeps results alive */

/* ns per inverse dynamics on the astronaut at random states: dyn_inverse
 * (positions from q, so trigonometry included) or, with `at`, dyn_inverse_at
 * on positions computed beforehand. */
static timing bench_inverse(const eva_model *m, int at)
{
    enum { NSTATE = 256 }; /* one repetition: every state once, tens of us */
    static double q[NSTATE][EVA_MAX_BODIES], qd[NSTATE][EVA_MAX_BODIES],
        qdd[NSTATE][EVA_MAX_BODIES];
    static kin_pos kp[NSTATE];
    double tau[EVA_MAX_BODIES], t[MAX_REPS], acc = 0.0;
    uint64_t st = 12345;
    int i, j, rep, reps = 201;
    for (i = 0; i < NSTATE; i++) {
        for (j = 0; j < m->nq; j++) {
            q[i][j] = urand(&st, -M_PI, M_PI);
            qd[i][j] = urand(&st, -2.0, 2.0);
            qdd[i][j] = urand(&st, -5.0, 5.0);
        }
        kin_positions(m, q[i], &kp[i]);
    }
    for (rep = 0; rep < reps; rep++) {
        double t0 = now_s();
        for (i = 0; i < NSTATE; i++) {
            if (at)
                dyn_inverse_at(m, &kp[i], qd[i], qdd[i], tau);
            else
                dyn_inverse(m, q[i], qd[i], qdd[i], tau);
            acc += tau[0];
        }
        t[rep] = now_s() - t0;
    }
    sink = acc;
    return summarise(t, reps, 1e9 / NSTATE);
}

/* ns per sincos of an angle of the size a body's absolute angle reaches
 * (sums of six pins in [-pi, pi]). */
static timing bench_sincos(void)
{
    enum { N = 1024 };
    static double x[N];
    double t[MAX_REPS], acc = 0.0;
    uint64_t st = 777;
    int i, rep, reps = 101;
    for (i = 0; i < N; i++)
        x[i] = urand(&st, -6.0 * M_PI, 6.0 * M_PI);
    for (rep = 0; rep < reps; rep++) {
        double t0 = now_s();
        for (i = 0; i < N; i++) {
            double sn, cn;
            sincos(x[i], &sn, &cn);
            acc += sn + cn;
        }
        t[rep] = now_s() - t0;
    }
    sink = acc;
    return summarise(t, reps, 1e9 / N);
}

/* ns per factorisation and solve of a 3x3 system with SUNDIALS' dense
 * routines or, with `written`, ik_lu3_factor/ik_lu3_solve, the same
 * operations written out for n = 3 (the arm's Jacobian columns; different
 * matrices each time). */
static timing bench_lu3(int written)
{
    enum { N = 1024 };
    static double a[N][3][3];
    double t[MAX_REPS], acc = 0.0, lu[3][3], *cols[3] = {lu[0], lu[1], lu[2]};
    sunindextype piv[3];
    uint64_t st = 4242;
    int i, j, k, rep, reps = 101;
    for (i = 0; i < N; i++)
        for (j = 0; j < 3; j++)
            for (k = 0; k < 3; k++)
                a[i][j][k] = urand(&st, -1.0, 1.0) + (j == k ? 2.0 : 0.0);
    for (rep = 0; rep < reps; rep++) {
        double t0 = now_s();
        for (i = 0; i < N; i++) {
            double b[3] = {1.0, 2.0, 3.0};
            if (written) {
                ik_lu3 f;
                if (ik_lu3_factor((const double(*)[3])a[i], &f) > 0.0)
                    ik_lu3_solve(&f, b);
            } else {
                memcpy(lu, a[i], sizeof lu);
                if (SUNDlsMat_denseGETRF(cols, 3, 3, piv) == 0)
                    SUNDlsMat_denseGETRS(cols, 3, piv, b);
            }
            acc += b[0];
        }
        t[rep] = now_s() - t0;
    }
    sink = acc;
    return summarise(t, reps, 1e9 / N);
}

/* ns per setup (with the copy of the matrix CVODE makes before it) or per
 * solve of a compliant run's 6x6 Newton system I - gamma J, J = [[0, I],
 * [Jq, Jv]], through the SUNLinearSolver interface as CVODE calls it:
 * SUNLinSol_Dense (`mine` 0) or cvlin's Schur complement (1). Different
 * matrices and right-hand sides each time. */
static timing bench_newton(int mine, int solve)
{
    enum { N = 256, NY = 6 };
    static double a[N][NY * NY], b[N][NY];
    double t[MAX_REPS], acc = 0.0;
    uint64_t st = 1212;
    int i, j, k, rep, reps = 101;
    SUNContext ctx;
    N_Vector x, bv;
    SUNMatrix A;
    SUNLinearSolver ls;
    if (SUNContext_Create(NULL, &ctx) != 0)
        return (timing){0.0, 0.0};
    x = N_VNew_Serial(NY, ctx);
    bv = N_VClone(x);
    A = SUNDenseMatrix(NY, NY, ctx);
    ls = mine ? cvlin_new(x, A, ctx) : SUNLinSol_Dense(x, A, ctx);
    for (i = 0; i < N; i++) {
        double g = urand(&st, 1e-3, 0.05);
        memset(a[i], 0, sizeof a[i]);
        for (j = 0; j < 3; j++) { /* column j, column 3 + j */
            a[i][j * NY + j] = 1.0;
            a[i][(3 + j) * NY + j] = -g;
            for (k = 0; k < 3; k++) {
                a[i][j * NY + 3 + k] = -g * (urand(&st, -50.0, 50.0) - (j == k ? 500.0 : 0.0));
                a[i][(3 + j) * NY + 3 + k] =
                    (j == k ? 1.0 : 0.0) - g * (urand(&st, -5.0, 5.0) - (j == k ? 20.0 : 0.0));
            }
        }
        for (k = 0; k < NY; k++)
            b[i][k] = urand(&st, -1.0, 1.0);
    }
    SUNLinSolInitialize(ls);
    memcpy(SM_DATA_D(A), a[0], sizeof a[0]);
    SUNLinSolSetup(ls, A);
    for (rep = 0; rep < reps; rep++) {
        double t0 = now_s();
        for (i = 0; i < N; i++) {
            if (solve) {
                memcpy(NV_DATA_S(bv), b[i], sizeof b[i]);
                SUNLinSolSolve(ls, A, x, bv, 0.0);
            } else {
                memcpy(SM_DATA_D(A), a[i], sizeof a[i]);
                SUNLinSolSetup(ls, A);
            }
            acc += SM_DATA_D(A)[7] + NV_Ith_S(x, 0);
        }
        t[rep] = now_s() - t0;
    }
    sink = acc;
    SUNLinSolFree(ls);
    SUNMatDestroy(A);
    N_VDestroy(x);
    N_VDestroy(bv);
    SUNContext_Free(&ctx);
    return summarise(t, reps, 1e9 / N);
}

/* The scenario compiled (scn_compile) and run on sd (NULL: fresh run
 * data): what a front end does for one run. The outcome, -1 when it does
 * not compile. */
static eva_outcome run_scenario(sim_data *sd, const eva_model *m, const eva_scenario *s,
                                eva_result *r, eva_diag *d)
{
    eva_task *t = malloc(sizeof *t); /* too large for the stack */
    eva_outcome rc = EVA_OUTCOME_INVALID;
    if (!t)
        eva_diag_set(d, NULL, 0, 0, "out of memory");
    else if (scn_compile(s, m, t, d) == 0)
        rc = sim_run_task(sd, m, t, r, d, NULL, NULL);
    free(t);
    return rc;
}

/* ns per inverse-kinematics solve along the sts63-fixed path, each from
 * the last solved posture as a run does: Newton (ik_solve_at) from the
 * posture predicted with the stored rates and accelerations, or the closed
 * form (ik_solve_closed). The run gives the targets and rates. */
static timing bench_ik(const eva_model *m, const eva_scenario *s, int closed)
{
    eva_result r;
    eva_diag d;
    ik_problem pr;
    kin_pos kp;
    double t[MAX_REPS], q[EVA_MAX_BODIES], acc = 0.0;
    timing none = {NAN, NAN};
    int drv[EVA_MAX_BODIES], nd = 0, i, rep, reps = 51, endpoint = eva_model_find_body(m, s->endpoint);
    long k;
    sim_result_init(&r);
    if (run_scenario(NULL, m, s, &r, &d) != 0 || endpoint < 0) {
        sim_result_free(&r);
        return none;
    }
    for (i = 0; i < m->nq; i++)
        if (s->joint[i].mode == EVA_MODE_DRIVEN)
            drv[nd++] = i;
    ik_setup(&pr, m, endpoint, drv, nd, r.q);
    for (rep = 0; rep < reps; rep++) {
        double t0;
        memcpy(q, r.q, sizeof(double) * (size_t)m->nq);
        kin_positions(m, q, &kp);
        t0 = now_s();
        for (k = 1; k < r.n; k++) {
            const double *tg = r.target + 3 * k;
            if (closed) {
                int its;
                ik_solve_closed(m, &pr, tg, q, &kp, &its);
            } else {
                double dt = r.t[k] - r.t[k - 1];
                for (i = 0; i < nd; i++) {
                    size_t j = (size_t)(k - 1) * (size_t)m->nq + (size_t)drv[i];
                    q[drv[i]] += r.qd[j] * dt + 0.5 * r.qdd[j] * dt * dt;
                }
                kin_positions_update(m, q, pr.dmask, &kp);
                ik_solve_at(m, &pr, tg, q, &kp, NULL);
            }
            acc += q[drv[0]];
        }
        t[rep] = now_s() - t0;
    }
    sink = acc;
    k = r.n - 1;
    sim_result_free(&r);
    return summarise(t, reps, 1e9 / (double)k);
}

/* Wall time of a run (s), and the samples of a run: the scenario compiled
 * and run (run_scenario) on one sim_data and one result kept across the
 * repetitions, as the session and the sweep workers run. */
static timing bench_run(const eva_model *m, const eva_scenario *s, int reps, long *samples,
                        int *failed)
{
    eva_result r;
    eva_diag d;
    double t[MAX_REPS];
    timing none = {NAN, NAN};
    int rep;
    sim_data *sd = sim_data_new();
    if (!sd)
        return none;
    sim_result_init(&r);
    *samples = 0;
    *failed = 0;
    for (rep = 0; rep < reps; rep++) {
        double t0 = now_s();
        int rc = run_scenario(sd, m, s, &r, &d);
        t[rep] = now_s() - t0;
        if (rc < 0) {
            eva_diag_print(&d, stderr);
            sim_result_free(&r);
            sim_data_free(sd);
            return none;
        }
        *samples = r.n;
        *failed = r.failed;
    }
    sim_result_free(&r);
    sim_data_free(sd);
    return summarise(t, reps, 1.0);
}

static timing scaled(timing t, double k)
{
    t.med *= k;
    t.best *= k;
    return t;
}

/* Wall time (s) of one run of a program with its output to /dev/null, or
 * NAN when it cannot be started or fails. */
static double time_command(char *const argv[])
{
    double t0;
    int st;
    pid_t pid;
    fflush(stdout); /* the child must not print the parent's buffer again */
    t0 = now_s();
    pid = fork();
    if (pid < 0)
        return NAN;
    if (pid == 0) {
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr))
            _exit(127);
        execv(argv[0], argv);
        _exit(127);
    }
    if (waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) > 3)
        return NAN; /* 0..3 are the sweep's outcomes (3: a cell failed) */
    return now_s() - t0;
}

/* The old binary and this one on the same compliant sweep (the bench's
 * 50 x 50 grid, `jobs` workers, CSV to /dev/null), alternated `reps`
 * times: cells/s of each (median, best) and the ratio of the medians. */
static void bench_cli_sweep(const char *old_bin, const char *new_bin, long cores)
{
    enum { REPS = 3 };
    char jobs[24];
    double t[2][REPS];
    int k, rep, ok = 1;
    timing v[2];
    char note[160];
    snprintf(jobs, sizeof jobs, "%ld", cores);
    if (!old_bin || access(old_bin, X_OK) != 0) {
        printf("  %-42s (skipped: no old binary%s%s; make bench OLD=PATH)\n",
               "sweep 50x50 compliant, old vs new CLI", old_bin ? " at " : "",
               old_bin ? old_bin : "");
        return;
    }
    for (rep = 0; rep < REPS && ok; rep++)
        for (k = 0; k < 2; k++) {
            char *argv[] = {(char *)(k ? new_bin : old_bin), "sweep",
                            "presets/sts63-compliant.eva", "--vary",
                            "trajectory.radius=0.025:0.15:50", "--vary",
                            "trajectory.period=10:40:50", "--jobs", jobs, "--csv", "/dev/null",
                            NULL};
            t[k][rep] = time_command(argv);
            if (isnan(t[k][rep]))
                ok = 0;
        }
    if (!ok) {
        printf("  %-42s (skipped: a sweep did not run)\n", "sweep 50x50 compliant, old vs new CLI");
        return;
    }
    for (k = 0; k < 2; k++) {
        v[k] = summarise(t[k], REPS, 1.0);
        v[k].med = 2500.0 / v[k].med;
        v[k].best = 2500.0 / v[k].best;
    }
    snprintf(note, sizeof note, "%s, %s jobs, wall time of the command, alternated x%d", old_bin,
             jobs, REPS);
    row("sweep 50x50 compliant, old binary (CLI)", v[0], "cells/s", "", note);
    row("sweep 50x50 compliant, this tree (CLI)", v[1], "cells/s", "", "same sweep, same run");
    v[1].med /= v[0].med;
    v[1].best /= v[0].best;
    row("  new / old throughput", v[1], "x", "", "issue 11: at least 1.5 x");
}

/* One run of a bench_id binary: its median and best ns per dyn_inverse. */
static int run_id(const char *bin, timing *t)
{
    char cmd[600];
    FILE *p;
    int n;
    snprintf(cmd, sizeof cmd, "'%s' presets/astronaut.sd", bin);
    p = popen(cmd, "r");
    if (!p)
        return -1;
    n = fscanf(p, "%lf %lf", &t->med, &t->best);
    return pclose(p) == 0 && n == 2 ? 0 : -1;
}

/* dyn_inverse of the old tree and of this one, each built from its own
 * sources with bench_id.c, alternated; the ratio against issue 17's goal. */
static void bench_id_old_new(const char *old_id, const char *new_id)
{
    enum { REPS = 3 };
    double m[2][REPS], b[2][REPS];
    timing v[2], r;
    int k, rep;
    if (!old_id || !new_id || access(old_id, X_OK) != 0 || access(new_id, X_OK) != 0) {
        printf("  %-42s (skipped: bench_id builds missing; the old tree's sources need git)\n",
               "  dyn_inverse, old tree vs this tree");
        return;
    }
    for (rep = 0; rep < REPS; rep++)
        for (k = 0; k < 2; k++) {
            timing t;
            if (run_id(k ? new_id : old_id, &t) != 0) {
                printf("  %-42s (skipped: %s failed)\n", "  dyn_inverse, old tree vs this tree",
                       k ? new_id : old_id);
                return;
            }
            m[k][rep] = t.med;
            b[k][rep] = t.best;
        }
    for (k = 0; k < 2; k++) {
        v[k] = summarise(m[k], REPS, 1.0);
        v[k].best = summarise(b[k], REPS, 1.0).best;
    }
    row("  dyn_inverse, old tree (bench_id)", v[0], "ns", "",
        "the issue 17 'before' (Makefile OLDREV), same harness, alternated");
    row("  dyn_inverse, this tree (bench_id)", v[1], "ns", "", "");
    r.med = v[1].med / v[0].med;
    r.best = v[1].best / v[0].best;
    row("  this tree / old tree", r, "x", "< 0.75",
        "0.8 x SD/FAST, the old tree being 1.02-1.09 x SD/FAST");
}

/* A 1,000,001-sample fixed run end to end through the library as `evadyn
 * run` does it (run, summary with the load measures, the table to
 * /dev/null), and optionally its CSV to /dev/null: s per run. */
static timing bench_long_run(const eva_model *m, const eva_scenario *base, const char *step,
                             int csv, int reps, long *samples)
{
    eva_scenario *s = malloc(sizeof *s);
    eva_summary *sum = malloc(sizeof *sum);
    eva_task *task = malloc(sizeof *task);
    eva_inputs *inputs = malloc(sizeof *inputs);
    eva_result r;
    eva_diag d;
    double t[MAX_REPS];
    timing none = {NAN, NAN};
    FILE *null = fopen("/dev/null", "w");
    sim_data *sd = sim_data_new();
    int rep, ok = s && sum && task && inputs && sd && null;
    if (ok)
        *s = *base;
    sim_result_init(&r);
    if (ok && scn_set(s, "output.step", step, &d) != 0)
        ok = 0;
    for (rep = 0; rep < reps && ok; rep++) {
        eva_report_in in;
        double t0 = now_s();
        /* what cli_run does after loading: compile, run, summarise, report */
        if (scn_compile(s, m, task, &d) != 0 ||
            sim_run_task(sd, m, task, &r, &d, NULL, NULL) < 0) {
            ok = 0;
            break;
        }
        sum_compute(task, &r, sum);
        inputs_of(s, inputs);
        in.model = m;
        in.task = task;
        in.inputs = inputs;
        in.res = &r;
        in.sum = sum;
        report_table(&in, null);
        if (csv)
            report_csv(&in, null);
        t[rep] = now_s() - t0;
        *samples = r.n;
    }
    sim_result_free(&r);
    sim_data_free(sd);
    if (null)
        fclose(null);
    free(s);
    free(sum);
    free(task);
    free(inputs);
    return ok ? summarise(t, reps, 1.0) : none;
}

static int load(const char *path, eva_scenario *s, eva_model *m)
{
    eva_diag d;
    if (eva_load(path, NULL, 0, s, NULL, m, &d) != 0) {
        eva_diag_print(&d, stderr);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    eva_model *m = malloc(sizeof *m);
    eva_scenario *fixed = malloc(sizeof *fixed), *comp = malloc(sizeof *comp);
    eva_model *mf = malloc(sizeof *mf), *mc = malloc(sizeof *mc);
    eva_diag d;
    long cores = sysconf(_SC_NPROCESSORS_ONLN), n;
    double loadavg[1];
    timing v;
    int failed;
    char note[160];
    const char *old_bin = NULL, *new_bin = "./evadyn", *old_id = NULL, *new_id = NULL;
    double kin_sample = NAN;
    int a;

    for (a = 1; a + 1 < argc; a += 2) {
        if (strcmp(argv[a], "--old") == 0)
            old_bin = argv[a + 1][0] ? argv[a + 1] : NULL;
        else if (strcmp(argv[a], "--evadyn") == 0)
            new_bin = argv[a + 1];
        else if (strcmp(argv[a], "--id-old") == 0)
            old_id = argv[a + 1];
        else if (strcmp(argv[a], "--id-new") == 0)
            new_id = argv[a + 1];
    }
    if (!m || !fixed || !comp || !mf || !mc)
        return 1;
    if (cores < 1)
        cores = 1;
    if (sdfile_read("presets/astronaut.sd", m, &d) != 0) {
        eva_diag_print(&d, stderr);
        fprintf(stderr, "bench: run from the top of the tree (make bench)\n");
        return 1;
    }
    if (load("presets/sts63-fixed.eva", fixed, mf) || load("presets/sts63-compliant.eva", comp, mc))
        return 1;

    printf("evadyn benchmark: median and best of repeated runs; %ld online CPU%s", cores,
           cores == 1 ? "" : "s");
    if (getloadavg(loadavg, 1) == 1)
        printf("; load average %.2f at start", loadavg[0]);
    printf("\n(other work on the machine inflates the medians; targets are goals, not "
           "checks)\n\n");
    printf("  %-42s %8s %8s %-8s %-7s %-6s %s\n", "figure", "median", "best", "unit", "target",
           "", "notes");

    /* Inverse dynamics. */
    v = bench_inverse(m, 0);
    snprintf(note, sizeof note, "%d bodies, %d joints, random states", m->nbody, m->nq);
    row("inverse dynamics (dyn_inverse)", v, "ns", "< 100", note);
    v = bench_inverse(m, 1);
    row("  without positions (dyn_inverse_at)", v, "ns", "",
        "the difference is kin_positions: a sincos per pin");
    bench_id_old_new(old_id, new_id);

    /* What the figures above and below are built from, as Debian ships it. */
    row("  libm sincos, one angle", bench_sincos(), "ns", "",
        "one per pin in dyn_inverse (random angles up to 6 pi)");
    row("  SUNDIALS 3x3 LU + solve", bench_lu3(0), "ns", "",
        "denseGETRF + denseGETRS, as Debian builds them");
    row("  3x3 LU + solve written out (ik_lu3)", bench_lu3(1), "ns", "",
        "GETRF's pivots and factors, the solve by 1/pivot: two per kinematic sample");
    row("  SUNLinSol_Dense 6x6 Newton setup", bench_newton(0, 0), "ns", "",
        "denseGETRF on I - gamma J of a compliant run (copy included)");
    row("  cvlin Newton setup (Schur, 3x3 LU)", bench_newton(1, 0), "ns", "",
        "what compliant runs use (cvlin.h): structure check, S, ik_lu3_factor");
    row("  SUNLinSol_Dense 6x6 Newton solve", bench_newton(0, 1), "ns", "",
        "denseGETRS, once per Newton iteration (sts63-compliant: 11 per setup)");
    row("  cvlin Newton solve (Schur, 3x3 LU)", bench_newton(1, 1), "ns", "",
        "b2 - A21 b1, ik_lu3_solve, x1 = b1 + gamma x2");

    /* Inverse kinematics along the fixed preset's path. */
    row("  IK solve, Newton from prediction", bench_ik(mf, fixed, 0), "ns", "",
        "ik_solve_at, the fallback where the closed form does not apply: one step, two position updates, one 3x3 LU");
    row("  IK solve, closed form", bench_ik(mf, fixed, 1), "ns", "",
        "ik_solve_closed, as kinematic and compliant runs do: one update, no LU (HACKING)");

    /* Kinematic run: sts63-fixed. */
    v = bench_run(mf, fixed, 51, &n, &failed);
    snprintf(note, sizeof note, "%ld samples%s", n, failed ? ", run failed" : "");
    row("kinematic sample (sts63-fixed)", scaled(v, 1e9 / (double)n), "ns", "< 350", note);
    row("kinematic run (sts63-fixed)", scaled(v, 1e3), "ms", "", note);
    kin_sample = v.med * 1e9 / (double)n;

    /* The same preset, long: whole-run cost per sample (issue 17). */
    v = bench_long_run(mf, fixed, "0.00001", 0, 3, &n);
    snprintf(note, sizeof note, "%ld samples: run, summary, table (as evadyn run)", n);
    row("whole fixed run, per sample", scaled(v, 1e9 / (double)n), "ns", "", note);
    v = scaled(v, 1e9 / (double)n / kin_sample);
    row("  whole run / kinematic sample", v, "x", "< 1.5", "issue 17: within 1.5 x");
    v = bench_long_run(mf, fixed, "0.0001", 1, 3, &n);
    snprintf(note, sizeof note, "%ld samples, the CSV (44 numbers a row) to /dev/null", n);
    row("  the same with --csv, per sample", scaled(v, 1e9 / (double)n), "ns", "", note);

    /* Compliant run: sts63-compliant. */
    v = bench_run(mc, comp, 21, &n, &failed);
    snprintf(note, sizeof note, "%ld samples%s", n, failed ? ", run failed" : "");
    row("compliant sample (sts63-compliant)", scaled(v, 1e9 / (double)n), "ns", "", note);
    row("compliant run (sts63-compliant)", scaled(v, 1e3), "ms", "< 5", note);

    /* Sweep throughput: 50 x 50 radius by period of sts63-compliant. */
    {
        sweep_spec sp;
        sweep_result res;
        double t[3];
        int rep, reps = 3;
        long counts[SWEEP_NSTATUS] = {0}, k;
        memset(&sp, 0, sizeof sp);
        sp.base = comp;
        sp.model = mc;
        sp.nax = 2;
        snprintf(sp.ax[0].key, sizeof sp.ax[0].key, "trajectory.radius");
        sp.ax[0].from = 0.025;
        sp.ax[0].to = 0.15;
        sp.ax[0].n = 50;
        snprintf(sp.ax[1].key, sizeof sp.ax[1].key, "trajectory.period");
        sp.ax[1].from = 10;
        sp.ax[1].to = 40;
        sp.ax[1].n = 50;
        sp.jobs = (int)cores;
        sp.first = 0;
        sp.count = sweep_total(sp.ax, sp.nax);
        for (rep = 0; rep < reps; rep++) {
            if (sweep_run(&sp, &res, &d) != 0) {
                eva_diag_print(&d, stderr);
                return 1;
            }
            t[rep] = res.seconds;
            if (rep == reps - 1)
                for (k = 0; k < res.count; k++)
                    counts[sweep_status_index(res.cell[k].status)]++;
            sweep_result_free(&res);
        }
        v = summarise(t, reps, 1.0);
        snprintf(note, sizeof note,
                 "radius 0.025..0.15 m x period 10..40 s, %d jobs: %ld ok, %ld at limit, "
                 "%ld exceeded, %ld failed",
                 sp.jobs, counts[sweep_status_index(SWEEP_OK)],
                 counts[sweep_status_index(SWEEP_AT_LIMIT)],
                 counts[sweep_status_index(SWEEP_EXCEEDED)],
                 counts[sweep_status_index(SWEEP_FAILED)]);
        row("sweep 50x50 sts63-compliant, total", v, "s", "< 10", note);
        v.med = (double)sp.count / v.med;
        v.best = (double)sp.count / v.best;
        row("sweep 50x50 sts63-compliant, throughput", v, "cells/s", "", "issue 17: >= 1000 on 2 cores");
    }
    bench_cli_sweep(old_bin, new_bin, cores);

    /* Explorer edit-to-redraw: a radius edit, the re-run and the redraw of
     * every pane on an off-screen 120x40 xterm, for both presets. */
    {
        static const char *const presets[2] = {"presets/sts63-fixed.eva",
                                               "presets/sts63-compliant.eva"};
        int k;
        for (k = 0; k < 2; k++) {
            double t[MAX_REPS];
            int reps = 21;
            char name[96];
            if (explorer_bench_redraw(presets[k], "xterm-256color", 40, 120, reps, t) != 0 &&
                explorer_bench_redraw(presets[k], "xterm", 40, 120, reps, t) != 0)
                return 1;
            snprintf(name, sizeof name, "explorer edit-to-redraw (%s)", k ? "compliant" : "fixed");
            for (reps = 0; reps < 21; reps++)
                t[reps] *= 1e-3; /* ms -> s for summarise */
            row(name, summarise(t, 21, 1e3), "ms", "< 16",
                "set radius, re-run, redraw all panes (120x40, output to /dev/null)");
        }
    }
    free(m);
    free(mf);
    free(mc);
    free(fixed);
    free(comp);
    return 0;
}

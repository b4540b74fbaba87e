/* testutil.h — shared helpers for the unit tests (models built in code,
 * scenarios filled by hand, random numbers). */
#ifndef EVA_TESTUTIL_H
#define EVA_TESTUTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "model.h"
#include "scenario.h"
#include "sim.h"

/* Deterministic uniform numbers in [lo, hi). */
static inline double tu_rand(uint64_t *state, double lo, double hi)
{
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return lo + (hi - lo) * (double)(*state >> 11) / 9007199254740992.0;
}

/* Full name of key k for one element: joint.hip.KEY, segment.1.KEY, or the
 * plain section.KEY; *elem gets the element ("hip", "1", ""). */
static inline void tu_key_instance(const scn_key *k, char *buf, size_t n, const char **elem)
{
    scn_sec_kind kind = scn_sections[k->sec].kind;
    *elem = kind == SCN_NAMED ? "hip" : kind == SCN_INDEXED ? "1" : "";
    scn_key_name(k, kind == SCN_PLAIN ? NULL : *elem, buf, n);
}

/* Make sure the element a family key needs exists in s. */
static inline void tu_key_element(eva_scenario *s, const scn_key *k)
{
    const char *elem;
    char key[160], val[EVA_PATH_MAX];
    tu_key_instance(k, key, sizeof key, &elem);
    if (scn_sections[k->sec].kind != SCN_PLAIN && scn_get(s, key, val, sizeof val) != 0)
        assert_true(scn_add(s, k->sec, elem, NULL) >= 0);
}

/* The scenario compiled against m (scn_compile) and run on the task
 * (sim_run_task on the run data sd, NULL: fresh run data), as the front
 * ends do: for tests that state a scenario. EVA_OUTCOME_INVALID with diag
 * when it does not compile. The task lives for the call only. */
static inline eva_outcome tu_run_data(sim_data *sd, const eva_model *m, const eva_scenario *s,
                                      eva_result *r, eva_diag *d, sim_stop_fn stop,
                                      void *user)
{
    eva_task *t = malloc(sizeof *t); /* too large for the stack */
    eva_outcome rc = EVA_OUTCOME_INVALID;
    assert_non_null(t);
    if (scn_compile(s, m, t, d) == 0)
        rc = sim_run_task(sd, m, t, r, d, stop, user);
    free(t);
    return rc;
}

static inline eva_outcome tu_run(const eva_model *m, const eva_scenario *s, eva_result *r,
                                 eva_diag *d)
{
    return tu_run_data(NULL, m, s, r, d, NULL, NULL);
}

/* scn_compile, then sim_check (0 or -1 with diag). */
static inline int tu_check(const eva_model *m, const eva_scenario *s, eva_diag *d)
{
    eva_task *t = malloc(sizeof *t);
    int rc = -1;
    assert_non_null(t);
    if (scn_compile(s, m, t, d) == 0)
        rc = sim_check(m, t, d);
    free(t);
    return rc;
}

/* scn_compile, then sim_sample_count (-1 with diag when either fails). */
static inline long tu_sample_count(const eva_model *m, const eva_scenario *s, double *duration,
                                   eva_diag *d)
{
    eva_task *t = malloc(sizeof *t);
    long n = -1;
    assert_non_null(t);
    if (scn_compile(s, m, t, d) == 0)
        n = sim_sample_count(NULL, t, duration, d);
    free(t);
    return n;
}

/* Assert |a - b| <= tol with a readable message. */
#define assert_close(a, b, tol)                                                          \
    do {                                                                                 \
        double a_ = (a), b_ = (b), t_ = (tol);                                           \
        if (!(fabs(a_ - b_) <= t_))                                                      \
            fail_msg("%s = %.15g, %s = %.15g, differ by %.3g > %.3g", #a, a_, #b, b_,     \
                     fabs(a_ - b_), t_);                                                 \
    } while (0)

/* A vertical link hanging from its joint: c.m. `a` below the joint, the
 * next joint `l` below the joint. */
static inline int tu_add_link(eva_model *m, const char *name, int parent, double parent_l,
                              double parent_a, double mass, double izz, double a)
{
    double btj[2] = {0.0, a};
    double itj[2] = {0.0, parent >= 0 ? -(parent_l - parent_a) : 0.0};
    return eva_model_add_body(m, name, parent, EVA_JOINT_PIN, mass, izz, btj, itj, NULL);
}

/* Scenario with one joint per model coordinate, all fixed at 0, no limits,
 * a circle of radius r and period T, step dt. */
static inline void tu_scenario(eva_scenario *s, const eva_model *m, const char *endpoint,
                               double r, double T, double dt)
{
    int i;
    scn_defaults(s);
    snprintf(s->name, sizeof s->name, "test");
    snprintf(s->endpoint, sizeof s->endpoint, "%s", endpoint);
    s->traj.radius = r;
    s->traj.period = T;
    s->traj.revolutions = 1;
    s->step = dt;
    s->njoint = m->nq;
    for (i = 0; i < m->nq; i++) {
        eva_joint_cfg *j = &s->joint[i];
        memset(j, 0, sizeof *j);
        snprintf(j->name, sizeof j->name, "%s", m->body[m->q_body[i]].name);
        snprintf(j->body, sizeof j->body, "%s", m->body[m->q_body[i]].name);
        j->mode = EVA_MODE_FIXED;
    }
}

/* Null vector of a 3x4 matrix A by signed 3x3 minors (the generalised
 * cross product): A n = 0. */
static inline void tu_null_vector(const double A[3][4], double n[4])
{
    int c;
    for (c = 0; c < 4; c++) {
        double M[3][3];
        int i, j, k;
        for (i = 0; i < 3; i++)
            for (j = 0, k = 0; j < 4; j++)
                if (j != c)
                    M[i][k++] = A[i][j];
        n[c] = ((c % 2) ? -1 : 1) *
               (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]));
    }
}

/* Everything written to a stream so far, as a malloc'd string; closes it. */
static inline char *tu_slurp_stream(FILE *f)
{
    long len;
    char *buf;
    assert_int_equal(fflush(f), 0);
    len = ftell(f);
    assert_true(len >= 0);
    buf = malloc((size_t)len + 1);
    assert_non_null(buf);
    rewind(f);
    assert_int_equal(fread(buf, 1, (size_t)len, f), (size_t)len);
    buf[len] = '\0';
    fclose(f);
    return buf;
}

/* A file's contents as a malloc'd string; NULL when it cannot be opened. */
static inline char *tu_slurp(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    assert_int_equal(fseek(fp, 0, SEEK_END), 0);
    return tu_slurp_stream(fp);
}

/* Free a result whose arrays were each malloc'd by the test (a fixture
 * built by hand, not by sim_run_task). */
static inline void tu_free_result(eva_result *r)
{
    free(r->t);
    free(r->q);
    free(r->qd);
    free(r->qdd);
    free(r->tau);
    free(r->pose);
    free(r->target);
}

#endif

/* explorer.c — the explorer's entry point and state: load, run, hand the
 * main view to the event loop (explorer_view.c), re-run after every edit,
 * messages, and restore the terminal on every way out. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <curses.h>
#include <langinfo.h>
#include <locale.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "load.h"
#include "text.h"

void xp_msg(xp_state *st, xp_role role, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(st->msg.text, sizeof st->msg.text, fmt, ap);
    va_end(ap);
    st->msg.role = role;
    xlg_add(&st->log, (double)time(NULL), role, st->msg.text);
}

void xp_clamp_view(xp_state *st)
{
    const eva_result *r = xp_result(st);
    int nj = xp_nrows(st);
    if (st->joint >= nj)
        st->joint = nj > 0 ? nj - 1 : 0;
    if (st->joint < 0)
        st->joint = 0;
    if (r && r->n > 0) {
        if (st->cursor_t > r->t[r->n - 1])
            st->cursor_t = r->t[r->n - 1];
        if (st->cursor_t < 0)
            st->cursor_t = 0;
    }
}

void xp_redraw(xp_state *st, int flags)
{
    xm_view.draw(st, flags);
    refresh();
}

const eva_result *xp_result(const xp_state *st)
{
    return st->ses->have_result ? &st->ses->res : NULL;
}

/* ---- joint rows ------------------------------------------------------------ */

int xp_nrows(const xp_state *st)
{
    return st->ses->loaded ? st->ses->task.nq : 0;
}

int xp_row_coord(const xp_state *st, int row)
{
    const eva_task *t = &st->ses->task;
    int nj = st->ses->scn.njoint, r, k;
    if (row < 0 || row >= xp_nrows(st))
        return -1;
    for (r = 0, k = row - nj; r < t->nq; r++) {
        int sj = t->joint[r].scn_joint;
        if (row < nj ? sj == row : sj < 0 && k-- == 0)
            return r;
    }
    return -1;
}

const eva_joint_cfg *xp_row_cfg(const xp_state *st, int row)
{
    return row >= 0 && row < st->ses->scn.njoint && row < xp_nrows(st) ? &st->ses->scn.joint[row]
                                                                        : NULL;
}

const char *xp_row_name(const xp_state *st, int row)
{
    int r = xp_row_coord(st, row);
    return r >= 0 ? st->ses->task.joint[r].name : "";
}

int xp_row_res(const xp_state *st, int row)
{
    const eva_session *s = st->ses;
    const char *name = xp_row_name(st, row);
    int r;
    if (!s->have_result || !name[0])
        return -1;
    for (r = 0; r < s->res_task.nq && r < s->res.nq; r++)
        if (strcmp(s->res_task.joint[r].name, name) == 0)
            return r;
    return -1;
}

int xp_res_row(const xp_state *st, int res_coord)
{
    int row;
    for (row = 0; row < xp_nrows(st); row++)
        if (xp_row_res(st, row) == res_coord)
            return row;
    return -1;
}

const eva_task_joint *xp_row_shown(const xp_state *st, int row)
{
    const eva_session *s = st->ses;
    int r;
    if (s->have_result)
        return (r = xp_row_res(st, row)) >= 0 ? &s->res_task.joint[r] : NULL;
    return (r = xp_row_coord(st, row)) >= 0 ? &s->task.joint[r] : NULL;
}

int xp_cursor_sample(const xp_state *st)
{
    const eva_result *r = xp_result(st);
    int lo = 0, hi;
    if (!r || r->n <= 0)
        return -1;
    hi = r->n - 1;
    if (st->cursor_t <= r->t[0])
        return 0;
    if (st->cursor_t >= r->t[hi])
        return hi;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (r->t[mid] <= st->cursor_t)
            lo = mid;
        else
            hi = mid;
    }
    return st->cursor_t - r->t[lo] <= r->t[hi] - st->cursor_t ? lo : hi;
}

/* Asked every 50 ms of a run: a key press or a signal stops it. The key
 * is put back, so that it then does what it always does (type-ahead is
 * not lost); the main loop handles the signal. */
static int stop_run(void *user)
{
    xp_state *st = user;
    int key;
    if (xt_signal_pending())
        return 1;
    timeout(0);
    if (xt_getkey(&key) == 0 && key != XK(KEY_RESIZE)) {
        xt_ungetkey(key);
        st->run_stopped = 1;
        return 1;
    }
    return 0;
}

int xp_rerun(xp_state *st)
{
    eva_diag d;
    if (!st->lay.too_small && st->lay.status.w > 0) {
        xt_fill(st->lay.status.y, 0, st->lay.status.w, XR_WARN);
        xt_put(st->lay.status.y, 0, st->lay.status.w, XR_WARN, " running... (any key stops)");
        refresh();
    }
    st->run_stopped = 0;
    ses_run(st->ses, &d); /* outcome and error live in the session */
    if (st->run_stopped)
        xp_msg(st, XR_WARN, "run stopped by a key at t = %.3g s (the samples so far are shown); "
                            ":run runs it to the end",
               st->ses->res.n > 0 ? st->ses->res.t[st->ses->res.n - 1] : 0.0);
    xp_clamp_view(st);
    return XD_ALL;
}

/* After load, undo, redo or a command: re-set the view if a new scenario
 * was loaded, and re-run when the scenario changed. */
int xp_after_session_change(xp_state *st)
{
    eva_session *s = st->ses;
    int flags = XD_ALL;
    if (s->load_gen != st->seen_load) {
        st->seen_load = s->load_gen;
        st->save_confirmed = 0;
        st->joint = 0;
        st->cursor_t = 0;
        st->play.playing = 0;
        memset(&st->segv, 0, sizeof st->segv); /* another scenario's segments */
        flags |= XD_LAYOUT; /* the joint count may differ */
    }
    if (s->loaded && (s->run_state == EVA_OUTCOME_NONE || s->run_gen != s->gen))
        flags |= xp_rerun(st);
    xp_clamp_view(st);
    return flags;
}

/* The body of a pin without a section whose name (row name) is not its
 * body's ("b_2" beside a joint of the file named "b"); NULL otherwise. A set
 * of joint.NAME.KEY must then name the body too. */
static const char *renamed_pin_body(const xp_state *st, const char *key)
{
    const eva_model *m = &st->ses->model;
    int row;
    if (strncmp(key, "joint.", 6) != 0)
        return NULL;
    for (row = 0; row < xp_nrows(st); row++) {
        const char *nm = xp_row_name(st, row), *body;
        size_t len = strlen(nm);
        int r;
        if (xp_row_cfg(st, row) || strncmp(key + 6, nm, len) != 0 || key[6 + len] != '.')
            continue;
        r = xp_row_coord(st, row);
        body = r >= 0 ? m->body[m->q_body[r]].name : NULL;
        return body && strcmp(body, nm) != 0 ? body : NULL;
    }
    return NULL;
}

/* ses_set, or for a renamed pin the body and the key in one edit. */
static int set_key(xp_state *st, const char *key, const char *value, eva_diag *d)
{
    const char *body = renamed_pin_body(st, key);
    eva_scenario *c;
    char bkey[EVA_NAME_MAX + 16];
    int rc;
    if (!body)
        return ses_set(st->ses, key, value, d);
    c = malloc(sizeof *c);
    if (!c)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    *c = st->ses->scn;
    snprintf(bkey, sizeof bkey, "%.*s.body", (int)(strrchr(key, '.') - key), key);
    rc = scn_set(c, bkey, body, d) != 0 || scn_set(c, key, value, d) != 0
             ? -1 : ses_replace(st->ses, c, d);
    free(c);
    return rc;
}

int xp_apply_set(xp_state *st, const char *key, const char *value)
{
    eva_diag d;
    char b[700], sel[EVA_NAME_MAX];
    int flags, row;
    snprintf(sel, sizeof sel, "%s", xp_row_name(st, st->joint));
    if (set_key(st, key, value, &d) != 0) {
        eva_diag_format(&d, b, sizeof b);
        xp_msg(st, XR_ERROR, "%s", b);
        return XD_STATUS;
    }
    xp_msg(st, XR_NORMAL, "%s = %s", key, value[0] ? value : "(none)");
    flags = xp_after_session_change(st);
    for (row = 0; sel[0] && row < xp_nrows(st); row++)
        if (strcmp(xp_row_name(st, row), sel) == 0) {
            st->joint = row; /* a pin given a section moves among the file's joints */
            break;
        }
    return flags;
}

/* First word of a command line. */
static void first_word(const char *line, char *w, size_t n)
{
    size_t i = 0;
    while (*line == ' ' || *line == '\t')
        line++;
    while (line[i] && line[i] != ' ' && line[i] != '\t' && i + 1 < n) {
        w[i] = line[i];
        i++;
    }
    w[i] = '\0';
}

int xp_run_command(xp_state *st, const char *line)
{
    eva_session *s = st->ses;
    char word[32], b[700];
    char *out = NULL;
    size_t outlen = 0;
    FILE *mem;
    eva_diag d;
    int rc, flags;
    first_word(line, word, sizeof word);
    if (!word[0])
        return 0;
    if (strcmp(word, "q") == 0 || strcmp(word, "quit") == 0) {
        return xv_dispatch(st, &xm_view, 'q');
    }
    if (strcmp(word, "q!") == 0)
        return XD_QUIT;
    mem = open_memstream(&out, &outlen);
    if (!mem) {
        xp_msg(st, XR_ERROR, "out of memory");
        return XD_STATUS;
    }
    rc = ses_command(s, line, mem, &d);
    fclose(mem);
    flags = xp_after_session_change(st);
    if (rc < 0) {
        eva_diag_format(&d, b, sizeof b);
        xp_msg(st, XR_ERROR, "%s", b);
    } else {
        const char *nl = out ? strchr(out, '\n') : NULL;
        int multi = nl && nl[1];
        if (out && outlen > 0 && multi) {
            char title[300];
            snprintf(title, sizeof title, ":%s", line);
            xpg_pager(st, title, out, 0);
            flags |= XD_LAYOUT;
            xp_msg(st, XR_NORMAL, "done: %s", line);
        } else if (out && outlen > 0) {
            xp_msg(st, rc > 0 ? XR_WARN : XR_NORMAL, "%.*s", (int)(nl ? nl - out : (long)outlen),
                   out);
        } else if (strcmp(word, "save") == 0) {
            const char *arg = line + strspn(line, " \t") + 4;
            arg += strspn(arg, " \t");
            xp_msg(st, XR_OK, "saved to %s", *arg ? arg : s->path);
        } else {
            xp_msg(st, XR_NORMAL, "done: %s", line);
        }
    }
    free(out);
    return flags;
}

/* Ended by a signal: keep unsaved edits in the recovery file (no lost work),
 * restore the terminal, say where they went, and die by the same signal. */
_Noreturn void xp_die_by_signal(xp_state *st, int sig)
{
    char rec[EVA_PATH_MAX + 16];
    int dirty = ses_dirty(st->ses) && st->ses->path[0], kept = 0;
    eva_diag d;
    if (dirty)
        kept = ses_save_recovery(st->ses, rec, sizeof rec, &d) == 0;
    xt_restore();
    if (kept) {
        fprintf(stderr, "evadyn: unsaved edits written to ");
        eva_print_escaped(stderr, rec);
        fputc('\n', stderr);
    } else if (dirty) {
        char why[EVA_PATH_MAX + 600];
        eva_diag_format(&d, why, sizeof why);
        fprintf(stderr, "evadyn: unsaved edits could not be kept: ");
        eva_print_escaped(stderr, why);
        fputc('\n', stderr);
    }
    signal(sig, SIG_DFL);
    raise(sig);
    _exit(128 + sig);
}

/* <scenario basename without .eva>.EXT in the current directory */
void xp_export_name(const xp_state *st, const char *ext, char *buf, size_t n)
{
    char tmp[EVA_PATH_MAX];
    const char *base;
    char *dot;
    snprintf(tmp, sizeof tmp, "%s", st->ses->path);
    base = strrchr(tmp, '/');
    base = base ? base + 1 : tmp;
    snprintf(buf, n, "%s", base[0] ? base : "evadyn");
    dot = strrchr(buf, '.');
    if (dot && dot != buf)
        *dot = '\0';
    if (strlen(buf) + strlen(ext) + 1 < n)
        strcat(buf, ext);
}

/* A recovery file left by a session that was killed: say how to restore it. */
static int note_recovery(xp_state *st)
{
    char rec[EVA_PATH_MAX + 16];
    struct stat rs, ss;
    ses_recovery_path(st->ses->path, rec, sizeof rec);
    if (stat(rec, &rs) != 0)
        return 0;
    if (stat(st->ses->path, &ss) == 0 && ss.st_mtime > rs.st_mtime)
        return 0; /* saved since */
    xp_msg(st, XR_WARN,
           "unsaved edits of an earlier session are in %s: restore with :load %s then "
           ":save %s",
           rec, rec, st->ses->path);
    return 1;
}

xp_state *xp_state_new(const char *scenario_path, int utf8)
{
    xp_state *st = calloc(1, sizeof *st);
    eva_diag d;
    if (!st || !(st->ses = ses_new())) {
        free(st);
        fprintf(stderr, "evadyn: out of memory\n");
        return NULL;
    }
    if (ses_load(st->ses, scenario_path, &d) != 0) {
        eva_diag_print(&d, stderr);
        ses_free(st->ses);
        free(st);
        return NULL;
    }
    st->utf8 = utf8;
    st->play.speed = 1.0;
    st->par.row = xpp_first_row(&st->ses->scn);
    st->seen_load = st->ses->load_gen;
    ses_run(st->ses, &d); /* outcome and error live in the session */
    return st;
}

void xp_state_free(xp_state *st)
{
    xc_free(&st->trace.cv);
    xc_free(&st->fig.cv);
    xb_clear(&st->base);
    xs_free(st);
    ses_free(st->ses);
    free(st);
}

int explorer_main(const char *scenario_path, const char *argv0)
{
    xp_state *st;
    char path[EVA_PATH_MAX];
    const char *cs;
    int recovered;

    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        fprintf(stderr, "evadyn: the explorer needs a terminal; use 'evadyn run' for headless "
                        "runs\n");
        return EVA_EXIT_INPUT;
    }
    setlocale(LC_ALL, "");
    setlocale(LC_NUMERIC, "C"); /* scenario numbers are always written with '.' */
    if (!scenario_path) {
        if (eva_default_scenario(argv0, "sts63-compliant.eva", path, sizeof path) != 0) {
            fprintf(stderr, "evadyn: no scenario given and the default sts63-compliant.eva "
                            "was not found; give a scenario file\n");
            return EVA_EXIT_INPUT;
        }
        scenario_path = path;
    }
    cs = nl_langinfo(CODESET);
    st = xp_state_new(scenario_path, cs && (strcmp(cs, "UTF-8") == 0 || strcmp(cs, "utf8") == 0));
    if (!st)
        return EVA_EXIT_INPUT;
    snprintf(st->argv0, sizeof st->argv0, "%s", argv0 ? argv0 : "evadyn");
    /* start on the first joint past a limit, the interesting one */
    if (st->ses->have_result) {
        int j;
        for (j = 0; j < st->ses->sum.nq; j++)
            if ((st->ses->sum.joint[j].angle_exceeded || st->ses->sum.joint[j].torque_exceeded) &&
                xp_res_row(st, j) >= 0) {
                st->joint = xp_res_row(st, j);
                break;
            }
    }

    recovered = note_recovery(st);
    xt_install_signals();
    if (xt_init(st) != 0) {
        xp_state_free(st);
        return EVA_EXIT_INPUT;
    }
    /* The restore notice is longer than a status line: open it word-wrapped
     * in the `e` pager first (q returns to the main view). */
    if (recovered)
        xt_ungetkey('e');
    /* From now on a key press stops a run that takes long. */
    ses_set_stop(st->ses, stop_run, st);
    xv_run(st, &xm_view); /* until q (signals end the process on their own path) */
    xt_restore();
    xp_state_free(st);
    return 0;
}

int explorer_bench_redraw(const char *scenario_path, const char *type, int lines, int cols,
                          int reps, double *ms)
{
    xp_state *st;
    FILE *out, *in;
    int i, rc = 0;

    /* Stage 1: a session and a result, as explorer_main has them. */
    st = xp_state_new(scenario_path, 1);
    if (!st)
        return -1;

    /* Stage 2: a curses screen whose output goes nowhere, at a fixed size. */
    out = fopen("/dev/null", "w");
    in = fopen("/dev/null", "r");
    if (!out || !in || xt_init_on(st, type, out, in) != 0) {
        if (out)
            fclose(out);
        if (in)
            fclose(in);
        xp_state_free(st);
        return -1;
    }
    resizeterm(lines, cols);
    xp_redraw(st, XD_LAYOUT);

    /* Stage 3: edit, re-run, redraw — what one key press costs. */
    for (i = 0; i < reps; i++) {
        double t0 = txt_clock_s();
        int flags;
        flags = xp_apply_set(st, "trajectory.radius", i % 2 ? "0.075" : "0.08");
        xp_redraw(st, flags);
        ms[i] = 1e3 * (txt_clock_s() - t0);
        if (st->ses->run_state == EVA_OUTCOME_INVALID)
            rc = -1;
    }
    xt_restore();
    fclose(out);
    fclose(in);
    xp_state_free(st);
    return rc;
}

/* session.h — one working session over a scenario: load, set, run, undo,
 * redo, save, export. Shared by `evadyn script` (SPEC §7, cli_script.c)
 * and the explorer
 * (SPEC §6), so everything the explorer's keys do can be tested headless.
 *
 * The session owns the scenario value, its source text (for a
 * comment-preserving save), the model (const to everything else), and the
 * last result with its summary. Edits go through ses_set(): the key is set on
 * a copy, the model is re-read when the edit changed the model file or the
 * joints, and only when all of that succeeds does the copy become the
 * scenario and go on the undo history. A failed edit leaves the session as it
 * was.
 *
 * Runs: ses_run() runs into a scratch result and keeps it when the run
 * completed or failed numerically (the partial samples and the failure are
 * then what is shown); when the scenario cannot run at all (bad input, e.g.
 * fewer than three driven joints) the last good result, with the scenario and
 * model it belongs to, stays, and run_err says why.
 *
 * The struct is public so the explorer can read it without accessor noise;
 * outside session.c its fields are read-only — change them through ses_*.
 */
#ifndef EVA_SESSION_H
#define EVA_SESSION_H

#include <stdio.h>
#include "diag.h"
#include "evadyn.h"
#include "model.h"
#include "report.h"
#include "scenario.h"
#include "sim.h"
#include "summary.h"

#define SES_HISTORY 200            /* scenario states kept for undo/redo */


typedef struct {
    int loaded;                  /* 1 once a scenario is loaded */
    char path[EVA_PATH_MAX];     /* scenario file the session was loaded from */
    char *text;                  /* its source text (malloc'd), NULL if none */
    eva_scenario scn;            /* current scenario as written (resolved against model:
                                  * valid on it, but left in file order) */
    eva_model model;             /* model of the current scenario */
    eva_task task;               /* its joints compiled on model (scn_compile_joints):
                                  * coordinate of each joint, the pins without a section */
    unsigned long gen;           /* bumped on every change of scn (set, undo, redo, load) */
    unsigned long load_gen;      /* bumped on every successful load */
    unsigned long next_gen;      /* last generation number handed out */

    /* history: hist[0..hcount-1], scn == hist[hpos] */
    eva_scenario *hist;          /* SES_HISTORY entries (malloc'd) */
    unsigned long *hgen;         /* gen of each history entry (malloc'd) */
    int hcount;                  /* states stored */
    int hpos;                    /* index of the current state */
    int saved_pos;               /* index of the state last saved to path, -1 if none */

    /* the result shown: res/sum belong to res_scn on res_model */
    int have_result;             /* 1 when res/sum hold a run (complete or partial) */
    eva_result res;              /* last kept result */
    eva_summary sum;             /* its summary */
    eva_scenario res_scn;        /* scenario of res */
    eva_model res_model;         /* model of res */
    eva_task res_task;           /* res_scn compiled on res_model: what res is read with
                                  * (names, modes, limits of coordinate i) */
    eva_inputs res_inputs;       /* what res's outputs echo of res_scn */
    unsigned long res_gen;       /* gen of res_scn, 0 when none */
    unsigned long res_serial;    /* bumped every time a result is kept */
    eva_result work;             /* scratch result the next run writes */
    eva_task run_task;           /* scn compiled for the next run (scratch; res_task
                                  * when its result is kept) */
    sim_data *sd;                /* run data reused by every run (sim_run_task) */

    eva_outcome run_state;       /* outcome of the last run attempt: NONE, OK, FAILED
                                  * (partial result kept) or INVALID (run_err says why) */
    unsigned long run_gen;       /* gen the last run attempt was for */
    double run_ms;               /* ms, wall-clock time of the last run attempt */
    eva_diag run_err;            /* why the last run could not start (EVA_OUTCOME_INVALID) */
    eva_diag err;                /* last error of any operation */
    sim_stop_fn stop;            /* asked during runs whether to stop (NULL: never) */
    void *stop_user;             /* its argument */
    char protect[EVA_PATH_MAX];  /* another input no export or save may overwrite (the
                                  * script being read), "" none */
} eva_session;

/* Allocate an empty session (nothing loaded). NULL when out of memory. */
eva_session *ses_new(void);

/* Release everything. NULL is allowed. */
void ses_free(eva_session *s);

/* Load a scenario file and its model (eva_load). On success the history
 * starts afresh and the result is dropped; on failure the session is
 * unchanged. Returns 0 or -1 with diag. */
int ses_load(eva_session *s, const char *path, eva_diag *d);

/* Set one key (scn_set syntax, "joint.NAME.key" for joints). Re-reads the
 * model when model.file or the joints changed. On error nothing changes.
 * Pushes the previous state on the undo history. Does not run. Returns 0 or
 * -1 with diag. */
int ses_set(eva_session *s, const char *key, const char *value, eva_diag *d);

/* Replace the scenario by `next` in one edit (several keys or sections at
 * once: the explorer's segment list adds, deletes and reorders segments
 * so). Checked like ses_set (model re-read when needed, resolved); on
 * error nothing changes. One undo step. Does not run. 0 or -1 with diag. */
int ses_replace(eva_session *s, const eva_scenario *next, eva_diag *d);

/* Run the current scenario (scn_compile, sim_run_task, sum_compute). Returns 0 completed, 1
 * failed numerically (result kept, d holds "simulation failed at t=...: ..."),
 * -1 could not start (d set, last good result kept). */
int ses_run(eva_session *s, eva_diag *d);

/* Let `stop(user)` end runs early (the explorer: a key press); NULL for
 * runs to the end. A stopped run is a failed one with its samples kept. */
void ses_set_stop(eva_session *s, sim_stop_fn stop, void *user);

/* Run when the scenario changed since the last run attempt, or never ran;
 * otherwise report the outcome of that attempt again. Same returns. */
int ses_ensure_run(eva_session *s, eva_diag *d);

/* 1 when the current scenario has a result that belongs to it. */
int ses_result_current(const eva_session *s);

/* Undo / redo one edit. Return 0, or -1 with diag when there is nothing to
 * undo / redo (or the model of that state cannot be re-read). */
int ses_undo(eva_session *s, eva_diag *d);
int ses_redo(eva_session *s, eva_diag *d);
int ses_can_undo(const eva_session *s);
int ses_can_redo(const eva_session *s);

/* 1 when the scenario differs from what was loaded or last saved to path. */
int ses_dirty(const eva_session *s);

/* Where unsaved edits of the scenario file `path` are kept when the
 * explorer is ended by a signal: "PATH.recover". */
void ses_recovery_path(const char *path, char *buf, size_t n);

/* Keep unsaved edits when the explorer is ended by a signal: in the
 * recovery file beside the scenario, else (read-only directory, long name)
 * in $XDG_STATE_HOME/evadyn/NAME.recover (~/.local/state/evadyn/ without
 * it). Returns 0 with the file in where, or -1 with diag. */
int ses_save_recovery(eva_session *s, char *where, size_t n, eva_diag *d);

/* Save the scenario (comment-preserving). path NULL or "" = the session's
 * own path (clears the dirty flag); another path writes a copy there and
 * the session keeps its own path (never over the model file or a
 * ses_protect file). Returns 0 or -1 with diag. */
int ses_save(eva_session *s, const char *path, eva_diag *d);

/* Name one more input that exports and saves must not overwrite (the
 * scenario, its model file are always kept; this adds e.g. the script
 * file). */
void ses_protect(eva_session *s, const char *path);

/* What the reports read of the result shown (res, sum, res_scn, res_model). */
eva_report_in ses_report_in(const eva_session *s);

/* Export the current scenario's result (running first if needed) with
 * report_write_file; "-" writes to stdout. Returns 0 (or 1 when the run
 * failed numerically and the partial result was written) or -1 with diag. */
int ses_export(eva_session *s, eva_report_kind kind, const char *path, eva_diag *d);

/* Same, to an open stream (gnuplot's target names the PNG beside it). */
int ses_export_stream(eva_session *s, eva_report_kind kind, const char *target, FILE *out,
                      eva_diag *d);

/* One scripted-session command (SPEC §7):
 *   load FILE | set KEY VALUE | set KEY=VALUE | get KEY | run | table |
 *   csv FILE|- | json FILE|- | gnuplot FILE | mot FILE|- | sto FILE|- | report FILE|- |
 *   save [FILE] | undo | redo | help
 * Blank lines and lines starting with '#' do nothing; " #" starts a trailing
 * comment. Output (table, get, run status, "-" exports, help) goes to out.
 * Commands that need a result run the simulation first when the scenario
 * changed since the last run. Returns 0 ok, 1 the command ran a simulation
 * that failed numerically (d holds the failure; output was still written),
 * -1 error (d set; file/line are the inner file's, if any). */
int ses_command(eva_session *s, const char *line, FILE *out, eva_diag *d);

/* Help text of the scripted-session commands, one command a line. */
extern const char ses_help_text[];

/* One command line as ses_command reads it, split in place. */
#define SES_KEY_MAX 256            /* bytes of a key in "set KEY VALUE", with NUL */
typedef struct {
    char *cmd;      /* the command word; "" for a blank or comment-only line */
    char *arg;      /* what follows it, trimmed, one pair of quotes removed */
    char *key;      /* set: the key (NULL for other commands) */
    char *value;    /* set: the value, trimmed and unquoted ("" for KEY=) */
} ses_tokens;

/* Split buf (at most EVA_LINE_MAX characters; modified): the comment
 * dropped ('#' at the start or after a blank), the command word, its
 * argument, and for set the key and value. Returns 0, or -1 with diag for
 * a malformed set. The scripted session (`evadyn script` is cli_script.c)
 * and the fuzz harness both read lines through this. */
int ses_tokenize(char *buf, ses_tokens *t, eva_diag *d);

/* Wall-clock milliseconds (monotonic), for run timing. */
double ses_now_ms(void);

#endif

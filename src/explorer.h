/* explorer.h — the interactive ncurses explorer (SPEC §6).
 *
 * Public: explorer_main(). The section under EVA_EXPLORER_INTERNAL is shared
 * by the explorer's own modules only (explorer*.c, htop style):
 *   explorer.c         entry point, main loop, edits and re-runs, messages
 *   explorer_term.c    terminal set-up/restore, signals, colour roles, text output
 *   explorer_draw.c    layout, panes (parameters, limit table, trace, figure)
 *   explorer_keys.c    the key table, its handlers, line editor, prompts, pager
 *   explorer_params.c  the editable parameter rows
 *   explorer_sweep.c   the sweep view: map of the feasible region over marked keys
 */
#ifndef EVA_EXPLORER_H
#define EVA_EXPLORER_H

/* Open the scenario (NULL: the default sts63-compliant preset, looked up
 * from argv0) in the explorer. Returns an exit status: 0 after a normal
 * quit, 2 when stdin/stdout is not a terminal or the scenario cannot be
 * loaded. SIGINT/SIGTERM/SIGHUP restore the terminal and then end the
 * process with that signal. */
int explorer_main(const char *scenario_path, const char *argv0);

/* Off-screen timing for `make bench`: open the scenario on a terminal of
 * `type` (e.g. "xterm-256color") and lines x cols that writes to /dev/null,
 * then `reps` times change trajectory.radius between two values and redraw,
 * as a key press would. ms[i] receives each edit-to-redraw time (ms).
 * Returns 0, or -1 with a message on stderr. */
int explorer_bench_redraw(const char *scenario_path, const char *type, int lines, int cols,
                          int reps, double *ms);

#ifdef EVA_EXPLORER_INTERNAL

#include <stddef.h>
#include <stdio.h>
#include "session.h"
#include "sweep.h"

#define XP_MIN_COLS 80
#define XP_MIN_LINES 24

/* A key code from get_wch: characters as themselves, function keys
 * (KEY_UP, ...) offset beyond Unicode so the two never collide. */
#define XK(k) ((k) + 0x110000)
#define XK_CTRL(c) ((c) & 0x1f)

/* Semantic colour roles; explorer_term.c maps them to colour pairs or, for
 * monochrome terminals and NO_COLOR, to plain attributes. */
typedef enum {
    XR_NORMAL, XR_HEADER, XR_TITLE, XR_TITLE_FOCUS, XR_SELECTED, XR_OK, XR_WARN,
    XR_EXCEEDED, XR_DIM, XR_DATA, XR_LIMIT, XR_CURSOR, XR_FIGURE, XR_JOINT,
    XR_PAYLOAD, XR_PATH, XR_ERROR, XR_KEY, XR_EDIT,
    XR_NROLES
} xp_role;

/* Redraw flags a handler returns. */
enum {
    XD_HEADER = 1 << 0,
    XD_PARAMS = 1 << 1,
    XD_TABLE = 1 << 2,
    XD_TRACE = 1 << 3,
    XD_FIGURE = 1 << 4,
    XD_STATUS = 1 << 5,
    XD_ALL = (1 << 6) - 1,
    XD_LAYOUT = 1 << 6,   /* recompute the layout and clear the screen */
    XD_QUIT = 1 << 7      /* leave the main loop */
};

/* Focusable panes, in Tab order. */
enum { XP_PANE_PARAMS, XP_PANE_TABLE, XP_PANE_TRACE, XP_NPANES };

/* Trace quantities, in `t` order. */
enum { XQ_TORQUE, XQ_ANGLE, XQ_VELOCITY, XQ_ACCEL, XQ_N };

typedef struct {
    int y, x, h, w;                  /* cells; h or w 0 when hidden */
} xp_rect;

typedef struct {
    int lines, cols;                 /* terminal size it was computed for */
    int nq;                          /* joints it was computed for */
    int too_small;                   /* below XP_MIN_COLS x XP_MIN_LINES */
    xp_rect header, params, table, trace, figure, status;
} xp_layout;

/* A dot canvas: braille cells (2x4 dots) when UTF-8, else one dot a cell. */
typedef struct {
    int cw, ch;                      /* cells */
    int dw, dh;                      /* dots */
    int sx, sy;                      /* dots per cell: 2x4 braille, 1x1 ASCII */
    size_t cap;                      /* cells allocated */
    unsigned char *bits;             /* [cw*ch] braille dot bits */
    unsigned char *role;             /* [cw*ch] xp_role of the cell (highest wins) */
} xp_canvas;

typedef struct {
    eva_session *ses;                /* the session (owns scenario, model, result) */
    char argv0[EVA_PATH_MAX];        /* for messages */
    xp_layout lay;                   /* current pane rectangles */
    int utf8;                        /* locale is UTF-8: braille and box drawing */
    int colour;                      /* colour roles in use (else monochrome) */
    int focus;                       /* XP_PANE_* */
    int param_row;                   /* selected parameter row */
    int param_top;                   /* first parameter row shown (scrolling) */
    int joint;                       /* selected joint (model coordinate) */
    int qty;                         /* XQ_* shown in the trace */
    double cursor_t;                 /* s, time under the cursor */
    int playing;                     /* animation running */
    double speed;                    /* playback speed, x real time */
    double last_tick;                /* ms, last animation step */
    int save_confirmed;              /* the user agreed to overwrite the opened file */
    unsigned long seen_load;         /* session load_gen the view was set up for */
    char msg[600];                   /* transient status message */
    xp_role msg_role;                /* its role */
    char cmd_hist[16][256];          /* ':' command history, newest last */
    int ncmd_hist;                   /* entries used */
    xp_canvas trace_cv, fig_cv;      /* canvases, sized by the layout */
    unsigned long fig_serial;        /* result serial the figure bounds belong to */
    double fig_lo[2], fig_hi[2];     /* m, scene bounds over the whole run */
    int quit;                        /* leave the main loop */
    int run_stopped;                 /* the last run was stopped by a key */
    /* sweep view (explorer_sweep.c) */
    char sweep_key[SWEEP_MAX_AXES][160]; /* marked keys, full; [0] varies across */
    double sweep_big[SWEEP_MAX_AXES];    /* their large nudge (key units): default ranges */
    int nsweep;                      /* keys marked, 0..2 */
    sweep_spec sw_spec;              /* axes (and run settings) of the map */
    sweep_result sw_res;             /* the last map, when sw_have */
    int sw_have;                     /* sw_res holds a map for sw_spec */
    int sw_stopped;                  /* the last map was stopped by a key */
    unsigned long sw_gen;            /* session gen the map was computed at */
    int sw_x, sw_y;                  /* cursor cell: key1 index, key2 index */
} xp_state;

/* ---- explorer.c ---- */
void xp_msg(xp_state *st, xp_role role, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
int xp_apply_set(xp_state *st, const char *key, const char *value);
int xp_rerun(xp_state *st);
int xp_after_session_change(xp_state *st);
int xp_run_command(xp_state *st, const char *line);
void xp_redraw(xp_state *st, int flags);
const eva_result *xp_result(const xp_state *st);
int xp_cursor_sample(const xp_state *st);

/* ---- explorer_term.c ---- */
int xt_init(xp_state *st);           /* 0, or -1 (message printed) */
/* xt_init on a given terminal type and streams (off-screen benchmarks). */
int xt_init_on(xp_state *st, const char *type, FILE *out, FILE *in);
void xt_restore(void);               /* idempotent; safe after a failed init */
int xt_signal_pending(void);         /* signal number caught, 0 if none */
void xt_install_signals(void);
int xt_attr(xp_role r);              /* attributes (incl. colour pair) of a role */
/* Text at (y, x) clipped/padded to w columns (w < 0: no padding, clip at
 * screen edge). Handles UTF-8. Returns columns written. */
int xt_put(int y, int x, int w, xp_role r, const char *s);
/* Same, clipped to w columns but not padded. */
int xt_putc(int y, int x, int w, xp_role r, const char *s);
int xt_putf(int y, int x, int w, xp_role r, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
void xt_fill(int y, int x, int w, xp_role r);
void xt_vline(int y, int x, int h, xp_role r, int utf8);
/* Display columns of a UTF-8 string. */
int xt_width(const char *s);
/* Read one key into *key (XK() for function keys); 0 ok, -1 timeout/none. */
int xt_getkey(int *key);
/* Push a key read by xt_getkey back, to be read again next. */
void xt_ungetkey(int key);

/* ---- explorer_draw.c ---- */
void xd_layout(xp_state *st);
void xd_draw(xp_state *st, int flags);
void xd_draw_too_small(const xp_state *st);
void xd_canvas_free(xp_canvas *c);
/* Sample index and time for a click at screen column x of the trace. */
int xd_trace_time_at(const xp_state *st, int x, double *t);
/* Rows of the parameter pane's list at screen row y, -1 if none. */
int xd_param_row_at(const xp_state *st, int y);
int xd_table_joint_at(const xp_state *st, int y);
/* Screen position of the value cell of a parameter row (for inline edits). */
int xd_param_value_pos(const xp_state *st, int row, int *y, int *x, int *w);

/* ---- explorer_params.c ---- */
enum { XPK_NUM, XPK_DIR, XPK_MODE, XPK_JOINT, XPK_LIMIT, XPK_STEP, XPK_HEADING };
typedef struct {
    const char *label;               /* shown at the left */
    const char *key;                 /* scenario key, joint keys without "joint.NAME." */
    int kind;                        /* XPK_* */
    int per_joint;                   /* key belongs to the selected joint */
    int side;                        /* limits: 0 min, 1 max */
    double small, large;             /* nudge steps (+/- and >/<) */
    const char *unit;                /* shown after the value */
} xp_param;
int xpp_count(void);
const xp_param *xpp_row(int i);
int xpp_selectable(int i);
/* Value text, and whether the row is inactive (dim) for the current joint. */
void xpp_value(const xp_state *st, int i, char *buf, size_t n, int *dim);
/* Full key ("joint.wrist.start") of a row. */
void xpp_key(const xp_state *st, int i, char *buf, size_t n);
/* Text to prefill the inline editor with. */
void xpp_edit_text(const xp_state *st, int i, char *buf, size_t n);
/* Apply an edited value / a nudge (dir +-1, big 0/1). Return redraw flags. */
int xpp_apply_text(xp_state *st, int i, const char *text);
int xpp_nudge(xp_state *st, int i, int dir, int big);
/* First row of the joint block. */
int xpp_joint_row(void);

/* ---- explorer_sweep.c ---- */
/* 1 or 2 when key is the first or second marked sweep key, else 0. */
int xs_marked(const xp_state *st, const char *key);
/* Mark / unmark the selected parameter as a sweep key; redraw flags. */
int xs_toggle(xp_state *st);
/* The sweep view (modal): run the map when out of date, show it; redraw flags. */
int xs_view(xp_state *st);
void xs_free(xp_state *st);

/* ---- explorer_keys.c ---- */
typedef int (*xp_handler)(xp_state *st, int key);
typedef struct {
    int keys[4];                     /* key codes, 0-terminated */
    const char *name;                /* as shown in help, e.g. "← h" */
    const char *help;                /* one line */
    xp_handler fn;                   /* returns XD_* flags */
} xp_key;
extern const xp_key xp_keys[];
extern const int xp_nkeys;
int xk_dispatch(xp_state *st, int key);
/* Line editor at (y,x,w) with a prompt; buf holds the initial text and
 * receives the result. Returns 1 accepted, 0 cancelled. `where` (may be
 * NULL) recomputes the position after a resize. */
int xk_edit_line(xp_state *st, const char *prompt, char *buf, size_t n,
                 void (*where)(const xp_state *, int *y, int *x, int *w, void *), void *arg,
                 int use_history);
/* y/n question on the status line: returns the key pressed among `keys`,
 * 0 when cancelled (Esc) or on a signal. */
int xk_ask(xp_state *st, const char *question, const char *keys);
/* Export file name in the current directory: the scenario file's name
 * with its extension replaced by ext (".gp", "-sweep.csv"). */
void xk_export_name(const xp_state *st, const char *ext, char *buf, size_t n);
/* Scrollable full-screen text; returns when dismissed. prose: word-wrap
 * and show lines starting with '#' as headings; else scroll sideways. */
void xk_pager(xp_state *st, const char *title, const char *text, int prose);

#endif /* EVA_EXPLORER_INTERNAL */

#endif

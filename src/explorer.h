/* explorer.h — the interactive ncurses explorer (SPEC §6).
 *
 * Public: explorer_main(). The section under EVA_EXPLORER_INTERNAL is shared
 * by the explorer's own modules only (explorer*.c; htop's ScreenManager /
 * Panel / LineEditor / InfoScreen are the model); each file's public names
 * carry its prefix:
 *   explorer.c          xp_   entry point, state, edits and re-runs, messages, signals
 *   explorer_log.c      xlg_  the message log (ring of the last messages, `e`)
 *   explorer_baseline.c xb_   the pinned baseline run (`b`) and differences against it
 *   explorer_spark.c    xsp_  the limit table's sparklines (every joint over the run)
 *   explorer_view.c     xv_   the one event loop, the view stack, key-table dispatch,
 *                             footers and the help text generated from the tables
 *   explorer_mainview.c xm_   the main view: its key table and handlers, mouse, playback
 *   explorer_layout.c   xl_   pane rectangles for a terminal size (no curses)
 *   explorer_draw.c     xd_   header, status line, parameter pane, limit table
 *   explorer_canvas.c   xc_   dot canvas (braille or ASCII) and its blit
 *   explorer_trace.c    xtr_  the trace pane (one joint, one quantity over time)
 *   explorer_figure.c   xf_   the stick figure pane
 *   explorer_edit.c     xe_   the line editor and y/n questions (overlay views)
 *   explorer_pager.c    xpg_  the pager and the help screen (full-screen views)
 *   explorer_params.c   xpp_  the parameter rows (from the key table), nudges, step series
 *   explorer_sweep.c    xs_   the sweep view: map of the feasible region over marked keys
 *   explorer_segments.c xsg_  the segment list of a shape = path scenario (p): edit, add,
 *                             delete, reorder; the list operations on a scenario value
 *   explorer_term.c     xt_   terminal set-up/restore, colour roles, text output
 * HACKING.md ("Adding an explorer view / key") says how to extend it.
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
#include <wchar.h>
#include "session.h"
#include "sweep.h"
#include "trajectory.h"

#define XP_MIN_COLS 80
#define XP_MIN_LINES 24
#define XP_PARAM_W 28     /* columns, parameter pane width */
#define XP_LABEL_W 7      /* columns, trace y-axis labels */
#define XP_MAX_VIEWS 8    /* depth of the view stack */
#define XP_HIST 16        /* ':' command lines remembered */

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

/* Redraw flags a handler returns (and a view's draw function receives). */
enum {
    XD_HEADER = 1 << 0,
    XD_PARAMS = 1 << 1,
    XD_TABLE = 1 << 2,
    XD_TRACE = 1 << 3,
    XD_FIGURE = 1 << 4,
    XD_STATUS = 1 << 5,
    XD_ALL = (1 << 6) - 1,
    XD_LAYOUT = 1 << 6,   /* recompute the layout and clear the screen */
    XD_QUIT = 1 << 7,     /* leave the explorer (unwinds every view) */
    XD_CLOSE = 1 << 8     /* leave the current view; its caller gets the other flags */
};

/* Focusable panes of the main view, in Tab order. */
enum { XP_PANE_PARAMS, XP_PANE_TABLE, XP_PANE_TRACE, XP_NPANES };

/* Trace quantities, in `t` order. */
enum { XQ_TORQUE, XQ_ANGLE, XQ_VELOCITY, XQ_ACCEL, XQ_STRENGTH, XQ_N };

typedef struct {
    int y, x, h, w;                  /* cells; h or w 0 when hidden */
} xp_rect;

typedef struct {
    int lines, cols;                 /* cells, terminal size it was computed for */
    int nq;                          /* joints it was computed for */
    int too_small;                   /* below XP_MIN_COLS x XP_MIN_LINES */
    xp_rect header, params, table, trace, figure, status; /* cells */
    int spark_w;                     /* cells, the limit table's sparkline column; 0 none */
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

typedef struct xp_state xp_state;

/* ---- views and key tables (explorer_view.c) ---- */

/* A key handler: returns XD_* flags (XD_CLOSE leaves the view). */
typedef int (*xp_handler)(xp_state *st, int key);

enum {
    XKF_ANYSIZE = 1 << 0,            /* works while the terminal is too small */
    XKF_KEEPMSG = 1 << 1             /* does not clear the transient message */
};

/* One row of a view's key table: the keys, what help and the footer say,
 * and the handler. A row with keys but no name continues the row above in
 * the help (1-9); a row with a name but no keys is a help-only note. */
typedef struct {
    int keys[4];                     /* key codes, 0-terminated */
    const char *name;                /* as shown in help, e.g. "Left h" */
    const char *help;                /* one line */
    const char *foot;                /* footer label ("r ranges"), NULL: not in the footer */
    xp_handler fn;                   /* returns XD_* flags */
    int flags;                       /* XKF_* */
} xp_key;

/* A view (htop's Panel / InfoScreen): a draw function and a key table,
 * run by the one event loop xv_run(). Per-view state lives in xp_state. */
typedef struct {
    const char *title;               /* heading of its section in `?` */
    const xp_key *keys;              /* key table */
    int nkeys;                       /* its rows */
    void (*draw)(xp_state *st, int flags); /* draw (no refresh); flags XD_* */
    int (*tick)(xp_state *st);       /* after a timeout and every key: flags; NULL none */
    int (*wait_ms)(const xp_state *st); /* ms a key is waited for before a tick; NULL: 250 */
    xp_handler unbound;              /* a key not in the table; NULL: ignored */
    int after_key;                   /* XD_* flags added after every key */
    int overlay;                     /* drawn over the view beneath (editor, question) */
    int sized;                       /* too small a terminal: only XKF_ANYSIZE keys */
    int clears_msg;                  /* a key press clears the transient message */
} xp_view;

/* Views listed in the help, in order (the main view first). */
extern const xp_view *const xv_help_views[];
extern const int xv_nhelp_views;

/* Push v, run the event loop until a handler returns XD_CLOSE or XD_QUIT,
 * pop it. Returns the flags of that handler without XD_CLOSE. */
int xv_run(xp_state *st, const xp_view *v);
/* The table row that binds key in v, NULL if none. */
const xp_key *xv_lookup(const xp_view *v, int key);
/* Run key through v's table (or its unbound handler); flags, -1 when unbound. */
int xv_dispatch(xp_state *st, const xp_view *v, int key);
/* The footer generated from the table's foot labels, " a b  c d". */
void xv_footer(const xp_view *v, char *buf, size_t n);
/* The `?` text: every help view's keys, then the ':' commands. */
void xv_help_text(char *buf, size_t n);
/* Redraw the view stack from the top view's point of view (overlays draw
 * the view beneath first); no refresh. */
void xv_draw(xp_state *st, int flags);

/* ---- per-pane and per-view state ---- */

typedef struct {
    char text[600];                  /* transient status message */
    xp_role role;                    /* its role */
} xp_message;

#define XP_LOG_N 32                  /* messages the log keeps */
typedef struct {
    double t;                        /* s since the epoch (wall clock), when it was given */
    xp_role role;                    /* its role */
    char text[600];                  /* the message */
} xp_log_entry;

typedef struct {
    xp_log_entry e[XP_LOG_N];        /* ring, next written at next */
    int next;                        /* slot the next message goes to */
    int n;                           /* messages held, 0..XP_LOG_N */
} xp_log;

typedef struct {
    int row;                         /* selected parameter row */
    int top;                         /* first parameter row shown (scrolling) */
} xp_params_pane;

typedef struct {
    int qty;                         /* XQ_* shown */
    xp_canvas cv;                    /* canvas, sized by the layout */
} xp_trace_pane;

typedef struct {
    xp_canvas cv;                    /* canvas, sized by the layout */
    unsigned long serial;            /* result serial the bounds and plan belong to */
    double lo[2], hi[2];             /* m, scene bounds over the whole run and path */
    int have_plan;                   /* plan holds the result's prescribed path */
    traj_motion plan;                /* its circle or segments from the run's start pose */
} xp_figure_pane;

typedef struct {
    int playing;                     /* animation running */
    double speed;                    /* playback speed, x real time */
    double last_tick;                /* ms, last animation step */
} xp_playback;

typedef struct {
    char line[XP_HIST][256];         /* ':' command history, newest last */
    int n;                           /* entries used */
} xp_history;

typedef struct {
    char key[SWEEP_MAX_AXES][160];   /* marked keys, full; [0] varies across */
    double big[SWEEP_MAX_AXES];      /* their large nudge (key units): default ranges */
    int n;                           /* keys marked, 0..2 */
    sweep_spec spec;                 /* axes (and run settings) of the map */
    sweep_result res;                /* the last map, when have */
    int have;                        /* res holds a map for spec */
    int stopped;                     /* the last map was stopped by a key */
    unsigned long gen;               /* session gen the map was computed at */
    int x, y;                        /* cursor cell: key1 index, key2 index */
} xp_sweep_view;

typedef struct {
    int row;                         /* selected row: 0..nseg-1 a segment, then its keys */
    int seg;                         /* segment whose keys are listed (0-based) */
    int top;                         /* first list line shown (scrolling) */
} xp_segment_view;

typedef struct {
    const char *title;               /* header line */
    const char *orig;                /* the text shown (caller's) */
    char *owned;                     /* orig word-wrapped (prose), malloc'd */
    const char *text;                /* owned or orig */
    int prose;                       /* word-wrap, '#' lines as headings */
    int wrapped_for;                 /* columns text was wrapped for, -1 none */
    int nlines, widest;              /* lines; columns of the widest */
    int top, left;                   /* first line and column shown */
    const char *seek;                /* first draw: start at the line that begins so */
} xp_pager_view;

/* Where the editor sits (recomputed after a resize). */
typedef void (*xp_where_fn)(const xp_state *st, int *y, int *x, int *w, void *arg);

typedef struct {
    const char *prompt;              /* shown before the text */
    char *buf;                       /* caller's buffer: initial text and result */
    size_t n;                        /* its size, bytes */
    xp_where_fn where;               /* position; NULL: the status line */
    void *where_arg;                 /* its argument */
    int use_history;                 /* Up/Down recall ':' lines */
    wchar_t line[256];               /* the text being edited */
    int len, cur, scroll;            /* characters: length, cursor, first shown */
    int hist;                        /* history entry shown (== n: the typed line) */
    char saved[256];                 /* the typed line while browsing history */
    int accepted;                    /* 1 after Enter */
} xp_edit_view;

typedef struct {
    const char *question;            /* shown on the status line */
    const char *keys;                /* answers accepted */
    int answer;                      /* key pressed, 0 cancelled */
} xp_ask_view;

#define XB_MAX_JOINTS 64              /* joints a baseline keeps names of */
#define XB_MAX_KEYS 96                /* parameter values a baseline remembers */
typedef struct {
    int have;                        /* a baseline is pinned */
    int n, nq;                       /* samples, coordinates */
    double *t;                       /* [n] s (malloc'd at the pin) */
    double *q, *qd, *qdd;            /* [n*nq] rad, rad/s, rad/s^2 */
    double *tau;                     /* [n*nq] N*m, reported torque */
    eva_summary sum;                 /* its summary */
    int njoint;                      /* joints named */
    char name[XB_MAX_JOINTS][EVA_NAME_MAX]; /* joint names, by coordinate */
    int nkeys;                       /* parameter values remembered */
    char key[XB_MAX_KEYS][64];       /* full keys ("trajectory.radius") */
    char val[XB_MAX_KEYS][48];       /* their values as scn_get gives them */
} xp_baseline;

/* Differences of one joint, current minus baseline. */
typedef struct {
    double peak_torque;              /* N*m, of max |tau| */
    double angle_min, angle_max;     /* deg, of the angle range's ends */
    double angle;                    /* deg, the larger of the two in size, signed */
    double angle_margin;             /* deg, of the angle margin; NaN when either has none */
} xb_diff;

struct xp_state {
    eva_session *ses;                /* the session (owns scenario, model, result) */
    char argv0[EVA_PATH_MAX];        /* for messages */
    xp_layout lay;                   /* current pane rectangles */
    int utf8;                        /* locale is UTF-8: braille and box drawing */
    int colour;                      /* colour roles in use (else monochrome) */
    const xp_view *view[XP_MAX_VIEWS]; /* view stack, [depth-1] on top */
    int depth;                       /* views on the stack */
    /* the selection every pane of the main view follows */
    int focus;                       /* XP_PANE_* */
    int joint;                       /* selected joint row (xp_row_*: file order) */
    double cursor_t;                 /* s, time under the cursor */
    int save_confirmed;              /* the user agreed to overwrite the opened file */
    unsigned long seen_load;         /* session load_gen the view was set up for */
    int run_stopped;                 /* the last run was stopped by a key */
    xp_message msg;                  /* transient status message */
    xp_log log;                      /* every message given, the last XP_LOG_N */
    xp_baseline base;                /* pinned baseline run (`b`), read-only copy */
    xp_params_pane par;              /* parameter pane */
    xp_trace_pane trace;             /* trace pane */
    xp_figure_pane fig;              /* figure pane */
    xp_playback play;                /* animation of the figure and cursor */
    xp_history cmd;                  /* ':' history */
    xp_sweep_view sw;                /* sweep view */
    xp_segment_view segv;            /* segment list view */
    xp_pager_view pager;             /* pager / help view */
    xp_edit_view edit;               /* line editor */
    xp_ask_view ask;                 /* y/n question */
};

/* ---- explorer.c ---- */
void xp_msg(xp_state *st, xp_role role, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
int xp_apply_set(xp_state *st, const char *key, const char *value);
int xp_rerun(xp_state *st);
int xp_after_session_change(xp_state *st);
int xp_run_command(xp_state *st, const char *line);
/* Draw the main view and refresh (benchmarks, callers outside the loop). */
void xp_redraw(xp_state *st, int flags);
const eva_result *xp_result(const xp_state *st);

/* The joint rows: the current scenario's joints in file order, then the
 * model's pins without a section (ses->task), so editing keeps rows where
 * the file has them. Rows, their model coordinate in the current task, the
 * scenario joint (NULL: a pin without a section), the name, the row's
 * coordinate in the shown result (matched by name in res_task; -1 when
 * there is no result or it lacks the joint), the row of a result
 * coordinate (-1 none), and the compiled joint to show (the result's when
 * there is one, else the current task's; NULL none). */
int xp_nrows(const xp_state *st);
int xp_row_coord(const xp_state *st, int row);
const eva_joint_cfg *xp_row_cfg(const xp_state *st, int row);
const char *xp_row_name(const xp_state *st, int row);
int xp_row_res(const xp_state *st, int row);
int xp_res_row(const xp_state *st, int res_coord);
const eva_task_joint *xp_row_shown(const xp_state *st, int row);
int xp_cursor_sample(const xp_state *st);
/* Keep the cursor time inside the result and the joint inside the scenario. */
void xp_clamp_view(xp_state *st);
/* Ended by a signal: keep unsaved edits, restore the terminal, die by it. */
_Noreturn void xp_die_by_signal(xp_state *st, int sig);
/* A state on a loaded scenario with its first run done, without a terminal
 * (the explorer's entry points and the unit tests); NULL with a message. */
xp_state *xp_state_new(const char *scenario_path, int utf8);
void xp_state_free(xp_state *st);
/* Export file name in the current directory: the scenario file's name
 * with its extension replaced by ext (".gp", "-sweep.csv"). */
void xp_export_name(const xp_state *st, const char *ext, char *buf, size_t n);

/* ---- explorer_log.c ---- */
/* Append a message given at wall-clock time t (s); the oldest is dropped. */
void xlg_add(xp_log *lg, double t, xp_role role, const char *text);
/* Message i, 0 the oldest held; NULL outside 0..n-1. */
const xp_log_entry *xlg_get(const xp_log *lg, int i);
/* The log as text, newest first, one "HH:MM:SS  message" line each (UTC);
 * bytes written. */
size_t xlg_format(const xp_log *lg, char *buf, size_t n);

/* ---- explorer_baseline.c ---- */
/* Pin the shown result as the baseline (replacing one); 0, -1 none/no memory. */
int xb_pin(xp_baseline *b, const xp_state *st);
void xb_clear(xp_baseline *b);
/* Baseline coordinate of the joint named name, -1 none. */
int xb_joint(const xp_baseline *b, const char *name);
double xb_peak_torque(const eva_joint_summary *js); /* N*m, max |tau| */
void xb_delta(const eva_joint_summary *base, const eva_joint_summary *cur, xb_diff *d);
/* "base: NAME=OLD, now NEW" (NAME: the key's last part) for the first
 * remembered parameter that differs in now ("+more" when others do too);
 * returns how many differ. */
int xb_describe(const xp_baseline *b, const eva_scenario *now, char *buf, size_t n);

/* ---- explorer_spark.c ---- */
/* Sample n values (v[i*stride], |v| when absval) into cells buckets, each
 * the largest value of its bucket as a level 0..levels-1 between lo and hi
 * (clamped). Returns cells, 0 when there is nothing to sample. */
int xsp_sample(const double *v, size_t stride, int n, int cells, int absval, double lo, double hi,
               int levels, int *out);
/* The sparkline cell of joint j: a space and lay.spark_w - 1 glyphs of the
 * trace's quantity over the run (torque: |tau| from 0 to its strength limit). */
void xsp_cell(const xp_state *st, int j, char *buf, size_t n);

/* ---- explorer_mainview.c ---- */
extern const xp_view xm_view;        /* the main view: panes, keys, playback */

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

/* ---- explorer_layout.c ---- */
/* Pane rectangles for a lines x cols terminal and nq joints (pure). */
void xl_compute(int lines, int cols, int nq, xp_layout *L);
/* The layout for the current terminal, canvases sized to it. */
void xl_layout(xp_state *st);

/* ---- explorer_draw.c ---- */
/* The main view's panes named in flags (XD_*), no refresh. */
void xd_draw(xp_state *st, int flags);
void xd_draw_too_small(const xp_state *st);
void xd_clear_rect(const xp_rect *r);
/* A pane's title bar: left text, right text (dropped when it does not fit). */
void xd_title_bar(const xp_rect *r, int focused, const char *left, const char *right);
/* Rows of the parameter pane's list at screen row y, -1 if none. */
int xd_param_row_at(const xp_state *st, int y);
int xd_table_joint_at(const xp_state *st, int y);
/* Screen position of the value cell of a parameter row (for inline edits). */
int xd_param_value_pos(const xp_state *st, int row, int *y, int *x, int *w);

/* ---- explorer_canvas.c ---- */
/* Size a canvas to cw x ch cells (braille dots when utf8); keeps its memory. */
void xc_size(xp_canvas *c, int cw, int ch, int utf8);
void xc_free(xp_canvas *c);
void xc_clear(xp_canvas *c);
/* A dot at (x, y) in dots; the cell keeps the highest-priority role. */
void xc_dot(xp_canvas *c, int x, int y, int role);
void xc_line(xp_canvas *c, int x0, int y0, int x1, int y1, int role);
/* Put the canvas on the screen at (y, x), runs of one role at a time. */
void xc_blit(const xp_canvas *c, int y, int x);

/* Load cell of the limit table, right-aligned in w columns: the endurance
 * index D (an estimate, effort.h) when the joint had strength data, else
 * its positive work in J ("-" when unknown). Returns 2 when D >= 1, 1 for
 * a D below 1, 0 for work or "-". Pure. */
int xd_load_text(const effort_joint *ld, int w, char *buf, size_t n);

/* ---- explorer_trace.c ---- */

/* Samples (of the first n) where joint j's muscle torque has strength data,
 * and the largest per cent of strength among them in *peak (0 when none).
 * Pure: reads r->muscle, r->strength_lo/hi via musc_strength_pct. */
int xtr_strength_samples(const eva_result *r, int j, int n, double *peak);
void xtr_draw(xp_state *st);
/* Time for a click at screen column x of the trace; 0, or -1 off the plot. */
int xtr_time_at(const xp_state *st, int x, double *t);

/* ---- explorer_figure.c ---- */
void xf_draw(xp_state *st);

/* ---- explorer_params.c ---- */
/* Row kinds: a number nudged by steps, a number along the 1-2-5 series, a
 * choice of words, one side of a 'min max' pair, the joint selector, a
 * section heading, an indexed family (segments: Enter opens its list
 * view). */
enum { XPK_NUM, XPK_STEP, XPK_CHOICE, XPK_LIMIT, XPK_JOINT, XPK_HEADING, XPK_LIST };
/* One row, derived from the scenario's key table (scn_keys). */
typedef struct {
    const scn_key *k;                /* the key, NULL for a heading or the joint selector */
    char key[48];                    /* its name: "trajectory.radius"; in a family "start" */
    char label[24];                  /* shown at the left: the key's label (+ " min"/" max") */
    char unit[16];                   /* shown after the value: the key's, without '*' */
    int kind;                        /* XPK_* */
    int per_joint;                   /* the key belongs to the selected joint */
    int side;                        /* XPK_LIMIT: 0 min, 1 max */
    double small, large;             /* key units, nudge steps (+/- and >/<) */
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
/* The output step `places` steps along the 1-2-5 series from cur (dir +-1):
 * an exact member moves that many places, a value between two moves to the
 * neighbour in that direction first. 0, or -1 off the series' ends. */
int xpp_step_series(double cur, int dir, int places, double *next);
/* The row the explorer starts on: the circle's first key (radius), or the
 * segments row of a path scenario. */
int xpp_first_row(const eva_scenario *s);
/* First row of the joint block. */
int xpp_joint_row(void);

/* ---- explorer_sweep.c ---- */
extern const xp_view xs_view;        /* the sweep map */
/* 1 or 2 when key is the first or second marked sweep key, else 0. */
int xs_marked(const xp_state *st, const char *key);
/* Mark / unmark the selected parameter as a sweep key; redraw flags. */
int xs_toggle(xp_state *st);
/* Mark / unmark a numeric key by its full name ("segment.1.duration"),
 * big its large nudge (the default range); redraw flags. */
int xs_toggle_key(xp_state *st, const char *key, double big);
/* Open the sweep view: run the map when out of date, show it; redraw flags. */
int xs_open(xp_state *st);
void xs_free(xp_state *st);

/* ---- explorer_segments.c ---- */
extern const xp_view xsg_view;       /* the segment list (p) */
/* Open the segment list over the parameter pane; redraw flags. */
int xsg_open(xp_state *st, int key);
/* The segment the list has selected while it is open (the figure marks
 * it), -1 when the list is not open. */
int xsg_selected(const xp_state *st);
/* On a scenario value, no terminal; each keeps N = 1..nseg contiguous.
 * Insert a segment at the key defaults after index `after` (-1: first);
 * its index, or -1 with diag (the list is full). */
int xsg_insert(eva_scenario *s, int after, eva_diag *d);
/* Delete segment i (those after it move up): 0, or -1 with diag (no such
 * segment; the last segment of a shape = path scenario). */
int xsg_delete(eva_scenario *s, int i, eva_diag *d);
/* Swap segment i with its neighbour (dir < 0: the one before): its new
 * index, or -1 with diag at either end. */
int xsg_move(eva_scenario *s, int i, int dir, eva_diag *d);
/* Segment i's kind by word, dropping what that kind cannot have (`to` of
 * a hold or rotate, a hold's turn): 0, or -1 with diag. */
int xsg_set_kind(eva_scenario *s, int i, const char *word, eva_diag *d);
/* shape = path; without segments adds segment.1: the circle as an arc
 * when one can be it exactly (no ramp), else a line at the key defaults.
 * What was added in what ("" when nothing); 0, or -1 (what says why). */
int xsg_to_path(eva_scenario *s, char *what, size_t n);
/* Times (s) of the joins between segments (the cumulative durations, the
 * last segment's end left out) into t; how many (0 for a circle). */
int xsg_join_times(const eva_scenario *s, double *t, int max);
/* 1 when key k of [segment.N] means something for segment g's kind. */
int xsg_key_used(const eva_segment_cfg *g, const scn_key *k);
/* "line 0.15 0", "hold", "arc r0.1 +360°": what a segment does. */
void xsg_describe(const eva_segment_cfg *g, int utf8, char *buf, size_t n);
/* Session edits of the list view (one undo step each, then a re-run):
 * trajectory.shape by word (to path: xsg_to_path), add after / delete /
 * move the selected segment, the selected key typed or nudged. Flags. */
int xsg_set_shape(xp_state *st, const char *word);
int xsg_add(xp_state *st);
int xsg_remove(xp_state *st);
int xsg_reorder(xp_state *st, int dir);
int xsg_apply_text(xp_state *st, const char *text);
int xsg_nudge(xp_state *st, int dir, int big);

/* ---- explorer_edit.c ---- */
/* Line editor at where(...) (NULL: the status line) with a prompt; buf holds
 * the initial text and receives the result. Returns 1 accepted, 0 cancelled. */
int xe_edit_line(xp_state *st, const char *prompt, char *buf, size_t n, xp_where_fn where,
                 void *arg, int use_history);
/* y/n question on the status line: returns the key pressed among `keys`,
 * 0 when cancelled (Esc). */
int xe_ask(xp_state *st, const char *question, const char *keys);

/* ---- explorer_pager.c ---- */
/* Scrollable full-screen text; returns when dismissed. prose: word-wrap
 * and show lines starting with '#' as headings; else scroll sideways. */
void xpg_pager(xp_state *st, const char *title, const char *text, int prose);
/* The help screen (`?`): xv_help_text in the pager, opened at the section
 * of the view it was asked from; flags. */
int xpg_help(xp_state *st, int key);

#endif /* EVA_EXPLORER_INTERNAL */

#endif

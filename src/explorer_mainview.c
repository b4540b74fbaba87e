/* explorer_mainview.c — the main view: parameter pane, limit table, trace
 * and figure side by side. Its key table (the handlers below; `?` lists
 * it), the mouse, and the playback tick. Handlers return XD_* flags. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <curses.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- handlers -------------------------------------------------------- */

static int sel_next(xp_state *st, int dir)
{
    int n = xpp_count(), i = st->par.row;
    do {
        i += dir;
    } while (i >= 0 && i < n && !xpp_selectable(i));
    if (i >= 0 && i < n)
        st->par.row = i;
    return XD_PARAMS;
}

static int h_up_down(xp_state *st, int key)
{
    int dir = (key == 'k' || key == XK(KEY_UP)) ? -1 : 1;
    int nj = xp_nrows(st);
    if (st->focus == XP_PANE_PARAMS)
        return sel_next(st, dir);
    if (nj > 0) {
        st->joint += dir;
        if (st->joint < 0)
            st->joint = 0;
        if (st->joint >= nj)
            st->joint = nj - 1;
    }
    return XD_ALL;
}

static int h_time(xp_state *st, int key)
{
    const eva_result *r = xp_result(st);
    double t1;
    int k;
    if (!r || r->n <= 0)
        return 0;
    t1 = r->t[r->n - 1];
    k = xp_cursor_sample(st);
    switch (key) {
    case XK(KEY_HOME):
        st->cursor_t = 0;
        break;
    case XK(KEY_END):
        st->cursor_t = t1;
        break;
    default: {
        int big = key == 'H' || key == 'L' || key == XK(KEY_SLEFT) || key == XK(KEY_SRIGHT);
        int dir = (key == 'h' || key == 'H' || key == XK(KEY_LEFT) || key == XK(KEY_SLEFT))
                      ? -1 : 1;
        int stepn = r->n / (big ? 10 : 100);
        if (stepn < 1)
            stepn = 1;
        k += dir * stepn;
        if (k < 0)
            k = 0;
        if (k >= r->n)
            k = r->n - 1;
        st->cursor_t = r->t[k];
    }
    }
    return XD_TRACE | XD_FIGURE;
}

static int h_tab(xp_state *st, int key)
{
    int dir = key == XK(KEY_BTAB) ? -1 : 1;
    st->focus = (st->focus + dir + XP_NPANES) % XP_NPANES;
    return XD_ALL;
}

static void param_where(const xp_state *st, int *y, int *x, int *w, void *arg)
{
    int row = *(const int *)arg;
    if (xd_param_value_pos(st, row, y, x, w) != 0) {
        *y = LINES - 1;
        *x = 0;
        *w = COLS;
    }
}

static int h_enter(xp_state *st, int key)
{
    char buf[256], key_name[EVA_NAME_MAX + 40], prompt[EVA_NAME_MAX + 48];
    int row = st->par.row;
    const xp_param *p;
    (void)key;
    if (st->focus == XP_PANE_TABLE) {
        /* jump to the joint's parameters */
        st->focus = XP_PANE_PARAMS;
        st->par.row = xpp_joint_row() + 1;
        return XD_ALL;
    }
    if (st->focus != XP_PANE_PARAMS)
        return 0;
    p = xpp_row(row);
    if (!p || p->kind == XPK_HEADING)
        return 0;
    if (p->kind == XPK_LIST) /* the segments: their list view */
        return xsg_open(st, key);
    xpp_key(st, row, key_name, sizeof key_name);
    xpp_edit_text(st, row, buf, sizeof buf);
    snprintf(prompt, sizeof prompt, "%s", "");
    if (!xe_edit_line(st, prompt, buf, sizeof buf, param_where, &row, 0))
        return XD_ALL;
    return xpp_apply_text(st, row, buf) | XD_ALL;
}

static int h_nudge(xp_state *st, int key)
{
    int dir = (key == '+' || key == '=' || key == '>' || key == XK(KEY_PPAGE)) ? 1 : -1;
    int big = key == '>' || key == '<' || key == XK(KEY_PPAGE) || key == XK(KEY_NPAGE);
    /* the selected parameter (highlighted on the left), whatever the pane */
    return xpp_nudge(st, st->par.row, dir, big) | XD_PARAMS | XD_STATUS;
}

static int h_digit(xp_state *st, int key)
{
    int j = key - '1';
    if (j >= xp_nrows(st)) {
        xp_msg(st, XR_WARN, "there are %d joints", xp_nrows(st));
        return XD_STATUS;
    }
    st->joint = j;
    return XD_ALL;
}

static int h_mode(xp_state *st, int key)
{
    const eva_joint_cfg *c = xp_row_cfg(st, st->joint); /* NULL: a pin without a section */
    eva_mode mode = c ? c->mode : EVA_MODE_FIXED;
    char k[EVA_NAME_MAX + 40];
    (void)key;
    if (st->joint < 0 || st->joint >= xp_nrows(st))
        return 0;
    snprintf(k, sizeof k, "joint.%s.mode", xp_row_name(st, st->joint));
    return xp_apply_set(st, k, scn_mode_name((eva_mode)(((int)mode + 1) % 3)));
}

static int h_qty(xp_state *st, int key)
{
    (void)key;
    st->trace.qty = (st->trace.qty + 1) % XQ_N;
    return XD_TRACE;
}

static int h_play(xp_state *st, int key)
{
    const eva_result *r = xp_result(st);
    (void)key;
    if (!r || r->n <= 1) {
        xp_msg(st, XR_WARN, "nothing to play");
        return XD_STATUS;
    }
    st->play.playing = !st->play.playing;
    st->play.last_tick = ses_now_ms();
    if (st->play.playing && st->cursor_t >= r->t[r->n - 1])
        st->cursor_t = 0;
    return XD_HEADER | XD_FIGURE | XD_TRACE;
}

static int h_speed(xp_state *st, int key)
{
    if (key == ']' && st->play.speed < 16)
        st->play.speed *= 2;
    else if (key == '[' && st->play.speed > 1.0 / 16)
        st->play.speed /= 2;
    xp_msg(st, XR_NORMAL, "playback speed %gx", st->play.speed);
    return XD_STATUS | XD_FIGURE;
}

static int h_undo(xp_state *st, int key)
{
    eva_diag d;
    int redo = key != 'u';
    if ((redo ? ses_redo(st->ses, &d) : ses_undo(st->ses, &d)) != 0) {
        xp_msg(st, XR_WARN, "%s", d.msg);
        return XD_STATUS;
    }
    xp_msg(st, XR_NORMAL, "%s", redo ? "redone" : "undone");
    return xp_after_session_change(st);
}

static int h_save(xp_state *st, int key)
{
    eva_diag d;
    (void)key;
    if (!st->save_confirmed) {
        char q[EVA_PATH_MAX + 80];
        int a;
        snprintf(q, sizeof q, "overwrite %s with your edits? (y = yes, n = no, a = save as...)",
                 st->ses->path);
        a = xe_ask(st, q, "yna");
        if (a == 'a') {
            char path[EVA_PATH_MAX];
            snprintf(path, sizeof path, "%s", st->ses->path);
            if (!xe_edit_line(st, "save as: ", path, sizeof path, NULL, NULL, 0) || !path[0]) {
                xp_msg(st, XR_NORMAL, "not saved");
                return XD_ALL;
            }
            if (ses_save(st->ses, path, &d) != 0) {
                char b[700];
                eva_diag_format(&d, b, sizeof b);
                xp_msg(st, XR_ERROR, "not saved: %s", b);
            } else {
                xp_msg(st, XR_OK, "saved a copy to %s (the opened file is unchanged)", path);
            }
            return XD_ALL;
        }
        if (a != 'y') {
            xp_msg(st, XR_NORMAL, "not saved");
            return XD_ALL;
        }
        st->save_confirmed = 1;
    }
    if (ses_save(st->ses, NULL, &d) != 0) {
        char b[700];
        eva_diag_format(&d, b, sizeof b);
        xp_msg(st, XR_ERROR, "not saved: %s (try :save FILE)", b);
    } else {
        xp_msg(st, XR_OK, "saved to %s (overwrote the opened file)", st->ses->path);
    }
    return XD_ALL;
}

static int h_export(xp_state *st, int key)
{
    char path[EVA_PATH_MAX];
    eva_diag d;
    int rc, gp = key == 'g';
    xp_export_name(st, gp ? ".gp" : ".csv", path, sizeof path);
    if (access(path, F_OK) == 0) { /* never overwrite a file unasked */
        char q[EVA_PATH_MAX + 64];
        snprintf(q, sizeof q, "./%s exists; overwrite it? (y/n)", path);
        if (xe_ask(st, q, "yn") != 'y') {
            xp_msg(st, XR_NORMAL, "not written: ./%s kept", path);
            return XD_ALL;
        }
    }
    rc = ses_export(st->ses, gp ? EVA_REPORT_GNUPLOT : EVA_REPORT_CSV, path, &d);
    if (rc < 0) {
        char b[700];
        eva_diag_format(&d, b, sizeof b);
        xp_msg(st, XR_ERROR, "export failed: %s", b);
    } else if (gp) {
        xp_msg(st, XR_OK, "wrote gnuplot script ./%s%s (gnuplot %s draws a PNG beside it)", path,
               rc > 0 ? " of the partial run" : "", path);
    } else {
        xp_msg(st, XR_OK, "wrote time series ./%s%s", path, rc > 0 ? " of the partial run" : "");
    }
    return XD_STATUS;
}

/* Pin the shown run as the baseline, or clear the pinned one. */
static int h_baseline(xp_state *st, int key)
{
    (void)key;
    if (st->base.have) {
        xb_clear(&st->base);
        xp_msg(st, XR_NORMAL, "baseline cleared");
    } else if (xb_pin(&st->base, st) != 0) {
        xp_msg(st, XR_ERROR, "no result to pin as a baseline");
    } else {
        xp_msg(st, XR_OK, "baseline pinned: the trace overlays it, the table shows differences "
                          "(b clears it)");
    }
    return XD_ALL;
}

static void cmd_where(const xp_state *st, int *y, int *x, int *w, void *arg)
{
    (void)st;
    (void)arg;
    *y = LINES - 1;
    *x = 0;
    *w = COLS;
}

static int h_command(xp_state *st, int key)
{
    char buf[256] = "";
    (void)key;
    if (!xe_edit_line(st, ":", buf, sizeof buf, cmd_where, NULL, 1))
        return XD_ALL;
    return xp_run_command(st, buf) | XD_ALL;
}

/* The status line in full: run outcome, error, last message. */
static int h_message(xp_state *st, int key)
{
    const eva_session *s = st->ses;
    char text[XP_LOG_N * 620 + 2048], b[800];
    size_t used = 0;
    (void)key;
    text[0] = '\0';
    if (s->run_state == EVA_OUTCOME_INVALID) {
        eva_diag_format(&s->run_err, b, sizeof b);
        used += (size_t)snprintf(text + used, sizeof text - used,
                                 "#The scenario cannot run:\n%s\n\nThe screen shows the last "
                                 "result that could be computed.\n\n", b);
    } else if (s->run_state == EVA_OUTCOME_FAILED) {
        const eva_result *r = &s->res;
        char why[400];
        sim_fail_msg f = {SIM_FAIL_TEXT_OF, NULL, 6, r->fail_t, r->duration,
                          r->fail_joint >= 0 && r->fail_joint < s->res_task.nq
                              ? s->res_task.joint[r->fail_joint].name : NULL,
                          r->fail_kind, r->fail_reason};
        sim_fail_text(why, sizeof why, &f);
        used += (size_t)snprintf(text + used, sizeof text - used,
                                 "#The simulation stopped early:\n%s\n"
                                 "\nThe samples up to then are shown.\n\n", why);
    } else if (s->run_state == EVA_OUTCOME_OK) {
        used += (size_t)snprintf(text + used, sizeof text - used,
                                 "#Last run: %s, %d samples, %.1f ms\n\n",
                                 s->sum.exceeded   ? "limits exceeded"
                                 : s->sum.at_limit ? "a joint at its limit (within tolerance)"
                                                   : "all joints within limits",
                                 s->res.n, s->run_ms);
    }
    if (st->log.n > 0 && used + 40 < sizeof text) {
        used += (size_t)snprintf(text + used, sizeof text - used,
                                 "#Messages, newest first (UTC):\n");
        xlg_format(&st->log, text + used, sizeof text - used);
    }
    xpg_pager(st, "status in full", text, 1);
    return XD_ALL | XD_LAYOUT;
}

static int h_quit(xp_state *st, int key)
{
    (void)key;
    if (ses_dirty(st->ses)) {
        int a = xe_ask(st, "you have unsaved edits; quit without saving? (y/n)", "yn");
        if (a != 'y') {
            xp_msg(st, XR_NORMAL, "not quitting (s saves)");
            return XD_ALL;
        }
    }
    return XD_QUIT;
}

static int h_redraw(xp_state *st, int key)
{
    (void)st;
    (void)key;
    clearok(curscr, TRUE);
    return XD_ALL | XD_LAYOUT;
}


static int h_path(xp_state *st, int key)
{
    return xsg_open(st, key);
}

static int h_vary(xp_state *st, int key)
{
    (void)key;
    return xs_toggle(st);
}

static int h_sweep(xp_state *st, int key)
{
    (void)key;
    return xs_open(st);
}

static int h_mouse(xp_state *st, int key)
{
    MEVENT ev;
    int row;
    double t;
    (void)key;
    if (getmouse(&ev) != OK || st->lay.too_small)
        return XD_STATUS;
    if (ev.bstate & BUTTON4_PRESSED)
        return xv_dispatch(st, &xm_view, XK(KEY_UP)) | XD_STATUS;
#ifdef BUTTON5_PRESSED
    if (ev.bstate & BUTTON5_PRESSED)
        return xv_dispatch(st, &xm_view, XK(KEY_DOWN)) | XD_STATUS;
#endif
    if (!(ev.bstate & (BUTTON1_PRESSED | BUTTON1_CLICKED)))
        return XD_STATUS;
    if (ev.x < st->lay.params.x + st->lay.params.w && ev.y >= st->lay.params.y &&
        ev.y < st->lay.params.y + st->lay.params.h) {
        st->focus = XP_PANE_PARAMS;
        row = xd_param_row_at(st, ev.y);
        if (row >= 0 && xpp_selectable(row))
            st->par.row = row;
        return XD_ALL;
    }
    if (ev.y >= st->lay.table.y && ev.y < st->lay.table.y + st->lay.table.h &&
        ev.x >= st->lay.table.x) {
        st->focus = XP_PANE_TABLE;
        row = xd_table_joint_at(st, ev.y);
        if (row >= 0)
            st->joint = row;
        return XD_ALL;
    }
    if (ev.y >= st->lay.trace.y && ev.y < st->lay.trace.y + st->lay.trace.h &&
        ev.x >= st->lay.trace.x && ev.x < st->lay.trace.x + st->lay.trace.w) {
        st->focus = XP_PANE_TRACE;
        if (xtr_time_at(st, ev.x, &t) == 0)
            st->cursor_t = t;
        xp_clamp_view(st);
        return XD_ALL;
    }
    return XD_STATUS;
}

/* A key the table does not bind. */
static int h_unbound(xp_state *st, int key)
{
    if (key < 0x110000 && key >= 32)
        xp_msg(st, XR_DIM, "no action on that key (? shows the keys)");
    return XD_STATUS;
}

/* ---- the view ------------------------------------------------------------ */

/* One animation step: advance the cursor by the real time elapsed. */
static int tick(xp_state *st)
{
    const eva_result *r = xp_result(st);
    xp_playback *pb = &st->play;
    double now = ses_now_ms(), t1;
    if (!pb->playing || !r || r->n <= 1) {
        pb->playing = 0;
        return 0;
    }
    t1 = r->t[r->n - 1];
    st->cursor_t += (now - pb->last_tick) / 1000.0 * pb->speed;
    pb->last_tick = now;
    if (st->cursor_t > t1)
        st->cursor_t = 0; /* loop */
    return XD_TRACE | XD_FIGURE;
}

/* Wait for keys briefly while playing (the frame rate), else twice a second. */
static int wait_ms(const xp_state *st)
{
    return st->play.playing ? 40 : 500;
}

static void draw(xp_state *st, int flags)
{
    if (st->lay.nq != xp_nrows(st) || st->lay.lines != LINES || st->lay.cols != COLS)
        flags |= XD_LAYOUT;
    if (flags & XD_LAYOUT) {
        xl_layout(st);
        erase();
        flags |= XD_ALL;
    }
    if (st->lay.too_small)
        xd_draw_too_small(st);
    else
        xd_draw(st, flags);
}

static const xp_key keys[] = {
    { { '?', XK(KEY_F(1)), 0 }, "? F1", "this help", "? help", xpg_help, 0 },
    { { XK(KEY_UP), 'k', 0 }, "Up k", "previous parameter / joint", NULL, h_up_down, 0 },
    { { XK(KEY_DOWN), 'j', 0 }, "Down j", "next parameter / joint", NULL, h_up_down, 0 },
    { { XK(KEY_LEFT), 'h', 0 }, "Left h", "time cursor back (1% of the run)", NULL, h_time, 0 },
    { { XK(KEY_RIGHT), 'l', 0 }, "Right l", "time cursor forward", NULL, h_time, 0 },
    { { 'H', XK(KEY_SLEFT), 0 }, "H S-Left", "time cursor back 10%", NULL, h_time, 0 },
    { { 'L', XK(KEY_SRIGHT), 0 }, "L S-Right", "time cursor forward 10%", NULL, h_time, 0 },
    { { XK(KEY_HOME), XK(KEY_END), 0 }, "Home End", "time cursor to start / end", NULL, h_time,
      0 },
    { { '\t', XK(KEY_BTAB), 0 }, "Tab S-Tab", "next / previous pane", NULL, h_tab, 0 },
    { { '\r', '\n', XK(KEY_ENTER), 0 }, "Enter", "edit the selected parameter", NULL, h_enter,
      0 },
    { { '+', '=', '-', 0 }, "+ -", "nudge the selected parameter up / down", NULL, h_nudge, 0 },
    { { '>', '<', XK(KEY_PPAGE), XK(KEY_NPAGE) }, "> < PgUp PgDn", "nudge by a large step",
      NULL, h_nudge, 0 },
    { { '1', '2', '3', 0 }, "1-9", "select joint 1-9", NULL, h_digit, 0 },
    { { '4', '5', '6', 0 }, NULL, NULL, NULL, h_digit, 0 },
    { { '7', '8', '9', 0 }, NULL, NULL, NULL, h_digit, 0 },
    { { 'm', 0 }, "m", "cycle the joint's mode (fixed, compliant, driven)", NULL, h_mode, 0 },
    { { 't', 0 }, "t", "trace: torque, angle, velocity, acceleration, strength %", NULL, h_qty, 0 },
    { { ' ', 0 }, "Space", "play / pause the figure", NULL, h_play, 0 },
    { { '[', ']', 0 }, "[ ]", "slower / faster playback", NULL, h_speed, 0 },
    { { 'u', 0 }, "u", "undo", NULL, h_undo, 0 },
    { { 'U', XK_CTRL('r'), 0 }, "U C-r", "redo", NULL, h_undo, 0 },
    { { 's', 0 }, "s", "save the scenario (asks before the first overwrite)", NULL, h_save, 0 },
    { { 'p', 0 }, "p", "path: the segment list (edit, add, delete, reorder segments)", NULL,
      h_path, 0 },
    { { 'v', 0 }, "v", "mark / unmark the parameter as a sweep key (two at most)", NULL, h_vary,
      0 },
    { { 'S', 0 }, "S", "sweep view: map of where the marked keys stay within limits", NULL,
      h_sweep, 0 },
    { { 'g', 0 }, "g", "export gnuplot script to ./NAME.gp", NULL, h_export, 0 },
    { { 'c', 0 }, "c", "export CSV time series to ./NAME.csv", NULL, h_export, 0 },
    { { ':', 0 }, ":", "command line: any script command (:set KEY VALUE, :help)", NULL,
      h_command, 0 },
    { { 'b', 0 }, "b", "pin the shown run as a baseline (again: clear it)", "b base",
      h_baseline, 0 },
    { { 'e', 0 }, "e", "show the status line in full and the message log", NULL, h_message,
      XKF_KEEPMSG },
    { { XK_CTRL('l'), 0 }, "C-l", "redraw the screen", NULL, h_redraw, XKF_ANYSIZE },
    { { 'q', 0 }, "q", "quit (asks when there are unsaved edits)", "q quit", h_quit,
      XKF_ANYSIZE },
    { { XK(KEY_MOUSE), 0 }, "mouse", "click a parameter, a joint row or a time in the trace",
      NULL, h_mouse, 0 },
    { { 0 }, "Up/Down", "in the limit table and trace select the joint", NULL, NULL, 0 },
};

const xp_view xm_view = {
    .title = "Keys (one table; the same keys work in every pane)",
    .keys = keys,
    .nkeys = (int)(sizeof keys / sizeof keys[0]),
    .draw = draw,
    .tick = tick,
    .wait_ms = wait_ms,
    .unbound = h_unbound,
    .after_key = XD_STATUS | XD_HEADER,
    .sized = 1,
    .clears_msg = 1,
};

/* explorer_keys.c — the one key table (keys, names, help text, handlers;
 * it also draws the `?` help), the inline line editor, y/n questions and a
 * scrollable pager. Handlers return XD_* redraw flags. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <curses.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

/* ---- handlers -------------------------------------------------------- */

static int sel_next(xp_state *st, int dir)
{
    int n = xpp_count(), i = st->param_row;
    do {
        i += dir;
    } while (i >= 0 && i < n && !xpp_selectable(i));
    if (i >= 0 && i < n)
        st->param_row = i;
    return XD_PARAMS;
}

static int h_up_down(xp_state *st, int key)
{
    int dir = (key == 'k' || key == XK(KEY_UP)) ? -1 : 1;
    int nj = st->ses->scn.njoint;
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
    int row = st->param_row;
    const xp_param *p;
    (void)key;
    if (st->focus == XP_PANE_TABLE) {
        /* jump to the joint's parameters */
        st->focus = XP_PANE_PARAMS;
        st->param_row = xpp_joint_row() + 1;
        return XD_ALL;
    }
    if (st->focus != XP_PANE_PARAMS)
        return 0;
    p = xpp_row(row);
    if (!p || p->kind == XPK_HEADING)
        return 0;
    xpp_key(st, row, key_name, sizeof key_name);
    xpp_edit_text(st, row, buf, sizeof buf);
    snprintf(prompt, sizeof prompt, "%s", "");
    if (!xk_edit_line(st, prompt, buf, sizeof buf, param_where, &row, 0))
        return XD_ALL;
    return xpp_apply_text(st, row, buf) | XD_ALL;
}

static int h_nudge(xp_state *st, int key)
{
    int dir = (key == '+' || key == '=' || key == '>' || key == XK(KEY_PPAGE)) ? 1 : -1;
    int big = key == '>' || key == '<' || key == XK(KEY_PPAGE) || key == XK(KEY_NPAGE);
    /* the selected parameter (highlighted on the left), whatever the pane */
    return xpp_nudge(st, st->param_row, dir, big) | XD_PARAMS | XD_STATUS;
}

static int h_digit(xp_state *st, int key)
{
    int j = key - '1';
    if (j >= st->ses->scn.njoint) {
        xp_msg(st, XR_WARN, "there are %d joints", st->ses->scn.njoint);
        return XD_STATUS;
    }
    st->joint = j;
    return XD_ALL;
}

static int h_mode(xp_state *st, int key)
{
    const eva_scenario *s = &st->ses->scn;
    char k[EVA_NAME_MAX + 40];
    (void)key;
    if (st->joint < 0 || st->joint >= s->njoint)
        return 0;
    snprintf(k, sizeof k, "joint.%s.mode", s->joint[st->joint].name);
    return xp_apply_set(st, k, scn_mode_name((eva_mode)(((int)s->joint[st->joint].mode + 1) % 3)));
}

static int h_qty(xp_state *st, int key)
{
    (void)key;
    st->qty = (st->qty + 1) % XQ_N;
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
    st->playing = !st->playing;
    st->last_tick = ses_now_ms();
    if (st->playing && st->cursor_t >= r->t[r->n - 1])
        st->cursor_t = 0;
    return XD_HEADER | XD_FIGURE | XD_TRACE;
}

static int h_speed(xp_state *st, int key)
{
    if (key == ']' && st->speed < 16)
        st->speed *= 2;
    else if (key == '[' && st->speed > 1.0 / 16)
        st->speed /= 2;
    xp_msg(st, XR_NORMAL, "playback speed %gx", st->speed);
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
        a = xk_ask(st, q, "yna");
        if (a == 'a') {
            char path[EVA_PATH_MAX];
            snprintf(path, sizeof path, "%s", st->ses->path);
            if (!xk_edit_line(st, "save as: ", path, sizeof path, NULL, NULL, 0) || !path[0]) {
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

/* <scenario basename without .eva>.EXT in the current directory */
void xk_export_name(const xp_state *st, const char *ext, char *buf, size_t n)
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

static int h_export(xp_state *st, int key)
{
    char path[EVA_PATH_MAX];
    eva_diag d;
    int rc, gp = key == 'g';
    xk_export_name(st, gp ? ".gp" : ".csv", path, sizeof path);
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
    if (!xk_edit_line(st, ":", buf, sizeof buf, cmd_where, NULL, 1))
        return XD_ALL;
    return xp_run_command(st, buf) | XD_ALL;
}

static int h_help(xp_state *st, int key);

/* The status line in full: run outcome, error, last message. */
static int h_message(xp_state *st, int key)
{
    const eva_session *s = st->ses;
    char text[4096], b[800];
    size_t used = 0;
    (void)key;
    text[0] = '\0';
    if (s->run_state == SES_RUN_INPUT) {
        eva_diag_format(&s->run_err, b, sizeof b);
        used += (size_t)snprintf(text + used, sizeof text - used,
                                 "#The scenario cannot run:\n%s\n\nThe screen shows the last "
                                 "result that could be computed.\n\n", b);
    } else if (s->run_state == SES_RUN_FAILED) {
        const eva_result *r = &s->res;
        used += (size_t)snprintf(text + used, sizeof text - used,
                                 "#The simulation stopped early:\nat t = %g s of %g s%s%s: %s\n"
                                 "\nThe samples up to then are shown.\n\n", r->fail_t,
                                 r->duration, r->fail_joint >= 0 ? ", joint " : "",
                                 r->fail_joint >= 0 && r->fail_joint < s->res_scn.njoint
                                     ? s->res_scn.joint[r->fail_joint].name : "",
                                 r->fail_reason);
    } else if (s->run_state == SES_RUN_OK) {
        used += (size_t)snprintf(text + used, sizeof text - used,
                                 "#Last run: %s, %d samples, %.1f ms\n\n",
                                 s->sum.exceeded ? "limits exceeded" : "all joints within limits",
                                 s->res.n, s->run_ms);
    }
    if (st->msg[0] && used < sizeof text)
        snprintf(text + used, sizeof text - used, "#Last message:\n%s\n", st->msg);
    xk_pager(st, "status in full", text, 1);
    return XD_ALL | XD_LAYOUT;
}

static int h_quit(xp_state *st, int key)
{
    (void)key;
    if (ses_dirty(st->ses)) {
        int a = xk_ask(st, "you have unsaved edits; quit without saving? (y/n)", "yn");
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

static int h_vary(xp_state *st, int key)
{
    (void)key;
    return xs_toggle(st);
}

static int h_sweep(xp_state *st, int key)
{
    (void)key;
    return xs_view(st);
}

const xp_key xp_keys[] = {
    { { '?', XK(KEY_F(1)), 0 }, "? F1", "this help", h_help },
    { { XK(KEY_UP), 'k', 0 }, "Up k", "previous parameter / joint", h_up_down },
    { { XK(KEY_DOWN), 'j', 0 }, "Down j", "next parameter / joint", h_up_down },
    { { XK(KEY_LEFT), 'h', 0 }, "Left h", "time cursor back (1% of the run)", h_time },
    { { XK(KEY_RIGHT), 'l', 0 }, "Right l", "time cursor forward", h_time },
    { { 'H', XK(KEY_SLEFT), 0 }, "H S-Left", "time cursor back 10%", h_time },
    { { 'L', XK(KEY_SRIGHT), 0 }, "L S-Right", "time cursor forward 10%", h_time },
    { { XK(KEY_HOME), XK(KEY_END), 0 }, "Home End", "time cursor to start / end", h_time },
    { { '\t', XK(KEY_BTAB), 0 }, "Tab S-Tab", "next / previous pane", h_tab },
    { { '\r', '\n', XK(KEY_ENTER), 0 }, "Enter", "edit the selected parameter", h_enter },
    { { '+', '=', '-', 0 }, "+ -", "nudge the selected parameter up / down", h_nudge },
    { { '>', '<', XK(KEY_PPAGE), XK(KEY_NPAGE) }, "> < PgUp PgDn", "nudge by a large step",
      h_nudge },
    { { '1', '2', '3', 0 }, "1-9", "select joint 1-9", h_digit },
    { { '4', '5', '6', 0 }, NULL, NULL, h_digit },
    { { '7', '8', '9', 0 }, NULL, NULL, h_digit },
    { { 'm', 0 }, "m", "cycle the joint's mode (fixed, compliant, driven)", h_mode },
    { { 't', 0 }, "t", "trace: torque, angle, velocity, acceleration", h_qty },
    { { ' ', 0 }, "Space", "play / pause the figure", h_play },
    { { '[', ']', 0 }, "[ ]", "slower / faster playback", h_speed },
    { { 'u', 0 }, "u", "undo", h_undo },
    { { 'U', XK_CTRL('r'), 0 }, "U C-r", "redo", h_undo },
    { { 's', 0 }, "s", "save the scenario (asks before the first overwrite)", h_save },
    { { 'v', 0 }, "v", "mark / unmark the parameter as a sweep key (two at most)", h_vary },
    { { 'S', 0 }, "S", "sweep view: map of where the marked keys stay within limits", h_sweep },
    { { 'g', 0 }, "g", "export gnuplot script to ./NAME.gp", h_export },
    { { 'c', 0 }, "c", "export CSV time series to ./NAME.csv", h_export },
    { { ':', 0 }, ":", "command line: any script command (:set KEY VALUE, :help)", h_command },
    { { 'e', 0 }, "e", "show the status line (error, message) in full", h_message },
    { { XK_CTRL('l'), 0 }, "C-l", "redraw the screen", h_redraw },
    { { 'q', 0 }, "q", "quit (asks when there are unsaved edits)", h_quit },
};
const int xp_nkeys = (int)(sizeof xp_keys / sizeof xp_keys[0]);

int xk_dispatch(xp_state *st, int key)
{
    int i, k;
    for (i = 0; i < xp_nkeys; i++)
        for (k = 0; k < 4 && xp_keys[i].keys[k]; k++)
            if (xp_keys[i].keys[k] == key)
                return xp_keys[i].fn(st, key);
    return -1;
}

/* ---- pager (help, command output) --------------------------------------- */

/* Word-wrap text to `width` columns (malloc'd; lines starting with '#'
 * keep the mark on their continuation lines). */
static char *wrap(const char *text, int width)
{
    size_t n = strlen(text), o = 0;
    char *out = malloc(n * 3 + 16); /* a cut every >= 5 chars adds <= 2 */
    const char *p = text;
    if (!out)
        return NULL;
    if (width < 10)
        width = 10;
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        int head = p[0] == '#';
        while (len > (size_t)width) {
            size_t cut = (size_t)width;
            while (cut > (size_t)width / 2 && p[cut] != ' ')
                cut--;
            if (p[cut] != ' ')
                cut = (size_t)width;
            memcpy(out + o, p, cut);
            o += cut;
            out[o++] = '\n';
            if (head)
                out[o++] = '#';
            while (cut < len && p[cut] == ' ')
                cut++;
            p += cut;
            len -= cut;
        }
        memcpy(out + o, p, len);
        o += len;
        out[o++] = '\n';
        p += len;
        if (*p == '\n')
            p++;
    }
    out[o] = '\0';
    return out;
}

void xk_pager(xp_state *st, const char *title, const char *orig, int prose)
{
    int top = 0, left = 0, nlines = 1, widest = 0, wrapped_for = -1;
    const char *p, *text = orig;
    char *owned = NULL;
    for (;;) {
        int y, line, key, page = LINES - 2;
        char foot[200];
        if (wrapped_for != COLS) {
            /* prose is word-wrapped to the width; tables scroll sideways */
            free(owned);
            owned = prose ? wrap(orig, COLS - 3) : NULL;
            text = owned ? owned : orig;
            wrapped_for = COLS;
            nlines = 1;
            widest = 0;
            for (p = text; *p;) {
                const char *nl = strchr(p, '\n');
                int len = (int)(nl ? nl - p : (long)strlen(p));
                if (len > widest)
                    widest = len;
                if (!nl)
                    break;
                p = nl + 1;
                if (*p)
                    nlines++;
            }
        }
        erase();
        xt_fill(0, 0, COLS, XR_HEADER);
        xt_put(0, 1, COLS - 2, XR_HEADER, title);
        if (top > nlines - page)
            top = nlines - page;
        if (top < 0)
            top = 0;
        if (left > widest - (COLS - 2))
            left = widest - (COLS - 2);
        if (left < 0)
            left = 0;
        p = text;
        for (line = 0; line < top && *p; line++) {
            const char *nl = strchr(p, '\n');
            p = nl ? nl + 1 : p + strlen(p);
        }
        for (y = 1; y < LINES - 1 && *p; y++) {
            const char *nl = strchr(p, '\n');
            size_t len = nl ? (size_t)(nl - p) : strlen(p), skip = 0;
            char buf[1024];
            xp_role role = XR_NORMAL;
            if (len >= sizeof buf)
                len = sizeof buf - 1;
            memcpy(buf, p, len);
            buf[len] = '\0';
            if (prose && buf[0] == '#') {
                role = XR_KEY;
                buf[0] = ' ';
            }
            /* skip `left` characters (not bytes) */
            {
                int k;
                mbstate_t ps;
                memset(&ps, 0, sizeof ps);
                for (k = 0; k < left && skip < len; k++) {
                    size_t m = mbrlen(buf + skip, len - skip, &ps);
                    skip += (m == (size_t)-1 || m == (size_t)-2 || m == 0) ? 1 : m;
                }
            }
            xt_put(y, 1, COLS - 2, role, buf + skip);
            p = nl ? nl + 1 : p + strlen(p);
        }
        snprintf(foot, sizeof foot, " %s%s q/Esc/Enter close",
                 nlines > page ? "Up/Down/PgUp/PgDn/Space scroll " : "",
                 widest > COLS - 2 ? "Left/Right scroll sideways " : "");
        xt_fill(LINES - 1, 0, COLS, XR_DIM);
        xt_put(LINES - 1, 0, COLS, XR_DIM, foot);
        refresh();
        timeout(250);
        for (;;) {
            if (xt_signal_pending()) {
                free(owned);
                return;
            }
            if (xt_getkey(&key) == 0)
                break;
        }
        if (key == XK(KEY_RESIZE)) {
            xd_layout(st);
            continue;
        }
        if (key == 'j' || key == XK(KEY_DOWN))
            top++;
        else if (key == 'k' || key == XK(KEY_UP))
            top--;
        else if (key == 'l' || key == XK(KEY_RIGHT))
            left += 8;
        else if (key == 'h' || key == XK(KEY_LEFT))
            left -= 8;
        else if ((key == ' ' || key == XK(KEY_NPAGE)) && nlines > page)
            top += page - 1;
        else if (key == XK(KEY_PPAGE) || key == 'b')
            top -= page - 1;
        else if (key == XK(KEY_HOME) || key == 'g')
            top = left = 0;
        else if (key == XK(KEY_END) || key == 'G')
            top = nlines;
        else if (key == XK(KEY_MOUSE)) {
            MEVENT ev;
            if (getmouse(&ev) == OK) {
                if (ev.bstate & BUTTON4_PRESSED)
                    top -= 3;
#ifdef BUTTON5_PRESSED
                else if (ev.bstate & BUTTON5_PRESSED)
                    top += 3;
#endif
            }
        } else {
            free(owned);
            return;
        }
    }
}

static int h_help(xp_state *st, int key)
{
    static char text[8192];
    size_t used = 0;
    int i;
    const char *p;
    (void)key;
    used += (size_t)snprintf(text + used, sizeof text - used,
                             "#Keys (one table; the same keys work in every pane)\n");
    for (i = 0; i < xp_nkeys && used < sizeof text; i++) {
        if (!xp_keys[i].name)
            continue;
        used += (size_t)snprintf(text + used, sizeof text - used, "  %-14s %s\n",
                                 xp_keys[i].name, xp_keys[i].help);
    }
    if (used < sizeof text)
        used += (size_t)snprintf(text + used, sizeof text - used,
                                 "  %-14s %s\n  %-14s %s\n", "mouse", "click a parameter, "
                                 "a joint row or a time in the trace",
                                 "Up/Down", "in the limit table and trace select the joint");
    if (used < sizeof text)
        used += (size_t)snprintf(text + used, sizeof text - used,
                                 "\n#Commands after ':' (as in 'evadyn script')\n");
    for (p = ses_help_text; *p && used + 3 < sizeof text;) {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        used += (size_t)snprintf(text + used, sizeof text - used, "  %.*s\n", (int)len, p);
        p = nl ? nl + 1 : p + len;
    }
    if (used < sizeof text)
        snprintf(text + used, sizeof text - used,
                 "  %-19s %s\n\n#Every edit re-runs the simulation at once. The status line shows the\n"
                 "#run time, the status and any error; when a run cannot start the last good\n"
                 "#result stays on screen beside the error.\n",
                 "q", "quit (like the q key)");
    xk_pager(st, "evadyn explorer help", text, 1);
    return XD_ALL | XD_LAYOUT;
}

/* ---- y/n question ------------------------------------------------------- */

int xk_ask(xp_state *st, const char *question, const char *keys)
{
    int key;
    for (;;) {
        if (!st->lay.too_small)
            xd_draw(st, XD_ALL);
        xt_fill(LINES - 1, 0, COLS, XR_WARN);
        xt_put(LINES - 1, 0, COLS, XR_WARN, question);
        refresh();
        timeout(250);
        for (;;) {
            if (xt_signal_pending())
                return 0;
            if (xt_getkey(&key) == 0)
                break;
        }
        if (key == XK(KEY_RESIZE)) {
            xd_layout(st);
            clear();
            continue;
        }
        if (key == 27 || key == XK_CTRL('g') || key == XK_CTRL('c'))
            return 0;
        if (key > 0 && key < 128 && strchr(keys, key))
            return key;
        if (key > 0 && key < 128 && strchr(keys, key + 'a' - 'A') && key >= 'A' && key <= 'Z')
            return key + 'a' - 'A';
    }
}

/* ---- line editor --------------------------------------------------------- */

int xk_edit_line(xp_state *st, const char *prompt, char *buf, size_t n,
                 void (*where)(const xp_state *, int *y, int *x, int *w, void *), void *arg,
                 int use_history)
{
    wchar_t line[256];
    int len, cur, scroll = 0, hist = st->ncmd_hist, key;
    char saved[256] = "";
    {
        mbstate_t ps;
        const char *src = buf;
        size_t k;
        memset(&ps, 0, sizeof ps);
        k = mbsrtowcs(line, &src, sizeof line / sizeof line[0] - 1, &ps);
        len = k == (size_t)-1 ? 0 : (int)k;
        line[len] = 0;
    }
    cur = len;
    curs_set(1);
    for (;;) {
        int y, x, w, pw, fw, i, cx = 0;
        if (!st->lay.too_small)
            xd_draw(st, XD_ALL);
        if (where)
            where(st, &y, &x, &w, arg);
        else {
            y = LINES - 1;
            x = 0;
            w = COLS;
        }
        xt_fill(y, x, w, XR_EDIT);
        pw = xt_putc(y, x, w, XR_EDIT, prompt);
        fw = w - pw - 1;
        if (fw < 1)
            fw = 1;
        if (cur < scroll)
            scroll = cur;
        while (scroll < cur) {
            int width = 0;
            for (i = scroll; i < cur; i++)
                width += wcwidth(line[i]) > 0 ? wcwidth(line[i]) : 1;
            if (width < fw)
                break;
            scroll++;
        }
        attrset(xt_attr(XR_EDIT));
        {
            int used = 0;
            for (i = scroll; i < len; i++) {
                int cw = wcwidth(line[i]) > 0 ? wcwidth(line[i]) : 1;
                if (used + cw > fw)
                    break;
                mvaddnwstr(y, x + pw + used, &line[i], 1);
                if (i < cur)
                    cx = used + cw;
                used += cw;
            }
            if (cur <= scroll)
                cx = 0;
        }
        attrset(A_NORMAL);
        move(y, x + pw + cx);
        refresh();
        timeout(250);
        for (;;) {
            if (xt_signal_pending()) {
                curs_set(0);
                return 0;
            }
            if (xt_getkey(&key) == 0)
                break;
        }
        switch (key) {
        case '\r': case '\n': case XK(KEY_ENTER): {
            mbstate_t ps;
            const wchar_t *src = line;
            size_t k;
            memset(&ps, 0, sizeof ps);
            line[len] = 0;
            k = wcsrtombs(buf, &src, n - 1, &ps);
            if (k == (size_t)-1)
                k = 0;
            buf[k] = '\0';
            curs_set(0);
            if (use_history && buf[0]) {
                if (st->ncmd_hist == 16) {
                    memmove(st->cmd_hist[0], st->cmd_hist[1], sizeof st->cmd_hist[0] * 15);
                    st->ncmd_hist--;
                }
                snprintf(st->cmd_hist[st->ncmd_hist++], sizeof st->cmd_hist[0], "%s", buf);
            }
            return 1;
        }
        case 27: case XK_CTRL('g'):
            curs_set(0);
            return 0;
        case XK(KEY_LEFT): case XK_CTRL('b'):
            if (cur > 0)
                cur--;
            break;
        case XK(KEY_RIGHT): case XK_CTRL('f'):
            if (cur < len)
                cur++;
            break;
        case XK(KEY_HOME): case XK_CTRL('a'):
            cur = 0;
            break;
        case XK(KEY_END): case XK_CTRL('e'):
            cur = len;
            break;
        case XK(KEY_BACKSPACE): case 127: case 8:
            if (cur > 0) {
                memmove(&line[cur - 1], &line[cur], sizeof line[0] * (size_t)(len - cur));
                cur--;
                len--;
            } else if (len == 0) {
                curs_set(0);
                return 0; /* backspace on an empty line leaves, as in vi */
            }
            break;
        case XK(KEY_DC): case XK_CTRL('d'):
            if (cur < len) {
                memmove(&line[cur], &line[cur + 1], sizeof line[0] * (size_t)(len - cur - 1));
                len--;
            }
            break;
        case XK_CTRL('u'):
            memmove(&line[0], &line[cur], sizeof line[0] * (size_t)(len - cur));
            len -= cur;
            cur = 0;
            break;
        case XK_CTRL('k'):
            len = cur;
            break;
        case XK_CTRL('w'): {
            int s = cur;
            while (s > 0 && line[s - 1] == L' ')
                s--;
            while (s > 0 && line[s - 1] != L' ')
                s--;
            memmove(&line[s], &line[cur], sizeof line[0] * (size_t)(len - cur));
            len -= cur - s;
            cur = s;
            break;
        }
        case XK(KEY_UP): case XK(KEY_DOWN):
            if (use_history && st->ncmd_hist > 0) {
                mbstate_t ps;
                const char *src;
                size_t k;
                if (hist == st->ncmd_hist) {
                    /* remember what was typed */
                    const wchar_t *ws = line;
                    mbstate_t ps2;
                    memset(&ps2, 0, sizeof ps2);
                    line[len] = 0;
                    k = wcsrtombs(saved, &ws, sizeof saved - 1, &ps2);
                    saved[k == (size_t)-1 ? 0 : k] = '\0';
                }
                hist += key == XK(KEY_UP) ? -1 : 1;
                if (hist < 0)
                    hist = 0;
                if (hist > st->ncmd_hist)
                    hist = st->ncmd_hist;
                src = hist == st->ncmd_hist ? saved : st->cmd_hist[hist];
                memset(&ps, 0, sizeof ps);
                k = mbsrtowcs(line, &src, sizeof line / sizeof line[0] - 1, &ps);
                len = k == (size_t)-1 ? 0 : (int)k;
                cur = len;
            }
            break;
        case XK(KEY_RESIZE):
            xd_layout(st);
            clear();
            break;
        default:
            if (key >= 32 && key < 0x110000 && key != 127 && len < (int)(sizeof line / sizeof line[0]) - 1) {
                memmove(&line[cur + 1], &line[cur], sizeof line[0] * (size_t)(len - cur));
                line[cur++] = (wchar_t)key;
                len++;
            }
            break;
        }
    }
}

/* explorer_edit.c — overlay views on one line: the line editor (htop's
 * LineEditor: readline-like keys, ':' history) and y/n questions. Both draw
 * over the view beneath them and keep their state in xp_state. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <curses.h>
#include <stdio.h>
#include <string.h>
#include <wchar.h>

#define LINE_MAX_CHARS ((int)(sizeof ((xp_edit_view *)0)->line / sizeof(wchar_t)))

/* ---- line editor --------------------------------------------------------- */

/* Multibyte text into the editor's line; cursor at its end. */
static void set_text(xp_edit_view *e, const char *text)
{
    mbstate_t ps;
    size_t k;
    memset(&ps, 0, sizeof ps);
    k = mbsrtowcs(e->line, &text, (size_t)LINE_MAX_CHARS - 1, &ps);
    e->len = k == (size_t)-1 ? 0 : (int)k;
    e->line[e->len] = 0;
    e->cur = e->len;
}

/* The editor's line as multibyte text into buf (n bytes). */
static void get_text(xp_edit_view *e, char *buf, size_t n)
{
    mbstate_t ps;
    const wchar_t *src = e->line;
    size_t k;
    memset(&ps, 0, sizeof ps);
    e->line[e->len] = 0;
    k = wcsrtombs(buf, &src, n - 1, &ps);
    buf[k == (size_t)-1 ? 0 : k] = '\0';
}

static int char_w(wchar_t c)
{
    return wcwidth(c) > 0 ? wcwidth(c) : 1;
}

static void edit_draw(xp_state *st, int flags)
{
    xp_edit_view *e = &st->edit;
    int y, x, w, pw, fw, i, cx = 0, used = 0;
    (void)flags;
    if (e->where)
        e->where(st, &y, &x, &w, e->where_arg);
    else {
        y = LINES - 1;
        x = 0;
        w = COLS;
    }
    xt_fill(y, x, w, XR_EDIT);
    pw = xt_putc(y, x, w, XR_EDIT, e->prompt);
    fw = w - pw - 1;
    if (fw < 1)
        fw = 1;
    /* scroll so that the cursor is in the field */
    if (e->cur < e->scroll)
        e->scroll = e->cur;
    while (e->scroll < e->cur) {
        int width = 0;
        for (i = e->scroll; i < e->cur; i++)
            width += char_w(e->line[i]);
        if (width < fw)
            break;
        e->scroll++;
    }
    attrset(xt_attr(XR_EDIT));
    for (i = e->scroll; i < e->len; i++) {
        int cw = char_w(e->line[i]);
        if (used + cw > fw)
            break;
        mvaddnwstr(y, x + pw + used, &e->line[i], 1);
        if (i < e->cur)
            cx = used + cw;
        used += cw;
    }
    if (e->cur <= e->scroll)
        cx = 0;
    attrset(A_NORMAL);
    move(y, x + pw + cx); /* the terminal's cursor, drawn last */
}

static int h_accept(xp_state *st, int key)
{
    xp_edit_view *e = &st->edit;
    xp_history *h = &st->cmd;
    (void)key;
    get_text(e, e->buf, e->n);
    if (e->use_history && e->buf[0]) {
        if (h->n == XP_HIST) {
            memmove(h->line[0], h->line[1], sizeof h->line[0] * (XP_HIST - 1));
            h->n--;
        }
        snprintf(h->line[h->n++], sizeof h->line[0], "%s", e->buf);
    }
    e->accepted = 1;
    return XD_CLOSE;
}

static int h_cancel(xp_state *st, int key)
{
    (void)st;
    (void)key;
    return XD_CLOSE;
}

static int h_move(xp_state *st, int key)
{
    xp_edit_view *e = &st->edit;
    if ((key == XK(KEY_LEFT) || key == XK_CTRL('b')) && e->cur > 0)
        e->cur--;
    else if ((key == XK(KEY_RIGHT) || key == XK_CTRL('f')) && e->cur < e->len)
        e->cur++;
    else if (key == XK(KEY_HOME) || key == XK_CTRL('a'))
        e->cur = 0;
    else if (key == XK(KEY_END) || key == XK_CTRL('e'))
        e->cur = e->len;
    return XD_STATUS;
}

/* Remove characters [from, to) of the line. */
static void cut(xp_edit_view *e, int from, int to)
{
    memmove(&e->line[from], &e->line[to], sizeof e->line[0] * (size_t)(e->len - to));
    e->len -= to - from;
    if (e->cur > to)
        e->cur -= to - from;
    else if (e->cur > from)
        e->cur = from;
}

static int h_backspace(xp_state *st, int key)
{
    xp_edit_view *e = &st->edit;
    (void)key;
    if (e->cur > 0)
        cut(e, e->cur - 1, e->cur);
    else if (e->len == 0)
        return XD_CLOSE; /* backspace on an empty line leaves, as in vi */
    return XD_STATUS;
}

static int h_kill(xp_state *st, int key)
{
    xp_edit_view *e = &st->edit;
    if (key == XK(KEY_DC) || key == XK_CTRL('d')) {
        if (e->cur < e->len)
            cut(e, e->cur, e->cur + 1);
    } else if (key == XK_CTRL('u')) {
        cut(e, 0, e->cur);
    } else if (key == XK_CTRL('k')) {
        e->len = e->cur;
    } else { /* C-w: the word before the cursor */
        int s = e->cur;
        while (s > 0 && e->line[s - 1] == L' ')
            s--;
        while (s > 0 && e->line[s - 1] != L' ')
            s--;
        cut(e, s, e->cur);
    }
    return XD_STATUS;
}

static int h_history(xp_state *st, int key)
{
    xp_edit_view *e = &st->edit;
    const xp_history *h = &st->cmd;
    if (!e->use_history || h->n == 0)
        return 0;
    if (e->hist == h->n)
        get_text(e, e->saved, sizeof e->saved); /* remember what was typed */
    e->hist += key == XK(KEY_UP) ? -1 : 1;
    if (e->hist < 0)
        e->hist = 0;
    if (e->hist > h->n)
        e->hist = h->n;
    set_text(e, e->hist == h->n ? e->saved : h->line[e->hist]);
    return XD_STATUS;
}

static int h_insert(xp_state *st, int key)
{
    xp_edit_view *e = &st->edit;
    if (key >= 32 && key < 0x110000 && key != 127 && e->len < LINE_MAX_CHARS - 1) {
        memmove(&e->line[e->cur + 1], &e->line[e->cur],
                sizeof e->line[0] * (size_t)(e->len - e->cur));
        e->line[e->cur++] = (wchar_t)key;
        e->len++;
    }
    return XD_STATUS;
}

static const xp_key edit_keys[] = {
    { { '\r', '\n', XK(KEY_ENTER), 0 }, "Enter", "accept", NULL, h_accept, 0 },
    { { 27, XK_CTRL('g'), 0 }, "Esc C-g", "cancel", NULL, h_cancel, 0 },
    { { XK(KEY_LEFT), XK_CTRL('b'), XK(KEY_RIGHT), XK_CTRL('f') }, "Left Right", "move",
      NULL, h_move, 0 },
    { { XK(KEY_HOME), XK_CTRL('a'), XK(KEY_END), XK_CTRL('e') }, "Home End", "to start / end",
      NULL, h_move, 0 },
    { { XK(KEY_BACKSPACE), 127, 8, 0 }, "Backspace", "delete before the cursor", NULL,
      h_backspace, 0 },
    { { XK(KEY_DC), XK_CTRL('d'), XK_CTRL('u'), XK_CTRL('k') }, "Del C-u C-k",
      "delete at / before / after the cursor", NULL, h_kill, 0 },
    { { XK_CTRL('w'), 0 }, "C-w", "delete the word before the cursor", NULL, h_kill, 0 },
    { { XK(KEY_UP), XK(KEY_DOWN), 0 }, "Up Down", "command history", NULL, h_history, 0 },
};

static const xp_view edit_view = {
    .title = "Line editor",
    .keys = edit_keys,
    .nkeys = (int)(sizeof edit_keys / sizeof edit_keys[0]),
    .draw = edit_draw,
    .unbound = h_insert,
    .overlay = 1,
};

int xe_edit_line(xp_state *st, const char *prompt, char *buf, size_t n, xp_where_fn where,
                 void *arg, int use_history)
{
    xp_edit_view *e = &st->edit;
    memset(e, 0, sizeof *e);
    e->prompt = prompt;
    e->buf = buf;
    e->n = n;
    e->where = where;
    e->where_arg = arg;
    e->use_history = use_history;
    e->hist = st->cmd.n;
    set_text(e, buf);
    curs_set(1);
    xv_run(st, &edit_view);
    curs_set(0);
    return e->accepted;
}

/* ---- y/n question ------------------------------------------------------- */

static void ask_draw(xp_state *st, int flags)
{
    (void)flags;
    xt_fill(LINES - 1, 0, COLS, XR_WARN);
    xt_put(LINES - 1, 0, COLS, XR_WARN, st->ask.question);
}

/* Every key comes here: an answer (either case) or a cancel closes. */
static int h_answer(xp_state *st, int key)
{
    xp_ask_view *a = &st->ask;
    if (key == 27 || key == XK_CTRL('g') || key == XK_CTRL('c'))
        return XD_CLOSE;
    if (key > 0 && key < 128 && strchr(a->keys, key)) {
        a->answer = key;
        return XD_CLOSE;
    }
    if (key >= 'A' && key <= 'Z' && strchr(a->keys, key + 'a' - 'A')) {
        a->answer = key + 'a' - 'A';
        return XD_CLOSE;
    }
    return 0;
}

static const xp_view ask_view = {
    .title = "Question",
    .keys = NULL,
    .nkeys = 0,
    .draw = ask_draw,
    .unbound = h_answer,
    .overlay = 1,
};

int xe_ask(xp_state *st, const char *question, const char *keys)
{
    st->ask.question = question;
    st->ask.keys = keys;
    st->ask.answer = 0;
    xv_run(st, &ask_view);
    return st->ask.answer;
}

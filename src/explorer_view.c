/* explorer_view.c — the explorer's one event loop (htop's ScreenManager):
 * a stack of views, each a draw function and a key table. The loop draws
 * the top view, waits for a key (or a timer tick), looks the key up in the
 * view's table and runs its handler, which answers with XD_* redraw flags;
 * XD_CLOSE pops the view. Footers and the `?` help are generated from the
 * same tables, so a key added to a table is bound, listed and explained at
 * once. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <assert.h>
#include <curses.h>
#include <stdio.h>
#include <string.h>

const xp_view *const xv_help_views[] = { &xm_view, &xsg_view, &xs_view };
const int xv_nhelp_views = (int)(sizeof xv_help_views / sizeof xv_help_views[0]);

const xp_key *xv_lookup(const xp_view *v, int key)
{
    int i, k;
    for (i = 0; i < v->nkeys; i++)
        for (k = 0; k < 4 && v->keys[i].keys[k]; k++)
            if (v->keys[i].keys[k] == key)
                return &v->keys[i];
    return NULL;
}

int xv_dispatch(xp_state *st, const xp_view *v, int key)
{
    const xp_key *k = xv_lookup(v, key);
    if (k)
        return k->fn(st, key);
    return v->unbound ? v->unbound(st, key) : -1;
}

void xv_footer(const xp_view *v, char *buf, size_t n)
{
    size_t used = 0;
    int i;
    buf[0] = '\0';
    for (i = 0; i < v->nkeys && used < n; i++)
        if (v->keys[i].foot)
            used += (size_t)snprintf(buf + used, n - used, "%s%s", used ? "  " : " ",
                                     v->keys[i].foot);
}

/* Append printf output to buf (size n, *used bytes in use), clipped. */
static void add(char *buf, size_t n, size_t *used, const char *fmt, const char *a,
                const char *b)
{
    if (*used + 1 >= n)
        return;
    *used += (size_t)snprintf(buf + *used, n - *used, fmt, a, b);
    if (*used >= n)
        *used = n - 1;
}

void xv_help_text(char *buf, size_t n)
{
    const char *p;
    size_t used = 0;
    int v, i;
    buf[0] = '\0';
    for (v = 0; v < xv_nhelp_views; v++) {
        const xp_view *view = xv_help_views[v];
        add(buf, n, &used, "%s#%s\n", v ? "\n" : "", view->title);
        for (i = 0; i < view->nkeys; i++)
            if (view->keys[i].name)
                add(buf, n, &used, "  %-14s %s\n", view->keys[i].name, view->keys[i].help);
    }
    add(buf, n, &used, "%s%s", "\n#Commands after ':' (as in 'evadyn script')\n", "");
    for (p = ses_help_text; *p;) {
        const char *nl = strchr(p, '\n');
        size_t len = nl ? (size_t)(nl - p) : strlen(p);
        char line[300];
        snprintf(line, sizeof line, "%.*s", (int)len, p);
        add(buf, n, &used, "  %s%s\n", line, "");
        p = nl ? nl + 1 : p + len;
    }
    add(buf, n, &used, "  %-19s %s\n\n#Every edit re-runs the simulation at once. The status "
                       "line shows the\n#run time, the status and any error; when a run cannot "
                       "start the last good\n#result stays on screen beside the error.\n",
        "q", "quit (like the q key)");
}

/* Draw stack entry i: an overlay first draws what lies beneath it. */
static void draw_at(xp_state *st, int i, int flags)
{
    const xp_view *v = st->view[i];
    if (v->overlay && i > 0)
        draw_at(st, i - 1, flags | XD_ALL);
    v->draw(st, flags);
}

void xv_draw(xp_state *st, int flags)
{
    if (st->depth > 0)
        draw_at(st, st->depth - 1, flags);
}

/* One key for view v: the too-small filter, the message, the handler. */
static int key_press(xp_state *st, const xp_view *v, int key)
{
    const xp_key *k = xv_lookup(v, key);
    int flags;
    if (key == XK(KEY_RESIZE))
        return XD_ALL | XD_LAYOUT;
    if (v->sized && st->lay.too_small)
        return k && (k->flags & XKF_ANYSIZE) ? k->fn(st, key) : 0;
    if (v->clears_msg && !(k && (k->flags & XKF_KEEPMSG)))
        st->msg.text[0] = '\0';
    flags = k ? k->fn(st, key) : v->unbound ? v->unbound(st, key) : 0;
    return (flags < 0 ? XD_STATUS : flags) | v->after_key;
}

int xv_run(xp_state *st, const xp_view *v)
{
    int flags = XD_ALL | XD_LAYOUT;
    assert(st->depth < XP_MAX_VIEWS);
    st->view[st->depth++] = v;
    for (;;) {
        int key, sig, ms;
        if (flags & (XD_QUIT | XD_CLOSE))
            break;
        if (flags) {
            xv_draw(st, flags);
            refresh();
        }
        ms = v->wait_ms ? v->wait_ms(st) : 250;
        timeout(ms);
        if (xt_getkey(&key) != 0)
            key = 0;
        if ((sig = xt_signal_pending()) != 0)
            xp_die_by_signal(st, sig);
        flags = key ? key_press(st, v, key) : 0;
        if ((sig = xt_signal_pending()) != 0)
            xp_die_by_signal(st, sig);
        if (v->tick && key != XK(KEY_RESIZE))
            flags |= v->tick(st);
    }
    st->depth--;
    return flags & ~XD_CLOSE;
}

/* explorer_pager.c — the pager (htop's InfoScreen): scrollable full-screen
 * text for the help, command output and the status in full. A view with its
 * own key table; any key not in it closes the pager. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <curses.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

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

/* Wrap the text for the current width (prose) and count its lines. */
static void rewrap(xp_pager_view *pg)
{
    const char *p;
    free(pg->owned);
    pg->owned = pg->prose ? wrap(pg->orig, COLS - 3) : NULL;
    pg->text = pg->owned ? pg->owned : pg->orig;
    pg->wrapped_for = COLS;
    pg->nlines = 1;
    pg->widest = 0;
    for (p = pg->text; *p;) {
        const char *nl = strchr(p, '\n');
        int len = (int)(nl ? nl - p : (long)strlen(p));
        if (len > pg->widest)
            pg->widest = len;
        if (!nl)
            break;
        p = nl + 1;
        if (*p)
            pg->nlines++;
    }
}

/* One line of the text at screen row y, `left` characters scrolled off. */
static void draw_line(const xp_pager_view *pg, int y, const char *p, size_t len)
{
    char buf[1024];
    size_t skip = 0;
    xp_role role = XR_NORMAL;
    mbstate_t ps;
    int k;
    if (len >= sizeof buf)
        len = sizeof buf - 1;
    memcpy(buf, p, len);
    buf[len] = '\0';
    if (pg->prose && buf[0] == '#') {
        role = XR_KEY;
        buf[0] = ' ';
    }
    memset(&ps, 0, sizeof ps);
    for (k = 0; k < pg->left && skip < len; k++) { /* characters, not bytes */
        size_t m = mbrlen(buf + skip, len - skip, &ps);
        skip += (m == (size_t)-1 || m == (size_t)-2 || m == 0) ? 1 : m;
    }
    xt_put(y, 1, COLS - 2, role, buf + skip);
}

/* Start at the first line that begins with pg->seek (once). */
static void seek_line(xp_pager_view *pg)
{
    const char *p = pg->text;
    int line = 0;
    size_t n = strlen(pg->seek);
    while (*p && strncmp(p, pg->seek, n) != 0) {
        const char *nl = strchr(p, '\n');
        if (!nl)
            break;
        p = nl + 1;
        line++;
    }
    if (*p)
        pg->top = line;
    pg->seek = NULL;
}

static void pager_draw(xp_state *st, int flags)
{
    xp_pager_view *pg = &st->pager;
    int y, line, page = LINES - 2;
    const char *p;
    char foot[200];
    (void)flags;
    if (pg->wrapped_for != COLS)
        rewrap(pg); /* prose is word-wrapped to the width; tables scroll sideways */
    if (pg->seek)
        seek_line(pg);
    erase();
    xt_fill(0, 0, COLS, XR_HEADER);
    xt_put(0, 1, COLS - 2, XR_HEADER, pg->title);
    if (pg->top > pg->nlines - page)
        pg->top = pg->nlines - page;
    if (pg->top < 0)
        pg->top = 0;
    if (pg->left > pg->widest - (COLS - 2))
        pg->left = pg->widest - (COLS - 2);
    if (pg->left < 0)
        pg->left = 0;
    p = pg->text;
    for (line = 0; line < pg->top && *p; line++) {
        const char *nl = strchr(p, '\n');
        p = nl ? nl + 1 : p + strlen(p);
    }
    for (y = 1; y < LINES - 1 && *p; y++) {
        const char *nl = strchr(p, '\n');
        draw_line(pg, y, p, nl ? (size_t)(nl - p) : strlen(p));
        p = nl ? nl + 1 : p + strlen(p);
    }
    /* the footer says only what applies to this text */
    snprintf(foot, sizeof foot, " %s%s q/Esc/Enter close",
             pg->nlines > page ? "Up/Down/PgUp/PgDn/Space scroll " : "",
             pg->widest > COLS - 2 ? "Left/Right scroll sideways " : "");
    xt_fill(LINES - 1, 0, COLS, XR_DIM);
    xt_put(LINES - 1, 0, COLS, XR_DIM, foot);
}

/* ---- keys ------------------------------------------------------------- */

static int h_line(xp_state *st, int key)
{
    st->pager.top += key == 'j' || key == XK(KEY_DOWN) ? 1 : -1;
    return XD_ALL;
}

static int h_side(xp_state *st, int key)
{
    st->pager.left += key == 'l' || key == XK(KEY_RIGHT) ? 8 : -8;
    return XD_ALL;
}

static int h_page(xp_state *st, int key)
{
    xp_pager_view *pg = &st->pager;
    int page = LINES - 2;
    if (key == ' ' || key == XK(KEY_NPAGE)) {
        if (pg->nlines <= page)
            return XD_CLOSE; /* nothing to scroll: Space reads as "done" */
        pg->top += page - 1;
    } else {
        pg->top -= page - 1;
    }
    return XD_ALL;
}

static int h_ends(xp_state *st, int key)
{
    if (key == XK(KEY_HOME) || key == 'g')
        st->pager.top = st->pager.left = 0;
    else
        st->pager.top = st->pager.nlines;
    return XD_ALL;
}

static int h_wheel(xp_state *st, int key)
{
    MEVENT ev;
    (void)key;
    if (getmouse(&ev) == OK) {
        if (ev.bstate & BUTTON4_PRESSED)
            st->pager.top -= 3;
#ifdef BUTTON5_PRESSED
        else if (ev.bstate & BUTTON5_PRESSED)
            st->pager.top += 3;
#endif
    }
    return XD_ALL;
}

static int h_close(xp_state *st, int key)
{
    (void)st;
    (void)key;
    return XD_CLOSE;
}

static const xp_key pager_keys[] = {
    { { XK(KEY_DOWN), 'j', XK(KEY_UP), 'k' }, "Down j Up k", "scroll a line", NULL, h_line, 0 },
    { { XK(KEY_RIGHT), 'l', XK(KEY_LEFT), 'h' }, "Right l Left h", "scroll sideways", NULL,
      h_side, 0 },
    { { ' ', XK(KEY_NPAGE), XK(KEY_PPAGE), 'b' }, "Space PgDn PgUp b", "scroll a page", NULL,
      h_page, 0 },
    { { XK(KEY_HOME), 'g', XK(KEY_END), 'G' }, "Home g End G", "to the start / end", NULL,
      h_ends, 0 },
    { { XK(KEY_MOUSE), 0 }, "wheel", "scroll three lines", NULL, h_wheel, 0 },
};

static const xp_view pager_view = {
    .title = "Pager",
    .keys = pager_keys,
    .nkeys = (int)(sizeof pager_keys / sizeof pager_keys[0]),
    .draw = pager_draw,
    .unbound = h_close, /* any other key closes */
};

/* The pager on text, opened at the line that begins with seek (NULL: top). */
static void pager_at(xp_state *st, const char *title, const char *text, int prose,
                     const char *seek)
{
    xp_pager_view *pg = &st->pager;
    memset(pg, 0, sizeof *pg);
    pg->seek = seek;
    pg->title = title;
    pg->orig = pg->text = text;
    pg->prose = prose;
    pg->wrapped_for = -1;
    xv_run(st, &pager_view);
    free(pg->owned);
    memset(pg, 0, sizeof *pg);
}

void xpg_pager(xp_state *st, const char *title, const char *text, int prose)
{
    pager_at(st, title, text, prose, NULL);
}

int xpg_help(xp_state *st, int key)
{
    static char text[12288];
    char seek[160] = "";
    const xp_view *from = st->depth > 0 ? st->view[st->depth - 1] : NULL;
    (void)key;
    xv_help_text(text, sizeof text);
    if (from && from != &xm_view)
        snprintf(seek, sizeof seek, "#%s", from->title); /* its own keys first */
    pager_at(st, "evadyn explorer help", text, 1, seek[0] ? seek : NULL);
    return XD_ALL | XD_LAYOUT;
}

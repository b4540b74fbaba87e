/* explorer_term.c — the terminal: set-up and restore on every exit path,
 * signals, semantic colour roles with a monochrome fallback, and clipped
 * UTF-8 text output. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <curses.h>
#include <term.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

static SCREEN *screen;                    /* non-NULL while curses is active */
static FILE *term_in;                     /* the terminal keys come from */
static volatile sig_atomic_t caught;      /* signal number caught, 0 if none */
static int role_attr[XR_NROLES];          /* attributes of each role */
static int atexit_done;

static void on_signal(int sig)
{
    caught = sig;
}

void xt_install_signals(void)
{
    static const int sigs[] = { SIGINT, SIGTERM, SIGHUP };
    struct sigaction sa;
    size_t i;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0; /* no SA_RESTART: a blocking read returns at once */
    for (i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
        sigaction(sigs[i], &sa, NULL);
    signal(SIGPIPE, SIG_IGN);
}

int xt_signal_pending(void)
{
    return (int)caught;
}

void xt_restore(void)
{
    if (!screen)
        return;
    curs_set(1);
    mousemask(0, NULL);
    endwin();
    fflush(stdout);
    delscreen(screen);
    screen = NULL;
}

static void restore_at_exit(void)
{
    xt_restore();
}

/* Colour pairs, one per role that has a colour. */
static void set_roles(int colour)
{
    static const struct {
        xp_role role;
        short fg, bg;
        int attr;        /* added to the colour */
        int mono;        /* attributes without colour */
    } map[] = {
        { XR_NORMAL, -1, -1, 0, 0 },
        { XR_HEADER, COLOR_BLACK, COLOR_CYAN, 0, A_REVERSE },
        { XR_TITLE, COLOR_WHITE, COLOR_BLUE, A_BOLD, A_UNDERLINE },
        { XR_TITLE_FOCUS, COLOR_BLACK, COLOR_GREEN, A_BOLD, A_REVERSE | A_BOLD },
        { XR_SELECTED, COLOR_BLACK, COLOR_CYAN, 0, A_REVERSE },
        { XR_OK, COLOR_GREEN, -1, A_BOLD, 0 },
        { XR_WARN, COLOR_YELLOW, -1, A_BOLD, A_BOLD },
        { XR_EXCEEDED, COLOR_RED, -1, A_BOLD, A_BOLD | A_UNDERLINE },
        { XR_DIM, COLOR_BLUE, -1, A_BOLD, A_DIM },
        { XR_DATA, COLOR_CYAN, -1, 0, 0 },
        { XR_LIMIT, COLOR_YELLOW, -1, 0, A_DIM },
        { XR_CURSOR, COLOR_MAGENTA, -1, A_BOLD, A_BOLD },
        { XR_FIGURE, COLOR_WHITE, -1, A_BOLD, A_BOLD },
        { XR_JOINT, COLOR_GREEN, -1, A_BOLD, A_BOLD },
        { XR_PAYLOAD, COLOR_YELLOW, -1, A_BOLD, A_BOLD },
        { XR_PATH, COLOR_BLUE, -1, A_BOLD, A_DIM },
        { XR_ERROR, COLOR_WHITE, COLOR_RED, A_BOLD, A_REVERSE | A_BOLD },
        { XR_KEY, COLOR_CYAN, -1, A_BOLD, A_BOLD },
        { XR_EDIT, COLOR_WHITE, COLOR_BLACK, A_BOLD, A_UNDERLINE },
    };
    size_t i;
    for (i = 0; i < sizeof map / sizeof map[0]; i++) {
        xp_role r = map[i].role;
        if (!colour) {
            role_attr[r] = map[i].mono;
        } else if (map[i].fg < 0 && map[i].bg < 0) {
            role_attr[r] = map[i].attr;
        } else {
            short pair = (short)(i + 1);
            init_pair(pair, map[i].fg, map[i].bg);
            role_attr[r] = (int)(COLOR_PAIR(pair) | (chtype)map[i].attr);
        }
    }
}

int xt_init(xp_state *st)
{
    return xt_init_on(st, NULL, stdout, stdin);
}

int xt_init_on(xp_state *st, const char *type, FILE *out, FILE *in)
{
    const char *nc = getenv("NO_COLOR");
    screen = newterm(type, out, in);
    term_in = in;
    if (!screen) {
        const char *term = getenv("TERM");
        fprintf(stderr, "evadyn: cannot use the terminal (TERM=%s); use 'evadyn run' for "
                        "headless runs\n", term ? term : "unset");
        return -1;
    }
    {
        /* a terminal without cursor addressing (TERM=dumb) cannot show panes */
        char *cup = tigetstr("cup");
        if (cup == NULL || cup == (char *)-1) {
            const char *term = getenv("TERM");
            endwin();
            delscreen(screen);
            screen = NULL;
            fprintf(stderr, "evadyn: the terminal (TERM=%s) cannot move the cursor; the "
                            "explorer needs a full-screen terminal; use 'evadyn run' for "
                            "headless runs\n", term ? term : "unset");
            return -1;
        }
    }
    if (!atexit_done) {
        atexit(restore_at_exit);
        atexit_done = 1;
    }
    set_term(screen);
    cbreak();
    noecho();
    nonl();
    keypad(stdscr, TRUE);
    intrflush(stdscr, FALSE);
    set_escdelay(25);
    curs_set(0);
    mousemask(BUTTON1_PRESSED | BUTTON1_CLICKED | BUTTON4_PRESSED
#ifdef BUTTON5_PRESSED
                  | BUTTON5_PRESSED
#endif
              ,
              NULL);
    mouseinterval(0);
    st->colour = 0;
    if (!nc && has_colors() && start_color() == OK && COLORS >= 8 && COLOR_PAIRS >= 24) {
        use_default_colors();
        st->colour = 1;
    }
    set_roles(st->colour);
    return 0;
}

int xt_attr(xp_role r)
{
    return role_attr[r];
}

int xt_width(const char *s)
{
    mbstate_t ps;
    int w = 0;
    size_t k;
    wchar_t wc;
    memset(&ps, 0, sizeof ps);
    while (*s) {
        k = mbrtowc(&wc, s, MB_CUR_MAX, &ps);
        if (k == (size_t)-1 || k == (size_t)-2) {
            memset(&ps, 0, sizeof ps);
            s++;
            w++;
            continue;
        }
        if (k == 0)
            break;
        s += k;
        {
            int cw = wcwidth(wc);
            w += cw > 0 ? cw : 0;
        }
    }
    return w;
}

static int put(int y, int x, int w, int pad, xp_role r, const char *s);

int xt_put(int y, int x, int w, xp_role r, const char *s)
{
    return put(y, x, w, 1, r, s);
}

int xt_putc(int y, int x, int w, xp_role r, const char *s)
{
    return put(y, x, w, 0, r, s);
}

static int put(int y, int x, int w, int pad, xp_role r, const char *s)
{
    wchar_t wbuf[1024];
    mbstate_t ps;
    int used = 0, n = 0, limit;
    if (y < 0 || y >= LINES || x >= COLS || x < 0 || w == 0)
        return 0;
    limit = COLS - x;
    if (w >= 0 && w < limit)
        limit = w;
    memset(&ps, 0, sizeof ps);
    while (*s && n < (int)(sizeof wbuf / sizeof wbuf[0]) - 1) {
        wchar_t wc;
        size_t k = mbrtowc(&wc, s, MB_CUR_MAX, &ps);
        int cw;
        if (k == (size_t)-1 || k == (size_t)-2) {
            memset(&ps, 0, sizeof ps);
            wc = L'?';
            k = 1;
        }
        if (k == 0)
            break;
        cw = wcwidth(wc);
        if (cw < 0) {
            wc = L'?';
            cw = 1;
        }
        if (used + cw > limit)
            break;
        wbuf[n++] = wc;
        used += cw;
        s += k;
    }
    while (pad && w >= 0 && used < limit && n < (int)(sizeof wbuf / sizeof wbuf[0]) - 1) {
        wbuf[n++] = L' ';
        used++;
    }
    wbuf[n] = 0;
    attrset(role_attr[r]);
    mvaddnwstr(y, x, wbuf, n);
    attrset(A_NORMAL);
    return used;
}

int xt_putf(int y, int x, int w, xp_role r, const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return xt_put(y, x, w, r, buf);
}

void xt_fill(int y, int x, int w, xp_role r)
{
    if (w <= 0 || y < 0 || y >= LINES)
        return;
    attrset(role_attr[r]);
    mvhline(y, x, ' ', w);
    attrset(A_NORMAL);
}

void xt_vline(int y, int x, int h, xp_role r, int utf8)
{
    int i;
    if (h <= 0 || x < 0 || x >= COLS)
        return;
    for (i = 0; i < h; i++)
        xt_put(y + i, x, 1, r, utf8 ? "\u2502" : "|");
}

int xt_getkey(int *key)
{
    wint_t wc;
    int rc = get_wch(&wc);
    if (rc == ERR) {
        /* No key: a timeout, or a terminal that has gone away (its
         * window closed without a SIGHUP reaching us, e.g. under make).
         * A hung-up terminal ends the explorer as SIGHUP would, instead
         * of polling a dead terminal forever. */
        struct pollfd pf = { .fd = term_in ? fileno(term_in) : -1, .events = POLLIN };
        if (pf.fd >= 0 && poll(&pf, 1, 0) == 1 && (pf.revents & (POLLHUP | POLLERR | POLLNVAL))
            && !caught)
            caught = SIGHUP;
        return -1;
    }
    if (rc == KEY_CODE_YES)
        *key = XK((int)wc);
    else
        *key = (int)wc;
    return 0;
}

void xt_ungetkey(int key)
{
    if (key >= XK(0))
        ungetch(key - XK(0));
    else
        unget_wch((wchar_t)key);
}

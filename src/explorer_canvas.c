/* explorer_canvas.c — a dot canvas for the trace and the figure: braille
 * cells (2x4 dots) on UTF-8 terminals, one glyph a cell elsewhere; every
 * cell keeps the highest-priority role drawn into it. Sized by the layout,
 * so drawing a frame allocates nothing. */
#define _XOPEN_SOURCE_EXTENDED 1
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <curses.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

void xc_size(xp_canvas *c, int cw, int ch, int utf8)
{
    size_t need;
    if (cw < 0)
        cw = 0;
    if (ch < 0)
        ch = 0;
    need = (size_t)cw * (size_t)ch;
    if (need > c->cap) {
        unsigned char *b = realloc(c->bits, need ? need : 1);
        unsigned char *r;
        if (!b) {
            cw = ch = 0;
            need = 0;
        } else {
            c->bits = b;
            r = realloc(c->role, need ? need : 1);
            if (!r) {
                cw = ch = 0;
                need = 0;
            } else {
                c->role = r;
                c->cap = need;
            }
        }
    }
    c->cw = cw;
    c->ch = ch;
    c->sx = utf8 ? 2 : 1;
    c->sy = utf8 ? 4 : 1;
    c->dw = cw * c->sx;
    c->dh = ch * c->sy;
}

void xc_free(xp_canvas *c)
{
    free(c->bits);
    free(c->role);
    memset(c, 0, sizeof *c);
}

static int role_prio(int r)
{
    switch (r) {
    case XR_DIM: case XR_PATH: case XR_LIMIT: return 1;
    case XR_DATA: case XR_KEY: case XR_WARN: return 2; /* figure: selected segment, joins */
    case XR_FIGURE: return 3;
    case XR_JOINT: return 4;
    case XR_PAYLOAD: return 5;
    case XR_EXCEEDED: return 6;
    case XR_CURSOR: return 7;
    default: return 0;
    }
}

void xc_clear(xp_canvas *c)
{
    size_t n = (size_t)c->cw * (size_t)c->ch;
    if (n) {
        memset(c->bits, 0, n);
        memset(c->role, 0, n);
    }
}

void xc_dot(xp_canvas *c, int x, int y, int role)
{
    static const unsigned char bit[2][4] = { { 0x01, 0x02, 0x04, 0x40 },
                                             { 0x08, 0x10, 0x20, 0x80 } };
    int cx, cy;
    size_t i;
    if (x < 0 || y < 0 || x >= c->dw || y >= c->dh)
        return;
    cx = x / c->sx;
    cy = y / c->sy;
    i = (size_t)cy * (size_t)c->cw + (size_t)cx;
    if (c->sx == 2)
        c->bits[i] |= bit[x % 2][y % 4];
    else
        c->bits[i] = 1;
    if (role_prio(role) >= role_prio(c->role[i]))
        c->role[i] = (unsigned char)role;
}

void xc_line(xp_canvas *c, int x0, int y0, int x1, int y1, int role)
{
    int dx = abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
    int dy = -abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
    int err = dx + dy, guard = 0;
    for (;;) {
        xc_dot(c, x0, y0, role);
        if ((x0 == x1 && y0 == y1) || ++guard > 20000)
            break;
        {
            int e2 = 2 * err;
            if (e2 >= dy) {
                err += dy;
                x0 += sx;
            }
            if (e2 <= dx) {
                err += dx;
                y0 += sy;
            }
        }
    }
}

static wchar_t ascii_glyph(int role)
{
    switch (role) {
    case XR_LIMIT: return L'-';
    case XR_DIM: case XR_PATH: return L'.';
    case XR_EXCEEDED: return L'#';
    case XR_FIGURE: return L'#';
    case XR_JOINT: return L'o';
    case XR_PAYLOAD: return L'@';
    case XR_CURSOR: return L'|';
    case XR_WARN: return L'+';
    case XR_KEY: return L':';
    default: return L'*';
    }
}

void xc_blit(const xp_canvas *c, int y, int x)
{
    wchar_t run[512];
    int row, col;
    for (row = 0; row < c->ch; row++) {
        int start = 0, n = 0, cur = -1;
        for (col = 0; col <= c->cw; col++) {
            int role = -1;
            wchar_t wc = L' ';
            if (col < c->cw) {
                size_t i = (size_t)row * (size_t)c->cw + (size_t)col;
                if (c->bits[i]) {
                    role = c->role[i];
                    wc = c->sx == 2 ? (wchar_t)(0x2800 + c->bits[i]) : ascii_glyph(role);
                } else {
                    role = XR_NORMAL;
                }
            }
            if (role != cur || n >= (int)(sizeof run / sizeof run[0]) - 1) {
                if (n > 0) {
                    attrset(xt_attr((xp_role)cur));
                    mvaddnwstr(y + row, x + start, run, n);
                }
                start = col;
                n = 0;
                cur = role;
            }
            if (col < c->cw)
                run[n++] = wc;
        }
    }
    attrset(A_NORMAL);
}

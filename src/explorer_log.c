/* explorer_log.c — the explorer's message log: a ring of the last
 * XP_LOG_N status messages with the wall-clock time each was given, so a
 * message that did not fit the status line (or was replaced by the next
 * one) can still be read with `e`. No curses. */
#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

#include <stdio.h>
#include <string.h>

void xlg_add(xp_log *lg, double t, xp_role role, const char *text)
{
    xp_log_entry *e = &lg->e[lg->next];
    e->t = t;
    e->role = role;
    snprintf(e->text, sizeof e->text, "%s", text);
    lg->next = (lg->next + 1) % XP_LOG_N;
    if (lg->n < XP_LOG_N)
        lg->n++;
}

const xp_log_entry *xlg_get(const xp_log *lg, int i)
{
    if (i < 0 || i >= lg->n)
        return NULL;
    /* oldest first: the oldest is at next when the ring is full, else at 0 */
    return &lg->e[(lg->next - lg->n + i + XP_LOG_N) % XP_LOG_N];
}

size_t xlg_format(const xp_log *lg, char *buf, size_t n)
{
    size_t used = 0;
    if (n == 0)
        return 0;
    buf[0] = '\0';
    for (int i = lg->n - 1; i >= 0 && used + 1 < n; i--) { /* newest first */
        const xp_log_entry *e = xlg_get(lg, i);
        long s = (long)e->t;
        int w = snprintf(buf + used, n - used, "%02ld:%02ld:%02ld  %s\n", (s / 3600) % 24,
                         (s / 60) % 60, s % 60, e->text);
        if (w < 0)
            break;
        used += (size_t)w < n - used ? (size_t)w : n - used - 1;
    }
    return used;
}

/* test_explorer_log.c — the message log (explorer_log.c): the ring keeps
 * the last XP_LOG_N messages oldest first, drops the oldest when full, and
 * formats newest first with the time each was given. No terminal. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

static void test_empty(void **state)
{
    xp_log lg;
    char buf[64];
    (void)state;
    memset(&lg, 0, sizeof lg);
    assert_null(xlg_get(&lg, 0));
    assert_int_equal(xlg_format(&lg, buf, sizeof buf), 0);
    assert_string_equal(buf, "");
}

static void test_wraps_oldest_dropped(void **state)
{
    xp_log lg;
    char text[32];
    (void)state;
    memset(&lg, 0, sizeof lg);
    for (int i = 0; i < XP_LOG_N + 5; i++) {
        snprintf(text, sizeof text, "m%d", i);
        xlg_add(&lg, 100.0 + i, XR_NORMAL, text);
    }
    assert_int_equal(lg.n, XP_LOG_N);
    /* the five oldest are gone; 0 is the oldest kept, n-1 the newest */
    assert_string_equal(xlg_get(&lg, 0)->text, "m5");
    assert_true(xlg_get(&lg, 0)->t == 105.0);
    snprintf(text, sizeof text, "m%d", XP_LOG_N + 4);
    assert_string_equal(xlg_get(&lg, XP_LOG_N - 1)->text, text);
    assert_null(xlg_get(&lg, XP_LOG_N));
    for (int i = 1; i < XP_LOG_N; i++)
        assert_true(xlg_get(&lg, i)->t == xlg_get(&lg, i - 1)->t + 1.0);
}

static void test_format_newest_first_with_time(void **state)
{
    xp_log lg;
    char buf[256];
    (void)state;
    memset(&lg, 0, sizeof lg);
    xlg_add(&lg, 3600.0 * 25 + 61.0, XR_OK, "first"); /* 01:01:01 UTC next day */
    xlg_add(&lg, 3600.0 * 25 + 62.0, XR_ERROR, "second");
    xlg_format(&lg, buf, sizeof buf);
    assert_string_equal(buf, "01:01:02  second\n01:01:01  first\n");
    assert_int_equal(xlg_get(&lg, 1)->role, XR_ERROR);
    /* a short buffer is cut, still terminated */
    assert_true(xlg_format(&lg, buf, 10) < 10);
    assert_int_equal(strlen(buf), 9);
}

static void test_xp_msg_logs(void **state)
{
    xp_state st;
    (void)state;
    memset(&st, 0, sizeof st);
    xp_msg(&st, XR_WARN, "a %d", 1);
    xp_msg(&st, XR_OK, "b %d", 2);
    assert_string_equal(st.msg.text, "b 2"); /* the status line shows the last */
    assert_int_equal(st.log.n, 2);           /* the log keeps both */
    assert_string_equal(xlg_get(&st.log, 0)->text, "a 1");
    assert_int_equal(xlg_get(&st.log, 0)->role, XR_WARN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_empty),
        cmocka_unit_test(test_wraps_oldest_dropped),
        cmocka_unit_test(test_format_newest_first_with_time),
        cmocka_unit_test(test_xp_msg_logs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

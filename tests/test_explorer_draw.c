/* test_explorer_draw.c — xd_load_text (explorer_draw.c), the limit table's
 * load cell: the endurance index D when there is strength data (flagged
 * at D >= 1, the flag effort.h sets), else the positive work in J, always
 * right-aligned in the column's width. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#define EVA_EXPLORER_INTERNAL
#include "explorer.h"

static void test_endurance_index(void **state)
{
    effort_joint ld;
    char buf[32];
    (void)state;
    memset(&ld, 0, sizeof ld);
    ld.has_strength = 1;
    ld.endurance = 0.683;
    ld.work_pos = 12;
    assert_int_equal(xd_load_text(&ld, 8, buf, sizeof buf), 1);
    assert_string_equal(buf, "   0.683");
    ld.endurance = 1.25;
    ld.endurance_flag = 1;
    assert_int_equal(xd_load_text(&ld, 8, buf, sizeof buf), 2);
    assert_string_equal(buf, "    1.25");
}

static void test_work_without_strength(void **state)
{
    effort_joint ld;
    char buf[32];
    (void)state;
    memset(&ld, 0, sizeof ld);
    ld.has_strength = 0;
    ld.endurance = NAN;
    ld.work_pos = 3.5;
    assert_int_equal(xd_load_text(&ld, 8, buf, sizeof buf), 0);
    assert_string_equal(buf, "    3.5J");
    assert_int_equal((int)strlen(buf), 8);
    ld.work_pos = NAN;
    assert_int_equal(xd_load_text(&ld, 8, buf, sizeof buf), 0);
    assert_string_equal(buf, "       -");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_endurance_index),
        cmocka_unit_test(test_work_without_strength),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

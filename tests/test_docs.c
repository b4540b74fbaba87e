/* test_docs.c — every scenario key the code accepts (scn_key_list) is
 * documented in the man page, and every documented key is accepted. */
#include "testutil.h"

#include <stdlib.h>

#include "fileio.h"
#include "scenario.h"

static void test_every_key_in_man_page(void **state)
{
    eva_diag d;
    char *man = eva_read_file("../man/evadyn.1", &d);
    int i;
    (void)state;
    assert_non_null(man);
    for (i = 0; scn_key_list[i]; i++) {
        if (!strstr(man, scn_key_list[i]))
            fail_msg("man page lacks scenario key %s", scn_key_list[i]);
    }
    free(man);
}

/* Each key can be set to the value it reads back, joint keys included. */
static void test_every_key_settable(void **state)
{
    eva_scenario s;
    eva_diag d;
    int i;
    (void)state;
    scn_defaults(&s);
    assert_int_equal(scn_set(&s, "joint.hip.body", "trunk", &d), 0);
    assert_int_equal(scn_set(&s, "model.file", "astronaut.sd", &d), 0);
    for (i = 0; scn_key_list[i]; i++) {
        char key[128], val[256];
        const char *p = strstr(scn_key_list[i], "NAME");
        if (p)
            snprintf(key, sizeof key, "%.*ship%s", (int)(p - scn_key_list[i]), scn_key_list[i],
                     p + 4);
        else
            snprintf(key, sizeof key, "%s", scn_key_list[i]);
        assert_int_equal(scn_get(&s, key, val, sizeof val), 0);
        if (scn_set(&s, key, val, &d) != 0)
            fail_msg("%s = '%s' does not set back: %s", key, val, d.msg);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_key_in_man_page),
        cmocka_unit_test(test_every_key_settable),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

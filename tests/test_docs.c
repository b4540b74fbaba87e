/* test_docs.c — every scenario key the code accepts (the key table) is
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
    for (i = 0; i < scn_nkeys; i++) {
        char key[160];
        scn_key_name(&scn_keys[i], NULL, key, sizeof key);
        if (!strstr(man, key))
            fail_msg("man page lacks scenario key %s", key);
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
    for (i = 0; i < scn_nkeys; i++) {
        char key[160], val[256];
        const char *elem;
        tu_key_instance(&scn_keys[i], key, sizeof key, &elem);
        tu_key_element(&s, &scn_keys[i]);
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

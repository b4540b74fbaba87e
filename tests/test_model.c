/* test_model.c — building the model, derived fields, reference c.m. by
 * hand, and the `evadyn model` listing. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "model.h"

static eva_model model; /* large: keep it off the stack */

#define NEAR(a, b) assert_true(fabs((a) - (b)) < 1e-12)

/* base --pin-- ground; arm --pin-- base; tip --weld-- base.
 *   base: c.m. = itj - btj = (0.1, 0.2) - (0, -0.5)          = (0.1, 0.7)
 *   arm:  c.m. = base + (0.3, 0) - (-0.2, 0.1)               = (0.6, 0.6)
 *   tip:  c.m. = base + (0, 0.4) - (0, -0.1)                 = (0.1, 1.2)
 * masses 2, 3, 5: total 10, system c.m. = (2.5, 9.2) / 10. */
static void build(eva_model *m)
{
    static const double btj[3][2] = {{0, -0.5}, {-0.2, 0.1}, {0, -0.1}};
    static const double itj[3][2] = {{0.1, 0.2}, {0.3, 0}, {0, 0.4}};
    eva_diag d;
    eva_model_init(m);
    assert_int_equal(eva_model_add_body(m, "base", -1, EVA_JOINT_PIN, 2, 0.1, btj[0], itj[0], &d), 0);
    assert_int_equal(eva_model_add_body(m, "arm", 0, EVA_JOINT_PIN, 3, 0.2, btj[1], itj[1], &d), 1);
    assert_int_equal(eva_model_add_body(m, "tip", 0, EVA_JOINT_WELD, 5, 0.3, btj[2], itj[2], &d), 2);
    assert_int_equal(eva_model_finish(m, &d), 0);
}

static void test_derived(void **state)
{
    (void)state;
    build(&model);
    assert_int_equal(model.nbody, 3);
    assert_int_equal(model.nq, 2);
    assert_int_equal(model.q_body[0], 0);
    assert_int_equal(model.q_body[1], 1);
    assert_int_equal(model.body[0].q, 0);
    assert_int_equal(model.body[1].q, 1);
    assert_int_equal(model.body[2].q, -1);
    assert_true(model.body[0].qmask == 1);
    assert_true(model.body[1].qmask == 3);
    assert_true(model.body[2].qmask == 1);
    assert_true(model.body[0].submask == 7);
    assert_true(model.body[1].submask == 2);
    assert_true(model.body[2].submask == 4);
    assert_int_equal(model.chain, 0); /* tip hangs on base, not on arm */
    NEAR(model.total_mass, 10.0);
    assert_int_equal(eva_model_find_body(&model, "arm"), 1);
    assert_int_equal(eva_model_find_body(&model, "Arm"), -1); /* case-sensitive */
    assert_int_equal(eva_model_find_body(&model, "leg"), -1);
}

/* The chain flag: set for bodies each on the one before (a weld at the
 * end included), cleared by a branch or by a second body on ground. */
static void test_chain(void **state)
{
    static const double z[2] = {0, 0}, up[2] = {0, 0.5};
    int parents[3][3] = {{-1, 0, 1}, {-1, 0, 0}, {-1, 0, -1}}, want[3] = {1, 0, 0}, c;
    eva_diag d;
    (void)state;
    for (c = 0; c < 3; c++) {
        eva_model_init(&model);
        assert_int_equal(eva_model_add_body(&model, "a", parents[c][0], EVA_JOINT_PIN, 1, 0.1, z, up, &d), 0);
        assert_int_equal(eva_model_add_body(&model, "b", parents[c][1], EVA_JOINT_PIN, 1, 0.1, z, up, &d), 1);
        assert_int_equal(eva_model_add_body(&model, "c", parents[c][2], EVA_JOINT_WELD, 1, 0.1, z, up, &d), 2);
        assert_int_equal(eva_model_finish(&model, &d), 0);
        assert_int_equal(model.chain, want[c]);
    }
}

static void test_ref_com(void **state)
{
    double c[2];
    (void)state;
    build(&model);
    eva_model_ref_com(&model, 0, c);
    NEAR(c[0], 0.1);
    NEAR(c[1], 0.7);
    eva_model_ref_com(&model, 1, c);
    NEAR(c[0], 0.6);
    NEAR(c[1], 0.6);
    eva_model_ref_com(&model, 2, c);
    NEAR(c[0], 0.1);
    NEAR(c[1], 1.2);
    eva_model_ref_system_com(&model, c);
    NEAR(c[0], 0.25);
    NEAR(c[1], 0.92);
}

static void test_add_body_errors(void **state)
{
    static const double z[2] = {0, 0};
    char longname[EVA_NAME_MAX + 8];
    eva_diag d;
    int k;
    (void)state;
    eva_model_init(&model);
    /* parent must be ground or earlier */
    assert_int_equal(eva_model_add_body(&model, "a", 0, EVA_JOINT_PIN, 1, 1, z, z, &d), -1);
    assert_int_equal(eva_model_add_body(&model, "a", -2, EVA_JOINT_PIN, 1, 1, z, z, &d), -1);
    memset(longname, 'x', sizeof longname - 1);
    longname[sizeof longname - 1] = '\0';
    assert_int_equal(eva_model_add_body(&model, longname, -1, EVA_JOINT_PIN, 1, 1, z, z, &d), -1);
    assert_int_equal(model.nbody, 0);
    /* no bodies / no pin */
    assert_int_equal(eva_model_finish(&model, &d), -1);
    assert_int_equal(eva_model_add_body(&model, "w", -1, EVA_JOINT_WELD, 1, 1, z, z, &d), 0);
    assert_int_equal(eva_model_finish(&model, &d), -1);
    assert_non_null(strstr(d.msg, "no pin"));
    /* full */
    for (k = 1; k < EVA_MAX_BODIES; k++)
        assert_int_equal(eva_model_add_body(&model, "b", k - 1, EVA_JOINT_PIN, 1, 1, z, z, &d), k);
    assert_int_equal(eva_model_add_body(&model, "c", 0, EVA_JOINT_PIN, 1, 1, z, z, &d), -1);
    assert_non_null(strstr(d.msg, "limit is 64"));
    assert_int_equal(eva_model_finish(&model, &d), 0);
    assert_int_equal(model.nq, EVA_MAX_BODIES - 1);
    assert_true(model.body[EVA_MAX_BODIES - 1].qmask == ~(uint64_t)0 >> 1);
}

/* Find the listing line of a body and read its columns back. */
static void check_body_line(const char *text, int k, const char *name, const char *inb,
                            const char *joint, double mass, double izz, const double com[2])
{
    const char *p = text;
    char want[16], bname[64], bin[64], bj[16];
    int idx;
    double bm, bi, cx, cy;
    snprintf(want, sizeof want, "\n%d ", k);
    p = strstr(p, want);
    assert_non_null(p);
    assert_int_equal(sscanf(p, "%d %63s %63s %15s %lf %lf %lf %lf", &idx, bname, bin, bj, &bm,
                            &bi, &cx, &cy), 8);
    assert_int_equal(idx, k);
    assert_string_equal(bname, name);
    assert_string_equal(bin, inb);
    assert_string_equal(bj, joint);
    assert_true(fabs(bm - mass) < 1e-4);
    assert_true(fabs(bi - izz) < 1e-6);
    assert_true(fabs(cx - com[0]) < 1e-5);
    assert_true(fabs(cy - com[1]) < 1e-5);
}

static void test_print(void **state)
{
    static const double c0[2] = {0.1, 0.7}, c1[2] = {0.6, 0.6}, c2[2] = {0.1, 1.2};
    char *text = NULL;
    size_t len = 0;
    const char *p;
    double total, sx, sy;
    FILE *fp;
    (void)state;
    build(&model);
    fp = open_memstream(&text, &len);
    assert_non_null(fp);
    eva_model_print(&model, fp);
    assert_int_equal(fclose(fp), 0);
    assert_non_null(text);
    check_body_line(text, 0, "base", "$ground", "pin", 2, 0.1, c0);
    check_body_line(text, 1, "arm", "base", "pin", 3, 0.2, c1);
    check_body_line(text, 2, "tip", "base", "weld", 5, 0.3, c2);
    /* the joint list names both pins, not the weld */
    assert_non_null(strstr(text, "pin between $ground and base"));
    assert_non_null(strstr(text, "pin between base and arm"));
    assert_null(strstr(text, "and tip"));
    p = strstr(text, "total mass:");
    assert_non_null(p);
    assert_int_equal(sscanf(p, "total mass: %lf", &total), 1);
    assert_true(fabs(total - 10.0) < 1e-4);
    p = strstr(text, "system c.m.");
    assert_non_null(p);
    p = strchr(p, ':');
    assert_non_null(p);
    assert_int_equal(sscanf(p + 1, "%lf %lf", &sx, &sy), 2);
    assert_true(fabs(sx - 0.25) < 1e-5);
    assert_true(fabs(sy - 0.92) < 1e-5);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_derived),
        cmocka_unit_test(test_chain),
        cmocka_unit_test(test_ref_com),
        cmocka_unit_test(test_add_body_errors),
        cmocka_unit_test(test_print),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

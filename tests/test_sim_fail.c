/* test_sim_fail.c — the failure vocabulary: every kind has its own name and
 * text, and the one failure sentence has each front end's shape. */
#include "testutil.h"

#include "sim_fail.h"

/* Every kind names itself and has a default text; no two names agree. */
static void test_kind_names_and_texts(void **state)
{
    int a, b;
    (void)state;
    for (a = 0; a < SIM_NFAIL; a++) {
        assert_true(strlen(sim_fail_kind_name((sim_fail_kind)a)) > 0);
        assert_true(strlen(sim_fail_kind_text((sim_fail_kind)a)) > 0);
        for (b = 0; b < a; b++) {
            assert_string_not_equal(sim_fail_kind_name((sim_fail_kind)a),
                                    sim_fail_kind_name((sim_fail_kind)b));
            assert_string_not_equal(sim_fail_kind_text((sim_fail_kind)a),
                                    sim_fail_kind_text((sim_fail_kind)b));
        }
    }
    assert_string_equal(sim_fail_kind_name(SIM_FAIL_OUT_OF_REACH), "out of reach");
    assert_string_equal(sim_fail_kind_name(SIM_FAIL_STOPPED), "stopped");
    /* The texts sim and ik report for these kinds. */
    assert_string_equal(sim_fail_kind_text(SIM_FAIL_OUT_OF_REACH), "target out of reach");
    assert_string_equal(sim_fail_kind_text(SIM_FAIL_SINGULAR), "singular arm");
    assert_string_equal(sim_fail_kind_text(SIM_FAIL_STOPPED),
                        "stopped before the end (interrupted)");
}

/* With no detail, each kind's sentence carries the kind's text. */
static void test_kind_text_stands_in(void **state)
{
    char buf[300], want[300];
    int k;
    (void)state;
    for (k = 1; k < SIM_NFAIL; k++) {
        sim_fail_msg f = {SIM_FAIL_TEXT_TRAILING, "run stopped", 4, 1.5, 0.0, NULL,
                          (sim_fail_kind)k, ""};
        sim_fail_text(buf, sizeof buf, &f);
        snprintf(want, sizeof want, "run stopped at t = 1.5 s: %s",
                 sim_fail_kind_text((sim_fail_kind)k));
        assert_string_equal(buf, want);
    }
    {
        sim_fail_msg f = {SIM_FAIL_TEXT_REASON, NULL, 6, 0.0, 0.0, NULL, SIM_FAIL_NONE, NULL};
        sim_fail_text(buf, sizeof buf, &f);
        assert_string_equal(buf, "simulation failed");
    }
}

/* The four shapes, with and without a joint, against the sentences the
 * front ends printed before the vocabulary (time digits as given). */
static void test_shapes(void **state)
{
    char buf[300], want[300];
    const double t = 4.23456789, end = 10.0;
    sim_fail_msg f = {SIM_FAIL_TEXT_TRAILING, "run stopped", 4, t, end, "elbow",
                      SIM_FAIL_OUT_OF_REACH, "target out of reach"};
    (void)state;
    sim_fail_text(buf, sizeof buf, &f);
    snprintf(want, sizeof want, "run stopped at t = %.4g s: %s (joint %s)", t,
             "target out of reach", "elbow");
    assert_string_equal(buf, want);
    f.joint = NULL;
    f.digits = 6;
    sim_fail_text(buf, sizeof buf, &f);
    snprintf(want, sizeof want, "run stopped at t = %g s: target out of reach", t);
    assert_string_equal(buf, want);

    f.style = SIM_FAIL_TEXT_PAREN;
    f.lead = "simulation failed";
    f.digits = 4;
    f.joint = "wrist";
    sim_fail_text(buf, sizeof buf, &f);
    snprintf(want, sizeof want, "simulation failed at t=%.4g s (wrist): target out of reach", t);
    assert_string_equal(buf, want);

    f.style = SIM_FAIL_TEXT_OF;
    f.lead = NULL;
    f.digits = 6;
    sim_fail_text(buf, sizeof buf, &f);
    snprintf(want, sizeof want, "at t = %g s of %g s, joint wrist: target out of reach", t, end);
    assert_string_equal(buf, want);
    f.joint = NULL;
    sim_fail_text(buf, sizeof buf, &f);
    snprintf(want, sizeof want, "at t = %g s of %g s: target out of reach", t, end);
    assert_string_equal(buf, want);

    f.style = SIM_FAIL_TEXT_REASON;
    f.joint = "hip";
    sim_fail_text(buf, sizeof buf, &f);
    assert_string_equal(buf, "target out of reach (joint hip)");
}

/* A short buffer is cut and terminated; the length needed is returned. */
static void test_truncation(void **state)
{
    char buf[8];
    sim_fail_msg f = {SIM_FAIL_TEXT_REASON, NULL, 6, 0.0, 0.0, "elbow", SIM_FAIL_SINGULAR,
                      "singular arm"};
    (void)state;
    assert_int_equal(sim_fail_text(buf, sizeof buf, &f),
                     (int)strlen("singular arm (joint elbow)"));
    assert_string_equal(buf, "singula");
}

/* The outcome keeps the numbers sim_run had (0 ok, 1 failed, -1 bad input). */
static void test_outcome_values(void **state)
{
    (void)state;
    assert_int_equal(EVA_OUTCOME_OK, 0);
    assert_int_equal(EVA_OUTCOME_FAILED, 1);
    assert_int_equal(EVA_OUTCOME_INVALID, -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kind_names_and_texts),
        cmocka_unit_test(test_kind_text_stands_in),
        cmocka_unit_test(test_shapes),
        cmocka_unit_test(test_truncation),
        cmocka_unit_test(test_outcome_values),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

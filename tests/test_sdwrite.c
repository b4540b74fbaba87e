/* test_sdwrite.c — the .sd writer: what it writes reads back (sdfile.h) to
 * the same model, for the shipped astronaut, a built crew member and
 * bodies with arbitrary doubles; the file keeps astronaut.sd's keywords.
 * Run from tests/ (presets are ../presets/). */
#include "testutil.h"

#include <unistd.h>

#include "crew.h"
#include "sdfile.h"
#include "sdwrite.h"

static eva_model ma, mb; /* large: keep them off the stack */

/* Same bodies, bit for bit, but for the source line; same gravity. */
static void same_model(const eva_model *a, const eva_model *b)
{
    int k;
    assert_int_equal(a->nbody, b->nbody);
    assert_int_equal(a->nq, b->nq);
    assert_memory_equal(a->gravity, b->gravity, sizeof a->gravity);
    for (k = 0; k < a->nbody; k++) {
        eva_body x = a->body[k], y = b->body[k];
        x.line = y.line = 0;
        assert_memory_equal(&x, &y, sizeof x);
    }
    assert_true(a->total_mass == b->total_mass);
}

static void round_trip(const eva_model *m, const char *header)
{
    eva_diag d;
    char *text = sdwrite_format(m, header);
    assert_non_null(text);
    if (sdfile_parse(text, "written.sd", &mb, &d) != 0)
        fail_msg("%d:%d: %s\n%s", d.line, d.col, d.msg, text);
    same_model(m, &mb);
    free(text);
}

static void test_astronaut_round_trip(void **state)
{
    eva_diag d;
    (void)state;
    assert_int_equal(sdfile_read("../presets/astronaut.sd", &ma, &d), 0);
    round_trip(&ma, NULL);
}

static void test_crew_round_trip(void **state)
{
    eva_crew c = {1, 1.62, 58.5, EVA_SEX_FEMALE};
    crew_payload p = {310.0, 21.75, {0.4, 0.05}, {0.8, 0.6}};
    eva_diag d;
    char *text;
    (void)state;
    assert_int_equal(crew_build(&c, &p, &ma, &d), 0);
    round_trip(&ma, "built by test_sdwrite\nfrom [crew]");
    /* the header as comments, the keywords of astronaut.sd, no "-0" */
    text = sdwrite_format(&ma, "built by test_sdwrite\n\nfrom [crew]");
    assert_non_null(strstr(text, "# built by test_sdwrite\n#\n# from [crew]\n"));
    assert_non_null(strstr(text, "body = shank  inb = $ground  joint = pin\n"));
    assert_non_null(strstr(text, "body = payload  inb = hand  joint = weld\n"));
    assert_non_null(strstr(text, "  pin = 0 0 1\n"));
    assert_null(strstr(text, "-0 "));
    free(text);
}

/* Numbers that need all 17 digits come back exactly. */
static void test_arbitrary_doubles(void **state)
{
    uint64_t seed = 12345;
    eva_diag d;
    int k;
    (void)state;
    eva_model_init(&ma);
    ma.gravity[1] = -9.80665;
    for (k = 0; k < 10; k++) {
        double btj[2] = {tu_rand(&seed, -1, 1), tu_rand(&seed, -1, 1) * 1e-7};
        double itj[2] = {tu_rand(&seed, -1, 1) * 1e3, tu_rand(&seed, -1, 1)};
        char name[16];
        snprintf(name, sizeof name, "b%d", k);
        assert_int_equal(eva_model_add_body(&ma, name, k - 1, k % 3 == 2 ? EVA_JOINT_WELD
                                                                          : EVA_JOINT_PIN,
                                            tu_rand(&seed, 0, 100), tu_rand(&seed, 0, 1) / 3,
                                            btj, itj, &d),
                         k);
    }
    assert_int_equal(eva_model_finish(&ma, &d), 0);
    round_trip(&ma, NULL);
}

/* The file on disk, written atomically, reads back too. */
static void test_file(void **state)
{
    char path[] = "/tmp/evadyn-sdwrite-XXXXXX";
    eva_diag d;
    int fd;
    (void)state;
    fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(sdfile_read("../presets/astronaut.sd", &ma, &d), 0);
    assert_int_equal(sdwrite_file(&ma, "test", path, &d), 0);
    assert_int_equal(sdfile_read(path, &mb, &d), 0);
    same_model(&ma, &mb);
    unlink(path);
    assert_int_equal(sdwrite_file(&ma, NULL, "/nonexistent-dir/x.sd", &d), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_astronaut_round_trip),
        cmocka_unit_test(test_crew_round_trip),
        cmocka_unit_test(test_arbitrary_doubles),
        cmocka_unit_test(test_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_inputs.c — the inputs every output records: two runs that differ in
 * payload or crew never print the same inputs; the model's digest and the
 * NASA-range warning appear. Run from tests/ (presets are ../presets/). */
#include "testutil.h"

#include "crew.h"
#include "inputs.h"

static eva_model ma, mb; /* large: keep them off the stack */
static eva_scenario sc;
static eva_inputs ins; /* sc as the outputs echo it */

/* What a writer prints, as a malloc'd string. */
static char *table_of(const eva_model *m)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    inputs_of(&sc, &ins);
    inputs_table(m, &ins, f);
    return tu_slurp_stream(f);
}

static char *json_of(const eva_model *m)
{
    FILE *f = tmpfile();
    assert_non_null(f);
    inputs_of(&sc, &ins);
    inputs_json(m, &ins, 2, f);
    return tu_slurp_stream(f);
}

static void build(eva_model *m, double stature, double payload_mass)
{
    eva_crew c = {1, stature, 80.0, EVA_SEX_MALE};
    crew_payload p;
    eva_diag d;
    crew_default_payload(&p);
    p.mass = payload_mass;
    assert_int_equal(crew_build(&c, &p, m, &d), 0);
    snprintf(m->source_sha256, sizeof m->source_sha256, "%064d", 7);
}

static void test_payloads_differ(void **state)
{
    char *ta, *tb, *ja, *jb, la[1024], lb[1024];
    (void)state;
    scn_defaults(&sc);
    snprintf(sc.endpoint, sizeof sc.endpoint, "hand");
    snprintf(sc.path, sizeof sc.path, "x.eva");
    build(&ma, 1.78, 1201.0);
    build(&mb, 1.78, 300.0);
    ta = table_of(&ma);
    tb = table_of(&mb);
    ja = json_of(&ma);
    jb = json_of(&mb);
    inputs_of(&sc, &ins);
    inputs_oneline(&ma, &ins, la, sizeof la);
    inputs_oneline(&mb, &ins, lb, sizeof lb);
    assert_string_not_equal(ta, tb);
    assert_string_not_equal(ja, jb);
    assert_string_not_equal(la, lb);
    assert_non_null(strstr(ta, "payload   1201 kg"));
    assert_non_null(strstr(tb, "payload   300 kg"));
    assert_non_null(strstr(ja, "\"mass_kg\": 1201"));
    assert_non_null(strstr(ja, "\"stature_m\": 1.78"));
    assert_non_null(strstr(ja, "\"sha256\": \"0000"));
    assert_non_null(strstr(ja, "\"scenario_file\": \"x.eva\""));
    assert_non_null(strstr(ta, "file      x.eva\n"));
    assert_null(strstr(ta, "warning"));
    free(ta);
    free(tb);
    free(ja);
    free(jb);
}

/* A stature outside NASA's crew range is a warning in the table and JSON. */
static void test_warning(void **state)
{
    char *t, *j, w[256];
    (void)state;
    build(&ma, 1.95, 1201.0);
    assert_int_equal(inputs_warning(&ma, w, sizeof w), 1);
    t = table_of(&ma);
    j = json_of(&ma);
    assert_non_null(strstr(t, "warning   crew stature 1.95 m is outside NASA's crew range"));
    assert_non_null(strstr(j, "\"warnings\": [\"crew stature 1.95 m"));
    free(t);
    free(j);
    build(&ma, 1.80, 1201.0);
    assert_int_equal(inputs_warning(&ma, w, sizeof w), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_payloads_differ),
        cmocka_unit_test(test_warning),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

/* test_crew.c — the body from anthropometry (de Leva 1996) and the payload:
 * the shipped astronaut is the 1.78 m, 80 kg man; scaling laws on the
 * model; the mass budget against de Leva's feet; range checks; the payload
 * weld; torques of a kinematic run that double with mass and are affine in
 * the payload mass. Run from tests/ (presets are ../presets/). */
#include "testutil.h"

#include "crew.h"
#include "sdfile.h"

#define FIXED_PRESET "../presets/sts63-fixed.eva"

static eva_model ma, mb, mc; /* large: keep them off the stack */
static eva_scenario sa, sb, sc;

/* 6-significant-digit rounding of each of two values bounds their ratio's
 * error by about 1e-5 (5e-6 each for a leading digit 1). */
#define ROUND_RATIO_TOL 1.01e-5

static void rel_equal(double a, double b, double tol, const char *what, int k)
{
    double scale = fabs(b) > 0 ? fabs(b) : 1.0;
    if (!(fabs(a - b) <= tol * scale))
        fail_msg("body %d %s: %.9g vs %.9g (relative %.3g > %.3g)", k, what, a, b,
                 fabs(a - b) / scale, tol);
}

static void build(eva_model *m, double H, double M, eva_sex sex, const crew_payload *p)
{
    eva_crew c = {1, H, M, sex};
    crew_payload def;
    eva_diag d;
    if (!p) {
        crew_default_payload(&def);
        p = &def;
    }
    if (crew_build(&c, p, m, &d) != 0)
        fail_msg("crew_build: %s", d.msg);
}

/* The shipped model is the de Leva man of 1.78 m and 80 kg. */
static void test_default_is_astronaut_sd(void **state)
{
    eva_crew c;
    eva_diag d;
    int k;
    (void)state;
    crew_default(&c);
    build(&ma, c.stature, c.mass, c.sex, NULL);
    if (sdfile_read("../presets/astronaut.sd", &mb, &d) != 0)
        fail_msg("%s", d.msg);
    assert_int_equal(ma.nbody, mb.nbody);
    assert_int_equal(ma.nq, mb.nq);
    for (k = 0; k < ma.nbody; k++) {
        const eva_body *a = &ma.body[k], *b = &mb.body[k];
        assert_string_equal(a->name, b->name);
        assert_int_equal(a->parent, b->parent);
        assert_int_equal(a->joint, b->joint);
        rel_equal(a->mass, b->mass, 1e-6, "mass", k);
        rel_equal(a->izz, b->izz, 1e-6, "izz", k);
        rel_equal(a->btj[0], b->btj[0], 1e-6, "btj x", k);
        rel_equal(a->btj[1], b->btj[1], 1e-6, "btj y", k);
        rel_equal(a->itj[0], b->itj[0], 1e-6, "itj x", k);
        rel_equal(a->itj[1], b->itj[1], 1e-6, "itj y", k);
    }
    /* in fact bit for bit: both are the construction rounded to 6 digits */
    for (k = 0; k < ma.nbody; k++) {
        eva_body x = ma.body[k], y = mb.body[k];
        x.line = y.line = 0;
        assert_memory_equal(&x, &y, sizeof x);
    }
    assert_int_equal(ma.crew.known, 1);
    assert_int_equal(mb.crew.known, 0);
    assert_true(ma.crew.stature == 1.78 && ma.crew.mass == 80.0);
}

/* Lengths scale with stature, inertias with stature^2 at fixed mass,
 * masses not at all: on the segment table exactly, on the (rounded) model
 * to the rounding. */
static void test_stature_scaling(void **state)
{
    static const double s = 1.09;
    crew_segment a[CREW_NSEG], b[CREW_NSEG];
    eva_crew ca = {1, 1.70, 70.0, EVA_SEX_FEMALE}, cb = ca;
    int k, sex;
    (void)state;
    for (sex = 0; sex < 2; sex++) {
        ca.sex = cb.sex = (eva_sex)sex;
        cb.stature = ca.stature * s;
        crew_segments(&ca, a);
        crew_segments(&cb, b);
        for (k = 0; k < CREW_NSEG; k++) {
            rel_equal(b[k].length, s * a[k].length, 1e-12, "length", k);
            rel_equal(b[k].com, s * a[k].com, 1e-12, "com", k);
            rel_equal(b[k].mass, a[k].mass, 1e-12, "mass", k);
            rel_equal(b[k].izz, s * s * a[k].izz, 1e-12, "izz", k);
        }
        build(&ma, ca.stature, ca.mass, ca.sex, NULL);
        build(&mb, cb.stature, cb.mass, cb.sex, NULL);
        for (k = 0; k < CREW_NSEG; k++) {
            rel_equal(mb.body[k].btj[1], s * ma.body[k].btj[1], ROUND_RATIO_TOL, "btj", k);
            rel_equal(mb.body[k].itj[1], s * ma.body[k].itj[1], ROUND_RATIO_TOL, "itj", k);
            rel_equal(mb.body[k].izz, s * s * ma.body[k].izz, ROUND_RATIO_TOL, "izz", k);
            rel_equal(mb.body[k].mass, ma.body[k].mass, ROUND_RATIO_TOL, "mass", k);
        }
    }
}

/* Masses and inertias scale with body mass, lengths not at all. */
static void test_mass_scaling(void **state)
{
    static const double f = 1.37;
    crew_segment a[CREW_NSEG], b[CREW_NSEG];
    eva_crew ca = {1, 1.60, 55.0, EVA_SEX_MALE}, cb = ca;
    int k;
    (void)state;
    cb.mass = f * ca.mass;
    crew_segments(&ca, a);
    crew_segments(&cb, b);
    for (k = 0; k < CREW_NSEG; k++) {
        rel_equal(b[k].length, a[k].length, 1e-12, "length", k);
        rel_equal(b[k].com, a[k].com, 1e-12, "com", k);
        rel_equal(b[k].mass, f * a[k].mass, 1e-12, "mass", k);
        rel_equal(b[k].izz, f * a[k].izz, 1e-12, "izz", k);
    }
}

/* The segments hold the whole body but the feet, which de Leva (1996,
 * Table 4) gives as 1.37 % (male) and 1.29 % (female) of body mass each;
 * his tables sum to 100 % within rounding. */
static void test_mass_budget(void **state)
{
    static const double feet[2] = {2 * 1.37, 2 * 1.29};
    crew_segment seg[CREW_NSEG];
    int sex, k;
    (void)state;
    for (sex = 0; sex < 2; sex++) {
        eva_crew c = {1, 1.65, 64.0, (eva_sex)sex};
        double sum = 0;
        crew_segments(&c, seg);
        for (k = 0; k < CREW_NSEG; k++) {
            sum += seg[k].mass;
            /* every c.m. lies on its segment (the trunk's between hip and
             * the head's c.m. above the shoulders) */
            assert_true(seg[k].com > 0);
            assert_true(k == CREW_TRUNK || seg[k].com < seg[k].length);
            assert_true(seg[k].izz > 0);
        }
        assert_close(sum + feet[sex] / 100.0 * c.mass, c.mass, 0.001 * c.mass);
    }
}

static void test_range(void **state)
{
    char warn[256];
    eva_diag d;
    eva_crew c = {1, 1.78, 80.0, EVA_SEX_MALE};
    (void)state;
    assert_int_equal(crew_check(&c, warn, sizeof warn, &d), 0);
    assert_string_equal(warn, "");
    c.stature = CREW_STATURE_NASA_MIN;
    assert_int_equal(crew_check(&c, warn, sizeof warn, &d), 0);
    c.stature = CREW_STATURE_NASA_MAX;
    assert_int_equal(crew_check(&c, warn, sizeof warn, &d), 0);
    c.stature = 1.40;
    assert_int_equal(crew_check(&c, warn, sizeof warn, &d), 1);
    assert_non_null(strstr(warn, "NASA"));
    c.stature = 2.0;
    assert_int_equal(crew_check(&c, warn, sizeof warn, &d), 1);
    c.stature = 0.5;
    assert_int_equal(crew_check(&c, warn, sizeof warn, &d), -1);
    assert_non_null(strstr(d.msg, "stature"));
    c.stature = 2.5;
    assert_int_equal(crew_check(&c, warn, sizeof warn, &d), -1);
    c.stature = 1.7;
    c.mass = 20.0;
    assert_int_equal(crew_check(&c, warn, sizeof warn, &d), -1);
    assert_non_null(strstr(d.msg, "mass"));
    c.mass = 250.0;
    assert_int_equal(crew_check(&c, warn, sizeof warn, &d), -1);
    c.mass = 60.0;
    c.sex = (eva_sex)7;
    assert_int_equal(crew_check(&c, warn, sizeof warn, &d), -1);
    assert_int_equal(crew_build(&c, NULL, &ma, &d), -1);
}

static void test_sex_names(void **state)
{
    eva_sex s;
    (void)state;
    assert_int_equal(crew_sex_parse("Female", &s), 0);
    assert_int_equal(s, EVA_SEX_FEMALE);
    assert_int_equal(crew_sex_parse("MALE", &s), 0);
    assert_int_equal(s, EVA_SEX_MALE);
    assert_int_equal(crew_sex_parse("males", &s), -1);
    assert_int_equal(crew_sex_parse("", &s), -1);
    assert_string_equal(crew_sex_name(EVA_SEX_FEMALE), "female");
}

/* The grip puts the payload c.m. `distal` beyond the hand c.m. along the
 * hand (-y of its frame) and `side` along +x; the other bodies keep theirs. */
static void test_payload_grip(void **state)
{
    crew_payload p;
    double ch[2], cp[2];
    eva_diag d;
    int hand, k;
    (void)state;
    assert_int_equal(sdfile_read("../presets/astronaut.sd", &ma, &d), 0);
    mb = ma;
    hand = eva_model_find_body(&ma, "hand");
    assert_int_equal(crew_payload_body(&ma, hand), eva_model_find_body(&ma, "payload"));
    p.mass = 300.0;
    p.izz = 12.5;
    p.grip[0] = 0.4;
    p.grip[1] = -0.1;
    p.size[0] = p.size[1] = 0;
    assert_int_equal(crew_apply_payload(&mb, hand, &p, &d), 0);
    k = crew_payload_body(&mb, hand);
    assert_true(mb.body[k].mass == 300.0 && mb.body[k].izz == 12.5);
    eva_model_ref_com(&mb, hand, ch);
    eva_model_ref_com(&mb, k, cp);
    assert_close(cp[0] - ch[0], -0.1, 1e-15);
    assert_close(cp[1] - ch[1], -0.4, 1e-15);
    assert_close(mb.total_mass, ma.total_mass - 1201.0 + 300.0, 1e-9);
    for (k = 0; k < hand + 1; k++)
        assert_memory_equal(&ma.body[k], &mb.body[k], sizeof ma.body[k]);
    /* the study's payload reproduces the file's weld exactly */
    crew_default_payload(&p);
    assert_int_equal(crew_apply_payload(&mb, hand, &p, &d), 0);
    assert_memory_equal(&ma.body[hand + 1], &mb.body[hand + 1], sizeof ma.body[0]);
    /* a model without a payload gets one welded to the endpoint */
    mb.nbody = hand + 1;
    assert_int_equal(crew_apply_payload(&mb, hand, &p, &d), 0);
    assert_int_equal(mb.nbody, hand + 2);
    assert_int_equal(mb.body[hand + 1].parent, hand);
    assert_string_equal(mb.body[hand + 1].name, "payload");
    p.mass = -1;
    assert_int_equal(crew_apply_payload(&mb, hand, &p, &d), -1);
}

/* The fixed preset (a kinematic run) on model m into r. */
static void run_fixed(const eva_model *m, eva_scenario *s, eva_result *r)
{
    eva_diag d;
    if (scn_load(FIXED_PRESET, s, NULL, &d) || scn_resolve(s, m, &d))
        fail_msg("%s:%d: %s", d.file, d.line, d.msg);
    sim_result_init(r);
    eva_diag_clear(&d);
    if (tu_run(m, s, r, &d) != 0)
        fail_msg("run: %s%s", d.msg, r->fail_reason);
}

static double max_abs_tau(const eva_result *r)
{
    double mx = 0;
    long i;
    for (i = 0; i < (long)r->n * r->nq; i++)
        mx = fmax(mx, fabs(r->tau[i]));
    return mx;
}

/* Inverse dynamics is linear in masses and inertias at fixed kinematics,
 * and the kinematics of a kinematic run depend on lengths only: twice the
 * body and twice the payload give twice every torque (to the 6-digit
 * rounding of the segment values). */
static void test_double_mass_doubles_torques(void **state)
{
    crew_payload p;
    eva_result ra, rb;
    double scale;
    long i;
    (void)state;
    crew_default_payload(&p);
    build(&ma, 1.78, 80.0, EVA_SEX_MALE, &p);
    p.mass *= 2;
    p.izz *= 2;
    build(&mb, 1.78, 160.0, EVA_SEX_MALE, &p);
    run_fixed(&ma, &sa, &ra);
    run_fixed(&mb, &sb, &rb);
    assert_int_equal(ra.n, rb.n);
    assert_true(ra.n > 100);
    scale = max_abs_tau(&ra);
    assert_true(scale > 10);
    for (i = 0; i < (long)ra.n * ra.nq; i++) {
        assert_close(rb.q[i], ra.q[i], 1e-12);
        assert_close(rb.tau[i], 2 * ra.tau[i], 2e-5 * scale);
    }
    sim_result_free(&ra);
    sim_result_free(&rb);
}

/* Torques of a kinematic run are affine in the payload mass (the same
 * kinematics, the payload's share of the inverse dynamics linear in its
 * mass): three masses give collinear torques at every sample and joint,
 * and the payload's share is not zero. */
static void test_torque_affine_in_payload_mass(void **state)
{
    static const double mass[3] = {0.0, 600.0, 1500.0};
    crew_payload p;
    eva_result r[3];
    long i;
    int k, moved = 0;
    (void)state;
    crew_default_payload(&p);
    for (k = 0; k < 3; k++) {
        eva_model *m = k == 0 ? &ma : k == 1 ? &mb : &mc;
        eva_scenario *s = k == 0 ? &sa : k == 1 ? &sb : &sc;
        p.mass = mass[k];
        build(m, 1.78, 70.0, EVA_SEX_MALE, &p);
        run_fixed(m, s, &r[k]);
    }
    for (i = 0; i < (long)r[0].n * r[0].nq; i++) {
        double slope1 = (r[1].tau[i] - r[0].tau[i]) / (mass[1] - mass[0]);
        double slope2 = (r[2].tau[i] - r[0].tau[i]) / (mass[2] - mass[0]);
        assert_close(slope2, slope1, 1e-9 * (1 + fabs(slope1)));
        if (fabs(slope1) > 1e-4)
            moved = 1;
    }
    assert_true(moved);
    for (k = 0; k < 3; k++)
        sim_result_free(&r[k]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_is_astronaut_sd),
        cmocka_unit_test(test_stature_scaling),
        cmocka_unit_test(test_mass_scaling),
        cmocka_unit_test(test_mass_budget),
        cmocka_unit_test(test_range),
        cmocka_unit_test(test_sex_names),
        cmocka_unit_test(test_payload_grip),
        cmocka_unit_test(test_double_mass_doubles_torques),
        cmocka_unit_test(test_torque_affine_in_payload_mass),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

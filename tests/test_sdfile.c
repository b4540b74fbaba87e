/* test_sdfile.c — the .sd reader: the shipped astronaut, the accepted
 * syntax, and every kind of rejected input with its line and column. */
#include <locale.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fileio.h"
#include "sdfile.h"
#include "bad_case.h"

static eva_model model; /* large: keep it off the stack */
static eva_diag diag;

static int parse(const char *text)
{
    eva_diag_clear(&diag);
    return sdfile_parse(text, "t.sd", &model, &diag);
}

static void expect_ok(const char *text)
{
    if (parse(text) != 0)
        fail_msg("expected success, got %d:%d: %s\n--- input ---\n%s", diag.line, diag.col,
                 diag.msg, text);
}

#define NEAR(a, b) assert_true(fabs((a) - (b)) < 1e-12)

/* ---- the shipped astronaut --------------------------------------------- */

static void test_astronaut(void **state)
{
    static const char *const names[] = {"shank", "forearm", "hand", "payload"};
    /* masses as written in presets/astronaut.sd */
    const double total = 6.928 + 22.656 + 40.32 + 4.336 + 2.592 + 0.976 + 1201.0;
    int k;
    (void)state;
    eva_diag_clear(&diag);
    if (sdfile_read("../presets/astronaut.sd", &model, &diag) != 0)
        fail_msg("%s:%d:%d: %s", diag.file, diag.line, diag.col, diag.msg);
    assert_string_equal(model.path, "../presets/astronaut.sd");
    assert_int_equal(model.nbody, 7);
    assert_int_equal(model.nq, 6);
    NEAR(model.total_mass, total);
    NEAR(model.gravity[0], 0.0);
    NEAR(model.gravity[1], 0.0);
    for (k = 0; k < 4; k++)
        assert_true(eva_model_find_body(&model, names[k]) >= 0);
    /* a chain in file order, the payload welded to the hand */
    assert_int_equal(model.chain, 1);
    for (k = 0; k < model.nbody; k++) {
        assert_int_equal(model.body[k].parent, k - 1);
        assert_true(model.body[k].line > (k ? model.body[k - 1].line : 0));
        if (k < 6) {
            assert_int_equal(model.body[k].joint, EVA_JOINT_PIN);
            assert_int_equal(model.body[k].q, k);
            assert_int_equal(model.q_body[k], k);
        }
    }
    k = eva_model_find_body(&model, "payload");
    assert_int_equal(k, 6);
    assert_int_equal(model.body[k].joint, EVA_JOINT_WELD);
    assert_int_equal(model.body[k].q, -1);
    assert_string_equal(model.body[model.body[k].parent].name, "hand");
    NEAR(model.body[k].mass, 1201.0);
    NEAR(model.body[k].izz, 290.0);
    NEAR(model.body[k].btj[1], 0.65);
    k = eva_model_find_body(&model, "thigh");
    NEAR(model.body[k].izz, 0.456935);
    NEAR(model.body[k].btj[0], 0.0);
    NEAR(model.body[k].btj[1], -0.254894);
    NEAR(model.body[k].itj[1], 0.197847);
    /* the payload is moved by every coordinate */
    assert_true(model.body[6].qmask == 0x3f);
}

/* Every prefix of the real file: must never crash, and either parse or say
 * where and why. */
static void test_astronaut_prefixes(void **state)
{
    eva_diag d;
    char *text, *cut;
    size_t n, i;
    (void)state;
    text = eva_read_file("../presets/astronaut.sd", &d);
    assert_non_null(text);
    n = strlen(text);
    cut = malloc(n + 1);
    assert_non_null(cut);
    for (i = 0; i <= n; i++) {
        memcpy(cut, text, i);
        cut[i] = '\0';
        if (parse(cut) != 0)
            assert_true(diag.msg[0] != '\0');
    }
    free(cut);
    free(text);
}

/* ---- accepted syntax ---------------------------------------------------- */

static void test_keyword_case_and_aliases(void **state)
{
    (void)state;
    expect_ok("GRAVITY = 0 -9.81 0\n"
              "Language = c   PREFIX = sd\n"
              "BODY = Leg  Inboard = $GROUND  JOINT = PIN\n"
              "  MASS = 2  INERTIA = 1 1 0.5\n"
              "  BodyToJoint = 0 -1 0  InbToJoint = 0.5 0 0  Pin = 0 0 1\n"
              "  PRESCRIBED\n"
              "body = Foot inb = Leg joint = WeLd mass = 1 btj = 0 0.1 0 itj = 0 -1 0\n"
              "  prescribed = 0?\n");
    assert_int_equal(model.nbody, 2);
    assert_int_equal(model.nq, 1);
    NEAR(model.gravity[1], -9.81);
    assert_string_equal(model.body[0].name, "Leg"); /* names keep their case */
    assert_int_equal(model.body[0].parent, -1);
    assert_int_equal(model.body[1].parent, 0);
    assert_int_equal(model.body[1].joint, EVA_JOINT_WELD);
    NEAR(model.body[0].izz, 0.5);
    NEAR(model.body[0].btj[1], -1.0);
    NEAR(model.body[0].itj[0], 0.5);
    NEAR(model.body[1].btj[1], 0.1);
    NEAR(model.body[1].itj[1], -1.0);
    assert_int_equal(model.body[0].line, 3);
    assert_int_equal(model.body[1].line, 7);
}

static void test_question_suffix(void **state)
{
    (void)state;
    expect_ok("body = a inb = $ground joint = pin mass = 3.5? inertia = 1? 2? 0.25?\n"
              "btj = 0? -0.5? 0? itj = 1e-1? +2.? -.0e+1?\n");
    NEAR(model.body[0].mass, 3.5);
    NEAR(model.body[0].izz, 0.25);
    NEAR(model.body[0].btj[1], -0.5);
    NEAR(model.body[0].itj[0], 0.1);
    NEAR(model.body[0].itj[1], 2.0);
}

static void test_inertia_nine(void **state)
{
    (void)state;
    /* '?' below the diagonal */
    expect_ok("body = a inb = $ground joint = pin mass = 1\n"
              "inertia = 1 0.1 0.2\n"
              "          ? 2   0.3\n"
              "          ? ?   3?\n");
    NEAR(model.body[0].izz, 3.0);
    /* '?' above the diagonal, numbers with '?' elsewhere */
    expect_ok("body = a inb = $ground joint = pin mass = 1\n"
              "inertia = 1? ? ? -0.1 2 ? -0.2? 0.3 4\n");
    NEAR(model.body[0].izz, 4.0);
    /* all given and symmetric */
    expect_ok("body = a inb = $ground joint = pin mass = 1 inertia = 1 0 0 0 1 0 0 0 7\n");
    NEAR(model.body[0].izz, 7.0);
}

static void test_tree(void **state)
{
    int root, l, r, tip;
    double c[2];
    (void)state;
    expect_ok("body = root inb = $ground joint = pin mass = 4 btj = 0 -1 0 itj = 0 0 0\n"
              "body = left inb = root joint = pin mass = 1 btj = 1 0 0 itj = -0.5 0.5 0\n"
              "body = right inb = root joint = pin mass = 1 btj = -1 0 0 itj = 0.5 0.5 0\n"
              "body = tip inb = left joint = weld mass = 2 btj = 0 0 0 itj = -1 0 0\n");
    root = eva_model_find_body(&model, "root");
    l = eva_model_find_body(&model, "left");
    r = eva_model_find_body(&model, "right");
    tip = eva_model_find_body(&model, "tip");
    assert_int_equal(model.nq, 3);
    assert_int_equal(model.body[l].parent, root);
    assert_int_equal(model.body[r].parent, root);
    assert_int_equal(model.body[tip].parent, l);
    /* the two branches are independent */
    assert_true((model.body[r].qmask & ((uint64_t)1 << model.body[l].q)) == 0);
    assert_true((model.body[l].qmask & ((uint64_t)1 << model.body[r].q)) == 0);
    assert_true(model.body[root].submask == 0xf);
    assert_true(model.body[l].submask == (((uint64_t)1 << l) | ((uint64_t)1 << tip)));
    /* reference c.m. by hand: root (0,1); left (0,1)+(-0.5,0.5)-(1,0) */
    eva_model_ref_com(&model, l, c);
    NEAR(c[0], -1.5);
    NEAR(c[1], 1.5);
    eva_model_ref_com(&model, r, c);
    NEAR(c[0], 1.5);
    NEAR(c[1], 1.5);
    eva_model_ref_com(&model, tip, c);
    NEAR(c[0], -2.5);
    NEAR(c[1], 1.5);
}

static void test_layout(void **state)
{
    (void)state;
    /* numbers run on across lines and comments; CRLF; '#' right after a
     * value; keywords glued to '='; tabs */
    expect_ok("# header\r\n"
              "body=a\tinb=$ground joint=pin mass=2#kg\r\n"
              "inertia = 1 # Ixx\r\n"
              "   2        # Iyy\r\n"
              "   3\r\n"
              "btj =\r\n 0 -1 0\r\n");
    NEAR(model.body[0].mass, 2.0);
    NEAR(model.body[0].izz, 3.0);
    NEAR(model.body[0].btj[1], -1.0);
    /* defaults: btj, itj, inertia zero */
    expect_ok("body = a inb = $ground joint = pin mass = 0");
    NEAR(model.body[0].izz, 0.0);
    NEAR(model.body[0].btj[0], 0.0);
    NEAR(model.body[0].itj[1], 0.0);
    /* a pin axis of any positive length along +z; underflow is zero */
    expect_ok("body = a inb = $ground joint = pin mass = 1e-400 pin = 0 -0 2.5\n");
    assert_true(model.body[0].mass >= 0.0 && model.body[0].mass < 1e-300);
}

static void test_body_limit(void **state)
{
    char *text = malloc(200 * (EVA_MAX_BODIES + 2));
    size_t n = 0;
    int k;
    (void)state;
    assert_non_null(text);
    n += (size_t)sprintf(text, "body = b0 inb = $ground joint = pin mass = 1\n");
    for (k = 1; k < EVA_MAX_BODIES; k++)
        n += (size_t)sprintf(text + n, "body = b%d inb = b%d joint = pin mass = 1\n", k,
                             k - 1);
    expect_ok(text);
    assert_int_equal(model.nbody, EVA_MAX_BODIES);
    assert_int_equal(model.nq, EVA_MAX_BODIES);
    sprintf(text + n, "body = b%d inb = b0 joint = pin mass = 1\n", EVA_MAX_BODIES);
    assert_int_equal(parse(text), -1);
    assert_int_equal(diag.line, EVA_MAX_BODIES + 1);
    assert_int_equal(diag.col, 1);
    assert_non_null(strstr(diag.msg, "the limit is 64"));
    free(text);
}

static void test_numeric_locale(void **state)
{
    (void)state;
    /* in a locale with a decimal comma, "1.5" still means one and a half */
    if (!setlocale(LC_NUMERIC, "de_DE.UTF-8") && !setlocale(LC_NUMERIC, "fr_FR.UTF-8") &&
        !setlocale(LC_NUMERIC, "de_DE") && !setlocale(LC_NUMERIC, "fr_FR"))
        skip();
    expect_ok("body = a inb = $ground joint = pin mass = 1.5\n");
    setlocale(LC_NUMERIC, "C");
    NEAR(model.body[0].mass, 1.5);
}

/* ---- rejected input ----------------------------------------------------- */

#define P "body = a\ninb = $ground\njoint = pin\nmass = 1\n" /* lines 1-4 */

static const bad_case bad[] = {
    /* outside the planar subset */
    {"body = a\ninb = $ground\njoint = slider\nmass = 1\n", 3, 9,
     "joint type 'slider' is not supported: the planar subset supports pin (about z) and weld"},
    {"body = a\ninb = $ground\njoint = BALL\nmass = 1\n", 3, 9, "'BALL' is not supported"},
    {"body = a\ninb = $ground\njoint = free\nmass = 1\n", 3, 9, "supports pin (about z) and weld"},
    {"body = a\ninb = $ground\njoint = hinge\nmass = 1\n", 3, 9, "unknown joint type 'hinge'"},
    {P "pin = 0 1 0\n", 5, 9, "pins parallel to +z only"},
    {P "pin = 0.1 0 1\n", 5, 7, "tilted pin axis"},
    {P "pin = 0 0 -1\n", 5, 11, "pins along +z only"},
    {P "pin = 0 0 0\n", 5, 11, "pin axis is zero"},
    {P "btj = 0 1 0.5\n", 5, 11, "z component of 'btj' must be 0: the planar subset supports vectors in the x-y plane"},
    {P "inbtojoint = 1 2 3\n", 5, 18, "z component of 'inbtojoint'"},
    {"gravity = 0 0 -9.81\n" P, 1, 15, "z component of 'gravity' must be 0"},
    {P "loop = b inb = a joint = pin\n", 5, 1, "loop joints are not supported: the planar subset supports a tree"},
    {P "constraint = c\n", 5, 1, "constraints are not supported"},
    {P "stabvel = 0.1\n", 5, 1, "'stabvel' is not supported"},
    {P "colour = red\n", 5, 1, "unknown keyword 'colour': the planar subset supports gravity"},
    /* the tree */
    {"body = a\ninb = b\njoint = pin\nmass = 1\n", 2, 7, "unknown inboard body 'b': expected $ground or a body defined earlier"},
    {P "body = b\ninb = A\njoint = pin\nmass = 1\n", 6, 7, "case-sensitive: did you mean 'a'?"},
    {P "body = b\ninb = c\njoint = pin\nmass = 1\nbody = c inb = $ground\n", 6, 7, "unknown inboard body 'c'"},
    {"body = a inb = a", 1, 16, "cannot be its own inboard body"},
    {P "body = a\n", 5, 8, "duplicate body name 'a' (body 'a' is on line 1)"},
    {P "body = A\n", 5, 8, "duplicate body name 'A'"},
    {"body = a\ninb = $ground\njoint = pin\nbody = b\n", 1, 1, "body 'a' has no 'mass =' statement"},
    {P "body = b\ninb = a\njoint = weld\n", 5, 1, "body 'b' has no 'mass ='"},
    {"body = a inb = $ground mass = 1", 1, 1, "has no 'joint =' statement"},
    {"body = a joint = pin mass = 1", 1, 1, "has no 'inb =' statement"},
    {"body = a\ninb = $ground\njoint = weld\nmass = 1\npin = 0 0 1\n", 5, 1, "weld joint, which has no pin axis"},
    {"mass = 1\n" P, 1, 1, "'mass' must follow a 'body = NAME' statement"},
    {"\n  inb = $ground\n", 2, 3, "'inb' must follow"},
    {P "mass = 2\n", 5, 1, "'mass' is given twice for body 'a' (first on line 4)"},
    {P "inboard = $ground\n", 5, 1, "'inboard' is given twice for body 'a' (first on line 2)"},
    {"gravity = 0 0 0\ngravity = 0 0 0\n" P, 2, 1, "gravity is given twice (first on line 1)"},
    /* names */
    {"body = 3a", 1, 8, "body name '3a' is not valid"},
    {"body = a-b", 1, 8, "body name 'a-b' is not valid"},
    {"body = a\001b", 1, 8, "body name 'a?b' is not valid"},
    {"body = abcdefghijklmnopqrstuvwxyz012345", 1, 8, "longer than 31 characters"},
    {"body = $ground", 1, 8, "reserved for the ground"},
    {"body = inb = $ground", 1, 8, "'inb' is a keyword, not a body name"},
    {"body =", 1, 7, "expected a body name after 'body =', found end of file"},
    {"body = = a", 1, 8, "expected a body name after 'body =', found '='"},
    {"body = a inb = $ground joint =", 1, 31, "expected a joint type (pin or weld)"},
    /* numbers */
    {"body = a\ninb = $ground\njoint = pin\nmass = -1\n", 4, 8, "mass must not be negative"},
    {P "inertia = 1 1 -2\n", 5, 15, "Izz must not be negative"},
    {P "inertia = 1 0 0 0 1 0 0 0 -1\n", 5, 27, "Izz must not be negative"},
    {P "inertia = -1 1 1\n", 5, 11, "Ixx must not be negative"},
    {"body = a\ninb = $ground\njoint = pin\nmass = nan\n", 4, 8, "'nan' is not a finite number"},
    {"body = a\ninb = $ground\njoint = pin\nmass = -Inf\n", 4, 8, "'-Inf' is not a finite number"},
    {"body = a\ninb = $ground\njoint = pin\nmass = infinity?\n", 4, 8, "not a finite number"},
    {"body = a\ninb = $ground\njoint = pin\nmass = 1e999\n", 4, 8, "number '1e999' is out of range"},
    {"body = a\ninb = $ground\njoint = pin\nmass = -1e400\n", 4, 8, "out of range"},
    {"body = a\ninb = $ground\njoint = pin\nmass = 1.2x\n", 4, 11, "unexpected 'x' after the number in '1.2x'"},
    {"body = a\ninb = $ground\njoint = pin\nmass = 1..2\n", 4, 10, "unexpected '.'"},
    {"body = a\ninb = $ground\njoint = pin\nmass = 1e\n", 4, 9, "unexpected 'e'"},
    {"body = a\ninb = $ground\njoint = pin\nmass = 1e+\n", 4, 9, "unexpected 'e'"},
    {"body = a\ninb = $ground\njoint = pin\nmass = 0x10\n", 4, 9, "unexpected 'x'"},
    {"body = a\ninb = $ground\njoint = pin\nmass = 1?5\n", 4, 9, "unexpected '?'"},
    {"body = a\ninb = $ground\njoint = pin\nmass = 1??\n", 4, 9, "unexpected '?'"},
    {"body = a\ninb = $ground\njoint = pin\nmass = -\n", 4, 8, "expected a number, found '-'"},
    {"body = a\ninb = $ground\njoint = pin\nmass = .e5\n", 4, 8, "expected a number, found '.e5'"},
    {"body = a\ninb = $ground\njoint = pin\nmass = ?\n", 4, 8, "a bare '?'"},
    {P "btj = ? 0 0\n", 5, 7, "a bare '?'"},
    {"body = a\ninb = $ground\njoint = pin\nmass = 1 2\n", 4, 10, "too many numbers for 'mass': it takes 1 number"},
    {"body = a\ninb = $ground\njoint = pin\nmass =\n", 4, 7, "'mass' takes 1 number (kg), found 0 before end of file"},
    {"body = a\ninb = $ground\njoint = pin\nmass = x\n", 4, 8, "'mass' takes 1 number (kg): expected a number, found 'x'"},
    {"body = a\ninb = $ground\njoint = pin\nmass =\ninertia = 1 1 1\n", 4, 7, "'mass' takes 1 number (kg), found 0 before 'inertia'"},
    {P "pin = 0 0 up\n", 5, 11, "'pin' takes 3 numbers (the axis, 0 0 1): expected another number, found 'up'"},
    {P "btj = 0 1\n", 5, 10, "'btj' takes 3 numbers (x y z), found 2"},
    {P "itj = 0 1 0 0\n", 5, 13, "too many numbers for 'itj'"},
    {P "pin = 0 0\n", 5, 10, "'pin' takes 3 numbers"},
    {"gravity = 0 -9.81\n" P, 1, 18, "'gravity' takes 3 numbers"},
    {P "inertia = 1 2 3 4 5\n", 5, 20, "'inertia' takes 3 numbers (Ixx Iyy Izz) or 9 (the matrix by rows), found 5"},
    {P "inertia = 1 2 3 4 5 6 7 8 9 10\n", 5, 29, "too many numbers for 'inertia'"},
    {P "inertia = 1 ? 1\n", 5, 13, "a bare '?' stands only for a symmetric off-diagonal entry"},
    {P "inertia = ? 0 0 0 1 0 0 0 1\n", 5, 11, "cannot stand for the diagonal entry Ixx"},
    {P "inertia = 1 ? 0 ? 1 0 0 0 1\n", 5, 17, "Ixy and Iyx are both '?'"},
    {P "inertia = 1 ? 0\n ? 1 0 0 0 1\n", 6, 2, "both '?'"},
    {P "inertia = 1 0.5 0 0.25 1 0 0 0 1\n", 5, 19, "inertia is not symmetric"},
    {P "prescribed =\n", 5, 13, "'prescribed' takes"},
    /* structure */
    {"body = a 5", 1, 10, "unexpected number '5'"},
    {"body = a\ninb = $ground\njoint = pin\nmass 5\n", 4, 6, "expected '=' after 'mass', found '5'"},
    {"body = a\ninb = $ground\njoint = pin\nmass", 4, 5, "expected '=' after 'mass'"},
    {P "= 5\n", 5, 1, "unexpected '='"},
    {P "mass == 1\n", 5, 1, "given twice"},
    {"body = a inb = $ground joint = pin mass == 1", 1, 42, "'mass' takes 1 number (kg): expected a number, found '='"},
};

static int read_sd(const char *text, const char *fname, void *m, eva_diag *d)
{
    return sdfile_parse(text, fname, m, d);
}

static void test_bad_inputs(void **state)
{
    (void)state;
    bad_cases_check(bad, sizeof bad / sizeof bad[0], "t.sd", read_sd, &model);
}

/* Errors without a position: about the file as a whole. */
static void test_whole_file_errors(void **state)
{
    static const char *const texts[] = {"", "# nothing\n\n", "language = c prefix = sd\n"};
    size_t i;
    (void)state;
    for (i = 0; i < 3; i++) {
        assert_int_equal(parse(texts[i]), -1);
        assert_int_equal(diag.line, 0);
        assert_non_null(strstr(diag.msg, "no bodies"));
    }
    assert_int_equal(parse("body = a inb = $ground joint = weld mass = 1\n"), -1);
    assert_non_null(strstr(diag.msg, "no pin joint"));
    assert_int_equal(parse("body = a inb = $ground joint = pin mass = 1"), 0);
    assert_int_equal(sdfile_read("no/such/file.sd", &model, &diag), -1);
    assert_string_equal(diag.file, "no/such/file.sd");
}

/* A UTF-8 byte-order mark is skipped, as in .eva files: the same model as
 * without it, and columns on line 1 count from after it. */
static void test_byte_order_mark(void **state)
{
    (void)state;
    expect_ok("\xEF\xBB\xBF" "body = a inb = $ground joint = pin mass = 2\n");
    assert_int_equal(model.nbody, 1);
    NEAR(model.body[0].mass, 2.0);
    assert_int_equal(parse("\xEF\xBB\xBF" "bodyy = a\n"), -1);
    assert_int_equal(diag.line, 1);
    assert_int_equal(diag.col, 1);
    assert_non_null(strstr(diag.msg, "bodyy"));
    /* a BOM anywhere else is not one */
    assert_int_equal(parse("body = a inb = $ground joint = pin mass = 2\n\xEF\xBB\xBF\n"), -1);
}

static void test_long_line(void **state)
{
    size_t n = EVA_LINE_MAX + 10;
    char *text = malloc(n + 64);
    (void)state;
    assert_non_null(text);
    strcpy(text, P);
    memset(text + strlen(P), '#', n);
    strcpy(text + strlen(P) + n, "\nmass = 1\n");
    assert_int_equal(parse(text), -1);
    assert_int_equal(diag.line, 5);
    assert_int_equal(diag.col, EVA_LINE_MAX + 1);
    assert_non_null(strstr(diag.msg, "longer than the limit of 4096"));
    /* exactly at the limit (plus CR) is fine */
    strcpy(text, P);
    memset(text + strlen(P), '#', EVA_LINE_MAX);
    strcpy(text + strlen(P) + EVA_LINE_MAX, "\r\n");
    expect_ok(text);
    free(text);
}

/* Random mutations of a valid file: never crash, always either a model or
 * a positioned message. (A cheap stand-in for the libFuzzer target.) */
static void test_mutations(void **state)
{
    static const char base[] =
        "gravity = 0 -9.81 0\nbody = a inb = $ground joint = pin mass = 1.5?\n"
        "inertia = 1 ? 0 0.1 2 0 0 0 3 btj = 0 -1 0 itj = 0 0 0 pin = 0 0 1\n"
        "body = b inb = a joint = weld mass = 2 prescribed = 0? # c\n";
    static const char alphabet[] = " \t\n\r=#?.-+e0123456789abz$\001\377";
    char buf[sizeof base + 64];
    unsigned seed = 12345;
    int it, j;
    (void)state;
    for (it = 0; it < 20000; it++) {
        size_t n;
        memcpy(buf, base, sizeof base);
        n = sizeof base - 1;
        for (j = 0; j < 1 + it % 4; j++) {
            size_t pos;
            seed = seed * 1103515245u + 12345u;
            pos = (seed >> 8) % (n + 1);
            seed = seed * 1103515245u + 12345u;
            if ((seed >> 4) % 3 == 0 && n + 1 < sizeof buf) { /* insert */
                memmove(buf + pos + 1, buf + pos, n - pos + 1);
                buf[pos] = alphabet[(seed >> 12) % (sizeof alphabet - 1)];
                n++;
            } else if ((seed >> 4) % 3 == 1 && pos < n) { /* delete */
                memmove(buf + pos, buf + pos + 1, n - pos);
                n--;
            } else if (pos < n) { /* replace */
                buf[pos] = alphabet[(seed >> 12) % (sizeof alphabet - 1)];
            }
        }
        if (parse(buf) != 0) {
            assert_true(diag.msg[0] != '\0');
            assert_true(diag.line >= 0 && diag.col >= 0);
        } else {
            assert_true(model.nbody >= 1 && model.nq >= 1);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_astronaut),
        cmocka_unit_test(test_astronaut_prefixes),
        cmocka_unit_test(test_keyword_case_and_aliases),
        cmocka_unit_test(test_question_suffix),
        cmocka_unit_test(test_inertia_nine),
        cmocka_unit_test(test_tree),
        cmocka_unit_test(test_layout),
        cmocka_unit_test(test_body_limit),
        cmocka_unit_test(test_numeric_locale),
        cmocka_unit_test(test_bad_inputs),
        cmocka_unit_test(test_whole_file_errors),
        cmocka_unit_test(test_byte_order_mark),
        cmocka_unit_test(test_long_line),
        cmocka_unit_test(test_mutations),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

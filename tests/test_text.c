/* test_text.c — the shared text utilities: blank and word tests, the
 * C-locale number parsers, shortest round-trip formatting (random doubles
 * read back bit for bit), CSV fields read back by an RFC 4180 reader, the
 * monotonic clock and the degree constants. */
#define _GNU_SOURCE
#include "testutil.h"

#include <limits.h>
#include <locale.h>

#include "text.h"

static void test_blank_ctrl_words(void **state)
{
    (void)state;
    assert_true(txt_blank(' ') && txt_blank('\t'));
    assert_false(txt_blank('\n') || txt_blank('x') || txt_blank(0));
    assert_true(txt_ctrl(0) && txt_ctrl('\n') && txt_ctrl(0x1f) && txt_ctrl(0x7f));
    assert_false(txt_ctrl(' ') || txt_ctrl('~') || txt_ctrl(0xc3));
    assert_true(txt_word_eq("CCW", "ccw"));
    assert_true(txt_word_eq("", ""));
    assert_false(txt_word_eq("ccw", "cc"));
    assert_false(txt_word_eq("cc", "ccw"));
    assert_true(txt_word_eqn("Fixed!", 5, "fixed"));
    assert_false(txt_word_eqn("Fixed", 4, "fixed"));
    /* only ASCII letters fold: a UTF-8 byte is itself */
    assert_false(txt_word_eq("\xc3\xa9", "\xc3\x89"));
}

/* UTF-8 the textbook way (RFC 3629 section 3): the bytes of code point cp,
 * returns their count. */
static int utf8_encode(unsigned long cp, unsigned char out[4])
{
    if (cp < 0x80) {
        out[0] = (unsigned char)cp;
        return 1;
    }
    if (cp < 0x800) {
        out[0] = (unsigned char)(0xc0 | (cp >> 6));
        out[1] = (unsigned char)(0x80 | (cp & 0x3f));
        return 2;
    }
    if (cp < 0x10000) {
        out[0] = (unsigned char)(0xe0 | (cp >> 12));
        out[1] = (unsigned char)(0x80 | ((cp >> 6) & 0x3f));
        out[2] = (unsigned char)(0x80 | (cp & 0x3f));
        return 3;
    }
    out[0] = (unsigned char)(0xf0 | (cp >> 18));
    out[1] = (unsigned char)(0x80 | ((cp >> 12) & 0x3f));
    out[2] = (unsigned char)(0x80 | ((cp >> 6) & 0x3f));
    out[3] = (unsigned char)(0x80 | (cp & 0x3f));
    return 4;
}

/* Is b[0..n) the encoding of a Unicode scalar value? Read the payload bits
 * whatever the marker bits say, then ask the encoder: the encoding of the
 * value read must be these very bytes (which rules out overlong forms and
 * bad markers), and the value must be a scalar value. */
static int utf8_oracle(const unsigned char *b, int n)
{
    static const unsigned char lead_bits[5] = {0, 0x7f, 0x1f, 0x0f, 0x07};
    unsigned char enc[4];
    unsigned long cp = b[0] & lead_bits[n];
    int i;
    for (i = 1; i < n; i++)
        cp = (cp << 6) | (b[i] & 0x3f);
    if (cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff))
        return 0;
    return utf8_encode(cp, enc) == n && memcmp(enc, b, (size_t)n) == 0;
}

/* txt_utf8_seq against the encoder: every code point's bytes are one
 * sequence of their length (and none when cut short); every byte string
 * of 1 to 3 bytes, and 4-byte ones over every first two bytes, is
 * accepted exactly when it is a code point's encoding. */
static void test_utf8(void **state)
{
    unsigned char b[5] = {0};
    unsigned long cp, x;
    long accepted[5] = {0};
    int n;
    (void)state;
    for (cp = 0; cp <= 0x10ffff; cp++) {
        if (cp >= 0xd800 && cp <= 0xdfff)
            continue;
        n = utf8_encode(cp, b);
        assert_int_equal(txt_utf8_seq((const char *)b, (size_t)n), n);
        assert_int_equal(txt_utf8_seq((const char *)b, (size_t)n - 1), 0); /* cut short */
    }
    for (n = 1; n <= 3; n++)
        for (x = 0; x < (1ul << (8 * n)); x++) {
            int k;
            long want;
            for (k = 0; k < n; k++)
                b[k] = (unsigned char)(x >> (8 * (n - 1 - k)));
            want = txt_utf8_seq((const char *)b, (size_t)n) == (size_t)n;
            assert_int_equal(want, utf8_oracle(b, n));
            accepted[n] += want;
        }
    for (x = 0; x < 65536; x++) {
        static const unsigned char tail[] = {0x00, 0x7f, 0x80, 0x9f, 0xa0, 0xbf, 0xc0, 0xff};
        size_t i, j;
        b[0] = (unsigned char)(x >> 8);
        b[1] = (unsigned char)x;
        for (i = 0; i < sizeof tail; i++)
            for (j = 0; j < sizeof tail; j++) {
                b[2] = tail[i];
                b[3] = tail[j];
                assert_int_equal(txt_utf8_seq((const char *)b, 4) == 4, utf8_oracle(b, 4));
            }
    }
    /* as many 2- and 3-byte sequences as code points of that length */
    assert_int_equal(accepted[2], 0x800 - 0x80);
    assert_int_equal(accepted[3], 0x10000 - 0x800 - 0x800);
    /* the prefix stops at the first bad byte */
    assert_int_equal(txt_utf8_prefix("wr\xc3\xa9st", 6), 6);
    assert_int_equal(txt_utf8_prefix("wr\xffist", 6), 2);
    assert_int_equal(txt_utf8_prefix("ab\xc3", 3), 2);
    assert_int_equal(txt_utf8_prefix("", 0), 0);
}

/* txt_echo: control and non-UTF-8 bytes as '?', characters kept whole,
 * "..." when cut. */
static void test_echo(void **state)
{
    char buf[32];
    (void)state;
    assert_string_equal(txt_echo("h\xffnd\x1b[2J", 8, 20, buf, sizeof buf), "h?nd?[2J");
    assert_string_equal(txt_echo("\xc3\xa9t\xc3\xa9", 5, 20, buf, sizeof buf), "\xc3\xa9t\xc3\xa9");
    /* max 4 falls inside the second e-acute: it is left out whole */
    assert_string_equal(txt_echo("\xc3\xa9t\xc3\xa9", 5, 4, buf, sizeof buf), "\xc3\xa9t...");
    assert_string_equal(txt_echo("abcdef", 6, 3, buf, sizeof buf), "abc...");
    assert_string_equal(txt_echo("abcdef", 6, 60, buf, 6), "ab...");
}

static txt_num num(const char *s, double *v)
{
    return txt_parse_number(s, strlen(s), v, NULL);
}

static void test_parse_number(void **state)
{
    double v = -1;
    size_t stop;
    (void)state;
    assert_int_equal(num("0.5", &v), TXT_NUM_OK);
    assert_true(v == 0.5);
    assert_int_equal(num("-1e-3", &v), TXT_NUM_OK);
    assert_true(v == -1e-3);
    assert_int_equal(num("+7", &v), TXT_NUM_OK);
    assert_true(v == 7.0);
    assert_int_equal(num("", &v), TXT_NUM_JUNK);
    assert_int_equal(num(" 1", &v), TXT_NUM_JUNK);
    assert_int_equal(num("1 ", &v), TXT_NUM_JUNK);
    assert_int_equal(num("0x10", &v), TXT_NUM_JUNK);
    assert_int_equal(num("1,5", &v), TXT_NUM_JUNK);
    assert_int_equal(num("inf", &v), TXT_NUM_NONFINITE);
    assert_int_equal(num("nan", &v), TXT_NUM_NONFINITE);
    assert_int_equal(num("1e999", &v), TXT_NUM_HUGE);
    /* underflow is a number (zero or subnormal), not an error */
    assert_int_equal(num("1e-999", &v), TXT_NUM_OK);
    assert_true(v == 0.0);
    /* only the given length is read; stop says where the number ended */
    assert_int_equal(txt_parse_number("2.5xyz", 3, &v, &stop), TXT_NUM_OK);
    assert_true(v == 2.5);
    assert_int_equal(stop, 3);
    assert_int_equal(txt_parse_number("2.5 x", 5, &v, &stop), TXT_NUM_JUNK);
    assert_int_equal(stop, 3);
    assert_string_equal(txt_num_why(TXT_NUM_OK), "");
    assert_non_null(strstr(txt_num_why(TXT_NUM_HUGE), "too large"));
}

/* The parser ignores the process locale ('.' is the decimal point even
 * where the locale says ','), when such a locale is installed. */
static void test_parse_number_locale(void **state)
{
    static const char *const comma[] = {"de_DE.UTF-8", "fr_FR.UTF-8", "de_DE", "fr_FR"};
    double v = 0;
    size_t i;
    char buf[64];
    (void)state;
    for (i = 0; i < sizeof comma / sizeof comma[0]; i++)
        if (setlocale(LC_NUMERIC, comma[i]) && strcmp(localeconv()->decimal_point, ",") == 0)
            break;
    if (i == sizeof comma / sizeof comma[0]) {
        setlocale(LC_NUMERIC, "C");
        skip(); /* no locale with a decimal comma here */
    }
    assert_int_equal(num("1.25", &v), TXT_NUM_OK);
    assert_true(v == 1.25);
    txt_fmt_double(1.25, buf, sizeof buf);
    assert_string_equal(buf, "1.25");
    setlocale(LC_NUMERIC, "C");
}

static void test_parse_long(void **state)
{
    long v = 0;
    const char *end;
    (void)state;
    assert_int_equal(txt_parse_long("42", 0, 100, &v, NULL), 0);
    assert_int_equal(v, 42);
    assert_int_equal(txt_parse_long("-1", -1, 1, &v, NULL), 0);
    assert_int_equal(v, -1);
    assert_int_equal(txt_parse_long("101", 0, 100, &v, NULL), -1);
    assert_int_equal(txt_parse_long("-1", 0, 100, &v, NULL), -1);
    assert_int_equal(txt_parse_long("", 0, 100, &v, NULL), -1);
    assert_int_equal(txt_parse_long("x", 0, 100, &v, NULL), -1);
    assert_int_equal(txt_parse_long("4x", 0, 100, &v, NULL), -1);
    assert_int_equal(txt_parse_long("2.0", 0, 100, &v, NULL), -1);
    assert_int_equal(txt_parse_long("99999999999999999999999", LONG_MIN, LONG_MAX, &v, NULL),
                     -1);
    /* a prefix: the caller gets what follows */
    assert_int_equal(txt_parse_long("12,rest", 0, 100, &v, &end), 0);
    assert_int_equal(v, 12);
    assert_string_equal(end, ",rest");
    assert_int_equal(txt_parse_long(" 7 8", 0, 100, &v, &end), 0);
    assert_int_equal(v, 7);
    assert_int_equal(txt_parse_long(end, 0, 100, &v, &end), 0);
    assert_int_equal(v, 8);
    assert_string_equal(end, "");
    assert_int_equal(txt_parse_long(",", 0, 100, &v, &end), -1);
}

/* Random doubles of every magnitude read back bit for bit, with at most 17
 * significant digits and no more than needed where 15 suffice. */
static void test_fmt_double_round_trip(void **state)
{
    uint64_t seed = 12345;
    char buf[64];
    int i;
    (void)state;
    for (i = 0; i < 20000; i++) {
        uint64_t bits;
        double v, back;
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        bits = seed;
        memcpy(&v, &bits, sizeof v);
        if (!isfinite(v))
            continue;
        txt_fmt_double(v, buf, sizeof buf);
        assert_int_equal(num(buf, &back), TXT_NUM_OK);
        if (memcmp(&back, &v, sizeof v) != 0)
            fail_msg("%.17g formatted as %s reads back as %.17g", v, buf, back);
    }
    txt_fmt_double(0.1, buf, sizeof buf);
    assert_string_equal(buf, "0.1");
    txt_fmt_double(1e-8, buf, sizeof buf);
    assert_string_equal(buf, "1e-8");
    txt_fmt_double(2.5e+20, buf, sizeof buf);
    assert_string_equal(buf, "2.5e20");
    txt_fmt_double(1.0 / 3.0, buf, sizeof buf);
    assert_string_equal(buf, "0.3333333333333333");
    txt_fmt_double(-0.0, buf, sizeof buf);
    assert_string_equal(buf, "-0");
}

/* One CSV field, RFC 4180: quoted fields, "" for a quote. */
static const char *read_field(const char *p, char sep, char *out, size_t n)
{
    size_t o = 0;
    if (*p == '"') {
        for (p++; *p; p++) {
            if (*p == '"' && p[1] == '"')
                p++;
            else if (*p == '"')
                break;
            if (o + 1 < n)
                out[o++] = *p;
        }
        assert_int_equal(*p, '"');
        p++;
    } else {
        for (; *p && *p != sep; p++)
            if (o + 1 < n)
                out[o++] = *p;
    }
    out[o] = '\0';
    return p;
}

static void test_csv_field(void **state)
{
    static const char *const names[] = {"hip", "wr,ist", "joint.wr,\"ist", "a\nb",
                                        "semi;colon", "", "\"", "cr\r"};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof names / sizeof names[0]; i++) {
        char *text = NULL, field[64], want[64];
        size_t len = 0;
        const char *p;
        FILE *mem = open_memstream(&text, &len);
        assert_non_null(mem);
        txt_csv_field(mem, ',', names[i], "_angle_ratio");
        fputc(',', mem);
        txt_csv_field(mem, ',', "next", NULL);
        fclose(mem);
        /* plain names are written as they are */
        if (!strpbrk(names[i], ",\"\r\n"))
            assert_int_equal(text[0] == '"', 0);
        p = read_field(text, ',', field, sizeof field);
        snprintf(want, sizeof want, "%s_angle_ratio", names[i]);
        assert_string_equal(field, want);
        assert_int_equal(*p, ',');
        read_field(p + 1, ',', field, sizeof field);
        assert_string_equal(field, "next");
        free(text);
    }
}

static void test_clock_and_degrees(void **state)
{
    double a, b;
    int i;
    (void)state;
    a = txt_clock_s();
    for (i = 0; i < 1000; i++) {
        b = txt_clock_s();
        assert_true(b >= a);
        a = b;
    }
    assert_close(180.0 * TXT_DEG, M_PI, 1e-15);
    assert_close(M_PI * TXT_RAD2DEG, 180.0, 1e-13);
    assert_close(TXT_DEG * TXT_RAD2DEG, 1.0, 1e-16);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_blank_ctrl_words),
        cmocka_unit_test(test_utf8),
        cmocka_unit_test(test_echo),
        cmocka_unit_test(test_parse_number),
        cmocka_unit_test(test_parse_number_locale),
        cmocka_unit_test(test_parse_long),
        cmocka_unit_test(test_fmt_double_round_trip),
        cmocka_unit_test(test_csv_field),
        cmocka_unit_test(test_clock_and_degrees),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

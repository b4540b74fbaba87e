/* test_digest.c — SHA-256: the FIPS 180-2 example messages, and the shipped
 * model's digest against the sha256sum program. Run from tests/. */
#include "testutil.h"

#include "digest.h"
#include "fileio.h"

static void test_fips_vectors(void **state)
{
    char hex[DIGEST_HEX_LEN + 1];
    static const char two_block[] = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    (void)state;
    digest_sha256_hex("abc", 3, hex);
    assert_string_equal(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    digest_sha256_hex("", 0, hex);
    assert_string_equal(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    digest_sha256_hex(two_block, strlen(two_block), hex);
    assert_string_equal(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

/* The same digest as `sha256sum ../presets/astronaut.sd` (skipped when the
 * program is missing). */
static void test_against_sha256sum(void **state)
{
    char hex[DIGEST_HEX_LEN + 1], line[256];
    eva_diag d;
    char *text;
    FILE *p;
    (void)state;
    p = popen("sha256sum ../presets/astronaut.sd 2>/dev/null", "r");
    if (!p || !fgets(line, sizeof line, p) || strlen(line) < DIGEST_HEX_LEN) {
        if (p)
            pclose(p);
        skip();
    }
    pclose(p);
    line[DIGEST_HEX_LEN] = '\0';
    text = eva_read_file("../presets/astronaut.sd", &d);
    assert_non_null(text);
    digest_sha256_hex(text, strlen(text), hex);
    assert_string_equal(hex, line);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fips_vectors),
        cmocka_unit_test(test_against_sha256sum),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}

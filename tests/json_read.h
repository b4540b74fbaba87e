/* json_read.h — a small JSON reader for the tests (RFC 8259: objects,
 * arrays, strings with escapes and \u, numbers by the JSON grammar, true,
 * false, null; no raw control characters in strings). jparse fails the
 * running cmocka test on invalid text, so a test can read what an output
 * writer wrote and assert on its values. Built by the Makefile into the
 * test helper library every test binary links (the tests/ sources other
 * than the test_ files). */
#ifndef EVA_TEST_JSON_READ_H
#define EVA_TEST_JSON_READ_H

typedef enum { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ } jtype;

/* One value and its children (a tree that jfree releases). */
typedef struct jv {
    jtype type;
    double num;          /* J_NUM, J_BOOL (0/1) */
    char *str;           /* J_STR */
    int n;               /* elements of J_ARR / members of J_OBJ */
    char **keys;         /* J_OBJ */
    struct jv **items;   /* J_ARR, J_OBJ */
} jv;

/* The whole text as one value; fails the test (fail_msg) when it is not
 * valid JSON or has anything but blanks after the value. */
jv *jparse(const char *text);

/* Release a tree from jparse (NULL is allowed). */
void jfree(jv *v);

/* Member of an object; fails the test when o is not an object or the key
 * is absent. */
jv *jget(const jv *o, const char *key);

/* Member of an object, or NULL when absent. */
jv *jfind(const jv *o, const char *key);

#endif

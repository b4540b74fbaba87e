/* text.h — small text utilities every reader and writer shares: blank and
 * word tests, the one C-locale number parser, shortest round-trip number
 * formatting, CSV fields, a monotonic clock and the degree conversion.
 *
 * Pure helpers: no knowledge of scenarios, models or the terminal. Numbers
 * are read and written with '.' as the decimal point whatever locale the
 * front end chose (the explorer calls setlocale for wide characters).
 */
#ifndef EVA_TEXT_H
#define EVA_TEXT_H

#include <stddef.h>
#include <stdio.h>

/* Degrees <-> radians: multiply an angle in degrees by TXT_DEG to get
 * radians, one in radians by TXT_RAD2DEG to get degrees. */
#define TXT_PI 3.14159265358979323846
#define TXT_DEG (TXT_PI / 180.0)
#define TXT_RAD2DEG (180.0 / TXT_PI)

/* 1 for a space or a tab (the blanks of every input format). */
int txt_blank(int c);

/* 1 for a control byte (below 0x20, or DEL). */
int txt_ctrl(int c);

/* Bytes of the well-formed UTF-8 sequence at s (RFC 3629: no overlong
 * forms, no surrogates, nothing above U+10FFFF) within avail bytes, 0 when
 * there is none. */
size_t txt_utf8_seq(const char *s, size_t avail);

/* Length of the longest prefix of s[0..len) that is well-formed UTF-8
 * (sequences as txt_utf8_seq); len when all of it is. Names pass through to CSV headers, JSON and
 * gnuplot titles, which must stay readable text. */
size_t txt_utf8_prefix(const char *s, size_t len);

/* Input text fit to quote in a message: at most max bytes of s[0..len)
 * into buf (n bytes, n >= 4), control bytes and bytes that are not UTF-8
 * shown as '?' (they could move the terminal's cursor or break the
 * message's encoding), "..." when cut short. Returns buf. */
const char *txt_echo(const char *s, size_t len, size_t max, char *buf, size_t n);

/* 1 when a and b are the same word ignoring ASCII case ("CCW" = "ccw"). */
int txt_word_eq(const char *a, const char *b);

/* Same for a word given by pointer and length against a NUL-terminated one. */
int txt_word_eqn(const char *a, size_t alen, const char *b);

/* What txt_parse_number found. */
typedef enum {
    TXT_NUM_OK = 0,        /* a finite decimal number filling the text */
    TXT_NUM_JUNK,          /* not a number (or not only one: trailing text, hex) */
    TXT_NUM_NONFINITE,     /* inf or nan */
    TXT_NUM_HUGE           /* beyond the range of a double */
} txt_num;

/* Parse exactly s[0..len) as a finite decimal number (strtod syntax without
 * hexadecimal, inf or nan, no leading blank), in the C locale. On
 * TXT_NUM_OK *out is set. *stop (if not NULL) gets the offset where the
 * number ended (len when it filled the text). Thread-safe. */
txt_num txt_parse_number(const char *s, size_t len, double *out, size_t *stop);

/* A whole decimal number in [lo, hi] (strtol syntax, base 10: leading
 * blanks and a sign allowed). With end NULL it must fill s; otherwise
 * *end gets where it ended (what follows is the caller's). Returns 0 and
 * sets *out, or -1 (no digits, trailing text, out of range) leaving *out
 * unspecified. */
int txt_parse_long(const char *s, long lo, long hi, long *out, const char **end);

/* " (not a number)" and the like for a txt_num, for diagnostics; "" for OK. */
const char *txt_num_why(txt_num r);

/* The shortest of %.15g, %.16g, %.17g that reads back as the same double,
 * with a tidy exponent ("1e-08" -> "1e-8"), in the C locale. */
void txt_fmt_double(double v, char *buf, size_t n);

/* Write text followed by suffix (may be NULL) as one CSV field, quoted
 * (RFC 4180: "..." with "" for a quote) when it holds sep, a double quote,
 * CR or LF. */
void txt_csv_field(FILE *out, char sep, const char *text, const char *suffix);

/* Seconds on a monotonic clock (only differences mean anything). */
double txt_clock_s(void);

#endif

/* scenario_parse.c — reading .eva scenario files (SPEC §3).
 *
 * Rules a user sees (the man page documents them):
 *   - `[section]` headers, `key = value` lines, `#` starts a comment anywhere
 *     (so text values cannot hold `#`); blank lines ignored; a UTF-8 BOM and
 *     CR-LF line ends are accepted. Section names, keys and joint NAMEs are
 *     case-sensitive; the words of enumerated values (ccw, fixed, yes, ...)
 *     are not.
 *   - Each section at most once, each key at most once per section; the
 *     sections of an indexed family ([segment.N]) come as 1, 2, 3 ...
 *   - Required in a file: the keys the table marks so (model.file,
 *     trajectory.radius, trajectory.period, joint.NAME.body, and stiffness
 *     and damping of a compliant joint).
 *   - Numbers are decimal (strtod syntax without hex, inf or nan), finite;
 *     parsed in the C locale whatever the front end's locale (text.h).
 */
#include "scenario_impl.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <stddef.h>
#include <string.h>

#include "fileio.h"
#include "text.h"

/* ------------------------------------------------------------------ */
/* Line scanner                                                        */

static int scan_section(const char *p, size_t len, size_t i, scnp_line *ls)
{
    size_t e;
    char list[300];
    ls->kind = SCNP_SECTION;
    i++;
    while (i < len && txt_blank((unsigned char)p[i]))
        i++;
    ls->name = i;
    while (i < len && p[i] != ']' && p[i] != '#')
        i++;
    if (i == len || p[i] != ']') {
        ls->err_at = i;
        ls->err = "expected ']' to close the section header";
        return -1;
    }
    e = i;
    while (e > ls->name && txt_blank((unsigned char)p[e - 1]))
        e--;
    ls->name_len = e - ls->name;
    if (ls->name_len == 0) {
        scnk_section_list(list, sizeof list, 1);
        snprintf(ls->msg, sizeof ls->msg, "empty section name; expected %s", list);
        ls->err_at = ls->name;
        ls->err = ls->msg;
        return -1;
    }
    i++;
    while (i < len && txt_blank((unsigned char)p[i]))
        i++;
    if (i < len && p[i] != '#') {
        ls->err_at = i;
        ls->err = "unexpected text after ']'; expected a comment or the end of the line";
        return -1;
    }
    ls->comment = i;
    return 0;
}

int scnp_scan_line(const char *p, size_t len, scnp_line *ls)
{
    size_t i = 0, e;
    memset(ls, 0, sizeof *ls);
    ls->comment = len;
    while (i < len && txt_blank((unsigned char)p[i]))
        i++;
    if (i == len || p[i] == '#') {
        ls->kind = SCNP_BLANK;
        ls->comment = i;
        return 0;
    }
    if (p[i] == '[')
        return scan_section(p, len, i, ls);
    ls->kind = SCNP_KEY;
    ls->name = i;
    while (i < len && !txt_blank((unsigned char)p[i]) && p[i] != '=' && p[i] != '#')
        i++;
    ls->name_len = i - ls->name;
    while (i < len && txt_blank((unsigned char)p[i]))
        i++;
    if (i == len || p[i] != '=') {
        ls->err_at = i;
        ls->err = ls->name_len ? "expected '=' after the key (key = value)"
                               : "expected 'key = value' or a [section] header";
        return -1;
    }
    if (ls->name_len == 0) {
        ls->err_at = i;
        ls->err = "expected a key before '=' (key = value)";
        return -1;
    }
    ls->eq = i++;
    while (i < len && txt_blank((unsigned char)p[i]))
        i++;
    ls->val = i;
    while (i < len && p[i] != '#')
        i++;
    ls->comment = i;
    e = i;
    while (e > ls->val && txt_blank((unsigned char)p[e - 1]))
        e--;
    ls->val_len = e - ls->val;
    return 0;
}

int scnp_next_line(const char *text, size_t *pos, const char **line, size_t *len,
                   size_t *raw_len)
{
    const char *p = text + *pos, *nl;
    size_t n;
    if (!*p)
        return 0;
    nl = strchr(p, '\n');
    n = nl ? (size_t)(nl - p) : strlen(p);
    *line = p;
    *raw_len = n;
    *pos += n + (nl ? 1 : 0);
    if (n > 0 && p[n - 1] == '\r')
        n--;
    *len = n;
    return 1;
}

int scnp_key_pos(eva_scenario *s, const scn_key *k, int elem, int **line, int **col)
{
    static const struct {
        size_t key, line, col; /* offsets in eva_joint_cfg */
    } joint_pos[] = {
        {offsetof(eva_joint_cfg, mode), offsetof(eva_joint_cfg, mode_line),
         offsetof(eva_joint_cfg, mode_col)},
        {offsetof(eva_joint_cfg, stiffness), offsetof(eva_joint_cfg, stiffness_line),
         offsetof(eva_joint_cfg, stiffness_col)},
        {offsetof(eva_joint_cfg, damping), offsetof(eva_joint_cfg, damping_line),
         offsetof(eva_joint_cfg, damping_col)},
        {offsetof(eva_joint_cfg, suit_stiffness), offsetof(eva_joint_cfg, suit_stiffness_line),
         offsetof(eva_joint_cfg, suit_stiffness_col)},
        {offsetof(eva_joint_cfg, suit_hysteresis),
         offsetof(eva_joint_cfg, suit_hysteresis_line),
         offsetof(eva_joint_cfg, suit_hysteresis_col)},
    };
    size_t i;
    if (k->sec == SCN_SEC_JOINT && elem >= 0 && elem < s->njoint) {
        char *j = (char *)&s->joint[elem];
        for (i = 0; i < sizeof joint_pos / sizeof joint_pos[0]; i++)
            if (k->off == joint_pos[i].key) {
                *line = (int *)(j + joint_pos[i].line);
                *col = (int *)(j + joint_pos[i].col);
                return 1;
            }
        return 0;
    }
    if (scn_sections[k->sec].kind != SCN_PLAIN)
        return 0;
    if ((k->flags & SCN_F_MODEL) && k->kind == SCN_PATH) {
        *line = &s->model_line;
        *col = &s->model_col;
    } else if (k->off == offsetof(eva_scenario, endpoint)) {
        *line = &s->endpoint_line;
        *col = &s->endpoint_col;
    } else if (k->off == offsetof(eva_scenario, traj.revolutions)) {
        *line = &s->revolutions_line;
        *col = &s->revolutions_col;
    } else if (k->off == offsetof(eva_scenario, step)) {
        *line = &s->step_line;
        *col = &s->step_col;
    } else if (k->off == offsetof(eva_scenario, suit_pressure)) {
        *line = &s->suit_pressure_line;
        *col = &s->suit_pressure_col;
    } else {
        return 0;
    }
    return 1;
}

size_t scnp_skip_bom(const char *text)
{
    return (unsigned char)text[0] == 0xEF && (unsigned char)text[1] == 0xBB &&
                   (unsigned char)text[2] == 0xBF
               ? 3
               : 0;
}

int scnp_section_of(const char *name, size_t len, const char **elem, size_t *elen)
{
    int sec;
    for (sec = 0; sec < SCN_NSEC; sec++) {
        const scn_section *S = &scn_sections[sec];
        size_t sl = strlen(S->name);
        if (S->kind == SCN_PLAIN && sl == len && memcmp(S->name, name, len) == 0)
            return sec;
        if (S->kind != SCN_PLAIN && len >= sl + 1 && memcmp(S->name, name, sl) == 0 &&
            name[sl] == '.') {
            *elem = name + sl + 1;
            *elen = len - sl - 1;
            return sec;
        }
    }
    return -1;
}

/* ------------------------------------------------------------------ */
/* Parsing                                                             */

typedef struct {
    eva_scenario s;                /* result being built */
    const char *fname;             /* name in diagnostics */
    eva_diag *d;                   /* where trouble goes */
    int sec_line[SCN_NSEC];        /* header line of each plain section, 0 if absent */
    int slot0[SCN_NSEC];           /* first slot of each section in seen[] */
    int *seen;                     /* [slot][key]: line a key was given, 0 if not */
    int cur;                       /* current section, -1 before any */
    int elem;                      /* current element of a family, -1 otherwise */
    int lineno;                    /* current line */
} parse_state;

/* Line each key of the current section/element was given at. */
static int *seen_at(parse_state *ps, int sec, int elem, int k)
{
    int slot = ps->slot0[sec] + (elem >= 0 ? elem : 0);
    return &ps->seen[(size_t)slot * (size_t)scn_nkeys + (size_t)k];
}

static int fail(parse_state *ps, size_t col, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int fail(parse_state *ps, size_t col, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return eva_diag_set(ps->d, ps->fname, ps->lineno, (int)col, "%s", msg);
}

/* A [family.NAME] / [family.N] header: start its element. */
static int start_element(parse_state *ps, scn_sec_id sec, const char *p, const scnp_line *ls,
                         const char *en, size_t el)
{
    const scn_section *S = &scn_sections[sec];
    eva_scenario *s = &ps->s;
    char e1[80], nm[EVA_NAME_MAX];
    int i, n = scnk_count(s, sec);
    txt_echo(p + ls->name, ls->name_len, SCNK_ECHO, e1, sizeof e1);
    if (!scnk_valid_elem(sec, en, el)) {
        if (S->kind == SCN_INDEXED)
            return fail(ps, ls->name + 1, "bad %s number in [%s]; expected [%s.N] with N = 1, "
                        "2, 3 ... up to %d", S->name, e1, S->name, S->max);
        return fail(ps, ls->name + 1, "bad %s name in [%s]; expected [%s.NAME] with NAME 1 to "
                    "%d bytes of UTF-8 text without spaces, '#', '=', '[' or ']'", S->name, e1, S->name,
                    EVA_NAME_MAX - 1);
    }
    snprintf(nm, sizeof nm, "%.*s", (int)el, en);
    i = scnk_find_elem(s, sec, en, el);
    if (i >= 0)
        return fail(ps, ls->name + 1, "duplicate section [%s.%s] (first at line %d)", S->name,
                    nm, scnk_elem_line(s, sec, i));
    if (S->kind == SCN_INDEXED && atoi(nm) != n + 1)
        return fail(ps, ls->name + strlen(S->name) + 2, "[%s.%s] out of order: expected "
                    "[%s.%d] next (%ss are numbered 1, 2, 3 ... without gaps)", S->name, nm,
                    S->name, n + 1, S->name);
    if ((i = scnk_add_elem(s, sec, en, el)) < 0)
        return fail(ps, ls->name + 1, "too many %s sections (the limit is %d)", S->name,
                    S->max);
    memcpy((char *)scnk_base(s, sec, i) + S->line_off, &ps->lineno, sizeof ps->lineno);
    ps->elem = i;
    return 0;
}

static int on_section(parse_state *ps, const char *p, const scnp_line *ls)
{
    const char *en = NULL;
    size_t el = 0;
    char e1[80], list[300];
    int sec = scnp_section_of(p + ls->name, ls->name_len, &en, &el);
    if (sec < 0) {
        scnk_section_list(list, sizeof list, 1);
        return fail(ps, ls->name + 1, "unknown section [%s]; expected %s",
                    txt_echo(p + ls->name, ls->name_len, SCNK_ECHO, e1, sizeof e1), list);
    }
    ps->cur = sec;
    ps->elem = -1;
    if (scn_sections[sec].kind != SCN_PLAIN)
        return start_element(ps, (scn_sec_id)sec, p, ls, en, el);
    if (ps->sec_line[sec])
        return fail(ps, ls->name + 1, "duplicate section [%s] (first at line %d)",
                    scn_sections[sec].name, ps->sec_line[sec]);
    ps->sec_line[sec] = ps->lineno;
    return 0;
}

static int on_key(parse_state *ps, const char *p, const scnp_line *ls, char *val)
{
    int *at_line, *at_col;
    eva_scenario *s = &ps->s;
    char e1[80], names[200], err[400], kb[EVA_NAME_MAX + 80], en[EVA_NAME_MAX];
    const scn_key *key;
    size_t epos = 0;
    int k, *seen;
    if (ps->cur < 0)
        return fail(ps, ls->name + 1, "key '%s' comes before any [section] header",
                    txt_echo(p + ls->name, ls->name_len, SCNK_ECHO, e1, sizeof e1));
    scnk_elem_name(s, (scn_sec_id)ps->cur, ps->elem >= 0 ? ps->elem : 0, en, sizeof en);
    k = scnk_find((scn_sec_id)ps->cur, p + ls->name, ls->name_len);
    if (k < 0) {
        scnk_names((scn_sec_id)ps->cur, names, sizeof names);
        txt_echo(p + ls->name, ls->name_len, SCNK_ECHO, e1, sizeof e1);
        if (ps->elem >= 0)
            return fail(ps, ls->name + 1, "unknown key '%s.%s.%s'; expected one of: %s",
                        scn_sections[ps->cur].name, en, e1, names);
        return fail(ps, ls->name + 1, "unknown key '%s.%s'; expected one of: %s",
                    scn_sections[ps->cur].name, e1, names);
    }
    key = &scn_keys[k];
    seen = seen_at(ps, ps->cur, ps->elem, k);
    scnk_full(key, en, kb, sizeof kb);
    if (*seen)
        return fail(ps, ls->name + 1, "duplicate key '%s' (first given at line %d)", kb, *seen);
    *seen = ps->lineno;
    memcpy(val, p + ls->val, ls->val_len);
    val[ls->val_len] = '\0';
    if (scnk_set(scnk_base(s, key->sec, ps->elem >= 0 ? ps->elem : 0), key, val, err,
                 sizeof err, &epos))
        return fail(ps, ls->val + epos + 1, "key '%s': %s", kb, err);
    if (scnp_key_pos(s, key, ps->elem, &at_line, &at_col)) {
        *at_line = ps->lineno;
        *at_col = (int)ls->val + 1;
    }
    return 0;
}

/* Every required key of every section and element is there. */
static int check_required(parse_state *ps)
{
    const eva_scenario *s = &ps->s;
    char kb[EVA_NAME_MAX + 80], en[EVA_NAME_MAX];
    int k, i, last = ps->lineno;
    for (k = 0; k < scn_nkeys; k++) {
        const scn_key *key = &scn_keys[k];
        const scn_section *S = &scn_sections[key->sec];
        if (S->kind != SCN_PLAIN || !scnk_required(s, key) || *seen_at(ps, key->sec, -1, k))
            continue;
        scnk_full(key, "", kb, sizeof kb);
        ps->lineno = ps->sec_line[key->sec] ? ps->sec_line[key->sec] : (last > 0 ? last : 1);
        if (key->missing)
            return fail(ps, 1, "missing required key '%s' in [%s]%s", kb, S->name,
                        key->missing);
        return fail(ps, 1, "missing required key '%s' (%s) in [%s]", kb, key->expect, S->name);
    }
    for (i = 0; i < SCN_NSEC; i++) {
        const scn_section *S = &scn_sections[i];
        int e;
        for (e = 0; S->kind != SCN_PLAIN && e < scnk_count(s, (scn_sec_id)i); e++) {
            const void *base = scnk_cbase(s, (scn_sec_id)i, e);
            for (k = 0; k < scn_nkeys; k++) {
                const scn_key *key = &scn_keys[k];
                if (key->sec != (scn_sec_id)i || !scnk_required(base, key) ||
                    *seen_at(ps, i, e, k))
                    continue;
                scnk_elem_name(s, (scn_sec_id)i, e, en, sizeof en);
                scnk_full(key, en, kb, sizeof kb);
                ps->lineno = scnk_elem_line(s, (scn_sec_id)i, e);
                if (key->missing)
                    return fail(ps, 1, "missing required key '%s' in [%s.%s]%s", kb, S->name,
                                en, key->missing);
                return fail(ps, 1, "missing required key '%s' (%s) in [%s.%s]", kb,
                            key->expect, S->name, en);
            }
        }
    }
    return 0;
}

/* [crew] and model.file exclude each other (SPEC §10): the error is at the
 * [crew] header and names the model.file line too. */
static int check_crew_or_file(parse_state *ps)
{
    int kf = scnk_find(SCN_SEC_MODEL, "file", 4);
    int fline = kf >= 0 ? *seen_at(ps, SCN_SEC_MODEL, -1, kf) : 0;
    if (!scn_has_crew(&ps->s) || !fline)
        return 0;
    ps->lineno = ps->sec_line[SCN_SEC_CREW] ? ps->sec_line[SCN_SEC_CREW] : fline;
    return fail(ps, 1, "[crew] (line %d) and model.file (line %d) exclude each other: the body "
                "comes from stature, mass and sex or from a model file, not both",
                ps->lineno, fline);
}

static int parse_lines(const char *text, parse_state *ps, char *val)
{
    size_t pos = scnp_skip_bom(text), len, raw;
    const char *p;
    while (scnp_next_line(text, &pos, &p, &len, &raw)) {
        scnp_line ls;
        ps->lineno++;
        if (raw > EVA_LINE_MAX)
            return fail(ps, EVA_LINE_MAX + 1, "line is longer than %d characters",
                        EVA_LINE_MAX);
        if (scnp_scan_line(p, len, &ls))
            return fail(ps, ls.err_at + 1, "%s", ls.err);
        if (ls.kind == SCNP_SECTION && on_section(ps, p, &ls))
            return -1;
        if (ls.kind == SCNP_KEY && on_key(ps, p, &ls, val))
            return -1;
    }
    if (check_crew_or_file(ps))
        return -1;
    return check_required(ps);
}

int scn_parse(const char *text, const char *fname, eva_scenario *s, eva_diag *d)
{
    parse_state *ps = calloc(1, sizeof *ps);
    char *val = malloc(EVA_LINE_MAX + 1);
    int rc = -1, sec, slots = 0;
    if (ps) {
        for (sec = 0; sec < SCN_NSEC; sec++) {
            ps->slot0[sec] = slots;
            slots += scn_sections[sec].kind == SCN_PLAIN ? 1 : scn_sections[sec].max;
        }
        ps->seen = calloc((size_t)slots * (size_t)scn_nkeys, sizeof *ps->seen);
    }
    if (!ps || !val || !ps->seen) {
        rc = eva_diag_set(d, fname, 0, 0, "out of memory");
    } else {
        ps->fname = fname;
        ps->d = d;
        ps->cur = ps->elem = -1;
        scn_defaults(&ps->s);
        snprintf(ps->s.path, sizeof ps->s.path, "%s", fname ? fname : "");
        rc = parse_lines(text ? text : "", ps, val);
        if (rc == 0)
            *s = ps->s;
    }
    if (ps)
        free(ps->seen);
    free(ps);
    free(val);
    return rc;
}

int scn_load(const char *path, eva_scenario *s, char **text_out, eva_diag *d)
{
    char *text = eva_read_file(path, d);
    if (text_out)
        *text_out = NULL;
    if (!text)
        return -1;
    if (scn_parse(text, path, s, d)) {
        free(text);
        return -1;
    }
    if (text_out)
        *text_out = text;
    else
        free(text);
    return 0;
}

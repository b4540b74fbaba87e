/* scenario.c — scenario keys by full name (--set, get, the session's edits,
 * the sweep's axes), comparisons for undo, and resolving a scenario against
 * its model. The key table and value codec are in scenario_keys.c, reading
 * files in scenario_parse.c, writing them in scenario_format.c.
 */
#include "scenario_impl.h"

#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "text.h"

/* ------------------------------------------------------------------ */
/* Keys by name                                                        */

/* A family key "FAMILY.NAME.KEY" of section sec (key: the whole key text,
 * nm: after "FAMILY."). */
static int lookup_family(const char *key, const char *nm, scn_sec_id sec, scn_ref *r,
                         eva_diag *d)
{
    const scn_section *S = &scn_sections[sec];
    char e[80], names[200];
    const char *dot = strrchr(nm, '.');
    int k;
    txt_echo(key, strlen(key), SCNK_ECHO, e, sizeof e);
    if (!dot || dot == nm)
        return eva_diag_set(d, NULL, 0, 0, "key '%s': expected %s.%s.KEY, e.g. %s", e, S->name,
                            S->kind == SCN_INDEXED ? "N" : "NAME", S->example);
    if (!scnk_valid_elem(sec, nm, (size_t)(dot - nm))) {
        if (S->kind == SCN_INDEXED)
            return eva_diag_set(d, NULL, 0, 0,
                                "key '%s': bad %s number; expected N = 1, 2, 3 ... up to %d",
                                e, S->name, S->max);
        return eva_diag_set(d, NULL, 0, 0,
                            "key '%s': bad %s NAME; expected 1 to %d characters without "
                            "spaces, '#', '=', '[' or ']'", e, S->name, EVA_NAME_MAX - 1);
    }
    k = scnk_find(sec, dot + 1, strlen(dot + 1));
    if (k < 0) {
        scnk_names(sec, names, sizeof names);
        return eva_diag_set(d, NULL, 0, 0, "unknown key '%s'; a %s takes: %s", e, S->name,
                            names);
    }
    r->key = &scn_keys[k];
    snprintf(r->elem, sizeof r->elem, "%.*s", (int)(dot - nm), nm);
    return 0;
}

int scn_lookup(const char *key, scn_ref *r, eva_diag *d)
{
    char e[80], names[200], secs[400];
    const char *dot;
    size_t klen = strlen(key);
    int sec;
    memset(r, 0, sizeof *r);
    for (sec = 0; sec < SCN_NSEC; sec++) {
        const scn_section *S = &scn_sections[sec];
        size_t sl = strlen(S->name);
        if (S->kind != SCN_PLAIN && klen > sl + 1 && memcmp(key, S->name, sl) == 0 &&
            key[sl] == '.')
            return lookup_family(key, key + sl + 1, (scn_sec_id)sec, r, d);
    }
    txt_echo(key, klen, SCNK_ECHO, e, sizeof e);
    dot = strchr(key, '.');
    for (sec = 0; dot && sec < SCN_NSEC; sec++) {
        const scn_section *S = &scn_sections[sec];
        int k;
        if (S->kind != SCN_PLAIN || strlen(S->name) != (size_t)(dot - key) ||
            memcmp(S->name, key, (size_t)(dot - key)) != 0)
            continue;
        k = scnk_find((scn_sec_id)sec, dot + 1, strlen(dot + 1));
        if (k >= 0) {
            r->key = &scn_keys[k];
            return 0;
        }
        scnk_names((scn_sec_id)sec, names, sizeof names);
        return eva_diag_set(d, NULL, 0, 0, "unknown key '%s'; [%s] takes: %s", e, S->name,
                            names);
    }
    scnk_section_list(secs, sizeof secs, 0);
    return eva_diag_set(d, NULL, 0, 0, "unknown key '%s'; expected %s", e, secs);
}

/* Element of r's family in s: its index, -1 if none. */
static int ref_elem(const eva_scenario *s, const scn_ref *r)
{
    return scnk_find_elem(s, r->key->sec, r->elem, strlen(r->elem));
}

/* Store val (trimmed) for r in s; a family element that does not exist yet
 * is created (a named one by any NAME, an indexed one as the next N). */
static int set_ref(eva_scenario *s, const char *key, const scn_ref *r, const char *val,
                   eva_diag *d)
{
    const scn_key *k = r->key;
    const scn_section *S = &scn_sections[k->sec];
    char err[400], kb[EVA_NAME_MAX + 80];
    size_t epos = 0;
    void *elem, *base;
    int i = -1, rc, *at_line, *at_col;
    scnk_full(k, r->elem, kb, sizeof kb);
    if (S->kind == SCN_PLAIN) {
        if (scnk_set(s, k, val, err, sizeof err, &epos))
            return eva_diag_set(d, NULL, 0, 0, "key '%s': %s", kb, err);
        if (scnp_key_pos(s, k, -1, &at_line, &at_col))
            *at_line = *at_col = 0; /* no longer the file's value */
        return 0;
    }
    elem = malloc(S->elem_size);
    if (!elem)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    i = ref_elem(s, r);
    if (i >= 0) {
        memcpy(elem, scnk_cbase(s, k->sec, i), S->elem_size);
    } else if (scnk_count(s, k->sec) >= S->max) {
        free(elem);
        return eva_diag_set(d, NULL, 0, 0, "key '%s': too many %ss (the limit is %d)", key,
                            S->name, S->max);
    } else if (S->kind == SCN_INDEXED && atoi(r->elem) != scnk_count(s, k->sec) + 1) {
        int next = scnk_count(s, k->sec) + 1;
        free(elem);
        return eva_diag_set(d, NULL, 0, 0, "key '%s': there is no %s.%s; %ss are numbered "
                            "1, 2, 3 ... without gaps, the next is %s.%d", key, S->name,
                            r->elem, S->name, S->name, next);
    } else {
        scnk_elem_defaults(k->sec, elem, r->elem);
    }
    rc = scnk_set(elem, k, val, err, sizeof err, &epos);
    if (rc == 0) {
        if (i < 0)
            i = scnk_add_elem(s, k->sec, r->elem, strlen(r->elem));
        base = scnk_base(s, k->sec, i);
        memcpy(base, elem, S->elem_size);
        if (scnp_key_pos(s, k, i, &at_line, &at_col))
            *at_line = *at_col = 0; /* no longer the file's value */
    }
    free(elem);
    if (rc)
        return eva_diag_set(d, NULL, 0, 0, "key '%s': %s", kb, err);
    return 0;
}

int scn_set(eva_scenario *s, const char *key, const char *value, eva_diag *d)
{
    scn_ref r;
    char e[80];
    char *val;
    size_t vlen;
    int rc;
    if (scn_lookup(key, &r, d))
        return -1;
    if (!value)
        value = "";
    while (txt_blank((unsigned char)*value))
        value++;
    vlen = strlen(value);
    while (vlen > 0 && txt_blank((unsigned char)value[vlen - 1]))
        vlen--;
    if (vlen > EVA_LINE_MAX)
        return eva_diag_set(d, NULL, 0, 0, "key '%s': value is longer than %d characters",
                            txt_echo(key, strlen(key), SCNK_ECHO, e, sizeof e), EVA_LINE_MAX);
    val = malloc(vlen + 1);
    if (!val)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    memcpy(val, value, vlen);
    val[vlen] = '\0';
    rc = set_ref(s, key, &r, val, d);
    free(val);
    return rc;
}

int scn_set_assign(eva_scenario *s, const char *assign, eva_diag *d)
{
    const char *eq = strchr(assign, '=');
    char key[256], e[80];
    size_t a = 0, b;
    if (!eq)
        return eva_diag_set(d, NULL, 0, 0, "expected KEY=VALUE, got '%s'",
                            txt_echo(assign, strlen(assign), SCNK_ECHO, e, sizeof e));
    b = (size_t)(eq - assign);
    while (a < b && txt_blank((unsigned char)assign[a]))
        a++;
    while (b > a && txt_blank((unsigned char)assign[b - 1]))
        b--;
    if (b - a >= sizeof key)
        return eva_diag_set(d, NULL, 0, 0, "unknown key '%s'",
                            txt_echo(assign + a, b - a, SCNK_ECHO, e, sizeof e));
    memcpy(key, assign + a, b - a);
    key[b - a] = '\0';
    if (!key[0])
        return eva_diag_set(d, NULL, 0, 0, "expected KEY=VALUE, got '%s'",
                            txt_echo(assign, strlen(assign), SCNK_ECHO, e, sizeof e));
    return scn_set(s, key, eq + 1, d);
}

/* Where r's value lives in s, NULL when its element does not exist. */
static const void *ref_base(const eva_scenario *s, const scn_ref *r)
{
    int i = 0;
    if (scn_sections[r->key->sec].kind != SCN_PLAIN && (i = ref_elem(s, r)) < 0)
        return NULL;
    return scnk_cbase(s, r->key->sec, i);
}

/* An element of any family, for the defaults of one that does not exist. */
typedef union {
    eva_joint_cfg joint;      /* [joint.NAME] */
    eva_segment_cfg seg;      /* [segment.N] */
} any_elem;

/* ref_base, or with `dflt` for an element s lacks, the defaults it would
 * have if added (in *tmp). */
static const void *ref_base_or(const eva_scenario *s, const scn_ref *r, int dflt, any_elem *tmp)
{
    const void *base = ref_base(s, r);
    const scn_section *S = &scn_sections[r->key->sec];
    if (base || !dflt || S->kind == SCN_PLAIN)
        return base;
    assert(S->elem_size <= sizeof *tmp);
    memset(tmp, 0, sizeof *tmp);
    scnk_elem_defaults(r->key->sec, tmp, r->elem);
    return tmp;
}

static int get_text(const eva_scenario *s, const char *key, char *buf, size_t n, int dflt)
{
    scn_ref r;
    any_elem tmp;
    const void *base;
    if (n == 0 || scn_lookup(key, &r, NULL) || !(base = ref_base_or(s, &r, dflt, &tmp)))
        return -1;
    scnk_get(base, r.key, buf, n);
    return 0;
}

int scn_get(const eva_scenario *s, const char *key, char *buf, size_t n)
{
    return get_text(s, key, buf, n, 0);
}

int scn_get_or_default(const eva_scenario *s, const char *key, char *buf, size_t n)
{
    return get_text(s, key, buf, n, 1);
}

static int get_number(const eva_scenario *s, const char *key, double *v, int dflt)
{
    scn_ref r;
    any_elem tmp;
    const char *base;
    const scn_key *k;
    if (scn_lookup(key, &r, NULL) || !scn_key_numeric(r.key) ||
        !(base = ref_base_or(s, &r, dflt, &tmp)))
        return -1;
    k = r.key;
    if (k->kind == SCN_OPTNUM && !*(const int *)(base + k->has_off)) {
        /* rest without a value is start; other optional numbers have none */
        int ks = scnk_find(k->sec, "start", 5);
        if (strcmp(k->name, "rest") != 0 || ks < 0)
            return -1;
        k = &scn_keys[ks];
    }
    *v = *(const double *)(base + k->off);
    return 0;
}

int scn_get_number(const eva_scenario *s, const char *key, double *v)
{
    return get_number(s, key, v, 0);
}

int scn_get_number_or_default(const eva_scenario *s, const char *key, double *v)
{
    return get_number(s, key, v, 1);
}

/* 1 when a flagged key of sec differs between a and b (elements too). */
static int section_differs(const eva_scenario *a, const eva_scenario *b, scn_sec_id sec,
                           unsigned flags)
{
    char va[EVA_PATH_MAX + 8], vb[EVA_PATH_MAX + 8];
    int k, i, n = scnk_count(a, sec), any = 0;
    for (k = 0; k < scn_nkeys; k++)
        any |= scn_keys[k].sec == sec && (scn_keys[k].flags & flags);
    if (!any)
        return 0;
    if (n != scnk_count(b, sec))
        return 1;
    for (i = 0; i < n; i++) {
        scnk_elem_name(a, sec, i, va, sizeof va);
        scnk_elem_name(b, sec, i, vb, sizeof vb);
        if (strcmp(va, vb) != 0)
            return 1;
        for (k = 0; k < scn_nkeys; k++) {
            if (scn_keys[k].sec != sec || !(scn_keys[k].flags & flags))
                continue;
            scnk_get(scnk_cbase(a, sec, i), &scn_keys[k], va, sizeof va);
            scnk_get(scnk_cbase(b, sec, i), &scn_keys[k], vb, sizeof vb);
            if (strcmp(va, vb) != 0)
                return 1;
        }
    }
    return 0;
}

int scn_differs(const eva_scenario *a, const eva_scenario *b, unsigned flags)
{
    int sec;
    for (sec = 0; sec < SCN_NSEC; sec++)
        if (section_differs(a, b, (scn_sec_id)sec, flags))
            return 1;
    return 0;
}

int scn_count(const eva_scenario *s, scn_sec_id sec)
{
    return scnk_count(s, sec);
}

void scn_elem_name(const eva_scenario *s, scn_sec_id sec, int i, char *buf, size_t n)
{
    scnk_elem_name(s, sec, i, buf, n);
}

int scn_add(eva_scenario *s, scn_sec_id sec, const char *name, eva_diag *d)
{
    const scn_section *S = &scn_sections[sec];
    size_t len = strlen(name);
    int i;
    assert(S->kind != SCN_PLAIN);
    if (!scnk_valid_elem(sec, name, len) || scnk_find_elem(s, sec, name, len) >= 0 ||
        (S->kind == SCN_INDEXED && atoi(name) != scnk_count(s, sec) + 1))
        return eva_diag_set(d, NULL, 0, 0, "cannot add [%s.%s]: %s", S->name, name,
                            S->kind == SCN_INDEXED ? "not the next number" : "bad or taken name");
    i = scnk_add_elem(s, sec, name, len);
    if (i < 0)
        return eva_diag_set(d, NULL, 0, 0, "cannot add [%s.%s]: the limit is %d", S->name, name,
                            S->max);
    return i;
}

int scn_find_joint(const eva_scenario *s, const char *name)
{
    return scnk_find_elem(s, SCN_SEC_JOINT, name, strlen(name));
}

/* ------------------------------------------------------------------ */
/* Resolve against a model                                             */

static void pin_list(const eva_model *m, char *buf, size_t n)
{
    size_t used = 0;
    int r;
    buf[0] = '\0';
    for (r = 0; r < m->nq; r++) {
        int w = snprintf(buf + used, n - used, "%s%s", r ? ", " : "",
                         m->body[m->q_body[r]].name);
        if (w < 0 || (size_t)w >= n - used)
            return;
        used += (size_t)w;
    }
}

/* Every value of section sec within what a file could hold (the struct may
 * have been edited directly): the file form must read back. */
static int check_section(const eva_scenario *s, scn_sec_id sec, eva_diag *d)
{
    const scn_section *S = &scn_sections[sec];
    char v[EVA_PATH_MAX + 8], err[400], kb[EVA_NAME_MAX + 80], nm[EVA_NAME_MAX];
    size_t epos, size = S->kind == SCN_PLAIN ? sizeof *s : S->elem_size;
    void *t = malloc(size);
    int i, k, n = scnk_count(s, sec), rc = 0;
    if (!t)
        return eva_diag_set(d, s->path, 0, 0, "out of memory");
    for (i = 0; i < n && rc == 0; i++) {
        const void *base = scnk_cbase(s, sec, i);
        int line = scnk_elem_line(s, sec, i);
        scnk_elem_name(s, sec, i, nm, sizeof nm);
        if (S->kind == SCN_NAMED && scnk_find_elem(s, sec, nm, strlen(nm)) != i) {
            rc = eva_diag_set(d, s->path, line, line ? 1 : 0, "two %ss are named '%s'",
                              S->name, nm);
            break;
        }
        memcpy(t, base, size);
        for (k = 0; k < scn_nkeys && rc == 0; k++) {
            const scn_key *key = &scn_keys[k];
            if (key->sec != sec)
                continue;
            /* an unused key at its default (model.file of a [crew] scenario) */
            if (!scnk_required(base, key) && !scnk_differs_default(base, key, nm))
                continue;
            scnk_get(base, key, v, sizeof v);
            if (S->kind != SCN_PLAIN && key->kind == SCN_NAME && !v[0])
                continue; /* an empty name in an element means the element's NAME */
            if (key->needed && !key->needed(base) && !scnk_differs_default(base, key, nm))
                continue; /* not used here and as it was: e.g. a line's arc radius */
            if (scnk_set(t, key, v, err, sizeof err, &epos)) {
                scnk_full(key, nm, kb, sizeof kb);
                rc = eva_diag_set(d, s->path, line, line ? 1 : 0, "key '%s': %s", kb, err);
            }
        }
    }
    free(t);
    return rc;
}

/* Largest spring a compliant joint can have for a meaningful torque. CVODE
 * keeps each step's angle error near atol + rtol*|q| (q the joint angle in
 * rad, near its rest or start), so a spring's torque is only known to
 * k * (atol + rtol*|q|) and a damper's to c * atol (a held joint's rate is
 * near 0). SCN_SPRING_TORQUE_ERR bounds that error; measured on
 * sts63-compliant (hip, rtol 1e-8, atol 1e-10: bound 1.06e8 N*m/rad) the
 * torques stay within 0.003 N*m of mode = fixed at 1e8 and CVODE fails from
 * 1e9, while damping 1e12 is 1.6 N*m off. */
#define SCN_SPRING_TORQUE_ERR 1.0 /* N*m per side */

void scn_spring_bounds(const eva_task *t, const eva_task_joint *j, double *kmax, double *cmax)
{
    double q = fabs(j->rest) > fabs(j->start) ? fabs(j->rest) : fabs(j->start);
    *kmax = SCN_SPRING_TORQUE_ERR / (t->atol + t->rtol * q);
    *cmax = SCN_SPRING_TORQUE_ERR / t->atol;
}

/* One part of a compliant joint's spring (or damper) as the solver sees it,
 * per side: the joint's key or the suit's, with where it was given. */
typedef struct {
    double v;          /* N*m/rad (N*m*s/rad for the damper), per side */
    char key[EVA_NAME_MAX + 40]; /* full key that gave it */
    eva_src_pos at;    /* where, line 0 when not from the file */
} spring_part;

/* The suit's part: the joint's suit key when it has one, else the emu
 * value, blamed on suit.pressure (which scales it). */
static void suit_part(const eva_task *t, const eva_task_joint *j, int damper, double v,
                      spring_part *p)
{
    int own = damper ? j->own_suit_hysteresis : j->own_suit_stiffness;
    p->v = v;
    if (own) {
        snprintf(p->key, sizeof p->key, "joint.%s.%s", j->name,
                 damper ? "suit_hysteresis" : "suit_stiffness");
        p->at = damper ? j->suit_hysteresis_at : j->suit_stiffness_at;
    } else {
        snprintf(p->key, sizeof p->key, "suit.pressure");
        p->at = t->suit_pressure_at;
    }
}

/* The message for a spring (damper) of joint j over its bound max: at the
 * larger part's key (its line and column, or no line when --set or an edit
 * gave it: the loader then names the --set). The damper's suit part is the
 * hysteresis's slope at rest, suit_hysteresis / SUIT_OMEGA0. */
static int spring_error(const eva_task *t, const eva_task_joint *j, int damper,
                        const spring_part *own, const spring_part *suit, double max,
                        eva_diag *d)
{
    const spring_part *at = suit->v > own->v ? suit : own;
    const char *unit = damper ? "N*m*s/rad" : "N*m/rad";
    char what[240], pre[64] = "";
    if (at == suit && !strcmp(at->key, "suit.pressure"))
        snprintf(pre, sizeof pre, "at %g kPa ", t->suit_pressure);
    if (suit->v > 0.0 && damper)
        snprintf(what, sizeof what,
                 "the damper of joint '%s', %.3g + suit %.3g N*m / %g rad/s = %.3g %s, is",
                 j->name, own->v, suit->v * SUIT_OMEGA0, SUIT_OMEGA0, own->v + suit->v, unit);
    else if (suit->v > 0.0)
        snprintf(what, sizeof what, "the spring of joint '%s', %.3g + %ssuit %.3g = %.3g %s, is",
                 j->name, own->v, pre[0] ? "emu " : "", suit->v, own->v + suit->v, unit);
    else
        snprintf(what, sizeof what, "%.3g %s is", own->v, unit);
    return eva_diag_set(d, t->file, at->at.line, at->at.col,
                        "key '%s': %s%s too %s for the solver; the largest meaningful %s is "
                        "%.3g (torque to %g N*m: %g N*m / %s); use mode = fixed for a rigid "
                        "joint",
                        at->key, pre, what, damper ? "high" : "stiff",
                        suit->v > 0.0 ? "sum" : "value", max, SCN_SPRING_TORQUE_ERR,
                        SCN_SPRING_TORQUE_ERR,
                        damper ? "solver.atol" : "(solver.atol + solver.rtol*|angle|)");
}

/* Joint j's spring and damper, the suit's included (it adds to the
 * joint's in the equations the solver integrates), within
 * scn_spring_bounds. The sums are compared per side, as the keys give
 * them: j's values times `side` (the task's torque_scale for values on the
 * model, a power of two: exact unless the lumped value overflowed; 1 for a
 * joint compiled per side). */
static int check_spring(const eva_task *t, const eva_task_joint *j, double side, eva_diag *d)
{
    spring_part own, suit;
    double kmax, cmax;
    if (j->mode != EVA_MODE_COMPLIANT)
        return 0;
    scn_spring_bounds(t, j, &kmax, &cmax);
    own.v = j->stiffness * side;
    snprintf(own.key, sizeof own.key, "joint.%s.stiffness", j->name);
    own.at = j->stiffness_at;
    suit_part(t, j, 0, j->suit.stiffness * side, &suit);
    if (!(own.v + suit.v <= kmax))
        return spring_error(t, j, 0, &own, &suit, kmax, d);
    own.v = j->damping * side;
    snprintf(own.key, sizeof own.key, "joint.%s.damping", j->name);
    own.at = j->damping_at;
    suit_part(t, j, 1, j->suit.hysteresis * side / SUIT_OMEGA0, &suit);
    if (!(own.v + suit.v <= cmax))
        return spring_error(t, j, 1, &own, &suit, cmax, d);
    return 0;
}

int scn_check_springs(const eva_task *t, eva_diag *d)
{
    int i, r;
    for (i = 0; (r = scnc_coord_of(t, i)) >= 0; i++) /* file order: the first in the file */
        if (check_spring(t, &t->joint[r], t->torque_scale, d) != 0)
            return -1;
    return 0;
}

/* scn_check_springs before the joints are matched to the model (scn_resolve
 * checks that after the values): each joint compiled by itself, per side
 * (the values exactly as the keys give them, however large). */
static int check_scenario_springs(const eva_scenario *s, eva_diag *d)
{
    eva_task *t = malloc(sizeof *t); /* too large for the stack */
    eva_task_joint tj;
    int i, rc = 0;
    if (!t)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    memset(t, 0, sizeof *t);
    scnc_settings(s, t);
    for (i = 0; i < s->njoint && rc == 0; i++) {
        scnc_joint(&tj, s, i, 1.0);
        rc = check_spring(t, &tj, 1.0, d);
    }
    free(t);
    return rc;
}

static int check_values(const eva_scenario *s, eva_diag *d)
{
    int sec;
    for (sec = 0; sec < SCN_NSEC; sec++)
        if (check_section(s, (scn_sec_id)sec, d))
            return -1;
    if (check_scenario_springs(s, d))
        return -1;
    return scn_path_check(s, d); /* what needs a whole segment (scenario_path.c) */
}

int scn_resolve(const eva_scenario *s, const eva_model *m, eva_diag *d)
{
    int of_q[EVA_MAX_BODIES];   /* joint index of each coordinate, -1 none */
    int i, r;
    char pins[600];
    assert(s->njoint >= 0 && s->njoint <= EVA_MAX_BODIES);
    assert(m->nq >= 0 && m->nq <= EVA_MAX_BODIES);
    if (check_values(s, d))
        return -1;
    pin_list(m, pins, sizeof pins);
    if (eva_model_find_body(m, s->endpoint) < 0) {
        char bodies[600];
        size_t used = 0;
        int k;
        bodies[0] = '\0';
        for (k = 0; k < m->nbody; k++) {
            int w = snprintf(bodies + used, sizeof bodies - used, "%s%s", k ? ", " : "",
                             m->body[k].name);
            if (w < 0 || (size_t)w >= sizeof bodies - used)
                break;
            used += (size_t)w;
        }
        return eva_diag_set(d, s->path, s->endpoint_line, s->endpoint_col,
                            "key 'model.endpoint': no body '%s' in the model; bodies are: %s",
                            s->endpoint, bodies);
    }
    for (r = 0; r < EVA_MAX_BODIES; r++)
        of_q[r] = -1;
    for (i = 0; i < s->njoint; i++) {
        const eva_joint_cfg *j = &s->joint[i];
        const char *body = j->body[0] ? j->body : j->name;
        int col = j->line ? 1 : 0, k = eva_model_find_body(m, body);
        if (k < 0)
            return eva_diag_set(d, s->path, j->line, col,
                                "joint '%s': no body '%s' in the model; the bodies with a "
                                "pin joint are: %s", j->name, body, pins);
        if (m->body[k].q < 0)
            return eva_diag_set(d, s->path, j->line, col,
                                "joint '%s': body '%s' is welded to its inboard body, so it has "
                                "no pin joint; the bodies with a pin joint are: %s",
                                j->name, body, pins);
        r = m->body[k].q;
        if (of_q[r] >= 0)
            return eva_diag_set(d, s->path, j->line, col,
                                "joint '%s': body '%s' already has joint '%s' (line %d); each "
                                "pin takes one joint section", j->name, body,
                                s->joint[of_q[r]].name, s->joint[of_q[r]].line);
        of_q[r] = i;
    }
    return 0;
}

static void warn(FILE *out, const eva_scenario *s, const eva_joint_cfg *j, const char *what)
{
    fprintf(out, "evadyn: warning: ");
    if (s->path[0])
        fprintf(out, "%s:%d: ", s->path, j->line);
    fprintf(out, "joint.%s: %s\n", j->name, what);
}

int scn_warnings(const eva_scenario *s, FILE *out)
{
    int i, n = 0;
    for (i = 0; i < s->njoint; i++) {
        const eva_joint_cfg *j = &s->joint[i];
        if (j->mode != EVA_MODE_COMPLIANT && (j->stiffness != 0.0 || j->damping != 0.0)) {
            warn(out, s, j, j->mode == EVA_MODE_DRIVEN
                                ? "stiffness and damping are ignored: the joint is driven "
                                  "(they act on compliant joints; the suit's own stiffness "
                                  "is suit_stiffness)"
                                : "stiffness and damping are ignored: the joint is fixed "
                                  "(they act on compliant joints; the suit's own stiffness "
                                  "is suit_stiffness)");
            n++;
        }
        if (s->suit_model == EVA_SUIT_NONE &&
            (j->has_suit_stiffness || j->has_suit_neutral || j->has_suit_hysteresis)) {
            warn(out, s, j, "suit_stiffness, suit_neutral and suit_hysteresis are ignored: "
                            "suit.model = none (set it to custom or emu)");
            n++;
        }
    }
    return n;
}

void scn_model_path(const eva_scenario *s, char *buf, size_t n)
{
    char dir[EVA_PATH_MAX];
    if (s->model_file[0] == '/' || !s->path[0]) {
        snprintf(buf, n, "%s", s->model_file);
        return;
    }
    eva_dirname(s->path, dir, sizeof dir);
    if (strcmp(dir, ".") == 0)
        snprintf(buf, n, "%s", s->model_file);
    else if (strcmp(dir, "/") == 0)
        snprintf(buf, n, "/%s", s->model_file);
    else
        snprintf(buf, n, "%s/%s", dir, s->model_file);
}

/* scenario_impl.h — what the scenario_*.c files share and nothing else
 * includes: element access for families and the value codec of the key
 * table. Names say where they live: scnk_ in scenario_keys.c, scnp_ in
 * scenario_parse.c, scnc_ in scenario_compile.c. */
#ifndef EVA_SCENARIO_IMPL_H
#define EVA_SCENARIO_IMPL_H

#include <stddef.h>
#include "scenario.h"
#include "suit.h"

/* The suit on joint j, per side as the keys give them: [suit] model = none
 * gives none; emu the table at [suit] pressure with each joint's suit_* keys
 * overriding; custom the keys alone (0 when unset). Returns 0 no suit, 1
 * the suit from the keys alone, 2 emu values in it (uncalibrated). */
int scnc_suit(const eva_scenario *s, const eva_joint_cfg *j, suit_joint *out);

/* Scenario joint `index` compiled by itself (side: 2 when bilateral), as
 * scn_compile puts it at its coordinate. */
void scnc_joint(eva_task_joint *tj, const eva_scenario *s, int index, double side);

/* The per-run part of the task that needs no model: step, tolerances,
 * suit, checks, bilateral and torque_scale, the file and key positions. */
void scnc_settings(const eva_scenario *s, eva_task *t);

/* Coordinate of t that scenario joint `index` compiled to, -1 none (so
 * t->joint[] can be walked in file order). */
int scnc_coord_of(const eva_task *t, int index);

/* Number of elements of family section sec in s (1 for a plain section). */
int scnk_count(const eva_scenario *s, scn_sec_id sec);

/* Base a key of sec is stored against: s itself for a plain section,
 * element i of the family otherwise. */
void *scnk_base(eva_scenario *s, scn_sec_id sec, int i);
const void *scnk_cbase(const eva_scenario *s, scn_sec_id sec, int i);

/* NAME or N of element i of a family ("" for a plain section). */
void scnk_elem_name(const eva_scenario *s, scn_sec_id sec, int i, char *buf, size_t n);

/* Element whose NAME / N is name[0..len), -1 if none. */
int scnk_find_elem(const eva_scenario *s, scn_sec_id sec, const char *name, size_t len);


/* Header line of element i (0 when not from a file). */
int scnk_elem_line(const eva_scenario *s, scn_sec_id sec, int i);

/* Element defaults: zeros, every key's default, then the section's init. */
void scnk_elem_defaults(scn_sec_id sec, void *elem, const char *name);

/* The file form of key k stored against base. */
void scnk_get(const void *base, const scn_key *k, char *buf, size_t n);

/* Validate v (trimmed) for k and store it against base; nothing is stored
 * on error. err gets "expected ..., got ..."; *errpos the offset in v. */
int scnk_set(void *base, const scn_key *k, const char *v, char *err, size_t errn,
             size_t *errpos);

/* 1 when k is required of the element (or plain section) at base. */
int scnk_required(const void *base, const scn_key *k);

/* 1 when k at base differs from its default (elem: NAME or N). */
int scnk_differs_default(const void *base, const scn_key *k, const char *elem);

/* Index of key name[0..len) in section sec, -1 if none. */
int scnk_find(scn_sec_id sec, const char *name, size_t len);

/* "a, b, c" of the keys of a section, for "unknown key" messages. */
void scnk_names(scn_sec_id sec, char *buf, size_t n);

/* "[scenario], [model], ... or [joint.NAME]" of every section. */
void scnk_section_list(char *buf, size_t n, int brackets);

/* Full key into buf, "joint.hip.stiffness" (elem "" for plain sections). */
void scnk_full(const scn_key *k, const char *elem, char *buf, size_t n);

/* Up to SCNK_ECHO bytes of input quoted in a message (txt_echo). */
#define SCNK_ECHO 60

/* A joint NAME or body name: 1 to EVA_NAME_MAX-1 bytes, none of them
 * blank, control, '#', '=', '[' or ']'. */
int scnk_valid_name(const char *s, size_t len);

/* An element name of family sec: a valid NAME, or N = 1..max without a
 * leading zero. */
int scnk_valid_elem(scn_sec_id sec, const char *s, size_t len);

/* Add element `name` at the end of family sec (defaults). Returns its
 * index, or -1 when the family is full. */
int scnk_add_elem(eva_scenario *s, scn_sec_id sec, const char *name, size_t len);

/* ---- the line scanner (scenario_parse.c), shared with the keeping format */

enum { SCNP_BLANK, SCNP_SECTION, SCNP_KEY };

typedef struct {
    int kind;           /* SCNP_BLANK, SCNP_SECTION or SCNP_KEY */
    size_t name;        /* offset of the section name (inside []) or key */
    size_t name_len;    /* its length */
    size_t eq;          /* offset of '=' (key lines) */
    size_t val;         /* offset of the trimmed value (key lines) */
    size_t val_len;     /* its length */
    size_t comment;     /* offset of '#', or the line length when none */
    size_t err_at;      /* offset of the trouble when scanning fails */
    const char *err;    /* what was expected, NULL when the line is fine */
    char msg[400];      /* room for a composed err */
} scnp_line;

/* Scan one line p[0..len). Returns 0, or -1 with ls->err and ls->err_at. */
int scnp_scan_line(const char *p, size_t len, scnp_line *ls);

/* Next line of text at *pos: sets *line and *len (without "\n" or "\r\n");
 * *raw_len includes everything up to the newline. Returns 0 at the end. */
int scnp_next_line(const char *text, size_t *pos, const char **line, size_t *len,
                   size_t *raw_len);

/* Bytes of a UTF-8 byte order mark at the start of text (0 or 3). */
size_t scnp_skip_bom(const char *text);

/* The keys whose place in the file is kept for later messages (model.file,
 * model.endpoint, trajectory.revolutions, output.step, suit.pressure and a
 * joint's mode, stiffness, damping, suit_stiffness and suit_hysteresis: the
 * model is read, the endpoint resolved, the run's length, the springs and
 * the compliant joints' inertia checked after parsing): 1 with pointers to the line and column fields
 * (of joint elem for joint keys), 0 otherwise. */
int scnp_key_pos(eva_scenario *s, const scn_key *k, int elem, int **line, int **col);

/* Section header text -> section; for families *elem and *elen get the NAME
 * or N after the dot. Returns -1 for an unknown section. */
int scnp_section_of(const char *name, size_t len, const char **elem, size_t *elen);

#endif

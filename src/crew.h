/* crew.h — the body from anthropometry and the payload it holds (SPEC §10).
 *
 * crew_build() makes the planar astronaut from stature, mass and sex with
 * the construction that made presets/astronaut.sd
 * (reference/astronaut-derivation.md): de Leva (1996) joint-centre segment
 * parameters scaled to the stature (lengths), the mass (masses) and both
 * (inertias); limbs lump left and right (x2); the trunk carries head and
 * neck; feet are not modelled; a payload body is welded to the hand. As in
 * the derivation, every mass, inertia and offset is rounded to 6
 * significant digits, so that the model equals the .sd file that holds it
 * (sdwrite.h) and 1.78 m, 80 kg, male gives astronaut.sd exactly.
 *
 * Pure: knows the model, nothing of scenarios or the terminal.
 */
#ifndef EVA_CREW_H
#define EVA_CREW_H

#include <stddef.h>
#include "diag.h"
#include "model.h"

/* NASA crew range, 1st-percentile female to 99th-percentile male (NASA
 * Human Integration Design Handbook Rev 1, Appendix B; NASA OCHMO-HB-004
 * Rev A 2023, Table 1). Outside it: a warning. */
#define CREW_STATURE_NASA_MIN 1.486 /* m */
#define CREW_STATURE_NASA_MAX 1.946 /* m */

/* Values no human has: errors (exclusive bounds). */
#define CREW_STATURE_MIN 0.5   /* m */
#define CREW_STATURE_MAX 2.5   /* m */
#define CREW_MASS_MIN 20.0     /* kg */
#define CREW_MASS_MAX 250.0    /* kg */

/* Segments of the built model, in chain order (ankle first). */
enum {
    CREW_SHANK, CREW_THIGH, CREW_TRUNK, CREW_UPPERARM, CREW_FOREARM, CREW_HAND, CREW_NSEG
};

typedef struct {
    const char *name;   /* body name in the model ("shank", ...) */
    const char *joint;  /* its inboard joint ("ankle", ...) */
    double length;      /* m, inboard joint centre to outboard joint centre
                         * (hand: wrist to MET3) */
    double mass;        /* kg, both sides for limbs; trunk with head and neck */
    double izz;         /* kg*m^2 about its c.m. (same lumping) */
    double com;         /* m, c.m. from the inboard joint along the segment */
} crew_segment;

/* The payload welded to the endpoint (SPEC §10 [payload]). */
typedef struct {
    double mass;        /* kg, >= 0 */
    double izz;         /* kg*m^2 about its c.m., >= 0 */
    double grip[2];     /* m: payload c.m. beyond the endpoint c.m., distal along
                         * the endpoint body (-y of its frame), then sideways (+x) */
    double size[2];     /* m, width and height for figures only; 0 0 = not given */
} crew_payload;

/* The crew astronaut.sd was built for: 1.78 m, 80 kg, male, known = 1. */
void crew_default(eva_crew *c);

/* The study's payload as astronaut.sd holds it: 1201 kg, 290 kg*m^2, grip
 * 0.65 m distal (an evadyn assumption, see the derivation), no size. */
void crew_default_payload(crew_payload *p);

/* Range check. Returns -1 with diag (no file) for values no human has,
 * 1 with a warning sentence in warn for a stature outside NASA's crew
 * range, 0 when fine (warn = ""). */
int crew_check(const eva_crew *c, char *warn, size_t n, eva_diag *d);

/* The segment table for c (values before rounding to 6 digits). c must
 * pass crew_check (asserted). */
void crew_segments(const eva_crew *c, crew_segment seg[CREW_NSEG]);

/* Build the model: shank (pin to ground at the ankle) ... hand, and a
 * body "payload" welded to the hand with p's mass properties; finish it.
 * m->crew = *c. Returns 0, or -1 with diag when c fails crew_check. */
int crew_build(const eva_crew *c, const crew_payload *p, eva_model *m, eva_diag *d);

/* Give the body welded to body `endpoint` (the first in file order) p's
 * mass, izz and grip (the weld point at the endpoint's c.m.); add one
 * named "payload" when there is none; p's size (when given) becomes
 * m->payload_size. Re-finishes the model. Returns 0, or
 * -1 with diag (bad values, no room for a body). */
int crew_apply_payload(eva_model *m, int endpoint, const crew_payload *p, eva_diag *d);

/* Index of the body welded to `endpoint` (first in file order), -1 if none. */
int crew_payload_body(const eva_model *m, int endpoint);

/* The payload as the model holds it (mass, izz, grip from the weld, size
 * from m->payload_size): its body index, or -1 (p zeroed) when no body is
 * welded to `endpoint`. */
int crew_payload_of(const eva_model *m, int endpoint, crew_payload *p);

/* Where figures draw the head (figures only): a circle fixed to the body
 * named "trunk", centred 0.17 m x stature/1.78 m beyond the trunk's first
 * pin child (the shoulder) along the hip-to-shoulder axis (the derivation's
 * head c.m.), radius 0.1 m x stature/1.78 m (stature 1.78 m when the model
 * does not know its crew). Returns the trunk's index with the centre in its
 * frame relative to its c.m. (reference orientation), or -1 when the model
 * has no such trunk. */
int crew_head(const eva_model *m, double centre[2], double *radius);

/* "male" / "female"; and back (case-insensitive), 0 or -1. */
const char *crew_sex_name(eva_sex s);
int crew_sex_parse(const char *word, eva_sex *out);

#endif

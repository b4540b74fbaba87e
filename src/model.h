/* model.h — the planar multibody model (the const "mjModel" of evadyn).
 *
 * Read once from an SD/FAST system description file (sdfile.h), then passed
 * const everywhere. Bodies are stored in file order, so a body's inboard
 * body always comes before it. Every pin contributes one generalized
 * coordinate (an angle about +z, counter-clockwise positive, zero in the
 * reference configuration), numbered in file order.
 */
#ifndef EVA_MODEL_H
#define EVA_MODEL_H

#include <stdint.h>
#include <stdio.h>
#include "diag.h"
#include "evadyn.h"

typedef enum {
    EVA_JOINT_PIN = 0,   /* one rotational degree of freedom about +z */
    EVA_JOINT_WELD = 1   /* rigidly attached to the inboard body */
} eva_joint_type;

typedef struct {
    char name[EVA_NAME_MAX]; /* body name from "body =" */
    int parent;              /* inboard body index, -1 for $ground */
    eva_joint_type joint;    /* joint to the inboard body */
    double mass;             /* kg */
    double izz;              /* kg*m^2, about the c.m., z axis */
    double btj[2];           /* m, this body's c.m. -> joint point (reference config) */
    double itj[2];           /* m, inboard c.m. (ground origin) -> joint point */
    int q;                   /* coordinate of this body's pin, -1 for a weld */
    int line;                /* line of "body =" in the source file, 0 if built in code */
    /* derived by eva_model_finish(): */
    uint64_t qmask;          /* bit r set when coordinate r moves this body */
    uint64_t submask;        /* bit k set when body k is this body or outboard of it */
} eva_body;

typedef enum {
    EVA_SEX_MALE = 0,    /* de Leva (1996) male table */
    EVA_SEX_FEMALE = 1   /* de Leva (1996) female table */
} eva_sex;

/* The crew member a model was built for (SPEC §10; crew.h builds it). */
typedef struct {
    int known;               /* 1: built from [crew] (the values below); 0: read
                              * from a .sd file, which does not say (crew_default()
                              * gives the crew the shipped astronaut.sd was built for) */
    double stature;          /* m */
    double mass;             /* kg, the body without payload or suit */
    eva_sex sex;             /* segment table used */
} eva_crew;

typedef struct {
    char path[EVA_PATH_MAX]; /* file it was read from, "" if built in code */
    eva_crew crew;           /* who the bodies are (known = 0 for a .sd file) */
    char source_sha256[65];  /* hex SHA-256 of the source: the .sd file's bytes, or the
                              * .sd text a [crew] model writes (sdwrite.h); "" unknown */
    double payload_size[2];  /* m, width and height of the payload for figures
                              * ([payload] size); 0 0 when not given */
    double gravity[2];       /* m/s^2, x and y; zero by default */
    int nbody;               /* bodies, <= EVA_MAX_BODIES */
    eva_body body[EVA_MAX_BODIES];
    /* derived by eva_model_finish(): */
    int nq;                  /* generalized coordinates (pins) */
    int q_body[EVA_MAX_BODIES]; /* body index of each coordinate */
    double total_mass;       /* kg */
    int chain;               /* 1: a chain, every body k > 0 on body k - 1 and body 0
                              * on ground (the shipped astronaut); kinematics and
                              * dynamics then take their chain paths */
} eva_model;

/* Empty model: no bodies, zero gravity. */
void eva_model_init(eva_model *m);

/* Append a body; returns its index or -1 (diag set) when full or the
 * parent is not an earlier body. Used by the .sd reader and by tests. */
int eva_model_add_body(eva_model *m, const char *name, int parent,
                       eva_joint_type joint, double mass, double izz,
                       const double btj[2], const double itj[2], eva_diag *d);

/* Number the coordinates and fill the derived fields. Returns 0, or -1 with
 * diag set (no pin at all, non-positive mass of a pin-carrying tree, ...). */
int eva_model_finish(eva_model *m, eva_diag *d);

/* Body index by name (case-sensitive), -1 if absent. */
int eva_model_find_body(const eva_model *m, const char *name);

/* Reference-configuration c.m. of body k (all q = 0), m. */
void eva_model_ref_com(const eva_model *m, int k, double out[2]);

/* Whole-system c.m. in the reference configuration, m. */
void eva_model_ref_system_com(const eva_model *m, double out[2]);

/* Human-readable listing for `evadyn model`: bodies (inboard, joint, mass,
 * Izz, c.m.), the joint list, total mass and c.m. */
void eva_model_print(const eva_model *m, FILE *out);

#endif

/* path_cfg.h — the hand's path as the user wrote it: [trajectory] and the
 * [segment.N] sections in file units (m, s, degrees). The scenario holds it
 * (scenario.h) and the inputs record echoes it (inputs.h); a run reads the
 * path compiled to SI instead (task.h, path.h). Plain data, no functions.
 */
#ifndef EVA_PATH_CFG_H
#define EVA_PATH_CFG_H

typedef enum {
    EVA_SHAPE_CIRCLE = 0,   /* the circle of SPEC §3 */
    EVA_SHAPE_PATH = 1      /* the [segment.N] sections (SPEC §9) */
} eva_shape;

#define EVA_MAX_SEGMENTS 32  /* [segment.N] sections (= PATH_MAX_SEGMENTS) */

/* One [segment.N] section, as written (angles in degrees). */
typedef struct {
    int kind;                 /* path_kind: line | rotate | hold | arc */
    int profile;              /* path_profile: minjerk | constant | smooth */
    double to[2];             /* m, displacement of the endpoint c.m. (x anterior, y superior) */
    int has_to;               /* 0: `to =` empty, no displacement */
    double turn;              /* deg, change of the endpoint's orientation (line, rotate, arc) */
    double radius;            /* m, arc radius */
    double center_angle;      /* deg, direction segment start -> arc centre */
    double sweep;             /* deg along the arc, positive ccw */
    double duration;          /* s */
    double ramp;              /* s, each ramp of a smooth profile */
    int line;                 /* line of the section header, 0 if none */
} eva_segment_cfg;

typedef enum {
    EVA_DIR_CCW = 0,        /* counter-clockwise seen from +z */
    EVA_DIR_CW = 1
} eva_direction;

/* [trajectory], as written (the centre angle in degrees). */
typedef struct {
    eva_shape shape;          /* path shape */
    double radius;            /* m */
    double period;            /* s per revolution */
    double revolutions;       /* revolutions (> 0) */
    eva_direction direction;  /* ccw | cw, seen from +z */
    double center_angle;      /* deg, direction start -> centre, 0 = +x (anterior) */
    double ramp;              /* s to reach full path speed, 0 = start at full speed */
} eva_trajectory_cfg;

#endif

/* inputs.h — what a run came from, written into every output (SPEC §10):
 * the scenario file, the model source and its SHA-256, the crew member,
 * the payload, the path, the evadyn version. Two runs with different
 * payloads or crews never look the same.
 *
 * Everything is read from the inputs record (the scenario's values as
 * written, eva_inputs) and the model: the crew from model->crew, the
 * payload from the body welded to the endpoint (its figure size from the
 * scenario's [payload] when given).
 */
#ifndef EVA_INPUTS_H
#define EVA_INPUTS_H

#include <stddef.h>
#include <stdio.h>
#include "model.h"
#include "path_cfg.h"

/* The scenario (scenario.h) is only named here: inputs_of reads it, the
 * record and the writers below need nothing of the scenario layer. */
typedef struct eva_scenario eva_scenario;

/* What the outputs echo of the scenario as the user wrote it: built once
 * from the scenario (inputs_of), read by the reports instead of the whole
 * scenario (what a run computes with comes from the compiled task). */
typedef struct {
    char file[EVA_PATH_MAX];       /* scenario file it was read from, "" none */
    char name[128];                /* [scenario] name, "" none */
    char model_file[EVA_PATH_MAX]; /* model.file as the run opened it (scn_model_path) */
    char endpoint[EVA_NAME_MAX];   /* model.endpoint, a body name */
    eva_trajectory_cfg traj;       /* [trajectory] as written (m, s, deg) */
    int nseg;                      /* [segment.N] sections */
    eva_segment_cfg seg[EVA_MAX_SEGMENTS]; /* as written (m, s, deg) */
    char path_warning[512];        /* scn_path_warning's text, "" none */
} eva_inputs;

/* The inputs record of scenario s. */
void inputs_of(const eva_scenario *s, eva_inputs *out);

/* The table's header lines after "scenario": "model", "crew", "payload",
 * "path", and a "warning" line for a stature outside NASA's range. `in`
 * may be NULL (a result without a scenario). */
void inputs_table(const eva_model *m, const eva_inputs *in, FILE *out);

/* The JSON "inputs" object (the value only, starting at '{'); `indent` is
 * the indentation of the key it belongs to. */
void inputs_json(const eva_model *m, const eva_inputs *in, int indent, FILE *out);

/* One line for figure titles and file headers ("crew ..., payload ...,
 * path ..., model ... sha256 ..."), no newline. */
void inputs_oneline(const eva_model *m, const eva_inputs *in, char *buf, size_t n);

/* The crew and payload part alone ("crew 1.78 m 80 kg male; payload 1201 kg"),
 * for a figure's or a header's short line; endpoint names the body the
 * payload is welded to (NULL: none). */
void inputs_short(const eva_model *m, const char *endpoint, char *buf, size_t n);

/* The crew ("1.78 m, 80 kg, male" or that the model file's bodies are
 * used) and the payload ("1201 kg, izz 290 kg*m^2, grip 0.65 0 m (body
 * payload)") as the table prints them. */
void inputs_crew(const eva_model *m, char *buf, size_t n);
void inputs_payload(const eva_model *m, const char *endpoint, char *buf, size_t n);

/* The NASA-range warning for the model's crew into buf ("" when none).
 * Returns 1 when there is one. */
int inputs_warning(const eva_model *m, char *buf, size_t n);

#endif

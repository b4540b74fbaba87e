/* load.h — from a scenario path (plus --set overrides) to a resolved
 * scenario and its const model: the one loading sequence that `run`,
 * `script`, `sweep` and the explorer share.
 */
#ifndef EVA_LOAD_H
#define EVA_LOAD_H

#include "diag.h"
#include "model.h"
#include "scenario.h"

/* Parse the scenario file, apply `nset` "KEY=VALUE" overrides in order,
 * read the model file it names, and resolve. *text_out (may be NULL)
 * receives the scenario's source text (free it). Returns 0 or -1 with diag. */
int eva_load(const char *path, const char *const *sets, int nset, eva_scenario *s,
             char **text_out, eva_model *m, eva_diag *d);

/* Re-read the model the scenario names and resolve it (after edits that may
 * have changed model.file or joints). Returns 0 or -1 with diag. */
int eva_reload_model(eva_scenario *s, eva_model *m, eva_diag *d);

/* Default scenario path: $EVADYN_PRESETS, then ./presets next to the binary
 * or the current directory, then the installed share/evadyn. */
int eva_default_scenario(const char *argv0, const char *name, char *buf, size_t n);

#endif

/* sdfile.h — reader for the planar subset of SD/FAST system description
 * files (.sd), SPEC §2.
 *
 * Keywords are case-insensitive; `#` starts a comment; several statements
 * may share a line ("body = shank  inb = $ground  joint = pin"). Anything
 * outside the planar subset is rejected with the line and column and a
 * sentence saying what the subset supports.
 */
#ifndef EVA_SDFILE_H
#define EVA_SDFILE_H

#include "diag.h"
#include "model.h"

/* Parse .sd text into m (eva_model_init + bodies + eva_model_finish).
 * `fname` is used in diagnostics and stored as m->path. Returns 0, or -1
 * with diag (file, line, column, what was expected). */
int sdfile_parse(const char *text, const char *fname, eva_model *m, eva_diag *d);

/* Read a file (bounded by EVA_FILE_MAX) and parse it. */
int sdfile_read(const char *path, eva_model *m, eva_diag *d);

#endif

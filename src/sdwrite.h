/* sdwrite.h — a model as an SD/FAST system description file (.sd), the
 * planar subset sdfile.h reads, with the keywords presets/astronaut.sd
 * uses: `gravity`, `body ... inb ... joint`, `mass`, `inertia`,
 * `bodytojoint`, `inbtojoint`, `pin`. Numbers are written with the fewest
 * significant digits (at least 6) that read back to the same double, so
 * sdfile_parse(sdwrite_format(m)) gives m again.
 */
#ifndef EVA_SDWRITE_H
#define EVA_SDWRITE_H

#include "diag.h"
#include "model.h"

/* The file text (malloc'd, NULL when out of memory). `header` (may be
 * NULL) is written first as comment lines, one per '\n'-separated line. */
char *sdwrite_format(const eva_model *m, const char *header);

/* Write the file atomically ("-" for stdout). Returns 0 or -1 with diag. */
int sdwrite_file(const eva_model *m, const char *header, const char *path, eva_diag *d);

#endif

/* cli_model.c — `evadyn model FILE.sd`: read a system description and
 * describe it on standard output (SPEC §3). */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "cliopt.h"
#include "diag.h"
#include "evadyn.h"
#include "model.h"
#include "sdfile.h"

int cli_model(int argc, char **argv)
{
    eva_model *m;
    eva_diag d;
    if (argc != 2)
        return cli_usage_error("'model' needs exactly one .sd file%s", "");
    m = malloc(sizeof *m);
    if (!m) {
        fprintf(stderr, "evadyn: out of memory\n");
        return EVA_EXIT_INPUT;
    }
    eva_diag_clear(&d);
    if (sdfile_read(argv[1], m, &d) != 0) {
        eva_diag_print(&d, stderr);
        free(m);
        return EVA_EXIT_INPUT;
    }
    eva_model_print(m, stdout);
    free(m);
    return EVA_EXIT_OK;
}

/* cli_model.c — `evadyn model FILE.sd`: read a system description and
 * describe it on standard output (SPEC §3); `evadyn model SCENARIO.eva
 * [--set KEY=VALUE]... [--write FILE.sd]`: the model the scenario builds
 * (from [crew] or model.file, with its [payload]), described as the crew,
 * the segment table, the payload and the totals, and optionally written as
 * a system description file that evadyn and SD/FAST read (SPEC §10). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cliopt.h"
#include "crew.h"
#include "diag.h"
#include "evadyn.h"
#include "fileio.h"
#include "inputs.h"
#include "load.h"
#include "model.h"
#include "scenario.h"
#include "sdfile.h"
#include "sdwrite.h"

static int is_scenario(const char *path)
{
    size_t n = strlen(path);
    return n >= 4 && strcmp(path + n - 4, ".eva") == 0;
}

/* The crew, its de Leva segment table, the payload. */
static void print_crew(const eva_model *m, const eva_scenario *s, FILE *out)
{
    crew_segment seg[CREW_NSEG];
    crew_payload p;
    char warn[256];
    int k;
    fprintf(out, "scenario: %s\n", s->path);
    if (m->crew.known) {
        fprintf(out, "crew: stature %g m, mass %g kg, %s ([crew]; de Leva 1996 segments)\n",
                m->crew.stature, m->crew.mass, crew_sex_name(m->crew.sex));
        if (inputs_warning(m, warn, sizeof warn))
            fprintf(out, "warning: %s\n", warn);
        crew_segments(&m->crew, seg);
        fprintf(out, "\nsegments (limbs both sides; trunk with head and neck; feet not modelled):\n");
        fprintf(out, "  %-10s %-9s %9s %9s %11s %11s\n", "segment", "joint", "length_m", "mass_kg",
                "Izz_kgm2", "com_m");
        for (k = 0; k < CREW_NSEG; k++)
            fprintf(out, "  %-10s %-9s %9.4f %9.4f %11.6g %11.5f\n", seg[k].name, seg[k].joint,
                    seg[k].length, seg[k].mass, seg[k].izz, seg[k].com);
        fprintf(out, "  (com_m: c.m. from the segment's inboard joint)\n");
    } else {
        fprintf(out, "crew: the bodies of the model file (no [crew])\n");
    }
    if (crew_payload_of(m, eva_model_find_body(m, s->endpoint), &p) >= 0) {
        fprintf(out, "payload: %g kg, izz %g kg*m^2, grip %g %g m", p.mass, p.izz, p.grip[0],
                p.grip[1]);
        if (p.size[0] > 0)
            fprintf(out, ", size %g x %g m (figures only)", p.size[0], p.size[1]);
        fputc('\n', out);
    } else {
        fprintf(out, "payload: none welded to the endpoint '%s'\n", s->endpoint);
    }
    fprintf(out, "model sha256: %s\n\n", m->source_sha256[0] ? m->source_sha256 : "(unknown)");
}

/* What the written file says about itself, as comment lines. */
static void write_header(const eva_model *m, const char *src, char *buf, size_t n)
{
    if (m->crew.known)
        snprintf(buf, n,
                 "Written by evadyn %s (evadyn model %.300s --write).\n"
                 "Crew: stature %g m, mass %g kg, %s; de Leva (1996) segments scaled as in\n"
                 "astronaut-derivation.md (limbs lump left + right; trunk carries head and neck).",
                 EVA_VERSION, src, m->crew.stature, m->crew.mass, crew_sex_name(m->crew.sex));
    else
        snprintf(buf, n, "Written by evadyn %s (evadyn model %.300s --write) from %.300s.",
                 EVA_VERSION, src, m->path);
}

int cli_model(int argc, char **argv)
{
    const char *src = NULL, *write = NULL, *sets[CLI_MAX_SETS];
    eva_model *m = malloc(sizeof *m);
    eva_scenario *s = malloc(sizeof *s);
    int nset = 0, i, rc = EVA_EXIT_INPUT, r;
    char header[1024];
    eva_diag d;

    /* Stage 1: the command line. */
    if (!m || !s) {
        fprintf(stderr, "evadyn: out of memory\n");
        goto out;
    }
    for (i = 1; i < argc; i++) {
        if ((r = cli_take_set(argc, argv, &i, sets, &nset)) != 0) {
            if (r < 0) {
                rc = -r;
                goto out;
            }
            continue;
        }
        if ((r = cli_take_file(argc, argv, &i, "--write", 1, &write)) != 0) {
            if (r < 0) {
                rc = -r;
                goto out;
            }
            continue;
        }
        if (argv[i][0] == '-' && argv[i][1]) {
            rc = cli_usage_error("unknown option '%s' for 'model'", argv[i]);
            goto out;
        }
        if (src) {
            rc = cli_usage_error("'model' needs exactly one .sd or .eva file%s", "");
            goto out;
        }
        src = argv[i];
    }
    if (!src) {
        rc = cli_usage_error("'model' needs exactly one .sd or .eva file%s", "");
        goto out;
    }
    if (nset && !is_scenario(src)) {
        rc = cli_usage_error("--set needs a scenario (.eva), not '%s'", src);
        goto out;
    }

    /* Stage 2: the model, from a .sd file or as a scenario builds it. */
    eva_diag_clear(&d);
    if (is_scenario(src) ? eva_load(src, sets, nset, s, NULL, m, &d) != 0
                         : sdfile_read(src, m, &d) != 0) {
        eva_diag_print(&d, stderr);
        goto out;
    }

    {
        char warn[256];
        if (inputs_warning(m, warn, sizeof warn))
            fprintf(stderr, "evadyn: warning: %s: %s\n", src, warn);
    }

    /* Stage 3: the output file is checked before anything is printed, so a
     * bad --write leaves nothing half done. */
    if (write) {
        eva_named_path outp = {write, "--write"}, inp[2] = {{src, "the input"}, {NULL, NULL}};
        char mp[EVA_PATH_MAX];
        int nin = 1;
        if (is_scenario(src) && !scn_has_crew(s) && s->model_file[0]) {
            scn_model_path(s, mp, sizeof mp); /* the model file it reads */
            inp[nin].path = mp;
            inp[nin++].role = "its model";
        }
        if (eva_outputs_check(&outp, 1, inp, nin, &d) != 0) {
            eva_diag_print(&d, stderr);
            goto out;
        }
    }

    /* Stage 4: describe (unless the file goes to standard output); then
     * write. */
    if (!write || strcmp(write, "-") != 0) {
        if (is_scenario(src))
            print_crew(m, s, stdout);
        eva_model_print(m, stdout);
    }
    if (write) {
        write_header(m, src, header, sizeof header);
        if (sdwrite_file(m, header, write, &d) != 0) {
            eva_diag_print(&d, stderr);
            goto out;
        }
    }
    rc = EVA_EXIT_OK;
out:
    free(m);
    free(s);
    return rc;
}

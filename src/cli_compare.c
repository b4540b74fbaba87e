/* cli_compare.c — `evadyn compare A.eva [B.eva] [--set KEY=VALUE]...
 * [--vs KEY=VALUE]... [--table] [--json FILE|-] [--gnuplot FILE]
 * [--report FILE.html]`: the front end of compare.c (argv, files, exit
 * status); the comparison itself knows none of them.
 */
#include <stdlib.h>
#include <string.h>

#include "cliopt.h"
#include "compare.h"
#include "evadyn.h"
#include "fileio.h"
#include "scenario.h"

typedef enum { OUT_JSON, OUT_GNUPLOT, OUT_HTML } out_kind;

typedef struct {
    out_kind kind;     /* what to write */
    const char *path;  /* where; "-" standard output */
} out_req;

/* One output, atomically. Returns 0 or -1 with diag. */
static int write_output(const eva_compare *c, const out_req *o, eva_diag *d)
{
    eva_atomic a;
    int rc = 0;
    if (eva_atomic_open(&a, o->path, d) != 0)
        return -1;
    switch (o->kind) {
    case OUT_JSON: cmp_json(c, a.fp); break;
    case OUT_GNUPLOT: cmp_gnuplot(c, o->path, a.fp); break;
    case OUT_HTML: rc = cmp_html(c, a.fp, d); break;
    }
    if (rc != 0) {
        eva_atomic_abort(&a);
        return -1;
    }
    return eva_atomic_commit(&a, d); /* a write error, on standard output too, told once */
}

/* The outputs checked before anything runs: writable, none of them a
 * scenario, a scenario's model file (read from its [model] file; a
 * scenario that cannot be read is cmp_open's to report) or another
 * output. Returns 0 or -1 with diag. */
static int check_outputs(const char *const paths[2], const out_req *outs, int nout,
                         eva_diag *d)
{
    static const char *const roles[2][2] = {{"scenario A", "A's model"},
                                            {"scenario B", "B's model"}};
    char mp[2][EVA_PATH_MAX];
    static const char *const opt[] = {"--json", "--gnuplot", "--report"};
    eva_named_path ins[4], o[8];
    eva_scenario *sc = malloc(sizeof *sc);
    eva_diag ignore;
    int i, nin = 0;
    if (!sc)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    for (i = 0; i < 2 && paths[i]; i++) {
        ins[nin].path = paths[i];
        ins[nin++].role = roles[i][0];
        if (scn_load(paths[i], sc, NULL, &ignore) == 0 && !scn_has_crew(sc) &&
            sc->model_file[0]) {
            scn_model_path(sc, mp[i], sizeof mp[i]);
            ins[nin].path = mp[i];
            ins[nin++].role = roles[i][1];
        }
    }
    free(sc);
    for (i = 0; i < nout; i++) {
        o[i].path = outs[i].path;
        o[i].role = opt[outs[i].kind];
    }
    return eva_outputs_check(o, nout, ins, nin, d);
}

int cmp_main(int argc, char **argv)
{
    static const struct {
        const char *opt;
        out_kind kind;
    } kinds[] = {{"--json", OUT_JSON}, {"--gnuplot", OUT_GNUPLOT}, {"--report", OUT_HTML}};
    const char *paths[2] = {NULL, NULL}, *sets[CMP_MAX_EDITS], *vs[CMP_MAX_EDITS];
    out_req outs[8];
    int npath = 0, nset = 0, nvs = 0, nout = 0, table = 0, ndash = 0, i, rc, failed;
    eva_compare *c;
    cmp_spec sp;
    eva_diag d;

    /* Stage 1: the command line. */
    for (i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        size_t k;
        int matched = 0;
        if (strcmp(a, "--table") == 0) {
            table = 1;
            continue;
        }
        if (cli_is_opt(a, "--set") || cli_is_opt(a, "--vs")) {
            int is_vs = cli_is_opt(a, "--vs");
            if (!(v = cli_opt_value(argc, argv, &i, is_vs ? "--vs" : "--set")) || !strchr(v, '='))
                return cli_usage_error("%s needs KEY=VALUE", is_vs ? "--vs" : "--set");
            if (nset + nvs >= CMP_MAX_EDITS)
                return cli_usage_error("too many --set and --vs options (limit %s)", "256");
            if (is_vs)
                vs[nvs++] = v;
            else
                sets[nset++] = v;
            continue;
        }
        for (k = 0; k < sizeof kinds / sizeof kinds[0]; k++) {
            if (!cli_is_opt(a, kinds[k].opt))
                continue;
            if (!(v = cli_opt_value(argc, argv, &i, kinds[k].opt)) || !*v)
                return cli_usage_error("%s needs a file name", kinds[k].opt);
            if (nout >= (int)(sizeof outs / sizeof outs[0]))
                return cli_usage_error("too many outputs%s", "");
            outs[nout].kind = kinds[k].kind;
            outs[nout].path = v;
            ndash += strcmp(v, "-") == 0;
            nout++;
            matched = 1;
            break;
        }
        if (matched)
            continue;
        if (a[0] == '-' && a[1] != '\0')
            return cli_usage_error("unknown option '%s' for 'compare'", a);
        if (npath >= 2)
            return cli_usage_error("compare takes two scenarios at most; extra argument '%s'", a);
        paths[npath++] = a;
    }
    if (npath == 0)
        return cli_usage_error("'compare' needs a scenario file%s", "");
    if (npath == 1 && nvs == 0)
        return cli_usage_error("'compare' needs a second scenario or --vs KEY=VALUE%s", "");
    if (!table && nout == 0)
        table = 1;
    if (ndash + (table && ndash) > 1)
        return cli_usage_error("only one output can go to standard output ('-')%s", "");

    /* Stage 2: the outputs checked; both sides, loaded, edited and run. */
    eva_diag_clear(&d);
    if (check_outputs(paths, outs, nout, &d) != 0) {
        eva_diag_print(&d, stderr);
        return EVA_EXIT_INPUT;
    }
    c = malloc(sizeof *c);
    if (!c) {
        fprintf(stderr, "evadyn: out of memory\n");
        return EVA_EXIT_INPUT;
    }
    sp.path_a = paths[0];
    sp.path_b = paths[1];
    sp.sets = sets;
    sp.nset = nset;
    sp.vs = vs;
    sp.nvs = nvs;
    eva_diag_clear(&d);
    if (cmp_open(c, &sp, &d) != 0) {
        eva_diag_print(&d, stderr);
        free(c);
        return EVA_EXIT_INPUT;
    }

    /* Stage 3: outputs. */
    rc = EVA_EXIT_OK;
    if (table)
        cmp_table(c, stdout);
    for (i = 0; i < nout; i++)
        if (write_output(c, &outs[i], &d) != 0) {
            eva_diag_print(&d, stderr);
            rc = EVA_EXIT_INPUT;
        }
    if (cli_out_check(stdout, stderr) != 0)
        rc = EVA_EXIT_INPUT;
    failed = c->outcome[0] > 0 || c->outcome[1] > 0;
    for (i = 0; i < 2; i++)
        if (c->outcome[i] > 0)
        {
            char why[400], lead[] = "A stopped";
            const eva_result *r = &c->side[i]->res;
            sim_fail_msg f = {SIM_FAIL_TEXT_TRAILING, lead, 4, r->fail_t, 0.0, NULL,
                              r->fail_kind, r->fail_reason};
            lead[0] = (char)('A' + i);
            sim_fail_text(why, sizeof why, &f);
            fprintf(stderr, "evadyn: %s\n", why);
        }
    if (rc == EVA_EXIT_OK && failed)
        rc = EVA_EXIT_SIM;
    cmp_close(c);
    free(c);
    return rc;
}

/* load.c — the one loading sequence: scenario file, --set overrides, model
 * file, resolve; and where the default scenario lives. */
#include "load.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "crew.h"
#include "digest.h"
#include "fileio.h"
#include "sdfile.h"
#include "sdwrite.h"
#include "text.h"

#ifndef EVA_DATADIR
#define EVA_DATADIR "/usr/local/share/evadyn"
#endif

/* Read and parse a model file, recording the SHA-256 of its bytes (every
 * output names the model by path and digest, SPEC §10). */
static int read_model_file(const char *path, eva_model *m, eva_diag *d)
{
    char *text = eva_read_file(path, d);
    int r;
    if (!text)
        return -1;
    r = sdfile_parse(text, path, m, d);
    if (r == 0)
        digest_sha256_hex(text, strlen(text), m->source_sha256);
    free(text);
    return r;
}

/* The body from [crew] (de Leva 1996, crew.h) with the study's payload
 * (what astronaut.sd holds) until [payload] says otherwise; its digest is
 * that of the .sd text `evadyn model --write` gives for it. */
static int build_crew_model(const eva_scenario *s, eva_model *m, eva_diag *d)
{
    eva_crew c = {1, s->crew.stature, s->crew.mass, (eva_sex)s->crew.sex};
    crew_payload p;
    char *text;
    if (s->model_file[0]) /* set by --set or an edit; a file says so at parse time */
        return eva_diag_set(d, s->path[0] ? s->path : NULL, s->model_line, s->model_col,
                            "[crew] and model.file exclude each other: the body comes from "
                            "stature, mass and sex or from a model file, not both");
    if (!s->crew.has_stature || !s->crew.has_mass)
        return eva_diag_set(d, s->path[0] ? s->path : NULL, 0, 0,
                            "[crew] needs crew.stature (m) and crew.mass (kg)");
    crew_default_payload(&p);
    if (crew_build(&c, &p, m, d))
        return -1;
    text = sdwrite_format(m, NULL);
    if (!text)
        return eva_diag_set(d, NULL, 0, 0, "out of memory");
    digest_sha256_hex(text, strlen(text), m->source_sha256);
    free(text);
    return 0;
}

/* [payload]: each given key replaces the value of the body welded to the
 * endpoint (added when there is none). An unknown endpoint is left to
 * scn_resolve to report. */
static int apply_payload(const eva_scenario *s, eva_model *m, eva_diag *d)
{
    const eva_payload_cfg *pc = &s->payload;
    int e = eva_model_find_body(m, s->endpoint);
    crew_payload p;
    if (!(pc->has_mass || pc->has_izz || pc->has_grip || pc->has_size) || e < 0)
        return 0;
    crew_payload_of(m, e, &p);
    if (pc->has_mass)
        p.mass = pc->mass;
    if (pc->has_izz)
        p.izz = pc->izz;
    if (pc->has_grip)
        memcpy(p.grip, pc->grip, sizeof p.grip);
    if (pc->has_size)
        memcpy(p.size, pc->size, sizeof p.size);
    if (crew_apply_payload(m, e, &p, d)) {
        char msg[sizeof d->msg];
        snprintf(msg, sizeof msg, "%s", d->msg);
        return eva_diag_set(d, s->path[0] ? s->path : NULL, 0, 0, "[payload]: %s", msg);
    }
    return 0;
}

int eva_reload_model(eva_scenario *s, eva_model *m, eva_diag *d)
{
    /* Work on copies so that a failure leaves the caller's scenario and
     * model as they were (the session keeps going with them). */
    eva_model *nm = malloc(sizeof *nm);
    eva_scenario *ns = malloc(sizeof *ns);
    char path[2 * EVA_PATH_MAX + 2];
    struct stat st;
    int rc = -1;
    if (!nm || !ns) {
        eva_diag_set(d, NULL, 0, 0, "out of memory");
        goto out;
    }
    *ns = *s;
    if (scn_has_crew(ns)) {
        if (build_crew_model(ns, nm, d))
            goto out;
        goto built;
    }
    if (!ns->model_file[0]) {
        eva_diag_set(d, ns->path[0] ? ns->path : NULL, 0, 0,
                     "key 'model.file': expected the path of an SD/FAST system description "
                     "file, got nothing");
        goto out;
    }
    scn_model_path(ns, path, sizeof path);
    if (strlen(path) >= EVA_PATH_MAX) {
        /* Beside a deep scenario: refuse rather than read a truncated path. */
        eva_diag_set(d, ns->path[0] ? ns->path : NULL, 0, 0,
                     "key 'model.file': the model's path is longer than %d characters",
                     EVA_PATH_MAX - 1);
        goto out;
    }
    /* A model file that is not there is the scenario's mistake: point at
     * its model.file line. Errors inside the model file keep their own
     * file, line and column. */
    if (ns->model_line > 0) {
        int missing = stat(path, &st) != 0;
        if (missing || S_ISDIR(st.st_mode)) {
            eva_diag_set(d, ns->path, ns->model_line, ns->model_col,
                         "key 'model.file': %.300s: %s", path,
                         missing ? strerror(errno) : "a directory, not a model file");
            goto out;
        }
    }
    if (read_model_file(path, nm, d))
        goto out;
built:
    if (apply_payload(ns, nm, d))
        goto out;
    if (scn_resolve(ns, nm, d))
        goto out;
    *m = *nm;
    *s = *ns;
    rc = 0;
out:
    free(nm);
    free(ns);
    return rc;
}

/* A diagnostic without a place in the file about key K ("key 'K': ...",
 * as scn_resolve words them) where K came from a --set (the last one that
 * set it): name that --set, as a --set that cannot be applied is named. */
static void name_the_set(const char *const *sets, int nset, eva_diag *d)
{
    char msg[sizeof d->msg], e[208];
    int i;
    if (d->line > 0 || strncmp(d->msg, "key '", 5) != 0)
        return;
    for (i = nset - 1; i >= 0; i--) {
        const char *k = sets[i], *eq = strchr(k, '=');
        size_t n;
        if (!eq)
            continue;
        while (txt_blank((unsigned char)*k))
            k++;
        n = (size_t)(eq - k);
        while (n > 0 && txt_blank((unsigned char)k[n - 1]))
            n--;
        if (n > 0 && strncmp(d->msg + 5, k, n) == 0 && d->msg[5 + n] == '\'') {
            snprintf(msg, sizeof msg, "%s", d->msg);
            eva_diag_set(d, NULL, 0, 0, "--set %s: %s",
                         txt_echo(sets[i], strlen(sets[i]), 200, e, sizeof e), msg);
            return;
        }
    }
}

int eva_load(const char *path, const char *const *sets, int nset, eva_scenario *s,
             char **text_out, eva_model *m, eva_diag *d)
{
    eva_scenario *ns = malloc(sizeof *ns);
    char *text = NULL;
    int i;
    if (text_out)
        *text_out = NULL;
    if (strlen(path) >= EVA_PATH_MAX) {
        free(ns);
        return eva_diag_set(d, NULL, 0, 0, "scenario path is longer than %d characters: %.60s...",
                            EVA_PATH_MAX - 1, path);
    }
    if (!ns)
        return eva_diag_set(d, path, 0, 0, "out of memory");
    if (scn_load(path, ns, &text, d))
        goto fail;
    for (i = 0; i < nset; i++) {
        if (scn_set_assign(ns, sets[i], d)) {
            char msg[sizeof d->msg], e[208];
            snprintf(msg, sizeof msg, "%s", d->msg);
            eva_diag_set(d, NULL, 0, 0, "--set %s: %s",
                         txt_echo(sets[i], strlen(sets[i]), 200, e, sizeof e), msg);
            goto fail;
        }
    }
    if (eva_reload_model(ns, m, d)) {
        name_the_set(sets, nset, d);
        goto fail;
    }
    *s = *ns;
    free(ns);
    if (text_out)
        *text_out = text;
    else
        free(text);
    return 0;
fail:
    free(ns);
    free(text);
    return -1;
}

/* 1 when dir/name (or dir/name.eva) is a readable regular file; buf gets it. */
static int try_dir(const char *dir, const char *name, char *buf, size_t n)
{
    static const char *const suffix[2] = {"", ".eva"};
    size_t nl = strlen(name);
    int i;
    if (!dir || !*dir)
        return 0;
    for (i = 0; i < 2; i++) {
        struct stat st;
        int w;
        if (i == 1 && nl >= 4 && strcmp(name + nl - 4, ".eva") == 0)
            break;
        w = snprintf(buf, n, "%s%s%s%s", dir, dir[strlen(dir) - 1] == '/' ? "" : "/", name,
                     suffix[i]);
        if (w < 0 || (size_t)w >= n)
            continue;
        if (stat(buf, &st) == 0 && S_ISREG(st.st_mode) && access(buf, R_OK) == 0)
            return 1;
    }
    return 0;
}

int eva_default_scenario(const char *argv0, const char *name, char *buf, size_t n)
{
    const char *env = getenv("EVADYN_PRESETS");
    char dir[EVA_PATH_MAX];
    if (!name || !*name || n == 0)
        return -1;
    /* 1. $EVADYN_PRESETS */
    if (env && *env && try_dir(env, name, buf, n))
        return 0;
    /* 2. presets/ next to the binary (only when argv0 names a directory) */
    if (argv0 && strchr(argv0, '/')) {
        char pd[EVA_PATH_MAX + 16];
        eva_dirname(argv0, dir, sizeof dir);
        snprintf(pd, sizeof pd, "%s/presets", dir);
        if (try_dir(pd, name, buf, n))
            return 0;
    }
    /* 3. ./presets */
    if (try_dir("presets", name, buf, n))
        return 0;
    /* 4. the installed share/evadyn */
    if (try_dir(EVA_DATADIR, name, buf, n))
        return 0;
    /* 5. share/evadyn beside the running binary's bin/, so that an install
     * under another PREFIX still finds its presets */
    {
        char exe[EVA_PATH_MAX], pd[EVA_PATH_MAX + 32];
        ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
        if (len > 0) {
            exe[len] = '\0';
            eva_dirname(exe, dir, sizeof dir);
            snprintf(pd, sizeof pd, "%s/../share/evadyn", dir);
            if (try_dir(pd, name, buf, n))
                return 0;
        }
    }
    buf[0] = '\0';
    return -1;
}

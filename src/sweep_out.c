/* sweep_out.c — what a sweep writes: the CSV (and a shard's extra lines),
 * the terminal report (map, boundary, counts) and the gnuplot map. All of
 * it in grid index order, so the number of jobs never changes the bytes.
 */
#include "sweep_out.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "digest.h"
#include "gnuplot.h"
#include "text.h"

/* A ratio for the CSV: empty when there is none. */
static void put_ratio(FILE *out, double v)
{
    if (isnan(v))
        return;
    if (isinf(v))
        fputs(v > 0 ? "inf" : "-inf", out);
    else
        fprintf(out, "%.6g", v);
}

static const char *const qty_name[2] = {"angle", "torque"};

/* The fingerprint of what every cell starts from: SHA-256 of the base
 * scenario as file text (after --set) and of the model's source, so that
 * shards run with other --set values or another model do not merge. */
static void inputs_digest(const sweep_spec *sp, char out[DIGEST_HEX_LEN + 1])
{
    char *text = scn_format(sp->base, NULL), *all;
    const char *msha = sp->model ? sp->model->source_sha256 : "";
    size_t tl = text ? strlen(text) : 0, ml = strlen(msha);
    all = malloc(tl + ml + 2);
    if (!all) {
        snprintf(out, DIGEST_HEX_LEN + 1, "unknown");
        free(text);
        return;
    }
    if (text)
        memcpy(all, text, tl);
    all[tl] = '\n';
    memcpy(all + tl + 1, msha, ml + 1);
    digest_sha256_hex(all, tl + ml + 1, out);
    free(all);
    free(text);
}

/* A shard's lines before the header: what it is a part of, exactly
 * enough for evadyn sweep merge (SWEEP_SHARD_TAG, sweep_out.h). */
static void shard_preamble(const sweep_spec *sp, const sweep_result *r, FILE *out)
{
    long total = sweep_total(sp->ax, sp->nax);
    char sha[DIGEST_HEX_LEN + 1];
    int a, j;
    fprintf(out, "%s %d/%d: cells ", SWEEP_SHARD_TAG, sp->shard, sp->nshard);
    if (r->count > 0)
        fprintf(out, "%ld..%ld", r->first, r->first + r->count - 1);
    else
        fputs("none", out);
    fprintf(out, " of %ld (evadyn sweep merge rebuilds the whole sweep from every shard)\n",
            total);
    inputs_digest(sp, sha);
    fprintf(out, "# scenario: %s\n# file: %s\n# inputs: %s\n", sp->base->name, sp->base->path,
            sha);
    for (a = 0; a < sp->nax; a++)
        fprintf(out, "# vary: %s=%.17g:%.17g:%d\n", sp->ax[a].key, sp->ax[a].from,
                sp->ax[a].to, sp->ax[a].n);
    for (j = 0; j < r->nj; j++)
        fprintf(out, "# joint: %s\n", r->jname[j]);
    fprintf(out, "# jobs: %d\n# seconds: %.6f\n", sp->jobs, r->seconds);
}

/* A shard's lines after the rows: each cell as the report needs it,
 * "# cell INDEX STATUS JOINT QUANTITY WORST FAIL_T REASON" (joint and
 * quantity as numbers, -1 none; full precision; the reason to the end). */
static void shard_cells(const sweep_result *r, FILE *out)
{
    long k;
    for (k = 0; k < r->count; k++) {
        const sweep_cell *c = &r->cell[k];
        const char *p;
        fprintf(out, "# cell %ld %s %d %d %.17g %.17g ", sweep_cell_index(r, k),
                sweep_status_name(c->status), c->limiting_joint,
                c->limiting_joint >= 0 ? c->limiting_qty : -1, c->worst, c->fail_t);
        for (p = c->reason; *p; p++)
            fputc(*p == '\n' || *p == '\r' ? ' ' : *p, out);
        fputc('\n', out);
    }
}

void sweep_csv(const sweep_spec *sp, const sweep_result *r, int header, FILE *out)
{
    long k;
    int a, j;
    if (sp->nshard > 0)
        shard_preamble(sp, r, out);
    if (header || sp->nshard > 0) {
        fputs("index", out);
        for (a = 0; a < sp->nax; a++) {
            fputc(',', out);
            txt_csv_field(out, ',', sp->ax[a].key, NULL);
        }
        fputs(",status,limiting_joint,limiting_quantity,worst_ratio", out);
        for (j = 0; j < r->nj; j++) {
            fputc(',', out);
            txt_csv_field(out, ',', r->jname[j], "_angle_ratio");
            fputc(',', out);
            txt_csv_field(out, ',', r->jname[j], "_torque_ratio");
        }
        fputc('\n', out);
    }
    for (k = 0; k < r->count; k++) {
        const sweep_cell *c = &r->cell[k];
        const double *ratio = &r->ratio[(size_t)k * 2 * (size_t)r->nj];
        long index = sweep_cell_index(r, k), rest = index;
        fprintf(out, "%ld", index);
        for (a = 0; a < sp->nax; a++) {
            char val[64];
            sweep_value_text(&sp->ax[a], (int)(rest % sp->ax[a].n), val, sizeof val);
            rest /= sp->ax[a].n;
            fprintf(out, ",%s", val);
        }
        fprintf(out, ",%s,", sweep_status_name(c->status));
        txt_csv_field(out, ',', c->limiting_joint >= 0 ? r->jname[c->limiting_joint] : "", NULL);
        fprintf(out, ",%s,", c->limiting_joint >= 0 ? qty_name[c->limiting_qty] : "");
        put_ratio(out, c->worst);
        for (j = 0; j < 2 * r->nj; j++) {
            fputc(',', out);
            put_ratio(out, ratio[j]);
        }
        fputc('\n', out);
    }
    if (sp->nshard > 0)
        shard_cells(r, out);
}

void sweep_cell_text(const sweep_result *r, const sweep_cell *c, char *buf, size_t n)
{
    if (c->status == SWEEP_INVALID)
        snprintf(buf, n, "invalid: %s", c->reason);
    else if (c->status == SWEEP_FAILED)
    {
        sim_fail_msg f = {SIM_FAIL_TEXT_TRAILING, "failed", 4, c->fail_t, 0.0, NULL,
                          SIM_FAIL_NONE, c->reason};
        sim_fail_text(buf, n, &f);
    }
    else if (c->limiting_joint < 0)
        snprintf(buf, n, "%s, no limits to compare", sweep_status_name(c->status));
    else if (c->worst < 1.0)
        snprintf(buf, n, "%s %s uses %.3g%% of its room to the limit",
                 r->jname[c->limiting_joint], qty_name[c->limiting_qty], 100.0 * c->worst);
    else if (c->worst == 1.0)
        snprintf(buf, n, "%s %s reaches its limit", r->jname[c->limiting_joint],
                 qty_name[c->limiting_qty]);
    else
        snprintf(buf, n, "%s %s goes past its limit (ratio %.4g)%s", r->jname[c->limiting_joint],
                 qty_name[c->limiting_qty], c->worst,
                 c->status == SWEEP_AT_LIMIT ? ", within tolerance" : "");
}

/* A number for a datablock: NaN where there is none. */
static void gp_num(FILE *out, double v)
{
    if (isnan(v))
        fputs("NaN", out);
    else
        fprintf(out, "%.9g", v);
}

void sweep_gnuplot(const sweep_spec *sp, const sweep_result *r, const char *name,
                   const char *target, FILE *out)
{
    static const char *const suffix[1] = {""};
    const sweep_axis *x = &sp->ax[0], *y = sp->nax > 1 ? &sp->ax[1] : NULL;
    const char *what[1];
    char fig[600], title[610];
    int ny = y ? y->n : 1, i1, i2;
    long k, nfail = 0, ninvalid = 0;
    double top = 0.0;
    double dx = x->n > 1 ? fabs(sweep_value(x, 1) - sweep_value(x, 0)) : 1.0;
    double dy = y && y->n > 1 ? fabs(sweep_value(y, 1) - sweep_value(y, 0)) : 1.0;

    /* Header and data: every cell of the slice, and the boundary. */
    what[0] = y ? "the worst peak-to-limit ratio over both keys, and the boundary"
                : "the worst peak-to-limit ratio against the key";
    if (y)
        snprintf(fig, sizeof fig, "sweep of scenario \"%s\" over %s and %s", name, x->key,
                 y->key);
    else
        snprintf(fig, sizeof fig, "sweep of scenario \"%s\" over %s", name, x->key);
    snprintf(title, sizeof title, "a %s", fig);
    gp_preamble(out, target, title, "every cell", suffix, what, 1, 1200, y ? 900 : 700);
    fprintf(out, "# every cell: %s%s, the worst ratio of a peak to its limit (1 at a limit),\n"
                 "# the status (0 ok, 1 exceeded, 2 failed, 3 invalid, 4 at a limit)\n$cells << EOD\n",
            x->key, y ? " and the second key" : "");
    for (i2 = 0; i2 < ny; i2++) {
        for (i1 = 0; i1 < x->n; i1++) {
            const sweep_cell *c = sweep_grid_cell(sp, r, i1, i2);
            if (!c)
                continue;
            char v1[64], v2[64];
            sweep_value_text(x, i1, v1, sizeof v1); /* as in the CSV and the map */
            if (y)
                sweep_value_text(y, i2, v2, sizeof v2);
            fprintf(out, "%s %s ", v1, y ? v2 : "0");
            gp_num(out, c->status == SWEEP_INVALID ? NAN : c->worst);
            fprintf(out, " %d\n", sweep_status_index(c->status)); /* the codes above */
        }
        if (y)
            fputc('\n', out); /* a blank line between rows: a grid for gnuplot */
    }
    fprintf(out, "EOD\n\n# the largest %s within limits at each value of the other key\n"
                 "$boundary << EOD\n", x->key);
    for (i2 = 0; y && i2 < ny; i2++) {
        int b = sweep_row_best(sp, r, i2);
        if (b < 0)
            continue;
        char v1[64], v2[64];
        sweep_value_text(x, b, v1, sizeof v1);
        sweep_value_text(y, i2, v2, sizeof v2);
        fprintf(out, "%s %s\n", v1, v2);
    }
    fprintf(out, "EOD\n\n");

    /* What there is to mark, and (one key) the height that shows the
     * completed cells: failed ones can reach any ratio before they stop. */
    for (k = 0; k < r->count; k++) {
        const sweep_cell *c = &r->cell[k];
        nfail += c->status == SWEEP_FAILED;
        ninvalid += c->status == SWEEP_INVALID;
        if ((sweep_status_within(c->status) || c->status == SWEEP_EXCEEDED) && c->worst > top)
            top = c->worst;
    }
    top = top * 1.15 > 1.5 ? top * 1.15 : 1.5;

    /* The figure. */
    gp_destinations(out);
    fprintf(out, "do for [dest in dests] {\n");
    gp_terminal(out, "", 0);
    fprintf(out, "    set title ");
    gp_str(out, fig);
    fprintf(out, " noenhanced\n    set xlabel ");
    gp_str(out, x->key);
    fprintf(out, " noenhanced\n    set grid front\n    set key below horizontal\n"
                 "    set xrange [%.9g:%.9g]\n",
            fmin(sweep_value(x, 0), sweep_value(x, x->n - 1)) - (y ? dx / 2 : 0.0),
            fmax(sweep_value(x, 0), sweep_value(x, x->n - 1)) + (y ? dx / 2 : 0.0));
    if (y) {
        fprintf(out, "    set ylabel ");
        gp_str(out, y->key);
        fprintf(out,
                " noenhanced\n"
                "    set cblabel \"worst peak / limit (past 1: a limit exceeded)\"\n"
                "    set cbrange [0:2]\n"
                "    set palette defined (0 \"#1a9850\", 0.6 \"#a6d96a\", 0.999 \"#fee08b\", "
                "1 \"#f46d43\", 2 \"#a50026\")\n"
                "    set yrange [%.9g:%.9g]\n",
                fmin(sweep_value(y, 0), sweep_value(y, y->n - 1)) - dy / 2,
                fmax(sweep_value(y, 0), sweep_value(y, y->n - 1)) + dy / 2);
        fprintf(out, "    plot $cells using 1:2:($3 > 2 ? 2 : $3) with image notitle");
        if (nfail)
            fprintf(out, ", \\\n         $cells using 1:($4 == 2 ? $2 : NaN) with points pt 2 "
                         "ps 1.2 lc rgb \"black\" title \"failed (run stopped early)\"");
        if (ninvalid)
            fprintf(out, ", \\\n         $cells using 1:($4 == 3 ? $2 : NaN) with points pt 6 "
                         "ps 1.2 lc rgb \"#606060\" title \"invalid or not run\"");
        fprintf(out, ", \\\n         $boundary using 1:2 with linespoints lw 2 pt 7 ps 0.8 "
                     "lc rgb \"#08306b\" title ");
        snprintf(title, sizeof title, "largest %s within limits", x->key);
        gp_str(out, title);
        fputc('\n', out);
    } else {
        fprintf(out,
                "    set ylabel \"worst peak / limit\"\n"
                "    set yrange [0:%.3g]\n"
                "    plot $cells using 1:($4 < 2 ? $3 : NaN) with linespoints lw 2 pt 7 "
                "lc rgb \"#1f5fa8\" title \"worst ratio (runs to the end)\", \\\n"
                "         1 with lines dt 2 lw 1.5 lc rgb \"#c8461e\" title \"at a limit\"",
                top);
        if (nfail)
            fprintf(out, ", \\\n         $cells using 1:($4 == 2 ? ($3 > %.3g ? %.3g : $3) : NaN) "
                         "with points pt 2 ps 1.5 lc rgb \"black\" "
                         "title \"failed (run stopped early; clipped at the top)\"",
                    top, top);
        fputc('\n', out);
    }
    fprintf(out, "    if (dest eq \"file\") { set output }\n}\n");
}

/* Header: what was swept, by whom, how long. */
static int report_header(const sweep_spec *sp, const sweep_result *r, FILE *out)
{
    const sweep_axis *x = &sp->ax[0], *y = sp->nax > 1 ? &sp->ax[1] : NULL;
    long total = sweep_total(sp->ax, sp->nax);
    int ny = y ? y->n : 1, i2, lw = 0;
    char a[64], b[64];

    fprintf(out, "%s: %ld run%s", sp->base->name[0] ? sp->base->name : "sweep", r->count,
            r->count == 1 ? "" : "s");
    if (sp->merged)
        fprintf(out, ", merged from %d shard%s, %.2f s in the shards\n", sp->merged,
                sp->merged == 1 ? "" : "s", r->seconds);
    else {
        if (sp->nshard > 0)
            fprintf(out, " (shard %d/%d: cells ", sp->shard, sp->nshard);
        else if (!sp->bisect && r->count != total)
            fputs(" (cells ", out);
        if (!sp->bisect && (sp->nshard > 0 || r->count != total)) {
            if (r->count > 0)
                fprintf(out, "%ld..%ld of %ld)", r->first, r->first + r->count - 1, total);
            else
                fprintf(out, "none of %ld)", total);
        }
        fprintf(out, ", %d job%s, %.2f s\n", sp->jobs, sp->jobs == 1 ? "" : "s", r->seconds);
    }
    sweep_value_text(x, 0, a, sizeof a);
    sweep_value_text(x, x->n - 1, b, sizeof b);
    fprintf(out, "columns: %s, %d value%s from %s to %s\n", x->key, x->n, x->n == 1 ? "" : "s",
            a, b);
    if (y) {
        sweep_value_text(y, 0, a, sizeof a);
        sweep_value_text(y, y->n - 1, b, sizeof b);
        fprintf(out, "rows:    %s, %d value%s from %s to %s\n", y->key, y->n,
                y->n == 1 ? "" : "s", a, b);
        for (i2 = 0; i2 < ny; i2++) {
            sweep_value_text(y, i2, a, sizeof a);
            if ((int)strlen(a) > lw)
                lw = (int)strlen(a);
        }
    }
    fputc('\n', out);
    return lw;
}

/* The map, rows key2 and columns key1; lw the width of the row labels. */
static void report_map(const sweep_spec *sp, const sweep_result *r, int lw, FILE *out)
{
    const sweep_axis *x = &sp->ax[0], *y = sp->nax > 1 ? &sp->ax[1] : NULL;
    int ny = y ? y->n : 1, i1, i2, sep = x->n <= 60;
    int width = sep ? 2 * x->n - 1 : x->n;
    char a[64], b[64];

    /* Column axis: first value at the first cell, last value ending at the
     * last cell when both fit, else "first .. last". */
    sweep_value_text(x, 0, a, sizeof a);
    sweep_value_text(x, x->n - 1, b, sizeof b);
    fprintf(out, "%*s%s", lw + (lw ? 2 : 0), "", a);
    if (x->n > 1) {
        int gap = width - (int)strlen(a) - (int)strlen(b);
        if (gap >= 1)
            fprintf(out, "%*s%s", gap, "", b);
        else
            fprintf(out, " .. %s", b);
    }
    fputc('\n', out);
    for (i2 = 0; i2 < ny; i2++) {
        if (y) {
            sweep_value_text(y, i2, a, sizeof a);
            fprintf(out, "%*s  ", lw, a);
        }
        for (i1 = 0; i1 < x->n; i1++) {
            const sweep_cell *c = sweep_grid_cell(sp, r, i1, i2);
            if (sep && i1)
                fputc(' ', out);
            fputc(c ? sweep_status_char(c->status) : ' ', out);
        }
        fputc('\n', out);
    }
    fputs("\n. ok   ~ at limit (within tolerance)   X limit exceeded   F failed   ? invalid\n\n", out);
}

/* Boundary: the largest key1 value within limits at each key2 value,
 * and what limits the next value beyond it. */
static void report_boundary(const sweep_spec *sp, const sweep_result *r, int lw, FILE *out)
{
    const sweep_axis *x = &sp->ax[0], *y = sp->nax > 1 ? &sp->ax[1] : NULL;
    int ny = y ? y->n : 1, i1, i2;
    char a[64], b[64];

    if (y)
        fprintf(out, "largest %s within limits at each %s:\n", x->key, y->key);
    else
        fprintf(out, "largest %s within limits:", x->key);
    for (i2 = 0; i2 < ny; i2++) {
        const sweep_cell *best = NULL, *next = NULL;
        int ib = sweep_row_best(sp, r, i2), in = -1, any = 0;
        char why[400];
        if (ib >= 0)
            best = sweep_grid_cell(sp, r, ib, i2);
        for (i1 = 0; i1 < x->n; i1++)
            any |= sweep_grid_cell(sp, r, i1, i2) != NULL;
        for (i1 = 0; i1 < x->n; i1++) {
            const sweep_cell *c = sweep_grid_cell(sp, r, i1, i2);
            if (!c || sweep_status_within(c->status) ||
                (best && sweep_value(x, i1) <= sweep_value(x, ib)))
                continue;
            if (!next || sweep_value(x, i1) < sweep_value(x, in)) {
                next = c;
                in = i1;
            }
        }
        if (!any)
            continue;
        if (y) {
            sweep_value_text(y, i2, a, sizeof a);
            fprintf(out, "  %*s  ", lw, a);
        } else {
            fputc(' ', out);
        }
        if (best)
            sweep_value_text(x, ib, a, sizeof a);
        else
            snprintf(a, sizeof a, "none");
        fputs(a, out);
        if (next) {
            int pad = y && strlen(a) < 14 ? 14 - (int)strlen(a) : 1;
            sweep_value_text(x, in, b, sizeof b);
            sweep_cell_text(r, next, why, sizeof why);
            fprintf(out, "%*s(at %s: %s)", pad, "", b, why);
        }
        fputc('\n', out);
    }
}

/* Outcome counts, with the first failed and invalid cell's reason. */
static void report_counts(const sweep_spec *sp, const sweep_result *r, FILE *out)
{
    long count[SWEEP_NSTATUS] = {0}, k;
    const sweep_cell *first_bad[SWEEP_NSTATUS] = {NULL};
    long first_bad_ix[SWEEP_NSTATUS] = {0};
    char a[64];

    for (k = 0; k < r->count; k++) {
        int s = sweep_status_index(r->cell[k].status);
        count[s]++;
        if (!first_bad[s]) {
            first_bad[s] = &r->cell[k];
            first_bad_ix[s] = sweep_cell_index(r, k);
        }
    }
    fprintf(out, "\n%ld ok, %ld at limit, %ld exceeded, %ld failed, %ld invalid\n",
            count[sweep_status_index(SWEEP_OK)], count[sweep_status_index(SWEEP_AT_LIMIT)],
            count[sweep_status_index(SWEEP_EXCEEDED)], count[sweep_status_index(SWEEP_FAILED)],
            count[sweep_status_index(SWEEP_INVALID)]);
    for (k = sweep_status_index(SWEEP_FAILED); k <= sweep_status_index(SWEEP_INVALID); k++) {
        long rest;
        int ax;
        if (!first_bad[k])
            continue;
        fprintf(out, "first %s cell (index %ld,", sweep_status_name(sweep_status_at((int)k)),
                first_bad_ix[k]);
        rest = first_bad_ix[k];
        for (ax = 0; ax < sp->nax; ax++) {
            sweep_value_text(&sp->ax[ax], (int)(rest % sp->ax[ax].n), a, sizeof a);
            rest /= sp->ax[ax].n;
            fprintf(out, " %s=%s", sp->ax[ax].key, a);
        }
        if (k == sweep_status_index(SWEEP_FAILED))
        {
            char why[400];
            sim_fail_msg f = {SIM_FAIL_TEXT_TRAILING, "stopped", 4, first_bad[k]->fail_t, 0.0,
                              NULL, SIM_FAIL_NONE, first_bad[k]->reason};
            sim_fail_text(why, sizeof why, &f);
            fprintf(out, "): %s\n", why);
        }
        else
            fprintf(out, "): %s\n", first_bad[k]->reason);
    }
}

void sweep_report(const sweep_spec *sp, const sweep_result *r, FILE *out)
{
    long total = sweep_total(sp->ax, sp->nax);
    int lw = report_header(sp, r, out);

    if (sp->bisect) {
        /* Only the cells the search ran: no map, the boundary it found. */
        fprintf(out, "boundary of %s by bisection: %ld of %ld cells run (%.1f%%)\n\n",
                sp->ax[0].key, r->count, total, 100.0 * (double)r->count / (double)total);
        report_boundary(sp, r, lw, out);
    } else if (sweep_complete(sp, r)) {
        report_map(sp, r, lw, out);
        report_boundary(sp, r, lw, out);
    } else {
        /* A part of the grid: a map or a boundary of it would look whole. */
        fprintf(out, "a part of the sweep: the map and the boundary need every cell\n"
                     "(evadyn sweep merge rebuilds them from every shard's CSV)\n");
    }
    report_counts(sp, r, out);
}

/* sweep_merge.c — `evadyn sweep merge`: read shard CSVs in any order and
 * put the whole sweep back together (sweep_merge.h).
 *
 * Stages for each file: the comment lines before the header (what sweep
 * it is a part of: the first file defines it, every other must agree), the
 * header line, the rows (kept verbatim by index), then one "# cell" line
 * per row with the outcome the report and the gnuplot map need. Cells held
 * twice are noted, not fatal, so that every problem can be named at once.
 */
#include "sweep_merge.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fileio.h"
#include "sweep_out.h"
#include "text.h"

/* One shard file being read. */
typedef struct {
    const char *path;           /* as given */
    int part;                   /* its position among the files */
    FILE *fp;                   /* open for reading */
    char *line;                 /* getline buffer */
    size_t cap;                 /* its size, bytes */
    long lineno;                /* current line, 1-based */
    long rows, cells;           /* rows and "# cell" lines read */
} shard_file;

/* What a shard's comment lines say; the first file's becomes the sweep. */
typedef struct {
    char name[128];             /* "# scenario:" */
    char path[EVA_PATH_MAX];    /* "# file:" */
    char inputs[80];            /* "# inputs:" (SHA-256 of scenario and model), "" none */
    int nax;                    /* "# vary:" lines */
    sweep_axis ax[SWEEP_MAX_AXES];
    int nj;                     /* "# joint:" lines */
    char jname[EVA_MAX_BODIES][EVA_NAME_MAX];
    int jobs;                   /* "# jobs:" */
    double seconds;             /* "# seconds:", s */
} shard_meta;

/* The next line without its newline; 0 at the end of the file. */
static int next_line(shard_file *f)
{
    ssize_t len = getline(&f->line, &f->cap, f->fp);
    if (len < 0)
        return 0;
    while (len > 0 && (f->line[len - 1] == '\n' || f->line[len - 1] == '\r'))
        f->line[--len] = '\0';
    f->lineno++;
    return 1;
}

static int file_error(const shard_file *f, eva_diag *d, const char *what)
{
    return eva_diag_set(d, f->path, (int)f->lineno, 1, "%s", what);
}

/* "# KEY: VALUE" with the given key: the value, else NULL. */
static const char *meta_value(const char *line, const char *key)
{
    size_t kl = strlen(key);
    if (strncmp(line, "# ", 2) != 0 || strncmp(line + 2, key, kl) != 0 ||
        strncmp(line + 2 + kl, ": ", 2) != 0)
        return NULL;
    return line + 4 + kl;
}

/* The comment lines up to the header; f->line then holds the header. */
static int read_meta(shard_file *f, shard_meta *mt, eva_diag *d)
{
    const char *v;
    memset(mt, 0, sizeof *mt);
    if (!next_line(f) || strncmp(f->line, SWEEP_SHARD_TAG " ", strlen(SWEEP_SHARD_TAG) + 1) != 0)
        return file_error(f, d, "expected a shard CSV of evadyn sweep --shard (a first line '"
                                SWEEP_SHARD_TAG " I/N: ...')");
    for (;;) {
        if (!next_line(f))
            return file_error(f, d, "the file ends before its header line (index,...)");
        if (f->line[0] != '#')
            break;
        if ((v = meta_value(f->line, "scenario"))) {
            snprintf(mt->name, sizeof mt->name, "%s", v);
        } else if ((v = meta_value(f->line, "file"))) {
            snprintf(mt->path, sizeof mt->path, "%s", v);
        } else if ((v = meta_value(f->line, "inputs"))) {
            snprintf(mt->inputs, sizeof mt->inputs, "%s", v);
        } else if ((v = meta_value(f->line, "vary"))) {
            if (mt->nax >= SWEEP_MAX_AXES || sweep_parse_axis(v, &mt->ax[mt->nax], d) != 0)
                return file_error(f, d, "expected '# vary: KEY=FROM:TO:N' (one or two)");
            mt->nax++;
        } else if ((v = meta_value(f->line, "joint"))) {
            if (mt->nj >= EVA_MAX_BODIES || strlen(v) >= EVA_NAME_MAX)
                return file_error(f, d, "too many '# joint:' lines, or a name too long");
            snprintf(mt->jname[mt->nj++], EVA_NAME_MAX, "%s", v);
        } else if ((v = meta_value(f->line, "jobs"))) {
            mt->jobs = atoi(v);
        } else if ((v = meta_value(f->line, "seconds"))) {
            mt->seconds = strtod(v, NULL);
        }
    }
    if (mt->nax == 0)
        return file_error(f, d, "expected '# vary: KEY=FROM:TO:N' lines before the header");
    return 0;
}

/* The first file: the sweep's definition and the arrays for every cell. */
static int start_sweep(sweep_merged *m, const shard_meta *mt, const char *header, eva_diag *d)
{
    long total = sweep_total(mt->ax, mt->nax), k;
    int j;
    if (total > SWEEP_MAX_CELLS)
        return eva_diag_set(d, NULL, 0, 0, "the shards' --vary keys make %ld combinations; the "
                                           "limit is %ld", total, SWEEP_MAX_CELLS);
    m->spec = sweep_default_spec();
    m->spec.nax = mt->nax;
    memcpy(m->spec.ax, mt->ax, sizeof mt->ax);
    m->scn = calloc(1, sizeof *m->scn);
    m->header = strdup(header);
    m->res.count = total;
    m->res.nj = mt->nj;
    m->res.jname = calloc((size_t)mt->nj + 1, sizeof *m->res.jname);
    m->res.cell = calloc((size_t)total, sizeof *m->res.cell);
    m->row = calloc((size_t)total, sizeof *m->row);
    m->part = malloc((size_t)total * sizeof *m->part);
    m->last = malloc((size_t)total * sizeof *m->last);
    if (!m->scn || !m->header || !m->res.jname || !m->res.cell || !m->row || !m->part ||
        !m->last)
        return eva_diag_set(d, NULL, 0, 0, "out of memory for %ld sweep cells", total);
    snprintf(m->scn->name, sizeof m->scn->name, "%s", mt->name);
    snprintf(m->scn->path, sizeof m->scn->path, "%s", mt->path);
    snprintf(m->inputs, sizeof m->inputs, "%s", mt->inputs);
    m->spec.base = m->scn;
    for (j = 0; j < mt->nj; j++)
        memcpy(m->res.jname[j], mt->jname[j], EVA_NAME_MAX);
    for (k = 0; k < total; k++) {
        m->part[k] = m->last[k] = -1;
        m->res.cell[k].status = EVA_OUTCOME_NONE; /* until its '# cell' line */
    }
    return 0;
}

/* Another file must be a part of the same sweep. */
static int same_sweep(const sweep_merged *m, const shard_meta *mt, const shard_file *f,
                      const char *first, eva_diag *d)
{
    int a, j, same = mt->nax == m->spec.nax && mt->nj == m->res.nj &&
                     strcmp(mt->name, m->scn->name) == 0 && strcmp(f->line, m->header) == 0;
    for (a = 0; same && a < mt->nax; a++)
        same = strcmp(mt->ax[a].key, m->spec.ax[a].key) == 0 &&
               mt->ax[a].from == m->spec.ax[a].from && mt->ax[a].to == m->spec.ax[a].to &&
               mt->ax[a].n == m->spec.ax[a].n;
    for (j = 0; same && j < mt->nj; j++)
        same = strcmp(mt->jname[j], m->res.jname[j]) == 0;
    if (same && strcmp(mt->inputs, m->inputs) != 0)
        return eva_diag_set(d, f->path, (int)f->lineno, 1,
                            "a shard of the same grid as %s but from other inputs (the "
                            "scenario's values, its --set options or the model differ)", first);
    if (same)
        return 0;
    return eva_diag_set(d, f->path, (int)f->lineno, 1,
                        "a shard of another sweep than %s (its scenario, --vary keys, joints "
                        "or header differ)", first);
}

/* Note cell ix in the runs kept: it extends the last run when it follows
 * it with the same files. */
static void add_span(sweep_merge_span *s, int *n, int *more, long ix, int part, int other)
{
    if (*n > 0 && s[*n - 1].hi == ix - 1 && s[*n - 1].part == part && s[*n - 1].other == other) {
        s[*n - 1].hi = ix;
        return;
    }
    if (*n >= SWEEP_MERGE_NAMED) {
        *more = 1;
        return;
    }
    s[*n].lo = s[*n].hi = ix;
    s[*n].part = part;
    s[*n].other = other;
    (*n)++;
}

static int read_row(sweep_merged *m, shard_file *f, eva_diag *d)
{
    const char *end;
    long ix;
    if (txt_parse_long(f->line, 0, m->res.count - 1, &ix, &end) != 0 || *end != ',')
        return file_error(f, d, "expected a row starting with a cell index of the sweep");
    f->rows++;
    if (m->last[ix] >= 0) { /* held twice: name it later */
        add_span(m->repeated, &m->nrep_span, &m->more_spans, ix, m->part[ix], f->part);
        m->nrepeated++;
        m->last[ix] = f->part;
        return 0;
    }
    if (!(m->row[ix] = strdup(f->line)))
        return eva_diag_set(d, NULL, 0, 0, "out of memory for the rows of %s", f->path);
    m->part[ix] = m->last[ix] = f->part;
    return 0;
}

/* "# cell INDEX STATUS JOINT QUANTITY WORST FAIL_T REASON" */
static int read_cell(sweep_merged *m, shard_file *f, eva_diag *d)
{
    const char *p = f->line + 7, *end;
    char *e;
    long ix, lj, lq;
    int s;
    sweep_cell c;
    memset(&c, 0, sizeof c);
    if (txt_parse_long(p, 0, m->res.count - 1, &ix, &end) != 0 || *end != ' ' ||
        m->last[ix] != f->part)
        return file_error(f, d, "expected '# cell INDEX ...' for a row of this file");
    p = end + 1;
    for (s = 0; s < SWEEP_NSTATUS; s++) {
        size_t l = strlen(sweep_status_name(sweep_status_at(s)));
        if (strncmp(p, sweep_status_name(sweep_status_at(s)), l) == 0 && p[l] == ' ')
            break;
    }
    if (s >= SWEEP_NSTATUS)
        return file_error(f, d, "expected a status word (ok, at_limit, exceeded, failed, "
                                "invalid)");
    c.status = sweep_status_at(s);
    p += strlen(sweep_status_name(c.status)) + 1;
    if (txt_parse_long(p, -1, m->res.nj - 1, &lj, &end) != 0 ||
        txt_parse_long(end, -1, 1, &lq, &end) != 0)
        return file_error(f, d, "expected the limiting joint and quantity as numbers");
    c.limiting_joint = (int)lj;
    c.limiting_qty = lq < 0 ? 0 : (int)lq;
    c.worst = strtod(end, &e);
    c.fail_t = strtod(e, &e);
    if (*e != ' ')
        return file_error(f, d, "expected the worst ratio and the failure time");
    snprintf(c.reason, sizeof c.reason, "%s", e + 1);
    f->cells++;
    if (m->part[ix] == f->part) /* the first copy counts */
        m->res.cell[ix] = c;
    return 0;
}

/* One shard file, after the first line's check. */
static int read_file(sweep_merged *m, shard_file *f, const char *first, eva_diag *d)
{
    shard_meta mt;
    if (read_meta(f, &mt, d) != 0)
        return -1;
    if (f->part == 0 ? start_sweep(m, &mt, f->line, d) : same_sweep(m, &mt, f, first, d))
        return -1;
    m->res.seconds += mt.seconds;
    if (mt.jobs > m->spec.jobs)
        m->spec.jobs = mt.jobs;
    while (next_line(f)) {
        if (strncmp(f->line, "# cell ", 7) == 0) {
            if (read_cell(m, f, d) != 0)
                return -1;
        } else if (f->line[0] == '#' || f->line[0] == '\0') {
            continue;
        } else if (read_row(m, f, d) != 0) {
            return -1;
        }
    }
    if (ferror(f->fp))
        return eva_diag_set(d, f->path, 0, 0, "cannot read: %s", strerror(errno));
    if (f->rows != f->cells)
        return eva_diag_set(d, f->path, (int)f->lineno, 1,
                            "%ld rows but %ld '# cell' lines (a shard CSV cut short?)", f->rows,
                            f->cells);
    return 0;
}

int sweep_merge_read(const char *const *paths, int n, sweep_merged *m, eva_diag *d)
{
    int i, rc = 0;
    long k;
    memset(m, 0, sizeof *m);
    for (i = 0; i < n && rc == 0; i++) {
        shard_file f;
        memset(&f, 0, sizeof f);
        f.path = paths[i];
        f.part = i;
        if (!(f.fp = eva_open_input(paths[i], d))) /* a FIFO or device: refused, not read */
            return -1;
        rc = read_file(m, &f, paths[0], d);
        free(f.line);
        fclose(f.fp);
    }
    if (rc != 0)
        return -1;
    m->spec.merged = n;
    for (k = 0; k < m->res.count; k++)
        if (m->row[k] && m->res.cell[k].status == EVA_OUTCOME_NONE)
            return eva_diag_set(d, paths[m->part[k]], 0, 0,
                                "the row of cell %ld has no '# cell %ld ...' line (another "
                                "cell's is there twice)", k, k);
    for (k = 0; k < m->res.count; k++)
        if (!m->row[k]) {
            add_span(m->missing, &m->nmiss_span, &m->more_spans, k, -1, -1);
            m->nmissing++;
        }
    return 0;
}

void sweep_merge_csv(const sweep_merged *m, FILE *out)
{
    long k;
    fprintf(out, "%s\n", m->header);
    for (k = 0; k < m->res.count; k++)
        if (m->row[k])
            fprintf(out, "%s\n", m->row[k]);
}

void sweep_merge_free(sweep_merged *m)
{
    long k;
    if (m->row)
        for (k = 0; k < m->res.count; k++)
            free(m->row[k]);
    free(m->row);
    free(m->part);
    free(m->last);
    free(m->header);
    free(m->scn);
    sweep_result_free(&m->res);
    memset(m, 0, sizeof *m);
}

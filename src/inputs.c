/* inputs.c — the inputs of a run as table lines, a JSON object and one line
 * for figure titles and file headers. */
#include "inputs.h"

#include <math.h>
#include <string.h>

#include "crew.h"
#include "evadyn.h"
#include "path.h"
#include "report.h"
#include "scenario.h" /* inputs_of, scn_direction_name */

void inputs_of(const eva_scenario *s, eva_inputs *out)
{
    int i;
    memset(out, 0, sizeof *out);
    snprintf(out->file, sizeof out->file, "%s", s->path);
    snprintf(out->name, sizeof out->name, "%s", s->name);
    scn_model_path(s, out->model_file, sizeof out->model_file);
    snprintf(out->endpoint, sizeof out->endpoint, "%s", s->endpoint);
    out->traj = s->traj;
    out->nseg = s->nseg;
    for (i = 0; i < s->nseg && i < EVA_MAX_SEGMENTS; i++)
        out->seg[i] = s->seg[i];
    if (!scn_path_warning(s, out->path_warning, sizeof out->path_warning))
        out->path_warning[0] = '\0';
}

static const char *scenario_path(const eva_inputs *s)
{
    return s && s->file[0] ? s->file : "(not from a file)";
}

/* "presets/astronaut.sd" or "[crew] (de Leva 1996)". */
static const char *model_source(const eva_model *m)
{
    if (m->crew.known)
        return "[crew] (de Leva 1996 segments)";
    return m->path[0] ? m->path : "(built in)";
}

static int endpoint_of(const eva_model *m, const char *endpoint)
{
    return endpoint ? eva_model_find_body(m, endpoint) : -1;
}

void inputs_crew(const eva_model *m, char *buf, size_t n)
{
    if (m->crew.known)
        snprintf(buf, n, "%g m, %g kg, %s", m->crew.stature, m->crew.mass,
                 crew_sex_name(m->crew.sex));
    else
        snprintf(buf, n, "as the model file's bodies (no [crew])");
}

/* "1201 kg, izz 290 kg*m^2, grip 0.65 0 m[, size 1.2 x 1 m]" or "none". */
void inputs_payload(const eva_model *m, const char *endpoint, char *buf, size_t n)
{
    crew_payload p;
    int k = crew_payload_of(m, endpoint_of(m, endpoint), &p);
    if (k < 0) {
        snprintf(buf, n, "none welded to the endpoint");
        return;
    }
    if (p.size[0] > 0)
        snprintf(buf, n, "%g kg, izz %g kg*m^2, grip %g %g m, size %g x %g m (body %s)",
                 p.mass, p.izz, p.grip[0], p.grip[1], p.size[0], p.size[1], m->body[k].name);
    else
        snprintf(buf, n, "%g kg, izz %g kg*m^2, grip %g %g m (body %s)", p.mass, p.izz,
                 p.grip[0], p.grip[1], m->body[k].name);
}

/* shape = path: "3 segments, 25 s: line 1 0 m turn 0 deg 20 s minjerk; hold 5 s; ..." */
static void segments_text(const eva_inputs *s, char *buf, size_t n)
{
    size_t used;
    double T = 0.0;
    int i;
    for (i = 0; i < s->nseg; i++)
        T += s->seg[i].duration;
    used = (size_t)snprintf(buf, n, "%d segment%s, %g s:", s->nseg, s->nseg == 1 ? "" : "s", T);
    for (i = 0; i < s->nseg && used + 1 < n; i++) {
        const eva_segment_cfg *g = &s->seg[i];
        const char *sep = i ? ";" : "";
        switch (g->kind) {
        case PATH_LINE:
            used += (size_t)snprintf(buf + used, n - used, "%s line %g %g m turn %g deg", sep,
                                     g->to[0], g->to[1], g->turn);
            break;
        case PATH_ROTATE:
            used += (size_t)snprintf(buf + used, n - used, "%s rotate %g deg", sep, g->turn);
            break;
        case PATH_ARC:
            used += (size_t)snprintf(buf + used, n - used, "%s arc r %g m centre %g deg sweep %g deg",
                                     sep, g->radius, g->center_angle, g->sweep);
            break;
        default:
            used += (size_t)snprintf(buf + used, n - used, "%s hold", sep);
            break;
        }
        if (used + 1 < n)
            used += (size_t)snprintf(buf + used, n - used, " %g s%s%s", g->duration,
                                     g->kind == PATH_HOLD ? "" : " ",
                                     g->kind == PATH_HOLD ? "" : path_profile_name(g->profile));
    }
}

static void path_text(const eva_inputs *s, char *buf, size_t n)
{
    const eva_trajectory_cfg *t = &s->traj;
    if (t->shape == EVA_SHAPE_PATH) {
        segments_text(s, buf, n);
        return;
    }
    snprintf(buf, n, "circle r %g m, period %g s, %g rev %s, centre at %g deg, ramp %g s",
             t->radius, t->period, t->revolutions, scn_direction_name(t->direction),
             t->center_angle, t->ramp);
}

int inputs_warning(const eva_model *m, char *buf, size_t n)
{
    eva_diag d;
    if (n)
        buf[0] = '\0';
    if (!m->crew.known)
        return 0;
    return crew_check(&m->crew, buf, n, &d) == 1;
}

void inputs_table(const eva_model *m, const eva_inputs *s, FILE *out)
{
    char buf[512];
    fprintf(out, "file      %s\n", scenario_path(s));
    fprintf(out, "model     %s, sha256 %s\n", model_source(m),
            m->source_sha256[0] ? m->source_sha256 : "(unknown)");
    inputs_crew(m, buf, sizeof buf);
    fprintf(out, "crew      %s\n", buf);
    inputs_payload(m, s ? s->endpoint : NULL, buf, sizeof buf);
    fprintf(out, "payload   %s\n", buf);
    if (s) {
        path_text(s, buf, sizeof buf);
        fprintf(out, "path      %s\n", buf);
    }
    if (inputs_warning(m, buf, sizeof buf))
        fprintf(out, "warning   %s\n", buf);
    if (s && s->path_warning[0])
        fprintf(out, "warning   %s\n", s->path_warning);
    fprintf(out, "evadyn    %s\n", EVA_VERSION);
}

static void json_key(FILE *out, int indent, const char *key, int first)
{
    fprintf(out, "%s\n%*s\"%s\": ", first ? "" : ",", indent, "", key);
}

/* shape = path: {"shape": "path", "segments": [{"kind": "line", ...}, ...]} */
static void json_segments(FILE *out, const eva_inputs *s)
{
    int i;
    fputs("{\"shape\": \"path\", \"segments\": [", out);
    for (i = 0; i < s->nseg; i++) {
        const eva_segment_cfg *g = &s->seg[i];
        fprintf(out, "%s{\"kind\": \"%s\", \"profile\": \"%s\", \"duration_s\": ", i ? ", " : "",
                path_kind_name((path_kind)g->kind), path_profile_name((path_profile)g->profile));
        report_json_num(out, g->duration);
        if (g->kind == PATH_LINE) {
            report_json_put(out, ", \"to_m\": [", g->to[0]);
            report_json_put(out, ", ", g->to[1]);
            fputc(']', out);
        }
        if (g->kind == PATH_ARC) {
            report_json_put(out, ", \"radius_m\": ", g->radius);
            report_json_put(out, ", \"center_angle_deg\": ", g->center_angle);
            report_json_put(out, ", \"sweep_deg\": ", g->sweep);
        }
        if (g->kind != PATH_HOLD) {
            report_json_put(out, ", \"turn_deg\": ", g->turn);
        }
        if (g->profile == PATH_SMOOTH) {
            report_json_put(out, ", \"ramp_s\": ", g->ramp);
        }
        fputc('}', out);
    }
    fputs("]}", out);
}

void inputs_json(const eva_model *m, const eva_inputs *s, int indent, FILE *out)
{
    int in = indent + 2;
    crew_payload p;
    char buf[512];
    int k = crew_payload_of(m, endpoint_of(m, s ? s->endpoint : NULL), &p), nwarn = 0;

    fputc('{', out);
    json_key(out, in, "scenario_file", 1);
    report_json_string(out, s ? s->file : "");
    json_key(out, in, "model", 0);
    fputs("{\"source\": ", out);
    report_json_string(out, m->crew.known ? "crew" : "file");
    fputs(", \"path\": ", out);
    report_json_string(out, m->crew.known ? "" : m->path);
    fputs(", \"sha256\": ", out);
    report_json_string(out, m->source_sha256);
    fputc('}', out);
    json_key(out, in, "crew", 0);
    if (m->crew.known) {
        report_json_put(out, "{\"stature_m\": ", m->crew.stature);
        report_json_put(out, ", \"mass_kg\": ", m->crew.mass);
        fprintf(out, ", \"sex\": \"%s\", \"segments\": \"de Leva 1996\"}",
                crew_sex_name(m->crew.sex));
    } else {
        fputs("null", out);
    }
    json_key(out, in, "payload", 0);
    if (k >= 0) {
        fputs("{\"body\": ", out);
        report_json_string(out, m->body[k].name);
        report_json_put(out, ", \"mass_kg\": ", p.mass);
        report_json_put(out, ", \"izz_kgm2\": ", p.izz);
        report_json_put(out, ", \"grip_m\": [", p.grip[0]);
        report_json_put(out, ", ", p.grip[1]);
        fputs("], \"size_m\": ", out);
        if (p.size[0] > 0) {
            fputc('[', out);
            report_json_num(out, p.size[0]);
            report_json_put(out, ", ", p.size[1]);
            fputc(']', out);
        } else {
            fputs("null", out);
        }
        fputc('}', out);
    } else {
        fputs("null", out);
    }
    if (s && s->traj.shape == EVA_SHAPE_PATH) {
        json_key(out, in, "path", 0);
        json_segments(out, s);
    } else if (s) {
        json_key(out, in, "path", 0);
        report_json_put(out, "{\"shape\": \"circle\", \"radius_m\": ", s->traj.radius);
        report_json_put(out, ", \"period_s\": ", s->traj.period);
        report_json_put(out, ", \"revolutions\": ", s->traj.revolutions);
        fprintf(out, ", \"direction\": \"%s\", \"center_angle_deg\": ",
                scn_direction_name(s->traj.direction));
        report_json_num(out, s->traj.center_angle);
        report_json_put(out, ", \"ramp_s\": ", s->traj.ramp);
        fputc('}', out);
    }
    json_key(out, in, "warnings", 0);
    fputc('[', out);
    if (inputs_warning(m, buf, sizeof buf)) {
        report_json_string(out, buf);
        nwarn++;
    }
    if (s && s->path_warning[0]) {
        fputs(nwarn ? ", " : "", out);
        report_json_string(out, s->path_warning);
    }
    fputc(']', out);
    json_key(out, in, "evadyn", 0);
    report_json_string(out, EVA_VERSION);
    fprintf(out, "\n%*s}", indent, "");
}

void inputs_short(const eva_model *m, const char *endpoint, char *buf, size_t n)
{
    crew_payload p;
    char crew[128], pay[128];
    int k = crew_payload_of(m, endpoint_of(m, endpoint), &p);
    if (m->crew.known)
        snprintf(crew, sizeof crew, "crew %g m %g kg %s", m->crew.stature, m->crew.mass,
                 crew_sex_name(m->crew.sex));
    else
    {
        const char *base = strrchr(m->path, '/');
        snprintf(crew, sizeof crew, "crew of %.100s", base ? base + 1 : m->path[0] ? m->path : "the model");
    }
    if (k >= 0)
        snprintf(pay, sizeof pay, "payload %g kg, izz %g kg*m^2, grip %g %g m", p.mass, p.izz,
                 p.grip[0], p.grip[1]);
    else
        snprintf(pay, sizeof pay, "no payload");
    snprintf(buf, n, "%s; %s", crew, pay);
}

void inputs_oneline(const eva_model *m, const eva_inputs *s, char *buf, size_t n)
{
    char shrt[300], path[256];
    inputs_short(m, s ? s->endpoint : NULL, shrt, sizeof shrt);
    if (s)
        path_text(s, path, sizeof path);
    else
        snprintf(path, sizeof path, "no path");
    snprintf(buf, n, "%s; %s; scenario %s; model %s sha256 %.12s; evadyn %s", shrt, path,
             scenario_path(s), model_source(m),
             m->source_sha256[0] ? m->source_sha256 : "unknown", EVA_VERSION);
}

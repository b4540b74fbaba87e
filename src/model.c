/* model.c — building and describing the planar multibody model. */
#include "model.h"

#include <string.h>

void eva_model_init(eva_model *m)
{
    memset(m, 0, sizeof *m);
}

int eva_model_add_body(eva_model *m, const char *name, int parent,
                       eva_joint_type joint, double mass, double izz,
                       const double btj[2], const double itj[2], eva_diag *d)
{
    eva_body *b;
    if (m->nbody >= EVA_MAX_BODIES)
        return eva_diag_set(d, m->path, 0, 0,
                            "too many bodies (the limit is %d)", EVA_MAX_BODIES);
    if (parent < -1 || parent >= m->nbody)
        return eva_diag_set(d, m->path, 0, 0,
                            "inboard body of '%s' must be $ground or an earlier body", name);
    if (strlen(name) >= EVA_NAME_MAX)
        return eva_diag_set(d, m->path, 0, 0, "body name '%s' is longer than %d characters",
                            name, EVA_NAME_MAX - 1);
    b = &m->body[m->nbody];
    memset(b, 0, sizeof *b);
    snprintf(b->name, sizeof b->name, "%s", name);
    b->parent = parent;
    b->joint = joint;
    b->mass = mass;
    b->izz = izz;
    b->btj[0] = btj[0];
    b->btj[1] = btj[1];
    b->itj[0] = itj[0];
    b->itj[1] = itj[1];
    b->q = -1;
    return m->nbody++;
}

int eva_model_finish(eva_model *m, eva_diag *d)
{
    int k;
    m->nq = 0;
    m->total_mass = 0.0;
    /* Coordinates in file order; ancestry masks follow because parents
     * always come first. */
    for (k = 0; k < m->nbody; k++) {
        eva_body *b = &m->body[k];
        b->qmask = b->parent >= 0 ? m->body[b->parent].qmask : 0;
        if (b->joint == EVA_JOINT_PIN) {
            b->q = m->nq;
            m->q_body[m->nq] = k;
            b->qmask |= (uint64_t)1 << m->nq;
            m->nq++;
        } else {
            b->q = -1;
        }
        b->submask = (uint64_t)1 << k;
        m->total_mass += b->mass;
    }
    /* A chain: each body on the one before it, the first on ground. */
    m->chain = 1;
    for (k = 0; k < m->nbody; k++)
        if (m->body[k].parent != k - 1)
            m->chain = 0;
    /* Subtree masks: children come after parents, so walk backwards. */
    for (k = m->nbody - 1; k >= 0; k--) {
        int p = m->body[k].parent;
        if (p >= 0)
            m->body[p].submask |= m->body[k].submask;
    }
    if (m->nbody == 0)
        return eva_diag_set(d, m->path, 0, 0, "the model has no bodies");
    if (m->nq == 0)
        return eva_diag_set(d, m->path, 0, 0, "the model has no pin joint, so nothing can move");
    return 0;
}

int eva_model_find_body(const eva_model *m, const char *name)
{
    int k;
    for (k = 0; k < m->nbody; k++)
        if (strcmp(m->body[k].name, name) == 0)
            return k;
    return -1;
}

void eva_model_ref_com(const eva_model *m, int k, double out[2])
{
    /* In the reference configuration every frame is aligned with ground, so
     * c.m. = inboard c.m. + itj - btj along the chain. */
    double x = 0.0, y = 0.0;
    while (k >= 0) {
        const eva_body *b = &m->body[k];
        x += b->itj[0] - b->btj[0];
        y += b->itj[1] - b->btj[1];
        k = b->parent;
    }
    out[0] = x;
    out[1] = y;
}

void eva_model_ref_system_com(const eva_model *m, double out[2])
{
    double sx = 0.0, sy = 0.0, c[2];
    int k;
    for (k = 0; k < m->nbody; k++) {
        eva_model_ref_com(m, k, c);
        sx += m->body[k].mass * c[0];
        sy += m->body[k].mass * c[1];
    }
    out[0] = m->total_mass > 0 ? sx / m->total_mass : 0.0;
    out[1] = m->total_mass > 0 ? sy / m->total_mass : 0.0;
}

void eva_model_print(const eva_model *m, FILE *out)
{
    double c[2];
    int k, r;
    fprintf(out, "model: %s\n", m->path[0] ? m->path : "(built in)");
    fprintf(out, "gravity: %g %g m/s^2\n\n", m->gravity[0], m->gravity[1]);
    fprintf(out, "%-3s %-12s %-12s %-5s %10s %12s %10s %10s\n", "#", "body", "inboard",
            "joint", "mass_kg", "Izz_kgm2", "com_x_m", "com_y_m");
    for (k = 0; k < m->nbody; k++) {
        const eva_body *b = &m->body[k];
        eva_model_ref_com(m, k, c);
        fprintf(out, "%-3d %-12s %-12s %-5s %10.4f %12.6g %10.5f %10.5f\n", k, b->name,
                b->parent >= 0 ? m->body[b->parent].name : "$ground",
                b->joint == EVA_JOINT_PIN ? "pin" : "weld", b->mass, b->izz, c[0], c[1]);
    }
    fprintf(out, "\njoints (generalized coordinates, deg, ccw about +z):\n");
    for (r = 0; r < m->nq; r++) {
        const eva_body *b = &m->body[m->q_body[r]];
        fprintf(out, "  q%-2d %-12s pin between %s and %s\n", r, b->name,
                b->parent >= 0 ? m->body[b->parent].name : "$ground", b->name);
    }
    eva_model_ref_system_com(m, c);
    fprintf(out, "\ntotal mass: %.4f kg\n", m->total_mass);
    fprintf(out, "system c.m. (reference configuration): %.5f %.5f m\n", c[0], c[1]);
}

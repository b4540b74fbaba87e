/* scenario_compile.c — scn_compile: the scenario against its model, into
 * the task a run reads (task.h). The one place where degrees become
 * radians and per-side values become the model's (both sides). */
#include "scenario_impl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "strength.h"
#include "suit.h"
#include "text.h"

/* Coordinate r as a pin without a section: fixed at 0, named after its
 * body, with a suffix (_2, _3, ...) when a joint of the file has that name. */
static void implicit_joint(eva_task_joint *tj, const eva_scenario *s, const eva_model *m, int r)
{
    const char *bn = m->body[m->q_body[r]].name;
    int suffix = 1;
    memset(tj, 0, sizeof *tj);
    snprintf(tj->name, sizeof tj->name, "%s", bn);
    while (scn_find_joint(s, tj->name) >= 0) {
        char sfx[16];
        int w = snprintf(sfx, sizeof sfx, "_%d", ++suffix);
        snprintf(tj->name, sizeof tj->name, "%.*s%s", EVA_NAME_MAX - 1 - w, bn, sfx);
    }
    tj->scn_joint = -1;
    tj->mode = EVA_MODE_FIXED;
    tj->weight = 1.0;
    tj->strength_factor = 1.0;
}

int scnc_suit(const eva_scenario *s, const eva_joint_cfg *j, suit_joint *out)
{
    int emu = 0, user;
    memset(out, 0, sizeof *out);
    if (s->suit_model == EVA_SUIT_NONE)
        return 0;
    if (s->suit_model == EVA_SUIT_EMU && suit_emu(j->name, s->suit_pressure, out) >= 0)
        emu = 1;
    if (j->has_suit_stiffness)
        out->stiffness = j->suit_stiffness;
    if (j->has_suit_neutral)
        out->neutral = j->suit_neutral * TXT_DEG;
    if (j->has_suit_hysteresis)
        out->hysteresis = j->suit_hysteresis;
    user = j->has_suit_stiffness + j->has_suit_neutral + j->has_suit_hysteresis;
    return emu ? (user < 3 ? 2 : 1) : user ? 1 : 0;
}

/* The suit on joint j (scnc_suit); sets has_suit and suit_uncalibrated. */
static void task_suit(eva_task_joint *tj, const eva_scenario *s, const eva_joint_cfg *j)
{
    int how = scnc_suit(s, j, &tj->suit);
    tj->has_suit = how > 0;
    tj->suit_uncalibrated = how == 2;
}

static eva_src_pos at(int line, int col)
{
    eva_src_pos p = {line, col};
    return p;
}

void scnc_joint(eva_task_joint *tj, const eva_scenario *s, int index, double side)
{
    const eva_joint_cfg *j = &s->joint[index];
    memset(tj, 0, sizeof *tj);
    snprintf(tj->name, sizeof tj->name, "%s", j->name);
    tj->scn_joint = index;
    tj->mode = j->mode;
    tj->start = j->start * TXT_DEG;
    tj->rest = (j->has_rest ? j->rest : j->start) * TXT_DEG;
    tj->stiffness = side * j->stiffness;
    tj->damping = side * j->damping;
    tj->weight = j->weight > 0.0 ? j->weight : 1.0;
    tj->has_angle_limits = j->has_angle_limits;
    tj->angle_limits[0] = j->angle_limits[0] * TXT_DEG;
    tj->angle_limits[1] = j->angle_limits[1] * TXT_DEG;
    tj->has_torque_limits = j->has_torque_limits;
    tj->torque_limits[0] = side * j->torque_limits[0];
    tj->torque_limits[1] = side * j->torque_limits[1];
    tj->strength = j->strength;
    tj->strength_factor = j->has_strength_factor ? j->strength_factor : 1.0;
    task_suit(tj, s, j);
    tj->suit.stiffness *= side; /* on the model, like the spring */
    tj->suit.hysteresis *= side;
    tj->own_suit_stiffness = j->has_suit_stiffness;
    tj->own_suit_hysteresis = j->has_suit_hysteresis;
    tj->line = j->line;
    tj->mode_at = at(j->mode_line, j->mode_col);
    tj->stiffness_at = at(j->stiffness_line, j->stiffness_col);
    tj->damping_at = at(j->damping_line, j->damping_col);
    tj->suit_stiffness_at = at(j->suit_stiffness_line, j->suit_stiffness_col);
    tj->suit_hysteresis_at = at(j->suit_hysteresis_line, j->suit_hysteresis_col);
}

/* Stage: every coordinate's joint, matched by body. */
int scn_compile_joints(const eva_scenario *s, const eva_model *m, eva_task *t, eva_diag *d)
{
    double side = s->bilateral ? 2.0 : 1.0;
    int r, i;
    t->nq = m->nq;
    t->bilateral = s->bilateral;
    t->torque_scale = 1.0 / side;
    for (r = 0; r < m->nq; r++)
        t->joint[r].scn_joint = -1;
    for (i = 0; i < s->njoint; i++) {
        const eva_joint_cfg *j = &s->joint[i];
        const char *body = j->body[0] ? j->body : j->name;
        int k = eva_model_find_body(m, body);
        if (k < 0 || m->body[k].q < 0)
            return eva_diag_set(d, s->path, j->line, j->line ? 1 : 0,
                                "joint '%s': body '%s' has no pin joint in the model", j->name,
                                body);
        scnc_joint(&t->joint[m->body[k].q], s, i, side);
    }
    for (r = 0; r < m->nq; r++)
        if (t->joint[r].scn_joint < 0)
            implicit_joint(&t->joint[r], s, m, r);
    return 0;
}

int scn_task_pin_key(const eva_task *t, const char *key)
{
    const char *nm = key + 6, *dot;
    int r;
    if (strncmp(key, "joint.", 6) != 0 || !(dot = strchr(nm, '.')))
        return 0;
    for (r = 0; r < t->nq; r++)
        if (t->joint[r].scn_joint < 0 && strlen(t->joint[r].name) == (size_t)(dot - nm) &&
            strncmp(t->joint[r].name, nm, (size_t)(dot - nm)) == 0)
            return 1;
    return 0;
}

/* Stage: the path in SI. The centre angle is converted as the circle always
 * was (angle * pi / 180), so runs keep their last bits. */
int scn_compile_path(const eva_scenario *s, eva_task *t, eva_diag *d)
{
    t->is_path = s->traj.shape == EVA_SHAPE_PATH;
    t->circle.radius = s->traj.radius;
    t->circle.period = s->traj.period;
    t->circle.revolutions = s->traj.revolutions;
    t->circle.sign = s->traj.direction == EVA_DIR_CW ? -1.0 : 1.0;
    t->circle.center_angle = s->traj.center_angle * M_PI / 180.0;
    t->circle.ramp = s->traj.ramp;
    t->nseg = 0;
    if (!t->is_path)
        return 0;
    if (scn_path_check(s, d) != 0)
        return -1;
    t->nseg = scn_path_segments(s, t->seg);
    return 0;
}

void scnc_settings(const eva_scenario *s, eva_task *t)
{
    t->bilateral = s->bilateral;
    t->torque_scale = 1.0 / (s->bilateral ? 2.0 : 1.0);
    t->step = s->step;
    t->rtol = s->rtol;
    t->atol = s->atol;
    t->suit_model = s->suit_model;
    t->suit_pressure = s->suit_pressure;
    t->angle_tol = s->check.angle_tolerance * TXT_DEG;
    t->torque_tol = s->check.torque_tolerance / t->torque_scale;
    t->failure_window = s->check.failure_window;
    snprintf(t->file, sizeof t->file, "%s", s->path);
    t->revolutions_at = at(s->revolutions_line, s->revolutions_col);
    t->step_at = at(s->step_line, s->step_col);
    t->suit_pressure_at = at(s->suit_pressure_line, s->suit_pressure_col);
}

int scnc_coord_of(const eva_task *t, int index)
{
    int r;
    for (r = 0; r < t->nq; r++)
        if (t->joint[r].scn_joint == index)
            return r;
    return -1;
}

/* Stage: strength the joints have: strength = anderson2007 only where
 * Anderson et al. 2007 has data (what only the combination of keys can
 * tell). The joints in file order. */
static int check_strength(const eva_task *t, eva_diag *d)
{
    int i, r;
    for (i = 0; (r = scnc_coord_of(t, i)) >= 0; i++) {
        const eva_task_joint *j = &t->joint[r];
        if (j->strength == EVA_STRENGTH_ANDERSON2007 && strength_find(j->name) < 0)
            return eva_diag_set(d, t->file, j->line, 0,
                                "joint.%s.strength = anderson2007: Anderson et al. 2007 has "
                                "data for the joints named hip, knee and ankle only (use "
                                "strength = table with torque_limits)",
                                j->name);
    }
    return 0;
}

int scn_compile(const eva_scenario *s, const eva_model *m, eva_task *t, eva_diag *d)
{
    /* Stage 1: the endpoint, the joints on the model's coordinates, the
     * path in SI. */
    memset(t, 0, sizeof *t);
    t->endpoint = eva_model_find_body(m, s->endpoint);
    if (t->endpoint < 0)
        return eva_diag_set(d, s->path, 0, 0, "model.endpoint '%s' is not a body of the model",
                            s->endpoint);
    if (scn_compile_joints(s, m, t, d) != 0 || scn_compile_path(s, t, d) != 0)
        return -1;
    /* Stage 2: step, tolerances, suit, checks; the file and key positions
     * for messages. */
    scnc_settings(s, t);
    /* Stage 3: refuse what cannot be simulated at all (bad input): strength
     * data a joint lacks, springs the solver cannot represent. */
    if (check_strength(t, d) != 0 || scn_check_springs(t, d) != 0)
        return -1;
    return 0;
}

/* muscle.h — what the astronaut's muscles supply once the suit is counted
 * (SPEC §11): the glue between the compiled task's suit and strength
 * (task.h, from the [suit] and joint keys) and the pure suit.h /
 * strength.h / effort.h modules.
 *
 * For every sample and joint (per side, like the torques):
 *   suit     = -k*(q - neutral) - tau_h*tanh(qdot/omega0)   (suit.h)
 *   muscle   = torque - suit
 *   strength = the strength the joint has at that angle and rate, in each
 *              direction: torque_limits (strength = table) or Anderson et
 *              al. 2007 (strength = anderson2007), times strength_factor.
 * On a compliant joint the reported torque already holds the suit (it acts
 * in the dynamics with the spring-damper), so its muscle torque is the
 * spring-damper's: the legs' passive stiffness stands for the astronaut.
 */
#ifndef EVA_MUSCLE_H
#define EVA_MUSCLE_H

#include <stddef.h>
#include <stdio.h>
#include "model.h"
#include "sim.h"
#include "task.h"
#include "strength.h"
#include "suit.h"

/* 1 when any joint's suit torque uses uncalibrated emu values: every output
 * then prints SUIT_UNCALIBRATED_NOTE. */
int musc_uncalibrated(const eva_task *t);

/* The suit on coordinate i per side (N*m/rad, rad, N*m), as outputs show it
 * (the task holds it on the model). */
void musc_suit_side(const eva_task *t, int i, suit_joint *out);

/* Mass (kg), stature (m) and sex Anderson's strength is scaled with: the
 * model's crew when [crew] built it, else crew_default() (the 1.78 m, 80 kg
 * male the shipped astronaut.sd was built for). */
void musc_crew(const eva_model *m, double *mass, double *stature, strength_sex *sex);

/* Strength of coordinate i at angle q (rad) and rate qd (rad/s), N*m per
 * side: *lo <= 0 for negative torque, *hi >= 0 for positive; returns 0 and
 * NaNs where the joint has no strength data (either direction missing). */
int musc_strength(const eva_model *m, const eva_task *t, int i, double q, double qd,
                  double *lo, double *hi);

/* What a sample's suit, muscle and strength take from the task and the
 * model, read once (musc_prepare) instead of at every sample. */
typedef struct {
    int nq;                          /* joints of a sample (the result's, at most EVA_MAX_BODIES) */
    suit_joint suit[EVA_MAX_BODIES]; /* the suit per side (musc_suit_side), suited joints */
    int suited[EVA_MAX_BODIES];      /* the joints the suit acts on, nsuited of them */
    int nsuited;                     /* entries of suited[] */
    int anderson[EVA_MAX_BODIES];    /* strength_joint of anderson2007, -1: the band below */
    int by_angle[EVA_MAX_BODIES];    /* the joints with anderson >= 0, nanderson of them */
    int nanderson;                   /* entries of by_angle[] */
    double factor[EVA_MAX_BODIES];   /* strength_factor of anderson2007 joints */
    double lo[EVA_MAX_BODIES];       /* N*m per side (<= 0), the constant band; NaN: none */
    double hi[EVA_MAX_BODIES];       /* N*m per side (>= 0) */
    double mass, stature;            /* kg, m: the crew Anderson is scaled to (musc_crew) */
    strength_sex sex;                /* its sex */
} musc_plan;

/* The plan for results of nq joints of task t on model m (joints past
 * the task's have no suit and no strength data). */
void musc_prepare(musc_plan *p, const eva_model *m, const eva_task *t, int nq);

/* Fill sample k's r->suit, r->muscle, r->strength_lo and r->strength_hi
 * from its angles, rates and torques, the same numbers musc_strength and
 * musc_suit_side give (sim_store calls it as it stores the sample, while
 * the sample is in the cache). */
void musc_sample(const musc_plan *p, eva_result *r, long k);

/* musc_sample for every stored sample of r. */
void musc_fill(const eva_model *m, const eva_task *t, eva_result *r);

/* Per cent of strength the muscle torque uses at sample k of joint i; NaN
 * when there is no strength data. */
double musc_strength_pct(const eva_result *r, int k, int i);

#endif

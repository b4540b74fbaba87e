/* effort.h — cumulative load on a joint from its muscle-torque time series
 * (SPEC §11): work, impulse, RMS, time near strength, endurance index.
 * Pure maths over sample arrays; nothing of scenarios. (`load.h` is the
 * scenario loading sequence, hence the name.)
 *
 * Integrals are trapezoidal over the samples, so they are exact for
 * piecewise-linear signals and the sum of positive and negative work equals
 * the trapezoid of muscle*qdot that anyone can recompute from the CSV.
 *
 * Endurance index (an estimate): D = integral dt / ET(f(t)) with
 * f = |muscle| / strength and Frey-Law & Avin 2010 (Ergonomics 53:109,
 * Table 2) ET = b0 * f^b1 seconds. D >= 1 says the load, held that way,
 * would reach the typical endurance time. Their fitted data lie mostly
 * above f = 0.25 and the prediction intervals are wide (29-47 %).
 */
#ifndef EVA_EFFORT_H
#define EVA_EFFORT_H

/* One row of Frey-Law & Avin 2010, Table 2. */
typedef struct {
    const char *region;  /* "ankle", "knee", "trunk", "shoulder", "elbow", "general" */
    double b0;           /* s, ET at f = 1 */
    double b1;           /* power of f (negative) */
} effort_et;

/* Row for an evadyn joint name: ankle, knee, hip (trunk row), shoulder,
 * elbow; every other joint (wrist included) takes the general row. */
const effort_et *effort_et_for(const char *joint);

/* Endurance time, s, at fraction f of strength (HUGE_VAL at f <= 0). */
double effort_endurance_time(const effort_et *e, double f);

/* Load measures of one joint, per side like its torques. */
typedef struct {
    double work_pos;       /* J, integral of max(muscle*qdot, 0) */
    double work_neg;       /* J (<= 0), integral of min(muscle*qdot, 0) */
    double impulse;        /* N*m*s, integral of |muscle| */
    double rms;            /* N*m, sqrt(integral muscle^2 / duration) */
    int has_strength;      /* 1 when every sample had strength data */
    double peak_pct;       /* % of strength, largest |muscle|/strength */
    double above_half_s;   /* s, time with |muscle| > 50 % of strength */
    double endurance;      /* D, dimensionless estimate (NaN without strength) */
    int endurance_flag;    /* 1 when D >= 1 */
} effort_joint;

/* Measures over n samples at times t[0..n-1] (s). For sample i the joint's
 * rate is qd[i*stride] (rad/s), its muscle torque muscle[i*stride] (N*m),
 * and its strength lo[i*sstride] <= 0 for negative torque, hi[i*sstride]
 * >= 0 for positive (N*m; NaN where there is none; sstride 0 for constant
 * limits; lo and hi may be NULL: no data). The strength in the muscle
 * torque's direction is what counts. */
void effort_compute(const double *t, int n, const double *qd, const double *muscle, int stride,
                    const double *lo, const double *hi, int sstride, const effort_et *et,
                    effort_joint *out);

/* The same measures sample by sample (effort_compute is begin, add for
 * each sample in time order, end; the same operations in the same order):
 * for a caller reading many joints' samples in one pass. */
typedef struct {
    const effort_et *et;   /* the joint's endurance row */
    effort_joint out;      /* the integrals so far (J, N*m*s, s, D; above_half_s and
                            * endurance only while `have`) */
    int have;              /* 1 while every sample had strength data */
    long n;                /* samples added */
    double peak;           /* largest fraction of strength so far */
    double sq;             /* N^2*m^2*s, integral of muscle^2 so far */
    double t_first, t_prev; /* s, first and last sample times */
    double m_first;        /* N*m, the first sample's muscle torque */
    double p0, a0, s0, h0, r0; /* the last sample's power (W), |muscle| (N*m),
                            * muscle^2 (N^2*m^2), above-half flag, 1/ET (1/s) */
} effort_acc;

/* Start; strength 0 when the joint has no strength data at all. */
void effort_begin(effort_acc *a, const effort_et *et, int strength);

/* One sample at time t (s): rate qd (rad/s), muscle torque m (N*m),
 * strength lo <= 0 and hi >= 0 (N*m, NaN: none). */
void effort_add(effort_acc *a, double t, double qd, double m, double lo, double hi);

/* effort_add for n samples in time order, with effort_compute's arrays
 * and strides (lo and hi NULL: no strength data): the same measures to
 * the bit as n calls of effort_add (each integral's operations in the
 * same order; the endurance powers taken a chunk at a time before the
 * integrals; once a sample lacks strength data, the time above half and
 * the endurance index, NaN at the end, are no longer summed), without a
 * call per sample. Samples may come block by block. */
void effort_add_samples(effort_acc *a, const double *t, int n, const double *qd,
                        const double *muscle, int stride, const double *lo, const double *hi,
                        int sstride);

/* The measures of the samples added. */
void effort_end(const effort_acc *a, effort_joint *out);

#endif

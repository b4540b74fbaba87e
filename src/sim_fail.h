/* sim_fail.h — the failure vocabulary of a run: what went wrong (one kind
 * per cause), the outcome of a run attempt, and the one sentence that
 * tells a user "failed at t (joint): reason" in every front end.
 *
 * A kind names the cause; the result keeps the detail text beside it
 * (fail_reason), since some messages carry numbers (the reach check's
 * segment and distance, CVODE's flag). Adding a kind: HACKING.md,
 * "Adding a failure kind". */
#ifndef EVA_SIM_FAIL_H
#define EVA_SIM_FAIL_H

#include <stddef.h>

typedef enum {
    SIM_FAIL_NONE = 0,       /* the run did not fail */
    SIM_FAIL_OUT_OF_REACH,   /* the target leaves the arm's reach (reach check or IK) */
    SIM_FAIL_SINGULAR,       /* the arm is (or nears) a singular posture */
    SIM_FAIL_NO_CONVERGENCE, /* Newton's inverse kinematics did not converge */
    SIM_FAIL_DRIFT,          /* the redundant arm drifted off the path */
    SIM_FAIL_INTEGRATOR,     /* CVODE gave up (error test, convergence, ...) */
    SIM_FAIL_STEPS,          /* the run's integrator step budget is spent */
    SIM_FAIL_OVERFLOW,       /* joint values or the endpoint pose overflow */
    SIM_FAIL_SETUP,          /* the integrator could not be set up (memory, SUNDIALS) */
    SIM_FAIL_STOPPED,        /* stopped by the caller (interrupt, stop callback) */
    SIM_FAIL_EARLY,          /* fewer samples than planned, no cause recorded */
    SIM_NFAIL
} sim_fail_kind;

/* Short name of a kind: "out of reach", "singular", ... ("none"). */
const char *sim_fail_kind_name(sim_fail_kind k);

/* Default reason text of a kind when a run records no detail. */
const char *sim_fail_kind_text(sim_fail_kind k);

/* Outcome of a run attempt: sim_run_task's return, the session's last run and a
 * sweep cell. The values of OK, FAILED and INVALID are sim_run_task's 0, 1 and
 * -1 as before; a sweep adds EXCEEDED and AT_LIMIT from the summary. */
typedef enum {
    EVA_OUTCOME_INVALID = -1, /* could not run: bad input (diag says why) */
    EVA_OUTCOME_OK = 0,       /* ran to the end (within limits, where limits are judged) */
    EVA_OUTCOME_FAILED = 1,   /* stopped early (numerical trouble); partial samples kept */
    EVA_OUTCOME_EXCEEDED = 2, /* ran to the end, some limit exceeded */
    EVA_OUTCOME_AT_LIMIT = 3, /* ran to the end within limits, some joint at one */
    EVA_OUTCOME_NONE = 4      /* not run yet */
} eva_outcome;

/* Shapes of the failure sentence (each front end keeps its own). */
typedef enum {
    SIM_FAIL_TEXT_TRAILING, /* "LEAD at t = T s: REASON (joint J)" */
    SIM_FAIL_TEXT_PAREN,    /* "LEAD at t=T s (J): REASON" */
    SIM_FAIL_TEXT_OF,       /* "LEAD at t = T s of END s, joint J: REASON" */
    SIM_FAIL_TEXT_REASON    /* "REASON (joint J)", no time */
} sim_fail_style;

typedef struct {
    sim_fail_style style;
    const char *lead;   /* words before " at t", "" or NULL for none ("at t" then) */
    int digits;         /* significant digits of the times (%g is 6) */
    double t;           /* s, time of the failure */
    double end;         /* s, planned end of the run (SIM_FAIL_TEXT_OF only) */
    const char *joint;  /* joint name, NULL when the failure names none */
    sim_fail_kind kind; /* cause; its text stands in when reason is empty */
    const char *reason; /* detail text, may be NULL or "" */
} sim_fail_msg;

/* The one failure sentence, into buf (always terminated when n > 0).
 * Returns the length it needed, as snprintf. */
int sim_fail_text(char *buf, size_t n, const sim_fail_msg *f);

#endif

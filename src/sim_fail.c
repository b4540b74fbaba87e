/* sim_fail.c — names, default texts and the one sentence of a run's
 * failure (see sim_fail.h). */
#include "sim_fail.h"

#include <stdio.h>

static const struct {
    const char *name; /* short name, for lists and tests */
    const char *text; /* default reason */
} fail_kinds[SIM_NFAIL] = {
    [SIM_FAIL_NONE] = {"none", "no failure"},
    [SIM_FAIL_OUT_OF_REACH] = {"out of reach", "target out of reach"},
    [SIM_FAIL_SINGULAR] = {"singular", "singular arm"},
    [SIM_FAIL_NO_CONVERGENCE] = {"no convergence", "inverse kinematics did not converge"},
    [SIM_FAIL_DRIFT] = {"drift", "the redundant arm drifted off the path"},
    [SIM_FAIL_INTEGRATOR] = {"integrator", "integrator failure"},
    [SIM_FAIL_STEPS] = {"steps", "integrator failure: step budget spent"},
    [SIM_FAIL_OVERFLOW] = {"overflow", "joint values overflow"},
    [SIM_FAIL_SETUP] = {"setup", "cannot set up the CVODE integrator"},
    [SIM_FAIL_STOPPED] = {"stopped", "stopped before the end (interrupted)"},
    [SIM_FAIL_EARLY] = {"early", "run stopped early"},
};

const char *sim_fail_kind_name(sim_fail_kind k)
{
    return k >= 0 && k < SIM_NFAIL ? fail_kinds[k].name : "?";
}

const char *sim_fail_kind_text(sim_fail_kind k)
{
    return k >= 0 && k < SIM_NFAIL ? fail_kinds[k].text : "simulation failed";
}

int sim_fail_text(char *buf, size_t n, const sim_fail_msg *f)
{
    const char *lead = f->lead ? f->lead : "";
    const char *sp = lead[0] ? " " : "";
    const char *why = f->reason && f->reason[0] ? f->reason
                      : f->kind != SIM_FAIL_NONE ? sim_fail_kind_text(f->kind)
                                                 : "simulation failed";
    const char *j = f->joint;
    int d = f->digits;
    switch (f->style) {
    case SIM_FAIL_TEXT_PAREN:
        return snprintf(buf, n, "%s%sat t=%.*g s%s%s%s: %s", lead, sp, d, f->t, j ? " (" : "",
                        j ? j : "", j ? ")" : "", why);
    case SIM_FAIL_TEXT_OF:
        return snprintf(buf, n, "%s%sat t = %.*g s of %.*g s%s%s: %s", lead, sp, d, f->t, d,
                        f->end, j ? ", joint " : "", j ? j : "", why);
    case SIM_FAIL_TEXT_REASON:
        return snprintf(buf, n, "%s%s%s%s", why, j ? " (joint " : "", j ? j : "", j ? ")" : "");
    case SIM_FAIL_TEXT_TRAILING:
    default:
        return snprintf(buf, n, "%s%sat t = %.*g s: %s%s%s%s", lead, sp, d, f->t, why,
                        j ? " (joint " : "", j ? j : "", j ? ")" : "");
    }
}

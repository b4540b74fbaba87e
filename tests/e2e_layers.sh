#!/bin/sh
# End-to-end: the pure maths modules know nothing of scenarios or the
# terminal (HACKING.md, Layout). For each one, every header its .c pulls in
# (cc -MM, so includes of includes count) is checked against the modules
# above it: the scenario and its compiled task, runs, the session, outputs,
# the front ends and curses. Outside a tree with sources there is nothing
# to check.
. "$(dirname "$0")/lib_e2e.sh"
top=$(cd "$here/.." && pwd)
cc=${CC:-cc}
if [ ! -f "$top/src/path.c" ] || ! command -v "$cc" >/dev/null 2>&1; then
    echo "SKIP no sources or no compiler"
    exit 0
fi
pure="path trajectory reach kinematics dynamics ik suit strength effort crew"
above="scenario.h scenario_impl.h task.h sim.h sim_impl.h session.h summary.h report.h inputs.h
sweep.h load.h muscle.h explorer.h cli.h curses.h ncurses.h"
for m in $pure; do
    deps=$("$cc" -MM -I"$top/src" "$top/src/$m.c" 2>/dev/null | tr -s ' \\\n' '\n\n\n' | sed 's|.*/||')
    if [ -z "$deps" ]; then
        bad "$m.c: cc -MM failed"
        continue
    fi
    found=""
    for h in $above; do
        printf '%s\n' "$deps" | grep -qx "$h" && found="$found $h"
    done
    if [ -z "$found" ]; then ok "$m.c includes nothing of the scenario, runs or terminal"; else bad "$m.c includes$found"; fi
done
e2e_end e2e_layers

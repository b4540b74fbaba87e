#!/bin/sh
# End-to-end: the pure maths modules know nothing of scenarios or the
# terminal (HACKING.md, Layout). For each one, every header its .c pulls in
# (cc -MM, so includes of includes count) is checked against the modules
# above it: the scenario and its compiled task, runs, the session, outputs,
# the front ends and curses. Outside a tree with sources there is nothing
# to check. Then the run and output side: the engine headers and sources
# (sim, summary, muscle, the inputs record, the reports) read the compiled
# task and need nothing of the scenario layer (HACKING.md, "The compiled
# task"): only the front ends, the session, the sweep and the loader do.
. "$(dirname "$0")/lib_e2e.sh"
top=$(cd "$here/.." && pwd)
cc=${CC:-cc}
if [ ! -f "$top/src/path.c" ] || ! command -v "$cc" >/dev/null 2>&1; then
    echo "SKIP no sources or no compiler"
    exit 0
fi
pure="path trajectory reach kinematics dynamics ik suit strength effort crew"
above="scenario.h scenario_impl.h path_cfg.h task.h sim.h sim_impl.h session.h summary.h report.h inputs.h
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
scn="scenario.h scenario_impl.h load.h session.h sweep.h"
engine="task.h sim.h sim_impl.h sim_fail.h summary.h muscle.h inputs.h sim.c sim_integrate.c
sim_fail.c summary.c muscle.c $(cd "$top/src" && echo report*.h report*.c)"
for f in $engine; do
    case $f in
    *.h) deps=$(printf '#include "%s"\n' "$f" | "$cc" -MM -I"$top/src" -x c - 2>/dev/null) ;;
    *) deps=$("$cc" -MM -I"$top/src" "$top/src/$f" 2>/dev/null) ;;
    esac
    deps=$(printf '%s\n' "$deps" | tr -s ' \\\n' '\n\n\n' | sed 's|.*/||')
    if [ -z "$deps" ]; then
        bad "$f: cc -MM failed"
        continue
    fi
    found=""
    for h in $scn; do
        printf '%s\n' "$deps" | grep -qx "$h" && found="$found $h"
    done
    if [ -z "$found" ]; then ok "$f needs nothing of the scenario layer"; else bad "$f includes$found"; fi
done
e2e_end e2e_layers

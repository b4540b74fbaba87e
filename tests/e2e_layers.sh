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
# The headers FILE (a source or a header of src/) pulls in, one a line.
deps_of() {
    case $1 in
    *.h) printf '#include "%s"\n' "$1" | "$cc" -MM -I"$top/src" -x c - 2>/dev/null ;;
    *) "$cc" -MM -I"$top/src" "$top/src/$1" 2>/dev/null ;;
    esac | tr -s ' \\\n' '\n\n\n' | sed 's|.*/||'
}

# ok "FILE WHAT" when FILE pulls in none of the headers in $2.
none_of() {
    deps=$(deps_of "$1")
    if [ -z "$deps" ]; then
        bad "$1: cc -MM failed"
        return
    fi
    found=""
    for h in $2; do
        printf '%s\n' "$deps" | grep -qx "$h" && found="$found $h"
    done
    if [ -z "$found" ]; then ok "$1 $3"; else bad "$1 includes$found"; fi
}

pure="path trajectory reach kinematics dynamics ik suit strength effort crew"
above="scenario.h scenario_impl.h path_cfg.h task.h sim.h sim_impl.h session.h summary.h report.h inputs.h
sweep.h load.h muscle.h explorer.h cli.h curses.h ncurses.h"
for m in $pure; do
    none_of "$m.c" "$above" "includes nothing of the scenario, runs or terminal"
done
scn="scenario.h scenario_impl.h load.h session.h sweep.h"
engine="task.h sim.h sim_impl.h sim_fail.h summary.h muscle.h inputs.h sim.c sim_integrate.c
sim_fail.c summary.c muscle.c $(cd "$top/src" && echo report*.h report*.c)"
for f in $engine; do
    none_of "$f" "$scn" "needs nothing of the scenario layer"
done
e2e_end e2e_layers

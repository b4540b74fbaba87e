#!/bin/sh
# End-to-end: the golden runs and a few hostile ones are clean under
# valgrind (no invalid access, no use of uninitialised values, no leak).
# Skipped when valgrind is missing, and for sanitizer builds
# (EVADYN_SANITIZE=1, set by `make sanitize`), which check the same and
# cannot run under valgrind.
. "$(dirname "$0")/lib_e2e.sh"
if [ "${EVADYN_SANITIZE:-}" = 1 ]; then
    echo "SKIP sanitizer build ($EVADYN): ASan/UBSan check it instead"
    exit 0
fi
if ! command -v valgrind >/dev/null 2>&1; then
    echo "SKIP valgrind is not installed"
    exit 0
fi

# vg NAME EXPECTED_STATUS ARGS...: valgrind exits 9 on any error or leak.
vg() {
    name=$1 want=$2
    shift 2
    valgrind -q --error-exitcode=9 --leak-check=full --errors-for-leak-kinds=definite,possible \
        "$EVADYN" "$@" >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    if [ $rc -eq "$want" ]; then
        ok "$name"
    else
        bad "$name: exit $rc, expected $want"
        sed 's/^/    /' "$tmp/stderr" | head -40
    fi
}

vg "sts63-fixed --json" 0 run ../presets/sts63-fixed.eva --json /dev/null
vg "sts63-compliant --json" 0 run ../presets/sts63-compliant.eva --json /dev/null
vg "every output of a run" 0 run ../presets/sts63-fixed.eva --set output.step=0.1 --table \
    --csv "$tmp/o.csv" --json "$tmp/o.json" --gnuplot "$tmp/o.gp" --mot "$tmp/o.mot" --sto "$tmp/o.sto"
vg "out of reach (exit 3, partial result)" 3 run ../presets/sts63-fixed.eva \
    --set trajectory.radius=1.5 --csv "$tmp/p.csv"
vg "bad --set (exit 2)" 2 run ../presets/sts63-fixed.eva --set trajectory.radius=nan
vg "model listing" 0 model ../presets/astronaut.sd
printf 'body = a inb = $ground joint = slider mass = 1\n' >"$tmp/bad.sd"
vg "bad model (exit 2)" 2 model "$tmp/bad.sd"
printf 'load ../presets/sts63-fixed.eva\nset output.step 0.1\nrun\nset trajectory.radius 0.1\nundo\nredo\ntable\nsave %s/s.eva\n' \
    "$tmp" >"$tmp/script"
vg "scripted session" 0 script "$tmp/script"

e2e_end e2e_valgrind

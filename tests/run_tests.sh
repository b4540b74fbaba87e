#!/bin/sh
# Run the cmocka unit test binaries and the end-to-end scripts; print one
# closing line "N passed, N failed". Exit 1 when anything failed.
#   usage: tests/run_tests.sh BUILD/tests [NAME...]   (EVADYN= path of the binary)
# Without NAME every test_* binary and e2e_*.sh script runs. A NAME that is
# a test's name (test_report, e2e_run) runs that one; any other NAME is a
# pattern matched anywhere in the names (sweep: test_sweep, test_cli_sweep,
# e2e_sweep, ...; 'e2e_*': every script). `make test T="NAME..."` passes them.
dir=${1:-build/tests}
[ $# -gt 0 ] && shift
here=$(cd "$(dirname "$0")" && pwd)
: "${EVADYN:=$here/../evadyn}"
export EVADYN

# Every test, one "name path kind" a line.
all_tests() {
    for t in "$dir"/test_*; do
        [ -x "$t" ] && echo "$(basename "$t") $t bin"
    done
    for t in "$here"/e2e_*.sh; do
        [ -f "$t" ] && echo "$(basename "$t" .sh) $t sh"
    done
}

# The tests NAMEs select (all without NAME), in the order of all_tests.
selected() {
    all_tests | while read -r name path kind; do
        [ $# -eq 0 ] && { echo "$name $path $kind"; continue; }
        for want in "$@"; do
            if all_tests | awk -v w="$want" '$1 == w { f = 1 } END { exit !f }'; then
                [ "$name" = "$want" ] || continue
            else
                # shellcheck disable=SC2254
                case $name in *$want*) ;; *) continue ;; esac
            fi
            echo "$name $path $kind"
            break
        done
    done
}

list=$(selected "$@")
if [ -z "$list" ]; then
    echo "run_tests: no test matches:$(printf ' %s' "$@")"
    echo "0 passed, 1 failed"
    exit 1
fi
pass=0
fail=0
failed=""
while read -r name path kind; do
    if [ "$kind" = bin ]; then
        (cd "$here" && "$path") </dev/null >"$dir/$name.log" 2>&1
    else
        (cd "$here" && sh "$path") </dev/null >"$dir/$name.log" 2>&1
    fi
    if [ $? -eq 0 ]; then
        pass=$((pass + 1)); echo "PASS $name"
    else
        fail=$((fail + 1)); failed="$failed $name"; echo "FAIL $name"; cat "$dir/$name.log"
    fi
done <<EOT
$list
EOT
[ -n "$failed" ] && echo "failed:$failed"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

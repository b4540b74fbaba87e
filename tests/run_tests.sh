#!/bin/sh
# Run every cmocka unit test binary and every end-to-end script; print one
# closing line "N passed, N failed". Exit 1 when anything failed.
#   usage: tests/run_tests.sh BUILD/tests      (EVADYN= path of the binary)
dir=${1:-build/tests}
here=$(cd "$(dirname "$0")" && pwd)
: "${EVADYN:=$here/../evadyn}"
export EVADYN
pass=0
fail=0
failed=""
for t in "$dir"/test_*; do
    [ -x "$t" ] || continue
    name=$(basename "$t")
    if (cd "$here" && "$t") >"$dir/$name.log" 2>&1; then
        pass=$((pass + 1)); echo "PASS $name"
    else
        fail=$((fail + 1)); failed="$failed $name"; echo "FAIL $name"; cat "$dir/$name.log"
    fi
done
for t in "$here"/e2e_*.sh; do
    [ -f "$t" ] || continue
    name=$(basename "$t" .sh)
    if (cd "$here" && sh "$t") >"$dir/$name.log" 2>&1; then
        pass=$((pass + 1)); echo "PASS $name"
    else
        fail=$((fail + 1)); failed="$failed $name"; echo "FAIL $name"; cat "$dir/$name.log"
    fi
done
[ -n "$failed" ] && echo "failed:$failed"
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]

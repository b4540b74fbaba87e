#!/bin/sh
# The documentation matches the code: every option that `evadyn --help`
# lists and every command appears in the man page and the README.
. "$(dirname "$0")/lib_e2e.sh"
man=../man/evadyn.1
opts=$("$EVADYN" --help | grep -o -- '--[a-z][a-z-]*' | sort -u)
[ -n "$opts" ] || { echo "FAIL no options in --help"; exit 1; }
for o in $opts; do
    esc=$(printf '%s' "$o" | sed 's/-/\\\\-/g')
    if grep -q -- "$esc" "$man"; then echo "ok   man: $o"; else echo "FAIL man lacks $o"; fails=$((fails + 1)); fi
done
for c in run script model sweep compare; do
    if grep -q "^\.B evadyn $c" "$man" || grep -q "^\.BI \"$c " "$man"; then echo "ok   man: command $c"
    else echo "FAIL man lacks command $c"; fails=$((fails + 1)); fi
    if "$EVADYN" --help | grep -q "evadyn $c"; then echo "ok   --help: command $c"
    else echo "FAIL --help lacks command $c"; fails=$((fails + 1)); fi
done
# README opens with the two commands
if sed -n '1,6p' ../README.md | grep -q '^make run' && sed -n '1,6p' ../README.md | grep -q '^make test'; then
    echo "ok   README opens with make run / make test"
else
    echo "FAIL README does not open with make run and make test"; fails=$((fails + 1))
fi
# the scripted-session commands the code accepts are documented
for c in load set get run table csv json mot sto report gnuplot save undo redo help; do
    if grep -q "^\.B[IR]* *\"*$c\b" "$man" || grep -q "^\.BR $c " "$man" || grep -q " $c \"" "$man" || grep -q "\.BR .*\b$c\b" "$man"; then
        echo "ok   man: script command $c"
    else
        echo "FAIL man lacks script command $c"; fails=$((fails + 1))
    fi
done
e2e_end e2e_docs

#!/bin/sh
# End-to-end: `evadyn script FILE|-` — scripted sessions from a file and from
# standard input, their outputs, error lines and exit status (SPEC §7).
. "$(dirname "$0")/lib_e2e.sh"

# --- a session on standard input: set, get, run, table, exports
"$EVADYN" script - >"$tmp/out" 2>"$tmp/err" <<EOF
# comments and blank lines are ignored

load ../presets/sts63-fixed.eva
get trajectory.radius
set trajectory.radius 0.05
set trajectory.period=12
get trajectory.radius
get trajectory.period
run
table
csv $tmp/s.csv
json $tmp/s.json
gnuplot $tmp/s.gp
save $tmp/s.eva
undo
get trajectory.period
redo
get trajectory.period
EOF
rc=$?
check "stdin: exit 0" "[ $rc -eq 0 ]"
check "stdin: nothing on stderr" "[ ! -s '$tmp/err' ]"
check "stdin: get before set" "grep -qx 'trajectory.radius = 0.15' '$tmp/out'"
check "stdin: get after set" "grep -qx 'trajectory.radius = 0.05' '$tmp/out'"
check "stdin: KEY=VALUE form" "grep -qx 'trajectory.period = 12' '$tmp/out'"
check "stdin: run status line" "grep -q '^run: ok, 1201 samples' '$tmp/out'"
check "stdin: table rows" "grep -q '^wrist ' '$tmp/out' && grep -q '^ankle ' '$tmp/out'"
check "stdin: undo restores period 10" "grep -qx 'trajectory.period = 10' '$tmp/out'"
check "stdin: redo gives period 12 again" \
    "[ \"\$(grep -c '^trajectory.period = 12\$' '$tmp/out')\" -eq 2 ]"
check "stdin: csv header" "head -n 1 '$tmp/s.csv' | grep -q '^t_s,ankle_angle_deg,'"
check "stdin: csv rows (12 s at 0.01 s + header)" "[ \$(wc -l < '$tmp/s.csv') -eq 1202 ]"
check "stdin: json status ok" "grep -q '\"status\": *\"ok\"' '$tmp/s.json'"
check "stdin: gnuplot script" "grep -q 'plot' '$tmp/s.gp'"
check "stdin: saved scenario has the edit" "grep -q '^radius = 0.05' '$tmp/s.eva'"
check "stdin: saved scenario keeps comments" "grep -q '# deg, plantarflexion (study)' '$tmp/s.eva'"

# --- csv to standard output equals `evadyn run --csv -` with the same override
printf 'load ../presets/sts63-fixed.eva\nset trajectory.radius 0.1\ncsv -\n' |
    "$EVADYN" script - >"$tmp/script.csv" 2>"$tmp/err"
"$EVADYN" run ../presets/sts63-fixed.eva --set trajectory.radius=0.1 --csv - >"$tmp/run.csv"
check "csv -: same as evadyn run" "cmp -s '$tmp/script.csv' '$tmp/run.csv'"

# --- a script file with an error: the line is named, the script stops, exit 2
cat >"$tmp/bad.txt" <<'EOF'
load ../presets/sts63-fixed.eva
set trajectory.radius 0.1
set trajectory.radius banana
get trajectory.radius
EOF
"$EVADYN" script "$tmp/bad.txt" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "error: exit 2" "[ $rc -eq 2 ]"
check "error: names FILE:LINE" "grep -q \"^evadyn: $tmp/bad.txt:3: \" '$tmp/err'"
check "error: names the key" "grep -q 'trajectory.radius' '$tmp/err'"
check "error: stops at the first error" "! grep -q 'trajectory.radius =' '$tmp/out'"

# --- on stdin the file is <stdin>
printf 'load ../presets/sts63-fixed.eva\n\nfrobnicate\n' | "$EVADYN" script - >"$tmp/out" 2>"$tmp/err"
rc=$?
check "stdin error: exit 2" "[ $rc -eq 2 ]"
check "stdin error: <stdin>:3" "grep -q '^evadyn: <stdin>:3: unknown command' '$tmp/err'"

# --- a command before load
printf 'table\n' | "$EVADYN" script - >"$tmp/out" 2>"$tmp/err"
rc=$?
check "no load: exit 2" "[ $rc -eq 2 ]"
check "no load: says so" "grep -q '<stdin>:1: no scenario loaded' '$tmp/err'"

# --- a bad scenario file: both places named
printf '[scenario]\nname = x\n[trajectory]\nradius = -2\n' >"$tmp/broken.eva"
printf 'load %s\n' "$tmp/broken.eva" | "$EVADYN" script - >"$tmp/out" 2>"$tmp/err"
rc=$?
check "bad scenario: exit 2" "[ $rc -eq 2 ]"
check "bad scenario: script line and scenario file" \
    "grep -q \"^evadyn: <stdin>:1: $tmp/broken.eva\" '$tmp/err'"

# --- a run that cannot start (two driven joints) is an input error
printf 'load ../presets/sts63-fixed.eva\nset joint.wrist.mode fixed\nrun\n' |
    "$EVADYN" script - >"$tmp/out" 2>"$tmp/err"
rc=$?
check "cannot run: exit 2" "[ $rc -eq 2 ]"
check "cannot run: line 3" "grep -q '^evadyn: <stdin>:3: ' '$tmp/err'"

# --- a run that fails numerically: reported, the script goes on, exit 3
cat >"$tmp/fail.txt" <<EOF
load ../presets/sts63-fixed.eva
set trajectory.radius 1
run
json $tmp/fail.json
get trajectory.radius
EOF
"$EVADYN" script "$tmp/fail.txt" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "sim failure: exit 3" "[ $rc -eq 3 ]"
check "sim failure: line named" "grep -q \"^evadyn: $tmp/fail.txt:3: simulation failed at t=\" '$tmp/err'"
check "sim failure: run line says failed" "grep -q '^run: failed' '$tmp/out'"
check "sim failure: script went on" "grep -qx 'trajectory.radius = 1' '$tmp/out'"
check "sim failure: json of the partial run" "grep -q '\"status\": *\"failed\"' '$tmp/fail.json'"

# --- ... and a good run after it ends with 0
printf 'load ../presets/sts63-fixed.eva\nset trajectory.radius 1\nrun\nundo\nrun\n' |
    "$EVADYN" script - >"$tmp/out" 2>"$tmp/err"
rc=$?
check "recovered: exit 0" "[ $rc -eq 0 ]"

# --- the compliant preset runs in a script too
printf 'load ../presets/sts63-compliant.eva\nrun\n' | "$EVADYN" script - >"$tmp/out" 2>"$tmp/err"
rc=$?
check "compliant: runs" "[ $rc -eq 0 ] && grep -q '^run: ' '$tmp/out'"

# --- a missing script file
"$EVADYN" script "$tmp/none.txt" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "missing script: exit 2" "[ $rc -eq 2 ]"
check "missing script: message" "grep -q \"^evadyn: $tmp/none.txt: \" '$tmp/err'"

e2e_end e2e_script

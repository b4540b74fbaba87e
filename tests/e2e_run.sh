#!/bin/sh
# End-to-end: `evadyn run` on the presets — table, CSV, JSON, --check and
# exit status, as a user or a planning script would call it.
. "$(dirname "$0")/lib_e2e.sh"

# --- the table is the default output
"$EVADYN" run ../presets/sts63-fixed.eva >"$tmp/table" 2>"$tmp/err"
rc=$?
check "fixed: exit 0 without --check" "[ $rc -eq 0 ]"
check "fixed: table names the scenario" "grep -q 'STS-63 Spartan handling, fixed lower body' '$tmp/table'"
for j in ankle knee hip shoulder elbow wrist; do
    check "fixed: table row for $j" "grep -q '^$j ' '$tmp/table'"
done
check "fixed: wrist is flagged" "grep '^wrist ' '$tmp/table' | grep -q 'ANGLE\|TORQUE'"
check "fixed: nothing on stderr" "[ ! -s '$tmp/err' ]"

# --- CSV: exact header, one row per sample through the end time
"$EVADYN" run ../presets/sts63-fixed.eva --csv "$tmp/f.csv" >"$tmp/out"
hdr="t_s"
for j in ankle knee hip shoulder elbow wrist; do
    hdr="$hdr,${j}_angle_deg,${j}_velocity_degps,${j}_acceleration_degps2,${j}_torque_Nm"
done
hdr="$hdr,endpoint_x_m,endpoint_y_m,endpoint_angle_deg"
for j in ankle knee hip shoulder elbow wrist; do
    hdr="$hdr,${j}_suit_Nm,${j}_muscle_Nm,${j}_strength_pct"
done
check "csv: exact header" "[ \"\$(head -n 1 '$tmp/f.csv')\" = '$hdr' ]"
check "csv: 1001 samples + header" "[ \$(wc -l < '$tmp/f.csv') -eq 1002 ]"
check "csv: no table when only --csv" "[ ! -s '$tmp/out' ]"
check "csv: 46 fields per row" "awk -F, 'NF != 46 { bad = 1 } END { exit bad }' '$tmp/f.csv'"
check "csv: first row at t = 0" "sed -n 2p '$tmp/f.csv' | grep -q '^0,'"
check "csv: last row at t = 10" "tail -n 1 '$tmp/f.csv' | awk -F, '{ exit !(\$1 == 10) }'"
check "csv: step 0.01" "sed -n 3p '$tmp/f.csv' | awk -F, '{ exit !(\$1 == 0.01) }'"
# the fixed legs stay at their start angles in every row
check "csv: ankle held at 21 deg" "awk -F, 'NR > 1 && \$2 != 21 { bad = 1 } END { exit bad }' '$tmp/f.csv'"
# the hand c.m. stays on a 0.15 m circle: distance from the centre
# (start + 0.15 m anterior) within 1e-6 m on every row
check "csv: endpoint on the circle" "awk -F, 'NR == 2 { cx = \$26 + 0.15; cy = \$27 }
    NR > 1 { d = sqrt((\$26 - cx)^2 + (\$27 - cy)^2) - 0.15; if (d > 1e-6 || d < -1e-6) bad = 1 }
    END { exit bad }' '$tmp/f.csv'"

# --- CSV to stdout with -
"$EVADYN" run ../presets/sts63-fixed.eva --csv - >"$tmp/stdout.csv"
check "csv -: same as the file" "cmp -s '$tmp/stdout.csv' '$tmp/f.csv'"

# --- JSON: the SPEC's fields
"$EVADYN" run ../presets/sts63-fixed.eva --json "$tmp/f.json"
for key in '"scenario"' '"status"' '"duration_s"' '"samples"' '"joints"' '"name"' '"mode"' \
    '"angle"' '"velocity"' '"acceleration"' '"torque"' '"angle_limits"' '"torque_limits"' \
    '"violations"' '"failure"' '"quantity"' '"first_s"' '"worst"'; do
    check "json: has $key" "grep -q '$key' '$tmp/f.json'"
done
check "json: status exceeded" "grep -q '\"status\": *\"exceeded\"' '$tmp/f.json'"
check "json: 1001 samples" "grep -q '\"samples\": *1001' '$tmp/f.json'"
check "json: no failure" "grep -q '\"failure\": *null' '$tmp/f.json'"
check "json: hip has no torque data" "tr -d '\n' < '$tmp/f.json' | sed 's/\"name\"/\\
&/g' | grep '\"name\": *\"hip\"' | grep -q '\"torque_limits\": *null'"
check "json: balanced braces" "[ \$(tr -cd '{' < '$tmp/f.json' | wc -c) -eq \$(tr -cd '}' < '$tmp/f.json' | wc -c) ]"

# --- --check: 1 when exceeded, 0 when within limits
"$EVADYN" run ../presets/sts63-fixed.eva --check >/dev/null
check "--check exceeded: exit 1" "[ $? -eq 1 ]"
"$EVADYN" run ../presets/sts63-fixed.eva --check --set trajectory.radius=0.01 \
    --set joint.wrist.angle_limits="-90 90" --set joint.wrist.torque_limits="-100 100" \
    --set joint.shoulder.torque_limits="-100 100" --set joint.elbow.torque_limits="-100 100" >/dev/null
check "--check within limits: exit 0" "[ $? -eq 0 ]"

# --- --set changes the result: a smaller circle needs less wrist torque
"$EVADYN" run ../presets/sts63-fixed.eva --json "$tmp/small.json" --set trajectory.radius=0.05
big=$(tr -d '\n ' < "$tmp/f.json" | sed 's/.*"name":"wrist"[^}]*}[^}]*}[^}]*}[^}]*"torque":{"min":[^,]*,"max":\([^}]*\)}.*/\1/')
small=$(tr -d '\n ' < "$tmp/small.json" | sed 's/.*"name":"wrist"[^}]*}[^}]*}[^}]*}[^}]*"torque":{"min":[^,]*,"max":\([^}]*\)}.*/\1/')
check "--set radius: smaller circle, smaller peak wrist torque ($small < $big)" \
    "awk 'BEGIN { exit !($small < $big) }'"

# --- the compliant preset runs headless too
"$EVADYN" run ../presets/sts63-compliant.eva --csv "$tmp/c.csv" --json "$tmp/c.json" --table >"$tmp/ct"
rc=$?
check "compliant: exit 0" "[ $rc -eq 0 ]"
check "compliant: 2001 samples + header" "[ \$(wc -l < '$tmp/c.csv') -eq 2002 ]"
check "compliant: legs move" "awk -F, 'NR == 2 { a = \$2 } NR > 2 && \$2 != a { moved = 1 } END { exit !moved }' '$tmp/c.csv'"
check "compliant: table shows compliant legs" "grep -q '^hip  *compliant' '$tmp/ct'"
check "compliant: json has solver stats" "grep -q '\"steps\"' '$tmp/c.json'"

# --- usage errors: exit 2 with a message
"$EVADYN" run >/dev/null 2>"$tmp/e1"
check "run without scenario: exit 2" "[ $? -eq 2 ] && grep -q '^evadyn: ' '$tmp/e1'"
"$EVADYN" run ../presets/sts63-fixed.eva --bogus >/dev/null 2>"$tmp/e2"
check "unknown option: exit 2" "[ $? -eq 2 ] && grep -q 'bogus' '$tmp/e2'"
"$EVADYN" run ../presets/sts63-fixed.eva --set trajectory.radius=abc >/dev/null 2>"$tmp/e3"
check "bad --set value: exit 2" "[ $? -eq 2 ] && grep -q 'radius' '$tmp/e3'"
"$EVADYN" run ../presets/sts63-fixed.eva --set joint.wrist.mode=fixed >/dev/null 2>"$tmp/e4"
check "two driven joints: exit 2 naming them" "[ $? -eq 2 ] && grep -q 'shoulder' '$tmp/e4' && grep -q 'elbow' '$tmp/e4'"

# --- numerical failure: exit 3, time and joint, partial CSV kept
"$EVADYN" run ../presets/sts63-fixed.eva --set trajectory.radius=1.5 --csv "$tmp/p.csv" >/dev/null 2>"$tmp/e5"
rc=$?
check "out of reach: exit 3" "[ $rc -eq 3 ]"
check "out of reach: time and joint on stderr" "grep -q 't = .* s: .*reach.*(joint ' '$tmp/e5'"
check "out of reach: partial CSV kept" "[ \$(wc -l < '$tmp/p.csv') -gt 2 ] && [ \$(wc -l < '$tmp/p.csv') -lt 1002 ]"

# --- --help / --version
"$EVADYN" --help >"$tmp/h"
check "--help: exit 0 to stdout" "[ $? -eq 0 ] && grep -q 'usage: evadyn' '$tmp/h'"
"$EVADYN" --version >"$tmp/v"
check "--version: exit 0" "[ $? -eq 0 ] && grep -q '^evadyn [0-9]' '$tmp/v'"
for c in "run" "run ../presets/sts63-fixed.eva" "sweep" "script" "model"; do
    # shellcheck disable=SC2086 # word splitting wanted
    "$EVADYN" $c --help >"$tmp/h" 2>"$tmp/he"
    check "$c --help: the usage, exit 0" "[ $? -eq 0 ] && grep -q 'usage: evadyn' '$tmp/h' && [ ! -s '$tmp/he' ]"
done

# --- model
"$EVADYN" model ../presets/astronaut.sd >"$tmp/m"
check "model: exit 0" "[ $? -eq 0 ]"
check "model: lists payload" "grep -q 'payload' '$tmp/m'"
# the total mass is the sum of the masses written in the file
expect=$(awk '$1 == "mass" { s += $3 } END { printf "%.3f", s }' ../presets/astronaut.sd)
check "model: total mass $expect kg" "grep -q 'total mass: $expect' '$tmp/m'"

# --- honest margins (SPEC §12): the compliant preset's shoulder starts on
# its 0 deg limit and dips 0.03 deg below it: at limit, not exceeded
comp=../presets/sts63-compliant.eva
wide="joint.wrist.angle_limits=-90 90"
"$EVADYN" run "$comp" --json "$tmp/c.json" 2>/dev/null
check "at limit: shoulder reported at limit" "grep -q '\"name\": \"shoulder\", \"mode\": \"driven\", \"status\": \"at limit\"' '$tmp/c.json'"
check "at limit: wrist (1.5 deg past) still exceeded" "grep -q '\"name\": \"wrist\", \"mode\": \"driven\", \"status\": \"ANGLE\"' '$tmp/c.json'"
"$EVADYN" run "$comp" --set "$wide" --check >"$tmp/t" 2>&1
check "at limit: does not fail --check" "[ $? -eq 0 ] && grep -q '^status    AT LIMIT' '$tmp/t'"
check "at limit: the margins block says so" "grep -q '^  shoulder  -0.0287 deg .* at limit' '$tmp/t'"
# a 0.2 deg violation (lower limit moved up so the dip passes it by 0.2)
"$EVADYN" run "$comp" --set "$wide" --set "joint.shoulder.angle_limits=0.1713 180" --check >"$tmp/t" 2>&1
check "0.2 deg past: exceeded and fails --check" "[ $? -eq 1 ] && grep -q '^shoulder .* ANGLE$' '$tmp/t'"
"$EVADYN" run "$comp" --set "$wide" --set check.angle_tolerance=0.01 --check >/dev/null 2>&1
check "a tighter tolerance makes the dip exceeded" "[ $? -eq 1 ]"

# --- after a failure the samples approaching it are flagged
"$EVADYN" run ../presets/sts63-fixed.eva --set trajectory.radius=0.16 --json "$tmp/f.json" 2>/dev/null
check "failure: JSON says where the valid samples end" \
    "grep -q '\"summary\": {\"samples\": [0-9]*, \"flagged\": [1-9][0-9]*, \"valid_until_s\": 4.1' '$tmp/f.json'"
check "failure: no violation from the flagged samples (shoulder torque spike)" \
    "! grep -q '\"name\": \"shoulder\".*TORQUE' '$tmp/f.json' && grep -q '\"name\": \"shoulder\", \"mode\": \"driven\", \"status\": \"ok\"' '$tmp/f.json'"
check "failure: every violation starts before the flagged samples" \
    "grep -o '\"first_s\": [0-9.e+-]*' '$tmp/f.json' | awk '\$2 > 4.14 { bad = 1 } END { exit bad }'"

# --- standard output takes one format, as sweep's does
"$EVADYN" run ../presets/sts63-fixed.eva --csv - --json - >"$tmp/two" 2>"$tmp/err"
check "stdout: two formats on - refused with exit 2" "[ $? -eq 2 ] && [ ! -s '$tmp/two' ] && grep -q 'standard output' '$tmp/err'"
"$EVADYN" run ../presets/sts63-fixed.eva --table --json - >"$tmp/two" 2>"$tmp/err"
check "stdout: --table with --json - refused" "[ $? -eq 2 ] && [ ! -s '$tmp/two' ]"
"$EVADYN" run ../presets/sts63-fixed.eva --json - --csv "$tmp/one.csv" >"$tmp/one" 2>"$tmp/err"
check "stdout: one format on - with a file beside it works" "[ $? -eq 0 ] && head -c 1 '$tmp/one' | grep -q '{' && [ -s '$tmp/one.csv' ]"

e2e_end e2e_run

#!/bin/sh
# End-to-end: hostile input and faults (issue #6). Malformed model and
# scenario files, bad --set values and impossible runs must each end with
# exit status 2, one clear message naming the file (and line and column
# when the trouble is inside it), nothing on stdout, and no output file or
# leftover temporary; an export that cannot be written leaves nothing behind;
# a run that goes out of reach is a result (exit 3) with its partial samples.
. "$(dirname "$0")/lib_e2e.sh"
root=0
[ "$(id -u)" -eq 0 ] && root=1

w="$tmp/w"        # the files under test; commands run here, so names are short
out="$tmp/out"    # where the outputs would go
mkdir -p "$w" "$out"
cp "$here/../presets/astronaut.sd" "$here/../presets/sts63-fixed.eva" \
    "$here/../presets/sts63-compliant.eva" "$w/"
chmod u+w "$w"/*
cd "$w" || exit 1
F=sts63-fixed.eva
S=astronaut.sd

# 'n' copies of character c
rep() { head -c "$1" /dev/zero | tr '\000' "$2"; }
# n bytes from 1 to 255, the same every run (seed s)
garbage() {
    LC_ALL=C awk -v n="$1" -v s="$2" 'BEGIN { srand(s); for (i = 0; i < n; i++) printf "%c", 1 + int(rand() * 255) }'
}
# a scenario like the fixed preset on model file $2
on_model() { sed "s/^file = astronaut.sd/file = $2/" "$F" >"$1"; }

# ---- the hostile files ------------------------------------------------------
# scenarios
sed 's/^radius = 0.15 /radius = 0.1x /' "$F" >bad-number.eva
sed 's/^ramp = 0 .*/ramp = 0\nwobble = 3/' "$F" >unknown-key.eva
{ cat "$F"; printf '[bogus]\nx = 1\n'; } >unknown-section.eva
sed 's/^period = 10 .*/period = nan/' "$F" >nan.eva
sed 's/^period = 10 .*/period = 1e999/' "$F" >huge-number.eva
sed 's/^start = 21 .*/start = inf/' "$F" >inf.eva
sed 's/^torque_limits = -17.2 13.1.*/torque_limits = 13.1 -17.2/' "$F" >limits-reversed.eva
{ printf '[scenario]\nname = '; rep 5000 a; printf '\n'; } >long-line.eva
{ cat "$F"; printf '# '; rep 5000 '#'; printf '\n'; } >long-comment.eva
{ garbage 2000 1; printf '\000\000\001'; garbage 2000 2; } >garbage-nul.eva
{ printf '[model]\n'; garbage 4000 3; } >garbage.eva
{ cat "$F"; rep 1100000 '#'; printf '\n'; } >huge-file.eva
: >empty.eva
mkdir directory.eva
on_model missing-model.eva nosuch.sd
sed 's/^body = forearm/body = forarm/' "$F" >missing-joint-body.eva
sed 's/^endpoint = hand /endpoint = hnd /' "$F" >missing-endpoint.eva
sed 's/^\[joint.knee\]/[joint.hip]/' "$F" >duplicate-section.eva
{ cat "$F"; i=0; while [ $i -lt 65 ]; do printf '[joint.j%d]\nbody = hand\n' $i; i=$((i + 1)); done; } \
    >too-many-joints.eva
printf 'unreadable\n' >unreadable.eva
chmod 000 unreadable.eva
# models, each through a scenario that names it
sed 's/^  pin = 0 0 1/  pin = 0 1 1/' "$S" >tilted.sd
sed 's/joint = weld/joint = slider/' "$S" >slider.sd
sed 's/^  inbtojoint = 0 0.17247 0/  inbtojoint = 0 0.17247 0.1/' "$S" >z-component.sd
sed 's/inb = forearm/inb = forarm/' "$S" >missing-body.sd
sed 's/mass = 6.928/mass = 6.9.28/' "$S" >sd-bad-number.sd
sed 's/mass = 6.928/mass = nan/' "$S" >sd-nan.sd
sed 's/mass = 6.928/mass = 1e999/' "$S" >sd-huge-number.sd
sed 's/^gravity = 0 0 0/gravity = 0 0 0\nfriction = 3/' "$S" >sd-unknown-keyword.sd
{ cat "$S"; printf '# '; rep 5000 x; printf '\n'; } >sd-long-line.sd
{ cat "$S"; printf 'body = x\000\n'; } >sd-nul.sd
{ cat "$S"; rep 1100000 ' '; printf '\n'; } >sd-huge-file.sd
: >sd-empty.sd
{ i=0; while [ $i -lt 65 ]; do printf 'body = b%d inb = $ground joint = pin mass = 1\n' $i; i=$((i + 1)); done; } \
    >sd-too-many-bodies.sd
{ printf 'body = '; rep 40 n; printf ' inb = $ground joint = pin mass = 1\n'; } >sd-long-name.sd
for m in tilted slider z-component missing-body sd-bad-number sd-nan sd-huge-number \
    sd-unknown-keyword sd-long-line sd-nul sd-huge-file sd-empty sd-too-many-bodies sd-long-name; do
    on_model "m-$m.eva" "$m.sd"
done

# ---- one case ---------------------------------------------------------------
# case NAME KIND FILE PATTERN [ARGS...]: `evadyn ARGS --csv OUT --json OUT2`
# must exit 2 with one line on stderr that starts
#   pos:   evadyn: FILE:LINE:COL:      (trouble inside FILE)
#   file:  evadyn: FILE:               (the file as a whole)
#   set:   evadyn: --set               (an override, no file)
#   msg:   evadyn: MESSAGE             (no file)
# and contains the extended regex PATTERN; nothing on stdout, and neither
# output file nor any temporary .o.csv.* / .o2.json.* left in OUT's directory.
case_() {
    name=$1 kind=$2 file=$3 pat=$4
    shift 4
    rm -rf "$out" && mkdir "$out"
    "$EVADYN" "$@" --csv "$out/o.csv" --json "$out/o2.json" >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    case $kind in
    pos) lead="^evadyn: $file:[0-9]+:[0-9]+: " ;;
    file) lead="^evadyn: $file: " ;;
    set) lead="^evadyn: --set " ;;
    msg) lead="^evadyn: [^/]" ;;
    esac
    if [ $rc -ne 2 ]; then
        bad "$name: exit $rc, expected 2"; sed 's/^/    /' "$tmp/stderr" | head -5
    elif [ "$(wc -l <"$tmp/stderr")" -ne 1 ]; then
        bad "$name: expected one line on stderr"; sed 's/^/    /' "$tmp/stderr" | head -5
    elif ! grep -Eq "$lead" "$tmp/stderr"; then
        bad "$name: message does not start '$lead'"; sed 's/^/    /' "$tmp/stderr"
    elif ! grep -Eq -- "$pat" "$tmp/stderr"; then
        bad "$name: message does not say /$pat/"; sed 's/^/    /' "$tmp/stderr"
    elif [ -s "$tmp/stdout" ]; then
        bad "$name: something on stdout"
    elif [ -n "$(ls -A "$out")" ]; then
        bad "$name: left files behind: $(ls -A "$out" | tr '\n' ' ')"
    else
        ok "$name"
    fi
}

# ---- the table --------------------------------------------------------------
# name                    kind file                    message must say         arguments
case_ "bad number"         pos  bad-number.eva         "trajectory.radius.*not a number" run bad-number.eva
case_ "unknown key"        pos  unknown-key.eva        "unknown key 'trajectory.wobble'" run unknown-key.eva
case_ "unknown section"    pos  unknown-section.eva    "unknown section \[bogus\]"      run unknown-section.eva
case_ "NaN"                pos  nan.eva                "not a finite number"            run nan.eva
case_ "1e999"              pos  huge-number.eva        "too large"                      run huge-number.eva
case_ "inf"                pos  inf.eva                "joint.ankle.start"              run inf.eva
case_ "limits min > max"   pos  limits-reversed.eva    "min is greater than max"        run limits-reversed.eva
case_ "5000-char line"     pos  long-line.eva          "longer than 4096"               run long-line.eva
case_ "5000-char comment"  pos  long-comment.eva       "longer than 4096"               run long-comment.eva
case_ "garbage with NUL"   file garbage-nul.eva        "NUL"                            run garbage-nul.eva
case_ "binary garbage"     pos  garbage.eva            "."                              run garbage.eva
case_ "file over 1 MiB"    file huge-file.eva          "larger than the limit of 1048576 bytes" run huge-file.eva
case_ "empty file"         pos  empty.eva              "missing required key 'model.file'" run empty.eva
case_ "directory"          file directory.eva          "[Dd]irectory"                   run directory.eva
case_ "nonexistent file"   file nonexistent.eva        "No such file"                   run nonexistent.eva
if [ $root -eq 1 ]; then
    skip "unreadable file (running as root)"
else
    case_ "unreadable file" file unreadable.eva        "Permission denied"              run unreadable.eva
fi
case_ "missing model file" pos  missing-model.eva      "model.file.*nosuch.sd.*No such file" run missing-model.eva
case_ "joint on a missing body" pos missing-joint-body.eva "no body 'forarm'"           run missing-joint-body.eva
case_ "missing endpoint"   pos  missing-endpoint.eva   "no body 'hnd'"                  run missing-endpoint.eva
case_ "duplicate section"  pos  duplicate-section.eva  "duplicate section"              run duplicate-section.eva
case_ "65 joint sections"  pos  too-many-joints.eva    "too many joint sections.*64"    run too-many-joints.eva
case_ "tilted pin"         pos  tilted.sd              "tilted pin.*planar subset"      run m-tilted.eva
case_ "slider joint"       pos  slider.sd              "slider.*not supported.*planar subset" run m-slider.eva
case_ "z component"        pos  z-component.sd         "z component.*x-y plane"         run m-z-component.eva
case_ "missing inboard body" pos missing-body.sd       "unknown inboard body 'forarm'"  run m-missing-body.eva
case_ ".sd bad number"     pos  sd-bad-number.sd       "number"                         run m-sd-bad-number.eva
case_ ".sd NaN"            pos  sd-nan.sd              "not a finite number"            run m-sd-nan.eva
case_ ".sd 1e999"          pos  sd-huge-number.sd      "out of range"                   run m-sd-huge-number.eva
case_ ".sd unknown keyword" pos sd-unknown-keyword.sd  "unknown keyword 'friction'"     run m-sd-unknown-keyword.eva
case_ ".sd 5000-char line" pos  sd-long-line.sd        "longer than the limit of 4096"  run m-sd-long-line.eva
case_ ".sd with NUL"       file sd-nul.sd              "NUL"                            run m-sd-nul.eva
case_ ".sd over 1 MiB"     file sd-huge-file.sd        "larger than the limit"          run m-sd-huge-file.eva
case_ ".sd empty"          file sd-empty.sd            "no bodies"                      run m-sd-empty.eva
case_ ".sd 65 bodies"      pos  sd-too-many-bodies.sd  "too many bodies.*64"            run m-sd-too-many-bodies.eva
case_ ".sd 40-char name"   pos  sd-long-name.sd        "longer than 31"                 run m-sd-long-name.eva
case_ "--set unknown key"  set  -                      "unknown key 'trajectory.wobble'" run "$F" --set trajectory.wobble=1
case_ "--set bad value"    set  -                      "trajectory.radius.*not a number" run "$F" --set trajectory.radius=abc
case_ "--set NaN"          set  -                      "not a finite number"            run "$F" --set trajectory.period=nan
case_ "--set 1e999"        set  -                      "too large"                      run "$F" --set joint.hip.stiffness=1e999
case_ "--set out of range" set  -                      "out of range"                   run "$F" --set trajectory.radius=-1
case_ "--set without ="    set  -                      "KEY=VALUE"                      run "$F" --set trajectory.radius
case_ "--set bad joint name" set -                     "bad joint NAME"                 run "$F" "--set=joint.a]b.start=1"
case_ "samples: tiny step" file "$F"                   "limit is 2000000"               run "$F" --set output.step=1e-9
case_ "samples: 1e9 revolutions" file "$F"             "limit is 2000000"               run "$F" --set trajectory.revolutions=1e9
case_ "samples: overflow"  file "$F"                   "limit is 2000000"               run "$F" --set trajectory.period=1e300 --set trajectory.revolutions=1e300
case_ "ramp past the end"  file "$F"                   "ramp"                           run "$F" --set trajectory.ramp=100

# Paths longer than evadyn keeps (EVA_PATH_MAX) are refused, not truncated.
deep=$w
i=0
while [ $i -lt 12 ]; do deep=$deep/$(rep 90 d); i=$((i + 1)); done
mkdir -p "$deep" && cp "$F" "$S" "$deep/"
case_ "scenario path over 1023 chars" msg - "scenario path is longer than 1023" run "$deep/$F"
mid=$w
i=0
while [ $i -lt 9 ]; do mid=$mid/$(rep 90 d); i=$((i + 1)); done
on_model "$mid/long-model.eva" "$(rep 200 m).sd"
case_ "model path over 1023 chars" file "$mid/long-model.eva" "model's path is longer than 1023" \
    run "$mid/long-model.eva"

# The model command reports the same for the model files.
for m in tilted slider z-component missing-body sd-nan sd-too-many-bodies; do
    "$EVADYN" model "$m.sd" >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    check "model $m.sd: exit 2 with FILE:LINE:COL" \
        "[ $rc -eq 2 ] && grep -Eq '^evadyn: $m.sd:[0-9]+:[0-9]+: ' '$tmp/stderr' && [ ! -s '$tmp/stdout' ]"
done
for m in sd-empty sd-nul sd-huge-file; do
    "$EVADYN" model "$m.sd" >"$tmp/stdout" 2>"$tmp/stderr"
    check "model $m.sd: exit 2 with FILE:" "[ $? -eq 2 ] && grep -q '^evadyn: $m.sd: ' '$tmp/stderr'"
done

# Scripted sessions: the first error stops the script with exit 2 and
# "evadyn: SCRIPT:LINE: ..." (the inner file's position after it).
script_case() {
    name=$1 file=$2 pat=$3
    "$EVADYN" script "$file" >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    if [ $rc -ne 2 ]; then
        bad "script $name: exit $rc, expected 2"; sed 's/^/    /' "$tmp/stderr" | head -5
    elif [ "$(wc -l <"$tmp/stderr")" -ne 1 ] || ! grep -Eq "^evadyn: $file:[0-9]+: " "$tmp/stderr"; then
        bad "script $name: expected one 'evadyn: $file:LINE: ' line"; sed 's/^/    /' "$tmp/stderr" | head -5
    elif ! grep -Eq -- "$pat" "$tmp/stderr"; then
        bad "script $name: message does not say /$pat/"; sed 's/^/    /' "$tmp/stderr"
    else
        ok "script $name"
    fi
}
{ printf 'load %s\nset scenario.name ' "$F"; rep 5000 a; printf '\n'; } >long.script
printf 'load %s\nset output.step 0.5\nrun\nrun \000\n' "$F" >nul.script
printf 'load bad-number.eva\n' >bad-load.script
printf 'load %s\nfrobnicate\n' "$F" >unknown.script
printf 'load %s\nset trajectory.period nan\n' "$F" >nan.script
printf 'load %s\nset output.step 1e-9\nrun\n' "$F" >samples.script
printf 'load %s\nset output.step 0.5\ncsv /dev/full\n' "$F" >full.script
{ printf 'load %s\n' "$F"; garbage 3000 4 | tr -d '\000\n'; printf '\n'; } >garbage.script
script_case "5000-char line"  long.script     "longer than 4096"
script_case "NUL byte"        nul.script      "NUL"
script_case "bad scenario"    bad-load.script "bad-number.eva:[0-9]+:[0-9]+: key 'trajectory.radius'"
script_case "unknown command" unknown.script  "unknown command 'frobnicate'"
script_case "NaN"             nan.script      "not a finite number"
script_case "sample limit"    samples.script  "limit is 2000000"
script_case "binary garbage"  garbage.script  "."
[ -w /dev/full ] && script_case "/dev/full" full.script "/dev/full: write error"
"$EVADYN" script nonexistent.script >/dev/null 2>"$tmp/stderr"
check "script nonexistent: exit 2, FILE: message" \
    "[ \$? -eq 2 ] && grep -q '^evadyn: nonexistent.script: ' '$tmp/stderr'"

# An existing output file is left alone when the input is bad.
rm -rf "$out" && mkdir "$out"
echo "old contents" >"$out/keep.csv"
"$EVADYN" run bad-number.eva --csv "$out/keep.csv" >/dev/null 2>&1
check "bad input keeps an existing output file" \
    "[ \$? -eq 2 ] && [ \"\$(cat '$out/keep.csv')\" = 'old contents' ] && [ \$(ls -A '$out' | wc -l) -eq 1 ]"

# ---- extreme but valid values: a clean result or a clean failure ------------
# extreme NAME EXPECTED_ROWS ARGS...: exit 0, CSV with that many data rows
# (or any when "-"), first row t = 0, last at the end time.
extreme() {
    name=$1 rows=$2
    shift 2
    rm -f "$tmp/x.csv"
    "$EVADYN" run "$@" --csv "$tmp/x.csv" >/dev/null 2>"$tmp/stderr"
    rc=$?
    n=$(($(wc -l <"$tmp/x.csv" 2>/dev/null || echo 1) - 1))
    if [ $rc -ne 0 ]; then
        bad "$name: exit $rc"; sed 's/^/    /' "$tmp/stderr" | head -3
    elif [ "$rows" != "-" ] && [ "$n" -ne "$rows" ]; then
        bad "$name: $n samples, expected $rows"
    elif ! sed -n 2p "$tmp/x.csv" | grep -q '^0,'; then
        bad "$name: first sample not at t = 0"
    elif grep -qi 'nan\|inf' "$tmp/x.csv"; then
        bad "$name: non-finite values in the CSV"
    else
        ok "$name"
    fi
}
extreme "radius 1e-9 m"             1001 "$F" --set trajectory.radius=1e-9
extreme "radius 0"                  1001 "$F" --set trajectory.radius=0
extreme "period 1e6 s, step 1000 s" 1001 "$F" --set trajectory.period=1e6 --set output.step=1000
extreme "step longer than the run"  2    "$F" --set output.step=20
extreme "step = the run"            2    "$F" --set output.step=10
extreme "step not dividing the run" 5    "$F" --set output.step=3
extreme "revolutions 0.001"         2    "$F" --set trajectory.revolutions=0.001
extreme "step 1e300"                2    "$F" --set output.step=1e300
extreme "center_angle -360"         1001 "$F" --set trajectory.center_angle=-360
extreme "ramp 1e-300"               1001 "$F" --set trajectory.ramp=1e-300
extreme "compliant, step = the run" 2    sts63-compliant.eva --set output.step=20
extreme "compliant, revolutions 0.001" -  sts63-compliant.eva --set trajectory.revolutions=0.001
check "step longer than the run: samples at 0 and the end" \
    "\"\$EVADYN\" run $F --set output.step=20 --csv - | awk -F, 'NR == 2 { a = \$1 } NR == 3 { b = \$1 } END { exit !(NR == 3 && a == 0 && b == 10) }'"

# fail NAME ARGS...: exit 3 with the time on stderr, no crash, output written
fail3() {
    name=$1
    shift
    rm -f "$tmp/x.csv"
    "$EVADYN" run "$@" --csv "$tmp/x.csv" >/dev/null 2>"$tmp/stderr"
    rc=$?
    if [ $rc -ne 3 ]; then
        bad "$name: exit $rc, expected 3"; sed 's/^/    /' "$tmp/stderr" | head -3
    elif ! grep -q 't = .* s' "$tmp/stderr"; then
        bad "$name: no time on stderr"; sed 's/^/    /' "$tmp/stderr"
    elif [ ! -s "$tmp/x.csv" ] || grep -qi 'nan\|inf' "$tmp/x.csv"; then
        bad "$name: CSV missing or not finite"
    else
        ok "$name"
    fi
}
fail3 "period 1e-300: overflow is a failure" "$F" --set trajectory.period=1e-300
fail3 "compliant period 1e-300"          sts63-compliant.eva --set trajectory.period=1e-300
fail3 "radius 1e300"                     "$F" --set trajectory.radius=1e300
fail3 "elbow straight: singular arm"     "$F" --set joint.elbow.start=180
if [ "${EVADYN_SANITIZE:-}" = 1 ]; then
    skip "stiff joint stops within the step budget (slow under sanitizers)"
else
    start=$(date +%s)
    fail3 "stiff joint stops within the step budget" sts63-compliant.eva \
        --set joint.hip.stiffness=1e8 --set trajectory.revolutions=4
    check "stiff joint: failure says why" "grep -q 'more than .* steps' '$tmp/stderr'"
    check "stiff joint: within 60 s" "[ \$((\$(date +%s) - start)) -lt 60 ]"
fi

# ---- exports that cannot be written leave nothing ---------------------------
if [ -w /dev/full ]; then
    "$EVADYN" run "$F" --csv /dev/full >"$tmp/stdout" 2>"$tmp/stderr"
    rc=$?
    check "--csv /dev/full: exit 2" "[ $rc -eq 2 ]"
    check "--csv /dev/full: one message naming it" \
        "[ \$(wc -l <'$tmp/stderr') -eq 1 ] && grep -q '^evadyn: /dev/full: ' '$tmp/stderr'"
    check "--csv /dev/full: nothing on stdout" "[ ! -s '$tmp/stdout' ]"
    check "--csv /dev/full: still a device" "[ -c /dev/full ]"
    check "--csv /dev/full: no temporary left in /dev" "! ls -a /dev | grep -q '^\\.full\\.'"
    # one output fails, the others are still written whole
    rm -rf "$out" && mkdir "$out"
    "$EVADYN" run "$F" --csv /dev/full --json "$out/o.json" >/dev/null 2>"$tmp/stderr"
    check "a failed export does not stop the others" \
        "[ \$? -eq 2 ] && grep -q '\"samples\": 1001' '$out/o.json' && [ \$(ls -A '$out' | wc -l) -eq 1 ]"
else
    skip "--csv /dev/full (no /dev/full)"
fi
# a directory nobody may write to: /proc holds for root too
if [ -d /proc/self ]; then
    "$EVADYN" run "$F" --csv /proc/evadyn-test.csv >"$tmp/stdout" 2>"$tmp/stderr"
    check "--csv into /proc: exit 2 with a message" \
        "[ \$? -eq 2 ] && grep -q '^evadyn: /proc/evadyn-test.csv: ' '$tmp/stderr'"
    check "--csv into /proc: nothing created" "[ ! -e /proc/evadyn-test.csv ]"
fi
if [ $root -eq 1 ]; then
    skip "read-only directory (running as root)"
else
    mkdir "$tmp/ro" && chmod 555 "$tmp/ro"
    "$EVADYN" run "$F" --csv "$tmp/ro/o.csv" --json "$tmp/ro/o.json" >/dev/null 2>"$tmp/stderr"
    check "read-only directory: exit 2" "[ \$? -eq 2 ]"
    check "read-only directory: says so" "grep -q 'Permission denied' '$tmp/stderr'"
    check "read-only directory: nothing in it" "[ -z \"\$(ls -A '$tmp/ro')\" ]"
fi
"$EVADYN" run "$F" --csv "$tmp/nodir/o.csv" >/dev/null 2>"$tmp/stderr"
check "missing output directory: exit 2 naming the file" \
    "[ \$? -eq 2 ] && grep -q '^evadyn: $tmp/nodir/o.csv: ' '$tmp/stderr'"
rm -rf "$out" && mkdir "$out"
"$EVADYN" run "$F" --csv "$out" >/dev/null 2>"$tmp/stderr"
check "--csv naming a directory: exit 2" "[ \$? -eq 2 ] && [ -z \"\$(ls -A '$out')\" ]"

# ---- hostile names in the outputs -------------------------------------------
# A scenario name and a joint NAME may hold quotes, backslashes, commas and
# backquotes; no output may let them out of their field (gnuplot runs `...`
# as a shell command even inside double quotes).
sed -e 's/^name = .*/name = x"; system("touch pwned1") `touch pwned2` \\ '"'"'q'"'"' $(touch pwned3) @m/' \
    -e 's/^\[joint.hip\]/[joint.hip,"`touch_pwned4`"]/' "$F" >names.eva
rm -rf "$out" && mkdir "$out"
"$EVADYN" run names.eva --set output.step=1 --csv "$out/n.csv" --json "$out/n.json" \
    --gnuplot "$out/n.gp" >/dev/null 2>"$tmp/stderr"
check "hostile names: the run goes through" "[ \$? -eq 0 ] && [ -s '$out/n.gp' ]"
check "hostile names: every backquote in a gnuplot command is escaped" \
    "! grep -v '^ *#' '$out/n.gp' | grep -q '[^\\\\]\`'"
check "hostile names: CSV header has 46 fields" \
    "head -n 1 '$out/n.csv' | awk -F'\"' '{ for (i = 1; i <= NF; i += 2) n += gsub(/,/, \",\", \$i) } END { exit !(n == 45) }'"
if command -v python3 >/dev/null 2>&1; then
    check "hostile names: CSV reads back with the joint name" \
        "python3 -c 'import csv,sys; h=next(csv.reader(open(sys.argv[1]))); sys.exit(not (len(h) == 46 and h[9] == \"hip,\\\"\`touch_pwned4\`\\\"_angle_deg\"))' '$out/n.csv'"
    check "hostile names: JSON parses and keeps the name" \
        "python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(not d[\"scenario\"].startswith(\"x\\\"; system(\"))' '$out/n.json'"
fi
if command -v gnuplot >/dev/null 2>&1; then
    (cd "$out" && gnuplot -e 'out="file"' n.gp >/dev/null 2>&1)
    check "hostile names: gnuplot runs none of them" "[ -z \"\$(ls '$out' | grep pwned)\" ] && [ ! -e pwned1 ] && [ ! -e pwned2 ]"
    check "hostile names: gnuplot still draws the figures" "[ -s '$out/n.png' ]"
else
    skip "hostile names under gnuplot (no gnuplot)"
fi

# ---- failure as a result ------------------------------------------------------
rm -rf "$out" && mkdir "$out"
"$EVADYN" run "$F" --set trajectory.radius=1.5 --csv "$out/p.csv" --json "$out/p.json" \
    >"$tmp/stdout" 2>"$tmp/stderr"
rc=$?
check "out of reach: exit 3" "[ $rc -eq 3 ]"
check "out of reach: time on stderr" "grep -Eq 't = [0-9.e+-]+ s' '$tmp/stderr'"
check "out of reach: a joint named on stderr" \
    "grep -Eq 'joint (ankle|knee|hip|shoulder|elbow|wrist)' '$tmp/stderr'"
hdr=$(head -n 1 "$out/p.csv" 2>/dev/null)
rows=$(($(wc -l <"$out/p.csv" 2>/dev/null || echo 1) - 1))
check "out of reach: CSV header" "[ \"\${hdr%%,*}\" = t_s ]"
check "out of reach: partial rows kept (more than 0, fewer than 1001)" \
    "[ $rows -gt 0 ] && [ $rows -lt 1001 ]"
fail_t=$(sed -n 's/.*t = \([0-9.e+-]*\) s.*/\1/p' "$tmp/stderr" | head -n 1)
check "out of reach: last row before the failure time" \
    "[ -n '$fail_t' ] && tail -n 1 '$out/p.csv' | awk -F, -v ft='$fail_t' '{ t = \$1 } END { exit !(NR == 1 && t != \"\" && t + 0 <= ft + 0) }'"
check "out of reach: JSON status failed" "grep -q '\"status\": *\"failed\"' '$out/p.json'"
check "out of reach: JSON failure record" "grep -q '\"failure\": *{' '$out/p.json'"
check "out of reach: no temporaries" "[ \$(ls -A '$out' | wc -l) -eq 2 ]"

e2e_end e2e_hostile

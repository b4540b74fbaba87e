#!/bin/sh
# End-to-end: the crew member and the payload (SPEC §10) through the real
# binary: `model --write` round trips; the study presets give the same CSV
# with model.file and with the equivalent [crew]; a [payload] changes the
# run and says so in every output; bad [crew] values are file:line:col
# errors; the model's SHA-256 is sha256sum's.
. "$(dirname "$0")/lib_e2e.sh"

# --- model --write: the written file describes the same bodies
"$EVADYN" model ../presets/sts63-fixed.eva --write "$tmp/w.sd" >"$tmp/m.out" 2>"$tmp/err"
check "write: exit 0" "[ $? -eq 0 ]"
check "write: file written" "[ -s '$tmp/w.sd' ]"
"$EVADYN" model "$tmp/w.sd" | sed 1d >"$tmp/w.list"
"$EVADYN" model ../presets/astronaut.sd | sed 1d >"$tmp/a.list"
check "write: same bodies as astronaut.sd" "cmp -s '$tmp/w.list' '$tmp/a.list'"
check "write: same statements as astronaut.sd" \
    "[ \"\$(grep -v '^#' '$tmp/w.sd' | grep -v '^\$')\" = \"\$(grep -v '^#' ../presets/astronaut.sd | grep -v '^\$')\" ]"
check "model: prints the digest sha256sum computes" \
    "grep -q \"model sha256: \$(sha256sum ../presets/astronaut.sd | cut -c1-64)\" '$tmp/m.out'"
"$EVADYN" model ../presets/sts63-fixed.eva --write - >"$tmp/w2.sd"
check "write -: the .sd on standard output" "cmp -s '$tmp/w.sd' '$tmp/w2.sd'"
"$EVADYN" model ../presets/sts63-fixed.eva --write /nonexistent-dir/x.sd >"$tmp/o" 2>"$tmp/err"
check "write: bad path is exit 2" "[ $? -eq 2 ]"
check "write: bad path prints nothing" "[ ! -s '$tmp/o' ]"

# --- the written model runs exactly like the shipped one
sed "s|^file = astronaut.sd|file = $tmp/w.sd|" ../presets/sts63-fixed.eva >"$tmp/fixed-w.eva"
"$EVADYN" run ../presets/sts63-fixed.eva --csv "$tmp/a.csv"
"$EVADYN" run "$tmp/fixed-w.eva" --csv "$tmp/w.csv"
check "round trip: same CSV" "cmp -s '$tmp/a.csv' '$tmp/w.csv'"

# --- the study presets on the equivalent [crew]: the same CSV, byte for byte
to_crew() { # scenario -> the same scenario with [crew] 1.78 m, 80 kg, male
    sed 's|^file = astronaut.sd.*$||; s|^\[model\]|[crew]\nstature = 1.78\nmass = 80\nsex = male\n\n[model]|' "$1"
}
for p in fixed compliant; do
    to_crew ../presets/sts63-$p.eva >"$tmp/crew-$p.eva"
    "$EVADYN" run ../presets/sts63-$p.eva --csv "$tmp/$p-file.csv"
    "$EVADYN" run "$tmp/crew-$p.eva" --csv "$tmp/$p-crew.csv" 2>"$tmp/err"
    check "$p: [crew] 1.78/80/male gives the model.file CSV" "cmp -s '$tmp/$p-file.csv' '$tmp/$p-crew.csv'"
    check "$p: no warning" "[ ! -s '$tmp/err' ]"
done
"$EVADYN" run "$tmp/crew-fixed.eva" >"$tmp/t"
check "crew table: the crew line" "grep -q '^crew      1.78 m, 80 kg, male' '$tmp/t'"
check "crew table: the model is [crew]" "grep -q '^model     \[crew\]' '$tmp/t'"

# --- [crew] with model.file: one error naming both lines
printf '[crew]\nstature = 1.7\nmass = 70\n' >"$tmp/both.eva"
cat ../presets/sts63-fixed.eva >>"$tmp/both.eva"
"$EVADYN" run "$tmp/both.eva" >"$tmp/o" 2>"$tmp/err"
check "both: exit 2" "[ $? -eq 2 ]"
fl=$(grep -n '^file = ' "$tmp/both.eva" | cut -d: -f1)
check "both: FILE:1:1 names both lines" "grep -q \"both.eva:1:1: \[crew\] (line 1) and model.file (line $fl) exclude each other\" '$tmp/err'"

# --- values no human has: FILE:LINE:COL errors; outside NASA's range: a warning
bad_value() { # name key value pattern
    sed "0,/^$2 = .*/s||$2 = $3|" ../presets/crew-large.eva >"$tmp/bad.eva" # [crew]'s, the first
    line=$(grep -n -m1 "^$2 = " "$tmp/bad.eva" | cut -d: -f1)
    "$EVADYN" run "$tmp/bad.eva" >"$tmp/o" 2>"$tmp/err"
    rc=$?
    check "$1: exit 2" "[ $rc -eq 2 ]"
    check "$1: FILE:$line:COL" "grep -q \"bad.eva:$line:[0-9]*: key 'crew.$2'.*$4\" '$tmp/err'"
}
bad_value "stature 0.5" stature 0.5 "> 0.5 and < 2.5"
bad_value "stature 2.6" stature 2.6 "> 0.5 and < 2.5"
bad_value "mass 20" mass 20 "> 20 and < 250"
bad_value "mass 300" mass 300 "> 20 and < 250"
bad_value "sex" sex other "male or female"
sed 's|^stature = .*|stature = 1.40|' ../presets/crew-large.eva >"$tmp/short.eva"
"$EVADYN" run "$tmp/short.eva" --json "$tmp/short.json" --table >"$tmp/t" 2>"$tmp/err"
check "stature 1.40: runs" "[ -s '$tmp/t' ]"
check "stature 1.40: warning on stderr" "grep -q 'warning: .*1.4 m is outside NASA' '$tmp/err'"
check "stature 1.40: warning in the table" "grep -q '^warning   crew stature 1.4 m' '$tmp/t'"
check "stature 1.40: warning in the JSON" "grep -q '\"warnings\": \[\"crew stature 1.4 m' '$tmp/short.json'"

# --- [payload]: a different payload is a different run, and says so
printf '\n[payload]\nmass = 600\n' >>"$tmp/crew-fixed.eva"
"$EVADYN" run "$tmp/crew-fixed.eva" --csv "$tmp/p.csv" --json "$tmp/p.json" --sto "$tmp/p.sto" --table >"$tmp/t"
check "payload: the table says 600 kg" "grep -q '^payload   600 kg' '$tmp/t'"
check "payload: the JSON says 600 kg" "grep -q '\"mass_kg\": 600' '$tmp/p.json'"
check "payload: the .sto header says 600 kg" "grep -q '^inputs: .*payload 600 kg' '$tmp/p.sto'"
check "payload: the torques differ" "! cmp -s '$tmp/p.csv' '$tmp/fixed-crew.csv'"
"$EVADYN" run ../presets/sts63-fixed.eva --set payload.mass=600 --csv "$tmp/p2.csv"
check "payload: --set on model.file gives the same run" "cmp -s '$tmp/p.csv' '$tmp/p2.csv'"

# --- the crew presets written as .sd run the same
for w in small large; do
    "$EVADYN" model ../presets/crew-$w.eva --write "$tmp/$w.sd" >/dev/null
    sed '/^\[crew\]/,/^$/d' ../presets/crew-$w.eva | sed "s|^\[model\]|[model]\nfile = $tmp/$w.sd|" \
        >"$tmp/$w-file.eva"
    "$EVADYN" run ../presets/crew-$w.eva --csv "$tmp/$w-a.csv" 2>/dev/null
    "$EVADYN" run "$tmp/$w-file.eva" --csv "$tmp/$w-b.csv" 2>/dev/null
    check "crew-$w: its written .sd gives the same CSV" "[ -s '$tmp/$w-a.csv' ] && cmp -s '$tmp/$w-a.csv' '$tmp/$w-b.csv'"
done

# --- a sweep over the crew rebuilds the body in every cell
"$EVADYN" sweep ../presets/crew-large.eva --vary crew.stature=1.6:1.94:3 --jobs 1 --csv "$tmp/sw.csv" \
    >/dev/null 2>&1
check "sweep crew.stature: three different cells" \
    "[ \$(awk -F, 'NR > 1 { print \$6 }' '$tmp/sw.csv' | sort -u | wc -l) -eq 3 ]"
"$EVADYN" sweep ../presets/sts63-fixed.eva --vary payload.mass=0:1200:2 --jobs 1 --csv "$tmp/sw2.csv" \
    >/dev/null 2>&1
check "sweep payload.mass: the torques differ" \
    "[ \"\$(sed -n 2p '$tmp/sw2.csv' | cut -d, -f3-)\" != \"\$(sed -n 3p '$tmp/sw2.csv' | cut -d, -f3-)\" ]"

# --- a [crew] scenario saved in another directory loads from there
mkdir -p "$tmp/elsewhere"
printf 'load ../presets/crew-large.eva\nset crew.mass 85\nset payload.grip 0.5 0.1\nsave %s\nload %s\nget crew.mass\nget payload.grip\nrun\n' \
    "$tmp/elsewhere/s.eva" "$tmp/elsewhere/s.eva" | "$EVADYN" script - >"$tmp/o" 2>"$tmp/err"
check "save elsewhere: reloads" "[ $? -eq 0 ] && grep -q '^crew.mass = 85' '$tmp/o' && grep -q '^payload.grip = 0.5 0.1' '$tmp/o'"
check "save elsewhere: no model file written in" "! grep -q '^file' '$tmp/elsewhere/s.eva'"

e2e_end e2e_crew

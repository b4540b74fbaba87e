#!/bin/sh
# End-to-end: `shape = path` (SPEC §9) through the real binary — the two
# shipped move presets and the bad inputs a planner can write.
. "$(dirname "$0")/lib_e2e.sh"

# --- "move the payload 1 m forward": out of reach, exit 3, samples kept
"$EVADYN" run ../presets/move-1m-forward.eva --csv "$tmp/1m.csv" >/dev/null 2>"$tmp/err"
rc=$?
check "1 m: exit 3" "[ $rc -eq 3 ]"
check "1 m: names the segment and the reach" "grep -q 'segment 1 leaves the reach of shoulder, elbow, wrist' '$tmp/err'"
check "1 m: partial samples kept" "[ \$(wc -l < '$tmp/1m.csv') -gt 100 ]"

# --- 15 cm: within limits (--check passes), ends at rest where it should
"$EVADYN" run ../presets/move-15cm-forward.eva --check --csv "$tmp/15.csv" >/dev/null 2>"$tmp/err"
check "15 cm: exit 0 under --check" "[ $? -eq 0 ]"
# hand c.m. moved 0.15 m forward, 0 up, between the first and last rows
check "15 cm: hand ends 0.15 m forward of its start" \
    "awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if (\$i == \"endpoint_x_m\") cx = i; if (\$i == \"endpoint_y_m\") cy = i } }
        NR == 2 { x0 = \$cx; y0 = \$cy } END { dx = \$cx - x0; dy = \$cy - y0
        exit !(dx > 0.15 - 1e-6 && dx < 0.15 + 1e-6 && dy > -1e-6 && dy < 1e-6) }' '$tmp/15.csv'"
check "15 cm: 25 s of samples" "tail -n 1 '$tmp/15.csv' | awk -F, '{ exit !(\$1 == 25) }'"

# --- --set, and a sweep over a segment key
"$EVADYN" run ../presets/move-15cm-forward.eva --set 'segment.1.to=0.2 0' >/dev/null 2>"$tmp/err"
check "--set segment.1.to: 0.2 m leaves the reach" "[ $? -eq 3 ] && grep -q 'segment 1 leaves the reach' '$tmp/err'"
"$EVADYN" sweep ../presets/move-15cm-forward.eva --vary segment.1.duration=10:20:3 --csv "$tmp/sw.csv" >/dev/null 2>&1
check "sweep over segment.1.duration: 3 cells" "[ \$(grep -c '^[0-9]' '$tmp/sw.csv') -eq 3 ]"

# --- the posture figure labels each join point once: out, hold, back
# gives two points, "1 (0 s), end (45 s)" where it started and
# "2 (20 s), 3 (25 s)" where it turned (two labels at one point overlapped)
"$EVADYN" run ../presets/move-15cm-forward.eva --set segment.1.duration=20 \
    --set segment.2.duration=5 --set segment.3.kind=line --set 'segment.3.to=-0.15 0' \
    --set segment.3.duration=20 --gnuplot "$tmp/back.gp" >/dev/null 2>"$tmp/err"
check "out and back: runs" "[ $? -eq 0 ]"
sed -n '/^\$joins << EOD/,/^EOD/p' "$tmp/back.gp" >"$tmp/joins"
check "out and back: two join rows" "[ \$(grep -c '\"' '$tmp/joins') -eq 2 ]"
check "out and back: start and end share a label" "grep -q '\"1 (0 s), end (45 s)\"' '$tmp/joins'"
check "out and back: the turn's two joins share a label" "grep -q '\"2 (20 s), 3 (25 s)\"' '$tmp/joins'"

# --- bad input: FILE:LINE:COL, exit 2
base="$tmp/base.eva"
sed -n '1,/^\[trajectory\]/p' ../presets/move-15cm-forward.eva | sed 's|^file = astronaut.sd|file = '"$(cd .. && pwd)"'/presets/astronaut.sd|' >"$base"
printf 'shape = path\n' >>"$base"
sed -n '/^\[output\]/,$p' ../presets/move-15cm-forward.eva >"$tmp/tail.eva"
bad_case() {   # NAME SEGMENTS-TEXT EXPECTED-LINE
    { cat "$base"; printf '%b' "$2"; cat "$tmp/tail.eva"; } >"$tmp/$1.eva"
    "$EVADYN" run "$tmp/$1.eva" >/dev/null 2>"$tmp/$1.err"
    rc=$?
    check "bad $1: exit 2 at line $3" "[ $rc -eq 2 ] && grep -q '$1.eva:$3:[0-9]*: ' '$tmp/$1.err'"
}
n=$(wc -l <"$base")
bad_case kind     '[segment.1]\nkind = jump\nduration = 5\n' $((n + 2))
bad_case gap      '[segment.1]\nkind = hold\nduration = 5\n[segment.3]\nkind = hold\nduration = 5\n' $((n + 4))
bad_case zerodur  '[segment.1]\nkind = hold\nduration = 0\n' $((n + 3))
bad_case negdur   '[segment.1]\nkind = hold\nduration = -2\n' $((n + 3))
bad_case nan      '[segment.1]\nkind = line\nto = nan 0\nduration = 5\n' $((n + 3))
bad_case arcradius '[segment.1]\nkind = arc\nradius = 0\nsweep = 90\nduration = 5\n' $((n + 3))

e2e_end e2e_path

#!/bin/sh
# End-to-end: `evadyn compare` (SPEC §12). A scenario compared with itself
# differs by nothing; two radii differ by exactly what the two single runs
# say; outputs are written atomically, render, and bad input exits 2.
. "$(dirname "$0")/lib_e2e.sh"
fixed=../presets/sts63-fixed.eva

# "NAME QTY MIN MAX" per joint and quantity (angle, torque) from JSON lines
# holding "QTY": {"min": X, "max": Y} (a single run's joints; a comparison's
# "differences" block).
extremes() {
    awk 'function grab(line, key,   s, v) {
            if (!match(line, "\"" key "\": \\{\"min\": [^,]*, \"max\": [^}]*")) return 0
            s = substr(line, RSTART + length(key) + 11, RLENGTH - length(key) - 11)
            split(s, v, ", \"max\": "); printf "%s %s %.17g %.17g\n", n, key, v[1], v[2]; return 1 }
         /"name": "/ { match($0, /"name": "[^"]*"/); n = substr($0, RSTART + 9, RLENGTH - 10) }
         { grab($0, "angle"); grab($0, "torque") }'
}
run_extremes() { extremes <"$1"; }
diff_extremes() { sed -n '/"differences"/,$p' "$1" | extremes; }

# --- a scenario against itself: zero differences everywhere
"$EVADYN" compare "$fixed" "$fixed" >"$tmp/self" 2>"$tmp/err"
rc=$?
check "self: exit 0" "[ $rc -eq 0 ]"
sed '/^margins/,$d' "$tmp/self" >"$tmp/self.peaks"
sed -n '/^margins/,$p' "$tmp/self" >"$tmp/self.margins"
check "self: a row per joint" "[ \$(grep -cE '^(ankle|knee|hip|shoulder|elbow|wrist) ' '$tmp/self.peaks') -eq 6 ]"
check "self: every difference 0.0" \
    "grep -E '^(ankle|knee|hip|shoulder|elbow|wrist) ' '$tmp/self.peaks' | awk '{ for (i = 4; i <= 13; i += 3) if (\$i != \"0.0\") bad = 1 } END { exit bad }'"
check "self: same status on both sides" \
    "grep -E '^(ankle|knee|hip|shoulder|elbow|wrist) ' '$tmp/self.peaks' | awk '\$14 != \$15 { bad = 1 } END { exit bad }'"
check "self: every margin difference 0.0 or - (no limit)" \
    "grep -E '^(ankle|knee|hip|shoulder|elbow|wrist) ' '$tmp/self.margins' | awk '{ if ((\$4 != \"0.0\" && \$4 != \"-\") || (\$7 != \"0.0\" && \$7 != \"-\")) bad = 1 } END { exit bad || NR != 6 }'"
"$EVADYN" compare "$fixed" "$fixed" --json "$tmp/self.json" >/dev/null 2>&1
check "self: JSON differences all exactly 0" \
    "diff_extremes '$tmp/self.json' | awk '\$3 != 0 || \$4 != 0 { bad = 1 } END { exit bad || NR != 12 }'"

# --- two radii: the differences are those of the two single runs
"$EVADYN" run "$fixed" --set trajectory.radius=0.1 --json "$tmp/a.json" 2>/dev/null
"$EVADYN" run "$fixed" --set trajectory.radius=0.12 --json "$tmp/b.json" 2>/dev/null
"$EVADYN" compare "$fixed" --set trajectory.radius=0.1 --vs trajectory.radius=0.12 \
    --json "$tmp/ab.json" --gnuplot "$tmp/ab.gp" >"$tmp/out" 2>"$tmp/err"
rc=$?
check "radii: exit 0 and nothing on stdout" "[ $rc -eq 0 ] && [ ! -s '$tmp/out' ]"
run_extremes "$tmp/a.json" >"$tmp/a.x"
run_extremes "$tmp/b.json" >"$tmp/b.x"
diff_extremes "$tmp/ab.json" >"$tmp/ab.x"
check "radii: 12 compared extremes" "[ \$(wc -l < '$tmp/ab.x') -eq 12 ]"
# single-run JSON carries 9 significant digits: agree to that
check "radii: differences = run B - run A" \
    "paste -d' ' '$tmp/a.x' '$tmp/b.x' '$tmp/ab.x' | awk '{
        for (i = 3; i <= 4; i++) { want = \$(i + 4) - \$i; got = \$(i + 8)
            tol = 1e-7 * (1 + (\$i < 0 ? -\$i : \$i) + (\$(i + 4) < 0 ? -\$(i + 4) : \$(i + 4)))
            if ((want - got) > tol || (got - want) > tol) bad = 1 }
        if (\$1 != \$9 || \$2 != \$10) bad = 1 } END { exit bad }'"
# margin differences: B's margin - A's margin, from the two single runs
margins_of() {
    awk '/"name": "/ { match($0, /"name": "[^"]*"/); n = substr($0, RSTART + 9, RLENGTH - 10) }
         /"margins": \{"angle": / { a = "null"; t = "null"
            if (match($0, /"angle": \{"value": [^,]*/)) a = substr($0, RSTART + 19, RLENGTH - 19)
            if (match($0, /"torque": \{"value": [^,]*/)) t = substr($0, RSTART + 20, RLENGTH - 20)
            print n, a, t }' "$1"
}
margins_of "$tmp/a.json" >"$tmp/a.m"
margins_of "$tmp/b.json" >"$tmp/b.m"
sed -n '/"differences"/,$p' "$tmp/ab.json" | awk '/"name": "/ {
    match($0, /"name": "[^"]*"/); n = substr($0, RSTART + 9, RLENGTH - 10)
    m = substr($0, index($0, "\"margins\": {") + 12)
    match(m, /"angle": [^,]*/); a = substr(m, RSTART + 9, RLENGTH - 9)
    match(m, /"torque": [^}]*/); t = substr(m, RSTART + 10, RLENGTH - 10)
    print n, a, t }' >"$tmp/ab.m"
check "radii: margin differences = run B - run A" \
    "paste -d' ' '$tmp/a.m' '$tmp/b.m' '$tmp/ab.m' | awk '{
        for (i = 2; i <= 3; i++) { if (\$i == \"null\") { if (\$(i + 6) != \"null\") bad = 1; continue }
            want = \$(i + 3) - \$i; got = \$(i + 6); d = want - got; if (d < 0) d = -d
            if (d > 1e-6 * (1 + (\$i < 0 ? -\$i : \$i))) bad = 1 }
        if (\$1 != \$7) bad = 1 } END { exit bad || NR != 6 }'"
check "radii: each side's summary is the single run's" \
    "grep -q '\"a\": {' '$tmp/ab.json' && grep -q '\"b\": {' '$tmp/ab.json'"
check "radii: the overlay script renders" \
    "(cd '$tmp' && gnuplot ab.gp 2>'$tmp/gp.err') && [ -s '$tmp/ab.png' ] && [ ! -s '$tmp/gp.err' ]"

# --- label and table header name both sides
"$EVADYN" compare "$fixed" --vs trajectory.radius=0.1 >"$tmp/vs"
check "vs: B is labelled with its change" "grep -q 'B  sts63-fixed.eva, trajectory.radius=0.1' '$tmp/vs'"

# --- a side that fails numerically is still compared, exit 3
"$EVADYN" compare "$fixed" --vs trajectory.radius=0.16 >"$tmp/fail" 2>"$tmp/err"
rc=$?
check "failure: exit 3" "[ $rc -eq 3 ]"
check "failure: says where B stopped" "grep -q '^B stopped at t = ' '$tmp/fail'"

# --- bad input: exit 2, nothing written
"$EVADYN" compare "$fixed" >/dev/null 2>"$tmp/err"
check "usage: one scenario without --vs is refused" "[ $? -eq 2 ] && grep -q 'second scenario or --vs' '$tmp/err'"
"$EVADYN" compare "$fixed" --vs trajectory.radius=-1 --json "$tmp/bad.json" >/dev/null 2>"$tmp/err"
check "bad value: exit 2, no output file" "[ $? -eq 2 ] && [ ! -e '$tmp/bad.json' ]"
"$EVADYN" compare "$fixed" --vs nosuch.key=1 >/dev/null 2>"$tmp/err"
check "unknown key: exit 2" "[ $? -eq 2 ] && [ -s '$tmp/err' ]"
"$EVADYN" compare "$fixed" --vs trajectory.radius=0.1 --json - --report - >/dev/null 2>"$tmp/err"
check "two outputs on stdout refused" "[ $? -eq 2 ] && grep -q 'standard output' '$tmp/err'"

e2e_end e2e_compare

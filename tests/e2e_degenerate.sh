#!/bin/sh
# End-to-end: degenerate models (issue #16, absurd physics). A model the
# equations cannot be solved for, or not to any meaning, is bad input:
# exit 2 with FILE:LINE:COL at what to change, nothing written. What can
# be solved is solved: a fixed run of a massless or tiny model has its
# kinematics and torques scaled by the masses (Kane's equations are linear
# in them). And a .sd number that is not one is reported at the token.
. "$(dirname "$0")/lib_e2e.sh"
cp "$here/../presets/astronaut.sd" "$here/../presets/sts63-fixed.eva" \
    "$here/../presets/sts63-compliant.eva" "$tmp/"
cd "$tmp" || exit 1

# the astronaut with every mass and inertia times $1
scaled() {
    awk -v s="$1" '/^ *mass =/ { printf "  mass = %.10g\n", $3 * s; next }
        /^ *inertia =/ { printf "  inertia = %.10g %.10g %.10g\n", $3 * s, $4 * s, $5 * s; next }
        { print }' astronaut.sd
}
on() { sed "s/^file = astronaut.sd/file = $2/" "$3" >"$1"; }
scaled 1e-12 >tiny.sd
scaled 0 >zero.sd
on tiny-c.eva tiny.sd sts63-compliant.eva
on zero-c.eva zero.sd sts63-compliant.eva
on tiny-f.eva tiny.sd sts63-fixed.eva
on zero-f.eva zero.sd sts63-fixed.eva

# ---- compliant runs of models that cannot be integrated: refused at a
# compliant joint's mode = compliant, with mode = fixed as the way out
for m in tiny zero; do
    "$EVADYN" run $m-c.eva --csv $m.csv >out.txt 2>err.txt
    check "$m masses, compliant: exit 2" "[ \$? -eq 2 ]"
    check "$m masses, compliant: nothing on stdout, no CSV" "[ ! -s out.txt ] && [ ! -e $m.csv ]"
    line=$(grep -n '^mode = compliant' $m-c.eva | head -1 | cut -d: -f1)
    check "$m masses, compliant: FILE:LINE:COL at a mode = compliant (line $line or later)" \
        "grep -q \"^evadyn: $m-c.eva:[0-9]*:8: key 'joint\\.[a-z]*\\.mode': compliant, but\" err.txt && [ \$(cut -d: -f3 err.txt) -ge $line ]"
    check "$m masses, compliant: the hint" "grep -q 'or use mode = fixed' err.txt"
done
check "massless: says there is no mass or inertia" \
    "$EVADYN run zero-c.eva 2>&1 | grep -q 'has no mass or inertia (model zero.sd)'"
check "tiny: says how little inertia and how uncertain the accelerations" \
    "$EVADYN run tiny-c.eva 2>&1 | grep -q 'moves only [0-9.e+-]* kg\\*m^2 (model tiny.sd), so the solver gives its acceleration only to'"

# ---- fixed runs of the same models: solved, torques scaled by the masses
"$EVADYN" run sts63-fixed.eva --csv ref.csv >/dev/null
for m in tiny zero; do
    "$EVADYN" run $m-f.eva --csv $m-f.csv >/dev/null 2>err.txt
    check "$m masses, fixed: exit 0 (the kinematics need no mass)" "[ \$? -eq 0 ]"
done
f=$(awk -F, 'NR == FNR { if (FNR > 1) for (i = 2; i <= NF; i++) r[FNR, i] = $i; next }
    FNR == 1 { for (i = 1; i <= NF; i++) { a[i] = $i ~ /_angle_deg$/; t[i] = $i ~ /_torque_Nm$/ }; next }
    { for (i = 2; i <= NF; i++) {
        if (a[i] && $i != r[FNR, i]) bad++
        if (t[i]) { d = $i - 1e-12 * r[FNR, i]; if (d < 0) d = -d; if (d > m) m = d }
        if (t[i] && r[FNR, i] + 0 > p) p = r[FNR, i] + 0 } }
    END { printf "%d %.3g %.3g", bad, m, p }' ref.csv tiny-f.csv)
check "tiny masses, fixed: the same angles, torques 1e-12 of the astronaut's (bad, err, peak: $f)" \
    "echo $f | awk '{ exit !(\$1 == 0 && \$2 <= 1e-20 * \$3 + 1e-30) }'"
check "massless, fixed: every torque 0" \
    "awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) t[i] = \$i ~ /_torque_Nm\$/; next }
        { for (i in t) if (t[i] && \$i + 0 != 0) exit 1 }' zero-f.csv"

# ---- a zero-length forearm: the elbow and wrist turn about one point, so
# the arm is singular in every posture; at the model's body, both named
awk '/^body = forearm/ { f = 1 } /^body = hand/ { h = 1; f = 0 }
    f && /bodytojoint/ { $0 = "  bodytojoint = 0 0 0" }
    h && /inbtojoint/ { $0 = "  inbtojoint = 0 0 0"; h = 0 } { print }' astronaut.sd >short.sd
on short.eva short.sd sts63-fixed.eva
hline=$(grep -n '^body = hand' short.sd | cut -d: -f1)
"$EVADYN" run short.eva --csv short.csv >out.txt 2>err.txt
check "zero-length forearm: exit 2" "[ \$? -eq 2 ]"
check "zero-length forearm: at short.sd:$hline:1, elbow and wrist named" \
    "grep -q \"^evadyn: short.sd:$hline:1: the pins of driven joints 'elbow' and 'wrist' are at the same point in every posture\" err.txt"
check "zero-length forearm: nothing written" "[ ! -s out.txt ] && [ ! -e short.csv ]"

# ---- 'mass = x': at the x, saying a number was expected
sed 's/^  mass = 6.928$/  mass = x/' astronaut.sd >x.sd
line=$(grep -n '^  mass = x' x.sd | cut -d: -f1)
"$EVADYN" model x.sd >/dev/null 2>err.txt
check "mass = x: exit 2" "[ \$? -eq 2 ]"
check "mass = x: at the x ($line:10), a number expected" \
    "grep -q \"^evadyn: x.sd:$line:10: 'mass' takes 1 number (kg): expected a number, found 'x'\" err.txt"

e2e_end e2e_degenerate

#!/bin/sh
# End-to-end: a compliant joint's stiffness and damping are bounded by what
# the solver's tolerances can represent (issue #16, absurd physics). The
# bound is 1 N*m / (atol + rtol*|q|) for stiffness and 1 N*m / atol for
# damping; sts63-compliant's hip (start -53.5 deg, rtol 1e-8, atol 1e-10)
# gives 1.06e8 N*m/rad. Just below it the spring behaves like mode = fixed.
. "$(dirname "$0")/lib_e2e.sh"
cp "$here/../presets/astronaut.sd" "$here/../presets/sts63-compliant.eva" "$tmp/"
cd "$tmp" || exit 1
C=sts63-compliant.eva
# the bound computed here from the stated formula, not copied from a run
kmax=$(awk 'BEGIN { printf "%.3g", 1 / (1e-10 + 1e-8 * 53.5 * atan2(0, -1) / 180) }')

# just below the bound: runs, and every joint's torque is within the
# stated 1 N*m of the same scenario with the hip fixed (after the first
# second: the spring starts relaxed, so it rings while it takes up the load)
"$EVADYN" run "$C" --set joint.hip.mode=fixed --csv fixed.csv >/dev/null
"$EVADYN" run "$C" --set joint.hip.stiffness=1e8 --csv stiff.csv >/dev/null 2>err.txt
check "stiffness 1e8 (below $kmax): exit 0" "[ \$? -eq 0 ]"
maxdiff=$(awk -F, 'NR == FNR { if (FNR > 1) for (i = 1; i <= NF; i++) f[FNR, i] = $i; next }
    FNR == 1 { for (i = 1; i <= NF; i++) if ($i ~ /_torque_Nm$/) tc[i] = 1; next }
    $1 >= 1 { for (i in tc) { d = $i - f[FNR, i]; if (d < 0) d = -d; if (d > m) m = d } }
    END { printf "%.6g", m + 0 }' fixed.csv stiff.csv)
check "stiffness 1e8: torques within 1 N*m of mode = fixed (max $maxdiff)" \
    "awk 'BEGIN { exit !($maxdiff < 1) }'"
check "stiffness 1e8: as many samples as mode = fixed" \
    "[ \$(wc -l <stiff.csv) -eq \$(wc -l <fixed.csv) ]"

# above the bound, and the values issue #16 found: refused before running
for k in 1.1e8 1e13 1e50 1e300; do
    "$EVADYN" run "$C" --set joint.hip.stiffness=$k --csv out.csv >/dev/null 2>err.txt
    check "stiffness $k: exit 2" "[ \$? -eq 2 ]"
    check "stiffness $k: message names the --set, the key, the bound and mode = fixed" \
        "grep -q \"^evadyn: --set joint.hip.stiffness=$k: key 'joint.hip.stiffness'.*largest meaningful value is $kmax.*mode = fixed\" err.txt"
    check "stiffness $k: nothing written" "[ ! -e out.csv ]"
done
# per side as written even where both sides together overflow a double
"$EVADYN" run "$C" --set joint.hip.stiffness=1.5e308 >/dev/null 2>err.txt
check "stiffness 1.5e308 (both sides: over DBL_MAX): the value as given" \
    "grep -q \"key 'joint.hip.stiffness': 1.5e+308 N\*m/rad is too stiff\" err.txt"
"$EVADYN" run "$C" --set joint.hip.damping=1e11 >/dev/null 2>err.txt
check "damping 1e11 (above 1 N*m / atol = 1e10): exit 2" "[ \$? -eq 2 ]"
check "damping 1e11: message with the bound" \
    "grep -q \"key 'joint.hip.damping'.*largest meaningful value is 1e+10.*mode = fixed\" err.txt"

# the bound follows the tolerances: rtol 1e-6 lowers it a hundredfold
k6=$(awk 'BEGIN { printf "%.3g", 1 / (1e-10 + 1e-6 * 53.5 * atan2(0, -1) / 180) }')
"$EVADYN" run "$C" --set solver.rtol=1e-6 --set joint.hip.stiffness=1e7 >/dev/null 2>err.txt
check "rtol 1e-6, stiffness 1e7: exit 2" "[ \$? -eq 2 ]"
check "rtol 1e-6: the bound is $k6" "grep -q \"largest meaningful value is $k6\" err.txt"

# a value in the file: the message points at the value's line and column
# (not at the [joint.hip] header)
awk '/^\[joint.hip\]/ { h = 1 } h && /^stiffness/ { sub(/= 150 /, "= 1e50 "); h = 0 } { print }' \
    "$C" >big.eva
line=$(grep -n '^stiffness = 1e50' big.eva | cut -d: -f1)
col=$(grep '^stiffness = 1e50' big.eva | awk '{ print index($0, "1e50") }')
"$EVADYN" run big.eva >/dev/null 2>err.txt
check "stiffness 1e50 in the file: exit 2" "[ \$? -eq 2 ]"
check "stiffness 1e50 in the file: at $line:$col, the value" \
    "grep -q \"^evadyn: big.eva:$line:$col: key 'joint.hip.stiffness': 1e+50 \" err.txt"

# the suit's spring adds to the joint's: a suit stiffness that takes the sum
# over the bound is refused at its key, and the message gives the sum
"$EVADYN" run "$C" --set suit.model=custom --set joint.hip.suit_stiffness=1.1e8 >/dev/null 2>err.txt
check "suit_stiffness 1.1e8 (150 + 1.1e8 > $kmax): exit 2" "[ \$? -eq 2 ]"
check "suit_stiffness: the --set and the sum" \
    "grep -q \"^evadyn: --set joint.hip.suit_stiffness=1.1e8: key 'joint.hip.suit_stiffness': the spring of joint 'hip', 150 + suit 1.1e+08 = 1.1e+08 N\*m/rad.*largest meaningful sum is $kmax.*mode = fixed\" err.txt"
# just within the bound, the suit's spring about the start angle (so that it
# holds the joint where it is): runs
below=$(awk 'BEGIN { printf "%.6g", 0.999 / (1e-10 + 1e-8 * 53.5 * atan2(0, -1) / 180) - 150 }')
"$EVADYN" run "$C" --set suit.model=custom --set joint.hip.suit_stiffness=$below \
    --set joint.hip.suit_neutral=-53.5 \
    --set trajectory.revolutions=0.05 >/dev/null 2>err.txt
check "suit_stiffness $below + stiffness 150 just within the bound: runs" "[ \$? -eq 0 ]"
printf '\n[suit]\nmodel = emu\npressure = 1e12\n' | cat "$C" - >emu.eva
pline=$(grep -n '^pressure = 1e12' emu.eva | cut -d: -f1)
"$EVADYN" run emu.eva >/dev/null 2>err.txt
check "emu at 1e12 kPa: exit 2" "[ \$? -eq 2 ]"
check "emu at 1e12 kPa: at suit.pressure ($pline:12), the emu suit stiffness named" \
    "grep -q \"^evadyn: emu.eva:$pline:12: key 'suit.pressure': at 1e+12 kPa .*emu suit\" err.txt"
"$EVADYN" run "$C" --set suit.model=custom --set joint.hip.suit_hysteresis=1e9 >/dev/null 2>err.txt
check "suit_hysteresis 1e9 (1e9 / 0.05 rad/s > 1e10 damping): exit 2" "[ \$? -eq 2 ]"
check "suit_hysteresis: the damper's sum" \
    "grep -q \"key 'joint.hip.suit_hysteresis': the damper of joint 'hip', 30 + suit 1e+09 N\*m / 0.05 rad/s = 2e+10\" err.txt"

# a sweep's cells are checked too (they are edited after loading): cells
# past the bound are invalid, never run with wrong torques
"$EVADYN" sweep "$C" --vary joint.hip.stiffness=1e9:1e50:2 --csv sw.csv >/dev/null 2>err.txt
check "sweep of stiffness 1e9..1e50: exit 2 (no cell can run)" "[ \$? -eq 2 ]"
check "sweep: the cells' reason is the bound" "grep -q 'largest meaningful value is $kmax' err.txt"

e2e_end e2e_spring_bound

#!/bin/sh
# End-to-end: the load measures (SPEC §11) against the time series the same
# run writes — positive and negative work of every joint's muscle torque,
# recomputed from the CSV as the integral of muscle x angular velocity, and
# the torque impulse as the integral of |muscle| — and the suited preset's
# placeholders marked wherever a user sees them.
. "$(dirname "$0")/lib_e2e.sh"

for preset in sts63-suited sts63-compliant; do
    "$EVADYN" run ../presets/$preset.eva --csv "$tmp/$preset.csv" --json "$tmp/$preset.json" \
        >/dev/null 2>"$tmp/err"
    check "$preset: runs" "[ $? -eq 0 ]"
    for j in ankle knee hip shoulder elbow wrist; do
        # "W+ W- IMPULSE" from the JSON load block
        from_json=$(awk -v j="$j" '/"load": \{/ { inload = 1 }
            inload && index($0, "\"name\": \"" j "\"") { found = 1 }
            found && match($0, /"work_positive_J": [^,]*/) { wp = substr($0, RSTART + 19, RLENGTH - 19) }
            found && match($0, /"work_negative_J": [^,]*/) { wn = substr($0, RSTART + 19, RLENGTH - 19) }
            found && match($0, /"impulse_Nms": [^,]*/) { im = substr($0, RSTART + 15, RLENGTH - 15); print wp, wn, im; exit }' "$tmp/$preset.json")
        # the same integrals by trapezoids from the CSV (velocity deg/s -> rad/s)
        from_csv=$(awk -F, -v j="$j" 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == j "_velocity_degps") v = i
                                                 if ($i == j "_muscle_Nm") m = i } next }
            { t = $1; p = $m * $v * 3.14159265358979323846 / 180; a = ($m < 0 ? -$m : $m)
              if (NR > 2) { dt = t - t0; wp += 0.5 * dt * ((p0 > 0 ? p0 : 0) + (p > 0 ? p : 0))
                            wn += 0.5 * dt * ((p0 < 0 ? p0 : 0) + (p < 0 ? p : 0)); im += 0.5 * dt * (a0 + a) }
              t0 = t; p0 = p; a0 = a }
            END { printf "%.9g %.9g %.9g\n", wp, wn, im }' "$tmp/$preset.csv")
        check "$preset: $j work and impulse from the JSON = integrals of the CSV" \
            "echo '$from_json $from_csv' | awk '{ for (i = 1; i <= 3; i++) { d = \$i - \$(i + 3); if (d < 0) d = -d
                s = \$i < 0 ? -\$i : \$i; if (d > 1e-5 * s + 1e-6) bad = 1 } if (NF != 6) bad = 1 } END { exit bad }'"
    done
done
# --- the placeholders say so wherever a user sees them
"$EVADYN" run ../presets/sts63-suited.eva >"$tmp/table" 2>/dev/null
check "suited: the table marks the EMU values uncalibrated" "grep -q 'UNCALIBRATED' '$tmp/table'"
check "suited: the JSON marks them uncalibrated" "grep -q '\"uncalibrated\": true' '$tmp/sts63-suited.json'"
check "suited: --help says so" "\"$EVADYN\" --help | grep -q 'UNCALIBRATED'"
check "suited: the man page says so" "grep -qi 'uncalibrated' ../man/evadyn.1"
check "endurance index labelled an estimate" "grep -q 'estimate' '$tmp/table'"

e2e_end e2e_load

#!/bin/sh
# End-to-end: `evadyn sweep` as a planner or a CI job would call it — the
# CSV's rows and columns, shards that concatenate to the whole, --jobs that
# never change the bytes, the terminal map, the gnuplot map, and exit
# status 2 for bad input.
. "$(dirname "$0")/lib_e2e.sh"
unset SLURM_ARRAY_TASK_ID SLURM_ARRAY_TASK_MIN SLURM_ARRAY_TASK_COUNT SLURM_ARRAY_TASK_STEP SLURM_CPUS_PER_TASK

fixed=../presets/sts63-fixed.eva
vary="--vary trajectory.radius=0.05:0.3:4 --vary trajectory.period=5:20:3"

# --- the whole grid to a CSV file; the map on stdout
# shellcheck disable=SC2086
"$EVADYN" sweep "$fixed" $vary --csv "$tmp/out" >"$tmp/map" 2>"$tmp/err"
rc=$?
check "sweep: exit 0 (failed cells are results)" "[ $rc -eq 0 ]"
check "sweep: nothing on stderr when it is not a terminal" "[ ! -s '$tmp/err' ]"
hdr="index,trajectory.radius,trajectory.period,status,limiting_joint,limiting_quantity,worst_ratio"
for j in ankle knee hip shoulder elbow wrist; do hdr="$hdr,${j}_angle_ratio,${j}_torque_ratio"; done
check "csv: exact header" "[ \"\$(head -n 1 '$tmp/out')\" = '$hdr' ]"
check "csv: 12 combinations + header" "[ \$(wc -l < '$tmp/out') -eq 13 ]"
check "csv: 19 fields per row" "awk -F, 'NF != 19 { bad = 1 } END { exit bad }' '$tmp/out'"
check "csv: rows in index order 0..11" \
    "awk -F, 'NR > 1 && \$1 != NR - 2 { bad = 1 } END { exit bad }' '$tmp/out'"
check "csv: radius varies fastest, ends at TO exactly" \
    "[ \"\$(sed -n '2p;5p;14p' '$tmp/out' | cut -d, -f2 | tr '\n' ' ')\" = '0.05 0.3 ' ] &&
     [ \"\$(sed -n 13p '$tmp/out' | cut -d, -f2,3)\" = '0.3,20' ]"
check "csv: status words only" \
    "awk -F, 'NR > 1 && \$4 !~ /^(ok|exceeded|failed|invalid)\$/ { bad = 1 } END { exit bad }' '$tmp/out'"
# a row's status agrees with its worst ratio: ok <=> every ratio <= 1
check "csv: ok rows have worst_ratio <= 1, exceeded rows > 1" \
    "awk -F, 'NR > 1 && ((\$4 == \"ok\" && \$7 > 1) || (\$4 == \"exceeded\" && \$7 <= 1)) { bad = 1 } END { exit bad }' '$tmp/out'"
# the worst ratio is the largest of the joint columns, and names its column
check "csv: worst_ratio is the largest joint ratio" \
    "awk -F, 'NR == 1 { for (i = 8; i <= NF; i++) h[i] = \$i; next }
              \$7 != \"\" { m = -1; c = 0; for (i = 8; i <= NF; i++) if (\$i != \"\" && \$i + 0 > m) { m = \$i + 0; c = i }
                          if (m != \$7 + 0 || h[c] != \$5 \"_\" \$6 \"_ratio\") bad = 1 }
              END { exit bad }' '$tmp/out'"
check "csv: the legs have no torque limits (empty)" \
    "awk -F, 'NR > 1 && (\$9 != \"\" || \$11 != \"\" || \$13 != \"\") { bad = 1 } END { exit bad }' '$tmp/out'"
# each row equals a single run with the same settings
row=$(sed -n 6p "$tmp/out")     # index 4: radius 0.05, period 12.5
r=$(echo "$row" | cut -d, -f2); p=$(echo "$row" | cut -d, -f3); st=$(echo "$row" | cut -d, -f4)
"$EVADYN" run "$fixed" --set trajectory.radius="$r" --set trajectory.period="$p" --json "$tmp/one.json" >/dev/null 2>&1
check "csv: a row's status equals evadyn run's" "grep -q \"\\\"status\\\": *\\\"$st\\\"\" '$tmp/one.json'"

check "map: axis keys named" "grep -q 'columns: trajectory.radius' '$tmp/map' && grep -q 'rows:    trajectory.period' '$tmp/map'"
check "map: three rows of four cells" \
    "[ \$(grep -cE '^ *(5|12.5|20)  [.XF?]( [.XF?]){3}\$' '$tmp/map') -eq 3 ]"
check "map: the boundary per period" \
    "grep -q 'largest trajectory.radius within limits at each trajectory.period' '$tmp/map'"
check "map: outcome counts add up to 12" \
    "grep -E '^[0-9]+ ok, [0-9]+ exceeded, [0-9]+ failed, [0-9]+ invalid\$' '$tmp/map' |
     awk '{ exit !(\$1 + \$3 + \$5 + \$7 == 12) }'"

# --- --jobs never changes the bytes
# shellcheck disable=SC2086
"$EVADYN" sweep "$fixed" $vary --jobs 1 --csv "$tmp/j1" >/dev/null 2>&1
# shellcheck disable=SC2086
"$EVADYN" sweep "$fixed" $vary --jobs 2 --csv "$tmp/j2" >/dev/null 2>&1
# shellcheck disable=SC2086
"$EVADYN" sweep "$fixed" $vary --jobs=5 --csv "$tmp/j5" >/dev/null 2>&1
check "jobs: 1 and 2 give identical CSV" "cmp -s '$tmp/j1' '$tmp/j2'"
check "jobs: 5 (more than cores) identical too" "cmp -s '$tmp/j1' '$tmp/j5'"
check "jobs: equal to the default" "cmp -s '$tmp/j1' '$tmp/out'"

# --- shards: each one's rows are the whole sweep's rows, its report says it
# is a part (no map, no boundary), and `sweep merge` of the shards in any
# order gives the one-machine sweep byte for byte
for i in 1 2 3 4 5; do
    # shellcheck disable=SC2086
    "$EVADYN" sweep "$fixed" $vary --shard "$i/5" --csv "$tmp/s$i" >"$tmp/s$i.map" 2>&1 || bad "shard $i/5 exit status"
done
for i in 1 2 3 4 5; do grep -v '^#' "$tmp/s$i" | sed 1d; done >"$tmp/rows"
check "shards: their rows are the whole sweep's rows" "[ \"\$(sed 1d '$tmp/out')\" = \"\$(cat '$tmp/rows')\" ]"
check "shards: each has the header and says which shard it is" \
    "for i in 1 2 3 4 5; do head -n 1 \"$tmp/s\$i\" | grep -q \"^# evadyn sweep shard \$i/5: cells \" &&
     grep -q '^index,' \"$tmp/s\$i\" || exit 1; done"
check "shards: a shard's report is no map and no boundary" \
    "grep -q 'shard 2/5: cells 2..3 of 12' '$tmp/s2.map' && grep -q 'a part of the sweep' '$tmp/s2.map' &&
     ! grep -q '^largest' '$tmp/s2.map' && ! grep -q '^ *5  ' '$tmp/s2.map'"
mkdir -p "$tmp/one" "$tmp/merged"
fixed_abs=$(cd .. && pwd)/presets/sts63-fixed.eva
# shellcheck disable=SC2086
(cd "$tmp/one" && "$EVADYN" sweep "$fixed_abs" $vary --csv all.csv --gnuplot map.gp >table 2>&1)
(cd "$tmp/merged" && "$EVADYN" sweep merge ../s4 ../s2 ../s5 ../s1 ../s3 --csv all.csv --gnuplot map.gp >table 2>err)
rc=$?
check "merge: exit 0, nothing on stderr" "[ $rc -eq 0 ] && [ ! -s '$tmp/merged/err' ]"
check "merge: shuffled shards give the one-machine CSV byte for byte" "cmp -s '$tmp/one/all.csv' '$tmp/merged/all.csv'"
check "merge: and the gnuplot map byte for byte" "cmp -s '$tmp/one/map.gp' '$tmp/merged/map.gp'"
check "merge: and the report after its first line (runs, jobs, time)" \
    "[ \"\$(sed 1d '$tmp/one/table')\" = \"\$(sed 1d '$tmp/merged/table')\" ] &&
     head -n 1 '$tmp/merged/table' | grep -q '12 runs, merged from 5 shards'"
"$EVADYN" sweep merge "$tmp/s1" "$tmp/s2" "$tmp/s3" "$tmp/s5" --csv "$tmp/m.csv" >"$tmp/o" 2>"$tmp/e"
rc=$?
check "merge: a missing shard: exit 2, nothing written" "[ $rc -eq 2 ] && [ ! -e '$tmp/m.csv' ] && [ ! -s '$tmp/o' ]"
check "merge: the missing cells named" \
    "grep -q '^evadyn: sweep merge: cells 7..8 (2 cells, trajectory.radius=0.3, trajectory.period=12.5 to trajectory.radius=0.05, trajectory.period=20) are in none of the shards' '$tmp/e' && grep -q '^evadyn: sweep merge: 2 missing, 0 repeated of 12 cells; nothing written' '$tmp/e'"
"$EVADYN" sweep merge "$tmp/s1" "$tmp/s2" "$tmp/s3" "$tmp/s2" "$tmp/s4" "$tmp/s5" >"$tmp/o" 2>"$tmp/e"
rc=$?
check "merge: a repeated shard: exit 2, the repeated cells named" \
    "[ $rc -eq 2 ] && grep -q '^evadyn: sweep merge: cells 2..3 (2 cells, .*) are in both $tmp/s2 and $tmp/s2' '$tmp/e' && [ ! -s '$tmp/o' ]"
"$EVADYN" sweep merge "$tmp/out" >"$tmp/o" 2>"$tmp/e"
check "merge: a CSV that is no shard: exit 2, file:line:col" \
    "[ \$? -eq 2 ] && grep -q '^evadyn: $tmp/out:1:1: expected a shard CSV' '$tmp/e'"
sed '$d' "$tmp/s3" >"$tmp/cut"
"$EVADYN" sweep merge "$tmp/s1" "$tmp/s2" "$tmp/cut" "$tmp/s4" "$tmp/s5" >"$tmp/o" 2>"$tmp/e"
check "merge: a shard cut short: exit 2" "[ \$? -eq 2 ] && grep -q 'cut short' '$tmp/e'"
"$EVADYN" sweep "$fixed" --vary trajectory.radius=0.05:0.3:5 --shard 1/2 --csv "$tmp/other" >/dev/null 2>&1
"$EVADYN" sweep merge "$tmp/s1" "$tmp/other" >"$tmp/o" 2>"$tmp/e"
check "merge: shards of another sweep: exit 2" "[ \$? -eq 2 ] && grep -q 'a shard of another sweep' '$tmp/e'"
# shellcheck disable=SC2086
"$EVADYN" sweep "$fixed" $vary --shard 3/5 --set joint.hip.start=-50 --csv "$tmp/s3set" >/dev/null 2>&1
"$EVADYN" sweep merge "$tmp/s1" "$tmp/s2" "$tmp/s3set" "$tmp/s4" "$tmp/s5" >"$tmp/o" 2>"$tmp/e"
check "merge: a shard run with another --set: exit 2" \
    "[ \$? -eq 2 ] && grep -q '^evadyn: $tmp/s3set:[0-9]*:1: a shard of the same grid .* but from other inputs' '$tmp/e'"
# more shards than cells: empty shards, merged all the same
for i in $(seq 1 20); do
    # shellcheck disable=SC2086
    "$EVADYN" sweep "$fixed" $vary --shard "$i/20" --csv "$tmp/t$i" >/dev/null 2>&1
done
check "shards: more shards than cells gives empty slices" \
    "head -n 1 '$tmp/t13' | grep -q 'cells none of 12' && [ \$(grep -vc '^#' '$tmp/t13') -eq 1 ]"
"$EVADYN" sweep merge "$tmp"/t* --csv "$tmp/t.csv" >/dev/null 2>&1
check "merge: 20 shards, 8 of them empty" "cmp -s '$tmp/t.csv' '$tmp/out'"

# --- --shard auto: Slurm array variables, 0- or 1-based, stepped
# shellcheck disable=SC2086
SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=5 \
    "$EVADYN" sweep "$fixed" $vary --shard auto --csv "$tmp/a0" >/dev/null 2>&1
# shellcheck disable=SC2086
SLURM_ARRAY_TASK_ID=5 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=5 \
    "$EVADYN" sweep "$fixed" $vary --shard auto --csv "$tmp/a5" >/dev/null 2>&1
# shellcheck disable=SC2086
SLURM_ARRAY_TASK_ID=20 SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=5 SLURM_ARRAY_TASK_STEP=10 \
    "$EVADYN" sweep "$fixed" $vary --shard auto --csv "$tmp/a3" >/dev/null 2>&1
check "shard auto: 0-based task 0 is shard 1/5" "[ \"\$(grep -v '^# \\(jobs\\|seconds\\)' '$tmp/a0')\" = \"\$(grep -v '^# \\(jobs\\|seconds\\)' '$tmp/s1')\" ]"
check "shard auto: 1-based task 5 is shard 5/5" "[ \"\$(grep -v '^# \\(jobs\\|seconds\\)' '$tmp/a5')\" = \"\$(grep -v '^# \\(jobs\\|seconds\\)' '$tmp/s5')\" ]"
check "shard auto: task 20 of 0-40:10 is shard 3/5" "head -n 1 '$tmp/a3' | grep -q 'shard 3/5'"

# --- --jobs by default: the CPUs the affinity mask allows, SLURM_CPUS_PER_TASK
if command -v taskset >/dev/null 2>&1; then
    taskset -c 0 "$EVADYN" sweep "$fixed" --vary trajectory.radius=0.05:0.1:3 >"$tmp/aff" 2>&1
    check "jobs: under taskset -c 0 the default is 1 job" "head -n 1 '$tmp/aff' | grep -q ', 1 job, '"
fi
SLURM_CPUS_PER_TASK=1 "$EVADYN" sweep "$fixed" --vary trajectory.radius=0.05:0.1:3 >"$tmp/cpt" 2>&1
check "jobs: SLURM_CPUS_PER_TASK=1 gives 1 job" "head -n 1 '$tmp/cpt' | grep -q ', 1 job, '"

# --- --boundary: bisection finds the full grid's boundary (this grid is
# monotone along the radius: ok up to a value, not above) in fewer cells
bvary="--vary trajectory.radius=0.02:0.2:19 --vary trajectory.period=5:20:4"
# shellcheck disable=SC2086
"$EVADYN" sweep "$fixed" $bvary >"$tmp/bfull" 2>&1
# shellcheck disable=SC2086
"$EVADYN" sweep "$fixed" $bvary --boundary trajectory.radius --csv "$tmp/bcsv" >"$tmp/bis" 2>&1
sed -n '/^largest/,/^$/p' "$tmp/bfull" >"$tmp/bfull.b"
sed -n '/^largest/,/^$/p' "$tmp/bis" >"$tmp/bis.b"
check "boundary: bisection's boundary equals the full grid's" "[ -s '$tmp/bis.b' ] && cmp -s '$tmp/bfull.b' '$tmp/bis.b'"
n=$(sed -n 's/^boundary of trajectory.radius by bisection: \([0-9]*\) of 76 cells run.*/\1/p' "$tmp/bis")
check "boundary: says how many cells it ran, fewer than the grid's 76" "[ -n '$n' ] && [ '$n' -lt 76 ]"
check "boundary: its CSV holds those cells, as the full grid's rows" \
    "[ \$(sed 1d '$tmp/bcsv' | wc -l) -eq '$n' ]"
# shellcheck disable=SC2086
"$EVADYN" sweep "$fixed" $bvary --csv "$tmp/bfcsv" >/dev/null 2>&1
check "boundary: every row it ran is the full grid's row" \
    "sed 1d '$tmp/bcsv' | while read -r l; do grep -qxF \"\$l\" '$tmp/bfcsv' || exit 1; done"
# shellcheck disable=SC2086
"$EVADYN" sweep "$fixed" --vary trajectory.period=5:20:4 --vary trajectory.radius=0.02:0.2:19 \
    --boundary trajectory.radius >"$tmp/bis2" 2>&1
sed -n '/^largest/,/^$/p' "$tmp/bis2" >"$tmp/bis2.b"
check "boundary: of the second key too (it becomes the columns)" "cmp -s '$tmp/bfull.b' '$tmp/bis2.b'"

# --- --csv - writes the CSV alone to stdout
"$EVADYN" sweep "$fixed" --vary trajectory.radius=0.05:0.1:3 --csv - >"$tmp/stdout" 2>/dev/null
check "csv -: header and 3 rows on stdout, no map" \
    "[ \$(wc -l < '$tmp/stdout') -eq 4 ] && head -n 1 '$tmp/stdout' | grep -q '^index,trajectory.radius,status,'"
check "one key: single map row and a boundary" \
    "\"\$EVADYN\" sweep '$fixed' --vary trajectory.radius=0.05:0.1:3 | grep -q '^largest trajectory.radius within limits: '"

# --- --gnuplot: a self-contained script whose data are the sweep's cells;
# gnuplot renders it to a PNG beside the script
# shellcheck disable=SC2086
"$EVADYN" sweep "$fixed" $vary --gnuplot "$tmp/map.gp" --csv "$tmp/gcsv" >/dev/null 2>"$tmp/gerr"
check "gnuplot: exit 0, nothing on stderr" "[ $? -eq 0 ] && [ ! -s '$tmp/gerr' ]"
# the cells in the datablock are the CSV's rows: key values, worst ratio
awk '/^\$cells << EOD/ { on = 1; next } /^EOD/ { on = 0 } on && NF == 4 { print $1 "," $2 "," $3 }' \
    "$tmp/map.gp" >"$tmp/gcells"
awk -F, 'NR > 1 { w = ($7 == "" ? "NaN" : $7); print $2 "," $3 "," w }' "$tmp/gcsv" >"$tmp/ccells"
check "gnuplot: 12 cells in the datablock" "[ \$(wc -l < '$tmp/gcells') -eq 12 ]"
check "gnuplot: cells agree with the CSV" \
    "awk -F, 'NR == FNR { a[FNR] = \$0; next } { split(a[FNR], x, \",\"); if (x[1] != \$1 || x[2] != \$2 || (x[3] != \$3 && (x[3] - \$3 > 1e-5 * (1 + \$3) || \$3 - x[3] > 1e-5 * (1 + \$3)))) bad = 1 } END { exit bad }' '$tmp/gcells' '$tmp/ccells'"
# the status codes are the ones the script's comment gives and its plot
# tests ($4 == 2 marks the failed cells), whatever the enum's values
check "gnuplot: the comment gives the status codes" \
    "grep -q '^# the status (0 ok, 1 exceeded, 2 failed, 3 invalid, 4 at a limit)' '$tmp/map.gp' && grep -q '(\$4 == 2 ? \$2 : NaN).*failed' '$tmp/map.gp'"
awk '/^\$cells << EOD/ { on = 1; next } /^EOD/ { on = 0 } on && NF == 4 { print $4 }' "$tmp/map.gp" >"$tmp/gstat"
awk -F, 'NR > 1 { print ($4 == "ok" ? 0 : $4 == "exceeded" ? 1 : $4 == "failed" ? 2 : $4 == "invalid" ? 3 : $4 == "at_limit" ? 4 : "?") }' "$tmp/gcsv" >"$tmp/cstat"
check "gnuplot: each cell's status code is its CSV status (ok, exceeded and failed cells)" \
    "cmp -s '$tmp/gstat' '$tmp/cstat' && grep -q 0 '$tmp/cstat' && grep -q 1 '$tmp/cstat' && grep -q 2 '$tmp/cstat'"
if command -v gnuplot >/dev/null 2>&1; then
    (cd "$tmp" && gnuplot map.gp >/dev/null 2>"$tmp/gperr")
    check "gnuplot: renders map.png" "[ -s '$tmp/map.png' ] && [ \"\$(od -An -c -N4 '$tmp/map.png' | tr -d ' ')\" = '211PNG' ] && [ ! -s '$tmp/gperr' ]"
    "$EVADYN" sweep "$fixed" --vary trajectory.radius=0.05:0.2:4 --gnuplot "$tmp/line.gp" >/dev/null
    (cd "$tmp" && gnuplot line.gp >/dev/null 2>"$tmp/gperr")
    check "gnuplot: one key renders too" "[ -s '$tmp/line.png' ] && [ ! -s '$tmp/gperr' ]"
else
    echo "skip gnuplot rendering: gnuplot is not installed"
fi
"$EVADYN" sweep "$fixed" --vary trajectory.radius=0.05:0.1:3 --gnuplot - >"$tmp/gstdout" 2>/dev/null
check "gnuplot -: the script alone on stdout" \
    "head -n 1 '$tmp/gstdout' | grep -q '^# evadyn .*gnuplot script of a sweep' && ! grep -q '^largest' '$tmp/gstdout'"

# --- invalid values are marked, not fatal
"$EVADYN" sweep "$fixed" --vary trajectory.radius=-0.1:0.1:3 --csv "$tmp/inv" >"$tmp/invmap" 2>&1
rc=$?
check "invalid cells: exit 0" "[ $rc -eq 0 ]"
check "invalid cells: marked invalid in the CSV" "sed -n 2p '$tmp/inv' | grep -q '^0,-0.1,invalid,'"
check "invalid cells: '?' in the map, reason given" \
    "grep -q '^? ' '$tmp/invmap' && grep -q 'first invalid cell.*trajectory.radius' '$tmp/invmap'"

# --- usage and input errors: exit 2, "evadyn: --vary ..." messages
expect2() { # NAME PATTERN ARGS...
    name=$1; pat=$2; shift 2
    "$EVADYN" sweep "$@" >"$tmp/o" 2>"$tmp/e"
    rc=$?
    check "$name: exit 2" "[ $rc -eq 2 ]"
    check "$name: message" "grep -q -- '$pat' '$tmp/e'"
    check "$name: nothing on stdout" "[ ! -s '$tmp/o' ]"
}
expect2 "two fields" "^evadyn: --vary trajectory.radius=0.1:0.2: " "$fixed" --vary trajectory.radius=0.1:0.2
expect2 "no =" "^evadyn: --vary trajectory.radius: " "$fixed" --vary trajectory.radius
expect2 "bad number" "^evadyn: --vary trajectory.radius=x:1:3: .*FROM" "$fixed" --vary trajectory.radius=x:1:3
expect2 "N zero" "^evadyn: --vary trajectory.radius=0:1:0: .*N" "$fixed" --vary trajectory.radius=0:1:0
expect2 "N not whole" "^evadyn: --vary trajectory.radius=0:1:2.5: " "$fixed" --vary trajectory.radius=0:1:2.5
expect2 "unknown key" "^evadyn: --vary trajectory.radios=0:1:2: .*radios" "$fixed" --vary trajectory.radios=0:1:2
expect2 "unknown joint" "^evadyn: --vary joint.toe.start=0:1:2: no joint .toe. in the scenario" "$fixed" --vary joint.toe.start=0:1:2
expect2 "three keys" "one or two keys" "$fixed" --vary trajectory.radius=0:1:2 \
    --vary trajectory.period=5:6:2 --vary joint.hip.start=-50:-40:2
expect2 "same key twice" "varied twice" "$fixed" --vary trajectory.radius=0:1:2 --vary trajectory.radius=0:2:2
expect2 "no --vary" "needs --vary" "$fixed"
expect2 "no scenario" "needs a scenario" --vary trajectory.radius=0:1:2
expect2 "bad shard" "--shard 0/3" "$fixed" --vary trajectory.radius=0:1:2 --shard 0/3
expect2 "shard past N" "--shard 4/3" "$fixed" --vary trajectory.radius=0:1:2 --shard 4/3
expect2 "bad jobs" "--jobs" "$fixed" --vary trajectory.radius=0:1:2 --jobs 0
expect2 "unknown option" "unknown option" "$fixed" --vary trajectory.radius=0:1:2 --bogus
expect2 "missing scenario file" "nonexistent.eva" nonexistent.eva --vary trajectory.radius=0:1:2
expect2 "bad --set" "--set" "$fixed" --vary trajectory.radius=0:1:2 --set trajectory.bogus=1
expect2 "unwritable csv" "cannot write" "$fixed" --vary trajectory.radius=0:1:2 --csv "$tmp/no/such/dir/x.csv"
expect2 "unwritable gnuplot" "cannot write" "$fixed" --vary trajectory.radius=0:1:2 --gnuplot "$tmp/no/such/dir/x.gp"
expect2 "boundary not varied" "--boundary trajectory.period" "$fixed" --vary trajectory.radius=0:1:2 --boundary trajectory.period
expect2 "boundary with shard" "takes no --shard" "$fixed" --vary trajectory.radius=0:1:2 --boundary trajectory.radius --shard 1/2
expect2 "shard auto outside Slurm" "SLURM_ARRAY_TASK_ID is not set" "$fixed" --vary trajectory.radius=0:1:2 --shard auto
expect2 "merge without files" "needs the shards" merge
expect2 "merge of a missing file" "nonexistent.csv" merge nonexistent.csv
expect2 "both to stdout" "cannot both" "$fixed" --vary trajectory.radius=0:1:2 --csv - --gnuplot -

# --- a model pin the scenario has no section for (fixed at 0, named after its
# body) can be varied: each cell adds the section; an unknown joint is refused
m=$(cd ../presets && pwd)/astronaut.sd
printf '[model]\nfile = %s\nendpoint = hand\n[trajectory]\nradius = 0.1\nperiod = 10\n[output]\nstep = 0.1\n[joint.wrist]\nbody = hand\nmode = driven\n[joint.elbow]\nbody = forearm\nstart = 125\nmode = driven\n[joint.shoulder]\nbody = upperarm\nstart = 20\nmode = driven\n' "$m" >"$tmp/pins.eva"
"$EVADYN" sweep "$tmp/pins.eva" --vary joint.thigh.start=0:10:3 --csv "$tmp/pins.csv" >/dev/null 2>"$tmp/pins.err"
rc=$?
check "pin without a section: varied (exit 0, 3 cells)" "[ $rc -eq 0 ] && [ \$(wc -l < '$tmp/pins.csv') -eq 4 ]"
check "pin without a section: columns are the model's six pins" \
    "head -n 1 '$tmp/pins.csv' | grep -q 'shank_angle_ratio,shank_torque_ratio,thigh_angle_ratio'"
check "pin without a section: its values 0 5 10" \
    "[ \"\$(cut -d, -f2 '$tmp/pins.csv' | tail -n 3 | tr '\n' ' ')\" = '0 5 10 ' ]"
"$EVADYN" sweep "$tmp/pins.eva" --vary joint.foo.start=0:10:3 >/dev/null 2>"$tmp/pins.err"
rc=$?
check "unknown joint: exit 2, the pins listed" "[ $rc -eq 2 ] && grep -q 'joints: shank, thigh, trunk, shoulder, elbow, wrist' '$tmp/pins.err'"

e2e_end e2e_sweep

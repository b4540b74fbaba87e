#!/bin/sh
# End-to-end: the GNU parallel recipe (contrib/parallel/sweep.sh) runs a
# sweep in shards with GNU parallel and merges them; the merged CSV, the
# gnuplot map and the report equal the one-machine sweep's byte for byte.
. "$(dirname "$0")/lib_e2e.sh"
unset SLURM_ARRAY_TASK_ID SLURM_CPUS_PER_TASK

if ! command -v parallel >/dev/null 2>&1; then
    if [ "${CI:-}" = true ]; then bad "GNU parallel is installed (Debian package parallel)"; exit 1; fi
    echo "skip: GNU parallel is not installed (Debian package parallel)"
    exit 0
fi
here=$(pwd)
scn=$here/../presets/sts63-fixed.eva
mkdir -p "$tmp/one" "$tmp/par"
(cd "$tmp/one" && "$EVADYN" sweep "$scn" --vary trajectory.radius=0.02:0.2:10 \
    --vary trajectory.period=5:20:4 --csv sweep.csv --gnuplot sweep.gp >map.txt 2>&1)
# 7 shards of 40 cells: uneven slices, more shards than GNU parallel's slots
(cd "$tmp/par" && EVADYN=$EVADYN sh "$here/../contrib/parallel/sweep.sh" 7 . "$scn" \
    --vary trajectory.radius=0.02:0.2:10 --vary trajectory.period=5:20:4 >map.txt 2>err.txt)
rc=$?
check "recipe: exit 0, nothing on stderr" "[ $rc -eq 0 ] && [ ! -s '$tmp/par/err.txt' ]"
check "recipe: seven shard CSVs" "[ \$(ls '$tmp/par'/part-*.csv | wc -l) -eq 7 ]"
check "recipe: each shard ran with one job (GNU parallel's slot)" \
    "[ \$(grep -l '^# jobs: 1\$' '$tmp/par'/part-*.csv | wc -l) -eq 7 ]"
check "recipe: the merged CSV is the one-machine sweep's" "cmp -s '$tmp/one/sweep.csv' '$tmp/par/sweep.csv'"
check "recipe: the gnuplot map too" "cmp -s '$tmp/one/sweep.gp' '$tmp/par/sweep.gp'"
check "recipe: the map and boundary too" "[ \"\$(sed 1d '$tmp/one/map.txt')\" = \"\$(sed 1d '$tmp/par/map.txt')\" ]"
check "recipe: the report says it was merged from 7 shards" "head -n 1 '$tmp/par/map.txt' | grep -q 'merged from 7 shards'"

e2e_end e2e_parallel

#!/bin/sh
# An evadyn sweep in N shards run by GNU parallel, then merged:
#
#   contrib/parallel/sweep.sh N OUTDIR SCENARIO --vary ... [--vary ...] [--set ...]
#
# writes OUTDIR/part-I.csv for I = 1..N (their reports in OUTDIR/shards.txt), then OUTDIR/sweep.csv and
# OUTDIR/sweep.gp (the whole sweep, as one evadyn sweep would write them)
# and prints the map. Each shard runs with --jobs 1, so GNU parallel's job
# slots (one per CPU by default; -j to change) are not oversubscribed. To
# spread the shards over machines that share the directory, set
# PARALLEL="--sshloginfile FILE" (GNU parallel reads options from it).
# EVADYN names the binary when it is not on the PATH.
set -eu
if [ $# -lt 4 ]; then
    echo "usage: $0 N OUTDIR SCENARIO --vary KEY=FROM:TO:N [...]" >&2
    exit 2
fi
n=$1 out=$2 scn=$3
shift 3
: "${EVADYN:=evadyn}"
mkdir -p "$out"
if [ "$out" = . ]; then p=""; else p="$out/"; fi
# -q: the sweep's arguments are passed as they are (no re-splitting); the
# shards' own reports go to OUTDIR/shards.txt
seq 1 "$n" | parallel --will-cite --halt now,fail=1 -q \
    "$EVADYN" sweep "$scn" "$@" --jobs 1 --shard "{}/$n" --csv "${p}part-{}.csv" \
    >"${p}shards.txt"
# shellcheck disable=SC2046
"$EVADYN" sweep merge $(seq 1 "$n" | sed "s|^|${p}part-|; s|\$|.csv|") \
    --csv "${p}sweep.csv" --gnuplot "${p}sweep.gp"

#!/bin/sh
# Slurm array job: one shard of an evadyn sweep per task. The array may be
# 0- or 1-based (or stepped): evadyn sweep --shard auto maps the tasks to
# shards 1..N. Each task uses the CPUs Slurm gives it (--cpus-per-task; the
# sweep's --jobs default follows the affinity mask and SLURM_CPUS_PER_TASK).
#
#   export SWEEP_SCENARIO=presets/sts63-compliant.eva
#   export SWEEP_ARGS="--vary trajectory.radius=0.02:0.2:100 --vary trajectory.period=5:40:100"
#   export SWEEP_DIR=parts                       # where the shards' CSVs go
#   job=$(sbatch --parsable --array=0-19 contrib/slurm/sweep.sbatch)
#   sbatch --dependency=afterok:$job --wrap \
#       "evadyn sweep merge $SWEEP_DIR/part-*.csv --csv sweep.csv --gnuplot sweep.gp > sweep.txt"
#
# (sbatch passes the environment on to the tasks; EVADYN names the binary
# when it is not on the PATH.) A shard's CSV says which shard it is; the
# merge takes them in any order and names any cell missing or repeated.
#SBATCH --job-name=evadyn-sweep
#SBATCH --array=0-9
#SBATCH --cpus-per-task=2
#SBATCH --output=evadyn-sweep-%A_%a.out
set -eu
: "${EVADYN:=evadyn}"
: "${SWEEP_SCENARIO:?set SWEEP_SCENARIO to the scenario file}"
: "${SWEEP_ARGS:?set SWEEP_ARGS to the --vary (and --set) options}"
: "${SWEEP_DIR:=parts}"
mkdir -p "$SWEEP_DIR"
# shellcheck disable=SC2086
exec "$EVADYN" sweep "$SWEEP_SCENARIO" $SWEEP_ARGS --shard auto \
    --csv "$SWEEP_DIR/part-$SLURM_ARRAY_TASK_ID.csv"

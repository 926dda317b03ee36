#!/usr/bin/env bash
# Sharded planfig run on Slurm: an array of N shard jobs, then one merge job that starts only
# when every shard succeeded (--dependency=afterok on the array).
#
#   bash examples/cluster/slurm.sh            # submits both jobs from the repository root
#   SHARDS=16 RUNS=1000 bash examples/cluster/slurm.sh
#
# Each array task runs `planfig run --shard auto`, which reads SLURM_ARRAY_TASK_ID and
# SLURM_ARRAY_TASK_COUNT; shard folders go to $WORK/shards/<index>, the merge to $WORK/out.
set -euo pipefail
SHARDS=${SHARDS:-8}
RUNS=${RUNS:-100}
WORK=${WORK:-$PWD/cluster-run}
PLANFIG=${PLANFIG:-$PWD/target/release/planfig}
SCENES=${SCENES:-$PWD/scenes}
mkdir -p "$WORK/logs"

array=$(sbatch --parsable \
  --job-name=planfig-shard \
  --array=0-$((SHARDS - 1)) \
  --cpus-per-task=4 --time=01:00:00 \
  --output="$WORK/logs/shard-%a.out" \
  --wrap="$PLANFIG run $SCENES --runs $RUNS --threads 4 --shard auto --out $WORK/shards/\$SLURM_ARRAY_TASK_ID")

sbatch --parsable \
  --job-name=planfig-merge \
  --dependency=afterok:"$array" \
  --cpus-per-task=2 --time=00:30:00 \
  --output="$WORK/logs/merge.out" \
  --wrap="$PLANFIG merge $WORK/shards/* --out $WORK/out && $PLANFIG report --results $WORK/out/results.json"
echo "submitted array $array ($SHARDS shards) and its merge job"

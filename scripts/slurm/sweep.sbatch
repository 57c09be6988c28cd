#!/bin/bash
# One shard of an ihmbench sweep per task of a Slurm job array (submit.sh submits it with the merge).
#   sbatch --array=0-$((N-1)) --export=ALL,SHARDS=N scripts/slurm/sweep.sbatch SUITE OUT [sweep flags...]
# Shard K writes OUT/shard-K; a requeued or restarted task resumes it instead of starting over.
#SBATCH --job-name=ihmbench-sweep
#SBATCH --cpus-per-task=2
#SBATCH --output=%x-%A_%a.out
set -euo pipefail
suite=$1
out=$2
shift 2
shards=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?run as a job array}}
k=${SLURM_ARRAY_TASK_ID:?run as a job array}
ihmbench=${IHMBENCH:-ihmbench}
jobs=${SLURM_CPUS_PER_TASK:-1}
if [ -f "$out/shard-$k/manifest.json" ]; then
  exec "$ihmbench" sweep --resume "$out/shard-$k" --jobs "$jobs"
fi
exec "$ihmbench" sweep "$suite" --out "$out/shard-$k" --shard "$k/$shards" --jobs "$jobs" "$@"

#!/bin/bash
# After every shard of a sweep: merge them into OUT/merged and report it into OUT/report.
#   sbatch --dependency=afterok:ARRAY_JOB scripts/slurm/merge.sbatch OUT N
#SBATCH --job-name=ihmbench-merge
#SBATCH --output=%x-%j.out
set -euo pipefail
out=$1
shards=$2
ihmbench=${IHMBENCH:-ihmbench}
dirs=()
for ((k = 0; k < shards; k++)); do dirs+=("$out/shard-$k"); done
# The merge is derived from the shards, and merge writes only into a new folder: a requeued job
# starts it again from them.
rm -rf "$out/merged"
"$ihmbench" merge "${dirs[@]}" --out "$out/merged"
"$ihmbench" report "$out/merged/results.jsonl" --out "$out/report"

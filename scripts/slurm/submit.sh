#!/bin/bash
# Submits a sweep to Slurm as N array tasks (one shard each) and a merge + report job that runs
# when all of them succeeded. Prints the two job ids.
#   scripts/slurm/submit.sh SUITE OUT N [sweep flags: --strategies a,b --trials 5 --vary ...]
# IHMBENCH names the binary (default: ihmbench on PATH); sbatch options go in SBATCH_* variables.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 SUITE OUT N [sweep flags...]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
suite=$(realpath "$1")
out=$(realpath -m "$2")
shards=$3
shift 3
mkdir -p "$out"
array=$(sbatch --parsable --array=0-$((shards - 1)) --chdir="$out" --export=ALL,SHARDS="$shards" \
  "$here/sweep.sbatch" "$suite" "$out" "$@")
merge=$(sbatch --parsable --dependency=afterok:"$array" --chdir="$out" "$here/merge.sbatch" "$out" "$shards")
echo "sweep array job $array ($shards shards), merge + report job $merge; results in $out/merged, report in $out/report"

#!/bin/bash
# Submit a marsnet Monte Carlo as a Slurm job array of SHARDS tasks and a merge job after it.
#   deploy/slurm/submit.sh RUN_DIR SHARDS COMMAND SUBCOMMAND [marsnet flags...]
#   deploy/slurm/submit.sh runs/mc 16 target mc --trials 100000 --seed 7
# RUN_DIR gets shard-K-of-N/ folders and merged/. Prints the two job ids.
set -euo pipefail
if [ "$#" -lt 4 ]; then
  sed -n '2,5p' "$0" >&2
  exit 2
fi
run_dir="$1"; shards="$2"; shift 2
here="$(cd "$(dirname "$0")" && pwd)"
mkdir -p "$run_dir"
run_dir="$(cd "$run_dir" && pwd)"
export MARSNET_ARGS="$*" MARSNET_RUN_DIR="$run_dir" MARSNET_SHARDS="$shards"
array=$(sbatch --parsable --array="1-$shards" --export=ALL "$here/mc-array.sbatch")
array="${array%%;*}"
merge=$(sbatch --parsable --dependency="afterok:$array" --export=ALL "$here/merge.sbatch")
echo "array job $array ($shards shards), merge job ${merge%%;*} -> $run_dir/merged"

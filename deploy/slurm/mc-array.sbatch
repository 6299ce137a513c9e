#!/bin/bash
# One shard of a marsnet Monte Carlo as a Slurm job-array task (task K of N runs --shard K/N).
# Submitted by deploy/slurm/submit.sh, which sets MARSNET_ARGS (the command line without
# --shard/--out), MARSNET_RUN_DIR (where the shard folders go) and MARSNET_SHARDS (N).
#SBATCH --job-name=marsnet-mc
#SBATCH --cpus-per-task=2
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
: "${MARSNET_ARGS:?set by submit.sh}" "${MARSNET_RUN_DIR:?set by submit.sh}"
k="${SLURM_ARRAY_TASK_ID:?not a job-array task}"
# The shard count from submit.sh, so a task resubmitted alone (--array=K) is still K of N.
n="${MARSNET_SHARDS:-${SLURM_ARRAY_TASK_COUNT:?not a job-array task}}"
read -r -a args <<< "$MARSNET_ARGS"
exec "${MARSNET_BIN:-marsnet}" -q --threads "${SLURM_CPUS_PER_TASK:-1}" "${args[@]}" \
  --shard "$k/$n" --out "$MARSNET_RUN_DIR/shard-$k-of-$n"

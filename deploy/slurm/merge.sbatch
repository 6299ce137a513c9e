#!/bin/bash
# Merge the shards of one marsnet run (submitted with --dependency=afterok on the array job,
# so it starts only when every shard succeeded). A missing shard makes merge exit 2 naming it
# and the command that reruns it.
#SBATCH --job-name=marsnet-merge
#SBATCH --cpus-per-task=2
#SBATCH --output=%x-%j.log
set -euo pipefail
: "${MARSNET_RUN_DIR:?set by submit.sh}" "${MARSNET_SHARDS:?set by submit.sh}"
shards=()
for k in $(seq 1 "$MARSNET_SHARDS"); do
  shards+=("$MARSNET_RUN_DIR/shard-$k-of-$MARSNET_SHARDS")
done
exec "${MARSNET_BIN:-marsnet}" -q --threads "${SLURM_CPUS_PER_TASK:-1}" merge "${shards[@]}" \
  --out "$MARSNET_RUN_DIR/merged"

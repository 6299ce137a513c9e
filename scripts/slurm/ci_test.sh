#!/usr/bin/env bash
# CI's real-Slurm test of the shipped deploy/slurm scripts (issue 18), on a single-node Slurm
# started here (scripts/slurm/single_node.sh) and stopped afterwards by its pid files:
# 1. deploy/slurm/submit.sh runs `tcm mc` 2000 samples in 4 shards and `target mc` 200 trials in
#    3 shards, each followed by its merge job (--dependency=afterok); the merged summary.json
#    results and every CSV must equal the unsharded run's byte for byte;
# 2. one array task cancelled with scancel: merge refuses (exit 2) and names the command that
#    reruns it; the task resubmitted alone (--array=K), the merge equals the unsharded run.
#   scripts/slurm/ci_test.sh MARSNET_BINARY
set -euo pipefail
# shellcheck source=scripts/slurm/session.sh
source "$(dirname "$0")/session.sh"
export MARSNET_BIN="$marsnet"

# Wait until none of the jobs given is queued or running (at most 10 minutes).
wait_jobs() {
  for _ in $(seq 600); do
    [ -z "$(squeue -h -j "$(IFS=,; echo "$*")" 2>/dev/null)" ] && return 0
    sleep 1
  done
  echo "jobs $* still queued after 10 min:" >&2; squeue >&2; return 1
}

# summary.json results and every CSV of two runs must be identical.
same_run() {
  python3 - "$1" "$2" <<'PY'
import json, pathlib, sys
a, b = map(pathlib.Path, sys.argv[1:])
ra, rb = (json.loads((d / "summary.json").read_text())["results"] for d in (a, b))
assert ra == rb, f"summary.json results differ: {a} vs {b}"
csvs = sorted(p.name for p in a.glob("*.csv"))
assert csvs == sorted(p.name for p in b.glob("*.csv")), "CSV lists differ"
for n in csvs:
    assert (a / n).read_bytes() == (b / n).read_bytes(), f"{n} differs"
print(f"  {b} equals {a}: results and {len(csvs)} CSVs")
PY
}

run_case() { # name shards command subcommand flags...
  local name="$1" shards="$2"; shift 2
  local said ids
  said="$("$repo/deploy/slurm/submit.sh" "runs/$name" "$shards" "$@")"
  echo "  $said"
  ids="$(echo "$said" | sed -E 's/^array job ([0-9]+).*merge job ([0-9]+).*/\1 \2/')"
  # shellcheck disable=SC2086
  wait_jobs $ids
  [ -f "runs/$name/merged/summary.json" ] || { echo "no merged run for $name" >&2; cat ./*.log >&2; exit 1; }
  "$marsnet" -q "$@" --out "whole/$name" >/dev/null
  same_run "whole/$name" "runs/$name/merged"
}

echo "== Slurm: job arrays and merge jobs from deploy/slurm/submit.sh"
run_case tcm 4 tcm mc --samples 2000 --seed 3
run_case target 3 target mc --trials 200 --seed 3

echo "== Slurm: one task cancelled, merge names it, resubmitted alone, merged again"
export MARSNET_ARGS="target mc --trials 60 --seed 4" MARSNET_RUN_DIR="$tmp/runs/cancel" MARSNET_SHARDS=3
array="$(sbatch --parsable --hold --array=1-3 --export=ALL "$repo/deploy/slurm/mc-array.sbatch")"
array="${array%%;*}"
scancel "${array}_2"
scontrol release "$array"
wait_jobs "$array"
shards=(runs/cancel/shard-1-of-3 runs/cancel/shard-2-of-3 runs/cancel/shard-3-of-3)
set +e
refusal="$("$marsnet" -q merge "${shards[0]}" "${shards[2]}" --out runs/cancel/merged 2>&1)"
code=$?
set -e
echo "$refusal" | sed 's/^/  /'
[ "$code" = 2 ] && echo "$refusal" | grep -q -- "--shard 2/3" || { echo "merge did not name shard 2/3 (exit $code)" >&2; exit 1; }
again="$(sbatch --parsable --array=2 --export=ALL "$repo/deploy/slurm/mc-array.sbatch")"
wait_jobs "${again%%;*}"
"$marsnet" -q merge "${shards[@]}" --out runs/cancel/merged >/dev/null
"$marsnet" -q target mc --trials 60 --seed 4 --out whole/cancel >/dev/null
same_run whole/cancel runs/cancel/merged
echo "== Slurm test passed"

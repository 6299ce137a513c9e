#!/usr/bin/env bash
# Scale figures for the README (issue 18 item 4): one N-trial `target mc` as S shards on the
# single-node Slurm (deploy/slurm/submit.sh) against one process: wall time, peak memory per
# shard, sizes of the shard folders and of the merged and single-process outputs, run.mcap and
# CSV bytes per trial. Not part of CI (minutes of work).
#   scripts/slurm/scale.sh MARSNET_BINARY [TRIALS] [SHARDS]
set -euo pipefail
trials="${2:-100000}"; shards="${3:-16}"
# shellcheck source=scripts/slurm/session.sh
source "$(dirname "$0")/session.sh"
bin="$marsnet"
# Each shard under /usr/bin/time: peak RSS (KiB) and wall (s) per task.
cat > timed-marsnet <<WRAP
#!/bin/bash
exec /usr/bin/time -f "%M %e" -o "$tmp/time-\${SLURM_ARRAY_TASK_ID:-merge}" "$bin" "\$@"
WRAP
chmod +x timed-marsnet
export MARSNET_BIN="$tmp/timed-marsnet"
/usr/bin/time -f "%M %e" -o time-one "$bin" -q target mc --trials "$trials" --seed 7 --out one >/dev/null
start=$(date +%s.%N)
said="$("$repo/deploy/slurm/submit.sh" runs "$shards" target mc --trials "$trials" --seed 7)"
merge_id="$(echo "$said" | sed -E 's/.*merge job ([0-9]+).*/\1/')"
while [ -n "$(squeue -h 2>/dev/null)" ]; do sleep 0.5; done
end=$(date +%s.%N)
[ -f runs/merged/summary.json ] || { echo "merge job $merge_id left no output" >&2; exit 1; }
python3 - "$trials" "$shards" "$start" "$end" <<'PY'
import json, pathlib, sys
trials, shards, start, end = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
def size(p):
    p = pathlib.Path(p)
    return sum(f.stat().st_size for f in p.rglob("*") if f.is_file())
rss_one, wall_one = open("time-one").read().split()
tasks = [open(f"time-{k}").read().split() for k in range(1, shards + 1)]
rss_merge, wall_merge = open("time-merge").read().split()
same = json.loads(pathlib.Path("one/summary.json").read_text())["results"] == json.loads(pathlib.Path("runs/merged/summary.json").read_text())["results"]
mib = 1 << 20
print(f"| one process, {trials} trials, 2 threads | {float(wall_one):.1f} s | {int(rss_one)/1024:.0f} MiB | {size('one')/mib:.1f} MiB |")
print(f"| {shards} shards on the single-node Slurm (2 CPUs), submit to merged | {end-start:.1f} s | {max(int(r) for r,_ in tasks)/1024:.0f} MiB per shard (max), merge {int(rss_merge)/1024:.0f} MiB | shards {sum(size(f'runs/shard-{k}-of-{shards}') for k in range(1, shards+1))/mib:.1f} MiB, merged {size('runs/merged')/mib:.1f} MiB |")
print(f"| shard wall (each) / merge wall | {min(float(w) for _,w in tasks):.1f}–{max(float(w) for _,w in tasks):.1f} s / {float(wall_merge):.1f} s | | |")
for name in ["run.mcap", "trials.csv"]:
    print(f"| {name} per trial (one process) | | | {pathlib.Path('one', name).stat().st_size/trials:.0f} B |")
print(f"| records.msgpack per trial (shards) | | | {sum(pathlib.Path(f'runs/shard-{k}-of-{shards}/records.msgpack').stat().st_size for k in range(1, shards+1))/trials:.0f} B |")
print(f"merged results equal the single process: {same}")
PY

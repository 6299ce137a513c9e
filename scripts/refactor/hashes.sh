#!/usr/bin/env bash
# Behaviour fingerprint of every default command (issue 14 "Refactors keep behaviour"):
# SHA-256 of summary.json `results` (canonical JSON, keys sorted), of every CSV, of run.mcap
# and the list of plots, for a fixed seed. Runs into a fixed folder so that argv (stored in
# run.mcap's metadata) is the same before and after a change.
#   scripts/refactor/hashes.sh BIN OUTFILE
# ARGV0=/path/of/the/baseline/binary runs BIN under that name, so that run.mcap's argv matches
# a baseline made with another binary path.
set -euo pipefail
bin="$1"; outfile="$2"
work=/tmp/marsnet-hashrun
rm -rf "$work"; mkdir -p "$work"
run() { # name, args...
  local name="$1"; shift
  (exec -a "${ARGV0:-$bin}" "$bin" -q --threads 2 "$@" --out "$work/$name" >/dev/null)
}
run target-sweep target sweep
run target-design target design
run target-mc target mc --seed 1
for s in phoenix-open phoenix-day16 phoenix-close; do
  run "tcm-design-$s" tcm design --scenario "$s"
  run "tcm-mc-$s" tcm mc --scenario "$s" --seed 1
done
run link-design link design
run link-mc link mc --seed 1
: > "$outfile"
for d in "$work"/*/; do
  name="$(basename "$d")"
  python3 - "$d/summary.json" "$name" >> "$outfile" <<'PY'
import hashlib, json, sys
r = json.load(open(sys.argv[1]))["results"]
print(sys.argv[2], "results", hashlib.sha256(json.dumps(r, sort_keys=True).encode()).hexdigest())
PY
  (cd "$d" && for f in *.csv *.f32 run.mcap; do [ -e "$f" ] && echo "$name $f $(sha256sum "$f" | cut -c1-64)"; done) >> "$outfile"
  echo "$name plots $(cd "$d" && ls plots 2>/dev/null | tr '\n' ' ' | sha256sum | cut -c1-64)" >> "$outfile"
done
echo "wrote $outfile ($(wc -l < "$outfile") lines)"

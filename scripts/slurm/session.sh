# Sourced by ci_test.sh and scale.sh: a throw-away single-node Slurm for the calling script.
# Sets `repo` (the checkout), `tmp` (a fresh folder, the working directory from here on) and
# `marsnet` (the absolute path of the binary given as $1); starts the node in $tmp/slurm and
# exports SLURM_CONF; on exit stops the node by its pid files and removes $tmp.
marsnet="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
tmp="$(mktemp -d)"
cleanup() { "$repo/scripts/slurm/single_node.sh" stop "$tmp/slurm"; rm -rf "$tmp"; }
trap cleanup EXIT
eval "$("$repo/scripts/slurm/single_node.sh" start "$tmp/slurm")"
cd "$tmp"

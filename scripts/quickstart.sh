#!/usr/bin/env bash
# Installs what is needed, builds, and runs the main job on the built-in HCN -> HNC sample.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=${HVCAST_OUT:-out/quickstart}
mkdir -p "$out"
./build/core/tools/hvcast-inspect data/hcn-hnc/*.cube.gz | tee "$out/inspect.txt"
./build/core/tools/hvcast-inspect --json data/hcn-hnc/*.cube.gz > "$out/inspect.jsonl"
echo "hvcast quickstart: wrote $out/inspect.txt and $out/inspect.jsonl"

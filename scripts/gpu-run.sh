#!/usr/bin/env bash
# Runs on the GPU machine over a carried bundle (deploy/bundle.sh): names the card, runs every
# test binary (CUDA suites included) and the benchmarks, and writes logs under $OUT.
#   bash scripts/gpu-run.sh [BUNDLE_DIR]
set -uo pipefail
cd "$(dirname "$0")/.."
bundle=${1:-bundle}
out=${OUT:-out/gpu}
mkdir -p "$out"
export LD_LIBRARY_PATH="$PWD/$bundle/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export HVCAST_DATA_DIR="$PWD/data"
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv | tee "$out/card.txt"
status=0
for t in "$bundle"/bin/hvcast_*_tests; do
  name=$(basename "$t")
  timeout 300 "$t" --gtest_brief=1 > "$out/$name.log" 2>&1 || status=1
  echo "== $name: $(grep -E '^\[  (PASSED|FAILED|SKIPPED) ' "$out/$name.log" | tr '\n' ' ')"
done
for b in "$bundle"/bin/hvcast-bench*; do
  [ -x "$b" ] || continue
  timeout 300 "$b" --backend cuda > "$out/$(basename "$b").log" 2>&1 || status=1
  tail -20 "$out/$(basename "$b").log"
done
exit $status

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
# Benchmarks: the CUDA figures with the CPU baseline of the same machine, in the same run.
for backend in cuda cpu; do
  timeout 300 "$bundle/bin/hvcast-bench" sdf --backend $backend --size 256 --repeat 5 \
    > "$out/bench-sdf-$backend.log" 2>&1 || status=1
  cat "$out/bench-sdf-$backend.log"
done
# The renderer: 1080p and 4K on the GPU (SDF skipping vs plain marching, same run), and the CPU
# backend of the same machine at 640x480 for scale.
for size in 1920x1080 3840x2160; do
  timeout 300 "$bundle/bin/hvcast-bench" render --backend cuda --size $size --repeat 50 \
    > "$out/bench-render-cuda-$size.log" 2>&1 || status=1
  cat "$out/bench-render-cuda-$size.log"
done
timeout 300 "$bundle/bin/hvcast-bench" render --backend cpu --size 640x480 --repeat 5 \
  > "$out/bench-render-cpu.log" 2>&1 || status=1
cat "$out/bench-render-cpu.log"
exit $status
